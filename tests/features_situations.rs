//! The nine features on hand-built situations with known answers.

#[path = "support/handmaps.rs"]
mod handmaps;

use grit_sumo::data::{AgentClass, AgentState, Recording, RecordingMeta, Track};
use grit_sumo::features::{FeatureExtractor, FrameAgent, FrameView, DEFAULT_DIST, DEFAULT_SPEED};
use grit_sumo::map::query::wrap_angle;
use grit_sumo::map::PreparedMap;
use grit_sumo::scenario::GoalType;
use handmaps::*;
use std::f64::consts::PI;

const PATH: usize = 0;
const CORRECT: usize = 1;
const SPEED: usize = 2;
const ACC: usize = 3;
const ANGLE: usize = 4;
const FD: usize = 5;
const FS: usize = 6;
const OD: usize = 7;
const OS: usize = 8;

fn st(x: f64, y: f64, heading: f64, v: f64) -> AgentState {
    moving_state(0, x, y, heading, v)
}

fn agent(id: u32, class: AgentClass, s: AgentState) -> FrameAgent {
    FrameAgent { id, class, state: s }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn tj() -> PreparedMap {
    let (map, goals) = t_junction();
    PreparedMap::new(map, &goals).unwrap()
}

/// x of the crossing of J_ES (arc r 7.6 around (6, −6)) with y = −1.6.
fn crossing_x() -> f64 {
    6.0 - (7.6f64 * 7.6 - 4.4 * 4.4).sqrt()
}

#[test]
fn car_in_the_turn_lane() {
    let pm = tj();
    let fx = FeatureExtractor::new(&pm);
    let mut ego = st(30.0, 1.6, wrap_angle(PI + 0.05), 8.0);
    ego.a_lon = -0.5;
    let frame = FrameView::new(&pm, [agent(1, AgentClass::Car, ego)]);
    let all = fx.features_all(1, &ego, &ego, &frame);
    let goals: Vec<usize> = all.iter().map(|g| g.goal.goal).collect();
    assert_eq!(goals, vec![1, 2], "east goal needs a U-turn: unreachable");
    let south = &all[0];
    let west = &all[1];
    assert_eq!(
        south.features[CORRECT], 1.0,
        "turn lane is correct for the left turn"
    );
    assert_eq!(west.features[CORRECT], 0.0, "straight on needs a lane change");
    assert_eq!(south.goal.goal_type, GoalType::TurnLeft);
    assert_eq!(west.goal.goal_type, GoalType::StraightOn);
    let arc_es = pm.map.lanes[idx(&pm.map, "J_ES") as usize].length();
    assert!(close(south.features[PATH], 24.0 + arc_es + 34.0, 1e-9));
    // Q2 fixed: E_in1 full (44) − 20 + E_in0 skipped + J_EW 12 + 34.
    assert!(close(west.features[PATH], 24.0 + 12.0 + 34.0, 1e-9));
    for g in &all {
        assert_eq!(g.features[SPEED], 8.0);
        assert_eq!(g.features[ACC], -0.5);
        assert!(close(g.features[ANGLE], 0.05, 1e-9), "{}", g.features[ANGLE]);
        assert_eq!(g.features[FD], DEFAULT_DIST);
        assert_eq!(g.features[FS], DEFAULT_SPEED);
        assert_eq!(g.features[OD], DEFAULT_DIST);
        assert_eq!(g.features[OS], DEFAULT_SPEED);
    }
    // The single-goal API agrees.
    let (f, t) = fx.features(1, &ego, &ego, &frame, 1).unwrap();
    assert_eq!(f, south.features);
    assert_eq!(t, GoalType::TurnLeft);
    assert!(fx.features(1, &ego, &ego, &frame, 0).is_none());
}

#[test]
fn speed_and_acceleration_are_signed() {
    let pm = tj();
    let fx = FeatureExtractor::new(&pm);
    let mut ego = st(-30.0, -1.6, 0.0, -1.5);
    ego.a_lon = -2.0;
    let frame = FrameView::new(&pm, []);
    let all = fx.features_all(1, &ego, &ego, &frame);
    assert_eq!(all.len(), 2);
    for g in all {
        assert_eq!(g.features[SPEED], -1.5);
        assert_eq!(g.features[ACC], -2.0);
    }
}

#[test]
fn car_behind_another() {
    let pm = tj();
    let fx = FeatureExtractor::new(&pm);
    let ego = st(-30.0, -1.6, 0.0, 10.0);
    let frame = FrameView::new(
        &pm,
        [
            agent(1, AgentClass::Car, ego),
            agent(2, AgentClass::Car, st(-10.0, -1.6, 0.0, 5.0)),
            agent(3, AgentClass::Car, st(0.0, -1.6, 0.0, 7.0)),
            agent(4, AgentClass::Car, st(-40.0, -1.6, 0.0, 9.0)),
            // A pedestrian right ahead does not count.
            agent(5, AgentClass::Pedestrian, st(-25.0, -1.6, 0.0, 1.0)),
            // Oncoming traffic on the other side of the road is not in the path.
            agent(6, AgentClass::Car, st(-20.0, 4.8, PI, 9.0)),
        ],
    );
    let all = fx.features_all(1, &ego, &ego, &frame);
    assert_eq!(all.len(), 2);
    for g in &all {
        assert!(close(g.features[FD], 20.0, 1e-9), "{:?}", g.features);
        assert_eq!(g.features[FS], 5.0);
    }
    // Without car 2 the next one is on the junction lane of the straight route only.
    let frame = FrameView::new(
        &pm,
        [
            agent(1, AgentClass::Car, ego),
            agent(3, AgentClass::Car, st(0.0, -1.6, 0.0, 7.0)),
        ],
    );
    let all = fx.features_all(1, &ego, &ego, &frame);
    let east = all.iter().find(|g| g.goal.goal == 0).unwrap();
    assert!(close(east.features[FD], 24.0 + 6.0, 1e-9));
    assert_eq!(east.features[FS], 7.0);
    let south = all.iter().find(|g| g.goal.goal == 1).unwrap();
    assert_eq!(
        south.features[FD], DEFAULT_DIST,
        "J_WE is not on the right-turn route"
    );
    assert_eq!(south.features[FS], DEFAULT_SPEED);
}

#[test]
fn bicycles_count_as_vehicles_in_front() {
    let pm = tj();
    let fx = FeatureExtractor::new(&pm);
    let ego = st(-30.0, -1.6, 0.0, 10.0);
    let frame = FrameView::new(
        &pm,
        [
            agent(1, AgentClass::Car, ego),
            agent(7, AgentClass::Bicycle, st(-25.0, -1.0, 0.0, 4.0)),
        ],
    );
    let g = &fx.features_all(1, &ego, &ego, &frame)[0];
    assert!(close(g.features[FD], 5.0, 1e-9));
    assert_eq!(g.features[FS], 4.0);
}

#[test]
fn oncoming_car_before_and_after_the_crossing_point() {
    let pm = tj();
    let fx = FeatureExtractor::new(&pm);
    let ego = st(20.0, 1.6, PI, 3.0);
    let xc = crossing_x();
    // Before: on W_in at x = −20 (arc 30), crossing point 44 + (xc + 6) along W_in.
    let before = agent(2, AgentClass::Car, st(-20.0, -1.6, 0.0, 10.0));
    let frame = FrameView::new(&pm, [agent(1, AgentClass::Car, ego), before]);
    let south = fx.features(1, &ego, &ego, &frame, 1).unwrap().0;
    assert!(close(south[OD], 44.0 + xc + 6.0 - 30.0, 0.01), "{}", south[OD]);
    assert!(south[OD] > 0.0);
    assert_eq!(south[OS], 10.0);
    // Straight on (west) crosses nothing: defaults.
    let west = fx.features(1, &ego, &ego, &frame, 2).unwrap().0;
    assert_eq!((west[OD], west[OS]), (DEFAULT_DIST, DEFAULT_SPEED));
    // After: on J_WE at x = 3 (arc 9), past the crossing point: negative.
    let after = agent(3, AgentClass::Car, st(3.0, -1.6, 0.0, 6.0));
    let frame = FrameView::new(&pm, [agent(1, AgentClass::Car, ego), after]);
    let south = fx.features(1, &ego, &ego, &frame, 1).unwrap().0;
    assert!(close(south[OD], xc + 6.0 - 9.0, 0.01), "{}", south[OD]);
    assert!(south[OD] < 0.0);
    assert_eq!(south[OS], 6.0);
    // Both: the minimum (the one past the point).
    let frame = FrameView::new(&pm, [agent(1, AgentClass::Car, ego), before, after]);
    let south = fx.features(1, &ego, &ego, &frame, 1).unwrap().0;
    assert!(close(south[OD], xc + 6.0 - 9.0, 0.01));
    assert_eq!(south[OS], 6.0);
}

#[test]
fn oncoming_ignores_opposite_facing_and_far_vehicles() {
    let pm = tj();
    let fx = FeatureExtractor::new(&pm);
    let ego = st(20.0, 1.6, PI, 3.0);
    // Q1 fixed: a vehicle on W_in facing west (angle π) is not oncoming.
    let backwards = agent(2, AgentClass::Car, st(-20.0, -1.6, PI - 0.2, 2.0));
    // Slightly negative angle (−0.3) still counts.
    let tilted = agent(3, AgentClass::Car, st(-30.0, -1.6, -0.3, 4.0));
    let frame = FrameView::new(&pm, [agent(1, AgentClass::Car, ego), backwards]);
    let f = fx.features(1, &ego, &ego, &frame, 1).unwrap().0;
    assert_eq!((f[OD], f[OS]), (DEFAULT_DIST, DEFAULT_SPEED));
    let frame = FrameView::new(&pm, [agent(1, AgentClass::Car, ego), backwards, tilted]);
    let f = fx.features(1, &ego, &ego, &frame, 1).unwrap().0;
    assert!(close(f[OD], 44.0 + crossing_x() + 6.0 - 20.0, 0.01));
    assert_eq!(f[OS], 4.0);
}

#[test]
fn no_vehicle_at_all_gives_defaults() {
    let pm = tj();
    let fx = FeatureExtractor::new(&pm);
    let frame = FrameView::new(&pm, []);
    for ego in [
        st(-30.0, -1.6, 0.0, 5.0),
        st(20.0, 1.6, PI, 3.0),
        st(1.6, -30.0, PI / 2.0, 4.0),
    ] {
        let all = fx.features_all(9, &ego, &ego, &frame);
        assert_eq!(all.len(), 2);
        for g in all {
            assert_eq!(&g.features[FD..], &[100.0, 20.0, 100.0, 20.0]);
        }
    }
}

#[test]
fn front_distance_after_a_lane_change_is_not_inflated() {
    // Q4 fixed: on route A0 → B0 → B1 → C1, B0 and B1 share their offset.
    let (map, goals) = two_lane_road();
    let pm = PreparedMap::new(map, &goals).unwrap();
    let fx = FeatureExtractor::new(&pm);
    let ego = st(20.0, 0.0, 0.0, 10.0);
    let other = st(110.0, 3.2, 0.0, 8.0);
    let frame = FrameView::new(
        &pm,
        [agent(1, AgentClass::Car, ego), agent(2, AgentClass::Car, other)],
    );
    let (f, _) = fx.features(1, &ego, &ego, &frame, 0).unwrap();
    assert!(close(f[FD], 90.0, 1e-9), "{}", f[FD]);
    assert_eq!(f[FS], 8.0);
    assert_eq!(f[CORRECT], 0.0);
    // Goal G1 stays on the right lane: B1 is not on its route.
    let (f, _) = fx.features(1, &ego, &ego, &frame, 1).unwrap();
    assert_eq!(f[FD], DEFAULT_DIST);
    assert_eq!(f[CORRECT], 1.0);
}

#[test]
fn front_distance_is_measured_on_the_nearest_route_lane_even_one_the_scan_left_out() {
    // On route A0 → B0 → B1 → C1, B0 is wide (3.5 m) and B1 narrow (2.5 m) and slightly
    // slanted. The other car is inside B0, 1.7 m left of its centre and about 1.5 m from B1's
    // centreline: nearer to B1, but farther than B1's half width from B1's box, so the frame's
    // lane scan never projects it onto B1. Its distance along the route is still measured on
    // B1, the route lane nearest to it, as the definition says.
    let (mut map, goals) = two_lane_road();
    let (b0, b1) = (idx(&map, "B0") as usize, idx(&map, "B1") as usize);
    map.lanes[b0].width = 3.5;
    map.lanes[b1].width = 2.5;
    map.lanes[b1].centreline = grit_sumo::map::Polyline::new(straight((100.0, 3.0), (160.0, 3.4), 4));
    let pm = PreparedMap::new(map, &goals).unwrap();
    let fx = FeatureExtractor::new(&pm);
    let ego = st(20.0, 0.0, 0.0, 10.0);
    let other = st(130.0, 1.7, 0.0, 8.0);
    let frame = FrameView::new(
        &pm,
        [agent(1, AgentClass::Car, ego), agent(2, AgentClass::Car, other)],
    );
    let g = grit_sumo::goals::reachable_goals(&pm, &ego, &ego)
        .into_iter()
        .find(|g| g.goal == 0)
        .unwrap();
    let gr = pm.route(g.start_lane, 0).unwrap();
    assert!(gr.route.lanes.contains(&(b1 as u32)));
    let at = |s: &AgentState| grit_sumo::map::Point::new(s.x, s.y);
    let want = pm.dist_along_route(gr, &at(&other)) - pm.dist_along_route(gr, &at(&ego));
    // Measured on B0 instead, the distance would differ.
    let k0 = gr.route.lanes.iter().position(|&l| l == b0 as u32).unwrap();
    let (s0, _, _) = grit_sumo::map::query::project_polyline(&pm.map.lanes[b0].centreline, &at(&other));
    let on_b0 = gr.lane_offsets[k0] + s0 - pm.dist_along_route(gr, &at(&ego));
    assert!((want - on_b0).abs() > 1e-4, "{want} vs {on_b0}");
    let (f, _) = fx.features(1, &ego, &ego, &frame, 0).unwrap();
    assert_eq!(f[FD].to_bits(), want.to_bits(), "{} vs {want}", f[FD]);
    assert_eq!(f[FS], 8.0);
}

fn track(id: u32, class: AgentClass, states: Vec<AgentState>) -> Track {
    Track {
        id,
        class,
        width: 2.0,
        length: 4.5,
        initial_frame: states[0].frame,
        states,
    }
}

#[test]
fn frame_view_from_recording_drops_parked_and_pedestrians() {
    let pm = tj();
    let mk = |x0: f64, dx: f64, n: u32| -> Vec<AgentState> {
        (0..n)
            .map(|k| {
                let mut s = st(x0 + dx * k as f64, -1.6, 0.0, 5.0);
                s.frame = k;
                s
            })
            .collect()
    };
    let rec = Recording {
        meta: RecordingMeta {
            id: 1,
            location_id: 0,
            frame_rate: 25.0,
            speed_limit: 13.9,
            weekday: "monday".into(),
            start_time: 8.0,
            duration: 1.0,
            lat_location: 0.0,
            lon_location: 0.0,
            x_utm_origin: 0.0,
            y_utm_origin: 0.0,
            ortho_px_to_meter: 0.1,
        },
        tracks: vec![
            track(1, AgentClass::Car, mk(-40.0, 0.2, 20)),
            track(2, AgentClass::Car, mk(-20.0, 0.01, 20)), // parked: moves 0.19 m
            track(3, AgentClass::Pedestrian, mk(-25.0, 0.2, 20)),
            track(4, AgentClass::TruckBus, mk(-15.0, 0.2, 20)),
        ],
    };
    let frame = FrameView::from_recording(&pm, &rec, 5);
    let ids: Vec<u32> = frame.agents().iter().map(|a| a.id).collect();
    assert_eq!(ids, vec![1, 4]);
    let fx = FeatureExtractor::new(&pm);
    let ego = rec.tracks[0].states[5];
    let g = &fx.features_all(1, &ego, &rec.tracks[0].states[0], &frame)[0];
    assert!(close(g.features[FD], 25.0, 1e-9), "{}", g.features[FD]);
    let w_in = idx(&pm.map, "W_in");
    assert_eq!(frame.agents_in_lane(w_in).collect::<Vec<_>>(), vec![1, 4]);
}

#[test]
fn goal_type_uses_the_first_observed_heading() {
    let pm = tj();
    let fx = FeatureExtractor::new(&pm);
    let frame = FrameView::new(&pm, []);
    // Now heading straight west on E_in0; first seen rotated 0.5 rad to the left of the lane.
    let now = st(20.0, 4.8, PI, 5.0);
    let first = st(40.0, 4.8, PI - 0.5, 5.0);
    let west = |first: &AgentState| {
        fx.features_all(1, &now, first, &frame)
            .into_iter()
            .find(|g| g.goal.goal == 2)
            .unwrap()
    };
    // a = (π − 0.5) − π = −0.5 ≤ −π/8: turn left (configured for G2).
    let g = west(&first);
    assert_eq!(g.goal.goal_type, GoalType::TurnLeft);
    assert!(g.goal.type_configured);
    assert_eq!(west(&now).goal.goal_type, GoalType::StraightOn);
    // The angle in lane is measured now, not at the first state.
    assert!(g.features[ANGLE].abs() < 1e-9);
    // First heading 0.5 to the right: turn right, which G2 does not configure.
    let first_r = st(40.0, 4.8, wrap_angle(PI + 0.5), 5.0);
    let g = west(&first_r);
    assert_eq!(g.goal.goal_type, GoalType::TurnRight);
    assert!(!g.goal.type_configured);
}

#[test]
fn right_turn_merging_onto_the_priority_road_watches_traffic_from_the_left() {
    let pm = tj();
    let fx = FeatureExtractor::new(&pm);
    // From the side road (S_in) turning right (east): J_SE yields and merges with J_WE.
    let ego = st(1.6, -20.0, PI / 2.0, 4.0);
    let from_left = agent(2, AgentClass::Car, st(-20.0, -1.6, 0.0, 11.0));
    let frame = FrameView::new(&pm, [agent(1, AgentClass::Car, ego), from_left]);
    let (f, t) = fx.features(1, &ego, &ego, &frame, 0).unwrap();
    assert_eq!(t, GoalType::TurnRight);
    // Merge point = end of J_WE (arc 12); W_in offset 12 + 44; the car is at arc 30 on W_in.
    assert!(close(f[OD], 12.0 + 44.0 - 30.0, 1e-9), "{}", f[OD]);
    assert_eq!(f[OS], 11.0);
}

#[test]
fn a_yield_lane_left_by_a_lane_change_does_not_trigger_oncoming() {
    // E_in1 (the left-turn lane) yields at its end; a route that changes from it to E_in0 and
    // goes straight has nothing to cross.
    let (mut map, goals) = t_junction();
    let e1 = idx(&map, "E_in1");
    map.lanes[e1 as usize].yields = true;
    let pm = PreparedMap::new(map, &goals).unwrap();
    let west = pm.route(e1, 2).unwrap();
    assert!(!west.in_correct_lane);
    assert!(west.oncoming.is_empty(), "{:?}", west.oncoming);
    // The left turn from it still watches the oncoming straight lane.
    let south = pm.route(e1, 1).unwrap();
    assert!(!south.oncoming.is_empty());
}

#[test]
fn crossing_a_painted_line_triggers_oncoming_without_a_yield() {
    let (mut map, goals) = t_junction();
    let es = idx(&map, "J_ES") as usize;
    let we = idx(&map, "J_WE");
    map.lanes[es].yields = false;
    let e1 = idx(&map, "E_in1");
    // J_WE has virtual borders: crossing it is not crossing a line; nothing yields.
    let pm = PreparedMap::new(map.clone(), &goals).unwrap();
    assert!(pm.route(e1, 1).unwrap().oncoming.is_empty());
    // Paint J_WE's borders: the left turn now crosses a line and watches J_WE and W_in.
    map.lanes[we as usize].left_marking = grit_sumo::map::Marking::Solid;
    let pm = PreparedMap::new(map, &goals).unwrap();
    let gr = pm.route(e1, 1).unwrap();
    assert!(gr.crossings.iter().any(|c| c.lane == we));
    assert!(gr.oncoming.iter().any(|c| c.lane == idx(&pm.map, "W_in")));
}

#[path = "support/rng.rs"]
mod rng;

/// Random traffic on the lanes of an embedded scenario map: `n` cars on random drivable
/// lanes, some exact copies of another car's pose (equal distances) with another speed.
fn random_frame(pm: &PreparedMap, n: usize, next: &mut impl FnMut() -> f64) -> Vec<FrameAgent> {
    random_frame_spread(pm, n, next, 1.0)
}

/// [`random_frame`] with lateral offsets up to `spread` half widths from the centreline.
fn random_frame_spread(
    pm: &PreparedMap,
    n: usize,
    next: &mut impl FnMut() -> f64,
    spread: f64,
) -> Vec<FrameAgent> {
    use grit_sumo::map::query::{heading_at, point_at};
    let lanes: Vec<usize> = (0..pm.map.lanes.len())
        .filter(|&l| pm.map.lanes[l].drivable)
        .collect();
    let mut out: Vec<FrameAgent> = Vec::new();
    for i in 0..n {
        if i > 0 && next() < 0.15 {
            let k = (next() * out.len() as f64) as usize;
            let mut s = out[k].state;
            s.v_lon += 1.0 + next();
            out.push(agent(100 + i as u32, AgentClass::Car, s));
            continue;
        }
        let l = &pm.map.lanes[lanes[(next() * lanes.len() as f64) as usize]];
        let len = *l.centreline.arc.last().unwrap();
        let s = next() * len;
        let p = point_at(&l.centreline, s);
        let h = heading_at(&l.centreline, s);
        let off = (next() - 0.5) * l.width * spread;
        // Mostly along the lane, sometimes across or against it.
        let dh = if next() < 0.8 {
            (next() - 0.5) * 0.6
        } else {
            (next() - 0.5) * 2.0 * PI
        };
        let s = st(
            p.x - off * h.sin(),
            p.y + off * h.cos(),
            wrap_angle(h + dh),
            10.0 * next(),
        );
        out.push(agent(100 + i as u32, AgentClass::Car, s));
    }
    out
}

#[test]
fn vehicle_in_front_and_oncoming_equal_their_definitions_in_random_traffic() {
    // The vehicle-in-front search over the frame's occupied lanes equals the scan over the
    // route lanes with direct projections (a copy of the route is not the map's, so it takes
    // that path), bit for bit, ties included; the oncoming vehicle equals its definition
    // computed from scratch (containment, lane heading, |angle| ≤ π/4, nearest crossing).
    use grit_sumo::map::query::{heading_at, project_polyline};
    let bits = |(d, v): (f64, f64)| (d.to_bits(), v.to_bits());
    let mut next = rng::uniform(0x51_7cc1_b727_220au64);
    let mut compared = [0usize; 2];
    let mut oncoming_found = 0usize;
    for name in ["roundabout", "crossroad_marked"] {
        let sc = grit_sumo::scenario::Scenario::by_name(name).unwrap();
        let pm = grit_sumo::cosim::prepared_map(&sc).unwrap();
        let fx = FeatureExtractor::new(&pm);
        for round in 0..60 {
            // Up to 70 cars: some routes hold more than 32 of them.
            let n = 2 + (round % 10) * 7;
            let agents = random_frame(&pm, n, &mut next);
            let frame = FrameView::new(&pm, agents.iter().copied());
            // A view that found every agent's start candidates while it was built gives the
            // same reachable goals (start lanes, projections, goal types) as the direct search,
            // and the same vehicle-in-front results as the view without them.
            let mut with_cands = FrameView::default();
            with_cands.rebuild_with(&pm, agents.iter().copied(), |a| a.id % 3 != 0);
            for ego in &agents {
                let es = ego.state;
                let p = grit_sumo::map::Point::new(es.x, es.y);
                let first = agents[0].state;
                assert_eq!(
                    fx.reachable_in_frame(ego.id, &es, &first, &with_cands),
                    grit_sumo::goals::reachable_goals(&pm, &es, &first),
                    "{name} round {round} ego {}",
                    ego.id
                );
                for g in grit_sumo::goals::reachable_goals(&pm, &es, &es) {
                    let gr = pm.route(g.start_lane, g.goal).unwrap();
                    let copy = gr.clone();
                    let got = fx.vehicle_in_front(ego.id, &p, gr, &frame);
                    let want = fx.vehicle_in_front(ego.id, &p, &copy, &frame);
                    assert_eq!(bits(fx.vehicle_in_front(ego.id, &p, gr, &with_cands)), bits(want));
                    let what = format!("{name} round {round} ego {} goal {}", ego.id, g.goal);
                    assert_eq!(bits(got), bits(want), "{what}");
                    compared[(got.0 != DEFAULT_DIST) as usize] += 1;
                    let mut best = (DEFAULT_DIST, DEFAULT_SPEED);
                    for w in &gr.oncoming {
                        for a in &agents {
                            let q = grit_sumo::map::Point::new(a.state.x, a.state.y);
                            if a.id == ego.id || !pm.contains(w.lane, &q) {
                                continue;
                            }
                            let c = &pm.map.lanes[w.lane as usize].centreline;
                            let (s, _, _) = project_polyline(c, &q);
                            if wrap_angle(a.state.heading - heading_at(c, s)).abs()
                                > std::f64::consts::FRAC_PI_4
                            {
                                continue;
                            }
                            if w.offset - s < best.0 {
                                best = (w.offset - s, a.state.v_lon);
                            }
                        }
                    }
                    // The map's route searches the occupied watched lanes from its lane set,
                    // the copy goes through its list: both equal the definition.
                    for (path, r) in [("set", gr), ("list", &copy)] {
                        let got = fx.oncoming(ego.id, r, &frame);
                        assert_eq!(bits(got), bits(best), "{what} oncoming ({path})");
                    }
                    oncoming_found += (best.0 != DEFAULT_DIST) as usize;
                }
            }
        }
    }
    // Both outcomes occur often: a vehicle in front found, and none.
    assert!(compared.iter().all(|&c| c > 200), "{compared:?}");
    assert!(oncoming_found > 200, "{oncoming_found}");
}

#[test]
fn vehicle_in_front_equals_its_definition_on_lanelet2_polygon_lanes() {
    // Lanelet2 lanes contain the points of their polygons, farther from the centreline than
    // half the (mean) width where a lanelet widens, and behind its first centreline vertex
    // where the start is oblique: the search's early stop must not assume otherwise. Random
    // traffic up to 1.6 half widths out on the junction fixture; goals at the ends of the
    // lanes without successors.
    use grit_sumo::map::lanelet2::load_lanelet2;
    use grit_sumo::map::query::point_at;
    let bits = |(d, v): (f64, f64)| (d.to_bits(), v.to_bits());
    let path = grit_sumo::util::repo_dir().join("tests/data/lanelet2/junction.osm");
    let map = load_lanelet2(&path, [49.0, 8.4]).unwrap();
    let goals: Vec<grit_sumo::scenario::Goal> = map
        .lanes
        .iter()
        .filter(|l| l.drivable && l.successors.is_empty())
        .enumerate()
        .map(|(i, l)| {
            let c = &l.centreline;
            let p = point_at(c, (c.arc.last().unwrap() - 1.0).max(0.0));
            grit_sumo::scenario::Goal {
                name: format!("G{i}"),
                x: p.x,
                y: p.y,
                radius: None,
                types: vec![
                    GoalType::StraightOn,
                    GoalType::TurnLeft,
                    GoalType::TurnRight,
                    GoalType::UTurn,
                ],
            }
        })
        .collect();
    assert!(goals.len() >= 2, "{}", goals.len());
    let pm = PreparedMap::new(map, &goals).unwrap();
    let fx = FeatureExtractor::new(&pm);
    let mut next = rng::uniform(0x1a9e_1e72_f00d_0001u64);
    let mut compared = [0usize; 2];
    for round in 0..300 {
        let n = 2 + (round % 10) * 3;
        let agents = random_frame_spread(&pm, n, &mut next, 1.6);
        let frame = FrameView::new(&pm, agents.iter().copied());
        for ego in &agents {
            let es = ego.state;
            let p = grit_sumo::map::Point::new(es.x, es.y);
            for g in grit_sumo::goals::reachable_goals(&pm, &es, &es) {
                let gr = pm.route(g.start_lane, g.goal).unwrap();
                let copy = gr.clone();
                let got = fx.vehicle_in_front(ego.id, &p, gr, &frame);
                let want = fx.vehicle_in_front(ego.id, &p, &copy, &frame);
                let what = format!("round {round} ego {} goal {}", ego.id, g.goal);
                assert_eq!(bits(got), bits(want), "{what}");
                compared[(got.0 != DEFAULT_DIST) as usize] += 1;
            }
        }
    }
    assert!(compared.iter().all(|&c| c > 100), "{compared:?}");
}

/// A U-turn: `L0` (y = 0, x 0 → 20), `L1` (y = 0, 20 → 40), `L2` (x = 40, y 0 → 2.4) and
/// `L3` back west (y = 2.4, 40 → −20), W wide and linked in that order, so that `L3` overlaps
/// the start of `L0`; goal G0 at (−15, 2.4) on `L3`. `edit` may change the lanes first.
fn u_turn(source: grit_sumo::map::MapSource, edit: impl FnOnce(&mut [grit_sumo::map::Lane])) -> PreparedMap {
    let mut lanes = vec![
        lane("L0", straight((0.0, 0.0), (20.0, 0.0), 2), W),
        lane("L1", straight((20.0, 0.0), (40.0, 0.0), 2), W),
        lane("L2", straight((40.0, 0.0), (40.0, 2.4), 1), W),
        lane("L3", straight((40.0, 2.4), (-20.0, 2.4), 6), W),
    ];
    for (f, t) in [("L0", "L1"), ("L1", "L2"), ("L2", "L3")] {
        link(&mut lanes, f, t);
    }
    edit(&mut lanes);
    let goals = vec![goal("G0", -15.0, 2.4, &[GoalType::UTurn])];
    PreparedMap::new(finish(source, lanes), &goals).unwrap()
}

/// `vehicle_in_front` for agent 1 at its frame position on the route from `L0` to G0, after
/// checking that the search over the frame's lanes equals the scan over the route's (a copy).
fn front_on_u_turn(pm: &PreparedMap, agents: &[FrameAgent]) -> (f64, f64) {
    let fx = FeatureExtractor::new(pm);
    let frame = FrameView::new(pm, agents.iter().copied());
    let gr = pm.route(idx(&pm.map, "L0"), 0).expect("a route from L0 to G0");
    let e = agents[0].state;
    let p = grit_sumo::map::Point::new(e.x, e.y);
    let got = fx.vehicle_in_front(agents[0].id, &p, gr, &frame);
    let want = fx.vehicle_in_front(agents[0].id, &p, &gr.clone(), &frame);
    assert_eq!(
        (got.0.to_bits(), got.1.to_bits()),
        (want.0.to_bits(), want.1.to_bits())
    );
    got
}

#[test]
fn the_vehicle_in_front_may_sit_behind_the_route_start_on_a_u_turn() {
    // Cars on L3 (the route's last lane, 1.4 m from their centre) just before the start of L0
    // are nearer L0's first vertex: their distance along the route is their (negative) arc on
    // L0, down to −W/2 = −1.6, though L3 is route position 3 (offset 42.4). The search, in
    // route-position order, must not stop before them: not once a car is found earlier on the
    // route (car 2 on L0, 11.5 m ahead) when it meets car 3 on L2 only (past L1's end and
    // before L3's start; L2's own rivals start at offset 20, but the bound at a position is the
    // least over the positions after it), and not at car 5
    // once car 4 (1.3 m) is found, the bound being −1.6 and not −0.5 / W.
    // Ego at (−1.5, 0): 1.5 m before L0, 2.4 m from L3: its distance along the route is −1.5.
    let pm = u_turn(grit_sumo::map::MapSource::SumoNet, |_| {});
    let agents = [
        agent(1, AgentClass::Car, st(-1.5, 0.0, 0.0, 10.0)),
        agent(2, AgentClass::Car, st(10.0, 0.0, 0.0, 5.0)),
        agent(3, AgentClass::Car, st(40.5, 1.5, PI / 2.0, 6.0)),
        agent(4, AgentClass::Car, st(-0.2, 1.0, PI, 7.0)),
        agent(5, AgentClass::Car, st(-0.3, 1.0, PI, 8.0)),
    ];
    let (d, v) = front_on_u_turn(&pm, &agents);
    assert!(close(d, 1.2, 1e-9) && v == 8.0, "({d}, {v})");
    // Without car 5, car 4; without cars 4 and 5, car 2.
    let (d, v) = front_on_u_turn(&pm, &agents[..4]);
    assert!(close(d, 1.3, 1e-9) && v == 7.0, "({d}, {v})");
    let (d, v) = front_on_u_turn(&pm, &agents[..3]);
    assert!(close(d, 11.5, 1e-9) && v == 5.0, "({d}, {v})");
}

#[test]
fn the_vehicle_in_front_bound_is_lowered_by_its_margin_not_raised() {
    // The U-turn with L3 at y = 1.6, half over L0: car 5 at (−1.5995, 0), on L3's edge, is
    // 1.5995 m from L0's first vertex, nearer than L3: its distance along the route is
    // −1.5995, within a millimetre of the bound −W/2 of a car in L3. Car 4 at (−1.5992, 0)
    // is found first; the ego at (−1.6, −0.5) has distance −1.6: car 5, 0.5 mm ahead, is in
    // front (car 4 is 0.8 mm ahead).
    let pm = u_turn(grit_sumo::map::MapSource::SumoNet, |lanes| {
        lanes[3].centreline = grit_sumo::map::Polyline::new(straight((40.0, 1.6), (-20.0, 1.6), 6));
    });
    let agents = [
        agent(1, AgentClass::Car, st(-1.6, -0.5, 0.0, 10.0)),
        agent(4, AgentClass::Car, st(-1.5992, 0.0, PI, 7.0)),
        agent(5, AgentClass::Car, st(-1.5995, 0.0, PI, 8.0)),
    ];
    let (d, v) = front_on_u_turn(&pm, &agents);
    assert!(close(d, 0.0005, 1e-9) && v == 8.0, "({d}, {v})");
}

#[test]
fn the_vehicle_in_front_and_oncoming_are_found_on_lanes_past_the_first_64() {
    // A chain of 70 lanes, 10 m each along y = 0, the goal on the last, and lanes 70 (X) and
    // 71 (Y) crossing lanes 66 and 67 northwards at x = 665 and 675, 20 m along; lane 65
    // yields. The searches over the frame's occupied lanes go by 64-lane words. Ego on lane 62
    // at x = 625, cars on lane 66 (x = 665) and, listed after it, lane 65 (x = 655): the one
    // on lane 65 is 30 m ahead. A car on Y at (675, −10) heading north is 20 − 10 = 10 m
    // before the crossing point (X is watched too, and empty).
    let mut lanes: Vec<_> = (0..70)
        .map(|k| {
            let x = 10.0 * k as f64;
            lane(&format!("L{k}"), straight((x, 0.0), (x + 10.0, 0.0), 1), W)
        })
        .collect();
    for k in 1..70 {
        link(&mut lanes, &format!("L{}", k - 1), &format!("L{k}"));
    }
    lanes.push(lane("X", straight((665.0, -20.0), (665.0, 20.0), 2), W));
    lanes.push(lane("Y", straight((675.0, -20.0), (675.0, 20.0), 2), W));
    lanes[65].yields = true;
    let goals = vec![goal("G0", 695.0, 0.0, &[GoalType::StraightOn])];
    let pm = PreparedMap::new(finish(grit_sumo::map::MapSource::SumoNet, lanes), &goals).unwrap();
    let fx = FeatureExtractor::new(&pm);
    let agents = [
        agent(1, AgentClass::Car, st(625.0, 0.0, 0.0, 10.0)),
        agent(2, AgentClass::Car, st(665.0, 0.0, 0.0, 5.0)),
        agent(3, AgentClass::Car, st(655.0, 0.0, 0.0, 7.0)),
        agent(4, AgentClass::Car, st(675.0, -10.0, PI / 2.0, 6.0)),
    ];
    let frame = FrameView::new(&pm, agents);
    let gr = pm.route(62, 0).expect("a route from lane 62");
    let p = grit_sumo::map::Point::new(625.0, 0.0);
    let (d, v) = fx.vehicle_in_front(1, &p, gr, &frame);
    assert!(close(d, 30.0, 1e-9) && v == 7.0, "({d}, {v})");
    assert_eq!(fx.vehicle_in_front(1, &p, &gr.clone(), &frame), (d, v));
    assert_eq!(
        gr.oncoming.iter().map(|w| (w.lane, w.offset)).collect::<Vec<_>>(),
        vec![(70, 20.0), (71, 20.0)]
    );
    let (d, v) = fx.oncoming(1, gr, &frame);
    assert!(close(d, 10.0, 1e-9) && v == 6.0, "({d}, {v})");
    assert_eq!(fx.oncoming(1, &gr.clone(), &frame), (d, v));
    // A copy whose watched lanes were changed afterwards is searched by its list: watching X
    // only (empty), no oncoming car.
    let mut only_x = gr.clone();
    only_x.oncoming.retain(|w| w.lane == 70);
    assert_eq!(fx.oncoming(1, &only_x, &frame), (DEFAULT_DIST, DEFAULT_SPEED));
}

#[test]
fn a_car_exactly_the_minimum_gap_ahead_is_not_in_front() {
    // One 16 m lane east from the origin (arc lengths exact in binary), the goal at x = 12:
    // cars at x = 0, at x = 10⁻⁴ = FRONT_MIN_GAP and at x = 2. Seen from the first, the
    // second is not in front (strictly more than the gap only): the third is, 2 m ahead.
    use grit_sumo::features::FRONT_MIN_GAP;
    let lanes = vec![lane("L", straight((0.0, 0.0), (16.0, 0.0), 1), W)];
    let goals = vec![goal("G0", 12.0, 0.0, &[GoalType::StraightOn])];
    let pm = PreparedMap::new(finish(grit_sumo::map::MapSource::SumoNet, lanes), &goals).unwrap();
    let fx = FeatureExtractor::new(&pm);
    let gr = pm.route(0, 0).unwrap();
    let p = grit_sumo::map::Point::new(0.0, 0.0);
    let q = grit_sumo::map::Point::new(FRONT_MIN_GAP, 0.0);
    assert_eq!(
        pm.dist_along_route(gr, &q) - pm.dist_along_route(gr, &p),
        FRONT_MIN_GAP
    );
    let agents = [
        agent(1, AgentClass::Car, st(p.x, p.y, 0.0, 10.0)),
        agent(2, AgentClass::Car, st(q.x, q.y, 0.0, 5.0)),
        agent(3, AgentClass::Car, st(2.0, 0.0, 0.0, 7.0)),
    ];
    let frame = FrameView::new(&pm, agents);
    for r in [gr, &gr.clone()] {
        assert_eq!(fx.vehicle_in_front(1, &p, r, &frame), (2.0, 7.0));
    }
}

#[test]
fn lanelet2_polygon_lanes_give_the_vehicle_in_front_search_no_bound() {
    // The U-turn as Lanelet2 lanes, L3's polygon 4 m wide (y 0.4 to 4.4) though its mean width
    // says 1 m: cars 4 and 5 inside it at y = 0.5, 1.9 m from its centreline, are 0.78 and
    // 0.94 m from L0's first vertex, at arcs −0.6 and −0.8 on L0, lower than any bound from
    // L3's width. Car 5, 0.7 m ahead of the ego, is the one in front.
    let pm = u_turn(grit_sumo::map::MapSource::Lanelet2, |lanes| {
        let l3 = &mut lanes[3];
        l3.width = 1.0;
        l3.left_border.iter_mut().for_each(|p| p.y = 0.4);
        l3.right_border.iter_mut().for_each(|p| p.y = 4.4);
    });
    let agents = [
        agent(1, AgentClass::Car, st(-1.5, 0.0, 0.0, 10.0)),
        agent(4, AgentClass::Car, st(-0.6, 0.5, PI, 7.0)),
        agent(5, AgentClass::Car, st(-0.8, 0.5, PI, 8.0)),
    ];
    let (d, v) = front_on_u_turn(&pm, &agents);
    assert!(close(d, 0.7, 1e-9) && v == 8.0, "({d}, {v})");
}

#[test]
fn online_reachable_goals_equal_the_definition_as_cars_drive_and_drift() {
    // Cars drive along lanes (continuing on a successor at a lane's end), drifting sideways
    // and turning a little, and now and then jumping elsewhere, so their start candidates
    // stay the same over many steps and change now and then. Every step, the online goals of
    // every car (reusing the last step's pattern when the candidates' lanes are unchanged)
    // equal the definition from the car's first observed state: goals, start lanes,
    // projections and goal types, bit for bit.
    use grit_sumo::features::OnlineFeatures;
    use grit_sumo::map::query::{heading_at, point_at};
    let mut next = rng::uniform(0x0a11_ce55_d21f_7e57u64);
    let (mut steps, mut changed) = (0usize, 0usize);
    for name in ["roundabout", "crossroad_marked"] {
        let sc = grit_sumo::scenario::Scenario::by_name(name).unwrap();
        let pm = grit_sumo::cosim::prepared_map(&sc).unwrap();
        let lanes: Vec<usize> = (0..pm.map.lanes.len())
            .filter(|&l| pm.map.lanes[l].drivable)
            .collect();
        let pick = |next: &mut dyn FnMut() -> f64| {
            let l = lanes[(next() * lanes.len() as f64) as usize];
            let len = *pm.map.lanes[l].centreline.arc.last().unwrap();
            (l, next() * len, (next() - 0.5) * pm.map.lanes[l].width)
        };
        // (lane, arc length, lateral offset) per car.
        let mut cars: Vec<(usize, f64, f64)> = (0..12).map(|_| pick(&mut next)).collect();
        let mut online = OnlineFeatures::new(&pm);
        let mut last: Vec<Option<Vec<grit_sumo::map::LaneIdx>>> = vec![None; cars.len()];
        for _ in 0..400 {
            let mut agents = Vec::new();
            for (i, car) in cars.iter_mut().enumerate() {
                let (l, s, off) = *car;
                let c = &pm.map.lanes[l].centreline;
                let p = point_at(c, s);
                let h = heading_at(c, s);
                let state = st(
                    p.x - off * h.sin(),
                    p.y + off * h.cos(),
                    wrap_angle(h + 0.3 * off),
                    8.0,
                );
                agents.push(agent(i as u32, AgentClass::Car, state));
                // Next step: 0.5 m on, a small drift, sometimes a jump.
                let len = *c.arc.last().unwrap();
                *car = if next() < 0.01 {
                    pick(&mut next)
                } else if s + 0.5 <= len {
                    (l, s + 0.5, (off + (next() - 0.5) * 0.2).clamp(-2.0, 2.0))
                } else {
                    match pm.map.lanes[l].successors.first() {
                        Some(&n) => (n as usize, 0.0, off),
                        None => pick(&mut next),
                    }
                };
            }
            let out = online.step(&agents, |_| true);
            for a in &agents {
                let first = *online.first_state(a.id).unwrap();
                let want = grit_sumo::goals::reachable_goals(&pm, &a.state, &first);
                let got = out
                    .iter()
                    .find(|(id, _)| *id == a.id)
                    .map(|(_, g)| g.iter().map(|g| g.goal).collect::<Vec<_>>());
                assert_eq!(got.unwrap_or_default(), want, "{name} car {}", a.id);
                let cands: Vec<_> = pm
                    .candidate_lanes(&grit_sumo::map::Point::new(a.state.x, a.state.y), a.state.heading)
                    .iter()
                    .map(|c| c.lane)
                    .collect();
                let k = a.id as usize;
                changed += (last[k].as_ref() != Some(&cands)) as usize;
                last[k] = Some(cands);
                steps += 1;
            }
        }
    }
    // The candidates' lanes stay the same most steps (the pattern is reused) and change often
    // enough (it is rebuilt).
    assert!(changed > 200 && changed * 4 < steps, "{changed} of {steps}");
}

#[test]
fn angle_in_lane_is_the_heading_minus_the_lane_heading() {
    // Reference §2, feature 4: wrap(vehicle heading − lane heading of path[0]), > 0 when the
    // vehicle is turned counter-clockwise of the lane. The crossroad's north arm comes in
    // southbound (lane heading −π/2): a car heading −π/2 + 0.1 has angle +0.1, one heading
    // −π/2 − 0.2 has −0.2, for each of its three goals (all start on N_in).
    let (map, goals) = crossroad();
    let pm = PreparedMap::new(map, &goals).unwrap();
    let fx = FeatureExtractor::new(&pm);
    for da in [0.1, -0.2] {
        let ego = st(-1.6, 30.0, -PI / 2.0 + da, 8.0);
        let frame = FrameView::new(&pm, [agent(1, AgentClass::Car, ego)]);
        let all = fx.features_all(1, &ego, &ego, &frame);
        assert_eq!(all.len(), 3);
        for g in &all {
            assert!(
                close(g.features[ANGLE], da, 1e-9),
                "goal {}: {} vs {da}",
                g.goal.goal,
                g.features[ANGLE]
            );
        }
    }
}

#[test]
fn lazy_online_features_fill_each_interaction_pair_on_demand() {
    // Online recognition (cosim) asks only for the ego features (0–4) each step and fills the
    // vehicle-in-front (5, 6) or oncoming (7, 8) pair when a tree walk reaches a split on it;
    // vehicles with fewer than `n` reachable goals get NaN features. Filled values equal the
    // eager features, and the pairs are derived by hand on the T-junction:
    // - car 1 on W_in at x = −30 (arc 20) heading east, car 2 on W_in at x = −20 (arc 30),
    //   v_lon 7: car 2 is 30 − 20 = 10 m in front of car 1 on both of its routes;
    // - car 3 on the left-turn lane E_in1 at x = 20 turning left (G1 south) crosses W_in → J_WE
    //   at x = xc: the crossing point lies 44 + (xc + 6) along W_in, car 2 at arc 30 is
    //   44 + xc + 6 − 30 before it (car 1, at arc 20, is farther), so oncoming = that, v 7;
    // - car 5 on E_out at x = 20 heading east can only reach G0 (east): one goal.
    use grit_sumo::features::{OnlineFeatures, OnlineStep};
    let pm = tj();
    let agents = [
        agent(1, AgentClass::Car, st(-30.0, -1.6, 0.0, 10.0)),
        agent(2, AgentClass::Car, st(-20.0, -1.6, 0.0, 7.0)),
        agent(3, AgentClass::Car, st(20.0, 1.6, PI, 3.0)),
        agent(5, AgentClass::Car, st(20.0, -1.6, 0.0, 9.0)),
    ];
    let targets = |a: &FrameAgent| a.id != 2;
    let mut eager = OnlineFeatures::new(&pm);
    let mut want = OnlineStep::default();
    eager.step_into(&agents, targets, &mut want);
    let mut lazy = OnlineFeatures::new(&pm)
        .with_min_goals_for_features(2)
        .with_lazy_interactions(true);
    let mut out = OnlineStep::default();
    lazy.step_into(&agents, targets, &mut out);
    let ids: Vec<u32> = out.vehicles.iter().map(|v| v.0).collect();
    assert_eq!(ids, vec![1, 3, 5]);
    assert_eq!(out.computed, vec![true, true, false]);
    // Car 5: its one goal is listed, features not computed.
    assert_eq!(out.goals_of(2).len(), 1);
    assert_eq!(out.goals_of(2)[0].goal.goal, 0);
    assert!(out.goals_of(2)[0].features.iter().all(|f| f.is_nan()));
    assert_eq!(out.goals.len(), want.goals.len());
    for j in 0..out.goals.len() {
        if !out.computed[out.owner[j] as usize] {
            continue;
        }
        let (g, w) = (&out.goals[j], &want.goals[j]);
        assert_eq!(g.goal, w.goal);
        assert_eq!(&g.features[..5], &w.features[..5], "goal {j}");
        assert!(
            g.features[5..].iter().all(|f| f.is_nan()),
            "goal {j}: {:?}",
            g.features
        );
    }
    let od = 44.0 + crossing_x() + 6.0 - 30.0;
    for j in 0..out.goals.len() {
        if !out.computed[out.owner[j] as usize] {
            continue;
        }
        let vehicle = out.vehicles[out.owner[j] as usize].0;
        let goal = out.goals[j].goal.goal;
        // The front pair first: the oncoming pair stays NaN until asked for.
        let fd = lazy.fill(&mut out, j, 5);
        assert_eq!(fd.to_bits(), want.goals[j].features[5].to_bits());
        assert_eq!(out.goals[j].features[6], want.goals[j].features[6]);
        assert!(out.goals[j].features[7].is_nan() && out.goals[j].features[8].is_nan());
        let os = lazy.fill(&mut out, j, 8);
        assert_eq!(os, want.goals[j].features[8]);
        assert_eq!(out.goals[j].features, want.goals[j].features);
        // Asking again returns the stored value.
        assert_eq!(lazy.fill(&mut out, j, 6), want.goals[j].features[6]);
        match (vehicle, goal) {
            (1, _) => {
                assert!(close(fd, 10.0, 1e-9), "car 1 goal {goal}: {fd}");
                assert_eq!(out.goals[j].features[6], 7.0);
                assert_eq!(os, DEFAULT_SPEED);
            }
            (3, 1) => {
                assert!(
                    close(out.goals[j].features[7], od, 0.01),
                    "{:?}",
                    out.goals[j].features
                );
                assert_eq!(os, 7.0);
                assert_eq!(fd, DEFAULT_DIST);
            }
            _ => {}
        }
    }
}

#[test]
fn in_correct_lane_is_the_only_binary_feature() {
    // Reference §2: feature 1, `in_correct_lane`, is binary (a BinaryDecision in the trees);
    // the other eight are scalars split on `x > t`.
    use grit_sumo::features::{is_binary, FEATURE_NAMES, IN_CORRECT_LANE};
    let binary: Vec<usize> = (0..FEATURE_NAMES.len()).filter(|&i| is_binary(i)).collect();
    assert_eq!(binary, vec![IN_CORRECT_LANE]);
    assert_eq!(FEATURE_NAMES[IN_CORRECT_LANE], "in_correct_lane");
}

#[test]
fn an_ego_state_away_from_its_pose_in_the_view_is_taken_as_given() {
    // The view answers for an agent from what it computed while building only when the ego
    // state asked about is the agent's pose there, both coordinates: an ego (same id) moved
    // along one axis alone gets the reachable goals of where it is now, as the direct search
    // gives them, not those of its pose in the view.
    let mut next = rng::uniform(0x0a9e_17a7_0000_0001u64);
    let mut differ = 0usize;
    for name in ["t_junction", "crossroad_marked"] {
        let sc = grit_sumo::scenario::Scenario::by_name(name).unwrap();
        let pm = grit_sumo::cosim::prepared_map(&sc).unwrap();
        let fx = FeatureExtractor::new(&pm);
        for _ in 0..20 {
            let agents = random_frame(&pm, 12, &mut next);
            let mut view = FrameView::default();
            view.rebuild_with(&pm, agents.iter().copied(), |_| true);
            let first = agents[0].state;
            for ego in &agents {
                let at_view = grit_sumo::goals::reachable_goals(&pm, &ego.state, &first);
                for axis in 0..2 {
                    let mut moved = ego.state;
                    let d = 2.0 + 4.0 * next();
                    if axis == 0 {
                        moved.x += d;
                    } else {
                        moved.y += d;
                    }
                    let want = grit_sumo::goals::reachable_goals(&pm, &moved, &first);
                    differ += (want != at_view) as usize;
                    assert_eq!(
                        fx.reachable_in_frame(ego.id, &moved, &first, &view),
                        want,
                        "{name} ego {} moved {d} m along axis {axis}",
                        ego.id
                    );
                }
            }
        }
    }
    // The moves changed the answer often enough for the test to tell.
    assert!(differ > 50, "{differ}");
}
