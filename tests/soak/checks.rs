//! Painting, the float and memory checks, the trace, and the checks proving themselves.

use super::*;

impl Soak {
    /// Paints a frame (the viewport renders only then); kittest cannot paint a 0×0 window.
    pub(super) fn paint(&mut self) {
        if self.size.x >= 1.0 && self.size.y >= 1.0 {
            let at = self.at();
            self.h.render().unwrap_or_else(|e| panic!("painting failed: {e}; {at}"));
        }
    }

    pub(super) fn check_float(&mut self) {
        let params = self.app().params.clone();
        if let Err(e) = check_finite(&mut self.checker, &params) {
            panic!("not finite: {e}\nparams: {}\n{}", params.to_ron(), self.at());
        }
    }

    /// Resident memory once the GPU has finished and freed what it was done with.
    pub(super) fn sample_rss(&self) -> u64 {
        let _ = self.render_state.device.poll(wgpu::PollType::wait_indefinitely());
        rss_bytes()
    }
}

impl Soak {
    /// `SHADELAB_SOAK_TRACE`: prints each step after which resident memory rose by over 4 MB.
    pub(super) fn trace(&self, step: Step, last_rss: u64) -> u64 {
        let now = rss_bytes();
        if now > last_rss + 4_000_000 {
            let app = self.app();
            println!(
                "trace: step {} {step:?} +{:.1} MB -> {:.1} MB; export {:?} {:?}, UI scale {}, window {:?}, msaa {}",
                self.step,
                (now - last_rss) as f64 / 1e6,
                now as f64 / 1e6,
                app.export.settings.size,
                app.export.settings.custom,
                app.window.ui_scale,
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
    pub(super) fn fill_the_pipeline_cache(&mut self) {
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

    pub(super) fn visit_the_largest_states(&mut self) {
        let mut params = Params::default();
        params.quality.msaa = 4;
        params.scene.object = shadelab::scene::Object::Spheres;
        params.scene.sphere_segments = 512;
        self.size = egui::vec2(1600.0, 1000.0);
        for zoom in [2.5, 1.0] {
            self.h.ctx.set_zoom_factor(zoom);
            self.h.state_mut().window.ui_scale = zoom;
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
                app.export.settings.folder = self.fx.export_ok.display().to_string();
                app.export.settings.size = size;
                let exported = app.export_viewport();
                assert!(exported.is_some(), "the {size:?} export of {preset} failed: {:?}", app.window.status);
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
pub(super) fn planted_bugs_are_caught(soak: &mut Soak) {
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
pub(super) fn general_sphere_growth(mut renderer: Renderer) -> u64 {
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
pub(super) fn general_sphere_draws_keep_memory(soak: &Soak) {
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
