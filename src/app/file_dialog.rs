//! shadelab's file dialog, drawn inside the egui window (so it works under a bare X server
//! with no desktop portal): a folder's listing filtered by the field's kind, Places and
//! Recent beside it, open / save / folder modes, keys (↑/↓, Enter, Alt+↑, Esc).
//!
//! Plain text only: egui's default fonts here have no emoji glyphs (folders end in `/`).
//!
//! Our own rather than `egui_file` 0.29 (the one dialog crate on egui 0.37): it lists a folder
//! synchronously inside the frame with a stat per entry, so a large folder stalls the window
//! and a hung network mount freezes it; it prints rename/new-folder errors to stdout; and it
//! has no place for a Recent list. Here a worker thread lists the folder (and checks that the
//! recent paths still exist) and the frame only draws what came back. The dialog never reads
//! a file: the caller opens the chosen path through `files::read`, as for a typed one.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, mpsc};

use egui::{Align2, Key, RichText, Ui};

use super::recent::{Mode, PathKind, with_recent};
use listing::{Entry, Listed, MAX_ENTRIES, absolute, parent};

mod listing;

enum Listing {
    Loading(mpsc::Receiver<Listed>),
    Ready { entries: Vec<Entry>, truncated: bool },
    Failed(String),
}

/// The open dialog (one at a time, for the path field `owner`).
struct Dialog {
    owner: egui::Id,
    kind: PathKind,
    dir: PathBuf,
    /// The location box's text (Enter goes there).
    location: String,
    /// Save mode: the file name typed.
    name: String,
    listing: Listing,
    /// Indices into the listing's entries that the filter shows.
    visible: Vec<usize>,
    selected: Option<usize>,
    show_hidden: bool,
    recent: Vec<PathBuf>,
    chosen: Option<PathBuf>,
    cancelled: bool,
    /// The keyboard moved the selection: scroll it into view.
    scroll_to_selected: bool,
    /// The pass that last drew it (its field may be hidden: a collapsed section).
    shown_pass: u64,
}

type Slot = Arc<Mutex<Option<Dialog>>>;

fn slot(ctx: &egui::Context) -> Slot {
    ctx.data_mut(|d| d.get_temp_mut_or_default::<Slot>(egui::Id::unique("shadelab file dialog")).clone())
}

/// Opens the dialog for the field `owner` (replacing any other), starting in the typed path's
/// folder, else the most recent one's, else the working folder.
pub fn open(ctx: &egui::Context, owner: egui::Id, kind: PathKind, field: &str, recent: Vec<PathBuf>) {
    let typed = field.trim();
    let folder_of = |p: &Path| if kind.mode() == Mode::Folder { p.to_owned() } else { parent(p) };
    let start = if !typed.is_empty() {
        if typed.ends_with('/') { PathBuf::from(typed) } else { folder_of(Path::new(typed)) }
    } else {
        recent.first().map_or_else(|| PathBuf::from("."), |p| folder_of(p))
    };
    let name = match kind.mode() {
        Mode::Save => Path::new(typed).file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
        _ => String::new(),
    };
    let mut dialog = Dialog {
        owner,
        kind,
        dir: PathBuf::new(),
        location: String::new(),
        name,
        listing: Listing::Failed(String::new()),
        visible: Vec::new(),
        selected: None,
        show_hidden: false,
        recent: recent.clone(),
        chosen: None,
        cancelled: false,
        scroll_to_selected: false,
        shown_pass: ctx.cumulative_pass_nr(),
    };
    dialog.go(ctx, start, recent);
    if let Ok(mut s) = slot(ctx).lock() {
        *s = Some(dialog);
    }
}

/// Whether a dialog was drawn in the last pass or this one: the app's shortcuts are off then
/// (Esc closes the dialog, B or Space must not change the scene behind it).
pub fn is_open(ctx: &egui::Context) -> bool {
    let pass = ctx.cumulative_pass_nr();
    slot(ctx).lock().is_ok_and(|s| s.as_ref().is_some_and(|d| d.shown_pass + 1 >= pass))
}

/// Draws the dialog if it belongs to `owner`; returns the chosen path once (then it closes).
pub fn show(ctx: &egui::Context, owner: egui::Id) -> Option<PathBuf> {
    let slot = slot(ctx);
    let mut guard = slot.lock().ok()?;
    let dialog = guard.as_mut().filter(|d| d.owner == owner)?;
    dialog.shown_pass = ctx.cumulative_pass_nr();
    // Before the window's widgets: the focused text box would take the key.
    if ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, Key::Escape)) {
        *guard = None;
        return None;
    }
    dialog.poll(ctx);
    let mut open = true;
    let area = ctx.content_rect();
    let size = egui::vec2(640.0_f32.min(area.width() * 0.9), 420.0_f32.min(area.height() * 0.8));
    egui::Window::new(dialog.kind.title())
        .id(egui::Id::unique("shadelab file dialog window"))
        .open(&mut open)
        .collapsible(false)
        .resizable(true)
        .default_size(size)
        .max_size(area.size() * 0.95)
        .pivot(Align2::CENTER_CENTER)
        .default_pos(area.center())
        .show(ctx, |ui| dialog.ui(ui));
    dialog.keys(ctx);
    let chosen = dialog.chosen.take();
    if chosen.is_some() || !open || dialog.cancelled {
        *guard = None;
    }
    chosen
}

impl Dialog {
    /// Goes to `dir`: a worker lists it and checks the recent paths; the frame goes on.
    fn go(&mut self, ctx: &egui::Context, dir: PathBuf, recent: Vec<PathBuf>) {
        let dir = absolute(&dir);
        self.listing = match listing::spawn(ctx, dir.clone(), recent) {
            Ok(rx) => Listing::Loading(rx),
            Err(e) => Listing::Failed(e),
        };
        self.location = dir.display().to_string();
        self.dir = dir;
        (self.visible, self.selected) = (Vec::new(), None);
    }

    /// Takes the worker's answer when it has come; prunes the missing recent paths.
    fn poll(&mut self, ctx: &egui::Context) {
        let Listing::Loading(rx) = &self.listing else { return };
        match rx.try_recv() {
            Ok(Listed { entries, missing }) => {
                self.recent.retain(|p| !missing.contains(p));
                let kind = self.kind;
                with_recent(ctx, |r| r.prune(kind, &missing));
                self.listing = match entries {
                    Ok((entries, truncated)) => Listing::Ready { entries, truncated },
                    Err(e) => Listing::Failed(e),
                };
                self.refilter();
            }
            Err(mpsc::TryRecvError::Empty) => ctx.request_repaint_after(std::time::Duration::from_millis(100)),
            Err(mpsc::TryRecvError::Disconnected) => self.listing = Listing::Failed("the listing failed".into()),
        }
    }

    fn refilter(&mut self) {
        let Listing::Ready { entries, .. } = &self.listing else { return };
        let (kind, hidden) = (self.kind, self.show_hidden);
        let shown = |e: &Entry| {
            (hidden || !e.name.starts_with('.'))
                && (e.dir || (kind.mode() != Mode::Folder && (kind.mode() == Mode::Save || kind.accepts(&e.name))))
        };
        self.visible = (0..entries.len()).filter(|&i| shown(&entries[i])).collect();
        self.selected = None;
    }

    fn entry(&self, row: usize) -> Option<&Entry> {
        let Listing::Ready { entries, .. } = &self.listing else { return None };
        entries.get(*self.visible.get(row)?)
    }

    /// Enter or double-click on a row: into a folder, or choose the file.
    fn activate(&mut self, ctx: &egui::Context, row: usize) {
        let Some(entry) = self.entry(row).cloned() else { return };
        let path = self.dir.join(&entry.name);
        if entry.dir {
            let recent = self.recent.clone();
            self.go(ctx, path, recent);
        } else if self.kind.mode() == Mode::Save {
            self.name = entry.name;
        } else {
            self.chosen = Some(path);
        }
    }

    /// What the main button would choose now, if anything.
    fn target(&self) -> Option<PathBuf> {
        let selected = self.selected.and_then(|r| self.entry(r));
        match self.kind.mode() {
            Mode::Open => selected.filter(|e| !e.dir).map(|e| self.dir.join(&e.name)),
            Mode::Save => {
                let name = self.name.trim();
                (!name.is_empty() && !name.contains('/')).then(|| self.dir.join(name))
            }
            Mode::Folder => {
                Some(selected.filter(|e| e.dir).map_or_else(|| self.dir.clone(), |e| self.dir.join(&e.name)))
            }
        }
    }

    /// Panels inside the window, so the list takes what is left and the window keeps the
    /// size it is given (a list sized from the window's height would grow it every frame).
    fn ui(&mut self, ui: &mut Ui) {
        egui::Panel::top("shadelab dialog location").show(ui, |ui| self.location_ui(ui));
        egui::Panel::bottom("shadelab dialog buttons").show(ui, |ui| self.bottom_ui(ui));
        egui::Panel::left("shadelab dialog places").resizable(false).exact_size(170.0).show(ui, |ui| {
            self.places_ui(ui);
        });
        egui::CentralPanel::default().show(ui, |ui| self.list_ui(ui));
    }

    fn location_ui(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            let up = ui.add_enabled(self.dir.parent().is_some(), egui::Button::new("Up"));
            if up.on_hover_text("Parent folder (Alt+Up)").clicked() {
                self.go_up(ui.ctx());
            }
            if ui.button("Refresh").on_hover_text("List the folder again").clicked() {
                let (dir, recent) = (self.dir.clone(), self.recent.clone());
                self.go(ui.ctx(), dir, recent);
            }
            let edit = egui::TextEdit::singleline(&mut self.location).desired_width(f32::INFINITY);
            let edit = ui.add(edit).on_hover_text("Type a folder and press Enter");
            // The keyboard stays in the dialog while it is open (the app's shortcuts are off
            // while a widget has focus): clicking a row takes the focus from this box, it
            // comes back here.
            let enter = edit.lost_focus() && ui.input(|i| i.key_pressed(Key::Enter));
            if ui.memory(|m| m.focused().is_none()) || enter {
                edit.request_focus();
            }
            if enter && self.location.trim() != self.dir.display().to_string() {
                let (typed, recent) = (PathBuf::from(self.location.trim()), self.recent.clone());
                self.go(ui.ctx(), typed, recent);
            } else if enter {
                self.enter(ui.ctx());
            }
        });
    }

    fn go_up(&mut self, ctx: &egui::Context) {
        if let Some(up) = self.dir.parent().map(Path::to_owned) {
            let recent = self.recent.clone();
            self.go(ctx, up, recent);
        }
    }

    fn places_ui(&mut self, ui: &mut Ui) {
        let (mut go, mut pick) = (None, None);
        ui.label(RichText::new("Places").strong());
        // Windows has USERPROFILE where HOME is not set.
        if let Some(home) =
            std::env::var_os("HOME").or_else(|| std::env::var_os("USERPROFILE").filter(|_| cfg!(windows)))
            && ui.selectable_label(false, "Home").clicked()
        {
            go = Some(PathBuf::from(home));
        }
        if ui.selectable_label(false, "Working folder").on_hover_text("Where shadelab was started").clicked() {
            go = Some(PathBuf::from("."));
        }
        if ui.selectable_label(false, "/ (root)").clicked() {
            go = Some(PathBuf::from("/"));
        }
        ui.add_space(6.0);
        ui.label(RichText::new("Recent").strong());
        if self.recent.is_empty() {
            ui.label(RichText::new("nothing yet").weak());
        }
        for path in &self.recent {
            let name = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into());
            let text = egui::RichText::new(name);
            if ui
                .add(egui::Button::selectable(false, text).truncate())
                .on_hover_text(path.display().to_string())
                .clicked()
            {
                // A recent entry is chosen at once, except in "Save as", where it names the
                // folder and the file (a click must not write a file).
                pick = Some(path.clone());
            }
        }
        if let Some(path) = pick {
            if self.kind.mode() == Mode::Save {
                self.name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                go = Some(parent(&path));
            } else {
                self.chosen = Some(path);
            }
        }
        if let Some(dir) = go {
            let recent = self.recent.clone();
            self.go(ui.ctx(), dir, recent);
        }
    }

    fn list_ui(&mut self, ui: &mut Ui) {
        let ctx = ui.ctx().clone();
        let entries = match &self.listing {
            Listing::Loading(_) => {
                ui.horizontal(|ui| {
                    ui.spinner();
                    ui.label("listing the folder…");
                });
                return;
            }
            Listing::Failed(e) => {
                ui.colored_label(ui.visuals().error_fg_color, e);
                return;
            }
            Listing::Ready { entries, .. } => entries,
        };
        if self.visible.is_empty() {
            ui.label(RichText::new(format!("no folders or {} here", self.kind.filter_text())).weak());
        }
        let (mut select, mut activate) = (None, None);
        let row_height = ui.text_style_height(&egui::TextStyle::Button) + ui.spacing().item_spacing.y;
        egui::ScrollArea::vertical().auto_shrink([false, false]).show_rows(
            ui,
            row_height,
            self.visible.len(),
            |ui, rows| {
                for row in rows {
                    let e = &entries[self.visible[row]];
                    let text = if e.dir { format!("{}/", e.name) } else { e.name.clone() };
                    let r = ui.add(egui::Button::selectable(self.selected == Some(row), text).truncate());
                    if self.selected == Some(row) && self.scroll_to_selected {
                        r.scroll_to_me(None);
                    }
                    if r.clicked() {
                        select = Some(row);
                    }
                    if r.double_clicked() {
                        activate = Some(row);
                    }
                }
            },
        );
        self.scroll_to_selected = false;
        if let Some(row) = select {
            self.select(row);
        }
        if let Some(row) = activate {
            self.activate(&ctx, row);
        }
    }

    fn select(&mut self, row: usize) {
        self.selected = Some(row);
        if let Some(e) = self.entry(row).filter(|e| !e.dir && self.kind.mode() == Mode::Save) {
            self.name = e.name.clone();
        }
    }

    fn bottom_ui(&mut self, ui: &mut Ui) {
        if self.kind.mode() == Mode::Save {
            ui.horizontal(|ui| {
                let label = ui.label("File name");
                let edit =
                    ui.add(egui::TextEdit::singleline(&mut self.name).desired_width(260.0)).labelled_by(label.id);
                if edit.lost_focus() && ui.input(|i| i.key_pressed(Key::Enter)) {
                    self.chosen = self.target();
                }
                ui.label(RichText::new("an existing file is never overwritten (-2 is added)").weak());
            });
        }
        ui.horizontal(|ui| {
            let truncated = matches!(self.listing, Listing::Ready { truncated: true, .. });
            let note = if truncated { format!(" (first {MAX_ENTRIES} entries)") } else { String::new() };
            ui.label(RichText::new(format!("Showing {}{note}", self.kind.filter_text())).weak());
            if ui.checkbox(&mut self.show_hidden, "hidden").on_hover_text("Show names starting with a dot").changed() {
                self.refilter();
            }
        });
        ui.horizontal(|ui| {
            let target = self.target();
            let text = match self.kind.mode() {
                Mode::Open => "Open",
                Mode::Save => "Save",
                Mode::Folder => "Choose folder",
            };
            let tip = target.as_ref().map_or_else(|| "select a file first".to_owned(), |t| t.display().to_string());
            if ui.add_enabled(target.is_some(), egui::Button::new(text)).on_hover_text(tip).clicked() {
                self.chosen = target.clone();
            }
            if ui.button("Cancel").on_hover_text("Esc").clicked() {
                self.cancelled = true;
            }
            if let (Mode::Folder, Some(t)) = (self.kind.mode(), &target) {
                ui.add(egui::Label::new(RichText::new(t.display().to_string()).weak()).truncate());
            }
        });
    }

    /// Enter: the selected folder is opened, the selected file (or the save name) chosen.
    fn enter(&mut self, ctx: &egui::Context) {
        match (self.selected, self.kind.mode()) {
            (Some(row), _) if self.entry(row).is_some_and(|e| e.dir) => self.activate(ctx, row),
            (Some(row), Mode::Open) => self.activate(ctx, row),
            (_, Mode::Save | Mode::Folder) => self.chosen = self.target(),
            (None, Mode::Open) => {}
        }
    }

    /// ↑/↓ move the selection (Enter in the location box opens it, see `location_ui`);
    /// Alt+↑ goes to the parent folder.
    fn keys(&mut self, ctx: &egui::Context) {
        let (down, up, alt) =
            ctx.input(|i| (i.key_pressed(Key::ArrowDown), i.key_pressed(Key::ArrowUp), i.modifiers.alt));
        if alt && up {
            self.go_up(ctx);
            return;
        }
        let n = self.visible.len();
        if n > 0 && (down || up) {
            let row = match (self.selected, down) {
                (None, true) => 0,
                (None, false) => n - 1,
                (Some(r), true) => (r + 1).min(n - 1),
                (Some(r), false) => r.saturating_sub(1),
            };
            self.select(row);
            self.scroll_to_selected = true;
        }
    }
}
