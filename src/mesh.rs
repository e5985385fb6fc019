//! Triangle meshes of the scene objects (what the rasteriser draws; the reference ray-casts
//! the exact shapes instead).

use std::f64::consts::PI;

use bytemuck::{Pod, Zeroable};

use crate::scene::{FLOOR_HALF, FLOOR_UV_PER_UNIT, FLOOR_Y, Object, ROW_CENTRES, ROW_RADIUS, SceneGeometry};

#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
}

#[derive(Debug, Clone, Default)]
pub struct Mesh {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

impl Mesh {
    /// The mesh of the scene's built-in object at its tessellation setting (empty for a
    /// model).
    pub fn for_scene(geometry: &SceneGeometry) -> Self {
        let mut mesh = Mesh::default();
        match geometry.object {
            Object::Sphere => mesh.add_sphere([0.0; 3], 1.0, geometry.sphere_segments),
            Object::Spheres => {
                for x in ROW_CENTRES {
                    mesh.add_sphere([x, 0.0, 0.0], ROW_RADIUS, geometry.sphere_segments);
                }
            }
            Object::Floor => mesh.add_floor(geometry.floor_subdivisions),
            // A model's mesh is its own: `model::for_object` loads it.
            Object::TorusKnot | Object::Model(_) => {}
        }
        mesh
    }

    /// A UV sphere: `segments` around the equator, `segments / 2` stacks from +Y to −Y.
    /// u = longitude / 2π with 0 at +Z, v = polar angle / π; the seam repeats its vertices so
    /// UVs do not wrap inside a triangle.
    fn add_sphere(&mut self, centre: [f64; 3], radius: f64, segments: u32) {
        let segments = segments.max(4);
        let stacks = (segments / 2).max(2);
        let first = self.vertices.len() as u32;
        for j in 0..=stacks {
            let theta = PI * f64::from(j) / f64::from(stacks);
            for i in 0..=segments {
                let phi = 2.0 * PI * f64::from(i) / f64::from(segments);
                let n = [theta.sin() * phi.sin(), theta.cos(), theta.sin() * phi.cos()];
                self.vertices.push(Vertex {
                    position: [
                        (centre[0] + radius * n[0]) as f32,
                        (centre[1] + radius * n[1]) as f32,
                        (centre[2] + radius * n[2]) as f32,
                    ],
                    normal: n.map(|x| x as f32),
                    uv: [f64::from(i) as f32 / segments as f32, f64::from(j) as f32 / stacks as f32],
                });
            }
        }
        let row = segments + 1;
        for j in 0..stacks {
            for i in 0..segments {
                let a = first + j * row + i;
                let b = a + row;
                // Counter-clockwise seen from outside.
                self.indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
            }
        }
    }

    /// LearnOpenGL's floor, split into `subdivisions²` quads (for per-vertex lighting).
    fn add_floor(&mut self, subdivisions: u32) {
        let n = subdivisions.max(1);
        let first = self.vertices.len() as u32;
        for j in 0..=n {
            let z = -FLOOR_HALF + 2.0 * FLOOR_HALF * f64::from(j) / f64::from(n);
            for i in 0..=n {
                let x = -FLOOR_HALF + 2.0 * FLOOR_HALF * f64::from(i) / f64::from(n);
                let uv = floor_uv(x, z);
                self.vertices.push(Vertex {
                    position: [x as f32, FLOOR_Y as f32, z as f32],
                    normal: [0.0, 1.0, 0.0],
                    uv: [uv[0] as f32, uv[1] as f32],
                });
            }
        }
        let row = n + 1;
        for j in 0..n {
            for i in 0..n {
                let a = first + j * row + i;
                let b = a + row;
                self.indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
            }
        }
    }
}

/// Floor UVs as in LearnOpenGL: 0..10 across the 20 units, v growing towards −Z.
pub fn floor_uv(x: f64, z: f64) -> [f64; 2] {
    [(x + FLOOR_HALF) * FLOOR_UV_PER_UNIT, (FLOOR_HALF - z) * FLOOR_UV_PER_UNIT]
}

/// Sphere UVs of the unit normal `n`, matching `add_sphere`.
pub fn sphere_uv(n: [f64; 3]) -> [f64; 2] {
    let phi = n[0].atan2(n[2]).rem_euclid(2.0 * PI);
    [phi / (2.0 * PI), n[1].clamp(-1.0, 1.0).acos() / PI]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_vertices_lie_on_the_sphere_and_uvs_match() {
        let mesh = Mesh::for_scene(&SceneGeometry::default());
        for v in &mesh.vertices {
            let p = v.position.map(f64::from);
            let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            assert!((r - 1.0).abs() < 1e-6);
            let uv = sphere_uv(p);
            // Away from the seam and poles the analytic UVs equal the mesh's.
            if v.uv[0] > 0.01 && v.uv[0] < 0.99 && v.uv[1] > 0.01 && v.uv[1] < 0.99 {
                assert!((uv[0] - f64::from(v.uv[0])).abs() < 1e-5, "{uv:?} {:?}", v.uv);
                assert!((uv[1] - f64::from(v.uv[1])).abs() < 1e-5);
            }
        }
        assert_eq!(mesh.indices.len() as u32, 128 * 64 * 6);
    }
}
