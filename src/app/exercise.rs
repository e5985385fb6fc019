//! The window's exercise mode (`shadelab exercise start`): the exercise, its file and the
//! file's watcher, the checks in flight and the last verdict. A code exercise's file is
//! checked after every save by `shadelab exercise check` in a child process (the GPU grading
//! of a student's shader, which may never end, stays out of the window), and drawn live only
//! once another child has timed one of its frames under [`FRAME_LIMIT_MS`].

use std::path::PathBuf;
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::time::{Duration, Instant};

use notify_debouncer_full::notify::RecommendedWatcher;
use notify_debouncer_full::{DebounceEventResult, Debouncer, RecommendedCache};

use super::shader_edit::ShaderProblem;
use crate::Params;
pub use crate::exercise::ChildOutput;
use crate::exercise::{Exercise, Grade, Progress, spawn_child, wait_child};
use crate::gpu::ShaderSet;

/// A student's shader whose frame takes longer than this is not drawn live (until the next
/// save): the window would freeze that long on every frame it draws.
pub const FRAME_LIMIT_MS: f64 = 1000.0;
/// The checks' budget (`exercise check --timeout`): the built-in checks take about a second
/// on lavapipe, so ten leaves room for a loaded machine and still ends an endless loop.
pub const CHECK_TIMEOUT_S: f64 = 10.0;
/// What a child may take beyond its own budget (starting, opening a GPU) before the window
/// kills it.
pub const CHILD_GRACE_S: f64 = 5.0;
/// A measurement exercise is checked this long after the controls stop changing.
pub const MEASURE_DEBOUNCE_S: f64 = 0.6;
/// The pane size a frame is timed at before the window has drawn one.
pub const DEFAULT_PANE: (u32, u32) = (480, 360);

/// Exercises in the window: the one open, the passes, and where checks run.
#[derive(Default)]
pub struct ExerciseRoom {
    pub open: Option<ExerciseState>,
    /// Which exercises passed, and when (the settings file's, loaded at start).
    pub progress: Progress,
    /// The program that runs checks: else `SHADELAB_EXE`, else this executable (tests run
    /// inside the test binary, so they name shadelab's).
    pub program: Option<PathBuf>,
    /// `XDG_DATA_HOME` for the checks' processes, which record passes in the settings file
    /// there (tests point it at a temporary folder).
    pub child_data_home: Option<PathBuf>,
    /// The checks' budget in seconds; `None`: [`CHECK_TIMEOUT_S`] (tests shorten it).
    pub check_timeout_s: Option<f64>,
    /// From each save to its verdict in the panel, over the last ones (the status file's
    /// `exercise_verdict_ms_p50`), and how many were timed.
    pub verdict_ms: super::pace::FramePace,
    pub verdicts_timed: u64,
}

impl ExerciseRoom {
    /// The checks' budget in seconds.
    pub fn timeout(&self) -> f64 {
        self.check_timeout_s.unwrap_or(CHECK_TIMEOUT_S)
    }

    /// The program to run `exercise check` with.
    pub fn program(&self) -> Result<PathBuf, String> {
        if let Some(p) = &self.program {
            return Ok(p.clone());
        }
        if let Some(p) = std::env::var_os("SHADELAB_EXE").filter(|p| !p.is_empty()) {
            return Ok(p.into());
        }
        std::env::current_exe().map_err(|e| format!("shadelab's program was not found to run the checks: {e}"))
    }
}

/// The in-app editor on the exercise's file.
#[derive(Debug, Clone, Default)]
pub struct ExerciseEditor {
    pub text: String,
    /// The text as last read or written (unsaved edits: `text != disk`).
    pub disk: String,
}

/// The open exercise.
pub struct ExerciseState {
    pub exercise: Exercise,
    /// The student's file (code exercises).
    pub file: Option<PathBuf>,
    pub(super) watcher: Option<Debouncer<RecommendedWatcher, RecommendedCache>>,
    pub(super) changes: Option<mpsc::Receiver<DebounceEventResult>>,
    /// The UI's context for the watcher's and the jobs' threads to ask for a frame.
    pub(super) waker: Arc<Mutex<Option<egui::Context>>>,
    /// The file's text last checked: an unchanged save is not checked again.
    pub(super) checked_text: Option<String>,
    /// A save (or the start) waits to be checked on the next frame.
    pub(super) check_due: bool,
    pub(super) run: Option<Run>,
    pub(super) generation: u64,
    /// The last verdict, and the generation it is of.
    pub grade: Option<Grade>,
    /// The file does not compile or breaks a rule (the verdict before it stays).
    pub problem: Option<ShaderProblem>,
    /// Why the file's shader is not drawn live (too slow, the checks did not finish).
    pub not_live: Option<String>,
    /// The generation drawn live; `None`: none of the student's yet.
    pub live: Option<u64>,
    /// Checks finished, good or not (tests wait on it).
    pub checks_done: u64,
    /// Hints revealed, 0 to 3.
    pub hints_shown: usize,
    /// The check the verdict panel shows, and its image.
    pub selected: usize,
    pub image: usize,
    /// "Show failing pixels": the selected check's scene in the viewport, its mask over it.
    pub show_mask: bool,
    /// The scene before the mask was shown (restored after).
    pub(super) before_mask: Option<Params>,
    /// Each check's images' scenes (`None`: a row of samples), computed on a thread.
    pub scenes: Option<Vec<Vec<Option<Params>>>>,
    pub(super) scenes_rx: Option<mpsc::Receiver<Vec<Vec<Option<Params>>>>>,
    pub editor: ExerciseEditor,
    /// Measurement exercises: the check in flight, the params it grades and the last change.
    pub(super) measure: Option<(Params, mpsc::Receiver<Result<Grade, String>>)>,
    pub(super) measured: Option<Params>,
    pub(super) seen: Option<Params>,
    pub(super) changed_at: Option<Instant>,
    pub(super) markdown: egui_commonmark::CommonMarkCache,
    /// The mask's texture and what it shows (check, image, generation).
    pub(super) mask_texture: Option<((usize, usize, u64), egui::TextureHandle)>,
    /// The f64 reference's texture and its generation.
    pub(super) ref_texture: Option<(u64, egui::TextureHandle)>,
    /// The save being checked next, when it was seen.
    pub(super) saved_at: Option<Instant>,
    /// The live run's loader after its shaders were installed: its general pipelines.
    pub(super) later: Option<mpsc::Receiver<super::shader_edit::Loaded>>,
    /// "difference": |yours − f64 reference| in place of yours.
    pub difference: bool,
}

impl ExerciseState {
    pub fn new(exercise: Exercise, file: Option<PathBuf>) -> Self {
        let check_due = file.is_some();
        Self {
            exercise,
            file,
            watcher: None,
            changes: None,
            waker: Arc::default(),
            checked_text: None,
            check_due,
            run: None,
            generation: 0,
            grade: None,
            problem: None,
            not_live: None,
            live: None,
            checks_done: 0,
            hints_shown: 0,
            selected: 0,
            image: 0,
            show_mask: false,
            before_mask: None,
            scenes: None,
            scenes_rx: None,
            editor: ExerciseEditor::default(),
            measure: None,
            measured: None,
            seen: None,
            ref_texture: None,
            later: None,
            saved_at: None,
            changed_at: None,
            markdown: Default::default(),
            mask_texture: None,
            difference: false,
        }
    }

    /// A check of the file or of the controls is running.
    pub fn busy(&self) -> bool {
        self.check_due || self.run.as_ref().is_some_and(|r| r.check.is_some()) || self.measure.is_some()
    }

    /// A save's checks, frame timing or compile are still to be collected.
    pub fn live_pending(&self) -> bool {
        self.run.is_some()
    }

    /// The file's name as messages show it.
    pub fn file_name(&self) -> String {
        self.file.as_ref().and_then(|f| f.file_name()).map_or_else(String::new, |n| n.to_string_lossy().into_owned())
    }
}

/// One save's checks: the verdict's child, the frame's child and the window's own compile of
/// the student's shader, all off the UI thread.
pub struct Run {
    /// When the save was seen (the watcher's event, or the in-app editor's write), for the
    /// status file's `exercise_verdict_ms`.
    pub saved_at: Option<Instant>,
    pub generation: u64,
    pub set: ShaderSet,
    pub check: Option<ChildJob>,
    pub frame: Option<ChildJob>,
    /// The live-edit loader's messages (`shader_edit::load`): the shaders, then the general
    /// pipelines; kept after the gate for the latter.
    pub(super) compile: Option<mpsc::Receiver<super::shader_edit::Loaded>>,
    pub(super) cancel: Arc<AtomicBool>,
    pub grade: Option<Grade>,
    /// The frame's time, or why there is none.
    pub frame_ms: Option<Result<f64, String>>,
    /// The compiled shaders, not yet installed: they draw only once the gate says so.
    pub(super) shaders: Option<Result<super::shader_edit::NewParts, ShaderProblem>>,
    /// General pipelines compiled before the gate, added with the shaders.
    pub(super) more: Vec<crate::gpu::MorePipelines>,
}

/// A child process on its own thread; dropped, it is killed (a new save makes the old check
/// moot).
pub struct ChildJob {
    rx: mpsc::Receiver<ChildOutput>,
    cancel: Arc<AtomicBool>,
}

impl Drop for ChildJob {
    fn drop(&mut self) {
        self.cancel.store(true, Ordering::Relaxed);
    }
}

impl ChildJob {
    /// Starts `program args` with `env`, killed after `limit`; `waker` is asked for a frame
    /// when it ends.
    pub fn start(
        program: &std::path::Path,
        args: &[String],
        env: &[(String, PathBuf)],
        limit: Duration,
        waker: Arc<Mutex<Option<egui::Context>>>,
    ) -> Result<Self, String> {
        let mut cmd = Command::new(program);
        cmd.args(args);
        for (k, v) in env {
            cmd.env(k, v);
        }
        let child = spawn_child(cmd).map_err(|e| format!("the check did not start ({}): {e}", program.display()))?;
        let (tx, rx) = mpsc::channel();
        let cancel = Arc::new(AtomicBool::new(false));
        let stop = Arc::clone(&cancel);
        let spawned = std::thread::Builder::new().name("shadelab exercise check".into()).spawn(move || {
            let _ = tx.send(wait_child(child, limit, &stop));
            if let Some(ctx) = waker.lock().ok().and_then(|c| c.clone()) {
                ctx.request_repaint();
            }
        });
        spawned.map_err(|e| format!("the check's thread did not start: {e}"))?;
        Ok(Self { rx, cancel })
    }

    /// The output once the child has ended.
    pub fn poll(&self) -> Option<ChildOutput> {
        self.rx.try_recv().ok()
    }
}

/// The verdict in a check's output, or what went wrong.
pub fn parse_grade(out: &ChildOutput) -> Result<Grade, String> {
    if out.code.is_none() {
        return Err("the check's process did not end in time and was stopped".into());
    }
    serde_json::from_str::<Grade>(&out.stdout).map_err(|_| {
        let said = out.stderr.trim();
        if said.is_empty() {
            format!("the check gave no verdict (exit status {:?})", out.code)
        } else {
            said.to_owned()
        }
    })
}

/// The frame time in a `--frame-ms` child's output, or why there is none.
pub fn parse_frame(out: &ChildOutput, timeout: f64) -> Result<f64, String> {
    let Some(_) = out.code else {
        return Err(format!("one frame took longer than {:.0} s, and was stopped", timeout + CHILD_GRACE_S));
    };
    serde_json::from_str::<serde_json::Value>(&out.stdout)
        .ok()
        .and_then(|v| v.get("frame_ms").and_then(|m| m.as_f64()))
        .ok_or_else(|| {
            let said = out.stderr.trim();
            if said.is_empty() {
                "its frame was not timed".to_owned()
            } else {
                format!("its frame was not timed: {said}")
            }
        })
}

/// The failing pixels' colour over the student's image (magenta: in no scene of the lecture).
const MASK_COLOUR: egui::Color32 = egui::Color32::from_rgba_premultiplied(230, 0, 200, 210);

/// The text with the glyphs egui's built-in fonts lack replaced (they would panic in tests
/// and draw as boxes in the window): the catalogue's texts write ꟻLIP and the marks ✓ ✗.
pub fn shown(text: &str) -> String {
    text.replace('ꟻ', "F").replace('✓', "ok").replace('✗', "×").replace('→', "->")
}

/// The selected check's failing pixels as a texture (transparent where they pass), made once
/// per verdict, check and image.
pub fn mask_texture(ctx: &egui::Context, state: &mut ExerciseState) -> Option<egui::TextureHandle> {
    let key = (state.selected, state.image, state.checks_done);
    if let Some((k, t)) = &state.mask_texture
        && *k == key
    {
        return Some(t.clone());
    }
    let check = state.grade.as_ref()?.checks.get(state.selected)?;
    let (w, h) = (check.width as usize, check.height as usize);
    let failed = check.failed_in(state.image);
    if w == 0 || h == 0 || failed.len() != w * h {
        return None;
    }
    let pixels = failed.iter().map(|&f| if f { MASK_COLOUR } else { egui::Color32::TRANSPARENT }).collect();
    let image = egui::ColorImage { size: [w, h], source_size: egui::vec2(w as f32, h as f32), pixels };
    let texture = ctx.load_texture("exercise mask", image, egui::TextureOptions::NEAREST);
    state.mask_texture = Some((key, texture.clone()));
    Some(texture)
}
