//! `shadelab inspect`: one pixel's table (or JSON) from the GPU's probe, the f64 formula at
//! its inputs and the exact ray. Kept out of `main.rs` (500-line limit); the library has
//! the work (`shadelab::inspect`), this the arguments.

use std::path::PathBuf;

use shadelab::gpu::RenderError;

use shadelab::gpu::GpuProbe;
use shadelab::scene::ParamsError;
use shadelab::{Params, export, presets};

#[derive(clap::Args)]
pub struct InspectArgs {
    /// A preset name from `shadelab presets` (one view); without it and --params, the
    /// default scene.
    #[arg(long, conflicts_with = "params")]
    preset: Option<String>,
    /// A params file (RON), or a PNG exported by shadelab (its embedded params).
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// A model file (OBJ, glTF, GLB) as the scene's object, on top of --preset or --params.
    #[arg(long, value_name = "FILE")]
    model: Option<PathBuf>,
    /// Image size as WIDTHxHEIGHT, as for `render`.
    #[arg(long, default_value = "800x600", value_parser = super::args::parse_size)]
    size: (u32, u32),
    /// The pixel as X,Y: 0-based from the top-left (the ray goes through its centre,
    /// X + 0.5, Y + 0.5, as in `render`).
    #[arg(long, value_parser = parse_pixel)]
    pixel: [u32; 2],
    /// Print one JSON object (documented in README, "Inspecting a pixel") instead of the table.
    #[arg(long)]
    json: bool,
}

/// What `inspect` can fail with; `main` prints it.
#[derive(Debug, thiserror::Error)]
pub enum InspectError {
    #[error(
        "--pixel {x},{y} is outside the {width}×{height} image: X is 0 to {}, Y 0 to {} (from the top-left)",
        width - 1,
        height - 1
    )]
    Outside { x: u32, y: u32, width: u32, height: u32 },
    #[error("--size: {0}")]
    Size(RenderError),
    #[error("the GPU probe returned no value for the pixel")]
    NoProbe,
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Model(#[from] shadelab::model::ModelError),
}

fn parse_pixel(s: &str) -> Result<[u32; 2], String> {
    let err =
        || format!("'{s}' is not a pixel: use X,Y with whole numbers from 0, counted from the top-left, e.g. 400,300");
    let (x, y) = s.split_once(',').ok_or_else(err)?;
    Ok([x.trim().parse().map_err(|_| err())?, y.trim().parse().map_err(|_| err())?])
}

/// `shadelab inspect`: every check before the GPU opens.
pub fn run(args: InspectArgs, shaders: &shadelab::gpu::ShaderSet) -> Result<(), InspectError> {
    let (w, h) = args.size;
    shadelab::scene::check_size(w, h).map_err(|e| InspectError::Size(e.into()))?;
    let [x, y] = args.pixel;
    if x >= w || y >= h {
        return Err(InspectError::Outside { x, y, width: w, height: h });
    }
    let mut params = match (&args.preset, &args.params) {
        // A compare preset is refused with its views' names.
        (Some(name), _) => presets::load(name)?,
        (None, Some(path)) => export::load_params_file(path)?,
        (None, None) => Params::default(),
    };
    super::model::apply(&mut params, args.model.as_deref())?;
    let probe = gpu_probe(&params, (w, h), [x, y], shaders)?;
    let inspection = shadelab::inspect::inspect(&params, w, h, &probe)?;
    if args.json {
        println!("{}", inspection.to_json());
    } else {
        print!("{}", inspection.to_table());
    }
    Ok(())
}

/// The GPU column: the one call to the probe shader (`Renderer::probe_pixels`).
fn gpu_probe(
    params: &Params,
    (w, h): (u32, u32),
    pixel: [u32; 2],
    shaders: &shadelab::gpu::ShaderSet,
) -> Result<GpuProbe, InspectError> {
    let ctx = shadelab::gpu::GpuContext::headless()?;
    let mut renderer = shadelab::gpu::Renderer::with_shaders(&ctx.device, &ctx.queue, shaders)?;
    renderer.probe_pixels(params, w, h, &[pixel])?.into_iter().next().ok_or(InspectError::NoProbe)
}
