//! The window's compare views through egui_kittest on the software GPU:
//! each part shows exactly the pixels `shadelab render` writes for its view at its size.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::app::{harness, render_time_after, settle, slider};
use crate::common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::app::ShadelabApp;
use shadelab::app::multiview::WindowLayout;
use shadelab::compare::code_stats;
use shadelab::figure::DifferenceSpace;
use shadelab::{Params, presets};

mod export;

pub(super) type H = Harness<'static, ShadelabApp>;

/// Settles until no render happens for several frames: with several views the specialised
/// shaders arrive one after another, and each view is drawn once more when its own does.
pub(super) fn settle_views(h: &mut H) {
    for _ in 0..100 {
        settle(h);
        let renders = h.state().viewport_renders();
        for _ in 0..5 {
            std::thread::sleep(std::time::Duration::from_millis(20));
            h.step();
            h.render().unwrap();
        }
        if h.state().viewport_renders() == renders && !h.state().compiling() {
            return;
        }
    }
    panic!("the views never stopped re-rendering");
}

pub(super) fn open(name: &str) -> H {
    let mut h = harness(Params::default());
    h.state_mut().apply_preset(name);
    h.run();
    h
}

/// Each part of the viewport against `render_image` of its view at its render size (a
/// split's side: the same columns of the full-size render). Returns the worst difference.
fn check_parts(h: &mut H, what: &str, order: &[usize]) -> u8 {
    // Without the chips and the divider line drawn over them.
    h.state_mut().compare.labels = false;
    h.run();
    let window = h.render().expect("render");
    let [vx, vy, vw, vh] = h.state().viewport.viewport_px.expect("viewport");
    let parts = h.state().view_parts(vw, vh);
    // Which view each part shows, left to right and top to bottom, as the layout says.
    assert_eq!(parts.iter().map(|p| p.view).collect::<Vec<_>>(), order, "{what}: views in the wrong parts");
    let mut renderer = common::renderer(common::gpu());
    let mut worst = 0;
    for part in parts {
        let [x, y, w, hh] = part.area;
        let shown = image::imageops::crop_imm(&window, vx + x, vy + y, w, hh).to_image();
        let full = renderer.render_image(&h.state().view(part.view), part.render[0], part.render[1]).unwrap();
        let (sx, sy) = if part.split { (x, y) } else { (0, 0) };
        let rendered = image::imageops::crop_imm(&full, sx, sy, w, hh).to_image();
        let stats = code_stats(&shown, &rendered, None).expect("comparable images");
        if stats.max_diff > 1 {
            let name = format!("compare-{what}-part{}", part.view);
            shadelab::compare::write_failure_images(&common::output_dir(), &name, &shown, &rendered);
        }
        println!("{what}: view {} at {:?} of {:?}: {stats}", part.view, part.area, part.render);
        worst = worst.max(stats.max_diff);
    }
    h.state_mut().compare.labels = true;
    h.run();
    worst
}

#[test]
fn compare_phong_blinn_opens_with_each_part_equal_to_its_render() {
    let mut h = open("compare-phong-blinn");
    let app = h.state();
    let a = presets::load("phong-8").unwrap();
    let b = Params { camera: a.camera.clone(), ..presets::load("blinn-32").unwrap() };
    assert_eq!(app.all_views(), vec![a, b], "the preset's views, through view A's camera");
    assert_eq!(app.effective_layout(), Some(WindowLayout::SideBySide));
    assert_eq!(app.chip_texts(), ["A: Phong 8", "B: Blinn-Phong 32"]);
    let [_, _, w, _] = app.viewport.viewport_px.unwrap();
    assert_eq!(app.view_parts(w, 10).len(), 2);
    assert!(check_parts(&mut h, "side-by-side", &[0, 1]) <= 1);
    h.state_mut().compare.layout = WindowLayout::Split;
    h.state_mut().compare.divider = 0.37;
    h.run();
    assert!(check_parts(&mut h, "split", &[0, 1]) <= 1);
}

#[test]
fn the_two_by_two_grid_shows_each_view_at_its_size() {
    let mut h = open("compare-gamma-attenuation");
    assert_eq!(h.state().view_count(), 4);
    assert_eq!(h.state().effective_layout(), Some(WindowLayout::Grid));
    assert!(check_parts(&mut h, "grid", &[0, 1, 2, 3]) <= 1);
    // Three views in the grid: the fourth cell is the background, as in the CLI's figure.
    let mut h = open("compare-cel");
    h.state_mut().compare.layout = WindowLayout::Grid;
    h.run();
    assert!(check_parts(&mut h, "grid-3", &[0, 1, 2]) <= 1);
    let window = h.render().unwrap();
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    let empty = image::imageops::crop_imm(&window, x + w / 2 + 1, y + hh / 2 + 1, w / 2 - 2, hh / 2 - 2).to_image();
    let code = shadelab::scene::BACKGROUND_CODE;
    assert!(empty.pixels().all(|p| p.0[..3] == [code; 3]), "the empty cell is not the background");
}

#[test]
fn f_flips_a_and_b_in_place() {
    let mut h = open("compare-phong-blinn");
    h.key_press(egui::Key::F);
    h.run();
    assert_eq!(h.state().effective_layout(), Some(WindowLayout::Flip));
    assert!(!h.state().compare.flipped);
    assert_eq!(h.state().view_parts(100, 80)[0].view, 0);
    assert!(check_parts(&mut h, "flip-a", &[0]) <= 1);
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    let crop = |img: &image::RgbaImage| image::imageops::crop_imm(img, x, y, w, hh).to_image();
    let shown_a = crop(&h.render().unwrap());
    h.key_press(egui::Key::F);
    h.run();
    assert!(h.state().compare.flipped);
    assert_eq!(h.state().view_parts(100, 80)[0].view, 1);
    assert!(check_parts(&mut h, "flip-b", &[1]) <= 1);
    let shown_b = crop(&h.render().unwrap());
    assert_eq!(h.state().viewport.viewport_px, Some([x, y, w, hh]), "flipping moved the viewport");
    assert!(code_stats(&shown_a, &shown_b, None).unwrap().max_diff > 10, "F changed nothing on screen");
    // F stays free of the other keys (F1 and F11 are their own keys).
    assert!(shadelab::app::KEYS.iter().filter(|(k, _)| *k == "F").count() == 1);
}

#[test]
fn the_difference_is_the_heat_map_of_the_two_renders() {
    let mut h = open("compare-gamma-attenuation");
    h.state_mut().single_view();
    h.state_mut().view_from_preset(1, "gamma-on-linear");
    h.state_mut().compare.layout = WindowLayout::Difference;
    for (space, full) in [(DifferenceSpace::Linear, 0.5f32), (DifferenceSpace::Codes, 96.0)] {
        h.state_mut().compare.difference = space;
        h.state_mut().compare.full_scale = [full, full];
        h.run();
        let window = h.render().unwrap();
        let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
        let mut renderer = common::renderer(common::gpu());
        let (a, b) = (h.state().view(0), h.state().view(1));
        let (ia, ib) = (renderer.render_image(&a, w, hh).unwrap(), renderer.render_image(&b, w, hh).unwrap());
        let value = |c: u8, p: &Params| match space {
            DifferenceSpace::Codes => f64::from(c),
            _ => shadelab::figure::code_to_linear(c, &p.output),
        };
        // The colour bar and the chip cover the right edge and the top-left corner.
        let (mut worst, mut hot) = (0u8, 0usize);
        for py in (60..hh - 60).step_by(7) {
            for px in (200..w - 120).step_by(7) {
                let (pa, pb) = (ia.get_pixel(px, py).0, ib.get_pixel(px, py).0);
                let d = (0..3).map(|k| (value(pa[k], &a) - value(pb[k], &b)).abs()).fold(0.0, f64::max);
                let t = (d / f64::from(full)).clamp(0.0, 1.0);
                let want = shadelab::figure::HeatMap::default().color((t * 255.0).round() / 255.0).0;
                let got = window.get_pixel(x + px, y + py).0;
                worst = worst.max((0..3).map(|k| got[k].abs_diff(want[k])).max().unwrap());
                hot += usize::from(t > 0.05);
            }
        }
        println!("difference {space:?} full scale {full}: worst {worst} codes, {hot} samples above 5%");
        assert!(hot > 100, "{space:?}: the views hardly differ: the test would not see a wrong map");
        // f32 in the shader against f64 here, one table step: measured on llvmpipe 0 codes
        // (linear) and 2 (codes, where t lands next to a table step's half).
        assert!(worst <= 2, "{space:?}: the heat map differs by {worst} codes");
    }
}

#[test]
fn the_selected_view_is_the_one_edited_and_copy_and_swap_work() {
    let mut h = open("compare-phong-blinn");
    let (a, b) = (h.state().view(0), h.state().view(1));
    h.get_all_by_label("B").next().expect("a B selector").click_accesskit();
    h.run();
    assert_eq!(h.state().compare.selected, 1);
    assert_eq!(h.state().params, b, "selecting B did not bring B's settings into the controls");
    slider(&mut h, "Ambient", 0.3);
    assert_eq!(h.state().view(1).ambient, 0.3);
    assert_eq!(h.state().view(0), a, "editing B changed A");
    h.get_by_label("swap A and B").click_accesskit();
    h.run();
    assert_eq!(h.state().view(0).ambient, 0.3);
    assert_eq!(h.state().view(1), a);
    assert_eq!(h.state().params, a, "B stays selected and now holds A's settings");
    h.get_by_label("copy A to B").click_accesskit();
    h.run();
    assert_eq!(h.state().view(1), h.state().view(0));
    assert_eq!(h.state().view(1).ambient, 0.3);
    // The camera is shared: orbiting with B selected moves A too.
    h.state_mut().params.camera.yaw = 33.0;
    assert_eq!(h.state().view(0).camera.yaw, 33.0);
    h.get_by_label("single view").click_accesskit();
    h.run();
    assert_eq!(h.state().view_count(), 1);
    assert_eq!(h.state().effective_layout(), None);
}

#[test]
fn two_views_render_nothing_while_nothing_changes() {
    let mut h = open("compare-phong-blinn");
    settle_views(&mut h);
    let settled = h.state().viewport_renders();
    // Two views, each drawn once and once more with its specialised shader at most.
    assert!((2..=4).contains(&settled), "{settled} renders to settle");
    for _ in 0..3 {
        h.step();
        h.render().unwrap();
    }
    assert_eq!(h.state().viewport_renders(), settled, "idle frames re-rendered a view");
    slider(&mut h, "Ambient", 0.3);
    h.render().unwrap();
    assert_eq!(h.state().viewport_renders(), settled + 1, "editing A re-rendered B too (or nothing)");
}

/// While dragging, every view is asked for at the same reduced resolution, and all return to
/// full size on release. The drag starts at ¼ resolution (as after slow frames on llvmpipe)
/// so the check does not depend on how fast this machine renders.
#[test]
fn every_view_drops_resolution_together_while_dragging() {
    let mut h = open("compare-gamma-attenuation");
    h.render().unwrap();
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    let full: Vec<(usize, [u32; 2])> = h.state().view_parts(w, hh).iter().map(|p| (p.view, p.render)).collect();
    assert_eq!(h.state().viewport_sizes(), full);
    let c = egui::pos2((x + w / 2) as f32, (y + hh / 2) as f32);
    h.hover_at(c);
    h.drag_at(c);
    h.run();
    h.state_mut().viewport.scale = shadelab::app::MAX_DRAG_SCALE;
    for step in 1..4 {
        h.hover_at(c + egui::vec2(10.0 * step as f32, 0.0));
        h.step();
        h.render().unwrap();
        let scale = h.state().viewport.scale;
        let want: Vec<_> = full.iter().map(|(v, [fw, fh])| (*v, [fw.div_ceil(scale), fh.div_ceil(scale)])).collect();
        println!("drag step {step}: scale {scale}, sizes {:?}", h.state().viewport_sizes());
        assert!(scale > 1, "the drag is over");
        assert_eq!(h.state().viewport_sizes(), want, "the views are not at one resolution");
    }
    h.drop_at(c + egui::vec2(40.0, 0.0));
    h.run();
    h.render().unwrap();
    assert_eq!(h.state().viewport.scale, 1);
    assert_eq!(h.state().viewport_sizes(), full, "a view stayed at the preview resolution");
}

/// Dragging at the split's divider moves it and leaves the camera; dragging elsewhere orbits.
#[test]
fn the_split_divider_follows_the_pointer() {
    let mut h = open("compare-phong-blinn");
    h.state_mut().compare.layout = WindowLayout::Split;
    h.run();
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    let drag = |h: &mut H, from: egui::Pos2, by: f32| {
        h.hover_at(from);
        h.drag_at(from);
        h.run();
        h.hover_at(from + egui::vec2(by, 0.0));
        h.run();
        h.drop_at(from + egui::vec2(by, 0.0));
        h.run();
    };
    let camera = h.state().params.camera.clone();
    let on_divider = egui::pos2(x as f32 + w as f32 * 0.5 + 2.0, (y + hh / 2) as f32);
    drag(&mut h, on_divider, -0.25 * w as f32);
    let divider = h.state().compare.divider;
    println!("divider after dragging it a quarter of the width left: {divider}");
    assert!((divider - 0.25).abs() < 0.02, "{divider}");
    assert_eq!(h.state().params.camera, camera, "dragging the divider orbited the camera");
    let [_, _, vw, vh] = h.state().viewport.viewport_px.unwrap();
    assert_eq!(h.state().view_parts(vw, vh)[1].area[0], (divider * f64::from(vw)).round() as u32);
    drag(&mut h, egui::pos2(x as f32 + w as f32 * 0.7, (y + hh / 2) as f32), 40.0);
    assert_eq!(h.state().compare.divider, divider, "an orbit moved the divider");
    assert_ne!(h.state().params.camera, camera, "a drag away from the divider did not orbit");
}

/// Turning the shared camera re-renders all four views in one frame (one encoder), and their
/// GPU time (first pass's beginning to last pass's end) still comes back without a wait.
#[test]
fn the_camera_renders_every_view_once_and_their_time_comes_back() {
    let mut h = open("compare-gamma-attenuation");
    settle_views(&mut h);
    let renders = h.state().viewport_renders();
    let before = h.state().last_render_ms();
    h.state_mut().params.camera.yaw = 20.0;
    h.step();
    h.render().unwrap();
    assert_eq!(h.state().viewport_renders(), renders + 4, "the camera is not shared by the four views");
    let (ms, frames) = render_time_after(&mut h, before);
    println!("four views: render time {ms:?} ms came back {frames} frames later (was {before:?})");
    assert!(ms.is_some_and(|ms| ms > 0.0 && ms < 10_000.0) && ms != before, "the time never came back: {ms:?}");
    // Under load a view's specialised shader sometimes arrives only after this change (it
    // was still general when the views settled): it is then drawn once more with it. Never
    // more than once per view.
    let after = h.state().viewport_renders();
    assert!((renders + 4..=renders + 8).contains(&after), "collecting the time rendered again: {after} vs {renders}");
}

/// While comparing, the sections whose values differ from another view are marked, and only
/// those; with one view nothing is.
#[test]
fn sections_that_differ_between_the_views_are_marked() {
    let mut h = open("compare-phong-blinn");
    let marked = |h: &H| {
        ["Specular", "Rim", "Cel", "Gamma", "Texture", "Attenuation", "Lights", "Scene"]
            .into_iter()
            .filter(|s| h.query_by_label(&format!("{s} differs in B")).is_some())
            .collect::<Vec<_>>()
    };
    assert_eq!(marked(&h), ["Specular"]);
    slider(&mut h, "Rim power", 3.5);
    assert_eq!(marked(&h), ["Specular", "Rim"]);
    assert_eq!(h.state().section_difference("Rim").as_deref(), Some("Rim differs in B"));
    h.get_by_label("copy A to B").click_accesskit();
    h.run();
    assert!(marked(&h).is_empty(), "{:?}", marked(&h));
    h.state_mut().single_view();
    h.run();
    assert_eq!(h.state().section_difference("Specular"), None);
}
