//! Training a GRIT model: one tree per configured (goal, goal type). The grid search over α
//! and ccp_alpha that chooses the hyper-parameters is [`crate::select`] (it scores with
//! [`crate::infer`], which reads models).
//!
//! Per configured pair `(g, τ)` the training rows are those with `possible_goal == g` and
//! `goal_type == τ`; the label is `possible_goal == true_goal`. CART settings: entropy,
//! `class_weight='balanced'`, `max_depth` and `min_samples_leaf` from [`HyperParams`],
//! then minimal cost-complexity pruning with `ccp_alpha` (reference `dt_goal_recogniser.py`).
//! No rows, or rows of one class only → the constant 0.5 tree.

use super::cart::{self, CartTree, ClassWeight, Criterion, FeatureOrder, TreeParams};
use super::likelihood::{grit_tree, priors};
use super::prune::prune;
use super::{GoalTree, GritModel, HyperParams, Tree, TreeError, MODEL_SCHEMA_VERSION};
use crate::dataset::Row;
use crate::features::{FEATURE_NAMES, NUM_FEATURES};
use crate::scenario::{Goal, GoalType};
use rayon::prelude::*;

/// GRIT's defaults: α = 1, ccp_alpha = 0, max depth 7, min_samples_leaf 1.
pub fn default_hyper() -> HyperParams {
    HyperParams {
        alpha: 1.0,
        ccp_alpha: 0.0,
        max_depth: 7,
        min_samples_leaf: 1,
    }
}

/// Checks a Laplace α: positive and finite (likelihoods must stay in (0, 1)).
pub fn check_alpha(alpha: f64) -> Result<(), TreeError> {
    if !(alpha.is_finite() && alpha > 0.0) {
        return Err(TreeError::Param(format!(
            "alpha must be positive and finite, got {}",
            crate::util::short_num(alpha)
        )));
    }
    Ok(())
}

/// Checks a ccp_alpha (minimal cost-complexity pruning): non-negative and finite.
pub fn check_ccp_alpha(ccp_alpha: f64) -> Result<(), TreeError> {
    if !(ccp_alpha.is_finite() && ccp_alpha >= 0.0) {
        return Err(TreeError::Param(format!(
            "ccp_alpha must be non-negative and finite, got {}",
            crate::util::short_num(ccp_alpha)
        )));
    }
    Ok(())
}

/// Checks hyper-parameters: α > 0 and finite ([`check_alpha`]), ccp_alpha ≥ 0 and finite
/// ([`check_ccp_alpha`]), max_depth ≥ 1, min_samples_leaf ≥ 1.
pub fn check_hyper(h: &HyperParams) -> Result<(), TreeError> {
    check_alpha(h.alpha)?;
    check_ccp_alpha(h.ccp_alpha)?;
    if h.max_depth == 0 {
        return Err(TreeError::Param("max_depth must be at least 1".into()));
    }
    if h.min_samples_leaf == 0 {
        return Err(TreeError::Param("min_samples_leaf must be at least 1".into()));
    }
    Ok(())
}

/// SHA-256 (hex) of a canonical serialisation of the rows, in the order given (training is
/// order-sensitive at exact ties): one line per row with the nine features as `f64` bit
/// patterns in hex, then goal_type, agent_id, possible_goal, true_goal, true_goal_type,
/// frame_id, initial_frame_id, the bits of fraction_observed and episode, `,`-separated.
pub fn data_hash(rows: &[Row]) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(rows.len() * 220);
    for r in rows {
        for v in &r.features {
            let _ = write!(s, "{:016x},", v.to_bits());
        }
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{:016x},{}",
            r.goal_type,
            r.agent_id,
            r.possible_goal,
            r.true_goal,
            r.true_goal_type,
            r.frame_id,
            r.initial_frame_id,
            r.fraction_observed.to_bits(),
            r.episode
        );
    }
    crate::util::sha256_hex(s.as_bytes())
}

pub(crate) fn check_rows(goals: &[Goal], rows: &[Row], what: &str) -> Result<(), TreeError> {
    for r in rows {
        let at = || {
            format!(
                "{what} row (episode {}, agent {}, frame {})",
                r.episode, r.agent_id, r.frame_id
            )
        };
        if r.possible_goal >= goals.len() || r.true_goal >= goals.len() {
            return Err(TreeError::Data(format!(
                "{}: goal index {} / true goal {} but the scenario has {} goals",
                at(),
                r.possible_goal,
                r.true_goal,
                goals.len()
            )));
        }
        if let Some(f) = r
            .features
            .iter()
            .position(|v| !v.is_finite() || (*v as f32).is_infinite())
        {
            return Err(TreeError::Data(format!(
                "{}: feature {} is {:e}, not a finite float32 (the trees are trained in float32)",
                at(),
                FEATURE_NAMES[f],
                r.features[f]
            )));
        }
    }
    Ok(())
}

/// The unpruned CART tree of one configured pair, with its training matrix (`None` for the
/// constant tree).
#[derive(Debug, Clone)]
pub struct PairFit {
    /// Goal index.
    pub goal: usize,
    /// Goal type.
    pub goal_type: GoalType,
    /// Row-major features of the pair's rows.
    pub x: Vec<f64>,
    /// Labels.
    pub y: Vec<bool>,
    /// The unpruned CART tree, or `None` when the data is empty or one-sided.
    pub cart: Option<CartTree>,
}

impl PairFit {
    /// The GRIT tree after pruning with `ccp_alpha` and with likelihoods for `alpha`.
    pub fn grit_tree(&self, ccp_alpha: f64, alpha: f64) -> Tree {
        match &self.cart {
            None => {
                let pos = self.y.iter().filter(|&&b| b).count() as u32;
                Tree::constant(0.5, self.y.len() as u32, pos)
            }
            Some(c) => {
                let pruned;
                let c = if ccp_alpha > 0.0 {
                    pruned = prune(c, ccp_alpha);
                    &pruned
                } else {
                    c
                };
                grit_tree(c, &self.x, &self.y, alpha)
            }
        }
    }
}

/// Fits the unpruned trees of every configured pair (in goal, then configured-type order),
/// in parallel.
pub fn fit_pairs(
    goals: &[Goal],
    train: &[Row],
    hyper: &HyperParams,
    order: FeatureOrder,
) -> Result<Vec<PairFit>, TreeError> {
    check_hyper(hyper)?;
    check_rows(goals, train, "training")?;
    let params = TreeParams::new()
        .criterion(Criterion::Entropy)
        .class_weight(ClassWeight::Balanced)
        .max_depth(Some(hyper.max_depth))
        .min_samples_leaf(hyper.min_samples_leaf)
        .feature_order(order)
        .check()?;
    let pairs: Vec<(usize, GoalType)> = goals
        .iter()
        .enumerate()
        .flat_map(|(g, goal)| goal.types.iter().map(move |&t| (g, t)))
        .collect();
    pairs
        .par_iter()
        .map(|&(g, t)| {
            let mut x = Vec::new();
            let mut y = Vec::new();
            for r in train.iter().filter(|r| r.possible_goal == g && r.goal_type == t) {
                x.extend_from_slice(&r.features);
                y.push(r.possible_goal == r.true_goal);
            }
            let pos = y.iter().filter(|&&b| b).count();
            let cart = if y.is_empty() || pos == 0 || pos == y.len() {
                None
            } else {
                Some(cart::fit(&x, NUM_FEATURES, &y, None, &params)?)
            };
            Ok(PairFit {
                goal: g,
                goal_type: t,
                x,
                y,
                cart,
            })
        })
        .collect()
}

/// The model of `scenario` from the fitted pairs of [`fit_pairs`] (on the same `train` rows,
/// whose [`data_hash`] is `hash`), pruned with `hyper.ccp_alpha`, with likelihoods for
/// `hyper.alpha` and the priors of the training rows. [`train_model`] is `fit_pairs` then
/// this; a grid search fits once and calls this per grid point.
pub fn model_from_fits(
    scenario: &str,
    goals: &[Goal],
    train: &[Row],
    fits: &[PairFit],
    hyper: HyperParams,
    hash: String,
) -> GritModel {
    GritModel {
        schema_version: MODEL_SCHEMA_VERSION,
        scenario: scenario.to_string(),
        feature_names: FEATURE_NAMES.iter().map(|s| s.to_string()).collect(),
        hyper,
        // The reference smooths the priors with 1 whatever the trees' α (reference §7).
        priors: priors(goals, train, crate::tree::likelihood::PRIOR_ALPHA),
        trees: fits
            .iter()
            .map(|f| GoalTree {
                goal: f.goal,
                goal_type: f.goal_type,
                tree: f.grit_tree(hyper.ccp_alpha, hyper.alpha),
            })
            .collect(),
        data_hash: hash,
    }
}

/// Checks a model just trained ([`GritModel::validate`]): an α that is valid ([`check_alpha`])
/// but too small or too large for floating point on these rows gives likelihoods of exactly
/// 0 or 1, or NaN (`1e-200`, `1e308`), which a model file cannot hold. Such a model is an
/// error naming its α and ccp_alpha ([`TreeError::Param`]), so that no grid point of
/// [`crate::select::grid_search`] scores it and no model file that cannot be loaded again is
/// written.
pub fn check_trained(model: &GritModel) -> Result<(), TreeError> {
    model.validate().map_err(|e| {
        TreeError::Param(format!(
            "alpha {} (ccp_alpha {}) gives a model that cannot be used: {e}; the Laplace \
             smoothing must keep every likelihood strictly between 0 and 1 (choose an alpha \
             nearer 1)",
            crate::util::short_num(model.hyper.alpha),
            crate::util::short_num(model.hyper.ccp_alpha)
        ))
    })
}

/// Trains a GRIT model for `scenario_name` on the training rows: one tree per configured
/// `(goal, type)` (trees in goal order, then the configured type order), priors per pair,
/// and the hash of the training rows ([`data_hash`]). A model that would not validate (an α
/// too small or too large for these rows) is an error ([`check_trained`]).
pub fn train_model(
    scenario_name: &str,
    goals: &[Goal],
    train: &[Row],
    hyper: HyperParams,
    order: FeatureOrder,
) -> Result<GritModel, TreeError> {
    let fits = fit_pairs(goals, train, &hyper, order)?;
    let model = model_from_fits(scenario_name, goals, train, &fits, hyper, data_hash(train));
    check_trained(&model)?;
    Ok(model)
}

/// Checks the grid of a [`crate::select::grid_search`]: at least one α and one ccp_alpha, each valid
/// ([`check_alpha`], [`check_ccp_alpha`]) and each given once (a repeated value would only
/// repeat grid points: the same models, scored twice). Errors name the value.
pub fn check_grid(alphas: &[f64], ccp_alphas: &[f64]) -> Result<(), TreeError> {
    if alphas.is_empty() || ccp_alphas.is_empty() {
        return Err(TreeError::Param(
            "the grid needs at least one alpha and one ccp_alpha".into(),
        ));
    }
    for (name, values, check) in [
        ("alpha", alphas, check_alpha as fn(f64) -> Result<(), TreeError>),
        ("ccp_alpha", ccp_alphas, check_ccp_alpha),
    ] {
        for (i, &v) in values.iter().enumerate() {
            check(v)?;
            if values[..i].contains(&v) {
                return Err(TreeError::Param(format!(
                    "{name} {v} is given twice in the grid (each value once)"
                )));
            }
        }
    }
    Ok(())
}
