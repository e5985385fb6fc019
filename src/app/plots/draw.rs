//! One [`crate::plot::Plot`] drawn with egui_plot: its title, key row and items, the hover
//! read-out in the axes' units, and its context menu's "Save plot as SVG…".

use egui::{Color32, Ui};
use egui_plot::{Line, LineStyle, MarkerShape, PlotPoint, PlotPoints, PlotUi, Points, Text, VLine};

use super::common::{Height, Plots, key_row, plot};
use crate::app::file_field::PathKind;
use crate::app::palette::color32;
use crate::app::recent::with_recent;
use crate::plot::{self, Dash, Item, PlotInput, PlotKind};

/// The size "Save plot as SVG…" writes, in SVG user units (`shadelab plot`'s default).
pub const SVG_SIZE: (f32, f32) = (640.0, 400.0);

/// Draws `kind`'s plot of `plots` with its title and key; `height` gives the plot's height
/// once they are drawn. Returns the plot's rectangle.
pub(super) fn one_plot(kind: PlotKind, plots: &Plots<'_>, ui: &mut Ui, height: &mut Height<'_>) -> egui::Rect {
    // One "log d" toggle for the panel and the big plot.
    let log_id = egui::Id::unique("shadelab plots attenuation-log");
    let mut log = ui.data(|d| d.get_temp::<bool>(log_id)).unwrap_or(false);
    let input = PlotInput { views: plots.views, labels: plots.labels, probes: plots.probes, log_distance: log };
    let drawn = plot::build(kind, &input);
    let title = egui::RichText::new(&drawn.title).strong();
    if kind == PlotKind::Attenuation {
        ui.horizontal(|ui| {
            ui.label(title);
            ui.checkbox(&mut log, "log d")
                .on_hover_text("Distance on a log scale from 1 to 3250 units: the Kc-Kl-Kq range table");
        });
    } else {
        ui.label(title);
    }
    ui.data_mut(|d| d.insert_temp(log_id, log));
    key_row(ui, &drawn.key);
    saved_line(ui, kind);
    let h = height(ui);
    let id = super::common::plot_id(kind, input.log_distance);
    let (rect, response) =
        plot(ui, (id, h, drawn.x.log), (&drawn.x.label, &drawn.y.label), readout(kind, drawn.x.log), |pu| {
            for item in &drawn.items {
                draw_item(pu, item);
            }
        });
    save_menu(ui, &response, kind, &input);
    rect
}

/// The hover read-out of a point in the plot's units.
fn readout(kind: PlotKind, log: bool) -> impl Fn(f64, f64) -> String + 'static {
    move |x, y| match kind {
        PlotKind::Lobes => format!("θ = {x:.1}°: {y:.3}"),
        PlotKind::RimCel => format!("n·v = {x:.3}: {y:.3}"),
        PlotKind::Transfer => format!("{x:.3} -> {y:.3}"),
        PlotKind::Attenuation => format!("d = {:.2}: {y:.3}", if log { 10f64.powf(x) } else { x }),
    }
}

fn style(dash: Dash) -> LineStyle {
    match dash {
        Dash::Solid => LineStyle::Solid,
        Dash::Dashed => LineStyle::dashed_loose(),
        Dash::Dotted => LineStyle::dotted_dense(),
    }
}

fn draw_item(pu: &mut PlotUi<'_>, item: &Item) {
    match item {
        Item::Line { name, points, colour, width, dash } => {
            let line = Line::new(name.as_str(), PlotPoints::from(points.clone()));
            pu.line(line.color(color32(*colour)).width(*width).style(style(*dash)));
        }
        Item::VLine { name, x, colour } => pu.vline(VLine::new(name.as_str(), *x).color(color32(*colour))),
        Item::Points { name, at, radius, colour } => {
            pu.points(Points::new(name.as_str(), at.clone()).radius(*radius).color(color32(*colour)));
        }
        Item::Probe { name, label, at, colour } => {
            // A dot in the view's colour with a dark rim, numbered.
            let color = color32(*colour);
            let rim = Points::new(format!("{name} rim"), at.clone()).radius(6.5).color(Color32::from_black_alpha(200));
            pu.points(rim.shape(MarkerShape::Circle).filled(true).allow_hover(false));
            pu.points(Points::new(name.as_str(), at.clone()).radius(4.5).color(color).shape(MarkerShape::Circle));
            for q in at {
                let number = egui::RichText::new(format!("  {label}")).color(color).strong();
                pu.text(Text::new(name.as_str(), PlotPoint::new(q[0], q[1]), number).anchor(egui::Align2::LEFT_BOTTOM));
            }
        }
    }
}

fn owner(kind: PlotKind) -> egui::Id {
    egui::Id::unique(("shadelab save plot", kind.cli_name()))
}

fn saved_id(kind: PlotKind) -> egui::Id {
    egui::Id::unique(("shadelab saved plot", kind.cli_name()))
}

/// The plot's context menu: "Save plot as SVG…" opens the save dialog; once a name is
/// chosen the plot as drawn now (with the views' key while comparing) is written there,
/// never over an existing file.
fn save_menu(ui: &Ui, response: &egui::Response, kind: PlotKind, input: &PlotInput<'_>) {
    response.context_menu(|ui| {
        if ui.button("Save plot as SVG…").clicked() {
            let recent = with_recent(ui.ctx(), |r| r.list(PathKind::SavePlot).to_vec()).unwrap_or_default();
            // In the folder of the last plot saved, else the working folder.
            let name = format!("{}.svg", kind.cli_name());
            let field =
                recent.first().and_then(|p| p.parent()).map_or(name.clone(), |d| d.join(&name).display().to_string());
            crate::app::file_dialog::open(ui.ctx(), owner(kind), PathKind::SavePlot, &field, recent);
            ui.close();
        }
    });
    let Some(path) = crate::app::file_dialog::show(ui.ctx(), owner(kind)) else { return };
    let path = crate::export::unused_path(&path);
    let laid = plot::layout(&plot::build_for_file(kind, input), SVG_SIZE.0, SVG_SIZE.1);
    let line = match plot::svg::write_svg(&path, &laid) {
        Ok(()) => {
            with_recent(ui.ctx(), |r| r.push(PathKind::SavePlot, &path));
            Ok(format!("Saved {}", path.display()))
        }
        Err(e) => Err(format!("Could not save the plot: {}", crate::error::chain(&e))),
    };
    ui.ctx().data_mut(|d| d.insert_temp(saved_id(kind), line));
}

/// The last save's outcome under the key, until the next save.
fn saved_line(ui: &mut Ui, kind: PlotKind) {
    let Some(line) = ui.data(|d| d.get_temp::<Result<String, String>>(saved_id(kind))) else { return };
    match line {
        Ok(text) => ui.label(egui::RichText::new(text).small().weak()),
        Err(text) => ui.label(egui::RichText::new(text).small().color(ui.visuals().error_fg_color)),
    };
}
