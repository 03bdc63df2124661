//! The native exact verifier.
//!
//! A tree partitions feature space into axis-aligned boxes (one per leaf), so ¬Ψ is decided by
//! a depth-first search over the trees of all instances: each decision `x > t` narrows the
//! interval of one variable (strict lower bound `t` on the true branch, non-strict upper bound
//! `t` on the false one), and a branch whose interval becomes empty is cut. Variables are
//! first merged by the top-level equalities of ¬Ψ ("all else equal", shared features), and
//! the top-level bounds (`speed < 1`, `in_correct_lane`, domain constraints) are applied
//! before the search. At a full leaf combination the likelihoods are constants, so the
//! remaining formula is a Boolean combination of exactly evaluated posterior comparisons
//! ([`ProbValues::compare`]: exact rationals behind an `f64` filter) and of bounds and
//! orderings between variables; the latter are decided by a small solver (transitive closure
//! of the orderings with strictness, equality classes for non-strict cycles, bound
//! propagation, and a witness built in topological order).
//!
//! All comparisons are on the exact `f64` values with the exact strictness, over the reals:
//! the decision is the same as the solver's on the same encoding. `in_correct_lane` is a
//! variable with values {0, 1}.

use super::query::{
    nnf, physical_bounds, Assignment, Atom, Cmp, Domain, FVar, Formula, Inst, ProbValues, Query, Term,
};
use super::{Backend, Outcome, VerifyError};
use crate::features::{IN_CORRECT_LANE, NUM_FEATURES};
use crate::tree::{GritModel, Tree};
use std::collections::BTreeMap;

/// The native backend (stateless).
#[derive(Debug, Clone, Copy, Default)]
pub struct NativeBackend;

impl Backend for NativeBackend {
    fn name(&self) -> &'static str {
        "native"
    }
    fn check(&mut self, model: &GritModel, q: &Query) -> Result<Outcome, VerifyError> {
        decide(model, q)
    }
}

/// Decides a query natively: [`Outcome::Verified`] when ¬Ψ has no solution, otherwise a
/// witness assignment.
pub fn decide(model: &GritModel, q: &Query) -> Result<Outcome, VerifyError> {
    decide_with_budget(model, q, SEARCH_BUDGET)
}

/// [`decide`] with a search budget of `budget` tree nodes instead of [`SEARCH_BUDGET`]:
/// [`Outcome::Unknown`] when the search would visit more.
pub fn decide_with_budget(model: &GritModel, q: &Query, budget: u64) -> Result<Outcome, VerifyError> {
    q.validate(model)?;
    let prep = Prepared::new(model, q);
    let mut ivs = prep.init.clone();
    if ivs.iter().any(|iv| !iv.nonempty()) {
        return Ok(Outcome::Verified);
    }
    let mut pv = ProbValues::new(q, vec![0.0; q.scenes * q.slots.len()]);
    let mut left = budget;
    match prep.dfs(0, 0, &mut ivs, &mut pv, &mut left) {
        Err(OutOfBudget) => Ok(Outcome::Unknown(format!(
            "the native search gave up after {budget} tree nodes ({} trees searched \
             together; the z3 backend may decide it)",
            prep.insts.len()
        ))),
        Ok(None) => Ok(Outcome::Verified),
        Ok(Some(vals)) => {
            let mut a = Assignment::default();
            for (vi, v) in prep.vars.iter().enumerate() {
                a.values.insert(*v, vals[prep.cls[vi]]);
            }
            Ok(Outcome::Violated(a))
        }
    }
}

/// The most tree nodes one query's search visits before it gives up
/// ([`Outcome::Unknown`]): a count, not a time, so the outcome is the same on every machine.
/// The search is exponential in the number of trees it searches together (one per instance
/// whose likelihood the proposition reads); about 2¹⁶ nodes take a millisecond.
pub const SEARCH_BUDGET: u64 = 1 << 26;

/// The search reached [`SEARCH_BUDGET`].
#[derive(Debug)]
struct OutOfBudget;

/// An interval of the reals (or of {0, 1} when `binary`); also the SMT encoder's bounds on a
/// variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Iv {
    pub(crate) lo: f64,
    pub(crate) lo_strict: bool,
    pub(crate) hi: f64,
    pub(crate) hi_strict: bool,
    binary: bool,
}

impl Iv {
    /// All reals.
    pub(crate) const ALL: Iv = Iv {
        lo: f64::NEG_INFINITY,
        lo_strict: true,
        hi: f64::INFINITY,
        hi_strict: true,
        binary: false,
    };
    /// The open interval (lo, hi) of the reals (either end may be infinite).
    pub(crate) fn open(lo: f64, hi: f64) -> Iv {
        Iv { lo, hi, ..Iv::ALL }
    }
    fn all(binary: bool) -> Iv {
        Iv { binary, ..Iv::ALL }
    }
    fn contains(&self, x: f64) -> bool {
        (x > self.lo || (x == self.lo && !self.lo_strict))
            && (x < self.hi || (x == self.hi && !self.hi_strict))
    }
    fn nonempty(&self) -> bool {
        if self.binary {
            self.contains(0.0) || self.contains(1.0)
        } else {
            self.lo < self.hi || (self.lo == self.hi && !self.lo_strict && !self.hi_strict)
        }
    }
    /// Raises the lower bound to `x` (strict or not).
    pub(crate) fn raise(&mut self, x: f64, strict: bool) {
        if x > self.lo || (x == self.lo && strict) {
            self.lo = x;
            self.lo_strict = strict;
        }
    }
    /// Lowers the upper bound to `x`.
    pub(crate) fn lower(&mut self, x: f64, strict: bool) {
        if x < self.hi || (x == self.hi && strict) {
            self.hi = x;
            self.hi_strict = strict;
        }
    }
    /// Applies `x op c` (not `Ne`).
    pub(crate) fn apply(&mut self, op: Cmp, c: f64) {
        match op {
            Cmp::Gt => self.raise(c, true),
            Cmp::Ge => self.raise(c, false),
            Cmp::Lt => self.lower(c, true),
            Cmp::Le => self.lower(c, false),
            Cmp::Eq => {
                self.raise(c, false);
                self.lower(c, false)
            }
            Cmp::Ne => unreachable!("Ne is split into Lt ∨ Gt before applying"),
        }
    }
    pub(crate) fn intersect(&mut self, o: &Iv) {
        self.raise(o.lo, o.lo_strict);
        self.lower(o.hi, o.hi_strict);
        self.binary |= o.binary;
    }
    /// A value inside a non-empty interval, preferring simple ones (0, 1, the lower bound).
    pub(crate) fn pick(&self) -> f64 {
        if self.binary {
            return if self.contains(0.0) { 0.0 } else { 1.0 };
        }
        if self.contains(0.0) {
            return 0.0;
        }
        if self.lo.is_finite() && !self.lo_strict {
            return self.lo;
        }
        if self.lo.is_finite() {
            let mut cands = vec![self.lo + 1.0];
            if self.hi.is_finite() {
                cands.push(self.lo + (self.hi - self.lo) / 2.0);
            }
            cands.push(next_up(self.lo));
            for c in cands {
                if self.contains(c) {
                    return c;
                }
            }
            return next_up(self.lo);
        }
        // lo = −∞, hi finite.
        for c in [self.hi - 1.0, next_down(self.hi), self.hi] {
            if self.contains(c) {
                return c;
            }
        }
        self.hi
    }
}

pub(crate) fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    if x == 0.0 {
        return f64::from_bits(1);
    }
    let b = x.to_bits();
    f64::from_bits(if x > 0.0 { b + 1 } else { b - 1 })
}
pub(crate) fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

/// The residual formula over variable classes.
#[derive(Debug, Clone)]
enum NF {
    Const(bool),
    Bound(usize, Cmp, f64),
    Edge(usize, Cmp, usize),
    Prob(Term, Cmp, Term),
    And(Vec<NF>),
    Or(Vec<NF>),
}

struct Prepared<'a> {
    vars: Vec<FVar>,
    /// Variable → class.
    cls: Vec<usize>,
    nclasses: usize,
    init: Vec<Iv>,
    /// The instances whose likelihood the residual reads (an `L` of the instance or a `P` of
    /// its scene), each with its index (`scene * slots + slot`), tree and feature classes.
    /// The others need no search: their leaves' boxes cover feature space, so any values of
    /// their features are in one of them.
    insts: Vec<(usize, &'a Tree, [usize; NUM_FEATURES])>,
    residual: NF,
    /// Whether the residual has only `Prob` atoms (and constants).
    prob_only: bool,
}

fn is_prob_only(f: &NF) -> bool {
    match f {
        NF::Const(_) | NF::Prob(..) => true,
        NF::And(v) | NF::Or(v) => v.iter().all(is_prob_only),
        NF::Bound(..) | NF::Edge(..) => false,
    }
}

fn prob_eval(f: &NF, pv: &ProbValues) -> bool {
    match f {
        NF::Const(b) => *b,
        NF::Prob(a, op, b) => pv.compare(a, *op, b),
        NF::And(v) => v.iter().all(|x| prob_eval(x, pv)),
        NF::Or(v) => v.iter().any(|x| prob_eval(x, pv)),
        NF::Bound(..) | NF::Edge(..) => unreachable!("only called when prob_only"),
    }
}

fn find(p: &mut [usize], mut x: usize) -> usize {
    while p[x] != x {
        p[x] = p[p[x]];
        x = p[x];
    }
    x
}

impl<'a> Prepared<'a> {
    fn new(model: &'a GritModel, q: &Query) -> Self {
        let vars = q.variables();
        let index: BTreeMap<FVar, usize> = vars.iter().enumerate().map(|(i, v)| (*v, i)).collect();
        let vid = |v: &FVar| index[&q.canon(*v)];
        let neg = nnf(&q.psi, true);
        let mut conj = Vec::new();
        flatten_and(neg, &mut conj);
        // Union-find over top-level equalities.
        let mut parent: Vec<usize> = (0..vars.len()).collect();
        let mut rest = Vec::new();
        for f in conj {
            match &f {
                Formula::Atom(Atom::FeatFeat(x, Cmp::Eq, y)) => {
                    let (a, b) = (find(&mut parent, vid(x)), find(&mut parent, vid(y)));
                    parent[a] = b;
                }
                _ => rest.push(f),
            }
        }
        let mut root_class = BTreeMap::new();
        let mut cls = vec![0; vars.len()];
        for (i, c) in cls.iter_mut().enumerate() {
            let r = find(&mut parent, i);
            let n = root_class.len();
            *c = *root_class.entry(r).or_insert(n);
        }
        let nclasses = root_class.len();
        let mut init = vec![Iv::all(false); nclasses];
        for (i, v) in vars.iter().enumerate() {
            if v.feature == IN_CORRECT_LANE {
                init[cls[i]].binary = true;
            } else if q.domain == Domain::Physical {
                let (lo, hi) = physical_bounds(v.feature);
                init[cls[i]].raise(lo, lo == f64::NEG_INFINITY);
                init[cls[i]].lower(hi, hi == f64::INFINITY);
            }
        }
        let to_nf = |f: &Formula| conv(f, &|v: &FVar| cls[vid(v)]);
        let mut residual = Vec::new();
        for f in &rest {
            match to_nf(f) {
                NF::Bound(c, op, x) if op != Cmp::Ne => init[c].apply(op, x),
                other => residual.push(other),
            }
        }
        if q.domain == Domain::Physical && q.slots.len() >= 2 {
            for scene in 0..q.scenes {
                residual.push(NF::Or(
                    (0..q.slots.len())
                        .map(|s| NF::Bound(cls[vid(&q.var(scene, s, IN_CORRECT_LANE))], Cmp::Gt, 0.5))
                        .collect(),
                ));
            }
        }
        let residual = NF::And(residual);
        let mut read = vec![false; q.scenes * q.slots.len()];
        mark_read(&residual, q.slots.len(), &mut read);
        let insts = q
            .instances()
            .into_iter()
            .enumerate()
            .filter(|(k, _)| read[*k])
            .map(|(k, i): (usize, Inst)| {
                let mut fc = [0usize; NUM_FEATURES];
                for (f, c) in fc.iter_mut().enumerate() {
                    *c = cls[vid(&q.var(i.scene, i.slot, f))];
                }
                (k, &model.trees[q.slots[i.slot].tree].tree, fc)
            })
            .collect();
        Prepared {
            prob_only: is_prob_only(&residual),
            vars,
            cls,
            nclasses,
            init,
            insts,
            residual,
        }
    }

    /// Depth-first search over node `node` of the `k`-th searched instance; each node visited
    /// takes one of `budget`.
    fn dfs(
        &self,
        k: usize,
        node: usize,
        ivs: &mut Vec<Iv>,
        pv: &mut ProbValues,
        budget: &mut u64,
    ) -> Result<Option<Vec<f64>>, OutOfBudget> {
        if k == self.insts.len() {
            if self.prob_only {
                // Only posterior/likelihood comparisons remain: decide them directly.
                return Ok(if prob_eval(&self.residual, pv) {
                    solve(ivs, &[], self.nclasses)
                } else {
                    None
                });
            }
            let mut edges = Vec::new();
            return Ok(search(vec![&self.residual], ivs, &mut edges, pv, self.nclasses));
        }
        *budget = budget.checked_sub(1).ok_or(OutOfBudget)?;
        let (inst, tree, fc) = &self.insts[k];
        match tree.nodes[node].split {
            None => {
                pv.l[*inst] = tree.nodes[node].likelihood;
                self.dfs(k + 1, 0, ivs, pv, budget)
            }
            Some(sp) => {
                let c = fc[sp.feature];
                let saved = ivs[c];
                for (truth, child) in [(true, sp.true_child), (false, sp.false_child)] {
                    if truth {
                        ivs[c].raise(sp.threshold, true);
                    } else {
                        ivs[c].lower(sp.threshold, false);
                    }
                    if ivs[c].nonempty() {
                        if let Some(w) = self.dfs(k, child as usize, ivs, pv, budget)? {
                            return Ok(Some(w));
                        }
                    }
                    ivs[c] = saved;
                }
                Ok(None)
            }
        }
    }
}

/// Marks in `read` (indexed `scene * slots + slot`) the instances whose likelihood `f` reads:
/// that of an `L` term, and every instance of a `P` term's scene.
fn mark_read(f: &NF, slots: usize, read: &mut [bool]) {
    match f {
        NF::Prob(a, _, b) => {
            for t in [a, b] {
                match t {
                    Term::L(i) => read[i.scene * slots + i.slot] = true,
                    Term::P(i) => read[i.scene * slots..(i.scene + 1) * slots].fill(true),
                    Term::Const(_) => {}
                }
            }
        }
        NF::And(v) | NF::Or(v) => v.iter().for_each(|x| mark_read(x, slots, read)),
        NF::Const(_) | NF::Bound(..) | NF::Edge(..) => {}
    }
}

fn flatten_and(f: Formula, out: &mut Vec<Formula>) {
    match f {
        Formula::And(v) => v.into_iter().for_each(|x| flatten_and(x, out)),
        Formula::True => {}
        other => out.push(other),
    }
}

fn conv(f: &Formula, c: &dyn Fn(&FVar) -> usize) -> NF {
    match f {
        Formula::True => NF::Const(true),
        Formula::False => NF::Const(false),
        Formula::And(v) => NF::And(v.iter().map(|x| conv(x, c)).collect()),
        Formula::Or(v) => NF::Or(v.iter().map(|x| conv(x, c)).collect()),
        Formula::Atom(Atom::Icl(v)) => NF::Bound(c(v), Cmp::Gt, 0.5),
        Formula::Not(x) => match &**x {
            Formula::Atom(Atom::Icl(v)) => NF::Bound(c(v), Cmp::Le, 0.5),
            // nnf leaves only negated Icl atoms.
            other => conv(&nnf(other, true), c),
        },
        Formula::Atom(Atom::FeatConst(v, op, x)) => NF::Bound(c(v), *op, *x),
        Formula::Atom(Atom::FeatFeat(x, op, y)) => NF::Edge(c(x), *op, c(y)),
        Formula::Atom(Atom::Prob(x, op, y)) => NF::Prob(*x, *op, *y),
        Formula::Implies(..) => conv(&nnf(f, false), c),
    }
}

/// Satisfiability of the pending formulas (a conjunction) given intervals and orderings.
fn search(
    mut pending: Vec<&NF>,
    ivs: &mut [Iv],
    edges: &mut Vec<(usize, usize, bool)>,
    pv: &ProbValues,
    n: usize,
) -> Option<Vec<f64>> {
    while let Some(f) = pending.pop() {
        match f {
            NF::Const(true) => {}
            NF::Const(false) => return None,
            NF::Prob(a, op, b) => {
                if !pv.compare(a, *op, b) {
                    return None;
                }
            }
            NF::And(v) => pending.extend(v.iter()),
            NF::Or(v) => {
                for alt in v {
                    let mut p = pending.clone();
                    p.push(alt);
                    let mut iv2 = ivs.to_vec();
                    let mut e2 = edges.clone();
                    if let Some(w) = search(p, &mut iv2, &mut e2, pv, n) {
                        return Some(w);
                    }
                }
                return None;
            }
            NF::Bound(c, Cmp::Ne, x) => {
                for op in [Cmp::Lt, Cmp::Gt] {
                    let alt = NF::Bound(*c, op, *x);
                    let mut p = pending.clone();
                    p.push(&alt);
                    let mut iv2 = ivs.to_vec();
                    let mut e2 = edges.clone();
                    if let Some(w) = search(p, &mut iv2, &mut e2, pv, n) {
                        return Some(w);
                    }
                }
                return None;
            }
            NF::Bound(c, op, x) => {
                ivs[*c].apply(*op, *x);
                if !ivs[*c].nonempty() {
                    return None;
                }
            }
            NF::Edge(a, Cmp::Ne, b) => {
                for op in [Cmp::Lt, Cmp::Gt] {
                    let alt = NF::Edge(*a, op, *b);
                    let mut p = pending.clone();
                    p.push(&alt);
                    let mut iv2 = ivs.to_vec();
                    let mut e2 = edges.clone();
                    if let Some(w) = search(p, &mut iv2, &mut e2, pv, n) {
                        return Some(w);
                    }
                }
                return None;
            }
            NF::Edge(a, op, b) => {
                let (a, b) = (*a, *b);
                match op {
                    Cmp::Lt => edges.push((a, b, true)),
                    Cmp::Le => edges.push((a, b, false)),
                    Cmp::Gt => edges.push((b, a, true)),
                    Cmp::Ge => edges.push((b, a, false)),
                    Cmp::Eq => {
                        edges.push((a, b, false));
                        edges.push((b, a, false));
                    }
                    Cmp::Ne => unreachable!("handled above"),
                }
            }
        }
    }
    solve(ivs, edges, n)
}

/// Intervals plus orderings `a < b` / `a ≤ b`: feasibility and a witness.
fn solve(ivs: &[Iv], edges: &[(usize, usize, bool)], n: usize) -> Option<Vec<f64>> {
    let mut ivs = ivs.to_vec();
    if edges.is_empty() {
        if ivs.iter().any(|i| !i.nonempty()) {
            return None;
        }
        return Some(ivs.iter().map(Iv::pick).collect());
    }
    // Nodes involved, and the closure R[i][j]: 0 none, 1 path, 2 path with a strict edge.
    let mut nodes: Vec<usize> = edges.iter().flat_map(|e| [e.0, e.1]).collect();
    nodes.sort_unstable();
    nodes.dedup();
    let m = nodes.len();
    let pos = |x: usize| nodes.binary_search(&x).expect("node of an edge");
    let mut r = vec![vec![0u8; m]; m];
    for &(a, b, s) in edges {
        let (i, j) = (pos(a), pos(b));
        r[i][j] = r[i][j].max(if s { 2 } else { 1 });
    }
    for k in 0..m {
        for i in 0..m {
            if r[i][k] == 0 {
                continue;
            }
            for j in 0..m {
                if r[k][j] > 0 {
                    let v = r[i][k].max(r[k][j]);
                    if v > r[i][j] {
                        r[i][j] = v;
                    }
                }
            }
        }
    }
    if (0..m).any(|i| r[i][i] == 2) {
        return None;
    }
    // Equal classes (non-strict cycles): intersect their intervals.
    let same = |i: usize, j: usize| i == j || (r[i][j] > 0 && r[j][i] > 0);
    for i in 0..m {
        for j in 0..m {
            if i != j && same(i, j) {
                let o = ivs[nodes[j]];
                ivs[nodes[i]].intersect(&o);
            }
        }
    }
    // Bound propagation along the closure (one pass suffices on a closure).
    let orig = ivs.clone();
    for i in 0..m {
        for j in 0..m {
            if r[i][j] > 0 && !same(i, j) {
                let s = r[i][j] == 2;
                let (a, b) = (orig[nodes[i]], orig[nodes[j]]);
                ivs[nodes[j]].raise(a.lo, a.lo_strict || (s && a.lo.is_finite()));
                ivs[nodes[i]].lower(b.hi, b.hi_strict || (s && b.hi.is_finite()));
            }
        }
    }
    if ivs.iter().any(|i| !i.nonempty()) {
        return None;
    }
    // Witness in topological order of the classes.
    let mut val: Vec<Option<f64>> = vec![None; n];
    for (c, v) in val.iter_mut().enumerate() {
        if nodes.binary_search(&c).is_err() {
            *v = Some(ivs[c].pick());
        }
    }
    let mut done = vec![false; m];
    while done.iter().any(|d| !d) {
        let i = (0..m).find(|&i| !done[i] && (0..m).all(|p| done[p] || same(p, i) || r[p][i] == 0))?;
        let mut iv = ivs[nodes[i]];
        for p in 0..m {
            if done[p] && r[p][i] > 0 && !same(p, i) {
                iv.raise(val[nodes[p]].expect("assigned"), r[p][i] == 2);
            }
        }
        if !iv.nonempty() {
            return None;
        }
        let x = iv.pick();
        for j in 0..m {
            if same(i, j) {
                val[nodes[j]] = Some(x);
                done[j] = true;
            }
        }
    }
    Some(val.into_iter().map(|v| v.unwrap_or(0.0)).collect())
}
