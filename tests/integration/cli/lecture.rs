//! `shadelab lecture` and `render --lecture`; `--shader-dir`.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::path::Path;

use super::{shadelab, stderr, text, tmpdir};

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
