//! Small shared helpers: atomic file output, stable hashing and number formatting for people.

use std::io::Write;
use std::path::{Path, PathBuf};

/// The largest coordinate magnitude (metres) a map or a trajectory may have: 10⁸ m is far beyond
/// any map's extent on Earth (UTM northings stay below 10⁷), so a larger value is a broken file;
/// lane lengths and spatial indices stay finite and bounded.
pub const MAX_COORDINATE: f64 = 1e8;

/// Why `path` is not a readable file, for messages: "is a directory, not a file" or "does not
/// exist" (meant for a path whose `is_file()` is false).
pub fn why_not_a_file(path: &Path) -> &'static str {
    if path.is_dir() {
        "is a directory, not a file"
    } else if path.exists() {
        "is not a regular file"
    } else {
        "does not exist"
    }
}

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

/// The directory a file `path` is written in: its parent, `.` for a bare name.
fn dir_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Refuses a directory `dir` that exists and is not a directory (an output cannot go in it).
fn check_dir_target(dir: &Path) -> Result<(), IoError> {
    if dir.exists() && !dir.is_dir() {
        return Err(IoError::new(
            dir,
            std::io::Error::other("exists and is not a directory"),
        ));
    }
    Ok(())
}

/// Checks that [`write_atomic`] (or [`temp_beside`] and [`persist`]) can put a file at each
/// of `paths`: its directory, if it exists, is a directory, the path itself is not a directory
/// (which a rename cannot replace), and a file can be created in the nearest directory that
/// exists (a probe, removed at once, is all it writes: a read-only file system or directory is
/// found before any work, not after it). A command that checks all its outputs first leaves its output
/// directory as it was when it refuses one. The error names the path.
pub fn check_file_targets<P: AsRef<Path>>(paths: &[P]) -> Result<(), IoError> {
    let mut probed: Vec<PathBuf> = Vec::new();
    for p in paths {
        let p = p.as_ref();
        let dir = dir_of(p);
        check_dir_target(&dir)?;
        let existing = dir
            .ancestors()
            .map(|a| {
                if a.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    a
                }
            })
            .find(|a| a.is_dir())
            .map(Path::to_path_buf);
        if let Some(d) = existing.filter(|d| !probed.contains(d)) {
            // A name of this process's own (no other writer picks it); removed at once.
            static PROBES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
            let n = PROBES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let nanos = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|t| t.subsec_nanos())
                .unwrap_or(0);
            let probe = d.join(format!(".tmp-probe-{}-{n}-{nanos}", std::process::id()));
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&probe)
            {
                Ok(f) => {
                    drop(f);
                    let _ = std::fs::remove_file(&probe);
                }
                Err(e) => {
                    return Err(IoError::new(
                        p,
                        std::io::Error::new(e.kind(), format!("cannot write into {}: {e}", d.display())),
                    ))
                }
            }
            probed.push(d);
        }
        // Not following a symbolic link: a rename replaces the link, whatever it points to.
        if std::fs::symlink_metadata(p).is_ok_and(|m| m.is_dir()) {
            return Err(IoError::new(
                p,
                std::io::Error::new(
                    std::io::ErrorKind::IsADirectory,
                    "exists and is a directory, where a file is to be written",
                ),
            ));
        }
    }
    Ok(())
}

/// A new temporary file beside `path` (same directory, created if missing, name starting
/// `.tmp-` and ending `suffix`), readable by all like any other output (tempfile's default is
/// owner-only). Write it, then [`persist`] it to `path`; dropped instead, it is removed.
pub fn temp_beside(path: &Path, suffix: &str) -> Result<tempfile::NamedTempFile, IoError> {
    let dir = dir_of(path);
    check_dir_target(&dir)?;
    std::fs::create_dir_all(&dir).map_err(|e| IoError::new(&dir, e))?;
    let mut builder = tempfile::Builder::new();
    builder.prefix(".tmp-").suffix(suffix);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    builder.tempfile_in(&dir).map_err(|e| IoError::new(&dir, e))
}

/// Flushes a temporary file from [`temp_beside`] to disk and renames it over `path`.
pub fn persist(tmp: tempfile::NamedTempFile, path: &Path) -> Result<(), IoError> {
    tmp.as_file().sync_all().map_err(|e| IoError::new(path, e))?;
    tmp.persist(path).map_err(|e| IoError::new(path, e.error))?;
    Ok(())
}

/// Writes a file atomically: the content goes to a temporary file in the same directory,
/// which is then renamed over `path`. A reader never sees a half-written file, and a failure
/// leaves any previous file untouched. Parent directories are created.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), IoError> {
    let mut tmp = temp_beside(path, "")?;
    {
        let mut buf = std::io::BufWriter::new(tmp.as_file_mut());
        write(&mut buf).map_err(|e| IoError::new(path, e))?;
        buf.flush().map_err(|e| IoError::new(path, e))?;
    }
    persist(tmp, path)
}

/// Writes bytes to `path` atomically (see [`write_atomic`]).
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    write_atomic(path, |w| w.write_all(bytes))
}

/// Removes those of `paths` that exist (a file, or a symbolic link: the link itself), which
/// an earlier run wrote and this one does not, so that a directory of outputs holds only this
/// run's files. Returns the paths removed; a directory at one of the paths is left alone.
pub fn remove_stale_files<P: AsRef<Path>>(paths: &[P]) -> Result<Vec<PathBuf>, IoError> {
    let mut removed = Vec::new();
    for p in paths {
        let p = p.as_ref();
        match std::fs::symlink_metadata(p) {
            Ok(m) if !m.is_dir() => {
                std::fs::remove_file(p).map_err(|e| IoError::new(p, e))?;
                removed.push(p.to_path_buf());
            }
            _ => {}
        }
    }
    Ok(removed)
}

/// The message of an XML parse error of `text`, with where it is: `(line L, column C)`. A file
/// that ends inside an element (truncated) is reported at its end; roxmltree gives no
/// position for that.
pub fn xml_error_message(e: &roxmltree::Error, text: &str) -> String {
    let pos = e.pos();
    let full = e.to_string();
    let msg = full
        .strip_suffix(&format!(" at {}:{}", pos.row, pos.col))
        .unwrap_or(&full);
    match e {
        roxmltree::Error::UnclosedRootNode | roxmltree::Error::UnexpectedEndOfStream => {
            let t = text.trim_end_matches(['\n', '\r']);
            let line = t.split('\n').count();
            let col = t.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("{msg}: the file ends at line {line}, column {col} before the document is closed (truncated?)")
        }
        _ => format!("{msg} (line {}, column {})", pos.row, pos.col),
    }
}

/// The 1-based line of a record of a CSV file read with the `csv` crate, from the byte offset
/// the crate gives (`Position::byte`). The crate's own line count is one short in CRLF files:
/// after a CRLF it reports a record as starting at the `\n` of the previous line's terminator.
/// Counts incrementally, for increasing offsets (a smaller offset starts again from the top).
#[derive(Debug, Clone)]
pub struct CsvLineCounter {
    offset: usize,
    line: u64,
}

impl Default for CsvLineCounter {
    fn default() -> Self {
        Self::new()
    }
}

impl CsvLineCounter {
    /// A counter at the start of the file (line 1).
    pub fn new() -> Self {
        Self { offset: 0, line: 1 }
    }

    /// The 1-based line of the record the `csv` crate reports at byte `offset` of `bytes`
    /// (the whole file).
    pub fn line_at(&mut self, bytes: &[u8], offset: usize) -> u64 {
        let offset = offset.min(bytes.len());
        if offset < self.offset {
            *self = Self::new();
        }
        self.line += bytes[self.offset..offset].iter().filter(|&&b| b == b'\n').count() as u64;
        self.offset = offset;
        // A record reported at the '\n' of a CRLF is on the next line.
        self.line + u64::from(bytes.get(offset) == Some(&b'\n'))
    }
}

/// Reads a whole file to a string, tagging errors with the path.
pub fn read_to_string(path: &Path) -> Result<String, IoError> {
    std::fs::read_to_string(path).map_err(|e| IoError::new(path, e))
}

/// `text` without a leading UTF-8 byte order mark (U+FEFF), which some editors write at the
/// start of a text file; it is not part of the content.
pub fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// `s` for an error message: characters a terminal would not show (control characters, a
/// byte order mark, zero-width and other format characters) written as Rust escapes
/// (`\t`, `\u{feff}`); printable characters, quotes and backslashes stay as they are.
pub fn escape_unprintable(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        let esc = c.escape_debug().to_string();
        // `escape_debug` also escapes quotes and backslashes; only keep escapes of characters
        // that would not print.
        if esc.starts_with("\\u{") || c.is_control() {
            out.push_str(&esc);
        } else {
            out.push(c);
        }
    }
    out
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
/// known at compile time. The data directory while it exists ([`crate::embedded::data_dir`]),
/// and where the developer fixtures of `../shared` are looked for.
pub fn repo_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The path of `../shared` next to the repository, if it exists (developer fixtures).
pub fn shared_dir() -> Option<PathBuf> {
    let p = repo_dir().join("..").join("shared");
    p.is_dir().then_some(p)
}

/// Items separated by ", " (seeds in titles and messages: `8, 9`).
pub fn comma_list<T: std::fmt::Display>(items: &[T]) -> String {
    items.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ")
}

/// `x` in Rust's shortest round-trip form, with an exponent when plain digits would run long:
/// `0.5`, `2`, `0.0001`, but `1e-5` and `1e300` (not 300 digits). For values users give
/// (grid points, settings) echoed in tables, messages and CSV; it parses back to `x`.
pub fn short_num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e9).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `x` as Rust prints it (shortest round-trip form), unless that is longer than 20
/// characters: then with an exponent, so that a message echoing a value given as `1e308` or
/// `1e-300` does not show hundreds of digits (`1000000000` and `0.0005` stay as they are,
/// unlike [`short_num`]). It parses back to `x`.
pub fn compact_num(x: f64) -> String {
    let s = format!("{x}");
    if s.len() > 20 {
        format!("{x:e}")
    } else {
        s
    }
}

/// `x` with `decimals` decimals, for tables and figures; a non-zero `x` that would print as
/// zero there gets two significant digits instead (`0.00027`, not `0.00`), and `-0` prints as
/// `0`. Below 1e-12 in magnitude it takes an exponent (`1.0e-300`) rather than hundreds of
/// zeros.
pub fn fixed_or_sig(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    let zero = s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.');
    if x != 0.0 && x.is_finite() && zero {
        if x.abs() < 1e-12 {
            return format!("{x:.1e}");
        }
        let sig = (1 - x.abs().log10().floor() as i32).max(decimals as i32) as usize;
        return format!("{x:.sig$}");
    }
    if zero {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// A key given twice in one object of a JSON document ([`json_duplicate_key`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DuplicateKey {
    /// Its path from the top, as `jobs[0].params.duration`.
    pub path: String,
    /// Line of the second occurrence (1-based).
    pub line: usize,
    /// Column just after it (1-based).
    pub column: usize,
}

/// The first key of a JSON document given twice in one object. serde_json keeps the last of
/// them without a word (TOML refuses them): callers whose input a user writes refuse it with
/// this. `None` also for a document that does not parse (its parse reports that).
pub fn json_duplicate_key(text: &str) -> Option<DuplicateKey> {
    use serde::de::{DeserializeSeed, Error as _, MapAccess, SeqAccess, Visitor};
    use std::cell::RefCell;
    /// Visits every value, recording the path of a key seen twice in `dup`.
    struct Walk<'a> {
        at: String,
        dup: &'a RefCell<Option<String>>,
    }
    impl<'de> DeserializeSeed<'de> for Walk<'_> {
        type Value = ();
        fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
            d.deserialize_any(self)
        }
    }
    impl<'de> Visitor<'de> for Walk<'_> {
        type Value = ();
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a JSON value")
        }
        fn visit_bool<E>(self, _: bool) -> Result<(), E> {
            Ok(())
        }
        fn visit_i64<E>(self, _: i64) -> Result<(), E> {
            Ok(())
        }
        fn visit_u64<E>(self, _: u64) -> Result<(), E> {
            Ok(())
        }
        fn visit_f64<E>(self, _: f64) -> Result<(), E> {
            Ok(())
        }
        fn visit_str<E>(self, _: &str) -> Result<(), E> {
            Ok(())
        }
        fn visit_unit<E>(self) -> Result<(), E> {
            Ok(())
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
            let mut i = 0;
            while seq
                .next_element_seed(Walk {
                    at: format!("{}[{i}]", self.at),
                    dup: self.dup,
                })?
                .is_some()
            {
                i += 1;
            }
            Ok(())
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
            let mut seen = std::collections::HashSet::new();
            while let Some(k) = map.next_key::<String>()? {
                let at = if self.at.is_empty() {
                    k.clone()
                } else {
                    format!("{}.{k}", self.at)
                };
                if !seen.insert(k) {
                    *self.dup.borrow_mut() = Some(at);
                    return Err(A::Error::custom("duplicate key"));
                }
                map.next_value_seed(Walk { at, dup: self.dup })?;
            }
            Ok(())
        }
    }
    let dup = RefCell::new(None);
    let mut de = serde_json::Deserializer::from_str(text);
    let r = Walk {
        at: String::new(),
        dup: &dup,
    }
    .deserialize(&mut de);
    match (r, dup.into_inner()) {
        (Err(e), Some(path)) => Some(DuplicateKey {
            path,
            line: e.line(),
            column: e.column(),
        }),
        // Anything else is the parse's to report.
        _ => None,
    }
}

#[cfg(test)]
mod short_num_tests {
    use super::short_num;

    #[test]
    fn plain_in_the_middle_exponent_at_the_ends_and_round_trip() {
        for (x, want) in [
            (0.0, "0"),
            (0.5, "0.5"),
            (2.0, "2"),
            (0.0001, "0.0001"),
            (123456789.0, "123456789"),
            (1e9, "1e9"),
            (1e-5, "1e-5"),
            (-2.5e-7, "-2.5e-7"),
            (1e300, "1e300"),
            (f64::MAX, "1.7976931348623157e308"),
        ] {
            assert_eq!(short_num(x), want);
            assert_eq!(short_num(x).parse::<f64>().unwrap(), x);
        }
    }
}

#[cfg(test)]
mod target_tests {
    use super::{check_file_targets, write_bytes_atomic};

    #[test]
    fn why_not_a_file_tells_a_directory_from_a_missing_path() {
        let tmp = tempfile::tempdir().unwrap();
        assert_eq!(super::why_not_a_file(tmp.path()), "is a directory, not a file");
        assert_eq!(super::why_not_a_file(&tmp.path().join("gone")), "does not exist");
    }

    #[test]
    fn file_targets_are_refused_where_a_write_would_fail_and_only_there() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        std::fs::create_dir(d.join("dir")).unwrap();
        std::fs::write(d.join("file"), "x").unwrap();
        // Absent, an existing file, and a file in a directory yet to be made: writable.
        let fine = [d.join("new.csv"), d.join("file"), d.join("sub/new.csv")];
        check_file_targets(&fine).unwrap();
        // A directory where the file goes, and a file where its directory goes: refused, the
        // path named, as the write itself would fail.
        for (target, named, what) in [
            (d.join("dir"), d.join("dir"), "exists and is a directory"),
            (
                d.join("file/x.csv"),
                d.join("file"),
                "exists and is not a directory",
            ),
        ] {
            let e = check_file_targets(&[&fine[0], &target]).unwrap_err();
            assert_eq!(e.path, named);
            assert!(e.to_string().contains(what), "{e}");
            assert!(write_bytes_atomic(&target, b"y").is_err());
        }
        // Nothing was written by the checks (the probes are gone).
        assert!(!d.join("new.csv").exists() && !d.join("sub").exists());
        let left: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left.len(), 2, "{left:?}");
        // A directory no file can be created in (procfs refuses even root), found before
        // any work and named with the OS's reason.
        #[cfg(target_os = "linux")]
        {
            let e = check_file_targets(&[std::path::Path::new("/proc/grit-probe/out.csv")]).unwrap_err();
            assert_eq!(e.path, std::path::Path::new("/proc/grit-probe/out.csv"));
            assert!(e.to_string().contains("cannot write into /proc: "), "{e}");
            assert!(!e.to_string().contains(".tmp-probe"), "{e}");
        }
        // A symbolic link to a directory is replaced by a rename, not refused.
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(d.join("dir"), d.join("link")).unwrap();
            check_file_targets(&[d.join("link")]).unwrap();
            write_bytes_atomic(&d.join("link"), b"z").unwrap();
            assert_eq!(std::fs::read(d.join("link")).unwrap(), b"z");
            assert!(d.join("dir").is_dir());
        }
    }
}

#[cfg(test)]
mod format_tests {
    use super::fixed_or_sig;

    #[test]
    fn small_values_keep_two_significant_digits() {
        assert_eq!(fixed_or_sig(-0.0002667166118044406, 2), "-0.00027");
        assert_eq!(fixed_or_sig(0.0012, 2), "0.0012");
        assert_eq!(fixed_or_sig(0.004, 2), "0.0040");
        assert_eq!(fixed_or_sig(0.006, 2), "0.01");
        assert_eq!(fixed_or_sig(5.534, 2), "5.53");
        assert_eq!(fixed_or_sig(-0.0, 2), "0.00");
        assert_eq!(fixed_or_sig(0.0, 3), "0.000");
        assert_eq!(fixed_or_sig(-1.907, 2), "-1.91");
        assert_eq!(fixed_or_sig(0.00011, 3), "0.00011");
        assert_eq!(fixed_or_sig(0.0004, 3), "0.00040");
        assert_eq!(fixed_or_sig(0.0006, 3), "0.001");
        assert_eq!(fixed_or_sig(0.99801, 4), "0.9980");
        assert_eq!(fixed_or_sig(-0.00001, 4), "-0.000010");
        assert_eq!(fixed_or_sig(f64::NAN, 2), "NaN");
        // Ties that round to zero, extremes, no decimals.
        assert_eq!(fixed_or_sig(0.5, 0), "0.50");
        assert_eq!(fixed_or_sig(-0.5, 0), "-0.50");
        assert_eq!(fixed_or_sig(0.005, 2), "0.01");
        assert_eq!(fixed_or_sig(1e-300, 2), "1.0e-300");
        assert_eq!(fixed_or_sig(2.5, 0), "2");
        assert!(fixed_or_sig(1e300, 2).len() < 310);
    }
}
