//! The lecture's figures as complete params files, shipped in `assets/presets/` and built
//! into the binary so `--preset NAME` works from any folder.

use crate::error::ParamsError;
use crate::scene::Params;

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
    ("attenuation-klq", include_str!("../assets/presets/attenuation-klq.ron")),
    ("spheres-rim", include_str!("../assets/presets/spheres-rim.ron")),
];

/// Every preset name, in lecture order.
pub fn names() -> impl Iterator<Item = &'static str> {
    PRESETS.iter().map(|(name, _)| *name)
}

/// The text of a preset file.
pub fn source(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|(n, _)| *n == name).map(|(_, text)| *text)
}

/// Parses and validates a preset by name.
pub fn load(name: &str) -> Result<Params, ParamsError> {
    let Some(text) = source(name) else {
        return Err(ParamsError::UnknownPreset {
            name: name.to_owned(),
            available: names().collect::<Vec<_>>().join(", "),
        });
    };
    Params::from_ron(text)
        .map_err(|e| ParamsError::InFile { path: format!("assets/presets/{name}.ron").into(), error: Box::new(e) })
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
        assert!(e.contains("unknown preset 'nope'") && e.contains("cel-3"), "{e}");
    }
}
