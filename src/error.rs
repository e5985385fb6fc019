//! The library's error types: each names what was wrong and what is allowed.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum ParamsError {
    #[error("{field} = {value} is not a finite number")]
    NotFinite { field: String, value: f64 },
    #[error("{field} = {value} is out of range: allowed {min} to {max}")]
    OutOfRange { field: String, value: f64, min: f64, max: f64 },
    #[error("{0}")]
    Inconsistent(String),
    #[error("the params file is empty")]
    Empty,
    #[error("the params text is {bytes} bytes; a params file is at most {max} bytes")]
    TooLarge { bytes: usize, max: usize },
    #[error("not a valid params file (RON): {0}")]
    Parse(String),
    // The inner errors are part of the message, not `source`s, so that a chain printer
    // (anyhow's `{:#}`) does not repeat them.
    #[error("cannot read {0}: {1}")]
    Io(PathBuf, std::io::Error),
    #[error("{path}: {error}")]
    InFile { path: PathBuf, error: Box<ParamsError> },
    #[error("unknown preset '{name}'; available: {available}")]
    UnknownPreset { name: String, available: String },
}

impl ParamsError {
    pub(crate) fn in_file(self, path: &std::path::Path) -> Self {
        match self {
            e @ (Self::Io(..) | Self::InFile { .. }) => e,
            e => Self::InFile { path: path.to_owned(), error: Box::new(e) },
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    #[error("cannot read texture {0}: {1}")]
    Io(PathBuf, std::io::Error),
    #[error("texture {path} is not a readable PNG or JPEG image: {reason}")]
    Decode { path: PathBuf, reason: String },
    #[error("texture {path} is {width}×{height}; allowed sizes are 1 to {max} pixels per side")]
    Size { path: PathBuf, width: u32, height: u32, max: u32 },
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no GPU adapter found (tried Vulkan and OpenGL). Install a driver, or the software \
         rasteriser: `sudo apt-get install mesa-vulkan-drivers` (Debian/Ubuntu)"
    )]
    NoAdapter,
    #[error("could not open the GPU device: {0}")]
    Device(String),
    #[error("image size {width}×{height} is not allowed: {reason}")]
    Size { width: u32, height: u32, reason: String },
    #[error("shader error: {0}")]
    Shader(String),
    #[error("GPU readback failed: {0}")]
    Readback(String),
    #[error(transparent)]
    Texture(#[from] TextureError),
    #[error(transparent)]
    Params(#[from] ParamsError),
}

#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("cannot write {path}: {error}")]
    Io { path: PathBuf, error: std::io::Error },
    #[error("cannot encode PNG {path}: {reason}")]
    Encode { path: PathBuf, reason: String },
}
