//! The pipeline on simulated recordings of the SUMO scenarios:
//! 1. training all trees of a scenario with the default grid search (α × ccp_alpha, chosen by
//!    validation accuracy) on its train/valid seeds (target: under 5 s per scenario), with a
//!    single `train_model` at the chosen point as the baseline;
//! 2. features + posterior per vehicle on the four-goal junctions (`crossroad_marked`: up to
//!    three goals reachable per vehicle; `roundabout`: up to four, U-turns included), over
//!    every test sample (target: under 20 µs), against the posterior alone as the baseline.
//!
//! Run: `cargo bench --bench pipeline`. Recordings are simulated into a temporary directory
//! first (not timed). Prints the figures, then divan's statistics.

use grit_sumo::data::Recording;
use grit_sumo::dataset::Row;
use grit_sumo::features::{FeatureExtractor, FrameView};
use grit_sumo::infer::{group_samples, Candidate, Method, Recogniser};
use grit_sumo::map::PreparedMap;
use grit_sumo::pipeline::{self, Inputs, NoProgress, Part, TrainOptions};
use grit_sumo::scenario::Scenario;
use grit_sumo::tree::{train_model, GritModel};
use std::sync::OnceLock;
use std::time::Instant;

struct Data {
    scenario: Scenario,
    pm: PreparedMap,
    train: Vec<Row>,
    valid: Vec<Row>,
    test_recs: Vec<Recording>,
    test: Vec<Row>,
}

fn data(name: &str, dir: &std::path::Path) -> Data {
    let scenario = Scenario::by_name(name).unwrap();
    let inputs = Inputs {
        recordings: Some(dir.join(name)),
        ..Inputs::default()
    };
    let pm = pipeline::prepared_map(&scenario, None).unwrap();
    let train = pipeline::dataset_of_part(&scenario, &pm, &inputs, Part::Train, &NoProgress).unwrap();
    let valid = pipeline::dataset_of_part(&scenario, &pm, &inputs, Part::Valid, &NoProgress).unwrap();
    let test_recs =
        pipeline::load_recordings(&scenario, &inputs, &Part::Test.ids(&scenario), &NoProgress).unwrap();
    let test = pipeline::build_rows(&scenario, &pm, &test_recs).unwrap();
    Data {
        scenario,
        pm,
        train,
        valid,
        test_recs,
        test,
    }
}

fn tmp() -> &'static tempfile::TempDir {
    static T: OnceLock<tempfile::TempDir> = OnceLock::new();
    T.get_or_init(|| tempfile::tempdir().unwrap())
}

fn crossroad() -> &'static (Data, GritModel) {
    static D: OnceLock<(Data, GritModel)> = OnceLock::new();
    D.get_or_init(|| {
        let d = data("crossroad_marked", tmp().path());
        let g = pipeline::train(&d.scenario, &d.train, &d.valid, &TrainOptions::default()).unwrap();
        (d, g.model)
    })
}

/// (episode, frame, agent) of every test sample (vehicle at a frame).
fn samples_of(d: &Data) -> Vec<(u32, u32, u32)> {
    group_samples(&d.test)
        .into_iter()
        .map(|g| {
            let r = &d.test[g[0]];
            (r.episode, r.frame_id, r.agent_id)
        })
        .collect()
}

/// Features + posterior per vehicle over the test samples, 5 passes; the posterior alone as the
/// baseline.
fn per_vehicle(d: &Data, model: &GritModel) {
    let rec = Recogniser::new(model);
    let fx = FeatureExtractor::new(&d.pm);
    let samples = samples_of(d);
    let mut full = Vec::new();
    let mut post = Vec::new();
    let mut goals = Vec::new();
    let mut cands = Vec::new();
    for _rep in 0..5 {
        for &(ep, frame, agent) in &samples {
            let r = d.test_recs.iter().find(|r| r.meta.id == ep).unwrap();
            let view = FrameView::from_recording(&d.pm, r, frame);
            let tr = r.track(agent).unwrap();
            let (st, first) = (tr.at(frame).unwrap(), &tr.states[0]);
            let t = Instant::now();
            let f = fx.features_all(agent, st, first, &view);
            cands.clear();
            cands.extend(f.iter().map(|g| Candidate {
                goal: g.goal.goal,
                goal_type: g.goal.goal_type,
                features: g.features,
            }));
            let p = rec.posterior(&cands, Method::Grit).unwrap();
            full.push(t.elapsed().as_secs_f64());
            std::hint::black_box(p);
            goals.push(cands.len() as f64);
            let t = Instant::now();
            std::hint::black_box(rec.posterior(&cands, Method::Grit).unwrap());
            post.push(t.elapsed().as_secs_f64());
        }
    }
    let f = grit_sumo::eval::timing_stats(&full).unwrap();
    let p = grit_sumo::eval::timing_stats(&post).unwrap();
    println!(
        "{} ({} goals) test seeds, {} vehicle samples x 5 ({:.2} reachable goals on average): features + posterior per vehicle mean {:.2} µs, p50 {:.2} µs, p99 {:.2} µs; posterior alone mean {:.2} µs (features + posterior = {:.0}x the posterior)",
        d.scenario.name,
        d.scenario.goals.len(),
        samples.len(),
        goals.iter().sum::<f64>() / goals.len() as f64,
        f.mean * 1e6,
        f.p50 * 1e6,
        f.p99 * 1e6,
        p.mean * 1e6,
        f.mean / p.mean
    );
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let opts = TrainOptions::default();
    println!(
        "grid: alphas {:?} x ccp_alphas {:?} ({} points), {} rayon threads",
        opts.alphas,
        opts.ccp_alphas,
        opts.alphas.len() * opts.ccp_alphas.len(),
        rayon::current_num_threads()
    );
    for name in [
        "t_junction",
        "crossroad_marked",
        "crossroad_unmarked",
        "roundabout",
    ] {
        let d = data(name, tmp().path());
        let mut grid_s = Vec::new();
        let mut one_s = Vec::new();
        let mut trees = 0;
        for _ in 0..3 {
            let t = Instant::now();
            let g = pipeline::train(&d.scenario, &d.train, &d.valid, &opts).unwrap();
            grid_s.push(t.elapsed().as_secs_f64());
            let t = Instant::now();
            let m = train_model(&d.scenario.name, &d.scenario.goals, &d.train, g.best, opts.order).unwrap();
            one_s.push(t.elapsed().as_secs_f64());
            trees = m.trees.len();
        }
        let (g, o) = (median(grid_s), median(one_s));
        println!(
            "{name:<19} train {:>6} rows, valid {:>5} rows, {trees:>2} trees: grid search {g:.3} s (median of 3), one train_model {o:.3} s, ratio {:.1}x",
            d.train.len(),
            d.valid.len(),
            g / o
        );
    }

    let (d, model) = crossroad();
    per_vehicle(d, model);
    let d = data("roundabout", tmp().path());
    let g = pipeline::train(&d.scenario, &d.train, &d.valid, &TrainOptions::default()).unwrap();
    per_vehicle(&d, &g.model);
    divan::main();
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn grid_search_crossroad_marked(b: divan::Bencher) {
    let (d, _) = crossroad();
    let opts = TrainOptions::default();
    b.bench(|| pipeline::train(&d.scenario, &d.train, &d.valid, &opts).unwrap());
}

#[divan::bench(sample_count = 100)]
fn features_and_posterior_one_vehicle_crossroad(b: divan::Bencher) {
    let (d, model) = crossroad();
    let rec = Recogniser::new(model);
    let fx = FeatureExtractor::new(&d.pm);
    // The middle one of the samples with the most reachable goals.
    let groups = group_samples(&d.test);
    let most = groups.iter().map(Vec::len).max().unwrap();
    let g: Vec<&Vec<usize>> = groups.iter().filter(|g| g.len() == most).collect();
    let r0 = &d.test[g[g.len() / 2][0]];
    let (ep, frame, agent) = (r0.episode, r0.frame_id, r0.agent_id);
    let r = d.test_recs.iter().find(|r| r.meta.id == ep).unwrap();
    let view = FrameView::from_recording(&d.pm, r, frame);
    let tr = r.track(agent).unwrap();
    let (st, first) = (tr.at(frame).unwrap(), &tr.states[0]);
    // A fresh copy of the frame's view per run (it memoises per frame).
    b.with_inputs(|| view.clone()).bench_local_values(|view| {
        let f = fx.features_all(agent, divan::black_box(st), first, &view);
        let cands: Vec<Candidate> = f
            .iter()
            .map(|g| Candidate {
                goal: g.goal.goal,
                goal_type: g.goal.goal_type,
                features: g.features,
            })
            .collect();
        rec.posterior(&cands, Method::Grit).unwrap()
    });
}
