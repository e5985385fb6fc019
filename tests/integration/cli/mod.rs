//! The real binary's headless commands: rendering, bad input and files here; `bench` and
//! `lecture` in their modules.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod bench;
mod exercise;
mod lecture;
mod sweep;

pub(crate) fn shadelab(args: &[&str]) -> std::process::Output {
    run_with(args, &[], Duration::from_secs(120))
}

/// Runs the binary with environment changes (`None` removes the variable), killed after
/// `limit`: a hang fails the test instead of blocking it forever.
pub(super) fn run_with(args: &[&str], env: &[(&str, Option<&str>)], limit: Duration) -> std::process::Output {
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
pub(crate) fn tmpdir() -> tempfile::TempDir {
    tempfile::tempdir().expect("tmp dir")
}

pub(super) fn text(path: &Path) -> &str {
    path.to_str().expect("utf8")
}

#[test]
fn presets_lists_every_name() {
    let out = shadelab(&["presets"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let names: Vec<&str> = text.lines().collect();
    // The single presets, then the compare presets.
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

pub(super) fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[cfg(unix)]
fn mkfifo(path: &Path) {
    let ok = Command::new("mkfifo").arg(path).status().expect("mkfifo (coreutils)");
    assert!(ok.success());
}

pub(super) const QUICK: Duration = Duration::from_secs(30);

// FIFOs and /dev/zero are Unix's.
#[cfg(unix)]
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
    assert!(shadelab::scene::check_size(16384, 16384).is_ok());
    assert!(shadelab::scene::check_size(16385, 16384).is_err());
    let r = run_with(&["render", "--size", "16385x16384", "--out", text(&out)], &[], QUICK);
    let e = stderr(&r);
    assert!(!r.status.success() && e.contains("--size") && e.contains("16384×16384"), "{e}");
    assert!(!out.exists());
    // Wider than the GPU's texture limit: rendered in tiles.
    let r = run_with(&["render", "--size", "20000x10", "--out", text(&out)], &[], Duration::from_secs(120));
    assert!(r.status.success(), "{}", stderr(&r));
    assert_eq!(image::open(&out).unwrap().to_rgba8().dimensions(), (20000, 10));
}

/// An output path of each kind the commands refuse, with the reason they give: in a missing
/// folder, under a file, and an existing folder (`folder.EXT`, made here).
fn refused_outputs(dir: &Path, ext: &str) -> [(PathBuf, &'static str); 3] {
    let file = dir.join("a-file.txt");
    std::fs::write(&file, "x").unwrap();
    let folder = dir.join(format!("folder.{ext}"));
    std::fs::create_dir(&folder).unwrap();
    [
        (dir.join("missing").join(format!("x.{ext}")), "does not exist"),
        (file.join(format!("x.{ext}")), "is a file, not a folder"),
        (folder, "it is a folder"),
    ]
}

#[test]
fn bad_outputs_are_refused_before_the_render() {
    let dir = tmpdir();
    for (out, reason) in &refused_outputs(dir.path(), "png") {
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

/// Without any display the window commands say so, and what works without one (not a
/// driver hint); nothing is opened.
#[test]
#[cfg(all(unix, not(target_vendor = "apple")))]
fn no_display_says_what_works_without() {
    let data = tmpdir();
    let env = [("DISPLAY", None), ("WAYLAND_DISPLAY", None), ("XDG_DATA_HOME", Some(text(data.path())))];
    let dir = tmpdir();
    let cases: [(&[&str], &str); 3] = [
        (&["lecture"], "`shadelab render --lecture …` works without"),
        (&[], "`shadelab render …` works without"),
        (
            &["exercise", "start", "cel_shading", "--dir", text(dir.path())],
            "`shadelab exercise check cel_shading --shader ",
        ),
    ];
    for (args, expect) in cases {
        let out = run_with(args, &env, Duration::from_secs(60));
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.starts_with("shadelab: no display (DISPLAY and WAYLAND_DISPLAY are unset): the window needs one; "),
            "{err}"
        );
        assert!(err.contains(expect), "{args:?}: {err}");
    }
    assert!(dir.path().join("cel_shading.wgsl").exists(), "the exercise's file is written all the same");
}
