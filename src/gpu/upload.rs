//! Material textures onto the GPU: scaled to the device's limit, uploaded with their mips.

use image::RgbaImage;

use crate::scene::TextureFormat;

/// Halves a texture until it fits the device (mips make the smaller copy look the same at
/// the floor's distances).
pub(super) fn fit_to_limit(image: RgbaImage, max_side: u32) -> RgbaImage {
    let (w, h) = image.dimensions();
    if w <= max_side && h <= max_side {
        return image;
    }
    let scale = f64::from(max_side) / f64::from(w.max(h));
    let (nw, nh) = (((f64::from(w) * scale) as u32).max(1), ((f64::from(h) * scale) as u32).max(1));
    image::imageops::resize(&image, nw, nh, image::imageops::FilterType::Triangle)
}

pub(super) fn upload_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    levels: &[RgbaImage],
    format: TextureFormat,
) -> wgpu::TextureView {
    let (width, height) = levels.first().map_or((1, 1), |l| l.dimensions());
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("shadelab material"),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: levels.len().max(1) as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: match format {
            TextureFormat::Unorm => wgpu::TextureFormat::Rgba8Unorm,
            TextureFormat::Srgb => wgpu::TextureFormat::Rgba8UnormSrgb,
        },
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (mip, level) in levels.iter().enumerate() {
        let (w, h) = level.dimensions();
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: mip as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            level.as_raw(),
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * w), rows_per_image: Some(h) },
            wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        );
    }
    texture.create_view(&Default::default())
}
