//! A [`Plot`] laid out at a size as [`Shape`]s: title, key rows, axes with ticks and labels,
//! the items clipped to the plot area. Every file backend draws this one layout.

use super::model::{Dash, Item, Plot, Sample};
use super::palette::{AXIS, BACKGROUND, PLOT_AREA, TEXT};
use super::shapes::{Anchor, Face, Laid, Shape};
use super::text::width as text_width;
use super::ticks::{Ticks, ticks};

/// The sizes of a layout's parts, in output units, from its scale (1 at 640×400).
struct Sizes {
    scale: f32,
    title: f32,
    text: f32,
    margin: f32,
}

impl Sizes {
    fn new(width: f32, height: f32) -> Sizes {
        // Never below 0.8: text stays readable in a sweep frame or a handout column.
        let scale = (width / 640.0).min(height / 400.0).clamp(0.8, 4.0);
        Sizes { scale, title: 14.0 * scale, text: 11.0 * scale, margin: 10.0 * scale }
    }
}

/// `plot` laid out in a `width` × `height` box (SVG user units, pixels or PDF points).
pub fn layout(plot: &Plot, width: f32, height: f32) -> Laid {
    let s = Sizes::new(width, height);
    let mut shapes = vec![Shape::Rect { x: 0.0, y: 0.0, w: width, h: height, fill: BACKGROUND }];
    let mut y = s.margin + s.title;
    shapes.push(text([s.margin, y], &plot.title, s.title, TEXT, Anchor::Start));
    y = key_rows(plot, &s, width, y + 0.6 * s.title, &mut shapes);
    let (xr, yr) = bounds(plot);
    let (xt, yt) = (ticks(xr, plot.x.log), ticks(yr, plot.y.log));
    let label_w = yt.labels.iter().map(|l| text_width(l, s.text, Face::Sans)).fold(0.0, f32::max);
    let left = s.margin + 1.4 * s.text + label_w + 0.5 * s.text;
    let bottom = height - s.margin - 2.8 * s.text;
    let area = [left, y, (width - s.margin - left).max(1.0), (bottom - y).max(1.0)];
    let map = Map { area, x: xr, y: yr };
    shapes.push(Shape::Rect { x: area[0], y: area[1], w: area[2], h: area[3], fill: PLOT_AREA });
    axes(&map, (&xt, &yt), &s, &mut shapes);
    let mut axis_label = |at, label: &str, rotated| {
        shapes.push(Shape::Text {
            at,
            text: label.to_owned(),
            size: s.text,
            colour: TEXT,
            anchor: Anchor::Middle,
            face: Face::Sans,
            rotated,
        });
    };
    axis_label([area[0] + area[2] / 2.0, height - s.margin], &plot.x.label, false);
    axis_label([s.margin + s.text, area[1] + area[3] / 2.0], &plot.y.label, true);
    shapes.push(Shape::BeginClip { x: area[0], y: area[1], w: area[2], h: area[3] });
    for item in &plot.items {
        item_shapes(item, &map, &s, &mut shapes);
    }
    shapes.push(Shape::EndClip);
    Laid { width, height, area, x_range: xr, y_range: yr, shapes }
}

/// f32 output coordinates as a polyline's f64 points.
fn wide(points: &[[f32; 2]]) -> Vec<[f64; 2]> {
    points.iter().map(|p| p.map(f64::from)).collect()
}

fn text(at: [f32; 2], text: &str, size: f32, colour: super::Rgb, anchor: Anchor) -> Shape {
    Shape::Text { at, text: text.to_owned(), size, colour, anchor, face: Face::Sans, rotated: false }
}

/// The key as rows under the title, each entry its sample then its text, wrapped to `width`;
/// returns where the rows end.
fn key_rows(plot: &Plot, s: &Sizes, width: f32, top: f32, shapes: &mut Vec<Shape>) -> f32 {
    let sample_w = 22.0 * s.scale;
    let (mut x, mut y) = (s.margin, top + s.text);
    for entry in &plot.key {
        let w = if entry.sample == Sample::None { 0.0 } else { sample_w + 0.4 * s.text };
        // With room to spare: an SVG viewer without egui's font draws a wider fallback.
        let w = w + 1.15 * text_width(&entry.text, s.text, Face::Sans);
        if x > s.margin && x + w > width - s.margin {
            (x, y) = (s.margin, y + 1.4 * s.text);
        }
        let mid = y - 0.35 * s.text;
        let c = entry.colour;
        match entry.sample {
            Sample::Line(dash) => shapes.push(Shape::Polyline {
                points: wide(&[[x, mid], [x + sample_w, mid]]),
                colour: c,
                width: 2.0 * s.scale,
                dash,
                class: "key".into(),
            }),
            Sample::Point => shapes.push(Shape::Circle {
                centre: [x + sample_w / 2.0, mid],
                radius: 4.0 * s.scale,
                fill: c,
                outline: None,
            }),
            Sample::Mark => shapes.push(Shape::Polyline {
                points: wide(&[[x + sample_w / 2.0, mid - 0.5 * s.text], [x + sample_w / 2.0, mid + 0.5 * s.text]]),
                colour: c,
                width: 1.5 * s.scale,
                dash: Dash::Solid,
                class: "key".into(),
            }),
            Sample::None => {}
        }
        let tx = if entry.sample == Sample::None { x } else { x + sample_w + 0.4 * s.text };
        shapes.push(text([tx, y], &entry.text, s.text, c, Anchor::Start));
        x += w + 1.2 * s.text;
    }
    y + 0.8 * s.text
}

/// The data's ranges: every point and vertical line, with egui_plot's 5 % margin.
fn bounds(plot: &Plot) -> ([f64; 2], [f64; 2]) {
    let (mut x, mut y) = ([f64::INFINITY, f64::NEG_INFINITY], [f64::INFINITY, f64::NEG_INFINITY]);
    for item in &plot.items {
        let points: &[[f64; 2]] = match item {
            Item::Line { points, .. } => points,
            Item::Points { at, .. } | Item::Probe { at, .. } => at,
            Item::VLine { x: vx, .. } => {
                if vx.is_finite() {
                    x = [x[0].min(*vx), x[1].max(*vx)];
                }
                &[]
            }
        };
        for p in points.iter().filter(|p| p[0].is_finite() && p[1].is_finite()) {
            x = [x[0].min(p[0]), x[1].max(p[0])];
            y = [y[0].min(p[1]), y[1].max(p[1])];
        }
    }
    let widen = |r: [f64; 2]| {
        if !r[0].is_finite() {
            return [0.0, 1.0];
        }
        let pad = if r[1] > r[0] { 0.05 * (r[1] - r[0]) } else { 0.5 };
        [r[0] - pad, r[1] + pad]
    };
    (widen(x), widen(y))
}

/// Data to output coordinates over the plot area (y up in data, down in the output).
struct Map {
    area: [f32; 4],
    x: [f64; 2],
    y: [f64; 2],
}

impl Map {
    fn at64(&self, p: [f64; 2]) -> [f64; 2] {
        let fx = (p[0] - self.x[0]) / (self.x[1] - self.x[0]);
        let fy = (p[1] - self.y[0]) / (self.y[1] - self.y[0]);
        [
            f64::from(self.area[0]) + fx * f64::from(self.area[2]),
            f64::from(self.area[1]) + (1.0 - fy) * f64::from(self.area[3]),
        ]
    }

    fn at(&self, p: [f64; 2]) -> [f32; 2] {
        self.at64(p).map(|v| v as f32)
    }
}

/// Grid lines and tick labels of both axes.
fn axes(map: &Map, (xt, yt): (&Ticks, &Ticks), s: &Sizes, shapes: &mut Vec<Shape>) {
    let [ax, ay, aw, ah] = map.area;
    let grid = |points| Shape::Polyline {
        points,
        colour: AXIS,
        width: 0.6 * s.scale,
        dash: Dash::Solid,
        class: "grid".into(),
    };
    for (v, label) in xt.values.iter().zip(&xt.labels) {
        let x = map.at([*v, map.y[0]])[0];
        shapes.push(grid(wide(&[[x, ay], [x, ay + ah]])));
        shapes.push(text([x, ay + ah + 1.2 * s.text], label, s.text, TEXT, Anchor::Middle));
    }
    for (v, label) in yt.values.iter().zip(&yt.labels) {
        let y = map.at([map.x[0], *v])[1];
        shapes.push(grid(wide(&[[ax, y], [ax + aw, y]])));
        shapes.push(text([ax - 0.4 * s.text, y + 0.35 * s.text], label, s.text, TEXT, Anchor::End));
    }
}

fn item_shapes(item: &Item, map: &Map, s: &Sizes, shapes: &mut Vec<Shape>) {
    match item {
        Item::Line { name, points, colour, width, dash } => shapes.push(Shape::Polyline {
            points: points.iter().map(|p| map.at64(*p)).collect(),
            colour: *colour,
            width: width * s.scale,
            dash: *dash,
            class: name.clone(),
        }),
        Item::VLine { name, x, colour } => {
            let px = map.at([*x, map.y[0]])[0];
            let (top, bottom) = (map.area[1], map.area[1] + map.area[3]);
            shapes.push(Shape::Polyline {
                points: wide(&[[px, top], [px, bottom]]),
                colour: *colour,
                width: s.scale,
                dash: Dash::Solid,
                class: name.clone(),
            });
        }
        Item::Points { at, radius, colour, .. } => {
            for p in at {
                shapes.push(Shape::Circle {
                    centre: map.at(*p),
                    radius: radius * s.scale,
                    fill: *colour,
                    outline: None,
                });
            }
        }
        Item::Probe { label, at, colour, .. } => {
            for p in at {
                let c = map.at(*p);
                let rim = Some(([0, 0, 0], 2.0 * s.scale));
                shapes.push(Shape::Circle { centre: c, radius: 4.5 * s.scale, fill: *colour, outline: rim });
                shapes.push(text([c[0] + 6.0 * s.scale, c[1] - 4.0 * s.scale], label, s.text, *colour, Anchor::Start));
            }
        }
    }
}
