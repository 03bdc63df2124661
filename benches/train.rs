//! Training all trees of a scenario-sized synthetic GRIT dataset (4 goals × 3 types, ~20k rows)
//! with and without a 3 α × 4 ccp_alpha grid search. Target: under 5 s for a scenario.
//!
//! Run: `cargo bench --bench train`. Prints wall-clock seconds of one run of each, then divan's
//! statistics.

use grit_sumo::scenario::GoalType;
use grit_sumo::select::grid_search;
use grit_sumo::tree::synth::{goals_with_types, synthetic_rows};
use grit_sumo::tree::{default_hyper, train_model, FeatureOrder};
use std::time::Instant;

const ALPHAS: [f64; 3] = [0.1, 1.0, 10.0];
const CCPS: [f64; 4] = [0.0, 0.001, 0.003, 0.01];

fn data() -> (
    Vec<grit_sumo::scenario::Goal>,
    Vec<grit_sumo::dataset::Row>,
    Vec<grit_sumo::dataset::Row>,
) {
    let goals = goals_with_types(
        4,
        &[GoalType::TurnLeft, GoalType::TurnRight, GoalType::StraightOn],
    );
    let train = synthetic_rows(&goals, 560, 1, 1);
    let valid = synthetic_rows(&goals, 140, 2, 2);
    (goals, train, valid)
}

fn main() {
    let (goals, train, valid) = data();
    let t = Instant::now();
    let m = train_model(
        "bench",
        &goals,
        &train,
        default_hyper(),
        FeatureOrder::Deterministic,
    )
    .unwrap();
    let train_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let g = grid_search(
        "bench",
        &goals,
        &train,
        &valid,
        &ALPHAS,
        &CCPS,
        default_hyper(),
        FeatureOrder::SklearnCompat { seed: 209652396 },
    )
    .unwrap();
    let grid_s = t.elapsed().as_secs_f64();
    println!(
        "train_model: {} train rows, {} trees, {} nodes: {train_s:.3} s",
        train.len(),
        m.trees.len(),
        m.trees.iter().map(|t| t.tree.nodes.len()).sum::<usize>()
    );
    println!(
        "grid_search {}x{} ({} valid rows, {} threads): {grid_s:.3} s; best alpha {} ccp_alpha {}",
        ALPHAS.len(),
        CCPS.len(),
        valid.len(),
        rayon::current_num_threads(),
        g.best.alpha,
        g.best.ccp_alpha
    );
    divan::main();
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn train_all_trees(b: divan::Bencher) {
    let (goals, train, _) = data();
    b.bench(|| {
        train_model(
            "bench",
            &goals,
            &train,
            default_hyper(),
            FeatureOrder::Deterministic,
        )
        .unwrap()
    });
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn grid_search_3x4(b: divan::Bencher) {
    let (goals, train, valid) = data();
    b.bench(|| {
        grid_search(
            "bench",
            &goals,
            &train,
            &valid,
            &ALPHAS,
            &CCPS,
            default_hyper(),
            FeatureOrder::Deterministic,
        )
        .unwrap()
    });
}

#[divan::bench(sample_count = 50)]
fn posterior_one_sample_4_goals(b: divan::Bencher) {
    let (goals, train, valid) = data();
    let m = train_model(
        "bench",
        &goals,
        &train,
        default_hyper(),
        FeatureOrder::Deterministic,
    )
    .unwrap();
    let rec = grit_sumo::infer::Recogniser::new(&m);
    // The first sample with four reachable goals.
    let groups = grit_sumo::infer::group_samples(&valid);
    let g = groups.iter().find(|g| g.len() == 4).expect("a 4-goal sample");
    let cands: Vec<grit_sumo::infer::Candidate> = g.iter().map(|&i| (&valid[i]).into()).collect();
    b.bench(|| {
        rec.posterior(divan::black_box(&cands), grit_sumo::infer::Method::Grit)
            .unwrap()
    });
}

#[divan::bench(sample_count = 10, sample_size = 1)]
fn batch_posterior_valid_split(b: divan::Bencher) {
    let (goals, train, valid) = data();
    let m = train_model(
        "bench",
        &goals,
        &train,
        default_hyper(),
        FeatureOrder::Deterministic,
    )
    .unwrap();
    let rec = grit_sumo::infer::Recogniser::new(&m);
    b.bench(|| rec.batch(&valid, grit_sumo::infer::Method::Grit).unwrap());
}
