//! One plot of a kind from its views: the one function the window, `shadelab plot`, sweeps
//! and the handout call.

use super::model::{Plot, PlotInput, PlotKind};

/// The plot of `kind` for `input`'s views and probes.
pub fn build(kind: PlotKind, input: &PlotInput<'_>) -> Plot {
    match kind {
        PlotKind::Lobes => super::lobes::lobes(input),
        PlotKind::RimCel => super::rim_cel::rim_cel(input),
        PlotKind::Transfer => super::transfer::transfer(input),
        PlotKind::Attenuation => super::attenuation::attenuation(input),
    }
}

/// The plot as a file shows it on its own: while comparing, the views' key ("— A: Phong 8"
/// in each view's colour, which the window shows once above all its plots) comes first.
pub fn build_for_file(kind: PlotKind, input: &PlotInput<'_>) -> Plot {
    let mut plot = build(kind, input);
    if input.compare() {
        let mut key = input.views_key();
        key.append(&mut plot.key);
        plot.key = key;
    }
    plot
}
