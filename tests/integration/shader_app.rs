//! Live shader editing the way a user meets it: the real app through egui_kittest, files
//! written into its watched shader folder.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::path::Path;
use std::time::Duration;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::Params;
use shadelab::app::ShadelabApp;
use shadelab::gpu::{INSPECT_WGSL, LECTURE_WGSL, RENDER_WGSL, Renderer, ShaderSet};

use super::app::{harness, settle};
use crate::common;

/// The viewport's lower two thirds (the banner covers its top edge), as painted.
fn viewport(h: &mut Harness<'static, ShadelabApp>) -> image::RgbaImage {
    let window = h.render().unwrap();
    let [x, y, w, hh] = h.state().viewport.viewport_px.expect("viewport");
    image::imageops::crop_imm(&window, x, y + hh / 3, w, hh - hh / 3).to_image()
}

/// Paints frames until `loads` shader loads have finished (the watcher's events arrive on
/// their own time: bounded by a frame count, not a clock), then until nothing compiles.
fn wait_for_load(h: &mut Harness<'static, ShadelabApp>, loads: u64) {
    for _ in 0..400 {
        if h.state().shader.loads >= loads && !h.state().shader.busy() {
            settle(h);
            return;
        }
        h.step();
        h.render().unwrap();
        std::thread::sleep(Duration::from_millis(25));
    }
    panic!("shader load {loads} never finished (status: {})", h.state().shader.status_line());
}

fn write(dir: &Path, name: &str, text: &str) {
    shadelab::files::write_bytes(&dir.join(name), text.as_bytes()).unwrap();
}

#[test]
fn edits_show_errors_keep_the_last_good_image_and_restores_come_back() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(Params::default());
    settle(&mut h);
    let original = viewport(&mut h);
    // An edit: no diffuse term. The viewport changes.
    let dark = LECTURE_WGSL.replacen("return max(dot(n, l), 0.0);", "return 0.0;", 1);
    assert_ne!(dark, LECTURE_WGSL);
    write(dir.path(), "lecture.wgsl", &dark);
    h.state_mut().set_shader_dir(dir.path().to_owned());
    wait_for_load(&mut h, 1);
    assert_eq!(h.state().shader.status_line(), "shader ok");
    let edited = viewport(&mut h);
    let changed = edited.pixels().zip(original.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > (edited.width() * edited.height() / 20) as usize, "the edit shows: {changed} pixels");
    // A broken edit, saved as an outside editor would: the error at its line, the image kept.
    let line = LECTURE_WGSL.lines().position(|l| l.starts_with("fn lambert_diffuse")).unwrap() + 2;
    write(dir.path(), "lecture.wgsl", &dark.replacen("return 0.0;", "return lx;", 1));
    wait_for_load(&mut h, 2);
    assert_eq!(h.state().shader.status_line(), format!("shader error lecture.wgsl:{line}:12"));
    let banner = format!("showing the last good shader — error at lecture.wgsl:{line}:12: ");
    h.get_by_label_contains(&banner);
    assert!(viewport(&mut h) == edited, "the last good shader keeps drawing");
    // Restored: the original image, and the banner is gone.
    write(dir.path(), "lecture.wgsl", LECTURE_WGSL);
    wait_for_load(&mut h, 3);
    assert_eq!(h.state().shader.status_line(), "shader ok");
    assert!(h.query_by_label_contains("showing the last good shader").is_none());
    assert!(viewport(&mut h) == original, "the built-in text draws the built-in image");
}

/// An edited render.wgsl that drops an override (turned into a constant) still compiles its
/// specialised pipelines: only the constants the module declares are passed (wgpu refuses
/// one the module lacks), and the ones it keeps still compile the disabled terms out.
#[test]
fn an_edited_shader_that_drops_an_override_still_specialises() {
    let ctx = common::gpu();
    let mut set = ShaderSet::builtin();
    set.render.text = RENDER_WGSL.replacen("override USE_RIM: bool = true;", "const USE_RIM: bool = false;", 1);
    assert_ne!(set.render.text, RENDER_WGSL);
    set.render.path = Some("edited/render.wgsl".into());
    let mut edited = Renderer::with_shaders(&ctx.device, &ctx.queue, &set).unwrap();
    let mut builtin = Renderer::new(&ctx.device, &ctx.queue).unwrap();
    let params = Params::default();
    assert!(!params.rim.enabled, "the default scene has no rim: the constant changes nothing");
    let a = edited.render_image(&params, 96, 64).unwrap();
    assert!(edited.last_specialised);
    assert!(a == builtin.render_image(&params, 96, 64).unwrap(), "same image as the built-in shader");
    // The kept overrides still specialise: with the diffuse term compiled out by its
    // override, the sphere changes exactly as the built-in shader's does.
    let no_diffuse = Params { diffuse: false, ..Params::default() };
    let (x, y) =
        (edited.render_image(&no_diffuse, 96, 64).unwrap(), builtin.render_image(&no_diffuse, 96, 64).unwrap());
    assert!(x == y, "the diffuse term is compiled out the same way");
}

/// "Edit shaders…": the built-in files are copied into the folder typed, it becomes the
/// shader folder, and lecture.wgsl opens in the editor.
#[test]
fn edit_shaders_copies_the_built_in_files_and_opens_the_lecture() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("mine");
    let mut h = harness(Params::default());
    h.get_by_label("Shaders…").click();
    h.run();
    h.state_mut().shader.dir_field = target.display().to_string();
    h.get_by_label("Edit shaders…").click();
    h.run();
    for name in shadelab::gpu::SHADER_FILES {
        let text = std::fs::read_to_string(target.join(name)).unwrap();
        assert_eq!(text, shadelab::gpu::builtin_text(name), "{name} is the built-in text");
    }
    assert_eq!(h.state().shader.dir.as_deref(), Some(target.as_path()));
    let editor = h.state().shader.editor.clone().expect("the editor is open");
    assert_eq!((editor.file, editor.text.as_str()), ("lecture.wgsl", LECTURE_WGSL));
    wait_for_load(&mut h, 1);
    assert_eq!(h.state().shader.status_line(), "shader ok");
}

/// "Edit shaders…" never replaces a user's file, and an empty folder field copies nothing
/// (it would mean the working folder).
#[test]
fn edit_shaders_keeps_a_users_files_and_refuses_an_empty_folder() {
    let dir = tempfile::tempdir().unwrap();
    let mine = "// my edited lecture\n".to_owned() + LECTURE_WGSL;
    std::fs::write(dir.path().join("lecture.wgsl"), &mine).unwrap();
    let mut h = harness(Params::default());
    h.get_by_label("Shaders…").click();
    h.run();
    h.state_mut().shader.dir_field = "  ".into();
    h.get_by_label("Edit shaders…").click();
    h.run();
    assert_eq!(h.state().shader.dir, None, "an empty field set no folder");
    assert!(h.state().window.status.as_ref().is_some_and(|s| s.error), "an empty field is an error");
    h.state_mut().shader.dir_field = dir.path().display().to_string();
    h.get_by_label("Edit shaders…").click();
    h.run();
    assert_eq!(std::fs::read_to_string(dir.path().join("lecture.wgsl")).unwrap(), mine, "the user's file is kept");
    let render = std::fs::read_to_string(dir.path().join("render.wgsl")).unwrap();
    assert_eq!(render, shadelab::gpu::builtin_text("render.wgsl"), "a missing file is copied");
    wait_for_load(&mut h, 1);
}

/// A user's render.wgsl without the probe entry point: the scene still draws, and the
/// inspector's GPU column says it is unavailable.
#[test]
fn a_render_shader_without_the_probe_draws_and_the_probe_is_unavailable() {
    let ctx = common::gpu();
    let mut set = ShaderSet::builtin();
    set.inspect.text = INSPECT_WGSL.replacen("fn fs_probe(", "fn fs_probe_renamed(", 1);
    assert_ne!(set.inspect.text, INSPECT_WGSL);
    set.render.path = Some("edited/render.wgsl".into());
    let mut r = Renderer::with_shaders(&ctx.device, &ctx.queue, &set).unwrap();
    let params = Params::default();
    let image = r.render_image(&params, 64, 48).unwrap();
    let builtin = Renderer::new(&ctx.device, &ctx.queue).unwrap().render_image(&params, 64, 48).unwrap();
    assert!(image == builtin, "the scene draws as with the built-in shader");
    let probe = r.probe_pixels(&params, 64, 48, &[[32, 24]]);
    assert!(matches!(probe, Err(shadelab::RenderError::ProbeUnsupported)), "{probe:?}");
}

/// composite.wgsl is watched too: red and blue swapped in the composite swap them on screen;
/// a broken composite is reported in composite.wgsl and the last good one keeps drawing.
#[test]
fn an_edited_composite_changes_the_screen_and_a_broken_one_is_placed() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(Params::default());
    settle(&mut h);
    let original = viewport(&mut h);
    let builtin = shadelab::gpu::COMPOSITE_WGSL;
    let swapped = builtin.replacen("return vec4f(c.rgb, 1.0);", "return vec4f(c.bgr, 1.0);", 1).replacen(
        "srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b)",
        "srgb_to_linear(c.b), srgb_to_linear(c.g), srgb_to_linear(c.r)",
        1,
    );
    assert_ne!(swapped, builtin);
    write(dir.path(), "composite.wgsl", &swapped);
    h.state_mut().set_shader_dir(dir.path().to_owned());
    wait_for_load(&mut h, 1);
    assert_eq!(h.state().shader.status_line(), "shader ok");
    let shown = viewport(&mut h);
    let mut expected = original.clone();
    for p in expected.pixels_mut() {
        p.0.swap(0, 2);
    }
    assert!(shown == expected, "the edited composite swaps red and blue");
    let line = builtin.lines().position(|l| l.contains("return vec4f(c.rgb, 1.0);")).unwrap() + 1;
    write(
        dir.path(),
        "composite.wgsl",
        &swapped.replacen("return vec4f(c.bgr, 1.0);", "return vec4f(c.bgrq, 1.0);", 1),
    );
    wait_for_load(&mut h, 2);
    let status = h.state().shader.status_line();
    assert!(status.starts_with(&format!("shader error composite.wgsl:{line}:")), "{status}");
    assert!(viewport(&mut h) == expected, "the last good composite keeps drawing");
}

/// A live edit rebuilds false colour from the edited composite too (it stayed on the built-in
/// module before): a composite.wgsl whose vertex shader covers no pixel blanks the
/// false-colour view as it blanks the images.
#[test]
fn an_edited_composite_rebuilds_false_colour() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(Params::default());
    h.state_mut().inspector.false_colour = shadelab::app::FalseColour::Term(shadelab::gpu::TermOutput::Diffuse);
    settle(&mut h);
    let original = viewport(&mut h);
    let builtin = shadelab::gpu::COMPOSITE_WGSL;
    let empty = builtin.replacen("return vec4f(xy * 2.0 - 1.0, 0.0, 1.0);", "return vec4f(xy * 0.0, 0.0, 1.0);", 1);
    assert_ne!(empty, builtin);
    write(dir.path(), "composite.wgsl", &empty);
    h.state_mut().set_shader_dir(dir.path().to_owned());
    wait_for_load(&mut h, 1);
    assert_eq!(h.state().shader.status_line(), "shader ok");
    let shown = viewport(&mut h);
    let changed = shown.pixels().zip(original.pixels()).filter(|(a, b)| a != b).count();
    assert!(
        changed > (shown.width() * shown.height() / 20) as usize,
        "false colour follows the edit: {changed} pixels"
    );
}

/// The status file's value of `key` (its first field after the name).
fn status_value(path: &Path, key: &str) -> Option<f64> {
    let text = std::fs::read_to_string(path).ok()?;
    text.lines().find_map(|l| l.strip_prefix(key)?.strip_prefix(' ')?.trim().parse().ok())
}

/// A save the watcher sees is timed, from its event to the first frame drawn with the new
/// shader, and the status file reports it: `shader_reload_ms_p50`/`_p95` and
/// `shader_reload_count`. Only that there is a positive time is asserted, never a bound (the
/// bound is the benchmark's, `scripts/measure-reload`).
#[test]
fn a_watched_edit_is_timed_and_reported_in_the_status_file() {
    let dir = tempfile::tempdir().unwrap();
    let (shaders, status) = (dir.path().join("shaders"), dir.path().join("status.txt"));
    std::fs::create_dir(&shaders).unwrap();
    let mut h = harness(Params::default());
    h.state_mut().set_status_file(status.clone());
    // An empty folder: the built-in files, nothing to compile.
    h.state_mut().set_shader_dir(shaders.clone());
    wait_for_load(&mut h, 1);
    let original = viewport(&mut h);
    h.state().flush_status_file();
    assert_eq!(status_value(&status, "shader_reload_count"), Some(0.0), "no save yet");
    let dark = LECTURE_WGSL.replacen("return max(dot(n, l), 0.0);", "return 0.0;", 1);
    write(&shaders, "lecture.wgsl", &dark);
    wait_for_load(&mut h, 2);
    let edited = viewport(&mut h);
    let changed = edited.pixels().zip(original.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > (edited.width() * edited.height() / 20) as usize, "the edit shows: {changed} pixels");
    // The frames after the first one drawn with it collect its time (bounded by frames).
    for _ in 0..100 {
        h.state().flush_status_file();
        if status_value(&status, "shader_reload_count").is_some_and(|n| n >= 1.0) {
            break;
        }
        h.step();
        h.render().unwrap();
        std::thread::sleep(Duration::from_millis(10));
    }
    h.state().flush_status_file();
    let text = std::fs::read_to_string(&status).unwrap();
    assert!(status_value(&status, "shader_reload_count").is_some_and(|n| n >= 1.0), "{text}");
    for key in ["shader_reload_ms_p50", "shader_reload_ms_p95"] {
        assert!(status_value(&status, key).is_some_and(|ms| ms > 0.0 && ms.is_finite()), "{key}: {text}");
    }
}

/// Only the parts an edit changes are compiled: composite.wgsl alone is the composite's, the
/// scene's files alone the scene's, lecture.wgsl both. In the window, an edit of composite.wgsl
/// alone draws no view again (the scene's pipelines are not rebuilt), yet shows.
#[test]
fn an_edit_compiles_only_the_parts_it_changes() {
    use shadelab::app::shader_edit::changed_parts;
    let builtin = ShaderSet::builtin();
    let edit = |f: fn(&mut ShaderSet) -> &mut String| {
        let mut set = builtin.clone();
        f(&mut set).push_str("\n// edited\n");
        changed_parts(&builtin, &set)
    };
    assert_eq!(edit(|s| &mut s.composite.text), (false, true));
    assert_eq!(edit(|s| &mut s.render.text), (true, false));
    assert_eq!(edit(|s| &mut s.inspect.text), (true, false));
    assert_eq!(edit(|s| &mut s.sphere.text), (true, false));
    assert_eq!(edit(|s| &mut s.lecture.text), (true, true));
    assert_eq!(changed_parts(&builtin, &builtin), (false, false));

    let dir = tempfile::tempdir().unwrap();
    let mut h = harness(Params::default());
    h.state_mut().set_shader_dir(dir.path().to_owned());
    wait_for_load(&mut h, 1);
    let (original, renders) = (viewport(&mut h), h.state().viewport_renders());
    let builtin = shadelab::gpu::COMPOSITE_WGSL;
    let swapped = builtin.replacen("return vec4f(c.rgb, 1.0);", "return vec4f(c.bgr, 1.0);", 1).replacen(
        "srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b)",
        "srgb_to_linear(c.b), srgb_to_linear(c.g), srgb_to_linear(c.r)",
        1,
    );
    assert_ne!(swapped, builtin);
    write(dir.path(), "composite.wgsl", &swapped);
    wait_for_load(&mut h, 2);
    assert_eq!(h.state().shader.status_line(), "shader ok");
    assert!(viewport(&mut h) != original, "the edited composite shows");
    assert_eq!(h.state().viewport_renders(), renders, "no view was drawn again for a composite edit");
}
