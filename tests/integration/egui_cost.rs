//! egui's own share of a 1280×800 window frame on the software GPU, measured offscreen: the
//! real app, driven as a user drags (orbit, or a slider), rendered each frame by egui-wgpu
//! with the window's renderer options (eframe's: dithering on, hardware texture filtering)
//! into a Bgra8Unorm target like the window's surface, with GPU timestamps around egui's
//! render pass. A measurement, not a check (timings on a shared 2-core machine vary), so it is
//! `#[ignore]`d:
//!
//!     cargo test --test integration egui_cost -- --ignored --nocapture --test-threads 1
//!
//! It prints the medians and 95th percentiles of: egui's pass on the GPU (shapes + the
//! viewport's composite, which draws inside it), the viewport's own render (its GPU time,
//! `last_render_ms`), the CPU time of tessellation and of `update_buffers` (which runs the
//! viewport's `prepare`, recording its render).
#![allow(clippy::unwrap_used, clippy::expect_used)] // A measurement: a panic is the report.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shadelab::Params;
use shadelab::app::ShadelabApp;

use crate::common;

/// Per-frame timings, in milliseconds.
#[derive(Default, Clone)]
struct Frame {
    egui_gpu: f64,
    tessellate_cpu: f64,
    update_buffers_cpu: f64,
}

/// egui-wgpu with the window's options on the test binary's device, timing each frame.
struct TimedRenderer {
    state: egui_wgpu::RenderState,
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
}

impl TimedRenderer {
    fn new(shared: Arc<Mutex<Shared>>) -> Self {
        let ctx = common::gpu();
        let format = wgpu::TextureFormat::Bgra8Unorm;
        // EGUI_COST_DITHERING=0: eframe's `dithering: false`.
        let dithering = std::env::var("EGUI_COST_DITHERING").map_or(true, |v| v != "0");
        let options = egui_wgpu::RendererOptions { dithering, ..Default::default() };
        let renderer = egui_wgpu::Renderer::new(&ctx.device, format, options);
        let state = egui_wgpu::RenderState {
            adapter: ctx.adapter.clone(),
            available_adapters: vec![ctx.adapter.clone()],
            instance: ctx.instance.clone(),
            device: ctx.device.clone(),
            queue: ctx.queue.clone(),
            target_format: format,
            renderer: Arc::new(egui::mutex::RwLock::new(renderer)),
        };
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
        Self { state, queries, resolve, readback, shared }
    }
}

impl egui_kittest::TestRenderer for TimedRenderer {
    fn setup_eframe(&self, cc: &mut eframe::CreationContext<'_>, frame: &mut eframe::Frame) {
        cc.wgpu_render_state = Some(self.state.clone());
        frame.wgpu_render_state = Some(self.state.clone());
    }

    fn handle_delta(&mut self, delta: &mut egui::TexturesDelta) {
        let mut renderer = self.state.renderer.write();
        for (id, images) in delta.set.drain() {
            for image in images {
                renderer.update_texture(&self.state.device, &self.state.queue, id, &image);
            }
        }
        for id in delta.free.drain() {
            renderer.free_texture(&id);
        }
    }

    fn render(&mut self, ctx: &egui::Context, output: &egui::FullOutput) -> Result<image::RgbaImage, String> {
        let (device, queue) = (&self.state.device, &self.state.queue);
        let size = ctx.content_rect().size() * ctx.pixels_per_point();
        let screen = egui_wgpu::ScreenDescriptor {
            pixels_per_point: ctx.pixels_per_point(),
            size_in_pixels: [size.x.round() as u32, size.y.round() as u32],
        };
        let ([r, g, b, a], read_back) = self.shared.lock().map(|s| (s.clear, s.read_back)).unwrap();
        let clear = wgpu::Color { r: r.into(), g: g.into(), b: b.into(), a: a.into() };
        let t0 = Instant::now();
        let tessellated = ctx.tessellate(output.shapes.clone(), ctx.pixels_per_point());
        let tessellate_cpu = t0.elapsed().as_secs_f64() * 1e3;
        if std::env::var_os("EGUI_COST_AREA").is_some() {
            print_area(&tessellated);
        }
        let mut renderer = self.state.renderer.write();
        let mut encoder = device.create_command_encoder(&Default::default());
        let t1 = Instant::now();
        let user = renderer.update_buffers(device, queue, &mut encoder, &tessellated, &screen);
        let update_buffers_cpu = t1.elapsed().as_secs_f64() * 1e3;
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("egui cost"),
            size: wgpu::Extent3d {
                width: screen.size_in_pixels[0],
                height: screen.size_in_pixels[1],
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.state.target_format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        {
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("egui cost"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &view,
                        resolve_target: None,
                        ops: wgpu::Operations { load: wgpu::LoadOp::Clear(clear), store: wgpu::StoreOp::Store },
                        depth_slice: None,
                    })],
                    timestamp_writes: Some(wgpu::RenderPassTimestampWrites {
                        query_set: &self.queries,
                        beginning_of_pass_write_index: Some(0),
                        end_of_pass_write_index: Some(1),
                    }),
                    ..Default::default()
                })
                .forget_lifetime();
            let shown = shown_primitives(&tessellated);
            if std::env::var_os("EGUI_COST_CLEAR_ONLY").is_none() {
                renderer.render(&mut pass, &shown, &screen);
            }
        }
        let [w, h] = screen.size_in_pixels;
        let image = read_back.then(|| shadelab::gpu::Readback::record(device, &mut encoder, &texture, w, h, 4));
        encoder.resolve_query_set(&self.queries, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, 16);
        queue.submit(user.into_iter().chain(std::iter::once(encoder.finish())));
        self.readback.slice(..).map_async(wgpu::MapMode::Read, |_| {});
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| e.to_string())?;
        let ticks: [u64; 2] = {
            let data = self.readback.slice(..).get_mapped_range().map_err(|e| e.to_string())?;
            bytemuck::pod_read_unaligned(&data[..16])
        };
        self.readback.unmap();
        let egui_gpu = ticks[1].saturating_sub(ticks[0]) as f64 * f64::from(queue.get_timestamp_period()) * 1e-6;
        self.shared.lock().unwrap().frames.push(Frame { egui_gpu, tessellate_cpu, update_buffers_cpu });
        match image {
            Some(image) => image.read(device).map_err(|e| e.to_string()),
            None => Ok(image::RgbaImage::new(1, 1)),
        }
    }
}

/// What the pass draws: everything, or with EGUI_COST_NO_CALLBACKS=1 egui's own shapes only
/// (the viewport's composite, a paint callback, left out: its share is the difference).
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
fn measure(what: &str, frames: usize, by_clear: bool) {
    let (mut h, shared) = window_harness(by_clear);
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
    println!(
        "egui cost, {what} drag, 1280x800, panels {panels}, {} frames, scale {}:",
        t.len(),
        h.state().viewport.scale
    );
    row("egui pass GPU", col(|f| f.egui_gpu));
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
    measure("orbit", frames, by_clear);
    measure("Blinn-Phong exponent", frames, by_clear);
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
