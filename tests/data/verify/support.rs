//! Hand-built trees and models for the verification tests and benchmark (plain data).
#![allow(dead_code)]

use grit_sumo::scenario::GoalType;
use grit_sumo::tree::{GoalTree, GritModel, HyperParams, Node, Prior, Split, Tree};

/// A tree written as nested splits.
#[derive(Debug, Clone)]
pub enum Spec {
    /// A leaf with its likelihood.
    Leaf(f64),
    /// `x[feature] > threshold` → first, else second.
    Split(usize, f64, Box<Spec>, Box<Spec>),
}

/// Leaf.
pub fn leaf(l: f64) -> Spec {
    Spec::Leaf(l)
}
/// Split.
pub fn split(f: usize, t: f64, yes: Spec, no: Spec) -> Spec {
    Spec::Split(f, t, Box::new(yes), Box::new(no))
}

fn node(l: f64) -> Node {
    Node {
        split: None,
        n_samples: 10,
        n_goal: 5,
        weighted: [5.0, 5.0],
        impurity: 1.0,
        likelihood: l,
    }
}

/// Builds a tree in pre-order; internal nodes get the mean of their leaves as likelihood
/// (the root is 0.5 when the spec is balanced like GRIT's; only leaves matter for inference).
pub fn build(spec: &Spec) -> Tree {
    fn rec(s: &Spec, nodes: &mut Vec<Node>) -> (usize, f64) {
        let i = nodes.len();
        match s {
            Spec::Leaf(l) => {
                nodes.push(node(*l));
                (i, *l)
            }
            Spec::Split(f, t, yes, no) => {
                nodes.push(node(0.0));
                let (ti, tl) = rec(yes, nodes);
                let (fi, fl) = rec(no, nodes);
                nodes[i].split = Some(Split {
                    feature: *f,
                    threshold: *t,
                    true_child: ti as u32,
                    false_child: fi as u32,
                });
                nodes[i].likelihood = (tl + fl) / 2.0;
                (i, nodes[i].likelihood)
            }
        }
    }
    let mut nodes = Vec::new();
    rec(spec, &mut nodes);
    Tree { nodes }
}

/// A model from (goal, type, prior, tree spec) entries.
pub fn model(entries: &[(usize, GoalType, f64, Spec)]) -> GritModel {
    GritModel {
        schema_version: grit_sumo::tree::MODEL_SCHEMA_VERSION,
        scenario: "hand".into(),
        feature_names: grit_sumo::features::FEATURE_NAMES
            .iter()
            .map(|s| s.to_string())
            .collect(),
        hyper: HyperParams {
            alpha: 1.0,
            ccp_alpha: 0.0,
            max_depth: 7,
            min_samples_leaf: 1,
        },
        priors: entries
            .iter()
            .map(|(g, t, p, _)| Prior {
                goal: *g,
                goal_type: *t,
                prior: *p,
            })
            .collect(),
        trees: entries
            .iter()
            .map(|(g, t, _, s)| GoalTree {
                goal: *g,
                goal_type: *t,
                tree: build(s),
            })
            .collect(),
        data_hash: String::new(),
    }
}

use rand::{RngExt, SeedableRng};
/// The deterministic generator of the random trees: SplitMix64, seeded with the test's seed.
pub use rand_xoshiro::SplitMix64 as Rng;

/// A plausible threshold for a feature (GRIT-like ranges; icl 0.5; some shared values
/// such as 0, 1, 20 and 100 so the families' constants fall on boundaries).
pub fn threshold(r: &mut Rng, f: usize) -> f64 {
    if f == 1 {
        return 0.5;
    }
    if r.random_range(0..6) == 0 {
        return [0.0, 1.0, 20.0, 100.0, 0.5, -0.5][r.random_range(0..6)];
    }
    let (lo, hi) = match f {
        0 => (0.0, 100.0),
        2 => (0.0, 15.0),
        3 => (-3.0, 3.0),
        4 => (-0.5, 0.5),
        5 => (0.0, 100.0),
        6 => (0.0, 20.0),
        7 => (-20.0, 100.0),
        _ => (0.0, 20.0),
    };
    lo + (hi - lo) * r.random::<f64>()
}

/// A random tree of at most `depth` levels.
pub fn random_spec(r: &mut Rng, depth: usize, leaf_prob: f64) -> Spec {
    if depth == 0 || (depth < 7 && r.random::<f64>() < leaf_prob) {
        return leaf(0.02 + 0.96 * r.random::<f64>());
    }
    let f = r.random_range(0..9);
    let t = threshold(r, f);
    split(
        f,
        t,
        random_spec(r, depth - 1, leaf_prob),
        random_spec(r, depth - 1, leaf_prob),
    )
}

/// A random model: `n` trees over goals 0.. with types cycling, priors normalised.
pub fn random_model(seed: u64, n: usize, depth: usize, leaf_prob: f64) -> GritModel {
    let mut r = Rng::seed_from_u64(seed);
    let types = GoalType::ALL;
    let mut entries = Vec::new();
    for i in 0..n {
        let g = i / 2;
        let t = types[i % 3];
        entries.push((g, t, 0.0, random_spec(&mut r, depth, leaf_prob)));
    }
    let w: Vec<f64> = (0..n).map(|_| 0.2 + r.random::<f64>()).collect();
    let s: f64 = w.iter().sum();
    for (e, wi) in entries.iter_mut().zip(w) {
        e.2 = wi / s;
    }
    model(&entries)
}
