//! Soak test of the window: the real app in egui_kittest on the software GPU, driven by
//! `SHADELAB_SOAK_STEPS` random steps (default 2,000) from a fixed seed (`SHADELAB_SOAK_SEED`):
//! every section's sliders and toggles, buttons, presets, every key, camera drags and the
//! wheel, resizes down to 0×0, good and bad params and texture files (a folder, a missing file,
//! a FIFO, a truncated PNG, a file over the size cap), exports to good and bad folders. Any
//! wgpu validation error fails it; every 25th step the current params go through the float
//! debug target (no NaN or ∞); after the first 20 % of the steps resident memory must grow by
//! less than 5 %. The checks first prove themselves on planted bugs (see `planted_bugs_are_caught`).
//!
//! One test in its own binary, so the process's memory is this test's alone.
#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a panic is the failure report.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use shadelab::app::{ExportSize, ShadelabApp};
use shadelab::gpu::{DebugOutput, PipelineMode, Renderer};
use shadelab::scene::{AttenuationMode, TextureSource};
use shadelab::{Params, presets};

const DEFAULT_SEED: u64 = 0x5EED_0007;
/// 4000 steps: the window's bounded caches and the allocator's high-water marks (targets of
/// many sizes, up to four views, exports) settle only after about 1200 steps (measured: at
/// 2000 steps with a 400-step warm-up the curve rose 7-9 % in plateaus, flat after ~1200);
/// 2800 steps after the warm-up keep a planted leak as visible as 1600 did at 480 MB.
const DEFAULT_STEPS: usize = 4000;
/// Every this many steps the current params are rendered into the float target.
const FLOAT_EVERY: usize = 25;
/// Every this many steps the harness paints a frame (the viewport's GPU path runs only then).
const RENDER_EVERY: usize = 8;
/// Memory samples over the run.
const RSS_SAMPLES: usize = 40;
/// Memory is measured from the end of this share of the steps.
const WARM_UP: f64 = 0.3;
/// Allowed growth of resident memory after the warm-up.
const RSS_GROWTH_LIMIT: f64 = 0.05;
/// The float target: small, since it is the shader's values that count, not the resolution.
const FLOAT_SIZE: [u32; 2] = [48, 32];
/// Window sizes a resize picks from besides random ones (0×0: a minimised window).
const SIZES: [[f32; 2]; 6] = [[0.0, 0.0], [1.0, 1.0], [0.0, 600.0], [320.0, 200.0], [1280.0, 800.0], [1600.0, 1000.0]];

/// Steps are picked with the stability harness's SplitMix64 (same seed, same steps).
struct Rng(shadelab::stability::Rng);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0.next_u64()
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn unit(&mut self) -> f64 {
        self.0.f()
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name).ok().and_then(|v| v.trim().parse().ok()).unwrap_or(default)
}

/// Resident memory of this process in bytes (`/proc/self/statm`, second field, 4 KiB pages).
fn rss_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm.split_whitespace().nth(1).and_then(|p| p.parse().ok()).expect("statm resident field");
    pages * 4096
}

/// `Err` when a sample after the warm-up exceeds the highest sample of the warm-up by the
/// limit or more. The warm-up's peak, not its last sample, is the baseline: resident memory
/// dips whenever the allocator returns a large freed block, and a dip is not the level.
fn check_growth(curve: &[(usize, u64)], warm_up_step: usize) -> Result<(), String> {
    let peak =
        |after: bool| curve.iter().filter(|(s, _)| (*s > warm_up_step) == after).max_by_key(|(_, rss)| *rss).copied();
    let (Some((at, base)), Some((peak_step, peak))) = (peak(false), peak(true)) else {
        return Err("no memory samples on both sides of the warm-up".into());
    };
    let growth = peak as f64 / base as f64 - 1.0;
    if growth >= RSS_GROWTH_LIMIT {
        return Err(format!(
            "resident memory grew {:.1} % after the warm-up: {:.1} MB at step {at}, {:.1} MB at step {peak_step} \
             (limit {:.0} %)",
            growth * 100.0,
            base as f64 / 1e6,
            peak as f64 / 1e6,
            RSS_GROWTH_LIMIT * 100.0
        ));
    }
    Ok(())
}

/// Renders `params` into the float target, the linear colour and the terms' raw inputs, and
/// names the first value that is NaN or ∞.
fn check_finite(renderer: &mut Renderer, params: &Params) -> Result<(), String> {
    let [w, h] = FLOAT_SIZE;
    for output in [DebugOutput::Linear, DebugOutput::Terms] {
        let pixels = renderer.render_float(params, w, h, output).map_err(|e| format!("{output:?} render: {e}"))?;
        if let Some((i, px)) = pixels.iter().enumerate().find(|(_, px)| px.iter().any(|c| !c.is_finite())) {
            return Err(format!("{output:?}: pixel ({}, {}) is {px:?}", i as u32 % w, i as u32 / w));
        }
    }
    Ok(())
}

/// A file dropped on the window (egui's handle for a path; the app reads it itself).
#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        Err("the app reads dropped files by path".into())
    }
}

/// What loading a file must do.
#[derive(Debug, Clone, PartialEq)]
enum Expect {
    /// These params (a params file or an exported PNG).
    Params(Box<Params>),
    /// This file as the texture.
    Texture,
    /// An error in the status line and the settings kept.
    Refused,
}

/// The files the soak loads, all in one temporary folder.
struct Fixtures {
    dir: tempfile::TempDir,
    /// (path, what loading it as params must do, what loading it as a texture must do).
    files: Vec<(PathBuf, Expect, Expect)>,
    export_ok: PathBuf,
    export_bad: Vec<PathBuf>,
}

impl Fixtures {
    fn new() -> Self {
        let dir = tempfile::tempdir().expect("temporary folder");
        let p = |name: &str| dir.path().join(name);
        let cel5 = presets::load("cel-5").unwrap();
        let rim = presets::load("rim").unwrap();
        std::fs::write(p("cel.ron"), presets::source("cel-5").unwrap()).unwrap();
        std::fs::write(p("bands-0.ron"), "(cel: (bands: 0))").unwrap();
        std::fs::write(p("garbage.ron"), [0xff, 0xfe, b'(', 0]).unwrap();
        let img = image::RgbaImage::from_fn(16, 16, |x, y| image::Rgba([(x * 16) as u8, (y * 16) as u8, 90, 255]));
        shadelab::export::write_png(&p("slide.png"), &img, Some(&rim)).unwrap();
        img.save(p("tex.png")).unwrap();
        image::DynamicImage::ImageRgba8(img.clone()).to_rgb8().save(p("tex.jpg")).unwrap();
        let png = std::fs::read(p("tex.png")).unwrap();
        std::fs::write(p("truncated.png"), &png[..png.len() / 2]).unwrap();
        std::fs::write(p("empty.png"), b"").unwrap();
        // Over the texture cap without using the disk: a sparse file.
        std::fs::File::create(p("huge.png")).unwrap().set_len(shadelab::files::TEXTURE_LIMIT + 1).unwrap();
        std::fs::File::create(p("huge.ron")).unwrap().set_len(shadelab::files::PARAMS_LIMIT + 1).unwrap();
        std::fs::create_dir(p("folder.png")).unwrap();
        let ok = std::process::Command::new("mkfifo").args([p("fifo.ron"), p("fifo.png")]).status().expect("mkfifo");
        assert!(ok.success(), "mkfifo failed");
        std::fs::create_dir(p("exports")).unwrap();
        use Expect::{Params as P, Refused as R, Texture as T};
        let files = vec![
            (p("cel.ron"), P(Box::new(cel5)), R),
            (p("bands-0.ron"), R, R),
            (p("garbage.ron"), R, R),
            (p("slide.png"), P(Box::new(rim)), T),
            (p("tex.png"), R, T),
            (p("tex.jpg"), R, T),
            (p("truncated.png"), R, R),
            (p("empty.png"), R, R),
            (p("huge.png"), R, R),
            (p("huge.ron"), R, R),
            (p("folder.png"), R, R),
            (p("fifo.ron"), R, R),
            (p("fifo.png"), R, R),
            (p("missing.png"), R, R),
            (p("missing.ron"), R, R),
        ];
        let export_bad = vec![p("no-such-folder"), p("cel.ron"), PathBuf::from("/nonexistent/folder")];
        Self { export_ok: p("exports"), export_bad, files, dir }
    }
}

/// One kind of random step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Step {
    Slider,
    Toggle,
    Button,
    Preset,
    Key,
    Orbit,
    Pan,
    Wheel,
    Resize,
    Load,
    Export,
}

/// How often each step is picked, out of their sum.
const WEIGHTS: [(Step, u32); 11] = [
    (Step::Slider, 24),
    (Step::Toggle, 10),
    (Step::Button, 12),
    (Step::Preset, 5),
    (Step::Key, 14),
    (Step::Orbit, 7),
    (Step::Pan, 3),
    (Step::Wheel, 4),
    (Step::Resize, 5),
    (Step::Load, 10),
    (Step::Export, 3),
];

type App = Harness<'static, ShadelabApp>;

/// The app under test, the device it renders with, and what the run has seen.
struct Soak {
    h: App,
    render_state: egui_wgpu::RenderState,
    /// wgpu errors no error scope caught, from the device's uncaptured-error handler.
    errors: Arc<Mutex<Vec<String>>>,
    /// Renders the current params into the float target on the app's device.
    checker: Renderer,
    fx: Fixtures,
    rng: Rng,
    seed: u64,
    step: usize,
    /// The window's size in physical pixels: a real window keeps it when the UI is zoomed,
    /// so the harness gets `size / zoom` points (kittest otherwise paints `size × zoom` pixels).
    size: egui::Vec2,
    /// The size in points the harness was last given.
    points: egui::Vec2,
    counts: Vec<(Step, usize)>,
    exports: usize,
}

impl Soak {
    fn new(seed: u64) -> Self {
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
    fn at(&self) -> String {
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
    fn settle(&mut self) {
        let _ = self.h.run_ok();
    }

    fn app(&self) -> &ShadelabApp {
        self.h.state()
    }

    /// The save, load and export fields point into the temporary folder, so nothing a random
    /// click does can write elsewhere.
    fn keep_fields_in_the_temp_folder(&mut self) {
        let saved = self.fx.dir.path().join("saved").display().to_string();
        let exports = self.fx.export_ok.display().to_string();
        let app = self.h.state_mut();
        app.save_field = saved;
        app.export.folder = exports;
    }

    /// Gives the harness the window's physical size at the current zoom; true if it changed.
    fn fit_zoom(&mut self) -> bool {
        let points = self.size / self.h.ctx.zoom_factor();
        if points == self.points {
            return false;
        }
        self.points = points;
        self.h.set_size(points);
        true
    }

    fn pick_step(&mut self) -> Step {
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

    fn run_step(&mut self, step: Step) {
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
    fn slider(&mut self) {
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
    fn click_random(&mut self, role: Role) {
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
    fn preset(&mut self) {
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

/// Every shortcut of the window.
#[derive(Debug, Clone, Copy)]
enum Shortcut {
    Plain(egui::Key),
    Question,
    Save,
}

const SHORTCUTS: [Shortcut; 8] = [
    Shortcut::Plain(egui::Key::B),
    Shortcut::Plain(egui::Key::Space),
    Shortcut::Plain(egui::Key::L),
    Shortcut::Plain(egui::Key::F1),
    Shortcut::Question,
    Shortcut::Save,
    Shortcut::Plain(egui::Key::F11),
    Shortcut::Plain(egui::Key::Escape),
];

impl Soak {
    fn focused(&self) -> bool {
        self.h.ctx.memory(|m| m.focused().is_some())
    }

    /// A random shortcut; with no widget focused, B, Space and L must act.
    fn key(&mut self) {
        let key = *self.rng.pick(&SHORTCUTS);
        let focused = self.focused();
        let before = self.app().params.clone();
        let files = self.export_count();
        self.h.state_mut().status = None;
        match key {
            Shortcut::Plain(k) => self.h.key_press(k),
            Shortcut::Question => self.h.event(egui::Event::Text("?".into())),
            Shortcut::Save => self.h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S),
        }
        self.settle();
        let at = self.at();
        let after = &self.app().params;
        match key {
            Shortcut::Plain(egui::Key::B) if !focused => {
                assert_ne!(before.specular.model, after.specular.model, "B did nothing; {at}")
            }
            Shortcut::Plain(egui::Key::Space) if !focused => {
                let gamma = |p: &Params| (p.output.encode, p.texture.format);
                assert_ne!(gamma(&before), gamma(after), "Space did nothing; {at}")
            }
            Shortcut::Plain(egui::Key::L) if !focused => {
                assert_ne!(before.attenuation.mode, after.attenuation.mode, "L did nothing; {at}")
            }
            Shortcut::Save if !focused => self.check_export(files, None),
            _ => {}
        }
        self.keep_fields_in_the_temp_folder();
    }

    /// The viewport's rectangle in points, if it is shown.
    fn viewport(&self) -> Option<egui::Rect> {
        let [x, y, w, h] = self.app().viewport_px?;
        let ppp = self.h.ctx.pixels_per_point();
        Some(egui::Rect::from_min_size(egui::pos2(x as f32, y as f32), egui::vec2(w as f32, h as f32)) / ppp)
    }

    fn random_point(&mut self, r: egui::Rect) -> egui::Pos2 {
        let (u, v) = (self.rng.unit() as f32, self.rng.unit() as f32);
        r.min + egui::vec2(u * r.width(), v * r.height())
    }

    fn pointer(&self, pos: egui::Pos2, button: egui::PointerButton, pressed: bool) {
        self.h.event(egui::Event::PointerButton { pos, button, pressed, modifiers: Default::default() });
    }

    /// A drag across (and sometimes out of) the viewport, or a double-click that resets the camera.
    fn drag(&mut self, button: egui::PointerButton) {
        let Some(rect) = self.viewport() else { return };
        let start = self.random_point(rect);
        if self.rng.below(8) == 0 {
            self.h.hover_at(start);
            for _ in 0..2 {
                self.pointer(start, egui::PointerButton::Primary, true);
                self.pointer(start, egui::PointerButton::Primary, false);
            }
            self.settle();
            return;
        }
        // Hover first, or egui counts the jump to the start as part of the drag.
        self.h.hover_at(start);
        self.settle();
        self.pointer(start, button, true);
        let mut pos = start;
        for _ in 0..1 + self.rng.below(4) {
            let d = egui::vec2(self.rng.unit() as f32 - 0.5, self.rng.unit() as f32 - 0.5) * 400.0;
            pos += d;
            self.h.hover_at(pos);
            self.h.step();
        }
        self.pointer(pos, button, false);
        self.settle();
    }

    fn wheel(&mut self) {
        let Some(rect) = self.viewport() else { return };
        let pos = self.random_point(rect);
        self.h.hover_at(pos);
        let unit =
            *self.rng.pick(&[egui::MouseWheelUnit::Point, egui::MouseWheelUnit::Line, egui::MouseWheelUnit::Page]);
        let dy = (self.rng.unit() as f32 - 0.5) * 600.0;
        self.h.event(egui::Event::MouseWheel {
            unit,
            delta: egui::vec2(0.0, dy),
            modifiers: Default::default(),
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Wheel,
        });
        self.settle();
    }

    fn resize(&mut self) {
        let size = if self.rng.below(2) == 0 {
            egui::Vec2::from(*self.rng.pick(&SIZES))
        } else {
            egui::vec2(self.rng.below(1601) as f32, self.rng.below(1001) as f32)
        };
        self.size = size;
        self.fit_zoom();
        self.settle();
        let at = self.at();
        if size.x == 0.0 || size.y == 0.0 {
            assert_eq!(self.app().viewport_px, None, "a {size:?} window shows a viewport; {at}");
        }
    }
}

/// The ways a file reaches the app.
#[derive(Debug, Clone, Copy)]
enum Via {
    ParamsMethod,
    TextureMethod,
    OpenDropped,
    DropOnWindow,
    ParamsField,
    TextureField,
}

const VIAS: [Via; 6] =
    [Via::ParamsMethod, Via::TextureMethod, Via::OpenDropped, Via::DropOnWindow, Via::ParamsField, Via::TextureField];

/// What a dropped file must do: `.ron` is params, a PNG with params is params, any other PNG
/// or JPEG is a texture, anything else is refused.
fn dropped_expectation(path: &Path, as_params: &Expect, as_texture: &Expect) -> Expect {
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
    fn load(&mut self) {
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
        self.h.state_mut().status = None;
        let app = self.h.state_mut();
        match via {
            Via::ParamsMethod => app.load_params_file(&path),
            Via::TextureMethod => app.load_texture_file(&path),
            Via::OpenDropped => app.open_dropped(&path),
            Via::ParamsField => app.file_field = path.display().to_string(),
            Via::TextureField => app.texture_field = path.display().to_string(),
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

    fn check_load(&self, path: &Path, before: &Params, expect: &Expect, via: Via) {
        let at = format!("{} via {via:?}; {}", path.display(), self.at());
        let app = self.app();
        let status = app.status.clone();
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

    fn export_count(&self) -> usize {
        std::fs::read_dir(&self.fx.export_ok).map(|d| d.count()).unwrap_or(0)
    }

    /// After an export: a new PNG with the params in the good folder, or an error and no file.
    fn check_export(&mut self, files_before: usize, returned: Option<Option<PathBuf>>) {
        let at = self.at();
        let app = self.app();
        let good = Path::new(&app.export.folder) == self.fx.export_ok;
        let status = app.status.clone().expect("a status after an export");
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
            let each = app.export.views == shadelab::app::ExportViews::EachView && app.view_count() > 1;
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
    fn export(&mut self) {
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
        app.export.folder = folder.display().to_string();
        app.export.size = size;
        app.export.custom = custom;
        app.status = None;
        let files = self.export_count();
        match how {
            0 => {
                let returned = self.h.state_mut().export_viewport();
                self.settle();
                self.check_export(files, Some(returned));
            }
            1 => {
                self.h.state_mut().show_export = true;
                self.settle();
                let Some(b) = self.h.query_all_by_label_contains("Export viewport (").next() else { return };
                b.click_accesskit();
                self.settle();
                self.check_export(files, None);
            }
            2 => {
                self.h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
                self.settle();
                if !self.focused() && self.app().status.is_some() {
                    self.check_export(files, None);
                }
            }
            _ => self.export_window(),
        }
        self.keep_fields_in_the_temp_folder();
    }

    /// The window's screenshot: kittest paints the frame and hands it to the app.
    fn export_window(&mut self) {
        if self.size.x < 1.0 || self.size.y < 1.0 {
            return;
        }
        self.h.state_mut().show_export = true;
        self.settle();
        let Some(b) = self.h.query_all_by_role_and_label(Role::Button, "Export window").next() else { return };
        b.click_accesskit();
        self.settle();
        // The screenshot arrives in a later frame.
        self.settle();
    }
}

impl Soak {
    /// Paints a frame (the viewport renders only then); kittest cannot paint a 0×0 window.
    fn paint(&mut self) {
        if self.size.x >= 1.0 && self.size.y >= 1.0 {
            let at = self.at();
            self.h.render().unwrap_or_else(|e| panic!("painting failed: {e}; {at}"));
        }
    }

    fn check_float(&mut self) {
        let params = self.app().params.clone();
        if let Err(e) = check_finite(&mut self.checker, &params) {
            panic!("not finite: {e}\nparams: {}\n{}", params.to_ron(), self.at());
        }
    }

    /// Resident memory once the GPU has finished and freed what it was done with.
    fn sample_rss(&self) -> u64 {
        let _ = self.render_state.device.poll(wgpu::PollType::wait_indefinitely());
        rss_bytes()
    }
}

impl Soak {
    /// `SHADELAB_SOAK_TRACE`: prints each step after which resident memory rose by over 4 MB.
    fn trace(&self, step: Step, last_rss: u64) -> u64 {
        let now = rss_bytes();
        if now > last_rss + 4_000_000 {
            let app = self.app();
            println!(
                "trace: step {} {step:?} +{:.1} MB -> {:.1} MB; export {:?} {:?}, UI scale {}, window {:?}, msaa {}",
                self.step,
                (now - last_rss) as f64 / 1e6,
                now as f64 / 1e6,
                app.export.size,
                app.export.custom,
                app.ui_scale,
                self.size,
                app.params.quality.msaa
            );
        }
        now
    }

    /// Visits the largest states once before the random steps: the viewport at 1600×1000
    /// pixels with MSAA 4 and a 512-segment row of spheres, at the largest UI scale, and a
    /// 3840×2160 export. The allocator keeps a freed peak for reuse, so without this the
    /// baseline depends on whether the random walk met them in its first 20 %.
    /// The renderer keeps 24 pipelines (`PIPELINE_LIMIT`), each with its JIT code in this
    /// process on llvmpipe: a run's sliders and toggles fill it; here 28 specialisations do.
    fn fill_the_pipeline_cache(&mut self) {
        use shadelab::scene::{AttenuationMode, SpecularModel};
        for i in 0..28_usize {
            let mut p = Params::default();
            p.specular.model = [SpecularModel::Phong, SpecularModel::BlinnPhong][i % 2];
            p.rim.enabled = i & 2 != 0;
            p.cel.enabled = i & 4 != 0 && i & 2 == 0;
            p.attenuation.mode =
                [AttenuationMode::None, AttenuationMode::Linear, AttenuationMode::Quadratic][i / 8 % 3];
            p.ambient = if i & 4 != 0 { 0.0 } else { 0.1 };
            p.lights.truncate(1 + i / 24);
            self.h.state_mut().params = p;
            for _ in 0..50 {
                self.settle();
                self.paint();
                if !self.app().compiling() {
                    break;
                }
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
        }
    }

    fn visit_the_largest_states(&mut self) {
        let mut params = Params::default();
        params.quality.msaa = 4;
        params.scene.object = shadelab::scene::Object::Spheres;
        params.scene.sphere_segments = 512;
        self.size = egui::vec2(1600.0, 1000.0);
        for zoom in [2.5, 1.0] {
            self.h.ctx.set_zoom_factor(zoom);
            self.h.state_mut().ui_scale = zoom;
            self.h.state_mut().params = params.clone();
            self.settle();
            self.fit_zoom();
            self.settle();
            self.paint();
        }
        // The 512-segment meshes too (per-vertex lighting draws the mesh, not the analytic
        // sphere), and the shipped model.
        // The mesh cache holds at most MESH_LIMIT (8 meshes, 48 MB): the sphere-segment
        // slider fills it over a run, so it is filled here, at its byte bound.
        params.quality.lighting = shadelab::scene::Lighting::PerVertex;
        for segments in [512, 500, 488, 476, 464, 452, 440, 428] {
            params.scene.sphere_segments = segments;
            self.h.state_mut().params = params.clone();
            self.settle();
            self.paint();
        }
        // The texture cache (4 textures): the wood floor in both formats, with its map.
        for preset in ["srgb-texture-on", "srgb-texture-off", "specular-map", "srgb-texture-on"] {
            if presets::load(preset).is_ok() {
                self.h.state_mut().apply_preset(preset);
                self.settle();
                self.paint();
            }
        }
        self.fill_the_pipeline_cache();
        self.h.state_mut().params = params.clone();
        self.settle();
        self.h.state_mut().params.scene.object = shadelab::scene::Object::TorusKnot;
        self.settle();
        self.paint();
        // The largest exports, of one view and of a four-view comparison (its figure renders
        // every part), keep their targets for the next export.
        for preset in ["default", "compare-gamma-attenuation"] {
            self.h.state_mut().apply_preset(preset);
            self.settle();
            self.paint();
            for size in [ExportSize::FullHd, ExportSize::Uhd] {
                let app = self.h.state_mut();
                app.export.folder = self.fx.export_ok.display().to_string();
                app.export.size = size;
                let exported = app.export_viewport();
                assert!(exported.is_some(), "the {size:?} export of {preset} failed: {:?}", app.status);
                self.settle();
            }
        }
        self.h.state_mut().single_view();
        self.h.state_mut().apply_preset("default");
        self.h.state_mut().params = Params::default();
        self.settle();
    }
}

/// The checks catch what they are there for: a wgpu validation error reaches the handler, a
/// shader that divides by zero fails the float check, and 5 % growth fails the memory check.
fn planted_bugs_are_caught(soak: &mut Soak) {
    // An invalid buffer (mapped for both reading and writing) outside any error scope.
    let _bad = soak.render_state.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("planted"),
        size: 16,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::MAP_WRITE,
        mapped_at_creation: false,
    });
    let _ = soak.render_state.device.poll(wgpu::PollType::wait_indefinitely());
    let caught = std::mem::take(&mut *soak.errors.lock().unwrap());
    assert!(!caught.is_empty(), "the uncaptured-error handler missed a planted validation error");

    let good = shadelab::gpu::render_shader_source();
    let line = "case ATTENUATION_LINEAR: { return 1.0 / d; }";
    let planted = good.replace(line, "case ATTENUATION_LINEAR: { return 1.0 / (d - d); }");
    assert_ne!(planted, good, "the planted line is no longer in lecture.wgsl: {line}");
    let rs = &soak.render_state;
    let mut broken = Renderer::with_shader_source(&rs.device, &rs.queue, &planted).unwrap();
    broken.mode = soak.checker.mode;
    let mut params = Params::default();
    params.attenuation.mode = AttenuationMode::Linear;
    assert!(check_finite(&mut soak.checker, &params).is_ok(), "the float check fails on the real shader");
    assert!(check_finite(&mut broken, &params).is_err(), "the float check missed 1/0 in attenuation");

    // Before the walk, while the heap has few freed pages a leak could reuse unseen; its planted
    // half leaks about 25 MB for good, which lifts the 5 % limit by about 1.2 MB.
    general_sphere_draws_keep_memory(soak);

    let mb = 1_000_000;
    let curve = |after: u64| [(0, 100 * mb), (10, 200 * mb), (20, 150 * mb), (50, after * mb), (99, 150 * mb)];
    assert!(check_growth(&curve(209), 20).is_ok(), "the memory check fails at 4.5 % growth");
    assert!(check_growth(&curve(210), 20).is_err(), "the memory check misses 5 % growth");
}

/// Resident memory `renderer`'s general pipeline adds over 24 draws of the default (analytic)
/// sphere, after a first draw that compiles it.
fn general_sphere_growth(mut renderer: Renderer) -> u64 {
    renderer.mode = PipelineMode::General;
    let params = Params::default();
    assert_eq!(params.quality.sphere, shadelab::scene::SphereDraw::Analytic);
    renderer.render_image(&params, 64, 48).unwrap();
    let before = rss_bytes();
    for _ in 0..24 {
        renderer.render_image(&params, 64, 48).unwrap();
    }
    rss_bytes().saturating_sub(before)
}

/// The analytic sphere's general pipeline (the window's stand-in while a specialisation
/// compiles, and the float check's) keeps resident memory flat: with the clip matrix read in
/// the fragment shader for the depth, lavapipe (Mesa 22.3.6) leaked about 1.1 MB a draw, and
/// this soak's memory grew 12.9 % (measured: 21–25 MB over these 24 draws planted, 0.1 MB fixed).
fn general_sphere_draws_keep_memory(soak: &Soak) {
    const LIMIT: u64 = 8_000_000;
    let rs = &soak.render_state;
    let fixed = general_sphere_growth(Renderer::new(&rs.device, &rs.queue).unwrap());
    assert!(fixed < LIMIT, "24 general draws of the analytic sphere grew resident memory {fixed} bytes");
    let good = shadelab::gpu::builtin_text("sphere.wgsl");
    let line = "s.depth = dot(in.depth_z, p) / dot(in.depth_w, p);";
    let planted = good.replace(line, "let clip = globals.clip_from_world * p;\n    s.depth = clip.z / clip.w;");
    assert_ne!(planted, good, "the planted line is no longer in sphere.wgsl: {line}");
    let dir = tempfile::tempdir().unwrap();
    shadelab::gpu::copy_builtin_to(dir.path()).unwrap();
    std::fs::write(dir.path().join("sphere.wgsl"), planted).unwrap();
    let set = shadelab::gpu::ShaderSet::from_dir(dir.path()).unwrap();
    let leaky = general_sphere_growth(Renderer::with_shaders(&rs.device, &rs.queue, &set).unwrap());
    println!(
        "soak: 24 general analytic draws grow memory {:.1} MB, {:.1} MB planted",
        fixed as f64 / 1e6,
        leaky as f64 / 1e6
    );
    assert!(leaky >= LIMIT, "the memory check missed the planted per-draw leak ({leaky} bytes)");
}

#[test]
fn soak_the_window() {
    let seed = env_or("SHADELAB_SOAK_SEED", DEFAULT_SEED);
    let steps = env_or("SHADELAB_SOAK_STEPS", DEFAULT_STEPS).max(1);
    // A planted leak (KiB per step) shows the memory check failing end to end.
    let leak_kib: usize = env_or("SHADELAB_SOAK_LEAK_KIB", 0);
    println!("soak: seed {seed:#x}, {steps} steps (SHADELAB_SOAK_SEED, SHADELAB_SOAK_STEPS)");
    let mut soak = Soak::new(seed);
    planted_bugs_are_caught(&mut soak);
    soak.visit_the_largest_states();
    let warm_up_step = (steps as f64 * WARM_UP).ceil() as usize;
    let every = (steps / RSS_SAMPLES).max(1);
    let mut curve = vec![(0, soak.sample_rss())];
    let mut leaked = Vec::new();
    let start = Instant::now();
    let trace = std::env::var_os("SHADELAB_SOAK_TRACE").is_some();
    let mut last_rss = rss_bytes();
    for i in 0..steps {
        soak.step = i;
        let step = soak.pick_step();
        let checked = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            soak.run_step(step);
            if i % RENDER_EVERY == 0 {
                soak.paint();
            }
            if i % FLOAT_EVERY == 0 {
                soak.check_float();
            }
        }));
        if trace {
            last_rss = soak.trace(step, last_rss);
        }
        if let Err(panic) = checked {
            // Panics inside egui or wgpu do not know the seed.
            let errors = soak.errors.lock().map(|e| e.clone()).unwrap_or_default();
            eprintln!("soak failed in a {step:?} step at {}; wgpu errors: {errors:#?}", soak.at());
            std::panic::resume_unwind(panic);
        }
        if leak_kib > 0 {
            leaked.push(vec![1u8; leak_kib * 1024]);
        }
        if (i + 1) % every == 0 || i + 1 == warm_up_step {
            curve.push((i + 1, soak.sample_rss()));
        }
    }
    let secs = start.elapsed().as_secs_f64();
    println!("soak: {steps} steps in {secs:.1} s ({:.1} steps/s), {} exports", steps as f64 / secs, soak.exports);
    println!("soak: steps by kind {:?}", soak.counts);
    println!("soak: resident memory (step: MB) {}", curve_text(&curve));
    drop(leaked);
    if let Err(e) = check_growth(&curve, warm_up_step) {
        panic!("{e}\ncurve: {}\nseed {seed:#x}", curve_text(&curve));
    }
}

fn curve_text(curve: &[(usize, u64)]) -> String {
    curve.iter().map(|(s, b)| format!("{s}: {:.1}", *b as f64 / 1e6)).collect::<Vec<_>>().join(", ")
}
