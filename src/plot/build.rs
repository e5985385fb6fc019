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
