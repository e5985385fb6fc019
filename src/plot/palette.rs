//! The categorical colours of the window and of every plot file, in one place: the views'
//! chip colours (A–D; their curves use them while comparing) and the colours of a single
//! view's curve kinds. Chosen so that any two colours shown together stay far apart
//! (CIEDE2000) with normal vision and with simulated protanopia, deuteranopia and
//! tritanopia, and stay readable on the dark theme; `tests/integration/colour_vision.rs`
//! measures these constants (README: "Colour vision"). Line styles and marker shapes back
//! colour up wherever curves share a plot.

use super::model::Rgb;

/// The chip colours of views A–D: blue, orange, yellow, aqua.
pub const CHIP_COLORS: [Rgb; 4] = [[0, 136, 255], [204, 119, 51], [255, 238, 0], [0, 255, 221]];

/// A single view's curve kinds: red, pale cyan, magenta, grey; pale yellow for marks.
/// None is a chip's colour, so no colour means a curve kind here and a view elsewhere.
pub const WARM: Rgb = [255, 34, 17];
pub const COOL: Rgb = [153, 238, 255];
pub const MAGENTA: Rgb = [221, 34, 255];
/// Reference lines and keys of either mode (grey), drawn with the chips while comparing.
pub const NEUTRAL: Rgb = [136, 136, 136];
pub const MARK: Rgb = [255, 255, 170];

/// What one plot of a single view shows together: its curves and its marks.
pub const SINGLE_VIEW: [Rgb; 5] = [WARM, COOL, MAGENTA, NEUTRAL, MARK];

/// What one plot shows together while comparing: each view's colour and the grey lines.
pub const COMPARING: [Rgb; 5] = [CHIP_COLORS[0], CHIP_COLORS[1], CHIP_COLORS[2], CHIP_COLORS[3], NEUTRAL];

/// The dark theme the plots are drawn on (egui's dark panel and its text), in files too:
/// the palette is chosen for it.
pub const BACKGROUND: Rgb = [27, 27, 27];
/// Inside the axes (egui's darker field colour).
pub const PLOT_AREA: Rgb = [10, 10, 10];
pub const TEXT: Rgb = [200, 200, 200];
/// Axis lines and grid.
pub const AXIS: Rgb = [90, 90, 90];

/// View `i`'s colour (A = 0).
pub fn view_colour(i: usize) -> Rgb {
    CHIP_COLORS[i % CHIP_COLORS.len()]
}
