//! Library tests of `grit_sumo::simulate`: the export → load round trip, the inD conventions
//! of the recorded states, and agreement with SUMO's own getters. SUMO runs are serialised
//! with `grit_sumo::sumo::test_lock()` (libsumo is a per-process singleton).

use grit_sumo::data::{read_recording, write_recording, AgentClass, Recording};
use grit_sumo::scenario::Scenario;
use grit_sumo::simulate::{simulate_scenario, simulate_scenario_observed, SimulateParams};
use std::collections::HashMap;
use std::f64::consts::{PI, TAU};

fn scenario(name: &str) -> Scenario {
    Scenario::by_name(name).expect("the repository's scenario loads")
}

fn run(name: &str, seed: u64, duration: f64) -> (Scenario, Recording, grit_sumo::simulate::SimulateSummary) {
    let sc = scenario(name);
    let mut p = SimulateParams::for_scenario(&sc, seed).unwrap();
    p.duration = duration;
    let _guard = grit_sumo::sumo::test_lock();
    let (rec, summary) = simulate_scenario(&sc, &p, |_, _| {}).unwrap();
    (sc, rec, summary)
}

fn angle_diff(a: f64, b: f64) -> f64 {
    ((a - b + PI).rem_euclid(TAU) - PI).abs()
}

#[test]
fn export_load_round_trip() {
    let (_sc, rec, summary) = run("crossroad_marked", 3, 60.0);
    assert!(rec.tracks.len() > 10, "only {} tracks", rec.tracks.len());
    assert_eq!(summary.tracks as usize, rec.tracks.len());
    assert_eq!(
        summary.states as usize,
        rec.tracks.iter().map(|t| t.states.len()).sum::<usize>()
    );
    assert_eq!(rec.meta.id, 3);
    assert_eq!(rec.meta.frame_rate, 25.0);
    assert_eq!(rec.meta.duration, 60.0);
    assert_eq!(rec.meta.num_frames(), 1501);
    assert_eq!(summary.frames, 1501);
    assert_eq!(
        rec.last_frame(),
        Some(1500),
        "vehicles are in the network at the last frame"
    );
    let dir = tempfile::tempdir().unwrap();
    write_recording(dir.path(), &rec).unwrap();
    let back = read_recording(dir.path(), 3).expect("the written recording loads and is consistent");
    assert_eq!(back.meta.location_id, rec.meta.location_id);
    assert_eq!(back.meta.frame_rate, 25.0);
    assert!((back.meta.speed_limit - rec.meta.speed_limit).abs() <= 5e-6);
    assert_eq!(back.tracks.len(), rec.tracks.len());
    let tol = 5e-6 + 1e-9;
    // 5 decimals of degrees.
    let tol_h = (5e-6f64 + 1e-9).to_radians();
    for (a, b) in rec.tracks.iter().zip(&back.tracks) {
        assert_eq!(a.id, b.id);
        assert_eq!(a.class, b.class);
        assert_eq!(a.initial_frame, b.initial_frame);
        assert_eq!(a.states.len(), b.states.len());
        assert!((a.width - b.width).abs() <= tol && (a.length - b.length).abs() <= tol);
        for (s, t) in a.states.iter().zip(&b.states) {
            assert_eq!(s.frame, t.frame);
            for (what, x, y) in [
                ("x", s.x, t.x),
                ("y", s.y, t.y),
                ("vx", s.vx, t.vx),
                ("vy", s.vy, t.vy),
                ("v_lon", s.v_lon, t.v_lon),
                ("v_lat", s.v_lat, t.v_lat),
                ("a_lon", s.a_lon, t.a_lon),
                ("a_lat", s.a_lat, t.a_lat),
                ("ax", s.ax, t.ax),
                ("ay", s.ay, t.ay),
            ] {
                assert!(
                    (x - y).abs() <= tol,
                    "track {} frame {}: {what} {x} vs {y}",
                    a.id,
                    s.frame
                );
            }
            assert!(
                angle_diff(s.heading, t.heading) <= tol_h,
                "track {} frame {}: heading {} vs {}",
                a.id,
                s.frame,
                s.heading,
                t.heading
            );
            assert!(t.heading > -PI && t.heading <= PI);
        }
    }
    // The loader checks the written recording's own consistency: a wrong numFrames is refused
    // with the file named.
    let meta_path = dir.path().join("03_tracksMeta.csv");
    let text = std::fs::read_to_string(&meta_path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut f: Vec<String> = lines[1].split(',').map(str::to_string).collect();
    let n: u32 = f[4].parse().unwrap();
    f[4] = (n + 1).to_string();
    lines[1] = f.join(",");
    std::fs::write(&meta_path, lines.join("\n") + "\n").unwrap();
    let err = read_recording(dir.path(), 3).unwrap_err().to_string();
    assert!(err.contains("03_tracksMeta.csv"), "{err}");
}

#[test]
fn states_follow_ind_conventions() {
    let (sc, rec, summary) = run("t_junction", 5, 60.0);
    assert_eq!(rec.meta.location_id, 101);
    assert!(
        (rec.meta.speed_limit - 13.89).abs() < 0.01,
        "{}",
        rec.meta.speed_limit
    );
    let mut straight = 0;
    for (i, t) in rec.tracks.iter().enumerate() {
        assert_eq!(t.id as usize, i, "track ids are 0.. in order");
        if i > 0 {
            assert!(
                t.initial_frame >= rec.tracks[i - 1].initial_frame,
                "departure order"
            );
        }
        match t.class {
            AgentClass::Car => assert_eq!((t.length, t.width), (4.6, 1.8)),
            AgentClass::TruckBus => assert_eq!((t.length, t.width), (9.0, 2.5)),
            c => panic!("unexpected class {c:?}"),
        }
        for w in t.states.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            // Velocity components are the (lon, lat) vector rotated by the heading.
            let (s, c) = b.heading.sin_cos();
            assert!((b.vx - (b.v_lon * c - b.v_lat * s)).abs() < 1e-9);
            assert!((b.vy - (b.v_lon * s + b.v_lat * c)).abs() < 1e-9);
            assert!((b.ax - (b.a_lon * c - b.a_lat * s)).abs() < 1e-9);
            assert!((b.ay - (b.a_lon * s + b.a_lat * c)).abs() < 1e-9);
            // Lateral acceleration is the backward difference of the lateral speed.
            assert!((b.a_lat - (b.v_lat - a.v_lat) / 0.04).abs() < 1e-9);
            // On straight stretches (heading constant) the centre moves speed·dt per frame
            // (SUMO's Euler update: a step's displacement is the new speed times the step),
            // plus the lateral motion of a lane change.
            if angle_diff(a.heading, b.heading) < 1e-6 {
                let d = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
                let expect = (b.v_lon.powi(2) + b.v_lat.powi(2)).sqrt() * 0.04;
                assert!(
                    (d - expect).abs() < 1e-3,
                    "track {} frame {}: moved {d}, expected {expect}",
                    t.id,
                    b.frame
                );
                straight += 1;
            }
        }
    }
    assert!(straight > 1000, "{straight} straight frames checked");
    // Goal counts in the summary agree with the recorded tracks.
    let total: u64 = summary.goals.iter().map(|g| g.vehicles).sum();
    assert_eq!(total + summary.no_goal, rec.tracks.len() as u64);
    for g in &summary.goals {
        assert_eq!(g.name, sc.goals[g.goal].name);
        assert!(g.vehicles > 0, "goal {} reached by nobody in 60 s", g.name);
    }
}

#[test]
fn centre_and_heading_agree_with_sumo_front_bumper() {
    let sc = scenario("roundabout");
    let mut p = SimulateParams::for_scenario(&sc, 11).unwrap();
    p.duration = 40.0;
    // Per frame, SUMO's getPosition / getAngle of every vehicle, in order of first appearance.
    let mut order: HashMap<String, u32> = HashMap::new();
    let mut seen: Vec<(u32, u32, f64, f64, f64, f64)> = Vec::new();
    let _guard = grit_sumo::sumo::test_lock();
    let (rec, _) = simulate_scenario_observed(
        &sc,
        &p,
        |_, _| {},
        |frame, sim, snap| {
            for v in &snap.vehicles {
                let name = sim.name(v.id).to_string();
                let n = order.len() as u32;
                let id = *order.entry(name.clone()).or_insert(n);
                let g = sim.getter_state(&name)?;
                seen.push((id, frame, g.x, g.y, g.angle, g.length));
            }
            Ok(())
        },
    )
    .unwrap();
    drop(_guard);
    assert!(seen.len() > 1000, "{} states", seen.len());
    let mut turning = 0;
    for (id, frame, fx, fy, angle, length) in seen {
        let t = rec.track(id).expect("every vehicle has a track");
        let s = t.at(frame).expect("every frame of the vehicle is recorded");
        assert_eq!(t.length, length);
        let x = s.x + 0.5 * t.length * s.heading.cos();
        let y = s.y + 0.5 * t.length * s.heading.sin();
        assert!(
            (x - fx).abs() < 1e-6 && (y - fy).abs() < 1e-6,
            "track {id} frame {frame}: ({x}, {y}) vs SUMO ({fx}, {fy})"
        );
        // Heading (maths, CCW from east) = 90° − SUMO's navigation angle.
        let h = (90.0 - angle).to_radians();
        assert!(
            angle_diff(s.heading, h) < 1e-9,
            "track {id} frame {frame}: heading {} vs angle {angle}",
            s.heading
        );
        if (angle % 90.0).abs() > 1.0 {
            turning += 1;
        }
    }
    assert!(
        turning > 100,
        "the check covers vehicles not aligned with the axes ({turning})"
    );
}

#[test]
fn bad_parameters_are_refused() {
    let sc = scenario("t_junction");
    let mut p = SimulateParams::for_scenario(&sc, 1).unwrap();
    let err = p.set_goal_shares(&sc, &[1.0, 2.0]).unwrap_err().to_string();
    assert!(err.contains("3 goals") && err.contains("t_junction"), "{err}");
    let err = p
        .set_goal_shares(&sc, &[1.0, f64::NAN, 1.0])
        .unwrap_err()
        .to_string();
    assert!(err.contains("finite"), "{err}");
    let err = p.set_goal_shares(&sc, &[0.0, 0.0, 0.0]).unwrap_err().to_string();
    assert!(err.contains("all 0"), "{err}");
    p.set_goal_shares(&sc, &[1.0, 2.0, 3.0]).unwrap();
    let shares = p.demand.goal_shares.clone().unwrap();
    // G0 is the east exit, G1 west, G2 south.
    assert_eq!(shares["east"], 1.0);
    assert_eq!(shares["west"], 2.0);
    assert_eq!(shares["south"], 3.0);

    // SUMO's seeds are signed 32-bit: the first seed above is refused before SUMO starts.
    let mut q = SimulateParams::for_scenario(&sc, grit_sumo::sumo::MAX_SEED + 1).unwrap();
    q.duration = 1.0;
    let err = simulate_scenario(&sc, &q, |_, _| {}).unwrap_err().to_string();
    assert!(err.contains("seed 2147483648 is too large"), "{err}");
    let mut q = SimulateParams::for_scenario(&sc, 1).unwrap();
    q.duration = f64::NAN;
    let err = simulate_scenario(&sc, &q, |_, _| {}).unwrap_err().to_string();
    assert!(err.contains("duration"), "{err}");
}

/// A copy of the T-junction scenario directory whose `scenario.toml` has the first `from`
/// (which must be there) replaced by `to`: the directory (kept alive by the caller) and the file.
fn t_junction_copy_with(from: &str, to: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("sumo_nets/t_junction");
    let dir = tempfile::tempdir().unwrap();
    for e in std::fs::read_dir(&src).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), dir.path().join(e.file_name())).unwrap();
    }
    let file = dir.path().join("scenario.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains(from), "{from:?} not in {}", file.display());
    std::fs::write(&file, text.replacen(from, to, 1)).unwrap();
    (dir, file)
}

#[test]
fn sumo_errors_come_back_with_sumo_message() {
    // A copy of the T-junction whose net gives a junction a type SUMO does not know (the lane
    // map does not read junction types, so only SUMO refuses it): the error is SUMO's own.
    let (dir, file) = t_junction_copy_with("entry = \"W2C\"", "entry = \"W2C\"");
    let net = dir.path().join("t_junction.net.xml");
    let text = std::fs::read_to_string(&net).unwrap();
    let bad = text.replacen(
        "<junction id=\"C\" type=\"priority\"",
        "<junction id=\"C\" type=\"NO_SUCH_TYPE\"",
        1,
    );
    assert_ne!(bad, text);
    std::fs::write(&net, bad).unwrap();
    let sc = Scenario::load(&file).unwrap();
    let mut p = SimulateParams::for_scenario(&sc, 1).unwrap();
    p.duration = 5.0;
    let _guard = grit_sumo::sumo::test_lock();
    let err = simulate_scenario(&sc, &p, |_, _| {}).unwrap_err();
    assert!(matches!(err, grit_sumo::Error::Sumo(_)), "{err:?}");
    let msg = err.to_string();
    assert!(msg.contains("junction 'C' is not a valid node type"), "{msg}");
    drop(_guard);
    // SUMO is usable again afterwards.
    let sc = scenario("t_junction");
    let mut p = SimulateParams::for_scenario(&sc, 1).unwrap();
    p.duration = 5.0;
    let _guard = grit_sumo::sumo::test_lock();
    simulate_scenario(&sc, &p, |_, _| {}).unwrap();
}

#[test]
fn a_goal_off_the_map_is_refused_before_sumo_runs() {
    // A copy of the T-junction whose goal G0 lies 15 km away from every lane: `grit eval` and
    // `grit cosim` refuse it, and so does a recording run, before SUMO starts.
    let (_dir, file) = t_junction_copy_with("x = 150.0\n", "x = 15000.0\n");
    let sc = Scenario::load_validated(&file).unwrap();
    let mut p = SimulateParams::for_scenario(&sc, 1).unwrap();
    p.duration = 1.0;
    let _guard = grit_sumo::sumo::test_lock();
    let err = simulate_scenario(&sc, &p, |_, _| {}).expect_err("a goal on no lane is refused");
    let msg = err.to_string();
    assert!(
        msg.contains("t_junction.net.xml")
            && msg.contains("goal G0 at (15000, 78.4) lies on no drivable lane"),
        "{msg}"
    );
}

#[test]
fn a_run_s_duration_is_checked_before_anything_is_written() {
    use grit_sumo::simulate::check_params;
    let sc = scenario("t_junction");
    let with = |duration: f64| {
        let mut p = SimulateParams::for_scenario(&sc, 1).unwrap();
        p.duration = duration;
        check_params(&sc, &p).map_err(|e| e.to_string())
    };
    assert_eq!(with(60.0), Ok(()));
    assert_eq!(with(0.04), Ok(()));
    for d in [0.0, -1.0, f64::INFINITY, f64::NAN] {
        let e = with(d).unwrap_err();
        assert!(e.contains("duration must be > 0 s"), "{d}: {e}");
    }
    let e = with(0.05).unwrap_err();
    assert!(e.contains("0.05") && e.contains("0.04"), "{e}");
    // Frames are counted in u32: frame u32::MAX − 1 is the last one a run may have (and so
    // long a run then fails on the vehicle limit, not on its length); one step more is too long.
    let longest = (u32::MAX - 1) as f64 * 0.04;
    let e = with(longest).unwrap_err();
    assert!(!e.contains("too long") && e.contains("vehicles per run"), "{e}");
    let e = with(longest + 0.04).unwrap_err();
    assert!(e.contains("is too long"), "{e}");
    // Flows ask for vehicles per hour: a day of the default traffic is fine, sixty days are not.
    assert_eq!(with(86_400.0), Ok(()));
    let e = with(60.0 * 86_400.0).unwrap_err();
    assert!(
        e.contains("more than the limit of 100000 vehicles per run"),
        "{e}"
    );
    // A scenario whose step length is not positive cannot be run.
    for bad in ["0.0", "-0.04"] {
        let (_dir, file) = t_junction_copy_with("step_length = 0.04", &format!("step_length = {bad}"));
        let e = match Scenario::load(&file) {
            Err(e) => e.to_string(),
            Ok(sc) => {
                let mut p = SimulateParams::for_scenario(&sc, 1).unwrap();
                p.duration = 1.0;
                check_params(&sc, &p).unwrap_err().to_string()
            }
        };
        assert!(
            e.contains("step length") || e.contains("step_length"),
            "{bad}: {e}"
        );
    }
}

#[test]
fn progress_comes_once_a_simulated_second_and_at_the_last_frame() {
    let sc = scenario("t_junction");
    let mut p = SimulateParams::for_scenario(&sc, 2).unwrap();
    // 55 steps: frames 0..=55, the last one off the once-a-second calls.
    p.duration = 2.2;
    let calls = std::sync::Mutex::new(Vec::new());
    let _guard = grit_sumo::sumo::test_lock();
    let (rec, _) = simulate_scenario(&sc, &p, |t, d| calls.lock().unwrap().push((t, d))).unwrap();
    let calls = calls.into_inner().unwrap();
    let times: Vec<f64> = calls.iter().map(|c| (c.0 * 100.0).round() / 100.0).collect();
    assert_eq!(times, [0.0, 1.0, 2.0, 2.2], "{calls:?}");
    assert!(calls.iter().all(|c| c.1 == 2.2));
    assert_eq!(rec.meta.duration, 2.2);
}
