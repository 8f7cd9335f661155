//! `geardyn merge`: the shards of a map, a sweep or a basin picture put together, byte for
//! byte the files the same run without shards writes.

use std::path::{Path, PathBuf};

use geardyn::shard;

use super::{Failure, basins, map, out, sweep};

/// Checks that `files` are the whole of one study and writes it to `path`.
///
/// # Errors
/// Shards that do not belong together (named), an unwritable path (exit 2).
pub fn run(files: &[PathBuf], path: &Path) -> Result<(), Failure> {
    let merged = shard::read(files).map_err(|e| Failure::Input(format!("merge: {e}")))?;
    let written = match merged.header.kind.as_str() {
        "map" => map::merge(&merged, path)?,
        "sweep" => sweep::merge(&merged, path)?,
        "basins" => basins::merge(&merged, path)?,
        other => {
            return Err(Failure::Input(format!(
                "merge: shards of a `{other}`, which this geardyn does not merge (map, sweep, basins)"
            )));
        }
    };
    out::line(format_args!("merged {} shards: {written}", files.len()))
}
