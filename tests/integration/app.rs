//! The real app driven through egui_kittest on the software GPU: sliders by AccessKit role
//! and label, keys, presets, and the viewport's pixels against `shadelab render`'s.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::common;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use egui_kittest::wgpu::WgpuTestRenderer;
use egui_wgpu::{WgpuSetup, WgpuSetupExisting};
use shadelab::app::ShadelabApp;
use shadelab::compare::code_stats;
use shadelab::scene::{AttenuationMode, Encode, SpecularModel, TextureFormat};
use shadelab::{Params, presets};

pub(crate) fn harness(params: Params) -> Harness<'static, ShadelabApp> {
    // Polling a worker (a shader compile, a model load) asks for a few more frames; under load
    // "Edit shaders…" took 5-6 steps to settle, past kittest's default of 4 (it failed twice
    // that way). The bound stays: an app that never settles still fails.
    let mut h = Harness::builder()
        .with_max_steps(24)
        .with_size(egui::vec2(1280.0, 800.0))
        .renderer(kittest_renderer())
        .build_eframe(move |cc| ShadelabApp::with_params(cc, params));
    h.run();
    h
}

/// Kittest's wgpu renderer on the binary's one device (`common::gpu()`, opened as the window's
/// is: the adapter's limits and timestamp queries). Each harness needs its own egui renderer
/// (kittest refuses a used `RenderState`) but not its own device.
pub(crate) fn kittest_renderer() -> WgpuTestRenderer {
    let ctx = common::gpu();
    WgpuTestRenderer::from_setup(WgpuSetup::Existing(WgpuSetupExisting {
        instance: ctx.instance.clone(),
        adapter: ctx.adapter.clone(),
        device: ctx.device.clone(),
        queue: ctx.queue.clone(),
    }))
}

pub(crate) fn slider(h: &mut Harness<'static, ShadelabApp>, label: &str, value: f64) {
    h.get_by_role_and_label(Role::Slider, label).set_value_accesskit(value);
    h.run();
}

#[test]
fn sliders_change_the_parameters() {
    let mut h = harness(Params::default());
    slider(&mut h, "Blinn-Phong exponent", 64.0);
    assert_eq!(h.state().params.specular.blinn_exponent, 64.0);
    slider(&mut h, "Phong exponent", 1.0);
    assert_eq!(h.state().params.specular.phong_exponent, 1.0);
    slider(&mut h, "Rim power", 3.5);
    assert_eq!(h.state().params.rim.power, 3.5);
    h.get_by_label("Cel on").click();
    h.run();
    assert!(h.state().params.cel.enabled);
    slider(&mut h, "Bands", 5.0);
    assert_eq!(h.state().params.cel.bands, 5);
    slider(&mut h, "γ (output)", 1.8);
    assert_eq!(h.state().params.output.gamma, 1.8);
    // Values beyond the range are clamped to what the maths allows.
    slider(&mut h, "Blinn-Phong exponent", 1e9);
    assert!(h.state().params.validate().is_ok());
}

#[test]
fn keys_act_as_in_the_lecture() {
    let mut h = harness(presets::load("phong-8").unwrap());
    h.key_press(egui::Key::B);
    h.run();
    assert_eq!(h.state().params.specular.model, SpecularModel::BlinnPhong);
    assert_eq!(h.state().params.specular.exponent(), 32.0);
    h.key_press(egui::Key::B);
    h.run();
    assert_eq!(h.state().params.specular.model, SpecularModel::Phong);
    assert_eq!(h.state().params.specular.exponent(), 8.0);

    // Space: output encode and texture decode together, as the lecture's program.
    h.key_press(egui::Key::Space);
    h.run();
    assert_eq!(h.state().params.output.encode, Encode::Pow);
    assert_eq!(h.state().params.texture.format, TextureFormat::Srgb);
    h.key_press(egui::Key::Space);
    h.run();
    assert_eq!(h.state().params.output.encode, Encode::None);
    assert_eq!(h.state().params.texture.format, TextureFormat::Unorm);

    h.key_press(egui::Key::L);
    h.run();
    assert_eq!(h.state().params.attenuation.mode, AttenuationMode::Linear);
    h.key_press(egui::Key::L);
    h.run();
    assert_eq!(h.state().params.attenuation.mode, AttenuationMode::Quadratic);

    h.key_press(egui::Key::F1);
    h.run();
    assert!(h.state().window.show_keys);
    h.key_press(egui::Key::F11);
    h.run();
    assert!(h.state().presentation.on);
    h.key_press(egui::Key::Escape);
    h.run();
    assert!(!h.state().presentation.on);
}

#[test]
fn shortcuts_wait_while_a_widget_has_focus() {
    let mut h = harness(Params::default());
    let before = h.state().params.clone();
    h.get_all_by_role(Role::TextInput).next().expect("a text field").focus();
    h.run();
    h.key_press(egui::Key::Space);
    h.key_press(egui::Key::B);
    h.run();
    assert_eq!(h.state().params, before, "a shortcut fired while a text field had focus");
}

#[test]
fn presets_are_picked_and_reset() {
    let mut h = harness(Params::default());
    h.get_by_label("cel-3").click_accesskit();
    h.run();
    assert_eq!(h.state().params, presets::load("cel-3").unwrap());
    slider(&mut h, "Bands", 7.0);
    assert_eq!(h.state().params.cel.bands, 7);
    h.get_by_label("Reset to preset").click_accesskit();
    h.run();
    assert_eq!(h.state().params.cel.bands, 3);
}

#[test]
fn a_bad_file_shows_its_error_and_keeps_the_settings() {
    let mut h = harness(presets::load("rim").unwrap());
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, "(cel: (bands: 0))").unwrap();
    let before = h.state().params.clone();
    h.state_mut().load_params_file(&bad);
    h.run();
    assert_eq!(h.state().params, before);
    let status = h.state().window.status.clone().unwrap();
    assert!(status.error && status.text.contains("cel.bands = 0"), "{status:?}");
    h.state_mut().load_texture_file(&bad);
    assert_eq!(h.state().params, before);
    assert!(h.state().window.status.as_ref().unwrap().text.contains("texture not loaded"));
}

#[test]
fn viewport_shows_exactly_the_pixels_render_writes() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let mut srgb_target = Params::default();
    srgb_target.output.target = shadelab::scene::TargetFormat::Srgb;
    srgb_target.output.encode = Encode::None;
    for (name, params) in [
        ("default", Params::default()),
        ("gamma-on-quadratic", presets::load("gamma-on-quadratic").unwrap()),
        ("srgb-target", srgb_target),
    ] {
        let mut h = harness(params.clone());
        let window = h.render().expect("render");
        let [x, y, w, hh] = h.state().viewport.viewport_px.expect("viewport");
        let shown = image::imageops::crop_imm(&window, x, y, w, hh).to_image();
        let rendered = renderer.render_image(&params, w, hh).unwrap();
        let stats = code_stats(&shown, &rendered, None).expect("comparable images");
        if stats.max_diff > 1 {
            shadelab::compare::write_failure_images(
                &common::output_dir(),
                &format!("viewport-{name}"),
                &shown,
                &rendered,
            );
        }
        println!("{name}: viewport {w}×{hh} vs render: {stats}");
        assert!(stats.max_diff <= 1, "{name}: {stats}");
    }
}

#[test]
fn nothing_is_rendered_while_nothing_changes() {
    let mut h = harness(Params::default());
    // The first frame draws with the general shader while the specialised one compiles on a
    // worker thread; once that is swapped in, the image is drawn once more.
    settle(&mut h);
    let settled = h.state().viewport_renders();
    assert!((1..=2).contains(&settled), "{settled} renders to settle");
    for _ in 0..3 {
        h.step();
        h.render().unwrap();
    }
    assert_eq!(h.state().viewport_renders(), settled, "idle frames re-rendered the viewport");
    // Hovering a plot changes only the plot.
    h.hover_at(egui::pos2(1200.0, 150.0));
    h.run();
    h.render().unwrap();
    assert_eq!(h.state().viewport_renders(), settled, "a plot-only change re-rendered the viewport");
    slider(&mut h, "Ambient", 0.3);
    h.render().unwrap();
    assert_eq!(h.state().viewport_renders(), settled + 1);
}

/// Paints frames (at most 100) until the status line's render time differs from `before`:
/// the new time and how many frames it took to come back.
pub(crate) fn render_time_after(h: &mut Harness<'static, ShadelabApp>, before: Option<f64>) -> (Option<f64>, u32) {
    let mut frames = 0;
    while h.state().last_render_ms() == before && frames < 100 {
        h.step();
        h.render().unwrap();
        frames += 1;
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    (h.state().last_render_ms(), frames)
}

/// Renders until no specialised shader is compiling any more.
pub(crate) fn settle(h: &mut Harness<'static, ShadelabApp>) {
    for _ in 0..200 {
        // A new frame (as the app's repaint request gives it), painted.
        h.step();
        h.render().unwrap();
        if !h.state().compiling() {
            h.step();
            h.render().unwrap();
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(25));
    }
    panic!("the specialised shader never arrived");
}

#[test]
fn the_specialised_shader_is_swapped_in_without_changing_a_pixel() {
    let mut h = harness(presets::load("rim").unwrap());
    let first = h.render().unwrap();
    settle(&mut h);
    let settled = h.render().unwrap();
    assert!(h.state().viewport_specialised(), "still on the general shader");
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    let crop = |img: &image::RgbaImage| image::imageops::crop_imm(img, x, y, w, hh).to_image();
    let stats = code_stats(&crop(&first), &crop(&settled), None).expect("comparable images");
    assert!(stats.max_diff <= 1, "general and specialised differ: {stats}");
}

#[test]
fn orbit_zoom_and_reset_with_the_mouse() {
    let mut h = harness(Params::default());
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    let c = egui::pos2((x + w / 2) as f32, (y + hh / 2) as f32);
    h.hover_at(c);
    h.drag_at(c);
    h.run();
    h.hover_at(c + egui::vec2(50.0, 20.0));
    h.run();
    h.drop_at(c + egui::vec2(50.0, 20.0));
    h.run();
    let cam = h.state().params.camera.clone();
    assert!(cam.yaw != 0.0 && cam.pitch != 0.0, "{cam:?}");
    h.hover_at(c);
    h.run();
    h.event(egui::Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: egui::vec2(0.0, -120.0),
        modifiers: Default::default(),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Wheel,
    });
    h.run();
    h.run();
    assert!(h.state().params.camera.distance > 3.0);
}

#[test]
fn zero_size_and_tiny_windows_do_not_panic() {
    let mut h = harness(Params::default());
    // A minimised window: egui lays out a zero-size screen (kittest itself cannot render one).
    h.set_size(egui::vec2(0.0, 0.0));
    h.run();
    assert_eq!(h.state().viewport.viewport_px, None);
    for size in [egui::vec2(1.0, 1.0), egui::vec2(300.0, 100.0), egui::vec2(1280.0, 800.0)] {
        h.set_size(size);
        h.run();
        h.render().unwrap();
    }
    assert!(h.state().viewport.viewport_px.is_some());
}

#[test]
fn export_writes_numbered_pngs_with_params_and_reports_bad_folders() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let mut h = harness(presets::load("cel-5").unwrap());
    h.render().unwrap();
    let app = h.state_mut();
    app.export.settings.folder = dir.display().to_string();
    app.export.settings.size = shadelab::app::ExportSize::Custom;
    app.export.settings.custom = [320, 200];
    let first = app.export_viewport().expect("exported");
    let second = app.export_viewport().expect("exported again");
    assert_ne!(first, second, "an export overwrote the previous one");
    assert_eq!(image::open(&first).unwrap().to_rgba8().dimensions(), (320, 200));
    assert_eq!(shadelab::export::read_png_params(&second).unwrap(), presets::load("cel-5").unwrap());
    app.export.settings.folder = "/nonexistent/folder".into();
    assert!(app.export_viewport().is_none());
    let status = app.window.status.clone().unwrap();
    assert!(status.error && status.text.contains("/nonexistent/folder does not exist"), "{status:?}");
    // The exported PNG loads back as a preset.
    let mut h2 = harness(Params::default());
    h2.state_mut().load_params_file(&first);
    assert_eq!(h2.state().params, presets::load("cel-5").unwrap());
}

#[test]
fn window_snapshot() {
    let mut h = harness(Params::default());
    h.run();
    // The status line shows the measured render time, which varies from run to run.
    h.mask(egui::Rect::from_min_max(egui::pos2(0.0, 770.0), egui::pos2(1280.0, 800.0)));
    h.snapshot("window-default");
}

#[test]
fn dropped_files_open_as_params_or_texture() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let mut h = harness(Params::default());
    // A params file.
    let ron = dir.join("cel.ron");
    std::fs::write(&ron, presets::source("cel-5").unwrap()).unwrap();
    h.state_mut().open_dropped(&ron);
    assert_eq!(h.state().params, presets::load("cel-5").unwrap());
    // A PNG exported by shadelab: its embedded params.
    let exported = dir.join("slide.png");
    let img = image::RgbaImage::from_pixel(4, 4, image::Rgba([26, 26, 26, 255]));
    shadelab::export::write_png(&exported, &img, Some(&presets::load("rim").unwrap())).unwrap();
    h.state_mut().open_dropped(&exported);
    assert_eq!(h.state().params, presets::load("rim").unwrap());
    // Any other PNG: the texture.
    let tex = dir.join("tex.png");
    img.save(&tex).unwrap();
    h.state_mut().open_dropped(&tex);
    assert_eq!(h.state().params.texture.source, Some(shadelab::scene::TextureSource::File(tex.clone())));
    // Something else: an error naming what is accepted, settings kept.
    let before = h.state().params.clone();
    h.state_mut().open_dropped(&dir.join("notes.txt"));
    assert_eq!(h.state().params, before);
    assert!(h.state().window.status.as_ref().unwrap().text.contains("drop a params file (.ron)"));
}

/// The viewport records its render into egui's own encoder and never waits for the GPU: the
/// frame that rendered has no time yet; later frames, which render nothing, bring it back.
#[test]
fn the_render_time_comes_back_frames_later_and_is_never_waited_for() {
    let mut h = harness(Params::default());
    settle(&mut h);
    for _ in 0..3 {
        h.step();
        h.render().unwrap();
    }
    let renders = h.state().viewport_renders();
    slider(&mut h, "Ambient", 0.3);
    h.render().unwrap();
    assert_eq!(h.state().viewport_renders(), renders + 1, "the slider re-rendered the viewport");
    let before = h.state().last_render_ms();
    let (ms, frames) = render_time_after(&mut h, before);
    println!("render time {ms:?} ms came back {frames} frames after the render (was {before:?})");
    assert!(frames >= 1, "the time was known in the frame that rendered: the frame waited for the GPU");
    assert!(ms.is_some_and(|ms| ms > 0.0 && ms < 10_000.0), "the time never came back: {ms:?}");
    assert_eq!(h.state().viewport_renders(), renders + 1, "collecting the time rendered again");
}

/// At 1280×800 and UI scale 1 the four plots, axes included, fit the panel without scrolling,
/// for one light and for four, on a linear and a log distance axis.
#[test]
fn the_plots_fit_the_default_window() {
    for preset in ["default", "gamma-on-quadratic", "attenuation-klq"] {
        let mut h = harness(presets::load(preset).unwrap());
        h.run();
        assert!(h.state().presentation.plots_fit, "{preset}: the plots need scrolling at 1280×800");
        h.get_by_label("log d").click();
        h.run();
        assert!(h.state().presentation.plots_fit, "{preset}: the log-distance plots need scrolling at 1280×800");
    }
    // The check can fail: a window too short for four plots of their minimum height.
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 420.0))
        .renderer(kittest_renderer())
        .build_eframe(|cc| ShadelabApp::with_params(cc, Params::default()));
    h.run();
    assert!(!h.state().presentation.plots_fit, "420 px cannot hold four plots: the check does not measure");
}

/// The specular map's own format toggle sets the map's format, not the diffuse texture's.
#[test]
fn the_specular_map_format_toggle_sets_the_maps_format() {
    let mut h = harness(presets::load("srgb-specular-map-linear").unwrap());
    h.get_by_label("sRGB (wrong for data)").click_accesskit();
    h.run();
    assert_eq!(h.state().params, presets::load("srgb-specular-map-srgb").unwrap());
    h.get_by_label("linear (right)").click_accesskit();
    h.run();
    assert_eq!(h.state().params, presets::load("srgb-specular-map-linear").unwrap());
}
