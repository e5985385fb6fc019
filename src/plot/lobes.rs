//! The specular lobes against θ: Phong and Blinn-Phong of each view.

use super::common::{emphasis, key, line};
use super::model::{Axis, Dash, Item, Plot, PlotInput, PlotKind, Sample};
use super::palette::{COOL, MARK, NEUTRAL, WARM};
use super::{lobe_value, specular_lobes};
use crate::error::compact;
use crate::scene::SpecularModel;

const CUT_OFF: &str = "Phong cut-off 90°";

pub(super) fn lobes(input: &PlotInput<'_>) -> Plot {
    let mut items = Vec::new();
    for (i, p, colour) in input.each() {
        let s = &p.specular;
        let (phong, blinn) = specular_lobes(p);
        let phong_name = format!("Phong {}", compact(s.phong_exponent));
        let blinn_name = format!("Blinn-Phong {}", compact(s.blinn_exponent));
        if input.compare() {
            // Each view's own model only: the figure's two lobes, not four overlapping ones.
            let letter = crate::figure::LETTERS[i];
            let width = input.width(i, 2.5);
            match s.model {
                SpecularModel::Phong => {
                    items.push(line(format!("{letter}: {phong_name}"), phong, colour, width, Dash::Solid))
                }
                SpecularModel::BlinnPhong => {
                    items.push(line(format!("{letter}: {blinn_name}"), blinn, colour, width, Dash::Dashed));
                }
                SpecularModel::Off => {}
            }
        } else {
            let half = |pts: &[[f64; 2]]| pts.iter().find(|q| q[1] <= 0.5).copied();
            let marks: Vec<[f64; 2]> = [half(&phong), half(&blinn)].into_iter().flatten().collect();
            let (pw, bw) = (emphasis(s.model == SpecularModel::Phong), emphasis(s.model == SpecularModel::BlinnPhong));
            items.push(line(phong_name, phong, WARM, pw, Dash::Solid));
            items.push(line(blinn_name, blinn, COOL, bw, Dash::Dashed));
            items.push(Item::Points { name: "half width".into(), at: marks, radius: 4.0, colour: MARK });
        }
    }
    items.push(Item::VLine { name: CUT_OFF.into(), x: 90.0, colour: NEUTRAL });
    items.extend(input.probe_items(|probe, p| {
        probe.angle_deg.iter().filter_map(|&deg| lobe_value(p, p.specular.model, deg).map(|y| [deg, y])).collect()
    }));
    Plot {
        kind: PlotKind::Lobes,
        title: "Specular lobe against the angle θ from r".into(),
        key: lobe_key(input),
        x: Axis { label: "θ (degrees)".into(), log: false },
        y: Axis { label: "intensity".into(), log: false },
        items,
    }
}

fn lobe_key(input: &PlotInput<'_>) -> Vec<super::KeyEntry> {
    if input.compare() {
        vec![
            key(Sample::Line(Dash::Solid), NEUTRAL, "Phong"),
            key(Sample::Line(Dash::Dashed), NEUTRAL, "Blinn-Phong"),
            key(Sample::Mark, NEUTRAL, "cut-off 90°"),
        ]
    } else {
        let s = &input.views[0].specular;
        vec![
            key(Sample::Line(Dash::Solid), WARM, format!("Phong {}", compact(s.phong_exponent))),
            key(Sample::Line(Dash::Dashed), COOL, format!("Blinn-Phong {}", compact(s.blinn_exponent))),
            key(Sample::Mark, NEUTRAL, CUT_OFF),
            key(Sample::Point, MARK, "half width"),
        ]
    }
}
