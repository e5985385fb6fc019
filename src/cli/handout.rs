//! `shadelab handout`: the lecture as a printable PDF, one page per step.

use std::path::PathBuf;

use anyhow::{Result, bail};
use shadelab::gpu::{self, ShaderSet};
use shadelab::handout::{self, Options, Paper};
use shadelab::lecture;

/// `shadelab handout [LECTURE] [--steps 1-5,9] [--paper a4|letter] --out FILE.pdf`.
#[derive(clap::Args)]
pub struct HandoutArgs {
    /// A built-in lecture's name or a lecture file (RON).
    #[arg(value_name = "LECTURE", default_value = "advanced-lighting")]
    lecture: String,
    /// The steps to print, numbers and ranges from 1 ("1-5,9"), in this order; all by default.
    #[arg(long, value_name = "LIST")]
    steps: Option<String>,
    /// The paper: a4 or letter.
    #[arg(long, default_value = "a4", value_name = "a4|letter")]
    paper: String,
    /// Output PDF path (overwritten if it exists).
    #[arg(long, value_name = "FILE.pdf")]
    out: PathBuf,
}

pub fn run(args: &HandoutArgs, shaders: &ShaderSet) -> Result<()> {
    // Every check before any rendering: the output, the paper, the lecture and the steps.
    let out = &args.out;
    if out.extension().is_none_or(|e| !e.eq_ignore_ascii_case("pdf")) {
        bail!("--out {} must name a .pdf file", out.display());
    }
    shadelab::files::check_output(out).map_err(|e| anyhow::anyhow!("--out: {e}"))?;
    let paper = Paper::from_name(&args.paper)?;
    let lecture = lecture::load_any(&args.lecture)?;
    let steps = match &args.steps {
        Some(spec) => handout::parse_steps(spec, lecture.steps.len())?,
        None => (1..=lecture.steps.len()).collect(),
    };
    // One device and one renderer for every step.
    let ctx = gpu::GpuContext::headless()?;
    let mut renderer = gpu::Renderer::with_shaders(&ctx.device, &ctx.queue, shaders)?;
    let bytes = handout::handout(&lecture, &steps, &Options { paper, ..Options::default() }, &mut renderer)?;
    shadelab::files::write_bytes(out, &bytes)?;
    println!("{}", out.display());
    Ok(())
}
