//! Reading back what geardyn wrote: CSV tables whose headers carry their units
//! (`y1g [b_c]`), a run directory's scenario. Every failure is one line naming the file.

use std::path::{Path, PathBuf};

use geardyn::scenario::Scenario;

/// Why the data of a figure cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct DataError {
    /// The file or directory.
    pub path: PathBuf,
    /// What is wrong, in words.
    pub message: String,
}

impl DataError {
    /// `message` about `path`.
    pub fn new(path: &Path, message: impl Into<String>) -> Self {
        Self {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }
}

/// Largest data file a figure reads (a 524 288-sample history of 16 columns is about 90 MB).
const MAX_BYTES: u64 = 1 << 30;

/// A numeric CSV table: its columns' names and units, and its rows (a field that is not a
/// number reads as NaN).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file it came from.
    pub path: PathBuf,
    /// Each column's name and unit (`y1g`, `b_c`; the unit empty where the header has none).
    pub columns: Vec<(String, String)>,
    /// Values, column by column.
    pub values: Vec<Vec<f64>>,
}

impl Table {
    /// Reads `path`.
    ///
    /// # Errors
    /// An unreadable file, no header, no rows, a row of another length.
    pub fn read(path: &Path) -> Result<Self, DataError> {
        let text = geardyn::files::read_text(path, MAX_BYTES)
            .map_err(|e| DataError::new(path, e.to_string()))?;
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines
            .next()
            .ok_or_else(|| DataError::new(path, "empty: no header and no rows"))?;
        let columns: Vec<(String, String)> = header.split(',').map(split_header).collect();
        let mut values = vec![Vec::new(); columns.len()];
        for (k, line) in lines.enumerate() {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != columns.len() {
                return Err(DataError::new(
                    path,
                    format!(
                        "row {} has {} fields where the header has {}",
                        k + 1,
                        fields.len(),
                        columns.len()
                    ),
                ));
            }
            for (column, field) in values.iter_mut().zip(fields) {
                column.push(field.trim().parse().unwrap_or(f64::NAN));
            }
        }
        if values.first().is_none_or(Vec::is_empty) {
            return Err(DataError::new(path, "no rows under the header"));
        }
        Ok(Self {
            path: path.to_path_buf(),
            columns,
            values,
        })
    }

    /// The column named `name` and its unit.
    ///
    /// # Errors
    /// No such column (the columns there are named).
    pub fn column(&self, name: &str) -> Result<(&[f64], &str), DataError> {
        self.columns
            .iter()
            .position(|(n, _)| n == name)
            .map(|k| (self.values[k].as_slice(), self.columns[k].1.as_str()))
            .ok_or_else(|| {
                let names: Vec<&str> = self.columns.iter().map(|(n, _)| n.as_str()).collect();
                DataError::new(
                    &self.path,
                    format!("no column `{name}` (its columns: {})", names.join(", ")),
                )
            })
    }

    /// The column whose name starts `prefix` (a spectrum's `y1g amplitude`).
    ///
    /// # Errors
    /// No such column.
    pub fn column_starting(&self, prefix: &str) -> Result<(&str, &[f64], &str), DataError> {
        let k = self
            .columns
            .iter()
            .position(|(n, _)| n.starts_with(prefix))
            .ok_or_else(|| DataError::new(&self.path, format!("no column starting `{prefix}`")))?;
        Ok((
            self.columns[k].0.as_str(),
            self.values[k].as_slice(),
            self.columns[k].1.as_str(),
        ))
    }
}

/// `y1g [b_c]` as (`y1g`, `b_c`); `tau` as (`tau`, ``).
fn split_header(header: &str) -> (String, String) {
    let header = header.trim();
    match header.strip_suffix(']').and_then(|h| h.rsplit_once(" [")) {
        Some((name, unit)) => (name.to_string(), unit.to_string()),
        None => (header.to_string(), String::new()),
    }
}

/// The scenario a run directory or a study's files were made from.
///
/// # Errors
/// No such file, or not a scenario.
pub fn scenario(path: &Path) -> Result<Scenario, DataError> {
    let text = geardyn::files::read_text(path, 1 << 20)
        .map_err(|e| DataError::new(path, e.to_string()))?;
    Scenario::from_toml(&text, &path.display().to_string())
        .map_err(|e| DataError::new(path, e.to_string()))
}
