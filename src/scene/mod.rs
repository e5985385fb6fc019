//! Everything the lecture varies, as one serialisable [`Params`] value.
//!
//! Each knob is independent on purpose: the lecture's mistakes (gamma applied twice, an sRGB
//! texture never decoded, Phong's cut-off) must be possible to make and to see.

mod error;
mod ints;
mod object;
mod params;
mod patch;
mod quality;
mod ranges;
mod validate;
mod warnings;

pub use error::{MAX_PIXELS, PARAMS_KEYWORD, ParamsError, SizeError, check_size};
pub use object::Object;
pub use params::*;
pub use patch::{Patch, field_text, patch};
pub use quality::SphereDraw;
pub use ranges::{
    BANDS_RANGE, COLOR_RANGE, GAMMA_RANGE, POSITION_LIMIT, RIM_POWER_RANGE, SEGMENTS_RANGE, SHININESS_RANGE,
    STRENGTH_RANGE, SUBDIVISIONS_RANGE,
};

#[cfg(test)]
mod specular_map_tests;
