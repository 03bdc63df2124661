//! Command-line parsing and dispatch. Each subcommand lives in its own file with an `Args`
//! struct (clap derive) and a `run` function; library errors become messages here.

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::process::ExitCode;

/// The context of a failed write to stdout.
const STDOUT_CONTEXT: &str = "writing to stdout";

/// A failed write to stdout, said so.
fn stdout_error(e: std::io::Error) -> anyhow::Error {
    anyhow::Error::new(e).context(STDOUT_CONTEXT)
}

/// `println!` that returns the write's result instead of panicking (a closed pipe, as in
/// `grit scenarios | head`, is then a quiet exit; see [`main`]).
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*).map_err(crate::cli::stdout_error)
    }};
}

/// `print!` that returns the write's result (see [`outln!`]).
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout().lock(), $($arg)*).map_err(crate::cli::stdout_error)
    }};
}

mod batch;
mod cosim;
mod dataset;
mod demo;
mod eval;
mod explain;
mod map;
mod scenarios;
mod sim;
mod simulate;
mod stress;
mod train;
mod verify;

/// grit: SUMO junction simulations and GRIT goal recognition.
#[derive(Debug, Parser)]
#[command(name = "grit", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// Log level filter (e.g. `info`, `debug`, `grit_sumo=trace`); an invalid filter is an
    /// error. Without `--log`, `RUST_LOG` is used (an invalid `RUST_LOG` is only a warning, and
    /// the default `warn` applies).
    #[arg(long, global = true, value_parser = log_filter_arg)]
    pub log: Option<String>,
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// All subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the scenarios (SUMO junctions and real sites) with their goals and default models.
    Scenarios(scenarios::ScenariosArgs),
    /// Simulate a SUMO scenario and write an inD-format recording, its map and a summary.
    Simulate(simulate::SimulateArgs),
    /// Build a GRIT dataset (samples × reachable goals with the nine features) as CSV.
    Dataset(dataset::DatasetArgs),
    /// Train a GRIT model (trees per goal and goal type, priors) with a grid search.
    Train(train::TrainArgs),
    /// Evaluate a model on the test split: GRIT vs GRIT-no-DT, tables and plots.
    Eval(eval::EvalArgs),
    /// The main job: simulate, build datasets, train, evaluate, score online, verify, explain,
    /// and write a report.
    Demo(demo::DemoArgs),
    /// Explain a model: tree figures (DOT/SVG), statistics, and one prediction.
    Explain(explain::Args),
    /// Verify propositions over a model's trees (Z3 and/or the native verifier).
    Verify(verify::Args),
    /// Lane maps: counts and problems (`info`), SVG drawing (`render`).
    Map(map::MapArgs),
    /// SUMO simulations (headless runs).
    Sim(sim::SimArgs),
    /// Run a manifest of jobs on worker processes (resumable, shardable); `merge` shards.
    Batch(batch::BatchArgs),
    /// Online goal recognition in a live SUMO run, scored per fraction observed.
    Cosim(cosim::CosimArgs),
    /// Online accuracy and entropy over a grid of demand settings × seeds.
    Stress(stress::StressArgs),
    /// Worker side of `grit stress` (internal: job JSON on stdin, result on stdout).
    #[command(hide = true, name = "cosim-worker")]
    CosimWorker(cosim::CosimWorkerArgs),
    /// Worker-process side of parallel runs (internal: job JSON on stdin, result on stdout).
    #[command(hide = true)]
    Worker(sim::WorkerArgs),
}

// The value parsers below (clap `value_parser`s and their helpers) return `String` errors:
// the message clap shows.

/// A number on the command line.
fn number(s: &str) -> Result<f64, String> {
    s.trim().parse().map_err(|_| format!("{s:?} is not a number"))
}

/// Parses a traffic setting's value on the command line and checks its range
/// ([`grit_sumo::scenario::synthetic::setting_range`]).
fn setting_arg(name: &'static str, s: &str) -> Result<f64, String> {
    let v = number(s)?;
    grit_sumo::scenario::synthetic::check_setting(name, v).map_err(|e| e.to_string())?;
    Ok(v)
}

/// `--density` ([`setting_arg`]).
pub(crate) fn density_arg(s: &str) -> Result<f64, String> {
    setting_arg("density", s)
}

/// `--sigma` ([`setting_arg`]).
pub(crate) fn sigma_arg(s: &str) -> Result<f64, String> {
    setting_arg("sigma", s)
}

/// `--speed-dev` ([`setting_arg`]).
pub(crate) fn speed_dev_arg(s: &str) -> Result<f64, String> {
    setting_arg("speed_dev", s)
}

/// Parses a `--duration` (simulated seconds): finite, positive and at most
/// [`grit_sumo::scenario::synthetic::MAX_SIM_SECONDS`], checked before any work.
pub(crate) fn duration_arg(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    let max = grit_sumo::scenario::synthetic::MAX_SIM_SECONDS;
    if v.is_finite() && v > 0.0 && v <= max {
        Ok(v)
    } else {
        Err(format!("{s} s is not in (0, {max}] simulated seconds"))
    }
}

/// Parses `--replay-at` (simulated seconds): finite, at least 0 and at most
/// [`grit_sumo::scenario::synthetic::MAX_SIM_SECONDS`].
pub(crate) fn replay_at_arg(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    let max = grit_sumo::scenario::synthetic::MAX_SIM_SECONDS;
    if v.is_finite() && (0.0..=max).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{s} s is not in [0, {max}] simulated seconds"))
    }
}

/// Parses one recording id / seed of a list (`--ids`, `--train-seeds`, ...): a non-negative
/// integer SUMO takes as a seed (real sites' recording ids are small).
pub(crate) fn recording_id_arg(s: &str) -> Result<u32, String> {
    let v = seed_arg(s)?;
    u32::try_from(v).map_err(|_| format!("{s} is not a recording id"))
}

/// A seed on the command line: at most [`grit_sumo::sumo::MAX_SEED`] (SUMO's limit).
pub(crate) fn seed_arg(s: &str) -> Result<u64, String> {
    let v: u64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a non-negative integer"))?;
    grit_sumo::sumo::check_seed(v).map_err(|e| e.to_string())?;
    Ok(v)
}

/// Refuses a list given on the command line (`--ids 1,1`, `--seed 8 --seed 8`) that has a
/// value twice: `{flag} {value} is given twice ({why})`.
pub(crate) fn check_distinct<T: PartialEq + std::fmt::Display>(
    flag: &str,
    values: &[T],
    why: &str,
) -> anyhow::Result<()> {
    if let Some((_, v)) = values.iter().enumerate().find(|(i, v)| values[..*i].contains(v)) {
        anyhow::bail!("{flag} {v} is given twice ({why})");
    }
    Ok(())
}

/// `grit stress --seeds N`: 1 ..= [`grit_sumo::stress::MAX_SEEDS`] replicates per setting
/// (the cap of a batch entry's `replicates`).
pub(crate) fn replicates_arg(s: &str) -> Result<u32, String> {
    let n: u32 = at_least_one(s)?;
    grit_sumo::stress::check_seeds(n).map_err(|e| e.to_string())?;
    Ok(n)
}

/// A whole number of at least 1 on the command line, of the flag's type.
fn at_least_one<T: std::str::FromStr + PartialEq + From<u8>>(s: &str) -> Result<T, String> {
    match s.trim().parse::<T>() {
        Ok(n) if n == T::from(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("{s:?} is not a positive integer")),
    }
}

/// A count of worker processes on the command line: at least 1.
pub(crate) fn workers_arg(s: &str) -> Result<usize, String> {
    at_least_one(s)
}

/// A `--log` filter on the command line: every directive must parse (tracing's own parser
/// would drop a bad one with a warning).
pub(crate) fn log_filter_arg(s: &str) -> Result<String, String> {
    tracing_subscriber::EnvFilter::try_new(s)
        .map(|_| s.to_string())
        .map_err(|e| format!("not a log filter ({e}); e.g. `info`, `debug`, `grit_sumo=trace`"))
}

/// An output directory on the command line: a path that is not an existing file.
pub(crate) fn out_dir_arg(s: &str) -> Result<std::path::PathBuf, String> {
    let p = std::path::PathBuf::from(s);
    if p.exists() && !p.is_dir() {
        return Err(format!("{s} exists and is not a directory"));
    }
    Ok(p)
}

/// A probability on the command line: a number in [0, 1].
pub(crate) fn probability_arg(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
        return Err(format!("{v} is not a probability in [0, 1]"));
    }
    Ok(v)
}

/// `--every K` on the command line: at least 1.
pub(crate) fn every_arg(s: &str) -> Result<u32, String> {
    at_least_one(s)
}

/// Lets every option that takes values (of `cmd` and of all its subcommands) take a negative
/// number (`--duration -5`, `--alphas 1 -2`), so that the option's value parser says what the
/// range is instead of clap taking the number for an unknown option. Positional arguments are
/// left alone (`grit sim run ... -- SUMO_ARGS` passes everything after `--` to SUMO).
fn allow_negative_values(cmd: clap::Command) -> clap::Command {
    cmd.mut_args(|a| {
        if !a.is_positional() && a.get_action().takes_values() {
            a.allow_negative_numbers(true)
        } else {
            a
        }
    })
    .mut_subcommands(allow_negative_values)
}

/// Whether a command-line token is a negative number, or a list whose first item is one,
/// which clap's own test (digits with at most one dot and one exponent) may miss: `-5`, `-.5`,
/// `-inf`, `-nan`, a comma list `-1,2,3`, a shard `-1/2`. A token that only starts like one
/// (a file `-1.rou.xml`) is not.
fn looks_negative(token: &str) -> bool {
    let Some(rest) = token.strip_prefix('-') else {
        return false;
    };
    if rest.starts_with(['+', '-']) {
        return false;
    }
    // The first item a number: the value parser then names whatever follows that is not.
    let first = rest.split([',', '/']).next().unwrap_or("");
    !first.starts_with('+') && first.parse::<f64>().is_ok()
}

/// The long names of the options that take values, in any subcommand of `cmd`.
fn value_option_names(cmd: &clap::Command, out: &mut std::collections::BTreeSet<String>) {
    for a in cmd.get_arguments() {
        if let (Some(long), true) = (a.get_long(), a.get_action().takes_values()) {
            out.insert(format!("--{long}"));
        }
    }
    for sub in cmd.get_subcommands() {
        value_option_names(sub, out);
    }
}

/// Joins `--option TOKEN` into `--option=TOKEN` when the option takes values and TOKEN starts
/// like a negative number ([`looks_negative`]): clap then reads it as the option's value (a
/// comma list such as `--goal-shares -1,2,3`, or `--duration -inf`) and the value parser
/// reports its range. A flag's next token (a file named `-5.osm` after `--lanes`) and
/// everything after a `--` are left as they are (SUMO's arguments).
fn join_negative_values(args: impl IntoIterator<Item = std::ffi::OsString>) -> Vec<std::ffi::OsString> {
    let mut takes_values = std::collections::BTreeSet::new();
    value_option_names(&Cli::command(), &mut takes_values);
    let mut out: Vec<std::ffi::OsString> = Vec::new();
    let mut escaped = false;
    for a in args {
        if !escaped {
            if a == "--" {
                escaped = true;
            } else if let (Some(token), Some(prev)) = (a.to_str(), out.last().and_then(|p| p.to_str())) {
                if takes_values.contains(prev) && looks_negative(token) {
                    let joined = format!("{prev}={token}");
                    *out.last_mut().expect("a previous argument") = joined.into();
                    continue;
                }
            }
        }
        out.push(a);
    }
    out
}

/// The command line parser: [`Cli`] with negative numbers accepted as option values
/// ([`allow_negative_values`]).
fn command() -> clap::Command {
    allow_negative_values(Cli::command())
}

/// Parses arguments, runs the subcommand, and maps errors to a message and exit code 1.
pub fn main() -> ExitCode {
    // `--version` shows the linked SUMO version too (known only at run time).
    let version: &'static str = Box::leak(sim::version_string().into_boxed_str());
    let matches = command()
        .version(version)
        .get_matches_from(join_negative_values(std::env::args_os()));
    let cli = match Cli::from_arg_matches(&matches) {
        Ok(c) => c,
        Err(e) => e.exit(),
    };
    init_tracing(cli.log.as_deref());
    let result: anyhow::Result<()> = match cli.command {
        Command::Scenarios(a) => scenarios::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Demo(a) => demo::run(a),
        Command::Dataset(a) => dataset::run(a),
        Command::Train(a) => train::run(a),
        Command::Eval(a) => eval::run(a),
        Command::Batch(a) => batch::run(a),
        Command::Explain(a) => explain::run(a),
        Command::Verify(a) => verify::run(a),
        Command::Map(a) => map::run(a),
        Command::Sim(a) => sim::run(a),
        Command::Cosim(a) => cosim::run(a),
        Command::Stress(a) => stress::run(a),
        Command::CosimWorker(a) => cosim::worker(a),
        Command::Worker(a) => sim::worker(a),
    };
    // stdout is flushed here so that a closed pipe is seen by this check, not by a panic at exit.
    let result = result.and_then(|()| {
        use std::io::Write as _;
        std::io::stdout().flush().map_err(stdout_error)
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of our output went away (`grit scenarios | head`): stop quietly, as
        // Unix tools do; every file output is already written atomically.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", error_message(&e));
            ExitCode::FAILURE
        }
    }
}

/// Whether the error is a write to stdout ([`stdout_error`]) whose reader has gone; a broken
/// pipe anywhere else (a worker, z3, a FIFO given as an output) stays an error.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    let mut chain = e.chain();
    chain.next().is_some_and(|c| c.to_string() == STDOUT_CONTEXT)
        && chain.any(|c| {
            c.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
        })
}

/// The error and its causes, joined by ": ", each cause left out when the message so far
/// already says it (the library's errors name their source in their own text, e.g.
/// "`path`: No such file or directory", and `{:#}` would repeat it).
pub fn error_message(e: &anyhow::Error) -> String {
    let mut msg = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if msg.is_empty() {
            msg = text;
        } else if !msg.contains(&text) {
            msg.push_str(": ");
            msg.push_str(&text);
        }
    }
    msg
}

/// Logs to stderr with `filter` (`--log`, checked by [`log_filter_arg`]), else `RUST_LOG`, else
/// `warn`; an invalid `RUST_LOG` is reported as a warning and `warn` applies.
fn init_tracing(filter: Option<&str>) {
    use tracing_subscriber::EnvFilter;
    let from_env = || match std::env::var(EnvFilter::DEFAULT_ENV) {
        Ok(v) => match EnvFilter::try_new(&v) {
            Ok(f) => Some(f),
            Err(e) => {
                eprintln!("warning: ignoring RUST_LOG={v:?}: not a log filter ({e}); using `warn`");
                None
            }
        },
        Err(_) => None,
    };
    let filter = filter
        .map(EnvFilter::new)
        .or_else(from_env)
        .unwrap_or_else(|| EnvFilter::new("warn"));
    // Colours only on a terminal: logs written to files (Slurm, batch failure tails) and
    // piped output get plain text; NO_COLOR turns them off on a terminal too.
    use std::io::IsTerminal;
    let ansi = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty());
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(ansi)
        .try_init();
}

#[cfg(test)]
mod tests {
    use super::error_message;

    /// Every long option that takes values, with the subcommand path leading to it and whether
    /// it takes several values at once.
    fn value_options(cmd: &clap::Command, path: &[String], out: &mut Vec<(Vec<String>, String, bool)>) {
        for a in cmd.get_arguments() {
            if let (Some(long), true) = (a.get_long(), a.get_action().takes_values()) {
                let several = a.get_num_args().is_some_and(|r| r.max_values() > 1);
                out.push((path.to_vec(), long.to_string(), several));
            }
        }
        for sub in cmd.get_subcommands() {
            let mut p = path.to_vec();
            p.push(sub.get_name().to_string());
            value_options(sub, &p, out);
        }
    }

    #[test]
    fn every_option_takes_a_negative_number_as_its_value() {
        // `--duration -5` (and a list or `-inf`) reaches the option's value parser, which
        // says the range, or is taken as a value: never "unexpected argument".
        let mut opts = Vec::new();
        value_options(&super::command(), &[], &mut opts);
        assert!(opts.iter().any(|(p, o, _)| p == &["simulate"] && o == "duration"));
        assert!(opts
            .iter()
            .any(|(p, o, several)| p == &["train"] && o == "alphas" && *several));
        for (path, opt, several) in &opts {
            let mut values: Vec<Vec<&str>> = ["-5", "-0.5", "-5,1", "-inf", "-.5", "-1/2"]
                .map(|v| vec![v])
                .to_vec();
            if *several {
                // A later value of the same option (`--alphas 1 -2`).
                values.push(vec!["1", "-5"]);
            }
            for value in values {
                let args: Vec<std::ffi::OsString> = std::iter::once("grit".to_string())
                    .chain(path.iter().cloned())
                    .chain(std::iter::once(format!("--{opt}")))
                    .chain(value.iter().map(|v| v.to_string()))
                    .map(Into::into)
                    .collect();
                let r = super::command().try_get_matches_from(super::join_negative_values(args.clone()));
                if let Err(e) = r {
                    assert!(
                        !matches!(
                            e.kind(),
                            clap::error::ErrorKind::UnknownArgument | clap::error::ErrorKind::NoEquals
                        ),
                        "{args:?}: {e}"
                    );
                }
            }
        }
    }

    #[test]
    fn negative_values_are_joined_to_their_option_but_not_after_a_double_dash() {
        let v = |a: &[&str]| -> Vec<String> {
            super::join_negative_values(a.iter().map(Into::into))
                .into_iter()
                .map(|s| s.into_string().unwrap())
                .collect()
        };
        assert_eq!(
            v(&[
                "grit",
                "--goal-shares",
                "-1,2",
                "--duration",
                "-inf",
                "--x=1",
                "-2,3"
            ]),
            ["grit", "--goal-shares=-1,2", "--duration=-inf", "--x=1", "-2,3"]
        );
        // Not numbers, a lone `--`, and everything after `--` stay as they are.
        assert_eq!(
            v(&["grit", "--out", "-x", "--", "-5", "--end", "-1,2"]),
            ["grit", "--out", "-x", "--", "-5", "--end", "-1,2"]
        );
        assert_eq!(
            v(&["grit", "--a", "--5", "--b", "-+5", "--c", "-.x", "--d", "-infx"]),
            ["grit", "--a", "--5", "--b", "-+5", "--c", "-.x", "--d", "-infx"]
        );
        assert_eq!(
            v(&["grit", "--shard", "-1/2", "--duration", "-NaN"]),
            ["grit", "--shard=-1/2", "--duration=-NaN"]
        );
        // A token that only starts like a number stays apart (a multi-value option's files).
        assert_eq!(
            v(&["grit", "--routes", "-1.rou.xml", "b.rou.xml", "--alphas", "-1,x"]),
            ["grit", "--routes", "-1.rou.xml", "b.rou.xml", "--alphas=-1,x"]
        );
        // A flag's next token is not its value: a file named like a number stays a file.
        assert_eq!(
            v(&["grit", "map", "info", "--lanes", "-5.osm"]),
            ["grit", "map", "info", "--lanes", "-5.osm"]
        );
        // No long name is a flag in one subcommand and takes values in another (the join
        // goes by the name alone).
        let mut flags = std::collections::BTreeSet::new();
        fn flag_names(cmd: &clap::Command, out: &mut std::collections::BTreeSet<String>) {
            for a in cmd.get_arguments() {
                if let (Some(long), false) = (a.get_long(), a.get_action().takes_values()) {
                    out.insert(format!("--{long}"));
                }
            }
            cmd.get_subcommands().for_each(|c| flag_names(c, out));
        }
        flag_names(&super::command(), &mut flags);
        let mut values = std::collections::BTreeSet::new();
        super::value_option_names(&super::command(), &mut values);
        assert!(
            flags.is_disjoint(&values),
            "{:?}",
            flags.intersection(&values).collect::<Vec<_>>()
        );
    }

    #[test]
    fn error_message_says_each_cause_once() {
        // A library error that names its source in its own text: the source is not repeated.
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file");
        let e = anyhow::Error::new(grit_sumo::Error::Io {
            path: "a.net.xml".into(),
            source: io,
        });
        assert_eq!(error_message(&e), "a.net.xml: No such file");
        // Context over a cause it does not contain: both, outermost first.
        let e = anyhow::anyhow!("--every must be at least 1").context("co-simulating seed 8");
        assert_eq!(
            error_message(&e),
            "co-simulating seed 8: --every must be at least 1"
        );
    }
}
