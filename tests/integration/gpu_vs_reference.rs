//! The GPU image of every preset against the f64 reference, at 640×480.
//!
//! Bar, measured on lavapipe (llvmpipe, LLVM 15.0.6, 256 bits) and asserted as measured:
//! outside a 2-pixel band around silhouettes, every pixel within 1 code per channel (100 %,
//! max 1 code); the band is at most 10% of the image. Within 2 pixels of an internal
//! discontinuity (cel band edges, Phong's cut-off) a pixel is not excluded but must land,
//! within the same tolerance, on one of the two sides. Textured presets meet that bar with a
//! constant texture (their lighting tested exactly) and a mean-FLIP bar with the real one.
//! The reference shares no camera, UV or mip code with the GPU path (`src/reference/`), and
//! each comparison is shown to fail on a planted bug, the camera's, UVs' and mips' included;
//! hand-computed pixels pin both renderers to the lecture's formulas.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::common;

use glam::DVec3;
use image::RgbaImage;
use shadelab::compare::{CodeStats, flip_mean, reference_stats, write_failure_images};
use shadelab::gpu::Renderer;
use shadelab::reference::texture::MipTexture;
use shadelab::reference::{self, Sampling};
use shadelab::scene::{Object, Quality, SpecularModel, SphereDraw, TextureFormat, TextureSource};
use shadelab::{Params, presets};

const W: u32 = 640;
const H: u32 = 480;
/// Band around discontinuities left out of the strict comparison, in pixels.
const BAND: u32 = 2;
const MAX_EXCLUDED: f64 = 0.10;
/// Largest code difference allowed outside the band: measured 1 on every preset (lavapipe);
/// 0 is out of reach, since f32 arithmetic rounds some values just across a half code.
const MAX_CODE_DIFF: u8 = 1;
/// Mean FLIP of the real-texture floor presets against the 4×4-supersampled reference.
/// Bounded by lavapipe (llvmpipe, LLVM 15.0.6, 256 bits): measured 0.0043–0.0076 against the
/// reference's own f64 mips (worst the two specular-map presets, 0.0076, then
/// srgb-texture-on, 0.0071; see the table
/// `real_texture_presets_meet_the_flip_bar` prints); a missed texture decode scores 0.188,
/// floor UVs scaled by 1.01 score 0.065.
const MAX_FLIP: f64 = 0.008;
/// Rays per pixel side of the supersampled reference.
const SUPERSAMPLES: u32 = 4;

/// A constant texture in place of the real one, so textured lighting is tested exactly.
const SOLID: [u8; 3] = [200, 150, 110];

fn strict(renderer: &mut Renderer, name: &str, gpu_params: &Params, ref_params: &Params) -> (CodeStats, bool) {
    let gpu = renderer.render_image(gpu_params, W, H).unwrap_or_else(|e| panic!("{name}: {e}"));
    let reference = reference::render(ref_params, W, H, Sampling::Centre).unwrap_or_else(|e| panic!("{name}: {e}"));
    let expected = reference.to_rgba();
    let stats = reference_stats(&gpu, &reference, BAND).expect("comparable images");
    let ok = stats.max_diff <= MAX_CODE_DIFF && stats.over_1 == 0 && stats.excluded_fraction() <= MAX_EXCLUDED;
    if !ok {
        report_failure(name, &gpu, &expected, &stats.to_string());
    }
    (stats, ok)
}

fn report_failure(name: &str, gpu: &RgbaImage, expected: &RgbaImage, numbers: &str) {
    let files = write_failure_images(&common::output_dir(), name, gpu, expected);
    eprintln!("{name}: outside the bar: {numbers}\n  images: {}", files.join(", "));
}

/// A constant mid-grey specular map in place of the real one: 128 reads as 0.502 linear and
/// 0.216 through an sRGB format, so the two map presets still differ.
const SOLID_MAP: [u8; 3] = [128, 128, 128];

fn with_solid_texture(p: &Params) -> Params {
    let mut p = p.clone();
    if p.texture.source.is_some() {
        p.texture.source = Some(TextureSource::Solid(SOLID));
    }
    if p.specular_map.source.is_some() {
        p.specular_map.source = Some(TextureSource::Solid(SOLID_MAP));
    }
    p
}

#[test]
fn every_preset_matches_the_centre_sampled_reference() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let mut failures = Vec::new();
    println!("adapter: {}", ctx.describe());
    for name in presets::names() {
        let p = with_solid_texture(&presets::load(name).expect("preset"));
        // Sphere presets draw the analytic sphere by default; the mesh meets the bar too.
        let mesh = (p.scene.object != Object::Floor)
            .then(|| Params { quality: Quality { sphere: SphereDraw::Mesh, ..p.quality }, ..p.clone() });
        for (label, p) in
            std::iter::once((name.to_owned(), p.clone())).chain(mesh.map(|m| (format!("{name} (mesh)"), m)))
        {
            let (stats, ok) = strict(&mut renderer, &label, &p, &p);
            println!("{label:20} {stats}");
            if !ok {
                failures.push(label);
            }
        }
    }
    assert!(failures.is_empty(), "presets outside the bar: {failures:?}");
}

#[test]
fn real_texture_presets_meet_the_flip_bar() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let mut failures = Vec::new();
    for name in presets::names() {
        let p = presets::load(name).expect("preset");
        if p.texture.source.is_none() {
            continue;
        }
        let (flip, gpu, expected) = flip_against_supersampled(&mut renderer, &p, &p);
        println!("{name:20} mean FLIP {flip:.4} (bar {MAX_FLIP})");
        if flip > MAX_FLIP {
            report_failure(name, &gpu, &expected, &format!("mean FLIP {flip:.4}"));
            failures.push(name);
        }
    }
    assert!(failures.is_empty(), "presets over the FLIP bar: {failures:?}");
}

fn flip_against_supersampled(
    renderer: &mut Renderer,
    gpu_params: &Params,
    ref_params: &Params,
) -> (f64, RgbaImage, RgbaImage) {
    let gpu = renderer.render_image(gpu_params, W, H).expect("gpu");
    let expected =
        reference::render(ref_params, W, H, Sampling::Supersampled(SUPERSAMPLES)).expect("reference").to_rgba();
    (flip_mean(&gpu, &expected).expect("comparable images"), gpu, expected)
}

/// A renderer whose shaders carry a planted bug.
fn planted(ctx: &shadelab::gpu::GpuContext, from: &str, to: &str) -> Renderer {
    let source = shadelab::gpu::render_shader_source();
    assert!(source.contains(from), "the planted bug's target '{from}' is not in the shader");
    Renderer::with_shader_source(&ctx.device, &ctx.queue, &source.replacen(from, to, 1))
        .expect("planted shader compiles")
}

#[test]
fn the_strict_comparison_catches_planted_bugs() {
    let ctx = common::gpu();
    // pow(1/2.2) in place of the exact sRGB curve, on the default scene.
    let mut r = planted(
        ctx,
        "return select(1.055 * pow(max(c, MIN_POSITIVE), 1.0 / 2.4) - 0.055, 12.92 * c, c <= 0.0031308);",
        "return pow(max(c, MIN_POSITIVE), 1.0 / 2.2);",
    );
    let p = presets::load("default").expect("preset");
    let (stats, ok) = strict(&mut r, "planted-pow22", &p, &p);
    assert!(!ok, "pow 2.2 for sRGB passed: {stats}");
    // Phong's R taken as reflect(l, n).
    let mut r = planted(ctx, "let r = reflect(-l, n);", "let r = reflect(l, n);");
    let p = with_solid_texture(&presets::load("phong-8").expect("preset"));
    assert_eq!(p.specular.model, SpecularModel::Phong);
    let (stats, ok) = strict(&mut r, "planted-reflect", &p, &p);
    assert!(!ok, "reflect(l, n) passed: {stats}");
    // Rim without its clamp's upper end being respected: rim power ignored.
    let mut r = planted(ctx, "return safe_pow(res, rim_power) * rim_color;", "return res * rim_color;");
    let p = presets::load("rim").expect("preset");
    let (stats, ok) = strict(&mut r, "planted-rim", &p, &p);
    assert!(!ok, "rim power ignored passed: {stats}");
    // A missed hardware decode: the GPU samples the sRGB texture as linear.
    let mut r = common::renderer(ctx);
    let reference_params = with_solid_texture(&presets::load("gamma-on-linear").expect("preset"));
    let mut gpu_params = reference_params.clone();
    gpu_params.texture.format = TextureFormat::Unorm;
    let (stats, ok) = strict(&mut r, "planted-missed-decode", &gpu_params, &reference_params);
    assert!(!ok, "missed decode passed: {stats}");
    // The specular map ignored by the shader, on the map preset stored as sRGB.
    let mut r = planted(ctx, MAP_SAMPLE, "return 1.0;");
    let p = with_solid_texture(&presets::load("srgb-specular-map-srgb").expect("preset"));
    let (stats, ok) = strict(&mut r, "planted-map-ignored", &p, &p);
    assert!(!ok, "an ignored specular map passed: {stats}");
}

/// The shader's one read of the specular map (planted bugs replace it).
const MAP_SAMPLE: &str = "return textureSample(specular_map, material_sampler, uv).r;";

/// Per pixel, how much darker `b` is than `a` (sum of the three codes; negative: brighter).
fn darker(a: &RgbaImage, b: &RgbaImage) -> Vec<i32> {
    a.pixels().zip(b.pixels()).map(|(x, y)| (0..3).map(|c| i32::from(x[c]) - i32::from(y[c])).sum()).collect()
}

/// The map stored as sRGB darkens the highlight wherever the map is neither 0 nor 1, and
/// never brightens a pixel; the reference agrees. Fails with the map's read planted away.
#[test]
fn a_specular_map_stored_as_srgb_darkens_the_highlight() {
    let ctx = common::gpu();
    let (linear, srgb) =
        (presets::load("srgb-specular-map-linear").unwrap(), presets::load("srgb-specular-map-srgb").unwrap());
    let count = |r: &mut Renderer| {
        let d = darker(&r.render_image(&linear, W, H).unwrap(), &r.render_image(&srgb, W, H).unwrap());
        (d.iter().filter(|&&x| x > 3).count(), d.iter().copied().min().unwrap_or(0))
    };
    let (dark, brightest) = count(&mut common::renderer(ctx));
    let reference = |p: &Params| reference::render(p, W, H, Sampling::Centre).unwrap().to_rgba();
    let ref_dark = darker(&reference(&linear), &reference(&srgb)).iter().filter(|&&x| x > 3).count();
    println!("sRGB map darker by > 3 codes: GPU {dark} px, reference {ref_dark} px; most brightened {brightest}");
    // Measured on lavapipe (llvmpipe): GPU 25987 px, reference 25969 px of 307200; at most
    // 1 code brighter (rounding).
    assert!(dark > 20000 && ref_dark > 20000, "GPU {dark}, reference {ref_dark}");
    assert!(brightest >= -1, "a pixel got brighter by {} codes", -brightest);
    let (planted_dark, _) = count(&mut planted(ctx, MAP_SAMPLE, "return 1.0;"));
    assert_eq!(planted_dark, 0, "the planted shader ignores the map and its format");
}

#[test]
fn the_flip_comparison_catches_a_missed_texture_decode() {
    let ctx = common::gpu();
    let mut r = common::renderer(ctx);
    let reference_params = presets::load("srgb-texture-on").expect("preset");
    let mut gpu_params = reference_params.clone();
    gpu_params.texture.format = TextureFormat::Unorm;
    let (flip, ..) = flip_against_supersampled(&mut r, &gpu_params, &reference_params);
    println!("missed decode: mean FLIP {flip:.4}");
    assert!(flip > MAX_FLIP, "a missed texture decode passed the FLIP bar: {flip:.4}");
}

/// Measured on lavapipe with the rim preset (the most normal-sensitive sphere preset):
/// 32 segments 88.2% within 1 code (max 17), 64: 99.06% (max 4), 96: 99.98% (max 2),
/// 128: 100% (max 1). The default, 128, is the first that meets the bar.
#[test]
fn default_tessellation_meets_the_bar_and_half_of_it_does_not() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let default = shadelab::scene::DEFAULT_SPHERE_SEGMENTS;
    for (segments, should_pass) in [(default / 2, false), (default, true)] {
        let mut p = presets::load("rim").expect("preset");
        p.scene.sphere_segments = segments;
        p.quality.sphere = SphereDraw::Mesh;
        let (stats, ok) = strict(&mut renderer, &format!("tessellation-{segments}"), &p, &p);
        println!("{segments:4} segments: {stats}");
        assert_eq!(ok, should_pass, "{segments} segments: {stats}");
    }
}

/// Every combination of shader encode and target format (gamma applied twice included)
/// matches the reference, and the background is code 26 in each.
#[test]
fn every_output_mode_matches_the_reference() {
    use shadelab::scene::{Encode, TargetFormat};
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    for encode in [Encode::None, Encode::Pow, Encode::Srgb] {
        for target in [TargetFormat::Unorm, TargetFormat::Srgb] {
            let mut p = Params::default();
            p.output.encode = encode;
            p.output.target = target;
            let name = format!("output-{encode:?}-{target:?}");
            let (stats, ok) = strict(&mut renderer, &name, &p, &p);
            println!("{name:24} {stats}");
            assert!(ok, "{name}: {stats}");
            let img = renderer.render_image(&p, 16, 16).expect("render");
            assert_eq!(img.get_pixel(0, 0).0, [26, 26, 26, 255], "{name}: background");
        }
    }
}

// ---------------------------------------------------------------------------------------
// Planted camera, UV and mip bugs: what shared code used to hide from the comparison.

/// The vertex shader's clip position, where a wrong projection would show.
const CLIP_LINE: &str = "out.clip = globals.clip_from_world * vec4f(in.position, 1.0);";

/// The analytic sphere's quad (`vs_sphere`), where the same bug would show.
const SPHERE_CLIP_LINE: &str = "out.clip = globals.clip_from_world * vec4f(world, 1.0);";

#[test]
fn the_strict_comparison_catches_a_wrong_aspect_or_field_of_view() {
    let ctx = common::gpu();
    let analytic = Params::default();
    assert_eq!(analytic.quality.sphere, SphereDraw::Analytic, "the default sphere");
    let mesh = Params { quality: Quality { sphere: SphereDraw::Mesh, ..analytic.quality }, ..analytic.clone() };
    for (p, line) in [(&mesh, CLIP_LINE), (&analytic, SPHERE_CLIP_LINE)] {
        for (name, scale) in
            [("planted-aspect", "out.clip.x *= 1.02;"), ("planted-fov", "out.clip.x *= 1.02;\n    out.clip.y *= 1.02;")]
        {
            let mut r = planted(ctx, line, &format!("{line}\n    {scale}"));
            let name = format!("{name}-{:?}", p.quality.sphere);
            let (stats, ok) = strict(&mut r, &name, p, p);
            println!("{name:20} {stats}");
            assert!(!ok, "{name} passed: {stats}");
        }
    }
}

#[test]
fn the_flip_comparison_catches_floor_uvs_scaled_by_1_percent() {
    let ctx = common::gpu();
    let mut r = planted(ctx, "out.uv = in.uv;", "out.uv = in.uv * 1.01;");
    let p = presets::load("srgb-texture-on").expect("preset");
    let (flip, gpu, expected) = flip_against_supersampled(&mut r, &p, &p);
    println!("floor UVs × 1.01: mean FLIP {flip:.4} (bar {MAX_FLIP})");
    if flip <= MAX_FLIP {
        report_failure("planted-uv-scale", &gpu, &expected, &format!("mean FLIP {flip:.4}"));
    }
    assert!(flip > MAX_FLIP, "floor UVs scaled by 1.01 passed the FLIP bar: {flip:.4}");
}

/// Largest difference of a mip texel from the reference's level, in codes (0..255).
fn mip_difference(levels: &[RgbaImage], reference: &MipTexture) -> f64 {
    assert_eq!(levels.len(), reference.levels().len(), "mip count");
    let mut worst: f64 = 0.0;
    for (level, expected) in levels.iter().zip(reference.levels()) {
        assert_eq!(level.dimensions(), (expected.width, expected.height), "mip size");
        for (p, e) in level.pixels().zip(&expected.texels) {
            let e = reference.stored(*e) * 255.0;
            for (c, e) in [e.x, e.y, e.z].into_iter().enumerate() {
                worst = worst.max((f64::from(p[c]) - e).abs());
            }
        }
    }
    worst
}

/// The GPU path's mip chain (`texture::mip_chain`, uploaded level by level) against the
/// reference's own levels, built in f64 from the same base image. Each 8-bit level rounds to
/// half a code and the next is built from the rounded one, so the error grows down the chain:
/// measured 1.14 codes worst over the wood's 10 levels, 0.48 on a 1-texel checker. Averaging
/// sRGB codes instead of light (the planted bug) is 28.4 codes off on the wood, 59.5 on the
/// checker.
#[test]
fn the_gpu_mip_chain_matches_the_reference_levels_and_a_code_averaged_one_does_not() {
    let wood = shadelab::texture::load(&TextureSource::Wood).expect("wood");
    let checker = RgbaImage::from_fn(64, 64, |x, y| {
        let v = if (x + y) % 2 == 0 { 255 } else { 0 };
        image::Rgba([v, v, v, 255])
    });
    for (name, base) in [("wood", &wood), ("checker", &checker)] {
        let reference = MipTexture::new(base, TextureFormat::Srgb, true);
        let gpu = mip_difference(&shadelab::texture::mip_chain(base, true), &reference);
        let codes = mip_difference(&shadelab::texture::mip_chain(base, false), &reference);
        println!("{name:8} linear-light chain: max {gpu:.3} codes off; code-averaged chain: max {codes:.3}");
        assert!(gpu <= MAX_MIP_CODES, "{name}: the GPU's mip chain is {gpu:.3} codes off the reference");
        assert!(codes > MAX_MIP_CODES, "{name}: a code-averaged chain passed: {codes:.3} codes off");
    }
}

/// Bound of the mip chain test: the measured 1.14 codes and a margin of a tenth of a code.
const MAX_MIP_CODES: f64 = 1.25;

/// The reference's rays, built without matrices, land where the GPU's `clip_from_world`
/// puts them: each hit point projects back to its pixel's centre. A 2 % wrong field of view
/// in the matrix moves them by pixels.
#[test]
fn the_reference_rays_and_the_gpu_matrices_agree_on_every_preset() {
    use glam::DVec4;
    let (w, h) = (64, 48);
    let worst = |p: &Params, clip: glam::DMat4| -> f64 {
        let rays = reference::Rays::new(&p.camera, w, h);
        let mut worst: f64 = 0.0;
        for (px, py) in [(0.5, 0.5), (10.5, 40.5), (32.5, 24.5), (63.5, 0.5), (50.5, 30.5)] {
            let point = rays.eye + 2.5 * rays.direction(px, py);
            let c = clip * DVec4::from((point, 1.0));
            let (x, y) = ((c.x / c.w + 1.0) / 2.0 * f64::from(w), (1.0 - c.y / c.w) / 2.0 * f64::from(h));
            worst = worst.max((x - px).abs()).max((y - py).abs());
        }
        worst
    };
    for name in presets::names() {
        let mut p = presets::load(name).expect("preset");
        p.camera.yaw = 30.0;
        p.camera.pitch = -20.0;
        let clip = shadelab::gpu::clip_from_world(&p.camera, shadelab::gpu::Tile::whole(w, h), w, h);
        let off = worst(&p, clip);
        assert!(off < 1e-9, "{name}: reference rays {off} px off the GPU's projection");
        let mut wrong = p.clone();
        wrong.camera.fov_y *= 1.02;
        let planted = worst(&p, shadelab::gpu::clip_from_world(&wrong.camera, shadelab::gpu::Tile::whole(w, h), w, h));
        assert!(planted > 0.3, "{name}: a 2 % wrong field of view moved the rays by only {planted} px");
    }
}

// ---------------------------------------------------------------------------------------
// Hand-computed pixels: the lecture's formulas worked out here in plain f64, no call into
// `shadelab::shading` or the reference. The GPU may be 1 code off: it computes in f32 with
// llvmpipe's own pow/exp2, the sphere is a 128-segment mesh, and a value a few thousandths
// of a code from a half code can round either way; the reference (f64 throughout) must
// give exactly these codes, and no expected value lies within 0.03 of a half code.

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
