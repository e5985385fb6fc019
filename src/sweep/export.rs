//! Writing a sweep: each frame rendered through the one render path and streamed into the
//! encoder, which runs on its own thread and writes a temporary file renamed at the end.

use std::path::Path;
use std::sync::mpsc;

use image::RgbaImage;

use super::error::SweepError;
use super::frame;
use super::spec::{GIF_MAX_FPS, Sweep};
use crate::export::COMPARE_KEYWORD;
use crate::figure;
use crate::gif_file::{self, GifAnimation};
use crate::gpu::Renderer;
use crate::png_file::{self, Animation};
use crate::presets::Preset;
use crate::scene::PARAMS_KEYWORD;

/// The text keyword that carries the sweep itself (RON) beside the first frame's params.
pub const SWEEP_KEYWORD: &str = "shadelab-sweep";

/// Frames rendered ahead of the encoder: the GPU renders frame k + 1 while frame k is
/// encoded, and at most this many frames wait in memory.
const QUEUE: usize = 2;

/// The file formats of a sweep, by `--out`'s extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Apng,
    Gif,
}

impl Format {
    /// `.png` (animated PNG) or `.gif`; anything else is an error naming both.
    pub fn of(out: &Path) -> Result<Format, SweepError> {
        match out.extension().map(|e| e.to_ascii_lowercase()) {
            Some(e) if e == "png" => Ok(Format::Apng),
            Some(e) if e == "gif" => Ok(Format::Gif),
            _ => Err(SweepError::Extension { path: out.to_owned() }),
        }
    }
}

impl Sweep {
    /// The checks of `out` before any rendering: its extension, that it can be written, and
    /// that the format plays the frame rate.
    pub fn check_output(&self, out: &Path) -> Result<Format, SweepError> {
        let format = Format::of(out)?;
        crate::files::check_output(out).map_err(SweepError::Output)?;
        if format == Format::Gif && self.fps > GIF_MAX_FPS {
            return Err(SweepError::GifFps { fps: self.fps, max: GIF_MAX_FPS });
        }
        Ok(format)
    }

    /// The checks of the frame size: what `shadelab render` refuses for this scene.
    pub fn check_size(&self, start: &Preset, (w, h): (u32, u32)) -> Result<(), SweepError> {
        crate::scene::check_size(w, h)?;
        if let Preset::Compare(c) = start {
            figure::check_size(c, w, h)?;
        }
        let (fw, fh) = frame::frame_size(self, (w, h));
        crate::scene::check_size(fw, fh)?;
        Ok(())
    }
}

/// Renders every frame through `renderer` (the one render path: gpu for one view,
/// figure::render for a comparison — exactly what `shadelab render` does, so each frame is
/// byte for byte `shadelab render` of that value) and writes `out` (.png APNG / .gif)
/// atomically. `progress(done, total)` is called after each frame; returning false cancels
/// (then nothing is written and Err(SweepError::Cancelled) is returned).
pub fn export(
    sweep: &Sweep,
    start: &Preset,
    size: (u32, u32),
    out: &Path,
    renderer: &mut Renderer,
    progress: &mut dyn FnMut(usize, usize) -> bool,
) -> Result<(), SweepError> {
    let format = sweep.check_output(out)?;
    sweep.check(start)?;
    sweep.check_size(start, size)?;
    let texts = texts(sweep, &sweep.scene(start, 0)?);
    let total = sweep.frame_count();
    let frames = u32::try_from(total).unwrap_or(u32::MAX);
    let frame_size = frame::frame_size(sweep, size);
    let (tx, rx) = mpsc::sync_channel::<RgbaImage>(QUEUE);
    std::thread::scope(|scope| {
        let encoder = scope.spawn(move || {
            let mut next = || rx.recv().ok();
            match format {
                Format::Apng => {
                    let animation = Animation { frames, delay: apng_delay(sweep.fps) };
                    png_file::write_apng(out, frame_size, &texts, animation, &mut next)
                }
                Format::Gif => {
                    let animation = GifAnimation { frames, delay_cs: gif_delay(sweep.fps) };
                    gif_file::write_gif(out, frame_size, &texts, animation, &mut next)
                }
            }
        });
        let rendered = render_all(sweep, start, size, renderer, progress, &tx);
        // Dropping the sender ends the encoder's frames: early, it abandons the file.
        drop(tx);
        let written = encoder.join().unwrap_or_else(|_| {
            Err(crate::png_file::ExportError::Encode { path: out.to_owned(), reason: "the encoder panicked".into() })
        });
        // A render error or a cancel comes first: the encoder only saw the frames stop.
        rendered?;
        Ok(written?)
    })
}

/// Renders, composes and sends each frame; stops at the first error, at a cancel (before the
/// frame is sent, so the encoder never completes the file) or when the encoder has failed.
fn render_all(
    sweep: &Sweep,
    start: &Preset,
    size: (u32, u32),
    renderer: &mut Renderer,
    progress: &mut dyn FnMut(usize, usize) -> bool,
    tx: &mpsc::SyncSender<RgbaImage>,
) -> Result<(), SweepError> {
    let values = sweep.values();
    let total = values.len();
    for (k, value) in values.iter().enumerate() {
        let scene = sweep.scene(start, k)?;
        let image = frame::render_frame(sweep, &scene, *value, size, renderer)?;
        if !progress(k + 1, total) {
            return Err(SweepError::Cancelled);
        }
        if tx.send(image).is_err() {
            // The encoder stopped with an error of its own, which `export` returns.
            return Ok(());
        }
    }
    Ok(())
}

/// The params of the first frame (view A of a comparison, and the whole comparison) and the
/// sweep, as the file's text records.
fn texts(sweep: &Sweep, first: &Preset) -> Vec<(&'static str, String)> {
    let mut texts = Vec::new();
    match first {
        Preset::Single(p) => texts.push((PARAMS_KEYWORD, p.to_ron())),
        Preset::Compare(c) => {
            if let Some(a) = c.views.first() {
                texts.push((PARAMS_KEYWORD, a.to_ron()));
            }
            texts.push((COMPARE_KEYWORD, c.to_ron()));
        }
    }
    let pretty = ron::ser::PrettyConfig::new().compact_arrays(true);
    if let Ok(text) = ron::ser::to_string_pretty(sweep, pretty) {
        texts.push((SWEEP_KEYWORD, text));
    }
    texts
}

/// APNG's delay as a fraction of a second: 1/fps for whole frame rates, else in milliseconds.
fn apng_delay(fps: f64) -> (u16, u16) {
    if fps.fract() == 0.0 && (1.0..=f64::from(u16::MAX)).contains(&fps) {
        (1, fps as u16)
    } else {
        ((1000.0 / fps).round().clamp(1.0, f64::from(u16::MAX)) as u16, 1000)
    }
}

/// GIF's delay in hundredths of a second (at least 2: viewers slow 0 and 1 down to 10).
fn gif_delay(fps: f64) -> u16 {
    (100.0 / fps).round().clamp(2.0, f64::from(u16::MAX)) as u16
}
