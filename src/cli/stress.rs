//! `grit stress`: online accuracy and entropy over a grid of demand settings × seeds.

use super::cosim::load_model;
use anyhow::Context;
use clap::Args;
use grit_sumo::scenario::{synthetic, Scenario};
use grit_sumo::stress;
use grit_sumo::sumo::worker::WorkerPool;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Duration;

/// `grit stress`: run the scenario's model online over a grid of settings
/// (`--sweep density=0.5,1,1.5,sigma=0.2,0.8`, keys density / sigma / speed_dev), each with
/// `--seeds N` replicates in worker processes; write a table and a plot per setting.
#[derive(Debug, Args)]
pub struct StressArgs {
    /// Scenario name.
    #[arg(long)]
    pub scenario: String,
    /// Sweep(s): `KEY=v1,v2[,KEY=v1,...]`; may be repeated.
    #[arg(long, required = true)]
    pub sweep: Vec<String>,
    /// Replicates (seeds) per setting, 1..10000.
    #[arg(long, default_value_t = 3, value_parser = super::replicates_arg)]
    pub seeds: u32,
    /// The model (default: `models/<scenario>.json`).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Simulated seconds per replicate (default: the scenario's duration).
    #[arg(long, value_parser = super::duration_arg)]
    pub duration: Option<f64>,
    /// Compute posteriors every K steps.
    #[arg(long, default_value_t = 1, value_parser = super::every_arg)]
    pub every: u32,
    /// Worker processes (default: the number of cores).
    #[arg(long, value_parser = super::workers_arg)]
    pub workers: Option<usize>,
    /// Report directory.
    #[arg(long, default_value = "out/stress", value_parser = super::out_dir_arg)]
    pub out: PathBuf,
}

/// Runs `grit stress`.
pub fn run(a: StressArgs) -> anyhow::Result<()> {
    let scenario = Scenario::by_name(&a.scenario)?;
    let src = synthetic::sumo_source(&scenario)?;
    let sweeps = stress::parse_sweeps(&a.sweep)?;
    let settings = stress::grid(&src.demand, &sweeps);
    // Every output is checked before the runs and before anything is written: a refused one
    // leaves --out as it was.
    grit_sumo::util::check_file_targets(&stress::report_files(&a.out))?;
    let duration = a.duration.unwrap_or(src.sim.duration);
    // Every setting's run is checked before any runs, as `grit batch` checks a stress entry
    // (`run_stress` checks again; this is before the model is read).
    stress::check_settings(&scenario, &settings, duration)?;
    let (_, model) = load_model(&scenario, a.model.as_deref())?;
    let workers = a
        .workers
        .unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    let pool = WorkerPool::current_exe(workers)?.worker_args(vec!["cosim-worker".into()]);
    let n = settings.len() * a.seeds as usize;
    let bar = ProgressBar::new(n as u64);
    // On a terminal a bar; elsewhere (a log file, a pipe, CI) a line per finished run.
    let tty = std::io::stderr().is_terminal() && std::env::var_os("CI").is_none();
    let what = format!(
        "stress {}: {} settings × {} seeds = {n} runs of {duration} s on {workers} worker{}",
        scenario.name,
        settings.len(),
        a.seeds,
        if workers == 1 { "" } else { "s" }
    );
    if tty {
        bar.set_style(
            ProgressStyle::with_template("{spinner} {msg} {pos}/{len} ({elapsed})").expect("valid template"),
        );
        bar.enable_steady_tick(Duration::from_millis(200));
        bar.set_message(what);
    } else {
        bar.set_draw_target(ProgressDrawTarget::hidden());
        eprintln!("{what}");
    }
    let progress = |r: stress::ReplicateDone| {
        let line = match &r.error {
            None => format!("[{}/{}] {} seed {} done", r.done, r.total, r.setting, r.seed),
            Some(e) => format!(
                "[{}/{}] {} seed {} FAILED: {}",
                r.done,
                r.total,
                r.setting,
                r.seed,
                e.lines().next().unwrap_or("")
            ),
        };
        if tty {
            if r.error.is_some() {
                bar.println(line);
            }
            bar.inc(1);
        } else {
            eprintln!("{line}");
        }
    };
    // When every run fails there is nothing to report: the error alone, nothing written.
    let report = stress::run_stress_with(
        &scenario, &model, &settings, a.seeds, duration, a.every, &pool, &progress,
    );
    bar.finish_and_clear();
    let report = report?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let (_, txt) = stress::write_stress_report(&a.out, &report)?;
    out!("{txt}")?;
    outln!("wrote {}", a.out.display())?;
    if let Some((l, seed, e)) = report.failures.first() {
        return Err(stress::StressError::Failed {
            n: report.failures.len(),
            total: n,
            first: format!("{l} seed {seed}: {e}"),
        }
        .into());
    }
    Ok(())
}
