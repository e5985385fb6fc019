//! The app's side of live shader editing: watching the folder and swapping the shaders in.

use super::ShadelabApp;
use super::paint::CompositePipelines;
use super::shader_edit::editor::{Action, Editor, error_range, highlight};
use super::shader_edit::{LoadJob, Loaded, LoadedShaders, ShaderProblem, changed_parts, load};
use crate::files::Kind;
use crate::gpu::builtin_text;
use crate::gpu::{LECTURE_FILE, NewShaders, SHADER_FILES, ShaderSet};
use egui::text::CCursor;
use egui::{Color32, FontId};
use notify_debouncer_full::notify::RecursiveMode;
use notify_debouncer_full::{DebounceEventResult, DebouncedEvent, new_debouncer};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

impl ShadelabApp {
    /// Compiles the shaders from `dir` and watches it.
    pub fn set_shader_dir(&mut self, dir: PathBuf) {
        let (tx, rx) = mpsc::channel();
        let waker = self.shader.waker.clone();
        // Each change wakes the UI (an idle window paints nothing, so it would not look).
        let handler = move |result: DebounceEventResult| {
            let _ = tx.send(result);
            if let Some(ctx) = waker.lock().ok().and_then(|c| c.clone()) {
                ctx.request_repaint();
            }
        };
        // An editor's save (write a temporary file, rename it over) is one event: it needs no
        // wait, and 15 ms (checked every 5) still lands a write in place as one change. A file
        // caught empty part-way through a save is not loaded (`reload_shaders`).
        match new_debouncer(Duration::from_millis(15), Some(Duration::from_millis(5)), handler) {
            Ok(mut watcher) => match watcher.watch(&dir, RecursiveMode::NonRecursive) {
                Ok(()) => {
                    self.shader.watcher = Some(watcher);
                    self.shader.changes = Some(rx);
                }
                Err(e) => self.error(format!("{} is not watched: {e}", dir.display())),
            },
            Err(e) => self.error(format!("the shader folder cannot be watched: {e}")),
        }
        self.shader.dir_field = dir.display().to_string();
        self.shader.dir = Some(dir);
        self.reload_shaders();
    }

    /// Back to the built-in shaders: the folder is no longer watched.
    pub fn revert_shaders(&mut self) {
        self.shader.watcher = None;
        self.shader.changes = None;
        self.shader.dir = None;
        self.reload_shaders();
    }

    /// Reads the shader files and compiles them unless they are unchanged or one is empty
    /// (an editor part-way through a save).
    pub fn reload_shaders(&mut self) {
        let set = match &self.shader.dir {
            Some(dir) => match ShaderSet::from_dir(dir) {
                Ok(set) => set,
                Err(e) => {
                    self.shader.error = Some(ShaderProblem { text: e.to_string(), at: None });
                    return;
                }
            },
            None => ShaderSet::builtin(),
        };
        let files = [&set.lecture, &set.render, &set.composite];
        // A half-written file keeps the change's time for the save that completes it.
        if files.iter().any(|f| f.path.is_some() && f.text.trim().is_empty()) {
            return;
        }
        let changed_at = self.shader.changed_at.take();
        if self.shader.requested.as_ref() == Some(&set) {
            return;
        }
        // After the empty-file check: a save in progress does not blank the editor.
        if let Some(editor) = self.shader.editor.as_mut() {
            editor.follow(&set);
        }
        let Some(device) = self.viewport.paint.render_state().map(|rs| rs.device.clone()) else { return };
        // Only the parts that differ from what draws now: an edit of composite.wgsl leaves the
        // scene's pipelines alone, one of render.wgsl the composite's; lecture.wgsl is in both.
        let (render, composite) = changed_parts(&self.shader.installed, &set);
        let Some((render, composite)) = self.viewport.paint.with(|res| res.shader_builders(&device, render, composite))
        else {
            return;
        };
        self.shader.requested = Some(set.clone());
        // A newer load: the running one's later pipelines are not worth the CPU.
        self.shader.cancel.store(true, Ordering::Relaxed);
        self.shader.cancel = Arc::new(AtomicBool::new(false));
        let job = LoadJob { set, render, composite, changed_at, cancel: self.shader.cancel.clone() };
        let (tx, rx) = mpsc::channel();
        let waker = self.shader.waker.clone();
        let spawned = std::thread::Builder::new().name("shadelab shader load".into()).spawn(move || {
            // Each message wakes the UI: a finished load is shown without a polling frame.
            load(job, |message| {
                let _ = tx.send(message);
                if let Some(ctx) = waker.lock().ok().and_then(|c| c.clone()) {
                    ctx.request_repaint();
                }
            });
        });
        match spawned {
            Ok(_) => self.shader.compiling = Some(rx),
            Err(e) => self.shader.error = Some(ShaderProblem { text: e.to_string(), at: None }),
        }
    }

    /// Each frame: a change in the folder starts a load; a finished load is swapped in.
    pub(super) fn poll_shaders(&mut self, ctx: &egui::Context) {
        if let Ok(mut waker) = self.shader.waker.lock()
            && waker.is_none()
        {
            *waker = Some(ctx.clone());
        }
        // The earliest event of a shader file: when the watcher saw the save (its rename).
        let changed = self.shader.changes.as_ref().and_then(|rx| {
            let ours = |e: &&DebouncedEvent| {
                e.paths.iter().any(|p| p.file_name().is_some_and(|n| SHADER_FILES.iter().any(|f| n == *f)))
            };
            // Every pending event is drained, not only up to the first match.
            let results: Vec<DebounceEventResult> = rx.try_iter().collect();
            results.iter().flat_map(|r| r.iter().flatten()).filter(ours).map(|e| e.time).min()
        });
        if let Some(at) = changed {
            self.shader.changed_at = Some(self.shader.changed_at.map_or(at, |t| t.min(at)));
            self.reload_shaders();
        }
        let mut messages = Vec::new();
        if let Some(rx) = &self.shader.compiling {
            loop {
                match rx.try_recv() {
                    Ok(message) => messages.push(message),
                    Err(mpsc::TryRecvError::Empty) => break,
                    Err(mpsc::TryRecvError::Disconnected) => {
                        self.shader.compiling = None;
                        break;
                    }
                }
            }
        }
        for message in messages {
            match message {
                Loaded::Shaders(loaded) => {
                    let LoadedShaders { set, result, changed_at } = *loaded;
                    self.shader.loads += 1;
                    match result {
                        Ok((render, composite)) => self.swap_in(set, render, composite, changed_at),
                        Err(problem) => self.shader.error = Some(problem),
                    }
                }
                Loaded::More(Ok(more)) => {
                    self.viewport.paint.with(|res| res.add_pipelines(more));
                }
                Loaded::More(Err(problem)) => self.shader.error = Some(problem),
            }
            ctx.request_repaint();
        }
        let no_waker = self.shader.waker.lock().map_or(true, |w| w.is_none());
        if self.shader.busy() && no_waker {
            // The loading thread wakes the UI once it has a context to wake.
            ctx.request_repaint_after(Duration::from_millis(30));
        }
    }

    fn swap_in(
        &mut self,
        set: ShaderSet,
        render: Option<NewShaders>,
        composite: Option<CompositePipelines>,
        changed_at: Option<Instant>,
    ) {
        if self.viewport.paint.with(|res| res.install_shaders(render, composite, changed_at)).is_some() {
            self.shader.installed = set;
            self.shader.error = None;
        }
    }

    /// The banner at the viewport's top edge while an edit fails.
    pub(super) fn shader_banner(&mut self, ctx: &egui::Context) {
        let (Some(problem), Some([x, y, w, _])) = (self.shader.error.clone(), self.viewport.viewport_px) else {
            return;
        };
        let ppp = ctx.pixels_per_point();
        let (x, y, w) = (x as f32 / ppp, y as f32 / ppp, w as f32 / ppp);
        let mut revert = false;
        egui::Area::new(egui::Id::unique("shader banner")).fixed_pos(egui::pos2(x, y)).show(ctx, |ui| {
            egui::Frame::NONE.fill(egui::Color32::from_rgb(120, 20, 20)).inner_margin(6.0).show(ui, |ui| {
                ui.set_width((w - 12.0).max(0.0));
                ui.horizontal_wrapped(|ui| {
                    let text = format!("showing the last good shader — error at {}", problem.text);
                    ui.label(egui::RichText::new(text).color(egui::Color32::WHITE));
                    revert = ui.button("revert to built-in").clicked();
                });
            });
        });
        if revert {
            self.revert_shaders();
        }
    }

    /// "Edit shaders…": copies the built-in files into the folder in the path field, makes it
    /// the shader folder and opens `lecture.wgsl` in the editor.
    pub fn edit_shaders_in(&mut self, dir: PathBuf) {
        // An empty field would mean the working folder: the copies would land wherever the
        // app was started.
        if dir.as_os_str().is_empty() {
            self.error("no shader folder: type or pick a folder for the shader copies");
            return;
        }
        if let Err(e) = std::fs::create_dir_all(&dir) {
            self.error(format!("cannot create {}: {e}", dir.display()));
            return;
        }
        let kept = match crate::gpu::copy_builtin_to(&dir) {
            Ok(kept) => kept,
            Err(e) => {
                self.error(e.to_string());
                return;
            }
        };
        self.set_shader_dir(dir.clone());
        self.open_in_editor(LECTURE_FILE);
        self.shader.show = true;
        if kept > 0 {
            self.info(format!("{kept} shader files already in {} were kept as they are", dir.display()));
        }
    }
}

impl ShadelabApp {
    /// Opens `file` of the shader folder (or its built-in text) in the editor.
    pub fn open_in_editor(&mut self, file: &'static str) {
        let text = match self.shader.dir.as_ref().map(|d| d.join(file)) {
            Some(path) if path.exists() => match crate::files::read_text(&path, Kind::Shader) {
                Ok(text) => text,
                Err(e) => {
                    self.error(e.to_string());
                    return;
                }
            },
            _ => builtin_text(file).to_owned(),
        };
        self.shader.editor = Some(Editor { file, disk: text.clone(), text });
    }

    /// Saves the editor's file atomically into the shader folder (the watcher reloads it).
    pub fn save_editor(&mut self) {
        let (Some(dir), Some(editor)) = (self.shader.dir.clone(), self.shader.editor.as_ref()) else {
            self.error("no shader folder: use \"Edit shaders…\" first");
            return;
        };
        let path = dir.join(editor.file);
        let text = editor.text.clone();
        match crate::files::write_bytes(&path, text.as_bytes()) {
            Ok(()) => {
                if let Some(e) = self.shader.editor.as_mut() {
                    e.disk = text;
                }
                self.info(format!("saved {}", path.display()));
            }
            Err(e) => self.error(e.to_string()),
        }
    }

    /// The "Shaders" window: the folder, "Edit shaders…", "revert to built-in", the editor.
    pub(in crate::app) fn shader_window(&mut self, ctx: &egui::Context) {
        let mut open = self.shader.show;
        let mut action = None;
        egui::Window::new("Shaders").open(&mut open).default_size([640.0, 520.0]).show(ctx, |ui| {
            ui.horizontal(|ui| {
                ui.label("Folder");
                let kind = crate::app::file_field::PathKind::ShaderFolder;
                crate::app::file_field::path_field_ui(ui, "shader folder", &mut self.shader.dir_field, kind);
                if ui.button("Edit shaders…").clicked() {
                    action = Some(Action::EditIn);
                }
                if ui.button("revert to built-in").clicked() {
                    action = Some(Action::Revert);
                }
            });
            ui.horizontal(|ui| {
                for name in SHADER_FILES {
                    let selected = self.shader.editor.as_ref().is_some_and(|e| e.file == name);
                    if ui.selectable_label(selected, name).clicked() {
                        action = Some(Action::Open(name));
                    }
                }
            });
            if self.editor_ui(ui) {
                action = Some(Action::Save);
            }
        });
        self.shader.show = open;
        match action {
            Some(Action::EditIn) => self.edit_shaders_in(self.shader.dir_field.trim().into()),
            Some(Action::Revert) => self.revert_shaders(),
            Some(Action::Open(name)) => self.open_in_editor(name),
            Some(Action::Save) => self.save_editor(),
            None => {}
        }
    }

    /// The code editor; true when Ctrl+S was pressed while it had focus.
    fn editor_ui(&mut self, ui: &mut egui::Ui) -> bool {
        let error = self.shader.error.as_ref().and_then(|p| p.at.clone());
        let Some(editor) = self.shader.editor.as_mut() else { return false };
        let error = error.filter(|e| e.file == editor.file);
        let font = FontId::monospace(13.0);
        // No wrapping: one row per line, so the line numbers stay beside their lines.
        let mut layouter = |ui: &egui::Ui, buf: &dyn egui::TextBuffer, _wrap: f32| {
            let job = highlight(buf.as_str(), error.as_ref(), &font);
            ui.fonts_mut(|f| f.layout_job(job))
        };
        let lines = editor.text.lines().count().max(1);
        let numbers: String = (1..=lines).map(|n| format!("{n:>4}\n")).collect();
        let mut save = false;
        let title = ui.label(format!("Editing {} (Ctrl+S saves)", editor.file));
        egui::ScrollArea::both().auto_shrink([false; 2]).show(ui, |ui| {
            ui.horizontal_top(|ui| {
                ui.label(egui::RichText::new(numbers).font(font.clone()).color(Color32::GRAY));
                let output = egui::TextEdit::multiline(&mut editor.text)
                    .code_editor()
                    .desired_width(f32::INFINITY)
                    .layouter(&mut layouter)
                    .show(ui);
                let response = &output.response.response.clone().labelled_by(title.id);
                save = response.has_focus() && ui.input_mut(|i| i.consume_key(egui::Modifiers::COMMAND, egui::Key::S));
                if let Some(e) = &error
                    && let Some(range) = error_range(&editor.text, e)
                {
                    let at = |byte: usize| {
                        let cursor = CCursor::new(editor.text[..byte].chars().count());
                        output.galley.pos_from_cursor(cursor).translate(output.galley_pos.to_vec2())
                    };
                    let rect = at(range.start).union(at(range.end)).expand(2.0);
                    // Drawn here rather than as the text edit's tooltip, which egui hides while
                    // the editor has focus (as it has while the user types).
                    if ui.input(|i| i.pointer.hover_pos()).is_some_and(|p| rect.contains(p)) {
                        egui::Area::new(egui::Id::unique("shader error message"))
                            .order(egui::Order::Tooltip)
                            .fixed_pos(rect.left_bottom())
                            .show(ui.ctx(), |ui| {
                                egui::Frame::popup(ui.style()).show(ui, |ui| ui.label(&e.message));
                            });
                    }
                }
            });
        });
        save
    }
}
