//! The viewport widget: its size in physical pixels, reduced resolution while dragging,
//! the camera's mouse controls and the presentation overlay.

use super::multiview::{ViewPart, WindowLayout};
use super::paint::{Job, Paint, ViewportCallback};
use super::{MAX_DRAG_SCALE, PREVIEW_SPHERE_SEGMENTS, SLOW_FRAME_MS, ShadelabApp, formulas};
use crate::gpu::TermOutput;
use crate::presets;

/// Where a window shows the views: its rectangle (points) and physical pixels there, the
/// size the views render at, and which window's viewport it is. The main window shows its own
/// renders one texel per pixel; while the projector window is open, that window records them
/// at its size and the lecturer's console previews the same image, scaled.
#[derive(Debug, Clone, Copy)]
pub(super) struct Shown {
    pub(super) rect: egui::Rect,
    pub(super) px: [u32; 4],
    pub(super) render: [u32; 2],
    pub(super) surface: Surface,
}

impl Shown {
    /// This window records the views' renders (every window but the console's preview).
    pub(super) fn records(&self) -> bool {
        self.surface != Surface::Console
    }

    /// The image's rendered pixels per point (the window's own pixels per point when it shows
    /// its renders one to one).
    pub(super) fn ppp(&self) -> f32 {
        self.render[0] as f32 / self.rect.width().max(1e-3)
    }

    /// The window's physical pixels per rendered pixel.
    pub(super) fn zoom(&self) -> f32 {
        self.px[2] as f32 / self.render[0].max(1) as f32
    }
}

/// Which window's viewport is drawn: the main window's, the lecturer's console's preview of
/// the projector's image, or the projector window's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Surface {
    Main,
    Console,
    Projector,
}

/// A rectangle snapped to physical pixels (so each texel lands on exactly one pixel), and
/// those pixels.
pub(super) fn snapped(r: egui::Rect, ppp: f32) -> (egui::Rect, [u32; 4]) {
    let snap = |v: egui::Pos2| egui::pos2((v.x * ppp).round() / ppp, (v.y * ppp).round() / ppp);
    let rect = egui::Rect::from_min_max(snap(r.min), snap(r.max));
    let px = [
        (rect.min.x * ppp).round().max(0.0) as u32,
        (rect.min.y * ppp).round().max(0.0) as u32,
        (rect.width() * ppp).round().max(0.0) as u32,
        (rect.height() * ppp).round().max(0.0) as u32,
    ];
    (rect, px)
}

impl ShadelabApp {
    pub(super) fn viewport_ui(&mut self, ui: &mut egui::Ui) {
        let ppp = ui.ctx().pixels_per_point();
        let avail = ui.available_rect_before_wrap();
        // With the projector open the console shows its image, scaled to fit.
        let projected = self.projector.render_size();
        let (rect, px) = snapped(projected.map_or(avail, |size| super::projector::fit(avail, size)), ppp);
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let surface = if projected.is_some() { Surface::Console } else { Surface::Main };
        let shown = Shown { rect, px, render: projected.unwrap_or([px[2], px[3]]), surface };
        // Probes stay on their surface points when the rendered size changes.
        self.fit_probes(shown.render[0], shown.render[1]);
        self.viewport_input(ui, &response, &shown);
        if px[2] == 0 || px[3] == 0 {
            // Minimised or squeezed to nothing: nothing to render.
            self.viewport.viewport_px = None;
            return;
        }
        self.viewport.viewport_px = Some(px);
        if shown.records() {
            self.viewport.render_px = Some(shown.render);
        }
        let dragging = ui.ctx().dragged_id().is_some() || response.dragged() || self.projector.dragging;
        self.drag_scale(ui, dragging);
        self.viewport_contents(ui, &shown);
    }

    /// The camera, probe (and divider) input on a viewport's response.
    pub(super) fn viewport_input(&mut self, ui: &egui::Ui, response: &egui::Response, shown: &Shown) {
        // While the pen is on, left-drag draws: no orbit, no probe, no divider.
        if self.pen.on {
            self.pen_input(ui, response, shown.rect);
        } else if !self.divider_input(ui, shown.rect, response) {
            self.camera_input(ui, response);
            self.probe_input(ui, response, shown);
        }
    }

    /// Halves the resolution while a drag is slow, and back to full once it stops.
    fn drag_scale(&mut self, ui: &egui::Ui, dragging: bool) {
        let last = self.last_render_ms().unwrap_or(0.0);
        // The whole frame counts (egui's own drawing too): while dragging, frames are paced by
        // input, so the time since the last one is what the user feels.
        let frame_ms = f64::from(ui.input(|i| i.unstable_dt)) * 1e3;
        if dragging {
            if (last > SLOW_FRAME_MS || frame_ms > SLOW_FRAME_MS) && self.viewport.scale < MAX_DRAG_SCALE {
                self.viewport.scale *= 2;
            } else if last < SLOW_FRAME_MS / 8.0 && frame_ms < SLOW_FRAME_MS / 2.0 && self.viewport.scale > 1 {
                self.viewport.scale /= 2;
            }
        } else if self.viewport.scale != 1 {
            // Full resolution again once the input stops.
            self.viewport.scale = 1;
            ui.ctx().request_repaint();
        }
    }

    /// What a window's viewport shows: the views (or their absence), then what is drawn over
    /// them: in presentation mode the overlay and the probes' labels (the projector labels
    /// its probes always; the console's preview has neither: its inspector has the tables).
    pub(super) fn viewport_contents(&mut self, ui: &egui::Ui, shown: &Shown) {
        let overlays = shown.records();
        let rect = shown.rect;
        if self.viewport.paint.render_state().is_some() {
            self.paint_views(ui, shown);
        } else {
            ui.painter().rect_filled(rect, 0.0, egui::Color32::from_gray(26));
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "no GPU renderer",
                egui::FontId::proportional(20.0),
                egui::Color32::WHITE,
            );
        }
        // The pen's strokes over the image, under the overlay's text (both windows' alike).
        self.pen_paint(ui.painter(), rect);
        if self.lecture.as_ref().is_some_and(|l| l.blank) {
            ui.painter().rect_filled(rect, 0.0, egui::Color32::BLACK);
        } else if overlays && self.presentation.on && self.lecture.is_some() {
            self.lecture_overlay(ui, rect);
        } else if overlays && self.presentation.on {
            self.presentation_overlay(ui, rect);
        }
        let labels = (self.presentation.on && overlays) || shown.surface == Surface::Projector;
        self.probe_labels_over(ui, shown, labels);
    }

    /// Orbit with left-drag, pan with right-drag, zoom with the wheel, reset on double-click.
    pub(super) fn camera_input(&mut self, ui: &egui::Ui, response: &egui::Response) {
        let cam = &mut self.params.camera;
        if response.double_clicked() {
            let preset = self.preset.as_deref().and_then(|n| presets::load_any(n).ok());
            *cam = match preset {
                Some(presets::Preset::Single(p)) => p.camera,
                Some(presets::Preset::Compare(c)) => c.views[0].camera.clone(),
                None => Default::default(),
            };
            return;
        }
        if response.dragged_by(egui::PointerButton::Primary) {
            let d = response.drag_delta();
            cam.yaw = (cam.yaw - f64::from(d.x) * 0.4).clamp(-3600.0, 3600.0);
            cam.pitch = (cam.pitch + f64::from(d.y) * 0.4).clamp(-89.0, 89.0);
        }
        if response.dragged_by(egui::PointerButton::Secondary) {
            let d = response.drag_delta();
            let view = cam.view_from_world();
            let right = glam::DVec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x);
            let up = glam::DVec3::new(view.x_axis.y, view.y_axis.y, view.z_axis.y);
            let k = cam.distance * 0.002;
            let t = glam::DVec3::from(cam.target) - right * f64::from(d.x) * k + up * f64::from(d.y) * k;
            let lim = crate::scene::POSITION_LIMIT;
            cam.target = t.clamp(glam::DVec3::splat(-lim), glam::DVec3::splat(lim)).to_array();
        }
        if response.hovered() {
            // Straight from the wheel events: one zoom step per event, no smoothing frames.
            let scroll: f32 = ui.input(|i| {
                i.events
                    .iter()
                    .map(|e| match e {
                        egui::Event::MouseWheel { unit, delta, .. } => match unit {
                            egui::MouseWheelUnit::Point => delta.y,
                            egui::MouseWheelUnit::Line => delta.y * 40.0,
                            egui::MouseWheelUnit::Page => delta.y * 400.0,
                        },
                        _ => 0.0,
                    })
                    .sum()
            });
            if scroll != 0.0 {
                cam.distance = (cam.distance * (-f64::from(scroll) * 0.002).exp()).clamp(0.05, 500.0);
            }
        }
    }

    pub(super) fn presentation_overlay(&self, ui: &egui::Ui, rect: egui::Rect) {
        let painter = ui.painter_at(rect);
        let big = egui::FontId::monospace(26.0);
        let shadow = egui::Color32::from_black_alpha(170);
        // Below the compared views' label chips; wrapped inside the viewport (a big plot may
        // narrow it).
        let chips = self.view_count() > 1 && self.compare.labels;
        let mut y = rect.top() + if chips { 50.0 } else { 20.0 };
        let wrap = (rect.width() - 52.0).max(100.0);
        for line in formulas::formula_summary(&self.params) {
            let galley = painter.layout(line, big.clone(), egui::Color32::WHITE, wrap);
            let r = egui::Rect::from_min_size(egui::pos2(rect.left() + 20.0, y), galley.size()).expand(6.0);
            painter.rect_filled(r, 4.0, shadow);
            y += galley.size().y + 16.0;
            painter.galley(r.min + egui::vec2(6.0, 6.0), galley, egui::Color32::WHITE);
        }
        let hint = "B Phong/Blinn · Space gamma · L 1/d or 1/d² · F flip · P plot · F1 keys · Ctrl+S export · F11 exit";
        let galley = painter.layout(hint.into(), egui::FontId::proportional(22.0), egui::Color32::WHITE, wrap);
        let pos = egui::pos2(rect.left() + 20.0, rect.bottom() - galley.size().y - 20.0);
        painter.rect_filled(egui::Rect::from_min_size(pos, galley.size()).expand(6.0), 4.0, shadow);
        painter.galley(pos, galley, egui::Color32::WHITE);
    }
}

impl ShadelabApp {
    /// One paint callback per part, each clipped to its part; the first carries every
    /// view's render job for this frame (all recorded in one `prepare`).
    fn paint_views(&mut self, ui: &egui::Ui, shown: &Shown) {
        let (rect, px, ppp) = (shown.rect, shown.px, shown.ppp());
        let parts = self.view_parts(shown.render[0], shown.render[1]);
        let difference = self.effective_layout() == Some(WindowLayout::Difference);
        if self.effective_layout() == Some(WindowLayout::Grid) && parts.len() == 3 {
            // The grid's empty fourth cell: the background code, as in the CLI's figure.
            let gray = egui::Color32::from_gray(crate::scene::BACKGROUND_CODE);
            ui.painter().rect_filled(rect, 0.0, gray);
        }
        let (mut jobs, flip) = if shown.records() {
            let flip = self.flip_frame(ui, parts[0].render);
            let mut jobs = self.view_jobs(&parts, difference);
            self.viewport.reference = self.error_reference(ui, &jobs);
            jobs.extend(self.thumbnail_job());
            (jobs, flip)
        } else {
            (Vec::new(), None)
        };
        let reference = self.viewport.reference.clone();
        self.viewport.paint.set_heat_map(self.inspector.heat_map);
        let (zoom, scale) = (shown.zoom(), shown.zoom() * self.viewport.scale as f32);
        for (k, part) in parts.iter().enumerate() {
            let [x, y, w, h] = part.area;
            let clip = egui::Rect::from_min_size(
                rect.min + egui::vec2(x as f32 / ppp, y as f32 / ppp),
                egui::vec2(w as f32 / ppp, h as f32 / ppp),
            );
            // A split's views are both whole-viewport images, each shown on its side.
            let (ox, oy) = if part.split { (0, 0) } else { (x, y) };
            let origin = [px[0] as f32 + ox as f32 * zoom, px[1] as f32 + oy as f32 * zoom];
            let paint = if difference {
                self.difference_paint()
            } else if let (0, Some((reference, generation))) = (part.view, reference.clone()) {
                Paint::ErrorVsReference { slot: 0, reference, generation }
            } else if self.inspector.false_colour.term() != TermOutput::Off {
                Paint::FalseColour { slot: part.view, term: self.inspector.false_colour.term() }
            } else {
                Paint::View(part.view)
            };
            let callback = ViewportCallback {
                jobs: if k == 0 { std::mem::take(&mut jobs) } else { Vec::new() },
                paint,
                origin_px: origin,
                scale,
                flip: if k == 0 { flip } else { None },
            };
            let target_rect = if part.split { rect } else { clip };
            callback.add_to(&ui.painter().with_clip_rect(clip.intersect(rect)), target_rect);
            if difference {
                break;
            }
        }
        if self.view_count() > 1 {
            self.overlay_ui(ui, rect, &parts, ppp);
        }
        self.probe_markers_ui(ui, rect, &parts, ppp);
        self.false_colour_legend(ui, rect, difference, reference.is_some());
    }

    /// This frame's render jobs for the views of `parts` (with the console's thumbnail of the
    /// next lecture step while the projector is open).
    fn view_jobs(&self, parts: &[ViewPart], difference: bool) -> Vec<Job> {
        let scale = self.viewport.scale;
        // |A − B| needs both views rendered at the viewport's size.
        let wanted: Vec<(usize, [u32; 2])> = if difference {
            vec![(0, parts[0].render), (1, parts[0].render)]
        } else {
            parts.iter().map(|p| (p.view, p.render)).collect()
        };
        let probe_pixels = self.inspector.probing.pixels();
        wanted
            .into_iter()
            .map(|(v, render)| {
                let mut params = self.view(v);
                if scale >= MAX_DRAG_SCALE {
                    // At the lowest preview resolution the rasteriser's triangle setup
                    // dominates: a coarser sphere looks the same there, and the full one
                    // returns on release.
                    params.scene.sphere_segments = params.scene.sphere_segments.min(PREVIEW_SPHERE_SEGMENTS);
                }
                let size = [render[0].div_ceil(scale), render[1].div_ceil(scale)];
                // While dragging the probes follow into the reduced target.
                let inspect = probe_pixels
                    .iter()
                    .map(|p| [p[0] / scale, p[1] / scale])
                    .filter(|p| p[0] < size[0] && p[1] < size[1])
                    .collect();
                let term = if difference { TermOutput::Off } else { self.inspector.false_colour.term() };
                Job { slot: v, params, size, inspect, term }
            })
            .collect()
    }
}
