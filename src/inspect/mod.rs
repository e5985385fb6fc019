//! The pixel inspector: why one pixel has its colour, in three columns — the GPU's f32 (a
//! [`GpuProbe`] written by the probe variant of the scene shader, never recomputed here),
//! the f64 formula at the GPU's interpolated inputs (arithmetic error), and the f64
//! reference along the exact ray through the pixel centre (interpolation and tessellation
//! error). No egui and no wgpu here: `shadelab inspect` prints an [`Inspection`] as a table
//! or JSON, and the window's inspector panel draws the same value.

mod columns;
mod flags;
pub mod table;
pub mod tolerance;

use serde::Serialize;

use crate::error::RenderError;
use crate::gpu::GpuProbe;
use crate::reference::exact::ExactRays;
use crate::scene::{BACKGROUND_CODE, Object, Params};

pub use flags::{PHONG_CUT_OFF, STEP_EDGE_RELATIVE, UNGATED};
pub use tolerance::Tolerance;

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

/// The inspection of pixel `gpu.pixel` of a `width × height` image of `params`, from the
/// GPU's probe of it. The exact ray is cast here (one ray, but the texture is loaded).
pub fn inspect(params: &Params, width: u32, height: u32, gpu: &GpuProbe) -> Result<Inspection, RenderError> {
    inspect_with(&ExactRays::new(params, width, height)?, gpu)
}

/// [`inspect`] with the exact rays (params, size, loaded texture) already set up.
pub fn inspect_with(rays: &ExactRays, gpu: &GpuProbe) -> Result<Inspection, RenderError> {
    let (params, (width, height)) = (rays.params(), rays.size());
    let [x, y] = gpu.pixel;
    let exact = rays.pixel(x, y)?;
    let surface = if gpu.hit {
        match params.scene.object {
            Object::Sphere | Object::Spheres => SurfaceKind::Sphere,
            Object::Floor => SurfaceKind::Floor,
            Object::TorusKnot | Object::Model(_) => SurfaceKind::Model,
        }
    } else {
        SurfaceKind::Background
    };
    let (inputs, gpu_column) = columns::from_probe(params, gpu);
    let at_gpu_inputs = gpu.hit.then(|| columns::at_gpu_inputs(params, gpu));
    let f64_exact = exact.map(|hit| columns::exact(params, &hit));
    Ok(Inspection {
        pixel: [x, y],
        size: [width, height],
        surface,
        sample: gpu.sample,
        inputs,
        gpu: gpu_column,
        f64_at_gpu_inputs: at_gpu_inputs,
        f64_exact,
        tolerance: Tolerance::MEASURED,
        notes: notes(params, gpu),
    })
}

/// The window's data path: per view, exact rays kept between frames (the texture loaded
/// once), and the inspections of that view's probes (from `InspectReadback::try_take`).
#[derive(Debug, Default)]
pub struct Inspector {
    views: Vec<ExactRays>,
}

impl Inspector {
    /// One `Vec<Inspection>` per view, in the probes' order; `views[v]` is view v's params
    /// and its probes, all at one image size. Cheap: one exact ray per probe, and a texture
    /// load only when a view's texture params change.
    pub fn inspect(
        &mut self,
        views: &[(&Params, &[GpuProbe])],
        width: u32,
        height: u32,
    ) -> Result<Vec<Vec<Inspection>>, RenderError> {
        self.views.truncate(views.len());
        let mut out = Vec::with_capacity(views.len());
        for (v, (params, probes)) in views.iter().enumerate() {
            match self.views.get_mut(v) {
                Some(rays) => rays.update(params, width, height)?,
                None => self.views.push(ExactRays::new(params, width, height)?),
            }
            let rays = &self.views[v];
            out.push(probes.iter().map(|g| inspect_with(rays, g)).collect::<Result<Vec<_>, _>>()?);
        }
        Ok(out)
    }
}

/// Why the columns may differ by more than the tolerance, by the user's choice.
fn notes(params: &Params, gpu: &GpuProbe) -> Vec<String> {
    let q = &params.quality;
    let mut notes = Vec::new();
    if q.lighting == crate::scene::Lighting::PerVertex {
        notes.push(
            "per-vertex lighting: the GPU interpolates the lighting across triangles; \
             the f64 columns light the pixel itself"
                .into(),
        );
    }
    if q.fast_pow {
        notes.push("fast pow: the GPU's specular uses exp(−n(1 − x)); the f64 columns the exact pow".into());
    }
    if let Some(s) = gpu.sample {
        notes.push(format!(
            "MSAA {}: the GPU column is sample {s}; the displayed pixel is the resolve of all samples",
            q.msaa
        ));
    }
    notes
}

/// The output encode of a linear colour and the codes the target stores, as the shader and
/// the target do (`shading::encode_output`, `shading::store_code`).
fn encode_and_store(params: &Params, linear: glam::DVec3) -> (glam::DVec3, [u8; 3]) {
    let o = &params.output;
    let target = match o.target {
        crate::scene::TargetFormat::Unorm => crate::scene::TextureFormat::Unorm,
        crate::scene::TargetFormat::Srgb => crate::scene::TextureFormat::Srgb,
    };
    let encoded = crate::shading::encode_output(linear, o.encode, o.gamma);
    (encoded, encoded.to_array().map(|c| crate::shading::store_code(c, target)))
}

/// The clear colour's codes: the background is no fragment's output.
const BACKGROUND: [u8; 3] = [BACKGROUND_CODE; 3];

impl Inspection {
    /// JSON, one object (documented in README, "Inspecting a pixel").
    pub fn to_json(&self) -> String {
        // Plain data with string keys: serialising cannot fail; NaN becomes null.
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// The readable table: rows = inputs and terms, columns GPU f32 | f64 at GPU inputs |
    /// f64 exact, then the flags.
    pub fn to_table(&self) -> String {
        table::render(self)
    }
}

#[cfg(test)]
mod tests;
