//! The viewport's painting, apart from the UI: the GPU resources kept in egui_wgpu's callback
//! resources, the composite, difference and false-colour pipelines, the paint callback and the
//! GPU halves of ꟻLIP, false colour, the f64 reference and the probes. The core renderer records
//! each view into egui's own encoder in the callback's `prepare` (egui submits it with its frame;
//! nothing here waits for the GPU), and `paint` only composites it, one texel per physical pixel.
//!
//! The UI builds a [`ViewportCallback`] per part of the viewport; everything else goes through
//! its [`PaintHandle`]: the [`ViewportReport`] and [`PaintResources`]' methods. Nothing here
//! names the app's UI types; outside it only `window.rs` (eframe's device options) names
//! egui_wgpu.

mod callback;
mod falsecolour;
mod flip;
mod handle;
mod pipelines;
mod reference;
mod reload_clock;
mod resources;
mod types;

pub use callback::{Paint, ViewportCallback};
pub use flip::FlipStatus;
pub use handle::PaintHandle;
pub use pipelines::{CompositeBuilder, CompositePipelines};
pub use reference::ERROR_FULL_SCALE;
pub use resources::PaintResources;
pub use types::*;
