//! Timing one configuration's render passes: GPU timestamps where the adapter has them.

use std::time::Instant;

use crate::error::RenderError;
use crate::gpu::{RenderTarget, Renderer, Tile};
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
    let clock = Clock::of(&device);
    let query = (clock == Clock::GpuTimestamps).then(|| {
        let set = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("shadelab bench"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let resolve = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamps"),
            size: 16,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let read = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamps readback"),
            size: 16,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        (set, resolve, read)
    });
    renderer.timestamps = query.as_ref().map(|(set, ..)| set.clone());
    let period_ms = f64::from(queue.get_timestamp_period()) * 1e-6;
    // Capped: `frames` comes from the command line.
    let mut times = Vec::with_capacity(frames.min(1024));
    let result = (|| {
        for _ in 0..frames {
            let mut encoder = device.create_command_encoder(&Default::default());
            renderer.encode(&mut encoder, params, target, Tile::whole(target.width, target.height))?;
            if let Some((set, resolve, read)) = &query {
                encoder.resolve_query_set(set, 0..2, resolve, 0);
                encoder.copy_buffer_to_buffer(resolve, 0, read, 0, 16);
            }
            let commands = encoder.finish();
            let start = Instant::now();
            let index = queue.submit([commands]);
            device
                .poll(wgpu::PollType::Wait { submission_index: Some(index), timeout: None })
                .map_err(|e| RenderError::Readback(e.to_string()))?;
            let wall = start.elapsed().as_secs_f64() * 1e3;
            match &query {
                Some((_, _, read)) => {
                    let slice = read.slice(..);
                    slice.map_async(wgpu::MapMode::Read, |_| {});
                    device
                        .poll(wgpu::PollType::wait_indefinitely())
                        .map_err(|e| RenderError::Readback(e.to_string()))?;
                    let ticks: [u64; 2] = {
                        let view = slice.get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?;
                        let t: &[u64] = bytemuck::cast_slice(&view);
                        [t[0], t[1]]
                    };
                    read.unmap();
                    times.push(ticks[1].saturating_sub(ticks[0]) as f64 * period_ms);
                }
                None => times.push(wall),
            }
        }
        Ok(())
    })();
    renderer.timestamps = None;
    result.map(|()| times)
}
