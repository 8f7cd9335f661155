//! Shards of a study, for running one map or sweep as many jobs (a Slurm job array).
//!
//! `--shard I/N` computes the units (a map's cells, or its rows when walked by continuation;
//! a sweep's values) whose number u has u mod N = I − 1: interleaved, so every shard gets its
//! share of the cheap and the costly regions. A shard file is a JSON header line (what the
//! shard belongs to: the kind of study, the geardyn version, a hash of the scenario, the grid
//! and the columns, `I/N`, the scenario itself and the request) followed by `unit,row` lines,
//! each row the finished output's line. [`read`] checks that shards belong together (same
//! kind, version, hash and N; every shard once; every unit of each shard there, no unit
//! twice) and returns the rows in unit order, from which the whole output is written exactly
//! as an unsharded run writes it.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// First field of every shard header.
const FORMAT: &str = "geardyn shard 1";

/// Most shards of one study.
pub const MAX_SHARDS: usize = 10_000;

/// Largest shard file read back.
const MAX_SHARD_BYTES: u64 = 1 << 32;

/// Shard `index` of `count` (1 ≤ index ≤ count).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Part {
    /// From 1.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Part {
    /// Whether unit `unit` is this shard's.
    #[must_use]
    pub fn owns(&self, unit: usize) -> bool {
        unit % self.count == self.index - 1
    }

    /// How many of `units` units are this shard's.
    #[must_use]
    pub fn share(&self, units: usize) -> usize {
        (0..units).filter(|&u| self.owns(u)).count()
    }
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl std::str::FromStr for Part {
    type Err = String;

    /// `I/N` with 1 ≤ I ≤ N ≤ [`MAX_SHARDS`].
    fn from_str(text: &str) -> Result<Self, String> {
        let bad =
            || format!("--shard {text}: expected I/N with 1 ≤ I ≤ N ≤ {MAX_SHARDS}, e.g. 2/4");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if index == 0 || index > count || count > MAX_SHARDS {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

/// What a shard belongs to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// [`FORMAT`].
    pub format: String,
    /// `map` or `sweep`.
    pub kind: String,
    /// The geardyn version that computed it.
    pub version: String,
    /// `I/N`.
    pub shard: String,
    /// Hash of what makes the study (scenario, grid or range, start, columns), 16 hex digits.
    pub hash: String,
    /// Units of the whole study.
    pub units: usize,
    /// The output's first line (its column names).
    pub columns: String,
    /// The scenario, as TOML.
    pub scenario: String,
    /// The study's own request (grid, keys, start, …), for the merge to write the rest.
    pub request: serde_json::Value,
}

impl Header {
    /// A header of shard `part` of a study of `kind`.
    #[must_use]
    pub fn new(
        kind: &str,
        part: Part,
        hash: u64,
        units: usize,
        columns: String,
        scenario: String,
        request: serde_json::Value,
    ) -> Self {
        Self {
            format: FORMAT.to_string(),
            kind: kind.to_string(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            shard: part.to_string(),
            hash: format!("{hash:016x}"),
            units,
            columns,
            scenario,
            request,
        }
    }

    fn part(&self) -> Result<Part, String> {
        self.shard.parse()
    }
}

/// Writes shard file `path` (whole or not at all): `header`, then `rows` as `unit,row`.
///
/// # Errors
/// The file cannot be written.
pub fn write(
    path: &Path,
    header: &Header,
    rows: &[(usize, String)],
) -> Result<(), crate::files::WriteError> {
    let line = serde_json::to_string(header).unwrap_or_default();
    crate::files::write_atomic_with(path, |out| {
        writeln!(out, "{line}")?;
        for (unit, row) in rows {
            writeln!(out, "{unit},{row}")?;
        }
        Ok(())
    })
}

/// Shards read back and put together.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The first shard's header (every shard's but for `shard`).
    pub header: Header,
    /// Every row of every shard, by unit (a unit's rows in their order).
    pub rows: Vec<(usize, String)>,
}

impl Merged {
    /// The shards' scenario.
    ///
    /// # Errors
    /// A scenario this geardyn does not read.
    pub fn scenario(&self) -> Result<crate::scenario::Scenario, String> {
        crate::scenario::Scenario::from_toml(&self.header.scenario, "the shards' scenario")
            .map_err(|e| e.to_string())
    }

    /// The shards' request, as the study wrote it.
    ///
    /// # Errors
    /// A request of another shape (another version's).
    pub fn request<T: serde::de::DeserializeOwned>(&self) -> Result<T, String> {
        serde_json::from_value(self.header.request.clone()).map_err(|e| {
            format!(
                "the shards' {} request does not read back: {e}",
                self.header.kind
            )
        })
    }

    /// Checks that `hash`, this geardyn's hash of the study the shards describe, is theirs.
    ///
    /// # Errors
    /// Another hash: the shards were made by a geardyn that hashes (writes) them otherwise.
    pub fn check_hash(&self, hash: u64) -> Result<(), String> {
        let h = &self.header;
        if format!("{hash:016x}") == h.hash {
            Ok(())
        } else {
            Err(format!(
                "the shards' hash {} is not this geardyn's for their {} (made by geardyn {})",
                h.hash, h.kind, h.version
            ))
        }
    }
}

/// Reads shard files and checks that they are the whole of one study.
///
/// # Errors
/// One line naming the file: unreadable, not a shard, of another study or version, a shard
/// given twice, a shard missing, a shard incomplete, a unit outside its shard.
pub fn read(paths: &[PathBuf]) -> Result<Merged, String> {
    let mut first: Option<(Header, &Path)> = None;
    let mut given: BTreeMap<usize, &Path> = BTreeMap::new();
    let mut rows: Vec<(usize, String)> = Vec::new();
    for path in paths {
        let (header, units) = read_one(path)?;
        let part = header
            .part()
            .map_err(|e| format!("{}: {e}", path.display()))?;
        if let Some((ref h, from)) = first {
            let differs = |what: &str, this: &str, that: &str| {
                format!(
                    "{}: {what} {this}, but {} has {that}: not shards of one study",
                    path.display(),
                    from.display()
                )
            };
            if header.kind != h.kind {
                return Err(differs("a shard of a", &header.kind, &h.kind));
            }
            if header.version != h.version {
                return Err(differs("geardyn version", &header.version, &h.version));
            }
            if header.hash != h.hash || header.units != h.units {
                return Err(differs("study hash", &header.hash, &h.hash));
            }
            let count = h.part().map(|p| p.count).unwrap_or(0);
            if part.count != count {
                return Err(differs(
                    "shard count",
                    &part.count.to_string(),
                    &count.to_string(),
                ));
            }
        } else {
            first = Some((header.clone(), path));
        }
        if let Some(other) = given.insert(part.index, path) {
            return Err(format!(
                "{}: shard {part} is also {}: each shard once",
                path.display(),
                other.display()
            ));
        }
        let expected = part.share(header.units);
        let distinct = {
            let mut seen: Vec<usize> = units.iter().map(|(u, _)| *u).collect();
            seen.dedup();
            seen.len()
        };
        if let Some((unit, _)) = units
            .iter()
            .find(|(u, _)| !part.owns(*u) || *u >= header.units)
        {
            return Err(format!(
                "{}: unit {unit} is not shard {part}'s (of {} units)",
                path.display(),
                header.units
            ));
        }
        if distinct != expected {
            return Err(format!(
                "{}: shard {part} is incomplete: {distinct} of its {expected} units (did its job end early?)",
                path.display()
            ));
        }
        rows.extend(units);
    }
    let Some((header, _)) = first else {
        return Err("merge: no shard files given".to_string());
    };
    let count = header.part()?.count;
    let missing: Vec<String> = (1..=count)
        .filter(|i| !given.contains_key(i))
        .map(|i| format!("{i}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "shard {} missing: {} of {count} shards given",
            missing.join(", "),
            given.len()
        ));
    }
    // Units are distinct across shards (each is one shard's); a stable sort keeps a unit's
    // rows in their order.
    rows.sort_by_key(|(unit, _)| *unit);
    Ok(Merged { header, rows })
}

/// One shard file: its header and its `unit,row` lines (units ascending, a unit's lines
/// together).
fn read_one(path: &Path) -> Result<(Header, Vec<(usize, String)>), String> {
    let text = crate::files::read_text(path, MAX_SHARD_BYTES)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Header = lines
        .next()
        .and_then(|l| serde_json::from_str(l).ok())
        .filter(|h: &Header| h.format == FORMAT)
        .ok_or_else(|| {
            format!(
                "{}: not a geardyn shard file (its first line is not a `{FORMAT}` header)",
                path.display()
            )
        })?;
    let mut units: Vec<(usize, String)> = Vec::new();
    for (number, line) in lines.enumerate() {
        let parsed = line
            .split_once(',')
            .and_then(|(u, row)| Some((u.parse::<usize>().ok()?, row.to_string())));
        let Some((unit, row)) = parsed else {
            return Err(format!(
                "{} line {}: expected `unit,row`",
                path.display(),
                number + 2
            ));
        };
        if units.last().is_some_and(|(last, _)| *last > unit) {
            return Err(format!(
                "{} line {}: unit {unit} after unit {}: units ascend in a shard",
                path.display(),
                number + 2,
                units.last().map_or(0, |(u, _)| *u)
            ));
        }
        units.push((unit, row));
    }
    Ok((header, units))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_partition_the_units() {
        for count in 1..=7 {
            for unit in 0..50 {
                let owners = (1..=count)
                    .filter(|&index| Part { index, count }.owns(unit))
                    .count();
                assert_eq!(owners, 1);
            }
        }
        assert_eq!("2/4".parse::<Part>(), Ok(Part { index: 2, count: 4 }));
        for bad in ["0/4", "5/4", "4", "a/b", "1/0", "1/10001"] {
            let error = bad.parse::<Part>().expect_err(bad);
            assert!(error.contains(bad) && error.contains("I/N"), "{error}");
        }
    }
}
