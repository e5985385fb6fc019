//! The wgpu renderer: one path that draws any [`Params`] into a texture view, used by the
//! window's viewport, export, the `render` command, the benchmark and the tests. No egui here.

use bytemuck::{Pod, Zeroable};
use glam::{DMat4, DVec3};
use image::RgbaImage;

mod cache;

use crate::error::RenderError;
use crate::mesh::Vertex;
use crate::scene::{
    AttenuationMode, BACKGROUND_CODE, Decode, Encode, Filtering, Lighting, MAX_LIGHTS, Params, Quality, SpecularModel,
    TargetFormat, TextureFormat,
};
use crate::shading::srgb_to_linear;
use cache::{Caches, Compiler};

/// The lecture's formulas, composed in front of every shader that uses them.
pub const LECTURE_WGSL: &str = include_str!("../shaders/lecture.wgsl");
/// The viewport's composite into egui's pass.
pub const COMPOSITE_WGSL: &str = include_str!("../shaders/composite.wgsl");
/// The scene's vertex and fragment shaders.
pub const RENDER_WGSL: &str = include_str!("../shaders/render.wgsl");
/// Depth buffer format of every target.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Largest image the renderer accepts, in pixels (a 16384×16384 RGBA8 image is 1 GiB).
pub const MAX_PIXELS: u64 = 16384 * 16384;

/// The render shader as compiled: `lecture.wgsl` followed by `render.wgsl`.
pub fn render_shader_source() -> String {
    format!("{LECTURE_WGSL}\n{RENDER_WGSL}")
}

/// The colour format of a target in the given output mode.
pub fn color_format(target: TargetFormat) -> wgpu::TextureFormat {
    match target {
        TargetFormat::Unorm => wgpu::TextureFormat::Rgba8Unorm,
        TargetFormat::Srgb => wgpu::TextureFormat::Rgba8UnormSrgb,
    }
}

/// A device and queue with what we know about the adapter.
pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
}

impl GpuContext {
    /// Opens a GPU with no window: Vulkan (lavapipe on machines without a GPU) or OpenGL.
    /// `WGPU_BACKEND` and `WGPU_ADAPTER_NAME` choose another one, as in wgpu's examples.
    pub fn headless() -> Result<Self, RenderError> {
        pollster::block_on(async {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
            desc.backends = wgpu::Backends::VULKAN | wgpu::Backends::GL;
            // Debian's validation layer misreports every shader; keep wgpu's own validation.
            desc.flags = wgpu::InstanceFlags::VALIDATION_INDIRECT_CALL;
            let desc = desc.with_env();
            let tried = backend_names(desc.backends);
            let restricted = std::env::var_os("WGPU_BACKEND").is_some();
            let instance = wgpu::Instance::new(desc);
            let adapter = instance
                .request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::HighPerformance,
                    force_fallback_adapter: false,
                    compatible_surface: None,
                    apply_limit_buckets: false,
                })
                .await
                .map_err(|_| RenderError::NoAdapter { tried, restricted })?;
            let info = adapter.get_info();
            // GPU timestamps for the benchmark, where the adapter has them.
            let required_features = adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
            let (device, queue) = adapter
                .request_device(&wgpu::DeviceDescriptor {
                    label: Some("shadelab"),
                    required_features,
                    required_limits: adapter.limits(),
                    ..Default::default()
                })
                .await
                .map_err(|e| RenderError::Device(e.to_string()))?;
            Ok(Self { device, queue, info })
        })
    }

    /// "llvmpipe (LLVM 15.0.6, 256 bits), Vulkan, software rasteriser".
    pub fn describe(&self) -> String {
        describe_adapter(&self.info)
    }
}

/// "Vulkan and OpenGL": the backends a search covers, for the no-adapter message.
pub fn backend_names(backends: wgpu::Backends) -> String {
    let names: Vec<&str> = [
        (wgpu::Backends::VULKAN, "Vulkan"),
        (wgpu::Backends::GL, "OpenGL"),
        (wgpu::Backends::METAL, "Metal"),
        (wgpu::Backends::DX12, "DirectX 12"),
        (wgpu::Backends::BROWSER_WEBGPU, "WebGPU"),
    ]
    .into_iter()
    .filter(|(b, _)| backends.contains(*b))
    .map(|(_, n)| n)
    .collect();
    match names.as_slice() {
        [] => "no backend".into(),
        [one] => (*one).into(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// A one-line description of an adapter that says plainly when it is a software rasteriser.
pub fn describe_adapter(info: &wgpu::AdapterInfo) -> String {
    let kind = match info.device_type {
        wgpu::DeviceType::Cpu => "software rasteriser",
        wgpu::DeviceType::DiscreteGpu => "discrete GPU",
        wgpu::DeviceType::IntegratedGpu => "integrated GPU",
        wgpu::DeviceType::VirtualGpu => "virtual GPU",
        wgpu::DeviceType::Other => "GPU",
    };
    let software = info.name.contains("llvmpipe") || info.name.contains("SwiftShader");
    let kind = if software { "software rasteriser" } else { kind };
    format!("{}, {:?}, {kind}", info.name, info.backend)
}

/// The value of a mode constant that leaves the choice to the uniforms.
pub const GENERAL: u32 = 99;

/// Which terms the fragment shader computes: each becomes a pipeline-overridable constant,
/// so a disabled term is folded out before the backend compiles the shader.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Features {
    pub specular_model: u32,
    pub diffuse: bool,
    pub ambient: bool,
    pub specular_tinted: bool,
    pub rim: bool,
    pub cel: bool,
    pub attenuation: u32,
    pub texture: bool,
    pub texture_decode: u32,
    pub output_encode: u32,
    pub lights: u32,
}

impl Features {
    /// Exactly what `params` needs: the specialised shader.
    pub fn of(params: &Params) -> Self {
        let lit = !params.cel.enabled;
        let specular_model = match params.specular.model {
            _ if !lit => 0,
            SpecularModel::Off => 0,
            SpecularModel::Phong => 1,
            SpecularModel::BlinnPhong => 2,
        };
        let ambient = lit && params.ambient > 0.0 && params.lights.iter().any(|l| l.ambient > 0.0);
        let diffuse = lit && params.diffuse;
        let tinted = specular_model != 0 && params.specular.tinted;
        let texture = params.texture.source.is_some() && (ambient || diffuse || tinted);
        Self {
            specular_model,
            diffuse,
            ambient,
            specular_tinted: tinted && texture,
            rim: params.rim.enabled,
            cel: params.cel.enabled,
            attenuation: match params.attenuation.mode {
                _ if !lit => 0,
                AttenuationMode::None => 0,
                AttenuationMode::Linear => 1,
                AttenuationMode::Quadratic => 2,
                AttenuationMode::ConstantLinearQuadratic => 3,
            },
            texture,
            texture_decode: u32::from(texture && params.texture.decode == Decode::Pow),
            output_encode: match params.output.encode {
                Encode::None => 0,
                Encode::Pow => 1,
                Encode::Srgb => 2,
            },
            // The loop runs over the active lights, and not at all when no term uses them.
            lights: if ambient || diffuse || specular_model != 0 {
                params.lights.len().clamp(1, MAX_LIGHTS) as u32
            } else {
                0
            },
        }
    }

    /// Every term on, every mode left to the uniforms: the general shader.
    pub fn general() -> Self {
        Self {
            specular_model: GENERAL,
            diffuse: true,
            ambient: true,
            specular_tinted: true,
            rim: true,
            cel: true,
            attenuation: GENERAL,
            texture: true,
            texture_decode: GENERAL,
            output_encode: GENERAL,
            lights: MAX_LIGHTS as u32,
        }
    }

    /// The override constants of `shaders/render.wgsl`, quality knobs included.
    pub fn constants(&self, quality: &Quality) -> Vec<(&'static str, f64)> {
        let b = |x: bool| if x { 1.0 } else { 0.0 };
        vec![
            ("SPECULAR_MODEL", f64::from(self.specular_model)),
            ("USE_DIFFUSE", b(self.diffuse)),
            ("USE_AMBIENT", b(self.ambient)),
            ("SPECULAR_TINTED", b(self.specular_tinted)),
            ("USE_RIM", b(self.rim)),
            ("USE_CEL", b(self.cel)),
            ("ATTENUATION_MODE", f64::from(self.attenuation)),
            ("USE_TEXTURE", b(self.texture)),
            ("TEXTURE_DECODE", f64::from(self.texture_decode)),
            ("OUTPUT_ENCODE", f64::from(self.output_encode)),
            ("NUM_LIGHTS", f64::from(self.lights)),
            ("PER_VERTEX", b(quality.lighting == Lighting::PerVertex)),
            ("FAST_POW", b(quality.fast_pow)),
        ]
    }
}

/// Which pipeline a render uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PipelineMode {
    /// The specialised pipeline, compiled on the spot if needed (headless renders, tests).
    Specialised,
    /// The general pipeline only (to measure what specialisation buys).
    General,
    /// The specialised pipeline when ready, else the general one while a worker thread
    /// compiles it: toggling a term never stalls a frame (the window).
    Async,
    /// A flat colour on the same geometry: the bound no shading can beat (benchmarks).
    Flat,
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct GpuLight {
    position: [f32; 4],
    color: [f32; 4],
    intensity: [f32; 4],
}

/// Mirrors `Globals` in `shaders/render.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Globals {
    clip_from_world: [[f32; 4]; 4],
    eye: [f32; 4],
    base_color: [f32; 4],
    rim: [f32; 4],
    cel: [f32; 4],
    terms: [f32; 4],
    attenuation_k: [f32; 4],
    gamma: [f32; 4],
    flags: [u32; 4],
    modes: [u32; 4],
    lights: [GpuLight; MAX_LIGHTS],
}

fn v4(v: [f64; 3], w: f64) -> [f32; 4] {
    [v[0] as f32, v[1] as f32, v[2] as f32, w as f32]
}

/// Where a tile sits in the full image, in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tile {
    pub full_width: u32,
    pub full_height: u32,
    pub x: u32,
    pub y: u32,
}

impl Tile {
    /// The whole image as one tile.
    pub fn whole(width: u32, height: u32) -> Self {
        Self { full_width: width, full_height: height, x: 0, y: 0 }
    }
}

/// `clip_from_world` for a `width × height` tile of the full image: the full projection
/// followed by a scale and shift in clip space, so pixel centres land exactly where the
/// untiled render puts them.
pub fn clip_from_world(params: &Params, tile: Tile, width: u32, height: u32) -> DMat4 {
    let (fw, fh) = (f64::from(tile.full_width), f64::from(tile.full_height));
    let (tw, th) = (f64::from(width), f64::from(height));
    let cx = (2.0 * f64::from(tile.x) + tw) / fw - 1.0;
    let cy = 1.0 - (2.0 * f64::from(tile.y) + th) / fh;
    let (sx, sy) = (fw / tw, fh / th);
    let tile_from_full = DMat4::from_cols_array(&[
        sx,
        0.0,
        0.0,
        0.0, //
        0.0,
        sy,
        0.0,
        0.0, //
        0.0,
        0.0,
        1.0,
        0.0, //
        -cx * sx,
        -cy * sy,
        0.0,
        1.0,
    ]);
    tile_from_full * params.camera.projection_from_view(fw / fh) * params.camera.view_from_world()
}

fn globals(params: &Params, clip: DMat4) -> Globals {
    // The uniform flags carry exactly the specialised features, so both shaders agree.
    let f = Features::of(params);
    let bits = u32::from(f.diffuse)
        | u32::from(f.ambient) << 1
        | u32::from(f.specular_tinted) << 2
        | u32::from(f.rim) << 3
        | u32::from(f.cel) << 4
        | u32::from(f.texture) << 5;
    let mut lights = [GpuLight::zeroed(); MAX_LIGHTS];
    for (dst, l) in lights.iter_mut().zip(&params.lights) {
        *dst = GpuLight {
            position: v4(l.position, 1.0),
            color: v4(l.color, 1.0),
            intensity: [l.ambient as f32, l.diffuse as f32, l.specular as f32, 0.0],
        };
    }
    let eye: DVec3 = params.eye();
    Globals {
        clip_from_world: clip.as_mat4().to_cols_array_2d(),
        eye: v4(eye.to_array(), 1.0),
        base_color: v4(params.base_color, 1.0),
        rim: v4(params.rim.color, params.rim.power),
        cel: v4(params.cel.color, f64::from(params.cel.bands)),
        terms: [
            params.ambient as f32,
            params.specular.strength as f32,
            params.rim.strength as f32,
            params.specular.exponent() as f32,
        ],
        attenuation_k: v4([params.attenuation.kc, params.attenuation.kl, params.attenuation.kq], 0.0),
        gamma: [params.output.gamma as f32, params.texture.gamma as f32, 0.0, 0.0],
        flags: [f.specular_model, bits, f.attenuation, f.lights],
        modes: [f.texture_decode, f.output_encode, 0, 0],
        lights,
    }
}

/// A colour + depth target that a scene is rendered into (with a multisampled colour
/// buffer resolved into `color` when `samples` > 1).
pub struct RenderTarget {
    pub color: wgpu::Texture,
    pub color_view: wgpu::TextureView,
    /// The colour texture viewed as plain `Rgba8Unorm`: the stored codes, never decoded.
    pub codes_view: wgpu::TextureView,
    msaa_view: Option<wgpu::TextureView>,
    pub depth_view: wgpu::TextureView,
    pub width: u32,
    pub height: u32,
    pub format: wgpu::TextureFormat,
    pub samples: u32,
}

impl RenderTarget {
    pub fn new(device: &wgpu::Device, width: u32, height: u32, format: wgpu::TextureFormat) -> Self {
        Self::with_samples(device, width, height, format, 1)
    }

    pub fn with_samples(
        device: &wgpu::Device,
        width: u32,
        height: u32,
        format: wgpu::TextureFormat,
        samples: u32,
    ) -> Self {
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let texture = |label, sample_count, format, usage, view_formats: &[wgpu::TextureFormat]| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats,
            })
        };
        let codes_format = [format.remove_srgb_suffix()];
        let color = texture(
            "shadelab colour",
            1,
            format,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            if format.is_srgb() { &codes_format } else { &[] },
        );
        let msaa_view = (samples > 1).then(|| {
            texture("shadelab colour (MSAA)", samples, format, wgpu::TextureUsages::RENDER_ATTACHMENT, &[])
                .create_view(&Default::default())
        });
        let depth = texture("shadelab depth", samples, DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT, &[]);
        let codes_view =
            color.create_view(&wgpu::TextureViewDescriptor { format: Some(codes_format[0]), ..Default::default() });
        Self {
            codes_view,
            color_view: color.create_view(&Default::default()),
            msaa_view,
            depth_view: depth.create_view(&Default::default()),
            color,
            width,
            height,
            format,
            samples,
        }
    }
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
        constants
    }
}

/// What a float render writes (`DEBUG_OUTPUT` in `shaders/render.wgsl`): the render sweep
/// checks the linear colour and the terms' raw inputs, where an 8-bit target's clamp, the
/// output encode's `max(x, 0)` or a `safe_pow` guard would hide a NaN.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DebugOutput {
    /// The image as any render writes it.
    #[default]
    Image = 0,
    /// The linear colour before the output encode, unclamped.
    Linear = 1,
    /// Σ n·l, Σ specular cosine (r·v or n·h), n·v and Σ attenuation, before any guard.
    Terms = 2,
}

fn create_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    key: &PipelineKey,
) -> wgpu::RenderPipeline {
    let constants = key.constants();
    let options = wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("shadelab scene"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: options.clone(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2],
            })],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            // The floor is seen from below when the camera orbits under it.
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState { count: key.samples, ..Default::default() },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(if key.flat { "fs_flat" } else { "fs_main" }),
            compilation_options: options,
            targets: &[Some(wgpu::ColorTargetState {
                format: key.format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Owns every GPU resource the scene needs and renders [`Params`] into a [`RenderTarget`].
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    module: wgpu::ShaderModule,
    bind_group_layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    uniforms: wgpu::Buffer,
    /// One sampler per `Filtering`, in its order.
    samplers: [wgpu::Sampler; 3],
    white: wgpu::TextureView,
    caches: Caches,
    compiler: Compiler,
    /// Which pipeline `encode` uses.
    pub mode: PipelineMode,
    /// Whether the last `encode` used a specialised pipeline.
    pub last_specialised: bool,
    /// When set, each render pass writes its begin and end GPU timestamps here (the benchmark).
    pub timestamps: Option<wgpu::QuerySet>,
    /// Largest tile side; the device's texture limit unless a test forces a smaller one.
    pub max_tile: u32,
    /// What the fragment shader writes ([`Renderer::render_float`] sets it for one render).
    debug_output: DebugOutput,
}

impl Renderer {
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Self, RenderError> {
        Self::with_shader_source(device, queue, &render_shader_source())
    }

    /// A renderer compiled from other shader text (the tests plant bugs this way).
    pub fn with_shader_source(device: &wgpu::Device, queue: &wgpu::Queue, source: &str) -> Result<Self, RenderError> {
        // Validate with naga first: wgpu would only report a bad module at first use.
        let parsed = naga::front::wgsl::parse_str(source).map_err(|e| RenderError::Shader(e.emit_to_string(source)))?;
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&parsed)
            .map_err(|e| RenderError::Shader(e.emit_to_string(source)))?;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("render.wgsl"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Shader(e.to_string()));
        }
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadelab globals"),
            entries: &[
                uniform_layout_entry(0, wgpu::ShaderStages::VERTEX_FRAGMENT),
                texture_layout_entry(1, true),
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadelab"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadelab globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // Repeat addressing as the lecture's floor; trilinear is its filtering.
        let sampler = |mipmap_filter, lod_max_clamp, anisotropy_clamp| {
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("shadelab material"),
                address_mode_u: wgpu::AddressMode::Repeat,
                address_mode_v: wgpu::AddressMode::Repeat,
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                mipmap_filter,
                lod_max_clamp,
                anisotropy_clamp,
                ..Default::default()
            })
        };
        let samplers = [
            sampler(wgpu::MipmapFilterMode::Nearest, 0.0, 1),
            sampler(wgpu::MipmapFilterMode::Linear, 32.0, 1),
            sampler(wgpu::MipmapFilterMode::Linear, 32.0, 16),
        ];
        let white =
            upload_texture(device, queue, &[RgbaImage::from_pixel(1, 1, image::Rgba([255; 4]))], TextureFormat::Unorm);
        Ok(Self {
            device: device.clone(),
            queue: queue.clone(),
            module,
            bind_group_layout,
            pipeline_layout,
            uniforms,
            samplers,
            white,
            caches: Caches::new(),
            compiler: Compiler::new(),
            mode: PipelineMode::Specialised,
            last_specialised: true,
            timestamps: None,
            max_tile: device.limits().max_texture_dimension_2d,
            debug_output: DebugOutput::Image,
        })
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// Records the scene's render pass into `encoder`, drawing `params` into `target` as the
    /// given tile of the full image. Uniforms are written through the queue, so each call
    /// must be submitted before the next one is recorded.
    pub fn encode(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        params: &Params,
        target: &RenderTarget,
        tile: Tile,
    ) -> Result<(), RenderError> {
        params.validate()?;
        let features = Features::of(params);
        let mesh_key = self.ensure_mesh(&params.scene);
        let texture_key = if features.texture { self.ensure_texture(params)? } else { None };
        let clip = clip_from_world(params, tile, target.width, target.height);
        self.queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&globals(params, clip)));
        let texture_view = texture_key.and_then(|k| self.caches.textures.get(&k)).unwrap_or(&self.white).clone();
        let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadelab globals"),
            layout: &self.bind_group_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.uniforms.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&texture_view) },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&self.samplers[filtering_index(params.quality.filtering)]),
                },
            ],
        });
        let (pipeline, specialised) = self.pipeline(params, target.format, target.samples);
        self.last_specialised = specialised;
        let Some(mesh) = self.caches.meshes.get(&mesh_key) else {
            return Err(RenderError::Device("mesh cache lost its entry".into()));
        };
        let clear = clear_color(target.format);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("shadelab scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target.msaa_view.as_ref().unwrap_or(&target.color_view),
                depth_slice: None,
                resolve_target: target.msaa_view.as_ref().map(|_| &target.color_view),
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: if target.msaa_view.is_some() { wgpu::StoreOp::Discard } else { wgpu::StoreOp::Store },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.depth_view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                stencil_ops: None,
            }),
            timestamp_writes: self.timestamps.as_ref().map(|query_set| wgpu::RenderPassTimestampWrites {
                query_set,
                beginning_of_pass_write_index: Some(0),
                end_of_pass_write_index: Some(1),
            }),
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.count, 0, 0..1);
        Ok(())
    }

    /// Renders `params` into `target` (the whole target is the whole image) and submits.
    pub fn render(&mut self, params: &Params, target: &RenderTarget) -> Result<(), RenderError> {
        let mut encoder = self.device.create_command_encoder(&Default::default());
        self.encode(&mut encoder, params, target, Tile::whole(target.width, target.height))?;
        self.queue.submit([encoder.finish()]);
        Ok(())
    }

    /// Renders `params` at `width × height` and reads the image back, in tiles when the size
    /// exceeds the device's texture limit.
    pub fn render_image(&mut self, params: &Params, width: u32, height: u32) -> Result<RgbaImage, RenderError> {
        check_size(width, height)?;
        params.validate()?;
        let format = color_format(params.output.target);
        let tile_side = self.max_tile.max(1);
        let mut out = RgbaImage::new(width, height);
        let mut target: Option<RenderTarget> = None;
        for y in (0..height).step_by(tile_side as usize) {
            for x in (0..width).step_by(tile_side as usize) {
                let (tw, th) = (tile_side.min(width - x), tile_side.min(height - y));
                if target.as_ref().is_none_or(|t| t.width != tw || t.height != th || t.samples != params.quality.msaa) {
                    target = Some(RenderTarget::with_samples(&self.device, tw, th, format, params.quality.msaa));
                }
                let Some(t) = target.as_ref() else { continue };
                let mut encoder = self.device.create_command_encoder(&Default::default());
                self.encode(&mut encoder, params, t, Tile { full_width: width, full_height: height, x, y })?;
                let readback = Readback::record(&self.device, &mut encoder, &t.color, tw, th, 4);
                self.queue.submit([encoder.finish()]);
                let tile = readback.read(&self.device)?;
                image::imageops::replace(&mut out, &tile, i64::from(x), i64::from(y));
            }
        }
        Ok(out)
    }
}

fn filtering_index(f: Filtering) -> usize {
    match f {
        Filtering::NoMips => 0,
        Filtering::Trilinear => 1,
        Filtering::Anisotropic => 2,
    }
}

/// Float target format of [`Renderer::render_float`]: keeps NaN and ∞, which an 8-bit target
/// would clamp away.
pub const FLOAT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

impl Renderer {
    /// Renders `params` into a float target and returns RGBA per pixel before any clamp, to
    /// prove the shader is finite everywhere (the render sweep's check). Single-sampled:
    /// float formats cannot be multisampled, and MSAA does not change what the shader computes.
    pub fn render_float(
        &mut self,
        params: &Params,
        width: u32,
        height: u32,
        output: DebugOutput,
    ) -> Result<Vec<[f32; 4]>, RenderError> {
        check_size(width, height)?;
        if width > self.max_tile || height > self.max_tile {
            return Err(RenderError::Size { width, height, reason: "float renders are not tiled".into() });
        }
        let target = RenderTarget::new(&self.device, width, height, FLOAT_FORMAT);
        let mut encoder = self.device.create_command_encoder(&Default::default());
        self.debug_output = output;
        let encoded = self.encode(&mut encoder, params, &target, Tile::whole(width, height));
        self.debug_output = DebugOutput::Image;
        encoded?;
        let readback = Readback::record(&self.device, &mut encoder, &target.color, width, height, 16);
        self.queue.submit([encoder.finish()]);
        let bytes = readback.read_bytes(&self.device)?;
        let f = |b: &[u8], i: usize| f32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
        let out = bytes.chunks_exact(16).map(|b| [f(b, 0), f(b, 4), f(b, 8), f(b, 12)]).collect();
        Ok(out)
    }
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

/// Refuses sizes that are empty or would not fit in memory, naming the limit.
pub fn check_size(width: u32, height: u32) -> Result<(), RenderError> {
    if width == 0 || height == 0 {
        return Err(RenderError::Size { width, height, reason: "width and height must be at least 1".into() });
    }
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(RenderError::Size {
            width,
            height,
            reason: format!("at most {MAX_PIXELS} pixels (16384×16384, 1 GiB of RGBA) are allowed"),
        });
    }
    Ok(())
}

/// The clear value that stores background code 26 in either target format.
fn clear_color(format: wgpu::TextureFormat) -> wgpu::Color {
    let code = f64::from(BACKGROUND_CODE) / 255.0;
    let c = if format.is_srgb() { srgb_to_linear(code) } else { code };
    wgpu::Color { r: c, g: c, b: c, a: 1.0 }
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

/// Maps a `MAP_READ` buffer, waits for the GPU, and copies its bytes out.
pub fn map_read(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>, RenderError> {
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Readback(e.to_string()))?;
    rx.recv().map_err(|e| RenderError::Readback(e.to_string()))?.map_err(|e| RenderError::Readback(e.to_string()))?;
    let bytes = slice.get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?.to_vec();
    buffer.unmap();
    Ok(bytes)
}

/// A copy of a colour texture into a mappable buffer, with rows padded to 256 bytes.
struct Readback {
    buffer: wgpu::Buffer,
    width: u32,
    height: u32,
    bytes_per_pixel: u32,
    padded_row: u32,
}

impl Readback {
    fn record(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        width: u32,
        height: u32,
        bytes_per_pixel: u32,
    ) -> Self {
        let padded_row =
            (bytes_per_pixel * width).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadelab readback"),
            size: u64::from(padded_row) * u64::from(height),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        Self { buffer, width, height, bytes_per_pixel, padded_row }
    }

    /// The texels, rows tightly packed.
    fn read_bytes(self, device: &wgpu::Device) -> Result<Vec<u8>, RenderError> {
        let data = map_read(device, &self.buffer)?;
        let row = (self.bytes_per_pixel * self.width) as usize;
        let mut out = Vec::with_capacity(row * self.height as usize);
        for chunk in data.chunks(self.padded_row as usize).take(self.height as usize) {
            out.extend_from_slice(&chunk[..row]);
        }
        Ok(out)
    }

    fn read(self, device: &wgpu::Device) -> Result<RgbaImage, RenderError> {
        let (w, h) = (self.width, self.height);
        RgbaImage::from_raw(w, h, self.read_bytes(device)?)
            .ok_or_else(|| RenderError::Readback("readback size mismatch".into()))
    }
}

/// Renders one image headlessly: open a GPU, render, read back. For the CLI and tests.
pub fn render_headless(params: &Params, width: u32, height: u32) -> Result<RgbaImage, RenderError> {
    check_size(width, height)?;
    let ctx = GpuContext::headless()?;
    let mut renderer = Renderer::new(&ctx.device, &ctx.queue)?;
    renderer.render_image(params, width, height)
}
