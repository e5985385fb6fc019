//! The exact shapes the meshes approximate, with their UVs defined here a second time
//! (the scene's constants are the contract; `mesh.rs` is not called).

use std::f64::consts::PI;

use glam::DVec3;

use crate::scene::{FLOOR_HALF, FLOOR_Y};

/// LearnOpenGL's floor texture coordinates run 0..10 across its whole side.
pub const FLOOR_UV_REPEATS: f64 = 10.0;

/// Ray parameters where `origin + t·dir` (unit `dir`) meets the sphere, nearer first.
pub fn sphere_hits(origin: DVec3, dir: DVec3, centre: DVec3, radius: f64) -> Option<[f64; 2]> {
    let oc = origin - centre;
    let b = oc.dot(dir);
    let c = oc.length_squared() - radius * radius;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    Some([-b - s, -b + s])
}

/// UVs of the sphere point with unit normal `n`: u is the longitude over 2π, 0 at +Z and
/// growing towards +X; v is the polar angle from +Y over π.
pub fn sphere_uv(n: DVec3) -> [f64; 2] {
    let longitude = n.x.atan2(n.z).rem_euclid(2.0 * PI);
    [longitude / (2.0 * PI), n.y.clamp(-1.0, 1.0).acos() / PI]
}

/// Ray parameter where `origin + t·dir` meets the floor's plane, if in front of the origin.
pub fn floor_hit(origin: DVec3, dir: DVec3) -> Option<f64> {
    if dir.y.abs() <= 1e-300 {
        return None;
    }
    let t = (FLOOR_Y - origin.y) / dir.y;
    (t >= 0.0).then_some(t)
}

/// Whether a point of the floor's plane lies on the quad (±FLOOR_HALF in x and z).
pub fn on_floor(p: DVec3) -> bool {
    p.x.abs() <= FLOOR_HALF && p.z.abs() <= FLOOR_HALF
}

/// LearnOpenGL's floor UVs: u from 0 at x = −half to 10 at +half, v from 0 at z = +half to
/// 10 at z = −half (v grows towards −Z).
pub fn floor_uv(p: DVec3) -> [f64; 2] {
    let side = 2.0 * FLOOR_HALF;
    [(p.x + FLOOR_HALF) / side * FLOOR_UV_REPEATS, (FLOOR_HALF - p.z) / side * FLOOR_UV_REPEATS]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uvs_at_named_points() {
        assert_eq!(floor_uv(DVec3::new(-FLOOR_HALF, FLOOR_Y, FLOOR_HALF)), [0.0, 0.0]);
        assert_eq!(floor_uv(DVec3::new(FLOOR_HALF, FLOOR_Y, -FLOOR_HALF)), [10.0, 10.0]);
        assert_eq!(sphere_uv(DVec3::Z), [0.0, 0.5]);
        assert_eq!(sphere_uv(DVec3::X), [0.25, 0.5]);
        assert_eq!(sphere_uv(DVec3::Y)[1], 0.0);
        assert_eq!(sphere_hits(DVec3::new(0.0, 0.0, 3.0), DVec3::NEG_Z, DVec3::ZERO, 1.0), Some([2.0, 4.0]));
    }
}
