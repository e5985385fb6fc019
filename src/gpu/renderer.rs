//! The renderer: records [`View`]s into a caller's encoder. Nothing here submits or waits
//! except the one-shot helpers at the end (`render`, `render_image`, `render_float`), which
//! the CLI, export, benchmark and tests use.

use image::RgbaImage;

use super::cache::{Caches, Compiler, WHITE_TEXTURE};
use super::error::RenderError;
use super::globals::globals;
use super::module::{SceneModule, scene_module};
use super::pipeline::{Layouts, texture_layout_entry, uniform_layout_entry};
use super::pipeline_key::PipelineKey;
use super::probe_draw::{InspectReadback, ProbeBuffers, probe_layout, stride};
use super::readback::{ProbeReadback, Readback};
use super::targets::clear_color;
use super::upload::upload_texture;
use super::view::{BindKey, Encoded, View, ViewSlot};
use super::{
    Composed, DebugOutput, FLOAT_FORMAT, Features, GpuProbe, PipelineMode, RenderTarget, ShaderSet, TermOutput, Tile,
    clip_from_world, color_format,
};
use crate::scene::{Filtering, Params, SizeError, TextureFormat};

/// Owns every GPU resource the scene needs and records views of [`Params`].
pub struct Renderer {
    pub(super) device: wgpu::Device,
    pub(super) queue: wgpu::Queue,
    pub(super) module: wgpu::ShaderModule,
    bind_group_layout: wgpu::BindGroupLayout,
    /// Group 1 of the probe pipelines: the probe storage.
    probe_group_layout: wgpu::BindGroupLayout,
    pub(super) layouts: Layouts,
    /// One sampler per `Filtering`, in its order.
    samplers: [wgpu::Sampler; 3],
    white: wgpu::TextureView,
    pub(super) caches: Caches,
    pub(super) compiler: Compiler,
    /// The pipeline the last `pipeline` call wanted under the mode (kept in the view's slot).
    pub(super) wanted_key: Option<PipelineKey>,
    /// Which module the renderer draws with: pipelines compiled for an older one are dropped.
    pub(super) module_id: u64,
    /// Which pipeline `encode` uses.
    pub mode: PipelineMode,
    /// Whether the last `encode` used a specialised pipeline.
    pub last_specialised: bool,
    /// Largest tile side; the device's texture limit unless a test forces a smaller one.
    pub max_tile: u32,
    /// What the fragment shader writes ([`Renderer::render_float`] sets it for one render).
    pub(super) debug_output: DebugOutput,
    /// The false-colour term of the view being encoded (`View::term`).
    pub(super) term_output: TermOutput,
    /// The slot of the one-shot renders, each submitted before the next is recorded.
    own_slot: Option<ViewSlot>,
    bind_groups_made: u64,
    /// The device has early depth tests, which the probe shader needs.
    pub(super) probe_supported: bool,
    /// The shaders have the analytic sphere's entry points (`sphere.wgsl`).
    pub(super) sphere_supported: bool,
    /// The view being encoded draws the analytic sphere (`sphere::analytic_instances`).
    pub(super) analytic: bool,
}

impl Renderer {
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Self, RenderError> {
        Self::with_shaders(device, queue, &ShaderSet::builtin())
    }

    /// A renderer compiled from other shader text (the tests plant bugs this way); its
    /// errors are placed as in one file, `render.wgsl`.
    pub fn with_shader_source(device: &wgpu::Device, queue: &wgpu::Queue, source: &str) -> Result<Self, RenderError> {
        Self::with_composed(device, queue, &Composed::new(&[(super::RENDER_FILE, source)]))
    }

    /// A renderer compiled from a shader set (`--shader-dir`). A user's shaders get their
    /// general pipeline built at once, in an error scope: a module naga accepts may still
    /// not fit the pipeline layout, and that is reported here, not at the first frame.
    pub fn with_shaders(device: &wgpu::Device, queue: &wgpu::Queue, shaders: &ShaderSet) -> Result<Self, RenderError> {
        let composed = shaders.render_source();
        let mut renderer = Self::with_composed(device, queue, &composed)?;
        if !shaders.is_builtin() {
            renderer.check_general_pipeline().map_err(|e| composed.error_at_entry("fs_main", e))?;
        }
        Ok(renderer)
    }

    fn with_composed(device: &wgpu::Device, queue: &wgpu::Queue, composed: &Composed) -> Result<Self, RenderError> {
        let SceneModule { module, overrides, probe_supported, sphere_supported } = scene_module(device, composed)?;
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
                texture_layout_entry(3, true),
            ],
        });
        let probe_group_layout = probe_layout(device);
        let pipeline_layout = |label, groups: &[Option<&wgpu::BindGroupLayout>]| {
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: groups,
                immediate_size: 0,
            })
        };
        let layouts = Layouts {
            main: pipeline_layout("shadelab", &[Some(&bind_group_layout)]),
            probe: pipeline_layout("shadelab probe", &[Some(&bind_group_layout), Some(&probe_group_layout)]),
            overrides,
        };
        let white =
            upload_texture(device, queue, &[RgbaImage::from_pixel(1, 1, image::Rgba([255; 4]))], TextureFormat::Unorm);
        Ok(Self {
            device: device.clone(),
            queue: queue.clone(),
            probe_supported,
            sphere_supported,
            analytic: false,
            module,
            bind_group_layout,
            probe_group_layout,
            layouts,
            samplers: samplers(device),
            white,
            caches: Caches::new(),
            compiler: Compiler::new(),
            wanted_key: None,
            module_id: 0,
            mode: PipelineMode::Specialised,
            last_specialised: true,
            max_tile: device.limits().max_texture_dimension_2d,
            debug_output: DebugOutput::Image,
            term_output: TermOutput::Off,
            own_slot: None,
            bind_groups_made: 0,
        })
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// A new view's uniforms and bind group: one per view encoded before a submit.
    pub fn view_slot(&self) -> ViewSlot {
        ViewSlot::new(&self.device)
    }

    /// Bind groups made so far: one per change of a view's texture or sampler, none per frame.
    pub fn bind_groups_made(&self) -> u64 {
        self.bind_groups_made
    }

    /// Records `view` into `encoder`: its render pass (the scene, then the probe draws of
    /// its inspected pixels over the same depth buffer), then the copies of its probes.
    /// Several views, each with its own `slot`, may go into one encoder and one submit.
    pub fn encode_view(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        view: &View<'_>,
        slot: &mut ViewSlot,
    ) -> Result<Encoded, RenderError> {
        let (params, target) = (view.params, view.target);
        params.validate()?;
        view.camera.validate()?;
        let outside = |p: &&[u32; 2]| p[0] >= target.width || p[1] >= target.height;
        if let Some(&[x, y]) = view.probes.iter().chain(view.inspect).find(outside) {
            return Err(RenderError::Probe { x, y, width: target.width, height: target.height });
        }
        let features = Features::of(params);
        let instances = self.analytic_instances(view);
        let mesh = if instances.is_none() { Some(self.ensure_mesh(&params.scene)?) } else { None };
        let texture = if features.texture { self.ensure_texture(params)? } else { None };
        let (texture_id, texture_view) = texture.unwrap_or((WHITE_TEXTURE, self.white.clone()));
        let map = if features.specular_map { self.ensure_specular_map(params)? } else { None };
        let (map_id, map_view) = map.unwrap_or((WHITE_TEXTURE, self.white.clone()));
        let clip = clip_from_world(view.camera, view.tile, target.width, target.height);
        self.queue.write_buffer(&slot.uniforms, 0, bytemuck::bytes_of(&globals(params, view.camera, clip)));
        let sampler = filtering_index(params.quality.filtering);
        let key = BindKey { texture: texture_id, specular_map: map_id, sampler };
        let views = [&texture_view, &map_view];
        let (bind_group, made) =
            slot.bind_group(&self.device, &self.bind_group_layout, key, views, &self.samplers[sampler]);
        self.bind_groups_made += u64::from(made);
        if view.term != TermOutput::Off && target.format != FLOAT_FORMAT {
            let reason = "false colour is written into a float target".into();
            return Err(RenderError::Size(SizeError { width: target.width, height: target.height, reason }));
        }
        (self.term_output, self.analytic) = (view.term, instances.is_some());
        let (pipeline, specialised) = self.pipeline(params, target.format, target.samples, false);
        slot.keys.clear();
        slot.keys.extend(self.wanted_key);
        self.term_output = TermOutput::Off;
        self.last_specialised = specialised;
        let probe = if view.inspect.is_empty() {
            None
        } else if !self.probe_supported {
            return Err(RenderError::ProbeUnsupported);
        } else {
            let (pipeline, _) = self.pipeline(params, target.format, target.samples, true);
            slot.keys.extend(self.wanted_key);
            let buffers =
                ProbeBuffers::ensure(&mut slot.probe, &self.device, &self.probe_group_layout, view.inspect.len());
            // A pixel no fragment reaches reads back as hit = false.
            encoder.clear_buffer(&buffers.buffer, 0, None);
            Some((pipeline, buffers.bind_group.clone(), buffers.buffer.clone()))
        };
        self.analytic = false;
        let mut pass = begin_pass(encoder, target, view.timestamps.clone());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        super::geometry::draw_geometry(&mut pass, instances.as_ref(), mesh.as_ref(), None);
        if let Some((pipeline, group, _)) = &probe {
            pass.set_pipeline(pipeline);
            let stride = stride(&self.device);
            for (i, p) in view.inspect.iter().enumerate() {
                // Offsets are below the buffer's size, which fits in u32 for any probe count
                // a view can ask for (5 probes: 5120 bytes).
                pass.set_bind_group(1, group, &[(stride * i as u64) as u32]);
                pass.set_scissor_rect(p[0], p[1], 1, 1);
                // The analytic sphere's probe: only the sphere in front at the pixel.
                let only = instances.as_ref().map(|_| super::sphere::visible_sphere(view, *p));
                super::geometry::draw_geometry(&mut pass, instances.as_ref(), mesh.as_ref(), only);
            }
        }
        drop(pass);
        let probes = (!view.probes.is_empty()).then(|| {
            let bytes = target.format.block_copy_size(None).unwrap_or(4);
            ProbeReadback::record(&self.device, encoder, &target.color, view.probes, bytes)
        });
        // lavapipe's sRGB encode is not the exact round(linear_to_srgb(x) · 255) the shader
        // computes (one code off at 0.5431 → 194, not 195): an sRGB target's code is its byte.
        let srgb = target.format.is_srgb().then_some(&target.color);
        let inspected = probe.map(|(_, _, storage)| {
            let at = (view.tile, target.samples);
            InspectReadback::record(&self.device, encoder, &storage, view.inspect, at, srgb)
        });
        Ok(Encoded { specialised, probes, inspected })
    }

    /// Renders `params` at `width × height` (one tile: at most [`Renderer::max_tile`] a side)
    /// and returns what the GPU computed at each pixel, in order; a pixel outside the image is
    /// [`RenderError::Probe`].
    pub fn probe_pixels(
        &mut self,
        params: &Params,
        width: u32,
        height: u32,
        pixels: &[[u32; 2]],
    ) -> Result<Vec<GpuProbe>, RenderError> {
        crate::scene::check_size(width, height)?;
        params.validate()?;
        if width > self.max_tile || height > self.max_tile {
            let reason = format!("probes are not tiled: at most {} pixels a side", self.max_tile);
            return Err(RenderError::Size(SizeError { width, height, reason }));
        }
        let format = color_format(params.output.target);
        let target = RenderTarget::with_samples(&self.device, width, height, format, params.quality.msaa);
        let mut encoder = self.device.create_command_encoder(&Default::default());
        let encoded = self.encode_own(&mut encoder, &View { inspect: pixels, ..View::new(params, &target) })?;
        self.queue.submit([encoder.finish()]);
        encoded.inspected.map_or(Ok(Vec::new()), |r| r.wait(&self.device))
    }

    /// Renders `params` into `target` (the whole target is the whole image) and submits.
    pub fn render(&mut self, params: &Params, target: &RenderTarget) -> Result<(), RenderError> {
        let mut encoder = self.device.create_command_encoder(&Default::default());
        self.encode_own(&mut encoder, &View::new(params, target))?;
        self.queue.submit([encoder.finish()]);
        Ok(())
    }

    /// Renders `params` at `width × height` and reads the image back, in tiles when the size
    /// exceeds the device's texture limit.
    pub fn render_image(&mut self, params: &Params, width: u32, height: u32) -> Result<RgbaImage, RenderError> {
        crate::scene::check_size(width, height)?;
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
                let tile = Tile { full_width: width, full_height: height, x, y };
                let mut encoder = self.device.create_command_encoder(&Default::default());
                self.encode_own(&mut encoder, &View { tile, ..View::new(params, t) })?;
                let readback = Readback::record(&self.device, &mut encoder, &t.color, tw, th, 4);
                self.queue.submit([encoder.finish()]);
                let tile = readback.read(&self.device)?;
                if (tw, th) == (width, height) {
                    // One tile is the whole image: no copy pixel by pixel.
                    return Ok(tile);
                }
                image::imageops::replace(&mut out, &tile, i64::from(x), i64::from(y));
            }
        }
        Ok(out)
    }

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
        crate::scene::check_size(width, height)?;
        if width > self.max_tile || height > self.max_tile {
            return Err(RenderError::Size(SizeError { width, height, reason: "float renders are not tiled".into() }));
        }
        let target = RenderTarget::new(&self.device, width, height, FLOAT_FORMAT);
        let mut encoder = self.device.create_command_encoder(&Default::default());
        self.debug_output = output;
        let encoded = self.encode_own(&mut encoder, &View::new(params, &target));
        self.debug_output = DebugOutput::Image;
        encoded?;
        let readback = Readback::record(&self.device, &mut encoder, &target.color, width, height, 16);
        self.queue.submit([encoder.finish()]);
        let bytes = readback.read_bytes(&self.device)?;
        Ok(float_texels(&bytes))
    }

    /// One term of `params` at `width × height` as false colour: the value per pixel, row by
    /// row, `None` where no scene fragment covers the pixel (single-sampled, untiled).
    pub fn render_term(
        &mut self,
        params: &Params,
        width: u32,
        height: u32,
        term: TermOutput,
    ) -> Result<Vec<Option<f32>>, RenderError> {
        crate::scene::check_size(width, height)?;
        if width > self.max_tile || height > self.max_tile {
            return Err(RenderError::Size(SizeError { width, height, reason: "false colour is not tiled".into() }));
        }
        let single = Params { quality: crate::scene::Quality { msaa: 1, ..params.quality }, ..params.clone() };
        let target = RenderTarget::new(&self.device, width, height, FLOAT_FORMAT);
        let mut encoder = self.device.create_command_encoder(&Default::default());
        self.encode_own(&mut encoder, &View { term, ..View::new(&single, &target) })?;
        let readback = Readback::record(&self.device, &mut encoder, &target.color, width, height, 16);
        self.queue.submit([encoder.finish()]);
        let texels = float_texels(&readback.read_bytes(&self.device)?);
        Ok(texels.iter().map(|t| (t[1] > 0.5).then_some(t[0])).collect())
    }

    /// Encodes with the renderer's own slot (the caller submits before the next one).
    fn encode_own(&mut self, encoder: &mut wgpu::CommandEncoder, view: &View<'_>) -> Result<Encoded, RenderError> {
        let mut slot = self.own_slot.take().unwrap_or_else(|| ViewSlot::new(&self.device));
        let encoded = self.encode_view(encoder, view, &mut slot);
        self.own_slot = Some(slot);
        encoded
    }
}

/// The scene's render pass into `target`: cleared colour and depth; the depth is discarded
/// at its end (the probe draws use it inside the pass).
fn begin_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    target: &RenderTarget,
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("shadelab scene"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target.msaa_view.as_ref().unwrap_or(&target.color_view),
            depth_slice: None,
            resolve_target: target.msaa_view.as_ref().map(|_| &target.color_view),
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(clear_color(target.format)),
                store: if target.msaa_view.is_some() { wgpu::StoreOp::Discard } else { wgpu::StoreOp::Store },
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: &target.depth_view,
            depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
            stencil_ops: None,
        }),
        timestamp_writes: timestamps,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// RGBA f32 texels from a float target's bytes.
fn float_texels(bytes: &[u8]) -> Vec<[f32; 4]> {
    let f = |b: &[u8], i: usize| f32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    bytes.chunks_exact(16).map(|b| [f(b, 0), f(b, 4), f(b, 8), f(b, 12)]).collect()
}

fn samplers(device: &wgpu::Device) -> [wgpu::Sampler; 3] {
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
    [
        sampler(wgpu::MipmapFilterMode::Nearest, 0.0, 1),
        sampler(wgpu::MipmapFilterMode::Linear, 32.0, 1),
        sampler(wgpu::MipmapFilterMode::Linear, 32.0, 16),
    ]
}

fn filtering_index(f: Filtering) -> usize {
    match f {
        Filtering::NoMips => 0,
        Filtering::Trilinear => 1,
        Filtering::Anisotropic => 2,
    }
}

#[cfg(test)]
mod tests {
    use crate::gpu::module::EARLY_DEPTH_TEST;

    /// On a device without early depth tests the module is compiled with the probe's
    /// attribute removed: that text must be in the shader once, and the rest must validate
    /// without the capability.
    #[test]
    fn the_module_validates_without_early_depth_tests() {
        let source = crate::gpu::render_shader_source();
        assert_eq!(source.matches(EARLY_DEPTH_TEST).count(), 1);
        let stripped = source.replace(EARLY_DEPTH_TEST, "");
        let Ok(module) = naga::front::wgsl::parse_str(&stripped) else { panic!("stripped source does not parse") };
        let mut validator =
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty());
        assert!(validator.validate(&module).is_ok());
        let Ok(full) = naga::front::wgsl::parse_str(&source) else { panic!("source does not parse") };
        assert!(validator.validate(&full).is_err(), "the full source needs the capability");
    }
}
