//! Batch runs: many independent jobs (simulate / cosim / stress / eval) from one manifest, on
//! N worker processes, resumable, shardable over machines, with a deterministic report.
//!
//! # Manifest (TOML, or JSON for a `.json` file)
//! ```toml
//! base_seed = 42                 # optional (default 0): feeds every derived seed
//!
//! [[jobs]]
//! name = "tj"                    # optional: job-id prefix ([A-Za-z0-9_.-]); default j<entry>-<kind>-<scenario>
//! kind = "simulate"              # simulate | cosim | stress | eval
//! scenario = "t_junction"        # a scenario of the repository ...
//! # scenario_file = "my/scenario.toml"   # ... or a scenario file, relative to the manifest
//! replicates = 3                 # jobs with derived seeds (see below) ...
//! # seeds = [1, 2, 3]            # ... or explicit seeds (exactly one of the two)
//! [jobs.params]                  # the kind's parameters (unknown keys are errors)
//! duration = 60.0
//! density = 1.5
//! ```
//! Parameters per kind (unknown keys are errors naming the key; paths are relative to the
//! manifest):
//! - `simulate` ([`SimulateJobParams`], [`crate::simulate::simulate_scenario`]): `duration`,
//!   `density` (scale of every arm's rate), `sigma`, `speed_dev`, `goal_shares` (one weight per
//!   goal), `per_arm` (table arm → vehicles/hour), as `grit simulate`. Outputs: the inD-format
//!   recording (`NN_tracks.csv`, ... with NN the seed, two digits at least) and `summary.json` (without its wall-time fields).
//! - `eval` ([`EvalJobParams`], [`crate::pipeline::evaluate`]): `model` (default
//!   `models/<scenario>.json`), `duration`, `data` (a real site's dataset copy). The job's seed
//!   is the recording id evaluated (simulated in a scratch directory for SUMO scenarios).
//!   Outputs: `grit eval`'s tables, plots and predictions (no inference timing).
//! - `cosim` ([`CosimJobParams`], [`crate::cosim::run_cosim`]): `model`, `every`, `duration`,
//!   `density`, `sigma`, `speed_dev`. Outputs: `samples_grit.csv`, `samples_no_dt.csv`; the
//!   result has the metrics of both methods; the overhead goes to `timing.json`.
//! - `stress` ([`StressJobParams`]): `model`, `every`, `duration`, `sweep` (as `grit stress
//!   --sweep`, e.g. `["density=0.5,1", "sigma=0.2,0.8"]`). The entry expands into one job per
//!   (setting of the grid, seed) with ids `<name>-g<setting>-r<replicate>`; each is a
//!   co-simulation with that setting, outputs as `cosim`. Pooling the replicates of a setting
//!   into one table is `grit stress`'s job; the batch report lists every replicate.
//!
//! A kind whose library function is not part of this build is refused when the manifest is
//! validated ([`JobKind::available`]), never silently skipped (in this build all four are).
//! Validation also checks what a job's run would refuse before it starts: a `scenario_file`
//! is validated ([`Scenario::load_validated`]), a SUMO scenario's goals lie on its net's
//! drivable lanes (the error names the scenario file, the net and the goal; each scenario's
//! net is loaded once per manifest, and a net that does not load is the job's business: that
//! job fails alone, its error naming the scenario file and the net), `simulate`, `cosim` and
//! `stress` need a SUMO scenario (a real site only has `eval`), a real site's `eval` jobs
//! have `data` and explicit seeds that are the site's recording ids, a job's model loads and
//! fits its scenario (each model once per scenario), `per_arm` names the scenario's arms with
//! rates up to [`synthetic::MAX_VEHS_PER_HOUR`], goal shares are usable, and each run's
//! demand is valid and of at most [`crate::simulate::MAX_VEHICLES_PER_RUN`] vehicles
//! ([`crate::simulate::check_params`]).
//!
//! # Expansion, ids and seeds
//! Entries expand in file order; an entry with `replicates = R` gives R jobs, one with
//! `seeds = [..]` one job per seed. The job **index** is the position in that expanded list
//! (0-based). Job **ids**: `<name>-r<replicate>` (replicate 0-based, two digits at least) or
//! `<name>-s<seed>` for explicit seeds; ids must be unique. A manifest expands to at most
//! [`MAX_JOBS`] jobs (checked per entry before its jobs are made).
//! A **derived seed** is the first 4 bytes (big-endian) of
//! `SHA-256("grit-batch/v1\n{base_seed}\n{scenario}\n{entry}\n{replicate}")` with the top
//! bit cleared (0 ..= 2^31 − 1, valid for SUMO and as an inD recording id), where `scenario`
//! is the scenario's name (or the `scenario_file` as written; for a stress job
//! `<scenario>|<setting label>`, e.g. `t_junction|density=0.5,sigma=0.2,speed_dev=0.1`) and
//! `entry` the 0-based entry index. It depends only on the manifest, never on workers, shards or order of completion.
//!
//! # Sharding
//! `--shard i/N` runs the jobs whose index mod N == i (0 ≤ i < N). Every shard writes the
//! full job list (`jobs.json`) so [`merge`] can check that the shards come from one manifest.
//!
//! # Output directory
//! - `jobs.json`: the expanded job list ([`JobSpec`]s, index order);
//! - `jobs/<id>/`: the job's files, each written atomically, then `timing.json`, then
//!   **`result.json` last** ([`JobResult`]): its presence (with the job's spec hash) means done.
//!   A failed job has `failure.json` (error, exit code, stderr tail) and no `result.json`;
//! - `report.json`: the deterministic report ([`Report`]): jobs sorted by id with their
//!   results or errors, no timings; identical for any number of workers and for merged shards;
//! - `report.md`: the same for people ([`report_markdown`]): one row per job with its
//!   parameters and headline result, and per stress setting the mean over its replicates;
//! - `summary.json`: this run ([`RunSummary`]): counts, which jobs ran or were skipped, timings;
//! - `.scratch/` ([`SCRATCH_DIR`]), while the batch runs: its workers' temporary files (their
//!   `TMPDIR`, e.g. a simulation's demand file), removed as each worker ends and at the end of
//!   the run. A batch killed with its workers leaves it; the next run into the directory
//!   removes it before it starts any job.
//!
//! A rerun skips jobs whose `result.json` matches their spec and whose output files still have
//! the SHA-256 it lists; any other job directory (none, a changed spec, a file changed or
//! removed since) is cleared and the job runs again. A directory whose `jobs/` holds a job the manifest does not
//! have (another manifest's outputs, or a job since removed from the manifest) is refused
//! before anything is written ([`BatchError::ForeignJobs`]), by [`run_batch`] and [`merge`]
//! alike: use a fresh directory, or remove those job directories.

use crate::scenario::{synthetic, Scenario};
use crate::simulate::{simulate_scenario, SimulateParams};
use crate::sumo::worker::{self, Handler, JobFailure, WorkerPool};
use crate::util::{self, IoError};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// The worker job kind of batch jobs (`grit batch worker`).
pub const WORKER_KIND: &str = "batch.job";
/// The file whose presence marks a finished job.
pub const RESULT_FILE: &str = "result.json";
/// A failed job's error file.
pub const FAILURE_FILE: &str = "failure.json";
/// A finished job's timings (written just before [`RESULT_FILE`]).
pub const TIMING_FILE: &str = "timing.json";
/// The expanded job list of a batch directory.
pub const JOBS_FILE: &str = "jobs.json";

/// The most replicates one manifest entry may ask for (the cap of `grit stress --seeds` too).
pub const MAX_REPLICATES: u32 = crate::stress::MAX_SEEDS;
/// The most jobs one manifest may expand to. Checked per entry before its jobs are made, so
/// a manifest of a few lines cannot ask for millions of job specs (each a copy of its
/// entry's parameters) and gigabytes of `jobs.json`; more work is several manifests.
pub const MAX_JOBS: usize = 100_000;
/// The deterministic report of a batch directory.
pub const REPORT_FILE: &str = "report.json";
/// The per-run summary of a batch directory.
pub const SUMMARY_FILE: &str = "summary.json";
/// The report for people (markdown tables; deterministic like [`REPORT_FILE`]).
pub const REPORT_MD_FILE: &str = "report.md";

/// Errors of batch manifests, runs and merges.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BatchError {
    /// The manifest is malformed or inconsistent; `key` is the TOML key concerned.
    #[error("{path}: {key}: {message}")]
    Manifest {
        /// The manifest file.
        path: PathBuf,
        /// The key (e.g. `jobs[1].kind`), or `(file)` for the whole file.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read or written.
    #[error(transparent)]
    Io(#[from] IoError),
    /// A batch directory's file is malformed or inconsistent with the others.
    #[error("{path}: {message}")]
    Dir {
        /// The file or directory.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A `--shard` argument is not `i/N` with 0 ≤ i < N.
    #[error("bad shard '{0}': expected i/N with 0 <= i < N (e.g. 0/4)")]
    Shard(String),
    /// Another `grit batch` is running into the same output directory (it holds
    /// [`LOCK_FILE`]); two runs would run every job twice and race on the reports.
    #[error(
        "{}: another grit batch is running into this directory, or merging from or into it (it holds {LOCK_FILE}); wait for it, or use another --out",
        .0.display()
    )]
    Busy(PathBuf),
    /// The output directory holds job directories that are not jobs of the manifest being run
    /// or merged: the outputs of another manifest, which the run would mix with its own.
    #[error("{}", foreign_message(dir, foreign, manifest))]
    ForeignJobs {
        /// The output directory (`--out`).
        dir: PathBuf,
        /// The ids of the foreign job directories under `dir/jobs/`, sorted (all of them; the
        /// message names the first three).
        foreign: Vec<String>,
        /// The manifest run, or the `jobs.json` of the shards merged.
        manifest: PathBuf,
    },
}

/// The directory of a batch output directory where its workers' temporary files go (see the
/// module docs); hidden, so it is not a job's output, and never merged.
pub const SCRATCH_DIR: &str = ".scratch";

/// The lock file a running `grit batch` holds in its output directory ([`run_batch`]).
pub const LOCK_FILE: &str = ".grit-batch.lock";

/// Takes the exclusive lock of a batch output directory (creating `out` and [`LOCK_FILE`]);
/// held until the returned file is dropped. Another process holding it is
/// [`BatchError::Busy`]. A file system without locks (some network mounts) gives a warning
/// and no lock, rather than no run.
fn lock_out_dir(out: &Path) -> Result<Option<std::fs::File>, BatchError> {
    std::fs::create_dir_all(out).map_err(|e| IoError::new(out, e))?;
    let p = out.join(LOCK_FILE);
    let f = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&p)
        .map_err(|e| IoError::new(&p, e))?;
    match f.try_lock() {
        Ok(()) => Ok(Some(f)),
        Err(std::fs::TryLockError::WouldBlock) => Err(BatchError::Busy(out.to_path_buf())),
        Err(std::fs::TryLockError::Error(e)) => {
            tracing::warn!(
                "{}: cannot be locked ({e}); a second grit batch into this directory would not be noticed",
                p.display()
            );
            Ok(None)
        }
    }
}

/// Locks `out` ([`lock_out_dir`]) for writing the outputs of `jobs` (from `manifest`), refusing
/// a directory that holds other jobs' outputs ([`check_no_foreign_jobs`]). A directory whose
/// lock file exists is locked first (that writes nothing), so that meeting a run in progress
/// is [`BatchError::Busy`], not its job directories named as foreign; a directory without one
/// is looked at first, so that another manifest's directory is refused with nothing written.
/// The jobs are looked at under the lock either way.
fn lock_for_jobs(out: &Path, jobs: &[JobSpec], manifest: &Path) -> Result<Option<std::fs::File>, BatchError> {
    if !out.join(LOCK_FILE).exists() {
        check_no_foreign_jobs(out, jobs, manifest)?;
    }
    let lock = lock_out_dir(out)?;
    check_no_foreign_jobs(out, jobs, manifest)?;
    Ok(lock)
}

/// A shared hold on the lock of batch directory `dir` ([`lock_out_dir`]), for as long as the
/// returned file lives: a `grit batch` into `dir` cannot start meanwhile (its exclusive lock is
/// refused), and one running now makes this `Err(())`. A directory without a lock file, or on a
/// file system without locks, gives `Ok(None)`.
fn hold_shared(dir: &Path) -> Result<Option<std::fs::File>, ()> {
    let Ok(f) = std::fs::File::open(dir.join(LOCK_FILE)) else {
        return Ok(None);
    };
    match f.try_lock_shared() {
        Ok(()) => Ok(Some(f)),
        Err(std::fs::TryLockError::WouldBlock) => Err(()),
        Err(std::fs::TryLockError::Error(_)) => Ok(None),
    }
}

/// How many foreign job ids a [`BatchError::ForeignJobs`] message names.
const FOREIGN_SHOWN: usize = 3;

fn foreign_message(dir: &Path, foreign: &[String], manifest: &Path) -> String {
    let shown = foreign[..foreign.len().min(FOREIGN_SHOWN)].join(", ");
    let more = match foreign.len().saturating_sub(FOREIGN_SHOWN) {
        0 => String::new(),
        n => format!(" and {n} more"),
    };
    let (noun, verb) = if foreign.len() == 1 {
        ("job", "is")
    } else {
        ("jobs", "are")
    };
    format!(
        "{}: holds the outputs of another manifest ({noun} {shown}{more} {verb} not in {}); \
         use a fresh --out directory, or remove those job directories from {}",
        dir.display(),
        manifest.display(),
        dir.join("jobs").display()
    )
}

/// What a job does; each kind is the library function of the command of the same name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JobKind {
    /// [`crate::simulate::simulate_scenario`] (`grit simulate`): a synthetic recording.
    Simulate,
    /// Online goal recognition in a live simulation (`grit cosim`).
    Cosim,
    /// A stress sweep (`grit stress`).
    Stress,
    /// Offline evaluation of a model (`grit eval`).
    Eval,
}

impl JobKind {
    /// Every kind, in manifest spelling order.
    pub const ALL: [JobKind; 4] = [JobKind::Simulate, JobKind::Cosim, JobKind::Stress, JobKind::Eval];

    /// The manifest spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            JobKind::Simulate => "simulate",
            JobKind::Cosim => "cosim",
            JobKind::Stress => "stress",
            JobKind::Eval => "eval",
        }
    }

    /// Parses the manifest spelling.
    pub fn parse(s: &str) -> Option<JobKind> {
        JobKind::ALL.into_iter().find(|k| k.as_str() == s)
    }

    /// Whether this build has the kind's library function.
    pub fn available(self) -> bool {
        // Every kind's library function is in this build (simulate, cosim, stress, pipeline).
        true
    }
}

/// Parameters of a `simulate` job (`grit simulate`'s options); unset = the scenario's default.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulateJobParams {
    /// Simulated seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Scale of every arm's vehicles per hour.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// Krauss driver imperfection.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
    /// Standard deviation of the speed factor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_dev: Option<f64>,
    /// Destination weight per goal, in goal order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_shares: Option<Vec<f64>>,
    /// Vehicles per hour per arm name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub per_arm: Option<BTreeMap<String, f64>>,
}

/// Parameters of an `eval` job (`grit eval` on the recording `seed`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvalJobParams {
    /// The model file, relative to the manifest (default `models/<scenario>.json`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// Simulated seconds of a SUMO scenario's recording (default: the scenario's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// A real site's inD/rounD copy, relative to the manifest (`--data`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub data: Option<String>,
}

/// Parameters of a `cosim` job (`grit cosim` for one seed).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CosimJobParams {
    /// The model file, relative to the manifest (default `models/<scenario>.json`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// Posteriors every K steps (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub every: Option<u32>,
    /// Simulated seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Scale of every arm's vehicles per hour.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// Krauss driver imperfection.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
    /// Standard deviation of the speed factor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_dev: Option<f64>,
}

/// Parameters of a `stress` entry: a grid (`grit stress --sweep`), expanded into one job per
/// (setting, seed), each a co-simulation with that setting.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StressJobParams {
    /// The model file, relative to the manifest (default `models/<scenario>.json`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// Posteriors every K steps (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub every: Option<u32>,
    /// Simulated seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Sweeps as `grit stress --sweep` takes them, e.g. `["density=0.5,1", "sigma=0.2,0.8"]`.
    #[serde(default)]
    pub sweep: Vec<String>,
    /// The setting of one expanded job (set by the expansion, not in manifests).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub setting: Option<crate::stress::Setting>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawManifest {
    #[serde(default)]
    base_seed: u64,
    #[serde(default)]
    jobs: Vec<RawEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEntry {
    name: Option<String>,
    kind: String,
    scenario: Option<String>,
    scenario_file: Option<String>,
    seeds: Option<Vec<u64>>,
    replicates: Option<u32>,
    #[serde(default)]
    params: Option<toml::Table>,
}

/// One expanded job: everything that determines its outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobSpec {
    /// Stable id (also the directory name under `jobs/`).
    pub id: String,
    /// 0-based position in the expanded job list (sharding uses it).
    pub index: usize,
    /// 0-based manifest entry.
    pub entry: usize,
    /// What the job does.
    pub kind: JobKind,
    /// Scenario name, or the `scenario_file` as written in the manifest.
    pub scenario: String,
    /// Whether `scenario` is a file (relative to the manifest's directory).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub scenario_is_file: bool,
    /// The job's seed (explicit or derived).
    pub seed: u64,
    /// Replicate number within its entry (`None` for explicit seeds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replicate: Option<u32>,
    /// The kind's parameters, as validated (JSON object).
    pub params: Value,
    /// SHA-256 of each input file the job reads, by role: `scenario` (its scenario file),
    /// `net` and `routes` (a SUMO scenario's), `model` (cosim, stress, eval), so that a job
    /// runs again when one of them changes ([`JobSpec::spec_hash`]). A real site's dataset
    /// copy (`data`) is not hashed: it is large, and the dataset's recordings do not change.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub inputs: BTreeMap<String, String>,
}

impl JobSpec {
    /// SHA-256 of the spec without its index and entry (which move when entries are inserted
    /// before it), with its input files' hashes: a `result.json` with another hash is stale
    /// and the job runs again.
    pub fn spec_hash(&self) -> String {
        let v = serde_json::json!({
            "id": self.id, "kind": self.kind, "scenario": self.scenario,
            "scenario_is_file": self.scenario_is_file, "seed": self.seed, "params": self.params,
            "inputs": self.inputs,
        });
        util::sha256_hex(v.to_string().as_bytes())
    }
}

/// A validated manifest and its expansion.
#[derive(Debug, Clone, PartialEq)]
pub struct Manifest {
    /// The manifest file.
    pub path: PathBuf,
    /// Base of the derived seeds.
    pub base_seed: u64,
    /// The expanded jobs, index order.
    pub jobs: Vec<JobSpec>,
}

/// The derived seed of replicate `replicate` of entry `entry` (see the module docs).
pub fn derive_seed(base_seed: u64, scenario: &str, entry: usize, replicate: u32) -> u64 {
    use sha2::Digest;
    let text = format!("grit-batch/v1\n{base_seed}\n{scenario}\n{entry}\n{replicate}");
    let d = sha2::Sha256::digest(text.as_bytes());
    (u32::from_be_bytes([d[0], d[1], d[2], d[3]]) & 0x7fff_ffff) as u64
}

fn valid_name(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 100
        && !s.starts_with('.')
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

impl Manifest {
    /// Reads, validates and expands a manifest file. Errors name the file and the key.
    pub fn load(path: &Path) -> Result<Manifest, BatchError> {
        let text = util::read_to_string(path)?;
        Manifest::parse(path, &text)
    }

    /// [`Manifest::load`] on text (`path` names it in errors and anchors `scenario_file`s).
    pub fn parse(path: &Path, text: &str) -> Result<Manifest, BatchError> {
        let err = |key: String, message: String| BatchError::Manifest {
            path: path.to_path_buf(),
            key,
            message,
        };
        let raw: RawManifest = if is_json(path) {
            raw_from_json(text).map_err(|(k, m)| err(k, m))?
        } else {
            toml::from_str(text).map_err(|e| {
                let key = e
                    .span()
                    .and_then(|s| key_at(text, s.start))
                    .unwrap_or_else(|| "(file)".to_string());
                err(key, e.message().trim().to_string() + &line_of(text, e.span()))
            })?
        };
        if raw.jobs.is_empty() {
            return Err(err("jobs".into(), "the manifest lists no [[jobs]]".into()));
        }
        let dir = manifest_dir(path);
        let mut jobs = Vec::new();
        let mut ids: BTreeMap<String, (String, String)> = BTreeMap::new();
        let mut checked = Checked::default();
        for (e, entry) in raw.jobs.iter().enumerate() {
            let key = |k: &str| format!("jobs[{e}].{k}");
            let kind = JobKind::parse(&entry.kind).ok_or_else(|| {
                err(
                    key("kind"),
                    format!(
                        "unknown kind '{}' (known: {})",
                        entry.kind,
                        JobKind::ALL.map(|k| k.as_str()).join(", ")
                    ),
                )
            })?;
            if !kind.available() {
                return Err(err(
                    key("kind"),
                    format!(
                        "kind '{}' is not available in this build: its library function is not merged yet (available: {})",
                        kind.as_str(),
                        JobKind::ALL.into_iter().filter(|k| k.available()).map(|k| k.as_str()).collect::<Vec<_>>().join(", ")
                    ),
                ));
            }
            let (scenario_name, scenario, is_file) = match (&entry.scenario, &entry.scenario_file) {
                (Some(_), Some(_)) => {
                    return Err(err(
                        key("scenario_file"),
                        "give either scenario or scenario_file, not both".into(),
                    ))
                }
                (None, None) => {
                    return Err(err(
                        key("scenario"),
                        "missing: give scenario or scenario_file".into(),
                    ))
                }
                (Some(name), None) => {
                    let sc = Scenario::by_name(name).map_err(|e| err(key("scenario"), e.to_string()))?;
                    (name.clone(), sc, false)
                }
                (None, Some(file)) => {
                    let p = dir.join(file);
                    if !p.is_file() {
                        return Err(err(
                            key("scenario_file"),
                            format!("{} {}", p.display(), util::why_not_a_file(&p)),
                        ));
                    }
                    // Validated here so that mistakes in it fail early (its name, its keys; its
                    // goals on its net below); whether its net loads is the job's business.
                    let sc =
                        Scenario::load_validated(&p).map_err(|e| err(key("scenario_file"), e.to_string()))?;
                    (file.clone(), sc, true)
                }
            };
            let scenario_key = key(if is_file { "scenario_file" } else { "scenario" });
            if kind != JobKind::Eval && synthetic::sumo_source(&scenario).is_err() {
                return Err(err(
                    scenario_key,
                    format!(
                        "kind '{}' runs SUMO, but '{}' is a real inD/rounD site (its recordings \
                         come from the dataset: use kind = \"eval\" with params.data)",
                        kind.as_str(),
                        scenario.name
                    ),
                ));
            }
            // The file the scenario was read from (`Scenario::by_name`'s for a name).
            let file = match (is_file, scenario.real()) {
                (true, _) => dir.join(&scenario_name),
                (false, None) => scenario.dir.join(crate::scenario::SUMO_SCENARIO_FILE),
                (false, Some(_)) => scenario.dir.join(format!("{}.toml", scenario.name)),
            };
            if let Some(problem) = checked.goals_off_map(&scenario, &file) {
                return Err(err(scenario_key, problem));
            }
            // A real site's eval job evaluates one of the site's recordings: its seed is the
            // recording's id, so derived seeds (replicates) cannot name one.
            if let Some(r) = scenario.real() {
                let ids = || {
                    r.recordings
                        .iter()
                        .map(|i| format!("{i:02}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                if entry.replicates.is_some() {
                    return Err(err(
                        key("replicates"),
                        format!(
                            "'{}' is a real site: give seeds = [..], ids of its recordings ({}), not replicates",
                            scenario.name,
                            ids()
                        ),
                    ));
                }
                if let Some(s) = entry
                    .seeds
                    .iter()
                    .flatten()
                    .find(|&&s| !r.recordings.iter().any(|&i| u64::from(i) == s))
                {
                    return Err(err(
                        key("seeds"),
                        format!(
                            "{s} is not a recording of the real site '{}' (its recordings: {})",
                            scenario.name,
                            ids()
                        ),
                    ));
                }
            }
            let params = validate_params(
                kind,
                entry.params.clone(),
                &scenario,
                &file,
                &dir,
                &key("params"),
                &mut checked,
            )
            .map_err(|(k, m)| err(k, m))?;
            let inputs = checked.inputs(kind, &scenario, &file, &params, &dir);
            let name = match &entry.name {
                Some(n) if !valid_name(n) => {
                    return Err(err(
                        key("name"),
                        format!("'{n}' is not a valid job name (letters, digits, '_', '-', '.'; not starting with '.')"),
                    ))
                }
                Some(n) => n.clone(),
                None => {
                    let safe: String = scenario
                        .name
                        .chars()
                        .map(|c| if c.is_ascii_alphanumeric() || c == '_' || c == '-' { c } else { '_' })
                        .collect();
                    format!("j{e}-{}-{safe}", kind.as_str())
                }
            };
            let seeds: Vec<(u64, Option<u32>)> = match (&entry.seeds, entry.replicates) {
                (Some(_), Some(_)) => {
                    return Err(err(
                        key("replicates"),
                        "give either seeds or replicates, not both".into(),
                    ))
                }
                (None, None) => {
                    return Err(err(
                        key("seeds"),
                        "missing: give seeds = [..] or replicates = N".into(),
                    ))
                }
                (Some(s), None) => {
                    if s.is_empty() {
                        return Err(err(key("seeds"), "empty list".into()));
                    }
                    if let Some(e) = s.iter().find_map(|&v| crate::sumo::check_seed(v).err()) {
                        return Err(err(key("seeds"), e.to_string()));
                    }
                    s.iter().map(|v| (*v, None)).collect()
                }
                (None, Some(0)) => return Err(err(key("replicates"), "must be at least 1".into())),
                (None, Some(r)) if r > MAX_REPLICATES => {
                    return Err(err(
                        key("replicates"),
                        format!(
                            "{r} is more than {MAX_REPLICATES} (split the entry, or use several manifests)"
                        ),
                    ))
                }
                // Derived below, per setting.
                (None, Some(r)) => (0..r).map(|i| (0, Some(i))).collect(),
            };
            // A stress entry is a grid: one job per (setting, seed).
            let settings: Vec<Option<(usize, crate::stress::Setting)>> = if kind == JobKind::Stress {
                let p: StressJobParams =
                    serde_json::from_value(params.clone()).map_err(|e| err(key("params"), e.to_string()))?;
                let sweeps = crate::stress::parse_sweeps(&p.sweep)
                    .map_err(|e| err(key("params.sweep"), e.to_string()))?;
                let base =
                    synthetic::sumo_source(&scenario).map_err(|e| err(key("scenario"), e.to_string()))?;
                let grid = crate::stress::grid(&base.demand, &sweeps);
                // The duration is every setting's: checked once, not blamed on the first.
                if let Some(d) = p.duration {
                    check_duration(&scenario, d, &key("params")).map_err(|(k, m)| err(k, m))?;
                }
                // Each setting's run, as `grit stress` checks it: `setting <label>: <why>`.
                crate::stress::check_settings(&scenario, &grid, p.duration.unwrap_or(base.sim.duration))
                    .map_err(|e| err(key("params"), e.to_string()))?;
                grid.into_iter().enumerate().map(Some).collect()
            } else {
                vec![None]
            };
            // Counted before any of the entry's jobs is made (a stress grid times its seeds).
            let entry_jobs = settings.len().saturating_mul(seeds.len());
            if jobs.len().saturating_add(entry_jobs) > MAX_JOBS {
                return Err(err(
                    key(if entry.seeds.is_some() {
                        "seeds"
                    } else {
                        "replicates"
                    }),
                    format!(
                        "the manifest expands to more than {MAX_JOBS} jobs here ({} before this \
                         entry, {entry_jobs} from it{}): split it into several manifests",
                        jobs.len(),
                        if settings.len() > 1 {
                            format!(": {} settings x {} seeds", settings.len(), seeds.len())
                        } else {
                            String::new()
                        }
                    ),
                ));
            }
            for setting in &settings {
                let (name, params, seed_key) = match setting {
                    Some((g, st)) => {
                        let mut p = params.clone();
                        p["setting"] =
                            serde_json::to_value(st).map_err(|e| err(key("params"), e.to_string()))?;
                        (
                            format!("{name}-g{g:02}"),
                            p,
                            format!("{scenario_name}|{}", st.label()),
                        )
                    }
                    None => (name.clone(), params.clone(), scenario_name.clone()),
                };
                jobs_of_entry(
                    &mut jobs,
                    &mut ids,
                    &seeds,
                    &name,
                    &params,
                    &seed_key,
                    raw.base_seed,
                    e,
                    &key,
                    &err,
                    kind,
                    &scenario_name,
                    is_file,
                    &inputs,
                )?;
            }
        }
        Ok(Manifest {
            path: path.to_path_buf(),
            base_seed: raw.base_seed,
            jobs,
        })
    }
}

/// Pushes one job per seed of an entry (after its settings expansion).
#[allow(clippy::too_many_arguments)]
fn jobs_of_entry(
    jobs: &mut Vec<JobSpec>,
    ids: &mut BTreeMap<String, (String, String)>,
    seeds: &[(u64, Option<u32>)],
    name: &str,
    params: &Value,
    seed_key: &str,
    base_seed: u64,
    e: usize,
    key: &dyn Fn(&str) -> String,
    err: &dyn Fn(String, String) -> BatchError,
    kind: JobKind,
    scenario_name: &str,
    is_file: bool,
    inputs: &BTreeMap<String, String>,
) -> Result<(), BatchError> {
    for &(explicit, rep) in seeds {
        let seed = match rep {
            Some(i) => derive_seed(base_seed, seed_key, e, i),
            None => explicit,
        };
        let id = match rep {
            Some(r) => format!("{name}-r{r:02}"),
            None => format!("{name}-s{seed}"),
        };
        let here = match rep {
            Some(_) => key("replicates"),
            None => key("seeds"),
        };
        // Keyed in lower case: ids that differ only in case would share one directory on a
        // case-insensitive file system (macOS, Windows).
        if let Some((prev_id, prev)) = ids.insert(id.to_lowercase(), (id.clone(), here.clone())) {
            let also = if prev_id == id {
                format!("job id '{id}' is also produced by {prev}")
            } else {
                format!(
                    "job id '{id}' differs only in case from '{prev_id}' of {prev} (they would share \
                     one directory on a case-insensitive file system)"
                )
            };
            return Err(err(
                here,
                format!("{also} (set distinct names, or remove the duplicate seed)"),
            ));
        }
        jobs.push(JobSpec {
            id,
            index: jobs.len(),
            entry: e,
            kind,
            scenario: scenario_name.to_string(),
            scenario_is_file: is_file,
            seed,
            replicate: rep,
            params: params.clone(),
            inputs: inputs.clone(),
        });
    }
    Ok(())
}

impl Manifest {
    /// The jobs of shard `shard` (all jobs when `None`): index mod N == i.
    pub fn shard_jobs(&self, shard: Option<Shard>) -> Vec<&JobSpec> {
        self.jobs
            .iter()
            .filter(|j| shard.is_none_or(|s| j.index % s.count == s.index))
            .collect()
    }
}

/// A key given twice in one object of a JSON manifest ([`util::json_duplicate_key`]), as
/// `(path, message)`.
fn check_duplicate_keys(text: &str) -> Result<(), (String, String)> {
    match util::json_duplicate_key(text) {
        Some(d) => Err((
            d.path,
            format!("given twice in one object (line {}, column {})", d.line, d.column),
        )),
        None => Ok(()),
    }
}

/// A JSON manifest, read entry by entry so that errors name the key as TOML ones do
/// (`jobs[1]`, `jobs[0].params.duration`); a syntax error names the line and column.
fn raw_from_json(text: &str) -> Result<RawManifest, (String, String)> {
    let v: Value = serde_json::from_str(text).map_err(|e| ("(file)".to_string(), format!("{e} (JSON)")))?;
    // serde_json keeps the last of a key given twice; TOML refuses it, and so do we.
    check_duplicate_keys(text)?;
    let Some(obj) = v.as_object() else {
        return Err((
            "(file)".into(),
            "a JSON manifest is an object: {\"base_seed\": .., \"jobs\": [..]}".into(),
        ));
    };
    if let Some(k) = obj.keys().find(|k| !matches!(k.as_str(), "base_seed" | "jobs")) {
        return Err((k.clone(), "unknown key (known: base_seed, jobs)".into()));
    }
    // JSON's null has no TOML counterpart: the key is better left out.
    fn find_null(v: &Value, at: String) -> Result<(), (String, String)> {
        match v {
            Value::Null => Err((at, "null is not a value here; leave the key out".into())),
            Value::Array(a) => a
                .iter()
                .enumerate()
                .try_for_each(|(i, x)| find_null(x, format!("{at}[{i}]"))),
            Value::Object(o) => o.iter().try_for_each(|(k, x)| find_null(x, format!("{at}.{k}"))),
            _ => Ok(()),
        }
    }
    let base_seed = match obj.get("base_seed") {
        None => 0,
        Some(x) => serde_json::from_value(x.clone()).map_err(|e| ("base_seed".to_string(), e.to_string()))?,
    };
    let jobs = match obj.get("jobs") {
        None => Vec::new(),
        Some(Value::Array(a)) => a
            .iter()
            .enumerate()
            .map(|(i, j)| {
                find_null(j, format!("jobs[{i}]"))?;
                serde_json::from_value::<RawEntry>(j.clone())
                    .map_err(|e| (format!("jobs[{i}]"), e.to_string()))
            })
            .collect::<Result<_, _>>()?,
        Some(_) => return Err(("jobs".into(), "must be a list of job objects".into())),
    };
    Ok(RawManifest { base_seed, jobs })
}

/// Whether a manifest is JSON (its name ends in `.json`, any case); otherwise it is TOML.
fn is_json(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"))
}

fn manifest_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

fn line_of(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    match span {
        Some(s) => format!(
            " (line {})",
            text[..s.start.min(text.len())].matches('\n').count() + 1
        ),
        None => String::new(),
    }
}

/// The table name of a TOML header line, `[[NAME]]` (`true`: an array of tables) or `[NAME]`:
/// the text up to the first `]`, so that a malformed header (`[[jobs]`, where toml reports
/// its error) still gives its name. `None` for a line that is not a header; `Some((_, None))`
/// for a header whose name cannot be read (empty, or with a bracket in it).
fn header_name(line: &str) -> Option<(bool, Option<&str>)> {
    let (array, rest) = match line.strip_prefix("[[") {
        Some(r) => (true, r),
        None => (false, line.strip_prefix('[')?),
    };
    let name = rest.split(']').next().unwrap_or("").trim();
    Some((array, (!name.is_empty() && !name.contains('[')).then_some(name)))
}

/// The dotted key of the TOML line containing byte `pos` (table header + key), for errors;
/// `None` where no key can be named (e.g. under a header whose name cannot be read).
fn key_at(text: &str, pos: usize) -> Option<String> {
    let pos = pos.min(text.len());
    // `None` under a header whose name cannot be read.
    let mut table = Some(String::new());
    let mut entries: BTreeMap<String, usize> = BTreeMap::new();
    let mut start = 0;
    for line in text.split_inclusive('\n') {
        let end = start + line.len();
        let t = line.trim();
        match header_name(t) {
            None => {}
            Some((_, None)) => table = None,
            Some((true, Some(h))) => {
                let n = entries.entry(h.to_string()).and_modify(|n| *n += 1).or_insert(0);
                table = Some(format!("{h}[{n}]"));
            }
            // `[jobs.params]` belongs to the last `[[jobs]]`.
            Some((false, Some(h))) => {
                table = Some(match h.split_once('.') {
                    Some((parent, rest)) if entries.contains_key(parent) => {
                        format!("{parent}[{}].{rest}", entries[parent])
                    }
                    _ => h.to_string(),
                })
            }
        }
        if pos >= start && pos < end.max(start + 1) {
            let table = table?;
            let k = t.split('=').next().unwrap_or("").trim();
            let is_header = t.starts_with('[');
            return Some(match (table.is_empty(), is_header || k.is_empty()) {
                (true, _) => k.to_string(),
                (false, true) => table,
                (false, false) => format!("{table}.{k}"),
            });
        }
        start = end;
    }
    None
}

fn check_range(key: &str, name: &str, v: Option<f64>, lo: f64, hi: f64) -> Result<(), (String, String)> {
    match v {
        Some(x) if !(x.is_finite() && x >= lo && x <= hi) => {
            Err((format!("{key}.{name}"), format!("{x} is outside [{lo}, {hi}]")))
        }
        _ => Ok(()),
    }
}

/// The model file of a job: `model` relative to the manifest, or the scenario's default.
fn model_path(model: Option<&str>, scenario: &Scenario, manifest_dir: &Path) -> PathBuf {
    match model {
        Some(m) => manifest_dir.join(m),
        None => crate::pipeline::default_model_path(scenario),
    }
}

/// Checks a job's model file as its run will: it exists, loads, and fits the scenario
/// (`eval`: [`crate::pipeline::load_model`]; `cosim` and `stress`: [`crate::cosim::check_model`]).
/// Each (model, scenario file, kind) is loaded once per manifest ([`Checked`]).
fn check_model_file(
    model: Option<&str>,
    scenario: &Scenario,
    file: &Path,
    kind: JobKind,
    dir: &Path,
    key: &str,
    checked: &mut Checked,
) -> Result<(), (String, String)> {
    let p = model_path(model, scenario, dir);
    let at = format!("{key}.model");
    if let Some(m) = crate::pipeline::missing_model(scenario, &p, model.is_some()) {
        // Without a `model` key the job has none to point at: the message names the params
        // and the key that gives one.
        return Err(match model {
            Some(_) => (at, m),
            None => (
                key.to_string(),
                format!("{m}; give one as model = \"M.json\" (relative to the manifest)"),
            ),
        });
    }
    let eval = kind == JobKind::Eval;
    let id = (canonical(&p), canonical(file), eval);
    let problem = checked.models.entry(id).or_insert_with(|| {
        let loaded = if eval {
            crate::pipeline::load_model(&p, scenario).map(|_| ())
        } else {
            crate::tree::GritModel::load(&p)
                .map_err(crate::Error::from)
                .and_then(|m| Ok(crate::cosim::check_model(&m, scenario, &p)?))
        };
        loaded.err().map(|e| e.to_string())
    });
    match problem {
        Some(m) => Err((at, m.clone())),
        None => Ok(()),
    }
}

/// The path with symbolic links and `..` resolved when it exists (so that one file named two
/// ways is checked once), else as given.
fn canonical(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

/// What [`Manifest::parse`] checks once per manifest, whatever the number of entries naming
/// the same files.
#[derive(Default)]
struct Checked {
    /// Per scenario file: the goal off its net, if any ([`Checked::goals_off_map`]).
    goals: BTreeMap<PathBuf, Option<String>>,
    /// Per (model file, scenario file, `eval` or not): what is wrong with the model, if
    /// anything ([`check_model_file`]).
    models: BTreeMap<(PathBuf, PathBuf, bool), Option<String>>,
    /// Per input file: its SHA-256 ([`Checked::file_hash`]).
    hashes: BTreeMap<PathBuf, String>,
}

impl Checked {
    /// The SHA-256 of a file, read once per manifest; a file that cannot be read gets a
    /// marker with the reason instead (its job fails on it, with the loader's message).
    fn file_hash(&mut self, p: &Path) -> String {
        self.hashes
            .entry(canonical(p))
            .or_insert_with(|| match std::fs::read(p) {
                Ok(bytes) => util::sha256_hex(&bytes),
                Err(e) => format!("unreadable: {}", e.kind()),
            })
            .clone()
    }

    /// The input files of a job ([`JobSpec::inputs`]): its scenario file, a SUMO scenario's net
    /// and routes file, and the model of a kind that reads one (`model` of its validated
    /// parameters, else the scenario's default).
    fn inputs(
        &mut self,
        kind: JobKind,
        scenario: &Scenario,
        file: &Path,
        params: &Value,
        dir: &Path,
    ) -> BTreeMap<String, String> {
        let mut m = BTreeMap::new();
        m.insert("scenario".to_string(), self.file_hash(file));
        if let Ok(net) = synthetic::net_path(scenario) {
            m.insert("net".to_string(), self.file_hash(&net));
        }
        if let Ok(Some(routes)) = synthetic::routes_path(scenario) {
            m.insert("routes".to_string(), self.file_hash(&routes));
        }
        if kind != JobKind::Simulate {
            let model = params.get("model").and_then(Value::as_str);
            m.insert(
                "model".to_string(),
                self.file_hash(&model_path(model, scenario, dir)),
            );
        }
        m
    }

    /// A SUMO scenario (read from `file`) that does not fit its net, which every job of the
    /// scenario would refuse when it prepares the map
    /// ([`crate::simulate::check_scenario_on_net`], run by recordings and co-simulations
    /// alike): a goal on none of the net's drivable lanes (the message names the scenario
    /// file, the net and the goal), or an arm whose edges or goal do not fit the net (the
    /// message names the scenario file, the arm and the edge). The net is loaded once per
    /// scenario file and manifest. A net that does not load is the job's business (the job
    /// fails alone with the loader's error); a real site's map is in the dataset copy, read
    /// by the job.
    fn goals_off_map(&mut self, scenario: &Scenario, file: &Path) -> Option<String> {
        synthetic::sumo_source(scenario).ok()?;
        self.goals
            .entry(canonical(file))
            .or_insert_with(|| {
                let net = synthetic::net_path(scenario).ok()?;
                let map = crate::map::load_sumo_net(&net).ok()?;
                let e = crate::simulate::check_scenario_on_net(scenario, &map, &net).err()?;
                Some(match e {
                    // The map's error names the net and the goal, not the scenario file.
                    crate::Error::Map(e) => format!(
                        "{}: {e} (every job of this scenario would fail; fix the goal's x, y)",
                        file.display()
                    ),
                    // The scenario's error names the scenario file already.
                    e => format!("{e} (every job of this scenario would fail)"),
                })
            })
            .clone()
    }
}

/// The traffic settings of a job against their ranges
/// ([`crate::scenario::synthetic::setting_range`]; a density of 0 is refused too).
fn check_settings(
    key: &str,
    density: Option<f64>,
    sigma: Option<f64>,
    speed_dev: Option<f64>,
) -> Result<(), (String, String)> {
    for (name, v) in [("density", density), ("sigma", sigma), ("speed_dev", speed_dev)] {
        if let Some(r) = crate::scenario::synthetic::setting_range(name) {
            check_range(key, name, v, *r.start(), *r.end())?;
        }
    }
    // As on the command line and in stress sweeps: no run without traffic.
    if density == Some(0.0) {
        return Err((
            format!("{key}.density"),
            crate::scenario::ScenarioError::ZeroDensity.to_string(),
        ));
    }
    Ok(())
}

fn check_every(key: &str, every: Option<u32>) -> Result<(), (String, String)> {
    match every {
        Some(0) => Err((format!("{key}.every"), "must be at least 1".into())),
        _ => Ok(()),
    }
}

/// Validates a job's parameters against its scenario (read from `file`); paths are relative
/// to the manifest's directory `dir`; errors name the key under `key` (`jobs[i].params`).
fn validate_params(
    kind: JobKind,
    params: Option<toml::Table>,
    scenario: &Scenario,
    file: &Path,
    dir: &Path,
    key: &str,
    checked: &mut Checked,
) -> Result<Value, (String, String)> {
    let table = params.unwrap_or_default();
    let to_json = |v: Result<Value, serde_json::Error>| v.map_err(|e| (key.to_string(), e.to_string()));
    match kind {
        JobKind::Eval => {
            let p: EvalJobParams = typed_params(table, key)?;
            check_range(key, "duration", p.duration, 0.04, 1e7)?;
            if let (Some(d), Ok(_)) = (p.duration, synthetic::sumo_source(scenario)) {
                // The recording evaluated is simulated with the scenario's demand.
                let mut run = SimulateParams::for_scenario(scenario, 0)
                    .map_err(|e| (key.to_string(), e.to_string()))?;
                run.duration = d;
                check_run(scenario, &run, key)?;
            }
            if let (Some(r), None) = (scenario.real(), &p.data) {
                return Err((
                    format!("{key}.data"),
                    format!(
                        "missing: '{}' is a real {} site: give data = \"DIR\", your copy of the dataset (relative to the manifest)",
                        scenario.name,
                        r.kind().map(|k| k.display_name()).unwrap_or(&r.dataset)
                    ),
                ));
            }
            if let (None, Some(_)) = (scenario.real(), &p.data) {
                return Err((
                    format!("{key}.data"),
                    format!(
                        "is for real-site scenarios (your inD/rounD copy); SUMO scenario '{}' \
                         simulates the recording it evaluates (the job's seed)",
                        scenario.name
                    ),
                ));
            }
            check_model_file(p.model.as_deref(), scenario, file, kind, dir, key, checked)?;
            if let Some(d) = &p.data {
                if !dir.join(d).is_dir() {
                    return Err((
                        format!("{key}.data"),
                        format!("{} is not a directory", dir.join(d).display()),
                    ));
                }
            }
            to_json(serde_json::to_value(&p))
        }
        JobKind::Cosim => {
            let p: CosimJobParams = typed_params(table, key)?;
            check_range(key, "duration", p.duration, 0.04, 1e7)?;
            check_settings(key, p.density, p.sigma, p.speed_dev)?;
            check_every(key, p.every)?;
            check_model_file(p.model.as_deref(), scenario, file, kind, dir, key, checked)?;
            let mut run =
                SimulateParams::for_scenario(scenario, 0).map_err(|e| (key.to_string(), e.to_string()))?;
            run.demand.set_settings(p.density, p.sigma, p.speed_dev);
            if let Some(d) = p.duration {
                run.duration = d;
            }
            check_run(scenario, &run, key)?;
            to_json(serde_json::to_value(&p))
        }
        JobKind::Stress => {
            // `setting` is the expansion's, not a key to write: not offered among the known.
            let p: StressJobParams =
                typed_params(table, key).map_err(|(k, m)| (k, m.replace(", `setting`", "")))?;
            if p.setting.is_some() {
                return Err((
                    format!("{key}.setting"),
                    "is set by the expansion; give sweep = [..]".into(),
                ));
            }
            if p.sweep.is_empty() {
                return Err((
                    format!("{key}.sweep"),
                    "missing: e.g. sweep = [\"density=0.5,1\", \"sigma=0.2,0.8\"]".into(),
                ));
            }
            check_range(key, "duration", p.duration, 0.04, 1e7)?;
            check_every(key, p.every)?;
            check_model_file(p.model.as_deref(), scenario, file, kind, dir, key, checked)?;
            to_json(serde_json::to_value(&p))
        }
        JobKind::Simulate => {
            let p: SimulateJobParams = typed_params(table, key)?;
            check_range(key, "duration", p.duration, 0.04, 1e7)?;
            check_settings(key, p.density, p.sigma, p.speed_dev)?;
            if let Some(s) = &p.goal_shares {
                if s.len() != scenario.goals.len() {
                    return Err((
                        format!("{key}.goal_shares"),
                        format!(
                            "{} values, the scenario '{}' has {} goals",
                            s.len(),
                            scenario.name,
                            scenario.goals.len()
                        ),
                    ));
                }
            }
            let src = synthetic::sumo_source(scenario).map_err(|e| (key.to_string(), e.to_string()))?;
            for (arm, v) in p.per_arm.iter().flatten() {
                let at = format!("{key}.per_arm.{arm}");
                if !src.arms.iter().any(|a| &a.name == arm) {
                    let known: Vec<_> = src.arms.iter().map(|a| a.name.as_str()).collect();
                    return Err((at, format!("unknown arm '{arm}' (arms: {})", known.join(", "))));
                }
                synthetic::check_vehs_per_hour(*v).map_err(|e| (at, e.to_string()))?;
            }
            if let Some(s) = &p.goal_shares {
                let mut run = SimulateParams::for_scenario(scenario, 0)
                    .map_err(|e| (key.to_string(), e.to_string()))?;
                run.set_goal_shares(scenario, s)
                    .map_err(|e| (format!("{key}.goal_shares"), e.to_string()))?;
            }
            let run = simulate_params(scenario, 0, &p).map_err(|e| (key.to_string(), e.to_string()))?;
            check_run(scenario, &run, key)?;
            serde_json::to_value(&p).map_err(|e| (key.to_string(), e.to_string()))
        }
    }
}

/// Checks the parameters of one run of a job as the run will before it starts
/// ([`crate::simulate::check_params`]: the demand and its size); errors name `key` (the job's
/// `params`). The seed is checked apart (any valid seed gives the same answer).
fn check_run(scenario: &Scenario, run: &SimulateParams, key: &str) -> Result<(), (String, String)> {
    check_duration(scenario, run.duration, key)?;
    crate::simulate::check_params(scenario, run).map_err(|e| (key.to_string(), e.to_string()))
}

/// A run's duration of a whole number of steps ([`synthetic::check_whole_steps`]), its error
/// at `<key>.duration`.
fn check_duration(scenario: &Scenario, duration: f64, key: &str) -> Result<(), (String, String)> {
    let at = |e: crate::scenario::ScenarioError| (format!("{key}.duration"), e.to_string());
    synthetic::check_run_duration(scenario, duration).map_err(at)
}

/// The parameters of a `simulate` job's run with seed `seed`: the scenario's defaults with the
/// job's settings, validated ([`synthetic::validate_demand`]).
fn simulate_params(
    scenario: &Scenario,
    seed: u64,
    p: &SimulateJobParams,
) -> Result<SimulateParams, crate::Error> {
    let mut params = SimulateParams::for_scenario(scenario, seed)?;
    if let Some(d) = p.duration {
        params.duration = d;
    }
    params.demand.set_settings(p.density, p.sigma, p.speed_dev);
    if let Some(s) = &p.goal_shares {
        params.set_goal_shares(scenario, s)?;
    }
    if let Some(rates) = &p.per_arm {
        params
            .demand
            .set_arm_rates(rates.iter().map(|(k, v)| (k.clone(), *v)));
    }
    synthetic::validate_demand(scenario, &params.demand)?;
    Ok(params)
}

/// Deserialises a kind's parameter table; on error, names the first offending key
/// (`jobs[i].params.<key>`) when one alone is at fault.
fn typed_params<T: serde::de::DeserializeOwned>(
    table: toml::Table,
    key: &str,
) -> Result<T, (String, String)> {
    match toml::Value::Table(table.clone()).try_into::<T>() {
        Ok(p) => Ok(p),
        Err(e) => {
            let culprit = table.iter().find(|(k, v)| {
                let mut one = toml::Table::new();
                one.insert((*k).clone(), (*v).clone());
                toml::Value::Table(one).try_into::<T>().is_err()
            });
            let at = match culprit {
                Some((k, _)) => format!("{key}.{k}"),
                None => key.to_string(),
            };
            Err((at, e.message().trim().to_string()))
        }
    }
}

/// One shard of a manifest: the jobs with index mod `count` == `index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 0-based shard number.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = BatchError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || BatchError::Shard(s.to_string());
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// `result.json`: a finished job (deterministic: no timings).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobResult {
    /// The job's id.
    pub id: String,
    /// [`JobSpec::spec_hash`] of the spec it was run with.
    pub spec_hash: String,
    /// The kind's result (for `simulate`: the summary without timings and the output files
    /// with their SHA-256).
    pub result: Value,
}

/// `failure.json`: a failed job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobFailureRecord {
    /// The job's id.
    pub id: String,
    /// [`JobSpec::spec_hash`].
    pub spec_hash: String,
    /// The error message.
    pub error: String,
    /// The worker's exit code, if it exited.
    pub exit_code: Option<i32>,
    /// The last lines of the worker's stderr.
    pub stderr_tail: String,
}

/// What the worker process receives for a batch job.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct WorkerRequest {
    /// The job.
    pub spec: JobSpec,
    /// The resolved scenario file when the job names one.
    pub scenario_path: Option<PathBuf>,
    /// The job's output directory.
    pub out: PathBuf,
    /// The manifest's directory (model and data paths are relative to it).
    pub manifest_dir: PathBuf,
}

/// The handlers `grit batch worker` serves: the sumo built-ins plus [`WORKER_KIND`].
pub fn worker_handlers() -> Vec<(&'static str, Handler)> {
    let mut h = worker::builtin_handlers();
    h.push((WORKER_KIND, handle_job));
    h
}

/// The worker side of a batch job: runs the kind's library function, writes the outputs into
/// the job directory and returns `{"result": .., "timing": ..}`.
// The error stays a `String`: it is the message sent back over the worker protocol.
pub fn handle_job(params: &Value) -> Result<Value, String> {
    let req: WorkerRequest =
        serde_json::from_value(params.clone()).map_err(|e| format!("batch job request: {e}"))?;
    match req.spec.kind {
        JobKind::Simulate => run_simulate(&req),
        JobKind::Eval => run_eval(&req),
        JobKind::Cosim => {
            let p: CosimJobParams = serde_json::from_value(req.spec.params.clone())
                .map_err(|e| format!("cosim parameters: {e}"))?;
            run_online(&req, p.model.as_deref(), p.every, p.duration, |d| {
                d.set_settings(p.density, p.sigma, p.speed_dev)
            })
        }
        JobKind::Stress => {
            let p: StressJobParams = serde_json::from_value(req.spec.params.clone())
                .map_err(|e| format!("stress parameters: {e}"))?;
            let st = p.setting.ok_or("stress job without a setting")?;
            run_online(&req, p.model.as_deref(), p.every, p.duration, |d| st.apply(d))
        }
    }
}

// A `String` error: a step of the worker-protocol handler `handle_job` (its message).
fn load_scenario(req: &WorkerRequest) -> Result<Scenario, String> {
    match &req.scenario_path {
        Some(p) => Scenario::load_validated(p).map_err(|e| e.to_string()),
        None => Scenario::by_name(&req.spec.scenario).map_err(|e| e.to_string()),
    }
}

/// How a job's errors name its scenario: `scenario 'NAME'`, with the scenario file of a
/// `scenario_file` job (where its goals and net are set).
fn scenario_label(req: &WorkerRequest, scenario: &Scenario) -> String {
    match &req.scenario_path {
        Some(p) => format!("scenario '{}' ({})", scenario.name, p.display()),
        None => format!("scenario '{}'", scenario.name),
    }
}

/// The longest error text a `report.md` row shows ([`clip_middle`]): room for a message that
/// names two files (a scenario file and its net) and the cause; `failure.json` has it whole.
const REPORT_ERROR_CHARS: usize = 480;

/// `s` when it has at most `max` characters, else its start and its end around " … ", `max`
/// characters in all: an error's first line keeps what failed and its cause (the end), however
/// long the paths between them are.
fn clip_middle(s: &str, max: usize) -> String {
    let n = s.chars().count();
    if n <= max {
        return s.to_string();
    }
    let head = max / 3;
    let tail = max.saturating_sub(head + 3);
    let mut t: String = s.chars().take(head).collect();
    t.push_str(" … ");
    t.extend(s.chars().skip(n - tail));
    t
}

/// Timing keys of [`crate::simulate::SimulateSummary`] moved out of the deterministic part.
const SIMULATE_TIMING_KEYS: [&str; 2] = ["wall_s", "sim_per_wall"];

// A `String` error: a step of the worker-protocol handler `handle_job` (its message).
fn run_simulate(req: &WorkerRequest) -> Result<Value, String> {
    let t0 = Instant::now();
    let p: SimulateJobParams =
        serde_json::from_value(req.spec.params.clone()).map_err(|e| format!("simulate parameters: {e}"))?;
    let scenario = load_scenario(req)?;
    let params = simulate_params(&scenario, req.spec.seed, &p).map_err(|e| e.to_string())?;
    let (recording, summary) = simulate_scenario(&scenario, &params, |_, _| {}).map_err(|e| {
        format!(
            "simulating {} with seed {}: {e}",
            scenario_label(req, &scenario),
            req.spec.seed
        )
    })?;
    crate::data::write_recording(&req.out, &recording).map_err(|e| e.to_string())?;
    let mut summary = serde_json::to_value(&summary).map_err(|e| e.to_string())?;
    let mut timing = serde_json::Map::new();
    if let Some(obj) = summary.as_object_mut() {
        for k in SIMULATE_TIMING_KEYS {
            if let Some(v) = obj.remove(k) {
                timing.insert(k.to_string(), v);
            }
        }
    }
    let json = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())? + "\n";
    util::write_bytes_atomic(&req.out.join("summary.json"), json.as_bytes()).map_err(|e| e.to_string())?;
    timing.insert("worker_s".into(), serde_json::json!(t0.elapsed().as_secs_f64()));
    let files = file_hashes(&req.out).map_err(|e| e.to_string())?;
    Ok(serde_json::json!({
        "result": { "summary": summary, "files": files },
        "timing": Value::Object(timing),
    }))
}

// A `String` error: a step of the worker-protocol handler `handle_job` (its message).
fn run_eval(req: &WorkerRequest) -> Result<Value, String> {
    use crate::pipeline;
    let t0 = Instant::now();
    let p: EvalJobParams =
        serde_json::from_value(req.spec.params.clone()).map_err(|e| format!("eval parameters: {e}"))?;
    let scenario = load_scenario(req)?;
    let model_file = model_path(p.model.as_deref(), &scenario, &req.manifest_dir);
    let model = pipeline::load_model(&model_file, &scenario).map_err(|e| e.to_string())?;
    let id = u32::try_from(req.spec.seed)
        .map_err(|_| format!("seed {} is not a recording id (u32)", req.spec.seed))?;
    // Simulated recordings go to a scratch directory: their stamps hold wall times, and the
    // job directory holds only deterministic outputs.
    let scratch = tempfile::Builder::new()
        .prefix("grit-batch-eval-")
        .tempdir()
        .map_err(|e| format!("scratch directory: {e}"))?;
    let inputs = pipeline::Inputs {
        data: p.data.as_ref().map(|d| req.manifest_dir.join(d)),
        recordings: Some(scratch.path().to_path_buf()),
        sim: pipeline::SimOverrides { duration: p.duration },
    };
    let label = scenario_label(req, &scenario);
    let recs = pipeline::load_recordings(&scenario, &inputs, &[id], &pipeline::NoProgress)
        .map_err(|e| format!("{label}: {e}"))?;
    let pm =
        pipeline::prepared_map(&scenario, inputs.data.as_deref()).map_err(|e| format!("{label}: {e}"))?;
    let rows = pipeline::build_rows(&scenario, &pm, &recs).map_err(|e| e.to_string())?;
    // As `grit eval`: a recording without samples says why (not "method GRIT: no samples").
    if let Some(m) = crate::dataset::no_samples_problem(&rows, &[id], &scenario, &recs, &pm) {
        return Err(m);
    }
    let ev = pipeline::evaluate(&model, &rows).map_err(|e| e.to_string())?;
    let title = format!("{} (recording {id})", scenario.name);
    pipeline::write_eval_dir(&req.out, &title, &ev).map_err(|e| e.to_string())?;
    let files = file_hashes(&req.out).map_err(|e| e.to_string())?;
    Ok(serde_json::json!({
        "result": { "rows": rows.len(), "evals": ev.evals, "files": files },
        "timing": { "worker_s": t0.elapsed().as_secs_f64() },
    }))
}

/// A co-simulation (kinds `cosim` and `stress`): online posteriors scored like `grit eval`;
/// writes `samples_grit.csv` and `samples_no_dt.csv`; the overhead goes to the timings.
// A `String` error: a step of the worker-protocol handler `handle_job` (its message).
fn run_online(
    req: &WorkerRequest,
    model: Option<&str>,
    every: Option<u32>,
    duration: Option<f64>,
    demand: impl FnOnce(&mut synthetic::DemandParams),
) -> Result<Value, String> {
    use crate::cosim;
    let t0 = Instant::now();
    let scenario = load_scenario(req)?;
    let model_file = model_path(model, &scenario, &req.manifest_dir);
    let m = crate::tree::GritModel::load(&model_file).map_err(|e| e.to_string())?;
    cosim::check_model(&m, &scenario, &model_file).map_err(|e| e.to_string())?;
    let label = scenario_label(req, &scenario);
    let pm = cosim::prepared_map(&scenario).map_err(|e| format!("{label}: {e}"))?;
    let mut cfg = cosim::CosimConfig::for_scenario(&scenario, req.spec.seed).map_err(|e| e.to_string())?;
    if let Some(d) = duration {
        cfg.duration = d;
    }
    if let Some(k) = every {
        cfg.every = k;
    }
    demand(&mut cfg.demand);
    synthetic::validate_demand(&scenario, &cfg.demand).map_err(|e| e.to_string())?;
    let run = cosim::run_cosim(&scenario, &pm, &m, &cfg, |_, _| {})
        .map_err(|e| format!("co-simulating {label} with seed {}: {e}", req.spec.seed))?;
    let ee = |e: crate::eval::EvalError| e.to_string();
    crate::eval::write_predictions_csv(&req.out.join("samples_grit.csv"), &run.grit).map_err(ee)?;
    crate::eval::write_predictions_csv(&req.out.join("samples_no_dt.csv"), &run.no_dt).map_err(ee)?;
    // A short run may score no vehicle: then there are no metrics, which is a result too.
    let evals = if run.grit.is_empty() {
        Vec::new()
    } else {
        cosim::evaluate_runs(std::slice::from_ref(&run)).map_err(|e| e.to_string())?
    };
    let files = file_hashes(&req.out).map_err(|e| e.to_string())?;
    Ok(serde_json::json!({
        "result": {
            "vehicles": run.vehicles,
            "scored_vehicles": run.scored_vehicles,
            "no_goal": run.no_goal,
            "samples": run.grit.len(),
            "evals": evals,
            "files": files,
        },
        "timing": {
            "worker_s": t0.elapsed().as_secs_f64(),
            "overhead": run.overhead,
            "overhead_ratio": run.overhead.ratio(),
        },
    }))
}

/// SHA-256 of every regular file in `dir` (not hidden, not the batch's own files), by name.
fn file_hashes(dir: &Path) -> Result<BTreeMap<String, String>, IoError> {
    let mut out = BTreeMap::new();
    for e in std::fs::read_dir(dir).map_err(|e| IoError::new(dir, e))? {
        let e = e.map_err(|e| IoError::new(dir, e))?;
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') || [RESULT_FILE, FAILURE_FILE, TIMING_FILE].contains(&name.as_str()) {
            continue;
        }
        let p = e.path();
        if p.is_file() {
            let bytes = std::fs::read(&p).map_err(|e| IoError::new(&p, e))?;
            out.insert(name, util::sha256_hex(&bytes));
        }
    }
    Ok(out)
}

/// Options of [`run_batch`].
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Worker processes at once (≥ 1).
    pub workers: usize,
    /// Run only this shard.
    pub shard: Option<Shard>,
    /// The batch directory.
    pub out: PathBuf,
    /// The `grit` executable that serves `batch worker`.
    pub exe: PathBuf,
    /// Draw a progress bar on stderr.
    pub progress: bool,
}

/// One job's outcome in a [`RunSummary`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunJob {
    /// The job's id.
    pub id: String,
    /// `done`, `skipped` (finished by an earlier run) or `failed`.
    pub status: String,
    /// Wall seconds in this run (0 for skipped jobs).
    pub wall_s: f64,
    /// The error of a failed job (with the stderr tail).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// `summary.json`: what one run (or merge) did, with timings (not deterministic).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// The shard run, if any.
    pub shard: Option<String>,
    /// Worker processes started (at most the jobs run; 0 when every job was skipped).
    pub workers: usize,
    /// Jobs of this shard.
    pub jobs: usize,
    /// Jobs finished in this run.
    pub done: usize,
    /// Jobs finished earlier and skipped.
    pub skipped: usize,
    /// Jobs that failed in this run.
    pub failed: usize,
    /// Wall seconds of the whole run.
    pub wall_s: f64,
    /// Sum of the jobs' wall seconds in this run.
    pub job_wall_s: f64,
    /// Per job, sorted by id.
    pub per_job: Vec<RunJob>,
}

impl RunSummary {
    /// A human-readable summary (failed jobs with their errors).
    pub fn to_text(&self) -> String {
        let mut s =
            format!(
            "batch{}: {} jobs: {} done, {} skipped, {} failed; {:.2} s wall, {:.2} s in jobs ({} worker{})\n",
            self.shard.as_ref().map(|s| format!(" shard {s}")).unwrap_or_default(),
            self.jobs,
            self.done,
            self.skipped,
            self.failed,
            self.wall_s,
            self.job_wall_s,
            self.workers,
            if self.workers == 1 { "" } else { "s" }
        );
        for j in self.per_job.iter().filter(|j| j.status == "failed") {
            s += &format!(
                "FAILED {}: {}\n",
                j.id,
                j.error.as_deref().unwrap_or("").replace('\n', "\n    ")
            );
        }
        s
    }
}

/// One job in a [`Report`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReportJob {
    /// The job's id.
    pub id: String,
    /// Its index in the manifest's expansion.
    pub index: usize,
    /// Its kind.
    pub kind: JobKind,
    /// Its scenario.
    pub scenario: String,
    /// Its seed.
    pub seed: u64,
    /// `done`, `failed` or `missing` (not run, or killed).
    pub status: String,
    /// A done job's result.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub result: Option<Value>,
    /// A failed job's error message.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// `report.json`: the deterministic report (jobs sorted by id, no timings).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// SHA-256 of `jobs.json` (identifies the manifest's expansion).
    pub jobs_sha256: String,
    /// The shard, when the directory holds one shard's run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    /// Jobs done.
    pub done: usize,
    /// Jobs failed.
    pub failed: usize,
    /// Jobs neither done nor failed.
    pub missing: usize,
    /// Per job, sorted by id.
    pub jobs: Vec<ReportJob>,
}

fn job_dir(out: &Path, id: &str) -> PathBuf {
    out.join("jobs").join(id)
}

fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, BatchError> {
    let text = util::read_to_string(path)?;
    serde_json::from_str(&text).map_err(|e| BatchError::Dir {
        path: path.to_path_buf(),
        message: if text.trim().is_empty() {
            "empty file (expected JSON)".to_string()
        } else {
            // serde_json's message ends with "at line L column C".
            format!("malformed JSON: {e}")
        },
    })
}

fn write_json<T: Serialize>(path: &Path, v: &T) -> Result<(), BatchError> {
    let text = serde_json::to_string_pretty(v).map_err(|e| BatchError::Dir {
        path: path.to_path_buf(),
        message: e.to_string(),
    })? + "\n";
    Ok(util::write_bytes_atomic(path, text.as_bytes())?)
}

/// The finished result of `spec` in `out`, if its `result.json` exists and matches the spec.
pub fn finished(out: &Path, spec: &JobSpec) -> Option<JobResult> {
    let dir = job_dir(out, &spec.id);
    let r: JobResult = read_json(&dir.join(RESULT_FILE)).ok()?;
    (r.id == spec.id && r.spec_hash == spec.spec_hash() && files_problem(&dir, &r).is_none()).then_some(r)
}

/// What differs between the output files a job's `result.json` lists (`result.files`, name →
/// SHA-256) and the files in its directory: a file missing, unreadable or changed since.
fn files_problem(dir: &Path, r: &JobResult) -> Option<String> {
    let files = r.result.get("files")?.as_object()?;
    for (name, want) in files {
        let p = dir.join(name);
        let got = match std::fs::read(&p) {
            Ok(bytes) => util::sha256_hex(&bytes),
            Err(e) => return Some(format!("lists {name}, which cannot be read ({e})")),
        };
        if Some(got.as_str()) != want.as_str() {
            return Some(format!(
                "lists {name} with SHA-256 {}, but the file has {got} (changed since the job ran)",
                want.as_str().unwrap_or("?")
            ));
        }
    }
    None
}

fn failure(out: &Path, spec: &JobSpec) -> Option<JobFailureRecord> {
    let p = job_dir(out, &spec.id).join(FAILURE_FILE);
    let r: JobFailureRecord = read_json(&p).ok()?;
    (r.id == spec.id && r.spec_hash == spec.spec_hash()).then_some(r)
}

/// The names of the job directories under `out/jobs/` that are not ids of `jobs`, sorted
/// (hidden entries and plain files are not job directories).
fn foreign_job_dirs(out: &Path, jobs: &[JobSpec]) -> Result<Vec<String>, BatchError> {
    let dir = out.join("jobs");
    let entries = match std::fs::read_dir(&dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(IoError::new(&dir, e).into()),
    };
    let ids: BTreeSet<&str> = jobs.iter().map(|j| j.id.as_str()).collect();
    let mut foreign = Vec::new();
    for e in entries {
        let e = e.map_err(|e| IoError::new(&dir, e))?;
        let name = e.file_name().to_string_lossy().into_owned();
        if !name.starts_with('.') && e.path().is_dir() && !ids.contains(name.as_str()) {
            foreign.push(name);
        }
    }
    foreign.sort();
    Ok(foreign)
}

/// Refuses an output directory holding another manifest's job directories
/// ([`BatchError::ForeignJobs`]); `manifest` names what `jobs` come from in the message.
fn check_no_foreign_jobs(out: &Path, jobs: &[JobSpec], manifest: &Path) -> Result<(), BatchError> {
    let foreign = foreign_job_dirs(out, jobs)?;
    if foreign.is_empty() {
        return Ok(());
    }
    Err(BatchError::ForeignJobs {
        dir: out.to_path_buf(),
        foreign,
        manifest: manifest.to_path_buf(),
    })
}

fn jobs_json(jobs: &[JobSpec]) -> Result<String, BatchError> {
    serde_json::to_string_pretty(jobs)
        .map(|s| s + "\n")
        .map_err(|e| BatchError::Dir {
            path: PathBuf::from(JOBS_FILE),
            message: e.to_string(),
        })
}

/// Builds the deterministic report of `jobs` from what `out` holds.
pub fn build_report(
    out: &Path,
    all_jobs: &[JobSpec],
    jobs: &[&JobSpec],
    shard: Option<Shard>,
) -> Result<Report, BatchError> {
    let mut list = Vec::new();
    for spec in jobs {
        let (status, result, error) = if let Some(r) = finished(out, spec) {
            ("done", Some(r.result), None)
        } else if let Some(f) = failure(out, spec) {
            ("failed", None, Some(f.error))
        } else {
            ("missing", None, None)
        };
        list.push(ReportJob {
            id: spec.id.clone(),
            index: spec.index,
            kind: spec.kind,
            scenario: spec.scenario.clone(),
            seed: spec.seed,
            status: status.into(),
            result,
            error,
        });
    }
    list.sort_by(|a, b| a.id.cmp(&b.id));
    let count = |s: &str| list.iter().filter(|j| j.status == s).count();
    Ok(Report {
        jobs_sha256: util::sha256_hex(jobs_json(all_jobs)?.as_bytes()),
        shard: shard.map(|s| s.to_string()),
        done: count("done"),
        failed: count("failed"),
        missing: count("missing"),
        jobs: list,
    })
}

/// A job's parameters in one line: `key=value` in key order, nested objects flattened
/// (a stress setting gives `density=0.7 sigma=0.5 speed_dev=0.1`), the sweep left out (the
/// setting says which point of it the job is).
fn params_text(params: &Value) -> String {
    fn flat(prefix: &str, v: &Value, out: &mut Vec<String>) {
        match v {
            Value::Object(m) => {
                for (k, x) in m {
                    if prefix.is_empty() && k == "sweep" {
                        continue;
                    }
                    flat(if matches!(x, Value::Object(_)) { "" } else { k }, x, out);
                }
            }
            Value::Array(a) => out.push(format!(
                "{prefix}={}",
                a.iter()
                    .map(|x| x.to_string().trim_matches('"').to_string())
                    .collect::<Vec<_>>()
                    .join(",")
            )),
            Value::String(x) => out.push(format!("{prefix}={x}")),
            x => out.push(format!("{prefix}={x}")),
        }
    }
    let mut out = Vec::new();
    flat("", params, &mut out);
    out.join(" ")
}

/// One method's accuracy and normalised entropy (bin means) in a job result.
struct MethodHeadline {
    method: String,
    accuracy: f64,
    norm_entropy: f64,
}

/// The methods' headlines of a job result with `evals`, and its sample count.
fn eval_headline(result: &Value) -> Option<(Vec<MethodHeadline>, usize)> {
    let evals: Vec<crate::eval::MethodEval> = serde_json::from_value(result.get("evals")?.clone()).ok()?;
    let n = evals.first().map(|e| e.overall.n).unwrap_or(0);
    Some((
        evals
            .iter()
            .map(|e| MethodHeadline {
                method: e.method.clone(),
                accuracy: e.bin_average(|m| m.accuracy),
                norm_entropy: e.bin_average(|m| m.norm_entropy),
            })
            .collect(),
        n,
    ))
}

/// A stress setting's jobs in [`report_markdown`]: its name, scenario and setting, how many
/// jobs and how many done, and GRIT's (accuracy, entropy) of each with scored vehicles.
#[derive(Default)]
struct SettingRuns {
    name: String,
    scenario: String,
    setting: String,
    jobs: usize,
    done: usize,
    grit: Vec<(f64, f64)>,
}

/// `report.md`: the report for people. A table of every job (kind, scenario, seed, parameters,
/// status, headline result: accuracy and normalised entropy for eval, cosim and stress jobs,
/// tracks and arrivals for simulate jobs, the error for failed ones), then per stress setting
/// GRIT's accuracy and entropy averaged over its replicates (± SEM over replicates).
/// Deterministic: built from `report` and the specs only.
pub fn report_markdown(report: &Report, specs: &[JobSpec]) -> String {
    use std::fmt::Write as _;
    let by_id: BTreeMap<&str, &JobSpec> = specs.iter().map(|s| (s.id.as_str(), s)).collect();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Batch report\n\n{} done, {} failed, {} missing{}.\n",
        report.done,
        report.failed,
        report.missing,
        report
            .shard
            .as_ref()
            .map(|x| format!(" (shard {x})"))
            .unwrap_or_default()
    );
    let _ = writeln!(
        s,
        "| job | kind | scenario | seed | parameters | status | result |\n|---|---|---|---|---|---|---|"
    );
    // A table cell: backslashes first, so that an escaped `|` stays escaped; one line.
    let cell = |x: &str| {
        x.replace('\\', "\\\\")
            .replace('|', "\\|")
            .replace(['\r', '\n'], " ")
    };
    for j in &report.jobs {
        let params = by_id
            .get(j.id.as_str())
            .map(|sp| params_text(&sp.params))
            .unwrap_or_default();
        let result = match (&j.result, &j.error) {
            (Some(r), _) => match (eval_headline(r), r.get("summary")) {
                (Some((methods, _)), _) if methods.is_empty() => "no vehicle scored".to_string(),
                (Some((methods, n)), _) => {
                    let parts: Vec<String> = methods
                        .iter()
                        .map(|m| {
                            format!(
                                "{} accuracy {:.3}, entropy {:.3}",
                                m.method, m.accuracy, m.norm_entropy
                            )
                        })
                        .collect();
                    format!("{}; {n} samples", parts.join("; "))
                }
                (None, Some(sm)) => {
                    let g = |k: &str| sm.get(k).and_then(Value::as_u64).unwrap_or(0);
                    format!(
                        "{} tracks, {} arrived, {} teleports",
                        g("tracks"),
                        g("arrived"),
                        g("teleports")
                    )
                }
                (None, None) => String::new(),
            },
            (None, Some(e)) => clip_middle(e.lines().next().unwrap_or(""), REPORT_ERROR_CHARS),
            _ => "-".into(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            cell(&j.id),
            j.kind.as_str(),
            cell(&j.scenario),
            j.seed,
            cell(&params),
            j.status,
            cell(&result)
        );
    }
    // Stress settings, in job order: one group per (manifest entry, setting), named by its
    // jobs' id without the replicate (`<name>-g<setting>`).
    let mut groups: Vec<SettingRuns> = Vec::new();
    let mut group_of: BTreeMap<String, usize> = BTreeMap::new();
    let mut stress: Vec<(&ReportJob, &JobSpec)> = report
        .jobs
        .iter()
        .filter(|j| j.kind == JobKind::Stress)
        .filter_map(|j| Some((j, *by_id.get(j.id.as_str())?)))
        .collect();
    stress.sort_by_key(|(_, sp)| sp.index);
    for (j, sp) in stress {
        // The id without its seed part: `-r<replicate>`, or `-s<seed>` for explicit seeds.
        let name = match sp.replicate {
            Some(_) => sp.id.rsplit_once("-r").map_or(sp.id.as_str(), |x| x.0),
            None => sp
                .id
                .strip_suffix(&format!("-s{}", sp.seed))
                .unwrap_or(sp.id.as_str()),
        };
        let k = *group_of.entry(name.to_string()).or_insert_with(|| {
            let setting = sp
                .params
                .get("setting")
                .and_then(|x| serde_json::from_value::<crate::stress::Setting>(x.clone()).ok());
            groups.push(SettingRuns {
                name: name.to_string(),
                scenario: sp.scenario.clone(),
                setting: setting.map(|x| x.label()).unwrap_or_default(),
                ..Default::default()
            });
            groups.len() - 1
        });
        let g = &mut groups[k];
        g.jobs += 1;
        if j.status == "done" {
            g.done += 1;
        }
        if let Some((methods, _)) = j.result.as_ref().and_then(eval_headline) {
            if let Some(m) = methods.first() {
                g.grit.push((m.accuracy, m.norm_entropy));
            }
        }
    }
    if !groups.is_empty() {
        let _ = writeln!(
            s,
            "\n## Stress settings\n\nGRIT's accuracy and normalised entropy (bin means), averaged over the \
             setting's replicates with scored vehicles, ± SEM over replicates.\n\n\
             | settings | scenario | setting | replicates done | with samples | accuracy | entropy |\n\
             |---|---|---|---|---|---|---|"
        );
        for g in &groups {
            let acc: Vec<f64> = g.grit.iter().map(|x| x.0).filter(|x| x.is_finite()).collect();
            let ent: Vec<f64> = g.grit.iter().map(|x| x.1).filter(|x| x.is_finite()).collect();
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} of {} | {} | {} | {} |",
                cell(&g.name),
                cell(&g.scenario),
                cell(&g.setting),
                g.done,
                g.jobs,
                g.grit.len(),
                crate::eval::stat_text(crate::eval::mean_sem(&acc)),
                crate::eval::stat_text(crate::eval::mean_sem(&ent))
            );
        }
    }
    s
}

/// Runs a manifest's jobs (or one shard's) into `opts.out`; see the module docs. Returns the
/// run summary (also written to `summary.json`); failed jobs are in it, not an `Err`.
///
/// Before writing anything, refuses an `opts.out` whose `jobs/` holds directories of jobs the
/// manifest does not have ([`BatchError::ForeignJobs`]: the outputs of another manifest). The
/// same manifest (a resume, another shard), or one that adds jobs or changes the parameters of
/// its ids, passes; a changed job runs again.
pub fn run_batch(manifest: &Manifest, opts: &RunOptions) -> Result<RunSummary, BatchError> {
    let t0 = Instant::now();
    let out = &opts.out;
    // Held until the run returns: a second run into `out` is refused, not run beside this one.
    let _lock = lock_for_jobs(out, &manifest.jobs, &manifest.path)?;
    util::write_bytes_atomic(&out.join(JOBS_FILE), jobs_json(&manifest.jobs)?.as_bytes())?;
    // What the workers of a killed run into `out` left (no run uses it now: we hold the lock).
    let scratch = out.join(SCRATCH_DIR);
    match std::fs::remove_dir_all(&scratch) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(IoError::new(&scratch, e).into()),
        _ => {}
    }
    let mine = manifest.shard_jobs(opts.shard);
    let mut per_job: Vec<RunJob> = Vec::new();
    let mut pending: Vec<&JobSpec> = Vec::new();
    for spec in &mine {
        if finished(out, spec).is_some() {
            per_job.push(RunJob {
                id: spec.id.clone(),
                status: "skipped".into(),
                wall_s: 0.0,
                error: None,
            });
        } else {
            pending.push(spec);
        }
    }
    let dir = manifest_dir(&manifest.path);
    let dir = std::fs::canonicalize(&dir).unwrap_or(dir);
    let bar = indicatif::ProgressBar::new(pending.len() as u64);
    if opts.progress {
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "batch [{bar:40}] {pos}/{len} jobs ({elapsed}, eta {eta}) {msg}",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
    } else {
        // Not a terminal (a log file, a pipe, CI): a line per finished job instead.
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
        let w = opts.workers.max(1).min(pending.len());
        eprintln!(
            "batch: {} job{} to run ({} skipped) on {w} worker{}",
            pending.len(),
            if pending.len() == 1 { "" } else { "s" },
            mine.len() - pending.len(),
            if w == 1 { "" } else { "s" }
        );
    }
    let finished = AtomicUsize::new(0);
    let line = |r: &RunJob| {
        let k = finished.fetch_add(1, Ordering::SeqCst) + 1;
        match &r.error {
            None => format!(
                "[{k}/{}] job {} {} in {:.1} s",
                pending.len(),
                r.id,
                r.status,
                r.wall_s
            ),
            Some(e) => format!(
                "[{k}/{}] job {} failed: {}",
                pending.len(),
                r.id,
                e.lines().next().unwrap_or("")
            ),
        }
    };
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<RunJob>> = Mutex::new(Vec::new());
    let first_error: Mutex<Option<BatchError>> = Mutex::new(None);
    std::thread::scope(|s| {
        for _ in 0..opts.workers.max(1).min(pending.len()) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                if i >= pending.len() {
                    break;
                }
                let spec = pending[i];
                match run_one(spec, &dir, out, &opts.exe) {
                    Ok(r) => {
                        let l = line(&r);
                        if !opts.progress {
                            eprintln!("{l}");
                        } else if r.status == "failed" {
                            bar.println(l);
                        }
                        bar.set_message(r.id.clone());
                        results.lock().unwrap_or_else(|p| p.into_inner()).push(r);
                    }
                    Err(e) => {
                        // The batch directory failed (not the job): said now, as a finished
                        // job is, and returned once the other workers are done.
                        let l = format!(
                            "[{}/{}] job {}: the batch cannot go on: {e}",
                            finished.fetch_add(1, Ordering::SeqCst) + 1,
                            pending.len(),
                            spec.id
                        );
                        if opts.progress {
                            bar.println(l);
                        } else {
                            eprintln!("{l}");
                        }
                        first_error
                            .lock()
                            .unwrap_or_else(|p| p.into_inner())
                            .get_or_insert(e);
                    }
                }
                bar.inc(1);
            });
        }
    });
    bar.finish_and_clear();
    // Empty by now unless a worker's files could not be removed; not an error of the run.
    let _ = std::fs::remove_dir_all(&scratch);
    if let Some(e) = first_error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    per_job.extend(results.into_inner().unwrap_or_else(|p| p.into_inner()));
    per_job.sort_by(|a, b| a.id.cmp(&b.id));
    let report = build_report(out, &manifest.jobs, &mine, opts.shard)?;
    write_json(&out.join(REPORT_FILE), &report)?;
    util::write_bytes_atomic(
        &out.join(REPORT_MD_FILE),
        report_markdown(&report, &manifest.jobs).as_bytes(),
    )?;
    let count = |s: &str| per_job.iter().filter(|j| j.status == s).count();
    let summary = RunSummary {
        shard: opts.shard.map(|s| s.to_string()),
        // The workers started: no more than the jobs that ran (none when every job is skipped).
        workers: opts.workers.max(1).min(pending.len()),
        jobs: mine.len(),
        done: count("done"),
        skipped: count("skipped"),
        failed: count("failed"),
        wall_s: t0.elapsed().as_secs_f64(),
        // `+ 0.0`: an empty sum of f64 is −0, which would print as "-0.00 s".
        job_wall_s: per_job.iter().map(|j| j.wall_s).sum::<f64>() + 0.0,
        per_job,
    };
    write_json(&out.join(SUMMARY_FILE), &summary)?;
    Ok(summary)
}

/// Runs one job in a worker process; I/O errors of the batch directory are `Err`, the job's
/// own failure is a `failed` [`RunJob`].
fn run_one(spec: &JobSpec, manifest_dir: &Path, out: &Path, exe: &Path) -> Result<RunJob, BatchError> {
    let t0 = Instant::now();
    let dir = job_dir(out, &spec.id);
    if dir.exists() {
        std::fs::remove_dir_all(&dir).map_err(|e| IoError::new(&dir, e))?;
    }
    std::fs::create_dir_all(&dir).map_err(|e| IoError::new(&dir, e))?;
    let req = WorkerRequest {
        spec: spec.clone(),
        scenario_path: spec.scenario_is_file.then(|| manifest_dir.join(&spec.scenario)),
        out: std::fs::canonicalize(&dir).unwrap_or(dir.clone()),
        manifest_dir: manifest_dir.to_path_buf(),
    };
    let job = worker::Job {
        kind: WORKER_KIND.into(),
        params: serde_json::to_value(&req).map_err(|e| BatchError::Dir {
            path: dir.clone(),
            message: e.to_string(),
        })?,
    };
    let pool = WorkerPool::new(exe, 1)
        .worker_args(vec!["batch".into(), "worker".into()])
        // Absolute: the workers' TMPDIR, given to SUMO in file names.
        .scratch_dir(std::path::absolute(out.join(SCRATCH_DIR)).unwrap_or_else(|_| out.join(SCRATCH_DIR)));
    let outcome = pool.run(std::slice::from_ref(&job)).pop().unwrap_or_else(|| {
        Err(JobFailure {
            error: "job was not run".into(),
            exit_code: None,
            stderr_tail: String::new(),
        })
    });
    let wall_s = t0.elapsed().as_secs_f64();
    let reply = outcome.and_then(|v| {
        let result = v.get("result").cloned();
        match result {
            Some(r) => Ok((r, v.get("timing").cloned().unwrap_or(Value::Null))),
            None => Err(JobFailure {
                error: format!("worker reply has no result: {v}"),
                exit_code: None,
                stderr_tail: String::new(),
            }),
        }
    });
    match reply {
        Ok((result, timing)) => {
            write_json(
                &dir.join(TIMING_FILE),
                &serde_json::json!({ "wall_s": wall_s, "worker": timing }),
            )?;
            write_json(
                &dir.join(RESULT_FILE),
                &JobResult {
                    id: spec.id.clone(),
                    spec_hash: spec.spec_hash(),
                    result,
                },
            )?;
            Ok(RunJob {
                id: spec.id.clone(),
                status: "done".into(),
                wall_s,
                error: None,
            })
        }
        Err(f) => {
            write_json(
                &dir.join(FAILURE_FILE),
                &JobFailureRecord {
                    id: spec.id.clone(),
                    spec_hash: spec.spec_hash(),
                    error: f.error.clone(),
                    exit_code: f.exit_code,
                    stderr_tail: f.stderr_tail.clone(),
                },
            )?;
            Ok(RunJob {
                id: spec.id.clone(),
                status: "failed".into(),
                wall_s,
                error: Some(f.to_string()),
            })
        }
    }
}

/// What [`merge`] did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MergeSummary {
    /// The directories merged.
    pub sources: Vec<PathBuf>,
    /// The merged report's counts.
    pub done: usize,
    /// Failed jobs.
    pub failed: usize,
    /// Jobs found in no directory.
    pub missing: usize,
    /// `result.json` files of the shards that could not be used (malformed, empty,
    /// unreadable, or for another spec of the job), in job order, then directory order. A job whose
    /// only result is one of these counts as missing; `grit batch` on that shard runs it
    /// again.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unreadable: Vec<UnreadableResult>,
    /// The ids of the failed jobs, in job order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failed_jobs: Vec<String>,
    /// The ids of the jobs found in no directory, in job order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub missing_jobs: Vec<String>,
    /// Job directories of the shards that hold neither a result nor a failure record (a run
    /// killed mid-job, or one still running), in job order, then directory order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub partial: Vec<PathBuf>,
}

/// A `result.json` that [`merge`] could not use.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnreadableResult {
    /// The file.
    pub path: PathBuf,
    /// The job it belongs to.
    pub job: String,
    /// What is wrong with it (for malformed JSON, with the line and column).
    pub message: String,
    /// Whether the job was done in another directory (and so is not missing).
    pub done_elsewhere: bool,
}

/// What is wrong with the `result.json` of `spec` in `dir`, when there is one that
/// [`finished`] does not accept.
fn result_problem(dir: &Path, spec: &JobSpec) -> Option<(PathBuf, String)> {
    let p = job_dir(dir, &spec.id).join(RESULT_FILE);
    if !p.exists() {
        return None;
    }
    let problem = match read_json::<JobResult>(&p) {
        Err(BatchError::Dir { message, .. }) => message,
        Err(e) => e.to_string(),
        Ok(r) if r.id != spec.id => format!("is the result of job '{}', not '{}'", r.id, spec.id),
        Ok(r) if r.spec_hash != spec.spec_hash() => {
            "is the result of another spec of the job (a stale spec hash)".to_string()
        }
        Ok(r) => files_problem(&job_dir(dir, &spec.id), &r)?,
    };
    Some((p, problem))
}

fn copy_dir(from: &Path, to: &Path) -> Result<(), BatchError> {
    std::fs::create_dir_all(to).map_err(|e| IoError::new(to, e))?;
    let mut entries: Vec<_> = std::fs::read_dir(from)
        .map_err(|e| IoError::new(from, e))?
        .filter_map(|e| e.ok())
        .collect();
    entries.sort_by_key(|e| e.file_name());
    // result.json last, so a half-copied job directory is not "done".
    entries.sort_by_key(|e| e.file_name() == RESULT_FILE);
    for e in entries {
        let p = e.path();
        let name = e.file_name();
        if name.to_string_lossy().starts_with('.') {
            continue;
        }
        // A link to a directory is not followed: a job's directory holds what grit wrote (no
        // links), and a link to a directory above it would be copied into itself without end.
        let link = e.file_type().is_ok_and(|t| t.is_symlink());
        if p.is_dir() && link {
            return Err(BatchError::Dir {
                path: p,
                message: "a symbolic link to a directory: a job's directory holds the files grit wrote, so it is not merged"
                    .into(),
            });
        } else if p.is_dir() {
            copy_dir(&p, &to.join(&name))?;
        } else {
            let bytes = std::fs::read(&p).map_err(|e| IoError::new(&p, e))?;
            util::write_bytes_atomic(&to.join(&name), &bytes)?;
        }
    }
    Ok(())
}

/// Joins shard directories into `out`: checks they share one `jobs.json`, copies each job's
/// directory (a done one wins over a failed one) and writes `jobs.json`, `report.json` (the
/// same bytes as an unsharded run's) and `summary.json`. Like [`run_batch`], refuses an `out`
/// holding job directories that are not jobs of the shards' manifest
/// ([`BatchError::ForeignJobs`]) before writing anything. A malformed `jobs.json` is an error
/// naming the file, line and column; a `result.json` that cannot be used is listed, with its
/// file, in the summary ([`MergeSummary::unreadable`]; `grit batch merge` prints a warning
/// for each).
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<MergeSummary, BatchError> {
    let Some(first) = dirs.first() else {
        return Err(BatchError::Dir {
            path: out.to_path_buf(),
            message: "no directories to merge".into(),
        });
    };
    // One directory named twice (or by two paths) would merge nothing twice: a mistake for
    // another shard's directory.
    for (i, d) in dirs.iter().enumerate() {
        let c = canonical(d);
        if let Some(e) = dirs[..i].iter().find(|e| canonical(e) == c) {
            return Err(BatchError::Dir {
                path: d.clone(),
                message: format!(
                    "given twice (also as {}): each shard's directory is merged once",
                    e.display()
                ),
            });
        }
    }
    // Each directory must be a batch's output: a typo or another directory is named as such,
    // not as a missing jobs.json.
    for d in dirs {
        let message = if !d.exists() {
            "no such directory"
        } else if !d.is_dir() {
            "not a directory"
        } else if !d.join(JOBS_FILE).exists() {
            "not a grit batch output directory: it has no jobs.json (written by `grit batch MANIFEST --out DIR`)"
        } else {
            continue;
        };
        return Err(BatchError::Dir {
            path: d.clone(),
            message: message.into(),
        });
    }
    let first_jobs = util::read_to_string(&first.join(JOBS_FILE))?;
    // Every jobs.json must parse before they are compared: a malformed one is reported as
    // such, not as another manifest's.
    let jobs: Vec<JobSpec> = read_json(&first.join(JOBS_FILE))?;
    for d in &dirs[1..] {
        let p = d.join(JOBS_FILE);
        let _: Vec<JobSpec> = read_json(&p)?;
        if util::read_to_string(&p)? != first_jobs {
            return Err(BatchError::Dir {
                path: p,
                message: format!(
                    "differs from {}: the shards come from different manifests",
                    first.join(JOBS_FILE).display()
                ),
            });
        }
    }
    // A shard still being run would be merged with jobs missing that are only not done yet;
    // the shards are held (shared) until the merge ends, so that no run starts into one.
    // The output is locked as a run locks it, also when it is one of the shards.
    let out_c = canonical(out);
    let mut _held = Vec::new();
    for d in dirs.iter().filter(|d| canonical(d) != out_c) {
        let Ok(h) = hold_shared(d) else {
            return Err(BatchError::Dir {
                path: d.clone(),
                message: format!(
                    "a grit batch is still running into this directory (it holds {LOCK_FILE}): \
                     merge it once it has ended"
                ),
            });
        };
        _held.push(h);
    }
    // The merge writes into `out` as a run does: not while a run (or a merge) holds it.
    let _lock = lock_for_jobs(out, &jobs, &first.join(JOBS_FILE))?;
    let mut unreadable = Vec::new();
    let mut partial = Vec::new();
    for spec in &jobs {
        let done = dirs.iter().find(|d| finished(d, spec).is_some());
        for d in dirs {
            let jd = job_dir(d, &spec.id);
            if jd.is_dir() && !jd.join(RESULT_FILE).exists() && !jd.join(FAILURE_FILE).exists() {
                partial.push(jd);
            }
            if let Some((path, message)) = result_problem(d, spec) {
                unreadable.push(UnreadableResult {
                    path,
                    job: spec.id.clone(),
                    message,
                    done_elsewhere: done.is_some(),
                });
            }
        }
        let src = done.or_else(|| dirs.iter().find(|d| failure(d, spec).is_some()));
        if let Some(src) = src {
            let from = job_dir(src, &spec.id);
            let to = job_dir(out, &spec.id);
            if std::fs::canonicalize(&from).ok() != std::fs::canonicalize(&to).ok() {
                if to.exists() {
                    std::fs::remove_dir_all(&to).map_err(|e| IoError::new(&to, e))?;
                }
                copy_dir(&from, &to)?;
            }
        }
    }
    util::write_bytes_atomic(&out.join(JOBS_FILE), first_jobs.as_bytes())?;
    let refs: Vec<&JobSpec> = jobs.iter().collect();
    let report = build_report(out, &jobs, &refs, None)?;
    write_json(&out.join(REPORT_FILE), &report)?;
    util::write_bytes_atomic(
        &out.join(REPORT_MD_FILE),
        report_markdown(&report, &jobs).as_bytes(),
    )?;
    let summary = MergeSummary {
        sources: dirs.to_vec(),
        done: report.done,
        failed: report.failed,
        missing: report.missing,
        unreadable,
        failed_jobs: ids_in_job_order(&report, "failed"),
        missing_jobs: ids_in_job_order(&report, "missing"),
        partial,
    };
    write_json(&out.join(SUMMARY_FILE), &summary)?;
    Ok(summary)
}

/// The ids of a report's jobs with `status`, in job order.
fn ids_in_job_order(report: &Report, status: &str) -> Vec<String> {
    report
        .jobs
        .iter()
        .filter(|j| j.status == status)
        .map(|j| j.id.clone())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Manifest, BatchError> {
        Manifest::parse(Path::new("m.toml"), text)
    }

    /// One simulate job, id `x-s1`.
    const JOB_X: &str =
        "[[jobs]]\nname = \"x\"\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [1]\n";

    /// A stress job's result with `vehicles` scored vehicles, the first `right` of them
    /// predicted right in every bin.
    fn stress_result(vehicles: u32, right: usize) -> Value {
        let samples: Vec<crate::eval::SamplePosterior> = (0..=10)
            .flat_map(|k| {
                (0..vehicles).map(move |a| crate::eval::SamplePosterior {
                    episode: 1,
                    agent_id: a,
                    frame_id: k,
                    fraction_observed: k as f64 / 10.0,
                    true_goal: if (a as usize) < right { 0 } else { 1 },
                    true_goal_type: crate::scenario::GoalType::StraightOn,
                    goals: vec![0, 1],
                    goal_types: vec![crate::scenario::GoalType::StraightOn; 2],
                    probs: vec![0.75, 0.25],
                })
            })
            .collect();
        let e = crate::eval::evaluate("GRIT", &samples).unwrap();
        serde_json::json!({ "evals": [e] })
    }

    #[test]
    fn a_merges_hold_on_a_shard_keeps_a_run_out_and_a_run_keeps_the_merge_out() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path().join("shard");
        // No lock file: nothing to hold, nothing refused.
        assert!(matches!(hold_shared(&d), Ok(None)));
        let run = lock_out_dir(&d).unwrap().expect("locks on this file system");
        assert!(hold_shared(&d).is_err(), "a running batch's directory is refused");
        drop(run);
        let held = hold_shared(&d).unwrap().expect("held");
        assert!(
            matches!(lock_out_dir(&d), Err(BatchError::Busy(_))),
            "no run starts meanwhile"
        );
        // Two merges may read one shard at once.
        assert!(hold_shared(&d).unwrap().is_some());
        drop(held);
        assert!(lock_out_dir(&d).unwrap().is_some());
    }

    #[test]
    fn long_errors_keep_their_start_and_cause_in_the_report() {
        assert_eq!(clip_middle("short", 160), "short");
        let exact = "x".repeat(160);
        assert_eq!(clip_middle(&exact, 160), exact);
        // A path long enough to push the file name and the cause past the first 160 characters.
        let dir = format!("/tmp/{}", "deep/".repeat(40));
        let e = format!(
            "simulating scenario 'broken_net' ({dir}scenario.toml) with seed 1: {dir}broken.net.xml: \
             malformed XML: invalid name token (line 5, column 1)"
        );
        let c = clip_middle(&e, 160);
        assert_eq!(c.chars().count(), 160, "{c}");
        assert!(c.starts_with("simulating scenario 'broken_net'"), "{c}");
        assert!(
            c.ends_with("broken.net.xml: malformed XML: invalid name token (line 5, column 1)"),
            "{c}"
        );
        assert!(c.contains(" … "), "{c}");
    }

    #[test]
    fn markdown_report_rows_and_stress_settings() {
        let m = parse(
            "[[jobs]]\nname = \"st\"\nkind = \"stress\"\nscenario = \"t_junction\"\nreplicates = 3\n\
             [jobs.params]\nsweep = [\"density=10,2\"]\nduration = 5.0\n",
        )
        .unwrap();
        assert_eq!(m.jobs.len(), 6);
        // Written to JSON and read back, as a worker's result.json is (NaN becomes null).
        let through_json =
            |v: Value| serde_json::from_str::<Value>(&serde_json::to_string(&v).unwrap()).unwrap();
        // The jobs in index order, whatever the expansion's order of settings and replicates.
        let mut order: Vec<&JobSpec> = m.jobs.iter().collect();
        order.sort_by_key(|sp| (sp.id.clone(), sp.index));
        let outcome = |id: &str| -> (Option<Value>, Option<String>) {
            match id {
                // density 10: right 4/4 and 2/4 of the time, and one run without scored vehicles.
                "st-g00-r00" => (Some(stress_result(4, 4)), None),
                "st-g00-r01" => (Some(stress_result(4, 2)), None),
                "st-g00-r02" => (Some(serde_json::json!({ "evals": [] })), None),
                // density 2: one scored vehicle (undefined SEMs), one failure, right 1/4.
                "st-g01-r00" => (Some(through_json(stress_result(1, 1))), None),
                "st-g01-r01" => (None, Some("SUMO: boom \\| bad\r\nsecond line".into())),
                _ => (Some(stress_result(4, 1)), None),
            }
        };
        let report = Report {
            jobs_sha256: String::new(),
            shard: None,
            done: 5,
            failed: 1,
            missing: 0,
            jobs: order
                .iter()
                .map(|sp| {
                    let (result, error) = outcome(&sp.id);
                    ReportJob {
                        id: sp.id.clone(),
                        index: sp.index,
                        kind: sp.kind,
                        scenario: sp.scenario.clone(),
                        seed: sp.seed,
                        status: if error.is_some() { "failed" } else { "done" }.into(),
                        result,
                        error,
                    }
                })
                .collect(),
        };
        let md = report_markdown(&report, &m.jobs);
        assert!(md.contains("5 done, 1 failed, 0 missing."), "{md}");
        let row = |id: &str| {
            md.lines()
                .find(|l| l.starts_with(&format!("| {id} |")))
                .unwrap_or_else(|| panic!("no row {id} in\n{md}"))
                .to_string()
        };
        let r0 = row("st-g00-r00");
        assert!(r0.contains("density=10") && !r0.contains("sweep"), "{r0}");
        assert!(
            r0.contains("GRIT accuracy 1.000") && r0.contains("44 samples"),
            "{r0}"
        );
        assert!(row("st-g00-r02").contains("| done | no vehicle scored |"));
        // A single scored vehicle: NaN SEMs came back from JSON as null, the row still has its
        // accuracy.
        assert!(
            row("st-g01-r00").contains("GRIT accuracy 1.000") && row("st-g01-r00").contains("11 samples")
        );
        // The failed job: its error's first line, the backslash and separator escaped.
        let r = row("st-g01-r01");
        assert!(
            r.contains("| failed |") && r.contains("SUMO: boom \\\\\\| bad") && !r.contains("second"),
            "{r}"
        );
        assert_eq!(r.matches(" | ").count(), 6, "{r}");
        // Per setting, in job order (density 10 before 2), the mean over the replicates with
        // samples ± SEM: (1 + 0.5) / 2 = 0.75 ± 0.25.
        let section = &md[md.find("## Stress settings").unwrap()..];
        let settings: Vec<&str> = section.lines().filter(|l| l.starts_with("| st-g0")).collect();
        assert_eq!(settings.len(), 2, "{md}");
        assert!(
            settings[0].starts_with("| st-g00 | t_junction | density=10,sigma="),
            "{}",
            settings[0]
        );
        assert!(
            settings[0].contains("| 3 of 3 | 2 | 0.750 ± 0.250 |"),
            "{}",
            settings[0]
        );
        assert!(
            settings[1].starts_with("| st-g01 | t_junction | density=2,sigma="),
            "{}",
            settings[1]
        );
        assert!(
            settings[1].contains("| 2 of 3 | 2 | 0.625 ± 0.375 |"),
            "{}",
            settings[1]
        );
    }

    #[test]
    fn a_malformed_table_header_is_named_by_its_entry_and_line() {
        // `[[jobs]` (one bracket missing): the entry it would have opened and the line, not a
        // key made of the brackets (`jobs][0]`).
        let job = "kind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [1]\n";
        for (text, want) in [
            (
                format!("[[jobs]\n{job}"),
                "m.toml: jobs[0]: unclosed array table, expected `]` (line 1)",
            ),
            (
                format!("[[jobs]]\n{job}[[jobs]\n{job}"),
                "m.toml: jobs[1]: unclosed array table, expected `]` (line 5)",
            ),
            (
                format!("[[jobs]]\n{job}[jobs.params\nduration = 5.0\n"),
                "m.toml: jobs[0].params: unclosed table, expected `]` (line 5)",
            ),
        ] {
            let e = parse(&text).unwrap_err().to_string();
            assert_eq!(e, want, "{text}");
        }
        // A dotted header whose parent is no array of tables is named as written.
        let e = parse(&format!("[[jobs]]\n{job}[extra.thing]\nx = 1\n"))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "m.toml: extra.thing: unknown field `extra`, expected `base_seed` or `jobs` (line 5)"
        );
        // A header without a readable name: the error is the file's, with its line.
        let e = parse(&format!("[[]]\n{job}")).unwrap_err().to_string();
        assert!(
            e.starts_with("m.toml: (file): ") && e.ends_with("(line 1)"),
            "{e}"
        );
    }

    #[test]
    fn json_manifests_expand_as_toml_ones() {
        let toml = "base_seed = 7\n[[jobs]]\nname = \"st\"\nkind = \"stress\"\nscenario = \"t_junction\"\n\
                    replicates = 2\n[jobs.params]\nsweep = [\"density=1,2\"]\nduration = 5.0\nevery = 5\n\
                    [[jobs]]\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [3]\n\
                    [jobs.params]\nduration = 40.0\nper_arm = { west = 300.0 }\n";
        let json = r#"{"base_seed": 7, "jobs": [
            {"name": "st", "kind": "stress", "scenario": "t_junction", "replicates": 2,
             "params": {"sweep": ["density=1,2"], "duration": 5.0, "every": 5}},
            {"kind": "simulate", "scenario": "t_junction", "seeds": [3],
             "params": {"duration": 40.0, "per_arm": {"west": 300.0}}}]}"#;
        let a = parse(toml).unwrap();
        let b = Manifest::parse(Path::new("m.JSON"), json).unwrap();
        assert_eq!(a.jobs, b.jobs);
        assert_eq!(a.base_seed, b.base_seed);
        // Errors name the file and say where (JSON's line and column).
        let e = Manifest::parse(Path::new("m.json"), "{\"jobs\": [\n  {\"kind\": \"simulate\",}]}")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("m.json: (file): ") && e.contains("line 2"), "{e}");
        let e = Manifest::parse(Path::new("m.json"), r#"{"jobs": [], "extra": 1}"#)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("m.json: extra: unknown key"), "{e}");
        // Errors in an entry name it, and a null names its key.
        let e = Manifest::parse(
            Path::new("m.json"),
            r#"{"jobs": [{"kind": "simulate", "scenario": "t_junction", "seeds": [1], "parms": {}}]}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("m.json: jobs[0]: unknown field `parms`"), "{e}");
        let e = Manifest::parse(
            Path::new("m.json"),
            r#"{"jobs": [{"kind": "simulate", "scenario": "t_junction", "seeds": [1], "params": {"duration": null}}]}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("m.json: jobs[0].params.duration: null is not a value here"),
            "{e}"
        );
        // A null inside a list is named by its index.
        let e = Manifest::parse(
            Path::new("m.json"),
            r#"{"jobs": [{"kind": "simulate", "scenario": "t_junction", "seeds": [1, null]}]}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("m.json: jobs[0].seeds[1]: null is not a value here"),
            "{e}"
        );
        // A key given twice is refused, as TOML refuses it, not the last one taken.
        let twice = |text: &str| {
            Manifest::parse(Path::new("m.json"), text)
                .unwrap_err()
                .to_string()
        };
        let e = twice(
            "{\"jobs\": [{\"kind\": \"simulate\", \"scenario\": \"t_junction\", \"seeds\": [1],\n              \"params\": {\"duration\": 20, \"duration\": 40}}]}",
        );
        assert!(
            e.starts_with("m.json: jobs[0].params.duration: given twice in one object (line 2"),
            "{e}"
        );
        let e = twice(r#"{"base_seed": 1, "base_seed": 2, "jobs": []}"#);
        assert!(e.starts_with("m.json: base_seed: given twice"), "{e}");
        let e = twice(
            r#"{"jobs": [{}, {"kind": "simulate", "scenario": "t_junction", "seeds": [1],
                "params": {"per_arm": {"west": 100, "west": 5}}}]}"#,
        );
        assert!(
            e.starts_with("m.json: jobs[1].params.per_arm.west: given twice"),
            "{e}"
        );
        // The same key in two objects is no duplicate.
        Manifest::parse(
            Path::new("m.json"),
            r#"{"jobs": [{"kind": "simulate", "scenario": "t_junction", "seeds": [1], "params": {"duration": 20}},
                         {"kind": "simulate", "scenario": "t_junction", "seeds": [2], "params": {"duration": 20}}]}"#,
        )
        .unwrap();
    }

    #[test]
    fn stress_settings_group_explicit_seeds_too() {
        let m = parse(
            "[[jobs]]\nname = \"st\"\nkind = \"stress\"\nscenario = \"t_junction\"\nseeds = [1, 2]\n\
             [jobs.params]\nsweep = [\"density=10,2\"]\nduration = 5.0\n",
        )
        .unwrap();
        let ids: Vec<&str> = m.jobs.iter().map(|j| j.id.as_str()).collect();
        assert_eq!(ids, ["st-g00-s1", "st-g00-s2", "st-g01-s1", "st-g01-s2"]);
        let report = Report {
            jobs_sha256: String::new(),
            shard: None,
            done: 4,
            failed: 0,
            missing: 0,
            jobs: m
                .jobs
                .iter()
                .map(|sp| ReportJob {
                    id: sp.id.clone(),
                    index: sp.index,
                    kind: sp.kind,
                    scenario: sp.scenario.clone(),
                    seed: sp.seed,
                    status: "done".into(),
                    result: Some(stress_result(4, if sp.seed == 1 { 4 } else { 2 })),
                    error: None,
                })
                .collect(),
        };
        let md = report_markdown(&report, &m.jobs);
        let section = &md[md.find("## Stress settings").unwrap()..];
        let settings: Vec<&str> = section.lines().filter(|l| l.starts_with("| st-")).collect();
        assert_eq!(settings.len(), 2, "{md}");
        for (row, name) in settings.iter().zip(["st-g00", "st-g01"]) {
            assert!(row.starts_with(&format!("| {name} |")), "{row}");
            assert!(row.contains("| 2 of 2 | 2 | 0.750 ± 0.250 |"), "{row}");
        }
    }

    #[test]
    fn expansion_ids_and_seeds_are_stable() {
        let m = parse(
            "base_seed = 7\n[[jobs]]\nkind = \"simulate\"\nscenario = \"t_junction\"\nreplicates = 2\n\
             [jobs.params]\nduration = 5.0\n[[jobs]]\nname = \"x\"\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [3, 4]\n",
        )
        .unwrap();
        let ids: Vec<_> = m.jobs.iter().map(|j| j.id.as_str()).collect();
        assert_eq!(
            ids,
            [
                "j0-simulate-t_junction-r00",
                "j0-simulate-t_junction-r01",
                "x-s3",
                "x-s4"
            ]
        );
        assert_eq!(m.jobs[0].seed, derive_seed(7, "t_junction", 0, 0));
        assert_ne!(m.jobs[0].seed, m.jobs[1].seed);
        assert_ne!(
            derive_seed(7, "t_junction", 0, 0),
            derive_seed(8, "t_junction", 0, 0)
        );
        assert!(m.jobs[0].seed <= 0x7fff_ffff);
        assert_eq!(m.jobs[3].seed, 4);
        assert_eq!(m.jobs[0].params["duration"], 5.0);
        let again = parse(
            "base_seed = 7\n[[jobs]]\nkind = \"simulate\"\nscenario = \"t_junction\"\nreplicates = 2\n\
             [jobs.params]\nduration = 5.0\n",
        )
        .unwrap();
        assert_eq!(again.jobs[1], m.jobs[1]);
    }

    #[test]
    fn shards_partition_the_jobs() {
        let m = parse("[[jobs]]\nkind = \"simulate\"\nscenario = \"t_junction\"\nreplicates = 5\n").unwrap();
        let s0 = m.shard_jobs(Some("0/2".parse().unwrap()));
        let s1 = m.shard_jobs(Some("1/2".parse().unwrap()));
        assert_eq!(s0.iter().map(|j| j.index).collect::<Vec<_>>(), [0, 2, 4]);
        assert_eq!(s1.iter().map(|j| j.index).collect::<Vec<_>>(), [1, 3]);
        assert!("2/2".parse::<Shard>().is_err());
        assert!("1/0".parse::<Shard>().is_err());
        assert!("a/2".parse::<Shard>().is_err());
    }

    fn key_of(text: &str) -> String {
        match parse(text) {
            Err(BatchError::Manifest { key, .. }) => key,
            other => panic!("expected a manifest error, got {other:?}"),
        }
    }

    #[test]
    fn ids_differing_only_in_case_and_the_stress_keys_offered() {
        let job = |name: &str| {
            format!(
                "[[jobs]]\nname = \"{name}\"\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [1]\n"
            )
        };
        let e = parse(&format!("{}{}", job("x"), job("X")))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("jobs[1].seeds: job id 'X-s1' differs only in case from 'x-s1' of jobs[0].seeds"),
            "{e}"
        );
        parse(&format!("{}{}", job("x"), job("y"))).unwrap();
        // An unknown stress parameter: the keys a user may write, not the expansion's `setting`.
        let e = parse(
            "[[jobs]]\nkind = \"stress\"\nscenario = \"t_junction\"\nseeds = [1]\n\
             [jobs.params]\nsweep = [\"density=1\"]\nwarp = 3\n",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("jobs[0].params.warp: unknown field `warp`, expected one of `model`, `every`, `duration`, `sweep`")
                && !e.contains("setting"),
            "{e}"
        );
    }

    #[test]
    fn errors_name_the_key() {
        let base = "[[jobs]]\nkind = \"simulate\"\nscenario = \"t_junction\"\nreplicates = 1\n";
        assert_eq!(key_of(&base.replace("simulate", "flyby")), "jobs[0].kind");
        assert_eq!(key_of(&base.replace("t_junction", "nowhere")), "jobs[0].scenario");
        assert_eq!(
            key_of(&format!(
                "{base}[[jobs]]\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [1]\nbogus = 1\n"
            )),
            "jobs[1].bogus"
        );
        assert_eq!(
            key_of(&format!("{base}[jobs.params]\nsigma = 3.0\n")),
            "jobs[0].params.sigma"
        );
        assert_eq!(
            key_of(&format!("{base}[jobs.params]\nwarp = 3.0\n")),
            "jobs[0].params.warp"
        );
        assert_eq!(
            key_of(&base.replace("replicates = 1", "replicates = 0")),
            "jobs[0].replicates"
        );
        assert_eq!(key_of(&base.replace("replicates = 1", "")), "jobs[0].seeds");
        let named = base.replace("replicates = 1", "seeds = [2]\nname = \"a\"");
        assert_eq!(key_of(&format!("{named}{named}")), "jobs[1].seeds");
    }

    #[test]
    fn an_eval_jobs_data_must_be_a_directory() {
        // A model of the site (one tree and its prior: this checks the manifest, not a run).
        let tmp = tempfile::tempdir().unwrap();
        let model = tmp.path().join("heckstrasse.json");
        let mut v: Value =
            serde_json::from_str(&std::fs::read_to_string("models/t_junction.json").unwrap()).unwrap();
        v["scenario"] = "heckstrasse".into();
        let site = Scenario::by_name("heckstrasse").unwrap();
        let mut tree = v["trees"][0].clone();
        tree["goal"] = 0.into();
        tree["goal_type"] = serde_json::to_value(site.goals[0].types[0]).unwrap();
        v["trees"] = Value::Array(vec![tree]);
        v["priors"] = serde_json::json!([{
            "goal": 0, "goal_type": site.goals[0].types[0], "prior": 1.0
        }]);
        std::fs::write(&model, v.to_string()).unwrap();
        let entry = |data: &str| {
            format!(
                "[[jobs]]\nkind = \"eval\"\nscenario = \"heckstrasse\"\nseeds = [31]\n\
                 [jobs.params]\nmodel = {:?}\ndata = {data:?}\n",
                model.to_str().unwrap()
            )
        };
        let e = parse(&entry("no/such/dir")).unwrap_err().to_string();
        assert_eq!(e, "m.toml: jobs[0].params.data: ./no/such/dir is not a directory");
        // A file is not a directory either; a directory is taken.
        let e = parse(&entry("Cargo.toml")).unwrap_err().to_string();
        assert_eq!(e, "m.toml: jobs[0].params.data: ./Cargo.toml is not a directory");
        let m = parse(&entry("src")).unwrap();
        assert_eq!(m.jobs.len(), 1);
    }

    #[test]
    fn a_jobs_files_are_hashed_without_hidden_files_or_the_batchs_own() {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        for name in [
            ".partial.tmp",
            RESULT_FILE,
            FAILURE_FILE,
            TIMING_FILE,
            "a.csv",
            "b.json",
        ] {
            std::fs::write(d.join(name), name).unwrap();
        }
        std::fs::create_dir(d.join("plots")).unwrap();
        let h = file_hashes(d).unwrap();
        assert_eq!(h.keys().collect::<Vec<_>>(), ["a.csv", "b.json"]);
        assert_eq!(h["a.csv"], util::sha256_hex(b"a.csv"));
    }

    #[test]
    fn a_failure_counts_only_for_the_spec_it_was_recorded_for() {
        let job = |duration: u32| {
            format!(
                "[[jobs]]\nname = \"x\"\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [1]\n\
                 [jobs.params]\nduration = {duration}.0\n"
            )
        };
        let (a, b) = (parse(&job(20)).unwrap(), parse(&job(40)).unwrap());
        let (a, b) = (&a.jobs[0], &b.jobs[0]);
        assert_eq!(a.id, b.id);
        assert_ne!(a.spec_hash(), b.spec_hash());
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path();
        std::fs::create_dir_all(job_dir(out, &a.id)).unwrap();
        let record = JobFailureRecord {
            id: a.id.clone(),
            spec_hash: a.spec_hash(),
            error: "boom".into(),
            exit_code: Some(1),
            stderr_tail: String::new(),
        };
        write_json(&job_dir(out, &a.id).join(FAILURE_FILE), &record).unwrap();
        assert_eq!(failure(out, a).map(|r| r.error), Some("boom".to_string()));
        // The same id with other parameters (the manifest was edited): not its failure.
        assert!(failure(out, b).is_none());
        // Nor a record of another id left in its directory.
        let other = JobFailureRecord {
            id: "y-s1".into(),
            ..record
        };
        write_json(&job_dir(out, &a.id).join(FAILURE_FILE), &other).unwrap();
        assert!(failure(out, a).is_none());
    }

    #[test]
    fn foreign_job_directories_are_listed_and_an_unreadable_jobs_dir_is_an_error() {
        let m = parse(JOB_X).unwrap();
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path();
        // No jobs directory yet: nothing foreign.
        assert!(foreign_job_dirs(out, &m.jobs).unwrap().is_empty());
        std::fs::create_dir_all(out.join("jobs/x-s1")).unwrap();
        std::fs::create_dir_all(out.join("jobs/z-s2")).unwrap();
        std::fs::create_dir_all(out.join("jobs/a-s9")).unwrap();
        std::fs::create_dir_all(out.join("jobs/.tmp-x")).unwrap();
        std::fs::write(out.join("jobs/notes.txt"), "").unwrap();
        assert_eq!(foreign_job_dirs(out, &m.jobs).unwrap(), ["a-s9", "z-s2"]);
        // `jobs` a file: an error naming it, not "nothing foreign".
        let tmp2 = tempfile::tempdir().unwrap();
        std::fs::write(tmp2.path().join("jobs"), "").unwrap();
        let e = foreign_job_dirs(tmp2.path(), &m.jobs).unwrap_err().to_string();
        assert!(e.contains(&tmp2.path().join("jobs").display().to_string()), "{e}");
    }

    #[test]
    fn a_result_of_another_job_or_spec_is_named_as_such() {
        let m = parse(JOB_X).unwrap();
        let spec = &m.jobs[0];
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path();
        assert!(result_problem(out, spec).is_none(), "no result, no problem");
        std::fs::create_dir_all(job_dir(out, &spec.id)).unwrap();
        let p = job_dir(out, &spec.id).join(RESULT_FILE);
        let write = |id: &str, hash: String| {
            let r = JobResult {
                id: id.into(),
                spec_hash: hash,
                result: serde_json::json!({ "summary": { "tracks": 1 } }),
            };
            write_json(&p, &r).unwrap();
        };
        write(&spec.id, spec.spec_hash());
        assert!(finished(out, spec).is_some());
        assert!(result_problem(out, spec).is_none());
        write(&spec.id, "0".repeat(64));
        assert!(finished(out, spec).is_none());
        assert_eq!(
            result_problem(out, spec),
            Some((
                p.clone(),
                "is the result of another spec of the job (a stale spec hash)".into()
            ))
        );
        write("y-s1", spec.spec_hash());
        assert_eq!(
            result_problem(out, spec),
            Some((p.clone(), "is the result of job 'y-s1', not 'x-s1'".into()))
        );
    }

    #[test]
    fn a_job_directory_is_copied_with_its_subdirectories_and_its_result_last() {
        let tmp = tempfile::tempdir().unwrap();
        let (from, to) = (tmp.path().join("from"), tmp.path().join("to"));
        std::fs::create_dir_all(from.join("plots")).unwrap();
        std::fs::write(from.join("plots/p.svg"), "<svg/>").unwrap();
        std::fs::write(from.join("a.csv"), "a").unwrap();
        std::fs::write(from.join(".hidden"), "h").unwrap();
        std::fs::write(tmp.path().join("elsewhere.txt"), "e").unwrap();
        std::os::unix::fs::symlink(tmp.path().join("elsewhere.txt"), from.join("linked.txt")).unwrap();
        std::fs::write(from.join(RESULT_FILE), "{}").unwrap();
        copy_dir(&from, &to).unwrap();
        assert_eq!(std::fs::read_to_string(to.join("plots/p.svg")).unwrap(), "<svg/>");
        assert_eq!(std::fs::read_to_string(to.join("a.csv")).unwrap(), "a");
        // A link to a file is copied as the file it points at.
        let linked = to.join("linked.txt");
        assert!(!linked.symlink_metadata().unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read_to_string(linked).unwrap(), "e");
        assert!(!to.join(".hidden").exists());
        assert_eq!(std::fs::read_to_string(to.join(RESULT_FILE)).unwrap(), "{}");
        // A file that cannot be read ("zz", after "result.json" by name) stops the copy before
        // result.json: a half-copied job directory is not a finished job.
        let to2 = tmp.path().join("to2");
        std::os::unix::fs::symlink(tmp.path().join("gone"), from.join("zz")).unwrap();
        let e = copy_dir(&from, &to2).unwrap_err().to_string();
        assert!(e.contains(&from.join("zz").display().to_string()), "{e}");
        assert!(to2.join("a.csv").exists() && !to2.join(RESULT_FILE).exists());
        // A link to a directory is refused, in one sentence.
        std::fs::remove_file(from.join("zz")).unwrap();
        std::os::unix::fs::symlink(&from, from.join("plots/up")).unwrap();
        let e = copy_dir(&from, &tmp.path().join("to3")).unwrap_err().to_string();
        assert!(
            e.ends_with("up: a symbolic link to a directory: a job's directory holds the files grit wrote, so it is not merged"),
            "{e}"
        );
    }

    #[test]
    fn replicates_are_refused_above_the_cap_with_the_cap_named() {
        let entry =
            |r: u32| format!("[[jobs]]\nkind = \"simulate\"\nscenario = \"t_junction\"\nreplicates = {r}\n");
        assert_eq!(
            parse(&entry(MAX_REPLICATES)).unwrap().jobs.len(),
            MAX_REPLICATES as usize
        );
        let e = parse(&entry(MAX_REPLICATES + 1)).unwrap_err().to_string();
        assert!(
            e.contains(
                "jobs[0].replicates: 10001 is more than 10000 (split the entry, or use several manifests)"
            ),
            "{e}"
        );
    }

    #[test]
    fn job_names_are_checked_for_length_a_leading_dot_and_their_characters() {
        let named = |name: &str| {
            format!(
                "[[jobs]]\nname = \"{name}\"\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [1]\n"
            )
        };
        let long = "n".repeat(101);
        for bad in [
            "",
            long.as_str(),
            ".hidden",
            "..",
            "a/b",
            "a b",
            "caf\u{e9}",
            "x:y",
        ] {
            let e = parse(&named(bad)).unwrap_err();
            let text = e.to_string();
            match e {
                BatchError::Manifest { key, .. } => assert_eq!(key, "jobs[0].name", "{bad:?}: {text}"),
                other => panic!("{bad:?}: expected a manifest error, got {other:?}"),
            }
            assert!(
                text.contains(&format!(
                    "'{bad}' is not a valid job name (letters, digits, '_', '-', '.'; not starting with '.')"
                )),
                "{bad:?}: {text}"
            );
        }
        // At the limits: 100 characters, and every allowed character, a dot anywhere but first.
        let longest = "n".repeat(100);
        for good in [longest.as_str(), "a.b-c_D9", "x.", "0"] {
            let m = parse(&named(good)).unwrap_or_else(|e| panic!("{good:?}: {e}"));
            assert_eq!(m.jobs.len(), 1, "{good:?}");
            assert!(m.jobs[0].id.starts_with(good), "{good:?}: {}", m.jobs[0].id);
        }
    }

    #[test]
    fn a_manifest_of_more_than_max_jobs_is_refused_before_its_jobs_are_made() {
        let entry = |name: &str| {
            format!("[[jobs]]\nname = \"{name}\"\nkind = \"simulate\"\nscenario = \"t_junction\"\nreplicates = 10000\n")
        };
        // Exactly MAX_JOBS: ten entries of 10000 replicates.
        let at_cap: String = (0..10).map(|i| entry(&format!("e{i}"))).collect();
        assert_eq!(parse(&at_cap).unwrap().jobs.len(), MAX_JOBS);
        // One more job, in an eleventh entry: refused there, saying how many came before.
        let over = format!(
            "{at_cap}[[jobs]]\nname = \"x\"\nkind = \"simulate\"\nscenario = \"t_junction\"\nseeds = [1]\n"
        );
        let e = parse(&over).unwrap_err().to_string();
        assert!(
            e.contains("jobs[10].seeds: the manifest expands to more than 100000 jobs here (100000 before this entry, 1 from it)"),
            "{e}"
        );
        // A stress grid times its replicates counts as a whole: 11 settings x 10000 seeds.
        let grid = "[[jobs]]\nkind = \"stress\"\nscenario = \"t_junction\"\nreplicates = 10000\n\
                    [jobs.params]\nsweep = [\"density=0.5,0.6,0.7,0.8,0.9,1,1.1,1.2,1.3,1.4,1.5\"]\n";
        let e = parse(grid).unwrap_err().to_string();
        assert!(
            e.contains("jobs[0].replicates: the manifest expands to more than 100000 jobs here (0 before this entry, 110000 from it: 11 settings x 10000 seeds)"),
            "{e}"
        );
    }

    #[test]
    fn every_kind_is_accepted_and_stress_expands_its_grid() {
        for k in JobKind::ALL {
            assert!(k.available(), "{k:?}");
            let extra = if k == JobKind::Stress {
                "[jobs.params]\nsweep = [\"density=0.5\"]\n"
            } else {
                ""
            };
            let text = format!(
                "[[jobs]]\nkind = \"{}\"\nscenario = \"t_junction\"\nseeds = [1]\n{extra}",
                k.as_str()
            );
            let m = parse(&text).unwrap_or_else(|e| panic!("{k:?}: {e}"));
            assert_eq!(m.jobs[0].kind, k);
        }
        let m = parse(
            "base_seed = 3\n[[jobs]]\nname = \"st\"\nkind = \"stress\"\nscenario = \"t_junction\"\nreplicates = 2\n\
             [jobs.params]\nsweep = [\"density=0.5,1.5\", \"sigma=0.2\"]\nduration = 30.0\n",
        )
        .unwrap();
        let ids: Vec<_> = m.jobs.iter().map(|j| j.id.as_str()).collect();
        assert_eq!(ids, ["st-g00-r00", "st-g00-r01", "st-g01-r00", "st-g01-r01"]);
        assert_eq!(m.jobs[0].params["setting"]["density"], 0.5);
        assert_eq!(m.jobs[2].params["setting"]["density"], 1.5);
        assert_eq!(m.jobs[2].params["setting"]["sigma"], 0.2);
        let seeds: BTreeSet<u64> = m.jobs.iter().map(|j| j.seed).collect();
        assert_eq!(seeds.len(), 4, "settings and replicates get distinct seeds");
        assert_eq!(
            m.jobs[1].seed,
            derive_seed(3, "t_junction|density=0.5,sigma=0.2,speed_dev=0.1", 0, 1)
        );
        // Bad sweeps and missing models name their key.
        let bad = |p: &str| {
            key_of(&format!(
                "[[jobs]]\nkind = \"stress\"\nscenario = \"t_junction\"\nseeds = [1]\n[jobs.params]\n{p}\n"
            ))
        };
        assert_eq!(bad("sweep = [\"warp=2\"]"), "jobs[0].params.sweep");
        assert_eq!(
            bad("sweep = [\"density=1\"]\nmodel = \"nope.json\""),
            "jobs[0].params.model"
        );
        assert_eq!(bad("sweep = [\"density=1\"]\nevery = 0"), "jobs[0].params.every");
        assert_eq!(bad(""), "jobs[0].params.sweep");
    }
}
