//! Interpretation of trees and predictions.
//!
//! - Tree figures like the paper's trained-tree figure ([`tree_dot`], [`tree_svg`]): each node
//!   shows its likelihood and its decision rule, each edge the multiplicative weight
//!   child likelihood / parent likelihood and whether it is the True (T) or False (F) branch.
//!   The SVG uses its own tidy layout ([`layout`]: each parent centred over its children,
//!   subtrees packed by their contours), no Graphviz needed.
//! - One prediction explained ([`explain_prediction`]): per goal the path through its tree
//!   with the weight of each step and a sentence ("G1 straight_on has likelihood 0.291
//!   because the vehicle is in the correct lane (×1.97) and its angle in the lane is above
//!   0.05 rad (here 0.10, ×0.30)": the paper's sentence with the observed values), then the
//!   posterior (paper eq. 1; a missing tree counts as 0.5).
//! - Tree statistics ([`tree_stats`]): depth and leaves per tree, and the average depth.

use crate::features::{FEATURE_NAMES, IN_CORRECT_LANE, NUM_FEATURES};
use crate::scenario::GoalType;
use crate::tree::{GoalTree, GritModel, Split, Tree};
use std::fmt::Write;

/// An error in explanation input.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExplainError {
    /// A feature row is unusable (NaN, wrong length, duplicate goal).
    #[error("feature row for G{goal} {goal_type}: {message}")]
    Row {
        /// Goal index.
        goal: usize,
        /// Goal type.
        goal_type: GoalType,
        /// What is wrong.
        message: String,
    },
    /// No goals given, or all posteriors zero.
    #[error("{0}")]
    Input(String),
    /// A row's goal is not one of the model's ([`check_row_pair`]).
    #[error("the model has no goal G{goal} (its goals: {goals})")]
    NoGoal {
        /// Goal index.
        goal: usize,
        /// The model's goals (`G0, G1, ...`).
        goals: String,
    },
    /// A row's (goal, goal type) has neither a tree nor a prior in the model: nothing of the
    /// model is about it ([`check_row_pair`]).
    #[error("the model has no tree for G{goal} {goal_type} (nor a prior; its (goal, type) pairs: {pairs})")]
    NoTree {
        /// Goal index.
        goal: usize,
        /// Goal type.
        goal_type: GoalType,
        /// The model's (goal, type) pairs (`G0 straight_on, ...`).
        pairs: String,
    },
    /// A feature value in a row is NaN or infinite ([`check_feature_row`]).
    #[error("{feature} is {value}")]
    NotFinite {
        /// The feature's name ([`FEATURE_NAMES`]).
        feature: &'static str,
        /// The value given.
        value: f64,
    },
    /// A Boolean feature (`in_correct_lane`) is neither 0 nor 1 ([`check_feature_row`]).
    #[error("{feature} is {value}: it must be 0 or 1 (false or true)")]
    NotBoolean {
        /// The feature's name ([`FEATURE_NAMES`]).
        feature: &'static str,
        /// The value given.
        value: f64,
    },
}

/// Depth and size of one tree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TreeStats {
    /// Goal index.
    pub goal: usize,
    /// Goal type.
    pub goal_type: GoalType,
    /// Decision levels on the longest root-to-leaf path (a single leaf has depth 0).
    pub depth: usize,
    /// Number of leaves.
    pub leaves: usize,
    /// Number of nodes.
    pub nodes: usize,
}

/// Statistics of every tree of a model, in model order.
pub fn tree_stats(model: &GritModel) -> Vec<TreeStats> {
    model
        .trees
        .iter()
        .map(|t| TreeStats {
            goal: t.goal,
            goal_type: t.goal_type,
            depth: t.tree.depth(),
            leaves: t.tree.nodes.iter().filter(|n| n.split.is_none()).count(),
            nodes: t.tree.nodes.len(),
        })
        .collect()
}

/// The mean depth over trees (the paper reports 6.19); 0 for no trees.
pub fn average_depth(stats: &[TreeStats]) -> f64 {
    if stats.is_empty() {
        0.0
    } else {
        stats.iter().map(|s| s.depth as f64).sum::<f64>() / stats.len() as f64
    }
}

/// A statistics table as text.
pub fn stats_table(stats: &[TreeStats]) -> String {
    let mut s = String::from("| tree | depth | leaves | nodes |\n|---|---|---|---|\n");
    for t in stats {
        let _ = writeln!(
            s,
            "| G{} {} | {} | {} | {} |",
            t.goal, t.goal_type, t.depth, t.leaves, t.nodes
        );
    }
    let _ = writeln!(
        s,
        "\naverage depth {:.2} over {} trees",
        average_depth(stats),
        stats.len()
    );
    s
}

/// A threshold, likelihood ratio or likelihood for people ([`crate::util::fixed_or_sig`]).
fn num(x: f64) -> String {
    crate::util::fixed_or_sig(x, 2)
}

/// The decision rule of a split as text: `speed > 5.53`, `in_correct_lane`.
pub fn rule_text(s: &Split) -> String {
    if s.feature == IN_CORRECT_LANE && (0.0..1.0).contains(&s.threshold) {
        "in_correct_lane".to_string()
    } else {
        format!(
            "{} > {}",
            FEATURE_NAMES.get(s.feature).unwrap_or(&"?"),
            num(s.threshold)
        )
    }
}

/// The phrase for taking one branch of a split ("its speed is above 5.53 m/s").
pub fn step_phrase(s: &Split, went_true: bool) -> String {
    phrase_at(s, went_true, &num(s.threshold))
}

/// [`step_phrase`] with the threshold written as `t`.
fn phrase_at(s: &Split, went_true: bool, t: &str) -> String {
    let (yes, no) = match s.feature {
        0 => (
            format!("its path to the goal is longer than {t} m"),
            format!("its path to the goal is at most {t} m"),
        ),
        1 => (
            "the vehicle is in the correct lane".to_string(),
            "the vehicle is not in the correct lane".to_string(),
        ),
        2 => (
            format!("its speed is above {t} m/s"),
            format!("its speed is at most {t} m/s"),
        ),
        3 => (
            format!("its acceleration is above {t} m/s²"),
            format!("its acceleration is at most {t} m/s²"),
        ),
        4 => (
            format!("its angle in the lane is above {t} rad"),
            format!("its angle in the lane is at most {t} rad"),
        ),
        5 => (
            format!("the vehicle in front is more than {t} m away"),
            format!("the vehicle in front is within {t} m"),
        ),
        6 => (
            format!("the vehicle in front is faster than {t} m/s"),
            format!("the vehicle in front is at most {t} m/s fast"),
        ),
        7 => (
            format!("the oncoming vehicle is more than {t} m away"),
            format!("the oncoming vehicle is within {t} m"),
        ),
        _ => (
            format!("the oncoming vehicle is faster than {t} m/s"),
            format!("the oncoming vehicle is at most {t} m/s fast"),
        ),
    };
    let (yes, no) = if s.feature == IN_CORRECT_LANE && !(0.0..1.0).contains(&s.threshold) {
        (
            format!("in_correct_lane > {t}"),
            format!("in_correct_lane <= {t}"),
        )
    } else {
        (yes, no)
    };
    if went_true {
        yes
    } else {
        no
    }
}

/// The multiplicative weight child / parent of an edge (∞-safe: 1 when the parent is 0).
pub fn edge_weight(tree: &Tree, parent: usize, child: usize) -> f64 {
    let p = tree.nodes[parent].likelihood;
    if p == 0.0 {
        1.0
    } else {
        tree.nodes[child].likelihood / p
    }
}

fn title_of(gt: &GoalTree) -> String {
    format!("G{} {}", gt.goal, gt.goal_type)
}

/// The tree as Graphviz DOT (nodes: likelihood and rule; edges: T/F and weight).
pub fn tree_dot(gt: &GoalTree) -> String {
    let t = &gt.tree;
    let mut s = String::new();
    let _ = writeln!(s, "digraph \"{}\" {{", title_of(gt));
    let _ = writeln!(s, "  label=\"Tree for {}\"; labelloc=t; node [shape=box, style=\"rounded,filled\", fontname=\"Helvetica\"];", title_of(gt));
    for (i, n) in t.nodes.iter().enumerate() {
        let (rule, fill) = match n.split {
            Some(sp) => (rule_text(&sp), "#ffffff".to_string()),
            None => ("leaf".to_string(), leaf_fill(n.likelihood)),
        };
        let _ = writeln!(
            s,
            "  n{i} [label=\"{}\\n{rule}\", fillcolor=\"{fill}\"];",
            crate::util::fixed_or_sig(n.likelihood, 3)
        );
    }
    for (i, n) in t.nodes.iter().enumerate() {
        if let Some(sp) = n.split {
            for (c, tf, col) in [(sp.true_child, "T", "#1a7f37"), (sp.false_child, "F", "#b42318")] {
                let w = edge_weight(t, i, c as usize);
                let _ = writeln!(
                    s,
                    "  n{i} -> n{c} [label=\"{tf} ×{}\", color=\"{col}\", fontcolor=\"{col}\"];",
                    num(w)
                );
            }
        }
    }
    s.push_str("}\n");
    s
}

fn leaf_fill(l: f64) -> String {
    // White → green for high likelihoods, white → red for low ones.
    let l = l.clamp(0.0, 1.0);
    let (r, g, b) = if l >= 0.5 {
        let k = (l - 0.5) * 2.0;
        (255.0 - 120.0 * k, 255.0 - 40.0 * k, 255.0 - 120.0 * k)
    } else {
        let k = (0.5 - l) * 2.0;
        (255.0 - 20.0 * k, 255.0 - 110.0 * k, 255.0 - 110.0 * k)
    };
    format!("#{:02x}{:02x}{:02x}", r as u8, g as u8, b as u8)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The contour of a subtree in [`layout`]: per level below its root, the (min, max) column
/// of its nodes relative to the root. Stored deepest level first, so that a parent adds its
/// own level at the end, and relative to `shift`, so that moving the whole subtree sideways
/// is one addition.
#[derive(Debug, Default)]
struct Contour {
    /// (min, max) − `shift` per level, the deepest first (the root's level is the last).
    rev: Vec<(f64, f64)>,
    /// What every stored value is relative to.
    shift: f64,
}

impl Contour {
    /// A single node: one level, at column 0.
    fn leaf() -> Self {
        Contour {
            rev: vec![(0.0, 0.0)],
            shift: 0.0,
        }
    }

    /// Levels of the subtree (the root's included).
    fn levels(&self) -> usize {
        self.rev.len()
    }

    /// (min, max) of level `d` below the root (0: the root).
    fn at(&self, d: usize) -> (f64, f64) {
        let (lo, hi) = self.rev[self.rev.len() - 1 - d];
        (lo + self.shift, hi + self.shift)
    }

    /// Widens level `d` to include (lo, hi).
    fn merge(&mut self, d: usize, (lo, hi): (f64, f64)) {
        let (a, b) = self.at(d);
        let k = self.rev.len() - 1 - d;
        self.rev[k] = (a.min(lo) - self.shift, b.max(hi) - self.shift);
    }

    /// Adds a new root level at column 0 above the current root (which is then level 1).
    fn push_top(&mut self) {
        self.rev.push((-self.shift, -self.shift));
    }
}

/// Node positions of a tidy layout (after Reingold and Tilford): every internal node centred
/// over its two children, the true branch on the left, and each right subtree pushed as close
/// to its left sibling as their contours allow, at least one column apart on every level they
/// share. A shallow leaf therefore does not claim a column of its own below its level, and an
/// unbalanced tree is drawn much narrower than one column per leaf. Returns (column, level) per
/// node, the leftmost node at column 0.
pub fn layout(tree: &Tree) -> Vec<(f64, usize)> {
    let n = tree.nodes.len();
    // Per node: its x relative to its parent, and its subtree's contour: (min, max) x per
    // level below it, relative to the node itself.
    let mut rel = vec![0.0f64; n];
    let mut contour: Vec<Contour> = (0..n).map(|_| Contour::default()).collect();
    let mut level = vec![0usize; n];
    // Iterative post-order.
    let mut stack = vec![(0usize, false)];
    while let Some((i, done)) = stack.pop() {
        match tree.nodes[i].split {
            None => contour[i] = Contour::leaf(),
            Some(s) if done => {
                let (l, r) = (s.true_child as usize, s.false_child as usize);
                let (lc, rc) = (std::mem::take(&mut contour[l]), std::mem::take(&mut contour[r]));
                let shared = lc.levels().min(rc.levels());
                let sep = (0..shared)
                    .map(|d| lc.at(d).1 - rc.at(d).0 + 1.0)
                    .fold(1.0, f64::max);
                rel[l] = -sep / 2.0;
                rel[r] = sep / 2.0;
                // The deeper side's contour becomes the node's (shifted, not copied), the other
                // side's levels merged into it: each merge costs the shallower side's depth,
                // so a deep, thin tree is laid out in linear time (copying the deeper side
                // made a chain of n splits cost n² / 2).
                let (mut deep, deep_off, shallow, shallow_off) = if lc.levels() >= rc.levels() {
                    (lc, -sep / 2.0, rc, sep / 2.0)
                } else {
                    (rc, sep / 2.0, lc, -sep / 2.0)
                };
                deep.shift += deep_off;
                for d in 0..shallow.levels() {
                    let (lo, hi) = shallow.at(d);
                    deep.merge(d, (lo + shallow_off, hi + shallow_off));
                }
                deep.push_top();
                contour[i] = deep;
            }
            Some(s) => {
                level[s.true_child as usize] = level[i] + 1;
                level[s.false_child as usize] = level[i] + 1;
                stack.push((i, true));
                stack.push((s.false_child as usize, false));
                stack.push((s.true_child as usize, false));
            }
        }
    }
    // Absolute positions, parents before children (pre-order).
    let mut x = vec![0.0f64; n];
    let mut stack = vec![0usize];
    while let Some(i) = stack.pop() {
        if let Some(s) = tree.nodes[i].split {
            for c in [s.true_child as usize, s.false_child as usize] {
                x[c] = x[i] + rel[c];
                stack.push(c);
            }
        }
    }
    let min = x.iter().copied().fold(f64::INFINITY, f64::min);
    x.iter().zip(&level).map(|(&v, &d)| (v - min, d)).collect()
}

/// The tree as a standalone SVG figure.
pub fn tree_svg(gt: &GoalTree) -> String {
    let t = &gt.tree;
    let pos = layout(t);
    let col_w = 190.0;
    let lvl_h = 110.0;
    let box_h = 40.0;
    let margin = 30.0;
    let top = 60.0;
    let cols = pos.iter().map(|p| p.0).fold(0.0, f64::max) + 1.0;
    let levels = pos.iter().map(|p| p.1).max().unwrap_or(0) + 1;
    let width = (cols * col_w + 2.0 * margin).max(420.0);
    let height = top + (levels - 1) as f64 * lvl_h + box_h + margin;
    let cx = |i: usize| margin + pos[i].0 * col_w + col_w / 2.0;
    let cy = |i: usize| top + pos[i].1 as f64 * lvl_h + box_h / 2.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"Helvetica, Arial, sans-serif\">"
    );
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>");
    let _ = writeln!(
        s,
        "<text x=\"{margin}\" y=\"26\" font-size=\"18\" font-weight=\"bold\">Tree for {}</text>",
        esc(&title_of(gt))
    );
    let _ = writeln!(
        s,
        "<text x=\"{margin}\" y=\"44\" font-size=\"11\" fill=\"#475467\">node: likelihood L(x|g) and decision rule; edge: True (T) / False (F) and weight child/parent</text>"
    );
    // Edges first.
    for (i, n) in t.nodes.iter().enumerate() {
        if let Some(sp) = n.split {
            for (c, tf, col) in [
                (sp.true_child as usize, "T", "#1a7f37"),
                (sp.false_child as usize, "F", "#b42318"),
            ] {
                let (x1, y1) = (cx(i), cy(i) + box_h / 2.0);
                let (x2, y2) = (cx(c), cy(c) - box_h / 2.0);
                let _ = writeln!(s, "<line x1=\"{x1:.1}\" y1=\"{y1:.1}\" x2=\"{x2:.1}\" y2=\"{y2:.1}\" stroke=\"{col}\" stroke-width=\"1.6\"/>");
                let (mx, my) = (x1 + (x2 - x1) * 0.55, y1 + (y2 - y1) * 0.55);
                let w = edge_weight(t, i, c);
                let label = format!("{tf} ×{}", num(w));
                let lw = label.chars().count() as f64 * 7.0 + 6.0;
                let _ = writeln!(
                    s,
                    "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{lw:.1}\" height=\"16\" rx=\"3\" fill=\"#ffffff\" fill-opacity=\"0.9\"/>",
                    mx - lw / 2.0,
                    my - 12.0
                );
                let _ = writeln!(
                    s,
                    "<text x=\"{mx:.1}\" y=\"{my:.1}\" font-size=\"12\" text-anchor=\"middle\" fill=\"{col}\" font-weight=\"bold\">{}</text>",
                    esc(&label)
                );
            }
        }
    }
    // Nodes.
    for (i, n) in t.nodes.iter().enumerate() {
        let (rule, fill) = match n.split {
            Some(sp) => (rule_text(&sp), "#f5f7fa".to_string()),
            None => ("leaf".to_string(), leaf_fill(n.likelihood)),
        };
        let text_w = rule.chars().count().max(8) as f64 * 6.6 + 14.0;
        let bw = text_w.min(col_w - 8.0).max(70.0);
        let (x, y) = (cx(i) - bw / 2.0, cy(i) - box_h / 2.0);
        let _ = writeln!(
            s,
            "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{bw:.1}\" height=\"{box_h}\" rx=\"6\" fill=\"{fill}\" stroke=\"#344054\" stroke-width=\"1\"/>"
        );
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"13\" text-anchor=\"middle\" font-weight=\"bold\">{}</text>",
            cx(i),
            y + 16.0,
            crate::util::fixed_or_sig(n.likelihood, 3)
        );
        let fs = if rule.chars().count() as f64 * 6.6 + 14.0 > col_w - 8.0 {
            10
        } else {
            12
        };
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"{fs}\" text-anchor=\"middle\" fill=\"#344054\">{}</text>",
            cx(i),
            y + 32.0,
            esc(&rule)
        );
    }
    s.push_str("</svg>\n");
    s
}

/// One step along a path.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The node deciding.
    pub node: usize,
    /// Its split.
    pub split: Split,
    /// Whether the true branch was taken.
    pub went_true: bool,
    /// Weight child / parent likelihood.
    pub weight: f64,
    /// The likelihood after the step.
    pub likelihood: f64,
    /// The phrase for the step.
    pub phrase: String,
    /// The observed value of the split's feature as text (none for `in_correct_lane`, whose
    /// phrase says it).
    pub observed: Option<String>,
}

impl Step {
    /// What a sentence says about the step: the phrase, the observed value and the weight,
    /// e.g. "its speed is above 5.53 m/s (here 7.20, ×1.31)".
    pub fn clause(&self) -> String {
        match &self.observed {
            Some(v) => format!("{} (here {v}, ×{})", self.phrase, num(self.weight)),
            None => format!("{} (×{})", self.phrase, num(self.weight)),
        }
    }
}

/// The explanation for one goal.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalExplanation {
    /// Goal index.
    pub goal: usize,
    /// Goal type.
    pub goal_type: GoalType,
    /// The feature row.
    pub features: [f64; NUM_FEATURES],
    /// Whether the model has a tree for the pair (otherwise L = 0.5).
    pub has_tree: bool,
    /// The path.
    pub steps: Vec<Step>,
    /// L(x | goal, type).
    pub likelihood: f64,
    /// π(goal, type).
    pub prior: f64,
    /// P(goal | x) over the given goals.
    pub posterior: f64,
    /// The sentence.
    pub sentence: String,
}

/// A split's threshold and the observed value as text at one precision, the fewest decimals
/// (2 to 6) at which they read as different numbers in the right order: "above 0.05 (here
/// 0.10)", "at most 0.0534 (here 0.0532)". The threshold at 2 decimals when the value is
/// exactly on it.
fn threshold_and_value(threshold: f64, value: f64) -> (String, String) {
    let ordered = |t: &str, v: &str| match (t.parse::<f64>(), v.parse::<f64>()) {
        (Ok(t), Ok(v)) => (v > t) == (value > threshold) && v != t,
        _ => false,
    };
    (2..=6)
        .map(|d| {
            (
                crate::util::fixed_or_sig(threshold, d),
                crate::util::fixed_or_sig(value, d),
            )
        })
        .find(|(t, v)| ordered(t, v))
        .unwrap_or_else(|| {
            if value == threshold {
                (num(threshold), num(value))
            } else {
                (format!("{threshold}"), format!("{value}"))
            }
        })
}

/// The path a row takes through a tree, with the weight and the observed value of each step.
pub fn path_steps(tree: &Tree, x: &[f64; NUM_FEATURES]) -> Vec<Step> {
    let mut steps = Vec::new();
    let mut i = 0usize;
    while let Some(s) = tree.nodes[i].split {
        let went_true = x[s.feature] > s.threshold;
        let c = if went_true { s.true_child } else { s.false_child } as usize;
        let (phrase, observed) = if s.feature == IN_CORRECT_LANE {
            (step_phrase(&s, went_true), None)
        } else {
            let (t, v) = threshold_and_value(s.threshold, x[s.feature]);
            (phrase_at(&s, went_true, &t), Some(v))
        };
        steps.push(Step {
            node: i,
            split: s,
            went_true,
            weight: edge_weight(tree, i, c),
            likelihood: tree.nodes[c].likelihood,
            phrase,
            observed,
        });
        i = c;
    }
    steps
}

/// The sentence for one goal: steps whose weight rounds to ×1.00 are left out.
pub fn sentence(goal: usize, goal_type: GoalType, likelihood: f64, steps: &[Step], has_tree: bool) -> String {
    let head = format!(
        "G{goal} {goal_type} has likelihood {}",
        crate::util::fixed_or_sig(likelihood, 3)
    );
    if !has_tree {
        return format!("{head} (no tree for this goal type: the default 0.5)");
    }
    let parts: Vec<String> = steps
        .iter()
        .filter(|s| format!("{:.2}", s.weight) != "1.00")
        .map(Step::clause)
        .collect();
    match parts.len() {
        0 if steps.is_empty() => format!("{head} (a single leaf: the tree has no decisions)"),
        0 => format!("{head} (no decision on its path changes the likelihood)"),
        1 => format!("{head} because {}", parts[0]),
        n => format!(
            "{head} because {} and {}",
            parts[..n - 1].join(", "),
            parts[n - 1]
        ),
    }
}

/// Checks one feature row of an explanation: every value finite and `in_correct_lane` 0 or 1
/// (the Boolean the features produce; any other value would walk the trees as if it were one
/// of them). The message names the feature.
pub fn check_feature_row(x: &[f64; NUM_FEATURES]) -> Result<(), ExplainError> {
    if let Some(f) = x.iter().position(|v| !v.is_finite()) {
        return Err(ExplainError::NotFinite {
            feature: FEATURE_NAMES[f],
            value: x[f],
        });
    }
    let icl = x[IN_CORRECT_LANE];
    if icl != 0.0 && icl != 1.0 {
        return Err(ExplainError::NotBoolean {
            feature: FEATURE_NAMES[IN_CORRECT_LANE],
            value: icl,
        });
    }
    Ok(())
}

/// The goals a model knows: those of its trees and of its priors.
fn model_goals(model: &GritModel) -> std::collections::BTreeSet<usize> {
    model
        .trees
        .iter()
        .map(|t| t.goal)
        .chain(model.priors.iter().map(|p| p.goal))
        .collect()
}

/// Checks that the model knows a row's (goal, goal type): the goal is one of its goals
/// ([`ExplainError::NoGoal`]), and the pair has a tree or at least a prior
/// ([`ExplainError::NoTree`]; a pair with a prior and no tree counts likelihood 0.5, as in the
/// reference, while one with neither could only ever get posterior 0). The messages list what
/// the model has.
pub fn check_row_pair(model: &GritModel, goal: usize, goal_type: GoalType) -> Result<(), ExplainError> {
    let goals = model_goals(model);
    if !goals.contains(&goal) {
        let list: Vec<String> = goals.iter().map(|h| format!("G{h}")).collect();
        return Err(ExplainError::NoGoal {
            goal,
            goals: list.join(", "),
        });
    }
    if model.tree(goal, goal_type).is_none()
        && !model
            .priors
            .iter()
            .any(|p| p.goal == goal && p.goal_type == goal_type)
    {
        let pairs: std::collections::BTreeSet<(usize, GoalType)> = model
            .trees
            .iter()
            .map(|t| (t.goal, t.goal_type))
            .chain(model.priors.iter().map(|p| (p.goal, p.goal_type)))
            .collect();
        let list: Vec<String> = pairs.iter().map(|(g, t)| format!("G{g} {t}")).collect();
        return Err(ExplainError::NoTree {
            goal,
            goal_type,
            pairs: list.join(", "),
        });
    }
    Ok(())
}

/// Explains one prediction from one feature row per possible goal: the path and sentence per
/// goal and the posterior over the given goals (prior × likelihood, normalised; a pair with
/// no tree has likelihood 0.5 as in the reference). Each row must pass
/// [`check_feature_row`].
pub fn explain_prediction(
    model: &GritModel,
    rows: &[(usize, GoalType, [f64; NUM_FEATURES])],
) -> Result<Vec<GoalExplanation>, ExplainError> {
    if rows.is_empty() {
        return Err(ExplainError::Input("no goals to explain".into()));
    }
    let mut out = Vec::new();
    for (k, (g, ty, x)) in rows.iter().enumerate() {
        let bad = |m: String| ExplainError::Row {
            goal: *g,
            goal_type: *ty,
            message: m,
        };
        check_feature_row(x).map_err(|e| bad(e.to_string()))?;
        let goals = model_goals(model);
        if !goals.contains(g) {
            let list: Vec<String> = goals.iter().map(|h| format!("G{h}")).collect();
            return Err(bad(format!(
                "the model has no goal G{g} (its goals: {})",
                list.join(", ")
            )));
        }
        if rows[..k].iter().any(|(h, t, _)| h == g && t == ty) {
            return Err(bad("given twice".into()));
        }
        let (has_tree, steps, l) = match model.tree(*g, *ty) {
            Some(t) => (true, path_steps(t, x), t.likelihood(x)),
            None => (false, vec![], 0.5),
        };
        let prior = model.prior(*g, *ty);
        out.push(GoalExplanation {
            goal: *g,
            goal_type: *ty,
            features: *x,
            has_tree,
            sentence: sentence(*g, *ty, l, &steps, has_tree),
            steps,
            likelihood: l,
            prior,
            posterior: 0.0,
        });
    }
    let mut scores: Vec<f64> = out.iter().map(|e| e.likelihood * e.prior).collect();
    let mut z: f64 = scores.iter().sum();
    if z < f64::MIN_POSITIVE {
        // Products too small for f64 (priors or likelihoods near 1e-300) are rescaled, as
        // inference does; a row without a prior stays 0.
        z = crate::infer::rescale(&mut scores, |i| (out[i].likelihood, out[i].prior));
    }
    if z <= 0.0 || !z.is_finite() {
        // Say which rows have no prior: a (goal, type) the model never saw counts 0.
        let unknown: Vec<String> = out
            .iter()
            .filter(|e| e.prior == 0.0)
            .map(|e| format!("G{}:{}", e.goal, e.goal_type))
            .collect();
        let known: Vec<String> = model
            .priors
            .iter()
            .filter(|p| p.prior > 0.0)
            .map(|p| format!("G{}:{}", p.goal, p.goal_type))
            .collect();
        return Err(ExplainError::Input(format!(
            "the posterior is undefined: Σ prior·likelihood = 0; the model has no prior for {} \
             (its goals: {})",
            unknown.join(", "),
            known.join(", ")
        )));
    }
    for (e, s) in out.iter_mut().zip(&scores) {
        e.posterior = s / z;
    }
    Ok(out)
}

/// The explanation as text: per goal the path, the sentence, and the posterior table.
pub fn render_explanation(ex: &[GoalExplanation]) -> String {
    let mut s = String::new();
    for e in ex {
        let _ = writeln!(s, "{}", e.sentence);
        if e.has_tree {
            let _ = writeln!(s, "  start at the root: 0.500");
        }
        for st in &e.steps {
            let _ = writeln!(
                s,
                "  node {:>3}: {} → {} ({}): ×{} = {}",
                st.node,
                rule_text(&st.split),
                if st.went_true { "T" } else { "F" },
                st.phrase,
                num(st.weight),
                crate::util::fixed_or_sig(st.likelihood, 3)
            );
        }
    }
    let _ = writeln!(
        s,
        "\n| goal | prior | likelihood | posterior |\n|---|---|---|---|"
    );
    for e in ex {
        let _ = writeln!(
            s,
            "| G{} {} | {} | {} | {} |",
            e.goal,
            e.goal_type,
            crate::util::fixed_or_sig(e.prior, 4),
            crate::util::fixed_or_sig(e.likelihood, 4),
            crate::util::fixed_or_sig(e.posterior, 4)
        );
    }
    if let Some(best) = ex
        .iter()
        .max_by(|a, b| a.posterior.total_cmp(&b.posterior).then(b.goal.cmp(&a.goal)))
    {
        let _ = writeln!(
            s,
            "\nmost probable: G{} {} ({})",
            best.goal,
            best.goal_type,
            crate::util::fixed_or_sig(best.posterior, 3)
        );
    }
    s
}
