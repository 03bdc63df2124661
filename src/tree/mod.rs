//! CART decision trees with GRIT's needs, GRIT node likelihoods, priors, and model files.
//! The grid search that chooses the hyper-parameters is [`crate::select`].
//!
//! | module | what |
//! |---|---|
//! | [`cart`] | CART mirroring scikit-learn 1.9.1 (`TreeParams` builder, `fit`, `CartTree`) |
//! | [`prune`] | minimal cost-complexity pruning with sklearn's `ccp_alpha` meaning |
//! | [`likelihood`] | GRIT node likelihoods (Laplace α, class balancing) and priors |
//! | [`train`] | one tree per (goal, type): `train_model`, `fit_pairs`, `model_from_fits`, `data_hash`, hyper-parameter checks |
//! | [`io`] | `GritModel::save` / `GritModel::load` with validation |
//! | [`model`] | the plain-data types (`Tree`, `Node`, `GritModel`, ...) |
//!
//! Routing convention everywhere outside [`cart`]: true child iff `x > threshold` in `f64`
//! (see [`likelihood`]).

pub mod cart;
pub mod io;
pub mod likelihood;
pub mod model;
pub mod prune;
pub mod synth;
pub mod train;

pub use cart::FeatureOrder;
pub use model::*;
pub use train::{data_hash, default_hyper, train_model};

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
    /// A model is inconsistent ([`GritModel::validate`]); the message says what. Loading a
    /// model file reports it as [`TreeError::Model`], naming the file.
    #[error("{0}")]
    Invalid(String),
    /// A model file could not be read or is inconsistent.
    #[error("{path}: {message}")]
    Model {
        /// The model file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}
