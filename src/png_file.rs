//! PNG files: an RGBA image with text chunks, written atomically (temporary file, sync,
//! rename). The bottom layer of every PNG shadelab writes (exports, figures, the failure
//! images of comparisons), so image statistics need not import the export layer.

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
    let mut encode_error = None;
    let result = files::write_atomic(path, |out| {
        let to_io = |e: png::EncodingError| match e {
            png::EncodingError::IoError(e) => e,
            e => std::io::Error::other(e.to_string()),
        };
        let mut encoder = png::Encoder::new(out, image.width(), image.height());
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        // fdeflate's PNG-tuned mode: the default (miniz) took 60 % of a 3840×2160 export's
        // whole time; this is ~3× faster overall for files ~1.6× larger (3.0 MB, not 1.9 MB,
        // for the floor), still lossless. flate2 level 1 was no faster and larger still.
        encoder.set_compression(png::Compression::Fast);
        for (keyword, text) in texts {
            encoder.add_itxt_chunk((*keyword).to_owned(), text.clone()).map_err(to_io)?;
        }
        let mut writer = encoder.write_header().map_err(to_io)?;
        writer.write_image_data(image.as_raw()).map_err(|e| match e {
            png::EncodingError::IoError(e) => e,
            e => {
                encode_error = Some(e.to_string());
                std::io::Error::other("PNG encoding failed")
            }
        })?;
        writer.finish().map_err(to_io)
    });
    match (result, encode_error) {
        (Err(_), Some(reason)) => Err(ExportError::Encode { path: path.to_owned(), reason }),
        (r, _) => r.map_err(ExportError::from),
    }
}
