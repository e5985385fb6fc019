//! The sampled curves, from [`crate::shading`] (the f64 twin of the shaders), never from a
//! second copy of the formulas.

use glam::DVec3;

use crate::Params;
use crate::scene::{AttenuationMode, SpecularModel};
use crate::shading;

const SAMPLES: usize = 256;

/// The view direction at angle θ (degrees) from r = n = l (the lobe plot's set-up).
fn view_at(deg: f64) -> DVec3 {
    let t = deg.to_radians();
    DVec3::new(t.sin(), 0.0, t.cos())
}

/// One lobe's value at θ (degrees) between the view and the reflection direction, with the
/// light straight above the surface (so r = n and ⟨n,h⟩ = cos(θ/2)); `Off` has none.
pub fn lobe_value(p: &Params, model: SpecularModel, deg: f64) -> Option<f64> {
    let (n, v, s) = (DVec3::Z, view_at(deg), &p.specular);
    match model {
        SpecularModel::Phong => Some(shading::phong_specular(n, n, v, s.phong_exponent)),
        SpecularModel::BlinnPhong => Some(shading::blinn_phong_specular(n, n, v, s.blinn_exponent)),
        SpecularModel::Off => None,
    }
}

/// The lobe plot's θ (degrees) for a pixel's cosine under `model`: Phong's r·v is cos θ,
/// Blinn-Phong's n·h is cos(θ/2) in the plot's set-up. Where the pixel's value lies on the
/// plotted lobe, so the inspector can fill [`super::PlotProbe::angle_deg`] with it.
pub fn lobe_angle_deg(model: SpecularModel, cosine: f64) -> f64 {
    let a = cosine.clamp(-1.0, 1.0).acos().to_degrees();
    if model == SpecularModel::BlinnPhong { 2.0 * a } else { a }
}

/// Phong and Blinn-Phong against θ (see [`lobe_value`]).
pub fn specular_lobes(p: &Params) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let sample = |model| -> Vec<[f64; 2]> {
        (0..=SAMPLES)
            .map(|i| 180.0 * i as f64 / SAMPLES as f64)
            .map(|deg| [deg, lobe_value(p, model, deg).unwrap_or(0.0)])
            .collect()
    };
    (sample(SpecularModel::Phong), sample(SpecularModel::BlinnPhong))
}

/// `(1 − x)^r` at x = n·v.
pub fn rim_value(p: &Params, x: f64) -> f64 {
    shading::rim_lighting(DVec3::Z, DVec3::new((1.0 - x * x).max(0.0).sqrt(), 0.0, x), DVec3::ONE, p.rim.power).x
}

/// The cel step at x = n·v for the current band count.
pub fn cel_value(p: &Params, x: f64) -> f64 {
    let v = DVec3::new((1.0 - x * x).max(0.0).sqrt(), 0.0, x);
    shading::cel_shading(DVec3::Z, v, DVec3::ONE, f64::from(p.cel.bands)).x
}

/// `(1 − x)^r` for x = n·v in 0..1.
pub fn rim_curve(p: &Params) -> Vec<[f64; 2]> {
    curve(|x| rim_value(p, x))
}

/// The cel staircase for the current band count.
pub fn cel_curve(p: &Params) -> Vec<[f64; 2]> {
    (0..=4 * SAMPLES).map(|i| i as f64 / (4 * SAMPLES) as f64).map(|x| [x, cel_value(p, x)]).collect()
}

/// `f` sampled over 0..1.
pub fn curve(f: impl Fn(f64) -> f64) -> Vec<[f64; 2]> {
    (0..=SAMPLES).map(|i| i as f64 / SAMPLES as f64).map(|x| [x, f(x)]).collect()
}

/// The view's output encode of one channel (what its shader writes for a linear value).
pub fn encode(p: &Params, x: f64) -> f64 {
    shading::encode_output(DVec3::splat(x), p.output.encode, p.output.gamma).x
}

/// What a γ monitor shows for the view's output of linear value `x`: `(encode x)^γ`.
pub fn seen(p: &Params, x: f64) -> f64 {
    shading::gamma_decode(encode(p, x), p.output.gamma)
}

/// Rec. 709 luminance of a linear colour: the transfer plot's one x per probe.
pub fn luminance(c: [f64; 3]) -> f64 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

/// An attenuation law at distance `d`, clamped to 1 as the shader's light is.
pub fn attenuation_value(p: &Params, mode: AttenuationMode, d: f64) -> f64 {
    let a = &p.attenuation;
    shading::attenuation(mode, d, a.kc, a.kl, a.kq).min(1.0)
}

/// An attenuation law over 0.1..10 units, as computed and as seen on an uncorrected display.
pub fn attenuation_curve(p: &Params, mode: AttenuationMode, perceived: bool) -> Vec<[f64; 2]> {
    attenuation_over(p, mode, |t| 0.1 + 9.9 * t, |d| d, perceived)
}

/// Distances the log-scale attenuation plot spans: the lecture's Kc-Kl-Kq range table goes
/// from 7 to 3250 units.
pub const LOG_DISTANCE: (f64, f64) = (1.0, 3250.0);

/// An attenuation law over `LOG_DISTANCE`, logarithmically spaced, x = log10(d).
pub fn attenuation_curve_log(p: &Params, mode: AttenuationMode, perceived: bool) -> Vec<[f64; 2]> {
    let (lo, hi) = (LOG_DISTANCE.0.log10(), LOG_DISTANCE.1.log10());
    attenuation_over(p, mode, |t| 10f64.powf(lo + (hi - lo) * t), f64::log10, perceived)
}

/// The plot's x for distance `d` on a linear or log axis.
pub fn distance_x(d: f64, log: bool) -> f64 {
    if log { d.max(LOG_DISTANCE.0).log10() } else { d }
}

/// `perceived`: as an uncorrected γ monitor shows the computed value.
fn attenuation_over(
    p: &Params,
    mode: AttenuationMode,
    distance: impl Fn(f64) -> f64,
    x: impl Fn(f64) -> f64,
    perceived: bool,
) -> Vec<[f64; 2]> {
    (0..=SAMPLES)
        .map(|i| distance(i as f64 / SAMPLES as f64))
        .map(|d| {
            let v = attenuation_value(p, mode, d);
            [x(d), if perceived { shading::gamma_decode(v, p.output.gamma) } else { v }]
        })
        .collect()
}

/// The view's attenuation law as its monitor shows it (after its encode): the figure's curve.
pub fn attenuation_seen_curve(p: &Params, log: bool) -> Vec<[f64; 2]> {
    let mode = p.attenuation.mode;
    let mut pts = if log { attenuation_curve_log(p, mode, false) } else { attenuation_curve(p, mode, false) };
    for q in &mut pts {
        q[1] = seen(p, q[1]);
    }
    pts
}
