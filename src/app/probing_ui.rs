//! The app's side of the probes: pinning pixels and collecting what the GPU wrote.

use super::ShadelabApp;
use super::inspector::Entry;
use super::multiview::ViewPart;
use super::plots::PlotProbe;
use super::probing::pixel_at;
use super::viewport::Shown;
use crate::scene::Params;

impl ShadelabApp {
    /// The GPU's latest probes into `probing.results` and the inspector's tables; whether
    /// another frame is needed (more on their way, or new ones to draw).
    pub(super) fn take_probes(&mut self) -> bool {
        let (results, pending) = self.viewport.paint.report(|r| (r.probes.to_vec(), r.probes_pending));
        self.inspector.probing.results = results;
        self.inspector.plot_probes = self.plot_points();
        // New answers are drawn in the next frame.
        self.inspect_results() || pending
    }

    /// The inspector's tables: the GPU column with the f64 formula at its inputs and the f64
    /// exact ray, per probe and view (one ray each; made again only when something changed).
    fn inspect_results(&mut self) -> bool {
        let views: Vec<Params> = (0..self.view_count()).map(|v| self.view(v)).collect();
        let key = (self.inspector.probing.results.clone(), views);
        if self.inspector.probing.made_from.as_ref() == Some(&key) {
            return false;
        }
        let (results, views) = &key;
        let mut entries = Vec::new();
        let mut error = None;
        for (v, (result, params)) in results.iter().zip(views).enumerate() {
            let Some(result) = result.as_ref().filter(|_| !self.inspector.probing.pixels().is_empty()) else {
                continue;
            };
            let [w, h] = result.size;
            match self.inspector.probing.inspector.inspect(&[(params, &result.probes)], w, h) {
                Ok(mut per_view) => {
                    for (k, inspection) in per_view.pop().unwrap_or_default().into_iter().enumerate() {
                        let view = crate::figure::LETTERS.get(v).copied().unwrap_or('?');
                        entries.push((k, Entry { probe: self.inspector.probing.label(k), view, inspection }));
                    }
                }
                Err(e) => error = Some(crate::error::chain(&e)),
            }
        }
        // Probe by probe, each with its views side by side in the list.
        entries.sort_by_key(|(k, e)| (*k, e.view));
        self.inspector.probing.entries = entries.into_iter().map(|(_, e)| e).collect();
        self.inspector.probing.error = error;
        self.inspector.probing.made_from = Some(key);
        true
    }

    /// Each view's probes as points on the plots (where the pixel lies on each curve).
    fn plot_points(&self) -> Vec<PlotProbe> {
        let mut points = Vec::new();
        if self.inspector.probing.pixels().is_empty() {
            return points;
        }
        for (view, result) in self.inspector.probing.results.iter().enumerate().take(self.view_count()) {
            let Some(result) = result else { continue };
            let model = self.view(view).specular.model;
            for (k, probe) in result.probes.iter().enumerate() {
                points.extend(PlotProbe::from_gpu(self.inspector.probing.label(k), view, model, probe));
            }
        }
        points
    }

    /// Forgets every probe and the GPU's answers.
    pub fn clear_probes(&mut self) {
        self.inspector.probing.clear();
        self.viewport.paint.report(|r| r.probes = Default::default());
    }

    /// Probes from the pointer: click, Shift+hover, Ctrl+click. A drag is not a click, so
    /// orbiting never moves a probe.
    pub(super) fn probe_input(&mut self, ui: &egui::Ui, response: &egui::Response, shown: &Shown) {
        // In the rendered image's pixels (the projector's, from the console's preview).
        let (rect, ppp) = (shown.rect, shown.ppp());
        let parts = self.view_parts(shown.render[0], shown.render[1]);
        let modifiers = ui.input(|i| i.modifiers);
        if response.clicked_by(egui::PointerButton::Primary)
            && let Some(pixel) = response.interact_pointer_pos().and_then(|p| pixel_at(&parts, rect, ppp, p))
        {
            if modifiers.command {
                if let Some(message) = self.inspector.probing.toggle_pin(pixel) {
                    self.info(message);
                }
            } else {
                self.inspector.probing.current = Some(pixel);
            }
        } else if modifiers.shift
            && !modifiers.command
            && let Some(pixel) = response.hover_pos().and_then(|p| pixel_at(&parts, rect, ppp, p))
        {
            self.inspector.probing.current = Some(pixel);
        }
    }

    /// The probes' numbered markers, in every part.
    pub(super) fn probe_markers_ui(&self, ui: &egui::Ui, rect: egui::Rect, parts: &[ViewPart], ppp: f32) {
        let pixels = self.inspector.probing.pixels();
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
                let label = self.inspector.probing.label(k);
                if self.inspector.probing.current.is_some() && k == 0 {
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
