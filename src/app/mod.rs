//! The playground window (eframe/egui): the viewport, lecture-ordered controls, live plots,
//! keys, presets, presentation mode and export. egui lives only under `app`.

pub mod controls;
pub mod plots;
pub mod settings;
pub mod viewport;

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use egui::{Key, Modifiers};
use serde::{Deserialize, Serialize};

use crate::scene::{AttenuationMode, Encode, SpecularModel, TextureFormat, TextureSource};
use crate::{Params, export, gpu, presets};
use settings::Saved;
use viewport::{SharedReport, ViewportCallback, ViewportResources};

/// A frame slower than this while dragging makes the viewport render at reduced resolution.
pub const SLOW_FRAME_MS: f64 = 30.0;
/// Sphere segments of the ¼-resolution preview while dragging on a slow GPU.
pub const PREVIEW_SPHERE_SEGMENTS: u32 = 48;
/// Window size at start.
pub const WINDOW_SIZE: [f32; 2] = [1280.0, 800.0];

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

/// A message in the status line.
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    pub text: String,
    pub error: bool,
}

pub struct ShadelabApp {
    pub params: Params,
    /// The preset the settings started from ("Reset to preset").
    pub preset: Option<String>,
    pub ui_scale: f32,
    pub export: ExportSettings,
    /// The encode Space restores when it turns gamma correction back on.
    gamma_on_encode: Encode,
    pub presentation: bool,
    pub show_keys: bool,
    pub show_export: bool,
    pub status: Option<Status>,
    adapter: String,
    report: SharedReport,
    render_state: Option<egui_wgpu::RenderState>,
    /// Physical pixels per rendered pixel (> 1 while dragging on a slow GPU).
    pub scale: u32,
    /// The viewport's rectangle in physical pixels in the last frame: x, y, width, height.
    pub viewport_px: Option<[u32; 4]>,
    /// Path fields of the Presets and texture sections.
    pub file_field: String,
    pub save_field: String,
    pub texture_field: String,
    screenshot_result: Arc<Mutex<Option<Status>>>,
    reveal_panels: bool,
    /// `SHADELAB_STATUS_FILE`: where the smoke test reads the viewport's place and renders.
    status_file: Option<(PathBuf, String)>,
    frames: u64,
    /// Whether the settings are saved at exit (the real window; tests leave them alone).
    persist: bool,
    /// The settings as last saved, and when: saved again every 30 s while they change.
    last_saved: Option<(Saved, std::time::Instant)>,
}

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
        app.ui_scale = saved.ui_scale.clamp(0.5, 3.0);
        app.export = saved.export;
        app.gamma_on_encode = saved.gamma_on_encode;
        if status.is_some() {
            app.status = status;
        }
        cc.egui_ctx.set_zoom_factor(app.ui_scale);
        app.persist = true;
        app.last_saved = Some((app.saved(), std::time::Instant::now()));
        app
    }

    /// The settings to keep for the next start.
    fn saved(&self) -> Saved {
        Saved {
            params: self.params.clone(),
            preset: self.preset.clone(),
            ui_scale: self.ui_scale,
            export: self.export.clone(),
            gamma_on_encode: self.gamma_on_encode,
        }
    }

    /// Saves changed settings at most every 30 s, so a crash loses little; only on frames
    /// that happen anyway (an idle window never wakes up for it).
    fn autosave(&mut self) {
        if !self.persist || self.last_saved.as_ref().is_some_and(|(_, t)| t.elapsed().as_secs() < 30) {
            return;
        }
        let saved = self.saved();
        if self.last_saved.as_ref().is_some_and(|(s, _)| *s == saved) {
            return;
        }
        if let Err(e) = settings::save(&saved) {
            self.error(format!("settings not saved: {e}"));
        }
        self.last_saved = Some((saved, std::time::Instant::now()));
    }

    /// The app with the given settings and no persistence (tests).
    pub fn with_params(cc: &eframe::CreationContext<'_>, params: Params) -> Self {
        let report: SharedReport = Arc::default();
        let mut status = None;
        let mut adapter = "no GPU renderer".to_owned();
        let render_state = cc.wgpu_render_state.clone();
        if let Some(rs) = &render_state {
            adapter = gpu::describe_adapter(&rs.adapter.get_info());
            match ViewportResources::new(&rs.device, &rs.queue, rs.target_format, report.clone()) {
                Ok(res) => {
                    rs.renderer.write().callback_resources.insert(res);
                }
                Err(e) => status = Some(Status { text: format!("the 3D viewport is unavailable: {e}"), error: true }),
            }
        }
        Self {
            params,
            preset: Some("default".into()),
            ui_scale: 1.0,
            export: ExportSettings::default(),
            gamma_on_encode: Encode::Pow,
            presentation: false,
            show_keys: false,
            show_export: false,
            status,
            adapter,
            report,
            render_state,
            scale: 1,
            viewport_px: None,
            file_field: String::new(),
            save_field: String::new(),
            texture_field: String::new(),
            screenshot_result: Arc::default(),
            reveal_panels: false,
            status_file: std::env::var_os("SHADELAB_STATUS_FILE").map(|p| (PathBuf::from(p), String::new())),
            frames: 0,
            persist: false,
            last_saved: None,
        }
    }

    /// Viewport renders so far (no change, no render).
    pub fn viewport_renders(&self) -> u64 {
        self.report.lock().map(|r| r.renders).unwrap_or(0)
    }

    /// The last viewport render's time in milliseconds.
    pub fn last_render_ms(&self) -> Option<f64> {
        self.report.lock().ok().and_then(|r| r.last_render_ms)
    }

    /// A specialised shader is compiling on a worker thread.
    pub fn compiling(&self) -> bool {
        self.report.lock().map(|r| r.compiling).unwrap_or(false)
    }

    /// Whether the last viewport render used the specialised shader.
    pub fn viewport_specialised(&self) -> bool {
        self.report.lock().map(|r| r.specialised).unwrap_or(false)
    }

    pub fn adapter(&self) -> &str {
        &self.adapter
    }

    fn info(&mut self, text: impl Into<String>) {
        self.status = Some(Status { text: text.into(), error: false });
    }

    fn error(&mut self, text: impl Into<String>) {
        self.status = Some(Status { text: text.into(), error: true });
    }

    /// Switches to a preset; an unknown name keeps the current settings.
    pub fn apply_preset(&mut self, name: &str) {
        match presets::load(name) {
            Ok(p) => {
                self.params = p;
                self.preset = Some(name.to_owned());
                self.info(format!("preset {name}: {}", presets::description(name)));
            }
            Err(e) => self.error(e.to_string()),
        }
    }

    /// Loads params from a `.ron` file or an exported PNG; on error keeps the current ones.
    pub fn load_params_file(&mut self, path: &Path) {
        match export::load_params_file(path) {
            Ok(p) => {
                self.params = p;
                self.preset = None;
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
            Ok(()) => self.info(format!("saved {}", path.display())),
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

    /// A dropped file: params (`.ron`, or a PNG shadelab exported) or a texture image.
    pub fn open_dropped(&mut self, path: &Path) {
        let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
        match ext.as_str() {
            "ron" => self.load_params_file(path),
            "png" if export::read_png_params(path).is_ok() => self.load_params_file(path),
            "png" | "jpg" | "jpeg" => self.load_texture_file(path),
            _ => self.error(format!(
                "{}: drop a params file (.ron), a PNG exported by shadelab, or a PNG/JPEG texture",
                path.display()
            )),
        }
    }

    /// B: Phong ↔ Blinn-Phong, each keeping its own exponent.
    pub fn toggle_specular_model(&mut self) {
        self.params.specular.model = match self.params.specular.model {
            SpecularModel::Phong => SpecularModel::BlinnPhong,
            _ => SpecularModel::Phong,
        };
    }

    /// Space: the lecture's gamma switch, output encode and texture sRGB decode together.
    pub fn toggle_gamma(&mut self) {
        let on = self.params.output.encode != Encode::None || self.params.texture.format == TextureFormat::Srgb;
        if on {
            if self.params.output.encode != Encode::None {
                self.gamma_on_encode = self.params.output.encode;
            }
            self.params.output.encode = Encode::None;
            self.params.texture.format = TextureFormat::Unorm;
        } else {
            self.params.output.encode = self.gamma_on_encode;
            self.params.texture.format = TextureFormat::Srgb;
        }
    }

    /// L: 1/d ↔ 1/d²; from none or Kc-Kl-Kq it selects 1/d.
    pub fn toggle_attenuation(&mut self) {
        self.params.attenuation.mode = match self.params.attenuation.mode {
            AttenuationMode::Linear => AttenuationMode::Quadratic,
            _ => AttenuationMode::Linear,
        };
    }

    /// Warnings about conversions applied twice or never ([`Params::warnings`]).
    pub fn warnings(&self) -> Vec<&'static str> {
        self.params.warnings()
    }

    fn handle_keys(&mut self, ctx: &egui::Context) {
        // Shortcuts only when no widget has keyboard focus: Space must not also press a
        // focused button or type into a field.
        if ctx.memory(|m| m.focused().is_some()) {
            return;
        }
        let (b, space, l, help, save, f11, esc) = ctx.input_mut(|i| {
            let question = i.events.iter().any(|e| matches!(e, egui::Event::Text(t) if t == "?"));
            (
                i.consume_key(Modifiers::NONE, Key::B),
                i.consume_key(Modifiers::NONE, Key::Space),
                i.consume_key(Modifiers::NONE, Key::L),
                i.consume_key(Modifiers::NONE, Key::F1) || i.key_pressed(Key::Questionmark) || question,
                i.consume_key(Modifiers::COMMAND, Key::S),
                i.consume_key(Modifiers::NONE, Key::F11),
                i.consume_key(Modifiers::NONE, Key::Escape),
            )
        });
        if b {
            self.toggle_specular_model();
            let model = self.params.specular.model;
            self.info(format!("B: {model:?}, exponent {}", self.params.specular.exponent()));
        }
        if space {
            self.toggle_gamma();
            let on = self.params.output.encode != Encode::None;
            self.info(format!("Space: gamma correction {}", if on { "on" } else { "off" }));
        }
        if l {
            self.toggle_attenuation();
            self.info(format!("L: attenuation {}", controls::attenuation_name(self.params.attenuation.mode)));
        }
        if help {
            self.show_keys = !self.show_keys;
        }
        if save {
            self.export_viewport();
        }
        if f11 {
            self.presentation = !self.presentation;
        }
        if esc {
            self.show_keys = false;
            self.presentation = false;
        }
    }

    /// The export size in pixels.
    pub fn export_size(&self) -> [u32; 2] {
        match self.export.size {
            ExportSize::FullHd => [1920, 1080],
            ExportSize::Uhd => [3840, 2160],
            ExportSize::Custom => self.export.custom,
            ExportSize::Viewport => self.viewport_px.map_or([1280, 800], |v| [v[2].max(1), v[3].max(1)]),
        }
    }

    fn export_path(&self, suffix: &str) -> PathBuf {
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
            match guard.callback_resources.get_mut::<ViewportResources>() {
                Some(res) => res.render_export(&self.params, w, h),
                None => Err(crate::RenderError::Device("the viewport renderer is unavailable".into())),
            }
        };
        let path = self.export_path("");
        match image
            .map_err(|e| e.to_string())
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

    fn viewport_ui(&mut self, ui: &mut egui::Ui) {
        let ppp = ui.ctx().pixels_per_point();
        let avail = ui.available_rect_before_wrap();
        // Snap to physical pixels so each texel lands on exactly one pixel.
        let snap = |v: egui::Pos2| egui::pos2((v.x * ppp).round() / ppp, (v.y * ppp).round() / ppp);
        let rect = egui::Rect::from_min_max(snap(avail.min), snap(avail.max));
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let px = [
            (rect.min.x * ppp).round() as u32,
            (rect.min.y * ppp).round() as u32,
            (rect.width() * ppp).round() as u32,
            (rect.height() * ppp).round() as u32,
        ];
        self.camera_input(ui, &response);
        if px[2] == 0 || px[3] == 0 {
            // Minimised or squeezed to nothing: nothing to render.
            self.viewport_px = None;
            return;
        }
        self.viewport_px = Some(px);
        let dragging = ui.ctx().dragged_id().is_some() || response.dragged();
        let last = self.last_render_ms().unwrap_or(0.0);
        // The whole frame counts (egui's own drawing too): while dragging, frames are paced by
        // input, so the time since the last one is what the user feels.
        let frame_ms = f64::from(ui.input(|i| i.unstable_dt)) * 1e3;
        if dragging {
            if (last > SLOW_FRAME_MS || frame_ms > SLOW_FRAME_MS) && self.scale < 4 {
                self.scale *= 2;
            } else if last < SLOW_FRAME_MS / 8.0 && frame_ms < SLOW_FRAME_MS / 2.0 && self.scale > 1 {
                self.scale /= 2;
            }
        } else if self.scale != 1 {
            // Full resolution again once the input stops.
            self.scale = 1;
            ui.ctx().request_repaint();
        }
        let size = [px[2].div_ceil(self.scale), px[3].div_ceil(self.scale)];
        let mut params = self.params.clone();
        if self.scale >= 4 {
            // At the lowest preview resolution the rasteriser's triangle setup dominates: a
            // coarser sphere looks the same at ¼ resolution, and the full one returns on release.
            params.scene.sphere_segments = params.scene.sphere_segments.min(PREVIEW_SPHERE_SEGMENTS);
        }
        if self.render_state.is_some() {
            ui.painter().add(egui_wgpu::Callback::new_paint_callback(
                rect,
                ViewportCallback { params, size, origin_px: [px[0] as f32, px[1] as f32], scale: self.scale },
            ));
        } else {
            ui.painter().rect_filled(rect, 0.0, egui::Color32::from_gray(26));
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "no GPU renderer",
                egui::FontId::proportional(20.0),
                egui::Color32::WHITE,
            );
        }
        if self.presentation {
            self.presentation_overlay(ui, rect);
        }
    }

    /// Orbit with left-drag, pan with right-drag, zoom with the wheel, reset on double-click.
    fn camera_input(&mut self, ui: &egui::Ui, response: &egui::Response) {
        let cam = &mut self.params.camera;
        if response.double_clicked() {
            let preset = self.preset.as_deref().and_then(|n| presets::load(n).ok());
            *cam = preset.map(|p| p.camera).unwrap_or_default();
            return;
        }
        if response.dragged_by(egui::PointerButton::Primary) {
            let d = response.drag_delta();
            cam.yaw = (cam.yaw - f64::from(d.x) * 0.4).clamp(-3600.0, 3600.0);
            cam.pitch = (cam.pitch + f64::from(d.y) * 0.4).clamp(-89.0, 89.0);
        }
        if response.dragged_by(egui::PointerButton::Secondary) {
            let d = response.drag_delta();
            let view = cam.view_from_world();
            let right = glam::DVec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x);
            let up = glam::DVec3::new(view.x_axis.y, view.y_axis.y, view.z_axis.y);
            let k = cam.distance * 0.002;
            let t = glam::DVec3::from(cam.target) - right * f64::from(d.x) * k + up * f64::from(d.y) * k;
            let lim = crate::scene::POSITION_LIMIT;
            cam.target = t.clamp(glam::DVec3::splat(-lim), glam::DVec3::splat(lim)).to_array();
        }
        if response.hovered() {
            // Straight from the wheel events: one zoom step per event, no smoothing frames.
            let scroll: f32 = ui.input(|i| {
                i.events
                    .iter()
                    .map(|e| match e {
                        egui::Event::MouseWheel { unit, delta, .. } => match unit {
                            egui::MouseWheelUnit::Point => delta.y,
                            egui::MouseWheelUnit::Line => delta.y * 40.0,
                            egui::MouseWheelUnit::Page => delta.y * 400.0,
                        },
                        _ => 0.0,
                    })
                    .sum()
            });
            if scroll != 0.0 {
                cam.distance = (cam.distance * (-f64::from(scroll) * 0.002).exp()).clamp(0.05, 500.0);
            }
        }
    }

    fn presentation_overlay(&self, ui: &egui::Ui, rect: egui::Rect) {
        let painter = ui.painter_at(rect);
        let big = egui::FontId::monospace(26.0);
        let shadow = egui::Color32::from_black_alpha(170);
        let mut y = rect.top() + 20.0;
        for line in controls::formula_summary(&self.params) {
            let galley = painter.layout_no_wrap(line, big.clone(), egui::Color32::WHITE);
            let r = egui::Rect::from_min_size(egui::pos2(rect.left() + 20.0, y), galley.size()).expand(6.0);
            painter.rect_filled(r, 4.0, shadow);
            painter.galley(egui::pos2(rect.left() + 20.0, y), galley, egui::Color32::WHITE);
            y += 42.0;
        }
        let hint = "B Phong/Blinn · Space gamma · L 1/d or 1/d² · F1 keys · Ctrl+S export · F11 exit";
        let galley = painter.layout_no_wrap(hint.into(), egui::FontId::proportional(22.0), egui::Color32::WHITE);
        let pos = egui::pos2(rect.left() + 20.0, rect.bottom() - galley.size().y - 20.0);
        painter.rect_filled(egui::Rect::from_min_size(pos, galley.size()).expand(6.0), 4.0, shadow);
        painter.galley(pos, galley, egui::Color32::WHITE);
    }

    fn status_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.label(format!("GPU: {}", self.adapter));
            ui.separator();
            match self.last_render_ms() {
                Some(ms) => ui.label(format!("viewport render {ms:.1} ms")),
                None => ui.label("viewport render –"),
            };
            if self.scale > 1 {
                ui.label(format!("(1/{} resolution while dragging)", self.scale));
            }
            if self.compiling() {
                ui.label("(general shader while the specialised one compiles)");
            }
            for w in self.warnings() {
                ui.separator();
                ui.colored_label(egui::Color32::from_rgb(255, 190, 60), format!("warning: {w}"));
            }
            let render_error = self.report.lock().ok().and_then(|r| r.error.clone());
            if let Some(e) = render_error {
                ui.separator();
                ui.colored_label(egui::Color32::from_rgb(255, 110, 110), format!("render error: {e}"));
            }
            if let Some(s) = &self.status {
                ui.separator();
                let color = if s.error { egui::Color32::from_rgb(255, 110, 110) } else { ui.visuals().text_color() };
                ui.colored_label(color, &s.text);
            }
        });
    }

    fn top_bar_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.strong("shadelab");
            ui.separator();
            let current = self.preset.clone().unwrap_or_else(|| "(custom)".into());
            egui::ComboBox::from_label("Preset").selected_text(current).show_ui(ui, |ui| {
                for name in presets::names() {
                    if ui
                        .selectable_label(self.preset.as_deref() == Some(name), name)
                        .on_hover_text(presets::description(name))
                        .clicked()
                    {
                        self.apply_preset(name);
                    }
                }
            });
            if ui.button("Reset to preset").on_hover_text("Back to the chosen preset's settings").clicked() {
                let name = self.preset.clone().unwrap_or_else(|| "default".into());
                self.apply_preset(&name);
            }
            ui.separator();
            if ui.button("Export…").on_hover_text("Save the viewport or the window as PNG (Ctrl+S)").clicked() {
                self.show_export = !self.show_export;
            }
            if ui
                .button("Presentation")
                .on_hover_text("Viewport fills the window, formulas overlaid large (F11)")
                .clicked()
            {
                self.presentation = true;
            }
            if ui.button("Keys").on_hover_text("All keyboard shortcuts (F1 or ?)").clicked() {
                self.show_keys = !self.show_keys;
            }
            ui.separator();
            ui.label("UI scale");
            let r = ui
                .add(egui::Slider::new(&mut self.ui_scale, 0.75..=2.5).step_by(0.05))
                .on_hover_text("Size of the panels' text and widgets (for projectors)");
            if r.drag_stopped() || (r.changed() && !r.dragged()) {
                ui.ctx().set_zoom_factor(self.ui_scale);
            }
        });
    }

    /// For the smoke test: the viewport's rectangle in physical pixels and the render count.
    fn write_status_file(&mut self) {
        if self.status_file.is_none() {
            return;
        }
        self.frames += 1;
        let (ms, compiling) = (self.last_render_ms().unwrap_or(0.0), u8::from(self.compiling()));
        let rest = format!(
            "renders {}\nframes {}\nrender_ms {ms:.2}\nscale {}\ncompiling {compiling}\n",
            self.viewport_renders(),
            self.frames,
            self.scale
        );
        let text = match self.viewport_px {
            Some([x, y, w, h]) => format!("viewport {x} {y} {w} {h}\n{rest}"),
            None => format!("viewport none\n{rest}"),
        };
        if let Some((path, last)) = &mut self.status_file
            && *last != text
            && crate::files::write_bytes(path.as_path(), text.as_bytes()).is_ok()
        {
            *last = text;
        }
    }

    fn keys_window(&mut self, ctx: &egui::Context) {
        let mut open = self.show_keys;
        egui::Window::new("Keys").open(&mut open).collapsible(false).resizable(false).show(ctx, |ui| {
            egui::Grid::new("keys").striped(true).show(ui, |ui| {
                for (k, what) in KEYS {
                    ui.monospace(*k);
                    ui.label(*what);
                    ui.end_row();
                }
            });
            ui.label("Shortcuts work when no text field or button has keyboard focus.");
        });
        self.show_keys = open && self.show_keys;
    }

    fn export_window_ui(&mut self, ctx: &egui::Context) {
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

/// Every shortcut, for the Keys window and the README.
pub const KEYS: &[(&str, &str)] = &[
    ("B", "toggle Phong / Blinn-Phong (each keeps its exponent: 8 and 32)"),
    ("Space", "toggle gamma correction: output encode and the texture's sRGB decode together"),
    ("L", "toggle attenuation 1/d / 1/d² (from none or Kc-Kl-Kq: 1/d)"),
    ("F1 or ?", "show or hide this list"),
    ("Ctrl+S", "export the viewport as PNG at the export resolution"),
    ("F11", "presentation mode (Esc leaves it)"),
    ("left-drag", "orbit the camera"),
    ("right-drag", "pan"),
    ("wheel", "zoom"),
    ("double-click", "reset the camera to the preset's"),
];

impl eframe::App for ShadelabApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        if let Some(s) = self.screenshot_result.lock().ok().and_then(|mut r| r.take()) {
            self.status = Some(s);
        }
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).filter(|p| !p.as_os_str().is_empty()).collect()
        });
        for path in dropped {
            self.open_dropped(&path);
        }
        self.handle_keys(&ctx);
        if self.presentation {
            let near_edge = ctx.input(|i| i.pointer.hover_pos()).is_some_and(|p| p.x < 12.0);
            let in_panel = ctx.input(|i| i.pointer.hover_pos()).is_some_and(|p| p.x < 380.0);
            self.reveal_panels = near_edge || (self.reveal_panels && in_panel);
        }
        if !self.presentation {
            egui::Panel::top("top").show(ui, |ui| self.top_bar_ui(ui));
            egui::Panel::bottom("status").show(ui, |ui| self.status_ui(ui));
            egui::Panel::left("controls").resizable(true).default_size(340.0).show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| controls::controls_ui(self, ui));
            });
        }
        if !self.presentation {
            egui::Panel::right("plots").resizable(true).default_size(300.0).show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| plots::plots_ui(&self.params, ui));
            });
        }
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| self.viewport_ui(ui));
        if self.presentation && self.reveal_panels {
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
        self.keys_window(&ctx);
        self.export_window_ui(&ctx);
        self.write_status_file();
        self.autosave();
        if self.scale > 1 || self.compiling() {
            // Come back for the full-resolution render once the drag has stopped, or to swap
            // in the specialised shader once its worker thread is done.
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
    }

    fn on_exit(&mut self) {
        if self.persist {
            // Nothing else can be told at exit: the message goes to the terminal.
            if let Err(e) = settings::save(&self.saved()) {
                eprintln!("shadelab: the settings were not saved: {e}");
            }
        }
    }
}

/// Opens the window with the given params (and the preset they came from), or with the last
/// session's settings (the default scene the first time).
pub fn run_window(start: Option<(Params, Option<String>)>) -> anyhow::Result<()> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size(WINDOW_SIZE)
            .with_min_inner_size([640.0, 400.0])
            .with_title("shadelab — Advanced Lighting playground")
            .with_drag_and_drop(true),
        ..Default::default()
    };

    let build = move |cc: &eframe::CreationContext<'_>| {
        let mut app = ShadelabApp::new(cc);
        if let Some((params, preset)) = start {
            app.params = params;
            app.preset = preset;
        }
        app
    };
    eframe::run_native("shadelab", options, Box::new(|cc| Ok(Box::new(build(cc))))).map_err(|e| {
        anyhow::anyhow!(
            "could not open the window: {e}. Without a GPU driver install the software rasteriser: \
             `sudo apt-get install mesa-vulkan-drivers`"
        )
    })
}
