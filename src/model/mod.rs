//! Models: OBJ, glTF and GLB files read through [`crate::files`], checked, given normals
//! where they have none, and scaled into the unit sphere at the origin. Normalising (rather
//! than moving the camera to fit) keeps every preset's lights, floor height and camera
//! meaningful for any model: a model sits where the unit sphere sits.
//!
//! The result is a [`Mesh`] in the GPU's vertex format; the f64 reference ray-casts the very
//! same (f32) triangles through a BVH (`reference::bvh`).

mod gltf;
mod gltf_tree;
pub mod knot;
mod normals;
mod obj;
mod part;

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use crate::files::{self, FileError, Kind};
use crate::mesh::Mesh;
use crate::scene::Object;

pub use knot::{KNOT_RING_SEGMENTS, KNOT_TUBE_SEGMENTS, torus_knot, torus_knot_obj};
pub use normals::angle_weighted_normals;
pub use part::{MAX_NODE_DEPTH, MAX_NODE_VISITS, MAX_TRIANGLES, MAX_VERTICES, MODEL_FILE_LIMIT, ModelError};

/// The shipped knot, built into the binary like `assets/wood.png`.
pub const TORUS_KNOT_OBJ: &str = include_str!("../../assets/models/torus-knot.obj");
/// Its path in the repository (for messages).
pub const TORUS_KNOT_PATH: &str = "assets/models/torus-knot.obj";

/// The mesh of `object` if it is a model (`None` for the built-in shapes), loaded once per
/// file version (see [`load`]).
pub fn for_object(object: &Object) -> Result<Option<Arc<Mesh>>, ModelError> {
    match object {
        Object::TorusKnot => shipped_knot().map(Some),
        Object::Model(path) => load(path).map(Some),
        _ => Ok(None),
    }
}

/// Which version of a file a loaded model is: its path, modification time and size.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Stamp {
    pub path: PathBuf,
    pub modified: Option<std::time::SystemTime>,
    pub len: u64,
}

impl Stamp {
    /// The stamp of `path` now (a `stat`, no read).
    pub fn of(path: &Path) -> Result<Self, ModelError> {
        let meta = std::fs::metadata(path).map_err(|error| FileError::Read {
            kind: Kind::Model,
            path: path.to_owned(),
            error,
        })?;
        Ok(Self { path: path.to_owned(), modified: meta.modified().ok(), len: meta.len() })
    }
}

/// Models kept in memory: a window switching between two models loads neither again.
const CACHE_ENTRIES: usize = 2;
type Cache = Mutex<Vec<(Stamp, Arc<Mesh>)>>;
static CACHE: Cache = Mutex::new(Vec::new());
static KNOT: std::sync::OnceLock<Arc<Mesh>> = std::sync::OnceLock::new();

/// Loads the model at `path`, or returns the copy loaded before if the file's modification
/// time and size are unchanged (the GPU's mesh cache keys on the same [`Stamp`]).
pub fn load(path: &Path) -> Result<Arc<Mesh>, ModelError> {
    let stamp = Stamp::of(path)?;
    // A poisoned lock only means another load panicked; the list itself stays valid.
    let cached = CACHE.lock().unwrap_or_else(|e| e.into_inner()).iter().find(|(s, _)| *s == stamp).map(|e| e.1.clone());
    if let Some(mesh) = cached {
        return Ok(mesh);
    }
    let bytes = files::read(path, Kind::Model)?;
    let mesh = Arc::new(from_bytes(&bytes, path)?);
    let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
    cache.retain(|(s, _)| s.path != stamp.path);
    cache.insert(0, (stamp, mesh.clone()));
    cache.truncate(CACHE_ENTRIES);
    Ok(mesh)
}

/// The shipped knot, parsed once.
pub fn shipped_knot() -> Result<Arc<Mesh>, ModelError> {
    if let Some(mesh) = KNOT.get() {
        return Ok(mesh.clone());
    }
    let mesh = Arc::new(obj::parse(TORUS_KNOT_OBJ.as_bytes(), Path::new(TORUS_KNOT_PATH))?);
    Ok(KNOT.get_or_init(|| mesh).clone())
}

/// Whether `path` names a model file by its extension (what a dropped file is taken for).
pub fn is_model_path(path: &Path) -> bool {
    format_of(path).is_some()
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Obj,
    Gltf,
}

fn format_of(path: &Path) -> Option<Format> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "obj" => Some(Format::Obj),
        "gltf" | "glb" => Some(Format::Gltf),
        _ => None,
    }
}

/// Parses a model file's bytes; `path` gives the format (its extension), names the file in
/// errors and is where a glTF's external buffers are looked up.
pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Mesh, ModelError> {
    match format_of(path) {
        Some(Format::Obj) => obj::parse(bytes, path),
        Some(Format::Gltf) => gltf::parse(bytes, path),
        None => Err(ModelError::Format { path: path.to_owned() }),
    }
}

#[cfg(test)]
mod tests;
