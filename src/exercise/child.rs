//! A check's child process, run to its end or killed at its budget: a software rasteriser
//! cannot be interrupted, and a student's loop may never end. `exercise check` waits on it;
//! the window runs it on a thread of its own.

use std::io::Read;
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// What a child process left: its exit (`None`: killed at its limit or when cancelled),
/// stdout and stderr.
#[derive(Debug, Clone)]
pub struct ChildOutput {
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

/// Starts `command` with its stdin closed and its output piped, for [`wait_child`].
pub fn spawn_child(mut command: Command) -> std::io::Result<Child> {
    command.stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn()
}

/// Reads `child`'s output until it ends, `limit` (from now) passes or `cancel` is set; a
/// child still running then is killed.
pub fn wait_child(mut child: Child, limit: Duration, cancel: &AtomicBool) -> ChildOutput {
    let start = Instant::now();
    let pipe = |p: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut s = String::new();
            if let Some(mut p) = p {
                let _ = p.read_to_string(&mut s);
            }
            s
        })
    };
    // Read on threads: a child blocked on a full pipe would look endless.
    let out = pipe(child.stdout.take().map(|p| Box::new(p) as Box<dyn Read + Send>));
    let err = pipe(child.stderr.take().map(|p| Box::new(p) as Box<dyn Read + Send>));
    let code = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status.code().or(Some(-1)),
            Ok(None) if start.elapsed() < limit && !cancel.load(Ordering::Relaxed) => {
                std::thread::sleep(Duration::from_millis(10));
            }
            _ => {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
        }
    };
    ChildOutput { code, stdout: out.join().unwrap_or_default(), stderr: err.join().unwrap_or_default() }
}
