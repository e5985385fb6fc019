//! The app's side of "Export sweep…": opening the dialog from a control's context menu, the
//! dialog itself, starting the export on its worker (after the library's check) and
//! collecting how it ended.

use std::path::PathBuf;

use egui::{DragValue, Ui};

use super::ShadelabApp;
use super::file_field::{PathKind, path_field_ui};
use super::sweep_export::{DEFAULT_SIZE, SweepEnd, SweepForm, SweepJob, take_request};
use crate::plot::PlotKind;
use crate::presets::Preset;
use crate::sweep::Ease;

/// What the dialog's buttons asked for this frame.
enum Action {
    None,
    Start,
    Cancel,
    Close,
}

impl ShadelabApp {
    /// Once a frame, after the controls: opens the dialog a context menu asked for, collects
    /// a finished export and draws the dialog.
    pub(super) fn sweep_export_frame(&mut self, ctx: &egui::Context) {
        if let Some(request) = take_request(ctx) {
            let size = self.viewport.render_px.filter(|s| s[0] > 0 && s[1] > 0).unwrap_or(DEFAULT_SIZE);
            let field = self.view_field(&request.field);
            (self.sweep.form, self.sweep.error) = (Some(SweepForm::new(request, &field, size)), None);
        }
        self.poll_sweep();
        self.sweep_window(ctx);
    }

    /// The dotted field the controls' `field` is in the scene being swept: while comparing,
    /// the selected view's (`B.field`: the controls edit that view; a plain field would set
    /// every view).
    fn view_field(&self, field: &str) -> String {
        if matches!(self.sweep_start(), Preset::Compare(_)) {
            format!("{}.{field}", crate::figure::LETTERS[self.compare.selected])
        } else {
            field.to_owned()
        }
    }

    /// The scene a sweep starts from: the views as shown (a comparison when there are
    /// several), as `shadelab render` would load them.
    pub fn sweep_start(&self) -> Preset {
        match self.window_comparison() {
            Some(c) => Preset::Compare(c),
            None => Preset::Single(Box::new(self.params.clone())),
        }
    }

    /// Starts the dialog's export, or refuses it with one line in the dialog.
    pub fn start_sweep(&mut self, ctx: &egui::Context) {
        match self.sweep_job(ctx) {
            Ok(job) => (self.sweep.job, self.sweep.error, self.sweep.last) = (Some(job), None, None),
            Err(e) => self.sweep.error = Some(e),
        }
    }

    fn sweep_job(&self, ctx: &egui::Context) -> Result<SweepJob, String> {
        let form = self.sweep.form.as_ref().ok_or("no sweep dialog is open")?;
        let (sweep, start) = (form.sweep.clone(), self.sweep_start());
        let out = PathBuf::from(form.out.trim());
        // The library's checks, in its order, each refusal one line; nothing is rendered.
        let checked = sweep.check_output(&out).and_then(|_| sweep.check(&start));
        checked.and_then(|()| sweep.check_size(&start, (form.size[0], form.size[1]))).map_err(|e| e.to_string())?;
        let rs = self.viewport.paint.render_state().ok_or("no GPU renderer: the window has none")?;
        let gpu = (rs.device.clone(), rs.queue.clone());
        let path = crate::export::unused_path(&out);
        let ctx = ctx.clone();
        Ok(SweepJob::start(sweep, start, form.size, path, gpu, move || ctx.request_repaint()))
    }

    /// A sweep export is running on its worker.
    pub fn sweep_running(&self) -> bool {
        self.sweep.running()
    }

    /// Frames done and the total of the running export.
    pub fn sweep_progress(&self) -> Option<(usize, usize)> {
        self.sweep.job.as_ref().map(SweepJob::progress)
    }

    /// Collects a finished export: the status line names the file, or says why not.
    pub fn poll_sweep(&mut self) {
        let Some(end) = self.sweep.job.as_mut().and_then(SweepJob::finished) else { return };
        self.sweep.job = None;
        match &end {
            SweepEnd::Written(path) => {
                self.remember(PathKind::SaveSweep, path);
                self.info(format!("sweep exported to {}", path.display()));
            }
            SweepEnd::Cancelled => self.info("sweep export cancelled: nothing written"),
            SweepEnd::Failed(e) => {
                self.error(format!("sweep not exported: {e}"));
                self.sweep.error = Some(e.clone());
            }
        }
        self.sweep.last = Some(end);
    }

    fn sweep_window(&mut self, ctx: &egui::Context) {
        let Some(mut form) = self.sweep.form.take() else { return };
        let running = self.sweep.job.is_some();
        let mut open = true;
        let mut action = Action::None;
        let window = egui::Window::new("Export sweep").collapsible(false).resizable(false);
        // While it runs the dialog stays (Cancel stops it); closing it is for before and after.
        let window = if running { window } else { window.open(&mut open) };
        window.show(ctx, |ui| {
            ui.add_enabled_ui(!running, |ui| sweep_form_ui(ui, &mut form, self.viewport.render_px));
            if let Some(e) = &self.sweep.error {
                ui.colored_label(ui.visuals().error_fg_color, e);
            }
            action = self.sweep_progress_ui(ui);
        });
        self.sweep.form = Some(form);
        match action {
            Action::Start => self.start_sweep(ctx),
            Action::Cancel => {
                if let Some(job) = &self.sweep.job {
                    job.cancel();
                }
            }
            Action::Close => self.sweep.form = None,
            Action::None if !open => self.sweep.form = None,
            Action::None => {}
        }
    }

    /// The progress bar and Cancel while it runs; Export, Close and the last outcome before.
    fn sweep_progress_ui(&self, ui: &mut Ui) -> Action {
        let mut action = Action::None;
        if let Some(job) = &self.sweep.job {
            let (done, total) = job.progress();
            let fraction = if total == 0 { 0.0 } else { done as f32 / total as f32 };
            let percent = (fraction * 100.0).round();
            ui.add(egui::ProgressBar::new(fraction).text(format!("frame {done} of {total} ({percent} %)")));
            ui.label(format!("to {}", job.path.display()));
            let text = if job.cancelling() { "Cancelling…" } else { "Cancel" };
            if ui.add_enabled(!job.cancelling(), egui::Button::new(text)).clicked() {
                action = Action::Cancel;
            }
            return action;
        }
        match &self.sweep.last {
            Some(SweepEnd::Written(path)) => _ = ui.label(format!("written: {}", path.display())),
            Some(SweepEnd::Cancelled) => _ = ui.label("cancelled: nothing written"),
            _ => {}
        }
        ui.horizontal(|ui| {
            if ui.button("Export").on_hover_text("Render every frame and write the file (never overwrites)").clicked() {
                action = Action::Start;
            }
            if ui.button("Close").clicked() {
                action = Action::Close;
            }
        });
        action
    }
}

fn labelled(ui: &mut Ui, text: &str, add: impl FnOnce(&mut Ui) -> egui::Response) -> egui::Response {
    let label = ui.label(text);
    add(ui).labelled_by(label.id)
}

/// The dialog's values: range, frames and rate, ease, there and back, label, plot, size, file.
fn sweep_form_ui(ui: &mut Ui, form: &mut SweepForm, viewport: Option<[u32; 2]>) {
    ui.label(format!("{} ({})", form.name, form.sweep.field));
    let speed = ((form.sweep.to - form.sweep.from).abs() / 200.0).max(1e-4);
    ui.horizontal(|ui| {
        labelled(ui, "From", |ui| ui.add(DragValue::new(&mut form.sweep.from).speed(speed)));
        labelled(ui, "to", |ui| ui.add(DragValue::new(&mut form.sweep.to).speed(speed)));
    });
    ui.horizontal(|ui| {
        labelled(ui, "Frames", |ui| ui.add(DragValue::new(&mut form.sweep.frames)));
        labelled(ui, "fps", |ui| ui.add(DragValue::new(&mut form.sweep.fps).speed(0.5)));
    });
    ui.horizontal(|ui| {
        ui.label("Ease");
        ui.selectable_value(&mut form.sweep.ease, Ease::Linear, "linear").on_hover_text("Equal steps");
        ui.selectable_value(&mut form.sweep.ease, Ease::Smooth, "smooth")
            .on_hover_text("Slow at both ends (smoothstep): the ends of the range are held longer");
        ui.checkbox(&mut form.sweep.there_and_back, "there and back")
            .on_hover_text("From → to, then back, so the animation loops without a jump");
    });
    ui.horizontal(|ui| {
        ui.checkbox(&mut form.sweep.label, "label").on_hover_text("Draw the swept value on each frame");
        egui::ComboBox::from_label("plot").selected_text(form.sweep.plot.map_or("none", PlotKind::name)).show_ui(
            ui,
            |ui| {
                ui.selectable_value(&mut form.sweep.plot, None, "none");
                for kind in PlotKind::ALL {
                    ui.selectable_value(&mut form.sweep.plot, Some(kind), kind.name());
                }
            },
        );
    });
    ui.horizontal(|ui| {
        labelled(ui, "Size", |ui| ui.add(DragValue::new(&mut form.size[0]).range(1..=16384).suffix(" px")));
        labelled(ui, "×", |ui| ui.add(DragValue::new(&mut form.size[1]).range(1..=16384).suffix(" px")));
        if let Some(v) = viewport.filter(|v| v[0] > 0 && v[1] > 0)
            && ui.small_button("viewport").clicked()
        {
            form.size = v;
        }
        if ui.small_button("800×600").clicked() {
            form.size = DEFAULT_SIZE;
        }
    });
    ui.horizontal(|ui| {
        ui.label("File");
        path_field_ui(ui, "sweep", &mut form.out, PathKind::SaveSweep);
    });
}
