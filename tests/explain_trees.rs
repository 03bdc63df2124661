//! `grit explain`: sentences, weights, posterior, statistics, DOT and SVG figures.

#[path = "data/verify/support.rs"]
mod support;

use grit_sumo::explain::*;
use grit_sumo::infer::{posterior, Candidate, Method};
use grit_sumo::scenario::GoalType::{StraightOn, TurnLeft, TurnRight};
use grit_sumo::tree::GritModel;

fn hand() -> GritModel {
    let p = grit_sumo::util::repo_dir().join("tests/data/verify/heckstrasse-hand.json");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn row(path: f64, icl: f64, speed: f64, angle: f64) -> [f64; 9] {
    [path, icl, speed, -1.0, angle, 100.0, 20.0, 100.0, 20.0]
}

#[test]
fn paper_sentence_and_posterior() {
    let m = hand();
    let ex = explain_prediction(
        &m,
        &[
            (0, TurnRight, row(60.0, 0.0, 3.0, 0.1)),
            (1, StraightOn, row(70.0, 1.0, 3.0, 0.1)),
            (2, TurnLeft, row(50.0, 0.0, 3.0, 0.1)),
        ],
    )
    .unwrap();
    // The paper's sentence, with the observed value of each compared feature.
    assert_eq!(
        ex[1].sentence,
        "G1 straight_on has likelihood 0.291 because the vehicle is in the correct lane (×1.97) and its angle in the lane is above 0.05 rad (here 0.10, ×0.30)"
    );
    // An observed value that prints like its threshold gets more decimals, and so does the
    // threshold, so that the two read as different numbers in the right order.
    let near = explain_prediction(&m, &[(1, StraightOn, row(70.0, 1.0, 3.0, 0.0504))]).unwrap();
    assert!(
        near[0].sentence.contains("above 0.0500 rad (here 0.0504, ×0.30)"),
        "{}",
        near[0].sentence
    );
    let mut m2 = m.clone();
    for t in &mut m2.trees {
        for n in &mut t.tree.nodes {
            if let Some(sp) = &mut n.split {
                if sp.feature == 4 {
                    sp.threshold = 0.0534;
                }
            }
        }
    }
    for (v, want) in [
        (0.0504, "at most 0.053 rad (here 0.050,"),
        (0.0532, "at most 0.0534 rad (here 0.0532,"),
    ] {
        let e = explain_prediction(&m2, &[(1, StraightOn, row(70.0, 1.0, 3.0, v))]).unwrap();
        assert!(e[0].sentence.contains(want), "{v}: {}", e[0].sentence);
    }
    // Weights multiply from the root's 0.5 to the leaf.
    let prod: f64 = ex[1].steps.iter().map(|s| s.weight).product();
    assert!((0.5 * prod - 0.291).abs() < 1e-12);
    assert!(ex[1].steps[0].went_true && ex[1].steps[1].went_true);
    // Posterior = prior · L normalised; equals the values computed by hand.
    let z = 0.3 * 0.7 + 0.4 * 0.291 + 0.3 * 0.7;
    assert!((ex[1].posterior - 0.4 * 0.291 / z).abs() < 1e-12);
    assert!((ex.iter().map(|e| e.posterior).sum::<f64>() - 1.0).abs() < 1e-12);
    let text = render_explanation(&ex);
    assert!(text.contains("node   1: angle_in_lane > 0.05 → T"));
    assert!(text.contains("most probable: G0 turn_right"));
    // False branches are described as such.
    assert!(
        ex[2]
            .sentence
            .contains("the vehicle is not in the correct lane (×0.40)"),
        "{}",
        ex[2].sentence
    );
}

#[test]
fn bad_rows_and_missing_trees() {
    let m = hand();
    let e = explain_prediction(&m, &[(1, StraightOn, row(f64::NAN, 1.0, 0.0, 0.0))])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("G1 straight_on") && e.contains("path_to_goal_length is NaN"),
        "{e}"
    );
    assert!(explain_prediction(&m, &[]).is_err());
    // in_correct_lane is Boolean: 2 would walk the trees as "in the lane".
    let e = explain_prediction(&m, &[(1, StraightOn, row(1.0, 2.0, 0.0, 0.0))])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("G1 straight_on") && e.contains("in_correct_lane is 2: it must be 0 or 1"),
        "{e}"
    );
    let dup = explain_prediction(
        &m,
        &[
            (1, StraightOn, row(1.0, 1.0, 0.0, 0.0)),
            (1, StraightOn, row(1.0, 1.0, 0.0, 0.0)),
        ],
    );
    assert!(dup.unwrap_err().to_string().contains("given twice"));
    // No tree for G1 turn_left: likelihood 0.5, but its prior is 0 → only G2 counts.
    let ex = explain_prediction(
        &m,
        &[
            (1, TurnLeft, row(1.0, 1.0, 0.0, 0.0)),
            (2, TurnLeft, row(1.0, 1.0, 0.0, 0.0)),
        ],
    )
    .unwrap();
    assert!(!ex[0].has_tree && ex[0].likelihood == 0.5 && ex[0].posterior == 0.0);
    assert!(ex[0].sentence.contains("no tree"));
}

#[test]
fn statistics() {
    let m = hand();
    let st = tree_stats(&m);
    assert_eq!(
        st.iter()
            .map(|s| (s.depth, s.leaves, s.nodes))
            .collect::<Vec<_>>(),
        vec![(2, 3, 5), (2, 4, 7), (2, 4, 7)]
    );
    assert_eq!(average_depth(&st), 2.0);
    let r = support::random_model(3, 5, 7, 0.0);
    let st = tree_stats(&r);
    assert!(st
        .iter()
        .all(|s| s.depth == 7 && s.leaves == 128 && s.nodes == 255));
    let one = support::model(&[(0, StraightOn, 1.0, support::leaf(0.5))]);
    assert_eq!(tree_stats(&one)[0].depth, 0);
    assert!(stats_table(&tree_stats(&m)).contains("average depth 2.00 over 3 trees"));
}

#[test]
fn dot_and_svg_figures() {
    let m = hand();
    let gt = &m.trees[1];
    let dot = tree_dot(gt);
    assert!(dot.starts_with("digraph"));
    assert!(dot.contains("n0 [label=\"0.500\\nin_correct_lane\""));
    assert!(dot.contains("n0 -> n1 [label=\"T ×1.97\""));
    assert!(dot.contains("n1 -> n3 [label=\"F ×1.01\""));
    assert_eq!(dot.matches("->").count(), 6);
    let svg = tree_svg(gt);
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<line").count(), 6);
    assert!(svg.contains(">T ×0.30<") && svg.contains(">angle_in_lane &gt; 0.05<"));
    // Layout: parents centred over their children (true branch left), nodes of one level at
    // least a column apart, never wider than a column per leaf.
    for seed in [11, 12, 13] {
        let big = support::random_model(seed, 1, 7, 0.2);
        let t = &big.trees[0].tree;
        let pos = layout(t);
        for (i, nd) in t.nodes.iter().enumerate() {
            if let Some(s) = nd.split {
                let (a, b) = (pos[s.true_child as usize], pos[s.false_child as usize]);
                assert!((pos[i].0 - (a.0 + b.0) / 2.0).abs() < 1e-9);
                assert!(a.0 < b.0 && a.1 == pos[i].1 + 1 && b.1 == a.1);
            }
        }
        let levels = pos.iter().map(|p| p.1).max().unwrap();
        for d in 0..=levels {
            let mut xs: Vec<f64> = pos.iter().filter(|p| p.1 == d).map(|p| p.0).collect();
            xs.sort_by(f64::total_cmp);
            assert!(
                xs.windows(2).all(|w| w[1] - w[0] >= 1.0 - 1e-9),
                "seed {seed} level {d}: {xs:?}"
            );
        }
        let leaves = t.nodes.iter().filter(|n| n.split.is_none()).count() as f64;
        let width = pos.iter().map(|p| p.0).fold(0.0, f64::max);
        assert!(
            pos.iter().any(|p| p.0 == 0.0) && width <= leaves - 1.0,
            "seed {seed}: {width}"
        );
    }
    // An unbalanced tree (each false branch splits again) drifts half a column per level
    // instead of taking a column per leaf: 4.5 columns for 9 leaves, not 8.
    // Node 2d splits at depth d, 2d + 1 is its (true) leaf; the last node is a leaf.
    let comb = comb(8, false);
    let pos = layout(&comb);
    let width = pos.iter().map(|p| p.0).fold(0.0, f64::max);
    assert!(width <= 4.5 + 1e-9, "comb of 9 leaves drawn {width} columns wide");
}

/// [`layout`] as it was before its contours were shifted instead of copied (each split
/// copied its deeper child's whole contour: quadratic in the depth), kept as the reference
/// the faster one must equal.
fn copying_layout(tree: &grit_sumo::tree::Tree) -> Vec<(f64, usize)> {
    let n = tree.nodes.len();
    let mut rel = vec![0.0f64; n];
    let mut contour: Vec<Vec<(f64, f64)>> = vec![Vec::new(); n];
    let mut level = vec![0usize; n];
    let mut stack = vec![(0usize, false)];
    while let Some((i, done)) = stack.pop() {
        match tree.nodes[i].split {
            None => contour[i] = vec![(0.0, 0.0)],
            Some(s) if done => {
                let (l, r) = (s.true_child as usize, s.false_child as usize);
                let (lc, rc) = (std::mem::take(&mut contour[l]), std::mem::take(&mut contour[r]));
                let sep = lc
                    .iter()
                    .zip(&rc)
                    .map(|(a, b)| a.1 - b.0 + 1.0)
                    .fold(1.0, f64::max);
                rel[l] = -sep / 2.0;
                rel[r] = sep / 2.0;
                let mut c = vec![(0.0, 0.0)];
                for d in 0..lc.len().max(rc.len()) {
                    let sides = [
                        lc.get(d).map(|x| (x.0 - sep / 2.0, x.1 - sep / 2.0)),
                        rc.get(d).map(|x| (x.0 + sep / 2.0, x.1 + sep / 2.0)),
                    ];
                    let lo = sides.iter().flatten().map(|x| x.0).fold(f64::INFINITY, f64::min);
                    let hi = sides
                        .iter()
                        .flatten()
                        .map(|x| x.1)
                        .fold(f64::NEG_INFINITY, f64::max);
                    c.push((lo, hi));
                }
                contour[i] = c;
            }
            Some(s) => {
                level[s.true_child as usize] = level[i] + 1;
                level[s.false_child as usize] = level[i] + 1;
                stack.push((i, true));
                stack.push((s.false_child as usize, false));
                stack.push((s.true_child as usize, false));
            }
        }
    }
    let mut x = vec![0.0f64; n];
    let mut stack = vec![0usize];
    while let Some(i) = stack.pop() {
        if let Some(s) = tree.nodes[i].split {
            for c in [s.true_child as usize, s.false_child as usize] {
                x[c] = x[i] + rel[c];
                stack.push(c);
            }
        }
    }
    let min = x.iter().copied().fold(f64::INFINITY, f64::min);
    x.iter().zip(&level).map(|(&v, &d)| (v - min, d)).collect()
}

/// A comb of `k` splits: each split's leaf on the true side and the next split on the false
/// side (`deep_true`: the other way round); `k + 1` leaves, `k` levels deep.
fn comb(k: usize, deep_true: bool) -> grit_sumo::tree::Tree {
    use grit_sumo::tree::{Node, Split, Tree};
    let leaf = || Node {
        split: None,
        n_samples: 1,
        n_goal: 0,
        weighted: [1.0, 0.0],
        impurity: 0.0,
        likelihood: 0.5,
    };
    let mut nodes = Vec::with_capacity(2 * k + 1);
    for d in 0..k {
        let (leaf_i, next) = ((2 * d + 1) as u32, (2 * d + 2) as u32);
        let (true_child, false_child) = if deep_true { (next, leaf_i) } else { (leaf_i, next) };
        nodes.push(Node {
            split: Some(Split {
                feature: 2,
                threshold: d as f64,
                true_child,
                false_child,
            }),
            ..leaf()
        });
        nodes.push(leaf());
    }
    nodes.push(leaf());
    Tree { nodes }
}

#[test]
fn layout_equals_the_copying_layout_on_trained_hand_made_and_random_trees() {
    let dir = grit_sumo::util::repo_dir().join("models");
    let mut trees = Vec::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "json") {
            trees.extend(GritModel::load(&p).unwrap().trees.into_iter().map(|t| t.tree));
        }
    }
    assert!(trees.len() >= 10, "{} trees in {}", trees.len(), dir.display());
    trees.extend(hand().trees.into_iter().map(|t| t.tree));
    for seed in 0..40 {
        trees.extend(
            support::random_model(seed, 2, 10, 0.3)
                .trees
                .into_iter()
                .map(|t| t.tree),
        );
    }
    trees.extend([comb(300, false), comb(300, true)]);
    for (i, t) in trees.iter().enumerate() {
        assert_eq!(layout(t), copying_layout(t), "tree {i} ({} nodes)", t.nodes.len());
    }
}

#[test]
fn a_deep_tree_is_laid_out_in_linear_time() {
    // 30 000 levels (a hand-made model file of about 9 MB): laid out in milliseconds; the
    // copying layout took depth² / 2 steps, over a minute here (and 20 s in a release build
    // of `grit explain --out` for 100 000 levels).
    for deep_true in [false, true] {
        let k = 30_000;
        let t = comb(k, deep_true);
        let t0 = std::time::Instant::now();
        let pos = layout(&t);
        let secs = t0.elapsed().as_secs_f64();
        assert!(secs < 10.0, "deep_true {deep_true}: {secs:.1} s for {k} levels");
        // Each split is centred over its children, drifting half a column per level.
        assert_eq!(pos.len(), 2 * k + 1);
        assert_eq!(pos[2 * k].1, k);
        let width = pos.iter().map(|p| p.0).fold(0.0, f64::max);
        assert_eq!(width, (k + 1) as f64 / 2.0, "deep_true {deep_true}");
    }
}

#[test]
fn a_posterior_whose_products_underflow_is_explained_exactly() {
    // Priors of 1e-300 (valid: in [0, 1], positive sum) times likelihoods of 1e-30 are 0 in
    // floating point. The explanation said "the model has no prior for  (its goals: ...)",
    // naming no goal, then refused the posterior; Bayes' rule does not depend on the scale of
    // the scores, so it is the posterior of the unscaled ones, as inference computes it.
    let mut m = hand();
    for p in &mut m.priors {
        p.prior = if p.goal == 0 { 3e-300 } else { 1e-300 };
    }
    m.validate().unwrap();
    let rows = [
        (0, TurnRight, row(60.0, 0.0, 3.0, 0.1)),
        (1, StraightOn, row(70.0, 1.0, 3.0, 0.1)),
    ];
    for nd in m.trees.iter_mut().flat_map(|t| t.tree.nodes.iter_mut()) {
        if nd.split.is_none() {
            nd.likelihood = 1e-30;
        }
    }
    m.validate().unwrap();
    let ex = explain_prediction(&m, &rows).unwrap();
    assert_eq!(ex[0].likelihood * ex[0].prior, 0.0, "meant to underflow");
    let post: Vec<f64> = ex.iter().map(|e| e.posterior).collect();
    assert!(
        (post[0] - 0.75).abs() < 1e-12 && (post[1] - 0.25).abs() < 1e-12,
        "{post:?}"
    );
    // The same numbers as inference.
    let cands: Vec<Candidate> = rows
        .iter()
        .map(|&(goal, goal_type, features)| Candidate {
            goal,
            goal_type,
            features,
        })
        .collect();
    let p = posterior(&m, &cands, Method::Grit).unwrap();
    assert_eq!(p.probs, post);
    // A row without a prior is still named as before.
    let mut m = hand();
    m.priors.retain(|p| p.goal != 1);
    let e = explain_prediction(&m, &[(1, StraightOn, row(70.0, 1.0, 3.0, 0.1))])
        .unwrap_err()
        .to_string();
    assert!(e.contains("the model has no prior for G1:straight_on"), "{e}");
}

/// A one-tree model (goal 0, straight_on, prior 1).
fn one_tree(spec: support::Spec) -> GritModel {
    support::model(&[(0, StraightOn, 1.0, spec)])
}

/// A feature row with `f` at `v`, every other feature 0.
fn only(f: usize, v: f64) -> [f64; 9] {
    let mut x = [0.0; 9];
    x[f] = v;
    x
}

#[test]
fn every_feature_has_its_own_phrase_for_both_branches() {
    // Pins the phrase of each feature (mutation testing: deleting any feature's phrases, so
    // that it read as another feature's, went unnoticed): one split `f > 10` per feature,
    // taken both ways; each phrase names its feature's quantity and the threshold, shows the
    // observed value, and no two phrases are the same.
    use support::{leaf, split};
    let words = [
        "path to the goal",
        "",
        "speed",
        "acceleration",
        "angle in the lane",
        "vehicle in front",
        "vehicle in front",
        "oncoming vehicle",
        "oncoming vehicle",
    ];
    let mut seen = std::collections::BTreeSet::new();
    for f in (0..9).filter(|&f| f != 1) {
        let m = one_tree(split(f, 10.0, leaf(0.8), leaf(0.2)));
        for (v, went, shown) in [(12.0, true, "12.00"), (8.0, false, "8.00")] {
            let ex = explain_prediction(&m, &[(0, StraightOn, only(f, v))]).unwrap();
            let st = &ex[0].steps[0];
            assert_eq!(st.went_true, went, "feature {f}");
            assert!(
                st.phrase.contains(words[f]) && st.phrase.contains("10.00"),
                "feature {f}: {}",
                st.phrase
            );
            assert_eq!(st.observed.as_deref(), Some(shown), "feature {f}");
            assert!(
                seen.insert(st.phrase.clone()),
                "feature {f}: phrase repeated: {}",
                st.phrase
            );
        }
    }
    // in_correct_lane with a threshold in [0, 1) is the Boolean test; with any other
    // threshold (a hand-made tree) the comparison it is, in the rule and the phrase.
    for (t, icl, rule, phrase) in [
        (0.5, 1.0, "in_correct_lane", "the vehicle is in the correct lane"),
        (
            0.5,
            0.0,
            "in_correct_lane",
            "the vehicle is not in the correct lane",
        ),
        (0.0, 1.0, "in_correct_lane", "the vehicle is in the correct lane"),
        (1.5, 1.0, "in_correct_lane > 1.50", "in_correct_lane <= 1.50"),
        (-0.5, 0.0, "in_correct_lane > -0.50", "in_correct_lane > -0.50"),
    ] {
        let m = one_tree(split(1, t, leaf(0.8), leaf(0.2)));
        let ex = explain_prediction(&m, &[(0, StraightOn, only(1, icl))]).unwrap();
        assert_eq!(ex[0].steps[0].phrase, phrase, "threshold {t}, in lane {icl}");
        assert_eq!(ex[0].steps[0].observed, None);
        assert!(
            tree_dot(&m.trees[0]).contains(&format!("\\n{rule}\"")),
            "threshold {t}"
        );
    }
}

#[test]
fn sentences_join_the_steps_that_change_the_likelihood() {
    // Pins how the sentence is put together (mutation testing: the joins and the steps of
    // weight 1 were unchecked). Leaves and inner nodes by hand: B = (0.9 + 0.3) / 2 = 0.6,
    // A = (0.6 + 0.2) / 2 = 0.4, root (0.4 + 0.1) / 2 = 0.25; all true: weights 1.6, 1.5, 1.5.
    use support::{leaf, split};
    let three = one_tree(split(
        0,
        10.0,
        split(2, 5.0, split(4, 0.1, leaf(0.9), leaf(0.3)), leaf(0.2)),
        leaf(0.1),
    ));
    let x = [12.0, 0.0, 6.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.0];
    let ex = explain_prediction(&three, &[(0, StraightOn, x)]).unwrap();
    let s = &ex[0].steps;
    let w: Vec<String> = s.iter().map(|s| format!("{:.2}", s.weight)).collect();
    assert_eq!(w, ["1.60", "1.50", "1.50"]);
    assert_eq!(
        ex[0].sentence,
        format!(
            "G0 straight_on has likelihood 0.900 because {}, {} and {}",
            s[0].clause(),
            s[1].clause(),
            s[2].clause()
        )
    );
    assert_eq!(
        s[0].clause(),
        "its path to the goal is longer than 10.00 m (here 12.00, ×1.60)"
    );
    // Two steps, the first of weight 1 (both children 0.5): only the second is given.
    let one = one_tree(split(0, 10.0, split(2, 5.0, leaf(0.9), leaf(0.1)), leaf(0.5)));
    let ex = explain_prediction(&one, &[(0, StraightOn, x)]).unwrap();
    assert_eq!(
        ex[0].sentence,
        "G0 straight_on has likelihood 0.900 because its speed is above 5.00 m/s (here 6.00, ×1.80)"
    );
    // Two changing steps: "A and B".
    let two = one_tree(split(0, 10.0, split(2, 5.0, leaf(0.9), leaf(0.3)), leaf(0.2)));
    let ex = explain_prediction(&two, &[(0, StraightOn, x)]).unwrap();
    let s = &ex[0].steps;
    assert_eq!(
        ex[0].sentence,
        format!(
            "G0 straight_on has likelihood 0.900 because {} and {}",
            s[0].clause(),
            s[1].clause()
        )
    );
    // No step changes the likelihood; no step at all.
    let flat = one_tree(split(2, 5.0, leaf(0.5), leaf(0.5)));
    let ex = explain_prediction(&flat, &[(0, StraightOn, x)]).unwrap();
    assert_eq!(
        ex[0].sentence,
        "G0 straight_on has likelihood 0.500 (no decision on its path changes the likelihood)"
    );
    let single = one_tree(leaf(0.25));
    let ex = explain_prediction(&single, &[(0, StraightOn, x)]).unwrap();
    assert_eq!(
        ex[0].sentence,
        "G0 straight_on has likelihood 0.250 (a single leaf: the tree has no decisions)"
    );
}

#[test]
fn edges_out_of_a_zero_likelihood_node_weigh_one() {
    // Pins the 0-parent case of the edge weight (child / parent is undefined there: 1).
    use support::{leaf, split};
    let m = one_tree(split(2, 5.0, leaf(0.0), leaf(0.0)));
    let dot = tree_dot(&m.trees[0]);
    assert!(dot.contains("n0 -> n1 [label=\"T ×1.00\""), "{dot}");
    assert!(dot.contains("n0 -> n2 [label=\"F ×1.00\""), "{dot}");
    assert!(!dot.contains("NaN") && !dot.contains("inf"), "{dot}");
}

#[test]
fn leaf_colours_run_from_red_through_white_to_green() {
    // Pins the leaf colour scale of the figures (mutation testing: its arithmetic was
    // unchecked): white at 0.5, linear to green #87d787 at 1 and to red #eb9191 at 0, so
    // halfway is (255 + 135) / 2 = 195 = c3 and (255 + 215) / 2 = 235 = eb at 0.75, and
    // (255 + 235) / 2 = 245 = f5, (255 + 145) / 2 = 200 = c8 at 0.25.
    for (l, fill) in [
        (1.0, "#87d787"),
        (0.75, "#c3ebc3"),
        (0.5, "#ffffff"),
        (0.25, "#f5c8c8"),
        (0.0, "#eb9191"),
    ] {
        let dot = tree_dot(&one_tree(support::leaf(l)).trees[0]);
        assert!(dot.contains(&format!("fillcolor=\"{fill}\"")), "{l}: {dot}");
    }
}

#[test]
fn rows_must_name_a_goal_and_a_tree_or_prior_of_the_model() {
    // Pins `check_row_pair` and the goal check of `explain_prediction` (mutation testing:
    // only the command line used them). The hand model has trees and priors for G0
    // turn_right, G1 straight_on and G2 turn_left.
    let m = hand();
    assert!(check_row_pair(&m, 1, StraightOn).is_ok());
    let e = check_row_pair(&m, 5, StraightOn).unwrap_err().to_string();
    assert_eq!(e, "the model has no goal G5 (its goals: G0, G1, G2)");
    let e = check_row_pair(&m, 1, TurnLeft).unwrap_err().to_string();
    assert_eq!(
        e,
        "the model has no tree for G1 turn_left (nor a prior; its (goal, type) pairs: G0 turn_right, G1 straight_on, G2 turn_left)"
    );
    // A prior without a tree is about the pair: fine.
    let mut m2 = m.clone();
    m2.trees.retain(|t| t.goal != 0);
    assert!(check_row_pair(&m2, 0, TurnRight).is_ok());
    // And a tree without a prior.
    let mut m3 = m.clone();
    m3.priors.retain(|p| p.goal != 0);
    assert!(check_row_pair(&m3, 0, TurnRight).is_ok());
    let e = explain_prediction(&m, &[(5, StraightOn, row(1.0, 1.0, 0.0, 0.0))])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("the model has no goal G5 (its goals: G0, G1, G2)"),
        "{e}"
    );
    // No trees: average depth 0, not NaN.
    assert_eq!(average_depth(&[]), 0.0);
}

/// The numbers of an SVG attribute.
fn attr(n: roxmltree::Node, name: &str) -> f64 {
    n.attribute(name)
        .unwrap_or_else(|| panic!("no {name} on {n:?}"))
        .parse()
        .unwrap()
}

/// Checks a tree's SVG figure against its layout: the canvas holds every level and column
/// (at least 420 wide), each node's box is centred on its column and level (190 × 110 cells
/// inside a 30 margin, 60 down for the title), its two texts are centred in it, each edge
/// runs from the bottom of its parent's box to the top of its child's, with its label a
/// little past half way along it, and every rule's text fits its box, at 12 pt when it can.
fn check_svg_geometry(gt: &grit_sumo::tree::GoalTree) {
    let svg = tree_svg(gt);
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let root = doc.root_element();
    let pos = layout(&gt.tree);
    let cols = pos.iter().map(|p| p.0).fold(0.0, f64::max) + 1.0;
    let levels = pos.iter().map(|p| p.1).max().unwrap() + 1;
    let (w, h) = (attr(root, "width"), attr(root, "height"));
    assert_eq!(w, (cols * 190.0 + 60.0).max(420.0).round(), "{cols} columns");
    assert_eq!(
        h,
        60.0 + (levels - 1) as f64 * 110.0 + 40.0 + 30.0,
        "{levels} levels"
    );
    assert_eq!(root.attribute("viewBox"), Some(format!("0 0 {w} {h}").as_str()));
    let title = root.children().find(|n| n.has_tag_name("text")).unwrap();
    assert_eq!(
        title.text(),
        Some(format!("Tree for G{} {}", gt.goal, gt.goal_type).as_str())
    );
    let kids: Vec<roxmltree::Node> = root.children().filter(|n| n.is_element()).collect();
    let boxes: Vec<roxmltree::Node> = kids
        .iter()
        .copied()
        .filter(|n| n.has_tag_name("rect") && n.attribute("stroke") == Some("#344054"))
        .collect();
    assert_eq!(boxes.len(), gt.tree.nodes.len());
    // Coordinates are written to 0.1, so a centre (x + width / 2) is off by up to 0.1.
    let near = |a: f64, b: f64| (a - b).abs() <= 0.11;
    // Centre x and top y of node i's box, from the layout.
    let cx = |i: usize| 30.0 + pos[i].0 * 190.0 + 95.0;
    let top = |i: usize| 60.0 + pos[i].1 as f64 * 110.0;
    for (i, b) in boxes.iter().enumerate() {
        let (x, y, bw) = (attr(*b, "x"), attr(*b, "y"), attr(*b, "width"));
        assert_eq!(attr(*b, "height"), 40.0);
        assert!(
            near(x + bw / 2.0, cx(i)) && near(y, top(i)),
            "node {i}: {x} {y} {bw}"
        );
        assert!(
            x >= 0.0 && x + bw <= w && y + 40.0 <= h,
            "node {i} leaves the canvas"
        );
        assert!((70.0..=182.0).contains(&bw), "node {i}: box {bw} wide");
        // Its likelihood and its rule follow it, centred, 16 and 32 below its top.
        let k = kids.iter().position(|n| n == b).unwrap();
        let (lt, rt) = (kids[k + 1], kids[k + 2]);
        assert!(near(attr(lt, "x"), cx(i)) && near(attr(lt, "y"), y + 16.0));
        assert!(near(attr(rt, "x"), cx(i)) && near(attr(rt, "y"), y + 32.0));
        let rule = rt.text().unwrap();
        // As wide as its rule at 12 pt (counted as at least 8 characters) with 7 on each
        // side, within [70, 182].
        let want = (rule.chars().count().max(8) as f64 * 6.6 + 14.0).clamp(70.0, 182.0);
        assert!(
            near(bw, want),
            "node {i}: '{rule}' in a box {bw} wide, not {want}"
        );
        let fs = attr(rt, "font-size");
        let text_w = |fs: f64| rule.chars().count() as f64 * 0.55 * fs;
        assert!(
            text_w(fs) <= bw,
            "node {i}: '{rule}' at {fs} pt in a box {bw} wide"
        );
        assert_eq!(
            fs == 12.0,
            text_w(12.0) + 14.0 <= 182.0,
            "node {i}: '{rule}' at {fs} pt"
        );
    }
    // Edges in node order, true child first; each line followed by its label's box and text.
    let lines: Vec<usize> = (0..kids.len())
        .filter(|&k| kids[k].has_tag_name("line"))
        .collect();
    let edges: Vec<(usize, usize)> = gt
        .tree
        .nodes
        .iter()
        .enumerate()
        .filter_map(|(i, n)| n.split.map(|s| (i, s)))
        .flat_map(|(i, s)| [(i, s.true_child as usize), (i, s.false_child as usize)])
        .collect();
    assert_eq!(lines.len(), edges.len());
    for (&k, &(p, c)) in lines.iter().zip(&edges) {
        let l = kids[k];
        let (x1, y1, x2, y2) = (attr(l, "x1"), attr(l, "y1"), attr(l, "x2"), attr(l, "y2"));
        assert!(
            near(x1, cx(p)) && near(y1, top(p) + 40.0),
            "edge {p}->{c} starts at {x1} {y1}"
        );
        assert!(
            near(x2, cx(c)) && near(y2, top(c)),
            "edge {p}->{c} ends at {x2} {y2}"
        );
        let (lr, lt) = (kids[k + 1], kids[k + 2]);
        let (mx, my) = (attr(lt, "x"), attr(lt, "y"));
        assert!(near(mx, x1 + 0.55 * (x2 - x1)) && near(my, y1 + 0.55 * (y2 - y1)));
        let lw = attr(lr, "width");
        assert!(near(attr(lr, "x") + lw / 2.0, mx) && near(attr(lr, "y"), my - 12.0));
        assert_eq!(lw, lt.text().unwrap().chars().count() as f64 * 7.0 + 6.0);
    }
}

#[test]
fn svg_boxes_and_edges_are_drawn_where_the_layout_puts_them() {
    // Pins the SVG's geometry (mutation testing: its canvas size, cell arithmetic and edge
    // ends were unchecked; only the counts of elements and some texts were).
    use support::{leaf, split};
    let m = hand();
    for gt in &m.trees {
        check_svg_geometry(gt);
    }
    for seed in [11, 12] {
        check_svg_geometry(&support::random_model(seed, 1, 7, 0.2).trees[0]);
    }
    // One leaf: the canvas keeps its minimum width. A long rule is set smaller.
    check_svg_geometry(&one_tree(leaf(0.7)).trees[0]);
    let long = one_tree(split(
        7,
        12345.678,
        leaf(0.9),
        split(2, 5.5, leaf(0.2), leaf(0.6)),
    ));
    check_svg_geometry(&long.trees[0]);
    let svg = tree_svg(&long.trees[0]);
    assert!(
        svg.contains(
            "font-size=\"10\" text-anchor=\"middle\" fill=\"#344054\">oncoming_vehicle_dist &gt; 12345.68<"
        ),
        "{svg}"
    );
    assert!(
        svg.contains("font-size=\"12\" text-anchor=\"middle\" fill=\"#344054\">speed &gt; 5.50<"),
        "{svg}"
    );
}

#[test]
fn dot_figures_are_named_and_titled_by_their_tree() {
    let m = hand();
    for gt in &m.trees {
        let name = format!("G{} {}", gt.goal, gt.goal_type);
        let dot = tree_dot(gt);
        assert!(dot.starts_with(&format!("digraph \"{name}\" {{\n")), "{dot}");
        assert!(
            dot.contains(&format!("label=\"Tree for {name}\"; labelloc=t;")),
            "{dot}"
        );
    }
}

#[test]
fn a_value_on_the_threshold_takes_the_false_branch_and_reads_as_equal() {
    // Pins path_steps' `x > t` (as the trees walk: a value on the threshold is not above it)
    // and threshold_and_value's two fallbacks (mutation testing: `>` → `>=` and the
    // `value == threshold` test survived). Root (0.9 + 0.3) / 2 = 0.6, so F weighs 0.5.
    use support::{leaf, split};
    let m = one_tree(split(2, 5.5, leaf(0.9), leaf(0.3)));
    let ex = explain_prediction(&m, &[(0, StraightOn, only(2, 5.5))]).unwrap();
    let st = &ex[0].steps[0];
    assert!(!st.went_true);
    assert_eq!(ex[0].likelihood, 0.3);
    assert_eq!(st.likelihood, m.trees[0].tree.likelihood(&only(2, 5.5)));
    // Exactly on it: both at two decimals, the threshold's own precision.
    assert_eq!(st.clause(), "its speed is at most 5.50 m/s (here 5.50, ×0.50)");
    // Above it by less than six decimals show: both written in full, so they differ.
    let ex = explain_prediction(&m, &[(0, StraightOn, only(2, 5.500_000_1))]).unwrap();
    let st = &ex[0].steps[0];
    assert!(st.went_true);
    assert_eq!(st.clause(), "its speed is above 5.5 m/s (here 5.5000001, ×1.50)");
}

#[test]
fn an_undefined_posterior_names_the_rows_without_a_prior_and_the_goals_with_one() {
    // Pins the message of a posterior with Σ prior · likelihood = 0 (mutation testing: its
    // list of the model's goals, those of positive prior, was unchecked).
    use support::leaf;
    let m = support::model(&[
        (0, StraightOn, 1.0, leaf(0.7)),
        (1, TurnLeft, 0.0, leaf(0.6)),
        (2, TurnRight, 0.0, leaf(0.4)),
    ]);
    let e = explain_prediction(&m, &[(1, TurnLeft, only(0, 1.0)), (2, TurnRight, only(0, 1.0))])
        .unwrap_err()
        .to_string();
    assert!(
        e.ends_with(
            "the posterior is undefined: Σ prior·likelihood = 0; the model has no prior for \
             G1:turn_left, G2:turn_right (its goals: G0:straight_on)"
        ),
        "{e}"
    );
    // With the goal of positive prior among the rows, it is defined.
    let ex = explain_prediction(&m, &[(1, TurnLeft, only(0, 1.0)), (0, StraightOn, only(0, 1.0))]).unwrap();
    assert_eq!((ex[0].posterior, ex[1].posterior), (0.0, 1.0));
}
