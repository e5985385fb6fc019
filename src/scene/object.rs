//! What the scene shows: a built-in shape or a model (`src/model/`).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::ParamsError;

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
    /// Whether the object is a triangle mesh that the reference ray-casts as triangles.
    pub fn is_model(&self) -> bool {
        matches!(self, Object::TorusKnot | Object::Model(_))
    }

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
