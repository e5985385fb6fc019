//! What the inspector shows of one pixel: its inputs, the three columns, the tolerance they
//! are held to. Data only, below everything that computes or prints it.

use serde::Serialize;

use crate::scene::{BACKGROUND_CODE, Params};

/// A colour `[r, g, b]` or a vector `[x, y, z]`, as in the JSON.
pub type Vec3 = [f64; 3];

/// What covers the pixel centre.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SurfaceKind {
    Sphere,
    Floor,
    /// A model's triangles (the shipped knot or a file).
    Model,
    Background,
}

/// One light's inputs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InputLight {
    /// Unit vector to the light.
    pub l: Vec3,
    pub distance: f64,
    /// Before any clamp.
    pub n_dot_l: f64,
    /// The specular model's cosine before any clamp: `n_dot_h` for Blinn-Phong, `r_dot_v`
    /// for Phong (the other is `null`, both with specular off).
    pub n_dot_h: Option<f64>,
    pub r_dot_v: Option<f64>,
}

/// The inputs of the shading at the pixel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Inputs {
    pub position: Vec3,
    /// The unit normal the terms use (after normalising the interpolated one).
    pub normal: Vec3,
    /// Unit vector to the eye, and `n·v` before any clamp.
    pub view: Vec3,
    pub n_dot_v: f64,
    pub uv: [f64; 2],
    /// The filtered texel before and after the shader's decode; `null` untextured.
    pub texel_raw: Option<Vec3>,
    pub texel_decoded: Option<Vec3>,
    /// The filtered specular map's value (red channel after its format's decode) that scales
    /// the specular term; `null` without a map.
    pub specular_map: Option<f64>,
    /// Empty where cel replaces the lighting, or (GPU) per-vertex lighting interpolates it.
    pub lights: Vec<InputLight>,
}

/// One light's terms.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ColumnLight {
    /// As they enter the sum: after light colour, intensity, attenuation (diffuse also after
    /// the material colour), linear light.
    pub diffuse: Vec3,
    pub specular: Vec3,
    pub attenuation: f64,
}

/// One column of the table: the terms as one source computed them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Column {
    /// This column's own inputs; the GPU's are the top-level `inputs` (not repeated here).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Inputs>,
    /// Totals over the lights, linear light, as they enter the sum; `null` where the scene
    /// does not have the term.
    pub ambient: Option<Vec3>,
    pub diffuse: Option<Vec3>,
    pub specular: Option<Vec3>,
    pub rim: Option<Vec3>,
    /// The cel colour and band (1..=bands; 0 facing away) where cel replaces the lighting.
    pub cel: Option<Vec3>,
    pub cel_band: Option<f64>,
    pub lights: Vec<ColumnLight>,
    /// The sum (or the cel colour plus rim) before the output encode; `null` on the
    /// background, which no fragment shades.
    pub linear: Option<Vec3>,
    /// After the output encode, before the target's clamp (0..1 unless clipped).
    pub encoded: Option<Vec3>,
    /// The three 8-bit codes the target stores.
    pub code: [u8; 3],
    pub flags: Vec<String>,
}

/// One probed pixel in three columns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Inspection {
    /// 0-based from the top-left, and the image size.
    pub pixel: [u32; 2],
    pub size: [u32; 2],
    pub surface: SurfaceKind,
    /// Which MSAA sample the GPU column is from (`null` at MSAA 1).
    pub sample: Option<u32>,
    /// The GPU's interpolated inputs (`null` on the background): what `f64_at_gpu_inputs`
    /// starts from.
    pub inputs: Option<Inputs>,
    pub gpu: Column,
    /// `null` on the background.
    pub f64_at_gpu_inputs: Option<Column>,
    /// `null` where the exact ray misses.
    pub f64_exact: Option<Column>,
    pub tolerance: Tolerance,
    /// What makes a column differ by design (per-vertex lighting, fast pow, MSAA).
    pub notes: Vec<String>,
}

/// Largest differences, per kind of value (the same fields measure and bound).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Bounds {
    /// Unit vectors n, v and l, per component.
    pub direction: f64,
    /// Light distance, relative.
    pub distance: f64,
    /// n·v, n·l and the specular cosine (n·h or r·v), before clamps.
    pub cosine: f64,
    /// Attenuation factor, relative.
    pub attenuation: f64,
    /// Every term and per-light term, linear light, per channel.
    pub term: f64,
    pub linear: f64,
    /// After the output encode, per channel.
    pub encoded: f64,
    /// Stored 8-bit code, per channel.
    pub code: f64,
}

/// The tolerance of the GPU-vs-f64 columns, as the JSON's `tolerance` object.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerance {
    /// The device whose measurements set the bounds.
    pub device: &'static str,
    /// GPU against `f64_at_gpu_inputs`, outside step edges within float error (cel band
    /// edges, Phong's cut-off: there either side is right).
    #[serde(flatten)]
    pub at_gpu_inputs: Bounds,
    /// GPU `code` against `f64_exact`'s, more than 2 pixels from a silhouette, and at
    /// internal edges on either side (the GPU-vs-reference bar).
    pub code_vs_exact: u8,
}

/// The output encode of a linear colour and the codes the target stores, as the shader and
/// the target do (`shading::encode_output`, `shading::store_code`).
pub(super) fn encode_and_store(params: &Params, linear: glam::DVec3) -> (glam::DVec3, [u8; 3]) {
    let o = &params.output;
    let target = match o.target {
        crate::scene::TargetFormat::Unorm => crate::scene::TextureFormat::Unorm,
        crate::scene::TargetFormat::Srgb => crate::scene::TextureFormat::Srgb,
    };
    let encoded = crate::shading::encode_output(linear, o.encode, o.gamma);
    (encoded, encoded.to_array().map(|c| crate::shading::store_code(c, target)))
}

/// The clear colour's codes: the background is no fragment's output.
pub(super) const BACKGROUND: [u8; 3] = [BACKGROUND_CODE; 3];
