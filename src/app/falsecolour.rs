//! False colour: one term of every shown view (diffuse, specular, rim, attenuation, N·L, n·v)
//! rendered by the scene shader's `TERM_OUTPUT` variant into a float target and composited
//! through the difference map's heat colours (`figure::HeatMap`), with a legend and its
//! range beside the viewport. The range is fixed for the cosines (−1..1) and 0..the largest
//! value seen for the others, read back from the last render without waiting; all views share
//! it, so their colours compare.

use crate::figure::HeatMap;
use crate::gpu::TermOutput;

/// What the viewport shows instead of the images.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FalseColour {
    #[default]
    Off,
    /// One term of every view.
    Term(TermOutput),
    /// |GPU − f64 reference| of view A in codes (`falsereference`).
    ErrorVsF64,
}

impl FalseColour {
    pub fn label(self) -> &'static str {
        match self {
            Self::Off => "None",
            Self::Term(t) => t.label(),
            Self::ErrorVsF64 => "Error vs f64",
        }
    }

    /// The term the views render (the images for the error map).
    pub fn term(self) -> TermOutput {
        match self {
            Self::Term(t) => t,
            _ => TermOutput::Off,
        }
    }
}

/// The "False colour" selector.
pub(super) fn selector_ui(choice: &mut FalseColour, ui: &mut egui::Ui) {
    egui::ComboBox::from_label("False colour")
        .selected_text(choice.label())
        .show_ui(ui, |ui| {
            let all = std::iter::once(FalseColour::Off)
                .chain(TermOutput::ALL.map(FalseColour::Term))
                .chain([FalseColour::ErrorVsF64]);
            for c in all {
                ui.selectable_value(choice, c, c.label());
            }
        })
        .response
        .on_hover_text("Show one term of every view as a heat map (the range is in the legend)");
}

/// The "Heat map" selector: the colours of false colour and of the difference layout.
pub(super) fn heat_map_ui(choice: &mut HeatMap, ui: &mut egui::Ui) {
    egui::ComboBox::from_label("Heat map")
        .selected_text(choice.name())
        .show_ui(ui, |ui| {
            for m in HeatMap::ALL {
                ui.selectable_value(choice, m, m.name());
            }
        })
        .response
        .on_hover_text(
            "The heat maps' colours (false colour and the difference layout): viridis reads in order \
             with every common colour-vision deficiency and in grey; classic is shadelab's first map",
        );
}

/// The legend at the viewport's right edge: the term, its units, a colour bar in `map`'s
/// colours and its range.
pub(super) fn legend_ui(
    ui: &egui::Ui,
    viewport: egui::Rect,
    (title, unit): (&str, &str),
    range: (f32, f32),
    map: HeatMap,
) {
    let painter = ui.painter_at(viewport);
    let (bar_w, bar_h) = (18.0, (viewport.height() * 0.5).clamp(60.0, 320.0));
    let right = viewport.right() - 16.0;
    let top = viewport.top() + 40.0;
    let bar = egui::Rect::from_min_size(egui::pos2(right - bar_w, top), egui::vec2(bar_w, bar_h));
    let font = egui::FontId::proportional(14.0);
    let text = egui::Color32::WHITE;
    let label = format!("{title}\n{unit}");
    let title = painter.layout_no_wrap(label, font.clone(), text);
    let backdrop = egui::Rect::from_min_max(
        egui::pos2(bar.left() - 12.0 - title.size().x.max(60.0), top - title.size().y - 12.0),
        egui::pos2(viewport.right() - 4.0, bar.bottom() + 8.0),
    );
    painter.rect_filled(backdrop, 4.0, egui::Color32::from_black_alpha(170));
    painter.galley(egui::pos2(backdrop.left() + 6.0, top - title.size().y - 6.0), title, text);
    let steps = 64;
    for i in 0..steps {
        // Top is the range's high end.
        let t = 1.0 - (f64::from(i) + 0.5) / f64::from(steps);
        let c = map.color(t).0;
        let y0 = bar.top() + bar_h * i as f32 / steps as f32;
        let cell = egui::Rect::from_min_max(
            egui::pos2(bar.left(), y0),
            egui::pos2(bar.right(), y0 + bar_h / steps as f32 + 0.5),
        );
        painter.rect_filled(cell, 0.0, egui::Color32::from_rgb(c[0], c[1], c[2]));
    }
    let value = |v: f32| if v.abs() >= 0.01 || v == 0.0 { format!("{v:.3}") } else { format!("{v:.2e}") };
    let at = |y: f32, v: f32, align| painter.text(egui::pos2(bar.left() - 6.0, y), align, value(v), font.clone(), text);
    at(bar.top(), range.1, egui::Align2::RIGHT_TOP);
    at(bar.bottom(), range.0, egui::Align2::RIGHT_BOTTOM);
}
