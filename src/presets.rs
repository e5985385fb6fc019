//! The lecture's figures as complete params files, shipped in `assets/presets/` and built
//! into the binary so `--preset NAME` works from any folder.

use serde::Deserialize;

use crate::figure::FigureError;

use crate::figure::{Comparison, DifferenceSpace, Layout};
use crate::scene::ParamsError;
use crate::scene::{Params, Patch};

/// Preset names (stable: used from the command line) and their files, in lecture order.
pub const PRESETS: &[(&str, &str)] = &[
    ("default", include_str!("../assets/presets/default.ron")),
    ("phong-cutoff", include_str!("../assets/presets/phong-cutoff.ron")),
    ("phong-8", include_str!("../assets/presets/phong-8.ron")),
    ("blinn-32", include_str!("../assets/presets/blinn-32.ron")),
    ("rim", include_str!("../assets/presets/rim.ron")),
    ("cel-3", include_str!("../assets/presets/cel-3.ron")),
    ("cel-5", include_str!("../assets/presets/cel-5.ron")),
    ("cel-20", include_str!("../assets/presets/cel-20.ron")),
    ("gamma-off-linear", include_str!("../assets/presets/gamma-off-linear.ron")),
    ("gamma-off-quadratic", include_str!("../assets/presets/gamma-off-quadratic.ron")),
    ("gamma-on-linear", include_str!("../assets/presets/gamma-on-linear.ron")),
    ("gamma-on-quadratic", include_str!("../assets/presets/gamma-on-quadratic.ron")),
    ("srgb-texture-off", include_str!("../assets/presets/srgb-texture-off.ron")),
    ("srgb-texture-on", include_str!("../assets/presets/srgb-texture-on.ron")),
    ("srgb-specular-map-linear", include_str!("../assets/presets/srgb-specular-map-linear.ron")),
    ("srgb-specular-map-srgb", include_str!("../assets/presets/srgb-specular-map-srgb.ron")),
    ("attenuation-klq", include_str!("../assets/presets/attenuation-klq.ron")),
    ("spheres-rim", include_str!("../assets/presets/spheres-rim.ron")),
    ("rim-model", include_str!("../assets/presets/rim-model.ron")),
    ("cel-model", include_str!("../assets/presets/cel-model.ron")),
];

/// The lecture's multi-image figures: views named as presets, each with an optional patch
/// of named fields set on top (`scene::patch`).
pub const COMPARE_PRESETS: &[(&str, &str)] = &[
    ("compare-phong-blinn", include_str!("../assets/presets/compare-phong-blinn.ron")),
    ("compare-phong-cutoff", include_str!("../assets/presets/compare-phong-cutoff.ron")),
    ("compare-rim", include_str!("../assets/presets/compare-rim.ron")),
    ("compare-cel", include_str!("../assets/presets/compare-cel.ron")),
    ("compare-gamma-attenuation", include_str!("../assets/presets/compare-gamma-attenuation.ron")),
    ("compare-srgb-texture", include_str!("../assets/presets/compare-srgb-texture.ron")),
    ("compare-specular-map", include_str!("../assets/presets/compare-specular-map.ron")),
    ("compare-rim-model", include_str!("../assets/presets/compare-rim-model.ron")),
    ("compare-cel-model", include_str!("../assets/presets/compare-cel-model.ron")),
];

/// The single-view preset names, in lecture order (what the window's preset menu lists).
pub fn names() -> impl Iterator<Item = &'static str> {
    PRESETS.iter().map(|(name, _)| *name)
}

/// The compare preset names, in lecture order.
pub fn compare_names() -> impl Iterator<Item = &'static str> {
    COMPARE_PRESETS.iter().map(|(name, _)| *name)
}

/// Every preset name: the single ones, then the compare ones (`shadelab presets`).
pub fn all_names() -> impl Iterator<Item = &'static str> {
    names().chain(compare_names())
}

/// The text of a preset file, single or compare.
pub fn source(name: &str) -> Option<&'static str> {
    PRESETS.iter().chain(COMPARE_PRESETS).find(|(n, _)| *n == name).map(|(_, text)| *text)
}

fn unknown(name: &str) -> ParamsError {
    ParamsError::UnknownPreset { name: name.to_owned(), available: all_names().collect::<Vec<_>>().join(", ") }
}

fn in_file(name: &str, e: ParamsError) -> ParamsError {
    ParamsError::InFile { path: format!("assets/presets/{name}.ron").into(), error: Box::new(e) }
}

/// Parses and validates a single preset by name; a compare preset is an error saying how to
/// render it.
pub fn load(name: &str) -> Result<Params, ParamsError> {
    if compare_names().any(|n| n == name) {
        return Err(ParamsError::ComparePreset { name: name.to_owned() });
    }
    let Some(text) = PRESETS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t) else { return Err(unknown(name)) };
    Params::from_ron(text).map_err(|e| in_file(name, e))
}

/// A preset of either kind.
#[derive(Debug, Clone, PartialEq)]
pub enum Preset {
    Single(Box<Params>),
    Compare(Comparison),
}

/// A compare preset's file: the views as presets with patches, and the figure's settings.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CompareFile {
    layout: Layout,
    views: Vec<ViewFile>,
    #[serde(default)]
    divider: Option<f64>,
    #[serde(default)]
    difference: DifferenceSpace,
    #[serde(default)]
    labels: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ViewFile {
    preset: String,
    #[serde(default)]
    patch: Patch,
}

/// Loads a preset of either kind by name, validated (a compare preset's views and layout too).
pub fn load_any(name: &str) -> Result<Preset, FigureError> {
    if names().any(|n| n == name) {
        return Ok(Preset::Single(Box::new(load(name)?)));
    }
    let text = COMPARE_PRESETS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t).ok_or_else(|| unknown(name))?;
    let file: CompareFile = ron::from_str(text).map_err(|e| in_file(name, ParamsError::Parse(e.to_string())))?;
    let views = file
        .views
        .iter()
        .map(|v| crate::scene::patch(&load(&v.preset)?, &v.patch).map_err(|e| in_file(name, e)))
        .collect::<Result<Vec<_>, _>>()?;
    let comparison = Comparison {
        views,
        layout: file.layout,
        divider: file.divider.unwrap_or(0.5),
        difference: file.difference,
        labels: file.labels,
        full_scale: None,
        heat_map: Default::default(),
    };
    comparison.validate()?;
    Ok(Preset::Compare(comparison))
}

/// The first comment line of a preset: which lecture figure it reproduces.
pub fn description(name: &str) -> &'static str {
    source(name).and_then(|t| t.lines().next()).and_then(|l| l.strip_prefix("// ")).unwrap_or("")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_loads_and_is_complete() {
        let fields = [
            "specular:",
            "ambient:",
            "diffuse:",
            "rim:",
            "cel:",
            "output:",
            "texture:",
            "attenuation:",
            "lights:",
            "base_color:",
            "scene:",
            "camera:",
            "quality:",
        ];
        for name in names() {
            let p = load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
            let text = source(name).unwrap_or_default();
            for f in fields {
                assert!(text.contains(f), "{name} lacks {f}");
            }
            // Round trip: what we write reads back identically.
            assert_eq!(Params::from_ron(&p.to_ron()).ok(), Some(p), "{name}");
        }
        assert_eq!(load("default").ok(), Some(Params::default()));
    }

    #[test]
    fn unknown_preset_names_the_choices() {
        let e = load("nope").err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("unknown preset 'nope'") && e.contains("cel-3") && e.contains("compare-rim"), "{e}");
        let e = load("compare-rim").err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("shadelab render --preset compare-rim"), "{e}");
    }

    #[test]
    fn compare_presets_load_as_the_lecture_figures() {
        let views = |name: &str| match load_any(name) {
            Ok(Preset::Compare(c)) => (c.layout, c.views),
            other => panic!("{name}: {other:?}"),
        };
        let load = |n: &str| load(n).unwrap();
        assert_eq!(views("compare-phong-blinn"), (Layout::SideBySide, vec![load("phong-8"), load("blinn-32")]));
        assert_eq!(
            views("compare-gamma-attenuation"),
            (
                Layout::Grid,
                ["gamma-off-linear", "gamma-off-quadratic", "gamma-on-linear", "gamma-on-quadratic"].map(load).to_vec()
            )
        );
        assert_eq!(views("compare-cel"), (Layout::SideBySide, ["cel-3", "cel-5", "cel-20"].map(load).to_vec()));
        assert_eq!(
            views("compare-srgb-texture"),
            (Layout::SideBySide, vec![load("srgb-texture-off"), load("srgb-texture-on")])
        );
        assert_eq!(
            views("compare-specular-map"),
            (Layout::SideBySide, vec![load("srgb-specular-map-linear"), load("srgb-specular-map-srgb")])
        );
        let (linear, srgb) = (load("srgb-specular-map-linear"), load("srgb-specular-map-srgb"));
        assert_eq!(linear.specular_map.format, crate::scene::TextureFormat::Unorm);
        assert_eq!(
            Params { specular_map: linear.specular_map.clone(), ..srgb.clone() },
            linear,
            "only the format differs"
        );
        let rim_off = Params { rim: crate::scene::Rim { enabled: false, ..load("rim").rim }, ..load("rim") };
        assert_eq!(views("compare-rim"), (Layout::SideBySide, vec![rim_off, load("rim")]));
        let knot_rim_off =
            Params { rim: crate::scene::Rim { enabled: false, ..load("rim-model").rim }, ..load("rim-model") };
        assert_eq!(views("compare-rim-model"), (Layout::SideBySide, vec![knot_rim_off, load("rim-model")]));
        let five = Params { cel: crate::scene::Cel { bands: 5, ..load("cel-model").cel }, ..load("cel-model") };
        assert_eq!(views("compare-cel-model"), (Layout::SideBySide, vec![load("cel-model"), five]));
        for name in ["rim-model", "cel-model"] {
            assert_eq!(load(name).scene.object, crate::scene::Object::TorusKnot, "{name}");
        }
        let cutoff = load("phong-cutoff");
        let blinn = Params {
            specular: crate::scene::Specular {
                model: crate::scene::SpecularModel::BlinnPhong,
                ..cutoff.specular.clone()
            },
            ..cutoff.clone()
        };
        assert_eq!(blinn.specular.blinn_exponent, 1.0);
        assert_eq!(views("compare-phong-cutoff"), (Layout::SideBySide, vec![cutoff, blinn]));
        for name in all_names() {
            assert!(!description(name).is_empty(), "{name}");
            assert!(load_any(name).is_ok(), "{name}");
        }
    }
}
