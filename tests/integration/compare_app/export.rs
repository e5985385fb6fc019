//! The compare views' exports (section 4) and the ꟻLIP map, in the window.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use super::*;
fn viewport(h: &mut H) -> image::RgbaImage {
    let window = h.render().unwrap();
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    image::imageops::crop_imm(&window, x, y, w, hh).to_image()
}

/// Section 4 in the window: the comparison as shown goes through `figure::render` with every
/// view and the layout embedded; opening that PNG (dropped, or the params field) restores the
/// whole comparison and the viewport's pixels; a bad chunk changes nothing.
#[test]
fn a_comparison_exported_from_the_window_opens_again_as_it_was() {
    let tmp = tempfile::tempdir().unwrap();
    let mut h = open("compare-phong-blinn");
    {
        let app = h.state_mut();
        app.compare.layout = WindowLayout::Split;
        app.compare.divider = 0.37;
        app.compare.labels = false;
        app.export.settings.folder = tmp.path().display().to_string();
        app.export.settings.size = shadelab::app::ExportSize::Custom;
        app.export.settings.custom = [320, 200];
        app.window.status = None;
    }
    settle_views(&mut h);
    let shown = viewport(&mut h);
    let path = h.state_mut().export_viewport().expect("exported");
    // The status line's text may wrap and move the viewport: compared without it.
    h.state_mut().window.status = None;
    assert!(path.file_name().unwrap().to_string_lossy().ends_with("-split.png"), "{path:?}");
    let embedded = shadelab::export::read_png_compare(&path).unwrap().expect("a shadelab-compare chunk");
    assert_eq!(Some(&embedded), h.state().window_comparison().as_ref());
    assert_eq!(shadelab::export::read_png_params(&path).unwrap(), h.state().view(0), "shadelab-params is not view A");
    let mut renderer = common::renderer(common::gpu());
    let cli = shadelab::figure::render(&embedded, 320, 200, &mut renderer).unwrap();
    let png = image::open(&path).unwrap().to_rgba8();
    assert!(png == cli, "the window's figure is not figure::render's");
    let before = (h.state().all_views(), h.state().window_comparison());
    // Another state, then the PNG dropped on the window.
    h.state_mut().single_view();
    h.state_mut().params = presets::load("cel-3").unwrap();
    h.state_mut().compare.labels = true;
    h.run();
    h.state_mut().open_dropped(&path);
    h.state_mut().window.status = None;
    settle_views(&mut h);
    assert_eq!((h.state().all_views(), h.state().window_comparison()), before);
    assert_eq!(h.state().effective_layout(), Some(WindowLayout::Split));
    let again = viewport(&mut h);
    println!("viewport {:?} before, {:?} after restoring", shown.dimensions(), again.dimensions());
    let stats = code_stats(&again, &shown, None).unwrap();
    assert_eq!(stats.max_diff, 0, "the restored viewport differs: {stats}");
    // A bad comparison chunk: a clear message and nothing changed.
    let bad = tmp.path().join("bad.png");
    let broken = shadelab::figure::Comparison { divider: 1.5, ..embedded.clone() };
    shadelab::export::write_figure_png(&bad, &png, &broken).unwrap();
    h.state_mut().single_view();
    let kept = h.state().all_views();
    h.state_mut().open_dropped(&bad);
    let status = h.state().window.status.clone().unwrap();
    assert!(status.error && status.text.contains("not loaded") && status.text.contains("divider"), "{status:?}");
    assert_eq!(h.state().all_views(), kept, "a bad chunk changed the views");
    h.state_mut().load_params_file(&bad);
    assert_eq!(h.state().all_views(), kept, "a bad chunk changed the views through the params field");
}

/// "Each view on its own": one PNG per view at the full size, named by letter and label, each
/// with its own params; the difference layout exports through `figure::render` too.
#[test]
fn each_view_exports_on_its_own_with_its_letter_and_label() {
    let tmp = tempfile::tempdir().unwrap();
    let mut h = open("compare-phong-blinn");
    {
        let app = h.state_mut();
        app.export.settings.folder = tmp.path().display().to_string();
        app.export.settings.name = "fig".into();
        app.export.settings.size = shadelab::app::ExportSize::Custom;
        app.export.settings.custom = [200, 150];
        app.export.settings.views = shadelab::app::ExportViews::EachView;
    }
    let paths = h.state_mut().export_views();
    let names: Vec<String> = paths.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
    assert_eq!(names, ["fig-A-phong-8.png", "fig-B-blinn-phong-32.png"]);
    let mut renderer = common::renderer(common::gpu());
    for (i, path) in paths.iter().enumerate() {
        let view = h.state().view(i);
        assert_eq!(shadelab::export::read_png_params(path).unwrap(), view);
        assert!(image::open(path).unwrap().to_rgba8() == renderer.render_image(&view, 200, 150).unwrap());
    }
    h.state_mut().export.settings.views = shadelab::app::ExportViews::AsShown;
    h.state_mut().compare.layout = WindowLayout::Difference;
    h.state_mut().compare.difference = DifferenceSpace::Codes;
    h.state_mut().compare.full_scale[1] = 40.0;
    h.run();
    let path = h.state_mut().export_viewport().unwrap();
    let c = shadelab::export::read_png_compare(&path).unwrap().unwrap();
    assert_eq!((c.difference, c.full_scale), (DifferenceSpace::Codes, Some(40.0)), "not the difference as shown");
    // ꟻLIP: the views rendered in the frame, the map and the PNG written on a worker thread.
    h.state_mut().compare.difference = DifferenceSpace::Flip;
    h.run();
    let path = h.state_mut().export_viewport().unwrap();
    assert!(step_until(&mut h, |a| a.exports_in_flight() == 0), "the FLIP export never finished");
    h.run();
    let status = h.state().window.status.clone().unwrap();
    assert_eq!(status.text, format!("exported 200×150 to {}", path.display()), "the worker's status did not come");
    let c = shadelab::export::read_png_compare(&path).unwrap().unwrap();
    assert_eq!((c.difference, c.full_scale), (DifferenceSpace::Flip, None));
    let png = image::open(&path).unwrap().to_rgba8();
    assert!(png == shadelab::figure::render(&c, 200, 150, &mut renderer).unwrap(), "not figure::render's FLIP map");
    // Flip is exported side by side.
    h.state_mut().compare.layout = WindowLayout::Flip;
    h.run();
    let c = h.state().window_comparison().unwrap();
    assert_eq!(c.layout, shadelab::figure::Layout::SideBySide);
}

/// Steps frames (the app asks for them while ꟻLIP is pending) until `done`, at most ~60 s.
fn step_until(h: &mut H, done: impl Fn(&ShadelabApp) -> bool) -> bool {
    for _ in 0..1200 {
        h.step();
        h.render().unwrap();
        if done(h.state()) {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    false
}

fn flip_shown(app: &ShadelabApp) -> Option<f64> {
    match app.compare.flip_status {
        shadelab::app::flip::FlipStatus::Shown { mean } => Some(mean),
        _ => None,
    }
}

/// The ꟻLIP map: made after the views settle, never during a drag (the pointer held still
/// over a settled scene included), 0 for a view against itself and as the CPU computes it for
/// gamma off against on.
#[test]
fn the_flip_map_shows_once_the_views_settle_and_never_during_a_drag() {
    let mut h = harness(presets::load("gamma-off-linear").unwrap());
    h.state_mut().view_from_preset(1, "gamma-off-linear");
    h.state_mut().compare.layout = WindowLayout::Difference;
    h.state_mut().compare.difference = DifferenceSpace::Flip;
    h.state_mut().compare.labels = false;
    h.run();
    assert!(step_until(&mut h, |a| flip_shown(a).is_some()), "the map never came: {:?}", h.state().compare.flip_status);
    assert_eq!(flip_shown(h.state()), Some(0.0), "FLIP of a view against itself");
    let shown = viewport(&mut h);
    let (w, hh) = shown.dimensions();
    let zero = shadelab::figure::magma_color(0.0).0;
    // Left of the colour bar and above the mean's text.
    let inside = |x: u32, y: u32| x < w - 120 && y < hh - 40;
    let wrong: Vec<_> = shown.enumerate_pixels().filter(|(x, y, p)| inside(*x, *y) && p.0 != zero).collect();
    assert!(wrong.is_empty(), "{} pixels not magma(0), first {:?}", wrong.len(), wrong.first());
    h.state_mut().view_from_preset(1, "gamma-on-linear");
    h.step();
    h.render().unwrap();
    // The map of the old views is not shown for the new ones.
    assert_eq!(h.state().compare.flip_status, shadelab::app::flip::FlipStatus::Pending, "a stale map is shown");
    assert!(step_until(&mut h, |a| flip_shown(a).is_some_and(|m| m > 0.0)), "{:?}", h.state().compare.flip_status);
    let mean = flip_shown(h.state()).unwrap();
    let mut renderer = common::renderer(common::gpu());
    let (a, b) = (h.state().view(0), h.state().view(1));
    let cpu = shadelab::figure::flip_map(
        &renderer.render_image(&a, w, hh).unwrap(),
        &renderer.render_image(&b, w, hh).unwrap(),
    )
    .unwrap();
    println!("window FLIP mean {mean:.5}, of render_image's {:.5}", cpu.mean);
    // The window's targets equal `render_image` to 1 code (check_parts): ꟻLIP barely moves.
    assert!((mean - cpu.mean).abs() < 2e-3, "window {mean} vs {}", cpu.mean);
    // A drag: the pointer down, moved, then held still over the scene.
    let [x, y, vw, vh] = h.state().viewport.viewport_px.unwrap();
    let c = egui::pos2((x + vw / 3) as f32, (y + vh / 2) as f32);
    h.hover_at(c);
    h.drag_at(c);
    h.run();
    h.hover_at(c + egui::vec2(30.0, 0.0));
    for _ in 0..40 {
        h.step();
        h.render().unwrap();
        let status = h.state().compare.flip_status;
        assert_eq!(status, shadelab::app::flip::FlipStatus::Pending, "FLIP shown or made during a drag");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    h.drop_at(c + egui::vec2(30.0, 0.0));
    h.run();
    assert!(
        step_until(&mut h, |a| flip_shown(a).is_some()),
        "no map after the drag: {:?}",
        h.state().compare.flip_status
    );
}
