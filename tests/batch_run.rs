//! End-to-end tests of `grit batch`: determinism across worker counts and shards, resume after
//! a kill, a broken job failing alone, manifest errors naming the file and key, output
//! directories of another manifest refused (by runs and merges).
//!
//! Every SUMO run happens in `grit` child processes, so these tests need no in-process mutex.

#[path = "support/outdir.rs"]
mod outdir;

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant, SystemTime};

const GRIT: &str = env!("CARGO_BIN_EXE_grit");

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/batch")
}

fn grit(args: &[&str]) -> Output {
    Command::new(GRIT)
        .args(args)
        .env("CI", "1")
        .output()
        .expect("grit runs")
}

fn batch(manifest: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "batch",
        manifest.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    grit(&args)
}

/// `grit batch merge DIRS... --out OUT`.
fn batch_merge(dirs: &[&Path], out: &Path) -> Output {
    let mut args = vec!["batch", "merge"];
    args.extend(dirs.iter().map(|d| d.to_str().unwrap()));
    args.extend(["--out", out.to_str().unwrap()]);
    grit(&args)
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "grit failed: {}\nstdout:\n{}\nstderr:\n{}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
        .unwrap()
}

/// Every file under `dir/jobs` except the timings, as relative path → bytes.
fn job_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    for job in std::fs::read_dir(dir.join("jobs")).unwrap() {
        let job = job.unwrap().path();
        for f in std::fs::read_dir(&job).unwrap() {
            let f = f.unwrap().path();
            let name = f.file_name().unwrap().to_string_lossy().into_owned();
            if name == "timing.json" {
                continue;
            }
            let rel = format!("{}/{name}", job.file_name().unwrap().to_string_lossy());
            out.insert(rel, std::fs::read(&f).unwrap());
        }
    }
    out
}

/// Six short jobs: simulate (two derived-seed replicates and two explicit seeds), one eval and
/// one cosim job.
fn small_manifest(dir: &Path) -> PathBuf {
    let p = dir.join("m.toml");
    std::fs::write(
        &p,
        r#"base_seed = 11
[[jobs]]
name = "tj"
kind = "simulate"
scenario = "t_junction"
replicates = 2
[jobs.params]
duration = 20.0

[[jobs]]
name = "dense"
kind = "simulate"
scenario = "t_junction"
seeds = [3, 4]
[jobs.params]
duration = 15.0
density = 1.5

[[jobs]]
name = "ev"
kind = "eval"
scenario = "t_junction"
seeds = [8]
[jobs.params]
duration = 60.0

[[jobs]]
name = "co"
kind = "cosim"
scenario = "t_junction"
seeds = [9]
[jobs.params]
duration = 60.0
every = 4
"#,
    )
    .unwrap();
    p
}

#[test]
fn one_and_two_workers_and_merged_shards_give_identical_results() {
    let tmp = tempfile::tempdir().unwrap();
    let m = small_manifest(tmp.path());
    let one = tmp.path().join("one");
    let two = tmp.path().join("two");
    ok(&batch(&m, &one, &["--workers", "1"]));
    ok(&batch(&m, &two, &["--workers", "2"]));

    let report = std::fs::read(one.join("report.json")).unwrap();
    assert_eq!(
        report,
        std::fs::read(two.join("report.json")).unwrap(),
        "report differs between 1 and 2 workers"
    );
    let report_md = std::fs::read_to_string(one.join("report.md")).unwrap();
    assert_eq!(
        report_md,
        std::fs::read_to_string(two.join("report.md")).unwrap(),
        "report.md differs between 1 and 2 workers"
    );
    // One table row per job, each done with its result.
    let rows: Vec<&str> = report_md
        .lines()
        .filter(|l| l.starts_with("| ") && l.contains(" | done | "))
        .collect();
    assert_eq!(
        rows.len(),
        json(&one.join("report.json"))["done"].as_u64().unwrap() as usize,
        "{report_md}"
    );
    // Each done job's result cell is filled: metrics for the recognition jobs, counts for
    // simulations.
    for r in &rows {
        let kind = r.split(" | ").nth(1).unwrap();
        let ok = match kind {
            "simulate" => r.contains(" tracks, "),
            _ => r.contains("GRIT accuracy ") || r.contains("no vehicle scored"),
        };
        assert!(ok, "{r}");
    }
    let files_one = job_files(&one);
    assert_eq!(
        files_one,
        job_files(&two),
        "job outputs differ between 1 and 2 workers"
    );

    let r: Value = serde_json::from_slice(&report).unwrap();
    assert_eq!(r["done"], 6);
    assert_eq!(r["failed"], 0);
    let ids: Vec<&str> = r["jobs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["id"].as_str().unwrap())
        .collect();
    assert_eq!(
        ids,
        ["co-s9", "dense-s3", "dense-s4", "ev-s8", "tj-r00", "tj-r01"],
        "sorted by id"
    );
    // The eval and cosim jobs scored vehicles: GRIT and GRIT-no-DT metrics in the report.
    for j in &r["jobs"].as_array().unwrap()[..] {
        if ["co-s9", "ev-s8"].contains(&j["id"].as_str().unwrap()) {
            let evals = j["result"]["evals"].as_array().unwrap();
            assert_eq!(evals.len(), 2, "{}", j["id"]);
            assert_eq!(evals[0]["method"], "GRIT");
            assert!(evals[0]["overall"]["n"].as_u64().unwrap() > 0);
        }
    }
    // Different seeds give different recordings (the comparison above is not vacuous).
    let tracks: BTreeSet<&Vec<u8>> = files_one
        .iter()
        .filter(|(k, _)| k.ends_with("_tracks.csv"))
        .map(|(_, v)| v)
        .collect();
    assert_eq!(tracks.len(), 4, "four distinct recordings");
    // Each result.json lists its files with their hashes, matching what is on disk.
    for j in r["jobs"].as_array().unwrap() {
        let id = j["id"].as_str().unwrap();
        for (name, hash) in j["result"]["files"].as_object().unwrap() {
            let bytes = &files_one[&format!("{id}/{name}")];
            assert_eq!(hash.as_str().unwrap(), grit_sumo::util::sha256_hex(bytes));
        }
        assert!(
            j["result"]["summary"].get("wall_s").is_none(),
            "no timings in the report"
        );
    }
    // The explicit seeds are the recording ids; derived seeds are not the replicate numbers.
    assert!(files_one.contains_key("dense-s3/03_tracks.csv"));
    assert!(files_one.contains_key("ev-s8/metrics.csv"));
    assert!(files_one.contains_key("co-s9/samples_grit.csv"));
    let tj_seed = r["jobs"][4]["seed"].as_u64().unwrap();
    assert_eq!(tj_seed, grit_sumo::batch::derive_seed(11, "t_junction", 0, 0));

    // Two shards, merged, equal the unsharded run.
    let s0 = tmp.path().join("s0");
    let s1 = tmp.path().join("s1");
    ok(&batch(&m, &s0, &["--shard", "0/2", "--workers", "1"]));
    ok(&batch(&m, &s1, &["--shard", "1/2", "--workers", "1"]));
    let r0 = json(&s0.join("report.json"));
    let idx0: Vec<u64> = r0["jobs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["index"].as_u64().unwrap())
        .collect();
    assert_eq!(
        idx0.iter().copied().collect::<BTreeSet<_>>(),
        BTreeSet::from([0, 2, 4])
    );
    assert_eq!(r0["shard"], "0/2");
    let merged = tmp.path().join("merged");
    ok(&batch_merge(&[&s0, &s1], &merged));
    assert_eq!(
        String::from_utf8(std::fs::read(merged.join("report.json")).unwrap()).unwrap(),
        String::from_utf8(report.clone()).unwrap(),
        "merged shards' report differs from the unsharded one"
    );
    assert_eq!(
        std::fs::read_to_string(merged.join("report.md")).unwrap(),
        report_md,
        "merged shards' report.md differs from the unsharded one"
    );
    assert_eq!(job_files(&merged), files_one);

    // A merge of one shard alone reports the other shard's jobs as missing, and fails.
    let partial = tmp.path().join("partial");
    let o = batch_merge(&[&s0], &partial);
    assert!(!o.status.success());
    assert_eq!(json(&partial.join("report.json"))["missing"], 3);
}

#[test]
fn merge_refuses_shards_of_different_manifests() {
    let tmp = tempfile::tempdir().unwrap();
    let a = tmp.path().join("a.toml");
    let b = tmp.path().join("b.toml");
    let job = |seed: u32| {
        format!("[[jobs]]\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [{seed}]\n[jobs.params]\nduration = 2.0\n")
    };
    std::fs::write(&a, job(1)).unwrap();
    std::fs::write(&b, job(2)).unwrap();
    ok(&batch(&a, &tmp.path().join("oa"), &[]));
    ok(&batch(&b, &tmp.path().join("ob"), &[]));
    let o = batch_merge(
        &[&tmp.path().join("oa"), &tmp.path().join("ob")],
        &tmp.path().join("m"),
    );
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("different manifests") && err.contains("jobs.json"),
        "{err}"
    );
}

/// Makes `out` look like a run of `m` in which the jobs `ids` finished: `jobs.json` and a
/// `result.json` matching each job's spec (so a run of `m` skips them), without running SUMO.
fn fake_finished(m: &grit_sumo::batch::Manifest, out: &Path, ids: &[&str]) {
    std::fs::create_dir_all(out).unwrap();
    let jobs = serde_json::to_string_pretty(&m.jobs).unwrap() + "\n";
    std::fs::write(out.join("jobs.json"), jobs).unwrap();
    for spec in m.jobs.iter().filter(|j| ids.contains(&j.id.as_str())) {
        let dir = out.join("jobs").join(&spec.id);
        std::fs::create_dir_all(&dir).unwrap();
        let r = grit_sumo::batch::JobResult {
            id: spec.id.clone(),
            spec_hash: spec.spec_hash(),
            result: serde_json::json!({ "summary": { "tracks": 1 } }),
        };
        std::fs::write(dir.join("result.json"), serde_json::to_string(&r).unwrap()).unwrap();
    }
}

/// A one-entry simulate manifest `name` with these seeds and duration, written to `path`.
fn seeds_manifest(path: &Path, name: &str, seeds: &str, duration: f64) -> grit_sumo::batch::Manifest {
    std::fs::write(
        path,
        format!(
            "[[jobs]]\nname = \"{name}\"\nkind = \"simulate\"\nscenario = \"t_junction\"\n\
             seeds = [{seeds}]\n[jobs.params]\nduration = {duration:?}\n"
        ),
    )
    .unwrap();
    grit_sumo::batch::Manifest::load(path).unwrap()
}

/// Every file under `dir`, as relative path → bytes.
fn tree(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.insert(
                    p.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                );
            }
        }
    }
    out
}

#[test]
fn an_out_dir_of_another_manifest_is_refused_before_anything_is_written() {
    // No job runs here: every refused command fails before starting one, and the one run that
    // passes finds its only job finished.
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let a = seeds_manifest(&t.join("a.toml"), "a", "1, 2, 3, 4, 5", 2.0);
    let b_path = t.join("b.toml");
    let b = seeds_manifest(&b_path, "b", "1", 2.0);
    let out = t.join("out");
    fake_finished(&a, &out, &["a-s1", "a-s2", "a-s3", "a-s4", "a-s5"]);
    // b's own job is finished too, so that once the directory is b's the run needs no SUMO.
    fake_finished(&b, &t.join("ob"), &["b-s1"]);
    let before = tree(&out);

    // A refused command fails with `want` in its message, without a panic, and leaves the
    // directory as it was.
    let refused = |o: std::process::Output, want: String, what: &str| {
        assert!(!o.status.success(), "{what} was accepted");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(&want), "{err}\nwanted: {want}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(tree(&out), before, "{what} wrote into {}", out.display());
    };
    refused(
        batch(&b_path, &out, &[]),
        format!(
            "{}: holds the outputs of another manifest (jobs a-s1, a-s2, a-s3 and 2 more are not in \
             {}); use a fresh --out directory, or remove those job directories from {}",
            out.display(),
            b_path.display(),
            out.join("jobs").display()
        ),
        "a run into a directory of another manifest",
    );

    // Merging b's outputs into a's directory is refused the same way.
    let ob = t.join("ob");
    refused(
        batch_merge(&[&ob], &out),
        format!(
            "{}: holds the outputs of another manifest (jobs a-s1, a-s2, a-s3 and 2 more are not in \
             {}); use a fresh --out directory",
            out.display(),
            ob.join("jobs.json").display()
        ),
        "a merge into another manifest's directory",
    );

    // With one foreign job directory left, it is named alone.
    for id in ["a-s1", "a-s2", "a-s3", "a-s4"] {
        std::fs::remove_dir_all(out.join("jobs").join(id)).unwrap();
    }
    let o = batch(&b_path, &out, &[]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("(job a-s5 is not in "), "{err}");
    // Once those directories are removed, the directory is usable (a's old jobs.json aside).
    std::fs::remove_dir_all(out.join("jobs").join("a-s5")).unwrap();
    ok(&batch_merge(&[&ob], &out));
    ok(&batch(&b_path, &out, &[]));
    let s = json(&out.join("summary.json"));
    assert_eq!((s["skipped"].as_u64(), s["done"].as_u64()), (Some(1), Some(0)));
    assert_eq!(json(&out.join("jobs.json")), json(&ob.join("jobs.json")));
}

#[test]
fn the_same_manifest_its_shards_and_a_grown_or_changed_manifest_still_run() {
    use grit_sumo::batch::{run_batch, BatchError, RunOptions};
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let out = t.join("out");
    let a = seeds_manifest(&t.join("a.toml"), "a", "1, 2, 3, 4", 2.0);
    fake_finished(&a, &out, &["a-s1", "a-s2", "a-s3", "a-s4"]);
    // A worker that cannot start: a job that would run fails at once (no SUMO), so the summary
    // says which jobs a run would have run.
    let opts = |shard: Option<&str>| RunOptions {
        workers: 1,
        shard: shard.map(|s| s.parse().unwrap()),
        out: out.clone(),
        exe: t.join("no-such-grit"),
        progress: false,
    };
    let ids = |s: &grit_sumo::batch::RunSummary, status: &str| -> Vec<String> {
        s.per_job
            .iter()
            .filter(|j| j.status == status)
            .map(|j| j.id.clone())
            .collect()
    };
    // Resume: everything is finished.
    let s = run_batch(&a, &opts(None)).unwrap();
    assert_eq!((s.skipped, s.done, s.failed), (4, 0, 0));
    // No job ran: no time in jobs, a positive zero that prints as "0.00 s", not "-0.00 s",
    // also for a shard without jobs (an empty sum).
    let no_time_in_jobs = |s: &grit_sumo::batch::RunSummary| {
        assert!(
            s.job_wall_s == 0.0 && s.job_wall_s.is_sign_positive(),
            "{}",
            s.job_wall_s
        );
        let text = s.to_text();
        assert!(text.contains(" wall, 0.00 s in jobs (0 workers)"), "{text}");
    };
    no_time_in_jobs(&s);
    let s = run_batch(&a, &opts(Some("4/5"))).unwrap();
    assert!(s.jobs == 0 && s.per_job.is_empty(), "{s:?}");
    no_time_in_jobs(&s);
    // A file where a killed run's scratch directory would be: named, and nothing runs.
    std::fs::write(out.join(grit_sumo::batch::SCRATCH_DIR), "").unwrap();
    let e = run_batch(&a, &opts(None)).unwrap_err().to_string();
    assert!(
        e.contains(&out.join(grit_sumo::batch::SCRATCH_DIR).display().to_string()),
        "{e}"
    );
    std::fs::remove_file(out.join(grit_sumo::batch::SCRATCH_DIR)).unwrap();
    // A shard of the same manifest (its jobs.json lists every job).
    let s = run_batch(&a, &opts(Some("1/2"))).unwrap();
    assert_eq!(ids(&s, "skipped"), ["a-s2", "a-s4"]);
    // A manifest that adds a job: only the new one runs.
    let grown = seeds_manifest(&t.join("grown.toml"), "a", "1, 2, 3, 4, 5", 2.0);
    let s = run_batch(&grown, &opts(None)).unwrap();
    assert_eq!(ids(&s, "failed"), ["a-s5"]);
    assert_eq!(s.skipped, 4);
    // The time in jobs is the failed job's own (the skipped ones took none).
    let per_job: f64 = s.per_job.iter().map(|j| j.wall_s).sum();
    assert!(
        s.job_wall_s > 0.0 && s.job_wall_s == per_job,
        "{} vs {per_job}",
        s.job_wall_s
    );
    // The same ids with other parameters: every job runs again.
    let changed = seeds_manifest(&t.join("changed.toml"), "a", "1, 2, 3, 4, 5", 3.0);
    let s = run_batch(&changed, &opts(None)).unwrap();
    assert_eq!((s.skipped, s.failed), (0, 5));
    assert_eq!(
        json(&out.join("jobs.json")),
        serde_json::to_value(&changed.jobs).unwrap()
    );

    // A manifest without some of the directory's jobs is another manifest: refused, unchanged.
    let before = tree(&out);
    let fewer = seeds_manifest(&t.join("fewer.toml"), "a", "1, 2", 3.0);
    // While another run holds the directory, that is what is said (the lock is taken before
    // the job directories are looked at), for a run and for a merge into it.
    {
        let held = std::fs::File::open(out.join(grit_sumo::batch::LOCK_FILE)).unwrap();
        held.try_lock().expect("locks on this file system");
        match run_batch(&fewer, &opts(None)) {
            Err(BatchError::Busy(d)) => assert_eq!(d, out),
            other => panic!("expected Busy, got {other:?}"),
        }
        match grit_sumo::batch::merge(std::slice::from_ref(&out), &out) {
            Err(BatchError::Busy(d)) => assert_eq!(d, out),
            other => panic!("expected Busy, got {other:?}"),
        }
    }
    assert_eq!(tree(&out), before);
    match run_batch(&fewer, &opts(None)) {
        Err(BatchError::ForeignJobs {
            dir,
            foreign,
            manifest,
        }) => {
            assert_eq!(dir, out);
            assert_eq!(foreign, ["a-s3", "a-s4", "a-s5"]);
            assert_eq!(manifest, t.join("fewer.toml"));
        }
        other => panic!("expected ForeignJobs, got {other:?}"),
    }
    assert_eq!(tree(&out), before);

    // Shards of one manifest merge into one of the shard directories.
    let (s0, s1) = (t.join("s0"), t.join("s1"));
    fake_finished(&a, &s0, &["a-s1", "a-s3"]);
    fake_finished(&a, &s1, &["a-s2", "a-s4"]);
    // A job directory with neither a result nor a failure (a run killed mid-job) is partial;
    // finished job directories and absent ones are not.
    std::fs::create_dir_all(s1.join("jobs/a-s1")).unwrap();
    std::fs::write(s1.join("jobs/a-s1/tracks.csv"), "half").unwrap();
    let m = grit_sumo::batch::merge(&[s0.clone(), s1.clone()], &s0).unwrap();
    assert_eq!((m.done, m.missing), (4, 0));
    assert_eq!(m.partial, [s1.join("jobs/a-s1")]);
}

#[test]
fn merge_names_a_malformed_jobs_json_and_unusable_result_files() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let a = seeds_manifest(&t.join("a.toml"), "a", "1, 2, 3, 4", 2.0);
    let (s0, s1) = (t.join("s0"), t.join("s1"));
    let merge = |out: &str| batch_merge(&[&s0, &s1], &t.join(out));
    // A malformed jobs.json, in the first shard or another: malformed, with line and column,
    // not "different manifests"; nothing is merged.
    for (bad, text) in [(&s1, "{"), (&s0, "[\n  {\"id\": 1,\n"), (&s1, "")] {
        fake_finished(&a, &s0, &["a-s1", "a-s3"]);
        fake_finished(&a, &s1, &["a-s2", "a-s4"]);
        std::fs::write(bad.join("jobs.json"), text).unwrap();
        let o = merge("m-jobs");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        let want = if text.is_empty() {
            format!("{}: empty file", bad.join("jobs.json").display())
        } else {
            format!("{}: malformed JSON: ", bad.join("jobs.json").display())
        };
        assert!(err.contains(&want), "{err}");
        assert!(
            text.is_empty() || err.contains(" line ") && err.contains(" column "),
            "{err}"
        );
        assert!(!err.contains("different manifests"), "{err}");
        assert!(!t.join("m-jobs").exists());
    }
    // Unusable result.json files: empty, malformed, another job's. Each is named; the jobs
    // they leave not done count as missing (exit status 1), one done in the other shard is not.
    fake_finished(&a, &s0, &["a-s1", "a-s3"]);
    fake_finished(&a, &s1, &["a-s2", "a-s4"]);
    let result = |d: &Path, id: &str| d.join("jobs").join(id).join("result.json");
    std::fs::write(result(&s1, "a-s2"), "").unwrap();
    std::fs::write(result(&s1, "a-s4"), "{\"id\": \"a-s4\",").unwrap();
    std::fs::create_dir_all(result(&s1, "a-s1").parent().unwrap()).unwrap();
    std::fs::copy(result(&s0, "a-s3"), result(&s1, "a-s1")).unwrap();
    let o = merge("m-res");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    for (file, what, end) in [
        (
            result(&s1, "a-s1"),
            "a-s1: is the result of job 'a-s3', not 'a-s1'",
            "(done in another directory)",
        ),
        (result(&s1, "a-s2"), "a-s2: empty file", "(counted as missing;"),
        (
            result(&s1, "a-s4"),
            "a-s4: malformed JSON: ",
            "(counted as missing;",
        ),
    ] {
        let line = err
            .lines()
            .find(|l| {
                l.starts_with(&format!(
                    "warning: {}: unusable result of job {what}",
                    file.display()
                ))
            })
            .unwrap_or_else(|| panic!("no warning for {}: {err}", file.display()));
        assert!(line.contains(end), "{line}");
    }
    assert!(err.contains("line 1 column"), "{err}");
    let summary = json(&t.join("m-res").join("summary.json"));
    assert_eq!(
        (summary["done"].as_u64(), summary["missing"].as_u64()),
        (Some(2), Some(2))
    );
    let listed: Vec<&str> = summary["unreadable"]
        .as_array()
        .unwrap()
        .iter()
        .map(|u| u["job"].as_str().unwrap())
        .collect();
    assert_eq!(listed, ["a-s1", "a-s2", "a-s4"]);
}

#[cfg(unix)]
#[test]
fn merge_refuses_a_link_to_a_directory_in_a_job_directory() {
    // A link to a directory above the job's was followed, copying the directory into itself
    // until the path grew too long.
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let a = seeds_manifest(&t.join("a.toml"), "a", "1, 2", 2.0);
    let (s0, s1) = (t.join("s0"), t.join("s1"));
    fake_finished(&a, &s0, &["a-s1"]);
    fake_finished(&a, &s1, &["a-s2"]);
    let link = s0.join("jobs").join("a-s1").join("up");
    std::os::unix::fs::symlink("..", &link).unwrap();
    let out = t.join("m");
    let o = batch_merge(&[&s0, &s1], &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains(&format!("{}: a symbolic link to a directory", link.display())),
        "{err}"
    );
    assert!(!out.join("jobs").join("a-s1").join("up").exists());
}

fn mtime(p: &Path) -> SystemTime {
    std::fs::metadata(p).unwrap().modified().unwrap()
}

#[cfg(unix)]
#[test]
fn killed_batch_resumes_with_only_the_missing_jobs() {
    use std::os::unix::process::CommandExt;
    let tmp = tempfile::tempdir().unwrap();
    let m = tmp.path().join("m.toml");
    std::fs::write(
        &m,
        "[[jobs]]\nname = \"k\"\nkind = \"simulate\"\nscenario = \"t_junction\"\nreplicates = 6\n[jobs.params]\nduration = 150.0\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    // The system's temporary directory, as the batch sees it.
    let sys_tmp = tmp.path().join("sys-tmp");
    std::fs::create_dir(&sys_tmp).unwrap();
    let mut child = Command::new(GRIT)
        .args([
            "batch",
            m.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--workers",
            "1",
        ])
        .env("CI", "1")
        .env("TMPDIR", &sys_tmp)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .process_group(0)
        .spawn()
        .unwrap();
    let ids: Vec<String> = (0..6).map(|r| format!("k-r{r:02}")).collect();
    let result = |id: &str| out.join("jobs").join(id).join("result.json");
    let t0 = Instant::now();
    while !ids.iter().any(|id| result(id).exists()) {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no job finished within 120 s"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the batch ended before it could be killed"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    // Kill the whole process group: the batch and its worker child.
    let st = Command::new("kill")
        .args(["-KILL", "--", &format!("-{}", child.id())])
        .status()
        .unwrap();
    assert!(st.success());
    let _ = child.wait();
    let finished: BTreeSet<String> = ids.iter().filter(|id| result(id).exists()).cloned().collect();
    assert!(!finished.is_empty());
    assert!(
        finished.len() < ids.len(),
        "every job finished before the kill; the test proves nothing"
    );
    let before: BTreeMap<String, SystemTime> = finished
        .iter()
        .map(|id| (id.clone(), mtime(&result(id))))
        .collect();
    assert!(
        !out.join("summary.json").exists(),
        "the killed run must not have written its summary"
    );
    // The killed workers' temporary files are in the output directory's scratch directory
    // (which the next run sweeps), not in the system's temporary directory.
    assert!(out.join(".scratch").is_dir());
    assert_eq!(outdir::names_in(&sys_tmp), Vec::<String>::new());

    std::thread::sleep(Duration::from_millis(50));
    ok(&batch(&m, &out, &["--workers", "2"]));
    let s = json(&out.join("summary.json"));
    let status_of = |st: &str| -> BTreeSet<String> {
        s["per_job"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|j| j["status"] == st)
            .map(|j| j["id"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(status_of("skipped"), finished, "the finished jobs are skipped");
    let rest: BTreeSet<String> = ids.iter().filter(|id| !finished.contains(*id)).cloned().collect();
    assert_eq!(status_of("done"), rest, "only the missing jobs run");
    for (id, t) in &before {
        assert_eq!(mtime(&result(id)), *t, "{id} was rewritten");
    }
    assert_eq!(json(&out.join("report.json"))["done"], 6);
    assert!(
        !out.join(".scratch").exists(),
        "the rerun leaves no scratch directory"
    );

    // A third run does nothing.
    ok(&batch(&m, &out, &[]));
    let s = json(&out.join("summary.json"));
    assert_eq!((s["done"].as_u64(), s["skipped"].as_u64()), (Some(0), Some(6)));
}

#[test]
fn a_broken_scenario_fails_alone_and_is_retried() {
    let tmp = tempfile::tempdir().unwrap();
    let m = tmp.path().join("m.toml");
    let broken = data_dir().join("broken/scenario.toml");
    std::fs::write(
        &m,
        format!(
            "[[jobs]]\nname = \"good\"\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [1, 2]\n\
             [jobs.params]\nduration = 10.0\n\n[[jobs]]\nname = \"bad\"\nkind = \"simulate\"\n\
             scenario_file = {:?}\nseeds = [1]\n",
            broken.to_str().unwrap()
        ),
    )
    .unwrap();
    let out = tmp.path().join("out");
    let o = batch(&m, &out, &["--workers", "2"]);
    assert!(!o.status.success(), "a failed job makes the exit status non-zero");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("2 done") && stdout.contains("1 failed"),
        "{stdout}"
    );
    assert!(
        stdout.contains("FAILED bad-s1") && stdout.contains("broken.net.xml"),
        "{stdout}"
    );
    let r = json(&out.join("report.json"));
    assert_eq!((r["done"].as_u64(), r["failed"].as_u64()), (Some(2), Some(1)));
    let bad = r["jobs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|j| j["id"] == "bad-s1")
        .unwrap();
    assert_eq!(bad["status"], "failed");
    let err = bad["error"].as_str().unwrap();
    assert!(
        err.contains("broken.net.xml") && err.contains("malformed XML"),
        "{err}"
    );
    // A net that does not load is the job's business (validation leaves it to the job), and
    // its error names the scenario file the job came from.
    assert!(
        err.contains(&format!("scenario 'broken_net' ({})", broken.display())),
        "{err}"
    );
    // The markdown report gives the failed job's error in its row.
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let row = md
        .lines()
        .find(|l| l.starts_with("| bad-s1 |"))
        .expect("a row for bad-s1");
    assert!(
        row.contains("| failed |") && row.contains("broken.net.xml"),
        "{row}"
    );
    let f = json(&out.join("jobs/bad-s1/failure.json"));
    assert_eq!(f["exit_code"], 1);
    assert!(f["stderr_tail"]
        .as_str()
        .unwrap()
        .contains("grit worker: running batch.job"));
    // Nothing in it depends on the output directory: a failed job's record is the same in
    // every --out and in merged shards.
    let text = std::fs::read_to_string(out.join("jobs/bad-s1/failure.json")).unwrap();
    assert!(!text.contains(out.to_str().unwrap()), "{text}");
    assert!(!out.join("jobs/bad-s1/result.json").exists());
    for id in ["good-s1", "good-s2"] {
        assert!(out.join("jobs").join(id).join("result.json").exists());
    }
    // A rerun retries the failed job only.
    let o = batch(&m, &out, &[]);
    assert!(!o.status.success());
    let s = json(&out.join("summary.json"));
    assert_eq!(
        (s["skipped"].as_u64(), s["failed"].as_u64(), s["done"].as_u64()),
        (Some(2), Some(1), Some(0))
    );
}

/// Runs `grit batch` on a manifest text and returns its stderr (the run must fail).
fn manifest_error(text: &str) -> (String, String) {
    let tmp = tempfile::tempdir().unwrap();
    let m = tmp.path().join("bad.toml");
    std::fs::write(&m, text).unwrap();
    let o = batch(&m, &tmp.path().join("out"), &[]);
    assert!(!o.status.success(), "manifest accepted:\n{text}");
    assert!(!tmp.path().join("out").exists(), "nothing runs on a bad manifest");
    (
        String::from_utf8_lossy(&o.stderr).into_owned(),
        m.display().to_string(),
    )
}

#[test]
fn manifest_errors_name_the_file_and_key() {
    let job = "[[jobs]]\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [1]\n";
    let real_eval = "[[jobs]]\nkind = \"eval\"\nscenario = \"heckstrasse\"\nseeds = [31]\n";
    let other_model = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models/roundabout.json")
        .to_str()
        .unwrap()
        .to_string();
    let cases = [
        (
            job.replace("simulate", "teleport"),
            "jobs[0].kind",
            "unknown kind 'teleport'",
        ),
        (
            job.replace("t_junction", "atlantis"),
            "jobs[0].scenario",
            "unknown scenario 'atlantis'",
        ),
        (format!("{job}{job}speed = 3\n"), "jobs[1].speed", "unknown field"),
        (
            format!("{job}[jobs.params]\nwarp = 9\n"),
            "jobs[0].params.warp",
            "unknown field `warp`",
        ),
        (
            format!("{job}[jobs.params]\nsigma = \"high\"\n"),
            "jobs[0].params.sigma",
            "invalid type",
        ),
        (
            format!("{job}[jobs.params]\ndensity = -1.0\n"),
            "jobs[0].params.density",
            "outside",
        ),
        (
            format!("{job}[jobs.params]\ndensity = 0.0\n"),
            "jobs[0].params.density",
            "density must be > 0, got 0",
        ),
        (
            format!("{job}[jobs.params]\nduration = 10.01\n"),
            "jobs[0].params.duration",
            "duration 10.01 s is not a whole number of 0.04 s steps (a recording has one frame per step): use 10 or 10.04 s",
        ),
        (
            job.replace("seeds = [1]", "seeds = [1]\nreplicates = 2"),
            "jobs[0].replicates",
            "not both",
        ),
        (
            job.replace("seeds = [1]", "seeds = [1, 1]"),
            "jobs[0].seeds",
            "also produced by",
        ),
        (
            job.replace("seeds = [1]", "replicates = 100000000"),
            "jobs[0].replicates",
            "more than 10000",
        ),
        (
            job.replace("seeds = [1]", "seeds = [3000000000]"),
            "jobs[0].seeds",
            "SUMO takes seeds up to 2147483647",
        ),
        (
            "base_seed = \"x\"\n".to_string() + job,
            "base_seed",
            "invalid type",
        ),
        (
            "[[jobs]]\nscenario = \"t_junction\"\nseeds = [1]\n".to_string(),
            "jobs[0]",
            "missing field `kind`",
        ),
        (
            format!("{job}[jobs.params]\nper_arm = {{ nowhere = 100.0 }}\n"),
            "jobs[0].params.per_arm.nowhere",
            "unknown arm 'nowhere' (arms: west, east, south)",
        ),
        (
            format!("{job}[jobs.params]\nper_arm = {{ east = 10.0, west = 1e9 }}\n"),
            "jobs[0].params.per_arm.west",
            "1000000000 vehicles per hour is outside [0, 100000]",
        ),
        (
            format!("{job}[jobs.params]\nper_arm = {{ west = 1.0, west = 2.0 }}\n"),
            "jobs[0].params.per_arm",
            "duplicate key",
        ),
        (
            format!("{job}[jobs.params]\ngoal_shares = [0.0, 0.0, 0.0]\n"),
            "jobs[0].params.goal_shares",
            "all 0",
        ),
        (
            format!("{job}[jobs.params]\nduration = 400000.0\n"),
            "jobs[0].params",
            "limit of 100000 vehicles per run",
        ),
        (
            job.replace("t_junction", "heckstrasse"),
            "jobs[0].scenario",
            "kind 'simulate' runs SUMO, but 'heckstrasse' is a real inD/rounD site",
        ),
        (
            job.replace("simulate", "cosim")
                .replace("t_junction", "heckstrasse"),
            "jobs[0].scenario",
            "kind 'cosim' runs SUMO, but 'heckstrasse' is a real inD/rounD site",
        ),
        // A real site's eval jobs: its recordings come from `data`, and a seed is the id of
        // one of them (derived seeds never are).
        (
            real_eval.to_string(),
            "jobs[0].params.data",
            "missing: 'heckstrasse' is a real inD site: give data = \"DIR\"",
        ),
        (
            real_eval.replace("seeds = [31]", "seeds = [31, 7]"),
            "jobs[0].seeds",
            "7 is not a recording of the real site 'heckstrasse' (its recordings: 30, 31, 32)",
        ),
        (
            real_eval.replace("seeds = [31]", "replicates = 2"),
            "jobs[0].replicates",
            "'heckstrasse' is a real site: give seeds = [..], ids of its recordings (30, 31, 32)",
        ),
        // `data` is a real site's; a SUMO scenario's eval job would ignore it.
        (
            "[[jobs]]\nkind = \"eval\"\nscenario = \"t_junction\"\nseeds = [1]\n\
             [jobs.params]\ndata = \"fake\"\n"
                .to_string(),
            "jobs[0].params.data",
            "is for real-site scenarios (your inD/rounD copy); SUMO scenario 't_junction' simulates",
        ),
        // A model of another scenario, refused as each kind's run would.
        (
            format!(
                "{job}[[jobs]]\nkind = \"cosim\"\nscenario = \"t_junction\"\nseeds = [1]\n\
                 [jobs.params]\nmodel = {other_model:?}\n"
            ),
            "jobs[1].params.model",
            "roundabout.json: trained for scenario \"roundabout\", not \"t_junction\"",
        ),
        (
            format!(
                "[[jobs]]\nkind = \"eval\"\nscenario = \"t_junction\"\nseeds = [1]\n\
                 [jobs.params]\nmodel = {other_model:?}\n"
            ),
            "jobs[0].params.model",
            "roundabout.json: the model was trained for scenario 'roundabout', not 't_junction'",
        ),
        (
            format!(
                "[[jobs]]\nkind = \"stress\"\nscenario = \"t_junction\"\nseeds = [1]\n\
                 [jobs.params]\nsweep = [\"density=1\"]\nmodel = {:?}\n",
                data_dir().join("broken/scenario.toml").to_str().unwrap()
            ),
            "jobs[0].params.model",
            "broken/scenario.toml: not a GRIT model",
        ),
        // A stress grid's duration is every setting's: named as the duration, no setting's.
        (
            "[[jobs]]\nkind = \"stress\"\nscenario = \"t_junction\"\nseeds = [1]\n\
             [jobs.params]\nsweep = [\"density=1,2\"]\nduration = 10.01\n"
                .to_string(),
            "jobs[0].params.duration: duration 10.01 s",
            "is not a whole number of 0.04 s steps",
        ),
        // A setting whose run would be refused is named, as `grit stress` names it.
        (
            "[[jobs]]\nkind = \"stress\"\nscenario = \"t_junction\"\nseeds = [1]\n\
             [jobs.params]\nsweep = [\"density=1,1000\"]\nduration = 3000.0\n"
                .to_string(),
            "jobs[0].params: setting density=1000,sigma=0.5,speed_dev=0.1",
            "the demand asks for about",
        ),
    ];
    for (text, key, what) in cases {
        let (err, file) = manifest_error(&text);
        assert!(err.contains(&file), "error does not name the file {file}: {err}");
        assert!(
            err.contains(&format!(": {key}")),
            "error does not name the key {key}: {err}"
        );
        assert!(err.contains(what), "error does not say '{what}': {err}");
    }
    // A missing manifest names its path too.
    let o = grit(&["batch", "/nonexistent/m.toml", "--out", "/tmp/never"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/m.toml"));
}

#[test]
fn the_ci_manifest_is_valid() {
    let m = grit_sumo::batch::Manifest::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("batch/ci.toml"))
        .unwrap();
    assert!((2..=8).contains(&m.jobs.len()), "{} jobs", m.jobs.len());
    let kinds: BTreeSet<_> = m.jobs.iter().map(|j| j.kind).collect();
    assert_eq!(kinds.len(), 4, "every kind is exercised in CI: {kinds:?}");
    let ids: BTreeSet<_> = m.jobs.iter().map(|j| j.id.clone()).collect();
    assert_eq!(ids.len(), m.jobs.len());
}

/// The t_junction scenario file's text with its net named by absolute path, to be written
/// anywhere.
fn t_junction_scenario_text() -> String {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("sumo_nets/t_junction");
    std::fs::read_to_string(src.join("scenario.toml"))
        .unwrap()
        .replace(
            "net = \"t_junction.net.xml\"",
            &format!("net = {:?}", src.join("t_junction.net.xml").to_str().unwrap()),
        )
}

#[test]
fn scenario_files_are_validated_with_the_manifest() {
    // A scenario file's name becomes part of file names, and its [source.sim] settings drive
    // every run: both are checked when the manifest is, naming the manifest, the job's key
    // and the scenario file with its key.
    let text = t_junction_scenario_text();
    let cases = [
        (
            "name = \"t_junction\"",
            "name = \"../../etc\"",
            "name '../../etc'",
        ),
        (
            "step_length = 0.04",
            "step_length = 1e9",
            "source.sim.step_length",
        ),
        (
            "duration = 300.0",
            "duration = 300.01",
            "source.sim.duration: duration 300.01 s is not a whole number of 0.04 s steps",
        ),
    ];
    for (from, to, what) in cases {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("scenario.toml");
        std::fs::write(&file, text.replacen(from, to, 1)).unwrap();
        let (err, manifest) = manifest_error(&format!(
            "[[jobs]]\nkind = \"simulate\"\nscenario_file = {:?}\nseeds = [1]\n",
            file.to_str().unwrap()
        ));
        for want in [
            manifest.as_str(),
            ": jobs[0].scenario_file",
            file.to_str().unwrap(),
            what,
        ] {
            assert!(err.contains(want), "{to}: '{want}' not in: {err}");
        }
    }
}

#[test]
fn a_default_job_name_keeps_the_scenario_files_name_with_its_dashes() {
    // Job ids default to `j<entry>-<kind>-<scenario>`: a scenario name's '-' and '_' stay.
    let text = t_junction_scenario_text().replacen("name = \"t_junction\"", "name = \"t-junction_2\"", 1);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    let m = dir.path().join("m.toml");
    std::fs::write(
        &m,
        format!(
            "[[jobs]]\nkind = \"simulate\"\nscenario_file = {:?}\nseeds = [1]\n",
            file.to_str().unwrap()
        ),
    )
    .unwrap();
    let manifest = grit_sumo::batch::Manifest::load(&m).unwrap();
    let ids: Vec<&str> = manifest.jobs.iter().map(|j| j.id.as_str()).collect();
    assert_eq!(ids, ["j0-simulate-t-junction_2-s1"]);
}

#[test]
fn a_goal_off_the_map_is_refused_with_the_manifest_naming_the_scenario_file_and_goal() {
    // A copy of the T-junction whose goal G0 lies 15 km from every lane: every job on it would
    // fail preparing the map, so the manifest is refused, naming the entry, the scenario file,
    // the net and the goal, whatever the kind (each entry's scenario is checked, its net
    // loaded once).
    let net = Path::new(env!("CARGO_MANIFEST_DIR")).join("sumo_nets/t_junction/t_junction.net.xml");
    let text = t_junction_scenario_text();
    let off = text.replacen("x = 150.0\n", "x = 15000.0\n", 1);
    assert_ne!(off, text);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("scenario.toml");
    std::fs::write(&file, &off).unwrap();
    let good = "[[jobs]]\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [1]\n";
    for kind in ["simulate", "eval", "cosim"] {
        let (err, manifest) = manifest_error(&format!(
            "{good}[[jobs]]\nkind = \"{kind}\"\nscenario_file = {:?}\nseeds = [1]\n{good}",
            file.to_str().unwrap()
        ));
        for want in [
            format!("{manifest}: jobs[1].scenario_file: {}: ", file.display()),
            format!(
                "{}: goal G0 at (15000, 78.4) lies on no drivable lane",
                net.display()
            ),
        ] {
            assert!(err.contains(&want), "{kind}: '{want}' not in: {err}");
        }
    }
    // Arms that do not fit the net: an entry edge the net does not have, and a goal moved
    // onto an entry edge (every vehicle from there would "reach" it as it departs).
    let g1 = "name = \"G1\"\nx = 10.0\ny = 84.8\n";
    assert!(text.contains(g1));
    for (edited, want) in [
        (
            text.replacen("entry = \"W2C\"", "entry = \"NOPE\"", 1),
            format!(
                "arm 'west': entry edge 'NOPE' is not an edge of {}",
                net.display()
            ),
        ),
        (
            text.replacen(g1, "name = \"G1\"\nx = 10.0\ny = 78.4\n", 1),
            "goal G1 lies on arm 'west''s entry edge 'W2C'".to_string(),
        ),
        (
            text.replacen("goal = 1", "goal = 9", 1)
                .replacen("goal = 0", "goal = 1", 1)
                .replacen("goal = 9", "goal = 0", 1),
            "arm 'west': goal G0 does not lie on its exit edge 'C2W' (it lies on C2E)".to_string(),
        ),
    ] {
        assert_ne!(edited, text);
        std::fs::write(&file, &edited).unwrap();
        let (err, _) = manifest_error(&format!(
            "{good}[[jobs]]\nkind = \"simulate\"\nscenario_file = {:?}\nseeds = [1]\n",
            file.to_str().unwrap()
        ));
        assert!(
            err.contains(&want) && err.contains(&file.display().to_string()),
            "'{want}' not in: {err}"
        );
        let sim = grit_sumo::scenario::Scenario::load(&file).unwrap();
        let p = grit_sumo::simulate::SimulateParams::for_scenario(&sim, 1).unwrap();
        let e = grit_sumo::simulate::simulate_scenario(&sim, &p, |_, _| {}).unwrap_err();
        assert!(e.to_string().contains(&want), "'{want}' not in: {e}");
    }
    // The same scenario with its goal back on the map validates.
    std::fs::write(&file, &text).unwrap();
    let m = grit_sumo::batch::Manifest::parse(
        &dir.path().join("m.toml"),
        &format!(
            "{good}[[jobs]]\nkind = \"simulate\"\nscenario_file = {:?}\nseeds = [1]\n",
            file.to_str().unwrap()
        ),
    )
    .unwrap();
    assert_eq!(m.jobs.len(), 2);
}

#[test]
fn a_changed_or_missing_output_file_reruns_its_job_and_merge_says_why() {
    let tmp = tempfile::tempdir().unwrap();
    let m = tmp.path().join("m.toml");
    seeds_manifest(&m, "h", "1, 2, 3", 5.0);
    let out = tmp.path().join("out");
    ok(&batch(&m, &out, &["--workers", "1"]));
    let clean = job_files(&out);
    let tracks = |id: &str| {
        let d = out.join("jobs").join(id);
        std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.to_string_lossy().ends_with("_tracks.csv"))
            .unwrap()
    };
    // One job's tracks emptied, another's removed, the third left alone.
    std::fs::write(tracks("h-s1"), b"").unwrap();
    std::fs::remove_file(tracks("h-s2")).unwrap();
    // merge (before the rerun) uses neither: both are unreadable and missing.
    let merged = tmp.path().join("merged");
    let o = batch_merge(&[&out], &merged);
    assert!(!o.status.success(), "two jobs are missing");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("h-s1") && err.contains("changed since the job ran"),
        "{err}"
    );
    assert!(err.contains("h-s2") && err.contains("cannot be read"), "{err}");
    let ms = json(&merged.join("summary.json"));
    assert_eq!(ms["unreadable"].as_array().unwrap().len(), 2, "{ms}");
    // The error names the missing jobs and what to do.
    assert!(
        err.contains("2 jobs are missing (h-s1, h-s2): not run, or killed; run `grit batch MANIFEST"),
        "{err}"
    );
    assert_eq!(ms["missing_jobs"], serde_json::json!(["h-s1", "h-s2"]), "{ms}");
    // A job directory left by a killed run (no result, no failure) is named too.
    let killed = tmp.path().join("killed");
    std::fs::create_dir_all(killed.join("jobs").join("h-s3")).unwrap();
    std::fs::copy(out.join("jobs.json"), killed.join("jobs.json")).unwrap();
    let o = batch_merge(&[&killed], &tmp.path().join("merged-killed"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains(&format!(
            "warning: {}: neither a result nor a failure",
            killed.join("jobs").join("h-s3").display()
        )),
        "{err}"
    );
    assert!(err.contains("3 jobs are missing (h-s1, h-s2, h-s3)"), "{err}");
    // One directory given twice (here by two spellings) is refused.
    let o = batch_merge(
        &[&out, Path::new(&format!("{}/.", out.display()))],
        &tmp.path().join("merged-twice"),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("given twice (also as "),
        "{err}"
    );
    assert!(!tmp.path().join("merged-twice").exists());
    // The rerun runs exactly those two again and restores their files.
    ok(&batch(&m, &out, &["--workers", "1"]));
    let s = json(&out.join("summary.json"));
    assert_eq!(
        (s["done"].as_u64(), s["skipped"].as_u64()),
        (Some(2), Some(1)),
        "{s}"
    );
    assert_eq!(job_files(&out), clean);
}

#[test]
fn a_changed_model_net_or_scenario_file_reruns_the_jobs_that_read_it() {
    // A simulate job on a copy of the T-junction and an eval job with a copy of its model:
    // rerun unchanged, both are skipped; after an edit of the model only the eval job runs
    // again, after an edit of the scenario file both do (the eval job reads it too).
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("sumo_nets/t_junction");
    std::fs::create_dir(d.join("tj")).unwrap();
    for f in [
        "scenario.toml",
        "t_junction.net.xml",
        "t_junction.rou.xml",
        "t_junction.nod.xml",
        "t_junction.edg.xml",
    ] {
        std::fs::copy(src.join(f), d.join("tj").join(f)).unwrap();
    }
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/t_junction.json");
    std::fs::copy(&model, d.join("m.json")).unwrap();
    let manifest = d.join("m.toml");
    std::fs::write(
        &manifest,
        "[[jobs]]\nname = \"sim\"\nkind = \"simulate\"\nscenario_file = \"tj/scenario.toml\"\nseeds = [1]\n\
         [jobs.params]\nduration = 20.0\n\
         [[jobs]]\nname = \"ev\"\nkind = \"eval\"\nscenario_file = \"tj/scenario.toml\"\nseeds = [1]\n\
         [jobs.params]\nduration = 60.0\nmodel = \"m.json\"\n",
    )
    .unwrap();
    let out = d.join("out");
    let run = || {
        let o = batch(&manifest, &out, &["--workers", "1"]);
        ok(&o);
        let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
        stdout
            .lines()
            .find(|l| l.starts_with("batch: "))
            .unwrap_or_else(|| panic!("no summary in {stdout}"))
            .to_string()
    };
    assert!(run().contains("2 done, 0 skipped"));
    assert!(run().contains("0 done, 2 skipped"));
    // The model: the same trees with other priors (still a valid model of the scenario).
    let mut m: Value = json(&d.join("m.json"));
    for p in m["priors"].as_array_mut().unwrap() {
        p["prior"] = serde_json::json!(0.25);
    }
    std::fs::write(d.join("m.json"), serde_json::to_string(&m).unwrap()).unwrap();
    assert!(run().contains("1 done, 1 skipped"));
    // The scenario file: another demand on one arm.
    let sc = d.join("tj/scenario.toml");
    let text = std::fs::read_to_string(&sc).unwrap();
    let edited = text.replacen("vehs_per_hour = 450.0", "vehs_per_hour = 600.0", 1);
    assert_ne!(text, edited);
    std::fs::write(&sc, edited).unwrap();
    assert!(run().contains("2 done, 0 skipped"));
    // The job list names each job's inputs by role, with their hashes.
    let jobs = json(&out.join("jobs.json"));
    let roles =
        |i: usize| -> Vec<String> { jobs[i]["inputs"].as_object().unwrap().keys().cloned().collect() };
    assert_eq!(roles(0), ["net", "routes", "scenario"]);
    assert_eq!(roles(1), ["model", "net", "routes", "scenario"]);
    let sha = grit_sumo::util::sha256_hex(&std::fs::read(&sc).unwrap());
    assert_eq!(jobs[0]["inputs"]["scenario"], sha.as_str());
}

#[test]
fn an_eval_job_without_samples_fails_saying_why() {
    // Five simulated seconds: no vehicle reaches a goal. The job fails as `grit eval` does,
    // with the count of tracks on the map and the advice, not "method GRIT: no samples".
    let tmp = tempfile::tempdir().unwrap();
    let manifest = tmp.path().join("m.toml");
    std::fs::write(
        &manifest,
        "[[jobs]]\nname = \"ev\"\nkind = \"eval\"\nscenario = \"t_junction\"\nseeds = [1]\n\
         [jobs.params]\nduration = 5.0\n",
    )
    .unwrap();
    let o = batch(&manifest, &tmp.path().join("out"), &["--workers", "1"]);
    assert!(!o.status.success());
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("FAILED ev-s1: recordings 01 of scenario 't_junction' give no samples")
            && stdout.contains("vehicle tracks start on a lane of the map (simulate longer"),
        "{stdout}"
    );
}

#[test]
fn a_second_batch_into_a_running_ones_directory_is_refused() {
    // This test holds the directory's lock, as a running `grit batch` does: a run into it is
    // refused, writing nothing; once the lock is released the run goes ahead.
    let tmp = tempfile::tempdir().unwrap();
    let manifest = tmp.path().join("m.toml");
    std::fs::write(
        &manifest,
        "[[jobs]]\nname = \"s\"\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [1]\n\
         [jobs.params]\nduration = 5.0\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let lock = std::fs::File::create(out.join(grit_sumo::batch::LOCK_FILE)).unwrap();
    lock.try_lock().unwrap();
    let o = batch(&manifest, &out, &["--workers", "1"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(
        err.contains("another grit batch is running into this directory"),
        "{err}"
    );
    assert!(!out.join("jobs").exists() && !out.join("jobs.json").exists());
    drop(lock);
    ok(&batch(&manifest, &out, &["--workers", "1"]));
    assert!(out.join("jobs/s-s1/result.json").is_file());
}

/// The pids of the processes whose parent is `pid` (from /proc).
fn children_of(pid: u32) -> Vec<u32> {
    let mut out = Vec::new();
    for e in std::fs::read_dir("/proc").unwrap().flatten() {
        let Ok(p) = e.file_name().to_string_lossy().parse::<u32>() else {
            continue;
        };
        let Ok(stat) = std::fs::read_to_string(format!("/proc/{p}/stat")) else {
            continue;
        };
        // `pid (comm) state ppid ...`: comm may hold spaces, so read after its last ')'.
        let rest = &stat[stat.rfind(')').unwrap() + 2..];
        if rest.split(' ').nth(1).and_then(|x| x.parse::<u32>().ok()) == Some(pid) {
            out.push(p);
        }
    }
    out
}

/// Whether `pid` is a live process (not gone, not a zombie).
fn alive(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Ok(stat) => !stat[stat.rfind(')').unwrap() + 2..].starts_with('Z'),
        Err(_) => false,
    }
}

#[test]
fn workers_die_with_a_killed_batch() {
    // SIGKILL to the batch alone (not its process group): its workers must not run on,
    // writing into the output directory.
    let tmp = tempfile::tempdir().unwrap();
    let m = tmp.path().join("m.toml");
    std::fs::write(
        &m,
        "[[jobs]]\nname = \"w\"\nkind = \"cosim\"\nscenario = \"t_junction\"\nreplicates = 2\n[jobs.params]\nduration = 40000.0\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    let sys_tmp = tmp.path().join("sys-tmp");
    std::fs::create_dir(&sys_tmp).unwrap();
    /// Kills the batch (and so, with the fix, its workers) should an assertion fail first.
    struct KillOnDrop(std::process::Child);
    impl Drop for KillOnDrop {
        fn drop(&mut self) {
            let _ = self.0.kill();
            let _ = self.0.wait();
        }
    }
    let mut child = KillOnDrop(
        Command::new(GRIT)
            .args([
                "batch",
                m.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--workers",
                "2",
            ])
            .env("CI", "1")
            .env("TMPDIR", &sys_tmp)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap(),
    );
    let t0 = Instant::now();
    let workers = loop {
        let w = children_of(child.0.id());
        if w.len() == 2 {
            break w;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no two workers within 60 s: {w:?}"
        );
        assert!(
            child.0.try_wait().unwrap().is_none(),
            "the batch ended before it could be killed"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    // Into their jobs: past reading the request, simulating.
    std::thread::sleep(Duration::from_millis(1500));
    assert!(workers.iter().all(|&w| alive(w)), "a worker ended early");
    child.0.kill().unwrap();
    let _ = child.0.wait();
    let t1 = Instant::now();
    while workers.iter().any(|&w| alive(w)) {
        if t1.elapsed() > Duration::from_secs(10) {
            // Not left running for the rest of the tests.
            for w in &workers {
                let _ = Command::new("kill").args(["-KILL", &w.to_string()]).status();
            }
            panic!("workers {workers:?} still ran 10 s after their batch was killed");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    // Nothing was finished: no job has a result.
    for r in 0..2 {
        assert!(!out
            .join("jobs")
            .join(format!("w-r{r:02}"))
            .join("result.json")
            .exists());
    }
    // What the killed workers wrote (their demand files) is in the output directory's scratch
    // directory, for the next run to sweep, not in the system's temporary directory.
    assert!(out.join(".scratch").is_dir());
    assert_eq!(outdir::names_in(&sys_tmp), Vec::<String>::new());
}

#[test]
fn merge_waits_for_no_run_into_a_shard_or_its_output() {
    let tmp = tempfile::tempdir().unwrap();
    let m = tmp.path().join("m.toml");
    std::fs::write(
        &m,
        "[[jobs]]\nname = \"q\"\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [1]\n[jobs.params]\nduration = 4.0\n",
    )
    .unwrap();
    let a = tmp.path().join("a");
    let o = batch(&m, &a, &[]);
    ok(&o);
    // Not on a terminal: a line per finished job, for log files (Slurm, CI).
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("batch: 1 job to run (0 skipped) on 1 worker\n")
            && err.contains("[1/1] job q-s1 done in "),
        "{err}"
    );
    let merged = tmp.path().join("merged");
    let merge = || batch_merge(&[&a], &merged);
    // What is not a batch's output directory is named as such.
    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    for (dir, what) in [
        (tmp.path().join("typo"), "no such directory"),
        (empty, "not a grit batch output directory: it has no jobs.json"),
        (m.clone(), "not a directory"),
    ] {
        let o = batch_merge(&[&dir], &merged);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success());
        assert!(err.contains(&format!("{}: {what}", dir.display())), "{err}");
        assert!(!merged.exists());
    }
    // This process holds a shard's lock, as a `grit batch` still running into it would.
    let lock = std::fs::File::open(a.join(".grit-batch.lock")).unwrap();
    lock.lock().unwrap();
    let o = merge();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains(&a.display().to_string()) && err.contains("still running"),
        "{err}"
    );
    assert!(!merged.exists(), "nothing is written");
    drop(lock);
    // And the output's lock, as a run or another merge into it would.
    std::fs::create_dir(&merged).unwrap();
    let lock = std::fs::File::create(merged.join(".grit-batch.lock")).unwrap();
    lock.lock().unwrap();
    let o = merge();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("another grit batch is running into this directory"),
        "{err}"
    );
    assert!(!merged.join("report.json").exists());
    drop(lock);
    ok(&merge());
    assert_eq!(json(&merged.join("report.json"))["done"], 1);
}
