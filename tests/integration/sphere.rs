//! The analytic sphere (`shaders/sphere.wgsl`, `Quality.sphere = Analytic`) against the f64
//! reference, which intersects the same exact spheres: its silhouette, normals, depth, UVs and
//! MSAA coverage. Each check is shown to fail on a planted bug.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::common;

use image::RgbaImage;
use shadelab::compare::{CodeStats, code_stats, flip_mean, reference_stats};
use shadelab::gpu::Renderer;
use shadelab::reference::{self, Sampling};
use shadelab::scene::{Object, SphereDraw, TextureSource};
use shadelab::{Params, presets};

const W: u32 = 640;
const H: u32 = 480;

fn analytic(p: &Params) -> Params {
    let mut p = p.clone();
    p.quality.sphere = SphereDraw::Analytic;
    p
}

/// The single-view presets made of spheres.
fn sphere_presets() -> Vec<(&'static str, Params)> {
    presets::names()
        .map(|n| (n, presets::load(n).expect("preset")))
        .filter(|(_, p)| matches!(p.scene.object, Object::Sphere | Object::Spheres))
        .collect()
}

fn planted(from: &str, to: &str) -> Renderer {
    let ctx = common::gpu();
    let source = shadelab::gpu::render_shader_source();
    assert!(source.contains(from), "the planted bug's target '{from}' is not in the shader");
    Renderer::with_shader_source(&ctx.device, &ctx.queue, &source.replacen(from, to, 1))
        .expect("planted shader compiles")
}

/// Against the centre-sampled reference with a `band`-pixel silhouette band left out.
fn centre_stats(r: &mut Renderer, p: &Params, band: u32) -> (CodeStats, RgbaImage) {
    let gpu = r.render_image(p, W, H).expect("gpu");
    let reference = reference::render(p, W, H, Sampling::Centre).expect("reference");
    (reference_stats(&gpu, &reference, band).expect("comparable"), gpu)
}

/// Silhouette band of the strict comparison: none. The analytic sphere's pixel-centre ray test
/// is the reference's, so the silhouette itself is within 1 code too (measured on lavapipe:
/// every sphere preset 100 % within 1 code with no band, max 1, mean < 0.0001; the 128-segment
/// mesh needs the 2-pixel band and has mean 0.019–0.068 outside it).
const BAND: u32 = 0;

fn strict_ok(s: &CodeStats) -> bool {
    s.max_diff <= 1 && s.over_1 == 0
}

#[test]
fn analytic_sphere_presets_match_the_reference_up_to_the_silhouette() {
    let ctx = common::gpu();
    let mut r = common::renderer(ctx);
    let mut failures = Vec::new();
    for (name, p) in sphere_presets() {
        let (s, _) = centre_stats(&mut r, &analytic(&p), BAND);
        println!("{name:20} analytic, no band: {s}");
        if !strict_ok(&s) {
            failures.push(name);
        }
    }
    assert!(failures.is_empty(), "outside the bar: {failures:?}");
}

/// A row of spheres seen from the side, so that they occlude each other.
fn overlapping_row() -> Params {
    let mut p = analytic(&presets::load("spheres-rim").expect("preset"));
    p.camera.yaw = 70.0;
    p.camera.pitch = 15.0;
    p
}

#[test]
fn occluding_spheres_match_the_reference() {
    let ctx = common::gpu();
    let mut r = common::renderer(ctx);
    let (s, _) = centre_stats(&mut r, &overlapping_row(), BAND);
    println!("overlapping row: {s}");
    assert!(strict_ok(&s), "{s}");
}

/// Planted bugs in `sphere.wgsl`, each outside the strict bar on a sphere scene.
#[test]
fn the_strict_comparison_catches_planted_sphere_bugs() {
    let cases = [
        // The normal from the world position, not from the centre: wrong on the row's outer
        // spheres.
        (
            "spheres-rim",
            "let n = centre.relative / in.sphere.w;",
            "let n = (in.sphere.xyz + centre.relative) / in.sphere.w;",
        ),
        // Depth not divided by w: beyond the far plane, every fragment fails the depth test.
        ("default", "s.depth = dot(in.depth_z, p) / dot(in.depth_w, p);", "s.depth = dot(in.depth_z, p);"),
        // The depth's rows swapped: depth w / z, beyond the far plane everywhere.
        (
            "default",
            "out.depth_z = vec4f(m[0].z, m[1].z, m[2].z, m[3].z);",
            "out.depth_z = vec4f(m[0].w, m[1].w, m[2].w, m[3].w);",
        ),
        // The quad at the centre's distance with the silhouette circle's radius: smaller than
        // the tangent cone there, so it clips the silhouette.
        ("default", "let along = d - r * r / d;", "let along = d;"),
        // The far hit instead of the near one: the back of the sphere, lit from behind.
        (
            "default",
            "out.relative = closest - dir * sqrt(max(h2, 0.0));",
            "out.relative = closest + dir * sqrt(max(h2, 0.0));",
        ),
    ];
    for (preset, from, to) in cases {
        let mut r = planted(from, to);
        let p = analytic(&presets::load(preset).expect("preset"));
        let (s, _) = centre_stats(&mut r, &p, BAND);
        println!("planted `{to}` on {preset}: {s}");
        assert!(!strict_ok(&s), "`{to}` passed the bar: {s}");
    }
}

/// Mean code error in the 1-pixel silhouette band and over the whole image, against the
/// 4×4-supersampled reference.
fn silhouette_errors(r: &mut Renderer, p: &Params, reference: &reference::ReferenceImage) -> (f64, f64) {
    let gpu = r.render_image(p, W, H).expect("gpu");
    let expected = reference.to_rgba();
    let outside: Vec<bool> = reference.silhouette_mask(1).iter().map(|m| !m).collect();
    let band = code_stats(&gpu, &expected, Some(&outside)).expect("comparable");
    let all = code_stats(&gpu, &expected, None).expect("comparable");
    (band.mean_diff, all.mean_diff)
}

/// Upper bound of the silhouette band's mean code error at MSAA 4, measured on lavapipe:
/// 4.60 (MSAA 1: 15.5; the 128-segment mesh at MSAA 4: 5.80; every sample covered wherever
/// one is, the planted bug: 24.7).
const MSAA4_BAND_MEAN: f64 = 4.8;

#[test]
fn msaa4_coverage_comes_from_the_ray_test_per_sample() {
    let ctx = common::gpu();
    let mut r = common::renderer(ctx);
    let base = analytic(&Params::default());
    let reference = reference::render(&base, W, H, Sampling::Supersampled(4)).expect("reference");
    let msaa = |p: &Params, n: u32| Params { quality: shadelab::scene::Quality { msaa: n, ..p.quality }, ..p.clone() };
    let (one_band, one_all) = silhouette_errors(&mut r, &msaa(&base, 1), &reference);
    let (four_band, four_all) = silhouette_errors(&mut r, &msaa(&base, 4), &reference);
    let mesh =
        Params { quality: shadelab::scene::Quality { sphere: SphereDraw::Mesh, ..base.quality }, ..base.clone() };
    let (mesh_band, mesh_all) = silhouette_errors(&mut r, &msaa(&mesh, 4), &reference);
    // fs_sphere's output (the first sphere fragment in the source).
    let mut planted = planted("s.depth, s.mask);", "s.depth, select(0u, 15u, s.mask != 0u));");
    let (ones_band, ones_all) = silhouette_errors(&mut planted, &msaa(&base, 4), &reference);
    println!("silhouette band mean / image mean, codes: analytic MSAA 1 {one_band:.3} / {one_all:.4}");
    println!("  analytic MSAA 4 {four_band:.3} / {four_all:.4}; mesh MSAA 4 {mesh_band:.3} / {mesh_all:.4}");
    println!("  planted all-ones sample_mask {ones_band:.3} / {ones_all:.4}");
    assert!(four_band <= MSAA4_BAND_MEAN, "{four_band}");
    assert!(ones_band > 1.5 * four_band, "the planted mask is not caught: {ones_band} vs {four_band}");
}

/// The wood texture on the sphere: its seam (u = 0, facing the default camera) runs down the
/// middle of the image. Turned by 0.3° so that it crosses the middle of 2×2 fragment quads:
/// at yaw 0 it lies between two quads, where no derivative sees the wrap.
fn wood_sphere() -> Params {
    let mut p = analytic(&Params::default());
    p.texture.source = Some(TextureSource::Wood);
    p.camera.yaw = 0.3;
    p
}

/// Largest code difference in the seam's columns, and the mean FLIP of the image.
fn seam_error(r: &mut Renderer, p: &Params, expected: &RgbaImage) -> (u8, f64) {
    let gpu = r.render_image(p, W, H).expect("gpu");
    let mut worst = 0u8;
    for y in H / 4..3 * H / 4 {
        for x in W / 2 - 6..W / 2 + 6 {
            let (a, b) = (gpu.get_pixel(x, y).0, expected.get_pixel(x, y).0);
            for c in 0..3 {
                worst = worst.max(a[c].abs_diff(b[c]));
            }
        }
    }
    (worst, flip_mean(&gpu, expected).expect("comparable"))
}

/// Bounds measured on lavapipe against the 4×4-supersampled reference: the seam's columns
/// at most 3 codes off and mean FLIP 0.0055 (the 128-segment mesh: 3 and 0.0056); with the
/// hardware's derivative across the wrap the seam's pixels jump to the smallest mip level, 56
/// codes off.
const SEAM_MAX_CODE: u8 = 4;
const WOOD_SPHERE_FLIP: f64 = 0.006;

#[test]
fn the_texture_seam_keeps_its_mip_level() {
    let ctx = common::gpu();
    let mut r = common::renderer(ctx);
    let p = wood_sphere();
    let expected = reference::render(&p, W, H, Sampling::Supersampled(4)).expect("reference").to_rgba();
    let (seam, flip) = seam_error(&mut r, &p, &expected);
    let mesh = Params { quality: shadelab::scene::Quality { sphere: SphereDraw::Mesh, ..p.quality }, ..p.clone() };
    let (mesh_seam, mesh_flip) = seam_error(&mut r, &mesh, &expected);
    // Without the seam's derivative fix: the hardware's derivative of u across the wrap.
    let mut planted = planted("return select(du, du_shifted, abs(du_shifted) < abs(du));", "return du;");
    let (bad_seam, bad_flip) = seam_error(&mut planted, &p, &expected);
    println!("seam columns max code / mean FLIP: analytic {seam} / {flip:.4}, mesh {mesh_seam} / {mesh_flip:.4}");
    println!("  planted hardware derivative across the seam: {bad_seam} / {bad_flip:.4}");
    assert!(seam <= SEAM_MAX_CODE && flip <= WOOD_SPHERE_FLIP, "{seam} {flip}");
    assert!(bad_seam > SEAM_MAX_CODE, "the seam's mip jump is not caught: {bad_seam}");
}

/// Every 7th pixel each way of a small image: codes of the probe against the image.
fn probe_mismatches(r: &mut Renderer, p: &Params) -> (usize, usize, Vec<String>) {
    let (w, h) = (96, 72);
    let image = r.render_image(p, w, h).expect("image");
    let pixels: Vec<[u32; 2]> = (1..h).step_by(3).flat_map(|y| (1..w).step_by(3).map(move |x| [x, y])).collect();
    let probes = r.probe_pixels(p, w, h, &pixels).expect("probes");
    let (mut hits, mut bad) = (0, Vec::new());
    for (probe, px) in probes.iter().zip(&pixels) {
        let shown = image.get_pixel(px[0], px[1]).0;
        if !probe.hit {
            if shown[..3] != [shadelab::scene::BACKGROUND_CODE; 3] {
                bad.push(format!("{px:?}: no hit, image {shown:?}"));
            }
            continue;
        }
        hits += 1;
        if probe.code != [shown[0], shown[1], shown[2]] {
            bad.push(format!("{px:?}: code {:?}, image {shown:?}", probe.code));
        }
    }
    (pixels.len(), hits, bad)
}

#[test]
fn the_probe_equals_the_analytic_image() {
    let ctx = common::gpu();
    let mut r = common::renderer(ctx);
    let cases = [
        ("default", analytic(&Params::default())),
        ("rim", analytic(&presets::load("rim").expect("preset"))),
        ("cel-3", analytic(&presets::load("cel-3").expect("preset"))),
        ("spheres-rim", analytic(&presets::load("spheres-rim").expect("preset"))),
        ("overlapping row", overlapping_row()),
        ("wood sphere", wood_sphere()),
    ];
    for (name, p) in &cases {
        let (n, hits, bad) = probe_mismatches(&mut r, p);
        println!("{name}: {n} probes, {hits} hits, {} mismatches", bad.len());
        assert!(bad.is_empty() && hits > n / 10, "{name}: {bad:?}");
    }
    // A fragment whose ray misses still reports a hit: caught at the silhouette.
    let mut planted = planted("probe_out[PROBE_HEADER] = vec4f(0.0);", "");
    let (_, _, bad) = probe_mismatches(&mut planted, &cases[0].1);
    println!("planted: a missed ray's probe kept: {} mismatches", bad.len());
    assert!(!bad.is_empty(), "a missed ray's probe is not caught");
}

#[test]
fn false_colour_covers_the_analytic_sphere() {
    let ctx = common::gpu();
    let mut r = common::renderer(ctx);
    let p = analytic(&Params::default());
    let (w, h) = (160, 120);
    let image = r.render_image(&p, w, h).expect("image");
    let terms = r.render_term(&p, w, h, shadelab::gpu::TermOutput::NDotV).expect("terms");
    let mesh = Params { quality: shadelab::scene::Quality { sphere: SphereDraw::Mesh, ..p.quality }, ..p.clone() };
    let mesh_terms = r.render_term(&mesh, w, h, shadelab::gpu::TermOutput::NDotV).expect("terms");
    let mut worst = 0f32;
    for (i, (t, m)) in terms.iter().zip(&mesh_terms).enumerate() {
        let shown = image.as_raw()[4 * i..4 * i + 3] != [shadelab::scene::BACKGROUND_CODE; 3];
        assert_eq!(t.is_some(), shown, "pixel {i}: false colour and image disagree on coverage");
        if let (Some(t), Some(m)) = (t, m) {
            worst = worst.max((t - m).abs());
        }
    }
    println!("n.v, analytic vs 128-segment mesh: max difference {worst:.4}");
    assert!(worst < 0.05, "{worst}");
}
