//! `shadelab bench`: run time against error for the knobs that trade one for the other, and
//! what specialising the shader buys. Timings are medians of render passes alone (submit to
//! completion, no readback), interleaved across configurations so drift hits all alike.
//!
//! - [`sweep`]: the configurations, their errors and their interleaved timing rounds;
//! - [`pareto`]: the noise margin, the front and the verdict, pure functions of the timings;
//! - [`report`]: the table, the CSV and the plot;
//! - [`timing`]: one configuration's render passes, timed;
//! - [`specialisation`]: what specialising the shader buys;
//! - [`preset`] and [`window`]: one preset back to back, headless or in its own window
//!   (`bench --preset`), measured as a sample program's frame loop; [`soft_present`]: that
//!   window's present by the CPU on a software rasteriser.

mod data;
mod error;
mod pareto;
mod preset;
mod preset_run;
mod report;
mod soft_present;
mod specialisation;
mod sweep;
mod timing;
mod window;

pub use data::*;
pub use error::{BenchError, PresetBenchError};
pub use pareto::{
    MAX_NOISE_MARGIN, MAX_ROUNDS_FACTOR, MIN_NOISE_MARGIN, Round, Timing, Verdict, judge, mark_pareto,
    measure_and_judge, noise_margin, window_timings,
};
pub use preset::{FrameClock, FrameStats, MAX_IN_FLIGHT, Present, PresetBench, WARM_UP};
pub use specialisation::{Specialisation, full_scene, specialisation};
pub use sweep::{Renderers, configs, floor_base, sphere_base, sweep, sweep_configs};
pub use timing::{Clock, time_frames};
pub use window::surface_format;
