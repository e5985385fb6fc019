//! egui's own share of a 1280×800 window frame on the software GPU, measured offscreen: the
//! real app, driven as a user drags (orbit, or a slider), rendered each frame by egui-wgpu
//! with the window's renderer options (eframe's: dithering on, hardware texture filtering)
//! into a Bgra8Unorm target like the window's surface, with GPU timestamps around egui's
//! render pass. A measurement, not a check (timings on a shared 2-core machine vary), so it is
//! `#[ignore]`d:
//!
//!     cargo test --test integration egui_cost -- --ignored --nocapture --test-threads 1
//!
//! Each drag is measured twice, alternated: every frame drawn whole, and drawn as the window
//! draws it, partially (vendor/egui-wgpu's `damage`: only what changed, into a kept canvas
//! copied to the target). It prints the medians and 95th percentiles of: egui's pass on the
//! GPU (shapes + the viewport's composite, which draws inside it; for the partial redraw also
//! its copies of the clear colour and of the canvas to the target), the share of the frame
//! redrawn and the planning's CPU time, the viewport's own render (its GPU time,
//! `last_render_ms`), the CPU time of tessellation and of `update_buffers` (which runs the
//! viewport's `prepare`, recording its render). Knobs: `EGUI_COST_FRAMES` (60),
//! `EGUI_COST_PARTIAL=0` (full redraws only), `EGUI_COST_NO_CALLBACKS=1` (egui's shapes without
//! the composite), `EGUI_COST_CLEAR_ONLY=1` (the clear; for a partial redraw, its copies only),
//! `EGUI_COST_FILLED=1` (panels with their own fills), `EGUI_COST_AREA=1` (pixels per clip).
#![allow(clippy::unwrap_used, clippy::expect_used)] // A measurement: a panic is the report.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use egui_wgpu::damage::{Canvas, Plan};
use shadelab::Params;
use shadelab::app::ShadelabApp;

use crate::common;
use crate::window_painter::WindowPainter;

/// Per-frame timings, in milliseconds.
#[derive(Default, Clone)]
struct Frame {
    egui_gpu: f64,
    tessellate_cpu: f64,
    update_buffers_cpu: f64,
    /// The partial redraw's planning (0 for a full redraw).
    plan_cpu: f64,
    /// The share of the frame redrawn.
    share: f32,
}

/// egui-wgpu with the window's options on the test binary's device, timing each frame.
struct TimedRenderer {
    painter: WindowPainter,
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    shared: Arc<Mutex<Shared>>,
}

/// What the test and its renderer share.
#[derive(Default)]
struct Shared {
    frames: Vec<Frame>,
    /// What the pass clears to (eframe: the app's `clear_color`).
    clear: [f32; 4],
    /// Read the frame back (pixel comparisons); the timed frames are not.
    read_back: bool,
    /// Draw as the window does: only what changed, into a kept canvas copied to the target.
    partial: bool,
}

impl TimedRenderer {
    fn new(shared: Arc<Mutex<Shared>>) -> Self {
        let ctx = common::gpu();
        // EGUI_COST_DITHERING=0: eframe's `dithering: false`.
        let dithering = std::env::var("EGUI_COST_DITHERING").map_or(true, |v| v != "0");
        let painter = WindowPainter::new(dithering);
        let queries = ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("egui cost"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let buffer = |usage| {
            ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("egui cost"),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        let resolve = buffer(wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC);
        let readback = buffer(wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST);
        Self { painter, queries, resolve, readback, shared }
    }
}

impl egui_kittest::TestRenderer for TimedRenderer {
    fn setup_eframe(&self, cc: &mut eframe::CreationContext<'_>, frame: &mut eframe::Frame) {
        cc.wgpu_render_state = Some(self.painter.state.clone());
        frame.wgpu_render_state = Some(self.painter.state.clone());
    }

    fn handle_delta(&mut self, delta: &mut egui::TexturesDelta) {
        self.painter.handle_delta(delta);
    }

    fn render(&mut self, ctx: &egui::Context, output: &egui::FullOutput) -> Result<image::RgbaImage, String> {
        let screen = WindowPainter::screen(ctx);
        let ppp = screen.pixels_per_point;
        let (clear, read_back, partial) = self.shared.lock().map(|s| (s.clear, s.read_back, s.partial)).unwrap();
        let t0 = Instant::now();
        let tessellated = ctx.tessellate(output.shapes.clone(), ppp);
        let tessellate_cpu = t0.elapsed().as_secs_f64() * 1e3;
        if std::env::var_os("EGUI_COST_AREA").is_some() {
            print_area(&tessellated);
        }
        let t1 = Instant::now();
        let plan = if partial { self.painter.plan(&tessellated, &screen, clear) } else { Plan::Full };
        let plan_cpu = t1.elapsed().as_secs_f64() * 1e3;
        let state = &self.painter.state;
        let (device, queue) = (&state.device, &state.queue);
        let (update, shown) = match &plan {
            Plan::Partial { update, render, .. } => (update.as_slice(), shown_primitives(render)),
            Plan::Full => (tessellated.as_slice(), shown_primitives(&tessellated)),
        };
        let shown = shown.as_slice();
        let mut renderer = state.renderer.write();
        let mut encoder = device.create_command_encoder(&Default::default());
        let t2 = Instant::now();
        let user = renderer.update_buffers(device, queue, &mut encoder, update, &screen);
        let update_buffers_cpu = t2.elapsed().as_secs_f64() * 1e3;
        let target = Canvas::new(device, &mut encoder, screen.size_in_pixels, state.target_format, clear);
        // The span timed: from an empty pass before the partial redraw's copies of the clear
        // colour to one after its copy to the target (what the window presents).
        self.stamp(&mut encoder, target.texture(), 0);
        let clear_only = std::env::var_os("EGUI_COST_CLEAR_ONLY").is_some();
        match (&self.painter.canvas, partial) {
            (Some(canvas), true) => {
                // EGUI_COST_CLEAR_ONLY=1: the partial redraw's copies alone.
                let mut pass = canvas.begin(&mut encoder, &plan).forget_lifetime();
                if !clear_only {
                    renderer.render(&mut pass, shown, &screen);
                }
                drop(pass);
                canvas.copy_to(&mut encoder, target.texture());
            }
            _ => {
                let mut pass = target.begin(&mut encoder, &Plan::Full).forget_lifetime();
                if !clear_only {
                    renderer.render(&mut pass, shown, &screen);
                }
            }
        }
        self.stamp(&mut encoder, target.texture(), 1);
        let [w, h] = screen.size_in_pixels;
        let image = read_back.then(|| shadelab::gpu::Readback::record(device, &mut encoder, target.texture(), w, h, 4));
        encoder.resolve_query_set(&self.queries, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, 16);
        queue.submit(user.into_iter().chain(std::iter::once(encoder.finish())));
        let egui_gpu = self.elapsed_ms()?;
        let share = plan.share(screen.size_in_pixels);
        self.shared.lock().unwrap().frames.push(Frame {
            egui_gpu,
            tessellate_cpu,
            update_buffers_cpu,
            plan_cpu,
            share,
        });
        match image {
            Some(image) => image.read(&self.painter.state.device).map_err(|e| e.to_string()),
            None => Ok(image::RgbaImage::new(1, 1)),
        }
    }
}

impl TimedRenderer {
    /// An empty pass on `texture` writing timestamp `index` (0 at its start, 1 at its end).
    fn stamp(&self, encoder: &mut wgpu::CommandEncoder, texture: &wgpu::Texture, index: u32) {
        let view = texture.create_view(&Default::default());
        drop(encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("egui cost stamp"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store },
                depth_slice: None,
            })],
            timestamp_writes: Some(wgpu::RenderPassTimestampWrites {
                query_set: &self.queries,
                beginning_of_pass_write_index: (index == 0).then_some(0),
                end_of_pass_write_index: (index == 1).then_some(1),
            }),
            ..Default::default()
        }));
    }

    /// The GPU time between the two timestamps of the frame just submitted.
    fn elapsed_ms(&self) -> Result<f64, String> {
        let (device, queue) = (&self.painter.state.device, &self.painter.state.queue);
        self.readback.slice(..).map_async(wgpu::MapMode::Read, |_| {});
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| e.to_string())?;
        let ticks: [u64; 2] = {
            let data = self.readback.slice(..).get_mapped_range().map_err(|e| e.to_string())?;
            bytemuck::pod_read_unaligned(&data[..16])
        };
        self.readback.unmap();
        Ok(ticks[1].saturating_sub(ticks[0]) as f64 * f64::from(queue.get_timestamp_period()) * 1e-6)
    }
}

/// What the pass draws: everything, or with EGUI_COST_NO_CALLBACKS=1 egui's own shapes only
/// (the viewport's composite, a paint callback, left out: its share is the difference). A
/// callback takes no vertex or index buffer slice, so its `prepare` still runs.
fn shown_primitives(tessellated: &[egui::ClippedPrimitive]) -> Vec<egui::ClippedPrimitive> {
    let keep = |p: &&egui::ClippedPrimitive| {
        std::env::var_os("EGUI_COST_NO_CALLBACKS").is_none() || matches!(p.primitive, egui::epaint::Primitive::Mesh(_))
    };
    tessellated.iter().filter(keep).cloned().collect()
}

/// The pixels egui's triangles cover (with overdraw) per clip rectangle, largest first.
fn print_area(prims: &[egui::ClippedPrimitive]) {
    let mut total = 0.0;
    let mut rows = Vec::new();
    for p in prims {
        let egui::epaint::Primitive::Mesh(m) = &p.primitive else {
            rows.push((0.0, format!("callback {:?}", p.clip_rect)));
            continue;
        };
        let area: f32 = m
            .indices
            .chunks(3)
            .map(|t| {
                let [a, b, c] = [0, 1, 2].map(|k| m.vertices[t[k] as usize].pos);
                ((b - a).x * (c - a).y - (b - a).y * (c - a).x).abs() * 0.5
            })
            .sum();
        total += area;
        rows.push((area, format!("{} tris clip {:?}", m.indices.len() / 3, p.clip_rect)));
    }
    rows.sort_by(|a, b| b.0.total_cmp(&a.0));
    println!("{} primitives, {total:.0} px covered", prims.len());
    for (a, r) in rows.iter().take(12) {
        println!("  {a:9.0} {r}");
    }
}

fn percentile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1]
}

/// The app at 1280×800 with the window's egui renderer; `by_clear`: the real window's panels
/// (no fill of their own, the pass clears to their colour).
fn window_harness(by_clear: bool) -> (Harness<'static, ShadelabApp>, Arc<Mutex<Shared>>) {
    let shared = Arc::new(Mutex::new(Shared::default()));
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .renderer(TimedRenderer::new(shared.clone()))
        .build_eframe(|cc| ShadelabApp::with_params(cc, Params::default()));
    h.state_mut().window.panels_by_clear = by_clear;
    h.state_mut().presentation.on = std::env::var_os("EGUI_COST_PRESENTATION").is_some();
    shared.lock().unwrap().clear = h.state().clear_color_for(&h.ctx.global_style().visuals);
    h.run();
    crate::app::settle(&mut h);
    (h, shared)
}

/// Drives `frames` frames of a drag (`orbit` in the viewport, else the named slider), each
/// rendered and timed, and prints the summary.
fn measure(what: &str, frames: usize, by_clear: bool, partial: bool) {
    let (mut h, shared) = window_harness(by_clear);
    shared.lock().unwrap().partial = partial;
    let (start, dx) = if what == "orbit" {
        let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
        (egui::pos2((x + w / 2) as f32, (y + hh / 2) as f32), 120.0)
    } else {
        let r = h.get_by_role_and_label(Role::Slider, what).rect();
        (r.center(), r.width() * 0.4)
    };
    h.hover_at(start);
    h.step();
    h.drag_at(start);
    h.step();
    let mut viewport_gpu = Vec::new();
    shared.lock().unwrap().frames.clear();
    for i in 0..frames {
        h.hover_at(start + egui::vec2(dx * (i as f32 / 40.0).sin(), 0.0));
        h.step();
        h.render().unwrap();
        viewport_gpu.extend(h.state().last_render_ms());
    }
    h.drop_at(start);
    h.step();
    let t = shared.lock().unwrap().frames.clone();
    let col = |f: fn(&Frame) -> f64| t.iter().map(f).collect::<Vec<_>>();
    let row = |name: &str, v: Vec<f64>| {
        println!("  {name:<30} p50 {:7.2} ms  p95 {:7.2} ms", percentile(v.clone(), 0.5), percentile(v, 0.95));
    };
    let panels = if by_clear { "by clear" } else { "filled" };
    let redraw = if partial { "partial" } else { "full" };
    println!(
        "egui cost, {what} drag, 1280x800, panels {panels}, {redraw} redraw, {} frames, scale {}:",
        t.len(),
        h.state().viewport.scale
    );
    row("egui pass GPU", col(|f| f.egui_gpu));
    if partial {
        let share = percentile(col(|f| f64::from(f.share)), 0.5);
        println!("  {:<30} p50 {share:7.3}", "share of the frame redrawn");
        row("planning CPU", col(|f| f.plan_cpu));
    }
    row("tessellate CPU", col(|f| f.tessellate_cpu));
    row("update_buffers CPU (+prepare)", col(|f| f.update_buffers_cpu));
    if !viewport_gpu.is_empty() {
        row("viewport render GPU", viewport_gpu);
    }
}

#[test]
#[ignore = "a measurement: prints timings, run with --ignored --nocapture"]
fn egui_cost_of_a_window_frame() {
    let frames = std::env::var("EGUI_COST_FRAMES").ok().and_then(|s| s.parse().ok()).unwrap_or(60);
    // EGUI_COST_FILLED=1: the panels as before `panels_by_clear` (A/B in one run).
    let by_clear = std::env::var_os("EGUI_COST_FILLED").is_none();
    // Full and partial redraws alternated (EGUI_COST_PARTIAL=0: full only).
    let modes: &[bool] =
        if std::env::var("EGUI_COST_PARTIAL").is_ok_and(|v| v == "0") { &[false] } else { &[false, true] };
    for what in ["orbit", "Blinn-Phong exponent"] {
        for &partial in modes {
            measure(what, frames, by_clear, partial);
        }
    }
}

/// The real window's panels (no fill, the pass clears to their colour) look exactly as
/// filled panels over eframe's default clear: every pixel of the frame. Fails if the clear
/// colour is not the panels' (e.g. `clear_color_for` returning `panel_fill` one code off) or
/// if something showed the clear colour through.
#[test]
fn panels_drawn_by_the_clear_colour_are_pixel_identical() {
    // One app, settled (its status line's render time no longer changes), both ways.
    let (mut h, shared) = window_harness(false);
    shared.lock().unwrap().read_back = true;
    let mut frame = |by_clear| {
        h.state_mut().window.panels_by_clear = by_clear;
        shared.lock().unwrap().clear = h.state().clear_color_for(&h.ctx.global_style().visuals);
        h.step();
        h.render().unwrap()
    };
    let (filled, cleared, filled_again) = (frame(false), frame(true), frame(false));
    assert_eq!(filled, filled_again, "the frame changed by itself: nothing to compare");
    assert_eq!(filled.dimensions(), cleared.dimensions());
    let differ = filled.pixels().zip(cleared.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(differ, 0, "{differ} pixels differ");
}
