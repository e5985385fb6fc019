//! What the scene shows: a built-in shape or a model (`src/model/`).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::error::ParamsError;

/// Not `Copy` since a model carries its path; in a params file `object: Model("knot.obj")`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Object {
    /// Unit sphere at the origin.
    #[default]
    Sphere,
    /// LearnOpenGL's floor: a quad at y = −0.5, ±10 in x and z.
    Floor,
    /// A row of three spheres of radius 0.5, for rim and cel shading.
    Spheres,
    /// The shipped (2,3) torus knot, `assets/models/torus-knot.obj`, built into the binary
    /// (so the presets work from any folder) and loaded through the same OBJ loader.
    TorusKnot,
    /// An OBJ, glTF or GLB file, scaled into the unit sphere (`model::load`).
    Model(PathBuf),
}

impl Object {
    /// Makes a relative model path relative to the folder of `file` (the params file or PNG
    /// it came from), as texture paths are, and checks that the model can be opened.
    pub fn resolve_path(&mut self, file: &Path) -> Result<(), ParamsError> {
        let Object::Model(model) = self else { return Ok(()) };
        if model.is_relative() {
            let folder = file.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
            *model = folder.join(&*model);
        }
        crate::files::check_readable(model, crate::files::Kind::Model)
            .map_err(|error| ParamsError::MissingModel { path: file.to_owned(), error })
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::Params;

    #[test]
    fn a_relative_model_path_is_relative_to_the_params_file() {
        let dir = tempfile::tempdir().unwrap();
        let mut p = Params::default();
        p.scene.object = Object::Model("knot.obj".into());
        let file = dir.path().join("scene.ron");
        std::fs::write(&file, p.to_ron()).unwrap();
        // Missing: the message names the params file and the model.
        let e = Params::load(&file).unwrap_err().to_string();
        assert!(e.contains("scene.ron use a model that cannot be loaded") && e.contains("knot.obj"), "{e}");
        std::fs::write(dir.path().join("knot.obj"), crate::model::TORUS_KNOT_OBJ).unwrap();
        let loaded = Params::load(&file).unwrap();
        assert_eq!(loaded.scene.object, Object::Model(dir.path().join("knot.obj")));
        assert!(p.to_ron().contains("object: Model(\"knot.obj\")"), "{}", p.to_ron());
    }
}
