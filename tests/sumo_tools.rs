//! SUMO tools: binaries found at run time, the committed test net is up to date.

use grit_sumo::sumo::{tools, SumoError};
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/sumo")
        .join(name)
}

#[test]
fn binaries_are_found() {
    let nc = tools::netconvert_path().unwrap();
    let sumo = tools::sumo_path().unwrap();
    assert!(nc.is_file() && sumo.is_file());
    let out = std::process::Command::new(&sumo)
        .arg("--version")
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("1.28.0"));
    assert!(matches!(tools::binary("no-such-tool"), Err(SumoError::Config(_))));
}

#[test]
fn tjunction_net_is_up_to_date() {
    tools::check_net_up_to_date(&data("tjunction.netccfg"), &data("tjunction.net.xml"))
        .expect("tests/data/sumo/tjunction.net.xml is stale: run netconvert -c tjunction.netccfg");
}

#[test]
fn stale_net_is_detected() {
    let dir = tempfile::tempdir().unwrap();
    let stale = dir.path().join("stale.net.xml");
    let text = std::fs::read_to_string(data("tjunction.net.xml")).unwrap();
    std::fs::write(&stale, text.replace("speed=\"13.89\"", "speed=\"12.00\"")).unwrap();
    match tools::check_net_up_to_date(&data("tjunction.netccfg"), &stale) {
        Err(SumoError::NetOutOfDate {
            line,
            committed,
            generated,
            ..
        }) => {
            assert!(
                committed.contains("12.00") && generated.contains("13.89"),
                "{committed} / {generated}"
            );
            assert!(line > 1);
        }
        other => panic!("expected NetOutOfDate, got {other:?}"),
    }
    // Only the header comment differs: still up to date.
    let header = dir.path().join("header.net.xml");
    std::fs::write(&header, text.replace("generated on", "generated long ago on")).unwrap();
    tools::check_net_up_to_date(&data("tjunction.netccfg"), &header).unwrap();
}

#[test]
fn netconvert_errors_carry_its_message() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("bad.netccfg");
    std::fs::write(
        &cfg,
        "<configuration><input><node-files value=\"missing.nod.xml\"/></input></configuration>",
    )
    .unwrap();
    match tools::netconvert(&cfg, &dir.path().join("out.net.xml")) {
        Err(SumoError::Tool { stderr, .. }) => assert!(stderr.contains("missing.nod.xml"), "{stderr}"),
        other => panic!("expected a tool error, got {other:?}"),
    }
}
