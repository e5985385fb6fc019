//! The pixel inspector as a panel docked below the viewport (never a window over the image):
//! shown while any probe is set, resizable by its top edge, collapsible to its header row,
//! its tables scrolling inside it.

use super::ShadelabApp;
use super::dock::{MAX_SHARE, MIN_HEIGHT};
use super::inspector;

impl ShadelabApp {
    /// The docked inspector, laid out before the viewport so the viewport gets what is left.
    pub(super) fn inspector_dock_ui(&mut self, ui: &mut egui::Ui) {
        self.inspector.dock_rect = None;
        // In presentation mode the probes' labels beside their markers say it in large type.
        if (self.presentation.on && !self.projector.open) || self.inspector.probing.pixels().is_empty() {
            return;
        }
        let frame = self.panel_frame(ui);
        let shown = if self.inspector.dock.collapsed {
            // Its own id: the open panel's remembered height stays as it was.
            egui::Panel::bottom("inspector collapsed")
                .frame(frame)
                .resizable(false)
                .show(ui, |ui| self.dock_header_ui(ui))
        } else {
            let max = (ui.available_height() * MAX_SHARE).max(MIN_HEIGHT);
            let shown = egui::Panel::bottom("inspector")
                .frame(frame)
                .resizable(true)
                .default_size(self.inspector.dock.height.clamp(MIN_HEIGHT, max))
                .size_range(MIN_HEIGHT..=max)
                .show(ui, |ui| {
                    self.dock_header_ui(ui);
                    egui::ScrollArea::both()
                        .id_salt("inspector tables")
                        .auto_shrink([false, false])
                        .show(ui, |ui| inspector::tables(ui, &self.inspector.probing.entries));
                });
            self.inspector.dock.height = shown.response.rect.height();
            shown
        };
        self.inspector.dock_rect = Some(shown.response.rect);
    }

    fn dock_header_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            let mut open = !self.inspector.dock.collapsed;
            let title = egui::RichText::new("Pixel inspector").strong();
            let hover = if open { "collapse to this row (the viewport grows)" } else { "show the tables" };
            ui.toggle_value(&mut open, title).on_hover_text(hover);
            self.inspector.dock.collapsed = !open;
            if ui.button("Clear probes").clicked() {
                self.clear_probes();
            }
            ui.label("click: probe · Shift+hover: live · Ctrl+click: pin (up to 4)");
        });
        if let Some(e) = &self.inspector.probing.error {
            ui.colored_label(ui.visuals().error_fg_color, e);
        }
    }

    /// The probes moved with the viewport's size (`w`×`h` physical pixels) so each stays on
    /// its surface point. A lecture step's own probes the lecture places at each size itself
    /// (from its 800×600 pixels) until the user moves them.
    pub(super) fn fit_probes(&mut self, w: u32, h: u32) {
        let Some(render) = self.view_parts(w, h).first().map(|p| p.render) else { return };
        let pins = &self.inspector.probing.pinned;
        let lecture_places = self.lecture.as_ref().is_some_and(|l| l.placed.as_ref().is_some_and(|(_, p)| p == pins));
        self.inspector.probing.fit_to(render, !lecture_places);
    }

    /// The status file's line: `inspector X Y W H` in physical pixels while the docked
    /// inspector shows its tables, else `inspector none`.
    pub(super) fn inspector_status_line(&self, ctx: &egui::Context) -> String {
        let Some(r) = self.inspector.dock_rect.filter(|_| !self.inspector.dock.collapsed) else {
            return "inspector none\n".to_owned();
        };
        let ppp = ctx.pixels_per_point();
        let px = |v: f32| (v * ppp).round() as i64;
        let (x, y) = (px(r.min.x), px(r.min.y));
        format!("inspector {x} {y} {} {}\n", px(r.max.x) - x, px(r.max.y) - y)
    }
}
