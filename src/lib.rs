//! shadelab: an interactive shading playground for the Advanced Lighting lecture.
//!
//! Layers, arrows pointing down only: `app` (egui) → `gpu` (wgpu) → `reference` (f64, no
//! wgpu) → `scene`, `shading`, `mesh`, `texture` (pure Rust); `shaders/*.wgsl` are the GPU
//! twins of `shading`.

pub mod annotate;
pub mod app;
pub mod bench;
pub mod colour_vision;
pub mod compare;
pub mod error;
pub mod exercise;
pub mod export;
pub mod figure;
pub mod files;
pub mod gif_file;
pub mod gpu;
pub mod handout;
pub mod inspect;
pub mod lecture;
pub mod mesh;
pub mod model;
pub mod plot;
pub mod png_file;
pub mod presets;
pub mod reference;
pub mod scene;
pub mod shading;
pub mod stability;
pub mod sweep;
pub mod texture;

pub use export::ExportError;
pub use figure::FigureError;
pub use gpu::RenderError;
pub use reference::ReferenceError;
pub use scene::Params;
pub use scene::{ParamsError, SizeError};
pub use texture::TextureError;
