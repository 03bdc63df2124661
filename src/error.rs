//! The crate's error type: one enum that wraps each stage's own typed error.
//!
//! Every stage (`sumo`, `map`, `data`, ...) defines its own `thiserror` enum; this enum wraps
//! them so that callers that span several stages can use `?` throughout. The CLI turns it into
//! a message at the edge.

use std::path::PathBuf;

/// Any error of the library.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An error from SUMO or the libsumo shim.
    #[error(transparent)]
    Sumo(#[from] crate::sumo::SumoError),
    /// An error while reading or querying a lane map.
    #[error(transparent)]
    Map(#[from] crate::map::MapError),
    /// An error in a scenario file.
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
    /// An error while reading or writing trajectory data.
    #[error(transparent)]
    Data(#[from] crate::data::DataError),
    /// An error in the parameters of a simulated recording.
    #[error(transparent)]
    Simulate(#[from] crate::simulate::SimulateError),
    /// An error in decision-tree training or model files.
    #[error(transparent)]
    Tree(#[from] crate::tree::TreeError),
    /// An error in inference input.
    #[error(transparent)]
    Infer(#[from] crate::infer::InferError),
    /// An error while building, reading or writing a dataset.
    #[error(transparent)]
    Dataset(#[from] crate::dataset::DatasetError),
    /// An error in verification.
    #[error(transparent)]
    Verify(#[from] crate::verify::VerifyError),
    /// An error in co-simulation input (model, parameters, replay track).
    #[error(transparent)]
    Cosim(#[from] crate::cosim::CosimError),
    /// An error in stress-test settings.
    #[error(transparent)]
    Stress(#[from] crate::stress::StressError),
    /// An I/O error on a named file.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Any other error with a message.
    #[error("{0}")]
    Other(String),
}

/// Result with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
