//! Opening a GPU without a window, and saying which one it is.

use super::error::RenderError;

/// The backends shadelab is built with on this platform (Cargo.toml's per-target wgpu
/// features): a search names only these in its no-adapter message.
const PLATFORM_BACKENDS: wgpu::Backends = if cfg!(target_vendor = "apple") {
    wgpu::Backends::METAL
} else if cfg!(windows) {
    wgpu::Backends::VULKAN.union(wgpu::Backends::DX12)
} else {
    wgpu::Backends::VULKAN.union(wgpu::Backends::GL)
};

/// A device and queue with what we know about the adapter.
pub struct GpuContext {
    /// Kept so another user of the same device (egui-wgpu's `WgpuSetupExisting`) can be made.
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
}

impl GpuContext {
    /// Opens a GPU with no window, among the backends built for this platform:
    /// Vulkan (lavapipe on machines without a GPU), else OpenGL; Metal on macOS; Vulkan, else
    /// DirectX 12 on Windows. `WGPU_BACKEND` restricts the search, as in wgpu's examples.
    pub fn headless() -> Result<Self, RenderError> {
        let descriptor = |backends| {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
            desc.backends = backends;
            // Debian's validation layer misreports every shader; keep wgpu's own validation.
            desc.flags = wgpu::InstanceFlags::VALIDATION_INDIRECT_CALL;
            desc.with_env()
        };
        let allowed = descriptor(PLATFORM_BACKENDS).backends;
        let tried = backend_names(allowed);
        let restricted = std::env::var_os("WGPU_BACKEND").is_some();
        // One backend per instance, Vulkan first: an instance that also has GL initialises EGL
        // even when Vulkan is used (~15-20 ms of every start), and every later enumeration of
        // its adapters (egui-wgpu does one per renderer) makes an EGL context current, which
        // races between threads in Mesa ("BadAccess").
        let order = [wgpu::Backends::VULKAN, wgpu::Backends::GL, allowed - wgpu::Backends::VULKAN - wgpu::Backends::GL];
        for backends in order.into_iter().map(|b| b & allowed).filter(|b| !b.is_empty()) {
            let mut desc = descriptor(backends);
            desc.backends = backends;
            if let Some(ctx) = pollster::block_on(Self::open(wgpu::Instance::new(desc)))? {
                return Ok(ctx);
            }
        }
        Err(RenderError::NoAdapter { tried, restricted })
    }

    /// The instance's best adapter and its device; `None` when it has no adapter.
    async fn open(instance: wgpu::Instance) -> Result<Option<Self>, RenderError> {
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        };
        let Ok(adapter) = instance.request_adapter(&options).await else { return Ok(None) };
        let info = adapter.get_info();
        let (device, queue) =
            adapter.request_device(&device_descriptor(&adapter)).await.map_err(RenderError::Device)?;
        Ok(Some(Self { instance, adapter, device, queue, info }))
    }

    /// "llvmpipe (LLVM 15.0.6, 256 bits), Vulkan, software rasteriser".
    pub fn describe(&self) -> String {
        describe_adapter(&self.info)
    }
}

/// What shadelab asks of every device, headless or the window's (eframe's `wgpu_options`):
/// the adapter's own limits (a 16384² export, not wgpu's 8192 default), GPU timestamps
/// where the adapter has them (the benchmark and the window's render time) and early depth
/// tests (the pixel inspector's probe shader).
pub fn device_descriptor(adapter: &wgpu::Adapter) -> wgpu::DeviceDescriptor<'static> {
    wgpu::DeviceDescriptor {
        label: Some("shadelab"),
        // Early depth tests: the probe shader (storage writes) must run for the visible
        // fragment only.
        required_features: adapter.features()
            & (wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::SHADER_EARLY_DEPTH_TEST),
        required_limits: adapter.limits(),
        ..Default::default()
    }
}

/// "Vulkan and OpenGL": the backends a search covers, for the no-adapter message.
pub fn backend_names(backends: wgpu::Backends) -> String {
    let names: Vec<&str> = [
        (wgpu::Backends::VULKAN, "Vulkan"),
        (wgpu::Backends::GL, "OpenGL"),
        (wgpu::Backends::METAL, "Metal"),
        (wgpu::Backends::DX12, "DirectX 12"),
        (wgpu::Backends::BROWSER_WEBGPU, "WebGPU"),
    ]
    .into_iter()
    .filter(|(b, _)| backends.contains(*b))
    .map(|(_, n)| n)
    .collect();
    match names.as_slice() {
        [] => "no backend".into(),
        [one] => (*one).into(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// A one-line description of an adapter that says plainly when it is a software rasteriser.
pub fn describe_adapter(info: &wgpu::AdapterInfo) -> String {
    let kind = match info.device_type {
        wgpu::DeviceType::Cpu => "software rasteriser",
        wgpu::DeviceType::DiscreteGpu => "discrete GPU",
        wgpu::DeviceType::IntegratedGpu => "integrated GPU",
        wgpu::DeviceType::VirtualGpu => "virtual GPU",
        wgpu::DeviceType::Other => "GPU",
    };
    let software = info.name.contains("llvmpipe") || info.name.contains("SwiftShader");
    let kind = if software { "software rasteriser" } else { kind };
    format!("{}, {:?}, {kind}", info.name, info.backend)
}
