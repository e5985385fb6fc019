//! The pixel inspector end to end: the GPU column's `code` is the rendered pixel, the GPU's
//! f32 stays within `inspect::Tolerance::MEASURED` of the f64 formula at its own inputs on
//! every preset, and its code within the GPU-vs-reference bar of the exact ray's. Each is
//! shown to fail on a planted shader bug.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::common;

use shadelab::gpu::Renderer;
use shadelab::inspect::{self, Inspection, Tolerance, tolerance};
use shadelab::reference::{self, Sampling};
use shadelab::scene::{Encode, TargetFormat};
use shadelab::{Params, presets};

const W: u32 = 160;
const H: u32 = 120;

/// Every 4th pixel each way, offset so silhouettes and band edges are crossed often.
fn grid() -> Vec<[u32; 2]> {
    (1..H).step_by(4).flat_map(|y| (2..W).step_by(4).map(move |x| [x, y])).collect()
}

/// Every single preset, and the default scene and a textured floor through an sRGB target.
fn cases() -> Vec<(String, Params)> {
    let mut cases: Vec<(String, Params)> =
        presets::names().map(|n| (n.to_owned(), presets::load(n).expect("preset"))).collect();
    for name in ["default", "srgb-texture-on"] {
        let mut p = presets::load(name).expect("preset");
        p.output.target = TargetFormat::Srgb;
        p.output.encode = Encode::None;
        cases.push((format!("{name}, sRGB target"), p));
    }
    cases
}

fn inspections(renderer: &mut Renderer, p: &Params, pixels: &[[u32; 2]]) -> Vec<Inspection> {
    let probes = renderer.probe_pixels(p, W, H, pixels).expect("probe");
    let rays = reference::exact::ExactRays::new(p, W, H).expect("rays");
    probes.iter().map(|g| inspect::inspect_with(&rays, g).expect("inspect")).collect()
}

/// The largest GPU-vs-f64-at-GPU-inputs differences of one case, with the pixel of the
/// worst code, and how many pixels were compared (hits off step edges).
fn measure(renderer: &mut Renderer, p: &Params) -> (tolerance::Bounds, usize) {
    let mut worst = tolerance::Bounds::default();
    let mut compared = 0;
    for i in inspections(renderer, p, &grid()) {
        if let Some(d) = tolerance::differences(&i) {
            worst = worst.max(d);
            compared += 1;
        }
    }
    (worst, compared)
}

#[test]
fn gpu_stays_within_the_tolerance_of_the_f64_formula() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    println!("adapter: {}", ctx.describe());
    let bar = Tolerance::MEASURED.at_gpu_inputs;
    let mut all = tolerance::Bounds::default();
    let mut failures = Vec::new();
    for (name, p) in cases() {
        let (worst, compared) = measure(&mut renderer, &p);
        println!("{name:28} {compared:4} px  {worst:?}");
        all = all.max(worst);
        let over = worst.over(&bar);
        if !over.is_empty() {
            failures.push(format!("{name}: {}", over.join(", ")));
        }
    }
    println!("largest over all cases: {all:?}");
    assert!(failures.is_empty(), "outside the tolerance:\n{}", failures.join("\n"));
}

/// A renderer whose shaders carry a planted bug.
fn planted(from: &str, to: &str) -> Renderer {
    let ctx = common::gpu();
    let source = shadelab::gpu::render_shader_source();
    assert!(source.contains(from), "the planted bug's target '{from}' is not in the shader");
    Renderer::with_shader_source(&ctx.device, &ctx.queue, &source.replacen(from, to, 1)).expect("planted shader")
}

#[test]
fn the_tolerance_catches_planted_f32_errors_a_few_ulps_wide() {
    let bar = Tolerance::MEASURED.at_gpu_inputs;
    // Lambert 2e-5 too bright: a few times the measured term error, far under one code.
    let mut r = planted("return max(dot(n, l), 0.0);", "return max(dot(n, l) * 1.00002, 0.0);");
    let (worst, _) = measure(&mut r, &presets::load("default").expect("preset"));
    println!("lambert · 1.00002: {worst:?}");
    assert!(worst.over(&bar).iter().any(|o| o.starts_with("term")), "{worst:?}");
    // 1/d² with a relative error of 2e-6.
    let mut r = planted("return 1.0 / (d * d);", "return 1.0 / (d * d * 1.000002);");
    let (worst, _) = measure(&mut r, &presets::load("gamma-off-quadratic").expect("preset"));
    println!("1/d² · 1/1.000002: {worst:?}");
    assert!(worst.over(&bar).iter().any(|o| o.starts_with("attenuation")), "{worst:?}");
}

/// With the real textures replaced by a constant one, so the exact ray's texel is exact too.
fn solid(p: &Params) -> Params {
    let mut p = p.clone();
    if p.texture.source.is_some() {
        p.texture.source = Some(shadelab::scene::TextureSource::Solid([200, 150, 110]));
    }
    if p.specular_map.source.is_some() {
        p.specular_map.source = Some(shadelab::scene::TextureSource::Solid([128, 128, 128]));
    }
    p
}

/// The largest |GPU − f64 exact| of the specular map's value over the grid's hits, and how
/// many hits had one; `gpu` is probed, `reference` is what the exact rays sample.
fn map_difference(renderer: &mut Renderer, gpu: &Params, reference: &Params) -> (f64, usize) {
    let probes = renderer.probe_pixels(gpu, W, H, &grid()).expect("probe");
    let rays = reference::exact::ExactRays::new(reference, W, H).expect("rays");
    let (mut worst, mut n) = (0.0f64, 0);
    for g in &probes {
        let i = inspect::inspect_with(&rays, g).expect("inspect");
        let exact = i.f64_exact.as_ref().and_then(|c| c.inputs.as_ref()).and_then(|x| x.specular_map);
        if let (Some(a), Some(b)) = (i.inputs.as_ref().and_then(|x| x.specular_map), exact) {
            worst = worst.max((a - b).abs());
            n += 1;
        }
    }
    (worst, n)
}

/// Largest |GPU − f64 exact| of the filtered specular map at the probes (the real map,
/// trilinear, 160×120 grid): measured on lavapipe (llvmpipe) 0.0127 stored linear, 0.0115 as
/// sRGB (8-bit mips and the GPU's LOD estimate against the f64 chain); reading the sRGB map
/// as linear is 0.2 and more off.
const MAP_TOLERANCE: f64 = 0.015;

/// The probe reports the specular map's value, equal to the f64 reference's own filter of
/// the map within [`MAP_TOLERANCE`]; a GPU reading the map through the wrong format is not.
#[test]
fn the_probe_reports_the_specular_map_value() {
    let mut renderer = common::renderer(common::gpu());
    for name in ["srgb-specular-map-linear", "srgb-specular-map-srgb"] {
        let p = presets::load(name).expect("preset");
        let (worst, n) = map_difference(&mut renderer, &p, &p);
        println!("{name:28} {n:4} hits, worst |map GPU − f64| {worst:.5}");
        assert!(n > 300 && worst <= MAP_TOLERANCE, "{name}: {n} hits, worst {worst}");
        let table = inspect::table::rows(&inspections(&mut renderer, &p, &[[80, 100]])[0]);
        assert!(table.iter().any(|r| r.label == "specular map"), "no map row");
    }
    let (gpu, mut wrong) = (
        presets::load("srgb-specular-map-srgb").expect("preset"),
        presets::load("srgb-specular-map-srgb").expect("preset"),
    );
    wrong.specular_map.format = shadelab::scene::TextureFormat::Unorm;
    let (worst, _) = map_difference(&mut renderer, &gpu, &wrong);
    println!("GPU sRGB vs f64 Unorm: worst {worst:.4}");
    assert!(worst > 4.0 * MAP_TOLERANCE, "the wrong format passed: {worst}");
    // Without a map the probe has none.
    let plain =
        renderer.probe_pixels(&presets::load("srgb-texture-on").expect("preset"), W, H, &[[80, 100]]).expect("probe");
    assert!(plain[0].hit && plain[0].specular_map.is_none());
}

#[test]
fn the_gpu_code_is_the_rendered_pixel_and_near_the_exact_rays() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let mut failures = Vec::new();
    for (name, p) in cases() {
        let p = solid(&p);
        let image = renderer.render_image(&p, W, H).expect("render");
        let reference = reference::render(&p, W, H, Sampling::Centre).expect("reference");
        let (silhouette, internal) = (reference.silhouette_mask(2), reference.internal_edge_mask(2));
        let (mut worst_exact, mut hits) = (0, 0);
        for i in inspections(&mut renderer, &p, &grid()) {
            let [x, y] = i.pixel;
            let shown: [u8; 3] = image.get_pixel(x, y).0[..3].try_into().expect("rgb");
            if i.gpu.code != shown {
                failures.push(format!("{name} ({x}, {y}): gpu.code {:?}, rendered {shown:?}", i.gpu.code));
            }
            let k = (y * W + x) as usize;
            hits += usize::from(i.inputs.is_some());
            if let Some(d) = tolerance::code_vs_exact(&i).filter(|_| !silhouette[k] && !internal[k]) {
                worst_exact = worst_exact.max(d);
            }
        }
        println!("{name:28} {hits:4} hits, worst code vs exact {worst_exact}");
        if worst_exact > Tolerance::MEASURED.code_vs_exact {
            failures.push(format!("{name}: {worst_exact} codes from the exact ray"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A hand-made probe of the default scene's centre pixel whose light is behind the surface
/// while its specular shows (`ungated` says so), or in front of it.
fn synthetic(n_dot_l: f32) -> Inspection {
    use shadelab::gpu::{GpuProbe, ProbeLight};
    let light = ProbeLight {
        l: [0.0, 0.0, 1.0],
        distance: 2.0,
        n_dot_l,
        specular_cosine: Some(0.9),
        attenuation: 1.0,
        diffuse: [0.0; 3],
        specular: [0.2; 3],
        to_light: [0.0, 0.0, 2.0],
    };
    let probe = GpuProbe {
        pixel: [80, 60],
        hit: true,
        front_facing: true,
        position: [0.0, 0.0, 1.0],
        normal_interpolated: [0.0, 0.0, 1.0],
        normal: [0.0, 0.0, 1.0],
        view: [0.0, 0.0, 1.0],
        to_eye: [0.0, 0.0, 2.0],
        n_dot_v: 1.0,
        uv: [0.0, 0.5],
        ambient: Some([0.1, 0.05, 0.031]),
        diffuse: Some([0.0; 3]),
        specular: Some([0.2; 3]),
        lights: vec![light],
        linear: [0.3, 0.25, 0.231],
        encoded: [0.58, 0.53, 0.52],
        code: [148, 136, 133],
        ..GpuProbe::default()
    };
    inspect::inspect(&Params::default(), W, H, &probe).expect("inspect")
}

#[test]
fn the_panel_shows_each_probe_and_view_with_its_flags() {
    use egui_kittest::kittest::Queryable;
    use shadelab::app::inspector::{self, Entry};
    let entries = vec![
        Entry { probe: "·".into(), view: 'A', inspection: synthetic(-0.2) },
        Entry { probe: "1".into(), view: 'B', inspection: synthetic(0.2) },
    ];
    let mut h = egui_kittest::Harness::builder().with_size(egui::vec2(1000.0, 1600.0)).build_ui(|ui| {
        inspector::show(ui, &entries);
    });
    h.run();
    assert!(h.query_by_label_contains("current probe · view A: pixel (80, 60)").is_some());
    assert!(h.query_by_label_contains("probe 1 · view B").is_some());
    // The flag shows for the live probe's light behind the surface, and only there.
    let ungated = h.query_all_by_label_contains("ungated: N·L < 0").count();
    assert_eq!(ungated, 1, "one table has the light behind the surface");
    assert!(h.query_all_by_label("linear").count() >= 2);
    assert!(h.query_all_by_label_contains("[148, 136, 133]").count() >= 2);
}
