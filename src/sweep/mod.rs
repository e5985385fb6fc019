//! Sweeps: one numeric params field swept from one value to another as an animated PNG or a
//! GIF (`shadelab render --sweep`, the window's "Export sweep…"). Each frame is rendered
//! through the one render path, so it equals `shadelab render` of that value byte for byte;
//! the first frame's params and the sweep are embedded, so loading the file restores the scene.

mod error;
mod export;
mod frame;
mod names;
mod plot_panel;
mod spec;

pub use error::SweepError;
pub use export::{Format, SWEEP_KEYWORD, export};
pub use frame::{draw_label, frame_size, render_scene};
pub use names::{field_name, label, value_text};
pub use plot_panel::plot_width;
pub use spec::{DEFAULT_FPS, DEFAULT_FRAMES, Ease, FPS_RANGE, GIF_MAX_FPS, MAX_FRAMES, Sweep, is_integer_field};
