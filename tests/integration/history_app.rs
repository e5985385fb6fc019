//! Undo and redo in the window through egui_kittest, for each kind of change of the scene: a
//! slider drag (one entry), an orbit drag and a wheel zoom, the toggle keys and a checkbox, a
//! preset, a params file, compare-mode view edits, a lecture step; the capacity, redo and a
//! new change clearing it, the buttons, and a focused text field keeping its own Ctrl+Z.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::app::harness;
use crate::lecture_app::lecture_harness;

use egui::accesskit::Role;
use egui::{Key, Modifiers};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use shadelab::app::ShadelabApp;
use shadelab::app::multiview::WindowLayout;
use shadelab::lecture;
use shadelab::presets::Preset;
use shadelab::scene::{AttenuationMode, Encode, SpecularModel};
use shadelab::{Params, presets};

type H = Harness<'static, ShadelabApp>;

fn undo(h: &mut H) {
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
}

fn redo_shift_z(h: &mut H) {
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run();
}

fn redo_y(h: &mut H) {
    h.key_press_modifiers(Modifiers::COMMAND, Key::Y);
    h.run();
}

fn disabled(h: &H, label: &str) -> bool {
    h.get_by_label(label).accesskit_node().is_disabled()
}

fn status(h: &H) -> String {
    h.state().window.status.as_ref().map(|s| s.text.clone()).unwrap_or_default()
}

/// A real pointer drag from `from` by `steps` moves of `step` each, a frame per move.
fn drag(h: &mut H, from: egui::Pos2, step: egui::Vec2, steps: usize) {
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    for k in 1..=steps {
        h.hover_at(from + step * k as f32);
        h.run();
    }
    h.drop_at(from + step * steps as f32);
    h.run();
}

#[test]
fn a_slider_drag_is_one_entry() {
    let mut h = harness(Params::default());
    let before = h.state().params.clone();
    let rect = h.get_by_role_and_label(Role::Slider, "Ambient").rect();
    let start = egui::pos2(rect.left() + rect.width() * 0.2, rect.center().y);
    drag(&mut h, start, egui::vec2(rect.width() * 0.1, 0.0), 6);
    let dragged = h.state().params.ambient;
    assert!((dragged - before.ambient).abs() > 0.1, "the drag moved Ambient {} to {dragged}", before.ambient);
    assert_eq!(h.state().history.undo_len(), 1, "a drag over 8 frames is one entry");
    undo(&mut h);
    assert_eq!(h.state().params, before, "undo goes back to before the drag, not one frame of it");
    assert!(status(&h).starts_with("undid ambient "), "{}", status(&h));
    assert_eq!(h.state().history.undo_len(), 0, "undoing made no entry of its own");
    redo_y(&mut h);
    assert_eq!(h.state().params.ambient, dragged, "redo brings the drag's end back");
}

#[test]
fn an_orbit_drag_and_a_wheel_zoom_are_one_entry_each() {
    let mut h = harness(Params::default());
    let before = h.state().params.camera.clone();
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    let c = egui::pos2((x + w / 2) as f32, (y + hh / 2) as f32);
    drag(&mut h, c, egui::vec2(10.0, 4.0), 5);
    let orbited = h.state().params.camera.clone();
    assert!(orbited.yaw != before.yaw, "{orbited:?}");
    // Four notches a frame apart (kittest's frame is 0.25 s: within the wheel's second).
    h.hover_at(c);
    h.run();
    for _ in 0..4 {
        h.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: egui::vec2(0.0, -60.0),
            modifiers: Default::default(),
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Wheel,
        });
        h.step();
    }
    h.run();
    assert!(h.state().params.camera.distance > orbited.distance);
    assert_eq!(
        h.state().history.undo_len(),
        2,
        "an orbit and a zoom of four notches: {:?}",
        h.state().history.descriptions()
    );
    undo(&mut h);
    assert_eq!(h.state().params.camera, orbited, "the zoom undone as a whole");
    undo(&mut h);
    assert_eq!(h.state().params.camera, before);
}

#[test]
fn toggle_keys_and_a_checkbox_are_entries() {
    let mut h = harness(presets::load("phong-8").unwrap());
    let start = h.state().params.clone();
    let mut states = vec![start.clone()];
    for key in [Key::B, Key::Space, Key::L] {
        h.key_press(key);
        h.run();
        states.push(h.state().params.clone());
    }
    h.get_by_label("Cel on").click();
    h.run();
    assert!(h.state().params.cel.enabled);
    assert_eq!(h.state().params.specular.model, SpecularModel::BlinnPhong);
    assert_eq!(h.state().params.output.encode, Encode::Pow);
    assert_eq!(h.state().params.attenuation.mode, AttenuationMode::Linear);
    assert_eq!(h.state().history.undo_len(), 4);
    for want in states.iter().rev() {
        undo(&mut h);
        assert_eq!(&h.state().params, want);
    }
    assert_eq!(h.state().params, start);
    for want in &states[1..] {
        redo_y(&mut h);
        assert_eq!(&h.state().params, want);
    }
    redo_shift_z(&mut h);
    assert!(h.state().params.cel.enabled, "the checkbox redone");
}

#[test]
fn a_preset_load_is_one_entry() {
    let mut h = harness(Params::default());
    h.get_by_label("cel-3").click_accesskit();
    h.run();
    assert_eq!(h.state().params, presets::load("cel-3").unwrap());
    assert_eq!(h.state().history.undo_len(), 1);
    assert!(h.state().history.undo_text().unwrap().contains("cel-3"));
    undo(&mut h);
    assert_eq!(h.state().params, Params::default());
    assert_eq!(h.state().preset.as_deref(), Some("default"));
    redo_shift_z(&mut h);
    assert_eq!(h.state().params, presets::load("cel-3").unwrap());
    assert_eq!(h.state().preset.as_deref(), Some("cel-3"));
}

#[test]
fn a_params_file_and_a_texture_load_are_one_entry_each() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("rim.ron");
    let rim = presets::load("rim").unwrap();
    std::fs::write(&path, rim.to_ron()).unwrap();
    let mut h = harness(Params::default());
    h.state_mut().load_params_file(&path);
    h.run();
    assert_eq!(h.state().params, rim);
    // A texture load on top: its own entry.
    let png = tmp.path().join("checker.png");
    image::RgbaImage::from_fn(4, 4, |x, y| image::Rgba([255 * ((x + y) % 2) as u8, 0, 0, 255])).save(&png).unwrap();
    h.state_mut().load_texture_file(&png);
    h.run();
    assert!(h.state().params.texture.source.is_some());
    assert!(
        h.state().history.undo_text().unwrap().starts_with("texture.source"),
        "{:?}",
        h.state().history.undo_text()
    );
    undo(&mut h);
    assert_eq!(h.state().params, rim);
    undo(&mut h);
    assert_eq!(h.state().params, Params::default());
    assert_eq!(h.state().preset.as_deref(), Some("default"));
}

#[test]
fn view_edits_in_compare_mode_are_entries() {
    let mut h = harness(Params::default());
    h.get_by_label("Compare").click_accesskit();
    h.run();
    h.get_by_label("add B").click_accesskit();
    h.run();
    assert_eq!(h.state().view_count(), 2);
    h.get_by_label("split").click_accesskit();
    h.run();
    assert_eq!(h.state().compare.layout, WindowLayout::Split);
    // A per-view edit: B selected, its exponent moved.
    h.get_all_by_label("B").next().expect("a B selector").click_accesskit();
    h.run();
    crate::app::slider(&mut h, "Blinn-Phong exponent", 64.0);
    assert_eq!(h.state().view(1).specular.blinn_exponent, 64.0);
    assert!(h.state().history.undo_text().unwrap().starts_with("B: specular.blinn_exponent 32 to 64"));
    assert_eq!(h.state().history.undo_len(), 4);
    undo(&mut h);
    assert_eq!(h.state().view(1).specular.blinn_exponent, 32.0);
    undo(&mut h);
    assert_eq!(h.state().compare.selected, 0, "the selection is undone");
    undo(&mut h);
    assert_ne!(h.state().compare.layout, WindowLayout::Split);
    undo(&mut h);
    assert_eq!(h.state().view_count(), 1, "adding B undone");
    assert_eq!(h.state().params, Params::default());
}

fn step_scene(number: usize) -> Vec<Params> {
    match lecture::load_any("advanced-lighting").unwrap().scene(number).unwrap() {
        Preset::Single(p) => vec![*p],
        Preset::Compare(c) => {
            let camera = c.views[0].camera.clone();
            c.views.into_iter().map(|v| Params { camera: camera.clone(), ..v }).collect()
        }
    }
}

#[test]
fn a_lecture_step_is_one_entry_and_undo_goes_back_to_the_step_and_its_scene() {
    let mut h = lecture_harness(lecture::load_any("advanced-lighting").unwrap(), 0);
    let step = |h: &H| h.state().lecture.as_ref().unwrap().step + 1;
    // Opening the lecture (after the harness's first frame) is itself an entry.
    let opened = h.state().history.undo_len();
    // Free play on step 1, then the next step (eased in over several frames).
    h.key_press(Key::B);
    h.run();
    let played = h.state().all_views();
    h.key_press(Key::PageDown);
    h.run();
    assert_eq!(step(&h), 2);
    assert_eq!(h.state().all_views(), step_scene(2));
    assert_eq!(
        h.state().history.undo_len(),
        opened + 2,
        "B, and the step (not its eased frames): {:?}",
        h.state().history.descriptions()
    );
    undo(&mut h);
    assert_eq!(step(&h), 1, "{}", status(&h));
    assert_eq!(h.state().all_views(), played, "step 1 as it was left, free play too");
    assert!(h.state().lecture.as_ref().unwrap().free_play);
    undo(&mut h);
    assert_eq!(h.state().all_views(), step_scene(1));
    assert!(!h.state().lecture.as_ref().unwrap().free_play, "back at the step's own scene");
    redo_y(&mut h);
    redo_y(&mut h);
    assert_eq!((step(&h), h.state().all_views()), (2, step_scene(2)));
    // Undo in the middle of a step's easing goes back to the step before, exactly.
    let steps = lecture::load_any("advanced-lighting").unwrap().steps.len();
    let eased = (3..=steps)
        .find(|&n| step_scene(n).len() == 1 && step_scene(n) != step_scene(2))
        .expect("a single-view step with another scene eases in");
    h.state_mut().go_to_step(eased - 1);
    h.step();
    assert!(h.state().lecture.as_ref().unwrap().easing.is_some(), "still easing");
    undo(&mut h);
    assert_eq!((step(&h), h.state().all_views()), (2, step_scene(2)));
}

#[test]
fn two_hundred_and_fifty_changes_keep_at_least_two_hundred() {
    let mut h = harness(Params::default());
    for k in 1..=250 {
        h.state_mut().params.ambient = f64::from(k) / 1000.0;
        h.step();
    }
    assert!(h.state().history.undo_len() >= 200, "{}", h.state().history.undo_len());
    for k in (50..250).rev() {
        h.state_mut().undo();
        assert_eq!(h.state().params.ambient, f64::from(k) / 1000.0);
    }
    h.run();
    // A new change clears what could be redone.
    assert!(h.state().history.redo_len() >= 200);
    h.key_press(Key::B);
    h.run();
    assert_eq!(h.state().history.redo_len(), 0);
    redo_y(&mut h);
    assert_eq!(h.state().params.specular.model, SpecularModel::Phong, "redo after a new change did nothing");
    assert_eq!(status(&h), "nothing to redo");
}

#[test]
fn the_buttons_undo_and_redo_and_are_disabled_when_empty() {
    let mut h = harness(Params::default());
    assert!(disabled(&h, "Undo"), "nothing to undo yet");
    assert!(disabled(&h, "Redo"));
    crate::app::slider(&mut h, "Phong exponent", 2.0);
    assert!(!disabled(&h, "Undo"));
    assert_eq!(h.state().history.undo_text().unwrap(), "specular.phong_exponent 8 to 2");
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().params.specular.phong_exponent, 8.0);
    assert_eq!(status(&h), "undid specular.phong_exponent 8 to 2");
    assert!(disabled(&h, "Undo"));
    h.get_by_label("Redo").click();
    h.run();
    assert_eq!(h.state().params.specular.phong_exponent, 2.0);
    assert!(disabled(&h, "Redo"));
}

#[test]
fn ctrl_z_in_a_focused_text_field_leaves_the_scene_alone() {
    let mut h = harness(Params::default());
    h.key_press(Key::B);
    h.run();
    let toggled = h.state().params.clone();
    h.get_all_by_role(Role::TextInput).next().expect("a text field").focus();
    h.run();
    undo(&mut h);
    assert_eq!(h.state().params, toggled, "Ctrl+Z in a text field undid the scene");
    assert_eq!(h.state().history.undo_len(), 1);
}
