//! Numerical stability of the lecture's WGSL functions: a compute shader runs each function
//! of `shaders/lecture.wgsl` (the very file the render pipeline composes) over ≥ 10⁶ inputs,
//! random ones plus adversarial cases, and every result is compared with the f64 twin in
//! [`crate::shading`] evaluated at the same f32-rounded inputs.
//!
//! Tolerances (abs + rel·|f64 result|, per function, see [`Function::tolerance`]):
//! - f32 arithmetic on unit vectors: a dot product or reflect is off by a few ulps of 1, so
//!   results that depend on one (`n·l`, `v·r`, `n·h`, `1 − n·v`, `n·v`) are accepted when
//!   they equal the f64 function of that scalar anywhere within ±2·10⁻⁶ of it: near a step
//!   (cel band edges, the max/clamp cut-offs) this checks for landing on one of the two sides
//!   rather than for distance, and near steep spots (pow with exponent < 1 at 0) it allows
//!   exactly the sensitivity of the formula.
//! - pow: WGSL's pow is exp2(y·log2 x); an absolute error ε in log2 x becomes a relative
//!   error ≈ ε·|y|·ln 2 in the result, so the relative tolerance is scaled by 1 + |y·log2 x|.
//! - everything else: a relative 4·10⁻⁶ (about 32 f32 ulps), absolute 2·10⁻⁶ near 0.
//! - `safe_normalize` at its zero-length threshold (|v|² ≈ 10⁻³⁰) may answer either side;
//!   beyond f32's range (|v|² > 10³⁷, far outside any accepted scene) |v|² overflows to ∞
//!   and the GPU answers 0 — finite, and counted as side-checked.

use glam::DVec3;

use crate::gpu::RenderError;
use crate::scene::AttenuationMode;
use crate::shading;

mod function;
mod inputs;
pub use function::{FUNCTIONS, Function, Input};
pub use inputs::{Rng, Stream, inputs, stream};

pub const STABILITY_WGSL: &str = include_str!("../../shaders/stability.wgsl");

/// A result's dependence on one f32 dot-product scalar `s`: `f(s)`, accepted within ±`band`.
struct ScalarCore {
    s: f64,
    band: f64,
    f: Box<dyn Fn(f64) -> [f64; 3]>,
}

/// Absolute error allowed in pow's internal log2 (2⁻²² ≈ 2.4·10⁻⁷): WGSL's pow is
/// exp2(y·log2 x), so it appears as a relative error |y|·2⁻²²·ln 2 in the result.
pub const POW_LOG2_ERROR: f64 = 2.4e-7;

/// Width of the band around a dot-product scalar within which any f64 value is accepted.
pub const DOT_BAND: f64 = 2e-6;

impl Function {
    /// The f64 twin at the (f32-rounded) inputs.
    pub fn reference(self, x: &Input) -> [f64; 3] {
        let v = |o: usize| DVec3::new(f64::from(x[o]), f64::from(x[o + 1]), f64::from(x[o + 2]));
        let s = |i: usize| f64::from(x[i]);
        let one = |r: f64| [r, 0.0, 0.0];
        match self {
            Function::SafePow => one(shading::safe_pow(s(0), s(1))),
            Function::SafeNormalize => shading::safe_normalize(v(0)).to_array(),
            Function::LambertDiffuse => one(shading::lambert_diffuse(v(0), v(4))),
            Function::PhongSpecular => one(shading::phong_specular(v(0), v(4), v(8), s(12))),
            Function::BlinnPhongSpecular => one(shading::blinn_phong_specular(v(0), v(4), v(8), s(12))),
            Function::RimLighting => shading::rim_lighting(v(0), v(4), v(8), s(12)).to_array(),
            Function::CelShading => shading::cel_shading(v(0), v(4), v(8), s(12)).to_array(),
            Function::Attenuation => one(shading::attenuation(mode(x[1]), s(0), s(4), s(5), s(6))),
            Function::LinearToSrgb => one(shading::linear_to_srgb(s(0))),
            Function::SrgbToLinear => one(shading::srgb_to_linear(s(0))),
            Function::GammaEncode => one(shading::gamma_encode(s(0), s(1))),
            Function::GammaDecode => one(shading::gamma_decode(s(0), s(1))),
            Function::SphericalGaussianPow => one(shading::spherical_gaussian_pow(s(0), s(1))),
        }
    }

    /// The scalar a result depends on through f32 dot products, and the f64 function of it:
    /// results are accepted anywhere in the band `scalar ± DOT_BAND`.
    fn scalar_core(self, x: &Input) -> Option<ScalarCore> {
        let v = |o: usize| DVec3::new(f64::from(x[o]), f64::from(x[o + 1]), f64::from(x[o + 2]));
        let e = f64::from(x[12]);
        match self {
            Function::LambertDiffuse => {
                let f = Box::new(|d: f64| [shading::lambert_of(d), 0.0, 0.0]);
                Some(ScalarCore { s: v(0).dot(v(4)), band: DOT_BAND, f })
            }
            Function::PhongSpecular => {
                let f = Box::new(move |d: f64| [shading::specular_lobe(d, e), 0.0, 0.0]);
                Some(ScalarCore { s: shading::phong_r_dot_v(v(0), v(4), v(8)), band: DOT_BAND, f })
            }
            Function::BlinnPhongSpecular => {
                // Normalising a short l + v amplifies its rounding error by 1/|l + v|.
                let band = DOT_BAND / (v(4) + v(8)).length().max(1e-3);
                let f = Box::new(move |d: f64| [shading::specular_lobe(d, e), 0.0, 0.0]);
                Some(ScalarCore { s: shading::blinn_phong_n_dot_h(v(0), v(4), v(8)), band, f })
            }
            Function::RimLighting => {
                let c = v(8);
                let f = Box::new(move |d: f64| shading::rim_of(d, c, e).to_array());
                Some(ScalarCore { s: 1.0 - v(0).dot(v(4)), band: DOT_BAND, f })
            }
            Function::CelShading => {
                let c = v(8);
                let f = Box::new(move |d: f64| shading::cel_of(d, c, e).to_array());
                Some(ScalarCore { s: v(0).dot(v(4)), band: DOT_BAND, f })
            }
            _ => None,
        }
    }

    /// Allowed |GPU − f64| for a result of size `r` at input `x`.
    pub fn tolerance(self, x: &Input, r: f64) -> f64 {
        let s = |i: usize| f64::from(x[i]);
        match self {
            Function::SafePow | Function::GammaDecode | Function::GammaEncode => {
                let y = if self == Function::GammaEncode { 1.0 / s(1) } else { s(1) };
                let l = if s(0) > 0.0 { s(0).log2().abs() } else { 0.0 };
                // log2's own error is absolute (≤ 2⁻²² near x = 1 on llvmpipe): times y.
                2e-6 + r.abs() * (4e-6 * (1.0 + (y * l).abs()) + POW_LOG2_ERROR * y.abs())
            }
            Function::SphericalGaussianPow => 2e-6 + r.abs() * 4e-6 * (1.0 + (s(1) * (1.0 - s(0))).abs()),
            Function::PhongSpecular | Function::BlinnPhongSpecular | Function::RimLighting => {
                let e = s(12);
                2e-6 + r.abs() * (4e-6 * (1.0 + e.abs()) + POW_LOG2_ERROR * e.abs())
            }
            _ => 2e-6 + r.abs() * 4e-6,
        }
    }
}

fn mode(x: f32) -> AttenuationMode {
    match x as u32 {
        1 => AttenuationMode::Linear,
        2 => AttenuationMode::Quadratic,
        3 => AttenuationMode::ConstantLinearQuadratic,
        _ => AttenuationMode::None,
    }
}

/// Per-function results.
#[derive(Debug, Clone)]
pub struct Report {
    pub function: Function,
    pub inputs: usize,
    pub non_finite: usize,
    pub failures: usize,
    /// Results accepted by landing within the dot-product band (steps, steep spots).
    pub side_checked: usize,
    pub max_abs: f64,
    /// Largest relative error over results with |f64| > 10⁻³.
    pub max_rel: f64,
    /// The first failing input, for the message.
    pub first_failure: Option<(Input, [f32; 4], [f64; 3])>,
}

impl Report {
    fn empty(function: Function) -> Self {
        Self {
            function,
            inputs: 0,
            non_finite: 0,
            failures: 0,
            side_checked: 0,
            max_abs: 0.0,
            max_rel: 0.0,
            first_failure: None,
        }
    }

    /// Adds the report of the inputs that follow this one's: the same report as one
    /// [`check`] over both (counts add, maxima of maxima, the earlier first failure).
    fn append(&mut self, next: Report) {
        self.inputs += next.inputs;
        self.non_finite += next.non_finite;
        self.failures += next.failures;
        self.side_checked += next.side_checked;
        self.max_abs = self.max_abs.max(next.max_abs);
        self.max_rel = self.max_rel.max(next.max_rel);
        if self.first_failure.is_none() {
            self.first_failure = next.first_failure;
        }
    }
}

/// How one GPU result compares with the f64 twin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Judged {
    /// Within the tolerance; `error` is the largest channel's |GPU − f64|.
    Close { error: f64 },
    /// Outside the tolerance but equal to the formula's value somewhere in the dot-product
    /// band around its scalar (a step edge or a steep spot, judged on its inputs).
    SideChecked,
    /// NaN or infinity in some channel.
    NonFinite,
    /// Wrong: the largest channel's |GPU − f64|.
    Wrong { error: f64 },
}

/// Judges one GPU result `out` of `f` at input `x` against `r`, the f64 twin there.
pub fn judge(f: Function, x: &Input, out: &[f32; 4], r: &[f64; 3]) -> Judged {
    if out.iter().any(|v| !v.is_finite()) {
        return Judged::NonFinite;
    }
    let errs: Vec<f64> = (0..3).map(|c| (f64::from(out[c]) - r[c]).abs()).collect();
    let error = errs.iter().copied().fold(0.0, f64::max);
    if (0..3).all(|c| errs[c] <= f.tolerance(x, r[c])) {
        return Judged::Close { error };
    }
    if let Some(core) = f.scalar_core(x) {
        // Any value the formula takes within the band around the scalar is right.
        let (s, band) = (core.s, core.band);
        let samples: Vec<[f64; 3]> = (0..=16).map(|i| (core.f)(s - band + 2.0 * band * f64::from(i) / 16.0)).collect();
        let within = (0..3).all(|c| {
            let lo = samples.iter().map(|v| v[c]).fold(f64::INFINITY, f64::min);
            let hi = samples.iter().map(|v| v[c]).fold(f64::NEG_INFINITY, f64::max);
            let tol = f.tolerance(x, hi.abs());
            let g = f64::from(out[c]);
            g >= lo - tol && g <= hi + tol
        });
        if within {
            return Judged::SideChecked;
        }
    }
    if f == Function::SafeNormalize {
        // At the zero-length threshold either answer is right.
        let len2 = DVec3::new(f64::from(x[0]), f64::from(x[1]), f64::from(x[2])).length_squared();
        if (1e-31..1e-29).contains(&len2) || len2 > 1e37 {
            return Judged::SideChecked;
        }
    }
    Judged::Wrong { error }
}

/// Compares GPU outputs with the f64 twin.
pub fn check(f: Function, inputs: &[Input], outputs: &[[f32; 4]]) -> Report {
    let mut rep = Report { inputs: inputs.len(), ..Report::empty(f) };
    for (x, out) in inputs.iter().zip(outputs) {
        let r = f.reference(x);
        let judged = judge(f, x, out, &r);
        match judged {
            Judged::NonFinite => {
                rep.non_finite += 1;
                rep.first_failure.get_or_insert((*x, *out, [f64::NAN; 3]));
                continue;
            }
            Judged::SideChecked => {
                rep.side_checked += 1;
                continue;
            }
            Judged::Close { .. } | Judged::Wrong { .. } => {}
        }
        // Errors of the results judged by distance (side-checked ones are not distances).
        for c in 0..3 {
            let e = (f64::from(out[c]) - r[c]).abs();
            rep.max_abs = rep.max_abs.max(e);
            if r[c].abs() > 1e-3 {
                rep.max_rel = rep.max_rel.max(e / r[c].abs());
            }
        }
        if matches!(judged, Judged::Wrong { .. }) {
            rep.failures += 1;
            rep.first_failure.get_or_insert((*x, *out, r));
        }
    }
    rep
}

/// Runs every function over `count` inputs on the GPU and checks the results.
pub fn run(device: &wgpu::Device, queue: &wgpu::Queue, count: usize) -> Result<Vec<Report>, RenderError> {
    run_chunked(device, queue, count, chunk_len(device))
}

/// The harness over a shader set's `lecture.wgsl` (a user's, or one with an exercise's
/// function in place of the built-in one): its parts, then `stability.wgsl`.
pub fn harness_source(set: &crate::gpu::ShaderSet) -> crate::gpu::Composed {
    let mut parts = set.lecture_parts();
    parts.push(("stability.wgsl", STABILITY_WGSL.to_owned()));
    crate::gpu::Composed::new(&parts)
}

/// [`run`] over a shader set's `lecture.wgsl` (`--shader-dir`): its errors are placed in it.
pub fn run_with(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    count: usize,
    shaders: &crate::gpu::ShaderSet,
) -> Result<Vec<Report>, RenderError> {
    let composed = harness_source(shaders);
    composed.validate(naga::valid::Capabilities::empty())?;
    run_source(device, queue, count, chunk_len(device), composed.source)
}

/// Most inputs generated, dispatched and checked at a time: each function's inputs are
/// streamed through in parts this long, so memory stays the same for any `--inputs`
/// (4 MiB of inputs and 1 MiB of outputs per part).
pub const STREAM_CHUNK: usize = 1 << 16;

/// [`run`] with at most `chunk` inputs per dispatch (the tests force small chunks).
pub fn run_chunked(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    count: usize,
    chunk: usize,
) -> Result<Vec<Report>, RenderError> {
    run_source(device, queue, count, chunk, harness_source(&crate::gpu::ShaderSet::builtin()).source)
}

fn run_source(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    count: usize,
    chunk: usize,
    source: String,
) -> Result<Vec<Report>, RenderError> {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("stability.wgsl"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let mut reports = Vec::new();
    for f in FUNCTIONS {
        let pipeline = pipeline_for(device, &module, f);
        let per = chunk.clamp(1, chunk_len(device)).min(STREAM_CHUNK);
        let mut stream = inputs::stream(f);
        let mut report = Report::empty(f);
        let mut part = Vec::with_capacity(per.min(count));
        while report.inputs < count {
            part.clear();
            part.extend(stream.by_ref().take(per.min(count - report.inputs)));
            let outputs = dispatch(device, queue, &pipeline, &part)?;
            report.append(check(f, &part, &outputs));
        }
        reports.push(report);
    }
    Ok(reports)
}

/// Inputs per dispatch: within the device's storage-binding and buffer sizes and its
/// workgroup count, so every `--inputs` the CLI accepts runs (in several dispatches).
pub fn chunk_len(device: &wgpu::Device) -> usize {
    let limits = device.limits();
    let input_size = std::mem::size_of::<Input>() as u64;
    let by_binding = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size) / input_size;
    let by_groups = u64::from(limits.max_compute_workgroups_per_dimension) * 64;
    by_binding.min(by_groups).max(64) as usize
}

/// Runs `f` of the composed `source` (a `lecture.wgsl`, then [`STABILITY_WGSL`], already
/// validated) over `data`, in as many dispatches as the device needs: the exercises' grader.
pub fn run_function(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    source: &str,
    f: Function,
    data: &[Input],
) -> Result<Vec<[f32; 4]>, RenderError> {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(f.name()),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = pipeline_for(device, &module, f);
    let mut out = Vec::with_capacity(data.len());
    for part in data.chunks(chunk_len(device).min(STREAM_CHUNK)) {
        out.extend(dispatch(device, queue, &pipeline, part)?);
    }
    Ok(out)
}

/// `f`'s pipeline: the module's `main` with `FUNCTION` set to its index.
fn pipeline_for(device: &wgpu::Device, module: &wgpu::ShaderModule, f: Function) -> wgpu::ComputePipeline {
    let constants = [("FUNCTION", f64::from(f.index()))];
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(f.name()),
        layout: None,
        module,
        entry_point: Some("main"),
        compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() },
        cache: None,
    })
}

/// Runs `pipeline` over one chunk of inputs and reads the outputs back.
fn dispatch(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    pipeline: &wgpu::ComputePipeline,
    data: &[Input],
) -> Result<Vec<[f32; 4]>, RenderError> {
    use wgpu::util::DeviceExt;
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("stability inputs"),
        contents: bytemuck::cast_slice(data),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let size = (data.len() * 16) as u64;
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("stability outputs"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("stability readback"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: input.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: output.as_entire_binding() },
        ],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.dispatch_workgroups(data.len().div_ceil(64) as u32, 1, 1);
    }
    encoder.copy_buffer_to_buffer(&output, 0, &readback, 0, size);
    queue.submit([encoder.finish()]);
    let bytes = crate::gpu::map_read(device, &readback)?;
    Ok(bytes
        .chunks_exact(16)
        .map(|c| {
            let f = |i: usize| f32::from_le_bytes([c[i], c[i + 1], c[i + 2], c[i + 3]]);
            [f(0), f(4), f(8), f(12)]
        })
        .collect())
}

/// The per-function table (Markdown).
pub fn table(reports: &[Report]) -> String {
    let mut s = String::from(
        "| function | inputs | NaN/∞ | failures | side-checked | max abs err | max rel err |\n|---|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in reports {
        s.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {:.2e} | {:.2e} |\n",
            r.function.name(),
            r.inputs,
            r.non_finite,
            r.failures,
            r.side_checked,
            r.max_abs,
            r.max_rel
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_appended_part_by_part_equal_one_check_over_all() {
        for f in FUNCTIONS {
            let data = inputs(f, 3000);
            let mut outputs: Vec<[f32; 4]> = data
                .iter()
                .map(|x| {
                    let r = f.reference(x);
                    [r[0] as f32, r[1] as f32, r[2] as f32, 0.0]
                })
                .collect();
            // Planted: a wrong result in the second part, a NaN in the third.
            outputs[1000][0] += 0.5;
            outputs[2000][1] = f32::NAN;
            let whole = check(f, &data, &outputs);
            assert!(whole.failures + whole.non_finite >= 2, "{whole:?}");
            let mut parts = Report::empty(f);
            for (x, out) in data.chunks(777).zip(outputs.chunks(777)) {
                parts.append(check(f, x, out));
            }
            assert_eq!(format!("{parts:?}"), format!("{whole:?}"), "{}", f.name());
        }
    }
}
