//! The probes' labels in presentation mode and on a projector: beside each pinned probe's
//! marker, the lecture step's term at that pixel and what explains it ("spec 0.00 · past
//! cut-off"), large enough to read from the back of the hall and never over the pixel.

use egui::{Pos2, Rect, Vec2, pos2, vec2};

use crate::inspect::{Column, Inspection, PHONG_CUT_OFF, SurfaceKind};
use crate::lecture::Plot;

/// What a label names: the lecture step's term (chosen by the plot the step brings
/// forward), or outside a lecture the stored code alone.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Term {
    /// The specular term (the lobes' steps).
    Specular,
    /// The rim term, or the cel band where cel replaces the lighting.
    RimCel,
    /// The linear sum before the encode (the gamma steps: linear 0.50 is stored as code 186).
    Linear,
    /// The first light's attenuation factor.
    Attenuation,
    Code,
}

impl Term {
    pub fn of(plot: Option<Plot>) -> Term {
        match plot {
            Some(Plot::Lobes) => Term::Specular,
            Some(Plot::RimCel) => Term::RimCel,
            Some(Plot::Transfer) => Term::Linear,
            Some(Plot::Attenuation) => Term::Attenuation,
            None => Term::Code,
        }
    }
}

/// A colour's largest channel: the term's size in one number.
fn largest(v: Option<[f64; 3]>) -> Option<f64> {
    v.map(|v| v.into_iter().fold(0.0, f64::max))
}

/// "code 128" for a grey, "code 200 180 160" otherwise.
fn code_text(code: [u8; 3]) -> String {
    if code[0] == code[1] && code[1] == code[2] {
        format!("code {}", code[0])
    } else {
        format!("code {} {} {}", code[0], code[1], code[2])
    }
}

/// The label of one probe in one view: the term's GPU value, then the flag that explains it
/// (Phong's cut-off for the specular term) or else the stored code.
pub fn label_text(i: &Inspection, term: Term) -> String {
    let gpu: &Column = &i.gpu;
    let code = code_text(gpu.code);
    if i.surface == SurfaceKind::Background {
        return format!("background · {code}");
    }
    let value = match term {
        Term::Specular => largest(gpu.specular).map(|v| format!("spec {v:.2}")),
        Term::RimCel => match gpu.cel_band {
            Some(band) => Some(format!("band {band:.0}")),
            None => largest(gpu.rim).map(|v| format!("rim {v:.2}")),
        },
        Term::Linear => largest(gpu.linear).map(|v| format!("linear {v:.2}")),
        Term::Attenuation => gpu.lights.first().map(|l| format!("atten {:.2}", l.attenuation)),
        Term::Code => None,
    };
    let cut_off = term == Term::Specular && gpu.flags.iter().any(|f| f.starts_with(PHONG_CUT_OFF));
    let why = if cut_off { "past cut-off".to_owned() } else { code };
    match value {
        Some(v) => format!("{v} · {why}"),
        None => why,
    }
}

/// How far a label keeps from its probed pixel: outside the marker's ring (radius 6), its
/// cross-hair ticks (to 14) and its number (to about 18, up and right).
pub const GAP: f32 = 20.0;

/// Where a label of `size` goes beside the marker at `centre`: right or left of it, below or
/// above, the first place inside `bounds` that overlaps no rectangle of `taken` (other labels,
/// other markers); else such a place moved inside `bounds` where that keeps it off the
/// marker; else the first inside `bounds`; else the first. Never over `centre`.
pub fn place(centre: Pos2, size: Vec2, bounds: Rect, taken: &[Rect]) -> Rect {
    let candidates = [
        Rect::from_min_size(pos2(centre.x + GAP, centre.y - size.y / 2.0), size),
        Rect::from_min_size(pos2(centre.x - GAP - size.x, centre.y - size.y / 2.0), size),
        Rect::from_min_size(pos2(centre.x + GAP, centre.y + GAP / 2.0), size),
        Rect::from_min_size(pos2(centre.x - GAP - size.x, centre.y + GAP / 2.0), size),
        Rect::from_min_size(pos2(centre.x + GAP, centre.y - GAP / 2.0 - size.y), size),
        Rect::from_min_size(pos2(centre.x - GAP - size.x, centre.y - GAP / 2.0 - size.y), size),
        Rect::from_min_size(pos2(centre.x - size.x / 2.0, centre.y + GAP), size),
        Rect::from_min_size(pos2(centre.x - size.x / 2.0, centre.y - GAP - size.y), size),
    ];
    let inside = |r: &Rect| bounds.contains_rect(*r);
    let free = |r: &Rect| !taken.iter().any(|t| t.intersects(*r));
    let marker = marker_rect(centre);
    // Near an edge: moved inside, unless that brings it over the marker.
    let moved: Vec<Rect> =
        candidates.iter().map(|r| move_inside(*r, bounds)).filter(|r| inside(r) && !r.intersects(marker)).collect();
    (candidates.iter().find(|r| inside(r) && free(r)))
        .or_else(|| moved.iter().find(|r| free(r)))
        .or_else(|| candidates.iter().chain(&moved).find(|r| inside(r)))
        .copied()
        .unwrap_or(candidates[0])
}

/// `r` moved the least way that puts it inside `bounds` (where it fits).
fn move_inside(r: Rect, bounds: Rect) -> Rect {
    let shift = |lo: f32, hi: f32, min: f32, max: f32| {
        if lo < min {
            min - lo
        } else if hi > max {
            (max - hi).max(min - lo)
        } else {
            0.0
        }
    };
    r.translate(vec2(
        shift(r.left(), r.right(), bounds.left(), bounds.right()),
        shift(r.top(), r.bottom(), bounds.top(), bounds.bottom()),
    ))
}

/// The square a marker covers (ring, ticks and number), which no label may cover.
pub fn marker_rect(centre: Pos2) -> Rect {
    Rect::from_center_size(centre, vec2(2.0 * GAP - 4.0, 2.0 * GAP - 4.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_keep_off_the_pixel_inside_the_bounds_and_apart() {
        let bounds = Rect::from_min_size(pos2(0.0, 0.0), vec2(400.0, 300.0));
        let size = vec2(120.0, 30.0);
        // Beside the marker, right of it, by default.
        let a = place(pos2(100.0, 100.0), size, bounds, &[]);
        assert_eq!(a.min, pos2(120.0, 85.0));
        // At the right edge it flips to the left.
        let b = place(pos2(390.0, 100.0), size, bounds, &[]);
        assert!(bounds.contains_rect(b) && b.max.x <= 390.0 - GAP, "{b:?}");
        // Two probes 16 pixels apart: the second label finds a place of its own.
        let (p, q) = (pos2(200.0, 150.0), pos2(200.0, 166.0));
        let first = place(p, size, bounds, &[marker_rect(q)]);
        let second = place(q, size, bounds, &[marker_rect(p), first]);
        assert!(!first.intersects(second), "{first:?} {second:?}");
        for (r, c) in [(a, pos2(100.0, 100.0)), (first, p), (second, q)] {
            assert!(!r.contains(c), "{r:?} covers {c:?}");
        }
        // Wider than either side of the marker: moved inside rather than cut by the edge.
        let (c, wide) = (pos2(250.0, 200.0), vec2(301.0, 30.0));
        let moved = place(c, wide, bounds, &[]);
        assert!(bounds.contains_rect(moved) && !moved.intersects(marker_rect(c)), "{moved:?}");
        // Nowhere fits: still never over the pixel.
        let tiny = Rect::from_min_size(pos2(0.0, 0.0), vec2(50.0, 20.0));
        assert!(!place(pos2(25.0, 10.0), size, tiny, &[]).contains(pos2(25.0, 10.0)));
    }
}
