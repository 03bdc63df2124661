//! Evaluation: metrics per fraction observed, tables and plots.
//!
//! Input: one [`SamplePosterior`] per unique sample `(episode, agent_id, frame_id)` of the test
//! split, holding the posterior over the goals reachable at that sample. Output per method and
//! per fraction-observed bin (11 bins: 0, 0.1, ..., 1) and overall:
//!
//! | metric | per sample | notes |
//! |---|---|---|
//! | accuracy | `[argmax_g P(g) == true goal]` | ties → lowest goal index |
//! | normalised entropy | `H / ln(#reachable)`, `H = −Σ p ln p` (natural log, 0 ln 0 = 0) | 0 when only one goal is reachable |
//! | entropy | `H` | raw, for reference |
//! | true-goal probability | `P(true goal)` | 0 when the true goal is not reachable |
//! | cross-entropy | `−ln max(P(true goal), PROB_FLOOR)` | [`PROB_FLOOR`] = 1e-6; the count of `P(true goal) = 0` is reported |
//! | max / min probability | `max_g P(g)`, `min_g P(g)` | the reference's "mean max/min probability" |
//!
//! Each mean comes with its standard error of the mean, `SEM = s / √n` with the sample standard
//! deviation `s` (ddof = 1, as pandas `.sem()`); SEM is NaN for n < 2 (written as an empty CSV
//! field). In a bin each vehicle has one sample, so that is the SEM of every bin. The `all` row
//! pools a vehicle's samples at all fractions, which are not independent: its SEM is
//! clustered by vehicle ([`mean_sem_clustered`]; NaN for fewer than two vehicles), so it does
//! not shrink by √11 for samples that say nearly the same thing.
//!
//! The GRIT reference's two metric bugs are not copied: its "cross entropy" used the *maximum*
//! probability instead of the true goal's, and its "normalised entropy" plot showed the raw
//! entropy (Q9, Q10; reference-grit.md §8.3).
//!
//! Metrics are computed over the samples sorted by `(episode, agent_id, frame_id)`, so the
//! results do not depend on the input order.

pub mod plot;

use crate::scenario::GoalType;
use crate::util::{write_atomic, IoError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Number of fraction-observed bins (0, 0.1, ..., 1).
pub const NUM_BINS: usize = 11;

/// Probability floor of the cross-entropy: `−ln max(p_true, PROB_FLOOR)`, so a sample that
/// gives the true goal probability 0 costs `−ln 1e-6 ≈ 13.8` nats instead of infinity.
pub const PROB_FLOOR: f64 = 1e-6;

/// Tolerance on `Σ p = 1` for a sample's posterior.
pub const SUM_TOLERANCE: f64 = 1e-6;

/// An evaluation error.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EvalError {
    /// A sample is malformed.
    #[error("method {method}, sample (episode {episode}, agent {agent_id}, frame {frame_id}): {message}")]
    Sample {
        /// The method evaluated.
        method: String,
        /// `episode`.
        episode: u32,
        /// `agent_id`.
        agent_id: u32,
        /// `frame_id`.
        frame_id: u32,
        /// What is wrong.
        message: String,
    },
    /// Nothing to evaluate or compare.
    #[error("{0}")]
    Empty(String),
    /// Writing an output failed.
    #[error(transparent)]
    Io(#[from] IoError),
    /// Drawing a plot failed.
    #[error("{path}: plot: {message}")]
    Plot {
        /// The output file.
        path: PathBuf,
        /// The drawing backend's message.
        message: String,
    },
}

/// The posterior over the reachable goals of one sample (one vehicle at one frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SamplePosterior {
    /// Recording (episode) id.
    pub episode: u32,
    /// Track id of the vehicle.
    pub agent_id: u32,
    /// Frame of the sample.
    pub frame_id: u32,
    /// Fraction of the trajectory observed: 0, 0.1, ..., 1.
    pub fraction_observed: f64,
    /// The vehicle's true goal (goal index).
    pub true_goal: usize,
    /// The type of the true goal for this vehicle (from its first observed state, as the
    /// dataset's `true_goal_type`).
    pub true_goal_type: GoalType,
    /// The reachable goals (goal indices), distinct.
    pub goals: Vec<usize>,
    /// The goal type of each of `goals` for this vehicle at this sample, same order.
    pub goal_types: Vec<GoalType>,
    /// `P(goal)` for each of `goals`, same order; non-negative, summing to 1.
    pub probs: Vec<f64>,
}

impl SamplePosterior {
    /// The predicted goal: the argmax of the posterior, ties broken towards the lowest goal
    /// index. `None` without goals.
    pub fn predicted(&self) -> Option<usize> {
        let mut best: Option<(usize, f64)> = None;
        for (&g, &p) in self.goals.iter().zip(&self.probs) {
            best = match best {
                Some((bg, bp)) if bp > p || (bp == p && bg < g) => Some((bg, bp)),
                _ => Some((g, p)),
            };
        }
        best.map(|b| b.0)
    }

    /// The type of the predicted goal ([`Self::predicted`]); `None` without goals.
    pub fn predicted_goal_type(&self) -> Option<GoalType> {
        let g = self.predicted()?;
        let i = self.goals.iter().position(|&h| h == g)?;
        self.goal_types.get(i).copied()
    }

    /// `P(true goal)`; 0 if the true goal is not among the reachable goals.
    pub fn true_prob(&self) -> f64 {
        self.goals
            .iter()
            .position(|&g| g == self.true_goal)
            .map(|i| self.probs[i])
            .unwrap_or(0.0)
    }

    /// Entropy `−Σ p ln p` in nats (0 ln 0 = 0).
    pub fn entropy(&self) -> f64 {
        // `0 − Σ` rather than `−Σ`, so that a certain posterior gives +0, not −0.
        0.0 - self
            .probs
            .iter()
            .filter(|&&p| p > 0.0)
            .map(|&p| p * p.ln())
            .sum::<f64>()
    }

    /// Normalised entropy `H / ln(#reachable goals)` in [0, 1]; 0 with a single goal.
    pub fn norm_entropy(&self) -> f64 {
        let n = self.goals.len();
        if n < 2 {
            0.0
        } else {
            self.entropy() / (n as f64).ln()
        }
    }

    /// Cross-entropy term `−ln max(P(true goal), PROB_FLOOR)`.
    pub fn cross_entropy(&self) -> f64 {
        -self.true_prob().max(PROB_FLOOR).ln()
    }

    /// The fraction-observed bin (0..=10).
    pub fn bin(&self) -> Option<usize> {
        fraction_bin(self.fraction_observed)
    }

    fn check(&self, method: &str) -> Result<usize, EvalError> {
        let err = |message: String| EvalError::Sample {
            method: method.to_string(),
            episode: self.episode,
            agent_id: self.agent_id,
            frame_id: self.frame_id,
            message,
        };
        if self.goals.is_empty() {
            return Err(err("no reachable goals".into()));
        }
        if self.goals.len() != self.probs.len() {
            return Err(err(format!(
                "{} goals but {} probabilities",
                self.goals.len(),
                self.probs.len()
            )));
        }
        if self.goals.len() != self.goal_types.len() {
            return Err(err(format!(
                "{} goals but {} goal types",
                self.goals.len(),
                self.goal_types.len()
            )));
        }
        for (i, g) in self.goals.iter().enumerate() {
            if self.goals[..i].contains(g) {
                return Err(err(format!("goal {g} listed twice")));
            }
        }
        if let Some(p) = self.probs.iter().find(|p| !p.is_finite() || **p < 0.0) {
            return Err(err(format!(
                "probability {p} is not a finite non-negative number"
            )));
        }
        let s: f64 = self.probs.iter().sum();
        if (s - 1.0).abs() > SUM_TOLERANCE {
            return Err(err(format!("probabilities sum to {s}, not 1")));
        }
        self.bin().ok_or_else(|| {
            err(format!(
                "fraction_observed {} is not one of 0, 0.1, ..., 1",
                self.fraction_observed
            ))
        })
    }
}

/// The bin of a fraction observed: `k` for `k/10` (within 1e-6), else `None`.
pub fn fraction_bin(f: f64) -> Option<usize> {
    if !f.is_finite() {
        return None;
    }
    let k = (f * 10.0).round();
    if (0.0..=10.0).contains(&k) && (f - k / 10.0).abs() <= 1e-6 {
        Some(k as usize)
    } else {
        None
    }
}

/// The fraction observed of bin `k`: `k / 10`.
pub fn bin_fraction(k: usize) -> f64 {
    k as f64 / 10.0
}

/// A mean with its standard error. In JSON a NaN is written as `null` (serde_json's choice)
/// and read back as NaN.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stat {
    /// Mean (NaN for no values).
    #[serde(deserialize_with = "nan_if_null")]
    pub mean: f64,
    /// Standard error of the mean: sample standard deviation (ddof = 1) / √n (NaN for n < 2),
    /// or clustered by vehicle over samples of several fractions ([`mean_sem_clustered`]).
    #[serde(deserialize_with = "nan_if_null")]
    pub sem: f64,
}

impl Stat {
    /// No value: mean and SEM NaN.
    pub fn nan() -> Stat {
        Stat {
            mean: f64::NAN,
            sem: f64::NAN,
        }
    }
}

/// A number, or NaN for `null`.
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(<Option<f64> as serde::Deserialize>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Mean and SEM (ddof = 1) of some values, summed in the given order.
pub fn mean_sem(values: &[f64]) -> Stat {
    let n = values.len();
    if n == 0 {
        return Stat {
            mean: f64::NAN,
            sem: f64::NAN,
        };
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    if n < 2 {
        return Stat { mean, sem: f64::NAN };
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    Stat {
        mean,
        sem: (var / n as f64).sqrt(),
    }
}

/// Mean and standard error of `values` whose samples come in clusters (`cluster[i]` is the
/// cluster of `values[i]`; here: the vehicle, whose samples at several fractions observed are
/// not independent). The mean is the plain mean; the SEM is the cluster-robust one (CR1):
/// `√(C/(C−1) · Σ_c (Σ_{i∈c} (x_i − x̄))²) / n` over `C` clusters, NaN for `C < 2`. When every
/// cluster holds one sample this is [`mean_sem`] (`s/√n`, ddof = 1), which is what is
/// computed then, bit for bit.
pub fn mean_sem_clustered<K: Ord + Copy>(values: &[f64], cluster: &[K]) -> Stat {
    assert_eq!(values.len(), cluster.len(), "one cluster per value");
    let clusters: std::collections::BTreeSet<K> = cluster.iter().copied().collect();
    if clusters.len() == values.len() {
        return mean_sem(values);
    }
    let n = values.len();
    let mean = values.iter().sum::<f64>() / n as f64;
    let c = clusters.len();
    if c < 2 {
        return Stat { mean, sem: f64::NAN };
    }
    let mut resid: std::collections::BTreeMap<K, f64> = std::collections::BTreeMap::new();
    for (&v, &k) in values.iter().zip(cluster) {
        *resid.entry(k).or_default() += v - mean;
    }
    let ss: f64 = resid.values().map(|r| r * r).sum();
    Stat {
        mean,
        sem: (c as f64 / (c - 1) as f64 * ss).sqrt() / n as f64,
    }
}

/// The metrics of a set of samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Number of samples.
    pub n: usize,
    /// Accuracy (argmax = true goal, ties → lowest goal index).
    pub accuracy: Stat,
    /// Normalised entropy `H / ln(#reachable)`.
    pub norm_entropy: Stat,
    /// Raw entropy `H` (nats).
    pub entropy: Stat,
    /// Probability of the true goal.
    pub true_goal_prob: Stat,
    /// Cross-entropy `−ln max(p_true, PROB_FLOOR)`.
    pub cross_entropy: Stat,
    /// Number of samples with `p_true = 0`.
    pub n_true_prob_zero: usize,
    /// The largest probability of the posterior (the reference's "mean max probability"; NaN
    /// when read from a result written before it was computed).
    #[serde(default = "Stat::nan")]
    pub max_prob: Stat,
    /// The smallest probability of the posterior (the reference's "mean min probability").
    #[serde(default = "Stat::nan")]
    pub min_prob: Stat,
}

/// Computes [`Metrics`] over samples (assumed valid; see [`evaluate`]).
pub fn metrics(samples: &[&SamplePosterior]) -> Metrics {
    // A vehicle's samples are one cluster ([`mean_sem_clustered`]): in a bin each vehicle has
    // one sample (the plain SEM), over all bins it has up to 11 correlated ones.
    let vehicles: Vec<(u32, u32)> = samples.iter().map(|s| (s.episode, s.agent_id)).collect();
    let col = |f: &dyn Fn(&SamplePosterior) -> f64| -> Stat {
        let v: Vec<f64> = samples.iter().map(|s| f(s)).collect();
        mean_sem_clustered(&v, &vehicles)
    };
    Metrics {
        n: samples.len(),
        accuracy: col(&|s| f64::from(u8::from(s.predicted() == Some(s.true_goal)))),
        norm_entropy: col(&|s| s.norm_entropy()),
        entropy: col(&|s| s.entropy()),
        true_goal_prob: col(&|s| s.true_prob()),
        cross_entropy: col(&|s| s.cross_entropy()),
        n_true_prob_zero: samples.iter().filter(|s| s.true_prob() == 0.0).count(),
        max_prob: col(&|s| s.probs.iter().copied().fold(f64::NAN, f64::max)),
        min_prob: col(&|s| s.probs.iter().copied().fold(f64::NAN, f64::min)),
    }
}

/// One method's evaluation: per fraction-observed bin and overall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodEval {
    /// Method name (`GRIT`, `GRIT-no-DT`, ...).
    pub method: String,
    /// Metrics of bins 0..=10 (fraction observed `k/10`).
    pub bins: Vec<Metrics>,
    /// Metrics over all samples.
    pub overall: Metrics,
}

/// Validates the samples and computes one method's metrics. Errors: a malformed sample
/// (no goals, length mismatch, duplicate goal, negative/non-finite probability, sum ≠ 1,
/// fraction not a multiple of 0.1 in [0, 1]), a duplicate sample key, or no samples.
pub fn evaluate(method: &str, samples: &[SamplePosterior]) -> Result<MethodEval, EvalError> {
    if samples.is_empty() {
        return Err(EvalError::Empty(format!("method {method}: no samples")));
    }
    let mut sorted: Vec<(&SamplePosterior, usize)> = Vec::with_capacity(samples.len());
    for s in samples {
        sorted.push((s, s.check(method)?));
    }
    sorted.sort_by_key(|(s, _)| (s.episode, s.agent_id, s.frame_id));
    for w in sorted.windows(2) {
        let (a, b) = (w[0].0, w[1].0);
        if (a.episode, a.agent_id, a.frame_id) == (b.episode, b.agent_id, b.frame_id) {
            return Err(EvalError::Sample {
                method: method.to_string(),
                episode: a.episode,
                agent_id: a.agent_id,
                frame_id: a.frame_id,
                message: "sample listed twice".into(),
            });
        }
    }
    let all: Vec<&SamplePosterior> = sorted.iter().map(|(s, _)| *s).collect();
    let bins = (0..NUM_BINS)
        .map(|k| {
            let in_bin: Vec<&SamplePosterior> =
                sorted.iter().filter(|(_, b)| *b == k).map(|(s, _)| *s).collect();
            metrics(&in_bin)
        })
        .collect();
    Ok(MethodEval {
        method: method.to_string(),
        bins,
        overall: metrics(&all),
    })
}

impl MethodEval {
    /// The mean over the 11 bins of a bin metric (bins without samples are skipped), e.g. the
    /// accuracy "averaged over fractions".
    pub fn bin_average(&self, f: impl Fn(&Metrics) -> Stat) -> f64 {
        let v: Vec<f64> = self.bins.iter().filter(|m| m.n > 0).map(|m| f(m).mean).collect();
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    }
}

/// A number for CSV: shortest round-trip form; NaN as an empty field.
fn num(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v}")
    }
}

/// The long-format metric table columns.
pub const METRICS_COLUMNS: [&str; 19] = [
    "method",
    "fraction_observed",
    "n",
    "accuracy",
    "accuracy_sem",
    "norm_entropy",
    "norm_entropy_sem",
    "entropy",
    "entropy_sem",
    "true_goal_prob",
    "true_goal_prob_sem",
    "cross_entropy",
    "cross_entropy_sem",
    "n_true_prob_zero",
    "prob_floor",
    "max_prob",
    "max_prob_sem",
    "min_prob",
    "min_prob_sem",
];

fn metrics_fields(m: &Metrics) -> Vec<String> {
    vec![
        m.n.to_string(),
        num(m.accuracy.mean),
        num(m.accuracy.sem),
        num(m.norm_entropy.mean),
        num(m.norm_entropy.sem),
        num(m.entropy.mean),
        num(m.entropy.sem),
        num(m.true_goal_prob.mean),
        num(m.true_goal_prob.sem),
        num(m.cross_entropy.mean),
        num(m.cross_entropy.sem),
        m.n_true_prob_zero.to_string(),
        num(PROB_FLOOR),
        num(m.max_prob.mean),
        num(m.max_prob.sem),
        num(m.min_prob.mean),
        num(m.min_prob.sem),
    ]
}

/// Writes the long-format metric table ([`METRICS_COLUMNS`]): per method, one row per bin
/// (`fraction_observed` 0, 0.1, ..., 1) and one row `all`. Atomic.
pub fn write_metrics_csv(path: &Path, evals: &[MethodEval]) -> Result<(), EvalError> {
    write_atomic(path, |w| {
        writeln!(w, "{}", METRICS_COLUMNS.join(","))?;
        for e in evals {
            let rows = e
                .bins
                .iter()
                .enumerate()
                .map(|(k, m)| (format!("{}", bin_fraction(k)), m))
                .chain(std::iter::once(("all".to_string(), &e.overall)));
            for (frac, m) in rows {
                writeln!(
                    w,
                    "{},{frac},{}",
                    csv_text(&e.method),
                    metrics_fields(m).join(",")
                )?;
            }
        }
        Ok(())
    })?;
    Ok(())
}

/// Writes the methods side by side: one row per bin plus `all`, columns
/// `fraction_observed, <method>_n, <method>_accuracy, <method>_accuracy_sem,
/// <method>_norm_entropy, <method>_norm_entropy_sem, <method>_true_goal_prob,
/// <method>_true_goal_prob_sem, <method>_cross_entropy, <method>_cross_entropy_sem` for each
/// method in order. Atomic.
pub fn write_comparison_csv(path: &Path, evals: &[MethodEval]) -> Result<(), EvalError> {
    if evals.is_empty() {
        return Err(EvalError::Empty("no methods to compare".into()));
    }
    write_atomic(path, |w| {
        let mut header = vec!["fraction_observed".to_string()];
        for e in evals {
            for c in [
                "n",
                "accuracy",
                "accuracy_sem",
                "norm_entropy",
                "norm_entropy_sem",
                "true_goal_prob",
                "true_goal_prob_sem",
                "cross_entropy",
                "cross_entropy_sem",
            ] {
                header.push(csv_text(&format!("{}_{c}", e.method)));
            }
        }
        writeln!(w, "{}", header.join(","))?;
        for k in 0..=NUM_BINS {
            let mut row = vec![if k < NUM_BINS {
                format!("{}", bin_fraction(k))
            } else {
                "all".to_string()
            }];
            for e in evals {
                let m = if k < NUM_BINS { &e.bins[k] } else { &e.overall };
                row.extend([
                    m.n.to_string(),
                    num(m.accuracy.mean),
                    num(m.accuracy.sem),
                    num(m.norm_entropy.mean),
                    num(m.norm_entropy.sem),
                    num(m.true_goal_prob.mean),
                    num(m.true_goal_prob.sem),
                    num(m.cross_entropy.mean),
                    num(m.cross_entropy.sem),
                ]);
            }
            writeln!(w, "{}", row.join(","))?;
        }
        Ok(())
    })?;
    Ok(())
}

/// The columns of [`write_predictions_csv`]. The reference's output has the same content
/// under other names (`model_prediction` for `predicted_goal`, `max_probs`, `model_entropy`,
/// ...); `goals`, `goal_types` and `probs` are `;`-separated lists in the same order.
pub const PREDICTIONS_HEADER: &str = "episode,agent_id,frame_id,fraction_observed,true_goal,true_goal_type,predicted_goal,predicted_goal_type,true_goal_prob,max_prob,min_prob,entropy,norm_entropy,cross_entropy,goals,goal_types,probs";

/// Writes one method's per-sample predictions, sorted by `(episode, agent_id, frame_id)`, with
/// the columns of [`PREDICTIONS_HEADER`]. Atomic.
pub fn write_predictions_csv(path: &Path, samples: &[SamplePosterior]) -> Result<(), EvalError> {
    let mut sorted: Vec<&SamplePosterior> = samples.iter().collect();
    sorted.sort_by_key(|s| (s.episode, s.agent_id, s.frame_id));
    write_atomic(path, |w| {
        writeln!(w, "{}", PREDICTIONS_HEADER)?;
        for s in sorted {
            let max = s.probs.iter().copied().fold(f64::NAN, f64::max);
            let min = s.probs.iter().copied().fold(f64::NAN, f64::min);
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                s.episode,
                s.agent_id,
                s.frame_id,
                s.fraction_observed,
                s.true_goal,
                s.true_goal_type,
                s.predicted().map(|g| g.to_string()).unwrap_or_default(),
                s.predicted_goal_type().map(GoalType::as_str).unwrap_or_default(),
                num(s.true_prob()),
                num(max),
                num(min),
                num(s.entropy()),
                num(s.norm_entropy()),
                num(s.cross_entropy()),
                s.goals
                    .iter()
                    .map(|g| g.to_string())
                    .collect::<Vec<_>>()
                    .join(";"),
                s.goal_types
                    .iter()
                    .map(|t| t.as_str())
                    .collect::<Vec<_>>()
                    .join(";"),
                s.probs.iter().map(|&p| num(p)).collect::<Vec<_>>().join(";"),
            )?;
        }
        Ok(())
    })?;
    Ok(())
}

/// Quotes a CSV field if it needs it.
fn csv_text(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Inference-time statistics (seconds per vehicle or per call).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TimingStats {
    /// Number of measurements.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Standard error of the mean (ddof = 1; NaN for n < 2).
    pub sem: f64,
    /// Median (linear interpolation between order statistics, as numpy's default).
    pub p50: f64,
    /// 99th percentile (same interpolation).
    pub p99: f64,
    /// Maximum.
    pub max: f64,
}

/// The `q`-th percentile (0..=100) of sorted values, interpolating linearly at rank
/// `q/100 · (n − 1)` (numpy's default `linear` method).
pub fn percentile_sorted(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = q / 100.0 * (sorted.len() - 1) as f64;
    let lo = rank.floor() as usize;
    let hi = rank.ceil() as usize;
    let frac = rank - lo as f64;
    sorted[lo] + (sorted[hi] - sorted[lo]) * frac
}

/// Timing statistics of some durations in seconds; `None` if empty or any value is negative
/// or not finite.
pub fn timing_stats(seconds: &[f64]) -> Option<TimingStats> {
    if seconds.is_empty() || seconds.iter().any(|s| !s.is_finite() || *s < 0.0) {
        return None;
    }
    let mut sorted = seconds.to_vec();
    sorted.sort_by(f64::total_cmp);
    let st = mean_sem(seconds);
    Some(TimingStats {
        n: seconds.len(),
        mean: st.mean,
        sem: st.sem,
        p50: percentile_sorted(&sorted, 50.0),
        p99: percentile_sorted(&sorted, 99.0),
        max: sorted[sorted.len() - 1],
    })
}

/// Writes timing statistics, one row per label: `label, n, mean_s, sem_s, p50_s, p99_s, max_s`.
/// Atomic.
pub fn write_timing_csv(path: &Path, rows: &[(String, TimingStats)]) -> Result<(), EvalError> {
    write_atomic(path, |w| {
        writeln!(w, "label,n,mean_s,sem_s,p50_s,p99_s,max_s")?;
        for (label, t) in rows {
            writeln!(
                w,
                "{},{},{},{},{},{},{}",
                csv_text(label),
                t.n,
                num(t.mean),
                num(t.sem),
                num(t.p50),
                num(t.p99),
                num(t.max)
            )?;
        }
        Ok(())
    })?;
    Ok(())
}

/// A statistic for tables: `0.812 ± 0.031`, the mean alone when the SEM is undefined, `-` when
/// the mean is.
pub fn stat_text(s: Stat) -> String {
    if s.mean.is_nan() {
        "-".to_string()
    } else if s.sem.is_nan() {
        format!("{:.3}", s.mean)
    } else {
        format!("{:.3} ± {:.3}", s.mean, s.sem)
    }
}

/// A plain-text table for terminals and notes: one row per fraction observed plus `all`, with
/// the number of samples `n` in it and per method `accuracy ± SEM` and `normalised entropy ±
/// SEM` (3 decimals), then the bin-averaged accuracy and a line saying what ± is. Methods in
/// the given order.
pub fn summary_table(evals: &[MethodEval]) -> String {
    let cell = stat_text;
    let mut rows: Vec<Vec<String>> = Vec::new();
    // `n`: the samples in the bin (the first method's; methods are scored on the same ones).
    let mut header = vec!["fraction".to_string(), "n".to_string()];
    for e in evals {
        header.push(format!("{} accuracy", e.method));
        header.push(format!("{} norm. entropy", e.method));
    }
    rows.push(header);
    for k in 0..=NUM_BINS {
        let n = evals
            .first()
            .map(|e| if k < NUM_BINS { e.bins[k].n } else { e.overall.n })
            .unwrap_or(0);
        let mut r = vec![
            if k < NUM_BINS {
                format!("{:.1}", bin_fraction(k))
            } else {
                "all".to_string()
            },
            n.to_string(),
        ];
        for e in evals {
            let m = if k < NUM_BINS { &e.bins[k] } else { &e.overall };
            r.push(cell(m.accuracy));
            r.push(cell(m.norm_entropy));
        }
        rows.push(r);
    }
    let mut avg = vec!["bin mean".to_string(), String::new()];
    for e in evals {
        avg.push(format!("{:.3}", e.bin_average(|m| m.accuracy)));
        avg.push(format!("{:.3}", e.bin_average(|m| m.norm_entropy)));
    }
    rows.push(avg);
    let ncol = rows[0].len();
    let widths: Vec<usize> = (0..ncol)
        .map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for (i, r) in rows.iter().enumerate() {
        let line: Vec<String> = r
            .iter()
            .zip(&widths)
            .map(|(v, w)| format!("{v:>w$}", w = *w))
            .collect();
        out.push_str(line.join("  ").trim_end());
        out.push('\n');
        if i == 0 {
            let total = widths.iter().sum::<usize>() + 2 * (ncol - 1);
            out.push_str(&"-".repeat(total));
            out.push('\n');
        }
    }
    out.push_str(
        "± is the standard error of the mean; in the `all` row it is clustered by vehicle \
         (a vehicle's samples at the 11 fractions are not independent)\n",
    );
    out
}

/// The files [`write_evaluation`] writes into its directory, in the order it writes them (the
/// `timing.*` ones only with timings).
pub const REPORT_FILES: [&str; 8] = [
    "metrics.csv",
    "comparison.csv",
    "fraction_observed.svg",
    "fraction_observed.png",
    "timing.csv",
    "timing.svg",
    "timing.png",
    "summary.txt",
];

/// The files [`write_evaluation`] writes into `dir` ([`REPORT_FILES`]), in the order it writes
/// them; without `timing` (an empty `timings`) not the `timing.*` ones. A command checks them
/// ([`crate::util::check_file_targets`]) before it writes anything.
pub fn evaluation_files(dir: &Path, timing: bool) -> Vec<PathBuf> {
    REPORT_FILES
        .iter()
        .filter(|n| timing || !n.starts_with("timing."))
        .map(|n| dir.join(n))
        .collect()
}

/// Writes a scenario's evaluation into `dir`: `metrics.csv` ([`write_metrics_csv`]),
/// `comparison.csv` ([`write_comparison_csv`]), `fraction_observed.{svg,png}`
/// ([`plot::plot_fraction_observed`]), `summary.txt` ([`summary_table`]) and, when `timings` is
/// not empty, `timing.csv` and `timing.{svg,png}` ([`plot::plot_timing`]; when it is empty,
/// those of an earlier run are removed). Returns the paths written, in that order.
pub fn write_evaluation(
    dir: &Path,
    title: &str,
    evals: &[MethodEval],
    timings: &[(String, TimingStats)],
) -> Result<Vec<PathBuf>, EvalError> {
    let mut out = Vec::new();
    let p = dir.join("metrics.csv");
    write_metrics_csv(&p, evals)?;
    out.push(p);
    let p = dir.join("comparison.csv");
    write_comparison_csv(&p, evals)?;
    out.push(p);
    out.extend(plot::plot_fraction_observed(
        &dir.join("fraction_observed"),
        title,
        evals,
    )?);
    if !timings.is_empty() {
        let p = dir.join("timing.csv");
        write_timing_csv(&p, timings)?;
        out.push(p);
        out.extend(plot::plot_timing(
            &dir.join("timing"),
            &format!("{title}: inference time per vehicle"),
            timings,
        )?);
    }
    let p = dir.join("summary.txt");
    let text = format!("{title}\n\n{}", summary_table(evals));
    crate::util::write_bytes_atomic(&p, text.as_bytes())?;
    out.push(p);
    debug_assert_eq!(out, evaluation_files(dir, !timings.is_empty()));
    if timings.is_empty() {
        // Timing files of an earlier run into `dir` would describe another model or data.
        let stale: Vec<PathBuf> = evaluation_files(dir, true)
            .into_iter()
            .filter(|p| !out.contains(p))
            .collect();
        crate::util::remove_stale_files(&stale)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins() {
        assert_eq!(fraction_bin(0.0), Some(0));
        assert_eq!(fraction_bin(0.30000000000000004), Some(3));
        assert_eq!(fraction_bin(1.0), Some(10));
        assert_eq!(fraction_bin(0.35), None);
        assert_eq!(fraction_bin(1.1), None);
        assert_eq!(fraction_bin(-0.1), None);
        assert_eq!(fraction_bin(f64::NAN), None);
    }

    #[test]
    fn percentiles_interpolate() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(percentile_sorted(&v, 50.0), 2.5);
        assert!((percentile_sorted(&v, 99.0) - 3.97).abs() < 1e-12);
        assert_eq!(percentile_sorted(&[5.0], 99.0), 5.0);
    }
}
