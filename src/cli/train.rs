//! `grit train`: datasets of the train and valid parts, grid search over α × ccp_alpha on the
//! validation split, model file.

use super::dataset::{Bars, SourceArgs};
use clap::Args;
use grit_sumo::pipeline::{self, Part, Progress, TrainOptions};
use grit_sumo::tree::train;
use std::path::PathBuf;

/// `grit train`: build the train and valid datasets, run the grid search (choosing by
/// validation accuracy), print the grid and write the model (`models/<scenario>.json`).
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// Where the recordings come from.
    #[command(flatten)]
    pub source: SourceArgs,
    /// Output model file (default: `models/<scenario>.json` in the data directory: the
    /// checkout's, over its committed model, or `GRIT_DATA_DIR`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Laplace α values of the grid, e.g. `0.1,1,2` (each positive, each once; default: the
    /// scenario's `[training]`, else 0.1,0.5,1,2).
    #[arg(long, value_delimiter = ',', num_args = 1.., value_parser = alpha_arg)]
    pub alphas: Option<Vec<f64>>,
    /// ccp_alpha values of the grid, e.g. `0,0.001,0.01` (each non-negative, each once;
    /// default: the scenario's `[training]`, else 0,0.0003,0.001,0.003,0.01).
    #[arg(long, value_delimiter = ',', num_args = 1.., value_parser = ccp_alpha_arg)]
    pub ccp_alphas: Option<Vec<f64>>,
    /// Also write the grid as CSV here.
    #[arg(long)]
    pub grid_csv: Option<PathBuf>,
    /// Use a dataset CSV for training instead of building it (from `grit dataset` for the same
    /// scenario: a row no dataset of the scenario can hold is an error naming file and line).
    #[arg(long, requires = "valid_csv")]
    pub train_csv: Option<PathBuf>,
    /// Use a dataset CSV for validation instead of building it.
    #[arg(long, requires = "train_csv")]
    pub valid_csv: Option<PathBuf>,
}

/// One `--alphas` value: a number that is a valid Laplace α ([`train::check_alpha`]).
// A clap value parser: its `String` error is the message clap shows.
fn alpha_arg(s: &str) -> Result<f64, String> {
    let v = super::number(s)?;
    train::check_alpha(v).map_err(|e| e.to_string())?;
    Ok(v)
}

/// One `--ccp-alphas` value: a number that is a valid ccp_alpha ([`train::check_ccp_alpha`]).
// A clap value parser: its `String` error is the message clap shows.
fn ccp_alpha_arg(s: &str) -> Result<f64, String> {
    let v = super::number(s)?;
    train::check_ccp_alpha(v).map_err(|e| e.to_string())?;
    Ok(v)
}

/// Runs `grit train`.
pub fn run(a: TrainArgs) -> anyhow::Result<()> {
    // The grid is checked before any recording is read or simulated.
    for (flag, values) in [("--alphas", &a.alphas), ("--ccp-alphas", &a.ccp_alphas)] {
        if let Some(v) = values {
            super::check_distinct(flag, v, "each value is one point of the grid")?;
        }
    }
    let (scenario, inputs) = a.source.resolve()?;
    // The outputs are checked before any work: a name taken by a directory is refused with
    // nothing written (the model is not replaced and then the grid CSV refused).
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| pipeline::default_model_path(&scenario));
    let mut targets = vec![out.clone()];
    targets.extend(a.grid_csv.clone());
    grit_sumo::util::check_file_targets(&targets)?;
    let mut opts = TrainOptions::for_scenario(&scenario);
    if let Some(v) = a.alphas {
        opts.alphas = v;
    }
    if let Some(v) = a.ccp_alphas {
        opts.ccp_alphas = v;
    }
    let bars = Bars::new();
    let (train, valid) = match (&a.train_csv, &a.valid_csv) {
        (Some(t), Some(v)) => {
            use grit_sumo::dataset::{read_csv_for, require_rows};
            let train = read_csv_for(t, &scenario)?;
            require_rows(t, &train, "training")?;
            let valid = read_csv_for(v, &scenario)?;
            require_rows(v, &valid, "the grid search's validation")?;
            // The same rows (one file twice, or a copy) would select on the training data.
            if train == valid {
                anyhow::bail!(
                    "--train-csv {} and --valid-csv {} are the same data: the grid search would \
                     choose the hyper-parameters on the training rows (give a validation split, \
                     e.g. `grit dataset --split valid`)",
                    t.display(),
                    v.display()
                );
            }
            (train, valid)
        }
        _ => {
            let pm = pipeline::prepared_map(&scenario, inputs.data.as_deref())?;
            let t = pipeline::dataset_of_part(&scenario, &pm, &inputs, Part::Train, &bars)?;
            let v = pipeline::dataset_of_part(&scenario, &pm, &inputs, Part::Valid, &bars)?;
            (t, v)
        }
    };
    bars.stage("grid search", 1);
    let t0 = std::time::Instant::now();
    let grid = pipeline::train(&scenario, &train, &valid, &opts)?;
    let secs = t0.elapsed().as_secs_f64();
    bars.finish();
    // The grid first: the model, which may replace an earlier one, is written last.
    if let Some(p) = &a.grid_csv {
        pipeline::write_grid_csv(p, &grid)?;
    }
    grid.model.save(&out)?;
    outln!(
        "scenario {}: {} training rows, {} validation rows; grid of {} points in {secs:.2} s",
        scenario.name,
        train.len(),
        valid.len(),
        grid.table.len()
    )?;
    out!("{}", pipeline::grid_table(&grid))?;
    outln!(
        "chosen alpha {} ccp_alpha {} ({} trees, {} nodes) -> {}",
        grit_sumo::util::short_num(grid.best.alpha),
        grit_sumo::util::short_num(grid.best.ccp_alpha),
        grid.model.trees.len(),
        grid.model.trees.iter().map(|t| t.tree.nodes.len()).sum::<usize>(),
        out.display()
    )?;
    let edge = grid.on_edge();
    if !edge.is_empty() {
        outln!(
            "note: {}: a wider grid (--alphas, --ccp-alphas) may choose beyond",
            edge.join(", ")
        )?;
    }
    Ok(())
}
