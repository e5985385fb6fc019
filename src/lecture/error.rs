//! What can be wrong with a lecture file, naming where.

use crate::figure::FigureError;

use crate::files::FileError;
use crate::scene::ParamsError;

#[derive(Debug, thiserror::Error)]
pub enum LectureError {
    #[error(transparent)]
    File(#[from] FileError),
    /// RON syntax, a wrong type or an unknown field: ron's position in the file.
    #[error("{file}:{line}:{column}: {message}")]
    Syntax { file: String, line: usize, column: usize, message: String },
    #[error("{file}: the lecture has no steps")]
    NoSteps { file: String },
    #[error("{file}: step {number} '{title}': {error}")]
    Step { file: String, number: usize, title: String, error: Box<StepError> },
    /// A step's scene that cannot be built, from [`super::Step::params`] (which has no number).
    #[error(transparent)]
    Scene(Box<StepError>),
    #[error("unknown lecture '{name}'; built in: {available} (or give a lecture file's path)")]
    Unknown { name: String, available: String },
    #[error("step {number} is out of range: lecture '{name}' has steps 1 to {count}")]
    StepOutOfRange { name: String, number: usize, count: usize },
}

/// What is wrong with one step.
#[derive(Debug, thiserror::Error)]
pub enum StepError {
    #[error("preset: {0}")]
    Preset(Box<FigureError>),
    #[error("{0}")]
    Patch(ParamsError),
    #[error("camera: {0}")]
    Camera(ParamsError),
    #[error("patch names view {letter}, but '{preset}' is a single preset (view letters are for compare presets)")]
    ViewOfSingle { letter: char, preset: String },
    #[error("patch names view {letter}, but '{preset}' has {count} views")]
    NoSuchView { letter: char, preset: String, count: usize },
    #[error("highlight '{name}': {reason}")]
    Highlight { name: String, reason: String },
    #[error("unknown plot '{name}'; allowed: {allowed}")]
    Plot { name: String, allowed: String },
    #[error("a probe is [x, y]; got {got} numbers")]
    ProbeShape { got: usize },
    #[error("probe ({x}, {y}) is outside the {width}×{height} image the probes refer to")]
    Probe { x: u32, y: u32, width: u32, height: u32 },
}
