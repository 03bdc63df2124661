//! `grit cosim`: online goal recognition in a live SUMO run, scored like `grit eval`;
//! `grit cosim-worker`: the worker side of `grit stress`.

use anyhow::Context;
use clap::Args;
use grit_sumo::cosim::{self, CosimConfig, CosimRun, Overhead, ReplayTrack};
use grit_sumo::eval;
use grit_sumo::scenario::{synthetic, Scenario};
use grit_sumo::tree::GritModel;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// `grit cosim`: run a scenario in SUMO and recognise every vehicle's goal online at every
/// step (or every K steps); score the predictions per fraction observed (GRIT and
/// GRIT-no-DT) and write a report directory.
#[derive(Debug, Args)]
pub struct CosimArgs {
    /// Scenario name (`sumo_nets/<name>/scenario.toml`).
    #[arg(long)]
    pub scenario: String,
    /// The model (default: `models/<scenario>.json` of the repository).
    #[arg(long, conflicts_with = "train_seeds")]
    pub model: Option<PathBuf>,
    /// Instead of loading a model, train one (default hyper-parameters) on simulated
    /// recordings of these seeds; it is saved as `<out>/model.json`.
    #[arg(long, value_delimiter = ',', num_args = 1.., value_parser = super::seed_arg)]
    pub train_seeds: Option<Vec<u64>>,
    /// Compute posteriors every K steps.
    #[arg(long, default_value_t = 1, value_parser = super::every_arg)]
    pub every: u32,
    /// Seeds, one run each (default: the scenario's test split).
    #[arg(long, value_delimiter = ',', num_args = 1.., value_parser = super::seed_arg)]
    pub seed: Option<Vec<u64>>,
    /// Simulated seconds per run (default: the scenario's `[source.sim] duration`), a whole
    /// number of the scenario's steps (0.04 s at 25 Hz).
    #[arg(long, value_parser = super::duration_arg)]
    pub duration: Option<f64>,
    /// Multiplies every arm's traffic density, in (0, 1000].
    #[arg(long, value_parser = super::density_arg)]
    pub density: Option<f64>,
    /// Driver imperfection (Krauss sigma, 0..1).
    #[arg(long, value_parser = super::sigma_arg)]
    pub sigma: Option<f64>,
    /// Standard deviation of the drivers' speed factor, 0..10.
    #[arg(long, value_parser = super::speed_dev_arg)]
    pub speed_dev: Option<f64>,
    /// Report directory.
    #[arg(long, default_value = "out/cosim", value_parser = super::out_dir_arg)]
    pub out: PathBuf,
    /// Also simulate a recording of each run and evaluate it offline (dataset + batch
    /// inference), side by side with the online scores (`online_vs_offline.csv`). Not with
    /// `--replay`: the recording run has no replayed vehicle, so its traffic is another run's.
    #[arg(long, conflicts_with = "replay")]
    pub offline: bool,
    /// Inject a vehicle driven along a recorded track (inD `XX_tracks.csv` in the scenario's
    /// frame, with its `XX_tracksMeta.csv` and `XX_recordingMeta.csv`).
    #[arg(long)]
    pub replay: Option<PathBuf>,
    /// The track to replay (default: the first car track that reaches a goal).
    #[arg(long, requires = "replay")]
    pub track_id: Option<u32>,
    /// Inject the replayed track at this simulated time (s, a whole number of the scenario's
    /// steps) instead of at its recorded first frame: its poses keep their spacing, shifted.
    #[arg(long, requires = "replay", value_parser = super::replay_at_arg)]
    pub replay_at: Option<f64>,
    /// Do not write the per-step predictions log.
    #[arg(long)]
    pub no_log: bool,
    /// Run GRIT on a second thread beside SUMO, a few batches of steps behind (same results; GRIT's
    /// time then overlaps SUMO's steps). The default when the machine has more than one core.
    #[arg(long, overrides_with = "no_pipeline")]
    pub pipeline: bool,
    /// Run GRIT inline, on SUMO's thread after each step (the default on a single core).
    #[arg(long, overrides_with = "pipeline")]
    pub no_pipeline: bool,
}

impl CosimArgs {
    /// Whether GRIT runs on its own thread: `--pipeline`, `--no-pipeline`, else when the machine
    /// has a second core for it.
    pub fn pipelined(&self) -> bool {
        if self.pipeline || self.no_pipeline {
            return self.pipeline;
        }
        cosim::pipeline_by_default()
    }
}

fn bar(len: u64) -> ProgressBar {
    let bar = ProgressBar::new(len);
    if std::io::stderr().is_terminal() && std::env::var_os("CI").is_none() {
        bar.set_style(
            ProgressStyle::with_template("cosim {msg} [{bar:40}] {percent}% ({elapsed}, eta {eta})")
                .expect("valid template")
                .progress_chars("=> "),
        );
    } else {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar
}

/// Loads `--model` (or the default) and checks it fits the scenario.
pub fn load_model(scenario: &Scenario, model: Option<&Path>) -> anyhow::Result<(GritModel, PathBuf)> {
    let path = model
        .map(Path::to_path_buf)
        .unwrap_or_else(|| grit_sumo::pipeline::default_model_path(scenario));
    if let Some(m) = grit_sumo::pipeline::missing_model(scenario, &path, model.is_some()) {
        match model {
            Some(_) => anyhow::bail!(m),
            None => anyhow::bail!(
                "{m}; train one with `{}` and pass it with --model M.json, or train in the run \
                 with --train-seeds",
                grit_sumo::pipeline::train_command(scenario)
            ),
        }
    }

    let m = grit_sumo::pipeline::load_model(&path, scenario)?;
    cosim::check_model(&m, scenario, &path)?;
    Ok((m, path))
}

fn read_replay(
    path: &Path,
    track_id: Option<u32>,
    scenario: &Scenario,
    dt: f64,
) -> anyhow::Result<ReplayTrack> {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .with_context(|| format!("{}: not a file name", path.display()))?;
    let id: u32 = name
        .strip_suffix("_tracks.csv")
        .and_then(|p| p.parse().ok())
        .with_context(|| {
            format!(
                "{}: expected an inD tracks file named XX_tracks.csv",
                path.display()
            )
        })?;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !path.is_file() {
        anyhow::bail!("{}: no such file", path.display());
    }
    let rec = grit_sumo::data::read_recording(dir, id)?;
    if (rec.meta.frame_rate * dt - 1.0).abs() > 1e-6 {
        anyhow::bail!(
            "{}: frame rate {} Hz, but scenario {} steps at {} Hz",
            path.display(),
            rec.meta.frame_rate,
            scenario.name,
            1.0 / dt
        );
    }
    let track = match track_id {
        Some(t) => rec
            .tracks
            .iter()
            .find(|x| x.id == t)
            .cloned()
            .with_context(|| format!("{}: no track {t}", path.display()))?,
        None => rec
            .tracks
            .iter()
            .find(|t| {
                t.class == grit_sumo::data::AgentClass::Car
                    && grit_sumo::dataset::label_track(scenario, &t.states).is_some()
            })
            .cloned()
            .with_context(|| {
                format!(
                    "{}: no car track reaches a goal of {}",
                    path.display(),
                    scenario.name
                )
            })?,
    };
    // The injected vehicle is a car in SUMO and predicted as a target; a pedestrian or a
    // bicycle driven as one would be neither what was recorded nor scored.
    let targets = grit_sumo::dataset::DEFAULT_TARGETS;
    if !targets.contains(&track.class) {
        anyhow::bail!(
            "{}: track {} is a {}; only tracks of the target classes ({}) can be replayed",
            path.display(),
            track.id,
            track.class.as_str(),
            targets.map(|c| c.as_str()).join(", ")
        );
    }
    Ok(ReplayTrack {
        source: path.to_path_buf(),
        track,
    })
}

/// `--replay-at T`: the track moved to start at step T / dt (a whole number of steps).
fn replay_at(r: ReplayTrack, t: f64, dt: f64) -> anyhow::Result<ReplayTrack> {
    let steps = synthetic::whole_steps(t, dt).with_context(|| {
        let (lo, hi) = synthetic::whole_steps_around(t, dt);
        format!(
            "--replay-at {}: not a whole number of the scenario's {} s steps (use {lo} or {hi})",
            grit_sumo::util::short_num(t),
            grit_sumo::util::short_num(dt),
        )
    })?;
    let moved = u32::try_from(steps as u64)
        .ok()
        .and_then(|f| r.starting_at(f))
        .with_context(|| {
            format!(
                "--replay-at {}: track {} of {} would end past the last frame a run can have",
                grit_sumo::util::short_num(t),
                r.track.id,
                r.source.display()
            )
        })?;
    Ok(moved)
}

/// The files `grit cosim` may write into `--out` for `seeds`, in the order it writes them:
/// `model.json` (with `--train-seeds`), per seed `predictions_seed<seed>.csv` (without
/// `--no-log`) and `replay_seed<seed>.{csv,svg,png}` (with `--replay`), the online report
/// ([`cosim::online_report_files`], timing included) and `online_vs_offline.{csv,txt}` (with
/// `--offline`). [`run`] checks them all before it writes anything.
pub fn output_files(a: &CosimArgs, seeds: &[u64]) -> Vec<PathBuf> {
    let mut paths = Vec::new();
    if a.train_seeds.is_some() {
        paths.push(a.out.join("model.json"));
    }
    for seed in seeds {
        if !a.no_log {
            paths.push(a.out.join(format!("predictions_seed{seed}.csv")));
        }
        if a.replay.is_some() {
            paths.extend(["csv", "svg", "png"].map(|e| a.out.join(format!("replay_seed{seed}.{e}"))));
        }
    }
    paths.extend(cosim::online_report_files(&a.out, true));
    if a.offline {
        paths.extend(["online_vs_offline.csv", "online_vs_offline.txt"].map(|n| a.out.join(n)));
    }
    paths
}

/// Files in `--out` that an earlier `grit cosim` wrote and this run (`seeds`) does not: per-seed
/// `predictions_seed<S>.csv` and `replay_seed<S>.{csv,svg,png}` of other seeds (or of this
/// run's seeds, when it has no log or no replay), and `online_vs_offline.{csv,txt}` without
/// `--offline`. `model.json` is never one: it may be the model this run was given.
pub fn stale_outputs(a: &CosimArgs, seeds: &[u64]) -> anyhow::Result<Vec<PathBuf>> {
    let written = output_files(a, seeds);
    let ours = |name: &str| {
        let per_seed = |prefix: &str, exts: &[&str]| {
            name.strip_prefix(prefix).is_some_and(|rest| {
                exts.iter().any(|e| {
                    rest.strip_suffix(e)
                        .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
                })
            })
        };
        per_seed("predictions_seed", &[".csv"])
            || per_seed("replay_seed", &[".csv", ".svg", ".png"])
            || name == "online_vs_offline.csv"
            || name == "online_vs_offline.txt"
    };
    let mut stale = Vec::new();
    let entries = std::fs::read_dir(&a.out).with_context(|| format!("listing {}", a.out.display()))?;
    for e in entries {
        let p = e.with_context(|| format!("listing {}", a.out.display()))?.path();
        if p.file_name().and_then(|n| n.to_str()).is_some_and(ours) && !written.contains(&p) {
            stale.push(p);
        }
    }
    stale.sort();
    Ok(stale)
}

/// Runs `grit cosim`.
pub fn run(a: CosimArgs) -> anyhow::Result<()> {
    let scenario = Scenario::by_name(&a.scenario)?;
    let src = synthetic::sumo_source(&scenario)?;
    let pm = cosim::prepared_map(&scenario)?;
    let seeds: Vec<u64> = match &a.seed {
        Some(s) => s.clone(),
        None => scenario.split.test.iter().map(|&s| s as u64).collect(),
    };
    if seeds.is_empty() {
        anyhow::bail!("scenario {} has no test seeds; pass --seed", scenario.name);
    }
    super::check_distinct("--seed", &seeds, "each seed is one run, reported by its seed")?;
    if let Some(t) = &a.train_seeds {
        super::check_distinct("--train-seeds", t, "each seed is one training recording")?;
        // As `grit demo` refuses overlapping splits: a model scored on its own training runs
        // says nothing about recognition.
        if let Some(s) = seeds.iter().find(|s| t.contains(s)) {
            anyhow::bail!(
                "seed {s} is both a test seed (--seed, default the scenario's split.test) and in \
                 --train-seeds: the model would be scored on its own training data"
            );
        }
    }
    let replay = match &a.replay {
        Some(p) => {
            let r = read_replay(p, a.track_id, &scenario, src.sim.step_length)?;
            Some(match a.replay_at {
                Some(t) => replay_at(r, t, src.sim.step_length)?,
                None => r,
            })
        }
        None => None,
    };
    // A model given is checked before anything is written (no empty output directory left).
    let given = match &a.train_seeds {
        Some(_) => None,
        None => Some(load_model(&scenario, a.model.as_deref())?.0),
    };
    // Every run (and every training run) is checked as it will be before anything runs or is
    // written: the demand and its size, a duration of whole steps.
    for &seed in &seeds {
        let cfg = run_config(&a, &scenario, src, seed, replay.as_ref())?;
        grit_sumo::simulate::check_params(&scenario, &cfg.simulate_params())?;
    }
    for &seed in a.train_seeds.iter().flatten() {
        let mut p = grit_sumo::simulate::SimulateParams::for_scenario(&scenario, seed)?;
        p.duration = a.duration.unwrap_or(src.sim.duration);
        grit_sumo::simulate::check_params(&scenario, &p)?;
    }
    // Every output is checked before the runs and before anything is written (--out is not
    // even created): a refused one leaves --out as it was.
    grit_sumo::util::check_file_targets(&output_files(&a, &seeds))?;
    let created = !a.out.exists();
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let result = run_into(&a, &scenario, src, &pm, &seeds, replay.as_ref(), given);
    if result.is_err() && created {
        // Nothing of a failed run is left (its outputs were staged): nor the directory it made.
        let _ = std::fs::remove_dir(&a.out);
    }
    result
}

/// The configuration of the run of `seed`, without its predictions log: the duration
/// (`--duration`, else the scenario's, lengthened to a replayed track's end), `--every`, the
/// pipeline, the traffic settings and the replayed track.
fn run_config(
    a: &CosimArgs,
    scenario: &Scenario,
    src: &synthetic::SumoSource,
    seed: u64,
    replay: Option<&ReplayTrack>,
) -> anyhow::Result<CosimConfig> {
    let mut cfg = CosimConfig::for_scenario(scenario, seed)?;
    cfg.duration = a.duration.unwrap_or(src.sim.duration);
    cfg.every = a.every;
    cfg.pipeline = a.pipelined();
    cfg.demand.set_settings(a.density, a.sigma, a.speed_dev);
    if let Some(r) = replay {
        let need = (r.track.final_frame() as f64 + 1.0) * src.sim.step_length;
        if a.duration.is_none() && cfg.duration < need {
            cfg.duration = need;
            // The replayed track, not --duration, sets this run's length: a run refused for
            // it (too long, too many vehicles) is the track's to explain.
            let why = || {
                format!(
                    "{}: track {} ends at frame {}, so the run (without --duration) lasts {} s",
                    r.source.display(),
                    r.track.id,
                    r.track.final_frame(),
                    grit_sumo::util::short_num(need)
                )
            };
            let max = synthetic::MAX_SIM_SECONDS;
            if need > max {
                anyhow::bail!("{}, more than the {max} s a run may last", why());
            }
            grit_sumo::simulate::check_params(scenario, &cfg.simulate_params()).with_context(why)?;
        }
        cfg.replay = Some(r.clone());
    }
    Ok(cfg)
}

/// Outputs written into a hidden directory inside `--out` and moved into place
/// ([`Staged::commit`]) only once the whole run has succeeded: a failed run (no vehicle
/// scored, a SUMO error in a later seed) leaves `--out` as it was.
struct Staged {
    dir: tempfile::TempDir,
    out: PathBuf,
    names: Vec<String>,
}

impl Staged {
    fn new(out: &Path) -> anyhow::Result<Self> {
        // A run killed before it finished (Ctrl-C) left its staging directory: nothing in it
        // was ever an output.
        if let Ok(entries) = std::fs::read_dir(out) {
            for e in entries.flatten() {
                if e.file_name().to_string_lossy().starts_with(".grit-cosim-") && e.path().is_dir() {
                    let _ = std::fs::remove_dir_all(e.path());
                }
            }
        }
        let dir = tempfile::Builder::new()
            .prefix(".grit-cosim-")
            .tempdir_in(out)
            .with_context(|| format!("creating a staging directory in {}", out.display()))?;
        Ok(Staged {
            dir,
            out: out.to_path_buf(),
            names: Vec::new(),
        })
    }
    /// Where to write the output `name` until [`Self::commit`].
    fn path(&mut self, name: &str) -> PathBuf {
        self.names.push(name.to_string());
        self.dir.path().join(name)
    }
    /// Moves every staged output that was written into `--out`.
    fn commit(self) -> anyhow::Result<()> {
        for n in &self.names {
            let from = self.dir.path().join(n);
            if from.exists() {
                let to = self.out.join(n);
                std::fs::rename(&from, &to).with_context(|| format!("moving {} into place", to.display()))?;
            }
        }
        Ok(())
    }
}

/// The runs of [`run`], once `--out` exists.
fn run_into(
    a: &CosimArgs,
    scenario: &Scenario,
    src: &synthetic::SumoSource,
    pm: &grit_sumo::map::query::PreparedMap,
    seeds: &[u64],
    replay: Option<&ReplayTrack>,
    given: Option<GritModel>,
) -> anyhow::Result<()> {
    let mut stage = Staged::new(&a.out)?;
    let duration = a.duration.unwrap_or(src.sim.duration);
    let model = match (&a.train_seeds, given) {
        (_, Some(m)) => m,
        (Some(seeds), None) => {
            eprintln!(
                "training a model on seeds {} ({duration} s each)",
                grit_sumo::util::comma_list(seeds)
            );
            let m = cosim::train_on_simulations(scenario, pm, seeds, duration)?;
            m.save(&stage.path("model.json"))?;
            m
        }
        (None, None) => unreachable!("a model is given or trained"),
    };
    let mut runs: Vec<CosimRun> = Vec::new();
    let mut total = Overhead::default();
    let mut offline_g = Vec::new();
    let mut offline_n = Vec::new();
    for &seed in seeds {
        // Checked in `run` before anything was written.
        let mut cfg = run_config(a, scenario, src, seed, replay)?;
        if !a.no_log {
            cfg.predictions_csv = Some(stage.path(&format!("predictions_seed{seed}.csv")));
        }
        let b = bar(1000);
        let run = cosim::run_cosim(scenario, pm, &model, &cfg, |t, end| {
            b.set_position(((t / end).clamp(0.0, 1.0) * 1000.0) as u64);
            b.set_message(format!("{} seed {seed} {t:.0}/{end:.0} s", scenario.name));
        })
        .with_context(|| format!("co-simulating scenario '{}' with seed {seed}", scenario.name))?;
        b.finish_and_clear();
        eprintln!(
            "seed {seed}: {} vehicles, {} scored, {} samples, overhead ratio {:.3} (wall clock {:.3})",
            run.vehicles,
            run.scored_vehicles,
            run.grit.len(),
            run.overhead.ratio(),
            run.overhead.ratio_wall()
        );
        total.add(&run.overhead);
        if let Some(r) = &run.replay {
            cosim::write_replay_csv(&stage.path(&format!("replay_seed{seed}.csv")), scenario, r)?;
            let replayed = match &replay {
                Some(x) => format!(
                    "track {} of {}",
                    x.track.id,
                    x.source.file_name().unwrap_or_default().to_string_lossy()
                ),
                None => "track".into(),
            };
            stage.path(&format!("replay_seed{seed}.svg"));
            stage.path(&format!("replay_seed{seed}.png"));
            cosim::plot_replay(
                &stage.dir.path().join(format!("replay_seed{seed}")),
                scenario,
                r,
                &replayed,
            )?;
            outln!(
                "replay: track {} → vehicle {} in the run; true goal {}; {} poses, seen {} steps, \
                 max pose error {:.3} m, {} posteriors",
                replay.as_ref().map(|x| x.track.id).unwrap_or(0),
                r.track_id,
                r.true_goal
                    .map(|g| scenario.goals[g].name.clone())
                    .unwrap_or_else(|| "none".into()),
                r.poses,
                r.observed,
                r.max_pose_error,
                r.points.len()
            )?;
            for p in r.points.iter().step_by((r.points.len() / 10).max(1)) {
                let probs: Vec<String> = p
                    .goals
                    .iter()
                    .zip(&p.grit)
                    .map(|(g, q)| format!("{}={q:.2}", scenario.goals[*g].name))
                    .collect();
                outln!("  t={:>7.2}s  GRIT {}", p.time, probs.join(" "))?;
            }
        }
        if a.offline {
            let (rec, _) =
                grit_sumo::simulate::simulate_scenario(scenario, &cfg.simulate_params(), |_, _| {})?;
            let (g, n) = cosim::offline_samples(scenario, pm, &model, &[rec])?;
            let (on, off, diff) = cosim::sample_differences(&run.grit, &g);
            eprintln!(
                "seed {seed} offline: {} samples; only online {on}, only offline {off}, posteriors differ {diff}",
                g.len()
            );
            offline_g.extend(g);
            offline_n.extend(n);
        }
        runs.push(run);
    }
    let evals = cosim::evaluate_runs(&runs)?;
    let title = format!(
        "{} online (cosim), seeds {}",
        scenario.name,
        grit_sumo::util::comma_list(seeds)
    );
    for f in cosim::online_report_files(Path::new(""), true) {
        stage.path(&f.to_string_lossy());
    }
    cosim::write_online_report(stage.dir.path(), &title, &runs, &evals)?;
    let ov = cosim::overhead_text(&total);
    outln!("{title}\n\n{}", eval::summary_table(&evals))?;
    if a.offline {
        let off = vec![
            eval::evaluate(cosim::METHOD_GRIT, &offline_g)?,
            eval::evaluate(cosim::METHOD_NO_DT, &offline_n)?,
        ];
        let txt = cosim::write_online_vs_offline(&stage.path("online_vs_offline.csv"), &evals, &off)?;
        grit_sumo::util::write_bytes_atomic(&stage.path("online_vs_offline.txt"), txt.as_bytes())?;
        outln!("online vs offline accuracy per fraction observed:\n{txt}")?;
    }
    out!("{ov}")?;
    stage.commit()?;
    // Only now, with this run's outputs in place: an earlier run's per-seed files would
    // contradict the report.
    let removed = grit_sumo::util::remove_stale_files(&stale_outputs(a, seeds)?)?;
    let names: Vec<String> = removed
        .iter()
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    outln!(
        "wrote {}{}",
        a.out.display(),
        match names.len() {
            0 => String::new(),
            n => format!(
                " (removed {n} file{} of an earlier run: {})",
                if n == 1 { "" } else { "s" },
                names.join(", ")
            ),
        }
    )?;
    Ok(())
}

/// Arguments of the hidden `grit cosim-worker` subcommand (none: the job comes on stdin).
#[derive(Debug, Args)]
pub struct CosimWorkerArgs {}

/// Serves one `cosim.stress` job (worker side of `grit stress`).
pub fn worker(_a: CosimWorkerArgs) -> anyhow::Result<()> {
    let code =
        grit_sumo::sumo::worker::serve(&[(grit_sumo::stress::JOB_KIND, grit_sumo::stress::handle_job)]);
    std::process::exit(code)
}
