//! Hand-built lane maps for tests and benchmarks: straight, arc and Bézier lanes with borders
//! offset from the centreline, topology set by hand, conflicts computed from the geometry.
#![allow(dead_code, clippy::needless_range_loop)]

use grit_sumo::map::{
    Conflict, ConflictKind, Lane, LaneIdx, LaneMap, MapMeta, MapSource, Marking, Neighbour, Point, Polyline,
};
use grit_sumo::scenario::{Goal, GoalType};
use std::f64::consts::PI;

/// Points of a straight segment from `a` to `b` (n segments).
pub fn straight(a: (f64, f64), b: (f64, f64), n: usize) -> Vec<Point> {
    (0..=n)
        .map(|i| {
            let t = i as f64 / n as f64;
            Point::new(a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t)
        })
        .collect()
}

/// Points of a circular arc around `c` with radius `r` from angle `a0` to `a1` (radians).
pub fn arc(c: (f64, f64), r: f64, a0: f64, a1: f64, n: usize) -> Vec<Point> {
    (0..=n)
        .map(|i| {
            let a = a0 + (a1 - a0) * i as f64 / n as f64;
            Point::new(c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}

/// A cubic Bézier from pose (p0, h0) to pose (p1, h1).
pub fn bezier(p0: (f64, f64), h0: f64, p1: (f64, f64), h1: f64, n: usize) -> Vec<Point> {
    let d = ((p1.0 - p0.0).powi(2) + (p1.1 - p0.1).powi(2)).sqrt() * 0.4;
    let c0 = (p0.0 + d * h0.cos(), p0.1 + d * h0.sin());
    let c1 = (p1.0 - d * h1.cos(), p1.1 - d * h1.sin());
    (0..=n)
        .map(|i| {
            let t = i as f64 / n as f64;
            let u = 1.0 - t;
            let b = |a: f64, b: f64, c: f64, e: f64| {
                u * u * u * a + 3.0 * u * u * t * b + 3.0 * u * t * t * c + t * t * t * e
            };
            Point::new(b(p0.0, c0.0, c1.0, p1.0), b(p0.1, c0.1, c1.1, p1.1))
        })
        .collect()
}

/// A lane from a centreline and width; borders offset by ±width/2 along vertex normals.
pub fn lane(name: &str, pts: Vec<Point>, width: f64) -> Lane {
    let n = pts.len();
    let mut left = Vec::with_capacity(n);
    let mut right = Vec::with_capacity(n);
    for i in 0..n {
        let a = if i == 0 { pts[0] } else { pts[i - 1] };
        let b = if i + 1 == n { pts[n - 1] } else { pts[i + 1] };
        let d = (b - a).normalize();
        let nrm = grit_sumo::map::Vector::new(-d.y, d.x);
        left.push(pts[i] + nrm * (width / 2.0));
        right.push(pts[i] - nrm * (width / 2.0));
    }
    Lane {
        left_border: left,
        right_border: right,
        speed_limit: Some(13.9),
        ..Lane::new(name, Polyline::new(pts), width)
    }
}

/// Index of the lane called `name`.
pub fn idx(map: &LaneMap, name: &str) -> LaneIdx {
    map.lanes
        .iter()
        .position(|l| l.name == name)
        .unwrap_or_else(|| panic!("no lane {name}")) as LaneIdx
}

fn seg_intersection(a: Point, b: Point, c: Point, d: Point) -> Option<(f64, f64)> {
    let r = b - a;
    let s = d - c;
    let den = r.x * s.y - r.y * s.x;
    if den.abs() < 1e-12 {
        return None;
    }
    let q = c - a;
    let t = (q.x * s.y - q.y * s.x) / den;
    let u = (q.x * r.y - q.y * r.x) / den;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)).then_some((t, u))
}

/// First crossing of two centrelines: (point, arc on a, arc on b).
pub fn centreline_crossing(a: &Polyline, b: &Polyline) -> Option<(Point, f64, f64)> {
    for i in 0..a.points.len() - 1 {
        for j in 0..b.points.len() - 1 {
            if let Some((t, u)) = seg_intersection(a.points[i], a.points[i + 1], b.points[j], b.points[j + 1])
            {
                let p = a.points[i] + (a.points[i + 1] - a.points[i]) * t;
                let sa = a.arc[i] + t * (a.arc[i + 1] - a.arc[i]);
                let sb = b.arc[j] + u * (b.arc[j + 1] - b.arc[j]);
                return Some((p, sa, sb));
            }
        }
    }
    None
}

/// Builds the map and computes conflicts: Crossing where centrelines cross (lanes sharing a
/// predecessor or successor, or following each other, excluded), Merge for lanes sharing a
/// successor (point = the end of both).
pub fn finish(source: MapSource, lanes: Vec<Lane>) -> LaneMap {
    let mut map = LaneMap::new(source, MapMeta::default(), lanes).expect("valid hand map");
    let n = map.lanes.len();
    let mut conflicts: Vec<Vec<Conflict>> = vec![Vec::new(); n];
    for i in 0..n {
        for j in 0..n {
            if i == j {
                continue;
            }
            let (a, b) = (&map.lanes[i], &map.lanes[j]);
            let share_succ = a.successors.iter().any(|s| b.successors.contains(s));
            let share_pred = a.predecessors.iter().any(|s| b.predecessors.contains(s));
            let linked = a.successors.contains(&(j as u32)) || b.successors.contains(&(i as u32));
            if share_succ {
                conflicts[i].push(Conflict {
                    other: j as u32,
                    kind: ConflictKind::Merge,
                    point: *a.centreline.points.last().unwrap(),
                    s_self: a.length(),
                    s_other: b.length(),
                });
                continue;
            }
            if share_pred || linked {
                continue;
            }
            if let Some((p, sa, sb)) = centreline_crossing(&a.centreline, &b.centreline) {
                conflicts[i].push(Conflict {
                    other: j as u32,
                    kind: ConflictKind::Crossing,
                    point: p,
                    s_self: sa,
                    s_other: sb,
                });
            }
        }
    }
    map.conflicts = conflicts;
    map
}

/// Makes lane `to` a successor of lane `from` (by name).
pub fn link(lanes: &mut [Lane], from: &str, to: &str) {
    let t = lanes.iter().position(|l| l.name == to).unwrap() as u32;
    let f = lanes.iter().position(|l| l.name == from).unwrap();
    lanes[f].successors.push(t);
}

/// A goal at (x, y) with the given goal types and the scenario's default radius.
pub fn goal(name: &str, x: f64, y: f64, types: &[GoalType]) -> Goal {
    Goal {
        name: name.into(),
        x,
        y,
        radius: None,
        types: types.to_vec(),
    }
}

/// Lane width used everywhere.
pub const W: f64 = 3.2;

/// A T-junction (main road west–east, side road to the south) with a left-turn lane on the
/// east approach. Lanes: `W_in` (y=−1.6, x −50→−6), `E_out` (y=−1.6, 6→50), `E_in0` (straight
/// lane, y=4.8, 50→6), `E_in1` (left-turn lane, y=1.6, 50→6; dashed line to `E_in0`), `W_out`
/// (y=4.8, −6→−50), `S_in` (x=1.6, y −50→−6), `S_out` (x=−1.6, −6→−50); junction lanes `J_WE`,
/// `J_WS` (arc r 4.4 around (−6,−6)), `J_EW`, `J_ES` (arc r 7.6 around (6,−6), yields),
/// `J_SE` (arc r 4.4 around (6,−6), yields), `J_SW` (Bézier, yields). Goals G0 east (40,−1.6),
/// G1 south (−1.6,−40), G2 west (−40,4.8).
pub fn t_junction() -> (LaneMap, Vec<Goal>) {
    use GoalType::*;
    let mut lanes = vec![
        lane("W_in", straight((-50.0, -1.6), (-6.0, -1.6), 4), W),
        lane("E_out", straight((6.0, -1.6), (50.0, -1.6), 4), W),
        lane("E_in0", straight((50.0, 4.8), (6.0, 4.8), 4), W),
        lane("E_in1", straight((50.0, 1.6), (6.0, 1.6), 4), W),
        lane("W_out", straight((-6.0, 4.8), (-50.0, 4.8), 4), W),
        lane("S_in", straight((1.6, -50.0), (1.6, -6.0), 4), W),
        lane("S_out", straight((-1.6, -6.0), (-1.6, -50.0), 4), W),
        lane("J_WE", straight((-6.0, -1.6), (6.0, -1.6), 2), W),
        lane("J_WS", arc((-6.0, -6.0), 4.4, PI / 2.0, 0.0, 32), W),
        lane("J_EW", straight((6.0, 4.8), (-6.0, 4.8), 2), W),
        lane("J_ES", arc((6.0, -6.0), 7.6, PI / 2.0, PI, 64), W),
        lane("J_SE", arc((6.0, -6.0), 4.4, PI, PI / 2.0, 32), W),
        lane("J_SW", bezier((1.6, -6.0), PI / 2.0, (-6.0, 4.8), PI, 48), W),
    ];
    for (f, t) in [
        ("W_in", "J_WE"),
        ("W_in", "J_WS"),
        ("J_WE", "E_out"),
        ("J_WS", "S_out"),
        ("E_in0", "J_EW"),
        ("J_EW", "W_out"),
        ("E_in1", "J_ES"),
        ("J_ES", "S_out"),
        ("S_in", "J_SE"),
        ("S_in", "J_SW"),
        ("J_SE", "E_out"),
        ("J_SW", "W_out"),
    ] {
        link(&mut lanes, f, t);
    }
    // Westbound: the left of E_in0 (driving west, left is south) is E_in1.
    lanes[2].left = Some(Neighbour {
        lane: 3,
        change_allowed: true,
    });
    lanes[3].right = Some(Neighbour {
        lane: 2,
        change_allowed: true,
    });
    lanes[2].left_marking = Marking::Dashed;
    lanes[3].right_marking = Marking::Dashed;
    for n in 7..13 {
        lanes[n].in_junction = true;
        lanes[n].left_marking = Marking::Virtual;
        lanes[n].right_marking = Marking::Virtual;
    }
    for n in [10, 11, 12] {
        lanes[n].yields = true;
    }
    let map = finish(MapSource::SumoNet, lanes);
    let goals = vec![
        goal("G0", 40.0, -1.6, &[StraightOn, TurnRight]),
        goal("G1", -1.6, -40.0, &[TurnLeft, TurnRight]),
        goal("G2", -40.0, 4.8, &[StraightOn, TurnLeft]),
    ];
    (map, goals)
}

/// Arm names of [`crossroad`], counter-clockwise from east.
pub const ARMS: [&str; 4] = ["E", "N", "W", "S"];

/// A four-way crossroad: arm k points outward at angle k·π/2 (E, N, W, S). Each arm has an
/// incoming lane `<A>_in` (r 50→8, 1.6 m right of the axis) and an outgoing lane `<A>_out`
/// (r 8→50, 1.6 m to the other side); junction lanes `J_<A><B>` (Bézier) for straight, left
/// and right; left turns yield. Goal Gk lies on `<arm k>_out` at r = 35.
pub fn crossroad() -> (LaneMap, Vec<Goal>) {
    let rot = |k: usize, r: f64, off: f64| -> (f64, f64) {
        let a = k as f64 * PI / 2.0;
        // Outward axis (cos a, sin a); left normal of the outward axis (−sin a, cos a).
        (r * a.cos() - off * a.sin(), r * a.sin() + off * a.cos())
    };
    let mut lanes = Vec::new();
    for k in 0..4 {
        // Incoming: heading inward (a + π); its right side is the outward axis's left side.
        lanes.push(lane(
            &format!("{}_in", ARMS[k]),
            straight(rot(k, 50.0, 1.6), rot(k, 8.0, 1.6), 4),
            W,
        ));
        lanes.push(lane(
            &format!("{}_out", ARMS[k]),
            straight(rot(k, 8.0, -1.6), rot(k, 50.0, -1.6), 4),
            W,
        ));
    }
    let mut links = Vec::new();
    let mut yields = Vec::new();
    for k in 0..4 {
        let h_in = k as f64 * PI / 2.0 + PI;
        for (turn, m) in [("s", (k + 2) % 4), ("r", (k + 1) % 4), ("l", (k + 3) % 4)] {
            let name = format!("J_{}{}", ARMS[k], ARMS[m]);
            let h_out = m as f64 * PI / 2.0;
            lanes.push(lane(
                &name,
                bezier(rot(k, 8.0, 1.6), h_in, rot(m, 8.0, -1.6), h_out, 40),
                W,
            ));
            links.push((format!("{}_in", ARMS[k]), name.clone()));
            links.push((name.clone(), format!("{}_out", ARMS[m])));
            if turn == "l" {
                yields.push(name);
            }
        }
    }
    for (f, t) in &links {
        link(&mut lanes, f, t);
    }
    for l in lanes.iter_mut() {
        if l.name.starts_with("J_") {
            l.in_junction = true;
            l.left_marking = Marking::Virtual;
            l.right_marking = Marking::Virtual;
            l.yields = yields.contains(&l.name);
        }
    }
    let map = finish(MapSource::SumoNet, lanes);
    let all = [GoalType::StraightOn, GoalType::TurnLeft, GoalType::TurnRight];
    let goals = (0..4)
        .map(|k| {
            let (x, y) = rot(k, 35.0, -1.6);
            goal(&format!("G{k}"), x, y, &all)
        })
        .collect();
    (map, goals)
}

/// A two-lane road in three sections along +x: A (0→100), B (100→160), C (160→260); lanes
/// `<S>0` (right, y=0) and `<S>1` (left, y=3.2). Lane changes are allowed only on B (dashed);
/// A and C have a solid line. Goal G0 on C1 at x=200, goal G1 on C0 at x=240.
pub fn two_lane_road() -> (LaneMap, Vec<Goal>) {
    let mut lanes = Vec::new();
    for (s, x0, x1) in [("A", 0.0, 100.0), ("B", 100.0, 160.0), ("C", 160.0, 260.0)] {
        lanes.push(lane(&format!("{s}0"), straight((x0, 0.0), (x1, 0.0), 4), W));
        lanes.push(lane(&format!("{s}1"), straight((x0, 3.2), (x1, 3.2), 4), W));
    }
    for (f, t) in [("A0", "B0"), ("A1", "B1"), ("B0", "C0"), ("B1", "C1")] {
        link(&mut lanes, f, t);
    }
    for sec in 0..3 {
        let (r, l) = (2 * sec, 2 * sec + 1);
        let allowed = sec == 1;
        let m = if allowed { Marking::Dashed } else { Marking::Solid };
        lanes[r].left = Some(Neighbour {
            lane: l as u32,
            change_allowed: allowed,
        });
        lanes[l].right = Some(Neighbour {
            lane: r as u32,
            change_allowed: allowed,
        });
        lanes[r].left_marking = m;
        lanes[l].right_marking = m;
    }
    let map = finish(MapSource::SumoNet, lanes);
    let goals = vec![
        goal("G0", 200.0, 3.2, &[GoalType::StraightOn]),
        goal("G1", 240.0, 0.0, &[GoalType::StraightOn]),
    ];
    (map, goals)
}

/// A scenario around hand-built goals, with no files behind it (a real-site source with no
/// recordings or map files; the map is built by hand).
pub fn hand_scenario(name: &str, goals: Vec<Goal>) -> grit_sumo::scenario::Scenario {
    use grit_sumo::scenario::real::{Origin, RealSource};
    use grit_sumo::scenario::{Scenario, Source, Split};
    Scenario {
        name: name.into(),
        description: String::new(),
        goal_radius: 1.5,
        goals,
        split: Split::default(),
        source: Source::Real(RealSource {
            dataset: "ind".into(),
            location_id: 0,
            recordings: vec![],
            map_files: vec![],
            origin: Origin { lat: 0.0, lon: 0.0 },
        }),
        training: None,
        dir: ".".into(),
    }
}

/// A 1.8 m × 4.5 m track of `class` over `states` (consecutive frames).
pub fn hand_track(
    id: u32,
    class: grit_sumo::data::AgentClass,
    states: Vec<grit_sumo::data::AgentState>,
) -> grit_sumo::data::Track {
    grit_sumo::data::Track {
        id,
        class,
        width: 1.8,
        length: 4.5,
        initial_frame: states[0].frame,
        states,
    }
}

/// A 20 s recording at 25 Hz with id `id` holding `tracks`.
pub fn hand_recording(id: u32, tracks: Vec<grit_sumo::data::Track>) -> grit_sumo::data::Recording {
    grit_sumo::data::Recording {
        meta: grit_sumo::data::RecordingMeta {
            id,
            location_id: 0,
            frame_rate: 25.0,
            speed_limit: 13.9,
            weekday: "monday".into(),
            start_time: 8.0,
            duration: 20.0,
            lat_location: 0.0,
            lon_location: 0.0,
            x_utm_origin: 0.0,
            y_utm_origin: 0.0,
            ortho_px_to_meter: 0.1,
        },
        tracks,
    }
}

/// A vehicle state at `frame`: position, heading, speed `v` along the heading, no
/// acceleration.
pub fn moving_state(frame: u32, x: f64, y: f64, heading: f64, v: f64) -> grit_sumo::data::AgentState {
    grit_sumo::data::AgentState {
        frame,
        x,
        y,
        heading,
        vx: v * heading.cos(),
        vy: v * heading.sin(),
        ax: 0.0,
        ay: 0.0,
        v_lon: v,
        v_lat: 0.0,
        a_lon: 0.0,
        a_lat: 0.0,
    }
}
