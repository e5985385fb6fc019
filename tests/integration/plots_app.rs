//! The plots in the window: every view's curves, probes as
//! numbered points on the curves, the big plot of presentation mode.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use crate::app::{harness, settle};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::app::ShadelabApp;
use shadelab::app::palette::CHIP_COLORS;
use shadelab::app::plots::{self, PlotKind, PlotProbe};
use shadelab::scene::{AttenuationMode, SpecularModel};
use shadelab::{Params, presets};

type H = Harness<'static, ShadelabApp>;

fn open(name: &str) -> H {
    let mut h = harness(Params::default());
    h.state_mut().apply_preset(name);
    h.run();
    h
}

/// With two and with four views the plots (keys of every view included) still fit 1280×800.
#[test]
fn the_plots_of_several_views_fit_the_default_window() {
    for preset in ["compare-phong-blinn", "compare-gamma-attenuation", "compare-cel"] {
        let mut h = open(preset);
        assert!(h.state().view_count() >= 2);
        assert!(h.state().presentation.plots_fit, "{preset}: the plots need scrolling at 1280×800");
        h.get_by_label("log d").click();
        h.run();
        assert!(h.state().presentation.plots_fit, "{preset}: the log-distance plots need scrolling at 1280×800");
    }
}

/// The plots' pixels (the panel right of x0, above the status line) of the current frame.
fn panel(h: &mut H, x0: u32) -> image::RgbaImage {
    h.run();
    let img = h.render().unwrap();
    image::imageops::crop_imm(&img, x0, 0, img.width() - x0, 770).to_image()
}

/// Where a probe must be drawn: (plot, x, y) in plot coordinates, the distance axis `log`.
fn expected(p: &Params, probe: &PlotProbe, log: bool) -> Vec<(PlotKind, f64, f64)> {
    let mut v = Vec::new();
    for &deg in &probe.angle_deg {
        v.push((PlotKind::Lobes, deg, plots::lobe_value(p, p.specular.model, deg).unwrap()));
    }
    v.push((PlotKind::RimCel, probe.n_dot_v, plots::rim_value(p, probe.n_dot_v)));
    let lum = plots::luminance(probe.linear);
    v.push((PlotKind::Transfer, lum, plots::encode(p, lum)));
    for &d in &probe.distances {
        v.push((PlotKind::Attenuation, plots::distance_x(d, log), plots::attenuation_value(p, p.attenuation.mode, d)));
    }
    v
}

/// Checks that `probe` changed `after` from `before` (the panel right of `x0`) only around
/// its expected points, each with a dot in its view's colour.
fn check_probe(h: &H, (before, after, x0): (&image::RgbaImage, &image::RgbaImage, u32), probe: &PlotProbe, log: bool) {
    let p = h.state().view(probe.view);
    let points: Vec<egui::Pos2> = expected(&p, probe, log)
        .into_iter()
        .map(|(kind, x, y)| plots::plot_to_screen(&h.ctx, kind, log, x, y).expect("the plot was drawn"))
        .collect();
    assert_eq!(points.len(), probe.angle_deg.len() + 2 + probe.distances.len());
    let color = CHIP_COLORS[probe.view];
    let mut far = 0;
    let mut near = vec![0; points.len()];
    for (x, y, px) in after.enumerate_pixels() {
        if *px == before[(x, y)] {
            continue;
        }
        let at = egui::pos2((x + x0) as f32 + 0.5, y as f32 + 0.5);
        // The dot (radius 6.5 with its rim) and its number, up and right of it.
        let close = |c: &egui::Pos2| {
            let d = at - *c;
            d.length() <= 8.0 || (d.x >= 0.0 && d.x <= 26.0 && d.y >= -20.0 && d.y <= 2.0)
        };
        match points.iter().position(close) {
            Some(i) => near[i] += 1,
            None => far += 1,
        }
    }
    assert_eq!(far, 0, "the probe changed pixels away from its points (log {log})");
    for (i, c) in points.iter().enumerate() {
        assert!(near[i] >= 40, "point {i} at {c:?}: only {} pixels changed (log {log})", near[i]);
        let centre = after[(c.x as u32 - x0, c.y as u32)];
        let close = centre.0.iter().zip(color.to_array()).all(|(a, b)| a.abs_diff(b) <= 8);
        assert!(close, "point {i} at {c:?} is {centre:?}, not the view's colour {color:?} (log {log})");
    }
}

/// A probe appears as a point in its view's colour at its place on each plot's curve, and
/// nowhere else, on a linear and a log distance axis; a probe of a view that does not exist
/// draws nothing. With two views (the probe in B) and with one.
#[test]
fn a_probe_is_a_point_on_each_plot() {
    let x0 = 900;
    for (preset, view) in [("compare-phong-blinn", 1), ("default", 0)] {
        let mut h = open(preset);
        h.state_mut().compare.views[view].attenuation.mode = AttenuationMode::Linear;
        h.state_mut().params.attenuation.mode = AttenuationMode::Linear;
        settle(&mut h);
        let model = h.state().view(view).specular.model;
        assert_eq!(model, SpecularModel::BlinnPhong);
        let probe = PlotProbe {
            label: "1".into(),
            view,
            angle_deg: vec![plots::lobe_angle_deg(model, 0.97)],
            n_dot_v: 0.3,
            distances: vec![2.5, 6.0],
            linear: [0.1, 0.3, 0.05],
        };
        for log in [false, true] {
            if log {
                h.get_by_label("log d").click();
            }
            h.state_mut().inspector.plot_probes = Vec::new();
            let before = panel(&mut h, x0);
            h.state_mut().inspector.plot_probes = vec![PlotProbe { view: 7, ..probe.clone() }];
            let changed = panel(&mut h, x0).pixels().zip(before.pixels()).filter(|(a, b)| a != b).count();
            assert_eq!(changed, 0, "{preset}: a probe of a missing view drew something");
            h.state_mut().inspector.plot_probes = vec![probe.clone()];
            let after = panel(&mut h, x0);
            check_probe(&h, (&before, &after, x0), &probe, log);
        }
    }
}

/// P cycles the big plot; in presentation mode it takes a third of the window beside the
/// viewport, which shrinks once (one re-render) and comes back when the plot goes.
#[test]
fn presentation_shows_the_big_plot_beside_the_viewport() {
    assert_eq!(shadelab::app::KEYS.iter().filter(|(k, _)| *k == "P").count(), 1);
    let mut h = harness(presets::load("blinn-32").unwrap());
    h.key_press(egui::Key::F11);
    settle(&mut h);
    assert!(h.state().presentation.on);
    let full = h.state().viewport.viewport_px.unwrap();
    let renders = h.state().viewport_renders();
    h.key_press(egui::Key::P);
    settle(&mut h);
    assert_eq!(h.state().presentation.big_plot, Some(PlotKind::Lobes));
    h.get_by_label(&plots::big_plot_hint(PlotKind::Lobes));
    let beside = h.state().viewport.viewport_px.unwrap();
    assert!(beside[2] * 3 <= full[2] * 2 + 2, "the viewport did not make room: {full:?} → {beside:?}");
    assert_eq!(h.state().viewport_renders(), renders + 1, "showing the plot re-rendered more than once");
    for kind in [PlotKind::RimCel, PlotKind::Transfer, PlotKind::Attenuation] {
        h.key_press(egui::Key::P);
        h.run();
        assert_eq!(h.state().presentation.big_plot, Some(kind));
        h.get_by_label(&plots::big_plot_hint(kind));
    }
    assert_eq!(h.state().viewport_renders(), renders + 1, "switching plots re-rendered the viewport");
    h.key_press(egui::Key::P);
    settle(&mut h);
    assert_eq!(h.state().presentation.big_plot, None);
    assert_eq!(h.state().viewport.viewport_px.unwrap(), full);
}

/// "Save plot as SVG…" in a plot's context menu writes the plot as the window shows it, in
/// the folder of the last plot saved, never over a file.
#[test]
fn save_plot_as_svg_from_the_context_menu() {
    use egui::{Event, Modifiers, PointerButton};
    let tmp = tempfile::tempdir().unwrap();
    let mut h = open("compare-phong-blinn");
    let mut recent = shadelab::app::file_field::Recent::default();
    recent.push(shadelab::app::file_field::PathKind::SavePlot, &tmp.path().join("earlier.svg"));
    shadelab::app::file_field::replace(&h.state().files.recent, recent);
    std::fs::write(tmp.path().join("lobes.svg"), "an earlier plot").unwrap();
    let at = plots::plot_frame(&h.ctx, PlotKind::Lobes).unwrap().center();
    for pressed in [true, false] {
        h.event(Event::PointerButton {
            pos: at,
            button: PointerButton::Secondary,
            pressed,
            modifiers: Modifiers::NONE,
        });
        h.run();
    }
    h.get_by_label("Save plot as SVG…").click();
    h.run();
    assert!(h.query_by_label("Save plot as SVG").is_some(), "the save dialog did not open");
    for _ in 0..100 {
        h.step();
        if h.query_by_label("Save").is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    h.get_by_label("Save").click_accesskit();
    h.run();
    // Beside the earlier file, not over it.
    assert_eq!(std::fs::read_to_string(tmp.path().join("lobes.svg")).unwrap(), "an earlier plot");
    let svg = std::fs::read_to_string(tmp.path().join("lobes-2.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let curves: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter_map(|n| n.attribute("class"))
        .filter(|c| c.starts_with("A: ") || c.starts_with("B: "))
        .collect();
    assert_eq!(curves, ["A: Phong 8", "B: Blinn-Phong 32"]);
    assert!(h.query_by_label_contains("Saved ").is_some(), "no line says where it went");
}
