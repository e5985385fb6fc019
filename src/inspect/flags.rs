//! What a column's numbers do not say by themselves: a clipped value, a back face, a NaN, a
//! specular lobe no `N·L` gate removes, a step edge the pixel sits on within float error.

use glam::DVec3;

use super::types::{Column, Inputs, Tolerance, Vec3, encode_and_store};
use crate::scene::{Params, SpecularModel};

/// The flag of a specular term that shows from a light behind the surface: the lecture's
/// shaders do not gate specular by `N·L > 0` (Blinn-Phong's `N·H` stays positive there).
pub const UNGATED: &str = "ungated: N·L < 0";
/// The flag of a lit pixel past Phong's cut-off (`R·V < 0`, the light in front).
pub const PHONG_CUT_OFF: &str = "past Phong's cut-off";
/// A cel band edge counts as "within float error" when `n·v · bands` is this close to an
/// integer, relative to its size (at least 1): f32's `n·v` is good to a few 1e-7 (see
/// [`Tolerance::MEASURED`]), so a pixel this close may fall in either band on any GPU.
pub const STEP_EDGE_RELATIVE: f64 = 1e-5;

/// The flags of one column; `front_facing` is the rasteriser's (GPU column only).
pub(super) fn of(params: &Params, inputs: &Inputs, column: &Column, front_facing: Option<bool>) -> Vec<String> {
    let mut flags = Vec::new();
    if let Some(e) = column.encoded
        && e.iter().any(|c| *c > 1.0)
    {
        flags.push("clipped above 1: the target stores 1 (code 255)".to_owned());
    }
    if front_facing == Some(false) || inputs.n_dot_v < 0.0 {
        flags.push(format!("back-facing: n·v = {:.6}", inputs.n_dot_v));
    }
    if has_nan(inputs, column) {
        flags.push("NaN".to_owned());
    }
    let ungated: Vec<String> = inputs
        .lights
        .iter()
        .zip(&column.lights)
        .enumerate()
        .filter(|(_, (i, c))| i.n_dot_l < 0.0 && column.linear.is_some_and(|sum| shows(params, sum, c.specular)))
        .map(|(k, _)| (k + 1).to_string())
        .collect();
    if !ungated.is_empty() {
        let which = ungated.join(", ");
        flags
            .push(format!("{UNGATED}: the specular of light {which} shows (changes the code) from behind the surface"));
    }
    if params.cel.enabled {
        let bands = f64::from(params.cel.bands);
        let x = inputs.n_dot_v * bands;
        let edge = x.round();
        // Steps are at 0, 1, …, bands − 1 (past `bands` the clamp holds the top band).
        if (0.0..bands).contains(&edge) && (x - edge).abs() <= STEP_EDGE_RELATIVE * x.abs().max(1.0) {
            flags.push(format!("step edge within float error: cel band edge (n·v · bands = {x:.7})"));
        }
    }
    if params.specular.model == SpecularModel::Phong {
        // The lecture's question "why is the highlight cut off here": the light is in front,
        // yet Phong's lobe is 0 (Blinn-Phong's N·H would still be positive).
        let cut: Vec<String> = (inputs.lights.iter().enumerate())
            .filter(|(_, l)| l.n_dot_l > 0.0 && l.r_dot_v.is_some_and(|c| c < 0.0))
            .map(|(k, _)| (k + 1).to_string())
            .collect();
        if !cut.is_empty() {
            flags.push(format!("{PHONG_CUT_OFF}: R·V < 0, so the specular of light {} is 0", cut.join(", ")));
        }
        for (k, light) in inputs.lights.iter().enumerate() {
            if let Some(r_dot_v) = light.r_dot_v
                && r_dot_v.abs() <= Tolerance::MEASURED.at_gpu_inputs.cosine
            {
                flags.push(format!(
                    "step edge within float error: Phong cut-off (light {}: r·v = {r_dot_v:.2e})",
                    k + 1
                ));
            }
        }
    }
    flags
}

/// Whether `part` of the linear `sum` changes the stored code: what "shows" means for a term.
fn shows(params: &Params, sum: Vec3, part: Vec3) -> bool {
    let sum = DVec3::from(sum);
    encode_and_store(params, sum).1 != encode_and_store(params, sum - DVec3::from(part)).1
}

fn has_nan(inputs: &Inputs, c: &Column) -> bool {
    let mut values: Vec<f64> = [inputs.position, inputs.normal, inputs.view].concat();
    values.extend([inputs.n_dot_v, inputs.uv[0], inputs.uv[1]]);
    values.extend(inputs.texel_raw.into_iter().chain(inputs.texel_decoded).flatten());
    for l in &inputs.lights {
        values.extend(l.l);
        values.extend([l.distance, l.n_dot_l]);
        values.extend(l.n_dot_h.into_iter().chain(l.r_dot_v));
    }
    for t in [c.ambient, c.diffuse, c.specular, c.rim, c.cel, c.linear, c.encoded].into_iter().flatten() {
        values.extend(t);
    }
    values.extend(c.cel_band);
    for l in &c.lights {
        values.extend(l.diffuse);
        values.extend(l.specular);
        values.push(l.attenuation);
    }
    values.iter().any(|v| v.is_nan())
}
