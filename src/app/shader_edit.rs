//! Live shader editing: the shader folder watched (the folder, not the files: editors
//! replace a file on save), every change compiled off the UI thread, only the parts it changed
//! (naga first, then the module and the pipelines the views draw with, in error scopes on that
//! thread, shown as soon as they are ready), the last good shader drawing while an edit fails,
//! and the in-app editor.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, mpsc};
use std::time::Instant;

use notify_debouncer_full::notify::RecommendedWatcher;
use notify_debouncer_full::{DebounceEventResult, Debouncer, RecommendedCache};

use super::paint::{CompositeBuilder, CompositePipelines};
use crate::gpu::{MorePipelines, NewShaders, ShaderBuilder, ShaderError, ShaderSet};

pub(super) mod editor;

/// A load that failed: its message, and its place when it has one.
#[derive(Debug, Clone)]
pub struct ShaderProblem {
    pub text: String,
    pub at: Option<ShaderError>,
}

/// A load to run on a loading thread: the files, a builder for each part that differs from
/// the shaders drawing now (the scene's module, the composite), and when the change was seen.
pub(super) struct LoadJob {
    pub(super) set: ShaderSet,
    pub(super) render: Option<ShaderBuilder>,
    pub(super) composite: Option<CompositeBuilder>,
    pub(super) changed_at: Option<Instant>,
    /// Set when a newer load starts: this one's later pipelines are not worth compiling.
    pub(super) cancel: Arc<AtomicBool>,
}

/// What a loading thread sends, in order.
pub(super) enum Loaded {
    /// The parts that changed, compiled (`None`: unchanged), or the first problem.
    /// (Boxed: the set's texts and the compiled parts are large beside `More`.)
    Shaders(Box<LoadedShaders>),
    /// The general pipelines compiled after the new shaders were shown.
    More(Result<MorePipelines, ShaderProblem>),
}

pub(super) struct LoadedShaders {
    pub(super) set: ShaderSet,
    pub(super) result: Result<NewParts, ShaderProblem>,
    pub(super) changed_at: Option<Instant>,
}

pub(super) type NewParts = (Option<NewShaders>, Option<CompositePipelines>);

/// The window's shader state.
#[derive(Default)]
pub struct ShaderEdit {
    /// The folder the shaders come from; `None`: the built-in ones.
    pub dir: Option<PathBuf>,
    pub(super) watcher: Option<Debouncer<RecommendedWatcher, RecommendedCache>>,
    pub(super) changes: Option<mpsc::Receiver<DebounceEventResult>>,
    /// The texts of the last load asked for: unchanged contents are not compiled again.
    pub(super) requested: Option<ShaderSet>,
    /// The running load's messages (`None` once its thread has ended) and its cancel flag.
    pub(super) compiling: Option<mpsc::Receiver<Loaded>>,
    pub(super) cancel: Arc<AtomicBool>,
    /// The files the GPU draws with now (a load compiles only the parts that differ).
    pub(super) installed: ShaderSet,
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

    /// Whether a load is compiling (its later general pipelines too).
    pub fn busy(&self) -> bool {
        self.compiling.is_some()
    }
}

/// Which parts of `set` differ from `installed` as composed: (the scene's, the composite's).
/// lecture.wgsl is in both; composite.wgsl only in the composite; the others only in the scene.
pub fn changed_parts(installed: &ShaderSet, set: &ShaderSet) -> (bool, bool) {
    let render = set.render_source().source != installed.render_source().source;
    (render, set.composite_source().source != installed.composite_source().source)
}

fn placed(e: ShaderError) -> ShaderProblem {
    ShaderProblem { text: e.to_string(), at: Some(e) }
}

/// Everything a load checks and compiles, on the loading thread: the composite's naga
/// validation, the scene's module and the pipelines the views drew with (shown as soon as they
/// are ready), the composite's pipelines; then the general twins of the scene's pipelines.
pub(super) fn load(job: LoadJob, send: impl Fn(Loaded)) {
    let LoadJob { set, render, composite, changed_at, cancel } = job;
    let compiled = || -> Result<_, ShaderProblem> {
        let composite_source = set.composite_source();
        if composite.is_some() {
            composite_source.validate(naga::valid::Capabilities::all()).map_err(placed)?;
        }
        let scene = render.map(|b| b.compile(&set)).transpose().map_err(|e| match e {
            crate::RenderError::ShaderAt(at) => placed(at),
            e => ShaderProblem { text: crate::error::chain(&e), at: None },
        })?;
        let built = composite.map(|b| b.build(&composite_source.source)).transpose();
        let built = built.map_err(|e| placed(composite_source.error_at_entry("fs_composite", e)))?;
        Ok((scene, built))
    };
    match compiled() {
        Ok((scene, built)) => {
            let (new, later) = scene.unzip();
            send(Loaded::Shaders(Box::new(LoadedShaders { set, result: Ok((new, built)), changed_at })));
            if let Some(later) = later {
                send(Loaded::More(later.compile(&cancel).map_err(placed)));
            }
        }
        Err(problem) => send(Loaded::Shaders(Box::new(LoadedShaders { set, result: Err(problem), changed_at }))),
    }
}
