//! Runs the sumo binary on every SUMO scenario in `sumo_nets/` with its default demand and
//! checks the traffic: no teleports, no collisions, no gridlock, every goal reached by at
//! least 5 % of the arrived vehicles, vehicles wait (yield / queue) somewhere, and lane
//! changes into the turn lanes where the scenario has them.
//!
//! Simulated time per scenario: 300 s, or `GRIT_TRAFFIC_SECONDS` (the closing-note figures
//! were taken with 900). Set `GRIT_TRAFFIC_SEEDS=1,2,3` to run other seeds (default 1).
//! Skips with a message when no sumo binary is found.

use grit_sumo::scenario::synthetic::{self, DemandParams, RunReport, SimOptions, SumoOutputs, WaitStats};
use grit_sumo::scenario::Scenario;
use std::sync::Mutex;
use std::time::Instant;

/// One sumo process at a time (the machine has two cores shared by many).
static SUMO: Mutex<()> = Mutex::new(());

fn load(name: &str) -> Scenario {
    let dir = grit_sumo::util::repo_dir().join("sumo_nets").join(name);
    let path = dir.join("scenario.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut s: Scenario = toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    s.dir = dir;
    s
}

/// The SUMO installation of a binary (`<home>/bin/sumo`): passed to sumo as `SUMO_HOME` so
/// that it validates the generated routes file against SUMO's XML schema.
fn sumo_home(program: &std::path::Path) -> std::path::PathBuf {
    program.parent().and_then(|b| b.parent()).unwrap().to_path_buf()
}

/// What a scenario must show besides the common checks.
struct Expect {
    /// Lanes that lane changes must lead into (turn lanes), at least `min_turn_lane_changes`
    /// changes in total.
    turn_lanes: &'static [&'static str],
    /// Groups of vehicles that must yield or queue: origin arms (`south`) or
    /// origin–destination pairs (`east>south`); together, at least 10 % of their arrived
    /// vehicles must have waited (speed ≤ 0.1 m/s) and their mean waiting must exceed 0.5 s.
    yielding: &'static [&'static str],
}

fn run(name: &str, expect: Expect) {
    let Some(sumo) = synthetic::find_sumo_program("sumo") else {
        eprintln!("SKIP {name}: no sumo binary (set SUMO_HOME or install the eclipse-sumo 1.28.0 wheel into ~/.cache/grit-sumo)");
        return;
    };
    let seconds: f64 = std::env::var("GRIT_TRAFFIC_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300.0);
    let seeds: Vec<u64> = std::env::var("GRIT_TRAFFIC_SEEDS")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![1]);
    let scenario = load(name);
    let src = synthetic::sumo_source(&scenario).unwrap();
    let _guard = SUMO.lock().unwrap_or_else(|e| e.into_inner());
    for seed in seeds {
        let tmp = tempfile::tempdir().unwrap();
        let out_dir = match std::env::var_os("GRIT_TRAFFIC_KEEP") {
            Some(d) => std::path::PathBuf::from(d).join(format!("{name}_{seed}")),
            None => tmp.path().to_path_buf(),
        };
        std::fs::create_dir_all(&out_dir).unwrap();
        let routes = out_dir.join("demand.rou.xml");
        synthetic::write_demand(&scenario, &src.demand, &routes).unwrap();
        let mut opts = SimOptions::for_scenario(src, seed);
        opts.end = seconds;
        opts.outputs = SumoOutputs {
            statistics: Some(out_dir.join("stats.xml")),
            tripinfo: Some(out_dir.join("tripinfo.xml")),
            lanechange: Some(out_dir.join("lanechange.xml")),
            ..Default::default()
        };
        let args = synthetic::sumo_args(&scenario, &routes, &opts).unwrap();
        let t0 = Instant::now();
        let out = std::process::Command::new(&sumo)
            .env("SUMO_HOME", sumo_home(&sumo))
            .args(&args)
            .arg("--no-warnings")
            .arg("true")
            .output()
            .unwrap();
        let wall = t0.elapsed().as_secs_f64();
        assert!(
            out.status.success(),
            "{name}: sumo failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let r = RunReport::read(
            &scenario,
            opts.outputs.statistics.as_deref().unwrap(),
            opts.outputs.tripinfo.as_deref().unwrap(),
            opts.outputs.lanechange.as_deref(),
        )
        .unwrap();
        report(name, seed, seconds, wall, &r, expect.turn_lanes);

        assert_eq!(r.teleports, 0, "{name} seed {seed}: teleports");
        assert_eq!(r.collisions, 0, "{name} seed {seed}: collisions");
        assert!(
            !r.gridlocked(src.sim.gridlock_after),
            "{name} seed {seed}: gridlock (max waiting {:.1} s, backlog {})",
            r.max_waiting,
            r.backlog
        );
        assert!(
            r.arrived >= 20,
            "{name} seed {seed}: only {} vehicles arrived",
            r.arrived
        );
        assert_eq!(
            r.arrived_elsewhere, 0,
            "{name} seed {seed}: arrivals off the goal exits"
        );
        for g in 0..scenario.goals.len() {
            let n = r.arrived_per_goal.get(&g).copied().unwrap_or(0);
            assert!(
                n as f64 >= 0.05 * r.arrived as f64,
                "{name} seed {seed}: goal G{g} reached by {n} of {} arrived vehicles (< 5 %)",
                r.arrived
            );
        }
        let mut group = WaitStats::default();
        for key in expect.yielding {
            let w = if key.contains('>') {
                r.waiting_by_od.get(*key)
            } else {
                r.waiting_by_origin.get(*key)
            };
            group.merge(&w.copied().unwrap_or_default());
        }
        assert!(
            group.vehicles >= 10,
            "{name} seed {seed}: only {} vehicles in {:?}",
            group.vehicles,
            expect.yielding
        );
        assert!(
            group.waited_share() >= 0.10 && group.mean() > 0.5,
            "{name} seed {seed}: {:?}: {:.0} % waited, mean {:.2} s",
            expect.yielding,
            100.0 * group.waited_share(),
            group.mean()
        );
        if !expect.turn_lanes.is_empty() {
            let into: u64 = expect
                .turn_lanes
                .iter()
                .map(|l| r.lane_changes_to.get(*l).copied().unwrap_or(0))
                .sum();
            assert!(
                into >= 3,
                "{name} seed {seed}: only {into} lane changes into the turn lanes"
            );
        }
    }
}

fn report(name: &str, seed: u64, seconds: f64, wall: f64, r: &RunReport, turn_lanes: &[&str]) {
    let per_goal: Vec<String> = r
        .arrived_per_goal
        .iter()
        .map(|(g, n)| format!("G{g} {n} ({:.0} %)", 100.0 * *n as f64 / r.arrived.max(1) as f64))
        .collect();
    let waits: Vec<String> = r
        .waiting_by_od
        .iter()
        .map(|(k, w)| format!("{k} {:.1} s/{:.0} %", w.mean(), 100.0 * w.waited_share()))
        .collect();
    let into: u64 = turn_lanes
        .iter()
        .map(|l| r.lane_changes_to.get(*l).copied().unwrap_or(0))
        .sum();
    println!(
        "{name} seed {seed}: {seconds} s simulated in {wall:.2} s wall ({:.0}x real time; sumo: {}), \
         inserted {}, arrived {}, running {}, backlog {}, teleports {}, collisions {}, emergency stops {}, emergency braking {}, \
         max waiting {:.1} s; goals: {}; waiting by OD (mean/share waited): {}; lane changes {} ({} into turn lanes)",
        seconds / wall,
        r.real_time_factor.map(|f| format!("{f:.0}x")).unwrap_or_else(|| "-".into()),
        r.inserted,
        r.arrived,
        r.running,
        r.backlog,
        r.teleports,
        r.collisions,
        r.emergency_stops,
        r.emergency_braking,
        r.max_waiting,
        per_goal.join(", "),
        waits.join(", "),
        r.lane_changes,
        into
    );
}

#[test]
fn t_junction_traffic() {
    run(
        "t_junction",
        Expect {
            turn_lanes: &["M2C_1"],
            yielding: &["south", "east>south"],
        },
    );
}

#[test]
fn crossroad_marked_traffic() {
    run(
        "crossroad_marked",
        Expect {
            turn_lanes: &["M2CE_1", "M2CN_1", "M2CS_1", "M2CW_1"],
            yielding: &["north", "south", "east>south", "west>north"],
        },
    );
}

#[test]
fn crossroad_unmarked_traffic() {
    run(
        "crossroad_unmarked",
        Expect {
            turn_lanes: &[],
            yielding: &["north", "east", "south", "west"],
        },
    );
}

#[test]
fn roundabout_traffic() {
    run(
        "roundabout",
        Expect {
            turn_lanes: &[],
            yielding: &["north", "east", "south", "west"],
        },
    );
}

/// Runs sumo once on a scenario with the given demand; returns the report and the tripinfo
/// text without its header comment.
fn run_once(name: &str, params: &DemandParams, seed: u64, seconds: f64) -> Option<(RunReport, String)> {
    let sumo = synthetic::find_sumo_program("sumo")?;
    let scenario = load(name);
    let src = synthetic::sumo_source(&scenario).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let routes = tmp.path().join("demand.rou.xml");
    synthetic::write_demand(&scenario, params, &routes).unwrap();
    let mut opts = SimOptions::for_scenario(src, seed);
    opts.end = seconds;
    opts.outputs = SumoOutputs {
        statistics: Some(tmp.path().join("stats.xml")),
        tripinfo: Some(tmp.path().join("tripinfo.xml")),
        ..Default::default()
    };
    let args = synthetic::sumo_args(&scenario, &routes, &opts).unwrap();
    let _guard = SUMO.lock().unwrap_or_else(|e| e.into_inner());
    let out = std::process::Command::new(&sumo)
        .env("SUMO_HOME", sumo_home(&sumo))
        .args(&args)
        .args(["--no-warnings", "true"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let r = RunReport::read(
        &scenario,
        opts.outputs.statistics.as_deref().unwrap(),
        opts.outputs.tripinfo.as_deref().unwrap(),
        None,
    )
    .unwrap();
    let trips = std::fs::read_to_string(opts.outputs.tripinfo.as_deref().unwrap()).unwrap();
    Some((r, synthetic::strip_net_header(&trips).to_string()))
}

#[test]
fn same_seed_same_trips_different_seed_different_trips() {
    let s = load("t_junction");
    let p = (*synthetic::sumo_source(&s).unwrap().demand).clone();
    let Some((_, a)) = run_once("t_junction", &p, 3, 120.0) else {
        eprintln!("SKIP: no sumo binary");
        return;
    };
    let (_, b) = run_once("t_junction", &p, 3, 120.0).unwrap();
    let (_, c) = run_once("t_junction", &p, 4, 120.0).unwrap();
    assert!(a.contains("<tripinfo "), "no trips in 120 s");
    assert_eq!(a, b, "same seed, different trips");
    assert_ne!(a, c, "different seeds, same trips");
}

#[test]
fn overload_is_reported_as_gridlock() {
    // Eight times the default demand at the right-before-left crossroad jams the entries:
    // the run report must say so (teleporting is off, so nothing hides the jam).
    let s = load("crossroad_unmarked");
    let src = synthetic::sumo_source(&s).unwrap();
    let mut p = (*src.demand).clone();
    p.density_scale = 8.0;
    let Some((r, _)) = run_once("crossroad_unmarked", &p, 1, 300.0) else {
        eprintln!("SKIP: no sumo binary");
        return;
    };
    println!(
        "overload: inserted {}, backlog {}, max waiting {:.1} s, teleports {}",
        r.inserted, r.backlog, r.max_waiting, r.teleports
    );
    assert_eq!(r.teleports, 0);
    assert!(r.gridlocked(src.sim.gridlock_after));
}
