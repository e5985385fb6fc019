//! The stability harness's inputs: adversarial cases first (limits, knees, denormals, ulps
//! around 1, cel band edges), then random ones, deterministic per function.

use glam::DVec3;

use super::function::{Function, Input};

/// SplitMix64: deterministic pseudo-random numbers, the same on every machine (the
/// harness's inputs; the window's soak test picks its steps with it too).
#[derive(Debug, Clone)]
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn f(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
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
    stream(f).take(count).collect()
}

/// The endless sequence that [`inputs`] takes from, made as it is read (the harness
/// streams it through in parts, so `--inputs` costs no memory).
pub fn stream(f: Function) -> Stream {
    Stream { f, specials: specials(f).into_iter(), rng: Rng(0x5EED_0000 + u64::from(f.index())) }
}

/// See [`stream`].
#[derive(Debug)]
pub struct Stream {
    f: Function,
    specials: std::vec::IntoIter<Input>,
    rng: Rng,
}

impl Iterator for Stream {
    type Item = Input;

    fn next(&mut self) -> Option<Input> {
        Some(self.specials.next().unwrap_or_else(|| random(self.f, &mut self.rng)))
    }
}

/// Shininess exponents of the adversarial cases, from the degenerate 0 to the slider's top.
const EXPONENTS: [f64; 9] = [0.0, 1e-6, 0.5, 1.0, 2.0, 8.0, 32.0, 1024.0, 4096.0];

/// The adversarial cases of `f`: limits, knees, denormals, ulps around 1 and band edges.
fn specials(f: Function) -> Vec<Input> {
    let exponents = EXPONENTS;
    match f {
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
        Function::Attenuation => attenuation_specials(),
        _ => vector_specials(f),
    }
}

fn attenuation_specials() -> Vec<Input> {
    {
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
}

/// Vector functions: n, l (or v), v, exponent / bands.
fn vector_specials(f: Function) -> Vec<Input> {
    let exponents = EXPONENTS;
    {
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
}

/// One random input of `f` over the ranges the app accepts (and beyond, for the guards).
fn random(f: Function, rng: &mut Rng) -> Input {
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
            x[1] = (rng.next_u64() % 4) as f32;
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
                Function::CelShading => (1 + rng.next_u64() % 64) as f32,
                Function::RimLighting => rng.range(0.0, 32.0) as f32,
                _ => rng.log_range(0.5, 4096.0) as f32,
            };
        }
    }
    x
}
