//! The lecture's plots without egui: what each shows (`model`, built by one function per
//! kind from the f64 curves of `curves`, which call [`crate::shading`]), the colours
//! (`palette`), and the shapes of a plot laid out for a file (`shapes`). The window draws
//! the same [`Plot`]s with egui_plot; `shadelab plot`, sweeps and the handout draw their
//! shapes as SVG, PNG or PDF.

mod curves;
mod model;
pub mod palette;
pub mod raster;
mod shapes;

pub use curves::*;
pub use model::*;
pub use shapes::*;
