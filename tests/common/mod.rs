//! Shared by the integration tests: one headless GPU, and where failure images go.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::OnceLock;

use shadelab::gpu::{GpuContext, Renderer};

/// The software GPU (lavapipe) the test command installs, opened once for the whole test
/// binary (its tests share it from parallel threads); without it, every test that asks fails
/// with wgpu's own explanation.
pub fn gpu() -> &'static GpuContext {
    static GPU: OnceLock<Result<GpuContext, String>> = OnceLock::new();
    // The whole chain: "could not open the GPU device: <wgpu's reason>".
    let open = || GpuContext::headless().map_err(|e| shadelab::error::chain(&e));
    match GPU.get_or_init(open) {
        Ok(ctx) => ctx,
        Err(e) => panic!("{e}"),
    }
}

pub fn renderer(ctx: &GpuContext) -> Renderer {
    match Renderer::new(&ctx.device, &ctx.queue) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

/// `target/test-output/`, where failing comparisons write their PNGs (made here: a fresh
/// clone has none yet).
pub fn output_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target").join("test-output");
    // A test that then fails to write there says so itself.
    let _ = std::fs::create_dir_all(&dir);
    dir
}
