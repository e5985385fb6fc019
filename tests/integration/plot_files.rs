//! `shadelab plot` and the plot files: the SVG parses, every curve's points are the f64
//! formula of `shading` at their x (within 1e-6 of the axis range), text is text, and bad
//! input is refused with one line.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use glam::DVec3;
use shadelab::plot::{self, PlotInput, PlotKind};
use shadelab::scene::AttenuationMode;
use shadelab::{Params, presets, shading};

use crate::cli::{shadelab, tmpdir};

/// Points further from their formula's graph than this fraction of the axes' ranges fail.
const TOLERANCE: f64 = 1e-6;

/// The lobe plot's view direction at θ degrees from r = n = l (the test's own set-up).
fn view(deg: f64) -> DVec3 {
    let t = deg.to_radians();
    DVec3::new(t.sin(), 0.0, t.cos())
}

/// v at n·v = x.
fn at_n_dot_v(x: f64) -> DVec3 {
    DVec3::new((1.0 - x * x).max(0.0).sqrt(), 0.0, x)
}

/// The formula a curve of `p` named `name` plots, at its x; `None` for a name this test
/// does not know (it fails: every curve must be checked).
fn formula<'a>(p: &'a Params, name: &str, log: bool) -> Option<Box<dyn Fn(f64) -> f64 + 'a>> {
    let name = name.split_once(": ").map_or(name, |(_, n)| n);
    let (s, g, a) = (&p.specular, p.output.gamma, &p.attenuation);
    let distance = move |x: f64| if log { 10f64.powf(x) } else { x };
    let law =
        move |mode: AttenuationMode| move |x: f64| shading::attenuation(mode, distance(x), a.kc, a.kl, a.kq).min(1.0);
    let laws = [
        ("1/d", AttenuationMode::Linear),
        ("1/d²", AttenuationMode::Quadratic),
        ("Kc-Kl-Kq", AttenuationMode::ConstantLinearQuadratic),
    ];
    for (law_name, mode) in laws {
        let f = law(mode);
        if name == law_name || name == format!("{law_name}, linear light") {
            return Some(Box::new(f));
        }
        if name == format!("{law_name} seen ^{g:.1}") {
            return Some(Box::new(move |x| shading::gamma_decode(f(x), g)));
        }
        if name == format!("{law_name}, as seen") {
            return Some(Box::new(move |x| {
                shading::gamma_decode(shading::encode_output(DVec3::splat(f(x)), p.output.encode, g).x, g)
            }));
        }
    }
    let f: Box<dyn Fn(f64) -> f64 + 'a> = match name {
        n if n == format!("Phong {}", shadelab::error::compact(s.phong_exponent)) => {
            Box::new(move |x| shading::phong_specular(DVec3::Z, DVec3::Z, view(x), s.phong_exponent))
        }
        n if n == format!("Blinn-Phong {}", shadelab::error::compact(s.blinn_exponent)) => {
            Box::new(move |x| shading::blinn_phong_specular(DVec3::Z, DVec3::Z, view(x), s.blinn_exponent))
        }
        n if n.starts_with("rim r = ") => {
            Box::new(move |x| shading::rim_lighting(DVec3::Z, at_n_dot_v(x), DVec3::ONE, p.rim.power).x)
        }
        n if n.starts_with("cel num = ") => {
            Box::new(move |x| shading::cel_shading(DVec3::Z, at_n_dot_v(x), DVec3::ONE, f64::from(p.cel.bands)).x)
        }
        "linear" => Box::new(|x| x),
        "exact sRGB" => Box::new(shading::linear_to_srgb),
        "seen" => {
            Box::new(move |x| shading::gamma_decode(shading::encode_output(DVec3::splat(x), p.output.encode, g).x, g))
        }
        "no encode" => Box::new(|x| x),
        n if n == format!("monitor x^{g:.2}") => Box::new(move |x| shading::gamma_decode(x, g)),
        n if n == format!("pow(x, 1/{g:.2})") => Box::new(move |x| shading::gamma_encode(x, g)),
        _ => return None,
    };
    Some(f)
}

/// Checks every curve of an SVG plot of `views` against its formula; returns how many
/// curves and the worst error (as a fraction of the y range).
fn check_curves(svg: &str, views: &[Params], log: bool) -> (usize, f64) {
    let doc = roxmltree::Document::parse(svg).expect("the SVG parses");
    let area = doc.descendants().find(|n| n.attribute("class") == Some("plot-area")).expect("a plot area");
    let num = |n: roxmltree::Node<'_, '_>, a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
    let (ax, ay, aw, ah) = (num(area, "x"), num(area, "y"), num(area, "width"), num(area, "height"));
    let range = |a: &str| -> [f64; 2] {
        let v: Vec<f64> = area.attribute(a).unwrap().split(' ').map(|s| s.parse().unwrap()).collect();
        [v[0], v[1]]
    };
    let (xr, yr) = (range("data-x-range"), range("data-y-range"));
    let (mut curves, mut worst) = (0, 0.0f64);
    for line in doc.descendants().filter(|n| n.has_tag_name("polyline")) {
        let class = line.attribute("class").unwrap();
        if matches!(class, "grid" | "key") || class.contains("light ") || class.contains("cut-off") {
            continue;
        }
        // "B: …" is view B's curve; without a letter, the only view's.
        let view = class.split_once(": ").map_or(0, |(l, _)| (l.as_bytes()[0] - b'A') as usize);
        let class = class.trim_start_matches(|c: char| !c.is_alphanumeric() && c != '1');
        let class = class.trim_end_matches(" (no view attenuates)");
        let f = formula(&views[view], class, log).unwrap_or_else(|| panic!("no formula for the curve '{class}'"));
        for pair in line.attribute("points").unwrap().split(' ') {
            let (px, py) = pair.split_once(',').unwrap();
            let (px, py): (f64, f64) = (px.parse().unwrap(), py.parse().unwrap());
            let x = xr[0] + (px - ax) / aw * (xr[1] - xr[0]);
            let y = yr[0] + (1.0 - (py - ay) / ah) * (yr[1] - yr[0]);
            // Within 1e-6 of the axes' ranges of the formula's graph: at a step (the cel
            // staircase's at 0) a point's x, as written, may lie a hair to its other side.
            let dx = TOLERANCE * (xr[1] - xr[0]);
            let err = [x - dx, x, x + dx]
                .map(|x| (y - f(x)).abs() / (yr[1] - yr[0]))
                .into_iter()
                .fold(f64::INFINITY, f64::min);
            assert!(err <= TOLERANCE, "curve '{class}' at x = {x}: {y} in the SVG, {} by the formula", f(x));
            worst = worst.max(err);
        }
        curves += 1;
    }
    (curves, worst)
}

fn svg_of(kind: PlotKind, views: &[Params], log: bool) -> String {
    let input = PlotInput { views, labels: &[], probes: &[], log_distance: log };
    plot::svg::svg(&plot::layout(&plot::build(kind, &input), 640.0, 400.0))
}

#[test]
fn every_curve_of_every_plot_is_its_formula() {
    let single = vec![Params::default()];
    let compare = |name: &str| match presets::load_any(name).unwrap() {
        presets::Preset::Compare(c) => c.views,
        presets::Preset::Single(p) => vec![*p],
    };
    let cases: Vec<(PlotKind, Vec<Params>, bool)> = vec![
        (PlotKind::Lobes, single.clone(), false),
        (PlotKind::RimCel, single.clone(), false),
        (PlotKind::Transfer, single.clone(), false),
        (PlotKind::Attenuation, single.clone(), false),
        (PlotKind::Attenuation, single.clone(), true),
        (PlotKind::Lobes, compare("compare-phong-blinn"), false),
        (PlotKind::RimCel, compare("compare-cel"), false),
        (PlotKind::Transfer, compare("compare-gamma-attenuation"), false),
        (PlotKind::Attenuation, compare("compare-gamma-attenuation"), false),
    ];
    for (kind, views, log) in cases {
        let (curves, worst) = check_curves(&svg_of(kind, &views, log), &views, log);
        println!(
            "{} ({} views, log {log}): {curves} curves, worst {worst:.2e} of the y range",
            kind.cli_name(),
            views.len()
        );
        assert!(curves >= 1, "{} drew no curve", kind.cli_name());
    }
}

#[test]
fn text_is_text_and_names_the_axes_and_the_key() {
    let views = vec![Params::default()];
    for kind in PlotKind::ALL {
        let input = PlotInput { views: &views, labels: &[], probes: &[], log_distance: false };
        let built = plot::build(kind, &input);
        let svg = plot::svg::svg(&plot::layout(&built, 640.0, 400.0));
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let texts: Vec<&str> = doc.descendants().filter(|n| n.has_tag_name("text")).filter_map(|n| n.text()).collect();
        let mut wanted = vec![built.title.as_str(), built.x.label.as_str(), built.y.label.as_str()];
        wanted.extend(built.key.iter().map(|k| k.text.as_str()));
        for w in wanted {
            assert!(texts.contains(&w), "{}: '{w}' is not a <text> element", kind.cli_name());
        }
        // No glyph outlines and no bitmaps: only the drawing's own elements.
        for n in doc.descendants().filter(|n| n.is_element()) {
            let tag = n.tag_name().name();
            assert!(["svg", "rect", "polyline", "circle", "text", "clipPath", "g"].contains(&tag), "a <{tag}> element");
        }
    }
}

#[test]
fn the_plot_command_writes_an_svg_and_refuses_bad_input_in_one_line() {
    let dir = tmpdir();
    let out = dir.path().join("lobes.svg");
    let o = shadelab(&["plot", "lobes", "--preset", "compare-phong-blinn", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    let views = match presets::load_any("compare-phong-blinn").unwrap() {
        presets::Preset::Compare(c) => c.views,
        presets::Preset::Single(p) => vec![*p],
    };
    assert_eq!(check_curves(&svg, &views, false).0, 2, "A's Phong and B's Blinn-Phong lobes");
    let bad = |args: &[&str], says: &str| {
        let o = shadelab(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(err.contains(says), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    };
    let out = out.to_str().unwrap();
    bad(&["plot", "lobe", "--out", out], "use one of lobes, rim-cel, transfer, attenuation");
    bad(&["plot", "lobes", "--out", "x.png"], "must name a .svg");
    bad(&["plot", "lobes", "--out", "/nonexistent-folder/x.svg"], "--out");
    bad(&["plot", "lobes", "--size", "10x10", "--out", out], "100 to 10000");
}

/// `shadelab plot --out FILE.pdf`: a one-page PDF of the plot's size whose text layer has the
/// plot's title, axis labels and key (text as text, as in the SVG).
#[test]
fn the_plot_command_writes_a_pdf_with_its_text_as_text() {
    let dir = tmpdir();
    let out = dir.path().join("transfer.pdf");
    let o = shadelab(&["plot", "transfer", "--size", "720x450", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let info = crate::handout::poppler("pdfinfo", &[out.to_str().unwrap()]);
    assert!(info.contains("Pages:           1") && info.contains("720 x 450 pts"), "{info}");
    let text = crate::handout::poppler("pdftotext", &[out.to_str().unwrap(), "-"]);
    let views = [Params::default()];
    let built =
        plot::build(PlotKind::Transfer, &PlotInput { views: &views, labels: &[], probes: &[], log_distance: false });
    for wanted in [built.title.as_str(), built.x.label.as_str(), built.y.label.as_str(), built.key[1].text.as_str()] {
        assert!(text.contains(wanted), "'{wanted}' is not in the PDF's text: {text}");
    }
}
