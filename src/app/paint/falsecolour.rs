//! False colour's GPU half: each view's range uniform, bind group and the readback of the
//! largest value it drew (without waiting), for the heat map's shared range.

use super::types::uniform_buffer;
use crate::gpu::{RenderTarget, TermReadback};

/// The false-colour pipeline's bind group layout: composite uniform, float image, range, heat.
pub(super) fn layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let uniform = |b| crate::gpu::uniform_layout_entry(b, wgpu::ShaderStages::FRAGMENT);
    let texture = |b| crate::gpu::texture_layout_entry(b, false);
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("shadelab false colour"),
        entries: &[uniform(0), texture(1), uniform(2), texture(3)],
    })
}

/// One view's false-colour state: its range uniform and bind group (made when the target
/// changes), the largest value seen and the readback on its way.
pub(super) struct ViewTerm {
    range: wgpu::Buffer,
    pub(super) group: Option<wgpu::BindGroup>,
    pub(super) max_seen: Option<f32>,
    /// The copy of the last render and whether its mapping was started (after the submit).
    readback: Option<(TermReadback, bool)>,
}

impl ViewTerm {
    pub(super) fn new(device: &wgpu::Device) -> Self {
        Self { range: uniform_buffer(device, 16), group: None, max_seen: None, readback: None }
    }

    /// Records the copy of a false-colour render (replacing one still on its way).
    pub(super) fn record(&mut self, device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder, target: &RenderTarget) {
        self.readback = Some((TermReadback::record(device, encoder, target), false));
    }

    /// Starts or collects the readback: every encoder of an earlier frame has been submitted.
    pub(super) fn collect(&mut self) {
        let Some((readback, started)) = &mut self.readback else { return };
        if !*started {
            readback.start();
            *started = true;
            return;
        }
        if let Some(result) = readback.try_take() {
            // A failed readback keeps the last range.
            if let Ok(max) = result {
                self.max_seen = max;
            }
            self.readback = None;
        }
    }

    pub(super) fn pending(&self) -> bool {
        self.readback.is_some()
    }

    /// Writes the range and makes the bind group for `target` if it is not made yet.
    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        (layout, heat): (&wgpu::BindGroupLayout, &wgpu::TextureView),
        composite: &wgpu::Buffer,
        target: &RenderTarget,
        range: (f32, f32),
    ) {
        let background = f32::from(crate::scene::BACKGROUND_CODE) / 255.0;
        queue.write_buffer(&self.range, 0, bytemuck::cast_slice(&[range.0, range.1, background, 0.0]));
        if self.group.is_some() {
            return;
        }
        self.group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadelab false colour"),
            layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: composite.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&target.color_view) },
                wgpu::BindGroupEntry { binding: 2, resource: self.range.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::TextureView(heat) },
            ],
        }));
    }
}
