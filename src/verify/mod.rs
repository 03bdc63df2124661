//! Formal verification of GRIT models: SMT-LIB2 for Z3, and a native exact verifier.
//!
//! A proposition Ψ ([`props`]) over the trees of a model becomes a [`Query`]; a [`Backend`]
//! decides whether ¬Ψ is satisfiable: unsat means Ψ is **verified**, sat gives a
//! counterexample, which [`counterexample`] replays through plain inference
//! ([`crate::tree::Tree::likelihood`]) and tabulates like the paper's Table I. Backends:
//! [`z3::Z3Backend`] (the `z3` binary over a pipe, [`smt`] encoding) and
//! [`native::NativeBackend`] (exact enumeration of leaf boxes).
//!
//! Semantics shared by both backends: features are real numbers (`in_correct_lane` a Boolean,
//! 1.0/0.0 in rows); a decision is `x > t` with `t` the tree's `f64` threshold taken exactly,
//! i.e. the `f64` semantics of [`crate::tree::Tree::leaf`] (inputs are not cast to `f32`);
//! likelihoods are the leaves' `f64` values, priors the model's, both exact; the posterior is
//! the paper's eq. (1) over the goals of the query. Domain constraints: [`Domain`] and
//! [`query::physical_bounds`]. Proposition families and the proposition-file syntax:
//! [`props`].

pub mod exact;
pub mod native;
pub mod props;
pub mod query;
pub mod sexpr;
pub mod smt;
pub mod z3;

pub use props::{all_families, family_queries, Family, FamilyOptions, Proposition};
pub use query::{Assignment, Domain, Query};
pub use smt::Encoding;

use crate::features::{FEATURE_NAMES, IN_CORRECT_LANE, NUM_FEATURES};
use crate::tree::GritModel;
use query::{eval, nnf, physical_bounds, Inst, ProbValues};
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// An error in verification.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VerifyError {
    /// The solver could not be found, started, or answered unexpectedly.
    #[error("solver: {0}")]
    Solver(String),
    /// A proposition file does not parse.
    #[error("{path}:{line}: {message}")]
    Syntax {
        /// The file.
        path: std::path::PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A model or query is unusable for verification (bad tree, missing goal, zero prior).
    #[error("model: {0}")]
    Model(String),
    /// The two backends disagree (a bug in one of them).
    #[error("backends disagree on {query}: {detail}")]
    Disagreement {
        /// The query name.
        query: String,
        /// Both verdicts.
        detail: String,
    },
    /// An I/O error on a named file.
    #[error(transparent)]
    Io(#[from] crate::util::IoError),
}

/// A backend's answer for ¬Ψ.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// ¬Ψ is unsatisfiable: Ψ holds.
    Verified,
    /// ¬Ψ has a solution: Ψ is violated at these feature values.
    Violated(Assignment),
    /// The solver gave up (timeout, unknown).
    Unknown(String),
}

/// A decision procedure for queries.
pub trait Backend {
    /// `z3` or `native`.
    fn name(&self) -> &'static str;
    /// Decides ¬Ψ of `q` (built from `model`).
    fn check(&mut self, model: &GritModel, q: &Query) -> Result<Outcome, VerifyError>;
    /// Decides the queries in order, calling `done(i, outcome)` as query `i` is decided (in
    /// order). A backend may work on several at once; by default they are checked one after
    /// the other with [`Backend::check`].
    fn check_each(
        &mut self,
        model: &GritModel,
        queries: &[&Query],
        done: &mut dyn FnMut(usize, Outcome) -> Result<(), VerifyError>,
    ) -> Result<(), VerifyError> {
        for (i, q) in queries.iter().enumerate() {
            let o = self.check(model, q)?;
            done(i, o)?;
        }
        Ok(())
    }
}

/// One instance (goal at a time point) of a counterexample.
#[derive(Debug, Clone, PartialEq)]
pub struct CexColumn {
    /// Time point.
    pub scene: usize,
    /// `G1 straight_on`.
    pub goal: String,
    /// The feature row.
    pub features: [f64; NUM_FEATURES],
    /// The tree's likelihood at that row (plain inference).
    pub likelihood: f64,
    /// The posterior within the time point.
    pub probability: f64,
}

/// A counterexample, replayed through plain inference.
#[derive(Debug, Clone, PartialEq)]
pub struct Counterexample {
    /// One column per instance, ordered (time point, goal).
    pub columns: Vec<CexColumn>,
    /// Whether the replayed values satisfy ¬Ψ and the domain (must be true).
    pub replay_ok: bool,
}

/// Replays an assignment: rows per instance, likelihoods with `Tree::likelihood`, posteriors,
/// and whether ¬Ψ and the domain constraints hold there.
pub fn counterexample(model: &GritModel, q: &Query, a: &Assignment) -> Counterexample {
    let insts = q.instances();
    let rows: Vec<[f64; NUM_FEATURES]> = insts.iter().map(|i| q.row(a, *i)).collect();
    let l: Vec<f64> = insts
        .iter()
        .zip(&rows)
        .map(|(i, x)| model.trees[q.slots[i.slot].tree].tree.likelihood(x))
        .collect();
    let pv = ProbValues::new(q, l.clone());
    let mut ok = eval(&nnf(&q.psi, true), a, q, &pv);
    if q.domain == Domain::Physical {
        for x in &rows {
            for (f, v) in x.iter().enumerate() {
                if f == IN_CORRECT_LANE {
                    ok &= *v == 0.0 || *v == 1.0;
                } else {
                    let (lo, hi) = physical_bounds(f);
                    ok &= *v >= lo && *v <= hi;
                }
            }
        }
        if q.slots.len() >= 2 {
            for scene in 0..q.scenes {
                ok &= (0..q.slots.len()).any(|s| a.value(q.var(scene, s, IN_CORRECT_LANE)) > 0.5);
            }
        }
    }
    let columns = insts
        .iter()
        .zip(rows)
        .enumerate()
        .map(|(k, (i, x))| CexColumn {
            scene: i.scene,
            goal: q.slots[i.slot].label(),
            features: x,
            likelihood: l[k],
            probability: pv.p_f64(Inst {
                scene: i.scene,
                slot: i.slot,
            }),
        })
        .collect();
    Counterexample {
        columns,
        replay_ok: ok,
    }
}

impl Counterexample {
    /// A table like the paper's Table I (features per goal, likelihoods, probabilities).
    pub fn table(&self, multi_scene: bool) -> String {
        let mut head = vec!["feature".to_string()];
        for c in &self.columns {
            head.push(if multi_scene {
                format!("{} @t{}", c.goal, c.scene)
            } else {
                c.goal.clone()
            });
        }
        let mut rows: Vec<Vec<String>> = Vec::new();
        for (f, name) in FEATURE_NAMES.iter().enumerate() {
            let mut r = vec![name.to_string()];
            for c in &self.columns {
                r.push(if f == IN_CORRECT_LANE {
                    if c.features[f] > 0.5 { "True" } else { "False" }.to_string()
                } else {
                    exact::short(c.features[f])
                });
            }
            rows.push(r);
        }
        let mut lr = vec!["goal likelihood".to_string()];
        let mut pr = vec!["goal probability".to_string()];
        for c in &self.columns {
            lr.push(crate::util::fixed_or_sig(c.likelihood, 4));
            pr.push(crate::util::fixed_or_sig(c.probability, 4));
        }
        rows.push(lr);
        // A posterior over a single goal is always 1: only shown with two or more goals.
        let per_scene = self.columns.iter().filter(|c| c.scene == 0).count();
        if per_scene > 1 {
            rows.push(pr);
        }
        let widths: Vec<usize> = (0..head.len())
            .map(|k| {
                rows.iter()
                    .map(|r| r[k].len())
                    .chain([head[k].len()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |r: &[String]| {
            let cells: Vec<String> = r.iter().zip(&widths).map(|(c, w)| format!("{c:<w$}")).collect();
            format!("| {} |\n", cells.join(" | "))
        };
        let mut s = line(&head);
        s.push_str(&format!(
            "|{}|\n",
            widths
                .iter()
                .map(|w| "-".repeat(w + 2))
                .collect::<Vec<_>>()
                .join("|")
        ));
        for r in &rows {
            s.push_str(&line(r));
        }
        s
    }
}

/// Status of one proposition.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Ψ holds.
    Verified,
    /// Ψ fails; the counterexample.
    Violated(Box<Counterexample>),
    /// Undecided (solver timeout or unknown).
    Unknown(String),
}

/// The verdict on one proposition instance.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Group (family id or user proposition name).
    pub group: String,
    /// Query name.
    pub name: String,
    /// What Ψ says.
    pub description: String,
    /// Whether it has several time points (for table headings).
    pub multi_scene: bool,
    /// The status.
    pub status: Status,
    /// Wall time of the decision in microseconds: from the previous proposition's decision
    /// (or the start of the run) to this one's, so that with a pipelined backend the times
    /// add up to the run's.
    pub micros: f64,
}

/// Decides every proposition with one backend.
pub fn run(
    model: &GritModel,
    props: &[Proposition],
    backend: &mut dyn Backend,
) -> Result<Vec<Verdict>, VerifyError> {
    let queries: Vec<&Query> = props.iter().map(|p| &p.query).collect();
    // Each proposition's time runs from the previous decision (or the start) to its own:
    // with a backend that works ahead (z3, pipelined) that is the cost per proposition of the
    // whole run, the waits between queries included.
    let mut decided: Vec<Option<(Outcome, f64)>> = vec![None; props.len()];
    let mut last = std::time::Instant::now();
    backend.check_each(model, &queries, &mut |i, o| {
        let now = std::time::Instant::now();
        decided[i] = Some((o, (now - last).as_secs_f64() * 1e6));
        last = now;
        Ok(())
    })?;
    let mut out = Vec::new();
    for (p, d) in props.iter().zip(decided) {
        let Some((o, micros)) = d else {
            return Err(VerifyError::Solver(format!(
                "{}: the backend left the proposition undecided",
                p.query.name
            )));
        };
        let status = match o {
            Outcome::Verified => Status::Verified,
            Outcome::Unknown(w) => Status::Unknown(w),
            Outcome::Violated(a) => Status::Violated(Box::new(counterexample(model, &p.query, &a))),
        };
        out.push(Verdict {
            group: p.group.clone(),
            name: p.query.name.clone(),
            description: p.query.description.clone(),
            multi_scene: p.query.scenes > 1,
            status,
            micros,
        });
    }
    Ok(out)
}

/// Checks that two backends' verdicts agree (verified vs violated; unknowns are skipped).
pub fn check_agreement(a: &[Verdict], b: &[Verdict]) -> Result<(), VerifyError> {
    for (x, y) in a.iter().zip(b) {
        let vx = matches!(x.status, Status::Verified);
        let vy = matches!(y.status, Status::Verified);
        let unk = matches!(x.status, Status::Unknown(_)) || matches!(y.status, Status::Unknown(_));
        if !unk && vx != vy {
            return Err(VerifyError::Disagreement {
                query: x.name.clone(),
                detail: format!("{:?} vs {:?}", kind(&x.status), kind(&y.status)),
            });
        }
    }
    Ok(())
}

/// Two backends' verdicts on the same propositions as one list: `a`'s, except where `a` left a
/// proposition undecided ([`Status::Unknown`]) and `b` decided it; with how many propositions
/// both decided. Call [`check_agreement`] first.
pub fn merge_verdicts(a: &[Verdict], b: &[Verdict]) -> (Vec<Verdict>, usize) {
    let undecided = |v: &Verdict| matches!(v.status, Status::Unknown(_));
    let both = a
        .iter()
        .zip(b)
        .filter(|(x, y)| !undecided(x) && !undecided(y))
        .count();
    let merged = a
        .iter()
        .zip(b)
        .map(|(x, y)| {
            if undecided(x) && !undecided(y) {
                y.clone()
            } else {
                x.clone()
            }
        })
        .collect();
    (merged, both)
}

/// How two agreeing backends' run is named in reports: `"agree"` when both decided all
/// `total` propositions, else `"agree on the N both decide"`.
pub fn agreement(both: usize, total: usize) -> String {
    if both == total {
        "agree".to_string()
    } else {
        format!("agree on the {both} both decide")
    }
}

/// The number of undecided verdicts ([`Status::Unknown`]) of `group`.
pub fn undecided(verdicts: &[Verdict], group: &str) -> usize {
    verdicts
        .iter()
        .filter(|v| v.group == group && matches!(v.status, Status::Unknown(_)))
        .count()
}

/// `", U undecided"` for a group with U > 0 undecided verdicts, else nothing.
pub fn undecided_note(verdicts: &[Verdict], group: &str) -> String {
    match undecided(verdicts, group) {
        0 => String::new(),
        u => format!(", {u} undecided"),
    }
}

fn kind(s: &Status) -> &'static str {
    match s {
        Status::Verified => "verified",
        Status::Violated(_) => "violated",
        Status::Unknown(_) => "unknown",
    }
}

/// Counts per group: (group, verified, total), groups in first-seen order.
pub fn counts(verdicts: &[Verdict]) -> Vec<(String, usize, usize)> {
    let mut order: Vec<String> = Vec::new();
    let mut m: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for v in verdicts {
        if !m.contains_key(&v.group) {
            order.push(v.group.clone());
        }
        let e = m.entry(v.group.clone()).or_default();
        e.1 += 1;
        if matches!(v.status, Status::Verified) {
            e.0 += 1;
        }
    }
    order.into_iter().map(|g| (g.clone(), m[&g].0, m[&g].1)).collect()
}

/// A Markdown report: counts ("verified for 43 of 47"), a verdict per proposition, and a
/// counterexample table per violation.
pub fn report(model: &GritModel, backend: &str, domain: Domain, verdicts: &[Verdict]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Verification of {} ({} trees), backend {backend}, domain {domain:?}\n",
        model.scenario,
        model.trees.len()
    );
    match domain {
        Domain::Reference => s.push_str(
            "Domain: as the reference implementation, every feature ranges over all reals \
             (`in_correct_lane` is a Boolean). A counterexample may therefore be physically \
             impossible (a negative path length or speed); `--domain physical` rules those out.\n\n",
        ),
        Domain::Physical => {
            s.push_str(
                "Domain: physically possible values, and in scenes with two or more goals the \
                 vehicle in the lane of at least one:\n\n| feature | range |\n|---|---|\n",
            );
            for (f, name) in FEATURE_NAMES.iter().enumerate() {
                if f == IN_CORRECT_LANE {
                    let _ = writeln!(s, "| {name} | true or false |");
                } else {
                    let (lo, hi) = query::physical_bounds(f);
                    let _ = writeln!(
                        s,
                        "| {name} | {}{}, {}{} |",
                        if lo.is_finite() { "[" } else { "(" },
                        exact::short(lo),
                        exact::short(hi),
                        if hi.is_finite() { "]" } else { ")" }
                    );
                }
            }
            s.push('\n');
        }
    }
    for (g, v, n) in counts(verdicts) {
        let _ = writeln!(
            s,
            "- {g}: verified for {v} of {n}{}",
            undecided_note(verdicts, &g)
        );
    }
    // The propositions not verified, by family, so a long report can be searched for them.
    let mut first = true;
    for (g, v, n) in counts(verdicts) {
        if v == n {
            continue;
        }
        if first {
            s.push_str(
                "\nNot verified (the sections below give each counterexample, or why it is \
                 undecided):\n\n",
            );
            first = false;
        }
        let names: Vec<&str> = verdicts
            .iter()
            .filter(|x| x.group == g && !matches!(x.status, Status::Verified))
            .map(|x| x.name.as_str())
            .collect();
        const SHOWN: usize = 6;
        let more = names.len().saturating_sub(SHOWN);
        let _ = writeln!(
            s,
            "- {g}: `{}`{}",
            names[..names.len().min(SHOWN)].join("`, `"),
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        );
    }
    s.push('\n');
    for v in verdicts {
        let st = match &v.status {
            Status::Verified => "verified".to_string(),
            Status::Violated(c) => format!("VIOLATED{}", if c.replay_ok { "" } else { " (replay FAILED)" }),
            Status::Unknown(w) => format!("unknown ({w})"),
        };
        let _ = writeln!(s, "## {}: {st}\n\n{}\n", v.name, v.description);
        if let Status::Violated(c) = &v.status {
            s.push_str(&c.table(v.multi_scene));
            s.push('\n');
        }
    }
    s
}

/// How every script [`write_smt_files`] writes begins (its first line), so that a later run
/// can tell its own files from others.
pub const SMT_HEADER_START: &str = "; grit verify: ";

/// Writes every query as a self-contained `.smt2` script `DIR/<name>.smt2` (atomically) and
/// returns the paths.
pub fn write_smt_files(
    model: &GritModel,
    props: &[Proposition],
    enc: Encoding,
    dir: &Path,
) -> Result<Vec<PathBuf>, VerifyError> {
    let mut out = Vec::new();
    for p in props {
        let e = smt::encode(model, &p.query, enc);
        let header = format!(
            "{}{} ({})\n{}\nunsat = verified, sat = violated (the model is a counterexample)",
            SMT_HEADER_START.trim_start_matches("; "),
            p.query.name,
            model.scenario,
            p.query.description
        );
        let path = smt_file_path(dir, p);
        crate::util::write_bytes_atomic(&path, e.script(&header).as_bytes())?;
        out.push(path);
    }
    Ok(out)
}

/// The file [`write_smt_files`] writes the query of `prop` to, in `dir`.
pub fn smt_file_path(dir: &Path, prop: &Proposition) -> PathBuf {
    dir.join(format!("{}.smt2", sanitize(&prop.query.name)))
}

fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}
