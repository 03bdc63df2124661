//! Trees and models as plain data that serde can write.
//!
//! A split sends a sample to its **true child** when `x[feature] > threshold` (GRIT's
//! convention; the true child is scikit-learn's right child). The binary feature
//! `in_correct_lane` is stored as 0.0/1.0 with threshold 0.5.

use crate::scenario::GoalType;
use serde::{Deserialize, Serialize};

/// The decision rule of an internal node.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Split {
    /// Feature index (see [`crate::features::FEATURE_NAMES`]).
    pub feature: usize,
    /// Threshold: true child iff `x[feature] > threshold`.
    pub threshold: f64,
    /// Index of the true child in [`Tree::nodes`].
    pub true_child: u32,
    /// Index of the false child.
    pub false_child: u32,
}

/// A tree node. Nodes are numbered in pre-order; node 0 is the root.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Node {
    /// The split, or `None` for a leaf.
    pub split: Option<Split>,
    /// Training rows reaching the node.
    pub n_samples: u32,
    /// Of those, rows whose true goal is the tree's goal (positives).
    pub n_goal: u32,
    /// Class-balanced weighted counts `[negatives, positives]` from CART.
    pub weighted: [f64; 2],
    /// The node's entropy (bits) under the balanced weights.
    pub impurity: f64,
    /// GRIT's Laplace-smoothed, class-balanced likelihood L_n (root = 0.5).
    pub likelihood: f64,
}

/// A decision tree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tree {
    /// Nodes in pre-order; `nodes[0]` is the root.
    pub nodes: Vec<Node>,
}

impl Tree {
    /// A single-leaf tree with a constant likelihood (GRIT uses 0.5 for empty or one-sided data).
    pub fn constant(likelihood: f64, n_samples: u32, n_goal: u32) -> Self {
        Tree {
            nodes: vec![Node {
                split: None,
                n_samples,
                n_goal,
                weighted: [0.0, 0.0],
                impurity: 0.0,
                likelihood,
            }],
        }
    }

    /// The index of the leaf a feature vector reaches.
    pub fn leaf(&self, x: &[f64]) -> usize {
        let mut i = 0usize;
        while let Some(s) = self.nodes[i].split {
            i = if x[s.feature] > s.threshold {
                s.true_child
            } else {
                s.false_child
            } as usize;
        }
        i
    }

    /// The likelihood L(x | goal, type): the value of the leaf reached.
    pub fn likelihood(&self, x: &[f64]) -> f64 {
        self.nodes[self.leaf(x)].likelihood
    }

    /// The depth of the tree: edges on the longest root-to-leaf path (iterative, so any
    /// depth a model file holds is measured without recursion).
    pub fn depth(&self) -> usize {
        let mut best = 0;
        let mut stack = vec![(0usize, 0usize)];
        while let Some((i, d)) = stack.pop() {
            match self.nodes.get(i).and_then(|n| n.split) {
                Some(s) => {
                    stack.push((s.true_child as usize, d + 1));
                    stack.push((s.false_child as usize, d + 1));
                }
                None => best = best.max(d),
            }
        }
        best
    }
}

/// The tree of one (goal, goal type) pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GoalTree {
    /// Goal index in the scenario.
    pub goal: usize,
    /// Goal type.
    pub goal_type: GoalType,
    /// The tree.
    pub tree: Tree,
}

/// The prior of one (goal, goal type) pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Prior {
    /// Goal index.
    pub goal: usize,
    /// Goal type.
    pub goal_type: GoalType,
    /// Laplace-smoothed frequency in the training split.
    pub prior: f64,
}

/// Hyper-parameters a model was trained with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HyperParams {
    /// Laplace smoothing α of the node likelihoods (the priors are smoothed with
    /// [`crate::tree::likelihood::PRIOR_ALPHA`], whatever α is).
    pub alpha: f64,
    /// Minimal cost-complexity pruning parameter (scikit-learn's meaning).
    pub ccp_alpha: f64,
    /// Maximum depth.
    pub max_depth: usize,
    /// Minimum samples per leaf.
    pub min_samples_leaf: usize,
}

/// Current model schema version.
pub const MODEL_SCHEMA_VERSION: u32 = 1;

/// A trained GRIT model for one scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GritModel {
    /// Schema version ([`MODEL_SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// Scenario name.
    pub scenario: String,
    /// Feature names in column order; must equal [`crate::features::FEATURE_NAMES`].
    pub feature_names: Vec<String>,
    /// Hyper-parameters used.
    pub hyper: HyperParams,
    /// Priors per (goal, goal type).
    pub priors: Vec<Prior>,
    /// Trees per (goal, goal type).
    pub trees: Vec<GoalTree>,
    /// SHA-256 of the training data.
    pub data_hash: String,
}

impl GritModel {
    /// The tree for (goal, goal type), if any.
    pub fn tree(&self, goal: usize, goal_type: GoalType) -> Option<&Tree> {
        self.trees
            .iter()
            .find(|t| t.goal == goal && t.goal_type == goal_type)
            .map(|t| &t.tree)
    }

    /// The prior for (goal, goal type); 0 when the pair is not configured.
    pub fn prior(&self, goal: usize, goal_type: GoalType) -> f64 {
        self.priors
            .iter()
            .find(|p| p.goal == goal && p.goal_type == goal_type)
            .map_or(0.0, |p| p.prior)
    }
}
