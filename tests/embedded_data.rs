//! The scenarios and models built into the binary, and the data directory they are read
//! from (`GRIT_DATA_DIR`, the checkout, or a copy in the cache).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use grit_sumo::embedded::{self, EmbeddedError, COMPLETE_MARKER, EMBEDDED_DIRS};
use grit_sumo::scenario::Scenario;

/// Every file under `dir` (recursively) that the build embeds: not hidden, not `*.tmp`.
fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') || name.ends_with(".tmp") {
            continue;
        }
        let p = e.path();
        if p.is_dir() {
            walk(root, &p, out);
        } else {
            let rel = p.strip_prefix(root).unwrap();
            let rel: Vec<String> = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            out.insert(rel.join("/"), std::fs::read(&p).unwrap());
        }
    }
}

fn tree_of(root: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut m = BTreeMap::new();
    for d in EMBEDDED_DIRS {
        walk(root, &root.join(d), &mut m);
    }
    m
}

fn checkout() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn the_binary_embeds_exactly_the_checkouts_scenarios_and_models() {
    let on_disk = tree_of(checkout());
    let embedded: BTreeMap<String, Vec<u8>> = embedded::files()
        .iter()
        .map(|(p, b)| (p.to_string(), b.to_vec()))
        .collect();
    assert_eq!(
        on_disk.keys().collect::<Vec<_>>(),
        embedded.keys().collect::<Vec<_>>()
    );
    assert!(
        on_disk == embedded,
        "some embedded file differs from the checkout's"
    );
    for must in [
        "sumo_nets/roundabout/scenario.toml",
        "sumo_nets/roundabout/roundabout.net.xml",
        "models/roundabout.json",
        "scenarios/heckstrasse.toml",
    ] {
        assert!(embedded.contains_key(must), "{must} is not embedded");
    }
}

#[test]
fn a_copy_in_the_cache_holds_every_file_and_its_scenarios_run() {
    let tmp = tempfile::tempdir().unwrap();
    let gone = tmp.path().join("deleted-checkout");
    let cache = tmp.path().join("cache");
    let dir = embedded::resolve(None, &gone, Some(&cache)).unwrap();
    assert_eq!(dir, cache.join(format!("data-{}", embedded::content_hash())));
    assert!(dir.join(COMPLETE_MARKER).is_file());
    assert!(
        tree_of(&dir) == tree_of(checkout()),
        "the copy differs from the checkout"
    );
    // No temporary directory is left beside the copy.
    let names: Vec<_> = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
    // The copy's scenarios load and their nets build prepared maps.
    let names = Scenario::list_in(&dir).unwrap();
    assert!(names.contains(&"roundabout".to_string()), "{names:?}");
    for name in ["t_junction", "roundabout"] {
        let sc = Scenario::by_name_in(&dir, name).unwrap();
        assert!(sc.dir.starts_with(&dir));
        let pm = grit_sumo::cosim::prepared_map(&sc).unwrap();
        assert!(!pm.map.lanes.is_empty());
    }
    // A complete copy is used as it is (a file edited in it stays edited).
    let edited = dir.join("models").join("roundabout.json");
    std::fs::write(&edited, b"edited").unwrap();
    assert_eq!(embedded::resolve(None, &gone, Some(&cache)).unwrap(), dir);
    assert_eq!(std::fs::read(&edited).unwrap(), b"edited");
}

#[test]
fn a_partial_directory_in_the_cache_is_refused_and_left_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("data-x");
    std::fs::create_dir_all(dir.join("models")).unwrap();
    std::fs::write(dir.join("models").join("mine.json"), b"{}").unwrap();
    let e = embedded::extract_to(&dir).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, EmbeddedError::DataDir { .. }), "{msg}");
    assert!(
        msg.contains(&dir.display().to_string()) && msg.contains(COMPLETE_MARKER),
        "{msg}"
    );
    assert_eq!(
        std::fs::read(dir.join("models").join("mine.json")).unwrap(),
        b"{}"
    );
    assert!(!dir.join("sumo_nets").exists());
}

#[test]
fn the_data_directory_is_the_variable_then_the_checkout_then_the_cache() {
    let tmp = tempfile::tempdir().unwrap();
    let mine = tmp.path().join("mine");
    std::fs::create_dir_all(&mine).unwrap();
    let cache = tmp.path().join("cache");
    // The variable wins over an existing checkout; nothing is extracted.
    assert_eq!(
        embedded::resolve(Some(&mine), checkout(), Some(&cache)).unwrap(),
        mine
    );
    // The checkout, while it has sumo_nets/.
    assert_eq!(
        embedded::resolve(None, checkout(), Some(&cache)).unwrap(),
        checkout()
    );
    assert!(!cache.exists());
    // A variable naming no directory is an error naming it.
    let missing = tmp.path().join("nowhere");
    let msg = embedded::resolve(Some(&missing), checkout(), Some(&cache))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("GRIT_DATA_DIR") && msg.contains("nowhere"), "{msg}");
    // No checkout and no cache: the error says what to set.
    let msg = embedded::resolve(None, &tmp.path().join("gone"), None)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("GRIT_DATA_DIR") && msg.contains("gone"), "{msg}");
}

/// A data directory with one extra scenario, `t_copy` (the T-junction under another name).
fn data_dir_with_a_copy(root: &Path) -> PathBuf {
    let dir = root.join("data");
    embedded::extract_to(&dir).unwrap();
    let from = dir.join("sumo_nets").join("t_junction");
    let to = dir.join("sumo_nets").join("t_copy");
    std::fs::create_dir_all(&to).unwrap();
    for e in std::fs::read_dir(&from).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
    }
    let toml = std::fs::read_to_string(to.join("scenario.toml")).unwrap();
    std::fs::write(
        to.join("scenario.toml"),
        toml.replace("name = \"t_junction\"", "name = \"t_copy\""),
    )
    .unwrap();
    dir
}

#[test]
fn grit_reads_scenarios_from_grit_data_dir() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = data_dir_with_a_copy(tmp.path());
    let out_dir = tmp.path().join("out");
    let run = |data: &Path| {
        Command::new(env!("CARGO_BIN_EXE_grit"))
            .args([
                "simulate",
                "--scenario",
                "atlantis",
                "--seed",
                "1",
                "--duration",
                "5",
                "--out",
            ])
            .arg(&out_dir)
            .env("GRIT_DATA_DIR", data)
            .output()
            .unwrap()
    };
    let o = run(&dir);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("unknown scenario 'atlantis'") && err.contains("t_copy"),
        "{err}"
    );
    // A variable naming no directory: a clear error, nothing written.
    let o = run(&tmp.path().join("nowhere"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("GRIT_DATA_DIR=") && err.contains("not a directory"),
        "{err}"
    );
    assert!(!out_dir.exists());
    // A directory with no scenarios at all: `grit scenarios` warns, naming it.
    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .arg("scenarios")
        .env("GRIT_DATA_DIR", &empty)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("warning: no scenarios in") && err.contains("empty"),
        "{err}"
    );
}

/// `grit scenarios [--json]` with `GRIT_DATA_DIR=dir`.
fn scenarios_in(dir: &std::path::Path, json: bool) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_grit"));
    c.arg("scenarios").env("GRIT_DATA_DIR", dir);
    if json {
        c.arg("--json");
    }
    c.output().unwrap()
}

#[test]
fn grit_scenarios_lists_the_data_directory_and_names_a_broken_file() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = data_dir_with_a_copy(tmp.path());
    let list = |json: bool| scenarios_in(&dir, json);
    let o = list(false);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains(&dir.display().to_string()), "{text}");
    let t_copy = text
        .lines()
        .find(|l| l.starts_with("t_copy "))
        .expect("t_copy listed");
    assert!(
        t_copy.contains("SUMO") && t_copy.contains(" 3 ") && t_copy.contains(" no "),
        "{t_copy}"
    );
    let heck = text.lines().find(|l| l.starts_with("heckstrasse ")).unwrap();
    assert!(heck.contains("inD site"), "{heck}");
    let o = list(true);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = v.as_array().unwrap();
    let names: Vec<&str> = rows.iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "bendplatz",
            "crossroad_marked",
            "crossroad_unmarked",
            "frankenberg",
            "heckstrasse",
            "round",
            "roundabout",
            "t_copy",
            "t_junction"
        ]
    );
    let rb = rows.iter().find(|r| r["name"] == "roundabout").unwrap();
    assert_eq!(rb["goals"], 4);
    assert!(rb["model"].as_str().unwrap().ends_with("models/roundabout.json"));
    assert!(rows.iter().find(|r| r["name"] == "t_copy").unwrap()["model"].is_null());
    // A scenario file that does not parse: listed with its error, the others still listed,
    // and the exit status says so.
    std::fs::write(
        dir.join("sumo_nets").join("t_copy").join("scenario.toml"),
        "name = [",
    )
    .unwrap();
    let o = list(false);
    let text = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    let line = text.lines().find(|l| l.starts_with("t_copy ")).unwrap();
    assert!(
        line.contains("error:") && line.contains("scenario.toml"),
        "{line}"
    );
    assert!(text.lines().any(|l| l.starts_with("t_junction ")), "{text}");
    assert!(err.contains("1 scenario file(s) do not load: t_copy"), "{err}");
}

#[test]
fn grit_scenarios_says_a_default_model_is_broken() {
    // A truncated default model (cosim would refuse it: "not a GRIT model") and one trained
    // for another scenario: both listed as `broken` with their error, the exit status non-zero;
    // the good models still `yes`.
    let tmp = tempfile::tempdir().unwrap();
    let dir = data_dir_with_a_copy(tmp.path());
    let models = dir.join("models");
    let good = std::fs::read(models.join("t_junction.json")).unwrap();
    std::fs::write(models.join("t_junction.json"), &good[..200]).unwrap();
    std::fs::write(models.join("t_copy.json"), &good).unwrap();
    let list = |json: bool| scenarios_in(&dir, json);
    let o = list(false);
    let text = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{text}");
    assert!(!err.contains("panicked"), "{err}");
    let lines: Vec<&str> = text.lines().collect();
    let at = |name: &str| {
        lines
            .iter()
            .position(|l| l.starts_with(&format!("{name} ")))
            .unwrap()
    };
    let t = at("t_junction");
    assert!(lines[t].contains(" broken "), "{text}");
    assert!(
        lines[t + 1].contains("model error:")
            && lines[t + 1].contains("t_junction.json")
            && lines[t + 1].contains("not a GRIT model"),
        "{text}"
    );
    let c = at("t_copy");
    assert!(lines[c].contains(" broken "), "{text}");
    assert!(
        lines[c + 1].contains("trained for scenario 't_junction', not 't_copy'"),
        "{text}"
    );
    assert!(lines[at("roundabout")].contains(" yes "), "{text}");
    assert!(!lines[at("roundabout") + 1].contains("model error"), "{text}");
    assert!(
        err.contains("2 default model(s) do not load or do not fit their scenario: t_copy, t_junction"),
        "{err}"
    );
    let o = list(true);
    assert!(!o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let row = |name: &str| {
        v.as_array()
            .unwrap()
            .iter()
            .find(|r| r["name"] == name)
            .unwrap()
            .clone()
    };
    let tj = row("t_junction");
    assert!(tj["model"].as_str().unwrap().ends_with("models/t_junction.json"));
    assert!(
        tj["model_error"].as_str().unwrap().contains("not a GRIT model"),
        "{tj}"
    );
    assert!(row("roundabout")["model_error"].is_null());
    assert!(row("bendplatz")["model_error"].is_null());
}

#[test]
fn processes_extracting_at_once_all_end_with_one_complete_copy() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cache").join("data-race");
    let results: Vec<_> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..4).map(|_| s.spawn(|| embedded::extract_to(&dir))).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for r in &results {
        assert!(r.is_ok(), "{r:?}");
    }
    assert!(tree_of(&dir) == tree_of(checkout()));
    // The losers' temporary directories are gone.
    let left: Vec<_> = std::fs::read_dir(tmp.path().join("cache"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, [std::ffi::OsString::from("data-race")]);
}
