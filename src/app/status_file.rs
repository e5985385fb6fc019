//! The status file (`SHADELAB_STATUS_FILE`), for the smoke test and scripts: the viewport's
//! place, the render and frame counters, the frame pace, the live shader edits' times
//! (`shader_reload_ms_p50`/`_p95`, `shader_reload_count`), the exercise verdicts' times
//! (`exercise_verdict_ms_p50`/`_p95`, `exercise_verdict_count`) and, with `SHADELAB_STATUS_WIDGET`,
//! one control's rectangle.

use std::path::PathBuf;
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use super::pace::FramePace;
use super::ui_clock::UiTimes;

/// Where the status file goes and what the window counted for it.
pub(super) struct StatusFile {
    /// `SHADELAB_STATUS_FILE`: the path, and the text last written there.
    pub(super) target: Option<(PathBuf, String)>,
    /// `SHADELAB_STATUS_WIDGET`: the control whose rectangle the status file gives.
    pub(super) widget: Option<String>,
    /// When the status file was last written (a change of the counters alone: at most every
    /// `STATUS_EVERY`).
    pub(super) written: Instant,
    pub(super) frames: u64,
    /// Intervals between painted frames.
    pub(super) pace: FramePace,
    /// egui's pass with the app's `ui` per frame (`ui_clock`).
    pub(super) ui: UiTimes,
    /// The UI thread's whole frame less the present (eframe's `cpu_usage`: the pass,
    /// tessellation, egui-wgpu's buffers and recording, the submit).
    pub(super) busy: FramePace,
    /// The thread that writes the file (started with the first write).
    writer: Option<Writer>,
}

/// Writes the status file off the UI thread: each write is a synced temporary file renamed
/// over the target, ~8 ms on this VM's disk, which in the window's thread was a fifth of its
/// time per dragged frame (the render counter changes every frame). Only the newest text
/// queued is written; dropping the writer writes what is queued and waits for it.
struct Writer {
    queue: Option<mpsc::Sender<Job>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

/// What the writer thread is asked to do.
enum Job {
    Write(PathBuf, String),
    /// Answer once everything asked before is written.
    Flush(mpsc::Sender<()>),
}

impl Writer {
    fn start() -> std::io::Result<Self> {
        let (queue, jobs) = mpsc::channel::<Job>();
        let thread = std::thread::Builder::new().name("status file".into()).spawn(move || {
            while let Ok(job) = jobs.recv() {
                let mut batch = vec![job];
                batch.extend(jobs.try_iter());
                // Only the newest text is written; every flush in the batch is answered after it.
                if let Some(Job::Write(path, text)) = batch.iter().rev().find(|j| matches!(j, Job::Write(..))) {
                    // A failed write is retried with the next change; the file is for scripts.
                    let _ = crate::files::write_bytes(path, text.as_bytes());
                }
                for job in batch {
                    if let Job::Flush(done) = job {
                        let _ = done.send(());
                    }
                }
            }
        })?;
        Ok(Self { queue: Some(queue), thread: Some(thread) })
    }

    /// Waits until everything queued so far is written.
    fn flush(&self) {
        let (done, wait) = mpsc::channel();
        if self.queue.as_ref().is_some_and(|q| q.send(Job::Flush(done)).is_ok()) {
            let _ = wait.recv();
        }
    }
}

impl Drop for Writer {
    fn drop(&mut self) {
        drop(self.queue.take());
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

impl StatusFile {
    /// As the environment says (nothing is written without `SHADELAB_STATUS_FILE`).
    pub(super) fn from_env(ctx: &egui::Context) -> Self {
        Self {
            target: std::env::var_os("SHADELAB_STATUS_FILE").map(|p| (PathBuf::from(p), String::new())),
            widget: std::env::var("SHADELAB_STATUS_WIDGET").ok(),
            written: Instant::now(),
            frames: 0,
            pace: FramePace::default(),
            ui: super::ui_clock::install(ctx),
            busy: FramePace::default(),
            writer: None,
        }
    }

    /// Queues `text` for the file at `path`; false if the writer thread could not start.
    pub(super) fn send(&mut self, path: PathBuf, text: String) -> bool {
        if self.writer.is_none() {
            self.writer = Writer::start().ok();
        }
        let queue = self.writer.as_ref().and_then(|w| w.queue.as_ref());
        queue.is_some_and(|q| q.send(Job::Write(path, text)).is_ok())
    }

    /// Waits until the texts queued so far are in the file (tests read it after a frame).
    pub(super) fn flush(&self) {
        if let Some(writer) = &self.writer {
            writer.flush();
        }
    }
}

/// The status file's lines that change with every frame (see `write_status_file`).
pub(super) const COUNTERS: [&str; 5] = ["frames ", "frame_ms_", "prepare_ms_", "ui_ms_", "busy_ms_"];
pub(super) const STATUS_EVERY: Duration = Duration::from_millis(250);

/// `SHADELAB_STATUS_WIDGET=PATH` (a control's params path, e.g. `specular.blinn_exponent`):
/// the status file gives that control's rectangle, `widget PATH X Y W H` in physical pixels,
/// so that a script can drag it with xdotool (`scripts/measure-drag --slider PATH`). A
/// slider's rail is the rectangle's left `slider_width` (100 points).
pub(super) fn watched_id() -> egui::Id {
    egui::Id::unique("shadelab status widget")
}

/// Called for every marked control (`lecture_ui::Mark`): keeps the watched one's rectangle.
pub(super) fn watch_widget(ui: &egui::Ui, rect: egui::Rect, path: &str) {
    let watched: Option<Arc<String>> = ui.data(|d| d.get_temp(watched_id()));
    if watched.is_some_and(|w| *w == path) {
        ui.data_mut(|d| d.insert_temp(watched_id().with("rect"), rect));
    }
}
