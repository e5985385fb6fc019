//! The real binary's headless commands.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn shadelab(args: &[&str]) -> std::process::Output {
    run_with(args, &[], Duration::from_secs(120))
}

/// Runs the binary with environment changes (`None` removes the variable), killed after
/// `limit`: a hang fails the test instead of blocking it forever.
fn run_with(args: &[&str], env: &[(&str, Option<&str>)], limit: Duration) -> std::process::Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_shadelab"));
    for (k, v) in env {
        match v {
            Some(v) => command.env(k, v),
            None => command.env_remove(k),
        };
    }
    let mut child = command
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run shadelab");
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().expect("output");
            panic!("shadelab {args:?} hung for {limit:?}: {}", String::from_utf8_lossy(&out.stderr));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

/// A temporary folder, removed when the test ends.
fn tmpdir() -> tempfile::TempDir {
    tempfile::tempdir().expect("tmp dir")
}

fn text(path: &Path) -> &str {
    path.to_str().expect("utf8")
}

#[test]
fn presets_lists_every_name() {
    let out = shadelab(&["presets"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let names: Vec<&str> = text.lines().collect();
    // The single presets, then the compare presets (issue 9).
    assert_eq!(names, shadelab::presets::all_names().collect::<Vec<_>>());
    for must in [
        "phong-cutoff",
        "phong-8",
        "blinn-32",
        "rim",
        "cel-3",
        "cel-5",
        "cel-20",
        "gamma-off-linear",
        "gamma-on-quadratic",
        "srgb-texture-off",
        "srgb-texture-on",
    ] {
        assert!(names.contains(&must), "{must} missing");
    }
}

#[test]
fn render_writes_the_default_scene_with_embedded_params() {
    let dir = tmpdir();
    let out_path = dir.path().join("default.png");
    let out = shadelab(&["render", "--size", "160x120", "--out", out_path.to_str().expect("utf8")]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let img = image::open(&out_path).expect("png").to_rgba8();
    assert_eq!(img.dimensions(), (160, 120));
    // Background code 26 in the corner, the lit sphere in the middle.
    assert_eq!(img.get_pixel(0, 0).0, [26, 26, 26, 255]);
    assert!(img.get_pixel(80, 60)[0] > 150);
    let params = shadelab::export::read_png_params(&out_path).expect("embedded params");
    assert_eq!(params, shadelab::Params::default());
    // The exported PNG works as a params file.
    let again = dir.path().join("again.png");
    let out = shadelab(&[
        "render",
        "--params",
        out_path.to_str().expect("utf8"),
        "--size",
        "160x120",
        "--out",
        again.to_str().expect("utf8"),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(image::open(&again).expect("png").to_rgba8(), img);
}

#[test]
fn reference_render_works() {
    let dir = tmpdir();
    let out_path = dir.path().join("ref.png");
    let out = shadelab(&[
        "render",
        "--preset",
        "cel-3",
        "--reference",
        "--size",
        "80x60",
        "--out",
        out_path.to_str().expect("utf8"),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(image::open(&out_path).expect("png").to_rgba8().dimensions(), (80, 60));
}

#[test]
fn bad_input_gets_one_clear_line_and_a_failure_code() {
    let cases: &[(&[&str], &str)] = &[
        (&["render", "--preset", "nope"], "unknown preset 'nope'; available: default"),
        (&["render", "--size", "12"], "'12' is not a size"),
        (&["render", "--size", "0x5"], "'0x5' is not a size"),
        (&["render", "--params", "/nonexistent/x.ron"], "/nonexistent/x.ron"),
        (&["render", "--out", "picture.jpg"], "must name a .png file"),
        (&["render", "--size", "20x20", "--out", "/nonexistent/dir/x.png"], "/nonexistent/dir/x.png"),
    ];
    for (args, expect) in cases {
        let out = shadelab(args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(expect), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn no_adapter_is_a_clear_error() {
    let dir = tmpdir();
    // A backend that does not exist on Linux leaves wgpu with no adapter at all.
    let out = Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .args(["render", "--size", "8x8", "--out", dir.path().join("none.png").to_str().expect("utf8")])
        .env("WGPU_BACKEND", "metal")
        .output()
        .expect("run");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no GPU adapter found") && err.contains("mesa-vulkan-drivers"), "{err}");
    // It says what was tried and why only that.
    assert!(err.contains("tried Metal; WGPU_BACKEND restricted the search"), "{err}");
    assert!(!err.contains("Vulkan and OpenGL"), "{err}");
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn mkfifo(path: &Path) {
    let ok = Command::new("mkfifo").arg(path).status().expect("mkfifo (coreutils)");
    assert!(ok.success());
}

const QUICK: Duration = Duration::from_secs(30);

#[test]
fn fifos_devices_and_huge_files_are_refused_never_read() {
    let dir = tmpdir();
    let d = dir.path();
    let out_png = d.join("out.png");
    let render = |params: &Path| {
        run_with(&["render", "--params", text(params), "--size", "8x8", "--out", text(&out_png)], &[], QUICK)
    };
    // A FIFO as --params: refused at once (opened non-blocking, then its type checked).
    let fifo = d.join("pipe.ron");
    mkfifo(&fifo);
    let e = stderr(&render(&fifo));
    assert!(e.contains(text(&fifo)) && e.contains("FIFO") && e.contains("not a regular file"), "{e}");
    // A device as --params.
    let e = stderr(&render(Path::new("/dev/zero")));
    assert!(e.contains("/dev/zero") && e.contains("character device"), "{e}");
    // A huge params file: refused by its size, with the file and the limit named.
    let big = d.join("big.ron");
    std::fs::File::create(&big).unwrap().set_len(2 << 20).unwrap();
    let e = stderr(&render(&big));
    assert!(e.contains(text(&big)) && e.contains("at most 1 MiB"), "{e}");
    // A FIFO and a device as the texture inside a params file (the path is relative to it).
    mkfifo(&d.join("pipe.png"));
    for texture in ["pipe.png", "/dev/zero"] {
        let params = d.join("texture.ron");
        std::fs::write(&params, format!("(texture: (source: Some(File({texture:?}))))")).unwrap();
        let e = stderr(&render(&params));
        assert!(e.contains("texture.ron") && e.contains(texture) && e.contains("not a regular file"), "{e}");
    }
    // A texture larger than 256 MiB (sparse: nothing is written to disk).
    let huge = d.join("huge.png");
    std::fs::File::create(&huge).unwrap().set_len(300 << 20).unwrap();
    let params = d.join("huge.ron");
    std::fs::write(&params, "(texture: (source: Some(File(\"huge.png\"))))").unwrap();
    let e = stderr(&render(&params));
    assert!(e.contains("huge.png") && e.contains("at most 256 MiB"), "{e}");
    // An exported PNG whose texture was replaced by a FIFO cannot make shadelab read it.
    let good = d.join("wood.png");
    image::RgbaImage::from_pixel(4, 4, image::Rgba([200, 120, 60, 255])).save(&good).unwrap();
    let params = d.join("good.ron");
    std::fs::write(&params, "(texture: (source: Some(File(\"wood.png\"))))").unwrap();
    let exported = d.join("exported.png");
    let out = run_with(&["render", "--params", text(&params), "--size", "8x8", "--out", text(&exported)], &[], QUICK);
    assert!(out.status.success(), "{}", stderr(&out));
    std::fs::remove_file(&good).unwrap();
    let e = stderr(&render(&exported));
    assert!(e.contains("exported.png") && e.contains("wood.png") && e.contains("No such file"), "{e}");
    mkfifo(&good);
    let e = stderr(&render(&exported));
    assert!(e.contains("exported.png") && e.contains("wood.png") && e.contains("FIFO"), "{e}");
}

#[test]
fn relative_texture_paths_resolve_against_the_params_file() {
    let dir = tmpdir();
    let sub = dir.path().join("lecture");
    std::fs::create_dir(&sub).unwrap();
    image::RgbaImage::from_pixel(4, 4, image::Rgba([10, 200, 30, 255])).save(sub.join("green.png")).unwrap();
    std::fs::write(sub.join("p.ron"), "(texture: (source: Some(File(\"green.png\"))), ambient: 1.0)").unwrap();
    // Run from the parent folder: a path relative to the working directory would miss it.
    let out = Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .current_dir(dir.path())
        .args(["render", "--params", "lecture/p.ron", "--size", "32x24", "--out", "out.png"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let img = image::open(dir.path().join("out.png")).unwrap().to_rgba8();
    let centre = img.get_pixel(16, 12);
    assert!(centre[1] > centre[0] && centre[1] > centre[2], "the green texture is used: {centre:?}");
}

#[test]
fn sizes_at_the_limits_work_or_are_refused_before_any_allocation() {
    let dir = tmpdir();
    let out = dir.path().join("wide.png");
    // Just inside the pixel cap is allowed; just past it is refused.
    assert!(shadelab::gpu::check_size(16384, 16384).is_ok());
    assert!(shadelab::gpu::check_size(16385, 16384).is_err());
    let r = run_with(&["render", "--size", "16385x16384", "--out", text(&out)], &[], QUICK);
    let e = stderr(&r);
    assert!(!r.status.success() && e.contains("--size") && e.contains("16384×16384"), "{e}");
    assert!(!out.exists());
    // Wider than the GPU's texture limit: rendered in tiles.
    let r = run_with(&["render", "--size", "20000x10", "--out", text(&out)], &[], Duration::from_secs(120));
    assert!(r.status.success(), "{}", stderr(&r));
    assert_eq!(image::open(&out).unwrap().to_rgba8().dimensions(), (20000, 10));
}

#[test]
fn bad_outputs_are_refused_before_the_render() {
    let dir = tmpdir();
    let file = dir.path().join("a-file.txt");
    std::fs::write(&file, "x").unwrap();
    let folder = dir.path().join("folder.png");
    std::fs::create_dir(&folder).unwrap();
    let missing = dir.path().join("missing").join("x.png");
    let under_file = file.join("x.png");
    for (out, reason) in
        [(&missing, "does not exist"), (&under_file, "is a file, not a folder"), (&folder, "it is a folder")]
    {
        // A render this large takes far longer than the limit: reaching it fails the test.
        let r = run_with(&["render", "--size", "16384x16384", "--out", text(out)], &[], QUICK);
        let e = stderr(&r);
        assert!(!r.status.success() && e.contains("--out") && e.contains(text(out)) && e.contains(reason), "{e}");
    }
}

#[test]
fn messages_name_the_field_the_range_and_the_file() {
    let dir = tmpdir();
    let d = dir.path();
    let out = d.join("out.png");
    let params_error = |ron: &str| {
        let path = d.join("p.ron");
        std::fs::write(&path, ron).unwrap();
        let r = run_with(&["render", "--params", text(&path), "--size", "8x8", "--out", text(&out)], &[], QUICK);
        assert!(!r.status.success());
        stderr(&r)
    };
    let e = params_error("(cel: (bands: -3))");
    assert!(e.contains("cel.bands = -3 is out of range: allowed 1 to 64") && e.contains("p.ron"), "{e}");
    let e = params_error("(cel: (bands: 99999999999))");
    assert!(e.contains("cel.bands = 9.9999999999e10 is out of range: allowed 1 to 64"), "{e}");
    let e = params_error("(scene: (sphere_segments: 2.5))");
    assert!(e.contains("scene.sphere_segments = 2.5 must be a whole number from 4 to 1024"), "{e}");
    let e = params_error("(quality: (msaa: 2))");
    assert!(e.contains("quality.msaa = 2 is not allowed: use 1 or 4"), "{e}");
    let e = params_error("(ambient: 1e300)");
    assert!(e.contains("ambient = 1e300 is out of range: allowed 0 to 16") && e.len() < 300, "{e}");
    // A PNG without shadelab's params says so.
    let plain = d.join("photo.png");
    image::RgbaImage::from_pixel(4, 4, image::Rgba([1, 2, 3, 255])).save(&plain).unwrap();
    let r = run_with(&["render", "--params", text(&plain), "--size", "8x8", "--out", text(&out)], &[], QUICK);
    let e = stderr(&r);
    assert!(e.contains("photo.png is a PNG without shadelab params") && !e.contains("RON"), "{e}");
    // --samples only means something with --reference.
    let r = run_with(&["render", "--samples", "4", "--size", "8x8", "--out", text(&out)], &[], QUICK);
    let e = stderr(&r);
    assert!(!r.status.success() && e.contains("--reference"), "{e}");
}

#[test]
fn successful_commands_print_no_error_even_without_a_runtime_dir() {
    let dir = tmpdir();
    let out = dir.path().join("ok.png");
    for env in [[("XDG_RUNTIME_DIR", None)], [("XDG_RUNTIME_DIR", Some("/nonexistent"))]] {
        let r = run_with(&["render", "--size", "16x16", "--out", text(&out)], &env, QUICK);
        assert!(r.status.success(), "{}", stderr(&r));
        let e = stderr(&r);
        assert!(!e.to_lowercase().contains("error"), "{env:?}: {e}");
    }
}

#[test]
fn a_panic_is_one_line_saying_where_to_report_it() {
    let r = run_with(&["presets"], &[("SHADELAB_TEST_PANIC", Some("1")), ("RUST_BACKTRACE", Some("1"))], QUICK);
    assert!(!r.status.success());
    let e = stderr(&r);
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(e.contains("internal error") && e.contains("report it") && !e.contains("backtrace"), "{e}");
}

#[test]
fn stability_runs_its_largest_input_count() {
    // 4 194 240 inputs of 64 bytes exceed lavapipe's 128 MiB storage binding: chunked.
    let r = run_with(&["stability", "--inputs", "4194240"], &[], Duration::from_secs(400));
    assert!(r.status.success(), "{}", stderr(&r));
    let table = String::from_utf8_lossy(&r.stdout);
    assert!(table.contains("| `linear_to_srgb` | 4194240 | 0 | 0 |"), "{table}");
    let r = run_with(&["stability", "--inputs", "4194241"], &[], QUICK);
    assert!(!r.status.success() && stderr(&r).contains("4194241"), "{}", stderr(&r));
}

#[test]
fn render_names_the_lectures_mistakes_as_warnings() {
    let dir = tmpdir();
    let out = dir.path().join("off.png");
    let r = run_with(&["render", "--preset", "srgb-texture-off", "--size", "16x12", "--out", text(&out)], &[], QUICK);
    assert!(r.status.success(), "{}", stderr(&r));
    assert!(stderr(&r).contains("warning: sRGB texture never decoded"), "{}", stderr(&r));
}

// ---- `shadelab bench`: sizes, counts and output paths ----

/// The sweep never started: "adapter:" is printed once the GPU is open, before any work.
fn bench_refused(args: &[&str], expect: &[&str]) {
    let r = run_with(args, &[], QUICK);
    let (out, e) = (String::from_utf8_lossy(&r.stdout), stderr(&r));
    assert!(!r.status.success(), "{args:?} succeeded: {out}");
    for must in expect {
        assert!(e.contains(must), "{args:?}: {must:?} missing from: {e}");
    }
    assert!(!e.contains("panicked") && !e.contains("internal error"), "{args:?}: {e}");
    assert!(!out.contains("| config |"), "{args:?} ran the sweep: {out}");
}

#[test]
fn bench_sizes_beyond_one_target_are_refused_with_the_limit_never_a_panic() {
    for (size, expect) in [
        // Wider than lavapipe's largest texture (16384): one timed frame is one render pass.
        ("20000x10", &["--size", "20000×10", "at most 16384 pixels per side"][..]),
        ("16385x16384", &["--size", "16384×16384"][..]),
        ("4097x4096", &["--size", "at most 16777216 pixels (4096×4096)"][..]),
    ] {
        let args = ["bench", "--quick", "--size", size];
        bench_refused(&args, expect);
        assert_eq!(run_with(&args, &[], QUICK).status.code(), Some(1), "{size}");
    }
}

#[test]
fn bench_counts_out_of_range_are_refused_naming_the_option_and_its_range() {
    for (option, value, range) in [
        ("--rounds", "0", "2..=100"),
        ("--rounds", "1", "2..=100"),
        ("--rounds", "1000000", "2..=100"),
        ("--frames", "0", "1..=1000"),
        ("--frames", "5000000000", "1..=1000"),
    ] {
        bench_refused(&["bench", "--quick", option, value], &[option, range]);
    }
}

#[test]
fn bench_output_paths_are_checked_before_the_sweep() {
    let dir = tmpdir();
    let file = dir.path().join("a-file.txt");
    std::fs::write(&file, "x").unwrap();
    let folder = dir.path().join("folder.csv");
    std::fs::create_dir(&folder).unwrap();
    let missing = dir.path().join("missing").join("x.csv");
    let under_file = file.join("x.csv");
    for option in ["--csv", "--plot"] {
        for (path, reason) in
            [(&missing, "does not exist"), (&under_file, "is a file, not a folder"), (&folder, "it is a folder")]
        {
            let path = if option == "--plot" { path.with_extension("png") } else { path.clone() };
            if option == "--plot" && reason == "it is a folder" {
                std::fs::create_dir_all(&path).unwrap();
            }
            // A full sweep at this size would take many minutes: refused at once instead.
            bench_refused(&["bench", "--size", "4096x4096", option, text(&path)], &[option, text(&path), reason]);
        }
    }
    bench_refused(&["bench", "--plot", text(&dir.path().join("plot.jpg"))], &["--plot", "must name a .png file"]);
}

#[test]
fn bench_csv_and_plot_are_written_whole_with_no_temporary_file_left() {
    let dir = tmpdir();
    let (csv, plot) = (dir.path().join("quick.csv"), dir.path().join("quick.png"));
    std::fs::write(&csv, "old").unwrap();
    let args = ["bench", "--quick", "--size", "160x120", "--rounds", "2", "--frames", "2"];
    let r =
        run_with(&[&args[..], &["--csv", text(&csv), "--plot", text(&plot)]].concat(), &[], Duration::from_secs(300));
    // At this size the gate may pass, fail or find the machine too noisy; the files are
    // written before the verdict either way.
    assert!(matches!(r.status.code(), Some(0..=2)), "{}", stderr(&r));
    let out = String::from_utf8_lossy(&r.stdout);
    assert!(out.contains(&format!("wrote {}", csv.display())), "{out}");
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert!(rows.starts_with(shadelab::bench::Sweep::CSV_HEADER), "{rows}");
    assert_eq!(rows.lines().count(), 1 + shadelab::bench::configs(true).unwrap().len(), "{rows}");
    assert_eq!(image::open(&plot).unwrap().to_rgba8().dimensions(), (1200, 520));
    let mut names: Vec<String> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert_eq!(names, ["quick.csv", "quick.png"]);
}

#[test]
fn usage_errors_exit_1_so_that_2_only_means_too_noisy() {
    let r = shadelab(&["bench", "--rounds", "0"]);
    assert_eq!(r.status.code(), Some(1), "{}", stderr(&r));
    let r = shadelab(&["render", "--no-such-option"]);
    assert_eq!(r.status.code(), Some(1), "{}", stderr(&r));
    let r = shadelab(&["--help"]);
    assert_eq!(r.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&r.stdout).contains("render"));
}

/// `inspect --json` is one object for the pixel `render` writes with the same arguments; a
/// pixel outside the image and a malformed `--pixel` are one clear line each.
#[test]
fn inspect_explains_the_rendered_pixel_and_refuses_outside_ones() {
    let dir = tmpdir();
    let png = dir.path().join("render.png");
    let out = shadelab(&["render", "--preset", "blinn-32", "--size", "160x120", "--out", text(&png)]);
    assert!(out.status.success(), "{}", stderr(&out));
    let image = image::open(&png).expect("png").to_rgba8();
    for (x, y, surface) in [(80, 90, "floor"), (3, 2, "background")] {
        let pixel = format!("{x},{y}");
        let out = shadelab(&["inspect", "--preset", "blinn-32", "--size", "160x120", "--pixel", &pixel, "--json"]);
        assert!(out.status.success(), "{}", stderr(&out));
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
        assert_eq!(json["pixel"], serde_json::json!([x, y]));
        assert_eq!(json["size"], serde_json::json!([160, 120]));
        assert_eq!(json["surface"], surface);
        let code: Vec<u64> = json["gpu"]["code"].as_array().expect("code").iter().filter_map(|c| c.as_u64()).collect();
        let shown = image.get_pixel(x, y).0;
        assert_eq!(code, shown[..3].iter().map(|c| u64::from(*c)).collect::<Vec<_>>(), "({x}, {y})");
    }
    let out = shadelab(&["inspect", "--pixel", "80,60", "--size", "160x120"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("GPU f32") && table.contains("f64 exact") && table.contains("linear"), "{table}");
    let out = shadelab(&["inspect", "--pixel", "160,5", "--size", "160x120"]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("outside the 160×120 image"), "{}", stderr(&out));
    let out = shadelab(&["inspect", "--pixel", "5;5"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("use X,Y"), "{}", stderr(&out));
}

// ---- shadelab lecture and render --lecture ----

fn ok(out: &std::process::Output) -> String {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn failed(out: &std::process::Output) -> String {
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stdout));
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn png(path: &Path) -> image::RgbaImage {
    image::open(path).expect("png").to_rgba8()
}

#[test]
fn lecture_list_prints_number_tab_title() {
    let listed = ok(&shadelab(&["lecture", "--list"]));
    let lecture = shadelab::lecture::load_any("advanced-lighting").unwrap();
    let want: Vec<String> = lecture.steps.iter().enumerate().map(|(i, s)| format!("{}\t{}", i + 1, s.title)).collect();
    assert_eq!(listed.lines().collect::<Vec<_>>(), want);
    assert!(listed.starts_with("1\tPhong's cut-off at shininess 1\n"), "{listed}");
    // By name and by path alike.
    let dir = tmpdir();
    let path = dir.path().join("short.ron");
    let one = r#"(steps: [(title: "Only", text: "t", preset: "rim")])"#;
    shadelab::files::write_bytes(&path, one.as_bytes()).unwrap();
    assert_eq!(ok(&shadelab(&["lecture", text(&path), "--list"])), "1\tOnly\n");
    let e = failed(&shadelab(&["lecture", "--step", "99"]));
    assert!(e.contains("step 99 is out of range: lecture 'advanced-lighting' has steps 1 to"), "{e}");
    let e = failed(&shadelab(&["lecture", "nope", "--list"]));
    assert!(e.contains("unknown lecture 'nope'"), "{e}");
}

#[test]
fn a_broken_lecture_file_is_reported_at_file_line_column() {
    let dir = tmpdir();
    let path = dir.path().join("broken.ron");
    shadelab::files::write_bytes(&path, b"(steps: [\n  (title: \"A\", txt: \"t\", preset: \"rim\"),\n])").unwrap();
    for args in [
        vec!["lecture", text(&path), "--list"],
        vec!["render", "--lecture", text(&path), "--step", "1", "--out", "x.png"],
    ] {
        let e = failed(&shadelab(&args));
        assert!(e.contains(&format!("{}:2:16: ", path.display())) && e.contains("`txt` in `step`"), "{e}");
    }
    assert!(!dir.path().join("x.png").exists());
}

#[test]
fn render_lecture_step_equals_its_preset_and_a_patch_changes_it() {
    let dir = tmpdir();
    let out = |name: &str| dir.path().join(name);
    let render = |args: &[&str], name: &str| {
        let path = out(name);
        ok(&shadelab(&[&["render", "--size", "160x120", "--out", text(&path)], args].concat()));
        png(&path)
    };
    // Step 1 is phong-cutoff as it is; step 2 patches out ambient and diffuse.
    let preset = render(&["--preset", "phong-cutoff"], "preset.png");
    // (`assert!`, not `assert_eq!`: a failure would print every pixel.)
    assert!(render(&["--lecture", "advanced-lighting", "--step", "1"], "step1.png") == preset, "step 1");
    assert!(render(&["--lecture", "advanced-lighting", "--step", "2"], "step2.png") != preset, "step 2");
    // A compare step renders the figure: step 3 is compare-phong-cutoff.
    let figure = render(&["--preset", "compare-phong-cutoff"], "figure.png");
    assert!(render(&["--lecture", "advanced-lighting", "--step", "3"], "step3.png") == figure, "step 3");
    let e =
        failed(&shadelab(&["render", "--lecture", "advanced-lighting", "--step", "0", "--out", text(&out("0.png"))]));
    assert!(e.contains("step 0 is out of range") && e.contains("steps 1 to"), "{e}");
}

#[test]
fn caption_adds_the_step_text_under_the_unchanged_image() {
    let dir = tmpdir();
    let (plain, captioned) = (dir.path().join("plain.png"), dir.path().join("caption.png"));
    for (path, extra) in [(&plain, None), (&captioned, Some("--caption"))] {
        let mut args = vec!["render", "--lecture", "advanced-lighting", "--step", "5", "--size", "400x300"];
        args.extend(extra);
        args.extend(["--out", text(path)]);
        ok(&shadelab(&args));
    }
    let (plain, captioned) = (png(&plain), png(&captioned));
    assert_eq!(captioned.width(), 400);
    assert!(captioned.height() > 300 + 100, "{}", captioned.height());
    let top = image::imageops::crop_imm(&captioned, 0, 0, 400, 300).to_image();
    assert!(top == plain, "the image above the caption differs from the uncaptioned render");
    // The caption holds text: ink on the white paper. Step 5's caption at 400 wide has 5 357
    // pixels with red below 230 (drawn on the CPU, so the same on any GPU); the bar is half.
    let ink = (300..captioned.height()).flat_map(|y| (0..400).map(move |x| (x, y)));
    let inked = ink.filter(|(x, y)| captioned.get_pixel(*x, *y).0[0] < 230).count();
    assert!(inked > 2600, "{inked} inked pixels in the caption");
}

/// `--shader-dir`: a broken lecture.wgsl exits 1 with FILE:LINE:COL in the user's file; an
/// edited one changes the image; a missing file falls back to the built-in one.
#[test]
fn shader_dir_errors_point_into_the_users_file_and_edits_change_the_image() {
    let dir = tmpdir();
    let lecture = shadelab::gpu::LECTURE_WGSL;
    let line = lecture.lines().position(|l| l.starts_with("fn lambert_diffuse")).unwrap() + 2;
    let broken = lecture.replacen("return max(dot(n, l), 0.0);", "return max(dot(n, lx), 0.0);", 1);
    assert_ne!(broken, lecture, "the planted line is there");
    std::fs::write(dir.path().join("lecture.wgsl"), &broken).unwrap();
    let out_png = dir.path().join("out.png");
    let args =
        |d: &Path| ["--shader-dir", text(d), "render", "--size", "64x48", "--out", text(&out_png)].map(str::to_owned);
    let run = |d: &Path| shadelab(&args(d).iter().map(String::as_str).collect::<Vec<_>>());
    let out = run(dir.path());
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    // The unknown name `lx` is at column 23 of that line of lecture.wgsl.
    let expected = format!("lecture.wgsl:{line}:23: ");
    assert!(stderr(&out).contains(&expected), "want {expected:?} in: {}", stderr(&out));
    // Only a render.wgsl: lecture.wgsl falls back to the built-in one.
    let plain = tmpdir();
    let out = run(plain.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let original = image::open(&out_png).unwrap().to_rgba8();
    std::fs::write(plain.path().join("render.wgsl"), shadelab::gpu::RENDER_WGSL).unwrap();
    let out = run(plain.path());
    assert!(out.status.success(), "a missing lecture.wgsl falls back: {}", stderr(&out));
    assert_eq!(image::open(&out_png).unwrap().to_rgba8(), original, "the same shaders, the same image");
    let edited = lecture.replacen("return max(dot(n, l), 0.0);", "return 0.0;", 1);
    std::fs::write(dir.path().join("lecture.wgsl"), edited).unwrap();
    let out = run(dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let dark = image::open(&out_png).unwrap().to_rgba8();
    let changed = dark.pixels().zip(original.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 64 * 48 / 10, "no diffuse darkens the sphere: {changed} pixels changed");
    let out = shadelab(&["stability", "--inputs", "64", "--shader-dir", text(plain.path())]);
    assert!(out.status.success(), "stability takes --shader-dir: {}", stderr(&out));
    std::fs::write(plain.path().join("lecture.wgsl"), &broken).unwrap();
    let out = shadelab(&["stability", "--inputs", "64", "--shader-dir", text(plain.path())]);
    assert!(stderr(&out).contains(&expected), "stability places the error: {}", stderr(&out));
}
