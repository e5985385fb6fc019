//! The `shadelab` binary: the app with no arguments, or a headless command.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::{Parser, Subcommand};
use shadelab::figure;
use shadelab::presets::Preset;
use shadelab::{Params, export, gpu, presets, reference};

mod cli;

use cli::figure::{DifferenceArg, FigureArgs, HeatMapArg, LayoutArg, Start, start_scene};

#[derive(Parser)]
#[command(name = "shadelab", version, about = "Interactive shading playground for the Advanced Lighting lecture")]
#[command(long_about = "Interactive shading playground for the Advanced Lighting lecture: Phong vs \
    Blinn-Phong, rim lighting, cel shading, gamma correction, sRGB textures and attenuation.\n\n\
    With no command, opens the playground window with the default scene.")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Open the window with this preset instead of the last session's settings.
    #[arg(long, conflicts_with = "params")]
    preset: Option<String>,
    /// Open the window with this params file (RON, or a PNG exported by shadelab).
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Open the window with this model (OBJ, glTF, GLB) as the object, on top of --preset or
    /// --params.
    #[arg(long, value_name = "FILE")]
    model: Option<PathBuf>,
    /// Compile the lecture's shaders from DIR: each of lecture.wgsl, render.wgsl,
    /// inspect.wgsl, sphere.wgsl and composite.wgsl found there replaces the built-in one
    /// (the window watches DIR).
    #[arg(long, global = true, value_name = "DIR")]
    shader_dir: Option<PathBuf>,
    /// Open the projector window too (the window and `lecture`): a second window with only
    /// what the audience sees; this one becomes the lecturer's console.
    #[arg(long, global = true)]
    projector: bool,
}

#[derive(Subcommand)]
enum Command {
    /// List the preset names (one per lecture figure), one per line.
    Presets {
        /// Also print which lecture figure each preset reproduces.
        #[arg(long)]
        describe: bool,
    },
    /// Render a scene headlessly to a PNG (GPU by default, or the f64 CPU reference).
    Render {
        /// A preset name from `shadelab presets`; without it and --params, the default scene.
        #[arg(long, conflicts_with = "params")]
        preset: Option<String>,
        /// A params file (RON), or a PNG exported by shadelab (its embedded params).
        #[arg(long, value_name = "FILE")]
        params: Option<PathBuf>,
        /// A model file (OBJ, glTF, GLB) as the object, on top of --preset or --params (of
        /// every view of a figure).
        #[arg(long, value_name = "FILE")]
        model: Option<PathBuf>,
        /// Image size as WIDTHxHEIGHT, e.g. 1920x1080.
        #[arg(long, default_value = "800x600", value_parser = cli::args::parse_size)]
        size: (u32, u32),
        /// Output PNG path (overwritten if it exists). The params are embedded in it. With
        /// --sweep: FILE.png (an animated PNG) or FILE.gif.
        #[arg(long, value_name = "FILE.png", default_value = "render.png")]
        out: PathBuf,
        /// Render with the CPU reference (f64 ray caster) instead of the GPU.
        #[arg(long)]
        reference: bool,
        /// With --reference: rays per pixel side (1 = pixel centres; 4 = 4×4 supersampling).
        #[arg(long, requires = "reference", value_parser = clap::value_parser!(u32).range(1..=16))]
        samples: Option<u32>,
        /// Compare view A (--preset or --params) with this view: a preset name or a params/PNG
        /// file. Up to three times (views B, C, D); all are seen through view A's camera.
        #[arg(long, value_name = "PRESET|FILE")]
        compare: Vec<String>,
        /// How the views share the figure; default side-by-side for 2 or 3 views, grid for 4,
        /// or a compare preset's own.
        #[arg(long, value_enum)]
        layout: Option<LayoutArg>,
        /// Split position as a fraction of the width, strictly between 0 and 1 (default 0.5).
        #[arg(long)]
        divider: Option<f64>,
        /// Where --layout difference computes |A − B| (default linear).
        #[arg(long, value_enum)]
        difference: Option<DifferenceArg>,
        /// The colours of --layout difference's linear or codes map (default viridis; FLIP
        /// keeps its magma).
        #[arg(long, value_enum)]
        heat_map: Option<HeatMapArg>,
        /// Draw a label chip on each view naming what differs ("A: Phong 8").
        #[arg(long)]
        labels: bool,
        #[command(flatten)]
        lecture: cli::lecture::RenderLectureArgs,
        #[command(flatten)]
        sweep: cli::sweep::SweepArgs,
    },
    /// Explain one pixel: its inputs and terms as the GPU computed them, the f64 formula at
    /// the GPU's inputs and the f64 reference along the exact ray, with flags.
    Inspect(cli::inspect::InspectArgs),
    /// Open the window at a step of a lecture (guided steps), or list its steps.
    Lecture(cli::lecture::LectureArgs),
    /// Benchmark run time against error (a Pareto sweep of the quality knobs), or one preset
    /// back to back (--preset: headless or in a window, one line of fps and ms/frame).
    ///
    /// The sweep also measures what specialising the shader buys. Exit status 1 if the default
    /// quality is off the Pareto front or misses the accuracy bar; 2 if the timings stay too
    /// noisy to judge (a noise margin over 10 % after 3× the rounds): run it again on a
    /// quieter machine.
    ///
    /// With --preset NAME: no sweep and no gate. The preset is rendered back to back, headless
    /// into a target or with --window in a window of exactly --size showing only the viewport
    /// (vsync off), through the same render path; after 2 s of warm-up (longer until the
    /// specialised pipeline draws) the interval between successive frames is measured for
    /// --seconds, and one line is printed: `preset NAME WxH window|headless wait|no-wait: F
    /// fps, M ms/frame (median), spread S %`, where F is frames ÷ measured time, M the median
    /// interval and S = (p90 − p10) ÷ median of the intervals.
    Bench(cli::bench::BenchArgs),
    /// Graded exercises: write a function of the lecture (or set the controls) and have it
    /// checked term by term against the f64 reference.
    #[command(subcommand)]
    Exercise(cli::exercise::ExerciseCommand),
    /// Draw one of the window's plots (lobes, rim-cel, transfer, attenuation) as SVG or PDF:
    /// the same curves, colours, line styles, key and markers, with text as text.
    Plot(cli::plot::PlotArgs),
    /// The lecture as a printable PDF handout: one page per step with its image, text and plot.
    Handout(cli::handout::HandoutArgs),
    /// Run every function of shaders/lecture.wgsl over many inputs on the GPU against its
    /// f64 twin and print max errors, NaN/∞ counts and failures per function.
    Stability {
        /// Inputs per function (adversarial cases first, then random).
        #[arg(long, default_value_t = 1 << 20, value_parser = clap::value_parser!(u32).range(1..=4_194_240))]
        inputs: u32,
    },
}

fn main() {
    // A panic is a bug: one line saying what and where to report it, not a backtrace.
    std::panic::set_hook(Box::new(|info| {
        let what = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        let at = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
        eprintln!(
            "shadelab: internal error{at}: {what}. This is a bug: please report it on the shadelab issue \
             tracker with the command you ran"
        );
    }));
    ensure_runtime_dir();
    // Only the tests set this, to see the hook's output.
    if std::env::var_os("SHADELAB_TEST_PANIC").is_some() {
        panic!("SHADELAB_TEST_PANIC is set");
    }
    if let Err(e) = run() {
        eprintln!("shadelab: {e:#}");
        std::process::exit(1);
    }
}

/// Mesa's Vulkan and EGL loaders print "error: XDG_RUNTIME_DIR is invalid or not set" to
/// stderr when it is missing (headless machines, CI, ssh): with none set, the binary runs
/// itself again with a private one (a 0700 folder of this user's under /tmp). Re-running is
/// the only way to set it without `unsafe` (`set_var` is unsafe in Rust 2024). Only where
/// Mesa is the GPU driver: macOS and Windows have no such variable.
#[cfg(all(unix, not(target_vendor = "apple")))]
fn ensure_runtime_dir() {
    use std::os::unix::fs::{DirBuilderExt, MetadataExt, PermissionsExt};
    use std::os::unix::process::CommandExt;
    let uid = uid();
    let usable = |p: &std::path::Path| {
        std::fs::metadata(p).is_ok_and(|m| m.is_dir() && m.uid() == uid && m.permissions().mode() & 0o077 == 0)
    };
    if std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| usable(std::path::Path::new(&d)))
        || std::env::var_os("SHADELAB_RUNTIME_DIR_SET").is_some()
    {
        return;
    }
    let dir = std::env::temp_dir().join(format!("shadelab-xdg-{uid}"));
    let _ = std::fs::DirBuilder::new().mode(0o700).create(&dir);
    if !usable(&dir) {
        return;
    }
    let Ok(exe) = std::env::current_exe() else { return };
    // `exec` returns only on failure; then carry on without the variable.
    let _ = std::process::Command::new(exe)
        .args(std::env::args_os().skip(1))
        .env("XDG_RUNTIME_DIR", &dir)
        .env("SHADELAB_RUNTIME_DIR_SET", "1")
        .exec();
}

#[cfg(not(all(unix, not(target_vendor = "apple"))))]
fn ensure_runtime_dir() {}

/// This process's uid without libc's getuid (unsafe to call); `u32::MAX` where it cannot be
/// told, and then no folder counts as ours.
#[cfg(all(unix, not(target_vendor = "apple")))]
fn uid() -> u32 {
    use std::os::unix::fs::MetadataExt;
    // Linux: the owner of our own /proc entry is our uid.
    if cfg!(any(target_os = "linux", target_os = "android"))
        && let Ok(m) = std::fs::metadata("/proc/self")
    {
        return m.uid();
    }
    // The BSDs (where /proc is seldom mounted): the owner of a file this process creates.
    let probe = std::env::temp_dir().join(format!(".shadelab-uid-{}", std::process::id()));
    let owner = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .and_then(|f| f.metadata())
        .map(|m| m.uid());
    if owner.is_ok() {
        let _ = std::fs::remove_file(&probe);
    }
    owner.unwrap_or(u32::MAX)
}

/// The window (no command): `--preset`, `--params` (a figure PNG opens its whole comparison)
/// and `--model` on top.
fn open_window(start: Start, options: shadelab::app::WindowOptions) -> Result<()> {
    let figure = match &start.params {
        Some(path) if start.preset.is_none() => export::read_png_compare(path)?,
        _ => None,
    };
    let mut scene = match (start.preset, start.params) {
        // A compare preset opens its views (the window sets them up from the name).
        (Some(name), _) => match presets::load_any(&name)? {
            Preset::Single(p) => Some((*p, Some(name))),
            Preset::Compare(c) => Some((c.views[0].clone(), Some(name))),
        },
        (None, Some(path)) => Some((export::load_params_file(&path)?, None)),
        (None, None) => None,
    };
    if start.model.is_some() {
        // On the default scene when no preset or params are named.
        let (params, _) = scene.get_or_insert_with(|| (Params::default(), None));
        cli::model::apply(params, start.model.as_deref())?;
    }
    shadelab::app::run_window(scene, figure, options)
}

fn run() -> Result<()> {
    // Status 2 means "too noisy to judge" for `bench` (scripts/test reruns once on it), so a
    // usage error exits 1 here, not with clap's usual 2.
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if e.use_stderr() => {
            let _ = e.print();
            std::process::exit(1);
        }
        Err(e) => {
            let _ = e.print();
            return Ok(());
        }
    };
    let shaders = cli::shaders::load(cli.shader_dir.as_deref())?;
    match cli.command {
        None => {
            let options = shadelab::app::WindowOptions { shader_dir: cli.shader_dir, projector: cli.projector };
            open_window(Start { preset: cli.preset, params: cli.params, model: cli.model }, options)
        }
        Some(Command::Presets { describe }) => {
            for name in presets::all_names() {
                if describe {
                    println!("{name:26} {}", presets::description(name));
                } else {
                    println!("{name}");
                }
            }
            Ok(())
        }
        Some(Command::Render {
            preset,
            params,
            model,
            size,
            out,
            reference,
            samples,
            compare,
            layout,
            divider,
            difference,
            heat_map,
            labels,
            lecture,
            sweep,
        }) => {
            let figure = FigureArgs { compare, layout, divider, difference, heat_map, labels };
            let start = Start { preset, params, model };
            if let Some(arg) = &sweep.sweep {
                // The sweep and --out are checked before the scene is loaded.
                let sweep = cli::sweep::prepare(&sweep, arg, &out)?;
                shadelab::scene::check_size(size.0, size.1).map_err(|e| anyhow::anyhow!("--size: {e}"))?;
                let scene = match &lecture.lecture {
                    Some(name) => cli::lecture::scene(&lecture, name, labels)?,
                    None => start_scene(start, &figure)?,
                };
                return cli::sweep::run(&sweep, &scene, size, &out, &shaders);
            }
            if let Some(name) = &lecture.lecture {
                return cli::lecture::render(&lecture, name, size, &out, labels, &shaders);
            }
            render(start, size, &out, reference.then(|| samples.unwrap_or(1)), figure, &shaders)
        }
        Some(Command::Plot(args)) => cli::plot::run(args, &shaders),
        Some(Command::Handout(args)) => cli::handout::run(&args, &shaders),
        Some(Command::Bench(args)) => cli::bench::run(args, &shaders),
        Some(Command::Stability { inputs }) => stability(inputs, &shaders),
        Some(Command::Inspect(args)) => Ok(cli::inspect::run(args, &shaders)?),
        Some(Command::Lecture(args)) => cli::lecture::run(
            args,
            shadelab::app::WindowOptions { shader_dir: cli.shader_dir, projector: cli.projector },
        ),
        Some(Command::Exercise(command)) => match cli::exercise::run(command)? {
            0 => Ok(()),
            code => std::process::exit(code),
        },
    }
}

/// `shadelab render`; `reference` is the rays per pixel side when the CPU reference renders.
fn render(
    start: Start,
    (w, h): (u32, u32),
    out: &std::path::Path,
    reference: Option<u32>,
    figure: FigureArgs,
    shaders: &gpu::ShaderSet,
) -> Result<()> {
    // Every check before any work: a bad --out is reported before the render.
    if out.extension().is_none_or(|e| !e.eq_ignore_ascii_case("png")) {
        bail!("--out {} must name a .png file", out.display());
    }
    shadelab::files::check_output(out).map_err(|e| anyhow::anyhow!("--out: {e}"))?;
    shadelab::scene::check_size(w, h).map_err(|e| anyhow::anyhow!("--size: {e}"))?;
    let comparison = match start_scene(start, &figure)? {
        Preset::Single(p) => return render_one(&p, (w, h), out, reference, shaders),
        Preset::Compare(c) => c,
    };
    if reference.is_some() {
        bail!("--reference renders one view; it cannot render a comparison");
    }
    figure::check_size(&comparison, w, h)?;
    let ctx = gpu::GpuContext::headless()?;
    let mut renderer = gpu::Renderer::with_shaders(&ctx.device, &ctx.queue, shaders)?;
    let image = figure::render(&comparison, w, h, &mut renderer)?;
    export::write_figure_png(out, &image, &comparison)?;
    cli::figure::print_warnings(&comparison);
    println!("{}", out.display());
    Ok(())
}

/// One view, as `render` did before figures.
fn render_one(
    p: &Params,
    (w, h): (u32, u32),
    out: &std::path::Path,
    reference: Option<u32>,
    shaders: &gpu::ShaderSet,
) -> Result<()> {
    let image = match reference {
        Some(1) => reference::render(p, w, h, reference::Sampling::Centre)?.to_rgba(),
        Some(n) => reference::render(p, w, h, reference::Sampling::Supersampled(n))?.to_rgba(),
        None => gpu::render_headless_with(p, w, h, shaders)?,
    };
    // The error names the file already.
    export::write_png(out, &image, Some(p))?;
    for w in p.warnings() {
        eprintln!("shadelab: warning: {w}");
    }
    println!("{}", out.display());
    Ok(())
}

/// `shadelab stability`.
fn stability(inputs: u32, shaders: &gpu::ShaderSet) -> Result<()> {
    let ctx = gpu::GpuContext::headless()?;
    println!("adapter: {}\n", ctx.describe());
    let reports = shadelab::stability::run_with(&ctx.device, &ctx.queue, inputs as usize, shaders)?;
    println!("{}", shadelab::stability::table(&reports));
    let bad: Vec<&str> = reports.iter().filter(|r| r.failures + r.non_finite > 0).map(|r| r.function.name()).collect();
    if !bad.is_empty() {
        bail!("outside tolerance or not finite: {}", bad.join(", "));
    }
    Ok(())
}
