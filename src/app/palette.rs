//! The window's categorical colours, in one place: the views' chip colours (A–D; their
//! curves use them while comparing) and the colours of a single view's curve kinds. Chosen
//! so that any two colours shown together stay far apart (CIEDE2000) with normal vision and
//! with simulated protanopia, deuteranopia and tritanopia, and stay readable on the dark
//! theme; `tests/integration/colour_vision.rs` measures these constants (README: "Colour
//! vision"). Line styles and marker shapes back colour up wherever curves share a plot.

use egui::Color32;

/// The chip colours of views A–D: blue, orange, yellow, aqua.
pub const CHIP_COLORS: [Color32; 4] = [
    Color32::from_rgb(0, 136, 255),
    Color32::from_rgb(204, 119, 51),
    Color32::from_rgb(255, 238, 0),
    Color32::from_rgb(0, 255, 221),
];

/// A single view's curve kinds: red, pale cyan, magenta, grey; pale yellow for marks.
/// None is a chip's colour, so no colour means a curve kind here and a view elsewhere.
pub const WARM: Color32 = Color32::from_rgb(255, 34, 17);
pub const COOL: Color32 = Color32::from_rgb(153, 238, 255);
pub const MAGENTA: Color32 = Color32::from_rgb(221, 34, 255);
/// Reference lines and keys of either mode (grey), drawn with the chips while comparing.
pub const NEUTRAL: Color32 = Color32::from_rgb(136, 136, 136);
pub const MARK: Color32 = Color32::from_rgb(255, 255, 170);

/// What one plot of a single view shows together: its curves and its marks.
pub const SINGLE_VIEW: [Color32; 5] = [WARM, COOL, MAGENTA, NEUTRAL, MARK];

/// What one plot shows together while comparing: each view's colour and the grey lines.
pub const COMPARING: [Color32; 5] = [CHIP_COLORS[0], CHIP_COLORS[1], CHIP_COLORS[2], CHIP_COLORS[3], NEUTRAL];
