//! `shadelab bench`: the Pareto sweep, or with `--preset NAME` one preset back to back.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use shadelab::{bench, gpu, presets};

/// `shadelab bench`'s flags (the help text is on `Command::Bench` in main.rs).
#[derive(clap::Args)]
pub struct BenchArgs {
    /// A reduced sweep (9 configurations, fewer frames) that runs in under a minute.
    #[arg(long, conflicts_with = "preset")]
    quick: bool,
    /// Write one CSV row per configuration to FILE (checked before the sweep).
    #[arg(long, value_name = "FILE", conflicts_with = "preset")]
    csv: Option<PathBuf>,
    /// Write the Pareto plot (time against error) to FILE.png (checked before the sweep).
    #[arg(long, value_name = "FILE.png", conflicts_with = "preset")]
    plot: Option<PathBuf>,
    /// Image size, WIDTHxHEIGHT; default 640x480 for the sweep, 800x600 with --preset. Each
    /// image is one render target, so at most the GPU's largest texture per side (16384 on
    /// lavapipe) and 4096×4096 pixels in all.
    #[arg(long, value_parser = super::args::parse_size)]
    size: Option<(u32, u32)>,
    /// Timing rounds (configurations interleaved in each), 2 to 100 (the noise margin is
    /// the spread between rounds); default 5, or 3 with --quick. Up to 3× as many are
    /// measured while the latest ones are too noisy to judge.
    #[arg(long, value_parser = clap::value_parser!(u64).range(2..=100), conflicts_with = "preset")]
    rounds: Option<u64>,
    /// Frames per configuration and round, 1 to 1000; default 15, or 8 with --quick.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1000), conflicts_with = "preset")]
    frames: Option<u64>,
    /// Skip the specialisation measurement (run by default without --quick).
    #[arg(long, conflicts_with = "preset")]
    no_specialisation: bool,
    /// Render this preset (a name from `shadelab presets`) back to back instead of the sweep.
    #[arg(long, value_name = "NAME")]
    preset: Option<String>,
    /// With --preset: in a window of exactly --size, presenting with vsync off.
    #[arg(long, requires = "preset")]
    window: bool,
    /// With --window: how frames reach the window. `surface`: wgpu's swapchain, vsync off;
    /// `software`: rendered offscreen and put into the window by the CPU (shared memory), as
    /// GL's software rasteriser does; `auto` (default): software on a CPU adapter (llvmpipe).
    #[arg(long, requires = "window", value_enum, default_value_t = PresentArg::Auto)]
    present: PresentArg,
    /// With --preset: do not wait for each frame to finish (at most 2 frames in flight).
    #[arg(long, requires = "preset")]
    no_wait: bool,
    /// With --preset: seconds of frames measured after the warm-up, over 0 up to 3600
    /// (default 10).
    #[arg(long, requires = "preset", value_parser = parse_seconds)]
    seconds: Option<f64>,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum PresentArg {
    Auto,
    Surface,
    Software,
}

fn parse_seconds(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x > 0.0 && x <= 3600.0 => Ok(x),
        _ => Err(format!("'{s}' is not a duration: use seconds over 0 up to 3600, e.g. 10 or 0.5")),
    }
}

/// `shadelab bench`: exits 2 when the sweep's machine is too noisy to judge.
/// The sweep always measures the built-in shaders; `--preset` the ones of `--shader-dir`.
pub fn run(args: BenchArgs, shaders: &gpu::ShaderSet) -> Result<()> {
    match args.preset.clone() {
        Some(name) => preset(&args, name, shaders),
        None => sweep(args),
    }
}

/// `bench --preset NAME`: one line on stdout.
fn preset(args: &BenchArgs, name: String, shaders: &gpu::ShaderSet) -> Result<()> {
    let single = presets::names().collect::<Vec<_>>().join(", ");
    if presets::compare_names().any(|n| n == name) {
        bail!("--preset {name} is a figure of several views: bench one of its views instead ({single})");
    }
    if !presets::names().any(|n| n == name) {
        bail!("unknown preset '{name}': choose one of {single}");
    }
    let params = presets::load(&name)?;
    let (width, height) = args.size.unwrap_or((800, 600));
    shadelab::scene::check_size(width, height).context("--size")?;
    bench::check_size_within(u32::MAX, width, height).context("--size")?;
    let bench = bench::PresetBench {
        name,
        params,
        width,
        height,
        window: args.window,
        wait: !args.no_wait,
        present: match args.present {
            PresentArg::Auto => bench::Present::Auto,
            PresentArg::Surface => bench::Present::Surface,
            PresentArg::Software => bench::Present::Software,
        },
        seconds: args.seconds.unwrap_or(10.0),
    };
    let stats = bench.run(shaders)?;
    if !stats.specialised {
        eprintln!("shadelab: warning: the specialised pipeline was not ready in time; the general one was measured");
    }
    println!("{}", bench.line(&stats));
    if let Some(present) = stats.present {
        eprintln!("present: {}", present.name());
    }
    if let Some(cpu) = stats.cpu_ms {
        // On stderr: stdout is the one documented line.
        eprintln!("cpu: {cpu:.2} ms/frame (this process, all threads, llvmpipe's included)");
    }
    Ok(())
}

fn sweep(args: BenchArgs) -> Result<()> {
    use bench::Verdict;
    let BenchArgs { quick, csv, plot, size, rounds, frames, no_specialisation, .. } = args;
    let (w, h) = size.unwrap_or((640, 480));
    // Every check before any work: the sweep takes 10 s or more.
    if let Some(p) = &plot
        && p.extension().is_none_or(|e| !e.eq_ignore_ascii_case("png"))
    {
        bail!("--plot {} must name a .png file", p.display());
    }
    for (option, path) in [("--csv", &csv), ("--plot", &plot)] {
        if let Some(p) = path {
            shadelab::files::check_output(p).context(option)?;
        }
    }
    shadelab::scene::check_size(w, h).context("--size")?;
    let started = std::time::Instant::now();
    let ctx = gpu::GpuContext::headless()?;
    bench::check_size(&ctx.device, w, h).context("--size")?;
    let mut renderer = gpu::Renderer::new(&ctx.device, &ctx.queue)?;
    println!("adapter: {}", ctx.describe());
    println!("machine: {}", bench::machine());
    println!("timing: {}", bench::Clock::of(&ctx.device).describe());
    let rounds = rounds.unwrap_or(if quick { 3 } else { 5 }) as usize;
    let frames = frames.unwrap_or(if quick { 8 } else { 15 }) as usize;
    let sweep = bench::sweep(&mut renderer, quick, w, h, rounds, frames)?;
    println!("\n{}", sweep.table());
    if let Some(path) = csv {
        sweep.write_csv(&path).context("--csv")?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = plot {
        sweep.plot_png(&path).context("--plot")?;
        println!("wrote {}", path.display());
    }
    if !quick && !no_specialisation {
        let spec = bench::specialisation(&mut renderer, 1280, 720, rounds, frames)?;
        println!("\n{}", spec.table());
    }
    println!("bench took {:.1} s", started.elapsed().as_secs_f64());
    match sweep.verdict() {
        Verdict::Pass => println!("{}", Verdict::Pass),
        v @ Verdict::Fail(_) => bail!("{v}"),
        v @ Verdict::TooNoisy { .. } => {
            // Status 2, not 1: the machine, not shadelab, failed (scripts/test reruns once).
            eprintln!("shadelab: {v}");
            drop(renderer);
            drop(ctx);
            std::process::exit(2);
        }
    }
    Ok(())
}
