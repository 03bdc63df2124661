//! # grit-sumo
//!
//! A harness that runs SUMO junction simulations in-process through libsumo and performs
//! GRIT goal recognition ("Fast, Interpretable, and Verifiable Goal Recognition with Learned
//! Decision Trees for Autonomous Driving", Brewitt et al., IROS 2021) on the vehicles in them,
//! and on real inD/rounD drone recordings.
//!
//! The modules follow the pipeline:
//!
//! | stage | module |
//! |---|---|
//! | SUMO in-process (FFI, safe RAII API, worker processes) | [`sumo`] |
//! | lane maps from `.net.xml` and Lanelet2 `.osm` | [`map`] |
//! | scenario files (goals, goal types, splits, demand) | [`scenario`] |
//! | trajectories: inD/rounD CSV in and out | [`data`] |
//! | synthetic recordings from SUMO scenarios | [`simulate`] |
//! | possible goals and goal types | [`goals`] |
//! | the nine GRIT features | [`features`] |
//! | datasets (samples × goals) | [`dataset`] |
//! | CART decision trees, GRIT likelihoods, priors, models | [`tree`] |
//! | the Bayesian posterior over goals | [`infer`] |
//! | the grid search over α × ccp_alpha (trains with `tree`, scores with `infer`) | [`select`] |
//! | metrics, tables and plots | [`eval`] |
//! | online recognition in a live simulation (co-simulation) | [`cosim`] |
//! | stress tests over demand settings | [`stress`] |
//! | interpretation of trees and predictions | [`explain`] |
//! | formal verification (SMT-LIB2 / Z3, native) | [`verify`] |
//! | batch runs of many jobs on worker processes, shards | [`batch`] |
//! | the library side of `grit dataset/train/eval/demo`: recordings on demand, grid search | [`pipeline`] |
//! | the demo's extra steps (online scoring, verification, an explained prediction) | [`demo`] |
//! | the scenarios and models built into the binary, and the data directory | [`embedded`] |
//! | the crate's error type, wrapping every module's | [`error`] |
//! | atomic file writes, hashing, number formatting, error positions | [`util`] |
//!
//! `ARCHITECTURE.md` in the repository says what each module owns and which it may call.
//! The command-line front end (`grit`) lives in `src/cli/` and `src/main.rs`; it only parses
//! arguments and turns the library's typed errors into messages.

pub mod batch;
pub mod cosim;
pub mod data;
pub mod dataset;
pub mod demo;
pub mod embedded;
pub mod error;
pub mod eval;
pub mod explain;
pub mod features;
pub mod goals;
pub mod infer;
pub mod map;
pub mod pipeline;
pub mod scenario;
pub mod select;
pub mod simulate;
pub mod stress;
pub mod sumo;
pub mod tree;
pub mod util;
pub mod verify;

pub use error::{Error, Result};
