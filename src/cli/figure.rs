//! The figure options of `shadelab render` (`--compare`, `--layout`, `--divider`,
//! `--difference`, `--heat-map`, `--labels`) and how they make a comparison.

use anyhow::{Context, Result, bail};
use shadelab::figure::{self, Comparison, DifferenceSpace, HeatMap};
use std::path::PathBuf;

use shadelab::presets::Preset;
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

/// What `render`, `render --sweep` and `plot` start from: --preset or --params, and --model on top.
pub struct Start {
    pub preset: Option<String>,
    pub params: Option<PathBuf>,
    pub model: Option<PathBuf>,
}

/// The scene `render` starts from: --preset or --params (a figure PNG's whole figure), --model
/// on top, and the figure options: one view, or a validated comparison.
pub fn start_scene(Start { preset, params, model }: Start, figure: &FigureArgs) -> Result<Preset> {
    let mut start = match (preset, params) {
        (Some(name), _) => presets::load_any(&name)?,
        (None, Some(path)) => match export::read_png_compare(&path)? {
            // A figure PNG re-renders its whole figure unless views are named here.
            Some(c) if figure.compare.is_empty() => Preset::Compare(c),
            _ => Preset::Single(Box::new(export::load_params_file(&path)?)),
        },
        (None, None) => Preset::Single(Box::default()),
    };
    match &mut start {
        Preset::Single(p) => super::model::apply(p, model.as_deref())?,
        Preset::Compare(c) => {
            for view in &mut c.views {
                super::model::apply(view, model.as_deref())?;
            }
        }
    }
    let comparison = match start {
        Preset::Single(p) if figure.compare.is_empty() => {
            if let Some(option) = figure.figure_only() {
                bail!("{option} needs --compare or a compare preset (`shadelab presets` lists them)");
            }
            return Ok(Preset::Single(p));
        }
        Preset::Single(a) => compare_views(*a, figure)?,
        Preset::Compare(_) if !figure.compare.is_empty() => {
            bail!("--compare cannot add views to a compare preset or figure: name its first view with --preset instead")
        }
        Preset::Compare(c) => figure.apply(c),
    };
    comparison.validate()?;
    Ok(Preset::Compare(comparison))
}
