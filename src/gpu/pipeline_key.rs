//! The key that names one pipeline: which specialisation, target and entry points. A leaf, so
//! a view's slot can keep the keys it drew with (a live reload compiles those first).

use super::specialise::{DebugOutput, Features, TermOutput};
use crate::scene::{Lighting, Quality};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(super) struct PipelineKey {
    pub(super) features: Features,
    pub(super) per_vertex: bool,
    pub(super) fast_pow: bool,
    pub(super) format: wgpu::TextureFormat,
    pub(super) samples: u32,
    pub(super) flat: bool,
    pub(super) debug: DebugOutput,
    /// The probe variant (`fs_probe`, PROBE = true) of the same specialisation.
    pub(super) probe: bool,
    pub(super) term: TermOutput,
    /// The analytic sphere's pipelines (`shaders/sphere.wgsl`), never a flat one.
    pub(super) analytic: bool,
}

impl PipelineKey {
    pub(super) fn constants(&self) -> Vec<(&'static str, f64)> {
        let quality = Quality {
            lighting: if self.per_vertex { Lighting::PerVertex } else { Lighting::PerFragment },
            fast_pow: self.fast_pow,
            ..Quality::default()
        };
        let mut constants = self.features.constants(&quality);
        constants.push(("DEBUG_OUTPUT", f64::from(self.debug as u32)));
        constants.push(("TERM_OUTPUT", f64::from(self.term as u32)));
        if self.probe {
            constants.push(("PROBE", 1.0));
            constants.push(("TARGET_SRGB", if self.format.is_srgb() { 1.0 } else { 0.0 }));
        }
        if self.analytic {
            constants.push(("ANALYTIC_SPHERE", 1.0));
            constants.push(("SPHERE_SAMPLES", f64::from(self.samples)));
        }
        constants
    }
}
