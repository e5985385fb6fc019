//! A comparison of views: its layouts, parts, divider and difference, and its RON form.

use super::error::FigureError;
use super::heat::HeatMap;
use crate::scene::{Params, ParamsError};
use serde::{Deserialize, Serialize};

/// The letters of the views, in order.
pub const LETTERS: [char; 4] = ['A', 'B', 'C', 'D'];

/// How the views of a [`Comparison`] share the figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Layout {
    /// View A left of the divider, view B right of it, both rendered full size.
    Split,
    /// Two or three views next to each other, each W/N × H.
    SideBySide,
    /// Three or four views in a 2×2 grid (A B / C D), each W/2 × H/2.
    Grid,
    /// |A − B| as a heat map with a colour bar and its range.
    Difference,
}

impl Layout {
    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Layout::Split => "split",
            Layout::SideBySide => "side-by-side",
            Layout::Grid => "grid",
            Layout::Difference => "difference",
        }
    }

    /// How many views the layout takes, inclusive, and those words for errors.
    pub fn view_counts(self) -> (usize, usize, &'static str) {
        match self {
            Layout::Split | Layout::Difference => (2, 2, "exactly 2"),
            Layout::SideBySide => (2, 3, "2 or 3"),
            Layout::Grid => (3, 4, "3 or 4 (2×2; side-by-side for 2)"),
        }
    }
}

/// Where |A − B| is computed: the gamma figures differ in one and not in the other.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum DifferenceSpace {
    /// In linear light: each view's codes decoded by its own target and output encode.
    #[default]
    Linear,
    /// In the stored 8-bit codes.
    Codes,
    /// NVIDIA's perceptual ꟻLIP of the codes as displayed, 0..1, in its magma colours.
    Flip,
}

impl DifferenceSpace {
    /// The name on the command line and in the window.
    pub fn name(self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::Codes => "codes",
            Self::Flip => "FLIP",
        }
    }
}

fn half() -> f64 {
    0.5
}

/// Two to four views and how the figure shows them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Comparison {
    /// Views A, B, C, D in order; all are seen through view A's camera.
    pub views: Vec<Params>,
    pub layout: Layout,
    /// Split position as a fraction of the width, strictly between 0 and 1.
    #[serde(default = "half")]
    pub divider: f64,
    #[serde(default)]
    pub difference: DifferenceSpace,
    /// Draw the label chips.
    #[serde(default)]
    pub labels: bool,
    /// The linear or codes heat map's value at the top of its colour bar (the window's full
    /// scale); `None`: the largest difference. ꟻLIP's scale is always 0..1.
    #[serde(default)]
    pub full_scale: Option<f64>,
    /// The linear or codes heat map's colours (ꟻLIP keeps its own magma).
    #[serde(default)]
    pub heat_map: HeatMap,
}

/// A rectangle of the figure, in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl Rect {
    pub fn contains(&self, x: u32, y: u32) -> bool {
        x >= self.x && y >= self.y && x - self.x < self.width && y - self.y < self.height
    }
}

/// One view's place in the figure: it is rendered at `render_size` and its pixels at
/// `source` (in that render) fill `area` (in the figure).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Part {
    pub view: usize,
    pub render_size: (u32, u32),
    /// The top-left of `area` in the view's render.
    pub source: (u32, u32),
    pub area: Rect,
}

/// Checks a layout against a view count and a divider, before anything is loaded.
pub fn check_layout(layout: Layout, count: usize, divider: f64) -> Result<(), FigureError> {
    let (min, max, allowed) = layout.view_counts();
    if !(min..=max).contains(&count) {
        return Err(FigureError::ViewCount { layout: layout.name(), allowed, count });
    }
    if !(divider > 0.0 && divider < 1.0) {
        return Err(FigureError::Divider { value: divider });
    }
    Ok(())
}

/// Refuses a figure size that leaves a part empty (three views side by side in 2 pixels).
pub fn check_size(comparison: &Comparison, width: u32, height: u32) -> Result<(), FigureError> {
    crate::scene::check_size(width, height)?;
    if comparison.parts(width, height).iter().any(|p| p.render_size.0 == 0 || p.render_size.1 == 0) {
        return Err(FigureError::TooSmall { width, height });
    }
    Ok(())
}

impl Comparison {
    /// A comparison of `views` with the default divider (0.5), linear differences, no labels.
    pub fn new(views: Vec<Params>, layout: Layout) -> Self {
        Self {
            views,
            layout,
            divider: 0.5,
            difference: DifferenceSpace::Linear,
            labels: false,
            full_scale: None,
            heat_map: HeatMap::Viridis,
        }
    }

    pub fn validate(&self) -> Result<(), FigureError> {
        check_layout(self.layout, self.views.len(), self.divider)?;
        if let Some(value) = self.full_scale.filter(|s| !(s.is_finite() && *s > 0.0)) {
            return Err(FigureError::FullScale { value });
        }
        for (letter, view) in LETTERS.iter().zip(&self.views) {
            view.validate().map_err(|error| FigureError::View { letter: *letter, error })?;
        }
        Ok(())
    }

    /// Parses and validates a comparison (the `shadelab-compare` PNG chunk), at most 1 MiB.
    pub fn from_ron(text: &str) -> Result<Self, FigureError> {
        let max = crate::scene::MAX_PARAMS_BYTES;
        if text.len() > max {
            return Err(ParamsError::TooLarge { bytes: text.len(), max }.into());
        }
        let c: Comparison = ron::from_str(text).map_err(|e| FigureError::Parse(e.to_string()))?;
        c.validate()?;
        Ok(c)
    }

    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new().depth_limit(4).struct_names(false);
        // Plain data with finite floats cannot fail to serialise; fall back to a comment.
        ron::ser::to_string_pretty(self, config).unwrap_or_else(|e| format!("// {e}"))
    }

    /// Where each view goes in a `width × height` figure. Remainder pixels go to the first
    /// columns and rows, one each, so the parts tile the figure without gaps.
    pub fn parts(&self, width: u32, height: u32) -> Vec<Part> {
        let n = self.views.len() as u32;
        match self.layout {
            Layout::SideBySide => spans(width, n)
                .into_iter()
                .enumerate()
                .map(|(i, (x, w))| Part {
                    view: i,
                    render_size: (w, height),
                    source: (0, 0),
                    area: Rect { x, y: 0, width: w, height },
                })
                .collect(),
            Layout::Grid => {
                let (cols, rows) = (spans(width, 2), spans(height, 2));
                (0..self.views.len())
                    .map(|i| {
                        let ((x, w), (y, h)) = (cols[i % 2], rows[i / 2]);
                        Part { view: i, render_size: (w, h), source: (0, 0), area: Rect { x, y, width: w, height: h } }
                    })
                    .collect()
            }
            Layout::Split => {
                let split = self.split_column(width);
                let full = (width, height);
                vec![
                    Part {
                        view: 0,
                        render_size: full,
                        source: (0, 0),
                        area: Rect { x: 0, y: 0, width: split, height },
                    },
                    Part {
                        view: 1,
                        render_size: full,
                        source: (split, 0),
                        area: Rect { x: split, y: 0, width: width - split, height },
                    },
                ]
            }
            Layout::Difference => (0..2)
                .map(|i| Part {
                    view: i,
                    render_size: (width, height),
                    source: (0, 0),
                    area: Rect { x: 0, y: 0, width, height },
                })
                .collect(),
        }
    }

    /// The first column of view B in a split figure.
    pub fn split_column(&self, width: u32) -> u32 {
        ((self.divider * f64::from(width)).round() as u32).min(width)
    }
}

/// `total` cut into `n` spans (start, length), the first `total % n` one pixel longer.
fn spans(total: u32, n: u32) -> Vec<(u32, u32)> {
    let (base, extra) = (total / n, total % n);
    let mut start = 0;
    (0..n)
        .map(|i| {
            let len = base + u32::from(i < extra);
            let span = (start, len);
            start += len;
            span
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cmp(n: usize, layout: Layout) -> Comparison {
        Comparison::new(vec![Params::default(); n], layout)
    }

    #[test]
    fn parts_tile_the_figure_without_gaps() {
        for (layout, n, w, h) in
            [(Layout::SideBySide, 3, 802, 600), (Layout::SideBySide, 2, 801, 5), (Layout::Grid, 4, 9, 7)]
        {
            let parts = cmp(n, layout).parts(w, h);
            let covered: u64 = parts.iter().map(|p| u64::from(p.area.width) * u64::from(p.area.height)).sum();
            assert_eq!(covered, u64::from(w) * u64::from(h), "{layout:?}");
            for y in 0..h {
                for x in (0..w).step_by(1) {
                    assert_eq!(parts.iter().filter(|p| p.area.contains(x, y)).count(), 1, "{layout:?} ({x}, {y})");
                }
            }
            assert!(parts.iter().all(|p| p.render_size == (p.area.width, p.area.height)));
        }
        let widths: Vec<u32> = cmp(3, Layout::SideBySide).parts(802, 10).iter().map(|p| p.area.width).collect();
        assert_eq!(widths, [268, 267, 267]);
    }

    #[test]
    fn bad_combinations_are_refused() {
        let e = |c: Comparison| c.validate().err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e(cmp(3, Layout::Split)).contains("split takes exactly 2 views; got 3"));
        assert!(e(cmp(4, Layout::SideBySide)).contains("side-by-side takes 2 or 3 views; got 4"));
        assert!(e(cmp(2, Layout::Grid)).contains("grid takes 3 or 4"));
        assert!(e(cmp(1, Layout::Difference)).contains("exactly 2"));
        assert!(e(cmp(5, Layout::Grid)).contains("got 5"));
        for d in [0.0, 1.0, -0.5, f64::NAN] {
            let c = Comparison { divider: d, ..cmp(2, Layout::Split) };
            assert!(e(c).contains("divider"), "{d}");
        }
        let mut bad = cmp(2, Layout::Split);
        bad.views[1].ambient = -1.0;
        assert!(e(bad).starts_with("view B: ambient"));
        assert!(cmp(4, Layout::Grid).validate().is_ok());
    }

    #[test]
    fn ron_round_trips() {
        let mut c = cmp(2, Layout::Difference);
        c.views[1].rim.enabled = true;
        c.difference = DifferenceSpace::Codes;
        assert_eq!(Comparison::from_ron(&c.to_ron()).unwrap(), c);
        assert!(Comparison::from_ron("(views: [], layout: Split)").is_err());
    }
}
