//! The app's side of the path fields: opening what a field names, remembering what loaded.

use super::ShadelabApp;
use super::recent::PathKind;
use std::path::Path;

impl ShadelabApp {
    /// Remembers a path that loaded (or saved, or was chosen) as the most recent of its kind.
    pub fn remember(&self, kind: PathKind, path: &Path) {
        if let Ok(mut r) = self.files.recent.lock() {
            r.push(kind, path);
        }
    }
}
