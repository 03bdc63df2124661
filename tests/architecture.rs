//! ARCHITECTURE.md's module table is the truth: every top-level module of `src/` has a row,
//! and each module's code refers only to the modules its row says it may call.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The top-level modules of the library (`src/X.rs` or `src/X/`), without `main` and `lib`.
fn modules() -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for e in std::fs::read_dir(root().join("src")).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_stem().unwrap().to_string_lossy().into_owned();
        if (p.is_dir() || p.extension().is_some_and(|x| x == "rs")) && name != "main" && name != "lib" {
            out.insert(name);
        }
    }
    out
}

/// The rows of the table: module → the modules it may call (`None`: everything).
fn table() -> BTreeMap<String, Option<BTreeSet<String>>> {
    let text = std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap();
    let start = text
        .find("| module | owns | may call |")
        .expect("the module table");
    let mut rows = BTreeMap::new();
    for line in text[start..].lines().skip(2) {
        if !line.starts_with('|') {
            break;
        }
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let (name, calls) = (cells[1], cells[3]);
        let name = name.trim_matches('`').trim_end_matches('/').to_string();
        let calls = if calls == "everything" || calls.starts_with("the modules' error types") {
            None
        } else {
            // The first path segment of every backticked name (`sumo::worker` → sumo).
            let mut set = BTreeSet::new();
            let mut rest = calls;
            while let Some(a) = rest.find('`') {
                let b = rest[a + 1..].find('`').expect("closed backtick") + a + 1;
                let seg = rest[a + 1..b].split("::").next().unwrap();
                set.insert(seg.trim_end_matches('/').to_string());
                rest = &rest[b + 1..];
            }
            Some(set)
        };
        rows.insert(name, calls);
    }
    rows
}

fn rust_files(p: &Path, out: &mut Vec<PathBuf>) {
    if p.is_dir() {
        for e in std::fs::read_dir(p).unwrap() {
            rust_files(&e.unwrap().path(), out);
        }
    } else if p.extension().is_some_and(|x| x == "rs") {
        out.push(p.to_path_buf());
    }
}

/// The top-level modules module `m`'s code names as `crate::X` (in paths and in `use
/// crate::{X, ...}` lists), outside comments and unit tests.
fn referenced(m: &str, all: &BTreeSet<String>) -> BTreeMap<String, String> {
    let mut files = Vec::new();
    let dir = root().join("src").join(m);
    if dir.is_dir() {
        rust_files(&dir, &mut files);
    }
    let file = root().join("src").join(format!("{m}.rs"));
    if file.exists() {
        files.push(file);
    }
    let mut out = BTreeMap::new();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let code = match text.find("#[cfg(test)]\nmod tests") {
            Some(i) => &text[..i],
            None => &text,
        };
        for (n, line) in code.lines().enumerate() {
            let l = line.trim_start();
            if l.starts_with("//") {
                continue;
            }
            let mut names = Vec::new();
            let mut rest = l;
            while let Some(i) = rest.find("crate::") {
                let after = &rest[i + "crate::".len()..];
                if let Some(list) = after.strip_prefix('{') {
                    // `use crate::{a, b::c, d}`: the first segment of each item.
                    let end = list.find('}').unwrap_or(list.len());
                    names.extend(
                        list[..end]
                            .split(',')
                            .map(|s| s.trim().split("::").next().unwrap().to_string()),
                    );
                } else {
                    let end = after
                        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                        .unwrap_or(after.len());
                    names.push(after[..end].to_string());
                }
                rest = after;
            }
            for x in names {
                if all.contains(&x) && x != m {
                    out.entry(x).or_insert_with(|| {
                        format!("{}:{}", f.strip_prefix(root()).unwrap().display(), n + 1)
                    });
                }
            }
        }
    }
    out
}

#[test]
fn every_module_has_a_row_and_calls_only_what_its_row_allows() {
    let all = modules();
    let rows = table();
    let missing: Vec<&String> = all.iter().filter(|m| !rows.contains_key(*m)).collect();
    assert!(
        missing.is_empty(),
        "modules without a row in ARCHITECTURE.md: {missing:?}"
    );
    let unknown: Vec<&String> = rows.keys().filter(|m| !all.contains(*m)).collect();
    assert!(
        unknown.is_empty(),
        "rows of ARCHITECTURE.md naming no module: {unknown:?}"
    );
    let mut wrong = Vec::new();
    for (m, allowed) in &rows {
        let Some(allowed) = allowed else { continue };
        for (x, at) in referenced(m, &all) {
            if !allowed.contains(&x) {
                wrong.push(format!("{m} calls {x} ({at}), which its row does not list"));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "ARCHITECTURE.md's table is out of date:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_check_sees_a_call_the_table_does_not_list() {
    // `tree` must not call `infer` (the grid search that does lives in `select`); the
    // scanner finds the calls `select` makes, so a regression in `tree` would be seen.
    let all = modules();
    let sel = referenced("select", &all);
    assert!(sel.contains_key("infer") && sel.contains_key("tree"), "{sel:?}");
    assert!(!referenced("tree", &all).contains_key("infer"));
    let rows = table();
    assert!(!rows["tree"].as_ref().unwrap().contains("infer"));
    assert_eq!(rows["util"], Some(BTreeSet::new()), "util may call nothing");
}

#[test]
fn the_modules_calls_have_no_cycle() {
    // `error` wraps every module's error type and the CLI calls everything: both sit outside
    // the pipeline's order.
    let all = modules();
    let graph: BTreeMap<String, Vec<String>> = all
        .iter()
        .filter(|m| *m != "error" && *m != "cli")
        .map(|m| {
            let to = referenced(m, &all)
                .into_keys()
                .filter(|x| x != "error" && x != "cli")
                .collect();
            (m.clone(), to)
        })
        .collect();
    // Depth-first search; a module met again on the current path closes a cycle.
    fn visit(
        m: &str,
        g: &BTreeMap<String, Vec<String>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|p| p == m) {
            let mut c = path[i..].to_vec();
            c.push(m.to_string());
            return Some(c);
        }
        if !done.insert(m.to_string()) {
            return None;
        }
        path.push(m.to_string());
        for x in &g[m] {
            if let Some(c) = visit(x, g, path, done) {
                return Some(c);
            }
        }
        path.pop();
        None
    }
    let mut done = BTreeSet::new();
    for m in graph.keys() {
        let mut path = Vec::new();
        if let Some(c) = visit(m, &graph, &mut path, &mut done) {
            panic!("a cycle of module calls: {}", c.join(" → "));
        }
    }
}
