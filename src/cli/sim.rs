//! `grit sim ...`: headless SUMO runs; `grit worker` (hidden): the worker-process side;
//! the `--version` text.

use anyhow::Context;
use clap::{Args, Subcommand};
use grit_sumo::sumo::{self, run_simulation, SimRun};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;

/// `grit sim`: SUMO simulations.
#[derive(Debug, Args)]
pub struct SimArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: SimCommand,
}

/// The `grit sim` subcommands.
#[derive(Debug, Subcommand)]
pub enum SimCommand {
    /// Run one simulation headless, show progress, print a summary.
    Run(RunArgs),
}

/// `grit sim run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The SUMO network (.net.xml).
    #[arg(long)]
    pub net: PathBuf,
    /// Route / flow files (.rou.xml); repeat for several.
    #[arg(long, required = true, num_args = 1..)]
    pub routes: Vec<PathBuf>,
    /// Random seed (at most 2147483647).
    #[arg(long, default_value_t = 1, value_parser = super::seed_arg)]
    pub seed: u64,
    /// End time (simulated seconds).
    #[arg(long)]
    pub end: f64,
    /// Step length (s).
    #[arg(long, default_value_t = sumo::DEFAULT_STEP_LENGTH)]
    pub step_length: f64,
    /// Write every vehicle's state per step to this CSV (atomically).
    #[arg(long)]
    pub trajectories: Option<PathBuf>,
    /// Print the summary as JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Further SUMO arguments (after `--`).
    #[arg(last = true)]
    pub sumo_args: Vec<String>,
}

/// Runs `grit sim ...`.
pub fn run(args: SimArgs) -> anyhow::Result<()> {
    match args.command {
        SimCommand::Run(a) => run_one(a),
    }
}

fn run_one(a: RunArgs) -> anyhow::Result<()> {
    let run = SimRun {
        net: a.net,
        routes: a.routes,
        seed: a.seed,
        end: a.end,
        step_length: Some(a.step_length),
        trajectories: a.trajectories,
        extra_args: a.sumo_args,
    };
    let bar = ProgressBar::new(1000);
    let visible = std::io::stderr().is_terminal() && std::env::var_os("CI").is_none();
    if visible {
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} simulated {msg} [{bar:40}] {percent}% ({elapsed}, eta {eta})",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
    } else {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    let summary = run_simulation(&run, |t, end| {
        bar.set_position(((t / end).clamp(0.0, 1.0) * 1000.0) as u64);
        bar.set_message(format!("{t:.0}/{end:.0} s"));
    })
    .with_context(|| format!("simulating {}", run.net.display()))?;
    bar.finish_and_clear();
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&summary)?)?;
        return Ok(());
    }
    outln!("{} — seed {}", summary.sumo_version, summary.seed)?;
    outln!("  vehicles inserted: {}", summary.inserted)?;
    outln!("  vehicles arrived:  {}", summary.arrived)?;
    outln!("  teleports:         {}", summary.teleports)?;
    outln!(
        "  simulated:         {:.2} s in {} steps",
        summary.simulated_s,
        summary.steps
    )?;
    outln!(
        "  wall time:         {:.2} s ({:.0} steps/s, {:.1}x real time)",
        summary.wall_s,
        summary.steps_per_s,
        summary.simulated_s / summary.wall_s.max(1e-9)
    )?;
    if let Some(p) = &run.trajectories {
        outln!(
            "  trajectories:      {} ({} rows)",
            p.display(),
            summary.vehicle_states
        )?;
    }
    Ok(())
}

/// The hidden `grit worker`: reads one job (JSON) from stdin, prints the result line.
#[derive(Debug, Args)]
pub struct WorkerArgs {}

/// Runs the worker side with the built-in job kinds; exits with the worker's code.
pub fn worker(_args: WorkerArgs) -> anyhow::Result<()> {
    let code = sumo::worker::serve(&sumo::worker::builtin_handlers());
    std::process::exit(code)
}

/// `grit --version` text: the crate version and the SUMO it is linked against.
pub fn version_string() -> String {
    let sumo = match sumo::linked_version() {
        Ok((api, v)) => format!("{v} (libsumo API {api})"),
        Err(e) => format!("SUMO version unavailable: {e}"),
    };
    format!("{} (linked against {sumo})", env!("CARGO_PKG_VERSION"))
}
