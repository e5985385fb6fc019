//! What a path field and its file dialog share: the kinds of path (which files, whether
//! they open, save or pick a folder) and the recent files and folders per kind, kept in the
//! settings file (`settings::Saved::recent`) so they survive a restart and found by the
//! fields in egui's memory.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use serde::{Deserialize, Serialize};

/// Recent entries kept per kind.
pub const MAX_RECENT: usize = 8;
/// What a path field holds: which files the dialog lists, whether it opens, saves or picks a
/// folder, and which recent list it shares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathKind {
    /// A params file (`.ron`) or a PNG shadelab exported.
    Params,
    /// "Save as": a new params file.
    SaveParams,
    /// A PNG or JPEG texture.
    Texture,
    /// A grey PNG specular map (shares the texture's recent list).
    SpecularMap,
    /// A mesh: OBJ, glTF or GLB.
    Model,
    /// A lecture file (`.ron`).
    Lecture,
    ShaderFolder,
    ExportFolder,
    /// "Export sweep…": a new animated PNG or GIF.
    SaveSweep,
    /// "Save plot as SVG": a new .svg file (shares the export folder's recent list).
    SavePlot,
}

/// How the dialog finishes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// An existing file that passes the kind's filter.
    Open,
    /// A file name in a folder (the caller never overwrites: `export::unused_path`).
    Save,
    /// A folder.
    Folder,
}

impl PathKind {
    pub fn mode(self) -> Mode {
        match self {
            Self::SaveParams | Self::SaveSweep | Self::SavePlot => Mode::Save,
            Self::ShaderFolder | Self::ExportFolder => Mode::Folder,
            _ => Mode::Open,
        }
    }

    /// File extensions listed (lower case); folders are always listed.
    pub fn extensions(self) -> &'static [&'static str] {
        match self {
            Self::Params => &["ron", "png"],
            Self::SaveParams | Self::Lecture => &["ron"],
            Self::Texture => &["png", "jpg", "jpeg"],
            Self::SpecularMap => &["png"],
            Self::Model => &["obj", "glb", "gltf"],
            Self::SaveSweep => &["png", "gif"],
            Self::SavePlot => &["svg"],
            Self::ShaderFolder | Self::ExportFolder => &[],
        }
    }

    /// Whether a file of this name is listed (extensions compared case-insensitively).
    pub fn accepts(self, name: &str) -> bool {
        let ext = Path::new(name).extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
        ext.is_some_and(|ext| self.extensions().contains(&ext.as_str()))
    }

    /// The dialog's title.
    pub fn title(self) -> &'static str {
        match self {
            Self::Params => "Open params",
            Self::SaveParams => "Save params as",
            Self::Texture => "Open texture",
            Self::SpecularMap => "Open specular map",
            Self::Model => "Open model",
            Self::Lecture => "Open lecture",
            Self::ShaderFolder => "Choose the shader folder",
            Self::ExportFolder => "Choose the export folder",
            Self::SaveSweep => "Save sweep as",
            Self::SavePlot => "Save plot as SVG",
        }
    }

    /// What the dialog lists, in words.
    pub fn filter_text(self) -> &'static str {
        match self {
            Self::Params => "params files (.ron) and PNGs exported by shadelab (.png)",
            Self::SaveParams => "params files (.ron)",
            Self::Texture => "PNG and JPEG images (.png, .jpg, .jpeg)",
            Self::SpecularMap => "grey PNG images (.png)",
            Self::Model => "models (.obj, .glb, .gltf)",
            Self::Lecture => "lecture files (.ron)",
            Self::SaveSweep => "animated PNGs and GIFs (.png, .gif)",
            Self::SavePlot => "SVG drawings (.svg)",
            Self::ShaderFolder | Self::ExportFolder => "folders",
        }
    }

    pub(super) fn hint(self) -> &'static str {
        match self {
            Self::Params => "params .ron or exported .png",
            Self::SaveParams => "my-scene.ron",
            Self::Texture => "path to a PNG or JPEG",
            Self::SpecularMap => "path to a grey PNG",
            Self::Model => "path to an .obj, .glb or .gltf",
            Self::Lecture => "lecture .ron file",
            Self::SaveSweep => "sweep.png or .gif",
            Self::SavePlot => "plot.svg",
            Self::ShaderFolder | Self::ExportFolder => "folder",
        }
    }

    /// The browse button's accessible name ("Browse: texture").
    pub(super) fn name(self) -> &'static str {
        match self {
            Self::Params => "params",
            Self::SaveParams => "save params",
            Self::Texture => "texture",
            Self::SpecularMap => "specular map",
            Self::Model => "model",
            Self::Lecture => "lecture",
            Self::ShaderFolder => "shader folder",
            Self::ExportFolder => "export folder",
            Self::SaveSweep => "sweep",
            Self::SavePlot => "plot",
        }
    }
}

/// Recent files and folders per kind, most recent first, at most [`MAX_RECENT`] each.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Recent {
    pub params: Vec<PathBuf>,
    pub texture: Vec<PathBuf>,
    pub model: Vec<PathBuf>,
    pub lecture: Vec<PathBuf>,
    pub shader_folder: Vec<PathBuf>,
    pub export_folder: Vec<PathBuf>,
    /// Sweeps exported ("Export sweep…").
    pub sweep: Vec<PathBuf>,
}

impl Recent {
    pub fn list(&self, kind: PathKind) -> &[PathBuf] {
        let Self { params, texture, model, lecture, shader_folder, export_folder, sweep } = self;
        match kind {
            PathKind::Params | PathKind::SaveParams => params,
            PathKind::Texture | PathKind::SpecularMap => texture,
            PathKind::Model => model,
            PathKind::Lecture => lecture,
            PathKind::ShaderFolder => shader_folder,
            PathKind::ExportFolder | PathKind::SavePlot => export_folder,
            PathKind::SaveSweep => sweep,
        }
    }

    fn list_mut(&mut self, kind: PathKind) -> &mut Vec<PathBuf> {
        let Self { params, texture, model, lecture, shader_folder, export_folder, sweep } = self;
        match kind {
            PathKind::Params | PathKind::SaveParams => params,
            PathKind::Texture | PathKind::SpecularMap => texture,
            PathKind::Model => model,
            PathKind::Lecture => lecture,
            PathKind::ShaderFolder => shader_folder,
            PathKind::ExportFolder | PathKind::SavePlot => export_folder,
            PathKind::SaveSweep => sweep,
        }
    }

    /// Puts `path` (made absolute) first in its kind's list.
    pub fn push(&mut self, kind: PathKind, path: &Path) {
        let path = std::path::absolute(path).unwrap_or_else(|_| path.to_owned());
        let list = self.list_mut(kind);
        list.retain(|p| *p != path);
        list.insert(0, path);
        list.truncate(MAX_RECENT);
    }

    /// Forgets the paths found missing (the dialog checks them on its worker thread).
    pub fn prune(&mut self, kind: PathKind, missing: &[PathBuf]) {
        self.list_mut(kind).retain(|p| !missing.contains(p));
    }
}

/// The recent lists, shared by the app (which saves them) and the path fields (which find
/// them in egui's memory: a field needs no reference to the app).
pub type RecentHandle = Arc<Mutex<Recent>>;

fn recent_id() -> egui::Id {
    egui::Id::unique("shadelab recent files")
}

/// A new, empty handle, made known to the path fields of `ctx`.
pub fn install(ctx: &egui::Context) -> RecentHandle {
    let handle = RecentHandle::default();
    ctx.data_mut(|d| d.insert_temp(recent_id(), handle.clone()));
    handle
}

/// The recent lists as they are now (for the settings file).
pub fn snapshot(handle: &RecentHandle) -> Recent {
    handle.lock().map(|r| r.clone()).unwrap_or_default()
}

/// Replaces the recent lists (last session's, at start).
pub fn replace(handle: &RecentHandle, recent: Recent) {
    if let Ok(mut r) = handle.lock() {
        *r = recent;
    }
}

/// Runs `f` on the recent lists the path fields of `ctx` share (nothing before `install`).
pub(super) fn with_recent<R>(ctx: &egui::Context, f: impl FnOnce(&mut Recent) -> R) -> Option<R> {
    let handle: RecentHandle = ctx.data(|d| d.get_temp(recent_id()))?;
    let mut recent = handle.lock().ok()?;
    Some(f(&mut recent))
}
