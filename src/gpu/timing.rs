//! How long render passes take on the GPU, without ever waiting for it: timestamps written
//! around the pass, resolved in the same encoder into one of a few buffers, mapped after
//! the submit and read a frame or two later. Where the adapter has no timestamp queries,
//! the time from encoding to the queue's "work done" callback stands in (an upper bound).

use std::sync::{Arc, Mutex, PoisonError};
use std::time::Instant;

use super::error::RenderError;
use super::readback::{MapRead, timestamp_buffer};

/// Readbacks in flight at once: a frame records, the next maps, the one after reads.
const RING: usize = 3;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    Free,
    /// Written by an encoder that may not be submitted yet.
    Recorded,
    Mapping,
}

struct Slot {
    read: MapRead,
    stage: Stage,
}

/// GPU timestamps around render passes, read back without waiting.
pub struct PassTimer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    slots: Vec<Slot>,
    period_ms: f64,
    /// Whether the next pass's timestamps have a free slot to go to.
    armed: bool,
}

impl PassTimer {
    /// `None` where the device has no `TIMESTAMP_QUERY`.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<Self> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let set = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("shadelab pass timer"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let resolve = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadelab timestamps"),
            size: 16,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let slots = (0..RING).map(|_| Slot { read: timestamp_buffer(device), stage: Stage::Free }).collect();
        let period_ms = f64::from(queue.get_timestamp_period()) * 1e-6;
        Some(Self { set, resolve, slots, period_ms, armed: false })
    }

    /// The timestamp writes for the next pass, or `None` when every slot is in flight (that
    /// pass goes untimed rather than waiting).
    pub fn writes(&mut self) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        self.armed = self.slots.iter().any(|s| s.stage == Stage::Free);
        self.armed.then_some(wgpu::RenderPassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        })
    }

    /// After the pass that used [`Self::writes`], in the same encoder: resolves its
    /// timestamps into a free slot.
    pub fn record(&mut self, encoder: &mut wgpu::CommandEncoder) {
        if !std::mem::take(&mut self.armed) {
            return;
        }
        let Some(slot) = self.slots.iter_mut().find(|s| s.stage == Stage::Free) else { return };
        encoder.resolve_query_set(&self.set, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, slot.read.buffer(), 0, 16);
        slot.stage = Stage::Recorded;
    }

    /// The pass that [`Self::writes`] was for was not recorded.
    pub fn cancel(&mut self) {
        self.armed = false;
    }

    /// Every recorded encoder has been submitted: start mapping their slots.
    pub fn submitted(&mut self) {
        for slot in self.slots.iter_mut().filter(|s| s.stage == Stage::Recorded) {
            slot.read.start();
            slot.stage = Stage::Mapping;
        }
    }

    /// The passes whose timestamps are back, in milliseconds; never waits (the callbacks run
    /// in the caller's non-blocking `device.poll`).
    pub fn collect(&mut self) -> Vec<f64> {
        let mut out = Vec::new();
        for slot in self.slots.iter_mut().filter(|s| s.stage == Stage::Mapping) {
            let Some(bytes) = slot.read.try_take() else { continue };
            slot.stage = Stage::Free;
            if let Ok(bytes) = bytes
                && let Some(ms) = pass_ms(&bytes, self.period_ms)
            {
                out.push(ms);
            }
        }
        out
    }

    /// Waits for every submitted pass (the benchmark, which waits anyway).
    pub fn wait(&mut self, device: &wgpu::Device) -> Result<Vec<f64>, RenderError> {
        self.submitted();
        let mut out = Vec::new();
        for slot in self.slots.iter_mut().filter(|s| s.stage == Stage::Mapping) {
            let bytes = slot.read.wait(device)?;
            slot.stage = Stage::Free;
            out.extend(pass_ms(&bytes, self.period_ms));
        }
        Ok(out)
    }

    /// Whether a time is still on its way back.
    pub fn pending(&self) -> bool {
        self.slots.iter().any(|s| s.stage != Stage::Free)
    }
}

/// End minus begin; `None` for a pair that cannot be a pass (never written, or reordered).
fn pass_ms(bytes: &[u8], period_ms: f64) -> Option<f64> {
    let ticks: [u64; 2] =
        [bytes.get(0..8)?.try_into().ok()?, bytes.get(8..16)?.try_into().ok()?].map(u64::from_le_bytes);
    (ticks[1] > ticks[0] && ticks[0] != 0).then(|| (ticks[1] - ticks[0]) as f64 * period_ms)
}

/// Without timestamp queries: encoding to "the queue finished this work", as seen by the
/// CPU. Covers the whole frame's GPU work, so it is an upper bound of the render's time.
#[derive(Default)]
pub struct WorkDoneTimer {
    encoded: Option<Instant>,
    waiting: Option<(Instant, Arc<Mutex<Option<Instant>>>)>,
}

impl WorkDoneTimer {
    /// A render was encoded now (into a frame that is submitted later).
    pub fn record(&mut self) {
        self.encoded = Some(Instant::now());
    }

    /// The frame with the last `record` has been submitted: ask the queue to say when its
    /// work is done.
    pub fn submitted(&mut self, queue: &wgpu::Queue) {
        let Some(start) = self.encoded.take() else { return };
        let done = Arc::new(Mutex::new(None));
        let flag = Arc::clone(&done);
        queue.on_submitted_work_done(move || {
            *flag.lock().unwrap_or_else(PoisonError::into_inner) = Some(Instant::now());
        });
        self.waiting = Some((start, done));
    }

    /// The time once the callback has run (in the caller's non-blocking poll).
    pub fn collect(&mut self) -> Option<f64> {
        let (start, done) = self.waiting.as_ref()?;
        let end = (*done.lock().unwrap_or_else(PoisonError::into_inner))?;
        let ms = end.duration_since(*start).as_secs_f64() * 1e3;
        self.waiting = None;
        Some(ms)
    }

    pub fn pending(&self) -> bool {
        self.encoded.is_some() || self.waiting.is_some()
    }
}

/// The window's clock: GPU timestamps where the device has them, else [`WorkDoneTimer`].
pub enum FrameTimer {
    Gpu(PassTimer),
    WorkDone(WorkDoneTimer),
}

impl FrameTimer {
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        PassTimer::new(device, queue).map_or_else(|| Self::WorkDone(WorkDoneTimer::default()), Self::Gpu)
    }

    /// "GPU timestamps" or "CPU, to work done": what the status line's time means.
    pub fn describe(&self) -> &'static str {
        match self {
            Self::Gpu(_) => "GPU timestamps",
            Self::WorkDone(_) => "CPU, encode to work done",
        }
    }

    /// Once per frame, before encoding: everything recorded earlier has been submitted. Polls
    /// the device without waiting and returns the newest finished render time.
    pub fn begin_frame(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> Option<f64> {
        match self {
            Self::Gpu(t) => t.submitted(),
            Self::WorkDone(t) => t.submitted(queue),
        }
        // Non-blocking: runs the map and work-done callbacks that are due.
        let _ = device.poll(wgpu::PollType::Poll);
        match self {
            Self::Gpu(t) => t.collect().last().copied(),
            Self::WorkDone(t) => t.collect(),
        }
    }

    pub fn pending(&self) -> bool {
        match self {
            Self::Gpu(t) => t.pending(),
            Self::WorkDone(t) => t.pending(),
        }
    }
}
