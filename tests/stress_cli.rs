//! `grit stress` end to end on a tiny grid (2 settings × 1 seed, short runs in worker
//! processes): table, per-fraction table and plot written; the same with 1 and 2 workers.

use grit_sumo::cosim;
use grit_sumo::scenario::Scenario;
use grit_sumo::sumo::test_lock;
#[path = "support/outdir.rs"]
mod outdir;
use outdir::*;

#[test]
fn tiny_grid_writes_table_and_plot_independent_of_workers() {
    let scenario = Scenario::by_name("t_junction").unwrap();
    let pm = cosim::prepared_map(&scenario).unwrap();
    let model = {
        let _g = test_lock();
        cosim::train_on_simulations(&scenario, &pm, &[1], 60.0).unwrap()
    };
    let dir = tempfile::tempdir().unwrap();
    let mpath = dir.path().join("m.json");
    model.save(&mpath).unwrap();
    let exe = env!("CARGO_BIN_EXE_grit");
    let run = |workers: &str, out: &std::path::Path| {
        let o = std::process::Command::new(exe)
            .args([
                "stress",
                "--scenario",
                "t_junction",
                "--sweep",
                "density=0.5,1.5",
                "--seeds",
                "1",
                "--duration",
                "40",
                "--model",
                mpath.to_str().unwrap(),
                "--workers",
                workers,
                "--out",
                out.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let a = dir.path().join("a");
    let b = dir.path().join("b");
    let (text, err) = run("2", &a);
    assert!(text.contains("density=0.5"), "{text}");
    // Not on a terminal: a line per finished run, for log files.
    assert!(err.contains("2 runs of 40 s on 2 workers"), "{err}");
    for k in 1..=2 {
        assert!(err.contains(&format!("[{k}/2] density=")), "{err}");
    }
    for f in grit_sumo::stress::REPORT_FILES {
        assert!(a.join(f).is_file(), "{f} missing");
    }
    // The names `grit stress` checks before it runs are exactly the files it wrote.
    assert_eq!(names_in(&a), names_of(&grit_sumo::stress::report_files(&a)));
    let table = std::fs::read_to_string(a.join("stress.csv")).unwrap();
    let rows: Vec<&str> = table.lines().collect();
    assert_eq!(rows.len(), 3, "{table}");
    assert!(
        rows[1].starts_with("0.5,") && rows[2].starts_with("1.5,"),
        "{table}"
    );
    // The seeds of each setting's replicates, as derived, in the table and the summary.
    let header: Vec<&str> = rows[0].split(',').collect();
    assert_eq!(header[header.len() - 2..], ["seed_list", "failed_seed_list"]);
    let summary = std::fs::read_to_string(a.join("summary.txt")).unwrap();
    for (row, density) in [(rows[1], 0.5), (rows[2], 1.5)] {
        let sc = grit_sumo::scenario::Scenario::by_name("t_junction").unwrap();
        let demand = &grit_sumo::scenario::synthetic::sumo_source(&sc).unwrap().demand;
        let setting = grit_sumo::stress::Setting {
            density,
            sigma: demand.sigma,
            speed_dev: demand.speed_dev,
        };
        let seed = grit_sumo::stress::derive_seed("t_junction", &setting, 0);
        assert!(row.ends_with(&format!(",{seed},")), "{row}");
        assert!(summary.contains(&format!("seeds {seed}\n")), "{summary}");
    }
    // More traffic, more vehicles.
    let vehicles = |r: &str| r.split(',').nth(4).unwrap().parse::<u64>().unwrap();
    assert!(vehicles(rows[2]) > vehicles(rows[1]), "{table}");
    let pf = std::fs::read_to_string(a.join("stress_per_fraction.csv")).unwrap();
    assert_eq!(pf.lines().count(), 1 + 2 * 2 * 11, "{pf}");
    let svg = std::fs::read_to_string(a.join("stress.svg")).unwrap();
    assert!(svg.contains("d=0.5") && svg.contains("d=1.5"));
    // The per-setting plot labels its bars by the swept parameter only.
    let bars = std::fs::read_to_string(a.join("stress_settings.svg")).unwrap();
    assert!(bars.contains("d=0.5") && bars.contains("d=1.5") && !bars.contains("σ="));
    run("1", &b);
    assert_eq!(table, std::fs::read_to_string(b.join("stress.csv")).unwrap());
    assert_eq!(
        bars,
        std::fs::read_to_string(b.join("stress_settings.svg")).unwrap()
    );

    // Bad sweeps and a model for another scenario fail with a message.
    let o = std::process::Command::new(exe)
        .args([
            "stress",
            "--scenario",
            "t_junction",
            "--sweep",
            "densty=1",
            "--model",
            mpath.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown key"));
    let o = std::process::Command::new(exe)
        .args([
            "stress",
            "--scenario",
            "roundabout",
            "--sweep",
            "density=1",
            "--model",
            mpath.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("trained for scenario"));
}

#[test]
fn an_output_name_taken_by_a_directory_is_refused_before_any_run() {
    // --out holds an earlier run's file and, under the last name `grit stress` writes, a
    // directory: the command is refused before it runs anything, naming that path, and --out
    // is left exactly as it was.
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("st");
    let last = grit_sumo::stress::report_files(&out).pop().unwrap();
    assert!(last.ends_with("summary.txt"), "{}", last.display());
    let before = take_with_a_directory(&out, &last, "stress.csv");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_grit"))
        .args([
            "stress",
            "--scenario",
            "t_junction",
            "--sweep",
            "density=0.5",
            "--seeds",
            "1",
            "--duration",
            "5",
            "--workers",
            "1",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(tree(&out), before, "--out changed");
    assert_refused_as_directory(&o, &last);
}

#[test]
fn a_setting_whose_run_would_be_refused_stops_stress_before_any_run() {
    // density 1000 for 1000 s asks for about 305 556 vehicles, more than a run may have: the
    // setting is named, as `grit batch` names it, no worker starts and nothing is written.
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("st");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_grit"))
        .args([
            "stress",
            "--scenario",
            "t_junction",
            "--sweep",
            "density=1000",
            "--seeds",
            "1",
            "--duration",
            "1000",
            "--workers",
            "1",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("setting density=1000,sigma=0.5,speed_dev=0.1: scenario 't_junction': the demand asks for about 305556 vehicles")
            && err.contains("limit of 100000 vehicles per run"),
        "{err}"
    );
    assert!(
        !err.contains("grit worker") && !err.contains("jobs failed"),
        "{err}"
    );
    assert!(!out.exists(), "nothing is written");
}

/// A stand-in for `grit cosim-worker` (a shell script): a replicate whose seed is in `fail`
/// fails with `boom <seed>`, every other one returns 4 vehicles, 3 of them scored, and no
/// samples.
fn fake_worker(dir: &std::path::Path, fail: &[u64]) -> grit_sumo::sumo::worker::WorkerPool {
    use std::os::unix::fs::PermissionsExt;
    let result = grit_sumo::stress::StressJobResult {
        grit: vec![],
        no_dt: vec![],
        vehicles: 4,
        scored_vehicles: 3,
        overhead: Default::default(),
    };
    let mut script = String::from("#!/bin/sh\njob=$(cat)\ncase \"$job\" in\n");
    for s in fail {
        script.push_str(&format!(
            "  *'\"seed\":{s},'*) echo 'GRIT-WORKER-RESULT {{\"err\":\"boom {s}\"}}'; exit 1;;\n"
        ));
    }
    script.push_str(&format!(
        "esac\necho 'GRIT-WORKER-RESULT {{\"ok\":{}}}'\n",
        serde_json::to_string(&result).unwrap()
    ));
    let exe = dir.join("fake-worker.sh");
    std::fs::write(&exe, script).unwrap();
    std::fs::set_permissions(&exe, std::fs::Permissions::from_mode(0o755)).unwrap();
    grit_sumo::sumo::worker::WorkerPool::new(exe, 2)
}

#[test]
fn failed_replicates_keep_their_seeds_in_the_report_and_all_failed_is_no_report() {
    use grit_sumo::stress::{self, Setting, StressError};
    let scenario = Scenario::by_name("t_junction").unwrap();
    let model = grit_sumo::util::repo_dir().join("models/t_junction.json");
    let demand = &grit_sumo::scenario::synthetic::sumo_source(&scenario)
        .unwrap()
        .demand;
    let settings: Vec<Setting> = [0.5, 1.5]
        .map(|density| Setting {
            density,
            sigma: demand.sigma,
            speed_dev: demand.speed_dev,
        })
        .to_vec();
    let seed = |s: usize, r: u32| stress::derive_seed("t_junction", &settings[s], r);
    let tmp = tempfile::tempdir().unwrap();
    // Replicate 1 of the second setting fails: its seed is listed as failed, beside the seed
    // that ran, in the table and the summary, with its error.
    let pool = fake_worker(tmp.path(), &[seed(1, 1)]);
    let report = stress::run_stress(&scenario, &model, &settings, 2, 5.0, 1, &pool).unwrap();
    assert_eq!(report.settings[0].seeds, [seed(0, 0), seed(0, 1)]);
    assert!(report.settings[0].failed_seeds.is_empty());
    assert_eq!(report.settings[1].seeds, [seed(1, 0)]);
    assert_eq!(report.settings[1].failed_seeds, [seed(1, 1)]);
    assert_eq!(report.settings[1].vehicles, 4);
    // Vehicles are summed over a setting's replicates that ran.
    assert_eq!(report.settings[0].vehicles, 8);
    assert_eq!(
        (
            report.settings[0].scored_vehicles,
            report.settings[1].scored_vehicles
        ),
        (6, 3)
    );
    // A duration that is no positive number of seconds is refused before any replicate runs.
    for (d, shown) in [
        (0.0, "0"),
        (-5.0, "-5"),
        (f64::INFINITY, "inf"),
        (f64::NAN, "NaN"),
    ] {
        match stress::run_stress(&scenario, &model, &settings, 2, d, 1, &pool) {
            Err(grit_sumo::Error::Stress(e @ StressError::Param(_))) => {
                assert_eq!(
                    e.to_string(),
                    format!("stress: duration must be > 0 s, got {shown}")
                )
            }
            other => panic!("duration {d}: {other:?}"),
        }
    }
    assert_eq!(report.failures.len(), 1);
    let out = tmp.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let (_, summary) = stress::write_stress_report(&out, &report).unwrap();
    assert!(
        summary.contains(&format!("seeds {}; failed {}\n", seed(1, 0), seed(1, 1))),
        "{summary}"
    );
    assert!(
        summary.contains(&format!("seed {}: boom {}", seed(1, 1), seed(1, 1))),
        "{summary}"
    );
    let table = std::fs::read_to_string(out.join("stress.csv")).unwrap();
    let rows: Vec<Vec<&str>> = table.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows[0][rows[0].len() - 2..], ["seed_list", "failed_seed_list"]);
    assert_eq!(
        rows[2][rows[2].len() - 2..],
        [seed(1, 0).to_string(), seed(1, 1).to_string()]
    );
    assert_eq!(rows[2][3], "1", "replicates that ran: {table}");
    assert_eq!(
        rows[1].last().unwrap(),
        &"",
        "no failed seed in the first setting: {table}"
    );
    // Every replicate fails: nothing to report, the error names the first failure.
    let all: Vec<u64> = (0..2)
        .flat_map(|s| (0..2).map(move |r| (s, r)))
        .map(|(s, r)| seed(s, r))
        .collect();
    let pool = fake_worker(tmp.path(), &all);
    match stress::run_stress(&scenario, &model, &settings, 2, 5.0, 1, &pool) {
        Err(grit_sumo::Error::Stress(e @ StressError::Failed { n: 4, total: 4, .. })) => {
            let msg = e.to_string();
            assert!(
                msg.contains(&format!(
                    "density=0.5,sigma=0.5,speed_dev=0.1 seed {}: boom",
                    seed(0, 0)
                )),
                "{msg}"
            );
        }
        other => panic!("{other:?}"),
    }
}
