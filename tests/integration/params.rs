//! Invalid parameter files and values: each rejected with a message naming the problem.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use shadelab::Params;

fn err(text: &str) -> String {
    match Params::from_ron(text) {
        Ok(_) => panic!("accepted: {text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn out_of_range_names_field_value_and_range() {
    let e = err("(specular: (phong_exponent: 0.1))");
    assert!(e.contains("specular.phong_exponent = 0.1") && e.contains("0.5 to 4096"), "{e}");
    let e = err("(cel: (bands: 0))");
    assert!(e.contains("cel.bands = 0") && e.contains("1 to 64"), "{e}");
    let e = err("(output: (gamma: 7.0))");
    assert!(e.contains("output.gamma = 7") && e.contains("1 to 3"), "{e}");
    let e = err("(lights: [])");
    assert!(e.contains("lights (count) = 0") && e.contains("1 to 8"), "{e}");
    let e = err("(camera: (pitch: 95.0))");
    assert!(e.contains("camera.pitch"), "{e}");
    let e = err("(lights: [(position: (0.0, 1e9, 0.0))])");
    assert!(e.contains("lights[0].position[1]"), "{e}");
}

#[test]
fn not_finite_is_rejected() {
    let e = err("(ambient: NaN)");
    assert!(e.contains("ambient = NaN is not a finite number"), "{e}");
    let e = err("(rim: (power: inf))");
    assert!(e.contains("rim.power = inf is not a finite number"), "{e}");
}

#[test]
fn malformed_unknown_empty_and_wrong_types() {
    assert!(err("").contains("empty"));
    assert!(err("   \n").contains("empty"));
    let e = err("(specular: (shinyness: 3.0))");
    assert!(e.contains("shinyness"), "unknown field not named: {e}");
    let e = err("(ambient: \"bright\")");
    assert!(e.contains("not a valid params file"), "{e}");
    let e = err("(specular: (model: Cook))");
    assert!(e.contains("Cook"), "{e}");
    let e = err("(((");
    assert!(e.contains("not a valid params file"), "{e}");
    let huge = format!("({})", " ".repeat(2 << 20));
    assert!(err(&huge).contains("at most"));
    let e = err("(camera: (near: 5.0, far: 2.0))");
    assert!(e.contains("camera.near (5) must be less than camera.far (2)"), "{e}");
}

#[test]
fn a_partial_file_fills_in_defaults() {
    let p = Params::from_ron("(ambient: 0.2)").expect("valid");
    assert_eq!(p.ambient, 0.2);
    assert_eq!(p.specular, Params::default().specular);
}

#[test]
fn load_names_the_file() {
    let guard = tempfile::tempdir().expect("tmp");
    let dir = guard.path();
    let path = dir.join("bad.ron");
    std::fs::write(&path, "(ambient: -1.0)").expect("write");
    let e = Params::load(&path).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("bad.ron") && e.contains("ambient = -1"), "{e}");
    let e = Params::load(&dir.join("missing.ron")).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("missing.ron"), "{e}");
}
