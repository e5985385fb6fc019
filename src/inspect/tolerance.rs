//! The bounds the GPU column is held to against the f64 formula at the GPU's own inputs:
//! f32 arithmetic error only, since both start from the same interpolated numbers.
//! The difference to `f64_exact` (interpolation and tessellation) is reported, not bounded,
//! but in codes, where `tests/integration/gpu_vs_reference.rs` bounds it.

pub use super::types::{Bounds, Tolerance};
use super::types::{Column, Inputs, Inspection};

impl Tolerance {
    /// Bounded by lavapipe (llvmpipe, LLVM 15.0.6, 256 bits): the largest differences over
    /// every preset and two sRGB-target cases at 160×120, every 2nd pixel each way (36 000
    /// hits; `tests/integration/inspect.rs` prints them on a 4th-pixel grid) were direction
    /// 1.4e-7, distance 1.3e-7 rel, cosine 2.2e-7, attenuation 2.9e-7 rel, term 2.6e-6,
    /// linear 2.7e-6, encoded 2.5e-6 (a few f32 ulps; `pow` with exponent 32–64 amplifies
    /// the cosine's), code 1 (a value a hair from a half code; on an sRGB target lavapipe's
    /// hardware encode is itself a code off the exact curve at some values). Each bound is
    /// about twice the measurement; 1 code is the least a rounding can be held to.
    pub const MEASURED: Tolerance = Tolerance {
        device: "lavapipe (llvmpipe, LLVM 15.0.6, 256 bits)",
        at_gpu_inputs: Bounds {
            direction: 2.5e-7,
            distance: 2.5e-7,
            cosine: 4e-7,
            attenuation: 5e-7,
            term: 5e-6,
            linear: 5e-6,
            encoded: 5e-6,
            code: 1.0,
        },
        code_vs_exact: 1,
    };
}

impl Bounds {
    /// The larger of each field.
    pub fn max(self, o: Bounds) -> Bounds {
        Bounds {
            direction: self.direction.max(o.direction),
            distance: self.distance.max(o.distance),
            cosine: self.cosine.max(o.cosine),
            attenuation: self.attenuation.max(o.attenuation),
            term: self.term.max(o.term),
            linear: self.linear.max(o.linear),
            encoded: self.encoded.max(o.encoded),
            code: self.code.max(o.code),
        }
    }

    /// The fields of `self` over `limit`, named with both numbers.
    pub fn over(&self, limit: &Bounds) -> Vec<String> {
        let pairs = [
            ("direction", self.direction, limit.direction),
            ("distance", self.distance, limit.distance),
            ("cosine", self.cosine, limit.cosine),
            ("attenuation", self.attenuation, limit.attenuation),
            ("term", self.term, limit.term),
            ("linear", self.linear, limit.linear),
            ("encoded", self.encoded, limit.encoded),
            ("code", self.code, limit.code),
        ];
        // A NaN difference counts as over.
        pairs
            .into_iter()
            .filter(|(_, a, b)| a.is_nan() || a > b)
            .map(|(n, a, b)| format!("{n} {a:.3e} > {b:.3e}"))
            .collect()
    }
}

fn abs3(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
}

fn opt3(a: Option<[f64; 3]>, b: Option<[f64; 3]>) -> f64 {
    match (a, b) {
        (Some(a), Some(b)) => abs3(a, b),
        (None, None) => 0.0,
        // A term one column has and the other lacks is a bug, never a rounding.
        _ => f64::INFINITY,
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// Whether a column sits on a step edge within float error (then its terms may lie on
/// either side).
pub fn on_step_edge(c: &Column) -> bool {
    c.flags.iter().any(|f| f.starts_with("step edge"))
}

/// The GPU column's differences to `f64_at_gpu_inputs` (`None` on the background). On a
/// step edge only the inputs are compared.
pub fn differences(i: &Inspection) -> Option<Bounds> {
    let (gi, f) = (i.inputs.as_ref()?, i.f64_at_gpu_inputs.as_ref()?);
    let fi = f.inputs.as_ref()?;
    let mut d = input_differences(gi, fi);
    if on_step_edge(&i.gpu) || on_step_edge(f) {
        return Some(d);
    }
    let g = &i.gpu;
    d.term = [(g.ambient, f.ambient), (g.diffuse, f.diffuse), (g.specular, f.specular), (g.rim, f.rim), (g.cel, f.cel)]
        .into_iter()
        .map(|(a, b)| opt3(a, b))
        .fold(0.0, f64::max);
    if g.cel_band != f.cel_band {
        d.term = f64::INFINITY;
    }
    // The GPU has no per-light rows under per-vertex lighting: nothing to compare then.
    for (a, b) in g.lights.iter().zip(&f.lights) {
        d.term = d.term.max(abs3(a.diffuse, b.diffuse)).max(abs3(a.specular, b.specular));
        d.attenuation = d.attenuation.max(relative(a.attenuation, b.attenuation));
    }
    d.linear = opt3(g.linear, f.linear);
    d.encoded = opt3(g.encoded, f.encoded);
    d.code = (0..3).map(|k| f64::from(g.code[k].abs_diff(f.code[k]))).fold(0.0, f64::max);
    Some(d)
}

fn input_differences(g: &Inputs, f: &Inputs) -> Bounds {
    let mut d = Bounds {
        direction: abs3(g.normal, f.normal).max(abs3(g.view, f.view)),
        cosine: (g.n_dot_v - f.n_dot_v).abs(),
        ..Bounds::default()
    };
    for (a, b) in g.lights.iter().zip(&f.lights) {
        d.direction = d.direction.max(abs3(a.l, b.l));
        d.distance = d.distance.max(relative(a.distance, b.distance));
        d.cosine = d.cosine.max((a.n_dot_l - b.n_dot_l).abs());
        for (x, y) in [(a.n_dot_h, b.n_dot_h), (a.r_dot_v, b.r_dot_v)] {
            if let (Some(x), Some(y)) = (x, y) {
                d.cosine = d.cosine.max((x - y).abs());
            }
        }
    }
    d
}

/// The GPU's code against the exact ray's, in codes (`None` where either is missing).
pub fn code_vs_exact(i: &Inspection) -> Option<u8> {
    let e = i.f64_exact.as_ref()?;
    (0..3).map(|k| i.gpu.code[k].abs_diff(e.code[k])).max()
}
