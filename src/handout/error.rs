//! What can go wrong making a handout.

use crate::figure::FigureError;
use crate::gpu::RenderError;
use crate::lecture::LectureError;
use crate::plot::pdf::PdfError;

/// One line each, naming what is wrong and what is allowed.
#[derive(Debug, thiserror::Error)]
pub enum HandoutError {
    #[error(
        "--steps {spec}: {reason}; write step numbers and ranges such as 1-5,9 (this lecture has steps 1 to {count})"
    )]
    Steps { spec: String, reason: String, count: usize },
    #[error("--paper {name}: not a paper size; allowed: a4, letter")]
    Paper { name: String },
    #[error("the handout needs a resolution from 10 to 1200 dpi, not {dpi}")]
    Dpi { dpi: f32 },
    #[error(transparent)]
    Lecture(#[from] LectureError),
    #[error("step {number}: {source}")]
    Render { number: usize, source: RenderError },
    #[error("step {number}: {source}")]
    Figure { number: usize, source: FigureError },
    #[error(transparent)]
    Pdf(#[from] PdfError),
}
