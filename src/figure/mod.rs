//! Figures that compare two to four views (A–D) of the lecture's scenes: split, side by side,
//! a 2×2 grid, or |A − B| as a heat map, with label chips made from what differs. The CLI
//! (`shadelab render --compare`) renders them; the window's compare views reuse these types
//! and the label text. No egui here.
//!
//! Flip (F toggles A/B in place) is a window-only mode, so it is not a [`Layout`]: a still
//! figure of a flip is just view A or view B.

mod comparison;
mod draw;
mod error;
mod flip;
mod heat;
mod labels;
mod render;

pub use comparison::*;
pub use draw::{chip, chip_size, legend_rect, text_px};
pub(crate) use draw::{draw_text, font};
pub use error::FigureError;
pub use flip::{FlipMap, flip_map, magma_color};
pub use heat::HeatMap;
pub use labels::{facets, labels};
pub use render::{code_to_linear, finish, render, render_parts};
