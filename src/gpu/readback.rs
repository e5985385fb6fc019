//! Copies of GPU textures and buffers back to the CPU: blocking for the CLI, export and
//! tests, or started after a submit and collected frames later (the window never waits).

use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::time::Duration;

use image::RgbaImage;

use super::error::RenderError;

type MapResult = Result<(), wgpu::BufferAsyncError>;

/// A `MAP_READ` buffer on its way back: mapping starts after the submit that fills it, and
/// its bytes are taken once wgpu's callback has run (during some later `poll`).
pub(crate) struct MapRead {
    buffer: wgpu::Buffer,
    /// The map callback's result, and a signal for a thread waiting on it.
    done: Arc<(Mutex<Option<MapResult>>, Condvar)>,
    mapping: bool,
}

/// How long [`MapRead::wait`] waits for a map callback after the GPU is done: on a device
/// shared between threads the callback can run in another thread's `poll`, just after ours.
const CALLBACK_GRACE: Duration = Duration::from_secs(30);

impl MapRead {
    pub(crate) fn new(buffer: wgpu::Buffer) -> Self {
        Self { buffer, done: Arc::new((Mutex::new(None), Condvar::new())), mapping: false }
    }

    /// Starts mapping; the submit that writes the buffer must have happened.
    pub(crate) fn start(&mut self) {
        if self.mapping {
            return;
        }
        self.mapping = true;
        let done = Arc::clone(&self.done);
        self.buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            *done.0.lock().unwrap_or_else(PoisonError::into_inner) = Some(r);
            done.1.notify_all();
        });
    }

    /// The bytes once the mapping is done, `None` before; never waits.
    pub(crate) fn try_take(&mut self) -> Option<Result<Vec<u8>, RenderError>> {
        let result = self.done.0.lock().unwrap_or_else(PoisonError::into_inner).take()?;
        self.mapping = false;
        Some(result.map_err(RenderError::from).and_then(|()| {
            let bytes = self.buffer.get_mapped_range(..)?.to_vec();
            self.buffer.unmap();
            Ok(bytes)
        }))
    }

    /// Starts mapping if needed and waits for the GPU.
    pub(crate) fn wait(&mut self, device: &wgpu::Device) -> Result<Vec<u8>, RenderError> {
        self.start();
        if let Some(r) = self.try_take() {
            return r;
        }
        device.poll(wgpu::PollType::wait_indefinitely())?;
        // The GPU is done; the callback runs in our poll or, on a shared device, in another
        // thread's: wait for it (a callback that never comes means wgpu dropped it).
        let (lock, signal) = &*self.done;
        let guard = lock.lock().unwrap_or_else(PoisonError::into_inner);
        let (guard, _) =
            signal.wait_timeout_while(guard, CALLBACK_GRACE, |r| r.is_none()).unwrap_or_else(PoisonError::into_inner);
        drop(guard);
        self.try_take().unwrap_or(Err(RenderError::ReadbackLost))
    }
}

/// Maps a `MAP_READ` buffer, waits for the GPU, and copies its bytes out.
pub fn map_read(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>, RenderError> {
    MapRead::new(buffer.clone()).wait(device)
}

fn padded_row(bytes: u32) -> u32 {
    bytes.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT
}

pub(super) fn copy_region(
    encoder: &mut wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    origin: [u32; 2],
    size: [u32; 2],
    buffer: &wgpu::Buffer,
    offset: u64,
    row: u32,
) {
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d { x: origin[0], y: origin[1], z: 0 },
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer,
            layout: wgpu::TexelCopyBufferLayout { offset, bytes_per_row: Some(row), rows_per_image: Some(size[1]) },
        },
        wgpu::Extent3d { width: size[0], height: size[1], depth_or_array_layers: 1 },
    );
}

fn read_buffer(device: &wgpu::Device, size: u64, label: &str) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// A copy of a colour texture into a mappable buffer, with rows padded to 256 bytes.
/// A whole texture copied into a mappable buffer in the encoder of its pass, read once the
/// encoder is submitted (the one-shot renders, figures).
pub struct Readback {
    read: MapRead,
    width: u32,
    height: u32,
    bytes_per_pixel: u32,
    padded_row: u32,
}

impl Readback {
    pub fn record(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        width: u32,
        height: u32,
        bytes_per_pixel: u32,
    ) -> Self {
        let padded_row = padded_row(bytes_per_pixel * width);
        let buffer = read_buffer(device, u64::from(padded_row) * u64::from(height), "shadelab readback");
        copy_region(encoder, texture, [0, 0], [width, height], &buffer, 0, padded_row);
        Self { read: MapRead::new(buffer), width, height, bytes_per_pixel, padded_row }
    }

    /// The texels, rows tightly packed.
    pub(super) fn read_bytes(mut self, device: &wgpu::Device) -> Result<Vec<u8>, RenderError> {
        let data = self.read.wait(device)?;
        let row = (self.bytes_per_pixel * self.width) as usize;
        let mut out = Vec::with_capacity(row * self.height as usize);
        for chunk in data.chunks(self.padded_row as usize).take(self.height as usize) {
            out.extend_from_slice(&chunk[..row]);
        }
        Ok(out)
    }

    pub fn read(self, device: &wgpu::Device) -> Result<RgbaImage, RenderError> {
        let (w, h) = (self.width, self.height);
        let bytes = self.read_bytes(device)?;
        let got = bytes.len();
        RgbaImage::from_raw(w, h, bytes).ok_or(RenderError::ReadbackSize { expected: 4 * w as usize * h as usize, got })
    }
}

/// Single texels of a view's target copied back (the inspector's probes): recorded with the
/// view, started after its submit, taken when ready.
pub struct ProbeReadback {
    read: MapRead,
    pixels: Vec<[u32; 2]>,
    bytes_per_pixel: usize,
}

impl ProbeReadback {
    pub(super) fn record(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        pixels: &[[u32; 2]],
        bytes_per_pixel: u32,
    ) -> Self {
        let stride = u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let buffer = read_buffer(device, stride * pixels.len() as u64, "shadelab probes");
        for (i, &p) in pixels.iter().enumerate() {
            copy_region(encoder, texture, p, [1, 1], &buffer, stride * i as u64, wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        }
        Self { read: MapRead::new(buffer), pixels: pixels.to_vec(), bytes_per_pixel: bytes_per_pixel as usize }
    }

    /// The probed pixels, in the order asked for.
    pub fn pixels(&self) -> &[[u32; 2]] {
        &self.pixels
    }

    /// Starts the copy back; call after the submit of the encoder the view was recorded in.
    pub fn start(&mut self) {
        self.read.start();
    }

    /// Each probe's stored bytes (4 for 8-bit targets, 16 for float) once they are back;
    /// `None` while the GPU is not done. Never waits.
    pub fn try_take(&mut self) -> Option<Result<Vec<Vec<u8>>, RenderError>> {
        let bytes = self.read.try_take()?;
        Some(bytes.map(|b| self.split(&b)))
    }

    /// Waits for the probes (the CLI and tests).
    pub fn wait(mut self, device: &wgpu::Device) -> Result<Vec<Vec<u8>>, RenderError> {
        let bytes = self.read.wait(device)?;
        Ok(self.split(&bytes))
    }

    fn split(&self, bytes: &[u8]) -> Vec<Vec<u8>> {
        let stride = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as usize;
        bytes.chunks(stride).take(self.pixels.len()).map(|c| c[..self.bytes_per_pixel].to_vec()).collect()
    }
}

/// Timestamp buffers resolved in the encoder and mapped later, for [`super::timing`].
pub(super) fn timestamp_buffer(device: &wgpu::Device) -> MapRead {
    MapRead::new(read_buffer(device, 16, "shadelab timestamps readback"))
}

impl MapRead {
    pub(super) fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }
}

/// The largest false-colour value of a float target (the heat map's "0..max seen"), copied
/// back after the submit that rendered it and taken when ready: the window never waits.
pub struct TermReadback {
    readback: Readback,
}

impl TermReadback {
    /// Records the copy of a `FLOAT_FORMAT` texture (a false-colour view's target; the
    /// target's own `TermReadback::record` passes it).
    pub(super) fn record_texture(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        width: u32,
        height: u32,
    ) -> Self {
        Self { readback: Readback::record(device, encoder, texture, width, height, 16) }
    }

    /// Starts the copy back; call after the submit of the encoder it was recorded in.
    pub fn start(&mut self) {
        self.readback.read.start();
    }

    /// The largest finite value over the scene's pixels (`None` inside: no scene pixel), once
    /// back; the outer `None` while the GPU is not done. Never waits.
    pub fn try_take(&mut self) -> Option<Result<Option<f32>, RenderError>> {
        let bytes = self.readback.read.try_take()?;
        Some(bytes.map(|b| {
            let row = (16 * self.readback.width) as usize;
            let padded = self.readback.padded_row as usize;
            let f = |t: &[u8], i: usize| f32::from_le_bytes([t[i], t[i + 1], t[i + 2], t[i + 3]]);
            b.chunks(padded)
                .take(self.readback.height as usize)
                .flat_map(|r| r[..row.min(r.len())].chunks_exact(16))
                .filter(|t| f(t, 4) > 0.5 && f(t, 0).is_finite())
                .map(|t| f(t, 0))
                .reduce(f32::max)
        }))
    }
}
