//! Smoke test of the real binary in an Xvfb window: it starts, its viewport shows the
//! default scene exactly as a headless render does, and the idle window uses no CPU.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.
// Xvfb, X11 sockets under /tmp and CPU ticks from /proc: Linux only.
#![cfg(target_os = "linux")]

#[path = "../common/mod.rs"]
mod common;
mod projector;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// CPU ticks (10 ms each) an idle window may use in 10 s.
const IDLE_TICKS: u64 = 2;

/// A child process ended when the test ends: SIGTERM first, so Xvfb removes its lock file
/// and socket (after SIGKILL they stay behind in /tmp), then SIGKILL if it lingers.
pub(crate) struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = Command::new("kill").arg(self.0.id().to_string()).status();
        for _ in 0..40 {
            if matches!(self.0.try_wait(), Ok(Some(_))) {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

pub(crate) fn cpu_ticks(pid: u32) -> u64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).expect("stat");
    // Fields after the command name: utime is the 14th and stime the 15th field overall.
    let rest = &stat[stat.rfind(')').expect("comm") + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    fields[11].parse::<u64>().unwrap() + fields[12].parse::<u64>().unwrap()
}

pub(crate) fn wait_for(mut ok: impl FnMut() -> bool, secs: u64, what: &str) {
    let start = Instant::now();
    while !ok() {
        assert!(start.elapsed() < Duration::from_secs(secs), "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// What the app writes to `SHADELAB_STATUS_FILE` after each frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AppStatus {
    /// `None` while the window has no room for a viewport (a first frame before its size).
    viewport: Option<[u32; 4]>,
    renders: u64,
    /// Frames painted so far.
    frames: u64,
    /// A specialised shader is still compiling (the app then asks for frames until it is in).
    compiling: bool,
}

pub(crate) fn status(path: &Path) -> Option<AppStatus> {
    let text = std::fs::read_to_string(path).ok()?;
    let (mut viewport, mut renders, mut frames, mut compiling) = (None, None, None, None);
    for line in text.lines() {
        let parts: Vec<&str> = line.split_whitespace().collect();
        match parts.as_slice() {
            ["viewport", x, y, w, h] => {
                viewport = Some(Some([x.parse().ok()?, y.parse().ok()?, w.parse().ok()?, h.parse().ok()?]))
            }
            ["viewport", "none"] => viewport = Some(None),
            ["renders", n] => renders = n.parse().ok(),
            ["frames", n] => frames = n.parse().ok(),
            ["compiling", c] => compiling = Some(*c == "1"),
            _ => {}
        }
    }
    Some(AppStatus { viewport: viewport?, renders: renders?, frames: frames?, compiling: compiling? })
}

/// Waits until no shader is compiling and no frame has been painted for 1 s: from then on
/// only input or an animation may paint (an idle test that starts earlier measures the
/// compile's last frames, which a loaded machine can delay by seconds).
pub(crate) fn wait_until_settled(path: &Path) -> AppStatus {
    let start = Instant::now();
    let mut last = status(path).expect("status file");
    let mut since = Instant::now();
    loop {
        assert!(start.elapsed() < Duration::from_secs(60), "the window never settled: {last:?}");
        std::thread::sleep(Duration::from_millis(50));
        let now = status(path).unwrap_or(last);
        if now.frames != last.frames || now.compiling {
            since = Instant::now();
        }
        last = now;
        if !last.compiling && since.elapsed() >= Duration::from_secs(1) {
            return last;
        }
    }
}

/// The tests of this file run one at a time: two would pick the same free display (neither
/// Xvfb holds its lock yet), and the idle test measures CPU time that another window steals.
pub(crate) static ONE_WINDOW: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// An Xvfb on a display no other X server holds (a killed one may have left its lock behind).
pub(crate) fn start_xvfb() -> (Killed, String) {
    let first = 50 + std::process::id() % 200;
    let n = (first..first + 200).find(|n| !Path::new(&format!("/tmp/.X{n}-lock")).exists()).unwrap();
    let display = format!(":{n}");
    let xvfb = Killed(
        Command::new("Xvfb")
            .args([display.as_str(), "-screen", "0", "1400x900x24", "-nolisten", "tcp"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("Xvfb (scripts/test installs it)"),
    );
    let socket = format!("/tmp/.X11-unix/X{n}");
    wait_for(|| Path::new(&socket).exists(), 10, "Xvfb");
    // The socket can exist a moment before the server accepts connections; a client started
    // then fails to open the display. Wait until one does.
    let accepts = || {
        Command::new("xdotool")
            .arg("getdisplaygeometry")
            .env("DISPLAY", &display)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    };
    wait_for(accepts, 10, "Xvfb to accept connections");
    (xvfb, display)
}

/// shadelab on the Xvfb `display` with a fresh profile in `tmp` (no settings from an earlier
/// run) and its status file at `status_file`.
pub(crate) fn in_window(display: &str, tmp: &Path, status_file: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_shadelab"));
    c.env("DISPLAY", display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_DATA_HOME", tmp.join("data"))
        .env("XDG_CONFIG_HOME", tmp.join("config"))
        .env("SHADELAB_STATUS_FILE", status_file);
    c
}

#[test]
fn real_window_starts_shows_the_default_scene_and_idles() {
    let _one = ONE_WINDOW.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path();
    let (_xvfb, display) = start_xvfb();
    let status_file = tmp.join("status.txt");
    let app_log = tmp.join("app.log");
    let log_file = std::fs::File::create(&app_log).unwrap();
    let started = Instant::now();
    let mut app = Killed(
        in_window(&display, tmp, &status_file).stdout(Stdio::null()).stderr(log_file).spawn().expect("shadelab"),
    );
    let app_alive = |app: &mut Killed| {
        if let Ok(Some(exit)) = app.0.try_wait() {
            let log = std::fs::read_to_string(&app_log).unwrap_or_default();
            panic!("shadelab exited ({exit}) before its first frame:\n{log}");
        }
    };
    wait_for(
        || {
            app_alive(&mut app);
            status(&status_file).is_some()
        },
        60,
        "the first frame",
    );
    let first_frame = started.elapsed();
    let xdotool = |args: &[&str]| {
        Command::new("xdotool")
            .args(args)
            .env("DISPLAY", &display)
            .output()
            .expect("xdotool (scripts/test installs it)")
    };
    // One more frame so the status file reports the viewport's first render.
    wait_for(
        || {
            xdotool(&["mousemove", "700", "450"]);
            xdotool(&["mousemove", "705", "455"]);
            status(&status_file).is_some_and(|s| s.renders >= 1 && s.viewport.is_some())
        },
        30,
        "the first viewport render",
    );
    let rect = status(&status_file).unwrap().viewport.unwrap();
    println!("startup to first frame: {:.0} ms; viewport {rect:?}", first_frame.as_secs_f64() * 1e3);

    let out = xdotool(&["search", "--name", "shadelab"]);
    let window = String::from_utf8_lossy(&out.stdout).lines().next().expect("window id").to_owned();
    std::thread::sleep(Duration::from_millis(500));
    assert_shows_the_default_scene(&display, &window, rect, tmp, ("window viewport", "smoke-viewport"));

    // Idle: no input, no animation, so no frames and (almost) no CPU.
    xdotool(&["mousemove", "1390", "890"]);
    check_idle(app.0.id(), &status_file);
}

/// Screenshots X `window` on `display`, crops `rect` (its viewport, in the window's pixels)
/// and asserts it shows the default scene as a headless render at that size does (at most
/// 1 code off); `what` is (the name in messages, the failure images' stem).
pub(crate) fn assert_shows_the_default_scene(
    display: &str,
    window: &str,
    rect: [u32; 4],
    tmp: &Path,
    what: (&str, &str),
) {
    let shot = tmp.join(format!("{}.png", what.1));
    let ok = Command::new("import")
        .args(["-window", window, shot.to_str().unwrap()])
        .env("DISPLAY", display)
        .status()
        .expect("import (imagemagick; scripts/test installs it)");
    assert!(ok.success());
    let screenshot = image::open(&shot).unwrap().to_rgba8();
    let [x, y, w, h] = rect;
    let shown = image::imageops::crop_imm(&screenshot, x, y, w, h).to_image();
    let rendered = shadelab::gpu::render_headless(&shadelab::Params::default(), w, h).unwrap();
    let stats = shadelab::compare::code_stats(&shown, &rendered, None).expect("comparable images");
    println!("{} {w}×{h} vs headless render: {stats}", what.0);
    if stats.max_diff > 1 {
        shadelab::compare::write_failure_images(&common::output_dir(), what.1, &shown, &rendered);
    }
    assert!(stats.max_diff <= 1, "{stats}");
}

/// Once settled, 10 s without input paint no frame and use (almost) no CPU.
pub(crate) fn check_idle(pid: u32, status_file: &Path) {
    let settled = wait_until_settled(status_file);
    let before = cpu_ticks(pid);
    std::thread::sleep(Duration::from_secs(10));
    let ticks = cpu_ticks(pid) - before;
    let after = status(status_file).unwrap();
    let painted = after.frames - settled.frames;
    println!("idle over 10 s: {painted} frames painted, {ticks} CPU ticks");
    assert_eq!(painted, 0, "the idle window painted {painted} frames in 10 s");
    // A tick is 10 ms; a loaded machine has been seen charging one to a sleeping process.
    assert!(ticks <= IDLE_TICKS, "the idle window used {ticks} CPU ticks in 10 s (at most {IDLE_TICKS})");
    assert!(after.renders >= 1);
}

/// `--shader-dir` in the real window: a broken lecture.wgsl is reported in the status file at
/// its line and column (the built-in shader keeps drawing), a fixed one saved over it (as an
/// editor does: write a temp file, rename) clears it, with no input to the window, and the
/// save's time to its first frame is in the status file.
#[test]
fn real_window_watches_the_shader_folder() {
    let _one = ONE_WINDOW.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path();
    let shaders = tmp.join("shaders");
    std::fs::create_dir(&shaders).unwrap();
    let lecture = shadelab::gpu::LECTURE_WGSL;
    let line = lecture.lines().position(|l| l.starts_with("fn lambert_diffuse")).unwrap() + 2;
    let broken = lecture.replacen("return max(dot(n, l), 0.0);", "return max(dot(n, lx), 0.0);", 1);
    std::fs::write(shaders.join("lecture.wgsl"), &broken).unwrap();
    let (_xvfb, display) = start_xvfb();
    let status_file = tmp.join("status.txt");
    let _app = Killed(
        in_window(&display, tmp, &status_file)
            .args(["--shader-dir", shaders.to_str().unwrap()])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("shadelab"),
    );
    let shader_line = || {
        let text = std::fs::read_to_string(&status_file).unwrap_or_default();
        text.lines().find(|l| l.starts_with("shader")).map(str::to_owned)
    };
    let error = format!("shader error lecture.wgsl:{line}:23");
    wait_for(|| shader_line().as_deref() == Some(error.as_str()), 60, "the broken shader's error");
    // The first load failed: the built-in shader draws.
    wait_for(|| status(&status_file).is_some_and(|s| s.renders >= 1), 60, "the built-in shader's render");
    // Idle first: the save alone must wake the window (nothing else paints a frame).
    wait_until_settled(&status_file);
    // Not the built-in text: the fix is compiled, not found unchanged.
    let fixed = format!("{lecture}\n// fixed\n");
    shadelab::files::write_bytes(&shaders.join("lecture.wgsl"), fixed.as_bytes()).unwrap();
    wait_for(|| shader_line().as_deref() == Some("shader ok"), 30, "the fixed shader");
    // The save is timed to its first frame and reported (a time, never a bound here).
    let value = |key: &str| {
        let text = std::fs::read_to_string(&status_file).unwrap_or_default();
        text.lines().find_map(|l| l.strip_prefix(key)?.strip_prefix(' ')?.parse::<f64>().ok())
    };
    wait_for(|| value("shader_reload_count").is_some_and(|n| n >= 1.0), 30, "the save's time in the status file");
    for key in ["shader_reload_ms_p50", "shader_reload_ms_p95"] {
        assert!(value(key).is_some_and(|ms| ms > 0.0 && ms.is_finite()), "{key}");
    }
}

/// `exercise start` in the real window: the stub is checked by the binary's own child
/// process, a save from outside (a rename) is checked again and its pass recorded in the
/// settings file, with the save's time to its verdict in the status file.
#[test]
fn real_window_grades_an_exercise() {
    let _one = ONE_WINDOW.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path();
    let work = tmp.join("exercises");
    let (_xvfb, display) = start_xvfb();
    let status_file = tmp.join("status.txt");
    let _app = Killed(
        in_window(&display, tmp, &status_file)
            .args(["exercise", "start", "rim_lighting", "--dir", work.to_str().unwrap()])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("shadelab"),
    );
    let file = work.join("rim_lighting.wgsl");
    wait_for(|| file.exists(), 60, "the stub");
    wait_for(|| status(&status_file).is_some_and(|s| s.frames >= 1), 60, "the window");
    let value = |key: &str| {
        let text = std::fs::read_to_string(&status_file).unwrap_or_default();
        text.lines().find_map(|l| l.strip_prefix(key)?.strip_prefix(' ')?.parse::<f64>().ok())
    };
    let solution =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/exercises/solutions/rim_lighting.wgsl"))
            .unwrap();
    shadelab::files::write_bytes(&file, solution.as_bytes()).unwrap();
    wait_for(|| value("exercise_verdict_count").is_some_and(|n| n >= 1.0), 90, "the save's verdict");
    assert!(value("exercise_verdict_ms_p50").is_some_and(|ms| ms > 0.0 && ms.is_finite()));
    let settings = tmp.join("data/shadelab/settings.ron");
    let passed = || std::fs::read_to_string(&settings).is_ok_and(|t| t.contains("\"rim_lighting\""));
    wait_for(passed, 60, "the pass in the settings file");
}

/// `bench --preset NAME --window` opens its own window under Xvfb, measures in it, and the
/// window shows the preset as a headless render does, through either present path.
#[test]
fn bench_preset_measures_in_its_own_window() {
    for present in ["software", "surface"] {
        bench_window(present);
    }
}

fn bench_window(present: &str) {
    let _one = ONE_WINDOW.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let (_xvfb, display) = start_xvfb();
    let mut bench = Killed(
        Command::new(env!("CARGO_BIN_EXE_shadelab"))
            .args(["bench", "--preset", "phong-8", "--window", "--present", present, "--seconds", "4"])
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap(),
    );
    let search = || {
        let out = Command::new("xdotool")
            .args(["search", "--name", "shadelab bench"])
            .env("DISPLAY", &display)
            .output()
            .expect("xdotool (scripts/test installs it)");
        String::from_utf8_lossy(&out.stdout).lines().next().map(str::to_owned)
    };
    // A bench that exits before its window shows says why, rather than the wait timing out.
    wait_for(
        || {
            if let Ok(Some(status)) = bench.0.try_wait() {
                let mut err = String::new();
                if let Some(mut pipe) = bench.0.stderr.take() {
                    let _ = std::io::Read::read_to_string(&mut pipe, &mut err);
                }
                panic!("bench --window --present {present} exited ({status}) before its window showed: {err}");
            }
            search().is_some()
        },
        60,
        "the bench window",
    );
    // Past the warm-up's first frames (the texture upload, the specialised pipeline); the
    // measurement goes on for 4 s after the 2 s warm-up.
    std::thread::sleep(Duration::from_millis(2500));
    let tmp = tempfile::tempdir().unwrap();
    let shot = tmp.path().join("bench.png");
    let window = search().expect("the bench window");
    let ok = Command::new("import")
        .args(["-window", &window, shot.to_str().unwrap()])
        .env("DISPLAY", &display)
        .status()
        .expect("import (imagemagick; scripts/test installs it)");
    assert!(ok.success() && matches!(bench.0.try_wait(), Ok(None)), "the screenshot is of the running bench");
    let shown = image::open(&shot).unwrap().to_rgba8();
    let params = shadelab::presets::load("phong-8").unwrap();
    let rendered = shadelab::gpu::render_headless(&params, 800, 600).unwrap();
    let stats = shadelab::compare::code_stats(&shown, &rendered, None).expect("an 800x600 window");
    println!("bench window ({present}) vs headless render: {stats}");
    if stats.max_diff > 1 {
        let name = format!("smoke-bench-{present}");
        shadelab::compare::write_failure_images(&common::output_dir(), &name, &shown, &rendered);
    }
    assert!(stats.max_diff <= 1, "{present}: {stats}");
    // 2 s of warm-up and 4 s measured; a loaded machine's shader compile may add many more.
    wait_for(|| matches!(bench.0.try_wait(), Ok(Some(_))), 120, "bench --window to finish");
    // The pipes hold its few lines: it never blocked writing them.
    let read = |pipe: Option<Box<dyn std::io::Read>>| {
        let mut text = String::new();
        pipe.unwrap().read_to_string(&mut text).unwrap();
        text
    };
    use std::io::Read;
    let text = read(bench.0.stdout.take().map(|p| Box::new(p) as Box<dyn std::io::Read>));
    let e = read(bench.0.stderr.take().map(|p| Box::new(p) as Box<dyn std::io::Read>));
    assert!(bench.0.wait().unwrap().success(), "{e}");
    assert!(text.starts_with("preset phong-8 800x600 window wait: ") && text.ends_with(" %\n"), "{text}");
    assert!(e.contains(&format!("present: {present}")), "{e}");
}
