//! The bench's Pareto gate for real, on the GPU: a default made slow by a planted shader is
//! reported off the front (the judging itself is tested with synthetic timings in
//! `src/bench/pareto.rs`).
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::common;

use shadelab::bench::{self, Config, Renderers, Verdict};
use shadelab::gpu::{Renderer, render_shader_source};

/// Size of the sweep's images: small enough for a debug build's f64 reference.
const SIZE: (u32, u32) = (320, 240);

/// Iterations of the planted busy loop per fragment: 5.7–6.0× the honest default's time at
/// 320×240 on llvmpipe with the mesh default (measured on the loaded 2-core machine; 4.6× with
/// the analytic sphere's, the default). The analytic sphere at MSAA 4 costs
/// about 1.7× the honest default (`bench`: 46.3 vs 27.2 ms), so it beats the slow default by
/// about 2.7×, far beyond the 38–39 % margins measured under load.
const BUSY_ITERATIONS: u32 = 400;

/// The scene shaders with a busy loop in the fragment colour that the mesh's `fs_main` and
/// the analytic sphere's `fs_sphere` share (`fragment_color`), changing no pixel.
fn slow_shader() -> String {
    let mut planted = render_shader_source();
    let line = "let base = material_base(uv);";
    assert!(planted.contains(line), "the planted line '{line}' is gone from the shaders");
    planted = planted.replacen(line, "let base = material_base(uv) + busy(uv);", 1);
    planted
        + &format!(
            "
// Planted by tests/integration/bench.rs: x stays in [0, 1), so this adds 0, but the compiler cannot know.
fn busy(p: vec2f) -> vec3f {{
    var x = fract(p.x * 0.001 + p.y * 0.0007);
    for (var i = 0u; i < {BUSY_ITERATIONS}u; i++) {{
        x = fract(x * 1.37 + 0.11);
    }}
    return vec3f(select(0.0, 1.0, x > 2.0));
}}
"
        )
}

/// The quick sweep with `sphere-default` drawn by the slow shader.
struct Planted {
    honest: Renderer,
    slow: Renderer,
}

impl Renderers for Planted {
    fn for_config(&mut self, config: &Config) -> &mut Renderer {
        if config.name == "sphere-default" { &mut self.slow } else { &mut self.honest }
    }
}

#[test]
fn a_planted_slow_default_is_reported_off_the_front() {
    let ctx = common::gpu();
    let slow = Renderer::with_shader_source(&ctx.device, &ctx.queue, &slow_shader()).unwrap();
    let mut planted = Planted { honest: common::renderer(ctx), slow };
    let (w, h) = SIZE;
    // The quick sweep's sphere group: what `bench --quick` judges the default sphere against.
    let mut configs: Vec<Config> = bench::configs(true).unwrap().into_iter().filter(|c| c.group == "sphere").collect();
    // The honest default, interleaved with the rest, measures what the plant costs (its
    // error equals the default's, so neither can push the other off the front).
    let twin = configs.iter().find(|c| c.is_default).unwrap().clone();
    configs.push(Config { name: "sphere-honest-default".into(), is_default: false, ..twin });
    let sweep = bench::sweep_configs(&mut planted, configs, w, h, 3, 4).unwrap();
    let ms = |name: &str| sweep.rows.iter().find(|r| r.config.name == name).unwrap().frame_ms;
    eprintln!("{}\nplanted ÷ honest default: {:.2}", sweep.table(), ms("sphere-default") / ms("sphere-honest-default"));
    let default = |rows: &[bench::Row]| rows.iter().find(|r| r.config.name == "sphere-default").unwrap().clone();
    let msaa = sweep.rows.iter().find(|r| r.config.name == "sphere-analytic-msaa4").unwrap();
    // The plant changes time only: the default's error is the honest one, which MSAA 4 beats.
    assert!(msaa.mean_code_err < default(&sweep.rows).mean_code_err - bench::ERROR_EPSILON);
    match sweep.verdict() {
        Verdict::Fail(f) => {
            assert!(f.contains(&"sphere-default is off the Pareto front".to_owned()), "{f:?}");
            assert!(!default(&sweep.rows).pareto);
        }
        // A machine this busy can judge nothing, and says so: the plant is never passed.
        // At the widest margin a pass may rest on, it is off the front.
        Verdict::TooNoisy { spread, .. } => {
            let mut rows = sweep.rows.clone();
            bench::mark_pareto(&mut rows, bench::MAX_NOISE_MARGIN);
            assert!(!default(&rows).pareto, "on the front at a 10 % margin:\n{}", sweep.table());
            eprintln!("too noisy to judge here (spread {:.0} %): checked at the 10 % margin", 100.0 * spread);
        }
        Verdict::Pass => panic!("the slow default passed:\n{}", sweep.table()),
    }
}

// ---- `bench --preset NAME`: the flags, and the one line it prints ----

/// Runs the binary, killed after `limit` (a hang fails the test instead of blocking it).
fn shadelab(args: &[&str], limit: std::time::Duration) -> std::process::Output {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the shadelab binary");
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("shadelab {args:?} did not finish in {limit:?}");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn refused(args: &[&str], expect: &[&str]) {
    let r = shadelab(args, std::time::Duration::from_secs(60));
    let e = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{args:?}: {e}");
    for must in expect {
        assert!(e.contains(must), "{args:?}: {must:?} missing from: {e}");
    }
    assert!(r.stdout.is_empty(), "{args:?} printed: {}", String::from_utf8_lossy(&r.stdout));
}

#[test]
fn bench_preset_refuses_sweep_flags_and_bad_values_naming_what_is_allowed() {
    for flag in [&["--quick"][..], &["--csv", "x.csv"], &["--plot", "x.png"], &["--rounds", "3"], &["--frames", "3"]]
        .into_iter()
        .chain([&["--no-specialisation"][..]])
    {
        let args = [&["bench", "--preset", "phong-8"][..], flag].concat();
        refused(&args, &["cannot be used with", flag[0]]);
    }
    for flag in [&["--window"][..], &["--no-wait"], &["--seconds", "1"]] {
        refused(&[&["bench"][..], flag].concat(), &["--preset <NAME>", "required"]);
    }
    refused(&["bench", "--preset", "nope"], &["unknown preset 'nope'", "phong-8", "gamma-on-quadratic", "blinn-32"]);
    refused(&["bench", "--preset", "compare-rim"], &["several views", "rim"]);
    for bad in ["0", "-1", "nan", "4000", "x"] {
        let arg = format!("--seconds={bad}");
        refused(&["bench", "--preset", "phong-8", &arg], &["--seconds", "over 0 up to 3600"]);
    }
    refused(&["bench", "--preset", "phong-8", "--size", "0x10"], &["--size", "WIDTHxHEIGHT"]);
    refused(&["bench", "--preset", "phong-8", "--size", "5000x5000"], &["--size", "4096×4096"]);
}

/// The line's fields, split on spaces: `preset NAME WxH window|headless wait|no-wait: F fps,
/// M ms/frame (median), spread S %`.
fn parse_line(line: &str) -> (String, String, String, String, f64, f64, f64) {
    let w: Vec<&str> = line.split(' ').collect();
    assert_eq!(w.len(), 13, "{line}");
    assert_eq!(
        (w[0], w[6], w[8], w[9], w[10], w[12]),
        ("preset", "fps,", "ms/frame", "(median),", "spread", "%"),
        "{line}"
    );
    let mode = w[4].strip_suffix(':').unwrap_or_else(|| panic!("no ':' after the mode: {line}"));
    let number = |s: &str| s.parse::<f64>().unwrap_or_else(|_| panic!("{s:?} is not a number: {line}"));
    (w[1].into(), w[2].into(), w[3].into(), mode.into(), number(w[5]), number(w[7]), number(w[11]))
}

#[test]
fn bench_preset_headless_prints_one_line_in_the_documented_format() {
    for (extra, mode) in [(&[][..], "wait"), (&["--no-wait"][..], "no-wait")] {
        let args = [&["bench", "--preset", "blinn-32", "--size", "160x120", "--seconds", "0.3"][..], extra].concat();
        let r = shadelab(&args, std::time::Duration::from_secs(120));
        let out = String::from_utf8_lossy(&r.stdout);
        assert!(r.status.success(), "{args:?}: {}", String::from_utf8_lossy(&r.stderr));
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines.len(), 1, "{out}");
        let (name, size, kind, wait, fps, ms, spread) = parse_line(lines[0]);
        assert_eq!(
            (name.as_str(), size.as_str(), kind.as_str(), wait.as_str()),
            ("blinn-32", "160x120", "headless", mode)
        );
        for v in [fps, ms] {
            assert!(v.is_finite() && v > 0.0, "{out}");
        }
        assert!(spread.is_finite() && spread >= 0.0, "{out}");
    }
}

#[test]
fn the_line_parser_rejects_a_changed_format() {
    // The parser above is what binds the format: a reordered or renamed field fails it.
    let good = "preset phong-8 800x600 window wait: 250.0 fps, 4.000 ms/frame (median), spread 12.3 %";
    assert_eq!(parse_line(good).3, "wait");
    for bad in [
        "preset phong-8 800x600 window wait: 250.0 fps, 4.000 ms/frame (mean), spread 12.3 %",
        "preset phong-8 800x600 window wait 250.0 fps, 4.000 ms/frame (median), spread 12.3 %",
        "preset phong-8 800x600 window wait: 250.0 fps 4.000 ms/frame (median) spread 12.3 %",
    ] {
        assert!(std::panic::catch_unwind(|| parse_line(bad)).is_err(), "accepted: {bad}");
    }
}
