//! The pixel inspector's GPU column: the probe variant of the scene shader (`fs_probe`) writes
//! each probed fragment's inputs and terms; its `code` is the displayed byte, its terms add up
//! to its linear sum, a background pixel is no hit, and views in one encoder probe their own
//! params. Each check is shown to fail on a planted bug.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::common;

use shadelab::gpu::{GpuProbe, Renderer, TermOutput, View, render_shader_source};
use shadelab::presets;
use shadelab::scene::{Encode, Lighting, Params, SphereDraw, TargetFormat};

const SIZE: (u32, u32) = (96, 72);

fn preset(name: &str) -> Params {
    presets::load(name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// An sRGB target: the hardware encodes, the shader writes linear light.
fn srgb_target(name: &str) -> Params {
    let mut p = preset(name);
    p.output.target = TargetFormat::Srgb;
    p.output.encode = Encode::None;
    p
}

/// The tessellated sphere (the default is the analytic one).
fn mesh(name: &str) -> Params {
    let mut p = preset(name);
    p.quality.sphere = SphereDraw::Mesh;
    p
}

fn per_vertex(name: &str) -> Params {
    let mut p = preset(name);
    p.quality.lighting = Lighting::PerVertex;
    p
}

/// Every 5th pixel each way, offset so the sphere's silhouette is crossed at many points.
fn grid() -> Vec<[u32; 2]> {
    (2..SIZE.1).step_by(5).flat_map(|y| (1..SIZE.0).step_by(5).map(move |x| [x, y])).collect()
}

/// The cases of the code test: the lecture's models, a textured floor with an sRGB texture,
/// an sRGB target, cel, rim and per-vertex lighting.
fn cases() -> Vec<(&'static str, Params)> {
    vec![
        ("phong-8", preset("phong-8")),
        ("blinn-32", preset("blinn-32")),
        ("srgb-texture-on", preset("srgb-texture-on")),
        ("gamma-on-quadratic", preset("gamma-on-quadratic")),
        ("default, sRGB target", srgb_target("default")),
        ("srgb-texture-on, sRGB target", srgb_target("srgb-texture-on")),
        ("cel-3", preset("cel-3")),
        ("rim", preset("rim")),
        ("spheres-rim", preset("spheres-rim")),
        ("cel-3, mesh", mesh("cel-3")),
        ("spheres-rim, mesh", mesh("spheres-rim")),
        ("phong-8, per vertex", per_vertex("phong-8")),
    ]
}

/// `code` of every probe against the rendered image, and background pixels against hits.
fn codes_match(renderer: &mut Renderer, name: &str, p: &Params) -> Result<usize, String> {
    let image = renderer.render_image(p, SIZE.0, SIZE.1).map_err(|e| e.to_string())?;
    let pixels = grid();
    let probes = renderer.probe_pixels(p, SIZE.0, SIZE.1, &pixels).map_err(|e| e.to_string())?;
    let mut hits = 0;
    for (probe, px) in probes.iter().zip(&pixels) {
        let shown = image.get_pixel(px[0], px[1]).0;
        if probe.pixel != *px {
            return Err(format!("{name}: probe of {px:?} says pixel {:?}", probe.pixel));
        }
        if !probe.hit {
            if shown[..3] != [shadelab::scene::BACKGROUND_CODE; 3] {
                return Err(format!("{name} {px:?}: no hit, but the image shows {shown:?}"));
            }
            continue;
        }
        hits += 1;
        // Every case sees its surface from the front: a back face is a hidden fragment.
        if !probe.front_facing {
            return Err(format!("{name} {px:?}: a back-facing fragment was probed ({probe:?})"));
        }
        if probe.code != [shown[0], shown[1], shown[2]] {
            return Err(format!("{name} {px:?}: code {:?}, image {shown:?} ({probe:?})", probe.code));
        }
    }
    Ok(hits)
}

#[test]
fn code_equals_the_rendered_byte_at_msaa_1() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    for (name, p) in cases() {
        let hits = codes_match(&mut renderer, name, &p).unwrap();
        println!("{name}: {hits} of {} probes hit, every code equal to the image", grid().len());
        assert!(hits > 20, "{name}: only {hits} probes hit the scene");
    }
}

/// The terms as they enter the sum, added up.
fn sum_of_terms(p: &GpuProbe) -> [f32; 3] {
    let terms = [p.ambient, p.diffuse, p.specular, p.rim, p.cel];
    let mut sum = [0.0f32; 3];
    for t in terms.iter().flatten() {
        for c in 0..3 {
            sum[c] += t[c];
        }
    }
    sum
}

/// Relative to the largest channel of `linear`: f32 rounding of a sum of a few terms
/// (measured on llvmpipe: at most 1.4e-7, on `gamma-on-quadratic`'s four lights).
const SUM_TOLERANCE: f32 = 4e-7;

/// Terms add up to `linear`, and the lights to the totals, within f32 rounding (returns the
/// probes checked and the largest relative difference seen).
fn terms_add_up(probes: &[GpuProbe]) -> Result<(usize, f32), String> {
    let worst = std::cell::Cell::new(0.0f32);
    let close = |a: f32, b: f32, scale: f32| {
        let d = (a - b).abs() / scale.max(1e-3);
        worst.set(worst.get().max(d));
        d <= SUM_TOLERANCE
    };
    let mut checked = 0;
    for p in probes.iter().filter(|p| p.hit) {
        let sum = sum_of_terms(p);
        let scale = p.linear.iter().fold(0.0f32, |m, x| m.max(x.abs()));
        if (0..3).any(|c| !close(sum[c], p.linear[c], scale)) {
            return Err(format!("{:?}: terms add up to {sum:?}, linear is {:?}", p.pixel, p.linear));
        }
        for (total, part) in [(p.diffuse, 0), (p.specular, 1)] {
            let Some(total) = total else { continue };
            if p.lights.is_empty() {
                continue;
            }
            let mut s = [0.0f32; 3];
            for l in &p.lights {
                let v = if part == 0 { l.diffuse } else { l.specular };
                (0..3).for_each(|c| s[c] += v[c]);
            }
            if (0..3).any(|c| !close(s[c], total[c], scale)) {
                return Err(format!("{:?}: lights add up to {s:?}, the total is {total:?}", p.pixel));
            }
        }
        checked += 1;
    }
    Ok((checked, worst.get()))
}

fn probe_grid(renderer: &mut Renderer, p: &Params) -> Vec<GpuProbe> {
    renderer.probe_pixels(p, SIZE.0, SIZE.1, &grid()).unwrap()
}

#[test]
fn terms_add_up_to_the_linear_sum() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    for name in ["default", "gamma-on-quadratic", "rim", "cel-5", "attenuation-klq"] {
        let probes = probe_grid(&mut renderer, &preset(name));
        let (checked, worst) = terms_add_up(&probes).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(checked > 20, "{name}: only {checked} hits");
        println!("{name}: {checked} probes add up, worst relative difference {worst:e}");
    }
    let default = probe_grid(&mut renderer, &preset("default"));
    let centre = default.iter().filter(|p| p.hit).count();
    assert!(centre > 0);
    assert!(default.iter().filter(|p| p.hit).all(|p| p.diffuse.is_some() && p.lights.len() == 1));
    let cel = probe_grid(&mut renderer, &preset("cel-3"));
    assert!(cel.iter().filter(|p| p.hit).all(|p| p.cel.is_some() && p.diffuse.is_none() && p.lights.is_empty()));

    // Planted: the probe leaves the diffuse term out of what it reports.
    let planted = render_shader_source().replacen(
        "probe_term(PROBE_DIFFUSE, t.diffuse * base,",
        "probe_term(PROBE_DIFFUSE, vec3f(0.0),",
        1,
    );
    assert_ne!(planted, render_shader_source(), "the planted line is gone");
    let mut broken = Renderer::with_shader_source(&ctx.device, &ctx.queue, &planted).unwrap();
    let e = terms_add_up(&probe_grid(&mut broken, &preset("default"))).expect_err("a dropped term must be seen");
    println!("planted dropped term caught: {e}");
}

#[test]
fn a_background_pixel_is_no_hit_and_outside_pixels_are_refused() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let probes =
        renderer.probe_pixels(&preset("default"), SIZE.0, SIZE.1, &[[0, 0], [SIZE.0 / 2, SIZE.1 / 2]]).unwrap();
    assert!(!probes[0].hit, "the corner is background: {:?}", probes[0]);
    assert_eq!(probes[0], GpuProbe { pixel: [0, 0], ..GpuProbe::default() });
    assert!(probes[1].hit && probes[1].front_facing, "the centre is the sphere: {:?}", probes[1]);
    let e = renderer.probe_pixels(&preset("default"), SIZE.0, SIZE.1, &[[SIZE.0, 0]]).unwrap_err();
    assert!(matches!(e, shadelab::gpu::RenderError::Probe { .. }), "{e}");
}

#[test]
fn two_views_in_one_encoder_probe_their_own_params() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let (a, b) = (preset("phong-8"), preset("blinn-32"));
    let pixels = grid();
    let expected_a = renderer.probe_pixels(&a, SIZE.0, SIZE.1, &pixels).unwrap();
    let expected_b = renderer.probe_pixels(&b, SIZE.0, SIZE.1, &pixels).unwrap();
    assert_ne!(expected_a, expected_b);
    let target = |p: &Params| {
        shadelab::gpu::RenderTarget::new(&ctx.device, SIZE.0, SIZE.1, shadelab::gpu::color_format(p.output.target))
    };
    let (ta, tb) = (target(&a), target(&b));
    let (mut slot_a, mut slot_b) = (renderer.view_slot(), renderer.view_slot());
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let ea = renderer.encode_view(&mut encoder, &View { inspect: &pixels, ..View::new(&a, &ta) }, &mut slot_a).unwrap();
    let eb = renderer.encode_view(&mut encoder, &View { inspect: &pixels, ..View::new(&b, &tb) }, &mut slot_b).unwrap();
    ctx.queue.submit([encoder.finish()]);
    let (mut ra, rb) = (ea.inspected.unwrap(), eb.inspected.unwrap());
    ra.start();
    let got_b = rb.wait(&ctx.device).unwrap();
    let got_a = loop {
        // Started before B's wait, so A is back by now (never waits itself).
        if let Some(r) = ra.try_take() {
            break r.unwrap();
        }
        ctx.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    };
    assert!(got_a == expected_a, "view A's probes differ from its own");
    assert!(got_b == expected_b, "view B's probes differ from its own");
}

#[test]
fn at_msaa_4_sample_0_is_probed_and_its_code_is_the_resolved_pixel_inside_a_triangle() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    for name in ["phong-8", "srgb-texture-on"] {
        let mut p = preset(name);
        p.quality.msaa = 4;
        let image = renderer.render_image(&p, SIZE.0, SIZE.1).unwrap();
        let probes = probe_grid(&mut renderer, &p);
        let hits: Vec<_> = probes.iter().filter(|p| p.hit).collect();
        assert!(hits.iter().all(|p| p.sample == Some(0)), "{name}: the probed sample is 0");
        let mut equal = 0;
        let mut worst = 0;
        for probe in &hits {
            let shown = image.get_pixel(probe.pixel[0], probe.pixel[1]).0;
            let d = (0..3).map(|c| probe.code[c].abs_diff(shown[c])).max().unwrap_or(0);
            equal += usize::from(d == 0);
            worst = worst.max(d);
        }
        println!(
            "{name} at MSAA 4: {equal} of {} hit probes equal the resolved pixel, worst {worst} codes",
            hits.len()
        );
        // Measured on llvmpipe: all of them (the grid meets no pixel split between surfaces).
        assert!(equal * 100 >= hits.len() * 95, "{name}: only {equal} of {} equal the resolved pixel", hits.len());
    }
}

/// Planted bugs in the probe shader that the code test catches (measured on llvmpipe). Without
/// the early depth test the probe's storage writes also run for the sphere's hidden back faces
/// (60 of 117 hits back-facing on `cel-3`); truncating instead of rounding is one code off.
/// Removing `@invariant` is not caught here: llvmpipe compiles the two draws' vertex shaders
/// alike, so their depths agree without it (it is what other drivers need).
#[test]
fn planted_probe_bugs_are_caught() {
    let ctx = common::gpu();
    for (from, to, case) in [
        ("@fragment @early_depth_test(force)", "@fragment", "cel-3"),
        ("return floor(c * 255.0 + 0.5);", "return floor(c * 255.0);", "phong-8"),
    ] {
        // The early depth test is the mesh probe's (the analytic sphere's draws one sphere).
        let params = if case == "cel-3" { mesh(case) } else { preset(case) };
        let planted = render_shader_source().replacen(from, to, 1);
        assert_ne!(planted, render_shader_source(), "planted text {from:?} not found");
        let mut broken = Renderer::with_shader_source(&ctx.device, &ctx.queue, &planted).unwrap();
        let e = codes_match(&mut broken, case, &params).expect_err(from);
        println!("planted {from:?} → {to:?} caught: {}", e.chars().take(160).collect::<String>());
    }
}

/// The probe's value of a false-colour term.
fn probe_term(p: &GpuProbe, term: TermOutput) -> f32 {
    let largest = |c: Option<[f32; 3]>| c.map_or(0.0, |c| c[0].max(c[1]).max(c[2]));
    let first = p.lights.first();
    match term {
        TermOutput::Diffuse => largest(p.diffuse),
        TermOutput::Specular => largest(p.specular),
        TermOutput::Rim => largest(p.rim),
        TermOutput::Attenuation => first.map_or(0.0, |l| l.attenuation),
        TermOutput::NDotL => first.map_or(0.0, |l| l.n_dot_l),
        TermOutput::NDotV | TermOutput::Off => p.n_dot_v,
    }
}

/// Every false-colour term against the probe at the same pixels: the same shader's values
/// (relative 1e-6: two pipelines of one source; measured on llvmpipe: equal).
fn terms_match_probes(renderer: &mut Renderer, p: &Params) -> Result<f32, String> {
    let probes = probe_grid(renderer, p);
    let mut worst = 0.0f32;
    for term in TermOutput::ALL {
        let values = renderer.render_term(p, SIZE.0, SIZE.1, term).map_err(|e| e.to_string())?;
        for probe in &probes {
            let v = values[(probe.pixel[1] * SIZE.0 + probe.pixel[0]) as usize];
            match (probe.hit, v) {
                (false, None) => {}
                (true, Some(v)) => {
                    let want = probe_term(probe, term);
                    let d = (v - want).abs() / want.abs().max(1e-3);
                    worst = worst.max(d);
                    if d > 1e-6 {
                        return Err(format!("{term:?} at {:?}: false colour {v}, probe {want}", probe.pixel));
                    }
                }
                (hit, v) => return Err(format!("{term:?} at {:?}: probe hit {hit}, false colour {v:?}", probe.pixel)),
            }
        }
    }
    Ok(worst)
}

#[test]
fn false_colour_terms_are_the_probed_values() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    for name in ["rim", "gamma-on-quadratic", "attenuation-klq", "phong-8"] {
        let worst = terms_match_probes(&mut renderer, &preset(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        println!("{name}: every term equals the probe's, worst relative difference {worst:e}");
    }
    // The sphere's centre faces the camera: n·v is 1 there.
    let p = preset("default");
    let nv = renderer.render_term(&p, SIZE.0, SIZE.1, TermOutput::NDotV).unwrap();
    let centre = nv[(SIZE.1 / 2 * SIZE.0 + SIZE.0 / 2) as usize].expect("the centre is the sphere");
    assert!((centre - 1.0).abs() < 2e-3, "n·v at the centre: {centre}");
    assert_eq!(nv[0], None, "the corner is background");

    let planted = render_shader_source().replacen(
        "case 4u: { return first_light(in).attenuation; }",
        "case 4u: { return 1.0; }",
        1,
    );
    assert_ne!(planted, render_shader_source(), "the planted line is gone");
    let mut broken = Renderer::with_shader_source(&ctx.device, &ctx.queue, &planted).unwrap();
    let e = terms_match_probes(&mut broken, &preset("attenuation-klq")).expect_err("a wrong term must be seen");
    println!("planted attenuation = 1 caught: {e}");
}

/// Paints frames until no shader compiles and no false-colour readback is on its way.
fn settle_false_colour(h: &mut egui_kittest::Harness<'static, shadelab::app::ShadelabApp>) {
    for _ in 0..1200 {
        h.step();
        h.render().unwrap();
        if !h.state().compiling() && !h.state().term_pending() && !h.state().reference_pending() {
            h.step();
            h.render().unwrap();
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(25));
    }
    panic!("false colour never settled");
}

#[test]
fn the_window_shows_a_term_in_heat_colours_with_its_range_and_idles() {
    use egui_kittest::kittest::Queryable;
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    // The mesh: its silhouette differs from the reference in enough pixels to check the
    // error's heat colours (the analytic sphere's differs in one).
    let params = mesh("default");
    let mut h = crate::app::harness(params.clone());
    crate::app::settle(&mut h);
    // The selector is in the top bar; choosing through the combo box's entry.
    h.get_by_role_and_label(egui::accesskit::Role::ComboBox, "False colour").click();
    h.run();
    h.get_by_label("n·v").click();
    h.run();
    assert_eq!(h.state().inspector.false_colour, shadelab::app::FalseColour::Term(TermOutput::NDotV));
    settle_false_colour(&mut h);
    let window = h.render().unwrap();
    let [x, y, w, hh] = h.state().viewport.viewport_px.expect("viewport");
    // The sphere's centre faces the camera: n·v = 1, the top of the fixed −1..1 range.
    let centre = window.get_pixel(x + w / 2, y + hh / 2).0;
    let top = shadelab::figure::HeatMap::default().color(1.0).0;
    let d = (0..3).map(|c| centre[c].abs_diff(top[c])).max().unwrap();
    assert!(d <= 1, "n·v = 1 shows {centre:?}, the heat map's top is {top:?}");
    assert_eq!(h.state().false_colour_range(), (-1.0, 1.0));
    let corner = window.get_pixel(x + 2, y + 2).0;
    assert_eq!(corner[..3], [shadelab::scene::BACKGROUND_CODE; 3], "the background stays grey");

    // Diffuse: 0..the largest value seen, which is the render's own maximum.
    h.state_mut().inspector.false_colour = shadelab::app::FalseColour::Term(TermOutput::Diffuse);
    settle_false_colour(&mut h);
    let values = renderer.render_term(&params, w, hh, TermOutput::Diffuse).unwrap();
    let max = values.iter().flatten().copied().fold(f32::MIN, f32::max);
    assert_eq!(h.state().false_colour_range(), (0.0, max), "the range is 0..max seen");

    // Idle: no renders while nothing changes.
    let settled = h.state().viewport_renders();
    for _ in 0..3 {
        h.step();
        h.render().unwrap();
    }
    assert_eq!(h.state().viewport_renders(), settled, "idle frames re-rendered the false colour");
    // Error vs f64: |GPU − reference| in codes over the fixed 0..8 codes, once the reference
    // (computed on a thread) is back.
    h.state_mut().inspector.false_colour = shadelab::app::FalseColour::ErrorVsF64;
    settle_false_colour(&mut h);
    let window = h.render().unwrap();
    assert_eq!(h.state().false_colour_range(), (0.0, 8.0));
    let gpu = renderer.render_image(&params, w, hh).unwrap();
    let reference =
        shadelab::reference::render(&params, w, hh, shadelab::reference::Sampling::Centre).unwrap().to_rgba();
    let diff = |px: u32, py: u32| {
        let (g, r) = (gpu.get_pixel(px, py).0, reference.get_pixel(px, py).0);
        (0..3).map(|c| g[c].abs_diff(r[c])).max().unwrap()
    };
    // Pixels that differ (the silhouette, one-code roundings) and some that do not, left of
    // the legend.
    let all = (0..hh).flat_map(|py| (0..w * 3 / 5).map(move |px| (px, py)));
    let differ: Vec<_> = all.clone().filter(|&(px, py)| diff(px, py) > 0).step_by(7).take(40).collect();
    let equal: Vec<_> = all.filter(|&(px, py)| diff(px, py) == 0).step_by(997).take(20).collect();
    assert!(differ.len() >= 10, "only {} pixels differ from the reference", differ.len());
    for &(px, py) in differ.iter().chain(&equal) {
        let d = diff(px, py);
        let want =
            shadelab::figure::HeatMap::default().color(f64::from((f32::from(d) / 8.0 * 255.0).round()) / 255.0).0;
        let shown = window.get_pixel(x + px, y + py).0;
        let off = (0..3).map(|c| shown[c].abs_diff(want[c])).max().unwrap();
        assert!(off <= 1, "({px}, {py}): error {d} codes should show {want:?}, shows {shown:?}");
    }
    let settled = h.state().viewport_renders();
    for _ in 0..3 {
        h.step();
        h.render().unwrap();
    }
    assert_eq!(h.state().viewport_renders(), settled, "idle frames re-rendered the error map");
    // Back to the image.
    h.state_mut().inspector.false_colour = shadelab::app::FalseColour::Off;
    settle_false_colour(&mut h);
    let window = h.render().unwrap();
    assert_ne!(window.get_pixel(x + w / 2, y + hh / 2).0, centre, "the image is back");
}

#[test]
fn probes_work_while_a_specialised_shader_compiles_and_over_false_colour() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let p = preset("blinn-32");
    let pixels = grid();
    let expected = renderer.probe_pixels(&p, SIZE.0, SIZE.1, &pixels).unwrap();

    // The window's mode: the general pipelines answer at once while the specialised ones
    // compile on the worker; the values are the same shader's.
    let mut window = common::renderer(ctx);
    window.mode = shadelab::gpu::PipelineMode::Async;
    let first = window.probe_pixels(&p, SIZE.0, SIZE.1, &pixels).unwrap();
    assert!(!window.last_specialised, "the first frame is the general pipeline's");
    for (a, b) in first.iter().zip(&expected) {
        assert_eq!((a.hit, a.code), (b.hit, b.code), "{:?}: general vs specialised", a.pixel);
    }

    // Over a false-colour pass (float target, TERM_OUTPUT): the probe still reads the terms.
    let target = shadelab::gpu::RenderTarget::new(&ctx.device, SIZE.0, SIZE.1, shadelab::gpu::FLOAT_FORMAT);
    let mut slot = renderer.view_slot();
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let view = View { inspect: &pixels, term: TermOutput::NDotL, ..View::new(&p, &target) };
    let encoded = renderer.encode_view(&mut encoder, &view, &mut slot).unwrap();
    ctx.queue.submit([encoder.finish()]);
    let over = encoded.inspected.unwrap().wait(&ctx.device).unwrap();
    assert!(over == expected, "probes over false colour differ from the image's");
}
