//! The inspection as a readable table: rows = inputs and terms, columns GPU f32 | f64 at
//! GPU inputs | f64 exact; colours and vectors as `[r, g, b]` with 4 decimals.

use std::fmt::Write;

use super::{Column, Inputs, Inspection, Vec3};

const LABEL: usize = 22;
const CELL: usize = 28;
const HEADS: [&str; 3] = ["GPU f32", "f64 at GPU inputs", "f64 exact"];

/// A column as the table reads it: its inputs (none on the background) and its values.
type Source<'a> = Option<(Option<&'a Inputs>, &'a Column)>;

pub fn vec3(v: Vec3) -> String {
    format!("[{:.4}, {:.4}, {:.4}]", v[0], v[1], v[2])
}

fn scalar(x: f64) -> String {
    format!("{x:.6}")
}

fn opt<T>(v: Option<T>, f: impl Fn(T) -> String) -> String {
    v.map_or_else(|| "—".to_owned(), f)
}

struct Table<'a> {
    sources: [Source<'a>; 3],
    out: String,
}

impl Table<'_> {
    fn line(&mut self, label: &str, cells: [String; 3]) {
        let _ = writeln!(self.out, "{label:LABEL$} {:CELL$} {:CELL$} {}", cells[0], cells[1], cells[2]);
    }

    /// A row of the columns' inputs; `—` where a column has none.
    fn input(&mut self, label: &str, f: impl Fn(&Inputs) -> String) {
        let cells = self.sources.map(|s| opt(s.and_then(|(i, _)| i), &f));
        self.line(label, cells);
    }

    /// [`Table::input`], left out where no column has a value (the other model's cosine).
    fn input_if_any(&mut self, label: &str, f: impl Fn(&Inputs) -> Option<String>) {
        let cells = self.sources.map(|s| s.and_then(|(i, _)| i).and_then(&f));
        if cells.iter().any(Option::is_some) {
            self.line(label, cells.map(|c| c.unwrap_or_else(|| "—".to_owned())));
        }
    }

    fn value(&mut self, label: &str, f: impl Fn(&Column) -> String) {
        let cells = self.sources.map(|s| opt(s.map(|(_, c)| c), &f));
        self.line(label, cells);
    }
}

pub fn render(i: &Inspection) -> String {
    let sources: [Source; 3] = [
        Some((i.inputs.as_ref(), &i.gpu)),
        i.f64_at_gpu_inputs.as_ref().map(|c| (c.inputs.as_ref(), c)),
        i.f64_exact.as_ref().map(|c| (c.inputs.as_ref(), c)),
    ];
    let mut t = Table { sources, out: String::new() };
    let surface = serde_json::to_value(i.surface).ok().and_then(|v| v.as_str().map(str::to_owned)).unwrap_or_default();
    let _ = writeln!(t.out, "pixel ({}, {}) of {}×{}: {surface}", i.pixel[0], i.pixel[1], i.size[0], i.size[1]);
    if i.f64_exact.is_none() {
        t.out.push_str("the exact ray through the pixel centre misses (f64 exact: background)\n");
    }
    t.line("", HEADS.map(str::to_owned));
    t.input("position", |x| vec3(x.position));
    t.input("N", |x| vec3(x.normal));
    t.input("V", |x| vec3(x.view));
    t.input("N·V", |x| scalar(x.n_dot_v));
    t.input("UV", |x| format!("[{:.4}, {:.4}]", x.uv[0], x.uv[1]));
    t.input("texel raw", |x| opt(x.texel_raw, vec3));
    t.input("texel decoded", |x| opt(x.texel_decoded, vec3));
    let lights = sources.iter().flatten().map(|(_, c)| c.lights.len()).max().unwrap_or(0);
    for k in 0..lights {
        let n = k + 1;
        let light = move |x: &Inputs| x.lights.get(k).cloned();
        t.input(&format!("light {n} L"), |x| opt(light(x), |l| vec3(l.l)));
        t.input(&format!("light {n} distance"), |x| opt(light(x), |l| scalar(l.distance)));
        t.input(&format!("light {n} N·L"), |x| opt(light(x), |l| scalar(l.n_dot_l)));
        t.input_if_any(&format!("light {n} N·H"), |x| light(x).and_then(|l| l.n_dot_h).map(scalar));
        t.input_if_any(&format!("light {n} R·V"), |x| light(x).and_then(|l| l.r_dot_v).map(scalar));
        t.value(&format!("light {n} attenuation"), |c| opt(c.lights.get(k), |l| scalar(l.attenuation)));
        t.value(&format!("light {n} diffuse"), |c| opt(c.lights.get(k), |l| vec3(l.diffuse)));
        t.value(&format!("light {n} specular"), |c| opt(c.lights.get(k), |l| vec3(l.specular)));
    }
    t.value("ambient", |c| opt(c.ambient, vec3));
    t.value("diffuse", |c| opt(c.diffuse, vec3));
    t.value("specular", |c| opt(c.specular, vec3));
    t.value("rim", |c| opt(c.rim, vec3));
    t.value("cel", |c| opt(c.cel, vec3));
    t.value("cel band", |c| opt(c.cel_band, |b| format!("{b}")));
    t.value("linear", |c| opt(c.linear, vec3));
    t.value("encoded", |c| opt(c.encoded, vec3));
    t.value("code", |c| format!("[{}, {}, {}]", c.code[0], c.code[1], c.code[2]));
    for (head, source) in HEADS.iter().zip(sources) {
        for flag in source.iter().flat_map(|(_, c)| &c.flags) {
            let _ = writeln!(t.out, "flag ({head}): {flag}");
        }
    }
    for note in &i.notes {
        let _ = writeln!(t.out, "note: {note}");
    }
    t.out.push_str(&tolerance_line(i));
    t.out
}

fn tolerance_line(i: &Inspection) -> String {
    let tol = &i.tolerance;
    let b = &tol.at_gpu_inputs;
    format!(
        "tolerance (GPU vs f64 at GPU inputs, {}): direction {:.0e}, distance {:.0e} rel, cosine {:.0e}, \
         attenuation {:.0e} rel, terms {:.0e}, linear {:.0e}, encoded {:.0e}, code {}; vs f64 exact: code {} \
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
