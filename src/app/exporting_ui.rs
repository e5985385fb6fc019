//! The app's side of export: the export window, the save dialogs and the jobs' progress.

use super::exporting::{ExportSize, ExportViews, slug};
use super::pen_ui::annotate_image;
use super::{ShadelabApp, Status};
use crate::export;
use crate::figure::{self, Comparison, DifferenceSpace, Layout};
use crate::gpu::Renderer;
use crate::scene::Params;

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

impl ShadelabApp {
    /// The export size in pixels.
    pub fn export_size(&self) -> [u32; 2] {
        match self.export.settings.size {
            ExportSize::FullHd => [1920, 1080],
            ExportSize::Uhd => [3840, 2160],
            ExportSize::Custom => self.export.settings.custom,
            ExportSize::Viewport => self.viewport.render_px.map_or([1280, 800], |v| [v[0].max(1), v[1].max(1)]),
        }
    }

    pub(super) fn export_path(&self, suffix: &str) -> PathBuf {
        let folder =
            if self.export.settings.folder.trim().is_empty() { "." } else { self.export.settings.folder.trim() };
        let name =
            if self.export.settings.name.trim().is_empty() { "shadelab" } else { self.export.settings.name.trim() };
        export::unused_path(&Path::new(folder).join(format!("{name}{suffix}.png")))
    }

    /// Renders the viewport offscreen at the export size and writes it with its params; with
    /// several views the comparison as shown (one figure) or each view (one PNG each), as the
    /// export settings say. Returns the first file written.
    pub fn export_viewport(&mut self) -> Option<PathBuf> {
        self.export_views().into_iter().next()
    }

    /// [`Self::export_viewport`], returning every file written (one per view for "each view").
    pub fn export_views(&mut self) -> Vec<PathBuf> {
        let [w, h] = self.export_size();
        let folder = Path::new(if self.export.settings.folder.trim().is_empty() {
            "."
        } else {
            self.export.settings.folder.trim()
        });
        if !folder.is_dir() {
            self.error(format!("export failed: folder {} does not exist", folder.display()));
            return Vec::new();
        }
        let comparison = self.window_comparison();
        let result = match (&comparison, self.export.settings.views) {
            (Some(c), ExportViews::AsShown)
                if c.layout == Layout::Difference && c.difference == DifferenceSpace::Flip =>
            {
                return match self.export_flip_figure(c, w, h) {
                    Ok(path) => {
                        self.info(format!("exporting {w}×{h} to {}: computing FLIP…", path.display()));
                        vec![path]
                    }
                    Err(e) => {
                        self.error(format!("export failed: {e}"));
                        Vec::new()
                    }
                };
            }
            (Some(c), ExportViews::AsShown) => self.export_figure(c, w, h).map(|p| vec![p]),
            (Some(_), ExportViews::EachView) => self.export_each_view(w, h),
            (None, _) => {
                let params = self.params.clone();
                self.export_one(0, &params, "", w, h).map(|p| vec![p])
            }
        };
        match result {
            Ok(paths) => {
                let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
                self.info(format!("exported {w}×{h} to {}", names.join(", ")));
                paths
            }
            Err(e) => {
                self.error(format!("export failed: {e}"));
                Vec::new()
            }
        }
    }

    /// Runs `f` with the viewport's renderer, its tiles capped for exports
    /// ([`PaintResources::with_export_renderer`]).
    fn with_export_renderer<T>(&self, f: impl FnOnce(&mut Renderer) -> Result<T, String>) -> Result<T, String> {
        if self.viewport.paint.render_state().is_none() {
            return Err("no GPU renderer".into());
        }
        self.viewport
            .paint
            .with(|res| res.with_export_renderer(f))
            .ok_or("the viewport's renderer did not start (see the status line)")?
    }

    /// View `view` at `w × h` to `NAME{suffix}.png` with its params.
    fn export_one(&self, view: usize, params: &Params, suffix: &str, w: u32, h: u32) -> Result<PathBuf, String> {
        let mut image =
            self.with_export_renderer(|r| r.render_image(params, w, h).map_err(|e| crate::error::chain(&e)))?;
        annotate_image(&mut image, &self.view_annotations(view, w, h));
        let path = self.export_path(suffix);
        export::write_png(&path, &image, Some(params)).map_err(|e| e.to_string())?;
        Ok(path)
    }

    /// The comparison as shown, through the CLI's `figure::render` (one render path): view A
    /// in `shadelab-params`, the whole comparison in `shadelab-compare`.
    fn export_figure(&self, c: &Comparison, w: u32, h: u32) -> Result<PathBuf, String> {
        let mut image = self.with_export_renderer(|r| figure::render(c, w, h, r).map_err(|e| e.to_string()))?;
        annotate_image(&mut image, &self.figure_annotations(c, w, h));
        let path = self.export_path(&format!("-{}", c.layout.name()));
        export::write_figure_png(&path, &image, c).map_err(|e| e.to_string())?;
        Ok(path)
    }

    /// A ꟻLIP figure: its views rendered now (as every export), ꟻLIP (seconds at slide sizes
    /// on this CPU), labels and the PNG on a worker thread, so the frame does not wait; the
    /// status line says when it is written. The path is where it will be.
    fn export_flip_figure(&self, c: &Comparison, w: u32, h: u32) -> Result<PathBuf, String> {
        let images = self.with_export_renderer(|r| figure::render_parts(c, w, h, r).map_err(|e| e.to_string()))?;
        let path = self.export_path(&format!("-{}", c.layout.name()));
        let (c, target, done, jobs) =
            (c.clone(), path.clone(), self.export.jobs.done.clone(), self.export.jobs.in_flight.clone());
        let marks = self.figure_annotations(&c, w, h);
        jobs.fetch_add(1, Ordering::SeqCst);
        std::thread::spawn(move || {
            let mut image = figure::finish(&c, w, h, &images);
            annotate_image(&mut image, &marks);
            let status = match export::write_figure_png(&target, &image, &c) {
                Ok(()) => Status { text: format!("exported {w}×{h} to {}", target.display()), error: false },
                Err(e) => Status { text: format!("export failed: {e}"), error: true },
            };
            *done.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = Some(status);
            jobs.fetch_sub(1, Ordering::SeqCst);
        });
        Ok(path)
    }

    /// Exports finishing on worker threads (a ꟻLIP figure's map and PNG).
    pub fn exports_in_flight(&self) -> usize {
        self.export.jobs.in_flight.load(Ordering::SeqCst)
    }

    /// The file the next export writes (the first of them for "each view").
    fn next_export_path(&self) -> PathBuf {
        match (self.window_comparison(), self.export.settings.views) {
            (Some(c), ExportViews::AsShown) => self.export_path(&format!("-{}", c.layout.name())),
            (Some(_), ExportViews::EachView) => self.export_path(&self.view_suffix(0)),
            (None, _) => self.export_path(""),
        }
    }

    /// "-A-phong-8": view `i`'s letter and its chip's label.
    fn view_suffix(&self, i: usize) -> String {
        let texts = self.chip_texts();
        let label = texts.get(i).map_or("", |t| t.split_once(": ").map_or(t.as_str(), |(_, l)| l));
        format!("-{}{}", crate::figure::LETTERS[i], slug(label))
    }

    /// Each view on its own at the full export size: `NAME-A-phong-8.png`, … with its params.
    fn export_each_view(&self, w: u32, h: u32) -> Result<Vec<PathBuf>, String> {
        (0..self.view_count()).map(|i| self.export_one(i, &self.view(i), &self.view_suffix(i), w, h)).collect()
    }

    /// Asks egui for a screenshot of the whole window as shown; it is written when it arrives.
    pub fn export_window(&mut self, ctx: &egui::Context) {
        let path = self.export_path("-window");
        let params = self.params.clone();
        let result = self.export.jobs.done.clone();
        let ctx2 = ctx.clone();
        ctx.request_screenshot(move |image| {
            let [w, h] = image.size;
            let rgba: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
            let status = match image::RgbaImage::from_raw(w as u32, h as u32, rgba) {
                Some(img) => match export::write_png(&path, &img, Some(&params)) {
                    Ok(()) => Status { text: format!("window screenshot saved to {}", path.display()), error: false },
                    Err(e) => Status { text: format!("screenshot failed: {e}"), error: true },
                },
                None => Status { text: "screenshot failed: bad image size".into(), error: true },
            };
            if let Ok(mut r) = result.lock() {
                *r = Some(status);
            }
            ctx2.request_repaint();
        });
    }

    pub(super) fn export_window_ui(&mut self, ctx: &egui::Context) {
        if self.exports_in_flight() > 0 {
            // Come back for the worker's status (the dialog may be closed: Ctrl+S).
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        let mut open = self.export.show;
        egui::Window::new("Export").open(&mut open).collapsible(false).show(ctx, |ui| {
            ui.horizontal(|ui| {
                ui.label("Resolution");
                let e = &mut self.export.settings.size;
                ui.selectable_value(e, ExportSize::FullHd, "1920×1080");
                ui.selectable_value(e, ExportSize::Uhd, "3840×2160");
                ui.selectable_value(e, ExportSize::Viewport, "viewport");
                ui.selectable_value(e, ExportSize::Custom, "custom");
            });
            if self.export.settings.size == ExportSize::Custom {
                ui.horizontal(|ui| {
                    ui.add(egui::DragValue::new(&mut self.export.settings.custom[0]).range(1..=16384).suffix(" px"));
                    ui.label("×");
                    ui.add(egui::DragValue::new(&mut self.export.settings.custom[1]).range(1..=16384).suffix(" px"));
                });
            }
            ui.horizontal(|ui| {
                ui.label("Folder");
                super::file_field::path_field_ui(ui, "export folder", &mut self.export.settings.folder, super::file_field::PathKind::ExportFolder);
            });
            ui.horizontal(|ui| {
                let label = ui.label("Name");
                ui.text_edit_singleline(&mut self.export.settings.name).labelled_by(label.id);
                ui.label(".png");
            });
            if self.view_count() > 1 {
                ui.horizontal(|ui| {
                    let v = &mut self.export.settings.views;
                    ui.radio_value(v, ExportViews::AsShown, "the comparison as shown");
                    ui.radio_value(v, ExportViews::EachView, "each view on its own");
                });
                if self.effective_layout() == Some(super::multiview::WindowLayout::Flip) {
                    ui.label("Flip is exported side by side (A | B): a still image shows both views");
                }
            }
            ui.checkbox(&mut self.export.settings.annotations, "with annotations")
                .on_hover_text("Draw the pen's strokes onto the exported image, at its resolution");
            ui.label(format!("Next file: {}", self.next_export_path().display()));
            ui.horizontal(|ui| {
                let [w, h] = self.export_size();
                let (text, tip) = match (self.view_count() > 1, self.export.settings.views) {
                    (false, _) => ("Export viewport", "Render the scene offscreen at this resolution; the settings are embedded in the PNG"),
                    (true, ExportViews::AsShown) => ("Export comparison", "The views as shown (layout, labels, divider) in one PNG; every view's settings and the layout are embedded, and opening it restores the comparison"),
                    (true, ExportViews::EachView) => ("Export each view", "One PNG per view at this resolution, named with its letter and label, each with its own settings"),
                };
                if ui.button(format!("{text} ({w}×{h})")).on_hover_text(tip).clicked() {
                    self.export_viewport();
                }
                if ui.button("Export window").on_hover_text("Screenshot of the whole window as shown").clicked() {
                    self.export_window(ui.ctx());
                }
            });
        });
        self.export.show = open && self.export.show;
    }
}
