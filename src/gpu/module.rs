//! The scene's shader module from composed text: validated by naga first (every error placed
//! in its file), then created in an error scope, with what the module offers (the probe, the
//! analytic sphere, its override constants). Both a new renderer and a live reload use it.

use std::collections::HashSet;
use std::sync::Arc;

use super::error::RenderError;
use super::shader_source::{Composed, declared_overrides, has_entry_point};

/// The probe shader's attribute, removed where the device lacks the feature.
pub(super) const EARLY_DEPTH_TEST: &str = "@early_depth_test(force)";

/// A compiled scene module and what it offers.
pub(super) struct SceneModule {
    pub(super) module: wgpu::ShaderModule,
    /// The override constants it declares (only these are passed to a pipeline).
    pub(super) overrides: Arc<HashSet<String>>,
    /// The device has early depth tests and the module the probe's entry point.
    pub(super) probe_supported: bool,
    /// The module has the analytic sphere's entry points (and the backend draws them).
    pub(super) sphere_supported: bool,
}

pub(super) fn scene_module(device: &wgpu::Device, composed: &Composed) -> Result<SceneModule, RenderError> {
    // The probe shader needs early depth tests (Vulkan and GLES 3.1 have them, Metal and
    // DX12 not): without them the module is compiled without that attribute, so the
    // scene still renders, and the inspector's GPU column says it is unavailable.
    let probe_supported = device.features().contains(wgpu::Features::SHADER_EARLY_DEPTH_TEST);
    let stripped;
    let composed = if probe_supported {
        composed
    } else {
        // Same length, so the error map still holds.
        stripped = composed.blanked(EARLY_DEPTH_TEST);
        &stripped
    };
    let capabilities =
        if probe_supported { naga::valid::Capabilities::EARLY_DEPTH_TEST } else { naga::valid::Capabilities::empty() };
    // Validate with naga first: wgpu would only report a bad module at first use.
    let parsed = composed.validate(capabilities)?;
    // A user's render.wgsl without the probe: the scene draws, the inspector says why not.
    let probe_supported = probe_supported && has_entry_point(&parsed, "fs_probe");
    // Not on OpenGL: naga's GLSL output assigns the u32 sample mask to `gl_SampleMask`
    // (an int array), which llvmpipe's GL compiler rejects; the sphere mesh draws there.
    let sphere_supported = device.adapter_info().backend != wgpu::Backend::Gl
        && ["vs_sphere", "fs_sphere", "fs_sphere_term"].iter().all(|e| has_entry_point(&parsed, e));
    let overrides = Arc::new(declared_overrides(&parsed));
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("render.wgsl"),
        source: wgpu::ShaderSource::Wgsl(composed.source.as_str().into()),
    });
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(RenderError::ShaderModule(e));
    }
    Ok(SceneModule { module, overrides, probe_supported, sphere_supported })
}
