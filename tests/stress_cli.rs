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
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let a = dir.path().join("a");
    let b = dir.path().join("b");
    let text = run("2", &a);
    assert!(text.contains("density=0.5"), "{text}");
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
    assert_eq!(header.last(), Some(&"seed_list"));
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
        assert_eq!(row.split(',').next_back(), Some(&*seed.to_string()), "{row}");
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
