//! The wgpu renderer: one path that draws any [`Params`] into a texture view, used by the
//! window's viewport, export, the `render` command, the benchmark and the tests. No egui here.

use image::RgbaImage;

mod cache;

use crate::error::RenderError;
use crate::mesh::Vertex;
use crate::scene::{Filtering, Lighting, Params, Quality, TextureFormat};
use cache::{Caches, Compiler};

mod context;
mod readback;
mod specialise;
mod targets;
mod uniforms;
pub use context::{GpuContext, backend_names, describe_adapter};
use readback::Readback;
pub use readback::map_read;
pub use specialise::{DebugOutput, Features, PipelineMode};
use targets::clear_color;
pub use targets::{DEPTH_FORMAT, FLOAT_FORMAT, MAX_PIXELS, RenderTarget, check_size, color_format};
use uniforms::globals;
pub use uniforms::{
    AttenuationCode, DecodeCode, EncodeCode, GENERAL, GLOBALS_LAYOUT, Globals, GpuLight, LIGHT_LAYOUT,
    SHADER_CONSTANTS, SpecularCode, Tile, clip_from_world, flag,
};

/// The lecture's formulas, composed in front of every shader that uses them.
pub const LECTURE_WGSL: &str = include_str!("../shaders/lecture.wgsl");
/// The viewport's composite into egui's pass.
pub const COMPOSITE_WGSL: &str = include_str!("../shaders/composite.wgsl");
/// The scene's vertex and fragment shaders.
pub const RENDER_WGSL: &str = include_str!("../shaders/render.wgsl");
/// The render shader as compiled: `lecture.wgsl` followed by `render.wgsl`.
pub fn render_shader_source() -> String {
    format!("{LECTURE_WGSL}\n{RENDER_WGSL}")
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
    check_size(width, height)?;
    let ctx = GpuContext::headless()?;
    let mut renderer = Renderer::new(&ctx.device, &ctx.queue)?;
    renderer.render_image(params, width, height)
}
