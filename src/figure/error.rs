//! A comparison's errors: layouts, values and files that cannot make a figure.

use std::path::PathBuf;

use crate::error::compact;
use crate::gpu::RenderError;
use crate::scene::{ParamsError, SizeError};

/// A comparison of views (`figure`) that cannot be laid out or rendered.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    #[error("{layout} takes {allowed} views; got {count}")]
    ViewCount { layout: &'static str, allowed: &'static str, count: usize },
    #[error("divider = {value} is out of range: allowed strictly between 0 and 1", value = compact(*.value))]
    Divider { value: f64 },
    #[error("full_scale = {value} is out of range: allowed above 0", value = compact(*.value))]
    FullScale { value: f64 },
    #[error("view {letter}: {error}")]
    View { letter: char, error: ParamsError },
    #[error("figure {width}×{height} is too small: each of its parts needs at least 1×1 pixels")]
    TooSmall { width: u32, height: u32 },
    #[error("not a valid comparison (RON): {0}")]
    Parse(String),
    #[error("{path}: {error}", path = .path.display())]
    InFile { path: PathBuf, error: Box<FigureError> },
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error(transparent)]
    Size(#[from] SizeError),
    #[error(transparent)]
    Render(#[from] RenderError),
}
