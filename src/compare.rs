//! Comparing a GPU image with a reference: code-value statistics, a discontinuity mask,
//! NVIDIA FLIP, and the actual / reference / difference PNGs written when a check fails.

use std::path::Path;

use image::RgbaImage;

/// Code-value differences over the pixels a mask keeps.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CodeStats {
    /// Pixels compared (not masked out).
    pub compared: usize,
    /// Pixels excluded by the mask.
    pub excluded: usize,
    /// Compared pixels whose every channel is within 1 code.
    pub within_1: usize,
    /// Compared pixels with a channel more than 2 codes off.
    pub over_2: usize,
    /// Compared pixels with a channel more than 1 code off.
    pub over_1: usize,
    /// Compared pixels near an internal discontinuity, checked against either side.
    pub side_checked: usize,
    pub max_diff: u8,
    /// Mean over compared pixels of the largest channel difference.
    pub mean_diff: f64,
}

impl CodeStats {
    /// Never 1.0 for an empty comparison: [`code_stats`] and [`reference_stats`] refuse those.
    pub fn fraction_within_1(&self) -> f64 {
        if self.compared == 0 { 0.0 } else { self.within_1 as f64 / self.compared as f64 }
    }

    pub fn excluded_fraction(&self) -> f64 {
        self.excluded as f64 / (self.compared + self.excluded).max(1) as f64
    }
}

impl std::fmt::Display for CodeStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:.4}% within 1 code, {} px > 2 codes, max {}, mean {:.4}, excluded {:.2}%, side-checked {:.2}%",
            100.0 * self.fraction_within_1(),
            self.over_2,
            self.max_diff,
            self.mean_diff,
            100.0 * self.excluded_fraction(),
            100.0 * self.side_checked as f64 / (self.compared + self.excluded).max(1) as f64
        )
    }
}

impl CodeStats {
    /// Counts one compared pixel whose largest channel difference is `d`.
    fn add(&mut self, d: u8) {
        self.compared += 1;
        self.max_diff = self.max_diff.max(d);
        // Running sum until `finish` turns it into the mean.
        self.mean_diff += f64::from(d);
        if d <= 1 {
            self.within_1 += 1;
        } else {
            self.over_1 += 1;
        }
        if d > 2 {
            self.over_2 += 1;
        }
    }

    fn finish(mut self) -> Result<Self, CompareError> {
        if self.compared == 0 {
            return Err(CompareError::NothingCompared { excluded: self.excluded });
        }
        self.mean_diff /= self.compared as f64;
        Ok(self)
    }
}

fn channel_diff(a: &image::Rgba<u8>, b: &image::Rgba<u8>) -> u8 {
    (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0)
}

/// Why two images could not be compared: a comparison that looks at no pixel, or at images
/// of different sizes, would pass anything.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CompareError {
    #[error("cannot compare a {a:?} image with a {b:?} image: the sizes differ")]
    SizeMismatch { a: (u32, u32), b: (u32, u32) },
    #[error("no pixel was compared ({excluded} excluded): an empty comparison proves nothing")]
    NothingCompared { excluded: usize },
}

fn same_size(a: &RgbaImage, b: &RgbaImage) -> Result<(), CompareError> {
    if a.dimensions() != b.dimensions() {
        return Err(CompareError::SizeMismatch { a: a.dimensions(), b: b.dimensions() });
    }
    Ok(())
}

/// Per-channel code differences of `a` and `b` where `exclude` is false (or everywhere).
pub fn code_stats(a: &RgbaImage, b: &RgbaImage, exclude: Option<&[bool]>) -> Result<CodeStats, CompareError> {
    same_size(a, b)?;
    let mut s = CodeStats::default();
    for (i, (pa, pb)) in a.pixels().zip(b.pixels()).enumerate() {
        if exclude.is_some_and(|m| m.get(i).copied().unwrap_or(false)) {
            s.excluded += 1;
        } else {
            s.add(channel_diff(pa, pb));
        }
    }
    s.finish()
}

/// Compares `actual` with a reference image the way the accuracy bar asks: pixels near a
/// silhouette are excluded; pixels near an internal discontinuity count as right when they
/// are within the tolerance of the reference on either side (any reference pixel within
/// `radius`); everywhere else pixel against pixel.
pub fn reference_stats(
    actual: &RgbaImage,
    reference: &crate::reference::ReferenceImage,
    radius: u32,
) -> Result<CodeStats, CompareError> {
    let expected = reference.to_rgba();
    same_size(actual, &expected)?;
    let silhouettes = reference.silhouette_mask(radius);
    let internal = reference.internal_edge_mask(radius);
    let (w, h) = (i64::from(expected.width()), i64::from(expected.height()));
    let r = i64::from(radius);
    let mut s = CodeStats::default();
    for (i, pa) in actual.pixels().enumerate() {
        if silhouettes[i] {
            s.excluded += 1;
            continue;
        }
        let (x, y) = (i as i64 % w, i as i64 / w);
        let d = if internal[i] {
            s.side_checked += 1;
            let mut best = u8::MAX;
            for yy in (y - r).max(0)..=(y + r).min(h - 1) {
                for xx in (x - r).max(0)..=(x + r).min(w - 1) {
                    best = best.min(channel_diff(pa, expected.get_pixel(xx as u32, yy as u32)));
                }
            }
            best
        } else {
            channel_diff(pa, expected.get_pixel(x as u32, y as u32))
        };
        s.add(d);
    }
    s.finish()
}

/// Mean NVIDIA FLIP error (0 = identical, 1 = maximally different) at a typical viewing
/// distance of 67 pixels per degree.
pub fn flip_mean(test: &RgbaImage, reference: &RgbaImage) -> Result<f64, CompareError> {
    let rgb = |img: &RgbaImage| -> Vec<u8> { img.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect() };
    same_size(test, reference)?;
    let (w, h) = test.dimensions();
    if w == 0 || h == 0 {
        return Err(CompareError::NothingCompared { excluded: 0 });
    }
    let t = nv_flip::FlipImageRgb8::with_data(w, h, &rgb(test));
    let r = nv_flip::FlipImageRgb8::with_data(w, h, &rgb(reference));
    let err = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let pool = nv_flip::FlipPool::from_image(&err);
    Ok(f64::from(pool.mean()))
}

/// The difference image: each channel's absolute difference scaled ×32 so 1 code shows.
pub fn difference_image(a: &RgbaImage, b: &RgbaImage) -> RgbaImage {
    // Over the common area: the failure images of a size mismatch still show something.
    let (w, h) = (a.width().min(b.width()), a.height().min(b.height()));
    RgbaImage::from_fn(w, h, |x, y| {
        let (pa, pb) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let d = |c: usize| (u32::from(pa[c].abs_diff(pb[c])) * 32).min(255) as u8;
        image::Rgba([d(0), d(1), d(2), 255])
    })
}

/// Writes `NAME-actual.png`, `NAME-reference.png` and `NAME-difference.png` into `dir`
/// and returns the paths, for a failing comparison.
pub fn write_failure_images(dir: &Path, name: &str, actual: &RgbaImage, reference: &RgbaImage) -> Vec<String> {
    let _ = std::fs::create_dir_all(dir);
    let mut out = Vec::new();
    for (suffix, img) in [
        ("actual", actual.clone()),
        ("reference", reference.clone()),
        ("difference", difference_image(actual, reference)),
    ] {
        let path = dir.join(format!("{name}-{suffix}.png"));
        if crate::png_file::write_png(&path, &img, &[]).is_ok() {
            out.push(path.display().to_string());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_or_mismatched_comparisons_are_errors() {
        let a = RgbaImage::new(4, 3);
        let b = RgbaImage::new(3, 4);
        assert!(matches!(code_stats(&a, &b, None), Err(CompareError::SizeMismatch { .. })));
        assert!(matches!(flip_mean(&a, &b), Err(CompareError::SizeMismatch { .. })));
        let all = vec![true; 12];
        assert_eq!(code_stats(&a, &a, Some(&all)), Err(CompareError::NothingCompared { excluded: 12 }));
        let empty = RgbaImage::new(0, 0);
        assert!(code_stats(&empty, &empty, None).is_err());
        assert!(flip_mean(&empty, &empty).is_err());
        // A real comparison still works, and an empty one never reports 100 %.
        let s = code_stats(&a, &a, None).ok();
        assert_eq!(s.map(|s| s.fraction_within_1()), Some(1.0));
        assert_eq!(CodeStats::default().fraction_within_1(), 0.0);
    }
}
