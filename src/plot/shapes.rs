//! A laid-out plot as simple shapes in output units (SVG user units, PNG pixels, PDF points),
//! y pointing down: what every file backend draws, so SVG, PNG and PDF show one layout.

use super::model::{Dash, Rgb};

/// Where text is anchored horizontally at its position (its baseline is the position's y).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    Start,
    Middle,
    End,
}

/// The typeface of a text: egui's proportional font (Ubuntu Light) or its monospace (Hack),
/// the two fonts every backend embeds or names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    Sans,
    Mono,
}

/// One shape.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A filled rectangle (the background, the plot area).
    Rect {
        x: f32,
        y: f32,
        w: f32,
        h: f32,
        fill: Rgb,
    },
    /// An open polyline; `dash` as in the window. `class` names it for a reader of the file
    /// (the curve's name in the window).
    Polyline {
        /// f64: a curve's points in a file stay within 1e-6 of the formula's values, which
        /// f32 coordinates at a page's size would not.
        points: Vec<[f64; 2]>,
        colour: Rgb,
        width: f32,
        dash: Dash,
        class: String,
    },
    /// A filled circle, with an optional outline (colour, width).
    Circle {
        centre: [f32; 2],
        radius: f32,
        fill: Rgb,
        outline: Option<(Rgb, f32)>,
    },
    /// A line of text at `at` (its baseline), `size` units high (the font's em), `rotated` a
    /// quarter turn counter-clockwise about `at` (the y axis label).
    Text {
        at: [f32; 2],
        text: String,
        size: f32,
        colour: Rgb,
        anchor: Anchor,
        face: Face,
        rotated: bool,
    },
    /// Everything up to the matching [`Shape::EndClip`] is clipped to this rectangle (the
    /// plot area: curves never spill over the axes).
    BeginClip {
        x: f32,
        y: f32,
        w: f32,
        h: f32,
    },
    EndClip,
}

/// A plot laid out at a size: its shapes, and where its data went (the plot area's rectangle
/// and the data ranges it spans), so a reader can map a shape back to data.
#[derive(Debug, Clone, PartialEq)]
pub struct Laid {
    pub width: f32,
    pub height: f32,
    /// The plot area: x, y (top-left), width, height.
    pub area: [f32; 4],
    /// The data's x and y ranges across the plot area (x left to right, y bottom to top).
    pub x_range: [f64; 2],
    pub y_range: [f64; 2],
    pub shapes: Vec<Shape>,
}

/// How a dashed or dotted line of `width` is stroked in every file backend, so SVG, PNG and
/// PDF show the same pattern: `[on, off]` lengths and whether the caps are round. Dashes are
/// egui_plot's (10 on, 6.18 off at its default width 1.5), scaled with the width; dots are
/// zero-length dashes with round caps (one width across), 5 widths apart.
pub fn dash_pattern(dash: Dash, width: f32) -> Option<([f32; 2], bool)> {
    let w = width.max(1.0);
    match dash {
        Dash::Solid => None,
        Dash::Dashed => Some(([10.0 * w / 1.5, 6.18 * w / 1.5], false)),
        Dash::Dotted => Some(([0.0, 5.0 * w], true)),
    }
}
