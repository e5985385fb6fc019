#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use super::*;
use crate::presets::Preset;
use crate::scene::{AttenuationMode, Encode, Params, SpecularModel, TargetFormat, TextureFormat};

/// The lecture the steps teach (a copy of `shared/lecture/advanced-lighting.txt`).
const LECTURE_TEXT: &str = include_str!("../../assets/lecture/advanced-lighting.txt");

fn builtin() -> Lecture {
    load_any("advanced-lighting").unwrap_or_else(|e| panic!("{e}"))
}

fn views(scene: &StepScene) -> Vec<Params> {
    match scene {
        Preset::Single(p) => vec![(**p).clone()],
        Preset::Compare(c) => c.views.clone(),
    }
}

#[test]
fn the_builtin_lecture_loads_and_every_step_builds() {
    let lecture = builtin();
    assert_eq!(lecture.name, "advanced-lighting");
    assert_eq!(names().collect::<Vec<_>>(), ["advanced-lighting"]);
    assert!(lecture.steps.len() >= 15, "{}", lecture.steps.len());
    for (i, step) in lecture.steps.iter().enumerate() {
        assert!(step.params().is_ok(), "step {}", i + 1);
        assert!(!step.text.trim().is_empty() && !step.title.trim().is_empty(), "step {}", i + 1);
        assert!(step.plot.is_some(), "step {} brings no plot forward", i + 1);
        assert!(!step.highlight.is_empty(), "step {} marks no control", i + 1);
    }
    let list = lecture.list();
    assert_eq!(list.lines().count(), lecture.steps.len());
    assert!(list.starts_with("1\tPhong's cut-off at shininess 1\n"), "{list}");
    let e = lecture.step(0).unwrap_err().to_string();
    assert!(e.contains("steps 1 to"), "{e}");
    assert!(lecture.step(lecture.steps.len() + 1).is_err());
    assert_eq!(lecture.step(1).unwrap().title, lecture.steps[0].title);
}

/// Every "> " line of `steps` is the lecture's own words, and they come in the lecture's
/// order: each quote is found at or after the previous one. Returns the number of quotes.
fn check_quotes(steps: &[Step]) -> Result<usize, String> {
    let text = text::normalize(LECTURE_TEXT);
    let (mut cursor, mut count) = (0, 0);
    for (i, step) in steps.iter().enumerate() {
        for q in text::quotes(&step.text) {
            let Some(at) = text[cursor..].find(&q) else {
                let why = if text.contains(&q) { "out of the lecture's order" } else { "not in the lecture" };
                return Err(format!("step {} quotes {q:?}: {why}", i + 1));
            };
            cursor += at;
            count += 1;
        }
    }
    Ok(count)
}

#[test]
fn quotes_are_the_lectures_words_in_its_order() {
    let mut steps = builtin().steps;
    assert!(check_quotes(&steps).unwrap_or_else(|e| panic!("{e}")) >= 40);
    // The check can fail: two steps swapped, or a word changed.
    steps.swap(0, 4);
    assert!(check_quotes(&steps).unwrap_err().contains("out of the lecture's order"));
    let mut changed = builtin().steps;
    changed[0].text = changed[0].text.replace("quite nice", "very nice");
    assert!(check_quotes(&changed).unwrap_err().contains("step 1 quotes \"The Phong model looks very nice"));
}

/// The lecture's section headings, in order, as standalone lines of the text.
fn headings() -> Vec<(usize, &'static str)> {
    let sections = [
        "Blinn-Phong",
        "Rim Lighting",
        "Cel/Toon Shading",
        "Gamma Correction",
        "sRGB Textures",
        "Attenuation",
        "Summary",
    ];
    let lines: Vec<&str> = LECTURE_TEXT.lines().map(|l| l.trim().trim_end_matches('*')).collect();
    sections
        .iter()
        .map(|s| (lines.iter().position(|l| l == s).unwrap_or_else(|| panic!("no heading {s}")), *s))
        .collect()
}

/// The steps' sections are headings of the lecture, in its order, and each heading has a step.
fn check_sections(steps: &[Step]) -> Result<(), String> {
    let headings = headings();
    let mut order = Vec::new();
    for (i, s) in steps.iter().enumerate() {
        let at = headings.iter().position(|(_, h)| *h == s.section);
        order.push(at.ok_or_else(|| format!("step {}: '{}' is no heading of the lecture", i + 1, s.section))?);
    }
    if let Some(w) = order.windows(2).position(|w| w[0] > w[1]) {
        return Err(format!("step {} ({}) comes after a later section", w + 2, steps[w + 1].section));
    }
    match (0..headings.len()).find(|i| !order.contains(i)) {
        Some(i) => Err(format!("no step for {}", headings[i].1)),
        None => Ok(()),
    }
}

#[test]
fn steps_follow_the_lectures_sections_and_cover_each() {
    let headings = headings();
    assert!(headings.windows(2).all(|w| w[0].0 < w[1].0), "{headings:?}");
    let steps = builtin().steps;
    assert_eq!(check_sections(&steps), Ok(()));
    let mut swapped = steps.clone();
    swapped.swap(6, 4);
    assert!(check_sections(&swapped).unwrap_err().contains("comes after a later section"));
    let without_rim: Vec<Step> = steps.iter().filter(|s| s.section != "Rim Lighting").cloned().collect();
    assert_eq!(check_sections(&without_rim), Err("no step for Rim Lighting".into()));
}

/// What the issue asks the steps to show, found in the steps' scenes.
#[test]
fn the_steps_show_each_figure_of_the_lecture() {
    let lecture = builtin();
    let scenes: Vec<Vec<Params>> = lecture.steps.iter().map(|s| views(&s.params().unwrap())).collect();
    let any = |f: &dyn Fn(&[Params]) -> bool| scenes.iter().any(|v| f(v));
    let phong = |p: &Params, n: f64| p.specular.model == SpecularModel::Phong && p.specular.phong_exponent == n;
    let blinn = |p: &Params, n: f64| p.specular.model == SpecularModel::BlinnPhong && p.specular.blinn_exponent == n;
    assert!(any(&|v| v.len() == 1 && phong(&v[0], 1.0)), "Phong's cut-off at 1");
    assert!(any(&|v| v.len() == 2 && phong(&v[0], 1.0) && blinn(&v[1], 1.0)), "halfway vector");
    assert!(any(&|v| v.len() == 2 && phong(&v[0], 8.0) && blinn(&v[1], 32.0)), "Phong 8 | Blinn 32");
    assert!(any(&|v| v.len() == 2 && !v[0].rim.enabled && v[1].rim.enabled), "rim off | on");
    assert!(any(&|v| v.iter().map(|p| p.cel.bands).collect::<Vec<_>>() == [3, 5, 20] && v[0].cel.enabled));
    let shown = |p: &Params| p.lights[0].color[0];
    assert!(any(&|v| v.len() == 2 && shown(&v[0]) == 0.5 && shown(&v[1]) == 1.0 && v[0].output.encode == Encode::None));
    let twice = |p: &Params| p.output.encode == Encode::Pow && p.output.target == TargetFormat::Srgb;
    assert!(any(&|v| v.len() == 2 && !twice(&v[0]) && twice(&v[1])), "gamma applied twice");
    assert!(any(&|v| v.len() == 2 && v[0].output.encode == Encode::Pow && v[1].output.target == TargetFormat::Srgb));
    assert!(any(&|v| v.len() == 2
        && v[0].texture.format == TextureFormat::Unorm
        && v[1].texture.format == TextureFormat::Srgb));
    let grid = |v: &[Params]| {
        v.iter().map(|p| (p.output.encode, p.attenuation.mode)).collect::<Vec<_>>()
            == [
                (Encode::None, AttenuationMode::Linear),
                (Encode::None, AttenuationMode::Quadratic),
                (Encode::Pow, AttenuationMode::Linear),
                (Encode::Pow, AttenuationMode::Quadratic),
            ]
    };
    assert!(any(&grid), "gamma off/on × 1/d, 1/d²");
    assert!(any(&|v| v[0].attenuation.mode == AttenuationMode::ConstantLinearQuadratic));
    let klq = lecture.steps.iter().find(|s| s.title.contains("range table")).unwrap();
    let rows: Vec<Vec<f64>> = klq
        .text
        .lines()
        .filter_map(|l| l.strip_prefix('|'))
        .map(|l| l.trim_end_matches('|').split('|').filter_map(|c| c.trim().parse().ok()).collect::<Vec<f64>>())
        .filter(|r| r.len() == 4)
        .collect();
    assert_eq!(rows, crate::scene::RANGE_TABLE.map(|r| r.to_vec()));
    // The step the lead points at the specular-map slot.
    assert!(lecture.steps.iter().any(|s| s.title.contains("specular and normal maps")));
}

#[test]
fn every_character_of_the_steps_has_a_glyph_in_the_caption_font() {
    let font = crate::figure::font().unwrap();
    let mut missing = std::collections::BTreeSet::new();
    for step in builtin().steps {
        let plain: String = text::plain(&step.text).into_iter().map(|(t, _)| t).collect();
        missing.extend(step.title.chars().chain(plain.chars()).filter(|c| ab_glyph::Font::glyph_id(&font, *c).0 == 0));
    }
    assert!(missing.is_empty(), "no glyph for {missing:?}");
}

const ONE_STEP: &str = r#"(
    steps: [
        (
            title: "One",
            text: "text",
            preset: "phong-cutoff",
        ),
    ],
)"#;

fn error_of(text: &str) -> String {
    Lecture::from_ron("mine", "mine.ron", text).map(|_| ()).unwrap_err().to_string()
}

#[test]
fn syntax_errors_and_unknown_fields_name_file_line_and_column() {
    assert!(Lecture::from_ron("mine", "mine.ron", ONE_STEP).is_ok());
    // A missing comma after the title: line 4.
    let e = error_of(&ONE_STEP.replace(r#""One","#, r#""One""#));
    assert!(e.starts_with("mine.ron:5:13: "), "{e}");
    let e = error_of(&ONE_STEP.replace("title:", "titel:"));
    assert!(e.starts_with("mine.ron:4:13: ") && e.contains("titel"), "{e}");
    let e = error_of(&ONE_STEP.replace(r#""text""#, "3"));
    assert!(e.starts_with("mine.ron:5:18: "), "{e}");
    assert!(error_of("").starts_with("mine.ron:1:1: "));
    assert_eq!(error_of("(steps: [])"), "mine.ron: the lecture has no steps");
}

#[test]
fn bad_steps_are_named_by_number_and_title() {
    let with =
        |extra: &str| ONE_STEP.replace(r#"preset: "phong-cutoff","#, &format!(r#"preset: "phong-cutoff", {extra}"#));
    let cases = [
        (ONE_STEP.replace("phong-cutoff", "phong-cutof"), "unknown preset 'phong-cutof'"),
        (with(r#"patch: {"specular.phong": 2.0},"#), "unknown field 'phong'"),
        (with(r#"patch: {"specular.phong_exponent": -2.0},"#), "out of range"),
        (with(r#"patch: {"B.ambient": 0.5},"#), "view B, but 'phong-cutoff' is a single preset"),
        (with(r#"highlight: ["specular.exponent"],"#), "highlight 'specular.exponent': no field 'exponent'"),
        (with(r#"plot: "lobe","#), "unknown plot 'lobe'; allowed: lobes, rim_cel, transfer, attenuation"),
        (with("probes: [[800, 10]],"), "probe (800, 10) is outside the 800×600"),
        (with("camera: (fov_y: 500.0),"), "camera: camera.fov_y"),
    ];
    for (text, want) in cases {
        let e = error_of(&text);
        assert!(e.starts_with("mine.ron: step 1 'One': ") && e.contains(want), "{e}\nwanted {want}");
    }
    let compare = ONE_STEP.replace("phong-cutoff", "compare-phong-blinn");
    let e = error_of(&compare.replace("text\",", r#"text", patch: {"C.ambient": 0.5},"#));
    assert!(e.contains("view C, but 'compare-phong-blinn' has 2 views"), "{e}");
}

#[test]
fn patches_apply_to_every_view_then_to_one() {
    let text = ONE_STEP.replace("phong-cutoff", "compare-phong-blinn").replace(
        "text\",",
        r#"text", patch: {"ambient": 0.25, "B.ambient": 0.5, "A.rim.enabled": true}, camera: (distance: 4.0),"#,
    );
    let lecture = Lecture::from_ron("mine", "mine.ron", &text).unwrap();
    let v = views(&lecture.steps[0].params().unwrap());
    assert_eq!((v[0].ambient, v[1].ambient), (0.25, 0.5));
    assert!(v[0].rim.enabled && !v[1].rim.enabled);
    assert!(v.iter().all(|p| p.camera.distance == 4.0 && p.camera.fov_y == 45.0));
    assert_eq!(lecture.steps[0].first_view().unwrap(), v[0]);
}

#[test]
fn files_load_by_path_and_are_named_by_their_stem() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("my-lecture.ron");
    crate::files::write_bytes(&path, ONE_STEP.as_bytes()).unwrap();
    let lecture = load_any(path.to_str().unwrap()).unwrap();
    assert_eq!((lecture.name.as_str(), lecture.steps.len()), ("my-lecture", 1));
    crate::files::write_bytes(&path, b"(steps: [(title: \"x\"").unwrap();
    let e = load_any(path.to_str().unwrap()).unwrap_err().to_string();
    assert!(e.starts_with(&format!("{}:1:", path.display())), "{e}");
    let e = load_any("no-such-lecture").unwrap_err().to_string();
    assert!(e.contains("unknown lecture 'no-such-lecture'; built in: advanced-lighting"), "{e}");
    let e = load_any(dir.path().join("missing.ron").to_str().unwrap()).unwrap_err().to_string();
    assert!(e.contains("cannot read lecture file"), "{e}");
    let e = load_any(dir.path().to_str().unwrap()).unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
}

mod never_panics {
    use proptest::prelude::*;

    use super::*;

    const BUILTIN: &str = LECTURES[0].1;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

        /// Bytes replaced, deleted or inserted anywhere in the built-in lecture: loading
        /// returns a lecture or an error, never a panic.
        #[test]
        fn mutated_lectures_load_or_fail(edits in proptest::collection::vec((0usize..BUILTIN.len(), 0u8..3, any::<char>()), 1..6)) {
            let mut text = BUILTIN.to_owned();
            for (at, kind, c) in edits {
                let at = (0..=at.min(text.len())).rev().find(|i| text.is_char_boundary(*i)).unwrap_or(0);
                match kind {
                    0 => text.insert(at, c),
                    1 => { if at < text.len() { text.remove(at); } }
                    _ => text.truncate(at),
                }
            }
            let _ = Lecture::from_ron("fuzz", "fuzz.ron", &text);
        }

        /// Patches with any key (short, dotted, view letters, non-ASCII) and values both valid
        /// and broken, where the patch code splits keys and splices text.
        #[test]
        fn mutated_patches_load_or_fail(
            value in prop_oneof![
                Just("1.0".to_owned()), Just("true".to_owned()), Just("Phong".to_owned()),
                Just("(1.0, 2.0, 3.0)".to_owned()), Just("None".to_owned()), Just("[1]".to_owned()),
                "[-+(){}\\[\\],:.\"a-zA-Z0-9 ]{1,24}",
            ],
            key in "[A-Da-z_.0-9é]{0,20}",
        ) {
            let text = ONE_STEP.replace("text\",", &format!("text\", patch: {{{key:?}: {value}}},"));
            let _ = Lecture::from_ron("fuzz", "fuzz.ron", &text);
        }
    }
}

/// The README's example step is a step that loads.
#[test]
fn the_readme_example_step_loads() {
    let readme = include_str!("../../README.md");
    let section = &readme[readme.find("### Lecture mode").unwrap()..];
    let start = section.find("```ron\n").unwrap() + "```ron\n".len();
    let example = &section[start..start + section[start..].find("```\n").unwrap()];
    let lecture =
        Lecture::from_ron("readme", "README.md", &format!("(steps: [{example}])")).unwrap_or_else(|e| panic!("{e}"));
    let step = &lecture.steps[0];
    assert_eq!((step.plot, step.probes.len()), (Some(Plot::Lobes), 2));
    assert_eq!(step.first_view().unwrap().camera.distance, 4.0);
}

#[test]
fn the_window_starts_with_the_steps_scene_and_the_lecture() {
    // Step 2 is a patched single preset: the window gets the patched params.
    let start = WindowStart::at_step(builtin(), 2).unwrap();
    assert_eq!((start.params.ambient, start.params.diffuse), (0.0, false));
    assert_eq!(start.preset.as_deref(), Some("phong-cutoff"));
    let (lecture, index) = start.lecture.unwrap();
    assert_eq!((lecture.name.as_str(), index), ("advanced-lighting", 1));
    // Step 3 is a compare preset: view A, and the preset's name so the window opens the figure.
    let start = WindowStart::at_step(builtin(), 3).unwrap();
    assert_eq!(start.preset.as_deref(), Some("compare-phong-cutoff"));
    assert_eq!(start.params, builtin().steps[2].first_view().unwrap());
    let e = WindowStart::at_step(builtin(), 22).unwrap_err().to_string();
    assert!(e.contains("step 22 is out of range") && e.contains("steps 1 to 21"), "{e}");
}
