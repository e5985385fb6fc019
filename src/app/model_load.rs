//! Loading a model in the window: typed in the Scene section's path field or dropped on the
//! window. The file is read and checked on a worker thread (the frame never waits); the
//! scene switches to it only once it loaded, so a bad file changes nothing but the status
//! line. The renderer then finds it in `model::load`'s cache.

use std::path::PathBuf;
use std::sync::mpsc;

use crate::model::ModelError;

/// The model path field and the load in flight.
#[derive(Default)]
pub struct ModelLoad {
    /// The Scene section's path field.
    pub field: String,
    pub(super) pending: Option<(PathBuf, mpsc::Receiver<Result<usize, ModelError>>)>,
}

impl ModelLoad {
    /// Whether a model is being loaded (the window keeps polling for it).
    pub fn pending(&self) -> bool {
        self.pending.is_some()
    }
}
