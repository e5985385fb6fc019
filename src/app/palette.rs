//! The window's categorical colours as egui colours: [`crate::plot::palette`]'s, which the
//! plot files use too (the one place they are chosen and measured).

use egui::Color32;

use crate::plot::palette as p;

const fn c(rgb: crate::plot::Rgb) -> Color32 {
    Color32::from_rgb(rgb[0], rgb[1], rgb[2])
}

/// The chip colours of views A–D: blue, orange, yellow, aqua.
pub const CHIP_COLORS: [Color32; 4] =
    [c(p::CHIP_COLORS[0]), c(p::CHIP_COLORS[1]), c(p::CHIP_COLORS[2]), c(p::CHIP_COLORS[3])];
pub const WARM: Color32 = c(p::WARM);
pub const COOL: Color32 = c(p::COOL);
pub const MAGENTA: Color32 = c(p::MAGENTA);
pub const NEUTRAL: Color32 = c(p::NEUTRAL);
pub const MARK: Color32 = c(p::MARK);

/// An egui colour of a plot colour.
pub const fn color32(rgb: crate::plot::Rgb) -> Color32 {
    c(rgb)
}
