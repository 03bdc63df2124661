//! SMT-LIB2 encoding of a [`Query`].
//!
//! Each tree applied to an instance's variables (scene, goal) is a term of nested `ite`s over
//! its decisions `x > t` (`in_correct_lane` is a Bool), the leaves' likelihoods at the bottom.
//! This is the paper's node encoding (`N_true child = N_n ∧ D_n`, `N_leaf ⇒ L = L_leaf`) with
//! the node variables eliminated; it is 3–4× faster in Z3 than one implication per leaf. The
//! [`SmtQuery::prelude`] holds what does not depend on the proposition: the feature variables
//! (`declare-fun`, free constants) and, per instance, that term as a constant
//! (`(define-fun Lterm_<hash> () Real (ite …))`, named after its text). A long-lived solver
//! sends each of these once, at its base level, so they are parsed and built once per
//! process, not once per query; nothing is *asserted* there. (Asserting tree copies at the
//! base level instead, even behind activation literals, makes a repeated query up to 4×
//! faster, but every later check-sat then searches all copies of all trees, and a sweep over a
//! model's trees became slower; measured and rejected.) The terms are 0-ary definitions, not
//! functions of nine parameters applied per instance: z3 5.4 completes every model it is asked
//! for (`get-value` on sat) with an interpretation of every defined *function* of the session,
//! so each base-level function definition added about 6 µs to every later counterexample (500
//! of them: +3 ms per `get-value`), while 0-ary definitions cost nothing there. Measured with
//! `cargo bench --bench verify` (one z3 process over the four committed models, median of the
//! 40 family/domain rows): 2175 µs with tree functions, 1404 µs with 0-ary terms; the
//! t_junction `lane_highest` row, last in the run, 2792 → 1404 µs.
//!
//! The [`SmtQuery::body`], sent between `(push 1)` and `(pop 1)`, names the instance terms
//! `L_t<s>_<goal>`, defines `prob = L · π` and `S = Σ prob` per scene (`define-fun`), asserts
//! the domain constraints and `(not Ψ)`: unsat means Ψ is verified. When ¬Ψ compares
//! posteriors and stays linear (the pair families `lane_highest` and `lane_bound`), each
//! `L_t<s>_<goal>` is a variable declared in the query's scope with `(assert (= L Lterm_…))`;
//! otherwise it is a `define-fun` for the term. The two are equisatisfiable with the same
//! feature values in every model, but z3 spends less on the variable form when two trees meet
//! in one comparison (it no longer rewrites the comparison over the expanded `ite` trees):
//! the 192 roundabout `lane_highest` scripts take 0.190 s of z3 CPU instead of 0.238 s, and
//! the 192 `lane_bound` ones 0.228 s instead of 0.324 s (means of five alternating runs;
//! callgrind: 7.47 → 5.46 and 9.50 → 6.35 million instructions per query). On the
//! single-tree families (likelihoods compared directly) the variable form is slower (0.90 →
//! 1.32 million per `lane_likelihood` query); the entropy family's cross-scene comparisons
//! multiply two tree values (QF_NRA) and keep the substituted terms (not measured in the
//! variable form).
//! On sat, [`SmtQuery::values`] lists what the counterexample asks z3 for: one variable per
//! class of top-level equalities (its members take its value) and only the classes ¬Ψ
//! constrains (a tree term splits on one, another atom or a domain bound mentions one); the
//! rest are free and 0, as z3's model completion has them. Each `get-value` term costs z3
//! work (callgrind on dumped roundabout `lane_highest` queries: about 65 thousand
//! instructions per term, against about 1 million for building the model and 4 million for
//! the check-sat), so asking for the 13 features and 2 likelihoods of a pair query took 6.08
//! million instructions per query and asking for the needed ones 5.46 million (−10 %); on
//! the entropy family the "all else equal" classes cut the list from 26 names (and 4
//! likelihoods) to at most 15.
//! Feature variables are shared across goals or per goal as in [`Query::shared`]. Thresholds,
//! leaf values, priors and constants are written as exact rationals ([`smt_real`]).
//!
//! **Trees are simplified exactly before they are written.** Every split is checked
//! against the interval its feature is known to lie in at that node, and a split decided by
//! it is replaced by the branch taken; a split whose two branches come out as the same text
//! is replaced by that text. The interval comes from the ancestors' splits (a split implied by
//! an ancestor, `x > 3` under `x > 5`, has an unsatisfiable side) and from the facts of the
//! query's top level (`Facts`): the top-level conjuncts of ¬Ψ in negation normal form fix
//! `in_correct_lane` literals and bounds (`speed < 1`, `oncoming_vehicle_dist = 20`), the
//! [`Domain::Physical`] bounds, and the top-level equalities ("all else equal") merge
//! variables, whose class gets the intersection of its members' facts; each tree term is then
//! written over the class representatives. Since the script asserts ¬Ψ (hence these
//! facts), the simplified term equals the tree wherever the assertions hold: the script is
//! equisatisfiable, and its models are models of the unsimplified encoding. A term
//! specialised to a context has its own text, hence its own hashed name, so a long-lived
//! solver still defines each variant once. Measured with `cargo bench --bench verify`
//! (median µs per query, reference domain; before → after, two runs on a shared 2-core
//! machine): lane_highest 4225 → 2399/3005, lane_bound 5645 → 4548/4369, entropy 7067 →
//! 7845/6595, lane_likelihood 4268 → 2862/3332, oncoming 2165 → 375/426; the median over
//! the ten family/domain rows 4268 → 3895/3823. On that benchmark's random trees much of the
//! gain is from splits implied by their ancestors, which trees grown by CART from data
//! (non-empty children) do not have; the context facts help on any model (`in_correct_lane`
//! fixed per instance; the oncoming family fixes four features).
//!
//! Prototyped on dumped scripts and rejected (z3 5.4, push/pop, steady state per
//! lane_highest query, 1.9 ms check-sat + 1.1 ms get-value for this encoding unsimplified):
//! fully propositional (threshold Booleans, node Booleans, order-encoded likelihoods) 5.5 ms
//! (≈70 KB of text per query; also under `QF_FD`); order-encoded likelihoods over `Bool`
//! tree functions with real features 4.0 ms; those tree functions asserted once at the base
//! level behind activation literals 5.5 ms; `check-sat-using` tactic pipelines ≈9 ms;
//! `(reset)` with the trees resent per query slower still; `prob`/`S` inlined into ¬Ψ −5%.
//! Z3's cost grows with the size of the internalised problem (about a microsecond per term,
//! also in model construction for `get-value`), so shrinking the trees is what pays.
//!
//! Three encodings of the posterior `P = prob / S`, all exact:
//! - [`Encoding::Linear`]: every comparison of fractions `a/b ⋈ c/d` with
//!   positive denominators is cross-multiplied, `a·d ⋈ c·b`. Two posteriors of the same
//!   scene share their denominator, so `P_i ⋈ P_j` becomes `prob_i ⋈ prob_j`, and
//!   `P_i ⋈ c` becomes `prob_i ⋈ c·S`: linear (QF_LRA), which Z3 decides with its simplex
//!   core. Comparisons across scenes (`P_t1 ⋈ P_t0`) multiply two
//!   sums and stay polynomial (QF_NRA, degree 2). Correct because S > 0: leaf likelihoods and
//!   priors are validated positive whenever Ψ mentions a posterior.
//! - [`Encoding::Ranked`] (the default): `Linear`, except that when every comparison of
//!   posteriors in Ψ has two terms — `P_i ⋈ P_j` in one scene (`π_i L_i ⋈ π_j L_j`), or
//!   `P_i ⋈ c` in a two-goal scene (`(1 − c) π_i L_i ⋈ c π_j L_j`) — each comparison is
//!   decided on ranks. A tree value takes one of finitely many values (its leaves times the
//!   coefficient), so the two sides' values are sorted together, exactly, and numbered:
//!   consecutive values of one side with no value of the other between them compare alike
//!   with every value of the other side and share a number, and a value both sides take
//!   has its own. The comparison then holds exactly when the numbers compare the same way,
//!   for every pair of leaves, so replacing each leaf by its number (an integer) changes
//!   neither the truth of ¬Ψ at any feature values nor its models' features. Z3 no longer
//!   does arithmetic on 53-bit mantissas times priors (its rational arithmetic was about a
//!   third of its time on the pair queries), and leaves of a subtree that share a number
//!   merge, so the trees it reads are smaller. The terms are specific to the comparison and
//!   go in the query's scope (sent as base-level definitions, the 600-odd terms of the
//!   roundabout model's queries made every later check-sat of the session slower: +17 % on
//!   the pair families). A written script says in comments what each number stands for
//!   (the exact values, [`RankTable::describe`]). Other queries (likelihoods compared
//!   directly, cross-scene posteriors) are encoded as `Linear`. Measured with callgrind on
//!   the roundabout model's 512 queries in one session (z3 instructions per query): 5.61 →
//!   4.03 million on `lane_highest`, 6.77 → 3.90 million on `lane_bound`; with `cargo bench
//!   --bench verify` (same run, the two encodings alternating per query), the median per
//!   proposition over the committed models' 40 (model, family, domain) rows 1102 → 880 µs.
//!   Rejected on the way: numbering every distinct value (no merging): 4.66/4.87 million;
//!   the numbered terms as base-level definitions; as macros (`define-fun`) instead of
//!   variables in the scope (+8 %); integer-sorted numbers (−0.6 %, not worth a second
//!   sort); the comparison expanded into Boolean trees (one per number of one side: +15 %);
//!   difference-logic solvers (`smt.arith.solver 1`/`3` over prior-scaled terms: 4× and 50×
//!   slower).
//!
//!   The real features of a ranked query are numbered too (`Points`): each feature class
//!   is written as the rank of its value among the points it is compared with (the
//!   thresholds of the splits written on it, the constants of ¬Ψ, its physical bounds).
//!   `t_k ↦ k` extends to a strictly increasing map of the reals, so every atom keeps its
//!   truth and the query its satisfiability; a model's value maps back to a feature value
//!   on the same side of every point (`unrank`), and the counterexample replays through
//!   inference as before. z3 then parses, simplifies and internalises small integers instead
//!   of `(/ m 2^k)` rationals: 1392 → 1130 million z3 instructions (−19 %) over the
//!   roundabout model's 384 pair queries. Leaving out the leaves the facts make unreachable
//!   when ranking the sides changed the text of 0.5 % of them. A query that compares two
//!   features of different classes (a user proposition such as `speed > vehicle_in_front_speed`)
//!   keeps its exact thresholds: one map would have to serve both.
//!
//!   The written script lists, per feature, the exact point each rank stands for.
//! - [`Encoding::Nonlinear`]: the reference encoding, `P = prob / S` as a division (QF_NRA).

use super::exact::{ratio_of, smt_ratio, smt_real, write_smt_real};
use super::native::Iv;
use super::query::{nnf, physical_bounds, Atom, Cmp, Domain, FVar, Formula, Inst, Query, Term};
use crate::features::{IN_CORRECT_LANE, NUM_FEATURES};
use crate::tree::GritModel;
use crate::tree::Tree;
use num_rational::BigRational;
use std::fmt::Write;

/// Solver options sent before any query, by the piped backend and in every written script.
///
/// - `auto_config false`: no per-`check-sat` configuration from the declared logic (with
///   `(set-logic QF_LRA)` in a script, z3 5.4 otherwise spends about 1 ms per check-sat in
///   push/pop mode choosing and setting up a logic-specific solver: 200 repeats of one
///   t_junction query took 0.31 s with it, 0.07 s without);
/// - `smt.arith.solver 2`: Z3's older arithmetic solver instead of the default (`6`);
/// - `smt.arith.propagate_eqs false`: no propagation of equalities between arithmetic terms
///   (the tree `ite`s make many candidate equalities, none of which these queries need);
/// - `smt.arith.propagation_mode 0`: no bound propagation;
/// - `smt.propagate_values false`: no propagation of values in the assertions before each
///   check-sat (a fact it could propagate, such as a fixed `in_correct_lane`, has already
///   specialised the trees; see the module docs). Measured with callgrind on the 512 queries
///   of `models/roundabout.json` in one session (ranked encoding): −7.8 % on the pair
///   families, −5 % on `entropy` and `oncoming`, unchanged on `lane_likelihood`.
///
/// On the tree queries (nested `ite`s over threshold atoms, a few linear or degree-2
/// comparisons) this cuts the time per `check-sat` about 3×. Measured over the 512 queries of
/// `models/roundabout.json` in one push/pop session (wall time per query, two runs): default
/// 4.3/4.1 ms; `arith.solver 2` 2.3/2.1 ms; plus `propagate_eqs false` 1.6/1.5 ms; plus
/// `propagation_mode 0` 1.3/1.3 ms; the same sat/unsat answer on every query in each setting.
/// The options are Z3-specific; under the SMT-LIB standard a solver that does not know one
/// answers `unsupported` and carries on.
pub const SOLVER_OPTIONS: &str = "(set-option :auto_config false)\n\
(set-option :smt.arith.solver 2)\n\
(set-option :smt.arith.propagate_eqs false)\n\
(set-option :smt.arith.propagation_mode 0)\n\
(set-option :smt.propagate_values false)\n";

/// How posteriors are encoded (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Encoding {
    /// [`Encoding::Linear`], and each two-term comparison of posteriors (two goals of one
    /// scene, or a goal against a constant in a two-goal scene) decided on the ranks of the
    /// scaled leaf values (see the module docs); queries with any other comparison of tree
    /// values are encoded as `Linear`.
    #[default]
    Ranked,
    /// Denominators multiplied out (linear within a scene).
    Linear,
    /// `P = prob / S` with a real division (the reference's form).
    Nonlinear,
}

impl std::str::FromStr for Encoding {
    // `Err = String`: a parse message that clap shows as-is and library callers wrap.
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "ranked" => Ok(Encoding::Ranked),
            "linear" => Ok(Encoding::Linear),
            "nonlinear" => Ok(Encoding::Nonlinear),
            _ => Err(format!(
                "unknown encoding '{s}' (expected ranked, linear or nonlinear)"
            )),
        }
    }
}

/// An encoded query.
#[derive(Debug, Clone, PartialEq)]
pub struct SmtQuery {
    /// `QF_LRA` or `QF_NRA`.
    pub logic: &'static str,
    /// Base-level commands `(key, text)`, in order: feature declarations and instance terms
    /// (`Lterm_<hash>`, 0-ary). The same for every query on the same trees and facts, so a
    /// long-lived solver sends each key once.
    pub prelude: Vec<(String, String)>,
    /// Declarations and assertions (no `set-logic`, no `check-sat`): the part sent between
    /// `(push 1)` and `(pop 1)`.
    pub body: String,
    /// What to ask for with `get-value` on sat: a variable's name and the variables that take
    /// its value (its class of top-level equalities). Variables in no entry (nor in
    /// [`SmtQuery::fixed`]) are free (0).
    pub values: Vec<(String, Vec<FVar>)>,
    /// Per entry of [`SmtQuery::values`], for a feature written by rank (the ranked
    /// encoding's `Points`): its points, which its model value maps back through.
    pub value_points: Vec<Option<Vec<f64>>>,
    /// Per real feature (by index), every constant a value of that feature is compared with
    /// in the query or its trees (thresholds, the atoms' constants, physical bounds), sorted
    /// and distinct: z3's exact values of an unranked query map to floats on the same side of
    /// each and in the same order as one another (`embed_exact`).
    pub feature_constants: Vec<Vec<f64>>,
    /// Classes whose value the top level of ¬Ψ fixes (so every model has it), with that
    /// value (`in_correct_lane` as 1.0/0.0): not asked for.
    pub fixed: Vec<(Vec<FVar>, f64)>,
    /// Under [`Encoding::Ranked`], what each rank stands for (written as comments into
    /// [`SmtQuery::script`], not sent to a piped solver).
    pub ranks: Vec<RankTable>,
    /// Under [`Encoding::Ranked`], the features written by the rank of their value among
    /// their points (the name of the class's representative, the points): written as
    /// comments into [`SmtQuery::script`].
    pub feature_ranks: Vec<(String, Vec<f64>)>,
}

/// The values behind the ranks of one comparison of tree values ([`Encoding::Ranked`]),
/// written out (exactly) by [`RankTable::describe`].
#[derive(Debug, Clone, PartialEq)]
pub struct RankTable {
    /// Per side: its variable and what it stands for.
    sides: [(String, String); 2],
    /// The coefficients of the two sides.
    coefs: [Coef; 2],
    /// Per rank, increasing, the least and the greatest `(side, leaf likelihood)` it stands
    /// for (the value is `coefs[side] · leaf`).
    classes: Vec<((usize, f64), (usize, f64))>,
}

impl RankTable {
    /// The least and the greatest exact value rank `r` stands for, given the exact
    /// coefficients.
    fn values(&self, r: usize, coefs: &[BigRational; 2]) -> (BigRational, BigRational) {
        let v = |(side, leaf): (usize, f64)| dyadic_mul(&coefs[side], &ratio_of(leaf).unwrap_or_default());
        (v(self.classes[r].0), v(self.classes[r].1))
    }

    /// Comment lines (`; …`) saying what the comparison's variables and ranks stand for.
    pub fn describe(&self) -> String {
        let mut s =
            String::from("; a comparison of tree values decided on ranks (order-preserving, exact):\n");
        let coefs = [self.coefs[0].exact(), self.coefs[1].exact()];
        for (k, (var, what)) in self.sides.iter().enumerate() {
            let c = smt_ratio(&coefs[k]);
            let _ = writeln!(s, ";   {var} = the rank of {c} · {what}");
        }
        for r in 0..self.classes.len() {
            let side = |k: usize| ["a", "b"][k];
            let (lo, hi) = self.values(r, &coefs);
            let (sl, sh) = (self.classes[r].0 .0, self.classes[r].1 .0);
            if lo == hi {
                let both = if sl == sh {
                    side(sl).to_string()
                } else {
                    "a, b".into()
                };
                let _ = writeln!(s, ";   rank {r} ({both}): {}", smt_ratio(&lo));
            } else {
                let _ = writeln!(
                    s,
                    ";   rank {r} ({}): from {} to {}",
                    side(sl),
                    smt_ratio(&lo),
                    smt_ratio(&hi)
                );
            }
        }
        s
    }
}

impl SmtQuery {
    /// A self-contained script: `z3 file.smt2` (or any SMT-LIB2 solver) prints `unsat` when
    /// the proposition is verified and `sat` plus a model when it is violated.
    pub fn script(&self, header: &str) -> String {
        let mut s = String::new();
        for line in header.lines() {
            let _ = writeln!(s, "; {line}");
        }
        for t in &self.ranks {
            s.push_str(&t.describe());
        }
        if !self.feature_ranks.is_empty() {
            s.push_str(
                "; real features written as the rank of their value among the points below \
                 (order-preserving, exact): k stands for the k-th point, a value strictly between \
                 two ranks (or beyond the ends) for one strictly between the points (or beyond)\n",
            );
            for (name, pts) in &self.feature_ranks {
                let _ = write!(s, ";   {name}:");
                for (k, p) in pts.iter().enumerate() {
                    let _ = write!(s, " {} = {}", k + 1, smt_real(*p));
                }
                s.push('\n');
            }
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
    /// With no variable to ask for (every one is free), it asks for `true`, so that a sat
    /// answer is still followed by a value list (`get-value` refuses an empty one).
    pub fn get_value_command(&self) -> String {
        if self.values.is_empty() {
            return "(get-value (true))\n".to_string();
        }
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

/// What the top level of ¬Ψ (and the domain) fixes about a feature variable: an interval for
/// a real feature (the native verifier's [`Iv`]), a truth value for `in_correct_lane`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Known {
    iv: Iv,
    icl: Option<bool>,
}

impl Known {
    const ANY: Known = Known {
        iv: Iv::ALL,
        icl: None,
    };
    /// Applies `x op c`; `Ne` fixes no interval and is ignored.
    fn apply(&mut self, op: Cmp, c: f64) {
        if op != Cmp::Ne {
            self.iv.apply(op, c);
        }
    }
    fn intersect(&mut self, o: &Known) {
        self.iv.intersect(&o.iv);
        if self.icl.is_none() {
            self.icl = o.icl;
        }
    }
    /// `Some(b)` when every value in the interval decides `x > t` as `b`.
    fn decides_gt(&self, t: f64) -> Option<bool> {
        let iv = &self.iv;
        if iv.lo > t || (iv.lo == t && iv.lo_strict) {
            Some(true)
        } else if iv.hi <= t {
            Some(false)
        } else {
            None
        }
    }
}

/// Facts of the top level of ¬Ψ: variables made equal by its top-level equalities (merged to
/// a representative, the smallest member) and the bounds and `in_correct_lane` values its
/// top-level atoms and the domain impose on each class.
struct Facts {
    rep: std::collections::BTreeMap<FVar, FVar>,
    known: std::collections::BTreeMap<FVar, Known>,
    /// Canonical variables that ¬Ψ mentions other than in its top-level equalities between
    /// variables (which the classes of `rep` stand for).
    mentioned: std::collections::BTreeSet<FVar>,
}

impl Facts {
    fn of(q: &Query) -> Facts {
        fn conjuncts<'a>(f: &'a Formula, out: &mut Vec<&'a Formula>) {
            match f {
                Formula::And(v) => v.iter().for_each(|x| conjuncts(x, out)),
                _ => out.push(f),
            }
        }
        let neg = nnf(&q.psi, true);
        let mut top = Vec::new();
        conjuncts(&neg, &mut top);
        let mut parent: std::collections::BTreeMap<FVar, FVar> = Default::default();
        fn find(p: &std::collections::BTreeMap<FVar, FVar>, mut v: FVar) -> FVar {
            while let Some(&u) = p.get(&v) {
                if u == v {
                    break;
                }
                v = u;
            }
            v
        }
        for f in &top {
            if let Formula::Atom(Atom::FeatFeat(x, Cmp::Eq, y)) = f {
                let (a, b) = (find(&parent, q.canon(*x)), find(&parent, q.canon(*y)));
                if a != b {
                    let (root, child) = if a < b { (a, b) } else { (b, a) };
                    parent.insert(child, root);
                }
            }
        }
        let mut rep = std::collections::BTreeMap::new();
        for v in q.variables() {
            rep.insert(v, find(&parent, v));
        }
        let mut mentioned = std::collections::BTreeSet::new();
        for f in &top {
            if matches!(f, Formula::Atom(Atom::FeatFeat(_, Cmp::Eq, _))) {
                continue;
            }
            super::query::visit_atoms(f, &mut |a| match a {
                Atom::Icl(v) | Atom::FeatConst(v, _, _) => {
                    mentioned.insert(q.canon(*v));
                }
                Atom::FeatFeat(x, _, y) => {
                    mentioned.insert(q.canon(*x));
                    mentioned.insert(q.canon(*y));
                }
                Atom::Prob(..) => {}
            });
        }
        let mut per_var: std::collections::BTreeMap<FVar, Known> = Default::default();
        for f in &top {
            let (v, k) = match f {
                Formula::Atom(Atom::Icl(v)) => (
                    *v,
                    Known {
                        icl: Some(true),
                        ..Known::ANY
                    },
                ),
                Formula::Not(x) => match x.as_ref() {
                    Formula::Atom(Atom::Icl(v)) => (
                        *v,
                        Known {
                            icl: Some(false),
                            ..Known::ANY
                        },
                    ),
                    _ => continue,
                },
                Formula::Atom(Atom::FeatConst(v, op, c)) => {
                    let mut k = Known::ANY;
                    k.apply(*op, *c);
                    (*v, k)
                }
                _ => continue,
            };
            per_var.entry(q.canon(v)).or_insert(Known::ANY).intersect(&k);
        }
        if q.domain == Domain::Physical {
            for v in q.variables() {
                if v.feature != IN_CORRECT_LANE {
                    let (lo, hi) = physical_bounds(v.feature);
                    let k = per_var.entry(v).or_insert(Known::ANY);
                    k.iv.raise(lo, false);
                    k.iv.lower(hi, false);
                }
            }
        }
        let mut known: std::collections::BTreeMap<FVar, Known> = Default::default();
        for (v, k) in per_var {
            known.entry(rep[&v]).or_insert(Known::ANY).intersect(&k);
        }
        Facts {
            rep,
            known,
            mentioned,
        }
    }
    fn rep(&self, v: FVar) -> FVar {
        self.rep.get(&v).copied().unwrap_or(v)
    }
    fn known(&self, v: FVar) -> Known {
        self.known.get(&self.rep(v)).copied().unwrap_or(Known::ANY)
    }
}

/// The tree's `ite` text below node `ni`, feature `f` written as `names[f]`, given what is
/// known about each feature: a split decided by the interval of its feature (by the facts or by
/// the ancestors' splits: its path condition is then unsatisfiable on one side) is replaced by
/// the branch taken, and a split whose two branches come out as the same text by that text.
/// Also returns, per feature, whether the text splits on it.
fn ite_text(
    tree: &Tree,
    ni: usize,
    ctx: &mut [Known; NUM_FEATURES],
    names: &[String],
) -> (String, [bool; NUM_FEATURES]) {
    ite_text_with(
        tree,
        ni,
        ctx,
        names,
        &|out, v| write_smt_real(out, v),
        &|out, _, t| write_smt_real(out, t),
    )
}

/// [`ite_text`] with each leaf's likelihood written by `leaf` (its exact value, or its rank)
/// and each split's threshold `t` on feature `f` by `thr(out, f, t)` (its exact value, or its
/// rank among the feature's thresholds).
fn ite_text_with(
    tree: &Tree,
    ni: usize,
    ctx: &mut [Known; NUM_FEATURES],
    names: &[String],
    leaf: &dyn Fn(&mut String, f64),
    thr: &dyn Fn(&mut String, usize, f64),
) -> (String, [bool; NUM_FEATURES]) {
    let mut out = String::new();
    let mut splits = [0u32; NUM_FEATURES];
    write_ite(
        &mut out,
        tree,
        ni,
        ctx,
        names,
        &mut splits,
        &Writers { leaf, thr },
    );
    (out, splits.map(|n| n > 0))
}

/// How [`write_ite`] writes a leaf's likelihood and a split's threshold (on a feature).
struct Writers<'a> {
    leaf: &'a dyn Fn(&mut String, f64),
    thr: &'a dyn Fn(&mut String, usize, f64),
}

/// Appends [`ite_text`]'s text to `out` (one buffer for the whole tree, no copies of the
/// subtrees); `splits[f]` counts the splits on feature `f` in the text written.
fn write_ite(
    out: &mut String,
    tree: &Tree,
    ni: usize,
    ctx: &mut [Known; NUM_FEATURES],
    names: &[String],
    splits: &mut [u32; NUM_FEATURES],
    w: &Writers,
) {
    let Some(sp) = tree.nodes[ni].split else {
        (w.leaf)(out, tree.nodes[ni].likelihood);
        return;
    };
    let (f, t) = (sp.feature, sp.threshold);
    let (yes, no) = (sp.true_child as usize, sp.false_child as usize);
    if let Some(b) = decided(ctx, f, t) {
        return write_ite(out, tree, if b { yes } else { no }, ctx, names, splits, w);
    }
    let start = out.len();
    out.push_str("(ite ");
    if f == IN_CORRECT_LANE {
        out.push_str(&names[f]);
    } else {
        out.push_str("(> ");
        out.push_str(&names[f]);
        out.push(' ');
        (w.thr)(out, f, t);
        out.push(')');
    }
    out.push(' ');
    let saved = ctx[f];
    take_branch(ctx, f, t, true);
    let a0 = out.len();
    write_ite(out, tree, yes, ctx, names, splits, w);
    let a1 = out.len();
    ctx[f] = saved;
    take_branch(ctx, f, t, false);
    out.push(' ');
    let b0 = out.len();
    let before_no = *splits;
    write_ite(out, tree, no, ctx, names, splits, w);
    ctx[f] = saved;
    if out[a0..a1] == out[b0..] {
        // Equal branches: the split is replaced by its branch (the splits of the dropped copy
        // and the split itself leave the text).
        out.truncate(a1);
        out.replace_range(start..a0, "");
        *splits = before_no;
    } else {
        out.push(')');
        splits[f] += 1;
    }
}

/// `Some(b)` when what is known about feature `f` decides the split `f > t` (for
/// `in_correct_lane`, `t` is 0.5) as `b`.
fn decided(ctx: &[Known; NUM_FEATURES], f: usize, t: f64) -> Option<bool> {
    if f == IN_CORRECT_LANE {
        if t < 0.0 {
            Some(true)
        } else if t >= 1.0 {
            Some(false)
        } else {
            ctx[f].icl
        }
    } else {
        ctx[f].decides_gt(t)
    }
}

/// Narrows what is known about feature `f` to one branch of the split `f > t`: the true
/// branch (`f > t`, `in_correct_lane` true) or the false one.
fn take_branch(ctx: &mut [Known; NUM_FEATURES], f: usize, t: f64, branch: bool) {
    match (f == IN_CORRECT_LANE, branch) {
        (true, b) => ctx[f].icl = Some(b),
        (false, true) => ctx[f].iv.raise(t, true),
        (false, false) => ctx[f].iv.lower(t, false),
    }
}

/// Appends to `out` the likelihoods of the leaves below node `ni` that some feature values
/// reach, given what is known about each feature: exactly the leaves [`write_ite`] can write
/// (a split decided by its feature's interval is followed on the side taken only). The
/// splits on the way that are not decided so (those [`write_ite`] can write) go to `splits`
/// as (feature, threshold).
fn reachable(
    tree: &Tree,
    ni: usize,
    ctx: &mut [Known; NUM_FEATURES],
    out: &mut Vec<f64>,
    splits: &mut Vec<(usize, f64)>,
) {
    let Some(sp) = tree.nodes[ni].split else {
        out.push(tree.nodes[ni].likelihood);
        return;
    };
    let (f, t) = (sp.feature, sp.threshold);
    let (yes, no) = (sp.true_child as usize, sp.false_child as usize);
    if let Some(b) = decided(ctx, f, t) {
        return reachable(tree, if b { yes } else { no }, ctx, out, splits);
    }
    splits.push((f, t));
    let saved = ctx[f];
    take_branch(ctx, f, t, true);
    reachable(tree, yes, ctx, out, splits);
    ctx[f] = saved;
    take_branch(ctx, f, t, false);
    reachable(tree, no, ctx, out, splits);
    ctx[f] = saved;
}

/// The product of two rationals whose denominators are powers of two (exact `f64`s and
/// their products and differences), reduced by shifting out common factors of two instead
/// of a gcd (which `BigRational`'s product computes, slowly); any other input is multiplied
/// as usual.
fn dyadic_mul(a: &BigRational, b: &BigRational) -> BigRational {
    use num_traits::Zero;
    let pow2 = |x: &num_bigint::BigInt| x.magnitude().count_ones() == 1;
    if !(pow2(a.denom()) && pow2(b.denom())) {
        return a * b;
    }
    let n = a.numer() * b.numer();
    let d = a.denom() * b.denom();
    if n.is_zero() {
        return BigRational::zero();
    }
    let tz = n
        .trailing_zeros()
        .unwrap_or(0)
        .min(d.trailing_zeros().unwrap_or(0));
    BigRational::new_raw(n >> tz, d >> tz)
}

/// One side of a comparison of tree values under [`Encoding::Ranked`]: `coef · L(inst)`.
#[derive(Debug, Clone, Copy)]
struct Side {
    inst: Inst,
    coef: Coef,
}

/// A side's coefficient: the prior times 1, `c` or `1 − c` (exact, computed only when
/// needed; its `f64` approximation orders values that are far apart).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Coef {
    prior: f64,
    factor: Factor,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Factor {
    One,
    C(f64),
    OneMinus(f64),
}

impl Coef {
    fn approx(&self) -> f64 {
        match self.factor {
            Factor::One => self.prior,
            Factor::C(c) => c * self.prior,
            Factor::OneMinus(c) => (1.0 - c) * self.prior,
        }
    }
    fn exact(&self) -> BigRational {
        let r = |x: f64| ratio_of(x).unwrap_or_default();
        let f = match self.factor {
            Factor::One => BigRational::from_integer(1.into()),
            Factor::C(c) => r(c),
            Factor::OneMinus(c) => BigRational::from_integer(1.into()) - r(c),
        };
        f * r(self.prior)
    }
}

/// A comparison `a ⋈ b` of two scaled tree values, equivalent to a comparison of posteriors
/// under the linear encoding.
struct TwoTerm {
    a: Side,
    op: Cmp,
    b: Side,
}

/// The two-term form of `x ⋈ y` ([`Encoding::Ranked`]), when it has one: posteriors of one
/// scene against each other (`π_i L_i ⋈ π_j L_j`, the denominator cancels), and a posterior
/// against a constant in a two-goal scene (`P_i ⋈ c` ⇔ `(1 − c) π_i L_i ⋈ c π_j L_j`,
/// subtracting `c π_i L_i` from both sides of `π_i L_i ⋈ c S`).
fn two_term(q: &Query, x: &Term, op: Cmp, y: &Term) -> Option<TwoTerm> {
    let side = |inst: Inst, factor: Factor| Side {
        inst,
        coef: Coef {
            prior: q.slots[inst.slot].prior,
            factor,
        },
    };
    let other = |i: Inst| Inst {
        scene: i.scene,
        slot: 1 - i.slot,
    };
    let (a, b) = match (*x, *y) {
        (Term::P(i), Term::P(j)) if i.scene == j.scene => (side(i, Factor::One), side(j, Factor::One)),
        (Term::P(i), Term::Const(c)) if q.slots.len() == 2 && c.is_finite() => {
            (side(i, Factor::OneMinus(c)), side(other(i), Factor::C(c)))
        }
        (Term::Const(c), Term::P(i)) if q.slots.len() == 2 && c.is_finite() => {
            (side(other(i), Factor::C(c)), side(i, Factor::OneMinus(c)))
        }
        _ => return None,
    };
    Some(TwoTerm { a, op, b })
}

/// The two-term forms of all `Prob` atoms of Ψ, in the order [`formula_with`] visits them;
/// `None` when Ψ has none or one without a two-term form.
fn two_term_atoms(q: &Query) -> Option<Vec<TwoTerm>> {
    let mut out = Vec::new();
    let mut all = true;
    super::query::visit_atoms(&q.psi, &mut |a| {
        if let Atom::Prob(x, op, y) = a {
            match two_term(q, x, *op, y) {
                Some(t) if all => out.push(t),
                _ => all = false,
            }
        }
    });
    (all && !out.is_empty()).then_some(out)
}

/// Per side, a map from a leaf likelihood's `f64` bits to its rank.
type RankMaps = [fnv::FnvHashMap<u64, u32>; 2];

/// The ranks of a comparison's values and what each stands for.
struct Ranks {
    maps: RankMaps,
    /// Per rank, the least and the greatest `(side, leaf value)` it stands for.
    classes: Vec<((usize, f64), (usize, f64))>,
    /// Per side, the splits its tree can write, (feature, threshold) ([`reachable`]'s, from
    /// the walk that found the side's leaves).
    splits: [Vec<(usize, f64)>; 2],
}

/// Under the ranked encoding, each real feature class (by its representative) is written as
/// the rank of its value among the points it is compared with: the thresholds of the splits
/// written on it, the constants ¬Ψ compares it with and its physical bounds, sorted and
/// distinct. The map `t_k ↦ k` (1-based) extends to a strictly increasing map of the reals
/// (linear between consecutive points, a shift beyond the ends), so every atom `x ⋈ t`
/// keeps its truth, and z3 compares small integers instead of the thresholds' 53-bit
/// rationals (a fifth fewer z3 instructions on the committed models' pair queries). A model's
/// value maps back with [`unrank`].
type Points = std::collections::BTreeMap<FVar, Vec<f64>>;

/// [`Points`] for a ranked query, or `None` when ¬Ψ compares two features of different
/// classes (they would need one common map): such a query keeps its exact thresholds.
fn threshold_points(q: &Query, facts: &Facts, atoms: &[(TwoTerm, Ranks)]) -> Option<Points> {
    let mut across = false;
    let mut points: Points = Default::default();
    super::query::visit_atoms(&q.psi, &mut |a| match a {
        Atom::FeatFeat(x, _, y) => {
            across |= facts.rep(q.canon(*x)) != facts.rep(q.canon(*y));
        }
        Atom::FeatConst(v, _, c) => points.entry(facts.rep(q.canon(*v))).or_default().push(*c),
        _ => {}
    });
    if across {
        return None;
    }
    for (t, rk) in atoms {
        for (side, splits) in [&t.a, &t.b].into_iter().zip(&rk.splits) {
            let inst = side.inst;
            for &(f, th) in splits {
                if f != IN_CORRECT_LANE {
                    let r = facts.rep(q.var(inst.scene, inst.slot, f));
                    points.entry(r).or_default().push(th);
                }
            }
        }
    }
    if q.domain == Domain::Physical {
        for v in q.variables() {
            if v.feature != IN_CORRECT_LANE {
                let (lo, hi) = physical_bounds(v.feature);
                let e = points.entry(facts.rep(v)).or_default();
                e.extend([lo, hi].into_iter().filter(|x| x.is_finite()));
            }
        }
    }
    for p in points.values_mut() {
        p.sort_by(f64::total_cmp);
        p.dedup_by(|a, b| a == b);
    }
    Some(points)
}

/// Writes the rank (1-based) of `t` among `points` ([`Points`]); `t` must be one of them.
fn write_point_rank(out: &mut String, points: &[f64], t: f64) {
    let k = points.partition_point(|&p| p < t);
    assert!(
        points.get(k) == Some(&t),
        "threshold {t} not among the points collected for its feature"
    );
    write_smt_real(out, (k + 1) as f64);
}

/// The feature value a model's value `x` of a ranked feature ([`Points`]) stands for: the
/// point `t_k` for `x = k`, and for `x` strictly between two ranks (or beyond the ends) a
/// value strictly between the corresponding points (or beyond the ends).
pub(crate) fn unrank(points: &[f64], x: f64) -> f64 {
    let m = points.len();
    if m == 0 {
        return x;
    }
    if x.fract() == 0.0 && x >= 1.0 && x <= m as f64 {
        return points[x as usize - 1];
    }
    let (lo, hi) = if x < 1.0 {
        (f64::NEG_INFINITY, points[0])
    } else if x > m as f64 {
        (points[m - 1], f64::INFINITY)
    } else {
        let k = x.floor() as usize;
        (points[k - 1], points[k])
    };
    Iv::open(lo, hi).pick()
}

/// [`SmtQuery::feature_constants`]: per real feature, the thresholds of every split on it in
/// the query's trees, the constants ¬Ψ compares it with, and its physical bounds under the
/// physical domain.
fn feature_constants(model: &GritModel, q: &Query) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = vec![Vec::new(); NUM_FEATURES];
    for slot in &q.slots {
        for nd in &model.trees[slot.tree].tree.nodes {
            if let Some(sp) = &nd.split {
                if let Some(v) = out.get_mut(sp.feature) {
                    v.push(sp.threshold);
                }
            }
        }
    }
    super::query::visit_atoms(&q.psi, &mut |a| {
        if let Atom::FeatConst(v, _, c) = a {
            if let Some(o) = out.get_mut(v.feature) {
                o.push(*c);
            }
        }
    });
    if q.domain == Domain::Physical {
        for (f, o) in out.iter_mut().enumerate() {
            if f != IN_CORRECT_LANE {
                let (lo, hi) = physical_bounds(f);
                o.extend([lo, hi].into_iter().filter(|x| x.is_finite()));
            }
        }
    }
    for o in &mut out {
        o.retain(|x| x.is_finite());
        o.sort_by(f64::total_cmp);
        o.dedup();
    }
    out
}

/// Floats for a model's exact values `xs` of one real feature, given the constants `points`
/// it is compared with (sorted, distinct, finite): each float lies on the same side of every
/// point as its value (equal to a point it equals), and the floats are in the same order as
/// the values, equal only for equal values, so every comparison with a constant or between
/// two values of the feature holds of the floats as of the model. Each value's nearest float
/// is kept where that already does it; values between the same two points that it would
/// merge, reorder or push onto a point are spread out between those points instead. Only
/// between points fewer floats apart than there are values can they not be kept apart.
pub(crate) fn embed_exact(points: &[f64], xs: &[BigRational]) -> Vec<f64> {
    let exact: Vec<BigRational> = points.iter().filter_map(|&p| ratio_of(p)).collect();
    // Per value: `Ok(point)` on a point, `Err(k)` strictly between points k − 1 and k
    // (k = 0: below the first, k = m: above the last).
    let place: Vec<Result<f64, usize>> = xs
        .iter()
        .map(|x| {
            let k = exact.partition_point(|p| p < x);
            if exact.get(k) == Some(x) {
                Ok(points[k])
            } else {
                Err(k)
            }
        })
        .collect();
    let mut out = vec![f64::NAN; xs.len()];
    let mut done = vec![false; xs.len()];
    for i in 0..xs.len() {
        if done[i] {
            continue;
        }
        let k = match place[i] {
            Ok(p) => {
                out[i] = p;
                done[i] = true;
                continue;
            }
            Err(k) => k,
        };
        let members: Vec<usize> = (i..xs.len()).filter(|&j| place[j] == Err(k)).collect();
        let mut distinct: Vec<&BigRational> = members.iter().map(|&j| &xs[j]).collect();
        distinct.sort();
        distinct.dedup();
        let lo = if k == 0 { f64::NEG_INFINITY } else { points[k - 1] };
        let hi = points.get(k).copied().unwrap_or(f64::INFINITY);
        let nearest: Vec<f64> = distinct.iter().map(|x| super::exact::ratio_to_f64(x)).collect();
        let vals = if strictly_inside(&nearest, lo, hi) {
            nearest
        } else {
            spread_open(lo, hi, distinct.len()).unwrap_or(nearest)
        };
        for j in members {
            let r = distinct
                .binary_search(&&xs[j])
                .expect("a member's value is listed");
            out[j] = vals[r];
            done[j] = true;
        }
    }
    out
}

/// Whether `v` is strictly increasing and strictly between `lo` and `hi`.
fn strictly_inside(v: &[f64], lo: f64, hi: f64) -> bool {
    v.first().is_some_and(|&a| a > lo)
        && v.last().is_some_and(|&b| b < hi)
        && v.windows(2).all(|w| w[0] < w[1])
}

/// `n` floats strictly increasing and strictly between `lo` and `hi` (either may be
/// infinite), evenly spread where the interval is finite; `None` when it holds fewer floats.
fn spread_open(lo: f64, hi: f64, n: usize) -> Option<Vec<f64>> {
    use super::native::{next_down, next_up};
    let even: Vec<f64> = (1..=n)
        .map(|i| match (lo.is_finite(), hi.is_finite()) {
            (true, true) => lo + (hi - lo) * (i as f64 / (n + 1) as f64),
            (false, true) => hi - (n + 1 - i) as f64,
            (true, false) => lo + i as f64,
            (false, false) => i as f64,
        })
        .collect();
    if strictly_inside(&even, lo, hi) {
        return Some(even);
    }
    // Adjacent floats from a finite end.
    let mut steps = Vec::with_capacity(n);
    let mut x = if lo.is_finite() { lo } else { hi };
    for _ in 0..n {
        x = if lo.is_finite() { next_up(x) } else { next_down(x) };
        steps.push(x);
    }
    if !lo.is_finite() {
        steps.reverse();
    }
    strictly_inside(&steps, lo, hi).then_some(steps)
}

/// The coarsest exact ranking of the values the two sides of `a ⋈ b` can take (each side:
/// its tree's leaf likelihoods times its coefficient). The values are sorted together
/// (exactly); consecutive values of one side with no value of the other side between them
/// compare the same way with every value of the other side, so they share a rank, and a
/// value both sides can take is a rank of its own. Then `a ⋈ b` ⇔ `rank(a) ⋈ rank(b)` for
/// every pair of leaves: replacing each side's leaves by their ranks changes neither the
/// comparison's truth at any feature values nor anything else in the query, and leaves of a
/// subtree that all share a rank merge into one when the tree is written.
///
/// Only the leaves a side can reach given what the facts say about its features count
/// (`known(inst)`): the others are never written, and leaving them out makes the ranks
/// coarser and the trees written smaller.
fn rank_sides(
    model: &GritModel,
    q: &Query,
    t: &TwoTerm,
    known: &dyn Fn(Inst) -> [Known; NUM_FEATURES],
) -> Ranks {
    let walk = |side: &Side| {
        let tree = &model.trees[q.slots[side.inst.slot].tree].tree;
        let (mut leaves, mut splits) = (Vec::new(), Vec::new());
        reachable(tree, 0, &mut known(side.inst), &mut leaves, &mut splits);
        (leaves, splits)
    };
    let ((la, sa), (lb, sb)) = (walk(&t.a), walk(&t.b));
    let mut r = rank_values([&la, &lb], [t.a.coef, t.b.coef]);
    r.splits = [sa, sb];
    r
}

/// [`rank_sides`] over the two sides' leaf values and coefficients.
fn rank_values(leaves: [&[f64]; 2], coefs: [Coef; 2]) -> Ranks {
    // (side, leaf value, approximate scaled value).
    let mut vals: Vec<(usize, f64, f64)> = Vec::new();
    for (k, side) in leaves.into_iter().enumerate() {
        let c = coefs[k].approx();
        let mut leaves = side.to_vec();
        leaves.sort_by(f64::total_cmp);
        leaves.dedup_by(|a, b| a.to_bits() == b.to_bits());
        vals.extend(leaves.into_iter().map(|v| (k, v, v * c)));
    }
    let exact_coefs: [std::cell::OnceCell<BigRational>; 2] = Default::default();
    let exact = |v: &(usize, f64, f64)| -> BigRational {
        exact_coefs[v.0].get_or_init(|| coefs[v.0].exact()) * ratio_of(v.1).unwrap_or_default()
    };
    // The f64 products are within a few ulps of the exact values: far apart, their order is
    // the exact order; close, it is decided exactly (by the leaves alone under one
    // coefficient).
    let order = |x: &(usize, f64, f64), y: &(usize, f64, f64)| -> std::cmp::Ordering {
        let scale = x.2.abs().max(y.2.abs());
        if (x.2 - y.2).abs() > 1e-12 * scale {
            x.2.total_cmp(&y.2)
        } else if coefs[x.0] == coefs[y.0] {
            x.1.total_cmp(&y.1)
        } else {
            exact(x).cmp(&exact(y))
        }
    };
    vals.sort_by(order);
    // Groups of equal values, with the sides that take them (bit 0: a, bit 1: b).
    let mut groups: Vec<(usize, usize, u8)> = Vec::new(); // (first, last, sides)
    for (n, v) in vals.iter().enumerate() {
        match groups.last_mut() {
            Some(g) if order(&vals[g.1], v) == std::cmp::Ordering::Equal => {
                g.1 = n;
                g.2 |= 1 << v.0;
            }
            _ => groups.push((n, n, 1 << v.0)),
        }
    }
    let mut maps: RankMaps = Default::default();
    let mut classes: Vec<((usize, f64), (usize, f64))> = Vec::new();
    let mut prev_sides = 0u8;
    for &(first, last, sides) in &groups {
        let join = !classes.is_empty() && sides == prev_sides && sides != 3;
        if !join {
            classes.push(((vals[first].0, vals[first].1), (vals[last].0, vals[last].1)));
        } else if let Some(c) = classes.last_mut() {
            c.1 = (vals[last].0, vals[last].1);
        }
        prev_sides = sides;
        let rank = (classes.len() - 1) as u32;
        for v in &vals[first..=last] {
            maps[v.0].insert(v.1.to_bits(), rank);
        }
    }
    Ranks {
        maps,
        classes,
        splits: Default::default(),
    }
}

/// Encodes a query. The model must be the one the query was built from.
pub fn encode(model: &GritModel, q: &Query, enc: Encoding) -> SmtQuery {
    let mut body = String::new();
    let mut nonlinear = enc == Encoding::Nonlinear;
    let mut prelude: Vec<(String, String)> = Vec::new();
    // The name of every (canonical) variable, made once.
    let names: fnv::FnvHashMap<FVar, String> =
        q.variables().into_iter().map(|v| (v, q.var_name(v))).collect();
    let name_of = |v: FVar| -> &str { &names[&q.canon(v)] };
    // Features.
    for v in q.variables() {
        let name = name_of(v);
        let sort = if v.feature == IN_CORRECT_LANE {
            "Bool"
        } else {
            "Real"
        };
        // Declared at the base level of a long-lived solver (free constants: queries only
        // constrain them inside their push/pop), so they and the tree terms over them are
        // built once per solver process, not once per query.
        // (Built with `push_str`: `format!` costs a few thousand instructions a call, and
        // this runs for every variable of every query.)
        let mut key = String::with_capacity(name.len() + 13);
        key.push_str("declare ");
        key.push_str(name);
        key.push(' ');
        key.push_str(sort);
        let mut text = String::with_capacity(name.len() + 24);
        text.push_str("(declare-fun ");
        text.push_str(name);
        text.push_str(" () ");
        text.push_str(sort);
        text.push_str(")\n");
        prelude.push((key, text));
    }
    // Class representatives some tree term splits on.
    let mut split_on = std::collections::BTreeSet::new();
    // Trees, specialised to the facts of ¬Ψ's top level.
    let facts = Facts::of(q);
    // What the facts say about each feature of an instance.
    let known = |inst: Inst| -> [Known; NUM_FEATURES] {
        std::array::from_fn(|f| facts.known(q.var(inst.scene, inst.slot, f)))
    };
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
    // Under the ranked encoding, the comparisons of tree values and the ranks of their sides;
    // a query without that form is encoded as linear.
    let ranked: Option<Vec<(TwoTerm, Ranks)>> = if enc == Encoding::Ranked {
        two_term_atoms(q).map(|v| {
            v.into_iter()
                .map(|t| {
                    let r = rank_sides(model, q, &t, &known);
                    (t, r)
                })
                .collect()
        })
    } else {
        None
    };
    let points: Option<Points> = ranked
        .as_deref()
        .and_then(|atoms| threshold_points(q, &facts, atoms));
    // A feature class's value as written: its rank among its points, or its exact value.
    let write_value = |out: &mut String, rep: FVar, x: f64| match &points {
        Some(p) => write_point_rank(out, &p[&rep], x),
        None => write_smt_real(out, x),
    };
    let enc = if enc == Encoding::Ranked {
        Encoding::Linear
    } else {
        enc
    };
    let mut ranks = Vec::new();
    let psi = match &ranked {
        None => formula_text(q, &q.psi, enc, &mut nonlinear),
        Some(atoms) => {
            let mut k = 0;
            formula_with(&q.psi, &mut |a| match a {
                Atom::Prob(..) => {
                    let (t, _) = &atoms[k];
                    let text = cmp_text(t.op, &rank_var(q, k, 0, t.a.inst), &rank_var(q, k, 1, t.b.inst));
                    k += 1;
                    text
                }
                Atom::FeatConst(v, op, c) if points.is_some() => {
                    let mut x = String::new();
                    write_value(&mut x, facts.rep(q.canon(*v)), *c);
                    cmp_text(*op, &q.var_name(*v), &x)
                }
                _ => atom_text(q, a, enc, &mut false),
            })
        }
    };
    // A proposition over probabilities that stays linear names each tree's value with a
    // variable equal to the tree term, so the comparison is between two variables: z3 then
    // spends a third less on these queries than with the term substituted into the
    // comparison (measured on the committed models). Otherwise (likelihoods compared
    // directly, or cross-scene posteriors whose linear form multiplies two tree values) the
    // term is substituted: `L_…` is a macro for it.
    let tree_vars = uses_prob && !nonlinear;
    // What the facts say about an instance's features, and the names of their classes'
    // representatives: a tree term is written over these.
    let context = |inst: Inst| {
        let ctx = known(inst);
        let args: Vec<String> = (0..NUM_FEATURES)
            .map(|f| name_of(facts.rep(q.var(inst.scene, inst.slot, f))).to_string())
            .collect();
        (ctx, args)
    };
    let instances = if ranked.is_some() {
        Vec::new()
    } else {
        q.instances()
    };
    for (k, (t, rk)) in ranked.iter().flatten().enumerate() {
        for (ab, side) in [&t.a, &t.b].into_iter().enumerate() {
            let inst = side.inst;
            let slot = &q.slots[inst.slot];
            let tree = &model.trees[slot.tree].tree;
            // (What `r` stands for is in the script's header, [`RankTable::describe`].)
            let r = rank_var(q, k, ab, inst);
            let (mut ctx, args) = context(inst);
            let map = &rk.maps[ab];
            let (text, splits) = ite_text_with(
                tree,
                0,
                &mut ctx,
                &args,
                &|out, v| write_smt_real(out, f64::from(map[&v.to_bits()])),
                &|out, f, t| write_value(out, facts.rep(q.var(inst.scene, inst.slot, f)), t),
            );
            // In the query's scope: ranks are specific to the comparison, so a term is rarely
            // seen again, and base-level definitions make every later check-sat of a session
            // slower.
            let _ = writeln!(body, "(declare-fun {r} () Real)\n(assert (= {r} {text}))");
            for (f, &on) in splits.iter().enumerate() {
                if on {
                    split_on.insert(facts.rep(q.var(inst.scene, inst.slot, f)));
                }
            }
        }
        let describe = |s: &Side, ab: usize| {
            let mut what = String::with_capacity(32);
            what.push_str("L(");
            what.push_str(&q.slots[s.inst.slot].label());
            what.push_str(" at t");
            let _ = write!(what, "{}", s.inst.scene);
            what.push(')');
            (rank_var(q, k, ab, s.inst), what)
        };
        ranks.push(RankTable {
            sides: [describe(&t.a, 0), describe(&t.b, 1)],
            coefs: [t.a.coef, t.b.coef],
            classes: rk.classes.clone(),
        });
    }
    for inst in instances {
        let slot = &q.slots[inst.slot];
        let tree = &model.trees[slot.tree].tree;
        let l = l_name(q, inst);
        let _ = writeln!(body, "; tree of {} at t{}", slot.label(), inst.scene);
        let (mut ctx, args) = context(inst);
        // The tree over the instance's variables (their class representatives), defined once
        // at the base level as a constant named after its text; the query names it
        // `L_t<s>_<goal>`.
        let (text, splits) = ite_text(tree, 0, &mut ctx, &args);
        // Named after its text (FNV-1a, 64 bits): the same name in every run and file; a
        // solver process checks that a name it has seen comes with the same text.
        let lterm = format!("Lterm_{:016x}", fnv_hash(&text));
        if !prelude.iter().any(|(n, _)| *n == lterm) {
            prelude.push((lterm.clone(), format!("(define-fun {lterm} () Real\n  {text})\n")));
        }
        if tree_vars {
            let _ = writeln!(body, "(declare-fun {l} () Real)\n(assert (= {l} {lterm}))");
        } else {
            let _ = writeln!(body, "(define-fun {l} () Real {lterm})");
        }
        for (f, &on) in splits.iter().enumerate() {
            if on {
                split_on.insert(facts.rep(q.var(inst.scene, inst.slot, f)));
            }
        }
    }
    // Posterior terms (not used by the ranked comparisons).
    if uses_prob && ranked.is_none() {
        for scene in 0..q.scenes {
            let mut probs = Vec::new();
            for slot in 0..q.slots.len() {
                let i = Inst { scene, slot };
                let pn = prob_name(q, i);
                let _ = writeln!(
                    body,
                    "(define-fun {pn} () Real (* {} {}))",
                    l_name(q, i),
                    smt_real(q.slots[slot].prior)
                );
                probs.push(pn);
            }
            let sn = sum_name(scene);
            let sum = if probs.len() == 1 {
                probs[0].clone()
            } else {
                format!("(+ {})", probs.join(" "))
            };
            let _ = writeln!(body, "(define-fun {sn} () Real {sum})");
            if enc == Encoding::Nonlinear {
                for slot in 0..q.slots.len() {
                    let i = Inst { scene, slot };
                    let p = p_name(q, i);
                    let _ = writeln!(body, "(define-fun {p} () Real (/ {} {sn}))", prob_name(q, i));
                }
            }
        }
    }
    // Classes ¬Ψ constrains beyond the domain: a tree splits on them, or an atom other than
    // a top-level equality mentions a member.
    let constrained: std::collections::BTreeSet<FVar> = q
        .variables()
        .into_iter()
        .filter(|&v| facts.mentioned.contains(&v) || split_on.contains(&facts.rep(v)))
        .map(|v| facts.rep(v))
        .collect();
    // Domain.
    if q.domain == super::query::Domain::Physical {
        let _ = writeln!(body, "; physical domain");
        for v in q.variables() {
            // The bounds of a class nothing else constrains hold for some value of it (the
            // same interval for every member, a feature's bounds): they cannot change the
            // answer and are left out; its counterexample value is picked within them.
            if v.feature == IN_CORRECT_LANE || !constrained.contains(&facts.rep(v)) {
                continue;
            }
            let (lo, hi) = super::query::physical_bounds(v.feature);
            let name = name_of(v);
            for (x, op) in [(lo, ">="), (hi, "<=")] {
                if x.is_finite() {
                    let mut c = String::new();
                    write_value(&mut c, facts.rep(v), x);
                    let _ = writeln!(body, "(assert ({op} {name} {c}))");
                }
            }
        }
        if q.slots.len() >= 2 && !q.shared[IN_CORRECT_LANE] {
            for scene in 0..q.scenes {
                let any: Vec<String> = (0..q.slots.len())
                    .map(|s| name_of(q.var(scene, s, IN_CORRECT_LANE)).to_string())
                    .collect();
                let _ = writeln!(body, "(assert (or {}))", any.join(" "));
            }
        }
    }
    let _ = writeln!(
        body,
        "; negated proposition: {}",
        q.description.replace('\n', " ")
    );
    let _ = writeln!(body, "(assert (not {psi}))");
    let logic = if nonlinear { "QF_NRA" } else { "QF_LRA" };
    // z3's `get-value` costs per term, so it is asked for one variable per class of
    // top-level equalities (the others equal it in every model), and only for a class that
    // ¬Ψ constrains otherwise (a tree splits on it, another atom mentions it); a class whose
    // value the facts fix takes that value, a class only bounded by the physical domain a
    // value within its bounds, and every other class is free, 0 in the counterexample (as
    // z3's model completion has it).
    let mut values: Vec<(String, Vec<FVar>)> = Vec::new();
    let mut fixed_values: Vec<(Vec<FVar>, f64)> = Vec::new();
    let mut value_points: Vec<Option<Vec<f64>>> = Vec::new();
    let vars = q.variables();
    let reps: Vec<FVar> = vars.iter().map(|&v| facts.rep(v)).collect();
    for (&r, &v) in reps.iter().zip(&vars) {
        if r != v {
            continue;
        }
        let members: Vec<FVar> = vars
            .iter()
            .zip(&reps)
            .filter(|&(_, &ru)| ru == r)
            .map(|(&u, _)| u)
            .collect();
        // A class whose value the top level of ¬Ψ fixes (an `in_correct_lane` literal, or
        // `x = c`) has it in every model: not asked for.
        let k = facts.known(r);
        let fixed = if r.feature == IN_CORRECT_LANE {
            k.icl.map(|b| if b { 1.0 } else { 0.0 })
        } else {
            (k.iv.lo == k.iv.hi && !k.iv.lo_strict && !k.iv.hi_strict && k.iv.lo.is_finite())
                .then_some(k.iv.lo)
        };
        if let Some(x) = fixed {
            fixed_values.push((members, x));
            continue;
        }
        let physical = q.domain == super::query::Domain::Physical;
        // Under the physical domain, `in_correct_lane` of a goal is constrained by the
        // "some goal's lane" disjunction; a real class nothing else constrains only has to
        // lie within its bounds, so it takes a value there.
        let needed = constrained.contains(&r)
            || (physical && r.feature == IN_CORRECT_LANE && q.slots.len() >= 2 && !q.shared[IN_CORRECT_LANE]);
        if needed {
            values.push((name_of(r).to_string(), members));
            value_points.push(points.as_ref().and_then(|p| p.get(&r).cloned()));
        } else if physical && r.feature != IN_CORRECT_LANE {
            fixed_values.push((members, k.iv.pick()));
        }
    }
    SmtQuery {
        logic,
        prelude,
        body,
        values,
        value_points,
        feature_constants: feature_constants(model, q),
        fixed: fixed_values,
        ranks,
        feature_ranks: points
            .map(|p| {
                p.into_iter()
                    .map(|(r, pts)| (name_of(r).to_string(), pts))
                    .collect()
            })
            .unwrap_or_default(),
    }
}

/// FNV-1a (64 bits) of a term's text: its name in every run and file.
fn fnv_hash(text: &str) -> u64 {
    use std::hash::Hasher as _;
    let mut h = fnv::FnvHasher::default();
    h.write(text.as_bytes());
    h.finish()
}

/// The variable of side `ab` (0 or 1) of ranked comparison `k`.
fn rank_var(q: &Query, k: usize, ab: usize, i: Inst) -> String {
    format!("R{k}{}_t{}_{}", ["a", "b"][ab], i.scene, q.slots[i.slot].ident())
}

fn formula_text(q: &Query, f: &Formula, enc: Encoding, nl: &mut bool) -> String {
    formula_with(f, &mut |a| atom_text(q, a, enc, nl))
}

/// The text of a formula with each atom written by `atom`, atoms visited in the order of
/// [`super::query::visit_atoms`].
fn formula_with(f: &Formula, atom: &mut dyn FnMut(&Atom) -> String) -> String {
    let list = |v: &[Formula], atom: &mut dyn FnMut(&Atom) -> String| {
        v.iter()
            .map(|x| formula_with(x, atom))
            .collect::<Vec<_>>()
            .join(" ")
    };
    match f {
        Formula::True => "true".into(),
        Formula::False => "false".into(),
        Formula::Atom(a) => atom(a),
        Formula::Not(x) => format!("(not {})", formula_with(x, atom)),
        Formula::And(v) if v.is_empty() => "true".into(),
        Formula::Or(v) if v.is_empty() => "false".into(),
        Formula::And(v) => format!("(and {})", list(v, atom)),
        Formula::Or(v) => format!("(or {})", list(v, atom)),
        Formula::Implies(a, b) => {
            let x = formula_with(a, atom);
            format!("(=> {x} {})", formula_with(b, atom))
        }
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
            Encoding::Linear | Encoding::Ranked => {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tree::{Node, Split};

    fn leaf(l: f64) -> Node {
        Node {
            split: None,
            n_samples: 1,
            n_goal: 1,
            weighted: [1.0, 1.0],
            impurity: 0.0,
            likelihood: l,
        }
    }
    fn split(feature: usize, threshold: f64, t: u32, f: u32) -> Node {
        Node {
            split: Some(Split {
                feature,
                threshold,
                true_child: t,
                false_child: f,
            }),
            ..leaf(0.5)
        }
    }

    /// `x0 > 5 ? (x0 > 3 ? 0.25 : 0.75) : (in_correct_lane ? 0.5 : (x2 > 1 ? 0.125 : 0.125))`:
    /// `x0 > 3` is implied by its ancestor and the last split has equal branches.
    fn tree() -> Tree {
        Tree {
            nodes: vec![
                split(0, 5.0, 1, 4),
                split(0, 3.0, 2, 3),
                leaf(0.25),
                leaf(0.75),
                split(IN_CORRECT_LANE, 0.5, 5, 6),
                leaf(0.5),
                split(2, 1.0, 7, 8),
                leaf(0.125),
                leaf(0.125),
            ],
        }
    }

    fn text(ctx: &mut [Known; NUM_FEATURES]) -> String {
        let names: Vec<String> = (0..NUM_FEATURES).map(|f| format!("x{f}")).collect();
        ite_text(&tree(), 0, ctx, &names).0
    }

    #[test]
    fn implied_splits_and_equal_branches_are_dropped() {
        assert_eq!(
            text(&mut [Known::ANY; NUM_FEATURES]),
            "(ite (> x0 5.0) (/ 1.0 4.0) (ite x1 (/ 1.0 2.0) (/ 1.0 8.0)))"
        );
    }

    #[test]
    fn splits_are_reported_for_the_text_written() {
        let names: Vec<String> = (0..NUM_FEATURES).map(|f| format!("x{f}")).collect();
        let (_, on) = ite_text(&tree(), 0, &mut [Known::ANY; NUM_FEATURES], &names);
        // x0 and in_correct_lane (x1) stay; x2's split has equal branches and is dropped.
        let expect: Vec<bool> = (0..NUM_FEATURES).map(|f| f == 0 || f == 1).collect();
        assert_eq!(on.to_vec(), expect);
        let mut ctx = [Known::ANY; NUM_FEATURES];
        ctx[IN_CORRECT_LANE].icl = Some(false);
        ctx[0].apply(Cmp::Le, 5.0);
        let (t, on) = ite_text(&tree(), 0, &mut ctx, &names);
        assert_eq!((t.as_str(), on), ("(/ 1.0 8.0)", [false; NUM_FEATURES]));
    }

    /// For every pair of leaves and every comparison, the ranks compare as the exact scaled
    /// values do; one-sided runs share a rank.
    fn check_ranks(a: &[f64], b: &[f64], coefs: [Coef; 2]) -> usize {
        let r = rank_values([a, b], coefs);
        let ex = |k: usize, v: f64| coefs[k].exact() * ratio_of(v).unwrap();
        for &x in a {
            for &y in b {
                let exact = ex(0, x).cmp(&ex(1, y));
                let ranked = r.maps[0][&x.to_bits()].cmp(&r.maps[1][&y.to_bits()]);
                assert_eq!(exact, ranked, "{x} · {:?} vs {y} · {:?}", coefs[0], coefs[1]);
            }
        }
        r.classes.len()
    }

    #[test]
    fn dyadic_products_equal_reduced_products() {
        let vals = [0.0, 1.0, -0.5, 0.1, 3.0, 1e-300, 6.0e20, -7.25, 0.2];
        for &x in &vals {
            for &y in &vals {
                let (a, b) = (ratio_of(x).unwrap(), ratio_of(y).unwrap());
                assert_eq!(dyadic_mul(&a, &b), &a * &b, "{x} · {y}");
                let one_minus = BigRational::from_integer(1.into()) - &a;
                assert_eq!(dyadic_mul(&one_minus, &b), &one_minus * &b, "(1 − {x}) · {y}");
            }
        }
        // Not dyadic: the usual product.
        let third = BigRational::new(1.into(), 3.into());
        assert_eq!(dyadic_mul(&third, &third), BigRational::new(1.into(), 9.into()));
    }

    /// Products come out reduced (numerator and denominator, as [`RankTable::describe`]
    /// prints them), the dyadic ones by shifting and any other by the usual product: 3/8 ·
    /// 2/3 = 1/4, 1/3 · 3 = 1, 1/3 · 3/5 = 1/5, 3/4 · 2 = 3/2, 5/16 · 4/5 = 1/4, −3/2 · 2 = −3.
    #[test]
    fn products_are_reduced_fractions() {
        let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
        for (a, b, n, d) in [
            (q(3, 8), q(2, 3), 1, 4),
            (q(1, 3), q(3, 1), 1, 1),
            (q(1, 3), q(3, 5), 1, 5),
            (q(3, 4), q(2, 1), 3, 2),
            (q(5, 16), q(4, 5), 1, 4),
            (q(-3, 2), q(2, 1), -3, 1),
        ] {
            let p = dyadic_mul(&a, &b);
            assert_eq!(
                (p.numer().clone(), p.denom().clone()),
                (n.into(), d.into()),
                "{a} · {b}"
            );
        }
    }

    #[test]
    fn ranks_preserve_every_comparison_and_merge_one_sided_runs() {
        let one = |p: f64| Coef {
            prior: p,
            factor: Factor::One,
        };
        // All of a above all of b: two ranks.
        assert_eq!(
            check_ranks(&[0.5, 0.75, 0.9], &[0.1, 0.2], [one(1.0), one(1.0)]),
            2
        );
        // Interleaved, with values both sides take (0.5 · 0.1 = 0.05, 0.5 · 0.5 = 0.25): ranks
        // {0.05}, {0.25}, {0.3 (b)}, {0.45 (a)}.
        assert_eq!(
            check_ranks(&[0.1, 0.5, 0.9], &[0.05, 0.25, 0.3], [one(0.5), one(1.0)]),
            4
        );
        // Near ties decided exactly: 0.1 · 3 and 0.3 differ in f64 by rounding only.
        let c = Coef {
            prior: 3.0,
            factor: Factor::OneMinus(0.2),
        };
        check_ranks(&[0.1, 0.125], &[0.3, 0.24, 0.3 * 0.8], [c, one(1.0)]);
        // 3 · 0.1 rounds to the f64 0.30000000000000004, which is above it exactly: equal in
        // f64, decided exactly, two ranks.
        assert_eq!(
            check_ranks(&[0.1], &[0.300_000_000_000_000_04], [one(3.0), one(1.0)]),
            2
        );
    }

    /// Values far above 1 under a coefficient that is itself rounded (`c · prior`): the f64
    /// products of the values within a few ulps of each other can be out of order, so they
    /// are decided exactly (the closeness test is relative to the values' size).
    #[test]
    fn near_ties_above_one_are_decided_exactly() {
        for (prior, c, a) in [
            (927.4560972271988, 0.17177640283119866, 0.7993982425584825),
            (163.27129569869035, 0.9918957032283972, 1.3493499135625497),
            (600.9314295281038, 0.8846651792252109, 1.4235340622278352),
        ] {
            let ca = Coef {
                prior,
                factor: Factor::C(c),
            };
            let cb = Coef {
                prior: 1.0,
                factor: Factor::One,
            };
            // The seven f64 values around a's scaled value, on b's side.
            let mid = (a * ca.approx()).to_bits();
            let ys: Vec<f64> = (mid - 3..=mid + 3).map(f64::from_bits).collect();
            assert!(ys[0] > 100.0);
            check_ranks(&[a], &ys, [ca, cb]);
        }
    }

    proptest::proptest! {
        #[test]
        fn ranks_preserve_every_comparison(
            a in proptest::collection::vec(0.0f64..1.0, 1..12),
            b in proptest::collection::vec(0.0f64..1.0, 1..12),
            pa in 0.01f64..1.0,
            pb in 0.01f64..1.0,
            c in -0.5f64..1.5,
            kind in 0u8..3,
        ) {
            // Some values shared between the sides and, half the time, one prior: ties occur.
            let mut b = b;
            b.push(a[0]);
            let pb = if c > 0.5 { pa } else { pb };
            let (fa, fb) = match kind {
                0 => (Factor::One, Factor::One),
                1 => (Factor::OneMinus(c), Factor::C(c)),
                _ => (Factor::C(c), Factor::OneMinus(c)),
            };
            check_ranks(&a, &b, [Coef { prior: pa, factor: fa }, Coef { prior: pb, factor: fb }]);
        }
    }

    /// `unrank(points, x)` lies on the same side of every point `t_k` as `x` of `k`.
    fn check_unrank(points: &[f64], x: f64) {
        let v = unrank(points, x);
        for (k, &p) in points.iter().enumerate() {
            let rank = (k + 1) as f64;
            assert_eq!(
                v.partial_cmp(&p),
                x.partial_cmp(&rank),
                "x = {x} ↦ {v} against point {k} = {p} of {points:?}"
            );
        }
    }

    #[test]
    fn exact_values_embed_on_their_side_of_every_constant_and_in_order() {
        let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
        let tiny = BigRational::new(1.into(), num_bigint::BigInt::from(10).pow(30));
        let c = ratio_of(85.037_193_298_339_84).unwrap();
        let pts = [0.5, 85.037_193_298_339_84];
        // A hair below a constant (its nearest float is the constant), two values a hair
        // apart (one nearest float), a value on a constant, one far above, one below.
        let xs = [
            &c - &tiny,
            q(1, 1),
            q(1, 1) + &tiny,
            c.clone(),
            q(200, 1),
            q(-3, 1),
            q(1, 1),
        ];
        let v = embed_exact(&pts, &xs);
        assert!(v[0] < pts[1] && v[0] > pts[0], "{v:?}");
        assert!(pts[0] < v[1] && v[1] < v[2] && v[2] < pts[1], "{v:?}");
        assert_eq!(v[1], v[6]);
        assert_eq!(v[3], pts[1]);
        assert_eq!((v[4], v[5]), (200.0, -3.0));
        // Values whose nearest floats already keep every comparison stay as they are.
        assert_eq!(embed_exact(&pts, &[q(3, 4), q(10, 1)]), vec![0.75, 10.0]);
        // Two values a hair apart, alone between two points: one nearest float (1.0) for
        // both, so they are spread evenly between the points instead.
        let v = embed_exact(&pts, &[q(1, 1) + &tiny, q(1, 1)]);
        let at = |i: f64| pts[0] + (pts[1] - pts[0]) * (i / 3.0);
        assert_eq!(v, vec![at(2.0), at(1.0)], "{v:?}");
    }

    #[test]
    fn strictly_inside_asks_for_increasing_values_strictly_between_the_ends() {
        assert!(strictly_inside(&[0.25, 0.5], 0.0, 1.0));
        assert!(!strictly_inside(&[0.5, 0.5], 0.0, 1.0));
        assert!(!strictly_inside(&[0.5, 0.25], 0.0, 1.0));
        assert!(!strictly_inside(&[0.0, 0.5], 0.0, 1.0));
        assert!(!strictly_inside(&[0.5, 1.0], 0.0, 1.0));
        assert!(!strictly_inside(&[], 0.0, 1.0));
    }

    #[test]
    fn spread_open_spreads_evenly_else_takes_adjacent_floats_from_a_finite_end() {
        use super::super::native::{next_down, next_up};
        // Finite ends: evenly spread.
        assert_eq!(spread_open(0.0, 1.0, 3), Some(vec![0.25, 0.5, 0.75]));
        assert_eq!(spread_open(-2.0, 2.0, 1), Some(vec![0.0]));
        assert_eq!(spread_open(1.0, 7.0, 2), Some(vec![3.0, 5.0]));
        // One or both ends infinite: unit steps from the finite end, or from 0.
        assert_eq!(spread_open(f64::NEG_INFINITY, 5.0, 2), Some(vec![3.0, 4.0]));
        assert_eq!(spread_open(1.0, f64::INFINITY, 2), Some(vec![2.0, 3.0]));
        assert_eq!(
            spread_open(f64::NEG_INFINITY, f64::INFINITY, 2),
            Some(vec![1.0, 2.0])
        );
        // Where the even values are not strictly inside (unit steps vanish next to 1e300, the
        // width overflows), adjacent floats from the finite end, in increasing order.
        let h = 1e300;
        assert_eq!(
            spread_open(f64::NEG_INFINITY, h, 2),
            Some(vec![next_down(next_down(h)), next_down(h)])
        );
        assert_eq!(
            spread_open(h, f64::INFINITY, 2),
            Some(vec![next_up(h), next_up(next_up(h))])
        );
        let lo = -f64::MAX;
        assert_eq!(
            spread_open(lo, f64::MAX, 2),
            Some(vec![next_up(lo), next_up(next_up(lo))])
        );
        // An interval holding fewer floats than asked for.
        let hi = next_up(next_up(next_up(1.0)));
        assert_eq!(
            spread_open(1.0, hi, 2),
            Some(vec![next_up(1.0), next_up(next_up(1.0))])
        );
        assert_eq!(spread_open(1.0, hi, 3), None);
        assert_eq!(spread_open(1.0, next_up(1.0), 1), None);
    }

    proptest::proptest! {
        #[test]
        fn exact_values_embed_keeping_every_comparison(
            raw in proptest::collection::vec(-50.0f64..50.0, 0..6),
            nums in proptest::collection::vec(-400i64..400, 1..12),
            den_exp in 0u32..70,
        ) {
            // Denominators up to 2^69: many values closer together than a float's spacing.
            let mut pts: Vec<f64> = raw.iter().map(|x| (x * 8.0).round() / 8.0).collect();
            pts.sort_by(f64::total_cmp);
            pts.dedup();
            let den = num_bigint::BigInt::from(2).pow(den_exp);
            let xs: Vec<BigRational> = nums
                .iter()
                .map(|&n| BigRational::new(n.into(), 1.into()) / BigRational::from_integer(8.into())
                    + BigRational::new(n.signum().into(), den.clone()))
                .collect();
            let v = embed_exact(&pts, &xs);
            for (i, x) in xs.iter().enumerate() {
                for &p in &pts {
                    let pe = ratio_of(p).unwrap();
                    proptest::prop_assert_eq!(v[i].partial_cmp(&p), Some(x.cmp(&pe)), "{:?} {:?}", xs, v);
                }
                for (j, y) in xs.iter().enumerate() {
                    proptest::prop_assert_eq!(v[i].partial_cmp(&v[j]), Some(x.cmp(y)));
                }
            }
        }
    }

    #[test]
    fn unranked_values_keep_their_side_of_every_point() {
        let pts = [-2.5, 0.05, 0.1, 7.0];
        assert_eq!(unrank(&pts, 2.0), 0.05);
        assert_eq!(unrank(&pts, 4.0), 7.0);
        for x in [-3.0, 0.0, 0.5, 1.0, 1.5, 2.0, 2.25, 3.0, 3.5, 4.0, 4.5, 9.0] {
            check_unrank(&pts, x);
        }
        // Adjacent points with 0 between them: 0 is picked, strictly inside.
        check_unrank(&[-1.0, 1.0], 1.5);
        assert_eq!(unrank(&[-1.0, 1.0], 1.5), 0.0);
    }

    proptest::proptest! {
        #[test]
        fn unranked_values_keep_their_side_of_every_point_random(
            raw in proptest::collection::vec(-1000.0f64..1000.0, 1..10),
            x2 in -4i32..26,
        ) {
            let mut pts = raw;
            pts.sort_by(f64::total_cmp);
            pts.dedup();
            // Ranks and halves between them, below and beyond the ends.
            check_unrank(&pts, f64::from(x2) / 2.0);
        }
    }

    #[test]
    fn facts_of_the_top_level_specialise_the_tree() {
        let mut ctx = [Known::ANY; NUM_FEATURES];
        ctx[IN_CORRECT_LANE].icl = Some(false);
        ctx[0].apply(Cmp::Le, 5.0);
        assert_eq!(text(&mut ctx), "(/ 1.0 8.0)");
        // Bounds that leave the split open keep it: x0 ≥ 5 does not decide x0 > 5.
        let mut ctx = [Known::ANY; NUM_FEATURES];
        ctx[0].apply(Cmp::Ge, 5.0);
        let t = text(&mut ctx);
        assert!(t.starts_with("(ite (> x0 5.0) (/ 1.0 4.0)"), "{t}");
    }
}
