//! One frame of a sweep: the scene rendered as `shadelab render` renders it, then the label
//! and the plot (when asked for) drawn on and beside it.

use image::RgbaImage;

use super::error::SweepError;
use super::names;
use super::plot_panel::{self, plot_width};
use super::spec::Sweep;
use crate::figure::{self, Rect};
use crate::gpu::Renderer;
use crate::presets::Preset;

/// The whole frame's size: the image, and with a plot the plot's panel to its right, as
/// wide as the image is high.
pub fn frame_size(sweep: &Sweep, (w, h): (u32, u32)) -> (u32, u32) {
    match sweep.plot {
        Some(_) => (w.saturating_add(plot_width(h)), h),
        None => (w, h),
    }
}

/// The image of `scene` exactly as `shadelab render` makes it (one view: the renderer's
/// image; a comparison: the figure), before any label or plot.
pub fn render_scene(scene: &Preset, (w, h): (u32, u32), renderer: &mut Renderer) -> Result<RgbaImage, SweepError> {
    Ok(match scene {
        Preset::Single(p) => renderer.render_image(p, w, h)?,
        Preset::Compare(c) => figure::render(c, w, h, renderer)?,
    })
}

/// Frame `scene` of `sweep` at `value`: the render, its label, its plot.
pub fn render_frame(
    sweep: &Sweep,
    scene: &Preset,
    value: f64,
    size: (u32, u32),
    renderer: &mut Renderer,
) -> Result<RgbaImage, SweepError> {
    let mut image = render_scene(scene, size, renderer)?;
    if sweep.label {
        draw_label(&mut image, &names::label(&sweep.field, value));
    }
    match sweep.plot {
        Some(kind) => Ok(plot_panel::beside(&image, kind, scene)),
        None => Ok(image),
    }
}

/// The label chip at the bottom-left corner (a figure's own chips are at the top).
pub fn draw_label(image: &mut RgbaImage, text: &str) {
    let (w, h) = image.dimensions();
    let px = figure::text_px(h);
    let (_, ch) = figure::chip_size(text, px);
    let margin = (px * 0.6).round() as u32;
    let clip = Rect { x: 0, y: 0, width: w, height: h };
    figure::chip(image, clip, margin, h.saturating_sub(ch + margin), text, px);
}
