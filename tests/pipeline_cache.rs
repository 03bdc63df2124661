//! The recordings cache of SUMO scenarios (`pipeline::load_recordings`): missing seeds are
//! simulated and stamped, stale stamps re-simulate, recordings without a stamp (the user's own)
//! are used as they are; split parts; model checks.

use grit_sumo::pipeline::{self, Inputs, NoProgress, Part, SimOverrides};
use grit_sumo::scenario::Scenario;
use std::path::Path;

fn inputs(dir: &Path, duration: f64) -> Inputs {
    Inputs {
        data: None,
        recordings: Some(dir.to_path_buf()),
        sim: SimOverrides {
            duration: Some(duration),
        },
    }
}

#[test]
fn cache_simulates_missing_and_stale_seeds_and_keeps_user_recordings() {
    let sc = Scenario::by_name("t_junction").unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let a = tmp.path().join("a");
    let recs = pipeline::load_recordings(&sc, &inputs(&a, 20.0), &[3], &NoProgress).unwrap();
    assert_eq!(recs.len(), 1);
    assert_eq!(recs[0].meta.id, 3);
    assert_eq!(recs[0].meta.duration, 20.0);
    let stamp = pipeline::stamp_path(&a, 3);
    let st: pipeline::SimulationStamp =
        serde_json::from_str(&std::fs::read_to_string(&stamp).unwrap()).unwrap();
    assert_eq!(st.params.seed, 3);
    assert_eq!(st.params.duration, 20.0);
    assert_eq!(st.scenario, "t_junction");
    let tracks = a.join("03_tracks.csv");
    let before = std::fs::metadata(&tracks).unwrap().modified().unwrap();
    // Same request: nothing is simulated again.
    let again =
        pipeline::ensure_simulated(&sc, &a, &[3], &SimOverrides { duration: Some(20.0) }, &NoProgress)
            .unwrap();
    assert!(again.is_empty());
    assert_eq!(std::fs::metadata(&tracks).unwrap().modified().unwrap(), before);
    // The user's copy without a stamp is used as it is, whatever duration is asked for.
    let b = tmp.path().join("b");
    std::fs::create_dir(&b).unwrap();
    for f in ["03_tracks.csv", "03_tracksMeta.csv", "03_recordingMeta.csv"] {
        std::fs::copy(a.join(f), b.join(f)).unwrap();
    }
    let user = pipeline::load_recordings(&sc, &inputs(&b, 40.0), &[3], &NoProgress).unwrap();
    assert_eq!(user[0], recs[0]);
    assert!(!pipeline::stamp_path(&b, 3).exists());
    // Another duration re-simulates the stamped recording.
    let longer = pipeline::load_recordings(&sc, &inputs(&a, 24.0), &[3], &NoProgress).unwrap();
    assert_eq!(longer[0].meta.duration, 24.0);
    // A damaged stamp re-simulates too.
    std::fs::write(&stamp, "{").unwrap();
    let done = pipeline::ensure_simulated(&sc, &a, &[3], &SimOverrides { duration: Some(24.0) }, &NoProgress)
        .unwrap();
    assert_eq!(done.len(), 1);
    assert_eq!(
        pipeline::load_recordings(&sc, &inputs(&a, 24.0), &[3], &NoProgress).unwrap(),
        longer
    );
}

#[test]
fn a_recording_that_cannot_be_written_says_why_it_was_simulated() {
    let sc = Scenario::by_name("t_junction").unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("rec");
    pipeline::load_recordings(&sc, &inputs(&dir, 4.0), &[5], &NoProgress).unwrap();
    // A name taken by a directory stands for any unwritable recordings directory.
    let meta = dir.join("05_tracksMeta.csv");
    std::fs::remove_file(&meta).unwrap();
    std::fs::create_dir(&meta).unwrap();
    let err = pipeline::load_recordings(&sc, &inputs(&dir, 6.0), &[5], &NoProgress)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains(&format!(
            "writing recording 05 of scenario 't_junction' into {} (simulated because it was \
             simulated with other parameters",
            dir.display()
        )) && err.contains("05_tracksMeta.csv"),
        "{err}"
    );
    std::fs::remove_file(dir.join("05_tracks.csv")).unwrap();
    let err = pipeline::load_recordings(&sc, &inputs(&dir, 6.0), &[5], &NoProgress)
        .unwrap_err()
        .to_string();
    assert!(err.contains("(simulated because it is missing)"), "{err}");
}

#[test]
fn a_duration_of_no_whole_steps_is_refused_even_when_its_recording_is_cached() {
    // A recording an older build simulated at 4.01 s (stamped so): asked for again, it is
    // refused, not used with a duration that is not what was simulated.
    let sc = Scenario::by_name("t_junction").unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("rec");
    pipeline::load_recordings(&sc, &inputs(&dir, 4.0), &[5], &NoProgress).unwrap();
    let stamp = pipeline::stamp_path(&dir, 5);
    let mut st: pipeline::SimulationStamp =
        serde_json::from_str(&std::fs::read_to_string(&stamp).unwrap()).unwrap();
    st.params.duration = 4.01;
    std::fs::write(&stamp, serde_json::to_string(&st).unwrap()).unwrap();
    let err = pipeline::ensure_simulated(
        &sc,
        &dir,
        &[5],
        &SimOverrides { duration: Some(4.01) },
        &NoProgress,
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("duration 4.01 s is not a whole number of 0.04 s steps"),
        "{err}"
    );
}

#[test]
fn another_scenarios_recording_is_refused_not_replaced() {
    // A recordings directory of t_junction runs given to a roundabout run: the stamped
    // recording is refused with its stamp named, and its files are left as they were.
    let tj = Scenario::by_name("t_junction").unwrap();
    let rb = Scenario::by_name("roundabout").unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("rec");
    pipeline::load_recordings(&tj, &inputs(&dir, 4.0), &[5], &NoProgress).unwrap();
    let tracks = dir.join("05_tracks.csv");
    let (bytes, stamp) = (
        std::fs::read(&tracks).unwrap(),
        std::fs::read(pipeline::stamp_path(&dir, 5)).unwrap(),
    );
    let err = pipeline::load_recordings(&rb, &inputs(&dir, 4.0), &[5], &NoProgress).unwrap_err();
    assert!(
        matches!(&err, grit_sumo::Error::Pipeline(pipeline::PipelineError::OtherScenario {
            id: 5, scenario, other, ..
        }) if scenario == "roundabout" && other == "t_junction"),
        "{err:?}"
    );
    let err = err.to_string();
    assert!(err.contains("05_simulation.json"), "{err}");
    assert!(
        err.contains("'t_junction'") && err.contains("'roundabout'"),
        "{err}"
    );
    assert_eq!(std::fs::read(&tracks).unwrap(), bytes);
    assert_eq!(std::fs::read(pipeline::stamp_path(&dir, 5)).unwrap(), stamp);
}

#[test]
fn split_parts_and_names() {
    let sc = Scenario::by_name("t_junction").unwrap();
    assert_eq!(Part::Train.ids(&sc), sc.split.train);
    assert_eq!(Part::Test.ids(&sc), sc.split.test);
    let all = Part::All.ids(&sc);
    assert_eq!(
        all.len(),
        sc.split.train.len() + sc.split.valid.len() + sc.split.test.len()
    );
    for p in [Part::Train, Part::Valid, Part::Test, Part::All] {
        assert_eq!(p.as_str().parse::<Part>().unwrap(), p);
    }
    assert!("training"
        .parse::<Part>()
        .unwrap_err()
        .contains("train, valid, test or all"));
}

#[test]
fn a_real_site_needs_its_dataset() {
    let sc = Scenario::by_name("round").unwrap();
    let e = pipeline::prepared_map(&sc, None).unwrap_err();
    assert!(
        matches!(&e, grit_sumo::Error::Pipeline(pipeline::PipelineError::NeedsData { dataset, .. })
            if dataset == "rounD"),
        "{e:?}"
    );
    let e = e.to_string();
    assert!(e.contains("--data DIR") && e.contains("rounD"), "{e}");
    let e = pipeline::load_recordings(&sc, &Inputs::default(), &[2], &NoProgress)
        .unwrap_err()
        .to_string();
    assert!(e.contains("--data DIR"), "{e}");
}

#[test]
fn the_pipelines_own_checks_are_typed_errors() {
    use grit_sumo::pipeline::PipelineError;
    use grit_sumo::Error;
    let sc = Scenario::by_name("t_junction").unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("rec");
    pipeline::load_recordings(&sc, &inputs(&dir, 4.0), &[5], &NoProgress).unwrap();
    // A part with no seed.
    let mut empty = sc.clone();
    empty.split.test.clear();
    let pm = pipeline::prepared_map(&empty, None).unwrap();
    let err =
        pipeline::dataset_of_part(&empty, &pm, &inputs(&dir, 4.0), Part::Test, &NoProgress).unwrap_err();
    assert!(
        matches!(
            err,
            Error::Pipeline(PipelineError::EmptyPart { part: Part::Test, .. })
        ),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        "scenario 't_junction' has no test recordings in its split"
    );
    // The writer's error keeps its parts.
    let meta = dir.join("05_tracksMeta.csv");
    std::fs::remove_file(&meta).unwrap();
    std::fs::create_dir(&meta).unwrap();
    let err = pipeline::load_recordings(&sc, &inputs(&dir, 6.0), &[5], &NoProgress).unwrap_err();
    assert!(
        matches!(&err, Error::Pipeline(PipelineError::WriteRecording { id: 5, why, .. })
            if why.starts_with("it was simulated with other parameters")),
        "{err:?}"
    );
    // The writer's own error is its source, naming the file.
    let source = std::error::Error::source(&err).expect("a source").to_string();
    assert!(source.contains("05_tracksMeta.csv"), "{source}");
}
