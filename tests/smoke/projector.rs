//! The projector window in the real binary under Xvfb with a window manager (openbox): two
//! windows, the projector's viewport shows exactly what a headless render does at its size,
//! the clicker's keys act in either window and move both, and the two idle together.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use super::{Killed, ONE_WINDOW, assert_shows_the_default_scene, check_idle, in_window, start_xvfb, status, wait_for};

/// The status file's `projector W H` (`None`: `projector none` or not written yet).
fn projector_size(path: &Path) -> Option<[u32; 2]> {
    let text = std::fs::read_to_string(path).ok()?;
    let line = text.lines().find(|l| l.starts_with("projector "))?;
    let v: Vec<u32> = line.split_whitespace().skip(1).filter_map(|t| t.parse().ok()).collect();
    (v.len() == 2).then(|| [v[0], v[1]])
}

fn lecture_step(path: &Path) -> Option<String> {
    let text = std::fs::read_to_string(path).ok()?;
    text.lines().find_map(|l| l.strip_prefix("lecture_step ").map(str::to_owned))
}

/// A window manager on `display`, so that a window can be activated (keys go to it).
fn start_window_manager(display: &str) -> Killed {
    Killed(
        Command::new("openbox")
            .env("DISPLAY", display)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("openbox (scripts/test installs it)"),
    )
}

fn xdotool(display: &str, args: &[&str]) -> String {
    let out = Command::new("xdotool").args(args).env("DISPLAY", display).output().expect("xdotool");
    String::from_utf8_lossy(&out.stdout).trim().to_owned()
}

/// The X window whose title is exactly `title`.
fn window_named(display: &str, title: &str) -> Option<String> {
    // xdotool's pattern does not match the dash (UTF-8): every shadelab window, then the exact title.
    let ids = xdotool(display, &["search", "--name", "shadelab"]);
    ids.lines().find(|id| xdotool(display, &["getwindowname", id]) == title).map(str::to_owned)
}

/// shadelab with `args` on its own Xvfb with openbox, a fresh profile and its status file;
/// dropped in this order: the app, the window manager, the X server, the folder.
struct Running {
    app: Killed,
    _wm: Killed,
    _xvfb: Killed,
    display: String,
    status_file: PathBuf,
    dir: tempfile::TempDir,
}

fn start(args: &[&str]) -> Running {
    let dir = tempfile::tempdir().unwrap();
    let (xvfb, display) = start_xvfb();
    let wm = start_window_manager(&display);
    let status_file = dir.path().join("status.txt");
    // Its stderr in a file, for the failure message when a window never shows.
    let stderr = std::fs::File::create(dir.path().join("stderr.txt")).expect("stderr file");
    let app = Killed(
        in_window(&display, dir.path(), &status_file)
            .args(args)
            .stdout(Stdio::null())
            .stderr(stderr)
            .spawn()
            .expect("shadelab"),
    );
    Running { app, _wm: wm, _xvfb: xvfb, display, status_file, dir }
}

#[test]
fn real_projector_window_shows_the_headless_render_and_idles() {
    let _one = ONE_WINDOW.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let run = start(&["--projector"]);
    let (display, status_file) = (run.display.as_str(), run.status_file.as_path());
    let nudge = || {
        xdotool(display, &["mousemove", "700", "450"]);
        xdotool(display, &["mousemove", "705", "455"]);
    };
    let shown = || projector_size(status_file).is_some() && window_named(display, "shadelab — projector").is_some();
    let start = std::time::Instant::now();
    while !shown() {
        nudge();
        if start.elapsed() > Duration::from_secs(60) {
            // What the app said and last wrote, and whether it still runs: a window that never
            // shows is a failure to read, not to guess at.
            let err = std::fs::read_to_string(run.dir.path().join("stderr.txt")).unwrap_or_default();
            let last = std::fs::read_to_string(status_file).unwrap_or_default();
            let windows = xdotool(display, &["search", "--name", "shadelab"]);
            panic!(
                "timed out waiting for the projector window; X windows {windows:?}; status file:\n{last}\nstderr:\n{err}"
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let [w, h] = projector_size(status_file).unwrap();
    let window = window_named(display, "shadelab — projector").unwrap();
    // Both windows are there, each its own X window.
    assert!(window_named(display, "shadelab — Advanced Lighting playground").is_some());
    // On top (the console covers part of it where the window manager placed them), then
    // settled: the activation's own frames are drawn.
    xdotool(display, &["windowactivate", "--sync", &window]);
    std::thread::sleep(Duration::from_millis(500));
    super::wait_until_settled(status_file);
    // No big plot without a lecture: the viewport is the whole window.
    assert_shows_the_default_scene(
        display,
        &window,
        [0, 0, w, h],
        run.dir.path(),
        ("projector window", "smoke-projector"),
    );
    // Nothing drawn in either window while nothing changes.
    xdotool(display, &["mousemove", "1390", "890"]);
    check_idle(run.app.0.id(), status_file);
}

#[test]
fn real_projector_window_takes_the_clickers_keys_as_the_console_does() {
    let _one = ONE_WINDOW.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let run = start(&["lecture", "--projector"]);
    let (display, status_file) = (run.display.as_str(), run.status_file.as_path());
    wait_for(|| projector_size(status_file).is_some(), 60, "the projector window");
    wait_for(|| window_named(display, "shadelab — projector").is_some(), 30, "the projector's X window");
    let projector = window_named(display, "shadelab — projector").unwrap();
    let console = window_named(display, "shadelab — Advanced Lighting playground").unwrap();
    assert_eq!(lecture_step(status_file).as_deref(), Some("1/21"));
    // PageDown (a clicker's forward button) in the projector, then in the console.
    for (window, want) in [(&projector, "2/21"), (&console, "3/21"), (&projector, "4/21")] {
        xdotool(display, &["windowactivate", "--sync", window]);
        std::thread::sleep(Duration::from_millis(300));
        xdotool(display, &["key", "Next"]);
        wait_for(|| lecture_step(status_file).as_deref() == Some(want), 20, want);
    }
    // B in the projector toggles the model: the one state re-renders.
    let renders = status(status_file).unwrap().renders;
    xdotool(display, &["windowactivate", "--sync", &projector]);
    xdotool(display, &["key", "b"]);
    wait_for(|| status(status_file).is_some_and(|s| s.renders > renders), 20, "B's re-render");
    // F11 in the projector: full screen (Xvfb's whole 1400×900 screen); Esc: its window again.
    let windowed = projector_size(status_file).unwrap();
    xdotool(display, &["key", "F11"]);
    // The step's plot takes a third of the width beside the views: the height tells.
    wait_for(|| projector_size(status_file).is_some_and(|[_, h]| h == 900), 20, "the projector full screen");
    xdotool(display, &["key", "Escape"]);
    wait_for(|| projector_size(status_file) == Some(windowed), 20, "the projector windowed again");
    // Closed by the window manager (openbox's Alt+F4): one window again, the app still there.
    xdotool(display, &["key", "alt+F4"]);
    let status_line = || std::fs::read_to_string(status_file).unwrap_or_default();
    wait_for(|| status_line().lines().any(|l| l == "projector none"), 20, "the projector closed");
    wait_for(|| window_named(display, "shadelab — projector").is_none(), 20, "its X window gone");
    assert!(window_named(display, "shadelab — Advanced Lighting playground").is_some());
}
