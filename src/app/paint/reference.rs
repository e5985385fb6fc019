//! "Error vs f64"'s GPU half: view A's f64 reference uploaded once per generation, and its
//! bind group for the difference map.

use image::RgbaImage;

/// Full scale of the error map, in codes (fixed, stated in the legend).
pub const ERROR_FULL_SCALE: f32 = 8.0;

/// The uploaded reference in the viewport's resources and its difference bind group.
pub(super) struct ReferenceTexture {
    pub(super) generation: u64,
    pub(super) view: wgpu::TextureView,
    pub(super) group: Option<wgpu::BindGroup>,
}

impl ReferenceTexture {
    pub(super) fn upload(device: &wgpu::Device, queue: &wgpu::Queue, image: &RgbaImage, generation: u64) -> Self {
        let view = crate::gpu::rgba8_texture_view(device, queue, "shadelab f64 reference", image);
        Self { generation, view, group: None }
    }
}
