//! Several views in the window: two to four views (A–D) sharing one camera. `app.params` is
//! always the selected view, so every control edits it unchanged; the other views wait in
//! [`MultiView::views`]. Layouts, the selector, copy/swap and "make B from a preset" (the
//! "Compare" section). Image statistics are `crate::compare`'s.

use super::paint::FlipStatus;
use crate::figure::{DifferenceSpace, Layout};
use crate::scene::Params;

/// How the viewport shows the views.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WindowLayout {
    /// A left of a draggable divider, B right of it, both rendered full size.
    Split,
    /// Two or three views next to each other.
    SideBySide,
    /// A B / C D.
    Grid,
    /// A or B in place; F toggles.
    Flip,
    /// |A − B| as a heat map.
    Difference,
}

impl WindowLayout {
    pub const ALL: [WindowLayout; 5] = [Self::SideBySide, Self::Grid, Self::Split, Self::Flip, Self::Difference];

    pub fn name(self) -> &'static str {
        match self {
            Self::Split => "split",
            Self::SideBySide => "side by side",
            Self::Grid => "2×2 grid",
            Self::Flip => "flip (F)",
            Self::Difference => "difference",
        }
    }

    /// The figure's layout for the parts (flip shows one whole view).
    pub(super) fn figure(self) -> Option<Layout> {
        match self {
            Self::Split => Some(Layout::Split),
            Self::SideBySide => Some(Layout::SideBySide),
            Self::Grid => Some(Layout::Grid),
            Self::Flip => None,
            Self::Difference => Some(Layout::Difference),
        }
    }
}

/// The views besides the selected one and how they are shown.
#[derive(Debug, Clone)]
pub struct MultiView {
    /// Every view, A first; `views[selected]` is stale while selected (`app.params` is live).
    /// One entry: the single view.
    pub views: Vec<Params>,
    pub selected: usize,
    pub layout: WindowLayout,
    /// Split position as a fraction of the viewport's width.
    pub divider: f64,
    pub difference: DifferenceSpace,
    /// The heat map's full scale: linear light, and 8-bit codes.
    pub full_scale: [f32; 2],
    /// Flip shows B.
    pub flipped: bool,
    /// The preset "make B from a preset" uses.
    pub from_preset: String,
    /// Draw the label chips and the split's divider line (off: every part is exactly its
    /// view's render).
    pub labels: bool,
    /// Open the Compare section in the next frame (a comparison was just opened).
    pub(super) reveal: bool,
    /// What the difference layout shows for ꟻLIP, and the views its map is for.
    pub flip_status: FlipStatus,
    pub(super) flip_key: Option<FlipKey>,
    pub(super) flip_generation: u64,
}

impl Default for MultiView {
    fn default() -> Self {
        Self {
            views: vec![Params::default()],
            selected: 0,
            layout: WindowLayout::SideBySide,
            divider: 0.5,
            difference: DifferenceSpace::Linear,
            full_scale: [0.25, 64.0],
            flipped: false,
            from_preset: "blinn-32".into(),
            labels: true,
            reveal: false,
            flip_status: Default::default(),
            flip_key: None,
            flip_generation: 0,
        }
    }
}

/// The views a map is made from: when they change, the map is stale.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct FlipKey {
    pub(super) views: [Params; 2],
    pub(super) size: [u32; 2],
}

/// One part of the viewport: which view, where (physical pixels, relative to the viewport),
/// rendered at which size (before the drag's scale).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewPart {
    pub view: usize,
    /// x, y, width, height of the part.
    pub area: [u32; 4],
    /// Size of the view's render; its top-left sits at the part's top-left, or, for a
    /// split, at the viewport's.
    pub render: [u32; 2],
    pub split: bool,
}

/// The control sections and the fields each one edits, for marking what differs.
/// Whether two views differ in what a section edits.
type Differs = fn(&Params, &Params) -> bool;

pub(super) const SECTIONS: [(&str, Differs); 8] = [
    ("Specular", |a, b| a.specular != b.specular || a.ambient != b.ambient || a.diffuse != b.diffuse),
    ("Rim", |a, b| a.rim != b.rim),
    ("Cel", |a, b| a.cel != b.cel),
    ("Gamma", |a, b| a.output != b.output),
    ("Texture", |a, b| a.texture != b.texture),
    ("Attenuation", |a, b| a.attenuation != b.attenuation),
    ("Lights", |a, b| a.lights != b.lights),
    ("Scene", |a, b| a.scene != b.scene || a.quality != b.quality || a.base_color != b.base_color),
];
