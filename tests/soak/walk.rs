//! The soak's state and its random walk: construction, steps and their picks.

use super::*;

impl Soak {
    pub(super) fn new(seed: u64) -> Self {
        let errors: Arc<Mutex<Vec<String>>> = Arc::default();
        let slot: Arc<Mutex<Option<egui_wgpu::RenderState>>> = Arc::default();
        let (sink, state) = (errors.clone(), slot.clone());
        let size = egui::vec2(1280.0, 800.0);
        // The file dialog lists real folders (Home, /): a file name may hold a character no
        // font has, which the app draws as a box; kittest's default would panic.
        let h = Harness::builder().with_size(size).allow_missing_glyphs().wgpu().build_eframe(move |cc| {
            let rs = cc.wgpu_render_state.clone().expect("kittest's wgpu render state");
            // Installed before the app creates its GPU resources, so nothing escapes it.
            rs.device.on_uncaptured_error(Arc::new(move |e| sink.lock().unwrap().push(e.to_string())));
            *state.lock().unwrap() = Some(rs);
            ShadelabApp::with_params(cc, Params::default())
        });
        let render_state = slot.lock().unwrap().take().expect("render state");
        let mut checker = Renderer::new(&render_state.device, &render_state.queue).unwrap();
        // The general shader computes every term the params enable, from the uniforms: two
        // pipelines for the whole run instead of a compile for nearly every check.
        checker.mode = PipelineMode::General;
        let fx = Fixtures::new();
        let mut soak = Self {
            h,
            render_state,
            errors,
            checker,
            fx,
            rng: Rng(shadelab::stability::Rng(seed)),
            seed,
            step: 0,
            size,
            points: size,
            counts: WEIGHTS.iter().map(|(s, _)| (*s, 0)).collect(),
            exports: 0,
        };
        soak.keep_fields_in_the_temp_folder();
        soak
    }

    /// Where a failure happened and how to replay it.
    pub(super) fn at(&self) -> String {
        format!(
            "seed {:#x}, step {} (replay: SHADELAB_SOAK_SEED={:#x} SHADELAB_SOAK_STEPS={} cargo test --test soak)",
            self.seed,
            self.step,
            self.seed,
            self.step + 1
        )
    }

    /// Runs frames until egui asks for none, at most kittest's step limit: while a shader
    /// compiles (collected when the viewport paints) the app asks for a frame every 100 ms,
    /// which kittest's clock makes due at once.
    pub(super) fn settle(&mut self) {
        let _ = self.h.run_ok();
    }

    pub(super) fn app(&self) -> &ShadelabApp {
        self.h.state()
    }

    /// The save, load and export fields point into the temporary folder, so nothing a random
    /// click does can write elsewhere.
    pub(super) fn keep_fields_in_the_temp_folder(&mut self) {
        let saved = self.fx.dir.path().join("saved").display().to_string();
        let exports = self.fx.export_ok.display().to_string();
        let app = self.h.state_mut();
        app.files.save_field = saved;
        app.export.settings.folder = exports;
    }

    /// Gives the harness the window's physical size at the current zoom; true if it changed.
    pub(super) fn fit_zoom(&mut self) -> bool {
        let points = self.size / self.h.ctx.zoom_factor();
        if points == self.points {
            return false;
        }
        self.points = points;
        self.h.set_size(points);
        true
    }

    pub(super) fn pick_step(&mut self) -> Step {
        let total: u32 = WEIGHTS.iter().map(|(_, w)| w).sum();
        let mut r = self.rng.below(total as usize) as u32;
        for (step, w) in WEIGHTS {
            if r < w {
                return step;
            }
            r -= w;
        }
        Step::Slider
    }

    pub(super) fn run_step(&mut self, step: Step) {
        match step {
            Step::Slider => self.slider(),
            Step::Toggle => self.click_random(Role::CheckBox),
            Step::Button => self.click_random(Role::Button),
            Step::Preset => self.preset(),
            Step::Key => self.key(),
            Step::Orbit => self.drag(egui::PointerButton::Primary),
            Step::Pan => self.drag(egui::PointerButton::Secondary),
            Step::Wheel => self.wheel(),
            Step::Resize => self.resize(),
            Step::Load => self.load(),
            Step::Export => self.export(),
        }
        if self.fit_zoom() {
            self.settle();
        }
        if let Some(c) = self.counts.iter_mut().find(|(s, _)| *s == step) {
            c.1 += 1;
        }
        let at = self.at();
        let app = self.app();
        assert!(app.params.validate().is_ok(), "{step:?} left invalid params: {:?}; {at}", app.params.validate());
        let errors = std::mem::take(&mut *self.errors.lock().unwrap());
        assert!(errors.is_empty(), "wgpu reported errors after {step:?}: {errors:#?}; {at}");
    }

    /// A random slider to a random value: anywhere in its range, either end, or far beyond.
    pub(super) fn slider(&mut self) {
        let count = self.h.query_all_by_role(Role::Slider).count();
        if count == 0 {
            return;
        }
        let i = self.rng.below(count);
        let (r, u) = (self.rng.below(10), self.rng.unit());
        {
            let node = self.h.query_all_by_role(Role::Slider).nth(i).expect("slider");
            let ak = node.accesskit_node();
            let (lo, hi) = (ak.min_numeric_value().unwrap_or(0.0), ak.max_numeric_value().unwrap_or(1.0));
            let value = match r {
                0 => lo,
                1 => hi,
                2 => hi + (hi - lo) * 1e6,
                3 => lo - (hi - lo) * 1e6,
                _ => lo + (hi - lo) * u,
            };
            node.set_value_accesskit(value);
        }
        self.settle();
    }

    /// A random widget of this role, clicked.
    pub(super) fn click_random(&mut self, role: Role) {
        let count = self.h.query_all_by_role(role).count();
        if count == 0 {
            return;
        }
        let i = self.rng.below(count);
        let node = self.h.query_all_by_role(role).nth(i).expect("widget");
        // kittest cannot paint the screenshot of a window with no width or height.
        let empty = self.size.x < 1.0 || self.size.y < 1.0;
        if empty && node.accesskit_node().label().is_some_and(|l| l == "Export window") {
            return;
        }
        node.click_accesskit();
        self.settle();
        // A click may have changed the folder field; keep the export in the temp folder.
        self.keep_fields_in_the_temp_folder();
    }

    /// A preset by its button, the top bar's menu, or the app's method.
    pub(super) fn preset(&mut self) {
        let names: Vec<&str> = presets::names().collect();
        let name = *self.rng.pick(&names);
        let by_button = self.rng.below(2) == 0;
        let button = by_button.then(|| self.h.query_all_by_role_and_label(Role::Button, name).next()).flatten();
        match button {
            Some(b) => b.click_accesskit(),
            None => self.h.state_mut().apply_preset(name),
        }
        self.settle();
        let at = self.at();
        assert_eq!(self.app().params, presets::load(name).unwrap(), "preset {name}; {at}");
    }
}
