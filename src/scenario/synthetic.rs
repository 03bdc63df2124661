//! SUMO scenarios in `sumo_nets/<name>/`: network, demand, simulation settings.

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A SUMO scenario's sources, relative to its directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SumoSource {
    /// The generated network (`*.net.xml`).
    pub net: PathBuf,
}
