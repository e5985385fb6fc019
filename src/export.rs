//! PNG output: images with the params that made them embedded as a text chunk, so an
//! exported slide can be loaded back as a preset.

use std::io::BufWriter;
use std::path::{Path, PathBuf};

use image::RgbaImage;

use crate::error::{ExportError, ParamsError};
use crate::scene::Params;

/// The iTXt keyword that carries the params (RON) in exported PNGs.
pub const PARAMS_KEYWORD: &str = "shadelab-params";

/// Writes `image` to `path` as PNG, with `params` embedded when given.
pub fn write_png(path: &Path, image: &RgbaImage, params: Option<&Params>) -> Result<(), ExportError> {
    let io = |error| ExportError::Io { path: path.to_owned(), error };
    let enc = |e: png::EncodingError| match e {
        png::EncodingError::IoError(error) => ExportError::Io { path: path.to_owned(), error },
        e => ExportError::Encode { path: path.to_owned(), reason: e.to_string() },
    };
    let file = std::fs::File::create(path).map_err(io)?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), image.width(), image.height());
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    if let Some(p) = params {
        encoder.add_itxt_chunk(PARAMS_KEYWORD.to_owned(), p.to_ron()).map_err(enc)?;
    }
    let mut writer = encoder.write_header().map_err(enc)?;
    writer.write_image_data(image.as_raw()).map_err(enc)?;
    writer.finish().map_err(enc)?;
    Ok(())
}

/// Reads the params embedded in a PNG written by [`write_png`].
pub fn read_png_params(path: &Path) -> Result<Params, ParamsError> {
    let file = std::fs::File::open(path).map_err(|e| ParamsError::Io(path.to_owned(), e))?;
    let bad =
        |reason: String| ParamsError::InFile { path: path.to_owned(), error: Box::new(ParamsError::Parse(reason)) };
    let decoder = png::Decoder::new(std::io::BufReader::new(file));
    let reader = decoder.read_info().map_err(|e| bad(format!("not a readable PNG: {e}")))?;
    let chunk = reader.info().utf8_text.iter().find(|c| c.keyword == PARAMS_KEYWORD).ok_or_else(|| {
        bad(format!("this PNG has no '{PARAMS_KEYWORD}' text chunk (it was not exported by shadelab)"))
    })?;
    let text = chunk.get_text().map_err(|e| bad(e.to_string()))?;
    Params::from_ron(&text).map_err(|e| e.in_file(path))
}

/// Loads params from a `.ron` file or from a PNG exported by shadelab.
pub fn load_params_file(path: &Path) -> Result<Params, ParamsError> {
    let is_png = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if is_png { read_png_params(path) } else { Params::load(path) }
}

/// `path`, or `stem-2.ext`, `stem-3.ext`, … : the first that does not exist yet, so an
/// export never overwrites a file silently.
pub fn unused_path(path: &Path) -> PathBuf {
    if !path.exists() {
        return path.to_owned();
    }
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let ext = path.extension().map(|s| s.to_string_lossy().into_owned());
    (2..)
        .map(|i| {
            let name = match &ext {
                Some(e) => format!("{stem}-{i}.{e}"),
                None => format!("{stem}-{i}"),
            };
            path.with_file_name(name)
        })
        .find(|p| !p.exists())
        .unwrap_or_else(|| path.to_owned())
}
