//! What the plot builders share: the views with their colours and widths, emphasis, probes.

use super::model::{Dash, Item, KeyEntry, PlotInput, PlotProbe, Rgb, Sample};
use super::palette::view_colour;
use crate::Params;
use crate::figure::LETTERS;

impl PlotInput<'_> {
    /// Two to four views: colour means the view.
    pub fn compare(&self) -> bool {
        self.views.len() > 1
    }

    /// The views with their colours.
    pub(super) fn each(&self) -> impl Iterator<Item = (usize, &Params, Rgb)> {
        self.views.iter().enumerate().map(|(i, p)| (i, p, view_colour(i)))
    }

    /// Width of view `i`'s curve of width `base`: wider the earlier the view (drawn first),
    /// so that a curve equal to a later view's still shows as a border around it.
    pub(super) fn width(&self, i: usize, base: f32) -> f32 {
        base + 1.2 * self.views.len().saturating_sub(i + 1) as f32
    }

    /// View `i`'s chip text ("A: Phong 8"), or its letter.
    pub fn label(&self, i: usize) -> String {
        self.labels.get(i).cloned().unwrap_or_else(|| LETTERS.get(i).map_or(String::new(), |l| l.to_string()))
    }

    /// The probes with their view's parameters and colour (a probe of a missing view: none).
    fn probes_with_views(&self) -> impl Iterator<Item = (&PlotProbe, &Params, Rgb)> {
        self.probes.iter().filter_map(|pr| self.views.get(pr.view).map(|p| (pr, p, view_colour(pr.view))))
    }

    /// The probes' points: `at` gives each probe's points on this plot (none: the probe is
    /// not on it).
    pub(super) fn probe_items(&self, at: impl Fn(&PlotProbe, &Params) -> Vec<[f64; 2]>) -> Vec<Item> {
        self.probes_with_views()
            .filter_map(|(probe, p, colour)| {
                let at = at(probe, p);
                let name = format!("probe {} ({})", probe.label, LETTERS.get(probe.view).copied().unwrap_or('?'));
                (!at.is_empty()).then(|| Item::Probe { name, label: probe.label.clone(), at, colour })
            })
            .collect()
    }

    /// The views' key while comparing: "— A: Phong 8" in each view's colour.
    pub fn views_key(&self) -> Vec<KeyEntry> {
        self.each().map(|(i, _, colour)| key(Sample::Line(Dash::Solid), colour, self.label(i))).collect()
    }
}

/// Line width of a curve: thick for the one the scene uses.
pub(super) fn emphasis(on: bool) -> f32 {
    if on { 3.0 } else { 1.5 }
}

/// egui_plot's default line width, for the curves the window draws without one.
pub(super) const DEFAULT_WIDTH: f32 = 1.5;

pub(super) fn key(sample: Sample, colour: Rgb, text: impl Into<String>) -> KeyEntry {
    KeyEntry { sample, colour, text: text.into() }
}

pub(super) fn line(name: impl Into<String>, points: Vec<[f64; 2]>, colour: Rgb, width: f32, dash: Dash) -> Item {
    Item::Line { name: name.into(), points, colour, width, dash }
}
