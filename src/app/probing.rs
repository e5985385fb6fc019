//! The pixel inspector's input and markers: a click without dragging probes a pixel (a drag
//! still orbits, a double-click still resets the camera), Shift+hover probes live under the
//! pointer, Ctrl+click pins up to four probes, drawn as numbered markers. A probe is a pixel
//! of the views' full-resolution images; every view is probed at it (all the parts of a
//! layout render at one size), and the GPU's answers come back a frame or two later.

use super::ShadelabApp;
use super::inspector::{self, Entry};
use super::multiview::ViewPart;
use super::paint::ProbeResult;
use super::plots::{self, PlotProbe};
use crate::scene::Params;

/// Pinned probes at most (plus the current one).
pub const MAX_PINS: usize = 4;

/// Where the user probes, and what the GPU said.
#[derive(Debug, Default)]
pub struct Probing {
    /// The last click's pixel, or the pixel under the pointer while Shift is held.
    pub current: Option<[u32; 2]>,
    /// Ctrl+click pins, numbered 1.. in order.
    pub pinned: Vec<[u32; 2]>,
    /// The GPU's answers by view: the pixels asked (in the rendered target, so at reduced
    /// resolution while dragging), the target's size, and one probe per pixel.
    pub results: Vec<Option<ProbeResult>>,
    /// The f64 columns of the results, remade only when the results change.
    pub entries: Vec<Entry>,
    /// What `entries` were made from (the results and the views' params).
    made_from: Option<(Vec<Option<ProbeResult>>, Vec<Params>)>,
    inspector: crate::inspect::Inspector,
    /// Why the table could not be made (e.g. a texture file that vanished).
    pub error: Option<String>,
}

impl Probing {
    /// Every probe's pixel: the current one first, then the pins.
    pub fn pixels(&self) -> Vec<[u32; 2]> {
        self.current.iter().chain(&self.pinned).copied().collect()
    }

    /// The label of probe `k` of [`Probing::pixels`]: "·" for the current one, then 1, 2, …
    pub fn label(&self, k: usize) -> String {
        match (self.current.is_some(), k) {
            (true, 0) => "·".into(),
            (true, k) => k.to_string(),
            (false, k) => (k + 1).to_string(),
        }
    }

    /// Forgets every probe.
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    /// Pins `pixel` (a pin already there is removed instead: Ctrl+click toggles).
    fn toggle_pin(&mut self, pixel: [u32; 2]) -> Option<String> {
        if let Some(k) = self.pinned.iter().position(|p| near(*p, pixel)) {
            self.pinned.remove(k);
            return Some(format!("probe {} unpinned", k + 1));
        }
        if self.pinned.len() >= MAX_PINS {
            return Some(format!("at most {MAX_PINS} pinned probes: Ctrl+click one to unpin it"));
        }
        self.pinned.push(pixel);
        None
    }
}

/// Two pixels a Ctrl+click cannot tell apart (a pin's marker is about this wide).
fn near(a: [u32; 2], b: [u32; 2]) -> bool {
    a[0].abs_diff(b[0]) <= 4 && a[1].abs_diff(b[1]) <= 4
}

/// The pixel of a part's full-resolution render under `pos` (logical points), if any.
fn pixel_at(parts: &[ViewPart], rect: egui::Rect, ppp: f32, pos: egui::Pos2) -> Option<[u32; 2]> {
    let (x, y) = ((pos.x - rect.left()) * ppp, (pos.y - rect.top()) * ppp);
    if x < 0.0 || y < 0.0 {
        return None;
    }
    let (x, y) = (x as u32, y as u32);
    let part = parts.iter().find(|p| {
        let [px, py, w, h] = p.area;
        (px..px + w).contains(&x) && (py..py + h).contains(&y)
    })?;
    // A split's views are whole-viewport images; the other parts start at their corner.
    let origin = if part.split { [0, 0] } else { [part.area[0], part.area[1]] };
    let pixel = [x - origin[0], y - origin[1]];
    (pixel[0] < part.render[0] && pixel[1] < part.render[1]).then_some(pixel)
}

impl ShadelabApp {
    /// The GPU's latest probes into `probing.results` and the inspector's tables; whether
    /// another frame is needed (more on their way, or new ones to draw).
    pub(super) fn take_probes(&mut self) -> bool {
        let (results, pending) = self.paint.report(|r| (r.probes.to_vec(), r.probes_pending));
        self.probing.results = results;
        self.plot_probes = self.plot_points();
        // New answers are drawn in the next frame.
        self.inspect_results() || pending
    }

    /// The inspector's tables: the GPU column with the f64 formula at its inputs and the f64
    /// exact ray, per probe and view (one ray each; made again only when something changed).
    fn inspect_results(&mut self) -> bool {
        let views: Vec<Params> = (0..self.view_count()).map(|v| self.view(v)).collect();
        let key = (self.probing.results.clone(), views);
        if self.probing.made_from.as_ref() == Some(&key) {
            return false;
        }
        let (results, views) = &key;
        let mut entries = Vec::new();
        let mut error = None;
        for (v, (result, params)) in results.iter().zip(views).enumerate() {
            let Some(result) = result.as_ref().filter(|_| !self.probing.pixels().is_empty()) else { continue };
            let [w, h] = result.size;
            match self.probing.inspector.inspect(&[(params, &result.probes)], w, h) {
                Ok(mut per_view) => {
                    for (k, inspection) in per_view.pop().unwrap_or_default().into_iter().enumerate() {
                        let view = crate::figure::LETTERS.get(v).copied().unwrap_or('?');
                        entries.push((k, Entry { probe: self.probing.label(k), view, inspection }));
                    }
                }
                Err(e) => error = Some(crate::error::chain(&e)),
            }
        }
        // Probe by probe, each with its views side by side in the list.
        entries.sort_by_key(|(k, e)| (*k, e.view));
        self.probing.entries = entries.into_iter().map(|(_, e)| e).collect();
        self.probing.error = error;
        self.probing.made_from = Some(key);
        true
    }

    /// The inspector's window while any probe is set; closing it clears the probes.
    pub(super) fn inspector_window(&mut self, ctx: &egui::Context) {
        if self.probing.pixels().is_empty() {
            return;
        }
        let mut open = true;
        let screen = ctx.content_rect();
        let height = (screen.height() * 0.4).max(120.0);
        // Bottom left, over the controls and the viewport's lower edge: the scene's middle
        // (where one probes) stays in view; the user can move it.
        egui::Window::new("Pixel inspector")
            .open(&mut open)
            .pivot(egui::Align2::LEFT_BOTTOM)
            .default_pos(egui::pos2(screen.left() + 8.0, screen.bottom() - 32.0))
            .default_width(560.0)
            .max_height(height)
            .collapsible(true)
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    if ui.button("Clear probes").clicked() {
                        self.clear_probes();
                    }
                    ui.label("click: probe · Shift+hover: live · Ctrl+click: pin (up to 4)");
                });
                if let Some(e) = &self.probing.error {
                    ui.colored_label(ui.visuals().error_fg_color, e);
                }
                inspector::show(ui, &self.probing.entries);
            });
        if !open {
            self.clear_probes();
        }
    }

    /// Each view's probes as points on the plots (where the pixel lies on each curve).
    fn plot_points(&self) -> Vec<PlotProbe> {
        let mut points = Vec::new();
        if self.probing.pixels().is_empty() {
            return points;
        }
        for (view, result) in self.probing.results.iter().enumerate().take(self.view_count()) {
            let Some(result) = result else { continue };
            let model = self.view(view).specular.model;
            for (k, probe) in result.probes.iter().enumerate().filter(|(_, p)| p.hit) {
                let angle_deg = probe
                    .lights
                    .iter()
                    .filter_map(|l| l.specular_cosine)
                    .map(|c| plots::lobe_angle_deg(model, f64::from(c)))
                    .collect();
                points.push(PlotProbe {
                    label: self.probing.label(k),
                    view,
                    angle_deg,
                    n_dot_v: f64::from(probe.n_dot_v),
                    distances: probe.lights.iter().map(|l| f64::from(l.distance)).collect(),
                    linear: probe.linear.map(f64::from),
                });
            }
        }
        points
    }

    /// Forgets every probe and the GPU's answers.
    pub fn clear_probes(&mut self) {
        self.probing.clear();
        self.paint.report(|r| r.probes = Default::default());
    }

    /// Probes from the pointer: click, Shift+hover, Ctrl+click. A drag is not a click, so
    /// orbiting never moves a probe.
    pub(super) fn probe_input(&mut self, ui: &egui::Ui, response: &egui::Response, rect: egui::Rect) {
        let ppp = ui.ctx().pixels_per_point();
        let parts = self.view_parts((rect.width() * ppp).round() as u32, (rect.height() * ppp).round() as u32);
        let modifiers = ui.input(|i| i.modifiers);
        if response.clicked_by(egui::PointerButton::Primary)
            && let Some(pixel) = response.interact_pointer_pos().and_then(|p| pixel_at(&parts, rect, ppp, p))
        {
            if modifiers.command {
                if let Some(message) = self.probing.toggle_pin(pixel) {
                    self.info(message);
                }
            } else {
                self.probing.current = Some(pixel);
            }
        } else if modifiers.shift
            && !modifiers.command
            && let Some(pixel) = response.hover_pos().and_then(|p| pixel_at(&parts, rect, ppp, p))
        {
            self.probing.current = Some(pixel);
        }
    }

    /// The probes' numbered markers, in every part.
    pub(super) fn probe_markers_ui(&self, ui: &egui::Ui, rect: egui::Rect, parts: &[ViewPart], ppp: f32) {
        let pixels = self.probing.pixels();
        if pixels.is_empty() {
            return;
        }
        let font = egui::FontId::proportional(13.0);
        for part in parts {
            let [x, y, w, h] = part.area;
            let clip = egui::Rect::from_min_size(
                rect.min + egui::vec2(x as f32 / ppp, y as f32 / ppp),
                egui::vec2(w as f32 / ppp, h as f32 / ppp),
            );
            let painter = ui.painter_at(clip.intersect(rect));
            let origin = if part.split { [0, 0] } else { [x, y] };
            for (k, pixel) in pixels.iter().enumerate() {
                let centre = rect.min
                    + egui::vec2(
                        (origin[0] as f32 + pixel[0] as f32 + 0.5) / ppp,
                        (origin[1] as f32 + pixel[1] as f32 + 0.5) / ppp,
                    );
                // A ring, so the probed pixel itself stays visible.
                painter.circle_stroke(centre, 6.0, egui::Stroke::new(3.0, egui::Color32::BLACK));
                painter.circle_stroke(centre, 6.0, egui::Stroke::new(1.5, egui::Color32::WHITE));
                let label = self.probing.label(k);
                if self.probing.current.is_some() && k == 0 {
                    // The current probe: cross-hair ticks outside the ring instead of a number.
                    for d in [egui::vec2(1.0, 0.0), egui::vec2(-1.0, 0.0), egui::vec2(0.0, 1.0), egui::vec2(0.0, -1.0)]
                    {
                        let (a, b) = (centre + d * 8.0, centre + d * 14.0);
                        painter.line_segment([a, b], egui::Stroke::new(3.0, egui::Color32::BLACK));
                        painter.line_segment([a, b], egui::Stroke::new(1.5, egui::Color32::WHITE));
                    }
                    continue;
                }
                let pos = centre + egui::vec2(8.0, -8.0);
                let galley = painter.layout_no_wrap(label, font.clone(), egui::Color32::WHITE);
                let r = egui::Rect::from_min_size(pos, galley.size()).expand(2.0);
                painter.rect_filled(r, 3.0, egui::Color32::from_black_alpha(190));
                painter.galley(pos, galley, egui::Color32::WHITE);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn part(view: usize, area: [u32; 4]) -> ViewPart {
        ViewPart { view, area, render: [area[2], area[3]], split: false }
    }

    #[test]
    fn a_pointer_maps_to_its_parts_pixel() {
        let rect = egui::Rect::from_min_size(egui::pos2(100.0, 50.0), egui::vec2(400.0, 300.0));
        let parts = [part(0, [0, 0, 200, 300]), part(1, [200, 0, 200, 300])];
        // Pixel 10,20 of view B (the right half) at 1 physical pixel per point.
        assert_eq!(pixel_at(&parts, rect, 1.0, egui::pos2(310.5, 70.5)), Some([10, 20]));
        assert_eq!(pixel_at(&parts, rect, 1.0, egui::pos2(110.5, 70.5)), Some([10, 20]));
        // Two physical pixels per point.
        assert_eq!(pixel_at(&parts, rect, 2.0, egui::pos2(110.5, 70.5)), Some([21, 41]));
        assert_eq!(pixel_at(&parts, rect, 1.0, egui::pos2(99.0, 70.0)), None);
        let split = [ViewPart { split: true, render: [400, 300], ..part(1, [150, 0, 250, 300]) }];
        assert_eq!(pixel_at(&split, rect, 1.0, egui::pos2(300.5, 70.5)), Some([200, 20]));
    }

    #[test]
    fn ctrl_click_pins_up_to_four_and_unpins() {
        let mut p = Probing::default();
        for k in 0..MAX_PINS as u32 {
            assert_eq!(p.toggle_pin([k * 20, 5]), None);
        }
        assert!(p.toggle_pin([200, 5]).is_some_and(|m| m.contains("at most 4")));
        assert_eq!(p.pinned.len(), MAX_PINS);
        assert!(p.toggle_pin([21, 6]).is_some_and(|m| m.contains("unpinned")));
        assert_eq!(p.pinned, vec![[0, 5], [40, 5], [60, 5]]);
        p.current = Some([1, 1]);
        assert_eq!(p.pixels()[0], [1, 1]);
        assert_eq!((p.label(0), p.label(1)), ("·".to_string(), "1".to_string()));
    }
}
