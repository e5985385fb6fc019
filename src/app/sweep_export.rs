//! "Export sweep…": each numeric control's context menu opens a dialog that renders the
//! control's field swept over a range into an animated PNG or GIF ([`crate::sweep`]). This
//! room holds the dialog's values and the export in flight: a worker thread with its own
//! `gpu::Renderer` on the window's device, its progress and its cancel flag. What the app
//! does with it is in `sweep_export_ui.rs`.

use std::ops::RangeInclusive;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::thread::JoinHandle;

use egui::{Response, Slider, Ui};

use crate::gpu::Renderer;
use crate::presets::Preset;
use crate::sweep::{self, Sweep, SweepError};

/// The size a new dialog starts with when the viewport's is not known yet.
pub const DEFAULT_SIZE: [u32; 2] = [800, 600];

/// What a control's "Export sweep…" asks for: its dotted field, its label and its range.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SweepRequest {
    pub field: String,
    pub name: String,
    pub range: (f64, f64),
}

fn request_id() -> egui::Id {
    egui::Id::unique("shadelab sweep request")
}

/// The request the controls left this frame (taken: it opens the dialog once).
pub(super) fn take_request(ctx: &egui::Context) -> Option<SweepRequest> {
    ctx.data_mut(|d| d.remove_temp::<SweepRequest>(request_id()))
}

/// A slider for the dotted params `field` whose context menu (right click) has "Export
/// sweep…" over the slider's own range. The controls know only the params; the request goes
/// through egui's memory to the app, which opens the dialog.
/// `style` adds the rest (`|s| s.logarithmic(true)`).
pub(super) fn sweep_slider<N: egui::emath::Numeric>(
    ui: &mut Ui,
    value: &mut N,
    range: RangeInclusive<N>,
    text: &str,
    field: &str,
    style: impl FnOnce(Slider<'_>) -> Slider<'_>,
) -> Response {
    let (lo, hi, before) = (range.start().to_f64(), range.end().to_f64(), *value);
    let response = ui.add(style(Slider::new(value, range).text(text)));
    // egui's slider jumps to the pointer on any button: a right click opens the menu only.
    if response.changed() && ui.input(|i| i.pointer.secondary_down() || i.pointer.secondary_released()) {
        *value = before;
    }
    // The slider part senses drags only: a menu on the whole control (slider, number, label).
    response.container_context_menu(|ui| {
        if ui
            .button("Export sweep…")
            .on_hover_text("Render this value swept over a range as an animated PNG or GIF")
            .clicked()
        {
            let request = SweepRequest { field: field.to_owned(), name: text.to_owned(), range: (lo, hi) };
            ui.ctx().data_mut(|d| d.insert_temp(request_id(), request));
            ui.close();
        }
    });
    response
}

/// The dialog's values, as the user edits them.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepForm {
    /// The field (`B.specular.blinn_exponent` for view B of a comparison), its range, frames,
    /// rate, ease, there and back, label and plot.
    pub sweep: Sweep,
    /// The control's label ("Blinn-Phong exponent"), for the dialog.
    pub name: String,
    pub size: [u32; 2],
    /// The output file (`.png`: animated PNG, `.gif`); never overwritten.
    pub out: String,
}

impl SweepForm {
    /// The dialog for `request` over the dotted `field` (the request's, with its view's
    /// letter when comparing): the control's range, `shadelab render --sweep`'s defaults
    /// (60 frames, one per whole number for an integer field, 30 fps), the size `size`.
    pub fn new(request: SweepRequest, field: &str, size: [u32; 2]) -> Self {
        let (from, to) = request.range;
        let out = format!("sweep-{}.png", request.field.replace('.', "-"));
        Self { sweep: Sweep::new(field, from, to), name: request.name, size, out }
    }
}

/// How an export ended.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepEnd {
    Written(PathBuf),
    Cancelled,
    /// The one-line message.
    Failed(String),
}

/// An export in flight: frames done of the total, the cancel flag, the worker.
pub struct SweepJob {
    pub path: PathBuf,
    done: Arc<AtomicUsize>,
    total: Arc<AtomicUsize>,
    cancel: Arc<AtomicBool>,
    worker: Option<JoinHandle<SweepEnd>>,
}

impl SweepJob {
    /// Starts `sweep` of `start` at `size` into `path` on a worker thread, with a renderer of
    /// its own on `device` (the window's: no second device, and the frame never waits for
    /// it). `repaint` is called after each frame, so the window shows the progress.
    pub fn start(
        sweep: Sweep,
        start: Preset,
        size: [u32; 2],
        path: PathBuf,
        gpu: (wgpu::Device, wgpu::Queue),
        repaint: impl Fn() + Send + 'static,
    ) -> Self {
        let total = Arc::new(AtomicUsize::new(sweep.values().len()));
        let (done, cancel) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicBool::new(false)));
        let (d, t, c, out) = (done.clone(), total.clone(), cancel.clone(), path.clone());
        let worker = std::thread::spawn(move || {
            let end = run(&sweep, &start, size, &out, &gpu, &mut |i, n| {
                d.store(i, Ordering::SeqCst);
                t.store(n, Ordering::SeqCst);
                repaint();
                !c.load(Ordering::SeqCst)
            });
            repaint();
            end
        });
        Self { path, done, total, cancel, worker: Some(worker) }
    }

    /// Frames written so far and the sweep's frame count.
    pub fn progress(&self) -> (usize, usize) {
        (self.done.load(Ordering::SeqCst), self.total.load(Ordering::SeqCst))
    }

    /// Asks the worker to stop after its current frame (it then writes nothing).
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::SeqCst);
    }

    pub fn cancelling(&self) -> bool {
        self.cancel.load(Ordering::SeqCst)
    }

    /// How it ended, once the worker has (`None` while it runs).
    pub fn finished(&mut self) -> Option<SweepEnd> {
        if !self.worker.as_ref()?.is_finished() {
            return None;
        }
        let worker = self.worker.take()?;
        Some(worker.join().unwrap_or_else(|_| SweepEnd::Failed("the sweep's worker thread panicked".into())))
    }
}

fn run(
    sweep: &Sweep,
    start: &Preset,
    size: [u32; 2],
    out: &std::path::Path,
    (device, queue): &(wgpu::Device, wgpu::Queue),
    progress: &mut dyn FnMut(usize, usize) -> bool,
) -> SweepEnd {
    let mut renderer = match Renderer::new(device, queue) {
        Ok(r) => r,
        Err(e) => return SweepEnd::Failed(crate::error::chain(&e)),
    };
    match sweep::export(sweep, start, (size[0], size[1]), out, &mut renderer, progress) {
        Ok(()) => SweepEnd::Written(out.to_owned()),
        Err(SweepError::Cancelled) => SweepEnd::Cancelled,
        Err(e) => SweepEnd::Failed(crate::error::chain(&e)),
    }
}

/// The sweep export's room: the dialog (when open), the export in flight and how the last
/// one ended.
#[derive(Default)]
pub struct SweepExport {
    pub form: Option<SweepForm>,
    /// The last refusal or failure, one line, shown in the dialog.
    pub error: Option<String>,
    pub job: Option<SweepJob>,
    pub last: Option<SweepEnd>,
}

impl SweepExport {
    pub fn running(&self) -> bool {
        self.job.is_some()
    }
}
