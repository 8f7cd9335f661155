//! The baseline of the window measurements (`benches/window.sh fill`): an eframe window of the
//! same size, renderer and options as geardyn's, drawing one label, timed by the same
//! instrumentation. Run with `GEARDYN_PERF=1`.

use geardyn_gui::perf::Perf;

struct Empty {
    perf: Perf,
}

impl eframe::App for Empty {
    fn logic(&mut self, _ctx: &egui::Context, _frame: &mut eframe::Frame) {
        if let Some(line) = self.perf.periodic_report() {
            eprintln!("{line}");
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.perf.frame_start(frame.info().cpu_usage);
        egui::CentralPanel::default().show(ui, |ui| ui.label("an empty window"));
        self.perf.frame_end(0, None);
        ui.ctx().request_repaint();
    }
}

fn main() -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([1280.0, 820.0]),
        renderer: eframe::Renderer::Glow,
        dithering: false,
        ..Default::default()
    };
    eframe::run_native(
        "geardyn-empty-window",
        options,
        Box::new(|_| {
            Ok(Box::new(Empty {
                perf: Perf::from_env(),
            }))
        }),
    )
}
