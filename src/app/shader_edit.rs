//! Live shader editing: the shader folder watched (the folder, not the files: editors
//! replace a file on save), every change compiled off the UI thread (naga first, then the
//! module and the general pipeline in error scopes on that thread), the last good shader
//! drawing while an edit fails, and the in-app editor.

use std::path::PathBuf;
use std::sync::mpsc;
use std::time::Duration;

use notify_debouncer_full::notify::{RecommendedWatcher, RecursiveMode};
use notify_debouncer_full::{DebounceEventResult, Debouncer, RecommendedCache, new_debouncer};

use super::ShadelabApp;
use crate::gpu::{LECTURE_FILE, Renderer, SHADER_FILES, ShaderError, ShaderSet};

mod editor;

/// A load that failed: its message, and its place when it has one.
#[derive(Debug, Clone)]
pub struct ShaderProblem {
    pub text: String,
    pub at: Option<ShaderError>,
}

type Compiled = (ShaderSet, Result<Renderer, ShaderProblem>);

/// The window's shader state.
#[derive(Default)]
pub struct ShaderEdit {
    /// The folder the shaders come from; `None`: the built-in ones.
    pub dir: Option<PathBuf>,
    watcher: Option<Debouncer<RecommendedWatcher, RecommendedCache>>,
    changes: Option<mpsc::Receiver<DebounceEventResult>>,
    /// The texts of the last load asked for: unchanged contents are not compiled again.
    requested: Option<ShaderSet>,
    compiling: Option<mpsc::Receiver<Compiled>>,
    /// The last load's failure; the last good shader keeps drawing.
    pub error: Option<ShaderProblem>,
    /// Loads finished, good or not (tests wait on it).
    pub loads: u64,
    pub show: bool,
    pub dir_field: String,
    pub editor: Option<editor::Editor>,
    /// The UI's context, for the watcher's thread to ask for a frame (set on the first one).
    waker: std::sync::Arc<std::sync::Mutex<Option<egui::Context>>>,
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

impl ShadelabApp {
    /// Compiles the shaders from `dir` and watches it.
    pub fn set_shader_dir(&mut self, dir: PathBuf) {
        let (tx, rx) = mpsc::channel();
        let waker = self.shader.waker.clone();
        // Each change wakes the UI (an idle window paints nothing, so it would not look).
        let handler = move |result: DebounceEventResult| {
            let _ = tx.send(result);
            if let Some(ctx) = waker.lock().ok().and_then(|c| c.clone()) {
                ctx.request_repaint();
            }
        };
        // 150 ms: an editor's save (write, rename) lands as one change.
        match new_debouncer(Duration::from_millis(150), None, handler) {
            Ok(mut watcher) => match watcher.watch(&dir, RecursiveMode::NonRecursive) {
                Ok(()) => {
                    self.shader.watcher = Some(watcher);
                    self.shader.changes = Some(rx);
                }
                Err(e) => self.error(format!("{} is not watched: {e}", dir.display())),
            },
            Err(e) => self.error(format!("the shader folder cannot be watched: {e}")),
        }
        self.shader.dir_field = dir.display().to_string();
        self.shader.dir = Some(dir);
        self.reload_shaders();
    }

    /// Back to the built-in shaders: the folder is no longer watched.
    pub fn revert_shaders(&mut self) {
        self.shader.watcher = None;
        self.shader.changes = None;
        self.shader.dir = None;
        self.reload_shaders();
    }

    /// Reads the shader files and compiles them unless they are unchanged or one is empty
    /// (an editor part-way through a save).
    pub fn reload_shaders(&mut self) {
        let set = match &self.shader.dir {
            Some(dir) => match ShaderSet::from_dir(dir) {
                Ok(set) => set,
                Err(e) => {
                    self.shader.error = Some(ShaderProblem { text: e.to_string(), at: None });
                    return;
                }
            },
            None => ShaderSet::builtin(),
        };
        let files = [&set.lecture, &set.render, &set.composite];
        if files.iter().any(|f| f.path.is_some() && f.text.trim().is_empty())
            || self.shader.requested.as_ref() == Some(&set)
        {
            return;
        }
        // After the empty-file check: a save in progress does not blank the editor.
        if let Some(editor) = self.shader.editor.as_mut() {
            editor.follow(&set);
        }
        let Some(rs) = self.paint.render_state().cloned() else { return };
        self.shader.requested = Some(set.clone());
        let (tx, rx) = mpsc::channel();
        let spawned = std::thread::Builder::new().name("shadelab shader load".into()).spawn(move || {
            let result = compile(&rs.device, &rs.queue, &set);
            let _ = tx.send((set, result));
        });
        match spawned {
            Ok(_) => self.shader.compiling = Some(rx),
            Err(e) => self.shader.error = Some(ShaderProblem { text: e.to_string(), at: None }),
        }
    }

    /// Each frame: a change in the folder starts a load; a finished load is swapped in.
    pub(super) fn poll_shaders(&mut self, ctx: &egui::Context) {
        if let Ok(mut waker) = self.shader.waker.lock()
            && waker.is_none()
        {
            *waker = Some(ctx.clone());
        }
        let changed = self.shader.changes.as_ref().is_some_and(|rx| {
            let names = |r: &DebounceEventResult| match r {
                Ok(events) => events.iter().any(|e| {
                    e.paths.iter().any(|p| p.file_name().is_some_and(|n| SHADER_FILES.iter().any(|f| n == *f)))
                }),
                Err(_) => false,
            };
            // Every pending event is drained, not only up to the first match.
            rx.try_iter().filter(names).count() > 0
        });
        if changed {
            self.reload_shaders();
        }
        let done = self.shader.compiling.as_ref().and_then(|rx| rx.try_recv().ok());
        if let Some((set, result)) = done {
            self.shader.compiling = None;
            self.shader.loads += 1;
            match result {
                Ok(renderer) => self.swap_in(&set, renderer),
                Err(problem) => self.shader.error = Some(problem),
            }
            ctx.request_repaint();
        } else if self.shader.busy() {
            ctx.request_repaint_after(Duration::from_millis(30));
        }
    }

    fn swap_in(&mut self, set: &ShaderSet, renderer: Renderer) {
        let Some(device) = self.paint.render_state().map(|rs| rs.device.clone()) else { return };
        match self.paint.with(|res| res.replace_shaders(&device, set, renderer)) {
            None => {}
            Some(Ok(())) => self.shader.error = None,
            Some(Err(at)) => self.shader.error = Some(ShaderProblem { text: at.to_string(), at: Some(at) }),
        }
    }

    /// The banner at the viewport's top edge while an edit fails.
    pub(super) fn shader_banner(&mut self, ctx: &egui::Context) {
        let (Some(problem), Some([x, y, w, _])) = (self.shader.error.clone(), self.viewport_px) else { return };
        let ppp = ctx.pixels_per_point();
        let (x, y, w) = (x as f32 / ppp, y as f32 / ppp, w as f32 / ppp);
        let mut revert = false;
        egui::Area::new(egui::Id::unique("shader banner")).fixed_pos(egui::pos2(x, y)).show(ctx, |ui| {
            egui::Frame::NONE.fill(egui::Color32::from_rgb(120, 20, 20)).inner_margin(6.0).show(ui, |ui| {
                ui.set_width((w - 12.0).max(0.0));
                ui.horizontal_wrapped(|ui| {
                    let text = format!("showing the last good shader — error at {}", problem.text);
                    ui.label(egui::RichText::new(text).color(egui::Color32::WHITE));
                    revert = ui.button("revert to built-in").clicked();
                });
            });
        });
        if revert {
            self.revert_shaders();
        }
    }

    /// "Edit shaders…": copies the built-in files into the folder in the path field, makes it
    /// the shader folder and opens `lecture.wgsl` in the editor.
    pub fn edit_shaders_in(&mut self, dir: PathBuf) {
        // An empty field would mean the working folder: the copies would land wherever the
        // app was started.
        if dir.as_os_str().is_empty() {
            self.error("no shader folder: type or pick a folder for the shader copies");
            return;
        }
        if let Err(e) = std::fs::create_dir_all(&dir) {
            self.error(format!("cannot create {}: {e}", dir.display()));
            return;
        }
        let kept = match crate::gpu::copy_builtin_to(&dir) {
            Ok(kept) => kept,
            Err(e) => {
                self.error(e.to_string());
                return;
            }
        };
        self.set_shader_dir(dir.clone());
        self.open_in_editor(LECTURE_FILE);
        self.shader.show = true;
        if kept > 0 {
            self.info(format!("{kept} shader files already in {} were kept as they are", dir.display()));
        }
    }
}

/// Everything a load checks, on the loading thread: the composite's naga validation, then the
/// scene's renderer (naga, the module and the general pipeline in error scopes).
fn compile(device: &wgpu::Device, queue: &wgpu::Queue, set: &ShaderSet) -> Result<Renderer, ShaderProblem> {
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
