//! Shared by the integration tests: one headless GPU, and where failure images go.
#![allow(dead_code)]

use std::path::PathBuf;

use shadelab::gpu::{GpuContext, Renderer};

/// The software GPU (lavapipe) the test command installs; a test without it fails with
/// wgpu's own explanation.
pub fn gpu() -> GpuContext {
    match GpuContext::headless() {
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

/// `target/test-output/`, where failing comparisons write their PNGs.
pub fn output_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target").join("test-output")
}
