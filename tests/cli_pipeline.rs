//! `grit dataset`, `grit train`, `grit eval`, `grit demo` end to end on short SUMO runs of the
//! T-junction (each test simulates its own seeds into a temporary directory), the real-site
//! error path, model refusal and determinism; `grit train` refusing dataset CSVs of another
//! scenario.

use grit_sumo::dataset::{read_csv, CSV_COLUMNS};
use grit_sumo::features::FEATURE_NAMES;
use std::path::Path;

#[path = "support/outdir.rs"]
mod outdir;
use outdir::*;
use std::process::{Command, Output};

fn grit(dir: &Path, args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(args)
        .current_dir(dir)
        .env("CI", "1")
        .output()
        .expect("grit runs");
    out
}

fn ok(dir: &Path, args: &[&str]) -> String {
    let o = grit(dir, args);
    assert!(
        o.status.success(),
        "grit {args:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

fn fails(dir: &Path, args: &[&str]) -> String {
    let o = grit(dir, args);
    assert!(!o.status.success(), "grit {args:?} should fail");
    String::from_utf8(o.stderr).unwrap()
}

/// `grit train` on dataset CSVs with a one-point grid (α = 1, ccp_alpha = 0).
fn train_csv_args<'a>(train: &'a str, valid: &'a str, out: &'a str) -> [&'a str; 13] {
    [
        "train",
        "--scenario",
        "t_junction",
        "--train-csv",
        train,
        "--valid-csv",
        valid,
        "--alphas",
        "1",
        "--ccp-alphas",
        "0",
        "--out",
        out,
    ]
}

#[test]
fn dataset_of_a_short_simulation_has_the_reference_columns_and_is_deterministic() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let args = |rec: &'static str, out: &'static str| {
        vec![
            "dataset",
            "--scenario",
            "t_junction",
            "--recordings",
            rec,
            "--duration",
            "90",
            "--ids",
            "1",
            "--out",
            out,
        ]
    };
    let stdout = ok(d, &args("rec_a", "a.csv"));
    assert!(stdout.contains("trajectories"), "{stdout}");
    // The recording was simulated into the given directory, with its stamp.
    for f in [
        "01_tracks.csv",
        "01_tracksMeta.csv",
        "01_recordingMeta.csv",
        "01_simulation.json",
    ] {
        assert!(d.join("rec_a").join(f).is_file(), "{f} missing");
    }
    let text = std::fs::read_to_string(d.join("a.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert_eq!(header, CSV_COLUMNS);
    assert_eq!(&header[..9], &FEATURE_NAMES);
    let rows = read_csv(&d.join("a.csv")).unwrap();
    assert!(rows.len() > 50, "only {} rows", rows.len());
    assert!(rows.iter().all(|r| r.episode == 1));
    // 11 samples per trajectory, fractions 0..1, every row's goal reachable and configured.
    let mut per_traj = std::collections::BTreeMap::<u32, std::collections::BTreeSet<u32>>::new();
    for r in &rows {
        per_traj.entry(r.agent_id).or_default().insert(r.frame_id);
        assert!(r.possible_goal < 3 && r.true_goal < 3);
        assert!((0.0..=1.0).contains(&r.fraction_observed));
    }
    assert!(per_traj.values().all(|f| f.len() <= 11 && f.len() >= 2));
    // A second run into another directory (fresh simulation) gives the same bytes, and a
    // third one from the cache too.
    ok(d, &args("rec_b", "b.csv"));
    ok(d, &args("rec_a", "c.csv"));
    let a = std::fs::read(d.join("a.csv")).unwrap();
    assert_eq!(a, std::fs::read(d.join("b.csv")).unwrap());
    assert_eq!(a, std::fs::read(d.join("c.csv")).unwrap());
    // Another duration re-simulates the stale cached recording: a different dataset.
    ok(
        d,
        &[
            "dataset",
            "--scenario",
            "t_junction",
            "--recordings",
            "rec_a",
            "--duration",
            "60",
            "--ids",
            "1",
            "--out",
            "e.csv",
        ],
    );
    assert_ne!(a, std::fs::read(d.join("e.csv")).unwrap());
    // Beside each CSV its provenance: scenario, recordings, rows and the CSV's SHA-256.
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("a.csv.meta.json")).unwrap()).unwrap();
    assert_eq!(meta["scenario"], "t_junction");
    assert_eq!(meta["recordings"], serde_json::json!([1]));
    assert_eq!(meta["rows"], rows.len());
    assert_eq!(meta["sha256"], grit_sumo::util::sha256_hex(&a));
    // Training another scenario on it is refused before any row is read, naming both.
    let train_on = |csv: &str, valid: &str| {
        let mut args = train_csv_args(csv, valid, "r.json");
        args[2] = "roundabout";
        grit(d, &args)
    };
    // A copy without its provenance file, as validation data.
    std::fs::copy(d.join("e.csv"), d.join("v.csv")).unwrap();
    let o = train_on("a.csv", "v.csv");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success()
            && err.contains(
                "a.csv is a dataset of scenario 't_junction' (says a.csv.meta.json), not of 'roundabout'"
            ),
        "{err}"
    );
    assert!(!d.join("r.json").exists());
    // Edited since: the provenance no longer describes the file, so it is not trusted (a
    // warning), and the rows are checked as for any CSV (these fit the roundabout's goals).
    let mut edited = a.clone();
    edited.extend_from_slice(b"\n");
    std::fs::write(d.join("a.csv"), &edited).unwrap();
    let o = train_on("a.csv", "v.csv");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("describes other bytes than a.csv"), "{err}");
    // Without a provenance file the scenario is not checked, and the warning says so.
    assert!(
        err.contains("v.csv has no provenance file (v.csv.meta.json), so its scenario is not checked"),
        "{err}"
    );
    // The training rows as validation rows (the same file, or a copy) are refused.
    std::fs::copy(d.join("v.csv"), d.join("w.csv")).unwrap();
    for (t, v) in [("v.csv", "v.csv"), ("v.csv", "w.csv")] {
        let o = train_on(t, v);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success()
                && err.contains(&format!("--train-csv {t} and --valid-csv {v} are the same data")),
            "{err}"
        );
    }
}

#[test]
fn train_then_eval_end_to_end_deterministic_and_model_checks() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let train = |out: &'static str| {
        vec![
            "train",
            "--scenario",
            "t_junction",
            "--recordings",
            "rec",
            "--duration",
            "100",
            "--alphas",
            "0.5,1",
            "--ccp-alphas",
            "0,0.01",
            "--out",
            out,
            "--grid-csv",
            "grid.csv",
        ]
    };
    let stdout = ok(d, &train("m1.json"));
    assert!(stdout.contains("true-goal prob"), "{stdout}");
    assert!(stdout.contains('*'), "chosen grid point marked: {stdout}");
    let grid = std::fs::read_to_string(d.join("grid.csv")).unwrap();
    assert_eq!(grid.lines().count(), 1 + 4, "{grid}");
    // Same inputs: same model bytes.
    ok(d, &train("m2.json"));
    let m1 = std::fs::read(d.join("m1.json")).unwrap();
    assert_eq!(m1, std::fs::read(d.join("m2.json")).unwrap());
    let model: serde_json::Value = serde_json::from_slice(&m1).unwrap();
    assert_eq!(model["scenario"], "t_junction");
    assert_eq!(
        model["trees"].as_array().unwrap().len(),
        6,
        "one tree per configured (goal, type)"
    );
    assert_eq!(model["data_hash"].as_str().unwrap().len(), 64);

    let stdout = ok(
        d,
        &[
            "eval",
            "--scenario",
            "t_junction",
            "--recordings",
            "rec",
            "--duration",
            "100",
            "--model",
            "m1.json",
            "--out",
            "ev",
        ],
    );
    assert!(stdout.contains("GRIT-no-DT accuracy"), "{stdout}");
    assert!(stdout.contains("features + posterior"), "{stdout}");
    for f in [
        "metrics.csv",
        "comparison.csv",
        "fraction_observed.svg",
        "fraction_observed.png",
        "timing.csv",
        "timing.svg",
        "summary.txt",
        "predictions_grit.csv",
        "predictions_grit_no_dt.csv",
    ] {
        assert!(d.join("ev").join(f).is_file(), "{f} missing");
    }
    // The names `grit eval` checks before it works are exactly the files it wrote.
    assert_eq!(
        names_in(&d.join("ev")),
        names_of(&grit_sumo::pipeline::eval_dir_files(&d.join("ev"), true))
    );
    let metrics = std::fs::read_to_string(d.join("ev/metrics.csv")).unwrap();
    assert_eq!(
        metrics.lines().filter(|l| l.starts_with("GRIT,")).count(),
        12,
        "{metrics}"
    );
    assert_eq!(
        metrics.lines().filter(|l| l.starts_with("GRIT-no-DT,")).count(),
        12
    );

    // A model whose feature names differ from this build's is refused.
    let mut bad = model.clone();
    bad["feature_names"][2] = serde_json::Value::String("velocity".into());
    std::fs::write(d.join("bad.json"), serde_json::to_vec_pretty(&bad).unwrap()).unwrap();
    let err = fails(
        d,
        &[
            "eval",
            "--scenario",
            "t_junction",
            "--recordings",
            "rec",
            "--model",
            "bad.json",
            "--out",
            "ev2",
        ],
    );
    assert!(err.contains("bad.json") && err.contains("feature names"), "{err}");
    // Features in another order are refused too.
    let mut swapped = model.clone();
    let names = swapped["feature_names"].as_array_mut().unwrap();
    names.swap(0, 1);
    std::fs::write(
        d.join("swapped.json"),
        serde_json::to_vec_pretty(&swapped).unwrap(),
    )
    .unwrap();
    let err = fails(
        d,
        &[
            "eval",
            "--scenario",
            "t_junction",
            "--model",
            "swapped.json",
            "--out",
            "ev2",
        ],
    );
    assert!(err.contains("feature names"), "{err}");
    // A model of another scenario is refused.
    let err = fails(
        d,
        &[
            "eval",
            "--scenario",
            "crossroad_marked",
            "--model",
            "m1.json",
            "--out",
            "ev3",
        ],
    );
    assert!(err.contains("trained for scenario 't_junction'"), "{err}");
    assert!(!d.join("ev2").exists() && !d.join("ev3").exists());
}

#[test]
fn real_site_without_the_dataset_says_what_is_expected_where() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let err = fails(
        d,
        &[
            "dataset",
            "--scenario",
            "heckstrasse",
            "--data",
            "no/such/dir",
            "--split",
            "train",
            "--out",
            "x.csv",
        ],
    );
    assert!(err.contains("no/such/dir"), "{err}");
    assert!(err.contains("dataset directory not found"), "{err}");
    assert!(err.contains("inD") && err.contains("32"), "{err}");
    assert!(err.contains("_tracks.csv"), "{err}");
    // Without --data at all.
    let err = fails(
        d,
        &[
            "dataset",
            "--scenario",
            "heckstrasse",
            "--split",
            "test",
            "--out",
            "x.csv",
        ],
    );
    assert!(
        err.contains("--data DIR") && err.contains("real inD site"),
        "{err}"
    );
    // An empty directory: no recording found, with the expected layout.
    std::fs::create_dir(d.join("empty")).unwrap();
    let err = fails(
        d,
        &[
            "dataset",
            "--scenario",
            "heckstrasse",
            "--data",
            "empty",
            "--out",
            "x.csv",
        ],
    );
    assert!(err.contains("no inD recording of this site found"), "{err}");
    assert!(!d.join("x.csv").exists());
}

/// The steps `grit demo` runs after the evaluation, as its command line passes them.
fn demo_steps() -> [&'static dyn grit_sumo::pipeline::DemoStep; 3] {
    static VERIFY: std::sync::OnceLock<grit_sumo::demo::VerifyStep> = std::sync::OnceLock::new();
    [
        &grit_sumo::demo::OnlineStep,
        VERIFY.get_or_init(grit_sumo::demo::VerifyStep::default),
        &grit_sumo::demo::ExplainStep,
    ]
}

#[test]
fn demo_refuses_an_output_name_taken_by_a_directory_before_any_work() {
    // --out holds an earlier run's file and, under the last name `grit demo` writes, a
    // directory: the demo is refused before it simulates anything, naming that path, and
    // --out is left exactly as it was (no recordings, datasets or model).
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("rep");
    let last = grit_sumo::pipeline::demo_files(&out, "t_junction", &demo_steps())
        .pop()
        .unwrap();
    assert!(last.ends_with("report.md"), "{}", last.display());
    let before = take_with_a_directory(&out, &last, "grid.csv");
    let o = grit(
        tmp.path(),
        &[
            "demo",
            "--out",
            out.to_str().unwrap(),
            "--duration",
            "5",
            "--train-seeds",
            "1",
            "--valid-seeds",
            "2",
            "--test-seeds",
            "3",
        ],
    );
    assert_eq!(tree(&out), before, "--out changed");
    assert_refused_as_directory(&o, &last);
}

#[test]
fn demo_writes_a_report() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let stdout = ok(
        d,
        &[
            "demo",
            "--out",
            "rep",
            "--duration",
            "90",
            "--train-seeds",
            "1,2,3",
            "--valid-seeds",
            "4",
            "--test-seeds",
            "5",
        ],
    );
    assert!(stdout.contains("test accuracy by fraction observed"), "{stdout}");
    assert!(stdout.contains("GRIT-no-DT"), "{stdout}");
    let rep = d.join("rep");
    for f in [
        "report.md",
        "t_junction.json",
        "grid.csv",
        "dataset_train.csv",
        "dataset_valid.csv",
        "dataset_test.csv",
        "eval/metrics.csv",
        "eval/fraction_observed.svg",
        "eval/timing.png",
        "recordings/05_tracks.csv",
        "online/metrics.csv",
        "online/fraction_observed.png",
        "verify/report.md",
        "explain/",
    ] {
        let p = rep.join(f);
        assert!(
            if f.ends_with('/') { p.is_dir() } else { p.is_file() },
            "{f} missing"
        );
    }
    let md = std::fs::read_to_string(rep.join("report.md")).unwrap();
    for s in [
        "# GRIT demo: t_junction",
        "## Datasets",
        "## Training",
        "## Evaluation",
        "## Inference time",
        "## Online scoring in the running simulation",
        "## Verification",
        "## An explained prediction",
        "has likelihood",
    ] {
        assert!(md.contains(s), "report lacks {s}");
    }
    // The online scoring uses the offline samples: its accuracy equals the offline one.
    let online = md.split("## Online scoring").nth(1).unwrap();
    let grit_row = online
        .lines()
        .find(|l| l.starts_with("| GRIT |"))
        .expect("online GRIT row");
    let cells: Vec<&str> = grit_row.split('|').map(str::trim).collect();
    assert_eq!(cells[2], cells[3], "online vs offline accuracy: {grit_row}");
    assert!(std::fs::read_dir(rep.join("verify/smt")).unwrap().count() > 0);
    // Every name `grit demo` checks before it runs is a file it wrote.
    for p in grit_sumo::pipeline::demo_files(&rep, "t_junction", &demo_steps()) {
        assert!(p.is_file(), "{} not written", p.display());
    }
    grit_sumo::tree::GritModel::load(&rep.join("t_junction.json")).unwrap();
}

#[test]
fn train_refuses_dataset_csvs_of_another_scenario() {
    use grit_sumo::scenario::Scenario;
    use grit_sumo::tree::synth::synthetic_rows;
    // Synthetic rows stand in for `grit dataset` output: no SUMO run.
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let tj = Scenario::by_name("t_junction").unwrap();
    let write = |name: &str, rows: &[grit_sumo::dataset::Row]| {
        grit_sumo::dataset::write_csv(&d.join(name), rows).unwrap();
    };
    let train_rows = synthetic_rows(&tj.goals, 40, 1, 1);
    write("train.csv", &train_rows);
    write("valid.csv", &synthetic_rows(&tj.goals, 10, 7, 2));
    let train = |t: &str, v: &str, out: &str| -> Vec<String> {
        train_csv_args(t, v, out).iter().map(|s| s.to_string()).collect()
    };
    let run = |args: &[String], succeeds: bool| -> String {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        if succeeds {
            ok(d, &a)
        } else {
            fails(d, &a)
        }
    };
    // The scenario's own rows train.
    let stdout = run(&train("train.csv", "valid.csv", "m.json"), true);
    assert!(stdout.contains("chosen alpha 1"), "{stdout}");
    assert!(d.join("m.json").is_file());

    // Row 5 (line 7) with goal 3, which the T-junction (3 goals) does not have.
    let mut rows = train_rows.clone();
    rows[5].possible_goal = 3;
    write("goal3.csv", &rows);
    let err = run(&train("goal3.csv", "valid.csv", "m3.json"), false);
    assert!(
        err.contains(
            "goal3.csv:7: column possible_goal: 3 is not a goal of scenario 't_junction' \
             (its goals are 0 to 2); is this a dataset of another scenario?"
        ),
        "{err}"
    );
    // A validation row whose true goal type is u_turn, which no T-junction goal configures: a
    // computed type the scenario's own datasets can have (its goals configure two types each),
    // so it is kept, with a warning naming the file and line.
    let mut rows = synthetic_rows(&tj.goals, 10, 7, 2);
    rows[0].true_goal_type = grit_sumo::scenario::GoalType::UTurn;
    write("uturn.csv", &rows);
    let mut a = train("train.csv", "uturn.csv", "m4.json");
    a.extend(["--log".to_string(), "warn".to_string()]);
    let o = grit(d, &a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("uturn.csv: line 2 has a goal type that scenario 't_junction' does not configure"),
        "{err}"
    );
    std::fs::remove_file(d.join("m4.json")).unwrap();
    // A dataset of the roundabout (four goals, its own goal types).
    let round = Scenario::by_name("roundabout").unwrap();
    write("round.csv", &synthetic_rows(&round.goals, 40, 1, 1));
    let err = run(&train("round.csv", "valid.csv", "m5.json"), false);
    assert!(
        err.contains("round.csv:")
            && err.contains("scenario 't_junction'")
            && err.contains("another scenario"),
        "{err}"
    );
    for (e, out) in [("goal3", "m3.json"), ("round", "m5.json")] {
        assert!(!d.join(out).exists(), "{e}: a model was written");
    }
}

#[test]
fn train_reports_bad_dataset_csv_values_with_file_and_line() {
    use grit_sumo::scenario::Scenario;
    use grit_sumo::tree::synth::synthetic_rows;
    // Synthetic rows stand in for `grit dataset` output: no SUMO run.
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let tj = Scenario::by_name("t_junction").unwrap();
    grit_sumo::dataset::write_csv(&d.join("train.csv"), &synthetic_rows(&tj.goals, 20, 1, 1)).unwrap();
    grit_sumo::dataset::write_csv(&d.join("valid.csv"), &synthetic_rows(&tj.goals, 5, 7, 2)).unwrap();
    let text = std::fs::read_to_string(d.join("train.csv")).unwrap();
    let col = |name: &str| CSV_COLUMNS.iter().position(|c| *c == name).unwrap();
    // `text` with field `c` of (1-based) line `line` set to `v`, lines ending in `eol`.
    let edited = |line: usize, c: usize, v: &str, eol: &str| -> String {
        text.lines()
            .enumerate()
            .map(|(i, l)| {
                let mut f: Vec<&str> = l.split(',').collect();
                if i + 1 == line {
                    f[c] = v;
                }
                format!("{}{eol}", f.join(","))
            })
            .collect()
    };
    // A --grid-csv name taken by a directory is refused before the model is replaced.
    std::fs::write(d.join("keep.json"), "keep").unwrap();
    std::fs::create_dir(d.join("grid-dir")).unwrap();
    let mut args = train_csv_args("train.csv", "valid.csv", "keep.json").to_vec();
    args.extend(["--grid-csv", "grid-dir"]);
    let err = fails(d, &args);
    assert!(err.contains("grid-dir"), "{err}");
    assert_eq!(std::fs::read_to_string(d.join("keep.json")).unwrap(), "keep");
    let train = |t: &str, v: &str| -> String { fails(d, &train_csv_args(t, v, "m.json")) };
    // Rows of goal 0 only: the model is trained, with a warning naming the pairs without rows.
    let only_g0: Vec<_> = synthetic_rows(&tj.goals, 20, 1, 1)
        .into_iter()
        .filter(|r| r.possible_goal == 0 && r.true_goal == 0)
        .collect();
    assert!(!only_g0.is_empty());
    grit_sumo::dataset::write_csv(&d.join("g0.csv"), &only_g0).unwrap();
    let o = grit(d, &train_csv_args("g0.csv", "valid.csv", "g0.json"));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let pairs: usize = tj.goals.iter().map(|g| g.types.len()).sum();
    let g0 = tj.goals[0].types.len();
    assert!(
        stderr.contains(&format!(
            "scenario 't_junction': no training row for {} of {pairs} (goal, type) pairs: G1 {}",
            pairs - g0,
            tj.goals[1].types[0]
        )) && !stderr.contains("G0 "),
        "{stderr}"
    );
    // Piped stderr: plain text, no colour codes.
    assert!(!stderr.contains('\u{1b}'), "{stderr:?}");
    let o = grit(d, &train_csv_args("train.csv", "valid.csv", "full.json"));
    assert!(o.status.success() && !String::from_utf8_lossy(&o.stderr).contains("no training row"));
    // Extreme grid points are echoed with an exponent, not as hundreds of digits.
    let mut args = train_csv_args("train.csv", "valid.csv", "big.json").to_vec();
    args[8] = "1e300";
    args[10] = "1e-7";
    args.extend(["--grid-csv", "grid.csv"]);
    let stdout = ok(d, &args);
    assert!(stdout.contains("chosen alpha 1e300 ccp_alpha 1e-7 ("), "{stdout}");
    assert!(!stdout.contains("00000000"), "{stdout}");
    let grid = std::fs::read_to_string(d.join("grid.csv")).unwrap();
    assert!(grid.lines().nth(1).unwrap().starts_with("1e300,1e-7,"), "{grid}");
    // A long value (a reference ccp_alpha) widens its column: the rows stay aligned.
    let mut args = train_csv_args("train.csv", "valid.csv", "long.json").to_vec();
    args[10] = "0,0.0012742749857031336";
    let stdout = ok(d, &args);
    let header = stdout.lines().find(|l| l.contains("ccp_alpha")).unwrap();
    let end = header.find("ccp_alpha").unwrap() + "ccp_alpha".len();
    for v in ["0.0012742749857031336", "  0  "] {
        let row = stdout
            .lines()
            .find(|l| l.contains(v))
            .unwrap_or_else(|| panic!("{stdout}"));
        let v = v.trim();
        let at = if v == "0" {
            row.find("  0  ").unwrap() + 3
        } else {
            row.find(v).unwrap() + v.len()
        };
        assert_eq!(at, end, "misaligned:\n{stdout}");
    }
    let speed = col("speed");
    let cases: Vec<(usize, usize, &str, &str, &str)> = vec![
        // (line, column, value, line ending, expected message after "FILE:LINE: ")
        (3, 0, "NaN", "\r\n", "column path_to_goal_length: NaN"),
        (3, 0, "NaN", "\n", "column path_to_goal_length: NaN"),
        (
            5,
            0,
            "inf",
            "\r\n",
            "column path_to_goal_length: inf is not a finite number",
        ),
        (
            2,
            speed,
            "1e999",
            "\n",
            "column speed: 1e999 is not a finite number",
        ),
        (
            4,
            speed,
            "-inf",
            "\n",
            "column speed: -inf is not a finite number",
        ),
        (
            6,
            speed,
            "1e300",
            "\r\n",
            "column speed: 1e300 is out of range (beyond ±3.4028235e38, the float32 range",
        ),
        (
            7,
            col("fraction_observed"),
            "2",
            "\n",
            "column fraction_observed: 2 is not in [0, 1]",
        ),
        (
            2,
            col("fraction_observed"),
            "-0.1",
            "\r\n",
            "column fraction_observed: -0.1 is not in [0, 1]",
        ),
        (
            3,
            col("angle_in_lane"),
            "3.5",
            "\n",
            "column angle_in_lane: 3.5 is not an angle in [-π, π]",
        ),
        (
            3,
            col("vehicle_in_front_dist"),
            "0",
            "\n",
            "column vehicle_in_front_dist: 0 is not positive",
        ),
        (
            3,
            col("oncoming_vehicle_dist"),
            "100.5",
            "\n",
            "column oncoming_vehicle_dist: 100.5 is more than 100",
        ),
        (
            8,
            col("frame_id"),
            "1",
            "\r\n",
            "column frame_id: 1 is before initial_frame_id",
        ),
    ];
    for (k, (line, c, v, eol, want)) in cases.into_iter().enumerate() {
        let name = format!("bad{k}.csv");
        std::fs::write(d.join(&name), edited(line, c, v, eol)).unwrap();
        let err = train(&name, "valid.csv");
        assert!(
            err.contains(&format!("{name}:{line}: {want}")),
            "{v} {eol:?}: {err}"
        );
        assert!(err.len() < 400, "a short message: {err}");
    }
    // A CRLF file with good values trains, as does the same with values every `grit dataset`
    // may write: negative path lengths (past the goal), speeds (reversing) and oncoming
    // distances (past the crossing point), angles of exactly ±π, fractions 0 and 1.
    let crlf = edited(0, 0, "", "\r\n");
    std::fs::write(d.join("crlf.csv"), &crlf).unwrap();
    let mut ok_text = crlf.clone();
    for (c, v) in [
        (0, "-3.5"),
        (speed, "-0.5"),
        (col("oncoming_vehicle_dist"), "-12.25"),
        (col("angle_in_lane"), &*format!("{}", std::f64::consts::PI)),
    ] {
        ok_text = ok_text
            .lines()
            .enumerate()
            .map(|(i, l)| {
                let mut f: Vec<&str> = l.split(',').collect();
                if i == 2 {
                    f[c] = v;
                }
                format!("{}\r\n", f.join(","))
            })
            .collect();
    }
    std::fs::write(d.join("ok.csv"), &ok_text).unwrap();
    for t in ["crlf.csv", "ok.csv"] {
        ok(
            d,
            &[
                "train",
                "--scenario",
                "t_junction",
                "--train-csv",
                t,
                "--valid-csv",
                "valid.csv",
                "--alphas",
                "1",
                "--ccp-alphas",
                "0",
                "--out",
                "m.json",
            ],
        );
    }
    // Header-only files: the error names the file.
    std::fs::write(d.join("empty.csv"), format!("{}\n", CSV_COLUMNS.join(","))).unwrap();
    let err = train("train.csv", "empty.csv");
    assert!(
        err.contains(
            "empty.csv: the file has a header but no rows; the grid search's validation needs at least one"
        ),
        "{err}"
    );
    let err = train("empty.csv", "valid.csv");
    assert!(
        err.contains("empty.csv: the file has a header but no rows; training needs at least one"),
        "{err}"
    );
    // A file with nothing in it, not even the header.
    std::fs::write(d.join("blank.csv"), "").unwrap();
    let err = train("train.csv", "blank.csv");
    assert!(
        err.contains("blank.csv:1: empty file: expected the dataset header"),
        "{err}"
    );
}

#[test]
fn bad_arguments_are_refused_before_any_work_with_what_is_wrong() {
    // Each fails at once (no SUMO run) and says what is wrong and where.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let file = d.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let f = file.to_str().unwrap();
    let model = grit_sumo::util::repo_dir().join("models/t_junction.json");
    let m = model.to_str().unwrap();
    let missing = d.join("77_tracks.csv");
    // `grit train` on recordings that would be simulated into `recs` if the grid were not
    // checked first.
    let train = |grid: &'static str, values: &'static str| {
        vec![
            "train",
            "--scenario",
            "t_junction",
            "--recordings",
            "recs",
            "--duration",
            "5",
            grid,
            values,
            "--out",
            "m.json",
        ]
    };
    let cases: [(Vec<&str>, &str); 21] = [
        (
            vec!["demo", "--test-seeds", "3000000000", "--out", "dm"],
            "seed 3000000000 is too large",
        ),
        (
            vec![
                "stress",
                "--scenario",
                "t_junction",
                "--sweep",
                "density=1",
                "--duration",
                "1e300",
            ],
            "1e300 s is not in (0, 10000000]",
        ),
        (
            vec![
                "dataset",
                "--scenario",
                "t_junction",
                "--duration",
                "0",
                "--out",
                "x.csv",
            ],
            "0 s is not in (0, 10000000]",
        ),
        (train("--alphas", "0.1,1,0.1"), "--alphas 0.1 is given twice"),
        (train("--ccp-alphas", "0,0.01,0"), "--ccp-alphas 0 is given twice"),
        (
            train("--alphas", "1,NaN"),
            "alpha must be positive and finite, got NaN",
        ),
        (train("--alphas", "0"), "alpha must be positive and finite, got 0"),
        (
            train("--ccp-alphas", "-0.01"),
            "ccp_alpha must be non-negative and finite, got -0.01",
        ),
        (
            vec![
                "eval",
                "--scenario",
                "t_junction",
                "--data",
                "/nonexistent",
                "--out",
                "o",
            ],
            "--data is for real-site scenarios",
        ),
        (
            vec![
                "dataset",
                "--scenario",
                "t_junction",
                "--split",
                "test",
                "--ids",
                "1",
                "--out",
                "o.csv",
            ],
            "cannot be used with",
        ),
        (
            vec!["simulate", "--scenario", "t_junction", "--seed", "1", "--out", f],
            "exists and is not a directory",
        ),
        (
            vec!["cosim", "--scenario", "t_junction", "--out", f],
            "exists and is not a directory",
        ),
        (
            vec!["cosim", "--scenario", "t_junction", "--seed", "8", "--seed", "8"],
            "--seed 8 is given twice",
        ),
        (
            vec![
                "dataset",
                "--scenario",
                "t_junction",
                "--recordings",
                "recs",
                "--duration",
                "5",
                "--ids",
                "1,1",
                "--out",
                "o.csv",
            ],
            "--ids 1 is given twice",
        ),
        (
            vec![
                "eval",
                "--scenario",
                "t_junction",
                "--recordings",
                "recs",
                "--duration",
                "5",
                "--ids",
                "8,9,8",
                "--out",
                "ev",
            ],
            "--ids 8 is given twice",
        ),
        (
            vec![
                "cosim",
                "--scenario",
                "t_junction",
                "--duration",
                "5",
                "--train-seeds",
                "1,1",
                "--seed",
                "8",
                "--out",
                "co",
            ],
            "--train-seeds 1 is given twice",
        ),
        (
            vec![
                "cosim",
                "--scenario",
                "t_junction",
                "--replay",
                missing.to_str().unwrap(),
            ],
            "77_tracks.csv: no such file",
        ),
        (
            vec!["verify", "--model", m, "--bound", "5"],
            "5 is not a probability in [0, 1]",
        ),
        (
            vec![
                "explain",
                "--model",
                m,
                "--features",
                "G9:straight_on:1,1,1,1,1,1,1,1,1",
            ],
            "the model has no goal G9 (its goals: G0, G1, G2)",
        ),
        (vec!["map", "info", d.to_str().unwrap()], "is a directory"),
        (
            vec![
                "simulate",
                "--scenario",
                "heckstrasse",
                "--seed",
                "1",
                "--out",
                "o",
            ],
            "scenarios/heckstrasse.toml: scenario 'heckstrasse' is not a SUMO scenario",
        ),
    ];
    for (args, want) in cases {
        let err = fails(d, &args);
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    // Nothing was written into the working directory.
    let left: Vec<_> = std::fs::read_dir(d)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name())
        .collect();
    assert_eq!(left.len(), 1, "{left:?}");
}

#[test]
fn eval_refuses_an_output_name_taken_by_a_directory_before_any_work() {
    // --out holds an earlier run's file and, under the last name `grit eval` writes, a
    // directory: the command is refused before it simulates the recordings or writes
    // anything, naming that path, and --out is left exactly as it was.
    let tmp = tempfile::tempdir().unwrap();
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/t_junction.json");
    let out = tmp.path().join("ev");
    let last = grit_sumo::pipeline::eval_dir_files(&out, true).pop().unwrap();
    assert!(last.ends_with("predictions_grit_no_dt.csv"), "{}", last.display());
    let before = take_with_a_directory(&out, &last, "metrics.csv");
    let o = grit(
        tmp.path(),
        &[
            "eval",
            "--scenario",
            "t_junction",
            "--model",
            model.to_str().unwrap(),
            "--recordings",
            "rec",
            "--duration",
            "60",
            "--ids",
            "7",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(tree(&out), before, "--out changed");
    assert_refused_as_directory(&o, &last);
    assert!(
        !tmp.path().join("rec").exists(),
        "recordings simulated before the check"
    );
}

#[test]
fn eval_on_recordings_without_samples_says_which_and_why() {
    // Five seconds of traffic: vehicles have entered, none has reached a goal, so there is
    // nothing to score.
    let tmp = tempfile::tempdir().unwrap();
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/t_junction.json");
    let err = fails(
        tmp.path(),
        &[
            "eval",
            "--scenario",
            "t_junction",
            "--model",
            model.to_str().unwrap(),
            "--recordings",
            "rec",
            "--duration",
            "5",
            "--ids",
            "7",
            "--out",
            "ev",
            "--no-timing",
        ],
    );
    assert!(
        err.contains("recordings 07 of scenario 't_junction' give no samples"),
        "{err}"
    );
    assert!(err.contains("--duration"), "{err}");
    // The vehicles are on the map: the count says so.
    let counts = err.split("; ").nth(1).unwrap_or("");
    let (on, of) = counts.split_once(" of ").unwrap_or(("", ""));
    let of: usize = of.split(' ').next().unwrap_or("").parse().unwrap_or(0);
    assert!(of > 0 && on.parse() == Ok(of), "{err}");
    assert!(
        counts.contains("vehicle tracks start on a lane of the map"),
        "{err}"
    );
    assert!(!tmp.path().join("ev").join("report.md").exists());
    // `grit dataset` on the same recording: the same refusal, and no CSV written.
    let err = fails(
        tmp.path(),
        &[
            "dataset",
            "--scenario",
            "t_junction",
            "--recordings",
            "rec",
            "--duration",
            "5",
            "--ids",
            "7",
            "--out",
            "d.csv",
        ],
    );
    assert!(
        err.contains("recordings 07 of scenario 't_junction' give no samples"),
        "{err}"
    );
    assert!(!tmp.path().join("d.csv").exists());
}

#[test]
fn refusals_leave_nothing_behind_and_say_what_is_wrong() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    // A broken model: refused before the output directory is made.
    std::fs::write(d.join("bad.json"), "{").unwrap();
    let err = fails(
        d,
        &[
            "cosim",
            "--scenario",
            "t_junction",
            "--seed",
            "8",
            "--duration",
            "5",
            "--model",
            "bad.json",
            "--out",
            "co",
        ],
    );
    assert!(err.contains("bad.json"), "{err}");
    assert!(
        !d.join("co").exists(),
        "an empty output directory was left behind"
    );
    // A recordings "directory" that is a file.
    std::fs::write(d.join("rec"), "not a directory").unwrap();
    let err = fails(
        d,
        &[
            "dataset",
            "--scenario",
            "t_junction",
            "--recordings",
            "rec",
            "--ids",
            "1",
            "--duration",
            "2",
            "--out",
            "a.csv",
        ],
    );
    assert!(err.contains("rec: exists and is not a directory"), "{err}");
    // A map without lanes says so (and its total length is 0.0, not -0.0).
    std::fs::write(
        d.join("empty.osm"),
        "<?xml version=\"1.0\"?>\n<osm version=\"0.6\"></osm>\n",
    )
    .unwrap();
    let out = ok(d, &["map", "info", "empty.osm", "--origin", "49,8.4"]);
    assert!(
        out.contains("problems:         1\n  the map has no lanes\n"),
        "{out}"
    );
    assert!(out.contains("total length:   0.0 m"), "{out}");
    // Lanelet2 has no roundabout marking: not a count of 0; no "()" without elements.
    assert!(
        out.contains("roundabout:     n/a (Lanelet2 maps do not mark roundabouts)"),
        "{out}"
    );
    assert!(
        out.contains("  regulatory:     0; 0 areas\n") && !out.contains("()"),
        "{out}"
    );
    // One block: the loader's facts sit before the problems, and the file is named once.
    let (facts, problems) = (
        out.find("Lanelet2:         UTM zone").unwrap(),
        out.find("problems:").unwrap(),
    );
    assert!(facts < problems, "{out}");
    assert_eq!(out.matches("empty.osm").count(), 1, "{out}");
}

#[test]
fn a_cached_recording_simulated_again_is_said() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let args = |duration: &'static str| {
        let o = grit(
            d,
            &[
                "dataset",
                "--scenario",
                "t_junction",
                "--recordings",
                "rec",
                "--duration",
                duration,
                "--ids",
                "2",
                "--out",
                "a.csv",
            ],
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stderr).unwrap()
    };
    // Missing: simulated without a word beyond the progress.
    assert!(!args("60").contains("re-simulating"));
    // The same request: cached.
    assert!(!args("60").contains("re-simulating"));
    // Another duration: the recording's files are replaced, and that is said.
    let err = args("64");
    assert!(
        err.contains("re-simulating recording 02 of scenario 't_junction' in rec: it was simulated with other parameters")
            && err.contains("its files there are replaced"),
        "{err}"
    );
}
