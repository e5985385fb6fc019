//! The settings that come back on the next start, kept in shadelab's own file
//! (`$XDG_DATA_HOME/shadelab/settings.ron`, else `~/.local/share/shadelab/settings.ron`; on
//! Windows, where HOME is seldom set, else `%APPDATA%\shadelab\settings.ron`),
//! read through the capped reader and written atomically. eframe's own storage rewrites its
//! file in place, so a crash or a full disk while saving could lose every setting.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::ExportSettings;
use super::recent::Recent;
use crate::Params;
use crate::files;
use crate::scene::Encode;

/// What comes back on the next start.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Saved {
    pub params: Params,
    pub preset: Option<String>,
    pub ui_scale: f32,
    pub export: ExportSettings,
    pub gamma_on_encode: Encode,
    /// Recent files and folders per kind (absent in files written before they were kept).
    pub recent: Recent,
    /// The exercises passed, and when (absent in files written before there were any).
    pub exercises: crate::exercise::Progress,
    /// Where the projector window goes (absent in files written before it existed).
    pub projector: super::projector::Placement,
    /// The docked inspector's height and collapsed state (absent in older files).
    pub inspector: super::dock::InspectorDock,
    /// The heat maps' colours (absent in files written before there was a choice).
    pub heat_map: crate::figure::HeatMap,
}

impl Default for Saved {
    fn default() -> Self {
        Self {
            params: Params::default(),
            preset: Some("default".into()),
            ui_scale: 1.0,
            export: ExportSettings::default(),
            gamma_on_encode: Encode::Pow,
            recent: Recent::default(),
            exercises: crate::exercise::Progress::default(),
            projector: Default::default(),
            inspector: Default::default(),
            heat_map: crate::figure::HeatMap::default(),
        }
    }
}

/// Where the settings live; `None` when neither `XDG_DATA_HOME` nor `HOME` is set (nor, on
/// Windows, `APPDATA`).
pub fn path() -> Option<PathBuf> {
    let data = std::env::var_os("XDG_DATA_HOME")
        .filter(|d| !d.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")))
        .or_else(app_data)?;
    Some(data.join("shadelab").join("settings.ron"))
}

/// Windows' own folder for a user's application data.
#[cfg(windows)]
fn app_data() -> Option<PathBuf> {
    std::env::var_os("APPDATA").filter(|d| !d.is_empty()).map(PathBuf::from)
}

#[cfg(not(windows))]
fn app_data() -> Option<PathBuf> {
    None
}

/// Last session's settings: `Ok(None)` on a first start, `Err` with the reason when the file
/// is unreadable or invalid (the app then starts with the default scene and says why).
pub fn load() -> Result<Option<Saved>, String> {
    let Some(path) = path() else { return Ok(None) };
    load_from(&path)
}

/// [`load`] from the settings file at `path`.
pub fn load_from(path: &std::path::Path) -> Result<Option<Saved>, String> {
    if !path.exists() {
        return Ok(None);
    }
    let text = files::read_text(path, files::Kind::Params).map_err(|e| e.to_string())?;
    let saved: Saved = ron::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    saved.params.validate().map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(Some(saved))
}

/// Writes the settings atomically, creating the folder on first use.
pub fn save(saved: &Saved) -> Result<PathBuf, String> {
    let path = path().ok_or("neither XDG_DATA_HOME nor HOME is set")?;
    save_to(&path, saved)?;
    Ok(path)
}

/// [`save`] to the settings file at `path`.
pub fn save_to(path: &std::path::Path, saved: &Saved) -> Result<(), String> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    // Exercise passes come from the window and from `exercise check`: a pass the file already
    // holds is kept, whoever wrote it.
    let mut saved = saved.clone();
    if let Ok(Some(on_disk)) = load_from(path) {
        saved.exercises.merge(&on_disk.exercises);
    }
    let text = ron::ser::to_string_pretty(&saved, ron::ser::PrettyConfig::new()).map_err(|e| e.to_string())?;
    files::write_bytes(path, text.as_bytes()).map_err(|e| e.to_string())
}
