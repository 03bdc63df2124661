//! Stress tests: the online accuracy and entropy of a scenario's model over a grid of demand
//! settings (traffic density, driver imperfection, speed deviation), each with several seeds.
//!
//! Every (setting, replicate) is one co-simulation ([`crate::cosim::run_cosim`]) in its own
//! worker process (libsumo allows one simulation per process), with a seed derived from
//! (scenario, setting, replicate) by [`derive_seed`], so results do not depend on the number
//! of workers or on the order in which jobs finish. The samples of a setting's replicates are
//! pooled and scored with [`crate::eval::evaluate`] (GRIT and GRIT-no-DT).
//!
//! Sweeps are written `density=0.5,1,1.5,sigma=0.2,0.8` (keys start a new list) or as several
//! `--sweep` arguments; keys: `density` (multiplies every arm's vehicles per hour), `sigma`
//! (Krauss imperfection, 0..1) and `speed_dev` (speed-factor deviation). Keys not swept keep
//! the scenario's value.

use crate::cosim::{self, CosimConfig, Overhead, METHOD_GRIT, METHOD_NO_DT};
use crate::eval::{self, MethodEval, SamplePosterior};
use crate::scenario::synthetic::{self, DemandParams};
use crate::scenario::Scenario;
use crate::sumo::worker::{Job, WorkerPool};
use crate::tree::GritModel;
use crate::util::short_num;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The job kind of one stress replicate in a worker process.
pub const JOB_KIND: &str = "cosim.stress";

/// The most replicates (seeds) per setting (`grit stress --seeds`), as for a batch entry's
/// `replicates` ([`crate::batch::MAX_REPLICATES`]).
pub const MAX_SEEDS: u32 = 10_000;

/// Checks a number of replicates per setting: 1 ..= [`MAX_SEEDS`]; the message says the limit.
pub fn check_seeds(seeds: u32) -> Result<(), StressError> {
    match seeds {
        0 => Err(StressError::NoSeeds),
        n if n > MAX_SEEDS => Err(StressError::TooManySeeds(n)),
        _ => Ok(()),
    }
}

/// The most settings a grid may have (the product of the swept keys' numbers of values, see
/// [`grid`]), as [`MAX_SEEDS`] bounds the replicates of each: [`parse_sweeps`] refuses a larger
/// grid before it is built (three keys of 1000 values each would be 10⁹ settings, 24 GB of
/// grid before the first run).
pub const MAX_SETTINGS: usize = 10_000;

/// The sweepable keys, in grid order.
pub const SWEEP_KEYS: [&str; 3] = ["density", "sigma", "speed_dev"];

/// An error in stress-test settings or results.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StressError {
    /// A `--sweep` specification is malformed.
    #[error("--sweep {spec:?}: {message}")]
    Sweep {
        /// The specification.
        spec: String,
        /// What is wrong.
        message: String,
    },
    /// The sweeps make a grid of more than [`MAX_SETTINGS`] settings ([`parse_sweeps`]).
    #[error(
        "--sweep: the grid has {sizes} = {settings} settings, more than {MAX_SETTINGS} (sweep \
         fewer values, or run several stress tests)"
    )]
    TooManySettings {
        /// The specifications, space-separated (not in the message: thousands of values).
        spec: String,
        /// The numbers of values per key, `density 1000 × sigma 1000 × ...`.
        sizes: String,
        /// Their product (saturating).
        settings: usize,
    },
    /// A parameter is out of range.
    #[error("stress: {0}")]
    Param(String),
    /// No replicates per setting ([`check_seeds`] of 0).
    #[error("must be at least 1")]
    NoSeeds,
    /// More replicates per setting than [`MAX_SEEDS`] ([`check_seeds`]).
    #[error("{0} is more than {MAX_SEEDS} (run fewer replicates per setting, or several stress runs)")]
    TooManySeeds(u32),
    /// A setting's run would be refused ([`check_settings`]): its demand is invalid or too
    /// large for the duration. Found before any run.
    #[error("setting {setting}: {source}")]
    Setting {
        /// The setting's label ([`Setting::label`]).
        setting: String,
        /// Why the run would be refused ([`crate::simulate::check_params`]).
        source: Box<crate::Error>,
    },
    /// Jobs failed (when some succeeded, the others' results are in the report; when none
    /// did, [`run_stress`] returns this error and there is no report).
    #[error("{n} of {total} stress jobs failed; first: {first}")]
    Failed {
        /// Failed jobs.
        n: usize,
        /// All jobs.
        total: usize,
        /// The first failure.
        first: String,
    },
}

/// One demand setting of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Setting {
    /// Density scale.
    pub density: f64,
    /// Driver imperfection (Krauss sigma).
    pub sigma: f64,
    /// Speed-factor deviation.
    pub speed_dev: f64,
}

impl Setting {
    /// `density=…,sigma=…,speed_dev=…` (each value in [`crate::util::short_num`]'s shortest
    /// round-trip form, with an exponent below 1e-4: `sigma=1e-300`, not 300 digits), used in
    /// tables, plots and seeds.
    pub fn label(&self) -> String {
        format!(
            "density={},sigma={},speed_dev={}",
            short_num(self.density),
            short_num(self.sigma),
            short_num(self.speed_dev)
        )
    }

    /// Applies the setting to a demand.
    pub fn apply(&self, d: &mut DemandParams) {
        d.density_scale = self.density;
        d.sigma = self.sigma;
        d.speed_dev = self.speed_dev;
    }
}

/// Parses `--sweep` arguments into values per key (each key at most once overall). A grid of
/// more than [`MAX_SETTINGS`] settings is refused ([`StressError::TooManySettings`]).
pub fn parse_sweeps(specs: &[String]) -> Result<BTreeMap<String, Vec<f64>>, StressError> {
    let mut out: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for spec in specs {
        let bad = |message: String| StressError::Sweep {
            spec: spec.clone(),
            message,
        };
        let mut key: Option<String> = None;
        for tok in spec.split(',').map(str::trim) {
            let val = match tok.split_once('=') {
                Some((k, v)) => {
                    let k = k.trim().to_string();
                    if !SWEEP_KEYS.contains(&k.as_str()) {
                        return Err(bad(format!(
                            "unknown key {k:?} (known: {})",
                            SWEEP_KEYS.join(", ")
                        )));
                    }
                    if out.contains_key(&k) {
                        return Err(bad(format!("key {k:?} given twice")));
                    }
                    out.insert(k.clone(), Vec::new());
                    key = Some(k);
                    v.trim()
                }
                None => tok,
            };
            let Some(k) = &key else {
                return Err(bad(format!("{tok:?} comes before any key=")));
            };
            let v: f64 = val
                .parse()
                .map_err(|_| bad(format!("{val:?} is not a number (key {k})")))?;
            crate::scenario::synthetic::check_setting(k, v).map_err(|e| bad(e.to_string()))?;
            let list = out.get_mut(k).expect("key inserted");
            if list.contains(&v) {
                return Err(bad(format!("{k}={} listed twice", short_num(v))));
            }
            list.push(v);
        }
    }
    if out.is_empty() {
        return Err(StressError::Sweep {
            spec: String::new(),
            message: "no sweep given (e.g. --sweep density=0.5,1,1.5,sigma=0.2,0.8)".into(),
        });
    }
    if let Some((k, _)) = out.iter().find(|(_, v)| v.is_empty()) {
        return Err(StressError::Sweep {
            spec: specs.join(" "),
            message: format!("key {k} has no values"),
        });
    }
    let settings = out.values().fold(1usize, |n, v| n.saturating_mul(v.len()));
    if settings > MAX_SETTINGS {
        return Err(StressError::TooManySettings {
            spec: specs.join(" "),
            sizes: out
                .iter()
                .map(|(k, v)| format!("{k} {}", v.len()))
                .collect::<Vec<_>>()
                .join(" × "),
            settings,
        });
    }
    Ok(out)
}

/// The grid: the Cartesian product of the swept values (density slowest, then sigma, then
/// speed_dev, each in the order given); keys not swept keep `base`'s value.
pub fn grid(base: &DemandParams, sweeps: &BTreeMap<String, Vec<f64>>) -> Vec<Setting> {
    let get = |k: &str, d: f64| sweeps.get(k).cloned().unwrap_or_else(|| vec![d]);
    let mut out = Vec::new();
    for density in get("density", base.density_scale) {
        for sigma in get("sigma", base.sigma) {
            for speed_dev in get("speed_dev", base.speed_dev) {
                out.push(Setting {
                    density,
                    sigma,
                    speed_dev,
                });
            }
        }
    }
    out
}

/// The seed of replicate `r` of a setting: the first 32 bits of
/// SHA-256(`"<scenario>|<setting label>|<r>"`) masked with `0x7fff_fffe`, plus 1 (odd, never 0,
/// at most SUMO's maximum).
pub fn derive_seed(scenario: &str, setting: &Setting, replicate: u32) -> u64 {
    let h = crate::util::sha256_hex(format!("{scenario}|{}|{replicate}", setting.label()).as_bytes());
    let v = u32::from_str_radix(&h[..8], 16).expect("hex digest");
    u64::from(v & 0x7fff_fffe) + 1
}

/// One stress replicate, as sent to a worker process.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StressJob {
    /// Scenario name.
    pub scenario: String,
    /// The model file.
    pub model: PathBuf,
    /// The setting.
    pub setting: Setting,
    /// Replicate number.
    pub replicate: u32,
    /// SUMO seed ([`derive_seed`]).
    pub seed: u64,
    /// Simulated seconds.
    pub duration: f64,
    /// Posteriors every `every` steps.
    pub every: u32,
}

/// A replicate's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StressJobResult {
    /// GRIT samples.
    pub grit: Vec<SamplePosterior>,
    /// GRIT-no-DT samples.
    pub no_dt: Vec<SamplePosterior>,
    /// Vehicles seen.
    pub vehicles: u64,
    /// Vehicles scored.
    pub scored_vehicles: u64,
    /// Timings.
    pub overhead: Overhead,
}

/// Runs one replicate in this process.
pub fn run_job(job: &StressJob) -> Result<StressJobResult, crate::Error> {
    let scenario = Scenario::by_name(&job.scenario)?;
    let model = GritModel::load(&job.model)?;
    cosim::check_model(&model, &scenario, &job.model)?;
    let pm = cosim::prepared_map(&scenario)?;
    let mut cfg = CosimConfig::for_scenario(&scenario, job.seed)?;
    cfg.duration = job.duration;
    cfg.every = job.every;
    job.setting.apply(&mut cfg.demand);
    let run = cosim::run_cosim(&scenario, &pm, &model, &cfg, |_, _| {})?;
    Ok(StressJobResult {
        grit: run.grit,
        no_dt: run.no_dt,
        vehicles: run.vehicles,
        scored_vehicles: run.scored_vehicles,
        overhead: run.overhead,
    })
}

/// The worker-side handler of [`JOB_KIND`].
// The error stays a `String`: it is the message the worker protocol sends back
// (`crate::sumo::worker::Handler`).
pub fn handle_job(params: &serde_json::Value) -> Result<serde_json::Value, String> {
    let job: StressJob =
        serde_json::from_value(params.clone()).map_err(|e| format!("{JOB_KIND} parameters: {e}"))?;
    let r = run_job(&job).map_err(|e| e.to_string())?;
    serde_json::to_value(r).map_err(|e| e.to_string())
}

/// The results of one setting.
#[derive(Debug, Clone, PartialEq)]
pub struct SettingResult {
    /// The setting.
    pub setting: Setting,
    /// Seeds run (successful replicates), in replicate order.
    pub seeds: Vec<u64>,
    /// Seeds of the replicates that failed (their errors are in [`StressReport::failures`]),
    /// in replicate order: with [`Self::seeds`], every seed the setting tried.
    pub failed_seeds: Vec<u64>,
    /// Vehicles seen over the replicates.
    pub vehicles: u64,
    /// Vehicles scored over the replicates.
    pub scored_vehicles: u64,
    /// GRIT metrics (pooled samples); `None` when no sample was scored.
    pub grit: Option<MethodEval>,
    /// GRIT-no-DT metrics.
    pub no_dt: Option<MethodEval>,
}

/// A whole stress run.
#[derive(Debug, Clone, PartialEq)]
pub struct StressReport {
    /// Scenario name.
    pub scenario: String,
    /// Replicates per setting.
    pub seeds_per_setting: u32,
    /// Simulated seconds per replicate.
    pub duration: f64,
    /// Per setting, in grid order.
    pub settings: Vec<SettingResult>,
    /// Failed jobs: (setting label, seed, error).
    pub failures: Vec<(String, u64, String)>,
}

/// Checks the run of every setting before any runs, as each replicate's run will check it
/// ([`crate::simulate::check_params`]: a valid demand of at most
/// [`crate::simulate::MAX_VEHICLES_PER_RUN`] vehicles in `duration` seconds, a duration of a
/// whole number of steps), as `grit batch`
/// checks a stress entry's grid. The first setting refused is named ([`StressError::Setting`]).
pub fn check_settings(scenario: &Scenario, settings: &[Setting], duration: f64) -> Result<(), crate::Error> {
    // The duration is every setting's: its error is not a setting's.
    crate::scenario::synthetic::check_run_duration(scenario, duration)?;
    for s in settings {
        let mut params =
            crate::simulate::SimulateParams::for_scenario(scenario, derive_seed(&scenario.name, s, 0))?;
        params.duration = duration;
        s.apply(&mut params.demand);
        crate::simulate::check_params(scenario, &params).map_err(|e| StressError::Setting {
            setting: s.label(),
            source: Box::new(e),
        })?;
    }
    Ok(())
}

/// Runs the grid on `pool` (workers started with the `grit cosim-worker` subcommand, see
/// [`WorkerPool::worker_args`]). Every setting is checked first ([`check_settings`]): a
/// refused one fails the call before any run. A replicate that fails does not stop the others:
/// its seed is kept in [`SettingResult::failed_seeds`] and its error in
/// [`StressReport::failures`]; when every replicate fails there is nothing to report and the
/// call fails with [`StressError::Failed`].
#[allow(clippy::too_many_arguments)]
pub fn run_stress(
    scenario: &Scenario,
    model: &Path,
    settings: &[Setting],
    seeds: u32,
    duration: f64,
    every: u32,
    pool: &WorkerPool,
) -> Result<StressReport, crate::Error> {
    run_stress_with(scenario, model, settings, seeds, duration, every, pool, &|_| {})
}

/// One finished replicate of [`run_stress_with`], for progress.
#[derive(Debug, Clone)]
pub struct ReplicateDone {
    /// Replicates finished so far, this one included.
    pub done: usize,
    /// Replicates in all.
    pub total: usize,
    /// The setting's label ([`Setting::label`]).
    pub setting: String,
    /// The replicate's seed.
    pub seed: u64,
    /// Its error, when it failed.
    pub error: Option<String>,
}

/// [`run_stress`], calling `progress` as each replicate finishes (from the pool's threads).
#[allow(clippy::too_many_arguments)]
pub fn run_stress_with(
    scenario: &Scenario,
    model: &Path,
    settings: &[Setting],
    seeds: u32,
    duration: f64,
    every: u32,
    pool: &WorkerPool,
    progress: &(dyn Fn(ReplicateDone) + Sync),
) -> Result<StressReport, crate::Error> {
    synthetic::sumo_source(scenario)?;
    check_seeds(seeds).map_err(|e| StressError::Param(format!("--seeds {e}")))?;
    if !(duration.is_finite() && duration > 0.0) {
        return Err(StressError::Param(format!("duration must be > 0 s, got {duration}")).into());
    }
    if settings.is_empty() {
        return Err(StressError::Param("no settings".into()).into());
    }
    check_settings(scenario, settings, duration)?;
    let m = GritModel::load(model)?;
    cosim::check_model(&m, scenario, model)?;
    let model = std::path::absolute(model).map_err(|e| crate::Error::Io {
        path: model.to_path_buf(),
        source: e,
    })?;
    let mut jobs = Vec::new();
    let mut meta = Vec::new();
    for (si, s) in settings.iter().enumerate() {
        for r in 0..seeds {
            let job = StressJob {
                scenario: scenario.name.clone(),
                model: model.clone(),
                setting: *s,
                replicate: r,
                seed: derive_seed(&scenario.name, s, r),
                duration,
                every,
            };
            meta.push((si, job.seed));
            jobs.push(Job::new(JOB_KIND, &job)?);
        }
    }
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let results = pool.run_with(&jobs, &|i, r| {
        let (si, seed) = meta[i];
        progress(ReplicateDone {
            done: finished.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1,
            total: jobs.len(),
            setting: settings[si].label(),
            seed,
            error: r.as_ref().err().map(|f| f.error.clone()),
        })
    });
    let total = results.len();
    #[derive(Clone, Default)]
    struct Pooled {
        seeds: Vec<u64>,
        failed: Vec<u64>,
        vehicles: u64,
        scored: u64,
        grit: Vec<SamplePosterior>,
        no_dt: Vec<SamplePosterior>,
    }
    let mut per: Vec<Pooled> = vec![Pooled::default(); settings.len()];
    let mut failures = Vec::new();
    for ((si, seed), res) in meta.into_iter().zip(results) {
        match res.and_then(|v| {
            serde_json::from_value::<StressJobResult>(v).map_err(|e| crate::sumo::worker::JobFailure {
                error: format!("malformed result: {e}"),
                exit_code: None,
                stderr_tail: String::new(),
            })
        }) {
            Ok(r) => {
                let p = &mut per[si];
                p.seeds.push(seed);
                p.vehicles += r.vehicles;
                p.scored += r.scored_vehicles;
                p.grit.extend(r.grit);
                p.no_dt.extend(r.no_dt);
            }
            Err(f) => {
                per[si].failed.push(seed);
                failures.push((settings[si].label(), seed, f.to_string()));
            }
        }
    }
    // Nothing ran: no report, only the error.
    if failures.len() == total {
        let (l, seed, e) = &failures[0];
        return Err(StressError::Failed {
            n: total,
            total,
            first: format!("{l} seed {seed}: {e}"),
        }
        .into());
    }
    let mut out = Vec::new();
    for (s, p) in settings.iter().zip(per) {
        let ev = |m: &str, x: &[SamplePosterior]| -> Result<Option<MethodEval>, crate::Error> {
            if x.is_empty() {
                return Ok(None);
            }
            Ok(Some(eval::evaluate(m, x)?))
        };
        out.push(SettingResult {
            setting: *s,
            seeds: p.seeds,
            failed_seeds: p.failed,
            vehicles: p.vehicles,
            scored_vehicles: p.scored,
            grit: ev(METHOD_GRIT, &p.grit)?,
            no_dt: ev(METHOD_NO_DT, &p.no_dt)?,
        });
    }
    Ok(StressReport {
        scenario: scenario.name.clone(),
        seeds_per_setting: seeds,
        duration,
        settings: out,
        failures,
    })
}

/// Seeds as a `;`-separated CSV field.
fn semicolon_list(seeds: &[u64]) -> String {
    seeds.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(";")
}

fn f6(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.6}")
    } else {
        String::new()
    }
}

/// Files written by [`write_stress_report`].
pub const REPORT_FILES: [&str; 7] = [
    "stress.csv",
    "stress_per_fraction.csv",
    "stress.svg",
    "stress.png",
    "stress_settings.svg",
    "stress_settings.png",
    "summary.txt",
];

/// The files [`write_stress_report`] may write into `dir` ([`REPORT_FILES`], in the order it
/// writes them; the plots are written when some setting has samples). `grit stress` checks
/// them ([`crate::util::check_file_targets`]) before it runs anything.
pub fn report_files(dir: &Path) -> Vec<PathBuf> {
    REPORT_FILES.iter().map(|n| dir.join(n)).collect()
}

/// Writes the report into `dir`: `stress.csv` (one row per setting: accuracy and normalised
/// entropy averaged over the fractions and over all samples with SEM clustered by vehicle,
/// for GRIT and GRIT-no-DT, the seeds of the replicates that ran (`seed_list`) and of those
/// that failed (`failed_seed_list`), `;`-separated), `stress_per_fraction.csv` (per setting, method and fraction), `stress.{svg,png}`
/// (GRIT's accuracy and entropy against the fraction observed, one curve per setting),
/// `stress_settings.{svg,png}` (accuracy and entropy over all samples per setting, ±SEM, GRIT
/// as bars and GRIT-no-DT as diamonds: where predictions degrade) and `summary.txt` (the
/// table, each setting's seeds, the failed ones marked, and every failure's error); removes
/// the report files of an earlier run that this one does not write. Returns the paths and the
/// summary text.
pub fn write_stress_report(dir: &Path, r: &StressReport) -> Result<(Vec<PathBuf>, String), crate::Error> {
    let mut paths = Vec::new();
    let mut csv = String::from(
        "density,sigma,speed_dev,seeds,vehicles,scored_vehicles,samples,\
         grit_accuracy_avg,grit_norm_entropy_avg,grit_accuracy,grit_accuracy_sem,grit_norm_entropy,grit_norm_entropy_sem,\
         no_dt_accuracy_avg,no_dt_norm_entropy_avg,seed_list,failed_seed_list\n",
    );
    let mut pf = String::from("density,sigma,speed_dev,method,fraction_observed,n,accuracy,accuracy_sem,norm_entropy,norm_entropy_sem\n");
    let mut txt = format!(
        "stress: scenario {}, {} seed{} per setting, {} s each; averages over the 11 \
         fractions observed (H: normalised entropy)\n\n{:<40} {:>7} {:>16} {:>16} {:>12}\n",
        r.scenario,
        r.seeds_per_setting,
        if r.seeds_per_setting == 1 { "" } else { "s" },
        r.duration,
        "setting",
        "samples",
        "GRIT accuracy",
        "GRIT H",
        "no-DT acc."
    );
    for s in &r.settings {
        let st = &s.setting;
        let avg = |m: &Option<MethodEval>, acc: bool| {
            m.as_ref()
                .map(|e| {
                    if acc {
                        e.bin_average(|b| b.accuracy)
                    } else {
                        e.bin_average(|b| b.norm_entropy)
                    }
                })
                .unwrap_or(f64::NAN)
        };
        let n = s.grit.as_ref().map(|e| e.overall.n).unwrap_or(0);
        let o = s.grit.as_ref().map(|e| e.overall.clone());
        csv.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            short_num(st.density),
            short_num(st.sigma),
            short_num(st.speed_dev),
            s.seeds.len(),
            s.vehicles,
            s.scored_vehicles,
            n,
            f6(avg(&s.grit, true)),
            f6(avg(&s.grit, false)),
            f6(o.as_ref().map(|m| m.accuracy.mean).unwrap_or(f64::NAN)),
            f6(o.as_ref().map(|m| m.accuracy.sem).unwrap_or(f64::NAN)),
            f6(o.as_ref().map(|m| m.norm_entropy.mean).unwrap_or(f64::NAN)),
            f6(o.as_ref().map(|m| m.norm_entropy.sem).unwrap_or(f64::NAN)),
            f6(avg(&s.no_dt, true)),
            f6(avg(&s.no_dt, false)),
            semicolon_list(&s.seeds),
            semicolon_list(&s.failed_seeds),
        ));
        if n == 0 {
            txt.push_str(&format!(
                "{:<40} {:>7}   no samples: {}\n",
                st.label(),
                n,
                if s.seeds.is_empty() {
                    "every replicate failed"
                } else {
                    "no vehicle was scored"
                }
            ));
        } else {
            txt.push_str(&format!(
                "{:<40} {:>7} {:>16.3} {:>16.3} {:>12.3}\n",
                st.label(),
                n,
                avg(&s.grit, true),
                avg(&s.grit, false),
                avg(&s.no_dt, true)
            ));
        }
        // The seeds, so that one replicate can be rerun (`grit cosim --seed S` with the
        // setting's parameters).
        let failed = if s.failed_seeds.is_empty() {
            String::new()
        } else {
            format!(
                "{}failed {}",
                if s.seeds.is_empty() { "" } else { "; " },
                crate::util::comma_list(&s.failed_seeds)
            )
        };
        txt.push_str(&format!(
            "{:<40} seeds {}{failed}\n",
            "",
            crate::util::comma_list(&s.seeds)
        ));
        for m in [&s.grit, &s.no_dt].into_iter().flatten() {
            for (k, b) in m.bins.iter().enumerate() {
                pf.push_str(&format!(
                    "{},{},{},{},{:.1},{},{},{},{},{}\n",
                    short_num(st.density),
                    short_num(st.sigma),
                    short_num(st.speed_dev),
                    m.method,
                    eval::bin_fraction(k),
                    b.n,
                    f6(b.accuracy.mean),
                    f6(b.accuracy.sem),
                    f6(b.norm_entropy.mean),
                    f6(b.norm_entropy.sem)
                ));
            }
        }
    }
    if !r.failures.is_empty() {
        txt.push_str(&format!("\n{} failed job(s):\n", r.failures.len()));
        for (l, seed, e) in &r.failures {
            txt.push_str(&format!("  {l} seed {seed}: {e}\n"));
        }
    }
    let p = dir.join("stress.csv");
    crate::util::write_bytes_atomic(&p, csv.as_bytes())?;
    paths.push(p);
    let p = dir.join("stress_per_fraction.csv");
    crate::util::write_bytes_atomic(&p, pf.as_bytes())?;
    paths.push(p);
    let curves: Vec<MethodEval> = r
        .settings
        .iter()
        .filter_map(|s| {
            s.grit.as_ref().map(|e| MethodEval {
                method: format!(
                    "d={} σ={} sd={}",
                    s.setting.density, s.setting.sigma, s.setting.speed_dev
                ),
                ..e.clone()
            })
        })
        .collect();
    if !curves.is_empty() {
        let plotted = eval::plot::plot_fraction_observed(
            &dir.join("stress"),
            &format!(
                "{}: GRIT online under stress (shaded: ± SEM; d density scale, σ driver \
                 imperfection, sd speed deviation)",
                r.scenario
            ),
            &curves,
        )?;
        paths.extend(plotted);
    }
    // Labels name only the parameters that vary over the grid (all three when none does).
    let varies: [bool; 3] = {
        let vals = |f: fn(&Setting) -> f64| {
            let first = r.settings.first().map(|s| f(&s.setting));
            r.settings.iter().any(|s| Some(f(&s.setting)) != first)
        };
        let v = [vals(|s| s.density), vals(|s| s.sigma), vals(|s| s.speed_dev)];
        if v.iter().any(|&b| b) {
            v
        } else {
            [true; 3]
        }
    };
    let bars: Vec<eval::plot::SettingBars> = r
        .settings
        .iter()
        .map(|s| {
            let st = &s.setting;
            let label = [("d", st.density), ("σ", st.sigma), ("sd", st.speed_dev)]
                .iter()
                .zip(varies)
                .filter(|(_, v)| *v)
                .map(|((k, x), _)| format!("{k}={}", short_num(*x)))
                .collect::<Vec<_>>()
                .join("\n");
            let nan = eval::mean_sem(&[]);
            eval::plot::SettingBars {
                label,
                accuracy: s.grit.as_ref().map(|e| e.overall.accuracy).unwrap_or(nan),
                norm_entropy: s.grit.as_ref().map(|e| e.overall.norm_entropy).unwrap_or(nan),
                baseline: s
                    .no_dt
                    .as_ref()
                    .map(|e| (e.overall.accuracy.mean, e.overall.norm_entropy.mean)),
            }
        })
        .collect();
    if !bars.is_empty() {
        let plotted = eval::plot::plot_settings(
            &dir.join("stress_settings"),
            &format!(
                "{}: GRIT online per setting (all samples, mean ± SEM by vehicle; {} seed{} \
                 each; d density scale, σ driver imperfection, sd speed deviation)",
                r.scenario,
                r.seeds_per_setting,
                if r.seeds_per_setting == 1 { "" } else { "s" }
            ),
            (METHOD_GRIT, METHOD_NO_DT),
            &bars,
        )?;
        paths.extend(plotted);
    }
    let p = dir.join("summary.txt");
    crate::util::write_bytes_atomic(&p, txt.as_bytes())?;
    paths.push(p);
    debug_assert!(
        paths.iter().all(|p| report_files(dir).contains(p)),
        "{paths:?} not all in REPORT_FILES"
    );
    // A report file this run did not write (the curves, when no setting has samples) is an
    // earlier run's: removed, so that the directory does not contradict itself.
    let stale: Vec<PathBuf> = report_files(dir)
        .into_iter()
        .filter(|p| !paths.contains(p))
        .collect();
    crate::util::remove_stale_files(&stale)?;
    Ok((paths, txt))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Labels (and so the seeds derived from them) write each value in its shortest form, with
    /// an exponent for tiny values instead of hundreds of digits; the seeds of ordinary settings
    /// are those of plain `{}` formatting (SHA-256 computed independently).
    #[test]
    fn labels_are_short_and_seeds_follow_them() {
        let plain = Setting {
            density: 1.0,
            sigma: 0.5,
            speed_dev: 0.1,
        };
        assert_eq!(plain.label(), "density=1,sigma=0.5,speed_dev=0.1");
        assert_eq!(derive_seed("t_junction", &plain, 0), 2021357959);
        let tiny = Setting {
            density: 1e-5,
            sigma: 1e-300,
            speed_dev: 0.0,
        };
        assert_eq!(tiny.label(), "density=1e-5,sigma=1e-300,speed_dev=0");
        assert_eq!(derive_seed("roundabout", &tiny, 2), 1132700949);
        let e = parse_sweeps(&["sigma=1e-300,0.5,1e-300".into()]).unwrap_err();
        assert!(e.to_string().contains("sigma=1e-300 listed twice"), "{e}");
    }

    #[test]
    fn sweep_syntax_single_and_repeated() {
        let a = parse_sweeps(&["density=0.5,1,1.5,sigma=0.2,0.8".into()]).unwrap();
        let b = parse_sweeps(&["density=0.5,1,1.5".into(), "sigma=0.2,0.8".into()]).unwrap();
        assert_eq!(a, b);
        assert_eq!(a["density"], vec![0.5, 1.0, 1.5]);
        assert_eq!(a["sigma"], vec![0.2, 0.8]);
        let base = DemandParams::default();
        let g = grid(&base, &a);
        assert_eq!(g.len(), 6);
        assert_eq!(
            g[1],
            Setting {
                density: 0.5,
                sigma: 0.8,
                speed_dev: base.speed_dev
            }
        );
        assert_eq!(g[5].density, 1.5);
    }

    #[test]
    fn sweep_errors() {
        for bad in [
            "1,2",
            "density=",
            "density=0",
            "sigma=1.5",
            "foo=1",
            "density=1,1",
            "density=x",
        ] {
            assert!(parse_sweeps(&[bad.into()]).is_err(), "{bad}");
        }
        assert!(parse_sweeps(&["density=1".into(), "density=2".into()]).is_err());
        assert!(parse_sweeps(&[]).is_err());
    }

    /// A sweep of `n` distinct values of `key` in its range.
    fn values(key: &str, n: usize, max: f64) -> String {
        let v: Vec<String> = (1..=n).map(|i| (max * i as f64 / n as f64).to_string()).collect();
        format!("{key}={}", v.join(","))
    }

    #[test]
    fn a_grid_of_more_than_max_settings_is_refused_before_it_is_built() {
        // 100 × 100 settings: the limit, accepted.
        let ok = [values("density", 100, 2.0), values("sigma", 100, 1.0)];
        let s = parse_sweeps(&ok).unwrap();
        assert_eq!(grid(&DemandParams::default(), &s).len(), MAX_SETTINGS);
        // One value more: refused, naming the sizes (before: accepted, and three keys of 1000
        // values each made `grid` allocate 10⁹ settings and abort).
        let over = [values("density", 101, 2.0), values("sigma", 100, 1.0)];
        let e = parse_sweeps(&over).unwrap_err();
        assert!(
            matches!(e, StressError::TooManySettings { settings: 10_100, .. }),
            "{e:?}"
        );
        let m = e.to_string();
        assert!(
            m.starts_with("--sweep: the grid has density 101 × sigma 100 = 10100 settings, more than 10000"),
            "{m}"
        );
        let huge = [
            values("density", 1000, 2.0),
            values("sigma", 1000, 1.0),
            values("speed_dev", 1000, 10.0),
        ];
        let e = parse_sweeps(&huge).unwrap_err();
        assert!(
            matches!(
                e,
                StressError::TooManySettings {
                    settings: 1_000_000_000,
                    ..
                }
            ),
            "{e:?}"
        );
    }

    #[test]
    fn a_report_without_curves_removes_an_earlier_runs_curves() {
        use crate::scenario::GoalType;
        let setting = Setting {
            density: 1.0,
            sigma: 0.5,
            speed_dev: 0.1,
        };
        // Ten vehicles, one sample per fraction each, half of them right.
        let samples: Vec<SamplePosterior> = (0..=10u32)
            .flat_map(|k| {
                (0..10u32).map(move |a| SamplePosterior {
                    episode: 1,
                    agent_id: a,
                    frame_id: k,
                    fraction_observed: f64::from(k) / 10.0,
                    true_goal: usize::from(a >= 5),
                    true_goal_type: GoalType::StraightOn,
                    goals: vec![0, 1],
                    goal_types: vec![GoalType::StraightOn, GoalType::TurnLeft],
                    probs: vec![0.75, 0.25],
                })
            })
            .collect();
        let with = SettingResult {
            setting,
            seeds: vec![7],
            failed_seeds: vec![],
            vehicles: 10,
            scored_vehicles: 10,
            grit: Some(eval::evaluate(METHOD_GRIT, &samples).unwrap()),
            no_dt: Some(eval::evaluate(METHOD_NO_DT, &samples).unwrap()),
        };
        let report = |r: SettingResult| StressReport {
            scenario: "t".into(),
            seeds_per_setting: 1,
            duration: 10.0,
            settings: vec![r],
            failures: vec![],
        };
        let dir = tempfile::tempdir().unwrap();
        let (paths, summary) = write_stress_report(dir.path(), &report(with.clone())).unwrap();
        // The summary's row: samples, GRIT's accuracy and entropy, GRIT-no-DT's accuracy.
        let row = |summary: &str| -> Vec<String> {
            let line = summary.lines().find(|l| l.starts_with(&setting.label())).unwrap();
            line.split_whitespace().map(String::from).collect()
        };
        assert_eq!(
            row(&summary),
            [setting.label().as_str(), "110", "0.500", "0.811", "0.500"]
        );
        assert_eq!(paths.len(), REPORT_FILES.len());
        let curves = dir.path().join("stress.svg");
        assert!(curves.exists());
        // The table's figures: half the vehicles right at every fraction, each posterior
        // (0.75, 0.25), whose normalised entropy is 0.811278; the accuracy's SEM over the ten
        // vehicles is sqrt(0.25 * 10 / 9) / sqrt(10) = 1/6, the entropy's 0.
        let table = std::fs::read_to_string(dir.path().join("stress.csv")).unwrap();
        assert_eq!(
            table.lines().nth(1),
            Some("1,0.5,0.1,1,10,10,110,0.500000,0.811278,0.500000,0.166667,0.811278,0.000000,0.500000,0.811278,7,"),
            "{table}"
        );
        let pf = std::fs::read_to_string(dir.path().join("stress_per_fraction.csv")).unwrap();
        let rows: Vec<&str> = pf.lines().collect();
        assert_eq!(rows.len(), 1 + 2 * 11, "{pf}");
        assert_eq!(
            rows[1],
            "1,0.5,0.1,GRIT,0.0,10,0.500000,0.166667,0.811278,0.000000"
        );
        assert_eq!(
            rows[22],
            "1,0.5,0.1,GRIT-no-DT,1.0,10,0.500000,0.166667,0.811278,0.000000"
        );
        // The same directory, a run with no samples: no curves, and the old ones are gone.
        let without = SettingResult {
            scored_vehicles: 0,
            grit: None,
            no_dt: None,
            ..with
        };
        let (paths, summary) = write_stress_report(dir.path(), &report(without)).unwrap();
        assert_eq!(
            row(&summary)[1..].join(" "),
            "0 no samples: no vehicle was scored",
            "{summary}"
        );
        assert!(!paths.contains(&curves));
        for f in report_files(dir.path()) {
            assert_eq!(f.exists(), paths.contains(&f), "{}", f.display());
        }
    }

    #[test]
    fn seeds_are_deterministic_and_distinct() {
        let s = Setting {
            density: 1.0,
            sigma: 0.5,
            speed_dev: 0.1,
        };
        let t = Setting { density: 1.5, ..s };
        assert_eq!(derive_seed("a", &s, 0), derive_seed("a", &s, 0));
        let all = [
            derive_seed("a", &s, 0),
            derive_seed("a", &s, 1),
            derive_seed("a", &t, 0),
            derive_seed("b", &s, 0),
        ];
        for i in 0..all.len() {
            assert!(all[i] >= 1 && all[i] <= u32::MAX as u64);
            for j in 0..i {
                assert_ne!(all[i], all[j]);
            }
        }
    }
}
