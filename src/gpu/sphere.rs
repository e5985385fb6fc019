//! The analytic sphere's side of the renderer (`shaders/sphere.wgsl`): which views it draws,
//! its instance data (centre and radius per sphere) and its pipeline's entry points.

use glam::DVec3;

use super::view::View;
use crate::scene::{Camera, Lighting, Object, Params, ROW_CENTRES, ROW_RADIUS, SphereDraw};

pub(super) const VERTEX_ENTRY: &str = "vs_sphere";
/// The quad's two triangles, per sphere.
pub(super) const QUAD_VERTICES: u32 = 6;

/// One instance per sphere: centre and radius.
pub(super) const INSTANCE_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: 16,
    step_mode: wgpu::VertexStepMode::Instance,
    attributes: &[wgpu::VertexAttribute { format: wgpu::VertexFormat::Float32x4, offset: 0, shader_location: 0 }],
};

pub(super) fn fragment_entry(term: bool, probe: bool) -> &'static str {
    match (probe, term) {
        (true, _) => "fs_sphere_probe",
        (false, true) => "fs_sphere_term",
        (false, false) => "fs_sphere",
    }
}

/// The sphere (instance) the probe draws at `pixel` of `view`'s target: in f64, the nearest
/// one the ray through the pixel (at its sample 0 under MSAA, the probe's sample) hits, else
/// the one it passes closest to within 5 % of the radius (where the f32 ray test in the
/// shader may still hit); the shader's own ray test then decides.
pub(super) fn visible_sphere(view: &View<'_>, pixel: [u32; 2]) -> Option<u32> {
    let spheres = spheres(&view.params.scene.object)?;
    let (w, h) = (view.target.width, view.target.height);
    let inverse = super::clip_from_world(view.camera, view.tile, w, h).inverse();
    // Vulkan's standard sample 0, from the pixel centre (`SAMPLE_OFFSETS` in sphere.wgsl).
    let (ox, oy) = if view.target.samples > 1 { (-0.125, -0.375) } else { (0.0, 0.0) };
    let x = 2.0 * (f64::from(pixel[0]) + 0.5 + ox) / f64::from(w) - 1.0;
    let y = 1.0 - 2.0 * (f64::from(pixel[1]) + 0.5 + oy) / f64::from(h);
    let eye = view.camera.eye();
    let dir = (inverse.project_point3(DVec3::new(x, y, 1.0)) - eye).normalize_or_zero();
    // (missed, t or closeness, index): hits first, nearest first.
    let mut best: Option<(bool, f64, u32)> = None;
    for (i, s) in spheres.iter().enumerate() {
        let from_centre = eye - DVec3::new(s[0], s[1], s[2]);
        let along = -from_centre.dot(dir);
        let miss = from_centre + along * dir;
        let h2 = s[3] * s[3] - miss.length_squared();
        let candidate =
            if h2 >= 0.0 { (false, along - h2.sqrt(), i as u32) } else { (true, miss.length() / s[3], i as u32) };
        let near = !candidate.0 || candidate.1 <= 1.05;
        if along > 0.0 && near && best.is_none_or(|b| (candidate.0, candidate.1) < (b.0, b.1)) {
            best = Some(candidate);
        }
    }
    best.map(|(_, _, i)| i)
}

/// The spheres of `object` as centre and radius (the mesh's and the reference's), `None`
/// for an object that is not made of spheres.
pub fn spheres(object: &Object) -> Option<Vec<[f64; 4]>> {
    match object {
        Object::Sphere => Some(vec![[0.0, 0.0, 0.0, 1.0]]),
        Object::Spheres => Some(ROW_CENTRES.iter().map(|&x| [x, 0.0, 0.0, ROW_RADIUS]).collect()),
        Object::Floor | Object::TorusKnot | Object::Model(_) => None,
    }
}

/// Whether `params` ask for the analytic sphere and it can shade them: spheres lit per
/// fragment (Gouraud needs vertices, so per-vertex lighting keeps the mesh).
pub(super) fn wanted(params: &Params) -> bool {
    params.quality.sphere == SphereDraw::Analytic
        && params.quality.lighting == Lighting::PerFragment
        && spheres(&params.scene.object).is_some()
}

/// Whether every sphere lies wholly between the near and far planes (1% inside them): then
/// each quad's needed part is too (`vs_sphere`). A camera at or inside a sphere, or one whose
/// near plane cuts it, gets the mesh, which the near plane clips as it always did.
pub fn in_front(camera: &Camera, spheres: &[[f64; 4]]) -> bool {
    let view = camera.view_from_world();
    spheres.iter().all(|s| {
        let depth = -view.transform_point3(DVec3::new(s[0], s[1], s[2])).z;
        depth - s[3] > camera.near * 1.01 && depth + s[3] < camera.far * 0.99
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_camera_at_or_inside_a_sphere_gets_the_mesh() {
        let unit = spheres(&Object::Sphere).unwrap_or_default();
        let at = |distance: f64| Camera { distance, ..Camera::default() };
        assert!(in_front(&at(3.0), &unit));
        assert!(!in_front(&at(1.05), &unit), "the near plane (0.1) cuts the sphere");
        assert!(!in_front(&at(0.5), &unit), "inside");
        assert!(!in_front(&Camera { far: 3.5, ..at(3.0) }, &unit), "the far plane cuts it");
        let row = spheres(&Object::Spheres).unwrap_or_default();
        assert_eq!(row.len(), 3);
        assert!(in_front(&at(3.0), &row));
        assert!(spheres(&Object::Floor).is_none());
    }
}
