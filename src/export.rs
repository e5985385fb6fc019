//! PNG output: images with the params that made them embedded as a text chunk, so an
//! exported slide can be loaded back as a preset.

use std::path::{Path, PathBuf};

use image::RgbaImage;

use crate::figure::{Comparison, FigureError};
use crate::files;
use crate::gif_file;
use crate::png_file;
pub use crate::png_file::ExportError;
pub use crate::scene::PARAMS_KEYWORD;
use crate::scene::{Params, ParamsError};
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
    let mut texts = Vec::new();
    if let Some(p) = params {
        texts.push((PARAMS_KEYWORD, p.to_ron()));
    }
    if let Some(c) = comparison {
        texts.push((COMPARE_KEYWORD, c.to_ron()));
    }
    png_file::write_png(path, image, &texts)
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
/// file that is not a PNG (or a sweep's GIF).
pub fn read_png_compare(path: &Path) -> Result<Option<Comparison>, FigureError> {
    let text = if is_gif(path) {
        read_gif_text(path, COMPARE_KEYWORD)?
    } else if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
        read_png_text(path, COMPARE_KEYWORD)?
    } else {
        None
    };
    let Some(text) = text else { return Ok(None) };
    let in_file = |e: FigureError| FigureError::InFile { path: path.to_owned(), error: Box::new(e) };
    let mut comparison = Comparison::from_ron(&text).map_err(in_file)?;
    for view in &mut comparison.views {
        view.resolve_paths(path)?;
    }
    Ok(Some(comparison))
}

/// How much of a PNG or GIF is read for its texts: they come before the image data and take
/// at most 4 MiB together (a sweep's file can be far larger than the texts or any cap).
const HEAD_LIMIT: u64 = files::PARAMS_LIMIT * 8;

/// The text of the iTXt chunk `keyword` of a PNG (the file's head through the capped reader,
/// the chunks at most 4 MiB together), `None` without one.
fn read_png_text(path: &Path, keyword: &str) -> Result<Option<String>, ParamsError> {
    let bytes = files::read_head(path, files::Kind::Png, HEAD_LIMIT)?;
    let bad = |reason: String| ParamsError::BadPng { path: path.to_owned(), reason };
    let limits = png::Limits { bytes: files::PARAMS_LIMIT as usize * 4 };
    let decoder = png::Decoder::new_with_limits(std::io::Cursor::new(bytes.as_slice()), limits);
    let reader = decoder.read_info().map_err(|e| bad(e.to_string()))?;
    let Some(chunk) = reader.info().utf8_text.iter().find(|c| c.keyword == keyword) else { return Ok(None) };
    let text = chunk.get_text().map_err(|e| bad(format!("its '{keyword}' text chunk: {e}")))?;
    Ok(Some(text))
}

/// Loads params from a `.ron` file, a PNG exported by shadelab or a sweep's GIF.
pub fn load_params_file(path: &Path) -> Result<Params, ParamsError> {
    if is_gif(path) {
        return read_gif_params(path);
    }
    let is_png = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if is_png { read_png_params(path) } else { Params::load(path) }
}

fn is_gif(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gif"))
}

/// The params of a sweep's GIF (its first frame's), as [`read_png_params`] reads a PNG's.
pub fn read_gif_params(path: &Path) -> Result<Params, ParamsError> {
    let text =
        read_gif_text(path, PARAMS_KEYWORD)?.ok_or_else(|| ParamsError::PngWithoutParams { path: path.to_owned() })?;
    let mut params = Params::from_ron(&text).map_err(|e| e.in_file(path))?;
    params.resolve_paths(path)?;
    Ok(params)
}

/// The text record `keyword` of a GIF written by shadelab (the file's head through the capped
/// reader, as much as a PNG's text chunks may take), `None` without one.
fn read_gif_text(path: &Path, keyword: &str) -> Result<Option<String>, ParamsError> {
    let texts = gif_file::read_gif_texts(path, HEAD_LIMIT).map_err(|e| match e {
        gif_file::GifError::File(e) => ParamsError::File(e),
        gif_file::GifError::Bad { path, reason } => ParamsError::BadPng { path, reason },
    })?;
    Ok(texts.into_iter().find(|(k, _)| k == keyword).map(|(_, t)| t))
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
