//! `shadelab render … --sweep FIELD=FROM..TO`: an animated PNG or a GIF of one field swept.

use std::io::Write;
use std::path::Path;

use anyhow::{Result, anyhow};
use shadelab::gpu;
use shadelab::plot::PlotKind;
use shadelab::presets::Preset;
use shadelab::sweep::{self, Ease, Sweep};

/// The sweep options of `shadelab render`.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// Sweep a numeric params field from FROM to TO (as a lecture file's patch names it:
    /// specular.blinn_exponent, cel.bands, output.gamma, rim.power, lights.0.specular; on a
    /// compare preset B.field for view B only, a plain field for every view) and write an
    /// animated PNG (--out FILE.png) or a GIF (--out FILE.gif). Each frame is `shadelab render`
    /// of its value; integer fields step through integers. The first frame's params and the
    /// sweep are embedded: --params FILE restores the scene.
    #[arg(
        long,
        value_name = "FIELD=FROM..TO",
        conflicts_with_all = ["reference", "samples", "caption"],
        allow_hyphen_values = true
    )]
    pub sweep: Option<String>,
    /// With --sweep: frames from FROM to TO, both included, 1 to 1000 (default: one per integer
    /// for an integer field, else 60).
    #[arg(long, value_name = "N", requires = "sweep")]
    pub frames: Option<u32>,
    /// With --sweep: frames per second, 0.5 to 60 (a GIF at most 50; default 30).
    #[arg(long, value_name = "F", requires = "sweep")]
    pub fps: Option<f64>,
    /// With --sweep: how the value moves: evenly (linear) or slow at both ends (smooth,
    /// smoothstep).
    #[arg(long, value_enum, default_value = "linear", requires = "sweep")]
    pub ease: EaseArg,
    /// With --sweep: go back to FROM after TO (2N−2 frames, a seamless loop).
    #[arg(long, requires = "sweep")]
    pub there_and_back: bool,
    /// With --sweep: draw the field and its value on each frame ("Blinn-Phong exponent 32").
    #[arg(long, requires = "sweep")]
    pub label: bool,
    /// With --sweep: the plot of each frame's params to the right of the image: lobes,
    /// rim-cel, transfer or attenuation. The image keeps --size; the frame gets wider by the
    /// plot's width (square: as wide as the image is high).
    #[arg(long, value_name = "KIND", requires = "sweep")]
    pub plot: Option<String>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum EaseArg {
    Linear,
    Smooth,
}

/// The sweep of `args` (`--sweep` given), every check of it that needs no scene and of `out`
/// done: before the scene is even loaded.
pub fn prepare(args: &SweepArgs, arg: &str, out: &Path) -> Result<Sweep> {
    let (field, from, to) = Sweep::parse_range(arg)?;
    let mut sweep = Sweep::new(&field, from, to);
    if let Some(n) = args.frames {
        sweep.frames = n;
    }
    if let Some(fps) = args.fps {
        sweep.fps = fps;
    }
    sweep.ease = match args.ease {
        EaseArg::Linear => Ease::Linear,
        EaseArg::Smooth => Ease::Smooth,
    };
    sweep.there_and_back = args.there_and_back;
    sweep.label = args.label;
    sweep.plot = match &args.plot {
        None => None,
        Some(name) => Some(PlotKind::from_cli_name(name).ok_or_else(|| {
            let allowed: Vec<&str> = PlotKind::ALL.iter().map(|k| k.cli_name()).collect();
            anyhow!("--plot: unknown plot kind '{name}'; allowed: {}", allowed.join(", "))
        })?),
    };
    sweep.check_output(out)?;
    Ok(sweep)
}

/// Checks the sweep against `start`, renders it and writes `out`, showing progress on a
/// terminal.
pub fn run(sweep: &Sweep, start: &Preset, size: (u32, u32), out: &Path, shaders: &gpu::ShaderSet) -> Result<()> {
    sweep.check(start)?;
    sweep.check_size(start, size)?;
    let ctx = gpu::GpuContext::headless()?;
    let mut renderer = gpu::Renderer::with_shaders(&ctx.device, &ctx.queue, shaders)?;
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let mut progress = |done: usize, total: usize| {
        if terminal {
            eprint!("\rshadelab: frame {done}/{total}");
            if done == total {
                eprintln!();
            }
            let _ = std::io::stderr().flush();
        }
        true
    };
    sweep::export(sweep, start, size, out, &mut renderer, &mut progress)?;
    match start {
        Preset::Single(p) => {
            for w in p.warnings() {
                eprintln!("shadelab: warning: {w}");
            }
        }
        Preset::Compare(c) => super::figure::print_warnings(c),
    }
    println!("{}", out.display());
    Ok(())
}
