//! PNG files: an RGBA image with text chunks, written atomically (temporary file, sync,
//! rename). The bottom layer of every PNG shadelab writes (exports, figures, the failure
//! images of comparisons), so image statistics need not import the export layer.

use std::borrow::Borrow;
use std::path::{Path, PathBuf};

use image::RgbaImage;

use crate::files::{self, FileError};

#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error("cannot encode PNG {path}: {reason}")]
    Encode { path: PathBuf, reason: String },
}

/// Writes `image` to `path` as PNG with the iTXt chunks `texts` (keyword, text). A failure
/// leaves an existing file intact.
pub fn write_png(path: &Path, image: &RgbaImage, texts: &[(&str, String)]) -> Result<(), ExportError> {
    let mut once = Some(image);
    write_frames(path, image.dimensions(), texts, None, &mut || once.take())
}

/// An animated PNG's frame count and frame delay (numerator / denominator seconds); it loops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Animation {
    pub frames: u32,
    pub delay: (u16, u16),
}

/// Writes an animated PNG (APNG) of `animation.frames` frames of `size`, each asked of `next`
/// as it is encoded, so only one frame is held here at a time. The first frame is also the
/// still image viewers without APNG show. `next` returning `None` (the caller's render failed
/// or was cancelled) abandons the file: nothing is written and an existing file is intact.
pub fn write_apng(
    path: &Path,
    size: (u32, u32),
    texts: &[(&str, String)],
    animation: Animation,
    next: &mut dyn FnMut() -> Option<RgbaImage>,
) -> Result<(), ExportError> {
    write_frames(path, size, texts, Some(animation), next)
}

/// `next` gives owned frames (a sweep) or borrowed ones (one still image, not copied).
fn write_frames<B: Borrow<RgbaImage>>(
    path: &Path,
    (width, height): (u32, u32),
    texts: &[(&str, String)],
    animation: Option<Animation>,
    next: &mut dyn FnMut() -> Option<B>,
) -> Result<(), ExportError> {
    let mut encode_error = None;
    let result = files::write_atomic(path, |out| {
        let to_io = |e: png::EncodingError| match e {
            png::EncodingError::IoError(e) => e,
            e => std::io::Error::other(e.to_string()),
        };
        let mut encoder = png::Encoder::new(out, width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        // fdeflate's PNG-tuned mode: the default (miniz) took 60 % of a 3840×2160 export's
        // whole time; this is ~3× faster overall for files ~1.6× larger (3.0 MB, not 1.9 MB,
        // for the floor), still lossless. flate2 level 1 was no faster and larger still.
        encoder.set_compression(png::Compression::Fast);
        let frames = animation.map_or(1, |a| a.frames);
        if let Some(a) = animation {
            // 0 plays: loop forever, as a slide's animation should.
            encoder.set_animated(a.frames, 0).map_err(to_io)?;
            encoder.set_frame_delay(a.delay.0, a.delay.1).map_err(to_io)?;
        }
        for (keyword, text) in texts {
            encoder.add_itxt_chunk((*keyword).to_owned(), text.clone()).map_err(to_io)?;
        }
        let mut writer = encoder.write_header().map_err(to_io)?;
        for _ in 0..frames {
            let Some(image) = next() else { return Err(std::io::Error::other("the frames stopped")) };
            let image = image.borrow();
            if image.dimensions() != (width, height) {
                encode_error = Some(format!("a frame is {}×{}, not {width}×{height}", image.width(), image.height()));
                return Err(std::io::Error::other("PNG encoding failed"));
            }
            writer.write_image_data(image.as_raw()).map_err(|e| match e {
                png::EncodingError::IoError(e) => e,
                e => {
                    encode_error = Some(e.to_string());
                    std::io::Error::other("PNG encoding failed")
                }
            })?;
        }
        writer.finish().map_err(to_io)
    });
    match (result, encode_error) {
        (Err(_), Some(reason)) => Err(ExportError::Encode { path: path.to_owned(), reason }),
        (r, _) => r.map_err(ExportError::from),
    }
}
