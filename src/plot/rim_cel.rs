//! Rim `(1 − n·v)^r` and the cel steps against n·v, of each view.

use super::common::{emphasis, key, line};
use super::model::{Axis, Dash, Item, KeyEntry, Plot, PlotInput, PlotKind, Sample};
use super::palette::{COOL, MARK, NEUTRAL, WARM};
use super::{cel_curve, cel_value, rim_curve, rim_value};
use crate::Params;
use crate::error::compact;

fn names(p: &Params) -> (String, String) {
    (format!("rim r = {}", compact(p.rim.power)), format!("cel num = {}", p.cel.bands))
}

pub(super) fn rim_cel(input: &PlotInput<'_>) -> Plot {
    let mut items = Vec::new();
    for (i, p, colour) in input.each() {
        let (rim_name, cel_name) = names(p);
        let (rim, cel) = (rim_curve(p), cel_curve(p));
        if input.compare() {
            // What the view shades with; a view with neither shows its rim thin.
            let letter = crate::figure::LETTERS[i];
            if p.rim.enabled || !p.cel.enabled {
                // Dashed: dashes on a staircase break up, on the smooth rim they don't.
                let w = input.width(i, if p.rim.enabled { 2.5 } else { 1.0 });
                items.push(line(format!("{letter}: {rim_name}"), rim, colour, w, Dash::Dashed));
            }
            if p.cel.enabled {
                items.push(line(format!("{letter}: {cel_name}"), cel, colour, input.width(i, 2.5), Dash::Solid));
            }
        } else {
            items.push(line(rim_name, rim, WARM, emphasis(p.rim.enabled), Dash::Dashed));
            items.push(line(cel_name, cel, COOL, emphasis(p.cel.enabled), Dash::Solid));
            let at = vec![[0.5, rim_value(p, 0.5)]];
            items.push(Item::Points { name: "rim at n·v = 0.5".into(), at, radius: 4.0, colour: MARK });
        }
    }
    // On the cel steps where cel shades the view, else on the rim curve.
    items.extend(input.probe_items(|probe, p| {
        let x = probe.n_dot_v.clamp(0.0, 1.0);
        vec![[x, if p.cel.enabled { cel_value(p, x) } else { rim_value(p, x) }]]
    }));
    Plot {
        kind: PlotKind::RimCel,
        title: "Rim (1 − n·v)^r and cel steps against n·v".into(),
        key: rim_cel_key(input),
        x: Axis { label: "n·v".into(), log: false },
        y: Axis { label: "factor".into(), log: false },
        items,
    }
}

fn rim_cel_key(input: &PlotInput<'_>) -> Vec<KeyEntry> {
    if input.compare() {
        vec![
            key(Sample::Line(Dash::Solid), NEUTRAL, "cel"),
            key(Sample::Line(Dash::Dashed), NEUTRAL, "rim"),
            key(Sample::None, NEUTRAL, "thin: rim, off in the view"),
        ]
    } else {
        let (rim, cel) = names(&input.views[0]);
        vec![
            key(Sample::Line(Dash::Dashed), WARM, rim),
            key(Sample::Line(Dash::Solid), COOL, cel),
            key(Sample::Point, MARK, "rim at n·v = 0.5"),
        ]
    }
}
