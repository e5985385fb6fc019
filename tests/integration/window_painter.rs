//! What the window's painter (eframe's egui-wgpu) does around egui's renderer, for the tests
//! that draw the app as the window does: egui-wgpu with eframe's options on the test binary's
//! device, the frame's texture updates, and the partial redraw's plan with its kept canvas.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::sync::Arc;

use egui_wgpu::damage::{Canvas, Damage, Plan, TextureRegion};

use crate::common;

pub struct WindowPainter {
    pub state: egui_wgpu::RenderState,
    damage: Damage,
    /// The partial redraw's kept frame.
    pub canvas: Option<Canvas>,
    /// The texture updates since the last plan (`None`: a texture was replaced whole).
    textures: Option<Vec<TextureRegion>>,
}

impl WindowPainter {
    /// eframe's renderer options (hardware filtering), `dithering` as given (eframe: on), into
    /// a Bgra8Unorm target like the window's surface.
    pub fn new(dithering: bool) -> Self {
        let ctx = common::gpu();
        let format = wgpu::TextureFormat::Bgra8Unorm;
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
        Self { state, damage: Damage::default(), canvas: None, textures: None }
    }

    /// The frame's size and scale.
    pub fn screen(ctx: &egui::Context) -> egui_wgpu::ScreenDescriptor {
        let ppp = ctx.pixels_per_point();
        let size = ctx.content_rect().size() * ppp;
        egui_wgpu::ScreenDescriptor {
            pixels_per_point: ppp,
            size_in_pixels: [size.x.round() as u32, size.y.round() as u32],
        }
    }

    /// Applies the frame's texture updates, noting what they change for the next plan.
    pub fn handle_delta(&mut self, delta: &mut egui::TexturesDelta) {
        let mut renderer = self.state.renderer.write();
        let size_of = |id| renderer.texture(&id).and_then(|t| t.texture.as_ref()).map(|t| [t.width(), t.height()]);
        let regions = egui_wgpu::damage::texture_regions(delta, size_of);
        self.textures = self.textures.take().zip(regions).map(|(mut before, now)| {
            before.extend(now);
            before
        });
        for (id, images) in delta.set.drain() {
            for image in images {
                renderer.update_texture(&self.state.device, &self.state.queue, id, &image);
            }
        }
        for id in delta.free.drain() {
            renderer.free_texture(&id);
        }
    }

    /// The partial redraw's plan for this frame, as the window makes it: whole the first time,
    /// for a new size or clear colour, or after a texture was replaced.
    pub fn plan(
        &mut self,
        prims: &[egui::ClippedPrimitive],
        screen: &egui_wgpu::ScreenDescriptor,
        clear: [f32; 4],
    ) -> Plan {
        let (device, queue, format) = (&self.state.device, &self.state.queue, self.state.target_format);
        let fits = self.canvas.as_ref().is_some_and(|c| c.fits(screen.size_in_pixels, format, clear));
        if !fits {
            let mut encoder = device.create_command_encoder(&Default::default());
            self.canvas = Some(Canvas::new(device, &mut encoder, screen.size_in_pixels, format, clear));
            queue.submit([encoder.finish()]);
        }
        let regions = self.textures.replace(Vec::new());
        let full = !fits || regions.is_none();
        self.damage.plan(prims, screen.size_in_pixels, screen.pixels_per_point, full, &regions.unwrap_or_default())
    }
}
