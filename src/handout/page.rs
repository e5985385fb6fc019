//! One step's page: a header (the step's number and section, its title), its image at
//! [`IMAGE_PT`], its text, its plot in the room left, and a footer (the lecture's name and the
//! page number). The text's body shrinks (down to [`LEAST_BODY`]) until the plot keeps at
//! least [`LEAST_PLOT`] points of height; the plot takes what is left, up to [`MOST_PLOT`].

use krilla::geom::{Size, Transform};
use krilla::image::Image;
use krilla::surface::Surface;

use super::text::{lay_text, wrap};
use crate::plot::pdf::{self, Fonts};
use crate::plot::{self, Anchor, Face, Laid, Plot, Shape};

/// The printed size of a step's image, in points: 5 × 3.75 inches, the lecture's 4:3 (its
/// probes' 800 × 600).
pub const IMAGE_PT: [f32; 2] = [360.0, 270.0];

/// Margins in points: left and right, top, bottom (the footer sits in the bottom margin).
const SIDE: f32 = 54.0;
const TOP: f32 = 46.0;
const BOTTOM: f32 = 50.0;
const GAP: f32 = 12.0;
const BODY: f32 = 9.5;
const LEAST_BODY: f32 = 7.0;
const LEAST_PLOT: f32 = 150.0;
const MOST_PLOT: f32 = 250.0;
const TITLE: f32 = 17.0;
const SMALL: f32 = 8.5;

const INK: [u8; 3] = [20, 20, 20];
const GREY: [u8; 3] = [110, 110, 110];
const RULE: [u8; 3] = [185, 185, 185];

/// What goes on one page.
pub(super) struct PageContent<'a> {
    pub lecture: &'a str,
    pub number: usize,
    pub count: usize,
    pub page: usize,
    pub pages: usize,
    pub title: &'a str,
    pub section: &'a str,
    pub text: &'a str,
    pub image: Image,
    pub plot: Option<&'a Plot>,
}

fn text_shape(at: [f32; 2], text: String, size: f32, colour: [u8; 3], anchor: Anchor) -> Shape {
    Shape::Text { at, text, size, colour, anchor, face: Face::Sans, rotated: false }
}

/// The header's shapes and where it ends.
fn header(fonts: &Fonts, c: &PageContent<'_>, width: f32) -> (Vec<Shape>, f32) {
    let mut line = format!("Step {} of {}", c.number, c.count);
    if !c.section.is_empty() {
        line = format!("{line} · {}", c.section);
    }
    let mut shapes = vec![text_shape([0.0, SMALL], line, SMALL, GREY, Anchor::Start)];
    let mut y = SMALL + 4.0;
    for l in wrap(fonts, Face::Sans, TITLE, c.title, width) {
        y += TITLE * 1.2;
        shapes.push(text_shape([0.0, y - 0.25 * TITLE], l, TITLE, INK, Anchor::Start));
    }
    y += 4.0;
    shapes.push(Shape::Rect { x: 0.0, y, w: width, h: 0.6, fill: RULE });
    (shapes, y + GAP)
}

/// The text at the largest body size that leaves the plot [`LEAST_PLOT`] (at the least
/// size if none does), and the room left under it.
fn fit_text(fonts: &Fonts, text: &str, width: f32, room: f32, has_plot: bool) -> (Laid, f32) {
    let need = if has_plot { LEAST_PLOT + GAP } else { 0.0 };
    let mut size = BODY;
    loop {
        let laid = lay_text(fonts, text, width, size);
        if laid.height + need <= room || size <= LEAST_BODY {
            let left = room - laid.height;
            return (laid, left);
        }
        size -= 0.5;
    }
}

/// Draws the page onto `surface`; `paper` is the page's size in points.
pub(super) fn draw_page(surface: &mut Surface, fonts: &Fonts, paper: [f32; 2], c: PageContent<'_>) {
    let width = paper[0] - 2.0 * SIDE;
    let (head, mut y) = header(fonts, &c, width);
    let frame = |shapes, height| Laid {
        width,
        height,
        area: [0.0, 0.0, width, height],
        x_range: [0.0, 1.0],
        y_range: [0.0, 1.0],
        shapes,
    };
    pdf::draw(surface, &frame(head, y), [SIDE, TOP], fonts);
    // The image, centred in the column.
    let x = SIDE + (width - IMAGE_PT[0]) / 2.0;
    if let Some(size) = Size::from_wh(IMAGE_PT[0], IMAGE_PT[1]) {
        surface.push_transform(&Transform::from_translate(x, TOP + y));
        surface.draw_image(c.image.clone(), size);
        surface.pop();
    }
    y += IMAGE_PT[1] + GAP;
    let bottom = paper[1] - BOTTOM - TOP;
    let (text, left) = fit_text(fonts, c.text, width, bottom - y, c.plot.is_some());
    pdf::draw(surface, &text, [SIDE, TOP + y], fonts);
    y += text.height + GAP;
    if let Some(p) = c.plot {
        let height = (left - GAP).clamp(LEAST_PLOT.min(left.max(60.0)), MOST_PLOT);
        pdf::draw(surface, &plot::layout(p, width, height), [SIDE, TOP + y], fonts);
    }
    footer(surface, fonts, paper, &c);
}

fn footer(surface: &mut Surface, fonts: &Fonts, paper: [f32; 2], c: &PageContent<'_>) {
    let width = paper[0] - 2.0 * SIDE;
    let shapes = vec![
        Shape::Rect { x: 0.0, y: 0.0, w: width, h: 0.6, fill: RULE },
        text_shape([0.0, 6.0 + SMALL], c.lecture.to_owned(), SMALL, GREY, Anchor::Start),
        text_shape([width, 6.0 + SMALL], format!("{} / {}", c.page, c.pages), SMALL, GREY, Anchor::End),
    ];
    let laid =
        Laid { width, height: 20.0, area: [0.0, 0.0, width, 20.0], x_range: [0.0, 1.0], y_range: [0.0, 1.0], shapes };
    pdf::draw(surface, &laid, [SIDE, paper[1] - BOTTOM + 14.0], fonts);
}
