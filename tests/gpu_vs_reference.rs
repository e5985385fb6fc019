//! The GPU image of every preset against the f64 reference, at 640×480.
//!
//! Bar (issue #2): outside a 2-pixel band around silhouettes, ≥ 99.9% of pixels within 1
//! code per channel and none more than 2 codes off; the band is at most 10% of the image.
//! Within 2 pixels of an internal discontinuity (cel band edges, Phong's cut-off) a pixel is
//! not excluded but must land, within the same tolerance, on one of the two sides. Textured presets meet that bar with a
//! constant texture (their lighting tested exactly) and a mean-FLIP bar with the real one.
//! Each comparison is also shown to fail on a planted bug.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

mod common;

use image::RgbaImage;
use shadelab::compare::{CodeStats, flip_mean, reference_stats, write_failure_images};
use shadelab::gpu::Renderer;
use shadelab::reference::{self, Sampling};
use shadelab::scene::{SpecularModel, TextureFormat, TextureSource};
use shadelab::{Params, presets};

const W: u32 = 640;
const H: u32 = 480;
/// Band around discontinuities left out of the strict comparison, in pixels.
const BAND: u32 = 2;
const MAX_EXCLUDED: f64 = 0.10;
const MIN_WITHIN_1: f64 = 0.999;
/// Mean FLIP of the real-texture floor presets against the 4×4-supersampled reference.
/// Bounded by lavapipe (llvmpipe, LLVM 15.0.6, 256 bits): measured 0.0038–0.0061 (worst
/// srgb-texture-on, see the table `real_texture_presets_meet_the_flip_bar` prints); a missed
/// texture decode scores 0.187.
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
    let ok =
        stats.fraction_within_1() >= MIN_WITHIN_1 && stats.over_2 == 0 && stats.excluded_fraction() <= MAX_EXCLUDED;
    if !ok {
        report_failure(name, &gpu, &expected, &stats.to_string());
    }
    (stats, ok)
}

fn report_failure(name: &str, gpu: &RgbaImage, expected: &RgbaImage, numbers: &str) {
    let files = write_failure_images(&common::output_dir(), name, gpu, expected);
    eprintln!("{name}: outside the bar: {numbers}\n  images: {}", files.join(", "));
}

fn with_solid_texture(p: &Params) -> Params {
    let mut p = p.clone();
    if p.texture.source.is_some() {
        p.texture.source = Some(TextureSource::Solid(SOLID));
    }
    p
}

#[test]
fn every_preset_matches_the_centre_sampled_reference() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(&ctx);
    let mut failures = Vec::new();
    println!("adapter: {}", ctx.describe());
    for name in presets::names() {
        let p = with_solid_texture(&presets::load(name).expect("preset"));
        let (stats, ok) = strict(&mut renderer, name, &p, &p);
        println!("{name:20} {stats}");
        if !ok {
            failures.push(name);
        }
    }
    assert!(failures.is_empty(), "presets outside the bar: {failures:?}");
}

#[test]
fn real_texture_presets_meet_the_flip_bar() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(&ctx);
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
        &ctx,
        "return select(1.055 * pow(max(c, MIN_POSITIVE), 1.0 / 2.4) - 0.055, 12.92 * c, c <= 0.0031308);",
        "return pow(max(c, MIN_POSITIVE), 1.0 / 2.2);",
    );
    let p = presets::load("default").expect("preset");
    let (stats, ok) = strict(&mut r, "planted-pow22", &p, &p);
    assert!(!ok, "pow 2.2 for sRGB passed: {stats}");
    // Phong's R taken as reflect(l, n).
    let mut r = planted(&ctx, "let r = reflect(-l, n);", "let r = reflect(l, n);");
    let p = with_solid_texture(&presets::load("phong-8").expect("preset"));
    assert_eq!(p.specular.model, SpecularModel::Phong);
    let (stats, ok) = strict(&mut r, "planted-reflect", &p, &p);
    assert!(!ok, "reflect(l, n) passed: {stats}");
    // Rim without its clamp's upper end being respected: rim power ignored.
    let mut r = planted(&ctx, "return safe_pow(res, rim_power) * rim_color;", "return res * rim_color;");
    let p = presets::load("rim").expect("preset");
    let (stats, ok) = strict(&mut r, "planted-rim", &p, &p);
    assert!(!ok, "rim power ignored passed: {stats}");
    // A missed hardware decode: the GPU samples the sRGB texture as linear.
    let mut r = common::renderer(&ctx);
    let reference_params = with_solid_texture(&presets::load("gamma-on-linear").expect("preset"));
    let mut gpu_params = reference_params.clone();
    gpu_params.texture.format = TextureFormat::Unorm;
    let (stats, ok) = strict(&mut r, "planted-missed-decode", &gpu_params, &reference_params);
    assert!(!ok, "missed decode passed: {stats}");
}

#[test]
fn the_flip_comparison_catches_a_missed_texture_decode() {
    let ctx = common::gpu();
    let mut r = common::renderer(&ctx);
    let reference_params = presets::load("srgb-texture-on").expect("preset");
    let mut gpu_params = reference_params.clone();
    gpu_params.texture.format = TextureFormat::Unorm;
    let (flip, ..) = flip_against_supersampled(&mut r, &gpu_params, &reference_params);
    println!("missed decode: mean FLIP {flip:.4}");
    assert!(flip > MAX_FLIP, "a missed texture decode passed the FLIP bar: {flip:.4}");
}

/// Measured on lavapipe with the rim preset (the most normal-sensitive sphere preset):
/// 32 segments 88.2% within 1 code (max 17), 64: 99.06% (max 4), 96: 99.98% (max 2, at the
/// edge of the bar), 128: 100% (max 1). The default, 128, is the first with margin.
#[test]
fn default_tessellation_meets_the_bar_and_half_of_it_does_not() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(&ctx);
    let default = shadelab::scene::DEFAULT_SPHERE_SEGMENTS;
    for (segments, should_pass) in [(default / 2, false), (default, true)] {
        let mut p = presets::load("rim").expect("preset");
        p.scene.sphere_segments = segments;
        let (stats, ok) = strict(&mut renderer, &format!("tessellation-{segments}"), &p, &p);
        println!("{segments:4} segments: {stats}");
        assert_eq!(ok, should_pass, "{segments} segments: {stats}");
        if ok {
            assert!(stats.max_diff <= 1, "no margin left at {segments} segments: {stats}");
        }
    }
}

/// Every combination of shader encode and target format (gamma applied twice included)
/// matches the reference, and the background is code 26 in each.
#[test]
fn every_output_mode_matches_the_reference() {
    use shadelab::scene::{Encode, TargetFormat};
    let ctx = common::gpu();
    let mut renderer = common::renderer(&ctx);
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
