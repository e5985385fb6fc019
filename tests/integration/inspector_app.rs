//! The pixel inspector in the window: a click probes, a drag does not, Ctrl+click pins,
//! Shift+hover follows the pointer; the GPU's probe comes back frames later without a wait
//! and its code is the pixel the viewport shows.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use egui::{Event, Modifiers, PointerButton};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::app::ShadelabApp;
use shadelab::{Params, presets};

use crate::app::{harness, settle};

fn button(h: &mut Harness<'static, ShadelabApp>, pos: egui::Pos2, pressed: bool, modifiers: Modifiers) {
    h.event(Event::PointerButton { pos, button: PointerButton::Primary, pressed, modifiers });
    h.run();
}

/// A click (press and release in place) with these modifiers held.
fn click(h: &mut Harness<'static, ShadelabApp>, pos: egui::Pos2, modifiers: Modifiers) {
    h.event(Event::ModifiersChanged(modifiers));
    h.hover_at(pos);
    h.run();
    button(h, pos, true, modifiers);
    button(h, pos, false, modifiers);
    h.event(Event::ModifiersChanged(Modifiers::NONE));
    h.run();
}

/// Frames until every view's probes are back (they are read a frame or two late).
fn probes_back(h: &mut Harness<'static, ShadelabApp>, views: usize, count: usize) {
    for _ in 0..100 {
        h.step();
        h.render().unwrap();
        let results = &h.state().inspector.probing.results;
        if results.iter().take(views).all(|r| r.as_ref().is_some_and(|r| r.probes.len() == count)) {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    panic!("the probes never came back: {:?}", h.state().inspector.probing.results);
}

/// The viewport's centre in points (kittest renders at 1 pixel per point).
fn centre(h: &Harness<'static, ShadelabApp>) -> (egui::Pos2, [u32; 2]) {
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    (egui::pos2((x + w / 2) as f32 + 0.5, (y + hh / 2) as f32 + 0.5), [w / 2, hh / 2])
}

#[test]
fn a_click_probes_the_pixel_the_viewport_shows() {
    let mut h = harness(Params::default());
    settle(&mut h);
    let camera = h.state().params.camera.clone();
    let (pos, _) = centre(&h);
    click(&mut h, pos, Modifiers::NONE);
    // The docked inspector opened below the viewport, which shrank: the probe stayed on its
    // surface point, the centre (within rounding).
    let (_, centre_now) = centre(&h);
    let pixel = h.state().inspector.probing.current.expect("the click did not probe");
    assert!(pixel[0].abs_diff(centre_now[0]) <= 1 && pixel[1].abs_diff(centre_now[1]) <= 1, "{pixel:?}");
    assert_eq!(h.state().params.camera, camera, "a click must not orbit");
    probes_back(&mut h, 1, 1);
    let probe = h.state().inspector.probing.results[0].as_ref().unwrap().probes[0].clone();
    assert!(probe.hit && probe.front_facing, "{probe:?}");
    assert_eq!(probe.pixel, pixel);
    // The probe is a point on the plots: its n·v and each light's distance.
    let points = &h.state().inspector.plot_probes;
    assert_eq!(points.len(), 1, "{points:?}");
    assert_eq!((points[0].label.as_str(), points[0].view), ("·", 0));
    assert_eq!(points[0].n_dot_v, f64::from(probe.n_dot_v));
    assert_eq!(points[0].distances.len(), Params::default().lights.len());
    // The probe's code is the byte the window shows at that pixel (the marker is drawn
    // over it as a ring, leaving the pixel itself visible; kittest's cursor would not).
    h.event(Event::PointerGone);
    h.run();
    let window = h.render().unwrap();
    let [x, y, ..] = h.state().viewport.viewport_px.unwrap();
    let shown = window.get_pixel(x + pixel[0], y + pixel[1]);
    let d = (0..3).map(|c| shown[c].abs_diff(probe.code[c])).max().unwrap();
    if d > 1 {
        window.save(crate::common::output_dir().join("inspector-click.png")).unwrap();
    }
    assert!(d <= 1, "window {shown:?} vs probe {:?}", probe.code);
    // The inspector's table: the GPU column with both f64 columns, for view A.
    h.run();
    let entries = &h.state().inspector.probing.entries;
    assert_eq!(entries.len(), 1);
    assert_eq!((entries[0].probe.as_str(), entries[0].view), ("·", 'A'));
    assert_eq!(entries[0].inspection.gpu.code, probe.code);
    assert!(entries[0].inspection.f64_exact.is_some(), "the exact ray hits the sphere at its centre");
    h.get_by_label_contains("current probe · view A");
    // Once back, nothing more is rendered while nothing changes.
    let renders = h.state().viewport_renders();
    for _ in 0..3 {
        h.step();
        h.render().unwrap();
    }
    assert_eq!(h.state().viewport_renders(), renders);
}

#[test]
fn a_drag_orbits_without_probing_and_ctrl_click_pins() {
    let mut h = harness(Params::default());
    let (pos, _) = centre(&h);
    h.hover_at(pos);
    h.run();
    button(&mut h, pos, true, Modifiers::NONE);
    h.hover_at(pos + egui::vec2(40.0, 10.0));
    h.run();
    button(&mut h, pos + egui::vec2(40.0, 10.0), false, Modifiers::NONE);
    assert_eq!(h.state().inspector.probing.current, None, "a drag is not a click");
    assert_ne!(h.state().params.camera, Params::default().camera);
    for k in 0..5 {
        click(&mut h, pos + egui::vec2(20.0 * k as f32 - 40.0, 0.0), Modifiers::COMMAND);
    }
    assert_eq!(h.state().inspector.probing.pinned.len(), 4, "at most four pins");
    assert_eq!(h.state().inspector.probing.current, None);
    probes_back(&mut h, 1, 4);
    // Ctrl+click on a pin unpins it. The first pin opened the docked inspector, which shrank
    // the viewport: that pin moved with its surface point, so the click goes where it is now.
    let ([x, y, ..], first) = (h.state().viewport.viewport_px.unwrap(), h.state().inspector.probing.pinned[0]);
    click(&mut h, egui::pos2((x + first[0]) as f32 + 0.5, (y + first[1]) as f32 + 0.5), Modifiers::COMMAND);
    assert_eq!(h.state().inspector.probing.pinned.len(), 3);
}

#[test]
fn shift_hover_probes_live_in_every_view() {
    let mut h = harness(presets::load("phong-8").unwrap());
    h.state_mut().view_from_preset(1, "blinn-32");
    h.run();
    // The first probe opens the docked inspector below the viewport, which shrinks: then the
    // pointer goes where the floor is.
    h.event(Event::ModifiersChanged(Modifiers::SHIFT));
    let (centre, _) = centre(&h);
    h.hover_at(centre);
    h.run();
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    // Side by side: view B's half, on the lecture's floor (above it is the background).
    let pos = egui::pos2((x + w * 3 / 4) as f32 + 0.5, (y + hh * 3 / 4) as f32 + 0.5);
    h.hover_at(pos);
    h.run();
    let Some(pixel) = h.state().inspector.probing.current else { panic!("Shift+hover did not probe") };
    assert_eq!(pixel[0], w * 3 / 4 - w / 2, "the pixel is in B's own image");
    probes_back(&mut h, 2, 1);
    let results = &h.state().inspector.probing.results;
    let (a, b) = (&results[0].as_ref().unwrap().probes[0], &results[1].as_ref().unwrap().probes[0]);
    assert!(a.hit && b.hit, "{a:?} {b:?} {:?}", h.state().viewport.viewport_px);
    assert_eq!(a.position, b.position, "one camera, one pixel: the same surface point");
    assert_ne!(a.specular, b.specular, "Phong 8 and Blinn-Phong 32 differ in the specular term");
    h.hover_at(pos + egui::vec2(-30.0, 0.0));
    h.run();
    assert_eq!(h.state().inspector.probing.current.map(|p| p[0]), Some(pixel[0] - 30));
}
