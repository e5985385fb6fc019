//! The wgpu renderer: one path that draws any [`Params`] into a texture view, used by the
//! window's viewport, export, the `render` command, the benchmark and the tests. No egui here.
//!
//! Split as rerun's `re_renderer` is: `context` (opening a device), `uniforms` (the shader
//! interface), `specialise` (which terms a pipeline compiles in), `renderer` (recording
//! views), `view` (one view's state), `cache` (bounded caches and the compile worker),
//! `targets`, `readback` and `timing`.

use image::RgbaImage;

mod cache;

use crate::scene::Params;

mod context;
mod error;
mod geometry;
mod globals;
mod module;
mod pipeline;
mod pipeline_key;
mod probe;
mod probe_draw;
pub mod probe_layout;
mod readback;
mod reload;
mod renderer;
mod renderer_caches;
mod shader_source;
mod specialise;
mod sphere;
mod targets;
mod timing;
mod uniforms;
mod upload;
mod view;
pub use context::{GpuContext, backend_names, describe_adapter, device_descriptor};
pub use error::RenderError;
pub use pipeline::{texture_layout_entry, uniform_layout_entry};
pub use probe::{GpuProbe, ProbeLight};
pub use probe_draw::InspectReadback;
/// For the window's late readbacks (its ꟻLIP map): mapped after the submit, taken with a try.
pub(crate) use readback::MapRead;
pub use readback::{ProbeReadback, Readback, TermReadback, map_read};
pub use reload::{LaterPipelines, MorePipelines, NewShaders, ShaderBuilder};
pub use renderer::Renderer;
pub use shader_source::{
    COMPOSITE_FILE, COMPOSITE_WGSL, Composed, DIFFERENCE_FILE, DIFFERENCE_WGSL, FALSE_COLOUR_FILE, FALSE_COLOUR_WGSL,
    INSPECT_FILE, INSPECT_WGSL, LECTURE_FILE, LECTURE_WGSL, RENDER_FILE, RENDER_WGSL, Replacement, SHADER_FILES,
    SPHERE_FILE, SPHERE_WGSL, ShaderError, ShaderFile, ShaderSet, builtin_text, copy_builtin_to, declared_overrides,
    has_entry_point, without_function,
};
pub use specialise::{DebugOutput, Features, PipelineMode, TermOutput};
pub use targets::{DEPTH_FORMAT, FLOAT_FORMAT, RenderTarget, color_format, rgba8_texture_view};
pub use timing::{FrameTimer, PassTimer, WorkDoneTimer};
pub use uniforms::{
    AttenuationCode, DecodeCode, EncodeCode, GENERAL, GLOBALS_LAYOUT, Globals, GpuLight, LIGHT_LAYOUT,
    SHADER_CONSTANTS, SpecularCode, Tile, clip_from_world, flag,
};
pub use view::{Encoded, View, ViewSlot};

/// The built-in render shader as compiled ([`ShaderSet::render_source`]).
pub fn render_shader_source() -> String {
    ShaderSet::builtin().render_source().source
}

/// Renders one image headlessly: open a GPU, render, read back. For the CLI and tests.
pub fn render_headless(params: &Params, width: u32, height: u32) -> Result<RgbaImage, RenderError> {
    render_headless_with(params, width, height, &ShaderSet::builtin())
}

/// [`render_headless`] with a shader set (`--shader-dir`).
pub fn render_headless_with(
    params: &Params,
    width: u32,
    height: u32,
    shaders: &ShaderSet,
) -> Result<RgbaImage, RenderError> {
    crate::scene::check_size(width, height)?;
    let ctx = GpuContext::headless()?;
    let mut renderer = Renderer::with_shaders(&ctx.device, &ctx.queue, shaders)?;
    renderer.render_image(params, width, height)
}
