//! The lecture's plots without egui: what each shows (`model`, built by one function per
//! kind from the f64 curves of `curves`, which call [`crate::shading`]), the colours
//! (`palette`), and the shapes of a plot laid out for a file (`shapes`). The window draws
//! the same [`Plot`]s with egui_plot; `shadelab plot`, sweeps and the handout draw their
//! shapes as SVG, PNG or PDF.

mod attenuation;
mod build;
mod common;
mod curves;
mod layout;
mod lobes;
mod model;
pub mod palette;
pub mod pdf;
mod probe;
pub mod raster;
mod rim_cel;
mod shapes;
pub mod svg;
pub mod text;
mod ticks;
mod transfer;

pub use attenuation::attenuation_name;
pub use build::{build, build_for_file};
pub use curves::*;
pub use layout::layout;
pub use model::*;
pub use shapes::*;

#[cfg(test)]
mod tests;
