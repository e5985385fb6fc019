//! What every loader builds and what it may not exceed: the limits, the errors, one mesh
//! of a file (`Part`) and the merged mesh they are checked and assembled into.

use std::path::{Path, PathBuf};

use super::normals::angle_weighted_normals;
use crate::files::{self, FileError};
use crate::mesh::{Mesh, Vertex};

/// Largest model file read (OBJ, glTF, GLB, and each external `.bin` buffer).
pub const MODEL_FILE_LIMIT: u64 = files::MODEL_LIMIT;
/// Most triangles a model may have: 2 M, so a model's memory is bounded (with
/// [`MAX_VERTICES`], 192 MB of vertices in the GPU's vertex format).
pub const MAX_TRIANGLES: usize = 2_000_000;
/// Most vertices a model may have: three per triangle of [`MAX_TRIANGLES`] (a glTF mesh may
/// list vertices no triangle uses; they cost memory all the same).
pub const MAX_VERTICES: usize = 3 * MAX_TRIANGLES;
/// Most node visits while walking a glTF node tree, each instance counted: a node listed as
/// a child twice is walked twice, so a small file can name 2⁴⁰ of them. Half the triangle
/// limit: a model reaching it would have less than two triangles per node instance, which
/// real scenes (tens of thousands of nodes at most) are far from. The walk stops here
/// before any vertex is read (0.1–0.2 s in a debug build).
pub const MAX_NODE_VISITS: usize = 1_000_000;
/// Deepest glTF node nesting walked: real scenes nest a few dozen deep (skeletons
/// included); the bound keeps the recursion's stack small.
pub const MAX_NODE_DEPTH: usize = 64;

/// A model that cannot be used: each names the file and what is allowed.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error("model {path}: unknown format; models are .obj, .gltf or .glb files", path = .path.display())]
    Format { path: PathBuf },
    #[error("model {path} is not a readable {format} file: {reason}", path = .path.display())]
    Parse { path: PathBuf, format: &'static str, reason: String },
    #[error("model {path} has no triangles; a model needs at least one", path = .path.display())]
    NoTriangles { path: PathBuf },
    #[error(
        "model {path} has {count} triangles; a model has at most {max}", path = .path.display(), max = MAX_TRIANGLES
    )]
    TooManyTriangles { path: PathBuf, count: usize },
    #[error(
        "model {path} has {count} vertices; a model has at most {max}", path = .path.display(), max = MAX_VERTICES
    )]
    TooManyVertices { path: PathBuf, count: usize },
    /// The node tree's walk stopped at a limit, before reading any vertex.
    #[error(
        "model {path}: its node tree instances more than {limit} {what} (limit {limit}), counting a node \
         once for each time it is listed as a child",
        path = .path.display()
    )]
    TooManyInstances { path: PathBuf, what: &'static str, limit: usize },
    #[error(
        "model {path}: its node tree nests deeper than {max}; nodes nest at most {max} deep",
        path = .path.display(), max = MAX_NODE_DEPTH
    )]
    TooDeep { path: PathBuf },
    #[error(
        "model {path}: node {node} is its own descendant (a cycle); a node tree has none", path = .path.display()
    )]
    NodeCycle { path: PathBuf, node: usize },
    #[error(
        "model {path}: accessor {accessor} has {count} elements, which need {needed} bytes of buffer view \
         {view}, but the view has {available}; an accessor's elements lie inside its buffer view",
        path = .path.display()
    )]
    AccessorPastView { path: PathBuf, accessor: usize, count: usize, view: usize, needed: u64, available: usize },
    #[error(
        "model {path}: buffer view {view} ends at byte {end}, past the {available} bytes of buffer {buffer}; \
         a buffer view lies inside its buffer",
        path = .path.display()
    )]
    ViewPastBuffer { path: PathBuf, view: usize, end: u64, buffer: usize, available: usize },
    #[error("model {path}: accessor {accessor} {reason}", path = .path.display())]
    BadAccessor { path: PathBuf, accessor: usize, reason: String },
    #[error("model {path}: {what} {index} is not a finite number", path = .path.display())]
    NotFinite { path: PathBuf, what: &'static str, index: usize },
    #[error(
        "model {path}: index {index} points past the {count} vertices of its mesh", path = .path.display()
    )]
    IndexOutOfRange { path: PathBuf, index: u64, count: usize },
    #[error("model {path}: all its vertices are at one point; a model needs an extent", path = .path.display())]
    Degenerate { path: PathBuf },
}

/// One mesh of a file before it is merged: normals and UVs empty where the file has none.
#[derive(Debug, Default)]
pub(super) struct Part {
    pub(super) positions: Vec<[f32; 3]>,
    pub(super) normals: Vec<[f32; 3]>,
    pub(super) uvs: Vec<[f32; 2]>,
    pub(super) indices: Vec<u32>,
}

/// Checks the parts, gives normals to those without, merges them and scales the result into
/// the unit sphere.
pub(super) fn assemble(parts: Vec<Part>, path: &Path) -> Result<Mesh, ModelError> {
    let count: usize = parts.iter().map(|p| p.indices.len() / 3).sum();
    if count == 0 {
        return Err(ModelError::NoTriangles { path: path.to_owned() });
    }
    if count > MAX_TRIANGLES {
        return Err(ModelError::TooManyTriangles { path: path.to_owned(), count });
    }
    let vertices: usize = parts.iter().map(|p| p.positions.len()).sum();
    if vertices > MAX_VERTICES {
        return Err(ModelError::TooManyVertices { path: path.to_owned(), count: vertices });
    }
    let mut builder = Builder::with_capacity(path, vertices, 3 * count);
    for part in parts {
        builder.add(part)?;
    }
    builder.finish()
}

/// The merged mesh being built, one part at a time: each part is checked, given normals
/// if it has none and appended, so no part outlives its turn (a glTF's instances are
/// read one by one, not all kept).
pub(super) struct Builder<'a> {
    path: &'a Path,
    mesh: Mesh,
}

impl<'a> Builder<'a> {
    /// Room for `vertices` and `indices`, the totals counted before reading (the vector
    /// then never grows past what was counted and checked against the limits).
    pub(super) fn with_capacity(path: &'a Path, vertices: usize, indices: usize) -> Self {
        let mesh = Mesh { vertices: Vec::with_capacity(vertices), indices: Vec::with_capacity(indices) };
        Self { path, mesh }
    }

    pub(super) fn add(&mut self, part: Part) -> Result<(), ModelError> {
        check(&part, self.path)?;
        let normals = if part.normals.len() == part.positions.len() {
            part.normals
        } else {
            angle_weighted_normals(&part.positions, &part.indices)
        };
        let mesh = &mut self.mesh;
        let first = mesh.vertices.len() as u32;
        for (i, (position, normal)) in part.positions.iter().zip(&normals).enumerate() {
            let uv = part.uvs.get(i).copied().unwrap_or([0.0; 2]);
            mesh.vertices.push(Vertex { position: *position, normal: *normal, uv });
        }
        // Only whole triangles: a trailing partial one (a malformed index list) is dropped.
        let whole = part.indices.len() / 3 * 3;
        mesh.indices.extend(part.indices[..whole].iter().map(|i| first + i));
        Ok(())
    }

    /// Scales the merged mesh into the unit sphere.
    pub(super) fn finish(mut self) -> Result<Mesh, ModelError> {
        normalise(&mut self.mesh, self.path)?;
        Ok(self.mesh)
    }
}

/// Finite positions, normals and UVs; every index within the part.
fn check(part: &Part, path: &Path) -> Result<(), ModelError> {
    let bad = |what, index| ModelError::NotFinite { path: path.to_owned(), what, index };
    if let Some(i) = part.positions.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(bad("vertex position", i));
    }
    if let Some(i) = part.normals.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(bad("vertex normal", i));
    }
    if let Some(i) = part.uvs.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(bad("texture coordinate", i));
    }
    let count = part.positions.len();
    if let Some(&index) = part.indices.iter().find(|&&i| i as usize >= count) {
        return Err(ModelError::IndexOutOfRange { path: path.to_owned(), index: u64::from(index), count });
    }
    Ok(())
}

/// Moves the bounds' centre to the origin and scales the farthest vertex onto the unit
/// sphere (uniform scale: the normals stay as they are).
fn normalise(mesh: &mut Mesh, path: &Path) -> Result<(), ModelError> {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for v in &mesh.vertices {
        for k in 0..3 {
            lo[k] = lo[k].min(f64::from(v.position[k]));
            hi[k] = hi[k].max(f64::from(v.position[k]));
        }
    }
    let centre: [f64; 3] = std::array::from_fn(|k| 0.5 * (lo[k] + hi[k]));
    let distance = |p: [f32; 3]| (0..3).map(|k| (f64::from(p[k]) - centre[k]).powi(2)).sum::<f64>().sqrt();
    let radius = mesh.vertices.iter().map(|v| distance(v.position)).fold(0.0, f64::max);
    if !(radius > 0.0 && radius.is_finite()) {
        return Err(ModelError::Degenerate { path: path.to_owned() });
    }
    for v in &mut mesh.vertices {
        v.position = std::array::from_fn(|k| ((f64::from(v.position[k]) - centre[k]) / radius) as f32);
    }
    Ok(())
}
