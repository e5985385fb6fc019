//! Export: the viewport rendered offscreen at slide resolutions, and window screenshots.

use super::*;

/// Export resolutions offered for slides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ExportSize {
    Viewport,
    FullHd,
    Uhd,
    Custom,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ExportSettings {
    pub size: ExportSize,
    pub custom: [u32; 2],
    /// Folder the PNGs go to.
    pub folder: String,
    /// File name without extension; `-2`, `-3`, … is added instead of overwriting.
    pub name: String,
}

impl Default for ExportSettings {
    fn default() -> Self {
        Self { size: ExportSize::FullHd, custom: [2560, 1440], folder: ".".into(), name: "shadelab".into() }
    }
}

impl ShadelabApp {
    /// The export size in pixels.
    pub fn export_size(&self) -> [u32; 2] {
        match self.export.size {
            ExportSize::FullHd => [1920, 1080],
            ExportSize::Uhd => [3840, 2160],
            ExportSize::Custom => self.export.custom,
            ExportSize::Viewport => self.viewport_px.map_or([1280, 800], |v| [v[2].max(1), v[3].max(1)]),
        }
    }

    pub(super) fn export_path(&self, suffix: &str) -> PathBuf {
        let folder = if self.export.folder.trim().is_empty() { "." } else { self.export.folder.trim() };
        let name = if self.export.name.trim().is_empty() { "shadelab" } else { self.export.name.trim() };
        export::unused_path(&Path::new(folder).join(format!("{name}{suffix}.png")))
    }

    /// Renders the viewport offscreen at the export size and writes it with its params.
    pub fn export_viewport(&mut self) -> Option<PathBuf> {
        let [w, h] = self.export_size();
        let Some(rs) = &self.render_state else {
            self.error("export failed: no GPU renderer");
            return None;
        };
        let folder = Path::new(if self.export.folder.trim().is_empty() { "." } else { self.export.folder.trim() });
        if !folder.is_dir() {
            self.error(format!("export failed: folder {} does not exist", folder.display()));
            return None;
        }
        let image = {
            let mut guard = rs.renderer.write();
            guard.callback_resources.get_mut::<ViewportResources>().map(|res| res.render_export(&self.params, w, h))
        };
        let Some(image) = image else {
            self.error("export failed: the viewport's renderer did not start (see the status line)");
            return None;
        };
        let path = self.export_path("");
        match image
            .map_err(|e| crate::error::chain(&e))
            .and_then(|img| export::write_png(&path, &img, Some(&self.params)).map_err(|e| e.to_string()))
        {
            Ok(()) => {
                self.info(format!("exported {w}×{h} to {}", path.display()));
                Some(path)
            }
            Err(e) => {
                self.error(format!("export failed: {e}"));
                None
            }
        }
    }

    /// Asks egui for a screenshot of the whole window as shown; it is written when it arrives.
    pub fn export_window(&mut self, ctx: &egui::Context) {
        let path = self.export_path("-window");
        let params = self.params.clone();
        let result = self.screenshot_result.clone();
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
        let mut open = self.show_export;
        egui::Window::new("Export").open(&mut open).collapsible(false).show(ctx, |ui| {
            ui.horizontal(|ui| {
                ui.label("Resolution");
                let e = &mut self.export.size;
                ui.selectable_value(e, ExportSize::FullHd, "1920×1080");
                ui.selectable_value(e, ExportSize::Uhd, "3840×2160");
                ui.selectable_value(e, ExportSize::Viewport, "viewport");
                ui.selectable_value(e, ExportSize::Custom, "custom");
            });
            if self.export.size == ExportSize::Custom {
                ui.horizontal(|ui| {
                    ui.add(egui::DragValue::new(&mut self.export.custom[0]).range(1..=16384).suffix(" px"));
                    ui.label("×");
                    ui.add(egui::DragValue::new(&mut self.export.custom[1]).range(1..=16384).suffix(" px"));
                });
            }
            ui.horizontal(|ui| {
                let label = ui.label("Folder");
                ui.text_edit_singleline(&mut self.export.folder).labelled_by(label.id);
            });
            ui.horizontal(|ui| {
                let label = ui.label("Name");
                ui.text_edit_singleline(&mut self.export.name).labelled_by(label.id);
                ui.label(".png");
            });
            ui.label(format!("Next file: {}", self.export_path("").display()));
            ui.horizontal(|ui| {
                let [w, h] = self.export_size();
                if ui
                    .button(format!("Export viewport ({w}×{h})"))
                    .on_hover_text(
                        "Render the scene offscreen at this resolution; the settings are embedded in the PNG",
                    )
                    .clicked()
                {
                    self.export_viewport();
                }
                if ui.button("Export window").on_hover_text("Screenshot of the whole window as shown").clicked() {
                    self.export_window(ui.ctx());
                }
            });
        });
        self.show_export = open && self.show_export;
    }
}
