//! The evaluation side of the pipeline on synthetic rows: GRIT and GRIT-no-DT side by side,
//! the no-DT baseline equal to the argmax of the priors over the reachable goals, tables, model
//! checks against a scenario, training refusing rows of another scenario.

use grit_sumo::pipeline::{self, accuracy_table, check_model, rises_with_fraction, TrainOptions};
use grit_sumo::scenario::{synthetic::SumoSource, GoalType, Scenario, Source, Split};
use grit_sumo::tree::synth::{goals_with_types, synthetic_rows};
use std::collections::BTreeMap;
use std::path::Path;

fn scenario() -> Scenario {
    let src: SumoSource = toml::from_str("net = \"x.net.xml\"").unwrap();
    Scenario {
        name: "synth".into(),
        description: String::new(),
        goal_radius: 1.5,
        goals: goals_with_types(3, &[GoalType::TurnLeft, GoalType::StraightOn]),
        split: Split::default(),
        source: Source::Sumo(src),
        training: None,
        dir: ".".into(),
    }
}

#[test]
fn grit_and_no_dt_side_by_side() {
    let sc = scenario();
    let train = synthetic_rows(&sc.goals, 300, 1, 1);
    let valid = synthetic_rows(&sc.goals, 80, 2, 2);
    let test = synthetic_rows(&sc.goals, 80, 3, 3);
    let opts = TrainOptions {
        alphas: vec![1.0],
        ccp_alphas: vec![0.0, 0.01],
        ..TrainOptions::default()
    };
    let g = pipeline::train(&sc, &train, &valid, &opts).unwrap();
    assert_eq!(g.table.len(), 2);
    let table = pipeline::grid_table(&g);
    assert_eq!(table.lines().count(), 3);
    assert_eq!(table.matches(" *").count(), 1, "{table}");
    let mut ev = pipeline::evaluate(&g.model, &test).unwrap();
    assert_eq!(ev.evals.len(), 2);
    assert_eq!(ev.evals[0].method, pipeline::GRIT);
    assert_eq!(ev.evals[1].method, pipeline::GRIT_NO_DT);
    let samples: std::collections::BTreeSet<_> =
        test.iter().map(|r| (r.episode, r.agent_id, r.frame_id)).collect();
    assert_eq!(ev.samples[0].len(), samples.len());
    assert_eq!(ev.evals[0].overall.n, samples.len());
    // GRIT-no-DT predicts the reachable goal with the highest prior (lowest index at ties).
    let mut by_sample: BTreeMap<(u32, u32, u32), Vec<&grit_sumo::dataset::Row>> = BTreeMap::new();
    for r in &test {
        by_sample
            .entry((r.episode, r.agent_id, r.frame_id))
            .or_default()
            .push(r);
    }
    let mut correct = 0usize;
    for rows in by_sample.values() {
        let mut best: Option<(f64, usize)> = None;
        for r in rows {
            let p = g.model.prior(r.possible_goal, r.goal_type);
            if best.is_none_or(|(bp, bg)| p > bp || (p == bp && r.possible_goal < bg)) {
                best = Some((p, r.possible_goal));
            }
        }
        correct += usize::from(best.unwrap().1 == rows[0].true_goal);
    }
    let acc = correct as f64 / by_sample.len() as f64;
    assert!((ev.evals[1].overall.accuracy.mean - acc).abs() < 1e-12);
    // The synthetic features are informative: GRIT beats the priors.
    let m = ev.mean_accuracy();
    assert!(m[0].1 > m[1].1, "{m:?}");
    let t = accuracy_table(&ev.evals);
    assert_eq!(t.lines().count(), 3);
    assert!(t.lines().nth(1).unwrap().starts_with("GRIT "));
    // The evaluation directory.
    let tmp = tempfile::tempdir().unwrap();
    let files = pipeline::write_eval_dir(tmp.path(), "synth", &ev).unwrap();
    assert!(files.iter().all(|p| p.is_file()));
    assert!(tmp.path().join("predictions_grit_no_dt.csv").is_file());
    // What `grit eval` checks before it works is what is written, in order, and nothing else.
    assert_eq!(
        files,
        pipeline::eval_dir_files(tmp.path(), !ev.timings.is_empty())
    );
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), files.len());
    ev.timings = vec![("t".into(), grit_sumo::eval::timing_stats(&[1e-5, 2e-5]).unwrap())];
    let tmp = tempfile::tempdir().unwrap();
    let files = pipeline::write_eval_dir(tmp.path(), "synth", &ev).unwrap();
    assert_eq!(files, pipeline::eval_dir_files(tmp.path(), true));
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), files.len());
}

#[test]
fn rising_accuracy_is_recognised() {
    use grit_sumo::eval::{evaluate, SamplePosterior};
    // Accuracy k/10 in bin k (10 vehicles per bin), then the reverse.
    let mk = |rising: bool| {
        let mut v = Vec::new();
        for k in 0..11u32 {
            for a in 0..10u32 {
                let right = if rising { a < k } else { a < 10 - k };
                v.push(SamplePosterior {
                    episode: 1,
                    agent_id: a,
                    frame_id: k,
                    fraction_observed: k as f64 / 10.0,
                    true_goal: 0,
                    true_goal_type: grit_sumo::scenario::GoalType::StraightOn,
                    goals: vec![0, 1],
                    goal_types: vec![grit_sumo::scenario::GoalType::StraightOn; 2],
                    probs: if right { vec![0.9, 0.1] } else { vec![0.1, 0.9] },
                });
            }
        }
        evaluate("m", &v).unwrap()
    };
    assert!(rises_with_fraction(&mk(true)));
    assert!(!rises_with_fraction(&mk(false)));
}

#[test]
fn models_that_do_not_fit_the_scenario_are_refused() {
    let sc = scenario();
    let train = synthetic_rows(&sc.goals, 100, 1, 1);
    let mut m = grit_sumo::tree::train_model(
        "synth",
        &sc.goals,
        &train,
        grit_sumo::tree::default_hyper(),
        grit_sumo::tree::FeatureOrder::Deterministic,
    )
    .unwrap();
    let p = Path::new("m.json");
    check_model(&m, &sc, p).unwrap();
    let mut other = sc.clone();
    other.goals.pop();
    let e = check_model(&m, &other, p).unwrap_err().to_string();
    assert!(e.contains("m.json") && e.contains("has 2 goals"), "{e}");
    let mut narrower = sc.clone();
    narrower.goals[1].types = vec![GoalType::TurnLeft];
    let e = check_model(&m, &narrower, p).unwrap_err().to_string();
    assert!(e.contains("straight_on") && e.contains("does not allow"), "{e}");
    m.scenario = "elsewhere".into();
    let e = check_model(&m, &sc, p).unwrap_err().to_string();
    assert!(e.contains("trained for scenario 'elsewhere'"), "{e}");
}

#[test]
fn training_refuses_rows_of_another_scenario() {
    let sc = scenario();
    let opts = TrainOptions {
        alphas: vec![1.0],
        ccp_alphas: vec![0.0],
        ..TrainOptions::default()
    };
    let train = synthetic_rows(&sc.goals, 60, 1, 1);
    let valid = synthetic_rows(&sc.goals, 20, 2, 2);
    pipeline::train(&sc, &train, &valid, &opts).unwrap();

    // The same rows for a scenario whose goal 1 configures only turn_left (so every dataset of
    // it has turn_left there): the first row with goal 1 as straight_on (its possible goal,
    // else its true goal) is refused, by its index.
    let mut narrower = sc.clone();
    narrower.goals[1].types = vec![GoalType::TurnLeft];
    let so1 = |g: usize, t: GoalType| g == 1 && t == GoalType::StraightOn;
    let at = train
        .iter()
        .position(|r| so1(r.possible_goal, r.goal_type) || so1(r.true_goal, r.true_goal_type))
        .unwrap();
    let col = if so1(train[at].possible_goal, train[at].goal_type) {
        "goal_type"
    } else {
        "true_goal_type"
    };
    let e = pipeline::train(&narrower, &train, &valid, &opts)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with(&format!("training row {at} (episode 1, ")), "{e}");
    assert!(
        e.contains(&format!(
            "column {col}: straight_on is not the goal type of goal 1 (G1) in scenario 'synth' \
             (its only type is turn_left)"
        )),
        "{e}"
    );
    // With two types at goal 1, straight_on is a computed type it does not configure: such
    // rows occur in the scenario's own datasets (no prior, probability 0) and are kept.
    let mut two = sc.clone();
    two.goals[1].types = vec![GoalType::TurnLeft, GoalType::TurnRight];
    pipeline::train(&two, &train, &valid, &opts).unwrap();
    // Validation rows of a scenario with four goals: a goal index out of range.
    let four = goals_with_types(4, &[GoalType::TurnLeft, GoalType::StraightOn]);
    let valid4 = synthetic_rows(&four, 20, 2, 2);
    let i = valid4
        .iter()
        .position(|r| r.possible_goal == 3 || r.true_goal == 3)
        .unwrap();
    let e = pipeline::train(&sc, &train, &valid4, &opts)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with(&format!("validation row {i} ")), "{e}");
    assert!(
        e.contains("3 is not a goal of scenario 'synth' (its goals are 0 to 2)"),
        "{e}"
    );

    // From a CSV: the file and line (header on line 1, so row i on line i + 2).
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("valid4.csv");
    grit_sumo::dataset::write_csv(&p, &valid4).unwrap();
    let e = grit_sumo::dataset::read_csv_for(&p, &sc).unwrap_err().to_string();
    assert!(e.starts_with(&format!("{}:{}: ", p.display(), i + 2)), "{e}");
    assert!(
        e.contains("scenario 'synth'") && e.contains("another scenario"),
        "{e}"
    );
    let p = dir.path().join("valid.csv");
    grit_sumo::dataset::write_csv(&p, &valid).unwrap();
    assert_eq!(grit_sumo::dataset::read_csv_for(&p, &sc).unwrap(), valid);
}
