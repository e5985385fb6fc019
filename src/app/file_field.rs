//! Path fields: the typed path as before, and a "…" button beside it that opens shadelab's
//! in-window file dialog ([`super::file_dialog`]) with the recent files and folders of the
//! field's kind ([`super::recent`]).

use std::path::PathBuf;

use egui::{Key, Role, TextEdit, Ui, WidgetInfo};

use super::file_dialog;
use super::recent::with_recent;

pub use super::recent::{MAX_RECENT, Mode, PathKind, Recent, RecentHandle, install, replace, snapshot};

/// Width of a path field's text box: with "…" and a Load button it fits the side panel at its
/// narrowest (30 % of a 1024 px window).
pub(super) const FIELD_WIDTH: f32 = 150.0;

/// A path field: the text box (typed paths work as before), then a "…" button that opens the
/// in-window file dialog for `kind` (its filter, its recent list). Call it in a
/// `ui.horizontal`, with a unique `id` per field. It returns the path chosen in the dialog
/// (also written into `field`) or, when Enter is pressed in the text box, the typed one; the
/// caller loads it exactly as it loads a typed path, so a bad file gets the same message and
/// changes nothing. Folders chosen in the dialog are remembered here; the caller remembers a
/// file once it has loaded ([`ShadelabApp::remember`]). Drag-and-drop is the window's.
///
/// ```ignore
/// ui.horizontal(|ui| {
///     let chosen = path_field_ui(ui, "model", &mut app.model_field, PathKind::Model);
///     if chosen.is_some() | ui.button("Load model").clicked() {
///         app.load_model_file(Path::new(app.model_field.trim()));
///     }
/// });
/// ```
pub fn path_field_ui(ui: &mut Ui, id: &str, field: &mut String, kind: PathKind) -> Option<PathBuf> {
    let owner = egui::Id::unique(("shadelab path field", id));
    let edit = ui.add(TextEdit::singleline(field).hint_text(kind.hint()).desired_width(FIELD_WIDTH));
    let typed = edit.lost_focus() && ui.input(|i| i.key_pressed(Key::Enter)) && !field.trim().is_empty();
    let browse = ui.button("…").on_hover_text(format!("{}: pick it in a file dialog", kind.title()));
    browse.widget_info(|| WidgetInfo::labeled(Role::Button, true, format!("Browse: {}", kind.name())));
    if browse.clicked() {
        let recent = with_recent(ui.ctx(), |r| r.list(kind).to_vec()).unwrap_or_default();
        file_dialog::open(ui.ctx(), owner, kind, field, recent);
    }
    if let Some(path) = file_dialog::show(ui.ctx(), owner) {
        *field = path.display().to_string();
        if kind.mode() == Mode::Folder {
            with_recent(ui.ctx(), |r| r.push(kind, &path));
        }
        return Some(path);
    }
    typed.then(|| PathBuf::from(field.trim()))
}
