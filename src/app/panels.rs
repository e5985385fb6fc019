//! The panels around the viewport (top bar, status line, controls, plots) and the central
//! panel that holds it. In the real window the panels draw no fill: the window clears to
//! their colour (`panels_by_clear`), the same pixels for 0.56 M fewer fragments per
//! 1280×800 frame, which the software rasteriser shades one by one.

use super::{ShadelabApp, controls, exercise_panel, falsecolour, lecture_ui, plots, projector_ui};

impl ShadelabApp {
    /// The panels and the viewport. Where the panels skip their fill, they are laid out in a
    /// ui that says (without painting it) that their background is the panels' colour: what
    /// egui blends against (a scroll area's fade) stays as before. The same ui either way, so
    /// widget ids (a plot's remembered bounds) do not change with the setting.
    pub(super) fn panels_ui(&mut self, ui: &mut egui::Ui) {
        let fill = if self.window.panels_by_clear { ui.visuals().panel_fill } else { egui::Color32::TRANSPARENT };
        let info = egui::UiStackInfo::default().with_frame(egui::Frame::NONE.fill(fill));
        ui.scope_builder(egui::UiBuilder::new().ui_stack_info(info), |ui| self.panels_inner_ui(ui));
    }

    fn panels_inner_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        // At a large UI scale the side panels would leave no viewport: each keeps to its share
        // of the window (at 1280×800 and scale 1 both keep their default widths).
        let window_width = ctx.content_rect().width();
        if let Some(code) = self.exercises.open.as_ref().map(|s| s.file.is_some())
            && !self.presentation.on
        {
            // Exercise mode: the task and the verdict where the plots were; a code
            // exercise's scene is its checks', so the controls give way to the two panes.
            return self.exercise_panels_ui(ui, code, window_width);
        }
        // With the projector open this window is the lecturer's console: its panels stay.
        let presenting = self.presentation.on && !self.projector.open;
        if !presenting {
            egui::Panel::top("top").frame(self.panel_frame(ui)).show(ui, |ui| {
                self.top_bar_ui(ui);
                ui.horizontal(|ui| {
                    falsecolour::selector_ui(&mut self.inspector.false_colour, ui);
                    falsecolour::heat_map_ui(&mut self.inspector.heat_map, ui);
                });
            });
            egui::Panel::bottom("status").frame(self.panel_frame(ui)).show(ui, |ui| self.status_ui(ui));
            self.controls_panel(ui, window_width);
        }
        let (views, labels) = (self.all_views(), self.chip_texts());
        let shown = plots::Plots { views: &views, labels: &labels, probes: &self.inspector.plot_probes };
        let marked_plot = self.lecture_plot();
        if self.projector.open {
            // The lecturer's console: the step, the next one and the clock where the plots
            // were (the audience's plot is the projector's big plot).
            let frame = self.panel_frame(ui);
            egui::Panel::right("console")
                .frame(frame)
                .resizable(true)
                .default_size(340.0)
                .max_size(window_width * 0.35)
                .show(ui, |ui| projector_ui::console_ui(self, ui));
        } else if !presenting {
            let frame = self.panel_frame(ui);
            egui::Panel::right("plots")
                .frame(frame)
                .resizable(true)
                .default_size(300.0)
                .max_size(window_width * 0.28)
                .show(ui, |ui| {
                    let (height, bottom) = (ui.available_height(), ui.max_rect().bottom());
                    let end = egui::ScrollArea::vertical().show(ui, |ui| plots::plots_ui(&shown, ui, height)).inner;
                    self.presentation.plots_fit = end <= bottom + 0.5;
                    lecture_ui::mark_plot(ui, marked_plot);
                });
        } else if let Some(kind) = self.presentation.big_plot {
            // A third of the window beside the viewport (which shrinks: one re-render), its
            // text as large as the UI scale makes it, and at least 1.6 times the normal size.
            let (width, zoom) = ((ctx.content_rect().width() / 3.0).round(), (1.6 / self.window.ui_scale).max(1.0));
            egui::Panel::right("big plot").exact_size(width).resizable(false).show(ui, |ui| {
                plots::big_plot_ui(&shown, kind, ui, zoom);
            });
        }
        self.inspector_dock_ui(ui);
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| self.viewport_ui(ui));
    }

    /// The controls at the left edge, resizable up to 30 % of the window.
    fn controls_panel(&mut self, ui: &mut egui::Ui, window_width: f32) {
        let frame = self.panel_frame(ui);
        egui::Panel::left("controls")
            .frame(frame)
            .resizable(true)
            .default_size(340.0)
            .max_size(window_width * 0.3)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| controls::controls_ui(self, ui));
            });
    }

    fn exercise_panels_ui(&mut self, ui: &mut egui::Ui, code: bool, window_width: f32) {
        egui::Panel::bottom("status").frame(self.panel_frame(ui)).show(ui, |ui| self.status_ui(ui));
        if !code {
            self.controls_panel(ui, window_width);
        }
        let frame = self.panel_frame(ui);
        egui::Panel::right("exercise")
            .frame(frame)
            .resizable(true)
            .default_size(420.0)
            .max_size(window_width * 0.45)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .id_salt("exercise panel")
                    .show(ui, |ui| exercise_panel::exercise_panel_ui(self, ui));
            });
        self.inspector_dock_ui(ui);
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| self.exercise_central_ui(ui));
    }

    /// The side and top panels' frame: no fill where the window clears to their colour.
    pub(super) fn panel_frame(&self, ui: &egui::Ui) -> egui::Frame {
        let frame = egui::Frame::side_top_panel(ui.style());
        if self.window.panels_by_clear { frame.fill(egui::Color32::TRANSPARENT) } else { frame }
    }

    /// What the window clears to: the panels' colour (opaque) where they rely on it, else
    /// eframe's default.
    pub fn clear_color_for(&self, visuals: &egui::Visuals) -> [f32; 4] {
        if self.window.panels_by_clear {
            visuals.panel_fill.to_normalized_gamma_f32()
        } else {
            egui::Color32::from_rgba_unmultiplied(12, 12, 12, 180).to_normalized_gamma_f32()
        }
    }
}
