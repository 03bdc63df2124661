//! The real-site path of the pipeline on a fabricated inD copy: the Lanelet2 example map (from
//! ../shared, skipped when absent) under `maps/`, and recordings under `data/` with vehicles
//! driving along its lanes to two goals. `prepared_map` finds and projects the map with the
//! scenario's origin, `load_recordings` reads and checks the recordings, and the dataset has
//! the expected trajectories, goals and samples.

use grit_sumo::data::{write_recording, AgentClass, AgentState, Recording, RecordingMeta, Track};
use grit_sumo::map::query::{heading_at, point_at};
use grit_sumo::map::{load_lanelet2, LaneMap, Polyline};
use grit_sumo::pipeline::{self, Inputs, NoProgress};
use grit_sumo::scenario::real::{Origin, RealSource};
use grit_sumo::scenario::{Goal, GoalType, Scenario, Source, Split};

fn len_of(p: &Polyline) -> f64 {
    p.arc.last().copied().unwrap_or(0.0)
}

const ORIGIN: [f64; 2] = [49.0, 8.4];
const LOCATION: u32 = 77;

/// A lane of at least 10 m with two drivable successors, each continued (first successor)
/// until at least 15 m long and ending on different lanes: (lane, chain 1, chain 2).
fn fork(map: &LaneMap) -> Option<(usize, Vec<usize>, Vec<usize>)> {
    let chain = |first: usize| -> Option<Vec<usize>> {
        let mut c = vec![first];
        let mut len = map.lanes[first].length();
        while len < 15.0 && c.len() < 6 {
            let last = &map.lanes[*c.last().unwrap()];
            let next = *last
                .successors
                .iter()
                .find(|&&x| map.lanes[x as usize].drivable)? as usize;
            if c.contains(&next) {
                return None;
            }
            len += map.lanes[next].length();
            c.push(next);
        }
        (len >= 15.0).then_some(c)
    };
    (0..map.lanes.len()).find_map(|l| {
        let lane = &map.lanes[l];
        if !lane.drivable || lane.length() < 10.0 {
            return None;
        }
        let chains: Vec<Vec<usize>> = lane
            .successors
            .iter()
            .filter(|&&x| map.lanes[x as usize].drivable)
            .filter_map(|&x| chain(x as usize))
            .collect();
        let a = chains.first()?;
        let b = chains.iter().find(|b| b.iter().all(|x| !a.contains(x)))?;
        Some((l, a.clone(), b.clone()))
    })
}

/// States every 0.4 m (10 m/s at 25 Hz) along `path`, up to `until` metres into the last
/// polyline.
fn drive(path: &[&Polyline], until: f64, f0: u32) -> Vec<AgentState> {
    let mut out = Vec::new();
    for (k, pl) in path.iter().enumerate() {
        let end = if k + 1 == path.len() { until } else { len_of(pl) };
        let mut s = if k == 0 { 0.5 } else { 0.2 };
        while s < end {
            let p = point_at(pl, s);
            let h = heading_at(pl, s);
            out.push(AgentState {
                frame: f0 + out.len() as u32,
                x: p.x,
                y: p.y,
                heading: h,
                vx: 10.0 * h.cos(),
                vy: 10.0 * h.sin(),
                ax: 0.0,
                ay: 0.0,
                v_lon: 10.0,
                v_lat: 0.0,
                a_lon: 0.0,
                a_lat: 0.0,
            });
            s += 0.4;
        }
    }
    out
}

fn recording(id: u32, location: u32, tracks: Vec<Track>) -> Recording {
    let last = tracks.iter().map(|t| t.final_frame()).max().unwrap();
    Recording {
        meta: RecordingMeta {
            id,
            location_id: location,
            frame_rate: 25.0,
            speed_limit: 13.89,
            weekday: "monday".into(),
            start_time: 8.0,
            duration: last as f64 / 25.0,
            lat_location: ORIGIN[0],
            lon_location: ORIGIN[1],
            x_utm_origin: 0.0,
            y_utm_origin: 0.0,
            ortho_px_to_meter: 0.01,
        },
        tracks,
    }
}

#[test]
fn real_site_dataset_from_a_users_copy() {
    let Some(shared) = grit_sumo::util::shared_dir() else {
        eprintln!("skipping: ../shared (Lanelet2 example map fixture) is absent");
        return;
    };
    let osm = shared.join("fixtures/lanelet2/mapping_example.osm");
    if !osm.is_file() {
        eprintln!("skipping: {} is absent", osm.display());
        return;
    }
    let map = load_lanelet2(&osm, ORIGIN).unwrap();
    let (l, c1, c2) = fork(&map).expect("the example map has a fork");
    let path = |c: &[usize]| -> Vec<&Polyline> {
        std::iter::once(l)
            .chain(c.iter().copied())
            .map(|i| &map.lanes[i].centreline)
            .collect()
    };
    let (path1, path2) = (path(&c1), path(&c2));
    let (p1, p2) = (*path1.last().unwrap(), *path2.last().unwrap());
    let g = |p: &Polyline| point_at(p, len_of(p) - 3.0);
    let goals: Vec<Goal> = [g(p1), g(p2)]
        .iter()
        .enumerate()
        .map(|(i, p)| Goal {
            name: format!("G{i}"),
            x: p.x,
            y: p.y,
            radius: None,
            types: GoalType::ALL.to_vec(),
        })
        .collect();
    let scenario = Scenario {
        name: "example_site".into(),
        description: String::new(),
        goal_radius: 1.5,
        goals,
        split: Split {
            train: vec![1],
            valid: vec![],
            test: vec![2],
        },
        source: Source::Real(RealSource {
            dataset: "ind".into(),
            location_id: LOCATION,
            recordings: vec![1, 2],
            map_files: vec!["example.osm".into(), "mapping_example.osm".into()],
            origin: Origin {
                lat: ORIGIN[0],
                lon: ORIGIN[1],
            },
        }),
        training: None,
        dir: ".".into(),
    };
    scenario.validate().unwrap();

    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("inD");
    std::fs::create_dir_all(root.join("maps")).unwrap();
    std::fs::copy(&osm, root.join("maps/mapping_example.osm")).unwrap();
    let t0 = drive(&path1, len_of(p1) - 2.0, 0);
    let t1 = drive(&path2, len_of(p2) - 2.0, 10);
    let (n0, n1) = (t0.len(), t1.len());
    let track = |id, states: Vec<AgentState>| Track {
        id,
        class: AgentClass::Car,
        width: 1.8,
        length: 4.5,
        initial_frame: states[0].frame,
        states,
    };
    write_recording(
        &root.join("data"),
        &recording(1, LOCATION, vec![track(0, t0), track(1, t1)]),
    )
    .unwrap();
    let t2 = drive(&path2, len_of(p2) - 2.0, 0);
    write_recording(&root.join("data"), &recording(2, 5, vec![track(0, t2)])).unwrap();

    let pm = pipeline::prepared_map(&scenario, Some(&root)).unwrap();
    assert_eq!(pm.map.lanes.len(), map.lanes.len());
    let inputs = Inputs {
        data: Some(root.clone()),
        ..Inputs::default()
    };
    let recs = pipeline::load_recordings(&scenario, &inputs, &[1], &NoProgress).unwrap();
    assert_eq!(recs[0].tracks.len(), 2);
    let rows = pipeline::build_rows(&scenario, &pm, &recs).unwrap();
    // Both vehicles are included, each with its own true goal and 11 samples over 2 goals.
    for (agent, goal, n) in [(0u32, 0usize, n0), (1, 1, n1)] {
        let mine: Vec<_> = rows.iter().filter(|r| r.agent_id == agent).collect();
        assert!(!mine.is_empty(), "vehicle {agent} ({n} states) has no rows");
        assert!(mine.iter().all(|r| r.true_goal == goal && r.episode == 1));
        let frames: std::collections::BTreeSet<u32> = mine.iter().map(|r| r.frame_id).collect();
        assert_eq!(frames.len(), 11);
        let first = mine.iter().filter(|r| r.fraction_observed == 0.0).count();
        assert_eq!(first, 2, "both goals reachable at the start");
    }
    // Recording 2 has another location: refused with the file named.
    let e = pipeline::load_recordings(&scenario, &inputs, &[2], &NoProgress)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("02_recordingMeta.csv") && e.contains("locationId is 5"),
        "{e}"
    );
    // Without the map: the error names the map files expected.
    std::fs::remove_file(root.join("maps/mapping_example.osm")).unwrap();
    let e = pipeline::prepared_map(&scenario, Some(&root))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("mapping_example.osm") && e.contains("not found"),
        "{e}"
    );
}
