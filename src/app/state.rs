//! The window's state, by room: the scene and its views, the viewport, the inspector,
//! presentation and the lecture, export, shader editing, files and the window itself. Only
//! the data: each room's behaviour lives beside its own type, and the app's own drawing in
//! the `*_ui` files and `mod.rs`.

use crate::Params;
use crate::scene::Encode;

use super::dock::InspectorDock;
use super::exercise::ExerciseRoom;
use super::exporting::{ExportJobs, ExportSettings};
use super::falsecolour::FalseColour;
use super::falsereference::ReferenceWorker;
use super::file_field::RecentHandle;
use super::history::History;
use super::lecture::LectureState;
use super::model_load::ModelLoad;
use super::multiview::MultiView;
use super::paint::PaintHandle;
use super::pen::Pen;
use super::plots::{PlotKind, PlotProbe};
use super::probing::Probing;
use super::projector::Projector;
use super::settings::Saved;
use super::shader_edit::ShaderEdit;
use super::status::Status;
use super::status_file::StatusFile;
use super::sweep_export::SweepExport;

/// A frame slower than this while dragging makes the viewport render at reduced resolution.
pub const SLOW_FRAME_MS: f64 = 30.0;
/// The lowest preview resolution while dragging: ½ (a ¼ preview was too coarse to judge a
/// highlight by; the window's panels, not the viewport, were most of a slow frame).
pub const MAX_DRAG_SCALE: u32 = 2;
/// Sphere segments of the lowest-resolution preview while dragging on a slow GPU: at ½
/// resolution 48 segments stray from the true silhouette by under 0.4 pixel.
pub const PREVIEW_SPHERE_SEGMENTS: u32 = 48;
/// Window size at start.
pub const WINDOW_SIZE: [f32; 2] = [1280.0, 800.0];
/// Frames the window asks for after a render to collect its GPU time (it takes 1-3).
pub(in crate::app) const TIMING_FRAMES: u32 = 10;

/// The window's state, by room: each group's type lives in the file that works on it.
pub struct ShadelabApp {
    // The scene and its views.
    /// The selected view's parameters (every control edits these).
    pub params: Params,
    /// Every view (A–D), the selected one stale (`params` is live), and how they are shown.
    pub compare: MultiView,
    /// The preset the settings started from ("Reset to preset").
    pub preset: Option<String>,
    /// The encode Space restores when it turns gamma correction back on.
    pub(in crate::app) gamma_on_encode: Encode,
    /// The Scene section's model field and the model load in flight (`model_load`).
    pub model: ModelLoad,
    /// Undo and redo of the scene (`history`, `history_ui`).
    pub history: History,

    /// The viewport and its painting.
    pub viewport: ViewportRoom,
    /// The inspector: probes, false colour and the f64 reference.
    pub inspector: InspectorRoom,
    /// Presentation mode.
    pub presentation: PresentationRoom,
    /// The projector window (the main window is then the lecturer's console).
    pub projector: Projector,
    /// The guided lecture, when one is open (`shadelab lecture`, the Lecture section).
    pub lecture: Option<LectureState>,
    /// The lecturer's pen and its strokes on the viewport.
    pub pen: Pen,
    /// Exercise mode (`shadelab exercise start`): the exercise open, and the passes.
    pub exercises: ExerciseRoom,
    /// Export: its settings, its window and the jobs in flight.
    pub export: ExportRoom,
    /// "Export sweep…": its dialog and the export running on its worker (`sweep_export`).
    pub sweep: SweepExport,
    /// Live shader editing: the shader folder, its watcher, the last load's error, the editor.
    pub shader: ShaderEdit,
    /// Files: the path fields and the recent lists.
    pub files: FilesRoom,
    /// The window itself: scale, keys, the status line, the settings file.
    pub window: WindowRoom,
}

/// The viewport and its painting.
pub struct ViewportRoom {
    /// egui's render state, the viewport's report and the paint resources behind them.
    pub(in crate::app) paint: PaintHandle,
    /// Physical pixels per rendered pixel (> 1 while dragging on a slow GPU).
    pub scale: u32,
    /// The viewport's rectangle in physical pixels in the last frame: x, y, width, height.
    pub viewport_px: Option<[u32; 4]>,
    /// The size the views render at: the viewport's, or the projector window's while it is
    /// open (the console previews its image). The lecture's probes are placed at it.
    pub render_px: Option<[u32; 2]>,
    /// "Error vs f64": the reference the window that records the renders made this frame.
    pub(in crate::app) reference: Option<(std::sync::Arc<image::RgbaImage>, u64)>,
    /// Frames asked for since the last render to collect its time (at most `TIMING_FRAMES`).
    pub(in crate::app) timing_frames: u32,
    pub(in crate::app) timing_renders: u64,
}

/// The inspector: probes, false colour and the f64 reference.
pub struct InspectorRoom {
    /// The pixel inspector's probes and the GPU's answers.
    pub probing: Probing,
    /// The probes the plots mark (the pixel inspector fills them).
    pub plot_probes: Vec<PlotProbe>,
    /// The term every view shows as false colour (`Off`: the images).
    pub false_colour: FalseColour,
    /// The heat maps' colours (false colour and the difference layout).
    pub heat_map: crate::figure::HeatMap,
    /// "Error vs f64": view A's f64 reference, computed on a worker thread.
    pub(in crate::app) reference: ReferenceWorker,
    /// The docked panel's remembered height and collapsed state.
    pub dock: InspectorDock,
    /// The docked panel's rectangle in the last frame, in points (`None`: not shown).
    pub dock_rect: Option<egui::Rect>,
}

/// Presentation mode.
#[derive(Default)]
pub struct PresentationRoom {
    /// Presentation mode is on: the viewport and a big plot fill the window.
    pub on: bool,
    /// The plot shown large beside the viewport in presentation mode (P cycles it).
    pub big_plot: Option<PlotKind>,
    /// Whether the last frame's plots ended inside their panel (no scrolling needed).
    pub plots_fit: bool,
    /// Presentation mode's controls, shown while the pointer is at the left edge.
    pub(in crate::app) reveal_panels: bool,
}

/// Export: its settings, its window and the jobs in flight.
pub struct ExportRoom {
    pub settings: ExportSettings,
    /// The export window is open.
    pub show: bool,
    /// Exports and screenshots finishing on other threads.
    pub(in crate::app) jobs: ExportJobs,
}

/// Files: the path fields and the recent lists.
pub struct FilesRoom {
    /// Path fields of the Presets and texture sections.
    pub file_field: String,
    pub save_field: String,
    pub texture_field: String,
    /// Recent files and folders per kind (the path fields' dialogs find them in egui's memory).
    pub recent: RecentHandle,
}

/// The window itself.
pub struct WindowRoom {
    pub ui_scale: f32,
    pub show_keys: bool,
    pub status: Option<Status>,
    /// The window clears to the panels' colour, so they skip their fill (`window::panel_frame`).
    pub panels_by_clear: bool,
    /// `SHADELAB_STATUS_FILE`: where the smoke test reads the viewport's place and renders.
    pub(in crate::app) status_file: StatusFile,
    /// The settings as last saved, and when: saved again every 30 s while they change, and
    /// at exit. `None`: never saved (tests leave the settings file alone).
    pub(in crate::app) last_saved: Option<(Saved, std::time::Instant)>,
}
