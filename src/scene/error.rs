//! The scene's errors: params that cannot be read or are out of range, and image sizes that
//! cannot be rendered (the reference and the GPU refuse the same sizes).

use std::path::PathBuf;

use crate::error::compact;
use crate::files::FileError;

/// The iTXt keyword that carries the params (RON) in exported PNGs (named here because a PNG
/// without it is a params error).
pub const PARAMS_KEYWORD: &str = "shadelab-params";

/// The most pixels one image may have: 16384×16384, 1 GiB of RGBA.
pub const MAX_PIXELS: u64 = 16384 * 16384;

#[derive(Debug, thiserror::Error)]
pub enum ParamsError {
    #[error("{field} = {value} is not a finite number", value = compact(*.value))]
    NotFinite { field: String, value: f64 },
    #[error(
        "{field} = {value} is out of range: allowed {min} to {max}",
        value = compact(*.value), min = compact(*.min), max = compact(*.max)
    )]
    OutOfRange { field: String, value: f64, min: f64, max: f64 },
    #[error("{0}")]
    Inconsistent(String),
    #[error("the params file is empty")]
    Empty,
    #[error("the params text is {bytes} bytes; params are at most {max} bytes (1 MiB)")]
    TooLarge { bytes: usize, max: usize },
    #[error("not a valid params file (RON): {0}")]
    Parse(String),
    #[error(
        "{path} is a PNG without shadelab params (no '{keyword}' text chunk): only PNGs exported by \
         shadelab can be loaded as params",
        path = .path.display(), keyword = PARAMS_KEYWORD
    )]
    PngWithoutParams { path: PathBuf },
    #[error("{path} is not a readable PNG: {reason}", path = .path.display())]
    BadPng { path: PathBuf, reason: String },
    #[error("the params in {path} use a texture that cannot be loaded: {error}", path = .path.display())]
    MissingTexture { path: PathBuf, error: FileError },
    #[error("the params in {path} use a model that cannot be loaded: {error}", path = .path.display())]
    MissingModel { path: PathBuf, error: FileError },
    #[error(transparent)]
    File(#[from] FileError),
    #[error("{path}: {error}")]
    InFile { path: PathBuf, error: Box<ParamsError> },
    #[error("unknown preset '{name}'; available: {available}")]
    UnknownPreset { name: String, available: String },
    #[error("patch '{path}': unknown field '{part}'; allowed: {allowed}")]
    UnknownField { path: String, part: String, allowed: String },
    #[error("patch '{path}': {reason}")]
    Patch { path: String, reason: String },
    #[error(
        "'{name}' is a compare preset (several views): render it with `shadelab render --preset {name}`; \
         compare presets open in the window as side-by-side views"
    )]
    ComparePreset { name: String },
}

impl ParamsError {
    pub(crate) fn in_file(self, path: &std::path::Path) -> Self {
        match self {
            e @ (Self::File(..)
            | Self::InFile { .. }
            | Self::PngWithoutParams { .. }
            | Self::BadPng { .. }
            | Self::MissingTexture { .. }
            | Self::MissingModel { .. }) => e,
            e => Self::InFile { path: path.to_owned(), error: Box::new(e) },
        }
    }
}

/// An image size that cannot be rendered: empty, too large, or beyond what a device or mode allows.
#[derive(Debug, thiserror::Error)]
#[error("image size {width}×{height} is not allowed: {reason}")]
pub struct SizeError {
    pub width: u32,
    pub height: u32,
    pub reason: String,
}

/// Refuses sizes that are empty or would not fit in memory, naming the limit.
pub fn check_size(width: u32, height: u32) -> Result<(), SizeError> {
    if width == 0 || height == 0 {
        return Err(SizeError { width, height, reason: "width and height must be at least 1".into() });
    }
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(SizeError {
            width,
            height,
            reason: format!("at most {MAX_PIXELS} pixels (16384×16384, 1 GiB of RGBA) are allowed"),
        });
    }
    Ok(())
}
