//! How long one frame of a student's shader takes: the window draws a student's function live
//! only once a child process has timed it (a software rasteriser cannot be interrupted, so a
//! slow or endless shader must never reach the window's own device).

use std::time::Instant;

use super::catalogue::{CheckScene, Exercise, Kind};
use super::compose::student_set;
use super::error::ExerciseError;
use crate::gpu::Renderer;
use crate::scene::Params;

/// The scene a code exercise opens on: its first scene check's preset with its patch (the
/// default scene for an exercise whose checks are rows of samples).
pub fn first_scene(exercise: &Exercise) -> Params {
    let Kind::Code(code) = &exercise.kind else { return Params::default() };
    code.checks
        .iter()
        .find_map(|check| match &check.scene {
            CheckScene::Scene { preset, patch, .. } => {
                crate::presets::load(preset).ok().and_then(|p| crate::scene::patch(&p, patch).ok())
            }
            _ => None,
        })
        .unwrap_or_default()
}

/// Milliseconds of one steady frame (the second: the first compiles the pipeline) of `text`
/// drawing `params` at `width × height`, render and readback.
pub fn frame_ms(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    exercise: &Exercise,
    file: &str,
    text: &str,
    params: &Params,
    (width, height): (u32, u32),
) -> Result<f64, ExerciseError> {
    let Kind::Code(code) = &exercise.kind else {
        return Err(ExerciseError::NotCode { name: exercise.name.clone() });
    };
    let set = student_set(code, file, text)?;
    let mut renderer = Renderer::with_shaders(device, queue, &set)?;
    renderer.render_image(params, width, height)?;
    let start = Instant::now();
    renderer.render_image(params, width, height)?;
    Ok(start.elapsed().as_secs_f64() * 1e3)
}
