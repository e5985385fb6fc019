//! Label chips: "A: Phong 8" | "B: Blinn-Phong 32", made from only what differs between views.

use crate::error::compact;
use crate::scene::{
    AttenuationMode, Decode, Encode, Lighting, Object, Params, SpecularModel, TargetFormat, TextureFormat,
};

use super::{Comparison, LETTERS};

/// One aspect of a view as short text; `None` where it does not apply (the rim's power when
/// the rim is off, the texture's decode without a texture).
type Facet = fn(&Params) -> Option<String>;

/// The aspects a chip may name, in the order they are written.
const FACETS: &[(&str, Facet)] = &[
    ("specular", specular),
    ("specular strength", specular_strength),
    ("gamma", gamma),
    ("texture", texture),
    ("attenuation", attenuation),
    ("cel", cel),
    ("rim", rim),
    ("rim power", rim_power),
    ("ambient", ambient),
    ("diffuse", diffuse),
    ("lights", lights),
    ("object", object),
    ("quality", quality),
];

/// (follower, leader): the follower is not named when it changes exactly where the leader
/// does. The lecture's gamma figures switch the sRGB texture with the output encode, so
/// "gamma on" already says the texture is decoded.
const FOLLOWS: &[(&str, &str)] = &[("texture", "gamma")];

fn specular(p: &Params) -> Option<String> {
    Some(match p.specular.model {
        SpecularModel::Off => "specular off".into(),
        SpecularModel::Phong => format!("Phong {}", compact(p.specular.phong_exponent)),
        SpecularModel::BlinnPhong => format!("Blinn-Phong {}", compact(p.specular.blinn_exponent)),
    })
}

fn specular_strength(p: &Params) -> Option<String> {
    (p.specular.model != SpecularModel::Off).then(|| format!("specular {}", compact(p.specular.strength)))
}

/// The output encode: the lecture's "gamma correction" is `pow(c, 1/2.2)`.
fn gamma(p: &Params) -> Option<String> {
    let o = &p.output;
    let encode = match o.encode {
        Encode::None => None,
        Encode::Pow if (o.gamma - 2.2).abs() < 1e-12 => Some("gamma on".to_owned()),
        Encode::Pow => Some(format!("gamma 1/{}", compact(o.gamma))),
        Encode::Srgb => Some("sRGB encode".to_owned()),
    };
    Some(match (encode, o.target) {
        (None, TargetFormat::Unorm) => "gamma off".into(),
        (None, TargetFormat::Srgb) => "sRGB target".into(),
        (Some(e), TargetFormat::Unorm) => e,
        (Some(e), TargetFormat::Srgb) => format!("{e} + sRGB target"),
    })
}

fn texture(p: &Params) -> Option<String> {
    let t = &p.texture;
    t.source.as_ref()?;
    Some(match (t.format, t.decode) {
        (TextureFormat::Unorm, Decode::None) => "texture linear".into(),
        (TextureFormat::Srgb, Decode::None) => "texture sRGB".into(),
        (TextureFormat::Unorm, Decode::Pow) => format!("texture pow {}", compact(t.gamma)),
        (TextureFormat::Srgb, Decode::Pow) => "texture decoded twice".into(),
    })
}

fn attenuation(p: &Params) -> Option<String> {
    let a = &p.attenuation;
    Some(match a.mode {
        AttenuationMode::None => "no attenuation".into(),
        AttenuationMode::Linear => "1/d".into(),
        AttenuationMode::Quadratic => "1/d²".into(),
        AttenuationMode::ConstantLinearQuadratic => {
            format!("Kc {} Kl {} Kq {}", compact(a.kc), compact(a.kl), compact(a.kq))
        }
    })
}

fn cel(p: &Params) -> Option<String> {
    Some(if p.cel.enabled { format!("cel {}", p.cel.bands) } else { "cel off".into() })
}

fn rim(p: &Params) -> Option<String> {
    Some(if p.rim.enabled { "rim on" } else { "rim off" }.into())
}

fn rim_power(p: &Params) -> Option<String> {
    p.rim.enabled.then(|| format!("rim power {}", compact(p.rim.power)))
}

fn ambient(p: &Params) -> Option<String> {
    Some(format!("ambient {}", compact(p.ambient)))
}

fn diffuse(p: &Params) -> Option<String> {
    Some(if p.diffuse { "diffuse on" } else { "diffuse off" }.into())
}

fn lights(p: &Params) -> Option<String> {
    Some(match p.lights.len() {
        1 => "1 light".into(),
        n => format!("{n} lights"),
    })
}

fn object(p: &Params) -> Option<String> {
    Some(
        match p.scene.object {
            Object::Sphere => "sphere",
            Object::Floor => "floor",
            Object::Spheres => "3 spheres",
            Object::TorusKnot => "torus knot",
            Object::Model(_) => "model",
        }
        .into(),
    )
}

fn quality(p: &Params) -> Option<String> {
    let q = &p.quality;
    let mut parts = vec![format!("MSAA {}", q.msaa)];
    if q.lighting == Lighting::PerVertex {
        parts.push("per vertex".into());
    }
    if q.fast_pow {
        parts.push("fast pow".into());
    }
    Some(parts.join(" "))
}

/// Whether the views' values of a facet tell them apart: at least two different values
/// where it applies (rim power between a rim that is off and one that is on says nothing).
fn differs(values: &[Option<String>]) -> bool {
    let mut some = values.iter().flatten();
    some.next().is_some_and(|first| some.any(|v| v != first))
}

/// Which views share a value, as a key per view: two facets with equal partitions vary
/// together.
fn partition(values: &[Option<String>]) -> Vec<usize> {
    values.iter().map(|v| values.iter().position(|w| w == v).unwrap_or(0)).collect()
}

/// Per view, the facets that differ (without the letter), except those that only follow
/// another (see [`FOLLOWS`]).
pub fn facets(views: &[Params]) -> Vec<Vec<String>> {
    let mut chosen: Vec<(&str, Vec<Option<String>>)> = Vec::new();
    for (name, facet) in FACETS {
        let values: Vec<Option<String>> = views.iter().map(facet).collect();
        let follows = FOLLOWS
            .iter()
            .filter(|(f, _)| f == name)
            .any(|(_, leader)| chosen.iter().any(|(n, c)| n == leader && partition(c) == partition(&values)));
        if differs(&values) && !follows {
            chosen.push((name, values));
        }
    }
    (0..views.len()).map(|i| chosen.iter().filter_map(|(_, values)| values[i].clone()).collect()).collect()
}

/// The chip text of each view: "A: Phong 8", "B: Blinn-Phong 32"; just "A" where nothing
/// that a chip names differs.
pub fn labels(comparison: &Comparison) -> Vec<String> {
    facets(&comparison.views)
        .into_iter()
        .zip(LETTERS)
        .map(|(f, letter)| if f.is_empty() { letter.to_string() } else { format!("{letter}: {}", f.join(" · ")) })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::{self, Preset};

    fn of(name: &str) -> Vec<String> {
        match presets::load_any(name) {
            Ok(Preset::Compare(c)) => labels(&c),
            other => panic!("{name}: {other:?}"),
        }
    }

    #[test]
    fn compare_presets_name_what_differs() {
        assert_eq!(of("compare-phong-blinn"), ["A: Phong 8", "B: Blinn-Phong 32"]);
        assert_eq!(
            of("compare-gamma-attenuation"),
            ["A: gamma off · 1/d", "B: gamma off · 1/d²", "C: gamma on · 1/d", "D: gamma on · 1/d²"]
        );
        assert_eq!(of("compare-cel"), ["A: cel 3", "B: cel 5", "C: cel 20"]);
        assert_eq!(of("compare-srgb-texture"), ["A: texture linear", "B: texture sRGB"]);
        assert_eq!(of("compare-rim"), ["A: rim off", "B: rim on"]);
        assert_eq!(of("compare-phong-cutoff"), ["A: Phong 1", "B: Blinn-Phong 1"]);
    }

    #[test]
    fn identical_views_get_letters_and_other_fields_are_named() {
        let p = Params::default();
        let c = Comparison::new(vec![p.clone(), p.clone()], super::super::Layout::Split);
        assert_eq!(labels(&c), ["A", "B"]);
        let mut q = p.clone();
        q.rim.enabled = true;
        q.rim.power = 4.0;
        let mut r = q.clone();
        r.rim.power = 2.0;
        assert_eq!(facets(&[p.clone(), q.clone()]), [vec!["rim off"], vec!["rim on"]]);
        assert_eq!(facets(&[q, r]), [vec!["rim power 4"], vec!["rim power 2"]]);
        let mut s = p.clone();
        s.quality.msaa = 4;
        s.ambient = 0.2;
        assert_eq!(facets(&[p.clone(), s]), [vec!["ambient 0.1", "MSAA 1"], vec!["ambient 0.2", "MSAA 4"]]);
        // A texture change without the gamma change is named.
        let mut t = presets::load("gamma-off-linear").unwrap();
        let mut u = t.clone();
        u.texture.format = TextureFormat::Srgb;
        assert_eq!(facets(&[t.clone(), u]), [vec!["texture linear"], vec!["texture sRGB"]]);
        t.output.encode = Encode::Pow;
        assert_eq!(facets(&[presets::load("gamma-off-linear").unwrap(), t]), [vec!["gamma off"], vec!["gamma on"]]);
    }
}
