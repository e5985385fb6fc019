//! The handout as a whole: each chosen step's scene rendered through the one render path
//! (`Renderer::render_image` for a single view, as `gpu::render_headless_with` does;
//! `figure::render` for a comparison, as `shadelab render --lecture` does), at print
//! resolution, then one page each, with a bookmark per step.

use krilla::Document;
use krilla::destination::XyzDestination;
use krilla::geom::Point;
use krilla::image::Image;
use krilla::metadata::Metadata;
use krilla::outline::{Outline, OutlineNode};
use krilla::page::PageSettings;

use super::page::{IMAGE_PT, PageContent, draw_page};
use super::{HandoutError, Paper};
use crate::figure;
use crate::gpu::Renderer;
use crate::lecture::Lecture;
use crate::plot::pdf::{Fonts, PdfError};
use crate::plot::{self, Plot, PlotInput};
use crate::presets::Preset;

/// How the handout is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    pub paper: Paper,
    /// The images' resolution at their printed size (200 dpi: 1000 × 750 pixels).
    pub dpi: f32,
}

impl Default for Options {
    fn default() -> Self {
        Options { paper: Paper::A4, dpi: 200.0 }
    }
}

/// The pixel size of a step's image at `dpi`: its printed size in inches times `dpi`,
/// rounded up, so the print never has fewer dots per inch than asked.
pub fn image_pixels(dpi: f32) -> (u32, u32) {
    let px = |pt: f32| (pt / 72.0 * dpi).ceil().max(1.0) as u32;
    (px(IMAGE_PT[0]), px(IMAGE_PT[1]))
}

/// One step ready to set: its image and its plot.
struct Rendered {
    image: Image,
    plot: Option<Plot>,
}

/// Step `number`'s image at `size` and its plot of every view (a comparison's figure carries
/// its chips, so the page says which view is which, as the plot's key does).
fn render_step(
    lecture: &Lecture,
    number: usize,
    (w, h): (u32, u32),
    renderer: &mut Renderer,
) -> Result<Rendered, HandoutError> {
    let step = lecture.step(number)?;
    let (image, views, labels) = match lecture.scene(number)? {
        Preset::Single(p) => {
            let image = renderer.render_image(&p, w, h).map_err(|source| HandoutError::Render { number, source })?;
            (image, vec![*p], Vec::new())
        }
        Preset::Compare(mut c) => {
            c.labels = true;
            let image = figure::render(&c, w, h, renderer).map_err(|source| HandoutError::Figure { number, source })?;
            let labels = figure::labels(&c);
            (image, c.views, labels)
        }
    };
    let plot = step.plot.map(|p| {
        let input = PlotInput { views: &views, labels: &labels, probes: &[], log_distance: false };
        plot::build_for_file(p, &input)
    });
    let image = Image::from_rgba8(image.into_raw(), w, h);
    Ok(Rendered { image, plot })
}

/// The handout of `steps` (numbers from 1, each checked against the lecture first) as PDF
/// bytes: one page per step.
pub fn handout(
    lecture: &Lecture,
    steps: &[usize],
    options: &Options,
    renderer: &mut Renderer,
) -> Result<Vec<u8>, HandoutError> {
    if !(10.0..=1200.0).contains(&options.dpi) {
        return Err(HandoutError::Dpi { dpi: options.dpi });
    }
    for &n in steps {
        lecture.step(n)?;
    }
    let fonts = Fonts::new()?;
    let paper = options.paper.size_pt();
    let mut document = Document::new();
    let mut outline = Outline::new();
    let size = image_pixels(options.dpi);
    for (i, &number) in steps.iter().enumerate() {
        let step = lecture.step(number)?;
        let rendered = render_step(lecture, number, size, renderer)?;
        let settings = PageSettings::from_wh(paper[0], paper[1])
            .ok_or(PdfError::PageSize { width: paper[0], height: paper[1] })?;
        let mut page = document.start_page_with(settings);
        let mut surface = page.surface();
        let content = PageContent {
            lecture: &lecture.name,
            number,
            count: lecture.steps.len(),
            page: i + 1,
            pages: steps.len(),
            title: &step.title,
            section: &step.section,
            text: &step.text,
            image: rendered.image,
            plot: rendered.plot.as_ref(),
        };
        draw_page(&mut surface, &fonts, paper, content);
        surface.finish();
        page.finish();
        let to = XyzDestination::new(i, Point::from_xy(0.0, 0.0));
        outline.push_child(OutlineNode::new(format!("{number}. {}", step.title), to));
    }
    document.set_outline(outline);
    document.set_metadata(Metadata::new().title(format!("{} — handout", lecture.name)).creator("shadelab".into()));
    document.finish().map_err(|e| HandoutError::Pdf(PdfError::Write(format!("{e:?}"))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_image_is_200_dpi_at_its_printed_size() {
        assert_eq!(image_pixels(200.0), (1000, 750));
        assert_eq!(image_pixels(72.0), (360, 270));
        assert_eq!(image_pixels(50.0), (250, 188));
    }
}
