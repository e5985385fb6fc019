//! Deserialisers for the integer fields of [`crate::scene::Params`]: a negative or huge
//! count is reported with the field's name and range ("cel.bands = -3 is out of range:
//! allowed 1 to 64"), where serde alone would say "expected u32" without either.

use serde::Deserializer;
use serde::de::{self, Visitor};

use super::ranges::{BANDS_RANGE, SEGMENTS_RANGE, SUBDIVISIONS_RANGE};
use crate::error::compact;

/// Any number the file holds, kept exactly enough to judge it against a `u32` range.
struct AnyNumber;

impl Visitor<'_> for AnyNumber {
    type Value = f64;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a whole number")
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
        Ok(v as f64)
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
        Ok(v as f64)
    }

    fn visit_i128<E: de::Error>(self, v: i128) -> Result<f64, E> {
        Ok(v as f64)
    }

    fn visit_u128<E: de::Error>(self, v: u128) -> Result<f64, E> {
        Ok(v as f64)
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
        Ok(v)
    }
}

fn bounded<'de, D: Deserializer<'de>>(d: D, field: &str, min: u32, max: u32) -> Result<u32, D::Error> {
    let v = d.deserialize_any(AnyNumber)?;
    if !v.is_finite() {
        return Err(de::Error::custom(format!("{field} = {} is not a finite number", compact(v))));
    }
    if v.fract() != 0.0 {
        return Err(de::Error::custom(format!("{field} = {} must be a whole number from {min} to {max}", compact(v))));
    }
    if v < f64::from(min) || v > f64::from(max) {
        return Err(de::Error::custom(format!("{field} = {} is out of range: allowed {min} to {max}", compact(v))));
    }
    Ok(v as u32)
}

pub fn bands<'de, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
    bounded(d, "cel.bands", BANDS_RANGE.0, BANDS_RANGE.1)
}

pub fn sphere_segments<'de, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
    bounded(d, "scene.sphere_segments", SEGMENTS_RANGE.0, SEGMENTS_RANGE.1)
}

pub fn floor_subdivisions<'de, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
    bounded(d, "scene.floor_subdivisions", SUBDIVISIONS_RANGE.0, SUBDIVISIONS_RANGE.1)
}

pub fn msaa<'de, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
    let v = bounded(d, "quality.msaa", 1, 4)?;
    if matches!(v, 1 | 4) {
        Ok(v)
    } else {
        Err(de::Error::custom(format!("quality.msaa = {v} is not allowed: use 1 or 4 samples per pixel")))
    }
}
