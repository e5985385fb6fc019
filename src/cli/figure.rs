//! The figure options of `shadelab render` (`--compare`, `--layout`, `--divider`,
//! `--difference`, `--heat-map`, `--labels`) and how they make a comparison.

use anyhow::{Context, Result, bail};
use shadelab::figure::{self, Comparison, DifferenceSpace, HeatMap};
use shadelab::{Params, export, presets};

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum LayoutArg {
    Split,
    SideBySide,
    Grid,
    Difference,
}

impl From<LayoutArg> for figure::Layout {
    fn from(l: LayoutArg) -> Self {
        match l {
            LayoutArg::Split => Self::Split,
            LayoutArg::SideBySide => Self::SideBySide,
            LayoutArg::Grid => Self::Grid,
            LayoutArg::Difference => Self::Difference,
        }
    }
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum DifferenceArg {
    /// In linear light, each view's codes decoded by its own output settings.
    Linear,
    /// In the stored 8-bit codes.
    Codes,
    /// NVIDIA's perceptual FLIP of the codes as displayed (0..1, magma colours, mean written).
    Flip,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum HeatMapArg {
    /// Perceptually uniform, readable with every common colour-vision deficiency.
    Viridis,
    /// shadelab's first map: black through purple and orange to pale yellow.
    Classic,
}

/// The figure options of `shadelab render`.
pub struct FigureArgs {
    pub compare: Vec<String>,
    pub layout: Option<LayoutArg>,
    pub divider: Option<f64>,
    pub difference: Option<DifferenceArg>,
    pub heat_map: Option<HeatMapArg>,
    pub labels: bool,
}

impl FigureArgs {
    /// Any option that only a figure takes, by name.
    pub fn figure_only(&self) -> Option<&'static str> {
        [
            (self.layout.is_some(), "--layout"),
            (self.divider.is_some(), "--divider"),
            (self.difference.is_some(), "--difference"),
            (self.heat_map.is_some(), "--heat-map"),
            (self.labels, "--labels"),
        ]
        .into_iter()
        .find_map(|(given, name)| given.then_some(name))
    }

    /// `comparison` with the options given on the command line set over its own.
    pub fn apply(&self, mut comparison: Comparison) -> Comparison {
        if let Some(l) = self.layout {
            comparison.layout = l.into();
        }
        if let Some(d) = self.divider {
            comparison.divider = d;
        }
        if let Some(d) = self.difference {
            comparison.difference = match d {
                DifferenceArg::Linear => DifferenceSpace::Linear,
                DifferenceArg::Codes => DifferenceSpace::Codes,
                DifferenceArg::Flip => DifferenceSpace::Flip,
            };
        }
        if let Some(m) = self.heat_map {
            comparison.heat_map = match m {
                HeatMapArg::Viridis => HeatMap::Viridis,
                HeatMapArg::Classic => HeatMap::Classic,
            };
        }
        comparison.labels |= self.labels;
        comparison
    }
}

/// View A and the `--compare` views as a comparison: the layout is checked against the view
/// count before any file is read.
pub fn compare_views(a: Params, figure: &FigureArgs) -> Result<Comparison> {
    let count = 1 + figure.compare.len();
    let layout = match figure.layout {
        Some(l) => l.into(),
        None if count == 4 => figure::Layout::Grid,
        None => figure::Layout::SideBySide,
    };
    figure::check_layout(layout, count, figure.divider.unwrap_or(0.5))?;
    let mut views = vec![a];
    for arg in &figure.compare {
        views.push(load_view(arg)?);
    }
    Ok(figure.apply(Comparison::new(views, layout)))
}

/// A `--compare` view: a single preset's name, else a params or PNG file.
fn load_view(arg: &str) -> Result<Params> {
    if presets::source(arg).is_some() {
        return presets::load(arg).with_context(|| format!("--compare {arg}"));
    }
    let path = std::path::Path::new(arg);
    if path.exists() {
        return export::load_params_file(path).with_context(|| format!("--compare {arg}"));
    }
    bail!(
        "--compare '{arg}' is neither a preset nor a readable file; presets: {}",
        presets::names().collect::<Vec<_>>().join(", ")
    )
}

/// Each view's warnings (conversions applied twice or never), named by its letter.
pub fn print_warnings(comparison: &Comparison) {
    for (letter, view) in figure::LETTERS.iter().zip(&comparison.views) {
        for w in view.warnings() {
            eprintln!("shadelab: warning: view {letter}: {w}");
        }
    }
}
