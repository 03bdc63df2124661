//! Synthetic recordings: runs a SUMO scenario in-process (libsumo, 25 Hz) and records every
//! vehicle every step as an inD-format [`Recording`], with a summary of the run.
//!
//! ```no_run
//! use grit_sumo::scenario::Scenario;
//! use grit_sumo::simulate::{simulate_scenario, SimulateParams};
//! # fn main() -> Result<(), grit_sumo::Error> {
//! let scenario = Scenario::by_name("t_junction")?;
//! let mut params = SimulateParams::for_scenario(&scenario, 7)?;
//! params.duration = 120.0;
//! params.demand.density_scale = 1.5;
//! let (recording, summary) = simulate_scenario(&scenario, &params, |_t, _end| {})?;
//! grit_sumo::data::write_recording(std::path::Path::new("out"), &recording)?;
//! println!("{} vehicles, gridlock {}", summary.inserted, summary.gridlock);
//! # Ok(()) }
//! ```
//!
//! # Conventions of a synthetic recording
//! - **recordingId** = the SUMO seed; seeds above `u32::MAX` are refused (scenario splits list
//!   recordings by seed, see [`crate::scenario::Split`]).
//! - **locationId**: real inD/rounD sites use ids below 100; synthetic ones use
//!   [`synthetic_location_id`]: 101 `t_junction`, 102 `crossroad_marked`, 103
//!   `crossroad_unmarked`, 104 `roundabout` (the paper's Heckstrasse, Bendplatz, Frankenberg,
//!   Neuweiler order), any other SUMO scenario `1000 + FNV-1a₆₄(name) mod 9000`.
//! - **frames**: frame `k` is SUMO's state at `k · stepLength` (the snapshot after step `k + 1`),
//!   for `k = 0 ..= round(duration · frameRate)`, the frame count GRIT derives from
//!   `duration` ([`crate::data::RecordingMeta::num_frames`]). `frameRate` = 1 / step length (25).
//! - **tracks**: one per vehicle, ids 0, 1, ... in order of first appearance (SUMO's id order
//!   within a step). A vehicle missing from a step (teleporting: SUMO reports no valid
//!   position) ends its track; if it reappears it gets a new track, so frames stay contiguous.
//! - **states**: `xCenter/yCenter` the bounding-box centre (SUMO's front bumper minus half
//!   the length along the heading), heading CCW from +x; `lonVelocity` = speed,
//!   `latVelocity` = SUMO's lateral speed (left positive), `lonAcceleration` = SUMO's
//!   acceleration, `latAcceleration` the backward difference of the lateral speed (the first
//!   frame of a track takes its second frame's value); `x/yVelocity` and `x/yAcceleration` the
//!   (lon, lat) vectors rotated by the heading.
//! - **classes**: from the vClass: `passenger` (and the other car-like classes) → `car`;
//!   `truck`, `trailer`, `bus`, `coach` → `truck_bus`; `motorcycle`/`moped` → `motorcycle`;
//!   `bicycle` → `bicycle` and `pedestrian` → `pedestrian` with width and length 0 as in inD.
//! - **recordingMeta**: `speedLimit` the highest speed limit of the net's non-junction lanes,
//!   `weekday` `synthetic`, `startTime` 0, lat/lon, UTM origin and `orthoPxToMeter` 0 (the
//!   positions are the SUMO net's own frame).

use crate::data::{AgentClass, AgentState, Recording, RecordingMeta, Track};
use crate::scenario::synthetic::{self, DemandParams, SimOptions, StallDetector};
use crate::scenario::Scenario;
use crate::sumo::{Simulation, Snapshot};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::time::Instant;

/// Speed limit written when the net gives none (50 km/h, m/s).
pub const DEFAULT_SPEED_LIMIT: f64 = 50.0 / 3.6;

/// An error in the inputs of a simulation run (the scenario's own file errors are
/// [`crate::scenario::ScenarioError`], SUMO's are [`crate::sumo::SumoError`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimulateError {
    /// A parameter is out of range or inconsistent with the scenario.
    #[error("scenario '{scenario}': {message}")]
    Param {
        /// The scenario's name.
        scenario: String,
        /// What is wrong.
        message: String,
    },
    /// SUMO reported a vehicle class that has no inD counterpart.
    #[error("vehicle '{vehicle}': vClass '{vclass}' has no inD class")]
    UnknownClass {
        /// The SUMO vehicle id.
        vehicle: String,
        /// Its vClass.
        vclass: String,
    },
}

/// Parameters of one simulated recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulateParams {
    /// SUMO's random seed, also the recording id (must fit a `u32`).
    pub seed: u64,
    /// Simulated seconds (the recording's `duration`).
    pub duration: f64,
    /// The demand (density per arm or scale, imperfection, speed deviation, goal shares...);
    /// start from the scenario's `[source.demand]` ([`SimulateParams::for_scenario`]).
    pub demand: DemandParams,
}

impl SimulateParams {
    /// The scenario's defaults for a seed: its `[source.demand]` and `[source.sim] duration`.
    pub fn for_scenario(scenario: &Scenario, seed: u64) -> Result<Self, crate::Error> {
        let src = synthetic::sumo_source(scenario)?;
        Ok(Self {
            seed,
            duration: src.sim.duration,
            demand: (*src.demand).clone(),
        })
    }

    /// Sets the destination weight of each goal, in goal order (`G0, G1, ...`), onto the arm
    /// whose exit holds that goal. Fails unless there is one finite share ≥ 0 per goal, some
    /// share is positive, and every goal lies on an arm.
    pub fn set_goal_shares(&mut self, scenario: &Scenario, shares: &[f64]) -> Result<(), crate::Error> {
        let bad = |message: String| SimulateError::Param {
            scenario: scenario.name.clone(),
            message,
        };
        if shares.len() != scenario.goals.len() {
            return Err(bad(format!(
                "goal shares: got {} values, the scenario has {} goals ({})",
                shares.len(),
                scenario.goals.len(),
                scenario
                    .goals
                    .iter()
                    .map(|g| g.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
            .into());
        }
        if let Some(v) = shares.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
            return Err(bad(format!("goal shares must be finite numbers ≥ 0, got {v}")).into());
        }
        if shares.iter().all(|v| *v == 0.0) {
            return Err(bad("goal shares are all 0: no vehicle would have a destination".into()).into());
        }
        let src = synthetic::sumo_source(scenario)?;
        let mut map = self.demand.goal_shares.clone().unwrap_or_default();
        for (i, share) in shares.iter().enumerate() {
            let arm = src.arms.iter().find(|a| a.goal == Some(i)).ok_or_else(|| {
                bad(format!(
                    "goal {} ({}) is on no arm, so it has no share to set",
                    i, scenario.goals[i].name
                ))
            })?;
            map.insert(arm.name.clone(), *share);
        }
        self.demand.goal_shares = Some(map);
        Ok(())
    }
}

/// How many vehicles reached one goal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GoalReached {
    /// Goal index.
    pub goal: usize,
    /// Goal name.
    pub name: String,
    /// Tracks whose first goal reached is this one.
    pub vehicles: u64,
    /// `vehicles` / all tracks that reached some goal (0 when none did).
    pub share: f64,
}

/// What happened in one simulated recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulateSummary {
    /// Scenario name.
    pub scenario: String,
    /// SUMO seed.
    pub seed: u64,
    /// Recording id written.
    pub recording_id: u32,
    /// Simulated seconds.
    pub duration: f64,
    /// Frames recorded (`round(duration · frameRate) + 1`).
    pub frames: u32,
    /// SUMO steps taken.
    pub steps: u64,
    /// Vehicles inserted by SUMO.
    pub inserted: u64,
    /// Vehicles that arrived (left the network).
    pub arrived: u64,
    /// Teleports SUMO started (teleporting is disabled in recording runs, so a stuck vehicle
    /// shows as gridlock instead; a non-zero count means SUMO teleported anyway).
    pub teleports: u64,
    /// Whether some vehicle stood still for at least `gridlock_after` seconds.
    pub gridlock: bool,
    /// The scenario's gridlock threshold (s).
    pub gridlock_after: f64,
    /// The longest uninterrupted standstill (s) ...
    pub longest_standstill: f64,
    /// ... and the vehicle.
    pub longest_standstill_vehicle: Option<String>,
    /// Tracks in the recording.
    pub tracks: u64,
    /// Vehicle states recorded (rows of the tracks file).
    pub states: u64,
    /// Per goal, the tracks whose centre came within the goal radius (first goal reached).
    pub goals: Vec<GoalReached>,
    /// Tracks that reached no goal (still on their way at the end, or left elsewhere).
    pub no_goal: u64,
    /// Wall-clock seconds of the run (SUMO and recording; not of writing the files).
    pub wall_s: f64,
    /// Simulated seconds per wall-clock second.
    pub sim_per_wall: f64,
}

impl SimulateSummary {
    /// The summary as text for people (what `grit simulate` prints).
    pub fn to_text(&self) -> String {
        use std::fmt::Write as _;
        let vehicles = |n: u64| if n == 1 { "vehicle" } else { "vehicles" };
        let mut s = String::new();
        let _ = writeln!(
            s,
            "scenario {} seed {} (recording {:02}): {:.1} s simulated, {} frames, {} tracks",
            self.scenario, self.seed, self.recording_id, self.duration, self.frames, self.tracks
        );
        let _ = writeln!(s, "inserted   {}", self.inserted);
        let _ = writeln!(s, "arrived    {}", self.arrived);
        let _ = writeln!(s, "teleports  {}", self.teleports);
        let _ = writeln!(
            s,
            "gridlock   {} (longest standstill {:.1} s{}, threshold {:.0} s)",
            if self.gridlock { "yes" } else { "no" },
            self.longest_standstill,
            self.longest_standstill_vehicle
                .as_deref()
                .map(|v| format!(" by {v}"))
                .unwrap_or_default(),
            self.gridlock_after
        );
        let reached: u64 = self.goals.iter().map(|g| g.vehicles).sum();
        let _ = writeln!(
            s,
            "goals      {reached} {} reached a goal, {} none",
            vehicles(reached),
            self.no_goal
        );
        for g in &self.goals {
            let _ = writeln!(
                s,
                "  {:<4} {:>6} {:<8}  {:>5.1} %",
                g.name,
                g.vehicles,
                vehicles(g.vehicles),
                100.0 * g.share
            );
        }
        let _ = writeln!(
            s,
            "speed      {:.1} simulated s per wall s ({:.2} s wall)",
            self.sim_per_wall, self.wall_s
        );
        s
    }
}

/// The `locationId` of a synthetic scenario (see the module documentation).
pub fn synthetic_location_id(name: &str) -> u32 {
    match name {
        "t_junction" => 101,
        "crossroad_marked" => 102,
        "crossroad_unmarked" => 103,
        "roundabout" => 104,
        other => {
            // FNV-1a (64 bit) of the name's bytes: stable across platforms and releases, unlike
            // std's randomly keyed hasher.
            use std::hash::Hasher;
            let mut h = fnv::FnvHasher::default();
            h.write(other.as_bytes());
            1000 + (h.finish() % 9000) as u32
        }
    }
}

/// The inD class of a SUMO vClass, `None` for classes without one (rail, ships, ...).
pub fn class_of_vclass(vclass: &str) -> Option<AgentClass> {
    Some(match vclass {
        "passenger" | "private" | "taxi" | "evehicle" | "delivery" | "emergency" | "authority" | "army"
        | "vip" | "custom1" | "custom2" | "ignoring" => AgentClass::Car,
        "truck" | "trailer" | "bus" | "coach" => AgentClass::TruckBus,
        "motorcycle" | "moped" => AgentClass::Motorcycle,
        "bicycle" | "scooter" => AgentClass::Bicycle,
        "pedestrian" => AgentClass::Pedestrian,
        _ => return None,
    })
}

/// A prepared run: demand written, SUMO's command line, the frame count.
/// A prepared SUMO run of a scenario: the demand written into a temporary directory (kept
/// alive as long as this value: SUMO reads routes while it runs) and SUMO's command line. Shared
/// by recording runs and co-simulation so that both drive SUMO identically.
pub(crate) struct Prepared {
    _tmp: tempfile::TempDir,
    pub(crate) args: Vec<String>,
    pub(crate) step_length: f64,
    pub(crate) frames: u32,
    net: PathBuf,
    gridlock_after: f64,
}

/// Checks the parameters of a run as [`simulate_scenario`] does before it writes anything or
/// starts SUMO: a SUMO scenario, the seed, a positive duration of at most `u32::MAX` frames that
/// is a whole number of the scenario's steps ([`synthetic::check_whole_steps`]),
/// a valid demand ([`synthetic::validate_demand`]) of at most [`MAX_VEHICLES_PER_RUN`]
/// vehicles ([`check_demand_size`]). Whether the goals lie on the net's lanes is checked when
/// the run loads its net.
pub fn check_params(scenario: &Scenario, params: &SimulateParams) -> Result<(), crate::Error> {
    checked(scenario, params).map(|_| ())
}

/// [`check_params`], returning the step length, the frame count and the demand of the run
/// (flows extended to the end of the recording).
fn checked(scenario: &Scenario, params: &SimulateParams) -> Result<(f64, u32, DemandParams), crate::Error> {
    let src = synthetic::sumo_source(scenario)?;
    let bad = |message: String| SimulateError::Param {
        scenario: scenario.name.clone(),
        message,
    };
    crate::sumo::check_seed(params.seed).map_err(|e| bad(e.to_string()))?;
    let step_length = src.sim.step_length;
    if !(step_length.is_finite() && step_length > 0.0) {
        return Err(bad(format!("step length must be > 0, got {step_length}")).into());
    }
    if !(params.duration.is_finite() && params.duration > 0.0) {
        return Err(bad(format!("duration must be > 0 s, got {}", params.duration)).into());
    }
    // The recording's frames are the steps 0 ..= duration / dt: a duration between two steps
    // would be recorded as what was not simulated.
    synthetic::check_whole_steps(params.duration, step_length).map_err(|e| bad(e.to_string()))?;
    let frame_rate = 1.0 / step_length;
    let last = (params.duration * frame_rate).round();
    if last > (u32::MAX - 1) as f64 {
        return Err(bad(format!("duration {} s is too long", params.duration)).into());
    }
    let frames = last as u32 + 1;
    // Flows run at least to the end of the recording.
    let mut demand = params.demand.clone();
    if demand.end < params.duration {
        demand.end = params.duration;
    }
    check_demand_size(scenario, &demand, params.duration)?;
    Ok((step_length, frames, demand))
}

/// Validates the parameters ([`check_params`]), writes the demand and builds SUMO's command
/// line (frames `0..=duration/dt`, one SUMO step per frame).
pub(crate) fn prepare(scenario: &Scenario, params: &SimulateParams) -> Result<Prepared, crate::Error> {
    let src = synthetic::sumo_source(scenario)?;
    let (step_length, frames, demand) = checked(scenario, params)?;
    let tmp = tempfile::Builder::new()
        .prefix("grit-simulate-")
        .tempdir()
        .map_err(|e| crate::Error::Io {
            path: std::env::temp_dir(),
            source: e,
        })?;
    // A fixed name: never a path built from the scenario file's `name`.
    let routes = tmp.path().join("demand.rou.xml");
    synthetic::write_demand(scenario, &demand, &routes)?;
    let mut opts = SimOptions::for_scenario(src, params.seed);
    // One extra step so that the last frame (at `duration`) is inside SUMO's end time.
    opts.end = frames as f64 * step_length;
    let mut args = vec!["sumo".to_string()];
    args.extend(synthetic::sumo_args(scenario, &routes, &opts)?);
    // Keep SUMO silent (in-process, it shares our stdout and stderr).
    args.extend(
        [
            "--no-warnings",
            "true",
            "--duration-log.disable",
            "true",
            "--verbose",
            "false",
        ]
        .map(String::from),
    );
    Ok(Prepared {
        _tmp: tmp,
        args,
        step_length,
        frames,
        net: synthetic::net_path(scenario)?,
        gridlock_after: src.sim.gridlock_after,
    })
}

/// The most vehicles one run may be asked for ([`check_demand_size`]). SUMO keeps every
/// vehicle it could not insert yet (about 4 KB each, measured with SUMO 1.28), so an absurd
/// demand exhausts memory instead of failing; 100 000 vehicles are about 400 MB at worst, and
/// more than 50 hours of the scenarios' default traffic (1 100 – 2 000 vehicles per hour).
pub const MAX_VEHICLES_PER_RUN: f64 = 100_000.0;

/// Checks that a demand asks for at most [`MAX_VEHICLES_PER_RUN`] vehicles in a run of
/// `duration` seconds: the expected count of its flows
/// ([`synthetic::expected_vehicles`], vehicles per hour × density × the time the flows run
/// within the run). Also validates the demand ([`synthetic::od_flows`]).
pub fn check_demand_size(
    scenario: &Scenario,
    demand: &DemandParams,
    duration: f64,
) -> Result<(), crate::Error> {
    let n = synthetic::expected_vehicles(scenario, demand, duration)?;
    if n > MAX_VEHICLES_PER_RUN {
        return Err(SimulateError::Param {
            scenario: scenario.name.clone(),
            message: format!(
                "the demand asks for about {n:.0} vehicles in {duration} s (vehicles per hour × \
                 density × duration), more than the limit of {MAX_VEHICLES_PER_RUN} vehicles per run: \
                 lower the density, the arms' vehicles per hour or the duration"
            ),
        }
        .into());
    }
    Ok(())
}

/// The highest speed limit of the map's non-junction drivable lanes (m/s), or
/// [`DEFAULT_SPEED_LIMIT`] when it has none.
fn speed_limit(map: &crate::map::LaneMap) -> f64 {
    let max = map
        .lanes
        .iter()
        .filter(|l| l.drivable && !l.in_junction)
        .filter_map(|l| l.speed_limit)
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold(f64::NAN, f64::max);
    if max.is_nan() {
        DEFAULT_SPEED_LIMIT
    } else {
        max
    }
}

/// A track being recorded.
struct Building {
    track: Track,
    /// Frame of the last state, to detect gaps.
    last_frame: u32,
    open: bool,
}

fn rotate(lon: f64, lat: f64, heading: f64) -> (f64, f64) {
    let (s, c) = heading.sin_cos();
    (lon * c - lat * s, lon * s + lat * c)
}

/// Runs the scenario with `params` and returns the recording and its summary. Refuses, before
/// SUMO starts, parameters [`check_params`] refuses, a goal on none of the net's drivable
/// lanes (as evaluation and co-simulation do) and arms that do not fit the net
/// ([`check_scenario_on_net`]). `progress` is
/// called about once per simulated second with (simulated time, duration). Deterministic:
/// the same scenario and parameters give the same recording.
pub fn simulate_scenario(
    scenario: &Scenario,
    params: &SimulateParams,
    progress: impl FnMut(f64, f64),
) -> Result<(Recording, SimulateSummary), crate::Error> {
    simulate_scenario_observed(scenario, params, progress, |_, _, _| Ok(()))
}

/// Checks a SUMO scenario against its loaded net: every goal on a drivable lane
/// ([`crate::map::query::check_goals`]), and the arms' edges in the net, each arm's goal on its
/// exit and no goal on an entry edge ([`crate::scenario::synthetic::check_arms_on_net`]).
pub fn check_scenario_on_net(
    scenario: &Scenario,
    map: &crate::map::LaneMap,
    net: &std::path::Path,
) -> Result<(), crate::Error> {
    let lanes = crate::map::query::goal_lanes(map, &scenario.goals)?;
    let edges: std::collections::BTreeSet<String> = map.lanes.iter().filter_map(|l| l.edge.clone()).collect();
    let goal_edges: Vec<std::collections::BTreeSet<String>> = lanes
        .iter()
        .map(|ls| {
            ls.iter()
                .filter_map(|&l| map.lanes[l as usize].edge.clone())
                .collect()
        })
        .collect();
    crate::scenario::synthetic::check_arms_on_net(scenario, net, &edges, &goal_edges)?;
    Ok(())
}

/// [`simulate_scenario`] with an observer called after each frame is recorded, with the frame
/// index, the live simulation and its snapshot (for cross-checks against SUMO's own getters).
pub fn simulate_scenario_observed(
    scenario: &Scenario,
    params: &SimulateParams,
    mut progress: impl FnMut(f64, f64),
    mut observer: impl FnMut(u32, &mut Simulation, &Snapshot) -> Result<(), crate::sumo::SumoError>,
) -> Result<(Recording, SimulateSummary), crate::Error> {
    let prep = prepare(scenario, params)?;
    let map = crate::map::load_sumo_net(&prep.net)?;
    // As `grit eval` and `grit cosim` do: a goal on no lane could never be reached.
    check_scenario_on_net(scenario, &map, &prep.net)?;
    let speed_limit = speed_limit(&map);
    drop(map);
    let dt = prep.step_length;
    let t0 = Instant::now();
    let mut sim = Simulation::start_args(&prep.args, Some(prep.frames as f64 * dt), dt)?;
    let mut snap = Snapshot::default();
    let mut building: Vec<Building> = Vec::new();
    // Symbol of a vehicle id → index into `building` of its open track.
    let mut open_of: Vec<Option<u32>> = Vec::new();
    let mut open: Vec<u32> = Vec::new();
    let mut stall = StallDetector::new();
    let mut states = 0u64;
    for frame in 0..prep.frames {
        sim.step()?;
        // Recordings hold pose and motion only: the lane getters are not called.
        sim.snapshot_fields(&mut snap, crate::sumo::SnapshotFields::Motion)?;
        let time = frame as f64 * dt;
        for v in &snap.vehicles {
            let sym = v.id.0 as usize;
            if open_of.len() <= sym {
                open_of.resize(sym + 1, None);
            }
            let idx = match open_of[sym] {
                Some(i) => i,
                None => {
                    let name = sim.name(v.id);
                    let vclass = sim.name(v.vclass);
                    let class = class_of_vclass(vclass).ok_or_else(|| SimulateError::UnknownClass {
                        vehicle: name.to_string(),
                        vclass: vclass.to_string(),
                    })?;
                    let vru = matches!(class, AgentClass::Bicycle | AgentClass::Pedestrian);
                    let i = building.len() as u32;
                    building.push(Building {
                        track: Track {
                            id: i,
                            class,
                            width: if vru { 0.0 } else { v.width },
                            length: if vru { 0.0 } else { v.length },
                            initial_frame: frame,
                            states: Vec::new(),
                        },
                        last_frame: frame,
                        open: true,
                    });
                    open_of[sym] = Some(i);
                    open.push(sym as u32);
                    i
                }
            };
            let b = &mut building[idx as usize];
            let a_lat = match b.track.states.last() {
                Some(prev) => (v.lat_speed - prev.v_lat) / dt,
                None => 0.0,
            };
            let (vx, vy) = rotate(v.speed, v.lat_speed, v.heading);
            let (ax, ay) = rotate(v.accel, a_lat, v.heading);
            b.track.states.push(AgentState {
                frame,
                x: v.x,
                y: v.y,
                heading: v.heading,
                vx,
                vy,
                ax,
                ay,
                v_lon: v.speed,
                v_lat: v.lat_speed,
                a_lon: v.accel,
                a_lat,
            });
            if b.track.states.len() == 2 {
                // The first state takes the second's lateral acceleration.
                let s1 = b.track.states[1];
                let s0 = &mut b.track.states[0];
                s0.a_lat = s1.a_lat;
                let (ax, ay) = rotate(s0.a_lon, s0.a_lat, s0.heading);
                s0.ax = ax;
                s0.ay = ay;
            }
            b.last_frame = frame;
            states += 1;
            stall.observe(time, sim.name(v.id), v.speed);
        }
        // Close the tracks of vehicles absent from this step (arrived or teleporting).
        open.retain(|&sym| {
            let i = open_of[sym as usize].expect("open vehicles have a track") as usize;
            if building[i].last_frame == frame {
                true
            } else {
                building[i].open = false;
                open_of[sym as usize] = None;
                stall.remove(sim.strings()[sym as usize].as_str());
                false
            }
        });
        observer(frame, &mut sim, &snap)?;
        if frame % 25 == 0 || frame + 1 == prep.frames {
            progress(time, params.duration);
        }
    }
    let counters = sim.counters()?;
    sim.close()?;
    let wall_s = t0.elapsed().as_secs_f64();
    debug_assert!(building.iter().all(|b| b.open || !b.track.states.is_empty()));

    let tracks: Vec<Track> = building.into_iter().map(|b| b.track).collect();
    let recording = Recording {
        meta: RecordingMeta {
            id: params.seed as u32,
            location_id: synthetic_location_id(&scenario.name),
            frame_rate: 1.0 / dt,
            speed_limit,
            weekday: "synthetic".to_string(),
            start_time: 0.0,
            duration: params.duration,
            lat_location: 0.0,
            lon_location: 0.0,
            x_utm_origin: 0.0,
            y_utm_origin: 0.0,
            ortho_px_to_meter: 0.0,
        },
        tracks,
    };
    let (goals, no_goal) = goal_counts(scenario, &recording);
    let (longest, who) = stall.longest();
    let summary = SimulateSummary {
        scenario: scenario.name.clone(),
        seed: params.seed,
        recording_id: params.seed as u32,
        duration: params.duration,
        frames: prep.frames,
        steps: counters.steps,
        inserted: counters.departed,
        arrived: counters.arrived,
        teleports: counters.teleports,
        gridlock: stall.gridlocked(prep.gridlock_after),
        gridlock_after: prep.gridlock_after,
        // A whole number of steps; rounded so that step sums print as 6.8, not 6.800000000000001.
        longest_standstill: (longest * 1e6).round() / 1e6,
        longest_standstill_vehicle: who.map(str::to_string),
        tracks: recording.tracks.len() as u64,
        states,
        goals,
        no_goal,
        wall_s,
        sim_per_wall: params.duration / wall_s.max(1e-9),
    };
    Ok((recording, summary))
}

/// Runs the same simulation as [`simulate_scenario`] but only steps SUMO (no snapshots, no
/// recording): the baseline of the recording-overhead benchmark. Returns the wall-clock
/// seconds of the stepping loop.
pub fn step_only(scenario: &Scenario, params: &SimulateParams) -> Result<f64, crate::Error> {
    let prep = prepare(scenario, params)?;
    let dt = prep.step_length;
    let t0 = Instant::now();
    let mut sim = Simulation::start_args(&prep.args, Some(prep.frames as f64 * dt), dt)?;
    for _ in 0..prep.frames {
        sim.step()?;
    }
    sim.close()?;
    Ok(t0.elapsed().as_secs_f64())
}

/// Distance from `p` to the segment `a`–`b`.
fn segment_distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (cx, cy) = (a.0 + t * dx, a.1 + t * dy);
    ((p.0 - cx).powi(2) + (p.1 - cy).powi(2)).sqrt()
}

/// The first goal (index) whose circle (the goal's radius, else the scenario's) the track's
/// centre path enters, checking the segments between consecutive frames so that a fast
/// vehicle cannot skip a circle.
pub fn first_goal_reached(scenario: &Scenario, track: &Track) -> Option<usize> {
    let goals: Vec<((f64, f64), f64)> = scenario
        .goals
        .iter()
        .map(|g| ((g.x, g.y), g.radius_or(scenario.goal_radius)))
        .collect();
    let pts = track.states.iter().map(|s| (s.x, s.y));
    let mut prev: Option<(f64, f64)> = None;
    for p in pts {
        let a = prev.unwrap_or(p);
        if let Some(i) = goals.iter().position(|(g, r)| segment_distance(*g, a, p) <= *r) {
            return Some(i);
        }
        prev = Some(p);
    }
    None
}

/// Per goal, the tracks of `rec` whose first goal reached it is ([`first_goal_reached`]), and the
/// number of tracks that reached none.
pub fn goal_counts(scenario: &Scenario, rec: &Recording) -> (Vec<GoalReached>, u64) {
    let mut counts = vec![0u64; scenario.goals.len()];
    let mut none = 0u64;
    for t in &rec.tracks {
        match first_goal_reached(scenario, t) {
            Some(i) => counts[i] += 1,
            None => none += 1,
        }
    }
    let total: u64 = counts.iter().sum();
    let goals = scenario
        .goals
        .iter()
        .zip(&counts)
        .enumerate()
        .map(|(i, (g, &n))| GoalReached {
            goal: i,
            name: g.name.clone(),
            vehicles: n,
            share: if total > 0 { n as f64 / total as f64 } else { 0.0 },
        })
        .collect();
    (goals, none)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn location_ids_are_stable_and_above_real_ones() {
        assert_eq!(synthetic_location_id("t_junction"), 101);
        assert_eq!(synthetic_location_id("roundabout"), 104);
        let a = synthetic_location_id("my_junction");
        assert_eq!(a, synthetic_location_id("my_junction"));
        assert!((1000..10000).contains(&a));
        assert_ne!(a, synthetic_location_id("my_junction2"));
        // FNV-1a₆₄ of the bytes, pinned: 0xcbf29ce484222325 is the hash of no bytes, and
        // "a" hashes to 0xaf63dc4c8601ec8c (the FNV reference values).
        assert_eq!(
            synthetic_location_id(""),
            1000 + (0xcbf2_9ce4_8422_2325u64 % 9000) as u32
        );
        assert_eq!(
            synthetic_location_id("a"),
            1000 + (0xaf63_dc4c_8601_ec8cu64 % 9000) as u32
        );
    }

    #[test]
    fn classes() {
        assert_eq!(class_of_vclass("passenger"), Some(AgentClass::Car));
        assert_eq!(class_of_vclass("truck"), Some(AgentClass::TruckBus));
        assert_eq!(class_of_vclass("bus"), Some(AgentClass::TruckBus));
        assert_eq!(class_of_vclass("bicycle"), Some(AgentClass::Bicycle));
        assert_eq!(class_of_vclass("motorcycle"), Some(AgentClass::Motorcycle));
        assert_eq!(class_of_vclass("moped"), Some(AgentClass::Motorcycle));
        assert_eq!(class_of_vclass("scooter"), Some(AgentClass::Bicycle));
        assert_eq!(class_of_vclass("pedestrian"), Some(AgentClass::Pedestrian));
        assert_eq!(class_of_vclass("taxi"), Some(AgentClass::Car));
        assert_eq!(class_of_vclass("coach"), Some(AgentClass::TruckBus));
        assert_eq!(class_of_vclass("rail"), None);
    }

    #[test]
    fn rotation_and_segments() {
        let (x, y) = rotate(2.0, 1.0, std::f64::consts::FRAC_PI_2);
        assert!((x + 1.0).abs() < 1e-12 && (y - 2.0).abs() < 1e-12);
        // Any angle: the length kept, the direction turned by the heading.
        for h in [0.3, 2.0, -1.2, 3.1] {
            let (x, y) = rotate(3.0, -1.5, h);
            assert!((x.hypot(y) - 3.0f64.hypot(-1.5)).abs() < 1e-12);
            let turned = y.atan2(x) - (-1.5f64).atan2(3.0);
            assert!(
                (turned - h).rem_euclid(std::f64::consts::TAU) < 1e-12
                    || (turned - h).rem_euclid(std::f64::consts::TAU) > std::f64::consts::TAU - 1e-12,
                "{h}: {turned}"
            );
        }
        // A segment passing 1 m from the point although both ends are 5 m away.
        assert!((segment_distance((0.0, 1.0), (-5.0, 0.0), (5.0, 0.0)) - 1.0).abs() < 1e-12);
        assert!((segment_distance((7.0, 0.0), (-5.0, 0.0), (5.0, 0.0)) - 2.0).abs() < 1e-12);
        assert_eq!(segment_distance((1.0, 1.0), (1.0, 1.0), (1.0, 1.0)), 0.0);
        // A zero-length segment is its point.
        assert!((segment_distance((4.0, 5.0), (1.0, 1.0), (1.0, 1.0)) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn the_speed_limit_is_the_fastest_ordinary_lane_s_or_50_km_h() {
        let net = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/sumo_nets/t_junction/t_junction.net.xml"
        );
        let mut map = crate::map::load_sumo_net(std::path::Path::new(net)).unwrap();
        let fastest = map
            .lanes
            .iter()
            .filter(|l| l.drivable && !l.in_junction)
            .filter_map(|l| l.speed_limit)
            .fold(0.0, f64::max);
        assert!(fastest > 0.0);
        assert_eq!(speed_limit(&map), fastest);
        // Junction lanes and lanes without a usable limit do not count.
        for l in map.lanes.iter_mut() {
            if l.in_junction {
                l.speed_limit = Some(99.0);
            } else if l.speed_limit == Some(fastest) {
                l.speed_limit = Some(f64::INFINITY);
            }
        }
        assert!(speed_limit(&map) < fastest, "{}", speed_limit(&map));
        for l in map.lanes.iter_mut() {
            l.speed_limit = if l.in_junction { Some(99.0) } else { None };
        }
        assert!(
            (speed_limit(&map) - 13.8889).abs() < 1e-4,
            "{}",
            speed_limit(&map)
        );
    }

    #[test]
    fn the_summary_text_says_vehicle_for_one_and_vehicles_otherwise() {
        let goal = |name: &str, vehicles: u64, share: f64| GoalReached {
            goal: 0,
            name: name.into(),
            vehicles,
            share,
        };
        let s = SimulateSummary {
            scenario: "t".into(),
            seed: 3,
            recording_id: 7,
            duration: 60.0,
            frames: 1501,
            steps: 1500,
            inserted: 3,
            arrived: 2,
            teleports: 0,
            gridlock: false,
            gridlock_after: 300.0,
            longest_standstill: 4.25,
            longest_standstill_vehicle: Some("f.0".into()),
            tracks: 3,
            states: 900,
            goals: vec![goal("G0", 1, 0.5), goal("G1", 0, 0.0), goal("G2", 1, 0.5)],
            no_goal: 1,
            wall_s: 0.5,
            sim_per_wall: 120.0,
        };
        let text = s.to_text();
        assert!(
            text.starts_with("scenario t seed 3 (recording 07): 60.0 s simulated, 1501 frames, 3 tracks\n"),
            "{text}"
        );
        assert!(
            text.contains("\ngoals      2 vehicles reached a goal, 1 none\n"),
            "{text}"
        );
        assert!(text.contains("\n  G0        1 vehicle    50.0 %\n"), "{text}");
        assert!(text.contains("\n  G1        0 vehicles    0.0 %\n"), "{text}");
        assert!(
            text.contains("longest standstill 4.2 s by f.0, threshold 300 s"),
            "{text}"
        );
        let one = SimulateSummary {
            goals: vec![goal("G0", 1, 1.0)],
            ..s
        };
        assert!(one
            .to_text()
            .contains("\ngoals      1 vehicle reached a goal, 1 none\n"));
    }

    #[test]
    fn segment_distance_is_the_nearest_point_of_the_segment() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_xoshiro::SplitMix64::seed_from_u64(5);
        let mut r = || rng.random_range(-20.0..20.0);
        for _ in 0..300 {
            let (p, a, b) = ((r(), r()), (r(), r()), (r(), r()));
            let n = 20_000;
            let sampled = (0..=n)
                .map(|k| {
                    let s = k as f64 / n as f64;
                    let (x, y) = (a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1));
                    ((p.0 - x).powi(2) + (p.1 - y).powi(2)).sqrt()
                })
                .fold(f64::INFINITY, f64::min);
            let d = segment_distance(p, a, b);
            // The sampled minimum is at most half a sample step (≤ 57/20000/2 m) above the true one.
            assert!(
                d <= sampled + 1e-9 && sampled - d < 2e-3,
                "{p:?} {a:?} {b:?}: {d} vs {sampled}"
            );
            assert!((segment_distance(p, b, a) - d).abs() < 1e-9);
        }
    }
}
