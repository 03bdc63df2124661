//! `grit verify` and `grit explain` end to end on the hand-written Heckstrasse-like model.

use std::process::Command;

fn data(p: &str) -> std::path::PathBuf {
    grit_sumo::util::repo_dir().join("tests/data/verify").join(p)
}

/// `grit verify BACKEND_ARGS --model heckstrasse-hand.json --props example.props --out OUT`.
fn verify_example(backend: &[&str], out: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_grit"))
        .arg("verify")
        .args(backend)
        .arg("--model")
        .arg(data("heckstrasse-hand.json"))
        .arg("--props")
        .arg(data("example.props"))
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn verify_writes_report_and_replayable_queries() {
    let out = tempfile::tempdir().unwrap();
    let o = verify_example(&[], out.path());
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // 3 trees: 6 ordered pairs for the pair families... (entropy: 3 unordered), 3 per tree.
    for line in [
        "lane_highest: verified for 1 of 6",
        "lane_likelihood: verified for 1 of 3",
        "oncoming: verified for 2 of 3",
        "stopped: verified for 2 of 3",
        "lane_g2: verified for 1 of 1",
        "lane_g1: verified for 0 of 1",
        "bound_g1: verified for 1 of 1",
    ] {
        assert!(stdout.contains(line), "missing '{line}' in\n{stdout}");
    }
    let rep = std::fs::read_to_string(out.path().join("report.md")).unwrap();
    assert!(rep.contains("## lane_g1-G1_straight_on-G2_turn_left: VIOLATED"));
    assert!(rep.contains("| goal probability"));
    // The report says what its domain admits and lists what is not verified up front.
    assert!(rep.contains("may therefore be physically impossible"), "{rep}");
    let head = &rep[..rep.find("\n## ").unwrap()];
    assert!(
        head.contains("- lane_g1: `lane_g1-G1_straight_on-G2_turn_left`") && !head.contains("- lane_g2: `"),
        "{head}"
    );
    let n = std::fs::read_dir(out.path().join("smt")).unwrap().count();
    // lane_highest, lane_bound, entropy, lane_likelihood, oncoming, stopped; the file's four.
    assert_eq!(n, 6 + 6 + 3 + 3 + 3 + 3 + 1 + 1 + 1 + 2);
    // Same inputs, same bytes.
    let out2 = tempfile::tempdir().unwrap();
    let o2 = verify_example(&["--backend", "native"], out2.path());
    assert!(o2.status.success());
    let f = "smt/lane_g1-G1_straight_on-G2_turn_left.smt2";
    assert_eq!(
        std::fs::read(out.path().join(f)).unwrap(),
        std::fs::read(out2.path().join(f)).unwrap()
    );
}

/// `grit verify --backend native --model heckstrasse-hand.json ARGS...`.
fn verify_native(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["verify", "--backend", "native", "--model"])
        .arg(data("heckstrasse-hand.json"))
        .args(args)
        .output()
        .unwrap()
}

/// The stdout of a run that must succeed (with both streams in the failure message).
fn succeeded(o: &std::process::Output) -> String {
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    stdout
}

#[test]
fn verify_into_an_earlier_output_directory_keeps_only_this_runs_queries() {
    let out = tempfile::tempdir().unwrap();
    succeeded(&verify_example(&["--backend", "native"], out.path()));
    let smt = out.path().join("smt");
    assert_eq!(std::fs::read_dir(&smt).unwrap().count(), 29);
    std::fs::write(smt.join("README"), "mine").unwrap();
    // A query of the user's own, not written by grit verify: it stays.
    std::fs::write(smt.join("mine.smt2"), "(check-sat)\n").unwrap();
    // One family only, into the same directory.
    let stdout = succeeded(&verify_native(&[
        "--families",
        "entropy",
        "--out",
        out.path().to_str().unwrap(),
    ]));
    assert!(stdout.contains("and 3 .smt2 files in"), "{stdout}");
    assert!(std::fs::read_to_string(smt.join("mine.smt2")).is_ok_and(|t| t == "(check-sat)\n"));
    assert!(
        stdout.contains("(removed 26 .smt2 files of an earlier run)"),
        "{stdout}"
    );
    let mut left: Vec<String> = std::fs::read_dir(&smt)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left.len(), 5, "{left:?}");
    assert!(
        left.iter()
            .all(|n| n.starts_with("entropy") || n == "README" || n == "mine.smt2"),
        "{left:?}"
    );
    let rep = std::fs::read_to_string(out.path().join("report.md")).unwrap();
    assert!(!rep.contains("lane_g1"), "{rep}");
}

#[test]
fn verify_pairs_errors_say_pairs_and_name_the_model() {
    let run = |pairs: &str| {
        let o = verify_native(&["--pairs", pairs]);
        assert!(!o.status.success(), "--pairs {pairs} accepted");
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let err = run("G9.turn_left:G1.straight_on");
    assert!(
        err.contains("--pairs: model ") && err.contains("heckstrasse-hand.json has no tree for G9.turn_left"),
        "{err}"
    );
    assert!(
        err.contains("(its trees: G0.turn_right, G1.straight_on, G2.turn_left)"),
        "{err}"
    );
    assert!(run("G1.straight_on").contains("--pairs: bad pair 'G1.straight_on' (expected A:B"));
    assert!(run("Gx.turn_left:G1.straight_on").contains("--pairs: bad goal index in 'Gx.turn_left'"));
    assert!(run("G1.sideways:G2.turn_left").contains("--pairs: 'G1.sideways': "));
    assert!(run(",").contains("--pairs: no pair given"));
    // A pair is a two-goal situation: two trees of one goal, or one situation twice (in
    // either order), are refused.
    let err = run("G1.straight_on:G1.straight_on");
    assert!(
        err.contains(
            "--pairs: G1.straight_on:G1.straight_on: a two-goal situation needs trees of two different goals"
        ),
        "{err}"
    );
    let err = run("G1.straight_on:G2.turn_left,G2.turn_left:G1.straight_on");
    assert!(
        err.contains("--pairs: G2.turn_left:G1.straight_on is given twice"),
        "{err}"
    );
    // A valid list runs as the default does for that pair: both orders for the families about
    // one goal of the two, once for entropy.
    let stdout = succeeded(&verify_native(&[
        "--families",
        "lane_highest,lane_bound,entropy",
        "--pairs",
        " G1.straight_on : G2.turn_left ",
    ]));
    for line in [
        "lane_highest: verified for 1 of 2",
        "lane_bound: verified for 2 of 2",
        "entropy: verified for 1 of 1",
    ] {
        assert!(stdout.contains(line), "missing '{line}' in\n{stdout}");
    }
    // The same pair in the other order gives the same verdicts.
    let other = succeeded(&verify_native(&[
        "--families",
        "lane_highest,lane_bound,entropy",
        "--pairs",
        "G2.turn_left:G1.straight_on",
    ]));
    let counts = |o: &str| -> Vec<String> {
        o.lines()
            .filter(|l| l.contains(": verified for "))
            .map(str::to_string)
            .collect()
    };
    assert_eq!(counts(&stdout), counts(&other));
}

#[test]
fn verify_errors_are_clear() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.props");
    std::fs::write(&bad, "\n\nx: forall G1.straight_on: speed >\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["verify", "--backend", "native", "--model"])
        .arg(data("heckstrasse-hand.json"))
        .arg("--props")
        .arg(&bad)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains(&format!("{}:3:", bad.display())), "{e}");
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["verify", "--model", "/nonexistent/m.json"])
        .output()
        .unwrap();
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("/nonexistent/m.json"));
    // A family named twice would run its propositions twice.
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args([
            "verify",
            "--backend",
            "native",
            "--families",
            "entropy,entropy",
            "--model",
        ])
        .arg(data("heckstrasse-hand.json"))
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && e.contains("--families entropy is given twice"),
        "{e}"
    );
    // An explanation file without rows explains nothing: refused, naming it.
    let empty = dir.path().join("rows.json");
    std::fs::write(&empty, "[]").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["explain", "--model"])
        .arg(data("heckstrasse-hand.json"))
        .arg("--features-json")
        .arg(&empty)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && e.contains("rows.json: no feature rows"),
        "{e}"
    );
}

#[test]
fn explain_and_verify_check_the_model_as_eval_does() {
    // A tree whose child points back at its root (a walk would never end), a child out of
    // range, a likelihood above 1, a goal the scenario does not have, no trees at all and
    // all-zero priors (uniform or undefined posteriors): both commands refuse
    // each, naming the file and the fault, with no panic.
    let dir = tempfile::tempdir().unwrap();
    let good: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(grit_sumo::util::repo_dir().join("models/t_junction.json")).unwrap(),
    )
    .unwrap();
    type Edit = fn(&mut serde_json::Value);
    let cases: [(&str, Edit, &str); 6] = [
        (
            "cycle",
            |m| m["trees"][0]["tree"]["nodes"][0]["split"]["true_child"] = 0.into(),
            "child index 0",
        ),
        (
            "range",
            |m| m["trees"][0]["tree"]["nodes"][0]["split"]["true_child"] = 999.into(),
            "child index 999",
        ),
        (
            "likelihood",
            |m| m["trees"][0]["tree"]["nodes"][1]["likelihood"] = 2.0.into(),
            "likelihood 2",
        ),
        ("goal", |m| m["trees"][0]["goal"] = 7.into(), "goal 7"),
        ("no-trees", |m| m["trees"] = serde_json::json!([]), "no trees"),
        (
            "zero-priors",
            |m| {
                for p in m["priors"].as_array_mut().unwrap() {
                    p["prior"] = 0.0.into();
                }
            },
            "priors sum to 0",
        ),
    ];
    for (name, edit, want) in cases {
        let mut m = good.clone();
        edit(&mut m);
        let path = dir.path().join(format!("{name}.json"));
        std::fs::write(&path, serde_json::to_string(&m).unwrap()).unwrap();
        for cmd in [
            &["explain", "--out"][..],
            &["verify", "--backend", "native", "--out"][..],
        ] {
            let o = Command::new(env!("CARGO_BIN_EXE_grit"))
                .args(cmd)
                .arg(dir.path().join(format!("out-{name}")))
                .arg("--model")
                .arg(&path)
                .output()
                .unwrap();
            let e = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(1), "{name} {cmd:?}: {e}");
            assert!(
                e.contains(&path.display().to_string()) && e.contains(want),
                "{name} {cmd:?}: {e}"
            );
        }
    }
}

#[test]
fn explain_writes_figures_and_the_sentence() {
    let out = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["explain", "--model"])
        .arg(data("heckstrasse-hand.json"))
        .arg("--out")
        .arg(out.path())
        .args(["--features", "G1:straight_on:70,true,3,-1,0.1,100,20,100,20"])
        .args(["--features", "G2:turn_left:50,false,3,-1,0.1,100,20,100,20"])
        .output()
        .unwrap();
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{s}{}", String::from_utf8_lossy(&o.stderr));
    assert!(s.contains("G1 straight_on has likelihood 0.291 because the vehicle is in the correct lane (×1.97) and its angle in the lane is above 0.05 rad (here 0.10, ×0.30)"), "{s}");
    assert!(s.contains("average depth 2.00 over 3 trees"));
    for t in ["tree-G0-turn_right", "tree-G1-straight_on", "tree-G2-turn_left"] {
        assert!(
            out.path().join(format!("{t}.svg")).is_file() && out.path().join(format!("{t}.dot")).is_file()
        );
    }
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["explain", "--model"])
        .arg(data("heckstrasse-hand.json"))
        .args(["--features", "G1:straight_on:1,2,3"])
        .output()
        .unwrap();
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("3 values, expected 9"));
}

#[test]
fn explain_takes_its_rows_as_the_readme_says() {
    // The README's usage: `--features` repeated, one row per flag, and `--features-json`
    // beside them (not instead of them); several rows after one flag are refused.
    let readme = std::fs::read_to_string(grit_sumo::util::repo_dir().join("README.md")).unwrap();
    let usage = readme
        .lines()
        .find(|l| l.starts_with("| `grit explain "))
        .expect("the README lists grit explain");
    assert!(
        usage.contains("[--features G1:straight_on:f1,...,f9]... [--features-json F]"),
        "{usage}"
    );
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("rows.json");
    std::fs::write(
        &json,
        r#"[{"goal": 0, "goal_type": "turn_right", "features": [60, 0, 3, -1, 0.1, 100, 20, 100, 20]}]"#,
    )
    .unwrap();
    let explain = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_grit"))
            .args(["explain", "--model"])
            .arg(data("heckstrasse-hand.json"))
            .args(args)
            .output()
            .unwrap()
    };
    let (g1, g2) = (
        "G1:straight_on:70,true,3,-1,0.1,100,20,100,20",
        "G2:turn_left:50,false,3,-1,0.1,100,20,100,20",
    );
    let o = explain(&[
        "--features",
        g1,
        "--features",
        g2,
        "--features-json",
        json.to_str().unwrap(),
    ]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table: Vec<&str> = s.lines().skip_while(|l| !l.starts_with("| goal |")).collect();
    assert!(
        table[2].starts_with("| G1 straight_on")
            && table[3].starts_with("| G2 turn_left")
            && table[4].starts_with("| G0 turn_right"),
        "{s}"
    );
    let o = explain(&["--features", g1, g2]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && e.contains(&format!("unexpected argument '{g2}'")),
        "{e}"
    );
}

#[test]
fn explain_refuses_an_in_correct_lane_that_is_not_boolean() {
    // in_correct_lane is 0/1 (or false/true); 2 or 0.5 is refused naming the argument, or the
    // file and row of --features-json; 0, 1, true and false are accepted.
    let dir = tempfile::tempdir().unwrap();
    let explain = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_grit"))
            .args(["explain", "--model"])
            .arg(data("heckstrasse-hand.json"))
            .args(args)
            .output()
            .unwrap()
    };
    for icl in ["2", "0.5", "-1"] {
        let arg = format!("G1:straight_on:70,{icl},3,-1,0.1,100,20,100,20");
        let o = explain(&["--features", &arg]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{e}");
        assert!(
            e.contains(&format!("--features '{arg}'")) && e.contains(&format!("in_correct_lane is {icl}")),
            "{e}"
        );
    }
    let json = dir.path().join("rows.json");
    std::fs::write(
        &json,
        r#"[{"goal": 1, "goal_type": "straight_on", "features": [70, 1, 3, -1, 0.1, 100, 20, 100, 20]},
            {"goal": 2, "goal_type": "turn_left", "features": [50, 2, 3, -1, 0.1, 100, 20, 100, 20]}]"#,
    )
    .unwrap();
    let o = explain(&["--features-json", json.to_str().unwrap()]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    // Rows are counted from 1: the second row is row 2.
    assert!(
        e.contains(&format!("{}: row 2: in_correct_lane is 2", json.display())),
        "{e}"
    );
    for icl in ["0", "1", "true", "false"] {
        let arg = format!("G1:straight_on:70,{icl},3,-1,0.1,100,20,100,20");
        let o = explain(&["--features", &arg]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        // The JSON rows take the same values.
        std::fs::write(
            &json,
            format!(r#"[{{"goal": 1, "goal_type": "straight_on", "features": [70, {icl}, 3, -1, 0.1, 100, 20, 100, 20]}}]"#),
        )
        .unwrap();
        let o = explain(&["--features-json", json.to_str().unwrap()]);
        assert!(
            o.status.success(),
            "{icl}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    // A key the rows do not have is refused, not ignored.
    std::fs::write(
        &json,
        r#"[{"goal": 1, "goal_type": "straight_on", "extra": 3, "features": [70, 1, 3, -1, 0.1, 100, 20, 100, 20]}]"#,
    )
    .unwrap();
    let o = explain(&["--features-json", json.to_str().unwrap()]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("unknown field `extra`"), "{e}");
}

#[test]
fn explain_refuses_a_goal_the_model_does_not_have() {
    // Beside a valid row, an unknown goal used to get prior 0 and the default likelihood.
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["explain", "--model"])
        .arg(data("heckstrasse-hand.json"))
        .args([
            "--features",
            "G1:straight_on:70,1,3,-1,0.1,100,20,100,20",
            "--features",
            "G9:straight_on:60,1,5,0,0.1,100,20,100,0",
        ])
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("--features #2 'G9:straight_on:60,1,5,0,0.1,100,20,100,0': the model has no goal G9 (its goals: G0, G1, G2)"),
        "{e}"
    );
}

/// A directory at one of the names `grit verify --out` / `grit explain --out` writes is refused
/// before anything is written (no report, no query, no figure of another tree).
#[test]
fn verify_and_explain_refuse_an_output_name_taken_by_a_directory_before_writing() {
    let out = tempfile::tempdir().unwrap();
    let smt = out.path().join("smt");
    std::fs::create_dir_all(smt.join("lane_g1-G1_straight_on-G2_turn_left.smt2")).unwrap();
    let o = verify_example(&["--backend", "native"], out.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("lane_g1-G1_straight_on-G2_turn_left.smt2"), "{err}");
    assert!(!out.path().join("report.md").exists());
    assert_eq!(std::fs::read_dir(&smt).unwrap().count(), 1, "a query was written");
    assert!(o.stdout.is_empty(), "it ran before refusing");

    let ex = tempfile::tempdir().unwrap();
    let m = grit_sumo::tree::GritModel::load(&data("heckstrasse-hand.json")).unwrap();
    let last = m.trees.last().unwrap();
    let taken = format!("tree-G{}-{}.svg", last.goal, last.goal_type);
    std::fs::create_dir(ex.path().join(&taken)).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["explain", "--model"])
        .arg(data("heckstrasse-hand.json"))
        .arg("--out")
        .arg(ex.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains(&taken), "{err}");
    assert_eq!(
        std::fs::read_dir(ex.path()).unwrap().count(),
        1,
        "a figure was written"
    );
}

#[test]
fn the_physical_domain_admits_a_vehicle_in_front_beyond_100_m() {
    // crossroad_marked's G0 straight-on tree has a leaf (L 0.936) reached only with a vehicle
    // in front more than 132.69 m ahead, a distance the feature extractor produces. The
    // physical domain must find that counterexample, not rule it out.
    let dir = tempfile::tempdir().unwrap();
    let props = dir.path().join("far.props");
    std::fs::write(
        &props,
        "far: forall A = G0.straight_on: angle_in_lane[A] <= 0.05 and angle_in_lane[A] > -0.08 \
         and path_to_goal_length[A] > 91 => L[A] < 0.93\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args([
            "verify",
            "--families",
            "none",
            "--backend",
            "both",
            "--domain",
            "physical",
        ])
        .arg("--model")
        .arg(grit_sumo::util::repo_dir().join("models/crossroad_marked.json"))
        .arg("--props")
        .arg(&props)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(stdout.matches("far: verified for 0 of 1").count(), 2, "{stdout}");
    let rep = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(rep.contains("| vehicle_in_front_dist | [0, ∞) |"), "{rep}");
    assert!(rep.contains("| oncoming_vehicle_dist | (-∞, 100] |"), "{rep}");
    let v: f64 = rep
        .lines()
        .find(|l| l.starts_with("| vehicle_in_front_dist  |"))
        .and_then(|l| l.split('|').nth(2))
        .and_then(|x| x.trim().parse().ok())
        .unwrap_or_else(|| panic!("no counterexample value in\n{rep}"));
    assert!(v > 132.69, "{v}");
}

#[test]
fn verify_families_list_the_accepted_names_and_all_stands_alone() {
    let accepted = "(accepted: lane_highest, lane_bound, entropy, lane_likelihood, oncoming, stopped; or `all` or `none` alone)";
    let refused = |families: &str| {
        let o = verify_native(&["--families", families]);
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(1), "--families {families}: {e}");
        e
    };
    let e = refused("foo");
    assert!(
        e.contains(&format!("--families: unknown family 'foo' {accepted}")),
        "{e}"
    );
    // `all` is every family: inside a list it would repeat them (or contradict `none`).
    for list in ["all,none", "entropy,all", "none,entropy"] {
        let e = refused(list);
        let word = if list.contains("all") { "all" } else { "none" };
        assert!(
            e.contains(&format!(
                "--families {list}: `{word}` stands alone, not in a list {accepted}"
            )),
            "{e}"
        );
    }
    let e = refused("entropy,");
    assert!(
        e.contains("--families entropy,: an empty name in the list"),
        "{e}"
    );
    // An unprintable character in a name is shown escaped.
    let e = refused("entropy\u{200b}");
    assert!(e.contains(r"unknown family 'entropy\u{200b}'"), "{e}");
    // `all` alone, and a list with spaces, run.
    let stdout = succeeded(&verify_native(&["--families", " all "]));
    assert!(stdout.contains("stopped: verified for"), "{stdout}");
    let stdout = succeeded(&verify_native(&["--families", "entropy, oncoming"]));
    assert!(
        stdout.contains("entropy: verified for") && stdout.contains("oncoming: verified for"),
        "{stdout}"
    );
    // The help says so.
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["verify", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(help.contains("`all` and `none` stand alone"), "{help}");
}

#[test]
fn verify_refuses_a_timeout_of_zero() {
    // 0 ms raced every z3 query against a timeout already past: verdicts changed run to run.
    for (ms, needle) in [
        ("0", "must be at least 1 ms"),
        ("4294967296", "more than z3's limit of 4294967295 ms"),
        ("-5", "is not a whole number of milliseconds"),
    ] {
        let o = verify_native(&["--timeout-ms", ms]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success()
                && e.contains(&format!("invalid value '{ms}' for '--timeout-ms"))
                && e.contains(needle),
            "{ms}: {e}"
        );
    }
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["verify", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(help.contains("0 is refused"), "{help}");
    succeeded(&verify_native(&["--families", "entropy", "--timeout-ms", "1"]));
}

#[test]
fn verify_reads_a_proposition_file_with_a_byte_order_mark() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("bom.props");
    std::fs::write(&f, "\u{feff}bound_g1: forall G1.straight_on: true\n").unwrap();
    let stdout = succeeded(&verify_native(&[
        "--families",
        "none",
        "--props",
        f.to_str().unwrap(),
    ]));
    assert!(stdout.contains("bound_g1: verified for 1 of 1"), "{stdout}");
    // So does a model file.
    let model = dir.path().join("bom.json");
    let text = std::fs::read_to_string(data("heckstrasse-hand.json")).unwrap();
    std::fs::write(&model, format!("\u{feff}{text}")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args([
            "verify",
            "--backend",
            "native",
            "--families",
            "entropy",
            "--model",
        ])
        .arg(&model)
        .output()
        .unwrap();
    assert!(succeeded(&o).contains("entropy: verified for"));
}

/// `grit explain --model heckstrasse-hand.json ARGS...`.
fn explain_hand(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(["explain", "--model"])
        .arg(data("heckstrasse-hand.json"))
        .args(args)
        .output()
        .unwrap()
}

/// The stderr of a run that must fail with exit code 1.
fn failed(o: &std::process::Output) -> String {
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{e}{}",
        String::from_utf8_lossy(&o.stdout)
    );
    e
}

#[test]
fn explain_feature_rows_say_what_is_wrong_and_where() {
    const F: &str = "70,1,3,-1,0.1,100,20,100,20";
    // A goal that is not G<index>: what is expected, not Rust's parse error.
    let arg = format!("g1:straight_on:{F}");
    let e = failed(&explain_hand(&["--features", &arg]));
    assert!(
        e.contains(&format!(
            "--features '{arg}': bad goal 'g1': expected G<index>, e.g. G1"
        )) && !e.contains("invalid digit"),
        "{e}"
    );
    // A (goal, type) the model has neither a tree nor a prior for (G1 has a straight_on tree
    // only): said so with the model's pairs, not as an undefined posterior.
    let arg = format!("G1:turn_left:{F}");
    let e = failed(&explain_hand(&["--features", &arg]));
    assert!(
        e.contains(&format!(
            "--features '{arg}': the model has no tree for G1 turn_left (nor a prior; its (goal, type) pairs: G0 turn_right, G1 straight_on, G2 turn_left)"
        )) && !e.contains("posterior is undefined"),
        "{e}"
    );
    // Beside valid rows too (it used to get posterior 0).
    let e = failed(&explain_hand(&[
        "--features",
        &format!("G1:straight_on:{F}"),
        "--features",
        &arg,
    ]));
    assert!(
        e.contains(&format!(
            "--features #2 '{arg}': the model has no tree for G1 turn_left"
        )),
        "{e}"
    );
    // A (goal, type) given twice: which occurrence, and where the first was.
    let row = format!("G1:straight_on:{F}");
    let e = failed(&explain_hand(&[
        "--features",
        &row,
        "--features",
        &format!("G2:turn_left:{F}"),
        "--features",
        &row,
    ]));
    assert!(
        e.contains(&format!(
            "--features #3 '{row}': G1 straight_on is given twice (also in --features #1 '{row}')"
        )),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("rows.json");
    let r = format!(r#"{{"goal": 1, "goal_type": "straight_on", "features": [{F}]}}"#);
    let l = format!(r#"{{"goal": 2, "goal_type": "turn_left", "features": [{F}]}}"#);
    std::fs::write(&json, format!("[{r}, {l}, {r}]")).unwrap();
    let e = failed(&explain_hand(&["--features-json", json.to_str().unwrap()]));
    assert!(
        e.contains(&format!(
            "{0}: row 3: G1 straight_on is given twice (also in {0}: row 1)",
            json.display()
        )),
        "{e}"
    );
    // A file row repeating a flag's row names both.
    std::fs::write(&json, format!("[{r}]")).unwrap();
    let e = failed(&explain_hand(&[
        "--features",
        &row,
        "--features-json",
        json.to_str().unwrap(),
    ]));
    assert!(
        e.contains(&format!(
            "{}: row 1: G1 straight_on is given twice (also in --features '{row}')",
            json.display()
        )),
        "{e}"
    );
    // A file row the model has no tree or prior for names the file and row.
    std::fs::write(
        &json,
        format!(r#"[{r}, {{"goal": 1, "goal_type": "turn_left", "features": [{F}]}}]"#),
    )
    .unwrap();
    let e = failed(&explain_hand(&["--features-json", json.to_str().unwrap()]));
    assert!(
        e.contains(&format!(
            "{}: row 2: the model has no tree for G1 turn_left",
            json.display()
        )),
        "{e}"
    );
    // A file saved with a byte order mark reads as without it.
    std::fs::write(&json, format!("\u{feff}[{r}, {l}]")).unwrap();
    let o = explain_hand(&["--features-json", json.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // An unprintable character in a flag's goal is shown escaped.
    let arg = format!("G\u{feff}1:straight_on:{F}");
    let e = failed(&explain_hand(&["--features", &arg]));
    assert!(e.contains(r"bad goal 'G\u{feff}1'"), "{e}");
}
