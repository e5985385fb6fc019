//! `bench --preset NAME --window`: a window of exactly the asked size showing only the
//! viewport, repainting as fast as it can with vsync off (`PresentMode::AutoNoVsync`), its
//! own loop as a sample program has (winit directly: no egui in the frame). Each frame is
//! rendered through `Renderer::encode_view` straight into the surface texture (the surface
//! offers an 8-bit RGBA/BGRA format, so no intermediate target and blit are needed), or, on
//! a software rasteriser, presented by the CPU ([`super::soft_present`]).

use std::sync::Arc;

use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

use super::error::PresetBenchError;
use super::preset::{FrameClock, FrameStats, Present, PresetBench};
use super::soft_present::SoftPresenter;
use crate::gpu::RenderError;
use crate::gpu::{GpuContext, RenderTarget, Renderer, View, color_format};

/// Runs the window loop until the measurement is done (or the window is closed).
pub fn run(bench: &PresetBench, ctx: &GpuContext, renderer: &mut Renderer) -> Result<FrameStats, PresetBenchError> {
    let event_loop = EventLoop::new().map_err(|e| PresetBenchError::Window(e.to_string()))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App { bench, ctx, renderer, state: None, clock: FrameClock::new(bench.seconds), outcome: None };
    event_loop.run_app(&mut app).map_err(|e| PresetBenchError::Window(e.to_string()))?;
    match app.outcome {
        Some(Err(e)) => Err(e),
        _ => {
            let present = bench.present.resolve(ctx.adapter.get_info().device_type);
            let stats = app.clock.stats().ok_or(PresetBenchError::NoFrames(bench.seconds))?;
            Ok(FrameStats { present: Some(present), ..stats })
        }
    }
}

struct App<'a> {
    bench: &'a PresetBench,
    ctx: &'a GpuContext,
    renderer: &'a mut Renderer,
    state: Option<WindowState>,
    clock: FrameClock,
    /// Set when the loop ends: done, or the error that ended it.
    outcome: Option<Result<(), PresetBenchError>>,
}

enum WindowState {
    Surface(SurfaceState),
    Software(SoftPresenter),
}

struct SurfaceState {
    // The surface borrows the window through the Arc; declared first so it drops first.
    surface: wgpu::Surface<'static>,
    window: Arc<Window>,
    target: RenderTarget,
    slot: crate::gpu::ViewSlot,
    last: Option<wgpu::SubmissionIndex>,
}

impl App<'_> {
    fn finish(&mut self, event_loop: &ActiveEventLoop, outcome: Result<(), PresetBenchError>) {
        self.outcome.get_or_insert(outcome);
        event_loop.exit();
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<WindowState, PresetBenchError> {
        let (w, h) = (self.bench.width, self.bench.height);
        let attributes = Window::default_attributes()
            .with_title(format!("shadelab bench --preset {}", self.bench.name))
            .with_inner_size(PhysicalSize::new(w, h))
            .with_resizable(false);
        let window =
            Arc::new(event_loop.create_window(attributes).map_err(|e| PresetBenchError::Window(e.to_string()))?);
        let size = window.inner_size();
        if (size.width, size.height) != (w, h) {
            return Err(PresetBenchError::Window(format!(
                "the window is {}x{}, not the asked {w}x{h} (a window manager or scale factor changed it)",
                size.width, size.height
            )));
        }
        if self.bench.present.resolve(self.ctx.adapter.get_info().device_type) == Present::Software {
            return Ok(WindowState::Software(SoftPresenter::new(self.renderer, window, &self.bench.params)?));
        }
        let surface =
            self.ctx.instance.create_surface(window.clone()).map_err(|e| PresetBenchError::Window(e.to_string()))?;
        let caps = surface.get_capabilities(&self.ctx.adapter);
        let wanted = color_format(self.bench.params.output.target);
        let (format, view_format) = surface_format(&caps.formats, wanted).ok_or_else(|| {
            PresetBenchError::Window(format!("the surface offers no 8-bit RGBA or BGRA format ({:?})", caps.formats))
        })?;
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: w,
            height: h,
            present_mode: wgpu::PresentMode::AutoNoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![view_format, view_format.remove_srgb_suffix()],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&self.ctx.device, &config);
        let target = RenderTarget::with_samples(&self.ctx.device, w, h, view_format, self.bench.params.quality.msaa);
        Ok(WindowState::Surface(SurfaceState { surface, window, target, slot: self.renderer.view_slot(), last: None }))
    }

    /// One frame: acquire, render through the one render path, submit, present; true once
    /// the measurement is done.
    fn frame(&mut self) -> Result<bool, PresetBenchError> {
        let state = match self.state.as_mut() {
            None => return Ok(false),
            Some(WindowState::Software(soft)) => {
                let shown = soft.frame(self.renderer, &self.bench.params, self.bench.wait)?;
                return Ok(shown.is_some_and(|specialised| self.clock.tick(specialised)));
            }
            Some(WindowState::Surface(state)) => state,
        };
        let texture = match state.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            // Not drawn this time: nothing to count; the next iteration tries again.
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => return Ok(false),
            other => return Err(PresetBenchError::Window(format!("the surface was lost ({other:?})"))),
        };
        state.target.set_color(texture.texture.clone());
        let device = self.renderer.device().clone();
        let mut encoder = device.create_command_encoder(&Default::default());
        let encoded =
            self.renderer.encode_view(&mut encoder, &View::new(&self.bench.params, &state.target), &mut state.slot)?;
        let queue = self.renderer.queue();
        let index = queue.submit([encoder.finish()]);
        state.window.pre_present_notify();
        queue.present(texture);
        if self.bench.wait {
            device
                .poll(wgpu::PollType::Wait { submission_index: Some(index), timeout: None })
                .map_err(RenderError::from)?;
        } else {
            // The swapchain (frame latency 2) bounds the frames in flight.
            state.last = Some(index);
        }
        Ok(self.clock.tick(encoded.specialised))
    }
}

impl ApplicationHandler for App<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.state.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(state) => self.state = Some(state),
            Err(e) => self.finish(event_loop, Err(e)),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if matches!(event, WindowEvent::CloseRequested | WindowEvent::Destroyed) {
            self.finish(event_loop, Ok(()));
        }
    }

    // Rendered here, after each round of events, as a sample's `while` loop does after
    // glfwPollEvents: no redraw request round trip.
    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if self.outcome.is_some() {
            return;
        }
        match self.frame() {
            Ok(true) => self.finish(event_loop, Ok(())),
            Ok(false) => {}
            Err(e) => self.finish(event_loop, Err(e)),
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        // Everything submitted finishes before the surface goes.
        match self.state.take() {
            Some(WindowState::Surface(SurfaceState { last: Some(index), .. })) => {
                let _ = self.ctx.device.poll(wgpu::PollType::Wait { submission_index: Some(index), timeout: None });
            }
            Some(WindowState::Software(mut soft)) => soft.finish(&self.ctx.device),
            _ => {}
        }
    }
}

/// The surface format and the view format to render through: an 8-bit RGBA or BGRA format
/// of the surface, viewed as sRGB or not as `wanted` is (the pipeline's target format).
pub fn surface_format(
    offered: &[wgpu::TextureFormat],
    wanted: wgpu::TextureFormat,
) -> Option<(wgpu::TextureFormat, wgpu::TextureFormat)> {
    use wgpu::TextureFormat::{Bgra8Unorm, Rgba8Unorm};
    let plain = |f: &wgpu::TextureFormat| matches!(f.remove_srgb_suffix(), Bgra8Unorm | Rgba8Unorm);
    // The surface's own format when it already matches: no view format needed.
    let best = offered.iter().filter(|f| plain(f)).min_by_key(|f| f.is_srgb() != wanted.is_srgb())?;
    let view = if wanted.is_srgb() { best.add_srgb_suffix() } else { best.remove_srgb_suffix() };
    Some((*best, view))
}

#[cfg(test)]
mod tests {
    use super::surface_format;
    use wgpu::TextureFormat::*;

    #[test]
    fn the_surface_format_matches_the_target_encoding() {
        assert_eq!(surface_format(&[Bgra8UnormSrgb, Bgra8Unorm], Rgba8Unorm), Some((Bgra8Unorm, Bgra8Unorm)));
        assert_eq!(surface_format(&[Bgra8UnormSrgb], Rgba8Unorm), Some((Bgra8UnormSrgb, Bgra8Unorm)));
        assert_eq!(
            surface_format(&[Bgra8Unorm, Bgra8UnormSrgb], Rgba8UnormSrgb),
            Some((Bgra8UnormSrgb, Bgra8UnormSrgb))
        );
        assert_eq!(surface_format(&[Rgb10a2Unorm], Rgba8Unorm), None);
    }
}
