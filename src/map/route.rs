//! Shortest routes over the lane graph, with Lanelet2's default distance costs.
//!
//! The graph has one node per drivable lane. Edges:
//! - **successor** `a → b`: cost `(length(a) + length(b)) / 2`, as Lanelet2's
//!   `RoutingCostDistance::getCostSucceeding` (the mean of both lengths);
//! - **lane change** to a left/right neighbour whose `change_allowed` is set: cost
//!   [`LANE_CHANGE_COST`] = 10, as `RoutingCostDistance(laneChangeCost = 10)`.
//!
//! Dijkstra with a binary heap; ties are broken deterministically (the first lane to reach a
//! cost keeps it; the heap pops equal costs in increasing lane index).

use super::{LaneIdx, LaneMap};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Lanelet2's default lane-change cost of the distance routing cost (metres).
pub const LANE_CHANGE_COST: f64 = 10.0;

/// How a route moves from one lane to the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Transition {
    /// Driving on into a successor lane.
    Successor,
    /// A lane change to the left neighbour.
    ChangeLeft,
    /// A lane change to the right neighbour.
    ChangeRight,
}

impl Transition {
    /// Whether this is a lane change.
    pub fn is_lane_change(self) -> bool {
        !matches!(self, Transition::Successor)
    }
}

/// A route: lanes from the start lane to the end lane, and how each step is taken
/// (`transitions[i]` leads from `lanes[i]` to `lanes[i + 1]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    /// Lanes in driving order; `lanes[0]` is the start lane.
    pub lanes: Vec<LaneIdx>,
    /// One transition per consecutive pair of lanes.
    pub transitions: Vec<Transition>,
    /// Total routing cost (Lanelet2 distance cost).
    pub cost: f64,
    /// Lanelet2 `route.length2d()`: the sum of the full lengths of all lanes of the route,
    /// lane-change neighbours included.
    pub length2d: f64,
}

impl Route {
    /// Whether the route needs no lane change (GRIT's `in_correct_lane`).
    pub fn no_lane_change(&self) -> bool {
        !self.transitions.iter().any(|t| t.is_lane_change())
    }
}

#[derive(Clone, Copy, PartialEq)]
struct HeapItem {
    cost: f64,
    lane: LaneIdx,
}
impl Eq for HeapItem {}
impl Ord for HeapItem {
    fn cmp(&self, other: &Self) -> Ordering {
        // Min-heap on cost, then on lane index.
        other
            .cost
            .total_cmp(&self.cost)
            .then_with(|| other.lane.cmp(&self.lane))
    }
}
impl PartialOrd for HeapItem {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The result of one single-source Dijkstra run.
#[derive(Debug, Clone)]
pub struct ShortestPaths {
    /// The source lane.
    pub source: LaneIdx,
    /// Cost to each lane (`f64::INFINITY` when unreachable).
    pub cost: Vec<f64>,
    /// Predecessor of each lane on its shortest path and the transition taken.
    pub prev: Vec<Option<(LaneIdx, Transition)>>,
}

/// The outgoing edges of a lane: successors, then left and right lane changes.
pub fn edges(map: &LaneMap, lane: LaneIdx) -> impl Iterator<Item = (LaneIdx, Transition, f64)> + '_ {
    let l = &map.lanes[lane as usize];
    let len = l.length();
    let succ = l.successors.iter().filter_map(move |&s| {
        let sl = &map.lanes[s as usize];
        sl.drivable
            .then(|| (s, Transition::Successor, 0.5 * (len + sl.length())))
    });
    let left = l
        .left
        .filter(|n| n.change_allowed && map.lanes[n.lane as usize].drivable)
        .map(|n| (n.lane, Transition::ChangeLeft, LANE_CHANGE_COST));
    let right = l
        .right
        .filter(|n| n.change_allowed && map.lanes[n.lane as usize].drivable)
        .map(|n| (n.lane, Transition::ChangeRight, LANE_CHANGE_COST));
    succ.chain(left).chain(right)
}

/// Dijkstra from `source` over drivable lanes.
pub fn shortest_paths(map: &LaneMap, source: LaneIdx) -> ShortestPaths {
    let n = map.lanes.len();
    let mut cost = vec![f64::INFINITY; n];
    let mut prev = vec![None; n];
    let mut done = vec![false; n];
    let mut heap = BinaryHeap::new();
    cost[source as usize] = 0.0;
    heap.push(HeapItem {
        cost: 0.0,
        lane: source,
    });
    while let Some(HeapItem { cost: c, lane }) = heap.pop() {
        if done[lane as usize] {
            continue;
        }
        done[lane as usize] = true;
        for (next, tr, w) in edges(map, lane) {
            let nc = c + w;
            if nc < cost[next as usize] {
                cost[next as usize] = nc;
                prev[next as usize] = Some((lane, tr));
                heap.push(HeapItem { cost: nc, lane: next });
            }
        }
    }
    ShortestPaths { source, cost, prev }
}

impl ShortestPaths {
    /// The route from the source to `target`, if reachable.
    pub fn route_to(&self, map: &LaneMap, target: LaneIdx) -> Option<Route> {
        let c = *self.cost.get(target as usize)?;
        if !c.is_finite() {
            return None;
        }
        let mut lanes = vec![target];
        let mut transitions = Vec::new();
        let mut cur = target;
        while cur != self.source {
            let (p, tr) = self.prev[cur as usize]?;
            lanes.push(p);
            transitions.push(tr);
            cur = p;
        }
        lanes.reverse();
        transitions.reverse();
        let length2d = lanes.iter().map(|&l| map.lanes[l as usize].length()).sum();
        Some(Route {
            lanes,
            transitions,
            cost: c,
            length2d,
        })
    }
}

/// The shortest route from `from` to `to` (Lanelet2 distance cost, lane changes allowed).
pub fn shortest_route(map: &LaneMap, from: LaneIdx, to: LaneIdx) -> Option<Route> {
    if from as usize >= map.lanes.len() || to as usize >= map.lanes.len() {
        return None;
    }
    shortest_paths(map, from).route_to(map, to)
}

/// Whether lanes `a` and `b` are lateral neighbours (either is the other's left or right
/// neighbour, whether or not a lane change is allowed): Lanelet2's shared left/right bound.
pub fn is_lateral_neighbour(map: &LaneMap, a: LaneIdx, b: LaneIdx) -> bool {
    let la = &map.lanes[a as usize];
    let lb = &map.lanes[b as usize];
    la.left.is_some_and(|n| n.lane == b)
        || la.right.is_some_and(|n| n.lane == b)
        || lb.left.is_some_and(|n| n.lane == a)
        || lb.right.is_some_and(|n| n.lane == a)
}
