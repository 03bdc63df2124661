//! Property tests of CART, pruning and GRIT likelihoods on small random data.

use grit_sumo::tree::cart::{
    self, CartTree, ClassWeight, Criterion, FeatureOrder, TreeParams, FEATURE_THRESHOLD,
};
use grit_sumo::tree::likelihood::grit_tree;
use grit_sumo::tree::prune::prune;
use grit_sumo::tree::Tree;
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Data {
    nf: usize,
    x: Vec<f64>,
    y: Vec<bool>,
}

/// Small data sets; `discrete` draws values from a few levels (many ties), otherwise continuous.
fn data() -> impl Strategy<Value = Data> {
    (1usize..5, 4usize..60, any::<bool>()).prop_flat_map(|(nf, n, discrete)| {
        let val = if discrete {
            (0i32..4).prop_map(|v| v as f64).boxed()
        } else {
            (-1000i32..1000).prop_map(|v| v as f64 / 37.0).boxed()
        };
        (
            Just(nf),
            proptest::collection::vec(val, n * nf),
            proptest::collection::vec(any::<bool>(), n),
        )
            .prop_filter_map("both classes", |(nf, x, mut y)| {
                let n = y.len();
                y[0] = true;
                y[n - 1] = false;
                Some(Data { nf, x, y })
            })
    })
}

fn params() -> impl Strategy<Value = cart::ValidTreeParams> {
    (1usize..7, 1usize..4, any::<bool>(), any::<bool>(), any::<u32>()).prop_map(|(d, msl, ent, sk, seed)| {
        TreeParams::new()
            .criterion(if ent { Criterion::Entropy } else { Criterion::Gini })
            .class_weight(ClassWeight::Balanced)
            .max_depth(Some(d))
            .min_samples_leaf(msl)
            .feature_order(if sk {
                FeatureOrder::SklearnCompat { seed }
            } else {
                FeatureOrder::Deterministic
            })
            .check()
            .unwrap()
    })
}

fn row(d: &Data, i: usize) -> &[f64] {
    &d.x[i * d.nf..(i + 1) * d.nf]
}

fn structure(t: &CartTree) -> Vec<Option<(usize, f64, usize, usize)>> {
    t.nodes
        .iter()
        .map(|n| n.split.map(|s| (s.feature, s.threshold, s.left, s.right)))
        .collect()
}

fn impurity(c: Criterion, s: [f64; 2]) -> f64 {
    let w = s[0] + s[1];
    match c {
        Criterion::Entropy => s
            .iter()
            .filter(|&&v| v > 0.0)
            .map(|&v| -(v / w) * ((v / w).ln() / std::f64::consts::LN_2))
            .sum(),
        Criterion::Gini => 1.0 - (s[0] * s[0] + s[1] * s[1]) / (w * w),
    }
}

fn naive_proxy(d: &Data, w: &[f64], c: Criterion, f: usize, t: f64) -> (f64, usize, usize) {
    let (mut l, mut r) = ([0.0; 2], [0.0; 2]);
    let (mut nl, mut nr) = (0, 0);
    for i in 0..d.y.len() {
        if (row(d, i)[f] as f32) as f64 <= t {
            l[d.y[i] as usize] += w[i];
            nl += 1;
        } else {
            r[d.y[i] as usize] += w[i];
            nr += 1;
        }
    }
    (
        -(r[0] + r[1]) * impurity(c, r) - (l[0] + l[1]) * impurity(c, l),
        nl,
        nr,
    )
}

fn naive_leaf(t: &Tree, x: &[f64], i: usize) -> usize {
    match t.nodes[i].split {
        None => i,
        Some(s) => {
            if x[s.feature] > s.threshold {
                naive_leaf(t, x, s.true_child as usize)
            } else {
                naive_leaf(t, x, s.false_child as usize)
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn leaves_partition_samples_and_counts_add_up(d in data(), p in params()) {
        let t = cart::fit(&d.x, d.nf, &d.y, None, &p).unwrap();
        let n = d.y.len();
        // Every sample reaches exactly one leaf; leaf counts equal the samples routed there.
        let mut per_leaf = vec![0usize; t.nodes.len()];
        for i in 0..n {
            let leaf = t.apply(row(&d, i));
            prop_assert!(t.nodes[leaf].split.is_none());
            per_leaf[leaf] += 1;
        }
        for (k, nd) in t.nodes.iter().enumerate() {
            match nd.split {
                None => prop_assert_eq!(per_leaf[k], nd.n_node_samples),
                Some(s) => {
                    let (l, r) = (&t.nodes[s.left], &t.nodes[s.right]);
                    prop_assert_eq!(l.n_node_samples + r.n_node_samples, nd.n_node_samples);
                    let wsum = l.weighted_n_node_samples + r.weighted_n_node_samples;
                    prop_assert!((wsum - nd.weighted_n_node_samples).abs() <= 1e-9 * nd.weighted_n_node_samples);
                    prop_assert!(l.n_node_samples >= p.min_samples_leaf() && r.n_node_samples >= p.min_samples_leaf());
                    prop_assert!(s.left > k && s.right > s.left, "pre-order numbering");
                }
            }
        }
        prop_assert_eq!(t.nodes[0].n_node_samples, n);
        prop_assert!(t.depth() <= p.max_depth().unwrap());
    }

    #[test]
    fn grit_likelihoods_in_open_unit_interval_root_half(d in data(), p in params(), alpha in 0.01f64..5.0) {
        let t = cart::fit(&d.x, d.nf, &d.y, None, &p).unwrap();
        let g = grit_tree(&t, &d.x, &d.y, alpha);
        prop_assert_eq!(g.nodes[0].likelihood, 0.5);
        for (k, nd) in g.nodes.iter().enumerate() {
            prop_assert!(nd.likelihood > 0.0 && nd.likelihood < 1.0);
            // f64 `x > t` re-routing reproduces the f32 CART partition on training data.
            prop_assert_eq!(nd.n_samples as usize, t.nodes[k].n_node_samples);
            if let Some(s) = nd.split {
                let (a, b) = (&g.nodes[s.true_child as usize], &g.nodes[s.false_child as usize]);
                prop_assert_eq!(a.n_samples + b.n_samples, nd.n_samples);
                prop_assert_eq!(a.n_goal + b.n_goal, nd.n_goal);
            }
        }
        prop_assert_eq!(g.nodes[0].n_goal as usize, d.y.iter().filter(|&&b| b).count());
    }

    #[test]
    fn scaling_all_weights_changes_no_split(d in data(), p in params(), e in -4i32..11) {
        // Powers of two scale every sum and proxy exactly, so even exact ties break the same way.
        let c = 2f64.powi(e);
        let a = cart::fit(&d.x, d.nf, &d.y, None, &p).unwrap();
        let w = vec![c; d.y.len()];
        let b = cart::fit(&d.x, d.nf, &d.y, Some(&w), &p).unwrap();
        prop_assert_eq!(structure(&a), structure(&b));
        for (na, nb) in a.nodes.iter().zip(&b.nodes) {
            prop_assert_eq!(na.n_node_samples, nb.n_node_samples);
            prop_assert_eq!(na.weighted_n_node_samples * c, nb.weighted_n_node_samples);
        }
    }

    #[test]
    fn node_count_non_increasing_in_ccp_alpha(d in data(), p in params(), mut alphas in proptest::collection::vec(0.0f64..0.3, 1..6)) {
        let t = cart::fit(&d.x, d.nf, &d.y, None, &p).unwrap();
        alphas.sort_by(f64::total_cmp);
        let mut prev = t.nodes.len();
        for a in alphas {
            let pr = prune(&t, a);
            prop_assert!(pr.nodes.len() <= prev, "alpha {a}: {} nodes after {prev}", pr.nodes.len());
            prop_assert_eq!(pr.nodes[0].n_node_samples, t.nodes[0].n_node_samples);
            prop_assert!(pr.nodes.len() % 2 == 1);
            prev = pr.nodes.len();
        }
        // A huge alpha prunes to the root.
        prop_assert_eq!(prune(&t, 1e9).nodes.len(), 1);
    }

    #[test]
    fn apply_agrees_with_naive_walk(d in data(), p in params(), probes in proptest::collection::vec(-30.0f64..30.0, 4)) {
        let t = cart::fit(&d.x, d.nf, &d.y, None, &p).unwrap();
        let g = grit_tree(&t, &d.x, &d.y, 1.0);
        for i in 0..d.y.len() {
            let x = row(&d, i);
            prop_assert_eq!(g.leaf(x), naive_leaf(&g, x, 0));
            prop_assert_eq!(g.leaf(x), t.apply(x));
        }
        let x: Vec<f64> = (0..d.nf).map(|f| probes[f % probes.len()]).collect();
        prop_assert_eq!(g.leaf(&x), naive_leaf(&g, &x, 0));
        prop_assert_eq!(g.likelihood(&x), g.nodes[naive_leaf(&g, &x, 0)].likelihood);
    }

    #[test]
    fn root_split_is_the_brute_force_optimum(d in data(), p in params()) {
        let t = cart::fit(&d.x, d.nf, &d.y, None, &p).unwrap();
        let w = cart::balanced_weights(&d.y);
        let c = p.criterion();
        let msl = p.min_samples_leaf();
        let mut best = f64::NEG_INFINITY;
        for f in 0..d.nf {
            let mut v: Vec<f32> = (0..d.y.len()).map(|i| row(&d, i)[f] as f32).collect();
            v.sort_by(f32::total_cmp);
            for k in 1..v.len() {
                if v[k] as f64 > v[k - 1] as f64 + FEATURE_THRESHOLD {
                    let thr = v[k - 1] as f64 / 2.0 + v[k] as f64 / 2.0;
                    let (pr, nl, nr) = naive_proxy(&d, &w, c, f, thr);
                    if nl >= msl && nr >= msl && pr > best {
                        best = pr;
                    }
                }
            }
        }
        match t.nodes[0].split {
            Some(s) => {
                let (pr, _, _) = naive_proxy(&d, &w, c, s.feature, s.threshold);
                prop_assert!((pr - best).abs() <= 1e-9 * best.abs().max(1.0), "root proxy {pr}, optimum {best}");
            }
            None => {
                // No split only when no admissible candidate exists (or depth/size forbid it).
                prop_assert!(best == f64::NEG_INFINITY || d.y.len() < 2 * msl || t.nodes[0].impurity <= f64::EPSILON);
            }
        }
    }
}
