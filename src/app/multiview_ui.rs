//! The app's side of the views: adding, removing and laying them out.

use super::ShadelabApp;
use super::multiview::{SECTIONS, ViewPart, WindowLayout};
use super::palette::CHIP_COLORS;
use crate::figure::{Comparison, DifferenceSpace, LETTERS, Layout};
use crate::scene::Params;
use crate::{export, presets};
use std::path::Path;

impl ShadelabApp {
    /// How many views there are (1: the single view).
    pub fn view_count(&self) -> usize {
        self.compare.views.len()
    }

    /// View `i` as it is now (the selected one is `params`), seen through the shared camera.
    pub fn view(&self, i: usize) -> Params {
        let mut p = if i == self.compare.selected { self.params.clone() } else { self.compare.views[i].clone() };
        p.camera = self.params.camera.clone();
        p
    }

    /// Every view as it is now.
    pub fn all_views(&self) -> Vec<Params> {
        (0..self.view_count()).map(|i| self.view(i)).collect()
    }

    /// Makes view `i` the one the controls edit; the camera stays.
    pub fn select_view(&mut self, i: usize) {
        if i >= self.view_count() || i == self.compare.selected {
            return;
        }
        let camera = self.params.camera.clone();
        let previous = std::mem::replace(&mut self.params, self.compare.views[i].clone());
        self.compare.views[self.compare.selected] = previous;
        self.params.camera = camera;
        self.compare.selected = i;
    }

    /// Sets view `i` (the selected one through `params`), keeping the shared camera.
    fn set_view(&mut self, i: usize, mut p: Params) {
        p.camera = self.params.camera.clone();
        if i == self.compare.selected {
            self.params = p;
        } else if let Some(v) = self.compare.views.get_mut(i) {
            *v = p;
        }
    }

    /// Copy view `from` onto view `to` (a new view when `to` is the next letter).
    pub fn copy_view(&mut self, from: usize, to: usize) {
        if from >= self.view_count() || to > self.view_count() || to >= LETTERS.len() {
            return;
        }
        let p = self.view(from);
        if to == self.view_count() {
            self.compare.views.push(p);
        } else {
            self.set_view(to, p);
        }
        self.info(format!("copied {} to {}", LETTERS[from], LETTERS[to]));
    }

    /// Swap two views' parameters (the selection stays on its letter).
    pub fn swap_views(&mut self, a: usize, b: usize) {
        if a >= self.view_count() || b >= self.view_count() || a == b {
            return;
        }
        let (pa, pb) = (self.view(a), self.view(b));
        self.set_view(a, pb);
        self.set_view(b, pa);
        self.info(format!("swapped {} and {}", LETTERS[a], LETTERS[b]));
    }

    /// View `i` from a single preset (a new view when `i` is the next letter).
    pub fn view_from_preset(&mut self, i: usize, name: &str) {
        match presets::load(name) {
            Ok(p) if i < self.view_count() => self.set_view(i, p),
            Ok(p) if i == self.view_count() && i < LETTERS.len() => {
                self.compare.views.push(Params { camera: self.params.camera.clone(), ..p });
            }
            Ok(_) => return,
            Err(e) => return self.error(e.to_string()),
        }
        self.info(format!("{} from preset {name}", LETTERS[i]));
    }

    /// Back to one view: the selected one.
    pub fn single_view(&mut self) {
        self.compare.views = vec![self.params.clone()];
        self.compare.selected = 0;
    }

    /// Opens a comparison exactly: its views (seen through view A's camera) and layout.
    pub fn open_comparison(&mut self, c: &Comparison) {
        let camera = c.views[0].camera.clone();
        self.compare.views = c.views.iter().map(|v| Params { camera: camera.clone(), ..v.clone() }).collect();
        self.compare.selected = 0;
        self.params = self.compare.views[0].clone();
        self.compare.layout = match c.layout {
            Layout::Split => WindowLayout::Split,
            Layout::SideBySide => WindowLayout::SideBySide,
            Layout::Grid => WindowLayout::Grid,
            Layout::Difference => WindowLayout::Difference,
        };
        self.compare.divider = c.divider;
        self.compare.difference = c.difference;
        self.compare.flipped = false;
        self.compare.reveal = true;
    }

    /// The comparison the viewport shows, for a figure export: every view, the layout (flip
    /// as side by side: a still image of a flip is both views), divider, difference space,
    /// labels and the heat map's full scale. `None` with one view.
    pub fn window_comparison(&self) -> Option<Comparison> {
        let layout = match self.effective_layout()? {
            WindowLayout::Flip => Layout::SideBySide,
            l => l.figure()?,
        };
        let full_scale = match self.compare.difference {
            DifferenceSpace::Linear => Some(f64::from(self.compare.full_scale[0])),
            DifferenceSpace::Codes => Some(f64::from(self.compare.full_scale[1])),
            DifferenceSpace::Flip => None,
        };
        Some(Comparison {
            views: self.all_views(),
            layout,
            divider: self.compare.divider.clamp(0.02, 0.98),
            difference: self.compare.difference,
            labels: self.compare.labels,
            full_scale: full_scale.filter(|_| layout == Layout::Difference),
            heat_map: self.inspector.heat_map,
        })
    }

    /// Restores a comparison from a figure PNG: everything [`Self::open_comparison`] opens,
    /// and the labels and the heat map's full scale it was exported with.
    pub fn restore_comparison(&mut self, c: &Comparison) {
        self.open_comparison(c);
        self.compare.labels = c.labels;
        self.inspector.heat_map = c.heat_map;
        if let Some(s) = c.full_scale {
            let k = usize::from(c.difference == DifferenceSpace::Codes);
            self.compare.full_scale[k] = s as f32;
        }
    }

    /// Loads a figure PNG's `shadelab-compare` chunk; `false` (nothing done) for a file
    /// without one, `true` when it was restored or refused with a message.
    pub fn load_figure_file(&mut self, path: &Path) -> bool {
        match export::read_png_compare(path) {
            Ok(None) => false,
            Ok(Some(c)) => {
                self.restore_comparison(&c);
                self.preset = None;
                let n = c.views.len();
                self.info(format!("loaded {} ({n} views, {})", path.display(), c.layout.name()));
                true
            }
            Err(e) => {
                self.error(format!("not loaded, settings kept: {e}"));
                true
            }
        }
    }

    /// The layout in use: what was picked, or the nearest that fits the view count.
    pub fn effective_layout(&self) -> Option<WindowLayout> {
        let n = self.view_count();
        let l = self.compare.layout;
        match (n, l) {
            (1, _) => None,
            (2, WindowLayout::Grid) => Some(WindowLayout::SideBySide),
            (3, WindowLayout::Grid) => Some(WindowLayout::Grid),
            (3, _) => Some(WindowLayout::SideBySide),
            (_, WindowLayout::SideBySide | WindowLayout::Grid) if n >= 4 => Some(WindowLayout::Grid),
            (2, _) => Some(l),
            _ => Some(WindowLayout::Grid),
        }
    }

    /// The parts of a `w × h` viewport (physical pixels).
    pub fn view_parts(&self, w: u32, h: u32) -> Vec<ViewPart> {
        let whole = |view| ViewPart { view, area: [0, 0, w, h], render: [w, h], split: false };
        let Some(layout) = self.effective_layout() else { return vec![whole(0)] };
        let Some(figure) = layout.figure() else { return vec![whole(usize::from(self.compare.flipped))] };
        let mut c = Comparison::new(vec![Params::default(); self.view_count()], figure);
        c.divider = self.compare.divider.clamp(0.0, 1.0);
        c.parts(w, h)
            .into_iter()
            .map(|p| ViewPart {
                view: p.view,
                area: [p.area.x, p.area.y, p.area.width, p.area.height],
                render: [p.render_size.0, p.render_size.1],
                split: layout == WindowLayout::Split,
            })
            .collect()
    }

    /// The chip texts (from what differs between the views).
    pub fn chip_texts(&self) -> Vec<String> {
        crate::figure::labels(&Comparison::new(self.all_views(), Layout::SideBySide))
    }

    /// F: flip A/B in place (switching to the flip layout first).
    pub fn flip(&mut self) {
        if self.view_count() < 2 {
            return self.info("F: flip needs two views (Compare: copy A to B)");
        }
        if self.effective_layout() == Some(WindowLayout::Flip) {
            self.compare.flipped = !self.compare.flipped;
        } else {
            self.compare.layout = WindowLayout::Flip;
            self.compare.flipped = false;
        }
        let shown = LETTERS[usize::from(self.compare.flipped)];
        self.info(format!("F: showing {shown}"));
    }
}

impl ShadelabApp {
    /// "Specular differs in B" when a section's values differ between the selected view and
    /// another one (`None` with one view or where all agree).
    pub fn section_difference(&self, section: &str) -> Option<String> {
        let (_, differs) = SECTIONS.iter().find(|(name, _)| *name == section)?;
        let letters: Vec<String> = (0..self.view_count())
            .filter(|&i| i != self.compare.selected && differs(&self.params, &self.compare.views[i]))
            .map(|i| LETTERS[i].to_string())
            .collect();
        (!letters.is_empty()).then(|| format!("{section} differs in {}", letters.join(", ")))
    }
}

/// Marks a section whose values differ from another view's (nothing with one view).
pub(super) fn mark_ui(app: &ShadelabApp, ui: &mut egui::Ui, section: &str) {
    if let Some(text) = app.section_difference(section) {
        ui.colored_label(CHIP_COLORS[app.compare.selected], text)
            .on_hover_text("The controls below edit the selected view; another view has other values here");
    }
}

/// The view selector A/B/C/D (the top bar while comparing, and the Compare section).
pub(super) fn selector_ui(app: &mut ShadelabApp, ui: &mut egui::Ui) {
    let texts = app.chip_texts();
    for (i, letter) in LETTERS.iter().enumerate().take(app.view_count()) {
        let text = egui::RichText::new(letter.to_string()).strong().color(CHIP_COLORS[i]);
        let tip = format!("Edit view {}", texts.get(i).map_or("", String::as_str));
        if ui.selectable_label(app.compare.selected == i, text).on_hover_text(tip).clicked() {
            app.select_view(i);
        }
    }
}

/// The Compare section: views, layout, copy/swap, a view from a preset, single view.
pub(super) fn compare_ui(app: &mut ShadelabApp, ui: &mut egui::Ui) {
    let open = std::mem::take(&mut app.compare.reveal).then_some(true);
    egui::CollapsingHeader::new("Compare").default_open(app.view_count() > 1).open(open).show(ui, |ui| {
        ui.horizontal(|ui| {
            ui.label("View");
            selector_ui(app, ui);
        });
        ui.horizontal_wrapped(|ui| {
            let n = app.view_count();
            if ui.button("copy A to B").on_hover_text("View B becomes a copy of view A").clicked() {
                app.copy_view(0, 1);
            }
            if ui.add_enabled(n >= 2, egui::Button::new("swap A and B")).clicked() {
                app.swap_views(0, 1);
            }
            if n < LETTERS.len()
                && ui.button(format!("add {}", LETTERS[n])).on_hover_text("A copy of the selected view").clicked()
            {
                app.copy_view(app.compare.selected, n);
            }
            if ui
                .add_enabled(n >= 2, egui::Button::new("single view"))
                .on_hover_text("Keep only the selected view")
                .clicked()
            {
                app.single_view();
            }
        });
        ui.horizontal(|ui| {
            let name = app.compare.from_preset.clone();
            egui::ComboBox::from_label("for B").selected_text(name).show_ui(ui, |ui| {
                for p in presets::names() {
                    ui.selectable_value(&mut app.compare.from_preset, p.to_owned(), p);
                }
            });
            if ui.button("make B from preset").clicked() {
                let name = app.compare.from_preset.clone();
                app.view_from_preset(1.min(app.view_count()), &name);
            }
        });
        if app.view_count() < 2 {
            return;
        }
        ui.horizontal_wrapped(|ui| {
            for l in WindowLayout::ALL {
                if ui.selectable_label(app.effective_layout() == Some(l), l.name()).clicked() {
                    app.compare.layout = l;
                }
            }
        });
        ui.checkbox(&mut app.compare.labels, "labels")
            .on_hover_text("The chips naming what differs, and the split's divider line");
        match app.effective_layout() {
            Some(WindowLayout::Split) => {
                ui.add(egui::Slider::new(&mut app.compare.divider, 0.02..=0.98).text("divider"));
            }
            Some(WindowLayout::Difference) => difference_ui(app, ui),
            _ => {}
        }
    });
}

pub(super) fn difference_ui(app: &mut ShadelabApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        ui.radio_value(&mut app.compare.difference, DifferenceSpace::Linear, "linear light");
        ui.radio_value(&mut app.compare.difference, DifferenceSpace::Codes, "8-bit codes");
        ui.radio_value(&mut app.compare.difference, DifferenceSpace::Flip, "FLIP")
            .on_hover_text("NVIDIA's perceptual FLIP of the views as displayed, computed once the views stop changing");
    });
    let (k, range) = match app.compare.difference {
        DifferenceSpace::Linear => (0, 0.001..=1.0),
        DifferenceSpace::Codes => (1, 1.0..=255.0),
        // FLIP's scale is 0..1 by definition.
        DifferenceSpace::Flip => return,
    };
    ui.add(egui::Slider::new(&mut app.compare.full_scale[k], range).logarithmic(true).text("full scale"))
        .on_hover_text("|A − B| at the top of the colour bar");
}
