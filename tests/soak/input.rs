//! Keys, pointer, wheel and resizes.

use super::*;

impl Soak {
    pub(super) fn focused(&self) -> bool {
        self.h.ctx.memory(|m| m.focused().is_some())
    }

    /// A random shortcut; with no widget focused, B, Space and L must act.
    pub(super) fn key(&mut self) {
        let key = *self.rng.pick(&SHORTCUTS);
        let focused = self.focused();
        let before = self.app().params.clone();
        let files = self.export_count();
        self.h.state_mut().window.status = None;
        match key {
            Shortcut::Plain(k) => self.h.key_press(k),
            Shortcut::Question => self.h.event(egui::Event::Text("?".into())),
            Shortcut::Save => self.h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S),
        }
        self.settle();
        let at = self.at();
        let after = &self.app().params;
        match key {
            Shortcut::Plain(egui::Key::B) if !focused => {
                assert_ne!(before.specular.model, after.specular.model, "B did nothing; {at}")
            }
            Shortcut::Plain(egui::Key::Space) if !focused => {
                let gamma = |p: &Params| (p.output.encode, p.texture.format);
                assert_ne!(gamma(&before), gamma(after), "Space did nothing; {at}")
            }
            Shortcut::Plain(egui::Key::L) if !focused => {
                assert_ne!(before.attenuation.mode, after.attenuation.mode, "L did nothing; {at}")
            }
            Shortcut::Save if !focused => self.check_export(files, None),
            _ => {}
        }
        self.keep_fields_in_the_temp_folder();
    }

    /// The viewport's rectangle in points, if it is shown.
    pub(super) fn viewport(&self) -> Option<egui::Rect> {
        let [x, y, w, h] = self.app().viewport.viewport_px?;
        let ppp = self.h.ctx.pixels_per_point();
        Some(egui::Rect::from_min_size(egui::pos2(x as f32, y as f32), egui::vec2(w as f32, h as f32)) / ppp)
    }

    pub(super) fn random_point(&mut self, r: egui::Rect) -> egui::Pos2 {
        let (u, v) = (self.rng.unit() as f32, self.rng.unit() as f32);
        r.min + egui::vec2(u * r.width(), v * r.height())
    }

    pub(super) fn pointer(&self, pos: egui::Pos2, button: egui::PointerButton, pressed: bool) {
        self.h.event(egui::Event::PointerButton { pos, button, pressed, modifiers: Default::default() });
    }

    /// A drag across (and sometimes out of) the viewport, or a double-click that resets the camera.
    pub(super) fn drag(&mut self, button: egui::PointerButton) {
        let Some(rect) = self.viewport() else { return };
        let start = self.random_point(rect);
        if self.rng.below(8) == 0 {
            self.h.hover_at(start);
            for _ in 0..2 {
                self.pointer(start, egui::PointerButton::Primary, true);
                self.pointer(start, egui::PointerButton::Primary, false);
            }
            self.settle();
            return;
        }
        // Hover first, or egui counts the jump to the start as part of the drag.
        self.h.hover_at(start);
        self.settle();
        self.pointer(start, button, true);
        let mut pos = start;
        for _ in 0..1 + self.rng.below(4) {
            let d = egui::vec2(self.rng.unit() as f32 - 0.5, self.rng.unit() as f32 - 0.5) * 400.0;
            pos += d;
            self.h.hover_at(pos);
            self.h.step();
        }
        self.pointer(pos, button, false);
        self.settle();
    }

    pub(super) fn wheel(&mut self) {
        let Some(rect) = self.viewport() else { return };
        let pos = self.random_point(rect);
        self.h.hover_at(pos);
        let unit =
            *self.rng.pick(&[egui::MouseWheelUnit::Point, egui::MouseWheelUnit::Line, egui::MouseWheelUnit::Page]);
        let dy = (self.rng.unit() as f32 - 0.5) * 600.0;
        self.h.event(egui::Event::MouseWheel {
            unit,
            delta: egui::vec2(0.0, dy),
            modifiers: Default::default(),
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Wheel,
        });
        self.settle();
    }

    pub(super) fn resize(&mut self) {
        let size = if self.rng.below(2) == 0 {
            egui::Vec2::from(*self.rng.pick(&SIZES))
        } else {
            egui::vec2(self.rng.below(1601) as f32, self.rng.below(1001) as f32)
        };
        self.size = size;
        self.fit_zoom();
        self.settle();
        let at = self.at();
        if size.x == 0.0 || size.y == 0.0 {
            assert_eq!(self.app().viewport.viewport_px, None, "a {size:?} window shows a viewport; {at}");
        }
    }
}
