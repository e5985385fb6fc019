//! Drawing the probes' labels ([`super::probe_labels`]) over a viewport, in any window.

use std::sync::Arc;

use egui::{Color32, FontId, Pos2, Rect, vec2};

use super::ShadelabApp;
use super::lecture_ui::{OVERLAY_BODY, OVERLAY_PANEL_ALPHA, OVERLAY_TEXT};
use super::multiview::ViewPart;
use super::probe_labels::{Term, label_text, marker_rect, place};
use super::viewport::Shown;

/// One label as drawn in the last frame (tests, and a second window's layout).
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeLabelShown {
    pub text: String,
    /// The label's panel, in points.
    pub rect: Rect,
    /// The probed pixel's centre, in points.
    pub pixel: Pos2,
}

fn shown_id() -> egui::Id {
    egui::Id::unique("shadelab probe labels")
}

/// The labels drawn in the last frame's presentation (empty when none were).
pub fn probe_labels_shown(ctx: &egui::Context) -> Vec<ProbeLabelShown> {
    ctx.data(|d| d.get_temp::<Arc<Vec<ProbeLabelShown>>>(shown_id())).map(|l| l.to_vec()).unwrap_or_default()
}

impl ShadelabApp {
    /// A window's labels (`on`: in presentation mode, or on the projector), unless the
    /// viewport is blanked, clear of the step's text band.
    pub(super) fn probe_labels_over(&self, ui: &egui::Ui, shown: &Shown, on: bool) {
        let rect = shown.rect;
        if !on || self.lecture.as_ref().is_some_and(|l| l.blank) {
            ui.ctx().data_mut(|d| d.remove::<Arc<Vec<ProbeLabelShown>>>(shown_id()));
            return;
        }
        let band: Vec<Rect> = self.lecture.as_ref().and_then(|l| l.overlay).map(|o| o.band).into_iter().collect();
        let parts = self.view_parts(shown.render[0], shown.render[1]);
        self.probe_labels_ui(&ui.painter_at(rect), rect, &parts, shown.ppp(), &band);
    }

    /// Each probe's label beside its marker, in every part, at the overlay's text size (of
    /// the window `painter` paints in). For any window's viewport: `rect` is its rectangle
    /// in that window's points, `parts` its layout (`view_parts` at its physical size), `ppp`
    /// that window's pixels per point; `avoid` are rectangles to keep clear (the step's text
    /// band). A probe whose table has not come back yet has no label.
    pub fn probe_labels_ui(&self, painter: &egui::Painter, rect: Rect, parts: &[ViewPart], ppp: f32, avoid: &[Rect]) {
        let pixels = self.inspector.probing.pixels();
        let mut shown = Vec::new();
        let term = Term::of(self.lecture.as_ref().and_then(|l| l.current().plot));
        let body = (painter.ctx().content_rect().height() * OVERLAY_BODY).max(12.0);
        let (font, pad) = (FontId::proportional(body), (body * 0.25).round());
        for part in parts {
            let [x, y, w, h] = part.area;
            let clip = Rect::from_min_size(rect.min + vec2(x as f32, y as f32) / ppp, vec2(w as f32, h as f32) / ppp)
                .intersect(rect);
            let origin = if part.split { [0, 0] } else { [x, y] };
            let centre = |p: [u32; 2]| {
                let at = |o: u32, v: u32| (o as f32 + v as f32 + 0.5) / ppp;
                rect.min + vec2(at(origin[0], p[0]), at(origin[1], p[1]))
            };
            let mut taken: Vec<Rect> = pixels.iter().map(|p| marker_rect(centre(*p))).collect();
            taken.extend_from_slice(avoid);
            let letter = crate::figure::LETTERS.get(part.view).copied().unwrap_or('?');
            for (k, pixel) in pixels.iter().enumerate() {
                let label = self.inspector.probing.label(k);
                let entries = &self.inspector.probing.entries;
                let Some(entry) = entries.iter().find(|e| e.probe == label && e.view == letter) else { continue };
                let text = label_text(&entry.inspection, term);
                let galley = painter.layout_no_wrap(text.clone(), font.clone(), OVERLAY_TEXT);
                let at = centre(*pixel);
                let r = place(at, galley.size() + vec2(2.0 * pad, 2.0 * pad), clip, &taken);
                taken.push(r);
                let painter = painter.with_clip_rect(clip);
                painter.rect_filled(r, pad, Color32::from_black_alpha(OVERLAY_PANEL_ALPHA));
                painter.galley(r.min + vec2(pad, pad), galley, OVERLAY_TEXT);
                shown.push(ProbeLabelShown { text, rect: r, pixel: at });
            }
        }
        painter.ctx().data_mut(|d| d.insert_temp(shown_id(), Arc::new(shown)));
    }
}
