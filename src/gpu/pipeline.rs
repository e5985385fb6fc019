//! Render pipelines: the layouts every pipeline shares, building a pipeline from its key
//! (`pipeline_key.rs`), and the bind group layout entries.

use super::pipeline_key::PipelineKey;
use super::specialise::TermOutput;
use super::sphere;
use super::targets::DEPTH_FORMAT;
use crate::mesh::Vertex;

/// The main pipeline layout (group 0) and the probe's (groups 0 and 1).
#[derive(Clone)]
pub(super) struct Layouts {
    pub(super) main: wgpu::PipelineLayout,
    pub(super) probe: wgpu::PipelineLayout,
    /// The override constants the module declares: only these are passed (a user's edited
    /// shader may drop one, and wgpu refuses a constant the module lacks).
    pub(super) overrides: std::sync::Arc<std::collections::HashSet<String>>,
}

pub(super) fn create_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layouts: &Layouts,
    key: &PipelineKey,
) -> wgpu::RenderPipeline {
    let mut constants = key.constants();
    constants.retain(|(name, _)| layouts.overrides.contains(*name));
    let layout = if key.probe { &layouts.probe } else { &layouts.main };
    let term = key.term != TermOutput::Off;
    let entry_point = match (key.probe, term, key.flat) {
        _ if key.analytic => sphere::fragment_entry(term, key.probe),
        (true, _, _) => "fs_probe",
        (false, true, _) => "fs_term",
        (false, false, true) => "fs_flat",
        (false, false, false) => "fs_main",
    };
    // The probe and false colour read the per-vertex split too: their own vertex output.
    let vertex_entry = match () {
        _ if key.analytic => sphere::VERTEX_ENTRY,
        _ if key.probe || term => "vs_probe",
        _ => "vs_main",
    };
    let mesh_buffer = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2],
    };
    let options = wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(if key.probe { "shadelab probe" } else { "shadelab scene" }),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vertex_entry),
            compilation_options: options.clone(),
            buffers: &[Some(if key.analytic { sphere::INSTANCE_LAYOUT } else { mesh_buffer })],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            // The floor is seen from below when the camera orbits under it.
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            // The probe draw runs over the main draw's depths: only the visible fragment passes.
            depth_write_enabled: Some(!key.probe),
            depth_compare: Some(if key.probe { wgpu::CompareFunction::Equal } else { wgpu::CompareFunction::Less }),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        // The probe keeps sample 0 only: one fragment, the one that owns sample 0, writes.
        multisample: wgpu::MultisampleState {
            count: key.samples,
            mask: if key.probe { 1 } else { !0 },
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(entry_point),
            compilation_options: options,
            targets: &[Some(wgpu::ColorTargetState {
                format: key.format,
                blend: None,
                write_mask: if key.probe { wgpu::ColorWrites::empty() } else { wgpu::ColorWrites::ALL },
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A uniform buffer at `binding`.
pub fn uniform_layout_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A 2D float texture read by the fragment stage at `binding`.
pub fn texture_layout_entry(binding: u32, filterable: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}
