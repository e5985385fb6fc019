//! PNG output: images with the params that made them embedded as a text chunk, so an
//! exported slide can be loaded back as a preset.

use std::path::{Path, PathBuf};

use image::RgbaImage;

use crate::error::{ExportError, FigureError, ParamsError};
use crate::figure::Comparison;
use crate::files;
use crate::scene::Params;

/// The iTXt keyword that carries the params (RON) in exported PNGs.
pub const PARAMS_KEYWORD: &str = "shadelab-params";
/// The iTXt keyword that carries a whole comparison (RON, [`Comparison`]) in figure PNGs;
/// their `shadelab-params` chunk holds view A, so any reader of params still gets a scene.
pub const COMPARE_KEYWORD: &str = "shadelab-compare";

/// Writes `image` to `path` as PNG, with `params` embedded when given. The file is written
/// atomically (temporary file, sync, rename): a failure leaves an existing file intact.
pub fn write_png(path: &Path, image: &RgbaImage, params: Option<&Params>) -> Result<(), ExportError> {
    write_png_chunks(path, image, params, None)
}

/// Writes a figure: view A in the params chunk and the whole comparison in the compare chunk.
pub fn write_figure_png(path: &Path, image: &RgbaImage, comparison: &Comparison) -> Result<(), ExportError> {
    write_png_chunks(path, image, comparison.views.first(), Some(comparison))
}

fn write_png_chunks(
    path: &Path,
    image: &RgbaImage,
    params: Option<&Params>,
    comparison: Option<&Comparison>,
) -> Result<(), ExportError> {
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
        if let Some(p) = params {
            encoder.add_itxt_chunk(PARAMS_KEYWORD.to_owned(), p.to_ron()).map_err(to_io)?;
        }
        if let Some(c) = comparison {
            encoder.add_itxt_chunk(COMPARE_KEYWORD.to_owned(), c.to_ron()).map_err(to_io)?;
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

/// Reads the params embedded in a PNG written by [`write_png`] (the file through the capped
/// reader, the text chunk at most 1 MiB); relative texture paths are relative to the PNG.
pub fn read_png_params(path: &Path) -> Result<Params, ParamsError> {
    let text =
        read_png_text(path, PARAMS_KEYWORD)?.ok_or_else(|| ParamsError::PngWithoutParams { path: path.to_owned() })?;
    let mut params = Params::from_ron(&text).map_err(|e| e.in_file(path))?;
    params.resolve_paths(path)?;
    Ok(params)
}

/// The comparison embedded in a figure PNG written by [`write_figure_png`] (read as
/// [`read_png_params`] reads, through the capped reader); `None` for a PNG of one view or a
/// file that is not a PNG.
pub fn read_png_compare(path: &Path) -> Result<Option<Comparison>, FigureError> {
    if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
        return Ok(None);
    }
    let Some(text) = read_png_text(path, COMPARE_KEYWORD)? else { return Ok(None) };
    let in_file = |e: FigureError| FigureError::InFile { path: path.to_owned(), error: Box::new(e) };
    let mut comparison = Comparison::from_ron(&text).map_err(in_file)?;
    for view in &mut comparison.views {
        view.resolve_paths(path)?;
    }
    Ok(Some(comparison))
}

/// The text of the iTXt chunk `keyword` of a PNG (the file through the capped reader, the
/// chunks at most 4 MiB together), `None` without one.
fn read_png_text(path: &Path, keyword: &str) -> Result<Option<String>, ParamsError> {
    let bytes = files::read(path, files::Kind::Png)?;
    let bad = |reason: String| ParamsError::BadPng { path: path.to_owned(), reason };
    let limits = png::Limits { bytes: files::PARAMS_LIMIT as usize * 4 };
    let decoder = png::Decoder::new_with_limits(std::io::Cursor::new(bytes.as_slice()), limits);
    let reader = decoder.read_info().map_err(|e| bad(e.to_string()))?;
    let Some(chunk) = reader.info().utf8_text.iter().find(|c| c.keyword == keyword) else { return Ok(None) };
    let text = chunk.get_text().map_err(|e| bad(format!("its '{keyword}' text chunk: {e}")))?;
    Ok(Some(text))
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
