//! What the window draws over the compare views: label chips in each view's chip colour
//! (the selected one highlighted), the split's divider and the difference's colour bar.

use super::ShadelabApp;
use super::flip::FlipStatus;
use super::multiview::{ViewPart, WindowLayout};
use super::palette::CHIP_COLORS;
use crate::figure::DifferenceSpace;

impl ShadelabApp {
    /// The chips (unless turned off), the divider, the colour bar.
    pub(super) fn overlay_ui(&self, ui: &egui::Ui, rect: egui::Rect, parts: &[ViewPart], ppp: f32) {
        let layout = self.effective_layout();
        if self.compare.labels && layout == Some(WindowLayout::Split) && parts.len() == 2 {
            let x = rect.left() + parts[1].area[0] as f32 / ppp;
            ui.painter().vline(x, rect.y_range(), egui::Stroke::new(2.0, egui::Color32::WHITE));
        }
        if layout == Some(WindowLayout::Difference) {
            self.colour_bar_ui(ui, rect);
        }
        if self.compare.labels {
            self.chips_ui(ui, rect, parts, ppp);
        }
    }

    fn chips_ui(&self, ui: &egui::Ui, rect: egui::Rect, parts: &[ViewPart], ppp: f32) {
        let texts = self.chip_texts();
        let layout = self.effective_layout();
        let font = egui::FontId::proportional(15.0);
        let chip = |pos: egui::Pos2, text: &str, view: usize, clip: egui::Rect| {
            let painter = ui.painter_at(clip);
            let color = CHIP_COLORS[view % CHIP_COLORS.len()];
            let galley = painter.layout_no_wrap(text.to_owned(), font.clone(), egui::Color32::WHITE);
            let r = egui::Rect::from_min_size(pos, galley.size()).expand2(egui::vec2(7.0, 3.0));
            painter.rect_filled(r, 5.0, egui::Color32::from_black_alpha(180));
            let selected = view == self.compare.selected;
            let stroke = if selected {
                egui::Stroke::new(3.0, color)
            } else {
                egui::Stroke::new(1.0, color.gamma_multiply(0.7))
            };
            painter.rect_stroke(r, 5.0, stroke, egui::StrokeKind::Outside);
            painter.galley(pos, galley, color);
        };
        let at =
            |a: [u32; 4]| egui::pos2(rect.left() + a[0] as f32 / ppp + 12.0, rect.top() + a[1] as f32 / ppp + 10.0);
        match layout {
            Some(WindowLayout::Difference) => {
                let text = match self.compare.flip_status {
                    FlipStatus::Shown { .. } => format!("FLIP of {} against {}", texts[1], texts[0]),
                    _ => format!("|{} − {}|", texts[0], texts[1]),
                };
                chip(at([0, 0, 0, 0]), &text, self.compare.selected, rect);
            }
            _ => {
                for p in parts {
                    let [x, y, w, h] = p.area;
                    let clip = egui::Rect::from_min_size(
                        rect.min + egui::vec2(x as f32 / ppp, y as f32 / ppp),
                        egui::vec2(w as f32 / ppp, h as f32 / ppp),
                    );
                    chip(at(p.area), &texts[p.view], p.view, clip);
                }
            }
        }
    }

    /// Dragging near the split's divider moves it (and does not orbit); whether it did.
    pub(super) fn divider_input(&mut self, ui: &egui::Ui, rect: egui::Rect, response: &egui::Response) -> bool {
        if self.effective_layout() != Some(WindowLayout::Split) || rect.width() <= 0.0 {
            return false;
        }
        let x = rect.left() + rect.width() * self.compare.divider as f32;
        let id = response.id.with("divider");
        let near = |p: egui::Pos2| (p.x - x).abs() < 8.0;
        let press = ui.input(|i| i.pointer.press_origin()).filter(|p| rect.contains(*p));
        let grabbed = ui.ctx().data(|d| d.get_temp::<bool>(id)).unwrap_or(false);
        let dragging = response.dragged_by(egui::PointerButton::Primary);
        let grab = if response.drag_started() { press.is_some_and(near) } else { grabbed && dragging };
        ui.ctx().data_mut(|d| d.insert_temp(id, grab));
        if response.hovered() && ui.input(|i| i.pointer.hover_pos()).is_some_and(near) || grab {
            ui.ctx().set_cursor_icon(egui::CursorIcon::ResizeHorizontal);
        }
        if grab && let Some(p) = ui.input(|i| i.pointer.interact_pos()) {
            self.compare.divider = f64::from((p.x - rect.left()) / rect.width()).clamp(0.02, 0.98);
        }
        grab
    }

    /// The heat map's colour bar, 0 at the bottom and the full scale at the top, in the
    /// colours of the chosen `figure::HeatMap` (the shader's table is filled from the same);
    /// for ꟻLIP its magma bar 0..1 and the mean, or "computing FLIP…" over the linear map.
    fn colour_bar_ui(&self, ui: &egui::Ui, rect: egui::Rect) {
        let painter = ui.painter_at(rect);
        let bar = egui::Rect::from_min_size(
            egui::pos2(rect.right() - 40.0, rect.top() + 40.0),
            egui::vec2(18.0, (rect.height() - 80.0).max(10.0)),
        );
        let flip = match self.compare.flip_status {
            FlipStatus::Shown { mean } => Some(mean),
            _ => None,
        };
        let map = self.inspector.heat_map;
        let color = |t: f64| if flip.is_some() { crate::figure::magma_color(t) } else { map.color(t) };
        let steps = 64;
        for s in 0..steps {
            let t = 1.0 - f64::from(s) / f64::from(steps - 1);
            let c = color(t).0;
            let y0 = bar.top() + bar.height() * s as f32 / steps as f32;
            let r = egui::Rect::from_x_y_ranges(bar.x_range(), y0..=y0 + bar.height() / steps as f32 + 0.5);
            painter.rect_filled(r, 0.0, egui::Color32::from_rgb(c[0], c[1], c[2]));
        }
        painter.rect_stroke(bar, 0.0, egui::Stroke::new(1.0, egui::Color32::WHITE), egui::StrokeKind::Outside);
        let top = match (flip, self.compare.difference) {
            (Some(_), _) => "1 FLIP".to_owned(),
            (None, DifferenceSpace::Codes) => format!("{:.0} codes", self.compare.full_scale[1]),
            (None, _) => format!("{:.3} linear", self.compare.full_scale[0]),
        };
        let font = egui::FontId::proportional(14.0);
        let mut texts = vec![
            (top, bar.left_top() + egui::vec2(-6.0, 0.0), egui::Align2::RIGHT_TOP),
            ("0".to_owned(), bar.left_bottom() + egui::vec2(-6.0, 0.0), egui::Align2::RIGHT_BOTTOM),
        ];
        let bottom_left = rect.left_bottom() + egui::vec2(12.0, -12.0);
        match self.compare.flip_status {
            FlipStatus::Shown { mean } => {
                texts.push((format!("mean FLIP {mean:.3}"), bottom_left, egui::Align2::LEFT_BOTTOM));
            }
            FlipStatus::Pending => {
                texts.push(("computing FLIP…".to_owned(), rect.center(), egui::Align2::CENTER_CENTER))
            }
            FlipStatus::Failed => {
                texts.push(("FLIP failed: linear map shown".to_owned(), rect.center(), egui::Align2::CENTER_CENTER));
            }
            FlipStatus::Off => {}
        }
        for (text, pos, align) in texts {
            let galley = painter.layout_no_wrap(text, font.clone(), egui::Color32::WHITE);
            let r = align.anchor_size(pos, galley.size());
            painter.rect_filled(r.expand(3.0), 3.0, egui::Color32::from_black_alpha(180));
            painter.galley(r.min, galley, egui::Color32::WHITE);
        }
    }
}
