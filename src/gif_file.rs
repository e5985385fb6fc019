//! GIF files: animated RGBA frames, each with its own 256-colour palette (NeuQuant), and text
//! records (keyword, text) in application extensions, written atomically as PNGs are. The
//! GIF twin of `png_file.rs`, for sweeps.
//!
//! The texts are application extensions "SHADELAB" "1.0" whose data is `keyword`, a NUL and
//! the UTF-8 text, written before the first frame: a reader finds them without decoding any
//! image data, and a viewer skips them as it skips any application extension it does not know.

use std::borrow::Cow;
use std::path::Path;

use image::RgbaImage;

use crate::files::{self, FileError, Kind};
use crate::png_file::ExportError;

/// The application extension's identifier (8 bytes) and authentication code (3 bytes).
const APPLICATION: &[u8; 11] = b"SHADELAB1.0";

/// How hard NeuQuant works on each frame's palette: gif's scale from 1 (best, slowest) to 30
/// (it learns from every 30th pixel). NeuQuant's learning was 55 % of a GIF sweep's time at
/// its default 10; 30 halves the whole sweep's time for a mean CIEDE2000 of 0.26 instead of
/// 0.23 (BENCHMARKS.md, "Sweeps").
pub const QUANTISER_SPEED: i32 = 30;

/// A GIF's frame count and frame delay in hundredths of a second (GIF's unit); it loops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GifAnimation {
    pub frames: u32,
    pub delay_cs: u16,
}

#[derive(Debug, thiserror::Error)]
pub enum GifError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error("{path} is not a readable GIF: {reason}", path = .path.display())]
    Bad { path: std::path::PathBuf, reason: String },
}

/// Writes `animation.frames` frames of `size`, each asked of `next` and quantised as it is
/// written (one frame held at a time). `next` returning `None` abandons the file, as
/// [`crate::png_file::write_apng`] does.
pub fn write_gif(
    path: &Path,
    (width, height): (u32, u32),
    texts: &[(&str, String)],
    animation: GifAnimation,
    next: &mut dyn FnMut() -> Option<RgbaImage>,
) -> Result<(), ExportError> {
    let encode = |reason: String| ExportError::Encode { path: path.to_owned(), reason };
    let (Ok(w), Ok(h)) = (u16::try_from(width), u16::try_from(height)) else {
        return Err(encode(format!("{width}×{height} is larger than GIF's 65535×65535")));
    };
    let mut encode_error = None;
    let result = files::write_atomic(path, |out| {
        let mut fail = |e: gif::EncodingError| match e {
            gif::EncodingError::Io(e) => e,
            e => {
                encode_error = Some(e.to_string());
                std::io::Error::other("GIF encoding failed")
            }
        };
        let mut encoder = gif::Encoder::new(out, w, h, &[]).map_err(&mut fail)?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(&mut fail)?;
        for (keyword, text) in texts {
            let data = [keyword.as_bytes(), b"\0", text.as_bytes()].concat();
            let blocks: [&[u8]; 2] = [APPLICATION, &data];
            encoder
                .write_raw_extension(gif::AnyExtension(gif::Extension::Application as u8), &blocks)
                .map_err(&mut fail)?;
        }
        for _ in 0..animation.frames {
            let Some(mut image) = next() else { return Err(std::io::Error::other("the frames stopped")) };
            if image.dimensions() != (width, height) {
                return Err(std::io::Error::other(format!("a frame is {}×{}", image.width(), image.height())));
            }
            let mut frame = gif::Frame::from_rgba_speed(w, h, &mut image, QUANTISER_SPEED);
            frame.delay = animation.delay_cs;
            encoder.write_frame(&frame).map_err(&mut fail)?;
        }
        encoder.into_inner().map(drop).map_err(fail)
    });
    match (result, encode_error) {
        (Err(_), Some(reason)) => Err(encode(reason)),
        (r, _) => r.map_err(ExportError::from),
    }
}

/// The text records written by [`write_gif`], in order (the file read through the capped
/// reader, only up to its first frame and at most `limit` bytes of it).
pub fn read_gif_texts(path: &Path, limit: u64) -> Result<Vec<(String, String)>, GifError> {
    let bytes = files::read_head(path, Kind::Gif, limit)?;
    let bad = |reason: String| GifError::Bad { path: path.to_owned(), reason };
    let mut decoder = gif::streaming_decoder::StreamingDecoder::new();
    let mut input: &[u8] = &bytes;
    let (mut texts, mut current): (Vec<(String, String)>, Option<Vec<u8>>) = (Vec::new(), None);
    let mut ours = false;
    loop {
        if input.is_empty() {
            // The file ended (or the head did) before any frame.
            break;
        }
        let mut none = gif::streaming_decoder::OutputBuffer::None;
        let (used, decoded) = decoder.update(input, &mut none).map_err(|e| bad(e.to_string()))?;
        if used == 0 && matches!(decoded, gif::streaming_decoder::Decoded::Nothing) {
            break;
        }
        input = &input[used..];
        match decoded {
            gif::streaming_decoder::Decoded::SubBlock { ext, is_last }
                if ext.0 == gif::Extension::Application as u8 =>
            {
                let data = decoder.last_ext_sub_block();
                match current.as_mut() {
                    None if !ours => {
                        ours = data == APPLICATION;
                        if ours {
                            current = Some(Vec::new());
                        }
                    }
                    Some(text) => text.extend_from_slice(data),
                    None => {}
                }
                if is_last {
                    if let Some(record) = current.take() {
                        texts.push(record_of(&record).map_err(bad)?);
                    }
                    ours = false;
                }
            }
            gif::streaming_decoder::Decoded::FrameMetadata(_) => break,
            _ => {}
        }
    }
    Ok(texts)
}

fn record_of(data: &[u8]) -> Result<(String, String), String> {
    let nul = data.iter().position(|b| *b == 0).ok_or("a shadelab record has no keyword")?;
    let text = |b: &[u8]| String::from_utf8(b.to_vec()).map_err(|e| format!("a shadelab record is not UTF-8: {e}"));
    Ok((text(&data[..nul])?, text(&data[nul + 1..])?))
}

/// Every frame of a GIF as RGBA, composed as a viewer shows it (the tests and the palette's
/// error measurement read sweeps back with it).
pub fn read_gif_frames(bytes: &[u8]) -> Result<Vec<RgbaImage>, String> {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(bytes).map_err(|e| e.to_string())?;
    let (w, h) = (u32::from(decoder.width()), u32::from(decoder.height()));
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().map_err(|e| e.to_string())? {
        // Sweeps write whole frames; a partial one is placed on a transparent canvas.
        let buffer: Cow<[u8]> = Cow::Borrowed(&frame.buffer);
        let part = RgbaImage::from_raw(u32::from(frame.width), u32::from(frame.height), buffer.into_owned())
            .ok_or("a frame's size does not match its pixels")?;
        if (part.width(), part.height()) == (w, h) {
            frames.push(part);
        } else {
            let mut canvas = RgbaImage::new(w, h);
            image::imageops::replace(&mut canvas, &part, i64::from(frame.left), i64::from(frame.top));
            frames.push(canvas);
        }
    }
    Ok(frames)
}
