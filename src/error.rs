//! The library's error types: each names what was wrong and what is allowed.

use std::path::PathBuf;

/// A number as people write it: `0.5`, `4096`, `1e300`, `-2.5e-7` (never 301 digits).
pub fn compact(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&v.abs()) { format!("{v}") } else { format!("{v:e}") }
}

/// An error and its sources on one line, "could not open the GPU device: <wgpu's reason>":
/// what the window shows (the CLI's anyhow prints the same chain with `{:#}`).
pub fn chain(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let more = s.to_string();
        // A message that already quotes its source is not repeated.
        if !text.ends_with(&more) {
            text = format!("{text}: {more}");
        }
        source = s.source();
    }
    text
}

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
        path = .path.display(), keyword = crate::export::PARAMS_KEYWORD
    )]
    PngWithoutParams { path: PathBuf },
    #[error("{path} is not a readable PNG: {reason}", path = .path.display())]
    BadPng { path: PathBuf, reason: String },
    #[error("the params in {path} use a texture that cannot be loaded: {error}", path = .path.display())]
    MissingTexture { path: PathBuf, error: crate::files::FileError },
    #[error("the params in {path} use a model that cannot be loaded: {error}", path = .path.display())]
    MissingModel { path: PathBuf, error: crate::files::FileError },
    #[error(transparent)]
    File(#[from] crate::files::FileError),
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
         compare presets open in the window with issue 9's compare views"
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

#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    #[error(transparent)]
    File(#[from] crate::files::FileError),
    #[error("texture {path} is not a readable PNG or JPEG image: {reason}")]
    Decode { path: PathBuf, reason: String },
    #[error("texture {path} is {width}×{height}; allowed sizes are 1 to {max} pixels per side")]
    Size { path: PathBuf, width: u32, height: u32, max: u32 },
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no GPU adapter found (tried {tried}{restricted}). Install a driver, or the software \
         rasteriser: `sudo apt-get install mesa-vulkan-drivers` (Debian/Ubuntu)",
        restricted = if *.restricted { "; WGPU_BACKEND restricted the search to these" } else { "" }
    )]
    NoAdapter { tried: String, restricted: bool },
    #[error("could not open the GPU device")]
    Device(#[source] wgpu::RequestDeviceError),
    #[error("image size {width}×{height} is not allowed: {reason}")]
    Size { width: u32, height: u32, reason: String },
    #[error("shader error: {0}")]
    Shader(String),
    #[error("the GPU rejected the shader module")]
    ShaderModule(#[source] wgpu::Error),
    /// A shader error placed in its file: `FILE:LINE:COL: message`.
    #[error(transparent)]
    ShaderAt(#[from] crate::gpu::ShaderError),
    #[error("waiting for the GPU failed")]
    Poll(#[from] wgpu::PollError),
    #[error("GPU readback failed")]
    Map(#[from] wgpu::BufferAsyncError),
    #[error("GPU readback failed")]
    MappedRange(#[from] wgpu::MapRangeError),
    #[error("GPU readback failed: wgpu dropped the mapping before it finished")]
    ReadbackLost,
    #[error("GPU readback failed: {got} bytes came back where {expected} were expected")]
    ReadbackSize { expected: usize, got: usize },
    #[error("the benchmark sweep has no configurations")]
    EmptySweep,
    #[error("probe ({x}, {y}) is outside the {width}×{height} target")]
    Probe { x: u32, y: u32, width: u32, height: u32 },
    #[error("the pixel inspector's GPU column needs early depth tests, which this GPU does not offer")]
    ProbeUnsupported,
    #[error(transparent)]
    Texture(#[from] TextureError),
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    #[error(transparent)]
    Compare(#[from] crate::compare::CompareError),
    #[error(transparent)]
    Params(#[from] ParamsError),
}

#[cfg(test)]
mod tests {
    #[test]
    fn chain_names_every_source_once() {
        let e = super::RenderError::Poll(wgpu::PollError::Timeout);
        assert_eq!(super::chain(&e), format!("waiting for the GPU failed: {}", wgpu::PollError::Timeout));
        let plain = super::RenderError::ReadbackLost;
        assert_eq!(super::chain(&plain), plain.to_string());
    }
}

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
    Render(#[from] RenderError),
}

#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error(transparent)]
    File(#[from] crate::files::FileError),
    #[error("cannot encode PNG {path}: {reason}")]
    Encode { path: PathBuf, reason: String },
}
