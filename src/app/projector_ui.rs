//! The projector window (a second native window through egui's viewports) and the lecturer's
//! console the main window becomes while it is open. The projector shows only what the
//! audience sees — the views in their layout, the chips, the probes, the presentation overlay
//! and the big plot — and records every view's render at its size; the console previews
//! that image (no second render) beside the controls, the step's whole text, the next step
//! and the time since F5. Both handle the same keys and show the same state.

use super::ShadelabApp;
use super::paint::{Job, Paint, THUMBNAIL_SLOT, ViewportCallback};
use super::plots;
use super::viewport::{Shown, Surface, snapped};
use crate::gpu::TermOutput;
use crate::presets::Preset;
use egui::{Key, Modifiers, RichText, ViewportCommand};

/// The console's thumbnail of the next step, physical pixels.
pub const THUMBNAIL_SIZE: [u32; 2] = [256, 144];

/// The projector window's egui viewport.
pub fn projector_id() -> egui::ViewportId {
    egui::ViewportId::from_hash_of("shadelab projector")
}

impl ShadelabApp {
    /// Opens or closes the projector window (W, the top bar's button, `--projector`).
    pub fn set_projector(&mut self, open: bool) {
        self.projector.set_open(open);
        self.info(if open {
            "projector window open: this window is the lecturer's console (W closes it)"
        } else {
            "projector window closed"
        });
    }

    /// Each frame, before the main window's panels (so the console shows what the projector
    /// recorded in the same frame): the projector window, while it is open. It is an
    /// immediate viewport: drawn in this frame, with the app's own state.
    pub(super) fn projector_frame(&mut self, ctx: &egui::Context) {
        if !self.projector.open {
            return;
        }
        if self.projector.builder.is_none() {
            self.projector.builder = Some(builder(&self.projector));
        }
        let builder = self.projector.builder.clone().unwrap_or_default();
        ctx.show_viewport_immediate(projector_id(), builder, |ui, _class| self.projector_ui(ui));
        if !self.projector.open {
            // Closed in its frame: the console lays out as one window again.
            ctx.request_repaint();
        }
    }

    fn projector_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        let (close, info) = ctx.input(|i| (i.viewport().close_requested(), i.viewport().clone()));
        if close {
            self.set_projector(false);
            return;
        }
        self.projector.placement.remember(info.outer_rect, info.inner_rect, info.fullscreen);
        if !self.projector.placed {
            // Once after opening: on the chosen monitor, full screen if it was.
            self.projector.placed = true;
            self.place_projector(&ctx);
        }
        let (f11, esc) =
            ctx.input_mut(|i| (i.consume_key(Modifiers::NONE, Key::F11), i.consume_key(Modifiers::NONE, Key::Escape)));
        if f11 || (esc && self.projector.placement.fullscreen) {
            self.projector.placement.fullscreen = f11 && !self.projector.placement.fullscreen;
            ctx.send_viewport_cmd_to(projector_id(), ViewportCommand::Fullscreen(self.projector.placement.fullscreen));
        }
        self.handle_keys(&ctx);
        self.undo_keys(&ctx);
        // The projector is the presentation: the chosen plot (P, the step's) beside the views.
        if let Some(kind) = self.presentation.big_plot {
            let (views, labels) = (self.all_views(), self.chip_texts());
            let shown = plots::Plots { views: &views, labels: &labels, probes: &self.inspector.plot_probes };
            let width = (ctx.content_rect().width() / 3.0).round();
            let zoom = (1.6 / self.window.ui_scale).max(1.0);
            egui::Panel::right("projector big plot").exact_size(width).resizable(false).show(ui, |ui| {
                plots::big_plot_ui(&shown, kind, ui, zoom);
            });
        }
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| self.projector_viewport_ui(ui));
    }

    /// The projector's viewport: every view rendered at its size, one texel per pixel.
    fn projector_viewport_ui(&mut self, ui: &mut egui::Ui) {
        let ppp = ui.ctx().pixels_per_point();
        let (rect, px) = snapped(ui.available_rect_before_wrap(), ppp);
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let shown = Shown { rect, px, render: [px[2], px[3]], surface: Surface::Projector };
        self.viewport_input(ui, &response, &shown);
        self.projector.dragging =
            response.dragged() || ui.ctx().dragged_id().is_some() || ui.input(|i| i.pointer.any_down());
        if px[2] == 0 || px[3] == 0 {
            self.projector.viewport_px = None;
            return;
        }
        if self.projector.viewport_px.map(|[_, _, w, h]| [w, h]) != Some(shown.render) {
            // The console's layout follows the new size.
            ui.ctx().request_repaint_of(egui::ViewportId::ROOT);
        }
        self.projector.viewport_px = Some(px);
        self.fit_probes(shown.render[0], shown.render[1]);
        self.viewport.render_px = Some(shown.render);
        self.viewport_contents(ui, &shown);
    }

    /// Moves the projector to its monitor and sets its full screen.
    pub(super) fn place_projector(&self, ctx: &egui::Context) {
        if let Some(m) = self.projector.chosen_monitor() {
            let [x, y] = m.origin_points();
            ctx.send_viewport_cmd_to(projector_id(), ViewportCommand::OuterPosition(egui::pos2(x, y)));
        }
        ctx.send_viewport_cmd_to(projector_id(), ViewportCommand::Fullscreen(self.projector.placement.fullscreen));
    }

    /// The next lecture step's first view at thumbnail size, for the console (rendered once
    /// per step: an unchanged job renders nothing).
    pub(super) fn thumbnail_job(&mut self) -> Option<Job> {
        if !self.projector.open {
            return None;
        }
        let l = self.lecture.as_ref()?;
        let next = l.step + 1;
        if self.projector.thumbnail.as_ref().is_none_or(|(step, _)| *step != next) {
            let params = match l.lecture.scene(next + 1) {
                Ok(Preset::Single(p)) => Some(*p),
                Ok(Preset::Compare(c)) => c.views.first().cloned(),
                Err(_) => None,
            };
            self.projector.thumbnail = Some((next, params));
        }
        let params = self.projector.thumbnail.as_ref()?.1.clone()?;
        Some(Job { slot: THUMBNAIL_SLOT, params, size: THUMBNAIL_SIZE, inspect: Vec::new(), term: TermOutput::Off })
    }
}

/// The projector window as it first opens: its last placement (or its monitor's corner).
fn builder(p: &super::projector::Projector) -> egui::ViewportBuilder {
    let placement = &p.placement;
    let mut b = egui::ViewportBuilder::default()
        .with_title("shadelab — projector")
        .with_inner_size(placement.size)
        .with_min_inner_size([320.0, 200.0]);
    if let Some(m) = p.chosen_monitor() {
        b = b.with_position(m.origin_points());
    } else if let Some(pos) = placement.position {
        b = b.with_position(pos);
    }
    b
}

/// The console's panel (where the plots are in one window): the projector's controls, the
/// step and the minutes since F5, the next step with its thumbnail, the step's whole text.
pub(super) fn console_ui(app: &mut ShadelabApp, ui: &mut egui::Ui) {
    let ctx = ui.ctx().clone();
    projector_row(app, ui);
    ui.separator();
    let Some(l) = &mut app.lecture else {
        ui.label("Open a lecture (the Lecture section) to see its steps here.");
        return;
    };
    let step = l.current().clone();
    ui.label(RichText::new(format!("Step {}: {}", l.counter(), step.title)).strong().size(18.0));
    if let Some(at) = l.presented_at {
        let minutes = at.elapsed().as_secs() / 60;
        ui.label(RichText::new(format!("{minutes} min since F5")).size(16.0));
        // The next minute's change: the only frame the clock needs.
        let next = 60 - at.elapsed().as_secs() % 60;
        ctx.request_repaint_after(std::time::Duration::from_secs(next));
    }
    match l.lecture.steps.get(l.step + 1) {
        Some(next) => {
            ui.label(RichText::new(format!("Next: {}", next.title)).weak());
            thumbnail_ui(ui);
        }
        None => {
            ui.label(RichText::new("Last step").weak());
        }
    }
    ui.separator();
    egui::ScrollArea::vertical()
        .id_salt("console step text")
        .auto_shrink([false, false])
        .show(ui, |ui| super::lecture_ui::markdown_ui(ui, &mut l.markdown, &step.text));
}

fn projector_row(app: &mut ShadelabApp, ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        if ui.button("Close projector window").on_hover_text("W").clicked() {
            app.set_projector(false);
        }
        let size = app.projector.render_size().map_or("opening…".to_owned(), |[w, h]| format!("{w}×{h}"));
        ui.label(format!("projector {size}"));
        let monitors = app.projector.monitors.clone();
        if monitors.len() > 1 {
            let chosen = app.projector.placement.monitor.clone();
            let text = chosen.clone().unwrap_or_else(|| "where it is".to_owned());
            let mut pick = chosen.clone();
            egui::ComboBox::from_label("monitor").selected_text(text).show_ui(ui, |ui| {
                ui.selectable_value(&mut pick, None, "where it is");
                for m in &monitors {
                    ui.selectable_value(&mut pick, Some(m.name.clone()), m.describe());
                }
            });
            if pick != chosen {
                app.projector.placement.monitor = pick;
                app.place_projector(ui.ctx());
            }
        }
        let mut full = app.projector.placement.fullscreen;
        if ui.checkbox(&mut full, "full screen").on_hover_text("F11 in the projector window; Esc leaves it").changed() {
            app.projector.placement.fullscreen = full;
            app.place_projector(ui.ctx());
        }
    });
}

/// The next step's thumbnail, one texel per physical pixel.
fn thumbnail_ui(ui: &mut egui::Ui) {
    let ppp = ui.ctx().pixels_per_point();
    let size = egui::vec2(THUMBNAIL_SIZE[0] as f32 / ppp, THUMBNAIL_SIZE[1] as f32 / ppp);
    let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
    let (rect, px) = snapped(rect, ppp);
    let callback = ViewportCallback {
        jobs: Vec::new(),
        paint: Paint::View(THUMBNAIL_SLOT),
        origin_px: [px[0] as f32, px[1] as f32],
        scale: 1.0,
        flip: None,
    };
    callback.add_to(&ui.painter().with_clip_rect(rect), rect);
}
