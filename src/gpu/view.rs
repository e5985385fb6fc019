//! What one render draws (a [`View`]) and the GPU state that belongs to one view (a
//! [`ViewSlot`]): its own uniform buffer and bind group, so several views can be encoded
//! into one encoder and submitted once, and nothing is created per frame.

use super::{RenderTarget, Tile};
use crate::scene::{Camera, Params};

/// One view of a scene: these params, seen from this camera, into this target.
#[derive(Clone)]
pub struct View<'a> {
    pub params: &'a Params,
    /// The camera used instead of `params.camera` (compared views share one).
    pub camera: &'a Camera,
    pub target: &'a RenderTarget,
    /// Which part of the full image the target holds.
    pub tile: Tile,
    /// Pixels of the target to copy back after the pass (the pixel inspector).
    pub probes: &'a [[u32; 2]],
    /// Pixels of the target whose fragment the probe variant of the shader records (the
    /// inspector's GPU column): drawn in the same pass, read back as [`super::GpuProbe`]s.
    pub inspect: &'a [[u32; 2]],
    /// False colour: one term as a scalar into a float target ([`super::FLOAT_FORMAT`]).
    pub term: super::TermOutput,
    /// Timestamps around the pass (the window's and the benchmark's timers).
    pub timestamps: Option<wgpu::RenderPassTimestampWrites<'a>>,
}

impl<'a> View<'a> {
    /// `params` with their own camera, as the whole image in `target`.
    pub fn new(params: &'a Params, target: &'a RenderTarget) -> Self {
        Self {
            params,
            camera: &params.camera,
            target,
            tile: Tile::whole(target.width, target.height),
            probes: &[],
            inspect: &[],
            term: super::TermOutput::Off,
            timestamps: None,
        }
    }
}

/// What encoding a view produced.
pub struct Encoded {
    /// The specialised pipeline drew it (not the general one standing in while it compiles).
    pub specialised: bool,
    /// The probes' copies, to be started after the submit.
    pub probes: Option<super::ProbeReadback>,
    /// The inspected pixels' probes, to be started after the submit.
    pub inspected: Option<super::InspectReadback>,
}

/// Which texture and sampler a bind group holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct BindKey {
    pub(super) texture: u64,
    pub(super) specular_map: u64,
    pub(super) sampler: usize,
}

/// One view's uniforms and bind group. Each view encoded before a submit needs its own slot:
/// uniforms are written through the queue, so two views sharing one buffer would both see
/// the last write.
pub struct ViewSlot {
    pub(super) uniforms: wgpu::Buffer,
    pub(super) bind_group: Option<(BindKey, wgpu::BindGroup)>,
    /// The probe storage, made on the first inspected frame.
    pub(super) probe: Option<super::probe_draw::ProbeBuffers>,
    /// The pipelines its last encode wanted (the scene's, the probe's): a live reload compiles
    /// these before it shows the new shaders.
    pub(super) keys: Vec<super::pipeline_key::PipelineKey>,
}

impl ViewSlot {
    pub(super) fn new(device: &wgpu::Device) -> Self {
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadelab view globals"),
            size: std::mem::size_of::<super::Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self { uniforms, bind_group: None, probe: None, keys: Vec::new() }
    }

    /// The bind group for `key`, made only when the texture or sampler changed (and whether
    /// it was made now).
    pub(super) fn bind_group(
        &mut self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        key: BindKey,
        // The material texture and the specular map.
        textures: [&wgpu::TextureView; 2],
        sampler: &wgpu::Sampler,
    ) -> (wgpu::BindGroup, bool) {
        if let Some((k, group)) = &self.bind_group
            && *k == key
        {
            return (group.clone(), false);
        }
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadelab view globals"),
            layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.uniforms.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(textures[0]) },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::Sampler(sampler) },
                wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::TextureView(textures[1]) },
            ],
        });
        self.bind_group = Some((key, group.clone()));
        (group, true)
    }
}
