//! The lecture as a printable PDF handout (`shadelab handout`): one page per step with its
//! title and section, its image or compare figure rendered at print resolution through the
//! one render path, its text (quotes set apart, code in Hack), its plot as vector graphics
//! ([`crate::plot::pdf`]), page numbers and the lecture's name. krilla writes the PDF and
//! embeds egui's own fonts, subset, so no system font and no external tool is involved.

mod document;
mod error;
mod page;
mod select;
mod text;

pub use document::{Options, handout, image_pixels};
pub use error::HandoutError;
pub use page::IMAGE_PT;
pub use select::{Paper, parse_steps};
