//! The allowed range of every bounded field of the params (validation, the integer
//! deserialisers and the controls' sliders share them).

pub const SHININESS_RANGE: (f64, f64) = (0.5, 4096.0);
pub const GAMMA_RANGE: (f64, f64) = (1.0, 3.0);
pub const BANDS_RANGE: (u32, u32) = (1, 64);
pub const RIM_POWER_RANGE: (f64, f64) = (0.0, 32.0);
pub const STRENGTH_RANGE: (f64, f64) = (0.0, 16.0);
pub const COLOR_RANGE: (f64, f64) = (0.0, 64.0);
pub const SEGMENTS_RANGE: (u32, u32) = (4, 1024);
pub const SUBDIVISIONS_RANGE: (u32, u32) = (1, 512);
pub const POSITION_LIMIT: f64 = 1000.0;
