//! The posterior of paper eq. (1) and GRIT-no-DT on hand-built models with known answers.

#[path = "support/rng.rs"]
mod rng;

use grit_sumo::dataset::Row;
use grit_sumo::infer::{
    accuracy_and_true_goal_prob, posterior, predicted_goal, Candidate, InferError, Method, Recogniser,
};
use grit_sumo::scenario::GoalType;
use grit_sumo::tree::synth::{goals_with_types, synthetic_rows};
use grit_sumo::tree::{
    default_hyper, train_model, FeatureOrder, GoalTree, GritModel, Node, Prior, Split, Tree,
    MODEL_SCHEMA_VERSION,
};

const ANGLE: usize = 4;

fn leaf(l: f64) -> Node {
    Node {
        split: None,
        n_samples: 1,
        n_goal: 0,
        weighted: [0.0, 0.0],
        impurity: 0.0,
        likelihood: l,
    }
}

/// `angle_in_lane > 0.1` → `hi`, else `lo`.
fn angle_tree(hi: f64, lo: f64) -> Tree {
    let mut root = leaf(0.5);
    root.split = Some(Split {
        feature: ANGLE,
        threshold: 0.1,
        true_child: 1,
        false_child: 2,
    });
    Tree {
        nodes: vec![root, leaf(hi), leaf(lo)],
    }
}

/// G0 straight_on: tree (0.2 / 0.8), prior 0.6; G1 turn_left: tree (0.9 / 0.3), prior 0.3;
/// G2 turn_right: no tree, prior 0.1; G2 straight_on: tree but prior 0 (not configured).
fn model() -> GritModel {
    GritModel {
        schema_version: MODEL_SCHEMA_VERSION,
        scenario: "hand".into(),
        feature_names: grit_sumo::features::FEATURE_NAMES
            .iter()
            .map(|s| s.to_string())
            .collect(),
        hyper: default_hyper(),
        priors: vec![
            Prior {
                goal: 0,
                goal_type: GoalType::StraightOn,
                prior: 0.6,
            },
            Prior {
                goal: 1,
                goal_type: GoalType::TurnLeft,
                prior: 0.3,
            },
            Prior {
                goal: 2,
                goal_type: GoalType::TurnRight,
                prior: 0.1,
            },
        ],
        trees: vec![
            GoalTree {
                goal: 0,
                goal_type: GoalType::StraightOn,
                tree: angle_tree(0.2, 0.8),
            },
            GoalTree {
                goal: 1,
                goal_type: GoalType::TurnLeft,
                tree: angle_tree(0.9, 0.3),
            },
            GoalTree {
                goal: 2,
                goal_type: GoalType::StraightOn,
                tree: angle_tree(0.9, 0.9),
            },
        ],
        data_hash: String::new(),
    }
}

fn cand(goal: usize, t: GoalType, angle: f64) -> Candidate {
    let mut features = [0.0; 9];
    features[ANGLE] = angle;
    Candidate {
        goal,
        goal_type: t,
        features,
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[test]
fn posterior_is_prior_times_leaf_likelihood_normalised() {
    let m = model();
    // Angle 0: scores 0.6·0.8 = 0.48, 0.3·0.3 = 0.09 → 0.48/0.57, 0.09/0.57.
    let c = [
        cand(0, GoalType::StraightOn, 0.0),
        cand(1, GoalType::TurnLeft, 0.0),
    ];
    let p = posterior(&m, &c, Method::Grit).unwrap();
    assert!(
        close(p.probs[0], 0.48 / 0.57) && close(p.probs[1], 0.09 / 0.57),
        "{:?}",
        p.probs
    );
    assert_eq!(p.predicted(), 0);
    assert!(!p.uniform_fallback);
    // Angle 0.2 (> 0.1, the true branch): 0.6·0.2 = 0.12, 0.3·0.9 = 0.27.
    let c = [
        cand(0, GoalType::StraightOn, 0.2),
        cand(1, GoalType::TurnLeft, 0.2),
    ];
    let p = posterior(&m, &c, Method::Grit).unwrap();
    assert!(close(p.probs[0], 0.12 / 0.39) && close(p.probs[1], 0.27 / 0.39));
    assert_eq!(p.predicted(), 1);
    // Exactly on the threshold goes to the false branch (x > t is false).
    let c = [
        cand(0, GoalType::StraightOn, 0.1),
        cand(1, GoalType::TurnLeft, 0.1),
    ];
    assert!(close(
        posterior(&m, &c, Method::Grit).unwrap().probs[0],
        0.48 / 0.57
    ));
}

#[test]
fn missing_tree_is_half_and_unconfigured_type_is_zero() {
    let m = model();
    // G2 turn_right has a prior but no tree → L = 0.5: score 0.05.
    let c = [
        cand(0, GoalType::StraightOn, 0.0),
        cand(2, GoalType::TurnRight, 0.0),
    ];
    let p = posterior(&m, &c, Method::Grit).unwrap();
    assert_eq!(p.likelihoods[1], 0.5);
    assert!(close(p.probs[1], 0.05 / 0.53));
    // G2 straight_on has a tree but no prior → probability 0, never NaN.
    let c = [
        cand(0, GoalType::StraightOn, 0.0),
        cand(2, GoalType::StraightOn, 0.0),
    ];
    let p = posterior(&m, &c, Method::Grit).unwrap();
    assert_eq!(p.probs, vec![1.0, 0.0]);
    // A goal the model has never heard of: prior 0.
    let c = [cand(0, GoalType::StraightOn, 0.0), cand(7, GoalType::UTurn, 0.0)];
    assert_eq!(posterior(&m, &c, Method::Grit).unwrap().probs, vec![1.0, 0.0]);
}

#[test]
fn all_zero_scores_fall_back_to_uniform_and_flag_it() {
    let m = model();
    let c = [
        cand(0, GoalType::UTurn, 0.0),
        cand(2, GoalType::StraightOn, 0.0),
        cand(5, GoalType::TurnLeft, 0.0),
    ];
    let p = posterior(&m, &c, Method::Grit).unwrap();
    assert!(p.uniform_fallback);
    assert_eq!(p.probs, vec![1.0 / 3.0; 3]);
    assert_eq!(p.predicted(), 0, "ties go to the lowest goal index");
}

#[test]
fn scores_too_small_for_f64_give_the_exact_posterior_on_every_path() {
    // Priors scaled by 1e-320 (valid: in [0, 1], positive sum) are subnormal, with a few bits
    // of precision, and their products with likelihoods of 0.8 or 0.3 more so; times 1e-30
    // they are 0. The posterior was imprecise (by about 1e-3), then uniform (flagged as if no
    // goal had a prior). Bayes' rule does not change when every prior is scaled by one factor,
    // so it must be the posterior of priors 0.6, 0.3, 0.1.
    let mut m = model();
    for p in &mut m.priors {
        p.prior *= 1e-320;
    }
    // The hand model's G2 straight_on tree has no prior; a prior of 0 makes the model valid.
    m.priors.push(Prior {
        goal: 2,
        goal_type: GoalType::StraightOn,
        prior: 0.0,
    });
    m.validate().unwrap();
    let r = Recogniser::new(&m);
    let c = [
        cand(0, GoalType::StraightOn, 0.0),
        cand(1, GoalType::TurnLeft, 0.0),
        cand(2, GoalType::TurnRight, 0.0),
        cand(3, GoalType::UTurn, 0.0),
    ];
    let gt: Vec<(usize, GoalType)> = c.iter().map(|c| (c.goal, c.goal_type)).collect();
    // The stored priors are not 0.6e-320 … exactly (subnormals have few bits); scaled by
    // 2^1000, exactly, they are normal numbers whose products are the exact scores:
    // π·0.8, π·0.3, π·0.5 (no tree), 0 (no prior).
    let scaled: Vec<f64> = m.priors[..3].iter().map(|p| p.prior * 2f64.powi(1000)).collect();
    assert!(
        (scaled[0] / scaled[2] - 6.0).abs() > 1e-6,
        "meant to be imprecise subnormals"
    );
    let s = [scaled[0] * 0.8, scaled[1] * 0.3, scaled[2] * 0.5];
    let z: f64 = s.iter().sum();
    let want = [s[0] / z, s[1] / z, s[2] / z, 0.0];
    let z: f64 = scaled.iter().sum();
    let nodt = [scaled[0] / z, scaled[1] / z, scaled[2] / z, 0.0];
    for (method, want) in [(Method::Grit, want), (Method::NoDt, nodt)] {
        let p = r.posterior(&c, method).unwrap();
        assert!(!p.uniform_fallback, "{method:?}");
        let mut buf = Vec::new();
        r.probs_into(&c, method, &mut buf).unwrap();
        let mut lazy = Vec::new();
        r.probs_lazy(&gt, method, |j, f| c[j].features[f], &mut lazy)
            .unwrap();
        for probs in [&p.probs, &buf, &lazy] {
            for (q, w) in probs.iter().zip(want) {
                assert!((q - w).abs() < 1e-12, "{method:?}: {probs:?} vs {want:?}");
            }
        }
        assert_eq!(p.predicted(), 0);
    }
    // Likelihoods of 1e-30 on top: every product is 0 in f64, the posterior the same.
    for t in &mut m.trees {
        for nd in &mut t.tree.nodes {
            nd.likelihood *= 1e-30;
        }
    }
    m.validate().unwrap();
    let r = Recogniser::new(&m);
    let c2 = &c[..2];
    let p = r.posterior(c2, Method::Grit).unwrap();
    assert!(!p.uniform_fallback);
    let z = s[0] + s[1];
    assert!(
        close(p.probs[0], s[0] / z) && close(p.probs[1], s[1] / z),
        "{:?}",
        p.probs
    );
    // Only when no goal has a prior is the posterior uniform.
    let p = r.posterior(&c[3..], Method::Grit).unwrap();
    assert!(p.uniform_fallback);
    assert_eq!(p.probs, vec![1.0]);
}

#[test]
fn no_dt_renormalises_priors_over_reachable_goals() {
    let m = model();
    let c = [
        cand(1, GoalType::TurnLeft, 0.5),
        cand(2, GoalType::TurnRight, -0.5),
    ];
    let p = posterior(&m, &c, Method::NoDt).unwrap();
    assert!(
        close(p.probs[0], 0.75) && close(p.probs[1], 0.25),
        "{:?}",
        p.probs
    );
    assert!(p.likelihoods.iter().all(|&l| l == 0.5));
}

#[test]
fn bad_samples_are_typed_errors() {
    let m = model();
    let r = Recogniser::new(&m);
    assert!(matches!(
        r.posterior(&[], Method::Grit),
        Err(InferError::Empty { .. })
    ));
    let dup = [
        cand(0, GoalType::StraightOn, 0.0),
        cand(0, GoalType::TurnLeft, 0.0),
    ];
    assert!(matches!(
        r.posterior(&dup, Method::Grit),
        Err(InferError::DuplicateGoal { goal: 0, .. })
    ));
    let nan = [cand(0, GoalType::StraightOn, f64::NAN)];
    let e = r.posterior(&nan, Method::Grit).unwrap_err();
    assert!(e.to_string().contains("angle_in_lane"), "{e}");
}

#[test]
fn batch_groups_rows_by_sample_and_matches_single_posteriors() {
    let goals = goals_with_types(3, &[GoalType::TurnLeft, GoalType::StraightOn]);
    let train = synthetic_rows(&goals, 80, 1, 11);
    let m = train_model("s", &goals, &train, default_hyper(), FeatureOrder::Deterministic).unwrap();
    let mut test = synthetic_rows(&goals, 20, 3, 12);
    test.reverse(); // order of rows must not matter
    let r = Recogniser::new(&m);
    let batch = r.batch(&test, Method::Grit).unwrap();
    let mut keys: Vec<(u32, u32, u32)> = test.iter().map(|r| (r.episode, r.agent_id, r.frame_id)).collect();
    keys.sort_unstable();
    keys.dedup();
    assert_eq!(batch.len(), keys.len());
    for (s, k) in batch.iter().zip(&keys) {
        assert_eq!((s.episode, s.agent_id, s.frame_id), *k);
        let mut rows: Vec<&Row> = test
            .iter()
            .filter(|r| (r.episode, r.agent_id, r.frame_id) == *k)
            .collect();
        rows.sort_by_key(|r| r.possible_goal);
        let cands: Vec<Candidate> = rows.iter().map(|&r| Candidate::from(r)).collect();
        let single = r.posterior(&cands, Method::Grit).unwrap();
        assert_eq!(s.posterior, single);
        assert!(s.posterior.goals.windows(2).all(|w| w[0] < w[1]));
        assert!((s.posterior.probs.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(s.true_goal, rows[0].true_goal);
    }
    // Bad row in a batch names the sample.
    test[0].features[0] = f64::INFINITY;
    let e = r.batch(&test, Method::Grit).unwrap_err().to_string();
    assert!(
        e.contains(&format!("agent {}", test[0].agent_id)) && e.contains("path_to_goal_length"),
        "{e}"
    );
}

#[test]
fn lazy_and_buffered_posteriors_equal_the_full_posterior() {
    // The committed roundabout model, features drawn at random: `probs_into` and `probs_lazy`
    // (features fetched only where a tree walk needs them) give `posterior().probs` bit for
    // bit, with both methods; the lazy walk never asks GRIT-no-DT for a feature; the
    // likelihoods are those of the model's trees.
    let path = grit_sumo::util::repo_dir().join("models/roundabout.json");
    let m = GritModel::load(&path).unwrap();
    let r = Recogniser::new(&m);
    let mut next = rng::uniform(0x9e37_79b9_7f4a_7c15u64);
    let types = [
        GoalType::StraightOn,
        GoalType::TurnLeft,
        GoalType::TurnRight,
        GoalType::UTurn,
    ];
    let (mut a, mut b) = (Vec::new(), Vec::new());
    let mut asked_some = false;
    for _ in 0..2000 {
        let n = 1 + (next() * 4.0) as usize;
        let cands: Vec<Candidate> = (0..n)
            .map(|g| Candidate {
                goal: g,
                goal_type: types[(next() * 4.0) as usize % 4],
                features: [
                    next() * 120.0,
                    (next() > 0.5) as u8 as f64,
                    next() * 15.0,
                    next() * 6.0 - 3.0,
                    next() - 0.5,
                    next() * 100.0,
                    next() * 20.0,
                    next() * 120.0 - 20.0,
                    next() * 20.0,
                ],
            })
            .collect();
        let gt: Vec<(usize, GoalType)> = cands.iter().map(|c| (c.goal, c.goal_type)).collect();
        for method in [Method::Grit, Method::NoDt] {
            let full = r.posterior(&cands, method).unwrap();
            // The recogniser's flattened trees reach the leaves `Tree::likelihood` reaches.
            for (c, l) in cands.iter().zip(&full.likelihoods) {
                let want = match (method, m.tree(c.goal, c.goal_type)) {
                    (Method::Grit, Some(t)) => t.likelihood(&c.features),
                    _ => 0.5,
                };
                assert_eq!(l.to_bits(), want.to_bits(), "goal {} {:?}", c.goal, c.goal_type);
            }
            r.probs_into(&cands, method, &mut a).unwrap();
            r.probs_lazy(
                &gt,
                method,
                |j, f| {
                    assert_eq!(method, Method::Grit, "GRIT-no-DT asked for a feature");
                    asked_some = true;
                    cands[j].features[f]
                },
                &mut b,
            )
            .unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&a), bits(&full.probs));
            assert_eq!(bits(&b), bits(&full.probs));
        }
    }
    assert!(asked_some);
    // A non-finite feature reached by a walk is an error, as in `posterior`.
    let gt = [(0usize, GoalType::StraightOn), (1, GoalType::TurnLeft)];
    let e = r
        .probs_lazy(&gt, Method::Grit, |_, _| f64::NAN, &mut b)
        .unwrap_err();
    assert!(matches!(e, InferError::NonFinite { .. }), "{e}");
    // A plan of the pairs, kept and reused, gives the same posterior as `probs_lazy`; planning
    // an empty list or a repeated goal is an error.
    let mut plan = Vec::new();
    r.plan(&gt, &mut plan).unwrap();
    for _ in 0..50 {
        let f: Vec<[f64; 9]> = (0..2).map(|_| std::array::from_fn(|_| next() * 50.0)).collect();
        r.probs_lazy(&gt, Method::Grit, |j, k| f[j][k], &mut a).unwrap();
        r.probs_planned(&plan, Method::Grit, |j, k| f[j][k], &mut b)
            .unwrap();
        assert_eq!(a, b);
    }
    assert!(matches!(r.plan(&[], &mut plan), Err(InferError::Empty { .. })));
    let dup = [(1usize, GoalType::StraightOn), (1, GoalType::TurnLeft)];
    assert!(matches!(
        r.plan(&dup, &mut plan),
        Err(InferError::DuplicateGoal { goal: 1, .. })
    ));
}

#[test]
fn ties_go_to_the_lowest_goal_index_whatever_the_candidates_order() {
    // `predicted` is the argmax of the posterior; on a tie, the lowest goal index (reference
    // §8.2), not the first candidate. All scores 0 → uniform: goals listed 5, 2, 0, 3.
    let m = model();
    let c = [
        cand(5, GoalType::TurnLeft, 0.0),
        cand(2, GoalType::StraightOn, 0.0),
        cand(0, GoalType::UTurn, 0.0),
        cand(3, GoalType::TurnRight, 0.0),
    ];
    let p = posterior(&m, &c, Method::Grit).unwrap();
    assert!(p.uniform_fallback);
    assert_eq!(p.predicted(), 0);
    // The same on bare vectors: a tie between the 2nd and 3rd positions, higher index first.
    assert_eq!(predicted_goal(&[3, 4, 1], &[0.2, 0.4, 0.4]), 1);
    assert_eq!(predicted_goal(&[3, 1, 4], &[0.4, 0.4, 0.2]), 1);
    // No tie: the most probable goal wins even when a lower goal index comes later.
    assert_eq!(predicted_goal(&[1, 0], &[0.7, 0.3]), 1);
    assert_eq!(predicted_goal(&[0, 1], &[0.3, 0.7]), 1);
    assert_eq!(predicted_goal(&[2, 0, 1], &[0.1, 0.3, 0.6]), 1);
}

#[test]
fn posterior_entropy_is_minus_sum_p_ln_p_with_0_ln_0_zero() {
    let m = model();
    // GRIT-no-DT over G1 turn_left (prior 0.3) and G2 turn_right (0.1): P = 3/4, 1/4.
    let c = [
        cand(1, GoalType::TurnLeft, 0.0),
        cand(2, GoalType::TurnRight, 0.0),
    ];
    let p = posterior(&m, &c, Method::NoDt).unwrap();
    let want = -(0.75f64 * 0.75f64.ln() + 0.25 * 0.25f64.ln());
    assert!(close(p.entropy(), want), "{} vs {want}", p.entropy());
    // A goal with probability 0 (no prior) adds nothing: a certain posterior has entropy 0.
    let c = [
        cand(0, GoalType::StraightOn, 0.0),
        cand(2, GoalType::StraightOn, 0.0),
    ];
    let p = posterior(&m, &c, Method::Grit).unwrap();
    assert_eq!(p.probs, vec![1.0, 0.0]);
    assert_eq!(p.entropy(), 0.0);
    // Uniform over three goals: ln 3.
    let c = [
        cand(0, GoalType::UTurn, 0.0),
        cand(2, GoalType::StraightOn, 0.0),
        cand(5, GoalType::TurnLeft, 0.0),
    ];
    let p = posterior(&m, &c, Method::Grit).unwrap();
    assert!(close(p.entropy(), 3f64.ln()));
}

#[test]
fn validation_metrics_are_means_over_samples() {
    // Three samples of the hand model over G0 straight_on and G1 turn_left, true goal G0:
    // angle 0 → P(G0) = 0.48/0.57 (predicted G0), twice (two frames); angle 0.2 →
    // P(G0) = 0.12/0.39 (predicted G1). Accuracy 2/3, mean P(true goal) the mean of the three.
    let m = model();
    let row = |frame: u32, goal: usize, t: GoalType, angle: f64| {
        let mut features = [0.0; 9];
        features[ANGLE] = angle;
        Row {
            features,
            goal_type: t,
            agent_id: 7,
            possible_goal: goal,
            true_goal: 0,
            true_goal_type: GoalType::StraightOn,
            frame_id: frame,
            initial_frame_id: 0,
            fraction_observed: 0.0,
            episode: 1,
        }
    };
    let mut rows = Vec::new();
    for (frame, angle) in [(10, 0.0), (20, 0.2), (30, 0.0)] {
        rows.push(row(frame, 0, GoalType::StraightOn, angle));
        rows.push(row(frame, 1, GoalType::TurnLeft, angle));
    }
    let (acc, ptrue) = accuracy_and_true_goal_prob(&m, &rows, Method::Grit).unwrap();
    assert!(close(acc, 2.0 / 3.0), "{acc}");
    let want = (2.0 * 0.48 / 0.57 + 0.12 / 0.39) / 3.0;
    assert!(close(ptrue, want), "{ptrue} vs {want}");
    // GRIT-no-DT: P(G0) = 0.6/0.9 at every sample, always predicted.
    let (acc, ptrue) = accuracy_and_true_goal_prob(&m, &rows, Method::NoDt).unwrap();
    assert!(close(acc, 1.0) && close(ptrue, 2.0 / 3.0), "{acc} {ptrue}");
    // No rows: undefined, not 0.
    let (acc, ptrue) = accuracy_and_true_goal_prob(&m, &[], Method::Grit).unwrap();
    assert!(acc.is_nan() && ptrue.is_nan());
}
