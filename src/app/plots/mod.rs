//! Live plots of the lecture's curves, sampled from [`crate::shading`] (the f64 twin of the
//! shaders), never from a second copy of the formulas. One view: each curve kind has its
//! colour. Two to four views: colour means the view (its chip's), line style the curve kind.
//! Probed pixels appear as numbered points on the curves; one plot can be shown large
//! beside the viewport in presentation mode.

mod common;
mod draw;

pub use crate::plot::{
    LOG_DISTANCE, attenuation_curve, attenuation_curve_log, attenuation_seen_curve, attenuation_value, cel_curve,
    cel_value, curve, distance_x, encode, lobe_angle_deg, lobe_value, luminance, rim_curve, rim_value, seen,
    specular_lobes,
};
pub use crate::plot::{PlotKind, PlotProbe};
pub use common::{Plots, plot_frame, plot_to_screen};

use egui::Ui;

use common::views_key;
pub use draw::SVG_SIZE;
use draw::one_plot;

/// The four plots, sized to share `height` (the panel's) so that all of them, with their
/// axes, fit at 1280×800 without scrolling. Returns where the last plot ends, its axis
/// labels included (egui_plot's rectangle ends above them).
pub fn plots_ui(plots: &Plots<'_>, ui: &mut Ui, height: f32) -> f32 {
    let top = ui.cursor().top();
    ui.heading("Curves");
    if plots.compare() {
        views_key(plots, ui);
    }
    let start = ui.cursor().top();
    let per = ((height - (start - top)) / 4.0).max(120.0);
    let mut section = 0.0;
    let mut next = |ui: &mut Ui| {
        // What is left of this plot's share once its title and key are drawn.
        section += 1.0;
        (start + per * section - ui.cursor().top() - 2.0 * ui.spacing().item_spacing.y).max(70.0)
    };
    for kind in PlotKind::ALL {
        one_plot(kind, plots, ui, &mut next);
    }
    ui.min_rect().bottom()
}

/// The line above the big plot.
pub fn big_plot_hint(kind: PlotKind) -> String {
    format!("{} · P: next plot", kind.name())
}

/// One plot filling `ui` (presentation mode's big plot), its text `zoom` times larger.
pub fn big_plot_ui(plots: &Plots<'_>, kind: PlotKind, ui: &mut Ui, zoom: f32) {
    for font in ui.style_mut().text_styles.values_mut() {
        font.size *= zoom;
    }
    // The plot's own title names it; this line only says how to change it.
    ui.label(egui::RichText::new(big_plot_hint(kind)).small().weak());
    if plots.compare() {
        views_key(plots, ui);
    }
    let bottom = ui.max_rect().bottom();
    let mut rest = |ui: &mut Ui| (bottom - ui.cursor().top() - 2.0 * ui.spacing().item_spacing.y).max(70.0);
    one_plot(kind, plots, ui, &mut rest);
}
