//! The nine GRIT features, computed per (vehicle, time, goal) along that goal's route.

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
