//! Timing one configuration's render passes: GPU timestamps where the adapter has them.

use std::time::Instant;

use crate::gpu::RenderError;
use crate::gpu::{PassTimer, RenderTarget, Renderer, View};
use crate::scene::Params;

/// How render passes are timed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clock {
    /// GPU timestamps written at the start and end of the pass.
    GpuTimestamps,
    /// Wall time around a submit that is waited for.
    WallTime,
}

impl Clock {
    pub fn of(device: &wgpu::Device) -> Self {
        if device.features().contains(wgpu::Features::TIMESTAMP_QUERY) { Clock::GpuTimestamps } else { Clock::WallTime }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Clock::GpuTimestamps => "GPU timestamp queries around the render pass",
            Clock::WallTime => "wall time around a synchronised submit (no timestamp queries on this adapter)",
        }
    }
}

/// Times `frames` render passes of `params` into `target`, returning each in milliseconds:
/// GPU timestamps where the adapter has them, else wall time around a waited-for submit.
pub fn time_frames(
    renderer: &mut Renderer,
    params: &Params,
    target: &RenderTarget,
    frames: usize,
) -> Result<Vec<f64>, RenderError> {
    let device = renderer.device().clone();
    let queue = renderer.queue().clone();
    let mut timer = PassTimer::new(&device, &queue);
    let mut slot = renderer.view_slot();
    // Capped: `frames` comes from the command line.
    let mut times = Vec::with_capacity(frames.min(1024));
    for _ in 0..frames {
        let mut encoder = device.create_command_encoder(&Default::default());
        let timestamps = timer.as_mut().and_then(PassTimer::writes);
        renderer.encode_view(&mut encoder, &View { timestamps, ..View::new(params, target) }, &mut slot)?;
        if let Some(t) = timer.as_mut() {
            t.record(&mut encoder);
        }
        let commands = encoder.finish();
        let start = Instant::now();
        let index = queue.submit([commands]);
        device.poll(wgpu::PollType::Wait { submission_index: Some(index), timeout: None })?;
        let wall = start.elapsed().as_secs_f64() * 1e3;
        match timer.as_mut() {
            Some(t) => times.extend(t.wait(&device)?),
            None => times.push(wall),
        }
    }
    Ok(times)
}
