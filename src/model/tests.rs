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
