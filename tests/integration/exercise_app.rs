//! The window's exercise mode as a student meets it: the real app through egui_kittest, the
//! student's file written as an outside editor would or saved in the in-app editor, the
//! checks run by the shadelab binary in a child process.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::path::{Path, PathBuf};
use std::time::Duration;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::Params;
use shadelab::app::ShadelabApp;
use shadelab::exercise::Catalogue;

use super::app::harness;

const SOLUTIONS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/exercises/solutions");

/// The app in exercise mode on `name`, its stub written into a temporary folder; passes are
/// recorded under the returned folder's data home.
fn open(name: &str) -> (Harness<'static, ShadelabApp>, tempfile::TempDir, Option<PathBuf>) {
    let dir = tempfile::tempdir().unwrap();
    let exercise = Catalogue::builtin().unwrap().get(name).unwrap().clone();
    let file = match &exercise.kind {
        shadelab::exercise::Kind::Code(code) => {
            let path = dir.path().join(format!("{name}.wgsl"));
            write(&path, &shadelab::exercise::stub(&exercise, code));
            Some(path)
        }
        shadelab::exercise::Kind::Measure(_) => None,
    };
    let mut h = harness(Params::default());
    h.state_mut().exercises.program = Some(env!("CARGO_BIN_EXE_shadelab").into());
    h.state_mut().exercises.child_data_home = Some(dir.path().join("data"));
    h.state_mut().open_exercise(exercise, file.clone());
    (h, dir, file)
}

fn write(path: &Path, text: &str) {
    shadelab::files::write_bytes(path, text.as_bytes()).unwrap();
}

/// Paints frames until `checks` checks have finished and nothing is in flight (the child's
/// verdict comes on its own time: bounded by a frame count under load, not asserted).
fn wait_for_checks(h: &mut Harness<'static, ShadelabApp>, checks: u64) {
    for _ in 0..1200 {
        let s = h.state().exercises.open.as_ref().unwrap();
        if s.checks_done >= checks && !s.busy() && !s_running(h) {
            h.step();
            h.render().unwrap();
            return;
        }
        h.step();
        h.render().unwrap();
        std::thread::sleep(Duration::from_millis(25));
    }
    panic!("check {checks} never finished");
}

fn s_running(h: &Harness<'static, ShadelabApp>) -> bool {
    h.state().exercises.open.as_ref().is_some_and(|s| s.live_pending())
}

fn grade(h: &Harness<'static, ShadelabApp>) -> shadelab::exercise::Grade {
    h.state().exercises.open.as_ref().unwrap().grade.clone().expect("a verdict")
}

#[test]
fn a_code_exercise_from_the_stub_through_a_mistake_and_an_error_to_a_pass() {
    let (mut h, dir, file) = open("phong_specular");
    let file = file.unwrap();
    // The stub: every check fails, and the verdict panel says so.
    wait_for_checks(&mut h, 1);
    let g = grade(&h);
    assert!(!g.passed && g.checks.iter().all(|c| !c.passed), "the stub fails: {g:?}");
    h.get_by_label_contains("not yet: 3 of 3 checks failed");
    h.get_by_label_contains("largest error");
    assert_eq!(h.state().exercises.open.as_ref().unwrap().live, Some(1), "the stub is fast: drawn live");

    // Hints: one at a time.
    assert!(h.query_by_label_contains("1. ").is_none());
    h.get_by_label("show hint 1 of 3").click();
    h.run();
    assert_eq!(h.state().exercises.open.as_ref().unwrap().hints_shown, 1);
    h.get_by_label("show hint 2 of 3").click();
    h.run();
    h.get_by_label("show hint 3 of 3");

    // A catalogued mistake, saved as an outside editor would: its diagnosis is shown.
    let solution = std::fs::read_to_string(Path::new(SOLUTIONS).join("phong_specular.wgsl")).unwrap();
    let mistake = solution.replace("reflect(-l, n)", "reflect(l, n)");
    assert_ne!(mistake, solution);
    write(&file, &mistake);
    wait_for_checks(&mut h, 2);
    let g = grade(&h);
    assert!(!g.passed);
    let d = g.diagnosis.clone().expect("a diagnosis");
    assert_eq!(d.mistake, "reflect(l, n) for reflect(-l, n)");
    h.get_by_label_contains("Likely mistake: reflect(l, n) for reflect(-l, n)");
    // The save was timed to its verdict (the status file's exercise_verdict_ms; no bound).
    assert!(h.state().exercises.verdicts_timed >= 1);
    assert!(h.state().exercises.verdict_ms.percentile(0.5).is_some_and(|ms| ms > 0.0));
    let live = h.state().exercises.open.as_ref().unwrap().live;
    // The failing pixels: the check's scene in the viewport, its mask over it.
    h.get_by_label("show failing pixels").click();
    h.run();
    assert!(h.state().exercises.open.as_ref().unwrap().show_mask);

    // A compile error, saved in the in-app editor: FILE:LINE:COL in the banner, the last
    // good shader kept live, the verdict before it kept.
    let broken = mistake.replace("let r = reflect(l, n);", "let r = reflect(l, n)");
    // naga places a missing `;` at the next token: the `return` on the line after.
    let line = broken.lines().position(|l| l.trim_start().starts_with("return")).unwrap() + 1;
    h.state_mut().exercises.open.as_mut().unwrap().editor.text = broken;
    h.state_mut().save_exercise_file();
    wait_for_checks(&mut h, 3);
    let s = h.state().exercises.open.as_ref().unwrap();
    let at = s.problem.as_ref().and_then(|p| p.at.clone()).expect("a placed error");
    assert_eq!((at.file.as_str(), at.line), ("phong_specular.wgsl", line as u32));
    assert_eq!(s.live, live, "the last good shader keeps drawing");
    assert_eq!(s.grade.as_ref().map(|g| g.diagnosis.is_some()), Some(true), "the last verdict stays");
    h.get_by_label_contains(&format!("showing the last good version — error at phong_specular.wgsl:{line}:"));

    // The solution: passed, progress recorded (the app's and the settings file the check's
    // process wrote).
    write(&file, &solution);
    wait_for_checks(&mut h, 4);
    assert!(grade(&h).passed, "{}", shadelab::exercise::text(&grade(&h)));
    h.get_by_label_contains("passed: all 3 checks");
    assert!(h.state().exercises.open.as_ref().unwrap().problem.is_none());
    assert!(h.state().exercises.progress.when("phong_specular").is_some());
    let settings = shadelab::app::settings::load_from(&dir.path().join("data/shadelab/settings.ron")).unwrap().unwrap();
    assert!(settings.exercises.when("phong_specular").is_some(), "the pass is in the settings file");
    h.get_by_label_contains("passed 20");
}

#[test]
fn a_measurement_exercise_is_checked_from_the_controls() {
    let (mut h, _dir, file) = open("blinn_exponent");
    assert!(file.is_none());
    // Checked once the controls are still: Blinn-Phong 1 is far too wide a highlight.
    h.state_mut().params.specular.blinn_exponent = 1.0;
    wait_for_checks(&mut h, 1);
    assert!(!grade(&h).passed);
    h.get_by_label_contains("not yet");
    // The lecture's rule: 2 to 4 times Phong's exponent, 8 here.
    h.state_mut().params.specular.blinn_exponent = 24.0;
    h.get_by_label("Check").click();
    h.step();
    wait_for_checks(&mut h, 2);
    assert!(grade(&h).passed, "{}", shadelab::exercise::text(&grade(&h)));
    assert!(h.state().exercises.progress.when("blinn_exponent").is_some());
}

/// A student's shader that never finishes: the check is stopped at its budget, the shader is
/// not drawn live (the last good one keeps drawing, the reason in the banner; the window's
/// frames never waited on it: they are stepped throughout); the next fast save is drawn again.
#[test]
fn a_shader_that_does_not_finish_is_not_drawn_live() {
    let (mut h, _dir, file) = open("rim_lighting");
    let file = file.unwrap();
    wait_for_checks(&mut h, 1);
    assert_eq!(h.state().exercises.open.as_ref().unwrap().live, Some(1), "the stub is drawn live");
    // A short budget only for the endless shader: a loaded machine must not stop the others.
    h.state_mut().exercises.check_timeout_s = Some(2.0);
    // lavapipe ends any loop after 65535 iterations, so each iteration is made long.
    let body = "        acc = fract(sin(acc * 12.9898 + f32(i)) * 43758.5453);\n".repeat(32);
    let endless = format!(
        "fn rim_lighting(n: vec3f, v: vec3f, rim_color: vec3f, rim_power: f32) -> vec3f {{\n    var acc = dot(n, v);\n    for (var i = 0u; i < 4000000000u; i++) {{\n{body}    }}\n    return rim_color * acc;\n}}\n"
    );
    write(&file, &endless);
    wait_for_checks(&mut h, 2);
    let s = h.state().exercises.open.as_ref().unwrap();
    assert_eq!(s.live, Some(1), "the slow shader is not drawn live");
    let reason = s.not_live.clone().expect("a reason");
    assert!(reason.contains("did not finish in 2 s"), "{reason}");
    let g = grade(&h);
    assert_eq!(g.diagnosis.map(|d| d.mistake), Some("did not finish in 2 s".into()));
    // In the banner (why it is not drawn) and in the verdict.
    assert!(h.query_all_by_label_contains("did not finish in 2 s").count() >= 2);
    // The next save, a fast one, is drawn live again.
    h.state_mut().exercises.check_timeout_s = None;
    write(&file, &std::fs::read_to_string(Path::new(SOLUTIONS).join("rim_lighting.wgsl")).unwrap());
    wait_for_checks(&mut h, 3);
    let s = h.state().exercises.open.as_ref().unwrap();
    assert_eq!(s.live, Some(3));
    assert!(s.not_live.is_none());
}
