//! The playground window (eframe/egui). Placeholder until the app issue lands.

/// Opens the window with the default scene.
pub fn run_window() -> anyhow::Result<()> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([1280.0, 800.0]).with_title("shadelab"),
        ..Default::default()
    };
    eframe::run_native("shadelab", options, Box::new(|_cc| Ok(Box::new(Placeholder))))
        .map_err(|e| anyhow::anyhow!("could not open the window: {e}"))
}

struct Placeholder;

impl eframe::App for Placeholder {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        ui.label("shadelab");
    }
}
