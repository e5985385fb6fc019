//! `bench --preset NAME --window --present software`: the frame is rendered through the one
//! render path into an offscreen target, copied into a mappable buffer and put into the
//! window by the CPU through softbuffer (MIT-SHM on X11, wl_shm on Wayland).
//!
//! Why: on a software rasteriser the image lives in host memory either way, and Mesa 22.3's
//! lavapipe X11 swapchain uses shared memory only where the X server has DRI3; Xvfb has not,
//! so each 800×600 frame (1.9 MB) is written through the X socket and read back out by the
//! server: ~1 ms of CPU per frame on top of GL's `XShmPutImage` (BENCHMARKS.md). Two buffers
//! take turns, so the CPU puts frame N into the window while the rasteriser draws N + 1.

use std::num::NonZeroU32;
use std::sync::{Arc, Mutex, PoisonError};

use winit::window::Window;

use super::error::PresetBenchError;
use crate::gpu::RenderError;
use crate::gpu::{RenderTarget, Renderer, View, ViewSlot};
use crate::scene::Params;

/// The colour format softbuffer's pixels have in memory: `0x00RRGGBB` words, little endian.
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Bgra8Unorm;

type MapResult = Arc<Mutex<Option<Result<(), wgpu::BufferAsyncError>>>>;

/// A copy of one frame on its way back.
struct InFlight {
    buffer: usize,
    index: wgpu::SubmissionIndex,
    mapped: MapResult,
    specialised: bool,
}

pub struct SoftPresenter {
    surface: softbuffer::Surface<Arc<Window>, Arc<Window>>,
    target: RenderTarget,
    slot: ViewSlot,
    buffers: [wgpu::Buffer; 2],
    padded_row: u32,
    in_flight: Vec<InFlight>,
    frames: usize,
}

fn window_error(e: impl std::fmt::Display) -> PresetBenchError {
    PresetBenchError::Window(e.to_string())
}

impl SoftPresenter {
    pub fn new(renderer: &Renderer, window: Arc<Window>, params: &Params) -> Result<Self, PresetBenchError> {
        let size = window.inner_size();
        let (w, h) = (size.width, size.height);
        let context = softbuffer::Context::new(window.clone()).map_err(window_error)?;
        let mut surface = softbuffer::Surface::new(&context, window).map_err(window_error)?;
        let (Some(nw), Some(nh)) = (NonZeroU32::new(w), NonZeroU32::new(h)) else {
            return Err(PresetBenchError::Window(format!("the window is {w}x{h}")));
        };
        surface.resize(nw, nh).map_err(window_error)?;
        // The pipeline's target format decides the encoding; the stored bytes are BGRA either way.
        let format =
            if crate::gpu::color_format(params.output.target).is_srgb() { FORMAT.add_srgb_suffix() } else { FORMAT };
        let device = renderer.device();
        let target = RenderTarget::with_samples(device, w, h, format, params.quality.msaa);
        let padded_row = (4 * w).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = || {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("shadelab software present"),
                size: u64::from(padded_row) * u64::from(h),
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        Ok(Self {
            surface,
            target,
            slot: renderer.view_slot(),
            buffers: [buffer(), buffer()],
            padded_row,
            in_flight: Vec::with_capacity(2),
            frames: 0,
        })
    }

    /// Renders one frame and puts the oldest finished one into the window (with `wait`, this
    /// very frame). Returns whether the frame put into the window was specialised, or `None`
    /// while the first frame is still on its way.
    pub fn frame(
        &mut self,
        renderer: &mut Renderer,
        params: &Params,
        wait: bool,
    ) -> Result<Option<bool>, PresetBenchError> {
        let device = renderer.device().clone();
        let buffer = self.frames % 2;
        self.frames += 1;
        let mut encoder = device.create_command_encoder(&Default::default());
        let encoded = renderer.encode_view(&mut encoder, &View::new(params, &self.target), &mut self.slot)?;
        let (w, h) = (self.target.width, self.target.height);
        encoder.copy_texture_to_buffer(
            self.target.color.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.buffers[buffer],
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        );
        let index = renderer.queue().submit([encoder.finish()]);
        let mapped: MapResult = Arc::default();
        let result = mapped.clone();
        self.buffers[buffer].slice(..).map_async(wgpu::MapMode::Read, move |r| {
            *result.lock().unwrap_or_else(PoisonError::into_inner) = Some(r);
        });
        self.in_flight.push(InFlight { buffer, index, mapped, specialised: encoded.specialised });
        // Without `wait` one frame stays in flight: the rasteriser draws it meanwhile.
        if self.in_flight.len() > usize::from(!wait) {
            let oldest = self.in_flight.remove(0);
            return self.put(&device, oldest).map(Some);
        }
        Ok(None)
    }

    /// Waits for `frame`'s copy and puts it into the window.
    fn put(&mut self, device: &wgpu::Device, frame: InFlight) -> Result<bool, PresetBenchError> {
        device
            .poll(wgpu::PollType::Wait { submission_index: Some(frame.index), timeout: None })
            .map_err(RenderError::from)?;
        // The callback ran in that poll (this thread owns the device).
        match frame.mapped.lock().unwrap_or_else(PoisonError::into_inner).take() {
            Some(Ok(())) => {}
            Some(Err(_)) | None => return Err(RenderError::ReadbackLost.into()),
        }
        let source = &self.buffers[frame.buffer];
        {
            let data = source.slice(..).get_mapped_range().map_err(|_| RenderError::ReadbackLost)?;
            let mut pixels = self.surface.buffer_mut().map_err(window_error)?;
            let width = self.target.width as usize;
            for (row, bytes) in pixels.chunks_exact_mut(width).zip(data.chunks(self.padded_row as usize)) {
                let bytes = &bytes[..4 * width];
                match bytemuck::try_cast_slice::<u8, u32>(bytes) {
                    Ok(words) => row.copy_from_slice(words),
                    Err(_) => {
                        for (p, b) in row.iter_mut().zip(bytes.chunks_exact(4)) {
                            *p = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
                        }
                    }
                }
            }
            pixels.present().map_err(window_error)?;
        }
        source.unmap();
        Ok(frame.specialised)
    }

    /// Waits for the frames still in flight (before the window goes).
    pub fn finish(&mut self, device: &wgpu::Device) {
        if let Some(last) = self.in_flight.last() {
            let _ = device.poll(wgpu::PollType::Wait { submission_index: Some(last.index.clone()), timeout: None });
        }
        self.in_flight.clear();
    }
}
