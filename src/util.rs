//! Small shared helpers: atomic file output and stable hashing.

use std::io::Write;
use std::path::{Path, PathBuf};

/// An I/O error tagged with the path it concerns.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {source}")]
pub struct IoError {
    /// The file concerned.
    pub path: PathBuf,
    /// The underlying error.
    #[source]
    pub source: std::io::Error,
}

impl IoError {
    /// Tags `source` with `path`.
    pub fn new(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self {
            path: path.into(),
            source,
        }
    }
}

impl From<IoError> for crate::Error {
    fn from(e: IoError) -> Self {
        crate::Error::Io {
            path: e.path,
            source: e.source,
        }
    }
}

/// Writes a file atomically: the content goes to a temporary file in the same directory,
/// which is then renamed over `path`. A reader never sees a half-written file, and a failure
/// leaves any previous file untouched. Parent directories are created.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), IoError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(|e| IoError::new(&dir, e))?;
    let mut builder = tempfile::Builder::new();
    builder.prefix(".tmp-");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // Ordinary output files: readable by all (tempfile's default is owner-only).
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    let mut tmp = builder.tempfile_in(&dir).map_err(|e| IoError::new(&dir, e))?;
    {
        let mut buf = std::io::BufWriter::new(tmp.as_file_mut());
        write(&mut buf).map_err(|e| IoError::new(path, e))?;
        buf.flush().map_err(|e| IoError::new(path, e))?;
    }
    tmp.as_file().sync_all().map_err(|e| IoError::new(path, e))?;
    tmp.persist(path).map_err(|e| IoError::new(path, e.error))?;
    Ok(())
}

/// Writes bytes to `path` atomically (see [`write_atomic`]).
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    write_atomic(path, |w| w.write_all(bytes))
}

/// Reads a whole file to a string, tagging errors with the path.
pub fn read_to_string(path: &Path) -> Result<String, IoError> {
    std::fs::read_to_string(path).map_err(|e| IoError::new(path, e))
}

/// Hex SHA-256 of some bytes (used for data hashes in models and manifests).
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    const HEX: &[u8; 16] = b"0123456789abcdef";
    let digest = sha2::Sha256::digest(bytes);
    let mut s = String::with_capacity(64);
    for b in digest {
        s.push(HEX[(b >> 4) as usize] as char);
        s.push(HEX[(b & 15) as usize] as char);
    }
    s
}

/// The directory of the checked-out repository (where `sumo_nets/` and `models/` live), as
/// known at compile time. Used to find the embedded scenarios when run from the source tree.
pub fn repo_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The path of `../shared` next to the repository, if it exists (developer fixtures).
pub fn shared_dir() -> Option<PathBuf> {
    let p = repo_dir().join("..").join("shared");
    p.is_dir().then_some(p)
}
