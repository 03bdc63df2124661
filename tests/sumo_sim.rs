//! Tests of the in-process SUMO API on the T-junction in tests/data/sumo/.

use grit_sumo::sumo::{
    heading_from_sumo_angle, run_simulation, test_lock, SimConfig, SimRun, Simulation, Snapshot,
    SnapshotFields, SumoError,
};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/sumo")
        .join(name)
}

fn tjunction() -> SimConfig {
    SimConfig::new(data("tjunction.net.xml"))
        .route_file(data("tjunction.rou.xml"))
        .seed(42)
}

/// Writes `xml` as a route file in `dir`.
fn route_file(dir: &tempfile::TempDir, xml: &str) -> PathBuf {
    let p = dir.path().join("test.rou.xml");
    std::fs::write(&p, xml).unwrap();
    p
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

#[test]
fn start_step_close_and_restart() {
    let _g = test_lock();
    let mut sim = Simulation::start(&tjunction().end(40.0)).expect("start");
    assert!(Simulation::is_running());
    assert_eq!(sim.end_time(), Some(40.0));
    assert_eq!(sim.time().unwrap(), 0.0);
    assert!((sim.delta_t().unwrap() - 0.04).abs() < 1e-12);
    let mut steps = 0;
    while !sim.reached_end().unwrap() {
        sim.step().unwrap();
        steps += 1;
    }
    assert_eq!(steps, 1000, "40 s at 0.04 s per step");
    assert!((sim.time().unwrap() - 40.0).abs() < 1e-9);
    let c = sim.counters().unwrap();
    assert_eq!(c.steps, 1000);
    assert!(c.departed > 0, "vehicles were inserted in 40 s: {c:?}");
    sim.close().expect("close");
    assert!(!Simulation::is_running());
    // A second simulation after close starts from scratch.
    let mut sim = Simulation::start(&tjunction()).expect("restart");
    assert_eq!(sim.end_time(), None);
    assert_eq!(sim.time().unwrap(), 0.0);
    sim.step().unwrap();
    assert!((sim.time().unwrap() - 0.04).abs() < 1e-9);
}

#[test]
fn one_simulation_per_process() {
    let _g = test_lock();
    let first = Simulation::start(&tjunction()).expect("first");
    match Simulation::start(&tjunction()) {
        Err(SumoError::AlreadyRunning) => {}
        other => panic!("expected AlreadyRunning, got {other:?}"),
    }
    // The failed second start must not have disturbed the first.
    let mut first = first;
    first.step().expect("first still steps");
    drop(first);
    let again = Simulation::start(&tjunction()).expect("start after drop");
    drop(again);
}

#[test]
fn missing_and_malformed_net_are_errors() {
    let _g = test_lock();
    match Simulation::start(&SimConfig::new("/nonexistent/dir/none.net.xml")) {
        Err(SumoError::Config(m)) => assert!(m.contains("/nonexistent/dir/none.net.xml"), "{m}"),
        other => panic!("expected a config error, got {other:?}"),
    }
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.net.xml");
    std::fs::write(
        &bad,
        "<net version=\"1.20\"><edge id=\"a\" from=\"x\"><lane id=\"a_0\" </edge>",
    )
    .unwrap();
    match Simulation::start(&SimConfig::new(&bad)) {
        Err(SumoError::Sumo(m)) => {
            assert!(!m.is_empty());
            assert!(m.contains("bad.net.xml"), "message should name the file: {m}");
            // SUMO's own diagnosis (captured from its stderr) is in the message.
            assert!(m.contains("unterminated start tag"), "SUMO's message: {m}");
        }
        other => panic!("expected a SUMO error, got {other:?}"),
    }
    assert!(!Simulation::is_running(), "a failed start releases the guard");
    let dir2 = tempfile::tempdir().unwrap();
    let badroute = dir2.path().join("bad.rou.xml");
    std::fs::write(
        &badroute,
        "<routes><vehicle id=\"v\" depart=\"0\" route=\"nosuchroute\"/></routes>",
    )
    .unwrap();
    match Simulation::start(&SimConfig::new(data("tjunction.net.xml")).route_file(&badroute)) {
        Err(SumoError::Sumo(m)) => assert!(m.contains("nosuchroute"), "{m}"),
        other => panic!("expected a SUMO error for an unknown route, got {other:?}"),
    }
    // SUMO recovers: a good simulation starts afterwards.
    let mut sim = Simulation::start(&tjunction()).expect("good start after failures");
    sim.step().unwrap();
}

#[test]
fn snapshot_matches_sumo_getters() {
    let _g = test_lock();
    let config = SimConfig::new(data("tjunction.net.xml"))
        .route_file(data("tjunction_dense.rou.xml"))
        .seed(42);
    let mut sim = Simulation::start(&config).unwrap();
    let mut snap = Snapshot::default();
    let mut motion = Snapshot::default();
    let mut checked = 0;
    let mut max_vehicles = 0;
    let mut classes = std::collections::BTreeSet::new();
    for _ in 0..3000 {
        sim.step().unwrap();
        sim.snapshot(&mut snap).unwrap();
        assert_eq!(snap.invalid, 0);
        // The motion-only read of the same step: the same vehicles and values, no lane fields.
        sim.snapshot_fields(&mut motion, SnapshotFields::Motion).unwrap();
        assert_eq!(motion.time, snap.time);
        assert_eq!(motion.vehicles.len(), snap.vehicles.len());
        for (m, v) in motion.vehicles.iter().zip(&snap.vehicles) {
            let lane_free = grit_sumo::sumo::VehicleState {
                lane: None,
                lane_index: None,
                lane_pos: None,
                lat_offset: None,
                edge: None,
                ..*v
            };
            assert_eq!(*m, lane_free);
        }
        max_vehicles = max_vehicles.max(snap.vehicles.len());
        assert_eq!(snap.vehicles.len(), sim.vehicle_ids().unwrap().len());
        assert_eq!(snap.vehicles.len(), sim.vehicle_count().unwrap());
        for v in &snap.vehicles {
            let id = sim.name(v.id).to_string();
            let g = sim.getter_state(&id).unwrap();
            assert_eq!(v.front_x, g.x);
            assert_eq!(v.front_y, g.y);
            assert_eq!(v.speed, g.speed);
            assert_eq!(v.accel, g.accel);
            assert_eq!(v.lat_speed, g.lat_speed);
            assert_eq!(v.lane_pos, Some(g.lane_pos));
            assert_eq!(v.length, g.length);
            assert_eq!(v.width, g.width);
            let a = g.angle.to_radians();
            assert!((v.x - (g.x - 0.5 * g.length * a.sin())).abs() < 1e-9);
            assert!((v.y - (g.y - 0.5 * g.length * a.cos())).abs() < 1e-9);
            assert!(angle_diff(v.heading, heading_from_sumo_angle(g.angle)) < 1e-12);
            // The centre is half a length behind the front bumper along the heading.
            let d = ((v.front_x - v.x).powi(2) + (v.front_y - v.y).powi(2)).sqrt();
            assert!((d - 0.5 * v.length).abs() < 1e-9);
            let lane = sim.name(v.lane.expect("on a lane"));
            let edge = sim.name(v.edge.expect("on an edge"));
            assert!(lane.starts_with(edge), "lane {lane} of edge {edge}");
            classes.insert((sim.name(v.vtype).to_string(), sim.name(v.vclass).to_string()));
            checked += 1;
        }
    }
    assert!(checked > 500, "checked {checked} vehicle states");
    assert!(
        max_vehicles > 16,
        "the snapshot buffer grew past its initial 16: {max_vehicles}"
    );
    assert!(
        classes.contains(&("car".into(), "passenger".into())),
        "{classes:?}"
    );
    assert!(classes.contains(&("truck".into(), "truck".into())), "{classes:?}");
}

/// Centre x, y, heading, speed.
type State = (f64, f64, f64, f64);

/// Per (time in ms, vehicle).
type States = BTreeMap<(i64, String), State>;

#[test]
fn snapshot_matches_fcd_output_and_motion() {
    let _g = test_lock();
    let dir = tempfile::tempdir().unwrap();
    let fcd = dir.path().join("fcd.xml");
    let config = tjunction()
        .end(120.0)
        .args(["--fcd-output", fcd.to_str().unwrap(), "--precision", "6"]);
    let mut sim = Simulation::start(&config).unwrap();
    let mut snap = Snapshot::default();
    let mut ours = States::new();
    let mut lengths = BTreeMap::new();
    while !sim.reached_end().unwrap() {
        sim.step().unwrap();
        sim.snapshot(&mut snap).unwrap();
        for v in &snap.vehicles {
            let key = ((snap.time * 1000.0).round() as i64, sim.name(v.id).to_string());
            ours.insert(key, (v.x, v.y, v.heading, v.speed));
            lengths.insert(sim.name(v.id).to_string(), v.length);
        }
    }
    sim.close().unwrap(); // flushes the FCD file
    let text = std::fs::read_to_string(&fcd).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let mut matched = 0;
    for ts in doc.descendants().filter(|n| n.has_tag_name("timestep")) {
        let t: f64 = ts.attribute("time").unwrap().parse().unwrap();
        for veh in ts.children().filter(|n| n.has_tag_name("vehicle")) {
            let id = veh.attribute("id").unwrap().to_string();
            let num = |k: &str| veh.attribute(k).unwrap().parse::<f64>().unwrap();
            let (fx, fy, angle, speed) = (num("x"), num("y"), num("angle"), num("speed"));
            let Some(&(cx, cy, h, v)) = ours.get(&((t * 1000.0).round() as i64, id.clone())) else {
                continue;
            };
            let len = lengths[&id];
            // FCD reports the front bumper and compass degrees; we report the centre and radians.
            let a = angle.to_radians();
            assert!(
                (cx - (fx - 0.5 * len * a.sin())).abs() < 1e-4,
                "{id} at {t}: centre {cx},{cy} front {fx},{fy} angle {angle} len {len} heading {h}"
            );
            assert!((cy - (fy - 0.5 * len * a.cos())).abs() < 1e-4, "{id} at {t}");
            assert!(
                angle_diff(h, heading_from_sumo_angle(angle)) < 1e-5,
                "{id} at {t}"
            );
            assert!((v - speed).abs() < 1e-4);
            matched += 1;
        }
    }
    assert!(matched > 1000, "matched {matched} FCD records");
    assert!(
        matched as f64 >= 0.99 * ours.len() as f64,
        "{matched} of {}",
        ours.len()
    );

    // Heading convention, independent of SUMO's angle: the heading points along the motion.
    let mut moving = 0;
    let mut by_vehicle: BTreeMap<&str, Vec<(i64, State)>> = BTreeMap::new();
    for ((t, id), s) in &ours {
        by_vehicle.entry(id.as_str()).or_default().push((*t, *s));
    }
    for track in by_vehicle.values() {
        let mut track = track.clone();
        track.sort_by_key(|(t, _)| *t);
        for w in track.windows(2) {
            let (a, b) = (w[0].1, w[1].1);
            if a.3 < 3.0 || (w[1].0 - w[0].0) != 40 {
                continue;
            }
            let dir = (b.1 - a.1).atan2(b.0 - a.0);
            // Straight stretches: the heading does not change within the step.
            if angle_diff(a.2, b.2) < 1e-9 {
                assert!(angle_diff(dir, b.2) < 1e-3, "motion {dir} vs heading {}", b.2);
                moving += 1;
            }
        }
    }
    assert!(moving > 1000, "checked {moving} straight moving steps");
}

#[test]
fn injected_vehicle_follows_poses() {
    let _g = test_lock();
    let mut sim = Simulation::start(&tjunction()).unwrap();
    for _ in 0..25 {
        sim.step().unwrap();
    }
    sim.add_external_vehicle("ego", &["W2C", "C2E"], None).unwrap();
    let mut snap = Snapshot::default();
    // Eastbound along the main road's lane (y = 148.4), then a gentle S-curve, 10 m/s.
    let mut worst: f64 = 0.0;
    let mut seen = 0;
    for k in 0..200 {
        let t = k as f64 * 0.04;
        let x = 40.0 + 10.0 * t;
        let y = 148.4 + 0.8 * (0.5 * t).sin();
        let heading = (0.8 * 0.5 * (0.5 * t).cos() / 10.0).atan();
        sim.move_to_pose("ego", x, y, heading).unwrap();
        sim.step().unwrap();
        sim.snapshot(&mut snap).unwrap();
        let ego = snap.vehicles.iter().find(|v| sim.name(v.id) == "ego");
        let ego = ego.unwrap_or_else(|| panic!("ego missing at step {k}"));
        let err = ((ego.x - x).powi(2) + (ego.y - y).powi(2)).sqrt();
        worst = worst.max(err);
        assert!(
            err < 0.1,
            "step {k}: at ({}, {}), asked ({x}, {y}), error {err}",
            ego.x,
            ego.y
        );
        assert!(
            angle_diff(ego.heading, heading) < 0.01,
            "step {k}: heading {} vs {heading}",
            ego.heading
        );
        seen += 1;
    }
    assert_eq!(seen, 200);
    // Unknown vehicle: SUMO's message comes back as an error.
    match sim.move_to_pose("nobody", 0.0, 0.0, 0.0) {
        Err(SumoError::Sumo(m)) => assert!(m.contains("nobody"), "{m}"),
        other => panic!("expected a SUMO error, got {other:?}"),
    }
    // A pose that is not finite never reaches SUMO, whichever part it is.
    for (x, y, h) in [
        (f64::NAN, 148.4, 0.0),
        (60.0, f64::INFINITY, 0.0),
        (60.0, 148.4, f64::NAN),
    ] {
        match sim.move_to_pose("ego", x, y, h) {
            Err(SumoError::Config(m)) => assert!(m.contains("ego") && m.contains("not finite"), "{m}"),
            other => panic!("({x}, {y}, {h}): {other:?}"),
        }
    }
    // An empty route is refused before SUMO sees it.
    assert!(matches!(
        sim.add_external_vehicle("ego2", &[], None),
        Err(SumoError::Config(_))
    ));
    eprintln!("injected vehicle: worst position error {worst:.2e} m");
}

#[test]
fn same_seed_same_trajectories_different_seed_different() {
    let _g = test_lock();
    let dir = tempfile::tempdir().unwrap();
    let run = |seed: u64, name: &str| {
        let out = dir.path().join(name);
        let r = SimRun {
            net: data("tjunction.net.xml"),
            routes: vec![data("tjunction.rou.xml")],
            seed,
            end: 120.0,
            step_length: None,
            trajectories: Some(out.clone()),
            extra_args: vec![],
        };
        let s = run_simulation(&r, |_, _| {}).unwrap();
        assert!(s.vehicle_states > 0);
        // 120 s of 0.04 s steps from time 0; the rate is steps over wall time.
        assert_eq!(s.steps, 3000);
        assert!((s.simulated_s - 120.0).abs() < 1e-9, "{}", s.simulated_s);
        assert!(
            (s.steps_per_s * s.wall_s.max(1e-9) - 3000.0).abs() < 1e-6,
            "{} steps/s over {} s",
            s.steps_per_s,
            s.wall_s
        );
        let text = std::fs::read_to_string(&out).unwrap();
        assert_eq!(s.vehicle_states as usize, text.lines().count() - 1);
        assert!(s.inserted >= s.arrived && s.arrived > 0, "{s:?}");
        std::fs::read(out).unwrap()
    };
    let a = run(5, "a.csv");
    let b = run(5, "b.csv");
    let c = run(6, "c.csv");
    assert!(a.len() > 10_000);
    assert!(a == b, "same seed must give byte-identical trajectories");
    assert!(a != c, "a different seed must give different trajectories");
}

#[test]
fn a_run_s_times_are_checked_before_sumo_starts() {
    let run = |end: f64, step_length: Option<f64>| SimRun {
        net: data("tjunction.net.xml"),
        routes: vec![],
        seed: 1,
        end,
        step_length,
        trajectories: None,
        extra_args: vec![],
    };
    assert!(run(grit_sumo::sumo::MAX_SIM_SECONDS, None).check().is_ok());
    assert!(run(0.04, None).check().is_ok());
    assert!(run(0.001, Some(0.001)).check().is_ok());
    for (end, dt) in [
        (grit_sumo::sumo::MAX_SIM_SECONDS + 1.0, None),
        (f64::INFINITY, None),
        (f64::NAN, None),
        (0.039, None),
        (1.0, Some(0.0009)),
        (1.0, Some(f64::NAN)),
    ] {
        match run(end, dt).check() {
            Err(SumoError::Config(m)) => assert!(m.contains(" s"), "{m}"),
            other => panic!("end {end} step {dt:?}: {other:?}"),
        }
    }
}

#[test]
fn without_an_end_time_a_run_ends_when_no_vehicle_is_left() {
    let _g = test_lock();
    let dir = tempfile::tempdir().unwrap();
    let routes = route_file(
        &dir,
        r#"<routes><route id="r" edges="W2C C2E"/><vehicle id="v" route="r" depart="2" departSpeed="max"/></routes>"#,
    );
    let mut sim = Simulation::start(&SimConfig::new(data("tjunction.net.xml")).route_file(&routes)).unwrap();
    assert_eq!(sim.end_time(), None);
    // Waiting to be inserted counts: the run has not ended before the departure.
    assert_eq!(sim.min_expected().unwrap(), 1);
    assert!(!sim.reached_end().unwrap());
    let (mut steps, mut seen) = (0u32, false);
    while !sim.reached_end().unwrap() {
        sim.step().unwrap();
        steps += 1;
        seen |= sim.vehicle_count().unwrap() == 1;
        assert!(steps < 10_000, "the vehicle never left");
    }
    assert!(seen);
    assert_eq!(sim.min_expected().unwrap(), 0);
    assert_eq!(sim.counters().unwrap().arrived, 1);
    // It departed at 2 s and drove two edges: the run ended well after its departure.
    assert!(sim.time().unwrap() > 5.0, "{}", sim.time().unwrap());
}

#[test]
fn departures_arrivals_and_teleports_are_listed_by_step() {
    let _g = test_lock();
    let dir = tempfile::tempdir().unwrap();
    // "a" stops for 100 s on the single-lane W2C; "b" behind it waits and, with teleporting
    // after 3 s of waiting, jumps ahead; "c" drives the other way. (SUMO wants vehicles sorted
    // by departure.)
    let routes = route_file(
        &dir,
        r#"<routes><route id="we" edges="W2C C2E"/><route id="ew" edges="E2C C2W"/>
<vehicle id="a" route="we" depart="0"><stop lane="W2C_0" endPos="60" duration="100"/></vehicle>
<vehicle id="c" route="ew" depart="1" departSpeed="max"/>
<vehicle id="b" route="we" depart="2"/></routes>"#,
    );
    let config = SimConfig::new(data("tjunction.net.xml"))
        .route_file(&routes)
        .end(60.0)
        .teleporting(true)
        .args(["--time-to-teleport", "3"]);
    let mut sim = Simulation::start(&config).unwrap();
    let mut snap = Snapshot::default();
    let (mut departed, mut arrived, mut teleported) = (Vec::new(), Vec::new(), Vec::new());
    while !sim.reached_end().unwrap() {
        sim.step().unwrap();
        let t = sim.time().unwrap();
        departed.extend(sim.departed_ids().unwrap().into_iter().map(|v| (v, t)));
        arrived.extend(sim.arrived_ids().unwrap());
        teleported.extend(sim.teleported_ids().unwrap());
        sim.snapshot(&mut snap).unwrap();
        let mut running = sim.vehicle_ids().unwrap();
        let mut in_snap: Vec<String> = snap.vehicles.iter().map(|v| sim.name(v.id).to_string()).collect();
        running.sort();
        in_snap.sort();
        assert_eq!(running, in_snap, "at {t}");
        assert_eq!(snap.invalid, 0);
    }
    let names: Vec<&str> = departed.iter().map(|(v, _)| v.as_str()).collect();
    assert_eq!(names, ["a", "c", "b"], "{departed:?}");
    assert!(departed[1].1 > 1.0 && departed[1].1 < 1.1, "{departed:?}");
    assert_eq!(teleported, ["b"]);
    // "c" crossed and "b" was teleported past "a"; "a" is still stopped.
    assert!(
        arrived.contains(&"c".to_string()) && !arrived.contains(&"a".to_string()),
        "{arrived:?}"
    );
    let c = sim.counters().unwrap();
    assert_eq!((c.departed, c.arrived, c.teleports), (3, arrived.len() as u64, 1));
}

#[test]
fn the_cpp_benchmark_loop_reads_what_the_rust_snapshot_reads() {
    let _g = test_lock();
    let steps = 500;
    let mut sim = Simulation::start(&tjunction()).unwrap();
    let (cpp_sum, cpp_n) = sim.bench_cpp_loop(steps).unwrap();
    assert!((sim.time().unwrap() - 0.04 * steps as f64).abs() < 1e-9);
    sim.close().unwrap();
    // The same seed, stepped from Rust: the same vehicle states and the same checksum (centre
    // position, heading, speed, acceleration, lateral speed and lane position summed).
    let mut sim = Simulation::start(&tjunction()).unwrap();
    let mut snap = Snapshot::default();
    let (mut sum, mut n) = (0.0, 0u64);
    for _ in 0..steps {
        sim.step().unwrap();
        sim.snapshot(&mut snap).unwrap();
        for v in &snap.vehicles {
            sum += v.x + v.y + v.heading + v.speed + v.accel + v.lat_speed + v.lane_pos.unwrap();
        }
        n += snap.vehicles.len() as u64;
    }
    assert!(n > 100, "{n} vehicle states");
    assert_eq!(cpp_n, n);
    assert!(
        (cpp_sum - sum).abs() <= 1e-9 * sum.abs(),
        "C++ {cpp_sum} vs Rust {sum}"
    );
}
