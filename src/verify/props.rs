//! The paper's four proposition families and the reference's fifth, instantiated over a
//! model's trees and goal pairs, and user propositions from a file.
//!
//! Families (appendix of the paper; feature indices as [`FEATURE_NAMES`]):
//! 1. [`Family::CorrectLaneHighest`]: for an ordered pair (A, B) in a two-goal situation,
//!    `in_correct_lane[A] ∧ ¬in_correct_lane[B] ⇒ P(A) > P(B)`;
//!    [`Family::CorrectLaneBound`], its relaxed form: `in_correct_lane[A] ⇒ P(A) ≥ bound`.
//! 2. [`Family::Entropy`]: for a pair {A, B} at two time points t0, t1 with every path length
//!    shorter at t1 and all other features equal, the more probable goal at t0 is no less
//!    probable at t1.
//! 3. [`Family::LaneLikelihood`], per tree: `in_correct_lane@t0 ∧ ¬in_correct_lane@t1`, all else
//!    equal ⇒ `L@t0 ≥ L@t1`.
//! 4. [`Family::Oncoming`], per tree: stopped (`speed@t0 < 1`), no vehicle in front
//!    (`vehicle_in_front_dist = 100`, `vehicle_in_front_speed = 20`), no oncoming vehicle at t0
//!    (`oncoming_vehicle_dist = 100`) and one at 20 m at t1, all else equal ⇒ `L@t1 ≥ L@t0`.
//! 5. [`Family::Stopped`], per tree (the reference's proposition 8, not in the paper): an
//!    oncoming vehicle at 20 m and 10 m/s, stopped at t0 (`speed < 1`) and moving at t1
//!    (`speed ≥ 1`), all else equal ⇒ `L@t0 ≥ L@t1`. "Stopped" is the oncoming family's
//!    `speed < 1`; the reference's notes give no other threshold.
//!
//! # Proposition files
//!
//! One proposition per line; `#` starts a comment; blank lines are skipped:
//!
//! ```text
//! NAME: forall BINDINGS: FORMULA
//! ```
//!
//! - BINDINGS is a comma-separated list of `X = G<goal>.<type>` (for example
//!   `A = G1.straight_on`), or `G<goal>.<type>` alone (bound to the name `G<goal>`), or a bare
//!   name `X`, which ranges over every tree of the model (bare names are instantiated over all
//!   assignments of distinct goals, in model order). All bound goals take part in every time
//!   point: the posterior `P[X]` is over the bound goals.
//! - FORMULA: `not`, `and`, `or`, `=>` (right associative, weakest), parentheses, `true`,
//!   `false`, and comparisons `<`, `<=`, `>`, `>=`, `=`, `!=` between terms. Formulas nest at
//!   most [`MAX_NESTING`] levels deep.
//! - Terms: a number (decimal, parsed to the nearest `f64`, then used exactly; a number beyond
//!   the `f64` range is an error); a feature
//!   `name[X]` or `name[X@t1]` (a shared feature may also be written `name` or `name@t1`);
//!   `L[X]`, `L[X@t1]` (likelihood) and `P[X]`, `P[X@t1]` (posterior). Time points are `t0`
//!   (the default), `t1`, ... . Feature terms compare with numbers or with features; `L`/`P`
//!   terms with numbers, `L` and `P`.
//! - `in_correct_lane[X]` (or `@t`) alone is a Boolean atom; it may be compared with `=`/`!=`
//!   to another `in_correct_lane`.
//! - `unchanged(t0, t1)` or `unchanged(t0, t1, except f1 f2 ...)`: every feature of every
//!   bound goal equal between the two time points, except those listed.
//!
//! Example (the paper's first proposition for Heckstrasse):
//!
//! ```text
//! lane_g2: forall G1.straight_on, G2.turn_left: in_correct_lane[G2] and not in_correct_lane[G1] => P[G2] > P[G1]
//! ```

use super::query::{Atom, Cmp, Domain, FVar, Formula, Inst, Query, Term};
use super::VerifyError;
use crate::features::{FEATURE_NAMES, IN_CORRECT_LANE, NUM_FEATURES};
use crate::scenario::GoalType;
use crate::tree::GritModel;
use std::path::Path;

/// A proposition family of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Family {
    /// (1) correct lane for A and not for B ⇒ P(A) > P(B).
    CorrectLaneHighest,
    /// (1, relaxed) correct lane for A ⇒ P(A) ≥ bound.
    CorrectLaneBound,
    /// (2) the most probable goal does not lose probability as path lengths decrease.
    Entropy,
    /// (3) L(in correct lane) ≥ L(not), all else equal.
    LaneLikelihood,
    /// (4) stopped, nothing in front: L(oncoming at 20 m) ≥ L(no oncoming).
    Oncoming,
    /// (5, the reference's proposition 8) oncoming at 20 m and 10 m/s: L(stopped) ≥ L(moving).
    Stopped,
}

impl Family {
    /// All families in report order.
    pub const ALL: [Family; 6] = [
        Family::CorrectLaneHighest,
        Family::CorrectLaneBound,
        Family::Entropy,
        Family::LaneLikelihood,
        Family::Oncoming,
        Family::Stopped,
    ];
    /// Short identifier used in file names and reports.
    pub fn id(self) -> &'static str {
        match self {
            Family::CorrectLaneHighest => "lane_highest",
            Family::CorrectLaneBound => "lane_bound",
            Family::Entropy => "entropy",
            Family::LaneLikelihood => "lane_likelihood",
            Family::Oncoming => "oncoming",
            Family::Stopped => "stopped",
        }
    }
}

/// Options for instantiating the families.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyOptions {
    /// Domain constraints.
    pub domain: Domain,
    /// Bound of the relaxed family 1 (the paper verified 0.2).
    pub bound: f64,
    /// Two-goal situations as pairs of tree indices, of trees of two distinct goals, each
    /// situation once ([`check_pairs`]); the order within a pair does not matter: the families
    /// about one goal of the two (`lane_highest`, `lane_bound`) run both orders, `entropy` runs
    /// once, as without the option. `None` = every pair of trees with distinct goals.
    pub pairs: Option<Vec<(usize, usize)>>,
}

impl Default for FamilyOptions {
    fn default() -> Self {
        FamilyOptions {
            domain: Domain::Reference,
            bound: 0.2,
            pairs: None,
        }
    }
}

/// A query with its family (or the user proposition's name).
#[derive(Debug, Clone, PartialEq)]
pub struct Proposition {
    /// The family, or `None` for a user proposition.
    pub family: Option<Family>,
    /// Group label for counts: the family id or the user proposition's name.
    pub group: String,
    /// The query.
    pub query: Query,
}

fn icl(q_scene: usize, slot: usize) -> Formula {
    Formula::atom(Atom::Icl(FVar {
        scene: q_scene,
        slot,
        feature: IN_CORRECT_LANE,
    }))
}

// Feature indices ([`FEATURE_NAMES`] order) the per-tree families constrain.
const SPEED: usize = 2;
const FRONT_DIST: usize = 5;
const FRONT_SPEED: usize = 6;
const ONCOMING_DIST: usize = 7;
const ONCOMING_SPEED: usize = 8;

/// `feature@scene op c` for the tree in slot 0.
fn feat_const(scene: usize, feature: usize, op: Cmp, c: f64) -> Formula {
    Formula::atom(Atom::FeatConst(
        FVar {
            scene,
            slot: 0,
            feature,
        },
        op,
        c,
    ))
}

fn unchanged(slots: usize, except: &[usize]) -> Vec<Formula> {
    let mut v = Vec::new();
    for f in 0..NUM_FEATURES {
        if except.contains(&f) {
            continue;
        }
        for s in 0..slots {
            v.push(Formula::atom(Atom::FeatFeat(
                FVar {
                    scene: 0,
                    slot: s,
                    feature: f,
                },
                Cmp::Eq,
                FVar {
                    scene: 1,
                    slot: s,
                    feature: f,
                },
            )));
        }
    }
    v
}

/// Checks two-goal situations given as pairs of tree indices ([`FamilyOptions::pairs`]): each
/// index a tree of `model`, the two trees of distinct goals, and no situation given twice (in
/// either order). The message names the trees as `G<goal>.<type>`.
pub fn check_pairs(model: &GritModel, pairs: &[(usize, usize)]) -> Result<(), String> {
    let n = model.trees.len();
    let label = |t: usize| format!("G{}.{}", model.trees[t].goal, model.trees[t].goal_type);
    for (k, &(a, b)) in pairs.iter().enumerate() {
        if a >= n || b >= n {
            return Err(format!("pair ({a}, {b}): the model has {n} trees"));
        }
        if model.trees[a].goal == model.trees[b].goal {
            return Err(format!(
                "{}:{}: a two-goal situation needs trees of two different goals",
                label(a),
                label(b)
            ));
        }
        if pairs[..k]
            .iter()
            .any(|&(c, d)| (c, d) == (a, b) || (c, d) == (b, a))
        {
            return Err(format!(
                "{}:{} is given twice (the order within a pair does not matter: both orders \
                 are checked)",
                label(a),
                label(b)
            ));
        }
    }
    Ok(())
}

/// Two-goal situations as ordered pairs: both orders of each given pair, or all ordered pairs
/// of trees with distinct goals.
pub fn goal_pairs(model: &GritModel, opts: &FamilyOptions) -> Vec<(usize, usize)> {
    match &opts.pairs {
        Some(p) => p.iter().flat_map(|&(a, b)| [(a, b), (b, a)]).collect(),
        None => {
            let n = model.trees.len();
            let mut v = Vec::new();
            for a in 0..n {
                for b in 0..n {
                    if a != b && model.trees[a].goal != model.trees[b].goal {
                        v.push((a, b));
                    }
                }
            }
            v
        }
    }
}

fn tree_label(model: &GritModel, t: usize) -> String {
    format!("G{}_{}", model.trees[t].goal, model.trees[t].goal_type)
}

/// Instantiates one family over a model.
pub fn family_queries(
    model: &GritModel,
    fam: Family,
    opts: &FamilyOptions,
) -> Result<Vec<Proposition>, VerifyError> {
    if let Some(pairs) = &opts.pairs {
        check_pairs(model, pairs).map_err(VerifyError::Model)?;
    }
    let mut out = Vec::new();
    let p = |scene, slot| Term::P(Inst { scene, slot });
    let l = |scene, slot| Term::L(Inst { scene, slot });
    let pr = |a: Term, op, b: Term| Formula::atom(Atom::Prob(a, op, b));
    match fam {
        Family::CorrectLaneHighest | Family::CorrectLaneBound => {
            for (a, b) in goal_pairs(model, opts) {
                let (la, lb) = (tree_label(model, a), tree_label(model, b));
                let (psi, desc) = if fam == Family::CorrectLaneHighest {
                    (
                        Formula::implies(
                            Formula::And(vec![icl(0, 0), Formula::not(icl(0, 1))]),
                            pr(p(0, 0), Cmp::Gt, p(0, 1)),
                        ),
                        format!("in correct lane for {la} and not for {lb} => P({la}) > P({lb})"),
                    )
                } else {
                    (
                        Formula::implies(icl(0, 0), pr(p(0, 0), Cmp::Ge, Term::Const(opts.bound))),
                        format!(
                            "in correct lane for {la} (goals {la}, {lb}) => P({la}) >= {}",
                            opts.bound
                        ),
                    )
                };
                let name = format!("{}-{la}-vs-{lb}", fam.id());
                out.push(Proposition {
                    family: Some(fam),
                    group: fam.id().into(),
                    query: Query::new(model, name, desc, 1, &[a, b], opts.domain, psi)?,
                });
            }
        }
        Family::Entropy => {
            for (a, b) in goal_pairs(model, opts) {
                // Symmetric in the two goals: once per situation.
                if a > b {
                    continue;
                }
                let (la, lb) = (tree_label(model, a), tree_label(model, b));
                let mut prem = unchanged(2, &[0]);
                for s in 0..2 {
                    prem.push(Formula::atom(Atom::FeatFeat(
                        FVar {
                            scene: 0,
                            slot: s,
                            feature: 0,
                        },
                        Cmp::Gt,
                        FVar {
                            scene: 1,
                            slot: s,
                            feature: 0,
                        },
                    )));
                }
                let concl = Formula::And(vec![
                    Formula::implies(pr(p(0, 0), Cmp::Lt, p(0, 1)), pr(p(1, 1), Cmp::Ge, p(0, 1))),
                    Formula::implies(pr(p(0, 0), Cmp::Gt, p(0, 1)), pr(p(1, 0), Cmp::Ge, p(0, 0))),
                ]);
                let psi = Formula::implies(Formula::And(prem), concl);
                let desc = format!(
                    "goals {la}, {lb}: path lengths shorter at t1, all else equal => the more probable goal at t0 is not less probable at t1"
                );
                out.push(Proposition {
                    family: Some(fam),
                    group: fam.id().into(),
                    query: Query::new(
                        model,
                        format!("{}-{la}-{lb}", fam.id()),
                        desc,
                        2,
                        &[a, b],
                        opts.domain,
                        psi,
                    )?,
                });
            }
        }
        Family::LaneLikelihood | Family::Oncoming | Family::Stopped => {
            // One tree at two time points t0, t1 (scenes 0 and 1), all else equal but what
            // the family varies.
            let fc = feat_const;
            for t in 0..model.trees.len() {
                let lt = tree_label(model, t);
                let (prem, psi, desc) = match fam {
                    Family::LaneLikelihood => {
                        let mut prem = unchanged(1, &[IN_CORRECT_LANE]);
                        prem.push(icl(0, 0));
                        prem.push(Formula::not(icl(1, 0)));
                        (
                            prem,
                            pr(l(0, 0), Cmp::Ge, l(1, 0)),
                            format!(
                                "{lt}: in correct lane at t0, not at t1, all else equal => L(t0) >= L(t1)"
                            ),
                        )
                    }
                    Family::Oncoming => {
                        let mut prem = unchanged(1, &[ONCOMING_DIST]);
                        prem.push(fc(0, SPEED, Cmp::Lt, 1.0));
                        prem.push(fc(0, FRONT_SPEED, Cmp::Eq, crate::features::DEFAULT_SPEED));
                        prem.push(fc(0, FRONT_DIST, Cmp::Eq, crate::features::DEFAULT_DIST));
                        prem.push(fc(0, ONCOMING_DIST, Cmp::Eq, crate::features::DEFAULT_DIST));
                        prem.push(fc(1, ONCOMING_DIST, Cmp::Eq, 20.0));
                        (
                            prem,
                            pr(l(1, 0), Cmp::Ge, l(0, 0)),
                            format!(
                                "{lt}: stopped (speed < 1), no vehicle in front (100 m, 20 m/s), oncoming at 20 m at t1 instead of none (100 m) at t0, all else equal => L(t1) >= L(t0)"
                            ),
                        )
                    }
                    _ => {
                        let mut prem = unchanged(1, &[SPEED]);
                        prem.push(fc(0, SPEED, Cmp::Lt, 1.0));
                        prem.push(fc(1, SPEED, Cmp::Ge, 1.0));
                        prem.push(fc(0, ONCOMING_DIST, Cmp::Eq, 20.0));
                        prem.push(fc(0, ONCOMING_SPEED, Cmp::Eq, 10.0));
                        (
                            prem,
                            pr(l(0, 0), Cmp::Ge, l(1, 0)),
                            format!(
                                "{lt}: oncoming vehicle at 20 m and 10 m/s, stopped (speed < 1) at t0 and moving (speed >= 1) at t1, all else equal => L(t0) >= L(t1)"
                            ),
                        )
                    }
                };
                out.push(Proposition {
                    family: Some(fam),
                    group: fam.id().into(),
                    query: Query::new(
                        model,
                        format!("{}-{lt}", fam.id()),
                        desc,
                        2,
                        &[t],
                        opts.domain,
                        Formula::implies(Formula::And(prem), psi),
                    )?,
                });
            }
        }
    }
    Ok(out)
}

/// All families over a model, in [`Family::ALL`] order.
pub fn all_families(model: &GritModel, opts: &FamilyOptions) -> Result<Vec<Proposition>, VerifyError> {
    let mut v = Vec::new();
    for f in Family::ALL {
        v.extend(family_queries(model, f, opts)?);
    }
    Ok(v)
}

// ---------------------------------------------------------------------------------------
// Proposition files.

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    Num(f64),
    Op(&'static str),
}

fn lex(s: &str) -> Result<Vec<Tok>, String> {
    let c: Vec<char> = s.chars().collect();
    let mut i = 0;
    let mut out = Vec::new();
    while i < c.len() {
        let ch = c[i];
        if ch.is_whitespace() {
            i += 1;
        } else if ch.is_ascii_alphabetic() || ch == '_' {
            let st = i;
            while i < c.len() && (c[i].is_ascii_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push(Tok::Ident(c[st..i].iter().collect()));
        } else if ch.is_ascii_digit()
            || (ch == '-' && c.get(i + 1).is_some_and(|d| d.is_ascii_digit() || *d == '.'))
            || ch == '.' && c.get(i + 1).is_some_and(|d| d.is_ascii_digit())
        {
            let st = i;
            i += 1;
            while i < c.len()
                && (c[i].is_ascii_digit()
                    || c[i] == '.'
                    || c[i] == 'e'
                    || c[i] == 'E'
                    || ((c[i] == '-' || c[i] == '+') && matches!(c[i - 1], 'e' | 'E')))
            {
                i += 1;
            }
            let t: String = c[st..i].iter().collect();
            let v: f64 = t.parse().map_err(|_| format!("bad number '{t}'"))?;
            if !v.is_finite() {
                return Err(format!("number {t} is out of range (beyond ±{:e})", f64::MAX));
            }
            out.push(Tok::Num(v));
        } else {
            let two: String = c[i..(i + 2).min(c.len())].iter().collect();
            let op = match two.as_str() {
                "=>" => Some("=>"),
                "<=" => Some("<="),
                ">=" => Some(">="),
                "!=" => Some("!="),
                _ => None,
            };
            if let Some(op) = op {
                out.push(Tok::Op(op));
                i += 2;
                continue;
            }
            let op = match ch {
                '(' => "(",
                ')' => ")",
                '[' => "[",
                ']' => "]",
                ',' => ",",
                ':' => ":",
                '<' => "<",
                '>' => ">",
                '=' => "=",
                '@' => "@",
                '.' => ".",
                _ => {
                    return Err(format!(
                        "unexpected character '{}'",
                        crate::util::escape_unprintable(&ch.to_string())
                    ))
                }
            };
            out.push(Tok::Op(op));
            i += 1;
        }
    }
    Ok(out)
}

/// A binding of a proposition file: a name and either a fixed (goal, type) or any tree.
#[derive(Debug, Clone, PartialEq)]
struct Binding {
    name: String,
    fixed: Option<(usize, GoalType)>,
}

/// A parsed proposition before instantiation (goals as binding indices).
#[derive(Debug, Clone, PartialEq)]
pub struct UserProp {
    /// The proposition's name.
    pub name: String,
    /// 1-based line in its file.
    pub line: usize,
    bindings: Vec<Binding>,
    formula: Formula,
    scenes: usize,
}

/// The deepest nesting a proposition may have: parentheses, `not` and the right operands of
/// `=>` each count one level. The parser and every later pass over a formula (instantiation,
/// normal forms, the SMT encoder, the native verifier, evaluation of counterexamples) recurse
/// once per level, so the limit keeps them far from the end of any thread's stack.
pub const MAX_NESTING: usize = 200;

// The lexer and parser helpers return messages; `parse_props` makes them `VerifyError::Syntax`
// with the file and line.
struct Parser<'a> {
    t: &'a [Tok],
    i: usize,
    bindings: &'a [Binding],
    scenes: usize,
    /// Current nesting depth (see [`MAX_NESTING`]).
    depth: usize,
}

#[derive(Debug, Clone, Copy)]
enum PTerm {
    Feat(FVar),
    Prob(Term),
    Num(f64),
}

impl<'a> Parser<'a> {
    fn peek(&self) -> Option<&Tok> {
        self.t.get(self.i)
    }
    fn eat_op(&mut self, op: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Op(o)) if *o == op) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn expect_op(&mut self, op: &str) -> Result<(), String> {
        if self.eat_op(op) {
            Ok(())
        } else {
            Err(format!("expected '{op}', found {}", self.show()))
        }
    }
    fn eat_kw(&mut self, kw: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Ident(s)) if s == kw) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn show(&self) -> String {
        match self.peek() {
            None => "end of line".into(),
            Some(Tok::Ident(s)) => format!("'{s}'"),
            Some(Tok::Num(n)) => format!("'{n}'"),
            Some(Tok::Op(o)) => format!("'{o}'"),
        }
    }
    fn ident(&mut self) -> Result<String, String> {
        match self.peek() {
            Some(Tok::Ident(s)) => {
                let s = s.clone();
                self.i += 1;
                Ok(s)
            }
            _ => Err(format!("expected a name, found {}", self.show())),
        }
    }
    fn scene_name(&mut self) -> Result<usize, String> {
        let s = self.ident()?;
        let n = s
            .strip_prefix('t')
            .and_then(|d| d.parse::<usize>().ok())
            .filter(|n| *n < 16)
            .ok_or_else(|| format!("bad time point '{s}' (expected t0 ... t15)"))?;
        self.scenes = self.scenes.max(n + 1);
        Ok(n)
    }
    /// `X` or `X@t1` inside brackets.
    fn inst(&mut self) -> Result<Inst, String> {
        let name = self.ident()?;
        let slot = self
            .bindings
            .iter()
            .position(|b| b.name == name)
            .ok_or_else(|| format!("unknown goal name '{name}' (not bound by forall)"))?;
        let scene = if self.eat_op("@") { self.scene_name()? } else { 0 };
        Ok(Inst { scene, slot })
    }
    /// Enters one nesting level: an error past [`MAX_NESTING`].
    fn enter(&mut self) -> Result<(), String> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(format!(
                "the formula nests deeper than {MAX_NESTING} levels (parentheses, 'not' and '=>' at {})",
                self.show()
            ));
        }
        Ok(())
    }
    fn implies(&mut self) -> Result<Formula, String> {
        self.enter()?;
        let a = self.or()?;
        let f = if self.eat_op("=>") {
            let b = self.implies()?;
            Formula::implies(a, b)
        } else {
            a
        };
        self.depth -= 1;
        Ok(f)
    }
    fn or(&mut self) -> Result<Formula, String> {
        let mut v = vec![self.and()?];
        while self.eat_kw("or") {
            v.push(self.and()?);
        }
        Ok(if v.len() == 1 { v.remove(0) } else { Formula::Or(v) })
    }
    fn and(&mut self) -> Result<Formula, String> {
        let mut v = vec![self.unary()?];
        while self.eat_kw("and") {
            v.push(self.unary()?);
        }
        Ok(if v.len() == 1 {
            v.remove(0)
        } else {
            Formula::And(v)
        })
    }
    fn unary(&mut self) -> Result<Formula, String> {
        if self.eat_kw("not") {
            self.enter()?;
            let f = Formula::not(self.unary()?);
            self.depth -= 1;
            return Ok(f);
        }
        if self.eat_kw("true") {
            return Ok(Formula::True);
        }
        if self.eat_kw("false") {
            return Ok(Formula::False);
        }
        if self.eat_op("(") {
            let f = self.implies()?;
            self.expect_op(")")?;
            return Ok(f);
        }
        if self.eat_kw("unchanged") {
            return self.unchanged();
        }
        // A comparison, or a bare in_correct_lane atom.
        let start = self.i;
        let lhs = self.term()?;
        let op = match self.peek() {
            Some(Tok::Op(o)) if ["<", "<=", ">", ">=", "=", "!="].contains(o) => {
                let o = *o;
                self.i += 1;
                Some(match o {
                    "<" => Cmp::Lt,
                    "<=" => Cmp::Le,
                    ">" => Cmp::Gt,
                    ">=" => Cmp::Ge,
                    "=" => Cmp::Eq,
                    _ => Cmp::Ne,
                })
            }
            _ => None,
        };
        let Some(op) = op else {
            return match lhs {
                PTerm::Feat(v) if v.feature == IN_CORRECT_LANE => Ok(Formula::atom(Atom::Icl(v))),
                _ => {
                    self.i = start;
                    Err(format!(
                        "expected a comparison or in_correct_lane[...] at {}",
                        self.show()
                    ))
                }
            };
        };
        let rhs = self.term()?;
        let icl = |t: &PTerm| matches!(t, PTerm::Feat(v) if v.feature == IN_CORRECT_LANE);
        match (lhs, rhs) {
            (PTerm::Feat(a), PTerm::Feat(b)) => {
                if icl(&lhs) != icl(&rhs) || (icl(&lhs) && !matches!(op, Cmp::Eq | Cmp::Ne)) {
                    return Err("in_correct_lane compares only with = or != to in_correct_lane".into());
                }
                Ok(Formula::atom(Atom::FeatFeat(a, op, b)))
            }
            (PTerm::Feat(a), PTerm::Num(c)) | (PTerm::Num(c), PTerm::Feat(a)) => {
                if a.feature == IN_CORRECT_LANE {
                    return Err(
                        "in_correct_lane is Boolean: write in_correct_lane[X] or not in_correct_lane[X]"
                            .into(),
                    );
                }
                let op = if matches!(lhs, PTerm::Num(_)) {
                    op.flip()
                } else {
                    op
                };
                Ok(Formula::atom(Atom::FeatConst(a, op, c)))
            }
            (PTerm::Prob(a), PTerm::Prob(b)) => Ok(Formula::atom(Atom::Prob(a, op, b))),
            (PTerm::Prob(a), PTerm::Num(c)) => Ok(Formula::atom(Atom::Prob(a, op, Term::Const(c)))),
            (PTerm::Num(c), PTerm::Prob(b)) => Ok(Formula::atom(Atom::Prob(Term::Const(c), op, b))),
            (PTerm::Num(_), PTerm::Num(_)) => Err("a comparison needs a feature, L or P term".into()),
            _ => Err(
                "features compare only with features and numbers; L and P only with L, P and numbers".into(),
            ),
        }
    }
    /// A term.
    fn term(&mut self) -> Result<PTerm, String> {
        match self.peek().cloned() {
            Some(Tok::Num(n)) => {
                self.i += 1;
                Ok(PTerm::Num(n))
            }
            Some(Tok::Ident(name)) => {
                self.i += 1;
                if name == "L" || name == "P" {
                    self.expect_op("[")?;
                    let inst = self.inst()?;
                    self.expect_op("]")?;
                    return Ok(PTerm::Prob(if name == "L" {
                        Term::L(inst)
                    } else {
                        Term::P(inst)
                    }));
                }
                let f = FEATURE_NAMES
                    .iter()
                    .position(|n| *n == name)
                    .ok_or_else(|| format!("unknown feature or term '{name}'"))?;
                if self.eat_op("[") {
                    let inst = self.inst()?;
                    self.expect_op("]")?;
                    Ok(PTerm::Feat(FVar {
                        scene: inst.scene,
                        slot: inst.slot,
                        feature: f,
                    }))
                } else {
                    if !super::query::PAPER_SHARED[f] {
                        return Err(format!("feature '{name}' is per goal: write {name}[X]"));
                    }
                    let scene = if self.eat_op("@") { self.scene_name()? } else { 0 };
                    Ok(PTerm::Feat(FVar {
                        scene,
                        slot: 0,
                        feature: f,
                    }))
                }
            }
            _ => Err(format!("expected a term, found {}", self.show())),
        }
    }
    fn unchanged(&mut self) -> Result<Formula, String> {
        self.expect_op("(")?;
        let a = self.scene_name()?;
        self.expect_op(",")?;
        let b = self.scene_name()?;
        let mut except = Vec::new();
        if self.eat_op(",") {
            if !self.eat_kw("except") {
                return Err(format!("expected 'except', found {}", self.show()));
            }
            while let Some(Tok::Ident(n)) = self.peek().cloned() {
                let f = FEATURE_NAMES
                    .iter()
                    .position(|x| *x == n)
                    .ok_or_else(|| format!("unknown feature '{n}'"))?;
                except.push(f);
                self.i += 1;
                self.eat_op(",");
            }
        }
        self.expect_op(")")?;
        let mut v = Vec::new();
        for f in 0..NUM_FEATURES {
            if except.contains(&f) {
                continue;
            }
            for s in 0..self.bindings.len() {
                v.push(Formula::atom(Atom::FeatFeat(
                    FVar {
                        scene: a,
                        slot: s,
                        feature: f,
                    },
                    Cmp::Eq,
                    FVar {
                        scene: b,
                        slot: s,
                        feature: f,
                    },
                )));
            }
        }
        Ok(Formula::And(v))
    }
}

fn parse_goal_ref(p: &mut Parser) -> Result<(usize, GoalType), String> {
    let g = p.ident()?;
    let goal = g
        .strip_prefix('G')
        .and_then(|d| d.parse::<usize>().ok())
        .ok_or_else(|| format!("bad goal '{g}' (expected G<index>)"))?;
    p.expect_op(".")?;
    let ty = p.ident()?;
    let ty: GoalType = ty.parse()?;
    Ok((goal, ty))
}

fn parse_line(line: &str, lineno: usize) -> Result<UserProp, String> {
    let toks = lex(line)?;
    let mut p = Parser {
        t: &toks,
        i: 0,
        bindings: &[],
        scenes: 1,
        depth: 0,
    };
    let name = p.ident()?;
    p.expect_op(":")?;
    if !p.eat_kw("forall") {
        return Err(format!("expected 'forall', found {}", p.show()));
    }
    let mut bindings = Vec::new();
    loop {
        let first = p.ident()?;
        let b = if p.eat_op("=") {
            let fixed = parse_goal_ref(&mut p)?;
            Binding {
                name: first,
                fixed: Some(fixed),
            }
        } else if p.eat_op(".") {
            p.i -= 2;
            let fixed = parse_goal_ref(&mut p)?;
            Binding {
                name: first,
                fixed: Some(fixed),
            }
        } else {
            Binding {
                name: first,
                fixed: None,
            }
        };
        if bindings.iter().any(|x: &Binding| x.name == b.name) {
            return Err(format!("goal name '{}' bound twice", b.name));
        }
        if let Some(x) = bindings.iter().find(|x| b.fixed.is_some() && x.fixed == b.fixed) {
            let (g, ty) = b.fixed.expect("checked");
            return Err(format!(
                "'{}' and '{}' both bind G{g}.{ty}: a tree is one goal of a scene (bind it once)",
                x.name, b.name
            ));
        }
        bindings.push(b);
        if !p.eat_op(",") {
            break;
        }
    }
    p.expect_op(":")?;
    let mut fp = Parser {
        t: &toks,
        i: p.i,
        bindings: &bindings,
        scenes: 1,
        depth: 0,
    };
    let formula = fp.implies()?;
    if fp.i != toks.len() {
        return Err(format!("unexpected {} after the formula", fp.show()));
    }
    let scenes = fp.scenes;
    Ok(UserProp {
        name,
        line: lineno,
        bindings,
        formula,
        scenes,
    })
}

/// Parses a proposition file's text (`path` for error messages); a leading byte order mark
/// is skipped.
pub fn parse_props(path: &Path, text: &str) -> Result<Vec<UserProp>, VerifyError> {
    let mut out: Vec<UserProp> = Vec::new();
    for (i, raw) in crate::util::strip_bom(text).lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let p = parse_line(line, i + 1).map_err(|message| VerifyError::Syntax {
            path: path.to_path_buf(),
            line: i + 1,
            message,
        })?;
        if out.iter().any(|o| o.name == p.name) {
            return Err(VerifyError::Syntax {
                path: path.to_path_buf(),
                line: i + 1,
                message: format!("proposition '{}' defined twice", p.name),
            });
        }
        out.push(p);
    }
    Ok(out)
}

/// Reads and parses a proposition file.
pub fn load_props(path: &Path) -> Result<Vec<UserProp>, VerifyError> {
    let text =
        std::fs::read_to_string(path).map_err(|e| VerifyError::Io(crate::util::IoError::new(path, e)))?;
    parse_props(path, &text)
}

/// Instantiates a user proposition over a model: fixed bindings must name a tree of the model
/// (else an error naming the file line); bare names range over all trees with distinct goals.
pub fn instantiate(
    model: &GritModel,
    path: &Path,
    up: &UserProp,
    domain: Domain,
) -> Result<Vec<Proposition>, VerifyError> {
    let mut choices: Vec<Vec<usize>> = Vec::new();
    for b in &up.bindings {
        match b.fixed {
            Some((g, ty)) => {
                let t = model
                    .trees
                    .iter()
                    .position(|t| t.goal == g && t.goal_type == ty)
                    .ok_or_else(|| VerifyError::Syntax {
                        path: path.to_path_buf(),
                        line: up.line,
                        message: format!("the model has no tree for G{g} {ty}"),
                    })?;
                choices.push(vec![t]);
            }
            None => choices.push((0..model.trees.len()).collect()),
        }
    }
    let mut out = Vec::new();
    // The assignments in lexicographic order (the last binding varies fastest), each binding
    // given a tree in turn; unless every binding is fixed, a tree whose goal an earlier binding
    // already has is skipped with everything after it (the instances have distinct goals), so
    // the search costs what it finds, not (trees)^(bindings).
    let all_fixed = up.bindings.iter().all(|b| b.fixed.is_some());
    let n = choices.len();
    let goal_at = |k: usize, idx: &[usize]| model.trees[choices[k][idx[k]]].goal;
    let mut idx = vec![0usize; n];
    let mut k = 0;
    loop {
        if k < n {
            if idx[k] == choices[k].len() {
                // Binding k has no tree left: back to the binding before it.
                if k == 0 {
                    break;
                }
                idx[k] = 0;
                k -= 1;
                idx[k] += 1;
            } else if !all_fixed && (0..k).any(|j| goal_at(j, &idx) == goal_at(k, &idx)) {
                idx[k] += 1;
            } else {
                k += 1;
            }
            continue;
        }
        // Every binding has a tree: one instance.
        let trees: Vec<usize> = idx.iter().zip(&choices).map(|(i, c)| c[*i]).collect();
        let labels: Vec<String> = trees.iter().map(|t| tree_label(model, *t)).collect();
        let name = format!("{}-{}", up.name, labels.join("-"));
        let desc = format!("{} (line {}) with {}", up.name, up.line, labels.join(", "));
        let q =
            Query::new(model, name, desc, up.scenes, &trees, domain, up.formula.clone()).map_err(|e| {
                VerifyError::Syntax {
                    path: path.to_path_buf(),
                    line: up.line,
                    message: e.to_string(),
                }
            })?;
        out.push(Proposition {
            family: None,
            group: up.name.clone(),
            query: q,
        });
        // The next assignment: the last binding's next tree.
        if n == 0 {
            break;
        }
        k = n - 1;
        idx[k] += 1;
    }
    if out.is_empty() {
        // Bare names and fixed bindings together: every goal in an instance distinct. None
        // exists when two fixed bindings share a goal, or when the bare names outnumber the
        // goals the fixed ones leave.
        let fixed: Vec<(&str, usize)> = up
            .bindings
            .iter()
            .filter_map(|b| b.fixed.map(|(g, _)| (b.name.as_str(), g)))
            .collect();
        let message = match fixed
            .iter()
            .enumerate()
            .find_map(|(i, a)| fixed[..i].iter().find(|b| b.1 == a.1).map(|b| (b, a)))
        {
            Some((a, b)) => format!(
                "{}: no instance: {} and {} are both trees of G{}, and the bare names need goals \
                 distinct from every bound one",
                up.name, a.0, b.0, a.1
            ),
            None => {
                let goals: std::collections::BTreeSet<usize> = model.trees.iter().map(|t| t.goal).collect();
                let free = goals.len().saturating_sub(fixed.len());
                let bare = up.bindings.len() - fixed.len();
                format!(
                    "{}: no instance: its {bare} bare name{} need{} {bare} distinct goal{}, and \
                     the model has {free} goal{} besides the bound ones",
                    up.name,
                    if bare == 1 { "" } else { "s" },
                    if bare == 1 { "s" } else { "" },
                    if bare == 1 { "" } else { "s" },
                    if free == 1 { "" } else { "s" }
                )
            }
        };
        return Err(VerifyError::Syntax {
            path: path.to_path_buf(),
            line: up.line,
            message,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn family_feature_indices_name_their_features() {
        assert_eq!(FEATURE_NAMES[SPEED], "speed");
        assert_eq!(FEATURE_NAMES[FRONT_DIST], "vehicle_in_front_dist");
        assert_eq!(FEATURE_NAMES[FRONT_SPEED], "vehicle_in_front_speed");
        assert_eq!(FEATURE_NAMES[ONCOMING_DIST], "oncoming_vehicle_dist");
        assert_eq!(FEATURE_NAMES[ONCOMING_SPEED], "oncoming_vehicle_speed");
    }
}
