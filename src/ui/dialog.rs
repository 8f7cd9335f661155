//! File dialogs behind a small trait, so tests use a fake and never open a dialog.
//!
//! The real one is rfd's portal dialog. Without a desktop portal (and without zenity) rfd
//! returns `None` at once, which the app treats as "cancelled or no dialog available".

use std::path::PathBuf;

/// A file-type filter: a name and the extensions (without dots).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileFilter {
    /// Shown to the user, e.g. "CSV table".
    pub name: &'static str,
    /// Extensions, e.g. `["csv"]`.
    pub extensions: &'static [&'static str],
}

impl FileFilter {
    /// CSV tables.
    pub const CSV: Self = Self {
        name: "CSV table",
        extensions: &["csv"],
    };
    /// PNG images.
    pub const PNG: Self = Self {
        name: "PNG image",
        extensions: &["png"],
    };
    /// Scenario (preset) files.
    pub const TOML: Self = Self {
        name: "geardyn scenario",
        extensions: &["toml"],
    };
}

/// Asks the user for a file.
pub trait FileDialog {
    /// Where to save; `None`: cancelled or no dialog available.
    fn save(&self, title: &str, default_name: &str, filter: FileFilter) -> Option<PathBuf>;
    /// Which file to open; `None`: cancelled or no dialog available.
    fn open(&self, title: &str, filter: FileFilter) -> Option<PathBuf>;
}

/// The desktop's dialog (xdg portal through rfd).
#[derive(Debug, Default, Clone, Copy)]
pub struct RfdDialog;

impl FileDialog for RfdDialog {
    fn save(&self, title: &str, default_name: &str, filter: FileFilter) -> Option<PathBuf> {
        rfd::FileDialog::new()
            .set_title(title)
            .add_filter(filter.name, filter.extensions)
            .set_file_name(default_name)
            .save_file()
    }

    fn open(&self, title: &str, filter: FileFilter) -> Option<PathBuf> {
        rfd::FileDialog::new()
            .set_title(title)
            .add_filter(filter.name, filter.extensions)
            .pick_file()
    }
}

/// A dialog that always answers with fixed paths (tests).
#[derive(Debug, Default, Clone)]
pub struct FixedDialog {
    /// Answer of [`FileDialog::save`]; the file name is replaced by the default name when
    /// this is a directory.
    pub save: Option<PathBuf>,
    /// Answer of [`FileDialog::open`].
    pub open: Option<PathBuf>,
}

impl FileDialog for FixedDialog {
    fn save(&self, _title: &str, default_name: &str, _filter: FileFilter) -> Option<PathBuf> {
        self.save.as_ref().map(|p| {
            if p.is_dir() {
                p.join(default_name)
            } else {
                p.clone()
            }
        })
    }

    fn open(&self, _title: &str, _filter: FileFilter) -> Option<PathBuf> {
        self.open.clone()
    }
}
