//! `shadelab bench`: run time against error for the knobs that trade one for the other, and
//! what specialising the shader buys. Timings are medians of render passes alone (submit to
//! completion, no readback), interleaved across configurations so drift hits all alike.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use image::RgbaImage;

use crate::compare::{flip_mean, reference_stats};
use crate::error::RenderError;
use crate::gpu::{PipelineMode, RenderTarget, Renderer, Tile, color_format};
use crate::presets;
use crate::reference::{self, Sampling};
use crate::scene::{
    AttenuationMode, DEFAULT_QUALITY, Encode, Filtering, Lighting, Params, SpecularModel, TargetFormat, TextureSource,
};

/// Rays per pixel side of the reference the errors are measured against.
pub const REFERENCE_SUPERSAMPLES: u32 = 4;
/// Mean FLIP bar of the textured floor (the core accuracy bar, bounded by lavapipe).
pub const FLOOR_FLIP_BAR: f64 = 0.008;
/// Error differences below this (code values) are ties: errors are deterministic.
pub const ERROR_EPSILON: f64 = 0.005;

/// One configuration of the sweep.
#[derive(Debug, Clone)]
pub struct Config {
    pub name: String,
    /// Configurations are compared within their group (same scene, same reference).
    pub group: &'static str,
    pub params: Params,
    pub is_default: bool,
}

/// A configuration's measurements.
#[derive(Debug, Clone)]
pub struct Row {
    pub config: Config,
    /// Median render-pass time in milliseconds.
    pub frame_ms: f64,
    /// Relative spread of the per-round medians: (max − min) / median.
    pub spread: f64,
    pub ratio_to_fastest: f64,
    pub mean_code_err: f64,
    pub max_code_err: u8,
    pub pct_over_1: f64,
    pub flip_mean: f64,
    pub pareto: bool,
    /// For default rows: whether they meet the core accuracy bar.
    pub meets_bar: Option<bool>,
}

#[derive(Debug, Clone)]
pub struct Sweep {
    pub rows: Vec<Row>,
    /// The run-to-run spread used as the Pareto noise margin.
    pub noise_margin: f64,
    pub width: u32,
    pub height: u32,
}

fn with(base: &Params, f: impl FnOnce(&mut Params)) -> Params {
    let mut p = base.clone();
    f(&mut p);
    p
}

fn sphere_base() -> Params {
    Params::default()
}

fn floor_base() -> Result<Params, RenderError> {
    let mut p = presets::load("srgb-texture-on")?;
    p.texture.source = Some(TextureSource::Wood);
    p.output.encode = Encode::Srgb;
    Ok(p)
}

/// The sweep: sphere tessellation, per-vertex vs per-fragment, MSAA, output encoding and
/// fast pow on the default sphere; filtering, MSAA and tessellated per-vertex lighting on
/// the textured floor. `quick` keeps 9 of them.
pub fn configs(quick: bool) -> Result<Vec<Config>, RenderError> {
    let s = sphere_base();
    let f = floor_base()?;
    let c = |name: &str, group, params: Params| Config {
        is_default: params.quality == DEFAULT_QUALITY && name.ends_with("default"),
        name: name.to_owned(),
        group,
        params,
    };
    let tess = |n: u32| with(&s, |p| p.scene.sphere_segments = n);
    let mut all = vec![
        c("sphere-tess16", "sphere", tess(16)),
        c("sphere-tess32", "sphere", tess(32)),
        c("sphere-tess64", "sphere", tess(64)),
        c("sphere-tess96", "sphere", tess(96)),
        c("sphere-default", "sphere", s.clone()),
        c("sphere-tess256", "sphere", tess(256)),
        c("sphere-msaa4", "sphere", with(&s, |p| p.quality.msaa = 4)),
        c(
            "sphere-msaa4-tess256",
            "sphere",
            with(&s, |p| {
                p.quality.msaa = 4;
                p.scene.sphere_segments = 256;
            }),
        ),
        c(
            "sphere-pervertex-tess32",
            "sphere",
            with(&s, |p| {
                p.quality.lighting = Lighting::PerVertex;
                p.scene.sphere_segments = 32;
            }),
        ),
        c("sphere-pervertex-tess128", "sphere", with(&s, |p| p.quality.lighting = Lighting::PerVertex)),
        c(
            "sphere-pervertex-tess512",
            "sphere",
            with(&s, |p| {
                p.quality.lighting = Lighting::PerVertex;
                p.scene.sphere_segments = 512;
            }),
        ),
        c("sphere-fastpow", "sphere", with(&s, |p| p.quality.fast_pow = true)),
        c("sphere-encode-pow22", "sphere", with(&s, |p| p.output.encode = Encode::Pow)),
        c(
            "sphere-encode-hardware",
            "sphere",
            with(&s, |p| {
                p.output.encode = Encode::None;
                p.output.target = TargetFormat::Srgb;
            }),
        ),
        c("floor-default", "floor", f.clone()),
        c("floor-nomips", "floor", with(&f, |p| p.quality.filtering = Filtering::NoMips)),
        c("floor-anisotropic", "floor", with(&f, |p| p.quality.filtering = Filtering::Anisotropic)),
        c("floor-msaa4", "floor", with(&f, |p| p.quality.msaa = 4)),
        c("floor-pervertex-sub1", "floor", with(&f, |p| p.quality.lighting = Lighting::PerVertex)),
        c(
            "floor-pervertex-sub16",
            "floor",
            with(&f, |p| {
                p.quality.lighting = Lighting::PerVertex;
                p.scene.floor_subdivisions = 16;
            }),
        ),
        c(
            "floor-pervertex-sub128",
            "floor",
            with(&f, |p| {
                p.quality.lighting = Lighting::PerVertex;
                p.scene.floor_subdivisions = 128;
            }),
        ),
        c("floor-perfragment-sub128", "floor", with(&f, |p| p.scene.floor_subdivisions = 128)),
    ];
    if quick {
        let keep = [
            "sphere-tess32",
            "sphere-default",
            "sphere-msaa4",
            "sphere-pervertex-tess128",
            "sphere-fastpow",
            "sphere-encode-pow22",
            "floor-default",
            "floor-nomips",
            "floor-pervertex-sub16",
        ];
        all.retain(|c| keep.contains(&c.name.as_str()));
    }
    Ok(all)
}

/// How render passes are timed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clock {
    /// GPU timestamps written at the start and end of the pass.
    GpuTimestamps,
    /// Wall time around a submit that is waited for.
    WallTime,
}

impl Clock {
    pub fn of(device: &wgpu::Device) -> Self {
        if device.features().contains(wgpu::Features::TIMESTAMP_QUERY) { Clock::GpuTimestamps } else { Clock::WallTime }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Clock::GpuTimestamps => "GPU timestamp queries around the render pass",
            Clock::WallTime => "wall time around a synchronised submit (no timestamp queries on this adapter)",
        }
    }
}

/// Times `frames` render passes of `params` into `target`, returning each in milliseconds:
/// GPU timestamps where the adapter has them, else wall time around a waited-for submit.
pub fn time_frames(
    renderer: &mut Renderer,
    params: &Params,
    target: &RenderTarget,
    frames: usize,
) -> Result<Vec<f64>, RenderError> {
    let device = renderer.device().clone();
    let queue = renderer.queue().clone();
    let clock = Clock::of(&device);
    let query = (clock == Clock::GpuTimestamps).then(|| {
        let set = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("shadelab bench"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let resolve = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamps"),
            size: 16,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let read = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamps readback"),
            size: 16,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        (set, resolve, read)
    });
    renderer.timestamps = query.as_ref().map(|(set, ..)| set.clone());
    let period_ms = f64::from(queue.get_timestamp_period()) * 1e-6;
    let mut times = Vec::with_capacity(frames);
    let result = (|| {
        for _ in 0..frames {
            let mut encoder = device.create_command_encoder(&Default::default());
            renderer.encode(&mut encoder, params, target, Tile::whole(target.width, target.height))?;
            if let Some((set, resolve, read)) = &query {
                encoder.resolve_query_set(set, 0..2, resolve, 0);
                encoder.copy_buffer_to_buffer(resolve, 0, read, 0, 16);
            }
            let commands = encoder.finish();
            let start = Instant::now();
            let index = queue.submit([commands]);
            device
                .poll(wgpu::PollType::Wait { submission_index: Some(index), timeout: None })
                .map_err(|e| RenderError::Readback(e.to_string()))?;
            let wall = start.elapsed().as_secs_f64() * 1e3;
            match &query {
                Some((_, _, read)) => {
                    let slice = read.slice(..);
                    slice.map_async(wgpu::MapMode::Read, |_| {});
                    device
                        .poll(wgpu::PollType::wait_indefinitely())
                        .map_err(|e| RenderError::Readback(e.to_string()))?;
                    let ticks: [u64; 2] = {
                        let view = slice.get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?;
                        let t: &[u64] = bytemuck::cast_slice(&view);
                        [t[0], t[1]]
                    };
                    read.unmap();
                    times.push(ticks[1].saturating_sub(ticks[0]) as f64 * period_ms);
                }
                None => times.push(wall),
            }
        }
        Ok(())
    })();
    renderer.timestamps = None;
    result.map(|()| times)
}

pub fn median(values: &[f64]) -> f64 {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

/// All frame times of a configuration, and the median of each round.
type Timings = (Vec<f64>, Vec<f64>);

/// Times every configuration in interleaved rounds; returns per-config all frames and
/// per-round medians.
fn time_configs(
    renderer: &mut Renderer,
    configs: &[Config],
    width: u32,
    height: u32,
    rounds: usize,
    frames: usize,
) -> Result<Vec<Timings>, RenderError> {
    let targets: Vec<RenderTarget> = configs
        .iter()
        .map(|c| {
            RenderTarget::with_samples(
                renderer.device(),
                width,
                height,
                color_format(c.params.output.target),
                c.params.quality.msaa,
            )
        })
        .collect();
    // Warm-up: compile pipelines, upload meshes and textures.
    for (c, t) in configs.iter().zip(&targets) {
        time_frames(renderer, &c.params, t, 2)?;
    }
    let mut out = vec![(Vec::new(), Vec::new()); configs.len()];
    for _ in 0..rounds {
        for (i, (c, t)) in configs.iter().zip(&targets).enumerate() {
            let times = time_frames(renderer, &c.params, t, frames)?;
            out[i].1.push(median(&times));
            out[i].0.extend(times);
        }
    }
    Ok(out)
}

/// Marks the Pareto front within each group: a row is dominated only if another row of its
/// group is faster by more than `margin` (relative) and more accurate by more than
/// `ERROR_EPSILON` mean code values.
pub fn mark_pareto(rows: &mut [Row], margin: f64) {
    let snapshot: Vec<(&'static str, f64, f64)> =
        rows.iter().map(|r| (r.config.group, r.frame_ms, r.mean_code_err)).collect();
    for (i, row) in rows.iter_mut().enumerate() {
        row.pareto = !snapshot.iter().enumerate().any(|(j, &(group, ms, err))| {
            j != i
                && group == row.config.group
                && ms < row.frame_ms * (1.0 - margin)
                && err < row.mean_code_err - ERROR_EPSILON
        });
    }
}

/// Runs the sweep at `width × height`.
pub fn sweep(
    renderer: &mut Renderer,
    quick: bool,
    width: u32,
    height: u32,
    rounds: usize,
    frames: usize,
) -> Result<Sweep, RenderError> {
    renderer.mode = PipelineMode::Specialised;
    let configs = configs(quick)?;
    let timings = time_configs(renderer, &configs, width, height, rounds, frames)?;
    let mut references = Vec::new();
    let mut rows = Vec::new();
    for (config, (all, round_medians)) in configs.into_iter().zip(timings) {
        // The truth is the group's default params, exactly: what every knob approximates.
        let base = if config.group == "sphere" { sphere_base() } else { floor_base()? };
        let reference = match references.iter().find(|(g, _)| *g == config.group) {
            Some((_, r)) => r,
            None => {
                let r = reference::render(&base, width, height, Sampling::Supersampled(REFERENCE_SUPERSAMPLES))?;
                references.push((config.group, r));
                &references[references.len() - 1].1
            }
        };
        let image = renderer.render_image(&config.params, width, height)?;
        let expected = reference.to_rgba();
        let (mean, max, over1) = code_errors(&image, &expected);
        let flip = flip_mean(&image, &expected)?;
        let frame_ms = median(&all);
        let spread = {
            let lo = round_medians.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = round_medians.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if frame_ms > 0.0 { (hi - lo) / frame_ms } else { 0.0 }
        };
        let meets_bar = match (config.is_default, config.group) {
            (false, _) => None,
            (true, "floor") => Some(flip <= FLOOR_FLIP_BAR),
            (true, _) => {
                let s = reference_stats(&image, reference, 2)?;
                Some(s.fraction_within_1() >= 0.999 && s.over_2 == 0 && s.excluded_fraction() <= 0.10)
            }
        };
        rows.push(Row {
            config,
            frame_ms,
            spread,
            ratio_to_fastest: 0.0,
            mean_code_err: mean,
            max_code_err: max,
            pct_over_1: over1,
            flip_mean: flip,
            pareto: false,
            meets_bar,
        });
    }
    for group in ["sphere", "floor"] {
        let fastest = rows.iter().filter(|r| r.config.group == group).map(|r| r.frame_ms).fold(f64::INFINITY, f64::min);
        for r in rows.iter_mut().filter(|r| r.config.group == group) {
            r.ratio_to_fastest = r.frame_ms / fastest;
        }
    }
    // The noise margin: the upper quartile of the configurations' run-to-run spreads (one
    // configuration hit by a burst of machine load should not blur the whole front), ≥ 2%.
    let mut spreads: Vec<f64> = rows.iter().map(|r| r.spread).collect();
    spreads.sort_by(f64::total_cmp);
    let noise_margin = spreads.get(spreads.len() * 3 / 4).copied().unwrap_or(0.0).max(0.02);
    mark_pareto(&mut rows, noise_margin);
    Ok(Sweep { rows, noise_margin, width, height })
}

/// Mean (over pixels and channels) and max code error, and % of pixels more than 1 off.
pub fn code_errors(a: &RgbaImage, b: &RgbaImage) -> (f64, u8, f64) {
    let mut sum = 0.0;
    let mut max = 0u8;
    let mut over = 0usize;
    for (pa, pb) in a.pixels().zip(b.pixels()) {
        let d = [pa[0].abs_diff(pb[0]), pa[1].abs_diff(pb[1]), pa[2].abs_diff(pb[2])];
        sum += d.iter().map(|x| f64::from(*x)).sum::<f64>() / 3.0;
        let m = d.into_iter().max().unwrap_or(0);
        max = max.max(m);
        over += usize::from(m > 1);
    }
    let n = (a.width() * a.height()).max(1) as f64;
    (sum / n, max, 100.0 * over as f64 / n)
}

impl Sweep {
    /// The default rows that are off the front or miss the accuracy bar.
    pub fn failures(&self) -> Vec<String> {
        let mut out = Vec::new();
        for r in self.rows.iter().filter(|r| r.config.is_default) {
            if !r.pareto {
                out.push(format!("{} is off the Pareto front", r.config.name));
            }
            if r.meets_bar == Some(false) {
                out.push(format!("{} misses the accuracy bar", r.config.name));
            }
        }
        if !self.rows.iter().any(|r| r.config.is_default) {
            out.push("no default configuration was measured".into());
        }
        out
    }

    pub const CSV_HEADER: &'static str =
        "config,frame_ms,ratio_to_fastest,mean_code_err,max_code_err,pct_over_1,flip_mean,pareto";

    pub fn csv(&self) -> String {
        let mut s = format!("{}\n", Self::CSV_HEADER);
        for r in &self.rows {
            let _ = writeln!(
                s,
                "{},{:.4},{:.3},{:.4},{},{:.3},{:.5},{}",
                r.config.name,
                r.frame_ms,
                r.ratio_to_fastest,
                r.mean_code_err,
                r.max_code_err,
                r.pct_over_1,
                r.flip_mean,
                r.pareto
            );
        }
        s
    }

    /// A Markdown table for stdout and BENCHMARKS.md.
    pub fn table(&self) -> String {
        let mut s = String::from(
            "| config | frame ms | × fastest | mean code err | max | % > 1 code | mean FLIP | Pareto | bar |\n|---|---:|---:|---:|---:|---:|---:|:-:|:-:|\n",
        );
        for r in &self.rows {
            let bar = match r.meets_bar {
                Some(true) => "meets",
                Some(false) => "MISSES",
                None => "",
            };
            let _ = writeln!(
                s,
                "| {} | {:.2} ±{:.0}% | {:.2} | {:.3} | {} | {:.2} | {:.4} | {} | {} |",
                r.config.name,
                r.frame_ms,
                100.0 * r.spread,
                r.ratio_to_fastest,
                r.mean_code_err,
                r.max_code_err,
                r.pct_over_1,
                r.flip_mean,
                if r.pareto { "front" } else { "" },
                bar
            );
        }
        let _ = writeln!(
            s,
            "\n{}×{}, errors against the {n}×{n}-supersampled f64 reference; noise margin {:.1}% (upper quartile of the run-to-run spreads, ± column).",
            self.width,
            self.height,
            100.0 * self.noise_margin,
            n = REFERENCE_SUPERSAMPLES
        );
        s
    }

    /// Time against error, one panel per group, front points joined.
    pub fn plot_png(&self, path: &Path) -> Result<(), String> {
        use plotters::prelude::*;
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
        let (w, h) = (1200u32, 520u32);
        let mut buffer = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| e.to_string())?;
            let panels = root.split_evenly((1, 2));
            for (panel, group) in panels.iter().zip(["sphere", "floor"]) {
                let rows: Vec<&Row> = self.rows.iter().filter(|r| r.config.group == group).collect();
                if rows.is_empty() {
                    continue;
                }
                let xmax = rows.iter().map(|r| r.frame_ms).fold(0.0, f64::max) * 1.15;
                let ymax = rows.iter().map(|r| r.mean_code_err).fold(0.0, f64::max) * 1.15 + 0.01;
                let mut chart = ChartBuilder::on(panel)
                    .caption(format!("{group}: time against error"), ("sans-serif", 22))
                    .margin(12)
                    .x_label_area_size(40)
                    .y_label_area_size(60)
                    .build_cartesian_2d(0.0..xmax, 0.0..ymax)
                    .map_err(|e| e.to_string())?;
                chart
                    .configure_mesh()
                    .x_desc("render pass, ms (median)")
                    .y_desc("mean code error")
                    .label_style(("sans-serif", 14))
                    .draw()
                    .map_err(|e| e.to_string())?;
                let mut front: Vec<(f64, f64)> =
                    rows.iter().filter(|r| r.pareto).map(|r| (r.frame_ms, r.mean_code_err)).collect();
                front.sort_by(|a, b| a.0.total_cmp(&b.0));
                chart.draw_series(LineSeries::new(front, BLUE.stroke_width(2))).map_err(|e| e.to_string())?;
                for r in &rows {
                    let color = if r.config.is_default {
                        RED
                    } else if r.pareto {
                        BLUE
                    } else {
                        RGBColor(120, 120, 120)
                    };
                    let label = r.config.name.trim_start_matches(&format!("{group}-")).to_owned();
                    chart
                        .draw_series(std::iter::once(
                            EmptyElement::at((r.frame_ms, r.mean_code_err))
                                + Circle::new((0, 0), 5, color.filled())
                                + Text::new(label, (7, -7), ("sans-serif", 13).into_font().color(&color)),
                        ))
                        .map_err(|e| e.to_string())?;
                }
            }
            root.present().map_err(|e| e.to_string())?;
        }
        let img = image::RgbImage::from_raw(w, h, buffer).ok_or("plot buffer size")?;
        img.save(path).map_err(|e| format!("{}: {e}", path.display()))
    }
}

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
    pub fn everything_off_over_flat(&self) -> f64 {
        self.rows.iter().find(|(n, _)| n == "everything off").map_or(f64::NAN, |(_, ms)| ms / self.flat_ms)
    }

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

/// The CPU model and core count, for the report.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines().find(|l| l.starts_with("model name")).map(|l| l.split(':').nth(1).unwrap_or("").trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!("{cpu}, {cores} cores")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(name: &str, ms: f64, err: f64) -> Row {
        Row {
            config: Config { name: name.into(), group: "g", params: Params::default(), is_default: false },
            frame_ms: ms,
            spread: 0.0,
            ratio_to_fastest: 1.0,
            mean_code_err: err,
            max_code_err: 0,
            pct_over_1: 0.0,
            flip_mean: 0.0,
            pareto: false,
            meets_bar: None,
        }
    }

    #[test]
    fn dominated_only_beyond_the_noise_margin() {
        let mut rows = vec![
            row("fast-bad", 10.0, 1.0),
            row("slow-good", 20.0, 0.1),
            row("worse", 25.0, 0.5),
            row("near", 10.5, 1.2),
        ];
        mark_pareto(&mut rows, 0.1);
        let front: Vec<&str> = rows.iter().filter(|r| r.pareto).map(|r| r.config.name.as_str()).collect();
        // "worse" is slower and less accurate than "slow-good" by more than 10%; "near" is
        // only 5% slower than "fast-bad": within the noise, so it stays on the front.
        assert_eq!(front, vec!["fast-bad", "slow-good", "near"]);
    }

    #[test]
    fn quick_sweep_has_at_least_8_configs_and_the_defaults() {
        let c = configs(true).unwrap();
        assert!(c.len() >= 8);
        assert_eq!(c.iter().filter(|c| c.is_default).count(), 2);
        assert!(configs(false).unwrap().len() > c.len());
    }

    #[test]
    fn median_of_even_and_odd() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
    }
}
