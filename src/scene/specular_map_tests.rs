//! The specular-map slot in params files: absent in every older file, strict when present.

use super::*;

/// A params file written before the slot existed (the shipped preset's text, which has no
/// `specular_map`) loads with no map; one that names it gets it.
#[test]
fn params_without_the_specular_map_load_unchanged() {
    let old = crate::presets::source("srgb-texture-on").unwrap_or_default();
    assert!(!old.contains("specular_map"));
    let p = Params::from_ron(old).expect("old file");
    assert_eq!(p.specular_map, SpecularMap::default());
    assert_eq!(p.specular_map.source, None);
    let new =
        old.replacen("texture: (", "specular_map: (source: Some(WoodSpecular), format: Srgb),\n    texture: (", 1);
    let q = Params::from_ron(&new).expect("with a map");
    assert_eq!(q.specular_map, SpecularMap { source: Some(TextureSource::WoodSpecular), format: TextureFormat::Srgb });
    assert_eq!(Params { specular_map: SpecularMap::default(), ..q.clone() }, p);
    // A field only partly given keeps the rest's defaults; a misspelt field is refused.
    let partial = old.replacen("texture: (", "specular_map: (source: Some(WoodSpecular)),\n    texture: (", 1);
    let map = Params::from_ron(&partial).expect("partial").specular_map;
    assert_eq!((map.source, map.format), (Some(TextureSource::WoodSpecular), TextureFormat::Unorm));
    let typo = old.replacen("texture: (", "specular_map: (formats: Srgb),\n    texture: (", 1);
    assert!(Params::from_ron(&typo).is_err());
}

/// A relative map path is resolved against the params file's folder, and a missing one is
/// reported as the diffuse texture's is.
#[test]
fn a_specular_map_file_is_resolved_and_checked() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("scene.ron");
    let mut p = Params::default();
    p.specular_map.source = Some(TextureSource::File("missing.png".into()));
    let e = p.clone().resolve_paths(&file).expect_err("missing");
    assert!(matches!(e, ParamsError::MissingTexture { .. }), "{e}");
    std::fs::write(dir.path().join("missing.png"), crate::texture::WOOD_SPECULAR_PNG).expect("write");
    p.resolve_paths(&file).expect("present");
    assert_eq!(p.specular_map.source, Some(TextureSource::File(dir.path().join("missing.png"))));
}
