//! The transfer curves: the output encode, the monitor's x^γ, and what the monitor shows.

use super::common::{DEFAULT_WIDTH, emphasis, key, line};
use super::model::{Axis, Dash, Item, KeyEntry, Plot, PlotInput, PlotKind, Sample};
use super::palette::{COOL, MAGENTA, MARK, NEUTRAL, WARM};
use super::{curve, encode, luminance, seen};
use crate::Params;
use crate::scene::Encode;
use crate::shading;

pub(super) fn transfer(input: &PlotInput<'_>) -> Plot {
    let mut items = vec![line("linear", curve(|x| x), NEUTRAL, DEFAULT_WIDTH, Dash::Solid)];
    if input.compare() {
        for (i, p, colour) in input.each() {
            let letter = crate::figure::LETTERS[i];
            let encoded = curve(|x| encode(p, x));
            items.push(line(
                format!("{letter}: {}", encode_name(p)),
                encoded,
                colour,
                input.width(i, 2.5),
                Dash::Solid,
            ));
            let seen = curve(|x| seen(p, x));
            items.push(line(format!("{letter}: seen"), seen, colour, input.width(i, 1.5), Dash::Dashed));
        }
    } else {
        single_view_curves(&mut items, &input.views[0]);
    }
    // At the luminance of the probe's linear sum, on its view's output encode.
    items.extend(input.probe_items(|probe, p| {
        let x = luminance(probe.linear).clamp(0.0, 1.0);
        vec![[x, encode(p, x)]]
    }));
    Plot {
        kind: PlotKind::Transfer,
        title: "Transfer curves: what the monitor shows".into(),
        key: transfer_key(input),
        x: Axis { label: "value in".into(), log: false },
        y: Axis { label: "value out".into(), log: false },
        items,
    }
}

fn transfer_key(input: &PlotInput<'_>) -> Vec<KeyEntry> {
    if input.compare() {
        return vec![
            key(Sample::Line(Dash::Solid), NEUTRAL, "linear"),
            key(Sample::Line(Dash::Solid), NEUTRAL, "the view's output encode"),
            key(Sample::Line(Dash::Dashed), NEUTRAL, "seen on a γ monitor"),
        ];
    }
    let g = input.views[0].output.gamma;
    let e = shading::gamma_encode(0.5, g);
    vec![
        key(Sample::Line(Dash::Solid), NEUTRAL, "linear"),
        key(Sample::Line(Dash::Dotted), COOL, format!("monitor x^{g:.2}")),
        key(Sample::Line(Dash::Dashed), WARM, format!("pow(x, 1/{g:.2})")),
        key(Sample::Line(Dash::Solid), MAGENTA, "exact sRGB"),
        key(Sample::Point, MARK, format!("0.5 -> {e:.3}")),
    ]
}

fn encode_name(p: &Params) -> String {
    match p.output.encode {
        Encode::None => "no encode".into(),
        Encode::Pow => format!("pow(x, 1/{:.2})", p.output.gamma),
        Encode::Srgb => "exact sRGB".into(),
    }
}

fn single_view_curves(items: &mut Vec<Item>, p: &Params) {
    let g = p.output.gamma;
    let e = shading::gamma_encode(0.5, g);
    let monitor = curve(|x| shading::gamma_decode(x, g));
    items.push(line(format!("monitor x^{g:.2}"), monitor, COOL, DEFAULT_WIDTH, Dash::Dotted));
    // The dashed pow on top of the solid sRGB, which it nearly covers: both show.
    let srgb = curve(shading::linear_to_srgb);
    items.push(line("exact sRGB", srgb, MAGENTA, emphasis(p.output.encode == Encode::Srgb), Dash::Solid));
    let pow = curve(|x| shading::gamma_encode(x, g));
    items.push(line(format!("pow(x, 1/{g:.2})"), pow, WARM, emphasis(p.output.encode == Encode::Pow), Dash::Dashed));
    items.push(Item::Points { name: format!("0.5 -> {e:.3}"), at: vec![[0.5, e]], radius: 4.0, colour: MARK });
}
