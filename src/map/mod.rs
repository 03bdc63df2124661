//! Lane maps from SUMO networks and Lanelet2 maps, with the geometry and routing GRIT needs.

mod build;
pub mod check;
pub mod conflicts;
pub mod index;
pub mod lanelet2;
pub mod model;
pub mod query;
pub mod render;
pub mod route;
pub mod sumo_net;
pub mod utm;

pub use check::{Problem, ProblemKind};
pub use index::LaneIndex;
pub use lanelet2::{load_lanelet2, load_lanelet2_with, Lanelet2Options, Lanelet2Report};
pub use model::*;
pub use query::{Candidate, GoalRoute, OncomingLane, PreparedMap, Projection};
pub use route::{Route, Transition};
pub use sumo_net::{load_sumo_net, load_sumo_net_with, SumoNetOptions};

use std::path::PathBuf;

/// The largest coordinate magnitude (metres) a map may have ([`crate::util::MAX_COORDINATE`]).
pub const MAX_COORDINATE: f64 = crate::util::MAX_COORDINATE;

/// An error while loading or querying a lane map.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MapError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not well-formed XML.
    #[error("{path}: malformed XML: {message}")]
    Xml {
        /// The file.
        path: PathBuf,
        /// The parser's message (with line and column).
        message: String,
    },
    /// An element refers to an id that does not exist.
    #[error("{path}: {element} {id} refers to missing {missing}")]
    Dangling {
        /// The file.
        path: PathBuf,
        /// The referring element kind (`lanelet`, `way`, `connection`, ...).
        element: &'static str,
        /// The referring element's id.
        id: String,
        /// What is missing, e.g. `way 12`.
        missing: String,
    },
    /// An element is present but unusable.
    #[error("{path}: {element} {id}: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The element kind.
        element: &'static str,
        /// The element's id.
        id: String,
        /// What is wrong.
        message: String,
    },
    /// A query named an unknown lane or goal, or could not be answered.
    #[error("{0}")]
    Query(String),
}
