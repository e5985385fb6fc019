//! How spheres are drawn: a quality knob of [`super::Quality`].

use serde::{Deserialize, Serialize};

/// How the sphere objects (`Sphere`, `Spheres`) are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum SphereDraw {
    /// The tessellated UV sphere (`scene.sphere_segments`).
    #[default]
    Mesh,
    /// Ray-cast per fragment over a quad bounding the perspective silhouette (`shaders/sphere.wgsl`):
    /// exact silhouette, normal and depth. Per-vertex lighting, the pixel probe and a camera
    /// inside or at the near plane of a sphere's bounding quad fall back to the mesh.
    Analytic,
}
