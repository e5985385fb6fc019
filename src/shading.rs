//! The lecture's formulas in f64, function by function the twins of `shaders/lecture.wgsl`.
//!
//! Vectors are unit length unless said otherwise; `n` is the surface normal, `l` points to the
//! light, `v` to the eye. Each guard below is mirrored exactly in WGSL, and its error is stated.

use glam::DVec3;

use crate::scene::{AttenuationMode, Decode, Encode, Params, Specular, SpecularModel, TextureFormat};

/// Squared length below which a vector counts as zero (`safe_normalize`).
pub const NORMALIZE_EPS2: f64 = 1e-30;
/// Distance below which a point light counts as 1 cm away (Filament and Bevy use the same):
/// attenuation is exact for `d ≥ MIN_LIGHT_DISTANCE` and capped below it.
pub const MIN_LIGHT_DISTANCE: f64 = 0.01;
/// Smallest denominator of the constant-linear-quadratic law (all-zero constants).
pub const MIN_ATTENUATION_DENOMINATOR: f64 = 1e-4;

/// `pow(x, y)` for `x ≥ 0`, with the limits made explicit: `0^y = 0` for `y > 0`, `x^0 = 1`.
/// Negative `x` (from rounding, e.g. `1 − ⟨n,v⟩` an ulp below 0) counts as 0.
/// Exact: no epsilon is added to the base, so `0^0.1` is 0, not Unity's 0.189.
pub fn safe_pow(x: f64, y: f64) -> f64 {
    if y == 0.0 {
        1.0
    } else if x <= 0.0 {
        0.0
    } else {
        x.powf(y)
    }
}

/// `v / |v|`, or the zero vector when `|v|² ≤ 1e-30` (normalize(0) is undefined in WGSL).
/// A zero result makes every term that uses it 0, which is the right limit for `l = −v`.
pub fn safe_normalize(v: DVec3) -> DVec3 {
    let len2 = v.length_squared();
    if len2 > NORMALIZE_EPS2 { v / len2.sqrt() } else { DVec3::ZERO }
}

/// Fast-math stand-in for `pow(x, n)` on specular lobes: the Spherical Gaussian
/// `exp(−n(1 − x))`, x clamped to 0..1. Max abs error 0.035 at n = 8, 0.0085 at n = 32,
/// 0.0021 at n = 128; at x = 0 it gives `exp(−n)` instead of 0.
pub fn spherical_gaussian_pow(x: f64, n: f64) -> f64 {
    (-n * (1.0 - x.clamp(0.0, 1.0))).exp()
}

/// GLSL's `reflect(i, n) = i − 2⟨n,i⟩n`.
pub fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

/// Lambert: `max(⟨n,l⟩, 0)`.
pub fn lambert_diffuse(n: DVec3, l: DVec3) -> f64 {
    lambert_of(n.dot(l))
}

/// Lambert from its cosine `⟨n,l⟩` (the stability harness varies the cosine alone).
pub fn lambert_of(n_dot_l: f64) -> f64 {
    n_dot_l.max(0.0)
}

/// Phong's `⟨r, v⟩` with `r = reflect(−l, n)`, before the clamp (the inspector shows it).
pub fn phong_r_dot_v(n: DVec3, l: DVec3, v: DVec3) -> f64 {
    v.dot(reflect(-l, n))
}

/// Phong's cosine `max(⟨v, reflect(−l, n)⟩, 0)`: 0 where the angle passes 90°.
pub fn phong_cosine(n: DVec3, l: DVec3, v: DVec3) -> f64 {
    phong_r_dot_v(n, l, v).max(0.0)
}

/// Phong: `pow(max(⟨v, reflect(−l, n)⟩, 0), shininess)`, cut off where the angle passes 90°.
pub fn phong_specular(n: DVec3, l: DVec3, v: DVec3, shininess: f64) -> f64 {
    specular_lobe(phong_r_dot_v(n, l, v), shininess)
}

/// A specular lobe from its cosine before the clamp (Phong's `⟨r,v⟩`, Blinn-Phong's
/// `⟨n,h⟩`): `pow(max(cosine, 0), shininess)`.
pub fn specular_lobe(cosine: f64, shininess: f64) -> f64 {
    safe_pow(cosine.max(0.0), shininess)
}

/// Blinn-Phong's cosine `max(⟨n, h⟩, 0)` with `h = (l + v)/|l + v|`.
/// At `l = −v` the halfway vector is undefined; `h = 0` there gives 0, the right limit.
pub fn blinn_phong_cosine(n: DVec3, l: DVec3, v: DVec3) -> f64 {
    blinn_phong_n_dot_h(n, l, v).max(0.0)
}

/// Blinn-Phong's `⟨n, h⟩` before the clamp (the inspector shows it).
pub fn blinn_phong_n_dot_h(n: DVec3, l: DVec3, v: DVec3) -> f64 {
    n.dot(safe_normalize(l + v))
}

/// Blinn-Phong: `pow(max(⟨n, h⟩, 0), shininess)`.
pub fn blinn_phong_specular(n: DVec3, l: DVec3, v: DVec3, shininess: f64) -> f64 {
    specular_lobe(blinn_phong_n_dot_h(n, l, v), shininess)
}

/// The lecture's rim term `C_rim · clamp(1 − ⟨n,v⟩, 0, 1)^r`.
/// The clamp also removes the ulp overshoot of `⟨n,v⟩` past 1 that makes `pow` NaN.
pub fn rim_lighting(n: DVec3, v: DVec3, rim_color: DVec3, rim_power: f64) -> DVec3 {
    rim_of(1.0 - n.dot(v), rim_color, rim_power)
}

/// The rim term from `1 − ⟨n,v⟩`: `C_rim · clamp(1 − ⟨n,v⟩, 0, 1)^r`.
pub fn rim_of(one_minus_n_dot_v: f64, rim_color: DVec3, rim_power: f64) -> DVec3 {
    safe_pow(one_minus_n_dot_v.clamp(0.0, 1.0), rim_power) * rim_color
}

/// The lecture's cel term `C · ceil(num · max(⟨n,v⟩, 0)) / num`.
/// `⟨n,v⟩` is also capped at 1, so an ulp overshoot cannot make a band `num + 1`;
/// `⟨n,v⟩ ≤ 0` (back faces, the terminator) gives 0.
pub fn cel_shading(n: DVec3, v: DVec3, cel_color: DVec3, bands: f64) -> DVec3 {
    cel_of(n.dot(v), cel_color, bands)
}

/// The cel term from `⟨n,v⟩`: `C · band / num`.
pub fn cel_of(n_dot_v: f64, cel_color: DVec3, bands: f64) -> DVec3 {
    cel_color * (cel_band_of(n_dot_v, bands) / bands)
}

/// The cel term's band index `ceil(num · clamp(⟨n,v⟩, 0, 1))`, 0..=num.
pub fn cel_band(n: DVec3, v: DVec3, bands: f64) -> f64 {
    cel_band_of(n.dot(v), bands)
}

/// [`cel_band`] from `⟨n,v⟩`.
pub fn cel_band_of(n_dot_v: f64, bands: f64) -> f64 {
    (n_dot_v.clamp(0.0, 1.0) * bands).ceil()
}

/// The light's falloff at distance `d`: none, `1/d`, `1/d²`, or `1/(Kc + Kl·d + Kq·d²)`.
/// `d` is taken as at least `MIN_LIGHT_DISTANCE` so the inverse laws stay finite at `d → 0`
/// (exact for `d ≥ 0.01`, capped at 100 and 10⁴ below); the third law's denominator is at
/// least `MIN_ATTENUATION_DENOMINATOR` (exact unless all three constants are ~0).
pub fn attenuation(mode: AttenuationMode, d: f64, kc: f64, kl: f64, kq: f64) -> f64 {
    let d = d.max(MIN_LIGHT_DISTANCE);
    match mode {
        AttenuationMode::None => 1.0,
        AttenuationMode::Linear => 1.0 / d,
        AttenuationMode::Quadratic => 1.0 / (d * d),
        AttenuationMode::ConstantLinearQuadratic => 1.0 / (kc + kl * d + kq * d * d).max(MIN_ATTENUATION_DENOMINATOR),
    }
}

/// The exact sRGB encode (IEC 61966-2-1); negative input counts as 0.
pub fn linear_to_srgb(x: f64) -> f64 {
    let x = x.max(0.0);
    if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 }
}

/// The exact sRGB decode (IEC 61966-2-1); negative input counts as 0.
pub fn srgb_to_linear(x: f64) -> f64 {
    let x = x.max(0.0);
    if x <= 0.040_45 { x / 12.92 } else { ((x + 0.055) / 1.055).powf(2.4) }
}

/// The lecture's gamma correction `pow(c, 1/γ)`.
pub fn gamma_encode(x: f64, gamma: f64) -> f64 {
    safe_pow(x, 1.0 / gamma)
}

/// The lecture's texture decode `pow(c, γ)`; also what an uncorrected monitor shows.
pub fn gamma_decode(x: f64, gamma: f64) -> f64 {
    safe_pow(x, gamma)
}

/// The shader's output encode, per channel.
pub fn encode_output(c: DVec3, encode: Encode, gamma: f64) -> DVec3 {
    let f = |x: f64| match encode {
        Encode::None => x,
        Encode::Pow => gamma_encode(x, gamma),
        Encode::Srgb => linear_to_srgb(x),
    };
    DVec3::new(f(c.x), f(c.y), f(c.z))
}

/// Converts a shader output in 0..1 (before the target's clamp) into the stored 8-bit code,
/// as the target format does: an `Srgb` target encodes with the exact curve in hardware.
pub fn store_code(x: f64, target: TextureFormat) -> u8 {
    let x = match target {
        TextureFormat::Unorm => x,
        TextureFormat::Srgb => linear_to_srgb(x),
    };
    (x.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Everything about one surface point that `shade` needs.
#[derive(Debug, Clone, Copy)]
pub struct Surface {
    pub position: DVec3,
    /// Not necessarily unit length (interpolated normals shrink); `shade` normalises it.
    pub normal: DVec3,
    /// The material colour at this point, already decoded to linear light.
    pub base: DVec3,
}

/// The vectors from a surface point to the eye and to each light, where the terms start.
#[derive(Debug, Clone, PartialEq)]
pub struct Vectors {
    pub to_eye: DVec3,
    /// One per light of the params, in order.
    pub to_lights: Vec<DVec3>,
}

impl Vectors {
    /// The exact vectors from `position`.
    pub fn at(params: &Params, position: DVec3) -> Self {
        Self {
            to_eye: params.eye() - position,
            to_lights: params.lights.iter().map(|l| DVec3::from(l.position) - position).collect(),
        }
    }
}

/// One light's part of [`Terms`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightTerms {
    /// Unit vector to the light, and the distance to it.
    pub l: DVec3,
    pub distance: f64,
    /// `⟨n, l⟩` before any clamp.
    pub n_dot_l: f64,
    /// The specular model's cosine before any clamp: `⟨r, v⟩` (Phong) or `⟨n, h⟩`
    /// (Blinn-Phong); `None` with specular off.
    pub specular_cosine: Option<f64>,
    pub attenuation: f64,
    /// This light's terms as they enter the sum: after light colour, intensity and
    /// attenuation (ambient and diffuse also after the material colour), linear light.
    pub ambient: DVec3,
    pub diffuse: DVec3,
    pub specular: DVec3,
}

/// [`shade`] term by term (the pixel inspector's rows). A term the scene does not have is
/// `None`, with the same rules as the shader's specialisation (`gpu::specialise`).
#[derive(Debug, Clone, PartialEq)]
pub struct Terms {
    /// The normalised normal and view vectors, and `⟨n, v⟩` before any clamp.
    pub n: DVec3,
    pub v: DVec3,
    pub n_dot_v: f64,
    /// Totals over the lights, as they enter the sum (see [`LightTerms`]).
    pub ambient: Option<DVec3>,
    pub diffuse: Option<DVec3>,
    pub specular: Option<DVec3>,
    pub rim: Option<DVec3>,
    /// The cel colour and its band index, where cel replaces the lighting.
    pub cel: Option<DVec3>,
    pub cel_band: Option<f64>,
    /// One per light; empty where cel replaces the lighting.
    pub lights: Vec<LightTerms>,
    /// The sum, before the output encode: exactly [`shade`]'s value.
    pub linear: DVec3,
}

/// The fragment shader's composition (`fs_main` in `shaders/render.wgsl`): lights, then cel,
/// then rim, in linear light, before the output encode.
pub fn shade(params: &Params, s: &Surface) -> DVec3 {
    shade_terms(params, s).linear
}

/// [`shade`] with every term kept. `linear` is summed exactly as before the breakdown existed
/// (the GPU-vs-reference bars were measured on it); the totals are summed separately, so
/// they add up to `linear` within rounding (~1e-15), not bit for bit.
pub fn shade_terms(params: &Params, s: &Surface) -> Terms {
    shade_terms_mapped(params, s, 1.0)
}

/// [`shade_terms`] with the specular term scaled by a specular map's value at the point
/// (`spec · map(uv)`, LearnOpenGL's specular maps; 1 without a map).
pub fn shade_terms_mapped(params: &Params, s: &Surface, specular_map: f64) -> Terms {
    shade_terms_from(params, s, &Vectors::at(params, s.position), specular_map)
}

/// [`shade_terms_mapped`] from given vectors to the eye and the lights (the GPU's
/// interpolated ones, for the pixel inspector's f64 column at the GPU's inputs).
pub fn shade_terms_from(params: &Params, s: &Surface, vectors: &Vectors, specular_map: f64) -> Terms {
    let n = safe_normalize(s.normal);
    let v = safe_normalize(vectors.to_eye);
    let mut t = Terms {
        n,
        v,
        n_dot_v: n.dot(v),
        ambient: None,
        diffuse: None,
        specular: None,
        rim: None,
        cel: None,
        cel_band: None,
        lights: Vec::new(),
        linear: DVec3::ZERO,
    };
    if params.cel.enabled {
        let bands = f64::from(params.cel.bands);
        let cel = cel_shading(n, v, DVec3::from(params.cel.color), bands);
        (t.cel, t.cel_band, t.linear) = (Some(cel), Some(cel_band(n, v, bands)), cel);
    } else {
        light_terms(params, s, &vectors.to_lights, specular_map, &mut t);
    }
    if params.rim.enabled {
        let rim = params.rim.strength * rim_lighting(n, v, DVec3::from(params.rim.color), params.rim.power);
        t.rim = Some(rim);
        t.linear += rim;
    }
    t
}

/// The lights' part of [`shade_terms`]: per light and the totals.
/// The specular term of `spec`'s model at unit n, l, v (no strength or light applied), and
/// the cosine it raises (r·v or n·h; `None` with specular off).
pub fn specular_term(spec: &Specular, n: DVec3, l: DVec3, v: DVec3) -> (f64, Option<f64>) {
    match spec.model {
        SpecularModel::Off => (0.0, None),
        SpecularModel::Phong => (phong_specular(n, l, v, spec.phong_exponent), Some(phong_r_dot_v(n, l, v))),
        SpecularModel::BlinnPhong => {
            (blinn_phong_specular(n, l, v, spec.blinn_exponent), Some(blinn_phong_n_dot_h(n, l, v)))
        }
    }
}

fn light_terms(params: &Params, s: &Surface, to_lights: &[DVec3], specular_map: f64, t: &mut Terms) {
    let (n, v) = (t.n, t.v);
    let spec = &params.specular;
    let att = &params.attenuation;
    let has_ambient = params.ambient > 0.0 && params.lights.iter().any(|l| l.ambient > 0.0);
    let has_specular = spec.model != SpecularModel::Off;
    let (mut ambient_sum, mut diffuse_sum, mut specular_sum) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    for (light, &to_light) in params.lights.iter().zip(to_lights) {
        let d = to_light.length();
        let l = safe_normalize(to_light);
        let c = DVec3::from(light.color);
        let k = attenuation(att.mode, d, att.kc, att.kl, att.kq);
        let ambient = params.ambient * light.ambient;
        let diffuse = if params.diffuse { light.diffuse * lambert_diffuse(n, l) } else { 0.0 };
        let (s_term, cosine) = specular_term(spec, n, l, v);
        let specular = spec.strength * light.specular * s_term * specular_map;
        let tint = if spec.tinted { s.base } else { DVec3::ONE };
        t.linear += k * c * ((ambient + diffuse) * s.base + specular * tint);
        let one = LightTerms {
            l,
            distance: d,
            n_dot_l: n.dot(l),
            specular_cosine: cosine,
            attenuation: k,
            ambient: k * c * ambient * s.base,
            diffuse: k * c * diffuse * s.base,
            specular: k * c * specular * tint,
        };
        ambient_sum += one.ambient;
        diffuse_sum += one.diffuse;
        specular_sum += one.specular;
        t.lights.push(one);
    }
    t.ambient = has_ambient.then_some(ambient_sum);
    t.diffuse = params.diffuse.then_some(diffuse_sum);
    t.specular = has_specular.then_some(specular_sum);
}

/// Decodes a texel value as the shader does after filtering (`Decode::Pow`), per channel.
pub fn decode_texture(c: DVec3, decode: Decode, gamma: f64) -> DVec3 {
    match decode {
        Decode::None => c,
        Decode::Pow => DVec3::new(gamma_decode(c.x, gamma), gamma_decode(c.y, gamma), gamma_decode(c.z, gamma)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lecture_numbers() {
        // (0.5)^(1/2.2) ≈ 0.73 and 0.73^2.2 ≈ 0.5.
        assert!((gamma_encode(0.5, 2.2) - 0.7297).abs() < 1e-4);
        assert!((gamma_decode(0.73, 2.2) - 0.5).abs() < 2e-3);
        // A doubled 0.5 shows as 0.218 against 1.0: more than 4.5× as bright.
        let shown = gamma_decode(0.5, 2.2);
        assert!((shown - 0.2176).abs() < 1e-4);
        assert!(1.0 / shown > 4.5);
    }

    #[test]
    fn srgb_round_trip_and_knee() {
        for i in 0..=1000 {
            let x = f64::from(i) / 1000.0;
            assert!((srgb_to_linear(linear_to_srgb(x)) - x).abs() < 1e-12);
        }
        // The curve is continuous at the knee (to the 4 digits the standard gives).
        assert!((12.92 * 0.003_130_8 - (1.055 * 0.003_130_8_f64.powf(1.0 / 2.4) - 0.055)).abs() < 1e-6);
        // notes/numerics.md: L ≈ 0.001315 is sRGB code 4 but pow(1/2.2) code 13.
        assert_eq!(store_code(linear_to_srgb(0.001315), TextureFormat::Unorm), 4);
        assert_eq!(store_code(gamma_encode(0.001315, 2.2), TextureFormat::Unorm), 13);
    }

    #[test]
    fn guards() {
        assert_eq!(safe_pow(0.0, 0.0), 1.0);
        assert_eq!(safe_pow(0.0, 0.1), 0.0);
        assert_eq!(safe_pow(-1e-7, 2.0), 0.0);
        assert_eq!(safe_normalize(DVec3::ZERO), DVec3::ZERO);
        let n = DVec3::Z;
        let v = DVec3::Z;
        // l = −v: Blinn's halfway vector is undefined; the limit is 0.
        assert_eq!(blinn_phong_specular(n, -v, v, 32.0), 0.0);
        // ⟨n,v⟩ one ulp above 1: rim is 0, cel stays at the top band.
        let v_over = DVec3::new(0.0, 0.0, 1.0 + f64::EPSILON);
        assert_eq!(rim_lighting(n, v_over, DVec3::ONE, 2.0), DVec3::ZERO);
        assert_eq!(cel_shading(n, v_over, DVec3::ONE, 3.0), DVec3::ONE);
        assert_eq!(cel_shading(n, -v, DVec3::ONE, 3.0), DVec3::ZERO);
        // d → 0 stays finite and equals the 1 cm cap.
        assert_eq!(attenuation(AttenuationMode::Quadratic, 0.0, 0.0, 0.0, 0.0), 1e4);
        assert_eq!(attenuation(AttenuationMode::Linear, 0.0, 0.0, 0.0, 0.0), 100.0);
        assert_eq!(attenuation(AttenuationMode::ConstantLinearQuadratic, 5.0, 0.0, 0.0, 0.0), 1e4);
        assert!(
            (attenuation(AttenuationMode::ConstantLinearQuadratic, 2.0, 1.0, 0.09, 0.032) - 1.0 / 1.308).abs() < 1e-12
        );
    }

    #[test]
    fn spherical_gaussian_error_matches_the_notes() {
        let max_err = |n: f64| {
            (0..=100_000)
                .map(|i| f64::from(i) / 100_000.0)
                .map(|x| (spherical_gaussian_pow(x, n) - x.powf(n)).abs())
                .fold(0.0, f64::max)
        };
        assert!((max_err(8.0) - 0.035).abs() < 0.001, "{}", max_err(8.0));
        assert!((max_err(32.0) - 0.0085).abs() < 0.0005, "{}", max_err(32.0));
        assert!((max_err(128.0) - 0.0021).abs() < 0.0002, "{}", max_err(128.0));
    }

    #[test]
    fn phong_cuts_off_past_90_degrees_blinn_does_not() {
        // Grazing light on a plane, eye on the same side: R·V < 0 but N·H > 0.
        let n = DVec3::Y;
        let l = DVec3::new(1.0, 0.1, 0.0).normalize();
        let v = DVec3::new(1.0, 0.3, 0.0).normalize();
        assert_eq!(phong_specular(n, l, v, 1.0), 0.0);
        assert!(blinn_phong_specular(n, l, v, 1.0) > 0.15);
    }

    #[test]
    fn default_scene_formula() {
        // At the sphere point facing the light and the eye, the composition equals the contract.
        let p = Params::default();
        let pos = DVec3::new(0.3, 0.4, 0.0);
        let pos = pos + DVec3::Z * (1.0 - pos.length_squared()).sqrt();
        let base = DVec3::new(1.0, 0.5, 0.31);
        let c = shade(&p, &Surface { position: pos, normal: pos, base });
        let n = pos;
        let l = (DVec3::splat(2.0) - pos).normalize();
        let v = (DVec3::new(0.0, 0.0, 3.0) - pos).normalize();
        let h = (l + v).normalize();
        let expect = 0.1 * base + n.dot(l).max(0.0) * base + DVec3::splat(0.5 * n.dot(h).max(0.0).powf(32.0));
        assert!((c - expect).abs().max_element() < 1e-12);
    }
}
