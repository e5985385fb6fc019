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

mod hand;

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
