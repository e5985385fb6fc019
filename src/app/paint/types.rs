//! What the viewport's GPU side reports and is asked to do: probe results, jobs, the frame's report.

use crate::app::pace::FramePace;
use crate::gpu::{GpuProbe, TermOutput};
use crate::scene::Params;
use bytemuck::{Pod, Zeroable};
use std::sync::{Arc, Mutex};

/// The most views the window compares (A–D).
pub const MAX_VIEWS: usize = 4;
/// The view slot of the lecturer's console's thumbnail of the next step (after the views).
pub const THUMBNAIL_SLOT: usize = MAX_VIEWS;

/// Side of the tiles an export is rendered in. Untiled, a 3840×2160 export with MSAA 4 needs
/// 300 MB of targets for one frame, and the allocator keeps much of it after each new size;
/// in tiles every export reuses the same few targets (tiling is exact: tests/integration/tiling.rs).
pub const EXPORT_TILE: u32 = 1024;

/// What the viewport tells the app after each render.
#[derive(Debug, Clone, Default)]
pub struct ViewportReport {
    /// The GPU time of a recent viewport render in milliseconds, read back a frame or two
    /// after it was drawn (see `clock`).
    pub last_render_ms: Option<f64>,
    /// How `last_render_ms` is measured: "GPU timestamps", or CPU time to work done where
    /// the device has no timestamp queries.
    pub clock: &'static str,
    /// A render's time is still on its way back (the app paints once more to collect it).
    pub timing_pending: bool,
    /// CPU time of the viewport's part of egui's `prepare` over the last frames that had
    /// one: recording (and, before, waiting); the status file's `prepare_ms_p50`.
    pub prepare: FramePace,
    /// Renders so far (a test sees that idle frames render nothing).
    pub renders: u64,
    /// The last render error (e.g. a texture file that vanished); the last image stays.
    pub error: Option<String>,
    /// A specialised shader is compiling; the general one draws meanwhile.
    pub compiling: bool,
    /// The last render used the specialised shader.
    pub specialised: bool,
    /// The size each view was asked for in the last frame that drew the viewport, by slot
    /// (compared views drop resolution together while dragging).
    pub sizes: Vec<(usize, [u32; 2])>,
    /// The pixel inspector's latest GPU probes, by view slot (kept until newer ones arrive).
    pub probes: [Option<ProbeResult>; MAX_VIEWS],
    /// Probes are on their way back (the app paints once more to collect them).
    pub probes_pending: bool,
    /// False colour: the largest value seen over the views, and a readback still on its way.
    pub term_max: Option<f32>,
    pub term_pending: bool,
    /// Live shader edits: the time from each file change to its first frame done, over the
    /// last ones (the status file's `shader_reload_ms_p50`), and how many were timed.
    pub shader_reload: FramePace,
    pub shader_reloads: u64,
    /// A reload's first frame is drawn but not yet timed (the app paints once more).
    pub reload_pending: bool,
}

pub type SharedReport = Arc<Mutex<ViewportReport>>;

/// One view's probes as the GPU answered them.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeResult {
    /// The size of the image the probes were taken in.
    pub size: [u32; 2],
    pub probes: Vec<GpuProbe>,
}

/// One view to bring up to date in a frame: these params (with the shared camera) at this
/// size, into view slot `slot` (as the image, or one term in false colour).
#[derive(Clone, PartialEq)]
pub struct Job {
    pub slot: usize,
    pub params: Params,
    pub size: [u32; 2],
    /// Pixels of the target the inspector probes (drawn in the same pass).
    pub inspect: Vec<[u32; 2]>,
    pub term: TermOutput,
}

/// Where a part's image sits on egui's surface and how the surface encodes
/// (`composite.wgsl`'s `Composite`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(super) struct CompositeUniform {
    pub(super) origin: [f32; 2],
    pub(super) scale: f32,
    pub(super) surface_srgb: f32,
}

pub(super) fn uniform_buffer(device: &wgpu::Device, size: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("shadelab composite"),
        size: size as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}
