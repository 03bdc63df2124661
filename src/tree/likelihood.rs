//! GRIT's node likelihoods (paper eq. 2; reference `decision_tree.py:68-93`) and goal priors.
//!
//! **Routing convention** (used here, in [`crate::tree::Tree::leaf`] and in [`crate::infer`]):
//! a sample goes to the true child iff `x[feature] > threshold` in `f64`, as GRIT re-evaluates
//! its trees after fitting. CART fits on `f32`-cast values (sklearn's `(x as f32) <= t` →
//! left). Thresholds are midpoints of two distinct `f32` training values, so both rules route
//! every training value the same way except an `f64` value lying exactly on a threshold; the
//! re-routed counts `n_samples`/`n_goal` are those of the `f64` rule.
//!
//! With `N` rows of which `N_g` positive, and node `n` reached by `N_n` rows of which `N_ng`
//! positive, α the Laplace smoothing:
//!
//! ```text
//! goal_norm     = (N + 2α) / 2 / (N_g + α)
//! non_goal_norm = (N + 2α) / 2 / (N − N_g + α)
//! L_n = (N_ng + α)·goal_norm / [(N_ng + α)·goal_norm + (N_n − N_ng + α)·non_goal_norm]
//! ```
//!
//! The root's value is 0.5 mathematically; it is stored as exactly 0.5.

use super::cart::CartTree;
use super::{Node, Prior, Split, Tree};
use crate::dataset::Row;
use crate::scenario::{Goal, GoalType};
use std::collections::{BTreeMap, BTreeSet};

/// The GRIT likelihood of a node reached by `n_n` rows of which `n_ng` positive, in a tree
/// trained on `n` rows of which `n_g` positive, with Laplace smoothing `alpha`.
pub fn node_likelihood(n_n: u32, n_ng: u32, n: u32, n_g: u32, alpha: f64) -> f64 {
    let (n_n, n_ng, n, n_g) = (n_n as f64, n_ng as f64, n as f64, n_g as f64);
    let goal_norm = (n + 2.0 * alpha) / 2.0 / (n_g + alpha);
    let non_goal_norm = (n + 2.0 * alpha) / 2.0 / (n - n_g + alpha);
    let a = (n_ng + alpha) * goal_norm;
    let b = (n_n - n_ng + alpha) * non_goal_norm;
    a / (a + b)
}

/// Converts a fitted CART tree into a GRIT [`Tree`]: each split becomes `x > t` → true child
/// (sklearn's right child); the training rows `x` (row-major, `cart.n_features` columns) with
/// labels `y` are re-routed with `f64` `x > t` to count `n_samples`/`n_goal` per node, and the
/// likelihoods are computed with `alpha`. Node numbering is kept (pre-order).
pub fn grit_tree(cart: &CartTree, x: &[f64], y: &[bool], alpha: f64) -> Tree {
    let nf = cart.n_features;
    let m = cart.nodes.len();
    let mut n_samples = vec![0u32; m];
    let mut n_goal = vec![0u32; m];
    for (i, &yi) in y.iter().enumerate() {
        let row = &x[i * nf..(i + 1) * nf];
        let mut k = 0usize;
        loop {
            n_samples[k] += 1;
            n_goal[k] += yi as u32;
            match cart.nodes[k].split {
                None => break,
                Some(s) => {
                    k = if row[s.feature] > s.threshold {
                        s.right
                    } else {
                        s.left
                    }
                }
            }
        }
    }
    let (n, n_g) = (n_samples[0], n_goal[0]);
    let nodes = cart
        .nodes
        .iter()
        .enumerate()
        .map(|(k, c)| Node {
            split: c.split.map(|s| Split {
                feature: s.feature,
                threshold: s.threshold,
                true_child: s.right as u32,
                false_child: s.left as u32,
            }),
            n_samples: n_samples[k],
            n_goal: n_goal[k],
            weighted: c.class_weight_sums,
            impurity: c.impurity,
            likelihood: if k == 0 {
                0.5
            } else {
                node_likelihood(n_samples[k], n_goal[k], n, n_g, alpha)
            },
        })
        .collect();
    Tree { nodes }
}

/// Recomputes the likelihoods of a GRIT tree for another `alpha` from its stored counts.
pub fn relikelihood(tree: &mut Tree, alpha: f64) {
    let (n, n_g) = (tree.nodes[0].n_samples, tree.nodes[0].n_goal);
    for (k, nd) in tree.nodes.iter_mut().enumerate() {
        nd.likelihood = if k == 0 {
            0.5
        } else {
            node_likelihood(nd.n_samples, nd.n_goal, n, n_g, alpha)
        };
    }
}

/// The additive smoothing of the goal priors: 1, as the reference's data processing fixes it
/// (reference §7). It is not the trees' Laplace α, which the grid search tunes.
pub const PRIOR_ALPHA: f64 = 1.0;

/// GRIT's goal priors: over the unique `(episode, agent_id, true_goal, true_goal_type)` of the
/// training rows (N_vehicles of them), for every configured pair `(g, τ)` (τ in
/// `goals[g].types`): `(count(g, τ) + α) / (N_vehicles + α · N_pairs)`.
pub fn priors(goals: &[Goal], rows: &[Row], alpha: f64) -> Vec<Prior> {
    let vehicles: BTreeSet<(u32, u32, usize, GoalType)> = rows
        .iter()
        .map(|r| (r.episode, r.agent_id, r.true_goal, r.true_goal_type))
        .collect();
    let mut counts: BTreeMap<(usize, GoalType), u32> = BTreeMap::new();
    for &(_, _, g, t) in &vehicles {
        *counts.entry((g, t)).or_default() += 1;
    }
    let n_pairs: usize = goals.iter().map(|g| g.types.len()).sum();
    let denom = vehicles.len() as f64 + alpha * n_pairs as f64;
    let mut out = Vec::with_capacity(n_pairs);
    for (gi, g) in goals.iter().enumerate() {
        for &t in &g.types {
            let c = counts.get(&(gi, t)).copied().unwrap_or(0) as f64;
            out.push(Prior {
                goal: gi,
                goal_type: t,
                prior: (c + alpha) / denom,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn likelihood_formula_by_hand() {
        // N = 10, N_g = 2, α = 1: goal_norm = 12/2/3 = 2, non_goal_norm = 12/2/9 = 2/3.
        // Node with N_n = 3, N_ng = 2: a = 3·2 = 6, b = 2·2/3 = 4/3 → L = 6 / (22/3) = 9/11.
        let l = node_likelihood(3, 2, 10, 2, 1.0);
        assert!((l - 9.0 / 11.0).abs() < 1e-15);
        // The root formula gives 0.5 up to rounding.
        assert!((node_likelihood(10, 2, 10, 2, 1.0) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn priors_by_hand() {
        let goals = vec![
            Goal {
                name: "G0".into(),
                x: 0.0,
                y: 0.0,
                radius: None,
                types: vec![GoalType::TurnLeft, GoalType::StraightOn],
            },
            Goal {
                name: "G1".into(),
                x: 0.0,
                y: 0.0,
                radius: None,
                types: vec![GoalType::TurnRight],
            },
        ];
        let row = |agent: u32, tg: usize, tt: GoalType, pg: usize| Row {
            features: [0.0; 9],
            goal_type: tt,
            agent_id: agent,
            possible_goal: pg,
            true_goal: tg,
            true_goal_type: tt,
            frame_id: 0,
            initial_frame_id: 0,
            fraction_observed: 0.0,
            episode: 1,
        };
        // Agent 1 → G0 turn_left (two rows), agent 2 → G1 turn_right, agent 3 → G1 turn_right.
        let rows = vec![
            row(1, 0, GoalType::TurnLeft, 0),
            row(1, 0, GoalType::TurnLeft, 1),
            row(2, 1, GoalType::TurnRight, 1),
            row(3, 1, GoalType::TurnRight, 0),
        ];
        let p = priors(&goals, &rows, 1.0);
        // N_vehicles = 3, N_pairs = 3: (1+1)/6, (0+1)/6, (2+1)/6.
        let v: Vec<f64> = p.iter().map(|p| p.prior).collect();
        assert_eq!(v, vec![2.0 / 6.0, 1.0 / 6.0, 3.0 / 6.0]);
        assert_eq!(p[1].goal_type, GoalType::StraightOn);
    }
}
