//! Colour vision: the categorical colours (`plot::palette`, the constants the chips and
//! plots draw with, in the window and in files) stay apart with normal vision and with simulated protanopia,
//! deuteranopia and tritanopia; the heat maps' default is viridis, ordered in lightness for
//! all four; the heat map selector recolours what the window shows and its colour bar.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use egui::Color32;
use egui_kittest::kittest::Queryable;
use shadelab::app::multiview::WindowLayout;
use shadelab::colour_vision::{Vision, closest_pair, contrast_ratio, lab};
use shadelab::figure::{DifferenceSpace, HeatMap};
use shadelab::plot::palette::{self, CHIP_COLORS, COMPARING, SINGLE_VIEW};
use shadelab::{Params, presets};

use crate::common;

/// The smallest CIEDE2000 between two colours shown together, in every simulated vision
/// (measured: chips with the grey lines 22.6, a single view's curves and marks 25.8).
const MIN_DELTA_E: f64 = 22.0;
/// Text and lines on the dark theme: WCAG AA for text.
const MIN_CONTRAST: f64 = 4.5;

fn rgb(c: Color32) -> [u8; 3] {
    [c.r(), c.g(), c.b()]
}

#[test]
fn chips_and_curves_stay_apart_in_every_colour_vision() {
    let sets: [(&str, Vec<[u8; 3]>); 3] = [
        ("view chips A-D", CHIP_COLORS.to_vec()),
        ("comparing: chips + grey", COMPARING.to_vec()),
        ("single view: curves + marks", SINGLE_VIEW.to_vec()),
    ];
    println!("min CIEDE2000 over pairs | {}", Vision::ALL.map(Vision::name).join(" | "));
    let mut worst = f64::INFINITY;
    for (name, colours) in &sets {
        let row = Vision::ALL.map(|v| closest_pair(v, colours));
        println!("{name} | {}", row.map(|(d, i, j)| format!("{d:.1} ({i}-{j})")).join(" | "));
        worst = worst.min(row.iter().map(|r| r.0).fold(f64::INFINITY, f64::min));
    }
    assert!(worst >= MIN_DELTA_E, "two colours shown together are {worst:.1} apart (bar {MIN_DELTA_E})");
    // Readable on the dark theme: the panels, and the plots' darker background.
    // Readable in plot files too: their background and plot area.
    let visuals = egui::Visuals::dark();
    let backgrounds = [rgb(visuals.panel_fill), rgb(visuals.extreme_bg_color), palette::BACKGROUND, palette::PLOT_AREA];
    for bg in backgrounds {
        for c in CHIP_COLORS.iter().chain(&SINGLE_VIEW) {
            let ratio = contrast_ratio(*c, bg);
            assert!(ratio >= MIN_CONTRAST, "{c:?} on {bg:?}: contrast {ratio:.2}");
        }
    }
}

#[test]
fn viridis_rises_in_lightness_in_every_colour_vision_and_classic_is_kept() {
    for v in Vision::ALL {
        let lightness: Vec<f64> =
            (0..=16).map(|k| lab(v.simulate(rgb_of(HeatMap::Viridis, f64::from(k) / 16.0)))[0]).collect();
        let steps: Vec<f64> = lightness.windows(2).map(|w| w[1] - w[0]).collect();
        let (low, high) = steps.iter().fold((f64::INFINITY, 0f64), |(l, h), s| (l.min(*s), h.max(*s)));
        println!("viridis {}: L* {:.1}..{:.1}, steps {low:.2}..{high:.2}", v.name(), lightness[0], lightness[16]);
        // Every sixteenth of the range is a visible step up, and none is three times another.
        assert!(low > 2.0 && high < 3.0 * low, "{}: L* steps {steps:?}", v.name());
    }
    assert_eq!(HeatMap::default(), HeatMap::Viridis);
    // Matplotlib's end points, to the code.
    assert_eq!(rgb_of(HeatMap::Viridis, 0.0), [68, 1, 84]);
    assert_eq!(rgb_of(HeatMap::Viridis, 1.0), [253, 231, 37]);
    // The classic map is the one shadelab had: zero black, the top pale yellow.
    assert_eq!(rgb_of(HeatMap::Classic, 0.0), [0, 0, 0]);
    assert_eq!(rgb_of(HeatMap::Classic, 1.0), [252, 253, 191]);
}

fn rgb_of(map: HeatMap, t: f64) -> [u8; 3] {
    let c = map.color(t).0;
    [c[0], c[1], c[2]]
}

/// The largest channel difference of the window's pixel from `want`.
fn off(window: &image::RgbaImage, (x, y): (u32, u32), want: [u8; 3]) -> u8 {
    let got = window.get_pixel(x, y).0;
    (0..3).map(|k| got[k].abs_diff(want[k])).max().unwrap()
}

#[test]
fn the_heat_map_selector_recolours_the_difference_and_its_colour_bar() {
    let mut h = crate::app::harness(presets::load("default").unwrap());
    h.state_mut().apply_preset("compare-gamma-attenuation");
    h.state_mut().single_view();
    h.state_mut().view_from_preset(1, "gamma-on-linear");
    h.state_mut().compare.layout = WindowLayout::Difference;
    h.state_mut().compare.difference = DifferenceSpace::Linear;
    h.state_mut().compare.full_scale = [0.5, 0.5];
    crate::app::settle(&mut h);
    assert_eq!(h.state().inspector.heat_map, HeatMap::Viridis, "viridis is the default");
    let (a, b) = (h.state().view(0), h.state().view(1));
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    let mut renderer = common::renderer(common::gpu());
    let (ia, ib) = (renderer.render_image(&a, w, hh).unwrap(), renderer.render_image(&b, w, hh).unwrap());
    let value = |c: u8, p: &Params| shadelab::figure::code_to_linear(c, &p.output);
    for map in [HeatMap::Classic, HeatMap::Viridis] {
        // Chosen through the combo box in the top bar, as a user does.
        h.get_by_role_and_label(egui::accesskit::Role::ComboBox, "Heat map").click();
        h.run();
        h.get_by_label(map.name()).click();
        crate::app::settle(&mut h);
        assert_eq!(h.state().inspector.heat_map, map);
        let window = h.render().unwrap();
        let (mut worst, mut hot) = (0u8, 0usize);
        // Left of the colour bar, below the chip.
        for py in (60..hh - 60).step_by(9) {
            for px in (200..w - 120).step_by(9) {
                let (pa, pb) = (ia.get_pixel(px, py).0, ib.get_pixel(px, py).0);
                let d = (0..3).map(|k| (value(pa[k], &a) - value(pb[k], &b)).abs()).fold(0.0, f64::max);
                let t = (d / 0.5).clamp(0.0, 1.0);
                worst = worst.max(off(&window, (x + px, y + py), rgb_of(map, (t * 255.0).round() / 255.0)));
                hot += usize::from(t > 0.05);
            }
        }
        assert!(hot > 100, "the views hardly differ: the test would not see a wrong map");
        // The shader's table against the CPU map: measured 0 codes on llvmpipe (f32 there,
        // f64 here: a t on a table step's half could land one entry over, up to 3 codes in
        // viridis; no sample did on llvmpipe).
        println!("{}: GPU difference map against the CPU map: worst {worst} codes", map.name());
        assert!(worst <= 1, "{}: the difference map is {worst} codes off its colours", map.name());
        // The colour bar (`overlay.rs`: 18 points wide, 40 from the right and the top) in the
        // same map: its top cell is the full scale, its bottom cell 0.
        let ppp = h.ctx.pixels_per_point();
        let (right, top, bottom) = (x + w, y, y + hh);
        let bar_x = right - ((40.0 - 9.0) * ppp) as u32;
        let bar_top = top + ((40.0 + 2.0) * ppp) as u32;
        let bar_bottom = bottom - ((40.0 + 2.0) * ppp) as u32;
        assert!(off(&window, (bar_x, bar_top), rgb_of(map, 1.0)) <= 3, "{}: the bar's top", map.name());
        assert!(off(&window, (bar_x, bar_bottom), rgb_of(map, 0.0)) <= 3, "{}: the bar's bottom", map.name());
    }
}

#[test]
fn a_difference_figure_is_drawn_in_its_comparisons_heat_map() {
    use shadelab::figure::{Comparison, Layout};
    let mut renderer = common::renderer(common::gpu());
    let p = presets::load("gamma-on-quadratic").unwrap();
    for map in HeatMap::ALL {
        let same = Comparison { heat_map: map, ..Comparison::new(vec![p.clone(), p.clone()], Layout::Difference) };
        let image = shadelab::figure::render(&same, 120, 90, &mut renderer).unwrap();
        let legend = shadelab::figure::legend_rect(120, 90);
        let zero = map.color(0.0).0;
        let outside = image.enumerate_pixels().filter(|(x, y, _)| !legend.contains(*x, *y));
        assert!(outside.clone().all(|(_, _, px)| px.0 == zero), "{}: |A − A| is not the map's 0", map.name());
        assert!(outside.count() > 5000);
    }
}

#[test]
fn the_heat_map_choice_is_remembered_and_old_settings_mean_viridis() {
    use shadelab::app::settings::{Saved, load_from, save_to};
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("settings.ron");
    save_to(&file, &Saved { heat_map: HeatMap::Classic, ..Saved::default() }).unwrap();
    assert_eq!(load_from(&file).unwrap().unwrap().heat_map, HeatMap::Classic);
    // A file from before the choice existed has no heat_map line.
    let text = std::fs::read_to_string(&file).unwrap();
    let old: String = text.lines().filter(|l| !l.contains("heat_map")).map(|l| format!("{l}\n")).collect();
    assert_ne!(old, text);
    std::fs::write(&file, old).unwrap();
    assert_eq!(load_from(&file).unwrap().unwrap().heat_map, HeatMap::Viridis);
}
