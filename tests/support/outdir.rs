//! Output-directory helpers for tests of commands that must leave `--out` as it was when
//! they refuse: snapshots of a directory, names, and the refusal message.
#![allow(dead_code)]

use std::path::Path;

/// Every entry under `dir` (relative path; a file's bytes, `None` for a directory), sorted.
pub fn tree(dir: &Path) -> Vec<(String, Option<Vec<u8>>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
            if p.is_dir() {
                stack.push(p);
                out.push((rel, None));
            } else {
                out.push((rel, Some(std::fs::read(&p).unwrap())));
            }
        }
    }
    out.sort();
    out
}

/// The names of the entries directly in `dir`, sorted.
pub fn names_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The file names of `paths`, sorted.
pub fn names_of(paths: &[std::path::PathBuf]) -> Vec<String> {
    let mut v: Vec<String> = paths
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Asserts that `o` failed saying that `path` exists and is a directory, without a panic.
pub fn assert_refused_as_directory(o: &std::process::Output, path: &Path) {
    assert!(!o.status.success(), "{}: accepted", path.display());
    let err = String::from_utf8_lossy(&o.stderr);
    let want = format!(
        "{}: exists and is a directory, where a file is to be written",
        path.display()
    );
    assert!(err.contains(&want), "'{want}' not in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// Makes `taken` a directory holding a file of its own and writes `earlier` (an earlier
/// run's output in the same `--out`), then returns the snapshot of `out` ([`tree`]) that a
/// refusal must leave unchanged.
pub fn take_with_a_directory(out: &Path, taken: &Path, earlier: &str) -> Vec<(String, Option<Vec<u8>>)> {
    std::fs::create_dir_all(taken).unwrap();
    std::fs::write(taken.join("keep.txt"), "mine").unwrap();
    std::fs::write(out.join(earlier), "an earlier run\n").unwrap();
    tree(out)
}
