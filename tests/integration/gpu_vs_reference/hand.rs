//! Hand-computed pixels: the lecture's formulas worked out here in plain f64, no call into
//! `shadelab::shading` or the reference. The GPU may be 1 code off: it computes in f32 with
//! llvmpipe's own pow/exp2 (the default sphere ray-cast in f32), and a value a few
//! thousandths of a code from a half code can round either way; the reference (f64
//! throughout) must give exactly these codes, and no expected value lies within 0.03 of a
//! half code.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use super::*;

/// The hand-computed images are 65 × 49: odd, so the centre pixel's ray is the view axis.
const HAND_W: u32 = 65;
const HAND_H: u32 = 49;

/// The exact sRGB encode (IEC 61966-2-1) into code units, before rounding.
fn srgb_code(linear: f64) -> f64 {
    let x = linear.clamp(0.0, 1.0);
    255.0 * if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 }
}

/// The exact sRGB decode of an 8-bit code (what an sRGB texture format does per texel).
fn srgb_decode(code: u8) -> f64 {
    let x = f64::from(code) / 255.0;
    if x <= 0.040_45 { x / 12.92 } else { ((x + 0.055) / 1.055).powf(2.4) }
}

/// The ray through the centre of pixel (x, y) from the presets' camera: eye (0, 0, 3) looking
/// at the origin (down −Z), up +Y, vertical FOV 45°, aspect 65/49, image y pointing down.
fn hand_ray(x: u32, y: u32) -> DVec3 {
    let tan = 22.5_f64.to_radians().tan(); // 0.414214
    let sx = (2.0 * (f64::from(x) + 0.5) / f64::from(HAND_W) - 1.0) * tan * f64::from(HAND_W) / f64::from(HAND_H);
    let sy = (1.0 - 2.0 * (f64::from(y) + 0.5) / f64::from(HAND_H)) * tan;
    DVec3::new(sx, sy, -1.0).normalize()
}

const HAND_EYE: DVec3 = DVec3::new(0.0, 0.0, 3.0);

/// The default scene at pixel (x, y), in codes before rounding.
fn default_scene_by_hand(x: u32, y: u32) -> [f64; 3] {
    let d = hand_ray(x, y);
    // |eye + s·d|² = 1 ⇔ s² + 2(eye·d)s + |eye|² − 1 = 0; the nearer root is the visible hit.
    let b = HAND_EYE.dot(d);
    let disc = b * b - (HAND_EYE.length_squared() - 1.0);
    if disc < 0.0 {
        return [26.0; 3]; // background
    }
    let p = HAND_EYE + (-b - disc.sqrt()) * d;
    let n = p; // the unit sphere's normal is the point itself
    let l = (DVec3::splat(2.0) - p).normalize(); // light at (2, 2, 2)
    let v = (HAND_EYE - p).normalize();
    let h = (l + v).normalize();
    let base = DVec3::new(1.0, 0.5, 0.31);
    // 0.1·base + max(N·L, 0)·base + 0.5·pow(max(N·H, 0), 32), then the sRGB curve.
    let c = 0.1 * base + n.dot(l).max(0.0) * base + DVec3::splat(0.5 * n.dot(h).max(0.0).powf(32.0));
    [srgb_code(c.x), srgb_code(c.y), srgb_code(c.z)]
}

/// `attenuation-klq` with the texture a solid sRGB (200, 150, 110) at pixel (x, y).
fn klq_floor_by_hand(x: u32, y: u32) -> [f64; 3] {
    let d = hand_ray(x, y);
    // The floor's plane y = −0.5, kept where |x|, |z| ≤ 10.
    let s = (-0.5 - HAND_EYE.y) / d.y;
    let p = HAND_EYE + s * d;
    if s <= 0.0 || p.x.abs() > 10.0 || p.z.abs() > 10.0 {
        return [26.0; 3];
    }
    let n = DVec3::Y;
    let to_light = DVec3::new(1.2, 1.0, 2.0) - p;
    let dist = to_light.length();
    let l = to_light / dist;
    let v = (HAND_EYE - p).normalize();
    // Phong: R = reflect(−L, N) = −L + 2(N·L)N; pow(max(R·V, 0), 32).
    let r = -l + 2.0 * n.dot(l) * n;
    let spec = r.dot(v).max(0.0).powf(32.0);
    // Kc = 1, Kl = 0.09, Kq = 0.032.
    let k = 1.0 / (1.0 + 0.09 * dist + 0.032 * dist * dist);
    // The sRGB texture format decodes the texel: base in linear light.
    let base = DVec3::new(srgb_decode(200), srgb_decode(150), srgb_decode(110));
    // ambient 1.0 · light 0.2, diffuse light 0.5 · max(N·L, 0), specular 1 · 1 · spec (untinted).
    let c = k * ((1.0 * 0.2 + 0.5 * n.dot(l).max(0.0)) * base + DVec3::splat(spec));
    [srgb_code(c.x), srgb_code(c.y), srgb_code(c.z)]
}

/// Checks the named pixels: the hand value rounds to the pinned codes, the reference gives
/// them exactly and the GPU within 1 code.
fn check_hand_pixels(
    name: &str,
    p: &Params,
    pixels: &[(&str, (u32, u32), [u8; 3])],
    by_hand: fn(u32, u32) -> [f64; 3],
) {
    let ctx = common::gpu();
    let gpu = common::renderer(ctx).render_image(p, HAND_W, HAND_H).expect("gpu");
    let reference = reference::render(p, HAND_W, HAND_H, Sampling::Centre).expect("reference").to_rgba();
    for (pixel, (x, y), codes) in pixels {
        let hand = by_hand(*x, *y);
        let rounded = hand.map(|c| c.round().clamp(0.0, 255.0) as u8);
        assert_eq!(rounded, *codes, "{name} {pixel}: worked out {hand:?}");
        for c in hand.into_iter().filter(|c| *c < 255.0) {
            assert!((c - c.floor() - 0.5).abs() > 0.03, "{name} {pixel}: {c} is too near a half code");
        }
        let (g, r) = (gpu.get_pixel(*x, *y).0, reference.get_pixel(*x, *y).0);
        println!("{name} {pixel:12} ({x}, {y}): by hand {codes:?}, GPU {:?}, reference {:?}", &g[..3], &r[..3]);
        assert_eq!(&r[..3], codes, "{name} {pixel}: reference");
        let off = (0..3).map(|c| g[c].abs_diff(codes[c])).max().unwrap_or(0);
        assert!(off <= 1, "{name} {pixel}: GPU {:?} is {off} codes off {codes:?}", &g[..3]);
    }
}

#[test]
fn hand_computed_pixels_of_the_default_scene() {
    let p = Params::default();
    check_hand_pixels(
        "default",
        &p,
        &[
            // Ray (0, 0, −1) hits (0, 0, 1); n = v = (0, 0, 1), l = (2, 2, 1)/3, N·L = 1/3,
            // h = (1, 1, 2)/√6, N·H = 0.8165, 0.5·0.8165^32 = 0.00076: linear (0.43409,
            // 0.21743, 0.13510), codes 175.99, 128.43, 102.81.
            ("centre", (32, 24), [176, 128, 103]),
            // Hit (0.2817, 0.2817, 0.9172): N·L = 0.7372, N·H = 0.99744, 0.5·N·H^32 = 0.4606:
            // linear (1.298, 0.8792, 0.7202), red clamped; codes 255, 240.95, 220.61.
            ("highlight", (40, 16), [255, 241, 221]),
            // Hit (−0.4308, −0.2154, 0.8763): N·L = −0.155 (unlit), N·H = 0.340 (^32 ≈ 1e-15):
            // 0.1·base = (0.1, 0.05, 0.031), codes 89.04, 63.19, 49.24.
            ("shadow", (20, 30), [89, 63, 49]),
            // No hit: the clear colour.
            ("background", (0, 0), [26, 26, 26]),
        ],
        default_scene_by_hand,
    );
}

#[test]
fn hand_computed_pixels_of_the_attenuation_floor() {
    let p = with_solid_texture(&presets::load("attenuation-klq").expect("preset"));
    assert_eq!(p.texture.format, TextureFormat::Srgb);
    check_hand_pixels(
        "attenuation-klq",
        &p,
        &[
            // Ray (0, −0.3760, −0.9266) meets y = −0.5 at (0, −0.5, 1.7677), 1.9349 from the
            // light: k = 1/(1 + 0.09·1.9349 + 0.032·1.9349²) = 0.77283; N·L = 0.77522;
            // R·V = 0.1802 (^32 ≈ 1e-24); base = sRGB decode of (200, 150, 110) =
            // (0.57758, 0.30499, 0.15593): codes 140.01, 104.02, 75.24.
            ("bottom", (32, 48), [140, 104, 75]),
            // Hit (−0.55, −0.5, 1.5213), d = 2.3541, k = 0.71984, N·L = 0.63719; R·V < 0:
            // Phong's cut-off side, no specular. Codes 127.93, 94.77, 68.24.
            ("left", (10, 44), [128, 95, 68]),
            // Hit (0.71875, −0.5, 1.1516), d = 1.7892, k = 0.79147, N·L = 0.83835, R·V < 0.
            // Codes 144.98, 107.83, 78.11.
            ("right", (55, 40), [145, 108, 78]),
            // Hit (0, −0.5, −6.858), the farthest row on the floor: codes 53.89, 38.02, 25.33.
            ("far", (32, 27), [54, 38, 25]),
            // The row above meets the plane at z = −11.8, past the quad's far edge (which
            // projects to y = 26.77): background.
            ("past the edge", (32, 26), [26, 26, 26]),
        ],
        klq_floor_by_hand,
    );
}
