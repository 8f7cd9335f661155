//! The journal of a map under way: a text file beside the output where each finished cell is
//! appended as `index,row` the moment its batch ends. A map that is killed keeps its
//! journal; `--resume` reads the cells back (a torn last line is dropped) and computes only
//! the rest, so the final file equals an uninterrupted run's.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Seek, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::{Cell, RowError, Table};

/// Why a journal could not be resumed. Every message is one line naming the file.
#[derive(Debug, thiserror::Error)]
pub enum JournalError {
    /// It cannot be opened.
    #[error("--resume: cannot open the journal {}: {source}", path.display())]
    Open {
        /// The journal.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// It cannot be read or cut back.
    #[error("--resume: cannot {doing} {}: {source}", path.display())]
    Access {
        /// The journal.
        path: PathBuf,
        /// `read` or `write`.
        doing: &'static str,
        /// Why.
        source: std::io::Error,
    },
    /// The journal of another map.
    #[error("--resume: {} is the journal of another map (other scenario, grid or geardyn version); remove it or run without --resume", path.display())]
    Foreign {
        /// The journal.
        path: PathBuf,
    },
    /// A line that is not `index,row` of a cell of the grid.
    #[error("--resume: {} line {line} is not a cell", path.display())]
    NotACell {
        /// The journal.
        path: PathBuf,
        /// Its line number.
        line: usize,
    },
    /// A cell's row that does not read back.
    #[error("--resume: {} line {line}: {source}", path.display())]
    BadRow {
        /// The journal.
        path: PathBuf,
        /// Its line number.
        line: usize,
        /// What is wrong with the row.
        source: RowError,
    },
    /// An empty file.
    #[error("--resume: {} is empty", path.display())]
    Empty {
        /// The journal.
        path: PathBuf,
    },
}

/// An open journal.
pub struct Journal {
    path: PathBuf,
    file: File,
    /// When the journal was last made durable.
    synced: Instant,
}

/// How often appended cells are made durable (a killed process loses nothing written; this
/// bounds what a power cut loses without a sync per batch).
const SYNC_EVERY: Duration = Duration::from_secs(2);

/// The first line of a journal: what it belongs to.
fn identity_line(identity: u64) -> String {
    format!("# geardyn map journal {identity:016x}")
}

impl Journal {
    /// The journal's path for an output `out`: `out` with `.journal` appended.
    #[must_use]
    pub fn path_for(out: &Path) -> PathBuf {
        let mut name = out.as_os_str().to_owned();
        name.push(".journal");
        PathBuf::from(name)
    }

    /// Starts a new journal for a map of `identity` (any old one is replaced).
    ///
    /// # Errors
    /// The file cannot be created.
    pub fn create(path: &Path, identity: u64) -> std::io::Result<Self> {
        let mut file = File::create(path)?;
        writeln!(file, "{}", identity_line(identity))?;
        file.sync_data()?;
        Ok(Self {
            path: path.to_path_buf(),
            file,
            synced: Instant::now(),
        })
    }

    /// Opens the journal at `path` to resume a map of `identity`, reading its cells into
    /// `cells`; a torn last line is cut off. Returns the number of cells read.
    ///
    /// # Errors
    /// No such file, a journal of another map (other scenario, grid or version), a line that
    /// does not read back (with its number).
    pub fn resume(
        path: &Path,
        identity: u64,
        table: &Table,
        cells: &mut [Option<Cell>],
    ) -> Result<(Self, usize), JournalError> {
        let at = || path.to_path_buf();
        let access = |doing| {
            move |source| JournalError::Access {
                path: path.to_path_buf(),
                doing,
                source,
            }
        };
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .open(path)
            .map_err(|source| JournalError::Open { path: at(), source })?;
        let mut reader = BufReader::new(&file);
        let mut line = String::new();
        let mut kept = 0_u64;
        let mut count = 0;
        let mut number = 0;
        loop {
            line.clear();
            let read = reader.read_line(&mut line).map_err(access("read"))?;
            if read == 0 || !line.ends_with('\n') {
                break;
            }
            number += 1;
            let text = line.trim_end_matches('\n');
            if number == 1 {
                if text != identity_line(identity) {
                    return Err(JournalError::Foreign { path: at() });
                }
            } else {
                let (index, row) = text
                    .split_once(',')
                    .and_then(|(i, row)| Some((i.parse::<usize>().ok()?, row)))
                    .filter(|(i, _)| *i < cells.len())
                    .ok_or_else(|| JournalError::NotACell {
                        path: at(),
                        line: number,
                    })?;
                let cell = table.parse(row).map_err(|source| JournalError::BadRow {
                    path: at(),
                    line: number,
                    source,
                })?;
                if cells[index].replace(cell).is_none() {
                    count += 1;
                }
            }
            kept += read as u64;
        }
        if number == 0 {
            return Err(JournalError::Empty { path: at() });
        }
        drop(reader);
        let mut file = file;
        file.set_len(kept)
            .and_then(|()| file.seek(std::io::SeekFrom::End(0)).map(|_| ()))
            .map_err(access("write"))?;
        Ok((
            Self {
                path: path.to_path_buf(),
                file,
                synced: Instant::now(),
            },
            count,
        ))
    }

    /// Appends finished cells (durable within `SYNC_EVERY`).
    ///
    /// # Errors
    /// The write's.
    pub fn append(&mut self, table: &Table, cells: &[(usize, Cell)]) -> std::io::Result<()> {
        let mut text = String::new();
        for (index, cell) in cells {
            text.push_str(&index.to_string());
            text.push(',');
            text.push_str(&table.row(*index, cell));
            text.push('\n');
        }
        self.file.write_all(text.as_bytes())?;
        if self.synced.elapsed() >= SYNC_EVERY {
            self.file.sync_data()?;
            self.synced = Instant::now();
        }
        Ok(())
    }

    /// Removes the journal (once the map is written whole).
    ///
    /// # Errors
    /// The removal's.
    pub fn remove(self) -> std::io::Result<()> {
        std::fs::remove_file(&self.path)
    }
}
