//! Files the window writes and reads: each panel's CSV (from the panel itself, see
//! [`crate::ui::panels::Panel::csv`]), PNG captures, scenario files. Every write is whole or
//! nothing and its outcome is shown in the status strip.

use std::path::Path;

use crate::files;
use crate::scenario::Scenario;

use super::super::dialog::FileFilter;
use super::super::panels::PanelId;
use super::App;
use super::screenshot::Capture;

impl App {
    pub(super) fn no_dialog(&mut self) {
        self.note(
            "no file chosen (cancelled, or no file dialog available on this desktop)",
            false,
        );
    }

    fn write(&mut self, path: &Path, bytes: &[u8]) {
        match files::write_atomic(path, bytes) {
            Ok(()) => self.note(format!("wrote {}", path.display()), false),
            Err(e) => self.note(e.to_string(), true),
        }
    }

    /// The CSV files of what `panel` shows: (file-name suffix, bytes).
    #[must_use]
    pub fn panel_csv(&self, panel: PanelId) -> Vec<(String, Vec<u8>)> {
        let snap = self.snapshot();
        self.panels
            .get(panel)
            .map(|p| p.csv(&snap))
            .unwrap_or_default()
    }

    /// Exports what `panel` shows: one file per run, the first where the dialog says.
    pub(super) fn export_csv(&mut self, panel: PanelId) {
        let files = self.panel_csv(panel);
        if files.is_empty() {
            self.note("nothing to export yet", true);
            return;
        }
        let name = format!("{}.csv", panel.stem());
        let Some(path) = self.dialog.save("Export CSV", &name, FileFilter::CSV) else {
            self.no_dialog();
            return;
        };
        for (suffix, bytes) in files {
            let target = if suffix.is_empty() {
                path.clone()
            } else {
                let stem = path
                    .file_stem()
                    .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
                path.with_file_name(format!("{stem}-{suffix}.csv"))
            };
            self.write(&target, &bytes);
        }
    }

    /// A scenario file the user picks, or `None` (cancelled, unreadable: with a message).
    pub(super) fn open_preset_file(&mut self) -> Option<Scenario> {
        let Some(path) = self.dialog.open("Open a preset", FileFilter::TOML) else {
            self.no_dialog();
            return None;
        };
        match Scenario::from_file(&path) {
            Ok(s) => {
                self.note(format!("loaded {}", path.display()), false);
                Some(s)
            }
            Err(e) => {
                self.note(e.to_string(), true);
                None
            }
        }
    }

    /// Saves the scenario as a preset file where the user says.
    pub(super) fn save_preset_file(&mut self) {
        let name = format!(
            "{}.toml",
            self.settings.preset.as_deref().unwrap_or("my-preset")
        );
        if let Some(path) = self.dialog.save("Save preset", &name, FileFilter::TOML) {
            let text = self.scenario.to_toml();
            self.write(&path, text.as_bytes());
        } else {
            self.no_dialog();
        }
    }

    /// Starts a PNG capture of the window or of one panel's cell.
    pub(super) fn ask_capture(&mut self, panel: Option<PanelId>) {
        let name = format!("geardyn-{}.png", panel.map_or("window", PanelId::stem));
        let Some(path) = self.dialog.save("Save screenshot", &name, FileFilter::PNG) else {
            self.no_dialog();
            return;
        };
        let crop = panel.and_then(|p| {
            self.panel_rects
                .iter()
                .find(|(id, _)| *id == p)
                .map(|(_, r)| *r)
        });
        self.capture = Some(Capture::new(path, crop));
    }
}
