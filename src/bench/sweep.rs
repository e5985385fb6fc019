//! The sweep: its configurations, their errors against the f64 reference, and interleaved
//! timing rounds until the verdict is decided (see [`super::pareto`]).

use super::error::BenchError;
use crate::compare::{flip_mean, reference_stats};
use crate::gpu::RenderError;
use crate::gpu::{PipelineMode, RenderTarget, Renderer, color_format};
use crate::presets;
use crate::reference::{self, ReferenceImage, Sampling};
use crate::scene::{DEFAULT_QUALITY, Encode, Filtering, Lighting, Params, SphereDraw, TargetFormat, TextureSource};

use super::pareto::{Round, measure_and_judge};
use super::timing::time_frames;
use super::{Config, FLOOR_FLIP_BAR, REFERENCE_SUPERSAMPLES, Row, Sweep, check_size, code_errors};

pub(super) fn with(base: &Params, f: impl FnOnce(&mut Params)) -> Params {
    let mut p = base.clone();
    f(&mut p);
    p
}

/// The sphere group's scene: the default params.
pub fn sphere_base() -> Params {
    Params::default()
}

/// The floor group's scene: the textured floor with exact sRGB output.
pub fn floor_base() -> Result<Params, RenderError> {
    let mut p = presets::load("srgb-texture-on")?;
    p.texture.source = Some(TextureSource::Wood);
    p.output.encode = Encode::Srgb;
    Ok(p)
}

/// The sweep: sphere tessellation, per-vertex vs per-fragment, MSAA, output encoding and
/// fast pow on the default sphere; filtering, MSAA and tessellated per-vertex lighting on
/// the textured floor. `quick` keeps 9 of them.
pub fn configs(quick: bool) -> Result<Vec<Config>, RenderError> {
    let mut all = sphere_configs();
    all.extend(floor_configs()?);
    if quick {
        let keep = [
            // The analytic default between its neighbours: the mesh it replaced (faster at 32
            // segments, slower at 128, both less accurate) and itself at MSAA 4 (slower, more
            // accurate).
            "sphere-tess32",
            "sphere-tess128",
            "sphere-default",
            "sphere-analytic-msaa4",
            "sphere-pervertex-tess128",
            "sphere-fastpow",
            "floor-default",
            "floor-nomips",
            "floor-pervertex-sub16",
        ];
        all.retain(|c| keep.contains(&c.name.as_str()));
    }
    Ok(all)
}

fn config(name: &str, group: &'static str, params: Params) -> Config {
    Config {
        is_default: params.quality == DEFAULT_QUALITY && name.ends_with("default"),
        name: name.to_owned(),
        group,
        params,
    }
}

/// Tessellation of the mesh, the analytic sphere (the default), MSAA, per-vertex lighting, fast
/// pow and the output encodings on the sphere.
fn sphere_configs() -> Vec<Config> {
    let s = sphere_base();
    let mesh = with(&s, |p| p.quality.sphere = SphereDraw::Mesh);
    let analytic = with(&s, |p| p.quality.sphere = SphereDraw::Analytic);
    let c = |name: &str, params: Params| config(name, "sphere", params);
    let tess = |n: u32| with(&mesh, |p| p.scene.sphere_segments = n);
    let per_vertex = |n: u32| {
        with(&mesh, |p| {
            p.quality.lighting = Lighting::PerVertex;
            p.scene.sphere_segments = n;
        })
    };
    vec![
        c("sphere-tess16", tess(16)),
        c("sphere-tess32", tess(32)),
        c("sphere-tess64", tess(64)),
        c("sphere-tess96", tess(96)),
        c("sphere-tess128", tess(128)),
        c("sphere-tess256", tess(256)),
        // The default is the analytic sphere (no `sphere-analytic` twin: an identical row
        // would tie with it and could push it off the front by noise alone).
        c("sphere-default", s.clone()),
        c("sphere-analytic-msaa4", with(&analytic, |p| p.quality.msaa = 4)),
        c("sphere-msaa4", with(&mesh, |p| p.quality.msaa = 4)),
        c(
            "sphere-msaa4-tess256",
            with(&mesh, |p| {
                p.quality.msaa = 4;
                p.scene.sphere_segments = 256;
            }),
        ),
        c("sphere-pervertex-tess32", per_vertex(32)),
        c("sphere-pervertex-tess128", per_vertex(128)),
        c("sphere-pervertex-tess512", per_vertex(512)),
        c("sphere-fastpow", with(&s, |p| p.quality.fast_pow = true)),
        c("sphere-encode-pow22", with(&s, |p| p.output.encode = Encode::Pow)),
        c(
            "sphere-encode-hardware",
            with(&s, |p| {
                p.output.encode = Encode::None;
                p.output.target = TargetFormat::Srgb;
            }),
        ),
    ]
}

/// Filtering, MSAA and subdivided per-vertex lighting on the textured floor.
fn floor_configs() -> Result<Vec<Config>, RenderError> {
    let f = floor_base()?;
    let c = |name: &str, params: Params| config(name, "floor", params);
    let subdivided = |n: u32, lighting: Lighting| {
        with(&f, |p| {
            p.quality.lighting = lighting;
            p.scene.floor_subdivisions = n;
        })
    };
    Ok(vec![
        c("floor-default", f.clone()),
        c("floor-nomips", with(&f, |p| p.quality.filtering = Filtering::NoMips)),
        c("floor-anisotropic", with(&f, |p| p.quality.filtering = Filtering::Anisotropic)),
        c("floor-msaa4", with(&f, |p| p.quality.msaa = 4)),
        c("floor-pervertex-sub1", with(&f, |p| p.quality.lighting = Lighting::PerVertex)),
        c("floor-pervertex-sub16", subdivided(16, Lighting::PerVertex)),
        c("floor-pervertex-sub128", subdivided(128, Lighting::PerVertex)),
        c("floor-perfragment-sub128", subdivided(128, Lighting::PerFragment)),
    ])
}

/// The renderer that draws each configuration: one for all in `shadelab bench`; a test can
/// route one configuration to a planted (slow or wrong) shader.
pub trait Renderers {
    fn for_config(&mut self, config: &Config) -> &mut Renderer;
}

impl Renderers for Renderer {
    fn for_config(&mut self, _: &Config) -> &mut Renderer {
        self
    }
}

/// Runs the sweep (see [`configs`]) at `width × height`.
pub fn sweep(
    renderer: &mut Renderer,
    quick: bool,
    width: u32,
    height: u32,
    rounds: usize,
    frames: usize,
) -> Result<Sweep, BenchError> {
    sweep_configs(renderer, configs(quick)?, width, height, rounds, frames)
}

/// Measures `configs`: errors first (deterministic), then timing rounds, interleaved, until
/// the verdict is decided. Refuses a size one render target cannot hold before any work.
pub fn sweep_configs(
    renderers: &mut impl Renderers,
    configs: Vec<Config>,
    width: u32,
    height: u32,
    rounds: usize,
    frames: usize,
) -> Result<Sweep, BenchError> {
    let first = configs.first().ok_or(BenchError::EmptySweep)?;
    check_size(renderers.for_config(first).device(), width, height)?;
    let mut rows = Vec::with_capacity(configs.len());
    let mut references: Vec<(&'static str, ReferenceImage)> = Vec::new();
    for config in configs {
        let index = match references.iter().position(|(g, _)| *g == config.group) {
            Some(i) => i,
            None => {
                // The truth is the group's default params, exactly: what every knob approximates.
                let base = if config.group == "floor" { floor_base()? } else { sphere_base() };
                let r = reference::render(&base, width, height, Sampling::Supersampled(REFERENCE_SUPERSAMPLES))?;
                references.push((config.group, r));
                references.len() - 1
            }
        };
        rows.push(measure_errors(renderers, config, &references[index].1, width, height)?);
    }
    let mut targets = Targets::default();
    let configs: Vec<Config> = rows.iter().map(|r| r.config.clone()).collect();
    // Warm-up: compile pipelines, upload meshes and textures.
    for c in &configs {
        let target = targets.get(renderers.for_config(c).device(), c, width, height);
        let renderer = renderers.for_config(c);
        renderer.mode = PipelineMode::Specialised;
        time_frames(renderer, &c.params, target, 2)?;
    }
    let judged = measure_and_judge(&mut rows, rounds, || -> Result<Round, RenderError> {
        // Frame by frame across the configurations: a burst of load on this shared machine
        // then lands on all of them alike instead of on one configuration's whole batch.
        let mut round: Round = vec![Vec::with_capacity(frames); configs.len()];
        for _ in 0..frames {
            for (times, c) in round.iter_mut().zip(&configs) {
                let target = targets.get(renderers.for_config(c).device(), c, width, height);
                times.extend(time_frames(renderers.for_config(c), &c.params, target, 1)?);
            }
        }
        Ok(round)
    })?;
    Ok(Sweep {
        rows,
        noise_margin: judged.noise_margin,
        rounds_measured: judged.rounds_measured,
        rounds_judged: judged.rounds_judged,
        width,
        height,
    })
}

/// A row with the configuration's errors against `reference` (timings still to come).
fn measure_errors(
    renderers: &mut impl Renderers,
    config: Config,
    reference: &ReferenceImage,
    width: u32,
    height: u32,
) -> Result<Row, RenderError> {
    let renderer = renderers.for_config(&config);
    renderer.mode = PipelineMode::Specialised;
    let image = renderer.render_image(&config.params, width, height)?;
    let expected = reference.to_rgba();
    let (mean, max, over1) = code_errors(&image, &expected);
    let flip = flip_mean(&image, &expected)?;
    let meets_bar = match (config.is_default, config.group) {
        (false, _) => None,
        (true, "floor") => Some(flip <= FLOOR_FLIP_BAR),
        (true, _) => {
            let s = reference_stats(&image, reference, 2)?;
            Some(s.fraction_within_1() >= 0.999 && s.over_2 == 0 && s.excluded_fraction() <= 0.10)
        }
    };
    Ok(Row {
        config,
        frame_ms: f64::NAN,
        spread: 0.0,
        ratio_to_fastest: f64::NAN,
        mean_code_err: mean,
        max_code_err: max,
        pct_over_1: over1,
        flip_mean: flip,
        pareto: false,
        meets_bar,
    })
}

/// Render targets shared by the configurations with the same format and sample count (each
/// timed frame is waited for, so they never overlap): three at most, whatever the sweep.
#[derive(Default)]
struct Targets(Vec<RenderTarget>);

impl Targets {
    fn get(&mut self, device: &wgpu::Device, c: &Config, width: u32, height: u32) -> &RenderTarget {
        let format = color_format(c.params.output.target);
        let samples = c.params.quality.msaa;
        let index = match self.0.iter().position(|t| t.format == format && t.samples == samples) {
            Some(i) => i,
            None => {
                self.0.push(RenderTarget::with_samples(device, width, height, format, samples));
                self.0.len() - 1
            }
        };
        &self.0[index]
    }
}
