//! Keyboard shortcuts: the lecture's toggles (B, Space, L), flip (F), the big plot (P), the
//! guided lecture's steps (PageDown / PageUp, arrows, F5, ".") and the Keys window.

use egui::{Key, Modifiers};

use super::{ShadelabApp, formulas, plots};
use crate::scene::{AttenuationMode, Encode, SpecularModel, TextureFormat};

impl ShadelabApp {
    /// B: Phong ↔ Blinn-Phong, each keeping its own exponent.
    pub fn toggle_specular_model(&mut self) {
        self.params.specular.model = match self.params.specular.model {
            SpecularModel::Phong => SpecularModel::BlinnPhong,
            _ => SpecularModel::Phong,
        };
    }

    /// Space: the lecture's gamma switch, output encode and texture sRGB decode together.
    pub fn toggle_gamma(&mut self) {
        let on = self.params.output.encode != Encode::None || self.params.texture.format == TextureFormat::Srgb;
        if on {
            if self.params.output.encode != Encode::None {
                self.gamma_on_encode = self.params.output.encode;
            }
            self.params.output.encode = Encode::None;
            self.params.texture.format = TextureFormat::Unorm;
        } else {
            self.params.output.encode = self.gamma_on_encode;
            self.params.texture.format = TextureFormat::Srgb;
        }
    }

    /// L: 1/d ↔ 1/d²; from none or Kc-Kl-Kq it selects 1/d.
    pub fn toggle_attenuation(&mut self) {
        self.params.attenuation.mode = match self.params.attenuation.mode {
            AttenuationMode::Linear => AttenuationMode::Quadratic,
            _ => AttenuationMode::Linear,
        };
    }

    /// P: the big plot beside the viewport in presentation mode: none → lobes → rim/cel →
    /// transfer → attenuation → none.
    pub fn cycle_big_plot(&mut self) {
        self.presentation.big_plot = plots::PlotKind::cycle(self.presentation.big_plot);
        let what = self.presentation.big_plot.map_or("none", plots::PlotKind::name);
        let hint = if self.presentation.on { "" } else { " (shown in presentation mode, F11)" };
        self.info(format!("P: big plot {what}{hint}"));
    }

    pub(super) fn handle_keys(&mut self, ctx: &egui::Context) {
        // Shortcuts only when no widget has keyboard focus: Space must not also press a
        // focused button or type into a field.
        let focused = ctx.memory(|m| m.focused().is_some()) || super::file_dialog::is_open(ctx);
        self.lecture_keys(ctx, focused);
        if focused {
            return;
        }
        self.pen_keys(ctx);
        let (b, space, l, f, p, help, save, f11, esc, w) = ctx.input_mut(|i| {
            let question = i.events.iter().any(|e| matches!(e, egui::Event::Text(t) if t == "?"));
            (
                i.consume_key(Modifiers::NONE, Key::B),
                i.consume_key(Modifiers::NONE, Key::Space),
                i.consume_key(Modifiers::NONE, Key::L),
                i.consume_key(Modifiers::NONE, Key::F),
                i.consume_key(Modifiers::NONE, Key::P),
                i.consume_key(Modifiers::NONE, Key::F1) || i.key_pressed(Key::Questionmark) || question,
                i.consume_key(Modifiers::COMMAND, Key::S),
                i.consume_key(Modifiers::NONE, Key::F11),
                i.consume_key(Modifiers::NONE, Key::Escape),
                i.consume_key(Modifiers::NONE, Key::W),
            )
        });
        if b {
            self.toggle_specular_model();
            let model = self.params.specular.model;
            self.info(format!("B: {model:?}, exponent {}", self.params.specular.exponent()));
        }
        if space {
            self.toggle_gamma();
            let on = self.params.output.encode != Encode::None;
            self.info(format!("Space: gamma correction {}", if on { "on" } else { "off" }));
        }
        if l {
            self.toggle_attenuation();
            self.info(format!("L: attenuation {}", formulas::attenuation_name(self.params.attenuation.mode)));
        }
        if f {
            self.flip();
        }
        if p {
            self.cycle_big_plot();
        }
        if help {
            self.window.show_keys = !self.window.show_keys;
        }
        if save {
            self.export_viewport();
        }
        if f11 {
            self.presentation.on = !self.presentation.on;
        }
        if w {
            self.set_projector(!self.projector.open);
        }
        if esc {
            self.window.show_keys = false;
            self.presentation.on = false;
        }
    }

    pub(super) fn keys_window(&mut self, ctx: &egui::Context) {
        let mut open = self.window.show_keys;
        egui::Window::new("Keys").open(&mut open).collapsible(false).resizable(false).show(ctx, |ui| {
            egui::Grid::new("keys").striped(true).show(ui, |ui| {
                for (k, what) in KEYS {
                    ui.monospace(*k);
                    ui.label(*what);
                    ui.end_row();
                }
            });
            ui.label("Shortcuts work when no text field or button has keyboard focus; the lecture's PageDown, PageUp, F5 and \".\" also while a button or slider has it (not a text field).");
            ui.label("With the projector window open every key acts in either window (F11 and Esc there: its full screen).");
            ui.label("A presentation clicker sends PageDown / PageUp (or the arrows), F5, Esc, \".\" and \"b\": its \"b\" toggles the model as B does.");
        });
        self.window.show_keys = open && self.window.show_keys;
    }
}

/// Every shortcut, for the Keys window and the README.
pub const KEYS: &[(&str, &str)] = &[
    ("B", "toggle Phong / Blinn-Phong (each keeps its exponent: 8 and 32)"),
    ("Space", "toggle gamma correction: output encode and the texture's sRGB decode together"),
    ("L", "toggle attenuation 1/d / 1/d² (from none or Kc-Kl-Kq: 1/d)"),
    ("F", "compare views: flip A / B in place (switches to the flip layout first)"),
    ("P", "presentation mode: cycle the big plot beside the viewport (none, lobes, rim/cel, transfer, attenuation)"),
    ("PageDown, Right, Down", "lecture: next step (a clicker's forward button; presenting: a step's pages first)"),
    ("PageUp, Left, Up", "lecture: previous step (a clicker's back button; presenting: a page back first)"),
    ("F5", "lecture: presentation mode from step 1"),
    ("Shift+F5", "lecture: presentation mode at this step"),
    (".", "lecture: blank the viewport (black); \".\" again or a step key shows it"),
    ("F1 or ?", "show or hide this list"),
    (
        "Ctrl+Z",
        "undo the last change of the scene (a slider drag, a toggle, a preset or file, a view edit, a lecture step)",
    ),
    ("Ctrl+Shift+Z, Ctrl+Y", "redo what was undone"),
    ("Ctrl+S", "export the viewport as PNG at the export resolution"),
    ("F11", "presentation mode (Esc leaves it); in the projector window: its full screen"),
    ("W", "projector window: open or close it (this window becomes the lecturer's console)"),
    ("D", "pen on / off: left-drag draws on the viewport, right-drag erases (the camera stays still)"),
    ("C, Backspace", "pen: clear every stroke; Backspace removes the last one"),
    ("left-drag", "orbit the camera"),
    ("right-drag", "pan"),
    ("wheel", "zoom"),
    ("double-click", "reset the camera to the preset's"),
];
