//! Specified edge behaviours (reference-grit.md §2.1, §4, §6) that no other test pins down:
//! the `len(prefix) > 10` inclusion boundary, exclusion of a track whose true goal is not
//! reachable from its first state, goal-detection ties, the 100 m limits of the oncoming
//! feature, the multi-goal prefix against an independent count, and route choice (closest
//! start candidate, then the goal lane with the smallest `length2d`).

#[path = "support/handmaps.rs"]
mod handmaps;
#[path = "support/rng.rs"]
mod rng;

use grit_sumo::data::{AgentClass, AgentState, Recording, Track};
use grit_sumo::dataset::{build_dataset, label_track, multi_goal_prefix, trajectory_rows, MIN_PREFIX};
use grit_sumo::features::{FeatureExtractor, FrameAgent, FrameView, DEFAULT_DIST, DEFAULT_SPEED};
use grit_sumo::goals::reachable_goals;
use grit_sumo::map::route::shortest_route;
use grit_sumo::map::{LaneIdx, MapSource, Marking, Neighbour, Point, PreparedMap};
use grit_sumo::scenario::{Goal, GoalType, Scenario};
use handmaps::*;
use std::f64::consts::PI;

const CORRECT: usize = 1;
const OD: usize = 7;
const OS: usize = 8;

fn st(frame: u32, x: f64, y: f64, heading: f64, v: f64) -> AgentState {
    moving_state(frame, x, y, heading, v)
}

/// Poses `(x, y, heading)` as consecutive frames from `f0`.
fn states(f0: u32, poses: &[(f64, f64, f64)]) -> Vec<AgentState> {
    poses
        .iter()
        .enumerate()
        .map(|(k, &(x, y, h))| st(f0 + k as u32, x, y, h, 8.0))
        .collect()
}

fn goal(name: &str, x: f64, y: f64) -> Goal {
    Goal {
        name: name.into(),
        x,
        y,
        radius: None,
        types: vec![GoalType::StraightOn, GoalType::TurnLeft, GoalType::TurnRight],
    }
}

fn scenario_with(goals: Vec<Goal>) -> Scenario {
    hand_scenario("spec_edges", goals)
}

/// The hand-made T-junction (`handmaps::t_junction`) as a scenario and prepared map.
fn t_scenario() -> (Scenario, PreparedMap) {
    let (map, goals) = t_junction();
    let pm = PreparedMap::new(map, &goals).unwrap();
    (scenario_with(goals), pm)
}

fn track(id: u32, states: Vec<AgentState>) -> Track {
    hand_track(id, AgentClass::Car, states)
}

fn recording(tracks: Vec<Track>) -> Recording {
    hand_recording(3, tracks)
}

// Poses on the T-junction. From W_in (eastbound, y = −1.6) G0 (east) and G1 (south) are
// reachable; from E_out only G0; from S_out only G1; from E_in0 (westbound, y = 4.8) G1 (by
// the lane change to the turn lane) and G2, not G0 (a U-turn).
fn on_w_in(k: usize) -> (f64, f64, f64) {
    (-30.0 + 0.5 * k as f64, -1.6, 0.0)
}
/// E_out from x = 30 in 1 m steps: G0 (40, −1.6) is first within 1.5 m at x = 39 (k = 9).
fn on_e_out(k: usize) -> (f64, f64, f64) {
    (30.0 + k as f64, -1.6, 0.0)
}
/// S_out from y = −30 in 1 m steps southwards: G1 (−1.6, −40) first within 1.5 m at k = 9.
fn on_s_out(k: usize) -> (f64, f64, f64) {
    (-1.6, -30.0 - k as f64, -PI / 2.0)
}
const ON_E_IN0: (f64, f64, f64) = (30.0, 4.8, PI);

#[test]
fn dataset_includes_a_prefix_of_11_and_excludes_a_prefix_of_10() {
    let (sc, pm) = t_scenario();
    assert_eq!(MIN_PREFIX, 10);
    // `n` states on W_in (two goals each), then E_out (one goal) until G0 is reached: the
    // multi-goal prefix is exactly `n` states long.
    let drive = |n: usize| -> Vec<AgentState> {
        let poses: Vec<_> = (0..n).map(on_w_in).chain((0..11).map(on_e_out)).collect();
        states(100, &poses)
    };
    for n in [10, 11, 12] {
        let s = drive(n);
        let lab = label_track(&sc, &s).unwrap();
        assert_eq!((lab.true_goal, lab.goal_index), (0, n + 9));
        assert_eq!(
            multi_goal_prefix(&pm, &s[..lab.trimmed_len]),
            n,
            "precondition, n = {n}"
        );
    }
    let rec = recording(vec![
        track(10, drive(10)),
        track(11, drive(11)),
        track(12, drive(12)),
    ]);
    // Prefix 10 (not > 10): no rows. An off-by-one (`>= 10`) would give 11 samples × 2 goals.
    assert!(trajectory_rows(&sc, &pm, &rec, &rec.tracks[0]).is_empty());
    // Prefix 11: included; step (11 − 1) / 10 = 1, so the samples are the 11 prefix states
    // (frames 100..=110), each with G0 and G1 reachable: 22 rows. `> 11` would drop it.
    let rows = trajectory_rows(&sc, &pm, &rec, &rec.tracks[1]);
    assert_eq!(rows.len(), 22);
    let frames: Vec<u32> = rows.iter().step_by(2).map(|r| r.frame_id).collect();
    assert_eq!(frames, (100..=110).collect::<Vec<u32>>());
    assert!(rows.iter().all(|r| r.true_goal == 0 && r.agent_id == 11));
    // The whole build agrees: tracks 11 and 12 only.
    let all = build_dataset(&sc, &pm, std::slice::from_ref(&rec)).unwrap();
    let mut ids: Vec<u32> = all.iter().map(|r| r.agent_id).collect();
    ids.dedup();
    assert_eq!(ids, vec![11, 12]);
    assert_eq!(all.len(), 44);
}

#[test]
fn dataset_excludes_a_track_whose_true_goal_is_unreachable_from_its_first_state() {
    let (sc, pm) = t_scenario();
    // First state on E_in0 (goals G1, G2: G0 is not reachable), then 14 states on W_in
    // (G0, G1): the prefix is 15 > 10 states long and G0 is reachable from state 1 on. The
    // track ends at G0, so G0 is the true goal: excluded, because only the first state counts.
    let first_e_in0 = |tail: &dyn Fn(usize) -> (f64, f64, f64)| -> Vec<AgentState> {
        let poses: Vec<_> = std::iter::once(ON_E_IN0)
            .chain((1..15).map(on_w_in))
            .chain((0..11).map(tail))
            .collect();
        states(0, &poses)
    };
    let to_g0 = first_e_in0(&on_e_out);
    let first_goals: Vec<usize> = reachable_goals(&pm, &to_g0[0], &to_g0[0])
        .iter()
        .map(|g| g.goal)
        .collect();
    assert_eq!(first_goals, vec![1, 2], "precondition: G0 unreachable at t = 0");
    assert!(reachable_goals(&pm, &to_g0[1], &to_g0[0])
        .iter()
        .any(|g| g.goal == 0));
    assert_eq!(label_track(&sc, &to_g0).unwrap().true_goal, 0);
    assert_eq!(multi_goal_prefix(&pm, &to_g0), 15);
    // Controls. (a) The same first state, true goal G1 (reachable from it): included, 11
    // samples × 2 goals. (b) True goal G0 with a first state on W_in instead: included.
    let to_g1 = first_e_in0(&on_s_out);
    assert_eq!(label_track(&sc, &to_g1).unwrap().true_goal, 1);
    assert_eq!(multi_goal_prefix(&pm, &to_g1), 15);
    let mut from_w_in = to_g0.clone();
    let (x, y, h) = on_w_in(0);
    from_w_in[0] = st(0, x, y, h, 8.0);
    let rec = recording(vec![track(1, to_g0), track(2, to_g1), track(3, from_w_in)]);
    assert!(trajectory_rows(&sc, &pm, &rec, &rec.tracks[0]).is_empty());
    let rows_g1 = trajectory_rows(&sc, &pm, &rec, &rec.tracks[1]);
    assert_eq!(rows_g1.len(), 22);
    assert!(rows_g1.iter().all(|r| r.true_goal == 1));
    assert_eq!(trajectory_rows(&sc, &pm, &rec, &rec.tracks[2]).len(), 22);
}

#[test]
fn goal_detection_breaks_same_frame_ties_by_the_higher_index_otherwise_last_reached() {
    let along_x = |xs: &[f64]| -> Vec<AgentState> {
        let poses: Vec<_> = xs.iter().map(|&x| (x, 0.0, 0.0)).collect();
        states(50, &poses)
    };
    let lab = |goals: Vec<Goal>, xs: &[f64]| {
        let l = label_track(&scenario_with(goals), &along_x(xs)).unwrap();
        (l.true_goal, l.goal_index, l.trimmed_len)
    };
    let xs = [-10.0, -5.0, 0.2, 5.0, 10.0];
    // x = 0.2 (index 2) is the first state within 1.5 m of both (0, 0) (0.2 m) and (1.2, 0)
    // (1.0 m): the higher index wins whichever goal is nearer.
    let near_first = vec![goal("G0", 0.0, 0.0), goal("G1", 1.2, 0.0), goal("G2", 60.0, 0.0)];
    assert_eq!(lab(near_first, &xs), (1, 2, 3));
    let near_second = vec![goal("G0", 1.2, 0.0), goal("G1", 0.0, 0.0), goal("G2", 60.0, 0.0)];
    assert_eq!(lab(near_second, &xs), (1, 2, 3));
    // A tie after another goal was reached: still the tie's higher index, at the tie's frame.
    let tie_later = vec![goal("G0", 0.0, 0.0), goal("G1", 1.2, 0.0), goal("G2", -10.0, 0.0)];
    assert_eq!(lab(tie_later, &xs), (1, 2, 3));
    // No tie: the goal reached last, even with a lower index (G2 at 0, G1 at 2, G0 at 4).
    let line = vec![goal("G0", 0.0, 0.0), goal("G1", 20.0, 0.0), goal("G2", 40.0, 0.0)];
    assert_eq!(lab(line.clone(), &[40.0, 30.0, 20.0, 10.0, 0.0]), (0, 4, 5));
    // Each goal counts at its first reach: driving back over G1 and G0 does not make them last.
    assert_eq!(lab(line, &[0.0, 20.0, 40.0, 20.0, 0.0]), (2, 2, 3));
}

/// A crossroad for the oncoming limits. Ego road northbound: `A` (0, −50)→(0, −5), junction
/// lane `J` (0, −5)→(0, 5) (yields), `B` (0, 5)→(0, 50) with goal G0 at (0, 40). Crossing road
/// eastbound along y = 0: `P0` (100 m) → `P1` (`p1_len` m, ending at x = −20) → `X`
/// (−20, 0)→(20, 0) → `Q` (20, 0)→(60, 0) with goal G1 at (50, 0). `J` crosses `X` at
/// (0, 0), 20 m along `X`, so `P1` is watched with offset 20 + `p1_len`.
fn oncoming_map(p1_len: f64) -> PreparedMap {
    let x1 = -20.0 - p1_len;
    let mut lanes = vec![
        lane("A", straight((0.0, -50.0), (0.0, -5.0), 5), W),
        lane("J", straight((0.0, -5.0), (0.0, 5.0), 2), W),
        lane("B", straight((0.0, 5.0), (0.0, 50.0), 5), W),
        lane("P0", straight((x1 - 100.0, 0.0), (x1, 0.0), 4), W),
        lane("P1", straight((x1, 0.0), (-20.0, 0.0), 4), W),
        lane("X", straight((-20.0, 0.0), (20.0, 0.0), 4), W),
        lane("Q", straight((20.0, 0.0), (60.0, 0.0), 4), W),
    ];
    for (f, t) in [(0, 1), (1, 2), (3, 4), (4, 5), (5, 6)] {
        lanes[f].successors.push(t as LaneIdx);
    }
    let j = &mut lanes[1];
    j.yields = true;
    j.in_junction = true;
    j.left_marking = Marking::Virtual;
    j.right_marking = Marking::Virtual;
    let map = finish(MapSource::SumoNet, lanes);
    PreparedMap::new(map, &[goal("G0", 0.0, 40.0), goal("G1", 50.0, 0.0)]).unwrap()
}

#[test]
fn oncoming_vehicle_counts_only_below_100_m_and_watching_stops_at_100_m() {
    let ego = st(0, 0.0, -30.0, PI / 2.0, 3.0);
    let oncoming_of = |pm: &PreparedMap, other: AgentState| {
        let fx = FeatureExtractor::new(pm);
        let frame = FrameView::new(
            pm,
            [(1, ego), (2, other)].map(|(id, state)| FrameAgent {
                id,
                class: AgentClass::Car,
                state,
            }),
        );
        let f = fx.features(1, &ego, &ego, &frame, 0).unwrap().0;
        (f[OD], f[OS])
    };
    let east = |x: f64| st(0, x, 0.0, 0.0, 7.0);

    // P1 80 m long: its offset is 20 + 80 = 100 exactly.
    let pm = oncoming_map(80.0);
    let (p0, p1, x) = (idx(&pm.map, "P0"), idx(&pm.map, "P1"), idx(&pm.map, "X"));
    let gr = pm.route(idx(&pm.map, "A"), 0).unwrap();
    let watched: Vec<(LaneIdx, f64)> = gr.oncoming.iter().map(|w| (w.lane, w.offset)).collect();
    // X at 20 (< 100: recurse), P1 at 100 (not < 100: stop), P0 not watched (it would be at
    // 200 with `<=`).
    assert_eq!(watched, vec![(p1, 100.0), (x, 20.0)]);
    assert!(!watched.iter().any(|w| w.0 == p0));
    // On P1 at its start (x = −100): d = 100 − 0 = 100, not < 100: the defaults stay
    // (`d <= 100` would report 100 m at 7 m/s).
    assert_eq!(oncoming_of(&pm, east(-100.0)), (DEFAULT_DIST, DEFAULT_SPEED));
    // Half a metre further on: d = 99.5, counted.
    let (d, v) = oncoming_of(&pm, east(-99.5));
    assert!((d - 99.5).abs() < 1e-9, "{d}");
    assert_eq!(v, 7.0);
    // Far upstream on P0: not seen.
    assert_eq!(oncoming_of(&pm, east(-150.0)), (DEFAULT_DIST, DEFAULT_SPEED));

    // P1 79 m long: offset 99 < 100, so the search goes on into P0 (offset 99 + 100 = 199,
    // where it stops). A car near P0's end (x = −99.5, before P1 starts at −99) is at
    // d = 199 − 99.5 = 99.5: seen only through P0. Stopping one lane early (pushing a
    // predecessor only when its own offset is < 100) would miss it.
    let pm = oncoming_map(79.0);
    let (p0, p1, x) = (idx(&pm.map, "P0"), idx(&pm.map, "P1"), idx(&pm.map, "X"));
    let gr = pm.route(idx(&pm.map, "A"), 0).unwrap();
    let watched: Vec<(LaneIdx, f64)> = gr.oncoming.iter().map(|w| (w.lane, w.offset)).collect();
    assert_eq!(watched, vec![(p0, 199.0), (p1, 99.0), (x, 20.0)]);
    assert!(!pm.contains(p1, &Point::new(-99.5, 0.0)));
    let (d, v) = oncoming_of(&pm, east(-99.5));
    assert!((d - 99.5).abs() < 1e-9, "{d}");
    assert_eq!(v, 7.0);
    // The strict limit on P0 too: at x = −100 (P0 arc 99, before P1) d = 199 − 99 = 100.
    assert!(!pm.contains(p1, &Point::new(-100.0, 0.0)));
    assert_eq!(oncoming_of(&pm, east(-100.0)), (DEFAULT_DIST, DEFAULT_SPEED));
}

/// The multi-goal prefix from first principles: leading states with more than one goal in
/// `goals::reachable_goals` (candidate lanes, then a route per goal), not the map's counter.
fn oracle_prefix(pm: &PreparedMap, s: &[AgentState]) -> usize {
    s.iter()
        .take_while(|s| reachable_goals(pm, s, s).len() > 1)
        .count()
}

#[test]
fn multi_goal_prefix_equals_an_independent_count_from_reachable_goals() {
    let (_, pm) = t_scenario();
    let check = |s: &[AgentState], want: Option<usize>| {
        let got = multi_goal_prefix(&pm, s);
        assert_eq!(got, oracle_prefix(&pm, s));
        if let Some(w) = want {
            assert_eq!(got, w);
        }
    };
    // Hand-made trajectories with known answers.
    let w: Vec<_> = (0..8).map(on_w_in).collect();
    // All on W_in: the whole trajectory.
    check(&states(0, &w), Some(8));
    // Two goals, two goals, then one (E_out), then two again: the prefix stops at the first
    // single-goal state (counting every multi-goal state would give 7).
    let dip: Vec<_> = w[..3]
        .iter()
        .copied()
        .chain([on_e_out(0)])
        .chain(w[3..7].iter().copied())
        .collect();
    check(&states(0, &dip), Some(3));
    // Starting with one goal (S_out): empty.
    check(&states(0, &[on_s_out(0), on_w_in(0)]), Some(0));
    // Off every lane (no candidate): empty.
    check(&states(0, &[(30.0, -30.0, 0.0), on_w_in(0)]), Some(0));
    // Continuous drives: east through the junction, the right turn, the left turn from E_in1.
    let east: Vec<_> = (0..180).map(|k| (-45.0 + 0.5 * k as f64, -1.6, 0.0)).collect();
    let s = states(0, &east);
    let n = multi_goal_prefix(&pm, &s);
    assert!(n > 10 && n < s.len(), "{n}");
    check(&s, None);
    let right: Vec<_> = (0..=40)
        .map(|k| {
            let a = PI / 2.0 - (PI / 2.0) * k as f64 / 40.0;
            (-6.0 + 4.4 * a.cos(), -6.0 + 4.4 * a.sin(), a - PI / 2.0)
        })
        .collect();
    check(&states(0, &right), None);
    let left: Vec<_> = (0..60)
        .map(|k| (45.0 - 0.7 * k as f64, 1.6, PI + 0.01 * k as f64))
        .collect();
    check(&states(0, &left), None);
    // Single poses all over the map, many near the candidate limits (3 m, |angle| π/4): the
    // prefix of a one-state trajectory is 1 exactly when that state has several goals.
    let mut next = rng::uniform(0x5bec_ed65_u64);
    let (mut several, mut not) = (0, 0);
    for i in 0..4000 {
        let (x, y, h) = if i % 2 == 0 {
            (
                100.0 * next() - 50.0,
                100.0 * next() - 50.0,
                2.0 * PI * next() - PI,
            )
        } else {
            // Near a lane: up to 5 m beside its centreline, heading within ±(π/4 ± 0.1).
            let l = &pm.map.lanes[(next() * pm.map.lanes.len() as f64) as usize];
            let s = next() * l.length();
            let c = grit_sumo::map::query::point_at(&l.centreline, s);
            let lh = grit_sumo::map::query::heading_at(&l.centreline, s);
            let off = 10.0 * next() - 5.0;
            let dh = (if next() < 0.5 { 1.0 } else { -1.0 }) * (PI / 4.0 + 0.2 * next() - 0.1);
            (c.x - off * lh.sin(), c.y + off * lh.cos(), lh + dh)
        };
        let one = [st(0, x, y, h, 5.0)];
        let want = usize::from(reachable_goals(&pm, &one[0], &one[0]).len() > 1);
        assert_eq!(multi_goal_prefix(&pm, &one), want, "pose ({x}, {y}, {h})");
        if want == 1 {
            several += 1;
        } else {
            not += 1;
        }
    }
    assert!(several > 500 && not > 500, "{several} / {not}");
}

/// Route choice map (goal G0 at (200, 0)). Start lane `S` (80, 0)→(90, 0) with its left
/// neighbour `N` (80, 3.2)→(90, 3.2) (dashed: lane change allowed). Both goal lanes contain
/// G0: `Ga` (index 0, after `S`) dips to y = −25 and is about 126.3 m long; `Gb` (after `N`)
/// is about 115.0 m. From `S`: to `Ga` length2d 10 + 126.3 = 136.3, cost (10 + 126.3) / 2 =
/// 68.2; to `Gb` via the lane change length2d 10 + 10 + 115.0 = 135.0, cost 10 + (10 + 115.0)
/// / 2 = 72.5. So the smallest length2d (Gb) differs from both the cheapest route and the
/// first goal lane (Ga).
fn route_choice_map() -> PreparedMap {
    let pts = |v: &[(f64, f64)]| v.iter().map(|&(x, y)| Point::new(x, y)).collect::<Vec<_>>();
    let mut lanes = vec![
        lane(
            "Ga",
            pts(&[(90.0, 0.0), (140.0, -25.0), (195.0, 0.0), (205.0, 0.0)]),
            W,
        ),
        lane("S", straight((80.0, 0.0), (90.0, 0.0), 2), W),
        lane("N", straight((80.0, 3.2), (90.0, 3.2), 2), W),
        lane("Gb", pts(&[(90.0, 3.2), (195.0, 0.5), (205.0, 0.5)]), W),
    ];
    lanes[1].successors.push(0);
    lanes[2].successors.push(3);
    lanes[1].left = Some(Neighbour {
        lane: 2,
        change_allowed: true,
    });
    lanes[2].right = Some(Neighbour {
        lane: 1,
        change_allowed: true,
    });
    lanes[1].left_marking = Marking::Dashed;
    lanes[2].right_marking = Marking::Dashed;
    let map = finish(MapSource::SumoNet, lanes);
    PreparedMap::new(map, &[goal("G0", 200.0, 0.0)]).unwrap()
}

#[test]
fn route_to_a_goal_takes_the_goal_lane_with_the_smallest_length2d() {
    let pm = route_choice_map();
    let (ga, s, n, gb) = (0, 1, 2, 3);
    assert_eq!(pm.goal_lanes(0), &[ga, gb]);
    let to_a = shortest_route(&pm.map, s, ga).unwrap();
    let to_b = shortest_route(&pm.map, s, gb).unwrap();
    assert_eq!(to_b.lanes, vec![s, n, gb]);
    // Preconditions: Gb wins on length2d only; Ga is cheaper and listed first.
    assert!(
        to_b.length2d < to_a.length2d,
        "{} vs {}",
        to_b.length2d,
        to_a.length2d
    );
    assert!(to_a.cost < to_b.cost, "{} vs {}", to_a.cost, to_b.cost);
    let gr = pm.route(s, 0).unwrap();
    assert_eq!(gr.route.lanes, vec![s, n, gb]);
    assert_eq!(gr.route.length2d, to_b.length2d);
    assert!(!gr.in_correct_lane);
}

#[test]
fn start_lane_is_the_closest_candidate_not_the_one_with_the_shortest_route() {
    let pm = route_choice_map();
    let (s, n, gb) = (1, 2, 3);
    let fx = FeatureExtractor::new(&pm);
    let frame = FrameView::new(&pm, []);
    // On S's centreline: S (distance 0) and N (distance 3.2 − 1.6 = 1.6) are candidates.
    // From N the route is shorter (N → Gb: 125.0 < 135.0 from S), but S is closer: start S,
    // route S → N → Gb, not in the correct lane.
    let ego = st(0, 85.0, 0.0, 0.0, 5.0);
    let cands: Vec<LaneIdx> = pm
        .candidate_lanes(&Point::new(85.0, 0.0), 0.0)
        .iter()
        .map(|c| c.lane)
        .collect();
    assert_eq!(cands, vec![s, n]);
    assert!(pm.route(n, 0).unwrap().route.length2d < pm.route(s, 0).unwrap().route.length2d);
    let g = reachable_goals(&pm, &ego, &ego);
    assert_eq!((g.len(), g[0].start_lane), (1, s));
    assert_eq!(fx.features(1, &ego, &ego, &frame, 0).unwrap().0[CORRECT], 0.0);
    // 1.7 m to the left: inside N (1.5 m from its centre), 0.1 m outside S: start N, route
    // N → Gb, in the correct lane.
    let ego = st(0, 85.0, 1.7, 0.0, 5.0);
    let g = reachable_goals(&pm, &ego, &ego);
    assert_eq!(g[0].start_lane, n);
    assert_eq!(pm.route(n, 0).unwrap().route.lanes, vec![n, gb]);
    assert_eq!(fx.features(1, &ego, &ego, &frame, 0).unwrap().0[CORRECT], 1.0);
}
