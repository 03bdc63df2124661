//! Training GRIT models, the grid search, and model files.

use grit_sumo::dataset::Row;
use grit_sumo::features::FEATURE_NAMES;
use grit_sumo::infer::{accuracy_and_true_goal_prob, Method};
use grit_sumo::scenario::{Goal, GoalType};
use grit_sumo::select::grid_search;
use grit_sumo::tree::likelihood::node_likelihood;
use grit_sumo::tree::synth::{goals_with_types, synthetic_rows};
use grit_sumo::tree::train::{fit_pairs, PairFit};
use grit_sumo::tree::{
    data_hash, default_hyper, train_model, FeatureOrder, GritModel, HyperParams, Tree, TreeError,
};

fn goals() -> Vec<Goal> {
    let mut g = goals_with_types(3, &[GoalType::TurnLeft, GoalType::StraightOn]);
    g[2].types = vec![GoalType::TurnRight];
    g
}

fn train_rows() -> Vec<Row> {
    synthetic_rows(&goals(), 150, 1, 7)
}

fn valid_rows() -> Vec<Row> {
    synthetic_rows(&goals(), 60, 2, 8)
}

#[test]
fn one_tree_per_configured_pair_with_grit_likelihoods() {
    let goals = goals();
    let train = train_rows();
    let hyper = HyperParams {
        ccp_alpha: 0.002,
        ..default_hyper()
    };
    let m = train_model("synthetic", &goals, &train, hyper, FeatureOrder::Deterministic).unwrap();
    let pairs: Vec<(usize, GoalType)> = m.trees.iter().map(|t| (t.goal, t.goal_type)).collect();
    assert_eq!(
        pairs,
        vec![
            (0, GoalType::TurnLeft),
            (0, GoalType::StraightOn),
            (1, GoalType::TurnLeft),
            (1, GoalType::StraightOn),
            (2, GoalType::TurnRight)
        ]
    );
    assert_eq!(m.hyper, hyper);
    assert_eq!(m.feature_names, FEATURE_NAMES.to_vec());
    assert_eq!(m.data_hash, data_hash(&train));
    for gt in &m.trees {
        let rows: Vec<&Row> = train
            .iter()
            .filter(|r| r.possible_goal == gt.goal && r.goal_type == gt.goal_type)
            .collect();
        let n = rows.len() as u32;
        let n_g = rows.iter().filter(|r| r.true_goal == r.possible_goal).count() as u32;
        let root = &gt.tree.nodes[0];
        assert_eq!((root.n_samples, root.n_goal), (n, n_g));
        assert_eq!(root.likelihood, 0.5);
        if n_g == 0 || n_g == n {
            assert_eq!(gt.tree.nodes.len(), 1);
            continue;
        }
        assert!(
            gt.tree.nodes.len() > 1,
            "tree of {} {} did not split",
            gt.goal,
            gt.goal_type
        );
        for (k, nd) in gt.tree.nodes.iter().enumerate().skip(1) {
            assert_eq!(
                nd.likelihood,
                node_likelihood(nd.n_samples, nd.n_goal, n, n_g, 1.0),
                "node {k}"
            );
        }
        // Every training row reaches a leaf whose counts include it.
        for r in rows {
            let leaf = &gt.tree.nodes[gt.tree.leaf(&r.features)];
            assert!(leaf.split.is_none() && leaf.n_samples > 0);
        }
    }
    // Priors: (count + 1) / (N_vehicles + 5) over the configured pairs.
    let vehicles: std::collections::BTreeSet<_> = train
        .iter()
        .map(|r| (r.episode, r.agent_id, r.true_goal, r.true_goal_type))
        .collect();
    for p in &m.priors {
        let c = vehicles
            .iter()
            .filter(|v| v.2 == p.goal && v.3 == p.goal_type)
            .count() as f64;
        assert_eq!(p.prior, (c + 1.0) / (vehicles.len() as f64 + 5.0));
    }
}

#[test]
fn trees_beat_the_prior_baseline_on_validation() {
    let m = train_model(
        "s",
        &goals(),
        &train_rows(),
        default_hyper(),
        FeatureOrder::Deterministic,
    )
    .unwrap();
    let valid = valid_rows();
    let (acc, ptrue) = accuracy_and_true_goal_prob(&m, &valid, Method::Grit).unwrap();
    let (acc0, ptrue0) = accuracy_and_true_goal_prob(&m, &valid, Method::NoDt).unwrap();
    println!("GRIT accuracy {acc:.3} (P true {ptrue:.3}); GRIT-no-DT {acc0:.3} ({ptrue0:.3})");
    assert!(acc > acc0 + 0.1, "GRIT {acc} vs no-DT {acc0}");
    assert!(ptrue > ptrue0);
}

#[test]
fn training_is_deterministic_and_hash_tracks_data() {
    let goals = goals();
    let train = train_rows();
    for order in [
        FeatureOrder::Deterministic,
        FeatureOrder::SklearnCompat { seed: 209652396 },
    ] {
        let a = train_model("s", &goals, &train, default_hyper(), order).unwrap();
        let b = train_model("s", &goals, &train, default_hyper(), order).unwrap();
        assert_eq!(
            serde_json::to_string(&a).unwrap(),
            serde_json::to_string(&b).unwrap()
        );
    }
    let mut changed = train.clone();
    changed[3].features[2] += 1e-9;
    assert_ne!(data_hash(&train), data_hash(&changed));
    assert_eq!(data_hash(&train), data_hash(&train_rows()));
}

#[test]
fn degenerate_pairs_get_the_constant_half_tree() {
    let goals = goals_with_types(2, &[GoalType::StraightOn, GoalType::UTurn]);
    let mut rows = synthetic_rows(&goals, 40, 1, 3);
    // No row of type u_turn (empty pairs); every vehicle heads for goal 0, so the straight_on
    // pairs are one-sided (goal 0 always positive, goal 1 never).
    rows.retain(|r| r.goal_type != GoalType::UTurn);
    for r in &mut rows {
        r.true_goal = 0;
    }
    let fits: Vec<PairFit> = fit_pairs(&goals, &rows, &default_hyper(), FeatureOrder::Deterministic).unwrap();
    let m = train_model("s", &goals, &rows, default_hyper(), FeatureOrder::Deterministic).unwrap();
    assert_eq!(m.trees.len(), 4);
    for (f, t) in fits.iter().zip(&m.trees) {
        assert!(f.cart.is_none(), "{} {}", f.goal, f.goal_type);
        assert_eq!(t.tree.nodes.len(), 1);
        assert_eq!(t.tree.nodes[0].likelihood, 0.5);
    }
    let uturn = m.tree(0, GoalType::UTurn).unwrap();
    assert_eq!(uturn.nodes[0].n_samples, 0);
}

#[test]
fn bad_training_input_is_a_typed_error() {
    let goals = goals();
    let mut rows = train_rows();
    rows[5].features[4] = f64::NAN;
    let e = train_model("s", &goals, &rows, default_hyper(), FeatureOrder::Deterministic).unwrap_err();
    assert!(matches!(e, TreeError::Data(_)));
    let msg = e.to_string();
    assert!(
        msg.contains("angle_in_lane") && msg.contains(&format!("agent {}", rows[5].agent_id)),
        "{msg}"
    );

    let mut rows = train_rows();
    rows[0].possible_goal = 9;
    let e = train_model("s", &goals, &rows, default_hyper(), FeatureOrder::Deterministic).unwrap_err();
    assert!(e.to_string().contains("3 goals"), "{e}");

    let bad = HyperParams {
        alpha: 0.0,
        ..default_hyper()
    };
    assert!(matches!(
        train_model("s", &goals, &train_rows(), bad, FeatureOrder::Deterministic),
        Err(TreeError::Param(_))
    ));
}

#[test]
fn grid_search_chooses_by_validation_accuracy() {
    let goals = goals();
    let (train, valid) = (train_rows(), valid_rows());
    let alphas = [0.1, 1.0, 10.0];
    let ccps = [0.0, 0.002, 0.01, 0.05];
    let r = grid_search(
        "s",
        &goals,
        &train,
        &valid,
        &alphas,
        &ccps,
        default_hyper(),
        FeatureOrder::Deterministic,
    )
    .unwrap();
    assert_eq!(r.table.len(), 12);
    for row in &r.table {
        println!(
            "alpha {:5} ccp {:6}: accuracy {:.4} P(true) {:.4} nodes {}",
            row.alpha, row.ccp_alpha, row.accuracy, row.true_goal_prob, row.n_nodes
        );
    }
    let best_acc = r
        .table
        .iter()
        .map(|p| p.accuracy)
        .fold(f64::NEG_INFINITY, f64::max);
    let chosen = r
        .table
        .iter()
        .find(|p| p.alpha == r.best.alpha && p.ccp_alpha == r.best.ccp_alpha)
        .unwrap();
    assert_eq!(chosen.accuracy, best_acc);
    for p in r.table.iter().filter(|p| p.accuracy == best_acc) {
        assert!(chosen.true_goal_prob >= p.true_goal_prob);
    }
    // The table's figures are what the model gives; the model carries the chosen values.
    let (acc, ptrue) = accuracy_and_true_goal_prob(&r.model, &valid, Method::Grit).unwrap();
    assert_eq!((acc, ptrue), (chosen.accuracy, chosen.true_goal_prob));
    assert_eq!(r.model.hyper, r.best);
    let direct = train_model("s", &goals, &train, r.best, FeatureOrder::Deterministic).unwrap();
    assert_eq!(direct, r.model);
    // More pruning never adds nodes.
    for a in alphas {
        let nodes: Vec<usize> = r
            .table
            .iter()
            .filter(|p| p.alpha == a)
            .map(|p| p.n_nodes)
            .collect();
        assert!(nodes.windows(2).all(|w| w[1] <= w[0]), "{nodes:?}");
    }
    let again = grid_search(
        "s",
        &goals,
        &train,
        &valid,
        &alphas,
        &ccps,
        default_hyper(),
        FeatureOrder::Deterministic,
    )
    .unwrap();
    assert_eq!(again, r);
    // A chosen value at its axis's end is named, one inside is not; a one-value axis never.
    let mut edge = r.clone();
    edge.best.alpha = 10.0;
    edge.best.ccp_alpha = 0.002;
    assert_eq!(edge.on_edge(), ["alpha 10 is the largest tried"]);
    edge.best.alpha = 1.0;
    assert!(edge.on_edge().is_empty());
    edge.best.ccp_alpha = 0.0;
    assert_eq!(edge.on_edge(), ["ccp_alpha 0 is the smallest tried"]);
    edge.table.retain(|p| p.ccp_alpha == 0.0);
    assert!(edge.on_edge().is_empty());
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn model_file_round_trips_bit_for_bit() {
    let m = train_model(
        "synthetic",
        &goals(),
        &train_rows(),
        default_hyper(),
        FeatureOrder::Deterministic,
    )
    .unwrap();
    let d = tmp();
    let p = d.path().join("models/synthetic.json");
    m.save(&p).unwrap();
    let back = GritModel::load(&p).unwrap();
    assert_eq!(back, m);
    for (a, b) in m.trees.iter().zip(&back.trees) {
        for (na, nb) in a.tree.nodes.iter().zip(&b.tree.nodes) {
            assert_eq!(na.likelihood.to_bits(), nb.likelihood.to_bits());
            if let (Some(sa), Some(sb)) = (na.split, nb.split) {
                assert_eq!(sa.threshold.to_bits(), sb.threshold.to_bits());
            }
        }
    }
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains("\n  \"schema_version\": 1"), "pretty JSON");
    m.save(&p).unwrap();
    assert_eq!(
        std::fs::read_to_string(&p).unwrap(),
        text,
        "same model, same bytes"
    );
}

fn write_edited(
    m: &GritModel,
    edit: impl FnOnce(&mut serde_json::Value),
) -> (tempfile::TempDir, std::path::PathBuf) {
    let d = tmp();
    let p = d.path().join("m.json");
    let mut v = serde_json::to_value(m).unwrap();
    edit(&mut v);
    std::fs::write(&p, serde_json::to_string(&v).unwrap()).unwrap();
    (d, p)
}

#[test]
fn invalid_model_files_are_refused_with_the_file_named() {
    let m = train_model(
        "s",
        &goals(),
        &train_rows(),
        default_hyper(),
        FeatureOrder::Deterministic,
    )
    .unwrap();
    type Edit = Box<dyn FnOnce(&mut serde_json::Value)>;
    let cases: Vec<(&str, Edit)> = vec![
        (
            "feature names",
            Box::new(|v| v["feature_names"].as_array_mut().unwrap().swap(2, 3)),
        ),
        (
            "feature names",
            Box::new(|v| {
                v["feature_names"]
                    .as_array_mut()
                    .unwrap()
                    .pop()
                    .map(|_| ())
                    .unwrap()
            }),
        ),
        ("schema version", Box::new(|v| v["schema_version"] = 99.into())),
        (
            "child index",
            Box::new(|v| v["trees"][0]["tree"]["nodes"][0]["split"]["true_child"] = 100000.into()),
        ),
        (
            "not in (0, 1)",
            Box::new(|v| v["trees"][0]["tree"]["nodes"][1]["likelihood"] = 1.0.into()),
        ),
        (
            "node 1: likelihood 0 is not in (0, 1)",
            Box::new(|v| v["trees"][0]["tree"]["nodes"][1]["likelihood"] = 0.0.into()),
        ),
        (
            "feature index",
            Box::new(|v| v["trees"][0]["tree"]["nodes"][0]["split"]["feature"] = 9.into()),
        ),
        ("not a GRIT model", Box::new(|v| v["trees"] = "nope".into())),
        (
            "duplicate tree",
            Box::new(|v| {
                let t = v["trees"][0].clone();
                v["trees"].as_array_mut().unwrap().push(t)
            }),
        ),
        (
            "implausible",
            Box::new(|v| v["priors"][0]["goal"] = 5000000.into()),
        ),
        ("has no trees", Box::new(|v| v["trees"] = serde_json::json!([]))),
        ("has no priors", Box::new(|v| v["priors"] = serde_json::json!([]))),
        (
            "has no prior",
            Box::new(|v| {
                let (g, t) = (v["trees"][0]["goal"].clone(), v["trees"][0]["goal_type"].clone());
                v["priors"]
                    .as_array_mut()
                    .unwrap()
                    .retain(|p| (&p["goal"], &p["goal_type"]) != (&g, &t));
            }),
        ),
        // Hyper-parameters no training takes (they were accepted).
        (
            "hyper: invalid hyper-parameter: alpha must be positive and finite, got 0",
            Box::new(|v| v["hyper"]["alpha"] = 0.0.into()),
        ),
        (
            "hyper: invalid hyper-parameter: alpha must be positive and finite, got -2",
            Box::new(|v| v["hyper"]["alpha"] = (-2.0).into()),
        ),
        (
            "hyper: invalid hyper-parameter: ccp_alpha must be non-negative and finite, got -1",
            Box::new(|v| v["hyper"]["ccp_alpha"] = (-1.0).into()),
        ),
        (
            "hyper: invalid hyper-parameter: max_depth must be at least 1",
            Box::new(|v| v["hyper"]["max_depth"] = 0.into()),
        ),
        (
            "hyper: invalid hyper-parameter: min_samples_leaf must be at least 1",
            Box::new(|v| v["hyper"]["min_samples_leaf"] = 0.into()),
        ),
        (
            "priors sum to 0",
            Box::new(|v| {
                for p in v["priors"].as_array_mut().unwrap() {
                    p["prior"] = 0.0.into();
                }
            }),
        ),
    ];
    for (expect, edit) in cases {
        let (_d, p) = write_edited(&m, edit);
        let e = GritModel::load(&p).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(&p.display().to_string()), "{msg}");
        assert!(msg.contains(expect), "expected '{expect}' in: {msg}");
    }
    // A pure node (every sample of it of the goal) is valid; one goal sample more is not.
    let n = m.trees[0].tree.nodes[1].n_samples;
    let (_d, p) = write_edited(&m, |v| v["trees"][0]["tree"]["nodes"][1]["n_goal"] = n.into());
    assert_eq!(GritModel::load(&p).unwrap().trees[0].tree.nodes[1].n_goal, n);
    let (_d, p) = write_edited(&m, |v| {
        v["trees"][0]["tree"]["nodes"][1]["n_goal"] = (n + 1).into()
    });
    let msg = GritModel::load(&p).unwrap_err().to_string();
    assert!(
        msg.contains(&format!("node 1: n_goal {} > n_samples {n}", n + 1)),
        "{msg}"
    );
    let missing = tmp().path().join("absent.json");
    let e = GritModel::load(&missing).unwrap_err();
    assert!(e.to_string().contains("absent.json"));
}

#[test]
fn grid_search_refuses_repeated_and_invalid_grid_values() {
    let goals = goals();
    let (train, valid) = (train_rows(), valid_rows());
    let search = |alphas: &[f64], ccps: &[f64]| {
        grid_search(
            "s",
            &goals,
            &train,
            &valid,
            alphas,
            ccps,
            default_hyper(),
            FeatureOrder::Deterministic,
        )
    };
    let cases: [(&[f64], &[f64], &str); 7] = [
        (&[0.1, 1.0, 0.1], &[0.0], "alpha 0.1 is given twice in the grid"),
        (
            &[1.0],
            &[0.0, 0.01, 0.01],
            "ccp_alpha 0.01 is given twice in the grid",
        ),
        // -0 and 0 are the same pruning.
        (&[1.0], &[0.0, -0.0], "ccp_alpha -0 is given twice in the grid"),
        (
            &[1.0, f64::NAN],
            &[0.0],
            "alpha must be positive and finite, got NaN",
        ),
        (&[-1.0], &[0.0], "alpha must be positive and finite, got -1"),
        (
            &[1.0],
            &[-0.5],
            "ccp_alpha must be non-negative and finite, got -0.5",
        ),
        (&[], &[0.0], "the grid needs at least one alpha and one ccp_alpha"),
    ];
    for (alphas, ccps, want) in cases {
        let e = search(alphas, ccps).expect_err(want);
        assert!(matches!(e, grit_sumo::Error::Tree(TreeError::Param(_))), "{e:?}");
        assert!(e.to_string().contains(want), "{alphas:?} × {ccps:?}: {e}");
        // The same check, on its own, gives the same error.
        let direct = grit_sumo::tree::train::check_grid(alphas, ccps).unwrap_err();
        assert_eq!(direct.to_string(), e.to_string());
    }
    // Distinct valid values pass, in any order.
    grit_sumo::tree::train::check_grid(&[2.0, 0.1, 1.0], &[0.01, 0.0]).unwrap();
    assert_eq!(search(&[2.0, 0.1], &[0.01, 0.0]).unwrap().table.len(), 4);
}

#[test]
fn an_alpha_too_small_or_too_large_for_floating_point_is_refused_not_saved() {
    // α = 1e-200 rounds pure leaves' likelihoods to exactly 1, α = 1e308 overflows them to
    // NaN (a model file holds `null`); both are valid α's to `check_alpha`. The grid search
    // and `grit train` accepted them and wrote a model that no command could load again.
    let goals = goals();
    let (train, valid) = (train_rows(), valid_rows());
    for (alpha, shown) in [
        (1e-200, "alpha 1e-200"),
        (1e308, "alpha 1e308"),
        (5e-324, "alpha 5e-324"),
    ] {
        let e = grid_search(
            "s",
            &goals,
            &train,
            &valid,
            &[1.0, alpha],
            &[0.0],
            default_hyper(),
            FeatureOrder::Deterministic,
        )
        .expect_err(shown);
        assert!(matches!(e, grit_sumo::Error::Tree(TreeError::Param(_))), "{e:?}");
        let m = e.to_string();
        assert!(m.contains(shown) && m.contains("is not in (0, 1)"), "{m}");
        let hyper = HyperParams {
            alpha,
            ..default_hyper()
        };
        let e = train_model("s", &goals, &train, hyper, FeatureOrder::Deterministic).unwrap_err();
        assert!(e.to_string().contains(shown), "{e}");
    }
    // The α's of the default grid and the reference's train as before.
    for alpha in [0.1, 1.0, 2.0] {
        let hyper = HyperParams {
            alpha,
            ..default_hyper()
        };
        train_model("s", &goals, &train, hyper, FeatureOrder::Deterministic)
            .unwrap()
            .validate()
            .unwrap();
    }
}

#[test]
fn priors_are_smoothed_with_one_whatever_the_trees_alpha() {
    // The reference's priors are (count + 1) / (N_vehicles + N_pairs); the grid's α is the
    // trees' Laplace smoothing only.
    let goals = goals();
    let train = train_rows();
    let expected = grit_sumo::tree::likelihood::priors(&goals, &train, 1.0);
    for alpha in [0.1, 2.0] {
        let hyper = HyperParams {
            alpha,
            ..default_hyper()
        };
        let m = train_model("s", &goals, &train, hyper, FeatureOrder::Deterministic).unwrap();
        assert_eq!(m.priors, expected, "alpha {alpha}");
    }
    // And those differ from priors smoothed with 0.1, so the check can fail.
    assert_ne!(grit_sumo::tree::likelihood::priors(&goals, &train, 0.1), expected);
}

/// `p(n|G) / (p(n|G) + p(n|¬G))` with `p(n|G) = (N_ng+α)/(N_g+α)` and
/// `p(n|¬G) = (N_n−N_ng+α)/(N−N_g+α)` (reference §7), written out by hand below.
#[test]
fn node_likelihood_follows_the_reference_for_any_alpha() {
    // N = 10, N_g = 2, node N_n = 3, N_ng = 2.
    // α = 2: p(n|G) = 4/4 = 1, p(n|¬G) = 3/10 → L = 1/1.3 = 10/13.
    let l = node_likelihood(3, 2, 10, 2, 2.0);
    assert!((l - 10.0 / 13.0).abs() < 1e-15, "{l}");
    // α = 0.5: p(n|G) = 2.5/2.5 = 1, p(n|¬G) = 1.5/8.5 = 3/17 → L = 17/20.
    let l = node_likelihood(3, 2, 10, 2, 0.5);
    assert!((l - 0.85).abs() < 1e-15, "{l}");
    // α = 3, a node with no positives: N_n = 4, N_ng = 0 → p(n|G) = 3/5, p(n|¬G) = 7/11
    // → L = (3/5) / (3/5 + 7/11) = 33/68.
    let l = node_likelihood(4, 0, 10, 2, 3.0);
    assert!((l - 33.0 / 68.0).abs() < 1e-15, "{l}");
}

/// A one-split CART tree on feature 1 of two, threshold 0.5, over four training rows whose
/// feature 1 is 0.2, 0.5, 0.7, 0.9 (labels F, T, F, F); feature 0 (9, −9, −9, −9) would
/// route them differently, so a walk reading the wrong column counts other rows.
fn one_split_cart() -> (grit_sumo::tree::cart::CartTree, Vec<f64>, Vec<bool>) {
    use grit_sumo::tree::cart::{CartNode, CartSplit, CartTree};
    let node = |split, n: usize, depth| CartNode {
        split,
        n_node_samples: n,
        weighted_n_node_samples: n as f64,
        impurity: 0.0,
        class_weight_sums: [n as f64, 0.0],
        depth,
    };
    let cart = CartTree {
        nodes: vec![
            node(
                Some(CartSplit {
                    feature: 1,
                    threshold: 0.5,
                    left: 1,
                    right: 2,
                }),
                4,
                0,
            ),
            node(None, 2, 1),
            node(None, 2, 1),
        ],
        n_features: 2,
    };
    let x = vec![9.0, 0.2, -9.0, 0.5, -9.0, 0.7, -9.0, 0.9];
    let y = vec![false, true, false, false];
    (cart, x, y)
}

#[test]
fn grit_tree_routes_training_rows_by_x_greater_than_t() {
    use grit_sumo::tree::likelihood::{grit_tree, relikelihood};
    // x > t is the true child (sklearn's right); 0.5, on the threshold, goes to the false
    // child. False child: rows 0.2 (F), 0.5 (T) → N_n = 2, N_ng = 1; true child: 0.7, 0.9
    // (F, F) → N_n = 2, N_ng = 0; N = 4, N_g = 1.
    let (cart, x, y) = one_split_cart();
    let t = grit_tree(&cart, &x, &y, 1.0);
    let s = t.nodes[0].split.unwrap();
    assert_eq!(
        (s.feature, s.threshold, s.true_child, s.false_child),
        (1, 0.5, 2, 1)
    );
    let counts: Vec<(u32, u32)> = t.nodes.iter().map(|n| (n.n_samples, n.n_goal)).collect();
    assert_eq!(counts, vec![(4, 1), (2, 1), (2, 0)]);
    // α = 1. False child: p(n|G) = 2/2, p(n|¬G) = 2/4 → L = 1/1.5 = 2/3.
    // True child: p(n|G) = 1/2, p(n|¬G) = 3/4 → L = 0.5/1.25 = 0.4. Root 0.5 exactly.
    assert_eq!(t.nodes[0].likelihood, 0.5);
    assert!((t.nodes[1].likelihood - 2.0 / 3.0).abs() < 1e-15);
    assert!((t.nodes[2].likelihood - 0.4).abs() < 1e-15);
    // Recomputed for α = 2 from the stored counts. False child: p(n|G) = 3/3,
    // p(n|¬G) = 3/5 → L = 5/8; true child: p(n|G) = 2/3, p(n|¬G) = 4/5 → L = 5/11.
    let mut r = t.clone();
    relikelihood(&mut r, 2.0);
    assert_eq!(r.nodes[0].likelihood, 0.5);
    assert!((r.nodes[1].likelihood - 5.0 / 8.0).abs() < 1e-15);
    assert!((r.nodes[2].likelihood - 5.0 / 11.0).abs() < 1e-15);
    assert_eq!(r, grit_tree(&cart, &x, &y, 2.0));
    // Inference routes as training did: on the threshold to the false child, above it to the
    // true one, and one split is depth 1.
    let mut at = [0.0; 9];
    at[1] = 0.5;
    assert_eq!((t.leaf(&at), t.likelihood(&at)), (1, t.nodes[1].likelihood));
    at[1] = 0.5f64.next_up();
    assert_eq!((t.leaf(&at), t.likelihood(&at)), (2, t.nodes[2].likelihood));
    assert_eq!(t.depth(), 1);
}

#[test]
fn a_ccp_alpha_of_zero_prunes_nothing_not_even_a_split_without_gain() {
    // one_split_cart's impurities are all 0, so its split has effective alpha 0: minimal
    // cost-complexity pruning at 0 would remove it, but ccp_alpha = 0 means no pruning, as in
    // sklearn. Any positive ccp_alpha prunes it.
    let (cart, x, y) = one_split_cart();
    let fit = PairFit {
        goal: 0,
        goal_type: GoalType::TurnLeft,
        x,
        y,
        cart: Some(cart),
    };
    assert_eq!(fit.grit_tree(0.0, 1.0).nodes.len(), 3);
    assert_eq!(fit.grit_tree(1e-12, 1.0).nodes.len(), 1);
    // Without a CART tree (empty or one-sided data) the tree is the constant 0.5 with the
    // pair's counts.
    let constant = PairFit { cart: None, ..fit }.grit_tree(0.0, 1.0);
    assert_eq!(constant, Tree::constant(0.5, 4, 1));
}

#[test]
fn depth_counts_the_edges_of_the_longest_root_to_leaf_path() {
    use grit_sumo::tree::{Node, Split};
    let split = |feature, true_child, false_child| Node {
        split: Some(Split {
            feature,
            threshold: 0.0,
            true_child,
            false_child,
        }),
        ..Tree::constant(0.5, 4, 2).nodes[0].clone()
    };
    let leaf = || Tree::constant(0.5, 1, 1).nodes[0].clone();
    assert_eq!(Tree::constant(0.5, 1, 0).depth(), 0);
    // 0 → (1 leaf, 2 → (3 → (4, 5), 6)): the longest path 0-2-3-4 has three edges, on the
    // false side of the root and the true side of node 2.
    let t = Tree {
        nodes: vec![
            split(0, 1, 2),
            leaf(),
            split(1, 3, 6),
            split(2, 4, 5),
            leaf(),
            leaf(),
            leaf(),
        ],
    };
    assert_eq!(t.depth(), 3);
    // The same tree mirrored: the deep branch on the root's true side.
    let m = Tree {
        nodes: vec![
            split(0, 2, 1),
            leaf(),
            split(1, 6, 3),
            split(2, 5, 4),
            leaf(),
            leaf(),
            leaf(),
        ],
    };
    assert_eq!(m.depth(), 3);
}

#[test]
fn priors_count_vehicles_per_episode() {
    // The same track id in two recordings is two vehicles (reference §7: unique (episode,
    // agent_id, true_goal, true_goal_type)). G0 [turn_left], G1 [turn_right]; agent 1 of
    // episodes 1 and 2 → G0, agent 2 of episode 1 → G1: N_vehicles = 3, N_pairs = 2,
    // π(G0) = (2+1)/5, π(G1) = (1+1)/5.
    let mut goals = goals_with_types(2, &[GoalType::TurnLeft]);
    goals[1].types = vec![GoalType::TurnRight];
    let row = |episode: u32, agent: u32, tg: usize, tt: GoalType| Row {
        features: [0.0; 9],
        goal_type: tt,
        agent_id: agent,
        possible_goal: tg,
        true_goal: tg,
        true_goal_type: tt,
        frame_id: 0,
        initial_frame_id: 0,
        fraction_observed: 0.0,
        episode,
    };
    let rows = vec![
        row(1, 1, 0, GoalType::TurnLeft),
        row(2, 1, 0, GoalType::TurnLeft),
        row(1, 2, 1, GoalType::TurnRight),
        row(1, 2, 1, GoalType::TurnRight),
    ];
    let p = grit_sumo::tree::likelihood::priors(&goals, &rows, 1.0);
    let v: Vec<f64> = p.iter().map(|p| p.prior).collect();
    assert_eq!(v, vec![3.0 / 5.0, 2.0 / 5.0]);
    // A model's prior lookup: by goal and type together, 0 for a pair not configured.
    let m = GritModel {
        priors: p,
        ..train_model("s", &goals, &rows, default_hyper(), FeatureOrder::Deterministic).unwrap()
    };
    assert_eq!(m.prior(0, GoalType::TurnLeft), 3.0 / 5.0);
    assert_eq!(m.prior(1, GoalType::TurnRight), 2.0 / 5.0);
    assert_eq!(m.prior(0, GoalType::TurnRight), 0.0);
    assert_eq!(m.prior(1, GoalType::TurnLeft), 0.0);
    assert_eq!(m.prior(2, GoalType::TurnLeft), 0.0);
}

#[test]
fn the_synthetic_generator_keeps_its_documented_shape() {
    let goals = goals();
    let rows = synthetic_rows(&goals, 30, 4, 21);
    assert_eq!(rows, synthetic_rows(&goals, 30, 4, 21));
    assert_ne!(rows, synthetic_rows(&goals, 30, 4, 22));
    assert_ne!(rows, synthetic_rows(&goals, 30, 5, 21));
    assert!(synthetic_rows(&goals[..1], 30, 4, 21).is_empty());
    let mut agents: Vec<u32> = rows.iter().map(|r| r.agent_id).collect();
    agents.dedup();
    assert_eq!(agents, (1..=30).collect::<Vec<u32>>());
    for a in 1..=30u32 {
        let mine: Vec<&Row> = rows.iter().filter(|r| r.agent_id == a).collect();
        let mut fracs: Vec<f64> = mine.iter().map(|r| r.fraction_observed).collect();
        fracs.dedup();
        let want: Vec<f64> = (0..=10).map(|k| k as f64 / 10.0).collect();
        assert_eq!(fracs, want, "vehicle {a}");
        let at0: Vec<&&Row> = mine.iter().filter(|r| r.fraction_observed == 0.0).collect();
        assert!(at0.len() >= 2, "vehicle {a}: {} goals at fraction 0", at0.len());
        let t = mine[0].true_goal;
        assert!(at0.iter().any(|r| r.possible_goal == t), "vehicle {a}");
        for r in &mine {
            assert_eq!((r.true_goal, r.episode), (t, 4));
            assert_eq!(r.initial_frame_id, 100 * a);
            assert!(goals[r.possible_goal].types.contains(&r.goal_type), "{r:?}");
            assert!(goals[t].types.contains(&r.true_goal_type), "{r:?}");
            assert!(r.features[1] == 0.0 || r.features[1] == 1.0, "{r:?}");
            assert!(r.features.iter().all(|v| v.is_finite()), "{r:?}");
            assert!(r.features[0] >= 0.0 && r.features[2] >= 0.0, "{r:?}");
        }
        // The true goal's row is there at every sample.
        for f in &want {
            assert!(mine
                .iter()
                .any(|r| r.fraction_observed == *f && r.possible_goal == t));
        }
    }
    // Late in the trajectory some wrong goals drop out.
    assert!((1..=30u32).any(|a| {
        let n = |f: f64| {
            rows.iter()
                .filter(|r| r.agent_id == a && r.fraction_observed == f)
                .count()
        };
        n(1.0) < n(0.0)
    }));
    // Both sides of the front-vehicle and oncoming defaults occur.
    assert!(rows
        .iter()
        .any(|r| r.features[5] == 100.0 && r.features[6] == 20.0));
    assert!(rows.iter().any(|r| r.features[5] != 100.0));
    assert!(rows
        .iter()
        .any(|r| r.goal_type == GoalType::TurnLeft && r.features[7] != 100.0));
    assert!(rows
        .iter()
        .all(|r| r.goal_type == GoalType::TurnLeft || r.features[7] == 100.0));
}
