//! The inspection as a readable table: rows = inputs and terms, columns GPU f32 | f64 at
//! GPU inputs | f64 exact; colours and vectors as `[r, g, b]` with 4 decimals.

use std::fmt::Write;

use super::types::{Column, Inputs, Inspection, SurfaceKind, Vec3};
use crate::scene::TextureFormat;
use crate::shading::{linear_to_srgb, store_code};

const LABEL: usize = 22;
const CELL: usize = 28;

/// A column as the table reads it: its inputs (none on the background) and its values.
type Source<'a> = Option<(Option<&'a Inputs>, &'a Column)>;

/// One cell: its text, and for a colour the 8-bit sRGB colour a swatch shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    pub text: String,
    pub swatch: Option<[u8; 3]>,
}

/// One row of the table: the same rows make the text table and the window's panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub label: String,
    pub cells: [Cell; 3],
}

pub fn vec3(v: Vec3) -> String {
    format!("[{:.4}, {:.4}, {:.4}]", v[0], v[1], v[2])
}

fn text(text: String) -> Cell {
    Cell { text, swatch: None }
}

fn scalar(x: f64) -> Cell {
    text(format!("{x:.6}"))
}

fn plain(v: Vec3) -> Cell {
    text(vec3(v))
}

/// A colour in linear light, its swatch as an sRGB display shows that light.
fn light(v: Vec3) -> Cell {
    let code = |x: f64| store_code(linear_to_srgb(x), TextureFormat::Unorm);
    Cell { text: vec3(v), swatch: Some(v.map(code)) }
}

/// A colour already encoded (0..1 as stored): its swatch is those codes.
fn encoded(v: Vec3) -> Cell {
    Cell { text: vec3(v), swatch: Some(v.map(|x| store_code(x, TextureFormat::Unorm))) }
}

fn none() -> Cell {
    text("—".to_owned())
}

fn opt<T>(v: Option<T>, f: impl Fn(T) -> Cell) -> Cell {
    v.map_or_else(none, f)
}

struct Table<'a> {
    sources: [Source<'a>; 3],
    rows: Vec<Row>,
}

impl Table<'_> {
    fn push(&mut self, label: &str, cells: [Cell; 3]) {
        self.rows.push(Row { label: label.to_owned(), cells });
    }

    /// A row of the columns' inputs; `—` where a column has none.
    fn input(&mut self, label: &str, f: impl Fn(&Inputs) -> Cell) {
        let cells = self.sources.map(|s| opt(s.and_then(|(i, _)| i), &f));
        self.push(label, cells);
    }

    /// [`Table::input`], left out where no column has a value (the other model's cosine).
    fn input_if_any(&mut self, label: &str, f: impl Fn(&Inputs) -> Option<Cell>) {
        let cells = self.sources.map(|s| s.and_then(|(i, _)| i).and_then(&f));
        if cells.iter().any(Option::is_some) {
            self.push(label, cells.map(|c| c.unwrap_or_else(none)));
        }
    }

    fn value(&mut self, label: &str, f: impl Fn(&Column) -> Cell) {
        let cells = self.sources.map(|s| opt(s.map(|(_, c)| c), &f));
        self.push(label, cells);
    }
}

/// The column heads, in order.
pub const HEADS: [&str; 3] = ["GPU f32", "f64 at GPU inputs", "f64 exact"];
/// The rows: inputs, per-light values, then the terms, linear, encoded and code.
pub fn rows(i: &Inspection) -> Vec<Row> {
    let sources: [Source; 3] = [
        Some((i.inputs.as_ref(), &i.gpu)),
        i.f64_at_gpu_inputs.as_ref().map(|c| (c.inputs.as_ref(), c)),
        i.f64_exact.as_ref().map(|c| (c.inputs.as_ref(), c)),
    ];
    let mut t = Table { sources, rows: Vec::new() };
    t.input("position", |x| plain(x.position));
    t.input("N", |x| plain(x.normal));
    t.input("V", |x| plain(x.view));
    t.input("N·V", |x| scalar(x.n_dot_v));
    t.input("UV", |x| text(format!("[{:.4}, {:.4}]", x.uv[0], x.uv[1])));
    t.input("texel raw", |x| opt(x.texel_raw, plain));
    t.input("texel decoded", |x| opt(x.texel_decoded, light));
    t.input_if_any("specular map", |x| x.specular_map.map(scalar));
    let lights = sources.iter().flatten().map(|(_, c)| c.lights.len()).max().unwrap_or(0);
    for k in 0..lights {
        let n = k + 1;
        let at = move |x: &Inputs| x.lights.get(k).cloned();
        t.input(&format!("light {n} L"), |x| opt(at(x), |l| plain(l.l)));
        t.input(&format!("light {n} distance"), |x| opt(at(x), |l| scalar(l.distance)));
        t.input(&format!("light {n} N·L"), |x| opt(at(x), |l| scalar(l.n_dot_l)));
        t.input_if_any(&format!("light {n} N·H"), |x| at(x).and_then(|l| l.n_dot_h).map(scalar));
        t.input_if_any(&format!("light {n} R·V"), |x| at(x).and_then(|l| l.r_dot_v).map(scalar));
        t.value(&format!("light {n} attenuation"), |c| opt(c.lights.get(k), |l| scalar(l.attenuation)));
        t.value(&format!("light {n} diffuse"), |c| opt(c.lights.get(k), |l| light(l.diffuse)));
        t.value(&format!("light {n} specular"), |c| opt(c.lights.get(k), |l| light(l.specular)));
    }
    t.value("ambient", |c| opt(c.ambient, light));
    t.value("diffuse", |c| opt(c.diffuse, light));
    t.value("specular", |c| opt(c.specular, light));
    t.value("rim", |c| opt(c.rim, light));
    t.value("cel", |c| opt(c.cel, light));
    t.value("cel band", |c| opt(c.cel_band, |b| text(format!("{b}"))));
    t.value("linear", |c| opt(c.linear, light));
    t.value("encoded", |c| opt(c.encoded, encoded));
    t.value("code", |c| Cell { text: format!("[{}, {}, {}]", c.code[0], c.code[1], c.code[2]), swatch: Some(c.code) });
    t.rows
}

/// The heading line: pixel, size, surface.
pub fn heading(i: &Inspection) -> String {
    let surface = match i.surface {
        SurfaceKind::Sphere => "sphere",
        SurfaceKind::Floor => "floor",
        SurfaceKind::Model => "model",
        SurfaceKind::Background => "background",
    };
    format!("pixel ({}, {}) of {}×{}: {surface}", i.pixel[0], i.pixel[1], i.size[0], i.size[1])
}

/// Every flag with its column's head, then the notes.
pub fn flag_lines(i: &Inspection) -> Vec<String> {
    let columns = [Some(&i.gpu), i.f64_at_gpu_inputs.as_ref(), i.f64_exact.as_ref()];
    let mut lines: Vec<String> = HEADS
        .iter()
        .zip(columns)
        .flat_map(|(head, c)| {
            c.into_iter().flat_map(move |c| c.flags.iter().map(move |f| format!("flag ({head}): {f}")))
        })
        .collect();
    lines.extend(i.notes.iter().map(|n| format!("note: {n}")));
    lines
}

pub fn render(i: &Inspection) -> String {
    let mut out = heading(i) + "\n";
    if i.f64_exact.is_none() {
        out.push_str("the exact ray through the pixel centre misses (f64 exact: background)\n");
    }
    let mut line = |label: &str, cells: [&str; 3]| {
        let _ = writeln!(out, "{label:LABEL$} {:CELL$} {:CELL$} {}", cells[0], cells[1], cells[2]);
    };
    line("", HEADS);
    for row in rows(i) {
        line(&row.label, row.cells.each_ref().map(|c| c.text.as_str()));
    }
    for f in flag_lines(i) {
        out.push_str(&f);
        out.push('\n');
    }
    out.push_str(&tolerance_line(i));
    out
}

pub fn tolerance_line(i: &Inspection) -> String {
    let tol = &i.tolerance;
    let b = &tol.at_gpu_inputs;
    format!(
        "tolerance (GPU vs f64 at GPU inputs, {}): direction {:e}, distance {:e} rel, cosine {:e}, \
         attenuation {:e} rel, terms {:e}, linear {:e}, encoded {:e}, code {}; vs f64 exact: code {} \
         (more than 2 px from a silhouette)\n",
        tol.device,
        b.direction,
        b.distance,
        b.cosine,
        b.attenuation,
        b.term,
        b.linear,
        b.encoded,
        b.code,
        tol.code_vs_exact
    )
}
