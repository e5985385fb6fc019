//! The attenuation laws against distance, with each light's distance to the target marked,
//! on a linear or (for the Kc-Kl-Kq range table) log distance axis.

use glam::DVec3;

use super::common::{key, line};
use super::model::{Axis, Dash, Item, KeyEntry, Plot, PlotInput, PlotKind, Rgb, Sample};
use super::palette::{COOL, MAGENTA, MARK, NEUTRAL, WARM};
use super::{attenuation_curve, attenuation_curve_log, attenuation_seen_curve, attenuation_value, distance_x};
use crate::Params;
use crate::scene::AttenuationMode;

/// A law, its colour (one view) and line style (several views).
const MODES: [(AttenuationMode, Rgb, Dash); 3] = [
    (AttenuationMode::Linear, WARM, Dash::Solid),
    (AttenuationMode::Quadratic, COOL, Dash::Dashed),
    (AttenuationMode::ConstantLinearQuadratic, MAGENTA, Dash::Dotted),
];

/// The law's name as the lecture writes it.
pub fn attenuation_name(mode: AttenuationMode) -> &'static str {
    match mode {
        AttenuationMode::None => "none",
        AttenuationMode::Linear => "1/d",
        AttenuationMode::Quadratic => "1/d²",
        AttenuationMode::ConstantLinearQuadratic => "Kc-Kl-Kq",
    }
}

/// The key's samples of the laws' line styles.
const SAMPLES: [&str; 3] = ["—", "- -", "···"];

fn computed(p: &Params, mode: AttenuationMode, log: bool, perceived: bool) -> Vec<[f64; 2]> {
    if log { attenuation_curve_log(p, mode, perceived) } else { attenuation_curve(p, mode, perceived) }
}

pub(super) fn attenuation(input: &PlotInput<'_>) -> Plot {
    let log = input.log_distance;
    let mut items = Vec::new();
    if input.compare() && !any_attenuates(input) {
        // The laws thin in grey, so a comparison where no view attenuates still shows them.
        for ((mode, _, dash), sample) in MODES.iter().zip(SAMPLES) {
            let name = format!("{sample} {} (no view attenuates)", attenuation_name(*mode));
            items.push(line(name, computed(&input.views[0], *mode, log, false), NEUTRAL, 1.0, *dash));
        }
    }
    if input.compare() {
        for (i, p, colour) in input.each() {
            view_curves(&mut items, p, (crate::figure::LETTERS[i], colour, input.width(i, 3.0)), log);
        }
    } else {
        single_view_curves(&mut items, &input.views[0], log);
    }
    for (i, p, colour) in input.each() {
        let colour = if input.compare() { colour } else { MARK };
        for (l, d) in light_distances(p).into_iter().enumerate() {
            let prefix = if input.compare() { format!("{}: ", crate::figure::LETTERS[i]) } else { String::new() };
            let name = format!("{prefix}light {}: d = {d:.2}", l + 1);
            items.push(Item::VLine { name, x: distance_x(d, log), colour });
        }
    }
    // Each light's distance to the probed point, on the view's law in linear light.
    items.extend(input.probe_items(|probe, p| {
        if p.attenuation.mode == AttenuationMode::None {
            return Vec::new();
        }
        probe.distances.iter().map(|&d| [distance_x(d, log), attenuation_value(p, p.attenuation.mode, d)]).collect()
    }));
    let x_label = if log { "distance d (scene units, log)" } else { "distance d (scene units)" };
    Plot {
        kind: PlotKind::Attenuation,
        title: "Attenuation against distance".into(),
        key: attenuation_key(input),
        x: Axis { label: x_label.into(), log },
        y: Axis { label: "attenuation".into(), log: false },
        items,
    }
}

fn any_attenuates(input: &PlotInput<'_>) -> bool {
    input.views.iter().any(|p| p.attenuation.mode != AttenuationMode::None)
}

fn attenuation_key(input: &PlotInput<'_>) -> Vec<KeyEntry> {
    let laws = || MODES.iter().map(|(m, _, dash)| key(Sample::Line(*dash), NEUTRAL, attenuation_name(*m)));
    let mut keys: Vec<KeyEntry> = Vec::new();
    if input.compare() {
        keys.extend(laws());
        let note =
            if any_attenuates(input) { "thick: on the monitor, thin: linear" } else { "grey: no view attenuates" };
        keys.push(key(Sample::None, NEUTRAL, note));
        keys.push(key(Sample::Mark, NEUTRAL, "lights' distances"));
    } else {
        let g = input.views[0].output.gamma;
        keys.extend(MODES.iter().map(|(m, c, _)| key(Sample::Line(Dash::Solid), *c, attenuation_name(*m))));
        keys.push(key(Sample::Line(Dash::Dashed), NEUTRAL, format!("as seen uncorrected (^{g:.1})")));
        keys.push(key(Sample::Mark, MARK, "each light's distance to the target"));
    }
    keys
}

fn light_distances(p: &Params) -> Vec<f64> {
    p.lights.iter().map(|l| (DVec3::from(l.position) - DVec3::from(p.camera.target)).length()).collect()
}

/// One view's law (none: no curve) in its colour and the law's style: thin in linear light,
/// `thick` as its monitor shows it after the view's encode (the figure's difference).
fn view_curves(items: &mut Vec<Item>, p: &Params, (letter, colour, thick): (char, Rgb, f32), log: bool) {
    let Some((mode, _, dash)) = MODES.iter().find(|(m, _, _)| *m == p.attenuation.mode) else { return };
    let law = attenuation_name(*mode);
    items.push(line(format!("{letter}: {law}, linear light"), computed(p, *mode, log, false), colour, 1.2, *dash));
    items.push(line(format!("{letter}: {law}, as seen"), attenuation_seen_curve(p, log), colour, thick, *dash));
}

/// Every law, computed and as an uncorrected monitor shows it; the scene's thick.
fn single_view_curves(items: &mut Vec<Item>, p: &Params, log: bool) {
    let g = p.output.gamma;
    for (mode, colour, _) in MODES {
        let law = attenuation_name(mode);
        let w = if p.attenuation.mode == mode { 3.0 } else { 1.2 };
        items.push(line(law, computed(p, mode, log, false), colour, w, Dash::Solid));
        items.push(line(format!("{law} seen ^{g:.1}"), computed(p, mode, log, true), colour, w, Dash::Dashed));
    }
}
