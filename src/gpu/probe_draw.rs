//! The probe draw's GPU state: each view slot's storage buffer (one region per probed pixel,
//! chosen by a dynamic offset per draw), and the readback of a frame's probes, started after
//! the submit and taken when ready (the window never waits, the CLI does).

use super::error::RenderError;
use super::probe_layout::{PROBE_BYTES, decode};
use super::readback::{MapRead, copy_region};
use super::{GpuProbe, Tile};

/// The probe's bind group layout (group 1): the storage buffer, one probe's bytes per draw.
pub(super) fn probe_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("shadelab probe"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: false },
                has_dynamic_offset: true,
                min_binding_size: wgpu::BufferSize::new(PROBE_BYTES),
            },
            count: None,
        }],
    })
}

/// Bytes between two probes' regions: one probe, rounded up to the offset alignment.
pub(super) fn stride(device: &wgpu::Device) -> u64 {
    let align = u64::from(device.limits().min_storage_buffer_offset_alignment.max(1));
    PROBE_BYTES.div_ceil(align) * align
}

/// A view slot's probe storage, for up to `capacity` probes per frame.
pub(super) struct ProbeBuffers {
    pub(super) buffer: wgpu::Buffer,
    pub(super) bind_group: wgpu::BindGroup,
    capacity: usize,
}

/// Probes per view the storage is first made for: the window's four pins and a live hover.
const FIRST_CAPACITY: usize = 5;

impl ProbeBuffers {
    /// `slot`'s buffers, made (or made larger) when `count` probes do not fit.
    pub(super) fn ensure<'s>(
        slot: &'s mut Option<Self>,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        count: usize,
    ) -> &'s Self {
        if slot.as_ref().is_some_and(|b| b.capacity < count) {
            *slot = None;
        }
        slot.get_or_insert_with(|| Self::new(device, layout, count.max(FIRST_CAPACITY)))
    }

    fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, capacity: usize) -> Self {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadelab probe storage"),
            size: stride(device) * capacity as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadelab probe storage"),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(PROBE_BYTES),
                }),
            }],
        });
        Self { buffer, bind_group, capacity }
    }
}

/// A frame's probes on their way back: recorded with the view, started after its submit.
pub struct InspectReadback {
    read: MapRead,
    /// Full-image pixels, in the order asked for.
    pixels: Vec<[u32; 2]>,
    sample: Option<u32>,
    stride: usize,
    /// The stored texels follow the probes' slots: `code` is taken from them.
    codes_from_target: bool,
}

impl InspectReadback {
    /// Copies the first `pixels.len()` regions of `storage` into a mappable buffer, and with
    /// `target` (an sRGB target) the stored texels of the pixels after them.
    pub(super) fn record(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        storage: &wgpu::Buffer,
        pixels: &[[u32; 2]],
        (tile, samples): (Tile, u32),
        target: Option<&wgpu::Texture>,
    ) -> Self {
        let stride = stride(device);
        let size = stride * pixels.len() as u64;
        let row = u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let texels = if target.is_some() { row * pixels.len() as u64 } else { 0 };
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadelab probe readback"),
            size: size + texels,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        encoder.copy_buffer_to_buffer(storage, 0, &buffer, 0, size);
        if let Some(texture) = target {
            for (i, &p) in pixels.iter().enumerate() {
                copy_region(encoder, texture, p, [1, 1], &buffer, size + row * i as u64, row as u32);
            }
        }
        Self {
            read: MapRead::new(buffer),
            pixels: pixels.iter().map(|p| [p[0] + tile.x, p[1] + tile.y]).collect(),
            // The probe pipeline's sample mask keeps sample 0 (see `create_pipeline`).
            sample: (samples > 1).then_some(0),
            stride: stride as usize,
            codes_from_target: target.is_some(),
        }
    }

    /// The probed full-image pixels, in the order asked for.
    pub fn pixels(&self) -> &[[u32; 2]] {
        &self.pixels
    }

    /// Starts the copy back; call after the submit of the encoder the view was recorded in.
    pub fn start(&mut self) {
        self.read.start();
    }

    /// The probes once they are back, `None` while the GPU is not done. Never waits.
    pub fn try_take(&mut self) -> Option<Result<Vec<GpuProbe>, RenderError>> {
        let bytes = self.read.try_take()?;
        Some(bytes.map(|b| self.decode(&b)))
    }

    /// Waits for the probes (the CLI and tests).
    pub fn wait(mut self, device: &wgpu::Device) -> Result<Vec<GpuProbe>, RenderError> {
        let bytes = self.read.wait(device)?;
        Ok(self.decode(&bytes))
    }

    fn decode(&self, bytes: &[u8]) -> Vec<GpuProbe> {
        let (slots, texels) = bytes.split_at((self.stride * self.pixels.len()).min(bytes.len()));
        let row = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as usize;
        let mut probes: Vec<GpuProbe> =
            slots.chunks(self.stride).zip(&self.pixels).map(|(b, &p)| decode(b, p, self.sample)).collect();
        if self.codes_from_target {
            for (probe, texel) in probes.iter_mut().zip(texels.chunks(row)) {
                if probe.hit && texel.len() >= 3 {
                    probe.code = [texel[0], texel[1], texel[2]];
                }
            }
        }
        probes
    }
}
