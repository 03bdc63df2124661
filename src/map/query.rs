//! The per-vehicle queries GRIT needs, on a map prepared once: candidate lanes for a pose,
//! projection onto a lane, routes and path lengths to goals, in-correct-lane, goal-lane
//! headings, and the lanes to watch for oncoming vehicles.
//!
//! [`PreparedMap`] owns the [`LaneMap`], a [`LaneIndex`] and, **eagerly for every (drivable
//! lane, goal) pair**, a [`GoalRoute`] with everything that does not depend on the vehicle.
//! Construction is deterministic; queries allocate nothing except where they return a `Vec`.
//!
//! # Semantics (GRIT reference, `reference-grit.md` §2, §2.1, §4, §5; "fixed" mode)
//! - **Projection** ([`project`]): nearest point of the centreline (first nearest segment
//!   wins); arc length measured along the nearest segment, *unclamped* before the first and
//!   past the last vertex (Lanelet2 `toArcCoordinates`); signed lateral offset, positive to the
//!   left of the driving direction.
//! - **Lane heading** at arc length `s` ([`heading_at`]): direction from `point(s)` to
//!   `point(s + 1e-4)`, or from `point(s − 1e-4)` to `point(s)` at the lane end (`s` clamped to
//!   the lane).
//! - **Containment** ([`PreparedMap::contains`]): Lanelet2 lanes: inside the polygon of the two
//!   borders (empty borders fall back to the SUMO rule); SUMO lanes: within `width/2` of the
//!   centreline and not before its start or past its end.
//! - **Distance to a lane** ([`PreparedMap::lane_distance`], Lanelet2 `distance(lanelet, p)`):
//!   0 inside; otherwise distance to the polygon (Lanelet2) or, for SUMO lanes, |lateral| −
//!   width/2 beside the lane and the distance to the end rectangle before its start / past its
//!   end.
//! - **Candidate lanes**: drivable, distance < 3 m, |angle in lane| < π/4, sorted by distance,
//!   then |angle|, then lane index.
//! - **Goal lanes**: drivable lanes containing the goal point. Route to a goal = for each goal
//!   lane the Dijkstra route ([`super::route`]), keep the smallest `length2d` (first goal lane
//!   in index order on ties).
//! - **path_to_goal_length** = `remaining − arc(path[0], pos)` with `remaining =
//!   arc(path[-1], goal) + Σ_{i<n−1} length(path[i])`, skipping `path[i]` (i ≥ 1) when it is a
//!   lateral neighbour of `path[i−1]` (Q2 fixed: the reference compares with `path[0]` only).
//!   Residual property of this rule (kept, documented): when the *last* transition of a route is
//!   a lane change, the lane changed from is counted in full.
//! - **dist_along_path** (front vehicle, Q4 fixed): `offset[k] + arc(path[k], p)` where `k` is
//!   the path lane with the smallest |lateral offset| and `offset[k] = Σ_{j<k} length(path[j])`
//!   skipping `path[j]` when `path[j+1]` is its lateral neighbour (the lane changed *from*), so
//!   two parallel lanes of a lane change have the same offset. The reference adds every earlier
//!   lane.
//! - **in_correct_lane**: the route has no lane-change transition
//!   (`len(path) == len(path.getRemainingLane(path[0]))`).
//! - **Lanes to cross** (oncoming, §2.1 on the map's precomputed conflicts; see
//!   [`GoalRoute::oncoming`]): walk the route with a flag `crossed`. At each path lane `L`:
//!   if `crossed` and `L` has more than one predecessor (a merge), clear it; if not `crossed`
//!   and `L` yields (`Lane::yields`: Lanelet2 `yieldLanelets()`, SUMO minor link) and the route
//!   leaves `L` through its end (not by a lane change; deviation: the reference also counts a
//!   yield lane the route changes out of), or `L` "crosses a line" (a [`ConflictKind::Crossing`] conflict with an admissible lane that has a painted or
//!   kerb border, i.e. a marking other than `Virtual`/`Unknown`), set it; while set, every
//!   admissible conflicting lane of `L` (Crossing, Overlap and Merge conflicts: the reference's
//!   polygon overlap > 1 m² also covers converging lanes) is a lane to cross, with the conflict
//!   point's arc length on it. Admissible = drivable, not a route lane, not in
//!   `following(path[0])` (successors up to depth 10 **including the deepest level**: Q3
//!   fixed) and not a split sibling of `L` (same non-empty predecessor set). From each lane to
//!   cross with crossing arc `start`, the watched set recurses into drivable predecessors with
//!   `start + length(pred)` while `start < 100`; each watched lane keeps its smallest offset.
//!
//! Deviations from the reference are listed in [`crate::features`].

use super::index::{LaneIndex, DEFAULT_CELL};
use super::route::{self, is_lateral_neighbour, Route};
use super::{ConflictKind, LaneIdx, LaneMap, MapError, MapSource, Marking, Point, Polyline};
use crate::scenario::Goal;
use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_4, PI};

/// Candidate lanes must be closer than this (metres).
pub const CANDIDATE_RADIUS: f64 = 3.0;
/// Candidate lanes must have |angle in lane| below this (radians).
pub const CANDIDATE_MAX_ANGLE: f64 = FRAC_PI_4;
/// Forward-difference step for lane headings (metres).
pub const HEADING_EPS: f64 = 1e-4;
/// Oncoming search depth (metres).
pub const ONCOMING_MAX_DIST: f64 = 100.0;
/// Depth of `following_lanelets` (successor hops).
pub const FOLLOWING_DEPTH: usize = 10;

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let x = a + PI;
    // `x.rem_euclid(2π)` is `x` itself for x in [0, 2π) (fmod is exact and returns its
    // argument there): skip the library call, same bits.
    let r = if (0.0..2.0 * PI).contains(&x) {
        x - PI
    } else {
        x.rem_euclid(2.0 * PI) - PI
    };
    if r <= -PI {
        r + 2.0 * PI
    } else {
        r
    }
}

/// A point projected onto a lane's centreline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Arc length of the projection (unclamped before the start / past the end).
    pub s: f64,
    /// Signed lateral offset, positive to the left of the driving direction.
    pub lateral: f64,
    /// Lane heading at the projection (radians, CCW from +x).
    pub heading: f64,
    /// Whether the point lies before the first vertex or past the last one.
    pub beyond_ends: bool,
}

/// Projects `p` onto a polyline: `(s, signed lateral, beyond_ends)`.
pub fn project_polyline(pl: &Polyline, p: &Point) -> (f64, f64, bool) {
    let (s, lateral, beyond, _) = project_polyline_seg(pl, p);
    (s, lateral, beyond)
}

/// [`project_polyline`] with the index of the segment projected onto (0 for a polyline of
/// fewer than two points).
fn project_polyline_seg(pl: &Polyline, p: &Point) -> (f64, f64, bool, usize) {
    let pts = &pl.points;
    let nseg = pts.len().saturating_sub(1);
    if nseg == 0 {
        let d = pts.first().map(|q| (p - q).norm()).unwrap_or(f64::INFINITY);
        return (0.0, d, true, 0);
    }
    let mut best = f64::INFINITY;
    let mut best_i = 0usize;
    let mut best_t = 0.0;
    for i in 0..nseg {
        let a = pts[i];
        let d = pts[i + 1] - a;
        let l2 = d.norm_squared();
        let t = if l2 > 0.0 {
            ((p - a).dot(&d) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = a + d * t;
        let dist2 = (p - q).norm_squared();
        if dist2 < best {
            best = dist2;
            best_i = i;
            best_t = t;
        }
    }
    let a = pts[best_i];
    let d = pts[best_i + 1] - a;
    let l2 = d.norm_squared();
    let seg_len = l2.sqrt();
    let t_raw = if l2 > 0.0 { (p - a).dot(&d) / l2 } else { 0.0 };
    let beyond = (best_i == 0 && t_raw < 0.0) || (best_i == nseg - 1 && t_raw > 1.0);
    let t = if beyond { t_raw } else { best_t };
    let s = pl.arc[best_i] + t * seg_len;
    let cross = d.x * (p.y - a.y) - d.y * (p.x - a.x);
    let dist = best.sqrt();
    let lateral = if cross >= 0.0 { dist } else { -dist };
    (s, lateral, beyond, best_i)
}

/// The point at arc length `s` (clamped to the polyline).
pub fn point_at(pl: &Polyline, s: f64) -> Point {
    point_at_with(pl, s, |s| {
        // First vertex index with arc > s, minus one.
        match pl.arc.partition_point(|&a| a <= s) {
            0 => 0,
            k => (k - 1).min(pl.points.len() - 2),
        }
    })
}

/// [`point_at`] given a guess of the segment holding `s` (any index): the same segment is
/// found by walking from the guess instead of by binary search, so the same point.
fn point_at_from(pl: &Polyline, s: f64, guess: usize) -> Point {
    point_at_with(pl, s, |s| {
        // The last vertex i ≤ n − 2 with arc[i] ≤ s, or 0 when there is none (NaN included).
        let last = pl.points.len() - 2;
        let mut i = guess.min(last);
        while i < last && pl.arc[i + 1] <= s {
            i += 1;
        }
        while i > 0 && (pl.arc[i] > s || s.is_nan()) {
            i -= 1;
        }
        i
    })
}

/// The point at arc length `s` (clamped) on the segment `segment(s)` picks, given polylines of
/// at least two points.
fn point_at_with(pl: &Polyline, s: f64, segment: impl FnOnce(f64) -> usize) -> Point {
    let pts = &pl.points;
    if pts.len() < 2 {
        return pts.first().copied().unwrap_or(Point::origin());
    }
    let len = *pl.arc.last().unwrap_or(&0.0);
    let s = s.clamp(0.0, len);
    let i = segment(s);
    let seg = pl.arc[i + 1] - pl.arc[i];
    let t = if seg > 0.0 { (s - pl.arc[i]) / seg } else { 0.0 };
    pts[i] + (pts[i + 1] - pts[i]) * t
}

/// Lane heading at arc length `s`: forward difference over [`HEADING_EPS`], backward at the
/// end (GRIT's `get_lanelet_heading`).
pub fn heading_at(pl: &Polyline, s: f64) -> f64 {
    let (dx, dy) = heading_chord(pl, s);
    dy.atan2(dx)
}

/// The chord `(dx, dy)` whose direction [`heading_at`] returns.
fn heading_chord(pl: &Polyline, s: f64) -> (f64, f64) {
    chord_with(pl, s, |s| point_at(pl, s))
}

/// [`heading_chord`] given a guess of the segment holding `s` (the projection's segment):
/// the same chord, without the binary searches.
fn heading_chord_from(pl: &Polyline, s: f64, guess: usize) -> (f64, f64) {
    chord_with(pl, s, |s| point_at_from(pl, s, guess))
}

/// The chord [`HEADING_EPS`] long from `s` (clamped), backward at the end, between the points
/// `at` gives.
fn chord_with(pl: &Polyline, s: f64, at: impl Fn(f64) -> Point) -> (f64, f64) {
    let len = *pl.arc.last().unwrap_or(&0.0);
    let s = s.clamp(0.0, len);
    let (a, b) = if s + HEADING_EPS <= len {
        (at(s), at(s + HEADING_EPS))
    } else {
        (at(s - HEADING_EPS), at(s))
    };
    (b.x - a.x, b.y - a.y)
}

/// Whether `|wrap(heading − heading_at(pl, s))| < π/4`, given `(sin, cos)` of `heading`:
/// decided from the heading chord without `atan2` when the angle is clearly away from π/4 (by
/// more than 1e-9 rad, far above the rounding error of either computation), and by the
/// `atan2` formula otherwise (also for a degenerate chord, and for a heading outside
/// [−2π, 2π], where the wrapped difference loses bits): the same answer in every case.
fn within_quarter_turn(pl: &Polyline, s: f64, heading: f64, (sin, cos): (f64, f64)) -> bool {
    let (dx, dy) = heading_chord(pl, s);
    // |d| cos θ and |d| sin θ, θ the angle from the heading to the chord: |θ| < π/4 exactly
    // when cos θ > |sin θ|, and m ≈ |d| √2 (π/4 − |θ|) near the boundary.
    let dot = cos * dx + sin * dy;
    let cross = cos * dy - sin * dx;
    let m = dot - cross.abs();
    let n2 = dx * dx + dy * dy;
    if m * m > 1e-18 * n2 && n2 > 0.0 && heading.abs() <= 2.0 * PI {
        return m > 0.0;
    }
    wrap_angle(heading - dy.atan2(dx)).abs() < FRAC_PI_4
}

/// Projects `p` onto a lane's centreline, with the lane heading there.
pub fn project(pl: &Polyline, p: &Point) -> Projection {
    let (s, lateral, beyond_ends) = project_polyline(pl, p);
    Projection {
        s,
        lateral,
        heading: heading_at(pl, s),
        beyond_ends,
    }
}

fn point_in_polygon(poly_a: &[Point], poly_b_rev: &[Point], p: &Point) -> bool {
    // Polygon = poly_a followed by poly_b reversed (left border, then right border backwards).
    let n = poly_a.len() + poly_b_rev.len();
    if n < 3 {
        return false;
    }
    let get = |i: usize| -> Point {
        if i < poly_a.len() {
            poly_a[i]
        } else {
            poly_b_rev[poly_b_rev.len() - 1 - (i - poly_a.len())]
        }
    };
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (pi, pj) = (get(i), get(j));
        if (pi.y > p.y) != (pj.y > p.y) {
            let x = pj.x + (p.y - pj.y) * (pi.x - pj.x) / (pi.y - pj.y);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

fn seg_dist(a: &Point, b: &Point, p: &Point) -> f64 {
    let d = b - a;
    let l2 = d.norm_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(&d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + d * t)).norm()
}

/// A candidate start lane for a pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// The lane.
    pub lane: LaneIdx,
    /// Distance from the pose to the lane (0 inside).
    pub distance: f64,
    /// Angle in lane: wrap(vehicle heading − lane heading at the projection).
    pub angle: f64,
    /// The projection of the position onto the lane.
    pub projection: Projection,
}

/// Whether lane `l` of `map` is contained by its polygon (a Lanelet2 lane with both borders)
/// rather than by the centreline rule.
fn has_polygon(map: &LaneMap, l: &super::Lane) -> bool {
    map.source == MapSource::Lanelet2 && l.left_border.len() >= 2 && l.right_border.len() >= 2
}

/// The order of candidate lanes: closer first, then smaller |angle|, then lane index.
fn candidate_order(a: &Candidate, b: &Candidate) -> std::cmp::Ordering {
    a.distance
        .total_cmp(&b.distance)
        .then(a.angle.abs().total_cmp(&b.angle.abs()))
        .then(a.lane.cmp(&b.lane))
}

/// One drivable lane near a point, projected by [`PreparedMap::scan_near`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NearLane {
    /// The lane.
    pub lane: LaneIdx,
    /// `project_polyline(centreline, p)`: arc length, lateral offset, beyond the ends.
    pub s: f64,
    pub lateral: f64,
    pub beyond: bool,
    /// Whether the lane contains the point.
    pub contained: bool,
    /// For a lane containing the point: whether the heading given to the scan is within a
    /// quarter turn of the lane heading there, `|wrap(heading − heading_at(centreline, s))|
    /// ≤ π/4` (true for a NaN angle); false for the other lanes.
    pub aligned: bool,
}

/// The lane of `near` with the smallest |lateral| and its arc length, if that |lateral| is
/// below `bound` and no other lane of `near` has the same |lateral| (NaN laterals never win).
fn unique_nearest_below(near: &[NearLane], bound: f64) -> Option<(LaneIdx, f64)> {
    let mut best: Option<&NearLane> = None;
    let mut m = f64::INFINITY;
    let mut tie = false;
    for nl in near {
        let a = nl.lateral.abs();
        if a < m {
            (m, best, tie) = (a, Some(nl), false);
        } else if a == m {
            tie = true;
        }
    }
    best.filter(|_| !tie && m < bound).map(|nl| (nl.lane, nl.s))
}

/// A watched lane for oncoming vehicles: vehicles on it at arc `s` are at distance
/// `offset − s` from the crossing point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OncomingLane {
    /// The watched lane.
    pub lane: LaneIdx,
    /// Distance along the lane network from the start of this lane to the crossing point.
    pub offset: f64,
}

/// Everything about the route from one start lane to one goal that does not depend on the
/// vehicle (computed once per map).
#[derive(Debug, Clone, PartialEq)]
pub struct GoalRoute {
    /// The route (`route.lanes[0]` is the start lane, the last lane contains the goal).
    pub route: Route,
    /// `arc(path[-1], goal)`.
    pub goal_arc: f64,
    /// Lane heading of `path[-1]` at the goal's projection (goal type).
    pub goal_heading: f64,
    /// `path_to_goal_length + arc(path[0], pos)` (Q2 fixed skip rule).
    pub remaining: f64,
    /// `dist_along_path` offset of each route lane (Q4 fixed).
    pub lane_offsets: Vec<f64>,
    /// No lane change needed.
    pub in_correct_lane: bool,
    /// Lanes to cross and their crossing arc lengths, before recursion (for inspection).
    pub crossings: Vec<OncomingLane>,
    /// Watched lanes (crossed lanes and their predecessors within 100 m), sorted by lane.
    pub oncoming: Vec<OncomingLane>,
    /// Per route position `k`: the other positions whose lane's centreline box comes within
    /// the width of lane `k` of lane `k`'s box, ascending. For a point inside lane `k`, only
    /// these lanes can be nearer than lane `k` ([`PreparedMap::dist_along_route_seeded`]).
    pub(crate) rivals: Vec<Vec<u32>>,
    /// Per route position `k`: a lower bound of `dist_along_route` for every point that lane
    /// `k'` contains, over all `k' ≥ k` (non-decreasing in `k`; −∞ where no bound holds). The
    /// vehicle-in-front search stops at the first position whose bound rules out beating the
    /// best vehicle found so far.
    pub(crate) front_lb: Vec<f64>,
    /// The route's lanes as a bit set over the map's lane indices (bit `l % 64` of word
    /// `l / 64`), for the vehicle-in-front search.
    pub(crate) lane_bits: Vec<u64>,
    /// `(lane, first route position holding it)` for every lane of the route, in ascending
    /// lane order (the order the vehicle-in-front search meets them in [`Self::lane_bits`]).
    pub(crate) lane_first: Vec<(LaneIdx, u32)>,
    /// The watched lanes ([`Self::oncoming`]) as a bit set like [`Self::lane_bits`], for the
    /// oncoming-vehicle search.
    pub(crate) oncoming_bits: Vec<u64>,
}

impl GoalRoute {
    /// The first route position holding `lane`, if the route goes through it.
    pub(crate) fn first_position(&self, lane: LaneIdx) -> Option<usize> {
        self.lane_first
            .binary_search_by_key(&lane, |e| e.0)
            .ok()
            .map(|i| self.lane_first[i].1 as usize)
    }

    /// `path_to_goal_length` for a vehicle whose arc length on the start lane is `s0`.
    pub fn path_length(&self, s0: f64) -> f64 {
        self.remaining - s0
    }
}

/// A lane map prepared for GRIT's queries: spatial index plus eager route caches for every
/// (drivable lane, goal) pair.
#[derive(Debug, Clone)]
pub struct PreparedMap {
    /// The map.
    pub map: LaneMap,
    /// Spatial index (padded by [`CANDIDATE_RADIUS`]).
    pub index: LaneIndex,
    /// The scenario's goals in index order.
    pub goals: Vec<Goal>,
    goal_points: Vec<Point>,
    goal_lanes: Vec<Vec<LaneIdx>>,
    routes: Vec<Option<GoalRoute>>,
    /// Bounding box `[min x, min y, max x, max y]` of each lane's centreline.
    centreline_bbox: Vec<[f64; 4]>,
    /// Per lane: `(centre, half width)` of the smallest arc of directions holding every
    /// segment direction of its centreline, the half width widened by a margin above the
    /// rounding error of a lane heading (infinite when the arc is not narrow enough to use).
    lane_dirs: Vec<(f64, f64)>,
    /// Per lane: whether some goal has a route from it.
    reaches_any: Vec<bool>,
    /// Per lane: bit `g` set when goal `g` has a route from it (`None` with more than 64
    /// goals).
    reach_mask: Option<Vec<u64>>,
    /// A distance below which the nearest lane [`Self::scan_near`] projects a point onto is
    /// nearer than every other drivable lane it left out: the smaller of [`CANDIDATE_RADIUS`]
    /// and the least half width of a drivable lane under the centreline rule (see
    /// [`Self::unique_nearest`]).
    near_bound: f64,
}

/// Safety margin (metres) when a bounding-box distance rules out a lane in
/// [`PreparedMap::dist_along_route`]: far above the rounding error of a projection, so a lane
/// is skipped only when its computed |lateral| could not have won.
const BBOX_PRUNE_MARGIN: f64 = 1e-6;

/// Extra reach (metres) of [`GoalRoute`]'s rival lists, far above rounding error and
/// [`BBOX_PRUNE_MARGIN`].
const RIVAL_MARGIN: f64 = 1e-3;

/// Distance between two boxes `[min x, min y, max x, max y]` (0 when they overlap).
fn box_distance(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let dx = (a[0] - b[2]).max(b[0] - a[2]).max(0.0);
    let dy = (a[1] - b[3]).max(b[1] - a[3]).max(0.0);
    (dx * dx + dy * dy).sqrt()
}

/// [`GoalRoute::front_lb`] of a route. A point that lane `k` contains by the centreline rule
/// has |lateral| ≤ w/2 there, so the route lane with the smallest |lateral| is `k` or one of
/// its rivals `j`, and its arc length is at least −|lateral_j| ≥ −w/2 (negative only before
/// the first vertex, where |lateral| is the distance to it): `dist_along_route ≥ offset_j −
/// w/2`. Lanelet2 polygon lanes contain points farther out, so they get no bound.
fn front_lower_bounds(map: &LaneMap, lanes: &[LaneIdx], offsets: &[f64], rivals: &[Vec<u32>]) -> Vec<f64> {
    let n = lanes.len();
    debug_assert_eq!(rivals.len(), n, "one rival list per route position");
    let mut lb: Vec<f64> = (0..n)
        .map(|k| {
            let l = &map.lanes[lanes[k] as usize];
            if has_polygon(map, l) || !l.width.is_finite() {
                return f64::NEG_INFINITY;
            }
            let min_offset = rivals[k]
                .iter()
                .map(|&j| offsets[j as usize])
                .fold(offsets[k], f64::min);
            min_offset - 0.5 * l.width - RIVAL_MARGIN
        })
        .collect();
    for k in (0..n.saturating_sub(1)).rev() {
        lb[k] = lb[k].min(lb[k + 1]);
    }
    lb
}

/// `(centre, half width)` of the arc of directions that every lane heading of `pl` lies in
/// ([`heading_at`]: the direction of a chord between two points of the polyline, so a positive
/// combination of segment vectors, inside the smallest arc holding the segments' directions
/// when that arc is narrower than π), widened by a margin far above the rounding error of a
/// chord [`HEADING_EPS`] long at the polyline's coordinates. Infinite half width when the
/// polyline is too short or turns too much for the bound to be used.
fn direction_arc(pl: &Polyline) -> (f64, f64) {
    const NONE: (f64, f64) = (0.0, f64::INFINITY);
    let len = pl.arc.last().copied().unwrap_or(0.0);
    if pl.points.len() < 2 || len.is_nan() || len <= 4.0 * HEADING_EPS {
        return NONE;
    }
    let mut dirs: Vec<f64> = Vec::with_capacity(pl.points.len() - 1);
    let mut scale = 0.0f64;
    for w in pl.points.windows(2) {
        let d = w[1] - w[0];
        scale = scale
            .max(w[0].x.abs())
            .max(w[0].y.abs())
            .max(w[1].x.abs())
            .max(w[1].y.abs());
        if d.x != 0.0 || d.y != 0.0 {
            dirs.push(d.y.atan2(d.x));
        }
    }
    if dirs.is_empty() || !scale.is_finite() {
        return NONE;
    }
    dirs.sort_by(f64::total_cmp);
    // The widest gap between neighbouring directions (around the circle); the arc is the rest.
    let n = dirs.len();
    let (mut gap, mut after) = (dirs[0] + 2.0 * PI - dirs[n - 1], 0usize);
    for i in 1..n {
        if dirs[i] - dirs[i - 1] > gap {
            gap = dirs[i] - dirs[i - 1];
            after = i;
        }
    }
    let width = 2.0 * PI - gap;
    let start = dirs[after];
    let half = 0.5 * width;
    // A chord HEADING_EPS long between points rounded at this scale: its direction is off by
    // about ulp(scale) / HEADING_EPS; the margin is a hundred times that, and at least 1e-3.
    let margin = (100.0 * scale * f64::EPSILON / HEADING_EPS).max(1e-3);
    if half + margin >= 0.45 * PI {
        return NONE;
    }
    (wrap_angle(start + half), half + margin)
}

fn centreline_bbox(pl: &Polyline) -> [f64; 4] {
    let mut b = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
    for p in &pl.points {
        b[0] = b[0].min(p.x);
        b[1] = b[1].min(p.y);
        b[2] = b[2].max(p.x);
        b[3] = b[3].max(p.y);
    }
    b
}

/// The drivable lanes containing each goal's point (see [`PreparedMap::contains`]), found with
/// `index`; an error naming the map and the goal when a goal has a non-finite position or lies
/// on no drivable lane.
fn goal_lanes_of(map: &LaneMap, index: &LaneIndex, goals: &[Goal]) -> Result<Vec<Vec<LaneIdx>>, MapError> {
    let mut out = Vec::with_capacity(goals.len());
    for (gi, g) in goals.iter().enumerate() {
        if !g.x.is_finite() || !g.y.is_finite() {
            return Err(MapError::Query(format!(
                "{}: goal {} ({gi}) has a non-finite position",
                map.meta.path.display(),
                g.name
            )));
        }
        let p = Point::new(g.x, g.y);
        let lanes: Vec<LaneIdx> = index
            .lanes_near(&p)
            .iter()
            .copied()
            .filter(|&l| map.lanes[l as usize].drivable && lane_contains(map, l, &p))
            .collect();
        if lanes.is_empty() {
            return Err(MapError::Query(format!(
                "{}: goal {} at ({}, {}) lies on no drivable lane",
                map.meta.path.display(),
                g.name,
                g.x,
                g.y
            )));
        }
        out.push(lanes);
    }
    Ok(out)
}

/// Whether lane `lane` of `map` contains `p` ([`PreparedMap::contains`]).
#[inline]
fn lane_contains(map: &LaneMap, lane: LaneIdx, p: &Point) -> bool {
    let l = &map.lanes[lane as usize];
    if has_polygon(map, l) {
        return point_in_polygon(&l.left_border, &l.right_border, p);
    }
    let (_, lat, beyond) = project_polyline(&l.centreline, p);
    !beyond && lat.abs() <= 0.5 * l.width
}

/// Checks that every goal lies on a drivable lane of `map`, as [`PreparedMap::new`] does, without
/// preparing the routes (only the lane index is built): the same error, naming the map and the
/// goal, for a goal with a non-finite position or on no drivable lane.
pub fn check_goals(map: &LaneMap, goals: &[Goal]) -> Result<(), MapError> {
    goal_lanes(map, goals).map(|_| ())
}

/// The drivable lanes containing each goal's point, with [`check_goals`]'s errors.
pub fn goal_lanes(map: &LaneMap, goals: &[Goal]) -> Result<Vec<Vec<LaneIdx>>, MapError> {
    let index = LaneIndex::new(map, CANDIDATE_RADIUS, DEFAULT_CELL);
    goal_lanes_of(map, &index, goals)
}

impl PreparedMap {
    /// Prepares `map` for the given goals. Fails when a goal lies on no drivable lane (it
    /// could never be reached) or has a non-finite position.
    pub fn new(map: LaneMap, goals: &[Goal]) -> Result<Self, MapError> {
        let index = LaneIndex::new(&map, CANDIDATE_RADIUS, DEFAULT_CELL);
        let mut pm = PreparedMap {
            map,
            index,
            goals: goals.to_vec(),
            goal_points: goals.iter().map(|g| Point::new(g.x, g.y)).collect(),
            goal_lanes: Vec::new(),
            routes: Vec::new(),
            centreline_bbox: Vec::new(),
            lane_dirs: Vec::new(),
            reaches_any: Vec::new(),
            reach_mask: None,
            near_bound: CANDIDATE_RADIUS,
        };
        pm.near_bound = pm
            .map
            .lanes
            .iter()
            .filter(|l| l.drivable && !has_polygon(&pm.map, l))
            .fold(CANDIDATE_RADIUS, |b, l| b.min(0.5 * l.width));
        pm.lane_dirs = pm
            .map
            .lanes
            .iter()
            .map(|l| direction_arc(&l.centreline))
            .collect();
        pm.centreline_bbox = pm
            .map
            .lanes
            .iter()
            .map(|l| centreline_bbox(&l.centreline))
            .collect();
        pm.goal_lanes = goal_lanes_of(&pm.map, &pm.index, goals)?;
        let ng = goals.len();
        let nl = pm.map.lanes.len();
        let mut routes = Vec::with_capacity(nl * ng);
        for l in 0..nl as LaneIdx {
            if !pm.map.lanes[l as usize].drivable {
                routes.extend((0..ng).map(|_| None));
                continue;
            }
            let sp = route::shortest_paths(&pm.map, l);
            for gi in 0..ng {
                routes.push(pm.build_goal_route(&sp, gi));
            }
        }
        pm.routes = routes;
        pm.reaches_any = (0..nl)
            .map(|l| pm.routes[l * ng..(l + 1) * ng].iter().any(Option::is_some))
            .collect();
        pm.reach_mask = (ng <= 64).then(|| {
            (0..nl)
                .map(|l| {
                    pm.routes[l * ng..(l + 1) * ng]
                        .iter()
                        .enumerate()
                        .filter(|(_, r)| r.is_some())
                        .fold(0u64, |m, (g, _)| m | 1 << g)
                })
                .collect()
        });
        Ok(pm)
    }

    /// Number of goals.
    pub fn num_goals(&self) -> usize {
        self.goals.len()
    }

    /// The goal point of goal `g`.
    pub fn goal_point(&self, g: usize) -> Point {
        self.goal_points[g]
    }

    /// The drivable lanes containing goal `g`'s point.
    pub fn goal_lanes(&self, g: usize) -> &[LaneIdx] {
        &self.goal_lanes[g]
    }

    /// Whether `gr` is one of this map's cached routes (not a copy): per-map data such as its
    /// rival lists then belong to it, and caches may key it by address.
    pub fn owns_route(&self, gr: &GoalRoute) -> bool {
        // A `GoalRoute` lying inside the table's buffer can only be one of its entries.
        let r = self.routes.as_ptr_range();
        let p = gr as *const GoalRoute as *const Option<GoalRoute>;
        r.contains(&p)
    }

    /// The cached route from `lane` to goal `g` (`None`: unreachable or unknown lane/goal).
    pub fn route(&self, lane: LaneIdx, g: usize) -> Option<&GoalRoute> {
        if g >= self.goals.len() {
            return None;
        }
        self.routes
            .get(lane as usize * self.goals.len() + g)
            .and_then(|r| r.as_ref())
    }

    /// Projects `p` onto lane `lane`.
    ///
    /// # Panics
    /// If `lane` is not a lane of the map (like slice indexing).
    pub fn project(&self, lane: LaneIdx, p: &Point) -> Projection {
        project(&self.map.lanes[lane as usize].centreline, p)
    }

    /// Whether lane `lane` contains `p`, with the projection when it does (the lane heading
    /// is computed only for containing lanes). Same result as [`Self::contains`] followed by
    /// [`Self::project`].
    ///
    /// # Panics
    /// If `lane` is not a lane of the map (like slice indexing).
    pub fn project_if_contained(&self, lane: LaneIdx, p: &Point) -> Option<Projection> {
        self.project_if_contained_with(lane, p, |l| {
            project_polyline(&self.map.lanes[l as usize].centreline, p)
        })
    }

    /// [`Self::project_if_contained`] with the centreline projection of `p` supplied by
    /// `proj(lane)`, which must return `project_polyline(centreline, p)` (a per-frame memo
    /// does: [`crate::features::FrameView`]). The lane heading is computed here.
    pub fn project_if_contained_with(
        &self,
        lane: LaneIdx,
        p: &Point,
        proj: impl FnOnce(LaneIdx) -> (f64, f64, bool),
    ) -> Option<Projection> {
        let pr = self.contained_projection_with(lane, p, proj)?;
        Some(Projection {
            heading: heading_at(&self.map.lanes[lane as usize].centreline, pr.s),
            ..pr
        })
    }

    /// [`Self::project_if_contained_with`] without the lane heading (left NaN): whether lane
    /// `lane` contains `p`, with the arc length and lateral offset when it does.
    pub fn contained_projection_with(
        &self,
        lane: LaneIdx,
        p: &Point,
        proj: impl FnOnce(LaneIdx) -> (f64, f64, bool),
    ) -> Option<Projection> {
        let l = &self.map.lanes[lane as usize];
        let polygon = has_polygon(&self.map, l);
        if !polygon {
            // Centreline rule: containment needs |lateral| <= width/2, and |lateral| is at
            // least the distance to the centreline's bounding box; skip the projection when
            // that distance exceeds width/2 by more than rounding error.
            if self.box_farther_than(lane, p, 0.5 * l.width + BBOX_PRUNE_MARGIN) {
                return None;
            }
        }
        let (s, lateral, beyond_ends) = proj(lane);
        let proj = Projection {
            s,
            lateral,
            heading: f64::NAN,
            beyond_ends,
        };
        self.contains_projected(lane, p, &proj).then_some(proj)
    }

    /// Whether `p` is farther than `lim` from the bounding box of `lane`'s centreline.
    fn box_farther_than(&self, lane: LaneIdx, p: &Point, lim: f64) -> bool {
        self.box_distance2(lane, p) > lim * lim
    }

    /// The squared distance from `p` to the bounding box of `lane`'s centreline.
    fn box_distance2(&self, lane: LaneIdx, p: &Point) -> f64 {
        let b = &self.centreline_bbox[lane as usize];
        let dx = (b[0] - p.x).max(p.x - b[2]).max(0.0);
        let dy = (b[1] - p.y).max(p.y - b[3]).max(0.0);
        dx * dx + dy * dy
    }

    /// Whether every lane heading of `lane` is farther than the candidate angle from
    /// `heading` (its headings lie within `half` of `centre`), so that it cannot be a
    /// candidate (a NaN heading rules nothing out).
    fn facing_away(&self, lane: LaneIdx, heading: f64) -> bool {
        let (centre, half) = self.lane_dirs[lane as usize];
        wrap_angle(heading - centre).abs() > half + CANDIDATE_MAX_ANGLE
    }

    /// Whether lane `lane` contains `p` (see the module docs).
    ///
    /// # Panics
    /// If `lane` is not a lane of the map (like slice indexing).
    pub fn contains(&self, lane: LaneIdx, p: &Point) -> bool {
        lane_contains(&self.map, lane, p)
    }

    /// Whether lane `lane` contains a point whose projection onto it is already known.
    ///
    /// # Panics
    /// If `lane` is not a lane of the map (like slice indexing).
    pub fn contains_projected(&self, lane: LaneIdx, p: &Point, proj: &Projection) -> bool {
        let l = &self.map.lanes[lane as usize];
        if has_polygon(&self.map, l) {
            return point_in_polygon(&l.left_border, &l.right_border, p);
        }
        !proj.beyond_ends && proj.lateral.abs() <= 0.5 * l.width
    }

    /// Distance from `p` to lane `lane` (0 inside; see the module docs).
    ///
    /// # Panics
    /// If `lane` is not a lane of the map (like slice indexing).
    pub fn lane_distance(&self, lane: LaneIdx, p: &Point, proj: &Projection) -> f64 {
        let l = &self.map.lanes[lane as usize];
        if has_polygon(&self.map, l) {
            if point_in_polygon(&l.left_border, &l.right_border, p) {
                return 0.0;
            }
            let mut d = f64::INFINITY;
            for b in [&l.left_border, &l.right_border] {
                for w in b.windows(2) {
                    d = d.min(seg_dist(&w[0], &w[1], p));
                }
            }
            d = d.min(seg_dist(&l.left_border[0], &l.right_border[0], p));
            d = d.min(seg_dist(
                l.left_border.last().unwrap_or(&l.left_border[0]),
                l.right_border.last().unwrap_or(&l.right_border[0]),
                p,
            ));
            return d;
        }
        if !proj.beyond_ends && proj.lateral.abs() <= 0.5 * l.width {
            0.0
        } else {
            // Distance to the lane rectangle: past an end, the overshoot along the end
            // segment combined with the lateral excess over the half width.
            let c = &l.centreline;
            if proj.beyond_ends {
                let n = c.points.len();
                let (end, dir) = if proj.s < 0.0 {
                    (c.points[0], c.points[1] - c.points[0])
                } else {
                    (c.points[n - 1], c.points[n - 1] - c.points[n - 2])
                };
                let dn = dir.norm();
                let v = p - end;
                let (along, perp) = if dn > 0.0 {
                    ((v.dot(&dir) / dn).abs(), ((dir.x * v.y - dir.y * v.x) / dn).abs())
                } else {
                    (v.norm(), 0.0)
                };
                let e = (perp - 0.5 * l.width).max(0.0);
                return (along * along + e * e).sqrt();
            }
            let dist = proj.lateral.abs();
            (dist - 0.5 * l.width).max(0.0)
        }
    }

    /// Candidate start lanes for a pose, best first (see the module docs).
    pub fn candidate_lanes(&self, p: &Point, heading: f64) -> Vec<Candidate> {
        let mut out = Vec::new();
        self.candidate_lanes_into(p, heading, &mut out);
        out
    }

    /// [`Self::candidate_lanes`] into a reusable buffer (cleared first).
    pub fn candidate_lanes_into(&self, p: &Point, heading: f64, out: &mut Vec<Candidate>) {
        self.candidate_lanes_with(
            p,
            heading,
            out,
            |l| project_polyline(&self.map.lanes[l as usize].centreline, p),
            |l, s| heading_at(&self.map.lanes[l as usize].centreline, s),
        );
    }

    /// [`Self::candidate_lanes_into`] with the centreline projection of `p` supplied by
    /// `proj(lane)` (must equal `project_polyline(centreline, p)`) and the lane heading by
    /// `lane_heading(lane, s)` (must equal `heading_at(centreline, s)`), so that a per-frame
    /// memo ([`crate::features::FrameView`]) can share projections between queries. Same
    /// result as [`Self::candidate_lanes_into`].
    pub fn candidate_lanes_with(
        &self,
        p: &Point,
        heading: f64,
        out: &mut Vec<Candidate>,
        proj: impl FnMut(LaneIdx) -> (f64, f64, bool),
        lane_heading: impl FnMut(LaneIdx, f64) -> f64,
    ) {
        self.candidates_filtered(p, heading, out, proj, lane_heading, |_| true);
    }

    /// [`Self::candidate_lanes_with`] without the lanes from which no goal is reachable:
    /// the candidates that can be a start lane. [`crate::goals::reachable_from_candidates`]
    /// gives the same goals from these as from all candidates (a lane with no route is never
    /// chosen, and the order of the others is the same), for less work.
    pub fn start_candidates_with(
        &self,
        p: &Point,
        heading: f64,
        out: &mut Vec<Candidate>,
        proj: impl FnMut(LaneIdx) -> (f64, f64, bool),
        lane_heading: impl FnMut(LaneIdx, f64) -> f64,
    ) {
        self.candidates_filtered(p, heading, out, proj, lane_heading, |l| {
            self.reaches_any[l as usize]
        });
    }

    fn candidates_filtered(
        &self,
        p: &Point,
        heading: f64,
        out: &mut Vec<Candidate>,
        mut proj: impl FnMut(LaneIdx) -> (f64, f64, bool),
        mut lane_heading: impl FnMut(LaneIdx, f64) -> f64,
        keep: impl Fn(LaneIdx) -> bool,
    ) {
        out.clear();
        if !p.x.is_finite() || !p.y.is_finite() || !heading.is_finite() {
            return;
        }
        for &lane in self.index.lanes_near(p) {
            if !keep(lane) {
                continue;
            }
            if let Some(c) = self.candidate(lane, p, heading, &mut proj, &mut lane_heading) {
                out.push(c);
            }
        }
        out.sort_by(candidate_order);
    }

    /// Whether `lane` is a candidate start lane for the pose (`p`, `heading`; both finite),
    /// with the candidate when it is.
    fn candidate(
        &self,
        lane: LaneIdx,
        p: &Point,
        heading: f64,
        proj: &mut impl FnMut(LaneIdx) -> (f64, f64, bool),
        lane_heading: &mut impl FnMut(LaneIdx, f64) -> f64,
    ) -> Option<Candidate> {
        let (mut pr, distance) = self.candidate_distance(lane, p, heading, proj)?;
        // The lane heading is only needed once the distance test passes (it depends on
        // the arc length alone, so computing it later changes nothing).
        pr.heading = lane_heading(lane, pr.s);
        let angle = wrap_angle(heading - pr.heading);
        if angle.abs() >= CANDIDATE_MAX_ANGLE {
            return None;
        }
        Some(Candidate {
            lane,
            distance,
            angle,
            projection: pr,
        })
    }

    /// The candidate tests before the lane heading: `lane` drivable, not ruled out by its
    /// directions, and nearer than [`CANDIDATE_RADIUS`]; the projection (heading NaN) and the
    /// lane distance when it passes.
    fn candidate_distance(
        &self,
        lane: LaneIdx,
        p: &Point,
        heading: f64,
        proj: &mut impl FnMut(LaneIdx) -> (f64, f64, bool),
    ) -> Option<(Projection, f64)> {
        let l = &self.map.lanes[lane as usize];
        if !l.drivable {
            return None;
        }
        // A heading farther than the maximum angle from every lane heading fails the angle test.
        if self.facing_away(lane, heading) {
            return None;
        }
        // Centreline rule (not Lanelet2 polygons): the lane distance is at least the
        // distance to the centreline's bounding box minus half the width, so a lane whose
        // box is farther than the candidate radius plus half the width (plus a margin
        // above rounding error) cannot pass the test below: skip its projection.
        let polygon = has_polygon(&self.map, l);
        if !polygon && self.box_farther_than(lane, p, CANDIDATE_RADIUS + 0.5 * l.width + BBOX_PRUNE_MARGIN) {
            return None;
        }
        let (s, lateral, beyond_ends) = proj(lane);
        let pr = Projection {
            s,
            lateral,
            heading: f64::NAN,
            beyond_ends,
        };
        let distance = self.lane_distance(lane, p, &pr);
        (distance < CANDIDATE_RADIUS).then_some((pr, distance))
    }

    /// One pass over the drivable lanes near `p` that answers, for each, both the containment
    /// test ([`Self::contained_projection_with`]) and, when `want_candidates`, the start
    /// candidate test ([`Self::start_candidates_with`]) for `heading`, projecting each lane at
    /// most once. Appends to `near` every lane it projected (in
    /// [`crate::map::LaneIndex::lanes_near`] order), with [`NearLane::aligned`] for the lanes
    /// containing `p`, and to `cands` the start candidates, sorted as
    /// [`Self::start_candidates_with`] sorts them. Same projections, containment and candidates
    /// as those functions, bit for bit. The lane heading is computed once per lane, only for
    /// the lanes containing `p` or within the candidate distance, and from the projection's
    /// segment ([`heading_chord_from`]).
    pub(crate) fn scan_near(
        &self,
        p: &Point,
        heading: f64,
        want_candidates: bool,
        near: &mut Vec<NearLane>,
        cands: &mut Vec<Candidate>,
    ) {
        let from = cands.len();
        let finite = p.x.is_finite() && p.y.is_finite();
        let want = (want_candidates && finite && heading.is_finite()).then_some(heading);
        for &lane in self.index.lanes_near(p) {
            let l = &self.map.lanes[lane as usize];
            if !l.drivable {
                continue;
            }
            let polygon = has_polygon(&self.map, l);
            // The box tests of `contained_projection_with` and `candidate_distance` from one
            // box distance.
            let d2 = self.box_distance2(lane, p);
            let farther = |lim: f64| d2 > lim * lim;
            let may_contain = polygon || !farther(0.5 * l.width + BBOX_PRUNE_MARGIN);
            let may_cand = want.is_some_and(|h| {
                self.reaches_any[lane as usize]
                    && (polygon || !farther(CANDIDATE_RADIUS + 0.5 * l.width + BBOX_PRUNE_MARGIN))
                    && !self.facing_away(lane, h)
            });
            if !may_contain && !may_cand {
                continue;
            }
            let (s, lateral, beyond_ends, seg) = project_polyline_seg(&l.centreline, p);
            let pr = Projection {
                s,
                lateral,
                heading: f64::NAN,
                beyond_ends,
            };
            let contained = may_contain && self.contains_projected(lane, p, &pr);
            let cand_distance = if may_cand {
                let d = self.lane_distance(lane, p, &pr);
                (d < CANDIDATE_RADIUS).then_some(d)
            } else {
                None
            };
            let mut aligned = false;
            if contained || cand_distance.is_some() {
                // The lane heading, once, from the chord at the projection's segment.
                let (dx, dy) = heading_chord_from(&l.centreline, s, seg);
                let h_lane = dy.atan2(dx);
                let angle = wrap_angle(heading - h_lane);
                // `|θ| ≤ π/4`, or NaN.
                aligned =
                    contained && angle.abs().partial_cmp(&FRAC_PI_4) != Some(std::cmp::Ordering::Greater);
                // As in `candidate`: kept unless `|angle| ≥ π/4` (a NaN angle is kept).
                let kept = angle.abs() < CANDIDATE_MAX_ANGLE || angle.is_nan();
                if let Some(distance) = cand_distance.filter(|_| kept) {
                    cands.push(Candidate {
                        lane,
                        distance,
                        angle,
                        projection: Projection {
                            heading: h_lane,
                            ..pr
                        },
                    });
                }
            }
            near.push(NearLane {
                lane,
                s,
                lateral,
                beyond: beyond_ends,
                contained,
                aligned,
            });
        }
        cands[from..].sort_by(candidate_order);
    }

    /// The lane of `near` (one point's lanes from [`Self::scan_near`]) with the smallest
    /// |lateral| and its arc length, when that lane is nearer to the point's centreline
    /// projection than every other drivable lane of the map: its |lateral| is below
    /// [`Self::near_bound`] and no other lane of `near` has the same |lateral|. Every drivable
    /// lane the scan leaves out is farther than that bound: a lane the spatial index does not
    /// list is farther than [`CANDIDATE_RADIUS`], and a listed one whose box test failed is
    /// farther than its half width (plus a margin). Then `dist_along_route` of the point on
    /// any route through that lane is the lane's first route offset plus that arc length
    /// ([`GoalRoute::first_position`]).
    pub(crate) fn unique_nearest(&self, near: &[NearLane]) -> Option<(LaneIdx, f64)> {
        unique_nearest_below(near, self.near_bound)
    }

    /// The number of goals reachable from a pose: goals with a route from at least one
    /// candidate lane ([`crate::goals::reachable_count`]). Tests only the lanes that could
    /// add a goal to those already found, stops once every goal is found, and decides the
    /// angle test without `atan2` away from its boundary (same answer).
    pub fn reachable_count(&self, p: &Point, heading: f64) -> usize {
        if !p.x.is_finite() || !p.y.is_finite() || !heading.is_finite() {
            return 0;
        }
        let proj = |l: LaneIdx| project_polyline(&self.map.lanes[l as usize].centreline, p);
        let Some(masks) = &self.reach_mask else {
            // More goals than mask bits: every candidate, then every goal.
            let mut cands = Vec::new();
            self.start_candidates_with(p, heading, &mut cands, proj, |l, s| {
                heading_at(&self.map.lanes[l as usize].centreline, s)
            });
            return (0..self.num_goals())
                .filter(|&g| cands.iter().any(|c| self.route(c.lane, g).is_some()))
                .count();
        };
        let all = if self.num_goals() == 64 {
            u64::MAX
        } else {
            (1u64 << self.num_goals()) - 1
        };
        let (found, _) = self.candidate_goal_masks(masks, p, heading, None, |found| found == all);
        found.count_ones() as usize
    }

    /// The union of the goal masks of the start candidates for a pose (finite), testing first
    /// `first` (any lane: skipped unless among the lanes near `p`), then the lanes near `p`
    /// that could add a goal, and stopping once `enough(found)`: `(found, the lane whose mask
    /// made it enough)`. The angle test is decided by [`within_quarter_turn`].
    fn candidate_goal_masks(
        &self,
        masks: &[u64],
        p: &Point,
        heading: f64,
        first: Option<LaneIdx>,
        enough: impl Fn(u64) -> bool,
    ) -> (u64, Option<LaneIdx>) {
        // The angle test is `|wrap(heading − lane heading)| < CANDIDATE_MAX_ANGLE`.
        const _: () = assert!(CANDIDATE_MAX_ANGLE == FRAC_PI_4);
        let near = self.index.lanes_near(p);
        let sc = heading.sin_cos();
        let mut proj = |l: LaneIdx| project_polyline(&self.map.lanes[l as usize].centreline, p);
        let mut is_candidate = |lane: LaneIdx| {
            self.candidate_distance(lane, p, heading, &mut proj)
                .is_some_and(|(pr, _)| {
                    within_quarter_turn(&self.map.lanes[lane as usize].centreline, pr.s, heading, sc)
                })
        };
        let mut found = 0u64;
        // `lanes_near` lists each lane once, in increasing order.
        let first = first.filter(|w| near.binary_search(w).is_ok());
        for lane in first.into_iter().chain(near.iter().copied()) {
            let m = masks[lane as usize];
            if m & !found == 0 || !is_candidate(lane) {
                continue;
            }
            found |= m;
            if enough(found) {
                return (found, Some(lane));
            }
        }
        (found, None)
    }

    /// Whether more than one goal is reachable from a pose: `reachable_count(p, heading) > 1`,
    /// the test of the multi-goal prefix. `witness` carries a start lane from which several
    /// goals have routes between calls for the same vehicle: when that lane is still among the
    /// lanes near `p` and still a start candidate, the answer is yes after testing it alone;
    /// otherwise the lanes are tested as in [`Self::reachable_count`], stopping at the second
    /// goal, and `witness` is set to the candidate lane that proved it (or cleared). Any
    /// `witness` gives the same answer: it only chooses which lane is tested first.
    pub fn several_goals_reachable(&self, p: &Point, heading: f64, witness: &mut Option<LaneIdx>) -> bool {
        if !p.x.is_finite() || !p.y.is_finite() || !heading.is_finite() {
            *witness = None;
            return false;
        }
        let Some(masks) = &self.reach_mask else {
            return self.reachable_count(p, heading) > 1;
        };
        let several = |found: u64| found.count_ones() >= 2;
        let (found, lane) = self.candidate_goal_masks(masks, p, heading, *witness, several);
        // A witness only where one lane's goals suffice.
        *witness = lane.filter(|&l| several(masks[l as usize]));
        several(found)
    }

    /// The drivable lanes containing `p`, in lane order.
    pub fn lanes_containing(&self, p: &Point) -> Vec<LaneIdx> {
        self.index
            .lanes_near(p)
            .iter()
            .copied()
            .filter(|&l| self.map.lanes[l as usize].drivable && self.contains(l, p))
            .collect()
    }

    /// Path length from a pose on `lane` to goal `g` along the cached route.
    pub fn path_length(&self, lane: LaneIdx, g: usize, p: &Point) -> Option<f64> {
        let r = self.route(lane, g)?;
        Some(r.path_length(self.project(lane, p).s))
    }

    /// `dist_along_path` of `p` along a route (Q4 fixed; see the module docs), with the
    /// projection on every route lane computed here.
    pub fn dist_along_route(&self, gr: &GoalRoute, p: &Point) -> f64 {
        self.dist_along_route_with(gr, p, |l| {
            project_polyline(&self.map.lanes[l as usize].centreline, p)
        })
    }

    /// [`Self::dist_along_route`] with the centreline projection of `p` supplied by
    /// `proj(lane)` (must equal `project_polyline(centreline, p)`; a per-frame memo does).
    pub fn dist_along_route_with(
        &self,
        gr: &GoalRoute,
        p: &Point,
        proj: impl FnMut(LaneIdx) -> (f64, f64, bool),
    ) -> f64 {
        self.dist_along_route_seeded(gr, p, None, proj)
    }

    /// [`Self::dist_along_route_with`], evaluating route lane `seed` (an index into
    /// `gr.route.lanes`, typically a lane known to contain `p`) first so that the bounding-box
    /// test prunes most other lanes. Same result for any seed: the route lane with the smallest
    /// |lateral| wins, the first in route order on a tie, as in [`Self::dist_along_route`].
    /// The rival lists are those of the route as this map built it: for a route whose lanes were
    /// changed afterwards, use [`Self::dist_along_route`].
    pub fn dist_along_route_seeded(
        &self,
        gr: &GoalRoute,
        p: &Point,
        seed: Option<usize>,
        mut proj: impl FnMut(LaneIdx) -> (f64, f64, bool),
    ) -> f64 {
        let lanes = &gr.route.lanes;
        let mut best = f64::INFINITY;
        let mut best_k = usize::MAX;
        let mut val = 0.0;
        let mut only_rivals = false;
        if let Some(k) = seed.filter(|&k| k < lanes.len()) {
            let (s, lateral, _) = proj(lanes[k]);
            if lateral.abs() < best {
                best = lateral.abs();
                best_k = k;
                val = gr.lane_offsets[k] + s;
            }
            // Within half its width of lane k, p is within the width (plus a margin) of lane
            // k's box, so a lane whose box is farther from that box than the width plus the
            // margin is farther from p than `best` and would be pruned below: only the rivals
            // of k need a look.
            only_rivals =
                best <= 0.5 * self.map.lanes[lanes[k] as usize].width && gr.rivals.len() == lanes.len();
        }
        let all = 0..lanes.len() as u32;
        let order: &mut dyn Iterator<Item = u32> = if only_rivals {
            &mut gr.rivals[best_k].iter().copied()
        } else {
            &mut all.clone()
        };
        for k in order {
            let k = k as usize;
            let l = lanes[k];
            if k == best_k {
                continue;
            }
            // A lane whose centreline bounding box is farther than the best |lateral| so far
            // (plus a margin above rounding error) cannot beat it: skip its projection. The
            // result is the same as projecting onto every lane.
            if best.is_finite() && self.box_farther_than(l, p, best + BBOX_PRUNE_MARGIN) {
                continue;
            }
            // Only arc length and lateral offset are used: no lane heading needed.
            let (s, lateral, _) = proj(l);
            let a = lateral.abs();
            // Strictly smaller wins; an equal one wins only from an earlier route position
            // (possible only after a seed), so ties go to the first lane in route order.
            if a < best || (a == best && k < best_k) {
                best = a;
                best_k = k;
                val = gr.lane_offsets[k] + s;
            }
        }
        val
    }

    fn build_goal_route(&self, sp: &route::ShortestPaths, gi: usize) -> Option<GoalRoute> {
        let gp = self.goal_points[gi];
        let mut best: Option<Route> = None;
        for &gl in &self.goal_lanes[gi] {
            if let Some(r) = sp.route_to(&self.map, gl) {
                if best.as_ref().is_none_or(|b| r.length2d < b.length2d) {
                    best = Some(r);
                }
            }
        }
        let route = best?;
        let lanes = &route.lanes;
        let n = lanes.len();
        let last = &self.map.lanes[lanes[n - 1] as usize];
        let gproj = project(&last.centreline, &gp);
        let goal_arc = gproj.s;
        let goal_heading = gproj.heading;
        // Q2 fixed: skip path[i] (i ≥ 1) when it is a lateral neighbour of path[i − 1].
        let mut remaining = goal_arc;
        for i in 0..n - 1 {
            if i >= 1 && is_lateral_neighbour(&self.map, lanes[i], lanes[i - 1]) {
                continue;
            }
            remaining += self.map.lanes[lanes[i] as usize].length();
        }
        // Q4 fixed: offsets skip the lane changed from.
        let mut lane_offsets = Vec::with_capacity(n);
        let mut acc = 0.0;
        for k in 0..n {
            lane_offsets.push(acc);
            if k + 1 < n && !is_lateral_neighbour(&self.map, lanes[k], lanes[k + 1]) {
                acc += self.map.lanes[lanes[k] as usize].length();
            }
        }
        let in_correct_lane = route.no_lane_change();
        let (crossings, oncoming) = self.lanes_to_cross(lanes);
        let rivals: Vec<Vec<u32>> = (0..n)
            .map(|k| {
                let bk = &self.centreline_bbox[lanes[k] as usize];
                let reach = self.map.lanes[lanes[k] as usize].width.max(0.0) + RIVAL_MARGIN;
                (0..n)
                    .filter(|&j| {
                        j != k && box_distance(bk, &self.centreline_bbox[lanes[j] as usize]) <= reach
                    })
                    .map(|j| j as u32)
                    .collect()
            })
            .collect();
        let front_lb = front_lower_bounds(&self.map, lanes, &lane_offsets, &rivals);
        let bits = |lanes: &mut dyn Iterator<Item = LaneIdx>| {
            let mut b = vec![0u64; self.map.lanes.len().div_ceil(64)];
            for l in lanes {
                b[l as usize / 64] |= 1 << (l % 64);
            }
            b
        };
        let lane_bits = bits(&mut route.lanes.iter().copied());
        let mut lane_first: Vec<(LaneIdx, u32)> = Vec::with_capacity(route.lanes.len());
        for (k, &l) in route.lanes.iter().enumerate() {
            if !route.lanes[..k].contains(&l) {
                lane_first.push((l, k as u32));
            }
        }
        lane_first.sort_unstable();
        let oncoming_bits = bits(&mut oncoming.iter().map(|w| w.lane));
        Some(GoalRoute {
            route,
            goal_arc,
            goal_heading,
            remaining,
            lane_offsets,
            in_correct_lane,
            crossings,
            oncoming,
            rivals,
            front_lb,
            lane_bits,
            lane_first,
            oncoming_bits,
        })
    }

    /// Successors of `start` up to [`FOLLOWING_DEPTH`] hops, `start` included (Q3 fixed: the
    /// deepest level is included too).
    pub fn following(&self, start: LaneIdx) -> Vec<LaneIdx> {
        let mut seen = vec![start];
        let mut frontier = vec![start];
        for _ in 0..FOLLOWING_DEPTH {
            let mut next = Vec::new();
            for &l in &frontier {
                for &s in &self.map.lanes[l as usize].successors {
                    if !seen.contains(&s) {
                        seen.push(s);
                        next.push(s);
                    }
                }
            }
            if next.is_empty() {
                break;
            }
            frontier = next;
        }
        seen.sort_unstable();
        seen
    }

    fn lanes_to_cross(&self, path: &[LaneIdx]) -> (Vec<OncomingLane>, Vec<OncomingLane>) {
        let map = &self.map;
        let following = self.following(path[0]);
        let admissible = |l: LaneIdx, other: LaneIdx| -> bool {
            let o = &map.lanes[other as usize];
            if !o.drivable || path.contains(&other) || following.binary_search(&other).is_ok() {
                return false;
            }
            let lp = &map.lanes[l as usize].predecessors;
            lp.is_empty() || *lp != o.predecessors
        };
        let has_line = |other: LaneIdx| -> bool {
            let o = &map.lanes[other as usize];
            let line = |m: Marking| !matches!(m, Marking::Virtual | Marking::Unknown);
            line(o.left_marking) || line(o.right_marking)
        };
        let mut crossed = false;
        let mut crossings: BTreeMap<LaneIdx, f64> = BTreeMap::new();
        for (i, &l) in path.iter().enumerate() {
            let lane = &map.lanes[l as usize];
            // A yield applies where the lane ends: only when the route leaves it through its
            // end (not by a lane change) or ends on it.
            let leaves_by_end = path
                .get(i + 1)
                .is_none_or(|&next| !is_lateral_neighbour(map, l, next));
            let conflicts = map.conflicts.get(l as usize).map(|c| c.as_slice()).unwrap_or(&[]);
            if crossed && lane.predecessors.len() > 1 {
                crossed = false;
            }
            if !crossed {
                let crosses_line = conflicts
                    .iter()
                    .any(|c| c.kind == ConflictKind::Crossing && admissible(l, c.other) && has_line(c.other));
                if (lane.yields && leaves_by_end) || crosses_line {
                    crossed = true;
                }
            }
            if crossed {
                for c in conflicts {
                    if admissible(l, c.other) {
                        let e = crossings.entry(c.other).or_insert(f64::INFINITY);
                        if c.s_other < *e {
                            *e = c.s_other;
                        }
                    }
                }
            }
        }
        let crossing_list: Vec<OncomingLane> = crossings
            .iter()
            .map(|(&lane, &offset)| OncomingLane { lane, offset })
            .collect();
        // Recurse into predecessors while the offset is below 100 m; keep the smallest offset.
        let mut watched: BTreeMap<LaneIdx, f64> = BTreeMap::new();
        let mut stack: Vec<(LaneIdx, f64)> = crossing_list.iter().map(|c| (c.lane, c.offset)).collect();
        stack.reverse();
        while let Some((lane, off)) = stack.pop() {
            match watched.get(&lane) {
                Some(&o) if o <= off => continue,
                _ => {
                    watched.insert(lane, off);
                }
            }
            if off < ONCOMING_MAX_DIST {
                for &p in map.lanes[lane as usize].predecessors.iter().rev() {
                    let pl = &map.lanes[p as usize];
                    if pl.drivable {
                        stack.push((p, off + pl.length()));
                    }
                }
            }
        }
        let oncoming = watched
            .into_iter()
            .map(|(lane, offset)| OncomingLane { lane, offset })
            .collect();
        (crossing_list, oncoming)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The formula `wrap_angle` computes, with the library remainder on every input.
    fn wrap_reference(a: f64) -> f64 {
        let r = (a + PI).rem_euclid(2.0 * PI) - PI;
        if r <= -PI {
            r + 2.0 * PI
        } else {
            r
        }
    }

    #[test]
    fn unique_nearest_needs_a_strict_minimum_below_the_bound() {
        let nl = |lane: LaneIdx, lateral: f64| NearLane {
            lane,
            s: 10.0 + lane as f64,
            lateral,
            beyond: false,
            contained: false,
            aligned: false,
        };
        let got = |near: &[NearLane]| unique_nearest_below(near, 1.6);
        assert_eq!(got(&[nl(4, 0.5)]), Some((4, 14.0)));
        // The smallest |lateral| wins in any order; its sign does not matter.
        assert_eq!(got(&[nl(1, 0.9), nl(2, -0.3), nl(3, 0.4)]), Some((2, 12.0)));
        assert_eq!(got(&[nl(3, 0.4), nl(2, -0.3), nl(1, 0.9)]), Some((2, 12.0)));
        // A tie (|−0.7| = |0.7|) leaves the route order to decide: no answer here.
        assert_eq!(got(&[nl(1, 0.7), nl(2, -0.7)]), None);
        assert_eq!(got(&[nl(1, 0.7), nl(3, 0.2), nl(2, -0.7)]), Some((3, 13.0)));
        // At or above the bound, a lane the scan left out could be nearer.
        assert_eq!(got(&[nl(1, 1.6)]), None);
        assert_eq!(got(&[nl(1, 2.0), nl(2, 1.7)]), None);
        // NaN laterals never win; nothing near, no answer.
        assert_eq!(got(&[nl(1, f64::NAN), nl(2, 0.2)]), Some((2, 12.0)));
        assert_eq!(got(&[nl(1, f64::NAN)]), None);
        assert_eq!(got(&[]), None);
    }

    #[test]
    fn wrap_angle_fast_path_keeps_the_bits_at_the_edges() {
        let edges = [
            0.0,
            -0.0,
            PI,
            -PI,
            PI - 1e-16,
            -PI + 1e-16,
            std::f64::consts::TAU,
            -std::f64::consts::TAU,
            3.0 * PI,
            -3.0 * PI,
            f64::MIN_POSITIVE,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NAN,
        ];
        for a in edges
            .into_iter()
            .chain(edges.iter().map(|&e| f64::from_bits(e.to_bits().wrapping_add(1))))
        {
            assert_eq!(wrap_angle(a).to_bits(), wrap_reference(a).to_bits(), "a = {a:e}");
        }
    }

    #[test]
    fn quarter_turn_test_equals_the_atan2_formula() {
        // Chords in every direction, headings at every angle to them and within 1e-15 to
        // 1e-3 rad of the ±π/4 boundary: the same answer as the formula.
        let pl = Polyline::new(vec![Point::new(0.0, 0.0), Point::new(10.0, 0.0)]);
        let mut rng = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut near = 0;
        for i in 0..200_000 {
            let a = (next() - 0.5) * 2.0 * PI;
            let r = 1.0 + 1e4 * next();
            let c = Point::new(r * next(), -r * next());
            let d = Point::new(c.x + 20.0 * a.cos(), c.y + 20.0 * a.sin());
            let pl = if i % 2 == 0 {
                Polyline::new(vec![c, d])
            } else {
                pl.clone()
            };
            let s = next() * 20.0;
            let lane_h = heading_at(&pl, s);
            let h = if i % 3 == 0 {
                (next() - 0.5) * 2.0 * PI
            } else {
                near += 1;
                let side = if next() < 0.5 { FRAC_PI_4 } else { -FRAC_PI_4 };
                wrap_angle(lane_h + side + (next() - 0.5) * 10f64.powf(-15.0 + 12.0 * next()))
            };
            let want = wrap_angle(h - lane_h).abs() < FRAC_PI_4;
            assert_eq!(
                within_quarter_turn(&pl, s, h, h.sin_cos()),
                want,
                "h {h} lane {lane_h}"
            );
        }
        assert!(near > 100_000);
        // Headings far outside (−π, π], where `heading − lane heading` rounds by up to 1e-6
        // rad, around the angles where that rounded difference crosses π/4: the formula's
        // answer (the chord, from the exact sine and cosine, can differ there).
        let lane_h = heading_at(&pl, 1.0);
        for k in 0..400 {
            let turns = (1e9 + 7919.0 * k as f64).round() * if k % 2 == 0 { 1.0 } else { -1.0 };
            let mut h = lane_h + FRAC_PI_4 + 2.0 * PI * turns;
            for _ in 0..4 {
                h = h.next_down();
            }
            for _ in 0..8 {
                let want = wrap_angle(h - lane_h).abs() < FRAC_PI_4;
                assert_eq!(within_quarter_turn(&pl, 1.0, h, h.sin_cos()), want, "h {h}");
                h = h.next_up();
            }
        }
        for h in [f64::INFINITY, f64::NAN] {
            assert!(!within_quarter_turn(&pl, 1.0, h, h.sin_cos()), "h {h}");
        }
    }

    #[test]
    fn chords_from_a_segment_guess_equal_the_binary_search() {
        // Polylines with zero-length segments and repeated points; arc lengths at vertices,
        // just beside them, beyond both ends, NaN; every guess: the same points and chords.
        let lines = [
            vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)],
            vec![
                Point::new(0.0, 0.0),
                Point::new(0.0, 0.0),
                Point::new(2.0, 1.0),
                Point::new(2.0, 1.0),
                Point::new(2.0, 1.0),
                Point::new(3.0, -1.0),
                Point::new(3.00005, -1.0),
                Point::new(7.0, 4.0),
            ],
            vec![Point::new(5.0, 5.0)],
            vec![Point::new(1.0, 1.0), Point::new(1.0, 1.0)],
        ];
        let mut checked = 0;
        for pts in lines {
            let pl = Polyline::new(pts);
            let len = *pl.arc.last().unwrap_or(&0.0);
            let mut ss = vec![
                -1.0,
                0.0,
                len,
                len + 1.0,
                len - HEADING_EPS,
                len - 0.5 * HEADING_EPS,
                f64::NAN,
            ];
            for &a in &pl.arc {
                for e in [0.0, 1e-12, -1e-12, HEADING_EPS, -HEADING_EPS, 0.3] {
                    ss.push(a + e);
                }
            }
            for &s in &ss {
                for guess in 0..pl.points.len() + 2 {
                    let (a, b) = (point_at(&pl, s), point_at_from(&pl, s, guess));
                    assert_eq!(
                        (a.x.to_bits(), a.y.to_bits()),
                        (b.x.to_bits(), b.y.to_bits()),
                        "s {s} guess {guess}"
                    );
                    let (c, d) = (heading_chord(&pl, s), heading_chord_from(&pl, s, guess));
                    assert_eq!(
                        (c.0.to_bits(), c.1.to_bits()),
                        (d.0.to_bits(), d.1.to_bits()),
                        "s {s} guess {guess}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 500, "{checked}");
    }

    fn points(v: &[(f64, f64)]) -> Vec<Point> {
        v.iter().map(|&(x, y)| Point::new(x, y)).collect()
    }

    fn line(v: &[(f64, f64)]) -> Polyline {
        Polyline::new(points(v))
    }

    #[test]
    fn projection_onto_a_z_shaped_polyline() {
        // (0,0) → (10,0) → (10,10) → (20,10): arc lengths 0, 10, 20, 30.
        let pl = line(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (20.0, 10.0)]);
        let cases = [
            // Inside the first and the last segment: not beyond.
            ((5.0, 1.0), (5.0, 1.0, false, 0)),
            ((15.0, 9.0), (25.0, -1.0, false, 2)),
            // Before the start (3-4-5 from the first vertex), past the end (3-4-5 from the last).
            ((-3.0, -4.0), (-3.0, -5.0, true, 0)),
            ((23.0, 14.0), (33.0, 5.0, true, 2)),
            // Exactly abeam the first and the last vertex: on the lane.
            ((0.0, 3.0), (0.0, 3.0, false, 0)),
            ((20.0, 7.0), (30.0, -3.0, false, 2)),
            // Outside the first corner, 5 m from it: past the first segment's end, but only the
            // polyline's ends are beyond; equally near the second segment, the first wins.
            ((13.0, -4.0), (10.0, -5.0, false, 0)),
        ];
        for ((x, y), want) in cases {
            let got = project_polyline_seg(&pl, &Point::new(x, y));
            assert!(
                (got.0 - want.0).abs() < 1e-12
                    && (got.1 - want.1).abs() < 1e-12
                    && (got.2, got.3) == (want.2, want.3),
                "({x}, {y}): {got:?}, want {want:?}"
            );
        }
    }

    #[test]
    fn projection_ties_go_to_the_first_segment() {
        // A U turn: (5, 2) is 2 m from the first and the last segment (arc 5 and 19).
        let pl = line(&[(0.0, 0.0), (10.0, 0.0), (10.0, 4.0), (0.0, 4.0)]);
        assert_eq!(
            project_polyline_seg(&pl, &Point::new(5.0, 2.0)),
            (5.0, 2.0, false, 0)
        );
    }

    #[test]
    fn projection_lateral_sign_on_diagonal_segments() {
        // 3-4-5 segments in the third quadrant's directions, points 2 m to the side of arc 2.5.
        let right = line(&[(3.0, -7.0), (0.0, -11.0)]);
        let (s, lateral, beyond) = project_polyline(&right, &Point::new(-0.1, -7.8));
        assert!(
            (s - 2.5).abs() < 1e-12 && (lateral + 2.0).abs() < 1e-12 && !beyond,
            "{s} {lateral}"
        );
        let left = line(&[(-5.0, 2.0), (-9.0, -1.0)]);
        let (s, lateral, beyond) = project_polyline(&left, &Point::new(-5.8, -1.1));
        assert!(
            (s - 2.5).abs() < 1e-12 && (lateral - 2.0).abs() < 1e-12 && !beyond,
            "{s} {lateral}"
        );
    }

    #[test]
    fn projection_onto_coinciding_vertices_is_the_distance_to_them() {
        let pl = line(&[(1.0, 1.0), (1.0, 1.0)]);
        let (s, lateral, _, seg) = project_polyline_seg(&pl, &Point::new(4.0, 5.0));
        assert_eq!((s, lateral, seg), (0.0, 5.0, 0));
    }

    #[test]
    fn segment_distance_before_beside_and_past_a_segment() {
        // (1,1) → (4,5) has length 5, direction (0.6, 0.8), left normal (−0.8, 0.6).
        let (a, b) = (Point::new(1.0, 1.0), Point::new(4.0, 5.0));
        let cases = [
            ((0.9, 4.2), 2.0),   // arc 2.5, 2 m to the left
            ((4.1, 1.8), 2.0),   // arc 2.5, 2 m to the right
            ((-0.8, -1.4), 3.0), // 3 m before a
            ((2.6, 9.8), 5.0),   // 3 m past b, 4 m to the left: 5 m from b
        ];
        for ((x, y), want) in cases {
            let d = seg_dist(&a, &b, &Point::new(x, y));
            assert!((d - want).abs() < 1e-12, "({x}, {y}): {d}");
        }
        // A zero-length segment: the distance to its point.
        assert!((seg_dist(&a, &a, &b) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn box_distances() {
        let (lo, hi) = ([0.0, 0.0, 1.0, 1.0], [4.0, 5.0, 6.0, 7.0]);
        // 3 apart in x, 4 in y, in either order.
        assert_eq!(box_distance(&lo, &hi), 5.0);
        assert_eq!(box_distance(&hi, &lo), 5.0);
        // Overlapping in y: the x gap only; overlapping in both: 0.
        assert_eq!(box_distance(&[-2.0, -1.0, 2.0, 2.0], &[5.0, 1.0, 6.0, 3.0]), 3.0);
        assert_eq!(box_distance(&[5.0, 1.0, 6.0, 3.0], &[-2.0, -1.0, 2.0, 2.0]), 3.0);
        assert_eq!(box_distance(&[0.0, 0.0, 2.0, 2.0], &[1.0, 1.0, 3.0, 3.0]), 0.0);
    }

    #[test]
    fn points_at_arc_lengths_by_hand() {
        // (1,1) → (4,5) (length 5), a repeated vertex, → (4,9) (length 4), a repeated last
        // vertex: arc lengths 0, 5, 5, 9, 9.
        let pl = line(&[(1.0, 1.0), (4.0, 5.0), (4.0, 5.0), (4.0, 9.0), (4.0, 9.0)]);
        let cases = [
            (-1.0, (1.0, 1.0)),
            (0.0, (1.0, 1.0)),
            (2.5, (2.5, 3.0)),
            (5.0, (4.0, 5.0)),
            (7.0, (4.0, 7.0)),
            (9.0, (4.0, 9.0)),
            (12.0, (4.0, 9.0)),
        ];
        for (s, (x, y)) in cases {
            assert_eq!(point_at(&pl, s), Point::new(x, y), "s {s}");
            for guess in 0..6 {
                assert_eq!(
                    point_at_from(&pl, s, guess),
                    Point::new(x, y),
                    "s {s} guess {guess}"
                );
            }
        }
        let two = line(&[(0.0, 0.0), (3.0, 4.0)]);
        assert_eq!(point_at(&two, 2.5), Point::new(1.5, 2.0));
        assert_eq!(point_at(&line(&[(2.0, 3.0)]), 1.0), Point::new(2.0, 3.0));
        assert_eq!(point_at(&line(&[]), 1.0), Point::origin());
    }

    #[test]
    fn heading_chords_forward_and_backward_at_the_end() {
        // Along (2,3) → (5,7): the chord is HEADING_EPS · (0.6, 0.8) anywhere.
        let pl = line(&[(2.0, 3.0), (5.0, 7.0)]);
        for s in [0.0, 2.5, 5.0] {
            let (dx, dy) = heading_chord(&pl, s);
            assert!(
                (dx - 0.6e-4).abs() < 1e-12 && (dy - 0.8e-4).abs() < 1e-12,
                "s {s}: {dx} {dy}"
            );
        }
        // East for 1 m, then north for exactly HEADING_EPS: at s = 1 the forward chord just
        // fits (north); at s = 0.5 it is the east one.
        let pl = line(&[(0.0, 0.0), (1.0, 0.0), (1.0, HEADING_EPS)]);
        assert_eq!(pl.arc[2], 1.0 + HEADING_EPS);
        assert_eq!(heading_at(&pl, 1.0), std::f64::consts::FRAC_PI_2);
        assert_eq!(heading_at(&pl, 0.5), 0.0);
        assert!((heading_at(&pl, pl.arc[2]) - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
    }

    #[test]
    fn a_heading_exactly_a_quarter_turn_off_is_not_within_it() {
        // East lane; heading π/4 (wrapped difference exactly FRAC_PI_4, decided by the formula
        // since the chord test is too close to call): the bound is strict.
        let pl = line(&[(0.0, 0.0), (10.0, 0.0)]);
        assert!(!within_quarter_turn(&pl, 5.0, FRAC_PI_4, FRAC_PI_4.sin_cos()));
        assert!(within_quarter_turn(&pl, 5.0, 0.78, 0.78f64.sin_cos()));
    }

    #[test]
    fn polygon_containment_on_a_triangle_and_a_trapezoid() {
        // Left border (0,0) → (4,0), right border the single point (2,3): three vertices.
        let (l, r) = (points(&[(0.0, 0.0), (4.0, 0.0)]), points(&[(2.0, 3.0)]));
        // The edge (4,0)–(2,3) is x = 4 − 2y/3: x = 3.933 at y = 0.1, 3 at y = 1.5.
        for (x, y, inside) in [(2.0, 1.0, true), (3.75, 0.1, true), (3.5, 1.5, false)] {
            assert_eq!(point_in_polygon(&l, &r, &Point::new(x, y)), inside, "({x}, {y})");
        }
        // No edge parallel to an axis. Left border (0,2) → (4,3) → (10,2.5): y = 2.896 at
        // x = 5.25; right border (1,−2) → (9,−1); the end edges cross y = 0 at x = 0.5 and 9.286.
        let (l, r) = (
            points(&[(0.0, 2.0), (4.0, 3.0), (10.0, 2.5)]),
            points(&[(1.0, -2.0), (9.0, -1.0)]),
        );
        for (x, y, inside) in [
            (5.25, 2.6, true),
            (5.25, 2.95, false),
            (9.2, 0.0, true),
            (9.8, 0.0, false),
            (0.7, 0.0, true),
            (0.3, 0.0, false),
        ] {
            assert_eq!(point_in_polygon(&l, &r, &Point::new(x, y)), inside, "({x}, {y})");
        }
    }

    #[test]
    fn a_point_on_a_shared_border_is_in_exactly_one_lane() {
        // The half-open rule: a border point belongs to the polygon above it / to its right.
        let inside = |l: &[(f64, f64)], r: &[(f64, f64)], x: f64, y: f64| {
            point_in_polygon(&points(l), &points(r), &Point::new(x, y))
        };
        // Eastbound lanes y ∈ [0, 4] and y ∈ [−4, 0]: (5, 0) is in the upper one only.
        assert!(inside(
            &[(0.0, 4.0), (10.0, 4.0)],
            &[(0.0, 0.0), (10.0, 0.0)],
            5.0,
            0.0
        ));
        assert!(!inside(
            &[(0.0, 0.0), (10.0, 0.0)],
            &[(0.0, -4.0), (10.0, -4.0)],
            5.0,
            0.0
        ));
        // Northbound lanes x ∈ [−4, 0] and x ∈ [0, 4]: (0, 5) is in the right one only.
        assert!(!inside(
            &[(-4.0, 0.0), (-4.0, 10.0)],
            &[(0.0, 0.0), (0.0, 10.0)],
            0.0,
            5.0
        ));
        assert!(inside(
            &[(0.0, 0.0), (0.0, 10.0)],
            &[(4.0, 0.0), (4.0, 10.0)],
            0.0,
            5.0
        ));
    }

    /// A map of eastbound straight SUMO lanes `(name, y, width, with a goal)` from x = 0 to
    /// 100; a lane with a goal has it at (90, y).
    fn eastbound(lanes: &[(&str, f64, f64, bool)]) -> PreparedMap {
        use crate::map::{Lane, LaneMap, MapMeta};
        let goals: Vec<crate::scenario::Goal> = lanes
            .iter()
            .filter(|l| l.3)
            .map(|&(name, y, _, _)| crate::scenario::Goal {
                name: format!("G{name}"),
                x: 90.0,
                y,
                radius: None,
                types: vec![crate::scenario::GoalType::StraightOn],
            })
            .collect();
        let lanes = lanes
            .iter()
            .map(|&(name, y, width, _)| Lane {
                left_border: points(&[(0.0, y + width / 2.0), (100.0, y + width / 2.0)]),
                right_border: points(&[(0.0, y - width / 2.0), (100.0, y - width / 2.0)]),
                ..Lane::new(name, line(&[(0.0, y), (100.0, y)]), width)
            })
            .collect::<Vec<_>>();
        let map = LaneMap::new(MapSource::SumoNet, MapMeta::default(), lanes).unwrap();
        PreparedMap::new(map, &goals).unwrap()
    }

    #[test]
    fn scan_near_finds_start_candidates_only_when_asked_for_a_finite_pose() {
        // (50, 1) heading east is inside lane A, a start candidate when asked for; lane B
        // (y = 3.6), 1 m away, has no route to a goal and is neither projected nor a candidate.
        // Not asked for, or with a NaN or infinite heading, A is projected the same and is no
        // candidate.
        let pm = eastbound(&[("A", 0.0, 3.2, true), ("B", 3.6, 3.2, false)]);
        let p = Point::new(50.0, 1.0);
        let scan = |heading: f64, want: bool| {
            let (mut near, mut cands) = (Vec::new(), Vec::new());
            pm.scan_near(&p, heading, want, &mut near, &mut cands);
            (
                near.iter().map(|n| (n.lane, n.contained)).collect::<Vec<_>>(),
                cands,
            )
        };
        let (near, cands) = scan(0.0, true);
        assert_eq!(near, vec![(0, true)]);
        let lanes: Vec<LaneIdx> = cands.iter().map(|c| c.lane).collect();
        assert_eq!(lanes, vec![0]);
        assert_eq!(cands[0].distance, 0.0);
        for (heading, want) in [(0.0, false), (f64::NAN, true), (f64::INFINITY, true)] {
            let (n, cands) = scan(heading, want);
            assert_eq!(n, near, "heading {heading}, asked {want}");
            assert!(cands.is_empty(), "heading {heading}, asked {want}: {cands:?}");
        }
        // On A's edge, (50, 1.6), 1.6 m from its centreline's box: contained.
        let (mut near, mut cands) = (Vec::new(), Vec::new());
        pm.scan_near(&Point::new(50.0, 1.6), 0.0, false, &mut near, &mut cands);
        assert_eq!(
            near.iter().map(|n| (n.lane, n.contained)).collect::<Vec<_>>(),
            vec![(0, true)]
        );
        // (50, −4.1) is 2.5 m from A, though 4.1 m from its centreline's box (within the
        // radius plus half the width): a candidate.
        let (mut near, mut cands) = (Vec::new(), Vec::new());
        pm.scan_near(&Point::new(50.0, -4.1), 0.0, true, &mut near, &mut cands);
        assert_eq!(cands.len(), 1, "{cands:?}");
        assert!(
            cands[0].lane == 0 && (cands[0].distance - 2.5).abs() < 1e-12,
            "{cands:?}"
        );
    }

    #[test]
    fn scan_near_candidates_end_strictly_at_the_radius_and_the_quarter_turn() {
        // A 3 m wide lane at y = 0 and a 0.8 m wide one at y = 20, with goals. Heading east:
        // from y = −4.5 the wide lane is exactly the radius, 3 m, away (out); from −4.4999995,
        // 2.9999995 m (in, though its box is farther than 4.5 − 10⁻⁶ m); from y = 17.1 the
        // narrow lane is 2.5 m away (in, its box 2.9 m away).
        let pm = eastbound(&[("W", 0.0, 3.0, true), ("N", 20.0, 0.8, true)]);
        for (y, want) in [
            (-4.5, None),
            (-4.4999995, Some((0, 2.9999995))),
            (17.1, Some((1, 2.5))),
        ] {
            let (mut near, mut cands) = (Vec::new(), Vec::new());
            pm.scan_near(&Point::new(50.0, y), 0.0, true, &mut near, &mut cands);
            let got: Vec<LaneIdx> = cands.iter().map(|c| c.lane).collect();
            match want {
                None => assert!(got.is_empty(), "y {y}: {cands:?}"),
                Some((lane, d)) => {
                    assert_eq!(got, vec![lane], "y {y}");
                    assert!((cands[0].distance - d).abs() < 1e-12, "y {y}: {cands:?}");
                }
            }
        }
        // Inside the wide lane with a heading exactly a quarter turn off its heading 0: out
        // (strictly less only); a little less: in.
        for (heading, n) in [(FRAC_PI_4, 0), (-FRAC_PI_4, 0), (FRAC_PI_4 - 1e-9, 1)] {
            let (mut near, mut cands) = (Vec::new(), Vec::new());
            pm.scan_near(&Point::new(50.0, 0.5), heading, true, &mut near, &mut cands);
            assert_eq!(cands.len(), n, "heading {heading}: {cands:?}");
            assert_eq!(pm.candidate_lanes(&Point::new(50.0, 0.5), heading).len(), n);
        }
    }

    proptest! {
        #[test]
        fn wrap_angle_equals_the_library_formula(a in -20.0f64..20.0) {
            prop_assert_eq!(wrap_angle(a).to_bits(), wrap_reference(a).to_bits());
        }
    }
}
