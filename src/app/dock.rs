//! The pixel inspector docked below the viewport: its remembered height and collapsed state,
//! and where probes move when the viewport's size changes (the panel opening shrinks it), so
//! each stays on the surface point it was put on.

use serde::{Deserialize, Serialize};

/// The open panel's height when nothing is remembered, in points.
pub const DEFAULT_HEIGHT: f32 = 220.0;
/// The panel's least height: its header and a few rows of a table.
pub const MIN_HEIGHT: f32 = 80.0;
/// The panel's largest share of the space the viewport and it share: the image stays the
/// larger part.
pub const MAX_SHARE: f32 = 0.5;

/// The docked inspector's state that comes back on the next start.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct InspectorDock {
    /// The open panel's height in points (its top edge drags it).
    pub height: f32,
    /// Only the header row shows; the viewport takes the rest.
    pub collapsed: bool,
}

impl Default for InspectorDock {
    fn default() -> Self {
        Self { height: DEFAULT_HEIGHT, collapsed: false }
    }
}

/// `pixel` of a `from`-sized render moved to the pixel showing the same surface point in a
/// `to`-sized render of the same camera. The field of view is vertical: a point's place
/// scales with the height, about the image's centre across and from the top down.
pub fn refit(pixel: [u32; 2], from: [u32; 2], to: [u32; 2]) -> [u32; 2] {
    if from == to || from[1] == 0 {
        return pixel;
    }
    let k = f64::from(to[1]) / f64::from(from[1]);
    let centre = |v: u32| f64::from(v) + 0.5;
    let x = f64::from(to[0]) / 2.0 + (centre(pixel[0]) - f64::from(from[0]) / 2.0) * k - 0.5;
    let y = centre(pixel[1]) * k - 0.5;
    // Clamped: a probe whose point left the narrower image stays at its edge, not lost.
    let clamp = |v: f64, size: u32| v.round().clamp(0.0, f64::from(size.saturating_sub(1))) as u32;
    [clamp(x, to[0]), clamp(y, to[1])]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refit_keeps_the_surface_point() {
        // The centre stays the centre; a shorter image scales about it.
        assert_eq!(refit([400, 300], [800, 600], [800, 400]), [400, 200]);
        assert_eq!(refit([100, 150], [800, 600], [800, 300]), [250, 75]);
        // Same height, wider: only the centre moves across.
        assert_eq!(refit([100, 150], [800, 600], [1000, 600]), [200, 150]);
        // Unchanged size, and a point leaving the image stays at its edge.
        assert_eq!(refit([7, 9], [800, 600], [800, 600]), [7, 9]);
        assert_eq!(refit([0, 599], [800, 600], [200, 1200]), [0, 1199]);
    }
}
