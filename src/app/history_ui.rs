//! The app's side of undo: when a change of the scene becomes an entry (once a frame, when no
//! button is down and no drag or text edit is in progress, so a drag is one entry), restoring
//! an entry, the keys (Ctrl+Z; Ctrl+Shift+Z and Ctrl+Y) and the Undo / Redo buttons.

use egui::{Key, Modifiers};

use super::ShadelabApp;
use super::history::{Merge, Snapshot, only_camera_differs};

impl ShadelabApp {
    /// The scene as undo sees it. While a lecture step eases in, the step's own scene: the
    /// eased frames between are no entries, and undo mid-way goes back to the step before.
    pub fn scene_snapshot(&self) -> Snapshot {
        let easing_to = self.lecture.as_ref().and_then(|l| l.easing.as_ref()).map(|e| e.to.clone());
        Snapshot {
            views: easing_to.unwrap_or_else(|| self.all_views()),
            selected: self.compare.selected,
            layout: self.compare.layout,
            divider: self.compare.divider,
            difference: self.compare.difference,
            full_scale: self.compare.full_scale,
            flipped: self.compare.flipped,
            labels: self.compare.labels,
            preset: self.preset.clone(),
            gamma_on_encode: self.gamma_on_encode,
            lecture: self.lecture.as_ref().map(|l| (l.lecture.name.clone(), l.step)),
        }
    }

    /// Undo stands still while exercise mode shows a check's failing pixels: that scene is
    /// the check's, not the user's, and turning the mask off brings the user's back.
    pub fn history_paused(&self) -> bool {
        self.exercises.open.as_ref().is_some_and(|e| e.show_mask)
    }

    /// Ctrl+Z: back to the scene before the last change; the status line says what.
    pub fn undo(&mut self) {
        if self.history_paused() {
            return;
        }
        // A change not settled yet (a key-driven slider in this frame) is undone as a whole.
        self.history.commit(self.scene_snapshot(), None, 0.0);
        match self.history.undo() {
            Some((s, what)) => {
                self.restore_snapshot(&s);
                self.info(format!("undid {what}"));
            }
            None => self.info("nothing to undo"),
        }
    }

    /// Ctrl+Shift+Z or Ctrl+Y: the change undone last, again.
    pub fn redo(&mut self) {
        if self.history_paused() {
            return;
        }
        if self.history.commit(self.scene_snapshot(), None, 0.0) {
            // Something changed since the undo: that change cleared the redo list.
            return self.info("nothing to redo");
        }
        match self.history.redo() {
            Some((s, what)) => {
                self.restore_snapshot(&s);
                self.info(format!("redid {what}"));
            }
            None => self.info("nothing to redo"),
        }
    }

    /// Puts the scene back exactly. A lecture step differing goes to that step first (its
    /// probes and plot, no easing), then the views are set as they were (free play too).
    fn restore_snapshot(&mut self, s: &Snapshot) {
        if let (Some(l), Some((name, step))) = (&self.lecture, &s.lecture)
            && l.lecture.name == *name
            && l.step != *step
        {
            self.go_to_step(*step);
        }
        if let Some(l) = &mut self.lecture {
            l.easing = None;
        }
        if s.views.is_empty() {
            return;
        }
        let selected = s.selected.min(s.views.len() - 1);
        self.compare.views = s.views.clone();
        self.compare.selected = selected;
        self.params = s.views[selected].clone();
        self.compare.layout = s.layout;
        self.compare.divider = s.divider;
        self.compare.difference = s.difference;
        self.compare.full_scale = s.full_scale;
        self.compare.flipped = s.flipped;
        self.compare.labels = s.labels;
        self.preset = s.preset.clone();
        self.gamma_on_encode = s.gamma_on_encode;
        let views = self.all_views();
        if let Some(l) = &mut self.lecture {
            l.free_play = views != l.arrived;
        }
        // What the app now shows is the entry (another lecture open: its step stays).
        self.history.settle(self.scene_snapshot());
    }

    /// Once a frame, at the end of `ui`: the undo keys, then the frame's change committed
    /// once it has settled.
    pub(super) fn history_frame(&mut self, ctx: &egui::Context) {
        if self.history_paused() {
            return;
        }
        if self.undo_keys(ctx) {
            return;
        }
        // A drag in the projector window counts too (its pointer is its own viewport's).
        let busy = ctx.input(|i| i.pointer.any_down())
            || ctx.dragged_id().is_some()
            || ctx.text_edit_focused()
            || self.projector.dragging;
        if busy {
            if ctx.input(|i| i.pointer.any_released()) {
                // The drag ends in this frame: the next one makes its entry.
                ctx.request_repaint();
            }
            return;
        }
        let now = self.scene_snapshot();
        let wheel = ctx.input(|i| i.events.iter().any(|e| matches!(e, egui::Event::MouseWheel { .. })));
        let merge =
            (wheel && self.history.current().is_some_and(|c| only_camera_differs(c, &now))).then_some(Merge::Wheel);
        self.history.commit(now, merge, ctx.input(|i| i.time));
    }

    /// Ctrl+Z, Ctrl+Shift+Z and Ctrl+Y in the input of `ctx`'s viewport (a second window
    /// calls this in its own viewport's callback); whether one acted. A focused text field
    /// keeps them for its own text.
    pub fn undo_keys(&mut self, ctx: &egui::Context) -> bool {
        if self.history_paused() || ctx.text_edit_focused() || super::file_dialog::is_open(ctx) {
            return false;
        }
        let (undo, redo) = ctx.input_mut(|i| {
            // Ctrl+Shift+Z first: Ctrl+Z's match ignores an extra Shift.
            let redo = i.consume_key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z)
                || i.consume_key(Modifiers::COMMAND, Key::Y);
            (i.consume_key(Modifiers::COMMAND, Key::Z), redo)
        });
        if undo {
            self.undo();
        } else if redo {
            self.redo();
        }
        if undo || redo {
            ctx.request_repaint();
        }
        undo || redo
    }
}

/// The top bar's Undo and Redo, saying on hover what they would change.
pub(super) fn undo_buttons_ui(app: &mut ShadelabApp, ui: &mut egui::Ui) {
    let paused = app.history_paused();
    let undo = ui.add_enabled(!paused && app.history.undo_len() > 0, egui::Button::new("Undo"));
    let undo = with_tip(undo, || tip("undo", app.history.undo_text(), "Ctrl+Z", paused));
    if undo.clicked() {
        app.undo();
    }
    let redo = ui.add_enabled(!paused && app.history.redo_len() > 0, egui::Button::new("Redo"));
    let redo = with_tip(redo, || tip("redo", app.history.redo_text(), "Ctrl+Shift+Z or Ctrl+Y", paused));
    if redo.clicked() {
        app.redo();
    }
}

/// "undo: specular.blinn_exponent 32 to 8 (Ctrl+Z)".
fn tip(what: &str, change: Option<String>, key: &str, paused: bool) -> String {
    if paused {
        return format!("{what}: paused while the failing pixels are shown");
    }
    format!("{what}: {} ({key})", change.as_deref().unwrap_or("nothing"))
}

/// The hover text, made only while hovered (it diffs the views' parameters).
fn with_tip(r: egui::Response, text: impl Fn() -> String) -> egui::Response {
    r.on_hover_ui(|ui| {
        ui.label(text());
    })
    .on_disabled_hover_ui(|ui| {
        ui.label(text());
    })
}
