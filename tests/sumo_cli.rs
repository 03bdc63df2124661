//! The `grit` binary: `--version`, `sim run` on the T-junction.

use std::path::PathBuf;
use std::process::Command;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/sumo")
        .join(name)
}

fn grit() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grit"))
}

/// `grit sim run --net NET --routes ROUTES --end 10`, which must fail with exit code 1 and no
/// panic; its stderr.
fn sim_run_fails(net: &std::path::Path, routes: &std::path::Path) -> String {
    let out = grit()
        .args(["sim", "run", "--net"])
        .arg(net)
        .arg("--routes")
        .arg(routes)
        .args(["--end", "10"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

#[test]
fn version_names_crate_and_sumo() {
    let out = grit().arg("--version").output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains(env!("CARGO_PKG_VERSION")), "{text}");
    assert!(text.contains("SUMO 1.28.0"), "{text}");
}

#[test]
fn sim_run_600_seconds_on_the_tjunction() {
    let dir = tempfile::tempdir().unwrap();
    let traj = dir.path().join("out/traj.csv");
    let out = grit()
        .args(["sim", "run", "--net"])
        .arg(data("tjunction.net.xml"))
        .arg("--routes")
        .arg(data("tjunction.rou.xml"))
        .args(["--seed", "3", "--end", "600", "--trajectories"])
        .arg(&traj)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let field = |name: &str| -> f64 {
        let line = stdout
            .lines()
            .find(|l| l.trim_start().starts_with(name))
            .unwrap_or_else(|| panic!("{stdout}"));
        line.split(':')
            .nth(1)
            .unwrap()
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!(field("vehicles inserted") > 50.0, "{stdout}");
    assert!(field("vehicles arrived") > 50.0, "{stdout}");
    assert_eq!(field("teleports"), 0.0, "{stdout}");
    assert_eq!(field("simulated"), 600.0, "{stdout}");
    let csv = std::fs::read_to_string(&traj).unwrap();
    assert!(csv.starts_with("time,id,x,y,heading,"));
    assert!(csv.lines().count() > 10_000);
    // No temporary file left next to the output (atomic write renamed it).
    let names: Vec<_> = std::fs::read_dir(traj.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
}

#[test]
fn sim_run_bad_net_is_a_clean_error() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.net.xml");
    std::fs::write(&bad, "not xml at all").unwrap();
    let stderr = sim_run_fails(&bad, &data("tjunction.rou.xml"));
    assert!(
        stderr.contains("error:") && stderr.contains("bad.net.xml"),
        "{stderr}"
    );
}

#[test]
fn sumo_refusing_a_route_file_names_it() {
    // SUMO's message names the vehicle and edge, not the file: ours adds net and routes.
    let dir = tempfile::tempdir().unwrap();
    let routes = dir.path().join("unknown-edge.rou.xml");
    std::fs::write(
        &routes,
        r#"<routes><vehicle id="v" depart="0"><route edges="nosuchedge"/></vehicle></routes>"#,
    )
    .unwrap();
    let stderr = sim_run_fails(&data("tjunction.net.xml"), &routes);
    assert!(
        stderr.contains("tjunction.net.xml and routes ")
            && stderr.contains("unknown-edge.rou.xml: ")
            && stderr.contains("'nosuchedge'"),
        "{stderr}"
    );
}

#[test]
fn help_on_every_subcommand() {
    for args in [
        vec!["--help"],
        vec!["sim", "--help"],
        vec!["sim", "run", "--help"],
    ] {
        let out = grit().args(&args).output().unwrap();
        assert!(out.status.success(), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage"), "{args:?}");
    }
}

#[test]
fn sim_run_refuses_times_that_give_no_step() {
    for (end, dt, needle) in [
        ("10", "100", "end time 10 s"),
        ("10", "0", "step length 0 s"),
        ("inf", "0.04", "end time inf s"),
        ("0", "0.04", "end time 0 s"),
        ("1e300", "0.04", "at most 10000000 s"),
    ] {
        let out = grit()
            .args(["sim", "run", "--net"])
            .arg(data("tjunction.net.xml"))
            .arg("--routes")
            .arg(data("tjunction.rou.xml"))
            .args(["--end", end, "--step-length", dt])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "--end {end} --step-length {dt} ran");
        assert!(err.contains(needle), "'{needle}' not in {err}");
    }
}

#[test]
fn sumo_arguments_after_a_double_dash_are_passed_as_they_are() {
    // `-1,2` after `--` is SUMO's, a separate argument (not joined to the option before it as
    // `grit`'s own negative option values are, and `--duration` is one of grit's): SUMO names
    // both (joined, it would name `--duration=-1,2`).
    let out = grit()
        .args(["sim", "run", "--net"])
        .arg(data("tjunction.net.xml"))
        .arg("--routes")
        .arg(data("tjunction.rou.xml"))
        .args(["--end", "10", "--", "--duration", "-1,2"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("On processing option '--duration':") && err.contains("On processing option '-1,2'"),
        "{err}"
    );
}
