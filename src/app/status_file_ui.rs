//! The app's side of the status file: what the window writes for scripts and tests.

use super::ShadelabApp;
use super::status_file::{COUNTERS, STATUS_EVERY, watched_id};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

impl ShadelabApp {
    /// Writes the status file to `path` from now on, as `SHADELAB_STATUS_FILE` does (tests:
    /// the variable is read once at start, and setting it would race the other tests).
    pub fn set_status_file(&mut self, path: PathBuf) {
        self.window.status_file.target = Some((path, String::new()));
    }

    /// Waits until the status file has what the frames so far wrote (its own thread writes it).
    pub fn flush_status_file(&self) {
        self.window.status_file.flush();
    }

    /// For the smoke test: the viewport's rectangle in physical pixels and the render count.
    /// `busy_s`: eframe's time for the last frame on the UI thread, less its present.
    pub(super) fn write_status_file(&mut self, ctx: &egui::Context, busy_s: Option<f32>) {
        if self.window.status_file.target.is_none() {
            return;
        }
        self.window.status_file.frames += 1;
        self.window.status_file.pace.frame(Instant::now());
        if let Some(s) = busy_s {
            self.window.status_file.busy.push(f64::from(s) * 1e3);
        }
        let quantiles = |pace: &super::pace::FramePace| [0.5, 0.95].map(|q| pace.percentile(q).unwrap_or(0.0));
        let [u50, u95] = self.window.status_file.ui.lock().map(|t| quantiles(&t)).unwrap_or_default();
        let [b50, b95] = quantiles(&self.window.status_file.busy);
        let times = format!("ui_ms_p50 {u50:.2}\nui_ms_p95 {u95:.2}\nbusy_ms_p50 {b50:.2}\nbusy_ms_p95 {b95:.2}\n");
        let (ms, compiling) = (self.last_render_ms().unwrap_or(0.0), u8::from(self.compiling()));
        let p = |q| self.window.status_file.pace.percentile(q).unwrap_or(0.0);
        let prepare = self.viewport.paint.report(|r| r.prepare.clone());
        let pp = |q| prepare.percentile(q).unwrap_or(0.0);
        let (reload, reloads) = self.viewport.paint.report(|r| (r.shader_reload.clone(), r.shader_reloads));
        let rp = |q| reload.percentile(q).unwrap_or(0.0);
        let rest = format!(
            "views {}\nrenders {}\nframes {}\nrender_ms {ms:.2}\nscale {}\ncompiling {compiling}\nframe_ms_p50 {:.2}\nframe_ms_p95 {:.2}\n\
             prepare_ms_p50 {:.2}\nprepare_ms_p95 {:.2}\n{}\nshader_reload_ms_p50 {:.2}\nshader_reload_ms_p95 {:.2}\n\
             shader_reload_count {reloads}\nexercise_verdict_ms_p50 {:.2}\nexercise_verdict_ms_p95 {:.2}\n\
             exercise_verdict_count {}\n{times}",
            self.view_count(),
            self.viewport_renders(),
            self.window.status_file.frames,
            self.viewport.scale,
            p(0.5),
            p(0.95),
            pp(0.5),
            pp(0.95),
            // After the `shader` line: a reader that takes the first line starting "shader"
            // still finds it.
            self.shader.status_line(),
            rp(0.5),
            rp(0.95),
            self.exercises.verdict_ms.percentile(0.5).unwrap_or(0.0),
            self.exercises.verdict_ms.percentile(0.95).unwrap_or(0.0),
            self.exercises.verdicts_timed,
        );
        let widget = self.watched_widget(ctx);
        let text = match self.viewport.viewport_px {
            Some([x, y, w, h]) => format!("viewport {x} {y} {w} {h}\n{rest}"),
            None => format!("viewport none\n{rest}"),
        } + &widget
            + &self.lecture_status_line()
            + &self.projector.status_line()
            + &self.inspector_status_line(ctx);
        let file = &mut self.window.status_file;
        let Some((path, last)) = &file.target else { return };
        if *last == text {
            return;
        }
        // Each write is synced (on the writer thread): a change in the frame counters alone
        // is written at most every STATUS_EVERY, the rest at once.
        let counters = |t: &str| t.lines().filter(|l| !COUNTERS.iter().any(|c| l.starts_with(c))).collect::<String>();
        let wait = STATUS_EVERY.saturating_sub(file.written.elapsed());
        if !wait.is_zero() && counters(last) == counters(&text) {
            ctx.request_repaint_after(wait);
            return;
        }
        let path = path.clone();
        if file.send(path.clone(), text.clone()) {
            file.target = Some((path, text));
            file.written = Instant::now();
        }
    }
}

impl ShadelabApp {
    /// The status file's `widget` line (empty unless `SHADELAB_STATUS_WIDGET` is set).
    fn watched_widget(&self, ctx: &egui::Context) -> String {
        let Some(path) = self.window.status_file.widget.as_ref() else { return String::new() };
        ctx.data_mut(|d| d.insert_temp(watched_id(), Arc::new(path.clone())));
        let Some(r) = ctx.data(|d| d.get_temp::<egui::Rect>(watched_id().with("rect"))) else { return String::new() };
        let ppp = ctx.pixels_per_point();
        let px = |v: f32| (v * ppp).round() as i64;
        format!("widget {path} {} {} {} {}\n", px(r.min.x), px(r.min.y), px(r.width()), px(r.height()))
    }
}
