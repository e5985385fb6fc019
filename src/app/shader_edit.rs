//! Live shader editing: the shader folder watched (the folder, not the files: editors
//! replace a file on save), every change compiled off the UI thread (naga first, then the
//! module and the general pipeline in error scopes on that thread), the last good shader
//! drawing while an edit fails, and the in-app editor.

use std::path::PathBuf;
use std::sync::mpsc;
use std::time::Instant;

use notify_debouncer_full::notify::RecommendedWatcher;
use notify_debouncer_full::{DebounceEventResult, Debouncer, RecommendedCache};

use crate::gpu::{Renderer, ShaderError, ShaderSet};

pub(super) mod editor;

/// A load that failed: its message, and its place when it has one.
#[derive(Debug, Clone)]
pub struct ShaderProblem {
    pub text: String,
    pub at: Option<ShaderError>,
}

/// A finished load: its set, its renderer or problem, and when the change that asked for it
/// was seen (`None` for a load no file change asked for).
pub(super) type Compiled = (ShaderSet, Result<Renderer, ShaderProblem>, Option<Instant>);

/// The window's shader state.
#[derive(Default)]
pub struct ShaderEdit {
    /// The folder the shaders come from; `None`: the built-in ones.
    pub dir: Option<PathBuf>,
    pub(super) watcher: Option<Debouncer<RecommendedWatcher, RecommendedCache>>,
    pub(super) changes: Option<mpsc::Receiver<DebounceEventResult>>,
    /// The texts of the last load asked for: unchanged contents are not compiled again.
    pub(super) requested: Option<ShaderSet>,
    pub(super) compiling: Option<mpsc::Receiver<Compiled>>,
    /// When the watcher saw the first change not yet loaded (the reload's clock starts there).
    pub(super) changed_at: Option<Instant>,
    /// The last load's failure; the last good shader keeps drawing.
    pub error: Option<ShaderProblem>,
    /// Loads finished, good or not (tests wait on it).
    pub loads: u64,
    pub show: bool,
    pub dir_field: String,
    pub editor: Option<editor::Editor>,
    /// The UI's context, for the watcher's thread to ask for a frame (set on the first one).
    pub(super) waker: std::sync::Arc<std::sync::Mutex<Option<egui::Context>>>,
}

impl ShaderEdit {
    /// The status file's line: `shader ok` or `shader error FILE:LINE:COL`.
    pub fn status_line(&self) -> String {
        match &self.error {
            None => "shader ok".into(),
            Some(ShaderProblem { at: Some(e), .. }) => format!("shader error {}:{}:{}", e.file, e.line, e.column),
            Some(ShaderProblem { at: None, .. }) => "shader error".into(),
        }
    }

    /// Whether a load is compiling.
    pub fn busy(&self) -> bool {
        self.compiling.is_some()
    }
}

/// Everything a load checks, on the loading thread: the composite's naga validation, then the
/// scene's renderer (naga, the module and the general pipeline in error scopes).
pub(super) fn compile(device: &wgpu::Device, queue: &wgpu::Queue, set: &ShaderSet) -> Result<Renderer, ShaderProblem> {
    let placed = |e: ShaderError| ShaderProblem { text: e.to_string(), at: Some(e) };
    set.composite_source().validate(naga::valid::Capabilities::all()).map_err(placed)?;
    let mut renderer = Renderer::with_shaders(device, queue, set).map_err(|e| match e {
        crate::RenderError::ShaderAt(at) => placed(at),
        e => ShaderProblem { text: crate::error::chain(&e), at: None },
    })?;
    // Never stall a frame on a shader compile: the general shader draws meanwhile.
    renderer.mode = crate::gpu::PipelineMode::Async;
    Ok(renderer)
}
