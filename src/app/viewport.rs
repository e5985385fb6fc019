//! The 3D viewport: the core renderer records its view into egui's own encoder in the
//! egui_wgpu callback's `prepare` (egui submits it with its frame; nothing here waits for the
//! GPU), and `paint` only composites it, one texel per physical pixel. The only place
//! besides `app` that names egui_wgpu.

use std::sync::{Arc, Mutex};

use bytemuck::{Pod, Zeroable};

use crate::gpu::{COMPOSITE_WGSL, FrameTimer, LECTURE_WGSL, RenderTarget, Renderer, View, ViewSlot, color_format};
use crate::scene::Params;

/// What the viewport tells the app after each render.
#[derive(Debug, Clone, Default)]
pub struct ViewportReport {
    /// The GPU time of a recent viewport render in milliseconds, read back a frame or two
    /// after it was drawn (see `clock`).
    pub last_render_ms: Option<f64>,
    /// How `last_render_ms` is measured: "GPU timestamps", or CPU time to work done where
    /// the device has no timestamp queries.
    pub clock: &'static str,
    /// A render's time is still on its way back (the app paints once more to collect it).
    pub timing_pending: bool,
    /// CPU time of the viewport's part of egui's `prepare` over the last frames that had
    /// one: recording (and, before, waiting); the status file's `prepare_ms_p50`.
    pub prepare: super::pace::FramePace,
    /// Renders so far (a test sees that idle frames render nothing).
    pub renders: u64,
    /// The last render error (e.g. a texture file that vanished); the last image stays.
    pub error: Option<String>,
    /// A specialised shader is compiling; the general one draws meanwhile.
    pub compiling: bool,
    /// The last render used the specialised shader.
    pub specialised: bool,
}

pub type SharedReport = Arc<Mutex<ViewportReport>>;

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct CompositeUniform {
    origin: [f32; 2],
    scale: f32,
    surface_srgb: f32,
}

/// Long-lived GPU state of the viewport, kept in egui_wgpu's callback resources.
pub struct ViewportResources {
    pub renderer: Renderer,
    slot: ViewSlot,
    timer: FrameTimer,
    target: Option<RenderTarget>,
    last: Option<(Params, [u32; 2])>,
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
    bind_group: Option<wgpu::BindGroup>,
    surface_srgb: bool,
    report: SharedReport,
    last_specialised: bool,
}

impl ViewportResources {
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        surface_format: wgpu::TextureFormat,
        report: SharedReport,
    ) -> Result<Self, crate::RenderError> {
        let mut renderer = Renderer::new(device, queue)?;
        // Never stall a frame on a shader compile: the general shader draws meanwhile.
        renderer.mode = crate::gpu::PipelineMode::Async;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("composite.wgsl"),
            source: wgpu::ShaderSource::Wgsl(format!("{LECTURE_WGSL}\n{COMPOSITE_WGSL}").into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadelab composite"),
            entries: &[
                crate::gpu::uniform_layout_entry(0, wgpu::ShaderStages::FRAGMENT),
                crate::gpu::texture_layout_entry(1, false),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadelab composite"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("shadelab composite"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_composite"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_composite"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: surface_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadelab composite"),
            size: std::mem::size_of::<CompositeUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let timer = FrameTimer::new(device, queue);
        report.lock().unwrap_or_else(std::sync::PoisonError::into_inner).clock = timer.describe();
        Ok(Self {
            slot: renderer.view_slot(),
            renderer,
            timer,
            target: None,
            last: None,
            pipeline,
            layout,
            uniform,
            bind_group: None,
            surface_srgb: surface_format.is_srgb(),
            report,
            last_specialised: false,
        })
    }

    /// Records `params` at `size` into egui's `encoder` unless that is what the target
    /// already holds, and collects the time of earlier renders without waiting.
    fn update(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        params: &Params,
        size: [u32; 2],
    ) {
        // Every encoder recorded in an earlier frame has been submitted by egui.
        let timed = self.timer.begin_frame(device, queue);
        let format = color_format(params.output.target);
        let samples = params.quality.msaa;
        let unchanged = self.last.as_ref().is_some_and(|(p, s)| p == params && *s == size);
        // Once its specialised shader is ready, the same image is drawn again with it.
        let upgrade = !self.last_specialised && self.renderer.specialised_ready(params, format, samples);
        if unchanged && self.target.is_some() && !upgrade {
            self.report_state(timed, None);
            return;
        }
        if self
            .target
            .as_ref()
            .is_none_or(|t| [t.width, t.height] != size || t.format != format || t.samples != samples)
        {
            self.set_target(device, RenderTarget::with_samples(device, size[0], size[1], format, samples));
        }
        let Some(target) = &self.target else { return };
        let timestamps = match &mut self.timer {
            FrameTimer::Gpu(t) => t.writes(),
            FrameTimer::WorkDone(_) => None,
        };
        let view = View { timestamps, ..View::new(params, target) };
        let result = self.renderer.encode_view(encoder, &view, &mut self.slot).map(|_| ());
        match &mut self.timer {
            // A failed encode wrote no timestamps: nothing to resolve.
            FrameTimer::Gpu(t) if result.is_err() => t.cancel(),
            FrameTimer::Gpu(t) => t.record(encoder),
            FrameTimer::WorkDone(t) => t.record(),
        }
        self.last_specialised = self.renderer.last_specialised;
        if result.is_ok() {
            self.last = Some((params.clone(), size));
        }
        self.report_state(timed, Some(result));
    }

    /// The composite's bind group follows the target: made only when the target changes.
    fn set_target(&mut self, device: &wgpu::Device, target: RenderTarget) {
        self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadelab composite"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&target.codes_view) },
            ],
        }));
        self.target = Some(target);
    }

    /// Tells the app what happened: a render (and its result), a time that came back, a
    /// shader still compiling.
    fn report_state(&self, timed: Option<f64>, rendered: Option<Result<(), crate::RenderError>>) {
        let mut report = self.report.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        report.compiling = self.renderer.compiling();
        report.timing_pending = self.timer.pending();
        if let Some(ms) = timed {
            report.last_render_ms = Some(ms);
        }
        match rendered {
            None => {}
            Some(Ok(())) => {
                report.renders += 1;
                report.specialised = self.last_specialised;
                report.error = None;
            }
            Some(Err(e)) => {
                report.renders += 1;
                report.error = Some(crate::error::chain(&e));
            }
        }
    }
}

/// Side of the tiles an export is rendered in. Untiled, a 3840×2160 export with MSAA 4 needs
/// 300 MB of targets for one frame, and the allocator keeps much of it after each new size;
/// in tiles every export reuses the same few targets (tiling is exact: tests/integration/tiling.rs).
pub const EXPORT_TILE: u32 = 1024;

impl ViewportResources {
    /// Renders `params` at `width × height` for an export, in tiles of at most [`EXPORT_TILE`].
    pub fn render_export(
        &mut self,
        params: &Params,
        width: u32,
        height: u32,
    ) -> Result<image::RgbaImage, crate::RenderError> {
        let max_tile = self.renderer.max_tile;
        self.renderer.max_tile = max_tile.min(EXPORT_TILE);
        let image = self.renderer.render_image(params, width, height);
        self.renderer.max_tile = max_tile;
        image
    }
}

/// One frame's request: these params at this size, composited at `origin_px`.
pub struct ViewportCallback {
    pub params: Params,
    /// Size of the rendered image in pixels (physical size ÷ `scale`, rounded up).
    pub size: [u32; 2],
    /// Top-left of the viewport in physical pixels.
    pub origin_px: [f32; 2],
    /// Physical pixels per rendered pixel: 1, or more while dragging on a slow GPU.
    pub scale: u32,
}

impl egui_wgpu::CallbackTrait for ViewportCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(res) = resources.get_mut::<ViewportResources>() {
            let start = std::time::Instant::now();
            res.update(device, queue, encoder, &self.params, self.size);
            let ms = start.elapsed().as_secs_f64() * 1e3;
            res.report.lock().unwrap_or_else(std::sync::PoisonError::into_inner).prepare.push(ms);
            let uniform = CompositeUniform {
                origin: self.origin_px,
                scale: self.scale as f32,
                surface_srgb: if res.surface_srgb { 1.0 } else { 0.0 },
            };
            queue.write_buffer(&res.uniform, 0, bytemuck::bytes_of(&uniform));
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(res) = resources.get::<ViewportResources>() else { return };
        let Some(bind_group) = &res.bind_group else { return };
        pass.set_pipeline(&res.pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
