//! `shadelab exercise`: the list, the stub, exit statuses, the JSON (every field the README
//! documents), the budget that stops an endless check, and progress in the settings file.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::{run_with, text, tmpdir};

fn fixture(kind: &str, name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/exercises").join(kind).join(format!("{name}.wgsl"))
}

/// Runs `shadelab exercise ARGS` with its own data folder.
fn exercise(data: &Path, args: &[&str]) -> std::process::Output {
    let mut all = vec!["exercise"];
    all.extend_from_slice(args);
    run_with(&all, &[("XDG_DATA_HOME", Some(text(data)))], Duration::from_secs(120))
}

#[test]
fn list_start_and_a_pass_recorded() {
    let data = tmpdir();
    let out = exercise(data.path(), &["list"]);
    assert!(out.status.success());
    let list = String::from_utf8_lossy(&out.stdout).to_string();
    let names: Vec<&str> = list.lines().map(|l| l.split('\t').next().unwrap()).collect();
    for n in [
        "phong_specular",
        "blinn_phong_specular",
        "blinn_exponent",
        "rim_lighting",
        "cel_shading",
        "attenuation",
        "linear_to_srgb",
        "srgb_to_linear",
        "attenuation_range_50",
    ] {
        assert!(names.contains(&n), "{n} missing from:\n{list}");
    }
    assert!(list.lines().all(|l| l.split('\t').count() == 2), "NAME<TAB>title:\n{list}");

    // The stub: the signature, the task as a comment, a neutral return; kept when it exists.
    let dir = tmpdir();
    let out = exercise(data.path(), &["start", "rim_lighting", "--dir", text(dir.path()), "--no-window"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let file = dir.path().join("rim_lighting.wgsl");
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), text(&file));
    let stub = std::fs::read_to_string(&file).unwrap();
    assert!(stub.contains("fn rim_lighting(n: vec3f, v: vec3f, rim_color: vec3f, rim_power: f32) -> vec3f {\n    return vec3f(0.0);\n}"), "{stub}");
    assert!(stub.lines().filter(|l| !l.starts_with("//") && !l.trim().is_empty()).count() == 3, "{stub}");
    assert!(
        stub.contains("// > If the view direction is perpendicular to the normal"),
        "the task quotes the lecture:\n{stub}"
    );
    std::fs::write(&file, "// mine\n").unwrap();
    let out = exercise(data.path(), &["start", "rim_lighting", "--dir", text(dir.path()), "--no-window"]);
    assert!(out.status.success());
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "// mine\n", "a student's file is never replaced");

    // A failing check: exit 1, nothing recorded.
    let stub_dir = tmpdir();
    exercise(data.path(), &["start", "rim_lighting", "--dir", text(stub_dir.path()), "--no-window"]);
    let out =
        exercise(data.path(), &["check", "rim_lighting", "--shader", text(&stub_dir.path().join("rim_lighting.wgsl"))]);
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("✗ "));
    // A pass: exit 0, recorded in the settings file, shown in the list.
    let out =
        exercise(data.path(), &["check", "rim_lighting", "--shader", text(&fixture("solutions", "rim_lighting"))]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stdout));
    let settings = std::fs::read_to_string(data.path().join("shadelab/settings.ron")).unwrap();
    assert!(settings.contains("\"rim_lighting\""), "{settings}");
    let list = String::from_utf8_lossy(&exercise(data.path(), &["list"]).stdout).to_string();
    let line = list.lines().find(|l| l.starts_with("rim_lighting\t")).unwrap();
    assert!(line.contains("(passed ") && line.ends_with(" UTC)"), "{line}");
}

#[test]
fn a_file_that_does_not_compile_exits_2_with_its_place() {
    let data = tmpdir();
    let dir = tmpdir();
    let file = dir.path().join("mine.wgsl");
    std::fs::write(&file, "fn cel_shading(n: vec3f, v: vec3f, c: vec3f, bands: f32) -> vec3f {\n    return c * cel_band(n, v, bands) / bands;\n}\n").unwrap();
    let out = exercise(data.path(), &["check", "cel_shading", "--shader", text(&file)]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with(&format!("{}:2:16: `cel_band` is the built-in solution's own helper", file.display())),
        "{err}"
    );
    std::fs::write(&file, "fn cel_shading(n: vec3f) -> vec3f {\n    return n +;\n}\n").unwrap();
    let out = exercise(data.path(), &["check", "cel_shading", "--shader", text(&file), "--json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).starts_with(&format!("{}:2:", file.display())));
    // Bad names and missing files are errors naming what is allowed.
    let out = exercise(data.path(), &["check", "phong", "--shader", text(&file)]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("unknown exercise 'phong'; the exercises are: phong_specular, ")
    );
    let out = exercise(data.path(), &["check", "cel_shading", "--shader", text(&dir.path().join("none.wgsl"))]);
    assert_eq!(out.status.code(), Some(1));
    let out = exercise(data.path(), &["check", "blinn_exponent", "--shader", text(&file)]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("answered with the controls"));
}

/// Every documented field, with its type, for a failing check with a diagnosis.
#[test]
fn the_json_has_every_documented_field() {
    let data = tmpdir();
    let dir = tmpdir();
    let file = dir.path().join("floor.wgsl");
    std::fs::write(&file, "fn cel_shading(n: vec3f, v: vec3f, cel_color: vec3f, bands: f32) -> vec3f {\n    return cel_color * (floor(bands * max(dot(n, v), 0.0)) / bands);\n}\n").unwrap();
    let out = exercise(data.path(), &["check", "cel_shading", "--shader", text(&file), "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let raw = String::from_utf8_lossy(&out.stdout).to_string();
    // The inputs in the signature's order (serde_json's Value would sort them).
    let at = |key: &str| raw.find(&format!("\"{key}\":")).unwrap();
    assert!(at("n") < at("v") && at("v") < at("cel_color") && at("cel_color") < at("bands"), "{raw}");
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["exercise"], "cel_shading");
    assert_eq!(j["passed"], false);
    assert!(j["seconds"].as_f64().unwrap() > 0.0);
    assert_eq!(j["diagnosis"]["mistake"], "floor for ceil");
    assert!(j["diagnosis"]["advice"].is_string() && j["diagnosis"]["matched"].as_f64().unwrap() >= 0.9);
    let checks = j["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 3);
    for c in checks {
        for key in ["name", "about", "term"] {
            assert!(c[key].is_string(), "{key}: {c}");
        }
        assert_eq!(c["term"], "cel");
        assert!(c["passed"].is_boolean());
        for key in ["pixels", "pixels_failed", "non_finite", "width", "height"] {
            assert!(c[key].is_u64(), "{key}: {c}");
        }
        assert!(c["max_error"].is_number() && c["tolerance"].is_number());
        assert!(c.get("mask").is_none(), "masks only with the hidden --masks");
        if c["passed"] == false {
            let e = &c["example"];
            assert_eq!(e["pixel"].as_array().unwrap().len(), 2);
            let mut inputs: Vec<&String> = e["inputs"].as_object().unwrap().keys().collect();
            inputs.sort();
            assert_eq!(inputs, ["bands", "cel_color", "n", "v"]);
            assert_eq!(e["yours"].as_array().unwrap().len(), 3);
            assert_eq!(e["reference"].as_array().unwrap().len(), 3);
            assert_eq!(c["diagnosis"]["mistake"], "floor for ceil");
        }
    }
    // A pass: every diagnosis and example null.
    let out = exercise(
        data.path(),
        &["check", "cel_shading", "--shader", text(&fixture("alternatives", "cel_shading")), "--json"],
    );
    assert_eq!(out.status.code(), Some(0));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(j["passed"] == true && j["diagnosis"].is_null());
    assert!(j["checks"].as_array().unwrap().iter().all(|c| c["example"].is_null() && c["diagnosis"].is_null()));
}

/// A very long loop is stopped at the budget and said to be one; its process is gone.
#[test]
fn an_endless_check_is_stopped_within_its_budget() {
    let data = tmpdir();
    let dir = tmpdir();
    let file = dir.path().join("endless.wgsl");
    // lavapipe ends any loop after 65535 iterations, so each iteration is made long.
    let body = "        acc = fract(sin(acc * 12.9898 + f32(i)) * 43758.5453);\n".repeat(32);
    std::fs::write(&file, format!("fn rim_lighting(n: vec3f, v: vec3f, rim_color: vec3f, rim_power: f32) -> vec3f {{\n    var acc = dot(n, v);\n    for (var i = 0u; i < 4000000000u; i++) {{\n{body}    }}\n    return rim_color * acc;\n}}\n")).unwrap();
    let start = Instant::now();
    let out = exercise(data.path(), &["check", "rim_lighting", "--shader", text(&file), "--timeout", "2", "--json"]);
    let took = start.elapsed();
    assert_eq!(out.status.code(), Some(1));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["diagnosis"]["mistake"], "did not finish in 2 s");
    assert!(j["diagnosis"]["advice"].as_str().unwrap().starts_with("an endless or very long loop?"));
    // The budget plus the start of two processes, with room for a loaded machine.
    assert!(took < Duration::from_secs(30), "{took:?}");
    let out = exercise(data.path(), &["check", "rim_lighting", "--shader", text(&file), "--timeout", "2"]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("did not finish in 2 s: an endless or very long loop?"));
    let out = exercise(data.path(), &["check", "rim_lighting", "--shader", text(&file), "--timeout", "0"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("give seconds from 0.1 to 3600"));
}

#[test]
fn a_measurement_is_checked_from_a_params_file() {
    let data = tmpdir();
    let dir = tmpdir();
    let png = dir.path().join("blinn.png");
    let out = run_with(
        &["render", "--preset", "blinn-32", "--size", "32x24", "--out", text(&png)],
        &[],
        Duration::from_secs(120),
    );
    assert!(out.status.success());
    let out = exercise(data.path(), &["check", "blinn_exponent", "--params", text(&png)]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stdout));
    let out = exercise(data.path(), &["check", "attenuation_range_50", "--params", text(&png), "--json"]);
    assert_eq!(out.status.code(), Some(1), "no attenuation is not range 50");
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["checks"][0]["name"], "constant, linear, quadratic");
    assert_eq!(j["checks"][0]["passed"], false);
}
