//! A check's inputs: for every pixel of its scene (or every sample of its row), the exact
//! arguments of the exercise's function, computed in f64 from the scene's geometry and
//! rounded to f32 as the harness takes them.

use glam::DVec3;

use super::catalogue::{Check, CheckScene};
use super::error::ExerciseError;
use crate::reference::exact::ExactRays;
use crate::scene::{AttenuationMode, Params, Patch};
use crate::stability::{Function, Input};
use ron::value::RawValue;

/// A scene check's image size: 96 × 72 covers every edge the checks are for at a few
/// thousand pixels per image, and keeps a sweep of 20 images well under a second in f64.
pub const SCENE_SIZE: (u32, u32) = (96, 72);

/// One image of a check: its label (the swept field's value) and each pixel's input.
#[derive(Debug, Clone)]
pub struct CheckImage {
    pub label: Option<String>,
    /// The scene it shows (`None` for a row of samples).
    pub params: Option<Params>,
    /// Row by row; `None` where no surface is hit.
    pub pixels: Vec<Option<Input>>,
}

/// A check's images, all `width × height`.
#[derive(Debug, Clone)]
pub struct CheckInputs {
    pub width: u32,
    pub height: u32,
    pub images: Vec<CheckImage>,
}

impl CheckInputs {
    /// Every pixel that has an input, in order: image, then row, then column.
    pub fn count(&self) -> usize {
        self.images.iter().map(|i| i.pixels.iter().flatten().count()).sum()
    }
}

/// The mode the harness reads from `a.y`.
fn mode_code(m: AttenuationMode) -> f32 {
    match m {
        AttenuationMode::None => 0.0,
        AttenuationMode::Linear => 1.0,
        AttenuationMode::Quadratic => 2.0,
        AttenuationMode::ConstantLinearQuadratic => 3.0,
    }
}

/// The name of the harness's mode code.
pub fn mode_name(code: f32) -> &'static str {
    match code as u32 {
        1 => "ATTENUATION_LINEAR",
        2 => "ATTENUATION_QUADRATIC",
        3 => "ATTENUATION_CLQ",
        _ => "ATTENUATION_NONE",
    }
}

fn put(x: &mut Input, at: usize, v: DVec3) {
    x[at] = v.x as f32;
    x[at + 1] = v.y as f32;
    x[at + 2] = v.z as f32;
}

/// The function's input at a surface point `p` with unit normal `n` of `params`.
fn surface_input(f: Function, params: &Params, p: DVec3, n: DVec3) -> Input {
    let mut x = [0.0; 16];
    let v = (params.eye() - p).normalize_or_zero();
    let to_light = params.lights.first().map_or(DVec3::Z, |l| DVec3::from(l.position) - p);
    match f {
        Function::PhongSpecular | Function::BlinnPhongSpecular => {
            put(&mut x, 0, n);
            put(&mut x, 4, to_light.normalize_or_zero());
            put(&mut x, 8, v);
            let s = if f == Function::PhongSpecular {
                params.specular.phong_exponent
            } else {
                params.specular.blinn_exponent
            };
            x[12] = s as f32;
        }
        Function::RimLighting => {
            put(&mut x, 0, n);
            put(&mut x, 4, v);
            put(&mut x, 8, DVec3::from(params.rim.color));
            x[12] = params.rim.power as f32;
        }
        Function::CelShading => {
            put(&mut x, 0, n);
            put(&mut x, 4, v);
            put(&mut x, 8, DVec3::from(params.cel.color));
            x[12] = params.cel.bands as f32;
        }
        Function::Attenuation => {
            let a = &params.attenuation;
            x[0] = to_light.length() as f32;
            x[1] = mode_code(a.mode);
            (x[4], x[5], x[6]) = (a.kc as f32, a.kl as f32, a.kq as f32);
        }
        _ => {}
    }
    x
}

/// A swept field's value as the RON a patch takes: whole numbers for integer fields.
fn ron_number(v: f64) -> Result<Box<RawValue>, ExerciseError> {
    let text = if v.fract() == 0.0 && v.abs() < 1e9 { format!("{v:.1}") } else { format!("{v}") };
    RawValue::from_boxed_ron(text.into_boxed_str()).map_err(|e| crate::scene::ParamsError::Parse(e.to_string()).into())
}

/// The check's inputs for function `f`.
pub fn check_inputs(f: Function, check: &Check) -> Result<CheckInputs, ExerciseError> {
    match &check.scene {
        CheckScene::Scene { preset, patch, each } => {
            let base = crate::scene::patch(&crate::presets::load(preset)?, patch)?;
            let variants: Vec<(Option<String>, Params)> = match each {
                None => vec![(None, base)],
                Some((field, values)) => values
                    .iter()
                    .map(|v| {
                        let mut one = Patch::new();
                        // Integer fields (cel.bands) take a whole number.
                        let raw = if field == "cel.bands" {
                            RawValue::from_boxed_ron(format!("{}", *v as i64).into_boxed_str())
                                .map_err(|e| crate::scene::ParamsError::Parse(e.to_string()).into())
                        } else {
                            ron_number(*v)
                        };
                        one.insert(field.clone(), raw?);
                        Ok((Some(format!("{field} = {v}")), crate::scene::patch(&base, &one)?))
                    })
                    .collect::<Result<_, ExerciseError>>()?,
            };
            let (w, h) = SCENE_SIZE;
            let mut images = Vec::with_capacity(variants.len());
            for (label, params) in variants {
                let rays = ExactRays::new(&params, w, h)?;
                let mut pixels = Vec::with_capacity((w * h) as usize);
                for y in 0..h {
                    for x in 0..w {
                        let hit = rays.pixel(x, y)?;
                        pixels.push(hit.map(|hit| {
                            let n = hit.normal.normalize_or_zero();
                            surface_input(f, &params, hit.position, n)
                        }));
                    }
                }
                images.push(CheckImage { label, params: Some(params), pixels });
            }
            Ok(CheckInputs { width: w, height: h, images })
        }
        CheckScene::Ramp { from, to, count } => {
            let n = (*count).max(2);
            let pixels = (0..n)
                .map(|i| {
                    let mut x = [0.0; 16];
                    x[0] = (from + (to - from) * f64::from(i) / f64::from(n - 1)) as f32;
                    Some(x)
                })
                .collect();
            Ok(CheckInputs { width: n, height: 1, images: vec![CheckImage { label: None, params: None, pixels }] })
        }
        CheckScene::Distances { from, to, count, k } => {
            let n = (*count).max(2);
            let modes = [
                AttenuationMode::None,
                AttenuationMode::Linear,
                AttenuationMode::Quadratic,
                AttenuationMode::ConstantLinearQuadratic,
            ];
            let mut pixels = Vec::new();
            let mut rows = 0;
            for mode in modes {
                for &(kc, kl, kq) in k {
                    rows += 1;
                    for i in 0..n {
                        let t = f64::from(i) / f64::from(n - 1);
                        let d = from * (to / from).powf(t);
                        let mut x = [0.0; 16];
                        x[0] = d as f32;
                        x[1] = mode_code(mode);
                        (x[4], x[5], x[6]) = (kc as f32, kl as f32, kq as f32);
                        pixels.push(Some(x));
                    }
                }
            }
            Ok(CheckInputs { width: n, height: rows, images: vec![CheckImage { label: None, params: None, pixels }] })
        }
    }
}

/// The input's arguments by name, as the function's signature calls them.
pub fn named(f: Function, x: &Input) -> Vec<(&'static str, Vec<f64>)> {
    let v = |o: usize| vec![f64::from(x[o]), f64::from(x[o + 1]), f64::from(x[o + 2])];
    let s = |o: usize| vec![f64::from(x[o])];
    match f {
        Function::PhongSpecular | Function::BlinnPhongSpecular => {
            vec![("n", v(0)), ("l", v(4)), ("v", v(8)), ("shininess", s(12))]
        }
        Function::RimLighting => vec![("n", v(0)), ("v", v(4)), ("rim_color", v(8)), ("rim_power", s(12))],
        Function::CelShading => vec![("n", v(0)), ("v", v(4)), ("cel_color", v(8)), ("bands", s(12))],
        Function::Attenuation => {
            vec![("mode", s(1)), ("distance", s(0)), ("kc", s(4)), ("kl", s(5)), ("kq", s(6))]
        }
        _ => vec![("x", s(0))],
    }
}

/// How many channels of the harness's output the function returns.
pub fn channels(f: Function) -> usize {
    match f {
        Function::RimLighting | Function::CelShading | Function::SafeNormalize => 3,
        _ => 1,
    }
}
