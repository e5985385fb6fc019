//! "Export sweep…" in the window through egui_kittest: a slider's context menu has it, the
//! dialog's range is the slider's, an export runs on its worker to an APNG of the sweep's
//! frames while the window stays live, Cancel stops it and leaves no file, and a bad value
//! is refused in the dialog with the library's one-line message.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::path::Path;

use egui::accesskit::Role;
use egui::{Event, Modifiers, PointerButton};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::Params;
use shadelab::app::ShadelabApp;
use shadelab::scene::SHININESS_RANGE;

use crate::app::{harness, slider};

type H = Harness<'static, ShadelabApp>;

/// Right-clicks the slider labelled `label` and chooses "Export sweep…".
fn open_sweep_dialog(h: &mut H, label: &str) {
    let pos = h.get_by_role_and_label(Role::Slider, label).rect().center();
    h.hover_at(pos);
    h.run();
    for pressed in [true, false] {
        h.event(Event::PointerButton { pos, button: PointerButton::Secondary, pressed, modifiers: Modifiers::NONE });
        h.run();
    }
    h.get_by_label("Export sweep…").click();
    h.run();
}

/// Pumps frames until the export's worker has ended (bounded: a worker that never ends fails).
/// The short wait between frames only paces the loop; nothing is timed.
fn until_done(h: &mut H) {
    for _ in 0..3000 {
        if !h.state().sweep_running() {
            return;
        }
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    panic!("the sweep export never ended");
}

/// A small sweep of `frames` frames into `out`, set in the open dialog.
fn small_sweep(h: &mut H, frames: u32, out: &Path) {
    let form = h.state_mut().sweep.form.as_mut().expect("the dialog is open");
    (form.sweep.frames, form.size, form.out) = (frames, [64, 48], out.display().to_string());
    h.run();
}

/// The frame count of an animated PNG (its `acTL` chunk), and its first frame's size.
fn apng_frames(path: &Path) -> (u32, [u32; 2]) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let reader = png::Decoder::new(file).read_info().unwrap();
    let info = reader.info();
    let frames = info.animation_control.expect("an animated PNG has an acTL chunk").num_frames;
    (frames, [info.width, info.height])
}

#[test]
fn a_sliders_context_menu_opens_the_sweep_dialog_with_its_range() {
    let mut h = harness(Params::default());
    let before = h.state().params.clone();
    open_sweep_dialog(&mut h, "Blinn-Phong exponent");
    assert_eq!(h.state().params, before, "the right click changes no value");
    let form = h.state().sweep.form.clone().expect("\"Export sweep…\" opens the dialog");
    assert_eq!(form.sweep.field, "specular.blinn_exponent");
    // A logarithmic slider's range is its lo..hi too.
    assert_eq!((form.sweep.from, form.sweep.to), SHININESS_RANGE);
    assert_eq!((form.sweep.frames, form.sweep.fps), (60, 30.0));
    // Another control: its own field and range.
    h.get_by_label("Close").click();
    h.run();
    assert!(h.state().sweep.form.is_none(), "Close closes the dialog");
    open_sweep_dialog(&mut h, "Specular strength");
    let form = h.state().sweep.form.clone().unwrap();
    assert_eq!((form.sweep.field.as_str(), form.sweep.from, form.sweep.to), ("specular.strength", 0.0, 4.0));
}

#[test]
fn an_export_runs_on_its_worker_to_an_apng_of_the_sweeps_frames() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("blinn.png");
    let mut h = harness(Params::default());
    open_sweep_dialog(&mut h, "Blinn-Phong exponent");
    small_sweep(&mut h, 7, &out);
    h.get_by_label("Export").click();
    // The frame that starts it returns with the export in flight (collected in a later frame).
    h.step();
    assert!(h.state().sweep_running(), "the export runs on its worker, not in the frame: {:?}", h.state().sweep.error);
    // The window stays live meanwhile: a control still edits the scene.
    slider(&mut h, "Specular strength", 1.5);
    assert_eq!(h.state().params.specular.strength, 1.5);
    until_done(&mut h);
    h.run();
    assert_eq!(apng_frames(&out), (7, [64, 48]), "{}", out.display());
    let status = h.state().window.status.clone().unwrap();
    assert!(!status.error && status.text.contains("blinn.png"), "{}", status.text);
    // The dialog says where it went, and the app goes on.
    h.get_by_label(&format!("written: {}", out.display()));
    slider(&mut h, "Specular strength", 0.5);
    assert_eq!(h.state().params.specular.strength, 0.5);
}

#[test]
fn cancel_stops_the_export_and_leaves_no_file() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("long.png");
    let mut h = harness(Params::default());
    open_sweep_dialog(&mut h, "Blinn-Phong exponent");
    // The most frames a sweep may have, at a size that takes a while: Cancel comes first.
    small_sweep(&mut h, 1000, &out);
    h.state_mut().sweep.form.as_mut().unwrap().size = [320, 240];
    h.get_by_label("Export").click();
    h.run();
    for _ in 0..3000 {
        if h.state().sweep_progress().is_some_and(|(done, _)| done > 0) {
            break;
        }
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let status = h.state().window.status.clone();
    let (done, total) = h.state().sweep_progress().unwrap_or_else(|| panic!("still running: {status:?}"));
    assert!(done > 0 && done < total, "{done} of {total}");
    h.get_by_label("Cancel").click();
    h.run();
    until_done(&mut h);
    h.run();
    assert!(!out.exists(), "a cancelled sweep writes nothing");
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 0, "no temporary file is left either");
    let status = h.state().window.status.clone().unwrap();
    assert!(status.text.contains("cancelled"), "{}", status.text);
    slider(&mut h, "Specular strength", 2.0);
    assert_eq!(h.state().params.specular.strength, 2.0);
}

#[test]
fn a_bad_value_is_refused_in_the_dialog_with_the_librarys_message() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("bad.png");
    let mut h = harness(Params::default());
    open_sweep_dialog(&mut h, "Blinn-Phong exponent");
    small_sweep(&mut h, 0, &out);
    let form = h.state().sweep.form.clone().unwrap();
    let message = form.sweep.check(&h.state().sweep_start()).expect_err("0 frames is refused").to_string();
    assert!(!message.contains('\n'), "one line: {message}");
    h.get_by_label("Export").click();
    h.run();
    assert!(!h.state().sweep_running(), "nothing is rendered");
    h.get_by_label(&message);
    // A range past the control's limits, too.
    h.state_mut().sweep.form.as_mut().unwrap().sweep.frames = 5;
    h.state_mut().sweep.form.as_mut().unwrap().sweep.to = 1e9;
    h.get_by_label("Export").click();
    h.run();
    assert!(!h.state().sweep_running());
    assert!(h.state().sweep.error.is_some());
    assert!(!out.exists());
    // The app goes on: a good value then exports.
    h.state_mut().sweep.form.as_mut().unwrap().sweep.to = 64.0;
    h.get_by_label("Export").click();
    h.run();
    until_done(&mut h);
    h.run();
    assert_eq!(apng_frames(&out).0, 5);
}

#[test]
fn while_comparing_the_menu_sweeps_the_selected_view_of_the_comparison() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("b.png");
    let mut h = harness(Params::default());
    h.state_mut().apply_preset("compare-phong-blinn");
    h.state_mut().select_view(1);
    h.run();
    open_sweep_dialog(&mut h, "Blinn-Phong exponent");
    assert_eq!(h.state().sweep.form.as_ref().unwrap().sweep.field, "B.specular.blinn_exponent");
    assert!(matches!(h.state().sweep_start(), shadelab::presets::Preset::Compare(_)), "the views as shown");
    small_sweep(&mut h, 3, &out);
    h.state_mut().sweep.form.as_mut().unwrap().size = [320, 160];
    h.get_by_label("Export").click();
    h.run();
    until_done(&mut h);
    h.run();
    assert_eq!(apng_frames(&out), (3, [320, 160]), "{:?}", h.state().window.status);
}
