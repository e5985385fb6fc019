//! The UI thread's own time per frame: from the moment egui takes the window's input to the
//! moment it hands the frame's shapes back, so egui's pass and the app's `ui` with all it
//! lays out, but not tessellation, painting or the wait for the next frame. An egui plugin,
//! because those two moments are egui's hooks around its `run` (eframe calls the app inside
//! it). The status file reports `ui_ms_p50` / `ui_ms_p95` over the last 300 frames (a frame
//! whose pass was discarded and run again counts both passes).

use std::sync::{Arc, Mutex};
use std::time::Instant;

use super::pace::FramePace;

/// The last frames' UI times, shared between the plugin and the app.
pub type UiTimes = Arc<Mutex<FramePace>>;

/// Times the root window's passes. A projector window's pass runs nested inside the root's
/// (an immediate viewport), so the hooks pair up as a stack and the root's time includes it.
struct UiClock {
    /// One entry per pass in progress: whether it is the root's, and when it started.
    passes: Vec<(bool, Instant)>,
    /// The root's passes so far in this frame (egui runs a second when one asks to discard).
    frame_ms: f64,
    times: UiTimes,
}

impl egui::Plugin for UiClock {
    fn debug_name(&self) -> &'static str {
        "shadelab ui clock"
    }

    fn input_hook(&mut self, _ctx: &egui::Context, input: &mut egui::RawInput) {
        self.passes.push((input.viewport_id == egui::ViewportId::ROOT, Instant::now()));
    }

    fn output_hook(&mut self, _ctx: &egui::Context, output: &mut egui::FullOutput) {
        let Some((true, start)) = self.passes.pop() else { return };
        self.frame_ms += start.elapsed().as_secs_f64() * 1e3;
        // Another pass of this frame follows (unless egui's pass limit stops it: then this
        // one is counted with the next frame's).
        if output.platform_output.requested_discard() {
            return;
        }
        if let Ok(mut times) = self.times.lock() {
            times.push(std::mem::take(&mut self.frame_ms));
        }
    }
}

/// Installs the clock in `ctx`; the returned handle reads its times.
pub fn install(ctx: &egui::Context) -> UiTimes {
    let times = UiTimes::default();
    ctx.add_plugin(UiClock { passes: Vec::new(), frame_ms: 0.0, times: Arc::clone(&times) });
    times
}
