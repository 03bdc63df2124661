//! Online scoring in a live SUMO run (`grit_sumo::cosim`): per-fraction metrics, agreement with
//! the offline evaluation of a recording of the same run, replay of a recorded vehicle with
//! moveToXY, and bad input. SUMO runs are serialised with `sumo::test_lock`.

use grit_sumo::cosim::{self, CosimConfig, CosimError, ReplayTrack};
use grit_sumo::dataset::label_track;
use grit_sumo::map::PreparedMap;
use grit_sumo::scenario::Scenario;
use grit_sumo::simulate::{simulate_scenario, SimulateParams};
use grit_sumo::sumo::test_lock;
use grit_sumo::tree::GritModel;
use std::path::Path;

#[path = "support/outdir.rs"]
mod outdir;
use outdir::*;
use std::sync::OnceLock;

const SCENARIO: &str = "t_junction";
const RUN_S: f64 = 90.0;

struct Setup {
    scenario: Scenario,
    pm: PreparedMap,
    model: GritModel,
}

/// A model trained on two short simulated training runs (seeds 1, 2).
fn setup() -> &'static Setup {
    static S: OnceLock<Setup> = OnceLock::new();
    S.get_or_init(|| {
        let scenario = Scenario::by_name(SCENARIO).unwrap();
        let pm = cosim::prepared_map(&scenario).unwrap();
        let model = {
            let _g = test_lock();
            cosim::train_on_simulations(&scenario, &pm, &[1, 2], RUN_S).unwrap()
        };
        Setup { scenario, pm, model }
    })
}

fn config(s: &Setup, seed: u64) -> CosimConfig {
    let mut cfg = CosimConfig::for_scenario(&s.scenario, seed).unwrap();
    cfg.duration = RUN_S;
    cfg
}

#[test]
fn online_scores_equal_offline_eval_of_the_recording() {
    let s = setup();
    let _g = test_lock();
    let cfg = config(s, 8);
    let run = cosim::run_cosim(&s.scenario, &s.pm, &s.model, &cfg, |_, _| {}).unwrap();
    assert!(
        run.scored_vehicles >= 10,
        "only {} vehicles scored",
        run.scored_vehicles
    );
    assert_eq!(run.grit.len(), run.no_dt.len());
    let evals = cosim::evaluate_runs(std::slice::from_ref(&run)).unwrap();
    // Per-fraction metrics: every bin has one sample per scored vehicle.
    for e in &evals {
        assert_eq!(e.bins.len(), 11);
        for b in &e.bins {
            assert_eq!(b.n as u64, run.scored_vehicles, "{}", e.method);
            assert!((0.0..=1.0).contains(&b.accuracy.mean));
            assert!((0.0..=1.0).contains(&b.norm_entropy.mean));
        }
    }

    // The offline path on a recording of the same run.
    let mut p = SimulateParams::for_scenario(&s.scenario, 8).unwrap();
    p.duration = RUN_S;
    p.demand = cfg.demand.clone();
    let (rec, _) = simulate_scenario(&s.scenario, &p, |_, _| {}).unwrap();
    let (g, n) = cosim::offline_samples(&s.scenario, &s.pm, &s.model, &[rec]).unwrap();
    assert_eq!(cosim::sample_differences(&run.grit, &g), (0, 0, 0));
    assert_eq!(cosim::sample_differences(&run.no_dt, &n), (0, 0, 0));
    let off = [
        grit_sumo::eval::evaluate(cosim::METHOD_GRIT, &g).unwrap(),
        grit_sumo::eval::evaluate(cosim::METHOD_NO_DT, &n).unwrap(),
    ];
    for (a, b) in evals.iter().zip(&off) {
        for (x, y) in a.bins.iter().zip(&b.bins) {
            assert_eq!(x.n, y.n);
            assert_eq!(x.accuracy.mean, y.accuracy.mean);
            assert_eq!(x.norm_entropy.mean, y.norm_entropy.mean);
            assert_eq!(x.cross_entropy.mean, y.cross_entropy.mean);
        }
    }
    // GRIT's trees are informative: better than the priors late in the trajectory.
    assert!(evals[0].bins[9].accuracy.mean >= evals[1].bins[9].accuracy.mean);

    // Every 5 steps: the same samples (keys) are scored, with the latest posterior computed.
    let mut cfg5 = cfg.clone();
    cfg5.every = 5;
    let run5 = cosim::run_cosim(&s.scenario, &s.pm, &s.model, &cfg5, |_, _| {}).unwrap();
    let (only_on, only_off, _) = cosim::sample_differences(&run5.grit, &g);
    assert_eq!((only_on, only_off), (0, 0));
    assert!(run5.overhead.predictions < run.overhead.predictions / 3);
    assert_eq!(run5.overhead.steps, run.overhead.steps);
}

#[test]
fn predictions_log_and_determinism() {
    let s = setup();
    let _g = test_lock();
    let dir = tempfile::tempdir().unwrap();
    let mut cfg = config(s, 9);
    // Not a whole number of seconds: the last step is not one of the once-a-second progress calls.
    cfg.duration = 40.2;
    cfg.predictions_csv = Some(dir.path().join("a.csv"));
    let mut calls1 = Vec::new();
    let r1 = cosim::run_cosim(&s.scenario, &s.pm, &s.model, &cfg, |t, d| calls1.push((t, d))).unwrap();
    cfg.predictions_csv = Some(dir.path().join("b.csv"));
    let r2 = cosim::run_cosim(&s.scenario, &s.pm, &s.model, &cfg, |_, _| {}).unwrap();
    assert_eq!(r1.grit, r2.grit);
    let a = std::fs::read_to_string(dir.path().join("a.csv")).unwrap();
    let b = std::fs::read_to_string(dir.path().join("b.csv")).unwrap();
    assert_eq!(a, b);
    // GRIT on its own thread (pipelined): the same samples, counts and log, byte for byte.
    cfg.pipeline = true;
    cfg.predictions_csv = Some(dir.path().join("c.csv"));
    let mut calls3 = Vec::new();
    let r3 = cosim::run_cosim(&s.scenario, &s.pm, &s.model, &cfg, |t, d| calls3.push((t, d))).unwrap();
    // Progress about once per simulated second, from the first step to the last, inline or
    // pipelined alike.
    let dt = grit_sumo::scenario::synthetic::sumo_source(&s.scenario)
        .unwrap()
        .sim
        .step_length;
    assert_eq!(calls3, calls1);
    assert_eq!(calls1.first(), Some(&(0.0, 40.2)));
    assert_eq!(calls1.last(), Some(&((r1.overhead.steps - 1) as f64 * dt, 40.2)));
    assert!(
        calls1
            .windows(2)
            .all(|w| w[1].0 > w[0].0 && w[1].0 - w[0].0 <= 1.0 + 1e-9),
        "{calls1:?}"
    );
    // Each SUMO step's vehicles are counted: a posterior is computed for some of them.
    assert!(r1.overhead.vehicle_steps >= r1.overhead.predictions / 2 && r1.overhead.vehicle_steps > 0);
    assert_eq!(r3.grit, r1.grit);
    assert_eq!(r3.no_dt, r1.no_dt);
    assert_eq!(
        (r3.vehicles, r3.scored_vehicles, r3.no_goal),
        (r1.vehicles, r1.scored_vehicles, r1.no_goal)
    );
    // One GRIT time per vehicle for each step with a posterior (none for the steps without).
    let per = &r1.grit_per_vehicle_s;
    assert!(!per.is_empty() && per.len() as u64 <= r1.overhead.steps);
    assert!(per.iter().all(|&t| t.is_finite() && t > 0.0), "{per:?}");
    // Each is a step's GRIT time shared among its vehicles: together no more than GRIT's time.
    assert!(per.iter().sum::<f64>() <= r1.overhead.grit_s, "{per:?}");
    // Vehicles still driving when the run ends reached no goal: counted as such.
    assert!(
        r1.no_goal > 0 && r1.scored_vehicles > 0,
        "{} {}",
        r1.no_goal,
        r1.scored_vehicles
    );
    assert!(r1.scored_vehicles + r1.no_goal <= r1.vehicles);
    // GRIT's time is measured in its parts: features, inference and scoring, each taking
    // some time, together no more than the whole.
    let o = &r1.overhead;
    assert!(
        o.features_s > 0.0 && o.inference_s > 0.0 && o.scoring_s > 0.0,
        "{o:?}"
    );
    assert!(o.features_s + o.inference_s + o.scoring_s <= o.grit_s, "{o:?}");
    assert!(
        o.sumo_step_s > 0.0 && o.snapshot_s > 0.0 && o.wall_s > 0.0,
        "{o:?}"
    );
    assert_eq!(r3.overhead.predictions, r1.overhead.predictions);
    assert_eq!(r3.overhead.steps, r1.overhead.steps);
    assert!(r3.overhead.pipelined && !r1.overhead.pipelined);
    assert!(r3.overhead.wall_s > 0.0);
    assert_eq!(std::fs::read_to_string(dir.path().join("c.csv")).unwrap(), a);
    let lines: Vec<&str> = a.lines().collect();
    assert_eq!(lines[0], cosim::PREDICTION_COLUMNS.join(","));
    assert_eq!(lines.len() as u64 - 1, r1.overhead.predictions / 2);
    // Each row's GRIT probabilities sum to 1, and each goal has a goal type.
    let col = |name: &str| cosim::PREDICTION_COLUMNS.iter().position(|&c| c == name).unwrap();
    for l in &lines[1..] {
        let f: Vec<&str> = l.split(',').collect();
        // The simulated time of the row's step.
        let frame: u32 = f[col("frame")].parse().unwrap();
        assert_eq!(f[col("time")], format!("{:.2}", f64::from(frame) * dt), "{l}");
        let probs =
            |c: &str| -> Vec<f64> { f[col(c)].split(';').map(|x| x.parse::<f64>().unwrap()).collect() };
        let sum: f64 = probs("grit").iter().sum();
        assert!((sum - 1.0).abs() < 1e-4, "{l}");
        let sum: f64 = probs("grit_no_dt").iter().sum();
        assert!((sum - 1.0).abs() < 1e-4, "{l}");
        // The predicted goal is one of the most probable under GRIT.
        let goals: Vec<&str> = f[col("goals")].split(';').collect();
        let g = probs("grit");
        let best = g.iter().cloned().fold(f64::MIN, f64::max);
        let at = goals
            .iter()
            .position(|&x| x == f[col("grit_predicted")])
            .expect("a listed goal");
        assert!(g[at] >= best - 1e-6, "{l}");
        let types: Vec<&str> = f[col("goal_types")].split(';').collect();
        assert_eq!(types.len(), f[col("goals")].split(';').count(), "{l}");
        assert!(
            types
                .iter()
                .all(|t| t.parse::<grit_sumo::scenario::GoalType>().is_ok()),
            "{l}"
        );
    }
}

#[test]
fn replayed_vehicle_follows_the_recording_and_is_predicted() {
    let s = setup();
    let _g = test_lock();
    // A recording of another run supplies the trajectory.
    let mut p = SimulateParams::for_scenario(&s.scenario, 3).unwrap();
    p.duration = 60.0;
    let (rec, _) = simulate_scenario(&s.scenario, &p, |_, _| {}).unwrap();
    let track = rec
        .tracks
        .iter()
        .find(|t| {
            t.initial_frame > 50
                && label_track(&s.scenario, &t.states).is_some()
                && t.final_frame() + 10 < (60.0 / 0.04) as u32
        })
        .expect("a track reaching a goal")
        .clone();
    let truth = label_track(&s.scenario, &track.states).unwrap().true_goal;
    // `grit cosim --replay` refuses a track that is not of a target class (a pedestrian would
    // be driven as a car), and a --seed that is also a --train-seed.
    let dir = tempfile::tempdir().unwrap();
    let mut walker = rec.clone();
    let k = walker.tracks.iter().position(|t| t.id == track.id).unwrap();
    walker.tracks[k].class = grit_sumo::data::AgentClass::Pedestrian;
    grit_sumo::data::ind::write_recording(dir.path(), &walker).unwrap();
    let tracks = dir.path().join(format!("{:02}_tracks.csv", walker.meta.id));
    let id = track.id.to_string();
    let out = dir.path().join("o");
    // `grit cosim --scenario SCENARIO --seed 8 --out o EXTRA`: refused, with this message.
    let refused = |extra: &[&str]| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_grit"))
            .args(["cosim", "--scenario", SCENARIO, "--seed", "8", "--out"])
            .arg(&out)
            .args(extra)
            .output()
            .unwrap();
        assert!(!o.status.success(), "{extra:?} ran");
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let err = refused(&["--replay", tracks.to_str().unwrap(), "--track-id", &id]);
    assert!(err.contains(&format!("track {id} is a pedestrian")), "{err}");
    let err = refused(&["--train-seeds", "1,8"]);
    assert!(err.contains("seed 8 is both a test seed (--seed"), "{err}");
    // The offline re-simulation has no replayed vehicle: not the same run, so refused.
    let err = refused(&["--replay", tracks.to_str().unwrap(), "--offline"]);
    assert!(
        err.contains("'--replay <REPLAY>' cannot be used with '--offline'"),
        "{err}"
    );
    assert!(!dir.path().join("o").exists());
    // A run that fails after SUMO ran (3 s: no vehicle scored) leaves nothing either: its
    // predictions log and the --out it created are gone, and an existing --out is unchanged.
    let err = refused(&["--duration", "3", "--seed", "9"]);
    assert!(err.contains("no vehicle was scored"), "{err}");
    assert!(!out.exists(), "{:?}", std::fs::read_dir(&out).map(|d| d.count()));
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("predictions_seed8.csv"), "an earlier run's\n").unwrap();
    // What a killed run left is swept.
    std::fs::create_dir_all(out.join(".grit-cosim-killed")).unwrap();
    std::fs::write(out.join(".grit-cosim-killed/predictions_seed8.csv"), "partial\n").unwrap();
    refused(&["--duration", "3"]);
    let left: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, ["predictions_seed8.csv"]);
    assert_eq!(
        std::fs::read_to_string(out.join("predictions_seed8.csv")).unwrap(),
        "an earlier run's\n"
    );
    std::fs::remove_dir_all(&out).unwrap();
    let mut cfg = config(s, 8);
    cfg.duration = 60.0;
    cfg.replay = Some(ReplayTrack {
        source: "memory".into(),
        track: track.clone(),
    });
    let run = cosim::run_cosim(&s.scenario, &s.pm, &s.model, &cfg, |_, _| {}).unwrap();
    let r = run.replay.expect("replay result");
    assert_eq!(r.poses, track.states.len());
    assert_eq!(
        r.observed, r.poses,
        "SUMO reported the vehicle at every replayed step"
    );
    assert!(r.max_pose_error < 0.1, "max pose error {}", r.max_pose_error);
    assert_eq!(r.true_goal, Some(truth));
    assert!(r.points.len() > 10);
    // A posterior at every replayed step: the largest pose error is the largest of theirs.
    assert_eq!(r.points.len(), r.observed);
    let largest = r.points.iter().map(|p| p.pose_error).fold(0.0, f64::max);
    assert_eq!(r.max_pose_error, largest);
    for (pt, st) in r.points.iter().zip(track.states.iter()) {
        assert_eq!(pt.frame, st.frame);
        assert!(pt.pose_error < 0.1);
        // The distance between where SUMO put the vehicle and the recorded pose, to a few
        // ulps (SUMO places it within about 1e-14 m here).
        let d = (pt.x - st.x).hypot(pt.y - st.y);
        assert!(
            (pt.pose_error - d).abs() <= 4.0 * f64::EPSILON * d,
            "frame {}: {} vs {d}",
            pt.frame,
            pt.pose_error
        );
        assert!((pt.grit.iter().sum::<f64>() - 1.0).abs() < 1e-9);
        // GRIT observes the recorded motion, also on the step the vehicle is inserted (where
        // SUMO reports its insertion speed).
        assert_eq!(
            (pt.speed, pt.acceleration),
            (st.v_lon, st.a_lon),
            "frame {}",
            pt.frame
        );
    }
    // Pipelined, the replay gives the same poses and posteriors.
    cfg.pipeline = true;
    let piped = cosim::run_cosim(&s.scenario, &s.pm, &s.model, &cfg, |_, _| {}).unwrap();
    assert_eq!(piped.replay.as_ref(), Some(&r));
    assert_eq!(piped.grit, run.grit);
    // Injected later (`--replay-at`), the same poses are driven 100 steps later, one step
    // apart as recorded.
    let later = ReplayTrack {
        source: "memory".into(),
        track: track.clone(),
    }
    .starting_at(track.initial_frame + 100)
    .unwrap();
    assert_eq!(later.track.final_frame(), track.final_frame() + 100);
    let mut cfg_later = cfg.clone();
    cfg_later.pipeline = false;
    cfg_later.replay = Some(later);
    let moved = cosim::run_cosim(&s.scenario, &s.pm, &s.model, &cfg_later, |_, _| {}).unwrap();
    let m = moved.replay.expect("replay result");
    assert_eq!((m.poses, m.observed), (r.poses, r.poses));
    assert!(m.max_pose_error < 0.1, "max pose error {}", m.max_pose_error);
    assert_eq!(m.true_goal, Some(truth));
    assert_eq!(m.points[0].frame, r.points[0].frame + 100);
    for (pt, st) in m.points.iter().zip(track.states.iter()) {
        assert_eq!(pt.frame, st.frame + 100);
        assert_eq!((pt.speed, pt.acceleration), (st.v_lon, st.a_lon));
    }
    // The replayed vehicle is scored like any other (it has a track id in the run).
    assert!(run.grit.iter().any(|x| x.agent_id == r.track_id) || r.points.len() < 11);
    // Its CSV has one row per posterior.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("replay.csv");
    cosim::write_replay_csv(&path, &s.scenario, &r).unwrap();
    let csv = std::fs::read_to_string(&path).unwrap();
    assert_eq!(csv.lines().count(), r.points.len() + 1);
    // A column per goal and method: the posterior of a reachable goal, empty otherwise.
    let ng = s.scenario.goals.len();
    for (line, pt) in csv.lines().skip(1).zip(&r.points) {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), 7 + 2 * ng, "{line}");
        assert_eq!(cells[0], pt.frame.to_string());
        for g in 0..ng {
            let (grit, no_dt) = (cells[7 + g], cells[7 + ng + g]);
            match pt.goals.iter().position(|&x| x == g) {
                Some(i) => {
                    assert_eq!(grit, format!("{:.6}", pt.grit[i]), "{line}");
                    assert_eq!(no_dt, format!("{:.6}", pt.no_dt[i]), "{line}");
                }
                None => assert_eq!((grit, no_dt), ("", ""), "{line}"),
            }
        }
    }
    // Its plot names the recorded track and the true goal, and has one solid line per goal
    // plus GRIT-no-DT's dashes.
    let [svg, png] =
        cosim::plot_replay(&dir.path().join("replay"), &s.scenario, &r, "track 7 of x.csv").unwrap();
    assert!(std::fs::read(png).unwrap().starts_with(b"\x89PNG"));
    let svg = std::fs::read_to_string(svg).unwrap();
    assert!(
        svg.contains(&format!(
            "posterior of the replayed track 7 of x.csv (vehicle {} in the run)",
            r.track_id
        )),
        "title missing"
    );
    let truth_name = &s.scenario.goals[truth].name;
    assert!(svg.contains(&format!("{truth_name} (true goal)")));
    // The dashes are separate short lines, and the legend names their style.
    assert!(svg.matches("<polyline").count() > 10 * s.scenario.goals.len());
    assert!(
        svg.contains("dashed: GRIT-no-DT"),
        "no legend entry for the dashes"
    );
    // Each goal within reach has a line of its own palette colour.
    let palette: Vec<String> = grit_sumo::eval::plot::PALETTE
        .iter()
        .map(|c| format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2))
        .collect();
    let colours: std::collections::BTreeSet<String> = svg
        .split("<polyline")
        .skip(1)
        .filter_map(|p| p.split("stroke=\"").nth(1)?.split('"').next())
        .map(str::to_uppercase)
        .filter(|c| palette.contains(c))
        .collect();
    let drawn = (0..s.scenario.goals.len())
        .filter(|g| r.points.iter().any(|p| p.goals.contains(g)))
        .count();
    assert_eq!(colours.len(), drawn.min(palette.len()), "{colours:?}");
    assert!(drawn >= 2);
    // A goal never within reach is not drawn as a line at 0 but named as such.
    for (g, goal) in s.scenario.goals.iter().enumerate() {
        let reachable = r.points.iter().any(|p| p.goals.contains(&g));
        assert_eq!(
            svg.contains(&format!("{} (never reachable", goal.name)),
            !reachable,
            "{}",
            goal.name
        );
        // Only the true goal's entry says so.
        let truth = if r.true_goal == Some(g) { ", true goal" } else { "" };
        assert_eq!(
            svg.contains(&format!("{} (never reachable{truth})", goal.name)),
            !reachable,
            "{}",
            goal.name
        );
    }
}

#[test]
fn bad_input_gives_clear_errors() {
    let s = setup();
    let mut other = s.model.clone();
    other.scenario = "roundabout".into();
    match cosim::check_model(&other, &s.scenario, "m.json".as_ref()) {
        Err(CosimError::Model { message, .. }) => assert!(message.contains("roundabout"), "{message}"),
        r => panic!("expected a model error, got {r:?}"),
    }
    let _g = test_lock();
    let mut cfg = config(s, 8);
    cfg.every = 0;
    let e = cosim::run_cosim(&s.scenario, &s.pm, &s.model, &cfg, |_, _| {}).unwrap_err();
    assert!(e.to_string().contains("--every"), "{e}");
    let mut cfg = config(s, 8);
    cfg.seed = u64::MAX;
    assert!(cosim::run_cosim(&s.scenario, &s.pm, &s.model, &cfg, |_, _| {}).is_err());
    let e = cosim::run_cosim(&s.scenario, &s.pm, &other, &config(s, 8), |_, _| {}).unwrap_err();
    assert!(e.to_string().contains("trained for scenario"), "{e}");
    // A run too short for any vehicle to be scored has no metrics, and says why.
    let mut cfg = config(s, 8);
    cfg.duration = 10.0;
    let run = cosim::run_cosim(&s.scenario, &s.pm, &s.model, &cfg, |_, _| {}).unwrap();
    assert!(
        run.vehicles > 0 && run.grit.is_empty(),
        "{} vehicles",
        run.vehicles
    );
    match cosim::evaluate_runs(&[run]) {
        Err(grit_sumo::Error::Cosim(CosimError::NothingScored { seeds, vehicles, .. })) => {
            assert_eq!(seeds, "8");
            assert!(vehicles > 0);
        }
        r => panic!("expected NothingScored, got {r:?}"),
    }
}

#[test]
fn cli_errors_and_report() {
    let s = setup();
    let exe = env!("CARGO_BIN_EXE_grit");
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("m.json");
    s.model.save(&model).unwrap();
    let mut wrong = s.model.clone();
    wrong.scenario = "roundabout".into();
    let wrong_path = dir.path().join("wrong.json");
    wrong.save(&wrong_path).unwrap();
    let run = |args: &[&str]| {
        let o = std::process::Command::new(exe).args(args).output().unwrap();
        (
            o.status.success(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
            String::from_utf8_lossy(&o.stdout).into_owned(),
        )
    };
    let (ok, err, _) = run(&[
        "cosim",
        "--scenario",
        "no_such_place",
        "--model",
        model.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("no_such_place"), "{err}");
    let missing = dir.path().join("missing.json");
    let (ok, err, _) = run(&[
        "cosim",
        "--scenario",
        SCENARIO,
        "--model",
        missing.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains(&format!("model file {} does not exist", missing.display())),
        "{err}"
    );
    let (ok, err, _) = run(&[
        "cosim",
        "--scenario",
        SCENARIO,
        "--model",
        wrong_path.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("trained for scenario"), "{err}");
    let out = dir.path().join("rep");
    // `grit cosim` on seed 9 for 40 s into `out`, with `extra` flags.
    let cosim_into_out = |extra: &[&str]| {
        let mut args = vec![
            "cosim",
            "--scenario",
            SCENARIO,
            "--model",
            model.to_str().unwrap(),
            "--seed",
            "9",
            "--duration",
            "40",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        run(&args)
    };
    let (ok, err, stdout) = cosim_into_out(&[]);
    assert!(ok, "{err}");
    assert!(stdout.contains("ratio"), "{stdout}");
    for f in [
        "metrics.csv",
        "comparison.csv",
        "fraction_observed.svg",
        "fraction_observed.png",
        "summary.txt",
        "overhead.txt",
        "predictions_seed9.csv",
        "samples_grit.csv",
        "samples_no_dt.csv",
        "timing.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
        // Streamed and plotted files have the mode of every other output (not a temporary
        // file's owner-only mode).
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = |f: &str| std::fs::metadata(out.join(f)).unwrap().permissions().mode() & 0o777;
            assert_eq!(mode(f), mode("summary.txt"), "{f}");
        }
    }
    // No temporary file is left behind.
    let left: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".tmp-"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    let metrics = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    assert!(metrics.contains("GRIT-no-DT"), "{metrics}");
    // The names `grit cosim` checks before it runs are exactly the files it wrote.
    let mut expected = cosim::online_report_files(&out, true);
    expected.push(out.join("predictions_seed9.csv"));
    assert_eq!(names_in(&out), names_of(&expected));
    // Rerun into it without the log: this run's report no longer speaks of those files, so
    // earlier runs' per-seed files go; a model and the user's own files stay.
    for f in [
        "predictions_seed8.csv",
        "replay_seed8.svg",
        "online_vs_offline.txt",
        "model.json",
        "notes_seed8.csv",
    ] {
        std::fs::write(out.join(f), "earlier").unwrap();
    }
    let (ok, err, stdout) = cosim_into_out(&["--no-log"]);
    assert!(ok, "{err}");
    assert!(
        stdout.contains(
            "(removed 4 files of an earlier run: online_vs_offline.txt, predictions_seed8.csv, \
             predictions_seed9.csv, replay_seed8.svg)"
        ),
        "{stdout}"
    );
    let mut expected = cosim::online_report_files(&out, true);
    expected.extend([out.join("model.json"), out.join("notes_seed8.csv")]);
    assert_eq!(names_in(&out), names_of(&expected));
}

#[test]
fn cosim_refuses_an_output_name_taken_by_a_directory_before_any_work() {
    // --out holds an earlier run's file and, under the last name `grit cosim` writes, a
    // directory: the command is refused before it trains or runs anything, naming that path,
    // and --out is left exactly as it was (no model.json, no predictions log).
    let exe = env!("CARGO_BIN_EXE_grit");
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/t_junction.json");
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("rep");
    let last = cosim::online_report_files(&out, true).pop().unwrap();
    assert!(last.ends_with("overhead.json"), "{}", last.display());
    let before = take_with_a_directory(&out, &last, "metrics.csv");
    let common = [
        "cosim",
        "--scenario",
        SCENARIO,
        "--seed",
        "9",
        "--duration",
        "40",
        "--out",
    ];
    for extra in [
        vec!["--model", model.to_str().unwrap()],
        vec!["--train-seeds", "1"],
    ] {
        let o = std::process::Command::new(exe)
            .args(common)
            .arg(&out)
            .args(&extra)
            .output()
            .unwrap();
        assert_eq!(tree(&out), before, "{extra:?}: --out changed");
        assert_refused_as_directory(&o, &last);
    }
}

#[test]
fn demo_entry_point_pools_seeds_and_writes_report() {
    let s = setup();
    let _g = test_lock();
    let mut calls = 0u32;
    let ev = cosim::online_evaluation(
        &s.scenario,
        &s.pm,
        &s.model,
        &[8, 9],
        Some(40.0),
        2,
        true,
        |_, _, _| calls += 1,
    )
    .unwrap();
    assert_eq!(ev.runs.len(), 2);
    assert!(ev.overhead.pipelined && ev.runs.iter().all(|r| r.overhead.pipelined));
    assert!(calls >= 2 * 40);
    let n: usize = ev.runs.iter().map(|r| r.grit.len()).sum();
    assert_eq!(ev.evals[0].overall.n, n);
    assert_eq!(
        ev.overhead.steps,
        ev.runs.iter().map(|r| r.overhead.steps).sum::<u64>()
    );
    let dir = tempfile::tempdir().unwrap();
    let paths = cosim::write_online_report(dir.path(), "t", &ev.runs, &ev.evals).unwrap();
    for p in &paths {
        assert!(p.is_file(), "{}", p.display());
    }
    let ov = std::fs::read_to_string(dir.path().join("overhead.txt")).unwrap();
    assert!(ov.contains("ratio"), "{ov}");
}

#[test]
fn cosim_runs_grit_on_its_own_thread_by_default_with_the_inline_results() {
    // `grit cosim` pipelines GRIT when the machine has a second core (`--no-pipeline` keeps it
    // inline, and the later of the two flags wins); the predictions, samples and metrics are
    // the same bytes either way, only the timings differ.
    let exe = env!("CARGO_BIN_EXE_grit");
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/t_junction.json");
    let tmp = tempfile::tempdir().unwrap();
    let run = |name: &str, extra: &[&str]| {
        let out = tmp.path().join(name);
        let o = std::process::Command::new(exe)
            .args(["cosim", "--scenario", SCENARIO, "--seed", "9", "--duration", "30"])
            .arg("--model")
            .arg(&model)
            .arg("--out")
            .arg(&out)
            .args(extra)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{extra:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let ov: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("overhead.json")).unwrap()).unwrap();
        (
            out,
            ov["pipelined"].as_bool().expect("overhead.json has `pipelined`"),
        )
    };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let (auto, auto_p) = run("auto", &[]);
    assert_eq!(auto_p, cores > 1, "default on {cores} cores");
    let (inline, inline_p) = run("inline", &["--no-pipeline"]);
    assert!(!inline_p);
    let (_, last_p) = run("last", &["--no-pipeline", "--pipeline"]);
    assert!(last_p);
    let (_, last_p) = run("last2", &["--pipeline", "--no-pipeline"]);
    assert!(!last_p);
    for f in [
        "predictions_seed9.csv",
        "samples_grit.csv",
        "samples_no_dt.csv",
        "metrics.csv",
    ] {
        let a = std::fs::read(auto.join(f)).unwrap();
        assert!(!a.is_empty(), "{f} empty");
        assert_eq!(a, std::fs::read(inline.join(f)).unwrap(), "{f} differs");
    }
}

#[test]
fn a_replayed_track_too_late_for_a_run_is_refused_naming_the_track() {
    // Without --duration, a run lasts until the replayed track's last frame. A track at frame
    // 5·10⁷ (2·10⁶ s) asked for more vehicles than a run may have, and one at 3·10⁸ for more
    // seconds than a run may last; the error said only "the demand asks for about 611111
    // vehicles in 2000000.16 s …: lower … the duration", though no --duration was given.
    let fixture = grit_sumo::util::repo_dir().join("tests/data/ind/inD-dataset-v1.0/data");
    let base = grit_sumo::data::read_recording(&fixture, 30).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (shift, want) in [
        (50_000_000u32, "more than the limit of 100000 vehicles per run"),
        (300_000_000, "more than the 10000000 s a run may last"),
    ] {
        let mut rec = base.clone();
        let t = &mut rec.tracks[0];
        assert_eq!(t.class, grit_sumo::data::AgentClass::Car);
        t.initial_frame += shift;
        for s in &mut t.states {
            s.frame += shift;
        }
        let last = t.final_frame();
        rec.meta.duration = f64::from(last) / rec.meta.frame_rate + 1.0;
        let sub = dir.path().join(shift.to_string());
        std::fs::create_dir(&sub).unwrap();
        grit_sumo::data::ind::write_recording(&sub, &rec).unwrap();
        let tracks = sub.join("30_tracks.csv");
        let out = sub.join("o");
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_grit"))
            .args([
                "cosim",
                "--scenario",
                SCENARIO,
                "--seed",
                "8",
                "--no-log",
                "--replay",
            ])
            .arg(&tracks)
            .args(["--track-id", "0", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "ran: {err}");
        let named = format!(
            "{}: track 0 ends at frame {last}, so the run (without --duration) lasts",
            tracks.display()
        );
        assert!(err.contains(&named) && err.contains(want), "{err}");
        assert!(!out.exists());
    }
    // `--replay-at` moves the recorded track: to 2·10⁶ s it is refused as the track shifted
    // there was (frame 5·10⁷ at 25 Hz), naming its moved last frame; a time between steps,
    // or a negative one, is refused naming the option.
    std::fs::create_dir(dir.path().join("base")).unwrap();
    grit_sumo::data::ind::write_recording(&dir.path().join("base"), &base).unwrap();
    let tracks = dir.path().join("base/30_tracks.csv");
    let out = dir.path().join("o");
    let run = |at: &str| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_grit"))
            .args(["cosim", "--scenario", SCENARIO, "--seed", "8", "--no-log"])
            .arg("--replay")
            .arg(&tracks)
            .args(["--track-id", "0", "--replay-at", at, "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(!o.status.success(), "--replay-at {at} ran");
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let last = 50_000_000 + base.tracks[0].states.len() - 1;
    let err = run("2000000");
    assert!(
        err.contains(&format!("track 0 ends at frame {last}, so the run"))
            && err.contains("more than the limit of 100000 vehicles per run"),
        "{err}"
    );
    let err = run("10.01");
    assert!(
        err.contains(
            "--replay-at 10.01: not a whole number of the scenario's 0.04 s steps (use 10 or 10.04)"
        ),
        "{err}"
    );
    let err = run("-1");
    assert!(
        err.contains("-1 s is not in [0, 10000000] simulated seconds"),
        "{err}"
    );
    assert!(!out.exists());
}
