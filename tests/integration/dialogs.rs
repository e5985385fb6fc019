//! The in-window file dialogs (src/app/file_dialog.rs) driven through egui_kittest: the
//! texture field's dialog filters, navigates and loads; the export folder's picks a folder;
//! recent files survive a save and load of the settings, missing ones are pruned; a bad file
//! chosen gets the typed path's message and changes nothing; "Save as" writes into the folder a
//! recent entry names, never over a file.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::path::{Path, PathBuf};
use std::time::Duration;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::Params;
use shadelab::app::ShadelabApp;
use shadelab::app::file_field::{self, PathKind, Recent};
use shadelab::app::settings::{self, Saved};
use shadelab::scene::TextureSource;

use crate::app::kittest_renderer;

type H = Harness<'static, ShadelabApp>;

/// The app at 1280×800. A dialog's first frames (window sizing, focus, the worker's answer)
/// take a few more steps to settle than kittest's default 4.
fn harness(params: Params) -> H {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_max_steps(40)
        .renderer(kittest_renderer())
        .build_eframe(move |cc| ShadelabApp::with_params(cc, params));
    h.run();
    h
}

/// Steps frames until `found` holds: the dialog lists a folder on a worker thread.
fn wait_until(h: &mut H, what: &str, found: impl Fn(&H) -> bool) {
    for _ in 0..500 {
        h.step();
        if found(h) {
            h.run();
            return;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    panic!("{what} never came");
}

fn png(path: &Path) {
    image::RgbaImage::from_pixel(4, 4, image::Rgba([200, 40, 30, 255])).save(path).unwrap();
}

/// Opens the dialog of the field `browse` ("Browse: texture") with the field set to `start`.
fn open_dialog(h: &mut H, browse: &str, start: &Path) {
    let start = format!("{}/", start.display());
    match browse {
        "Browse: texture" => h.state_mut().files.texture_field = start,
        "Browse: export folder" => h.state_mut().export.settings.folder = start,
        "Browse: save params" => h.state_mut().files.save_field = start,
        _ => unreachable!(),
    }
    h.run();
    h.get_by_label(browse).click_accesskit();
    let steps = h.run();
    println!("{browse}: the dialog settled in {steps} frames");
    // The dialog settles: no frame asks for the next one at once (an idle window stays idle).
    assert!(steps < 20, "{steps} frames to settle after opening the dialog");
}

fn dialog_open(h: &H, title: &str) -> bool {
    h.query_by_label(title).is_some()
}

#[test]
fn the_texture_dialog_filters_navigates_and_loads_the_chosen_png() {
    let tmp = tempfile::tempdir().unwrap();
    let pics = tmp.path().join("pics");
    std::fs::create_dir(&pics).unwrap();
    png(&pics.join("a.png"));
    std::fs::write(pics.join("notes.txt"), "not an image").unwrap();
    let mut h = harness(Params::default());
    open_dialog(&mut h, "Browse: texture", tmp.path());
    assert!(dialog_open(&h, "Open texture"));
    wait_until(&mut h, "the folder pics/ in the listing", |h| h.query_by_label("pics/").is_some());
    // Into the folder: select it, Enter (the location box keeps the keyboard).
    h.get_by_label("pics/").click_accesskit();
    h.run();
    h.key_press(egui::Key::Enter);
    wait_until(&mut h, "a.png in pics/", |h| h.query_by_label("a.png").is_some());
    assert!(h.query_by_label("notes.txt").is_none(), "the texture filter listed a .txt file");
    h.render().unwrap();
    let before = h.state().viewport_renders();
    h.get_by_label("a.png").click_accesskit();
    h.run();
    h.get_by_label("Open").click_accesskit();
    h.run();
    let chosen = pics.join("a.png");
    assert!(!dialog_open(&h, "Open texture"), "the dialog stayed open after Open");
    assert_eq!(h.state().params.texture.source, Some(TextureSource::File(chosen.clone())));
    assert_eq!(h.state().files.texture_field, chosen.display().to_string());
    assert!(h.state().window.status.as_ref().is_some_and(|s| !s.error), "{:?}", h.state().window.status);
    h.render().unwrap();
    assert!(h.state().viewport_renders() > before, "the viewport was not rendered with the texture");
    assert_eq!(file_field::snapshot(&h.state().files.recent).texture, vec![chosen]);
}

#[test]
fn the_export_folder_picker_sets_the_field_and_esc_closes_it() {
    let tmp = tempfile::tempdir().unwrap();
    let shots = tmp.path().join("shots");
    std::fs::create_dir(&shots).unwrap();
    png(&tmp.path().join("old.png"));
    let mut h = harness(Params::default());
    h.state_mut().export.show = true;
    // Esc closes the dialog and leaves the field as it was.
    open_dialog(&mut h, "Browse: export folder", tmp.path());
    assert!(dialog_open(&h, "Choose the export folder"));
    h.key_press(egui::Key::Escape);
    h.run();
    assert!(!dialog_open(&h, "Choose the export folder"), "Esc did not close the dialog");
    assert_eq!(h.state().export.settings.folder, format!("{}/", tmp.path().display()));
    assert!(h.state().export.show, "Esc in the dialog also closed the export window");

    open_dialog(&mut h, "Browse: export folder", tmp.path());
    wait_until(&mut h, "shots/ in the listing", |h| h.query_by_label("shots/").is_some());
    assert!(h.query_by_label("old.png").is_none(), "a folder picker listed a file");
    h.get_by_label("shots/").click_accesskit();
    h.run();
    h.get_by_label("Choose folder").click_accesskit();
    h.run();
    assert!(!dialog_open(&h, "Choose the export folder"));
    assert_eq!(h.state().export.settings.folder, shots.display().to_string());
    assert_eq!(file_field::snapshot(&h.state().files.recent).export_folder, vec![shots]);
}

#[test]
fn recent_files_survive_the_settings_file_and_missing_ones_are_pruned() {
    let tmp = tempfile::tempdir().unwrap();
    let (kept, gone) = (tmp.path().join("kept.png"), tmp.path().join("gone.png"));
    png(&kept);
    let mut recent = Recent::default();
    for p in [&gone, &kept] {
        recent.push(PathKind::Texture, p);
    }
    recent.push(PathKind::ShaderFolder, tmp.path());
    assert_eq!(recent.texture, vec![kept.clone(), gone.clone()], "most recent first");
    // Through the settings file and back.
    let file = tmp.path().join("data/settings.ron");
    let saved = Saved { recent: recent.clone(), ..Saved::default() };
    settings::save_to(&file, &saved).unwrap();
    assert_eq!(settings::load_from(&file).unwrap().unwrap().recent, recent);
    // A settings file from before recent files were kept still loads.
    std::fs::write(&file, "(ui_scale: 1.5)").unwrap();
    let old = settings::load_from(&file).unwrap().unwrap();
    assert_eq!((old.ui_scale, old.recent), (1.5, Recent::default()));
    // At most MAX_RECENT per kind; a path chosen again moves to the front.
    let mut many = Recent::default();
    for i in 0..12 {
        many.push(PathKind::Params, &tmp.path().join(format!("{i}.ron")));
    }
    many.push(PathKind::Params, &tmp.path().join("5.ron"));
    assert_eq!(many.params.len(), file_field::MAX_RECENT);
    assert_eq!(many.params[0], tmp.path().join("5.ron"));

    // The dialog shows the recent list and prunes the missing path when it checks it.
    let mut h = harness(Params::default());
    file_field::replace(&h.state().files.recent, recent);
    open_dialog(&mut h, "Browse: texture", tmp.path());
    wait_until(&mut h, "gone.png pruned", |h| file_field::snapshot(&h.state().files.recent).texture.len() == 1);
    assert_eq!(file_field::snapshot(&h.state().files.recent).texture, vec![kept.clone()]);
    assert!(h.query_by_label("gone.png").is_none(), "the missing file is still offered");
    // kept.png is both in Recent and in the folder's listing.
    assert_eq!(h.query_all_by_label("kept.png").count(), 2);
    assert_eq!(file_field::snapshot(&h.state().files.recent).shader_folder, vec![PathBuf::from(tmp.path())]);
}

#[test]
fn a_bad_file_chosen_in_the_dialog_gets_the_typed_paths_message_and_changes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.png");
    std::fs::write(&bad, "not a png at all").unwrap();
    let mut h = harness(Params::default());
    let before = h.state().params.clone();
    open_dialog(&mut h, "Browse: texture", tmp.path());
    wait_until(&mut h, "bad.png in the listing", |h| h.query_by_label("bad.png").is_some());
    h.get_by_label("bad.png").click_accesskit();
    h.run();
    h.get_by_label("Open").click_accesskit();
    h.run();
    let status = h.state().window.status.clone().expect("no message");
    assert!(status.error && status.text.starts_with("texture not loaded, settings kept"), "{status:?}");
    assert_eq!(h.state().params, before, "a bad file changed the settings");
    assert!(file_field::snapshot(&h.state().files.recent).texture.is_empty(), "a file that failed became recent");
    // The same path typed: the same message.
    h.state_mut().window.status = None;
    h.state_mut().files.texture_field = bad.display().to_string();
    h.run();
    h.get_by_label("Load texture").click_accesskit();
    h.run();
    assert_eq!(h.state().window.status.as_ref(), Some(&status));
}

#[test]
fn save_as_in_the_dialog_writes_beside_a_recent_file_that_a_click_only_names() {
    let tmp = tempfile::tempdir().unwrap();
    let (start, other) = (tmp.path().join("start"), tmp.path().join("other"));
    std::fs::create_dir(&start).unwrap();
    std::fs::create_dir(&other).unwrap();
    let prev = other.join("prev.ron");
    std::fs::write(&prev, "// an earlier save").unwrap();
    let mut h = harness(Params::default());
    let mut recent = Recent::default();
    recent.push(PathKind::Params, &prev);
    file_field::replace(&h.state().files.recent, recent);
    open_dialog(&mut h, "Browse: save params", &start);
    wait_until(&mut h, "the listing of start/", |h| h.query_by_label_contains("no folders or").is_some());
    // A recent entry in "Save as" goes to its folder and takes its name; it writes nothing.
    h.get_by_label("prev.ron").click_accesskit();
    wait_until(&mut h, "the listing of other/", |h| h.query_all_by_label("prev.ron").count() == 2);
    assert!(dialog_open(&h, "Save params as"), "a click on a recent entry saved at once");
    assert_eq!(std::fs::read_dir(&other).unwrap().count(), 1, "a click on a recent entry wrote a file");
    h.get_by_label("Save").click_accesskit();
    h.run();
    assert!(!dialog_open(&h, "Save params as"));
    // Never over the existing file: `-2` beside it, with the current settings.
    let written = other.join("prev-2.ron");
    assert_eq!(std::fs::read_to_string(&prev).unwrap(), "// an earlier save");
    assert!(shadelab::export::load_params_file(&written).unwrap() == h.state().params);
    assert_eq!(file_field::snapshot(&h.state().files.recent).params[0], written);
}

#[test]
fn a_folder_that_cannot_be_listed_is_said_so_in_the_dialog_and_up_leaves_it() {
    let tmp = tempfile::tempdir().unwrap();
    png(&tmp.path().join("here.png"));
    let mut h = harness(Params::default());
    open_dialog(&mut h, "Browse: texture", &tmp.path().join("missing"));
    wait_until(&mut h, "the listing's error", |h| h.query_by_label_contains("cannot be listed").is_some());
    let said = "missing cannot be listed: No such file or directory";
    assert!(h.query_by_label_contains(said).is_some(), "the dialog does not say why it shows nothing");
    assert!(dialog_open(&h, "Open texture"), "a folder that cannot be listed closed the dialog");
    h.get_by_label("Up").click_accesskit();
    wait_until(&mut h, "here.png in the parent", |h| h.query_by_label("here.png").is_some());
    assert!(h.state().window.status.as_ref().is_none_or(|s| !s.error), "{:?}", h.state().window.status);
}
