//! The guided lecture in the window through egui_kittest on the
//! software GPU: a step shows exactly its scene, the clicker's keys, easing, blanking, free
//! play and "back to this step", the status file line, presentation mode and its overlay.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::app::{kittest_renderer, settle, slider};
use crate::common;

use egui::Key;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::Params;
use shadelab::app::ShadelabApp;
use shadelab::app::lecture::EASE_SECONDS;
use shadelab::app::lecture_ui;
use shadelab::compare::code_stats;
use shadelab::lecture::{self, Lecture};
use shadelab::presets::Preset;

type H = Harness<'static, ShadelabApp>;

/// Seconds of egui time per frame: the easing takes several frames at this step.
const STEP_DT: f32 = 0.05;

fn builtin() -> Lecture {
    lecture::load_any("advanced-lighting").unwrap()
}

/// The 1280×800 window with `lecture` open at step `index` (from 0), the easing's frames
/// [`STEP_DT`] apart (the other lecture-window tests build on it too).
pub(crate) fn lecture_harness(lecture: Lecture, index: usize) -> H {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_step_dt(STEP_DT)
        .with_max_steps(40)
        .renderer(kittest_renderer())
        .build_eframe(|cc| ShadelabApp::with_params(cc, Params::default()));
    h.state_mut().open_lecture(lecture, index);
    h.run();
    h
}

/// The window with the built-in lecture open at step `number` (from 1).
fn at_step(number: usize) -> H {
    lecture_harness(builtin(), number - 1)
}

/// Step `number`'s views as the window shows them: a comparison's views through view A's
/// camera (they share it).
fn expected_views(number: usize) -> Vec<Params> {
    match builtin().scene(number).unwrap() {
        Preset::Single(p) => vec![*p],
        Preset::Compare(c) => {
            let camera = c.views[0].camera.clone();
            c.views.into_iter().map(|v| Params { camera: camera.clone(), ..v }).collect()
        }
    }
}

fn step_of(h: &H) -> usize {
    h.state().lecture.as_ref().unwrap().step + 1
}

fn press(h: &mut H, key: Key) {
    h.key_press(key);
    h.run();
}

#[test]
fn opening_at_a_step_shows_exactly_that_steps_scene() {
    for number in [1, 3, 9] {
        let mut h = at_step(number);
        let lecture = builtin();
        let step = lecture.step(number).unwrap();
        assert_eq!(h.state().all_views(), expected_views(number), "step {number}");
        assert_eq!(h.state().presentation.big_plot, step.plot, "step {number}");
        assert!(!h.state().inspector.probing.pinned.is_empty() || step.probes.is_empty(), "step {number}: probes");
        // A single step's viewport: the very pixels `render --lecture --step N` writes at its size.
        if number == 1 {
            settle(&mut h);
            let window = h.render().unwrap();
            let [_, _, w, hh] = h.state().viewport.viewport_px.unwrap();
            // The probes, scaled from 800×600 to the viewport.
            let scaled: Vec<[u32; 2]> = step.probes.iter().map(|&[px, py]| [px * w / 800, py * hh / 600]).collect();
            assert_eq!(h.state().inspector.probing.pinned, scaled);
            // Without the probe markers drawn over the image (and the docked inspector: the
            // viewport takes its room again).
            h.state_mut().clear_probes();
            h.run();
            let window_clean = h.render().unwrap();
            let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
            let shown = image::imageops::crop_imm(&window_clean, x, y, w, hh).to_image();
            let Preset::Single(p) = lecture.scene(1).unwrap() else { panic!("step 1 is a single view") };
            let rendered = common::renderer(common::gpu()).render_image(&p, w, hh).unwrap();
            let stats = code_stats(&shown, &rendered, None).unwrap();
            println!("step 1: viewport {w}×{hh} vs render: {stats}");
            assert!(stats.max_diff <= 1, "step 1: {stats}");
            drop(window);
        }
    }
}

#[test]
fn nothing_is_inherited_from_the_step_before() {
    // Step 5 (a comparison with its own camera) and then step 2 equals step 2 opened alone.
    let mut h = at_step(5);
    h.state_mut().inspector.probing.current = Some([10, 10]);
    h.state_mut().go_to_step(1);
    h.run();
    assert_eq!(h.state().inspector.probing.current, None, "the clicked probe stayed");
    assert_eq!(h.state().all_views(), expected_views(2));
    assert_eq!(h.state().view_count(), 1);
    assert_eq!(h.state().inspector.probing.pinned.len(), builtin().steps[1].probes.len());
    // Step 4 has no probes and no camera of its own: none stay from step 2.
    assert!(builtin().steps[3].probes.is_empty());
    h.state_mut().go_to_step(3);
    h.run();
    assert!(h.state().inspector.probing.pinned.is_empty(), "{:?}", h.state().inspector.probing.pinned);
    assert_eq!(h.state().all_views(), expected_views(4));
}

#[test]
fn clicker_keys_go_next_and_previous_and_stop_at_the_ends() {
    let mut h = at_step(1);
    for (key, want) in [
        (Key::PageDown, 2),
        (Key::ArrowRight, 3),
        (Key::ArrowDown, 4),
        (Key::PageUp, 3),
        (Key::ArrowLeft, 2),
        (Key::ArrowUp, 1),
        (Key::PageUp, 1),
    ] {
        press(&mut h, key);
        assert_eq!(step_of(&h), want, "after {key:?}");
    }
    assert_eq!(h.state().all_views(), expected_views(1));
    let last = builtin().steps.len();
    h.state_mut().go_to_step(last - 1);
    h.run();
    press(&mut h, Key::PageDown);
    assert_eq!(step_of(&h), last, "PageDown past the last step");
    assert_eq!(h.state().all_views(), expected_views(last));
}

#[test]
fn step_keys_wait_while_a_text_field_has_focus() {
    let mut h = at_step(1);
    h.get_all_by_role(egui::accesskit::Role::TextInput).next().expect("a text field").focus();
    h.run();
    press(&mut h, Key::PageDown);
    press(&mut h, Key::ArrowRight);
    assert_eq!(step_of(&h), 1, "a step key fired while a text field had focus");
}

#[test]
fn numbers_are_eased_then_exact_and_then_idle() {
    // Step 1 → 2: ambient 0.05 → 0 (diffuse, a bool, switches at once).
    let mut h = at_step(1);
    settle(&mut h);
    let (old, new) = (expected_views(1)[0].ambient, expected_views(2)[0].ambient);
    assert!(old > new, "{old} {new}");
    h.key_press(Key::PageDown);
    let mut seen = Vec::new();
    let frames = (EASE_SECONDS / f64::from(STEP_DT)).ceil() as usize + 3;
    for _ in 0..frames {
        h.step();
        h.render().unwrap();
        seen.push(h.state().params.ambient);
    }
    println!("ambient per frame: {seen:?}");
    assert!(seen.iter().any(|a| *a < old && *a > new), "no value between {old} and {new}: {seen:?}");
    assert!(!h.state().params.diffuse, "a bool eased");
    // Within the easing's time (plus the frame it starts on and one more) exactly the step's.
    assert_eq!(h.state().all_views(), expected_views(2));
    assert!(h.state().lecture.as_ref().unwrap().easing.is_none());
    assert!(!h.state().lecture.as_ref().unwrap().free_play);
    settle(&mut h);
    let renders = h.state().viewport_renders();
    for _ in 0..5 {
        h.step();
        h.render().unwrap();
    }
    assert_eq!(h.state().viewport_renders(), renders, "idle frames rendered after the easing");
    assert!(!h.ctx.has_requested_repaint(), "the window keeps asking for frames after the easing");
}

#[test]
fn dot_blanks_the_viewport_and_shows_it_again() {
    let mut h = at_step(4);
    let centre = |h: &mut H| {
        let image = h.render().unwrap();
        let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
        // A quarter in: view A's part (the step is a comparison), not a marker.
        image.get_pixel(x + w / 4, y + hh / 2).0
    };
    let lit = centre(&mut h);
    assert_ne!(lit[..3], [0, 0, 0], "the scene is not black to begin with");
    press(&mut h, Key::Period);
    assert!(h.state().lecture.as_ref().unwrap().blank);
    assert_eq!(centre(&mut h)[..3], [0, 0, 0], "blanked viewport not black");
    press(&mut h, Key::Period);
    assert!(!h.state().lecture.as_ref().unwrap().blank);
    assert_eq!(centre(&mut h), lit);
    press(&mut h, Key::Period);
    press(&mut h, Key::PageDown);
    assert!(!h.state().lecture.as_ref().unwrap().blank, "a step key leaves the viewport blank");
}

#[test]
fn back_to_this_step_after_free_play() {
    let mut h = at_step(1);
    assert!(!h.state().lecture.as_ref().unwrap().free_play);
    slider(&mut h, "Ambient", 0.6);
    h.run();
    assert!(h.state().lecture.as_ref().unwrap().free_play, "a slider change is not free play");
    assert_eq!(h.state().params.ambient, 0.6);
    h.get_by_label("back to this step").click();
    h.run();
    assert_eq!(h.state().all_views(), expected_views(1));
    assert!(!h.state().lecture.as_ref().unwrap().free_play);
    // The camera too is free play.
    h.state_mut().params.camera.yaw += 10.0;
    h.run();
    assert!(h.state().lecture.as_ref().unwrap().free_play, "a camera change is not free play");
}

#[test]
fn the_status_file_names_the_step() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("status.txt");
    let mut h = at_step(3);
    h.state_mut().set_status_file(path.clone());
    h.run();
    let count = builtin().steps.len();
    let line = |path: &std::path::Path| {
        let text = std::fs::read_to_string(path).unwrap();
        text.lines().find(|l| l.starts_with("lecture_step ")).map(str::to_owned)
    };
    h.state().flush_status_file();
    assert_eq!(line(&path), Some(format!("lecture_step 3/{count}")));
    press(&mut h, Key::PageDown);
    h.state().flush_status_file();
    assert_eq!(line(&path), Some(format!("lecture_step 4/{count}")));
    h.state_mut().lecture = None;
    h.run();
    h.state().flush_status_file();
    assert_eq!(line(&path), None, "the line stays after the lecture is closed");
}

#[test]
fn f5_presents_from_step_1_shift_f5_from_this_step_and_esc_leaves() {
    let mut h = at_step(5);
    h.key_press_modifiers(egui::Modifiers::SHIFT, Key::F5);
    h.run();
    assert!(h.state().presentation.on);
    assert_eq!(step_of(&h), 5, "Shift+F5 moved off the step");
    press(&mut h, Key::Escape);
    assert!(!h.state().presentation.on);
    press(&mut h, Key::F5);
    assert!(h.state().presentation.on);
    assert_eq!(step_of(&h), 1, "F5 did not start from step 1");
    assert_eq!(h.state().all_views(), expected_views(1));
}

#[test]
fn the_presentation_overlay_is_large_high_contrast_and_off_centre() {
    let mut h = at_step(1);
    h.state_mut().window.ui_scale = 2.0;
    h.ctx.set_zoom_factor(2.0);
    press(&mut h, Key::F5);
    h.run();
    let image = h.render().unwrap();
    let shown = h.state().lecture.as_ref().unwrap().overlay.expect("no overlay in presentation mode");
    let ppp = h.ctx.pixels_per_point();
    assert_eq!(ppp, 2.0);
    let window_height = image.height() as f32 / ppp;
    let share = shown.body_size / window_height;
    println!("body text {:.1} pt of {window_height} pt: {:.1} %", shown.body_size, share * 100.0);
    assert!(share >= 0.03, "body text {:.2} % of the window", share * 100.0);
    let [_, vy, _, vh] = h.state().viewport.viewport_px.unwrap();
    let centre_y = (vy + vh / 2) as f32 / ppp;
    let centre_free = shown.band.bottom() < centre_y || shown.band.top() > centre_y;
    assert!(centre_free, "the band {:?} covers the viewport's centre {centre_y}", shown.band);
    // Measured from the pixels: the band's brightest pixel (text) against its commonest (panel).
    let band = shown.band.shrink(4.0);
    let (x0, y0) = ((band.left() * ppp) as u32, (band.top() * ppp) as u32);
    let (w, hh) = ((band.width() * ppp) as u32, (band.height() * ppp) as u32);
    let crop = image::imageops::crop_imm(&image, x0, y0, w, hh).to_image();
    let mut counts = std::collections::HashMap::new();
    for p in crop.pixels() {
        *counts.entry(p.0).or_insert(0u32) += 1;
    }
    let panel = *counts.iter().max_by_key(|(_, n)| **n).unwrap().0;
    let text = crop.pixels().map(|p| p.0).max_by_key(|p| p[0] as u32 + p[1] as u32 + p[2] as u32).unwrap();
    let lum = |p: [u8; 4]| {
        let l = |v: u8| {
            let v = f64::from(v) / 255.0;
            if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }
        };
        0.2126 * l(p[0]) + 0.7152 * l(p[1]) + 0.0722 * l(p[2])
    };
    let measured = (lum(text) + 0.05) / (lum(panel) + 0.05);
    println!(
        "overlay: text {text:?} on panel {panel:?}: {measured:.1}:1; worst case {:.1}:1",
        lecture_ui::overlay_contrast()
    );
    assert!(measured >= 7.0, "{measured:.1}:1");
    assert!(lecture_ui::overlay_contrast() >= 7.0, "{:.1}:1 over a white viewport", lecture_ui::overlay_contrast());
    // Step 1 probes the floor's lower half: the band is at the top. Step 5 probes the
    // sphere's top contour: the band moves to the bottom.
    assert!(shown.band.bottom() < centre_y, "step 1: {:?}", shown.band);
    // (A clicker's key shows a long step's next page first.)
    while step_of(&h) < 5 {
        press(&mut h, Key::ArrowRight);
    }
    let shown = h.state().lecture.as_ref().unwrap().overlay.unwrap();
    assert_eq!(step_of(&h), 5);
    assert!(shown.band.top() > centre_y, "step 5: {:?}", shown.band);
}

#[test]
fn the_steps_highlights_mark_their_controls() {
    let mut h = at_step(1);
    h.run();
    let marked = lecture_ui::marked_controls(&h.ctx);
    println!("step 1 marks {marked:?}");
    for want in ["specular.model", "specular.phong_exponent"] {
        assert!(marked.iter().any(|m| m == want), "{want} not marked: {marked:?}");
    }
    assert!(!marked.iter().any(|m| m.starts_with("rim") || m.starts_with("cel")), "{marked:?}");
    // The step's plot (the lobes) is framed in the plots panel, the others are not.
    let image = h.render().unwrap();
    let gold = |kind| {
        let r = shadelab::app::plots::plot_frame(&h.ctx, kind).expect("plot drawn");
        let p = image.get_pixel((r.left() - 4.5) as u32, r.center().y as u32).0;
        p[..3] == [lecture_ui::MARK.r(), lecture_ui::MARK.g(), lecture_ui::MARK.b()]
    };
    assert!(gold(shadelab::app::plots::PlotKind::Lobes), "the lobe plot is not framed");
    assert!(!gold(shadelab::app::plots::PlotKind::Transfer), "the transfer plot is framed");
    // A step whose highlight is inside the (closed) Lights section marks its header.
    let lecture = builtin();
    let k = lecture.steps.iter().position(|s| s.highlight.iter().any(|p| p == "lights.0.color")).unwrap();
    h.state_mut().go_to_step(k);
    h.run();
    let marked = lecture_ui::marked_controls(&h.ctx);
    assert!(marked.iter().any(|m| m == "lights"), "{marked:?}");
    assert!(marked.iter().any(|m| m == "output.encode"), "{marked:?}");
}

#[test]
fn every_step_shows_in_the_panel_and_in_presentation_mode() {
    // The whole lecture with the keys alone, as a lecturer walks it: each step's text is
    // laid out (a glyph the font lacks would panic) and its scene is the step's.
    let mut h = at_step(1);
    let count = builtin().steps.len();
    for number in 1..=count {
        assert_eq!(step_of(&h), number);
        assert_eq!(h.state().all_views(), expected_views(number), "step {number}");
        if number == count / 2 {
            press(&mut h, Key::F11);
        }
        // In presentation mode a long step's text shows its pages first.
        let pages =
            h.state().lecture.as_ref().unwrap().overlay.filter(|_| h.state().presentation.on).map_or(1, |o| o.pages);
        for _ in 0..pages {
            press(&mut h, Key::PageDown);
        }
    }
    assert!(h.state().presentation.on);
}

#[test]
fn a_bad_lecture_file_is_reported_and_the_window_keeps_its_lecture() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken.ron");
    std::fs::write(&path, "(\n    steps: [\n        (title: \"x\", text: 3),\n    ],\n)\n").unwrap();
    let mut h = at_step(2);
    let before = h.state().all_views();
    h.state_mut().open_lecture_named(path.to_str().unwrap());
    h.run();
    let status = h.state().window.status.clone().unwrap();
    println!("{}", status.text);
    assert!(status.error && status.text.contains("broken.ron:3:"), "{}", status.text);
    assert_eq!(step_of(&h), 2);
    assert_eq!(h.state().all_views(), before);
    // A good file opens at step 1, its name the file's stem.
    let good = dir.path().join("mine.ron");
    std::fs::write(&good, lecture::LECTURES[0].1).unwrap();
    h.state_mut().open_lecture_named(good.to_str().unwrap());
    h.run();
    assert_eq!(h.state().lecture.as_ref().unwrap().lecture.name, "mine");
    assert_eq!(step_of(&h), 1);
}

#[test]
fn page_keys_still_act_after_a_button_was_clicked_but_arrows_do_not() {
    // A lecturer clicks "next >" once and then uses the clicker: the button keeps keyboard
    // focus, PageDown must still go on; an arrow moves egui's focus instead.
    let mut h = at_step(1);
    h.get_by_label("next >").focus();
    h.run();
    assert!(h.ctx.memory(|m| m.focused().is_some()));
    press(&mut h, Key::PageDown);
    assert_eq!(step_of(&h), 2, "PageDown ignored while a button had focus");
    press(&mut h, Key::PageUp);
    assert_eq!(step_of(&h), 1);
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "Ambient").focus();
    h.run();
    let ambient = h.state().params.ambient;
    press(&mut h, Key::ArrowRight);
    assert_eq!(step_of(&h), 1, "an arrow changed the step while a slider had focus");
    assert_ne!(h.state().params.ambient, ambient, "the focused slider did not get the arrow");
}
