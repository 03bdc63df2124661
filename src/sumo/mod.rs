//! SUMO in-process through libsumo: the C shim's bindings, a safe RAII simulation handle,
//! SUMO's command-line tools, and worker processes for parallel simulations.
//!
//! ```no_run
//! use grit_sumo::sumo::{SimConfig, Simulation, Snapshot};
//! # fn main() -> Result<(), grit_sumo::sumo::SumoError> {
//! let config = SimConfig::new("tests/data/sumo/tjunction.net.xml")
//!     .route_file("tests/data/sumo/tjunction.rou.xml")
//!     .seed(7)
//!     .end(60.0);
//! let mut sim = Simulation::start(&config)?;
//! let mut snap = Snapshot::default();
//! while !sim.reached_end()? {
//!     sim.step()?;
//!     sim.snapshot(&mut snap)?;
//!     for v in &snap.vehicles {
//!         println!("{} {:.2} {:.2} {:.3}", sim.name(v.id), v.x, v.y, v.heading);
//!     }
//! }
//! # Ok(()) }
//! ```
//!
//! libsumo is a process-wide singleton and not thread-safe: at most one [`Simulation`] exists
//! per process (a second [`Simulation::start`] fails with [`SumoError::AlreadyRunning`]); run
//! several simulations with [`worker`] processes. Tests serialise with [`test_lock`].

pub mod ffi;
pub mod run;
mod sim;
pub mod tools;
pub mod worker;

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

pub use run::{run_simulation, SimRun, SimSummary};
pub use sim::{
    heading_from_sumo_angle, sumo_angle_from_heading, SimConfig, Simulation, Snapshot, SnapshotFields, Sym,
    VehicleState, DEFAULT_STEP_LENGTH,
};

/// The SUMO version this crate pins and is built against.
pub const PINNED_SUMO_VERSION: &str = "1.28.0";

/// The largest seed SUMO takes: its `--seed` option is a signed 32-bit integer. Recording ids
/// are seeds, so the same bound holds for them.
pub const MAX_SEED: u64 = i32::MAX as u64;

/// The longest run this crate asks SUMO for (simulated seconds): 10⁷ s is almost four months,
/// far beyond any junction study; `--end`, `--duration` and scenario durations are checked
/// against it before SUMO starts.
pub const MAX_SIM_SECONDS: f64 = 1e7;

/// Checks a seed against [`MAX_SEED`]; the message says the limit.
pub fn check_seed(seed: u64) -> Result<(), SumoError> {
    if seed > MAX_SEED {
        return Err(SumoError::SeedTooLarge(seed));
    }
    Ok(())
}

/// An error from SUMO or from driving it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SumoError {
    /// SUMO raised an error; the message is SUMO's own.
    #[error("SUMO: {0}")]
    Sumo(String),
    /// A second simulation was started while one is alive in this process.
    #[error("a SUMO simulation is already running in this process (libsumo allows one per process; use worker processes)")]
    AlreadyRunning,
    /// A configuration problem detected before starting SUMO.
    #[error("{0}")]
    Config(String),
    /// A seed above [`MAX_SEED`] ([`check_seed`]).
    #[error("seed {0} is too large: SUMO takes seeds up to {MAX_SEED}")]
    SeedTooLarge(u64),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A SUMO tool (netconvert, sumo) could not be run or failed.
    #[error("{tool} failed ({status}): {stderr}")]
    Tool {
        /// The tool's path.
        tool: PathBuf,
        /// Exit status or the reason it could not run.
        status: String,
        /// The end of its error output.
        stderr: String,
    },
    /// A committed network differs from what netconvert generates from its sources.
    #[error(
        "{net} is out of date with its sources (first difference at line {line}: committed {committed:?}, \
         generated {generated:?}); regenerate it with netconvert -c {config}"
    )]
    NetOutOfDate {
        /// The committed `.net.xml`.
        net: PathBuf,
        /// The netconvert configuration it is generated from.
        config: PathBuf,
        /// 1-based line number (after the header comment) of the first difference.
        line: usize,
        /// The committed line.
        committed: String,
        /// The regenerated line.
        generated: String,
    },
    /// A worker process or the worker protocol failed.
    #[error("worker: {0}")]
    Worker(String),
}

impl SumoError {
    fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        SumoError::Io {
            path: path.into(),
            source,
        }
    }
}

static TEST_LOCK: Mutex<()> = Mutex::new(());

/// A process-wide lock for tests (and any other code) that start SUMO from several threads of
/// one process: hold the guard while a [`Simulation`] lives. A poisoned lock (a test panicked
/// while holding it) is recovered, since the simulation was dropped and closed by then.
pub fn test_lock() -> MutexGuard<'static, ()> {
    TEST_LOCK.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The libsumo API version and SUMO version string of the linked libsumocpp, e.g.
/// `(22, "SUMO 1.28.0")`. Works without a running simulation.
pub fn linked_version() -> Result<(i32, String), SumoError> {
    let mut api = 0i32;
    let mut ptr: *const std::os::raw::c_char = std::ptr::null();
    // SAFETY: both outputs are valid pointers; the shim writes a pointer to static storage.
    let status = unsafe { ffi::grit_version(&mut api, &mut ptr) };
    sim::check(status)?;
    // SAFETY: on success ptr points to a NUL-terminated string in the shim's static storage.
    let text = unsafe { std::ffi::CStr::from_ptr(ptr) }
        .to_string_lossy()
        .into_owned();
    Ok((api, text))
}
