//! The Bayesian posterior over goals (paper eq. 1) and GRIT-no-DT.
//!
//! For one sample (a vehicle at a time) with reachable goals `g`, each with the goal type `τ_g`
//! computed for it and its feature vector `x_g`:
//!
//! ```text
//! P(g | o) = π(g, τ_g) · L_g(x_g) / Σ_h π(h, τ_h) · L_h(x_h)
//! ```
//!
//! - `L_g` is the likelihood of the leaf reached in the tree of `(g, τ_g)` (routing: true child
//!   iff `x > t` in `f64`, see [`crate::tree::likelihood`]); a pair without a tree gets 0.5, as
//!   the reference does.
//! - `π(g, τ_g)` is the model's prior; a type not configured for the goal has prior 0, so the
//!   goal gets probability 0 (reference quirk Q13, never NaN).
//! - [`Method::NoDt`] (GRIT-no-DT, the reference's `PriorBaseline`) uses `L = 0.5` for all
//!   goals: the priors renormalised over the reachable goals.
//! - When every score is 0 (all priors 0), the posterior falls back to uniform over the
//!   reachable goals and [`Posterior::uniform_fallback`] is set.
//! - When the scores are positive but too small for `f64` (a hand-made model with priors or
//!   likelihoods near 1e-300, whose products are 0 or subnormal), they are recomputed as
//!   `exp(ln π + ln L − max)`: the posterior does not change when every score is scaled by one
//!   factor. A trained model never takes this path (its priors are smoothed counts and its
//!   likelihoods are bounded away from 0), so its probabilities are the plain quotients.
//!
//! The batch path ([`Recogniser::batch`]) groups dataset rows into samples by
//! `(episode, agent_id, frame_id)`, in that sorted order.

use crate::dataset::Row;
use crate::features::{FEATURE_NAMES, NUM_FEATURES};
use crate::scenario::GoalType;
use crate::tree::{GritModel, Tree};
use std::collections::BTreeMap;

/// Which posterior to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// GRIT: priors × tree likelihoods.
    Grit,
    /// GRIT-no-DT: priors only, renormalised over the reachable goals.
    NoDt,
}

/// One reachable goal of a sample: the goal, the goal type computed for it, and its features.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Goal index.
    pub goal: usize,
    /// Goal type of this goal for the vehicle (from its first observed heading).
    pub goal_type: GoalType,
    /// The nine features along this goal's route.
    pub features: [f64; NUM_FEATURES],
}

impl From<&Row> for Candidate {
    fn from(r: &Row) -> Self {
        Candidate {
            goal: r.possible_goal,
            goal_type: r.goal_type,
            features: r.features,
        }
    }
}

/// An error in inference input.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum InferError {
    /// A sample has no reachable goal.
    #[error("{context}: no reachable goal")]
    Empty {
        /// Which sample.
        context: String,
    },
    /// A goal appears twice in one sample.
    #[error("{context}: goal {goal} appears twice")]
    DuplicateGoal {
        /// Which sample.
        context: String,
        /// The goal.
        goal: usize,
    },
    /// A feature value is NaN or infinite.
    #[error("{context}: goal {goal}: feature {feature} is {value}")]
    NonFinite {
        /// Which sample.
        context: String,
        /// The goal.
        goal: usize,
        /// The feature name.
        feature: &'static str,
        /// The value.
        value: f64,
    },
}

/// The posterior of one sample, aligned with its candidates.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Posterior {
    /// Goal indices, in the order of the candidates given.
    pub goals: Vec<usize>,
    /// Goal types, same order.
    pub goal_types: Vec<GoalType>,
    /// Probabilities, same order; they sum to 1.
    pub probs: Vec<f64>,
    /// Likelihoods used (0.5 for a missing tree, and for every goal with [`Method::NoDt`]).
    pub likelihoods: Vec<f64>,
    /// Priors used (0 for an unconfigured pair).
    pub priors: Vec<f64>,
    /// True when every score was 0 (each reachable goal's prior 0) and the uniform
    /// distribution was used instead.
    pub uniform_fallback: bool,
}

impl Posterior {
    /// The most probable goal; ties go to the lowest goal index.
    pub fn predicted(&self) -> usize {
        predicted_goal(&self.goals, &self.probs)
    }

    /// The probability of `goal` (0 if it is not among the reachable goals).
    pub fn prob_of(&self, goal: usize) -> f64 {
        self.goals
            .iter()
            .position(|&g| g == goal)
            .map_or(0.0, |i| self.probs[i])
    }

    /// Entropy in nats.
    pub fn entropy(&self) -> f64 {
        self.probs
            .iter()
            .filter(|&&p| p > 0.0)
            .map(|&p| -p * p.ln())
            .sum()
    }
}

/// The posterior of one sample from a dataset batch.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SamplePosterior {
    /// Recording.
    pub episode: u32,
    /// Vehicle.
    pub agent_id: u32,
    /// Frame.
    pub frame_id: u32,
    /// The vehicle's true goal.
    pub true_goal: usize,
    /// Its type.
    pub true_goal_type: GoalType,
    /// Fraction observed.
    pub fraction_observed: f64,
    /// The posterior over the sample's rows (sorted by goal index).
    pub posterior: Posterior,
}

fn type_index(t: GoalType) -> usize {
    match t {
        GoalType::StraightOn => 0,
        GoalType::TurnLeft => 1,
        GoalType::TurnRight => 2,
        GoalType::UTurn => 3,
    }
}

/// A node of a tree flattened for walking (24 bytes, trees one after the other in
/// [`Recogniser`]): a split sends `x` to `true_child` when `x[feature] > value`, else to
/// `false_child` (indices into the same array); a leaf has `feature == WalkNode::LEAF` and its
/// likelihood in `value`. Same routing and likelihoods as [`Tree::leaf`] on the tree it was
/// made from, in a third of the memory of [`crate::tree::Node`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct WalkNode {
    value: f64,
    feature: u32,
    true_child: u32,
    false_child: u32,
}

impl WalkNode {
    const LEAF: u32 = u32::MAX;
}

/// Appends `tree`'s nodes to `walk` (children re-indexed); returns the root's index.
fn flatten(tree: &Tree, walk: &mut Vec<WalkNode>) -> u32 {
    let base = walk.len() as u32;
    walk.extend(tree.nodes.iter().map(|n| match n.split {
        Some(s) => WalkNode {
            value: s.threshold,
            feature: s.feature as u32,
            true_child: base + s.true_child,
            false_child: base + s.false_child,
        },
        None => WalkNode {
            value: n.likelihood,
            feature: WalkNode::LEAF,
            true_child: 0,
            false_child: 0,
        },
    }));
    base
}

/// A model indexed for fast lookups of (goal, type) → (tree, prior).
#[derive(Debug, Clone)]
pub struct Recogniser<'m> {
    model: &'m GritModel,
    /// Sorted by key `goal * 4 + type`: (key, root of the tree in `walk`, prior).
    table: Vec<(usize, Option<u32>, f64)>,
    /// Every tree of the model flattened for walking.
    walk: Vec<WalkNode>,
}

impl<'m> Recogniser<'m> {
    /// Indexes `model`. Where a pair appears twice, the first tree/prior wins (as
    /// [`GritModel::tree`] / [`GritModel::prior`]).
    pub fn new(model: &'m GritModel) -> Self {
        let mut map: BTreeMap<usize, (Option<usize>, Option<f64>)> = BTreeMap::new();
        for (i, t) in model.trees.iter().enumerate() {
            let e = map
                .entry(t.goal.saturating_mul(4).saturating_add(type_index(t.goal_type)))
                .or_default();
            e.0.get_or_insert(i);
        }
        for p in &model.priors {
            let e = map
                .entry(p.goal.saturating_mul(4).saturating_add(type_index(p.goal_type)))
                .or_default();
            e.1.get_or_insert(p.prior);
        }
        let mut walk = Vec::new();
        let table = map
            .into_iter()
            .map(|(k, (t, p))| {
                let root = t.map(|i| flatten(&model.trees[i].tree, &mut walk));
                (k, root, p.unwrap_or(0.0))
            })
            .collect();
        Recogniser { model, table, walk }
    }

    /// The model.
    pub fn model(&self) -> &GritModel {
        self.model
    }

    /// The root in [`Self::walk`] of the tree of (goal, type), if there is one, and its prior.
    fn lookup(&self, goal: usize, t: GoalType) -> (Option<u32>, f64) {
        let key = goal.saturating_mul(4).saturating_add(type_index(t));
        match self.table.binary_search_by_key(&key, |e| e.0) {
            Ok(i) => {
                let (_, root, p) = self.table[i];
                (root, p)
            }
            Err(_) => (None, 0.0),
        }
    }

    /// The likelihood of the leaf reached from `root` ([`Tree::likelihood`]), the features
    /// given by `x(feature)` as the walk reaches splits on them; the first non-finite one
    /// reached ends the walk as `Err((feature, value))`.
    fn walk(&self, root: u32, mut x: impl FnMut(usize) -> f64) -> Result<f64, (usize, f64)> {
        let mut i = root as usize;
        loop {
            let n = &self.walk[i];
            if n.feature == WalkNode::LEAF {
                return Ok(n.value);
            }
            let f = n.feature as usize;
            let v = x(f);
            if !v.is_finite() {
                return Err((f, v));
            }
            i = if v > n.value { n.true_child } else { n.false_child } as usize;
        }
    }

    /// The posterior over one sample's reachable goals.
    pub fn posterior(&self, cands: &[Candidate], method: Method) -> Result<Posterior, InferError> {
        self.posterior_ctx(cands, method, || "sample".to_string())
    }

    /// GRIT's posterior probabilities alone, into a reusable buffer (cleared first): the
    /// same numbers as [`Self::posterior`]`.probs`, bit for bit, without the other vectors.
    pub fn probs_into(
        &self,
        cands: &[Candidate],
        method: Method,
        probs: &mut Vec<f64>,
    ) -> Result<(), InferError> {
        probs.clear();
        let total = self.accumulate(cands, method, &|| "sample".to_string(), |_, _, _, score| {
            probs.push(score)
        })?;
        let total = if total < f64::MIN_POSITIVE {
            rescale(probs, |i| self.factors(&cands[i], method))
        } else {
            total
        };
        normalise(probs, total);
        Ok(())
    }

    /// [`Self::probs_into`] with features fetched on demand: goal `j` of `goals` (goal, type)
    /// has its feature `f` given by `feature(j, f)`, asked only when the tree walk reaches a
    /// split on `f` (GRIT-no-DT asks for none). Same probabilities as [`Self::probs_into`] over
    /// the same feature values. A non-finite value among the features a walk reaches is an
    /// error; unlike [`Self::probs_into`], features no walk reaches are not checked.
    pub fn probs_lazy(
        &self,
        goals: &[(usize, GoalType)],
        method: Method,
        feature: impl FnMut(usize, usize) -> f64,
        probs: &mut Vec<f64>,
    ) -> Result<(), InferError> {
        let mut plan = Vec::with_capacity(goals.len());
        self.plan(goals, &mut plan)?;
        self.probs_planned(&plan, method, feature, probs)
    }

    /// What [`Self::probs_planned`] needs of a list of (goal, type) pairs, into `plan` (cleared
    /// first): per pair its goal, the root of its tree (if the model has one) and its prior. A
    /// plan depends on the pairs alone, so a caller whose pairs do not change (a vehicle from
    /// one step to the next) can keep it. Errors on an empty list or a repeated goal.
    pub fn plan(&self, goals: &[(usize, GoalType)], plan: &mut Vec<PlannedGoal>) -> Result<(), InferError> {
        let ctx = || "sample".to_string();
        plan.clear();
        if goals.is_empty() {
            return Err(InferError::Empty { context: ctx() });
        }
        for (j, &(goal, goal_type)) in goals.iter().enumerate() {
            if goals[..j].iter().any(|d| d.0 == goal) {
                return Err(InferError::DuplicateGoal { context: ctx(), goal });
            }
            let (root, prior) = self.lookup(goal, goal_type);
            plan.push(PlannedGoal { goal, root, prior });
        }
        Ok(())
    }

    /// [`Self::probs_lazy`] over a [`Self::plan`] of its pairs: the same probabilities.
    pub fn probs_planned(
        &self,
        plan: &[PlannedGoal],
        method: Method,
        mut feature: impl FnMut(usize, usize) -> f64,
        probs: &mut Vec<f64>,
    ) -> Result<(), InferError> {
        probs.clear();
        if plan.is_empty() {
            return Err(InferError::Empty {
                context: "sample".to_string(),
            });
        }
        let mut likelihood = |j: usize, g: &PlannedGoal| match (method, g.root) {
            (Method::Grit, Some(root)) => {
                self.walk(root, |f| feature(j, f))
                    .map_err(|(f, value)| InferError::NonFinite {
                        context: "sample".to_string(),
                        goal: g.goal,
                        feature: FEATURE_NAMES[f],
                        value,
                    })
            }
            _ => Ok(0.5),
        };
        let mut total = 0.0;
        for (j, g) in plan.iter().enumerate() {
            let score = likelihood(j, g)? * g.prior;
            total += score;
            probs.push(score);
        }
        if total < f64::MIN_POSITIVE {
            // Rare (see the module docs): the likelihoods again, to rescale the scores.
            let mut factors = Vec::with_capacity(plan.len());
            for (j, g) in plan.iter().enumerate() {
                factors.push((likelihood(j, g)?, g.prior));
            }
            total = rescale(probs, |i| factors[i]);
        }
        normalise(probs, total);
        Ok(())
    }

    /// Validates `cands` and calls `each(candidate, likelihood, prior, likelihood × prior)` in
    /// order; returns the sum of the scores.
    fn accumulate(
        &self,
        cands: &[Candidate],
        method: Method,
        ctx: &dyn Fn() -> String,
        mut each: impl FnMut(&Candidate, f64, f64, f64),
    ) -> Result<f64, InferError> {
        if cands.is_empty() {
            return Err(InferError::Empty { context: ctx() });
        }
        let mut total = 0.0;
        for (i, c) in cands.iter().enumerate() {
            if cands[..i].iter().any(|d| d.goal == c.goal) {
                return Err(InferError::DuplicateGoal {
                    context: ctx(),
                    goal: c.goal,
                });
            }
            if let Some(f) = c.features.iter().position(|v| !v.is_finite()) {
                return Err(InferError::NonFinite {
                    context: ctx(),
                    goal: c.goal,
                    feature: FEATURE_NAMES[f],
                    value: c.features[f],
                });
            }
            let (l, prior) = self.factors(c, method);
            let score = l * prior;
            total += score;
            each(c, l, prior, score);
        }
        Ok(total)
    }

    /// `(likelihood, prior)` of a candidate whose features are finite (checked by
    /// [`Self::accumulate`]).
    fn factors(&self, c: &Candidate, method: Method) -> (f64, f64) {
        let (root, prior) = self.lookup(c.goal, c.goal_type);
        let l = match (method, root) {
            (Method::Grit, Some(root)) => self
                .walk(root, |f| c.features[f])
                .expect("the caller checked every feature finite"),
            _ => 0.5,
        };
        (l, prior)
    }

    fn posterior_ctx(
        &self,
        cands: &[Candidate],
        method: Method,
        ctx: impl Fn() -> String,
    ) -> Result<Posterior, InferError> {
        let n = cands.len();
        let mut post = Posterior {
            goals: Vec::with_capacity(n),
            goal_types: Vec::with_capacity(n),
            probs: Vec::with_capacity(n),
            likelihoods: Vec::with_capacity(n),
            priors: Vec::with_capacity(n),
            uniform_fallback: false,
        };
        let total = self.accumulate(cands, method, &ctx, |c, l, prior, score| {
            post.goals.push(c.goal);
            post.goal_types.push(c.goal_type);
            post.likelihoods.push(l);
            post.priors.push(prior);
            post.probs.push(score);
        })?;
        let total = if total < f64::MIN_POSITIVE {
            let (ls, ps) = (&post.likelihoods, &post.priors);
            rescale(&mut post.probs, |i| (ls[i], ps[i]))
        } else {
            total
        };
        post.uniform_fallback = normalise(&mut post.probs, total);
        Ok(post)
    }

    /// Posteriors of every sample in `rows` (grouped by `(episode, agent_id, frame_id)`, in
    /// that sorted order; each sample's goals sorted by index).
    pub fn batch(&self, rows: &[Row], method: Method) -> Result<Vec<SamplePosterior>, InferError> {
        let groups = group_samples(rows);
        let mut out = Vec::with_capacity(groups.len());
        let mut cands = Vec::new();
        for g in &groups {
            cands.clear();
            cands.extend(g.iter().map(|&i| Candidate::from(&rows[i])));
            let r0 = &rows[g[0]];
            let post = self.posterior_ctx(&cands, method, || {
                format!(
                    "episode {} agent {} frame {}",
                    r0.episode, r0.agent_id, r0.frame_id
                )
            })?;
            out.push(SamplePosterior {
                episode: r0.episode,
                agent_id: r0.agent_id,
                frame_id: r0.frame_id,
                true_goal: r0.true_goal,
                true_goal_type: r0.true_goal_type,
                fraction_observed: r0.fraction_observed,
                posterior: post,
            });
        }
        Ok(out)
    }
}

/// Groups row indices into samples by `(episode, agent_id, frame_id)`, sorted by that key;
/// within a sample, rows sorted by `possible_goal` (then by position).
pub fn group_samples(rows: &[Row]) -> Vec<Vec<usize>> {
    let mut map: BTreeMap<(u32, u32, u32), Vec<usize>> = BTreeMap::new();
    for (i, r) in rows.iter().enumerate() {
        map.entry((r.episode, r.agent_id, r.frame_id))
            .or_default()
            .push(i);
    }
    map.into_values()
        .map(|mut v| {
            v.sort_by_key(|&i| (rows[i].possible_goal, i));
            v
        })
        .collect()
}

/// The most probable of `goals` under `probs` (same positions), the lower goal index on a tie
/// ([`Posterior::predicted`]).
///
/// # Panics
/// If `goals` is empty or shorter than `probs`.
pub fn predicted_goal(goals: &[usize], probs: &[f64]) -> usize {
    let mut best = 0usize;
    for i in 1..probs.len() {
        if probs[i] > probs[best] || (probs[i] == probs[best] && goals[i] < goals[best]) {
            best = i;
        }
    }
    goals[best]
}

/// Scores `probs[i] = L·π` whose total is 0 or subnormal, with `factors(i) = (L, π)`: sets
/// `probs[i] = exp(ln L + ln π − m)`, `m` the largest of the logarithms, so that the largest
/// score is 1 and the quotients of [`normalise`] are those of the exact products. Scores with
/// a zero factor stay 0. Returns the new total (0 when every score has a zero factor).
pub(crate) fn rescale(probs: &mut [f64], factors: impl Fn(usize) -> (f64, f64)) -> f64 {
    let logs = |i: usize| {
        let (l, p) = factors(i);
        if l > 0.0 && p > 0.0 {
            l.ln() + p.ln()
        } else {
            f64::NEG_INFINITY
        }
    };
    let m = (0..probs.len()).map(logs).fold(f64::NEG_INFINITY, f64::max);
    if m == f64::NEG_INFINITY {
        return 0.0;
    }
    let mut total = 0.0;
    for (i, p) in probs.iter_mut().enumerate() {
        *p = (logs(i) - m).exp();
        total += *p;
    }
    total
}

/// Divides the scores by their total; a zero total gives the uniform distribution (returns
/// true then).
fn normalise(probs: &mut [f64], total: f64) -> bool {
    if total > 0.0 {
        for p in probs.iter_mut() {
            *p /= total;
        }
        false
    } else {
        let u = 1.0 / probs.len() as f64;
        for p in probs.iter_mut() {
            *p = u;
        }
        true
    }
}

/// One (goal, type) pair of a [`Recogniser::plan`]: its goal, the root of its tree in the
/// recogniser's flattened trees (none when the model has no tree for the pair) and its prior.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannedGoal {
    /// The goal.
    pub goal: usize,
    root: Option<u32>,
    /// The prior of (goal, type); 0 when the model has none.
    pub prior: f64,
}

/// The posterior of one sample with `model` (see [`Recogniser::posterior`]; index the model
/// once with [`Recogniser::new`] when calling this often).
pub fn posterior(model: &GritModel, cands: &[Candidate], method: Method) -> Result<Posterior, InferError> {
    Recogniser::new(model).posterior(cands, method)
}

/// Validation metrics of a model on dataset rows: mean over samples of
/// `[predicted == true_goal]` and of `P(true goal)`.
pub fn accuracy_and_true_goal_prob(
    model: &GritModel,
    rows: &[Row],
    method: Method,
) -> Result<(f64, f64), InferError> {
    let posts = Recogniser::new(model).batch(rows, method)?;
    if posts.is_empty() {
        return Ok((f64::NAN, f64::NAN));
    }
    let n = posts.len() as f64;
    let acc = posts
        .iter()
        .filter(|s| s.posterior.predicted() == s.true_goal)
        .count() as f64
        / n;
    let ptrue = posts
        .iter()
        .map(|s| s.posterior.prob_of(s.true_goal))
        .sum::<f64>()
        / n;
    Ok((acc, ptrue))
}
