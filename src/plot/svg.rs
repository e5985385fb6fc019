//! A laid-out plot as SVG: text as `<text>` (selectable, searchable), each curve a
//! `<polyline>` named by its `class`, and the plot area's rectangle carrying the data ranges
//! (`data-x-range`, `data-y-range`) so a reader can map every point back to data.

use std::fmt::Write as _;
use std::path::Path;

use super::model::{Dash, Rgb};
use super::shapes::{Anchor, Face, Laid, Shape};
use crate::files;

/// `laid` as an SVG document.
pub fn svg(laid: &Laid) -> String {
    let (w, h) = (laid.width, laid.height);
    let mut out = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
         width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n"
    );
    let (xr, yr) = (laid.x_range, laid.y_range);
    let mut clips = 0;
    let mut area_marked = false;
    for shape in &laid.shapes {
        match shape {
            Shape::Rect { x, y, w, h, fill } => {
                // The plot area (the second rectangle, at `area`) says where the data went.
                let data = if !area_marked && [*x, *y, *w, *h] == laid.area {
                    area_marked = true;
                    format!(
                        " class=\"plot-area\" data-x-range=\"{} {}\" data-y-range=\"{} {}\"",
                        xr[0], xr[1], yr[0], yr[1]
                    )
                } else {
                    String::new()
                };
                let _ = writeln!(
                    out,
                    "<rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" fill=\"{}\"{data}/>",
                    rgb(*fill)
                );
            }
            Shape::Polyline { points, colour, width, dash, class } => {
                let pts: Vec<String> = points.iter().map(|p| format!("{:.6},{:.6}", p[0], p[1])).collect();
                let _ = writeln!(
                    out,
                    "<polyline class=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{width}\"{} points=\"{}\"/>",
                    escape(class),
                    rgb(*colour),
                    dash_attributes(*dash, *width),
                    pts.join(" ")
                );
            }
            Shape::Circle { centre, radius, fill, outline } => {
                let stroke =
                    outline.map_or(String::new(), |(c, w)| format!(" stroke=\"{}\" stroke-width=\"{w}\"", rgb(c)));
                let _ = writeln!(
                    out,
                    "<circle cx=\"{:.4}\" cy=\"{:.4}\" r=\"{radius}\" fill=\"{}\"{stroke}/>",
                    centre[0],
                    centre[1],
                    rgb(*fill)
                );
            }
            Shape::Text { at, text, size, colour, anchor, face, rotated } => {
                let rotate =
                    if *rotated { format!(" transform=\"rotate(-90 {} {})\"", at[0], at[1]) } else { String::new() };
                let _ = writeln!(
                    out,
                    "<text x=\"{}\" y=\"{}\" font-family=\"{}\" font-size=\"{size}\" fill=\"{}\" text-anchor=\"{}\"{rotate}>{}</text>",
                    at[0],
                    at[1],
                    family(*face),
                    rgb(*colour),
                    anchor_name(*anchor),
                    escape(text)
                );
            }
            Shape::BeginClip { x, y, w, h } => {
                clips += 1;
                let _ = writeln!(
                    out,
                    "<clipPath id=\"clip{clips}\"><rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\"/></clipPath>\n<g clip-path=\"url(#clip{clips})\">"
                );
            }
            Shape::EndClip => out.push_str("</g>\n"),
        }
    }
    out.push_str("</svg>\n");
    out
}

/// Writes `laid` as SVG to `path` atomically.
pub fn write_svg(path: &Path, laid: &Laid) -> Result<(), files::FileError> {
    files::write_bytes(path, svg(laid).as_bytes())
}

fn rgb(c: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// The stroke attributes of `dash` ([`super::shapes::dash_pattern`], as every backend dashes).
fn dash_attributes(dash: Dash, width: f32) -> String {
    match super::shapes::dash_pattern(dash, width) {
        None => String::new(),
        Some(([on, off], round)) => {
            let cap = if round { " stroke-linecap=\"round\"" } else { "" };
            format!(" stroke-dasharray=\"{on} {off}\"{cap}")
        }
    }
}

fn family(face: Face) -> &'static str {
    match face {
        Face::Sans => "Ubuntu, 'Ubuntu Light', 'DejaVu Sans', sans-serif",
        Face::Mono => "Hack, 'DejaVu Sans Mono', monospace",
    }
}

fn anchor_name(anchor: Anchor) -> &'static str {
    match anchor {
        Anchor::Start => "start",
        Anchor::Middle => "middle",
        Anchor::End => "end",
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
