//! Rim `(1 − n·v)^r` and the cel steps against n·v, of each view.

use egui::Ui;
use egui_plot::{Line, PlotPoints, Points};

use super::common::{Height, Key, Plots, colour, emphasis, key_row, plot, probe_points, style};

pub(super) fn rim_cel_plot(plots: &Plots<'_>, ui: &mut Ui, height: &mut Height<'_>) -> egui::Rect {
    ui.label(egui::RichText::new("Rim (1 − n·v)^r and cel steps against n·v").strong());
    let name = |p: &crate::Params| {
        (format!("rim r = {}", crate::error::compact(p.rim.power)), format!("cel num = {}", p.cel.bands))
    };
    if plots.compare() {
        key_row(
            ui,
            &[
                ("cel".into(), Key("—", colour::NEUTRAL)),
                ("rim".into(), Key("- -", colour::NEUTRAL)),
                ("thin: rim, off in the view".into(), Key("", colour::NEUTRAL)),
            ],
        );
    } else {
        let (rim, cel) = name(&plots.views[0]);
        key_row(
            ui,
            &[
                (rim, Key("- -", colour::WARM)),
                (cel, Key("—", colour::COOL)),
                ("rim at n·v = 0.5".into(), Key("•", colour::MARK)),
            ],
        );
    }
    let h = height(ui);
    plot(
        ui,
        ("rim-cel", h, false),
        ("n·v", "factor"),
        |x, y| format!("n·v = {x:.3}: {y:.3}"),
        |pu| {
            for (i, p, color) in plots.each() {
                let (rim_name, cel_name) = name(p);
                let (rim, cel) = (super::rim_curve(p), super::cel_curve(p));
                let (rw, cw) = (emphasis(p.rim.enabled), emphasis(p.cel.enabled));
                if plots.compare() {
                    // What the view shades with; a view with neither shows its rim thin.
                    let letter = crate::figure::LETTERS[i];
                    if p.rim.enabled || !p.cel.enabled {
                        let rim = Line::new(format!("{letter}: {rim_name}"), PlotPoints::from(rim)).color(color);
                        // Dashed: dashes on a staircase break up, on the smooth rim they don't.
                        let w = plots.width(i, if p.rim.enabled { 2.5 } else { 1.0 });
                        pu.line(rim.width(w).style(style::dashed()));
                    }
                    if p.cel.enabled {
                        let cel = Line::new(format!("{letter}: {cel_name}"), PlotPoints::from(cel)).color(color);
                        pu.line(cel.width(plots.width(i, 2.5)));
                    }
                } else {
                    pu.line(
                        Line::new(rim_name, PlotPoints::from(rim)).color(colour::WARM).width(rw).style(style::dashed()),
                    );
                    pu.line(Line::new(cel_name, PlotPoints::from(cel)).color(colour::COOL).width(cw));
                    let r = super::rim_value(p, 0.5);
                    pu.points(Points::new("rim at n·v = 0.5", vec![[0.5, r]]).radius(4.0).color(colour::MARK));
                }
            }
            // On the cel steps where cel shades the view, else on the rim curve.
            probe_points(pu, plots, |probe, p| {
                let x = probe.n_dot_v.clamp(0.0, 1.0);
                let y = if p.cel.enabled { super::cel_value(p, x) } else { super::rim_value(p, x) };
                vec![[x, y]]
            });
        },
    )
}
