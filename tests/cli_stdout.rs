//! What `grit` does when its standard output goes away (`grit scenarios | head`) or cannot be
//! written (a full disk): a quiet, successful stop in the first case, an error that says
//! stdout in the second; never a panic.

use std::io::Read;
use std::process::{Command, Stdio};

/// Runs `grit ARGS` with stdout a pipe whose reading end is closed before `grit` writes.
fn with_closed_stdout(args: &[&str]) -> (std::process::ExitStatus, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_grit"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("grit starts");
    drop(child.stdout.take());
    let mut err = String::new();
    child
        .stderr
        .take()
        .expect("stderr is piped")
        .read_to_string(&mut err)
        .expect("stderr is text");
    (child.wait().expect("grit ends"), err)
}

#[test]
fn a_closed_pipe_on_stdout_is_a_quiet_successful_stop() {
    let net = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/sumo_nets/roundabout/roundabout.net.xml"
    );
    for args in [
        &["scenarios"][..],
        &["scenarios", "--json"][..],
        &["map", "info", net, "--lanes"][..],
    ] {
        let (status, err) = with_closed_stdout(args);
        assert!(!err.contains("panicked"), "grit {args:?} panicked:\n{err}");
        assert!(
            status.success(),
            "grit {args:?} should stop quietly on a closed pipe, got {status}:\n{err}"
        );
        assert!(err.is_empty(), "grit {args:?} wrote to stderr:\n{err}");
    }
}

#[test]
fn a_full_stdout_is_an_error_that_says_stdout() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        eprintln!("skipped: this system has no /dev/full");
        return;
    };
    let o = Command::new(env!("CARGO_BIN_EXE_grit"))
        .arg("scenarios")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(full)
        .output()
        .expect("grit runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "writing to a full device must fail");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("error: writing to stdout:"), "{err}");
}
