//! Rendering a [`Comparison`]: every view with one encoder and one submit where it fits the
//! texture limit (tiles through `render_image` where not), then composited on the CPU.

use image::{Rgba, RgbaImage};

use super::draw::{chip, colour_bar, text_px};
use super::{Comparison, DifferenceSpace, Layout, Part, Rect, labels};
use crate::figure::FigureError;
use crate::gpu::RenderError;
use crate::gpu::{self, RenderTarget, Renderer, View};
use crate::scene::{BACKGROUND_CODE, Encode, Output, Params, TargetFormat};
use crate::shading::{gamma_decode, srgb_to_linear};

/// The whole `width × height` figure of `comparison`. Without labels each part of a side by
/// side or grid figure is exactly `Renderer::render_image` of its view at the part's size,
/// and each side of a split is the same columns of its view's full-size render.
pub fn render(
    comparison: &Comparison,
    width: u32,
    height: u32,
    renderer: &mut Renderer,
) -> Result<RgbaImage, FigureError> {
    let images = render_parts(comparison, width, height, renderer)?;
    Ok(finish(comparison, width, height, &images))
}

/// The GPU half of [`render`]: each part's view rendered at its render size, in the order of
/// [`Comparison::parts`] (checked first).
pub fn render_parts(
    comparison: &Comparison,
    width: u32,
    height: u32,
    renderer: &mut Renderer,
) -> Result<Vec<RgbaImage>, FigureError> {
    comparison.validate()?;
    super::check_size(comparison, width, height)?;
    let parts = comparison.parts(width, height);
    // Compared views share one camera: view A's.
    let camera = &comparison.views[0].camera;
    let views: Vec<Params> = comparison.views.iter().map(|v| Params { camera: camera.clone(), ..v.clone() }).collect();
    let jobs: Vec<(&Params, (u32, u32))> = parts.iter().map(|p| (&views[p.view], p.render_size)).collect();
    Ok(render_views(renderer, &jobs)?)
}

/// The CPU half of [`render`]: the parts from [`render_parts`] composed (or their difference,
/// ꟻLIP included), the labels drawn. No GPU: the window runs it on a worker thread.
pub fn finish(comparison: &Comparison, width: u32, height: u32, images: &[RgbaImage]) -> RgbaImage {
    let parts = comparison.parts(width, height);
    let mut out = match comparison.layout {
        Layout::Difference => match images {
            [a, b] => difference(comparison, a, b),
            // Not what render_parts returns for a difference: nothing to compare.
            _ => RgbaImage::new(width, height),
        },
        _ => compose(&parts, images, width, height),
    };
    if comparison.labels {
        draw_labels(comparison, &parts, &mut out);
    }
    out
}

/// Renders each (params, size), in one submit when every size fits one texture.
fn render_views(renderer: &mut Renderer, jobs: &[(&Params, (u32, u32))]) -> Result<Vec<RgbaImage>, RenderError> {
    let limit = renderer.max_tile;
    if jobs.iter().any(|(_, (w, h))| *w > limit || *h > limit) {
        return jobs.iter().map(|(p, (w, h))| renderer.render_image(p, *w, *h)).collect();
    }
    let device = renderer.device().clone();
    let targets: Vec<RenderTarget> = jobs
        .iter()
        .map(|(p, (w, h))| {
            RenderTarget::with_samples(&device, *w, *h, gpu::color_format(p.output.target), p.quality.msaa)
        })
        .collect();
    let mut encoder = device.create_command_encoder(&Default::default());
    let mut copies = Vec::with_capacity(jobs.len());
    for ((params, _), target) in jobs.iter().zip(&targets) {
        // Each view encoded before the submit needs its own slot (its own uniforms).
        let mut slot = renderer.view_slot();
        renderer.encode_view(&mut encoder, &View::new(params, target), &mut slot)?;
        copies.push(gpu::Readback::record(&device, &mut encoder, &target.color, target.width, target.height, 4));
    }
    renderer.queue().submit([encoder.finish()]);
    copies.into_iter().map(|c| c.read(&device)).collect()
}

/// Each part's area filled from its view's render; a grid's empty fourth cell keeps the
/// background code.
fn compose(parts: &[Part], images: &[RgbaImage], width: u32, height: u32) -> RgbaImage {
    let background = Rgba([BACKGROUND_CODE, BACKGROUND_CODE, BACKGROUND_CODE, 255]);
    let mut out = RgbaImage::from_pixel(width, height, background);
    for (part, image) in parts.iter().zip(images) {
        let a = part.area;
        for y in 0..a.height {
            for x in 0..a.width {
                out.put_pixel(a.x + x, a.y + y, *image.get_pixel(part.source.0 + x, part.source.1 + y));
            }
        }
    }
    out
}

/// The linear light a stored 8-bit code stands for under `output`: the target's decode
/// (an sRGB target stores `linear_to_srgb` of the shader's result), then the inverse of the
/// shader's output encode, both through `shading`'s functions.
pub fn code_to_linear(code: u8, output: &Output) -> f64 {
    let stored = f64::from(code) / 255.0;
    let written = match output.target {
        TargetFormat::Unorm => stored,
        TargetFormat::Srgb => srgb_to_linear(stored),
    };
    match output.encode {
        Encode::None => written,
        Encode::Pow => gamma_decode(written, output.gamma),
        Encode::Srgb => srgb_to_linear(written),
    }
}

/// |A − B| per pixel (largest channel) as a heat map scaled to its maximum (or the given
/// full scale), with the bar; ꟻLIP as its magma map, the bar 0..1 and the mean written.
fn difference(comparison: &Comparison, a: &RgbaImage, b: &RgbaImage) -> RgbaImage {
    if comparison.difference == DifferenceSpace::Flip {
        return flip(a, b);
    }
    let lut = |o: &Output| -> Vec<f64> {
        (0..=255u8)
            .map(|c| match comparison.difference {
                DifferenceSpace::Codes => f64::from(c),
                _ => code_to_linear(c, o),
            })
            .collect()
    };
    let (la, lb) = (lut(&comparison.views[0].output), lut(&comparison.views[1].output));
    let d: Vec<f64> = a
        .pixels()
        .zip(b.pixels())
        .map(|(p, q)| (0..3).map(|k| (la[p.0[k] as usize] - lb[q.0[k] as usize]).abs()).fold(0.0, f64::max))
        .collect();
    let max = comparison.full_scale.unwrap_or_else(|| d.iter().copied().fold(0.0, f64::max));
    let mut out = RgbaImage::new(a.width(), a.height());
    for (pixel, v) in out.pixels_mut().zip(&d) {
        *pixel = comparison.heat_map.color(if max > 0.0 { v / max } else { 0.0 });
    }
    let range = match comparison.difference {
        DifferenceSpace::Codes => format!("{max:.0}"),
        _ => format!("{max:.3}"),
    };
    colour_bar(&mut out, &range, comparison.difference.name(), |t| comparison.heat_map.color(t));
    out
}

/// ꟻLIP of B against A in magma colours, its bar, and its mean at the bottom left.
fn flip(a: &RgbaImage, b: &RgbaImage) -> RgbaImage {
    // Both views are rendered at the figure's size, so the sizes agree.
    let Some(map) = super::flip_map(a, b) else { return RgbaImage::new(a.width(), a.height()) };
    let mut out = map.to_image();
    colour_bar(&mut out, "1", "FLIP", super::magma_color);
    let (w, h) = out.dimensions();
    let px = text_px(h).min(24.0);
    let text = format!("mean FLIP {:.3}", map.mean);
    let whole = Rect { x: 0, y: 0, width: super::legend_rect(w, h).x, height: h };
    let y = h.saturating_sub(super::draw::chip_size(&text, px).1 + margin(px));
    chip(&mut out, whole, margin(px), y, &text, px);
    out
}

/// The chips at each part's top-left, clipped to the part; one chip for a difference,
/// "|A: gamma off − B: gamma on|".
fn draw_labels(comparison: &Comparison, parts: &[Part], out: &mut RgbaImage) {
    let texts = labels(comparison);
    if comparison.layout == Layout::Difference {
        // The space is written on the colour bar.
        let (w, h) = out.dimensions();
        // Left of the colour bar's values, which stay readable.
        let whole = Rect { x: 0, y: 0, width: super::legend_rect(w, h).x, height: h };
        let text = match comparison.difference {
            DifferenceSpace::Flip => format!("FLIP of {} against {}", texts[1], texts[0]),
            _ => format!("|{} − {}|", texts[0], texts[1]),
        };
        let px = text_px(h);
        chip(out, whole, margin(px), margin(px), &text, px);
        return;
    }
    for part in parts {
        let a = part.area;
        let px = text_px(a.height);
        chip(out, a, a.x + margin(px), a.y + margin(px), &texts[part.view], px);
    }
}

fn margin(px: f32) -> u32 {
    (px * 0.4).round() as u32
}
