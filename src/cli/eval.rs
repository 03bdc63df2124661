//! `grit eval`: GRIT and GRIT-no-DT on the test split: metrics per fraction observed, tables,
//! plots, inference timing.

use super::dataset::{Bars, SourceArgs};
use clap::Args;
use grit_sumo::pipeline::{self, Part, Progress};
use std::path::PathBuf;

/// `grit eval`: evaluate a model on the scenario's test recordings and write metrics.csv,
/// comparison.csv, fraction_observed.{svg,png}, timing.{csv,svg,png}, predictions_*.csv and
/// summary.txt into `--out`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// Where the recordings come from.
    #[command(flatten)]
    pub source: SourceArgs,
    /// The model (default: `models/<scenario>.json` in the repository).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Which recordings to evaluate on (default: test).
    #[arg(long, default_value = "test")]
    pub split: Part,
    /// Recording ids (seeds) to evaluate on instead of the split part's, e.g. `--ids 10,11`.
    #[arg(long, value_delimiter = ',', num_args = 1.., conflicts_with = "split", value_parser = super::recording_id_arg)]
    pub ids: Option<Vec<u32>>,
    /// Output directory.
    #[arg(long, value_parser = super::out_dir_arg)]
    pub out: PathBuf,
    /// Skip the inference-time measurement.
    #[arg(long)]
    pub no_timing: bool,
}

/// Runs `grit eval`.
pub fn run(a: EvalArgs) -> anyhow::Result<()> {
    if let Some(ids) = &a.ids {
        super::check_distinct("--ids", ids, "each recording is used once")?;
    }
    // Every output is checked before any work (simulating missing recordings included) and
    // before anything is written: a refused one leaves --out as it was.
    grit_sumo::util::check_file_targets(&pipeline::eval_dir_files(&a.out, !a.no_timing))?;
    let (scenario, inputs) = a.source.resolve()?;
    let model_path = a
        .model
        .clone()
        .unwrap_or_else(|| pipeline::default_model_path(&scenario));
    if let Some(m) = pipeline::missing_model(&scenario, &model_path, a.model.is_some()) {
        match a.model {
            Some(_) => anyhow::bail!(m),
            None => anyhow::bail!(
                "{m}; train one with `{}` and pass it with --model M.json",
                pipeline::train_command(&scenario)
            ),
        }
    }
    let model = pipeline::load_model(&model_path, &scenario)?;
    let bars = Bars::new();
    let ids = a.ids.clone().unwrap_or_else(|| a.split.ids(&scenario));
    anyhow::ensure!(
        !ids.is_empty(),
        "scenario '{}' has no {} recordings",
        scenario.name,
        a.split
    );
    let recs = pipeline::load_recordings(&scenario, &inputs, &ids, &bars)?;
    let pm = pipeline::prepared_map(&scenario, inputs.data.as_deref())?;
    bars.stage("dataset + evaluation", 1);
    let rows = pipeline::build_rows(&scenario, &pm, &recs)?;
    super::dataset::check_samples(&rows, &ids, &scenario, &recs, &pm)?;
    let mut ev = pipeline::evaluate(&model, &rows)?;
    if !a.no_timing {
        ev.timings = pipeline::time_inference(&pm, &model, &recs, &rows)?;
    }
    bars.finish();
    let title = format!(
        "{} ({} recordings {})",
        scenario.name,
        if a.ids.is_some() {
            "selected"
        } else {
            a.split.as_str()
        },
        ids.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(", ")
    );
    let files = pipeline::write_eval_dir(&a.out, &title, &ev)?;
    outln!("{title}, model {}\n", model_path.display())?;
    out!("{}", grit_sumo::eval::summary_table(&ev.evals))?;
    outln!()?;
    out!("{}", pipeline::accuracy_table(&ev.evals))?;
    for (l, t) in &ev.timings {
        outln!(
            "{l}: n {} mean {:.2} µs, p50 {:.2} µs, p99 {:.2} µs",
            t.n,
            t.mean * 1e6,
            t.p50 * 1e6,
            t.p99 * 1e6
        )?;
    }
    outln!("wrote {} files into {}", files.len(), a.out.display())?;
    Ok(())
}
