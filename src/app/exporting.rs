//! Export: the viewport rendered offscreen at slide resolutions, and window screenshots.

use std::sync::atomic::AtomicUsize;
use std::sync::{Arc, Mutex};

use serde::{Deserialize, Serialize};

use super::status::Status;

/// Exports finishing off the UI thread (a ꟻLIP figure's map and PNG, a screenshot): how many
/// are in flight, and the status line the last one left for the next frame.
#[derive(Default)]
pub(super) struct ExportJobs {
    pub(super) in_flight: Arc<AtomicUsize>,
    pub(super) done: Arc<Mutex<Option<Status>>>,
}

/// Export resolutions offered for slides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ExportSize {
    Viewport,
    FullHd,
    Uhd,
    Custom,
}

/// What an export of several views writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ExportViews {
    /// One figure: the comparison as shown (through `figure::render`).
    #[default]
    AsShown,
    /// One PNG per view, named with its letter and label.
    EachView,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ExportSettings {
    pub size: ExportSize,
    /// With several views: the comparison as shown, or each view on its own.
    pub views: ExportViews,
    pub custom: [u32; 2],
    /// Folder the PNGs go to.
    pub folder: String,
    /// File name without extension; `-2`, `-3`, … is added instead of overwriting.
    pub name: String,
    /// Draw the pen's strokes onto the exported image.
    pub annotations: bool,
}

impl Default for ExportSettings {
    fn default() -> Self {
        Self {
            size: ExportSize::FullHd,
            views: ExportViews::AsShown,
            custom: [2560, 1440],
            folder: ".".into(),
            name: "shadelab".into(),
            annotations: false,
        }
    }
}

/// A short file-name part from a chip's label: "Phong 8" → "-phong-8", "gamma off · 1/d" →
/// "-gamma-off-1-d"; nothing for an empty label.
pub(super) fn slug(label: &str) -> String {
    let mut out = String::new();
    for c in label.chars().flat_map(char::to_lowercase) {
        if c.is_ascii_alphanumeric() {
            out.push(c);
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    let s: String = out.trim_matches('-').chars().take(32).collect();
    if s.is_empty() { s } else { format!("-{}", s.trim_end_matches('-')) }
}

#[cfg(test)]
mod tests {
    #[test]
    pub(super) fn slugs_are_short_file_names() {
        assert_eq!(super::slug("Phong 8"), "-phong-8");
        assert_eq!(super::slug("gamma off · 1/d²"), "-gamma-off-1-d");
        assert_eq!(super::slug(""), "");
    }
}
