#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::part::{Part, assemble};
use super::*;

#[test]
fn the_shipped_knot_is_what_the_generator_writes() {
    let text = torus_knot_obj(2, 3, KNOT_TUBE_SEGMENTS, KNOT_RING_SEGMENTS);
    if std::env::var_os("SHADELAB_WRITE_KNOT").is_some() {
        files::write_bytes(
            Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/models/torus-knot.obj")),
            text.as_bytes(),
        )
        .unwrap();
    }
    assert!(
        TORUS_KNOT_OBJ == text,
        "assets/models/torus-knot.obj differs from torus_knot_obj: regenerate it with SHADELAB_WRITE_KNOT=1"
    );
    assert!(text.len() < 1 << 20, "{} bytes", text.len());
    let mesh = shipped_knot().unwrap();
    assert_eq!(mesh.indices.len() as u32, 3 * 2 * KNOT_TUBE_SEGMENTS * KNOT_RING_SEGMENTS);
}

#[test]
fn the_knot_fits_the_unit_sphere_with_outward_unit_normals() {
    let mesh = shipped_knot().unwrap();
    let r = |p: [f32; 3]| p.iter().map(|x| f64::from(*x).powi(2)).sum::<f64>().sqrt();
    let max = mesh.vertices.iter().map(|v| r(v.position)).fold(0.0, f64::max);
    assert!((max - 1.0).abs() < 1e-6, "{max}");
    for v in &mesh.vertices {
        assert!((r(v.normal) - 1.0).abs() < 1e-5, "{v:?}");
    }
    // Outward: the normal points away from the vertex's nearest tube centre, so moving along
    // it leaves the tube; the vertex farthest from the origin has a normal pointing outwards.
    let far = mesh.vertices.iter().max_by(|a, b| r(a.position).total_cmp(&r(b.position))).unwrap();
    let p = glam::Vec3::from(far.position);
    assert!(glam::Vec3::from(far.normal).dot(p) > 0.9 * p.length(), "{far:?}");
}

fn error_of(name: &str, bytes: &[u8]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    match load(&path) {
        Ok(m) => panic!("{name} loaded: {} triangles", m.indices.len() / 3),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_files_get_a_message_naming_the_file_and_what_is_allowed() {
    let cases: [(&str, &[u8], &str); 8] = [
        ("empty.obj", b"", "has no triangles; a model needs at least one"),
        ("points.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\n", "has no triangles"),
        ("nan.obj", b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "vertex position 1 is not a finite number"),
        ("past.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "not a readable OBJ file"),
        ("point.obj", b"v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n", "all its vertices are at one point"),
        ("garbage.glb", b"glTF\x02\x00\x00\x00garbage", "not a readable glTF file"),
        ("empty.gltf", b"", "not a readable glTF file"),
        ("model.stl", b"solid x\n", "unknown format; models are .obj, .gltf or .glb files"),
    ];
    for (name, bytes, expect) in cases {
        let e = error_of(name, bytes);
        assert!(e.contains(expect) && e.contains(name), "{name}: {e}");
    }
}

#[test]
fn non_finite_values_and_indices_past_the_vertices_are_refused() {
    let part = |positions: Vec<[f32; 3]>, indices: Vec<u32>| Part { positions, indices, ..Part::default() };
    let tri = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let path = Path::new("m.obj");
    let e = assemble(vec![part(tri.clone(), vec![0, 1, 3])], path).unwrap_err().to_string();
    assert!(e.contains("index 3 points past the 3 vertices"), "{e}");
    let mut nan = tri.clone();
    nan[1][2] = f32::NAN;
    let e = assemble(vec![part(nan, vec![0, 1, 2])], path).unwrap_err().to_string();
    assert!(e.contains("vertex position 1 is not a finite number"), "{e}");
    let e = assemble(vec![part(tri.clone(), vec![0; 3 * (MAX_TRIANGLES + 1)])], path).unwrap_err().to_string();
    assert!(e.contains("2000001 triangles; a model has at most 2000000"), "{e}");
    let ok = assemble(vec![part(tri, vec![0, 1, 2])], path).unwrap();
    // No normals in the file: computed (the triangle's own, +Z for counter-clockwise).
    assert!(ok.vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]), "{:?}", ok.vertices);
}

#[test]
fn files_over_the_limit_and_non_files_are_refused_unread() {
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.obj");
    // Sparse: no disk space used.
    std::fs::File::create(&big).unwrap().set_len(MODEL_FILE_LIMIT + 1).unwrap();
    let e = load(&big).unwrap_err().to_string();
    assert!(e.contains("big.obj is larger than 64 MiB; a model file is at most 64 MiB"), "{e}");
    let e = load(dir.path()).unwrap_err().to_string();
    assert!(e.contains("is a directory, not a regular file"), "{e}");
}

#[test]
fn angle_weighted_normals_weigh_corners_by_angle_and_weld_seams() {
    // A corner shared by a right angle in the xy plane and a 45° wedge in the xz plane:
    // the weights are π/2 and π/4, not 1 and 1.
    let positions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, -1.0]];
    let normals = angle_weighted_normals(&positions, &[0, 1, 2, 0, 3, 4]);
    let n = glam::Vec3::from(normals[0]);
    let expect =
        (std::f32::consts::FRAC_PI_2 * glam::Vec3::Z + std::f32::consts::FRAC_PI_4 * glam::Vec3::Y).normalize();
    assert!((n - expect).length() < 1e-6, "{n} {expect}");
    // Vertices 1 and 3 are one position (a seam): one normal.
    assert_eq!(normals[1], normals[3]);
}

#[test]
fn gltf_without_buffers_or_with_a_short_buffer_is_refused() {
    let no_uri = br#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":12}]}"#;
    let e = error_of("nobin.gltf", no_uri);
    assert!(e.contains("no BIN chunk"), "{e}");
    let remote = br#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":3,"uri":"http://example.org/a.bin"}]}"#;
    let e = error_of("remote.gltf", remote);
    assert!(e.contains("only relative file paths and data: URIs are read"), "{e}");
    let short = br#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":12,"uri":"data:application/octet-stream;base64,AAAA"}]}"#;
    let e = error_of("short.gltf", short);
    assert!(e.contains("buffer 0 has 3 bytes, 12 declared"), "{e}");
}

/// A glTF (and its `.bin` beside it) in a temporary folder: one mesh of `positions` vertices
/// (a triangle, then copies of its last corner) and `indices` indices (0, 1, 2 repeated; none
/// for 0), and `nodes` (JSON objects), the scene's root being node 0.
fn write_tree(dir: &Path, name: &str, nodes: &[String], positions: usize, indices: usize) -> PathBuf {
    let mut bin: Vec<u8> = Vec::new();
    for i in 0..positions {
        let p: [f32; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]].get(i).copied().unwrap_or([0.0, 1.0, 0.0]);
        bin.extend(p.iter().flat_map(|x| x.to_le_bytes()));
    }
    bin.extend((0..indices as u32).flat_map(|i| (i % 3).to_le_bytes()));
    let (views, index) = if indices > 0 {
        let index_view = format!(r#",{{"buffer":0,"byteOffset":{},"byteLength":{}}}"#, 12 * positions, 4 * indices);
        let index_accessor = format!(r#",{{"bufferView":1,"componentType":5125,"count":{indices},"type":"SCALAR"}}"#);
        (index_view, index_accessor)
    } else {
        (String::new(), String::new())
    };
    let primitive =
        if indices > 0 { r#"{"attributes":{"POSITION":0},"indices":1}"# } else { r#"{"attributes":{"POSITION":0}}"# };
    let bin_name = format!("{name}.bin");
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{nodes}],
"meshes":[{{"primitives":[{primitive}]}}],"buffers":[{{"byteLength":{len},"uri":"{bin_name}"}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{pos_len}}}{views}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":{positions},"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}{index}]}}"#,
        nodes = nodes.join(","),
        len = bin.len(),
        pos_len = 12 * positions,
    );
    std::fs::write(dir.join(&bin_name), bin).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, json).unwrap();
    path
}

fn children(child: usize, times: usize) -> String {
    format!(r#"{{"children":[{}]}}"#, vec![child.to_string(); times].join(","))
}

const MESH_NODE: &str = r#"{"mesh":0}"#;

/// Loads `path`, which must be refused: the error and how long the refusal took, the fastest
/// of up to three tries (a loaded machine only adds time; a second try is made only when the
/// first passes the 1 s the refusals are held to).
fn refused(path: &Path) -> (ModelError, std::time::Duration) {
    let once = || {
        let start = std::time::Instant::now();
        let e = load(path).map(|m| m.indices.len() / 3).expect_err("loaded");
        (e, start.elapsed())
    };
    let (e, mut took) = once();
    for _ in 0..2 {
        if took < std::time::Duration::from_secs(1) {
            break;
        }
        took = took.min(once().1);
    }
    (e, took)
}

#[test]
fn shared_children_stop_the_walk_at_the_node_limit_before_reading_vertices() {
    let dir = tempfile::tempdir().unwrap();
    // 40 levels, each node listing the next twice: 2⁴⁰ instances of one triangle.
    let mut doubled: Vec<String> = (0..40).map(|i| children(i + 1, 2)).collect();
    doubled.push(MESH_NODE.into());
    // Two levels of 60,000 instances each: 3.6·10⁹ triangles.
    let wide = [children(1, 60_000), children(2, 60_000), MESH_NODE.into()];
    for (name, nodes, max_len) in [("doubled.gltf", &doubled[..], 3_000), ("wide.gltf", &wide[..], 400_000)] {
        let path = write_tree(dir.path(), name, nodes, 3, 0);
        let len = std::fs::metadata(&path).unwrap().len();
        assert!(len < max_len, "{name}: {len} bytes");
        let (e, took) = refused(&path);
        println!("{name} ({len} bytes): refused in {took:?}: {e}");
        assert!(
            matches!(e, ModelError::TooManyInstances { what: "nodes", limit: MAX_NODE_VISITS, .. }),
            "{name}: {e:?}"
        );
        let text = e.to_string();
        assert!(text.contains(name) && text.contains("more than 1000000 nodes (limit 1000000)"), "{text}");
        // Milliseconds in practice; before the limit the walk ran past 60 s.
        assert!(took < std::time::Duration::from_secs(1), "{name}: {took:?}");
    }
}

#[test]
fn instanced_triangles_and_vertices_stop_at_their_limits() {
    let dir = tempfile::tempdir().unwrap();
    // 2001 instances of 1000 triangles (3 vertices): 2,001,000 triangles.
    let path = write_tree(dir.path(), "triangles.gltf", &[children(1, 2001), MESH_NODE.into()], 3, 3000);
    let (e, took) = refused(&path);
    assert!(matches!(e, ModelError::TooManyInstances { what: "triangles", limit: MAX_TRIANGLES, .. }), "{e:?}");
    let text = e.to_string();
    assert!(
        text.contains("triangles.gltf: its node tree instances more than 2000000 triangles (limit 2000000)"),
        "{text}"
    );
    assert!(took < std::time::Duration::from_secs(1), "{took:?}");
    // 2001 instances of one triangle among 3000 vertices: 6,003,000 vertices.
    let path = write_tree(dir.path(), "vertices.gltf", &[children(1, 2001), MESH_NODE.into()], 3000, 3);
    let (e, took) = refused(&path);
    assert!(matches!(e, ModelError::TooManyInstances { what: "vertices", limit: MAX_VERTICES, .. }), "{e:?}");
    assert!(took < std::time::Duration::from_secs(1), "{took:?}");
    // Within the limits, shared nodes are instanced: 3 × 4 instances of 2 triangles.
    let path = write_tree(dir.path(), "shared.gltf", &[children(1, 3), children(2, 4), MESH_NODE.into()], 3, 6);
    let mesh = load(&path).unwrap();
    assert_eq!((mesh.indices.len() / 3, mesh.vertices.len()), (24, 36));
    assert_eq!((mesh.indices.capacity(), mesh.vertices.capacity()), (72, 36), "counted as read");
}

#[test]
fn node_cycles_and_deep_trees_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let cycle = [children(1, 1), children(2, 1), children(1, 1)];
    let (e, _) = refused(&write_tree(dir.path(), "cycle.gltf", &cycle, 3, 0));
    let text = e.to_string();
    assert!(text.contains("cycle.gltf: node 1 is its own descendant (a cycle)"), "{text}");
    let mut chain: Vec<String> = (0..=MAX_NODE_DEPTH + 1).map(|i| children(i + 1, 1)).collect();
    chain.push(MESH_NODE.into());
    let (e, _) = refused(&write_tree(dir.path(), "deep.gltf", &chain, 3, 0));
    let text = e.to_string();
    assert!(text.contains("deep.gltf: its node tree nests deeper than 64"), "{text}");
    // 64 levels below the root are walked.
    chain.drain(MAX_NODE_DEPTH..=MAX_NODE_DEPTH + 1);
    assert_eq!(load(&write_tree(dir.path(), "64.gltf", &chain, 3, 0)).unwrap().indices.len(), 3);
}

/// A one-triangle glTF whose JSON has `from` replaced by `to`.
fn edited_triangle(name: &str, from: &str, to: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = write_tree(dir.path(), name, &[MESH_NODE.into()], 3, 3);
    let json = std::fs::read_to_string(&path).unwrap();
    assert!(json.contains(from), "{json}");
    std::fs::write(&path, json.replacen(from, to, 1)).unwrap();
    refused(&path).0.to_string()
}

#[test]
fn accessors_past_their_view_and_views_past_their_buffer_say_so() {
    let e = edited_triangle("count.gltf", r#""count":3,"type":"VEC3""#, r#""count":100,"type":"VEC3""#);
    assert!(
        e.contains(
            "count.gltf: accessor 0 has 100 elements, which need 1200 bytes of buffer view 0, but the view has 36"
        ),
        "{e}"
    );
    let e = edited_triangle("indices.gltf", r#""count":3,"type":"SCALAR""#, r#""count":4,"type":"SCALAR""#);
    assert!(e.contains("accessor 1 has 4 elements, which need 16 bytes of buffer view 1, but the view has 12"), "{e}");
    let e = edited_triangle("view.gltf", r#""byteOffset":36,"byteLength":12"#, r#""byteOffset":36,"byteLength":16"#);
    assert!(e.contains("view.gltf: buffer view 1 ends at byte 52, past the 48 bytes of buffer 0"), "{e}");
    let e = edited_triangle("type.gltf", r#""componentType":5125"#, r#""componentType":5126"#);
    assert!(e.contains("accessor 1 (indices) holds Scalar of F32; indices is SCALAR of UNSIGNED_BYTE"), "{e}");
    let e = edited_triangle("empty.gltf", r#""count":3,"type":"VEC3""#, r#""count":0,"type":"VEC3""#);
    assert!(e.contains("accessor 0 (POSITION) has count 0"), "{e}");
}

#[test]
fn obj_faces_past_the_limit_are_refused_before_tobj_reads_them() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("quads.obj");
    // Quads: two triangles each.
    let mut text = String::from("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n");
    text.push_str(&"f 1 2 3 4\n".repeat(MAX_TRIANGLES / 2 + 1));
    std::fs::write(&path, text).unwrap();
    let (e, took) = refused(&path);
    let text = e.to_string();
    assert!(text.contains("quads.obj has 2000002 triangles; a model has at most 2000000"), "{text}");
    assert!(took < std::time::Duration::from_secs(1), "{took:?}");
}
