// The lecture's formulas, one function each. Twins of `src/shading.rs`, name for name and
// guard for guard; the render shader and the test harness both compose this very file.

const NORMALIZE_EPS2: f32 = 1e-30;
const MIN_LIGHT_DISTANCE: f32 = 0.01;
const MIN_ATTENUATION_DENOMINATOR: f32 = 1e-4;
// Smallest normal f32: denormal bases are lifted to it so pow's log2 never sees a flushed 0.
const MIN_POSITIVE: f32 = 1.17549435e-38;

const ATTENUATION_NONE: u32 = 0u;
const ATTENUATION_LINEAR: u32 = 1u;
const ATTENUATION_QUADRATIC: u32 = 2u;
const ATTENUATION_CLQ: u32 = 3u;

// pow(x, y) for x >= 0 with explicit limits: 0^y = 0 for y > 0, x^0 = 1. WGSL leaves
// pow(0, y) undefined (it is exp2(y * log2(x))), so both are chosen with select.
fn safe_pow(x: f32, y: f32) -> f32 {
    let p = pow(max(x, MIN_POSITIVE), y);
    return select(select(0.0, p, x > 0.0), 1.0, y == 0.0);
}

fn safe_pow3(c: vec3f, y: f32) -> vec3f {
    return vec3f(safe_pow(c.x, y), safe_pow(c.y, y), safe_pow(c.z, y));
}

// normalize(0) is undefined in WGSL; a zero vector makes every term that uses it 0. The
// select picks the scalar factor, not the vector: one select instead of three per call.
fn safe_normalize(v: vec3f) -> vec3f {
    let len2 = dot(v, v);
    return v * select(0.0, inverseSqrt(len2), len2 > NORMALIZE_EPS2);
}

fn lambert_diffuse(n: vec3f, l: vec3f) -> f32 {
    return max(dot(n, l), 0.0);
}

// Phong's cosine max(<v, reflect(-l, n)>, 0): 0 where the angle passes 90 degrees.
fn phong_cosine(n: vec3f, l: vec3f, v: vec3f) -> f32 {
    let r = reflect(-l, n);
    return max(dot(v, r), 0.0);
}

// Phong: cut off where the angle between v and the reflection passes 90 degrees.
fn phong_specular(n: vec3f, l: vec3f, v: vec3f, shininess: f32) -> f32 {
    return safe_pow(phong_cosine(n, l, v), shininess);
}

// Blinn-Phong's cosine max(<n, h>, 0), h = (l + v) / |l + v|; at l = -v, h = 0 and it is 0.
fn blinn_phong_cosine(n: vec3f, l: vec3f, v: vec3f) -> f32 {
    let h = safe_normalize(l + v);
    return max(dot(n, h), 0.0);
}

fn blinn_phong_specular(n: vec3f, l: vec3f, v: vec3f, shininess: f32) -> f32 {
    return safe_pow(blinn_phong_cosine(n, l, v), shininess);
}

// L_rim = C_rim * clamp(1 - <n,v>, 0, 1)^r; the clamp also removes an ulp overshoot past 1.
fn rim_lighting(n: vec3f, v: vec3f, rim_color: vec3f, rim_power: f32) -> vec3f {
    let res = clamp(1.0 - dot(n, v), 0.0, 1.0);
    return safe_pow(res, rim_power) * rim_color;
}

// L_cel = C * ceil(num * max(<n,v>, 0)) / num, with <n,v> also capped at 1 so an ulp
// overshoot cannot produce band num + 1.
fn cel_shading(n: vec3f, v: vec3f, cel_color: vec3f, bands: f32) -> vec3f {
    return cel_color * (cel_band(n, v, bands) / bands);
}

// The cel term's band index ceil(num * clamp(<n,v>, 0, 1)), 0..num.
fn cel_band(n: vec3f, v: vec3f, bands: f32) -> f32 {
    return ceil(clamp(dot(n, v), 0.0, 1.0) * bands);
}

// Falloff at distance d; d is at least 1 cm so 1/d and 1/d^2 stay finite.
fn attenuation(mode: u32, distance: f32, kc: f32, kl: f32, kq: f32) -> f32 {
    let d = max(distance, MIN_LIGHT_DISTANCE);
    switch mode {
        case ATTENUATION_LINEAR: { return 1.0 / d; }
        case ATTENUATION_QUADRATIC: { return 1.0 / (d * d); }
        case ATTENUATION_CLQ: { return 1.0 / max(kc + kl * d + kq * d * d, MIN_ATTENUATION_DENOMINATOR); }
        default: { return 1.0; }
    }
}

fn linear_to_srgb(x: f32) -> f32 {
    let c = max(x, 0.0);
    return select(1.055 * pow(max(c, MIN_POSITIVE), 1.0 / 2.4) - 0.055, 12.92 * c, c <= 0.0031308);
}

fn srgb_to_linear(x: f32) -> f32 {
    let c = max(x, 0.0);
    return select(pow((c + 0.055) / 1.055, 2.4), c / 12.92, c <= 0.04045);
}

fn gamma_encode(x: f32, gamma: f32) -> f32 {
    return safe_pow(x, 1.0 / gamma);
}

fn gamma_decode(x: f32, gamma: f32) -> f32 {
    return safe_pow(x, gamma);
}

// Fast-math stand-in for pow(x, n) on specular lobes: the Spherical Gaussian exp(-n (1 - x)).
// Max abs error 0.035 at n = 8, 0.0085 at n = 32, 0.0021 at n = 128 (notes/numerics.md);
// at x = 0 it gives exp(-n) instead of 0.
fn spherical_gaussian_pow(x: f32, n: f32) -> f32 {
    return exp(-n * (1.0 - clamp(x, 0.0, 1.0)));
}
