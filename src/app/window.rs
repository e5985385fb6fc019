//! Opening the real window: eframe's options (the device shadelab asks for) and the start.

use std::path::PathBuf;

use super::{ShadelabApp, WINDOW_SIZE};
use crate::presets;
use crate::scene::Params;

/// eframe's device, asked for what the headless one gets: the adapter's limits and GPU
/// timestamps where it has them (eframe's default is wgpu's default limits, no features).
fn wgpu_options() -> egui_wgpu::WgpuConfiguration {
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.device_descriptor = std::sync::Arc::new(crate::gpu::device_descriptor);
    // Partial redraws (vendor/egui-wgpu): only the part of a frame that changed is drawn.
    egui_wgpu::WgpuConfiguration {
        wgpu_setup: egui_wgpu::WgpuSetup::CreateNew(setup),
        partial_redraw: std::env::var_os("SHADELAB_FULL_REDRAW").is_none(),
        ..Default::default()
    }
}

/// How a window opens besides its scene: a shader folder to watch (`--shader-dir`), the
/// projector window (`--projector`).
#[derive(Debug, Clone, Default)]
pub struct WindowOptions {
    pub shader_dir: Option<PathBuf>,
    pub projector: bool,
}

impl WindowOptions {
    pub(super) fn apply(self, app: &mut ShadelabApp) {
        if let Some(dir) = self.shader_dir {
            app.set_shader_dir(dir);
        }
        if self.projector {
            app.set_projector(true);
        }
    }
}

/// Opens the window with the given params (and the preset they came from), or with the last
/// session's settings (the default scene the first time); a figure PNG's comparison opens all
/// its views.
pub fn run_window(
    start: Option<(Params, Option<String>)>,
    figure: Option<crate::figure::Comparison>,
    options: WindowOptions,
) -> anyhow::Result<()> {
    check_display("`shadelab render …`")?;
    run_window_with(move |app| {
        options.apply(app);
        if let Some((params, preset)) = start {
            app.params = params;
            app.single_view();
            app.preset = preset;
            // A compare preset opens its views and layout.
            if let Some(name) = app.preset.clone().filter(|n| presets::compare_names().any(|c| c == n)) {
                app.apply_preset(&name);
            }
        }
        if let Some(c) = &figure {
            app.restore_comparison(c);
        }
    })
}

/// Opens the window, `setup` applied to the app eframe creates (after the saved settings).
pub fn run_window_with(setup: impl FnOnce(&mut ShadelabApp) + 'static) -> anyhow::Result<()> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size(WINDOW_SIZE)
            .with_min_inner_size([640.0, 400.0])
            .with_title("shadelab — Advanced Lighting playground")
            .with_drag_and_drop(true),
        wgpu_options: wgpu_options(),
        ..Default::default()
    };

    let build = move |cc: &eframe::CreationContext<'_>| {
        let mut app = ShadelabApp::new(cc);
        // Only on a surface that stores the clear colour's codes as they are (see `panel_frame`).
        app.window.panels_by_clear = cc.wgpu_render_state.as_ref().is_some_and(|rs| !rs.target_format.is_srgb());
        setup(&mut app);
        app
    };
    eframe::run_native("shadelab", options, Box::new(|cc| Ok(Box::new(build(cc)))))
        .map_err(|e| anyhow::anyhow!("could not open the window: {e}. {NO_WINDOW_HINT}"))
}

/// With neither an X11 nor a Wayland display (ssh, CI, a console) winit cannot open a window,
/// and its error would read like a driver problem: say what is missing and what works
/// without (`alternative`, a command).
pub fn check_display(alternative: &str) -> anyhow::Result<()> {
    let set = |name: &str| std::env::var_os(name).is_some_and(|v| !v.is_empty());
    if cfg!(all(unix, not(target_vendor = "apple"))) && !set("DISPLAY") && !set("WAYLAND_DISPLAY") {
        anyhow::bail!(
            "no display (DISPLAY and WAYLAND_DISPLAY are unset): the window needs one; {alternative} works without"
        );
    }
    Ok(())
}

/// What to do when the window cannot open: where Mesa is the driver it has a software one.
#[cfg(all(unix, not(target_vendor = "apple")))]
const NO_WINDOW_HINT: &str =
    "Without a GPU driver install the software rasteriser: `sudo apt-get install mesa-vulkan-drivers`";
#[cfg(target_vendor = "apple")]
const NO_WINDOW_HINT: &str = "shadelab draws with Metal: check that this Mac's GPU supports it";
#[cfg(not(unix))]
const NO_WINDOW_HINT: &str = "shadelab draws with DirectX 12 or Vulkan: install or update the GPU driver";
