//! `grit simulate` end to end (each run is its own process, so SUMO runs never overlap):
//! files written, same seed → same bytes, different seed → different traffic, a short run
//! per scenario without teleports or gridlock and with every goal reached, bad input.

use std::path::Path;

#[path = "support/outdir.rs"]
mod outdir;
use outdir::*;
use std::process::{Command, Output};

const SCENARIOS: [&str; 4] = [
    "t_junction",
    "crossroad_marked",
    "crossroad_unmarked",
    "roundabout",
];

fn grit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(args)
        .env_remove("RUST_LOG")
        .output()
        .expect("grit runs")
}

fn simulate(scenario: &str, seed: u32, duration: f64, out: &Path, extra: &[&str]) -> serde_json::Value {
    let seed = seed.to_string();
    let duration = duration.to_string();
    let mut args = vec![
        "simulate",
        "--scenario",
        scenario,
        "--seed",
        &seed,
        "--duration",
        &duration,
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = grit(&args);
    assert!(
        o.status.success(),
        "grit {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("teleports") && stdout.contains("gridlock"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The summary without its wall-clock figures (which differ between runs).
fn without_timing(mut v: serde_json::Value) -> serde_json::Value {
    let m = v.as_object_mut().unwrap();
    assert!(m.remove("wall_s").is_some() && m.remove("sim_per_wall").is_some());
    v
}

#[test]
fn same_seed_same_bytes_different_seed_different_traffic() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b, c) = (tmp.path().join("a"), tmp.path().join("b"), tmp.path().join("c"));
    let sa = simulate("crossroad_unmarked", 4, 60.0, &a, &[]);
    let sb = simulate("crossroad_unmarked", 4, 60.0, &b, &[]);
    let sc = simulate("crossroad_unmarked", 5, 60.0, &c, &[]);
    let names = files(&a);
    assert_eq!(
        names,
        [
            "04_recordingMeta.csv",
            "04_tracks.csv",
            "04_tracksMeta.csv",
            "crossroad_unmarked.net.xml",
            "map.svg",
            "summary.json"
        ]
    );
    assert_eq!(names, files(&b));
    for f in names.iter().filter(|f| *f != "summary.json") {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{f} differs between two runs with the same seed");
    }
    assert_eq!(without_timing(sa.clone()), without_timing(sb));
    // The copied net is the scenario's own.
    let net = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("sumo_nets/crossroad_unmarked/crossroad_unmarked.net.xml"),
    )
    .unwrap();
    assert_eq!(std::fs::read(a.join("crossroad_unmarked.net.xml")).unwrap(), net);
    assert!(std::fs::read_to_string(a.join("map.svg")).unwrap().contains("G3"));

    // Another seed: other traffic (the tracks differ, not just the recording id).
    let ta = std::fs::read_to_string(a.join("04_tracks.csv")).unwrap();
    let tc = std::fs::read_to_string(c.join("05_tracks.csv")).unwrap();
    let strip = |t: &str| -> Vec<String> {
        t.lines()
            .skip(1)
            .map(|l| l.split_once(',').unwrap().1.to_string())
            .collect()
    };
    assert_ne!(strip(&ta), strip(&tc));
    let ma = std::fs::read_to_string(a.join("04_tracksMeta.csv")).unwrap();
    let mc = std::fs::read_to_string(c.join("05_tracksMeta.csv")).unwrap();
    assert_ne!(strip(&ma), strip(&mc), "the vehicles' departures differ");
    assert_eq!(sc["seed"], 5);
    assert_eq!(sa["recording_id"], 4);

    // The recording loads through the inD reader.
    let rec = grit_sumo::data::read_recording(&a, 4).unwrap();
    assert_eq!(rec.tracks.len() as u64, sa["tracks"].as_u64().unwrap());
}

#[test]
fn short_run_per_scenario_no_teleports_every_goal_reached() {
    let tmp = tempfile::tempdir().unwrap();
    for s in SCENARIOS {
        let out = tmp.path().join(s);
        let sum = simulate(s, 1, 120.0, &out, &[]);
        assert_eq!(sum["teleports"], 0, "{s}: {sum}");
        assert_eq!(sum["gridlock"], false, "{s}: {sum}");
        let inserted = sum["inserted"].as_u64().unwrap();
        assert!(inserted > 20, "{s}: only {inserted} vehicles in 120 s");
        let goals = sum["goals"].as_array().unwrap();
        // Every vehicle that left the network passed a goal on its way out (goals sit on the
        // exits, before the end of the exit edge).
        let reached: u64 = goals.iter().map(|g| g["vehicles"].as_u64().unwrap()).sum();
        assert!(reached >= sum["arrived"].as_u64().unwrap(), "{s}: {sum}");
        let scenario = grit_sumo::scenario::Scenario::by_name(s).unwrap();
        assert_eq!(goals.len(), scenario.goals.len());
        for g in goals {
            assert!(
                g["vehicles"].as_u64().unwrap() > 0,
                "{s}: goal {} reached by nobody: {sum}",
                g["name"]
            );
        }
    }
}

#[test]
fn stress_options_change_the_demand() {
    let tmp = tempfile::tempdir().unwrap();
    let base = simulate("t_junction", 2, 60.0, &tmp.path().join("base"), &[]);
    // Nearly all traffic to G2 (the side road); the side road's own vehicles still go to G0/G1
    // (a zero share for both is refused: they would have no destination).
    let only_g2 = simulate(
        "t_junction",
        2,
        60.0,
        &tmp.path().join("g2"),
        &[
            "--goal-shares",
            "0.05,0.05,1",
            "--density",
            "2",
            "--sigma",
            "0.2",
            "--speed-dev",
            "0.05",
        ],
    );
    let g = |s: &serde_json::Value, i: usize| s["goals"][i]["vehicles"].as_u64().unwrap();
    assert!(g(&only_g2, 2) > g(&base, 2), "{only_g2}");
    let share = |s: &serde_json::Value, i: usize| s["goals"][i]["share"].as_f64().unwrap();
    assert!(
        share(&only_g2, 2) > 0.6 && share(&only_g2, 2) > share(&base, 2) + 0.2,
        "{only_g2}"
    );
    assert!(only_g2["inserted"].as_u64().unwrap() > base["inserted"].as_u64().unwrap());
    // --per-arm: no traffic from the side road and the east → everything comes from the west.
    let west = simulate(
        "t_junction",
        2,
        60.0,
        &tmp.path().join("west"),
        &["--per-arm", "south=0,east=0"],
    );
    assert_eq!(g(&west, 1), 0, "nobody reaches the west exit: {west}");
    assert!(g(&west, 0) > 0 && g(&west, 2) > 0, "{west}");
}

#[test]
fn bad_input_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("x");
    let o = out.to_str().unwrap();
    let cases: [(&[&str], &str); 6] = [
        (
            &[
                "simulate",
                "--scenario",
                "nowhere",
                "--seed",
                "1",
                "--duration",
                "5",
                "--out",
                o,
            ],
            "unknown scenario 'nowhere'",
        ),
        (
            &[
                "simulate",
                "--scenario",
                "t_junction",
                "--seed",
                "1",
                "--duration",
                "5",
                "--out",
                o,
                "--goal-shares",
                "1,2",
            ],
            "3 goals",
        ),
        (
            &[
                "simulate",
                "--scenario",
                "t_junction",
                "--seed",
                "1",
                "--duration",
                "5",
                "--out",
                o,
                "--goal-shares",
                "1,x,2",
            ],
            "invalid float",
        ),
        (
            &[
                "simulate",
                "--scenario",
                "t_junction",
                "--seed",
                "1",
                "--duration",
                "5",
                "--out",
                o,
                "--per-arm",
                "north=100",
            ],
            "unknown arm 'north'",
        ),
        (
            &[
                "simulate",
                "--scenario",
                "t_junction",
                "--seed",
                "1",
                "--duration=-5",
                "--out",
                o,
            ],
            "-5 s is not in (0, 10000000] simulated seconds",
        ),
        (
            &[
                "simulate",
                "--scenario",
                "t_junction",
                "--seed",
                "1",
                "--duration",
                "5",
                "--out",
                o,
                "--sigma",
                "3",
            ],
            "sigma",
        ),
    ];
    let refused = |args: &[&str], expected: &str| {
        let r = grit(args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success(), "{args:?} succeeded");
        assert!(
            err.contains(expected),
            "{args:?}: expected '{expected}' in: {err}"
        );
    };
    for (args, expected) in cases {
        refused(args, expected);
    }
    // Traffic settings and seeds out of range (the ranges of batch manifests), on every
    // command that takes them, before any work: a huge density would only queue vehicles.
    // Each is `grit <command> --scenario t_junction --out o <rest>`.
    let stress = ["--sweep", "density=1", "--seeds", "1"];
    let range_cases: [(&str, Vec<&str>, &str); 18] = [
        // A density of 0 (no traffic) is refused on every command, as a stress sweep refuses
        // it; a duration between two steps too (a recording has a frame per step).
        (
            "simulate",
            vec!["--seed", "1", "--density", "0"],
            "density must be > 0, got 0",
        ),
        ("cosim", vec!["--density", "0"], "density must be > 0, got 0"),
        (
            "simulate",
            vec!["--seed", "1", "--duration", "10.01"],
            "duration 10.01 s is not a whole number of 0.04 s steps (a recording has one frame per step): use 10 or 10.04 s",
        ),
        (
            "cosim",
            vec!["--duration", "0.5"],
            "duration 0.5 s is not a whole number of 0.04 s steps (a recording has one frame per step): use 0.48 or 0.52 s",
        ),
        (
            "stress",
            vec!["--sweep", "density=1", "--seeds", "1", "--duration", "10.01"],
            // Every setting's duration: not blamed on the first setting.
            "error: duration 10.01 s is not a whole number",
        ),
        // A negative number is the option's value, refused with its range, not taken for an
        // option clap does not know (`unexpected argument '-5'`).
        (
            "simulate",
            vec!["--seed", "1", "--duration", "-5"],
            "-5 s is not in (0, 10000000] simulated seconds",
        ),
        (
            "cosim",
            vec!["--duration", "-inf"],
            "-inf s is not in (0, 10000000] simulated seconds",
        ),
        (
            "simulate",
            vec!["--seed", "1", "--goal-shares", "-1,1,1"],
            "goal shares must be finite numbers ≥ 0, got -1",
        ),
        (
            "stress",
            vec!["--sweep", "density=1", "--seeds", "-1"],
            "\"-1\" is not a positive integer",
        ),
        (
            "simulate",
            vec!["--seed", "1", "--density", "1e5"],
            "density 100000 is outside [0, 1000]",
        ),
        (
            "simulate",
            vec!["--seed", "1", "--density", "-1"],
            "density -1 is outside [0, 1000]",
        ),
        (
            "simulate",
            vec!["--seed", "2147483648"],
            "SUMO takes seeds up to 2147483647",
        ),
        (
            "cosim",
            vec!["--speed-dev", "11"],
            "speed_dev 11 is outside [0, 10]",
        ),
        ("cosim", vec!["--every", "0"], "must be at least 1"),
        (
            "stress",
            vec!["--sweep", "density=1e9", "--seeds", "1"],
            "density 1000000000 is outside [0, 1000]",
        ),
        (
            "stress",
            [&stress[..], &["--every", "0"]].concat(),
            "must be at least 1",
        ),
        (
            "stress",
            [&stress[..], &["--workers", "0"]].concat(),
            "must be at least 1",
        ),
        (
            "stress",
            vec!["--sweep", "density=1", "--seeds", "100000"],
            "100000 is more than 10000",
        ),
    ];
    let sim_run = vec![
        "sim",
        "run",
        "--net",
        "sumo_nets/t_junction/t_junction.net.xml",
        "--seed",
        "3000000000",
    ];
    let all = range_cases
        .iter()
        .map(|(cmd, rest, want)| {
            (
                [&[*cmd, "--scenario", "t_junction", "--out", o][..], rest].concat(),
                *want,
            )
        })
        .chain([(sim_run, "SUMO takes seeds up to 2147483647")]);
    for (args, expected) in all {
        refused(&args, expected);
    }
    assert!(!out.exists(), "nothing is written on bad input");
}

#[test]
fn demand_limits_and_repeated_arms_are_refused() {
    // Each is refused at once, before SUMO runs: vehicles per hour of an arm above the limit,
    // an arm given twice, and a demand (vehicles per hour × density × duration) of more
    // vehicles than a run may have (a SUMO run keeps every vehicle it cannot insert).
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("x");
    let o = out.to_str().unwrap();
    let cases: [(Vec<&str>, &[&str]); 6] = [
        (
            vec!["--duration", "5", "--per-arm", "west=1e308"],
            &["west=1e308", "vehicles per hour must lie in [0, 100000]"],
        ),
        (
            vec!["--duration", "5", "--per-arm", "east=10,west=1e9"],
            &["west=1e9", "vehicles per hour must lie in [0, 100000]"],
        ),
        (
            vec!["--duration", "5", "--per-arm", "west=100,west=200"],
            &["--per-arm: arm 'west' is given twice"],
        ),
        (
            vec![
                "--duration",
                "5",
                "--per-arm",
                "west=100",
                "--per-arm",
                "west=200",
            ],
            &["--per-arm: arm 'west' is given twice"],
        ),
        // 1100 veh/h × 1000 × 400 s ≈ 122 000 vehicles.
        (
            vec!["--duration", "400", "--density", "1000"],
            &["about 122222 vehicles", "limit of 100000 vehicles per run"],
        ),
        // 1100 veh/h × 400 000 s ≈ 122 000 vehicles too.
        (
            vec!["--duration", "400000"],
            &["about 122222 vehicles", "limit of 100000 vehicles per run"],
        ),
    ];
    for (rest, wants) in cases {
        let args = [
            &["simulate", "--scenario", "t_junction", "--seed", "1", "--out", o][..],
            &rest,
        ]
        .concat();
        let r = grit(&args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success(), "{args:?} succeeded");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        for want in wants {
            assert!(err.contains(want), "{args:?}: expected '{want}' in: {err}");
        }
    }
    assert!(!out.exists(), "nothing is written on bad input");
}

#[test]
fn an_output_name_taken_by_a_directory_is_refused_before_anything_is_written() {
    // An --out holding an earlier run's file and, under one of the output names, a directory:
    // the run is refused at once, naming that path, and --out is left exactly as it was (no
    // new recording beside the old files, no temporary file).
    for taken in [
        "summary.json",
        "map.svg",
        "t_junction.net.xml",
        "03_tracks.csv",
        "03_recordingMeta.csv",
    ] {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        let before = take_with_a_directory(&out, &out.join(taken), "03_tracksMeta.csv");
        let o = grit(&[
            "simulate",
            "--scenario",
            "t_junction",
            "--seed",
            "3",
            "--duration",
            "5",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(!o.status.success(), "{taken}: accepted");
        let err = String::from_utf8_lossy(&o.stderr);
        let want = format!(
            "{}: exists and is a directory, where a file is to be written",
            out.join(taken).display()
        );
        assert!(err.contains(&want), "{taken}: '{want}' not in: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(tree(&out), before, "{taken}: --out changed");
    }
}
