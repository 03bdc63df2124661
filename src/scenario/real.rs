//! Real inD/rounD sites: dataset, location, map file, projection origin, recordings.

use serde::{Deserialize, Serialize};

/// A real site of the inD or rounD dataset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RealSource {
    /// `ind` or `round`.
    pub dataset: String,
    /// The dataset's `locationId`.
    pub location_id: u32,
    /// The recording ids of this scenario, in episode-index order (the split refers to ids).
    pub recordings: Vec<u32>,
}
