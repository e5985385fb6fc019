//! The lecturer's pen: strokes on the viewport's image (`crate::annotate` says where they
//! land), its colours and widths, and what clears them.

use crate::annotate::{ImagePoint, Stroke};

/// The pen's colours: white and three of Okabe and Ito's colour-vision-safe set (yellow, sky
/// blue, vermillion stay apart under protanopia, deuteranopia and tritanopia); every stroke
/// has a dark rim (`annotate::OUTLINE`), so each reads on the dark background and on a
/// bright highlight alike.
pub const PEN_COLOURS: [(&str, [u8; 3]); 4] = [
    ("white", [255, 255, 255]),
    ("yellow", [240, 228, 66]),
    ("sky blue", [86, 180, 233]),
    ("vermillion", [213, 94, 0]),
];

/// The pen's widths in points on the screen where the stroke is drawn (stored in render
/// heights, so it scales with the image afterwards).
pub const PEN_WIDTHS: [(&str, f32); 3] = [("thin", 2.0), ("medium", 4.0), ("thick", 8.0)];

/// The pen and its strokes.
#[derive(Debug, Clone, Default)]
pub struct Pen {
    /// Left-drag on the viewport draws (and never orbits or probes).
    pub on: bool,
    pub strokes: Vec<Stroke>,
    /// Indices into [`PEN_COLOURS`] and [`PEN_WIDTHS`].
    pub colour: usize,
    pub width: usize,
    /// Keep the strokes when the lecture's step changes.
    pub keep: bool,
    /// The last stroke is still being drawn.
    pub(super) drawing: bool,
    /// The window it is drawn in (the main window or console, or the projector): only that
    /// window's input extends or ends it.
    pub(super) drawn_in: Option<egui::ViewportId>,
}

impl Pen {
    pub fn colour_rgb(&self) -> [u8; 3] {
        PEN_COLOURS[self.colour.min(PEN_COLOURS.len() - 1)].1
    }

    pub fn width_points(&self) -> f32 {
        PEN_WIDTHS[self.width.min(PEN_WIDTHS.len() - 1)].1
    }

    pub fn clear(&mut self) {
        self.strokes.clear();
        self.drawing = false;
    }

    /// Removes the newest stroke.
    pub fn remove_last(&mut self) {
        self.strokes.pop();
        self.drawing = false;
    }

    /// The lecture moved to a step: the strokes were about the last one (unless kept).
    pub fn step_changed(&mut self) {
        if !self.keep {
            self.clear();
        }
    }

    /// Starts a stroke in `part` at `point`, `width` render heights wide.
    pub(super) fn begin(&mut self, part: usize, point: ImagePoint, width: f32) {
        let colour = self.colour_rgb();
        self.strokes.push(Stroke { part, colour, width, points: vec![point] });
        self.drawing = true;
    }

    /// Adds a point to the stroke being drawn once it is `min_step` (render heights) from the
    /// last one, so a still pointer adds nothing.
    pub(super) fn extend(&mut self, point: ImagePoint, min_step: f32) {
        let Some(stroke) = self.strokes.last_mut().filter(|_| self.drawing) else { return };
        let far = stroke.points.last().is_none_or(|last| distance(*last, point) >= min_step);
        if far {
            stroke.points.push(point);
        }
    }

    pub(super) fn end(&mut self) {
        self.drawing = false;
    }

    /// Removes every stroke of `part` passing within `radius` (render heights) of `point`.
    /// Returns whether one was.
    pub fn erase_near(&mut self, part: usize, point: ImagePoint, radius: f32) -> bool {
        let before = self.strokes.len();
        self.strokes.retain(|s| s.part != part || distance_to_stroke(&s.points, point) > radius + s.width / 2.0);
        self.drawing = false;
        self.strokes.len() != before
    }
}

fn distance(a: ImagePoint, b: ImagePoint) -> f32 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The distance from `p` to the nearest point of a polyline (one point: to it).
fn distance_to_stroke(points: &[ImagePoint], p: ImagePoint) -> f32 {
    let segment = |a: ImagePoint, b: ImagePoint| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
        distance([a[0] + t * dx, a[1] + t * dy], p)
    };
    match points {
        [] => f32::INFINITY,
        [a] => distance(*a, p),
        _ => points.windows(2).map(|w| segment(w[0], w[1])).fold(f32::INFINITY, f32::min),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stroke_grows_by_steps_and_the_eraser_takes_what_it_touches() {
        let mut pen = Pen { colour: 2, ..Default::default() };
        pen.begin(1, [0.0, 0.0], 0.01);
        pen.extend([0.001, 0.0], 0.005);
        pen.extend([0.1, 0.0], 0.005);
        pen.end();
        pen.extend([0.2, 0.0], 0.005);
        assert_eq!(pen.strokes[0].points, vec![[0.0, 0.0], [0.1, 0.0]]);
        assert_eq!(pen.strokes[0].colour, PEN_COLOURS[2].1);
        pen.begin(0, [0.05, 0.02], 0.01);
        pen.end();
        // Another part's stroke is not touched; near the segment's middle it is.
        assert!(!pen.erase_near(1, [0.05, 0.1], 0.02));
        assert!(pen.erase_near(1, [0.05, 0.02], 0.02));
        assert_eq!(pen.strokes.len(), 1);
        assert_eq!(pen.strokes[0].part, 0);
    }

    #[test]
    fn a_step_change_clears_unless_kept() {
        let mut pen = Pen::default();
        pen.begin(0, [0.0, 0.0], 0.01);
        pen.keep = true;
        pen.step_changed();
        assert_eq!(pen.strokes.len(), 1);
        pen.keep = false;
        pen.step_changed();
        assert!(pen.strokes.is_empty());
    }
}
