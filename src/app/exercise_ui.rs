//! What the app does in exercise mode: opening an exercise, noticing saves, running the
//! checks off the UI thread, drawing the student's shader live once it is known to be fast
//! enough, and recording passes.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, mpsc};
use std::time::Duration;

use notify_debouncer_full::notify::RecursiveMode;
use notify_debouncer_full::{DebounceEventResult, new_debouncer};

use super::exercise::{CHILD_GRACE_S, ChildJob, DEFAULT_PANE, ExerciseState, Run};
use super::shader_edit::{LoadJob, ShaderProblem, load};
use super::{ShadelabApp, run_window_with};
use crate::exercise::{Catalogue, Exercise, Kind, Measure};
use crate::files::Kind as FileKind;

impl ShadelabApp {
    /// Opens `exercise` (a code exercise on `file`, which is watched); the exercise open
    /// before is closed.
    pub fn open_exercise(&mut self, exercise: Exercise, file: Option<PathBuf>) {
        self.close_exercise();
        let name = exercise.name.clone();
        let mut state = ExerciseState::new(exercise, file.clone());
        match &state.exercise.kind {
            Kind::Code(code) => {
                self.params = crate::exercise::first_scene(&state.exercise);
                let (f, checks) = (code.harness_function(), code.checks.clone());
                let (tx, rx) = mpsc::channel();
                // The scenes of every check's images, for "show failing pixels" (f64 work).
                let spawned = std::thread::Builder::new().name("shadelab exercise scenes".into()).spawn(move || {
                    let scenes = checks
                        .iter()
                        .map(|c| {
                            f.and_then(|f| crate::exercise::check_inputs(f, c).ok())
                                .map_or_else(Vec::new, |i| i.images.into_iter().map(|i| i.params).collect())
                        })
                        .collect();
                    let _ = tx.send(scenes);
                });
                if spawned.is_ok() {
                    state.scenes_rx = Some(rx);
                }
            }
            Kind::Measure(m) => {
                let (preset, model) = match m {
                    Measure::BlinnMatchesPhong { .. } => ("phong-8", Some(crate::scene::SpecularModel::BlinnPhong)),
                    Measure::AttenuationRange { .. } => ("attenuation-klq", None),
                };
                if let Ok(mut p) = crate::presets::load(preset) {
                    if let Some(model) = model {
                        p.specular.model = model;
                    }
                    self.params = p;
                    self.preset = Some(preset.into());
                }
            }
        }
        self.single_view();
        self.inspector.false_colour = super::FalseColour::Off;
        if let Some(path) = &file {
            match crate::files::read_text(path, FileKind::Shader) {
                Ok(text) => state.editor = super::exercise::ExerciseEditor { disk: text.clone(), text },
                Err(e) => self.error(e.to_string()),
            }
            self.watch_exercise_file(&mut state, path);
        }
        self.exercises.open = Some(state);
        self.info(format!("exercise {name}"));
    }

    /// The file's folder watched (editors replace a file on save), events for its name only.
    fn watch_exercise_file(&mut self, state: &mut ExerciseState, path: &Path) {
        let Some(dir) = path.parent().map(|d| if d.as_os_str().is_empty() { Path::new(".") } else { d }) else {
            return;
        };
        let (tx, rx) = mpsc::channel();
        let waker = state.waker.clone();
        let handler = move |result: DebounceEventResult| {
            let _ = tx.send(result);
            if let Some(ctx) = waker.lock().ok().and_then(|c| c.clone()) {
                ctx.request_repaint();
            }
        };
        // An editor's save is an atomic rename (the empty-file check skips a half-written
        // one): a short debounce, as the shader folder's.
        match new_debouncer(Duration::from_millis(15), None, handler) {
            Ok(mut watcher) => match watcher.watch(dir, RecursiveMode::NonRecursive) {
                Ok(()) => (state.watcher, state.changes) = (Some(watcher), Some(rx)),
                Err(e) => self.error(format!("{} is not watched: {e}; save in the window", dir.display())),
            },
            Err(e) => self.error(format!("the exercise file cannot be watched: {e}")),
        }
    }

    /// Leaves exercise mode: its checks are stopped and the built-in shaders come back.
    pub fn close_exercise(&mut self) {
        let Some(state) = self.exercises.open.take() else { return };
        if state.live.is_some() {
            self.revert_shaders();
        }
        if let Some(p) = state.before_mask {
            self.params = p;
        }
    }

    /// Opens another built-in exercise: its file beside the open one's (or in the data
    /// folder's exercises folder), the stub written if there is none.
    pub fn open_exercise_named(&mut self, name: &str) {
        let exercise = match Catalogue::builtin().and_then(|c| c.get(name).cloned()) {
            Ok(e) => e,
            Err(e) => return self.error(e.to_string()),
        };
        let file = match &exercise.kind {
            Kind::Code(code) => {
                let dir = self
                    .exercises
                    .open
                    .as_ref()
                    .and_then(|s| s.file.as_ref())
                    .and_then(|f| f.parent().map(Path::to_path_buf))
                    .or_else(|| super::settings::path().and_then(|p| p.parent().map(|d| d.join("exercises"))));
                let Some(dir) = dir else { return self.error("no folder for the exercise's file: set HOME") };
                let path = dir.join(format!("{}.wgsl", exercise.name));
                if std::fs::symlink_metadata(&path).is_err() {
                    let written = std::fs::create_dir_all(&dir).map_err(|e| e.to_string()).and_then(|()| {
                        let stub = crate::exercise::stub(&exercise, code);
                        crate::files::write_bytes(&path, stub.as_bytes()).map_err(|e| e.to_string())
                    });
                    if let Err(e) = written {
                        return self.error(format!("{}: not written: {e}", path.display()));
                    }
                }
                Some(path)
            }
            Kind::Measure(_) => None,
        };
        self.open_exercise(exercise, file);
    }

    /// The in-app editor's Save: written atomically; the check starts now (the watcher's
    /// event for it finds the text already checked).
    pub fn save_exercise_file(&mut self) {
        let Some(state) = self.exercises.open.as_mut() else { return };
        let Some(path) = state.file.clone() else { return };
        let text = state.editor.text.clone();
        match crate::files::write_bytes(&path, text.as_bytes()) {
            Ok(()) => {
                state.editor.disk = text;
                state.check_due = true;
                state.saved_at.get_or_insert_with(std::time::Instant::now);
            }
            Err(e) => self.error(format!("not saved: {e}")),
        }
    }

    /// Each frame: saves noticed, checks started and collected, the measurement debounced.
    pub(super) fn exercise_frame(&mut self, ctx: &egui::Context) {
        let Some(state) = self.exercises.open.as_mut() else { return };
        if let Ok(mut waker) = state.waker.lock()
            && waker.is_none()
        {
            *waker = Some(ctx.clone());
        }
        if let Some(scenes) = state.scenes_rx.as_ref().and_then(|rx| rx.try_recv().ok()) {
            state.scenes = Some(scenes);
            state.scenes_rx = None;
        }
        let name = state.file_name();
        // The earliest event of the file: when the watcher saw the save (its rename).
        let changed = state.changes.as_ref().and_then(|rx| {
            // Every pending event drained, not only up to the first of ours.
            let results: Vec<DebounceEventResult> = rx.try_iter().collect();
            let ours = |e: &&notify_debouncer_full::DebouncedEvent| {
                e.paths.iter().any(|p| p.file_name().is_some_and(|n| *n == *name))
            };
            results.iter().flat_map(|r| r.iter().flatten()).filter(ours).map(|e| e.time).min()
        });
        if let Some(at) = changed {
            state.check_due = true;
            state.saved_at = Some(state.saved_at.map_or(at, |t| t.min(at)));
        }
        if state.check_due {
            state.check_due = false;
            self.start_exercise_check();
        }
        self.poll_exercise_run();
        self.poll_exercise_later();
        self.measure_frame(ctx);
        if self.exercises.open.as_ref().is_some_and(|s| s.busy() || s.run.is_some() || s.scenes_rx.is_some()) {
            // The jobs wake the window when they end; this is only the fallback.
            ctx.request_repaint_after(Duration::from_millis(100));
        }
    }

    /// Reads the file; a changed, non-empty text is checked: the rules and naga here (an
    /// error goes to the banner at once), the verdict, the frame's time and the compile for
    /// live drawing off the UI thread.
    fn start_exercise_check(&mut self) {
        let pane = self.viewport.viewport_px.map_or(DEFAULT_PANE, |[_, _, w, h]| (w.max(1), h.max(1)));
        let program = self.exercises.program();
        let data_home = self.exercises.child_data_home.clone();
        let timeout = self.exercises.timeout();
        // lecture.wgsl is in both the scene's shader and the composite's: both are rebuilt.
        let device = self.viewport.paint.render_state().map(|rs| rs.device.clone());
        let builders = device.and_then(|d| self.viewport.paint.with(|res| res.shader_builders(&d, true, true)));
        let Some(state) = self.exercises.open.as_mut() else { return };
        let (Some(path), Kind::Code(code)) = (state.file.clone(), &state.exercise.kind) else { return };
        let text = match crate::files::read_text(&path, FileKind::Shader) {
            Ok(t) => t,
            Err(e) => {
                state.problem = Some(ShaderProblem { text: e.to_string(), at: None });
                return;
            }
        };
        // An editor part-way through a save, or a save that changed nothing.
        if text.trim().is_empty() || state.checked_text.as_deref() == Some(text.as_str()) {
            return;
        }
        if state.editor.text == state.editor.disk {
            state.editor.text = text.clone();
        }
        state.editor.disk = text.clone();
        state.checked_text = Some(text.clone());
        let set = match crate::exercise::student_set(code, &state.file_name(), &text) {
            Ok(set) => set,
            Err(at) => {
                // The last good shader keeps drawing, and the last verdict stays.
                state.problem = Some(ShaderProblem { text: at.to_string(), at: Some(at) });
                state.run = None;
                state.checks_done += 1;
                return;
            }
        };
        state.problem = None;
        state.generation += 1;
        let program = match program {
            Ok(p) => p,
            Err(e) => {
                state.not_live = Some(e);
                return;
            }
        };
        // An older run's later pipelines are not worth the CPU.
        if let Some(old) = state.run.as_ref() {
            old.cancel.store(true, Ordering::Relaxed);
        }
        state.run = Some(start_jobs(state, &program, &path, (data_home, timeout), pane, set, builders));
    }
}

/// A save's three jobs: the verdict's child, the frame's child and the window's compile.
fn start_jobs(
    state: &mut ExerciseState,
    program: &Path,
    path: &Path,
    (data_home, timeout): (Option<PathBuf>, f64),
    pane: (u32, u32),
    set: crate::gpu::ShaderSet,
    builders: Option<(Option<crate::gpu::ShaderBuilder>, Option<super::paint::CompositeBuilder>)>,
) -> Run {
    let env: Vec<(String, PathBuf)> = data_home.into_iter().map(|d| ("XDG_DATA_HOME".to_owned(), d)).collect();
    let file = path.display().to_string();
    let name = state.exercise.name.clone();
    let base = ["exercise", "check", &name, "--shader", &file].map(String::from).to_vec();
    let mut check_args = base.clone();
    check_args.extend(["--json", "--masks", "--timeout"].map(String::from));
    check_args.push(format!("{timeout}"));
    let mut frame_args = base;
    frame_args.extend(["--worker".into(), "--frame-ms".into(), format!("{}x{}", pane.0, pane.1)]);
    let limit = Duration::from_secs_f64(timeout + CHILD_GRACE_S);
    let waker = state.waker.clone();
    let check = ChildJob::start(program, &check_args, &env, limit, waker.clone());
    let frame = ChildJob::start(program, &frame_args, &env, limit, waker.clone());
    let mut run = Run {
        saved_at: state.saved_at.take(),
        generation: state.generation,
        set: set.clone(),
        check: None,
        frame: None,
        compile: None,
        cancel: Arc::new(AtomicBool::new(false)),
        grade: None,
        frame_ms: None,
        shaders: None,
        more: Vec::new(),
    };
    match check {
        Ok(job) => run.check = Some(job),
        Err(e) => state.not_live = Some(e),
    }
    match frame {
        Ok(job) => run.frame = Some(job),
        Err(e) => run.frame_ms = Some(Err(e)),
    }
    // The window's own pipelines, compiled (never drawn before the gate) on a thread
    // meanwhile, by the live-edit loader: the views' pipelines, then the general ones.
    if let Some((render, composite)) = builders {
        let (tx, rx) = mpsc::channel();
        let job = LoadJob { set, render, composite, changed_at: None, cancel: run.cancel.clone() };
        let spawned = std::thread::Builder::new().name("shadelab exercise compile".into()).spawn(move || {
            load(job, |message| {
                let _ = tx.send(message);
                if let Some(ctx) = waker.lock().ok().and_then(|c| c.clone()) {
                    ctx.request_repaint();
                }
            });
        });
        if spawned.is_ok() {
            run.compile = Some(rx);
        }
    }
    // A check still running for an older save is dropped where this replaces it, and
    // its process killed.
    run
}

/// `shadelab exercise start`: the window in exercise mode on `file`.
pub fn run_exercise_window(exercise: Exercise, file: Option<PathBuf>) -> anyhow::Result<()> {
    let alternative = match &file {
        Some(f) => format!("`shadelab exercise check {} --shader {}`", exercise.name, f.display()),
        None => format!("`shadelab exercise check {} --params FILE`", exercise.name),
    };
    super::window::check_display(&alternative)?;
    run_window_with(move |app| app.open_exercise(exercise, file))
}
