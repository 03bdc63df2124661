//! Oracle test: our CART against scikit-learn 1.9.1's `DecisionTreeClassifier` on the committed
//! fixtures in `tests/data/sklearn/` (written by `tools/gen_sklearn_fixtures.py`).
//!
//! Nodes are compared in pre-order: feature and threshold exactly, `n_node_samples` exactly,
//! weighted counts, impurity and class fractions to 1e-9 relative. Tie tolerance (only for
//! fixtures marked `tie_tolerant`, and for the deterministic feature order): where the two
//! trees split a node differently, both splits must have the same proxy improvement
//! `−W_R·imp_R − W_L·imp_L` on that node's samples (1e-12 relative, computed naively here);
//! the two subtrees below are then not compared. Likewise a pure node (a class fraction below
//! 1e-12) that one tree splits and the other does not: its impurity is a rounding residue
//! around `f64::EPSILON` whose value depends on the order in which weights were summed.

use grit_sumo::tree::cart::{self, ClassWeight, Criterion, FeatureOrder, TreeParams};
use serde::Deserialize;
use std::path::PathBuf;

#[derive(Deserialize)]
struct SkTree {
    node_count: usize,
    feature: Vec<i64>,
    threshold: Vec<f64>,
    children_left: Vec<i64>,
    children_right: Vec<i64>,
    n_node_samples: Vec<usize>,
    weighted_n_node_samples: Vec<f64>,
    impurity: Vec<f64>,
    value: Vec<Vec<f64>>,
}

#[derive(Deserialize)]
struct Fixture {
    name: String,
    sklearn_version: String,
    params: serde_json::Value,
    splitter_seed: u32,
    tie_tolerant: bool,
    n_features: usize,
    #[serde(rename = "X")]
    x: Vec<Vec<f64>>,
    y: Vec<u8>,
    sample_weight: Option<Vec<f64>>,
    ccp_path: Vec<f64>,
    tree: SkTree,
}

fn fixtures() -> Vec<Fixture> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/sklearn");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/data/sklearn")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    paths.sort();
    assert!(
        paths.len() >= 6,
        "expected the committed fixtures in {}",
        dir.display()
    );
    paths
        .iter()
        .map(|p| serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap())
        .collect()
}

fn params(f: &Fixture, order: FeatureOrder) -> cart::ValidTreeParams {
    let p = &f.params;
    let criterion = match p["criterion"].as_str().unwrap_or("gini") {
        "entropy" => Criterion::Entropy,
        "gini" => Criterion::Gini,
        c => panic!("criterion {c}"),
    };
    let cw = match p.get("class_weight").and_then(|v| v.as_str()) {
        Some("balanced") => ClassWeight::Balanced,
        None => ClassWeight::None,
        Some(o) => panic!("class_weight {o}"),
    };
    TreeParams::new()
        .criterion(criterion)
        .class_weight(cw)
        .max_depth(p.get("max_depth").and_then(|v| v.as_u64()).map(|d| d as usize))
        .min_samples_leaf(p.get("min_samples_leaf").and_then(|v| v.as_u64()).unwrap_or(1) as usize)
        .min_samples_split(p.get("min_samples_split").and_then(|v| v.as_u64()).unwrap_or(2) as usize)
        .ccp_alpha(p.get("ccp_alpha").and_then(|v| v.as_f64()).unwrap_or(0.0))
        .feature_order(order)
        .check()
        .unwrap()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) + 1e-15
}

struct Ctx<'a> {
    f: &'a Fixture,
    ours: &'a cart::CartTree,
    weights: Vec<f64>,
    criterion: Criterion,
    ties: usize,
    residue: usize,
    compared: usize,
}

impl Ctx<'_> {
    fn impurity(&self, s: [f64; 2]) -> f64 {
        let w = s[0] + s[1];
        match self.criterion {
            Criterion::Entropy => s
                .iter()
                .filter(|&&c| c > 0.0)
                .map(|&c| -(c / w) * (c / w).ln() / std::f64::consts::LN_2)
                .sum(),
            Criterion::Gini => 1.0 - (s[0] * s[0] + s[1] * s[1]) / (w * w),
        }
    }

    /// Naive proxy improvement of splitting `samples` on (feature, threshold), sklearn routing.
    fn proxy(&self, samples: &[usize], feature: usize, threshold: f64) -> f64 {
        let (mut l, mut r) = ([0.0; 2], [0.0; 2]);
        for &i in samples {
            let side = if (self.f.x[i][feature] as f32) as f64 <= threshold {
                &mut l
            } else {
                &mut r
            };
            side[self.f.y[i] as usize] += self.weights[i];
        }
        -(r[0] + r[1]) * self.impurity(r) - (l[0] + l[1]) * self.impurity(l)
    }

    fn walk(&mut self, o: usize, s: usize, samples: Vec<usize>, tolerant: bool) {
        let t = &self.f.tree;
        let on = &self.ours.nodes[o];
        let name = &self.f.name;
        self.compared += 1;
        assert_eq!(
            on.n_node_samples, t.n_node_samples[s],
            "{name}: n_node_samples at sklearn node {s}"
        );
        assert_eq!(
            samples.len(),
            t.n_node_samples[s],
            "{name}: routed samples at node {s}"
        );
        assert!(
            close(on.weighted_n_node_samples, t.weighted_n_node_samples[s], 1e-9),
            "{name}: weighted_n_node_samples at node {s}: {} vs {}",
            on.weighted_n_node_samples,
            t.weighted_n_node_samples[s]
        );
        // Tolerant mode: a pure node's impurity may be a rounding residue (~1e-15) in one tree.
        assert!(
            close(on.impurity, t.impurity[s], 1e-9)
                || (tolerant && (on.impurity - t.impurity[s]).abs() < 1e-12),
            "{name}: impurity at node {s}: {} vs {}",
            on.impurity,
            t.impurity[s]
        );
        let v = self.ours.value(o);
        for (c, vc) in v.iter().enumerate() {
            assert!(close(*vc, t.value[s][c], 1e-9), "{name}: value at node {s}");
        }
        let sk_leaf = t.children_left[s] < 0;
        match (on.split, sk_leaf) {
            (None, true) => {}
            (Some(sp), false) => {
                let (sf, st) = (t.feature[s] as usize, t.threshold[s]);
                if sp.feature == sf && sp.threshold == st {
                    let (l, r): (Vec<usize>, Vec<usize>) = samples
                        .iter()
                        .partition(|&&i| (self.f.x[i][sf] as f32) as f64 <= st);
                    self.walk(sp.left, t.children_left[s] as usize, l, tolerant);
                    self.walk(sp.right, t.children_right[s] as usize, r, tolerant);
                } else {
                    let p_ours = self.proxy(&samples, sp.feature, sp.threshold);
                    let p_sk = self.proxy(&samples, sf, st);
                    assert!(
                        tolerant,
                        "{name}: node {s}: ours splits feature {} at {}, sklearn feature {sf} at {st} \
                         (proxies {p_ours} vs {p_sk}) in an exact fixture",
                        sp.feature, sp.threshold
                    );
                    assert!(
                        close(p_ours, p_sk, 1e-12),
                        "{name}: node {s}: different splits with different proxies: ours f{} t{} {p_ours}, \
                         sklearn f{sf} t{st} {p_sk}",
                        sp.feature,
                        sp.threshold
                    );
                    self.ties += 1;
                }
            }
            // A pure node whose impurity is a rounding residue (sklearn splits such nodes when
            // the residue exceeds f64::EPSILON, which depends on the summation order).
            (_, _) if tolerant && v[0].min(v[1]) <= 1e-12 => self.residue += 1,
            (o_split, _) => panic!(
                "{name}: node {s}: ours is {}, sklearn's is {}",
                if o_split.is_some() { "a split" } else { "a leaf" },
                if sk_leaf { "a leaf" } else { "a split" }
            ),
        }
    }
}

fn compare(f: &Fixture, order: FeatureOrder, tolerant: bool) -> (usize, usize, usize) {
    let x: Vec<f64> = f.x.iter().flatten().copied().collect();
    let y: Vec<bool> = f.y.iter().map(|&v| v == 1).collect();
    let p = params(f, order);
    let sw = f.sample_weight.as_deref();
    let ours = cart::fit(&x, f.n_features, &y, sw, &p).unwrap();
    let mut weights = match p.class_weight() {
        ClassWeight::Balanced => cart::balanced_weights(&y),
        ClassWeight::None => vec![1.0; y.len()],
    };
    if let Some(sw) = sw {
        weights.iter_mut().zip(sw).for_each(|(w, s)| *w *= s);
    }
    let mut ctx = Ctx {
        f,
        ours: &ours,
        weights,
        criterion: p.criterion(),
        ties: 0,
        residue: 0,
        compared: 0,
    };
    ctx.walk(0, 0, (0..y.len()).collect(), tolerant);
    if ctx.ties + ctx.residue == 0 {
        assert_eq!(ours.nodes.len(), f.tree.node_count, "{}: node count", f.name);
    }
    (ctx.compared, ctx.ties, ctx.residue)
}

#[test]
fn sklearn_compat_matches_sklearn_node_for_node() {
    for f in fixtures() {
        assert_eq!(f.sklearn_version, "1.9.1", "{}", f.name);
        let (compared, ties, residue) = compare(
            &f,
            FeatureOrder::SklearnCompat {
                seed: f.splitter_seed,
            },
            f.tie_tolerant,
        );
        println!(
            "{}: {compared}/{} nodes compared, {ties} exact ties and {residue} pure-node residues tolerated",
            f.name, f.tree.node_count
        );
        if !f.tie_tolerant {
            assert_eq!((ties, residue), (0, 0));
            assert_eq!(compared, f.tree.node_count);
        }
    }
}

#[test]
fn deterministic_order_matches_sklearn_within_ties() {
    for f in fixtures() {
        let (compared, ties, residue) = compare(&f, FeatureOrder::Deterministic, true);
        println!(
            "{} (deterministic order): {compared}/{} nodes compared, {ties} ties, {residue} pure-node residues",
            f.name, f.tree.node_count
        );
        // Every difference must be an exact tie (checked in `walk`); most of the tree agrees.
        assert!(
            compared * 2 > f.tree.node_count,
            "{}: only {compared} nodes agree",
            f.name
        );
    }
}

#[test]
fn wrong_seed_changes_a_tied_tree() {
    // The GRIT-shaped fixture has exact ties; replaying a different seed must not reproduce
    // sklearn's tree exactly everywhere — evidence that the seed replay is what matches.
    let fs = fixtures();
    let f = fs.iter().find(|f| f.name == "grit_shaped_unpruned").unwrap();
    let (_, ties_right, res_right) = compare(
        f,
        FeatureOrder::SklearnCompat {
            seed: f.splitter_seed,
        },
        true,
    );
    assert_eq!((ties_right, res_right), (0, 0));
    let mut differs = false;
    for seed in [1u32, 2, 3, 12345] {
        let (_, t, r) = compare(f, FeatureOrder::SklearnCompat { seed }, true);
        if t + r > 0 {
            differs = true;
        }
    }
    assert!(differs, "other seeds gave sklearn's tie-breaks everywhere");
}

#[test]
fn pruning_path_matches_sklearn() {
    for f in fixtures() {
        let x: Vec<f64> = f.x.iter().flatten().copied().collect();
        let y: Vec<bool> = f.y.iter().map(|&v| v == 1).collect();
        let p = params(
            &f,
            FeatureOrder::SklearnCompat {
                seed: f.splitter_seed,
            },
        );
        let full = cart::fit(
            &x,
            f.n_features,
            &y,
            f.sample_weight.as_deref(),
            &p.unchecked().ccp_alpha(0.0).check().unwrap(),
        )
        .unwrap();
        let ours = grit_sumo::tree::prune::pruning_path(&full);
        assert_eq!(f.ccp_path[0], 0.0);
        assert_eq!(ours.len(), f.ccp_path.len() - 1, "{}: path length", f.name);
        for (a, b) in ours.iter().zip(&f.ccp_path[1..]) {
            assert!(
                close(*a, *b, 1e-12) || (a.abs() < 1e-15 && b.abs() < 1e-15),
                "{}: {a} vs {b}",
                f.name
            );
        }
    }
}

#[test]
fn pruning_ties_go_to_the_lowest_node_index_as_numpy_argmin() {
    use grit_sumo::tree::cart::{CartNode, CartSplit, CartTree};
    use grit_sumo::tree::prune::{prune, pruned_leaves, pruning_path};
    // Root 0 over branches A = 1 (leaves 2, 3) and B = 4 (leaves 5, 6); weights 8, 4 and 2,
    // pure leaves. R(A) = R(B) = 4 · 0.25 / 8 = 1/8, so A and B have effective alpha 1/8, and
    // R(root) = 0.375 gives the root (0.375 − 0) / 3 = 1/8 too: a three-way tie, in dyadic
    // numbers so it is exact. sklearn's argmin takes the root, the first index: one step.
    // Taking the last (B, then A, then the root) would give three.
    let node = |split: Option<(usize, usize)>, w: f64, impurity: f64| CartNode {
        split: split.map(|(left, right)| CartSplit {
            feature: 0,
            threshold: 0.5,
            left,
            right,
        }),
        n_node_samples: w as usize,
        weighted_n_node_samples: w,
        impurity,
        class_weight_sums: [w / 2.0, w / 2.0],
        depth: 0,
    };
    let tree = CartTree {
        nodes: vec![
            node(Some((1, 4)), 8.0, 0.375),
            node(Some((2, 3)), 4.0, 0.25),
            node(None, 2.0, 0.0),
            node(None, 2.0, 0.0),
            node(Some((5, 6)), 4.0, 0.25),
            node(None, 2.0, 0.0),
            node(None, 2.0, 0.0),
        ],
        n_features: 1,
    };
    assert_eq!(pruning_path(&tree), vec![0.125]);
    let (leaves, alphas) = pruned_leaves(&tree, 0.125);
    assert_eq!(alphas, vec![0.125]);
    assert_eq!(leaves, vec![true, false, false, false, false, false, false]);
    assert_eq!(prune(&tree, 0.125).nodes.len(), 1);
    // Just below the tie nothing is pruned.
    let below = 0.125f64.next_down();
    assert_eq!(pruned_leaves(&tree, below).1, Vec::<f64>::new());
    assert_eq!(prune(&tree, below), tree);
}

#[test]
fn grit_likelihoods_from_sklearn_arrays_match_ours() {
    // GRIT's conversion of an sklearn tree (reference `Node.from_sklearn`): split `x > t`, true
    // child = `children_right`; node values recomputed by routing the training rows in f64.
    use grit_sumo::tree::likelihood::{grit_tree, node_likelihood};
    for f in fixtures()
        .into_iter()
        .filter(|f| f.name.starts_with("grit_shaped"))
    {
        let t = &f.tree;
        let mut n_n = vec![0u32; t.node_count];
        let mut n_ng = vec![0u32; t.node_count];
        for (row, &y) in f.x.iter().zip(&f.y) {
            let mut k = 0usize;
            loop {
                n_n[k] += 1;
                n_ng[k] += y as u32;
                if t.children_left[k] < 0 {
                    break;
                }
                k = if row[t.feature[k] as usize] > t.threshold[k] {
                    t.children_right[k] as usize
                } else {
                    t.children_left[k] as usize
                };
            }
        }
        let x: Vec<f64> = f.x.iter().flatten().copied().collect();
        let y: Vec<bool> = f.y.iter().map(|&v| v == 1).collect();
        let p = params(
            &f,
            FeatureOrder::SklearnCompat {
                seed: f.splitter_seed,
            },
        );
        let ours = grit_tree(&cart::fit(&x, f.n_features, &y, None, &p).unwrap(), &x, &y, 1.0);
        assert_eq!(ours.nodes.len(), t.node_count);
        for (k, nd) in ours.nodes.iter().enumerate() {
            assert_eq!(
                (nd.n_samples, nd.n_goal),
                (n_n[k], n_ng[k]),
                "{} node {k}",
                f.name
            );
            if let Some(s) = nd.split {
                assert_eq!(s.true_child as i64, t.children_right[k]);
                assert_eq!(s.false_child as i64, t.children_left[k]);
                assert_eq!(s.threshold, t.threshold[k]);
            }
            let expect = if k == 0 {
                0.5
            } else {
                node_likelihood(n_n[k], n_ng[k], n_n[0], n_ng[0], 1.0)
            };
            assert_eq!(nd.likelihood, expect);
            assert!(nd.likelihood > 0.0 && nd.likelihood < 1.0);
        }
    }
}

/// `(feature, threshold, left, right)` of each node, `None` for leaves.
fn splits(t: &cart::CartTree) -> Vec<Option<(usize, f64, usize, usize)>> {
    t.nodes
        .iter()
        .map(|n| n.split.map(|s| (s.feature, s.threshold, s.left, s.right)))
        .collect()
}

/// No class weighting, Gini, no depth limit (sklearn's defaults).
fn unit_weights() -> TreeParams {
    TreeParams::new()
        .criterion(Criterion::Gini)
        .class_weight(ClassWeight::None)
        .max_depth(None)
}

#[test]
fn a_split_without_improvement_is_taken_as_sklearn_takes_it() {
    // XOR on two binary features: every root split leaves both children 50/50 (improvement
    // exactly 0), and sklearn still splits (`is_leaf = improvement + EPSILON <
    // min_impurity_decrease`, 0 by default), so depth 2 fits XOR exactly.
    // Rows (x0, x1) → y: (0,0) F, (0,1) T, (1,0) T, (1,1) F.
    let x = [0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0];
    let y = [false, true, true, false];
    for (c, root_impurity) in [(Criterion::Entropy, 1.0), (Criterion::Gini, 0.5)] {
        let p = unit_weights().criterion(c).check().unwrap();
        let t = cart::fit(&x, 2, &y, None, &p).unwrap();
        // The root's two candidate splits tie; the lowest feature index wins. Below it,
        // feature 0 is constant and feature 1 separates the classes.
        assert_eq!(
            splits(&t),
            vec![
                Some((0, 0.5, 1, 4)),
                Some((1, 0.5, 2, 3)),
                None,
                None,
                Some((1, 0.5, 5, 6)),
                None,
                None
            ],
            "{c:?}"
        );
        let sums: Vec<[f64; 2]> = t.nodes.iter().map(|n| n.class_weight_sums).collect();
        assert_eq!(
            sums,
            vec![
                [2.0, 2.0],
                [1.0, 1.0],
                [1.0, 0.0],
                [0.0, 1.0],
                [1.0, 1.0],
                [0.0, 1.0],
                [1.0, 0.0]
            ]
        );
        // The children of the root are as impure as the root (50/50).
        for k in [0, 1, 4] {
            assert_eq!(t.nodes[k].impurity, root_impurity, "{c:?} node {k}");
        }
        assert_eq!(t.depth(), 2);
        assert_eq!(t.n_leaves(), 4);
    }
}

#[test]
fn a_split_whose_improvement_rounds_below_zero_is_taken() {
    // One feature: at x = 0 one sample of each class, at x = 1 four of each (unit weights).
    // The only split leaves both children 50/50, an improvement of exactly 0 that f64
    // computes as (10/10)·(1 − 0.8·1 − 0.2·1) = 0.19999999999999996 − 0.2 ≈ −5.6e−17
    // (entropy), or 0.5 − 0.4 − 0.1 ≈ −2.8e−17 (Gini). sklearn's leaf rule
    // `improvement + EPSILON < min_impurity_decrease` (0) absorbs that: the root is split.
    let x = [0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
    let y = [false, true, false, false, false, false, true, true, true, true];
    for c in [Criterion::Entropy, Criterion::Gini] {
        let t = cart::fit(&x, 1, &y, None, &unit_weights().criterion(c).check().unwrap()).unwrap();
        assert_eq!(splits(&t), vec![Some((0, 0.5, 1, 2)), None, None], "{c:?}");
        let n: Vec<usize> = t.nodes.iter().map(|n| n.n_node_samples).collect();
        assert_eq!(n, vec![10, 2, 8], "{c:?}");
    }
}

#[test]
fn min_samples_split_keeps_smaller_impure_nodes_leaves() {
    // One feature 0..4 with labels F T F F T, Gini, unit weights. Root proxies
    // −(W_L·G_L + W_R·G_R) by split position: after 1: −(0 + 4·1/2) = −2; after 2, 3: −7/3;
    // after 4: −(4·3/8 + 0) = −3/2, the best: threshold 3.5, left child F T F F (4 samples,
    // Gini 3/8). That child's best split is after its 2nd value (−(2·1/2 + 0) = −1 against
    // −4/3), threshold 1.5, giving F T (2 samples) and F F.
    let x = [0.0, 1.0, 2.0, 3.0, 4.0];
    let y = [false, true, false, false, true];
    let fit = |mss: usize| {
        cart::fit(
            &x,
            1,
            &y,
            None,
            &unit_weights().min_samples_split(mss).check().unwrap(),
        )
        .unwrap()
    };
    // min_samples_split 2 (sklearn's default): split down to pure leaves.
    assert_eq!(
        splits(&fit(2)),
        vec![
            Some((0, 3.5, 1, 6)),
            Some((0, 1.5, 2, 5)),
            Some((0, 0.5, 3, 4)),
            None,
            None,
            None,
            None
        ]
    );
    // 3 or 4: the 2-sample node stays a leaf.
    for mss in [3, 4] {
        assert_eq!(
            splits(&fit(mss)),
            vec![Some((0, 3.5, 1, 4)), Some((0, 1.5, 2, 3)), None, None, None],
            "min_samples_split {mss}"
        );
    }
    // 5: the 4-sample node too, impure as it is.
    let t = fit(5);
    assert_eq!(splits(&t), vec![Some((0, 3.5, 1, 2)), None, None]);
    assert_eq!(t.nodes[1].n_node_samples, 4);
    assert_eq!(t.nodes[1].impurity, 0.375);
    // 6: more than the root has; the root is a leaf.
    assert_eq!(splits(&fit(6)), vec![None]);
}

#[test]
fn bad_weights_and_shapes_are_errors() {
    use grit_sumo::tree::TreeError;
    let p = unit_weights().check().unwrap();
    let (x, y) = ([0.0, 1.0], [false, true]);
    let data_err = |r: Result<cart::CartTree, TreeError>| matches!(r, Err(TreeError::Data(_)));
    assert!(
        data_err(cart::fit(&x, 1, &y, Some(&[0.0, 0.0]), &p)),
        "no positive weight"
    );
    assert!(
        data_err(cart::fit(&x, 1, &y, Some(&[1.0, -1.0]), &p)),
        "negative weight"
    );
    assert!(
        data_err(cart::fit(&x, 1, &y, Some(&[1.0, f64::NAN]), &p)),
        "NaN weight"
    );
    assert!(
        data_err(cart::fit(&x, 1, &y, Some(&[1.0, f64::INFINITY]), &p)),
        "infinite weight"
    );
    assert!(
        data_err(cart::fit(&x, 1, &y, Some(&[1.0]), &p)),
        "one weight for two samples"
    );
    assert!(data_err(cart::fit(&x, 0, &y, None, &p)), "no features");
    assert!(data_err(cart::fit(&[], 1, &[], None, &p)), "no samples");
    assert!(
        data_err(cart::fit(&[0.0, f64::INFINITY], 1, &y, None, &p)),
        "infinite value"
    );
    // A weight of 0 beside a positive one is fine, and so is the largest f32.
    assert!(cart::fit(&[0.0, f32::MAX as f64], 1, &y, Some(&[0.0, 1.0]), &p).is_ok());
}

#[test]
fn pruning_parameters_outside_the_reals_are_refused() {
    for a in [f64::INFINITY, f64::NAN, -0.5] {
        assert!(TreeParams::new().ccp_alpha(a).check().is_err(), "ccp_alpha {a}");
    }
    for a in [0.0, 0.25, f64::MAX] {
        let v = TreeParams::new().ccp_alpha(a).check().unwrap();
        assert_eq!(v.ccp_alpha(), a);
    }
    let v = TreeParams::new()
        .min_samples_leaf(1)
        .min_samples_split(2)
        .max_depth(Some(1))
        .check()
        .unwrap();
    assert_eq!(
        (v.min_samples_leaf(), v.min_samples_split(), v.max_depth()),
        (1, 2, Some(1))
    );
    assert!(TreeParams::new().max_depth(None).check().is_ok());
}
