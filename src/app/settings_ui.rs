//! The app's side of the settings: saving and restoring the last session.

use super::ShadelabApp;
use super::settings::{Saved, save};

impl ShadelabApp {
    /// The settings to keep for the next start.
    pub(super) fn saved(&self) -> Saved {
        Saved {
            params: self.params.clone(),
            preset: self.preset.clone(),
            ui_scale: self.window.ui_scale,
            export: self.export.settings.clone(),
            gamma_on_encode: self.gamma_on_encode,
            inspector: self.inspector.dock,
            heat_map: self.inspector.heat_map,
            recent: super::file_field::snapshot(&self.files.recent),
            // The file's passes (another process's too) are merged in when it is written.
            exercises: self.exercises.progress.clone(),
            projector: self.projector.placement.clone(),
        }
    }

    /// Saves changed settings at most every 30 s, so a crash loses little; only on frames
    /// that happen anyway (an idle window never wakes up for it).
    pub(super) fn autosave(&mut self) {
        let Some((last, at)) = &self.window.last_saved else { return };
        if at.elapsed().as_secs() < 30 {
            return;
        }
        let saved = self.saved();
        if *last == saved {
            return;
        }
        if let Err(e) = save(&saved) {
            self.error(format!("settings not saved: {e}"));
        }
        self.window.last_saved = Some((saved, std::time::Instant::now()));
    }
}
