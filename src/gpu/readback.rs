//! Copies of GPU textures and buffers back to the CPU.

use image::RgbaImage;

use crate::error::RenderError;

/// Maps a `MAP_READ` buffer, waits for the GPU, and copies its bytes out.
pub fn map_read(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>, RenderError> {
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Readback(e.to_string()))?;
    rx.recv().map_err(|e| RenderError::Readback(e.to_string()))?.map_err(|e| RenderError::Readback(e.to_string()))?;
    let bytes = slice.get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?.to_vec();
    buffer.unmap();
    Ok(bytes)
}

/// A copy of a colour texture into a mappable buffer, with rows padded to 256 bytes.
pub(super) struct Readback {
    buffer: wgpu::Buffer,
    width: u32,
    height: u32,
    bytes_per_pixel: u32,
    padded_row: u32,
}

impl Readback {
    pub(super) fn record(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        width: u32,
        height: u32,
        bytes_per_pixel: u32,
    ) -> Self {
        let padded_row =
            (bytes_per_pixel * width).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadelab readback"),
            size: u64::from(padded_row) * u64::from(height),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        Self { buffer, width, height, bytes_per_pixel, padded_row }
    }

    /// The texels, rows tightly packed.
    pub(super) fn read_bytes(self, device: &wgpu::Device) -> Result<Vec<u8>, RenderError> {
        let data = map_read(device, &self.buffer)?;
        let row = (self.bytes_per_pixel * self.width) as usize;
        let mut out = Vec::with_capacity(row * self.height as usize);
        for chunk in data.chunks(self.padded_row as usize).take(self.height as usize) {
            out.extend_from_slice(&chunk[..row]);
        }
        Ok(out)
    }

    pub(super) fn read(self, device: &wgpu::Device) -> Result<RgbaImage, RenderError> {
        let (w, h) = (self.width, self.height);
        RgbaImage::from_raw(w, h, self.read_bytes(device)?)
            .ok_or_else(|| RenderError::Readback("readback size mismatch".into()))
    }
}
