//! The playground window (eframe/egui): the viewport, lecture-ordered controls, live plots,
//! keys, presets, presentation mode and export. egui lives only under `app`.
//!
//! `paint` is the viewport's GPU side (resources, pipelines, the paint callback); it knows
//! nothing of the UI, which reaches it through its `PaintHandle`. `state` holds the app's
//! fields by room. The rest is the UI, by room: the viewport widget (`viewport`, `overlay`),
//! the views (`multiview`, `flip`), the inspector (`probing`, `inspector`, `falsecolour`,
//! `falsereference`), the lecture (`lecture`, `lecture_ui`, `lecture_steps`), export
//! (`exporting`, `sweep_export`), undo (`history`), exercises (`exercise`, `exercise_ui`, `exercise_panel`, `exercise_view`),
//! shader editing (`shader_edit`), files (`file_field`, `file_dialog`,
//! `recent`, `model_load`, `settings`), and the window's frame (`panels`, `bars`,
//! `controls`, `plots`, `keys`, `status_file`, `window`). A room's own type and its methods
//! are in its file; what the app does with the room (`impl ShadelabApp`) is in its `*_ui.rs`,
//! so `state` can name every room's type without a room importing the state back.

mod bars;
pub mod controls;
pub mod dock;
mod dock_ui;
pub mod exercise;
mod exercise_panel;
mod exercise_run_ui;
mod exercise_ui;
mod exercise_view;
mod exporting;
mod exporting_ui;
mod falsecolour;
mod falsecolour_ui;
mod falsereference;
mod file_dialog;
pub mod file_field;
mod file_field_ui;
pub mod flip;
mod formulas;
pub mod history;
mod history_ui;
pub mod inspector;
mod keys;
pub mod lecture;
mod lecture_pages_ui;
mod lecture_steps;
pub mod lecture_ui;
pub mod model_load;
mod model_load_ui;
pub mod multiview;
mod multiview_ui;
mod overlay;
pub(crate) mod pace;
pub mod paint;
pub mod palette;
mod panels;
pub mod pen;
mod pen_ui;
pub mod plots;
pub mod probe_labels;
pub mod probe_labels_ui;
pub mod probing;
mod probing_ui;
pub mod projector;
mod projector_ui;
mod recent;
pub mod settings;
mod settings_ui;
pub mod shader_edit;
mod shader_edit_ui;
mod state;
mod status;
mod status_file;
mod status_file_ui;
pub mod sweep_export;
mod sweep_export_ui;
mod ui_clock;
mod viewport;
mod window;

pub use exercise_ui::run_exercise_window;
pub use exporting::{ExportSettings, ExportSize, ExportViews};
pub use falsecolour::FalseColour;
pub use keys::KEYS;
pub use lecture::LectureState;
pub use lecture_steps::run_lecture_window;
pub use projector_ui::projector_id;
pub use state::{
    ExportRoom, FilesRoom, InspectorRoom, MAX_DRAG_SCALE, PREVIEW_SPHERE_SEGMENTS, PresentationRoom, SLOW_FRAME_MS,
    ShadelabApp, ViewportRoom, WINDOW_SIZE, WindowRoom,
};
pub use status::Status;
pub use window::{WindowOptions, run_window, run_window_with};

use std::path::{Path, PathBuf};

use crate::scene::{Encode, TextureFormat, TextureSource};
use crate::{Params, export, presets};
use paint::PaintHandle;
use settings::Saved;
use state::TIMING_FRAMES;

impl ShadelabApp {
    /// The app as eframe creates it: last run's settings, the viewport's GPU resources.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let mut status = None;
        let saved = match settings::load() {
            Ok(saved) => saved.unwrap_or_default(),
            Err(e) => {
                status = Some(Status {
                    text: format!("last session's settings were not loaded ({e}); using the default scene"),
                    error: true,
                });
                Saved::default()
            }
        };
        let mut app = Self::with_params(cc, saved.params);
        app.preset = saved.preset;
        app.window.ui_scale = saved.ui_scale.clamp(0.5, 3.0);
        app.export.settings = saved.export;
        app.gamma_on_encode = saved.gamma_on_encode;
        app.inspector.dock = saved.inspector;
        app.inspector.heat_map = saved.heat_map;
        file_field::replace(&app.files.recent, saved.recent);
        app.exercises.progress = saved.exercises;
        app.projector.placement = saved.projector;
        if status.is_some() {
            app.window.status = status;
        }
        cc.egui_ctx.set_zoom_factor(app.window.ui_scale);
        app.window.last_saved = Some((app.saved(), std::time::Instant::now()));
        app
    }

    /// The app with the given settings and no persistence (tests).
    pub fn with_params(cc: &eframe::CreationContext<'_>, params: Params) -> Self {
        let (paint, error) = PaintHandle::new(cc.wgpu_render_state.clone());
        let status = error.map(|e| Status {
            text: format!("the 3D viewport is unavailable: {}", crate::error::chain(&e)),
            error: true,
        });
        Self {
            compare: multiview::MultiView { views: vec![params.clone()], ..Default::default() },
            params,
            preset: Some("default".into()),
            gamma_on_encode: Encode::Pow,
            model: Default::default(),
            history: Default::default(),
            viewport: ViewportRoom {
                paint,
                scale: 1,
                viewport_px: None,
                render_px: None,
                reference: None,
                timing_frames: 0,
                timing_renders: 0,
            },
            inspector: InspectorRoom {
                probing: probing::Probing::default(),
                plot_probes: Vec::new(),
                false_colour: falsecolour::FalseColour::Off,
                heat_map: Default::default(),
                reference: Default::default(),
                dock: Default::default(),
                dock_rect: None,
            },
            presentation: PresentationRoom::default(),
            projector: Default::default(),
            lecture: None,
            pen: Default::default(),
            exercises: exercise::ExerciseRoom::default(),
            export: ExportRoom { settings: ExportSettings::default(), show: false, jobs: Default::default() },
            sweep: Default::default(),
            shader: shader_edit::ShaderEdit::default(),
            files: FilesRoom {
                file_field: String::new(),
                save_field: String::new(),
                texture_field: String::new(),
                recent: file_field::install(&cc.egui_ctx),
            },
            window: WindowRoom {
                ui_scale: 1.0,
                show_keys: false,
                status,
                panels_by_clear: false,
                status_file: status_file::StatusFile::from_env(&cc.egui_ctx),
                last_saved: None,
            },
        }
    }

    /// Viewport renders so far (no change, no render).
    pub fn viewport_renders(&self) -> u64 {
        self.viewport.paint.report(|r| r.renders)
    }

    /// The size each view slot was asked for in the last frame, as (slot, [w, h]).
    pub fn viewport_sizes(&self) -> Vec<(usize, [u32; 2])> {
        self.viewport.paint.report(|r| r.sizes.clone())
    }

    /// The last viewport render's time in milliseconds.
    pub fn last_render_ms(&self) -> Option<f64> {
        self.viewport.paint.report(|r| r.last_render_ms)
    }

    /// A render's GPU time has not come back yet.
    fn timing_pending(&self) -> bool {
        self.viewport.paint.report(|r| r.timing_pending)
    }

    /// A false-colour readback (the range's largest value) is on its way.
    pub fn term_pending(&self) -> bool {
        self.viewport.paint.report(|r| r.term_pending)
    }

    /// The false-colour heat map's range (`TermOutput::range` over the largest value seen).
    pub fn false_colour_range(&self) -> (f32, f32) {
        if self.inspector.false_colour == falsecolour::FalseColour::ErrorVsF64 {
            return (0.0, paint::ERROR_FULL_SCALE);
        }
        self.inspector.false_colour.term().range(self.viewport.paint.report(|r| r.term_max).unwrap_or(1.0))
    }

    /// A specialised shader is compiling on a worker thread.
    pub fn compiling(&self) -> bool {
        self.viewport.paint.report(|r| r.compiling)
    }

    /// Whether the last viewport render used the specialised shader.
    pub fn viewport_specialised(&self) -> bool {
        self.viewport.paint.report(|r| r.specialised)
    }

    pub fn adapter(&self) -> &str {
        self.viewport.paint.adapter()
    }

    fn info(&mut self, text: impl Into<String>) {
        self.window.status = Some(Status { text: text.into(), error: false });
    }

    fn error(&mut self, text: impl Into<String>) {
        self.window.status = Some(Status { text: text.into(), error: true });
    }

    /// Switches to a preset; an unknown name keeps the current settings.
    /// A single preset sets the selected view; a compare preset opens its comparison.
    pub fn apply_preset(&mut self, name: &str) {
        match presets::load_any(name) {
            Ok(presets::Preset::Compare(c)) => {
                self.open_comparison(&c);
                self.preset = Some(name.to_owned());
                self.info(format!("preset {name}: {}", presets::description(name)));
            }
            Ok(presets::Preset::Single(p)) => {
                self.params = *p;
                self.preset = Some(name.to_owned());
                self.info(format!("preset {name}: {}", presets::description(name)));
            }
            Err(e) => self.error(e.to_string()),
        }
    }

    /// Loads params from a `.ron` file or an exported PNG; on error keeps the current ones.
    pub fn load_params_file(&mut self, path: &Path) {
        if self.load_figure_file(path) {
            return;
        }
        match export::load_params_file(path) {
            Ok(p) => {
                self.params = p;
                self.preset = None;
                self.remember(file_field::PathKind::Params, path);
                self.info(format!("loaded {}", path.display()));
            }
            Err(e) => self.error(format!("not loaded, settings kept: {e}")),
        }
    }

    /// Saves the current settings as a params file (never over an existing one).
    pub fn save_params_file(&mut self, path: &Path) {
        let path = if path.extension().is_none() { path.with_extension("ron") } else { path.to_owned() };
        let path = export::unused_path(&path);
        let text = format!("// Saved by shadelab.\n{}\n", self.params.to_ron());
        match crate::files::write_bytes(&path, text.as_bytes()) {
            Ok(()) => {
                self.remember(file_field::PathKind::Params, &path);
                self.info(format!("saved {}", path.display()));
            }
            Err(e) => self.error(format!("not saved: {e}")),
        }
    }

    /// Uses an image file as the material texture, after checking that it loads.
    pub fn load_texture_file(&mut self, path: &Path) {
        match crate::texture::load_file(path) {
            Ok(img) => {
                // Absolute, so a params file saved elsewhere still finds it.
                let path = std::path::absolute(path).unwrap_or_else(|_| path.to_owned());
                self.params.texture.source = Some(TextureSource::File(path.clone()));
                self.remember(file_field::PathKind::Texture, &path);
                self.info(format!(
                    "texture {} ({}×{}, converted to 8-bit RGBA; treated as {})",
                    path.display(),
                    img.width(),
                    img.height(),
                    match self.params.texture.format {
                        TextureFormat::Srgb => "sRGB, decoded in hardware",
                        TextureFormat::Unorm => "linear: set the format to sRGB for a painted texture",
                    }
                ));
            }
            Err(e) => self.error(format!("texture not loaded, settings kept: {e}")),
        }
    }

    /// A dropped file: params (`.ron`, or a PNG shadelab exported), a texture image or a
    /// model (`.obj`, `.gltf`, `.glb`, loaded on a worker).
    pub fn open_dropped(&mut self, path: &Path) {
        let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
        match ext.as_str() {
            "ron" => self.load_params_file(path),
            "png" if export::read_png_params(path).is_ok() => self.load_params_file(path),
            // A figure whose compare chunk is there but bad: refused with its message.
            "png" if self.load_figure_file(path) => {}
            "png" | "jpg" | "jpeg" => self.load_texture_file(path),
            _ if crate::model::is_model_path(path) => self.load_model_file(path),
            _ => self.error(format!(
                "{}: drop a params file (.ron), a PNG exported by shadelab, a PNG/JPEG texture or a model (.obj, .gltf, .glb)",
                path.display()
            )),
        }
    }

    /// Warnings about conversions applied twice or never ([`Params::warnings`]).
    pub fn warnings(&self) -> Vec<&'static str> {
        self.params.warnings()
    }
}

impl ShadelabApp {
    /// The frames the window asks for after this one: none while idle.
    pub(super) fn request_frames(&mut self, ctx: &egui::Context) {
        let pending = self.take_probes();
        if self.viewport.paint.report(|r| r.reload_pending) {
            // A shader edit's first frame is drawn: the frames after it collect its time (the
            // queue's callback runs in their poll or submit), so a short wait keeps it exact.
            ctx.request_repaint_after(std::time::Duration::from_millis(5));
        } else if self.viewport.scale > 1 || self.compiling() || self.term_pending() || self.inspector.reference.waiting
        {
            // Come back for the full-resolution render once the drag has stopped, or to swap
            // in the specialised shader once its worker thread is done.
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        } else if self.timing_pending()
            && self.viewport.viewport_px.is_some()
            && self.viewport.timing_frames < TIMING_FRAMES
        {
            // The last render's time is read back without waiting: one or two more frames
            // (which render nothing) collect it for the status line. Only while the viewport
            // is drawn (its callback collects it), and a few frames at most.
            self.viewport.timing_frames += 1;
            ctx.request_repaint_after(std::time::Duration::from_millis(30));
        } else if pending && self.viewport.viewport_px.is_some() {
            // The inspector's probes come back a frame or two after their render.
            ctx.request_repaint_after(std::time::Duration::from_millis(16));
        }
        if self.viewport_renders() != self.viewport.timing_renders {
            (self.viewport.timing_renders, self.viewport.timing_frames) = (self.viewport_renders(), 0);
        }
    }
}

impl eframe::App for ShadelabApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        if let Some(s) = self.export.jobs.done.lock().ok().and_then(|mut r| r.take()) {
            self.window.status = Some(s);
        }
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).filter(|p| !p.as_os_str().is_empty()).collect()
        });
        for path in dropped {
            self.open_dropped(&path);
        }
        self.poll_model(&ctx);
        self.lecture_frame(&ctx);
        self.handle_keys(&ctx);
        self.poll_shaders(&ctx);
        self.exercise_frame(&ctx);
        if std::mem::take(&mut self.projector.monitors_wanted)
            && let Some(window) = frame.winit_window()
        {
            self.projector.monitors = projector::monitors_of(window);
        }
        self.projector_frame(&ctx);
        if self.presentation.on && !self.projector.open {
            let near_edge = ctx.input(|i| i.pointer.hover_pos()).is_some_and(|p| p.x < 12.0);
            let in_panel = ctx.input(|i| i.pointer.hover_pos()).is_some_and(|p| p.x < 380.0);
            self.presentation.reveal_panels = near_edge || (self.presentation.reveal_panels && in_panel);
        }
        self.panels_ui(ui);
        if self.presentation.on && !self.projector.open && self.presentation.reveal_panels {
            // Over the viewport, so revealing the controls neither moves nor re-renders it.
            let height = (ctx.content_rect().height() - 20.0).max(0.0); // < 0 makes egui panic
            egui::Area::new(egui::Id::unique("presentation controls")).fixed_pos(egui::pos2(0.0, 0.0)).show(
                &ctx,
                |ui| {
                    egui::Frame::popup(ui.style()).show(ui, |ui| {
                        ui.set_width(340.0);
                        ui.set_height(height);
                        egui::ScrollArea::vertical()
                            .max_height(height)
                            .auto_shrink([false; 2])
                            .show(ui, |ui| controls::controls_ui(self, ui));
                    });
                },
            );
        }
        self.shader_banner(&ctx);
        self.keys_window(&ctx);
        self.export_window_ui(&ctx);
        self.sweep_export_frame(&ctx);
        self.shader_window(&ctx);
        self.write_status_file(&ctx, frame.info().cpu_usage);
        self.autosave();
        self.history_frame(&ctx);
        self.request_frames(&ctx);
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        self.clear_color_for(visuals)
    }

    fn on_exit(&mut self) {
        if self.window.last_saved.is_some() {
            // Nothing else can be told at exit: the message goes to the terminal.
            if let Err(e) = settings::save(&self.saved()) {
                eprintln!("shadelab: the settings were not saved: {e}");
            }
        }
    }
}
