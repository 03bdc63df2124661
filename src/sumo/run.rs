//! A whole headless simulation run (what `grit sim run` and the `sim.run` worker job do):
//! step to the end, optionally record every vehicle's state to a trajectories CSV (written
//! atomically), and summarise.

use super::sim::{SimConfig, Simulation, Snapshot};
use super::SumoError;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Parameters of one run (also the JSON of a `sim.run` worker job).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimRun {
    /// The network.
    pub net: PathBuf,
    /// Route / flow files.
    pub routes: Vec<PathBuf>,
    /// Random seed.
    pub seed: u64,
    /// End time (s).
    pub end: f64,
    /// Step length (s); 0.04 when absent.
    #[serde(default)]
    pub step_length: Option<f64>,
    /// Where to write the trajectories CSV, if anywhere.
    #[serde(default)]
    pub trajectories: Option<PathBuf>,
    /// Further SUMO arguments.
    #[serde(default)]
    pub extra_args: Vec<String>,
}

impl SimRun {
    /// Checks the times before SUMO starts: the step length finite and at least 1 ms (SUMO's
    /// clock counts milliseconds), the end finite, at least one step after time 0 (a run
    /// that would take no step is refused, not reported as done) and at most
    /// [`super::MAX_SIM_SECONDS`]. Errors are
    /// [`SumoError::Config`] naming the option.
    pub fn check(&self) -> Result<(), SumoError> {
        let dt = self.step_length.unwrap_or(super::DEFAULT_STEP_LENGTH);
        if !(dt.is_finite() && dt >= 0.001) {
            return Err(SumoError::Config(format!(
                "step length {dt} s: must be finite and at least 0.001 s"
            )));
        }
        if !(self.end.is_finite() && self.end >= dt) {
            return Err(SumoError::Config(format!(
                "end time {} s: must be finite and at least one step ({dt} s), or the run takes no step",
                self.end
            )));
        }
        if self.end > super::MAX_SIM_SECONDS {
            return Err(SumoError::Config(format!(
                "end time {} s: at most {} s",
                self.end,
                super::MAX_SIM_SECONDS
            )));
        }
        Ok(())
    }

    /// The SUMO configuration of this run.
    pub fn config(&self) -> SimConfig {
        let mut c = SimConfig::new(&self.net).seed(self.seed).end(self.end);
        for r in &self.routes {
            c = c.route_file(r);
        }
        if let Some(dt) = self.step_length {
            c = c.step_length(dt);
        }
        c.args(self.extra_args.iter().cloned())
    }
}

/// What a run did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimSummary {
    /// The seed used.
    pub seed: u64,
    /// Steps taken.
    pub steps: u64,
    /// Simulated seconds.
    pub simulated_s: f64,
    /// Wall-clock seconds.
    pub wall_s: f64,
    /// Steps per wall second.
    pub steps_per_s: f64,
    /// Vehicles inserted.
    pub inserted: u64,
    /// Vehicles arrived.
    pub arrived: u64,
    /// Teleports.
    pub teleports: u64,
    /// Vehicle states recorded (rows of the trajectories file).
    pub vehicle_states: u64,
    /// The SUMO version that ran.
    pub sumo_version: String,
}

/// The header of the trajectories CSV written by [`run_simulation`].
pub const TRAJECTORY_HEADER: &str =
    "time,id,x,y,heading,speed,accel,lat_speed,lane,lane_pos,edge,length,width,vclass,type\n";

/// Runs `run` to its end time. `progress` is called after every step with (time, end).
/// Trajectories (centre positions, maths headings, one row per vehicle per step) go to
/// `run.trajectories`, written atomically when the run has finished.
pub fn run_simulation(run: &SimRun, mut progress: impl FnMut(f64, f64)) -> Result<SimSummary, SumoError> {
    run.check()?;
    let (_, sumo_version) = super::linked_version()?;
    let config = run.config();
    let t0 = Instant::now();
    let mut sim = Simulation::start(&config)?;
    let mut snap = Snapshot::default();
    let mut csv = String::new();
    let record = run.trajectories.is_some();
    if record {
        csv.push_str(TRAJECTORY_HEADER);
    }
    let mut rows = 0u64;
    let begin = sim.time()?;
    while !sim.reached_end()? {
        sim.step()?;
        if record {
            sim.snapshot(&mut snap)?;
            for v in &snap.vehicles {
                let name = |s: Option<super::Sym>| s.map(|s| sim.name(s)).unwrap_or("");
                let _ = writeln!(
                    csv,
                    "{},{},{:.4},{:.4},{:.6},{:.4},{:.4},{:.4},{},{},{},{},{},{},{}",
                    snap.time,
                    sim.name(v.id),
                    v.x,
                    v.y,
                    v.heading,
                    v.speed,
                    v.accel,
                    v.lat_speed,
                    name(v.lane),
                    v.lane_pos.map(|p| format!("{p:.4}")).unwrap_or_default(),
                    name(v.edge),
                    v.length,
                    v.width,
                    sim.name(v.vclass),
                    sim.name(v.vtype),
                );
                rows += 1;
            }
        }
        progress(sim.time()?, run.end);
    }
    let end_time = sim.time()?;
    let counters = sim.counters()?;
    sim.close()?;
    let wall_s = t0.elapsed().as_secs_f64();
    if let Some(path) = &run.trajectories {
        crate::util::write_bytes_atomic(path, csv.as_bytes()).map_err(|e| SumoError::Io {
            path: e.path,
            source: e.source,
        })?;
    }
    Ok(SimSummary {
        seed: run.seed,
        steps: counters.steps,
        simulated_s: end_time - begin,
        wall_s,
        steps_per_s: counters.steps as f64 / wall_s.max(1e-9),
        inserted: counters.departed,
        arrived: counters.arrived,
        teleports: counters.teleports,
        vehicle_states: rows,
        sumo_version,
    })
}
