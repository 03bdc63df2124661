//! The real-site scenario files (scenarios/*.toml), scenario loading and validation, and finding
//! recordings and maps inside a user's inD/rounD copy (fixture trees in tests/data/ind/).

use grit_sumo::scenario::real::{DatasetKind, RealSource};
use grit_sumo::scenario::{GoalType, Scenario, ScenarioError, Source};
use std::path::{Path, PathBuf};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ind")
}

fn real(sc: &Scenario) -> &RealSource {
    sc.real().expect("a real site")
}

#[test]
fn heckstrasse_matches_the_reference() {
    let sc = Scenario::by_name("heckstrasse").unwrap();
    assert_eq!(sc.name, "heckstrasse");
    assert!(sc.dir.ends_with("scenarios"));
    assert_eq!(sc.goal_radius, 1.5);
    let pts: Vec<(f64, f64)> = sc.goals.iter().map(|g| (g.x, g.y)).collect();
    assert_eq!(pts, vec![(17.40, -4.97), (75.18, -56.65), (62.47, -17.54)]);
    use GoalType::*;
    assert_eq!(sc.goals[0].types, vec![TurnRight, StraightOn]);
    assert_eq!(sc.goals[1].types, vec![TurnLeft, StraightOn, UTurn]);
    assert_eq!(sc.goals[2].types, vec![TurnLeft, TurnRight]);
    assert_eq!(
        (
            sc.split.train.clone(),
            sc.split.valid.clone(),
            sc.split.test.clone()
        ),
        (vec![32], vec![31], vec![30])
    );
    let r = real(&sc);
    assert_eq!(r.kind(), Some(DatasetKind::Ind));
    assert_eq!(r.location_id, 3);
    assert_eq!(r.recordings, vec![30, 31, 32]);
    assert_eq!(r.map_files[0], PathBuf::from("heckstrasse.osm"));
    assert!(r.map_files.contains(&PathBuf::from("lanelets/location3.osm")));
    assert_eq!(
        (r.origin.lat, r.origin.lon),
        (50.779082534311605, 6.16478330652822)
    );
    assert_eq!(sc.radius_of(2), Some(1.5));
}

/// The split as episode indices into the recording list, as `core/dataset_split.json` has it.
fn split_indices(sc: &Scenario) -> [Vec<usize>; 3] {
    let r = real(sc);
    let idx = |ids: &[u32]| -> Vec<usize> {
        ids.iter()
            .map(|id| r.recordings.iter().position(|x| x == id).unwrap())
            .collect()
    };
    [idx(&sc.split.train), idx(&sc.split.valid), idx(&sc.split.test)]
}

#[test]
fn ind_crossroads_match_the_reference_split() {
    let b = Scenario::by_name("bendplatz").unwrap();
    assert_eq!(real(&b).location_id, 1);
    assert_eq!(real(&b).recordings, (7..=17).collect::<Vec<u32>>());
    assert_eq!(
        split_indices(&b),
        [vec![7, 4, 9, 1, 10, 2, 6, 3, 5], vec![0], vec![8]]
    );
    assert_eq!(b.goals.len(), 4);
    assert_eq!((b.goals[3].x, b.goals[3].y), (44.2, -42.8));
    assert_eq!(real(&b).map_files[0], PathBuf::from("Bendplatz.osm"));

    let f = Scenario::by_name("frankenberg").unwrap();
    assert_eq!(real(&f).location_id, 2);
    // Recording 25 is omitted, as in the reference.
    assert!(!real(&f).recordings.contains(&25));
    assert_eq!(real(&f).recordings.len(), 11);
    assert_eq!(
        split_indices(&f),
        [vec![10, 1, 9, 8, 0, 2, 6, 4, 3], vec![7], vec![5]]
    );
    assert_eq!((f.goals[1].x, f.goals[1].y), (77.8, -26.4));
    for sc in [&b, &f] {
        for g in &sc.goals {
            assert_eq!(
                g.types,
                vec![GoalType::TurnLeft, GoalType::TurnRight, GoalType::StraightOn]
            );
        }
    }
}

#[test]
fn round_matches_the_reference() {
    let sc = Scenario::by_name("round").unwrap();
    let r = real(&sc);
    assert_eq!(r.kind(), Some(DatasetKind::Round));
    assert_eq!(r.location_id, 0);
    assert_eq!(r.recordings, (2..=23).collect::<Vec<u32>>());
    let [train, valid, test] = split_indices(&sc);
    assert_eq!(train.len(), 18);
    assert_eq!(valid, vec![3, 13]);
    assert_eq!(test, vec![4, 21]);
    assert_eq!(sc.split.valid, vec![5, 15]);
    assert_eq!(sc.split.test, vec![6, 23]);
    // The unused 3 m of round.json is not applied: 1.5 m like the reference's code.
    assert_eq!(sc.goal_radius, 1.5);
    assert!(sc.goals.iter().all(|g| g.radius.is_none()));
    assert!(sc.goals.iter().all(|g| g.types.len() == 4));
    assert_eq!((sc.goals[0].x, sc.goals[0].y), (108.9, -58.5));
    assert!(r.map_files.contains(&PathBuf::from("location0.osm")));
    assert_eq!(
        (r.origin.lat, r.origin.lon),
        (50.89092570488992, 6.1735566304034055)
    );
}

#[test]
fn list_contains_the_real_sites() {
    let names = Scenario::list().unwrap();
    for n in ["bendplatz", "frankenberg", "heckstrasse", "round"] {
        assert!(names.contains(&n.to_string()), "{names:?}");
    }
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(names, sorted);
}

#[test]
fn unknown_scenario_lists_known_ones() {
    match Scenario::by_name("nowhere").unwrap_err() {
        ScenarioError::Unknown { name, known } => {
            assert_eq!(name, "nowhere");
            assert!(known.contains("heckstrasse"), "{known}");
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        Scenario::by_name("../scenarios/heckstrasse").unwrap_err(),
        ScenarioError::Unknown { .. }
    ));
}

fn heckstrasse_text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/heckstrasse.toml")).unwrap()
}

/// Writes an edited copy of heckstrasse.toml and loads it with validation.
fn load_edited(edit: impl Fn(String) -> String) -> (tempfile::TempDir, Result<Scenario, ScenarioError>) {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("heckstrasse.toml");
    std::fs::write(&p, edit(heckstrasse_text())).unwrap();
    let r = Scenario::load_validated(&p);
    (tmp, r)
}

fn assert_invalid(r: Result<Scenario, ScenarioError>, needle: &str) {
    match r {
        Err(ScenarioError::Invalid { path, message }) => {
            assert!(path.ends_with("heckstrasse.toml"), "{}", path.display());
            assert!(message.contains(needle), "'{needle}' not in '{message}'");
        }
        other => panic!("expected Invalid containing '{needle}', got {other:?}"),
    }
}

#[test]
fn validation_rejects_bad_scenarios() {
    let (_t, r) = load_edited(|s| s);
    r.unwrap();
    let (_t, r) = load_edited(|s| s.replace(r#"types = ["turn_left", "turn_right"]"#, "types = []"));
    assert_invalid(r, "goal G2 allows no goal type");
    let (_t, r) = load_edited(|s| s.replace("test = [30]", "test = [33]"));
    assert_invalid(r, "split.test recording 33 is not in source.recordings");
    let (_t, r) = load_edited(|s| s.replace("valid = [31]", "valid = [32]"));
    assert_invalid(r, "recording 32 is listed in split.train and split.valid");
    let (_t, r) = load_edited(|s| s.replace("goal_radius = 1.5", "goal_radius = 0.0"));
    assert_invalid(r, "goal_radius must be positive");
    let (_t, r) = load_edited(|s| s.replace("x = 62.47\n", "x = 62.47\nradius = -2.0\n"));
    assert_invalid(r, "goal G2 radius must be positive");
    let (_t, r) = load_edited(|s| s.replace("name = \"G1\"", "name = \"G0\""));
    assert_invalid(r, "share the name 'G0'");
    let (_t, r) = load_edited(|s| s.replace("dataset = \"ind\"", "dataset = \"highd\""));
    assert_invalid(r, "'highd' is not 'ind' or 'round'");
    let (_t, r) = load_edited(|s| s.replace("\"heckstrasse.osm\",", "\"../heckstrasse.osm\","));
    assert_invalid(r, "must be a relative path inside the dataset");
    let (_t, r) = load_edited(|s| s.replace("lat = 50.779082534311605", "lat = 123.0"));
    assert_invalid(r, "not a valid latitude/longitude");
    let (_t, r) = load_edited(|s| s.replace("recordings = [30, 31, 32]", "recordings = [30, 31, 32, 31]"));
    assert_invalid(r, "lists 31 twice");
    let (_t, r) =
        load_edited(|s| s.replace("turn_right\", \"straight_on\"]", "turn_right\", \"turn_right\"]"));
    assert_invalid(r, "lists goal type turn_right twice");
}

#[test]
fn parse_errors_name_the_file() {
    let (_t, r) = load_edited(|s| s.replace("turn_left", "turn_sideways"));
    match r {
        Err(ScenarioError::Parse { path, message }) => {
            assert!(path.ends_with("heckstrasse.toml"));
            assert!(message.contains("turn_sideways"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    let (_t, r) = load_edited(|s| s.replace("location_id = 3\n", ""));
    assert!(matches!(r, Err(ScenarioError::Parse { .. })), "{r:?}");
    let e = Scenario::load(Path::new("/nonexistent/x.toml")).unwrap_err();
    assert!(matches!(e, ScenarioError::Io { .. }));
    assert!(e.to_string().contains("/nonexistent/x.toml"));
}

#[test]
fn json_scenarios_load_too() {
    let sc = Scenario::by_name("heckstrasse").unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("h.json");
    std::fs::write(&p, serde_json::to_string(&sc).unwrap()).unwrap();
    let back = Scenario::load_validated(&p).unwrap();
    assert_eq!(back.goals, sc.goals);
    assert_eq!(back.source, sc.source);
    assert_eq!(back.dir, tmp.path());
    // A key given twice is refused, as in TOML, not the last one taken (here inside the
    // source table, which is read as a map).
    // (A struct's field twice serde refuses itself; a map's key it would take the last of.)
    let tj = Scenario::by_name("t_junction").unwrap();
    let mut v = serde_json::to_value(&tj).unwrap();
    v["source"]["demand"]["per_arm"] = serde_json::json!({"west": 100.0});
    let text = serde_json::to_string(&v).unwrap();
    assert!(text.contains("{\"west\":100.0}"), "{text}");
    let twice = tmp.path().join("twice.json");
    std::fs::write(
        &twice,
        text.replace("{\"west\":100.0}", "{\"west\":100.0,\"west\":5.0}"),
    )
    .unwrap();
    let e = Scenario::load(&twice).unwrap_err().to_string();
    assert!(
        e.contains("twice.json")
            && e.contains("source.demand.per_arm.west: given twice in one object (line 1"),
        "{e}"
    );
    // Once, it loads.
    let once = tmp.path().join("once.json");
    std::fs::write(&once, &text).unwrap();
    Scenario::load(&once).unwrap();
}

#[test]
fn by_name_prefers_sumo_nets_then_scenarios() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    std::fs::create_dir_all(root.join("sumo_nets/x")).unwrap();
    std::fs::create_dir_all(root.join("scenarios")).unwrap();
    std::fs::write(root.join("sumo_nets/x/x.net.xml"), "<net/>").unwrap();
    let sumo = heckstrasse_text()
        .replace("name = \"heckstrasse\"", "name = \"x\"")
        .split("[source]")
        .next()
        .unwrap()
        .to_string()
        + "[source]\nkind = \"sumo\"\nnet = \"x.net.xml\"\n";
    std::fs::write(root.join("sumo_nets/x/scenario.toml"), &sumo).unwrap();
    let realx = heckstrasse_text().replace("name = \"heckstrasse\"", "name = \"x\"");
    std::fs::write(root.join("scenarios/x.toml"), &realx).unwrap();
    std::fs::write(root.join("scenarios/y.toml"), heckstrasse_text()).unwrap();
    let sc = Scenario::by_name_in(root, "x").unwrap();
    assert!(matches!(sc.source, Source::Sumo(_)));
    assert_eq!(sc.dir, root.join("sumo_nets/x"));
    assert_eq!(Scenario::list_in(root).unwrap(), vec!["x", "y"]);
    // y.toml says its name is heckstrasse.
    let e = Scenario::by_name_in(root, "y").unwrap_err();
    assert!(e.to_string().contains("expected 'y'"), "{e}");
    // A SUMO scenario whose net is missing does not validate.
    std::fs::remove_file(root.join("sumo_nets/x/x.net.xml")).unwrap();
    let e = Scenario::by_name_in(root, "x").unwrap_err();
    assert!(e.to_string().contains("x.net.xml"), "{e}");
    assert!(e.to_string().contains("scenario.toml"), "{e}");
}

#[test]
fn finds_recordings_and_map_in_an_ind_v1_tree() {
    let sc = Scenario::by_name("heckstrasse").unwrap();
    let r = real(&sc);
    let root = fixtures().join("inD-dataset-v1.0");
    // --data pointing at the dataset folder, at its data/ folder, or at the folder above it.
    for data in [root.clone(), root.join("data"), fixtures()] {
        assert_eq!(
            r.recording_dir(&data).unwrap(),
            root.join("data"),
            "{}",
            data.display()
        );
        assert_eq!(
            r.map_path(&data).unwrap(),
            root.join("maps/heckstrasse.osm"),
            "{}",
            data.display()
        );
    }
    let rec = r.load_recording(&root, 30).unwrap();
    assert_eq!(rec.meta.location_id, 3);
    assert_eq!(rec.tracks.len(), 5);
    // A split recording the user's copy lacks: the file error names the path.
    let e = r.load_recording(&root, 31).unwrap_err();
    assert!(e.to_string().contains("31_recordingMeta.csv"), "{e}");
    // Not a recording of this site.
    let e = r.load_recording(&root, 7).unwrap_err();
    assert!(e.to_string().contains("not a recording of this inD site"), "{e}");
}

#[test]
fn finds_recordings_and_map_in_a_round_tree() {
    let sc = Scenario::by_name("round").unwrap();
    let r = real(&sc);
    let root = fixtures().join("rounD-dataset");
    assert_eq!(r.recording_dir(&root).unwrap(), root.join("data"));
    assert_eq!(
        r.map_path(&root).unwrap(),
        root.join("maps/lanelets/0_neuweiler/location0.osm")
    );
    let rec = r.load_recording(&root, 2).unwrap();
    assert_eq!(rec.meta.location_id, 0);
}

fn copy_recording(from: &Path, id: u32, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for n in grit_sumo::data::ind::file_names(id) {
        std::fs::copy(from.join(&n), to.join(&n)).unwrap();
    }
}

#[test]
fn finds_maps_of_later_releases_and_folder_variants() {
    let sc = Scenario::by_name("heckstrasse").unwrap();
    let r = real(&sc);
    let osm = fixtures().join("inD-dataset-v1.0/maps/heckstrasse.osm");
    let src = fixtures().join("inD-dataset-v1.0/data");

    // Later release: maps/lanelets/03_heckstrasse/location3.osm.
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("inD-dataset-v1.1");
    copy_recording(&src, 30, &root.join("data"));
    std::fs::create_dir_all(root.join("maps/lanelets/03_heckstrasse")).unwrap();
    std::fs::copy(&osm, root.join("maps/lanelets/03_heckstrasse/location3.osm")).unwrap();
    // Another location's map must not be picked.
    std::fs::copy(&osm, root.join("maps/lanelets/location1.osm")).unwrap();
    assert_eq!(
        r.map_path(&root).unwrap(),
        root.join("maps/lanelets/03_heckstrasse/location3.osm")
    );
    assert_eq!(
        r.map_path(tmp.path()).unwrap(),
        root.join("maps/lanelets/03_heckstrasse/location3.osm")
    );

    // An unlisted folder: found by the bounded search for the file name.
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().to_path_buf();
    copy_recording(&src, 30, &root.join("data"));
    std::fs::create_dir_all(root.join("lanelet_maps/heck")).unwrap();
    std::fs::copy(&osm, root.join("lanelet_maps/heck/location3.osm")).unwrap();
    assert_eq!(
        r.map_path(&root).unwrap(),
        root.join("lanelet_maps/heck/location3.osm")
    );
    // The same file name in two unlisted folders is ambiguous.
    std::fs::create_dir_all(root.join("old/x")).unwrap();
    std::fs::copy(&osm, root.join("old/x/location3.osm")).unwrap();
    let e = r.map_path(&root).unwrap_err();
    assert!(e.to_string().contains("matches several files"), "{e}");
}

#[test]
fn missing_dataset_or_map_says_what_is_expected_where() {
    let sc = Scenario::by_name("heckstrasse").unwrap();
    let r = real(&sc);
    let e = r.recording_dir(Path::new("/nonexistent/inD")).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, ScenarioError::Dataset { .. }));
    assert!(
        msg.contains("/nonexistent/inD") && msg.contains("dataset directory not found"),
        "{msg}"
    );
    assert!(
        msg.contains("30, 31, 32") && msg.contains("DIR/data/NN_tracks.csv"),
        "{msg}"
    );

    // A regular file given as the dataset: said to be no directory, not "not found".
    let file = fixtures().join("inD-dataset-v1.0/data/30_tracks.csv");
    for e in [
        r.recording_dir(&file).unwrap_err(),
        r.map_path(&file).unwrap_err(),
    ] {
        let msg = e.to_string();
        assert!(matches!(e, ScenarioError::Dataset { .. }));
        assert!(
            msg.contains(&format!("{}: not a directory", file.display())) && !msg.contains("not found"),
            "{msg}"
        );
    }

    // A directory without the site's recordings (the rounD fixture for an inD site).
    let e = r.recording_dir(&fixtures().join("rounD-dataset")).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("no inD recording of this site found"), "{msg}");
    assert!(
        msg.contains("30_tracks.csv, 30_tracksMeta.csv, 30_recordingMeta.csv"),
        "{msg}"
    );

    // Recordings present, map missing.
    let tmp = tempfile::tempdir().unwrap();
    copy_recording(
        &fixtures().join("inD-dataset-v1.0/data"),
        30,
        &tmp.path().join("data"),
    );
    let e = r.map_path(tmp.path()).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("Lanelet2 map of location 3 was not found"), "{msg}");
    assert!(msg.contains("heckstrasse.osm, lanelets/location3.osm"), "{msg}");
    assert!(msg.contains("maps/lanelets/"), "{msg}");

    // Bendplatz against a Heckstrasse-only copy.
    let b = Scenario::by_name("bendplatz").unwrap();
    let e = real(&b)
        .recording_dir(&fixtures().join("inD-dataset-v1.0"))
        .unwrap_err();
    assert!(e.to_string().contains("07_tracks.csv"), "{e}");
}

#[test]
fn wrong_location_is_refused() {
    let sc = Scenario::by_name("heckstrasse").unwrap();
    let mut r = real(&sc).clone();
    r.location_id = 1;
    let e = r
        .load_recording(&fixtures().join("inD-dataset-v1.0"), 30)
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("30_recordingMeta.csv") && msg.contains("locationId is 3"),
        "{msg}"
    );
}

#[test]
fn picks_the_dataset_of_the_right_location_when_both_are_present() {
    // A folder with an inD copy that also has a recording 02 (location 4, as in inD) and a
    // rounD copy with recording 02 (location 0): the round site must pick the rounD one even
    // though "inD..." sorts first.
    let tmp = tempfile::tempdir().unwrap();
    let ind = tmp.path().join("inD-dataset-v1.0/data");
    copy_recording(&fixtures().join("inD-dataset-v1.0/data"), 30, &ind);
    // Recording 02 of inD: the heckstrasse fixture renumbered, at location 4.
    for (n, m) in grit_sumo::data::ind::file_names(30)
        .iter()
        .zip(grit_sumo::data::ind::file_names(2))
    {
        let text = std::fs::read_to_string(ind.join(n)).unwrap();
        let text: String = text
            .split_inclusive('\n')
            .enumerate()
            .map(|(i, l)| {
                if i == 0 {
                    l.to_string()
                } else {
                    let l = l.replacen("30,", "2,", 1);
                    if n.ends_with("recordingMeta.csv") {
                        l.replacen("2,3,", "2,4,", 1)
                    } else {
                        l
                    }
                }
            })
            .collect();
        std::fs::write(ind.join(m), text).unwrap();
    }
    assert_eq!(
        grit_sumo::data::read_recording(&ind, 2).unwrap().meta.location_id,
        4
    );
    copy_recording(
        &fixtures().join("rounD-dataset/data"),
        2,
        &tmp.path().join("rounD-dataset/data"),
    );
    let sc = Scenario::by_name("round").unwrap();
    assert_eq!(
        real(&sc).recording_dir(tmp.path()).unwrap(),
        tmp.path().join("rounD-dataset/data")
    );
    let h = Scenario::by_name("heckstrasse").unwrap();
    assert_eq!(real(&h).recording_dir(tmp.path()).unwrap(), ind);
}

#[test]
fn real_sites_train_with_the_reference_hyper_parameters_and_sumo_scenarios_search_the_grid() {
    use grit_sumo::pipeline::{TrainOptions, DEFAULT_ALPHAS, DEFAULT_CCP_ALPHAS};
    // reference-grit.md §3: α = 1 and each site's dt_config ccp_alpha.
    for (name, ccp) in [
        ("heckstrasse", 0.002976351441631319),
        ("bendplatz", 0.0012742749857031336),
        ("frankenberg", 0.006158482110660267),
        ("round", 0.001),
    ] {
        let o = TrainOptions::for_scenario(&Scenario::by_name(name).unwrap());
        assert_eq!((o.alphas, o.ccp_alphas), (vec![1.0], vec![ccp]), "{name}");
    }
    let o = TrainOptions::for_scenario(&Scenario::by_name("t_junction").unwrap());
    assert_eq!(
        (o.alphas, o.ccp_alphas),
        (DEFAULT_ALPHAS.to_vec(), DEFAULT_CCP_ALPHAS.to_vec())
    );
    // Bad values in [training] are refused with the key.
    let text =
        std::fs::read_to_string(grit_sumo::util::repo_dir().join("scenarios/heckstrasse.toml")).unwrap();
    for (from, to, want) in [
        (
            "alphas = [1.0]",
            "alphas = [0.0]",
            "training.alphas: 0 is not positive and finite",
        ),
        ("alphas = [1.0]", "alphas = []", "training.alphas is empty"),
        (
            "alphas = [1.0]",
            "alphas = [1.0, 1.0]",
            "training.alphas: 1 is listed twice",
        ),
        (
            "ccp_alphas = [0.00",
            "ccp_alphas = [-1, 0.00",
            "training.ccp_alphas: -1 is not non-negative",
        ),
        (
            "alphas = [1.0]",
            "alphas = [1.0]\nmax_depth = 3",
            "unknown field `max_depth`",
        ),
    ] {
        let bad = text.replacen(from, to, 1);
        assert_ne!(bad, text);
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("heckstrasse.toml");
        std::fs::write(&p, bad).unwrap();
        let err = Scenario::load_validated(&p).unwrap_err().to_string();
        assert!(err.contains(want), "'{want}' not in {err}");
    }
}
