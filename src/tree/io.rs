//! Model files: `models/<scenario>.json`, pretty JSON written atomically, loaded with
//! validation.
//!
//! Floats are written by serde_json's shortest round-trip formatting and parsed with its
//! `float_roundtrip` feature, so thresholds and likelihoods read back bit for bit.

use super::{GritModel, TreeError, MODEL_SCHEMA_VERSION};
use crate::features::{FEATURE_NAMES, NUM_FEATURES};
use std::path::Path;

/// Goal indices in a model must be below this (a junction has a handful of goals).
pub const MAX_GOALS: usize = 1000;

impl GritModel {
    /// Checks the model's consistency: schema version, feature names and order equal to
    /// [`FEATURE_NAMES`], every tree a proper tree (child indices in range and after their
    /// parent, each node but the root with exactly one parent), feature indices in range,
    /// finite thresholds, likelihoods in (0, 1), priors in [0, 1] with a positive sum, at least
    /// one tree, α > 0 and the other hyper-parameters as training takes them (ccp_alpha ≥ 0
    /// and finite, max_depth and min_samples_leaf ≥ 1), at most one tree and one prior per
    /// (goal, type), a prior for every tree's (goal, type), goal indices below [`MAX_GOALS`].
    ///
    /// A (goal, type) without a tree is allowed (its likelihood is 0.5, as in the reference;
    /// training gives every configured pair a tree, but a hand-made model may leave out a goal
    /// no vehicle can reach), and so is a single zero prior; a model with no trees at all, or
    /// whose priors are all zero (or missing), gives no posterior and is refused.
    pub fn validate(&self) -> Result<(), TreeError> {
        let bad = TreeError::Invalid;
        if self.schema_version != MODEL_SCHEMA_VERSION {
            return Err(bad(format!(
                "schema version {} is not supported (expected {MODEL_SCHEMA_VERSION})",
                self.schema_version
            )));
        }
        if self.feature_names.len() != NUM_FEATURES
            || self
                .feature_names
                .iter()
                .zip(FEATURE_NAMES.iter())
                .any(|(a, b)| a != b)
        {
            return Err(bad(format!(
                "feature names {:?} do not match this build's features {:?} (names and order must be equal)",
                self.feature_names, FEATURE_NAMES
            )));
        }
        // The hyper-parameters as training takes them ([`super::train::check_hyper`]; a
        // trained model cannot have others).
        super::train::check_hyper(&self.hyper).map_err(|e| bad(format!("hyper: {e}")))?;
        let mut seen = std::collections::BTreeSet::new();
        for p in &self.priors {
            if !(0.0..=1.0).contains(&p.prior) {
                return Err(bad(format!(
                    "prior of goal {} {} is {}",
                    p.goal, p.goal_type, p.prior
                )));
            }
            if p.goal >= MAX_GOALS {
                return Err(bad(format!(
                    "prior goal index {} is implausible (at most {MAX_GOALS} goals)",
                    p.goal
                )));
            }
            if !seen.insert((p.goal, p.goal_type)) {
                return Err(bad(format!(
                    "duplicate prior for goal {} {}",
                    p.goal, p.goal_type
                )));
            }
        }
        let prior_sum: f64 = self.priors.iter().map(|p| p.prior).sum();
        if !(prior_sum > 0.0 && prior_sum.is_finite()) {
            return Err(bad(if self.priors.is_empty() {
                "the model has no priors (every (goal, type) needs one, and at least one must be positive)"
                    .to_string()
            } else {
                format!(
                    "the priors sum to {prior_sum}: at least one of the {} priors must be positive",
                    self.priors.len()
                )
            }));
        }
        if self.trees.is_empty() {
            return Err(bad("the model has no trees (\"trees\" is empty)".to_string()));
        }
        let mut seen = std::collections::BTreeSet::new();
        for t in &self.trees {
            if t.goal >= MAX_GOALS {
                return Err(bad(format!(
                    "tree goal index {} is implausible (at most {MAX_GOALS} goals)",
                    t.goal
                )));
            }
            if !seen.insert((t.goal, t.goal_type)) {
                return Err(bad(format!("duplicate tree for goal {} {}", t.goal, t.goal_type)));
            }
            // Training gives every tree's (goal, type) a prior; without one the tree could
            // never matter (its goal's posterior would be 0), so the file is not a trained model.
            if !self
                .priors
                .iter()
                .any(|p| (p.goal, p.goal_type) == (t.goal, t.goal_type))
            {
                return Err(bad(format!(
                    "tree for goal {} {} has no prior (every tree's (goal, type) needs one in \"priors\")",
                    t.goal, t.goal_type
                )));
            }
        }
        for (ti, gt) in self.trees.iter().enumerate() {
            let what = |k: usize| format!("tree {ti} (goal {} {}) node {k}", gt.goal, gt.goal_type);
            let nodes = &gt.tree.nodes;
            if nodes.is_empty() {
                return Err(bad(format!(
                    "tree {ti} (goal {} {}) has no nodes",
                    gt.goal, gt.goal_type
                )));
            }
            let mut parents = vec![0u32; nodes.len()];
            for (k, nd) in nodes.iter().enumerate() {
                if !(nd.likelihood > 0.0 && nd.likelihood < 1.0) {
                    return Err(bad(format!(
                        "{}: likelihood {} is not in (0, 1)",
                        what(k),
                        nd.likelihood
                    )));
                }
                if nd.n_goal > nd.n_samples {
                    return Err(bad(format!(
                        "{}: n_goal {} > n_samples {}",
                        what(k),
                        nd.n_goal,
                        nd.n_samples
                    )));
                }
                if let Some(s) = nd.split {
                    if s.feature >= NUM_FEATURES {
                        return Err(bad(format!(
                            "{}: feature index {} out of range",
                            what(k),
                            s.feature
                        )));
                    }
                    if !s.threshold.is_finite() {
                        return Err(bad(format!(
                            "{}: threshold {} is not finite",
                            what(k),
                            s.threshold
                        )));
                    }
                    for c in [s.true_child, s.false_child] {
                        let c = c as usize;
                        if c >= nodes.len() || c <= k {
                            return Err(bad(format!(
                                "{}: child index {c} out of range (must be in {}..{})",
                                what(k),
                                k + 1,
                                nodes.len()
                            )));
                        }
                        parents[c] += 1;
                    }
                    if s.true_child == s.false_child {
                        return Err(bad(format!(
                            "{}: both children are node {}",
                            what(k),
                            s.true_child
                        )));
                    }
                }
            }
            if let Some(k) = (1..nodes.len()).find(|&k| parents[k] != 1) {
                return Err(bad(format!(
                    "{}: has {} parents (expected 1)",
                    what(k),
                    parents[k]
                )));
            }
        }
        Ok(())
    }

    /// Writes the model as pretty JSON, atomically.
    pub fn save(&self, path: &Path) -> Result<(), TreeError> {
        let json = serde_json::to_string_pretty(self).map_err(|e| TreeError::Model {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        crate::util::write_bytes_atomic(path, format!("{json}\n").as_bytes()).map_err(|e| TreeError::Model {
            path: path.to_path_buf(),
            message: e.source.to_string(),
        })
    }

    /// Reads and validates a model file ([`GritModel::validate`]); errors name the file.
    pub fn load(path: &Path) -> Result<GritModel, TreeError> {
        let err = |message: String| TreeError::Model {
            path: path.to_path_buf(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
        let model: GritModel = serde_json::from_str(crate::util::strip_bom(&text))
            .map_err(|e| err(format!("not a GRIT model: {e}")))?;
        model.validate().map_err(|e| err(e.to_string()))?;
        Ok(model)
    }
}
