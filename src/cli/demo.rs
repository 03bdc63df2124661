//! `grit demo`: the whole pipeline on the default SUMO scenario, with a report directory.

use super::dataset::Bars;
use clap::Args;
use grit_sumo::pipeline::{self, DemoOptions};
use std::path::PathBuf;

/// `grit demo`: simulate the default scenario (a few train, valid and test seeds), build the
/// datasets, train with the grid search, evaluate GRIT against GRIT-no-DT and write a report
/// directory (`report.md`, datasets, model, grid, tables and plots). No arguments needed.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Report directory.
    #[arg(long, default_value = "out/demo", value_parser = super::out_dir_arg)]
    pub out: PathBuf,
    /// SUMO scenario.
    #[arg(long, default_value = pipeline::DEMO_SCENARIO)]
    pub scenario: String,
    /// Simulated seconds per seed (default: the scenario's duration).
    #[arg(long, value_parser = super::duration_arg)]
    pub duration: Option<f64>,
    /// Training seeds (default: the scenario's split.train).
    #[arg(long, value_delimiter = ',', num_args = 1.., value_parser = super::recording_id_arg)]
    pub train_seeds: Option<Vec<u32>>,
    /// Validation seeds (default: the scenario's split.valid).
    #[arg(long, value_delimiter = ',', num_args = 1.., value_parser = super::recording_id_arg)]
    pub valid_seeds: Option<Vec<u32>>,
    /// Test seeds (default: the scenario's split.test).
    #[arg(long, value_delimiter = ',', num_args = 1.., value_parser = super::recording_id_arg)]
    pub test_seeds: Option<Vec<u32>>,
}

/// Runs `grit demo`.
pub fn run(a: DemoArgs) -> anyhow::Result<()> {
    let mut opts = DemoOptions {
        out: a.out,
        scenario: a.scenario,
        ..DemoOptions::default()
    };
    // `--duration` is checked by its parser ([`super::duration_arg`]).
    if let Some(d) = a.duration {
        opts.duration = Some(d);
    }
    if let Some(v) = a.train_seeds {
        opts.train_seeds = Some(v);
    }
    if let Some(v) = a.valid_seeds {
        opts.valid_seeds = Some(v);
    }
    if let Some(v) = a.test_seeds {
        opts.test_seeds = Some(v);
    }
    let t0 = std::time::Instant::now();
    let verify_step = grit_sumo::demo::VerifyStep::default();
    let explain_step = grit_sumo::demo::ExplainStep;
    let online_step = grit_sumo::demo::OnlineStep;
    let steps: [&dyn pipeline::DemoStep; 3] = [&online_step, &verify_step, &explain_step];
    let report = pipeline::run_demo(&opts, &steps, &Bars::new())?;
    out!("{}", report.summary)?;
    outln!("done in {:.1} s", t0.elapsed().as_secs_f64())?;
    Ok(())
}
