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

use crate::error::RenderError;
use crate::scene::AttenuationMode;
use crate::shading;

pub const STABILITY_WGSL: &str = include_str!("../shaders/stability.wgsl");

/// The functions under test, in `shaders/stability.wgsl`'s order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    SafePow,
    SafeNormalize,
    LambertDiffuse,
    PhongSpecular,
    BlinnPhongSpecular,
    RimLighting,
    CelShading,
    Attenuation,
    LinearToSrgb,
    SrgbToLinear,
    GammaEncode,
    GammaDecode,
    SphericalGaussianPow,
}

pub const FUNCTIONS: [Function; 13] = [
    Function::SafePow,
    Function::SafeNormalize,
    Function::LambertDiffuse,
    Function::PhongSpecular,
    Function::BlinnPhongSpecular,
    Function::RimLighting,
    Function::CelShading,
    Function::Attenuation,
    Function::LinearToSrgb,
    Function::SrgbToLinear,
    Function::GammaEncode,
    Function::GammaDecode,
    Function::SphericalGaussianPow,
];

/// One input: four vec4s, as the shader's `Input`.
pub type Input = [f32; 16];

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
    pub fn name(self) -> &'static str {
        match self {
            Function::SafePow => "safe_pow",
            Function::SafeNormalize => "safe_normalize",
            Function::LambertDiffuse => "lambert_diffuse",
            Function::PhongSpecular => "phong_specular",
            Function::BlinnPhongSpecular => "blinn_phong_specular",
            Function::RimLighting => "rim_lighting",
            Function::CelShading => "cel_shading",
            Function::Attenuation => "attenuation",
            Function::LinearToSrgb => "linear_to_srgb",
            Function::SrgbToLinear => "srgb_to_linear",
            Function::GammaEncode => "gamma_encode",
            Function::GammaDecode => "gamma_decode",
            Function::SphericalGaussianPow => "spherical_gaussian_pow",
        }
    }

    fn index(self) -> u32 {
        FUNCTIONS.iter().position(|f| *f == self).unwrap_or(0) as u32
    }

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
                Some(ScalarCore { s: v(0).dot(v(4)), band: DOT_BAND, f: Box::new(|d: f64| [d.max(0.0), 0.0, 0.0]) })
            }
            Function::PhongSpecular => {
                let r = shading::reflect(-v(4), v(0));
                let f = Box::new(move |d: f64| [shading::safe_pow(d.max(0.0), e), 0.0, 0.0]);
                Some(ScalarCore { s: v(8).dot(r), band: DOT_BAND, f })
            }
            Function::BlinnPhongSpecular => {
                let sum = v(4) + v(8);
                // Normalising a short l + v amplifies its rounding error by 1/|l + v|.
                let band = DOT_BAND / sum.length().max(1e-3);
                let f = Box::new(move |d: f64| [shading::safe_pow(d.max(0.0), e), 0.0, 0.0]);
                Some(ScalarCore { s: v(0).dot(shading::safe_normalize(sum)), band, f })
            }
            Function::RimLighting => {
                let c = v(8);
                let f = Box::new(move |d: f64| (shading::safe_pow(d.clamp(0.0, 1.0), e) * c).to_array());
                Some(ScalarCore { s: 1.0 - v(0).dot(v(4)), band: DOT_BAND, f })
            }
            Function::CelShading => {
                let c = v(8);
                let f = Box::new(move |d: f64| (c * ((d.clamp(0.0, 1.0) * e).ceil() / e)).to_array());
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

/// SplitMix64: deterministic inputs, the same on every machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn f(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.f()
    }
    /// Log-uniform in [a, b], a > 0.
    fn log_range(&mut self, a: f64, b: f64) -> f64 {
        (a.ln() + (b.ln() - a.ln()) * self.f()).exp()
    }
    fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(self.range(-1.0, 1.0), self.range(-1.0, 1.0), self.range(-1.0, 1.0));
            let l = v.length();
            if l > 1e-3 && l <= 1.0 {
                return v / l;
            }
        }
    }
}

const TINY: f32 = 1e-40; // a denormal
const ULP1: f32 = f32::EPSILON;

fn put(x: &mut Input, o: usize, v: DVec3) {
    x[o] = v.x as f32;
    x[o + 1] = v.y as f32;
    x[o + 2] = v.z as f32;
}

/// `count` inputs for `f`: the adversarial cases first, then random ones.
pub fn inputs(f: Function, count: usize) -> Vec<Input> {
    let mut rng = Rng(0x5EED_0000 + u64::from(f.index()));
    let exponents = [0.0, 1e-6, 0.5, 1.0, 2.0, 8.0, 32.0, 1024.0, 4096.0];
    let mut out = Vec::with_capacity(count);
    // Adversarial cases.
    let specials: Vec<Input> = match f {
        Function::SafePow | Function::GammaDecode | Function::SphericalGaussianPow => {
            let bases = [0.0, TINY, f32::MIN_POSITIVE, 1e-7, 0.5, 1.0 - ULP1, 1.0, 1.0 + ULP1];
            let ys: Vec<f32> = match f {
                Function::GammaDecode => vec![1.0, 2.2, 3.0],
                _ => exponents.iter().map(|e| *e as f32).collect(),
            };
            bases
                .iter()
                .flat_map(|b| {
                    ys.iter().map(move |y| {
                        let mut x = [0.0; 16];
                        x[0] = *b;
                        x[1] = *y;
                        x
                    })
                })
                .collect()
        }
        Function::GammaEncode => [0.0, TINY, f32::MIN_POSITIVE, 1e-7, 0.003_130_8, 0.5, 1.0]
            .iter()
            .flat_map(|b| {
                [1.0f32, 2.2, 3.0].map(|g| {
                    let mut x = [0.0; 16];
                    x[0] = *b;
                    x[1] = g;
                    x
                })
            })
            .collect(),
        Function::LinearToSrgb | Function::SrgbToLinear => {
            let knee = if f == Function::LinearToSrgb { 0.003_130_8f32 } else { 0.040_45 };
            [
                0.0,
                TINY,
                f32::MIN_POSITIVE,
                knee,
                f32::from_bits(knee.to_bits() + 1),
                f32::from_bits(knee.to_bits() - 1),
                1.0,
                1.0 + ULP1,
                -1e-7,
            ]
            .iter()
            .map(|b| {
                let mut x = [0.0; 16];
                x[0] = *b;
                x
            })
            .collect()
        }
        Function::SafeNormalize => [
            [0.0f32; 3],
            [TINY; 3],
            [1e-16, 0.0, 0.0],
            [1e-15, 1e-15, 0.0],
            [1e30, 0.0, 0.0],
            [1e19, 1e19, 1e19],
            [1.0, 0.0, 0.0],
        ]
        .iter()
        .map(|v| {
            let mut x = [0.0; 16];
            x[..3].copy_from_slice(v);
            x
        })
        .collect(),
        Function::Attenuation => {
            let ds = [0.0, TINY, 1e-7, 0.01, 0.5, 1.0, 100.0, 1e6];
            let ks = [[1.0f32, 0.09, 0.032], [0.0, 0.0, 0.0], [1.0, 0.0014, 0.000_007], [100.0, 100.0, 100.0]];
            let mut cases = Vec::new();
            for d in ds {
                for m in 0..4 {
                    for k in &ks {
                        let mut x = [0.0; 16];
                        x[0] = d;
                        x[1] = m as f32;
                        x[4..7].copy_from_slice(k);
                        cases.push(x);
                    }
                }
            }
            cases
        }
        _ => {
            // Vector functions: n, l (or v), v, exponent / bands.
            let n = DVec3::new(0.0, 0.0, 1.0);
            let params: Vec<f32> = if f == Function::CelShading {
                vec![1.0, 2.0, 3.0, 5.0, 20.0, 64.0]
            } else {
                exponents.iter().map(|e| *e as f32).collect()
            };
            let mut cases = Vec::new();
            let grazing = DVec3::new(1.0, 0.0, 1e-7).normalize();
            let vs = [n, -n, grazing, DVec3::new(0.6, 0.0, 0.8), DVec3::new(0.0, 0.6, -0.8)];
            for p in &params {
                for a in &vs {
                    for b in &vs {
                        let mut x = [0.0; 16];
                        put(&mut x, 0, n);
                        put(&mut x, 4, *a);
                        put(
                            &mut x,
                            8,
                            if matches!(f, Function::RimLighting | Function::CelShading) {
                                DVec3::new(64.0, 1.0, 0.0)
                            } else {
                                *b
                            },
                        );
                        x[12] = *p;
                        cases.push(x);
                    }
                    // ⟨n,v⟩ one ulp above 1, l = −v.
                    let mut x = [0.0; 16];
                    x[..3].copy_from_slice(&[0.0, 0.0, 1.0]);
                    x[4..7].copy_from_slice(&[0.0, 0.0, 1.0 + ULP1]);
                    x[8..11].copy_from_slice(&[0.0, 0.0, -1.0]);
                    x[12] = *p;
                    cases.push(x);
                }
                if f == Function::CelShading {
                    // Inputs at and one ulp around every band edge k/num.
                    let num = f64::from(*p);
                    for k in 0..=(*p as u32) {
                        let d = f64::from(k) / num;
                        for nudge in [-1i32, 0, 1] {
                            let dot = f32::from_bits(((d as f32).to_bits() as i64 + i64::from(nudge)).max(0) as u32);
                            let s = (1.0 - f64::from(dot).powi(2)).max(0.0).sqrt();
                            let mut x = [0.0; 16];
                            put(&mut x, 0, n);
                            x[4] = s as f32;
                            x[6] = dot;
                            put(&mut x, 8, DVec3::ONE);
                            x[12] = *p;
                            cases.push(x);
                        }
                    }
                }
            }
            cases
        }
    };
    out.extend(specials.into_iter().take(count));
    while out.len() < count {
        let mut x = [0.0f32; 16];
        match f {
            Function::SafePow | Function::SphericalGaussianPow => {
                x[0] = rng.f() as f32;
                x[1] = rng.log_range(0.5, 4096.0) as f32;
            }
            Function::GammaEncode | Function::GammaDecode => {
                x[0] = rng.f() as f32;
                x[1] = rng.range(1.0, 3.0) as f32;
            }
            Function::LinearToSrgb | Function::SrgbToLinear => x[0] = rng.range(0.0, 1.2) as f32,
            Function::SafeNormalize => {
                let scale = rng.log_range(1e-20, 1e18);
                put(&mut x, 0, rng.unit() * scale);
            }
            Function::Attenuation => {
                x[0] = rng.log_range(1e-6, 1e4) as f32;
                x[1] = (rng.next() % 4) as f32;
                x[4] = rng.range(0.0, 4.0) as f32;
                x[5] = rng.range(0.0, 2.0) as f32;
                x[6] = rng.range(0.0, 4.0) as f32;
            }
            _ => {
                put(&mut x, 0, rng.unit());
                put(&mut x, 4, rng.unit());
                let c = if matches!(f, Function::RimLighting | Function::CelShading) {
                    DVec3::new(rng.range(0.0, 64.0), rng.range(0.0, 1.0), rng.range(0.0, 4.0))
                } else {
                    rng.unit()
                };
                put(&mut x, 8, c);
                x[12] = match f {
                    Function::CelShading => (1 + rng.next() % 64) as f32,
                    Function::RimLighting => rng.range(0.0, 32.0) as f32,
                    _ => rng.log_range(0.5, 4096.0) as f32,
                };
            }
        }
        out.push(x);
    }
    out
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

/// Compares GPU outputs with the f64 twin.
pub fn check(f: Function, inputs: &[Input], outputs: &[[f32; 4]]) -> Report {
    let mut rep = Report {
        function: f,
        inputs: inputs.len(),
        non_finite: 0,
        failures: 0,
        side_checked: 0,
        max_abs: 0.0,
        max_rel: 0.0,
        first_failure: None,
    };
    for (x, out) in inputs.iter().zip(outputs) {
        if out.iter().any(|v| !v.is_finite()) {
            rep.non_finite += 1;
            rep.first_failure.get_or_insert((*x, *out, [f64::NAN; 3]));
            continue;
        }
        let r = f.reference(x);
        let errs: Vec<f64> = (0..3).map(|c| (f64::from(out[c]) - r[c]).abs()).collect();
        let ok = (0..3).all(|c| errs[c] <= f.tolerance(x, r[c]));
        if !ok && let Some(core) = f.scalar_core(x) {
            // Any value the formula takes within the band around the scalar is right.
            let (s, band) = (core.s, core.band);
            let samples: Vec<[f64; 3]> =
                (0..=16).map(|i| (core.f)(s - band + 2.0 * band * f64::from(i) / 16.0)).collect();
            let within = (0..3).all(|c| {
                let lo = samples.iter().map(|v| v[c]).fold(f64::INFINITY, f64::min);
                let hi = samples.iter().map(|v| v[c]).fold(f64::NEG_INFINITY, f64::max);
                let tol = f.tolerance(x, hi.abs());
                let g = f64::from(out[c]);
                g >= lo - tol && g <= hi + tol
            });
            if within {
                rep.side_checked += 1;
                continue;
            }
        }
        if f == Function::SafeNormalize && !ok {
            // At the zero-length threshold either answer is right.
            let len2 = DVec3::new(f64::from(x[0]), f64::from(x[1]), f64::from(x[2])).length_squared();
            if (1e-31..1e-29).contains(&len2) || len2 > 1e37 {
                rep.side_checked += 1;
                continue;
            }
        }
        // Errors of the results judged by distance (side-checked ones are not distances).
        for c in 0..3 {
            rep.max_abs = rep.max_abs.max(errs[c]);
            if r[c].abs() > 1e-3 {
                rep.max_rel = rep.max_rel.max(errs[c] / r[c].abs());
            }
        }
        if !ok {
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

/// [`run`] with at most `chunk` inputs per dispatch (the tests force small chunks).
pub fn run_chunked(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    count: usize,
    chunk: usize,
) -> Result<Vec<Report>, RenderError> {
    let source = format!("{}\n{STABILITY_WGSL}", crate::gpu::LECTURE_WGSL);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("stability.wgsl"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let mut reports = Vec::new();
    for f in FUNCTIONS {
        let data = inputs(f, count);
        let constants = [("FUNCTION", f64::from(f.index()))];
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(f.name()),
            layout: None,
            module: &module,
            entry_point: Some("main"),
            compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() },
            cache: None,
        });
        let mut outputs: Vec<[f32; 4]> = Vec::with_capacity(data.len());
        for part in data.chunks(chunk.clamp(1, chunk_len(device))) {
            outputs.extend(dispatch(device, queue, &pipeline, part)?);
        }
        reports.push(check(f, &data, &outputs));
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
