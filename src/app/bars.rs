//! The top bar, the status line and the status file the smoke test reads.

use super::ShadelabApp;
use crate::presets;

impl ShadelabApp {
    pub(super) fn status_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.label(format!("GPU: {}", self.viewport.paint.adapter()));
            ui.separator();
            let clock = self.viewport.paint.report(|r| r.clock);
            match self.last_render_ms() {
                Some(ms) => ui.label(format!("viewport render {ms:.1} ms")),
                None => ui.label("viewport render –"),
            }
            .on_hover_text(format!("measured with {clock}, read back without waiting for the GPU"));
            if self.viewport.scale > 1 {
                ui.label(format!("(1/{} resolution while dragging)", self.viewport.scale));
            }
            if self.compiling() {
                ui.label("(general shader while the specialised one compiles)");
            }
            for w in self.warnings() {
                ui.separator();
                ui.colored_label(egui::Color32::from_rgb(255, 190, 60), format!("warning: {w}"));
            }
            let render_error = self.viewport.paint.report(|r| r.error.clone());
            if let Some(e) = render_error {
                ui.separator();
                ui.colored_label(egui::Color32::from_rgb(255, 110, 110), format!("render error: {e}"));
            }
            if let Some(s) = &self.window.status {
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
                super::multiview_ui::selector_ui(self, ui);
            }
            if ui.button("Reset to preset").on_hover_text("Back to the chosen preset's settings").clicked() {
                let name = self.preset.clone().unwrap_or_else(|| "default".into());
                self.apply_preset(&name);
            }
            super::history_ui::undo_buttons_ui(self, ui);
            ui.separator();
            if ui.button("Export…").on_hover_text("Save the viewport or the window as PNG (Ctrl+S)").clicked() {
                self.export.show = !self.export.show;
            }
            if ui
                .button("Presentation")
                .on_hover_text("Viewport fills the window, formulas overlaid large (F11)")
                .clicked()
            {
                self.presentation.on = true;
            }
            let mut projector = self.projector.open;
            if ui
                .toggle_value(&mut projector, "Projector window")
                .on_hover_text(
                    "A second window with only what the audience sees; this one becomes the lecturer's console (W)",
                )
                .changed()
            {
                self.set_projector(projector);
            }
            if ui.button("Keys").on_hover_text("All keyboard shortcuts (F1 or ?)").clicked() {
                self.window.show_keys = !self.window.show_keys;
            }
            ui.separator();
            ui.label("UI scale");
            let r = ui
                .add(egui::Slider::new(&mut self.window.ui_scale, 0.75..=2.5).step_by(0.05))
                .on_hover_text("Size of the panels' text and widgets (for projectors)");
            if r.drag_stopped() || (r.changed() && !r.dragged()) {
                ui.ctx().set_zoom_factor(self.window.ui_scale);
            }
            super::pen_ui::pen_bar_ui(self, ui);
        });
    }
}
