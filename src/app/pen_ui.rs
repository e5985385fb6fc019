//! What the app does with the pen: the viewport's input while it is on (left-drag draws,
//! right-drag erases, the camera stays still), its keys and toolbar, drawing the strokes
//! into any viewport rectangle (the main window's, a projector's) and onto an export.

use super::ShadelabApp;
use super::multiview::{ViewPart, WindowLayout};
use super::pen::{PEN_COLOURS, PEN_WIDTHS};
use crate::annotate::{self, OUTLINE, Placement, Stroke};
use crate::figure::Comparison;

/// The eraser's reach around the pointer, in points.
const ERASER_POINTS: f32 = 8.0;

/// Where a window part's render lies in the viewport (physical pixels from its top-left).
fn placement(part: &ViewPart) -> Placement {
    let [x, y, w, h] = part.area;
    let origin = if part.split { [0.0, 0.0] } else { [x as f32, y as f32] };
    Placement { origin, render: part.render, clip: [x, y, w, h] }
}

impl ShadelabApp {
    /// Every part's placement in a viewport of `w × h` physical pixels.
    pub(super) fn pen_placements(&self, w: u32, h: u32) -> Vec<Placement> {
        self.view_parts(w, h).iter().map(placement).collect()
    }

    /// The viewport's input while the pen is on, instead of the camera's and the probes'.
    pub(super) fn pen_input(&mut self, ui: &egui::Ui, response: &egui::Response, rect: egui::Rect) {
        let ppp = ui.ctx().pixels_per_point();
        let places = self.pen_placements((rect.width() * ppp).round() as u32, (rect.height() * ppp).round() as u32);
        let to_px = |p: egui::Pos2| [(p.x - rect.min.x) * ppp, (p.y - rect.min.y) * ppp];
        let part_at = |px: [f32; 2]| {
            places.iter().position(|pl| {
                let [x, y, w, h] = pl.clip.map(|v| v as f32);
                (x..x + w).contains(&px[0]) && (y..y + h).contains(&px[1])
            })
        };
        if response.hovered() {
            ui.ctx().set_cursor_icon(egui::CursorIcon::Crosshair);
        }
        let pointer = response.interact_pointer_pos();
        if response.drag_started_by(egui::PointerButton::Primary) || response.clicked_by(egui::PointerButton::Primary) {
            // From where the button went down: egui starts a drag only after some movement.
            let origin = ui.input(|i| i.pointer.press_origin()).or(pointer);
            if let Some(px) = origin.map(to_px)
                && let Some(k) = part_at(px)
            {
                let place = places[k];
                let width = self.pen.width_points() * ppp / place.render[1].max(1) as f32;
                self.pen.begin(k, place.to_image(px), width);
                self.pen.drawn_in = Some(ui.ctx().viewport_id());
            }
        }
        // The other window's viewport neither extends nor ends this one's stroke.
        let mine = self.pen.drawn_in.is_none_or(|id| id == ui.ctx().viewport_id());
        if let Some(stroke) = self.pen.strokes.last().filter(|_| self.pen.drawing && mine)
            && let (Some(place), Some(p)) = (places.get(stroke.part).copied(), pointer)
        {
            self.pen.extend(place.to_image(to_px(p)), 1.0 / place.render[1].max(1) as f32);
        }
        if mine && !response.dragged_by(egui::PointerButton::Primary) {
            self.pen.end();
            self.pen.drawn_in = None;
        }
        let erasing =
            response.dragged_by(egui::PointerButton::Secondary) || response.clicked_by(egui::PointerButton::Secondary);
        if erasing
            && let Some(px) = pointer.map(to_px)
            && let Some(k) = part_at(px)
        {
            let place = places[k];
            let radius = ERASER_POINTS * ppp / place.render[1].max(1) as f32;
            self.pen.erase_near(k, place.to_image(px), radius);
        }
    }

    /// D: the pen on or off; C: clear every stroke; Backspace: remove the last one.
    pub(super) fn pen_keys(&mut self, ctx: &egui::Context) {
        let (d, c, back) = ctx.input_mut(|i| {
            (
                i.consume_key(egui::Modifiers::NONE, egui::Key::D),
                i.consume_key(egui::Modifiers::NONE, egui::Key::C),
                i.consume_key(egui::Modifiers::NONE, egui::Key::Backspace),
            )
        });
        if d {
            self.pen.on = !self.pen.on;
            let text = if self.pen.on {
                "D: pen on (right-drag erases, C clears)"
            } else {
                "D: pen off: left-drag orbits again"
            };
            self.info(text);
        }
        if c && !self.pen.strokes.is_empty() {
            self.pen.clear();
            self.info("C: strokes cleared");
        }
        if back {
            self.pen.remove_last();
        }
    }

    /// Draws every stroke into a viewport shown at `rect` (points), whichever window's: its
    /// parts are laid out for that rectangle's physical size, as the views are.
    pub fn pen_paint(&self, painter: &egui::Painter, rect: egui::Rect) {
        if self.pen.strokes.is_empty() {
            return;
        }
        let ppp = painter.ctx().pixels_per_point();
        let places = self.pen_placements((rect.width() * ppp).round() as u32, (rect.height() * ppp).round() as u32);
        let [or, og, ob, _] = OUTLINE;
        let outline = egui::Color32::from_rgb(or, og, ob);
        for stroke in &self.pen.strokes {
            let Some(place) = places.get(stroke.part) else { continue };
            let [x, y, w, h] = place.clip.map(|v| v as f32 / ppp);
            let clip = egui::Rect::from_min_size(rect.min + egui::vec2(x, y), egui::vec2(w, h)).intersect(rect);
            let painter = painter.with_clip_rect(clip.intersect(painter.clip_rect()));
            let points: Vec<egui::Pos2> = stroke
                .points
                .iter()
                .map(|&p| {
                    let [px, py] = place.to_pixel(p);
                    rect.min + egui::vec2(px / ppp, py / ppp)
                })
                .collect();
            let width = place.width_px(stroke.width) / ppp;
            let [r, g, b] = stroke.colour;
            let colour = egui::Color32::from_rgb(r, g, b);
            for (w, c) in [(annotate::outline_width_px(width * ppp) / ppp, outline), (width, colour)] {
                // Round caps: egui's lines end square.
                for end in [points.first(), points.last()].into_iter().flatten() {
                    painter.circle_filled(*end, w / 2.0, c);
                }
                if points.len() > 1 {
                    painter.line(points.clone(), egui::Stroke::new(w, c));
                }
            }
        }
    }

    /// The strokes to draw on an export of view `view` on its own (`w × h`): those of the parts
    /// showing it (with flip's one part, every view's), on the whole image. Nothing unless the
    /// export asks for annotations.
    pub(super) fn view_annotations(&self, view: usize, w: u32, h: u32) -> Vec<(Stroke, Placement)> {
        let Some([_, _, vw, vh]) = self.viewport.viewport_px.filter(|_| self.export.settings.annotations) else {
            return Vec::new();
        };
        let flip = self.effective_layout() == Some(WindowLayout::Flip);
        let parts = self.view_parts(vw, vh);
        let whole = Placement { origin: [0.0, 0.0], render: [w, h], clip: [0, 0, w, h] };
        self.pen
            .strokes
            .iter()
            .filter(|s| parts.get(s.part).is_some_and(|p| flip || p.view == view))
            .map(|s| (s.clone(), whole))
            .collect()
    }

    /// The strokes to draw on an export of the comparison `c` at `w × h`: each on its part.
    pub(super) fn figure_annotations(&self, c: &Comparison, w: u32, h: u32) -> Vec<(Stroke, Placement)> {
        if !self.export.settings.annotations {
            return Vec::new();
        }
        let places: Vec<Placement> = c
            .parts(w, h)
            .iter()
            .map(|p| Placement {
                origin: [(p.area.x - p.source.0) as f32, (p.area.y - p.source.1) as f32],
                render: [p.render_size.0, p.render_size.1],
                clip: [p.area.x, p.area.y, p.area.width, p.area.height],
            })
            .collect();
        self.pen.strokes.iter().filter_map(|s| Some((s.clone(), *places.get(s.part)?))).collect()
    }
}

/// Draws `marks` onto an exported image (nothing for none).
pub(super) fn annotate_image(image: &mut image::RgbaImage, marks: &[(Stroke, Placement)]) {
    let refs: Vec<(&Stroke, Placement)> = marks.iter().map(|(s, p)| (s, *p)).collect();
    annotate::draw(image, &refs);
}

/// The viewport's top bar's pen controls: the toggle, and its options in a menu (colours,
/// widths, "keep strokes", "Clear"), so turning the pen on never changes the bar's height
/// (and with it the viewport's size).
pub(super) fn pen_bar_ui(app: &mut ShadelabApp, ui: &mut egui::Ui) {
    ui.separator();
    ui.toggle_value(&mut app.pen.on, "Pen").on_hover_text(
        "Draw on the viewport (D): left-drag draws, right-drag erases; the camera stays still while the pen is on",
    );
    ui.menu_button("Pen options…", |ui| pen_options_ui(app, ui))
        .response
        .on_hover_text("The pen's colour and width, keep strokes across lecture steps, clear");
}

fn pen_options_ui(app: &mut ShadelabApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        for (k, (name, [r, g, b])) in PEN_COLOURS.iter().enumerate() {
            // A swatch; the chosen one framed in the text colour.
            let frame =
                if app.pen.colour == k { ui.visuals().strong_text_color() } else { egui::Color32::from_gray(60) };
            let swatch = egui::Button::new("")
                .fill(egui::Color32::from_rgb(*r, *g, *b))
                .stroke(egui::Stroke::new(2.0, frame))
                .min_size(egui::vec2(18.0, 18.0));
            if ui.add(swatch).on_hover_text(*name).clicked() {
                app.pen.colour = k;
            }
        }
    });
    ui.horizontal(|ui| {
        for (k, (name, _)) in PEN_WIDTHS.iter().enumerate() {
            ui.selectable_value(&mut app.pen.width, k, *name);
        }
    });
    ui.checkbox(&mut app.pen.keep, "keep strokes")
        .on_hover_text("Keep the strokes when the lecture's step changes (otherwise a step change clears them)");
    if ui.button("Clear").on_hover_text("Remove every stroke (C; Backspace removes the last)").clicked() {
        app.pen.clear();
    }
}
