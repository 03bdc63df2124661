//! The scenarios (`sumo_nets/`, `scenarios/`) and default models (`models/`) built into the
//! binary, and the data directory they are read from.
//!
//! [`data_dir`] is, in order:
//! 1. `GRIT_DATA_DIR` when set: a directory laid out like the repository (`sumo_nets/`,
//!    `scenarios/`, `models/`), for your own scenarios and models;
//! 2. the checkout the binary was built from, while it still has `sumo_nets/` (`cargo run`);
//! 3. otherwise a copy of the embedded files in the project cache
//!    (`${GRIT_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/grit-sumo}/data-<hash>/`), written
//!    once, atomically, on first use: an installed `grit` works away from its checkout.
//!
//! SUMO reads networks and routes from files, so the embedded copy is a directory, not an
//! in-memory table. Its name carries a hash of the contents: a binary with other scenarios
//! or models gets its own copy.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Why the data directory could not be found or written.
#[derive(Debug, thiserror::Error)]
pub enum EmbeddedError {
    /// No usable directory: what is wrong, naming the directory or variable.
    #[error("{message}")]
    DataDir {
        /// The message.
        message: String,
    },
    /// Writing the copy failed.
    #[error(transparent)]
    Io(#[from] crate::util::IoError),
}

mod generated {
    include!(concat!(env!("OUT_DIR"), "/embedded_data.rs"));
}

/// The directories of the repository that are embedded.
pub const EMBEDDED_DIRS: &[&str] = &["sumo_nets", "scenarios", "models"];

/// The name of the marker file written last into a complete copy ([`extract_to`]).
pub const COMPLETE_MARKER: &str = ".grit-data-complete";

/// The environment variable naming a data directory ([`data_dir`], step 1).
pub const DATA_DIR_VAR: &str = "GRIT_DATA_DIR";

/// Every embedded file: (path relative to the data directory with `/` separators, contents),
/// sorted by path. Hidden files and `*.tmp` files are left out at build time.
pub fn files() -> &'static [(&'static str, &'static [u8])] {
    generated::FILES
}

/// The first 16 hex digits of a SHA-256 over the embedded paths and contents (names the
/// cache copy).
pub fn content_hash() -> String {
    let mut all = Vec::new();
    for (path, bytes) in files() {
        all.extend_from_slice(path.as_bytes());
        all.push(0);
        all.extend_from_slice(&(bytes.len() as u64).to_le_bytes());
        all.extend_from_slice(bytes);
    }
    crate::util::sha256_hex(&all)[..16].to_string()
}

/// The project cache directory: `$GRIT_CACHE_DIR`, else `$XDG_CACHE_HOME/grit-sumo`, else
/// `$HOME/.cache/grit-sumo` (`None` when all three are unset).
pub fn cache_dir() -> Option<PathBuf> {
    let nonempty = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty()).map(PathBuf::from);
    nonempty("GRIT_CACHE_DIR")
        .or_else(|| nonempty("XDG_CACHE_HOME").map(|p| p.join("grit-sumo")))
        .or_else(|| nonempty("HOME").map(|p| p.join(".cache").join("grit-sumo")))
}

/// Where the data directory of a process is, from its inputs: `env` (the value of
/// [`DATA_DIR_VAR`], if set), the build's `checkout`, and the project `cache` directory
/// (see the module docs). Extracts the embedded copy into the cache when it comes to that.
pub fn resolve(env: Option<&Path>, checkout: &Path, cache: Option<&Path>) -> Result<PathBuf, EmbeddedError> {
    if let Some(dir) = env {
        if !dir.is_dir() {
            return Err(EmbeddedError::DataDir {
                message: format!("{DATA_DIR_VAR}={}: not a directory", dir.display()),
            });
        }
        return Ok(dir.to_path_buf());
    }
    if checkout.join(EMBEDDED_DIRS[0]).is_dir() {
        return Ok(checkout.to_path_buf());
    }
    let Some(cache) = cache else {
        return Err(EmbeddedError::DataDir {
            message: format!(
                "the checkout this binary was built from ({}) is gone and there is no cache \
                 directory for its embedded scenarios and models (GRIT_CACHE_DIR, XDG_CACHE_HOME \
                 and HOME are unset); set {DATA_DIR_VAR} to a directory with sumo_nets/, \
                 scenarios/ and models/",
                checkout.display()
            ),
        });
    };
    let dir = cache.join(format!("data-{}", content_hash()));
    extract_to(&dir)?;
    Ok(dir)
}

/// The data directory of this process (see the module docs), resolved once.
pub fn data_dir() -> Result<&'static Path, EmbeddedError> {
    // The cached error is a message (`EmbeddedError` is not `Clone`); each call returns it typed.
    static DIR: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    let r = DIR.get_or_init(|| {
        let env = std::env::var_os(DATA_DIR_VAR)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from);
        resolve(env.as_deref(), crate::util::repo_dir(), cache_dir().as_deref()).map_err(|e| e.to_string())
    });
    match r {
        Ok(p) => Ok(p.as_path()),
        Err(message) => Err(EmbeddedError::DataDir {
            message: message.clone(),
        }),
    }
}

/// Writes every embedded file under `dir`, unless `dir` already holds a complete copy (its
/// [`COMPLETE_MARKER`]). The files go to a temporary directory beside `dir`, which is renamed
/// to `dir` once complete, so a reader never sees a partial copy and processes extracting at
/// once all end with the same copy. A `dir` that exists without the marker is not touched:
/// that is an error naming it.
pub fn extract_to(dir: &Path) -> Result<(), EmbeddedError> {
    let io = |path: &Path, e: std::io::Error| EmbeddedError::Io(crate::util::IoError::new(path, e));
    // A copy appears whole (one rename, marker inside), so a directory seen existing is
    // complete exactly when its marker is there.
    if dir.exists() {
        if dir.join(COMPLETE_MARKER).is_file() {
            return Ok(());
        }
        return Err(EmbeddedError::DataDir {
            message: format!(
                "{}: exists but is not a complete copy of the embedded scenarios and models \
                 (no {COMPLETE_MARKER}); remove it to have it written again",
                dir.display()
            ),
        });
    }
    let parent = dir.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).map_err(|e| io(parent, e))?;
    let tmp = tempfile::Builder::new()
        .prefix(".tmp-data-")
        .tempdir_in(parent)
        .map_err(|e| io(parent, e))?;
    for (rel, bytes) in files() {
        let path = tmp.path().join(rel);
        if let Some(p) = path.parent() {
            std::fs::create_dir_all(p).map_err(|e| io(p, e))?;
        }
        std::fs::write(&path, bytes).map_err(|e| io(&path, e))?;
    }
    let marker = tmp.path().join(COMPLETE_MARKER);
    std::fs::write(&marker, content_hash()).map_err(|e| io(&marker, e))?;
    #[cfg(unix)]
    {
        // tempfile makes the directory owner-only; the copy is readable like any other.
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(0o755))
            .map_err(|e| io(tmp.path(), e))?;
    }
    let tmp_path = tmp.keep();
    match std::fs::rename(&tmp_path, dir) {
        Ok(()) => Ok(()),
        // Another process finished first: its copy is the same.
        Err(_) if dir.join(COMPLETE_MARKER).is_file() => {
            let _ = std::fs::remove_dir_all(&tmp_path);
            Ok(())
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp_path);
            Err(io(dir, e))
        }
    }
}

/// The path of a file in the data directory, for messages and defaults when the data
/// directory cannot be resolved (then under the build's checkout, where a later read fails
/// with the path named).
pub fn data_path(rel: impl AsRef<Path>) -> PathBuf {
    data_dir().unwrap_or_else(|_| crate::util::repo_dir()).join(rel)
}
