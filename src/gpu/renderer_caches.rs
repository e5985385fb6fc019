//! How the renderer uses its caches: pipelines compiled on demand (or on the worker thread,
//! swapped in when ready), meshes, textures and the analytic spheres' instance buffers
//! uploaded on first use. Apart from the caches' types (`cache.rs`) so those stay below the
//! renderer.

use std::sync::mpsc;

use super::cache::{MeshKey, Outcome, TextureKey, compile_worker};
use super::error::RenderError;
use super::geometry::GpuMesh;
use super::pipeline::{Layouts, create_pipeline};
use super::pipeline_key::PipelineKey;
use super::renderer::Renderer;
use super::specialise::{DebugOutput, Features, PipelineMode, TermOutput};
use super::sphere;
use super::upload::{fit_to_limit, upload_texture};
use super::view::View;
use crate::mesh::Mesh;
use crate::scene::{Lighting, Params, SceneGeometry, TextureFormat};
use crate::texture;

/// `create_pipeline` inside a validation error scope, pushed and popped on the calling
/// thread (wgpu's scopes are per thread): the worker's rejected pipeline is reported, not
/// left to the uncaptured-error handler.
pub(super) fn checked_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layouts: &Layouts,
    key: &PipelineKey,
) -> Result<wgpu::RenderPipeline, String> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let pipeline = create_pipeline(device, module, layouts, key);
    match pollster::block_on(scope.pop()) {
        Some(e) => Err(crate::error::chain(&e)),
        None => Ok(pipeline),
    }
}

impl Renderer {
    /// Moves pipelines the worker finished into the cache.
    fn collect_compiled(&mut self) {
        let done: Vec<_> = match self.compiler.done.lock() {
            Ok(rx) => rx.try_iter().collect(),
            Err(_) => Vec::new(),
        };
        for (key, pipeline) in done {
            self.compiler.pending.remove(&key);
            match pipeline {
                Outcome::Built(Some(p)) => self.caches.pipelines.insert(key, p, 0),
                // Asked for again if the params come back to it.
                Outcome::Skipped => {}
                Outcome::Built(None) | Outcome::Panicked => {
                    self.compiler.failed.insert(key);
                }
            }
        }
    }

    pub(super) fn pipeline_key(
        &self,
        params: &Params,
        features: Features,
        format: wgpu::TextureFormat,
        samples: u32,
        probe: bool,
    ) -> PipelineKey {
        let q = &params.quality;
        PipelineKey {
            features,
            per_vertex: q.lighting == Lighting::PerVertex,
            fast_pow: q.fast_pow,
            format,
            samples,
            flat: false,
            // The probe reads the image's terms, whatever a float render writes.
            debug: if probe { DebugOutput::Image } else { self.debug_output },
            probe,
            // The probe draws over a false-colour pass probe the image's terms.
            term: if probe { TermOutput::Off } else { self.term_output },
            analytic: self.analytic,
        }
    }

    /// The cached pipeline for `key`, compiled here if it is not.
    fn get_or_compile(&mut self, key: PipelineKey) -> wgpu::RenderPipeline {
        if let Some(p) = self.caches.pipelines.get(&key) {
            return p.clone();
        }
        let p = create_pipeline(&self.device, &self.module, &self.layouts, &key);
        self.caches.pipelines.insert(key, p.clone(), 0);
        p
    }

    /// Builds the general pipeline of the default scene's target in an error scope: a user's
    /// module naga accepts may still not fit the layouts (a changed binding). The message is
    /// wgpu's.
    pub(super) fn check_general_pipeline(&mut self) -> Result<(), String> {
        let params = Params::default();
        let format = super::targets::color_format(params.output.target);
        let key = self.pipeline_key(&params, Features::general(), format, params.quality.msaa, false);
        let p = checked_pipeline(&self.device, &self.module, &self.layouts, &key)?;
        self.caches.pipelines.insert(key, p, 0);
        Ok(())
    }

    /// Asks the worker for `key`'s pipeline unless it is already asked for; without a worker
    /// thread it is compiled here.
    fn request(&mut self, key: PipelineKey) {
        if self.compiler.failed.contains(&key) || !self.compiler.pending.insert(key) {
            return;
        }
        if self.compiler.jobs.is_none() {
            let (tx, rx) = mpsc::channel();
            let (device, module, layouts) = (self.device.clone(), self.module.clone(), self.layouts.clone());
            let done = self.compiler.done_tx.clone();
            let spawned = std::thread::Builder::new()
                .name("shadelab shader compiler".into())
                .spawn(move || compile_worker(|key| checked_pipeline(&device, &module, &layouts, key).ok(), rx, done));
            self.compiler.jobs = spawned.ok().map(|_| tx);
        }
        let sent = self.compiler.jobs.as_ref().is_some_and(|jobs| jobs.send(key).is_ok());
        if !sent {
            self.compiler.pending.remove(&key);
            self.get_or_compile(key);
        }
    }

    /// The pipeline for `params` under the current mode (or its probe twin), and whether it
    /// is specialised.
    pub(super) fn pipeline(
        &mut self,
        params: &Params,
        format: wgpu::TextureFormat,
        samples: u32,
        probe: bool,
    ) -> (wgpu::RenderPipeline, bool) {
        self.collect_compiled();
        let specialised = self.pipeline_key(params, Features::of(params), format, samples, probe);
        let general = self.pipeline_key(params, Features::general(), format, samples, probe);
        self.wanted_key = Some(match self.mode {
            PipelineMode::General => general,
            PipelineMode::Flat if !probe => PipelineKey { flat: true, ..specialised },
            _ => specialised,
        });
        match self.mode {
            PipelineMode::Specialised => (self.get_or_compile(specialised), true),
            PipelineMode::General => (self.get_or_compile(general), false),
            // The probe of a flat draw probes the specialised shading under the same geometry.
            PipelineMode::Flat if probe => (self.get_or_compile(specialised), true),
            PipelineMode::Flat => (self.get_or_compile(PipelineKey { flat: true, ..specialised }), true),
            PipelineMode::Async => {
                if let Some(p) = self.caches.pipelines.get(&specialised) {
                    return (p.clone(), true);
                }
                self.request(specialised);
                (self.get_or_compile(general), false)
            }
        }
    }

    /// Whether a specialised pipeline is still being compiled (the window then asks for
    /// another frame to swap it in).
    pub fn compiling(&self) -> bool {
        !self.compiler.pending.is_empty()
    }

    /// Whether the specialised pipeline for `params` drawing `term` in false colour is ready.
    pub fn specialised_term_ready(
        &mut self,
        params: &Params,
        format: wgpu::TextureFormat,
        samples: u32,
        term: TermOutput,
    ) -> bool {
        self.collect_compiled();
        let key = self.pipeline_key(params, Features::of(params), format, samples, false);
        // The camera is not known here: the analytic pipeline wherever the params want it.
        let analytic = self.sphere_supported && sphere::wanted(params);
        self.caches.pipelines.contains(&PipelineKey { term, analytic, ..key })
    }

    /// The scene's mesh, uploaded on first use; a model is read from its file (through
    /// `model::load`'s cache, which the window fills on a worker before it switches).
    pub(super) fn ensure_mesh(&mut self, geometry: &SceneGeometry) -> Result<GpuMesh, RenderError> {
        use wgpu::util::DeviceExt;
        let key = MeshKey::of(geometry)?;
        if let Some(mesh) = self.caches.meshes.get(&key) {
            return Ok(mesh.clone());
        }
        let model = crate::model::for_object(&geometry.object)?;
        let built;
        let mesh: &Mesh = match &model {
            Some(m) => m,
            None => {
                built = Mesh::for_scene(geometry);
                &built
            }
        };
        let buffer = |label, contents: &[u8], usage| {
            self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents, usage })
        };
        let vertices = buffer("shadelab vertices", bytemuck::cast_slice(&mesh.vertices), wgpu::BufferUsages::VERTEX);
        let indices = buffer("shadelab indices", bytemuck::cast_slice(&mesh.indices), wgpu::BufferUsages::INDEX);
        let bytes = vertices.size() + indices.size();
        let gpu = GpuMesh { vertices, indices, count: mesh.indices.len() as u32 };
        self.caches.meshes.insert(key, gpu.clone(), bytes);
        Ok(gpu)
    }

    /// The scene's texture and its id, uploaded on first use.
    pub(super) fn ensure_texture(&mut self, params: &Params) -> Result<Option<(u64, wgpu::TextureView)>, RenderError> {
        let Some(source) = &params.texture.source else { return Ok(None) };
        let t = &params.texture;
        let key = TextureKey(source.clone(), t.format, texture::mips_in_linear_light(t.format, t.decode));
        self.ensure_image(key).map(Some)
    }

    /// The scene's specular map and its id, uploaded on first use. A map is data: a Unorm
    /// map's mips average the stored values, an sRGB one's (the mistake) the decoded values,
    /// as the hardware would. It shares the textures' cache (same key, same texels).
    pub(super) fn ensure_specular_map(
        &mut self,
        params: &Params,
    ) -> Result<Option<(u64, wgpu::TextureView)>, RenderError> {
        let Some(source) = &params.specular_map.source else { return Ok(None) };
        let format = params.specular_map.format;
        self.ensure_image(TextureKey(source.clone(), format, format == TextureFormat::Srgb)).map(Some)
    }

    fn ensure_image(&mut self, key: TextureKey) -> Result<(u64, wgpu::TextureView), RenderError> {
        let (source, format) = (&key.0, key.1);
        if let Some(cached) = self.caches.textures.get(&key) {
            return Ok(cached.clone());
        }
        let image = texture::load(source)?;
        let image = fit_to_limit(image, self.device.limits().max_texture_dimension_2d);
        let levels = texture::mip_chain(&image, key.2);
        let bytes = levels.iter().map(|l| l.as_raw().len() as u64).sum();
        let view = upload_texture(&self.device, &self.queue, &levels, format);
        let id = self.caches.next_texture;
        self.caches.next_texture += 1;
        self.caches.textures.insert(key, (id, view.clone()), bytes);
        Ok((id, view))
    }
}

impl Renderer {
    /// The instance buffer and sphere count when the analytic sphere draws `view`; `None`
    /// where the mesh does: not wanted, a shader set without `sphere.wgsl`, the flat
    /// benchmark pipeline, or a camera at a sphere.
    pub(super) fn analytic_instances(&mut self, view: &View<'_>) -> Option<(wgpu::Buffer, u32)> {
        use wgpu::util::DeviceExt;
        let object = &view.params.scene.object;
        let spheres = sphere::spheres(object)?;
        let drawn = self.sphere_supported
            && sphere::wanted(view.params)
            && self.mode != PipelineMode::Flat
            && sphere::in_front(view.camera, &spheres);
        if !drawn {
            return None;
        }
        if let Some((_, buffer, n)) = self.caches.spheres.iter().find(|(o, _, _)| o == object) {
            return Some((buffer.clone(), *n));
        }
        let data: Vec<[f32; 4]> = spheres.iter().map(|s| s.map(|x| x as f32)).collect();
        let buffer = self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("shadelab spheres"),
            contents: bytemuck::cast_slice(&data),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let n = data.len() as u32;
        self.caches.spheres.push((object.clone(), buffer.clone(), n));
        Some((buffer, n))
    }
}
