//! Wavefront OBJ through `tobj::load_obj_buf`: triangulated, one index per vertex.
//!
//! Materials are ignored on purpose: the lecture's material is the params' (base colour,
//! texture, specular map), so a `mtllib` line opens no file (tobj's loader would open it
//! itself, past the capped reader).

use std::path::Path;

use super::part::{MAX_TRIANGLES, ModelError, Part};
use crate::mesh::Mesh;

pub(super) fn parse(bytes: &[u8], path: &Path) -> Result<Mesh, ModelError> {
    let count = face_triangles(bytes);
    if count > MAX_TRIANGLES {
        return Err(ModelError::TooManyTriangles { path: path.to_owned(), count });
    }
    let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
    let no_materials = |_: &Path| -> tobj::MTLLoadResult { Ok((Vec::new(), Default::default())) };
    let (models, _) = tobj::load_obj_buf(&mut std::io::Cursor::new(bytes), &options, no_materials)
        .map_err(|e| ModelError::Parse { path: path.to_owned(), format: "OBJ", reason: e.to_string() })?;
    let parts = models.into_iter().map(|m| part(m.mesh)).collect();
    super::part::assemble(parts, path)
}

fn part(mesh: tobj::Mesh) -> Part {
    let triples = |v: &[f32]| v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect::<Vec<_>>();
    Part {
        positions: triples(&mesh.positions),
        normals: triples(&mesh.normals),
        // OBJ's v grows upwards, a texture's rows downwards (as in glTF and the GPU).
        uvs: mesh.texcoords.chunks_exact(2).map(|c| [c[0], 1.0 - c[1]]).collect(),
        indices: mesh.indices,
    }
}

/// The triangles the faces make once triangulated (a face of n corners makes n − 2, tobj's
/// fan), counted before tobj builds them: a 64 MiB file of `f 1 2 3` lines names 8 M,
/// which would take tobj seconds and hundreds of MB before the count after it refused them.
fn face_triangles(bytes: &[u8]) -> usize {
    let face = |line: &[u8]| {
        let mut words = line.split(u8::is_ascii_whitespace).filter(|w| !w.is_empty());
        if words.next() == Some(b"f".as_slice()) { words.count().saturating_sub(2) } else { 0 }
    };
    bytes.split(|&b| b == b'\n').map(face).sum()
}
