//! What can go wrong with an exercise file, a student's shader or a grading run.

use crate::files::FileError;
use crate::gpu::{RenderError, ShaderError};
use crate::reference::ReferenceError;
use crate::scene::ParamsError;

#[derive(Debug, thiserror::Error)]
pub enum ExerciseError {
    #[error(transparent)]
    File(#[from] FileError),
    /// RON syntax, a wrong type or an unknown field: ron's position in the file.
    #[error("{file}:{line}:{column}: {message}")]
    Syntax { file: String, line: usize, column: usize, message: String },
    /// Something in one exercise of the file that cannot be used.
    #[error("{file}: exercise '{name}': {reason}")]
    Invalid { file: String, name: String, reason: String },
    #[error("unknown exercise '{name}'; the exercises are: {available}")]
    Unknown { name: String, available: String },
    /// The student's file does not compile, or breaks a rule: `FILE:LINE:COL: …`.
    #[error(transparent)]
    Shader(#[from] ShaderError),
    #[error("'{name}' is answered with the controls, not with code: check it with --params FILE")]
    NotCode { name: String },
    #[error("'{name}' is a code exercise: check it with --shader FILE")]
    NotMeasure { name: String },
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    #[error(transparent)]
    Render(#[from] RenderError),
}
