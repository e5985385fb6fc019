//! Live shader edits into the running renderer: a [`ShaderBuilder`] (taken on the UI thread,
//! used on a loading thread) compiles the new module and the pipelines the views drew with, in
//! error scopes; [`Renderer::install_shaders`] swaps them in and keeps everything else (layouts,
//! samplers, buffers, textures, meshes, the views' slots). The general twins of those pipelines
//! (drawn while a changed scene's specialised one compiles) follow, from the same thread.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use super::cache::Compiler;
use super::error::RenderError;
use super::module::{SceneModule, scene_module};
use super::pipeline::Layouts;
use super::pipeline_key::PipelineKey;
use super::renderer::Renderer;
use super::renderer_caches::checked_pipeline;
use super::shader_source::{Composed, ShaderError, ShaderSet};
use super::specialise::Features;
use super::sphere;
use super::view::ViewSlot;
use crate::scene::Params;

/// Each module compiled gets its own id: pipelines that arrive for an older one are dropped.
static NEXT_MODULE: AtomicU64 = AtomicU64::new(1);

type Compiled = Vec<(PipelineKey, wgpu::RenderPipeline)>;

/// What a loading thread needs of the renderer: the device, the layouts every pipeline is
/// built on, and the pipelines to compile before the new shaders are shown.
pub struct ShaderBuilder {
    device: wgpu::Device,
    layouts: Layouts,
    wanted: Vec<PipelineKey>,
}

/// A new module and the views' pipelines, ready to install.
pub struct NewShaders {
    id: u64,
    module: SceneModule,
    pipelines: Compiled,
}

/// The general twins of a new module's first pipelines, compiled after it is shown.
pub struct LaterPipelines {
    id: u64,
    device: wgpu::Device,
    module: wgpu::ShaderModule,
    layouts: Layouts,
    composed: Composed,
    keys: Vec<PipelineKey>,
}

/// Pipelines for module `id`, to add once they are compiled.
pub struct MorePipelines {
    id: u64,
    pipelines: Compiled,
}

impl Renderer {
    /// A builder for the pipelines `slots` drew with last (the views on screen); with none, the
    /// default scene's.
    pub fn shader_builder<'a>(&self, slots: impl IntoIterator<Item = &'a ViewSlot>) -> ShaderBuilder {
        let mut wanted: Vec<PipelineKey> = Vec::new();
        for key in slots.into_iter().flat_map(|s| s.keys.iter()) {
            if !wanted.contains(key) {
                wanted.push(*key);
            }
        }
        if wanted.is_empty() {
            let params = Params::default();
            let format = super::targets::color_format(params.output.target);
            let key = self.pipeline_key(&params, Features::of(&params), format, params.quality.msaa, false);
            wanted.push(PipelineKey { analytic: sphere::wanted(&params), ..key });
        }
        ShaderBuilder { device: self.device.clone(), layouts: self.layouts.clone(), wanted }
    }

    /// Draws with `new` from now on: its pipelines replace the cached ones, and the compile
    /// worker of the old module is let go (its results would be for the old module).
    pub fn install_shaders(&mut self, new: NewShaders) {
        let NewShaders { id, module, pipelines } = new;
        self.module = module.module;
        self.layouts.overrides = module.overrides;
        (self.probe_supported, self.sphere_supported) = (module.probe_supported, module.sphere_supported);
        self.caches.pipelines.clear();
        for (key, pipeline) in pipelines {
            self.caches.pipelines.insert(key, pipeline, 0);
        }
        self.compiler = Compiler::new();
        self.module_id = id;
    }

    /// Adds pipelines compiled later for the module drawn now (none if it was replaced since).
    pub fn add_pipelines(&mut self, more: MorePipelines) {
        if more.id != self.module_id {
            return;
        }
        for (key, pipeline) in more.pipelines {
            if !self.caches.pipelines.contains(&key) {
                self.caches.pipelines.insert(key, pipeline, 0);
            }
        }
    }
}

impl ShaderBuilder {
    /// The scene's module from `set` (naga, then wgpu) and the wanted pipelines, each in an error
    /// scope: a module naga accepts may still not fit the layouts (a changed binding), and that
    /// is reported here, placed at `fs_main`, not at the first frame.
    pub fn compile(&self, set: &ShaderSet) -> Result<(NewShaders, LaterPipelines), RenderError> {
        let composed = set.render_source();
        let module = scene_module(&self.device, &composed)?;
        let layouts = Layouts { overrides: module.overrides.clone(), ..self.layouts.clone() };
        // A user's shader without the probe or the analytic sphere draws without them.
        let usable =
            |k: &&PipelineKey| (module.probe_supported || !k.probe) && (module.sphere_supported || !k.analytic);
        let wanted: Vec<PipelineKey> = self.wanted.iter().filter(usable).copied().collect();
        let mut pipelines = Vec::with_capacity(wanted.len());
        for key in &wanted {
            let pipeline = checked_pipeline(&self.device, &module.module, &layouts, key)
                .map_err(|e| composed.error_at_entry("fs_main", e))?;
            pipelines.push((*key, pipeline));
        }
        let mut keys: Vec<PipelineKey> = Vec::new();
        for key in wanted.iter().map(|k| PipelineKey { features: Features::general(), ..*k }) {
            if !wanted.contains(&key) && !keys.contains(&key) {
                keys.push(key);
            }
        }
        let id = NEXT_MODULE.fetch_add(1, Ordering::Relaxed);
        let later =
            LaterPipelines { id, device: self.device.clone(), module: module.module.clone(), layouts, composed, keys };
        Ok((NewShaders { id, module, pipelines }, later))
    }
}

impl LaterPipelines {
    /// Compiles the general twins, stopping early once `cancel` is set (a newer edit is
    /// compiling). An error is placed at `fs_main`.
    pub fn compile(self, cancel: &AtomicBool) -> Result<MorePipelines, ShaderError> {
        let mut pipelines = Vec::with_capacity(self.keys.len());
        for key in &self.keys {
            if cancel.load(Ordering::Relaxed) {
                break;
            }
            let pipeline = checked_pipeline(&self.device, &self.module, &self.layouts, key)
                .map_err(|e| self.composed.error_at_entry("fs_main", e))?;
            pipelines.push((*key, pipeline));
        }
        Ok(MorePipelines { id: self.id, pipelines })
    }
}
