//! Exercise mode's central panel: "yours | reference" (the student's shader drawing the scene
//! on the GPU beside its f64 reference, both 4:3 as the checks' scenes are), the failing
//! pixels over yours on demand, the banner, and the editor on the file below.

use egui::text::CCursor;
use egui::{Color32, FontId, Rect, RichText};

use super::ShadelabApp;
use super::exercise::{mask_texture, shown};
use super::falsecolour::FalseColour;
use super::shader_edit::editor::{error_range, highlight};
use crate::exercise::Kind;

impl ShadelabApp {
    /// The central panel in exercise mode.
    pub(super) fn exercise_central_ui(&mut self, ui: &mut egui::Ui) {
        let code = self.exercises.open.as_ref().is_some_and(|s| matches!(s.exercise.kind, Kind::Code(_)));
        if !code {
            self.viewport_ui(ui);
            return;
        }
        let height = ui.available_height();
        egui::Panel::bottom("exercise editor")
            .resizable(true)
            .default_size((height * 0.42).round())
            .show(ui, |ui| self.exercise_editor_ui(ui));
        let avail = ui.available_rect_before_wrap();
        let (gap, label_h) = (6.0, 22.0);
        let w = ((avail.width() - gap) / 2.0).min((avail.height() - label_h) * 4.0 / 3.0).max(1.0).floor();
        let size = egui::vec2(w, (w * 0.75).floor());
        let left = Rect::from_min_size(avail.min + egui::vec2(0.0, label_h), size);
        let right = left.translate(egui::vec2(w + gap, 0.0));
        let file = self.exercises.open.as_ref().map(|s| s.file_name()).unwrap_or_default();
        let difference = self.exercises.open.as_ref().is_some_and(|s| s.difference);
        let yours = if difference { format!("|yours − reference| ({file})") } else { format!("yours ({file})") };
        let painter = ui.painter();
        let text = |r: Rect, s: &str| {
            let pos = r.left_top() - egui::vec2(-2.0, label_h - 3.0);
            painter.text(pos, egui::Align2::LEFT_TOP, s, FontId::proportional(14.0), ui.visuals().strong_text_color());
        };
        text(left, &yours);
        text(right, "reference (f64, the lecture's formula)");
        // The difference is the inspector's "Error vs f64" of view A: the same reference.
        self.inspector.false_colour = if difference { FalseColour::ErrorVsF64 } else { FalseColour::Off };
        ui.scope_builder(egui::UiBuilder::new().max_rect(left), |ui| self.viewport_ui(ui));
        self.yours_overlay_ui(ui, left);
        self.reference_pane_ui(ui, right);
        self.exercise_banner_ui(ui, left.union(right));
    }

    /// Over yours: a note while none of the student's versions draws yet, and the failing
    /// pixels when asked for.
    fn yours_overlay_ui(&mut self, ui: &mut egui::Ui, rect: Rect) {
        let Some(state) = self.exercises.open.as_mut() else { return };
        let painter = ui.painter_at(rect);
        if state.live.is_none() {
            // The built-in function would show the answer: covered until the student's is in.
            painter.rect_filled(rect, 0.0, Color32::from_gray(30));
            let note = if state.problem.is_some() || state.not_live.is_some() {
                "no version of your file has been drawn yet:\nsee the message above"
            } else {
                "checking your file…"
            };
            painter.text(rect.center(), egui::Align2::CENTER_CENTER, note, FontId::proportional(16.0), Color32::WHITE);
        }
        if !state.show_mask {
            return;
        }
        let Some(texture) = mask_texture(ui.ctx(), state) else { return };
        painter.image(
            texture.id(),
            rect,
            Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
            Color32::WHITE,
        );
    }

    /// The f64 reference of what yours shows, at its size (the inspector's worker: computed
    /// once the view stops changing).
    fn reference_pane_ui(&mut self, ui: &mut egui::Ui, rect: Rect) {
        let ppp = ui.ctx().pixels_per_point();
        let size = [(rect.width() * ppp).round() as u32, (rect.height() * ppp).round() as u32];
        let settled = self.viewport.scale == 1 && ui.ctx().dragged_id().is_none();
        let params = self.params.clone();
        let waiting = self.inspector.reference.update(&params, size, settled);
        self.inspector.reference.waiting |= waiting;
        let current = self.inspector.reference.current(&params, size);
        let error = self.inspector.reference.error.clone();
        let Some(state) = self.exercises.open.as_mut() else { return };
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 0.0, Color32::from_gray(crate::scene::BACKGROUND_CODE));
        if let Some((image, generation)) = current {
            if state.ref_texture.as_ref().is_none_or(|(g, _)| *g != generation) {
                let colour = egui::ColorImage::from_rgba_unmultiplied(
                    [image.width() as usize, image.height() as usize],
                    image.as_raw(),
                );
                let texture = ui.ctx().load_texture("exercise reference", colour, egui::TextureOptions::NEAREST);
                state.ref_texture = Some((generation, texture));
            }
        } else {
            let note = error.unwrap_or_else(|| "computing the f64 reference…".into());
            painter.text(rect.center(), egui::Align2::CENTER_CENTER, note, FontId::proportional(15.0), Color32::WHITE);
        }
        if let Some((_, texture)) = &state.ref_texture {
            let uv = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            let tint = if self.inspector.reference.current(&params, size).is_some() {
                Color32::WHITE
            } else {
                Color32::from_gray(120) // stale: the view changed since
            };
            painter.image(texture.id(), rect, uv, tint);
        }
    }

    /// The banner over the panes: the file's error (FILE:LINE:COL), or why it is not drawn.
    fn exercise_banner_ui(&mut self, ui: &mut egui::Ui, rect: Rect) {
        let Some(state) = self.exercises.open.as_ref() else { return };
        let text = match (&state.problem, &state.not_live) {
            (Some(p), _) => format!("showing the last good version — error at {}", p.text),
            (None, Some(why)) => {
                format!("your shader is not drawn live until the next save: {why} — showing the last good image")
            }
            (None, None) => return,
        };
        let area = egui::Area::new(egui::Id::unique("exercise banner")).fixed_pos(rect.left_top());
        area.show(ui.ctx(), |ui| {
            egui::Frame::NONE.fill(Color32::from_rgb(120, 20, 20)).inner_margin(6.0).show(ui, |ui| {
                ui.set_width((rect.width() - 12.0).max(0.0));
                ui.label(RichText::new(shown(&text)).color(Color32::WHITE));
            });
        });
    }

    /// The editor on the student's file; Ctrl+S or "Save" writes it (atomically) and checks.
    fn exercise_editor_ui(&mut self, ui: &mut egui::Ui) {
        let mut save = false;
        let Some(state) = self.exercises.open.as_mut() else { return };
        let name = state.file_name();
        let error = state.problem.as_ref().and_then(|p| p.at.clone()).filter(|e| e.file == name);
        let dirty = state.editor.text != state.editor.disk;
        let title = ui
            .horizontal(|ui| {
                let path = state.file.as_ref().map(|f| f.display().to_string()).unwrap_or_default();
                let title = ui.label(RichText::new(format!("Editing {path}")).strong());
                save |= ui.add_enabled(dirty, egui::Button::new("Save")).on_hover_text("Ctrl+S").clicked();
                ui.label(if dirty { "unsaved changes" } else { "saved; an outside editor works too" });
                title
            })
            .inner;
        let font = FontId::monospace(13.0);
        let mut layouter = |ui: &egui::Ui, buf: &dyn egui::TextBuffer, _wrap: f32| {
            let job = highlight(buf.as_str(), error.as_ref(), &font);
            ui.fonts_mut(|f| f.layout_job(job))
        };
        let lines = state.editor.text.lines().count().max(1);
        let numbers: String = (1..=lines).map(|n| format!("{n:>4}\n")).collect();
        egui::ScrollArea::both().id_salt("exercise editor").auto_shrink([false; 2]).show(ui, |ui| {
            ui.horizontal_top(|ui| {
                ui.label(RichText::new(numbers).font(font.clone()).color(Color32::GRAY));
                let output = egui::TextEdit::multiline(&mut state.editor.text)
                    .code_editor()
                    .desired_width(f32::INFINITY)
                    .layouter(&mut layouter)
                    .show(ui);
                let response = output.response.response.clone().labelled_by(title.id);
                save |= response.has_focus() && ui.input_mut(|i| i.consume_key(egui::Modifiers::COMMAND, egui::Key::S));
                if let Some(e) = &error
                    && let Some(range) = error_range(&state.editor.text, e)
                {
                    let at = |byte: usize| {
                        let cursor = CCursor::new(state.editor.text[..byte].chars().count());
                        output.galley.pos_from_cursor(cursor).translate(output.galley_pos.to_vec2())
                    };
                    let rect = at(range.start).union(at(range.end)).expand(2.0);
                    ui.painter().rect_stroke(
                        rect,
                        2.0,
                        (1.0, Color32::from_rgb(230, 60, 60)),
                        egui::StrokeKind::Outside,
                    );
                }
            });
        });
        if save {
            self.save_exercise_file();
        }
    }
}
