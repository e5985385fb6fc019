//! The lecturer's pen in the window through egui_kittest: D turns it on, a drag draws and
//! neither orbits nor probes, C clears, a lecture step clears unless kept, a stroke stays on
//! its surface point when the window is resized, and an export "with annotations" carries
//! the strokes (and one without is the plain render).
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use egui::{Event, Key, Modifiers, PointerButton};
use egui_kittest::Harness;
use shadelab::Params;
use shadelab::annotate::Placement;
use shadelab::app::{ExportSize, ShadelabApp};

use crate::app::{harness, kittest_renderer, settle};

type H = Harness<'static, ShadelabApp>;

/// The sky blue of the pen's colours: far from the sphere's orange and the background.
const SKY_BLUE: usize = 2;

fn button(h: &mut H, pos: egui::Pos2, button: PointerButton, pressed: bool) {
    h.event(Event::PointerButton { pos, button, pressed, modifiers: Modifiers::NONE });
    h.run();
}

/// A drag with `which` through `path` (points), a frame at each point.
fn drag(h: &mut H, which: PointerButton, path: &[egui::Pos2]) {
    h.hover_at(path[0]);
    h.run();
    button(h, path[0], which, true);
    for p in &path[1..] {
        h.hover_at(*p);
        h.run();
    }
    button(h, path[path.len() - 1], which, false);
}

fn press(h: &mut H, key: Key) {
    h.key_press(key);
    h.run();
}

/// The viewport's rectangle in points (kittest renders at 1 pixel per point).
fn viewport(h: &H) -> egui::Rect {
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    egui::Rect::from_min_size(egui::pos2(x as f32, y as f32), egui::vec2(w as f32, hh as f32))
}

/// The single view's placement in the viewport as it is now.
fn whole(h: &H) -> Placement {
    let [_, _, w, hh] = h.state().viewport.viewport_px.unwrap();
    Placement { origin: [0.0, 0.0], render: [w, hh], clip: [0, 0, w, hh] }
}

/// The first column from the right, in the viewport's row `y` (from its top), where the
/// sphere starts (the background is dark grey, the sphere orange).
fn right_edge(window: &image::RgbaImage, rect: egui::Rect, y: u32) -> u32 {
    let (x0, y0) = (rect.min.x as u32, rect.min.y as u32);
    (0..rect.width() as u32).rev().find(|&x| window.get_pixel(x0 + x, y0 + y)[0] > 80).expect("the sphere's edge")
}

/// Where in the viewport the window shows the pen's sky blue: the mean of those pixels.
fn sky_blue_centroid(window: &image::RgbaImage, rect: egui::Rect) -> Option<[f32; 2]> {
    let (mut sum, mut n) = ([0.0f64; 2], 0.0);
    for y in 0..rect.height() as u32 {
        for x in 0..rect.width() as u32 {
            let p = window.get_pixel(rect.min.x as u32 + x, rect.min.y as u32 + y);
            if p[2] > 200 && p[0] < 120 && p[1] > 150 {
                (sum[0], sum[1], n) = (sum[0] + f64::from(x) + 0.5, sum[1] + f64::from(y) + 0.5, n + 1.0);
            }
        }
    }
    (n > 0.0).then(|| [(sum[0] / n) as f32, (sum[1] / n) as f32])
}

#[test]
fn d_turns_the_pen_on_and_a_drag_draws_without_orbiting_or_probing() {
    let mut h = harness(Params::default());
    let camera = h.state().params.camera.clone();
    let c = viewport(&h).center();
    press(&mut h, Key::D);
    assert!(h.state().pen.on);
    h.state_mut().pen.colour = SKY_BLUE;
    let path: Vec<egui::Pos2> = (0..8).map(|k| c + egui::vec2(20.0 * k as f32 - 80.0, 4.0 * k as f32)).collect();
    drag(&mut h, PointerButton::Primary, &path);
    assert_eq!(h.state().params.camera, camera, "drawing must not orbit");
    assert_eq!(h.state().inspector.probing.current, None, "drawing must not probe");
    let strokes = &h.state().pen.strokes;
    assert_eq!(strokes.len(), 1, "{strokes:?}");
    assert!(strokes[0].points.len() >= 7, "{:?}", strokes[0].points);
    // The first point is where the button went down, in image coordinates.
    let first = whole(&h).to_pixel(strokes[0].points[0]);
    let rect = viewport(&h);
    assert!((first[0] - (path[0].x - rect.min.x)).abs() < 0.01, "{first:?} vs {:?}", path[0]);
    // The window shows it (the pointer gone, so nothing else is drawn over it).
    h.event(Event::PointerGone);
    h.run();
    let window = h.render().unwrap();
    let centroid = sky_blue_centroid(&window, rect).expect("the stroke in the window");
    let mid = egui::pos2(c.x - 10.0 - rect.min.x, c.y + 14.0 - rect.min.y);
    assert!((centroid[0] - mid.x).abs() < 3.0 && (centroid[1] - mid.y).abs() < 3.0, "{centroid:?} vs {mid:?}");
    // A right-drag across it erases it; a second stroke, then C clears every one.
    let across: Vec<egui::Pos2> = (0..6).map(|k| c + egui::vec2(-30.0, 10.0 * k as f32 - 20.0)).collect();
    drag(&mut h, PointerButton::Secondary, &across);
    assert!(h.state().pen.strokes.is_empty(), "the eraser left {:?}", h.state().pen.strokes);
    assert_eq!(h.state().params.camera, camera, "erasing must not pan");
    drag(&mut h, PointerButton::Primary, &path);
    drag(&mut h, PointerButton::Primary, &path[..3]);
    press(&mut h, Key::Backspace);
    assert_eq!(h.state().pen.strokes.len(), 1);
    press(&mut h, Key::C);
    assert!(h.state().pen.strokes.is_empty());
    // Off again: the same drag orbits.
    press(&mut h, Key::D);
    drag(&mut h, PointerButton::Primary, &path);
    assert_ne!(h.state().params.camera, camera);
    assert!(h.state().pen.strokes.is_empty());
}

#[test]
fn a_lecture_step_clears_the_strokes_unless_kept() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_max_steps(40)
        .renderer(kittest_renderer())
        .build_eframe(|cc| ShadelabApp::with_params(cc, Params::default()));
    h.state_mut().open_lecture(shadelab::lecture::load_any("advanced-lighting").unwrap(), 0);
    h.run();
    press(&mut h, Key::D);
    let c = viewport(&h).center();
    let path = [c, c + egui::vec2(40.0, 0.0), c + egui::vec2(80.0, 10.0)];
    drag(&mut h, PointerButton::Primary, &path);
    assert_eq!(h.state().pen.strokes.len(), 1);
    press(&mut h, Key::PageDown);
    assert_eq!(h.state().lecture.as_ref().unwrap().step, 1);
    assert!(h.state().pen.strokes.is_empty(), "a step change keeps {:?}", h.state().pen.strokes);
    drag(&mut h, PointerButton::Primary, &path);
    h.state_mut().pen.keep = true;
    press(&mut h, Key::PageDown);
    assert_eq!(h.state().lecture.as_ref().unwrap().step, 2);
    assert_eq!(h.state().pen.strokes.len(), 1, "'keep strokes' lost them");
}

#[test]
fn a_stroke_stays_on_its_surface_point_when_the_window_is_resized() {
    // Far enough that the sphere's edge is inside the viewport at both sizes.
    let mut params = Params::default();
    params.camera.distance = 6.0;
    let mut h = harness(params);
    press(&mut h, Key::D);
    h.state_mut().pen.colour = SKY_BLUE;
    h.state_mut().pen.width = 2;
    settle(&mut h);
    let rect = viewport(&h);
    let row = rect.height() as u32 / 2;
    // A dot (a click with the pen) on the sphere's right edge in the middle row.
    let edge = right_edge(&h.render().unwrap(), rect, row);
    assert!(edge + 20 < rect.width() as u32, "the edge at {edge} is not the sphere's");
    let pos = rect.min + egui::vec2(edge as f32 + 0.5, row as f32 + 0.5);
    drag(&mut h, PointerButton::Primary, &[pos]);
    assert_eq!(h.state().pen.strokes.len(), 1);
    h.event(Event::PointerGone);
    // Narrower and lower: the viewport's aspect changes (the side panels keep their width).
    h.set_size(egui::vec2(1000.0, 620.0));
    settle(&mut h);
    let resized = viewport(&h);
    assert_ne!(resized.aspect_ratio(), rect.aspect_ratio());
    let strokes = std::mem::take(&mut h.state_mut().pen.strokes);
    h.run();
    let row = resized.height() as u32 / 2;
    let edge = right_edge(&h.render().unwrap(), resized, row);
    assert!(edge + 20 < resized.width() as u32, "the edge at {edge} is not the sphere's");
    h.state_mut().pen.strokes = strokes;
    h.run();
    let window = h.render().unwrap();
    let Some(dot) = sky_blue_centroid(&window, resized) else {
        window.save(crate::common::output_dir().join("pen-resize.png")).unwrap();
        panic!("no dot after the resize: {:?} in {resized:?}", h.state().pen.strokes);
    };
    let want = [edge as f32 + 0.5, row as f32 + 0.5];
    let (dx, dy) = (dot[0] - want[0], dot[1] - want[1]);
    eprintln!(
        "pen resize: viewport {}×{} → {}×{}, edge at {want:?}, dot at {dot:?}",
        rect.width(),
        rect.height(),
        resized.width(),
        resized.height()
    );
    assert!(dx.abs() <= 1.5 && dy.abs() <= 1.5, "the dot is at {dot:?}, the edge at {want:?}");
    // The stored point maps to the same place through the placement at the new size.
    let mapped = whole(&h).to_pixel(h.state().pen.strokes[0].points[0]);
    assert!((mapped[0] - dot[0]).abs() <= 1.0 && (mapped[1] - dot[1]).abs() <= 1.0, "{mapped:?} vs {dot:?}");
}

#[test]
fn an_export_with_annotations_carries_the_strokes_and_one_without_is_unchanged() {
    let mut h = harness(Params::default());
    settle(&mut h);
    let dir = std::env::temp_dir().join(format!("shadelab-pen-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    {
        let s = &mut h.state_mut().export.settings;
        (s.folder, s.size, s.custom) = (dir.display().to_string(), ExportSize::Custom, [640, 400]);
    }
    let before_path = h.state_mut().export_viewport().expect("exported");
    press(&mut h, Key::D);
    h.state_mut().pen.colour = SKY_BLUE;
    h.state_mut().pen.width = 2;
    let c = viewport(&h).center();
    let path: Vec<egui::Pos2> = (0..6).map(|k| c + egui::vec2(30.0 * k as f32 - 75.0, -100.0)).collect();
    drag(&mut h, PointerButton::Primary, &path);
    let plain_path = h.state_mut().export_viewport().expect("exported");
    h.state_mut().export.settings.annotations = true;
    let marked_path = h.state_mut().export_viewport().expect("exported");
    let read = |p: &std::path::Path| image::open(p).unwrap().to_rgba8();
    let (before, plain, marked) = (read(&before_path), read(&plain_path), read(&marked_path));
    std::fs::remove_dir_all(&dir).unwrap();
    // Without annotations the strokes change nothing.
    assert!(plain == before, "an export without annotations changed with the strokes");
    let stroke = h.state().pen.strokes[0].clone();
    let place = Placement { origin: [0.0, 0.0], render: [640, 400], clip: [0, 0, 640, 400] };
    // With them: the stroke's colour along its path (between each two points), the rest as
    // it was; the line is 8 points wide at the viewport's height, scaled to the export's.
    for pair in stroke.points.windows(2) {
        let [a, b] = [place.to_pixel(pair[0]), place.to_pixel(pair[1])];
        let mid = marked.get_pixel(((a[0] + b[0]) / 2.0) as u32, ((a[1] + b[1]) / 2.0) as u32).0;
        assert_eq!(mid, [86, 180, 233, 255], "at {a:?}–{b:?}");
    }
    let width = place.width_px(stroke.width);
    let viewport_h = h.state().viewport.viewport_px.unwrap()[3] as f32;
    assert!((width - 8.0 * 400.0 / viewport_h).abs() < 1e-3, "{width}");
    let y = place.to_pixel(stroke.points[0])[1];
    let changed = |near: bool| {
        plain
            .enumerate_pixels()
            .filter(|(x, py, p)| ((*py as f32 - y).abs() <= width + 2.0) == near && *p != marked.get_pixel(*x, *py))
            .count()
    };
    let (inside, outside) = (changed(true), changed(false));
    eprintln!("pen export: line {width:.2} px wide at 640×400, {inside} pixels changed along it, {outside} elsewhere");
    assert_eq!(outside, 0, "pixels away from the stroke changed");
    let length = place.to_pixel(stroke.points[stroke.points.len() - 1])[0] - place.to_pixel(stroke.points[0])[0];
    assert!(inside as f32 > length * width, "only {inside} pixels changed along the stroke, {length} px long");
}
