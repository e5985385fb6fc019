//! The difference layout's ꟻLIP map in the window: a late readback of views A and B once
//! they stop changing (never during a drag), ꟻLIP on a worker thread, its magma map then
//! composited like a view. Nothing here waits: the copies are recorded after the views in
//! egui's encoder, mapped on a later frame (after egui's submit) and taken with a try; a
//! result for views that changed meanwhile is dropped.

use std::sync::{Arc, Mutex, PoisonError};

use super::compare::WindowLayout;
use super::viewport::ViewportResources;
use super::*;
use crate::figure::{DifferenceSpace, FlipMap};
use crate::gpu::MapRead;

/// What the window shows for ꟻLIP this frame (tests read it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum FlipStatus {
    /// Not in the difference layout with ꟻLIP.
    #[default]
    Off,
    /// Waiting for the views to settle or for the map: the linear map shows meanwhile.
    Pending,
    /// The map of the views as they are, and its mean.
    Shown { mean: f64 },
    /// The readback or the map failed (the linear map stays).
    Failed,
}

/// The views a map is made from: when they change, the map is stale.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct FlipKey {
    views: [Params; 2],
    size: [u32; 2],
}

/// One target's colour on its way back, and its bytes once taken.
struct Read {
    map: MapRead,
    size: [u32; 2],
    row: u32,
    bytes: Option<Vec<u8>>,
}

/// The copies of views A and B for one generation.
struct Pending {
    generation: u64,
    /// Mapping starts a frame after the copies were recorded (egui has submitted them).
    started: bool,
    reads: Vec<Read>,
}

/// Where the worker thread leaves its map (`None`: it failed), with its generation.
type WorkerResult = Arc<Mutex<Option<(u64, Option<FlipMap>)>>>;

/// The GPU side: the copies in flight, the worker's result, the map on the GPU.
pub(super) struct FlipState {
    pending: Option<Pending>,
    /// The generation on the worker thread, and where it puts its map.
    computing: Option<u64>,
    result: WorkerResult,
    /// Generation, mean, bind group (and its texture) of the map being shown.
    shown: Option<(u64, f64, wgpu::BindGroup)>,
    failed: Option<u64>,
    uniform: wgpu::Buffer,
}

impl FlipState {
    pub(super) fn new(device: &wgpu::Device) -> Self {
        let uniform = super::composite::uniform_buffer(device, std::mem::size_of::<viewport::CompositeUniform>());
        Self { pending: None, computing: None, result: Arc::default(), shown: None, failed: None, uniform }
    }

    pub(super) fn uniform(&self) -> &wgpu::Buffer {
        &self.uniform
    }

    pub(super) fn bind_group(&self) -> Option<&wgpu::BindGroup> {
        self.shown.as_ref().map(|(_, _, g)| g)
    }

    fn status(&self, generation: u64) -> FlipStatus {
        match &self.shown {
            Some((g, mean, _)) if *g == generation => FlipStatus::Shown { mean: *mean },
            _ if self.failed == Some(generation) => FlipStatus::Failed,
            _ => FlipStatus::Pending,
        }
    }
}

fn padded(width: u32) -> u32 {
    (4 * width).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT
}

impl ViewportResources {
    /// Once per frame after the views are recorded: moves the ꟻLIP map along (collect, start,
    /// take, hand to the worker, upload) and, when `request` names a generation not shown
    /// or under way, records the copies of views A and B behind their passes.
    pub(super) fn flip_step(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        request: Option<u64>,
    ) {
        let _ = device.poll(wgpu::PollType::Poll);
        self.flip_collect(device, queue);
        let flip = &mut self.pipelines.flip;
        if let Some(p) = &mut flip.pending {
            if !p.started {
                // The encoder the copies were recorded in has been submitted since.
                p.reads.iter_mut().for_each(|r| r.map.start());
                p.started = true;
            } else {
                let mut failed = false;
                for read in p.reads.iter_mut().filter(|r| r.bytes.is_none()) {
                    match read.map.try_take() {
                        Some(Ok(b)) => read.bytes = Some(b),
                        Some(Err(_)) => failed = true,
                        None => {}
                    }
                }
                let generation = p.generation;
                if failed {
                    flip.failed = Some(generation);
                    flip.pending = None;
                } else if p.reads.iter().all(|r| r.bytes.is_some()) {
                    spawn_worker(flip, generation);
                }
            }
        }
        let Some(g) = request else { return };
        let flip = &self.pipelines.flip;
        let busy = flip.pending.as_ref().is_some_and(|p| p.generation == g) || flip.computing == Some(g);
        // Not final yet (a render this frame started a compile): asked for again next frame.
        if busy || flip.status(g) != FlipStatus::Pending || !self.views_final(2) {
            return;
        }
        self.flip_record(device, encoder, g);
    }

    fn flip_record(&mut self, device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder, generation: u64) {
        let mut reads = Vec::with_capacity(2);
        for state in &self.views[..2] {
            let Some(target) = state.target.as_ref().filter(|t| t.format.block_copy_size(None) == Some(4)) else {
                return;
            };
            let (w, h) = (target.width, target.height);
            let row = padded(w);
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("shadelab FLIP readback"),
                size: u64::from(row) * u64::from(h),
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            encoder.copy_texture_to_buffer(
                target.color.as_image_copy(),
                wgpu::TexelCopyBufferInfo {
                    buffer: &buffer,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(row),
                        rows_per_image: Some(h),
                    },
                },
                wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
            );
            reads.push(Read { map: MapRead::new(buffer), size: [w, h], row, bytes: None });
        }
        // A newer request replaces older copies: their result would be stale.
        self.pipelines.flip.pending = Some(Pending { generation, started: false, reads });
    }

    /// Takes the worker's map: uploaded when it is still the latest asked for, else dropped.
    fn flip_collect(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) {
        let taken = self.pipelines.flip.result.lock().unwrap_or_else(PoisonError::into_inner).take();
        let Some((generation, map)) = taken else { return };
        let flip = &mut self.pipelines.flip;
        flip.computing = None;
        let stale = flip.pending.as_ref().is_some_and(|p| p.generation > generation);
        let Some(map) = map else {
            flip.failed = Some(generation);
            return;
        };
        if stale {
            return;
        }
        let view = crate::gpu::rgba8_texture_view(device, queue, "shadelab FLIP map", &map.to_image());
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadelab FLIP map"),
            layout: &self.pipelines.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: flip.uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&view) },
            ],
        });
        flip.shown = Some((generation, map.mean, group));
    }
}

/// ꟻLIP of the two reads on a thread of its own (a second or more on llvmpipe's machine at
/// full size: never in the frame).
fn spawn_worker(flip: &mut FlipState, generation: u64) {
    let Some(pending) = flip.pending.take() else { return };
    let images: Vec<Option<image::RgbaImage>> = pending
        .reads
        .into_iter()
        .map(|r| {
            let tight = 4 * r.size[0] as usize;
            let b = r.bytes?;
            let rows = b.chunks(r.row as usize).take(r.size[1] as usize).flat_map(|c| &c[..tight]).copied();
            image::RgbaImage::from_raw(r.size[0], r.size[1], rows.collect())
        })
        .collect();
    flip.computing = Some(generation);
    let result = Arc::clone(&flip.result);
    std::thread::spawn(move || {
        let map = match (&images[0], &images[1]) {
            // A panic in the C++ side's asserts must not leave the window waiting for ever.
            (Some(a), Some(b)) => std::panic::catch_unwind(|| crate::figure::flip_map(a, b)).ok().flatten(),
            _ => None,
        };
        *result.lock().unwrap_or_else(PoisonError::into_inner) = Some((generation, map));
    });
}

impl ShadelabApp {
    /// In the difference layout with ꟻLIP: which generation of the views this frame shows,
    /// whether the views have settled enough to ask for their map, and what is shown. The
    /// status is also kept in `compare.flip_status` for the overlay and tests.
    pub(super) fn flip_frame(&mut self, ui: &egui::Ui, size: [u32; 2]) -> Option<u64> {
        let on = self.effective_layout() == Some(WindowLayout::Difference)
            && self.compare.difference == DifferenceSpace::Flip;
        if !on {
            self.compare.flip_status = FlipStatus::Off;
            return None;
        }
        let key = FlipKey { views: [self.view(0), self.view(1)], size };
        if self.compare.flip_key.as_ref() != Some(&key) {
            self.compare.flip_key = Some(key);
            self.compare.flip_generation += 1;
        }
        let generation = self.compare.flip_generation;
        let status = self.render_state.as_ref().and_then(|rs| {
            let guard = rs.renderer.read();
            guard.callback_resources.get::<ViewportResources>().map(|r| r.pipelines.flip.status(generation))
        });
        self.compare.flip_status = status.unwrap_or(FlipStatus::Failed);
        let dragging = ui.ctx().dragged_id().is_some() || ui.input(|i| i.pointer.any_down());
        let settled = self.scale == 1 && !dragging && !self.compiling();
        if self.compare.flip_status == FlipStatus::Pending {
            // Come back for the map (or to ask for it once the drag is over).
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(30));
        }
        settled.then_some(generation)
    }
}

impl ShadelabApp {
    /// The difference layout's paint: the ꟻLIP map once it is made for these views, else
    /// the heat map (linear light while ꟻLIP is pending).
    pub(super) fn difference_paint(&self) -> super::composite::Paint {
        if matches!(self.compare.flip_status, FlipStatus::Shown { .. }) {
            return super::composite::Paint::Flip;
        }
        let space = match self.compare.difference {
            DifferenceSpace::Flip => DifferenceSpace::Linear,
            s => s,
        };
        super::composite::Paint::Difference {
            outputs: [self.view(0).output, self.view(1).output],
            full_scale: self.compare.full_scale[usize::from(space == DifferenceSpace::Codes)],
            space,
        }
    }
}
