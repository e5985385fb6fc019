//! The pipelines that composite the views' targets into egui's pass, each texel on one
//! physical pixel (`composite.wgsl`), the difference heat map of views A and B
//! (`difference.wgsl`) and false colour (`falsecolour.wgsl`), on shared bind group layouts.

use bytemuck::{Pod, Zeroable};

use super::types::{CompositeUniform, uniform_buffer};
use crate::figure::HeatMap;
use crate::gpu::ShaderSet;
use crate::scene::{Encode, Output, TargetFormat};

/// The pipeline constant composite.wgsl declares for the surface's encoding.
const SURFACE_CONSTANT: &str = "override SURFACE_SRGB";

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(super) struct DifferenceUniform {
    pub(super) a: [f32; 4],
    pub(super) b: [f32; 4],
    pub(super) scale: [f32; 4],
}

/// The composite and difference pipelines and the difference's own state.
pub(super) struct Pipelines {
    pub(super) layout: wgpu::BindGroupLayout,
    pub(super) composite: wgpu::RenderPipeline,
    pub(super) difference_layout: wgpu::BindGroupLayout,
    pub(super) difference: wgpu::RenderPipeline,
    pub(super) difference_uniform: wgpu::Buffer,
    pub(super) composite_uniform: wgpu::Buffer,
    pub(super) heat: wgpu::TextureView,
    /// The map `heat` holds.
    heat_map: HeatMap,
    pub(super) false_colour_layout: wgpu::BindGroupLayout,
    pub(super) false_colour: wgpu::RenderPipeline,
    /// Made when view A's or B's target changes (reset by `set_target`), not per frame.
    pub(super) difference_group: Option<wgpu::BindGroup>,
}

fn pipeline(
    device: &wgpu::Device,
    (module, has_surface_constant): (&wgpu::ShaderModule, bool),
    layout: &wgpu::BindGroupLayout,
    entry: &str,
    format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    // A user's composite.wgsl from before the constant has no override to set (wgpu refuses
    // an unknown one): it keeps its uniform branch.
    let srgb = [("SURFACE_SRGB", f64::from(u8::from(format.is_srgb())))];
    let constants: &[(&str, f64)] = if has_surface_constant { &srgb } else { &[] };
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("shadelab composite"),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("shadelab composite"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_composite"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            targets: &[Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A heat map's colours as a 256-texel table, texel i = `map.color(i / 255)` (the one copy).
fn heat_image(map: HeatMap) -> image::RgbaImage {
    image::RgbaImage::from_fn(256, 1, |i, _| map.color(f64::from(i) / 255.0))
}

/// What a loading thread needs to build a user's composite: the device, the layouts the
/// pipelines share (the views' bind groups stay valid) and the surface's format.
pub struct CompositeBuilder {
    device: wgpu::Device,
    layouts: [wgpu::BindGroupLayout; 3],
    format: wgpu::TextureFormat,
}

/// The composite, difference and false-colour pipelines of one composite source.
pub struct CompositePipelines {
    composite: wgpu::RenderPipeline,
    difference: wgpu::RenderPipeline,
    false_colour: wgpu::RenderPipeline,
}

impl CompositeBuilder {
    /// A user's composite (`ShaderSet::composite_source`, as `Pipelines::new` composes the
    /// built-in one): its three pipelines in an error scope. The message is wgpu's.
    pub fn build(&self, source: &str) -> Result<CompositePipelines, String> {
        let device = &self.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("composite.wgsl"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let module = (&module, source.contains(SURFACE_CONSTANT));
        let [layout, difference, false_colour] = &self.layouts;
        let built = CompositePipelines {
            composite: pipeline(device, module, layout, "fs_composite", self.format),
            difference: pipeline(device, module, difference, "fs_difference", self.format),
            false_colour: pipeline(device, module, false_colour, "fs_false_colour", self.format),
        };
        match pollster::block_on(scope.pop()) {
            Some(e) => Err(crate::error::chain(&e)),
            None => Ok(built),
        }
    }
}

impl Pipelines {
    pub(super) fn builder(&self, device: &wgpu::Device, format: wgpu::TextureFormat) -> CompositeBuilder {
        let layouts = [self.layout.clone(), self.difference_layout.clone(), self.false_colour_layout.clone()];
        CompositeBuilder { device: device.clone(), layouts, format }
    }

    /// Draws with `built` from now on.
    pub(super) fn install(&mut self, built: CompositePipelines) {
        let CompositePipelines { composite, difference, false_colour } = built;
        (self.composite, self.difference, self.false_colour) = (composite, difference, false_colour);
    }

    pub(super) fn new(device: &wgpu::Device, queue: &wgpu::Queue, format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("composite.wgsl"),
            source: wgpu::ShaderSource::Wgsl(ShaderSet::builtin().composite_source().source.into()),
        });
        let uniform = |b| crate::gpu::uniform_layout_entry(b, wgpu::ShaderStages::FRAGMENT);
        let texture = |b| crate::gpu::texture_layout_entry(b, false);
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadelab composite"),
            entries: &[uniform(0), texture(1)],
        });
        let difference_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadelab difference"),
            entries: &[uniform(0), texture(1), texture(2), uniform(3), texture(4)],
        });
        let false_colour_layout = super::falsecolour::layout(device);
        let module = (&module, true);
        Self {
            false_colour: pipeline(device, module, &false_colour_layout, "fs_false_colour", format),
            false_colour_layout,
            composite: pipeline(device, module, &layout, "fs_composite", format),
            difference: pipeline(device, module, &difference_layout, "fs_difference", format),
            layout,
            difference_layout,
            difference_uniform: uniform_buffer(device, std::mem::size_of::<DifferenceUniform>()),
            composite_uniform: uniform_buffer(device, std::mem::size_of::<CompositeUniform>()),
            heat: crate::gpu::rgba8_texture_view(
                device,
                queue,
                "shadelab heat colours",
                &heat_image(HeatMap::default()),
            ),
            heat_map: HeatMap::default(),
            difference_group: None,
        }
    }
}

impl Pipelines {
    /// Rewrites the heat table in place when `map` is not the one it holds (the bind groups
    /// that sample it stay valid).
    pub(super) fn set_heat_map(&mut self, queue: &wgpu::Queue, map: HeatMap) {
        if map == self.heat_map {
            return;
        }
        let image = heat_image(map);
        let size = wgpu::Extent3d { width: image.width(), height: 1, depth_or_array_layers: 1 };
        let layout =
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * image.width()), rows_per_image: None };
        queue.write_texture(self.heat.texture().as_image_copy(), image.as_raw(), layout, size);
        self.heat_map = map;
    }

    /// The difference pipeline's bind group for images `a` and `b` (two views, or a view and
    /// its f64 reference), with the shared uniforms and the heat table.
    pub(super) fn difference_bind_group(
        &self,
        device: &wgpu::Device,
        a: &wgpu::TextureView,
        b: &wgpu::TextureView,
        label: &str,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: &self.difference_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.composite_uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(a) },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(b) },
                wgpu::BindGroupEntry { binding: 3, resource: self.difference_uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 4, resource: wgpu::BindingResource::TextureView(&self.heat) },
            ],
        })
    }
}

/// How a target was written, for `code_to_linear` in the shader.
pub(super) fn output_vec(o: &Output) -> [f32; 4] {
    let encode = match o.encode {
        Encode::None => 0.0,
        Encode::Pow => 1.0,
        Encode::Srgb => 2.0,
    };
    [if o.target == TargetFormat::Srgb { 1.0 } else { 0.0 }, encode, o.gamma as f32, 0.0]
}
