//! The table on synthetic probes: every flag with an input that triggers it and one that
//! does not; the exact column against `reference::render`; the terms against `linear`.

use glam::DVec3;

use super::*;
use crate::gpu::{GpuProbe, ProbeLight};
use crate::reference::exact::ExactRays;
use crate::reference::{self, Sampling};
use crate::scene::{BACKGROUND_CODE, Params};
use crate::shading::{self, Surface};

fn f(v: DVec3) -> [f32; 3] {
    v.as_vec3().to_array()
}

/// A probe as a perfect f32 GPU would write it at the exact ray's point of pixel (x, y):
/// the f64 terms rounded to f32.
fn synthetic(params: &Params, w: u32, h: u32, x: u32, y: u32) -> GpuProbe {
    let rays = ExactRays::new(params, w, h).expect("rays");
    let Some(hit) = rays.pixel(x, y).expect("inside") else {
        return GpuProbe { pixel: [x, y], ..GpuProbe::default() };
    };
    let t = shading::shade_terms_mapped(params, &hit.surface(), hit.specular_map.unwrap_or(1.0));
    let p = params;
    let encoded = shading::encode_output(t.linear, p.output.encode, p.output.gamma);
    let code = encoded.to_array().map(|c| shading::store_code(c, crate::scene::TextureFormat::Unorm));
    GpuProbe {
        pixel: [x, y],
        hit: true,
        front_facing: true,
        sample: None,
        position: f(hit.position),
        normal_interpolated: f(hit.normal),
        normal: f(t.n),
        view: f(t.v),
        to_eye: f(params.eye() - hit.position),
        n_dot_v: t.n_dot_v as f32,
        uv: hit.uv.map(|u| u as f32),
        texel_raw: hit.texel_raw.map(f),
        texel_decoded: hit.texel_decoded.map(f),
        specular_map: hit.specular_map.map(|m| m as f32),
        ambient: t.ambient.map(f),
        diffuse: t.diffuse.map(f),
        specular: t.specular.map(f),
        rim: t.rim.map(f),
        cel: t.cel.map(f),
        cel_band: t.cel_band.map(|b| b as f32),
        lights: t
            .lights
            .iter()
            .zip(&params.lights)
            .map(|(l, light)| ProbeLight {
                l: f(l.l),
                distance: l.distance as f32,
                n_dot_l: l.n_dot_l as f32,
                specular_cosine: l.specular_cosine.map(|c| c as f32),
                attenuation: l.attenuation as f32,
                diffuse: f(l.diffuse),
                specular: f(l.specular),
                to_light: f(DVec3::from(light.position) - hit.position),
            })
            .collect(),
        linear: f(t.linear),
        encoded: f(encoded),
        code,
    }
}

fn gpu_flags(params: &Params, probe: &GpuProbe) -> Vec<String> {
    inspect(params, 64, 48, probe).expect("inspect").gpu.flags
}

fn has(flags: &[String], what: &str) -> bool {
    flags.iter().any(|f| f.starts_with(what))
}

/// The default scene's probe at the sphere's centre pixel: lit, front-facing, unclipped.
fn centre() -> (Params, GpuProbe) {
    let p = Params::default();
    let probe = synthetic(&p, 64, 48, 32, 24);
    assert!(probe.hit);
    (p, probe)
}

#[test]
fn a_plain_pixel_has_no_flags_in_any_column() {
    let (p, probe) = centre();
    let i = inspect(&p, 64, 48, &probe).expect("inspect");
    assert_eq!(i.surface, SurfaceKind::Sphere);
    for c in [Some(&i.gpu), i.f64_at_gpu_inputs.as_ref(), i.f64_exact.as_ref()] {
        assert_eq!(c.expect("column").flags, Vec::<String>::new());
    }
}

#[test]
fn clipped_above_1() {
    let (p, mut probe) = centre();
    probe.encoded = [0.9999, 0.5, 0.2];
    assert!(!has(&gpu_flags(&p, &probe), "clipped above 1"));
    probe.encoded = [1.0001, 0.5, 0.2];
    assert!(has(&gpu_flags(&p, &probe), "clipped above 1"));
}

#[test]
fn nan_anywhere() {
    let (p, mut probe) = centre();
    probe.lights[0].specular = [0.1, f32::NAN, 0.1];
    assert!(has(&gpu_flags(&p, &probe), "NaN"));
    probe.lights[0].specular = [0.1, 0.1, 0.1];
    assert!(!has(&gpu_flags(&p, &probe), "NaN"));
}

#[test]
fn back_facing_by_the_rasteriser_or_by_n_dot_v() {
    let (p, mut probe) = centre();
    probe.front_facing = false;
    assert!(has(&gpu_flags(&p, &probe), "back-facing"));
    probe.front_facing = true;
    probe.n_dot_v = -0.01;
    assert!(has(&gpu_flags(&p, &probe), "back-facing"));
    probe.n_dot_v = 0.01;
    assert!(!has(&gpu_flags(&p, &probe), "back-facing"));
}

#[test]
fn ungated_when_specular_shows_behind_the_light() {
    let (p, mut probe) = centre();
    probe.lights[0].n_dot_l = -0.05;
    probe.lights[0].specular = [0.01; 3];
    let flags = gpu_flags(&p, &probe);
    assert!(has(&flags, UNGATED), "{flags:?}");
    assert!(flags.iter().any(|f| f.contains("light 1")));
    // Behind the surface but no specular, or too little to change the code: nothing to
    // explain.
    probe.lights[0].specular = [0.0; 3];
    assert!(!has(&gpu_flags(&p, &probe), UNGATED));
    probe.lights[0].specular = [1e-5; 3];
    assert!(!has(&gpu_flags(&p, &probe), UNGATED));
    // Specular with the light in front: gated or not, N·L is not the reason.
    probe.lights[0].n_dot_l = 0.05;
    probe.lights[0].specular = [0.01; 3];
    assert!(!has(&gpu_flags(&p, &probe), UNGATED));
}

#[test]
fn step_edges_within_float_error() {
    // Cel, 3 bands: n·v = 2/3 is the edge between bands 2 and 3.
    let p = crate::presets::load("cel-3").expect("preset");
    let mut probe = synthetic(&p, 64, 48, 32, 24);
    probe.n_dot_v = (2.0 / 3.0 + 1e-7) as f32;
    assert!(has(&gpu_flags(&p, &probe), "step edge within float error: cel"));
    // 1e-4 past the edge (n·v · 3 = 2.0003) is a clear side, not float error.
    probe.n_dot_v = (2.0 / 3.0 + 1e-4) as f32;
    assert!(!has(&gpu_flags(&p, &probe), "step edge"));
    // n·v = 1 is the top band's end, not an edge.
    probe.n_dot_v = 1.0;
    assert!(!has(&gpu_flags(&p, &probe), "step edge"));
    // Phong: r·v at 0 is the cut-off.
    let p = crate::presets::load("phong-cutoff").expect("preset");
    let mut probe = synthetic(&p, 64, 48, 32, 30);
    assert!(probe.hit && probe.lights[0].specular_cosine.is_some());
    probe.lights[0].specular_cosine = Some(1e-8);
    assert!(has(&gpu_flags(&p, &probe), "step edge within float error: Phong"));
    probe.lights[0].specular_cosine = Some(1e-4);
    assert!(!has(&gpu_flags(&p, &probe), "step edge"));
    // Past the cut-off with the light in front: said, with the light's number.
    assert!(!has(&gpu_flags(&p, &probe), PHONG_CUT_OFF));
    probe.lights[0].specular_cosine = Some(-0.2);
    let flags = gpu_flags(&p, &probe);
    assert!(probe.lights[0].n_dot_l > 0.0);
    assert!(flags.iter().any(|f| f.starts_with(PHONG_CUT_OFF) && f.contains("light 1")), "{flags:?}");
    // With the light behind the surface the cut-off is not why the specular is 0.
    probe.lights[0].n_dot_l = -0.1;
    assert!(!has(&gpu_flags(&p, &probe), PHONG_CUT_OFF));
}

#[test]
fn the_exact_column_is_the_reference_pixel() {
    for name in ["default", "phong-cutoff", "cel-5", "gamma-on-quadratic", "srgb-texture-on", "spheres-rim"] {
        let p = crate::presets::load(name).expect("preset");
        let (w, h) = (48, 36);
        let image = reference::render(&p, w, h, Sampling::Centre).expect("reference").to_rgba();
        let rays = ExactRays::new(&p, w, h).expect("rays");
        for y in 0..h {
            for x in 0..w {
                let probe = GpuProbe { pixel: [x, y], ..GpuProbe::default() };
                let i = inspect_with(&rays, &probe).expect("inspect");
                let expect: [u8; 3] = image.get_pixel(x, y).0[..3].try_into().expect("rgb");
                let got = i.f64_exact.as_ref().map_or([BACKGROUND_CODE; 3], |c| c.code);
                assert_eq!(got, expect, "{name} pixel ({x}, {y})");
            }
        }
    }
}

/// Ambient + diffuse + specular + rim (or cel + rim) is `linear`, and the lights add up to
/// the totals, in both f64 columns.
fn assert_terms_add_up(c: &Column) {
    let sum = |parts: &[Option<Vec3>]| parts.iter().flatten().fold(DVec3::ZERO, |s, v| s + DVec3::from(*v));
    let total = sum(&[c.ambient, c.diffuse, c.specular, c.rim, c.cel]);
    let linear = DVec3::from(c.linear.expect("linear"));
    assert!((total - linear).abs().max_element() < 1e-12, "{total} vs {linear}");
    if c.cel.is_none() {
        let lights = c.lights.iter().fold(DVec3::ZERO, |s, l| s + DVec3::from(l.diffuse) + DVec3::from(l.specular));
        let lit = sum(&[c.diffuse, c.specular]);
        assert!((lights - lit).abs().max_element() < 1e-12);
    }
}

#[test]
fn the_terms_add_up_to_linear() {
    for (name, x, y) in [("default", 40, 20), ("rim", 20, 24), ("gamma-on-linear", 32, 40), ("cel-3", 30, 30)] {
        let p = crate::presets::load(name).expect("preset");
        let probe = synthetic(&p, 64, 48, x, y);
        let i = inspect(&p, 64, 48, &probe).expect("inspect");
        for c in [i.f64_at_gpu_inputs.as_ref(), i.f64_exact.as_ref()] {
            let c = c.unwrap_or_else(|| panic!("{name}: ({x}, {y}) misses"));
            assert_terms_add_up(c);
        }
        if name == "gamma-on-linear" {
            assert_eq!(i.surface, SurfaceKind::Floor);
            assert_eq!(i.f64_exact.as_ref().map(|c| c.lights.len()), Some(4));
        }
    }
}

#[test]
fn shade_is_the_sum_of_its_terms() {
    // A planted wrong term (diffuse counted twice) must break this.
    let p = Params::default();
    let s = Surface { position: DVec3::new(0.6, 0.0, 0.8), normal: DVec3::new(0.6, 0.0, 0.8), base: DVec3::ONE };
    let t = shading::shade_terms(&p, &s);
    let parts = [t.ambient, t.diffuse, t.specular].map(|v| v.expect("term"));
    assert!((parts.iter().sum::<DVec3>() - shading::shade(&p, &s)).abs().max_element() < 1e-15);
}

#[test]
fn the_background_has_no_inputs_and_the_clear_colour() {
    let p = Params::default();
    let probe = GpuProbe { pixel: [0, 0], ..GpuProbe::default() };
    let i = inspect(&p, 64, 48, &probe).expect("inspect");
    assert_eq!(i.surface, SurfaceKind::Background);
    assert_eq!(i.gpu.code, [BACKGROUND_CODE; 3]);
    assert!(i.inputs.is_none() && i.f64_at_gpu_inputs.is_none() && i.f64_exact.is_none());
    let json: serde_json::Value = serde_json::from_str(&i.to_json()).expect("json");
    assert_eq!(json["surface"], "background");
    assert!(json["f64_exact"].is_null());
    assert!(i.to_table().contains("misses"));
}

#[test]
fn json_has_the_documented_fields_and_null_for_missing_terms() {
    let (p, probe) = centre();
    let i = inspect(&p, 64, 48, &probe).expect("inspect");
    let json: serde_json::Value = serde_json::from_str(&i.to_json()).expect("json");
    assert_eq!(json["pixel"], serde_json::json!([32, 24]));
    assert_eq!(json["size"], serde_json::json!([64, 48]));
    assert_eq!(json["surface"], "sphere");
    for key in ["position", "normal", "view", "uv", "texel_raw", "texel_decoded", "lights"] {
        assert!(json["inputs"].get(key).is_some(), "inputs.{key}");
    }
    let light = &json["inputs"]["lights"][0];
    for key in ["l", "distance", "n_dot_l", "n_dot_h"] {
        assert!(light[key].is_number() || light[key].is_array(), "inputs.lights[0].{key}");
    }
    assert!(light["r_dot_v"].is_null());
    for column in ["gpu", "f64_at_gpu_inputs", "f64_exact"] {
        let c = &json[column];
        for key in ["ambient", "diffuse", "specular", "linear", "encoded", "code"] {
            assert!(c[key].is_array(), "{column}.{key}");
        }
        // The default scene has no rim and no cel.
        assert!(c["rim"].is_null() && c["cel_band"].is_null(), "{column}");
        assert!(c["lights"][0]["attenuation"].is_number());
        assert!(c["flags"].is_array());
    }
    assert!(json["tolerance"]["device"].is_string());
    let table = i.to_table();
    println!("{table}");
    for row in ["position", "light 1 N·H", "ambient", "linear", "encoded", "code", "GPU f32", "f64 exact"] {
        assert!(table.contains(row), "{row} missing:\n{table}");
    }
}

#[test]
fn the_window_inspector_gives_each_view_its_own_inspections() {
    let a = Params::default();
    let b = crate::presets::load("rim").expect("preset");
    let probes_a = [synthetic(&a, 64, 48, 32, 24), synthetic(&a, 64, 48, 1, 1)];
    let probes_b = [synthetic(&b, 64, 48, 20, 24)];
    let mut inspector = Inspector::default();
    for _ in 0..2 {
        let got = inspector.inspect(&[(&a, &probes_a), (&b, &probes_b)], 64, 48).expect("inspect");
        assert_eq!(got.len(), 2);
        assert_eq!(got[0], probes_a.iter().map(|g| inspect(&a, 64, 48, g).expect("a")).collect::<Vec<_>>());
        assert_eq!(got[1], vec![inspect(&b, 64, 48, &probes_b[0]).expect("b")]);
        assert!(got[1][0].gpu.rim.is_some() && got[0][0].gpu.rim.is_none());
    }
    // One view left: the second's rays are dropped.
    assert_eq!(inspector.inspect(&[(&b, &probes_b)], 64, 48).expect("inspect").len(), 1);
}
