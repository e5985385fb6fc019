//! The time of a live shader edit: from the file's change (the watcher's event for the rename)
//! to the queue finishing the first frame drawn with the new shaders, the status file's
//! `shader_reload_ms`. The end is taken when a poll or submit runs the queue's work-done
//! callback (the window asks for frames every few milliseconds meanwhile), so it is late by at
//! most one of those, never early; nothing waits for the GPU.

use std::sync::{Arc, Mutex, PoisonError};
use std::time::Instant;

type Done = Arc<Mutex<Option<Instant>>>;

/// Where the newest installed shaders are on their way to the screen.
#[derive(Default)]
pub(super) enum ReloadClock {
    #[default]
    Idle,
    /// Installed; no frame drawn with them yet. The change's time.
    Installed(Instant),
    /// A frame with them was recorded into egui's encoder (submitted after `prepare`).
    Recorded(Instant),
    /// That frame was submitted; the queue says when its work is done.
    Submitted(Instant, Done),
}

impl ReloadClock {
    /// New shaders from a change at `since` are installed (a newer change restarts the clock).
    pub(super) fn installed(&mut self, since: Instant) {
        *self = Self::Installed(since);
    }

    /// At a frame's start, after its non-blocking poll (every encoder recorded earlier has been
    /// submitted): the reload's time once its first frame is done.
    pub(super) fn begin_frame(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> Option<f64> {
        match std::mem::take(self) {
            Self::Recorded(since) => {
                let done = Done::default();
                let flag = Arc::clone(&done);
                queue.on_submitted_work_done(move || {
                    *flag.lock().unwrap_or_else(PoisonError::into_inner) = Some(Instant::now());
                });
                // Non-blocking: the frame's work is usually done by now, and this runs the
                // callback at once rather than at the next frame's poll.
                let _ = device.poll(wgpu::PollType::Poll);
                *self = Self::Submitted(since, done);
                self.begin_frame(device, queue)
            }
            Self::Submitted(since, done) => {
                let end = *done.lock().unwrap_or_else(PoisonError::into_inner);
                match end {
                    Some(end) => Some(end.saturating_duration_since(since).as_secs_f64() * 1e3),
                    None => {
                        *self = Self::Submitted(since, done);
                        None
                    }
                }
            }
            other => {
                *self = other;
                None
            }
        }
    }

    /// This frame drew the viewport (its views, or only the composite) with the new shaders.
    pub(super) fn drawn(&mut self) {
        if let Self::Installed(since) = *self {
            *self = Self::Recorded(since);
        }
    }

    /// A reload's first frame is on its way to the screen: the window asks for frames until it
    /// is timed. (Installed alone is not: a hidden viewport would ask for frames forever.)
    pub(super) fn pending(&self) -> bool {
        matches!(self, Self::Recorded(_) | Self::Submitted(..))
    }
}
