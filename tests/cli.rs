//! The real binary's headless commands.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::process::Command;

fn shadelab(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_shadelab")).args(args).output().expect("run shadelab")
}

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("shadelab-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    dir.join(name)
}

#[test]
fn presets_lists_every_name() {
    let out = shadelab(&["presets"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let names: Vec<&str> = text.lines().collect();
    assert_eq!(names, shadelab::presets::names().collect::<Vec<_>>());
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
    let out_path = tmp("default.png");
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
    let again = tmp("again.png");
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
    let out_path = tmp("ref.png");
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
    // A backend that does not exist on Linux leaves wgpu with no adapter at all.
    let out = Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .args(["render", "--size", "8x8", "--out", tmp("none.png").to_str().expect("utf8")])
        .env("WGPU_BACKEND", "metal")
        .output()
        .expect("run");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no GPU adapter found") && err.contains("mesa-vulkan-drivers"), "{err}");
}
