//! SUMO in-process through libsumo: the C shim's bindings, a safe RAII simulation handle,
//! and worker processes for parallel simulations.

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
}
