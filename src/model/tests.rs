#![allow(clippy::unwrap_used, clippy::expect_used)]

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
