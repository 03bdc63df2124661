//! CART decision trees with GRIT's needs, GRIT node likelihoods, priors, and model files.

pub mod cart;
pub mod model;
pub mod prune;

pub use model::*;

use std::path::PathBuf;

/// An error in training or in a model file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TreeError {
    /// Bad hyper-parameters (checked by the builders).
    #[error("invalid hyper-parameter: {0}")]
    Param(String),
    /// Bad training data (NaN, wrong width, ...).
    #[error("invalid training data: {0}")]
    Data(String),
    /// A model file could not be read or is inconsistent.
    #[error("{path}: {message}")]
    Model {
        /// The model file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}
