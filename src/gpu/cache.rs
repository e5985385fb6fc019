//! The renderer's caches: meshes, textures and pipelines, each bounded in entries (and in
//! bytes where the size is known), the least recently used evicted first; and the worker
//! thread that compiles specialised pipelines. On a software GPU buffers, textures and each
//! pipeline's JIT code live in the process's own memory, so an unbounded or clear-when-full
//! cache shows directly as resident memory (a 512-segment row of spheres is 22 MB).

use std::collections::{HashMap, HashSet};
use std::hash::Hash;
use std::sync::{Mutex, mpsc};

use super::{Features, PipelineKey, PipelineMode, Renderer, create_pipeline, fit_to_limit, upload_texture};
use crate::error::RenderError;
use crate::mesh::Mesh;
use crate::scene::{Lighting, Object, Params, SceneGeometry, TextureFormat, TextureSource};
use crate::texture;

/// Meshes kept: entries and bytes (vertex + index buffers).
const MESH_LIMIT: (usize, u64) = (8, 48 << 20);
/// Textures kept: entries and bytes (all mip levels).
const TEXTURE_LIMIT: (usize, u64) = (4, 96 << 20);
/// Pipelines kept; their size is not known, so the bound is a count (each scene pipeline may
/// have its probe twin).
const PIPELINE_LIMIT: usize = 24;

/// The id of the 1×1 white texture bound where a scene has none.
pub(super) const WHITE_TEXTURE: u64 = 0;

#[derive(Clone)]
pub(super) struct GpuMesh {
    pub(super) vertices: wgpu::Buffer,
    pub(super) indices: wgpu::Buffer,
    pub(super) count: u32,
}

#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(super) enum MeshKey {
    Shape(Object, u32),
    /// A model file's version: loaded again when the file changes.
    Model(crate::model::Stamp),
    TorusKnot,
}

impl MeshKey {
    fn of(g: &SceneGeometry) -> Result<Self, RenderError> {
        Ok(match &g.object {
            Object::Floor => Self::Shape(Object::Floor, g.floor_subdivisions),
            Object::TorusKnot => Self::TorusKnot,
            Object::Model(path) => Self::Model(crate::model::Stamp::of(path)?),
            o => Self::Shape(o.clone(), g.sphere_segments),
        })
    }
}

#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(super) struct TextureKey(TextureSource, TextureFormat, bool);

/// What became of one request to the worker.
pub(super) enum Outcome<P> {
    Built(P),
    /// Overtaken by a newer request while it waited.
    Skipped,
    /// The compile panicked (a driver bug): the general pipeline keeps drawing.
    Panicked,
}

/// `None`: wgpu rejected the pipeline (its error scope, on the worker, caught it).
type Compiled = (PipelineKey, Outcome<Option<wgpu::RenderPipeline>>);

/// Specialised pipelines compiled on one worker thread, collected when they are done. One
/// long-lived thread rather than one per request: a burst of toggles neither starts several
/// LLVM compiles at once on a 2-core machine nor leaves a malloc arena behind per thread, and
/// a request overtaken by a newer one while it waited is dropped (it is asked for again if
/// the params come back to it).
pub(super) struct Compiler {
    /// Requests to the worker, which starts on the first one.
    jobs: Option<mpsc::Sender<PipelineKey>>,
    done_tx: mpsc::Sender<Compiled>,
    // In a Mutex only so the renderer is Sync (egui's callback resources need it).
    done: Mutex<mpsc::Receiver<Compiled>>,
    pending: HashSet<PipelineKey>,
    /// Requests whose compile panicked: not asked for again (the general pipeline draws).
    failed: HashSet<PipelineKey>,
}

impl Compiler {
    pub(super) fn new() -> Self {
        let (done_tx, done) = mpsc::channel();
        Self { jobs: None, done_tx, done: Mutex::new(done), pending: HashSet::new(), failed: HashSet::new() }
    }
}

/// The worker: compiles the newest request, reports the ones it skipped, and ends when the
/// renderer (the only sender) is dropped. A compile that panics is reported as not built
/// (the general pipeline keeps drawing) and the worker goes on: `compiling()` never stays
/// true for a request that will not come.
fn compile_worker<K, P>(compile: impl Fn(&K) -> P, jobs: mpsc::Receiver<K>, done: mpsc::Sender<(K, Outcome<P>)>) {
    while let Ok(mut key) = jobs.recv() {
        for newer in jobs.try_iter() {
            if done.send((key, Outcome::Skipped)).is_err() {
                return;
            }
            key = newer;
        }
        let outcome = match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| compile(&key))) {
            Ok(p) => Outcome::Built(p),
            Err(_) => Outcome::Panicked,
        };
        if done.send((key, outcome)).is_err() {
            return;
        }
    }
}

/// `create_pipeline` inside a validation error scope, pushed and popped on the calling
/// thread (wgpu's scopes are per thread): the worker's rejected pipeline is reported, not
/// left to the uncaptured-error handler.
fn checked_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layouts: &super::Layouts,
    key: &PipelineKey,
) -> Result<wgpu::RenderPipeline, String> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let pipeline = create_pipeline(device, module, layouts, key);
    match pollster::block_on(scope.pop()) {
        Some(e) => Err(crate::error::chain(&e)),
        None => Ok(pipeline),
    }
}

/// Where the renderer keeps what it built.
pub(super) struct Caches {
    pub(super) pipelines: Lru<PipelineKey, wgpu::RenderPipeline>,
    pub(super) meshes: Lru<MeshKey, GpuMesh>,
    pub(super) textures: Lru<TextureKey, (u64, wgpu::TextureView)>,
    /// The analytic spheres' instance buffers (a few bytes), per object.
    pub(super) spheres: Vec<(Object, wgpu::Buffer, u32)>,
    /// The id the next uploaded texture gets (bind groups are keyed by it).
    next_texture: u64,
}

impl Caches {
    pub(super) fn new() -> Self {
        Self {
            pipelines: Lru::new(PIPELINE_LIMIT, u64::MAX),
            meshes: Lru::new(MESH_LIMIT.0, MESH_LIMIT.1),
            textures: Lru::new(TEXTURE_LIMIT.0, TEXTURE_LIMIT.1),
            spheres: Vec::new(),
            next_texture: WHITE_TEXTURE + 1,
        }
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

    fn pipeline_key(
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
            debug: if probe { super::DebugOutput::Image } else { self.debug_output },
            probe,
            // The probe draws over a false-colour pass probe the image's terms.
            term: if probe { super::TermOutput::Off } else { self.term_output },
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
        let format = super::color_format(params.output.target);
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

    /// Whether the specialised pipeline for `params` is ready (compiled and collected).
    pub fn specialised_ready(&mut self, params: &Params, format: wgpu::TextureFormat, samples: u32) -> bool {
        self.specialised_term_ready(params, format, samples, super::TermOutput::Off)
    }

    /// Whether the specialised pipeline for `params` drawing `term` in false colour is ready.
    pub fn specialised_term_ready(
        &mut self,
        params: &Params,
        format: wgpu::TextureFormat,
        samples: u32,
        term: super::TermOutput,
    ) -> bool {
        self.collect_compiled();
        let key = self.pipeline_key(params, Features::of(params), format, samples, false);
        // The camera is not known here: the analytic pipeline wherever the params want it.
        let analytic = self.sphere_supported && super::sphere::wanted(params);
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

struct Entry<V> {
    value: V,
    bytes: u64,
    last_used: u64,
}

/// A map of at most `max_entries` entries and `max_bytes` bytes; the least recently used
/// entry is evicted first (a cache cleared when full rebuilds its whole working set at once).
pub(super) struct Lru<K, V> {
    entries: HashMap<K, Entry<V>>,
    max_entries: usize,
    max_bytes: u64,
    bytes: u64,
    clock: u64,
}

impl<K: Eq + Hash + Clone, V> Lru<K, V> {
    pub(super) fn new(max_entries: usize, max_bytes: u64) -> Self {
        Self { entries: HashMap::new(), max_entries: max_entries.max(1), max_bytes, bytes: 0, clock: 0 }
    }

    /// The value for `key`, marked as just used.
    pub(super) fn get(&mut self, key: &K) -> Option<&V> {
        self.clock += 1;
        let clock = self.clock;
        self.entries.get_mut(key).map(|e| {
            e.last_used = clock;
            &e.value
        })
    }

    pub(super) fn contains(&self, key: &K) -> bool {
        self.entries.contains_key(key)
    }

    /// Inserts `value` of `bytes`, first evicting the least recently used entries until it
    /// fits. The new entry always stays, even when it alone is over the byte budget.
    pub(super) fn insert(&mut self, key: K, value: V, bytes: u64) {
        if let Some(old) = self.entries.remove(&key) {
            self.bytes -= old.bytes;
        }
        while !self.entries.is_empty()
            && (self.entries.len() >= self.max_entries || self.bytes + bytes > self.max_bytes)
        {
            self.evict_oldest();
        }
        self.clock += 1;
        self.bytes += bytes;
        self.entries.insert(key, Entry { value, bytes, last_used: self.clock });
    }

    fn evict_oldest(&mut self) {
        let oldest = self.entries.iter().min_by_key(|(_, e)| e.last_used).map(|(k, _)| k.clone());
        if let Some(e) = oldest.and_then(|k| self.entries.remove(&k)) {
            self.bytes -= e.bytes;
        }
    }

    #[cfg(test)]
    fn len(&self) -> usize {
        self.entries.len()
    }

    #[cfg(test)]
    fn bytes(&self) -> u64 {
        self.bytes
    }
}

#[cfg(test)]
mod tests {
    use super::{Lru, Outcome, compile_worker};

    #[test]
    fn a_compile_that_panics_is_reported_and_the_worker_goes_on() {
        let (jobs_tx, jobs) = std::sync::mpsc::channel();
        let (done, results) = std::sync::mpsc::channel();
        let worker = std::thread::spawn(move || {
            compile_worker(
                |k: &u32| if *k == 1 { panic!("planted: the driver crashed compiling {k}") } else { k * 10 },
                jobs,
                done,
            )
        });
        jobs_tx.send(1).unwrap();
        let first = results.recv().unwrap();
        assert!(matches!(first, (1, Outcome::Panicked)), "the panic is reported, not lost");
        jobs_tx.send(2).unwrap();
        assert!(matches!(results.recv().unwrap(), (2, Outcome::Built(20))), "the worker survives its panic");
        drop(jobs_tx);
        worker.join().unwrap();
    }

    #[test]
    fn evicts_the_least_recently_used_by_count() {
        let mut c = Lru::new(2, u64::MAX);
        c.insert(1, "a", 1);
        c.insert(2, "b", 1);
        assert_eq!(c.get(&1), Some(&"a"));
        c.insert(3, "c", 1);
        assert!(c.contains(&1) && c.contains(&3) && !c.contains(&2), "2 was the least recently used");
        assert_eq!(c.len(), 2);
    }

    #[test]
    fn evicts_by_bytes_but_keeps_the_newest() {
        let mut c = Lru::new(16, 100);
        c.insert(1, (), 60);
        c.insert(2, (), 30);
        c.insert(3, (), 30);
        assert!(!c.contains(&1) && c.contains(&2) && c.contains(&3));
        assert_eq!(c.bytes(), 60);
        c.insert(4, (), 500);
        assert_eq!((c.len(), c.bytes()), (1, 500), "an entry over the budget alone stays");
        c.insert(4, (), 10);
        assert_eq!((c.len(), c.bytes()), (1, 10), "a replaced entry's bytes are not counted twice");
    }
}
