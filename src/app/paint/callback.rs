//! The egui_wgpu paint callback: one per part of the viewport, each clipped to its part. The
//! frame's first records every view's render; each then prepares and draws its part through
//! the resources' method for what it shows.

use std::sync::{Arc, PoisonError};

use super::pipelines::{DifferenceUniform, output_vec};
use super::reference::{ERROR_FULL_SCALE, ReferenceTexture};
use super::resources::PaintResources;
use super::types::{CompositeUniform, Job};
use crate::figure::DifferenceSpace;
use crate::gpu::TermOutput;
use crate::scene::Output;

/// What one part of the viewport paints.
pub enum Paint {
    /// View slot `slot`'s target.
    View(usize),
    /// |A − B| of slots 0 and 1: their outputs, the heat map's full scale, the space.
    Difference { outputs: [Output; 2], full_scale: f32, space: DifferenceSpace },
    /// The ꟻLIP map of slots 0 and 1 (`flip.rs`), shown once it is made.
    Flip,
    /// View slot `slot`'s false-colour target through the heat map.
    FalseColour { slot: usize, term: TermOutput },
    /// |slot − its f64 reference| in codes through the difference map.
    ErrorVsReference { slot: usize, reference: Arc<image::RgbaImage>, generation: u64 },
}

/// One part of the viewport in one frame. The frame's first callback carries the jobs (every
/// view rendered in its `prepare`, one encoder); each composites its part, clipped to it.
pub struct ViewportCallback {
    pub jobs: Vec<Job>,
    pub paint: Paint,
    /// Top-left of the view's image in physical pixels.
    pub origin_px: [f32; 2],
    /// Physical pixels per rendered pixel: 1, more while dragging on a slow GPU, less in the
    /// lecturer's console's preview of the projector's image (nearest texel).
    pub scale: f32,
    /// The ꟻLIP map's generation to make once the views are recorded (views settled).
    pub flip: Option<u64>,
}

impl ViewportCallback {
    /// Paints the part over `rect` (its image's place), clipped as `painter` is.
    pub fn add_to(self, painter: &egui::Painter, rect: egui::Rect) {
        painter.add(egui_wgpu::Callback::new_paint_callback(rect, self));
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
        let Some(res) = resources.get_mut::<PaintResources>() else { return Vec::new() };
        if !self.jobs.is_empty() {
            res.record_frame(device, queue, encoder, &self.jobs, self.flip);
        }
        let place = res.composite_uniform(self.origin_px, self.scale);
        res.prepare_part(device, queue, &self.paint, place);
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some((pipeline, group)) = resources.get::<PaintResources>().and_then(|r| r.part_draw(&self.paint)) else {
            return;
        };
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.draw(0..3, 0..1);
    }
}

/// Each kind of part: its uniforms and bind group before the pass, its pipeline in it.
impl PaintResources {
    /// Records the frame's views (one encoder), then moves the ꟻLIP map along.
    fn record_frame(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        jobs: &[Job],
        flip: Option<u64>,
    ) {
        let start = std::time::Instant::now();
        self.update_all(device, queue, encoder, jobs);
        let ms = start.elapsed().as_secs_f64() * 1e3;
        self.report.lock().unwrap_or_else(PoisonError::into_inner).prepare.push(ms);
        self.flip.advance(device, queue, &self.pipelines.layout);
        // Not final yet (a render this frame started a compile): asked for again next frame.
        if let Some(generation) = self.flip.wants(flip)
            && self.views_final(2)
        {
            let targets = [self.views[0].target.as_ref(), self.views[1].target.as_ref()];
            self.flip.record(device, encoder, generation, targets);
        }
    }

    fn composite_uniform(&self, origin: [f32; 2], scale: f32) -> CompositeUniform {
        let surface_srgb = if self.surface_format.is_srgb() { 1.0 } else { 0.0 };
        CompositeUniform { origin, scale, surface_srgb }
    }

    fn prepare_part(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, paint: &Paint, u: CompositeUniform) {
        match paint {
            Paint::View(slot) => self.prepare_view(queue, *slot, u),
            Paint::Difference { outputs, full_scale, space } => {
                self.prepare_difference(device, queue, u, (outputs, *full_scale, *space));
            }
            Paint::Flip => queue.write_buffer(self.flip.uniform(), 0, bytemuck::bytes_of(&u)),
            Paint::FalseColour { slot, term } => self.prepare_false_colour(device, queue, u, *slot, *term),
            Paint::ErrorVsReference { slot, reference, generation } => {
                self.prepare_error_map(device, queue, u, *slot, (reference, *generation));
            }
        }
    }

    /// The pipeline and bind group that draw `paint` (none until its group is made).
    fn part_draw(&self, paint: &Paint) -> Option<(&wgpu::RenderPipeline, &wgpu::BindGroup)> {
        let p = &self.pipelines;
        let view = |slot: &usize| self.views.get(*slot);
        match paint {
            Paint::View(slot) => Some((&p.composite, view(slot)?.bind_group.as_ref()?)),
            Paint::Difference { .. } => Some((&p.difference, p.difference_group.as_ref()?)),
            Paint::Flip => Some((&p.composite, self.flip.bind_group()?)),
            Paint::FalseColour { slot, .. } => Some((&p.false_colour, view(slot)?.term.group.as_ref()?)),
            Paint::ErrorVsReference { .. } => Some((&p.difference, self.reference.as_ref()?.group.as_ref()?)),
        }
    }

    fn prepare_view(&self, queue: &wgpu::Queue, slot: usize, u: CompositeUniform) {
        if let Some(state) = self.views.get(slot) {
            queue.write_buffer(&state.uniform, 0, bytemuck::bytes_of(&u));
        }
    }

    fn prepare_false_colour(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        u: CompositeUniform,
        slot: usize,
        term: TermOutput,
    ) {
        let range = term.range(self.term_max().unwrap_or(1.0));
        let p = &self.pipelines;
        let Some(state) = self.views.get_mut(slot) else { return };
        let Some(target) = state.target.as_ref() else { return };
        queue.write_buffer(&state.uniform, 0, bytemuck::bytes_of(&u));
        let with = (&p.false_colour_layout, &p.heat);
        state.term.prepare(device, queue, with, &state.uniform, target, range);
    }

    fn prepare_difference(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        u: CompositeUniform,
        (outputs, full_scale, space): (&[Output; 2], f32, DifferenceSpace),
    ) {
        let p = &mut self.pipelines;
        queue.write_buffer(&p.composite_uniform, 0, bytemuck::bytes_of(&u));
        let codes = if space == DifferenceSpace::Codes { 1.0 } else { 0.0 };
        let d = DifferenceUniform {
            a: output_vec(&outputs[0]),
            b: output_vec(&outputs[1]),
            scale: [full_scale, codes, 0.0, 0.0],
        };
        queue.write_buffer(&p.difference_uniform, 0, bytemuck::bytes_of(&d));
        if p.difference_group.is_some() {
            return;
        }
        let (Some(a), Some(b)) = (&self.views[0].target, &self.views[1].target) else { return };
        p.difference_group = Some(p.difference_bind_group(device, &a.codes_view, &b.codes_view, "shadelab difference"));
    }

    fn prepare_error_map(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        u: CompositeUniform,
        slot: usize,
        (reference, generation): (&image::RgbaImage, u64),
    ) {
        let p = &self.pipelines;
        queue.write_buffer(&p.composite_uniform, 0, bytemuck::bytes_of(&u));
        let scale = [ERROR_FULL_SCALE, 1.0, 0.0, 0.0];
        let d = DifferenceUniform { a: [0.0; 4], b: [0.0; 4], scale };
        queue.write_buffer(&p.difference_uniform, 0, bytemuck::bytes_of(&d));
        if self.reference.as_ref().is_none_or(|r| r.generation != generation) {
            self.reference = Some(ReferenceTexture::upload(device, queue, reference, generation));
        }
        let (Some(r), Some(a)) = (self.reference.as_mut(), self.views.get(slot).and_then(|v| v.target.as_ref())) else {
            return;
        };
        if r.group.is_none() {
            r.group = Some(p.difference_bind_group(device, &a.codes_view, &r.view, "shadelab error vs f64"));
        }
    }
}
