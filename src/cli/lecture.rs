//! `shadelab lecture` and `shadelab render --lecture`: a lecture step in the window, its list,
//! or its image (with a handout caption).

use std::path::Path;

use anyhow::{Result, bail};
use shadelab::lecture::{self, WindowStart};
use shadelab::presets::Preset;
use shadelab::{export, figure, gpu};

/// `shadelab lecture [FILE_OR_NAME] [--step N] [--list]`.
#[derive(clap::Args)]
pub struct LectureArgs {
    /// A built-in lecture's name or a lecture file (RON).
    #[arg(value_name = "FILE_OR_NAME", default_value = "advanced-lighting")]
    lecture: String,
    /// The step to open, numbered from 1.
    #[arg(long, default_value_t = 1)]
    step: usize,
    /// Print the steps as "N<TAB>title", one per line, and exit.
    #[arg(long)]
    list: bool,
}

/// The lecture options of `shadelab render`.
#[derive(clap::Args)]
pub struct RenderLectureArgs {
    /// Render a step of this lecture (a built-in name or a lecture file) after its patch.
    #[arg(
        long,
        value_name = "FILE_OR_NAME",
        requires = "step",
        conflicts_with_all = ["preset", "params", "compare", "reference", "layout", "divider", "difference"]
    )]
    pub lecture: Option<String>,
    /// With --lecture: the step, numbered from 1.
    #[arg(long, requires = "lecture")]
    pub step: Option<usize>,
    /// With --lecture: add the step's title and text under the image (handouts).
    #[arg(long, requires = "lecture")]
    pub caption: bool,
}

/// `shadelab lecture`: the list, or the window at the step.
pub fn run(args: LectureArgs, options: shadelab::app::WindowOptions) -> Result<()> {
    let lecture = lecture::load_any(&args.lecture)?;
    if args.list {
        print!("{}", lecture.list());
        return Ok(());
    }
    let start = WindowStart::at_step(lecture, args.step)?;
    // The window opens the lecture at the step: its scene (a compare step's comparison after
    // the patch), probes, plot and text.
    shadelab::app::run_lecture_window(start, options)
}

/// `shadelab render --lecture NAME --step N [--caption]`: the step's single view or figure.
pub fn render(
    args: &RenderLectureArgs,
    name: &str,
    (w, h): (u32, u32),
    out: &Path,
    labels: bool,
    shaders: &gpu::ShaderSet,
) -> Result<()> {
    // Every check before any work: a bad --out is reported before the render.
    if out.extension().is_none_or(|e| !e.eq_ignore_ascii_case("png")) {
        bail!("--out {} must name a .png file", out.display());
    }
    shadelab::files::check_output(out).map_err(|e| anyhow::anyhow!("--out: {e}"))?;
    shadelab::scene::check_size(w, h).map_err(|e| anyhow::anyhow!("--size: {e}"))?;
    let lecture = lecture::load_any(name)?;
    let number = args.step.unwrap_or(1);
    let step = lecture.step(number)?;
    let caption = |image| if args.caption { lecture::caption(&image, step) } else { image };
    match lecture.scene(number)? {
        Preset::Single(p) => {
            let image = caption(gpu::render_headless_with(&p, w, h, shaders)?);
            export::write_png(out, &image, Some(&p))?;
            for w in p.warnings() {
                eprintln!("shadelab: warning: {w}");
            }
        }
        Preset::Compare(mut c) => {
            c.labels |= labels;
            figure::check_size(&c, w, h)?;
            let ctx = gpu::GpuContext::headless()?;
            let mut renderer = gpu::Renderer::with_shaders(&ctx.device, &ctx.queue, shaders)?;
            let image = caption(figure::render(&c, w, h, &mut renderer)?);
            export::write_figure_png(out, &image, &c)?;
            super::figure::print_warnings(&c);
        }
    }
    println!("{}", out.display());
    Ok(())
}

/// The scene of `render --lecture NAME --step N` (a compare step with `--labels` labelled), for
/// a sweep of it.
pub fn scene(args: &RenderLectureArgs, name: &str, labels: bool) -> Result<Preset> {
    let lecture = lecture::load_any(name)?;
    Ok(match lecture.scene(args.step.unwrap_or(1))? {
        Preset::Compare(mut c) => {
            c.labels |= labels;
            Preset::Compare(c)
        }
        single => single,
    })
}
