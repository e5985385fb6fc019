//! The pixel inspector: why one pixel has its colour, in three columns — the GPU's f32 (a
//! [`GpuProbe`] written by the probe variant of the scene shader, never recomputed here),
//! the f64 formula at the GPU's interpolated inputs (arithmetic error), and the f64
//! reference along the exact ray through the pixel centre (interpolation and tessellation
//! error). No egui and no wgpu here: `shadelab inspect` prints an [`Inspection`] as a table
//! or JSON, and the window's inspector panel draws the same value.

mod columns;
mod flags;
mod inspection;
pub mod table;
pub mod tolerance;
mod types;

pub use flags::{PHONG_CUT_OFF, STEP_EDGE_RELATIVE, UNGATED};
pub use inspection::*;
pub use tolerance::Tolerance;
pub use types::*;

#[cfg(test)]
mod tests;
