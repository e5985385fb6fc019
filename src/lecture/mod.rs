//! Guided lectures: a lecture is a RON file of steps (`assets/lecture/*.ron`), each a complete
//! scene (a preset with a patch on top), the slide's text and what the window should bring
//! forward. No step inherits from an earlier one, so any step can be opened or rendered alone.
//!
//! Everything in a file is checked when it loads: RON syntax and unknown fields are reported
//! at file:line:column, a bad preset, patch, highlight or probe with the step's number and
//! title. No egui or wgpu here; the window's lecture mode and `shadelab lecture` build on it.

mod caption;
mod error;
mod fields;
mod steps;
pub mod text;

pub use caption::caption;
pub use error::{LectureError, StepError};
pub use steps::*;

#[cfg(test)]
mod tests;
