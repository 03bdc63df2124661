//! The GRIT pipeline end to end: recordings → datasets → trained model → evaluation → report,
//! the library side of `grit dataset`, `grit train`, `grit eval` and `grit demo`.
//!
//! | step | function |
//! |---|---|
//! | the scenario's lane map (SUMO net, or the Lanelet2 map of the user's inD/rounD copy) | [`prepared_map`] |
//! | recordings of a split part (simulated and cached for SUMO scenarios, read for real sites) | [`load_recordings`] |
//! | dataset rows | [`build_rows`] (= [`crate::dataset::build_dataset`]), or from a CSV checked against the scenario: [`crate::dataset::read_csv_for`] |
//! | grid search over α × ccp_alpha on the validation split, model | [`train`], [`grid_table`] |
//! | evaluation of GRIT and GRIT-no-DT on the test split, inference timing | [`evaluate`], [`time_inference`], [`write_eval_dir`] |
//! | the whole demo with a report directory | [`run_demo`] (extra steps: [`DemoStep`]) |
//!
//! # Where recordings come from
//! - **SUMO scenarios**: one recording per seed (seed = recording id, see
//!   [`crate::simulate`]), kept in a recordings directory (default
//!   [`default_recordings_dir`]: `out/recordings/<scenario>/` under the current directory).
//!   A seed whose files are missing is simulated (with the scenario's demand and duration
//!   unless overridden, [`SimOverrides`]) and written there with a `<id>_simulation.json`
//!   stamp (the [`SimulateParams`] and the net's SHA-256). A cached recording whose stamp
//!   differs from what is asked for is simulated again; recordings without a stamp (copied in
//!   by the user) are used as they are. Recordings are always read back from the files, so a
//!   fresh simulation and a cached one give identical datasets.
//! - **Real sites** read the user's inD/rounD copy (`--data DIR`, see
//!   [`crate::scenario::real`]); the map is the site's Lanelet2 file projected with the
//!   scenario's origin.
//!
//! Every step is deterministic: the same inputs give byte-identical CSV, model and tables
//! (timings aside). `grit demo` with its defaults trains on the scenario's own split and so
//! writes the same model bytes as the committed `models/t_junction.json`.
//!
//! # Commands
//! ```text
//! grit demo                                        # t_junction: simulate, datasets, train, eval, out/demo/report.md
//! grit dataset --scenario t_junction --split train --out train.csv
//! grit train   --scenario t_junction               # grid search, writes models/t_junction.json
//! grit eval    --scenario t_junction --out out/eval/t_junction
//! grit dataset --scenario heckstrasse --data ~/inD-dataset-v1.0 --split test --out heck_test.csv
//! ```
//!
//! # Extending the demo
//! [`run_demo`] takes extra [`DemoStep`]s, run after the evaluation with a [`DemoContext`]
//! (scenario, map, trained model, test recordings and rows, evaluation, report directory);
//! each returns a Markdown section for `report.md` and a line for the printed summary. This is
//! where an online-scoring step (GRIT in a live SUMO run) and a verification step with one
//! explained prediction plug in.

use crate::data::{self, Recording};
use crate::dataset::{self, Row};
use crate::eval::{self, MethodEval, TimingStats};
use crate::features::{FeatureExtractor, FrameView};
use crate::infer::{self, Candidate, Method, Recogniser};
use crate::map::PreparedMap;
use crate::scenario::{synthetic, Scenario, ScenarioError, Source};
use crate::select::GridResult;
use crate::simulate::{simulate_scenario, SimulateParams, SimulateSummary};
use crate::tree::{self, FeatureOrder, GritModel, HyperParams, TreeError};
use crate::Error;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Default Laplace α values of the grid search.
pub const DEFAULT_ALPHAS: [f64; 4] = [0.1, 0.5, 1.0, 2.0];
/// Default ccp_alpha values of the grid search (scikit-learn's meaning).
pub const DEFAULT_CCP_ALPHAS: [f64; 5] = [0.0, 0.0003, 0.001, 0.003, 0.01];
/// Method names in tables and plots.
pub const GRIT: &str = "GRIT";
/// The baseline's name.
pub const GRIT_NO_DT: &str = "GRIT-no-DT";
/// The default scenario of `grit demo`.
pub const DEMO_SCENARIO: &str = "t_junction";

/// An error of the pipeline's own checks: where recordings come from, the split, the demo's
/// seeds, and the consistency of inference timing with the dataset rows. (Errors of the stages
/// it calls keep their own types.)
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PipelineError {
    /// A real inD/rounD site was given without the user's copy of the dataset.
    #[error(
        "scenario '{scenario}' is a real {dataset} site: pass --data DIR, your unpacked copy of the \
         dataset (recordings {recordings} as NN_tracks.csv, NN_tracksMeta.csv, NN_recordingMeta.csv \
         in DIR/data/, and the site's Lanelet2 map, one of {maps})"
    )]
    NeedsData {
        /// The scenario.
        scenario: String,
        /// The dataset's name (inD, rounD).
        dataset: String,
        /// The site's recording ids, comma-separated.
        recordings: String,
        /// The site's map files, comma-separated.
        maps: String,
    },
    /// A recordings directory holds a recording simulated for another scenario.
    #[error(
        "{}: recording {id:02} in {} was simulated for scenario '{other}', not '{scenario}'; \
         give '{scenario}' its own recordings directory (--recordings)",
        stamp.display(),
        dir.display()
    )]
    OtherScenario {
        /// The recording's stamp file.
        stamp: PathBuf,
        /// The recording id.
        id: u32,
        /// The recordings directory.
        dir: PathBuf,
        /// The scenario asked for.
        scenario: String,
        /// The scenario the recording was simulated for.
        other: String,
    },
    /// A (re-)simulated recording could not be written.
    #[error(
        "writing recording {id:02} of scenario '{scenario}' into {} (simulated because {why}): {source}",
        dir.display()
    )]
    WriteRecording {
        /// The recording id.
        id: u32,
        /// The scenario.
        scenario: String,
        /// The recordings directory.
        dir: PathBuf,
        /// Why it was simulated (missing, other parameters, another net, ...).
        why: String,
        /// The writer's error (the file and the OS's reason).
        #[source]
        source: Box<Error>,
    },
    /// A split part with no recording.
    #[error("scenario '{scenario}' has no {part} recordings in its split")]
    EmptyPart {
        /// The scenario.
        scenario: String,
        /// The part.
        part: Part,
    },
    /// The demo was asked to run on a real site.
    #[error("the demo simulates its recordings; '{scenario}' is a real site (use grit train / grit eval with --data)")]
    DemoRealSite {
        /// The scenario.
        scenario: String,
    },
    /// The demo's seeds (train, valid, test) are not a usable split.
    #[error("demo seeds: {0}")]
    DemoSeeds(String),
    /// Inference timing found the recordings and the dataset rows inconsistent.
    #[error("timing: {0}")]
    Timing(String),
}

/// A part of a scenario's recording split.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    /// `split.train`.
    Train,
    /// `split.valid`.
    Valid,
    /// `split.test`.
    Test,
    /// Every recording of the split (train, valid, test).
    All,
}

impl Part {
    /// `train`, `valid`, `test` or `all`.
    pub fn as_str(self) -> &'static str {
        match self {
            Part::Train => "train",
            Part::Valid => "valid",
            Part::Test => "test",
            Part::All => "all",
        }
    }

    /// The recording ids (SUMO seeds or real recording ids) of this part, in split order.
    pub fn ids(self, scenario: &Scenario) -> Vec<u32> {
        let s = &scenario.split;
        match self {
            Part::Train => s.train.clone(),
            Part::Valid => s.valid.clone(),
            Part::Test => s.test.clone(),
            Part::All => s.train.iter().chain(&s.valid).chain(&s.test).copied().collect(),
        }
    }
}

impl std::fmt::Display for Part {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Part {
    // `Err = String`: a parse message that clap shows as-is and library callers wrap.
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "train" => Ok(Part::Train),
            "valid" | "validation" => Ok(Part::Valid),
            "test" => Ok(Part::Test),
            "all" => Ok(Part::All),
            _ => Err(format!(
                "unknown split part '{s}' (expected train, valid, test or all)"
            )),
        }
    }
}

/// Progress reporting of long steps (the CLI draws bars; [`NoProgress`] draws nothing).
pub trait Progress: Sync {
    /// A new stage with `total` units of work (e.g. seconds to simulate, trajectories).
    fn stage(&self, name: &str, total: u64);
    /// Sets the position within the current stage.
    fn set(&self, pos: u64);
    /// A short message next to the bar.
    fn message(&self, msg: &str);
    /// Ends the current stage.
    fn finish(&self);
}

/// A [`Progress`] that reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn stage(&self, _: &str, _: u64) {}
    fn set(&self, _: u64) {}
    fn message(&self, _: &str) {}
    fn finish(&self) {}
}

/// Where a step finds its recordings.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Inputs {
    /// The user's inD/rounD copy (real sites; `--data DIR`).
    pub data: Option<PathBuf>,
    /// The directory of a SUMO scenario's recordings (`--recordings DIR`); default
    /// [`default_recordings_dir`].
    pub recordings: Option<PathBuf>,
    /// Simulation settings for seeds that must be simulated.
    pub sim: SimOverrides,
}

/// Overrides of the scenario's simulation settings for recordings simulated on demand.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SimOverrides {
    /// Simulated seconds per recording (default: the scenario's `[source.sim] duration`).
    pub duration: Option<f64>,
}

/// The default directory of a SUMO scenario's simulated recordings:
/// `out/recordings/<scenario>` relative to the current directory.
pub fn default_recordings_dir(scenario: &Scenario) -> PathBuf {
    Path::new("out").join("recordings").join(&scenario.name)
}

/// Loads the scenario's lane map and prepares it with the scenario's goals: the SUMO net of a
/// SUMO scenario, or for a real site the Lanelet2 map found in the user's dataset copy `data`
/// (required) projected with the scenario's origin.
pub fn prepared_map(scenario: &Scenario, data: Option<&Path>) -> Result<PreparedMap, Error> {
    let map = match &scenario.source {
        Source::Sumo(_) => crate::map::load_sumo_net(&synthetic::net_path(scenario)?)?,
        Source::Real(r) => {
            let data = require_data(scenario, data)?;
            let path = r.map_path(data)?;
            crate::map::load_lanelet2(&path, [r.origin.lat, r.origin.lon])?
        }
    };
    Ok(PreparedMap::new(map, &scenario.goals)?)
}

fn require_data<'a>(scenario: &Scenario, data: Option<&'a Path>) -> Result<&'a Path, Error> {
    let r = scenario.real().expect("called for real sites only");
    data.ok_or_else(|| {
        PipelineError::NeedsData {
            scenario: scenario.name.clone(),
            dataset: r.dataset_name().to_string(),
            recordings: r.ids_text(),
            maps: r.map_names_text(),
        }
        .into()
    })
}

/// The stamp written next to a simulated recording (`<id>_simulation.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationStamp {
    /// The scenario's name.
    pub scenario: String,
    /// SHA-256 of the scenario's net file.
    pub net_sha256: String,
    /// The parameters simulated with.
    pub params: SimulateParams,
    /// What happened in the run.
    pub summary: SimulateSummary,
}

/// The stamp file of recording `id` in `dir`.
pub fn stamp_path(dir: &Path, id: u32) -> PathBuf {
    dir.join(format!("{id:02}_simulation.json"))
}

fn net_sha(scenario: &Scenario) -> Result<String, Error> {
    let net = synthetic::net_path(scenario)?;
    let bytes = std::fs::read(&net).map_err(|e| Error::Io {
        path: net.clone(),
        source: e,
    })?;
    Ok(crate::util::sha256_hex(&bytes))
}

/// Why a recording is simulated when it is not there ([`needs_simulation`]).
const MISSING: &str = "it is missing";

/// Why recording `id` must be (re-)simulated into `dir`, if it must: its files are missing, or
/// its stamp records other parameters or another net. A recording whose stamp names another
/// scenario is refused, not replaced: the directory belongs to that scenario's runs.
fn needs_simulation(
    dir: &Path,
    id: u32,
    scenario: &str,
    params: &SimulateParams,
    net: &str,
) -> Result<Option<&'static str>, Error> {
    let tracks = dir.join(&data::ind::file_names(id)[0]);
    if !tracks.is_file() {
        return Ok(Some(MISSING));
    }
    let stamp = stamp_path(dir, id);
    if !stamp.is_file() {
        return Ok(None); // the user's own recording
    }
    match std::fs::read_to_string(&stamp)
        .ok()
        .and_then(|t| serde_json::from_str::<SimulationStamp>(&t).ok())
    {
        Some(s) if s.scenario != scenario => Err(PipelineError::OtherScenario {
            stamp: stamp.clone(),
            id,
            dir: dir.to_path_buf(),
            scenario: scenario.to_string(),
            other: s.scenario,
        }
        .into()),
        Some(s) if s.net_sha256 != net => Ok(Some("it was simulated on another version of the net")),
        Some(s) if s.params != *params => Ok(Some(
            "it was simulated with other parameters (duration, demand or settings)",
        )),
        Some(_) => Ok(None),
        None => Ok(Some("its simulation stamp does not read")),
    }
}

/// Simulates the seeds among `ids` whose recordings are missing or stale in `dir` (see the
/// module docs), writing recordings and stamps. Returns the summaries of the runs made.
/// Simulations run one after the other in this process (libsumo allows one per process;
/// [`crate::sumo::test_lock`] is held during each run).
pub fn ensure_simulated(
    scenario: &Scenario,
    dir: &Path,
    ids: &[u32],
    sim: &SimOverrides,
    progress: &dyn Progress,
) -> Result<Vec<SimulateSummary>, Error> {
    let net = net_sha(scenario)?;
    // Checked even when every recording is cached (one of an older build may have been
    // simulated at such a duration): what follows takes the duration as simulated.
    if let Some(d) = sim.duration {
        synthetic::check_run_duration(scenario, d)?;
    }
    let mut todo = Vec::new();
    for &id in ids {
        let mut params = SimulateParams::for_scenario(scenario, u64::from(id))?;
        if let Some(d) = sim.duration {
            params.duration = d;
        }
        if let Some(why) = needs_simulation(dir, id, &scenario.name, &params, &net)? {
            // Replacing files the user may have meant to keep is said, not done silently.
            if why != MISSING {
                tracing::warn!(
                    "re-simulating recording {id:02} of scenario '{}' in {}: {why}; its files there are replaced",
                    scenario.name,
                    dir.display()
                );
            }
            todo.push((params, why));
        }
    }
    if todo.is_empty() {
        return Ok(Vec::new());
    }
    let total: f64 = todo.iter().map(|(p, _)| p.duration).sum();
    progress.stage(
        &format!("simulating {} ({} seeds)", scenario.name, todo.len()),
        total.ceil() as u64,
    );
    let mut done = 0.0;
    let mut out = Vec::new();
    for (params, why) in todo {
        let (rec, summary) = {
            let _guard = crate::sumo::test_lock();
            progress.message(&format!("seed {}", params.seed));
            simulate_scenario(scenario, &params, |t, _| progress.set((done + t) as u64))?
        };
        done += params.duration;
        let id = rec.meta.id;
        // The directory may be the user's (read-only, say): the error says what was being done.
        let writing = |e: Error| -> Error {
            PipelineError::WriteRecording {
                id,
                scenario: scenario.name.clone(),
                dir: dir.to_path_buf(),
                why: why.to_string(),
                source: Box::new(e),
            }
            .into()
        };
        data::write_recording(dir, &rec).map_err(|e| writing(e.into()))?;
        let stamp = SimulationStamp {
            scenario: scenario.name.clone(),
            net_sha256: net.clone(),
            params,
            summary: summary.clone(),
        };
        let json = serde_json::to_string_pretty(&stamp).expect("plain data serialises") + "\n";
        crate::util::write_bytes_atomic(&stamp_path(dir, id), json.as_bytes())
            .map_err(|e| writing(e.into()))?;
        out.push(summary);
    }
    progress.finish();
    Ok(out)
}

/// The recordings `ids` of a scenario: for a SUMO scenario from the recordings directory
/// (simulating missing or stale seeds first, [`ensure_simulated`]); for a real site from the
/// user's dataset copy (`inputs.data`, required), checking each recording's location.
pub fn load_recordings(
    scenario: &Scenario,
    inputs: &Inputs,
    ids: &[u32],
    progress: &dyn Progress,
) -> Result<Vec<Recording>, Error> {
    match &scenario.source {
        Source::Sumo(_) => {
            let dir = inputs
                .recordings
                .clone()
                .unwrap_or_else(|| default_recordings_dir(scenario));
            ensure_simulated(scenario, &dir, ids, &inputs.sim, progress)?;
            ids.iter()
                .map(|&id| data::read_recording(&dir, id).map_err(Error::from))
                .collect()
        }
        Source::Real(r) => {
            let data = require_data(scenario, inputs.data.as_deref())?;
            // Check the layout once, up front, for a clear message.
            r.recording_dir(data)?;
            progress.stage(&format!("reading {} recordings", scenario.name), ids.len() as u64);
            let mut out = Vec::new();
            for (k, &id) in ids.iter().enumerate() {
                progress.message(&format!("recording {id:02}"));
                out.push(r.load_recording(data, id)?);
                progress.set(k as u64 + 1);
            }
            progress.finish();
            Ok(out)
        }
    }
}

/// Dataset rows of recordings (parallel over trajectories, deterministic order; see
/// [`crate::dataset`]).
pub fn build_rows(
    scenario: &Scenario,
    pm: &PreparedMap,
    recordings: &[Recording],
) -> Result<Vec<Row>, Error> {
    Ok(dataset::build_dataset(scenario, pm, recordings)?)
}

/// Loads the recordings of `part` and builds their dataset rows.
pub fn dataset_of_part(
    scenario: &Scenario,
    pm: &PreparedMap,
    inputs: &Inputs,
    part: Part,
    progress: &dyn Progress,
) -> Result<Vec<Row>, Error> {
    let ids = part.ids(scenario);
    if ids.is_empty() {
        return Err(PipelineError::EmptyPart {
            scenario: scenario.name.clone(),
            part,
        }
        .into());
    }
    let recs = load_recordings(scenario, inputs, &ids, progress)?;
    build_rows(scenario, pm, &recs)
}

/// Options of [`train`].
#[derive(Debug, Clone, PartialEq)]
pub struct TrainOptions {
    /// Laplace α values of the grid.
    pub alphas: Vec<f64>,
    /// ccp_alpha values of the grid.
    pub ccp_alphas: Vec<f64>,
    /// Depth and leaf size ([`tree::default_hyper`]: depth 7, 1 sample per leaf).
    pub base: HyperParams,
    /// Feature order at exact split ties.
    pub order: FeatureOrder,
}

impl Default for TrainOptions {
    fn default() -> Self {
        TrainOptions {
            alphas: DEFAULT_ALPHAS.to_vec(),
            ccp_alphas: DEFAULT_CCP_ALPHAS.to_vec(),
            base: tree::default_hyper(),
            order: FeatureOrder::Deterministic,
        }
    }
}

impl TrainOptions {
    /// The default options with the scenario's own grid where it gives one
    /// ([`Scenario::training`]: the real sites give the reference's α = 1 and ccp_alpha).
    pub fn for_scenario(scenario: &Scenario) -> Self {
        let mut o = TrainOptions::default();
        if let Some(t) = &scenario.training {
            if let Some(a) = &t.alphas {
                o.alphas = a.clone();
            }
            if let Some(c) = &t.ccp_alphas {
                o.ccp_alphas = c.clone();
            }
        }
        o
    }
}

/// Trains the scenario's model: grid search over α × ccp_alpha, trained on `train_rows`,
/// chosen by validation accuracy on `valid_rows` ([`crate::select::grid_search`]).
///
/// Rows whose goals or goal types are not the scenario's are rejected
/// ([`dataset::check_rows`]); rows from a dataset CSV are best read with
/// [`dataset::read_csv_for`], which names the file and line of such a row.
pub fn train(
    scenario: &Scenario,
    train_rows: &[Row],
    valid_rows: &[Row],
    opts: &TrainOptions,
) -> Result<GridResult, Error> {
    if train_rows.is_empty() {
        return Err(TreeError::Data(format!("scenario '{}': no training rows", scenario.name)).into());
    }
    dataset::check_rows(scenario, train_rows, "training")?;
    dataset::check_rows(scenario, valid_rows, "validation")?;
    let grid = crate::select::grid_search(
        &scenario.name,
        &scenario.goals,
        train_rows,
        valid_rows,
        &opts.alphas,
        &opts.ccp_alphas,
        opts.base,
        opts.order,
    )?;
    // A configured pair without a training row gets GRIT's constant tree: legitimate, but
    // in a dataset of the scenario it means the goal (or type) never occurs, which a user
    // should hear of (a dataset of a few rows, or of another scenario).
    let empty: Vec<String> = grid
        .model
        .trees
        .iter()
        .filter(|t| t.tree.nodes.first().is_some_and(|n| n.n_samples == 0))
        .map(|t| {
            let label = format!("G{}", t.goal);
            match scenario.goals.get(t.goal).map(|g| g.name.as_str()) {
                Some(name) if name != label => format!("{label} ({name}) {}", t.goal_type),
                _ => format!("{label} {}", t.goal_type),
            }
        })
        .collect();
    if !empty.is_empty() {
        tracing::warn!(
            "scenario '{}': no training row for {} of {} (goal, type) pairs: {}; their trees are \
             GRIT's constant 0.5 and their priors come from alpha alone",
            scenario.name,
            empty.len(),
            grid.model.trees.len(),
            empty.join(", ")
        );
    }
    Ok(grid)
}

/// The grid of a search as a text table: α, ccp_alpha, validation accuracy, mean true-goal
/// probability, node count; the chosen point marked with `*`.
pub fn grid_table(g: &GridResult) -> String {
    // The α and ccp_alpha columns as wide as their longest value (a reference ccp_alpha such
    // as 0.0012742749857031336 has 21 characters).
    let nums: Vec<(String, String)> = g
        .table
        .iter()
        .map(|p| {
            (
                crate::util::short_num(p.alpha),
                crate::util::short_num(p.ccp_alpha),
            )
        })
        .collect();
    let wa = nums.iter().map(|n| n.0.len()).chain([8]).max().unwrap_or(8);
    let wc = nums.iter().map(|n| n.1.len()).chain([10]).max().unwrap_or(10);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:>wa$}  {:>wc$}  {:>9}  {:>14}  {:>6}",
        "alpha", "ccp_alpha", "val. acc", "true-goal prob", "nodes"
    );
    for (p, (a, c)) in g.table.iter().zip(&nums) {
        let chosen = p.alpha == g.best.alpha && p.ccp_alpha == g.best.ccp_alpha;
        let _ = writeln!(
            s,
            "{a:>wa$}  {c:>wc$}  {:>9.4}  {:>14.4}  {:>6}{}",
            p.accuracy,
            p.true_goal_prob,
            p.n_nodes,
            if chosen { " *" } else { "" }
        );
    }
    s
}

/// Writes the grid of a search as CSV (`alpha,ccp_alpha,accuracy,true_goal_prob,n_nodes,chosen`),
/// atomically.
pub fn write_grid_csv(path: &Path, g: &GridResult) -> Result<(), Error> {
    crate::util::write_atomic(path, |w| {
        writeln!(w, "alpha,ccp_alpha,accuracy,true_goal_prob,n_nodes,chosen")?;
        for p in &g.table {
            let chosen = p.alpha == g.best.alpha && p.ccp_alpha == g.best.ccp_alpha;
            writeln!(
                w,
                "{},{},{},{},{},{}",
                crate::util::short_num(p.alpha),
                crate::util::short_num(p.ccp_alpha),
                p.accuracy,
                p.true_goal_prob,
                p.n_nodes,
                chosen
            )?;
        }
        Ok(())
    })?;
    Ok(())
}

/// Checks that a model fits a scenario: trained for it (same name), and every tree and prior
/// names a goal of the scenario with a goal type the scenario allows for it. Feature names
/// and schema are checked by [`GritModel::load`].
pub fn check_model(model: &GritModel, scenario: &Scenario, path: &Path) -> Result<(), Error> {
    let bad = |message: String| -> Error {
        TreeError::Model {
            path: path.to_path_buf(),
            message,
        }
        .into()
    };
    if model.scenario != scenario.name {
        return Err(bad(format!(
            "the model was trained for scenario '{}', not '{}'",
            model.scenario, scenario.name
        )));
    }
    let pairs = model
        .trees
        .iter()
        .map(|t| (t.goal, t.goal_type))
        .chain(model.priors.iter().map(|p| (p.goal, p.goal_type)));
    for (g, t) in pairs {
        match scenario.goals.get(g) {
            None => {
                return Err(bad(format!(
                    "the model has goal {g}, but scenario '{}' has {} goals",
                    scenario.name,
                    scenario.goals.len()
                )))
            }
            Some(goal) if !goal.types.contains(&t) => {
                return Err(bad(format!(
                    "the model has goal {} ({}) of type {t}, which scenario '{}' does not allow",
                    g, goal.name, scenario.name
                )))
            }
            Some(_) => {}
        }
    }
    Ok(())
}

/// Loads a model file ([`GritModel::load`]: schema and feature names) and checks it against
/// the scenario ([`check_model`]).
pub fn load_model(path: &Path, scenario: &Scenario) -> Result<GritModel, Error> {
    let model = GritModel::load(path)?;
    check_model(&model, scenario, path)?;
    Ok(model)
}

/// The default model file of a scenario: `models/<name>.json` in the data directory
/// ([`crate::embedded::data_dir`]: the repository when run from it).
pub fn default_model_path(scenario: &Scenario) -> PathBuf {
    crate::embedded::data_path(Path::new("models").join(format!("{}.json", scenario.name)))
}

/// Why the model at `path` cannot be read, when it is not a file: a given model that does
/// not exist (or is a directory), or, with `given` false, a scenario without a default model
/// (`scenario 'NAME' has no model: its default PATH does not exist`; the caller adds how to
/// give one, which depends on where the model would come from). `None` when `path` is a file.
pub fn missing_model(scenario: &Scenario, path: &Path, given: bool) -> Option<String> {
    if path.is_file() {
        return None;
    }
    let why = crate::util::why_not_a_file(path);
    Some(if given {
        format!("model file {} {why}", path.display())
    } else {
        format!(
            "scenario '{}' has no model: its default {} {why}",
            scenario.name,
            path.display()
        )
    })
}

/// How to train a model for a scenario known by name, for messages: `grit train --scenario
/// NAME [--data DIR] --out M.json`.
pub fn train_command(scenario: &Scenario) -> String {
    let data = match scenario.source {
        crate::scenario::Source::Real(_) => " --data DIR",
        crate::scenario::Source::Sumo(_) => "",
    };
    format!("grit train --scenario {}{data} --out M.json", scenario.name)
}

/// Converts the posteriors of [`Recogniser::batch`] to the samples [`crate::eval`] takes.
pub fn to_eval_samples(posts: &[infer::SamplePosterior]) -> Vec<eval::SamplePosterior> {
    posts
        .iter()
        .map(|p| eval::SamplePosterior {
            episode: p.episode,
            agent_id: p.agent_id,
            frame_id: p.frame_id,
            fraction_observed: p.fraction_observed,
            true_goal: p.true_goal,
            true_goal_type: p.true_goal_type,
            goals: p.posterior.goals.clone(),
            goal_types: p.posterior.goal_types.clone(),
            probs: p.posterior.probs.clone(),
        })
        .collect()
}

/// The evaluation of a model on test rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// GRIT, then GRIT-no-DT.
    pub evals: Vec<MethodEval>,
    /// Per method, the posterior of every sample (same order as `evals`).
    pub samples: Vec<Vec<eval::SamplePosterior>>,
    /// Inference time per vehicle (see [`time_inference`]); empty when not measured.
    pub timings: Vec<(String, TimingStats)>,
}

impl Evaluation {
    /// The bin-averaged accuracy ("averaged over fractions") of each method.
    pub fn mean_accuracy(&self) -> Vec<(String, f64)> {
        self.evals
            .iter()
            .map(|e| (e.method.clone(), e.bin_average(|m| m.accuracy)))
            .collect()
    }
}

/// Evaluates GRIT and GRIT-no-DT on dataset rows (timings are left empty).
pub fn evaluate(model: &GritModel, rows: &[Row]) -> Result<Evaluation, Error> {
    let rec = Recogniser::new(model);
    let mut evals = Vec::new();
    let mut samples = Vec::new();
    for (name, method) in [(GRIT, Method::Grit), (GRIT_NO_DT, Method::NoDt)] {
        let s = to_eval_samples(&rec.batch(rows, method)?);
        evals.push(eval::evaluate(name, &s)?);
        samples.push(s);
    }
    Ok(Evaluation {
        evals,
        samples,
        timings: Vec::new(),
    })
}

/// Inference time per vehicle on the samples of `rows`, recomputed from the recordings: for
/// each sample (vehicle at a frame), the time to compute the features of every reachable goal
/// ([`FeatureExtractor::features_all`]) and the posterior over them. The frame's view of the
/// other road users is built once per frame and shared by all vehicles, so it is not counted.
/// Returns `GRIT features + posterior`, `GRIT posterior only` and `GRIT-no-DT posterior only`,
/// in seconds. Fails when a sample's recomputed features differ from its rows'.
pub fn time_inference(
    pm: &PreparedMap,
    model: &GritModel,
    recordings: &[Recording],
    rows: &[Row],
) -> Result<Vec<(String, TimingStats)>, Error> {
    let by_id: BTreeMap<u32, &Recording> = recordings.iter().map(|r| (r.meta.id, r)).collect();
    let rec = Recogniser::new(model);
    let fx = FeatureExtractor::new(pm);
    let groups = infer::group_samples(rows);
    // Group the samples by (episode, frame) so that each frame's view is built once.
    let mut by_frame: BTreeMap<(u32, u32), Vec<&Vec<usize>>> = BTreeMap::new();
    for g in &groups {
        let r = &rows[g[0]];
        by_frame.entry((r.episode, r.frame_id)).or_default().push(g);
    }
    let mut full = Vec::with_capacity(groups.len());
    let mut post_only = Vec::with_capacity(groups.len());
    let mut nodt_only = Vec::with_capacity(groups.len());
    let mut cands: Vec<Candidate> = Vec::new();
    for ((episode, frame), gs) in by_frame {
        let recording = by_id
            .get(&episode)
            .ok_or_else(|| PipelineError::Timing(format!("recording {episode} was not loaded")))?;
        let view = FrameView::from_recording(pm, recording, frame);
        for g in gs {
            let r0 = &rows[g[0]];
            let track = recording.track(r0.agent_id).ok_or_else(|| {
                PipelineError::Timing(format!("recording {episode} has no track {}", r0.agent_id))
            })?;
            let (Some(state), Some(first)) = (track.at(frame), track.states.first()) else {
                return Err(PipelineError::Timing(format!(
                    "track {} of recording {episode} has no state at frame {frame}",
                    r0.agent_id
                ))
                .into());
            };
            let t0 = Instant::now();
            let feats = fx.features_all(track.id, state, first, &view);
            cands.clear();
            cands.extend(feats.iter().map(|f| Candidate {
                goal: f.goal.goal,
                goal_type: f.goal.goal_type,
                features: f.features,
            }));
            let post = rec.posterior(&cands, Method::Grit)?;
            let dt = t0.elapsed().as_secs_f64();
            std::hint::black_box(&post);
            let same = cands.len() == g.len()
                && g.iter().zip(&cands).all(|(&i, c)| {
                    rows[i].possible_goal == c.goal
                        && rows[i]
                            .features
                            .iter()
                            .zip(&c.features)
                            .all(|(a, b)| a.to_bits() == b.to_bits())
                });
            if !same {
                return Err(PipelineError::Timing(format!(
                    "recomputed features of episode {episode} agent {} frame {frame} differ from the dataset rows",
                    r0.agent_id
                ))
                .into());
            }
            full.push(dt);
            let t1 = Instant::now();
            std::hint::black_box(rec.posterior(&cands, Method::Grit)?);
            post_only.push(t1.elapsed().as_secs_f64());
            let t2 = Instant::now();
            std::hint::black_box(rec.posterior(&cands, Method::NoDt)?);
            nodt_only.push(t2.elapsed().as_secs_f64());
        }
    }
    let mut out = Vec::new();
    for (label, v) in [
        ("GRIT features + posterior", full),
        ("GRIT posterior only", post_only),
        ("GRIT-no-DT posterior only", nodt_only),
    ] {
        if let Some(t) = eval::timing_stats(&v) {
            out.push((label.to_string(), t));
        }
    }
    Ok(out)
}

/// Writes an evaluation into `dir`: [`eval::write_evaluation`]'s tables and plots, and the
/// per-sample predictions of each method (`predictions_grit.csv`, `predictions_grit_no_dt.csv`).
/// Returns the paths written (for an [`evaluate`] result, [`eval_dir_files`]).
pub fn write_eval_dir(dir: &Path, title: &str, ev: &Evaluation) -> Result<Vec<PathBuf>, Error> {
    let mut paths = eval::write_evaluation(dir, title, &ev.evals, &ev.timings)?;
    for (e, s) in ev.evals.iter().zip(&ev.samples) {
        let p = dir.join(predictions_file_name(&e.method));
        eval::write_predictions_csv(&p, s)?;
        paths.push(p);
    }
    Ok(paths)
}

/// The per-sample predictions file of a method in an evaluation directory:
/// `predictions_<method>.csv`, lower case with `_` for `-` (`predictions_grit_no_dt.csv`).
fn predictions_file_name(method: &str) -> String {
    format!(
        "predictions_{}.csv",
        method.to_ascii_lowercase().replace('-', "_")
    )
}

/// The files [`write_eval_dir`] writes into `dir` for an [`evaluate`] result (GRIT and
/// GRIT-no-DT), in the order it writes them; `timing`: with inference timings
/// ([`time_inference`]). A command checks them ([`crate::util::check_file_targets`]) before
/// it does any work, so that a name it cannot write leaves `dir` as it was.
pub fn eval_dir_files(dir: &Path, timing: bool) -> Vec<PathBuf> {
    let mut paths = eval::evaluation_files(dir, timing);
    paths.extend([GRIT, GRIT_NO_DT].map(|m| dir.join(predictions_file_name(m))));
    paths
}

/// Per-method accuracy by fraction observed (11 values) and bin average, as a compact table
/// for notes: one line per method.
pub fn accuracy_table(evals: &[MethodEval]) -> String {
    let mut s = String::new();
    let _ = write!(s, "{:<11}", "method");
    for k in 0..eval::NUM_BINS {
        let _ = write!(s, " {:>5.1}", eval::bin_fraction(k));
    }
    let _ = writeln!(s, "  {:>6}", "mean");
    for e in evals {
        let _ = write!(s, "{:<11}", e.method);
        for m in &e.bins {
            if m.n == 0 {
                let _ = write!(s, " {:>5}", "-");
            } else {
                let _ = write!(s, " {:>5.3}", m.accuracy.mean);
            }
        }
        let _ = writeln!(s, "  {:>6.3}", e.bin_average(|m| m.accuracy));
    }
    s
}

/// Whether GRIT's accuracy rises with the fraction observed: the mean over the last three
/// bins with samples exceeds the mean over the first three.
pub fn rises_with_fraction(e: &MethodEval) -> bool {
    let v: Vec<f64> = e
        .bins
        .iter()
        .filter(|m| m.n > 0)
        .map(|m| m.accuracy.mean)
        .collect();
    if v.len() < 6 {
        return false;
    }
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    mean(&v[v.len() - 3..]) > mean(&v[..3])
}

/// Options of [`run_demo`].
#[derive(Debug, Clone, PartialEq)]
pub struct DemoOptions {
    /// Report directory.
    pub out: PathBuf,
    /// Scenario name ([`DEMO_SCENARIO`] by default).
    pub scenario: String,
    /// Training seeds (default: the scenario's `split.train`).
    pub train_seeds: Option<Vec<u32>>,
    /// Validation seeds (default: `split.valid`).
    pub valid_seeds: Option<Vec<u32>>,
    /// Test seeds (default: `split.test`).
    pub test_seeds: Option<Vec<u32>>,
    /// Simulated seconds per seed (default: the scenario's `[source.sim] duration`).
    pub duration: Option<f64>,
    /// The grid search.
    pub train: TrainOptions,
}

impl Default for DemoOptions {
    fn default() -> Self {
        DemoOptions {
            out: PathBuf::from("out/demo"),
            scenario: DEMO_SCENARIO.to_string(),
            train_seeds: None,
            valid_seeds: None,
            test_seeds: None,
            duration: None,
            train: TrainOptions::default(),
        }
    }
}

/// What the demo has built, handed to each [`DemoStep`].
#[derive(Debug)]
pub struct DemoContext<'a> {
    /// The scenario.
    pub scenario: &'a Scenario,
    /// Its prepared map.
    pub map: &'a PreparedMap,
    /// The trained model.
    pub model: &'a GritModel,
    /// The test recordings.
    pub test_recordings: &'a [Recording],
    /// The test rows.
    pub test_rows: &'a [Row],
    /// The evaluation.
    pub evaluation: &'a Evaluation,
    /// The report directory (a step may write its own files into it).
    pub out: &'a Path,
    /// The recordings directory (all seeds; SUMO files of the run).
    pub recordings_dir: &'a Path,
}

/// An extra step of the demo (online scoring in a live simulation, verification, an explained
/// prediction, ...): runs after the evaluation and returns a Markdown section for `report.md`
/// and a one-line summary for the terminal.
pub trait DemoStep {
    /// The step's name (progress and report heading).
    fn name(&self) -> &str;
    /// The files the step writes into the report directory `out` whose names are known before
    /// the demo runs; [`run_demo`] checks them ([`crate::util::check_file_targets`]) before it
    /// simulates or writes anything. None by default.
    fn output_files(&self, out: &Path) -> Vec<PathBuf> {
        let _ = out;
        Vec::new()
    }
    /// Runs the step.
    fn run(&self, ctx: &DemoContext<'_>, progress: &dyn Progress) -> Result<StepReport, Error>;
}

/// What a [`DemoStep`] reports.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepReport {
    /// Markdown for `report.md` (under a heading with the step's name).
    pub markdown: String,
    /// One line for the printed summary.
    pub summary: String,
}

/// The outcome of [`run_demo`].
#[derive(Debug, Clone, PartialEq)]
pub struct DemoReport {
    /// The report directory.
    pub out: PathBuf,
    /// The scenario.
    pub scenario: String,
    /// Dataset sizes: (part, trajectories, samples, rows).
    pub datasets: Vec<(Part, usize, usize, usize)>,
    /// The chosen hyper-parameters.
    pub best: HyperParams,
    /// Bin-averaged accuracy per method.
    pub mean_accuracy: Vec<(String, f64)>,
    /// Inference timing.
    pub timings: Vec<(String, TimingStats)>,
    /// Files written into `out`.
    pub files: Vec<PathBuf>,
    /// The printed summary.
    pub summary: String,
    /// Wall-clock seconds per stage.
    pub stage_seconds: Vec<(String, f64)>,
}

fn counts(rows: &[Row]) -> (usize, usize, usize) {
    let mut tr = std::collections::BTreeSet::new();
    let mut sa = std::collections::BTreeSet::new();
    for r in rows {
        tr.insert((r.episode, r.agent_id));
        sa.insert((r.episode, r.agent_id, r.frame_id));
    }
    (tr.len(), sa.len(), rows.len())
}

/// The files [`run_demo`] writes into `out` whose names are known before it runs, in the order
/// it writes them: the datasets (each with its provenance, [`dataset::meta_path`]), the model (`<scenario>.json`), `grid.csv`, `eval/`
/// ([`eval_dir_files`]), each step's [`DemoStep::output_files`] and `report.md`. Not included:
/// the recordings simulated into `out/recordings/` and the files named after the trained
/// model (a step's `verify/smt/*.smt2`, `explain/tree-*`).
pub fn demo_files(out: &Path, scenario: &str, steps: &[&dyn DemoStep]) -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = [Part::Train, Part::Valid, Part::Test]
        .iter()
        .flat_map(|part| {
            let csv = out.join(format!("dataset_{part}.csv"));
            let meta = dataset::meta_path(&csv);
            [csv, meta]
        })
        .collect();
    paths.push(out.join(format!("{scenario}.json")));
    paths.push(out.join("grid.csv"));
    paths.extend(eval_dir_files(&out.join("eval"), true));
    for s in steps {
        paths.extend(s.output_files(out));
    }
    paths.push(out.join("report.md"));
    paths
}

/// The demo: simulates the scenario's train, valid and test seeds into `out/recordings/`,
/// builds the three datasets (CSV in `out/`), trains with the grid search (model and grid in
/// `out/`), evaluates GRIT and GRIT-no-DT on the test seeds with inference timing (tables and
/// plots in `out/eval/`), runs the extra `steps`, and writes `out/report.md`.
pub fn run_demo(
    opts: &DemoOptions,
    steps: &[&dyn DemoStep],
    progress: &dyn Progress,
) -> Result<DemoReport, Error> {
    let mut scenario = Scenario::by_name(&opts.scenario)?;
    if scenario.real().is_some() {
        return Err(PipelineError::DemoRealSite {
            scenario: scenario.name.clone(),
        }
        .into());
    }
    if let Some(v) = &opts.train_seeds {
        scenario.split.train = v.clone();
    }
    if let Some(v) = &opts.valid_seeds {
        scenario.split.valid = v.clone();
    }
    if let Some(v) = &opts.test_seeds {
        scenario.split.test = v.clone();
    }
    let duration = match opts.duration {
        Some(d) => d,
        None => synthetic::sumo_source(&scenario)?.sim.duration,
    };
    scenario.validate().map_err(|e| match e {
        ScenarioError::Invalid { message, .. } => Error::from(PipelineError::DemoSeeds(message)),
        other => other.into(),
    })?;
    // The grid is checked before anything is simulated.
    tree::train::check_grid(&opts.train.alphas, &opts.train.ccp_alphas)?;
    if scenario.split.valid.is_empty() {
        return Err(PipelineError::DemoSeeds("no validation seed".into()).into());
    }
    let out = &opts.out;
    // The outputs known up front are checked before anything is simulated or written: a
    // refused one leaves `out` as it was.
    crate::util::check_file_targets(&demo_files(out, &scenario.name, steps))?;
    let rec_dir = out.join("recordings");
    let inputs = Inputs {
        data: None,
        recordings: Some(rec_dir.clone()),
        sim: SimOverrides {
            duration: Some(duration),
        },
    };
    let mut stages: Vec<(String, f64)> = Vec::new();
    let mut files = Vec::new();
    let t = Instant::now();
    let pm = prepared_map(&scenario, None)?;
    ensure_simulated(
        &scenario,
        &rec_dir,
        &Part::All.ids(&scenario),
        &inputs.sim,
        progress,
    )?;
    stages.push(("simulate".into(), t.elapsed().as_secs_f64()));

    let t = Instant::now();
    let mut rows_of = BTreeMap::new();
    let mut test_recs = Vec::new();
    let mut datasets = Vec::new();
    for part in [Part::Train, Part::Valid, Part::Test] {
        let ids = part.ids(&scenario);
        progress.stage(&format!("dataset {part}"), ids.len() as u64);
        let recs = load_recordings(&scenario, &inputs, &ids, &NoProgress)?;
        let rows = build_rows(&scenario, &pm, &recs)?;
        progress.set(ids.len() as u64);
        progress.finish();
        let p = out.join(format!("dataset_{part}.csv"));
        dataset::write_csv_for(&p, &scenario, &ids, &rows)?;
        files.push(p.clone());
        files.push(dataset::meta_path(&p));
        let (a, b, c) = counts(&rows);
        datasets.push((part, a, b, c));
        if part == Part::Test {
            test_recs = recs;
        }
        rows_of.insert(part, rows);
    }
    stages.push(("datasets".into(), t.elapsed().as_secs_f64()));

    let t = Instant::now();
    progress.stage("training (grid search)", 1);
    let grid = train(
        &scenario,
        &rows_of[&Part::Train],
        &rows_of[&Part::Valid],
        &opts.train,
    )?;
    progress.set(1);
    progress.finish();
    let model_path = out.join(format!("{}.json", scenario.name));
    grid.model.save(&model_path)?;
    files.push(model_path);
    let p = out.join("grid.csv");
    write_grid_csv(&p, &grid)?;
    files.push(p);
    stages.push(("train".into(), t.elapsed().as_secs_f64()));

    let t = Instant::now();
    progress.stage("evaluating", 1);
    let test_rows = &rows_of[&Part::Test];
    let mut ev = evaluate(&grid.model, test_rows)?;
    ev.timings = time_inference(&pm, &grid.model, &test_recs, test_rows)?;
    let eval_dir = out.join("eval");
    let title = format!(
        "{} (test seeds {})",
        scenario.name,
        seeds_text(&scenario.split.test)
    );
    files.extend(write_eval_dir(&eval_dir, &title, &ev)?);
    progress.set(1);
    progress.finish();
    stages.push(("evaluate".into(), t.elapsed().as_secs_f64()));

    let ctx = DemoContext {
        scenario: &scenario,
        map: &pm,
        model: &grid.model,
        test_recordings: &test_recs,
        test_rows,
        evaluation: &ev,
        out,
        recordings_dir: &rec_dir,
    };
    let mut step_reports = Vec::new();
    for s in steps {
        let t = Instant::now();
        let r = s.run(&ctx, progress)?;
        stages.push((s.name().to_string(), t.elapsed().as_secs_f64()));
        step_reports.push((s.name().to_string(), r));
    }

    let mean_accuracy = ev.mean_accuracy();
    let mut summary = String::new();
    let _ = writeln!(summary, "scenario {}: {}", scenario.name, scenario.description);
    for (part, tr, sa, ro) in &datasets {
        let _ = writeln!(
            summary,
            "  {part:<5} {tr:>5} trajectories {sa:>6} samples {ro:>7} rows"
        );
    }
    let _ = writeln!(
        summary,
        "model: {} trees, alpha {} ccp_alpha {}",
        grid.model.trees.len(),
        grid.best.alpha,
        grid.best.ccp_alpha
    );
    let _ = write!(
        summary,
        "test accuracy by fraction observed:\n{}",
        accuracy_table(&ev.evals)
    );
    if let Some((_, t)) = ev.timings.first() {
        let _ = writeln!(
            summary,
            "inference per vehicle (features + posterior): mean {:.1} µs, p50 {:.1} µs, p99 {:.1} µs",
            t.mean * 1e6,
            t.p50 * 1e6,
            t.p99 * 1e6
        );
    }
    for (name, r) in &step_reports {
        if !r.summary.is_empty() {
            let _ = writeln!(summary, "{name}: {}", r.summary);
        }
    }
    let _ = writeln!(summary, "report: {}", out.join("report.md").display());

    let md = report_markdown(&scenario, duration, &datasets, &grid, &ev, &stages, &step_reports);
    let p = out.join("report.md");
    crate::util::write_bytes_atomic(&p, md.as_bytes())?;
    files.push(p);
    Ok(DemoReport {
        out: out.clone(),
        scenario: scenario.name.clone(),
        datasets,
        best: grid.best,
        mean_accuracy,
        timings: ev.timings.clone(),
        files,
        summary,
        stage_seconds: stages,
    })
}

fn seeds_text(s: &[u32]) -> String {
    s.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ")
}

fn report_markdown(
    scenario: &Scenario,
    duration: f64,
    datasets: &[(Part, usize, usize, usize)],
    grid: &GridResult,
    ev: &Evaluation,
    stages: &[(String, f64)],
    steps: &[(String, StepReport)],
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# GRIT demo: {}\n", scenario.name);
    let _ = writeln!(s, "{}\n", scenario.description);
    let _ = writeln!(
        s,
        "SUMO simulations of {:.0} s per seed: train seeds {}, validation seeds {}, test seeds {}. \
         Goals: {}.\n",
        duration,
        seeds_text(&scenario.split.train),
        seeds_text(&scenario.split.valid),
        seeds_text(&scenario.split.test),
        scenario
            .goals
            .iter()
            .map(|g| format!(
                "{} ({})",
                g.name,
                g.types.iter().map(|t| t.as_str()).collect::<Vec<_>>().join(", ")
            ))
            .collect::<Vec<_>>()
            .join("; ")
    );
    let _ = writeln!(
        s,
        "## Datasets\n\n| part | trajectories | samples | rows | file |\n|---|---|---|---|---|"
    );
    for (part, tr, sa, ro) in datasets {
        let _ = writeln!(s, "| {part} | {tr} | {sa} | {ro} | `dataset_{part}.csv` |");
    }
    let _ = writeln!(
        s,
        "\n## Training\n\nGrid search over Laplace α × ccp_alpha, trained on the train seeds, chosen by \
         validation accuracy (`grid.csv`). Chosen: α = {}, ccp_alpha = {}; {} trees, {} nodes \
         (`{}.json`).{}\n\n```\n{}```\n",
        grid.best.alpha,
        grid.best.ccp_alpha,
        grid.model.trees.len(),
        grid.model.trees.iter().map(|t| t.tree.nodes.len()).sum::<usize>(),
        scenario.name,
        match grid.on_edge() {
            e if e.is_empty() => String::new(),
            e => format!(
                " On the grid's edge: {}; a wider grid may choose beyond.",
                e.join(", ")
            ),
        },
        grid_table(grid)
    );
    let _ = writeln!(
        s,
        "## Evaluation (test seeds)\n\nAccuracy by fraction of the trajectory observed (bin mean last):\n\n```\n{}```\n",
        accuracy_table(&ev.evals)
    );
    let _ = writeln!(
        s,
        "Accuracy and normalised entropy ± SEM:\n\n```\n{}```\n",
        eval::summary_table(&ev.evals)
    );
    let _ = writeln!(
        s,
        "![accuracy and entropy](eval/fraction_observed.svg)\n\nTables: `eval/metrics.csv`, \
         `eval/comparison.csv`, per-sample predictions `eval/predictions_*.csv`.\n"
    );
    if !ev.timings.is_empty() {
        let _ = writeln!(
            s,
            "## Inference time per vehicle\n\n| what | n | mean µs | p50 µs | p99 µs |\n|---|---|---|---|---|"
        );
        for (l, t) in &ev.timings {
            let _ = writeln!(
                s,
                "| {l} | {} | {:.2} | {:.2} | {:.2} |",
                t.n,
                t.mean * 1e6,
                t.p50 * 1e6,
                t.p99 * 1e6
            );
        }
        let _ = writeln!(s, "\n![timing](eval/timing.svg)\n");
    }
    for (name, r) in steps {
        // Step names are lower-case (they also start console lines); headings are capitalised.
        let mut chars = name.chars();
        let heading: String = chars
            .next()
            .map(|c| c.to_uppercase().chain(chars).collect())
            .unwrap_or_default();
        let _ = writeln!(s, "## {heading}\n\n{}\n", r.markdown.trim_end());
    }
    let _ = writeln!(s, "## Run time\n\n| stage | seconds |\n|---|---|");
    for (n, t) in stages {
        let _ = writeln!(s, "| {n} | {} |", crate::util::fixed_or_sig(*t, 1));
    }
    s
}
