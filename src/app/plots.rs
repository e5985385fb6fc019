//! Live plots of the lecture's curves, sampled from [`crate::shading`] (the f64 twin of the
//! shaders), never from a second copy of the formulas.

use egui::Ui;
use egui_plot::{Legend, Line, Plot, PlotPoints, Points, VLine};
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

fn plot(ui: &mut Ui, id: &str, x_label: &str, add: impl FnOnce(&mut egui_plot::PlotUi<'_>)) {
    Plot::new(id)
        .height(170.0)
        .legend(Legend::default().background_alpha(0.55).text_style(egui::TextStyle::Small))
        .x_axis_label(x_label)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_boxed_zoom(false)
        .show(ui, add);
}

pub fn plots_ui(p: &Params, ui: &mut Ui) {
    ui.heading("Curves");
    ui.label("Specular lobe against the angle from the reflection direction");
    let (phong, blinn) = specular_lobes(p);
    let half = |pts: &[[f64; 2]]| pts.iter().find(|q| q[1] <= 0.5).copied();
    plot(ui, "lobe", "angle from r (°)", |pu| {
        let s = &p.specular;
        let (pw, bw) = match s.model {
            SpecularModel::Phong => (3.0, 1.5),
            SpecularModel::BlinnPhong => (1.5, 3.0),
            SpecularModel::Off => (1.5, 1.5),
        };
        pu.line(Line::new(format!("Phong {:.1}", s.phong_exponent), PlotPoints::from(phong.clone())).width(pw));
        pu.line(Line::new(format!("Blinn-Phong {:.1}", s.blinn_exponent), PlotPoints::from(blinn.clone())).width(bw));
        pu.vline(VLine::new("Phong cut-off 90°", 90.0));
        let marks: Vec<[f64; 2]> = [half(&phong), half(&blinn)].into_iter().flatten().collect();
        pu.points(Points::new("half width", marks).radius(4.0));
    });
    ui.label("Rim (1 − n·v)^r and cel steps against n·v");
    plot(ui, "rim-cel", "n·v", |pu| {
        pu.line(
            Line::new(format!("rim r = {:.1}", p.rim.power), PlotPoints::from(rim_curve(p))).width(if p.rim.enabled {
                3.0
            } else {
                1.5
            }),
        );
        pu.line(
            Line::new(format!("cel num = {}", p.cel.bands), PlotPoints::from(cel_curve(p))).width(if p.cel.enabled {
                3.0
            } else {
                1.5
            }),
        );
        let r = shading::safe_pow(0.5, p.rim.power);
        pu.points(Points::new("rim at n·v = 0.5", vec![[0.5, r]]).radius(4.0));
    });
    ui.label("Transfer curves");
    let g = p.output.gamma;
    plot(ui, "transfer", "linear value", |pu| {
        pu.line(Line::new("linear", PlotPoints::from(curve(|x| x))));
        pu.line(Line::new(format!("monitor x^{g:.2}"), PlotPoints::from(curve(|x| shading::gamma_decode(x, g)))));
        pu.line(
            Line::new(format!("pow(x, 1/{g:.2})"), PlotPoints::from(curve(|x| shading::gamma_encode(x, g))))
                .width(if p.output.encode == Encode::Pow { 3.0 } else { 1.5 }),
        );
        pu.line(
            Line::new("exact sRGB", PlotPoints::from(curve(shading::linear_to_srgb)))
                .width(if p.output.encode == Encode::Srgb { 3.0 } else { 1.5 }),
        );
        let e = shading::gamma_encode(0.5, g);
        pu.points(Points::new(format!("0.5 -> {e:.2}"), vec![[0.5, e]]).radius(4.0));
    });
    ui.label("Attenuation: as computed, and as seen uncorrected (^γ)");
    plot(ui, "attenuation", "distance d", |pu| {
        for mode in [AttenuationMode::Linear, AttenuationMode::Quadratic, AttenuationMode::ConstantLinearQuadratic] {
            let name = super::controls::attenuation_name(mode);
            let w = if p.attenuation.mode == mode { 3.0 } else { 1.2 };
            pu.line(Line::new(name, PlotPoints::from(attenuation_curve(p, mode, false))).width(w));
            pu.line(
                Line::new(format!("{name} seen ^{g:.1}"), PlotPoints::from(attenuation_curve(p, mode, true)))
                    .width(w)
                    .style(egui_plot::LineStyle::dashed_loose()),
            );
        }
        if let Some(light) = p.lights.first() {
            let d = (DVec3::from(light.position) - DVec3::from(p.camera.target)).length();
            pu.vline(VLine::new(format!("light 1 to target: {d:.2}"), d));
        }
    });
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
