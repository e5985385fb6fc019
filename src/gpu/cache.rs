//! The renderer's caches: meshes, textures and pipelines, each bounded in entries (and in
//! bytes where the size is known), the least recently used evicted first; and the worker
//! thread that compiles specialised pipelines. On a software GPU buffers, textures and each
//! pipeline's JIT code live in the process's own memory, so an unbounded or clear-when-full
//! cache shows directly as resident memory (a 512-segment row of spheres is 22 MB).

use std::collections::{HashMap, HashSet};
use std::hash::Hash;
use std::sync::{Mutex, mpsc};

use super::error::RenderError;
use super::geometry::GpuMesh;
use super::pipeline_key::PipelineKey;
use crate::scene::{Object, SceneGeometry, TextureFormat, TextureSource};

/// Meshes kept: entries and bytes (vertex + index buffers).
const MESH_LIMIT: (usize, u64) = (8, 48 << 20);
/// Textures kept: entries and bytes (all mip levels).
const TEXTURE_LIMIT: (usize, u64) = (4, 96 << 20);
/// Pipelines kept; their size is not known, so the bound is a count (each scene pipeline may
/// have its probe twin).
const PIPELINE_LIMIT: usize = 24;

/// The id of the 1×1 white texture bound where a scene has none.
pub(super) const WHITE_TEXTURE: u64 = 0;

#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(super) enum MeshKey {
    Shape(Object, u32),
    /// A model file's version: loaded again when the file changes.
    Model(crate::model::Stamp),
    TorusKnot,
}

impl MeshKey {
    pub(super) fn of(g: &SceneGeometry) -> Result<Self, RenderError> {
        Ok(match &g.object {
            Object::Floor => Self::Shape(Object::Floor, g.floor_subdivisions),
            Object::TorusKnot => Self::TorusKnot,
            Object::Model(path) => Self::Model(crate::model::Stamp::of(path)?),
            o => Self::Shape(o.clone(), g.sphere_segments),
        })
    }
}

#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(super) struct TextureKey(pub(super) TextureSource, pub(super) TextureFormat, pub(super) bool);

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
    pub(super) jobs: Option<mpsc::Sender<PipelineKey>>,
    pub(super) done_tx: mpsc::Sender<Compiled>,
    // In a Mutex only so the renderer is Sync (egui's callback resources need it).
    pub(super) done: Mutex<mpsc::Receiver<Compiled>>,
    pub(super) pending: HashSet<PipelineKey>,
    /// Requests whose compile panicked: not asked for again (the general pipeline draws).
    pub(super) failed: HashSet<PipelineKey>,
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
pub(super) fn compile_worker<K, P>(
    compile: impl Fn(&K) -> P,
    jobs: mpsc::Receiver<K>,
    done: mpsc::Sender<(K, Outcome<P>)>,
) {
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

/// Where the renderer keeps what it built.
pub(super) struct Caches {
    pub(super) pipelines: Lru<PipelineKey, wgpu::RenderPipeline>,
    pub(super) meshes: Lru<MeshKey, GpuMesh>,
    pub(super) textures: Lru<TextureKey, (u64, wgpu::TextureView)>,
    /// The analytic spheres' instance buffers (a few bytes), per object.
    pub(super) spheres: Vec<(Object, wgpu::Buffer, u32)>,
    /// The id the next uploaded texture gets (bind groups are keyed by it).
    pub(super) next_texture: u64,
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

    pub(super) fn clear(&mut self) {
        self.entries.clear();
        self.bytes = 0;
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
