//! What every plot shares: the plots' inputs, their key row and axes, where they were drawn.

use crate::Params;
use crate::plot::{Dash, KeyEntry, PlotInput, Sample};
pub use crate::plot::{PlotKind, PlotProbe};
use egui::Ui;
use egui_plot::{HoverPosition, Plot, PlotPoint, PlotTransform, PlotUi};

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
}

/// A key entry's sample as text ("—" a line, "- -" dashed, "···" dotted, "•" a point, "|" a
/// mark: glyphs egui's default font has).
fn sample_text(sample: Sample) -> &'static str {
    match sample {
        Sample::Line(Dash::Solid) => "—",
        Sample::Line(Dash::Dashed) => "- -",
        Sample::Line(Dash::Dotted) => "···",
        Sample::Point => "•",
        Sample::Mark => "|",
        Sample::None => "",
    }
}

/// The key as a row above the plot, so it never covers a curve.
pub(super) fn key_row(ui: &mut Ui, keys: &[KeyEntry]) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 10.0;
        for entry in keys {
            // Each entry wraps as a whole, never between its sample and its name.
            let text = format!("{} {}", sample_text(entry.sample), entry.text);
            let text = egui::RichText::new(text).small().color(crate::app::palette::color32(entry.colour));
            ui.add(egui::Label::new(text).wrap_mode(egui::TextWrapMode::Extend));
        }
    });
}

/// The views' key while comparing: "— A: Phong 8" in each view's colour.
pub(super) fn views_key(plots: &Plots<'_>, ui: &mut Ui) {
    let input = PlotInput { views: plots.views, labels: plots.labels, probes: plots.probes, log_distance: false };
    key_row(ui, &input.views_key());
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
) -> (egui::Rect, egui::Response) {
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
    (shown.response.rect, shown.response)
}

/// The egui_plot id of the plot (the attenuation plot's depends on its axis).
pub(super) fn plot_id(kind: PlotKind, log: bool) -> &'static str {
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

pub(super) type Height<'a> = dyn FnMut(&mut Ui) -> f32 + 'a;
