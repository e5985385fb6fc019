//! Vertex normals for meshes that have none.

/// Angle-weighted vertex normals (Thürmer and Wüthrich): each triangle adds its unit face
/// normal times its corner's angle. Vertices at the same position (a UV seam splits them)
/// share one normal, so a seam stays smooth; a vertex of only degenerate triangles gets 0.
pub fn angle_weighted_normals(positions: &[[f32; 3]], indices: &[u32]) -> Vec<[f32; 3]> {
    use glam::DVec3;
    use std::collections::HashMap;
    let at = |i: u32| DVec3::from(positions[i as usize].map(f64::from));
    // Welded by exact position (bit pattern; -0 and 0 are one point).
    let key = |p: [f32; 3]| p.map(|x| (x + 0.0).to_bits());
    let mut welded: HashMap<[u32; 3], DVec3> = HashMap::new();
    for t in indices.chunks_exact(3) {
        let (a, b, c) = (at(t[0]), at(t[1]), at(t[2]));
        let face = (b - a).cross(c - a).normalize_or_zero();
        if face == DVec3::ZERO {
            continue;
        }
        for (i, p, q, r) in [(t[0], a, b, c), (t[1], b, c, a), (t[2], c, a, b)] {
            let angle = (q - p).normalize_or_zero().dot((r - p).normalize_or_zero()).clamp(-1.0, 1.0).acos();
            *welded.entry(key(positions[i as usize])).or_default() += angle * face;
        }
    }
    positions
        .iter()
        .map(|p| welded.get(&key(*p)).map_or(DVec3::ZERO, |n| n.normalize_or_zero()).as_vec3().to_array())
        .collect()
}
