//! The renderer's errors: no adapter or device, shaders the GPU rejects, readbacks that fail,
//! sizes a target cannot have; and, wrapped, the lower layers' errors a render can meet.

use super::shader_source::ShaderError;
use crate::compare::CompareError;
use crate::model::ModelError;
use crate::reference::ReferenceError;
use crate::scene::{ParamsError, SizeError};
use crate::texture::TextureError;

/// What to install where no adapter is found: the software rasteriser where Mesa provides
/// one, the platform's GPU driver elsewhere.
#[cfg(all(unix, not(target_vendor = "apple")))]
const NO_ADAPTER_HINT: &str = "Install a driver, or the software rasteriser: \
                               `sudo apt-get install mesa-vulkan-drivers` (Debian/Ubuntu)";
#[cfg(target_vendor = "apple")]
const NO_ADAPTER_HINT: &str = "Metal should always be there on macOS 10.13 or later: update macOS";
#[cfg(windows)]
const NO_ADAPTER_HINT: &str = "Install or update the GPU's driver (DirectX 12 or Vulkan)";
#[cfg(not(any(unix, windows)))]
const NO_ADAPTER_HINT: &str = "Install a GPU driver with Vulkan or OpenGL";

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no GPU adapter found (tried {tried}{restricted}). {NO_ADAPTER_HINT}",
        restricted = if *.restricted { "; WGPU_BACKEND restricted the search to these" } else { "" }
    )]
    NoAdapter { tried: String, restricted: bool },
    #[error("could not open the GPU device")]
    Device(#[source] wgpu::RequestDeviceError),
    #[error(transparent)]
    Size(#[from] SizeError),
    #[error("shader error: {0}")]
    Shader(String),
    #[error("the GPU rejected the shader module")]
    ShaderModule(#[source] wgpu::Error),
    /// A shader error placed in its file: `FILE:LINE:COL: message`.
    #[error(transparent)]
    ShaderAt(#[from] ShaderError),
    #[error("waiting for the GPU failed")]
    Poll(#[from] wgpu::PollError),
    #[error("GPU readback failed")]
    Map(#[from] wgpu::BufferAsyncError),
    #[error("GPU readback failed")]
    MappedRange(#[from] wgpu::MapRangeError),
    #[error("GPU readback failed: wgpu dropped the mapping before it finished")]
    ReadbackLost,
    #[error("GPU readback failed: {got} bytes came back where {expected} were expected")]
    ReadbackSize { expected: usize, got: usize },
    #[error("probe ({x}, {y}) is outside the {width}×{height} target")]
    Probe { x: u32, y: u32, width: u32, height: u32 },
    #[error("the pixel inspector's GPU column needs early depth tests, which this GPU does not offer")]
    ProbeUnsupported,
    #[error(transparent)]
    Texture(#[from] TextureError),
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Compare(#[from] CompareError),
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error(transparent)]
    Reference(#[from] ReferenceError),
}

#[cfg(test)]
mod tests {
    use super::RenderError;
    use crate::error::chain;

    #[test]
    fn chain_names_every_source_once() {
        let e = RenderError::Poll(wgpu::PollError::Timeout);
        assert_eq!(chain(&e), format!("waiting for the GPU failed: {}", wgpu::PollError::Timeout));
        let plain = RenderError::ReadbackLost;
        assert_eq!(chain(&plain), plain.to_string());
    }
}
