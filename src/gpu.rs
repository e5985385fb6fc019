//! The wgpu renderer: one path that draws any [`Params`] into a texture view, used by the
//! window's viewport, export, the `render` command, the benchmark and the tests. No egui here.
//!
//! Split as rerun's `re_renderer` is: `context` (opening a device), `uniforms` (the shader
//! interface), `specialise` (which terms a pipeline compiles in), `renderer` (recording
//! views), `view` (one view's state), `cache` (bounded caches and the compile worker),
//! `targets`, `readback` and `timing`.

use image::RgbaImage;

mod cache;

use crate::error::RenderError;
use crate::mesh::Vertex;
use crate::scene::{Lighting, Params, Quality, TextureFormat};

mod context;
mod probe;
mod probe_draw;
pub mod probe_layout;
mod readback;
mod renderer;
mod shader_source;
mod specialise;
mod sphere;
mod targets;
mod timing;
mod uniforms;
mod view;
pub use context::{GpuContext, backend_names, describe_adapter, device_descriptor};
pub use probe::{GpuProbe, ProbeLight};
pub use probe_draw::InspectReadback;
/// For the window's late readbacks (its ꟻLIP map): mapped after the submit, taken with a try.
pub(crate) use readback::MapRead;
pub use readback::{ProbeReadback, Readback, TermReadback, map_read};
pub use renderer::Renderer;
pub use shader_source::{
    COMPOSITE_FILE, Composed, DIFFERENCE_FILE, FALSE_COLOUR_FILE, INSPECT_FILE, LECTURE_FILE, RENDER_FILE,
    SHADER_FILES, SPHERE_FILE, ShaderError, ShaderFile, ShaderSet, builtin_text, copy_builtin_to, declared_overrides,
    has_entry_point,
};
pub use specialise::{DebugOutput, Features, PipelineMode, TermOutput};
pub use targets::{DEPTH_FORMAT, FLOAT_FORMAT, MAX_PIXELS, RenderTarget, check_size, color_format, rgba8_texture_view};
pub use timing::{FrameTimer, PassTimer, WorkDoneTimer};
pub use uniforms::{
    AttenuationCode, DecodeCode, EncodeCode, GENERAL, GLOBALS_LAYOUT, Globals, GpuLight, LIGHT_LAYOUT,
    SHADER_CONSTANTS, SpecularCode, Tile, clip_from_world, flag,
};
pub use view::{Encoded, View, ViewSlot};

/// The lecture's formulas, composed in front of every shader that uses them.
pub const LECTURE_WGSL: &str = include_str!("../shaders/lecture.wgsl");
/// The viewport's composite into egui's pass.
pub const COMPOSITE_WGSL: &str = include_str!("../shaders/composite.wgsl");
/// The scene's vertex and fragment shaders.
pub const RENDER_WGSL: &str = include_str!("../shaders/render.wgsl");
/// The pixel inspector's and false colour's entry points, composed after `render.wgsl`.
pub const INSPECT_WGSL: &str = include_str!("../shaders/inspect.wgsl");
/// The analytic sphere's entry points, composed after `inspect.wgsl`.
pub const SPHERE_WGSL: &str = include_str!("../shaders/sphere.wgsl");
/// The window's difference heat map (views A and B, or a view and its f64 reference),
/// composed after `composite.wgsl`.
pub const DIFFERENCE_WGSL: &str = include_str!("../shaders/difference.wgsl");
/// The window's false colour: one term through the heat map, composed after `difference.wgsl`.
pub const FALSE_COLOUR_WGSL: &str = include_str!("../shaders/falsecolour.wgsl");
/// The built-in render shader as compiled ([`ShaderSet::render_source`]).
pub fn render_shader_source() -> String {
    ShaderSet::builtin().render_source().source
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct PipelineKey {
    features: Features,
    per_vertex: bool,
    fast_pow: bool,
    format: wgpu::TextureFormat,
    samples: u32,
    flat: bool,
    debug: DebugOutput,
    /// The probe variant (`fs_probe`, PROBE = true) of the same specialisation.
    probe: bool,
    term: TermOutput,
    /// The analytic sphere's pipelines (`shaders/sphere.wgsl`), never a flat one.
    analytic: bool,
}

impl PipelineKey {
    fn constants(&self) -> Vec<(&'static str, f64)> {
        let quality = Quality {
            lighting: if self.per_vertex { Lighting::PerVertex } else { Lighting::PerFragment },
            fast_pow: self.fast_pow,
            ..Quality::default()
        };
        let mut constants = self.features.constants(&quality);
        constants.push(("DEBUG_OUTPUT", f64::from(self.debug as u32)));
        constants.push(("TERM_OUTPUT", f64::from(self.term as u32)));
        if self.probe {
            constants.push(("PROBE", 1.0));
            constants.push(("TARGET_SRGB", if self.format.is_srgb() { 1.0 } else { 0.0 }));
        }
        if self.analytic {
            constants.push(("ANALYTIC_SPHERE", 1.0));
            constants.push(("SPHERE_SAMPLES", f64::from(self.samples)));
        }
        constants
    }
}

/// The main pipeline layout (group 0) and the probe's (groups 0 and 1).
#[derive(Clone)]
struct Layouts {
    main: wgpu::PipelineLayout,
    probe: wgpu::PipelineLayout,
    /// The override constants the module declares: only these are passed (a user's edited
    /// shader may drop one, and wgpu refuses a constant the module lacks).
    overrides: std::sync::Arc<std::collections::HashSet<String>>,
}

fn create_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layouts: &Layouts,
    key: &PipelineKey,
) -> wgpu::RenderPipeline {
    let mut constants = key.constants();
    constants.retain(|(name, _)| layouts.overrides.contains(*name));
    let layout = if key.probe { &layouts.probe } else { &layouts.main };
    let term = key.term != TermOutput::Off;
    let entry_point = match (key.probe, term, key.flat) {
        _ if key.analytic => sphere::fragment_entry(term, key.probe),
        (true, _, _) => "fs_probe",
        (false, true, _) => "fs_term",
        (false, false, true) => "fs_flat",
        (false, false, false) => "fs_main",
    };
    // The probe and false colour read the per-vertex split too: their own vertex output.
    let vertex_entry = match () {
        _ if key.analytic => sphere::VERTEX_ENTRY,
        _ if key.probe || term => "vs_probe",
        _ => "vs_main",
    };
    let mesh_buffer = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2],
    };
    let options = wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(if key.probe { "shadelab probe" } else { "shadelab scene" }),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vertex_entry),
            compilation_options: options.clone(),
            buffers: &[Some(if key.analytic { sphere::INSTANCE_LAYOUT } else { mesh_buffer })],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            // The floor is seen from below when the camera orbits under it.
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            // The probe draw runs over the main draw's depths: only the visible fragment passes.
            depth_write_enabled: Some(!key.probe),
            depth_compare: Some(if key.probe { wgpu::CompareFunction::Equal } else { wgpu::CompareFunction::Less }),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        // The probe keeps sample 0 only: one fragment, the one that owns sample 0, writes.
        multisample: wgpu::MultisampleState {
            count: key.samples,
            mask: if key.probe { 1 } else { !0 },
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(entry_point),
            compilation_options: options,
            targets: &[Some(wgpu::ColorTargetState {
                format: key.format,
                blend: None,
                write_mask: if key.probe { wgpu::ColorWrites::empty() } else { wgpu::ColorWrites::ALL },
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A uniform buffer at `binding`.
pub fn uniform_layout_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A 2D float texture read by the fragment stage at `binding`.
pub fn texture_layout_entry(binding: u32, filterable: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// Halves a texture until it fits the device (mips make the smaller copy look the same at
/// the floor's distances).
fn fit_to_limit(image: RgbaImage, max_side: u32) -> RgbaImage {
    let (w, h) = image.dimensions();
    if w <= max_side && h <= max_side {
        return image;
    }
    let scale = f64::from(max_side) / f64::from(w.max(h));
    let (nw, nh) = (((f64::from(w) * scale) as u32).max(1), ((f64::from(h) * scale) as u32).max(1));
    image::imageops::resize(&image, nw, nh, image::imageops::FilterType::Triangle)
}

fn upload_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    levels: &[RgbaImage],
    format: TextureFormat,
) -> wgpu::TextureView {
    let (width, height) = levels.first().map_or((1, 1), |l| l.dimensions());
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("shadelab material"),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: levels.len().max(1) as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: match format {
            TextureFormat::Unorm => wgpu::TextureFormat::Rgba8Unorm,
            TextureFormat::Srgb => wgpu::TextureFormat::Rgba8UnormSrgb,
        },
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (mip, level) in levels.iter().enumerate() {
        let (w, h) = level.dimensions();
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: mip as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            level.as_raw(),
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * w), rows_per_image: Some(h) },
            wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        );
    }
    texture.create_view(&Default::default())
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
    check_size(width, height)?;
    let ctx = GpuContext::headless()?;
    let mut renderer = Renderer::with_shaders(&ctx.device, &ctx.queue, shaders)?;
    renderer.render_image(params, width, height)
}
