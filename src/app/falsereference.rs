//! "Error vs f64": the f64 reference (`reference::render`) of the current view, computed on a
//! background thread once the view has stopped changing (never during a drag), uploaded, and
//! shown as |GPU − reference| in 8-bit codes through the difference map. A result for a view
//! that changed meanwhile is dropped; one computation at a time.

use std::sync::{Arc, mpsc};

use image::RgbaImage;

use crate::scene::Params;

type Key = (Params, [u32; 2]);

/// The reference of the current view: on its way, or ready with its generation (the viewport
/// uploads a new generation once).
#[derive(Default)]
pub struct ReferenceWorker {
    pending: Option<(Key, mpsc::Receiver<Result<RgbaImage, String>>)>,
    ready: Option<(Key, Arc<RgbaImage>, u64)>,
    generation: u64,
    /// The last failure, for the legend.
    pub error: Option<String>,
    /// The window waits for a reference on its way this frame (it paints again to collect it).
    pub waiting: bool,
}

impl ReferenceWorker {
    /// Brings the reference up to date with `params` at `size`: collects a finished one,
    /// starts one when `settled` and none is current or on its way. Returns whether one is
    /// on its way (the app polls for it).
    pub fn update(&mut self, params: &Params, size: [u32; 2], settled: bool) -> bool {
        let current = |k: &Key| k.0 == *params && k.1 == size;
        if let Some((key, rx)) = &self.pending {
            match rx.try_recv() {
                Ok(result) => {
                    if current(key) {
                        self.generation += 1;
                        match result {
                            Ok(image) => self.ready = Some((key.clone(), Arc::new(image), self.generation)),
                            Err(e) => self.error = Some(e),
                        }
                    }
                    self.pending = None;
                }
                Err(mpsc::TryRecvError::Empty) => return true,
                Err(mpsc::TryRecvError::Disconnected) => self.pending = None,
            }
        }
        if self.ready.as_ref().is_some_and(|(k, _, _)| current(k)) || !settled {
            return false;
        }
        let (tx, rx) = mpsc::channel();
        let job = params.clone();
        let spawned = std::thread::Builder::new().name("shadelab f64 reference".into()).spawn(move || {
            let image = crate::reference::render(&job, size[0], size[1], crate::reference::Sampling::Centre)
                .map(|r| r.to_rgba())
                .map_err(|e| crate::error::chain(&e));
            // The window may have closed meanwhile: nobody to tell.
            let _ = tx.send(image);
        });
        match spawned {
            Ok(_) => {
                self.pending = Some(((params.clone(), size), rx));
                self.error = None;
                true
            }
            Err(e) => {
                self.error = Some(format!("the reference thread did not start: {e}"));
                false
            }
        }
    }

    /// The reference of `params` at `size` if it is ready, with its generation.
    pub fn current(&self, params: &Params, size: [u32; 2]) -> Option<(Arc<RgbaImage>, u64)> {
        let (k, image, generation) = self.ready.as_ref()?;
        (k.0 == *params && k.1 == size).then(|| (Arc::clone(image), *generation))
    }
}
