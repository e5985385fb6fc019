//! The lecture's mistakes, named when the params make them: shown in the window's status line
//! and printed by `shadelab render`, so a figure made on purpose is still made knowingly.

use super::params::{Decode, Encode, Params, TargetFormat, TextureFormat, TextureSource};

impl Params {
    /// Conversions applied twice or never.
    pub fn warnings(&self) -> Vec<&'static str> {
        let mut w = Vec::new();
        if self.output.encode != Encode::None && self.output.target == TargetFormat::Srgb {
            w.push("gamma applied twice (shader encode and sRGB target)");
        }
        if self.texture.source.is_some() && !self.cel.enabled {
            let decoded = self.texture.format == TextureFormat::Srgb;
            if decoded && self.texture.decode == Decode::Pow {
                w.push("texture decoded twice (sRGB format and shader pow)");
            }
            let encoded = self.output.encode != Encode::None || self.output.target == TargetFormat::Srgb;
            if encoded
                && !decoded
                && self.texture.decode == Decode::None
                && !matches!(self.texture.source, Some(TextureSource::Solid(_)))
            {
                w.push("sRGB texture never decoded (output is gamma-corrected)");
            }
        }
        // A map is data; a solid one is a test input, not a painted map.
        let map = &self.specular_map;
        if map.format == TextureFormat::Srgb && !matches!(map.source, None | Some(TextureSource::Solid(_))) {
            w.push("specular map stored as sRGB (a map is data: its values are decoded)");
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use crate::presets;

    #[test]
    fn the_lecture_mistakes_are_named() {
        let w = |name: &str| presets::load(name).map(|p| p.warnings()).unwrap_or_default();
        assert_eq!(w("default"), Vec::<&str>::new());
        assert_eq!(w("srgb-texture-on"), Vec::<&str>::new());
        assert_eq!(w("srgb-texture-off"), vec!["sRGB texture never decoded (output is gamma-corrected)"]);
        assert_eq!(w("srgb-specular-map-linear"), Vec::<&str>::new());
        assert_eq!(
            w("srgb-specular-map-srgb"),
            vec!["specular map stored as sRGB (a map is data: its values are decoded)"]
        );
        let mut p = crate::Params::default();
        p.output.target = crate::scene::TargetFormat::Srgb;
        assert_eq!(p.warnings(), vec!["gamma applied twice (shader encode and sRGB target)"]);
    }
}
