//! Inspecting one pixel: the three columns computed from the GPU's probe and the f64 rays.

use super::types::{Inspection, SurfaceKind, Tolerance};
use super::{columns, table};
use crate::gpu::GpuProbe;
use crate::gpu::RenderError;
use crate::reference::exact::ExactRays;
use crate::scene::{Object, Params};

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
