//! The specular lobes against θ: Phong and Blinn-Phong of each view.

use egui::Ui;
use egui_plot::{Line, PlotPoints, Points, VLine};

use super::common::{Height, Key, Plots, colour, emphasis, key_row, plot, probe_points, style};
use crate::scene::SpecularModel;

pub(super) fn lobe_plot(plots: &Plots<'_>, ui: &mut Ui, height: &mut Height<'_>) -> egui::Rect {
    ui.label(egui::RichText::new("Specular lobe against the angle θ from r").strong());
    let cut_off = "Phong cut-off 90°";
    let mut keys = Vec::new();
    if plots.compare() {
        // Each view's own model only: the figure's two lobes, not four overlapping ones.
        keys.push(("Phong".to_owned(), Key("—", colour::NEUTRAL)));
        keys.push(("Blinn-Phong".to_owned(), Key("- -", colour::NEUTRAL)));
        keys.push(("cut-off 90°".into(), Key("|", colour::NEUTRAL)));
    } else {
        let s = &plots.views[0].specular;
        keys.push((format!("Phong {}", crate::error::compact(s.phong_exponent)), Key("—", colour::WARM)));
        keys.push((format!("Blinn-Phong {}", crate::error::compact(s.blinn_exponent)), Key("- -", colour::COOL)));
        keys.push((cut_off.into(), Key("|", colour::NEUTRAL)));
        keys.push(("half width".into(), Key("•", colour::MARK)));
    }
    key_row(ui, &keys);
    let h = height(ui);
    plot(
        ui,
        ("lobe", h, false),
        ("θ (degrees)", "intensity"),
        |x, y| format!("θ = {x:.1}°: {y:.3}"),
        |pu| {
            for (i, p, color) in plots.each() {
                let s = &p.specular;
                let (phong, blinn) = super::specular_lobes(p);
                let half = |pts: &[[f64; 2]]| pts.iter().find(|q| q[1] <= 0.5).copied();
                let marks: Vec<[f64; 2]> = [half(&phong), half(&blinn)].into_iter().flatten().collect();
                let (pw, bw) =
                    (emphasis(s.model == SpecularModel::Phong), emphasis(s.model == SpecularModel::BlinnPhong));
                let phong_name = format!("Phong {}", crate::error::compact(s.phong_exponent));
                let blinn_name = format!("Blinn-Phong {}", crate::error::compact(s.blinn_exponent));
                if plots.compare() {
                    let letter = crate::figure::LETTERS[i];
                    let line = |name: String, pts: Vec<[f64; 2]>| {
                        Line::new(format!("{letter}: {name}"), PlotPoints::from(pts))
                            .color(color)
                            .width(plots.width(i, 2.5))
                    };
                    match s.model {
                        SpecularModel::Phong => pu.line(line(phong_name, phong).style(style::SOLID)),
                        SpecularModel::BlinnPhong => pu.line(line(blinn_name, blinn).style(style::dashed())),
                        SpecularModel::Off => {}
                    }
                } else {
                    pu.line(Line::new(phong_name, PlotPoints::from(phong)).color(colour::WARM).width(pw));
                    pu.line(
                        Line::new(blinn_name, PlotPoints::from(blinn))
                            .color(colour::COOL)
                            .width(bw)
                            .style(style::dashed()),
                    );
                    pu.points(Points::new("half width", marks).radius(4.0).color(colour::MARK));
                }
            }
            pu.vline(VLine::new(cut_off, 90.0).color(colour::NEUTRAL));
            probe_points(pu, plots, |probe, p| {
                probe
                    .angle_deg
                    .iter()
                    .filter_map(|&deg| super::lobe_value(p, p.specular.model, deg).map(|y| [deg, y]))
                    .collect()
            });
        },
    )
}
