//! A probed pixel as the plots show it, from what the GPU computed there: the window's
//! inspector and `shadelab plot --probe` make their plot points here.

use super::curves::lobe_angle_deg;
use super::model::PlotProbe;
use crate::gpu::GpuProbe;
use crate::scene::SpecularModel;

impl PlotProbe {
    /// `probe`, read in view `view` (whose specular model is `model`), labelled `label`;
    /// `None` where the pixel shows the background.
    pub fn from_gpu(label: String, view: usize, model: SpecularModel, probe: &GpuProbe) -> Option<PlotProbe> {
        probe.hit.then(|| PlotProbe {
            label,
            view,
            angle_deg: probe
                .lights
                .iter()
                .filter_map(|l| l.specular_cosine)
                .map(|c| lobe_angle_deg(model, f64::from(c)))
                .collect(),
            n_dot_v: f64::from(probe.n_dot_v),
            distances: probe.lights.iter().map(|l| f64::from(l.distance)).collect(),
            linear: probe.linear.map(f64::from),
        })
    }
}
