//! What a plot shows, independent of where it is drawn: its title, key, axes and items in
//! drawing order. The window draws a [`Plot`] with egui_plot; SVG, PNG and PDF draw the
//! [`super::shapes::Shape`]s that [`super::layout`] places from it. The builders
//! (`lobes.rs`, `rim_cel.rs`, `transfer.rs`, `attenuation.rs`) sample every curve through
//! [`super::curves`], so all of them show the same numbers.

use crate::Params;

/// An sRGB colour, 8 bits per channel.
pub type Rgb = [u8; 3];

/// One of the four plots; in files (a sweep's record) by its lecture-file name (`rim_cel`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlotKind {
    Lobes,
    RimCel,
    Transfer,
    Attenuation,
}

impl PlotKind {
    pub const ALL: [PlotKind; 4] = [Self::Lobes, Self::RimCel, Self::Transfer, Self::Attenuation];

    /// The window's name for it ("specular lobes").
    pub fn name(self) -> &'static str {
        match self {
            Self::Lobes => "specular lobes",
            Self::RimCel => "rim / cel",
            Self::Transfer => "transfer curves",
            Self::Attenuation => "attenuation",
        }
    }

    /// The command line's name for it (`shadelab plot lobes`).
    pub fn cli_name(self) -> &'static str {
        match self {
            Self::Lobes => "lobes",
            Self::RimCel => "rim-cel",
            Self::Transfer => "transfer",
            Self::Attenuation => "attenuation",
        }
    }

    /// By its command-line name; `None` for anything else.
    pub fn from_cli_name(name: &str) -> Option<PlotKind> {
        Self::ALL.into_iter().find(|k| k.cli_name() == name)
    }

    /// Its name in a lecture file (`plot: "rim_cel"`) and a sweep's record.
    pub fn file_name(self) -> &'static str {
        match self {
            Self::Lobes => "lobes",
            Self::RimCel => "rim_cel",
            Self::Transfer => "transfer",
            Self::Attenuation => "attenuation",
        }
    }

    /// By its lecture-file name; `None` for anything else.
    pub fn from_file_name(name: &str) -> Option<PlotKind> {
        Self::ALL.into_iter().find(|k| k.file_name() == name)
    }

    /// P's cycle: none → lobes → rim/cel → transfer → attenuation → none.
    pub fn cycle(current: Option<PlotKind>) -> Option<PlotKind> {
        match current {
            None => Some(Self::ALL[0]),
            Some(k) => Self::ALL.iter().position(|&x| x == k).and_then(|i| Self::ALL.get(i + 1)).copied(),
        }
    }
}

/// A probed pixel as the plots show it. The pixel inspector fills it; the plots only draw it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlotProbe {
    /// The marker's label on the viewport: "·" for the current probe, 1.. for the pins.
    pub label: String,
    /// The view it was read in (0 = A).
    pub view: usize,
    /// Per light: the lobe plot's θ in degrees for the view's specular model
    /// ([`super::lobe_angle_deg`] of the pixel's r·v or n·h).
    pub angle_deg: Vec<f64>,
    pub n_dot_v: f64,
    /// Per light: its distance to the probed point (scene units).
    pub distances: Vec<f64>,
    /// The linear sum before the output encode (the transfer plot uses its luminance).
    pub linear: [f64; 3],
}

/// What a plot is made from: every view (A first), their chip texts, the probes.
#[derive(Debug, Clone, Copy)]
pub struct PlotInput<'a> {
    pub views: &'a [Params],
    pub labels: &'a [String],
    pub probes: &'a [PlotProbe],
    /// The attenuation plot's distance axis on a log scale (1 to 3250 units).
    pub log_distance: bool,
}

/// How a line is drawn: solid, dashed or dotted (the window's egui_plot styles).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    Solid,
    Dashed,
    Dotted,
}

/// A key entry's sample: a line of a style, a point, a vertical mark, or only text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sample {
    Line(Dash),
    Point,
    Mark,
    None,
}

/// One entry of a plot's key, in the colour of what it names.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyEntry {
    pub sample: Sample,
    pub colour: Rgb,
    pub text: String,
}

/// An axis: its label (with units) and whether its values are log10 of the quantity (its
/// ticks then name the quantity: 1, 10, 100, 1000).
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub label: String,
    pub log: bool,
}

/// Something drawn in the plot's data coordinates, in the order it is drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// A curve: `width` in points (the window's egui points, 1/72 in on paper).
    Line { name: String, points: Vec<[f64; 2]>, colour: Rgb, width: f32, dash: Dash },
    /// A vertical line across the plot at `x`.
    VLine { name: String, x: f64, colour: Rgb },
    /// Filled dots of `radius` points.
    Points { name: String, at: Vec<[f64; 2]>, radius: f32, colour: Rgb },
    /// A probe: a dot in its view's colour with a dark rim and its label beside it.
    Probe { name: String, label: String, at: Vec<[f64; 2]>, colour: Rgb },
}

impl Item {
    /// The name the window's hover read-out shows for it.
    pub fn name(&self) -> &str {
        match self {
            Item::Line { name, .. }
            | Item::VLine { name, .. }
            | Item::Points { name, .. }
            | Item::Probe { name, .. } => name,
        }
    }
}

/// One plot, ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    pub kind: PlotKind,
    pub title: String,
    /// Shown as a row above the plot, so it never covers a curve.
    pub key: Vec<KeyEntry>,
    pub x: Axis,
    pub y: Axis,
    pub items: Vec<Item>,
}
