//! ꟻLIP's GPU half: a late readback of views A and B (recorded behind their passes in
//! egui's encoder, mapped on a later frame after egui's submit, taken with a try), ꟻLIP on a
//! worker thread, and its magma map uploaded to be composited like a view. A result for
//! views that changed meanwhile is dropped.

use std::sync::{Arc, Mutex, PoisonError};

use super::types::{CompositeUniform, uniform_buffer};
use crate::figure::FlipMap;
use crate::gpu::{MapRead, RenderTarget};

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
        let uniform = uniform_buffer(device, std::mem::size_of::<CompositeUniform>());
        Self { pending: None, computing: None, result: Arc::default(), shown: None, failed: None, uniform }
    }

    pub(super) fn uniform(&self) -> &wgpu::Buffer {
        &self.uniform
    }

    pub(super) fn bind_group(&self) -> Option<&wgpu::BindGroup> {
        self.shown.as_ref().map(|(_, _, g)| g)
    }

    pub(super) fn status(&self, generation: u64) -> FlipStatus {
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

impl FlipState {
    /// Once per frame after the views are recorded: moves the map along (collect, start,
    /// take, hand to the worker, upload into a bind group of `layout`).
    pub(super) fn advance(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, layout: &wgpu::BindGroupLayout) {
        let _ = device.poll(wgpu::PollType::Poll);
        self.collect(device, queue, layout);
        let Some(p) = &mut self.pending else { return };
        if !p.started {
            // The encoder the copies were recorded in has been submitted since.
            p.reads.iter_mut().for_each(|r| r.map.start());
            p.started = true;
            return;
        }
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
            self.failed = Some(generation);
            self.pending = None;
        } else if p.reads.iter().all(|r| r.bytes.is_some()) {
            spawn_worker(self, generation);
        }
    }

    /// Whether `request` names a generation neither shown, failed nor under way: its copies
    /// are to be recorded (once the views are final).
    pub(super) fn wants(&self, request: Option<u64>) -> Option<u64> {
        let g = request?;
        let busy = self.pending.as_ref().is_some_and(|p| p.generation == g) || self.computing == Some(g);
        (!busy && self.status(g) == FlipStatus::Pending).then_some(g)
    }

    /// Records the copies of views A and B (`targets`) behind their passes; nothing when one
    /// is missing or not 4 bytes a texel.
    pub(super) fn record(
        &mut self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        generation: u64,
        targets: [Option<&RenderTarget>; 2],
    ) {
        let mut reads = Vec::with_capacity(2);
        for target in targets {
            let Some(target) = target.filter(|t| t.format.block_copy_size(None) == Some(4)) else {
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
        self.pending = Some(Pending { generation, started: false, reads });
    }

    /// Takes the worker's map: uploaded when it is still the latest asked for, else dropped.
    fn collect(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, layout: &wgpu::BindGroupLayout) {
        let taken = self.result.lock().unwrap_or_else(PoisonError::into_inner).take();
        let Some((generation, map)) = taken else { return };
        self.computing = None;
        let stale = self.pending.as_ref().is_some_and(|p| p.generation > generation);
        let Some(map) = map else {
            self.failed = Some(generation);
            return;
        };
        if stale {
            return;
        }
        let view = crate::gpu::rgba8_texture_view(device, queue, "shadelab FLIP map", &map.to_image());
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadelab FLIP map"),
            layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&view) },
            ],
        });
        self.shown = Some((generation, map.mean, group));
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
