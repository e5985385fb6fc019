//! The plot beside a sweep's frame: the plot of that frame's params (its current-value
//! markers move with the swept field), laid out at the panel's size and drawn in pixels.

use image::RgbaImage;

use crate::figure;
use crate::plot::{self, Laid, PlotInput, PlotKind, raster};
use crate::presets::Preset;

/// The plot panel's width beside an image `h` high: square, so a plot keeps its proportions.
pub fn plot_width(h: u32) -> u32 {
    h
}

/// `image` with the plot of `scene` to its right, as high as the image.
pub fn beside(image: &RgbaImage, kind: PlotKind, scene: &Preset) -> RgbaImage {
    let (w, h) = image.dimensions();
    let pw = plot_width(h);
    let panel = raster::draw(&laid(kind, scene, pw, h));
    let mut out = RgbaImage::new(w + pw, h);
    image::imageops::replace(&mut out, image, 0, 0);
    image::imageops::replace(&mut out, &panel, i64::from(w), 0);
    out
}

/// The plot of `scene`'s views as a file shows it (the views' key first while comparing), no
/// probes.
fn laid(kind: PlotKind, scene: &Preset, w: u32, h: u32) -> Laid {
    let (views, labels): (Vec<crate::Params>, Vec<String>) = match scene {
        Preset::Single(p) => (vec![(**p).clone()], vec![]),
        Preset::Compare(c) => (c.views.clone(), figure::labels(c)),
    };
    let input = PlotInput { views: &views, labels: &labels, probes: &[], log_distance: false };
    plot::layout(&plot::build_for_file(kind, &input), w as f32, h as f32)
}
