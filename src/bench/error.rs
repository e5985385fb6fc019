//! The benchmark's errors: a sweep with nothing to measure, a preset bench that cannot run.

use crate::gpu::RenderError;
use crate::reference::ReferenceError;
use crate::scene::{ParamsError, SizeError};

/// Why a sweep could not be measured.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error("the benchmark sweep has no configurations")]
    EmptySweep,
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Reference(#[from] ReferenceError),
}

/// Why the preset bench could not run.
#[derive(Debug, thiserror::Error)]
pub enum PresetBenchError {
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error(transparent)]
    Size(#[from] SizeError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("cannot open the benchmark window: {0}")]
    Window(String),
    #[error("no frame was measured in {0} s")]
    NoFrames(f64),
}
