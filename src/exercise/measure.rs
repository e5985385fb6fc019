//! Measurement exercises: answered with the controls, graded on the f64 reference. The
//! accepted ranges are derived here from the lecture's own numbers, not written in.

use std::time::Instant;

use super::catalogue::{Exercise, Measure};
use super::error::ExerciseError;
use super::grade::{CheckResult, Example, Grade};
use super::num::{Args, Num, Value};
use crate::reference::exact::ExactRays;
use crate::scene::{AttenuationMode, Params, SpecularModel};
use crate::shading;

/// The size the highlight is measured at: LearnOpenGL's window, a quarter each way.
pub const MEASURE_SIZE: (u32, u32) = (200, 150);

/// A specular term over this counts as the highlight (its size is the pixels over it).
pub const HIGHLIGHT_LEVEL: f64 = 0.5;

/// The range table's rows around 50 (`assets/lecture/advanced-lighting.ron`'s step
/// "Attenuation: Kc, Kl, Kq and the range table"): range, Kc, Kl, Kq.
pub const RANGE_TABLE: [(f64, f64, f64, f64); 12] = [
    (7.0, 1.0, 0.7, 1.8),
    (13.0, 1.0, 0.35, 0.44),
    (20.0, 1.0, 0.22, 0.20),
    (32.0, 1.0, 0.14, 0.07),
    (50.0, 1.0, 0.09, 0.032),
    (65.0, 1.0, 0.07, 0.017),
    (100.0, 1.0, 0.045, 0.0075),
    (160.0, 1.0, 0.027, 0.0028),
    (200.0, 1.0, 0.022, 0.0019),
    (325.0, 1.0, 0.014, 0.0007),
    (600.0, 1.0, 0.007, 0.0002),
    (3250.0, 1.0, 0.0014, 0.000007),
];

/// Kc within this of 1 counts as 1 (a slider's step).
pub const KC_TOLERANCE: f64 = 0.01;

/// Pixels of `params`' first light's specular term over [`HIGHLIGHT_LEVEL`] (f64, exact rays).
pub fn highlight_pixels(params: &Params) -> Result<usize, ExerciseError> {
    let (w, h) = MEASURE_SIZE;
    let rays = ExactRays::new(params, w, h)?;
    let mut count = 0;
    for y in 0..h {
        for x in 0..w {
            let Some(hit) = rays.pixel(x, y)? else { continue };
            // The first light's term, as `shading::shade` computes it.
            let vectors = shading::Vectors::at(params, hit.position);
            let Some(&to_light) = vectors.to_lights.first() else { continue };
            let [n, v, l] = [hit.normal, vectors.to_eye, to_light].map(shading::safe_normalize);
            let (s, _) = shading::specular_term(&params.specular, n, l, v);
            count += usize::from(s > HIGHLIGHT_LEVEL);
        }
    }
    Ok(count)
}

/// `params` with Blinn-Phong at exponent `e`.
fn blinn(params: &Params, e: f64) -> Params {
    let mut p = params.clone();
    p.specular.model = SpecularModel::BlinnPhong;
    p.specular.blinn_exponent = e;
    p
}

fn render(params: &Params) -> Result<image::RgbaImage, ExerciseError> {
    let (w, h) = MEASURE_SIZE;
    Ok(crate::reference::render(params, w, h, crate::reference::Sampling::Centre)?.to_rgba())
}

/// One measured check: `value` against the accepted `[low, high]`.
fn measured(name: &str, about: String, term: &str, input: (&str, f64), value: f64, range: (f64, f64)) -> CheckResult {
    // The ends are measured with the same arithmetic as the value: a relative 1e-9 keeps an
    // answer exactly on an end (the lecture's own 32) inside.
    let slack = 1e-9 * range.0.abs().max(range.1.abs()).min(1e300);
    let passed = value >= range.0 - slack && value <= range.1 + slack && value.is_finite();
    let off = if passed { 0.0 } else { (value - range.0).abs().min((value - range.1).abs()) };
    CheckResult {
        name: name.to_owned(),
        about,
        passed,
        term: term.to_owned(),
        pixels: 1,
        pixels_failed: usize::from(!passed),
        non_finite: usize::from(!value.is_finite()),
        max_error: Num(if value.is_finite() { off } else { f64::NAN }),
        tolerance: Num(0.0),
        example: Some(Example {
            pixel: [0, 0],
            image: None,
            inputs: Args(vec![(input.0.to_owned(), Value::of(&[input.1]))]),
            yours: Value::of(&[value]),
            reference: Value::of(&[range.0, range.1]),
        }),
        diagnosis: None,
        mask: Vec::new(),
        width: 1,
        height: 1,
    }
}

/// Grades `params` (the window's or a params file's) for a measurement exercise.
pub fn grade_measure(exercise: &Exercise, measure: Measure, params: &Params) -> Result<Grade, ExerciseError> {
    let start = Instant::now();
    let checks = match measure {
        Measure::BlinnMatchesPhong { phong, rule } => blinn_checks(exercise, phong, rule, params)?,
        Measure::AttenuationRange { range } => attenuation_checks(range, params),
    };
    let passed = checks.iter().all(|c| c.passed);
    Ok(Grade {
        exercise: exercise.name.clone(),
        passed,
        checks,
        diagnosis: None,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// The highlight's size and ꟻLIP of `params`' Blinn-Phong exponent against Phong `phong`,
/// accepted within what the rule's ends (`rule.0`× and `rule.1`× `phong`) measure.
fn blinn_checks(
    exercise: &Exercise,
    phong: f64,
    rule: (f64, f64),
    params: &Params,
) -> Result<Vec<CheckResult>, ExerciseError> {
    let mut scene = crate::presets::load("phong-8")?;
    scene.specular.model = SpecularModel::Phong;
    scene.specular.phong_exponent = phong;
    let e = params.specular.blinn_exponent;
    let phong_size = highlight_pixels(&scene)?.max(1) as f64;
    let size = |e: f64| -> Result<f64, ExerciseError> { Ok(highlight_pixels(&blinn(&scene, e))? as f64 / phong_size) };
    let (lo_e, hi_e) = (phong * rule.0, phong * rule.1);
    let (a, b) = (size(lo_e)?, size(hi_e)?);
    let phong_image = render(&scene)?;
    let flip = |e: f64| -> Result<f64, ExerciseError> {
        crate::compare::flip_mean(&render(&blinn(&scene, e))?, &phong_image).map_err(|err| ExerciseError::Invalid {
            file: String::new(),
            name: exercise.name.clone(),
            reason: err.to_string(),
        })
    };
    let (fa, fb) = (flip(lo_e)?, flip(hi_e)?);
    Ok(vec![
        measured(
            "highlight size",
            format!(
                "Pixels of the specular term over {HIGHLIGHT_LEVEL} as a fraction of Phong {phong}'s; Blinn-Phong {lo_e} gives {:.2}, {hi_e} gives {:.2}.",
                a, b
            ),
            "specular",
            ("specular.blinn_exponent", e),
            size(e)?,
            (a.min(b), a.max(b)),
        ),
        measured(
            "ꟻLIP against Phong",
            format!(
                "Mean ꟻLIP of the f64 render against Phong {phong}'s; Blinn-Phong {lo_e} gives {fa:.4}, {hi_e} gives {fb:.4}."
            ),
            "image",
            ("specular.blinn_exponent", e),
            flip(e)?,
            (0.0, fa.max(fb)),
        ),
    ])
}

/// Kc, Kl, Kq of `params` against the range table's rows around `range`.
fn attenuation_checks(range: f64, params: &Params) -> Vec<CheckResult> {
    let a = &params.attenuation;
    let k =
        |kc: f64, kl: f64, kq: f64| shading::attenuation(AttenuationMode::ConstantLinearQuadratic, range, kc, kl, kq);
    let row = RANGE_TABLE.iter().position(|r| r.0 == range).unwrap_or(4);
    let at = |i: usize| RANGE_TABLE.get(i).map(|r| k(r.1, r.2, r.3));
    let mid = at(row).unwrap_or(0.0);
    let lo = at(row.wrapping_sub(1)).map_or(0.0, |n| (n * mid).sqrt());
    let hi = at(row + 1).map_or(1.0, |n| (n * mid).sqrt());
    let clq = a.mode == AttenuationMode::ConstantLinearQuadratic;
    let mut checks = vec![
        measured(
            "constant, linear, quadratic",
            "The mode is Kc + Kl·d + Kq·d² (1 when it is, 0 when not).".into(),
            "attenuation",
            ("attenuation.mode", f64::from(u8::from(clq))),
            f64::from(u8::from(clq)),
            (1.0, 1.0),
        ),
        measured(
            "Kc = 1",
            format!("The constant term keeps the light's full strength at its centre (within {KC_TOLERANCE})."),
            "attenuation",
            ("attenuation.kc", a.kc),
            a.kc,
            (1.0 - KC_TOLERANCE, 1.0 + KC_TOLERANCE),
        ),
        measured(
            "a quadratic fall-off",
            "Kq > 0: far from the light, the fall-off is 1/d².".into(),
            "attenuation",
            ("attenuation.kq", a.kq),
            a.kq,
            (f64::MIN_POSITIVE, f64::INFINITY),
        ),
    ];
    checks.push(measured(
                &format!("k({range}) between the neighbouring rows"),
                format!(
                    "At d = {range} the range table's row leaves {mid:.4}; accepted from √(its value · the row below's) = {lo:.4} to √(its value · the row above's) = {hi:.4}."
                ),
                "attenuation",
                ("distance", range),
                k(a.kc, a.kl, a.kq),
                (lo, hi),
            ));
    checks
}
