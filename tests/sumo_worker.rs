//! Worker processes: K children of the `grit` binary, each with its own seed and SUMO.

use grit_sumo::sumo::worker::{Job, WorkerPool};
use grit_sumo::sumo::{SimRun, SimSummary};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/sumo")
        .join(name)
}

fn sim_job(net: PathBuf, seed: u64, out: &Path) -> Job {
    Job::sim(&SimRun {
        net,
        routes: vec![data("tjunction.rou.xml")],
        seed,
        end: 60.0,
        step_length: None,
        trajectories: Some(out.to_path_buf()),
        extra_args: vec![],
    })
}

#[test]
fn two_children_with_different_seeds_both_report() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
    let pool = WorkerPool::new(env!("CARGO_BIN_EXE_grit"), 2);
    let results = pool.run(&[
        sim_job(data("tjunction.net.xml"), 11, &a),
        sim_job(data("tjunction.net.xml"), 12, &b),
    ]);
    assert_eq!(results.len(), 2);
    let summaries: Vec<SimSummary> = results
        .into_iter()
        .map(|r| serde_json::from_value(r.expect("job succeeds")).expect("a SimSummary"))
        .collect();
    assert_eq!(summaries[0].seed, 11);
    assert_eq!(summaries[1].seed, 12);
    for s in &summaries {
        assert_eq!(s.steps, 1500);
        assert!(s.inserted > 0);
        assert_eq!(s.teleports, 0);
        assert!(s.sumo_version.contains("1.28.0"), "{}", s.sumo_version);
    }
    let (ta, tb) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert!(
        !ta.is_empty() && ta != tb,
        "different seeds give different trajectories"
    );
}

#[test]
fn broken_net_fails_alone_with_its_error() {
    let dir = tempfile::tempdir().unwrap();
    // SUMO reports this one as an error...
    let broken = dir.path().join("broken.net.xml");
    std::fs::write(
        &broken,
        "<net version=\"1.20\"><edge id=\"a\" from=\"x\"><lane id=\"a_0\" </edge>",
    )
    .unwrap();
    // ...and SUMO 1.28.0 itself crashes (SIGSEGV) on this truncated file, like the sumo binary.
    let crashing = dir.path().join("crashing.net.xml");
    std::fs::write(&crashing, "<net><edge id=\"x\"").unwrap();
    let good = dir.path().join("good.csv");
    let pool = WorkerPool::new(env!("CARGO_BIN_EXE_grit"), 2);
    let jobs = [
        sim_job(broken.clone(), 1, &dir.path().join("bad.csv")),
        sim_job(data("tjunction.net.xml"), 2, &good),
        sim_job(crashing.clone(), 3, &dir.path().join("crash.csv")),
        Job::new("no.such.kind", serde_json::json!({})).unwrap(),
    ];
    let results = pool.run(&jobs);
    let err = results[0].as_ref().expect_err("the broken net fails");
    assert!(err.error.contains("broken.net.xml"), "{err}");
    assert_eq!(err.exit_code, Some(1));
    assert!(
        !dir.path().join("bad.csv").exists(),
        "no output from a failed job"
    );
    let ok: SimSummary =
        serde_json::from_value(results[1].as_ref().expect("the good job succeeds").clone()).unwrap();
    assert!(ok.inserted > 0);
    assert!(good.is_file());
    let crash = results[2].as_ref().expect_err("a crashing child is a failure");
    assert!(crash.error.contains("killed by signal"), "{crash}");
    assert_eq!(crash.exit_code, None);
    assert!(
        crash.stderr_tail.contains("crashing.net.xml"),
        "stderr tail: {}",
        crash.stderr_tail
    );
    let unknown = results[3].as_ref().expect_err("unknown kind");
    assert!(
        unknown.error.contains("no.such.kind") && unknown.error.contains("sim.run"),
        "{unknown}"
    );
}
