//! Graded exercises on the software GPU: every reference solution and a differently written
//! one pass, a blank stub fails every check, and each catalogued mistake fails with its own
//! diagnosis — and without its detector, without it (one test per mistake).
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

use crate::common;
use shadelab::exercise::{self, Catalogue, Exercise, Grade, Grader, Kind};

fn catalogue() -> &'static Catalogue {
    static CATALOGUE: OnceLock<Catalogue> = OnceLock::new();
    CATALOGUE.get_or_init(|| Catalogue::builtin().unwrap())
}

/// One grader per exercise, shared by the tests (its inputs and mistakes' outputs are kept).
fn grader(name: &str) -> Arc<Mutex<Grader>> {
    static GRADERS: OnceLock<Mutex<HashMap<String, Arc<Mutex<Grader>>>>> = OnceLock::new();
    let mut all = GRADERS.get_or_init(Default::default).lock().unwrap();
    all.entry(name.to_owned())
        .or_insert_with(|| {
            let ctx = common::gpu();
            Arc::new(Mutex::new(Grader::new(&ctx.device, &ctx.queue, catalogue().get(name).unwrap()).unwrap()))
        })
        .clone()
}

fn code_exercises() -> impl Iterator<Item = (&'static Exercise, &'static exercise::CodeExercise)> {
    catalogue().exercises.iter().filter_map(|e| match &e.kind {
        Kind::Code(c) => Some((e, c)),
        Kind::Measure(_) => None,
    })
}

fn fixture(kind: &str, name: &str) -> String {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/exercises").join(kind).join(format!("{name}.wgsl"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn grade(name: &str, file: &str, text: &str) -> Grade {
    grader(name).lock().unwrap().grade(file, text).unwrap_or_else(|e| panic!("{name} {file}: {e}"))
}

/// The reference solutions (the built-in functions with their helpers inlined) and a version
/// of each written differently pass; the largest error over tolerance of each check is
/// printed (BENCHMARKS.md quotes them).
#[test]
fn every_reference_solution_and_a_differently_written_one_pass() {
    let mut count = 0;
    for (e, _) in code_exercises() {
        for kind in ["solutions", "alternatives"] {
            let g = grade(&e.name, kind, &fixture(kind, &e.name));
            assert!(g.passed, "{kind}/{}.wgsl:\n{}", e.name, exercise::text(&g));
            for c in &g.checks {
                assert!(c.pixels > 0 && c.max_error.0 <= c.tolerance.0, "{}", exercise::check_text(c));
                println!(
                    "{kind:12} {:22} {:32} pixels {:6} max error {:.2e} tolerance there {:.2e}",
                    e.name, c.name, c.pixels, c.max_error.0, c.tolerance.0
                );
            }
            count += 1;
        }
    }
    assert_eq!(count, 14, "seven code exercises, two files each");
}

/// `exercise start`'s stub compiles and fails every check, with no mistake named (a blank
/// function is not any of them).
#[test]
fn a_blank_stub_fails_every_check() {
    for (e, code) in code_exercises() {
        let stub = exercise::stub(e, code);
        let g = grade(&e.name, "stub.wgsl", &stub);
        for c in &g.checks {
            assert!(!c.passed, "{}: the stub passes '{}'", e.name, c.name);
            assert_eq!(c.non_finite, 0, "{}", exercise::check_text(c));
        }
        assert_eq!(g.diagnosis, None, "{}:\n{}", e.name, exercise::text(&g));
    }
}

/// A NaN in the student's term is reported as NaN: counted, shown in the example and written
/// as "NaN" in the JSON.
#[test]
fn nan_is_reported_as_such() {
    let code = match &catalogue().get("phong_specular").unwrap().kind {
        Kind::Code(c) => c.clone(),
        Kind::Measure(_) => unreachable!(),
    };
    let m = code.mistakes.iter().find(|m| m.name.starts_with("no max")).unwrap();
    let g = grade("phong_specular", "nan.wgsl", &m.wgsl);
    let c = g.checks.iter().find(|c| c.non_finite > 0).expect("a check with NaN");
    let example = c.example.as_ref().unwrap();
    assert!(example.yours.components()[0].is_nan(), "{example:?}");
    let json = serde_json::to_string(&g).unwrap();
    assert!(json.contains(r#""yours":"NaN""#), "{json}");
    let back: Grade = serde_json::from_str(&json).unwrap();
    assert!(back.checks.iter().any(|c| c.example.as_ref().is_some_and(|e| e.yours.components()[0].is_nan())));
    assert!(exercise::check_text(c).contains("NaN or infinite at"), "{}", exercise::check_text(c));
}

/// Grades mistake `mistake` of exercise `name`: it fails, and its diagnosis is its own; with
/// its detector left out of the catalogue it still fails and is no longer named (so the named
/// diagnosis came from that detector, not from another).
fn mistake_is_named(name: &str, mistake: &str) {
    let code = match &catalogue().get(name).unwrap().kind {
        Kind::Code(c) => c.clone(),
        Kind::Measure(_) => unreachable!(),
    };
    let (k, m) = code.mistakes.iter().enumerate().find(|(_, m)| m.name == mistake).unwrap();
    let g = grade(name, "mistake.wgsl", &m.wgsl);
    assert!(!g.passed, "{name}: mistake '{mistake}' passes");
    let named = g.diagnosis.as_ref().map(|d| d.mistake.as_str());
    assert_eq!(named, Some(mistake), "{name}:\n{}", exercise::text(&g));
    assert!(exercise::text(&g).contains(&m.advice), "the advice is shown");
    let shared = grader(name);
    let mut grader = shared.lock().unwrap();
    grader.left_out = Some(k);
    let without = grader.grade("mistake.wgsl", &m.wgsl);
    grader.left_out = None;
    let without = without.unwrap();
    assert!(!without.passed);
    let named = without.diagnosis.as_ref().map(|d| d.mistake.as_str());
    assert_ne!(named, Some(mistake), "{name}: still named without its detector");
}

macro_rules! mistake {
    ($test:ident, $exercise:literal, $mistake:literal) => {
        #[test]
        fn $test() {
            mistake_is_named($exercise, $mistake);
        }
    };
}

mod mistakes {
    use super::mistake_is_named;

    mistake!(phong_specular_reflect_l_n_for_reflect_l_n, "phong_specular", "reflect(l, n) for reflect(-l, n)");
    mistake!(phong_specular_dot_n_r_for_dot_v_r, "phong_specular", "dot(n, r) for dot(v, r)");
    mistake!(phong_specular_no_max_0_before_pow, "phong_specular", "no max(…, 0) before pow");
    mistake!(phong_specular_blinn_phong_s_n_h, "phong_specular", "Blinn-Phong's n·h");
    mistake!(phong_specular_no_pow_the_cosine_alone, "phong_specular", "no pow: the cosine alone");
    mistake!(blinn_phong_specular_l_v_for_the_halfway_vector, "blinn_phong_specular", "l - v for the halfway vector");
    mistake!(blinn_phong_specular_l_v_not_normalised, "blinn_phong_specular", "l + v not normalised");
    mistake!(blinn_phong_specular_dot_v_h_for_dot_n_h, "blinn_phong_specular", "dot(v, h) for dot(n, h)");
    mistake!(blinn_phong_specular_phong_s_v_r, "blinn_phong_specular", "Phong's v·r");
    mistake!(blinn_phong_specular_no_max_0_before_pow, "blinn_phong_specular", "no max(…, 0) before pow");
    mistake!(rim_lighting_1_n_v_not_clamped, "rim_lighting", "1 - n·v not clamped");
    mistake!(rim_lighting_n_v_for_1_n_v, "rim_lighting", "n·v for 1 - n·v");
    mistake!(rim_lighting_the_rim_colour_left_out, "rim_lighting", "the rim colour left out");
    mistake!(rim_lighting_times_r_for_to_the_power_r, "rim_lighting", "times r for to the power r");
    mistake!(rim_lighting_1_r_for_the_power, "rim_lighting", "1/r for the power");
    mistake!(cel_shading_floor_for_ceil, "cel_shading", "floor for ceil");
    mistake!(cel_shading_round_for_ceil, "cel_shading", "round for ceil");
    mistake!(cel_shading_not_divided_by_num, "cel_shading", "not divided by num");
    mistake!(cel_shading_num_1_bands, "cel_shading", "num - 1 bands");
    mistake!(cel_shading_the_cel_colour_left_out, "cel_shading", "the cel colour left out");
    mistake!(linear_to_srgb_pow_x_1_2_2_for_the_srgb_curve, "linear_to_srgb", "pow(x, 1/2.2) for the sRGB curve");
    mistake!(linear_to_srgb_no_linear_piece_near_black, "linear_to_srgb", "no linear piece near black");
    mistake!(linear_to_srgb_the_decode_for_the_encode, "linear_to_srgb", "the decode for the encode");
    mistake!(linear_to_srgb_gamma_applied_twice, "linear_to_srgb", "gamma applied twice");
    mistake!(linear_to_srgb_the_decode_s_threshold_0_04045, "linear_to_srgb", "the decode's threshold 0.04045");
    mistake!(srgb_to_linear_pow_x_2_2_for_the_srgb_curve, "srgb_to_linear", "pow(x, 2.2) for the sRGB curve");
    mistake!(srgb_to_linear_no_linear_piece_near_black, "srgb_to_linear", "no linear piece near black");
    mistake!(srgb_to_linear_the_encode_for_the_decode, "srgb_to_linear", "the encode for the decode");
    mistake!(srgb_to_linear_no_offset_pow_x_2_4, "srgb_to_linear", "no offset: pow(x, 2.4)");
    mistake!(srgb_to_linear_the_encode_s_threshold_0_0031308, "srgb_to_linear", "the encode's threshold 0.0031308");
    mistake!(attenuation_1_d_for_1_d2, "attenuation", "1/d for 1/d²");
    mistake!(attenuation_kc_kl_kq_in_the_wrong_order, "attenuation", "Kc, Kl, Kq in the wrong order");
    mistake!(attenuation_kq_d_for_kq_d2, "attenuation", "Kq·d for Kq·d²");
    mistake!(attenuation_linear_and_quadratic_swapped, "attenuation", "linear and quadratic swapped");
    mistake!(attenuation_0_with_no_attenuation, "attenuation", "0 with no attenuation");
}

/// Every code exercise has at least four mistakes, and each has a test above.
#[test]
fn every_mistake_has_its_test() {
    let listed = include_str!("exercise.rs");
    for (e, code) in code_exercises() {
        assert!(code.mistakes.len() >= 4, "{}", e.name);
        for m in &code.mistakes {
            let call = format!("\"{}\", \"{}\")", e.name, m.name);
            assert!(listed.contains(&call), "no test for {}: '{}'", e.name, m.name);
        }
    }
}

fn code(name: &str) -> exercise::CodeExercise {
    match &catalogue().get(name).unwrap().kind {
        Kind::Code(c) => c.clone(),
        Kind::Measure(_) => panic!("{name} is a measurement"),
    }
}

/// The file's rules, each broken once: the message is placed `FILE:LINE:COL` in the
/// student's file and says what is allowed.
#[test]
fn broken_rules_are_placed_in_the_students_file() {
    let phong = code("phong_specular");
    let err = |text: &str| exercise::student_set(&phong, "mine.wgsl", text).unwrap_err().to_string();
    let helper = "fn phong_specular(n: vec3f, l: vec3f, v: vec3f, shininess: f32) -> f32 {\n    return pow(phong_cosine(n, l, v), shininess);\n}\n";
    let e = err(helper);
    assert!(e.starts_with("mine.wgsl:2:16: `phong_cosine` is the built-in solution's own helper"), "{e}");
    let e = err("@compute @workgroup_size(1)\nfn main() {}\n");
    assert!(e.starts_with("mine.wgsl:1:1: attributes"), "{e}");
    let e = err("fn phong(n: vec3f) -> f32 { return 0.0; }\n");
    assert!(e.contains("the file must define `phong_specular`: `fn phong_specular(n: vec3f, l: vec3f, v: vec3f, shininess: f32) -> f32"), "{e}");
    let e = err("fn phong_specular(n: vec3f, l: vec3f, v: vec3f) -> f32 {\n    return 0.0;\n}\n");
    assert!(e.starts_with("mine.wgsl:1:4: the signature must be the built-in one's"), "{e}");
    let twice = "fn phong_specular(n: vec3f, l: vec3f, v: vec3f, s: f32) -> f32 { return 0.0; }\n\
                 fn phong_specular(n: vec3f, l: vec3f, v: vec3f, s: f32) -> f32 { return 1.0; }\n";
    assert!(err(twice).starts_with("mine.wgsl:2:4: `phong_specular` is defined more than once"), "{}", err(twice));
    let e = err("var<private> x: f32;\nfn phong_specular(n: vec3f, l: vec3f, v: vec3f, s: f32) -> f32 { return x; }\n");
    assert!(e.starts_with("mine.wgsl:1:1: `var` declarations are not allowed"), "{e}");
    // A compile error is placed at its line in the student's file, not in lecture.wgsl.
    let e = err(
        "// mine\n\nfn phong_specular(n: vec3f, l: vec3f, v: vec3f, s: f32) -> f32 {\n    let r = reflect(-l n);\n    return 0.0;\n}\n",
    );
    assert!(e.starts_with("mine.wgsl:4:"), "{e}");
    // A comment may name the helper; a parameter named differently is the same signature.
    let fine = "// not phong_cosine(n, l, v)\nfn phong_specular(normal: vec3f, l: vec3f, v: vec3f, e: f32) -> f32 { return 0.0; }\n";
    assert!(exercise::student_set(&phong, "mine.wgsl", fine).is_ok());
}

/// The module a student's function is compiled into does not hold the built-in function:
/// its body is blanked (lines kept), in the scene's shader and in the composite's.
#[test]
fn the_reference_solution_is_not_in_the_students_module() {
    let body = "return safe_pow(blinn_phong_cosine(n, l, v), shininess);";
    assert!(shadelab::gpu::LECTURE_WGSL.contains(body));
    let set = exercise::student_set(
        &code("blinn_phong_specular"),
        "mine.wgsl",
        &fixture("solutions", "blinn_phong_specular"),
    )
    .unwrap();
    for source in [set.render_source().source, set.composite_source().source] {
        assert!(!source.contains(body));
        assert_eq!(source.matches("fn blinn_phong_specular(").count(), 1, "only the student's");
    }
    // Blanking keeps every line: lecture.wgsl's own errors still point at the right line.
    let blanked = shadelab::gpu::without_function(shadelab::gpu::LECTURE_WGSL, "blinn_phong_specular");
    assert_eq!(blanked.lines().count(), shadelab::gpu::LECTURE_WGSL.lines().count());
}

/// The measurement exercises: the lecture's own answers pass, answers outside the stated
/// ranges fail, each range derived from the lecture's numbers.
#[test]
fn measurement_exercises_grade_the_controls() {
    let blinn = catalogue().get("blinn_exponent").unwrap();
    let Kind::Measure(m) = blinn.kind else { panic!() };
    let mut p = shadelab::presets::load("blinn-32").unwrap();
    for (e, pass) in [(16.0, true), (24.0, true), (32.0, true), (8.0, false), (64.0, false)] {
        p.specular.blinn_exponent = e;
        let g = exercise::grade_measure(blinn, m, &p).unwrap();
        assert_eq!(g.passed, pass, "Blinn-Phong {e}:\n{}", exercise::text(&g));
    }
    let range = catalogue().get("attenuation_range_50").unwrap();
    let Kind::Measure(m) = range.kind else { panic!() };
    let mut p = shadelab::presets::load("attenuation-klq").unwrap();
    let g = exercise::grade_measure(range, m, &p).unwrap();
    assert!(g.passed, "the lecture's Kc = 1, Kl = 0.09, Kq = 0.032:\n{}", exercise::text(&g));
    for (kc, kl, kq, why) in [
        (1.0, 0.14, 0.07, "row 32"),
        (1.0, 0.07, 0.017, "row 65"),
        (0.5, 0.09, 0.032, "Kc"),
        (1.0, 0.24, 0.0, "linear only"),
    ] {
        (p.attenuation.kc, p.attenuation.kl, p.attenuation.kq) = (kc, kl, kq);
        assert!(!exercise::grade_measure(range, m, &p).unwrap().passed, "{why} passes");
    }
    p = shadelab::presets::load("attenuation-klq").unwrap();
    p.attenuation.mode = shadelab::scene::AttenuationMode::Quadratic;
    assert!(!exercise::grade_measure(range, m, &p).unwrap().passed, "another mode passes");
}

/// Every catalogued mistake composes: a variant that did not would fail every grading.
#[test]
fn every_mistake_composes() {
    catalogue().check_mistakes().unwrap();
}
