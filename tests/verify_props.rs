//! Verification on hand-built trees with known answers, with Z3 and the native verifier.

#[path = "data/verify/support.rs"]
mod support;

use grit_sumo::scenario::GoalType::{StraightOn, TurnLeft, TurnRight};
use grit_sumo::tree::GritModel;
use grit_sumo::verify::native::NativeBackend;
use grit_sumo::verify::z3::Z3Backend;
use grit_sumo::verify::{
    check_agreement, counts, family_queries, run, Backend, Domain, Encoding, Family, FamilyOptions,
    Proposition, Status,
};
use std::time::Duration;
use support::*;

const ICL: usize = 1;
const SPEED: usize = 2;
const ANGLE: usize = 4;
const ONC: usize = 7;

fn z3() -> Z3Backend {
    Z3Backend::new(Encoding::Ranked, Duration::from_secs(20))
        .expect("z3 available (provisioned into the cache)")
}

/// Runs both backends (z3 with each encoding), asserts agreement and that every
/// counterexample replays; returns the native verdict statuses.
fn decide_all(m: &GritModel, props: &[Proposition]) -> Vec<bool> {
    let native = run(m, props, &mut NativeBackend).unwrap();
    let zl = run(m, props, &mut z3()).unwrap();
    let mut zlin_b = Z3Backend::new(Encoding::Linear, Duration::from_secs(20)).unwrap();
    let zlin = run(m, props, &mut zlin_b).unwrap();
    let mut znl_b = Z3Backend::new(Encoding::Nonlinear, Duration::from_secs(20)).unwrap();
    let znl = run(m, props, &mut znl_b).unwrap();
    check_agreement(&native, &zl).unwrap();
    check_agreement(&native, &zlin).unwrap();
    check_agreement(&native, &znl).unwrap();
    for v in native.iter().chain(&zl).chain(&zlin).chain(&znl) {
        assert!(
            !matches!(v.status, Status::Unknown(_)),
            "{}: {:?}",
            v.name,
            v.status
        );
        if let Status::Violated(c) = &v.status {
            assert!(
                c.replay_ok,
                "counterexample of {} does not replay:\n{}",
                v.name,
                c.table(v.multi_scene)
            );
        }
    }
    native
        .iter()
        .map(|v| matches!(v.status, Status::Verified))
        .collect()
}

/// G0 straight_on and G1 turn_left: the lane decides, angle matters only a little.
fn lane_model(strong: bool) -> GritModel {
    let so = split(ICL, 0.5, split(ANGLE, 0.05, leaf(0.25), leaf(0.875)), leaf(0.1));
    let tl = if strong {
        split(ICL, 0.5, leaf(0.75), split(ANGLE, 0.05, leaf(0.4), leaf(0.05)))
    } else {
        split(ICL, 0.5, leaf(0.9), split(ANGLE, 0.05, leaf(0.95), leaf(0.05)))
    };
    model(&[(0, StraightOn, 0.5, so), (1, TurnLeft, 0.5, tl)])
}

#[test]
fn family1_correct_lane_highest_known_answers() {
    // In the straight lane (G0): L0 ∈ {0.25, 0.875}; not in G1's lane: L1 ∈ {0.4, 0.05} (strong)
    // or {0.95, 0.05}. With equal priors, P(G0) > P(G1) ⇔ L0 > L1. Strong: 0.25 < 0.4 at an
    // angle above 0.05 → violated; the other way round (G1 lane, not G0): 0.9 > 0.1 → verified.
    let m = lane_model(true);
    let props = family_queries(&m, Family::CorrectLaneHighest, &FamilyOptions::default()).unwrap();
    assert_eq!(props.len(), 2);
    let v = decide_all(&m, &props);
    assert_eq!(
        v,
        vec![false, true],
        "G0 vs G1 violated (angle), G1 vs G0 verified"
    );
    // The counterexample has the angle above 0.05 and the posterior ordering reversed.
    let native = run(&m, &props[..1], &mut NativeBackend).unwrap();
    let Status::Violated(c) = &native[0].status else {
        panic!()
    };
    assert!(c.columns[0].features[ANGLE] > 0.05);
    assert!(c.columns[0].probability <= c.columns[1].probability);
    assert_eq!(c.columns[0].features[ICL], 1.0);
    assert_eq!(c.columns[1].features[ICL], 0.0);
}

#[test]
fn family1_relaxed_bound() {
    let m = lane_model(true);
    // In G0's lane: worst case L0 = 0.25 vs L1 = 0.75 (G1's lane too in the reference domain):
    // P0 = 0.25 exactly (dyadic values). Bound 0.25 holds, the next f64 above fails.
    let above = f64::from_bits(0.25f64.to_bits() + 1);
    for (bound, expect) in [(0.2, true), (0.25, true), (above, false), (0.3, false)] {
        let opts = FamilyOptions {
            bound,
            pairs: Some(vec![(0, 1)]),
            ..Default::default()
        };
        // Both orders of the pair: the bound on P(G0) first, then on P(G1).
        let props = family_queries(&m, Family::CorrectLaneBound, &opts).unwrap();
        assert_eq!(props.len(), 2);
        assert_eq!(decide_all(&m, &props[..1]), vec![expect], "bound {bound}");
    }
}

#[test]
fn family3_lane_likelihood_and_strictness() {
    // L(in lane) = 0.7 ≥ L(not) unless speed ≤ 2, where not-in-lane gives 0.8.
    let bad = split(ICL, 0.5, leaf(0.7), split(SPEED, 2.0, leaf(0.6), leaf(0.8)));
    let good = split(ICL, 0.5, leaf(0.7), split(SPEED, 2.0, leaf(0.6), leaf(0.7)));
    let m = model(&[(0, TurnLeft, 0.5, bad), (1, StraightOn, 0.5, good)]);
    let props = family_queries(&m, Family::LaneLikelihood, &FamilyOptions::default()).unwrap();
    assert_eq!(decide_all(&m, &props), vec![false, true]);
    let native = run(&m, &props[..1], &mut NativeBackend).unwrap();
    let Status::Violated(c) = &native[0].status else {
        panic!()
    };
    assert!(
        c.columns[1].features[SPEED] <= 2.0,
        "the violation needs speed ≤ 2"
    );
}

#[test]
fn family4_oncoming_and_domain() {
    // Oncoming at 20 m gives a lower likelihood only when speed < −5: the reference domain
    // (no constraints) finds that spurious counterexample, the physical domain verifies.
    let t = split(ONC, 50.0, leaf(0.4), split(SPEED, -5.0, leaf(0.6), leaf(0.2)));
    let t2 = split(ONC, 50.0, leaf(0.4), split(SPEED, 0.5, leaf(0.3), leaf(0.6)));
    let m = model(&[(0, TurnLeft, 0.5, t), (1, TurnRight, 0.5, t2)]);
    let reference = family_queries(&m, Family::Oncoming, &FamilyOptions::default()).unwrap();
    // Tree 1: stopped (< 1) but above 0.5 → L = 0.3 < 0.4 violated.
    assert_eq!(decide_all(&m, &reference), vec![false, false]);
    let phys = FamilyOptions {
        domain: Domain::Physical,
        ..Default::default()
    };
    let physical = family_queries(&m, Family::Oncoming, &phys).unwrap();
    assert_eq!(decide_all(&m, &physical), vec![true, false]);
    let c = counts(&run(&m, &physical, &mut NativeBackend).unwrap());
    assert_eq!(c, vec![("oncoming".to_string(), 1, 2)]);
}

#[test]
fn family5_stopped_known_answers() {
    // The reference's proposition 8: oncoming at 20 m and 10 m/s, L(stopped) ≥ L(moving).
    // (`split(f, t, above, at_most)`.) A: stopped (speed ≤ 1) 0.8, faster 0.3 → verified.
    // B: stopped 0.2, above 3 m/s 0.6 → violated. C: the speed matters only with no oncoming
    // vehicle within 50 m → verified.
    let a = split(ONC, 50.0, leaf(0.5), split(SPEED, 1.0, leaf(0.3), leaf(0.8)));
    let b = split(ONC, 50.0, leaf(0.5), split(SPEED, 3.0, leaf(0.6), leaf(0.2)));
    let c = split(ONC, 50.0, split(SPEED, 1.0, leaf(0.1), leaf(0.9)), leaf(0.5));
    let m = model(&[
        (0, StraightOn, 0.4, a),
        (1, TurnLeft, 0.3, b),
        (2, TurnRight, 0.3, c),
    ]);
    let props = family_queries(&m, Family::Stopped, &FamilyOptions::default()).unwrap();
    assert_eq!(props.len(), 3);
    assert_eq!(decide_all(&m, &props), vec![true, false, true]);
    let native = run(&m, &props[1..2], &mut NativeBackend).unwrap();
    let Status::Violated(cx) = &native[0].status else {
        panic!("expected a counterexample")
    };
    // Stopped at t0, above 3 m/s at t1, the oncoming vehicle at 20 m, 10 m/s in both.
    let (t0, t1) = (&cx.columns[0].features, &cx.columns[1].features);
    assert!(t0[SPEED] < 1.0 && t1[SPEED] > 3.0, "{t0:?} {t1:?}");
    assert_eq!((t0[ONC], t0[ONC + 1]), (20.0, 10.0));
    assert_eq!((t1[ONC], t1[ONC + 1]), (20.0, 10.0));
    let c = counts(&run(&m, &props, &mut NativeBackend).unwrap());
    assert_eq!(c, vec![("stopped".to_string(), 2, 3)]);
}

#[test]
fn family2_entropy_known_answers() {
    // Path length matters for G0 only: a shorter path lowers L0 below 60 m. When G0 is the
    // more probable goal at the far point, it loses probability closer in → violated.
    let g0 = split(0, 60.0, leaf(0.9), leaf(0.3));
    let g1 = leaf(0.5);
    let m = model(&[(0, StraightOn, 0.5, g0), (1, TurnLeft, 0.5, g1)]);
    let opts = FamilyOptions {
        pairs: Some(vec![(0, 1)]),
        ..Default::default()
    };
    let props = family_queries(&m, Family::Entropy, &opts).unwrap();
    assert_eq!(decide_all(&m, &props), vec![false]);
    let native = run(&m, &props, &mut NativeBackend).unwrap();
    let Status::Violated(c) = &native[0].status else {
        panic!()
    };
    // t0 column of G0 has a path above 60, t1 at most 60.
    assert!(c.columns[0].features[0] > 60.0 && c.columns[2].features[0] <= 60.0);
    // G0 always the more probable, and shorter paths only raise L0 → verified.
    let g0 = split(0, 60.0, leaf(0.625), leaf(0.875));
    let m2 = model(&[(0, StraightOn, 0.5, g0), (1, TurnLeft, 0.5, leaf(0.5))]);
    let props2 = family_queries(&m2, Family::Entropy, &opts).unwrap();
    assert_eq!(decide_all(&m2, &props2), vec![true]);
}

#[test]
fn reference_unit_fixture_posterior() {
    // reference test_verification.py: priors 0.75/0.25, posterior [0.923, 0.077] at angle 0
    // and [0.75, 0.25] at angle π/8.
    let t0 = split(ANGLE, 0.2, leaf(0.5), leaf(0.8));
    let t1 = split(ANGLE, 0.2, leaf(0.5), leaf(0.2));
    let m = model(&[(0, StraightOn, 0.75, t0), (1, TurnLeft, 0.25, t1)]);
    let post = |angle: f64| {
        let mut x = [0.0; 9];
        x[ANGLE] = angle;
        let l: Vec<f64> = m.trees.iter().map(|t| t.tree.likelihood(&x)).collect();
        let s = l[0] * 0.75 + l[1] * 0.25;
        [l[0] * 0.75 / s, l[1] * 0.25 / s]
    };
    let a = post(0.0);
    assert!(
        (a[0] - 0.923).abs() < 1e-3 && (a[1] - 0.077).abs() < 1e-3,
        "{a:?}"
    );
    let b = post(std::f64::consts::PI / 8.0);
    assert!(
        (b[0] - 0.75).abs() < 1e-12 && (b[1] - 0.25).abs() < 1e-12,
        "{b:?}"
    );
    // Verified: angle ≥ π/8 ⇒ P(G0) ≥ 0.75 and angle ≤ 0 ⇒ P(G0) > 0.92; violated: P(G0) > 0.93.
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.props");
    std::fs::write(
        &f,
        "# reference fixture\n\
         wide: forall G0.straight_on, G1.turn_left: angle_in_lane >= 0.39269908169872414 => P[G0] >= 0.75\n\
         narrow: forall G0.straight_on, G1.turn_left: angle_in_lane <= 0 => P[G0] > 0.92\n\
         tight: forall G0.straight_on, G1.turn_left: angle_in_lane <= 0 => P[G0] > 0.93\n",
    )
    .unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let mut props = Vec::new();
    for u in &ups {
        props.extend(grit_sumo::verify::props::instantiate(&m, &f, u, Domain::Reference).unwrap());
    }
    assert_eq!(decide_all(&m, &props), vec![true, true, false]);
}

#[test]
fn user_propositions_with_time_points_and_bare_bindings() {
    let m = lane_model(true);
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.props");
    std::fs::write(
        &f,
        "lane: forall A, B: in_correct_lane[A] and not in_correct_lane[B] => P[A] > P[B]\n\
         \n\
         mono: forall A: unchanged(t0, t1, except angle_in_lane) and angle_in_lane@t1 > angle_in_lane@t0 => L[A@t1] <= L[A@t0]\n\
         icl_eq: forall A = G0.straight_on: in_correct_lane[A@t0] = in_correct_lane[A@t1] and unchanged(t0, t1, except in_correct_lane) => L[A@t0] = L[A@t1]\n",
    )
    .unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let mut props = Vec::new();
    for u in &ups {
        props.extend(grit_sumo::verify::props::instantiate(&m, &f, u, Domain::Reference).unwrap());
    }
    // lane over (G0,G1), (G1,G0): same as family 1. mono: L decreases with the angle for G0
    // (0.875 → 0.25) and for G1 out of lane (0.05 → 0.4 increases: violated). icl_eq: verified.
    assert_eq!(props.len(), 2 + 2 + 1);
    assert_eq!(decide_all(&m, &props), vec![false, true, true, false, true]);
}

#[test]
fn native_search_skips_unread_time_points_and_stops_at_its_budget() {
    use grit_sumo::verify::native::{decide, decide_with_budget};
    use grit_sumo::verify::Outcome;
    let m = lane_model(true);
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.props");
    // The same proposition at t0 and at t15: the time points it does not read cost nothing
    // (the native search took about 15× longer per time point, and t9 did not end).
    let reads: String = (0..10).map(|t| format!(" or L[A@t{t}] >= 0")).collect();
    std::fs::write(
        &f,
        format!(
            "early: forall A: angle_in_lane > 0.1 => L[A] <= 0.5
             late: forall A: angle_in_lane@t15 > 0.1 => L[A@t15] <= 0.5
             many: forall A: false{reads}
"
        ),
    )
    .unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let inst = |i: usize| grit_sumo::verify::props::instantiate(&m, &f, &ups[i], Domain::Reference).unwrap();
    let (early, late, many) = (inst(0), inst(1), inst(2));
    assert_eq!(late[0].query.scenes, 16);
    let kinds = |ps: &[Proposition]| {
        ps.iter()
            .map(|p| match decide_with_budget(&m, &p.query, 64).unwrap() {
                Outcome::Verified => "verified",
                Outcome::Violated(_) => "violated",
                Outcome::Unknown(_) => "unknown",
            })
            .collect::<Vec<_>>()
    };
    // Decided within 64 nodes, as at t0, and as z3 decides them.
    assert_eq!(kinds(&late), kinds(&early));
    assert!(!kinds(&late).contains(&"unknown"), "{:?}", kinds(&late));
    assert_eq!(decide_all(&m, &late), decide_all(&m, &early));
    // Ten time points read, and no counterexample: the search goes through all 3¹⁰ leaf
    // combinations of a tree. With a small budget it is undecided, saying why; with the
    // default one verified.
    for p in &many {
        match decide_with_budget(&m, &p.query, 64).unwrap() {
            Outcome::Unknown(why) => assert!(why.contains("gave up after 64 tree nodes (10 trees"), "{why}"),
            other => panic!("{}: {other:?}", p.query.name),
        }
        assert!(matches!(decide(&m, &p.query).unwrap(), Outcome::Verified));
    }
    // `both` shows z3's verdict where the native one is undecided, and says so.
    let undecided: Vec<_> = many
        .iter()
        .map(|p| grit_sumo::verify::Verdict {
            group: "many".into(),
            name: p.query.name.clone(),
            description: String::new(),
            multi_scene: true,
            status: Status::Unknown("budget".into()),
            micros: 0.0,
        })
        .collect();
    let z = run(&m, &many, &mut z3()).unwrap();
    check_agreement(&undecided, &z).unwrap();
    let (merged, both) = grit_sumo::verify::merge_verdicts(&undecided, &z);
    assert_eq!((merged, both), (z.clone(), 0));
    assert_eq!(
        grit_sumo::verify::agreement(both, z.len()),
        "agree on the 0 both decide"
    );
    assert_eq!(
        grit_sumo::verify::undecided_note(&undecided, "many"),
        format!(", {} undecided", z.len())
    );
}

#[test]
fn proposition_file_errors_name_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("bad.props");
    for (text, line, needle) in [
        (
            "ok: forall A: L[A] >= 0\nbad: forall A: speeed > 1\n",
            2,
            "unknown feature",
        ),
        ("x: forall A: P[B] > 0.5\n", 1, "unknown goal name 'B'"),
        ("# c\n\ny: forall A: in_correct_lane[A] > 1\n", 3, "Boolean"),
        ("z: forall G1.sideways: true\n", 1, "unknown goal type"),
        (
            "two: forall A = G0.straight_on, B = G0.straight_on: P[A] > 0\n",
            1,
            "'A' and 'B' both bind G0.straight_on: a tree is one goal of a scene",
        ),
        ("w: forall A: (L[A] > 0\n", 1, "expected ')'"),
        ("v: forall A: path_to_goal_length > 1\n", 1, "per goal"),
        ("u: forall A: L[A] > 0 L[A]\n", 1, "unexpected"),
    ] {
        std::fs::write(&f, text).unwrap();
        let e = grit_sumo::verify::props::load_props(&f).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}:{line}:", f.display())), "{e}");
        assert!(e.contains(needle), "{e} should mention {needle}");
    }
    // A fixed binding to a tree the model lacks is an error at instantiation.
    std::fs::write(&f, "\nq: forall G7.turn_left: L[G7] > 0\n").unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let e = grit_sumo::verify::props::instantiate(&lane_model(true), &f, &ups[0], Domain::Reference)
        .unwrap_err()
        .to_string();
    assert!(e.contains(":2:") && e.contains("no tree for G7"), "{e}");
    // More bare names than the model has goals: no instance, an error rather than nothing.
    std::fs::write(&f, "ok: forall A: L[A] > 0\np: forall A, B, C: P[A] > 0.1\n").unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let m = lane_model(true);
    assert_eq!(
        grit_sumo::verify::props::instantiate(&m, &f, &ups[0], Domain::Reference)
            .unwrap()
            .len(),
        2
    );
    let e = grit_sumo::verify::props::instantiate(&m, &f, &ups[1], Domain::Reference)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!("{}:2:", f.display()))
            && e.contains("p: no instance: its 3 bare names need 3 distinct goals, and the model has 2 goals besides the bound ones"),
        "{e}"
    );
    // Two fixed bindings of one goal leave no goal for a bare name to differ from both.
    let m = two_trees_of_g0();
    std::fs::write(
        &f,
        "q: forall A = G0.straight_on, B = G0.turn_left, C: P[A] > 0.1\n",
    )
    .unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let e = grit_sumo::verify::props::instantiate(&m, &f, &ups[0], Domain::Reference)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("q: no instance: A and B are both trees of G0, and the bare names need goals distinct from every bound one"),
        "{e}"
    );
}

#[test]
fn proposition_numbers_out_of_range_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("num.props");
    for (text, needle) in [
        ("\nx: forall A: speed > 1e999\n", "number 1e999 is out of range"),
        ("\nx: forall A: -1e400 < L[A]\n", "number -1e400 is out of range"),
    ] {
        std::fs::write(&f, text).unwrap();
        let e = grit_sumo::verify::props::load_props(&f).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}:2:", f.display())), "{e}");
        assert!(e.contains(needle), "{e} should mention {needle}");
    }
    // The largest finite numbers are still numbers.
    std::fs::write(&f, "x: forall A: speed < 1.7e308 and L[A] > -1.7e308\n").unwrap();
    grit_sumo::verify::props::load_props(&f).unwrap();
}

#[test]
fn proposition_nesting_is_limited_and_the_limit_is_safe_for_every_pass() {
    use grit_sumo::verify::props::MAX_NESTING;
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("deep.props");
    // Past the limit: parentheses, `not` and `=>` chains, far past it too (each of these
    // overflowed the stack before there was a limit); the error names the file and line.
    let n = 20_000;
    for formula in [
        format!("{}true{}", "(".repeat(n), ")".repeat(n)),
        format!("{}true", "not ".repeat(100_000)),
        format!("{}true", "true => ".repeat(n)),
        format!("{}true{}", "(".repeat(MAX_NESTING), ")".repeat(MAX_NESTING)),
        format!("{}true", "not ".repeat(MAX_NESTING)),
    ] {
        std::fs::write(&f, format!("# deep\nx: forall G1.straight_on: {formula}\n")).unwrap();
        let e = grit_sumo::verify::props::load_props(&f).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}:2:", f.display())), "{e}");
        assert!(e.contains(&format!("deeper than {MAX_NESTING}")), "{e}");
    }
    // At the limit: parsed, instantiated, encoded and decided by both backends (this test
    // runs on a test thread's stack, smaller than the main thread's).
    let half = (MAX_NESTING - 1) / 2;
    let at_limit = [
        // 1 (the formula) + 2 per `not (` + the last `not`s: exactly MAX_NESTING levels.
        format!(
            "{}{}L[A] >= 0{}",
            "not (".repeat(half),
            "not ".repeat(MAX_NESTING - 1 - 2 * half),
            ")".repeat(half)
        ),
        format!("{}L[A] >= 0", "true => ".repeat(MAX_NESTING - 1)),
        format!(
            "{}L[A] >= 0 or in_correct_lane[A]{}",
            "(".repeat(MAX_NESTING - 1),
            ")".repeat(MAX_NESTING - 1)
        ),
    ];
    let text: String = at_limit
        .iter()
        .enumerate()
        .map(|(i, fm)| format!("d{i}: forall A = G0.straight_on: {fm}\n"))
        .collect();
    std::fs::write(&f, text).unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let m = lane_model(true);
    let mut props = Vec::new();
    for u in &ups {
        props.extend(grit_sumo::verify::props::instantiate(&m, &f, u, Domain::Reference).unwrap());
    }
    assert_eq!(props.len(), 3);
    // L >= 0 under an even number of `not`s is verified (odd: violated); the other two are
    // verified.
    let nots = MAX_NESTING - 1 - half;
    assert_eq!(decide_all(&m, &props), vec![nots.is_multiple_of(2), true, true]);
}

#[test]
fn backend_names() {
    assert_eq!(NativeBackend.name(), "native");
    assert_eq!(z3().name(), "z3");
}

#[test]
fn orderings_between_variables_cycles_and_disequalities() {
    let m = lane_model(true);
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("o.props");
    std::fs::write(
        &f,
        "strict_cycle: forall A = G0.straight_on: path_to_goal_length[A@t0] > path_to_goal_length[A@t1] and path_to_goal_length[A@t1] > path_to_goal_length[A@t0] => false\n\
         weak_cycle_ne: forall A = G0.straight_on: path_to_goal_length[A@t0] >= path_to_goal_length[A@t1] and path_to_goal_length[A@t1] >= path_to_goal_length[A@t0] and path_to_goal_length[A@t0] != path_to_goal_length[A@t1] => false\n\
         weak_cycle: forall A = G0.straight_on: path_to_goal_length[A@t0] >= path_to_goal_length[A@t1] and path_to_goal_length[A@t1] >= path_to_goal_length[A@t0] => false\n\
         squeeze: forall A = G0.straight_on: angle_in_lane@t0 > 0.05 and angle_in_lane@t1 > angle_in_lane@t0 and angle_in_lane@t1 <= 0.05 => false\n\
         between: forall A = G0.straight_on: angle_in_lane@t0 > 0.04 and angle_in_lane@t1 > angle_in_lane@t0 and angle_in_lane@t1 <= 0.05 => L[A@t1] != L[A@t0]\n",
    )
    .unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let mut props = Vec::new();
    for u in &ups {
        props.extend(grit_sumo::verify::props::instantiate(&m, &f, u, Domain::Reference).unwrap());
    }
    // strict cycle and a weak cycle with a disequality have no solution; a weak cycle does
    // (equal values); no angle fits in (0.05, 0.05]; two angles in (0.04, 0.05] give the same
    // leaf when in lane... but not in lane (L = 0.1 for G0 either way) also equal → violated.
    assert_eq!(decide_all(&m, &props), vec![true, true, false, true, false]);
}

#[test]
fn z3_process_recovers_from_errors_and_keeps_answers_in_step() {
    // An error answer (a bad definition, a bad body) replaces the child, so the next query
    // gets its own answer, not the rest of the failed one.
    use grit_sumo::verify::z3::Z3Process;
    let mut p = Z3Process::start_default(Duration::from_secs(20)).unwrap();
    let bad = vec![(
        "bad".to_string(),
        "(define-fun bad () Real (+ undeclared 1))\n".to_string(),
    )];
    assert!(p.define(&bad).is_err());
    let unsat = "(declare-fun a () Real)\n(assert (> a 1))\n(assert (< a 0))\n";
    let sat = "(declare-fun b () Real)\n(assert (> b 1))\n";
    assert_eq!(p.check_text(unsat, "(get-value (a))\n").unwrap(), Ok(None));
    assert!(p
        .check_text("(assert (> nope 1))\n", "(get-value (nope))\n")
        .is_err());
    let got = p.check_text(sat, "(get-value (b))\n").unwrap().unwrap();
    assert!(got.is_some(), "sat with a model");
    assert_eq!(p.check_text(unsat, "(get-value (a))\n").unwrap(), Ok(None));
}

#[test]
fn base_level_definitions_are_constants_shared_across_queries() {
    // z3 completes every model with each *function* defined in the session, so a base-level
    // function per tree variant would slow every later counterexample; the prelude holds only
    // 0-ary declarations and definitions, and a tree term over the same variables (same text)
    // is one definition reused by every query that needs it.
    use grit_sumo::verify::smt::encode;
    let m = lane_model(true);
    let mut keys = std::collections::BTreeMap::<String, usize>::new();
    for fam in Family::ALL {
        for p in family_queries(&m, fam, &FamilyOptions::default()).unwrap() {
            let e = encode(&m, &p.query, Encoding::Linear);
            for (key, text) in &e.prelude {
                let head = text.split_whitespace().take(3).collect::<Vec<_>>();
                assert!(
                    matches!(head[..], ["(declare-fun", _, "()"] | ["(define-fun", _, "()"]),
                    "{}: base-level entry is not a constant: {text}",
                    p.query.name
                );
                *keys.entry(key.clone()).or_default() += 1;
            }
            assert!(
                e.prelude.iter().any(|(_, t)| t.starts_with("(define-fun Lterm_")),
                "{}: the trees are base-level terms",
                p.query.name
            );
        }
    }
    assert!(
        keys.iter().any(|(k, &n)| k.starts_with("Lterm_") && n > 1),
        "some tree term is shared by two queries: {keys:?}"
    );
}

#[test]
fn get_value_asks_for_exactly_the_variables_a_query_mentions() {
    // z3's get-value costs per term, so it is asked for one variable per class of top-level
    // equalities, and only for classes the query constrains; the others are free (0 in the
    // counterexample). The trees split on the front vehicle's speed but not on the ego's:
    // `speed_t0` occurs only inside `vehicle_in_front_speed_t0` (and in the entropy family's
    // "all else equal" equalities) and is not asked for.
    use grit_sumo::verify::smt::encode;
    const FRONT_SPEED: usize = 6;
    let a = split(
        ICL,
        0.5,
        split(FRONT_SPEED, 3.0, leaf(0.25), leaf(0.875)),
        leaf(0.1),
    );
    let b = split(
        ICL,
        0.5,
        leaf(0.75),
        split(FRONT_SPEED, 7.5, leaf(0.4), leaf(0.05)),
    );
    let m = model(&[(0, StraightOn, 0.5, a), (1, TurnLeft, 0.5, b)]);
    let mut props = Vec::new();
    for domain in [Domain::Reference, Domain::Physical] {
        let opts = FamilyOptions {
            domain,
            ..FamilyOptions::default()
        };
        for fam in Family::ALL {
            props.extend(family_queries(&m, fam, &opts).unwrap());
        }
    }
    let mut front_asked = false;
    for p in &props {
        let e = encode(&m, &p.query, Encoding::Linear);
        let mut text = e.body.clone();
        for (_, d) in &e.prelude {
            if !d.starts_with("(declare-fun") {
                text.push_str(d);
            }
        }
        let symbols: std::collections::BTreeSet<&str> = text
            .split(|c: char| c == '(' || c == ')' || c.is_whitespace())
            .collect();
        let asked: Vec<&str> = e.values.iter().map(|(n, _)| n.as_str()).collect();
        // Every asked-for name occurs in the query, and no class is asked for twice.
        for (name, members) in &e.values {
            assert!(
                symbols.contains(name.as_str()),
                "{}: {name} does not occur",
                p.query.name
            );
            assert!(!members.is_empty());
        }
        let all: Vec<_> = e.values.iter().flat_map(|(_, m)| m.clone()).collect();
        let distinct: std::collections::BTreeSet<_> = all.iter().collect();
        assert_eq!(
            all.len(),
            distinct.len(),
            "{}: a variable in two classes",
            p.query.name
        );
        // The ego's speed is in no tree and only the oncoming and stopped families' Ψ bound
        // it: asked for only there (under the physical domain it only has to lie within its bounds).
        assert!(
            p.group == "oncoming" || p.group == "stopped" || !asked.iter().any(|n| n.starts_with("speed_")),
            "{}: {asked:?}",
            p.query.name
        );
        // Under the physical domain every variable gets a value: asked for, or fixed (by the
        // facts, or within its bounds), never left free.
        if p.query.domain == Domain::Physical {
            let fixed: Vec<_> = e.fixed.iter().flat_map(|(m, _)| m.clone()).collect();
            for v in p.query.variables() {
                assert!(
                    all.contains(&v) || fixed.contains(&v),
                    "{}: {v:?} has no value",
                    p.query.name
                );
            }
        }
        front_asked |= asked.iter().any(|n| n.starts_with("vehicle_in_front_speed_"));
    }
    assert!(front_asked, "some query mentions the front vehicle's speed");
    // The counterexamples still replay, and both backends agree.
    decide_all(&m, &props);
}

#[test]
fn z3_timeout_answers_unknown_and_the_next_query_is_in_step() {
    // x³ + y³ + z³ = 42 has only huge solutions: z3 cannot settle it within 200 ms, answers
    // unknown (its own :timeout), and the child stays usable for the next query (trivial, far
    // within the timeout even on a loaded machine).
    use grit_sumo::verify::z3::Z3Process;
    let mut p = Z3Process::start_default(Duration::from_millis(200)).unwrap();
    let hard = "(declare-fun x () Int)\n(declare-fun y () Int)\n(declare-fun z () Int)\n\
                (assert (> x 1000))\n(assert (= (+ (* x x x) (* y y y) (* z z z)) 42))\n";
    match p.check_text(hard, "(get-value (x))\n").unwrap() {
        Err(why) => assert!(why.contains("unknown") || why.contains("timeout"), "{why}"),
        Ok(v) => panic!("decided within 200 ms: {v:?}"),
    }
    let sat = "(declare-fun b () Real)\n(assert (> b 1))\n";
    let got = p.check_text(sat, "(get-value (b))\n").unwrap().unwrap();
    assert!(got.is_some(), "sat with a model after the unknown");
}

#[test]
fn z3_answers_to_queries_sent_ahead_come_back_in_order() {
    // Queries submitted before the previous answers are read (as the pipelined backend sends
    // them) are answered in the order sent, through an unknown (z3's own timeout) and an
    // error (which restarts the child: the queries sent after it are then lost, none in
    // flight, and the caller sends them again).
    use grit_sumo::verify::z3::Z3Process;
    let mut p = Z3Process::start_default(Duration::from_millis(200)).unwrap();
    let unsat = "(declare-fun a () Real)\n(assert (> a 1))\n(assert (< a 0))\n";
    let sat = "(declare-fun b () Real)\n(assert (> b 1))\n";
    let hard = "(declare-fun x () Int)\n(declare-fun y () Int)\n(declare-fun z () Int)\n\
                (assert (> x 1000))\n(assert (= (+ (* x x x) (* y y y) (* z z z)) 42))\n";
    p.submit(&[], unsat, "(get-value (a))\n").unwrap();
    p.submit(&[], hard, "(get-value (x))\n").unwrap();
    p.submit(&[], sat, "(get-value (b))\n").unwrap();
    assert_eq!(p.in_flight(), 3);
    assert_eq!(p.receive().unwrap(), Ok(None), "first: unsat");
    assert!(p.receive().unwrap().is_err(), "second: unknown");
    let got = p.receive().unwrap().unwrap().expect("third: sat with a model");
    assert!(format!("{got:?}").contains('b'), "{got:?}");
    assert_eq!(p.in_flight(), 0);
    assert!(p.receive().is_err(), "nothing in flight");
    p.submit(&[], sat, "(get-value (b))\n").unwrap();
    p.submit(&[], "(assert (> nope 1))\n", "(get-value (nope))\n")
        .unwrap();
    p.submit(&[], unsat, "(get-value (a))\n").unwrap();
    assert!(p.receive().unwrap().unwrap().is_some());
    assert!(p.receive().is_err(), "the error is the second query's");
    assert_eq!(p.in_flight(), 0, "the query after the error went with the child");
    p.submit(&[], unsat, "(get-value (a))\n").unwrap();
    assert_eq!(p.receive().unwrap(), Ok(None), "sent again: its own answer");
}

#[cfg(unix)]
#[test]
fn pipelined_backend_sends_again_the_queries_lost_with_a_hung_solver() {
    // A stand-in solver (a shell script that speaks just enough SMT-LIB: `unsat` to every
    // check-sat, and echoes) hangs on its second check-sat. The backend's deadline (timeout
    // plus grace) replaces it, that query is unknown, and the one already sent behind it,
    // lost with the child, is sent again: every later proposition gets its own answer.
    use grit_sumo::verify::z3::Z3Process;
    use std::os::unix::fs::PermissionsExt;
    let dir = std::env::temp_dir().join(format!("grit-fake-z3-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fake = dir.join("z3");
    let count = dir.join("check-sats");
    std::fs::write(
        &fake,
        format!(
            "#!/bin/sh\nn=0\nwhile IFS= read -r line; do\n  case \"$line\" in\n    \
             *'(check-sat)'*) n=$((n+1)); echo x >> '{}'; \
             if [ \"$n\" -eq 2 ] && [ ! -e '{}.hung' ]; then touch '{}.hung'; sleep 6; fi; echo unsat ;;\n    \
             *'(echo \"'*) s=${{line#*\\\"}}; echo \"${{s%%\\\"*}}\" ;;\n  esac\ndone\n",
            count.display(),
            count.display(),
            count.display()
        ),
    )
    .unwrap();
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    let proc = Z3Process::start(&fake, Duration::from_millis(100)).unwrap();
    let mut b = Z3Backend::from_process(proc, Encoding::Ranked);
    let m = lane_model(true);
    let props: Vec<Proposition> = grit_sumo::verify::all_families(&m, &FamilyOptions::default())
        .unwrap()
        .into_iter()
        .take(4)
        .collect();
    assert_eq!(props.len(), 4);
    let v = run(&m, &props, &mut b).unwrap();
    let kinds: Vec<&str> = v
        .iter()
        .map(|x| match &x.status {
            Status::Verified => "verified",
            Status::Unknown(_) => "unknown",
            Status::Violated(_) => "violated",
        })
        .collect();
    assert_eq!(kinds, ["verified", "unknown", "verified", "verified"]);
    // The hung child never read the third query (sent behind the second); its replacement
    // answered the third and the fourth. (Without the resend, the third would get the
    // fourth's answer and the fourth none: unknown.)
    let n = std::fs::read_to_string(&count).unwrap().lines().count();
    assert_eq!(n, 4, "check-sats seen by the stand-in solvers");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn ranked_pair_queries_write_features_by_the_rank_of_their_thresholds() {
    // In the ranked encoding a pair query compares small integers only: leaves by rank,
    // features by the rank of their value among their thresholds (0.05, not dyadic, is a
    // 53-bit fraction in the linear encoding); the script lists what each rank stands for,
    // exactly; and z3's counterexamples map back to feature values that replay (decide_all).
    use grit_sumo::verify::smt::encode;
    let m = lane_model(true);
    let props = family_queries(&m, Family::CorrectLaneHighest, &FamilyOptions::default()).unwrap();
    assert!(!props.is_empty());
    let mut with_ranks = 0;
    for p in &props {
        let r = encode(&m, &p.query, Encoding::Ranked);
        let l = encode(&m, &p.query, Encoding::Linear);
        assert!(!r.body.contains("(/ "), "ranked body:\n{}", r.body);
        let all_l: String = l.prelude.iter().map(|(_, t)| t.as_str()).collect();
        assert!(all_l.contains("(/ "), "linear prelude:\n{all_l}");
        // (A query whose trees the facts reduce to constants has no feature left to rank.)
        if !r.feature_ranks.is_empty() {
            with_ranks += 1;
            let script = r.script("test");
            assert!(
                script.contains("1 = (/ 3602879701896397.0 72057594037927936.0)"),
                "{script}"
            );
        }
    }
    assert!(with_ranks > 0, "some query ranks the angle's threshold");
    decide_all(&m, &props);
}

#[test]
fn proposition_files_skip_a_byte_order_mark_and_show_unprintable_characters_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.props");
    // A file an editor saved with a UTF-8 byte order mark reads as without it.
    std::fs::write(&f, "\u{feff}ok: forall A: L[A] >= 0\n").unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    assert_eq!(ups.len(), 1);
    assert_eq!(ups[0].name, "ok");
    // Elsewhere a byte order mark, a zero-width space or a tab-like control character is an
    // unexpected character, shown escaped (it would print as nothing).
    for (text, shown) in [
        ("ok: forall A: L[A] >= 0 \u{feff}\n", r"'\u{feff}'"),
        ("ok: forall A: L[A]\u{200b} >= 0\n", r"'\u{200b}'"),
        ("ok: forall A: L[A] >= 0 \u{7}\n", r"'\u{7}'"),
        ("ok: forall A: L[A] >= 0 é\n", "'é'"),
    ] {
        std::fs::write(&f, text).unwrap();
        let e = grit_sumo::verify::props::load_props(&f).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!("{}:1:", f.display()))
                && e.contains(&format!("unexpected character {shown}")),
            "{e}"
        );
    }
}

/// A chain of `depth` splits `speed > i` (each split's false side a leaf, its true side the
/// next split, which the native search tries first), built without the recursive spec (a
/// deep spec would overflow the test's stack itself).
fn chain_tree(depth: usize) -> grit_sumo::tree::Tree {
    use grit_sumo::tree::{Node, Split, Tree};
    let node = |split, likelihood| Node {
        split,
        n_samples: 10,
        n_goal: 5,
        weighted: [5.0, 5.0],
        impurity: 1.0,
        likelihood,
    };
    let mut nodes = Vec::new();
    for i in 0..depth {
        let k = nodes.len() as u32;
        nodes.push(node(
            Some(Split {
                feature: SPEED,
                threshold: i as f64,
                true_child: k + 2,
                false_child: k + 1,
            }),
            0.5,
        ));
        nodes.push(node(None, 0.3));
    }
    nodes.push(node(None, 0.6));
    Tree { nodes }
}

#[test]
fn a_query_deeper_than_the_verifiers_handle_is_refused() {
    // The verifiers walk trees recursively: a hand-made tree 20 000 levels deep overflowed the
    // stack (an abort, not an error) in the native search and the SMT encoder.
    let mut m = lane_model(true);
    m.trees[0].tree = chain_tree(20_000);
    m.validate().unwrap();
    match family_queries(&m, Family::CorrectLaneHighest, &FamilyOptions::default()) {
        Err(e) => {
            let e = e.to_string();
            assert!(
                e.contains("levels deep")
                    && e.contains("G0 straight_on alone is 20000 deep")
                    && e.contains("more than the 2000 the verifiers handle"),
                "{e}"
            );
        }
        Ok(props) => {
            let _ = run(&m, &props, &mut NativeBackend);
            panic!("a query over a 20000-deep tree was accepted");
        }
    }
    // A user proposition over the tree: the error names the file's line.
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("deep.props");
    std::fs::write(&f, "\nd: forall A = G0.straight_on: L[A] > 0.1\n").unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let e = grit_sumo::verify::props::instantiate(&m, &f, &ups[0], Domain::Reference)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!("{}:2:", f.display())) && e.contains("20000 levels deep"),
        "{e}"
    );
    // Deep trees within the limit are verified as before, on a test thread's stack: two
    // scenes of two goals, 2 · (990 + 2) levels.
    m.trees[0].tree = chain_tree(990);
    let props = family_queries(&m, Family::Entropy, &FamilyOptions::default()).unwrap();
    assert!(!props.is_empty());
    assert_eq!(run(&m, &props, &mut NativeBackend).unwrap().len(), props.len());
}

#[test]
fn many_bare_names_are_instantiated_without_enumerating_every_tuple() {
    // 6 trees of 2 goals and 16 bare names: no instance (16 distinct goals are needed), which
    // used to be found after going through all 6^16 (3·10^12) assignments of trees.
    let types = [StraightOn, TurnLeft, TurnRight];
    let entries: Vec<_> = (0..8)
        .map(|i| (i % 2, types[i / 2 % 3], 0.125, leaf(0.5)))
        .collect();
    let mut seen = std::collections::BTreeSet::new();
    let entries: Vec<_> = entries.into_iter().filter(|e| seen.insert((e.0, e.1))).collect();
    let m = model(&entries);
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("many.props");
    std::fs::write(
        &f,
        "many: forall V1, V2, V3, V4, V5, V6, V7, V8, V9, V10, V11, V12, V13, V14, V15, V16: P[V1] >= 0\n",
    )
    .unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    let (m2, f2, up) = (m.clone(), f.clone(), ups[0].clone());
    std::thread::spawn(move || {
        let r = grit_sumo::verify::props::instantiate(&m2, &f2, &up, Domain::Reference)
            .map(|p| p.len())
            .map_err(|e| e.to_string());
        let _ = tx.send(r);
    });
    let e = rx
        .recv_timeout(Duration::from_secs(60))
        .expect("instantiation finishes (it enumerated every assignment)")
        .unwrap_err();
    assert!(
        e.contains("no instance: its 16 bare names need 16 distinct goals"),
        "{e}"
    );
    // Instances keep their order: the last name varies fastest, goals distinct.
    let m = model(&[
        (0, StraightOn, 0.3, leaf(0.5)),
        (0, TurnLeft, 0.2, leaf(0.5)),
        (1, TurnLeft, 0.3, leaf(0.5)),
        (2, TurnRight, 0.2, leaf(0.5)),
    ]);
    std::fs::write(&f, "two: forall A, B: P[A] >= 0\n").unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let names: Vec<String> = grit_sumo::verify::props::instantiate(&m, &f, &ups[0], Domain::Reference)
        .unwrap()
        .into_iter()
        .map(|p| p.query.name)
        .collect();
    let expected: Vec<String> = [
        "0-2", "0-3", "1-2", "1-3", "2-0", "2-1", "2-3", "3-0", "3-1", "3-2",
    ]
    .iter()
    .map(|ab| {
        let label = |t: &str| {
            let gt = &m.trees[t.parse::<usize>().unwrap()];
            format!("G{}_{}", gt.goal, gt.goal_type)
        };
        let (a, b) = ab.split_once('-').unwrap();
        format!("two-{}-{}", label(a), label(b))
    })
    .collect();
    assert_eq!(names, expected);
}

#[test]
fn counterexample_probabilities_are_shown_when_prior_times_likelihood_underflows() {
    // Priors of 1e-300 (valid: in [0, 1], positive sum) times likelihoods of at most 0.95
    // are still positive, but times 1e-30 they are 0 in f64: the counterexample table showed
    // "goal probability NaN" (0 / 0) for a posterior that is exactly 0.25 / (0.25 + 0.4).
    let mut m = lane_model(true);
    let props = family_queries(&m, Family::CorrectLaneHighest, &FamilyOptions::default()).unwrap();
    let native = run(&m, &props[..1], &mut NativeBackend).unwrap();
    let Status::Violated(c) = &native[0].status else {
        panic!()
    };
    let (p0, p1) = (c.columns[0].probability, c.columns[1].probability);
    for p in &mut m.priors {
        p.prior = 1e-300;
    }
    for nd in m.trees.iter_mut().flat_map(|t| t.tree.nodes.iter_mut()) {
        nd.likelihood *= 1e-30;
    }
    m.validate().unwrap();
    // The queries carry the priors: made again from the edited model.
    let props = family_queries(&m, Family::CorrectLaneHighest, &FamilyOptions::default()).unwrap();
    let native = run(&m, &props[..1], &mut NativeBackend).unwrap();
    let Status::Violated(c) = &native[0].status else {
        panic!("{:?}", native[0].status)
    };
    let (q0, q1) = (c.columns[0].probability, c.columns[1].probability);
    assert!(q0.is_finite() && q1.is_finite(), "{q0} {q1}");
    assert!(
        (q0 - p0).abs() < 1e-12 && (q1 - p1).abs() < 1e-12,
        "{q0} {q1} vs {p0} {p1}"
    );
    assert!(!c.table(false).contains("NaN"), "{}", c.table(false));
}

/// Instantiates the propositions of `text` (one per line) on `m` in the reference domain.
fn user_props(m: &GritModel, text: &str) -> Vec<Proposition> {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("u.props");
    std::fs::write(&f, text).unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let mut props = Vec::new();
    for u in &ups {
        props.extend(grit_sumo::verify::props::instantiate(m, &f, u, Domain::Reference).unwrap());
    }
    props
}

#[test]
fn a_strict_bound_stays_strict_when_a_weak_one_at_the_same_value_follows() {
    // ¬Ψ bounds the speed below by 1 twice, strictly and not (speed = 1 is speed ≥ 1 and
    // speed ≤ 1): whichever comes first, the strict bound holds, so with speed ≤ 1 no speed
    // fits (verified, as z3 says). Non-strict bounds on both sides leave exactly 1.
    let m = model(&[(0, StraightOn, 1.0, leaf(0.5))]);
    let props = user_props(
        &m,
        "gt_eq: forall A: speed > 1 => speed != 1\n\
         gt_ge_le: forall A: speed > 1 and speed >= 1 => speed > 1 or speed < 1\n\
         ge_gt_le: forall A: speed >= 1 and speed > 1 => speed > 1 or speed < 1\n\
         ge_le: forall A: speed >= 1 and speed <= 1 => speed != 1\n",
    );
    assert_eq!(props.len(), 4);
    assert_eq!(decide_all(&m, &props), vec![true, true, true, false]);
    let native = run(&m, &props[3..], &mut NativeBackend).unwrap();
    let Status::Violated(c) = &native[0].status else {
        panic!("{:?}", native[0].status)
    };
    assert_eq!(c.columns[0].features[SPEED], 1.0);
}

#[test]
fn counterexamples_inside_open_intervals() {
    // ¬Ψ bounds the speed to an interval with a strict end; the native witness lies inside:
    // not 0 when 0 is the excluded end, the midpoint of a bounded interval that neither 0
    // nor lo + 1 lies in, hi − 1 below a strict upper bound, lo + 1 above a strict lower
    // one; the float next to the end when the interval holds no other (1 < x ≤ next float
    // above 1), or when hi − 1 rounds to hi (x < −1e17).
    let m = model(&[(0, StraightOn, 1.0, leaf(0.5))]);
    let props = user_props(
        &m,
        "neg: forall A: speed < 0 => speed <= -1\n\
         below: forall A: speed < 0 => false\n\
         above: forall A: speed > 0 => false\n\
         narrow: forall A: speed > 2 => speed >= 2.5\n\
         tiny: forall A: speed > 1 => speed > 1.0000000000000002\n\
         huge: forall A: speed < -100000000000000000 => false\n",
    );
    assert_eq!(props.len(), 6);
    // z3 agrees on the first four (the last two have ends one float apart or beyond 2^53).
    assert_eq!(decide_all(&m, &props[..4]), vec![false; 4]);
    let native = run(&m, &props, &mut NativeBackend).unwrap();
    let speeds: Vec<f64> = native
        .iter()
        .map(|v| match &v.status {
            Status::Violated(c) => {
                assert!(c.replay_ok, "{}", v.name);
                c.columns[0].features[SPEED]
            }
            other => panic!("{}: {other:?}", v.name),
        })
        .collect();
    assert_eq!(
        speeds,
        vec![-0.5, -1.0, 1.0, 2.25, 1f64.next_up(), (-1e17f64).next_down()]
    );
}

#[test]
fn the_likelihood_of_a_later_goal_and_time_point_is_its_own() {
    // L[B] and L[B@t1] are instances (scene 0, slot 1) and (scene 1, slot 1) of a two-slot
    // query. G0's leaves are 0.25, 0.875 and 0.1, G1's 0.75, 0.4 and 0.05: L > 0.06 fails for
    // B = G1 only.
    let m = lane_model(true);
    let props = user_props(
        &m,
        "now: forall A, B: L[B] > 0.06\n\
         later: forall A, B: L[B@t1] > 0.06\n",
    );
    let names: Vec<&str> = props.iter().map(|p| p.query.name.as_str()).collect();
    assert_eq!(props.len(), 4, "{names:?}");
    // (A, B) = (G0, G1), then (G1, G0).
    assert_eq!(
        decide_all(&m, &props),
        vec![false, true, false, true],
        "{names:?}"
    );
}

#[test]
fn native_search_for_a_posterior_covers_only_its_time_point() {
    // Family 1 at t15 (P over the two goals at t15): the search takes the two trees of t15,
    // as at t0, so it is decided within 64 nodes and as at t0 (violated for G0 against G1,
    // verified the other way round).
    use grit_sumo::verify::native::decide_with_budget;
    use grit_sumo::verify::Outcome;
    let m = lane_model(true);
    let props = user_props(
        &m,
        "early: forall A, B: in_correct_lane[A] and not in_correct_lane[B] => P[A] > P[B]\n\
         late: forall A, B: in_correct_lane[A@t15] and not in_correct_lane[B@t15] => P[A@t15] > P[B@t15]\n",
    );
    assert_eq!(props.len(), 4);
    assert_eq!(props[2].query.scenes, 16);
    let kinds: Vec<&str> = props
        .iter()
        .map(|p| match decide_with_budget(&m, &p.query, 64).unwrap() {
            Outcome::Verified => "verified",
            Outcome::Violated(_) => "violated",
            Outcome::Unknown(_) => "unknown",
        })
        .collect();
    assert_eq!(kinds, vec!["violated", "verified", "violated", "verified"]);
}

/// Two trees of G0 (straight on, prior 0.4; turn left, 0.3) and one of G1 (turn right, 0.3),
/// every leaf 0.5.
fn two_trees_of_g0() -> GritModel {
    model(&[
        (0, StraightOn, 0.4, leaf(0.5)),
        (0, TurnLeft, 0.3, leaf(0.5)),
        (1, TurnRight, 0.3, leaf(0.5)),
    ])
}

#[test]
fn two_goal_situations_must_name_two_goals_of_the_model_once() {
    // Pins `check_pairs` (mutation testing: every check could be removed unnoticed): an
    // index past the model's trees on either side, two trees of one goal, and a situation
    // given twice in either order are errors naming the trees; distinct situations sharing a
    // tree are fine (each run in both orders).
    let m = two_trees_of_g0();
    let with = |pairs: Vec<(usize, usize)>| {
        let opts = FamilyOptions {
            pairs: Some(pairs),
            ..Default::default()
        };
        family_queries(&m, Family::CorrectLaneHighest, &opts)
            .map(|p| p.len())
            .map_err(|e| e.to_string())
    };
    assert_eq!(with(vec![(0, 2), (2, 1)]), Ok(4));
    for (pairs, needle) in [
        (vec![(0, 3)], "pair (0, 3): the model has 3 trees"),
        (vec![(3, 0)], "pair (3, 0): the model has 3 trees"),
        (
            vec![(0, 2), (1, 0)],
            "G0.turn_left:G0.straight_on: a two-goal situation needs trees of two different goals",
        ),
        (
            vec![(0, 2), (0, 2)],
            "G0.straight_on:G1.turn_right is given twice",
        ),
        (
            vec![(0, 2), (1, 2), (2, 0)],
            "G1.turn_right:G0.straight_on is given twice",
        ),
    ] {
        let e = with(pairs.clone()).unwrap_err();
        assert!(e.contains(needle), "{pairs:?}: {e}");
    }
}

#[test]
fn numbers_in_every_written_form_have_their_value() {
    // Pins the lexer's number forms (mutation testing: a leading point, a sign before a
    // point, an `E` exponent and a signed exponent were never read): with one split
    // `speed > v` (0.75 above, 0.25 at or below), `speed > s => L = 0.75` holds iff s ≥ v
    // and `speed <= s => L = 0.25` iff s ≤ v, so both are verified iff s reads as v. Written
    // with and without spaces around the number.
    for (s, v) in [
        (".5", 0.5),
        ("-.5", -0.5),
        ("-5", -5.0),
        ("0.25", 0.25),
        ("1e-3", 1e-3),
        ("1E+2", 100.0),
        ("2.5E-1", 0.25),
        ("-1.5e1", -15.0),
    ] {
        let m = model(&[(0, StraightOn, 1.0, split(SPEED, v, leaf(0.75), leaf(0.25)))]);
        let props = user_props(
            &m,
            &format!(
                "hi: forall A: speed > {s} => L[A] = 0.75\n\
                 lo: forall A: speed <= {s} => L[A] = 0.25\n\
                 tight: forall A: speed>{s}=>L[A]=0.75\n"
            ),
        );
        assert_eq!(decide_all(&m, &props), vec![true, true, true], "{s}");
    }
}

/// The error message of a one-line proposition file.
fn prop_error(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("e.props");
    std::fs::write(&f, text).unwrap();
    grit_sumo::verify::props::load_props(&f).unwrap_err().to_string()
}

#[test]
fn proposition_errors_show_the_token_found() {
    // Pins the "found ..." part of parse errors (mutation testing: it could be blank).
    for (text, needle) in [
        ("w: forall A: (L[A] > 0\n", "expected ')', found end of line"),
        ("w: forall A L[A] > 0\n", "expected ':', found 'L'"),
        ("w: exists A: true\n", "expected 'forall', found 'exists'"),
        ("w: forall A: L[A] > 0 )\n", "unexpected ')' after the formula"),
        (
            "w: forall A: true and 2\n",
            "expected a comparison or in_correct_lane[...] at '2'",
        ),
        ("w: forall A: L[A] > or\n", "unknown feature or term 'or'"),
        ("w: forall A: L[A] > ,\n", "expected a term, found ','"),
    ] {
        let e = prop_error(text);
        assert!(e.contains(needle), "{text:?}: {e}");
    }
}

#[test]
fn time_points_are_t0_to_t15() {
    // Pins the time-point bound (mutation testing: t16 was accepted as well).
    for text in [
        "x: forall A: L[A@t16] > 0\n",
        "x: forall A: speed@t16 > 0\n",
        "x: forall A: unchanged(t0, t16) => true\n",
    ] {
        let e = prop_error(text);
        assert!(
            e.contains("bad time point 't16' (expected t0 ... t15)"),
            "{text:?}: {e}"
        );
    }
    let m = lane_model(true);
    let props = user_props(&m, "x: forall A: speed@t15 > 1 or speed@t15 <= 1\n");
    assert_eq!(props[0].query.scenes, 16);
}

#[test]
fn nesting_counts_levels_inside_each_other_not_side_by_side() {
    // Pins that leaving a parenthesis, a `not` or the right side of `=>` gives its level
    // back (mutation testing: never decreasing the depth went unnoticed): 300 groups side
    // by side nest 2 levels deep and are parsed; each is true, so the whole is verified.
    let n = 300;
    let m = lane_model(true);
    let side_by_side = [
        vec!["(L[A] >= 0)"; n].join(" and "),
        vec!["not L[A] < 0"; n].join(" and "),
        vec!["(true => L[A] >= 0)"; n].join(" and "),
    ];
    let text: String = side_by_side
        .iter()
        .enumerate()
        .map(|(i, f)| format!("s{i}: forall A = G0.straight_on: {f}\n"))
        .collect();
    let props = user_props(&m, &text);
    assert_eq!(props.len(), 3);
    let native = run(&m, &props, &mut NativeBackend).unwrap();
    assert!(native.iter().all(|v| v.status == Status::Verified), "{native:?}");
}

#[test]
fn comparisons_need_the_right_kinds_of_terms() {
    // Pins the parser's refusals (mutation testing: each could be dropped unnoticed): a
    // feature other than in_correct_lane is no Boolean atom; two numbers are no comparison;
    // in_correct_lane compares only with = or != and only with in_correct_lane.
    for (text, needle) in [
        (
            "x: forall A: speed\n",
            "expected a comparison or in_correct_lane[...]",
        ),
        (
            "x: forall A: path_to_goal_length[A] and true\n",
            "expected a comparison or in_correct_lane[...]",
        ),
        (
            "x: forall A: not speed@t1 => true\n",
            "expected a comparison or in_correct_lane[...]",
        ),
        (
            "x: forall A: 1 < 2\n",
            "a comparison needs a feature, L or P term",
        ),
        (
            "x: forall A: in_correct_lane[A] = speed\n",
            "in_correct_lane compares only with = or != to in_correct_lane",
        ),
        (
            "x: forall A: speed != in_correct_lane[A]\n",
            "in_correct_lane compares only with = or != to in_correct_lane",
        ),
        (
            "x: forall A: in_correct_lane[A] < in_correct_lane[A@t1]\n",
            "in_correct_lane compares only with = or != to in_correct_lane",
        ),
        (
            "x: forall A: speed > L[A]\n",
            "features compare only with features and numbers",
        ),
    ] {
        let e = prop_error(text);
        assert!(e.contains(needle), "{text:?}: {e}");
    }
}

#[test]
fn a_name_defined_twice_is_an_error_at_its_second_line() {
    // Pins the line of the "defined twice" error (mutation testing: it could be off by one).
    let e = prop_error("a: forall A: true\n\nb: forall A: true\na: forall A: false\n");
    assert!(e.contains(":4: proposition 'a' defined twice"), "{e}");
}

#[test]
fn fixed_bindings_may_name_two_trees_of_one_goal() {
    // Pins that the distinct-goal rule is for bare names only (mutation testing: applying
    // it to fixed bindings too went unnoticed). G0's two trees, priors 0.4 and 0.3, leaves
    // 0.5: P[A] = 0.2 / 0.35 = 4/7 = 0.5714...
    let m = two_trees_of_g0();
    let props = user_props(
        &m,
        "s: forall A = G0.straight_on, B = G0.turn_left: P[A] > 0.5714 and P[A] < 0.5715\n",
    );
    let names: Vec<&str> = props.iter().map(|p| p.query.name.as_str()).collect();
    assert_eq!(names, vec!["s-G0_straight_on-G0_turn_left"]);
    assert_eq!(decide_all(&m, &props), vec![true]);
}

#[test]
fn no_instance_message_counts_bare_names_besides_fixed_ones() {
    // Pins the count of bare names in the "no instance" error (mutation testing: fixed plus
    // bare, or all bindings, went unnoticed): one fixed binding of the lane model's two
    // goals leaves 1 goal for 2 bare names.
    let m = lane_model(true);
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("n.props");
    std::fs::write(&f, "p: forall A = G0.straight_on, B, C: P[A] > 0\n").unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let e = grit_sumo::verify::props::instantiate(&m, &f, &ups[0], Domain::Reference)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("p: no instance: its 2 bare names need 2 distinct goals, and the model has 1 goal besides the bound ones"),
        "{e}"
    );
}

#[test]
fn a_sign_after_a_number_is_not_part_of_it() {
    // Pins that only an exponent takes a sign (mutation testing: a `+` or `-` after any
    // digit was read into the number, which then failed as a whole): `1+2` is the number 1
    // and an unexpected `+`, `2-1` the numbers 2 and -1 (two terms in a row).
    let e = prop_error("x: forall A: speed > 1+2\n");
    assert!(e.contains("unexpected character '+'"), "{e}");
    let e = prop_error("x: forall A: speed > 2-1\n");
    assert!(e.contains("unexpected '-1' after the formula"), "{e}");
}

#[test]
fn the_physical_domain_bounds_the_acceleration() {
    // Pins the acceleration bounds of the physical domain, [−10, 10] m/s² (mutation testing:
    // dropping them went unnoticed). L = 0.2 above 15 m/s² and at most −15 m/s², 0.8 in
    // between: `L >= 0.5` holds physically and fails in the reference domain.
    let t = split(3, 15.0, leaf(0.2), split(3, -15.0, leaf(0.8), leaf(0.2)));
    let m = model(&[(0, StraightOn, 1.0, t)]);
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("acc.props");
    std::fs::write(&f, "acc: forall A: L[A] >= 0.5\n").unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    for (domain, holds) in [(Domain::Reference, false), (Domain::Physical, true)] {
        let props = grit_sumo::verify::props::instantiate(&m, &f, &ups[0], domain).unwrap();
        assert_eq!(decide_all(&m, &props), vec![holds], "{domain:?}");
    }
}

#[test]
fn a_posterior_that_rounds_onto_a_bound_is_compared_exactly() {
    // Equal priors and likelihoods 0.1 and 0.2: the f64 0.2 is exactly twice the f64 0.1, so
    // P(G0) is exactly 1/3, above the f64 nearest 1/3 (0.333…331483). Evaluated in f64 the
    // posterior is that same f64, so only the exact comparison the native verifier falls
    // back to for close values gets both verdicts right (z3 agrees).
    let m = model(&[(0, StraightOn, 0.5, leaf(0.1)), (1, TurnLeft, 0.5, leaf(0.2))]);
    let l0 = 0.1_f64 * 0.5;
    assert_eq!(
        l0 / (l0 + 0.2 * 0.5),
        1.0 / 3.0,
        "the f64 posterior is on the bound"
    );
    let props = user_props(
        &m,
        "above: forall G0.straight_on, G1.turn_left: speed >= 0 => P[G0] > 0.3333333333333333\n\
         at_most: forall G0.straight_on, G1.turn_left: speed >= 0 => P[G0] <= 0.3333333333333333\n",
    );
    assert_eq!(decide_all(&m, &props), vec![true, false]);
}

/// Instantiates the propositions of `text` (one per line) on `m` in `domain`.
fn user_props_in(m: &GritModel, text: &str, domain: Domain) -> Vec<Proposition> {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("u.props");
    std::fs::write(&f, text).unwrap();
    let ups = grit_sumo::verify::props::load_props(&f).unwrap();
    let mut props = Vec::new();
    for u in &ups {
        props.extend(grit_sumo::verify::props::instantiate(m, &f, u, domain).unwrap());
    }
    props
}

/// The texts of the tree terms an encoded query defines at the base level.
fn tree_terms(e: &grit_sumo::verify::smt::SmtQuery) -> Vec<&str> {
    e.prelude
        .iter()
        .filter(|(k, _)| k.starts_with("Lterm_"))
        .map(|(_, t)| t.as_str())
        .collect()
}

#[test]
fn top_level_facts_fix_values_and_specialise_the_trees() {
    // ¬Ψ's top-level conjuncts are facts of every model: an `in_correct_lane` literal (either
    // sign) and `speed = 2` fix their classes' values (in `fixed`, not asked for), and the
    // tree is written for them. The tree: in lane → (speed > 3 ? 0.25 : 0.75), not in lane →
    // (angle > 0.05 ? 0.5 : 0.125). In lane at speed 2 it is 0.75 whatever else holds; not in
    // lane with the angle at most 0.05, 0.125: both terms are constants, and both
    // propositions hold (0.75 > 0.5, 0.125 > 0.1).
    use grit_sumo::verify::smt::encode;
    let t = split(
        ICL,
        0.5,
        split(SPEED, 3.0, leaf(0.25), leaf(0.75)),
        split(ANGLE, 0.05, leaf(0.5), leaf(0.125)),
    );
    let m = model(&[(0, StraightOn, 1.0, t)]);
    let props = user_props(
        &m,
        "pos: forall A: in_correct_lane[A] and speed = 2 => L[A] > 0.5\n\
         neg: forall A: not in_correct_lane[A] and angle_in_lane <= 0.05 => L[A] > 0.1\n",
    );
    assert_eq!(props.len(), 2);
    let q = |i: usize| &props[i].query;
    let icl = q(0).var(0, 0, ICL);
    let speed = q(0).var(0, 0, SPEED);
    let angle = q(1).var(0, 0, ANGLE);
    for (i, (enc, fixed, asked, value)) in [
        (
            encode(&m, q(0), Encoding::Ranked),
            vec![(vec![icl], 1.0), (vec![speed], 2.0)],
            vec![],
            "(/ 3.0 4.0)",
        ),
        (
            encode(&m, q(1), Encoding::Ranked),
            vec![(vec![icl], 0.0)],
            vec![vec![angle]],
            "(/ 1.0 8.0)",
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let mut got = enc.fixed.clone();
        got.sort_by(|a, b| a.0.cmp(&b.0));
        assert_eq!(got, fixed, "{}", props[i].query.name);
        let members: Vec<_> = enc.values.iter().map(|(_, m)| m.clone()).collect();
        assert_eq!(members, asked, "{}", props[i].query.name);
        let terms = tree_terms(&enc);
        assert_eq!(terms.len(), 1, "{terms:?}");
        assert!(
            !terms[0].contains("(ite") && terms[0].contains(value),
            "{}: {}",
            props[i].query.name,
            terms[0]
        );
    }
    assert_eq!(decide_all(&m, &props), vec![true, true]);
}

#[test]
fn physical_bounds_specialise_the_trees() {
    // Under the physical domain the speed is at least 0, so the split `speed > −5` always
    // takes its true side: the tree is the constant 0.625 and L > 0.3 holds; the speed is
    // then constrained by nothing: not asked for (it takes a value within its bounds), and no
    // bound is asserted. In the reference domain the split stays and speed ≤ −5 gives 0.125:
    // violated.
    use grit_sumo::verify::smt::encode;
    let m = model(&[(0, StraightOn, 1.0, split(SPEED, -5.0, leaf(0.625), leaf(0.125)))]);
    let text = "low: forall A: L[A] > 0.3\n";
    let phys = user_props_in(&m, text, Domain::Physical);
    let reference = user_props_in(&m, text, Domain::Reference);
    let e = encode(&m, &phys[0].query, Encoding::Ranked);
    let terms = tree_terms(&e);
    assert_eq!(terms.len(), 1, "{terms:?}");
    assert!(
        !terms[0].contains("(ite") && terms[0].contains("(/ 5.0 8.0)"),
        "{}",
        terms[0]
    );
    assert!(e.values.is_empty(), "{:?}", e.values);
    assert!(
        !e.body.contains("(assert (>= ") && !e.body.contains("(assert (<= "),
        "{}",
        e.body
    );
    let speed = phys[0].query.var(0, 0, SPEED);
    let (_, x) = e
        .fixed
        .iter()
        .find(|(m, _)| m.contains(&speed))
        .expect("speed has a value");
    assert!((0.0..=40.0).contains(x), "{x}");
    let e = encode(&m, &reference[0].query, Encoding::Ranked);
    assert!(tree_terms(&e)[0].contains("(ite"), "{:?}", tree_terms(&e));
    assert_eq!(decide_all(&m, &phys), vec![true]);
    assert_eq!(decide_all(&m, &reference), vec![false]);
}

#[test]
fn an_equality_written_either_way_round_names_its_class_alike() {
    // `speed = speed@t1` and `speed@t1 = speed` make one class of the two speeds; which way
    // round it is written changes neither the tree terms (over the class's name) nor what is
    // asked for, so queries stating it either way share their base-level definitions. With the
    // speeds equal the two time points' likelihoods are equal: L ≥ L@t1 holds.
    use grit_sumo::verify::smt::encode;
    let m = model(&[(0, StraightOn, 1.0, split(SPEED, 3.0, leaf(0.25), leaf(0.75)))]);
    let props = user_props(
        &m,
        "ab: forall A: speed = speed@t1 => L[A] >= L[A@t1]\n\
         ba: forall A: speed@t1 = speed => L[A] >= L[A@t1]\n",
    );
    let (a, b) = (
        encode(&m, &props[0].query, Encoding::Ranked),
        encode(&m, &props[1].query, Encoding::Ranked),
    );
    assert_eq!(a.prelude, b.prelude);
    assert_eq!(a.values, b.values);
    assert_eq!(tree_terms(&a).len(), 1, "one term for both time points");
    assert_eq!(decide_all(&m, &props), vec![true, true]);
}

#[test]
fn an_in_correct_lane_split_at_any_threshold_compares_its_value_as_0_or_1() {
    // `in_correct_lane > t` for the Boolean as 0/1: always true for t < 0, the Boolean itself
    // for 0 ≤ t < 1, never for t ≥ 1. At t = 0 the false side (0.1) is reached when not in
    // lane: L > 0.5 is violated; at t = −0.5 only 0.9 is reached, at t = 1 only 0.1.
    let at = |t: f64| model(&[(0, StraightOn, 1.0, split(ICL, t, leaf(0.9), leaf(0.1)))]);
    for (t, expect) in [
        (0.0, [false, false]),
        (0.5, [false, false]),
        (-0.5, [true, false]),
        (1.0, [false, true]),
    ] {
        let m = at(t);
        let props = user_props(&m, "hi: forall A: L[A] > 0.5\nlo: forall A: L[A] < 0.5\n");
        assert_eq!(decide_all(&m, &props), expect.to_vec(), "threshold {t}");
    }
}

#[test]
fn a_posterior_bound_in_a_two_goal_scene_is_decided_on_ranks() {
    // `P[X] ⋈ c` in a two-goal scene is `(1 − c) π_X L_X ⋈ c π_Y L_Y`: the ranked encoding
    // compares ranks, with the constant on either side and for either goal of the pair. In
    // G1's lane L(G1) = 0.75 and L(G0) ∈ {0.25, 0.875, 0.1} (equal priors), so the least
    // P(G1) is 0.75 / 1.625 ≈ 0.46: at least 0.4, not at least 0.5. In G0's lane L(G0) ∈
    // {0.25, 0.875} and L(G1) ∈ {0.75, 0.4, 0.05}: P(G0) = 0.25 / 1.0 = 0.25 at least.
    use grit_sumo::verify::smt::encode;
    let m = lane_model(true);
    let props = user_props(
        &m,
        "b04: forall A = G0.straight_on, B = G1.turn_left: in_correct_lane[B] => P[B] >= 0.4\n\
         b05: forall A = G0.straight_on, B = G1.turn_left: in_correct_lane[B] => P[B] >= 0.5\n\
         c04: forall A = G0.straight_on, B = G1.turn_left: in_correct_lane[B] => 0.4 <= P[B]\n\
         c05: forall A = G0.straight_on, B = G1.turn_left: in_correct_lane[B] => 0.5 <= P[B]\n\
         a025: forall A = G0.straight_on, B = G1.turn_left: in_correct_lane[A] => 0.25 <= P[A]\n\
         a03: forall A = G0.straight_on, B = G1.turn_left: in_correct_lane[A] => P[A] > 0.25\n",
    );
    assert_eq!(props.len(), 6);
    for p in &props {
        let e = encode(&m, &p.query, Encoding::Ranked);
        assert_eq!(e.ranks.len(), 1, "{}: one comparison on ranks", p.query.name);
        assert!(
            !e.body.contains("(/ "),
            "{}: no fraction in\n{}",
            p.query.name,
            e.body
        );
    }
    assert_eq!(
        decide_all(&m, &props),
        vec![true, false, true, false, true, false]
    );
}

#[test]
fn a_posterior_bound_among_three_goals_is_not_a_two_term_comparison() {
    // With three goals `P[A] ⋈ c` involves the third goal's term (`c · S` has three terms):
    // not decided on ranks. Priors 0.25, 0.25, 0.5; in A's lane every likelihood is 0.5, so
    // P(A) = 0.125 / 0.5 = 0.25: at least 0.2, not at least 0.4 (which A against B alone,
    // 0.6 · 0.125 ≥ 0.4 · 0.125, would have).
    use grit_sumo::verify::smt::encode;
    let m = model(&[
        (0, StraightOn, 0.25, split(ICL, 0.5, leaf(0.5), leaf(0.25))),
        (1, TurnLeft, 0.25, leaf(0.5)),
        (2, TurnRight, 0.5, leaf(0.5)),
    ]);
    let b = "forall A = G0.straight_on, B = G1.turn_left, C = G2.turn_right: in_correct_lane[A] =>";
    let props = user_props(
        &m,
        &format!("p04: {b} P[A] >= 0.4\nc04: {b} 0.4 <= P[A]\np02: {b} P[A] >= 0.2\nc02: {b} 0.2 <= P[A]\n"),
    );
    assert_eq!(props.len(), 4);
    for p in &props {
        let e = encode(&m, &p.query, Encoding::Ranked);
        assert!(e.ranks.is_empty(), "{}", p.query.name);
    }
    assert_eq!(decide_all(&m, &props), vec![false, false, true, true]);
}

#[test]
fn a_comparison_of_two_features_keeps_exact_thresholds_unless_one_class() {
    // Written by rank, each feature class has its own map of the reals: `speed` and
    // `vehicle_in_front_speed` compared with each other keep their exact values. G0's tree
    // splits on the speed at 10, G1's on the front vehicle's speed at 2 (equal priors):
    // P(G0) < P(G1) needs speed ≤ 10 and front speed > 2, which speed > front speed allows
    // (5 > 3): violated. (Compared by rank, 10 and 2 would both be rank 1, and speed ≤ 10
    // with front speed > 2 would contradict speed > front speed.) Two time points of the
    // speed made one class by a top-level equality share one map: still written by rank.
    use grit_sumo::verify::smt::encode;
    const FRONT_SPEED: usize = 6;
    let m = model(&[
        (0, StraightOn, 0.5, split(SPEED, 10.0, leaf(0.9), leaf(0.1))),
        (1, TurnLeft, 0.5, split(FRONT_SPEED, 2.0, leaf(0.9), leaf(0.1))),
    ]);
    let props = user_props(
        &m,
        "cross: forall A = G0.straight_on, B = G1.turn_left: speed > vehicle_in_front_speed => P[A] >= P[B]\n\
         same: forall A = G0.straight_on, B = G1.turn_left: speed = speed@t1 => P[A] >= P[B]\n",
    );
    assert_eq!(props.len(), 2);
    let cross = encode(&m, &props[0].query, Encoding::Ranked);
    assert_eq!(cross.ranks.len(), 1);
    assert!(cross.feature_ranks.is_empty(), "{:?}", cross.feature_ranks);
    let same = encode(&m, &props[1].query, Encoding::Ranked);
    let ranked: Vec<&str> = same.feature_ranks.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(ranked, vec!["speed_t0", "vehicle_in_front_speed_t0"]);
    assert_eq!(decide_all(&m, &props), vec![false, false]);
}

#[test]
fn ranked_terms_write_the_ranks_the_script_describes() {
    // G0 in its lane and G1 not (equal priors 0.5): G0's reachable leaves 0.25 (angle above
    // 0.05) and 0.875 scale to 1/8 and 7/16, G1's 0.4 and 0.05 to 0.2 and 0.025. Sorted
    // together: 0.025 (b), 1/8 (a), 0.2 (b), 7/16 (a), ranks 0 to 3; the angle's one
    // threshold is rank 1. The terms written and the script's comments say the same.
    use grit_sumo::verify::smt::encode;
    let m = lane_model(true);
    let props = family_queries(&m, Family::CorrectLaneHighest, &FamilyOptions::default()).unwrap();
    let e = encode(&m, &props[0].query, Encoding::Ranked);
    assert!(
        e.body
            .contains("(assert (= R0a_t0_G0_straight_on (ite (> angle_in_lane_t0 1.0) 1.0 3.0)))")
            && e.body
                .contains("(assert (= R0b_t0_G1_turn_left (ite (> angle_in_lane_t0 1.0) 2.0 0.0)))"),
        "{}",
        e.body
    );
    let script = e.script("test");
    let ranks: Vec<&str> = script
        .lines()
        .filter_map(|l| l.strip_prefix(";   rank "))
        .collect();
    assert_eq!(ranks.len(), 4, "{script}");
    assert!(ranks[0].starts_with("0 (b): "), "{script}");
    assert_eq!(ranks[1], "1 (a): (/ 1.0 8.0)");
    assert!(ranks[2].starts_with("2 (b): "), "{script}");
    assert_eq!(ranks[3], "3 (a): (/ 7.0 16.0)");
    assert_eq!(decide_all(&m, &props[..1]), vec![false]);
}

#[test]
fn the_nonlinear_encoding_divides_by_the_sum() {
    // The reference's form: P = prob / S for each goal of the scene, and ¬Ψ compares the
    // posteriors themselves (QF_NRA); the linear encoding cross-multiplies instead.
    use grit_sumo::verify::smt::encode;
    let m = lane_model(true);
    let props = family_queries(&m, Family::CorrectLaneBound, &FamilyOptions::default()).unwrap();
    let e = encode(&m, &props[0].query, Encoding::Nonlinear);
    assert_eq!(e.logic, "QF_NRA");
    for g in ["G0_straight_on", "G1_turn_left"] {
        let def = format!("(define-fun P_t0_{g} () Real (/ prob_t0_{g} S_t0))");
        assert!(e.body.contains(&def), "{def} in\n{}", e.body);
    }
    assert!(e.body.contains("(>= P_t0_G0_straight_on "), "{}", e.body);
    let l = encode(&m, &props[0].query, Encoding::Linear);
    assert_eq!(l.logic, "QF_LRA");
    assert!(!l.body.contains("P_t0_"), "{}", l.body);
}

#[test]
fn each_ranked_comparison_has_its_own_ranks() {
    // Two comparisons of posteriors in one proposition, each decided on its own ranks. G0 in
    // its lane, G1 not (equal priors): L(G0) ∈ {0.25, 0.875}, L(G1) ∈ {0.4, 0.05} (0.25 with
    // 0.4 at an angle above 0.05, else 0.875 with 0.05). There P(G1) > P(G0), so the first
    // disjunct fails, and P(G0) is 0.25 / 0.65 ≈ 0.385 at least: at least 0.3 (holds), not
    // always at least 0.8 (violated).
    use grit_sumo::verify::smt::encode;
    let m = lane_model(true);
    let b = "forall A = G0.straight_on, B = G1.turn_left: in_correct_lane[A] and not in_correct_lane[B] =>";
    let props = user_props(
        &m,
        &format!("p03: {b} P[B] < P[A] or P[A] >= 0.3\np08: {b} P[B] < P[A] or P[A] >= 0.8\n"),
    );
    for p in &props {
        let e = encode(&m, &p.query, Encoding::Ranked);
        assert_eq!(e.ranks.len(), 2, "{}", p.query.name);
    }
    assert_eq!(decide_all(&m, &props), vec![true, false]);
}

#[test]
fn tree_values_are_variables_in_linear_posterior_queries_and_macros_otherwise() {
    // A linear comparison of posteriors names each tree's value with a variable asserted equal
    // to its term; a comparison of likelihoods (and the nonlinear encoding) substitutes the
    // term (`L_…` is a macro for it).
    use grit_sumo::verify::smt::encode;
    let m = lane_model(true);
    let bound = family_queries(&m, Family::CorrectLaneBound, &FamilyOptions::default()).unwrap();
    let lane = family_queries(&m, Family::LaneLikelihood, &FamilyOptions::default()).unwrap();
    let l = "L_t0_G0_straight_on";
    for (q, enc, var) in [
        (&bound[0].query, Encoding::Linear, true),
        (&bound[0].query, Encoding::Nonlinear, false),
        (&lane[0].query, Encoding::Linear, false),
    ] {
        let e = encode(&m, q, enc);
        let declared = e
            .body
            .contains(&format!("(declare-fun {l} () Real)\n(assert (= {l} Lterm_"));
        let defined = e.body.contains(&format!("(define-fun {l} () Real Lterm_"));
        assert_eq!(
            (declared, defined),
            (var, !var),
            "{} {enc:?}:\n{}",
            q.name,
            e.body
        );
    }
}

#[test]
fn empty_conjunctions_and_disjunctions_are_written_true_and_false() {
    // Ψ built through the library may hold an empty `and` (true) or `or` (false), and a
    // proposition file an empty conjunction (`unchanged` with every feature excepted):
    // SMT-LIB has no empty `and`/`or` (z3 rejects `(and )`), so they are written `true` and
    // `false`. The tree: speed > 3 → 0.25, else 0.75; with nothing tying t0 to t1,
    // L ≥ L@t1 fails (speed 4 at t0, 0 at t1).
    use grit_sumo::verify::query::Formula;
    let m = model(&[(0, StraightOn, 1.0, split(SPEED, 3.0, leaf(0.25), leaf(0.75)))]);
    let prop = |name: &str, psi: Formula| Proposition {
        family: None,
        group: name.into(),
        query: grit_sumo::verify::Query::new(&m, name, name, 1, &[0], Domain::Reference, psi).unwrap(),
    };
    let mut props = vec![
        prop("and", Formula::And(vec![])),
        prop("or", Formula::Or(vec![])),
        prop("not_and", Formula::not(Formula::And(vec![]))),
        prop(
            "or_implies",
            Formula::implies(Formula::Or(vec![]), Formula::False),
        ),
    ];
    props.extend(user_props(
        &m,
        "every: forall A: unchanged(t0, t1, except path_to_goal_length in_correct_lane speed \
         acceleration angle_in_lane vehicle_in_front_dist vehicle_in_front_speed \
         oncoming_vehicle_dist oncoming_vehicle_speed) => L[A] >= L[A@t1]\n",
    ));
    assert_eq!(decide_all(&m, &props), vec![true, false, false, true, false]);
}

/// Two-goal situations are ordered pairs of trees of distinct goals: two trees of one goal
/// (two goal types) never make a pair, nor does a tree with itself; given pairs come in both
/// orders.
#[test]
fn goal_pairs_are_trees_of_distinct_goals_in_both_orders() {
    use grit_sumo::verify::props::goal_pairs;
    let m = model(&[
        (0, StraightOn, 0.3, leaf(0.5)),
        (0, TurnLeft, 0.3, leaf(0.5)),
        (1, TurnRight, 0.4, leaf(0.5)),
    ]);
    assert_eq!(
        goal_pairs(&m, &FamilyOptions::default()),
        vec![(0, 2), (1, 2), (2, 0), (2, 1)]
    );
    let opts = FamilyOptions {
        pairs: Some(vec![(2, 0)]),
        ..Default::default()
    };
    assert_eq!(goal_pairs(&m, &opts), vec![(2, 0), (0, 2)]);
}
