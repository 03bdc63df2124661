//! SUMO's command-line tools (`netconvert`, `sumo`) from the installation the crate was built
//! against, and net generation from plain-XML sources.
//!
//! The installation is `SUMO_HOME` at run time when set, else the one build.rs found
//! (compiled in as `GRIT_SUMO_HOME`).

use super::sim::read_text;
use super::SumoError;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The SUMO installation directory (`sumo/` with `bin/`): `SUMO_HOME` if set, else the one
/// found at build time.
pub fn sumo_home() -> Result<PathBuf, SumoError> {
    home_from(std::env::var_os("SUMO_HOME"))
}

/// [`sumo_home`] given the value of `SUMO_HOME` (an empty value counts as unset).
fn home_from(var: Option<std::ffi::OsString>) -> Result<PathBuf, SumoError> {
    if let Some(h) = var.filter(|v| !v.is_empty()) {
        return Ok(PathBuf::from(h));
    }
    let built = env!("GRIT_SUMO_HOME");
    if built.is_empty() {
        return Err(SumoError::Config(
            "no SUMO installation with bin/ is known (set SUMO_HOME to a SUMO 1.28.0 directory)".into(),
        ));
    }
    Ok(PathBuf::from(built))
}

/// The path of a SUMO binary (`netconvert`, `sumo`, `duarouter`, ...), checked to exist.
pub fn binary(name: &str) -> Result<PathBuf, SumoError> {
    let home = sumo_home()?;
    let p = home.join("bin").join(name);
    if p.is_file() {
        Ok(p)
    } else {
        Err(SumoError::Config(format!(
            "SUMO binary {} not found (SUMO_HOME or the build-time SUMO {} is incomplete)",
            p.display(),
            home.display()
        )))
    }
}

/// Path of `netconvert`.
pub fn netconvert_path() -> Result<PathBuf, SumoError> {
    binary("netconvert")
}

/// Path of `sumo` (the command-line simulator).
pub fn sumo_path() -> Result<PathBuf, SumoError> {
    binary("sumo")
}

fn tail(text: &str, lines: usize) -> String {
    let v: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    v[v.len().saturating_sub(lines)..].join("\n")
}

/// Runs a SUMO tool with `args` in directory `cwd` (SUMO_HOME set for the child so that it
/// validates XML against the bundled schemas), failing with its stderr on a non-zero exit.
pub fn run_tool(name: &str, args: &[String], cwd: &Path) -> Result<String, SumoError> {
    let exe = binary(name)?;
    let out = Command::new(&exe)
        .args(args)
        .current_dir(cwd)
        .env("SUMO_HOME", sumo_home()?)
        .output()
        .map_err(|e| SumoError::Tool {
            tool: exe.clone(),
            status: "could not start".into(),
            stderr: e.to_string(),
        })?;
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    if !out.status.success() {
        return Err(SumoError::Tool {
            tool: exe,
            status: out.status.to_string(),
            stderr: tail(&stderr, 20),
        });
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Generates a network with `netconvert -c <config> -o <out>` (run in the configuration's
/// directory, so relative input paths in it are relative to it). `config` is a netconvert
/// configuration (`.netccfg`) naming the plain-XML sources and options.
pub fn netconvert(config: &Path, out: &Path) -> Result<(), SumoError> {
    let config_abs = config.canonicalize().map_err(|e| SumoError::io(config, e))?;
    let dir = config_abs.parent().unwrap_or(Path::new(".")).to_path_buf();
    let out_abs = if out.is_absolute() {
        out.to_path_buf()
    } else {
        std::env::current_dir()
            .map_err(|e| SumoError::io(".", e))?
            .join(out)
    };
    run_tool(
        "netconvert",
        &[
            "-c".into(),
            config_abs.display().to_string(),
            "-o".into(),
            out_abs.display().to_string(),
        ],
        &dir,
    )?;
    Ok(())
}

/// The network text without its volatile header: everything before the `<net` element (the
/// `<?xml?>` line and netconvert's "generated on `<date>`" comment with its configuration).
pub fn net_body(text: &str) -> &str {
    match text.find("<net ") {
        Some(i) => &text[i..],
        None => text,
    }
}

/// Regenerates the network of `config` into a temporary file and checks that the committed
/// `net` equals it, ignoring the volatile header comment. Returns
/// [`SumoError::NetOutOfDate`] naming the first differing line otherwise.
pub fn check_net_up_to_date(config: &Path, net: &Path) -> Result<(), SumoError> {
    let dir = tempfile::tempdir().map_err(|e| SumoError::io(std::env::temp_dir(), e))?;
    let fresh = dir.path().join("regenerated.net.xml");
    netconvert(config, &fresh)?;
    let committed = read_text(net)?;
    let generated = read_text(&fresh)?;
    let (a, b) = (net_body(&committed), net_body(&generated));
    if a == b {
        return Ok(());
    }
    let mut la = a.lines();
    let mut lb = b.lines();
    let mut line = 0;
    loop {
        line += 1;
        match (la.next(), lb.next()) {
            (Some(x), Some(y)) if x == y => continue,
            (x, y) => {
                return Err(SumoError::NetOutOfDate {
                    net: net.to_path_buf(),
                    config: config.to_path_buf(),
                    line,
                    committed: x.unwrap_or("<end of file>").to_string(),
                    generated: y.unwrap_or("<end of file>").to_string(),
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sumo_home_is_the_variable_when_set_and_not_empty() {
        assert_eq!(
            home_from(Some("/opt/sumo".into())).unwrap(),
            PathBuf::from("/opt/sumo")
        );
        // Empty or unset: the installation found at build time (or a message saying so).
        let built = env!("GRIT_SUMO_HOME");
        for var in [None, Some(std::ffi::OsString::new())] {
            match home_from(var) {
                Ok(p) => assert_eq!(p, PathBuf::from(built)),
                Err(SumoError::Config(m)) => assert!(built.is_empty() && m.contains("SUMO_HOME"), "{m}"),
                Err(e) => panic!("{e}"),
            }
        }
    }
}
