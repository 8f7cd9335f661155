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

/// A CSV table as geardyn writes it: its columns' names and units, their numbers (a field
/// that is not a number reads as NaN) and, for columns of words (a sweep's `direction`, a
/// branch's `stable` and `bifurcation`), their words.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file it came from.
    pub path: PathBuf,
    /// Each column's name and unit (`y1g`, `b_c`; the unit empty where the header has none).
    pub columns: Vec<(String, String)>,
    /// Values, column by column.
    pub values: Vec<Vec<f64>>,
    /// The fields of each column with a field that is not a number (empty for the others).
    words: Vec<Vec<String>>,
}

impl Table {
    /// Reads `path`.
    ///
    /// # Errors
    /// An unreadable file, no header, no rows, a row of another length.
    pub fn read(path: &Path) -> Result<Self, DataError> {
        let text = geardyn::files::read_text(path, MAX_BYTES)
            .map_err(|e| DataError::new(path, e.to_string()))?;
        Self::parse(path, &text)
    }

    /// The table of CSV `text` (what the window would export), named `path` in messages.
    ///
    /// # Errors
    /// No header, no rows, a row of another length.
    pub fn parse(path: &Path, text: &str) -> Result<Self, DataError> {
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let bad = |e: csv::Error| DataError::new(path, format!("not CSV: {e}"));
        let header = reader.headers().map_err(bad)?;
        if header.iter().all(str::is_empty) {
            return Err(DataError::new(path, "empty: no header and no rows"));
        }
        let columns: Vec<(String, String)> = header.iter().map(split_header).collect();
        let mut values = vec![Vec::new(); columns.len()];
        let mut words: Vec<Vec<String>> = vec![Vec::new(); columns.len()];
        let mut wordy = vec![false; columns.len()];
        for (k, record) in reader.records().enumerate() {
            let record = record.map_err(|e| match e.kind() {
                csv::ErrorKind::UnequalLengths { len, .. } => DataError::new(
                    path,
                    format!(
                        "row {} has {len} fields where the header has {}",
                        k + 1,
                        columns.len()
                    ),
                ),
                _ => bad(e),
            })?;
            for (c, field) in record.iter().enumerate() {
                let number = field.parse::<f64>();
                if number.is_err() && !wordy[c] {
                    // Words after numbers (a basin's `1`, then `diverged`): the numbers so
                    // far as they were written.
                    wordy[c] = true;
                    words[c] = values[c].iter().map(f64::to_string).collect();
                }
                values[c].push(number.unwrap_or(f64::NAN));
                if wordy[c] {
                    words[c].push(field.to_string());
                }
            }
        }
        if values.first().is_none_or(Vec::is_empty) {
            return Err(DataError::new(path, "no rows under the header"));
        }
        Ok(Self {
            path: path.to_path_buf(),
            columns,
            values,
            words,
        })
    }

    /// Whether the table has a column named `name`.
    #[must_use]
    pub fn has(&self, name: &str) -> bool {
        self.columns.iter().any(|(n, _)| n == name)
    }

    /// The index of the column named `name`.
    fn index(&self, name: &str) -> Result<usize, DataError> {
        self.columns
            .iter()
            .position(|(n, _)| n == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self.columns.iter().map(|(n, _)| n.as_str()).collect();
                DataError::new(
                    &self.path,
                    format!("no column `{name}` (its columns: {})", names.join(", ")),
                )
            })
    }

    /// The column named `name` and its unit.
    ///
    /// # Errors
    /// No such column (the columns there are named).
    pub fn column(&self, name: &str) -> Result<(&[f64], &str), DataError> {
        let k = self.index(name)?;
        Ok((self.values[k].as_slice(), self.columns[k].1.as_str()))
    }

    /// The fields of the column named `name` as words (`up`, `true`, `fold`, `1`).
    ///
    /// # Errors
    /// No such column.
    pub fn words(&self, name: &str) -> Result<std::borrow::Cow<'_, [String]>, DataError> {
        let k = self.index(name)?;
        Ok(if self.values[k].len() == self.words[k].len() {
            std::borrow::Cow::Borrowed(&self.words[k])
        } else {
            self.values[k].iter().map(f64::to_string).collect()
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

/// A study's JSON summary beside its CSV (`FILE.json`).
///
/// # Errors
/// No such file, or not JSON.
pub fn summary(csv: &Path) -> Result<serde_json::Value, DataError> {
    let json = csv.with_extension("json");
    let text = geardyn::files::read_text(&json, 1 << 26).map_err(|e| {
        DataError::new(
            &json,
            format!("{e} (a study's figure reads its CSV and the JSON beside it)"),
        )
    })?;
    serde_json::from_str(&text).map_err(|e| DataError::new(&json, format!("not JSON: {e}")))
}

/// The scenario of a study's CSV: from the `scenario` of its JSON summary (`geardyn sweep`,
/// `continue`, `map`, `basins` write one), or from `FILE.scenario.toml` beside it (the
/// window's CSV exports).
///
/// # Errors
/// Neither file, or no scenario in them.
pub fn scenario_beside(csv: &Path) -> Result<Scenario, DataError> {
    let sidecar = csv.with_extension("scenario.toml");
    if sidecar.is_file() {
        return scenario(&sidecar);
    }
    let json = csv.with_extension("json");
    let summary = summary(csv)?;
    let text = summary["scenario"]
        .as_str()
        .ok_or_else(|| DataError::new(&json, "no scenario: not a geardyn study's summary"))?;
    Scenario::from_toml(text, &json.display().to_string())
        .map_err(|e| DataError::new(&json, format!("its scenario: {e}")))
}
