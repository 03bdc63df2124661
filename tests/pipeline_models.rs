//! The committed models (`models/*.json`): every one loads with this build's schema and
//! feature names, matches its scenario, and the four SUMO scenarios have one.

use grit_sumo::features::FEATURE_NAMES;
use grit_sumo::pipeline::{check_model, default_model_path};
use grit_sumo::scenario::Scenario;
use grit_sumo::tree::{GritModel, MODEL_SCHEMA_VERSION};

#[test]
fn every_committed_model_matches_the_current_features_and_its_scenario() {
    let dir = grit_sumo::util::repo_dir().join("models");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    names.sort();
    assert!(!names.is_empty());
    for p in &names {
        let m = GritModel::load(p).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(m.schema_version, MODEL_SCHEMA_VERSION, "{}", p.display());
        assert_eq!(m.feature_names, FEATURE_NAMES, "{}", p.display());
        assert_eq!(
            p.file_stem().unwrap().to_str().unwrap(),
            m.scenario,
            "file name = scenario name"
        );
        let sc = Scenario::by_name(&m.scenario).unwrap();
        check_model(&m, &sc, p).unwrap();
        // One tree and one prior per configured (goal, type) pair.
        let pairs: usize = sc.goals.iter().map(|g| g.types.len()).sum();
        assert_eq!(m.trees.len(), pairs, "{}", p.display());
        assert_eq!(m.priors.len(), pairs, "{}", p.display());
        let total: f64 = m.priors.iter().map(|p| p.prior).sum();
        assert!((total - 1.0).abs() < 1e-9, "priors sum to {total}");
        assert_eq!(m.data_hash.len(), 64);
        // Trained on data: some tree has a split.
        assert!(m.trees.iter().any(|t| t.tree.nodes.len() > 1), "{}", p.display());
    }
    for s in [
        "t_junction",
        "crossroad_marked",
        "crossroad_unmarked",
        "roundabout",
    ] {
        let sc = Scenario::by_name(s).unwrap();
        assert!(default_model_path(&sc).is_file(), "models/{s}.json is missing");
    }
}

#[test]
fn a_model_with_a_renamed_feature_is_refused() {
    let p = grit_sumo::util::repo_dir().join("models/t_junction.json");
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    v["feature_names"][7] = "oncoming_dist".into();
    let tmp = tempfile::tempdir().unwrap();
    let q = tmp.path().join("m.json");
    std::fs::write(&q, serde_json::to_string(&v).unwrap()).unwrap();
    let e = GritModel::load(&q).unwrap_err().to_string();
    assert!(e.contains("feature names") && e.contains("m.json"), "{e}");
    // Another scenario's goal types are refused by check_model.
    let m = GritModel::load(&p).unwrap();
    let other = Scenario::by_name("roundabout").unwrap();
    let e = check_model(&m, &other, &p).unwrap_err().to_string();
    assert!(e.contains("trained for scenario"), "{e}");
}

/// Retraining the T-junction model from its scenario's seeds reproduces the committed file
/// byte for byte: the committed models are current with this build's simulation, features and
/// training (if this fails after a deliberate change, retrain with
/// `grit train --scenario <name>` for the four SUMO scenarios and commit the models).
#[test]
fn retraining_t_junction_reproduces_the_committed_model() {
    use grit_sumo::pipeline::{self, Inputs, NoProgress, Part, TrainOptions};
    let sc = Scenario::by_name("t_junction").unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let inputs = Inputs {
        recordings: Some(tmp.path().to_path_buf()),
        ..Inputs::default()
    };
    let pm = pipeline::prepared_map(&sc, None).unwrap();
    let train = pipeline::dataset_of_part(&sc, &pm, &inputs, Part::Train, &NoProgress).unwrap();
    let valid = pipeline::dataset_of_part(&sc, &pm, &inputs, Part::Valid, &NoProgress).unwrap();
    let g = pipeline::train(&sc, &train, &valid, &TrainOptions::default()).unwrap();
    let out = tmp.path().join("t_junction.json");
    g.model.save(&out).unwrap();
    let committed = std::fs::read(default_model_path(&sc)).unwrap();
    assert!(
        std::fs::read(&out).unwrap() == committed,
        "models/t_junction.json is stale: retrain with `grit train --scenario t_junction`"
    );
}

#[test]
fn a_missing_model_says_whether_it_was_given_and_how_to_get_one() {
    use grit_sumo::pipeline::missing_model;
    let tmp = tempfile::tempdir().unwrap();
    let gone = tmp.path().join("heckstrasse.json");
    let heck = Scenario::by_name("heckstrasse").unwrap();
    let tj = Scenario::by_name("t_junction").unwrap();
    // A default that does not exist: the scenario has no model; the train command for a
    // real site takes --data.
    assert_eq!(
        missing_model(&heck, &gone, false).unwrap(),
        format!(
            "scenario 'heckstrasse' has no model: its default {} does not exist",
            gone.display()
        )
    );
    assert_eq!(
        grit_sumo::pipeline::train_command(&heck),
        "grit train --scenario heckstrasse --data DIR --out M.json"
    );
    assert_eq!(
        grit_sumo::pipeline::train_command(&tj),
        "grit train --scenario t_junction --out M.json"
    );
    // A given file: named as given, as missing or as a directory.
    assert_eq!(
        missing_model(&tj, &gone, true).unwrap(),
        format!("model file {} does not exist", gone.display())
    );
    assert!(missing_model(&tj, tmp.path(), true)
        .unwrap()
        .contains("is a directory"));
    // A file: nothing to say.
    assert_eq!(missing_model(&tj, &default_model_path(&tj), false), None);
}
