//! Online goal recognition inside a running SUMO simulation (co-simulation).
//!
//! [`run_cosim`] starts a scenario's SUMO simulation in-process and, at every step (or every
//! `every` steps), computes the GRIT and GRIT-no-DT posteriors of every target vehicle on the
//! lane map from what has been observed so far, through [`OnlineFeatures`] (per-step features
//! from the lane-map caches; each vehicle's first observed state is kept for the goal types;
//! nothing is recomputed over the history).
//!
//! # Scoring: the same samples as the offline dataset
//! When a vehicle leaves the simulation (or the run ends), its predictions are scored against
//! its true goal with the definitions of [`crate::dataset`], applied to the states observed
//! online: true goal = [`label_track`] (the goal reached last), trajectory trimmed at the goal
//! frame, the multi-goal prefix (leading states with more than one reachable goal; tested
//! online at every step, the same answer as [`crate::goals::reachable_count`] `> 1`), kept when the
//! prefix is longer than [`MIN_PREFIX`] and the true goal is reachable from the first state,
//! and the 11 samples of [`sample_indices`] at fractions 0, 0.1, ..., 1. The posterior scored
//! at a sample is the one computed online at that step; with `every > 1` it is the latest one
//! computed at or before the sample's step (what the observer knew then). The samples become
//! [`eval::SamplePosterior`]s (episode = seed, agent id = the track id that
//! [`crate::simulate`] gives the vehicle) and go through [`eval::evaluate`], so online metrics
//! use exactly the code of `grit eval`.
//!
//! Track ids, states and the per-step agent order are those of [`crate::simulate`]: a
//! recording of the same run (same scenario, seed, duration and demand) gives the same
//! dataset rows, and with `every = 1` the online samples and posteriors equal the offline
//! ones (see [`offline_samples`]), with one documented difference: the offline frame view
//! drops *parked* tracks (first-to-last displacement < 1 m, known only once a track ends),
//! which an online observer cannot know; in a SUMO run these are only vehicles inserted in
//! the last second of the run.
//!
//! # Overhead
//! [`Overhead`] times, in the same run, SUMO's steps, reading the vehicle states (snapshot;
//! pose and motion only, [`crate::sumo::SnapshotFields::Motion`]: the lane getters GRIT does
//! not use are not called, so they do not pad SUMO's side of the ratio) and the GRIT work
//! (features, inference, bookkeeping, scoring, logging), with the features, the inference and
//! the scoring also timed apart. `benches/cosim.rs` prints the ratios per
//! scenario. What keeps the GRIT work small, every step exact (the posteriors are the offline
//! ones bit for bit):
//! - the frame view memoises every projection of a vehicle onto a lane and every distance
//!   along a route for the step, shared by the lane index, the candidate lanes and the
//!   vehicle-in-front search of every (vehicle, goal) ([`crate::features::FrameView`]);
//! - along-route distances start from the lane the vehicle was found in and look only at that
//!   lane's precomputed rivals on the route
//!   ([`crate::map::PreparedMap::dist_along_route_seeded`]);
//! - the interaction features (vehicle in front, oncoming vehicle) are computed only when a
//!   tree walk reaches a split on them ([`crate::infer::Recogniser::probs_planned`]);
//! - what depends on a vehicle's (goal, type) pairs alone (their trees and priors, and
//!   GRIT-no-DT's posterior) is kept while the pairs do not change;
//! - a vehicle with one reachable goal gets posterior 1 without features or trees (exact:
//!   `L·π / (L·π)` = 1, and the uniform fallback over one goal is 1 too);
//! - no allocation per vehicle and step (reused buffers, posteriors stored flat).
//!
//! Between computed steps (`every > 1`) only the states are taken and, until the multi-goal
//! prefix has ended, whether several goals are reachable
//! ([`PreparedMap::several_goals_reachable`], which tests first the start lane that proved it
//! at an earlier step); the frame view is rebuilt only when a vehicle appears.
//!
//! With [`CosimConfig::pipeline`] (`grit cosim` on more than one core, or `--pipeline`) GRIT
//! runs on a second thread, behind SUMO by the batches in flight (25 steps each, one simulated
//! second; at most about four, so the progress bar can run a few simulated seconds ahead of
//! GRIT's work and of the predictions log until the end): the main thread only steps SUMO,
//! reads the states and hands them over, so on a machine with a free core GRIT's time overlaps
//! SUMO's and the run's wall-clock time ([`Overhead::ratio_wall`]) stays close to SUMO's
//! alone. The GRIT thread processes the steps in order, so every result is the inline one
//! (tested). In batch runs that already use every core, leave it off
//! ([`CosimConfig::for_scenario`] does).

//! # Replay of an external vehicle
//! With [`CosimConfig::replay`] a recorded trajectory (inD format, in the scenario's frame) is
//! injected: at its first frame the vehicle is added, and before every step until its last
//! frame it is placed at the recorded pose with `moveToXY` (free placement), while SUMO's
//! traffic reacts to it. Its goal is predicted like any other vehicle's; its whole posterior
//! history is returned ([`ReplayResult`]). [`ReplayTrack::starting_at`] injects it at another
//! step (`grit cosim --replay-at`).

use crate::data::{AgentClass, AgentState, Recording, Track};
use crate::dataset::{self, label_track, multi_goal_prefix, sample_indices, MIN_PREFIX};
use crate::eval::{self, SamplePosterior};
use crate::features::{FrameAgent, OnlineFeatures};
use crate::infer::{Method, Recogniser};
use crate::map::{load_sumo_net, PreparedMap};
use crate::scenario::synthetic::{self, DemandParams};
use crate::scenario::{GoalType, Scenario};
use crate::simulate::class_of_vclass;
use crate::sumo::{Simulation, Snapshot};
use crate::tree::GritModel;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// An error specific to co-simulation input.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CosimError {
    /// The model was trained for another scenario (or for other goals).
    #[error("model {path}: {message}")]
    Model {
        /// The model file (or `"<in memory>"`).
        path: PathBuf,
        /// What does not match.
        message: String,
    },
    /// A parameter is out of range.
    #[error("cosim {scenario}: {message}")]
    Param {
        /// The scenario.
        scenario: String,
        /// What is wrong.
        message: String,
    },
    /// The replay track cannot be used.
    #[error("replay {path}: {message}")]
    Replay {
        /// The tracks file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// No vehicle's trajectory could be scored, so there are no metrics.
    #[error(
        "cosim (seeds {seeds}): no vehicle was scored ({vehicles} vehicles seen, {no_goal} reached no \
         goal): a vehicle is scored once it reaches a goal after more than 10 steps with several \
         goals reachable (run longer with --duration)"
    )]
    NothingScored {
        /// The runs' seeds, comma-separated.
        seeds: String,
        /// Vehicles seen in all runs.
        vehicles: u64,
        /// Target vehicles that reached no goal.
        no_goal: u64,
    },
}

/// Name of the injected vehicle in SUMO.
pub const REPLAY_VEHICLE: &str = "grit_replay";

/// A recorded track to inject ([`CosimConfig::replay`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayTrack {
    /// The tracks file it came from (for messages and the report).
    pub source: PathBuf,
    /// The track; `initial_frame` is the step (at the scenario's step length) at which it is
    /// injected, states are centre poses in the scenario's frame. SUMO places the vehicle at
    /// each pose; GRIT observes it at SUMO's pose with the recording's speeds and
    /// accelerations.
    pub track: Track,
}

impl ReplayTrack {
    /// The same track injected at step `frame` instead of its recorded first frame: every
    /// state moves by the same number of frames (`grit cosim --replay-at`). `None` when its
    /// last frame would not fit a `u32`.
    pub fn starting_at(&self, frame: u32) -> Option<ReplayTrack> {
        let mut track = self.track.clone();
        let last = frame.checked_add(u32::try_from(track.states.len().checked_sub(1)?).ok()?)?;
        track.initial_frame = frame;
        for (k, st) in track.states.iter_mut().enumerate() {
            st.frame = frame + k as u32;
        }
        debug_assert_eq!(track.final_frame(), last);
        Some(ReplayTrack {
            source: self.source.clone(),
            track,
        })
    }
}

/// Settings of one co-simulation run.
#[derive(Debug, Clone, PartialEq)]
pub struct CosimConfig {
    /// SUMO seed (also the episode id of the samples; must fit a `u32`).
    pub seed: u64,
    /// Simulated seconds: a whole number of the scenario's steps
    /// ([`crate::scenario::synthetic::check_whole_steps`]; the run refuses any other).
    pub duration: f64,
    /// The demand (start from the scenario's `[source.demand]`).
    pub demand: DemandParams,
    /// Compute posteriors every `every` steps (≥ 1; a vehicle's first step is always computed).
    pub every: u32,
    /// Write every computed posterior to this CSV (see [`PREDICTION_COLUMNS`]).
    pub predictions_csv: Option<PathBuf>,
    /// A recorded vehicle to inject and drive with `moveToXY`.
    pub replay: Option<ReplayTrack>,
    /// Run GRIT on a second thread beside SUMO (a few batches of steps behind), so that on a machine with a
    /// free core its work overlaps SUMO's steps instead of adding to them. Same results.
    pub pipeline: bool,
}

/// Whether `grit cosim` runs GRIT on its own thread by default: when the machine has a second
/// core for it. (Batch and stress jobs stay inline, their worker processes already use every
/// core; so does the demo's online scoring, whose overhead figure is the inline one.)
pub fn pipeline_by_default() -> bool {
    std::thread::available_parallelism().is_ok_and(|n| n.get() > 1)
}

impl CosimConfig {
    /// The SUMO run this configuration makes: its seed, duration and demand, the run
    /// `grit simulate` records ([`crate::simulate::check_params`] checks it as the run will).
    pub fn simulate_params(&self) -> crate::simulate::SimulateParams {
        crate::simulate::SimulateParams {
            seed: self.seed,
            duration: self.duration,
            demand: self.demand.clone(),
        }
    }

    /// The scenario's defaults for a seed: its demand and duration, every step, no log, GRIT
    /// inline.
    pub fn for_scenario(scenario: &Scenario, seed: u64) -> Result<Self, crate::Error> {
        let src = synthetic::sumo_source(scenario)?;
        Ok(CosimConfig {
            seed,
            duration: src.sim.duration,
            demand: (*src.demand).clone(),
            every: 1,
            predictions_csv: None,
            pipeline: false,
            replay: None,
        })
    }
}

/// Wall-clock seconds of the parts of a co-simulation, measured in the same run.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Overhead {
    /// Steps simulated.
    pub steps: u64,
    /// Vehicle states processed (sum over steps of the vehicles present).
    pub vehicle_steps: u64,
    /// Posteriors computed (vehicle × step, both methods).
    pub predictions: u64,
    /// Time in SUMO's `step()`.
    pub sumo_step_s: f64,
    /// Time reading every vehicle's pose and motion (`snapshot_fields`, motion only).
    pub snapshot_s: f64,
    /// Time of the GRIT work: states, features, inference, bookkeeping, scoring, logging.
    pub grit_s: f64,
    /// Part of `grit_s`: frame view and features.
    #[serde(default)]
    pub features_s: f64,
    /// Part of `grit_s`: posteriors (both methods), logging and storing them.
    #[serde(default)]
    pub inference_s: f64,
    /// Part of `grit_s`: labelling and scoring the vehicles that left.
    #[serde(default)]
    pub scoring_s: f64,
    /// Wall-clock seconds of the whole stepping loop (SUMO, GRIT, handing over).
    #[serde(default)]
    pub wall_s: f64,
    /// Whether GRIT ran on its own thread beside SUMO ([`CosimConfig::pipeline`]).
    #[serde(default)]
    pub pipelined: bool,
}

impl Overhead {
    /// (SUMO + GRIT) / SUMO with SUMO = stepping + reading the states, the cost of any
    /// co-simulation that observes the vehicles.
    pub fn ratio(&self) -> f64 {
        let sumo = self.sumo_step_s + self.snapshot_s;
        (sumo + self.grit_s) / sumo
    }

    /// Wall-clock ratio: the whole loop's wall time / (SUMO step + snapshot). Equals about
    /// [`Self::ratio`] inline; with [`CosimConfig::pipeline`] GRIT's time overlaps SUMO's.
    pub fn ratio_wall(&self) -> f64 {
        self.wall_s / (self.sumo_step_s + self.snapshot_s)
    }

    /// The strict ratio (step + snapshot + GRIT) / step: reading the states counted as overhead.
    pub fn ratio_strict(&self) -> f64 {
        (self.sumo_step_s + self.snapshot_s + self.grit_s) / self.sumo_step_s
    }

    /// Adds another run's times.
    pub fn add(&mut self, o: &Overhead) {
        self.steps += o.steps;
        self.vehicle_steps += o.vehicle_steps;
        self.predictions += o.predictions;
        self.sumo_step_s += o.sumo_step_s;
        self.snapshot_s += o.snapshot_s;
        self.grit_s += o.grit_s;
        self.features_s += o.features_s;
        self.inference_s += o.inference_s;
        self.scoring_s += o.scoring_s;
        self.wall_s += o.wall_s;
        self.pipelined |= o.pipelined;
    }
}

/// One computed posterior of the replayed vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayPoint {
    /// Frame (step index).
    pub frame: u32,
    /// Simulated time (s).
    pub time: f64,
    /// Where SUMO placed the vehicle (centre).
    pub x: f64,
    /// Where SUMO placed the vehicle (centre).
    pub y: f64,
    /// Distance between the SUMO pose and the recorded pose (m).
    pub pose_error: f64,
    /// The speed GRIT observed (m/s): the recording's, as its acceleration (see
    /// [`ReplayTrack`]).
    pub speed: f64,
    /// The longitudinal acceleration GRIT observed (m/s²), the recording's.
    pub acceleration: f64,
    /// Reachable goals.
    pub goals: Vec<usize>,
    /// GRIT posterior over `goals`.
    pub grit: Vec<f64>,
    /// GRIT-no-DT posterior over `goals`.
    pub no_dt: Vec<f64>,
}

/// The replayed vehicle's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayResult {
    /// Its track id in the run.
    pub track_id: u32,
    /// Its true goal (label of the recorded poses), if it reached one.
    pub true_goal: Option<usize>,
    /// Recorded states injected.
    pub poses: usize,
    /// Steps at which SUMO reported it.
    pub observed: usize,
    /// Largest distance between a SUMO pose and the recorded pose (m).
    pub max_pose_error: f64,
    /// Every posterior computed for it, in time order.
    pub points: Vec<ReplayPoint>,
}

/// The outcome of one co-simulation run.
#[derive(Debug, Clone, PartialEq)]
pub struct CosimRun {
    /// The seed.
    pub seed: u64,
    /// Scored samples, GRIT.
    pub grit: Vec<SamplePosterior>,
    /// Scored samples, GRIT-no-DT (same keys as `grit`).
    pub no_dt: Vec<SamplePosterior>,
    /// Vehicles seen.
    pub vehicles: u64,
    /// Target vehicles whose trajectory was scored.
    pub scored_vehicles: u64,
    /// Target vehicles that reached no goal.
    pub no_goal: u64,
    /// Timings.
    pub overhead: Overhead,
    /// Per-step GRIT time per vehicle with at least one reachable goal (s), for the timing plot.
    pub grit_per_vehicle_s: Vec<f64>,
    /// The replayed vehicle, when one was injected.
    pub replay: Option<ReplayResult>,
}

/// Columns of the predictions log: one row per computed (step, vehicle); `goals`, their
/// `goal_types` for the vehicle and the probabilities are `;`-separated lists in goal order.
pub const PREDICTION_COLUMNS: [&str; 9] = [
    "time",
    "frame",
    "track_id",
    "vehicle",
    "goals",
    "goal_types",
    "grit",
    "grit_no_dt",
    "grit_predicted",
];

/// Checks that `model` fits `scenario`: same scenario name and every goal index in range.
pub fn check_model(model: &GritModel, scenario: &Scenario, path: &Path) -> Result<(), CosimError> {
    let bad = |message: String| CosimError::Model {
        path: path.to_path_buf(),
        message,
    };
    if model.scenario != scenario.name {
        return Err(bad(format!(
            "trained for scenario {:?}, not {:?}",
            model.scenario, scenario.name
        )));
    }
    let n = scenario.goals.len();
    if let Some(g) = model
        .trees
        .iter()
        .map(|t| t.goal)
        .chain(model.priors.iter().map(|p| p.goal))
        .find(|&g| g >= n)
    {
        return Err(bad(format!(
            "refers to goal {g} but scenario {} has {n} goals",
            scenario.name
        )));
    }
    Ok(())
}

/// The prepared lane map of a SUMO scenario (its `.net.xml` with the scenario's goals).
pub fn prepared_map(scenario: &Scenario) -> Result<PreparedMap, crate::Error> {
    let net = synthetic::net_path(scenario)?;
    let map = load_sumo_net(&net)?;
    // The checks a recording run makes (arms on the net, goals on exits), so that a scenario
    // `grit simulate` refuses is not co-simulated either.
    crate::simulate::check_scenario_on_net(scenario, &map, &net)?;
    Ok(PreparedMap::new(map, &scenario.goals)?)
}

/// What is kept per vehicle while it is in the simulation.
struct Live {
    track_id: u32,
    class: AgentClass,
    /// Observed states, one per step present. Features, labels and scores read the pose and
    /// the vehicle-frame motion only, so the world-frame `vx, vy, ax, ay` are left NaN (no
    /// trigonometry per vehicle and step); a recording of the run ([`crate::simulate`]) has
    /// them.
    states: Vec<AgentState>,
    /// Per state: whether more than one goal was reachable (the multi-goal prefix is the run
    /// of leading `true`s; values after the first `false` are not computed and left `false`).
    several: Vec<bool>,
    /// Whether a `false` has been stored (the multi-goal prefix has ended).
    prefix_ended: bool,
    /// The last pose (bits of x, y, heading) tested between posterior steps, with the answer:
    /// a stopped vehicle's next answer is the same, not recomputed.
    several_memo: Option<([u64; 3], bool)>,
    /// A start lane that proved several goals reachable at an earlier step, tested first
    /// ([`PreparedMap::several_goals_reachable`]).
    witness: Option<crate::map::LaneIdx>,
    /// What depends on the vehicle's (goal, type) pairs alone, for the last pairs seen.
    pairs: PairsMemo,
    /// Computed posteriors, in state order, stored flat (no allocation per step).
    posts: Posts,
    last_frame: u32,
}

/// The (goal, type) pairs of a vehicle's last posterior with what depends on them alone: their
/// plan ([`Recogniser::plan`]: trees and priors) and GRIT-no-DT's posterior (priors only). A
/// vehicle keeps its pairs over many steps, so these are computed when the pairs change.
#[derive(Default)]
struct PairsMemo {
    pairs: Vec<(usize, crate::scenario::GoalType)>,
    plan: Vec<crate::infer::PlannedGoal>,
    no_dt: Vec<f64>,
}

impl PairsMemo {
    /// Makes the memo hold `pairs` (recomputing its plan and GRIT-no-DT posterior only when
    /// they differ from those it holds).
    fn update(
        &mut self,
        r: &Recogniser<'_>,
        pairs: &[(usize, crate::scenario::GoalType)],
    ) -> Result<(), crate::infer::InferError> {
        if self.pairs != pairs {
            // No pairs (matching no list a posterior is computed for) until both are redone.
            self.pairs.clear();
            r.plan(pairs, &mut self.plan)?;
            r.probs_planned(&self.plan, Method::NoDt, |_, _| 0.0, &mut self.no_dt)?;
            self.pairs.extend_from_slice(pairs);
        }
        Ok(())
    }
}

/// Posteriors of one vehicle: the `k`-th is at state `state[k]` over the goals
/// `goals[start[k]..start[k + 1]]` (the last one ends at `goals.len()`), with GRIT and
/// GRIT-no-DT probabilities at the same positions.
#[derive(Default)]
struct Posts {
    state: Vec<u32>,
    start: Vec<u32>,
    goals: Vec<usize>,
    types: Vec<GoalType>,
    grit: Vec<f64>,
    no_dt: Vec<f64>,
}

/// One stored posterior of a vehicle ([`Posts::get`]).
struct PostRef<'a> {
    /// The state it was computed at (index into the vehicle's states).
    state: u32,
    goals: &'a [usize],
    /// The goal type of each of `goals`.
    types: &'a [GoalType],
    grit: &'a [f64],
    no_dt: &'a [f64],
}

impl Posts {
    fn len(&self) -> usize {
        self.state.len()
    }
    fn push(
        &mut self,
        state: u32,
        goals: impl Iterator<Item = (usize, GoalType)>,
        grit: &[f64],
        no_dt: &[f64],
    ) {
        self.state.push(state);
        self.start.push(self.goals.len() as u32);
        for (g, t) in goals {
            self.goals.push(g);
            self.types.push(t);
        }
        self.grit.extend_from_slice(grit);
        self.no_dt.extend_from_slice(no_dt);
    }
    /// The `k`-th posterior.
    fn get(&self, k: usize) -> PostRef<'_> {
        let a = self.start[k] as usize;
        let b = self.start.get(k + 1).map_or(self.goals.len(), |&e| e as usize);
        PostRef {
            state: self.state[k],
            goals: &self.goals[a..b],
            types: &self.types[a..b],
            grit: &self.grit[a..b],
            no_dt: &self.no_dt[a..b],
        }
    }
}

fn join_f(v: &[f64]) -> String {
    v.iter().map(|p| format!("{p:.6}")).collect::<Vec<_>>().join(";")
}

/// Scores one finished vehicle: the dataset's labelling and samples on its observed states.
fn score(
    scenario: &Scenario,
    pm: &PreparedMap,
    episode: u32,
    live: &Live,
    grit: &mut Vec<SamplePosterior>,
    no_dt: &mut Vec<SamplePosterior>,
) -> ScoreOutcome {
    if !dataset::DEFAULT_TARGETS.contains(&live.class) || live.states.is_empty() {
        return ScoreOutcome::NotTarget;
    }
    let Some(lab) = label_track(scenario, &live.states) else {
        return ScoreOutcome::NoGoal;
    };
    let n = lab.trimmed_len;
    let prefix = live.several[..n].iter().position(|&m| !m).unwrap_or(n);
    debug_assert_eq!(prefix, multi_goal_prefix(pm, &live.states[..n]));
    if prefix <= MIN_PREFIX {
        return ScoreOutcome::Excluded;
    }
    // The true goal must be reachable from the first state (first posterior is at index 0).
    if live.posts.len() == 0 {
        return ScoreOutcome::Excluded;
    }
    // The true goal's type is its type from the first state, as the dataset's `true_goal_type`.
    let first = live.posts.get(0);
    let true_goal_type = match first.goals.iter().position(|&g| g == lab.true_goal) {
        Some(i) if first.state == 0 => first.types[i],
        _ => return ScoreOutcome::Excluded,
    };
    for (k, idx) in sample_indices(prefix).into_iter().enumerate() {
        let pos = live.posts.state.partition_point(|&p| p as usize <= idx);
        if pos == 0 {
            continue;
        }
        let post = live.posts.get(pos - 1);
        let base = SamplePosterior {
            episode,
            agent_id: live.track_id,
            frame_id: live.states[idx].frame,
            fraction_observed: k as f64 / 10.0,
            true_goal: lab.true_goal,
            true_goal_type,
            goals: post.goals.to_vec(),
            goal_types: post.types.to_vec(),
            probs: post.grit.to_vec(),
        };
        no_dt.push(SamplePosterior {
            probs: post.no_dt.to_vec(),
            ..base.clone()
        });
        grit.push(base);
    }
    ScoreOutcome::Scored
}

enum ScoreOutcome {
    NotTarget,
    NoGoal,
    Excluded,
    Scored,
}

/// Runs one co-simulation. `progress` is called about once per simulated second with
/// (simulated time, duration). Deterministic for a given scenario, model and config.
pub fn run_cosim(
    scenario: &Scenario,
    pm: &PreparedMap,
    model: &GritModel,
    cfg: &CosimConfig,
    mut progress: impl FnMut(f64, f64),
) -> Result<CosimRun, crate::Error> {
    check_model(model, scenario, Path::new("<model>"))?;
    if pm.num_goals() != scenario.goals.len() {
        return Err(CosimError::Param {
            scenario: scenario.name.clone(),
            message: format!(
                "the prepared map has {} goals, the scenario {}",
                pm.num_goals(),
                scenario.goals.len()
            ),
        }
        .into());
    }
    {
        let bad = |message: String| CosimError::Param {
            scenario: scenario.name.clone(),
            message,
        };
        crate::sumo::check_seed(cfg.seed).map_err(|e| bad(e.to_string()))?;
        if cfg.every == 0 {
            return Err(bad("--every must be at least 1".into()).into());
        }
    }
    // The same SUMO run as `grit simulate` (demand, options, frames), so that online scoring
    // sees exactly the states a recording of this run holds.
    let prepared = crate::simulate::prepare(scenario, &cfg.simulate_params())?;
    let (args, dt, frames) = (prepared.args.clone(), prepared.step_length, prepared.frames);
    if let Some(r) = &cfg.replay {
        if r.track.states.is_empty() {
            return Err(CosimError::Replay {
                path: r.source.clone(),
                message: format!("track {} has no states", r.track.id),
            }
            .into());
        }
        if r.track.final_frame() >= frames {
            return Err(CosimError::Replay {
                path: r.source.clone(),
                message: format!(
                    "track {} ends at frame {} but the run has {frames} frames (--duration {})",
                    r.track.id,
                    r.track.final_frame(),
                    cfg.duration
                ),
            }
            .into());
        }
    }
    let log = match &cfg.predictions_csv {
        Some(p) => Some(PredictionLog::create(p)?),
        None => None,
    };
    let mut side = GritSide {
        scenario,
        pm,
        cfg,
        dt,
        frames,
        episode: cfg.seed as u32,
        recogniser: Recogniser::new(model),
        online: OnlineFeatures::new(pm)
            .with_min_goals_for_features(2)
            .with_lazy_interactions(true),
        log,
        live: Vec::new(),
        open_of: Vec::new(),
        next_track: 0,
        out: CosimRun {
            seed: cfg.seed,
            grit: Vec::new(),
            no_dt: Vec::new(),
            vehicles: 0,
            scored_vehicles: 0,
            no_goal: 0,
            overhead: Overhead::default(),
            grit_per_vehicle_s: Vec::new(),
            replay: None,
        },
        agents: Vec::new(),
        agent_syms: Vec::new(),
        goal_types: Vec::new(),
        feats: crate::features::OnlineStep::default(),
        pg: Vec::new(),
        pn: Vec::new(),
        goals_buf: Vec::new(),
        types_buf: Vec::new(),
        order: Vec::new(),
        sorted_agents: Vec::new(),
        sorted_syms: Vec::new(),
        finished: Vec::new(),
        new_ids: Vec::new(),
        open: Vec::new(),
        replay_res: cfg.replay.as_ref().map(|_| ReplayResult {
            track_id: u32::MAX,
            true_goal: None,
            poses: 0,
            observed: 0,
            max_pose_error: 0.0,
            points: Vec::new(),
        }),
        replay_track_live: None,
        names: Vec::new(),
    };
    let mut sim = Simulation::start_args(&args, Some(frames as f64 * dt), dt)?;
    let mut snap = Snapshot::default();
    let mut replay_sym: Option<u32> = None;
    let mut sumo = Overhead::default();
    let mut poses = 0usize;
    let wall0 = Instant::now();
    // One SUMO step: drive the external vehicle, step, read the states.
    let mut sumo_step = |sim: &mut Simulation,
                         snap: &mut Snapshot,
                         frame: u32,
                         replay_sym: &mut Option<u32>|
     -> Result<Option<AgentState>, crate::Error> {
        let mut replay_pose = None;
        if let Some(r) = &cfg.replay {
            if let Some(st) = r.track.at(frame) {
                if frame == r.track.initial_frame {
                    let edge = start_edge(pm, st).ok_or_else(|| CosimError::Replay {
                        path: r.source.clone(),
                        message: format!(
                            "track {} starts at ({:.2}, {:.2}), on no lane of {}",
                            r.track.id, st.x, st.y, scenario.name
                        ),
                    })?;
                    sim.add_external_vehicle(REPLAY_VEHICLE, &[edge.as_str()], None)?;
                }
                sim.move_to_pose(REPLAY_VEHICLE, st.x, st.y, st.heading)?;
                replay_pose = Some(*st);
                poses += 1;
            }
        }
        let t0 = Instant::now();
        sim.step()?;
        let t1 = Instant::now();
        sim.snapshot_fields(snap, crate::sumo::SnapshotFields::Motion)?;
        let t2 = Instant::now();
        sumo.sumo_step_s += (t1 - t0).as_secs_f64();
        sumo.snapshot_s += (t2 - t1).as_secs_f64();
        sumo.steps += 1;
        sumo.vehicle_steps += snap.vehicles.len() as u64;
        if replay_sym.is_none() && replay_pose.is_some() {
            *replay_sym = sim.lookup(REPLAY_VEHICLE).map(|s| s.0);
        }
        Ok(replay_pose)
    };
    if cfg.pipeline {
        // GRIT on its own thread, a few batches behind SUMO: the main thread steps SUMO and sends
        // each step's states (and the names new since the last step); the GRIT thread
        // processes the steps in order, so the results are those of the inline loop.
        // Steps go over in batches of PIPELINE_BATCH: a SUMO step takes only tens of µs, and
        // waking the other thread for every one of them costs more than GRIT's work.
        let (tx, rx) = std::sync::mpsc::sync_channel::<Batch>(2);
        // Emptied batches come back for reuse, so that the steady state allocates nothing.
        let (back_tx, back_rx) = std::sync::mpsc::channel::<Batch>();
        let res = std::thread::scope(|sc| -> Result<(), crate::Error> {
            let worker = sc.spawn(|| -> Result<(), crate::Error> {
                for mut batch in rx {
                    let mut names = std::mem::take(&mut side.names);
                    names.append(&mut batch.names);
                    let mut r = Ok(());
                    for st in &batch.steps {
                        r = side.step(
                            st.frame,
                            &batch.vehicles[st.start..st.end],
                            &names,
                            st.replay_pose.as_ref(),
                            st.replay_sym,
                        );
                        if r.is_err() {
                            break;
                        }
                    }
                    side.names = names;
                    r?;
                    batch.steps.clear();
                    batch.vehicles.clear();
                    let _ = back_tx.send(batch);
                }
                Ok(())
            });
            let mut sent_names = 0usize;
            let mut main = || -> Result<(), crate::Error> {
                let mut batch = Batch::default();
                for frame in 0..frames {
                    let replay_pose = match sumo_step(&mut sim, &mut snap, frame, &mut replay_sym) {
                        Ok(p) => p,
                        Err(e) => {
                            // The steps before it still go to GRIT, so that an earlier GRIT
                            // error wins as it does inline.
                            let _ = tx.send(std::mem::take(&mut batch));
                            return Err(e);
                        }
                    };
                    let all = sim.symbol_names();
                    let start = batch.vehicles.len();
                    batch.vehicles.extend_from_slice(&snap.vehicles);
                    batch.names.extend_from_slice(&all[sent_names..]);
                    sent_names = all.len();
                    batch.steps.push(StepMeta {
                        frame,
                        start,
                        end: batch.vehicles.len(),
                        replay_pose,
                        replay_sym,
                    });
                    if batch.steps.len() == PIPELINE_BATCH || frame + 1 == frames {
                        let next = back_rx.try_recv().unwrap_or_default();
                        if tx.send(std::mem::replace(&mut batch, next)).is_err() {
                            // The GRIT thread stopped: its error is reported below.
                            break;
                        }
                    }
                    if frame % 25 == 0 || frame + 1 == frames {
                        progress(frame as f64 * dt, cfg.duration);
                    }
                }
                Ok(())
            };
            let sent = main();
            drop(tx);
            let grit = worker.join().unwrap_or_else(|_| {
                Err(CosimError::Param {
                    scenario: scenario.name.clone(),
                    message: "the GRIT thread panicked".into(),
                }
                .into())
            });
            grit.and(sent)
        });
        res?;
    } else {
        for frame in 0..frames {
            let replay_pose = sumo_step(&mut sim, &mut snap, frame, &mut replay_sym)?;
            side.step(
                frame,
                &snap.vehicles,
                sim.symbol_names(),
                replay_pose.as_ref(),
                replay_sym,
            )?;
            if frame % 25 == 0 || frame + 1 == frames {
                progress(frame as f64 * dt, cfg.duration);
            }
        }
    }
    let wall_s = wall0.elapsed().as_secs_f64();
    sim.close()?;
    let mut out = side.finish()?;
    out.overhead.sumo_step_s = sumo.sumo_step_s;
    out.overhead.snapshot_s = sumo.snapshot_s;
    out.overhead.steps = sumo.steps;
    out.overhead.vehicle_steps = sumo.vehicle_steps;
    out.overhead.wall_s = wall_s;
    out.overhead.pipelined = cfg.pipeline;
    if let Some(rr) = &mut out.replay {
        rr.poses = poses;
    }
    Ok(out)
}

/// Steps handed to the GRIT thread at a time in pipelined mode (one simulated second at 25 Hz).
const PIPELINE_BATCH: usize = 25;

/// Steps handed over to the GRIT thread in one message (pipelined mode).
#[derive(Default)]
struct Batch {
    steps: Vec<StepMeta>,
    /// Every step's vehicle states, one after the other.
    vehicles: Vec<crate::sumo::VehicleState>,
    /// Symbol names new since the previous batch (SUMO's table only grows).
    names: Vec<String>,
}

/// One SUMO step of a [`Batch`]: its vehicles are `vehicles[start..end]`.
struct StepMeta {
    frame: u32,
    start: usize,
    end: usize,
    replay_pose: Option<AgentState>,
    replay_sym: Option<u32>,
}

/// Everything GRIT keeps during a co-simulation: the online features, the vehicles' histories
/// and posteriors, the scores; fed one SUMO step at a time ([`GritSide::step`]).
struct GritSide<'a> {
    scenario: &'a Scenario,
    pm: &'a PreparedMap,
    cfg: &'a CosimConfig,
    dt: f64,
    frames: u32,
    episode: u32,
    recogniser: Recogniser<'a>,
    online: OnlineFeatures<'a>,
    log: Option<PredictionLog>,
    live: Vec<Live>,
    /// Symbol → index into `live`.
    open_of: Vec<Option<u32>>,
    next_track: u32,
    out: CosimRun,
    agents: Vec<FrameAgent>,
    /// Symbol per agent, same order as `agents`.
    agent_syms: Vec<u32>,
    goal_types: Vec<(usize, crate::scenario::GoalType)>,
    feats: crate::features::OnlineStep,
    pg: Vec<f64>,
    pn: Vec<f64>,
    goals_buf: Vec<usize>,
    /// Reused buffer: the goal types of one row of the predictions log.
    types_buf: Vec<GoalType>,
    order: Vec<usize>,
    sorted_agents: Vec<FrameAgent>,
    sorted_syms: Vec<u32>,
    finished: Vec<u32>,
    new_ids: Vec<u32>,
    /// Symbols of the vehicles with an open track.
    open: Vec<u32>,
    replay_res: Option<ReplayResult>,
    replay_track_live: Option<u32>,
    /// Symbol names (pipelined mode: the GRIT thread's copy of SUMO's table).
    names: Vec<String>,
}

impl GritSide<'_> {
    /// Processes one step's states (`names` indexed by symbol).
    fn step(
        &mut self,
        frame: u32,
        vehicles: &[crate::sumo::VehicleState],
        names: &[String],
        replay_pose: Option<&AgentState>,
        replay_sym: Option<u32>,
    ) -> Result<(), crate::Error> {
        let t_start = Instant::now();
        let (scenario, pm, cfg, dt, frames, episode) = (
            self.scenario,
            self.pm,
            self.cfg,
            self.dt,
            self.frames,
            self.episode,
        );
        let names_of = |s: crate::sumo::Sym| names.get(s.0 as usize).map(String::as_str).unwrap_or("");
        let time = frame as f64 * dt;
        // GRIT work starts here.
        self.agents.clear();
        self.agent_syms.clear();
        self.new_ids.clear();
        for v in vehicles {
            let sym = v.id.0 as usize;
            if self.open_of.len() <= sym {
                self.open_of.resize(sym + 1, None);
            }
            // A replayed vehicle is followed only while it is driven by the recording.
            if Some(v.id.0) == replay_sym && replay_pose.is_none() {
                continue;
            }
            let idx = match self.open_of[sym] {
                Some(i) => i,
                None => {
                    let vclass = names_of(v.vclass);
                    let class = if Some(v.id.0) == replay_sym {
                        cfg.replay
                            .as_ref()
                            .map(|r| r.track.class)
                            .unwrap_or(AgentClass::Car)
                    } else {
                        class_of_vclass(vclass).ok_or_else(|| {
                            crate::simulate::SimulateError::UnknownClass {
                                vehicle: names_of(v.id).to_string(),
                                vclass: vclass.to_string(),
                            }
                        })?
                    };
                    let i = self.live.len() as u32;
                    self.live.push(Live {
                        track_id: self.next_track,
                        class,
                        states: Vec::new(),
                        several: Vec::new(),
                        prefix_ended: false,
                        several_memo: None,
                        witness: None,
                        pairs: PairsMemo::default(),
                        posts: Posts::default(),
                        last_frame: frame,
                    });
                    if Some(v.id.0) == replay_sym {
                        self.replay_track_live = Some(i);
                    }
                    self.next_track += 1;
                    self.out.vehicles += 1;
                    self.open_of[sym] = Some(i);
                    self.open.push(sym as u32);
                    i
                }
            };
            let l = &mut self.live[idx as usize];
            let a_lat = match l.states.last() {
                Some(prev) => (v.lat_speed - prev.v_lat) / dt,
                None => 0.0,
            };
            // The world-frame components are not read online (see `Live::states`).
            let mut st = AgentState {
                frame,
                x: v.x,
                y: v.y,
                heading: v.heading,
                vx: f64::NAN,
                vy: f64::NAN,
                ax: f64::NAN,
                ay: f64::NAN,
                v_lon: v.speed,
                v_lat: v.lat_speed,
                a_lon: v.accel,
                a_lat,
            };
            // The replayed vehicle moves as recorded: SUMO places it, but its speed and
            // acceleration are the recording's. SUMO's own figures for a vehicle moved by
            // moveToXY are finite differences of the poses, and on the step it is inserted SUMO
            // has no previous pose (it reports the insertion speed).
            if let (Some(rp), true) = (replay_pose, Some(v.id.0) == replay_sym) {
                st.v_lon = rp.v_lon;
                st.v_lat = rp.v_lat;
                st.a_lon = rp.a_lon;
                st.a_lat = rp.a_lat;
            }
            if l.states.is_empty() {
                self.new_ids.push(l.track_id);
            }
            l.states.push(st);
            l.several.push(false);
            l.last_frame = frame;
            self.agents.push(FrameAgent {
                id: l.track_id,
                class: l.class,
                state: st,
            });
            self.agent_syms.push(v.id.0);
        }
        // Recording order (track id), as the offline frame view.
        self.order.clear();
        self.order.extend(0..self.agents.len());
        self.order.sort_by_key(|&i| self.agents[i].id);
        self.sorted_agents.clear();
        self.sorted_agents
            .extend(self.order.iter().map(|&i| self.agents[i]));
        self.sorted_syms.clear();
        self.sorted_syms
            .extend(self.order.iter().map(|&i| self.agent_syms[i]));
        let compute_all = frame.is_multiple_of(cfg.every);
        let tf0 = Instant::now();
        // Between computed steps the frame view is only rebuilt when a vehicle is new.
        if compute_all || !self.new_ids.is_empty() {
            self.online.step_into(
                &self.sorted_agents,
                |a| {
                    dataset::DEFAULT_TARGETS.contains(&a.class)
                        && (compute_all || self.new_ids.contains(&a.id))
                },
                &mut self.feats,
            );
        } else {
            self.feats.vehicles.clear();
        }
        let tf1 = Instant::now();
        self.out.overhead.features_s += (tf1 - tf0).as_secs_f64();
        let mut fi = 0usize;
        let mut n_pred = 0usize;
        for (ai, a) in self.sorted_agents.iter().enumerate() {
            let li = self.open_of[self.sorted_syms[ai] as usize].expect("present vehicles are open") as usize;
            let l = &mut self.live[li];
            let si = l.states.len() - 1;
            let k = if fi < self.feats.vehicles.len() && self.feats.vehicles[fi].0 == a.id {
                fi += 1;
                Some(fi - 1)
            } else {
                None
            };
            let Some(k) = k else {
                if !(compute_all || si == 0 || l.prefix_ended) && dataset::DEFAULT_TARGETS.contains(&a.class)
                {
                    // Not computed this step: only the multi-goal prefix test, until
                    // the prefix has ended.
                    let pose = [
                        a.state.x.to_bits(),
                        a.state.y.to_bits(),
                        a.state.heading.to_bits(),
                    ];
                    let m = match l.several_memo {
                        Some((p, m)) if p == pose => m,
                        _ => {
                            let p = crate::map::Point::new(a.state.x, a.state.y);
                            let m = pm.several_goals_reachable(&p, a.state.heading, &mut l.witness);
                            l.several_memo = Some((pose, m));
                            m
                        }
                    };
                    l.several[si] = m;
                }
                l.prefix_ended |= !l.several[si];
                continue;
            };
            let (_, g0, g1) = self.feats.vehicles[k];
            l.several[si] = g1 - g0 > 1;
            l.prefix_ended |= !l.several[si];
            if self.feats.computed[k] {
                self.goal_types.clear();
                self.goal_types.extend(
                    self.feats.goals[g0..g1]
                        .iter()
                        .map(|g| (g.goal.goal, g.goal.goal_type)),
                );
                let m = &mut l.pairs;
                m.update(&self.recogniser, &self.goal_types)?;
                // The interaction features are computed only when a tree walk needs them.
                self.recogniser.probs_planned(
                    &m.plan,
                    Method::Grit,
                    |j, f| self.online.fill(&mut self.feats, g0 + j, f),
                    &mut self.pg,
                )?;
                self.pn.clone_from(&m.no_dt);
            } else {
                // One reachable goal: the posterior is 1 for it (`L·π / (L·π)`, or the
                // uniform fallback over one goal), with either method.
                debug_assert_eq!(g1 - g0, 1);
                self.pg.clear();
                self.pg.push(1.0);
                self.pn.clear();
                self.pn.push(1.0);
            }
            let gf = self.feats.goals_of(k);
            n_pred += 1;
            if let Some(log) = &mut self.log {
                self.goals_buf.clear();
                self.goals_buf.extend(gf.iter().map(|g| g.goal.goal));
                self.types_buf.clear();
                self.types_buf.extend(gf.iter().map(|g| g.goal.goal_type));
                log.row(
                    time,
                    frame,
                    l.track_id,
                    names_of(crate::sumo::Sym(self.sorted_syms[ai])),
                    (&self.goals_buf, &self.types_buf, &self.pg, &self.pn),
                )?;
            }
            if Some(li as u32) == self.replay_track_live {
                if let (Some(rr), Some(rp)) = (&mut self.replay_res, replay_pose) {
                    let st = l.states[si];
                    rr.points.push(ReplayPoint {
                        frame,
                        time,
                        x: st.x,
                        y: st.y,
                        pose_error: ((st.x - rp.x).powi(2) + (st.y - rp.y).powi(2)).sqrt(),
                        speed: st.v_lon,
                        acceleration: st.a_lon,
                        goals: gf.iter().map(|g| g.goal.goal).collect(),
                        grit: self.pg.clone(),
                        no_dt: self.pn.clone(),
                    });
                }
            }
            l.posts.push(
                si as u32,
                gf.iter().map(|g| (g.goal.goal, g.goal.goal_type)),
                &self.pg,
                &self.pn,
            );
        }
        let tf2 = Instant::now();
        self.out.overhead.inference_s += (tf2 - tf1).as_secs_f64();
        // The replayed vehicle: pose check on every step it is driven.
        if let (Some(rr), Some(rp), Some(li)) = (&mut self.replay_res, replay_pose, self.replay_track_live) {
            let l = &self.live[li as usize];
            if l.last_frame == frame {
                let st = l.states[l.states.len() - 1];
                rr.observed += 1;
                rr.track_id = l.track_id;
                let e = ((st.x - rp.x).powi(2) + (st.y - rp.y).powi(2)).sqrt();
                rr.max_pose_error = rr.max_pose_error.max(e);
            }
        }
        self.out.overhead.predictions += 2 * n_pred as u64;
        // Finish the vehicles absent from this step (arrived, teleporting, or replay ended).
        let last = frame + 1 == frames;
        let ts0 = Instant::now();
        self.finished.clear();
        self.open.retain(|&sym| {
            let li = self.open_of[sym as usize].expect("open vehicles have a track");
            if self.live[li as usize].last_frame == frame && !last {
                true
            } else {
                self.finished.push(sym);
                false
            }
        });
        for &sym in &self.finished {
            let sym = sym as usize;
            let li = self.open_of[sym].expect("open vehicles have a track");
            self.open_of[sym] = None;
            let l = std::mem::replace(
                &mut self.live[li as usize],
                Live {
                    track_id: 0,
                    class: AgentClass::Pedestrian,
                    states: Vec::new(),
                    several: Vec::new(),
                    prefix_ended: false,
                    several_memo: None,
                    witness: None,
                    pairs: PairsMemo::default(),
                    posts: Posts::default(),
                    last_frame: 0,
                },
            );
            self.online.forget(l.track_id);
            if Some(li) == self.replay_track_live {
                if let Some(rr) = &mut self.replay_res {
                    rr.true_goal = label_track(scenario, &l.states).map(|x| x.true_goal);
                }
                self.replay_track_live = None;
            }
            match score(scenario, pm, episode, &l, &mut self.out.grit, &mut self.out.no_dt) {
                ScoreOutcome::Scored => self.out.scored_vehicles += 1,
                ScoreOutcome::NoGoal => self.out.no_goal += 1,
                _ => {}
            }
        }
        let t3 = Instant::now();
        self.out.overhead.scoring_s += (t3 - ts0).as_secs_f64();
        let g = (t3 - t_start).as_secs_f64();
        self.out.overhead.grit_s += g;
        if n_pred > 0 {
            self.out.grit_per_vehicle_s.push(g / n_pred as f64);
        }
        Ok(())
    }

    /// Ends the run: closes the predictions log and returns the outcome.
    fn finish(mut self) -> Result<CosimRun, crate::Error> {
        if let Some(log) = self.log.take() {
            let t = Instant::now();
            log.finish()?;
            self.out.overhead.grit_s += t.elapsed().as_secs_f64();
        }
        self.out.replay = self.replay_res.take();
        Ok(self.out)
    }
}

/// The SUMO edge of the lane under a pose (for the injected vehicle's route).
fn start_edge(pm: &PreparedMap, st: &AgentState) -> Option<String> {
    let cands = pm.candidate_lanes(&crate::map::Point::new(st.x, st.y), st.heading);
    cands
        .iter()
        .map(|c| &pm.map.lanes[c.lane as usize])
        .find(|l| !l.in_junction)
        .and_then(|l| l.edge.clone())
}

/// Streams the predictions CSV to a temporary file next to the target, renamed at the end.
struct PredictionLog {
    path: PathBuf,
    tmp: tempfile::NamedTempFile,
    w: std::io::BufWriter<std::fs::File>,
}

impl PredictionLog {
    fn create(path: &Path) -> Result<Self, crate::Error> {
        let tmp = crate::util::temp_beside(path, "")?;
        let io = |e: std::io::Error| crate::Error::Io {
            path: path.to_path_buf(),
            source: e,
        };
        let f = tmp.reopen().map_err(io)?;
        let mut w = std::io::BufWriter::new(f);
        writeln!(w, "{}", PREDICTION_COLUMNS.join(",")).map_err(io)?;
        Ok(PredictionLog {
            path: path.to_path_buf(),
            tmp,
            w,
        })
    }

    fn row(
        &mut self,
        time: f64,
        frame: u32,
        track: u32,
        vehicle: &str,
        (goals, types, pg, pn): (&[usize], &[GoalType], &[f64], &[f64]),
    ) -> Result<(), crate::Error> {
        let goal_list = goals.iter().map(|g| g.to_string()).collect::<Vec<_>>().join(";");
        let type_list = types.iter().map(|t| t.as_str()).collect::<Vec<_>>().join(";");
        writeln!(
            self.w,
            "{time:.2},{frame},{track},{vehicle},{goal_list},{type_list},{},{},{}",
            join_f(pg),
            join_f(pn),
            crate::infer::predicted_goal(goals, pg)
        )
        .map_err(|e| crate::Error::Io {
            path: self.path.clone(),
            source: e,
        })
    }

    fn finish(mut self) -> Result<(), crate::Error> {
        self.w.flush().map_err(|e| crate::Error::Io {
            path: self.path.clone(),
            source: e,
        })?;
        drop(self.w);
        crate::util::persist(self.tmp, &self.path)?;
        Ok(())
    }
}

/// The offline counterpart of a run: the samples `grit eval` scores on a recording of the
/// same run (dataset rows of [`dataset::build_dataset`], evaluated by
/// [`crate::pipeline::evaluate`], the code of `grit eval`), as (GRIT, GRIT-no-DT).
pub fn offline_samples(
    scenario: &Scenario,
    pm: &PreparedMap,
    model: &GritModel,
    recordings: &[Recording],
) -> Result<(Vec<SamplePosterior>, Vec<SamplePosterior>), crate::Error> {
    let rows = dataset::build_dataset(scenario, pm, recordings)?;
    let mut ev = crate::pipeline::evaluate(model, &rows)?;
    let no_dt = ev.samples.pop().unwrap_or_default();
    let grit = ev.samples.pop().unwrap_or_default();
    Ok((grit, no_dt))
}

/// Method names used in reports.
pub const METHOD_GRIT: &str = crate::pipeline::GRIT;
/// Method name of the prior baseline.
pub const METHOD_NO_DT: &str = crate::pipeline::GRIT_NO_DT;

/// Evaluates pooled online samples with [`eval::evaluate`]: (GRIT, GRIT-no-DT); runs that
/// scored no vehicle at all are [`CosimError::NothingScored`].
pub fn evaluate_runs(runs: &[CosimRun]) -> Result<Vec<eval::MethodEval>, crate::Error> {
    if !runs.is_empty() && runs.iter().all(|r| r.grit.is_empty()) {
        return Err(CosimError::NothingScored {
            seeds: runs
                .iter()
                .map(|r| r.seed.to_string())
                .collect::<Vec<_>>()
                .join(","),
            vehicles: runs.iter().map(|r| r.vehicles).sum(),
            no_goal: runs.iter().map(|r| r.no_goal).sum(),
        }
        .into());
    }
    let g: Vec<SamplePosterior> = runs.iter().flat_map(|r| r.grit.iter().cloned()).collect();
    let n: Vec<SamplePosterior> = runs.iter().flat_map(|r| r.no_dt.iter().cloned()).collect();
    Ok(vec![
        eval::evaluate(METHOD_GRIT, &g)?,
        eval::evaluate(METHOD_NO_DT, &n)?,
    ])
}

/// Writes `online_vs_offline.csv`: per fraction bin and method, n / accuracy / SEM online and
/// offline, and the number of samples whose posteriors differ. Returns the text table too.
pub fn write_online_vs_offline(
    path: &Path,
    online: &[eval::MethodEval],
    offline: &[eval::MethodEval],
) -> Result<String, crate::Error> {
    let mut csv = String::from(
        "method,fraction_observed,n_online,accuracy_online,sem_online,n_offline,accuracy_offline,sem_offline,difference\n",
    );
    let mut txt = format!(
        "{:<11} {:>5} {:>6} {:>15} {:>6} {:>15} {:>8}\n",
        "method", "frac", "n_on", "acc_on ± sem", "n_off", "acc_off ± sem", "diff"
    );
    for (on, off) in online.iter().zip(offline) {
        for k in 0..on.bins.len().min(off.bins.len()) {
            let (a, b) = (&on.bins[k], &off.bins[k]);
            let d = a.accuracy.mean - b.accuracy.mean;
            csv.push_str(&format!(
                "{},{:.1},{},{:.6},{:.6},{},{:.6},{:.6},{:.6}\n",
                on.method,
                eval::bin_fraction(k),
                a.n,
                a.accuracy.mean,
                a.accuracy.sem,
                b.n,
                b.accuracy.mean,
                b.accuracy.sem,
                d
            ));
            txt.push_str(&format!(
                "{:<11} {:>5.1} {:>6} {:>7.3} ± {:.3} {:>6} {:>7.3} ± {:.3} {:>8.4}\n",
                on.method,
                eval::bin_fraction(k),
                a.n,
                a.accuracy.mean,
                a.accuracy.sem,
                b.n,
                b.accuracy.mean,
                b.accuracy.sem,
                d
            ));
        }
    }
    crate::util::write_bytes_atomic(path, csv.as_bytes())?;
    Ok(txt)
}

/// Compares online and offline samples key by key ((episode, agent, frame)): returns
/// (keys only online, keys only offline, common keys whose posteriors differ by more than
/// 1e-9 or whose goals, goal types or true goal differ).
pub fn sample_differences(online: &[SamplePosterior], offline: &[SamplePosterior]) -> (usize, usize, usize) {
    use std::collections::BTreeMap;
    let key = |s: &SamplePosterior| (s.episode, s.agent_id, s.frame_id);
    let on: BTreeMap<_, _> = online.iter().map(|s| (key(s), s)).collect();
    let off: BTreeMap<_, _> = offline.iter().map(|s| (key(s), s)).collect();
    let only_on = on.keys().filter(|k| !off.contains_key(k)).count();
    let only_off = off.keys().filter(|k| !on.contains_key(k)).count();
    let differ = on
        .iter()
        .filter_map(|(k, a)| off.get(k).map(|b| (a, b)))
        .filter(|(a, b)| {
            a.goals != b.goals
                || a.goal_types != b.goal_types
                || a.true_goal != b.true_goal
                || a.true_goal_type != b.true_goal_type
                || a.fraction_observed != b.fraction_observed
                || a.probs.iter().zip(&b.probs).any(|(x, y)| (x - y).abs() > 1e-9)
        })
        .count();
    (only_on, only_off, differ)
}

/// Writes the replayed vehicle's posterior over time as CSV: `frame,time,x,y,pose_error,
/// speed,acceleration,` then `grit_G<i>` and `no_dt_G<i>` for every goal of the scenario (empty when unreachable).
pub fn write_replay_csv(path: &Path, scenario: &Scenario, r: &ReplayResult) -> Result<(), crate::Error> {
    let ng = scenario.goals.len();
    let mut s = String::from("frame,time,x,y,pose_error,speed,acceleration");
    for g in &scenario.goals {
        s.push_str(&format!(",grit_{}", g.name));
    }
    for g in &scenario.goals {
        s.push_str(&format!(",no_dt_{}", g.name));
    }
    s.push('\n');
    for p in &r.points {
        s.push_str(&format!(
            "{},{:.2},{:.4},{:.4},{:.6},{:.4},{:.4}",
            p.frame, p.time, p.x, p.y, p.pose_error, p.speed, p.acceleration
        ));
        for probs in [&p.grit, &p.no_dt] {
            for g in 0..ng {
                match p.goals.iter().position(|&x| x == g) {
                    Some(i) => s.push_str(&format!(",{:.6}", probs[i])),
                    None => s.push(','),
                }
            }
        }
        s.push('\n');
    }
    crate::util::write_bytes_atomic(path, s.as_bytes())?;
    Ok(())
}

/// Trains a model for `scenario` on simulated recordings of `seeds` (`duration` seconds each,
/// the scenario's demand): [`crate::simulate::simulate_scenario`], [`dataset::build_dataset`]
/// and [`crate::tree::train_model`] with the default hyper-parameters. For scenarios without a
/// committed model (tests, `grit cosim --train-seeds`); `grit train` does the grid search.
pub fn train_on_simulations(
    scenario: &Scenario,
    pm: &PreparedMap,
    seeds: &[u64],
    duration: f64,
) -> Result<GritModel, crate::Error> {
    let mut recs = Vec::new();
    for &seed in seeds {
        let mut p = crate::simulate::SimulateParams::for_scenario(scenario, seed)?;
        p.duration = duration;
        recs.push(crate::simulate::simulate_scenario(scenario, &p, |_, _| {})?.0);
    }
    let rows = dataset::build_dataset(scenario, pm, &recs)?;
    if rows.is_empty() {
        return Err(CosimError::Param {
            scenario: scenario.name.clone(),
            message: format!(
                "no training samples from seeds {} of {duration} s",
                crate::util::comma_list(seeds)
            ),
        }
        .into());
    }
    Ok(crate::tree::train_model(
        &scenario.name,
        &scenario.goals,
        &rows,
        crate::tree::train::default_hyper(),
        crate::tree::FeatureOrder::Deterministic,
    )?)
}

/// Pooled online results of several runs ([`online_evaluation`]).
#[derive(Debug, Clone, PartialEq)]
pub struct OnlineEvaluation {
    /// One run per seed, in seed order.
    pub runs: Vec<CosimRun>,
    /// GRIT and GRIT-no-DT metrics of the pooled samples ([`evaluate_runs`]).
    pub evals: Vec<eval::MethodEval>,
    /// Summed timings.
    pub overhead: Overhead,
}

/// Runs `seeds` one after another (scenario demand, `duration` or the scenario's, posteriors
/// every `every` steps, GRIT on its own thread with `pipeline`) and evaluates the pooled
/// samples: the online scoring `grit demo` adds to its report. `progress(seed, t, duration)`.
#[allow(clippy::too_many_arguments)]
pub fn online_evaluation(
    scenario: &Scenario,
    pm: &PreparedMap,
    model: &GritModel,
    seeds: &[u64],
    duration: Option<f64>,
    every: u32,
    pipeline: bool,
    mut progress: impl FnMut(u64, f64, f64),
) -> Result<OnlineEvaluation, crate::Error> {
    let mut runs = Vec::new();
    let mut overhead = Overhead::default();
    for &seed in seeds {
        let mut cfg = CosimConfig::for_scenario(scenario, seed)?;
        if let Some(d) = duration {
            cfg.duration = d;
        }
        cfg.every = every;
        cfg.pipeline = pipeline;
        let run = run_cosim(scenario, pm, model, &cfg, |t, d| progress(seed, t, d))?;
        overhead.add(&run.overhead);
        runs.push(run);
    }
    let evals = evaluate_runs(&runs)?;
    Ok(OnlineEvaluation {
        runs,
        evals,
        overhead,
    })
}

/// The overhead as text (the `overhead.txt` of a report).
pub fn overhead_text(o: &Overhead) -> String {
    format!(
        "steps {}\nvehicle states {}\nposteriors computed {}\nSUMO step s {:.3}\nsnapshot s {:.3}\nGRIT s {:.3}\n\
         of which features s {:.3}, inference s {:.3}, scoring s {:.3}\n\
         ratio (SUMO step + snapshot + GRIT) / (SUMO step + snapshot) {:.4}\n\
         ratio strict (SUMO step + snapshot + GRIT) / SUMO step {:.4}\n\
         wall-clock loop s {:.3}, / (SUMO step + snapshot) {:.4}{}\n\
         GRIT per vehicle-step {:.2} µs (total GRIT time / vehicle states)\n",
        o.steps,
        o.vehicle_steps,
        o.predictions,
        o.sumo_step_s,
        o.snapshot_s,
        o.grit_s,
        o.features_s,
        o.inference_s,
        o.scoring_s,
        o.ratio(),
        o.ratio_strict(),
        o.wall_s,
        o.ratio_wall(),
        if o.pipelined { " (GRIT on its own thread)" } else { "" },
        1e6 * o.grit_s / o.vehicle_steps.max(1) as f64
    )
}

/// The files [`write_online_report`] writes into `dir`, in the order it writes them; `timing`:
/// with the timing table and plots, written when some vehicle-step was timed (a command
/// checking its outputs before the runs passes `true`: they may be written).
pub fn online_report_files(dir: &Path, timing: bool) -> Vec<PathBuf> {
    let mut paths = eval::evaluation_files(dir, timing);
    paths.extend(ONLINE_REPORT_EXTRA.map(|n| dir.join(n)));
    paths
}

/// The files [`write_online_report`] writes after [`eval::write_evaluation`]'s, in order.
const ONLINE_REPORT_EXTRA: [&str; 4] = [
    "samples_grit.csv",
    "samples_no_dt.csv",
    "overhead.txt",
    "overhead.json",
];

/// Writes an online report into `dir`: [`eval::write_evaluation`] of the pooled metrics (with
/// the GRIT time per vehicle of each step as timing, a mean over steps), `samples_grit.csv` and `samples_no_dt.csv`
/// (every scored sample of each method), `overhead.txt` and `overhead.json`. Returns the paths
/// written ([`online_report_files`]).
pub fn write_online_report(
    dir: &Path,
    title: &str,
    runs: &[CosimRun],
    evals: &[eval::MethodEval],
) -> Result<Vec<PathBuf>, crate::Error> {
    let per_vehicle: Vec<f64> = runs
        .iter()
        .flat_map(|r| r.grit_per_vehicle_s.iter().copied())
        .filter(|v| v.is_finite())
        .collect();
    let timings: Vec<(String, eval::TimingStats)> = eval::timing_stats(&per_vehicle)
        // One value per step (that step's GRIT time / its posteriors): a mean over steps,
        // which weighs a crowded step as a quiet one, unlike overhead.txt's per-vehicle-step
        // figure (total time / vehicle states).
        .map(|t| vec![("GRIT online per vehicle, mean over steps".to_string(), t)])
        .unwrap_or_default();
    let mut paths = eval::write_evaluation(dir, title, evals, &timings)?;
    // Every scored sample of each method, as a batch cosim job writes them.
    for (name, grit) in [("samples_grit.csv", true), ("samples_no_dt.csv", false)] {
        let all: Vec<SamplePosterior> = runs
            .iter()
            .flat_map(|r| if grit { &r.grit } else { &r.no_dt })
            .cloned()
            .collect();
        let p = dir.join(name);
        eval::write_predictions_csv(&p, &all)?;
        paths.push(p);
    }
    let mut total = Overhead::default();
    for r in runs {
        total.add(&r.overhead);
    }
    let p = dir.join("overhead.txt");
    crate::util::write_bytes_atomic(&p, overhead_text(&total).as_bytes())?;
    paths.push(p);
    let p = dir.join("overhead.json");
    let json = serde_json::to_string_pretty(&total).expect("plain data serialises") + "\n";
    crate::util::write_bytes_atomic(&p, json.as_bytes())?;
    paths.push(p);
    debug_assert_eq!(paths, online_report_files(dir, !timings.is_empty()));
    Ok(paths)
}

// A plotters draw callback of `eval::plot::render_both`: its error stays the plotting-internal
// `String` (`DrawResult`), which `render_both` turns into a typed error.
fn draw_replay<DB: plotters::prelude::DrawingBackend>(
    root: plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    scenario: &Scenario,
    r: &ReplayResult,
) -> crate::eval::plot::DrawResult {
    use crate::eval::plot::{FONT, PALETTE};
    use plotters::prelude::*;
    let e2s = |e: &dyn std::fmt::Display| e.to_string();
    root.fill(&WHITE).map_err(|e| e2s(&e))?;
    let (t0, t1) = match (r.points.first(), r.points.last()) {
        (Some(a), Some(b)) if b.time > a.time => (a.time, b.time),
        (Some(a), _) => (a.time, a.time + 1.0),
        _ => (0.0, 1.0),
    };
    let mut chart = ChartBuilder::on(&root)
        .margin(20)
        .caption(
            title,
            (FONT, crate::eval::plot::fitted_font_size(&root, title, 28.0)),
        )
        .x_label_area_size(60)
        .y_label_area_size(80)
        .build_cartesian_2d(t0..t1, 0f64..1.05f64)
        .map_err(|e| e2s(&e))?;
    chart
        .configure_mesh()
        .x_desc("Simulated time (s)")
        .y_desc("P(goal) (GRIT; dashed: GRIT-no-DT)")
        .label_style((FONT, 18))
        .axis_desc_style((FONT, 20))
        .draw()
        .map_err(|e| e2s(&e))?;
    for (g, goal) in scenario.goals.iter().enumerate() {
        let color = PALETTE[g % PALETTE.len()];
        // A goal the vehicle never had within reach gets no line (a flat 0 would read as a
        // prediction), only its legend entry saying so.
        if !r.points.iter().any(|p| p.goals.contains(&g)) {
            let truth = if r.true_goal == Some(g) { ", true goal" } else { "" };
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(|e| e2s(&e))?
                .label(format!("{} (never reachable{truth})", goal.name))
                .legend(|(x, y)| EmptyElement::at((x, y)));
            continue;
        }
        let series = |no_dt: bool| -> Vec<(f64, f64)> {
            r.points
                .iter()
                .map(|p| {
                    let probs = if no_dt { &p.no_dt } else { &p.grit };
                    let v = p
                        .goals
                        .iter()
                        .position(|&x| x == g)
                        .map(|i| probs[i])
                        .unwrap_or(0.0);
                    (p.time, v)
                })
                .collect()
        };
        let truth = if r.true_goal == Some(g) {
            " (true goal)"
        } else {
            ""
        };
        chart
            .draw_series(LineSeries::new(series(false), color.stroke_width(3)))
            .map_err(|e| e2s(&e))?
            .label(format!("{}{truth}", goal.name))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], color.stroke_width(4)));
        chart
            .draw_series(DashedLineSeries::new(series(true), 10, 7, color.stroke_width(2)))
            .map_err(|e| e2s(&e))?;
    }
    // The dashed style's entry.
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
        .map_err(|e| e2s(&e))?
        .label("dashed: GRIT-no-DT")
        .legend(|(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (10, 0)], BLACK.stroke_width(2))
                + PathElement::new(vec![(17, 0), (27, 0)], BLACK.stroke_width(2))
        });
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::MiddleRight)
        .label_font((FONT, 18))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e2s(&e))?;
    root.present().map_err(|e| e2s(&e))?;
    Ok(())
}

/// Plots the replayed vehicle's posterior over time (one line per goal it had within reach;
/// GRIT solid, GRIT-no-DT dashed, both in the legend) to `<stem>.svg` and `<stem>.png`, atomically; `replayed` names the recorded track
/// in the title (e.g. `track 1 of 03_tracks.csv`). Returns the two paths.
pub fn plot_replay(
    stem: &Path,
    scenario: &Scenario,
    r: &ReplayResult,
    replayed: &str,
) -> Result<[PathBuf; 2], crate::Error> {
    let title = format!(
        "{}: posterior of the replayed {replayed} (vehicle {} in the run)",
        scenario.name, r.track_id
    );
    Ok(crate::eval::plot::render_both(
        stem,
        (1100, 550),
        |root| draw_replay(root, &title, scenario, r),
        |root| draw_replay(root, &title, scenario, r),
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::GoalType;

    fn sample(agent: u32, frame: u32, right: bool) -> SamplePosterior {
        SamplePosterior {
            episode: 1,
            agent_id: agent,
            frame_id: frame,
            fraction_observed: f64::from(frame) / 10.0,
            true_goal: if right { 0 } else { 1 },
            true_goal_type: GoalType::StraightOn,
            goals: vec![0, 1],
            goal_types: vec![GoalType::StraightOn, GoalType::TurnLeft],
            probs: vec![0.75, 0.25],
        }
    }

    #[test]
    fn sample_differences_counts_keys_on_one_side_and_each_kind_of_difference() {
        let base: Vec<SamplePosterior> = (0..8).map(|a| sample(a, 3, true)).collect();
        assert_eq!(sample_differences(&base, &base), (0, 0, 0));
        // Keys only online (agents 8, 9), only offline (agent 0 dropped online).
        let mut on = base[1..].to_vec();
        on.extend([sample(8, 3, true), sample(9, 3, true)]);
        assert_eq!(sample_differences(&on, &base), (2, 1, 0));
        assert_eq!(sample_differences(&base, &on), (1, 2, 0));
        // The same keys, each sample differing in one way; 1e-10 in a probability is no
        // difference, 1e-8 is.
        let mut d = base.clone();
        d[0].goals = vec![0, 2];
        d[1].goal_types[1] = GoalType::TurnRight;
        d[2].true_goal = 1;
        d[3].true_goal_type = GoalType::TurnLeft;
        d[4].fraction_observed = 0.4;
        d[5].probs = vec![0.75 + 1e-8, 0.25 - 1e-8];
        d[6].probs = vec![0.75 + 1e-10, 0.25 - 1e-10];
        assert_eq!(sample_differences(&d, &base), (0, 0, 6));
        assert_eq!(sample_differences(&base, &d), (0, 0, 6));
        // Exactly 1e-9 apart is still the same.
        let (mut x, mut y) = (base[..1].to_vec(), base[..1].to_vec());
        x[0].probs = vec![1e-9, 1.0];
        y[0].probs = vec![0.0, 1.0];
        assert_eq!(sample_differences(&x, &y), (0, 0, 0));
        // Keys are (episode, agent, frame): another episode or frame is another sample.
        let mut e = base.clone();
        e[0].episode = 2;
        e[1].frame_id = 4;
        assert_eq!(sample_differences(&e, &base), (2, 2, 0));
    }

    #[test]
    fn online_vs_offline_table_gives_both_and_their_difference() {
        // Online: all ten vehicles right at every fraction; offline: half of them.
        let samples = |right: u32| -> Vec<SamplePosterior> {
            (0..=10u32)
                .flat_map(|k| (0..10u32).map(move |a| sample(a, k, a < right)))
                .collect()
        };
        let on = [eval::evaluate(METHOD_GRIT, &samples(10)).unwrap()];
        let off = [eval::evaluate(METHOD_GRIT, &samples(5)).unwrap()];
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("online_vs_offline.csv");
        let txt = write_online_vs_offline(&p, &on, &off).unwrap();
        let csv = std::fs::read_to_string(&p).unwrap();
        let rows: Vec<&str> = csv.lines().collect();
        assert_eq!(rows.len(), 1 + 11, "{csv}");
        assert_eq!(
            rows[1],
            "GRIT,0.0,10,1.000000,0.000000,10,0.500000,0.166667,0.500000"
        );
        assert_eq!(
            rows[11],
            "GRIT,1.0,10,1.000000,0.000000,10,0.500000,0.166667,0.500000"
        );
        let lines: Vec<&str> = txt.lines().collect();
        assert_eq!(lines.len(), 1 + 11, "{txt}");
        let cells: Vec<&str> = lines[6].split_whitespace().collect();
        assert_eq!(
            cells,
            ["GRIT", "0.5", "10", "1.000", "±", "0.000", "10", "0.500", "±", "0.167", "0.5000"]
        );
        // The other way round, the difference is negative.
        let txt = write_online_vs_offline(&p, &off, &on).unwrap();
        assert!(txt.lines().nth(1).unwrap().ends_with(" -0.5000"), "{txt}");
        assert!(std::fs::read_to_string(&p)
            .unwrap()
            .lines()
            .nth(1)
            .unwrap()
            .ends_with(",-0.500000"));
    }

    #[test]
    fn overhead_ratios_and_sums() {
        let o = Overhead {
            steps: 10,
            vehicle_steps: 40,
            predictions: 80,
            sumo_step_s: 2.0,
            snapshot_s: 0.5,
            grit_s: 0.25,
            features_s: 0.125,
            inference_s: 0.0625,
            scoring_s: 0.03125,
            wall_s: 3.0,
            pipelined: false,
        };
        // SUMO = step + snapshot = 2.5: (2.5 + 0.25) / 2.5; the loop's 3 s / 2.5; strict
        // (2.5 + 0.25) / 2.
        assert_eq!(o.ratio(), 1.1);
        assert_eq!(o.ratio_wall(), 1.2);
        assert_eq!(o.ratio_strict(), 1.375);
        let mut sum = o;
        sum.add(&Overhead {
            steps: 1,
            vehicle_steps: 2,
            predictions: 3,
            sumo_step_s: 4.0,
            snapshot_s: 5.0,
            grit_s: 6.0,
            features_s: 7.0,
            inference_s: 8.0,
            scoring_s: 9.0,
            wall_s: 10.0,
            pipelined: true,
        });
        assert_eq!(
            sum,
            Overhead {
                steps: 11,
                vehicle_steps: 42,
                predictions: 83,
                sumo_step_s: 6.0,
                snapshot_s: 5.5,
                grit_s: 6.25,
                features_s: 7.125,
                inference_s: 8.0625,
                scoring_s: 9.03125,
                wall_s: 13.0,
                pipelined: true,
            }
        );
        // Pipelined once is pipelined in the sum, whichever run it was.
        let mut other = Overhead::default();
        other.add(&sum);
        other.add(&o);
        assert!(other.pipelined);
    }

    #[test]
    fn a_replay_moved_to_another_start_keeps_its_states_one_frame_apart() {
        let state = |frame: u32, x: f64| crate::data::AgentState {
            frame,
            x,
            y: 0.0,
            heading: 0.0,
            vx: 1.0,
            vy: 0.0,
            ax: 0.0,
            ay: 0.0,
            v_lon: 1.0,
            v_lat: 0.0,
            a_lon: 0.0,
            a_lat: 0.0,
        };
        let r = ReplayTrack {
            source: PathBuf::from("t.csv"),
            track: crate::data::Track {
                id: 7,
                class: crate::data::AgentClass::Car,
                width: 1.8,
                length: 4.5,
                initial_frame: 3,
                states: vec![state(3, 0.0), state(4, 0.04), state(5, 0.08)],
            },
        };
        let m = r.starting_at(100).unwrap();
        assert_eq!(m.track.initial_frame, 100);
        assert_eq!(
            m.track.states.iter().map(|s| s.frame).collect::<Vec<_>>(),
            [100, 101, 102]
        );
        assert_eq!(
            m.track.states.iter().map(|s| s.x).collect::<Vec<_>>(),
            [0.0, 0.04, 0.08]
        );
        assert_eq!((m.source.as_path(), m.track.id), (Path::new("t.csv"), 7));
        assert_eq!(r.starting_at(0).unwrap().track.final_frame(), 2);
        // The last frame must fit a u32.
        assert!(r.starting_at(u32::MAX - 2).is_some());
        assert!(r.starting_at(u32::MAX - 1).is_none());
    }

    #[test]
    fn pairs_memo_follows_the_pairs() {
        // Through changing pairs (fewer goals, other types, back again, a repeated list), the
        // memo's plan and GRIT-no-DT posterior are those computed afresh for the pairs it holds.
        let m = GritModel::load(&crate::util::repo_dir().join("models/roundabout.json")).unwrap();
        let r = Recogniser::new(&m);
        let (s, l) = (GoalType::StraightOn, GoalType::TurnLeft);
        let lists: [&[(usize, GoalType)]; 6] = [
            &[(0, s), (1, l), (2, s), (3, l)],
            &[(0, s), (1, l), (2, s), (3, l)],
            &[(1, l), (2, s), (3, l)],
            &[(1, s), (2, s), (3, l)],
            &[(0, s), (1, l), (2, s), (3, l)],
            &[(2, s)],
        ];
        let mut memo = PairsMemo::default();
        for pairs in lists {
            memo.update(&r, pairs).unwrap();
            let (mut plan, mut no_dt) = (Vec::new(), Vec::new());
            r.plan(pairs, &mut plan).unwrap();
            r.probs_lazy(pairs, Method::NoDt, |_, _| 0.0, &mut no_dt).unwrap();
            assert_eq!(memo.pairs, pairs);
            assert_eq!(memo.plan, plan);
            assert_eq!(memo.no_dt, no_dt);
        }
        // A bad list is an error; the memo then holds no pairs, so the list before it is
        // planned again, not taken from the clobbered plan.
        assert!(memo.update(&r, &[(1, s), (1, l)]).is_err());
        assert!(memo.pairs.is_empty());
        memo.update(&r, &[(2, s)]).unwrap();
        let mut plan = Vec::new();
        r.plan(&[(2, s)], &mut plan).unwrap();
        assert_eq!(memo.plan, plan);
    }
}
