//! A glTF's node tree, walked twice: first to count what it instances (node visits,
//! triangles, vertices, every instance counted) and to check each accessor that will be
//! read, stopping at the first limit passed; only then again to read the vertices
//! (`gltf.rs`). A node listed twice as a child is walked twice, so a file of a few KB can
//! name 2⁴⁰ instances: the count stops at [`MAX_NODE_VISITS`], allocating nothing per
//! visit, before any vertex is read.

use std::path::Path;

use glam::Mat4;
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::{Mode, Semantic};

use super::part::{MAX_NODE_DEPTH, MAX_NODE_VISITS, MAX_TRIANGLES, MAX_VERTICES, ModelError};

/// What a node tree instances, every instance counted.
#[derive(Debug, Default, Clone, Copy)]
pub(super) struct Tally {
    pub visits: usize,
    pub triangles: usize,
    pub vertices: usize,
}

/// Walks the trees under `roots` depth first, calling `f` with each node and its world
/// transform (the identity unless `transforms`: counting needs none, and skipping them
/// halves the walk's time). Refuses a cycle and nesting deeper than [`MAX_NODE_DEPTH`]
/// (gltf's validation checks neither).
pub(super) fn walk<'a>(
    roots: impl Iterator<Item = gltf::Node<'a>>,
    transforms: bool,
    path: &Path,
    f: &mut dyn FnMut(&gltf::Node<'a>, Mat4) -> Result<(), ModelError>,
) -> Result<(), ModelError> {
    let mut walk = Walk { ancestors: Vec::new(), transforms, path, f };
    for node in roots {
        walk.visit(&node, Mat4::IDENTITY)?;
    }
    Ok(())
}

struct Walk<'a, 'f> {
    /// The nodes from the root to the one visited (at most [`MAX_NODE_DEPTH`] + 1).
    ancestors: Vec<usize>,
    transforms: bool,
    path: &'f Path,
    f: &'f mut dyn FnMut(&gltf::Node<'a>, Mat4) -> Result<(), ModelError>,
}

impl<'a> Walk<'a, '_> {
    fn visit(&mut self, node: &gltf::Node<'a>, parent: Mat4) -> Result<(), ModelError> {
        if self.ancestors.contains(&node.index()) {
            return Err(ModelError::NodeCycle { path: self.path.to_owned(), node: node.index() });
        }
        if self.ancestors.len() > MAX_NODE_DEPTH {
            return Err(ModelError::TooDeep { path: self.path.to_owned() });
        }
        let world =
            if self.transforms { parent * Mat4::from_cols_array_2d(&node.transform().matrix()) } else { parent };
        (self.f)(node, world)?;
        self.ancestors.push(node.index());
        for child in node.children() {
            self.visit(&child, world)?;
        }
        self.ancestors.pop();
        Ok(())
    }
}

/// Counts the trees under `roots`, stopping at the first of [`MAX_NODE_VISITS`],
/// [`MAX_TRIANGLES`] and [`MAX_VERTICES`] passed; every mesh met is checked once.
pub(super) fn count<'a>(
    gltf: &'a gltf::Document,
    roots: impl Iterator<Item = gltf::Node<'a>>,
    path: &Path,
) -> Result<Tally, ModelError> {
    let too_many = |what, limit| ModelError::TooManyInstances { path: path.to_owned(), what, limit };
    let mut sizes: Vec<Option<(usize, usize)>> = vec![None; gltf.meshes().len()];
    let mut tally = Tally::default();
    walk(roots, false, path, &mut |node, _| {
        tally.visits += 1;
        if tally.visits > MAX_NODE_VISITS {
            return Err(too_many("nodes", MAX_NODE_VISITS));
        }
        let Some(mesh) = node.mesh() else { return Ok(()) };
        let (triangles, vertices) = match sizes.get(mesh.index()).copied().flatten() {
            Some(size) => size,
            None => {
                let size = mesh_size(&mesh, path)?;
                if let Some(slot) = sizes.get_mut(mesh.index()) {
                    *slot = Some(size);
                }
                size
            }
        };
        tally.triangles = tally.triangles.saturating_add(triangles);
        if tally.triangles > MAX_TRIANGLES {
            return Err(too_many("triangles", MAX_TRIANGLES));
        }
        tally.vertices = tally.vertices.saturating_add(vertices);
        if tally.vertices > MAX_VERTICES {
            return Err(too_many("vertices", MAX_VERTICES));
        }
        Ok(())
    })?;
    Ok(tally)
}

const VEC3_F32: &[(DataType, Dimensions)] = &[(DataType::F32, Dimensions::Vec3)];
const UV: &[(DataType, Dimensions)] =
    &[(DataType::F32, Dimensions::Vec2), (DataType::U8, Dimensions::Vec2), (DataType::U16, Dimensions::Vec2)];
const INDEX: &[(DataType, Dimensions)] =
    &[(DataType::U8, Dimensions::Scalar), (DataType::U16, Dimensions::Scalar), (DataType::U32, Dimensions::Scalar)];

/// The triangles and vertices of `mesh`'s triangle primitives, as `gltf.rs` reads them,
/// after checking each accessor read (its element type, and that it lies inside its
/// buffer view, which lies inside its buffer: gltf's reader would otherwise read nothing,
/// or panic on a count of 0 or a stride shorter than an element).
pub(super) fn mesh_size(mesh: &gltf::Mesh<'_>, path: &Path) -> Result<(usize, usize), ModelError> {
    let (mut triangles, mut vertices) = (0usize, 0usize);
    for primitive in mesh.primitives().filter(|p| p.mode() == Mode::Triangles) {
        let Some(positions) = primitive.get(&Semantic::Positions) else { continue };
        check(&positions, "POSITION", VEC3_F32, "VEC3 of FLOAT", path)?;
        if let Some(normals) = primitive.get(&Semantic::Normals) {
            check(&normals, "NORMAL", VEC3_F32, "VEC3 of FLOAT", path)?;
        }
        if let Some(uvs) = primitive.get(&Semantic::TexCoords(0)) {
            check(&uvs, "TEXCOORD_0", UV, "VEC2 of FLOAT, UNSIGNED_BYTE or UNSIGNED_SHORT", path)?;
        }
        let indices = match primitive.indices() {
            Some(a) => {
                check(&a, "indices", INDEX, "SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT", path)?;
                readable(&a).then(|| a.count())
            }
            None => None,
        };
        // Without data (no view, not sparse) the reader yields nothing: no part.
        if !readable(&positions) {
            continue;
        }
        triangles = triangles.saturating_add(indices.unwrap_or(positions.count()) / 3);
        vertices = vertices.saturating_add(positions.count());
    }
    Ok((triangles, vertices))
}

/// Whether gltf's reader reads the accessor (else it yields `None`).
fn readable(a: &gltf::Accessor<'_>) -> bool {
    a.view().is_some() || a.sparse().is_some()
}

fn check(
    a: &gltf::Accessor<'_>,
    what: &str,
    kinds: &[(DataType, Dimensions)],
    expected: &str,
    path: &Path,
) -> Result<(), ModelError> {
    let bad = |reason: String| ModelError::BadAccessor { path: path.to_owned(), accessor: a.index(), reason };
    let kind = (a.data_type(), a.dimensions());
    if !kinds.contains(&kind) {
        return Err(bad(format!("({what}) holds {:?} of {:?}; {what} is {expected}", kind.1, kind.0)));
    }
    if a.count() == 0 {
        return Err(bad(format!("({what}) has count 0; an accessor has at least one element")));
    }
    if let Some(view) = a.view() {
        fits(a.index(), &view, a.offset(), a.count(), a.size(), path)?;
    }
    if let Some(sparse) = a.sparse() {
        let n = sparse.count();
        if n == 0 || n > a.count() {
            let reason = format!("({what}) has {n} sparse values; it has 1 to {} (its count)", a.count());
            return Err(bad(reason));
        }
        let indices = sparse.indices();
        fits(a.index(), &indices.view(), indices.offset(), n, indices.index_type().size(), path)?;
        let values = sparse.values();
        fits(a.index(), &values.view(), values.offset(), n, a.size(), path)?;
    }
    Ok(())
}

/// Whether `count` elements of `size` bytes from `offset` lie inside `view` (with its
/// stride, as gltf's reader steps), and `view` inside its buffer's declared length (the
/// buffer's data is at least that long: `gltf::buffer`).
fn fits(
    accessor: usize,
    view: &gltf::buffer::View<'_>,
    offset: usize,
    count: usize,
    size: usize,
    path: &Path,
) -> Result<(), ModelError> {
    let end = view.offset() as u128 + view.length() as u128;
    let available = view.buffer().length();
    if end > available as u128 {
        let (view, buffer) = (view.index(), view.buffer().index());
        return Err(ModelError::ViewPastBuffer { path: path.to_owned(), view, end: clamp(end), buffer, available });
    }
    let stride = view.stride().unwrap_or(size);
    if stride < size {
        let reason = format!("has {size}-byte elements but buffer view {} a stride of {stride} bytes", view.index());
        return Err(ModelError::BadAccessor { path: path.to_owned(), accessor, reason });
    }
    // u128: a count near 2⁶⁴ times a stride cannot overflow.
    let needed = offset as u128 + stride as u128 * (count as u128 - 1) + size as u128;
    if needed > view.length() as u128 {
        return Err(ModelError::AccessorPastView {
            path: path.to_owned(),
            accessor,
            count,
            view: view.index(),
            needed: clamp(needed),
            available: view.length(),
        });
    }
    Ok(())
}

fn clamp(x: u128) -> u64 {
    u64::try_from(x).unwrap_or(u64::MAX)
}
