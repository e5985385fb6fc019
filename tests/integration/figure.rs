//! Compare figures: each part is the view's own render, split and
//! difference layouts, label chips, the `shadelab-compare` chunk and the `render` options.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::path::Path;
use std::process::{Command, Output};

use image::RgbaImage;
use shadelab::Params;
use shadelab::figure::{self, Comparison, DifferenceSpace, Layout};
use shadelab::presets::{self, Preset};

use crate::common;

fn compare_preset(name: &str) -> Comparison {
    match presets::load_any(name) {
        Ok(Preset::Compare(c)) => c,
        other => panic!("{name}: {other:?}"),
    }
}

fn crop(image: &RgbaImage, x: u32, y: u32, w: u32, h: u32) -> RgbaImage {
    image::imageops::crop_imm(image, x, y, w, h).to_image()
}

/// Each part of the figure equals `render_image` of its view at the part's size.
fn assert_parts_are_renders(comparison: &Comparison, width: u32, height: u32) {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let image = figure::render(comparison, width, height, &mut renderer).unwrap();
    assert_eq!(image.dimensions(), (width, height));
    let parts = comparison.parts(width, height);
    assert_eq!(parts.len(), comparison.views.len());
    for part in parts {
        let a = part.area;
        let alone = renderer.render_image(&comparison.views[part.view], a.width, a.height).unwrap();
        let got = crop(&image, a.x, a.y, a.width, a.height);
        assert!(got == alone, "{:?}: view {} at {:?} differs from its own render", comparison.layout, part.view, a);
    }
}

#[test]
fn side_by_side_parts_are_each_views_own_render() {
    // 301 = 101 + 100 + 100: the remainder pixel goes to the first part.
    assert_parts_are_renders(&compare_preset("compare-cel"), 301, 97);
}

#[test]
fn grid_parts_are_each_views_own_render() {
    assert_parts_are_renders(&compare_preset("compare-gamma-attenuation"), 201, 151);
}

#[test]
fn tiled_views_fall_back_to_render_image_and_agree() {
    let ctx = common::gpu();
    let comparison = compare_preset("compare-phong-blinn");
    let mut renderer = common::renderer(ctx);
    let one_submit = figure::render(&comparison, 160, 64, &mut renderer).unwrap();
    // Parts wider than the texture limit are rendered in tiles, one view at a time.
    renderer.max_tile = 48;
    let tiled = figure::render(&comparison, 160, 64, &mut renderer).unwrap();
    assert!(one_submit == tiled, "the tiled figure differs from the one-submit figure");
}

#[test]
fn split_shows_a_left_and_b_right_of_the_divider() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let comparison = Comparison { layout: Layout::Split, divider: 0.37, ..compare_preset("compare-rim") };
    let (w, h) = (160, 120);
    let image = figure::render(&comparison, w, h, &mut renderer).unwrap();
    let a = renderer.render_image(&comparison.views[0], w, h).unwrap();
    let b = renderer.render_image(&comparison.views[1], w, h).unwrap();
    let split = comparison.split_column(w);
    assert_eq!(split, 59);
    assert!(crop(&image, 0, 0, split, h) == crop(&a, 0, 0, split, h), "left of the divider is not view A");
    assert!(crop(&image, split, 0, w - split, h) == crop(&b, split, 0, w - split, h), "right is not view B");
    // The sides really differ there (the rim is on in B): the test can tell them apart.
    assert!(crop(&a, split, 0, w - split, h) != crop(&b, split, 0, w - split, h));
}

fn outside_legend(image: &RgbaImage) -> Vec<[u8; 4]> {
    let legend = figure::legend_rect(image.width(), image.height());
    image.enumerate_pixels().filter(|(x, y, _)| !legend.contains(*x, *y)).map(|(_, _, p)| p.0).collect()
}

#[test]
fn difference_of_a_view_with_itself_is_zero_and_of_two_views_is_not() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let zero = figure::HeatMap::default().color(0.0).0;
    for space in [DifferenceSpace::Linear, DifferenceSpace::Codes] {
        for name in ["gamma-on-quadratic", "rim"] {
            let p = presets::load(name).unwrap();
            let same = Comparison { difference: space, ..Comparison::new(vec![p.clone(), p], Layout::Difference) };
            let image = figure::render(&same, 120, 90, &mut renderer).unwrap();
            assert!(outside_legend(&image).iter().all(|p| *p == zero), "{name} {space:?}: |A − A| is not all zero");
        }
        let rim = compare_preset("compare-rim");
        let differ = Comparison { difference: space, layout: Layout::Difference, ..rim };
        let image = figure::render(&differ, 120, 90, &mut renderer).unwrap();
        let pixels = outside_legend(&image);
        let nonzero = pixels.iter().filter(|p| **p != zero).count();
        // The rim brightens the sphere's silhouette: a sizeable share of the pixels.
        assert!(nonzero > pixels.len() / 20, "{space:?}: only {nonzero} of {} pixels differ", pixels.len());
    }
}

#[test]
fn difference_in_linear_light_decodes_each_views_codes() {
    // Code 128 under gamma off is 128/255; under pow(1/2.2) it is (128/255)^2.2; under an
    // sRGB target and no encode it is the sRGB decode.
    let off = presets::load("gamma-off-linear").unwrap().output;
    let on = presets::load("gamma-on-linear").unwrap().output;
    let x = 128.0 / 255.0;
    assert_eq!(figure::code_to_linear(128, &off), x);
    assert!((figure::code_to_linear(128, &on) - f64::powf(x, 2.2)).abs() < 1e-12);
    let srgb_target = shadelab::scene::Output {
        encode: shadelab::scene::Encode::None,
        target: shadelab::scene::TargetFormat::Srgb,
        gamma: 2.2,
    };
    assert_eq!(figure::code_to_linear(128, &srgb_target), shadelab::shading::srgb_to_linear(x));
}

#[test]
fn labels_change_only_the_chip_areas() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    for (name, layout) in [("compare-phong-blinn", Layout::SideBySide), ("compare-gamma-attenuation", Layout::Grid)] {
        let plain = Comparison { layout, ..compare_preset(name) };
        let labelled = Comparison { labels: true, ..plain.clone() };
        let (w, h) = (320, 200);
        let a = figure::render(&plain, w, h, &mut renderer).unwrap();
        let b = figure::render(&labelled, w, h, &mut renderer).unwrap();
        let parts = plain.parts(w, h);
        let mut changed = vec![0; parts.len()];
        for (x, y, p) in b.enumerate_pixels() {
            if p == a.get_pixel(x, y) {
                continue;
            }
            let i = parts.iter().position(|q| q.area.contains(x, y)).unwrap();
            let area = parts[i].area;
            // A chip sits at its part's top-left: in the top third and the left 90 %.
            assert!(y - area.y < area.height / 3 && x - area.x < area.width * 9 / 10, "{name}: ({x}, {y}) changed");
            changed[i] += 1;
        }
        assert!(changed.iter().all(|c| *c > 100), "{name}: a part has no chip: {changed:?}");
    }
}

#[test]
fn the_compare_chunk_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("figure.png");
    let comparison = Comparison {
        divider: 0.25,
        difference: DifferenceSpace::Codes,
        labels: true,
        ..compare_preset("compare-gamma-attenuation")
    };
    let image = RgbaImage::new(4, 3);
    shadelab::export::write_figure_png(&path, &image, &comparison).unwrap();
    assert_eq!(shadelab::export::read_png_compare(&path).unwrap(), Some(comparison.clone()));
    // Readers of one view still get view A.
    assert_eq!(shadelab::export::read_png_params(&path).unwrap(), comparison.views[0]);
    let single = dir.path().join("single.png");
    shadelab::export::write_png(&single, &image, Some(&Params::default())).unwrap();
    assert_eq!(shadelab::export::read_png_compare(&single).unwrap(), None);
}

fn shadelab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shadelab")).args(args).output().expect("run shadelab")
}

fn text(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn cli_renders_every_compare_preset_with_its_chunk() {
    let dir = tempfile::tempdir().unwrap();
    for name in presets::compare_names() {
        let out = dir.path().join(format!("{name}.png"));
        let run = shadelab(&["render", "--preset", name, "--size", "96x64", "--labels", "--out", text(&out)]);
        assert!(run.status.success(), "{name}: {}", String::from_utf8_lossy(&run.stderr));
        let embedded = shadelab::export::read_png_compare(&out).unwrap().unwrap();
        assert_eq!(embedded, Comparison { labels: true, ..compare_preset(name) }, "{name}");
        assert_eq!(image::open(&out).unwrap().to_rgba8().dimensions(), (96, 64));
    }
}

#[test]
fn cli_figure_parts_equal_render_and_a_figure_png_re_renders_itself() {
    let dir = tempfile::tempdir().unwrap();
    let (fig, a, again) = (dir.path().join("fig.png"), dir.path().join("a.png"), dir.path().join("again.png"));
    let run = shadelab(&[
        "render",
        "--preset",
        "phong-8",
        "--compare",
        "blinn-32",
        "--layout",
        "side-by-side",
        "--size",
        "201x80",
        "--out",
        text(&fig),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let run = shadelab(&["render", "--preset", "phong-8", "--size", "101x80", "--out", text(&a)]);
    assert!(run.status.success());
    let figure = image::open(&fig).unwrap().to_rgba8();
    assert!(crop(&figure, 0, 0, 101, 80) == image::open(&a).unwrap().to_rgba8(), "part A is not `render` of A");
    let run = shadelab(&["render", "--params", text(&fig), "--size", "201x80", "--out", text(&again)]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(image::open(&again).unwrap().to_rgba8() == figure, "the figure PNG did not re-render its figure");
}

#[test]
fn cli_refuses_bad_figures_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never.png");
    let o = text(&out);
    let cases: &[(&[&str], &str)] = &[
        (
            &["--preset", "rim", "--compare", "cel-3", "--compare", "cel-5", "--layout", "split"],
            "split takes exactly 2 views; got 3",
        ),
        (&["--preset", "rim", "--compare", "cel-3", "--layout", "grid"], "grid takes 3 or 4"),
        (&["--preset", "compare-cel", "--layout", "difference"], "difference takes exactly 2 views; got 3"),
        (
            &["--preset", "rim", "--compare", "cel-3", "--layout", "split", "--divider", "1"],
            "divider = 1 is out of range",
        ),
        // The layout is checked before any view is read.
        (&["--preset", "rim", "--compare", "cel-3", "--compare", "nope", "--layout", "split"], "split takes exactly 2"),
        (&["--preset", "rim", "--compare", "nope"], "--compare 'nope' is neither a preset nor a readable file"),
        (&["--preset", "rim", "--compare", "compare-cel"], "compare preset"),
        (&["--preset", "rim", "--layout", "split"], "--layout needs --compare or a compare preset"),
        (&["--preset", "compare-rim", "--reference"], "--reference renders one view"),
        (&["--preset", "compare-rim", "--compare", "rim"], "--compare cannot add views"),
        (&["--preset", "compare-cel", "--size", "2x10"], "too small"),
    ];
    for (args, message) in cases {
        let mut all = vec!["render", "--out", o];
        all.extend_from_slice(args);
        let run = shadelab(&all);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains(message) && stderr.lines().count() == 1, "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} wrote a file");
    }
    let run = shadelab(&["render", "--preset", "rim", "--compare", "nope", "--out", o]);
    assert!(String::from_utf8_lossy(&run.stderr).contains("presets: default, phong-cutoff"));
    // The window opens compare presets (tests/integration/compare_app.rs); an unknown name is
    // refused before it opens, listing the compare presets too.
    let run = shadelab(&["--preset", "compare-nope"]);
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("compare-phong-blinn"));
}

/// ꟻLIP (`--difference flip`): a view against itself is 0 everywhere (the magma colour of
/// 0 outside the bar and the mean's chip); gamma off against on is not where they differ.
#[test]
fn flip_of_a_view_with_itself_is_zero_and_of_gamma_off_and_on_is_not() {
    let ctx = common::gpu();
    let mut renderer = common::renderer(ctx);
    let zero = figure::magma_color(0.0).0;
    let (w, h) = (160, 120);
    // The mean's chip sits at the bottom left: the bottom fifth is left out.
    let map = |image: &RgbaImage| -> Vec<[u8; 4]> {
        let legend = figure::legend_rect(w, h);
        image
            .enumerate_pixels()
            .filter(|(x, y, _)| !legend.contains(*x, *y) && *y < h * 4 / 5)
            .map(|(_, _, p)| p.0)
            .collect()
    };
    for name in ["gamma-off-linear", "rim"] {
        let p = presets::load(name).unwrap();
        let same =
            Comparison { difference: DifferenceSpace::Flip, ..Comparison::new(vec![p.clone(), p], Layout::Difference) };
        let image = figure::render(&same, w, h, &mut renderer).unwrap();
        assert!(map(&image).iter().all(|p| *p == zero), "{name}: FLIP of A against A is not all zero");
    }
    let (off, on) = (presets::load("gamma-off-linear").unwrap(), presets::load("gamma-on-linear").unwrap());
    let differ = Comparison {
        difference: DifferenceSpace::Flip,
        ..Comparison::new(vec![off.clone(), on.clone()], Layout::Difference)
    };
    let image = figure::render(&differ, w, h, &mut renderer).unwrap();
    let (a, b) = (renderer.render_image(&off, w, h).unwrap(), renderer.render_image(&on, w, h).unwrap());
    let flip = figure::flip_map(&a, &b).unwrap();
    println!("FLIP gamma off vs on at {w}×{h}: mean {:.4}", flip.mean);
    // Where the codes differ by more than 8, ꟻLIP sees it (gamma brightens the whole sphere).
    let legend = figure::legend_rect(w, h);
    let (mut differing, mut seen) = (0, 0);
    for (x, y, p) in a.enumerate_pixels() {
        let q = b.get_pixel(x, y);
        if legend.contains(x, y) || y >= h * 4 / 5 || (0..3).all(|k| p[k].abs_diff(q[k]) <= 8) {
            continue;
        }
        differing += 1;
        seen += usize::from(flip.values[(y * w + x) as usize] > 0.05 && image.get_pixel(x, y).0 != zero);
    }
    assert!(differing > 1000, "the views hardly differ ({differing} pixels): the test would see nothing");
    assert!(seen * 10 >= differing * 9, "FLIP sees only {seen} of {differing} differing pixels");
    assert!(flip.mean > 0.05, "mean FLIP {}", flip.mean);
}

#[test]
fn cli_difference_flip_writes_the_flip_map() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("flip.png");
    let args = ["render", "--preset", "gamma-off-linear", "--compare", "gamma-on-linear", "--layout", "difference"];
    let run = shadelab(&[&args[..], &["--difference", "flip", "--size", "96x64", "--out", text(&out)]].concat());
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let embedded = shadelab::export::read_png_compare(&out).unwrap().unwrap();
    assert_eq!(embedded.difference, DifferenceSpace::Flip);
    let image = image::open(&out).unwrap().to_rgba8();
    let mut renderer = common::renderer(common::gpu());
    assert!(
        image == figure::render(&embedded, 96, 64, &mut renderer).unwrap(),
        "the CLI's map is not figure::render's"
    );
    let magma = |p: &[u8; 4]| (0..=255).any(|i| figure::magma_color(f64::from(i) / 255.0).0 == *p);
    let legend = figure::legend_rect(96, 64);
    let outside: Vec<[u8; 4]> =
        image.enumerate_pixels().filter(|(x, y, _)| !legend.contains(*x, *y) && *y < 40).map(|(_, _, p)| p.0).collect();
    assert!(outside.iter().all(magma), "a pixel of the map is not a magma colour");
    assert!(outside.iter().any(|p| *p != figure::magma_color(0.0).0), "the map is all zero");
}
