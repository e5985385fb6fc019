//! The pixel inspector docked below the viewport (never over the image, at scale 1 and 2, in
//! compare views and in the lecture), its labels in presentation mode, and the overlay's
//! pages for a step text too long for its band.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use egui::{Event, Key, Modifiers, PointerButton, Rect};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::app::ShadelabApp;
use shadelab::app::dock::{InspectorDock, MIN_HEIGHT};
use shadelab::app::probe_labels_ui::probe_labels_shown;
use shadelab::lecture::{self, Lecture};
use shadelab::{Params, presets};

use crate::app::harness;
use crate::lecture_app::lecture_harness;

type H = Harness<'static, ShadelabApp>;

/// The viewport's rectangle in points.
fn viewport(h: &H) -> Rect {
    let [x, y, w, hh] = h.state().viewport.viewport_px.expect("no viewport");
    let ppp = h.ctx.pixels_per_point();
    Rect::from_min_size(egui::pos2(x as f32, y as f32) / ppp, egui::vec2(w as f32, hh as f32) / ppp)
}

/// Shared area: more than a sliver (two rectangles that only touch share an edge).
fn overlap(a: Rect, b: Rect) -> f32 {
    let i = a.intersect(b);
    if i.is_positive() { i.area() } else { 0.0 }
}

/// Every window, area and popup egui shows, and the docked panel: none may cover the viewport.
fn assert_nothing_covers_the_viewport(h: &H, what: &str) {
    let view = viewport(h);
    let layers: Vec<(egui::LayerId, Rect)> = h.ctx.memory(|m| {
        (m.areas().visible_layer_ids().into_iter())
            .filter(|l| l.order != egui::Order::Background)
            .filter_map(|l| m.area_rect(l.id).map(|r| (l, r)))
            .collect()
    });
    for (layer, rect) in &layers {
        assert!(overlap(*rect, view) < 1.0, "{what}: {layer:?} at {rect:?} covers the viewport {view:?}");
    }
    let dock = h.state().inspector.dock_rect.expect("the inspector is not shown");
    assert!(overlap(dock, view) < 1.0, "{what}: the inspector {dock:?} covers the viewport {view:?}");
    assert!(dock.top() >= view.bottom() - 0.5, "{what}: the inspector {dock:?} is not below the viewport {view:?}");
    println!("{what}: viewport {view:?}, inspector {dock:?}, {} other layers", layers.len());
}

/// Frames until the inspector's tables are back for `count` probe × view entries.
fn tables_back(h: &mut H, count: usize) {
    for _ in 0..100 {
        h.step();
        h.render().unwrap();
        let probing = &h.state().inspector.probing;
        let pixels = probing.pixels();
        if probing.entries.len() == count && probing.entries.iter().all(|e| pixels.contains(&e.inspection.pixel)) {
            h.run();
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    panic!("the tables never came: {} entries", h.state().inspector.probing.entries.len());
}

/// A status file line by its first word, once `app`'s writes so far are in the file.
fn status_line(app: &ShadelabApp, path: &std::path::Path, word: &str) -> Option<Vec<String>> {
    app.flush_status_file();
    let text = std::fs::read_to_string(path).unwrap();
    let line = text.lines().find(|l| l.split(' ').next() == Some(word))?;
    Some(line.split(' ').skip(1).map(str::to_owned).collect())
}

#[test]
fn the_docked_inspector_never_covers_the_viewport() {
    for scale in [1.0, 2.0] {
        let mut h = harness(presets::load("phong-8").unwrap());
        h.state_mut().view_from_preset(1, "blinn-32");
        h.state_mut().window.ui_scale = scale;
        h.ctx.set_zoom_factor(scale);
        let dir = tempfile::tempdir().unwrap();
        let status = dir.path().join("status.txt");
        h.state_mut().set_status_file(status.clone());
        h.run();
        assert_eq!(
            status_line(h.state(), &status, "inspector"),
            Some(vec!["none".to_owned()]),
            "no probes: no inspector"
        );
        let before = viewport(&h);
        // Two pins on each view's floor: four tables, more than the panel holds.
        let [_, _, w, hh] = h.state().viewport.viewport_px.unwrap();
        h.state_mut().inspector.probing.pinned = vec![[w / 4, hh * 3 / 4], [w / 4 + 8, hh * 3 / 4 + 12]];
        h.run();
        tables_back(&mut h, 4);
        let what = format!("scale {scale}");
        assert_nothing_covers_the_viewport(&h, &what);
        let view = viewport(&h);
        assert!(view.height() < before.height(), "{what}: the viewport did not make room");
        h.get_by_label_contains("probe 2 · view B");
        // The status file's line is the panel, in physical pixels, below the viewport's.
        let inspector: Vec<i64> =
            status_line(h.state(), &status, "inspector").unwrap().iter().map(|v| v.parse().unwrap()).collect();
        let view_line: Vec<i64> =
            status_line(h.state(), &status, "viewport").unwrap().iter().map(|v| v.parse().unwrap()).collect();
        assert!(inspector[1] >= view_line[1] + view_line[3], "{what}: inspector {inspector:?} viewport {view_line:?}");
        let dock = h.state().inspector.dock_rect.unwrap();
        assert_eq!(inspector[3], ((dock.bottom() * scale).round() - (dock.top() * scale).round()) as i64);
        // Collapsed: its header row only, the viewport grows, the status file says none.
        h.get_by_label("Pixel inspector").click();
        h.run();
        assert!(h.state().inspector.dock.collapsed);
        assert!(viewport(&h).height() > view.height(), "{what}: collapsing gave the viewport nothing");
        assert_eq!(status_line(h.state(), &status, "inspector"), Some(vec!["none".to_owned()]));
        h.get_by_label("Pixel inspector").click();
        h.run();
        assert!(!h.state().inspector.dock.collapsed);
        assert_nothing_covers_the_viewport(&h, &format!("{what}, opened again"));
    }
}

#[test]
fn the_inspector_is_resized_by_its_top_edge_and_remembered() {
    let mut h = harness(Params::default());
    h.state_mut().inspector.dock.height = 200.0;
    let [_, _, w, hh] = h.state().viewport.viewport_px.unwrap();
    h.state_mut().inspector.probing.current = Some([w / 2, hh / 2]);
    h.run();
    let dock = h.state().inspector.dock_rect.unwrap();
    assert!((dock.height() - 200.0).abs() <= 1.0, "{dock:?}");
    // Drag the top edge up by 60 points (from just inside the panel: above its edge is the
    // viewport, whose drag orbits).
    let (from, to) = (egui::pos2(dock.center().x, dock.top() + 2.0), egui::pos2(dock.center().x, dock.top() - 58.0));
    h.hover_at(from);
    h.run();
    h.event(Event::PointerButton {
        pos: from,
        button: PointerButton::Primary,
        pressed: true,
        modifiers: Modifiers::NONE,
    });
    h.run();
    h.hover_at(to);
    h.run();
    h.event(Event::PointerButton {
        pos: to,
        button: PointerButton::Primary,
        pressed: false,
        modifiers: Modifiers::NONE,
    });
    h.run();
    let height = h.state().inspector.dock.height;
    assert!((height - 260.0).abs() <= 2.0, "dragged to {height}");
    assert_nothing_covers_the_viewport(&h, "resized");
    // The clicked probe stayed on its surface point: the centre is the centre.
    let [_, _, w, hh] = h.state().viewport.viewport_px.unwrap();
    let p = h.state().inspector.probing.current.unwrap();
    assert!(p[0].abs_diff(w / 2) <= 1 && p[1].abs_diff(hh / 2) <= 1, "{p:?} in {w}×{hh}");
    // Kept in the settings file; a file from before it was kept loads with the default.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("settings.ron");
    let saved =
        shadelab::app::settings::Saved { inspector: InspectorDock { height, collapsed: true }, ..Default::default() };
    shadelab::app::settings::save_to(&file, &saved).unwrap();
    assert_eq!(shadelab::app::settings::load_from(&file).unwrap().unwrap().inspector, saved.inspector);
    std::fs::write(&file, "(ui_scale: 1.0)").unwrap();
    let old = shadelab::app::settings::load_from(&file).unwrap().unwrap();
    assert_eq!(old.inspector, InspectorDock::default());
    assert!(old.inspector.height > MIN_HEIGHT);
}

#[test]
fn in_the_lecture_the_inspector_leaves_the_floor_and_presentation_labels_the_probes() {
    let lecture = lecture::load_any("advanced-lighting").unwrap();
    for number in [1, 3] {
        let mut h = lecture_harness(lecture.clone(), number - 1);
        let (pins, views) = (h.state().inspector.probing.pinned.len(), h.state().view_count());
        tables_back(&mut h, pins * views);
        let what = format!("step {number}");
        assert_nothing_covers_the_viewport(&h, &what);
        // Every probed pixel is inside the viewport, so no panel hides it.
        let view = viewport(&h);
        let ppp = h.ctx.pixels_per_point();
        for p in &h.state().inspector.probing.pinned {
            let at = view.min + egui::vec2(p[0] as f32 + 0.5, p[1] as f32 + 0.5) / ppp;
            assert!(view.contains(at), "{what}: probe {p:?} outside {view:?}");
        }
        // Presentation mode: no panel; each probe has a label beside its marker.
        h.key_press_modifiers(Modifiers::SHIFT, Key::F5);
        h.run();
        tables_back(&mut h, pins * views);
        assert_eq!(h.state().inspector.dock_rect, None);
        let labels = probe_labels_shown(&h.ctx);
        let texts: Vec<&str> = labels.iter().map(|l| l.text.as_str()).collect();
        println!("{what}: labels {texts:?}");
        assert_eq!(labels.len(), pins * views, "{what}: {texts:?}");
        let shown = h.state().lecture.as_ref().unwrap().overlay.unwrap();
        let view = viewport(&h);
        for (k, l) in labels.iter().enumerate() {
            assert!(l.text.starts_with("spec "), "{what}: the step's term: {}", l.text);
            assert!(!l.rect.contains(l.pixel), "{what}: {l:?} covers its pixel");
            assert!(view.contains_rect(l.rect), "{what}: {l:?} outside the viewport {view:?}");
            assert!(!l.rect.intersects(shown.band), "{what}: {l:?} under the step's text {:?}", shown.band);
            assert!(l.rect.height() >= shown.body_size, "{what}: smaller than the overlay's text");
            for other in &labels[k + 1..] {
                assert!(!l.rect.intersects(other.rect), "{what}: {l:?} and {other:?} overlap");
                assert!(!l.rect.contains(other.pixel), "{what}: {l:?} covers {:?}", other.pixel);
            }
        }
        // Step 1's first probe is just past Phong's cut-off, its second just before.
        if number == 1 {
            assert!(texts[0].ends_with("past cut-off"), "{texts:?}");
            assert!(!texts[1].ends_with("past cut-off"), "{texts:?}");
            let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
            let image = h.render().unwrap();
            let crop = image::imageops::crop_imm(&image, x, y, w, hh).to_image();
            crop.save(crate::common::output_dir().join("presentation-probe-labels.png")).unwrap();
        }
    }
}

/// A lecture of two steps, the first with a text far too long for the overlay's band.
fn long_lecture() -> Lecture {
    let paragraph = "The reflection vector r and the view vector v: past 90° their dot product is negative, \
                     and max(dot(v, r), 0.0) holds the specular term at 0.";
    let text: Vec<String> = (1..=14).map(|k| format!("{k}. {paragraph}")).collect();
    let ron = format!(
        "(steps: [(title: \"A long step\", text: {:?}, preset: \"phong-cutoff\"), \
         (title: \"The next step\", text: \"Short.\", preset: \"phong-cutoff\")])",
        text.join("\n\n")
    );
    Lecture::from_ron("long", "long.ron", &ron).unwrap()
}

#[test]
fn a_long_step_text_continues_on_pages_before_the_next_step() {
    let mut h = lecture_harness(long_lecture(), 0);
    h.key_press(Key::F5);
    h.run();
    let shown = |h: &H| h.state().lecture.as_ref().unwrap().overlay.unwrap();
    let step = |h: &H| h.state().lecture.as_ref().unwrap().step;
    let first = shown(&h);
    println!("long step: {} pages at body {:.1} pt", first.pages, first.body_size);
    assert!(first.pages >= 2, "{first:?}");
    assert!(first.body_size >= 0.03 * 800.0, "shrunk past readable: {first:?}");
    let view = viewport(&h);
    assert!(first.band.bottom() <= view.top() + view.height() * 0.36 + 1.0, "{first:?}");
    for page in 1..first.pages {
        h.key_press(Key::PageDown);
        h.run();
        assert_eq!((step(&h), shown(&h).page), (0, page), "PageDown shows the rest first");
    }
    h.key_press(Key::PageDown);
    h.run();
    assert_eq!((step(&h), shown(&h).page, shown(&h).pages), (1, 0, 1), "then the next step");
    // PageUp goes back to the long step's last page, then page by page.
    h.key_press(Key::PageUp);
    h.run();
    assert_eq!((step(&h), shown(&h).page), (0, first.pages - 1));
    h.key_press(Key::PageUp);
    h.run();
    assert_eq!((step(&h), shown(&h).page), (0, first.pages - 2));
    // Out of presentation mode PageDown is the next step (the panel shows the whole text).
    h.key_press(Key::Escape);
    h.run();
    h.key_press(Key::PageDown);
    h.run();
    assert_eq!(step(&h), 1);
}

#[test]
fn the_lectures_texts_fit_their_band_or_page_at_1280x800() {
    let lecture = lecture::load_any("advanced-lighting").unwrap();
    let mut h = lecture_harness(lecture.clone(), 0);
    h.key_press(Key::F5);
    h.run();
    let mut report = Vec::new();
    for number in 1..=lecture.steps.len() {
        let shown = h.state().lecture.as_ref().unwrap().overlay.unwrap();
        assert_eq!(h.state().lecture.as_ref().unwrap().step + 1, number);
        assert!(shown.body_size >= 0.03 * 800.0, "step {number}: {shown:?}");
        report.push(format!("{number}: {} page(s) at {:.1} pt", shown.pages, shown.body_size));
        for _ in 0..shown.pages {
            h.key_press(Key::PageDown);
            h.run();
        }
    }
    println!("the lecture's steps at 1280×800: {}", report.join(", "));
}
