//! Datasets: samples × reachable goals with the nine features (one row per (sample, goal)).

use crate::features::NUM_FEATURES;
use crate::scenario::GoalType;
use serde::{Deserialize, Serialize};

/// One dataset row: a sample (vehicle at a frame) paired with one reachable goal. Column order
/// in CSV: the nine features, then `goal_type, agent_id, possible_goal, true_goal,
/// true_goal_type, frame_id, initial_frame_id, fraction_observed, episode` (as the reference).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The nine features in [`crate::features::FEATURE_NAMES`] order (`in_correct_lane` as 0/1).
    pub features: [f64; NUM_FEATURES],
    /// Goal type of `possible_goal` for this vehicle.
    pub goal_type: GoalType,
    /// Track id of the vehicle.
    pub agent_id: u32,
    /// The goal this row is about.
    pub possible_goal: usize,
    /// The vehicle's true goal.
    pub true_goal: usize,
    /// The true goal's type.
    pub true_goal_type: GoalType,
    /// Frame of the sample.
    pub frame_id: u32,
    /// The vehicle's first frame.
    pub initial_frame_id: u32,
    /// Fraction of the (multi-goal prefix of the) trajectory observed: 0, 0.1, ..., 1.
    pub fraction_observed: f64,
    /// Recording (episode) id.
    pub episode: u32,
}
