//! The f64 reference's errors: what it cannot render, and probes outside its image.

use crate::model::ModelError;
use crate::scene::{ParamsError, SizeError};
use crate::texture::TextureError;

#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    #[error(transparent)]
    Size(#[from] SizeError),
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error(transparent)]
    Texture(#[from] TextureError),
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error("probe ({x}, {y}) is outside the {width}×{height} target")]
    Probe { x: u32, y: u32, width: u32, height: u32 },
}
