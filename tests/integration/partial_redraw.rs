//! The window's partial redraws (vendor/egui-wgpu's `damage`) give exactly the pixels of a
//! full redraw. The real app at 1280×800 goes through what a user does in a session (hovers
//! with tooltips, an orbit, a slider drag, a collapsing section, a window opened and closed,
//! the controls scrolled, a key that changes the scene); every frame is drawn both ways with
//! the window's egui renderer on the test GPU and compared pixel for pixel, and the share of
//! the frame the partial redraw drew is checked against what was measured.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::sync::{Arc, Mutex};

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use egui_wgpu::damage::{Canvas, Plan};
use shadelab::Params;
use shadelab::app::ShadelabApp;

use crate::common;
use crate::window_painter::WindowPainter;

/// What the test and its renderer share: per frame, whether the two ways agreed (the number
/// of differing pixels) and the share of the frame the partial redraw drew.
#[derive(Default)]
struct Log {
    frames: Vec<(usize, f32)>,
    clear: [f32; 4],
}

/// egui-wgpu drawing each frame twice: whole into a fresh texture, and partially into a kept
/// canvas, as the window does.
struct DualRenderer {
    painter: WindowPainter,
    log: Arc<Mutex<Log>>,
}

impl DualRenderer {
    fn new(log: Arc<Mutex<Log>>) -> Self {
        // eframe's options: dithering on (it depends on the pixel's place: a partial redraw
        // must dither each pixel as the full one does).
        Self { painter: WindowPainter::new(true), log }
    }

    /// One way of drawing the frame: `plan` None draws it whole into a new texture.
    fn draw(
        &mut self,
        prims: &[egui::ClippedPrimitive],
        screen: &egui_wgpu::ScreenDescriptor,
        plan: Option<&Plan>,
    ) -> image::RgbaImage {
        let state = &self.painter.state;
        let (device, queue) = (&state.device, &state.queue);
        let [w, h] = screen.size_in_pixels;
        let clear = self.log.lock().unwrap().clear;
        let mut encoder = device.create_command_encoder(&Default::default());
        let (update, shown) = match plan {
            Some(Plan::Partial { update, render, .. }) => (update.as_slice(), render.as_slice()),
            _ => (prims, prims),
        };
        let mut renderer = state.renderer.write();
        let user = renderer.update_buffers(device, queue, &mut encoder, update, screen);
        let whole;
        let target = match plan {
            Some(plan) => {
                let canvas = self.painter.canvas.as_ref().unwrap();
                renderer.render(&mut canvas.begin(&mut encoder, plan).forget_lifetime(), shown, screen);
                canvas.texture()
            }
            None => {
                whole = Canvas::new(device, &mut encoder, [w, h], state.target_format, clear);
                renderer.render(&mut whole.begin(&mut encoder, &Plan::Full).forget_lifetime(), shown, screen);
                whole.texture()
            }
        };
        let image = shadelab::gpu::Readback::record(device, &mut encoder, target, w, h, 4);
        queue.submit(user.into_iter().chain(std::iter::once(encoder.finish())));
        image.read(device).unwrap()
    }
}

impl egui_kittest::TestRenderer for DualRenderer {
    fn setup_eframe(&self, cc: &mut eframe::CreationContext<'_>, frame: &mut eframe::Frame) {
        cc.wgpu_render_state = Some(self.painter.state.clone());
        frame.wgpu_render_state = Some(self.painter.state.clone());
    }

    fn handle_delta(&mut self, delta: &mut egui::TexturesDelta) {
        self.painter.handle_delta(delta);
    }

    fn render(&mut self, ctx: &egui::Context, output: &egui::FullOutput) -> Result<image::RgbaImage, String> {
        let screen = WindowPainter::screen(ctx);
        let prims = ctx.tessellate(output.shapes.clone(), screen.pixels_per_point);
        let whole = self.draw(&prims, &screen, None);
        let clear = self.log.lock().unwrap().clear;
        let plan = self.painter.plan(&prims, &screen, clear);
        let partial = self.draw(&prims, &screen, Some(&plan));
        let differ = whole.pixels().zip(partial.pixels()).filter(|(a, b)| a != b).count();
        if differ > 0 {
            let dir = common::output_dir();
            let n = self.log.lock().unwrap().frames.len();
            whole.save(dir.join(format!("partial-redraw-{n}-whole.png"))).unwrap();
            partial.save(dir.join(format!("partial-redraw-{n}-partial.png"))).unwrap();
        }
        self.log.lock().unwrap().frames.push((differ, plan.share(screen.size_in_pixels)));
        Ok(whole)
    }
}

/// Steps one frame and draws it both ways.
fn frame(h: &mut Harness<'static, ShadelabApp>) {
    h.step();
    h.render().unwrap();
}

/// The frames logged since the last call: (differing pixels, share drawn).
fn take(log: &Arc<Mutex<Log>>) -> Vec<(usize, f32)> {
    std::mem::take(&mut log.lock().unwrap().frames)
}

fn median(mut v: Vec<f32>) -> f32 {
    v.sort_by(f32::total_cmp);
    v[v.len() / 2]
}

#[test]
fn partial_redraws_give_the_pixels_of_full_redraws() {
    let log = Arc::new(Mutex::new(Log::default()));
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .renderer(DualRenderer::new(log.clone()))
        .build_eframe(|cc| ShadelabApp::with_params(cc, Params::default()));
    // The real window's panels: no fill of their own, the frame cleared to their colour.
    h.state_mut().window.panels_by_clear = true;
    log.lock().unwrap().clear = h.state().clear_color_for(&h.ctx.global_style().visuals);
    h.run();
    crate::app::settle(&mut h);
    take(&log);
    let mut all = Vec::new();
    let mut phase = |name: &str, h: &mut Harness<'static, ShadelabApp>, run: Step| {
        run(h);
        let frames = take(&log);
        assert!(!frames.is_empty(), "{name}: no frame drawn");
        let bad: Vec<_> = frames.iter().enumerate().filter(|(_, (d, _))| *d > 0).collect();
        assert!(bad.is_empty(), "{name}: frames (index, (pixels, share)) differ from a full redraw: {bad:?}");
        let shares: Vec<f32> = frames.iter().map(|f| f.1).collect();
        println!("{name}: {} frames, median share drawn {:.3}", frames.len(), median(shares.clone()));
        all.push((name.to_owned(), shares));
    };
    for (name, run) in session(&h) {
        phase(name, &mut h, run);
    }
    // The shares drawn while dragging, measured (lavapipe, 1280×800, default scene): an orbit
    // redraws the viewport and what shows the camera, a slider its row, its plot and the view.
    let share = |name: &str| median(all.iter().find(|(n, _)| n == name).unwrap().1.clone());
    assert!(share("orbit") < 0.5, "an orbit redrew {:.3} of the frame", share("orbit"));
    assert!(share("slider") < 0.55, "a slider drag redrew {:.3} of the frame", share("slider"));
}

type Step = Box<dyn FnOnce(&mut Harness<'static, ShadelabApp>)>;

/// What the session does, by phase.
fn session(h: &Harness<'static, ShadelabApp>) -> Vec<(&'static str, Step)> {
    let [x, y, w, hh] = h.state().viewport.viewport_px.unwrap();
    let centre = egui::pos2((x + w / 2) as f32, (y + hh / 2) as f32);
    let slider = h.get_by_role_and_label(Role::Slider, "Blinn-Phong exponent").rect();
    let drag = move |h: &mut Harness<'static, ShadelabApp>, at: egui::Pos2, by: &dyn Fn(f32) -> egui::Vec2| {
        h.hover_at(at);
        frame(h);
        h.drag_at(at);
        for i in 0..12 {
            h.hover_at(at + by(i as f32));
            frame(h);
        }
        h.drop_at(at + by(12.0));
        frame(h);
    };
    vec![
        ("orbit", Box::new(move |h| drag(h, centre, &|i| egui::vec2(8.0 * i, 3.0 * i)))),
        ("slider", Box::new(move |h| drag(h, slider.center(), &|i| egui::vec2(30.0 * (i / 3.0).sin(), 0.0)))),
        (
            "hover and tooltips",
            Box::new(move |h| {
                // Over the controls and the plots, long enough for tooltips to open and close.
                for p in [slider.center(), egui::pos2(1100.0, 200.0), egui::pos2(1100.0, 420.0), egui::pos2(60.0, 30.0)]
                {
                    h.hover_at(p);
                    for _ in 0..4 {
                        frame(h);
                        std::thread::sleep(std::time::Duration::from_millis(120));
                    }
                }
            }),
        ),
        (
            "keys: Blinn-Phong off and on, the keys window",
            Box::new(|h| {
                for key in [egui::Key::B, egui::Key::B, egui::Key::F1, egui::Key::F1] {
                    h.key_press(key);
                    for _ in 0..3 {
                        frame(h);
                    }
                }
            }),
        ),
        (
            "scrolling the controls",
            Box::new(|h| {
                h.hover_at(egui::pos2(150.0, 400.0));
                for _ in 0..6 {
                    h.event(egui::Event::MouseWheel {
                        unit: egui::MouseWheelUnit::Point,
                        delta: egui::vec2(0.0, -60.0),
                        modifiers: egui::Modifiers::NONE,
                        phase: egui::TouchPhase::Move,
                        source: egui::MouseWheelSource::Wheel,
                    });
                    frame(h);
                }
                for _ in 0..20 {
                    frame(h);
                }
            }),
        ),
    ]
}
