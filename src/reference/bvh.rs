//! The reference's own ray casting of a model's triangles: a bounding volume hierarchy
//! (median split on the longest axis of the centroids' bounds) and f64 Möller–Trumbore.
//! The triangles are the GPU's very vertices (f32, widened exactly to f64); the hit's
//! normal and UV are the vertices' interpolated by the hit's barycentrics, which are the
//! perspective-correct barycentrics the rasteriser interpolates with.

use glam::DVec3;

use crate::mesh::Mesh;

/// Triangles per leaf at most.
const LEAF: usize = 4;

#[derive(Debug, Clone, Copy)]
struct Aabb {
    lo: DVec3,
    hi: DVec3,
}

impl Aabb {
    const EMPTY: Self = Self { lo: DVec3::INFINITY, hi: DVec3::NEG_INFINITY };

    fn grow(self, p: DVec3) -> Self {
        Self { lo: self.lo.min(p), hi: self.hi.max(p) }
    }

    /// The entry distance of the ray into the box if it enters before `t_max` (slab test;
    /// `inv` is 1 / direction, infinite along an axis the ray does not move on).
    fn entry(&self, origin: DVec3, inv: DVec3, t_max: f64) -> Option<f64> {
        let a = (self.lo - origin) * inv;
        let b = (self.hi - origin) * inv;
        // NaN (0 · ∞ on a face the ray runs in) is dropped by min/max: the slab is then open.
        let near = a.min(b).max_element().max(0.0);
        let far = a.max(b).min_element().min(t_max);
        (near <= far).then_some(near)
    }
}

#[derive(Debug, Clone)]
enum Node {
    Leaf { bounds: Aabb, first: usize, count: usize },
    Inner { bounds: Aabb, left: usize, right: usize },
}

impl Node {
    fn bounds(&self) -> &Aabb {
        match self {
            Node::Leaf { bounds, .. } | Node::Inner { bounds, .. } => bounds,
        }
    }
}

/// Where a ray meets the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleHit {
    pub t: f64,
    pub triangle: usize,
    /// Barycentric weights of the triangle's three corners.
    pub weights: [f64; 3],
    /// The corners' vertex indices.
    pub corners: [u32; 3],
}

/// A model's triangles, ready to be ray-cast.
#[derive(Debug, Clone)]
pub struct Bvh {
    positions: Vec<DVec3>,
    normals: Vec<DVec3>,
    uvs: Vec<[f64; 2]>,
    /// Corner indices per triangle, in the BVH's leaf order.
    triangles: Vec<[u32; 3]>,
    /// Each leaf-ordered triangle's index in the mesh (for region ids and tests).
    order: Vec<usize>,
    nodes: Vec<Node>,
}

impl Bvh {
    pub fn new(mesh: &Mesh) -> Self {
        let widen = |v: [f32; 3]| DVec3::from(v.map(f64::from));
        let positions: Vec<DVec3> = mesh.vertices.iter().map(|v| widen(v.position)).collect();
        let normals = mesh.vertices.iter().map(|v| widen(v.normal)).collect();
        let uvs = mesh.vertices.iter().map(|v| v.uv.map(f64::from)).collect();
        let tris: Vec<[u32; 3]> = mesh.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
        let centroid = |t: &[u32; 3]| t.iter().map(|&i| positions[i as usize]).sum::<DVec3>() / 3.0;
        let centroids: Vec<DVec3> = tris.iter().map(centroid).collect();
        let mut order: Vec<usize> = (0..tris.len()).collect();
        let mut nodes = Vec::new();
        let bounds_of =
            |ids: &[usize]| ids.iter().flat_map(|&t| tris[t]).fold(Aabb::EMPTY, |b, i| b.grow(positions[i as usize]));
        build(&mut nodes, &mut order, 0, &centroids, &bounds_of);
        let triangles = order.iter().map(|&t| tris[t]).collect();
        Self { positions, normals, uvs, triangles, order, nodes }
    }

    /// The nearest hit along `origin + t · dir` that `accept(t)` keeps (the near and far
    /// planes).
    pub fn cast(&self, origin: DVec3, dir: DVec3, accept: impl Fn(f64) -> bool) -> Option<TriangleHit> {
        self.cast_skipping(origin, dir, accept, None)
    }

    /// [`Bvh::cast`], skipping node `skip` (the tests' planted bug).
    fn cast_skipping(
        &self,
        origin: DVec3,
        dir: DVec3,
        accept: impl Fn(f64) -> bool,
        skip: Option<usize>,
    ) -> Option<TriangleHit> {
        let inv = dir.recip();
        let mut best: Option<TriangleHit> = None;
        let mut stack = vec![0usize];
        while let Some(n) = stack.pop() {
            let Some(node) = self.nodes.get(n).filter(|_| skip != Some(n)) else { continue };
            let t_max = best.map_or(f64::INFINITY, |b| b.t);
            if node.bounds().entry(origin, inv, t_max).is_none() {
                continue;
            }
            match *node {
                Node::Leaf { first, count, .. } => {
                    for k in first..first + count {
                        let Some((t, weights)) = self.intersect(k, origin, dir) else { continue };
                        if t < best.map_or(f64::INFINITY, |b| b.t) && accept(t) {
                            best =
                                Some(TriangleHit { t, triangle: self.order[k], weights, corners: self.triangles[k] });
                        }
                    }
                }
                Node::Inner { left, right, .. } => stack.extend([right, left]),
            }
        }
        best
    }

    /// Möller–Trumbore in f64 against leaf-ordered triangle `k`: edges count as inside
    /// (with a relative slack of 1e-12), so a ray through a shared edge meets one of its two
    /// triangles and no ray slips between them.
    fn intersect(&self, k: usize, origin: DVec3, dir: DVec3) -> Option<(f64, [f64; 3])> {
        let [a, b, c] = self.triangles[k].map(|i| self.positions[i as usize]);
        let (e1, e2) = (b - a, c - a);
        let p = dir.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-300 {
            return None;
        }
        let s = origin - a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = dir.dot(q) / det;
        let t = e2.dot(q) / det;
        const SLACK: f64 = -1e-12;
        (u >= SLACK && v >= SLACK && u + v <= 1.0 - SLACK && t > 0.0).then_some((t, [1.0 - u - v, u, v]))
    }

    /// The interpolated (unnormalised) vertex normal and the interpolated UV at a hit.
    pub fn attributes(&self, hit: &TriangleHit) -> (DVec3, [f64; 2]) {
        let corners = hit.corners;
        let w = hit.weights;
        let normal = (0..3).map(|i| w[i] * self.normals[corners[i] as usize]).sum();
        let uv = (0..3).fold([0.0; 2], |acc, i| {
            let t = self.uvs[corners[i] as usize];
            [acc[0] + w[i] * t[0], acc[1] + w[i] * t[1]]
        });
        (normal, uv)
    }
}

/// Builds the subtree over `order[first..first + ids.len()]`, splitting at the median
/// centroid on the longest axis of the centroids' bounds; returns the node's index.
fn build(
    nodes: &mut Vec<Node>,
    order: &mut [usize],
    first: usize,
    centroids: &[DVec3],
    bounds_of: &dyn Fn(&[usize]) -> Aabb,
) -> usize {
    let bounds = bounds_of(order);
    let index = nodes.len();
    if order.len() <= LEAF {
        nodes.push(Node::Leaf { bounds, first, count: order.len() });
        return index;
    }
    let spread = order.iter().fold(Aabb::EMPTY, |b, &t| b.grow(centroids[t]));
    let extent = spread.hi - spread.lo;
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |a, b| centroids[*a][axis].total_cmp(&centroids[*b][axis]));
    // A placeholder, replaced once both children's indices are known.
    nodes.push(Node::Leaf { bounds, first, count: 0 });
    let (lo, hi) = order.split_at_mut(mid);
    let left = build(nodes, lo, first, centroids, bounds_of);
    let right = build(nodes, hi, first + mid, centroids, bounds_of);
    nodes[index] = Node::Inner { bounds, left, right };
    index
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    /// Rays of a 40 × 40 grid whose BVH hit differs from the brute-force nearest hit over
    /// all triangles, and how many rays hit.
    fn mismatches(bvh: &Bvh, skip: Option<usize>) -> (usize, usize) {
        let origin = DVec3::new(0.1, 0.2, 3.0);
        let (mut wrong, mut hits) = (0, 0);
        for j in 0..40 {
            for i in 0..40 {
                let dir = DVec3::new(-0.4 + 0.02 * f64::from(i), -0.4 + 0.02 * f64::from(j), -1.0).normalize();
                let got = bvh.cast_skipping(origin, dir, |_| true, skip);
                let brute = (0..bvh.triangles.len())
                    .filter_map(|k| bvh.intersect(k, origin, dir).map(|(t, _)| (t, bvh.order[k])))
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                wrong += usize::from(got.map(|h| (h.t, h.triangle)) != brute);
                hits += usize::from(brute.is_some());
            }
        }
        (wrong, hits)
    }

    #[test]
    fn the_bvh_finds_what_brute_force_finds() {
        let bvh = Bvh::new(&crate::model::shipped_knot().unwrap());
        let (wrong, hits) = mismatches(&bvh, None);
        assert_eq!(wrong, 0);
        assert!(hits > 400, "{hits}");
        // Planted bug: the traversal skips one of the root's children.
        let Node::Inner { left, .. } = bvh.nodes[0] else { panic!("the root is a leaf") };
        let (wrong, _) = mismatches(&bvh, Some(left));
        assert!(wrong > 100, "skipping node {left} went unnoticed: {wrong} rays differ");
    }

    #[test]
    fn hits_interpolate_the_corners() {
        let v = |p: [f32; 3], n: [f32; 3], uv: [f32; 2]| crate::mesh::Vertex { position: p, normal: n, uv };
        let mesh = Mesh {
            vertices: vec![
                v([-1.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0]),
                v([1.0, -1.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0]),
                v([-1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0]),
            ],
            indices: vec![0, 1, 2],
        };
        let hit = Bvh::new(&mesh).cast(DVec3::new(0.0, -0.5, 2.0), DVec3::NEG_Z, |_| true).unwrap();
        assert_eq!(hit.t, 2.0);
        assert_eq!(hit.weights, [0.25, 0.5, 0.25]);
        let (n, uv) = Bvh::new(&mesh).attributes(&hit);
        assert_eq!((n, uv), (DVec3::new(0.5, 0.25, 0.25), [0.5, 0.25]));
        assert!(Bvh::new(&mesh).cast(DVec3::new(0.0, -0.5, 2.0), DVec3::NEG_Z, |t| t > 3.0).is_none());
    }
}
