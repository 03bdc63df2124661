//! `grit dataset`: the GRIT dataset (one row per sample × reachable goal) of a scenario's
//! split part, as CSV. Also the progress bars shared by the pipeline commands.

use anyhow::Context;
use clap::Args;
use grit_sumo::pipeline::{self, Inputs, Part, Progress, SimOverrides};
use grit_sumo::scenario::Scenario;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;

/// Where the recordings come from (shared by `dataset`, `train`, `eval`).
#[derive(Debug, Args, Clone)]
pub struct SourceArgs {
    /// Scenario name (`sumo_nets/<name>/scenario.toml` or `scenarios/<name>.toml`).
    #[arg(long)]
    pub scenario: String,
    /// Real sites: your unpacked inD/rounD copy (recordings in DIR/data/, DIR/ or
    /// DIR/*/data/; the Lanelet2 map under the scenario file's names in `.`, `maps/`,
    /// `maps/lanelets/`, `lanelets/` or `maps/lanelet2/` of DIR, of the recordings' directory
    /// or of its parent, else found by file name up to 4 levels down).
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// SUMO scenarios: the recordings directory (one recording per seed; seeds missing there
    /// are simulated into it). Default: `out/recordings/<scenario>`.
    #[arg(long)]
    pub recordings: Option<PathBuf>,
    /// SUMO scenarios: simulated seconds of seeds simulated on demand (default: the
    /// scenario's duration).
    #[arg(long, value_parser = super::duration_arg)]
    pub duration: Option<f64>,
}

impl SourceArgs {
    /// The scenario and the inputs.
    pub fn resolve(&self) -> anyhow::Result<(Scenario, Inputs)> {
        let scenario = Scenario::by_name(&self.scenario)?;
        match (&scenario.source, &self.data, &self.recordings) {
            (grit_sumo::scenario::Source::Sumo(_), Some(_), _) => anyhow::bail!(
                "--data is for real-site scenarios (your inD/rounD copy); SUMO scenario '{}' \
                 reads and simulates its recordings in --recordings DIR",
                scenario.name
            ),
            (grit_sumo::scenario::Source::Real(_), _, Some(_)) => anyhow::bail!(
                "--recordings is for SUMO scenarios; real-site scenario '{}' reads its \
                 recordings from your inD/rounD copy, given with --data DIR",
                scenario.name
            ),
            _ => {}
        }
        Ok((
            scenario,
            Inputs {
                data: self.data.clone(),
                recordings: self.recordings.clone(),
                sim: SimOverrides {
                    duration: self.duration,
                },
            },
        ))
    }
}

/// `grit dataset`: build the dataset of a split part of a scenario and write it as CSV
/// (columns: the nine features, goal_type, agent_id, possible_goal, true_goal,
/// true_goal_type, frame_id, initial_frame_id, fraction_observed, episode).
#[derive(Debug, Args)]
pub struct DatasetArgs {
    /// Where the recordings come from.
    #[command(flatten)]
    pub source: SourceArgs,
    /// Which recordings: train, valid, test or all.
    #[arg(long, default_value = "all")]
    pub split: Part,
    /// Recording ids (seeds) to use instead of the split part's, e.g. `--ids 3,4`.
    #[arg(long, value_delimiter = ',', num_args = 1.., conflicts_with = "split", value_parser = super::recording_id_arg)]
    pub ids: Option<Vec<u32>>,
    /// Output CSV file (written atomically), with its provenance beside it in
    /// `<file>.meta.json` (scenario, recordings, SHA-256), which `grit train --train-csv`
    /// checks.
    #[arg(long)]
    pub out: PathBuf,
}

/// Refuses an empty dataset (nothing is written), with why
/// ([`grit_sumo::dataset::no_samples_problem`]).
pub fn check_samples(
    rows: &[grit_sumo::dataset::Row],
    ids: &[u32],
    scenario: &grit_sumo::scenario::Scenario,
    recs: &[grit_sumo::data::Recording],
    pm: &grit_sumo::map::PreparedMap,
) -> anyhow::Result<()> {
    match grit_sumo::dataset::no_samples_problem(rows, ids, scenario, recs, pm) {
        Some(m) => anyhow::bail!(m),
        None => Ok(()),
    }
}

/// Runs `grit dataset`.
pub fn run(a: DatasetArgs) -> anyhow::Result<()> {
    if let Some(ids) = &a.ids {
        super::check_distinct("--ids", ids, "each recording is used once")?;
    }
    let (scenario, inputs) = a.source.resolve()?;
    let ids = a.ids.clone().unwrap_or_else(|| a.split.ids(&scenario));
    anyhow::ensure!(
        !ids.is_empty(),
        "scenario '{}' has no {} recordings in its split",
        scenario.name,
        a.split
    );
    // Both outputs are checked before any recording is read or simulated.
    grit_sumo::util::check_file_targets(&[a.out.clone(), grit_sumo::dataset::meta_path(&a.out)])?;
    let bars = Bars::new();
    let recs = pipeline::load_recordings(&scenario, &inputs, &ids, &bars)?;
    let pm = pipeline::prepared_map(&scenario, inputs.data.as_deref())?;
    bars.stage("building the dataset", 1);
    let rows = pipeline::build_rows(&scenario, &pm, &recs)?;
    bars.finish();
    check_samples(&rows, &ids, &scenario, &recs, &pm)?;
    grit_sumo::dataset::write_csv_for(&a.out, &scenario, &ids, &rows)
        .with_context(|| format!("writing {}", a.out.display()))?;
    let trajectories: std::collections::BTreeSet<(u32, u32)> =
        rows.iter().map(|r| (r.episode, r.agent_id)).collect();
    outln!(
        "scenario {}: recordings {}: {} trajectories, {} rows -> {}",
        scenario.name,
        ids.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(","),
        trajectories.len(),
        rows.len(),
        a.out.display()
    )?;
    Ok(())
}

/// Progress bars on stderr (hidden when stderr is not a terminal or `CI` is set).
pub struct Bars {
    bar: Mutex<Option<ProgressBar>>,
    visible: bool,
}

impl Bars {
    /// Bars that draw when stderr is a terminal.
    pub fn new() -> Self {
        Bars {
            bar: Mutex::new(None),
            visible: std::io::stderr().is_terminal() && std::env::var_os("CI").is_none(),
        }
    }
}

impl Progress for Bars {
    fn stage(&self, name: &str, total: u64) {
        let bar = ProgressBar::new(total.max(1));
        if self.visible {
            bar.set_style(
                ProgressStyle::with_template("{prefix:<32} [{bar:30}] {percent:>3}% {msg} ({elapsed})")
                    .expect("valid template")
                    .progress_chars("=> "),
            );
        } else {
            bar.set_draw_target(ProgressDrawTarget::hidden());
        }
        bar.set_prefix(name.to_string());
        let mut g = self.bar.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(old) = g.take() {
            old.finish_and_clear();
        }
        *g = Some(bar);
    }
    fn set(&self, pos: u64) {
        if let Some(b) = &*self.bar.lock().unwrap_or_else(|p| p.into_inner()) {
            b.set_position(pos);
        }
    }
    fn message(&self, msg: &str) {
        if let Some(b) = &*self.bar.lock().unwrap_or_else(|p| p.into_inner()) {
            b.set_message(msg.to_string());
        }
    }
    fn finish(&self) {
        if let Some(b) = self.bar.lock().unwrap_or_else(|p| p.into_inner()).take() {
            b.finish_and_clear();
        }
    }
}
