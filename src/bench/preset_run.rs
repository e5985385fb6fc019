//! Runs a preset's bench: headless here, in a window through [`super::window`]. Apart from
//! the bench's types ([`super::preset`]) so that the window loop can use them.

use std::collections::VecDeque;

use super::error::PresetBenchError;
use super::preset::{FrameClock, FrameStats, MAX_IN_FLIGHT, PresetBench};
use crate::gpu::{RenderError, RenderTarget, Renderer, View, color_format};

impl PresetBench {
    /// Runs the bench in the mode asked for, with these shaders (`--shader-dir`).
    pub fn run(&self, shaders: &crate::gpu::ShaderSet) -> Result<FrameStats, PresetBenchError> {
        self.params.validate()?;
        crate::scene::check_size(self.width, self.height)?;
        let ctx = crate::gpu::GpuContext::headless()?;
        super::check_size(&ctx.device, self.width, self.height)?;
        let mut renderer = Renderer::with_shaders(&ctx.device, &ctx.queue, shaders)?;
        if self.window { super::window::run(self, &ctx, &mut renderer) } else { self.headless(&mut renderer) }
    }

    /// Renders into one target through `Renderer::encode_view`, no readback.
    fn headless(&self, renderer: &mut Renderer) -> Result<FrameStats, PresetBenchError> {
        let device = renderer.device().clone();
        let queue = renderer.queue().clone();
        let format = color_format(self.params.output.target);
        let target = RenderTarget::with_samples(&device, self.width, self.height, format, self.params.quality.msaa);
        let mut slot = renderer.view_slot();
        let mut clock = FrameClock::new(self.seconds);
        let mut in_flight = VecDeque::with_capacity(MAX_IN_FLIGHT + 1);
        loop {
            let mut encoder = device.create_command_encoder(&Default::default());
            let encoded = renderer.encode_view(&mut encoder, &View::new(&self.params, &target), &mut slot)?;
            let index = queue.submit([encoder.finish()]);
            in_flight.push_back(index);
            // With wait: this frame's completion; without: only the one beyond the limit.
            while in_flight.len() > if self.wait { 0 } else { MAX_IN_FLIGHT } {
                let Some(oldest) = in_flight.pop_front() else { break };
                device
                    .poll(wgpu::PollType::Wait { submission_index: Some(oldest), timeout: None })
                    .map_err(RenderError::from)?;
            }
            if clock.tick(encoded.specialised) {
                break;
            }
        }
        for index in in_flight {
            device
                .poll(wgpu::PollType::Wait { submission_index: Some(index), timeout: None })
                .map_err(RenderError::from)?;
        }
        clock.stats().ok_or(PresetBenchError::NoFrames(self.seconds))
    }
}
