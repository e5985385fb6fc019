//! The attenuation laws against distance, with each light's distance to the target marked
//! and a log-distance toggle for the Kc-Kl-Kq range table.

use egui::Ui;
use egui_plot::{Line, LineStyle, PlotPoints, PlotUi, VLine};
use glam::DVec3;

use super::common::{Height, Key, Plots, colour, key_row, plot, probe_points, style};
use crate::Params;
use crate::plot::distance_x;
use crate::scene::AttenuationMode;

/// A law, its colour (one view) and line style (several views).
type Law = (AttenuationMode, egui::Color32, fn() -> LineStyle);

const MODES: [Law; 3] = [
    (AttenuationMode::Linear, colour::WARM, || style::SOLID),
    (AttenuationMode::Quadratic, colour::COOL, style::dashed),
    (AttenuationMode::ConstantLinearQuadratic, colour::MAGENTA, style::dotted),
];

fn name(mode: AttenuationMode) -> &'static str {
    super::super::formulas::attenuation_name(mode)
}

pub(super) fn attenuation_plot(plots: &Plots<'_>, ui: &mut Ui, height: &mut Height<'_>) -> egui::Rect {
    // One toggle for the panel and the big plot.
    let id = egui::Id::unique("shadelab plots attenuation-log");
    let mut log = ui.data(|d| d.get_temp::<bool>(id)).unwrap_or(false);
    ui.horizontal(|ui| {
        ui.label(egui::RichText::new("Attenuation against distance").strong());
        ui.checkbox(&mut log, "log d")
            .on_hover_text("Distance on a log scale from 1 to 3250 units: the Kc-Kl-Kq range table");
    });
    ui.data_mut(|d| d.insert_temp(id, log));
    key_row(ui, &keys(plots));
    let x_label = if log { "distance d (scene units, log)" } else { "distance d (scene units)" };
    let h = height(ui);
    let readout = move |x: f64, y: f64| format!("d = {:.2}: {y:.3}", if log { 10f64.powf(x) } else { x });
    let plot_ui = |pu: &mut PlotUi<'_>| {
        if plots.compare() && !any_attenuates(plots) {
            reference_laws(pu, &plots.views[0], log);
        }
        if plots.compare() {
            for (i, p, color) in plots.each() {
                view_curves(pu, p, (crate::figure::LETTERS[i], color, plots.width(i, 3.0)), log);
            }
        } else {
            single_view_curves(pu, &plots.views[0], log);
        }
        for (i, p, color) in plots.each() {
            let color = if plots.compare() { color } else { colour::MARK };
            for (l, d) in light_distances(p).into_iter().enumerate() {
                let prefix = if plots.compare() { format!("{}: ", crate::figure::LETTERS[i]) } else { String::new() };
                pu.vline(VLine::new(format!("{prefix}light {}: d = {d:.2}", l + 1), distance_x(d, log)).color(color));
            }
        }
        // Each light's distance to the probed point, on the view's law in linear light.
        probe_points(pu, plots, |probe, p| {
            if p.attenuation.mode == AttenuationMode::None {
                return Vec::new();
            }
            let law = |d: f64| super::attenuation_value(p, p.attenuation.mode, d);
            probe.distances.iter().map(|&d| [distance_x(d, log), law(d)]).collect()
        });
    };
    let id = if log { "attenuation-log" } else { "attenuation" };
    plot(ui, (id, h, log), (x_label, "attenuation"), readout, plot_ui)
}

fn any_attenuates(plots: &Plots<'_>) -> bool {
    plots.views.iter().any(|p| p.attenuation.mode != AttenuationMode::None)
}

/// The laws thin in grey, so a comparison where no view attenuates still shows them (and
/// the plot its axes).
fn reference_laws(pu: &mut PlotUi<'_>, p: &Params, log: bool) {
    for ((mode, _, line_style), sample) in MODES.iter().zip(SAMPLES) {
        let pts =
            if log { super::attenuation_curve_log(p, *mode, false) } else { super::attenuation_curve(p, *mode, false) };
        let name = format!("{sample} {} (no view attenuates)", name(*mode));
        pu.line(Line::new(name, PlotPoints::from(pts)).color(colour::NEUTRAL).width(1.0).style(line_style()));
    }
}

/// The key's samples of the laws' line styles.
const SAMPLES: [&str; 3] = ["—", "- -", "···"];

fn keys(plots: &Plots<'_>) -> Vec<(String, Key)> {
    let mut keys: Vec<(String, Key)> = Vec::new();
    if plots.compare() && !any_attenuates(plots) {
        keys.extend(MODES.iter().zip(SAMPLES).map(|((m, _, _), s)| (name(*m).to_owned(), Key(s, colour::NEUTRAL))));
        keys.push(("grey: no view attenuates".into(), Key("", colour::NEUTRAL)));
        keys.push(("lights' distances".into(), Key("|", colour::NEUTRAL)));
    } else if plots.compare() {
        keys.extend(MODES.iter().zip(SAMPLES).map(|((m, _, _), s)| (name(*m).to_owned(), Key(s, colour::NEUTRAL))));
        keys.push(("thick: on the monitor, thin: linear".into(), Key("", colour::NEUTRAL)));
        keys.push(("lights' distances".into(), Key("|", colour::NEUTRAL)));
    } else {
        let g = plots.views[0].output.gamma;
        keys.extend(MODES.iter().map(|(m, c, _)| (name(*m).to_owned(), Key("—", *c))));
        keys.push((format!("as seen uncorrected (^{g:.1})"), Key("- -", colour::NEUTRAL)));
        keys.push(("each light's distance to the target".into(), Key("|", colour::MARK)));
    }
    keys
}

fn light_distances(p: &Params) -> Vec<f64> {
    p.lights.iter().map(|l| (DVec3::from(l.position) - DVec3::from(p.camera.target)).length()).collect()
}

/// One view's law (none: no curve) in its colour and the law's style: thin in linear light,
/// `thick` as its monitor shows it after the view's encode (the figure's difference).
fn view_curves(pu: &mut PlotUi<'_>, p: &Params, (letter, color, thick): (char, egui::Color32, f32), log: bool) {
    let Some((mode, _, line_style)) = MODES.iter().find(|(m, _, _)| *m == p.attenuation.mode) else { return };
    let computed =
        if log { super::attenuation_curve_log(p, *mode, false) } else { super::attenuation_curve(p, *mode, false) };
    let law = name(*mode);
    let line = |n: String, pts: Vec<[f64; 2]>| Line::new(n, PlotPoints::from(pts)).color(color).style(line_style());
    pu.line(line(format!("{letter}: {law}, linear light"), computed).width(1.2));
    pu.line(line(format!("{letter}: {law}, as seen"), super::attenuation_seen_curve(p, log)).width(thick));
}

/// Every law, computed and as an uncorrected monitor shows it; the scene's thick.
fn single_view_curves(pu: &mut PlotUi<'_>, p: &Params, log: bool) {
    let g = p.output.gamma;
    for (mode, color, _) in MODES {
        let law = name(mode);
        let w = if p.attenuation.mode == mode { 3.0 } else { 1.2 };
        let (computed, seen) = if log {
            (super::attenuation_curve_log(p, mode, false), super::attenuation_curve_log(p, mode, true))
        } else {
            (super::attenuation_curve(p, mode, false), super::attenuation_curve(p, mode, true))
        };
        pu.line(Line::new(law, PlotPoints::from(computed)).color(color).width(w));
        let seen = Line::new(format!("{law} seen ^{g:.1}"), PlotPoints::from(seen)).color(color).width(w);
        pu.line(seen.style(LineStyle::dashed_loose()));
    }
}
