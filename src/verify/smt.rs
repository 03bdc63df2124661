//! SMT-LIB2 encoding of a [`Query`].
//!
//! Each tree is a function of the nine features, `(define-fun tree_<goal>_<type>_<hash> (...)
//! Real (ite (> x4 t) ... ...))`: nested `ite`s over its decisions `x > t` (`in_correct_lane`
//! is a Bool), the leaves' likelihoods at the bottom. This is the paper's node encoding
//! (`N_true child = N_n ∧ D_n`, `N_leaf ⇒ L = L_leaf`) with the node variables eliminated;
//! it is 3–4× faster in Z3 than one implication per leaf. Per instance (scene, goal) a Real
//! `L_t<s>_<goal>` equals the tree function applied to the instance's feature variables. A
//! long-lived solver defines the functions once at its base level. (Asserting tree copies
//! with their own variables at the base level instead makes a repeated query 4× faster, but
//! every later check-sat then searches all copies of all trees, and a sweep over a model's
//! trees became slower; measured and rejected.) Feature
//! variables are shared across goals or per goal as in [`Query::shared`]. Thresholds, leaf
//! values, priors and constants are written as exact rationals ([`smt_real`]).
//! `prob = L · π`, `S = Σ prob` per scene. The script asserts the domain constraints and
//! `(not Ψ)`: unsat means Ψ is verified.
//!
//! Two encodings of the posterior `P = prob / S`, both exact:
//! - [`Encoding::Linear`] (the default): every comparison of fractions `a/b ⋈ c/d` with
//!   positive denominators is cross-multiplied, `a·d ⋈ c·b`. Two posteriors of the same
//!   scene share their denominator, so `P_i ⋈ P_j` becomes `prob_i ⋈ prob_j`, and
//!   `P_i ⋈ c` becomes `prob_i ⋈ c·S`: linear (QF_LRA), which Z3 decides with its simplex
//!   core in well under a millisecond. Comparisons across scenes (`P_t1 ⋈ P_t0`) multiply two
//!   sums and stay polynomial (QF_NRA, degree 2). Correct because S > 0: leaf likelihoods and
//!   priors are validated positive whenever Ψ mentions a posterior.
//! - [`Encoding::Nonlinear`]: the reference encoding, `P = prob / S` as a division (QF_NRA).

use super::exact::smt_real;
use super::query::{Atom, Cmp, FVar, Formula, Inst, Query, Slot, Term};
use crate::features::{IN_CORRECT_LANE, NUM_FEATURES};
use crate::tree::GritModel;
use crate::tree::Tree;
use std::fmt::Write;

/// Solver options sent before any query, by the piped backend and in every written script.
///
/// - `smt.arith.solver 2`: Z3's older arithmetic solver instead of the default (`6`);
/// - `smt.arith.propagate_eqs false`: no propagation of equalities between arithmetic terms
///   (the tree `ite`s make many candidate equalities, none of which these queries need);
/// - `smt.arith.propagation_mode 0`: no bound propagation.
///
/// On the tree queries (nested `ite`s over threshold atoms, a few linear or degree-2
/// comparisons) this cuts the time per `check-sat` about 3×. Measured over the 512 queries of
/// `models/roundabout.json` in one push/pop session (wall time per query, two runs): default
/// 4.3/4.1 ms; `arith.solver 2` 2.3/2.1 ms; plus `propagate_eqs false` 1.6/1.5 ms; plus
/// `propagation_mode 0` 1.3/1.3 ms; the same sat/unsat answer on every query in each setting.
/// The options are Z3-specific; under the SMT-LIB standard a solver that does not know one
/// answers `unsupported` and carries on.
pub const SOLVER_OPTIONS: &str = "(set-option :smt.arith.solver 2)\n\
(set-option :smt.arith.propagate_eqs false)\n\
(set-option :smt.arith.propagation_mode 0)\n";

/// How posteriors are encoded (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Encoding {
    /// Denominators multiplied out (linear within a scene).
    #[default]
    Linear,
    /// `P = prob / S` with a real division (the reference's form).
    Nonlinear,
}

impl std::str::FromStr for Encoding {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "linear" => Ok(Encoding::Linear),
            "nonlinear" => Ok(Encoding::Nonlinear),
            _ => Err(format!("unknown encoding '{s}' (expected linear or nonlinear)")),
        }
    }
}

/// What a `get-value` entry refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueRef {
    /// A canonical feature variable.
    Feature(FVar),
    /// The likelihood of an instance.
    Likelihood(Inst),
}

/// An encoded query.
#[derive(Debug, Clone, PartialEq)]
pub struct SmtQuery {
    /// `QF_LRA` or `QF_NRA`.
    pub logic: &'static str,
    /// Tree functions `(name, define-fun text)` ([`tree_function`]): the same for every query on
    /// the same tree, so a long-lived solver defines each once at its base level.
    pub prelude: Vec<(String, String)>,
    /// Declarations and assertions (no `set-logic`, no `check-sat`): the part sent between
    /// `(push 1)` and `(pop 1)`.
    pub body: String,
    /// Names to ask for with `get-value` on sat, and what each is.
    pub values: Vec<(String, ValueRef)>,
}

impl SmtQuery {
    /// A self-contained script: `z3 file.smt2` (or any SMT-LIB2 solver) prints `unsat` when
    /// the proposition is verified and `sat` plus a model when it is violated.
    pub fn script(&self, header: &str) -> String {
        let mut s = String::new();
        for line in header.lines() {
            let _ = writeln!(s, "; {line}");
        }
        let _ = writeln!(s, "(set-option :produce-models true)");
        s.push_str(SOLVER_OPTIONS);
        let _ = writeln!(s, "(set-logic {})", self.logic);
        for (_, d) in &self.prelude {
            s.push_str(d);
        }
        s.push_str(&self.body);
        s.push_str("(check-sat)\n");
        s
    }

    /// The `(get-value (...))` command for the counterexample variables.
    pub fn get_value_command(&self) -> String {
        let names: Vec<&str> = self.values.iter().map(|(n, _)| n.as_str()).collect();
        format!("(get-value ({}))\n", names.join(" "))
    }
}

fn l_name(q: &Query, i: Inst) -> String {
    format!("L_t{}_{}", i.scene, q.slots[i.slot].ident())
}
fn prob_name(q: &Query, i: Inst) -> String {
    format!("prob_t{}_{}", i.scene, q.slots[i.slot].ident())
}
fn p_name(q: &Query, i: Inst) -> String {
    format!("P_t{}_{}", i.scene, q.slots[i.slot].ident())
}
fn sum_name(scene: usize) -> String {
    format!("S_t{scene}")
}

/// The condition `x_f > t` of a split inside a tree function (parameters `x0` … `x8`,
/// `x1` = `in_correct_lane` Boolean).
fn param_decision(feature: usize, threshold: f64) -> String {
    if feature == IN_CORRECT_LANE {
        if threshold < 0.0 {
            "true".into()
        } else if threshold >= 1.0 {
            "false".into()
        } else {
            format!("x{feature}")
        }
    } else {
        format!("(> x{feature} {})", smt_real(threshold))
    }
}

fn ite_text(tree: &Tree, ni: usize, out: &mut String) {
    match tree.nodes[ni].split {
        None => out.push_str(&smt_real(tree.nodes[ni].likelihood)),
        Some(sp) => {
            let _ = write!(out, "(ite {} ", param_decision(sp.feature, sp.threshold));
            ite_text(tree, sp.true_child as usize, out);
            out.push(' ');
            ite_text(tree, sp.false_child as usize, out);
            out.push(')');
        }
    }
}

/// A tree as an SMT-LIB2 function of the nine features (`define-fun`), named after its goal,
/// type and a hash of its text so that different trees never share a name. Returns (name,
/// definition).
pub fn tree_function(slot: &Slot, tree: &Tree) -> (String, String) {
    let mut body = String::new();
    ite_text(tree, 0, &mut body);
    let hash = &crate::util::sha256_hex(body.as_bytes())[..12];
    let name = format!("tree_{}_{hash}", slot.ident());
    let params: Vec<String> = (0..NUM_FEATURES)
        .map(|f| format!("(x{f} {})", if f == IN_CORRECT_LANE { "Bool" } else { "Real" }))
        .collect();
    let def = format!("(define-fun {name} ({}) Real\n  {body})\n", params.join(" "));
    (name, def)
}

/// Encodes a query. The model must be the one the query was built from.
pub fn encode(model: &GritModel, q: &Query, enc: Encoding) -> SmtQuery {
    let mut body = String::new();
    let mut nonlinear = enc == Encoding::Nonlinear;
    let mut values = Vec::new();
    let mut prelude: Vec<(String, String)> = Vec::new();
    // Features.
    for v in q.variables() {
        let name = q.var_name(v);
        let sort = if v.feature == IN_CORRECT_LANE {
            "Bool"
        } else {
            "Real"
        };
        let _ = writeln!(body, "(declare-fun {name} () {sort})");
        values.push((name, ValueRef::Feature(v)));
    }
    // Trees.
    for inst in q.instances() {
        let slot = &q.slots[inst.slot];
        let tree = &model.trees[slot.tree].tree;
        let l = l_name(q, inst);
        let _ = writeln!(body, "; tree of {} at t{}", slot.label(), inst.scene);
        let _ = writeln!(body, "(declare-fun {l} () Real)");
        values.push((l.clone(), ValueRef::Likelihood(inst)));
        let (fname, def) = tree_function(slot, tree);
        if !prelude.iter().any(|(n, _)| *n == fname) {
            prelude.push((fname.clone(), def));
        }
        let args: Vec<String> = (0..NUM_FEATURES)
            .map(|f| q.var_name(q.var(inst.scene, inst.slot, f)))
            .collect();
        let _ = writeln!(body, "(assert (= {l} ({fname} {})))", args.join(" "));
    }
    // Posterior terms.
    let uses_prob = {
        let mut u = false;
        super::query::visit_atoms(&q.psi, &mut |a| {
            if let Atom::Prob(x, _, y) = a {
                if matches!(x, Term::P(_)) || matches!(y, Term::P(_)) {
                    u = true;
                }
            }
        });
        u
    };
    if uses_prob {
        for scene in 0..q.scenes {
            let mut probs = Vec::new();
            for slot in 0..q.slots.len() {
                let i = Inst { scene, slot };
                let pn = prob_name(q, i);
                let _ = writeln!(body, "(declare-fun {pn} () Real)");
                let _ = writeln!(
                    body,
                    "(assert (= {pn} (* {} {})))",
                    l_name(q, i),
                    smt_real(q.slots[slot].prior)
                );
                probs.push(pn);
            }
            let sn = sum_name(scene);
            let _ = writeln!(body, "(declare-fun {sn} () Real)");
            let sum = if probs.len() == 1 {
                probs[0].clone()
            } else {
                format!("(+ {})", probs.join(" "))
            };
            let _ = writeln!(body, "(assert (= {sn} {sum}))");
            if enc == Encoding::Nonlinear {
                for slot in 0..q.slots.len() {
                    let i = Inst { scene, slot };
                    let p = p_name(q, i);
                    let _ = writeln!(body, "(declare-fun {p} () Real)");
                    let _ = writeln!(body, "(assert (= {p} (/ {} {sn})))", prob_name(q, i));
                }
            }
        }
    }
    // Domain.
    if q.domain == super::query::Domain::Physical {
        let _ = writeln!(body, "; physical domain");
        for v in q.variables() {
            if v.feature == IN_CORRECT_LANE {
                continue;
            }
            let (lo, hi) = super::query::physical_bounds(v.feature);
            let name = q.var_name(v);
            if lo.is_finite() {
                let _ = writeln!(body, "(assert (>= {name} {}))", smt_real(lo));
            }
            if hi.is_finite() {
                let _ = writeln!(body, "(assert (<= {name} {}))", smt_real(hi));
            }
        }
        if q.slots.len() >= 2 && !q.shared[IN_CORRECT_LANE] {
            for scene in 0..q.scenes {
                let any: Vec<String> = (0..q.slots.len())
                    .map(|s| q.var_name(q.var(scene, s, IN_CORRECT_LANE)))
                    .collect();
                let _ = writeln!(body, "(assert (or {}))", any.join(" "));
            }
        }
    }
    let psi = formula_text(q, &q.psi, enc, &mut nonlinear);
    let _ = writeln!(
        body,
        "; negated proposition: {}",
        q.description.replace('\n', " ")
    );
    let _ = writeln!(body, "(assert (not {psi}))");
    let logic = if nonlinear { "QF_NRA" } else { "QF_LRA" };
    SmtQuery {
        logic,
        prelude,
        body,
        values,
    }
}

fn formula_text(q: &Query, f: &Formula, enc: Encoding, nl: &mut bool) -> String {
    match f {
        Formula::True => "true".into(),
        Formula::False => "false".into(),
        Formula::Atom(a) => atom_text(q, a, enc, nl),
        Formula::Not(x) => format!("(not {})", formula_text(q, x, enc, nl)),
        Formula::And(v) if v.is_empty() => "true".into(),
        Formula::Or(v) if v.is_empty() => "false".into(),
        Formula::And(v) => format!(
            "(and {})",
            v.iter()
                .map(|x| formula_text(q, x, enc, nl))
                .collect::<Vec<_>>()
                .join(" ")
        ),
        Formula::Or(v) => format!(
            "(or {})",
            v.iter()
                .map(|x| formula_text(q, x, enc, nl))
                .collect::<Vec<_>>()
                .join(" ")
        ),
        Formula::Implies(a, b) => format!(
            "(=> {} {})",
            formula_text(q, a, enc, nl),
            formula_text(q, b, enc, nl)
        ),
    }
}

fn cmp_text(op: Cmp, a: &str, b: &str) -> String {
    match op {
        Cmp::Ne => format!("(not (= {a} {b}))"),
        _ => format!("({} {a} {b})", op.symbol()),
    }
}

fn atom_text(q: &Query, a: &Atom, enc: Encoding, nl: &mut bool) -> String {
    match a {
        Atom::Icl(v) => q.var_name(*v),
        Atom::FeatConst(v, op, c) => cmp_text(*op, &q.var_name(*v), &smt_real(*c)),
        Atom::FeatFeat(x, op, y) => cmp_text(*op, &q.var_name(*x), &q.var_name(*y)),
        Atom::Prob(x, op, y) => match enc {
            Encoding::Nonlinear => {
                let t = |t: &Term| match *t {
                    Term::L(i) => l_name(q, i),
                    Term::P(i) => p_name(q, i),
                    Term::Const(c) => smt_real(c),
                };
                cmp_text(*op, &t(x), &t(y))
            }
            Encoding::Linear => {
                // Same-scene posteriors: the common denominator cancels.
                if let (Term::P(i), Term::P(j)) = (x, y) {
                    if i.scene == j.scene {
                        return cmp_text(*op, &prob_name(q, *i), &prob_name(q, *j));
                    }
                }
                // (num, Some(den)) with den > 0.
                let frac = |t: &Term| -> (String, Option<String>, bool) {
                    match *t {
                        Term::L(i) => (l_name(q, i), None, true),
                        Term::P(i) => (prob_name(q, i), Some(sum_name(i.scene)), true),
                        Term::Const(c) => (smt_real(c), None, false),
                    }
                };
                let (an, ad, av) = frac(x);
                let (bn, bd, bv) = frac(y);
                let mul = |n: &str, d: &Option<String>, nvar: bool, nl: &mut bool| match d {
                    None => n.to_string(),
                    Some(d) => {
                        if nvar {
                            *nl = true;
                        }
                        format!("(* {n} {d})")
                    }
                };
                let lhs = mul(&an, &bd, av, nl);
                let rhs = mul(&bn, &ad, bv, nl);
                cmp_text(*op, &lhs, &rhs)
            }
        },
    }
}
