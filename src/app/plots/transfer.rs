//! The transfer curves: the output encode, the monitor's x^γ, and what the monitor shows.

use egui::Ui;
use egui_plot::{Line, PlotPoints, Points};

use super::common::{Height, Key, Plots, colour, emphasis, key_row, plot, probe_points, style};
use crate::plot::curve;
use crate::scene::Encode;
use crate::shading;

pub(super) fn transfer_plot(plots: &Plots<'_>, ui: &mut Ui, height: &mut Height<'_>) -> egui::Rect {
    ui.label(egui::RichText::new("Transfer curves: what the monitor shows").strong());
    if plots.compare() {
        key_row(
            ui,
            &[
                ("linear".into(), Key("—", colour::NEUTRAL)),
                ("the view's output encode".into(), Key("—", colour::NEUTRAL)),
                ("seen on a γ monitor".into(), Key("- -", colour::NEUTRAL)),
            ],
        );
    } else {
        let (g, e) = (plots.views[0].output.gamma, shading::gamma_encode(0.5, plots.views[0].output.gamma));
        key_row(
            ui,
            &[
                ("linear".into(), Key("—", colour::NEUTRAL)),
                (format!("monitor x^{g:.2}"), Key("···", colour::COOL)),
                (format!("pow(x, 1/{g:.2})"), Key("- -", colour::WARM)),
                ("exact sRGB".into(), Key("—", colour::MAGENTA)),
                (format!("0.5 -> {e:.3}"), Key("•", colour::MARK)),
            ],
        );
    }
    let h = height(ui);
    plot(
        ui,
        ("transfer", h, false),
        ("value in", "value out"),
        |x, y| format!("{x:.3} -> {y:.3}"),
        |pu| {
            pu.line(Line::new("linear", PlotPoints::from(curve(|x| x))).color(colour::NEUTRAL));
            if plots.compare() {
                for (i, p, color) in plots.each() {
                    let name = format!("{}: {}", crate::figure::LETTERS[i], encode_name(p));
                    pu.line(
                        Line::new(name, PlotPoints::from(curve(|x| super::encode(p, x))))
                            .color(color)
                            .width(plots.width(i, 2.5)),
                    );
                    let seen = Line::new(
                        format!("{}: seen", crate::figure::LETTERS[i]),
                        PlotPoints::from(curve(|x| super::seen(p, x))),
                    );
                    pu.line(seen.color(color).width(plots.width(i, 1.5)).style(style::dashed()));
                }
            } else {
                single_view_curves(pu, &plots.views[0]);
            }
            // At the luminance of the probe's linear sum, on its view's output encode.
            probe_points(pu, plots, |probe, p| {
                let x = super::luminance(probe.linear).clamp(0.0, 1.0);
                vec![[x, super::encode(p, x)]]
            });
        },
    )
}

fn encode_name(p: &crate::Params) -> String {
    match p.output.encode {
        Encode::None => "no encode".into(),
        Encode::Pow => format!("pow(x, 1/{:.2})", p.output.gamma),
        Encode::Srgb => "exact sRGB".into(),
    }
}

fn single_view_curves(pu: &mut egui_plot::PlotUi<'_>, p: &crate::Params) {
    let g = p.output.gamma;
    let e = shading::gamma_encode(0.5, g);
    let (monitor, pow) = (format!("monitor x^{g:.2}"), format!("pow(x, 1/{g:.2})"));
    pu.line(
        Line::new(monitor, PlotPoints::from(curve(|x| shading::gamma_decode(x, g))))
            .color(colour::COOL)
            .style(style::dotted()),
    );
    // The dashed pow on top of the solid sRGB, which it nearly covers: both show.
    pu.line(
        Line::new("exact sRGB", PlotPoints::from(curve(shading::linear_to_srgb)))
            .color(colour::MAGENTA)
            .width(emphasis(p.output.encode == Encode::Srgb)),
    );
    pu.line(
        Line::new(pow, PlotPoints::from(curve(|x| shading::gamma_encode(x, g))))
            .color(colour::WARM)
            .width(emphasis(p.output.encode == Encode::Pow))
            .style(style::dashed()),
    );
    pu.points(Points::new(format!("0.5 -> {e:.3}"), vec![[0.5, e]]).radius(4.0).color(colour::MARK));
}
