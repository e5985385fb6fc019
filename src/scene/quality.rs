//! How spheres are drawn: a quality knob of [`super::Quality`].

use serde::{Deserialize, Serialize};

/// How the sphere objects (`Sphere`, `Spheres`) are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum SphereDraw {
    /// The tessellated UV sphere (`scene.sphere_segments`).
    Mesh,
    /// Ray-cast per fragment over a quad bounding the perspective silhouette (`shaders/sphere.wgsl`):
    /// exact silhouette, normal and depth. Per-vertex lighting and a camera at or inside a
    /// sphere (or a near or far plane cutting one) fall back to the mesh. The default
    /// (`DEFAULT_QUALITY`): faster and more accurate than the 128-segment mesh.
    #[default]
    Analytic,
}
