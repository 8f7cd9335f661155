//! Reading what users give and writing what they keep.
//!
//! Reads are bounded in size and time, so a device (`/dev/zero`), a pipe that never ends or
//! a huge file gives one clear error instead of a hang. Writes are whole or nothing: the bytes
//! go to a temporary sibling file, which is synced and then renamed over the target, so a
//! write killed half-way leaves the old file intact. A new file gets the ordinary mode
//! (0666 less the umask, as any program's new file); a replaced one keeps its mode.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

/// Longest wait for a file's contents.
pub const READ_TIMEOUT: Duration = Duration::from_secs(10);

/// Why a file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The operating system's error.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// A directory where a file was expected.
    #[error("is a directory, not a file")]
    Directory,
    /// More bytes than allowed.
    #[error("larger than {limit} bytes: not a geardyn file")]
    TooLarge {
        /// The limit, bytes.
        limit: u64,
    },
    /// No end of file within [`READ_TIMEOUT`].
    #[error("no end of file within {} s (a pipe or a device?)", READ_TIMEOUT.as_secs())]
    TimedOut,
    /// Not UTF-8 text.
    #[error("not text (invalid UTF-8)")]
    NotText,
}

/// Reads a text file of at most `limit` bytes within [`READ_TIMEOUT`].
///
/// # Errors
/// See [`ReadError`].
pub fn read_text(path: &Path, limit: u64) -> Result<String, ReadError> {
    if path.is_dir() {
        return Err(ReadError::Directory);
    }
    let (done, result) = mpsc::channel();
    let owned = path.to_path_buf();
    // The reader runs on its own thread so that a blocking open or read (a FIFO nobody
    // writes) cannot hold the caller; on a timeout it is left behind and ends with the process.
    std::thread::Builder::new()
        .name("geardyn-read".into())
        .spawn(move || {
            let read = || -> Result<Vec<u8>, ReadError> {
                let mut bytes = Vec::new();
                std::fs::File::open(&owned)?
                    .take(limit + 1)
                    .read_to_end(&mut bytes)?;
                if bytes.len() as u64 > limit {
                    return Err(ReadError::TooLarge { limit });
                }
                Ok(bytes)
            };
            let _ = done.send(read());
        })?;
    let bytes = result
        .recv_timeout(READ_TIMEOUT)
        .map_err(|_| ReadError::TimedOut)??;
    String::from_utf8(bytes).map_err(|_| ReadError::NotText)
}

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct WriteError {
    /// The target.
    pub path: PathBuf,
    /// The cause.
    #[source]
    pub source: std::io::Error,
}

/// Writes `bytes` to `path` whole or not at all.
///
/// # Errors
/// Any I/O failure, with the path; the target is then untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomic_with(path, |out| out.write_all(bytes))
}

/// Writes what `fill` writes to `path` whole or not at all (for output too large to hold).
///
/// # Errors
/// Any I/O failure, with the path; the target is then untouched and the temporary file gone.
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), WriteError> {
    let fail = |source| WriteError {
        path: path.to_path_buf(),
        source,
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut temp = tempfile::Builder::new()
        .prefix(".geardyn-")
        .permissions(mode_for(path))
        .tempfile_in(dir)
        .map_err(fail)?;
    {
        let mut out = std::io::BufWriter::new(temp.as_file_mut());
        fill(&mut out).map_err(fail)?;
        out.flush().map_err(fail)?;
    }
    temp.as_file().sync_all().map_err(fail)?;
    temp.persist(path).map_err(|e| fail(e.error))?;
    Ok(())
}

/// The mode a written file gets: the replaced file's, or 0666 (less the umask) for a new one.
fn mode_for(path: &Path) -> std::fs::Permissions {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(path)
        .ok()
        .filter(std::fs::Metadata::is_file)
        .map_or_else(
            || std::fs::Permissions::from_mode(0o666),
            |m| m.permissions(),
        )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    #[test]
    fn atomic_write_replaces_whole_or_leaves_the_old_file() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("out.csv");
        write_atomic(&path, b"old").expect("writes");
        write_atomic(&path, b"new contents").expect("writes");
        assert_eq!(std::fs::read(&path).expect("reads"), b"new contents");
        // A failing writer leaves the old file and no temporary file behind.
        let failed = write_atomic_with(&path, |out| {
            out.write_all(b"partial")?;
            Err(std::io::Error::other("disk full"))
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read(&path).expect("reads"), b"new contents");
        // A target in a missing directory fails and leaves nothing behind.
        assert!(write_atomic(&dir.path().join("no/such/dir/out.csv"), b"x").is_err());
        let left: Vec<_> = std::fs::read_dir(dir.path()).expect("dir").collect();
        assert_eq!(left.len(), 1, "only out.csv remains");
    }

    #[test]
    fn new_files_get_ordinary_permissions_and_replaced_ones_keep_theirs() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("new.csv");
        write_atomic(&path, b"x").expect("writes");
        let mode = |p: &Path| std::fs::metadata(p).expect("meta").permissions().mode() & 0o777;
        // What any program's new file gets here (0666 less the umask), not 0600.
        let ordinary = dir.path().join("ordinary");
        std::fs::File::create(&ordinary).expect("creates");
        assert_eq!(mode(&path), mode(&ordinary));
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o640)).expect("chmod");
        write_atomic(&path, b"y").expect("writes");
        assert_eq!(mode(&path), 0o640);
    }

    #[test]
    fn reads_are_bounded_in_size_and_refuse_directories() {
        let dir = tempfile::tempdir().expect("temp dir");
        assert!(matches!(
            read_text(dir.path(), 10),
            Err(ReadError::Directory)
        ));
        let path = dir.path().join("big.toml");
        std::fs::write(&path, [b'a'; 11]).expect("writes");
        assert!(matches!(
            read_text(&path, 10),
            Err(ReadError::TooLarge { limit: 10 })
        ));
        assert_eq!(read_text(&path, 11).expect("reads").len(), 11);
        assert!(matches!(
            read_text(Path::new("/dev/zero"), 1 << 20),
            Err(ReadError::TooLarge { .. })
        ));
    }
}
