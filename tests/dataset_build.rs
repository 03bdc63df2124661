//! Dataset building on a synthetic recording: labelling, trimming, multi-goal prefix,
//! inclusion, 11 sample indices, one row per (sample, reachable goal), CSV round trip, CSVs
//! of another scenario refused.

#[path = "support/handmaps.rs"]
mod handmaps;

use grit_sumo::data::{AgentClass, AgentState, Recording, Track};
use grit_sumo::dataset::{
    build_dataset, build_dataset_with, check_rows, label_track, multi_goal_prefix, read_csv, read_csv_for,
    read_csv_for_from, read_csv_from, sample_indices, write_csv, DatasetError, DatasetOptions, CSV_COLUMNS,
};
use grit_sumo::goals::reachable_count;
use grit_sumo::map::PreparedMap;
use grit_sumo::scenario::{GoalType, Scenario};
use handmaps::*;

fn scenario() -> (Scenario, PreparedMap) {
    let (map, goals) = t_junction();
    let pm = PreparedMap::new(map, &goals).unwrap();
    (hand_scenario("hand_t", goals), pm)
}

/// States along y = −1.6 heading east from x0, dx per frame, starting at frame f0.
fn east(f0: u32, x0: f64, dx: f64, n: u32, v: f64) -> Vec<AgentState> {
    (0..n)
        .map(|k| AgentState {
            frame: f0 + k,
            x: x0 + dx * k as f64,
            y: -1.6,
            heading: 0.0,
            vx: v,
            vy: 0.0,
            ax: 0.0,
            ay: 0.0,
            v_lon: v,
            v_lat: 0.0,
            a_lon: 0.1,
            a_lat: 0.0,
        })
        .collect()
}

fn track(id: u32, class: AgentClass, states: Vec<AgentState>) -> Track {
    hand_track(id, class, states)
}

fn recording(id: u32, tracks: Vec<Track>) -> Recording {
    hand_recording(id, tracks)
}

fn main_recording() -> Recording {
    recording(
        7,
        vec![
            // The car of interest: x = −45 + 0.5 k from frame 100.
            track(1, AgentClass::Car, east(100, -45.0, 0.5, 200, 12.5)),
            // A bicycle 10 m ahead at the same pace: not a target, but a vehicle in front.
            track(2, AgentClass::Bicycle, east(100, -35.0, 0.5, 200, 4.0)),
            // Starts just before the junction: prefix too short.
            track(3, AgentClass::Car, east(100, -5.5, 0.5, 120, 12.5)),
            // Never reaches a goal (stops on W_in).
            track(4, AgentClass::Car, east(0, -49.0, 0.1, 60, 2.5)),
            // A pedestrian walking along: ignored everywhere.
            track(5, AgentClass::Pedestrian, east(100, -40.0, 0.05, 200, 1.2)),
        ],
    )
}

#[test]
fn labelling_takes_the_last_goal_reached() {
    let (sc, _) = scenario();
    let mut states = east(0, -45.0, 0.5, 200, 12.5);
    // First reached at x = 38.5 (1.5 m before G0 at x = 40): index 167.
    let lab = label_track(&sc, &states).unwrap();
    assert_eq!((lab.true_goal, lab.goal_index, lab.trimmed_len), (0, 167, 168));
    // Pass within 1.4 m of G1 (−1.6, −40) at index 20: G0 is still reached later, so G0.
    states[20].x = -1.6 + 1.4;
    states[20].y = -40.0;
    let lab = label_track(&sc, &states).unwrap();
    assert_eq!(lab.true_goal, 0);
    // Each goal counts at its first reach: G1 (index 20) before G0 (167), so still G0.
    states[180].x = -1.6;
    states[180].y = -40.0;
    let lab = label_track(&sc, &states).unwrap();
    assert_eq!((lab.true_goal, lab.goal_index), (0, 167));
    // Reaching G1 first after G0 makes G1 the true goal.
    states[20] = east(20, -35.0, 0.0, 1, 12.5)[0];
    let lab = label_track(&sc, &states).unwrap();
    assert_eq!((lab.true_goal, lab.goal_index, lab.trimmed_len), (1, 180, 181));
    // 1.6 m away is outside the radius.
    let far: Vec<AgentState> = east(0, 38.4, 0.0, 5, 0.0)
        .into_iter()
        .map(|mut s| {
            s.y = -1.6 + 1.6;
            s.x = 40.0;
            s
        })
        .collect();
    assert!(label_track(&sc, &far).is_none());
}

#[test]
fn sample_indices_are_evenly_spaced() {
    assert_eq!(sample_indices(11), [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]);
    assert_eq!(sample_indices(30), [0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20]);
    assert_eq!(sample_indices(31), [0, 3, 6, 9, 12, 15, 18, 21, 24, 27, 30]);
}

#[test]
fn dataset_rows_for_the_synthetic_recording() {
    let (sc, pm) = scenario();
    let rec = main_recording();
    let rows = build_dataset(&sc, &pm, std::slice::from_ref(&rec)).unwrap();
    // Only track 1 is included.
    assert!(
        rows.iter().all(|r| r.agent_id == 1),
        "{:?}",
        rows.iter().map(|r| r.agent_id).collect::<Vec<_>>()
    );
    // Trimmed at the goal frame (index 167, included); prefix = leading states with > 1 goal.
    let traj = &rec.tracks[0].states[..168];
    let prefix = multi_goal_prefix(&pm, traj);
    let oracle = traj
        .iter()
        .take_while(|s| reachable_count(&pm, s.x, s.y, s.heading) > 1)
        .count();
    assert_eq!(prefix, oracle);
    // The right turn stops being a candidate around x = −1.6 (|angle| reaches π/4 there).
    let x_end = traj[prefix].x;
    assert!((-2.5..=-1.0).contains(&x_end), "prefix ends at x = {x_end}");
    let step = (prefix - 1) / 10;
    assert_eq!(rows.len(), 22, "11 samples × 2 reachable goals");
    for (k, pair) in rows.chunks(2).enumerate() {
        let frame = 100 + (k * step) as u32;
        for (r, goal, ty) in [
            (&pair[0], 0usize, GoalType::StraightOn),
            (&pair[1], 1usize, GoalType::TurnRight),
        ] {
            assert_eq!(r.frame_id, frame);
            assert_eq!(r.initial_frame_id, 100);
            assert_eq!(r.possible_goal, goal);
            assert_eq!(r.goal_type, ty);
            assert_eq!(r.true_goal, 0);
            assert_eq!(r.true_goal_type, GoalType::StraightOn);
            assert_eq!(r.fraction_observed, k as f64 / 10.0);
            assert_eq!(r.episode, 7);
            assert_eq!(r.features[2], 12.5);
            assert_eq!(r.features[3], 0.1);
            assert_eq!(r.features[1], 1.0);
        }
        // The bicycle 10 m ahead while both are on W_in.
        let x = -45.0 + 0.5 * (k * step) as f64;
        if x + 10.0 < -6.0 {
            assert!(
                (pair[0].features[5] - 10.0).abs() < 1e-9,
                "k={k} x={x} {:?}",
                pair[0].features
            );
            assert_eq!(pair[0].features[6], 4.0);
            assert!((pair[1].features[5] - 10.0).abs() < 1e-9);
        }
        // Path length to G0: 85 m from x = −45.
        assert!((pair[0].features[0] - (85.0 - 0.5 * (k * step) as f64)).abs() < 1e-9);
    }
}

#[test]
fn target_classes_and_determinism() {
    let (sc, pm) = scenario();
    let mut rec = main_recording();
    rec.tracks[0].class = AgentClass::Van;
    // Q14 fixed: vans are targets by default.
    let rows = build_dataset(&sc, &pm, std::slice::from_ref(&rec)).unwrap();
    assert_eq!(rows.len(), 22);
    // The reference's class list (car, truck_bus) would drop it.
    let opts = DatasetOptions {
        targets: vec![AgentClass::Car, AgentClass::TruckBus],
    };
    assert!(build_dataset_with(&sc, &pm, std::slice::from_ref(&rec), &opts)
        .unwrap()
        .is_empty());
    // Two recordings: rows in recording order, identical on a second run.
    let rec2 = recording(8, main_recording().tracks);
    let recs = vec![rec.clone(), rec2];
    let a = build_dataset(&sc, &pm, &recs).unwrap();
    let b = build_dataset(&sc, &pm, &recs).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.len(), 44);
    assert!(a[..22].iter().all(|r| r.episode == 7));
    assert!(a[22..].iter().all(|r| r.episode == 8));
}

#[test]
fn non_finite_states_are_an_error() {
    let (sc, pm) = scenario();
    let mut rec = main_recording();
    rec.tracks[1].states[3].x = f64::NAN;
    let e = build_dataset(&sc, &pm, &[rec]).unwrap_err();
    assert!(matches!(e, DatasetError::Invalid(_)));
    let msg = e.to_string();
    assert!(msg.contains("track 2") && msg.contains("frame 103"), "{msg}");
}

#[test]
fn csv_round_trip_and_bytes_stable() {
    let (sc, pm) = scenario();
    let rows = build_dataset(&sc, &pm, &[main_recording()]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("sub").join("d.csv");
    write_csv(&p, &rows).unwrap();
    let bytes1 = std::fs::read(&p).unwrap();
    let text = String::from_utf8(bytes1.clone()).unwrap();
    assert_eq!(text.lines().next().unwrap(), CSV_COLUMNS.join(","));
    assert!(text.lines().nth(1).unwrap().contains(",True,"));
    assert_eq!(read_csv(&p).unwrap(), rows);
    write_csv(&p, &rows).unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), bytes1);
    // No temporary files left behind.
    let names: Vec<_> = std::fs::read_dir(p.parent().unwrap()).unwrap().collect();
    assert_eq!(names.len(), 1);
}

#[test]
fn values_that_do_not_print_are_shown_escaped() {
    // A NUL or a byte order mark in a field made "not a number: '1.5'" of a value that reads
    // as a number: the character was in the message as it was, invisible.
    let p = std::path::Path::new("bad.csv");
    let header = CSV_COLUMNS.join(",");
    let good = "1.5,True,3,0.1,0.01,100,20,100,20,straight_on,4,0,0,straight_on,10,5,0,7";
    let cases = [
        (
            good.replacen("1.5", "\u{feff}1.5", 1),
            "column path_to_goal_length: not a number: '\\u{feff}1.5'",
        ),
        (
            good.replacen("True", "\0True", 1),
            "column in_correct_lane: not a boolean: '\\0True'",
        ),
        (
            good.replacen(",4,", ",4\u{7}x,", 1),
            "column agent_id: not an integer: '4\\u{7}x'",
        ),
        (
            good.replacen("straight_on", "straight_on\u{200b}", 1),
            "column goal_type: unknown goal type 'straight_on\\u{200b}'",
        ),
    ];
    for (row, want) in cases {
        let e = read_csv_from(format!("{header}\n{row}\n").as_bytes(), p).unwrap_err();
        assert!(e.to_string().contains(want), "{want}: {e}");
    }
}

#[test]
fn bad_csv_names_file_and_line() {
    let p = std::path::Path::new("bad.csv");
    let e = read_csv_from("a,b\n1,2\n".as_bytes(), p).unwrap_err();
    assert!(e.to_string().starts_with("bad.csv:1:"), "{e}");
    let header = CSV_COLUMNS.join(",");
    let good = "1.5,True,3,0.1,0.01,100,20,100,20,straight_on,4,0,0,straight_on,10,5,0,7";
    let bad_num = "x,True,3,0.1,0.01,100,20,100,20,straight_on,4,0,0,straight_on,10,5,0,7";
    let text = format!("{header}\n{good}\n{bad_num}\n");
    let e = read_csv_from(text.as_bytes(), p).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with("bad.csv:3:") && msg.contains("path_to_goal_length"),
        "{msg}"
    );
    let bad_bool = good.replace("True", "maybe");
    let e = read_csv_from(format!("{header}\n{bad_bool}\n").as_bytes(), p).unwrap_err();
    assert!(e.to_string().contains("in_correct_lane"), "{e}");
    let bad_type = good.replacen("straight_on", "sideways", 1);
    let e = read_csv_from(format!("{header}\n{bad_type}\n").as_bytes(), p).unwrap_err();
    assert!(e.to_string().contains("goal_type"), "{e}");
    // Reference spelling (hyphens) is accepted.
    let hyph = good.replace("straight_on", "straight-on");
    let rows = read_csv_from(format!("{header}\n{hyph}\n").as_bytes(), p).unwrap();
    assert_eq!(rows[0].goal_type, GoalType::StraightOn);
    assert_eq!(rows[0].features[1], 1.0);
    let e = read_csv(std::path::Path::new("/nonexistent/x.csv")).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/x.csv"));
}

#[test]
fn crlf_csv_reads_the_same_and_errors_name_the_right_line() {
    let (sc, pm) = scenario();
    let rows = build_dataset(&sc, &pm, &[main_recording()]).unwrap();
    assert!(rows.len() > 3);
    let mut lf = Vec::new();
    grit_sumo::dataset::write_csv_to(&mut lf, &rows).unwrap();
    let lf = String::from_utf8(lf).unwrap();
    let crlf = lf.replace('\n', "\r\n");
    let p = std::path::Path::new("d.csv");
    assert_eq!(read_csv_from(crlf.as_bytes(), p).unwrap(), rows);
    for text in [&lf, &crlf] {
        let eol = if text.contains('\r') { "\r\n" } else { "\n" };
        let lines: Vec<&str> = text.split(eol).collect();
        // A bad value on line 3 (the second row), then a row with a field missing on line 4
        // (an error of the CSV parser itself).
        let mut bad = lines.clone();
        let nan = format!("NaN{}", &lines[2][lines[2].find(',').unwrap()..]);
        bad[2] = &nan;
        let e = read_csv_from(bad.join(eol).as_bytes(), p)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("d.csv:3: column path_to_goal_length: NaN"),
            "{eol:?}: {e}"
        );
        let mut short = lines.clone();
        let cut = &lines[3][..lines[3].rfind(',').unwrap()];
        short[3] = cut;
        let e = read_csv_from(short.join(eol).as_bytes(), p)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("d.csv:4:"), "{eol:?}: {e}");
    }
}

#[test]
fn header_only_csv_is_refused_where_rows_are_needed() {
    let p = std::path::Path::new("/data/empty.csv");
    let rows = read_csv_from(format!("{}\r\n", CSV_COLUMNS.join(",")).as_bytes(), p).unwrap();
    let e = grit_sumo::dataset::require_rows(p, &rows, "training").unwrap_err();
    assert!(matches!(e, DatasetError::NoRows { .. }));
    assert_eq!(
        e.to_string(),
        "/data/empty.csv: the file has a header but no rows; training needs at least one"
    );
}

#[test]
fn csv_rows_of_another_scenario_are_refused_with_file_line_and_value() {
    // hand_t: G0 straight_on/turn_right, G1 turn_left/turn_right, G2 straight_on/turn_left.
    let (sc, pm) = scenario();
    let rows = build_dataset(&sc, &pm, &[main_recording()]).unwrap();
    assert!(rows.len() > 3);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("d.csv");
    write_csv(&p, &rows).unwrap();
    // The scenario's own dataset passes, row for row.
    assert_eq!(read_csv_for(&p, &sc).unwrap(), rows);
    check_rows(&sc, &rows, "training").unwrap();

    // `single`: G0 configures only straight_on and G1 only turn_left (a goal configuring one
    // type always gets it); G2 keeps two.
    let mut single = sc.clone();
    single.name = "single".into();
    single.goals[0].types = vec![GoalType::StraightOn];
    single.goals[1].types = vec![GoalType::TurnLeft];
    let header = CSV_COLUMNS.join(",");
    let f = "1.5,True,3,0.1,0.01,100,20,100,20";
    let good = format!("{f},straight_on,4,0,0,straight_on,10,5,0,7");
    // A computed type that a goal with several types does not configure is kept (Q13).
    let unconfigured = format!("{f},u_turn,4,2,0,straight_on,10,5,0,7");
    let csv = |third: &str| format!("{header}\n{good}\n{unconfigured}\n{f},{third},10,5,0,7\n");
    let cases = [
        (
            "straight_on,4,3,0,straight_on",
            "column possible_goal: 3 is not a goal of scenario 'single' (its goals are 0 to 2)",
            false,
        ),
        (
            "straight_on,4,0,7,straight_on",
            "column true_goal: 7 is not a goal of scenario 'single' (its goals are 0 to 2)",
            false,
        ),
        (
            "turn_right,4,0,0,straight_on",
            "column goal_type: turn_right is not the goal type of goal 0 (G0) in scenario 'single' \
             (its only type is straight_on)",
            true,
        ),
        (
            "straight_on,4,0,1,straight_on",
            "column true_goal_type: straight_on is not the goal type of goal 1 (G1) in scenario \
             'single' (its only type is turn_left)",
            true,
        ),
    ];
    let name = std::path::Path::new("other.csv");
    for (third, want, fits_hand_t) in cases {
        let text = csv(third);
        // Plain reading does not know the scenario and accepts the row.
        let plain = read_csv_from(text.as_bytes(), name).unwrap();
        assert_eq!(plain.len(), 3);
        let e = read_csv_for_from(text.as_bytes(), name, &single).unwrap_err();
        let msg = e.to_string();
        assert_eq!(
            msg,
            format!("other.csv:4: {want}; is this a dataset of another scenario?")
        );
        match e {
            DatasetError::Scenario { line, scenario, .. } => {
                assert_eq!((line, scenario.as_str()), (4, "single"))
            }
            other => panic!("not a scenario mismatch: {other:?}"),
        }
        // The same rows in memory: named by their index.
        let e = check_rows(&single, &plain, "training").unwrap_err().to_string();
        assert_eq!(
            e,
            format!("training row 2 (episode 7, agent 4, frame 10): {want}")
        );
        // In hand_t, whose goals configure two types each, a type row is a possible one.
        assert_eq!(
            read_csv_for_from(text.as_bytes(), name, &sc).is_ok(),
            fits_hand_t,
            "{third}"
        );
    }
    // Only the good and the unconfigured row: accepted.
    let text = format!("{header}\n{good}\n{unconfigured}\n");
    let kept = read_csv_for_from(text.as_bytes(), name, &single).unwrap();
    assert_eq!(kept[1].goal_type, GoalType::UTurn);
    // From a file, the error names the file's path.
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, csv("straight_on,4,3,0,straight_on")).unwrap();
    let msg = read_csv_for(&bad, &single).unwrap_err().to_string();
    assert!(
        msg.starts_with(&format!("{}:4: column possible_goal: 3 ", bad.display())),
        "{msg}"
    );
}

#[test]
fn online_features_equal_offline_rows() {
    use grit_sumo::features::{FrameAgent, OnlineFeatures};
    let (sc, pm) = scenario();
    let rec = main_recording();
    let rows = build_dataset(&sc, &pm, std::slice::from_ref(&rec)).unwrap();
    let mut online = OnlineFeatures::new(&pm);
    let mut checked = 0;
    for frame in 0..=300u32 {
        let agents: Vec<FrameAgent> = rec
            .tracks
            .iter()
            .filter_map(|t| {
                t.at(frame).map(|s| FrameAgent {
                    id: t.id,
                    class: t.class,
                    state: *s,
                })
            })
            .collect();
        let out = online.step(&agents, |a| a.id == 1);
        for r in rows.iter().filter(|r| r.frame_id == frame) {
            let (_, gf) = out.iter().find(|(id, _)| *id == 1).expect("vehicle 1 online");
            let g = gf.iter().find(|g| g.goal.goal == r.possible_goal).unwrap();
            assert_eq!(g.features, r.features, "frame {frame} goal {}", r.possible_goal);
            assert_eq!(g.goal.goal_type, r.goal_type);
            checked += 1;
        }
    }
    assert_eq!(checked, rows.len());
    assert_eq!(online.first_state(1).unwrap().frame, 100);
    online.forget(1);
    assert!(online.first_state(1).is_none());
}

#[test]
fn online_features_keep_each_first_state_whatever_order_ids_arrive_in() {
    use grit_sumo::features::{FrameAgent, OnlineFeatures};
    let (_sc, pm) = scenario();
    let rec = main_recording();
    let t = &rec.tracks[0];
    let (f0, f1) = (t.states[0].frame, t.final_frame());
    let at = |id: u32, frame: u32| FrameAgent {
        id,
        class: t.class,
        state: *t.at(frame).unwrap(),
    };
    let mut online = OnlineFeatures::new(&pm);
    // Ids arrive 5, then 3 (before the last), then 4 (between), each step's order shuffled.
    online.step(&[at(5, f0)], |_| true);
    online.step(&[at(5, f0 + 1), at(3, f0 + 2)], |_| true);
    online.step(&[at(4, f0 + 3), at(5, f0 + 4), at(3, f0 + 5)], |_| true);
    online.step(&[at(3, f1), at(4, f1), at(5, f1)], |_| true);
    assert_eq!(online.first_state(5).unwrap().frame, f0);
    assert_eq!(online.first_state(3).unwrap().frame, f0 + 2);
    assert_eq!(online.first_state(4).unwrap().frame, f0 + 3);
    online.forget(4);
    assert!(online.first_state(4).is_none());
    assert_eq!(online.first_state(3).unwrap().frame, f0 + 2);
    assert_eq!(online.first_state(5).unwrap().frame, f0);
    // A forgotten id seen again starts afresh.
    online.step(&[at(4, f1)], |_| true);
    assert_eq!(online.first_state(4).unwrap().frame, f1);
}

#[test]
fn provenance_is_written_beside_the_csv_and_refuses_another_scenario() {
    use grit_sumo::dataset::{meta_path, read_meta, write_csv_for, DatasetMeta};
    use sha2::Digest;
    let (sc, pm) = scenario();
    let rows = build_dataset(&sc, &pm, &[main_recording()]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("train.csv");
    let mp = dir.path().join("train.csv.meta.json");
    assert_eq!(meta_path(&p), mp);
    // No provenance file yet: none, and the rows are read (and checked) as for any CSV.
    write_csv(&p, &rows).unwrap();
    assert_eq!(read_meta(&p).unwrap(), None);
    assert_eq!(read_csv_for(&p, &sc).unwrap(), rows);
    write_csv_for(&p, &sc, &[7, 8], &rows).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    // The CSV is the one `write_csv` writes; the provenance names its SHA-256 (hex of the
    // digest computed here).
    let plain = dir.path().join("plain.csv");
    write_csv(&plain, &rows).unwrap();
    assert_eq!(bytes, std::fs::read(&plain).unwrap());
    let sha: String = sha2::Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let want = DatasetMeta {
        scenario: "hand_t".into(),
        recordings: vec![7, 8],
        rows: rows.len(),
        sha256: sha,
    };
    let on_disk: DatasetMeta = serde_json::from_str(&std::fs::read_to_string(&mp).unwrap()).unwrap();
    assert_eq!(on_disk, want);
    assert_eq!(read_meta(&p).unwrap(), Some(want));
    assert_eq!(read_csv_for(&p, &sc).unwrap(), rows);
    // Used for another scenario (same goals, so every row would fit): refused by name.
    let mut other = sc.clone();
    other.name = "other".into();
    match read_csv_for(&p, &other).unwrap_err() {
        DatasetError::OtherScenario {
            path,
            meta,
            built_for,
            scenario,
        } => {
            assert_eq!((path, meta), (p.clone(), mp.clone()));
            assert_eq!((built_for.as_str(), scenario.as_str()), ("hand_t", "other"));
        }
        e => panic!("not refused as another scenario's: {e}"),
    }
    // Edited since: the provenance describes other bytes and is not trusted; the rows fit.
    let mut edited = bytes.clone();
    edited.extend_from_slice(b"\n");
    std::fs::write(&p, &edited).unwrap();
    assert_eq!(read_meta(&p).unwrap(), None);
    assert_eq!(read_csv_for(&p, &other).unwrap(), rows);
    // A provenance file that does not parse, or cannot be read, is an error naming it.
    std::fs::write(&mp, "{\"scenario\": 3}").unwrap();
    let e = read_meta(&p).unwrap_err();
    assert!(matches!(e, DatasetError::Csv { .. }), "{e:?}");
    assert!(e.to_string().starts_with(&format!("{}:1:", mp.display())), "{e}");
    std::fs::remove_file(&mp).unwrap();
    std::fs::create_dir(&mp).unwrap();
    let e = read_meta(&p).unwrap_err();
    match &e {
        DatasetError::Io { path, .. } => assert_eq!(path, &mp),
        other => panic!("not an I/O error: {other:?}"),
    }
}

/// The warnings logged while `f` runs on this thread, as text.
fn warnings_of<T>(f: impl FnOnce() -> T) -> (T, String) {
    use std::sync::{Arc, Mutex};
    #[derive(Clone, Default)]
    struct Buf(Arc<Mutex<Vec<u8>>>);
    impl std::io::Write for Buf {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    let buf = Buf::default();
    let w = buf.clone();
    let sub = tracing_subscriber::fmt()
        .with_max_level(tracing::Level::WARN)
        .with_ansi(false)
        .with_writer(move || w.clone())
        .finish();
    let out = tracing::subscriber::with_default(sub, f);
    let text = String::from_utf8(buf.0.lock().unwrap().clone()).unwrap();
    (out, text)
}

#[test]
fn reading_for_a_scenario_warns_of_unconfigured_goal_types_and_missing_provenance() {
    // hand_t: G0 straight_on/turn_right, G1 turn_left/turn_right, G2 straight_on/turn_left.
    // Line 2 is configured throughout; line 3 has possible goal 2 as a u_turn (its pair
    // unconfigured, the true pair configured), line 4 a true goal type u_turn (the other way
    // round). Both are kept (Q13) and counted in one warning naming the first line.
    let (sc, _) = scenario();
    let header = CSV_COLUMNS.join(",");
    let f = "1.5,True,3,0.1,0.01,100,20,100,20";
    let good = format!("{f},straight_on,4,0,0,straight_on,10,5,0,7");
    let possible = format!("{f},u_turn,4,2,0,straight_on,10,5,0,7");
    let true_type = format!("{f},straight_on,4,0,0,u_turn,10,5,0,7");
    let name = std::path::Path::new("w.csv");
    let read = |lines: &[&str]| {
        let text = format!("{header}\n{}\n", lines.join("\n"));
        warnings_of(|| read_csv_for_from(text.as_bytes(), name, &sc).unwrap().len())
    };
    let (n, log) = read(&[&good, &good]);
    assert_eq!(n, 2);
    assert!(!log.contains("does not configure"), "{log}");
    let (n, log) = read(&[&good, &possible]);
    assert_eq!(n, 2);
    assert!(
        log.contains("w.csv: line 3 has a goal type that scenario 'hand_t' does not configure"),
        "{log}"
    );
    let (_, log) = read(&[&good, &true_type, &good]);
    assert!(log.contains("w.csv: line 3 has a goal type"), "{log}");
    let (n, log) = read(&[&good, &possible, &true_type]);
    assert_eq!(n, 3);
    assert!(
        log.contains("w.csv: 2 rows (the first on line 3) have a goal type that scenario 'hand_t'"),
        "{log}"
    );
    // From a file: without a provenance file the warning says the scenario is not checked;
    // with a stale one (the CSV edited since), that it describes other bytes, and not that
    // there is none.
    let (sc, pm) = scenario();
    let rows = build_dataset(&sc, &pm, &[main_recording()]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("d.csv");
    write_csv(&p, &rows).unwrap();
    let (r, log) = warnings_of(|| read_csv_for(&p, &sc));
    assert_eq!(r.unwrap(), rows);
    assert!(log.contains("has no provenance file"), "{log}");
    assert!(log.contains("d.csv.meta.json"), "{log}");
    grit_sumo::dataset::write_csv_for(&p, &sc, &[7], &rows).unwrap();
    let (r, log) = warnings_of(|| read_csv_for(&p, &sc));
    assert_eq!(r.unwrap(), rows);
    assert!(!log.contains("provenance") && !log.contains("describes"), "{log}");
    let mut edited = std::fs::read(&p).unwrap();
    edited.extend_from_slice(b"\n");
    std::fs::write(&p, &edited).unwrap();
    let (r, log) = warnings_of(|| read_csv_for(&p, &sc));
    assert_eq!(r.unwrap(), rows);
    assert!(log.contains("describes other bytes than"), "{log}");
    assert!(!log.contains("has no provenance file"), "{log}");
}

#[test]
fn no_samples_problem_says_which_recordings_and_counts_vehicles_on_the_map() {
    use grit_sumo::dataset::no_samples_problem;
    let (sc, pm) = scenario();
    // Recording 7: a car that starts on W_in but stops after 20 frames (reaches no goal), a
    // truck/bus starting 100 m off every lane, a bicycle on W_in (not a target class).
    // Recording 12: a van on S_in heading north that reaches no goal either. So no rows, and
    // 2 of the 3 target tracks start on a lane of the map.
    let mut off_map = east(0, 200.0, 0.5, 20, 5.0);
    for s in &mut off_map {
        s.y = 100.0;
    }
    let north: Vec<AgentState> = east(0, 0.0, 0.0, 20, 3.0)
        .into_iter()
        .enumerate()
        .map(|(k, mut s)| {
            (s.x, s.y, s.heading) = (1.6, -40.0 + 0.2 * k as f64, std::f64::consts::FRAC_PI_2);
            s
        })
        .collect();
    let recs = vec![
        recording(
            7,
            vec![
                track(1, AgentClass::Car, east(0, -45.0, 0.5, 20, 12.5)),
                track(2, AgentClass::TruckBus, off_map),
                track(3, AgentClass::Bicycle, east(0, -40.0, 0.5, 20, 4.0)),
            ],
        ),
        recording(12, vec![track(4, AgentClass::Van, north)]),
    ];
    let rows = build_dataset(&sc, &pm, &recs).unwrap();
    assert!(rows.is_empty());
    let msg = no_samples_problem(&rows, &[7, 12], &sc, &recs, &pm).unwrap();
    assert!(
        msg.starts_with(
            "recordings 07,12 of scenario 'hand_t' give no samples: no vehicle reached a goal after \
             more than 10 frames with several goals reachable; 2 of 3 vehicle tracks start on a lane \
             of the map (use other recordings"
        ),
        "{msg}"
    );
    // With rows there is no problem.
    let rows = build_dataset(&sc, &pm, &[main_recording()]).unwrap();
    assert!(no_samples_problem(&rows, &[7], &sc, &[main_recording()], &pm).is_none());
}

#[test]
fn a_goal_index_beyond_the_scenario_names_how_many_goals_it_has() {
    // The message says which goal indices exist: none, only 0, or 0 to n − 1.
    let (sc, pm) = scenario();
    let rows = build_dataset(&sc, &pm, &[main_recording()]).unwrap();
    let mut row = rows[0].clone();
    row.possible_goal = 1;
    row.true_goal = 0;
    let mut one = sc.clone();
    one.name = "one".into();
    one.goals.truncate(1);
    let e = check_rows(&one, std::slice::from_ref(&row), "test")
        .unwrap_err()
        .to_string();
    assert!(
        e.ends_with("column possible_goal: 1 is not a goal of scenario 'one' (its only goal is 0)"),
        "{e}"
    );
    let mut none = sc.clone();
    none.name = "none".into();
    none.goals.clear();
    let e = check_rows(&none, std::slice::from_ref(&row), "test")
        .unwrap_err()
        .to_string();
    assert!(
        e.ends_with("column possible_goal: 1 is not a goal of scenario 'none' (it has no goals)"),
        "{e}"
    );
    // In the three-goal scenario goal 1 exists; goal 3 does not.
    check_rows(&sc, std::slice::from_ref(&row), "test").unwrap();
    row.possible_goal = 3;
    let e = check_rows(&sc, std::slice::from_ref(&row), "test")
        .unwrap_err()
        .to_string();
    assert!(e.ends_with("(its goals are 0 to 2)"), "{e}");
}
