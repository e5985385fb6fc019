//! Validation of [`Params`]: every number finite and inside its range, with the field, the
//! value and the range named on failure.

use super::error::ParamsError;
use super::params::{Camera, MAX_LIGHTS, Params};
use super::ranges::{
    BANDS_RANGE, COLOR_RANGE, GAMMA_RANGE, POSITION_LIMIT, RIM_POWER_RANGE, SEGMENTS_RANGE, SHININESS_RANGE,
    STRENGTH_RANGE, SUBDIVISIONS_RANGE,
};

/// Allowed range of one numeric field, inclusive.
struct Range {
    field: &'static str,
    min: f64,
    max: f64,
}

const fn range(field: &'static str, min: f64, max: f64) -> Range {
    Range { field, min, max }
}

impl Params {
    /// Checks every value: finite and inside its range, with the field named on failure.
    pub fn validate(&self) -> Result<(), ParamsError> {
        let (s0, s1) = SHININESS_RANGE;
        let (g0, g1) = GAMMA_RANGE;
        let (r0, r1) = RIM_POWER_RANGE;
        let (k0, k1) = STRENGTH_RANGE;
        let (c0, c1) = COLOR_RANGE;
        let mut checks: Vec<(Range, f64)> = vec![
            (range("specular.phong_exponent", s0, s1), self.specular.phong_exponent),
            (range("specular.blinn_exponent", s0, s1), self.specular.blinn_exponent),
            (range("specular.strength", k0, k1), self.specular.strength),
            (range("ambient", k0, k1), self.ambient),
            (range("rim.power", r0, r1), self.rim.power),
            (range("rim.strength", k0, k1), self.rim.strength),
            (range("output.gamma", g0, g1), self.output.gamma),
            (range("texture.gamma", g0, g1), self.texture.gamma),
            (range("attenuation.kc", 0.0, 100.0), self.attenuation.kc),
            (range("attenuation.kl", 0.0, 100.0), self.attenuation.kl),
            (range("attenuation.kq", 0.0, 100.0), self.attenuation.kq),
        ];
        for (i, c) in self.rim.color.iter().enumerate() {
            checks.push((range(["rim.color[0]", "rim.color[1]", "rim.color[2]"][i], c0, c1), *c));
        }
        for (i, c) in self.cel.color.iter().enumerate() {
            checks.push((range(["cel.color[0]", "cel.color[1]", "cel.color[2]"][i], c0, c1), *c));
        }
        for (i, c) in self.base_color.iter().enumerate() {
            checks.push((range(["base_color[0]", "base_color[1]", "base_color[2]"][i], 0.0, 1.0), *c));
        }
        for (range, value) in &checks {
            check(range.field, *value, range.min, range.max)?;
        }
        self.camera.validate()?;
        self.validate_counts()?;
        self.validate_lights()
    }

    /// The integer fields and the relations between fields.
    fn validate_counts(&self) -> Result<(), ParamsError> {
        let int = |field: &str, value: u32, (min, max): (u32, u32)| {
            if (min..=max).contains(&value) {
                Ok(())
            } else {
                Err(ParamsError::OutOfRange {
                    field: field.to_owned(),
                    value: f64::from(value),
                    min: f64::from(min),
                    max: f64::from(max),
                })
            }
        };
        int("cel.bands", self.cel.bands, BANDS_RANGE)?;
        int("scene.sphere_segments", self.scene.sphere_segments, SEGMENTS_RANGE)?;
        int("scene.floor_subdivisions", self.scene.floor_subdivisions, SUBDIVISIONS_RANGE)?;
        if !matches!(self.quality.msaa, 1 | 4) {
            return Err(ParamsError::Inconsistent(format!(
                "quality.msaa = {} is not allowed: use 1 or 4 samples per pixel",
                self.quality.msaa
            )));
        }
        if self.lights.is_empty() || self.lights.len() > MAX_LIGHTS {
            return Err(ParamsError::OutOfRange {
                field: "lights (count)".into(),
                value: self.lights.len() as f64,
                min: 1.0,
                max: MAX_LIGHTS as f64,
            });
        }
        Ok(())
    }

    fn validate_lights(&self) -> Result<(), ParamsError> {
        let (k0, k1) = STRENGTH_RANGE;
        let (c0, c1) = COLOR_RANGE;
        let p = POSITION_LIMIT;
        for (i, light) in self.lights.iter().enumerate() {
            for (axis, v) in light.position.iter().enumerate() {
                check(&format!("lights[{i}].position[{axis}]"), *v, -p, p)?;
            }
            for (ch, v) in light.color.iter().enumerate() {
                check(&format!("lights[{i}].color[{ch}]"), *v, c0, c1)?;
            }
            check(&format!("lights[{i}].ambient"), light.ambient, k0, k1)?;
            check(&format!("lights[{i}].diffuse"), light.diffuse, k0, k1)?;
            check(&format!("lights[{i}].specular"), light.specular, k0, k1)?;
        }
        Ok(())
    }
}

impl Camera {
    /// The camera's ranges (a view may bring its own camera, so it is checked on its own).
    pub fn validate(&self) -> Result<(), ParamsError> {
        let checks = [
            (range("camera.distance", 0.01, 500.0), self.distance),
            (range("camera.yaw", -3600.0, 3600.0), self.yaw),
            (range("camera.pitch", -89.0, 89.0), self.pitch),
            (range("camera.fov_y", 1.0, 170.0), self.fov_y),
            (range("camera.near", 1e-3, 10.0), self.near),
            (range("camera.far", 1.0, 10_000.0), self.far),
        ];
        for (range, value) in &checks {
            check(range.field, *value, range.min, range.max)?;
        }
        let p = POSITION_LIMIT;
        for (field, c) in ["camera.target[0]", "camera.target[1]", "camera.target[2]"].into_iter().zip(self.target) {
            check(field, c, -p, p)?;
        }
        if self.near >= self.far {
            return Err(ParamsError::Inconsistent(format!(
                "camera.near ({}) must be less than camera.far ({})",
                self.near, self.far
            )));
        }
        Ok(())
    }
}

fn check(field: &str, value: f64, min: f64, max: f64) -> Result<(), ParamsError> {
    if !value.is_finite() {
        return Err(ParamsError::NotFinite { field: field.to_owned(), value });
    }
    if value < min || value > max {
        return Err(ParamsError::OutOfRange { field: field.to_owned(), value, min, max });
    }
    Ok(())
}
