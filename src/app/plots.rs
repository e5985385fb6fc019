//! Live plots of the lecture's curves, sampled from [`crate::shading`] (the f64 twin of the
//! shaders), never from a second copy of the formulas.

use egui::Ui;
use egui_plot::{HoverPosition, Line, Plot, PlotPoints, Points, VLine};
use glam::DVec3;

use crate::Params;
use crate::scene::{AttenuationMode, Encode, SpecularModel};
use crate::shading;

const SAMPLES: usize = 256;

/// Phong and Blinn-Phong against the angle θ (degrees) between the view and the reflection
/// direction, with the light straight above the surface (so r = n and ⟨n,h⟩ = cos(θ/2)).
pub fn specular_lobes(p: &Params) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let n = DVec3::Z;
    let l = DVec3::Z;
    let sample = |f: &dyn Fn(DVec3) -> f64| -> Vec<[f64; 2]> {
        (0..=SAMPLES)
            .map(|i| {
                let deg = 180.0 * i as f64 / SAMPLES as f64;
                let t = deg.to_radians();
                [deg, f(DVec3::new(t.sin(), 0.0, t.cos()))]
            })
            .collect()
    };
    let s = &p.specular;
    (
        sample(&|v| shading::phong_specular(n, l, v, s.phong_exponent)),
        sample(&|v| shading::blinn_phong_specular(n, l, v, s.blinn_exponent)),
    )
}

/// `(1 − x)^r` for x = n·v in 0..1.
pub fn rim_curve(p: &Params) -> Vec<[f64; 2]> {
    curve(|x| {
        shading::rim_lighting(DVec3::Z, DVec3::new((1.0 - x * x).max(0.0).sqrt(), 0.0, x), DVec3::ONE, p.rim.power).x
    })
}

/// The cel staircase for the current band count.
pub fn cel_curve(p: &Params) -> Vec<[f64; 2]> {
    let bands = f64::from(p.cel.bands);
    (0..=4 * SAMPLES)
        .map(|i| {
            let x = i as f64 / (4 * SAMPLES) as f64;
            let v = DVec3::new((1.0 - x * x).max(0.0).sqrt(), 0.0, x);
            [x, shading::cel_shading(DVec3::Z, v, DVec3::ONE, bands).x]
        })
        .collect()
}

fn curve(f: impl Fn(f64) -> f64) -> Vec<[f64; 2]> {
    (0..=SAMPLES).map(|i| i as f64 / SAMPLES as f64).map(|x| [x, f(x)]).collect()
}

/// An attenuation law over 0.1..10 units, as computed and as seen on an uncorrected display.
pub fn attenuation_curve(p: &Params, mode: AttenuationMode, perceived: bool) -> Vec<[f64; 2]> {
    let a = &p.attenuation;
    (0..=SAMPLES)
        .map(|i| {
            let d = 0.1 + 9.9 * i as f64 / SAMPLES as f64;
            let v = shading::attenuation(mode, d, a.kc, a.kl, a.kq).min(1.0);
            [d, if perceived { shading::gamma_decode(v, p.output.gamma) } else { v }]
        })
        .collect()
}

/// Distances the log-scale attenuation plot spans: the lecture's Kc-Kl-Kq range table goes
/// from 7 to 3250 units.
const LOG_DISTANCE: (f64, f64) = (1.0, 3250.0);

/// An attenuation law over `LOG_DISTANCE`, logarithmically spaced, x = log10(d).
pub fn attenuation_curve_log(p: &Params, mode: AttenuationMode, perceived: bool) -> Vec<[f64; 2]> {
    let a = &p.attenuation;
    let (lo, hi) = (LOG_DISTANCE.0.log10(), LOG_DISTANCE.1.log10());
    (0..=SAMPLES)
        .map(|i| {
            let x = lo + (hi - lo) * i as f64 / SAMPLES as f64;
            let v = shading::attenuation(mode, 10f64.powf(x), a.kc, a.kl, a.kq).min(1.0);
            [x, if perceived { shading::gamma_decode(v, p.output.gamma) } else { v }]
        })
        .collect()
}

/// The colours of the curves; the key under each plot uses the same ones.
mod colour {
    use egui::Color32;
    pub const PHONG: Color32 = Color32::from_rgb(240, 150, 60);
    pub const BLINN: Color32 = Color32::from_rgb(90, 165, 245);
    pub const RIM: Color32 = Color32::from_rgb(235, 95, 95);
    pub const CEL: Color32 = Color32::from_rgb(110, 205, 125);
    pub const SRGB: Color32 = Color32::from_rgb(205, 120, 235);
    pub const NEUTRAL: Color32 = Color32::from_rgb(160, 160, 160);
    pub const MARK: Color32 = Color32::from_rgb(245, 215, 90);
}

/// One entry of a plot's key: its sample ("—" a line, "- -" dashed, "•" a point, "|" a mark)
/// and colour (glyphs egui's default font has).
struct Key(&'static str, egui::Color32);

/// The key as a row above the plot, so it never covers a curve.
fn key_row(ui: &mut Ui, keys: &[(String, Key)]) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 10.0;
        for (name, Key(sample, color)) in keys {
            // Each entry wraps as a whole, never between its sample and its name.
            let text = egui::RichText::new(format!("{sample} {name}")).small().color(*color);
            ui.add(egui::Label::new(text).wrap_mode(egui::TextWrapMode::Extend));
        }
    });
}

/// A fixed (not zoomable) plot of `height`, its axes labelled with their units; hovering
/// reads out the nearest curve's value in those units. With `log_x` the x values are log10
/// of the quantity and the ticks are written as the quantity.
fn plot(
    ui: &mut Ui,
    (id, height, log_x): (&str, f32, bool),
    (x_label, y_label): (&str, &str),
    readout: impl Fn(f64, f64) -> String + 'static,
    add: impl FnOnce(&mut egui_plot::PlotUi<'_>),
) -> egui::Rect {
    let mut plot = Plot::new(id);
    if log_x {
        plot = plot
            .x_grid_spacer(egui_plot::log_grid_spacer(10))
            .x_axis_formatter(|mark, _| format!("{}", 10f64.powf(mark.value).round()));
    }
    plot.height(height)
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
        .show(ui, add)
        .response
        .rect
}

/// The four plots, sized to share `height` (the panel's) so that all of them, with their
/// axes, fit at 1280×800 without scrolling. Returns where the last plot ends.
pub fn plots_ui(p: &Params, ui: &mut Ui, height: f32) -> f32 {
    let top = ui.cursor().top();
    ui.heading("Curves");
    let start = ui.cursor().top();
    let per = ((height - (start - top)) / 4.0).max(120.0);
    let mut section = 0.0;
    let mut next = |ui: &mut Ui| {
        // What is left of this plot's share once its title and key are drawn.
        section += 1.0;
        (start + per * section - ui.cursor().top() - 2.0 * ui.spacing().item_spacing.y).max(70.0)
    };
    lobe_plot(p, ui, &mut next);
    rim_cel_plot(p, ui, &mut next);
    transfer_plot(p, ui, &mut next);
    attenuation_plot(p, ui, &mut next).bottom()
}

/// Line width of a curve: thick for the one the scene uses.
fn emphasis(on: bool) -> f32 {
    if on { 3.0 } else { 1.5 }
}

type Height<'a> = dyn FnMut(&mut Ui) -> f32 + 'a;

fn lobe_plot(p: &Params, ui: &mut Ui, height: &mut Height<'_>) {
    let s = &p.specular;
    let (phong, blinn) = specular_lobes(p);
    let half = |pts: &[[f64; 2]]| pts.iter().find(|q| q[1] <= 0.5).copied();
    let (pw, bw) = match s.model {
        SpecularModel::Phong => (3.0, 1.5),
        SpecularModel::BlinnPhong => (1.5, 3.0),
        SpecularModel::Off => (1.5, 1.5),
    };
    ui.label(egui::RichText::new("Specular lobe against the angle θ from r").strong());
    let phong_name = format!("Phong {}", crate::error::compact(s.phong_exponent));
    let blinn_name = format!("Blinn-Phong {}", crate::error::compact(s.blinn_exponent));
    key_row(
        ui,
        &[
            (phong_name.clone(), Key("—", colour::PHONG)),
            (blinn_name.clone(), Key("—", colour::BLINN)),
            ("Phong cut-off 90°".into(), Key("|", colour::NEUTRAL)),
            ("half width".into(), Key("•", colour::MARK)),
        ],
    );
    let h = height(ui);
    plot(
        ui,
        ("lobe", h, false),
        ("θ (degrees)", "intensity"),
        |x, y| format!("θ = {x:.1}°: {y:.3}"),
        |pu| {
            pu.line(Line::new(phong_name, PlotPoints::from(phong.clone())).color(colour::PHONG).width(pw));
            pu.line(Line::new(blinn_name, PlotPoints::from(blinn.clone())).color(colour::BLINN).width(bw));
            pu.vline(VLine::new("Phong cut-off 90°", 90.0).color(colour::NEUTRAL));
            let marks: Vec<[f64; 2]> = [half(&phong), half(&blinn)].into_iter().flatten().collect();
            pu.points(Points::new("half width", marks).radius(4.0).color(colour::MARK));
        },
    );
}

fn rim_cel_plot(p: &Params, ui: &mut Ui, height: &mut Height<'_>) {
    ui.label(egui::RichText::new("Rim (1 − n·v)^r and cel steps against n·v").strong());
    let rim_name = format!("rim r = {}", crate::error::compact(p.rim.power));
    let cel_name = format!("cel num = {}", p.cel.bands);
    key_row(
        ui,
        &[
            (rim_name.clone(), Key("—", colour::RIM)),
            (cel_name.clone(), Key("—", colour::CEL)),
            ("rim at n·v = 0.5".into(), Key("•", colour::MARK)),
        ],
    );
    let h = height(ui);
    plot(
        ui,
        ("rim-cel", h, false),
        ("n·v", "factor"),
        |x, y| format!("n·v = {x:.3}: {y:.3}"),
        |pu| {
            pu.line(
                Line::new(rim_name, PlotPoints::from(rim_curve(p))).color(colour::RIM).width(emphasis(p.rim.enabled)),
            );
            pu.line(
                Line::new(cel_name, PlotPoints::from(cel_curve(p))).color(colour::CEL).width(emphasis(p.cel.enabled)),
            );
            let r = shading::safe_pow(0.5, p.rim.power);
            pu.points(Points::new("rim at n·v = 0.5", vec![[0.5, r]]).radius(4.0).color(colour::MARK));
        },
    );
}

fn transfer_plot(p: &Params, ui: &mut Ui, height: &mut Height<'_>) {
    let g = p.output.gamma;
    ui.label(egui::RichText::new("Transfer curves: what the monitor shows").strong());
    let e = shading::gamma_encode(0.5, g);
    let (monitor, pow) = (format!("monitor x^{g:.2}"), format!("pow(x, 1/{g:.2})"));
    key_row(
        ui,
        &[
            ("linear".into(), Key("—", colour::NEUTRAL)),
            (monitor.clone(), Key("—", colour::BLINN)),
            (pow.clone(), Key("—", colour::PHONG)),
            ("exact sRGB".into(), Key("—", colour::SRGB)),
            (format!("0.5 -> {e:.3}"), Key("•", colour::MARK)),
        ],
    );
    let h = height(ui);
    plot(
        ui,
        ("transfer", h, false),
        ("value in", "value out"),
        |x, y| format!("{x:.3} -> {y:.3}"),
        |pu| {
            pu.line(Line::new("linear", PlotPoints::from(curve(|x| x))).color(colour::NEUTRAL));
            pu.line(Line::new(monitor, PlotPoints::from(curve(|x| shading::gamma_decode(x, g)))).color(colour::BLINN));
            pu.line(
                Line::new(pow, PlotPoints::from(curve(|x| shading::gamma_encode(x, g))))
                    .color(colour::PHONG)
                    .width(emphasis(p.output.encode == Encode::Pow)),
            );
            pu.line(
                Line::new("exact sRGB", PlotPoints::from(curve(shading::linear_to_srgb)))
                    .color(colour::SRGB)
                    .width(emphasis(p.output.encode == Encode::Srgb)),
            );
            pu.points(Points::new(format!("0.5 -> {e:.3}"), vec![[0.5, e]]).radius(4.0).color(colour::MARK));
        },
    );
}

fn attenuation_plot(p: &Params, ui: &mut Ui, height: &mut Height<'_>) -> egui::Rect {
    let g = p.output.gamma;
    let id = ui.make_persistent_id("attenuation-log");
    let mut log = ui.data(|d| d.get_temp::<bool>(id)).unwrap_or(false);
    ui.horizontal(|ui| {
        ui.label(egui::RichText::new("Attenuation against distance").strong());
        ui.checkbox(&mut log, "log d")
            .on_hover_text("Distance on a log scale from 1 to 3250 units: the Kc-Kl-Kq range table");
    });
    ui.data_mut(|d| d.insert_temp(id, log));
    let modes = [
        (AttenuationMode::Linear, colour::PHONG),
        (AttenuationMode::Quadratic, colour::BLINN),
        (AttenuationMode::ConstantLinearQuadratic, colour::CEL),
    ];
    let mut keys: Vec<(String, Key)> =
        modes.iter().map(|(m, c)| (super::controls::attenuation_name(*m).to_owned(), Key("—", *c))).collect();
    keys.push((format!("as seen uncorrected (^{g:.1})"), Key("- -", colour::NEUTRAL)));
    keys.push(("each light's distance to the target".into(), Key("|", colour::MARK)));
    key_row(ui, &keys);
    let x_label = if log { "distance d (scene units, log)" } else { "distance d (scene units)" };
    let h = height(ui);
    let readout = move |x: f64, y: f64| format!("d = {:.2}: {y:.3}", if log { 10f64.powf(x) } else { x });
    let distances: Vec<f64> =
        p.lights.iter().map(|l| (DVec3::from(l.position) - DVec3::from(p.camera.target)).length()).collect();
    let plot_ui = |pu: &mut egui_plot::PlotUi<'_>| {
        for (mode, color) in modes {
            let name = super::controls::attenuation_name(mode);
            let w = if p.attenuation.mode == mode { 3.0 } else { 1.2 };
            let (computed, seen) = if log {
                (attenuation_curve_log(p, mode, false), attenuation_curve_log(p, mode, true))
            } else {
                (attenuation_curve(p, mode, false), attenuation_curve(p, mode, true))
            };
            pu.line(Line::new(name, PlotPoints::from(computed)).color(color).width(w));
            pu.line(
                Line::new(format!("{name} seen ^{g:.1}"), PlotPoints::from(seen))
                    .color(color)
                    .width(w)
                    .style(egui_plot::LineStyle::dashed_loose()),
            );
        }
        for (i, d) in distances.iter().enumerate() {
            let x = if log { d.max(LOG_DISTANCE.0).log10() } else { *d };
            pu.vline(VLine::new(format!("light {}: d = {d:.2}", i + 1), x).color(colour::MARK));
        }
    };
    let id = if log { "attenuation-log" } else { "attenuation" };
    plot(ui, (id, h, log), (x_label, "attenuation"), readout, plot_ui)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phong_lobe_is_cut_off_at_90_degrees_blinn_is_not() {
        let mut p = Params::default();
        p.specular.phong_exponent = 1.0;
        p.specular.blinn_exponent = 1.0;
        let (phong, blinn) = specular_lobes(&p);
        let at = |pts: &[[f64; 2]], deg: f64| pts.iter().find(|q| q[0] >= deg).map(|q| q[1]).unwrap_or(-1.0);
        assert!(at(&phong, 89.0) > 0.0);
        assert_eq!(at(&phong, 91.0), 0.0);
        assert!(at(&blinn, 120.0) > 0.4);
    }

    #[test]
    fn cel_staircase_has_num_steps() {
        let mut p = Params::default();
        p.cel.bands = 5;
        let mut levels: Vec<f64> = cel_curve(&p).iter().map(|q| q[1]).collect();
        levels.dedup();
        assert_eq!(levels, vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
    }
}
