//! Exercise mode's side panel: the task, the hints (revealed one at a time), the verdict
//! (each check, and the selected one's term, pixels, largest error, example pixel and likely
//! mistake), the failing pixels on demand, and the exercises with their passes.

use egui::{Color32, RichText, Ui};

use super::ShadelabApp;
use super::exercise::{mask_texture, shown};
use crate::exercise::{Catalogue, Kind};

enum Action {
    Open(String),
    Close,
    Check,
    Mask(bool),
    Select(usize, usize),
}

/// The panel's contents.
pub(super) fn exercise_panel_ui(app: &mut ShadelabApp, ui: &mut Ui) {
    let mut action = None;
    let progress = app.exercises.progress.clone();
    let Some(state) = app.exercises.open.as_mut() else { return };
    let ex = state.exercise.clone();
    ui.horizontal(|ui| {
        ui.heading(&ex.title);
        if ui.small_button("close").on_hover_text("leave exercise mode").clicked() {
            action = Some(Action::Close);
        }
    });
    ui.label(RichText::new(format!("Lecture step: {}", ex.step)).weak());
    if let Some(at) = progress.when(&ex.name) {
        ui.label(RichText::new(format!("passed {at}")).color(Color32::from_rgb(90, 200, 90)));
    }
    egui::CollapsingHeader::new("Task").default_open(true).show(ui, |ui| {
        egui::ScrollArea::vertical().id_salt("exercise task").max_height(220.0).show(ui, |ui| {
            super::lecture_ui::markdown_ui(ui, &mut state.markdown, &shown(&ex.task));
        });
    });
    ui.separator();
    ui.horizontal(|ui| {
        ui.strong("Hints");
        let n = ex.hints.len();
        let next = state.hints_shown + 1;
        if state.hints_shown < n && ui.button(format!("show hint {next} of {n}")).clicked() {
            state.hints_shown = next;
        }
    });
    for (k, hint) in ex.hints.iter().take(state.hints_shown).enumerate() {
        ui.label(shown(&format!("{}. {hint}", k + 1)));
    }
    ui.separator();
    verdict_ui(state, ui, &mut action);
    ui.separator();
    egui::CollapsingHeader::new("Exercises").default_open(false).show(ui, |ui| {
        let catalogue = Catalogue::builtin();
        for e in catalogue.iter().flat_map(|c| &c.exercises) {
            let text = match progress.when(&e.name) {
                Some(at) => format!("ok  {} (passed {at})", e.title),
                None => format!("     {}", e.title),
            };
            if ui.selectable_label(e.name == ex.name, text).on_hover_text(&e.name).clicked() && e.name != ex.name {
                action = Some(Action::Open(e.name.clone()));
            }
        }
    });
    match action {
        Some(Action::Open(name)) => app.open_exercise_named(&name),
        Some(Action::Close) => {
            app.close_exercise();
            app.info("exercise closed");
        }
        Some(Action::Check) => app.start_measure(),
        Some(Action::Mask(on)) => app.show_failing_pixels(on),
        Some(Action::Select(check, image)) => {
            if let Some(s) = app.exercises.open.as_mut() {
                (s.selected, s.image) = (check, image);
            }
            let on = app.exercises.open.as_ref().is_some_and(|s| s.show_mask);
            app.show_failing_pixels(on);
        }
        None => {}
    }
}

fn verdict_ui(state: &mut super::exercise::ExerciseState, ui: &mut Ui, action: &mut Option<Action>) {
    let code = matches!(state.exercise.kind, Kind::Code(_));
    ui.horizontal(|ui| {
        ui.strong("Verdict");
        if state.busy() {
            ui.spinner();
            ui.label("checking…");
        }
        if !code && ui.button("Check").on_hover_text("grade the controls now (also after each change)").clicked() {
            *action = Some(Action::Check);
        }
        if code {
            ui.checkbox(&mut state.difference, "difference").on_hover_text("|yours − reference| in place of yours");
        }
    });
    if let Some(p) = &state.problem {
        ui.label(RichText::new(&p.text).color(Color32::from_rgb(240, 110, 110)));
    }
    let Some(grade) = state.grade.clone() else {
        let what = if code { "the checks run after every save of your file" } else { "set the controls" };
        ui.label(RichText::new(what).weak());
        return;
    };
    let failed = grade.checks.iter().filter(|c| !c.passed).count();
    let summary = if grade.passed {
        RichText::new(format!("passed: all {} checks", grade.checks.len())).color(Color32::from_rgb(90, 200, 90))
    } else {
        RichText::new(format!("not yet: {failed} of {} checks failed", grade.checks.len()))
            .color(Color32::from_rgb(240, 110, 110))
    };
    ui.label(summary.strong());
    if let Some(d) = &grade.diagnosis {
        ui.label(RichText::new(shown(&format!("Likely mistake: {}. {}", d.mistake, d.advice))).color(Color32::YELLOW));
    }
    for (i, c) in grade.checks.iter().enumerate() {
        let mark = if c.passed { "ok" } else { "×" };
        let line = if c.passed || c.width == 1 && c.height == 1 {
            format!("{mark} {}", c.name)
        } else {
            format!("{mark} {}: {} wrong at {} of {} pixels", c.name, c.term, c.pixels_failed, c.pixels)
        };
        let colour = if c.passed { Color32::from_rgb(90, 200, 90) } else { Color32::from_rgb(240, 110, 110) };
        if ui.selectable_label(i == state.selected, RichText::new(shown(&line)).color(colour)).clicked() {
            *action = Some(Action::Select(i, 0));
        }
    }
    if let Some(c) = grade.checks.get(state.selected) {
        selected_check_ui(state, c, ui, action);
    }
}

/// The selected check: its text (term, pixels, largest error, example pixel, likely mistake),
/// its images and its mask.
fn selected_check_ui(
    state: &mut super::exercise::ExerciseState,
    c: &crate::exercise::CheckResult,
    ui: &mut Ui,
    action: &mut Option<Action>,
) {
    egui::Frame::group(ui.style()).show(ui, |ui| {
        ui.label(RichText::new(shown(crate::exercise::check_text(c).trim_end())).monospace().size(11.5));
        let images = c.mask.len();
        if images == 0 || c.pixels_failed == 0 {
            return;
        }
        if images > 1 {
            ui.horizontal_wrapped(|ui| {
                ui.label("image");
                for k in 0..images {
                    let bad = c.mask[k].contains('x');
                    let label =
                        RichText::new(format!("{}", k + 1)).color(if bad { Color32::LIGHT_RED } else { Color32::GRAY });
                    if ui.selectable_label(k == state.image, label).clicked() {
                        *action = Some(Action::Select(state.selected, k));
                    }
                }
            });
        }
        let scene = state.scenes.as_ref().and_then(|s| s.get(state.selected)?.get(state.image)?.clone());
        ui.horizontal(|ui| {
            let mut on = state.show_mask;
            let enabled = scene.is_some();
            let tip = if enabled {
                "the check's scene in yours, its failing pixels in magenta"
            } else {
                "a row of samples: see the strip"
            };
            if ui.add_enabled(enabled, egui::Checkbox::new(&mut on, "show failing pixels")).on_hover_text(tip).changed()
            {
                *action = Some(Action::Mask(on));
            }
        });
        // The mask itself, small: every check has one (a row of samples shows as a strip).
        if let Some(texture) = mask_texture(ui.ctx(), state) {
            let [w, h] = texture.size();
            let scale = (240.0 / w as f32).min(120.0 / h.max(1) as f32).max(1.0);
            let size = egui::vec2(w as f32 * scale, (h as f32 * scale).max(8.0));
            let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
            ui.painter().rect_filled(rect, 0.0, Color32::from_gray(40));
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            ui.painter().image(texture.id(), rect, uv, Color32::WHITE);
            ui.label(RichText::new("failing pixels (magenta)").weak().size(11.0));
        }
    });
}

impl ShadelabApp {
    /// "Show failing pixels": the selected check's image's scene in the viewport (the mask
    /// is over yours); off, the scene from before comes back.
    pub fn show_failing_pixels(&mut self, on: bool) {
        let Some(state) = self.exercises.open.as_mut() else { return };
        let scene = state.scenes.as_ref().and_then(|s| s.get(state.selected)?.get(state.image)?.clone());
        match (on, scene) {
            (true, Some(scene)) => {
                if state.before_mask.is_none() {
                    state.before_mask = Some(self.params.clone());
                }
                state.show_mask = true;
                self.params = scene;
                self.single_view();
            }
            _ => {
                state.show_mask = false;
                if let Some(p) = state.before_mask.take() {
                    self.params = p;
                    self.single_view();
                }
            }
        }
    }
}
