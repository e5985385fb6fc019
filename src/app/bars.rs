//! The top bar, the status line and the status file the smoke test reads.

use super::*;

impl ShadelabApp {
    pub(super) fn status_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.label(format!("GPU: {}", self.adapter));
            ui.separator();
            let clock = self.report.lock().map(|r| r.clock).unwrap_or_default();
            match self.last_render_ms() {
                Some(ms) => ui.label(format!("viewport render {ms:.1} ms")),
                None => ui.label("viewport render –"),
            }
            .on_hover_text(format!("measured with {clock}, read back without waiting for the GPU"));
            if self.scale > 1 {
                ui.label(format!("(1/{} resolution while dragging)", self.scale));
            }
            if self.compiling() {
                ui.label("(general shader while the specialised one compiles)");
            }
            for w in self.warnings() {
                ui.separator();
                ui.colored_label(egui::Color32::from_rgb(255, 190, 60), format!("warning: {w}"));
            }
            let render_error = self.report.lock().ok().and_then(|r| r.error.clone());
            if let Some(e) = render_error {
                ui.separator();
                ui.colored_label(egui::Color32::from_rgb(255, 110, 110), format!("render error: {e}"));
            }
            if let Some(s) = &self.status {
                ui.separator();
                let color = if s.error { egui::Color32::from_rgb(255, 110, 110) } else { ui.visuals().text_color() };
                ui.colored_label(color, &s.text);
            }
        });
    }

    pub(super) fn top_bar_ui(&mut self, ui: &mut egui::Ui) {
        // Wrapped: at a large UI scale the bar takes two rows rather than losing its right end.
        ui.horizontal_wrapped(|ui| {
            ui.strong("shadelab");
            ui.separator();
            ui.toggle_value(&mut self.shader.show, "Shaders…");
            let current = self.preset.clone().unwrap_or_else(|| "(custom)".into());
            egui::ComboBox::from_label("Preset").selected_text(current).show_ui(ui, |ui| {
                for name in presets::all_names() {
                    if ui
                        .selectable_label(self.preset.as_deref() == Some(name), name)
                        .on_hover_text(presets::description(name))
                        .clicked()
                    {
                        self.apply_preset(name);
                    }
                }
            });
            if self.view_count() > 1 {
                ui.separator();
                ui.label("View");
                compare::selector_ui(self, ui);
            }
            if ui.button("Reset to preset").on_hover_text("Back to the chosen preset's settings").clicked() {
                let name = self.preset.clone().unwrap_or_else(|| "default".into());
                self.apply_preset(&name);
            }
            ui.separator();
            if ui.button("Export…").on_hover_text("Save the viewport or the window as PNG (Ctrl+S)").clicked() {
                self.show_export = !self.show_export;
            }
            if ui
                .button("Presentation")
                .on_hover_text("Viewport fills the window, formulas overlaid large (F11)")
                .clicked()
            {
                self.presentation = true;
            }
            if ui.button("Keys").on_hover_text("All keyboard shortcuts (F1 or ?)").clicked() {
                self.show_keys = !self.show_keys;
            }
            ui.separator();
            ui.label("UI scale");
            let r = ui
                .add(egui::Slider::new(&mut self.ui_scale, 0.75..=2.5).step_by(0.05))
                .on_hover_text("Size of the panels' text and widgets (for projectors)");
            if r.drag_stopped() || (r.changed() && !r.dragged()) {
                ui.ctx().set_zoom_factor(self.ui_scale);
            }
        });
    }

    /// For the smoke test: the viewport's rectangle in physical pixels and the render count.
    pub(super) fn write_status_file(&mut self, ctx: &egui::Context) {
        if self.status_file.is_none() {
            return;
        }
        self.frames += 1;
        self.pace.frame(std::time::Instant::now());
        let (ms, compiling) = (self.last_render_ms().unwrap_or(0.0), u8::from(self.compiling()));
        let p = |q| self.pace.percentile(q).unwrap_or(0.0);
        let prepare = self.report.lock().map(|r| r.prepare.clone()).unwrap_or_default();
        let pp = |q| prepare.percentile(q).unwrap_or(0.0);
        let rest = format!(
            "views {}\nrenders {}\nframes {}\nrender_ms {ms:.2}\nscale {}\ncompiling {compiling}\nframe_ms_p50 {:.2}\nframe_ms_p95 {:.2}\n\
             prepare_ms_p50 {:.2}\nprepare_ms_p95 {:.2}\n{}\n",
            self.view_count(),
            self.viewport_renders(),
            self.frames,
            self.scale,
            p(0.5),
            p(0.95),
            pp(0.5),
            pp(0.95),
            self.shader.status_line(),
        );
        let widget = self.watched_widget(ctx);
        let text = match self.viewport_px {
            Some([x, y, w, h]) => format!("viewport {x} {y} {w} {h}\n{rest}"),
            None => format!("viewport none\n{rest}"),
        } + &widget
            + &self.lecture_status_line();
        let Some((path, last)) = &mut self.status_file else { return };
        if *last == text {
            return;
        }
        // Each write is synced (~8 ms on this machine's disk, on the UI thread): a change in
        // the frame counters alone is written at most every STATUS_EVERY, the rest at once.
        let counters = |t: &str| t.lines().filter(|l| !COUNTERS.iter().any(|c| l.starts_with(c))).collect::<String>();
        let wait = STATUS_EVERY.saturating_sub(self.status_written.elapsed());
        if !wait.is_zero() && counters(last) == counters(&text) {
            ctx.request_repaint_after(wait);
            return;
        }
        if crate::files::write_bytes(path.as_path(), text.as_bytes()).is_ok() {
            (*last, self.status_written) = (text, std::time::Instant::now());
        }
    }
}

/// The status file's lines that change with every frame (see `write_status_file`).
const COUNTERS: [&str; 3] = ["frames ", "frame_ms_", "prepare_ms_"];
const STATUS_EVERY: std::time::Duration = std::time::Duration::from_millis(250);

/// `SHADELAB_STATUS_WIDGET=PATH` (a control's params path, e.g. `specular.blinn_exponent`):
/// the status file gives that control's rectangle, `widget PATH X Y W H` in physical pixels,
/// so that a script can drag it with xdotool (`scripts/measure-drag --slider PATH`). A
/// slider's rail is the rectangle's left `slider_width` (100 points).
fn watched_id() -> egui::Id {
    egui::Id::unique("shadelab status widget")
}

/// Called for every marked control (`lecture_ui::Mark`): keeps the watched one's rectangle.
pub(super) fn watch_widget(ui: &egui::Ui, rect: egui::Rect, path: &str) {
    let watched: Option<std::sync::Arc<String>> = ui.data(|d| d.get_temp(watched_id()));
    if watched.is_some_and(|w| *w == path) {
        ui.data_mut(|d| d.insert_temp(watched_id().with("rect"), rect));
    }
}

impl ShadelabApp {
    /// The status file's `widget` line (empty unless `SHADELAB_STATUS_WIDGET` is set).
    fn watched_widget(&self, ctx: &egui::Context) -> String {
        let Some(path) = self.status_widget.as_ref() else { return String::new() };
        ctx.data_mut(|d| d.insert_temp(watched_id(), std::sync::Arc::new(path.clone())));
        let Some(r) = ctx.data(|d| d.get_temp::<egui::Rect>(watched_id().with("rect"))) else { return String::new() };
        let ppp = ctx.pixels_per_point();
        let px = |v: f32| (v * ppp).round() as i64;
        format!("widget {path} {} {} {} {}\n", px(r.min.x), px(r.min.y), px(r.width()), px(r.height()))
    }
}
