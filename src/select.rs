//! Model selection: the grid search over α × ccp_alpha on the validation split.
//!
//! It trains with [`crate::tree`] (each configured pair's CART fit once, then pruned and
//! given likelihoods per grid point) and scores each candidate model with the GRIT posterior
//! of [`crate::infer`]; it sits above both, so that `tree` does not call `infer`, which reads
//! models.

use crate::dataset::Row;
use crate::infer::{self, Method};
use crate::scenario::Goal;
use crate::tree::train::{
    check_grid, check_hyper, check_rows, check_trained, data_hash, fit_pairs, model_from_fits,
};
use crate::tree::{FeatureOrder, GritModel, HyperParams, TreeError};
use rayon::prelude::*;

/// One grid point of [`grid_search`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GridPoint {
    /// Laplace α.
    pub alpha: f64,
    /// ccp_alpha.
    pub ccp_alpha: f64,
    /// Validation accuracy (mean over samples of argmax == true goal).
    pub accuracy: f64,
    /// Mean validation probability of the true goal.
    pub true_goal_prob: f64,
    /// Total number of nodes over all trees.
    pub n_nodes: usize,
}

/// The result of [`grid_search`].
#[derive(Debug, Clone, PartialEq)]
pub struct GridResult {
    /// The chosen hyper-parameters.
    pub best: HyperParams,
    /// Every grid point, in (ccp_alpha, alpha) input order (ccp outer).
    pub table: Vec<GridPoint>,
    /// The model trained with `best` on the training rows.
    pub model: GritModel,
}

impl GridResult {
    /// The chosen values that lie on the edge of their grid axis (an axis of two or more
    /// values), where a wider grid might choose beyond them: e.g. `"ccp_alpha 0.01 is the
    /// largest tried"`. Empty when both are inside their axes (or an axis has one value).
    pub fn on_edge(&self) -> Vec<String> {
        let axis = |f: fn(&GridPoint) -> f64| {
            let mut v: Vec<f64> = self.table.iter().map(f).collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            v
        };
        let mut out = Vec::new();
        for (name, values, chosen) in [
            ("alpha", axis(|p| p.alpha), self.best.alpha),
            ("ccp_alpha", axis(|p| p.ccp_alpha), self.best.ccp_alpha),
        ] {
            if values.len() < 2 {
                continue;
            }
            let end = if values.last() == Some(&chosen) {
                "largest"
            } else if values.first() == Some(&chosen) {
                "smallest"
            } else {
                continue;
            };
            out.push(format!(
                "{name} {} is the {end} tried",
                crate::util::short_num(chosen)
            ));
        }
        out
    }
}

/// Grid search over `alphas × ccp_alphas` (`max_depth` and `min_samples_leaf` from `base`):
/// trains on `train`, scores on `valid` (GRIT posterior), and chooses the highest validation
/// accuracy; ties → higher true-goal probability → fewer nodes → earlier grid point. The
/// unpruned trees are fitted once (pruning and α do not change the CART fit); grid points
/// are evaluated in parallel with rayon, deterministically. The grid is checked first
/// ([`check_grid`]: no empty list, no invalid or repeated value), and each grid point's model
/// is validated before it is scored ([`check_trained`]).
///
/// Errors: a bad grid, bad hyper-parameters or bad rows are [`crate::Error::Tree`] (as from
/// [`crate::tree::train_model`]); a validation row the posterior refuses is
/// [`crate::Error::Infer`], naming the sample.
#[allow(clippy::too_many_arguments)]
pub fn grid_search(
    scenario_name: &str,
    goals: &[Goal],
    train: &[Row],
    valid: &[Row],
    alphas: &[f64],
    ccp_alphas: &[f64],
    base: HyperParams,
    order: FeatureOrder,
) -> Result<GridResult, crate::Error> {
    check_grid(alphas, ccp_alphas)?;
    if valid.is_empty() {
        return Err(TreeError::Data("no validation rows for the grid search".into()).into());
    }
    check_rows(goals, valid, "validation")?;
    let points: Vec<HyperParams> = ccp_alphas
        .iter()
        .flat_map(|&c| {
            alphas.iter().map(move |&a| HyperParams {
                alpha: a,
                ccp_alpha: c,
                ..base
            })
        })
        .collect();
    for p in &points {
        check_hyper(p)?;
    }
    let fits = fit_pairs(goals, train, &base, order)?;
    let hash = data_hash(train);
    let table: Vec<GridPoint> = points
        .par_iter()
        .map(|h| {
            let model = model_from_fits(scenario_name, goals, train, &fits, *h, hash.clone());
            check_trained(&model)?;
            let (accuracy, true_goal_prob) = infer::accuracy_and_true_goal_prob(&model, valid, Method::Grit)?;
            Ok(GridPoint {
                alpha: h.alpha,
                ccp_alpha: h.ccp_alpha,
                accuracy,
                true_goal_prob,
                n_nodes: model.trees.iter().map(|t| t.tree.nodes.len()).sum(),
            })
        })
        .collect::<Result<_, crate::Error>>()?;
    let mut best = 0usize;
    for (i, p) in table.iter().enumerate().skip(1) {
        let b = &table[best];
        let better = p.accuracy > b.accuracy
            || (p.accuracy == b.accuracy
                && (p.true_goal_prob > b.true_goal_prob
                    || (p.true_goal_prob == b.true_goal_prob && p.n_nodes < b.n_nodes)));
        if better {
            best = i;
        }
    }
    let best_h = points[best];
    let model = model_from_fits(scenario_name, goals, train, &fits, best_h, hash);
    Ok(GridResult {
        best: best_h,
        table,
        model,
    })
}
