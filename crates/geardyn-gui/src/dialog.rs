//! File dialogs behind a small trait, so tests use a fake and never open a dialog.
//!
//! The real one is rfd's portal dialog. Without a desktop portal rfd returns at once with no
//! file; [`RfdDialog`] tells that ([`Answer::Unavailable`]) from a user's cancel, and the app
//! then saves into its default folder and says where.

use std::path::PathBuf;
use std::time::{Duration, Instant};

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
    /// SVG figures.
    pub const SVG: Self = Self {
        name: "SVG figure",
        extensions: &["svg"],
    };
    /// PDF figures.
    pub const PDF: Self = Self {
        name: "PDF figure",
        extensions: &["pdf"],
    };
    /// Scenario (preset) files.
    pub const TOML: Self = Self {
        name: "geardyn scenario",
        extensions: &["toml"],
    };
}

/// What a file dialog answered.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Answer {
    /// The user chose this file.
    Chosen(PathBuf),
    /// The user closed the dialog without one.
    Cancelled,
    /// No dialog could be shown (no desktop portal).
    Unavailable,
}

/// Asks the user for a file.
pub trait FileDialog {
    /// Where to save.
    fn save(&self, title: &str, default_name: &str, filter: FileFilter) -> Answer;
    /// Which file to open.
    fn open(&self, title: &str, filter: FileFilter) -> Answer;
}

/// A dialog that came back sooner than this without a file was never shown: no one cancels
/// a dialog in a quarter of a second.
const NO_DIALOG_WITHIN: Duration = Duration::from_millis(250);

/// rfd's answer, asked at `asked`: no file is a cancel only if a dialog can have been shown
/// (a session bus to reach a portal on, and the time for a person to close it).
fn answer(asked: Instant, chosen: Option<PathBuf>) -> Answer {
    match chosen {
        Some(path) => Answer::Chosen(path),
        None if std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_none()
            || asked.elapsed() < NO_DIALOG_WITHIN =>
        {
            Answer::Unavailable
        }
        None => Answer::Cancelled,
    }
}

/// The desktop's dialog (xdg portal through rfd).
#[derive(Debug, Default, Clone, Copy)]
pub struct RfdDialog;

impl FileDialog for RfdDialog {
    fn save(&self, title: &str, default_name: &str, filter: FileFilter) -> Answer {
        let asked = Instant::now();
        let chosen = rfd::FileDialog::new()
            .set_title(title)
            .add_filter(filter.name, filter.extensions)
            .set_file_name(default_name)
            .save_file();
        answer(asked, chosen)
    }

    fn open(&self, title: &str, filter: FileFilter) -> Answer {
        let asked = Instant::now();
        let chosen = rfd::FileDialog::new()
            .set_title(title)
            .add_filter(filter.name, filter.extensions)
            .pick_file();
        answer(asked, chosen)
    }
}

/// A dialog that always answers with fixed paths (tests): a path, or a cancel when there is
/// none; or no dialog at all when `unavailable`.
#[derive(Debug, Default, Clone)]
pub struct FixedDialog {
    /// Answer of [`FileDialog::save`]; the file name is replaced by the default name when
    /// this is a directory.
    pub save: Option<PathBuf>,
    /// Answer of [`FileDialog::open`].
    pub open: Option<PathBuf>,
    /// A desktop without a dialog: every question is [`Answer::Unavailable`].
    pub unavailable: bool,
}

impl FixedDialog {
    fn answer(&self, path: Option<PathBuf>) -> Answer {
        match path {
            _ if self.unavailable => Answer::Unavailable,
            Some(path) => Answer::Chosen(path),
            None => Answer::Cancelled,
        }
    }
}

impl FileDialog for FixedDialog {
    fn save(&self, _title: &str, default_name: &str, _filter: FileFilter) -> Answer {
        let path = self.save.as_ref().map(|p| {
            if p.is_dir() {
                p.join(default_name)
            } else {
                p.clone()
            }
        });
        self.answer(path)
    }

    fn open(&self, _title: &str, _filter: FileFilter) -> Answer {
        self.answer(self.open.clone())
    }
}
