//! A synthetic GRIT-shaped dataset generator for tests and benchmarks of training and
//! inference. It is not a traffic model: it draws feature rows whose distributions depend on
//! whether the row's goal is the vehicle's true goal, with GRIT's column types and defaults
//! (binary `in_correct_lane`, 100 m / 20 m/s when there is no vehicle in front or oncoming).

use crate::dataset::Row;
use crate::features::{DEFAULT_DIST, DEFAULT_SPEED};
use crate::scenario::{Goal, GoalType};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::SplitMix64;

fn round(v: f64, digits: i32) -> f64 {
    let m = 10f64.powi(digits);
    (v * m).round() / m
}

/// Draws `n_vehicles` vehicles in recording `episode`, each with 11 samples (fraction observed
/// 0, 0.1, ..., 1) and one row per reachable goal (at least two, the true goal always among
/// them at fraction 0). Goal types come from each goal's configured list (chosen per vehicle
/// entry arm). Same arguments → same rows.
pub fn synthetic_rows(goals: &[Goal], n_vehicles: usize, episode: u32, seed: u64) -> Vec<Row> {
    let mut rng = SplitMix64::seed_from_u64(seed ^ ((episode as u64) << 32));
    let ng = goals.len();
    let mut rows = Vec::new();
    if ng < 2 {
        return rows;
    }
    for v in 0..n_vehicles {
        let agent_id = v as u32 + 1;
        let entry = rng.random_range(0..4);
        let true_goal = (entry + 1 + rng.random_range(0..ng - 1)) % ng;
        let type_of = |g: usize| {
            let ts = &goals[g].types;
            if ts.is_empty() {
                GoalType::StraightOn
            } else {
                ts[(entry + g) % ts.len()]
            }
        };
        let true_type = type_of(true_goal);
        let initial_frame = 100 * agent_id;
        let turning = !matches!(true_type, GoalType::StraightOn);
        let base_speed = if turning { 5.0 } else { 9.0 } + rng.sample::<f64, _>(StandardNormal);
        // Goals reachable at the start: the true goal plus every other goal with prob 0.8.
        let mut reach: Vec<usize> = (0..ng)
            .filter(|&g| g == true_goal || rng.random::<f64>() < 0.8)
            .collect();
        if reach.len() < 2 {
            reach.push((true_goal + 1) % ng);
            reach.sort_unstable();
        }
        for k in 0..=10u32 {
            let frac = k as f64 / 10.0;
            let frame_id = initial_frame + 3 * k;
            // Late in the trajectory some wrong goals become unreachable.
            let reachable: Vec<usize> = reach
                .iter()
                .copied()
                .filter(|&g| g == true_goal || frac < 0.6 || !(g + k as usize).is_multiple_of(3))
                .collect();
            let speed = round(
                (base_speed * (1.0 - 0.5 * frac * turning as u8 as f64)).max(0.0),
                3,
            );
            let acc = round(
                rng.sample::<f64, _>(StandardNormal) * 0.8 - if turning { 0.3 * frac } else { 0.0 },
                3,
            );
            let front = rng.random::<f64>() < 0.35;
            let onc = rng.random::<f64>() < 0.3;
            for &g in &reachable {
                let is_true = g == true_goal;
                let len0 = 40.0 + 12.0 * g as f64;
                let path = round(
                    (len0 * (1.0 - 0.8 * frac) + 3.0 * rng.sample::<f64, _>(StandardNormal)).max(0.0),
                    3,
                );
                let p_lane = if is_true {
                    0.55 + 0.4 * frac
                } else {
                    0.5 - 0.3 * frac
                };
                let in_lane = if rng.random::<f64>() < p_lane { 1.0 } else { 0.0 };
                let side = match type_of(g) {
                    GoalType::TurnLeft => 1.0,
                    GoalType::TurnRight => -1.0,
                    _ => 0.0,
                };
                let angle = round(
                    if is_true {
                        0.15 * side * frac
                    } else {
                        -0.05 * side * frac
                    } + 0.05 * rng.sample::<f64, _>(StandardNormal),
                    4,
                );
                let (fd, fv) = if front {
                    (
                        round(5.0 + 40.0 * rng.random::<f64>(), 2),
                        round(speed * rng.random::<f64>(), 2),
                    )
                } else {
                    (DEFAULT_DIST, DEFAULT_SPEED)
                };
                let (od, ov) = if onc && side > 0.0 {
                    (
                        round(-10.0 + 80.0 * rng.random::<f64>(), 2),
                        round(12.0 * rng.random::<f64>(), 2),
                    )
                } else {
                    (DEFAULT_DIST, DEFAULT_SPEED)
                };
                rows.push(Row {
                    features: [path, in_lane, speed, acc, angle, fd, fv, od, ov],
                    goal_type: type_of(g),
                    agent_id,
                    possible_goal: g,
                    true_goal,
                    true_goal_type: true_type,
                    frame_id,
                    initial_frame_id: initial_frame,
                    fraction_observed: frac,
                    episode,
                });
            }
        }
    }
    rows
}

/// Goals `G0..G{n-1}`, each with the same configured types (for synthetic data).
pub fn goals_with_types(n: usize, types: &[GoalType]) -> Vec<Goal> {
    (0..n)
        .map(|i| Goal {
            name: format!("G{i}"),
            x: 10.0 * i as f64,
            y: 0.0,
            radius: None,
            types: types.to_vec(),
        })
        .collect()
}
