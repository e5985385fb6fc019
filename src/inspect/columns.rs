//! The three columns: the GPU's probe as written, and [`shading::shade_terms`] at the GPU's
//! inputs and along the exact ray.

use glam::DVec3;

use super::flags;
use super::types::{BACKGROUND, Column, ColumnLight, InputLight, Inputs, Vec3, encode_and_store};
use crate::gpu::GpuProbe;
use crate::reference::exact::ExactHit;
use crate::scene::{Params, SpecularModel};
use crate::shading::{self, Surface, Vectors, decode_texture};

fn v3(a: [f32; 3]) -> Vec3 {
    a.map(f64::from)
}

fn dv(a: [f32; 3]) -> DVec3 {
    DVec3::from(v3(a))
}

/// The specular cosine under its name: `(n_dot_h, r_dot_v)`.
fn cosines(model: SpecularModel, cosine: Option<f64>) -> (Option<f64>, Option<f64>) {
    match model {
        SpecularModel::BlinnPhong => (cosine, None),
        SpecularModel::Phong => (None, cosine),
        SpecularModel::Off => (None, None),
    }
}

fn empty(code: [u8; 3]) -> Column {
    Column {
        inputs: None,
        ambient: None,
        diffuse: None,
        specular: None,
        rim: None,
        cel: None,
        cel_band: None,
        lights: Vec::new(),
        linear: None,
        encoded: None,
        code,
        flags: Vec::new(),
    }
}

/// The GPU's inputs and column, converted from f32 exactly; on the background the column is
/// the clear colour and there are no inputs.
pub(super) fn from_probe(params: &Params, g: &GpuProbe) -> (Option<Inputs>, Column) {
    if !g.hit {
        return (None, empty(BACKGROUND));
    }
    let model = params.specular.model;
    let lights = g
        .lights
        .iter()
        .map(|l| {
            let (n_dot_h, r_dot_v) = cosines(model, l.specular_cosine.map(f64::from));
            InputLight { l: v3(l.l), distance: l.distance.into(), n_dot_l: l.n_dot_l.into(), n_dot_h, r_dot_v }
        })
        .collect();
    let inputs = Inputs {
        position: v3(g.position),
        normal: v3(g.normal),
        view: v3(g.view),
        n_dot_v: g.n_dot_v.into(),
        uv: g.uv.map(f64::from),
        texel_raw: g.texel_raw.map(v3),
        texel_decoded: g.texel_decoded.map(v3),
        specular_map: g.specular_map.map(f64::from),
        lights,
    };
    let mut column = Column {
        ambient: g.ambient.map(v3),
        diffuse: g.diffuse.map(v3),
        specular: g.specular.map(v3),
        rim: g.rim.map(v3),
        cel: g.cel.map(v3),
        cel_band: g.cel_band.map(f64::from),
        lights: g
            .lights
            .iter()
            .map(|l| ColumnLight {
                diffuse: v3(l.diffuse),
                specular: v3(l.specular),
                attenuation: l.attenuation.into(),
            })
            .collect(),
        linear: Some(v3(g.linear)),
        encoded: Some(v3(g.encoded)),
        ..empty(g.code)
    };
    column.flags = flags::of(params, &inputs, &column, Some(g.front_facing));
    (Some(inputs), column)
}

/// The f64 formula at the GPU's interpolated position, normal (before its normalisation),
/// vectors to the eye and the lights, UV and raw texel: the f32 inputs taken exactly,
/// everything after them in f64. A light the probe has no values for (cel, per-vertex
/// lighting) starts from the position, as the shader would.
pub(super) fn at_gpu_inputs(params: &Params, g: &GpuProbe) -> Column {
    let t = &params.texture;
    let texel = g.texel_raw.map(|raw| (dv(raw), decode_texture(dv(raw), t.decode, t.gamma)));
    let base = texel.map_or(DVec3::from(params.base_color), |(_, decoded)| decoded);
    let surface = Surface { position: dv(g.position), normal: dv(g.normal_interpolated), base };
    let exact = Vectors::at(params, surface.position);
    let vectors = Vectors {
        to_eye: dv(g.to_eye),
        to_lights: exact
            .to_lights
            .iter()
            .enumerate()
            .map(|(i, &e)| g.lights.get(i).map_or(e, |l| dv(l.to_light)))
            .collect(),
    };
    from_terms(params, &surface, &vectors, g.uv.map(f64::from), texel, g.specular_map.map(f64::from))
}

/// The f64 reference along the exact ray.
pub(super) fn exact(params: &Params, hit: &ExactHit) -> Column {
    let s = hit.surface();
    from_terms(
        params,
        &s,
        &Vectors::at(params, s.position),
        hit.uv,
        hit.texel_raw.zip(hit.texel_decoded),
        hit.specular_map,
    )
}

/// A column from [`shading::shade_terms_mapped`]; `texel` is the raw and the decoded texel,
/// `map` the specular map's value.
fn from_terms(
    params: &Params,
    s: &Surface,
    vectors: &Vectors,
    uv: [f64; 2],
    texel: Option<(DVec3, DVec3)>,
    map: Option<f64>,
) -> Column {
    let t = shading::shade_terms_from(params, s, vectors, map.unwrap_or(1.0));
    let model = params.specular.model;
    let inputs = Inputs {
        position: s.position.to_array(),
        normal: t.n.to_array(),
        view: t.v.to_array(),
        n_dot_v: t.n_dot_v,
        uv,
        texel_raw: texel.map(|(raw, _)| raw.to_array()),
        texel_decoded: texel.map(|(_, decoded)| decoded.to_array()),
        specular_map: map,
        lights: t
            .lights
            .iter()
            .map(|l| {
                let (n_dot_h, r_dot_v) = cosines(model, l.specular_cosine);
                InputLight { l: l.l.to_array(), distance: l.distance, n_dot_l: l.n_dot_l, n_dot_h, r_dot_v }
            })
            .collect(),
    };
    let (encoded, code) = encode_and_store(params, t.linear);
    let array = |c: Option<DVec3>| c.map(|v| v.to_array());
    let mut column = Column {
        ambient: array(t.ambient),
        diffuse: array(t.diffuse),
        specular: array(t.specular),
        rim: array(t.rim),
        cel: array(t.cel),
        cel_band: t.cel_band,
        lights: t
            .lights
            .iter()
            .map(|l| ColumnLight {
                diffuse: l.diffuse.to_array(),
                specular: l.specular.to_array(),
                attenuation: l.attenuation,
            })
            .collect(),
        linear: Some(t.linear.to_array()),
        encoded: Some(encoded.to_array()),
        ..empty(code)
    };
    column.flags = flags::of(params, &inputs, &column, None);
    column.inputs = Some(inputs);
    column
}
