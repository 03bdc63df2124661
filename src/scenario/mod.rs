//! Scenario files: a junction's goals, allowed goal types, recording split, and where its map
//! and traffic come from (a SUMO scenario in `sumo_nets/`, or a real inD/rounD site).

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// GRIT's goal types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GoalType {
    /// |heading change| < π/8.
    StraightOn,
    /// −3π/4 < a ≤ −π/8 (a = start heading − goal-lane heading).
    TurnLeft,
    /// π/8 ≤ a < 3π/4.
    TurnRight,
    /// Otherwise.
    UTurn,
}

impl GoalType {
    /// All goal types in a fixed order.
    pub const ALL: [GoalType; 4] = [
        GoalType::StraightOn,
        GoalType::TurnLeft,
        GoalType::TurnRight,
        GoalType::UTurn,
    ];

    /// The snake_case name used in files (`straight_on`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            GoalType::StraightOn => "straight_on",
            GoalType::TurnLeft => "turn_left",
            GoalType::TurnRight => "turn_right",
            GoalType::UTurn => "u_turn",
        }
    }
}

impl std::fmt::Display for GoalType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for GoalType {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        GoalType::ALL
            .into_iter()
            .find(|t| t.as_str() == s || t.as_str().replace('_', "-") == s)
            .ok_or_else(|| {
                format!("unknown goal type '{s}' (expected straight_on, turn_left, turn_right or u_turn)")
            })
    }
}

/// A goal: a point on an exit with a radius, and the goal types allowed for it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Goal {
    /// Display name, e.g. `G0`.
    pub name: String,
    /// Goal point in the map's local frame (metres).
    pub x: f64,
    /// Goal point y.
    pub y: f64,
    /// Radius within which the goal counts as reached (metres); scenario default if absent.
    #[serde(default)]
    pub radius: Option<f64>,
    /// The goal types allowed for this goal.
    pub types: Vec<GoalType>,
}

/// An error in a scenario file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file does not parse.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// The file parses but is inconsistent.
    #[error("{path}: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A named scenario does not exist.
    #[error("unknown scenario '{name}' (known: {known})")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The known names.
        known: String,
    },
}

pub mod real;
pub mod synthetic;

/// Default goal radius (metres) when neither the goal nor the scenario gives one (GRIT: 1.5 m).
pub const DEFAULT_GOAL_RADIUS: f64 = 1.5;

/// Which recordings (synthetic: seeds; real: recording ids) are train, valid and test.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Split {
    /// Training recordings.
    pub train: Vec<u32>,
    /// Validation recordings (hyper-parameter selection).
    pub valid: Vec<u32>,
    /// Test recordings.
    pub test: Vec<u32>,
}

/// Where a scenario's map and recordings come from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Source {
    /// A SUMO scenario in `sumo_nets/<name>/`: recordings are simulated, one per seed.
    Sumo(synthetic::SumoSource),
    /// A real inD/rounD site: recordings come from the user's dataset copy (`--data DIR`).
    Real(real::RealSource),
}

/// A scenario: goals, goal types, split, and the source of map and recordings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Short name (`t_junction`, `heckstrasse`, ...).
    pub name: String,
    /// One line for people.
    #[serde(default)]
    pub description: String,
    /// Goal radius used when a goal has none (metres).
    #[serde(default = "default_goal_radius")]
    pub goal_radius: f64,
    /// The goals, in index order (G0, G1, ...).
    pub goals: Vec<Goal>,
    /// The recording split.
    pub split: Split,
    /// Map and recordings.
    pub source: Source,
    /// The directory the scenario file was read from (relative paths resolve against it).
    #[serde(skip)]
    pub dir: PathBuf,
}

fn default_goal_radius() -> f64 {
    DEFAULT_GOAL_RADIUS
}

impl Goal {
    /// This goal's radius, falling back to the scenario's.
    pub fn radius_or(&self, default: f64) -> f64 {
        self.radius.unwrap_or(default)
    }
}
