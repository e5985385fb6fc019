//! What every plot shares: the plots' inputs, their kinds, colours, line styles, keys and axes.

use crate::Params;
use crate::app::palette::CHIP_COLORS;
use crate::figure::LETTERS;
pub use crate::plot::{PlotKind, PlotProbe};
use egui::{Color32, Ui};
use egui_plot::{HoverPosition, MarkerShape, Plot, PlotPoint, PlotTransform, PlotUi, Points, Text};

/// What the plots show: every view (A first), their chip texts, the probes.
pub struct Plots<'a> {
    pub views: &'a [Params],
    pub labels: &'a [String],
    pub probes: &'a [PlotProbe],
}

impl Plots<'_> {
    /// Two to four views: colour means the view.
    pub(super) fn compare(&self) -> bool {
        self.views.len() > 1
    }

    /// The views with their colours.
    pub(super) fn each(&self) -> impl Iterator<Item = (usize, &Params, Color32)> {
        self.views.iter().enumerate().map(|(i, p)| (i, p, view_colour(i)))
    }

    /// Width of view `i`'s curve of width `base`: wider the earlier the view (drawn first),
    /// so that a curve equal to a later view's still shows as a border around it.
    pub(super) fn width(&self, i: usize, base: f32) -> f32 {
        base + 1.2 * self.views.len().saturating_sub(i + 1) as f32
    }

    pub(super) fn label(&self, i: usize) -> String {
        self.labels.get(i).cloned().unwrap_or_else(|| LETTERS.get(i).map_or(String::new(), |l| l.to_string()))
    }

    /// The probes with their view's parameters and colour (a probe of a missing view: none).
    pub(super) fn probes(&self) -> impl Iterator<Item = (&PlotProbe, &Params, Color32)> {
        self.probes.iter().filter_map(|pr| self.views.get(pr.view).map(|p| (pr, p, view_colour(pr.view))))
    }
}

pub(super) fn view_colour(i: usize) -> Color32 {
    CHIP_COLORS[i % CHIP_COLORS.len()]
}

/// The colours of the curves of one view (`app::palette`); the key above each plot uses the
/// same ones.
pub(super) mod colour {
    pub use crate::app::palette::{COOL, MAGENTA, MARK, NEUTRAL, WARM};
}

/// Line styles of the curve kinds while comparing views.
pub(super) mod style {
    use egui_plot::LineStyle;
    pub const SOLID: LineStyle = LineStyle::Solid;
    pub fn dashed() -> LineStyle {
        LineStyle::dashed_loose()
    }
    pub fn dotted() -> LineStyle {
        LineStyle::dotted_dense()
    }
}

/// One entry of a plot's key: its sample ("—" a line, "- -" dashed, "···" dotted, "•" a
/// point, "|" a mark) and colour (glyphs egui's default font has).
pub(super) struct Key(pub(super) &'static str, pub(super) Color32);

/// The key as a row above the plot, so it never covers a curve.
pub(super) fn key_row(ui: &mut Ui, keys: &[(String, Key)]) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 10.0;
        for (name, Key(sample, color)) in keys {
            // Each entry wraps as a whole, never between its sample and its name.
            let text = egui::RichText::new(format!("{sample} {name}")).small().color(*color);
            ui.add(egui::Label::new(text).wrap_mode(egui::TextWrapMode::Extend));
        }
    });
}

/// The views' key while comparing: "— A: Phong 8" in each view's colour.
pub(super) fn views_key(plots: &Plots<'_>, ui: &mut Ui) {
    let keys: Vec<(String, Key)> = plots.each().map(|(i, _, c)| (plots.label(i), Key("—", c))).collect();
    key_row(ui, &keys);
}

/// A fixed (not zoomable) plot of `height`, its axes labelled with their units; hovering
/// reads out the nearest curve's value in those units. With `log_x` the x values are log10
/// of the quantity and the ticks are written as the quantity. Keeps the plot's transform
/// for [`plot_to_screen`].
pub(super) fn plot(
    ui: &mut Ui,
    (id, height, log_x): (&str, f32, bool),
    (x_label, y_label): (&str, &str),
    readout: impl Fn(f64, f64) -> String + 'static,
    add: impl FnOnce(&mut PlotUi<'_>),
) -> egui::Rect {
    let mut plot = Plot::new(id);
    if log_x {
        plot = plot
            .x_grid_spacer(egui_plot::log_grid_spacer(10))
            .x_axis_formatter(|mark, _| format!("{}", 10f64.powf(mark.value).round()));
    }
    let shown = plot
        .height(height)
        .x_axis_label(x_label)
        .y_axis_label(y_label)
        .y_axis_min_width(18.0)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .label_formatter(move |hover: &HoverPosition<'_>| match hover {
            HoverPosition::NearDataPoint { plot_name, position, .. } => {
                Some(format!("{plot_name}\n{}", readout(position.x, position.y)))
            }
            HoverPosition::Elsewhere { .. } => None,
        })
        .show(ui, add);
    ui.data_mut(|d| d.insert_temp(transform_id(id), shown.transform));
    shown.response.rect
}

/// The egui_plot id of the plot (the attenuation plot's depends on its axis).
fn plot_id(kind: PlotKind, log: bool) -> &'static str {
    match kind {
        PlotKind::Lobes => "lobe",
        PlotKind::RimCel => "rim-cel",
        PlotKind::Transfer => "transfer",
        PlotKind::Attenuation if log => "attenuation-log",
        PlotKind::Attenuation => "attenuation",
    }
}

pub(super) fn transform_id(plot_id: &str) -> egui::Id {
    egui::Id::unique(("shadelab plot transform", plot_id))
}

/// Where plot point `(x, y)` of `kind`'s plot was drawn in the last frame (tests: where a
/// probe's point must be).
pub fn plot_to_screen(ctx: &egui::Context, kind: PlotKind, log: bool, x: f64, y: f64) -> Option<egui::Pos2> {
    let t: PlotTransform = ctx.data(|d| d.get_temp(transform_id(plot_id(kind, log))))?;
    Some(t.position_from_point(&PlotPoint::new(x, y)))
}

/// Where `kind`'s plot was drawn in the last frame (the lecture marks the step's plot).
pub fn plot_frame(ctx: &egui::Context, kind: PlotKind) -> Option<egui::Rect> {
    let get = |log| ctx.data(|d| d.get_temp::<PlotTransform>(transform_id(plot_id(kind, log))));
    get(false).or_else(|| get(true)).map(|t| *t.frame())
}

/// Draws the probes' points: each a dot in its view's colour with a dark rim, numbered.
/// `at` gives each probe's points on this plot (none: the probe is not on it).
pub(super) fn probe_points(pu: &mut PlotUi<'_>, plots: &Plots<'_>, at: impl Fn(&PlotProbe, &Params) -> Vec<[f64; 2]>) {
    for (probe, p, color) in plots.probes() {
        let pts = at(probe, p);
        if pts.is_empty() {
            continue;
        }
        let name = format!("probe {} ({})", probe.label, LETTERS.get(probe.view).copied().unwrap_or('?'));
        let rim = Points::new(format!("{name} rim"), pts.clone()).radius(6.5).color(Color32::from_black_alpha(200));
        pu.points(rim.shape(MarkerShape::Circle).filled(true).allow_hover(false));
        pu.points(Points::new(name.clone(), pts.clone()).radius(4.5).color(color).shape(MarkerShape::Circle));
        for q in pts {
            let number = egui::RichText::new(format!("  {}", probe.label)).color(color).strong();
            pu.text(Text::new(name.clone(), PlotPoint::new(q[0], q[1]), number).anchor(egui::Align2::LEFT_BOTTOM));
        }
    }
}

/// Line width of a curve: thick for the one the scene uses.
pub(super) fn emphasis(on: bool) -> f32 {
    if on { 3.0 } else { 1.5 }
}

pub(super) type Height<'a> = dyn FnMut(&mut Ui) -> f32 + 'a;
