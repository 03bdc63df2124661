//! The nine GRIT features, computed per (vehicle, time, goal) along that goal's route
//! (reference-grit.md §2, "fixed" mode).
//!
//! | # | feature | definition here |
//! |---|---|---|
//! | 0 | `path_to_goal_length` | [`crate::map::GoalRoute::path_length`] at the arc length of the position on `path[0]` |
//! | 1 | `in_correct_lane` | 1 when the route needs no lane change |
//! | 2 | `speed` | signed longitudinal speed `v_lon` |
//! | 3 | `acceleration` | signed longitudinal acceleration `a_lon` |
//! | 4 | `angle_in_lane` | wrap(heading − lane heading of `path[0]` at the projection); > 0 = rotated left |
//! | 5 | `vehicle_in_front_dist` | nearest other vehicle whose centre lies in a route lane, `d = dist_along(other) − dist_along(ego) > 1e-4`; 100 if none |
//! | 6 | `vehicle_in_front_speed` | its `v_lon`; 20 if none |
//! | 7 | `oncoming_vehicle_dist` | min over vehicles in the watched lanes ([`crate::map::GoalRoute::oncoming`]) with |angle in that lane| ≤ π/4 of `offset − arc(lane, vehicle)` when < 100; may be negative; 100 if none |
//! | 8 | `oncoming_vehicle_speed` | its `v_lon`; 20 if none |
//!
//! "Other vehicles" are every road user of the frame except the ego, pedestrians and parked
//! tracks (first-to-last displacement < 1 m); bicycles, trucks and buses count. Vehicles are
//! indexed by the lanes containing them once per frame ([`FrameView`]).
//!
//! # Deviations from the reference implementation
//! - **Q1** oncoming filter is `|angle| ≤ π/4` (the reference's `abs(angle <= π/4)` lets every
//!   negative angle, opposite-facing vehicles included, pass).
//! - **Q2** `path_to_goal_length` skips a route lane that is a lateral neighbour of the
//!   *previous* route lane (the reference compares with `path[0]` only and double-counts
//!   later lane changes).
//! - **Q3** `following_lanelets` includes the deepest successors (the reference appends the
//!   parent), so they are never lanes to cross.
//! - **Q4** `dist_along_path` skips the lane changed from, so both lanes of a lane change have
//!   the same offset (the reference adds every earlier lane, inflating front distances after a
//!   lane change).
//! - **Q16** the lanes to cross come from the map's precomputed conflicts, cached per (start
//!   lane, goal), instead of a scan over all lanelets with polygon intersections; the
//!   "crossed a line" test uses centreline crossings with lanes having a painted or kerb
//!   border (a marking other than virtual or unknown) instead of centreline/border
//!   intersections: SUMO nets carry no markings (all unknown), and a Lanelet2 bound of an
//!   unrecognised type counts as no line here, where the reference counts every bound not
//!   typed `virtual`; crossing points are the conflict points
//!   (centreline intersection, overlap centroid, merge point). See [`crate::map::query`].
//! - A yield lane only sets the "crossed the line" flag when the route leaves it through its end;
//!   the reference also sets it for a yield lane the route changes out of (e.g. from a left-turn
//!   lane to the straight lane), which then collects the conflicts of a priority route.
//! - On a roundabout whose ring is complete, the ring lanes upstream of an entry lie within 10
//!   successor hops of the entry, so (as in the reference) they are `following` lanes and never
//!   lanes to cross: roundabout entries get no oncoming vehicles.
//! - Route lanes themselves are never lanes to cross; a lane reached through several crossed
//!   lanes keeps its smallest offset (same minimum as the reference's recursion).
//! - Arc lengths are measured along the nearest centreline segment, unclamped only before the
//!   first and past the last vertex.
//! - Two vehicles at exactly the same distance: the first in frame order wins.

/// Number of features.
pub const NUM_FEATURES: usize = 9;

/// Feature names in the paper's (and the reference code's) order.
pub const FEATURE_NAMES: [&str; NUM_FEATURES] = [
    "path_to_goal_length",
    "in_correct_lane",
    "speed",
    "acceleration",
    "angle_in_lane",
    "vehicle_in_front_dist",
    "vehicle_in_front_speed",
    "oncoming_vehicle_dist",
    "oncoming_vehicle_speed",
];

/// Index of the one binary feature, `in_correct_lane` (1.0 = true, 0.0 = false).
pub const IN_CORRECT_LANE: usize = 1;

/// Whether feature `i` is binary.
pub fn is_binary(i: usize) -> bool {
    i == IN_CORRECT_LANE
}

/// Default distance when there is no vehicle in front / no oncoming vehicle (metres).
pub const DEFAULT_DIST: f64 = 100.0;
/// Default speed when there is no vehicle in front / no oncoming vehicle (m/s).
pub const DEFAULT_SPEED: f64 = 20.0;

use crate::data::{AgentClass, AgentState, Recording};
use crate::goals::{self, ReachableGoal};
use crate::map::query::{heading_at, project_polyline, wrap_angle, NearLane};
use crate::map::{Candidate, GoalRoute, LaneIdx, Point, PreparedMap};
use crate::scenario::GoalType;
use std::cell::RefCell;

/// The vehicle-in-front features (distance, speed).
pub const FRONT_FEATURES: std::ops::Range<usize> = 5..7;
/// The oncoming-vehicle features (distance, speed).
pub const ONCOMING_FEATURES: std::ops::Range<usize> = 7..9;

/// Minimum along-path gap for a vehicle to count as "in front" (metres).
pub const FRONT_MIN_GAP: f64 = 1e-4;

/// One road user in a frame, as the feature extractor sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameAgent {
    /// Track / vehicle id (unique within the frame).
    pub id: u32,
    /// Road-user class.
    pub class: AgentClass,
    /// State in this frame.
    pub state: AgentState,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct LaneEntry {
    agent: u32,
    /// The agent's id (copied: the searches below skip the ego by id).
    id: u32,
    s: f64,
    /// The agent's longitudinal speed.
    v_lon: f64,
    /// Whether the agent's heading is within π/4 of the lane's at `s` (the oncoming-vehicle
    /// test: `!(|wrap(h − h_lane)| > π/4)`).
    aligned: bool,
}

/// A centreline projection of one agent onto one lane computed after the view was built.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ProjMemo {
    agent: u32,
    lane: LaneIdx,
    /// `project_polyline(centreline, p)`.
    s: f64,
    lateral: f64,
    beyond: bool,
}

/// All other road users of one frame, indexed by the lanes containing them (built once per
/// frame, shared by every vehicle and goal). Pedestrians are dropped; parked vehicles must be
/// left out by the caller ([`FrameView::from_recording`] does it with `Track::is_parked`).
///
/// The view also keeps, for the frame, every centreline projection of an agent's centre onto
/// a lane and every agent's distance along a goal route: the lane index, the candidate lanes
/// of each vehicle and the vehicle-in-front search of every (vehicle, goal) all ask for the
/// same projections, and each is computed once per frame. Building the view projects each
/// agent onto its nearby lanes in one pass that also finds the start candidates of the agents
/// asked for ([`FrameView::rebuild_with`]). Kept values are the values the direct computation
/// returns, bit for bit. A view belongs to the map it was built on (routes are memoised by
/// address) and to one frame; benchmarks that query one view repeatedly should query fresh
/// clones of it.
#[derive(Debug, Clone, Default)]
pub struct FrameView {
    agents: Vec<FrameAgent>,
    lane_start: Vec<u32>,
    entries: Vec<LaneEntry>,
    /// The lanes with at least one entry, ascending.
    occupied: Vec<LaneIdx>,
    /// The same lanes as a bit set over the map's lanes (bit `l % 64` of word `l / 64`).
    occupied_bits: Vec<u64>,
    scratch: Vec<(LaneIdx, LaneEntry)>,
    /// (agent id, agent index), sorted by id.
    by_id: Vec<(u32, u32)>,
    /// The lanes projected while building: agent `a`'s are `near[near_start[a]..near_start[a + 1]]`.
    near: Vec<NearLane>,
    near_start: Vec<u32>,
    /// The start candidates found while building: agent `a`'s are
    /// `cands[cand_start[a]..cand_start[a + 1]]`, valid when `has_cands[a]`.
    cands: Vec<Candidate>,
    cand_start: Vec<u32>,
    has_cands: Vec<bool>,
    /// Per agent: its nearest lane and arc length there when that lane is nearer than every
    /// other ([`PreparedMap::unique_nearest`]); `dist_along_route` on a route through it
    /// needs no search.
    nearest: Vec<Option<(LaneIdx, f64)>>,
    /// Projections computed after building.
    extra: RefCell<Vec<ProjMemo>>,
    /// Per agent: (route address, `dist_along_route`) computed so far this frame.
    along: RefCell<Vec<Vec<(usize, f64)>>>,
}

impl FrameView {
    /// Builds the view of a frame.
    pub fn new(pm: &PreparedMap, agents: impl IntoIterator<Item = FrameAgent>) -> Self {
        let mut v = FrameView::default();
        v.rebuild(pm, agents);
        v
    }

    /// Rebuilds the view in place, reusing its buffers (online use: once per simulation step).
    pub fn rebuild(&mut self, pm: &PreparedMap, agents: impl IntoIterator<Item = FrameAgent>) {
        self.rebuild_with(pm, agents, |_| false);
    }

    /// [`Self::rebuild`], also finding the start candidates of the agents for which
    /// `want_candidates` holds, in the same pass over their nearby lanes (then
    /// [`FeatureExtractor::reachable_in_frame_into`] takes them from the view).
    pub fn rebuild_with(
        &mut self,
        pm: &PreparedMap,
        agents: impl IntoIterator<Item = FrameAgent>,
        want_candidates: impl Fn(&FrameAgent) -> bool,
    ) {
        self.agents.clear();
        self.agents.extend(
            agents.into_iter().filter(|a| {
                a.class != AgentClass::Pedestrian && a.state.x.is_finite() && a.state.y.is_finite()
            }),
        );
        let n = self.agents.len();
        self.by_id.clear();
        self.by_id
            .extend(self.agents.iter().enumerate().map(|(i, a)| (a.id, i as u32)));
        self.by_id.sort_unstable();
        self.extra.get_mut().clear();
        {
            let along = self.along.get_mut();
            along.truncate(n);
            along.iter_mut().for_each(Vec::clear);
            along.resize_with(n, Vec::new);
        }
        self.scratch.clear();
        self.near.clear();
        self.near_start.clear();
        self.near_start.push(0);
        self.cands.clear();
        self.cand_start.clear();
        self.cand_start.push(0);
        self.has_cands.clear();
        self.nearest.clear();
        for (ai, a) in self.agents.iter().enumerate() {
            let p = Point::new(a.state.x, a.state.y);
            let want = want_candidates(a);
            let from = self.near.len();
            pm.scan_near(&p, a.state.heading, want, &mut self.near, &mut self.cands);
            self.near_start.push(self.near.len() as u32);
            self.cand_start.push(self.cands.len() as u32);
            self.has_cands.push(want);
            self.nearest.push(pm.unique_nearest(&self.near[from..]));
            for nl in &self.near[from..] {
                if !nl.contained {
                    continue;
                }
                self.scratch.push((
                    nl.lane,
                    LaneEntry {
                        agent: ai as u32,
                        id: a.id,
                        s: nl.s,
                        v_lon: a.state.v_lon,
                        aligned: nl.aligned,
                    },
                ));
            }
        }
        // Stable by lane, then agent order (scratch is already in agent order).
        self.scratch.sort_by_key(|(l, e)| (*l, e.agent));
        let nl = pm.map.lanes.len();
        self.lane_start.clear();
        self.lane_start.resize(nl + 1, 0);
        for (l, _) in &self.scratch {
            self.lane_start[*l as usize + 1] += 1;
        }
        for i in 0..nl {
            self.lane_start[i + 1] += self.lane_start[i];
        }
        self.entries.clear();
        self.entries.extend(self.scratch.iter().map(|(_, e)| *e));
        self.occupied.clear();
        self.occupied.extend(self.scratch.iter().map(|(l, _)| *l));
        self.occupied.dedup();
        self.occupied_bits.clear();
        self.occupied_bits.resize(nl.div_ceil(64), 0);
        for &l in &self.occupied {
            self.occupied_bits[l as usize / 64] |= 1 << (l % 64);
        }
    }

    /// The lanes agent `agent` was projected onto while building.
    fn near_of(&self, agent: u32) -> &[NearLane] {
        let a = agent as usize;
        &self.near[self.near_start[a] as usize..self.near_start[a + 1] as usize]
    }

    /// The index of the agent with id `id` whose centre is exactly `p`, if it is in the view.
    fn agent_at(&self, id: u32, p: &Point) -> Option<u32> {
        let k = self.by_id.binary_search_by_key(&id, |e| e.0).ok()?;
        let i = self.by_id[k].1;
        let st = &self.agents[i as usize].state;
        (st.x.to_bits() == p.x.to_bits() && st.y.to_bits() == p.y.to_bits()).then_some(i)
    }

    /// `project_polyline(centreline of lane, centre of agent)`, memoised.
    fn projection(&self, pm: &PreparedMap, agent: u32, lane: LaneIdx) -> (f64, f64, bool) {
        if let Some(e) = self.near_of(agent).iter().find(|e| e.lane == lane) {
            return (e.s, e.lateral, e.beyond);
        }
        let mut extra = self.extra.borrow_mut();
        if let Some(e) = extra.iter().find(|e| e.agent == agent && e.lane == lane) {
            return (e.s, e.lateral, e.beyond);
        }
        let st = &self.agents[agent as usize].state;
        let (s, lateral, beyond) =
            project_polyline(&pm.map.lanes[lane as usize].centreline, &Point::new(st.x, st.y));
        extra.push(ProjMemo {
            agent,
            lane,
            s,
            lateral,
            beyond,
        });
        (s, lateral, beyond)
    }

    /// `dist_along_route(gr, centre of agent)`, memoised per (agent, route); `seed` is a route
    /// position whose lane likely contains the agent (it only speeds the search up).
    fn dist_along(&self, pm: &PreparedMap, gr: &GoalRoute, agent: u32, seed: Option<usize>) -> f64 {
        debug_assert!(pm.owns_route(gr));
        // The nearest lane of all, when on the route, is the route lane the search would find.
        if let Some((lane, s)) = self.nearest[agent as usize] {
            if let Some(k) = gr.first_position(lane) {
                return gr.lane_offsets[k] + s;
            }
        }
        let key = gr as *const GoalRoute as usize;
        if let Some(&(_, d)) = self.along.borrow()[agent as usize].iter().find(|e| e.0 == key) {
            return d;
        }
        let st = &self.agents[agent as usize].state;
        let p = Point::new(st.x, st.y);
        let d = pm.dist_along_route_seeded(gr, &p, seed, |l| self.projection(pm, agent, l));
        self.along.borrow_mut()[agent as usize].push((key, d));
        d
    }

    /// The view of frame `frame` of a recording: every track present then that is neither a
    /// pedestrian nor parked.
    pub fn from_recording(pm: &PreparedMap, rec: &Recording, frame: u32) -> Self {
        let agents = rec.tracks.iter().filter_map(|t| {
            if t.class == AgentClass::Pedestrian || t.is_parked() {
                return None;
            }
            t.at(frame).map(|s| FrameAgent {
                id: t.id,
                class: t.class,
                state: *s,
            })
        });
        FrameView::new(pm, agents)
    }

    /// The agents of the frame (pedestrians removed).
    pub fn agents(&self) -> &[FrameAgent] {
        &self.agents
    }

    fn in_lane(&self, lane: LaneIdx) -> &[LaneEntry] {
        match (
            self.lane_start.get(lane as usize),
            self.lane_start.get(lane as usize + 1),
        ) {
            (Some(&a), Some(&b)) => &self.entries[a as usize..b as usize],
            _ => &[],
        }
    }

    /// Ids of the agents whose centre lies in `lane`, in frame order.
    pub fn agents_in_lane(&self, lane: LaneIdx) -> impl Iterator<Item = u32> + '_ {
        self.in_lane(lane)
            .iter()
            .map(|e| self.agents[e.agent as usize].id)
    }
}

/// The features of one reachable goal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalFeatures {
    /// The goal, its start lane and goal type.
    pub goal: ReachableGoal,
    /// The nine features in [`FEATURE_NAMES`] order (`in_correct_lane` as 0/1).
    pub features: [f64; NUM_FEATURES],
}

/// Computes GRIT's features on a [`PreparedMap`]. Cheap to create; holds no per-vehicle state,
/// so the same extractor serves offline datasets and online (per-step) use.
#[derive(Debug, Clone, Copy)]
pub struct FeatureExtractor<'a> {
    /// The prepared map.
    pub pm: &'a PreparedMap,
}

impl<'a> FeatureExtractor<'a> {
    /// A feature extractor on `pm`.
    pub fn new(pm: &'a PreparedMap) -> Self {
        FeatureExtractor { pm }
    }

    /// Features for every reachable goal of vehicle `ego` at `state` (goal types from `first`,
    /// its first observed state), in goal order. `frame` holds the other road users (the ego
    /// is skipped by id).
    pub fn features_all(
        &self,
        ego: u32,
        state: &AgentState,
        first: &AgentState,
        frame: &FrameView,
    ) -> Vec<GoalFeatures> {
        let goals = self.reachable_in_frame(ego, state, first, frame);
        goals
            .into_iter()
            .filter_map(|g| {
                Some(GoalFeatures {
                    features: self.features_for(ego, state, frame, &g)?,
                    goal: g,
                })
            })
            .collect()
    }

    /// [`goals::reachable_goals`] for vehicle `ego` at `state`, with the candidate-lane
    /// projections taken from (and added to) the frame's memo when the vehicle is in `frame`.
    /// Same result as [`goals::reachable_goals`].
    pub fn reachable_in_frame(
        &self,
        ego: u32,
        state: &AgentState,
        first: &AgentState,
        frame: &FrameView,
    ) -> Vec<ReachableGoal> {
        let mut out = Vec::new();
        self.reachable_in_frame_into(ego, state, first, frame, &mut Vec::new(), &mut out);
        out
    }

    /// [`Self::reachable_in_frame`] into reusable buffers: the candidate lanes go to `cands`,
    /// the goals to `out` (both cleared first).
    pub fn reachable_in_frame_into(
        &self,
        ego: u32,
        state: &AgentState,
        first: &AgentState,
        frame: &FrameView,
        cands: &mut Vec<Candidate>,
        out: &mut Vec<ReachableGoal>,
    ) {
        let p = Point::new(state.x, state.y);
        match frame.agent_at(ego, &p) {
            Some(i)
                if frame.has_cands[i as usize]
                    && frame.agents[i as usize].state.heading.to_bits() == state.heading.to_bits() =>
            {
                let i = i as usize;
                cands.clear();
                cands.extend_from_slice(
                    &frame.cands[frame.cand_start[i] as usize..frame.cand_start[i + 1] as usize],
                );
                goals::reachable_from_candidates_into(self.pm, cands, first.heading, out);
            }
            Some(i) => {
                self.pm.start_candidates_with(
                    &p,
                    state.heading,
                    cands,
                    |l| frame.projection(self.pm, i, l),
                    |l, s| heading_at(&self.pm.map.lanes[l as usize].centreline, s),
                );
                goals::reachable_from_candidates_into(self.pm, cands, first.heading, out);
            }
            None => *out = goals::reachable_goals(self.pm, state, first),
        }
    }

    /// Features for one goal: `None` when the goal is not reachable from `state`.
    pub fn features(
        &self,
        ego: u32,
        state: &AgentState,
        first: &AgentState,
        frame: &FrameView,
        goal: usize,
    ) -> Option<([f64; NUM_FEATURES], GoalType)> {
        let cands = self
            .pm
            .candidate_lanes(&Point::new(state.x, state.y), state.heading);
        let c = cands.iter().find(|c| self.pm.route(c.lane, goal).is_some())?;
        let gr = self.pm.route(c.lane, goal)?;
        let (goal_type, type_configured) = goals::goal_type(self.pm, goal, first.heading, gr);
        let rg = ReachableGoal {
            goal,
            start_lane: c.lane,
            start: c.projection,
            goal_type,
            type_configured,
        };
        Some((self.features_for(ego, state, frame, &rg)?, goal_type))
    }

    /// Features along the route of an already chosen [`ReachableGoal`] (`None` when its start
    /// lane has no route to its goal on this map).
    pub fn features_for(
        &self,
        ego: u32,
        state: &AgentState,
        frame: &FrameView,
        g: &ReachableGoal,
    ) -> Option<[f64; NUM_FEATURES]> {
        let mut f = self.ego_features(state, g)?;
        self.interaction_features(ego, state, frame, g, FRONT_FEATURES.start, &mut f);
        self.interaction_features(ego, state, frame, g, ONCOMING_FEATURES.start, &mut f);
        Some(f)
    }

    /// The features of one goal that depend on the ego alone (0–4: path length, in correct
    /// lane, speed, acceleration, angle in lane); the interaction features (5–8) are NaN, to be
    /// filled by [`Self::interaction_features`]. `None` when the start lane has no route.
    pub fn ego_features(&self, state: &AgentState, g: &ReachableGoal) -> Option<[f64; NUM_FEATURES]> {
        let gr = self.pm.route(g.start_lane, g.goal)?;
        let path_len = gr.path_length(g.start.s);
        let angle = wrap_angle(state.heading - g.start.heading);
        Some([
            path_len,
            if gr.in_correct_lane { 1.0 } else { 0.0 },
            state.v_lon,
            state.a_lon,
            angle,
            f64::NAN,
            f64::NAN,
            f64::NAN,
            f64::NAN,
        ])
    }

    /// Fills the pair of interaction features that `feature` belongs to: the vehicle in front
    /// (5, 6) or the oncoming vehicle (7, 8). Does nothing for features 0–4 or when the start
    /// lane has no route. Used lazily online: a tree walk asks for a feature only when it
    /// reaches a split on it.
    pub fn interaction_features(
        &self,
        ego: u32,
        state: &AgentState,
        frame: &FrameView,
        g: &ReachableGoal,
        feature: usize,
        f: &mut [f64; NUM_FEATURES],
    ) {
        let Some(gr) = self.pm.route(g.start_lane, g.goal) else {
            return;
        };
        if FRONT_FEATURES.contains(&feature) {
            let p = Point::new(state.x, state.y);
            (f[5], f[6]) = self.vehicle_in_front(ego, &p, gr, frame);
        } else if ONCOMING_FEATURES.contains(&feature) {
            (f[7], f[8]) = self.oncoming(ego, gr, frame);
        }
    }

    /// `(distance, speed)` of the vehicle in front along the route, or (100, 20): the other
    /// vehicle on a route lane whose distance along the route exceeds the ego's by the most
    /// less than every other's and by more than [`FRONT_MIN_GAP`]; on equal distances, the
    /// one met first going through the route lanes in order (vehicles in one lane in frame
    /// order).
    pub fn vehicle_in_front(&self, ego: u32, p: &Point, gr: &GoalRoute, frame: &FrameView) -> (f64, f64) {
        // The frame's memo (keyed by route address, seeded through the map's rival lists) only
        // for the map's own routes; any other route is measured directly.
        let own = self.pm.owns_route(gr);
        if !own {
            return self.vehicle_in_front_scan(ego, p, gr, frame, false);
        }
        // The vehicles on route lanes, each with the first route position holding it: found
        // from the lanes both the frame's occupied-lane set and the route's lane set hold (a
        // frame holds few vehicles, a route many lanes). A route whose set does not cover the
        // view's lanes takes the scan, which needs no set.
        if gr.lane_bits.len() < frame.occupied_bits.len() {
            return self.vehicle_in_front_scan(ego, p, gr, frame, own);
        }
        let mut hits: [(u32, u32); 32] = [(0, 0); 32];
        let mut n = 0usize;
        // The occupied route lanes in ascending lane order, each with the route's first
        // position holding it (`lane_first` is met in the same ascending lane order).
        let mut fi = 0usize;
        for (w, (&a, &b)) in frame.occupied_bits.iter().zip(&gr.lane_bits).enumerate() {
            let mut bits = a & b;
            while bits != 0 {
                let lane = (w * 64) as LaneIdx + bits.trailing_zeros() as LaneIdx;
                bits &= bits - 1;
                while gr.lane_first[fi].0 != lane {
                    fi += 1;
                }
                let k = gr.lane_first[fi].1;
                for e in frame.in_lane(lane) {
                    if e.id == ego {
                        continue;
                    }
                    match hits[..n].iter_mut().find(|h| h.1 == e.agent) {
                        Some(h) => h.0 = h.0.min(k),
                        None if n < 32 => {
                            hits[n] = (k, e.agent);
                            n += 1;
                        }
                        None => return self.vehicle_in_front_scan(ego, p, gr, frame, own),
                    }
                }
            }
        }
        if n == 0 {
            return (DEFAULT_DIST, DEFAULT_SPEED);
        }
        let ego_d = match frame.agent_at(ego, p) {
            Some(i) => frame.dist_along(self.pm, gr, i, Some(0)),
            None => self.pm.dist_along_route(gr, p),
        };
        // The scan's order: route position, then frame order; the first of equal distances
        // wins. Going through the vehicles in that order, the route's lower bounds of the
        // distance of a vehicle first held at position k or later stop the search once no
        // later vehicle can come nearer than the best so far (the same result: a stopped-at
        // vehicle's d is at least the bound minus ego_d, which exceeds the best d).
        let hits = &mut hits[..n];
        hits.sort_unstable();
        let mut best = (DEFAULT_DIST, DEFAULT_SPEED);
        let mut best_d = f64::INFINITY;
        for &(k, agent) in hits.iter() {
            if gr.front_lb[k as usize] - ego_d > best_d {
                break;
            }
            let d = frame.dist_along(self.pm, gr, agent, Some(k as usize)) - ego_d;
            if d > FRONT_MIN_GAP && d < best_d {
                best_d = d;
                best = (d, frame.agents[agent as usize].state.v_lon);
            }
        }
        best
    }

    /// [`Self::vehicle_in_front`] by going through every route lane in order (the definition;
    /// used for routes not built by this map and for crowded routes).
    fn vehicle_in_front_scan(
        &self,
        ego: u32,
        p: &Point,
        gr: &GoalRoute,
        frame: &FrameView,
        own: bool,
    ) -> (f64, f64) {
        let along = |agent: u32, seed: usize, q: &Point| {
            if own {
                frame.dist_along(self.pm, gr, agent, Some(seed))
            } else {
                self.pm.dist_along_route(gr, q)
            }
        };
        let ego_d = match frame.agent_at(ego, p) {
            Some(i) => along(i, 0, p),
            None => self.pm.dist_along_route(gr, p),
        };
        let mut best = (DEFAULT_DIST, DEFAULT_SPEED);
        let mut best_d = f64::INFINITY;
        let mut seen: [u32; 32] = [u32::MAX; 32];
        let mut nseen = 0usize;
        for (k, &lane) in gr.route.lanes.iter().enumerate() {
            for e in frame.in_lane(lane) {
                let a = &frame.agents[e.agent as usize];
                if a.id == ego {
                    continue;
                }
                if seen[..nseen].contains(&e.agent) {
                    continue;
                }
                if nseen < seen.len() {
                    seen[nseen] = e.agent;
                    nseen += 1;
                }
                let d = along(e.agent, k, &Point::new(a.state.x, a.state.y)) - ego_d;
                if d > FRONT_MIN_GAP && d < best_d {
                    best_d = d;
                    best = (d, a.state.v_lon);
                }
            }
        }
        best
    }

    /// `(distance, speed)` of the closest oncoming vehicle (distance to the crossing point,
    /// negative once past it), or (100, 20).
    pub fn oncoming(&self, ego: u32, gr: &GoalRoute, frame: &FrameView) -> (f64, f64) {
        let mut best = (DEFAULT_DIST, DEFAULT_SPEED);
        let mut watch = |w: &crate::map::OncomingLane| {
            for e in frame.in_lane(w.lane) {
                if e.id == ego || !e.aligned {
                    continue;
                }
                let d = w.offset - e.s;
                if d < best.0 {
                    best = (d, e.v_lon);
                }
            }
        };
        // The watched lanes (one entry per lane, ascending) that hold a vehicle, from the AND
        // of the frame's and the route's lane sets: the same lanes in the same order as going
        // through every watched lane. Only for the map's own routes (their sets match their
        // lists) covering the view's lanes.
        if !self.pm.owns_route(gr) || gr.oncoming_bits.len() < frame.occupied_bits.len() {
            gr.oncoming.iter().for_each(watch);
            return best;
        }
        let mut i = 0;
        for (w, (&a, &b)) in frame.occupied_bits.iter().zip(&gr.oncoming_bits).enumerate() {
            let mut bits = a & b;
            while bits != 0 {
                let lane = (w * 64) as LaneIdx + bits.trailing_zeros() as LaneIdx;
                bits &= bits - 1;
                while gr.oncoming[i].lane < lane {
                    i += 1;
                }
                watch(&gr.oncoming[i]);
            }
        }
        best
    }
}

/// Online feature extraction for a live simulation: call [`OnlineFeatures::step_into`] (or
/// [`OnlineFeatures::step`]) once per step with every road user's state; it keeps each
/// vehicle's first observed state (goal types are frozen from it, reference §5 / Q21),
/// rebuilds the per-frame lane index in place, and returns the features of every reachable goal
/// of every target vehicle. Nothing is recomputed over the history: per vehicle and step the
/// cost is one candidate-lane query plus the per-goal lookups in the map's caches, with every
/// projection shared through the frame's memo ([`FrameView`]).
///
/// Parked vehicles cannot be recognised online before their track ends; every non-pedestrian
/// road user passed in counts as a vehicle (filter the input to change that).
#[derive(Debug, Clone)]
pub struct OnlineFeatures<'a> {
    fx: FeatureExtractor<'a>,
    /// Each tracked vehicle, sorted by id (ids mostly arrive in increasing order, so a new
    /// one is usually appended).
    first: Vec<(u32, Tracked)>,
    view: FrameView,
    min_goals: usize,
    lazy: bool,
    /// Reused per target: its candidate lanes and reachable goals.
    cands: Vec<Candidate>,
    reach: Vec<ReachableGoal>,
}

/// What [`OnlineFeatures`] keeps per vehicle: its first observed state, and which start
/// candidate gave each reachable goal at the last step.
#[derive(Debug, Clone)]
struct Tracked {
    first: AgentState,
    /// The start-candidate lanes of the last step, in candidate order.
    lanes: Vec<LaneIdx>,
    /// Per reachable goal then, in goal order: (goal, index into the candidates, goal type,
    /// configured). [`goals::reachable_from_candidates_into`] depends on the candidates' lanes
    /// in order (the first with a route to a goal is its start lane), the map and the first
    /// heading only, so with the same lanes it gives these goals, starts and types again, each
    /// start at its candidate's new projection.
    pattern: Vec<(usize, u32, GoalType, bool)>,
}

/// What [`OnlineFeatures::step_into`] produces for one step, in reusable buffers.
#[derive(Debug, Clone, Default)]
pub struct OnlineStep {
    /// `(vehicle id, start, end)`: the vehicle's goals are `goals[start..end]`.
    pub vehicles: Vec<(u32, usize, usize)>,
    /// Reachable goals with their features, vehicle after vehicle (goal order within one).
    pub goals: Vec<GoalFeatures>,
    /// Per entry of `goals`: its vehicle, as an index into `vehicles` and `states`.
    pub owner: Vec<u32>,
    /// Per entry of `vehicles`: the vehicle's state.
    pub states: Vec<AgentState>,
    /// Whether the features of each vehicle were computed (see
    /// [`OnlineFeatures::with_min_goals_for_features`]); otherwise they are NaN.
    pub computed: Vec<bool>,
}

impl OnlineStep {
    /// The goals of the `k`-th vehicle.
    pub fn goals_of(&self, k: usize) -> &[GoalFeatures] {
        let (_, a, b) = self.vehicles[k];
        &self.goals[a..b]
    }
}

impl<'a> OnlineFeatures<'a> {
    /// A fresh tracker on `pm`.
    pub fn new(pm: &'a PreparedMap) -> Self {
        OnlineFeatures {
            fx: FeatureExtractor::new(pm),
            first: Vec::new(),
            view: FrameView::default(),
            min_goals: 1,
            lazy: false,
            cands: Vec::new(),
            reach: Vec::new(),
        }
    }

    /// Computes features only for vehicles with at least `n` reachable goals; the others get
    /// their reachable goals with NaN features. With one reachable goal the posterior is 1 for
    /// it whatever the features (`L·π / (L·π)`, or the uniform fallback over one goal), so
    /// online recognition sets `n = 2` and skips that work. Default 1 (always compute).
    pub fn with_min_goals_for_features(mut self, n: usize) -> Self {
        self.min_goals = n;
        self
    }

    /// With `lazy`, [`Self::step_into`] computes only the ego features (0–4) and leaves the
    /// interaction features (5–8) NaN; [`Self::fill`] computes a pair on demand (a tree walk
    /// needs the vehicle in front or the oncoming vehicle only on some paths). Default false.
    pub fn with_lazy_interactions(mut self, lazy: bool) -> Self {
        self.lazy = lazy;
        self
    }

    /// Fills the interaction-feature pair of `feature` for goal `j` of `out` (a step's output
    /// from [`Self::step_into`] of this step), if still NaN, and returns its value.
    #[inline]
    pub fn fill(&self, out: &mut OnlineStep, j: usize, feature: usize) -> f64 {
        let v = out.goals[j].features[feature];
        if v.is_nan() {
            self.fill_pair(out, j, feature)
        } else {
            v
        }
    }

    /// [`Self::fill`] when the value is still NaN: computes the pair.
    #[inline(never)]
    fn fill_pair(&self, out: &mut OnlineStep, j: usize, feature: usize) -> f64 {
        let k = out.owner[j] as usize;
        let (id, state) = (out.vehicles[k].0, out.states[k]);
        let g = out.goals[j].goal;
        self.fx
            .interaction_features(id, &state, &self.view, &g, feature, &mut out.goals[j].features);
        out.goals[j].features[feature]
    }

    /// Processes one step: `agents` are all road users now; `is_target` selects the vehicles
    /// whose goals are wanted. Fills `out` (cleared first) with the targets that have at least
    /// one reachable goal, in input order.
    pub fn step_into(
        &mut self,
        agents: &[FrameAgent],
        is_target: impl Fn(&FrameAgent) -> bool,
        out: &mut OnlineStep,
    ) {
        out.vehicles.clear();
        out.goals.clear();
        out.owner.clear();
        out.states.clear();
        out.computed.clear();
        self.view
            .rebuild_with(self.fx.pm, agents.iter().copied(), &is_target);
        for a in agents.iter().filter(|a| is_target(a)) {
            self.reachable(a);
            if self.reach.is_empty() {
                continue;
            }
            let start = out.goals.len();
            let compute = self.reach.len() >= self.min_goals;
            for &g in &self.reach {
                let features = if !compute {
                    [f64::NAN; NUM_FEATURES]
                } else if self.lazy {
                    match self.fx.ego_features(&a.state, &g) {
                        Some(f) => f,
                        None => continue,
                    }
                } else {
                    match self.fx.features_for(a.id, &a.state, &self.view, &g) {
                        Some(f) => f,
                        None => continue,
                    }
                };
                out.goals.push(GoalFeatures { goal: g, features });
                out.owner.push(out.vehicles.len() as u32);
            }
            if out.goals.len() > start {
                out.vehicles.push((a.id, start, out.goals.len()));
                out.states.push(a.state);
                out.computed.push(compute);
            }
        }
    }

    /// [`Self::step_into`] returning owned vectors: `(vehicle id, features per reachable
    /// goal)` in input order, for targets with at least one reachable goal.
    pub fn step(
        &mut self,
        agents: &[FrameAgent],
        is_target: impl Fn(&FrameAgent) -> bool,
    ) -> Vec<(u32, Vec<GoalFeatures>)> {
        let mut out = OnlineStep::default();
        self.step_into(agents, is_target, &mut out);
        (0..out.vehicles.len())
            .map(|k| (out.vehicles[k].0, out.goals_of(k).to_vec()))
            .collect()
    }

    /// The index in `first` of vehicle `id`, adding it with `state` as its first observed
    /// state when it is new.
    fn track_index(&mut self, id: u32, state: &AgentState) -> usize {
        let new = || Tracked {
            first: *state,
            lanes: Vec::new(),
            pattern: Vec::new(),
        };
        if self.first.last().is_none_or(|e| e.0 < id) {
            self.first.push((id, new()));
            return self.first.len() - 1;
        }
        match self.first.binary_search_by_key(&id, |e| e.0) {
            Ok(i) => i,
            Err(i) => {
                self.first.insert(i, (id, new()));
                i
            }
        }
    }

    /// The reachable goals of target `a` of this step's view into `self.reach`, as
    /// [`FeatureExtractor::reachable_in_frame_into`] finds them (goal types from the vehicle's
    /// first observed state). When the view holds the vehicle's start candidates and their
    /// lanes are those of the vehicle's last step, the goals are rebuilt from the last step's
    /// pattern ([`Tracked::pattern`]): the same goals, start lanes and types, with this
    /// step's projections.
    fn reachable(&mut self, a: &FrameAgent) {
        let t = self.track_index(a.id, &a.state);
        let first = self.first[t].1.first;
        let view = &self.view;
        let p = Point::new(a.state.x, a.state.y);
        let from_view = view.agent_at(a.id, &p).filter(|&i| {
            view.has_cands[i as usize]
                && view.agents[i as usize].state.heading.to_bits() == a.state.heading.to_bits()
        });
        let Some(i) = from_view else {
            self.fx
                .reachable_in_frame_into(a.id, &a.state, &first, view, &mut self.cands, &mut self.reach);
            self.first[t].1.pattern.clear();
            self.first[t].1.lanes.clear();
            return;
        };
        let i = i as usize;
        let cands = &view.cands[view.cand_start[i] as usize..view.cand_start[i + 1] as usize];
        let tr = &mut self.first[t].1;
        self.reach.clear();
        if !tr.lanes.is_empty() && tr.lanes.iter().copied().eq(cands.iter().map(|c| c.lane)) {
            self.reach
                .extend(tr.pattern.iter().map(|&(goal, k, goal_type, type_configured)| {
                    let c = &cands[k as usize];
                    ReachableGoal {
                        goal,
                        start_lane: c.lane,
                        start: c.projection,
                        goal_type,
                        type_configured,
                    }
                }));
            return;
        }
        goals::reachable_from_candidates_into(self.fx.pm, cands, first.heading, &mut self.reach);
        tr.lanes.clear();
        tr.lanes.extend(cands.iter().map(|c| c.lane));
        tr.pattern.clear();
        tr.pattern.extend(self.reach.iter().map(|r| {
            // Candidate lanes are distinct: the start lane's candidate is the one with its lane.
            let k = cands
                .iter()
                .position(|c| c.lane == r.start_lane)
                .expect("a start lane is a candidate");
            (r.goal, k as u32, r.goal_type, r.type_configured)
        }));
    }

    /// The first observed state of a vehicle.
    pub fn first_state(&self, id: u32) -> Option<&AgentState> {
        let i = self.first.binary_search_by_key(&id, |e| e.0).ok()?;
        Some(&self.first[i].1.first)
    }

    /// Forgets a vehicle that has left (or reached its goal).
    pub fn forget(&mut self, id: u32) {
        if let Ok(i) = self.first.binary_search_by_key(&id, |e| e.0) {
            self.first.remove(i);
        }
    }

    /// The frame view of the last step.
    pub fn frame(&self) -> &FrameView {
        &self.view
    }
}
