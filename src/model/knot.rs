//! The shipped model: a (p, q) torus knot tube, generated here and written as OBJ text
//! (`assets/models/torus-knot.obj` is `torus_knot_obj(2, 3, KNOT_TUBE_SEGMENTS,
//! KNOT_RING_SEGMENTS)`, checked by a test so the file cannot drift from this code).

use std::f64::consts::TAU;
use std::fmt::Write;

use glam::DVec3;

use super::part::ModelError;
use crate::mesh::Mesh;

/// Rings along the shipped knot's tube.
pub const KNOT_TUBE_SEGMENTS: u32 = 192;
/// Vertices around each ring.
pub const KNOT_RING_SEGMENTS: u32 = 20;
/// Tube radius, in units of the knot's core circle radius 2 (a (2,3) knot's strands stay
/// more than twice this apart, so the tube does not cut itself).
const TUBE_RADIUS: f64 = 0.6;

/// The knot's centre line: `q` turns round the tube's core circle while it goes `p` times
/// round the z axis; it lies about the xy plane, facing a camera on +Z.
fn curve(p: u32, q: u32, t: f64) -> DVec3 {
    let (p, q) = (f64::from(p), f64::from(q));
    let r = 2.0 + (q * t).cos();
    DVec3::new(r * (p * t).cos(), r * (p * t).sin(), -(q * t).sin())
}

/// The knot as OBJ text: `v` positions (tube × ring, no repeats, so the computed normals are
/// smooth everywhere), `vt` UVs (the seams repeated: u along the tube, v around it) and
/// counter-clockwise `f` triangles seen from outside. No `vn`: the loader computes
/// angle-weighted normals, which keeps the file small.
pub fn torus_knot_obj(p: u32, q: u32, tube: u32, ring: u32) -> String {
    let (tube, ring) = (tube.max(3), ring.max(3));
    let mut text = format!("# ({p},{q}) torus knot tube, {tube} x {ring}: made by shadelab::model::torus_knot_obj\n");
    for i in 0..tube {
        let t = TAU * f64::from(i) / f64::from(tube);
        // The Frenet frame from central differences: a torus knot's curvature never vanishes.
        let h = 1e-4;
        let (c, ahead, behind) = (curve(p, q, t), curve(p, q, t + h), curve(p, q, t - h));
        let tangent = (ahead - behind).normalize();
        let bend = ahead - 2.0 * c + behind;
        let normal = (bend - bend.dot(tangent) * tangent).normalize();
        let binormal = tangent.cross(normal);
        for j in 0..ring {
            let theta = TAU * f64::from(j) / f64::from(ring);
            let v = c + TUBE_RADIUS * (theta.cos() * normal + theta.sin() * binormal);
            // Rounding through f32 first makes the text the same wherever `cos` differs in
            // its last f64 bit.
            let v = v.as_vec3();
            let _ = writeln!(text, "v {:.5} {:.5} {:.5}", v.x, v.y, v.z);
        }
    }
    for i in 0..=tube {
        for j in 0..=ring {
            let _ = writeln!(text, "vt {:.5} {:.5}", f64::from(i) / f64::from(tube), f64::from(j) / f64::from(ring));
        }
    }
    for i in 0..tube {
        for j in 0..ring {
            // 1-based OBJ indices; positions wrap, UVs do not.
            let v = |di: u32, dj: u32| ((i + di) % tube) * ring + (j + dj) % ring + 1;
            let vt = |di: u32, dj: u32| (i + di) * (ring + 1) + j + dj + 1;
            let corner = |di, dj| format!("{}/{}", v(di, dj), vt(di, dj));
            let (a, a1, b1, b) = (corner(0, 0), corner(0, 1), corner(1, 1), corner(1, 0));
            let _ = writeln!(text, "f {a} {a1} {b1}\nf {a} {b1} {b}");
        }
    }
    text
}

/// The knot's mesh, through the OBJ loader (as the shipped file is loaded).
pub fn torus_knot(p: u32, q: u32, tube: u32, ring: u32) -> Result<Mesh, ModelError> {
    super::obj::parse(torus_knot_obj(p, q, tube, ring).as_bytes(), std::path::Path::new("torus-knot.obj"))
}
