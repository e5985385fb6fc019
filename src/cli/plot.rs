//! `shadelab plot KIND`: one of the window's plots as a vector file (SVG, or PDF), drawn from
//! the same [`shadelab::plot::build`] the window's plots are.

use std::path::PathBuf;

use anyhow::{Result, bail};
use shadelab::plot::{self, PlotInput, PlotKind};
use shadelab::presets::Preset;
use shadelab::{figure, gpu, lecture};

use super::figure::{FigureArgs, Start, start_scene};

/// `shadelab plot KIND [--preset|--params|--compare …] [--size WxH] --out FILE.svg`.
#[derive(clap::Args)]
pub struct PlotArgs {
    /// Which plot: lobes, rim-cel, transfer or attenuation.
    #[arg(value_name = "KIND")]
    kind: String,
    /// A preset name (`shadelab presets`); a compare preset plots every view.
    #[arg(long, conflicts_with = "params")]
    preset: Option<String>,
    /// A params file (RON), or a PNG exported by shadelab (a figure PNG plots its views).
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Another view to plot beside the first: a preset name or a params/PNG file. Up to three
    /// times (views B, C, D), each in its chip colour as the window shows them.
    #[arg(long, value_name = "PRESET|FILE")]
    compare: Vec<String>,
    /// Pin a probe at pixel X,Y of an 800×600 render of each view (the window's default
    /// viewport), numbered 1, 2, … in order: its point on each curve, as the window's pinned
    /// probes show. Up to 8 times. Renders on the GPU.
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel)]
    probe: Vec<[u32; 2]>,
    /// The attenuation plot's distance on a log scale (1 to 3250 units), as the window's
    /// "log d" toggle.
    #[arg(long)]
    log_distance: bool,
    /// The drawing's size as WIDTHxHEIGHT in SVG user units (PDF: points).
    #[arg(long, default_value = "640x400", value_parser = super::args::parse_size)]
    size: (u32, u32),
    /// Output file: .svg or .pdf (overwritten if it exists).
    #[arg(long, value_name = "FILE.svg")]
    out: PathBuf,
}

pub fn run(args: PlotArgs, shaders: &gpu::ShaderSet) -> Result<()> {
    // Every check before any work.
    let Some(kind) = PlotKind::from_cli_name(&args.kind) else {
        let kinds: Vec<&str> = PlotKind::ALL.iter().map(|k| k.cli_name()).collect();
        bail!("'{}' is not a plot: use one of {}", args.kind, kinds.join(", "));
    };
    let ext = args.out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if !matches!(ext.as_deref(), Some("svg" | "pdf")) {
        bail!("--out {} must name a .svg or .pdf file", args.out.display());
    }
    shadelab::files::check_output(&args.out).map_err(|e| anyhow::anyhow!("--out: {e}"))?;
    let (w, h) = args.size;
    if !(100..=10_000).contains(&w) || !(100..=10_000).contains(&h) {
        bail!("--size {w}x{h}: a plot is 100 to 10000 units on each side");
    }
    if args.probe.len() > 8 {
        bail!("--probe is given {} times: at most 8 probes", args.probe.len());
    }
    let (views, labels) = views(&args)?;
    let probes = probes(&views, &args.probe, shaders)?;
    let input = PlotInput { views: &views, labels: &labels, probes: &probes, log_distance: args.log_distance };
    let laid = plot::layout(&plot::build_for_file(kind, &input), w as f32, h as f32);
    if ext.as_deref() == Some("pdf") {
        shadelab::files::write_bytes(&args.out, &plot::pdf::plot_pdf(&laid)?)?;
    } else {
        plot::svg::write_svg(&args.out, &laid)?;
    }
    println!("{}", args.out.display());
    Ok(())
}

/// The views to plot and their chip texts: the scene `shadelab render` would draw from the same
/// --preset, --params and --compare (every view of a compare preset or figure PNG).
fn views(args: &PlotArgs) -> Result<(Vec<shadelab::Params>, Vec<String>)> {
    let start = Start { preset: args.preset.clone(), params: args.params.clone(), model: None };
    let figure = FigureArgs {
        compare: args.compare.clone(),
        layout: None,
        divider: None,
        difference: None,
        heat_map: None,
        labels: false,
    };
    Ok(match start_scene(start, &figure)? {
        Preset::Single(p) => (vec![*p], Vec::new()),
        Preset::Compare(c) => {
            let labels = figure::labels(&c);
            (c.views, labels)
        }
    })
}

/// `X,Y`: a pixel of the 800×600 probe image.
fn parse_pixel(s: &str) -> Result<[u32; 2], String> {
    let (w, h) = lecture::PROBE_SIZE;
    let err = || format!("'{s}' is not a pixel: use X,Y with X from 0 to {} and Y from 0 to {}", w - 1, h - 1);
    let (x, y) = s.split_once(',').ok_or_else(err)?;
    let (x, y): (u32, u32) = (x.trim().parse().map_err(|_| err())?, y.trim().parse().map_err(|_| err())?);
    if x >= w || y >= h {
        return Err(err());
    }
    Ok([x, y])
}

/// Each view's probes at `pixels` (those on the background are left out, as in the window).
fn probes(views: &[shadelab::Params], pixels: &[[u32; 2]], shaders: &gpu::ShaderSet) -> Result<Vec<plot::PlotProbe>> {
    if pixels.is_empty() {
        return Ok(Vec::new());
    }
    let (w, h) = lecture::PROBE_SIZE;
    let ctx = gpu::GpuContext::headless()?;
    let mut renderer = gpu::Renderer::with_shaders(&ctx.device, &ctx.queue, shaders)?;
    let mut out = Vec::new();
    for (view, p) in views.iter().enumerate() {
        let probed = renderer.probe_pixels(p, w, h, pixels)?;
        for (k, probe) in probed.iter().enumerate() {
            out.extend(plot::PlotProbe::from_gpu((k + 1).to_string(), view, p.specular.model, probe));
        }
    }
    Ok(out)
}
