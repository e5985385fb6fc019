//! What specialising the shader buys: the render pass of the full lecture scene, of each
//! term off, of everything off, and of a flat colour on the same geometry.

use std::fmt::Write as _;

use crate::gpu::RenderError;
use crate::gpu::{PipelineMode, RenderTarget, Renderer, color_format};
use crate::presets;
use crate::scene::{AttenuationMode, Encode, Params, SpecularModel, TargetFormat};

use super::sweep::with;
use super::{median, time_frames};

/// What specialisation buys: the render pass of the full lecture scene, of each term off,
/// of everything off, and of a flat colour on the same geometry.
#[derive(Debug, Clone)]
pub struct Specialisation {
    pub rows: Vec<(String, f64)>,
    pub flat_ms: f64,
    pub general_full_ms: f64,
    pub general_off_ms: f64,
    pub width: u32,
    pub height: u32,
}

/// The lecture's floor with everything on, the camera looking down so the floor fills the
/// frame (fragment work dominates).
pub fn full_scene() -> Result<Params, RenderError> {
    let mut p = presets::load("gamma-on-quadratic")?;
    p.ambient = 0.05;
    p.rim.enabled = true;
    p.camera.pitch = 35.0;
    p.camera.target = [0.0, -0.5, 0.0];
    Ok(p)
}

pub fn specialisation(
    renderer: &mut Renderer,
    width: u32,
    height: u32,
    rounds: usize,
    frames: usize,
) -> Result<Specialisation, RenderError> {
    let full = full_scene()?;
    let off = |name: &str, f: &dyn Fn(&mut Params)| {
        let mut p = full.clone();
        f(&mut p);
        (name.to_owned(), p)
    };
    let everything_off = |p: &mut Params| {
        p.specular.model = SpecularModel::Off;
        p.diffuse = false;
        p.ambient = 0.0;
        p.rim.enabled = false;
        p.attenuation.mode = AttenuationMode::None;
        p.texture.source = None;
        p.output.encode = Encode::None;
    };
    let variants = vec![
        ("full".to_owned(), full.clone()),
        off("specular off", &|p| p.specular.model = SpecularModel::Off),
        off("diffuse off", &|p| p.diffuse = false),
        off("ambient off", &|p| p.ambient = 0.0),
        off("rim off", &|p| p.rim.enabled = false),
        off("attenuation off", &|p| p.attenuation.mode = AttenuationMode::None),
        off("texture off", &|p| p.texture.source = None),
        off("1 light of 4", &|p| p.lights.truncate(1)),
        off("output encode off", &|p| p.output.encode = Encode::None),
        off("everything off", &everything_off),
    ];
    let mut configs: Vec<(String, Params, PipelineMode)> =
        variants.into_iter().map(|(n, p)| (n, p, PipelineMode::Specialised)).collect();
    configs.push(("flat".into(), with(&full, everything_off), PipelineMode::Flat));
    configs.push(("general: full".into(), full.clone(), PipelineMode::General));
    configs.push(("general: everything off".into(), with(&full, everything_off), PipelineMode::General));
    let target = RenderTarget::new(renderer.device(), width, height, color_format(TargetFormat::Unorm));
    for (_, p, mode) in &configs {
        renderer.mode = *mode;
        time_frames(renderer, p, &target, 2)?;
    }
    let mut times = vec![Vec::new(); configs.len()];
    for _ in 0..rounds {
        for (i, (_, p, mode)) in configs.iter().enumerate() {
            renderer.mode = *mode;
            times[i].extend(time_frames(renderer, p, &target, frames)?);
        }
    }
    renderer.mode = PipelineMode::Specialised;
    let medians: Vec<f64> = times.iter().map(|t| median(t)).collect();
    let n = configs.len();
    Ok(Specialisation {
        rows: configs.iter().zip(&medians).take(n - 3).map(|((name, ..), ms)| (name.clone(), *ms)).collect(),
        flat_ms: medians[n - 3],
        general_full_ms: medians[n - 2],
        general_off_ms: medians[n - 1],
        width,
        height,
    })
}

impl Specialisation {
    pub fn table(&self) -> String {
        let mut s = format!(
            "Specialisation, render pass only, {}×{} (lecture floor, 4 lights, everything on):\n\n| variant | ms (median) | ÷ flat |\n|---|---:|---:|\n",
            self.width, self.height
        );
        for (name, ms) in &self.rows {
            let _ = writeln!(s, "| {name} | {ms:.3} | {:.3} |", ms / self.flat_ms);
        }
        let _ = writeln!(s, "| flat colour (same geometry) | {:.3} | 1.000 |", self.flat_ms);
        let full = self.rows.first().map_or(f64::NAN, |(_, ms)| *ms);
        let off = self.rows.iter().find(|(n, _)| n == "everything off").map_or(f64::NAN, |(_, ms)| *ms);
        let _ = writeln!(
            s,
            "\nspecialised ÷ general: full scene {:.3} ({:.3} ms vs {:.3} ms), everything off {:.3} ({:.3} vs {:.3} ms)",
            full / self.general_full_ms,
            full,
            self.general_full_ms,
            off / self.general_off_ms,
            off,
            self.general_off_ms
        );
        s
    }
}
