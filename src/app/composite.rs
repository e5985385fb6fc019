//! Compositing the views' targets into egui's pass: one paint callback per part of the
//! viewport, each clipped to its part, each texel on one physical pixel (`composite.wgsl`),
//! and the difference heat map of views A and B (`difference.wgsl`).

use bytemuck::{Pod, Zeroable};

use super::viewport::{CompositeUniform, Job, ViewportResources};
use crate::figure::DifferenceSpace;
use crate::gpu::{COMPOSITE_WGSL, LECTURE_WGSL};
use crate::scene::{Encode, Output, TargetFormat};

/// The pipeline constant composite.wgsl declares for the surface's encoding.
const SURFACE_CONSTANT: &str = "override SURFACE_SRGB";

pub(super) const DIFFERENCE_WGSL: &str = include_str!("../../shaders/difference.wgsl");

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct DifferenceUniform {
    a: [f32; 4],
    b: [f32; 4],
    scale: [f32; 4],
}

/// The composite and difference pipelines and the difference's own state.
pub(super) struct Pipelines {
    pub(super) layout: wgpu::BindGroupLayout,
    composite: wgpu::RenderPipeline,
    difference_layout: wgpu::BindGroupLayout,
    difference: wgpu::RenderPipeline,
    difference_uniform: wgpu::Buffer,
    composite_uniform: wgpu::Buffer,
    heat: wgpu::TextureView,
    false_colour_layout: wgpu::BindGroupLayout,
    false_colour: wgpu::RenderPipeline,
    /// Made when view A's or B's target changes (reset by `set_target`), not per frame.
    pub(super) difference_group: Option<wgpu::BindGroup>,
    /// The ꟻLIP map of views A and B, made after they settle.
    pub(super) flip: super::flip::FlipState,
}

pub(super) fn uniform_buffer(device: &wgpu::Device, size: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("shadelab composite"),
        size: size as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

fn pipeline(
    device: &wgpu::Device,
    (module, has_surface_constant): (&wgpu::ShaderModule, bool),
    layout: &wgpu::BindGroupLayout,
    entry: &str,
    format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    // A user's composite.wgsl from before the constant has no override to set (wgpu refuses
    // an unknown one): it keeps its uniform branch.
    let srgb = [("SURFACE_SRGB", f64::from(u8::from(format.is_srgb())))];
    let constants: &[(&str, f64)] = if has_surface_constant { &srgb } else { &[] };
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("shadelab composite"),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("shadelab composite"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_composite"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            targets: &[Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The heat map's colours as a 256-texel table, from `figure::heat_color` (the one copy).
fn heat_table(device: &wgpu::Device, queue: &wgpu::Queue) -> wgpu::TextureView {
    let table =
        image::RgbaImage::from_fn(256, 1, |i, _| image::Rgba(crate::figure::heat_color(f64::from(i) / 255.0).0));
    crate::gpu::rgba8_texture_view(device, queue, "shadelab heat colours", &table)
}

impl Pipelines {
    /// A user's composite.wgsl (composed as `new` composes it): both pipelines rebuilt on the
    /// same layouts (the views' bind groups stay valid), in an error scope; on an error the
    /// old ones stay. The message is wgpu's.
    pub(super) fn replace_module(
        &mut self,
        device: &wgpu::Device,
        source: &str,
        format: wgpu::TextureFormat,
    ) -> Result<(), String> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("composite.wgsl"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let module = (&module, source.contains(SURFACE_CONSTANT));
        let composite = pipeline(device, module, &self.layout, "fs_composite", format);
        let difference = pipeline(device, module, &self.difference_layout, "fs_difference", format);
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(crate::error::chain(&e));
        }
        (self.composite, self.difference) = (composite, difference);
        Ok(())
    }

    pub(super) fn new(device: &wgpu::Device, queue: &wgpu::Queue, format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("composite.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                format!(
                    "{LECTURE_WGSL}\n{COMPOSITE_WGSL}\n{DIFFERENCE_WGSL}\n{}",
                    super::falsecolour::FALSE_COLOUR_WGSL
                )
                .into(),
            ),
        });
        let uniform = |b| crate::gpu::uniform_layout_entry(b, wgpu::ShaderStages::FRAGMENT);
        let texture = |b| crate::gpu::texture_layout_entry(b, false);
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadelab composite"),
            entries: &[uniform(0), texture(1)],
        });
        let difference_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadelab difference"),
            entries: &[uniform(0), texture(1), texture(2), uniform(3), texture(4)],
        });
        let false_colour_layout = super::falsecolour::layout(device);
        let module = (&module, true);
        Self {
            false_colour: pipeline(device, module, &false_colour_layout, "fs_false_colour", format),
            false_colour_layout,
            composite: pipeline(device, module, &layout, "fs_composite", format),
            difference: pipeline(device, module, &difference_layout, "fs_difference", format),
            layout,
            difference_layout,
            difference_uniform: uniform_buffer(device, std::mem::size_of::<DifferenceUniform>()),
            composite_uniform: uniform_buffer(device, std::mem::size_of::<CompositeUniform>()),
            heat: heat_table(device, queue),
            difference_group: None,
            flip: super::flip::FlipState::new(device),
        }
    }
}

/// How a target was written, for `code_to_linear` in the shader.
fn output_vec(o: &Output) -> [f32; 4] {
    let encode = match o.encode {
        Encode::None => 0.0,
        Encode::Pow => 1.0,
        Encode::Srgb => 2.0,
    };
    [if o.target == TargetFormat::Srgb { 1.0 } else { 0.0 }, encode, o.gamma as f32, 0.0]
}

/// What one part of the viewport paints.
pub enum Paint {
    /// View slot `slot`'s target.
    View(usize),
    /// |A − B| of slots 0 and 1: their outputs, the heat map's full scale, the space.
    Difference { outputs: [Output; 2], full_scale: f32, space: DifferenceSpace },
    /// The ꟻLIP map of slots 0 and 1 (`flip.rs`), shown once it is made.
    Flip,
    /// View slot `slot`'s false-colour target through the heat map.
    FalseColour { slot: usize, term: crate::gpu::TermOutput },
    /// |slot − its f64 reference| in codes through the difference map.
    Error { slot: usize, reference: std::sync::Arc<image::RgbaImage>, generation: u64 },
}

/// One part of the viewport in one frame. The frame's first callback carries the jobs (every
/// view rendered in its `prepare`, one encoder); each composites its part, clipped to it.
pub struct ViewportCallback {
    pub jobs: Vec<Job>,
    pub paint: Paint,
    /// Top-left of the view's image in physical pixels.
    pub origin_px: [f32; 2],
    /// Physical pixels per rendered pixel: 1, or more while dragging on a slow GPU.
    pub scale: u32,
    /// The ꟻLIP map's generation to make once the views are recorded (views settled).
    pub flip: Option<u64>,
}

impl ViewportCallback {
    fn uniform(&self, res: &ViewportResources) -> CompositeUniform {
        CompositeUniform {
            origin: self.origin_px,
            scale: self.scale as f32,
            surface_srgb: if res.surface_srgb { 1.0 } else { 0.0 },
        }
    }

    fn prepare_difference(&self, device: &wgpu::Device, queue: &wgpu::Queue, res: &mut ViewportResources) {
        let Paint::Difference { outputs, full_scale, space } = &self.paint else { return };
        let u = self.uniform(res);
        let p = &mut res.pipelines;
        queue.write_buffer(&p.composite_uniform, 0, bytemuck::bytes_of(&u));
        let codes = if *space == DifferenceSpace::Codes { 1.0 } else { 0.0 };
        let d = DifferenceUniform {
            a: output_vec(&outputs[0]),
            b: output_vec(&outputs[1]),
            scale: [*full_scale, codes, 0.0, 0.0],
        };
        queue.write_buffer(&p.difference_uniform, 0, bytemuck::bytes_of(&d));
        if p.difference_group.is_some() {
            return;
        }
        let (Some(a), Some(b)) = (&res.views[0].target, &res.views[1].target) else { return };
        p.difference_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadelab difference"),
            layout: &p.difference_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: p.composite_uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&a.codes_view) },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&b.codes_view) },
                wgpu::BindGroupEntry { binding: 3, resource: p.difference_uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 4, resource: wgpu::BindingResource::TextureView(&p.heat) },
            ],
        }));
    }
}

impl ViewportCallback {
    fn prepare_error(&self, device: &wgpu::Device, queue: &wgpu::Queue, res: &mut ViewportResources) {
        let Paint::Error { slot, reference, generation } = &self.paint else { return };
        let u = self.uniform(res);
        let p = &res.pipelines;
        queue.write_buffer(&p.composite_uniform, 0, bytemuck::bytes_of(&u));
        let scale = [super::falsereference::ERROR_FULL_SCALE, 1.0, 0.0, 0.0];
        let d = DifferenceUniform { a: [0.0; 4], b: [0.0; 4], scale };
        queue.write_buffer(&p.difference_uniform, 0, bytemuck::bytes_of(&d));
        if res.reference.as_ref().is_none_or(|r| r.generation != *generation) {
            res.reference =
                Some(super::falsereference::ReferenceTexture::upload(device, queue, reference, *generation));
        }
        let (Some(r), Some(a)) = (res.reference.as_mut(), res.views.get(*slot).and_then(|v| v.target.as_ref())) else {
            return;
        };
        if r.group.is_some() {
            return;
        }
        r.group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadelab error vs f64"),
            layout: &p.difference_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: p.composite_uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&a.codes_view) },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&r.view) },
                wgpu::BindGroupEntry { binding: 3, resource: p.difference_uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 4, resource: wgpu::BindingResource::TextureView(&p.heat) },
            ],
        }));
    }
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
        let Some(res) = resources.get_mut::<ViewportResources>() else { return Vec::new() };
        if !self.jobs.is_empty() {
            let start = std::time::Instant::now();
            res.update_all(device, queue, encoder, &self.jobs);
            let ms = start.elapsed().as_secs_f64() * 1e3;
            res.report.lock().unwrap_or_else(std::sync::PoisonError::into_inner).prepare.push(ms);
            res.flip_step(device, queue, encoder, self.flip);
        }
        match self.paint {
            Paint::View(slot) => {
                let u = self.uniform(res);
                if let Some(state) = res.views.get(slot) {
                    queue.write_buffer(&state.uniform, 0, bytemuck::bytes_of(&u));
                }
            }
            Paint::Difference { .. } => self.prepare_difference(device, queue, res),
            Paint::Flip => {
                let u = self.uniform(res);
                queue.write_buffer(res.pipelines.flip.uniform(), 0, bytemuck::bytes_of(&u));
            }
            Paint::Error { .. } => self.prepare_error(device, queue, res),
            Paint::FalseColour { slot, term } => {
                let u = self.uniform(res);
                let range = term.range(res.term_max().unwrap_or(1.0));
                let p = &res.pipelines;
                let Some(state) = res.views.get_mut(slot) else { return Vec::new() };
                let Some(target) = state.target.as_ref() else { return Vec::new() };
                queue.write_buffer(&state.uniform, 0, bytemuck::bytes_of(&u));
                let with = (&p.false_colour_layout, &p.heat);
                state.term.prepare(device, queue, with, &state.uniform, target, range);
            }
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
        let (pipeline, group) = match self.paint {
            Paint::View(slot) => (&res.pipelines.composite, res.views.get(slot).and_then(|v| v.bind_group.as_ref())),
            Paint::Difference { .. } => (&res.pipelines.difference, res.pipelines.difference_group.as_ref()),
            Paint::Flip => (&res.pipelines.composite, res.pipelines.flip.bind_group()),
            Paint::FalseColour { slot, .. } => {
                (&res.pipelines.false_colour, res.views.get(slot).and_then(|v| v.term.group.as_ref()))
            }
            Paint::Error { .. } => (&res.pipelines.difference, res.reference.as_ref().and_then(|r| r.group.as_ref())),
        };
        let Some(group) = group else { return };
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.draw(0..3, 0..1);
    }
}
