//! Loading good and bad files every way a user can, and exports.

use super::*;

/// What a dropped file must do: `.ron` is params, a PNG with params is params, any other PNG
/// or JPEG is a texture, anything else is refused.
pub(super) fn dropped_expectation(path: &Path, as_params: &Expect, as_texture: &Expect) -> Expect {
    let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
    match ext.as_str() {
        "ron" => as_params.clone(),
        "png" if matches!(as_params, Expect::Params(_)) => as_params.clone(),
        "png" | "jpg" => as_texture.clone(),
        _ => Expect::Refused,
    }
}

impl Soak {
    /// A good or bad file, loaded one of the ways a user can; the app reports and keeps going.
    pub(super) fn load(&mut self) {
        let (path, as_params, as_texture) = self.rng.pick(&self.fx.files).clone();
        let via = *self.rng.pick(&VIAS);
        let before = self.app().params.clone();
        let expect = match via {
            Via::ParamsMethod | Via::ParamsField => as_params,
            Via::TextureMethod | Via::TextureField => as_texture,
            Via::OpenDropped | Via::DropOnWindow => dropped_expectation(&path, &as_params, &as_texture),
        };
        // The Load buttons only exist while the panels are shown.
        let shown = |h: &App, label: &str| h.query_all_by_role_and_label(Role::Button, label).next().is_some();
        self.h.state_mut().window.status = None;
        let app = self.h.state_mut();
        match via {
            Via::ParamsMethod => app.load_params_file(&path),
            Via::TextureMethod => app.load_texture_file(&path),
            Via::OpenDropped => app.open_dropped(&path),
            Via::ParamsField => app.files.file_field = path.display().to_string(),
            Via::TextureField => app.files.texture_field = path.display().to_string(),
            Via::DropOnWindow => self.h.input_mut().dropped_files.push(Arc::new(Dropped(path.clone()))),
        }
        let button = match via {
            Via::ParamsField => Some("Load"),
            Via::TextureField => Some("Load texture"),
            _ => None,
        };
        if let Some(label) = button {
            if !shown(&self.h, label) {
                return;
            }
            self.h.get_by_role_and_label(Role::Button, label).click_accesskit();
        }
        self.settle();
        self.check_load(&path, &before, &expect, via);
    }

    pub(super) fn check_load(&self, path: &Path, before: &Params, expect: &Expect, via: Via) {
        let at = format!("{} via {via:?}; {}", path.display(), self.at());
        let app = self.app();
        let status = app.window.status.clone();
        match expect {
            Expect::Params(p) => {
                assert_eq!(&app.params, p.as_ref(), "{at}");
                assert!(status.is_some_and(|s| !s.error), "{at}");
            }
            Expect::Texture => {
                assert_eq!(app.params.texture.source, Some(TextureSource::File(path.to_owned())), "{at}");
                assert!(status.is_some_and(|s| !s.error), "{at}");
            }
            Expect::Refused => {
                assert_eq!(&app.params, before, "a refused file changed the settings: {at}");
                assert!(status.as_ref().is_some_and(|s| s.error), "no error shown: {status:?}; {at}");
            }
        }
    }

    pub(super) fn export_count(&self) -> usize {
        std::fs::read_dir(&self.fx.export_ok).map(|d| d.count()).unwrap_or(0)
    }

    /// After an export: a new PNG with the params in the good folder, or an error and no file.
    pub(super) fn check_export(&mut self, files_before: usize, returned: Option<Option<PathBuf>>) {
        let at = self.at();
        let app = self.app();
        let good = Path::new(&app.export.settings.folder) == self.fx.export_ok;
        let status = app.window.status.clone().expect("a status after an export");
        let files = self.export_count();
        // A comparison has a smallest size (each part at least 1×1): below it the export is
        // refused with its message and writes nothing.
        let too_small = status.error && status.text.contains("too small");
        if good && too_small {
            assert!(app.view_count() > 1, "a single view refused its size: {status:?}; {at}");
            assert_eq!(files, files_before, "{at}");
        } else if good {
            assert!(!status.error, "export to a good folder failed: {status:?}; {at}");
            // "Each view on its own" writes one PNG per view.
            let each = app.export.settings.views == shadelab::app::ExportViews::EachView && app.view_count() > 1;
            let written = if each { app.view_count() } else { 1 };
            assert_eq!(files, files_before + written, "not {written} new files in the export folder; {at}");
            if let Some(path) = returned.flatten() {
                let embedded = shadelab::export::read_png_params(&path).unwrap();
                // A comparison's PNG (or its first file, "each view") carries view A, which is
                // not the edited view when B, C or D is selected.
                assert_eq!(embedded, app.view(0), "the PNG's params differ; status {status:?}; {at}");
            }
            self.exports += 1;
        } else {
            assert!(status.error, "export to a bad folder reported no error: {status:?}; {at}");
            assert_eq!(files, files_before, "{at}");
            assert!(returned.is_none_or(|r| r.is_none()), "{at}");
        }
    }

    /// An export of the viewport (method, Ctrl+S or the Export window's button) or of the
    /// window, to a good or a bad folder, at a small, the viewport's or full-HD size.
    pub(super) fn export(&mut self) {
        let folder = match self.rng.below(3) {
            0 => self.rng.pick(&self.fx.export_bad).clone(),
            _ => self.fx.export_ok.clone(),
        };
        let size = match self.rng.below(10) {
            0 => ExportSize::FullHd,
            1 | 2 => ExportSize::Viewport,
            _ => ExportSize::Custom,
        };
        let custom = [1 + self.rng.below(400) as u32, 1 + self.rng.below(300) as u32];
        let how = self.rng.below(4);
        let app = self.h.state_mut();
        app.export.settings.folder = folder.display().to_string();
        app.export.settings.size = size;
        app.export.settings.custom = custom;
        app.window.status = None;
        let files = self.export_count();
        match how {
            0 => {
                let returned = self.h.state_mut().export_viewport();
                self.settle();
                self.check_export(files, Some(returned));
            }
            1 => {
                self.h.state_mut().export.show = true;
                self.settle();
                let Some(b) = self.h.query_all_by_label_contains("Export viewport (").next() else { return };
                b.click_accesskit();
                self.settle();
                self.check_export(files, None);
            }
            2 => {
                self.h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
                self.settle();
                if !self.focused() && self.app().window.status.is_some() {
                    self.check_export(files, None);
                }
            }
            _ => self.export_window(),
        }
        self.keep_fields_in_the_temp_folder();
    }

    /// The window's screenshot: kittest paints the frame and hands it to the app.
    pub(super) fn export_window(&mut self) {
        if self.size.x < 1.0 || self.size.y < 1.0 {
            return;
        }
        self.h.state_mut().export.show = true;
        self.settle();
        let Some(b) = self.h.query_all_by_role_and_label(Role::Button, "Export window").next() else { return };
        b.click_accesskit();
        self.settle();
        // The screenshot arrives in a later frame.
        self.settle();
    }
}
