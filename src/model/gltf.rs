//! glTF and GLB through `gltf::Gltf::from_slice`; the buffers are loaded here (GLB's BIN
//! chunk, base64 `data:` URIs, external files through the capped reader), never by
//! `gltf::import`, which opens files itself. Triangle primitives of the default scene's
//! nodes (every mesh when the file has no scene), with the nodes' transforms applied.
//!
//! What the node tree instances is counted and checked against the limits first
//! (`gltf_tree`); the vertices are read only after, one instance at a time.

use std::path::Path;

use glam::{Mat3, Mat4, Vec3};

use super::gltf_tree::{self, Tally};
use super::part::{Builder, MAX_TRIANGLES, MAX_VERTICES, ModelError, Part};
use crate::files::{self, Kind};
use crate::mesh::Mesh;

pub(super) fn parse(bytes: &[u8], path: &Path) -> Result<Mesh, ModelError> {
    let bad = |reason: String| ModelError::Parse { path: path.to_owned(), format: "glTF", reason };
    let gltf = gltf::Gltf::from_slice(bytes).map_err(|e| bad(e.to_string()))?;
    let buffers = gltf.buffers().map(|b| buffer(&gltf, &b, path)).collect::<Result<Vec<_>, _>>()?;
    let scene = gltf.default_scene().or_else(|| gltf.scenes().next());
    let tally = match &scene {
        Some(scene) => gltf_tree::count(&gltf, scene.nodes(), path)?,
        None => every_mesh(&gltf, path)?,
    };
    if tally.triangles == 0 {
        return Err(ModelError::NoTriangles { path: path.to_owned() });
    }
    let mut builder = Builder::with_capacity(path, tally.vertices, 3 * tally.triangles);
    match &scene {
        Some(scene) => gltf_tree::walk(scene.nodes(), true, path, &mut |node, world| match node.mesh() {
            Some(mesh) => add_mesh(&mesh, world, &buffers, &mut builder),
            None => Ok(()),
        })?,
        None => {
            for mesh in gltf.meshes() {
                add_mesh(&mesh, Mat4::IDENTITY, &buffers, &mut builder)?;
            }
        }
    }
    builder.finish()
}

/// The size of a file without a scene: each mesh once.
fn every_mesh(gltf: &gltf::Gltf, path: &Path) -> Result<Tally, ModelError> {
    let mut tally = Tally::default();
    for mesh in gltf.meshes() {
        let (triangles, vertices) = gltf_tree::mesh_size(&mesh, path)?;
        tally.triangles = tally.triangles.saturating_add(triangles);
        tally.vertices = tally.vertices.saturating_add(vertices);
    }
    if tally.triangles > MAX_TRIANGLES {
        return Err(ModelError::TooManyTriangles { path: path.to_owned(), count: tally.triangles });
    }
    if tally.vertices > MAX_VERTICES {
        return Err(ModelError::TooManyVertices { path: path.to_owned(), count: tally.vertices });
    }
    Ok(tally)
}

/// Reads `mesh`'s triangle primitives (checked by `gltf_tree::mesh_size`) into `builder`.
fn add_mesh(mesh: &gltf::Mesh<'_>, world: Mat4, buffers: &[Vec<u8>], builder: &mut Builder) -> Result<(), ModelError> {
    let normal_matrix = Mat3::from_mat4(world).inverse().transpose();
    // A mirroring transform turns the winding; normals stay right through the inverse transpose.
    for primitive in mesh.primitives() {
        if primitive.mode() != gltf::mesh::Mode::Triangles {
            continue;
        }
        let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
        let Some(positions) = reader.read_positions() else { continue };
        let positions: Vec<[f32; 3]> = positions.map(|p| world.transform_point3(Vec3::from(p)).to_array()).collect();
        let normals = reader
            .read_normals()
            .map(|n| n.map(|n| (normal_matrix * Vec3::from(n)).normalize_or_zero().to_array()).collect())
            .unwrap_or_default();
        let uvs = reader.read_tex_coords(0).map(|t| t.into_f32().collect()).unwrap_or_default();
        let indices = match reader.read_indices() {
            Some(i) => i.into_u32().collect(),
            None => (0..positions.len() as u32).collect(),
        };
        builder.add(Part { positions, normals, uvs, indices })?;
    }
    Ok(())
}

/// One buffer's bytes, at least as long as the file declares (the accessors, checked by
/// gltf's validation against that length, then stay inside it).
fn buffer(gltf: &gltf::Gltf, b: &gltf::Buffer<'_>, path: &Path) -> Result<Vec<u8>, ModelError> {
    let bad = |reason: String| ModelError::Parse { path: path.to_owned(), format: "glTF", reason };
    let data = match b.source() {
        gltf::buffer::Source::Bin => gltf.blob.clone().ok_or_else(|| bad("it has no BIN chunk".into()))?,
        gltf::buffer::Source::Uri(uri) if uri.starts_with("data:") => {
            let (_, encoded) =
                uri.split_once(";base64,").ok_or_else(|| bad("a data: URI that is not base64".into()))?;
            base64_decode(encoded).ok_or_else(|| bad("a data: URI with invalid base64".into()))?
        }
        gltf::buffer::Source::Uri(uri) => {
            if uri.contains(':') || uri.contains('%') {
                return Err(bad(format!("buffer '{uri}': only relative file paths and data: URIs are read")));
            }
            let folder = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
            files::read(&folder.join(uri), Kind::Model)?
        }
    };
    if data.len() < b.length() {
        return Err(bad(format!("buffer {} has {} bytes, {} declared", b.index(), data.len(), b.length())));
    }
    Ok(data)
}

/// Standard base64 (RFC 4648, padding optional); `None` on any other character. Fifteen
/// lines here rather than a crate (gltf's own decoder comes only with `import`).
fn base64_decode(text: &str) -> Option<Vec<u8>> {
    let value = |c: u8| -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return None,
        } as u32)
    };
    let text = text.trim_end_matches('=').as_bytes();
    let mut out = Vec::with_capacity(text.len() * 3 / 4);
    for chunk in text.chunks(4) {
        let mut bits = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            bits |= value(c)? << (18 - 6 * i);
        }
        let bytes = bits.to_be_bytes();
        match chunk.len() {
            4 => out.extend_from_slice(&bytes[1..4]),
            3 => out.extend_from_slice(&bytes[1..3]),
            2 => out.push(bytes[1]),
            _ => return None,
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    #[test]
    fn base64_decodes_rfc4648_vectors() {
        for (text, bytes) in
            [("", ""), ("Zg==", "f"), ("Zm8=", "fo"), ("Zm9v", "foo"), ("Zm9vYmFy", "foobar"), ("Zm9vYg", "foob")]
        {
            assert_eq!(super::base64_decode(text).as_deref(), Some(bytes.as_bytes()), "{text}");
        }
        assert_eq!(super::base64_decode("Zm9v!"), None);
        assert_eq!(super::base64_decode("Z"), None);
    }
}
