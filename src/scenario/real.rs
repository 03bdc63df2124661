//! Real inD/rounD sites: dataset, location, map file, projection origin, recordings.
//!
//! The datasets are licensed and not redistributed: users point `--data DIR` at their own
//! unpacked copy. [`RealSource::recording_dir`] and [`RealSource::map_path`] find the
//! recordings and the site's Lanelet2 map inside it, accepting these layouts (`DIR` is what the
//! user passed, `ROOT` a dataset root, i.e. a directory with a `data/` folder):
//!
//! | what | searched, in order |
//! |---|---|
//! | recordings (`NN_tracks.csv`, ...) | `DIR/data/`, `DIR/`, `DIR/*/data/` (one level of nesting, sorted) |
//! | roots | the parent of the recording directory, `DIR`, the recording directory itself |
//! | map | for each name in `map_files`, in order: `ROOT/<name>`, `ROOT/maps/<name>`, `ROOT/maps/lanelets/<name>`, `ROOT/lanelets/<name>`, `ROOT/maps/lanelet2/<name>`; then a search up to 4 levels below each root for a file whose name equals the name's last component (an ambiguous match is an error) |
//!
//! `map_files` lists the names of the site's map in the known releases: inD v1.0 as GRIT names
//! them (`heckstrasse.osm`, `Bendplatz.osm`, `frankenberg.osm`), later releases
//! (`lanelets/location3.osm`, `maps/lanelets/03_heckstrasse/location3.osm`), rounD
//! (`location0.osm`).

use super::ScenarioError;
use crate::data::{self, DataError, Recording};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The dataset a real site belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DatasetKind {
    /// inD (intersections; ika RWTH Aachen).
    Ind,
    /// rounD (roundabouts).
    Round,
}

impl DatasetKind {
    /// The name used in scenario files (`ind`, `round`).
    pub fn as_str(self) -> &'static str {
        match self {
            DatasetKind::Ind => "ind",
            DatasetKind::Round => "round",
        }
    }

    /// The dataset's display name (`inD`, `rounD`).
    pub fn display_name(self) -> &'static str {
        match self {
            DatasetKind::Ind => "inD",
            DatasetKind::Round => "rounD",
        }
    }

    /// Parses `ind` / `round` (case-insensitive).
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "ind" => Some(DatasetKind::Ind),
            "round" => Some(DatasetKind::Round),
            _ => None,
        }
    }
}

/// A WGS84 point: the Lanelet2 `UtmProjector` origin of a site's map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Origin {
    /// Latitude (degrees north).
    pub lat: f64,
    /// Longitude (degrees east).
    pub lon: f64,
}

/// A real site of the inD or rounD dataset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RealSource {
    /// `ind` or `round` (see [`RealSource::kind`]).
    pub dataset: String,
    /// The dataset's `locationId`.
    pub location_id: u32,
    /// The recording ids of this scenario, in episode-index order (the split refers to ids).
    pub recordings: Vec<u32>,
    /// Candidate names of the site's Lanelet2 map inside the dataset (relative paths, tried in
    /// order; see the module docs for the directories searched).
    pub map_files: Vec<PathBuf>,
    /// Projection origin of the map (GRIT's per-scenario `lat_origin`, `lon_origin`).
    pub origin: Origin,
}

const RECORDING_LAYOUT: &str = "DIR/data/NN_tracks.csv, DIR/NN_tracks.csv or DIR/*/data/NN_tracks.csv";
const MAP_PREFIXES: [&str; 5] = ["", "maps", "maps/lanelets", "lanelets", "maps/lanelet2"];
const MAP_SEARCH_DEPTH: usize = 4;

impl RealSource {
    /// The dataset kind, if `dataset` names one.
    pub fn kind(&self) -> Option<DatasetKind> {
        DatasetKind::parse(&self.dataset)
    }

    /// The dataset's display name (inD, rounD), or its `dataset` as written.
    pub(crate) fn dataset_name(&self) -> &str {
        self.kind().map(|k| k.display_name()).unwrap_or(&self.dataset)
    }

    /// The site's recording ids, two digits each, comma-separated.
    pub(crate) fn ids_text(&self) -> String {
        self.recordings
            .iter()
            .map(|r| format!("{r:02}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn has_any_recording(&self, dir: &Path) -> bool {
        self.recordings
            .iter()
            .any(|&id| dir.join(&data::ind::file_names(id)[0]).is_file())
    }

    /// Whether the first of this site's recordings present in `dir` has this site's
    /// `locationId` in its recordingMeta file.
    fn location_matches(&self, dir: &Path) -> bool {
        self.recordings
            .iter()
            .find(|&&id| dir.join(&data::ind::file_names(id)[0]).is_file())
            .and_then(|&id| data::ind::read_recording_meta(&dir.join(&data::ind::file_names(id)[2])).ok())
            .is_some_and(|(m, _)| m.location_id == self.location_id)
    }

    /// Finds the directory holding this site's recordings inside the user's dataset copy
    /// `data_dir`: the first of `data_dir/data`, `data_dir`, `data_dir/*/data` that contains the
    /// tracks file of at least one of [`RealSource::recordings`] whose recordingMeta has this
    /// site's `locationId`; failing that, the first containing such a tracks file.
    pub fn recording_dir(&self, data_dir: &Path) -> Result<PathBuf, ScenarioError> {
        if !data_dir.is_dir() {
            return Err(ScenarioError::Dataset {
                path: data_dir.to_path_buf(),
                message: format!(
                    "{}: expected an unpacked {} copy with the recordings {} ({RECORDING_LAYOUT})",
                    not_a_dataset_dir(data_dir),
                    self.dataset_name(),
                    self.ids_text()
                ),
            });
        }
        let mut candidates = vec![data_dir.join("data"), data_dir.to_path_buf()];
        if let Ok(rd) = std::fs::read_dir(data_dir) {
            let mut subs: Vec<PathBuf> = rd
                .filter_map(|e| e.ok())
                .map(|e| e.path().join("data"))
                .filter(|p| p.is_dir())
                .collect();
            subs.sort();
            candidates.extend(subs);
        }
        // Prefer a directory whose recording is of this site's location (a folder holding both
        // an inD and a rounD copy has e.g. `02_tracks.csv` in both); otherwise the first with
        // any of the files (loading then reports the location mismatch).
        let with_files: Vec<&PathBuf> = candidates
            .iter()
            .filter(|c| c.is_dir() && self.has_any_recording(c))
            .collect();
        if let Some(c) = with_files.iter().find(|c| self.location_matches(c)) {
            return Ok((*c).clone());
        }
        if let Some(c) = with_files.first() {
            return Ok((*c).clone());
        }
        let first = self.recordings.first().copied().unwrap_or(0);
        Err(ScenarioError::Dataset {
            path: data_dir.to_path_buf(),
            message: format!(
                "no {} recording of this site found: expected {first:02}_tracks.csv, {first:02}_tracksMeta.csv, {first:02}_recordingMeta.csv (recordings {}) in {RECORDING_LAYOUT}",
                self.dataset_name(),
                self.ids_text()
            ),
        })
    }

    /// The dataset roots to search for maps, given the recording directory (deduplicated).
    fn roots(&self, data_dir: &Path) -> Vec<PathBuf> {
        let mut roots = Vec::new();
        if let Ok(rd) = self.recording_dir(data_dir) {
            if rd.file_name().is_some_and(|n| n == "data") {
                if let Some(p) = rd.parent() {
                    roots.push(p.to_path_buf());
                }
            }
            roots.push(data_dir.to_path_buf());
            roots.push(rd);
        } else {
            roots.push(data_dir.to_path_buf());
        }
        let mut out: Vec<PathBuf> = Vec::new();
        for r in roots {
            if !out.contains(&r) {
                out.push(r);
            }
        }
        out
    }

    /// Finds this site's Lanelet2 map in the user's dataset copy (see the module docs for the
    /// layouts searched). A missing map, or a file name found in several places by the
    /// fallback search, is an error that lists what was expected where.
    pub fn map_path(&self, data_dir: &Path) -> Result<PathBuf, ScenarioError> {
        if !data_dir.is_dir() {
            return Err(ScenarioError::Dataset {
                path: data_dir.to_path_buf(),
                message: format!(
                    "{}: expected an unpacked {} copy with the map {}",
                    not_a_dataset_dir(data_dir),
                    self.dataset_name(),
                    self.map_names_text()
                ),
            });
        }
        let roots = self.roots(data_dir);
        for name in &self.map_files {
            for root in &roots {
                for prefix in MAP_PREFIXES {
                    let p = root.join(prefix).join(name);
                    if p.is_file() {
                        return Ok(p);
                    }
                }
            }
        }
        for name in &self.map_files {
            let Some(file_name) = name.file_name() else {
                continue;
            };
            let mut found = Vec::new();
            for root in &roots {
                find_files_named(root, file_name, MAP_SEARCH_DEPTH, &mut found);
            }
            found.sort();
            found.dedup();
            match found.len() {
                0 => {}
                1 => return Ok(found.remove(0)),
                _ => {
                    return Err(ScenarioError::Dataset {
                        path: data_dir.to_path_buf(),
                        message: format!(
                            "the map name {} matches several files ({}); point --data at the {} dataset folder itself",
                            file_name.to_string_lossy(),
                            found
                                .iter()
                                .map(|p| p.display().to_string())
                                .collect::<Vec<_>>()
                                .join(", "),
                            self.dataset_name()
                        ),
                    })
                }
            }
        }
        Err(ScenarioError::Dataset {
            path: data_dir.to_path_buf(),
            message: format!(
                "the {} Lanelet2 map of location {} was not found: expected one of {} under {} (directly or in maps/, maps/lanelets/, lanelets/)",
                self.dataset_name(),
                self.location_id,
                self.map_names_text(),
                roots
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(" or ")
            ),
        })
    }

    /// The site's map file names, comma-separated.
    pub(crate) fn map_names_text(&self) -> String {
        self.map_files
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Loads recording `id` of this site from the user's dataset copy, checking that `id` is
    /// one of the site's recordings and that the recording's `locationId` is the site's.
    pub fn load_recording(&self, data_dir: &Path, id: u32) -> Result<Recording, crate::Error> {
        if !self.recordings.contains(&id) {
            return Err(ScenarioError::NotARecording {
                id,
                dataset: self.dataset_name().to_string(),
                recordings: self.ids_text(),
            }
            .into());
        }
        let dir = self.recording_dir(data_dir)?;
        let rec = data::read_recording(&dir, id)?;
        if rec.meta.location_id != self.location_id {
            return Err(DataError::Inconsistent {
                path: dir.join(&data::ind::file_names(id)[2]),
                message: format!(
                    "locationId is {}, but the scenario expects location {} (is --data the right dataset?)",
                    rec.meta.location_id, self.location_id
                ),
            }
            .into());
        }
        Ok(rec)
    }
}

/// Collects files named `name` up to `depth` directory levels below `dir` (sorted traversal).
/// Why `data_dir` (not a directory) cannot be the dataset copy, for messages: it is a file
/// (or other non-directory), or it does not exist.
fn not_a_dataset_dir(data_dir: &Path) -> String {
    match std::fs::metadata(data_dir) {
        Ok(_) => "not a directory (the dataset copy is a directory)".into(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => "dataset directory not found".into(),
        Err(e) => format!("dataset directory not readable ({e})"),
    }
}

fn find_files_named(dir: &Path, name: &std::ffi::OsStr, depth: usize, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok()).map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            if depth > 0 {
                find_files_named(&p, name, depth - 1, out);
            }
        } else if p.file_name() == Some(name) {
            out.push(p);
        }
    }
}
