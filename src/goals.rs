//! Possible goals of a vehicle and their goal types (GRIT reference §4, §5).
//!
//! - **Reachable goals** at a state: the candidate start lanes of the pose
//!   ([`PreparedMap::candidate_lanes`], best first: closer, then smaller |angle|); for each goal,
//!   the best candidate from which a route to the goal exists. A goal with no such candidate is
//!   not reachable and gets no row and no probability.
//! - **Goal type**: if the scenario configures exactly one type for the goal, that type.
//!   Otherwise from `a = wrap(h_first − h_goal_lane)`, where `h_first` is the heading of the
//!   **first observed** state and `h_goal_lane` the lane heading of the route's last lane at
//!   the goal: `|a| < π/8` straight on; `π/8 ≤ a < 3π/4` turn right; `−3π/4 < a ≤ −π/8` turn
//!   left; otherwise u-turn. Positive `a` is a right turn (headings are counter-clockwise).
//! - A computed type that the scenario does not configure for the goal is still returned (as
//!   the reference does), flagged `type_configured = false`: it has no prior and no tree, so
//!   inference gives the goal probability 0 (reference Q13).

use crate::data::AgentState;
use crate::map::query::wrap_angle;
use crate::map::{Candidate, GoalRoute, LaneIdx, Point, PreparedMap};
use crate::scenario::GoalType;
use std::f64::consts::PI;

/// A goal reachable from a vehicle state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachableGoal {
    /// Goal index in the scenario.
    pub goal: usize,
    /// The start lane chosen for this goal (`path[0]`).
    pub start_lane: LaneIdx,
    /// Projection of the current position onto the start lane.
    pub start: crate::map::Projection,
    /// The goal type (from the first observed state).
    pub goal_type: GoalType,
    /// Whether the scenario configures `goal_type` for this goal.
    pub type_configured: bool,
}

/// GRIT's goal type for a heading change `a = wrap(h_start − h_goal_lane)` (radians).
pub fn goal_type_from_angle(a: f64) -> GoalType {
    let a = wrap_angle(a);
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

/// The goal type of goal `g` for a vehicle first observed with heading `first_heading`,
/// following route `gr`; and whether the scenario configures it.
pub fn goal_type(pm: &PreparedMap, g: usize, first_heading: f64, gr: &GoalRoute) -> (GoalType, bool) {
    let types = &pm.goals[g].types;
    if types.len() == 1 {
        return (types[0], true);
    }
    let t = goal_type_from_angle(first_heading - gr.goal_heading);
    (t, types.contains(&t))
}

/// The number of goals reachable from a pose (used for the multi-goal prefix).
pub fn reachable_count(pm: &PreparedMap, x: f64, y: f64, heading: f64) -> usize {
    pm.reachable_count(&Point::new(x, y), heading)
}

/// The goals reachable from `state`, with goal types from `first` (the first observed state of
/// the same vehicle), in goal order.
pub fn reachable_goals(pm: &PreparedMap, state: &AgentState, first: &AgentState) -> Vec<ReachableGoal> {
    let p = Point::new(state.x, state.y);
    let mut cands = Vec::new();
    pm.start_candidates_with(
        &p,
        state.heading,
        &mut cands,
        |l| crate::map::query::project_polyline(&pm.map.lanes[l as usize].centreline, &p),
        |l, s| crate::map::query::heading_at(&pm.map.lanes[l as usize].centreline, s),
    );
    reachable_from_candidates(pm, &cands, first.heading)
}

/// [`reachable_goals`] from already computed candidate lanes.
pub fn reachable_from_candidates(
    pm: &PreparedMap,
    cands: &[Candidate],
    first_heading: f64,
) -> Vec<ReachableGoal> {
    let mut out = Vec::with_capacity(pm.num_goals());
    reachable_from_candidates_into(pm, cands, first_heading, &mut out);
    out
}

/// [`reachable_from_candidates`] into a reusable buffer (cleared first).
pub fn reachable_from_candidates_into(
    pm: &PreparedMap,
    cands: &[Candidate],
    first_heading: f64,
    out: &mut Vec<ReachableGoal>,
) {
    out.clear();
    for g in 0..pm.num_goals() {
        for c in cands {
            if let Some(gr) = pm.route(c.lane, g) {
                let (goal_type, type_configured) = goal_type(pm, g, first_heading, gr);
                out.push(ReachableGoal {
                    goal: g,
                    start_lane: c.lane,
                    start: c.projection,
                    goal_type,
                    type_configured,
                });
                break;
            }
        }
    }
}
