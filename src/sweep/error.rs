//! What can go wrong with a sweep: bad input (each one line, naming what is allowed, in words
//! that read the same on the command line and in the window's dialog), and the errors of
//! rendering and writing its frames.

use std::path::PathBuf;

use crate::error::compact;
use crate::figure::FigureError;
use crate::files::FileError;
use crate::gpu::RenderError;
use crate::png_file::ExportError;
use crate::scene::{ParamsError, SizeError};

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("'{arg}' is not a sweep ({reason}): use FIELD=FROM..TO, e.g. specular.blinn_exponent=1..256")]
    Range { arg: String, reason: String },
    #[error("sweep: {0}")]
    Field(ParamsError),
    #[error(
        "sweep: {field} is {value}, not a number; a sweep varies a numeric field, e.g. \
         specular.blinn_exponent, specular.phong_exponent, cel.bands, output.gamma, rim.power"
    )]
    NotNumeric { field: String, value: String },
    #[error(
        "sweep: {field} is a whole number, so FROM and TO must be whole numbers (not {from}..{to})",
        from = compact(*.from), to = compact(*.to)
    )]
    NotWhole { field: String, from: f64, to: f64 },
    #[error("sweep: {field} names view {letter}, but the scene has {count} view(s); a plain field sets every view")]
    NoSuchView { field: String, letter: char, count: usize },
    #[error("sweep: {end} is outside the field's limits: {error}")]
    Limit { end: &'static str, error: ParamsError },
    #[error("{frames} frames make {total}: a sweep has 1 to {max} frames (there and back writes 2N−2)")]
    Frames { frames: u32, total: usize, max: u32 },
    #[error("{fps} fps: allowed {min} to {max} frames per second", fps = compact(*.fps), min = compact(*.min), max = compact(*.max))]
    Fps { fps: f64, min: f64, max: f64 },
    #[error(
        "{fps} fps: a GIF plays at most {max} frames per second (its delays are hundredths of a \
         second); use .png for more",
        fps = compact(*.fps), max = compact(*.max)
    )]
    GifFps { fps: f64, max: f64 },
    #[error("the output {path} must name a .png (animated PNG) or .gif file", path = .path.display())]
    Extension { path: PathBuf },
    #[error("output: {0}")]
    Output(FileError),
    #[error("frame {k} does not exist: the sweep has {count} frames")]
    NoFrame { k: usize, count: usize },
    #[error(transparent)]
    Size(#[from] SizeError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Figure(#[from] FigureError),
    #[error(transparent)]
    Export(#[from] ExportError),
    #[error("the sweep was cancelled; nothing was written")]
    Cancelled,
}
