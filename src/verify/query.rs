//! The backend-independent form of a verification query.
//!
//! A query has `scenes` time points (`t0`, `t1`, ...) and `slots` (goal/goal-type pairs, each
//! with its tree and prior). Every (scene, slot) is one *instance*: one feature vector fed to
//! one tree, with a likelihood `L` and, within its scene, a posterior `P` over the scene's
//! slots. Features marked shared are one variable per scene for all slots (the paper's
//! encoding: speed, acceleration, angle in lane, vehicle in front distance and speed); the
//! others are one variable per (scene, slot). A query holds the proposition Ψ; a backend
//! decides whether ¬Ψ (with the domain constraints) is satisfiable.

use super::exact::ratio_of;
use super::VerifyError;
use crate::features::{FEATURE_NAMES, IN_CORRECT_LANE, NUM_FEATURES};
use crate::scenario::GoalType;
use crate::tree::GritModel;
use num_rational::BigRational;
use num_traits::Zero;

/// Features shared between goals in the paper's encoding (reference-grit.md §9.1).
pub const PAPER_SHARED: [bool; NUM_FEATURES] = [false, false, true, true, true, true, true, false, false];

/// Marker slot of a shared feature variable.
pub const SHARED: usize = usize::MAX;

/// A comparison operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Cmp {
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `=`
    Eq,
    /// `!=`
    Ne,
}

impl Cmp {
    /// The operator of the negated comparison.
    pub fn negate(self) -> Cmp {
        match self {
            Cmp::Lt => Cmp::Ge,
            Cmp::Le => Cmp::Gt,
            Cmp::Gt => Cmp::Le,
            Cmp::Ge => Cmp::Lt,
            Cmp::Eq => Cmp::Ne,
            Cmp::Ne => Cmp::Eq,
        }
    }
    /// The operator with its operands swapped (`a < b` ⇔ `b > a`).
    pub fn flip(self) -> Cmp {
        match self {
            Cmp::Lt => Cmp::Gt,
            Cmp::Le => Cmp::Ge,
            Cmp::Gt => Cmp::Lt,
            Cmp::Ge => Cmp::Le,
            c => c,
        }
    }
    /// Applies the comparison to an ordering of `lhs` against `rhs`.
    pub fn holds(self, o: std::cmp::Ordering) -> bool {
        use std::cmp::Ordering::*;
        match self {
            Cmp::Lt => o == Less,
            Cmp::Le => o != Greater,
            Cmp::Gt => o == Greater,
            Cmp::Ge => o != Less,
            Cmp::Eq => o == Equal,
            Cmp::Ne => o != Equal,
        }
    }
    /// SMT-LIB2 / proposition-file text (`Ne` has no SMT operator and is written `!=`).
    pub fn symbol(self) -> &'static str {
        match self {
            Cmp::Lt => "<",
            Cmp::Le => "<=",
            Cmp::Gt => ">",
            Cmp::Ge => ">=",
            Cmp::Eq => "=",
            Cmp::Ne => "!=",
        }
    }
}

/// One instance: a (scene, slot) pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Inst {
    /// Time point index.
    pub scene: usize,
    /// Slot (goal) index within the query.
    pub slot: usize,
}

/// A feature variable: `slot == SHARED` for a shared feature (canonical form, see
/// [`Query::var`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FVar {
    /// Time point index.
    pub scene: usize,
    /// Slot index or [`SHARED`].
    pub slot: usize,
    /// Feature index.
    pub feature: usize,
}

/// A numeric term over likelihoods and posteriors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Term {
    /// The tree's likelihood `L(x | g)` of an instance.
    L(Inst),
    /// The posterior `P(g | x)` of an instance within its scene.
    P(Inst),
    /// A constant (an exact `f64`).
    Const(f64),
}

/// An atomic constraint.
#[derive(Debug, Clone, PartialEq)]
pub enum Atom {
    /// `in_correct_lane` is true (the Boolean feature).
    Icl(FVar),
    /// A real feature against a constant.
    FeatConst(FVar, Cmp, f64),
    /// Two real features of the same kind compared.
    FeatFeat(FVar, Cmp, FVar),
    /// Likelihood / posterior terms compared.
    Prob(Term, Cmp, Term),
}

/// A propositional formula over atoms.
#[derive(Debug, Clone, PartialEq)]
pub enum Formula {
    /// Always true.
    True,
    /// Always false.
    False,
    /// An atom.
    Atom(Atom),
    /// Negation.
    Not(Box<Formula>),
    /// Conjunction (empty = true).
    And(Vec<Formula>),
    /// Disjunction (empty = false).
    Or(Vec<Formula>),
    /// Implication.
    Implies(Box<Formula>, Box<Formula>),
}

impl Formula {
    /// `a ⇒ b`.
    pub fn implies(a: Formula, b: Formula) -> Formula {
        Formula::Implies(Box::new(a), Box::new(b))
    }
    /// `¬a`.
    #[allow(clippy::should_implement_trait)]
    pub fn not(a: Formula) -> Formula {
        Formula::Not(Box::new(a))
    }
    /// Wraps an atom.
    pub fn atom(a: Atom) -> Formula {
        Formula::Atom(a)
    }
}

/// Domain constraints on feature values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Domain {
    /// None at all (the reference encoding; reproduces its outcomes, spurious
    /// counterexamples included).
    #[default]
    Reference,
    /// Physically possible values (see [`physical_bounds`]) and, in scenes with two or more
    /// goals, at least one goal whose lane the vehicle is in (the reference has no domain
    /// constraints, so some of its counterexamples are impossible scenes: Q12).
    Physical,
}

impl std::str::FromStr for Domain {
    // `Err = String`: a parse message that clap shows as-is and library callers wrap.
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "reference" => Ok(Domain::Reference),
            "physical" => Ok(Domain::Physical),
            _ => Err(format!("unknown domain '{s}' (expected reference or physical)")),
        }
    }
}

/// Closed bounds `[lo, hi]` per feature under [`Domain::Physical`] (infinite = unbounded;
/// `in_correct_lane` is Boolean and has none). The distances' bounds are those of what the
/// feature extractor produces ([`crate::features`]): a vehicle in front may be more than 100 m
/// ahead (100 is also the value when there is none), an oncoming vehicle is kept only when
/// nearer than 100 m to the crossing point and may be any distance past it. The speeds'
/// and the acceleration's bounds are physical assumptions (no vehicle reverses, none is
/// faster than 40 m/s or accelerates by more than 10 m/s²):
///
/// | feature | bounds |
/// |---|---|
/// | path_to_goal_length | [0, ∞) m |
/// | speed | [0, 40] m/s |
/// | acceleration | [−10, 10] m/s² |
/// | angle_in_lane | [−π, π] rad (π as the f64 `std::f64::consts::PI`) |
/// | vehicle_in_front_dist | [0, ∞) m |
/// | vehicle_in_front_speed | [0, 40] m/s |
/// | oncoming_vehicle_dist | (−∞, 100] m (negative = past the crossing point) |
/// | oncoming_vehicle_speed | [0, 40] m/s |
pub fn physical_bounds(feature: usize) -> (f64, f64) {
    use std::f64::consts::PI;
    match feature {
        0 => (0.0, f64::INFINITY),
        2 => (0.0, 40.0),
        3 => (-10.0, 10.0),
        4 => (-PI, PI),
        5 => (0.0, f64::INFINITY),
        6 => (0.0, 40.0),
        7 => (f64::NEG_INFINITY, 100.0),
        8 => (0.0, 40.0),
        _ => (f64::NEG_INFINITY, f64::INFINITY),
    }
}

/// A goal/goal-type pair taking part in a query.
#[derive(Debug, Clone, PartialEq)]
pub struct Slot {
    /// Index into [`GritModel::trees`].
    pub tree: usize,
    /// Goal index.
    pub goal: usize,
    /// Goal type.
    pub goal_type: GoalType,
    /// Prior π(goal, type).
    pub prior: f64,
}

impl Slot {
    /// Label such as `G1 straight_on`.
    pub fn label(&self) -> String {
        self.joined(' ')
    }
    /// Identifier fragment such as `G1_straight_on` (used in SMT names).
    pub fn ident(&self) -> String {
        self.joined('_')
    }
    /// `G<goal><sep><goal type>`, built piecewise: the SMT encoder names every variable of
    /// every query, and `format!` costs a few thousand instructions a call.
    fn joined(&self, sep: char) -> String {
        use std::fmt::Write as _;
        let mut s = String::with_capacity(24);
        let _ = write!(s, "G{}", self.goal);
        s.push(sep);
        s.push_str(self.goal_type.as_str());
        s
    }
}

/// The most tree levels a query may have, summed over its instances (every scene's every
/// slot): the verifiers walk the trees recursively (the native search descends through one
/// instance's tree after the other, the SMT encoder through each tree), so a query deeper
/// than this is refused instead of overflowing the stack. Trained trees are at most
/// `max_depth` (7) deep.
pub const MAX_QUERY_DEPTH: usize = 2000;

/// A verification query: Ψ over instances of trees.
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    /// A name, unique within a run (used for `.smt2` file names).
    pub name: String,
    /// A sentence saying what Ψ states.
    pub description: String,
    /// Number of time points.
    pub scenes: usize,
    /// Goals taking part (all of them in every scene).
    pub slots: Vec<Slot>,
    /// Which features are one variable per scene for all goals.
    pub shared: [bool; NUM_FEATURES],
    /// Domain constraints.
    pub domain: Domain,
    /// The proposition Ψ.
    pub psi: Formula,
}

impl Query {
    /// Builds a query from (tree index) slots of a model, checking the slots are distinct and
    /// that the trees' values and priors are finite (posteriors need positive priors and
    /// likelihoods; see [`Query::validate`]).
    pub fn new(
        model: &GritModel,
        name: impl Into<String>,
        description: impl Into<String>,
        scenes: usize,
        trees: &[usize],
        domain: Domain,
        psi: Formula,
    ) -> Result<Query, VerifyError> {
        let mut slots = Vec::new();
        for &t in trees {
            let gt = model.trees.get(t).ok_or_else(|| {
                VerifyError::Model(format!(
                    "tree index {t} out of range ({} trees)",
                    model.trees.len()
                ))
            })?;
            slots.push(Slot {
                tree: t,
                goal: gt.goal,
                goal_type: gt.goal_type,
                prior: model.prior(gt.goal, gt.goal_type),
            });
        }
        let q = Query {
            name: name.into(),
            description: description.into(),
            scenes,
            slots,
            shared: PAPER_SHARED,
            domain,
            psi,
        };
        q.validate(model)?;
        Ok(q)
    }

    /// The canonical variable of feature `f` for (scene, slot).
    pub fn var(&self, scene: usize, slot: usize, feature: usize) -> FVar {
        FVar {
            scene,
            slot: if self.shared[feature] { SHARED } else { slot },
            feature,
        }
    }

    /// Canonicalises a variable (shared features lose their slot).
    pub fn canon(&self, v: FVar) -> FVar {
        self.var(v.scene, v.slot, v.feature)
    }

    /// All canonical feature variables, in a fixed order (scene, feature, slot).
    pub fn variables(&self) -> Vec<FVar> {
        let mut out = Vec::new();
        for scene in 0..self.scenes {
            for f in 0..NUM_FEATURES {
                if self.shared[f] {
                    out.push(FVar {
                        scene,
                        slot: SHARED,
                        feature: f,
                    });
                } else {
                    for slot in 0..self.slots.len() {
                        out.push(FVar {
                            scene,
                            slot,
                            feature: f,
                        });
                    }
                }
            }
        }
        out
    }

    /// All instances in order (scene, slot).
    pub fn instances(&self) -> Vec<Inst> {
        let mut v = Vec::new();
        for scene in 0..self.scenes {
            for slot in 0..self.slots.len() {
                v.push(Inst { scene, slot });
            }
        }
        v
    }

    /// Checks the query against its model: distinct slots; finite thresholds; leaf values
    /// and priors finite and, when the proposition mentions a posterior, strictly positive
    /// (so the denominator Σ L·π is positive and the linear encoding is exact); atoms refer
    /// to existing scenes/slots; `in_correct_lane` only in `Icl` atoms.
    pub fn validate(&self, model: &GritModel) -> Result<(), VerifyError> {
        let err = |m: String| Err(VerifyError::Model(format!("query {}: {m}", self.name)));
        for (i, a) in self.slots.iter().enumerate() {
            for b in &self.slots[..i] {
                if a.goal == b.goal && a.goal_type == b.goal_type {
                    return err(format!("slot {} appears twice", a.label()));
                }
            }
        }
        let uses_p = formula_uses_p(&self.psi);
        for s in &self.slots {
            let Some(gt) = model.trees.get(s.tree) else {
                return err(format!("tree index {} out of range", s.tree));
            };
            if !s.prior.is_finite() || s.prior < 0.0 || (uses_p && s.prior <= 0.0) {
                return err(format!(
                    "prior of {} is {} (must be positive)",
                    s.label(),
                    s.prior
                ));
            }
            for (ni, n) in gt.tree.nodes.iter().enumerate() {
                if let Some(sp) = n.split {
                    if sp.feature >= NUM_FEATURES || !sp.threshold.is_finite() {
                        return err(format!(
                            "tree {} node {ni}: bad split (feature {}, threshold {})",
                            s.label(),
                            sp.feature,
                            sp.threshold
                        ));
                    }
                    let nn = gt.tree.nodes.len() as u32;
                    if sp.true_child >= nn
                        || sp.false_child >= nn
                        || sp.true_child as usize <= ni
                        || sp.false_child as usize <= ni
                    {
                        return err(format!(
                            "tree {} node {ni}: child index out of range or not after its parent",
                            s.label()
                        ));
                    }
                } else if !n.likelihood.is_finite() || n.likelihood < 0.0 || (uses_p && n.likelihood <= 0.0) {
                    return err(format!(
                        "tree {} leaf {ni}: likelihood {} (must be positive)",
                        s.label(),
                        n.likelihood
                    ));
                }
            }
        }
        let depths: Vec<usize> = self
            .slots
            .iter()
            .map(|s| model.trees[s.tree].tree.depth())
            .collect();
        let total = depths.iter().sum::<usize>().saturating_mul(self.scenes);
        if total > MAX_QUERY_DEPTH {
            let deepest = (0..self.slots.len()).max_by_key(|&i| depths[i]).unwrap_or(0);
            return err(format!(
                "its trees are {total} levels deep over its {} scene(s) and {} goal(s) (tree {} \
                 alone is {} deep), more than the {MAX_QUERY_DEPTH} the verifiers handle",
                self.scenes,
                self.slots.len(),
                self.slots[deepest].label(),
                depths[deepest]
            ));
        }
        let mut bad = None;
        visit_atoms(&self.psi, &mut |a| {
            let ok_inst = |i: &Inst| i.scene < self.scenes && i.slot < self.slots.len();
            let ok_var = |v: &FVar| {
                v.scene < self.scenes
                    && v.feature < NUM_FEATURES
                    && (v.slot < self.slots.len() || (v.slot == SHARED && self.shared[v.feature]))
            };
            let ok = match a {
                Atom::Icl(v) => ok_var(v) && v.feature == IN_CORRECT_LANE,
                Atom::FeatConst(v, _, c) => ok_var(v) && v.feature != IN_CORRECT_LANE && c.is_finite(),
                Atom::FeatFeat(x, op, y) => {
                    ok_var(x)
                        && ok_var(y)
                        && ((x.feature != IN_CORRECT_LANE && y.feature != IN_CORRECT_LANE)
                            || (x.feature == IN_CORRECT_LANE
                                && y.feature == IN_CORRECT_LANE
                                && matches!(op, Cmp::Eq | Cmp::Ne)))
                }
                Atom::Prob(x, _, y) => [x, y].iter().all(|t| match t {
                    Term::L(i) | Term::P(i) => ok_inst(i),
                    Term::Const(c) => c.is_finite(),
                }),
            };
            if !ok && bad.is_none() {
                bad = Some(format!("{a:?}"));
            }
        });
        if let Some(b) = bad {
            return err(format!(
                "atom {b} refers to a missing scene, slot or feature, or misuses in_correct_lane"
            ));
        }
        Ok(())
    }

    /// The name of a feature variable in SMT text and tables: `speed_t0`,
    /// `path_to_goal_length_t1_G2_turn_left`.
    pub fn var_name(&self, v: FVar) -> String {
        use std::fmt::Write as _;
        let v = self.canon(v);
        // Built piecewise (see `Slot::joined`).
        let mut s = String::with_capacity(48);
        s.push_str(FEATURE_NAMES[v.feature]);
        let _ = write!(s, "_t{}", v.scene);
        if v.slot != SHARED {
            s.push('_');
            s.push_str(&self.slots[v.slot].ident());
        }
        s
    }

    /// The feature row of an instance under an assignment of canonical variables.
    pub fn row(&self, a: &Assignment, inst: Inst) -> [f64; NUM_FEATURES] {
        let mut x = [0.0; NUM_FEATURES];
        for (f, xf) in x.iter_mut().enumerate() {
            *xf = a.value(self.var(inst.scene, inst.slot, f));
        }
        x
    }
}

/// Values of the canonical feature variables (`in_correct_lane` as 0.0 / 1.0).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Assignment {
    /// Variable → value; variables missing are 0.
    pub values: std::collections::BTreeMap<FVar, f64>,
}

impl Assignment {
    /// The value of a (canonical) variable; 0 when unassigned (the solver left it free).
    pub fn value(&self, v: FVar) -> f64 {
        self.values.get(&v).copied().unwrap_or(0.0)
    }
}

fn formula_uses_p(f: &Formula) -> bool {
    let mut uses = false;
    visit_atoms(f, &mut |a| {
        if let Atom::Prob(x, _, y) = a {
            if matches!(x, Term::P(_)) || matches!(y, Term::P(_)) {
                uses = true;
            }
        }
    });
    uses
}

/// Calls `f` on every atom of a formula.
pub fn visit_atoms(formula: &Formula, f: &mut dyn FnMut(&Atom)) {
    match formula {
        Formula::True | Formula::False => {}
        Formula::Atom(a) => f(a),
        Formula::Not(a) => visit_atoms(a, f),
        Formula::And(v) | Formula::Or(v) => v.iter().for_each(|x| visit_atoms(x, f)),
        Formula::Implies(a, b) => {
            visit_atoms(a, f);
            visit_atoms(b, f);
        }
    }
}

/// Exact values of likelihoods and posteriors of every instance for fixed likelihoods.
#[derive(Debug, Clone)]
pub struct ProbValues {
    /// `L` per instance, indexed `scene * slots + slot`.
    pub l: Vec<f64>,
    nslots: usize,
    priors: Vec<f64>,
}

impl ProbValues {
    /// From likelihoods per instance (`scene * slots + slot`) and the query's priors.
    pub fn new(q: &Query, l: Vec<f64>) -> Self {
        ProbValues {
            l,
            nslots: q.slots.len(),
            priors: q.slots.iter().map(|s| s.prior).collect(),
        }
    }

    /// The posterior of an instance in `f64` (for display). When every prior × likelihood
    /// of the scene is 0 in `f64` (priors or likelihoods near 1e-300, which a model file may
    /// hold) the quotient would be 0 / 0 = NaN: it is then the exact posterior rounded to
    /// `f64` (NaN only when the exact denominator is 0 too: every prior 0).
    pub fn p_f64(&self, i: Inst) -> f64 {
        let base = i.scene * self.nslots;
        let s: f64 = (0..self.nslots).map(|k| self.l[base + k] * self.priors[k]).sum();
        let p = self.l[base + i.slot] * self.priors[i.slot] / s;
        if !p.is_nan() {
            return p;
        }
        let (n, d) = self.frac(&Term::P(i));
        if d.is_zero() {
            return f64::NAN;
        }
        super::exact::ratio_to_f64(&(n / d))
    }

    /// A term as an exact fraction (numerator, denominator > 0).
    fn frac(&self, t: &Term) -> (BigRational, BigRational) {
        let r = |x: f64| ratio_of(x).unwrap_or_else(BigRational::zero);
        match *t {
            Term::Const(c) => (r(c), r(1.0)),
            Term::L(i) => (r(self.l[i.scene * self.nslots + i.slot]), r(1.0)),
            Term::P(i) => {
                let base = i.scene * self.nslots;
                let mut s = BigRational::zero();
                for k in 0..self.nslots {
                    s += r(self.l[base + k]) * r(self.priors[k]);
                }
                (r(self.l[base + i.slot]) * r(self.priors[i.slot]), s)
            }
        }
    }

    /// A term in `f64` (numerator / denominator), for the fast filter.
    fn approx(&self, t: &Term) -> f64 {
        match *t {
            Term::Const(c) => c,
            Term::L(i) => self.l[i.scene * self.nslots + i.slot],
            Term::P(i) => self.p_f64(i),
        }
    }

    /// Decides `a op b` exactly: an `f64` evaluation when the two sides differ by far more
    /// than its rounding error, otherwise exact rational arithmetic (cross-multiplied by the
    /// positive denominators).
    pub fn compare(&self, a: &Term, op: Cmp, b: &Term) -> bool {
        // Likelihoods and constants are the f64 values themselves: compared exactly as f64.
        if !matches!(a, Term::P(_)) && !matches!(b, Term::P(_)) {
            let (x, y) = (self.approx(a), self.approx(b));
            return op.holds(x.partial_cmp(&y).unwrap_or(std::cmp::Ordering::Equal));
        }
        // The same goal's posterior in two scenes with identical likelihoods: equal.
        if let (Term::P(i), Term::P(j)) = (a, b) {
            let n = self.nslots;
            if i.slot == j.slot
                && self.l[i.scene * n..(i.scene + 1) * n] == self.l[j.scene * n..(j.scene + 1) * n]
            {
                return op.holds(std::cmp::Ordering::Equal);
            }
        }
        let (x, y) = (self.approx(a), self.approx(b));
        let scale = x.abs().max(y.abs());
        if x.is_finite() && y.is_finite() && (x - y).abs() > 1e-9 * scale && scale > 1e-200 {
            return op.holds(x.partial_cmp(&y).unwrap_or(std::cmp::Ordering::Equal));
        }
        let (an, ad) = self.frac(a);
        let (bn, bd) = self.frac(b);
        op.holds((an * bd).cmp(&(bn * ad)))
    }
}

/// Evaluates a formula exactly under an assignment and likelihood values (used to replay
/// counterexamples: ¬Ψ must evaluate to true).
pub fn eval(f: &Formula, a: &Assignment, q: &Query, pv: &ProbValues) -> bool {
    match f {
        Formula::True => true,
        Formula::False => false,
        Formula::Atom(at) => eval_atom(at, a, q, pv),
        Formula::Not(x) => !eval(x, a, q, pv),
        Formula::And(v) => v.iter().all(|x| eval(x, a, q, pv)),
        Formula::Or(v) => v.iter().any(|x| eval(x, a, q, pv)),
        Formula::Implies(x, y) => !eval(x, a, q, pv) || eval(y, a, q, pv),
    }
}

fn eval_atom(at: &Atom, a: &Assignment, q: &Query, pv: &ProbValues) -> bool {
    let cmpf = |x: f64, op: Cmp, y: f64| op.holds(x.partial_cmp(&y).unwrap_or(std::cmp::Ordering::Equal));
    match at {
        Atom::Icl(v) => a.value(q.canon(*v)) > 0.5,
        Atom::FeatConst(v, op, c) => cmpf(a.value(q.canon(*v)), *op, *c),
        Atom::FeatFeat(x, op, y) => cmpf(a.value(q.canon(*x)), *op, a.value(q.canon(*y))),
        Atom::Prob(x, op, y) => pv.compare(x, *op, y),
    }
}

/// Negation normal form of `f` (negated when `neg`): only `And`, `Or`, `True`, `False` and
/// atoms (negated comparisons flip their operator; a negated `Icl` becomes `Not(Icl)`).
pub fn nnf(f: &Formula, neg: bool) -> Formula {
    match (f, neg) {
        (Formula::True, false) | (Formula::False, true) => Formula::True,
        (Formula::True, true) | (Formula::False, false) => Formula::False,
        (Formula::Atom(a), false) => Formula::Atom(a.clone()),
        (Formula::Atom(a), true) => match a {
            Atom::Icl(_) => Formula::not(Formula::Atom(a.clone())),
            Atom::FeatConst(v, op, c) => Formula::Atom(Atom::FeatConst(*v, op.negate(), *c)),
            Atom::FeatFeat(x, op, y) => Formula::Atom(Atom::FeatFeat(*x, op.negate(), *y)),
            Atom::Prob(x, op, y) => Formula::Atom(Atom::Prob(*x, op.negate(), *y)),
        },
        (Formula::Not(x), n) => nnf(x, !n),
        (Formula::And(v), false) | (Formula::Or(v), true) => {
            Formula::And(v.iter().map(|x| nnf(x, neg)).collect())
        }
        (Formula::Or(v), false) | (Formula::And(v), true) => {
            Formula::Or(v.iter().map(|x| nnf(x, neg)).collect())
        }
        (Formula::Implies(x, y), false) => Formula::Or(vec![nnf(x, true), nnf(y, false)]),
        (Formula::Implies(x, y), true) => Formula::And(vec![nnf(x, false), nnf(y, true)]),
    }
}
