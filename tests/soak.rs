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
// Resident memory from /proc and FIFOs made by mkfifo: Linux only.
#![cfg(target_os = "linux")]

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

#[path = "soak/checks.rs"]
mod checks;
#[path = "soak/files.rs"]
mod files;
#[path = "soak/fixtures.rs"]
mod fixtures;
#[path = "soak/input.rs"]
mod input;
#[path = "soak/walk.rs"]
mod walk;
use checks::planted_bugs_are_caught;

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
