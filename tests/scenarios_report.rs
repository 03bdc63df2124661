//! Reading a SUMO run's outputs back ([`RunReport`]) on hand-written fixtures in
//! `tests/data/scenarios/`: counts, arrival edge → goal, waiting per origin and OD pair, lane
//! changes, gridlock; malformed files give errors naming the file (and line).

use grit_sumo::scenario::synthetic::{self, RunReport};
use grit_sumo::scenario::{Scenario, ScenarioError};
use std::path::PathBuf;

fn data(f: &str) -> PathBuf {
    grit_sumo::util::repo_dir().join("tests/data/scenarios").join(f)
}

fn t_junction() -> Scenario {
    let dir = grit_sumo::util::repo_dir().join("sumo_nets/t_junction");
    let mut s: Scenario =
        toml::from_str(&std::fs::read_to_string(dir.join("scenario.toml")).unwrap()).unwrap();
    s.dir = dir;
    s
}

#[test]
fn report_from_fixtures() {
    let s = t_junction();
    let r = RunReport::read(
        &s,
        &data("stats_ok.xml"),
        &data("tripinfo_ok.xml"),
        Some(&data("lanechange_ok.xml")),
    )
    .unwrap();
    assert_eq!((r.loaded, r.inserted, r.running, r.backlog), (9, 6, 2, 3));
    assert_eq!((r.teleports, r.collisions, r.emergency_stops), (1, 2, 1));
    assert_eq!(r.emergency_braking, 4);
    assert_eq!(r.real_time_factor, Some(1500.0));
    assert_eq!(r.arrived, 4);
    assert_eq!(r.arrived_elsewhere, 0);
    // G0 = C2E, G1 = C2W, G2 = C2S.
    assert_eq!(r.arrived_per_goal.get(&0), Some(&1));
    assert_eq!(r.arrived_per_goal.get(&1), Some(&1));
    assert_eq!(r.arrived_per_goal.get(&2), Some(&2));
    // The unfinished vehicle that waited 130 s counts for max waiting only.
    assert_eq!(r.max_waiting, 130.0);
    let south = r.waiting_by_origin["south"];
    assert_eq!((south.vehicles, south.waited), (1, 1));
    assert_eq!(south.mean(), 6.0);
    let es = r.waiting_by_od["east>south"];
    assert_eq!((es.vehicles, es.waited, es.total_waiting), (1, 1, 4.0));
    assert_eq!(r.waiting_by_od["west>east"].waited_share(), 0.0);
    assert_eq!(r.lane_changes, 1);
    assert_eq!(r.lane_changes_to.get("M2C_1"), Some(&1));
    assert!(r.gridlocked(120.0), "130 s standstill");
    // Backlog 3 is within max(5, 5 % of 6 inserted): no gridlock below 130 s of standstill.
    assert!(!r.gridlocked(140.0));
}

#[test]
fn malformed_outputs_name_the_file() {
    let s = t_junction();
    let e = RunReport::read(&s, &data("stats_ok.xml"), &data("tripinfo_bad_number.xml"), None).unwrap_err();
    match e {
        ScenarioError::Parse { path, message } => {
            assert!(path.ends_with("tripinfo_bad_number.xml"));
            assert!(
                message.contains("line 4") && message.contains("waitingTime"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
    let e = RunReport::read(&s, &data("stats_truncated.xml"), &data("tripinfo_ok.xml"), None).unwrap_err();
    assert!(matches!(e, ScenarioError::Parse { ref path, .. } if path.ends_with("stats_truncated.xml")));
    let e = RunReport::read(
        &s,
        &data("stats_no_teleports.xml"),
        &data("tripinfo_ok.xml"),
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("<teleports>"), "{e}");
    let e = RunReport::read(&s, &data("absent.xml"), &data("tripinfo_ok.xml"), None).unwrap_err();
    assert!(matches!(e, ScenarioError::Io { ref path, .. } if path.ends_with("absent.xml")));
}

#[test]
fn counts_and_times_sumo_does_not_write_are_errors_naming_the_line() {
    // Counts were read as numbers and cast: `-5` vehicles counted as 0, `2.5` as 2, `1e30` as
    // u64::MAX; a negative waiting time and an arrival that is no number were taken as given
    // (the vehicle counted as not arrived).
    let s = t_junction();
    let dir = tempfile::tempdir().unwrap();
    let edited = |fixture: &str, from: &str, to: &str| {
        let text = std::fs::read_to_string(data(fixture)).unwrap();
        assert!(text.contains(from), "{fixture}: {from}");
        let p = dir.path().join(fixture);
        std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
        p
    };
    // A parse error of the edited file `p` whose message contains `want`.
    let assert_parse_err = |e: ScenarioError, p: &std::path::Path, to: &str, want: &str| match e {
        ScenarioError::Parse { path, message } => {
            assert_eq!(path, p);
            assert!(message.contains(want), "{to}: {message}");
        }
        other => panic!("{to}: {other:?}"),
    };
    let stats = [
        (
            "loaded=\"9\"",
            "loaded=\"-5\"",
            "line 5: <vehicles> attribute 'loaded' is not a count (a whole number ≥ 0): '-5'",
        ),
        (
            "waiting=\"3\"",
            "waiting=\"2.5\"",
            "line 5: <vehicles> attribute 'waiting' is not a count (a whole number ≥ 0): '2.5'",
        ),
        (
            "collisions=\"2\"",
            "collisions=\"1e30\"",
            "line 7: <safety> attribute 'collisions' is not a count (a whole number ≥ 0): '1e30'",
        ),
        (
            "total=\"1\"",
            "total=\"18446744073709551616\"",
            "line 6: <teleports> attribute 'total' is not a count",
        ),
    ];
    for (from, to, want) in stats {
        let p = edited("stats_ok.xml", from, to);
        let e = RunReport::read(&s, &p, &data("tripinfo_ok.xml"), None).unwrap_err();
        assert_parse_err(e, &p, to, want);
    }
    let trips = [
        (
            "waitingTime=\"4.00\"",
            "waitingTime=\"-4.00\"",
            "line 7: <tripinfo> attribute 'waitingTime' is negative: -4",
        ),
        (
            "arrival=\"20.00\"",
            "arrival=\"soon\"",
            "line 7: <tripinfo> attribute 'arrival' is not a number: 'soon'",
        ),
    ];
    for (from, to, want) in trips {
        let p = edited("tripinfo_ok.xml", from, to);
        let e = RunReport::read(&s, &data("stats_ok.xml"), &p, None).unwrap_err();
        assert_parse_err(e, &p, to, want);
    }
    // The largest count SUMO could write is read as it is.
    let p = edited("stats_ok.xml", "loaded=\"9\"", "loaded=\"18446744073709551615\"");
    let r = RunReport::read(&s, &p, &data("tripinfo_ok.xml"), None).unwrap();
    assert_eq!(r.loaded, u64::MAX);
}

#[test]
fn arms_pointing_at_missing_goals_are_rejected() {
    let mut s: Scenario =
        toml::from_str(&std::fs::read_to_string(data("bad_goal_index.toml")).unwrap()).unwrap();
    s.dir = data("");
    let e = synthetic::validate_arms(&s).unwrap_err().to_string();
    assert!(e.contains("goal 3") && e.contains("1 goals"), "{e}");
    assert!(synthetic::od_flows(&s, &Default::default()).is_err());
}
