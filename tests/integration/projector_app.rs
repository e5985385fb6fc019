//! The projector window and the lecturer's console through egui_kittest on the software GPU.
//! kittest has one native window, so egui embeds the projector's viewport as a window inside
//! it (the real second window is the smoke test's): its pixels are a headless render's at its
//! size, the console previews that image without rendering the views again, the console shows
//! the step's whole text and the next step, keys act, and the status file names its size.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::app::{kittest_renderer, settle};

use egui::Key;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::Params;
use shadelab::app::ShadelabApp;
use shadelab::compare::code_stats;
use shadelab::lecture;

type H = Harness<'static, ShadelabApp>;

/// The window at 1280×800 with the projector open, its window small enough to sit inside
/// kittest's one surface.
fn with_projector(open_lecture: bool) -> H {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_max_steps(40)
        .renderer(kittest_renderer())
        .build_eframe(|cc| ShadelabApp::with_params(cc, Params::default()));
    if open_lecture {
        h.state_mut().open_lecture(lecture::load_any("advanced-lighting").unwrap(), 0);
    }
    h.state_mut().projector.placement.size = [560.0, 315.0];
    h.state_mut().set_projector(true);
    h.run();
    settle(&mut h);
    h
}

#[test]
fn the_projector_shows_a_headless_render_at_its_size_and_the_console_renders_nothing_more() {
    let mut h = with_projector(false);
    let [w, hh] = h.state().projector.render_size().expect("the projector's size");
    let [x, y, pw, ph] = h.state().projector.viewport_px.unwrap();
    assert_eq!([pw, ph], [w, hh]);
    let image = h.render().unwrap();
    // Without the right 8 columns: egui draws the embedded window's resize grip over its
    // bottom-right corner (the real window has none: the smoke test compares all of it).
    let shown = image::imageops::crop_imm(&image, x, y, w - 8, hh).to_image();
    let rendered = shadelab::gpu::render_headless(&Params::default(), w, hh).unwrap();
    let rendered = image::imageops::crop_imm(&rendered, 0, 0, w - 8, hh).to_image();
    let stats = code_stats(&shown, &rendered, None).expect("comparable images");
    if stats.max_diff > 1 {
        shadelab::compare::write_failure_images(&crate::common::output_dir(), "projector-app", &shown, &rendered);
        let far: Vec<(u32, u32)> = shown
            .enumerate_pixels()
            .filter(|(px, py, p)| p.0.iter().zip(rendered.get_pixel(*px, *py).0).any(|(a, b)| a.abs_diff(b) > 1))
            .map(|(px, py, _)| (px, py))
            .take(20)
            .collect();
        panic!("projector vs headless render: {stats}; at {far:?} of {w}×{hh}");
    }
    // Every view rendered at the projector's size: the console's preview is that image.
    assert_eq!(h.state().viewport_sizes(), vec![(0, [w, hh])]);
    let [_, _, cw, ch] = h.state().viewport.viewport_px.unwrap();
    assert!(cw < 1280 && (cw as f32 / ch as f32 - w as f32 / hh as f32).abs() < 0.02, "preview {cw}×{ch}");
    // Idle with both: frames render nothing.
    let renders = h.state().viewport_renders();
    for _ in 0..5 {
        h.step();
        h.render().unwrap();
    }
    assert_eq!(h.state().viewport_renders(), renders);
    // A change renders once, for both.
    h.state_mut().params.specular.strength = 0.9;
    h.run();
    h.render().unwrap();
    assert_eq!(h.state().viewport_renders(), renders + 1);
}

#[test]
fn the_status_file_names_the_projectors_size_and_w_closes_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("status.txt");
    let mut h = with_projector(false);
    h.state_mut().set_status_file(file.clone());
    h.run();
    let [w, hh] = h.state().projector.render_size().unwrap();
    h.state().flush_status_file();
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.lines().any(|l| l == format!("projector {w} {hh}")), "{text}");
    h.key_press(Key::W);
    h.run();
    settle(&mut h);
    assert!(!h.state().projector.open);
    h.state().flush_status_file();
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.lines().any(|l| l == "projector none"), "{text}");
    // One window again: the viewport renders at its own size.
    let [_, _, vw, vh] = h.state().viewport.viewport_px.unwrap();
    assert_eq!(h.state().viewport_sizes(), vec![(0, [vw, vh])]);
}

#[test]
fn the_console_shows_the_whole_step_the_next_one_and_follows_the_clicker() {
    let mut h = with_projector(true);
    let lecture = lecture::load_any("advanced-lighting").unwrap();
    let (first, second, third) = (&lecture.steps[0], &lecture.steps[1], &lecture.steps[2]);
    // The console's and the Lecture section's.
    assert_eq!(h.query_all_by_label(&format!("Step 1/{}: {}", lecture.steps.len(), first.title)).count(), 2);
    h.get_by_label(&format!("Next: {}", second.title));
    // The step's last sentence is there in full, not cut with "…".
    let last = lecture::text::plain(&first.text).into_iter().map(|(l, _)| l).rfind(|l| !l.trim().is_empty()).unwrap();
    let last = last.trim().trim_start_matches("> ").to_owned();
    assert!(
        h.query_all_by(|n| n.label().or(n.value()).is_some_and(|t| t.contains(last.as_str()))).next().is_some(),
        "the console lacks the step's last line {last:?}"
    );
    // The probes are placed at the projector's size (the image the audience sees).
    let [w, hh] = h.state().projector.render_size().unwrap();
    let scaled: Vec<[u32; 2]> = first.probes.iter().map(|&[px, py]| [px * w / 800, py * hh / 600]).collect();
    assert_eq!(h.state().inspector.probing.pinned, scaled);
    h.key_press(Key::PageDown);
    h.run();
    assert_eq!(h.state().lecture.as_ref().unwrap().step, 1);
    h.get_by_label(&format!("Next: {}", third.title));
    // F5 starts the console's clock.
    h.key_press(Key::F5);
    h.run();
    assert!(h.state().lecture.as_ref().unwrap().presented_at.is_some());
    let clock = std::cell::RefCell::new(Vec::new());
    let found = h
        .query_all_by(|n| {
            let label = n.label().or(n.value()).filter(|t| t.contains("since F5"));
            clock.borrow_mut().extend(label.clone());
            label.is_some_and(|t| t.ends_with("0 min since F5"))
        })
        .count();
    assert!(
        found > 0,
        "{:?} open {} presenting {}",
        clock.borrow(),
        h.state().projector.open,
        h.state().presentation.on
    );
}

#[test]
fn with_several_monitors_the_console_offers_them_and_remembers_the_choice() {
    use shadelab::app::projector::Monitor;
    let mut h = with_projector(false);
    let monitor = |name: &str, x: i32| Monitor { name: name.into(), position: [x, 0], size: [1920, 1080], scale: 1.0 };
    h.state_mut().projector.monitors = vec![monitor("laptop", 0), monitor("HDMI-1", 1920)];
    h.run();
    h.get_by_label("monitor").click();
    h.run();
    h.get_by_label("HDMI-1 1920×1080 at 1920,0").click();
    h.run();
    assert_eq!(h.state().projector.placement.monitor.as_deref(), Some("HDMI-1"));
    assert_eq!(h.state().projector.chosen_monitor().unwrap().origin_points(), [1920.0, 0.0]);
    // One monitor (or none known): no list, the current one.
    h.state_mut().projector.monitors.truncate(1);
    h.run();
    assert!(h.query_by_label("monitor").is_none());
}

/// The centroid of the pen's sky-blue pixels inside `rect` (pixels), relative to its top-left
/// as fractions of its height, and how many there are.
fn stroke_centroid(image: &image::RgbaImage, rect: [u32; 4], skip: Option<[u32; 4]>) -> (Option<[f32; 2]>, u32) {
    let [x0, y0, w, hh] = rect;
    let (mut sum, mut n) = ([0.0f64; 2], 0u32);
    for y in y0..y0 + hh {
        for x in x0..x0 + w {
            let covered = skip.is_some_and(|[sx, sy, sw, sh]| (sx..sx + sw).contains(&x) && (sy..sy + sh).contains(&y));
            let p = image.get_pixel(x, y);
            if !covered && p[2] > 200 && p[0] < 120 && p[1] > 150 {
                (sum[0], sum[1], n) = (sum[0] + f64::from(x - x0) + 0.5, sum[1] + f64::from(y - y0) + 0.5, n + 1);
            }
        }
    }
    let h = f64::from(hh);
    ((n > 0).then(|| [(sum[0] / f64::from(n) / h) as f32, (sum[1] / f64::from(n) / h) as f32]), n)
}

#[test]
fn a_pen_stroke_shows_in_both_windows_on_the_same_point_of_the_image() {
    let mut h = with_projector(false);
    // A horizontal stroke a little below the image's centre, in image coordinates (render
    // heights from the centre), sky blue (the pen's third colour).
    let points: Vec<[f32; 2]> = (0..8).map(|k| [-0.2 + 0.05 * k as f32, 0.3]).collect();
    let stroke = shadelab::annotate::Stroke { part: 0, colour: [86, 180, 233], width: 0.01, points };
    h.state_mut().pen.strokes.push(stroke);
    h.event(egui::Event::PointerGone);
    h.run();
    let image = h.render().unwrap();
    let projector = h.state().projector.viewport_px.unwrap();
    let console = h.state().viewport.viewport_px.unwrap();
    let (on_projector, n) = stroke_centroid(&image, projector, None);
    // The console's preview where kittest's embedded projector window does not cover it.
    let (on_console, m) = stroke_centroid(&image, console, Some(projector));
    assert!(n > 20 && m > 10, "stroke pixels: projector {n}, console {m}");
    let (p, c) = (on_projector.unwrap(), on_console.unwrap());
    // The same point of the image: its centre is at half the width, so compare from there.
    let aspect = projector[2] as f32 / projector[3] as f32;
    let expected = [aspect / 2.0, 0.5 + 0.3];
    assert!((p[1] - expected[1]).abs() < 0.02 && (p[0] - expected[0]).abs() < 0.05, "projector {p:?} vs {expected:?}");
    assert!((c[1] - p[1]).abs() < 0.03, "console {c:?} vs projector {p:?}");
}
