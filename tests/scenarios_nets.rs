//! The committed SUMO networks in `sumo_nets/` against their plain-XML sources and against
//! their scenario files:
//! - each `.net.xml` is what netconvert (the pinned 1.28.0) makes of the sources with the
//!   scenario's options, ignoring the header comment: this test FAILS when a net is stale.
//!   Run `sumo_nets/regen.sh` (or this test with `GRIT_REGEN_NETS=1`) to regenerate them.
//! - every goal lies on (within half a lane width of) a lane of the net, on its arm's exit;
//! - every arm's edges exist; the GRIT goal types that the demand's origin–destination pairs
//!   produce (from the net's lane geometry) are exactly the types the scenario allows per goal.

use grit_sumo::scenario::synthetic::{self, DemandParams};
use grit_sumo::scenario::{GoalType, Scenario};
use std::collections::{BTreeMap, BTreeSet};
use std::f64::consts::PI;
use std::path::PathBuf;

const SCENARIOS: [&str; 4] = [
    "t_junction",
    "crossroad_marked",
    "crossroad_unmarked",
    "roundabout",
];

fn load(name: &str) -> Scenario {
    let dir = grit_sumo::util::repo_dir().join("sumo_nets").join(name);
    let path = dir.join("scenario.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut s: Scenario = toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    s.dir = dir;
    s
}

/// A normal (non-internal) lane of a net: id, edge, width, centreline.
struct Lane {
    id: String,
    edge: String,
    width: f64,
    shape: Vec<(f64, f64)>,
}

fn lanes(scenario: &Scenario) -> Vec<Lane> {
    let path = synthetic::net_path(scenario).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let mut out = Vec::new();
    for e in doc.descendants().filter(|n| n.has_tag_name("edge")) {
        if e.attribute("function").is_some_and(|f| f != "normal") {
            continue;
        }
        let edge = e.attribute("id").unwrap().to_string();
        for l in e.children().filter(|n| n.has_tag_name("lane")) {
            let shape = l
                .attribute("shape")
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            out.push(Lane {
                id: l.attribute("id").unwrap().to_string(),
                edge: edge.clone(),
                width: l.attribute("width").map(|w| w.parse().unwrap()).unwrap_or(3.2),
                shape,
            });
        }
    }
    out
}

/// Distance from p to a polyline, and the heading (rad, CCW from +x) of the closest segment.
fn project(shape: &[(f64, f64)], p: (f64, f64)) -> (f64, f64) {
    let mut best = (f64::INFINITY, 0.0);
    for w in shape.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = dx * dx + dy * dy;
        if len2 == 0.0 {
            continue;
        }
        let t = (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0);
        let (qx, qy) = (a.0 + t * dx, a.1 + t * dy);
        let d = ((p.0 - qx).powi(2) + (p.1 - qy).powi(2)).sqrt();
        if d < best.0 {
            best = (d, dy.atan2(dx));
        }
    }
    best
}

fn wrap(a: f64) -> f64 {
    let mut a = a % (2.0 * PI);
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    a
}

/// GRIT's goal type from a = wrap(start heading − goal-lane heading), positive = right turn.
fn goal_type(a: f64) -> GoalType {
    if a.abs() < PI / 8.0 {
        GoalType::StraightOn
    } else if (PI / 8.0..3.0 * PI / 4.0).contains(&a) {
        GoalType::TurnRight
    } else if a > -3.0 * PI / 4.0 && a <= -PI / 8.0 {
        GoalType::TurnLeft
    } else {
        GoalType::UTurn
    }
}

#[test]
fn committed_nets_are_up_to_date() {
    let Some(netconvert) = synthetic::find_sumo_program("netconvert") else {
        eprintln!("SKIP: no netconvert (set SUMO_HOME or install the eclipse-sumo 1.28.0 wheel into ~/.cache/grit-sumo)");
        return;
    };
    let regen = std::env::var_os("GRIT_REGEN_NETS").is_some_and(|v| v == "1");
    let mut stale = Vec::new();
    for name in SCENARIOS {
        let scenario = load(name);
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("net.xml");
        let args = synthetic::netconvert_args(&scenario, &out).unwrap();
        // With SUMO_HOME set, netconvert validates the plain-XML sources against SUMO's schemas
        // (an invalid node type is otherwise accepted silently).
        let home = netconvert.parent().and_then(|b| b.parent()).unwrap();
        let res = std::process::Command::new(&netconvert)
            .env("SUMO_HOME", home)
            .args(&args)
            .current_dir(&scenario.dir)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&res.stderr);
        assert!(res.status.success(), "{name}: netconvert failed: {stderr}");
        assert!(
            !stderr.contains("Warning") && !stderr.contains("Error"),
            "{name}: netconvert complained: {stderr}"
        );
        let fresh = std::fs::read_to_string(&out).unwrap();
        let committed_path = synthetic::net_path(&scenario).unwrap();
        let committed = std::fs::read_to_string(&committed_path).unwrap_or_default();
        if synthetic::strip_net_header(&fresh) != synthetic::strip_net_header(&committed) {
            if regen {
                grit_sumo::util::write_bytes_atomic(&committed_path, fresh.as_bytes()).unwrap();
                eprintln!("regenerated {}", committed_path.display());
            } else {
                stale.push(committed_path.display().to_string());
            }
        }
    }
    assert!(
        stale.is_empty(),
        "stale nets (run sumo_nets/regen.sh): {}",
        stale.join(", ")
    );
}

#[test]
fn scenario_files_are_consistent() {
    for name in SCENARIOS {
        let s = load(name);
        assert_eq!(s.name, name);
        assert!(!s.description.is_empty());
        synthetic::validate_arms(&s).unwrap();
        let src = synthetic::sumo_source(&s).unwrap();
        // Every goal is on exactly one arm.
        let on_arms: BTreeSet<usize> = src.arms.iter().filter_map(|a| a.goal).collect();
        assert_eq!(
            on_arms,
            (0..s.goals.len()).collect(),
            "{name}: goals without an arm"
        );
        // Splits are disjoint and non-empty.
        let all: Vec<u32> = [&s.split.train, &s.split.valid, &s.split.test]
            .into_iter()
            .flatten()
            .copied()
            .collect();
        let set: BTreeSet<u32> = all.iter().copied().collect();
        assert_eq!(set.len(), all.len(), "{name}: a seed is in two splits");
        assert!(!s.split.train.is_empty() && !s.split.valid.is_empty() && !s.split.test.is_empty());
    }
}

#[test]
fn goals_lie_on_their_exit_lanes() {
    for name in SCENARIOS {
        let s = load(name);
        let src = synthetic::sumo_source(&s).unwrap();
        let lanes = lanes(&s);
        let edges: BTreeSet<&str> = lanes.iter().map(|l| l.edge.as_str()).collect();
        for arm in &src.arms {
            for e in [&arm.entry, &arm.exit].into_iter().flatten() {
                assert!(
                    edges.contains(e.as_str()),
                    "{name}: arm '{}' edge '{e}' not in the net",
                    arm.name
                );
            }
        }
        for (gi, g) in s.goals.iter().enumerate() {
            let (lane, d) = lanes
                .iter()
                .map(|l| (l, project(&l.shape, (g.x, g.y)).0))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            assert!(
                d <= lane.width / 2.0,
                "{name}: goal {} at ({}, {}) is {d:.2} m from the nearest lane {}",
                g.name,
                g.x,
                g.y,
                lane.id
            );
            let arm = src.arms.iter().find(|a| a.goal == Some(gi)).unwrap();
            assert_eq!(
                Some(lane.edge.as_str()),
                arm.exit.as_deref(),
                "{name}: goal {} lies on {} but its arm '{}' exits by {:?}",
                g.name,
                lane.id,
                arm.name,
                arm.exit
            );
            // Near the end of the exit arm: within the last 30 % of the lane, but not at its very end.
            let end = *lane.shape.last().unwrap();
            let to_end = ((end.0 - g.x).powi(2) + (end.1 - g.y).powi(2)).sqrt();
            let total: f64 = lane
                .shape
                .windows(2)
                .map(|w| ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt())
                .sum();
            assert!(
                to_end >= 2.0 && to_end <= 0.3 * total,
                "{name}: goal {} is {to_end:.1} m before the end of {} ({total:.1} m long)",
                g.name,
                lane.id
            );
        }
    }
}

#[test]
fn allowed_goal_types_are_exactly_those_the_demand_produces() {
    for name in SCENARIOS {
        let s = load(name);
        let src = synthetic::sumo_source(&s).unwrap();
        let lanes = lanes(&s);
        let flows = synthetic::od_flows(&s, &DemandParams::default()).unwrap();
        let mut produced: BTreeMap<usize, BTreeSet<GoalType>> = BTreeMap::new();
        for f in &flows {
            let entry = lanes.iter().find(|l| l.edge == f.from).unwrap();
            let (a, b) = (entry.shape[0], entry.shape[1]);
            let h_start = (b.1 - a.1).atan2(b.0 - a.0);
            let arm = src.arms.iter().find(|a| a.name == f.destination).unwrap();
            let gi = arm.goal.unwrap();
            let g = &s.goals[gi];
            let exit = lanes.iter().find(|l| Some(&l.edge) == arm.exit.as_ref()).unwrap();
            let h_goal = project(&exit.shape, (g.x, g.y)).1;
            let t = goal_type(wrap(h_start - h_goal));
            produced.entry(gi).or_default().insert(t);
        }
        for (gi, g) in s.goals.iter().enumerate() {
            let allowed: BTreeSet<GoalType> = g.types.iter().copied().collect();
            assert_eq!(
                produced.get(&gi).cloned().unwrap_or_default(),
                allowed,
                "{name}: goal {}: types produced by the demand vs allowed",
                g.name
            );
        }
    }
}

#[test]
fn net_paths_resolve_inside_the_scenario_directory() {
    for name in SCENARIOS {
        let s = load(name);
        let p: PathBuf = synthetic::net_path(&s).unwrap();
        assert!(p.is_file(), "{}", p.display());
        assert!(p.starts_with(&s.dir));
    }
}
