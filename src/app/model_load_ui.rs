//! The app's side of model loading: starting a load and applying what the worker finished.

use super::ShadelabApp;
use super::file_field::{PathKind, path_field_ui};
use crate::model::{self, ModelError};
use crate::scene::Object;
use std::path::{Path, PathBuf};
use std::sync::mpsc;

impl ShadelabApp {
    /// Starts loading the model at `path` on a worker; a newer request replaces an older one.
    pub fn load_model_file(&mut self, path: &Path) {
        // Absolute, so a params file saved elsewhere still finds it.
        let path = std::path::absolute(path).unwrap_or_else(|_| path.to_owned());
        let (tx, rx) = mpsc::channel();
        let job = path.clone();
        let spawned = std::thread::Builder::new().name("shadelab model".into()).spawn(move || {
            // The receiver may be gone (a newer load): nothing to report then.
            let _ = tx.send(model::load(&job).map(|m| m.indices.len() / 3));
        });
        match spawned {
            Ok(_) => {
                self.info(format!("loading model {}…", path.display()));
                self.model.pending = Some((path, rx));
            }
            Err(e) => self.error(format!("model not loaded, scene kept: no worker thread ({e})")),
        }
    }

    /// Takes the worker's answer if it is there: the scene shows the model, or the status
    /// line says why not and the scene is kept.
    pub fn poll_model(&mut self, ctx: &egui::Context) {
        let Some((path, rx)) = &self.model.pending else { return };
        let result = match rx.try_recv() {
            Ok(result) => result,
            Err(mpsc::TryRecvError::Empty) => {
                ctx.request_repaint_after(std::time::Duration::from_millis(30));
                return;
            }
            Err(mpsc::TryRecvError::Disconnected) => {
                Err(ModelError::Parse { path: path.clone(), format: "model", reason: "the loader stopped".into() })
            }
        };
        let path = path.clone();
        self.model.pending = None;
        match result {
            Ok(triangles) => {
                self.params.scene.object = Object::Model(path.clone());
                self.preset = None;
                self.model.field = path.display().to_string();
                self.remember(PathKind::Model, &path);
                self.info(format!("model {} ({triangles} triangles, scaled into the unit sphere)", path.display()));
            }
            Err(e) => self.error(format!("model not loaded, scene kept: {e}")),
        }
    }
}

/// The model path field (typed, or picked in the file dialog) and its Load button.
pub fn model_field_ui(app: &mut ShadelabApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        let chosen = path_field_ui(ui, "model", &mut app.model.field, PathKind::Model);
        let load = ui.add_enabled(!app.model.pending(), egui::Button::new("Load model"));
        let clicked = load.on_hover_text("Or drop an .obj, .gltf or .glb file on the window").clicked();
        if let Some(path) = chosen.or_else(|| clicked.then(|| PathBuf::from(app.model.field.trim()))) {
            app.load_model_file(&path);
        }
    });
}
