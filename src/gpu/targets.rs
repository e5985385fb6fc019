//! Colour + depth targets, their formats, and the sizes the renderer accepts.

use super::error::RenderError;
use super::readback::{Readback, TermReadback};
use crate::scene::{BACKGROUND_CODE, TargetFormat};
use crate::shading::srgb_to_linear;

/// Depth buffer format of every target.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// A colour + depth target that a scene is rendered into (with a multisampled colour
/// buffer resolved into `color` when `samples` > 1).
pub struct RenderTarget {
    pub color: wgpu::Texture,
    pub color_view: wgpu::TextureView,
    /// The colour texture viewed as plain `Rgba8Unorm`: the stored codes, never decoded.
    pub codes_view: wgpu::TextureView,
    pub(super) msaa_view: Option<wgpu::TextureView>,
    pub depth_view: wgpu::TextureView,
    pub width: u32,
    pub height: u32,
    pub format: wgpu::TextureFormat,
    pub samples: u32,
}

impl RenderTarget {
    pub fn new(device: &wgpu::Device, width: u32, height: u32, format: wgpu::TextureFormat) -> Self {
        Self::with_samples(device, width, height, format, 1)
    }

    pub fn with_samples(
        device: &wgpu::Device,
        width: u32,
        height: u32,
        format: wgpu::TextureFormat,
        samples: u32,
    ) -> Self {
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let texture = |label, sample_count, format, usage, view_formats: &[wgpu::TextureFormat]| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats,
            })
        };
        let codes_format = [format.remove_srgb_suffix()];
        let color = texture(
            "shadelab colour",
            1,
            format,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            if format.is_srgb() { &codes_format } else { &[] },
        );
        let msaa_view = (samples > 1).then(|| {
            texture("shadelab colour (MSAA)", samples, format, wgpu::TextureUsages::RENDER_ATTACHMENT, &[])
                .create_view(&Default::default())
        });
        let depth = texture("shadelab depth", samples, DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT, &[]);
        let codes_view =
            color.create_view(&wgpu::TextureViewDescriptor { format: Some(codes_format[0]), ..Default::default() });
        Self {
            codes_view,
            color_view: color.create_view(&Default::default()),
            msaa_view,
            depth_view: depth.create_view(&Default::default()),
            color,
            width,
            height,
            format,
            samples,
        }
    }
}

impl RenderTarget {
    /// Draws into `color` from now on (a window's surface texture, each frame), keeping the
    /// depth and multisampled buffers. `color` has this target's size, and this target's
    /// format and its non-sRGB twin are among its view formats.
    pub fn set_color(&mut self, color: wgpu::Texture) {
        let view =
            |format| color.create_view(&wgpu::TextureViewDescriptor { format: Some(format), ..Default::default() });
        self.color_view = view(self.format);
        self.codes_view = view(self.format.remove_srgb_suffix());
        self.color = color;
    }

    /// Copies the stored 8-bit codes back, waiting for the GPU (tests, and views read after
    /// the fact; the window never calls it).
    pub fn read(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<image::RgbaImage, RenderError> {
        let mut encoder = device.create_command_encoder(&Default::default());
        let readback = Readback::record(device, &mut encoder, &self.color, self.width, self.height, 4);
        queue.submit([encoder.finish()]);
        readback.read(device)
    }
}

/// The colour format of a target in the given output mode.
pub fn color_format(target: TargetFormat) -> wgpu::TextureFormat {
    match target {
        TargetFormat::Unorm => wgpu::TextureFormat::Rgba8Unorm,
        TargetFormat::Srgb => wgpu::TextureFormat::Rgba8UnormSrgb,
    }
}

/// Float target format of [`Renderer::render_float`]: keeps NaN and ∞, which an 8-bit target
/// would clamp away.
pub const FLOAT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// The clear value that stores background code 26 in either target format.
pub(super) fn clear_color(format: wgpu::TextureFormat) -> wgpu::Color {
    let code = f64::from(BACKGROUND_CODE) / 255.0;
    let c = if format.is_srgb() { srgb_to_linear(code) } else { code };
    wgpu::Color { r: c, g: c, b: c, a: 1.0 }
}

/// A view of `image` as a sampled `Rgba8Unorm` texture, one level (the window's heat table,
/// ꟻLIP map and f64 reference image).
pub fn rgba8_texture_view(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    image: &image::RgbaImage,
) -> wgpu::TextureView {
    let (width, height) = image.dimensions();
    let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        texture.as_image_copy(),
        image.as_raw(),
        wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * width), rows_per_image: Some(height) },
        size,
    );
    texture.create_view(&Default::default())
}

impl TermReadback {
    /// Records the copy of `target` (a [`super::FLOAT_FORMAT`] target of a false-colour view).
    pub fn record(device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder, target: &RenderTarget) -> Self {
        Self::record_texture(device, encoder, &target.color, target.width, target.height)
    }
}
