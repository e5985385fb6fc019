//! The formulas of the lecture as text, with the current values filled in: the control
//! panels show each beside its controls, presentation mode shows them all.

use crate::Params;
use crate::scene::{AttenuationMode, Decode, Encode, SpecularModel, TargetFormat, TextureFormat};

pub use crate::plot::attenuation_name;

fn rgb(c: [f64; 3]) -> String {
    format!("({:.2}, {:.2}, {:.2})", c[0], c[1], c[2])
}

pub fn specular_formula(p: &Params) -> String {
    let s = &p.specular;
    match s.model {
        SpecularModel::Off => "spec = 0 (specular off)".into(),
        SpecularModel::Phong => {
            format!("spec = {:.2} · pow(max(v·reflect(−l, n), 0), {:.1})", s.strength, s.phong_exponent)
        }
        SpecularModel::BlinnPhong => {
            format!("spec = {:.2} · pow(max(n·h, 0), {:.1}),  h = (l + v)/‖l + v‖", s.strength, s.blinn_exponent)
        }
    }
}

pub fn lighting_formula(p: &Params) -> String {
    let diffuse = if p.diffuse { " + max(n·l, 0)·I_d" } else { "" };
    let tint = if p.specular.tinted { "·base" } else { "" };
    format!("L = Σ att · C_light · (({:.2}·I_a{diffuse}) · base + spec·I_s{tint})", p.ambient)
}

pub fn rim_formula(p: &Params) -> String {
    let r = &p.rim;
    format!("L_rim = {:.1} · {} · clamp(1 − n·v, 0, 1)^{:.1}", r.strength, rgb(r.color), r.power)
}

pub fn cel_formula(p: &Params) -> String {
    let c = &p.cel;
    format!("L_cel = {} · ceil({} · max(n·v, 0)) / {}", rgb(c.color), c.bands, c.bands)
}

pub fn gamma_formula(p: &Params) -> String {
    let o = &p.output;
    let shader = match o.encode {
        Encode::None => "out = c".to_owned(),
        Encode::Pow => format!("out = pow(c, 1/{:.2})", o.gamma),
        Encode::Srgb => "out = sRGB(c)  (exact IEC 61966-2-1 curve)".to_owned(),
    };
    match o.target {
        TargetFormat::Unorm => format!("{shader} -> Unorm target"),
        TargetFormat::Srgb => format!("{shader} -> sRGB target (encodes again in hardware)"),
    }
}

pub fn texture_formula(p: &Params) -> String {
    let t = &p.texture;
    if t.source.is_none() {
        return format!("base = {} (no texture)", rgb(p.base_color));
    }
    let fetch = match t.format {
        TextureFormat::Unorm => "texture(uv)",
        TextureFormat::Srgb => "srgb_to_linear(texture(uv))",
    };
    match t.decode {
        Decode::None => format!("base = {fetch}"),
        Decode::Pow => format!("base = pow({fetch}, {:.2})", t.gamma),
    }
}

pub fn attenuation_formula(p: &Params) -> String {
    let a = &p.attenuation;
    match a.mode {
        AttenuationMode::None => "att = 1".into(),
        AttenuationMode::Linear => "att = 1 / d".into(),
        AttenuationMode::Quadratic => "att = 1 / d²".into(),
        AttenuationMode::ConstantLinearQuadratic => {
            format!("att = 1 / ({:.2} + {:.4}·d + {:.6}·d²)", a.kc, a.kl, a.kq)
        }
    }
}

/// The formulas in force, for the presentation overlay.
pub fn formula_summary(p: &Params) -> Vec<String> {
    let mut lines = Vec::new();
    if p.cel.enabled {
        lines.push(cel_formula(p));
    } else {
        lines.push(specular_formula(p));
        if p.attenuation.mode != AttenuationMode::None {
            lines.push(attenuation_formula(p));
        }
    }
    if p.rim.enabled {
        lines.push(rim_formula(p));
    }
    if p.texture.source.is_some() {
        lines.push(texture_formula(p));
    }
    lines.push(gamma_formula(p));
    lines
}
