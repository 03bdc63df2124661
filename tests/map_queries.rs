//! Map queries on hand-built maps: projection, lane heading, candidate lanes, routes (with
//! Lanelet2 costs and lane changes), path lengths, in-correct-lane, goal types, and the lanes
//! to cross for oncoming vehicles.

#[path = "support/rng.rs"]
mod rng;

#[path = "support/handmaps.rs"]
mod handmaps;

use grit_sumo::goals::{goal_type_from_angle, reachable_goals};
use grit_sumo::map::query::{heading_at, point_at, project, wrap_angle};
use grit_sumo::map::route::{shortest_route, LANE_CHANGE_COST};
use grit_sumo::map::{MapSource, Point, PreparedMap, Transition};
use grit_sumo::scenario::GoalType;
use handmaps::*;
use std::f64::consts::PI;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn state(x: f64, y: f64, heading: f64) -> grit_sumo::data::AgentState {
    grit_sumo::data::AgentState {
        frame: 0,
        x,
        y,
        heading,
        vx: 0.0,
        vy: 0.0,
        ax: 0.0,
        ay: 0.0,
        v_lon: 0.0,
        v_lat: 0.0,
        a_lon: 0.0,
        a_lat: 0.0,
    }
}

#[test]
fn wrap_is_in_half_open_interval() {
    assert!(close(wrap_angle(3.0 * PI), PI, 1e-12));
    assert!(close(wrap_angle(-PI), PI, 1e-12));
    assert!(close(wrap_angle(-3.0 * PI / 2.0), PI / 2.0, 1e-12));
    assert!(close(wrap_angle(0.25), 0.25, 1e-15));
}

#[test]
fn projection_signed_lateral_and_unclamped_ends() {
    let (map, _) = two_lane_road();
    let a0 = &map.lanes[idx(&map, "A0") as usize].centreline;
    let p = project(a0, &Point::new(30.0, 1.0));
    assert!(close(p.s, 30.0, 1e-12));
    assert!(close(p.lateral, 1.0, 1e-12), "left of the lane is positive");
    assert!(close(p.heading, 0.0, 1e-9));
    assert!(!p.beyond_ends);
    let p = project(a0, &Point::new(30.0, -0.5));
    assert!(close(p.lateral, -0.5, 1e-12));
    // Before the start: arc length negative, flagged.
    let p = project(a0, &Point::new(-2.0, 0.0));
    assert!(close(p.s, -2.0, 1e-12) && p.beyond_ends);
    let p = project(a0, &Point::new(103.0, 0.0));
    assert!(close(p.s, 103.0, 1e-12) && p.beyond_ends);
}

#[test]
fn heading_forward_difference_and_backward_at_end() {
    let (map, _) = t_junction();
    // J_WS: clockwise quarter arc from heading east to heading south.
    let c = &map.lanes[idx(&map, "J_WS") as usize].centreline;
    let len = *c.arc.last().unwrap();
    assert!(close(heading_at(c, 0.0), 0.0, 0.05));
    assert!(close(heading_at(c, len), -PI / 2.0, 0.05));
    // At the very end the backward difference is the last segment's direction.
    let n = c.points.len();
    let d = c.points[n - 1] - c.points[n - 2];
    assert!(close(heading_at(c, len), d.y.atan2(d.x), 1e-6));
    let q = point_at(c, len);
    assert!(nalgebra_norm(q, c.points[n - 1]) < 1e-12);
}

#[test]
fn candidate_lanes_ordered_by_distance_then_angle() {
    let (map, goals) = two_lane_road();
    let pm = PreparedMap::new(map, &goals).unwrap();
    let a0 = idx(&pm.map, "A0");
    let a1 = idx(&pm.map, "A1");
    // 1.0 m left of A0's centre: inside A0 (distance 0), 0.6 m from A1's edge.
    let c = pm.candidate_lanes(&Point::new(50.0, 1.0), 0.1);
    let lanes: Vec<_> = c.iter().map(|c| c.lane).collect();
    assert_eq!(lanes, vec![a0, a1]);
    assert!(close(c[0].distance, 0.0, 1e-12));
    assert!(close(c[1].distance, 2.2 - 1.6, 1e-9));
    assert!(close(c[0].angle, 0.1, 1e-9));
    // Heading beyond π/4 from the lane: no candidate.
    assert!(pm
        .candidate_lanes(&Point::new(50.0, 1.0), PI / 4.0 + 0.01)
        .is_empty());
    // Opposite direction: no candidate.
    assert!(pm.candidate_lanes(&Point::new(50.0, 0.0), PI).is_empty());
    // Far away: none.
    assert!(pm.candidate_lanes(&Point::new(50.0, 9.0), 0.0).is_empty());
}

#[test]
fn candidate_ties_in_distance_broken_by_angle() {
    let (map, goals) = t_junction();
    let pm = PreparedMap::new(map, &goals).unwrap();
    let we = idx(&pm.map, "J_WE");
    let ws = idx(&pm.map, "J_WS");
    // Just inside the junction, both J_WE and J_WS contain the point (distance 0).
    let p = Point::new(-5.0, -1.7);
    let c = pm.candidate_lanes(&p, 0.0);
    assert!(c.len() >= 2);
    assert_eq!(
        c[0].lane, we,
        "heading east: the straight lane has the smaller angle"
    );
    assert!(c.iter().any(|c| c.lane == ws));
    // Heading towards the right turn: the turn lane comes first.
    let c = pm.candidate_lanes(&p, -0.35);
    let pos_ws = c.iter().position(|c| c.lane == ws).unwrap();
    let pos_we = c.iter().position(|c| c.lane == we).unwrap();
    assert!(pos_ws < pos_we);
}

#[test]
fn routes_with_lane_change_cost_and_transitions() {
    let (map, goals) = two_lane_road();
    let a0 = idx(&map, "A0");
    let b0 = idx(&map, "B0");
    let b1 = idx(&map, "B1");
    let c1 = idx(&map, "C1");
    let r = shortest_route(&map, a0, c1).unwrap();
    assert_eq!(r.lanes, vec![a0, b0, b1, c1]);
    assert_eq!(
        r.transitions,
        vec![
            Transition::Successor,
            Transition::ChangeLeft,
            Transition::Successor
        ]
    );
    // Lanelet2 distance cost: (100+60)/2 + 10 + (60+100)/2.
    assert!(close(r.cost, 80.0 + LANE_CHANGE_COST + 80.0, 1e-9));
    assert!(close(r.length2d, 100.0 + 60.0 + 60.0 + 100.0, 1e-9));
    assert!(!r.no_lane_change());
    // No lane change across the solid line on A: A1 → A0 impossible directly, via B only.
    let a1 = idx(&map, "A1");
    let r = shortest_route(&map, a1, a0);
    assert!(r.is_none(), "no way back to A0");
    let pm = PreparedMap::new(map, &goals).unwrap();
    let gr = pm.route(a0, 0).unwrap();
    assert!(!gr.in_correct_lane);
    // Q2 fixed: A0 (80 left) + B0 (60) + B1 skipped + 40 on C1 = 180.
    assert!(close(
        pm.path_length(a0, 0, &Point::new(20.0, 0.0)).unwrap(),
        180.0,
        1e-9
    ));
    // From the left lane: no lane change; 80 + 60 + 40.
    let gr = pm.route(a1, 0).unwrap();
    assert!(gr.in_correct_lane);
    assert!(close(
        pm.path_length(a1, 0, &Point::new(20.0, 3.2)).unwrap(),
        180.0,
        1e-9
    ));
    // Goal G1 on C0 from A0: straight, 80 + 60 + 80.
    assert!(close(
        pm.path_length(a0, 1, &Point::new(20.0, 0.0)).unwrap(),
        220.0,
        1e-9
    ));
    assert!(pm.route(a0, 1).unwrap().in_correct_lane);
    // From A1 to G1 needs the lane change on B.
    let gr = pm.route(a1, 1).unwrap();
    assert!(!gr.in_correct_lane);
    assert_eq!(gr.route.transitions[1], Transition::ChangeRight);
    // dist_along offsets (Q4 fixed): B0 and B1 share their offset.
    let gr = pm.route(a0, 0).unwrap();
    assert_eq!(gr.lane_offsets, vec![0.0, 100.0, 100.0, 160.0]);
}

#[test]
fn t_junction_routes_and_path_lengths() {
    let (map, goals) = t_junction();
    let pm = PreparedMap::new(map, &goals).unwrap();
    let w_in = idx(&pm.map, "W_in");
    let p = Point::new(-30.0, -1.6);
    // Straight east: 24 + 12 + 34.
    assert!(close(pm.path_length(w_in, 0, &p).unwrap(), 70.0, 1e-9));
    // Right turn south: 24 + arc + 34.
    let arc_len = pm.map.lanes[idx(&pm.map, "J_WS") as usize].length();
    assert!(close(arc_len, 4.4 * PI / 2.0, 0.01));
    assert!(close(
        pm.path_length(w_in, 1, &p).unwrap(),
        24.0 + arc_len + 34.0,
        1e-9
    ));
    // No U-turn: west goal unreachable from the west arm.
    assert!(pm.route(w_in, 2).is_none());
    // East approach: turn lane E_in1 is the correct lane for the south goal, not for west.
    let e1 = idx(&pm.map, "E_in1");
    let e0 = idx(&pm.map, "E_in0");
    assert!(pm.route(e1, 1).unwrap().in_correct_lane);
    assert!(!pm.route(e1, 2).unwrap().in_correct_lane);
    assert!(pm.route(e0, 2).unwrap().in_correct_lane);
    assert!(!pm.route(e0, 1).unwrap().in_correct_lane);
    assert_eq!(
        pm.route(e0, 1).unwrap().route.transitions[0],
        Transition::ChangeLeft
    );
    // E_in0 → west goal: 30 m left on E_in0 + 12 + 34.
    let q = Point::new(36.0, 4.8);
    assert!(close(
        pm.path_length(e0, 2, &q).unwrap(),
        30.0 + 12.0 + 34.0,
        1e-9
    ));
    // E_in0 → south via the lane change (Q2 fixed: E_in1 skipped): 30 + arc + 34.
    let arc_es = pm.map.lanes[idx(&pm.map, "J_ES") as usize].length();
    assert!(close(
        pm.path_length(e0, 1, &q).unwrap(),
        30.0 + arc_es + 34.0,
        1e-9
    ));
}

#[test]
#[allow(clippy::needless_range_loop)]
fn goal_types_from_every_arm_of_a_crossroad() {
    let (map, goals) = crossroad();
    let pm = PreparedMap::new(map, &goals).unwrap();
    for k in 0..4 {
        // A vehicle on arm k's incoming lane at r = 30, heading inward.
        let a = k as f64 * PI / 2.0;
        let (x, y) = (30.0 * a.cos() - 1.6 * a.sin(), 30.0 * a.sin() + 1.6 * a.cos());
        let s = state(x, y, wrap_angle(a + PI));
        let goals = reachable_goals(&pm, &s, &s);
        let got: Vec<(usize, GoalType)> = goals.iter().map(|g| (g.goal, g.goal_type)).collect();
        let mut want = vec![
            ((k + 2) % 4, GoalType::StraightOn),
            // Driving inward on arm k, the next arm counter-clockwise is on the right.
            ((k + 1) % 4, GoalType::TurnRight),
            ((k + 3) % 4, GoalType::TurnLeft),
        ];
        want.sort();
        assert_eq!(got, want, "arm {}", ARMS[k]);
        assert!(goals.iter().all(|g| g.type_configured));
    }
}

#[test]
fn goal_type_thresholds_and_sign() {
    use GoalType::*;
    // a = start heading − goal-lane heading; positive = right turn.
    assert_eq!(goal_type_from_angle(0.0), StraightOn);
    assert_eq!(goal_type_from_angle(PI / 8.0 - 1e-9), StraightOn);
    assert_eq!(goal_type_from_angle(PI / 8.0), TurnRight);
    assert_eq!(goal_type_from_angle(-PI / 8.0), TurnLeft);
    assert_eq!(goal_type_from_angle(PI / 2.0), TurnRight);
    assert_eq!(goal_type_from_angle(-PI / 2.0), TurnLeft);
    assert_eq!(goal_type_from_angle(3.0 * PI / 4.0 - 1e-9), TurnRight);
    assert_eq!(goal_type_from_angle(3.0 * PI / 4.0), UTurn);
    assert_eq!(goal_type_from_angle(-3.0 * PI / 4.0), UTurn);
    assert_eq!(goal_type_from_angle(-3.0 * PI / 4.0 + 1e-9), TurnLeft);
    assert_eq!(goal_type_from_angle(PI), UTurn);
    // Wrapping: heading 170° vs goal lane −170°: a = 340° ≡ −20° → straight on.
    assert_eq!(
        goal_type_from_angle(170f64.to_radians() + 170f64.to_radians()),
        StraightOn
    );
}

#[test]
fn single_configured_type_is_returned_as_is() {
    let (map, goals) = two_lane_road();
    let pm = PreparedMap::new(map, &goals).unwrap();
    // Heading 0.5 rad off (inside π/4), so the computed type would be a turn: configured wins.
    let s = state(20.0, 0.0, 0.5);
    let f = state(20.0, 0.0, 0.5);
    let g = reachable_goals(&pm, &s, &f);
    assert_eq!(g.len(), 2);
    assert!(g
        .iter()
        .all(|g| g.goal_type == GoalType::StraightOn && g.type_configured));
}

#[test]
fn lanes_to_cross_for_a_left_turn() {
    let (map, goals) = t_junction();
    let pm = PreparedMap::new(map, &goals).unwrap();
    let e1 = idx(&pm.map, "E_in1");
    let we = idx(&pm.map, "J_WE");
    let w_in = idx(&pm.map, "W_in");
    let gr = pm.route(e1, 1).unwrap();
    // J_ES yields and crosses J_WE at x = 6 − sqrt(7.6² − 4.4²).
    let x = 6.0 - (7.6f64 * 7.6 - 4.4 * 4.4).sqrt();
    let c = gr.crossings.iter().find(|c| c.lane == we).expect("J_WE crossed");
    assert!(close(c.offset, x + 6.0, 0.01), "{}", c.offset);
    let w = gr.oncoming.iter().find(|c| c.lane == w_in).expect("W_in watched");
    assert!(close(w.offset, x + 6.0 + 44.0, 0.01));
    // The route's own lanes and the lanes following its start are never watched.
    for l in &gr.route.lanes {
        assert!(gr.oncoming.iter().all(|w| w.lane != *l));
    }
    // Straight on the priority road: nothing to cross.
    let gr = pm.route(w_in, 0).unwrap();
    assert!(gr.oncoming.is_empty());
}

#[test]
fn goal_off_every_lane_is_an_error() {
    let (map, mut goals) = two_lane_road();
    goals[0].x = 500.0;
    let e = PreparedMap::new(map, &goals).unwrap_err();
    assert!(e.to_string().contains("G0"), "{e}");
}

#[test]
fn lanelet2_containment_uses_the_polygon() {
    // A lane whose borders widen to 8 m at the end: the polygon decides, not width/2.
    let mut l = lane("L", straight((0.0, 0.0), (20.0, 0.0), 2), 3.0);
    l.left_border = vec![Point::new(0.0, 1.5), Point::new(20.0, 4.0)];
    l.right_border = vec![Point::new(0.0, -1.5), Point::new(20.0, -4.0)];
    let map = finish(MapSource::Lanelet2, vec![l.clone()]);
    let goals = vec![goal("G", 19.0, 3.5, &[GoalType::StraightOn])];
    let pm = PreparedMap::new(map, &goals).unwrap();
    assert!(pm.contains(0, &Point::new(19.0, 3.5)));
    assert!(!pm.contains(0, &Point::new(1.0, 3.5)));
    // So does the projection: (19, 3.5) is 3.5 m from the centreline's box, beyond width/2.
    let pr = pm
        .project_if_contained(0, &Point::new(19.0, 3.5))
        .expect("inside the polygon");
    assert!(
        close(pr.s, 19.0, 1e-12) && close(pr.lateral, 3.5, 1e-12),
        "{pr:?}"
    );
    assert!(pm.project_if_contained(0, &Point::new(1.0, 3.5)).is_none());
    // A candidate 42.5 / √406.25 = 2.11 m from the left border, (0, 1.5) → (20, 4), though
    // 6 m from the centreline's box (more than 3 m plus width/2).
    let c = pm.candidate_lanes(&Point::new(19.0, 6.0), 0.0);
    assert_eq!(c.len(), 1, "{c:?}");
    assert!(close(c[0].distance, 42.5 / 406.25f64.sqrt(), 1e-12), "{c:?}");
    // The same lane from a SUMO net: within width/2 only.
    let map = finish(MapSource::SumoNet, vec![l]);
    let e = PreparedMap::new(map, &goals);
    assert!(e.is_err(), "goal at 3.5 m lateral is outside a 3 m SUMO lane");
}

fn nalgebra_norm(a: Point, b: Point) -> f64 {
    (a - b).norm()
}

#[test]
fn grid_index_never_misses_a_nearby_lane() {
    // Brute force over a dense grid of points: every drivable lane closer than 3 m (or
    // containing the point) must be listed by the index cell of the point.
    let boxes = [
        (-55.0, 55.0, -55.0, 10.0),
        (-55.0, 55.0, -55.0, 55.0),
        (-5.0, 265.0, -6.0, 9.0),
    ];
    for ((map, goals), (x0, x1, y0, y1)) in [t_junction(), crossroad(), two_lane_road()]
        .into_iter()
        .zip(boxes)
    {
        let pm = PreparedMap::new(map, &goals).unwrap();
        let mut checked = 0;
        let mut x = x0;
        while x <= x1 {
            let mut y = y0;
            while y <= y1 {
                let p = Point::new(x, y);
                let near = pm.index.lanes_near(&p);
                for l in 0..pm.map.lanes.len() as u32 {
                    let pr = pm.project(l, &p);
                    let d = pm.lane_distance(l, &p, &pr);
                    if d < 3.0 || pm.contains(l, &p) {
                        assert!(near.contains(&l), "lane {l} at {d} m from ({x}, {y}) missing");
                        checked += 1;
                    }
                }
                y += 1.7;
            }
            x += 1.7;
        }
        assert!(checked > 500, "{checked}");
    }
}

#[test]
fn index_of_a_huge_map_keeps_its_cell_count_bounded() {
    // Two short lanes 40 km apart: 2 m cells would need 400 million cells; the grid takes
    // larger cells instead and still lists each lane at points on and beside it.
    use grit_sumo::map::index::{LaneIndex, DEFAULT_CELL, MAX_CELLS};
    let lanes = vec![
        lane("near", straight((0.0, 0.0), (50.0, 0.0), 3), W),
        lane("far", straight((40_000.0, 40_000.0), (40_050.0, 40_000.0), 3), W),
    ];
    let map = finish(MapSource::SumoNet, lanes);
    let index = LaneIndex::new(&map, 3.0, DEFAULT_CELL);
    // About MAX_CELLS cells: larger cells than asked for, but not fewer cells than needed.
    assert!(
        (MAX_CELLS / 2..=MAX_CELLS + MAX_CELLS / 50).contains(&index.num_cells()),
        "{}",
        index.num_cells()
    );
    for (l, (x, y)) in [(0u32, (25.0, 0.0)), (0, (49.0, 2.9)), (1, (40_020.0, 39_997.5))] {
        assert!(
            index.lanes_near(&Point::new(x, y)).contains(&l),
            "lane {l} at ({x}, {y})"
        );
    }
    assert!(index.lanes_near(&Point::new(20_000.0, 20_000.0)).is_empty());
    // A coordinate that is not a number finds nothing, whichever it is. NaN would truncate
    // to the grid's first column or row, where (0, 0) finds the near lane.
    assert!(index.lanes_near(&Point::new(0.0, 0.0)).contains(&0));
    for p in [
        Point::new(f64::NAN, 0.0),
        Point::new(0.0, f64::NAN),
        Point::new(f64::NAN, f64::NAN),
        Point::new(f64::NEG_INFINITY, 0.0),
        Point::new(0.0, f64::INFINITY),
    ] {
        assert!(index.lanes_near(&p).is_empty(), "{p:?}");
    }
    // The grid starts the query radius plus half the lane width before the near lane's
    // outline: on that edge a point is in the first cell, and just before it (in x or in y)
    // outside.
    let near = &map.lanes[0];
    let outline = || {
        near.centreline
            .points
            .iter()
            .chain(&near.left_border)
            .chain(&near.right_border)
    };
    let pad = 3.0 + 0.5 * W;
    let edge_x = outline().map(|p| p.x).fold(f64::INFINITY, f64::min) - pad;
    let edge_y = outline().map(|p| p.y).fold(f64::INFINITY, f64::min) - pad;
    assert!(index.lanes_near(&Point::new(edge_x, 0.0)).contains(&0));
    assert!(index.lanes_near(&Point::new(0.0, edge_y)).contains(&0));
    for p in [
        Point::new(edge_x.next_down(), 0.0),
        Point::new(0.0, edge_y.next_down()),
        Point::new(-1e6, 0.0),
        Point::new(0.0, -1e6),
        // Past the far side in one coordinate only.
        Point::new(1e6, 40_000.0),
        Point::new(40_000.0, 1e6),
    ] {
        assert!(index.lanes_near(&p).is_empty(), "{p:?}");
    }
}

#[test]
fn prepared_routes_agree_with_direct_dijkstra() {
    let (map, goals) = crossroad();
    let pm = PreparedMap::new(map.clone(), &goals).unwrap();
    for l in 0..map.lanes.len() as u32 {
        for g in 0..goals.len() {
            let cached = pm.route(l, g);
            let direct = pm
                .goal_lanes(g)
                .iter()
                .filter_map(|&gl| shortest_route(&map, l, gl))
                .min_by(|a, b| a.length2d.total_cmp(&b.length2d));
            assert_eq!(cached.map(|c| &c.route), direct.as_ref(), "lane {l} goal {g}");
            if let Some(c) = cached {
                assert_eq!(*c.route.lanes.last().unwrap(), pm.goal_lanes(g)[0]);
            }
        }
    }
    // Unknown lane or goal: no route, no panic.
    assert!(pm.route(9999, 0).is_none());
    assert!(pm.route(0, 99).is_none());
}

/// `dist_along_route` by brute force: the route lane with the smallest |lateral| (the first in
/// route order on a tie), no pruning.
fn dist_along_brute(pm: &PreparedMap, gr: &grit_sumo::map::GoalRoute, p: &Point) -> f64 {
    let mut best = f64::INFINITY;
    let mut val = 0.0;
    for (k, &l) in gr.route.lanes.iter().enumerate() {
        let (s, lat, _) = grit_sumo::map::query::project_polyline(&pm.map.lanes[l as usize].centreline, p);
        if lat.abs() < best {
            best = lat.abs();
            val = gr.lane_offsets[k] + s;
        }
    }
    val
}

#[test]
fn dist_along_route_pruned_and_seeded_equal_brute_force() {
    // Every route of the roundabout and the marked crossroad (curved ring lanes, junction
    // lanes, lane changes), points on and beside every route lane and at its ends: the
    // bounding-box pruning and every seed (with its rival lists) give the brute-force value
    // bit for bit, and so does every seed on a shortened copy of a route (whose rival lists
    // no longer fit it: they are not used).
    let mut next = rng::uniform(0x2545_f491_4f6c_dd1du64);
    let mut checked = 0usize;
    for name in ["roundabout", "crossroad_marked"] {
        let sc = grit_sumo::scenario::Scenario::by_name(name).unwrap();
        let pm = grit_sumo::cosim::prepared_map(&sc).unwrap();
        for lane in 0..pm.map.lanes.len() as u32 {
            for g in 0..pm.num_goals() {
                let Some(gr) = pm.route(lane, g) else { continue };
                for &l in &gr.route.lanes {
                    let c = &pm.map.lanes[l as usize].centreline;
                    let len = *c.arc.last().unwrap();
                    for _ in 0..6 {
                        let s = (next() * 1.2 - 0.1) * len;
                        let base = point_at(c, s);
                        let h = heading_at(c, s.clamp(0.0, len));
                        let off = (next() - 0.5) * 2.0 * pm.map.lanes[l as usize].width;
                        let p = Point::new(base.x - off * h.sin(), base.y + off * h.cos());
                        let want = dist_along_brute(&pm, gr, &p);
                        assert_eq!(
                            pm.dist_along_route(gr, &p).to_bits(),
                            want.to_bits(),
                            "{name} lane {lane} goal {g}"
                        );
                        let proj = |l: u32| {
                            grit_sumo::map::query::project_polyline(&pm.map.lanes[l as usize].centreline, &p)
                        };
                        // Seeds past the route's end are ignored.
                        let n = gr.route.lanes.len();
                        for seed in (0..=n).chain([usize::MAX]) {
                            let got = pm.dist_along_route_seeded(gr, &p, Some(seed), proj);
                            assert_eq!(
                                got.to_bits(),
                                want.to_bits(),
                                "{name} lane {lane} goal {g} seed {seed}"
                            );
                            checked += 1;
                        }
                        // A copy without its last lane no longer fits its rival lists: every
                        // seed gives the brute-force value over the lanes left.
                        if n >= 2 && checked.is_multiple_of(4) {
                            let mut short = gr.clone();
                            short.route.lanes.pop();
                            let want = dist_along_brute(&pm, &short, &p);
                            for seed in 0..n {
                                let got = pm.dist_along_route_seeded(&short, &p, Some(seed), proj);
                                assert_eq!(
                                    got.to_bits(),
                                    want.to_bits(),
                                    "{name} lane {lane} goal {g} seed {seed}, shortened"
                                );
                            }
                        }
                    }
                }
            }
        }
    }
    assert!(checked > 1000, "only {checked} checks");
}

/// The prepared maps of the embedded scenarios, by name.
fn scenario_maps() -> Vec<(String, PreparedMap)> {
    [
        "t_junction",
        "crossroad_marked",
        "crossroad_unmarked",
        "roundabout",
    ]
    .into_iter()
    .map(|name| {
        let sc = grit_sumo::scenario::Scenario::by_name(name).unwrap();
        (name.to_string(), grit_sumo::cosim::prepared_map(&sc).unwrap())
    })
    .collect()
}

#[test]
fn candidate_lanes_reachable_count_and_start_candidates_equal_their_definitions() {
    // The candidate lanes equal the candidate test applied to every drivable lane. Poses on and beside every lane of every embedded scenario map and of the hand-built
    // maps, with headings along, across and against the lane: the reachable-goal count
    // (which tests only lanes that could add a goal) and the goals found from the start
    // candidates (lanes with a route only) equal those from every candidate lane.
    let mut next = rng::uniform(0x9e37_79b9_7f4a_7c15u64);
    let mut maps = scenario_maps();
    for (name, (map, goals)) in [
        ("hand t_junction", t_junction()),
        ("hand crossroad", crossroad()),
        ("hand two_lane_road", two_lane_road()),
    ] {
        maps.push((name.into(), PreparedMap::new(map, &goals).unwrap()));
    }
    let mut counts = [0usize; 4];
    for (name, pm) in &maps {
        for lane in &pm.map.lanes {
            let c = &lane.centreline;
            let len = *c.arc.last().unwrap();
            for i in 0..12 {
                let s = (next() * 1.2 - 0.1) * len;
                let base = point_at(c, s);
                let h = heading_at(c, s.clamp(0.0, len));
                let off = (next() - 0.5) * 3.0 * lane.width;
                let p = Point::new(base.x - off * h.sin(), base.y + off * h.cos());
                // Any heading, or one near the edge of the angle test.
                let dh = if i % 3 == 0 {
                    let eps = if next() < 0.5 { 0.02 } else { 1e-12 };
                    (PI / 4.0 + (next() - 0.5) * eps) * if next() < 0.5 { 1.0 } else { -1.0 }
                } else {
                    (next() - 0.5) * 2.0 * PI
                };
                let heading = wrap_angle(h + dh);
                let all = pm.candidate_lanes(&p, heading);
                // The candidate test on every drivable lane of the map, from the public
                // primitives (no index, no pruning).
                let mut brute: Vec<(u32, u64, u64)> = (0..pm.map.lanes.len() as u32)
                    .filter(|&l| pm.map.lanes[l as usize].drivable)
                    .filter_map(|l| {
                        let pr = project(&pm.map.lanes[l as usize].centreline, &p);
                        let d = pm.lane_distance(l, &p, &pr);
                        let a = wrap_angle(heading - pr.heading);
                        (d < grit_sumo::map::query::CANDIDATE_RADIUS
                            && a.abs() < grit_sumo::map::query::CANDIDATE_MAX_ANGLE)
                            .then_some((l, d.to_bits(), a.to_bits()))
                    })
                    .collect();
                brute.sort();
                let mut fast: Vec<(u32, u64, u64)> = all
                    .iter()
                    .map(|c| (c.lane, c.distance.to_bits(), c.angle.to_bits()))
                    .collect();
                fast.sort();
                assert_eq!(fast, brute, "{name} at {p:?} heading {heading}");
                let want = (0..pm.num_goals())
                    .filter(|&g| all.iter().any(|c| pm.route(c.lane, g).is_some()))
                    .count();
                assert_eq!(
                    pm.reachable_count(&p, heading),
                    want,
                    "{name} at {p:?} heading {heading}"
                );
                counts[want.min(3)] += 1;
                let st = state(p.x, p.y, heading);
                let got = reachable_goals(pm, &st, &st);
                let from_all = grit_sumo::goals::reachable_from_candidates(pm, &all, heading);
                assert_eq!(got, from_all, "{name} at {p:?} heading {heading}");
            }
        }
    }
    // The sample covers poses with no, one and several reachable goals.
    assert!(counts.iter().all(|&c| c > 20), "{counts:?}");
}

#[test]
fn lanes_containing_equals_the_containment_test_on_every_drivable_lane() {
    // Points on, beside and past every lane of the embedded scenario maps (junction lanes
    // overlap): the lanes found through the index are the drivable lanes that contain the
    // point, in lane order; the sample has points in no lane, in one and in several.
    let mut next = rng::uniform(0x6a09_e667_f3bc_c908u64);
    let mut sizes = [0usize; 3];
    for (name, pm) in scenario_maps() {
        for lane in &pm.map.lanes {
            let c = &lane.centreline;
            let len = *c.arc.last().unwrap();
            for _ in 0..4 {
                let s = (next() * 1.2 - 0.1) * len;
                let base = point_at(c, s);
                let h = heading_at(c, s.clamp(0.0, len));
                let off = (next() - 0.5) * 2.0 * lane.width;
                let p = Point::new(base.x - off * h.sin(), base.y + off * h.cos());
                let want: Vec<u32> = (0..pm.map.lanes.len() as u32)
                    .filter(|&l| pm.map.lanes[l as usize].drivable && pm.contains(l, &p))
                    .collect();
                assert_eq!(pm.lanes_containing(&p), want, "{name} at {p:?}");
                sizes[want.len().min(2)] += 1;
            }
        }
    }
    assert!(sizes.iter().all(|&c| c > 50), "{sizes:?}");
}

#[test]
fn candidates_end_strictly_at_the_radius_and_narrow_lanes_are_not_pruned_early() {
    // A 3 m wide lane at y = 0 and a 0.8 m wide one at y = 20, both east from x = 0 to 100,
    // with goals on them. From y = −4.5 the wide lane is exactly 4.5 − 1.5 = 3 m away, the
    // candidate radius: not a candidate (strictly nearer only); from y = −4.4, 2.9 m: one.
    // From y = 17.1 the narrow lane is 2.9 − 0.4 = 2.5 m away: a candidate, though its
    // centreline's box is 2.9 m away (the box test allows the radius plus half the width).
    let lanes = vec![
        lane("wide", straight((0.0, 0.0), (100.0, 0.0), 2), 3.0),
        lane("narrow", straight((0.0, 20.0), (100.0, 20.0), 2), 0.8),
    ];
    let goal = |name: &str, y: f64| grit_sumo::scenario::Goal {
        name: name.into(),
        x: 90.0,
        y,
        radius: None,
        types: vec![GoalType::StraightOn],
    };
    let pm = PreparedMap::new(
        finish(MapSource::SumoNet, lanes),
        &[goal("G0", 0.0), goal("G1", 20.0)],
    )
    .unwrap();
    for (y, want) in [(-4.5, None), (-4.4, Some((0, 2.9))), (17.1, Some((1, 2.5)))] {
        let p = Point::new(50.0, y);
        let c = pm.candidate_lanes(&p, 0.0);
        match want {
            None => assert!(c.is_empty(), "y {y}: {c:?}"),
            Some((lane, d)) => {
                assert_eq!(c.len(), 1, "y {y}: {c:?}");
                assert!(
                    c[0].lane == lane && close(c[0].distance, d, 1e-12),
                    "y {y}: {c:?}"
                );
            }
        }
        assert_eq!(pm.reachable_count(&p, 0.0), want.is_some() as usize, "y {y}");
    }
}

#[test]
fn a_goal_in_two_lanes_with_equally_long_routes_takes_the_first_lane() {
    // S (x 0 → 20) forks into X (to (40, 5)) and Y (to (40, −5)), equally long; the goal at
    // (21, 0) lies in both, just past the fork. The routes S → X and S → Y are equally long:
    // the first goal lane (X, by lane order) is kept.
    let mut lanes = vec![
        lane("S", straight((0.0, 0.0), (20.0, 0.0), 2), W),
        lane("X", straight((20.0, 0.0), (40.0, 5.0), 2), W),
        lane("Y", straight((20.0, 0.0), (40.0, -5.0), 2), W),
    ];
    link(&mut lanes, "S", "X");
    link(&mut lanes, "S", "Y");
    let goals = vec![goal("G0", 21.0, 0.0, &[GoalType::StraightOn])];
    let pm = PreparedMap::new(finish(MapSource::SumoNet, lanes), &goals).unwrap();
    let (s, x) = (idx(&pm.map, "S"), idx(&pm.map, "X"));
    let p = Point::new(21.0, 0.0);
    assert!(pm.contains(x, &p) && pm.contains(idx(&pm.map, "Y"), &p));
    let gr = pm.route(s, 0).expect("a route from S");
    assert_eq!(gr.route.lanes, vec![s, x]);
}

#[test]
fn seeded_dist_along_route_keeps_a_neighbour_exactly_one_width_away_as_a_rival() {
    // K (y = 0, x 0 → 50) and its left neighbour N (y = 3.2, x 10 → 60), lane change
    // allowed; the route from K to G0 on N changes lanes (both offsets 0). On their shared
    // edge at x = 30 both are 1.6 m away: the tie goes to K, the first in route order, so the
    // distance along the route is K's arc 30, not N's 20, also when the search starts from N
    // (K's box is exactly one lane width from N's).
    let mut lanes = vec![
        lane("K", straight((0.0, 0.0), (50.0, 0.0), 1), W),
        lane("N", straight((10.0, 3.2), (60.0, 3.2), 1), W),
    ];
    lanes[0].left = Some(grit_sumo::map::Neighbour {
        lane: 1,
        change_allowed: true,
    });
    lanes[1].right = Some(grit_sumo::map::Neighbour {
        lane: 0,
        change_allowed: true,
    });
    let goals = vec![goal("G0", 55.0, 3.2, &[GoalType::StraightOn])];
    let pm = PreparedMap::new(finish(MapSource::SumoNet, lanes), &goals).unwrap();
    let gr = pm.route(0, 0).expect("a route from K");
    assert_eq!(gr.route.lanes, vec![0, 1]);
    assert_eq!(gr.lane_offsets, vec![0.0, 0.0]);
    let p = Point::new(30.0, 1.6);
    assert_eq!(pm.dist_along_route(gr, &p), 30.0);
    for seed in [None, Some(0), Some(1)] {
        let d = pm.dist_along_route_seeded(gr, &p, seed, |l| {
            grit_sumo::map::query::project_polyline(&pm.map.lanes[l as usize].centreline, &p)
        });
        assert_eq!(d, 30.0, "seed {seed:?}");
    }
}

#[test]
fn several_goals_test_with_a_witness_lane_equals_the_count() {
    // Vehicles driving along the lanes of every embedded scenario map (consecutive poses, so
    // the witness lane of one step is tried at the next), with drifting headings, jumps, and
    // now and then a witness lane picked at random: the answer always equals
    // `reachable_count > 1`, whatever the witness.
    let mut next = rng::uniform(0x243f_6a88_85a3_08d3u64);
    let mut answers = [0usize; 2];
    let mut by_witness = 0usize;
    for (name, pm) in scenario_maps() {
        let n = pm.map.lanes.len();
        for lane in 0..n {
            let c = &pm.map.lanes[lane].centreline;
            let len = *c.arc.last().unwrap();
            let mut witness = None;
            let mut s = -2.0;
            while s < len + 2.0 {
                let base = point_at(c, s);
                let h = heading_at(c, s.clamp(0.0, len));
                let off = (next() - 0.5) * pm.map.lanes[lane].width;
                let p = Point::new(base.x - off * h.sin(), base.y + off * h.cos());
                let heading = wrap_angle(h + (next() - 0.5) * if next() < 0.9 { 0.5 } else { 2.0 * PI });
                if next() < 0.05 {
                    witness = Some((next() * n as f64) as u32);
                }
                let had = witness.is_some();
                let got = pm.several_goals_reachable(&p, heading, &mut witness);
                let want = pm.reachable_count(&p, heading) > 1;
                assert_eq!(got, want, "{name} lane {lane} at {p:?} heading {heading}");
                answers[got as usize] += 1;
                by_witness += (had && got) as usize;
                s += 0.3 + next() * if next() < 0.95 { 1.0 } else { 20.0 };
            }
        }
    }
    // Both answers occur often, and many yes answers came after a witness was set.
    assert!(answers.iter().all(|&a| a > 500), "{answers:?}");
    assert!(by_witness > 1000, "{by_witness}");
}

#[test]
fn reachable_goals_are_counted_right_with_63_64_and_65_goals() {
    // A chain of n 10 m lanes along y = 0, a goal in the middle of each: from a point 4 m into
    // lane k heading east (more than the candidate radius from the other lanes), the goals of
    // lanes k.. have routes (n − k of them). 64 goals fill the goal bit masks exactly; 65
    // take the count without them. The fast count, the several-goals test and the count from
    // the candidate lanes agree.
    for n in [63usize, 64, 65] {
        let mut lanes: Vec<_> = (0..n)
            .map(|k| {
                let x = 10.0 * k as f64;
                lane(&format!("L{k}"), straight((x, 0.0), (x + 10.0, 0.0), 1), W)
            })
            .collect();
        for k in 1..n {
            link(&mut lanes, &format!("L{}", k - 1), &format!("L{k}"));
        }
        let goals: Vec<_> = (0..n)
            .map(|k| {
                goal(
                    &format!("G{k}"),
                    10.0 * k as f64 + 5.0,
                    0.0,
                    &[GoalType::StraightOn],
                )
            })
            .collect();
        let pm = PreparedMap::new(finish(MapSource::SumoNet, lanes), &goals).unwrap();
        assert_eq!(pm.num_goals(), n);
        for k in [0, 1, n / 2, n - 2, n - 1] {
            let p = Point::new(10.0 * k as f64 + 4.0, 0.5);
            let cands = pm.candidate_lanes(&p, 0.0);
            let from_cands = (0..n)
                .filter(|&g| cands.iter().any(|c| pm.route(c.lane, g).is_some()))
                .count();
            assert_eq!(from_cands, n - k, "{n} goals, lane {k}");
            assert_eq!(pm.reachable_count(&p, 0.0), n - k, "{n} goals, lane {k}");
            let mut witness = None;
            assert_eq!(
                pm.several_goals_reachable(&p, 0.0, &mut witness),
                n - k > 1,
                "{n} goals, lane {k}"
            );
        }
    }
}

/// A straight lane: name, start and end point.
type StraightLane<'a> = (&'a str, (f64, f64), (f64, f64));

/// A hand map of straight lanes linked by `(from, to)` lane indices.
fn chain_map(lanes: &[StraightLane], links: &[(usize, usize)]) -> grit_sumo::map::LaneMap {
    let mut ls: Vec<_> = lanes
        .iter()
        .map(|&(name, a, b)| lane(name, straight(a, b, 2), W))
        .collect();
    for &(f, t) in links {
        ls[f].successors.push(t as u32);
    }
    finish(MapSource::SumoNet, ls)
}

#[test]
fn dijkstra_settles_lanes_in_cost_order() {
    // S (10 m) → P (10 m) → T (10 m) → U (10 m), and a detour S → Q (100 m) → T. Q is listed
    // after P, so a heap that does not pop the cheapest lane first settles Q, then T at cost
    // 55 + 55 = 110 and U from that. By hand: P = (10+10)/2 = 10, Q = (10+100)/2 = 55,
    // T = 10 + 10 = 20 (via P), U = 20 + 10 = 30.
    let map = chain_map(
        &[
            ("S", (0.0, 0.0), (10.0, 0.0)),
            ("P", (10.0, 0.0), (20.0, 0.0)),
            ("Q", (10.0, 8.0), (110.0, 8.0)),
            ("T", (20.0, 0.0), (30.0, 0.0)),
            ("U", (30.0, 0.0), (40.0, 0.0)),
        ],
        &[(0, 1), (0, 2), (1, 3), (2, 3), (3, 4)],
    );
    let r = shortest_route(&map, 0, 4).unwrap();
    assert_eq!(r.lanes, vec![0, 1, 3, 4]);
    assert_eq!(r.transitions, vec![Transition::Successor; 3]);
    assert!(close(r.cost, 30.0, 1e-12), "{}", r.cost);
    assert!(close(r.length2d, 40.0, 1e-12), "{}", r.length2d);
    let sp = grit_sumo::map::route::shortest_paths(&map, 0);
    for (l, want) in [(0, 0.0), (1, 10.0), (2, 55.0), (3, 20.0), (4, 30.0)] {
        assert!(close(sp.cost[l], want, 1e-12), "lane {l}: {}", sp.cost[l]);
    }
}

#[test]
fn equal_cost_routes_keep_the_lane_popped_first() {
    // S → X → T and S → Y → T, X and Y both 10 m: T costs 20 either way. S lists Y (index 2)
    // before X (index 1); the heap pops equal costs in increasing lane index, so X reaches T
    // first and keeps it (a later equal cost does not replace the predecessor).
    let map = chain_map(
        &[
            ("S", (0.0, 0.0), (10.0, 0.0)),
            ("X", (10.0, 0.0), (20.0, 0.0)),
            ("Y", (10.0, 6.0), (20.0, 6.0)),
            ("T", (20.0, 0.0), (30.0, 0.0)),
        ],
        &[(0, 2), (0, 1), (1, 3), (2, 3)],
    );
    let r = shortest_route(&map, 0, 3).unwrap();
    assert_eq!(r.lanes, vec![0, 1, 3]);
    assert!(close(r.cost, 20.0, 1e-12), "{}", r.cost);
}

#[test]
fn routes_from_or_to_an_unknown_lane_are_none() {
    let (map, _) = two_lane_road();
    let n = map.lanes.len() as u32;
    assert!(shortest_route(&map, n, 0).is_none());
    assert!(shortest_route(&map, 0, n).is_none());
    assert!(shortest_route(&map, n + 7, n).is_none());
    assert!(
        shortest_route(&map, 0, 1).is_none(),
        "A0 → A1 crosses a solid line"
    );
}

#[test]
fn lateral_neighbours_are_found_from_either_lane() {
    // Neighbour relations recorded on one lane only (a map `problems()` calls asymmetric, but
    // accepts): L0's left is L1 (L1 has no right), L2's right is L3 (L3 has no left). Each
    // pair is a lateral neighbour in both argument orders; other pairs are not.
    let mut ls = vec![
        lane("L0", straight((0.0, 0.0), (20.0, 0.0), 2), W),
        lane("L1", straight((0.0, 3.2), (20.0, 3.2), 2), W),
        lane("L2", straight((0.0, 20.0), (20.0, 20.0), 2), W),
        lane("L3", straight((0.0, 16.8), (20.0, 16.8), 2), W),
    ];
    let nb = |lane| {
        Some(grit_sumo::map::Neighbour {
            lane,
            change_allowed: true,
        })
    };
    ls[0].left = nb(1);
    ls[2].right = nb(3);
    let map = finish(MapSource::SumoNet, ls);
    use grit_sumo::map::route::is_lateral_neighbour;
    for (a, b) in [(0, 1), (1, 0), (2, 3), (3, 2)] {
        assert!(is_lateral_neighbour(&map, a, b), "{a} {b}");
    }
    for (a, b) in [(0, 2), (2, 0), (1, 3), (3, 1), (0, 3), (1, 2), (0, 0)] {
        assert!(!is_lateral_neighbour(&map, a, b), "{a} {b}");
    }
}

/// Two parallel 20 m lanes along +x, 3.2 m wide, centrelines at y = 0 and y = 2: their areas
/// overlap in the strip 0.4 ≤ y ≤ 1.6 (24 m², centroid (10, 1)). Conflicts from
/// [`LaneMap::new`] (the hand-map helper `finish` replaces them). Two-point centrelines and
/// borders: the smallest lanes that have an area polygon.
fn overlapping_pair(a_left: bool, b_right: bool) -> grit_sumo::map::LaneMap {
    let mut ls = vec![
        lane("A", straight((0.0, 0.0), (20.0, 0.0), 1), W),
        lane("B", straight((0.0, 2.0), (20.0, 2.0), 1), W),
    ];
    let nb = |lane| {
        Some(grit_sumo::map::Neighbour {
            lane,
            change_allowed: false,
        })
    };
    if a_left {
        ls[0].left = nb(1);
    }
    if b_right {
        ls[1].right = nb(0);
    }
    grit_sumo::map::LaneMap::new(MapSource::SumoNet, Default::default(), ls).unwrap()
}

#[test]
fn overlapping_lanes_conflict_unless_either_names_the_other_a_neighbour() {
    use grit_sumo::map::ConflictKind;
    let map = overlapping_pair(false, false);
    for (me, other) in [(0usize, 1u32), (1, 0)] {
        let cs = &map.conflicts[me];
        assert_eq!(cs.len(), 1, "lane {me}: {cs:?}");
        let c = &cs[0];
        assert_eq!((c.other, c.kind), (other, ConflictKind::Overlap));
        assert!(
            close(c.point.x, 10.0, 1e-9) && close(c.point.y, 1.0, 1e-9),
            "{:?}",
            c.point
        );
        assert!(
            close(c.s_self, 10.0, 1e-9) && close(c.s_other, 10.0, 1e-9),
            "{c:?}"
        );
    }
    // Lateral neighbours share a border: no overlap, whichever lane records the relation.
    for (a_left, b_right) in [(true, false), (false, true), (true, true)] {
        let map = overlapping_pair(a_left, b_right);
        assert!(
            map.conflicts.iter().all(|c| c.is_empty()),
            "{a_left} {b_right}: {:?}",
            map.conflicts
        );
    }
}

#[test]
fn a_lane_starting_on_another_centreline_crosses_it_there() {
    // "stub" starts at (5, 0), in the middle of "main" (0, 0) → (10, 0), and runs north: the
    // touch is an end point of one centreline only, so it is a crossing, at arc 5 on main and
    // 0 on stub. Both index orders (each lane's start is then the start of a segment of the
    // first or of the second centreline compared).
    use grit_sumo::map::ConflictKind;
    for stub_first in [false, true] {
        let main = lane("main", straight((0.0, 0.0), (10.0, 0.0), 2), W);
        let stub = lane("stub", straight((5.0, 0.0), (5.0, 10.0), 2), W);
        let (ls, m, s) = if stub_first {
            (vec![stub, main], 1usize, 0usize)
        } else {
            (vec![main, stub], 0, 1)
        };
        let map = grit_sumo::map::LaneMap::new(MapSource::SumoNet, Default::default(), ls).unwrap();
        for (me, other, s_self, s_other) in [(m, s, 5.0, 0.0), (s, m, 0.0, 5.0)] {
            let cs = &map.conflicts[me];
            assert_eq!(cs.len(), 1, "stub first {stub_first}, lane {me}: {cs:?}");
            let c = &cs[0];
            assert_eq!((c.other as usize, c.kind), (other, ConflictKind::Crossing));
            assert!(
                close(c.point.x, 5.0, 1e-12) && close(c.point.y, 0.0, 1e-12),
                "{:?}",
                c.point
            );
            assert!(
                close(c.s_self, s_self, 1e-12) && close(c.s_other, s_other, 1e-12),
                "{c:?}"
            );
        }
    }
}

#[test]
fn lateral_sign_on_lanes_away_from_the_origin() {
    // A1 runs east at y = 3.2, E_in0 west at y = 4.8: left is north on A1, south on E_in0.
    let (map, _) = two_lane_road();
    let a1 = &map.lanes[idx(&map, "A1") as usize].centreline;
    let p = project(a1, &Point::new(30.0, 3.0));
    assert!(close(p.s, 30.0, 1e-12) && close(p.lateral, -0.2, 1e-12), "{p:?}");
    let p = project(a1, &Point::new(30.0, 4.0));
    assert!(close(p.lateral, 0.8, 1e-12), "{p:?}");
    let (map, _) = t_junction();
    let e0 = &map.lanes[idx(&map, "E_in0") as usize].centreline;
    // E_in0 starts at x = 50: arc 20 at x = 30.
    let p = project(e0, &Point::new(30.0, 5.0));
    assert!(close(p.s, 20.0, 1e-12) && close(p.lateral, -0.2, 1e-12), "{p:?}");
    let p = project(e0, &Point::new(30.0, 3.8));
    assert!(close(p.lateral, 1.0, 1e-12), "{p:?}");
}

#[test]
fn a_point_abeam_the_first_vertex_is_not_before_the_lane() {
    // Exactly abeam A0's start (arc 0) is on the lane, not before it; a hair before is.
    let (map, goals) = two_lane_road();
    let pm = PreparedMap::new(map, &goals).unwrap();
    let a0 = idx(&pm.map, "A0");
    let p = Point::new(0.0, 1.0);
    let pr = pm.project(a0, &p);
    assert!(close(pr.s, 0.0, 0.0) && close(pr.lateral, 1.0, 1e-12), "{pr:?}");
    assert!(!pr.beyond_ends, "{pr:?}");
    assert!(pm.contains(a0, &p));
    assert_eq!(pm.lane_distance(a0, &p, &pr), 0.0);
    let q = Point::new(-1e-9, 1.0);
    let pr = pm.project(a0, &q);
    assert!(pr.beyond_ends && pr.s < 0.0, "{pr:?}");
    assert!(!pm.contains(a0, &q));
}

#[test]
fn sumo_lane_distance_is_the_distance_to_the_lane_rectangle() {
    // SUMO lanes along x from 0 to 20: 3.2 m wide at y = 0 (two points) and 0.8 m wide at
    // y = 10 (three). Beside the lane, |lateral| minus the half width; before the start or
    // past the end, the distance to the end rectangle (overshoot along the end segment,
    // lateral excess).
    let lanes = vec![
        lane("wide", straight((0.0, 0.0), (20.0, 0.0), 1), W),
        lane("narrow", straight((0.0, 10.0), (20.0, 10.0), 2), 0.8),
    ];
    let map = finish(MapSource::SumoNet, lanes);
    let goals = vec![goal("G", 15.0, 0.0, &[GoalType::StraightOn])];
    let pm = PreparedMap::new(map, &goals).unwrap();
    for (lane, x, y, want) in [
        (0, 10.0, 1.0, 0.0),  // inside
        (0, 10.0, -1.6, 0.0), // on the edge
        (0, 10.0, 4.1, 2.5),  // beside, left
        (0, 10.0, -2.1, 0.5), // beside, right
        (0, -2.0, 0.5, 2.0),  // before the start, within the width
        (0, 23.0, 5.6, 5.0),  // past the end and beside: a 3-4-5 triangle
        (1, 10.0, 10.3, 0.0), // inside the narrow lane
        (1, 10.0, 10.5, 0.1), // beside it: 0.5 − 0.4
        (1, 10.0, 9.0, 0.6),  // and on the right: 1.0 − 0.4
        (1, -3.0, 14.4, 5.0), // before its start and beside: 3-4-5 again
    ] {
        let p = Point::new(x, y);
        let d = pm.lane_distance(lane, &p, &pm.project(lane, &p));
        assert!(close(d, want, 1e-12), "lane {lane} at ({x}, {y}): {d}");
    }
}

#[test]
fn a_pose_with_a_non_finite_part_has_no_candidate_lanes() {
    // (30, 0) heading east is on A0 (and within 3 m of A1). With x, y or the heading NaN or
    // infinite, there is no candidate, no reachable goal, and not several.
    let (map, goals) = two_lane_road();
    let pm = PreparedMap::new(map, &goals).unwrap();
    let (x, y, h) = (30.0, 0.0, 0.0);
    assert_eq!(pm.candidate_lanes(&Point::new(x, y), h).len(), 2);
    assert_eq!(pm.reachable_count(&Point::new(x, y), h), 2);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for (x, y, h) in [(bad, y, h), (x, bad, h), (x, y, bad)] {
            let p = Point::new(x, y);
            assert!(pm.candidate_lanes(&p, h).is_empty(), "({x}, {y}) heading {h}");
            assert_eq!(pm.reachable_count(&p, h), 0, "({x}, {y}) heading {h}");
            let mut witness = Some(idx(&pm.map, "A0"));
            assert!(!pm.several_goals_reachable(&p, h, &mut witness));
            assert_eq!(witness, None);
        }
    }
}

#[test]
fn candidate_radius_is_strict_at_the_box_prune_margin() {
    // Below A0 (y = 0, half width 1.6), heading east: 2.9999995 m from the lane at y =
    // −4.5999995 (a candidate, though its centreline box is more than 3 + 1.6 − 10⁻⁶ m away),
    // 3.0000005 m at y = −4.6000005 (not). A1 (y = 3.2) is farther.
    let (map, goals) = two_lane_road();
    let pm = PreparedMap::new(map, &goals).unwrap();
    let a0 = idx(&pm.map, "A0");
    let c = pm.candidate_lanes(&Point::new(30.0, -4.5999995), 0.0);
    assert_eq!(c.iter().map(|c| c.lane).collect::<Vec<_>>(), vec![a0]);
    assert!(close(c[0].distance, 2.9999995, 1e-12), "{c:?}");
    assert!(pm.candidate_lanes(&Point::new(30.0, -4.6000005), 0.0).is_empty());
}

#[test]
fn lanelet2_lane_distance_is_the_distance_to_the_polygon() {
    // A Lanelet2 lane with two-point borders at y = ±1.5, x 0 → 20: from outside, the distance
    // to the nearest border segment or end cap (not to a vertex).
    let mut l = lane("L", straight((0.0, 0.0), (20.0, 0.0), 1), 3.0);
    l.left_border = vec![Point::new(0.0, 1.5), Point::new(20.0, 1.5)];
    l.right_border = vec![Point::new(0.0, -1.5), Point::new(20.0, -1.5)];
    let map = finish(MapSource::Lanelet2, vec![l]);
    let goals = vec![goal("G", 15.0, 0.0, &[GoalType::StraightOn])];
    let pm = PreparedMap::new(map, &goals).unwrap();
    for (x, y, want) in [
        (10.0, 4.0, 2.5),  // beside the left border
        (8.0, -2.0, 0.5),  // beside the right border
        (-2.0, 0.5, 2.0),  // before the start cap
        (23.0, -1.0, 3.0), // past the end cap
        (10.0, 1.0, 0.0),  // inside
        (23.0, 5.5, 5.0),  // beyond the corner (20, 1.5): a 3-4-5 triangle
    ] {
        let p = Point::new(x, y);
        let d = pm.lane_distance(0, &p, &pm.project(0, &p));
        assert!(close(d, want, 1e-12), "({x}, {y}): {d}");
    }
}

#[test]
fn a_lane_with_an_axis_parallel_segment_is_a_candidate_for_headings_along_it() {
    // "bend": 20 m east, then 20 m at 30° (to (20 + 10√3, 10)); and the same turned by 90°
    // (20 m north, then 20 m at 120°). On the first segment the lane heading is 0 (π/2), so a
    // heading of −0.7 rad from it (inside π/4, but 1.22 rad off the second segment) makes the
    // lane a candidate.
    let r3 = 3f64.sqrt();
    let turn = |(x, y): (f64, f64), quarter: bool| if quarter { (-y, x) } else { (x, y) };
    for quarter in [false, true] {
        let base = if quarter { PI / 2.0 } else { 0.0 };
        let pts = [(0.0, 0.0), (20.0, 0.0), (20.0 + 10.0 * r3, 10.0)]
            .map(|q| {
                let (x, y) = turn(q, quarter);
                Point::new(x, y)
            })
            .to_vec();
        let map = finish(MapSource::SumoNet, vec![lane("bend", pts, W)]);
        let (gx, gy) = turn((30.0, 10.0 / r3), quarter);
        let goals = vec![goal("G", gx, gy, &[GoalType::StraightOn])];
        let pm = PreparedMap::new(map, &goals).unwrap();
        let (px, py) = turn((10.0, 0.5), quarter);
        let p = Point::new(px, py);
        for dh in [-0.7, 0.7, 0.0] {
            let c = pm.candidate_lanes(&p, base + dh);
            assert_eq!(c.len(), 1, "quarter {quarter}, heading {dh}: {c:?}");
            assert!(close(c[0].angle, dh, 1e-12) && c[0].distance == 0.0, "{c:?}");
            assert!(close(c[0].projection.s, 10.0, 1e-12), "{c:?}");
        }
        assert!(pm.candidate_lanes(&p, base - 0.8).is_empty());
    }
}

#[test]
fn lanes_to_cross_keep_counting_after_a_yield_lane_with_one_successor() {
    // In → Y1 (yields) → Y2 → Out (goal), and X (from Xin, 20 m) crossing Y2 at (25, 0), 10 m
    // along X. Y2 has a single predecessor, so the crossed state set at Y1 holds there: X is a
    // lane to cross at 10 m, and Xin is watched at 10 + 20 = 30 m.
    let mut ls = vec![
        lane("In", straight((0.0, 0.0), (10.0, 0.0), 2), W),
        lane("Y1", straight((10.0, 0.0), (20.0, 0.0), 2), W),
        lane("Y2", straight((20.0, 0.0), (30.0, 0.0), 2), W),
        lane("Out", straight((30.0, 0.0), (40.0, 0.0), 2), W),
        lane("X", straight((25.0, -10.0), (25.0, 10.0), 2), W),
        lane("Xin", straight((25.0, -30.0), (25.0, -10.0), 2), W),
    ];
    for (f, t) in [(0, 1), (1, 2), (2, 3), (5, 4)] {
        ls[f].successors.push(t);
    }
    ls[1].yields = true;
    let map = finish(MapSource::SumoNet, ls);
    let goals = vec![goal("G", 35.0, 0.0, &[GoalType::StraightOn])];
    let pm = PreparedMap::new(map, &goals).unwrap();
    let gr = pm.route(0, 0).unwrap();
    assert_eq!(gr.route.lanes, vec![0, 1, 2, 3]);
    let got = |v: &[grit_sumo::map::OncomingLane]| v.iter().map(|w| (w.lane, w.offset)).collect::<Vec<_>>();
    assert_eq!(got(&gr.crossings), vec![(4, 10.0)]);
    assert_eq!(got(&gr.oncoming), vec![(4, 10.0), (5, 30.0)]);
}

#[test]
fn lanes_to_cross_and_watched_lanes_by_hand_at_a_fork_and_a_merge() {
    // A → J (yields) → M → E (goal), M a merge (its predecessors J and Q); A also forks into
    // J2 → C. Crossing J: X (30, 20) → (24, 14) → (24, −20), at arc 6√2 + 14; Y (30, 20) →
    // (30, −20), at arc 20 (both after Z, 20 m long); Q, merging with J into M, at its end
    // (20); P, a non-drivable lane, and C, which follows A, also cross J and are not lanes
    // to cross. W crosses M, where the merge ends the crossed part of the route (W has no
    // painted line), so it is not one either. Z is watched 20 m before the nearer of X and Y.
    let mut ls = vec![
        lane("A", straight((0.0, 0.0), (20.0, 0.0), 1), W),
        lane("J", straight((20.0, 0.0), (40.0, 0.0), 2), W),
        lane("M", straight((40.0, 0.0), (60.0, 0.0), 2), W),
        lane("E", straight((60.0, 0.0), (100.0, 0.0), 2), W),
        lane("Q", straight((40.0, -20.0), (40.0, 0.0), 2), W),
        lane("Z", straight((30.0, 40.0), (30.0, 20.0), 2), W),
        lane(
            "X",
            vec![
                Point::new(30.0, 20.0),
                Point::new(24.0, 14.0),
                Point::new(24.0, -20.0),
            ],
            W,
        ),
        lane("Y", straight((30.0, 20.0), (30.0, -20.0), 4), W),
        lane("W", straight((50.0, 20.0), (50.0, -20.0), 4), W),
        lane("P", straight((36.0, 10.0), (36.0, -10.0), 2), W),
        lane("J2", straight((20.0, 0.0), (40.0, 10.0), 2), W),
        lane("C", straight((40.0, 10.0), (30.0, -10.0), 2), W),
    ];
    ls[9].drivable = false;
    ls[1].yields = true;
    for (f, t) in [
        ("A", "J"),
        ("J", "M"),
        ("M", "E"),
        ("Q", "M"),
        ("Z", "X"),
        ("Z", "Y"),
        ("A", "J2"),
        ("J2", "C"),
    ] {
        link(&mut ls, f, t);
    }
    let map = finish(MapSource::SumoNet, ls);
    let goals = vec![goal("G", 90.0, 0.0, &[GoalType::StraightOn])];
    let pm = PreparedMap::new(map, &goals).unwrap();
    let l = |name: &str| idx(&pm.map, name);
    assert_eq!(pm.map.lanes[l("M") as usize].predecessors, vec![l("J"), l("Q")]);
    let mut following = vec![l("A"), l("J"), l("M"), l("E"), l("J2"), l("C")];
    following.sort_unstable();
    assert_eq!(pm.following(l("A")), following);
    let gr = pm.route(l("A"), 0).unwrap();
    assert_eq!(gr.route.lanes, vec![l("A"), l("J"), l("M"), l("E")]);
    let got = |v: &[grit_sumo::map::OncomingLane]| v.iter().map(|w| (w.lane, w.offset)).collect::<Vec<_>>();
    let x_arc = 6.0 * 2f64.sqrt() + 14.0;
    let want = vec![(l("Q"), 20.0), (l("X"), x_arc), (l("Y"), 20.0)];
    let crossings = got(&gr.crossings);
    assert_eq!(crossings.len(), want.len(), "{crossings:?}");
    for (g, w) in crossings.iter().zip(&want) {
        assert!(g.0 == w.0 && close(g.1, w.1, 1e-9), "{crossings:?}");
    }
    let want = vec![(l("Q"), 20.0), (l("Z"), 40.0), (l("X"), x_arc), (l("Y"), 20.0)];
    let watched = got(&gr.oncoming);
    assert_eq!(watched.len(), want.len(), "{watched:?}");
    for (g, w) in watched.iter().zip(&want) {
        assert!(g.0 == w.0 && close(g.1, w.1, 1e-9), "{watched:?}");
    }
}

#[test]
fn project_if_contained_gives_the_projection_with_the_lane_heading() {
    // A0 runs east (heading 0) at y = 0, E_in0 west (heading π) at y = 4.8; both 3.2 m wide.
    let (map, goals) = two_lane_road();
    let pm = PreparedMap::new(map, &goals).unwrap();
    let a0 = idx(&pm.map, "A0");
    let pr = pm.project_if_contained(a0, &Point::new(30.0, 1.0)).unwrap();
    assert!(
        close(pr.s, 30.0, 1e-12) && close(pr.lateral, 1.0, 1e-12),
        "{pr:?}"
    );
    assert!(close(pr.heading, 0.0, 1e-12) && !pr.beyond_ends, "{pr:?}");
    assert!(pm.project_if_contained(a0, &Point::new(30.0, 2.0)).is_none());
    // On the shared edge of A0 (y = 0) and A1 (y = 3.2): |lateral| = W/2 = 1.6 exactly, which
    // both contain (≤), 1.6 m from both centrelines' boxes (the box prune keeps it).
    let edge = Point::new(30.0, 1.6);
    for (name, lateral) in [("A0", 1.6), ("A1", -1.6)] {
        let l = idx(&pm.map, name);
        assert!(pm.contains(l, &edge), "{name}");
        let pr = pm
            .project_if_contained(l, &edge)
            .unwrap_or_else(|| panic!("{name}"));
        assert_eq!(pr.lateral, lateral, "{name}");
    }
    let (map, goals) = t_junction();
    let pm = PreparedMap::new(map, &goals).unwrap();
    let e0 = idx(&pm.map, "E_in0");
    let pr = pm.project_if_contained(e0, &Point::new(30.0, 5.0)).unwrap();
    assert!(
        close(pr.s, 20.0, 1e-12) && close(pr.lateral, -0.2, 1e-12),
        "{pr:?}"
    );
    assert!(close(pr.heading.abs(), PI, 1e-12), "{pr:?}");
}

#[test]
fn seeded_dist_along_route_looks_at_the_next_lane_at_negative_coordinates() {
    // K runs east from (−50, 0) to (−5, 0), then J north-west from (−5, 0) to (−25, 20). The
    // point (−4.5, 1) lies past K's end, √1.25 = 1.118 m from it (within K's half width), but
    // 30 / √800 = 1.061 m from J, 0.5 / √2 m along it: dist_along = 45 + √2 / 4 whichever
    // lane the search starts from.
    let mut ls = vec![
        lane("K", straight((-50.0, 0.0), (-5.0, 0.0), 4), W),
        lane("J", straight((-5.0, 0.0), (-25.0, 20.0), 4), W),
    ];
    ls[0].successors.push(1);
    let map = finish(MapSource::SumoNet, ls);
    let goals = vec![goal("G", -15.0, 10.0, &[GoalType::TurnLeft])];
    let pm = PreparedMap::new(map, &goals).unwrap();
    let gr = pm.route(0, 0).unwrap();
    assert_eq!(gr.route.lanes, vec![0, 1]);
    assert_eq!(gr.lane_offsets, vec![0.0, 45.0]);
    let p = Point::new(-4.5, 1.0);
    let want = 45.0 + 2f64.sqrt() / 4.0;
    assert!(close(pm.dist_along_route(gr, &p), want, 1e-12));
    for seed in [None, Some(0), Some(1)] {
        let d = pm.dist_along_route_seeded(gr, &p, seed, |l| {
            grit_sumo::map::query::project_polyline(&pm.map.lanes[l as usize].centreline, &p)
        });
        assert!(close(d, want, 1e-12), "seed {seed:?}: {d}");
    }
}
