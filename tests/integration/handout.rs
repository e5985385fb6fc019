//! `shadelab handout`: the lecture as a PDF, read back with poppler's tools (pdfinfo,
//! pdftotext, pdfimages, pdffonts; scripts/system-packages installs them for the tests):
//! one page per chosen step in order, each step's title and its plot's title in the text
//! layer, the images at their print resolution, the fonts embedded; bad input refused in
//! one line before any rendering.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Command;

use shadelab::gpu::Renderer;
use shadelab::handout::{self, Options, Paper};
use shadelab::lecture;

use crate::common;

/// A poppler tool's standard output; the test fails naming the package if it is missing.
pub(crate) fn poppler(tool: &str, args: &[&str]) -> String {
    let out = Command::new(tool)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{tool} (poppler-utils, scripts/system-packages test): {e}"));
    assert!(out.status.success(), "{tool} {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn pages(pdf: &Path) -> usize {
    let info = poppler("pdfinfo", &[pdf.to_str().unwrap()]);
    let line = info.lines().find(|l| l.starts_with("Pages:")).expect("pdfinfo names the page count");
    line["Pages:".len()..].trim().parse().unwrap()
}

/// Page `n`'s text (from 1), whitespace runs as one space: a title wrapped over two lines
/// reads as one.
fn page_text(pdf: &Path, n: usize) -> String {
    let n = n.to_string();
    let text = poppler("pdftotext", &["-f", &n, "-l", &n, pdf.to_str().unwrap(), "-"]);
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn one_space(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The plot's title a step's page carries (the plot is drawn as text and paths).
fn plot_title(lecture: &lecture::Lecture, number: usize) -> Option<String> {
    let step = lecture.step(number).unwrap();
    let kind = step.plot?;
    let views = [step.first_view().unwrap()];
    let input = shadelab::plot::PlotInput { views: &views, labels: &[], probes: &[], log_distance: false };
    Some(shadelab::plot::build_for_file(kind, &input).title)
}

/// Checks that page `page` of `pages` is step `number`'s: its title, its "Step N of M" line,
/// its plot, and the footer's lecture name and page number.
fn assert_page_is_step(pdf: &Path, (page, pages): (usize, usize), lecture: &lecture::Lecture, number: usize) {
    let text = page_text(pdf, page);
    let step = lecture.step(number).unwrap();
    let header = format!("Step {number} of {}", lecture.steps.len());
    assert!(text.contains(&header), "page {page} should be step {number} ({header}): {text}");
    assert!(text.contains(&one_space(&step.title)), "page {page}: step {number}'s title {:?} in {text}", step.title);
    if let Some(title) = plot_title(lecture, number) {
        assert!(text.contains(&one_space(&title)), "page {page}: the plot's title {title:?} in {text}");
    }
    // pdftotext spaces "1 / 21" as it likes: compared without spaces.
    let footer = format!("{}{page}/{pages}", lecture.name);
    assert!(text.replace(' ', "").ends_with(&footer), "page {page}: footer {footer:?} in {text}");
}

#[test]
fn the_whole_lecture_is_one_page_per_step() {
    let lecture = lecture::load_any("advanced-lighting").unwrap();
    let ctx = common::gpu();
    let mut renderer = Renderer::new(&ctx.device, &ctx.queue).unwrap();
    let all: Vec<usize> = (1..=lecture.steps.len()).collect();
    // The page count and the text layer do not depend on the images' resolution: a low one
    // keeps the whole lecture fast (the print resolution is the next test's).
    let options = Options { paper: Paper::Letter, dpi: 24.0 };
    let bytes = handout::handout(&lecture, &all, &options, &mut renderer).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let pdf = dir.path().join("advanced-lighting.pdf");
    std::fs::write(&pdf, &bytes).unwrap();
    assert_eq!(pages(&pdf), lecture.steps.len(), "one page per step");
    for number in all {
        assert_page_is_step(&pdf, (number, lecture.steps.len()), &lecture, number);
    }
    let info = poppler("pdfinfo", &[pdf.to_str().unwrap()]);
    assert!(info.contains("612 x 792 pts"), "letter paper: {info}");
}

#[test]
fn chosen_steps_at_print_resolution() {
    let dir = tempfile::tempdir().unwrap();
    let pdf = dir.path().join("steps.pdf");
    let out = super::cli::shadelab(&["handout", "--steps", "1-3,5", "--out", pdf.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lecture = lecture::load_any("advanced-lighting").unwrap();
    assert_eq!(pages(&pdf), 4);
    for (page, number) in [1, 2, 3, 5].into_iter().enumerate() {
        assert_page_is_step(&pdf, (page + 1, 4), &lecture, number);
    }
    // Quotes, prose and code of step 3 are text too.
    let text = page_text(&pdf, 3);
    assert!(text.contains("Blinn-Phong shading model was introduced by James F. Blinn"), "{text}");
    assert!(text.contains("vec3 halfwayDir = normalize(lightDir + viewDir);"), "{text}");
    assert!(poppler("pdfinfo", &[pdf.to_str().unwrap()]).contains("595.28 x 841.89 pts"), "A4 by default");
    // One image per page, each at 200 dpi of its printed size (5 × 3.75 in).
    let (w, h) = handout::image_pixels(200.0);
    assert_eq!((w, h), (1000, 750));
    let list = poppler("pdfimages", &["-list", pdf.to_str().unwrap()]);
    let images: Vec<(usize, u32, u32)> = list
        .lines()
        .skip(2)
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            (f[0].parse().unwrap(), f[3].parse().unwrap(), f[4].parse().unwrap())
        })
        .collect();
    assert_eq!(images, [(1, w, h), (2, w, h), (3, w, h), (4, w, h)], "{list}");
    // egui's two fonts, embedded (subset).
    let fonts = poppler("pdffonts", &[pdf.to_str().unwrap()]);
    for name in ["Ubuntu-Light", "Hack-Regular"] {
        let line = fonts.lines().find(|l| l.contains(name)).unwrap_or_else(|| panic!("{name} in {fonts}"));
        assert!(line.split_whitespace().rev().nth(3) == Some("yes"), "{name} embedded: {line}");
    }
}

#[test]
fn bad_input_is_one_line_before_any_rendering() {
    let dir = tempfile::tempdir().unwrap();
    let pdf = dir.path().join("x.pdf");
    let pdf = pdf.to_str().unwrap();
    let cases: [(&[&str], &str); 8] = [
        (&["--steps", "0"], "--steps 0: steps are numbered from 1"),
        (&["--steps", "5-3"], "--steps 5-3: the range 5-3 goes down (write 3-5)"),
        (&["--steps", "30"], "--steps 30: step 30 is past the last step"),
        (&["--steps", "one"], "--steps one: \"one\" is not a step number"),
        (&["--paper", "a5"], "--paper a5: not a paper size; allowed: a4, letter"),
        (&["--out", "x.png"], "--out x.png must name a .pdf file"),
        (&["--out", "/nonexistent-folder/x.pdf"], "--out:"),
        (&["no-such-lecture"], "no-such-lecture"),
    ];
    for (args, expected) in cases {
        let mut all = vec!["handout"];
        all.extend_from_slice(args);
        if !args.contains(&"--out") {
            all.extend_from_slice(&["--out", pdf]);
        }
        let out = super::cli::shadelab(&all);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{all:?} should fail");
        assert!(stderr.contains(expected), "{all:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{all:?}: one line: {stderr}");
        assert!(!Path::new(pdf).exists(), "{all:?}: nothing written");
    }
}
