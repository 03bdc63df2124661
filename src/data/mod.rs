//! Trajectories: inD/rounD recordings in and out, one trajectory type for real and synthetic data.

use std::path::PathBuf;

pub mod ind;

pub use ind::{read_recording, write_recording};

/// An error reading or writing trajectory data.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DataError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A row or field is malformed.
    #[error("{path}:{line}: {message}")]
    Row {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// The recording is inconsistent (meta vs tracks).
    #[error("{path}: {message}")]
    Inconsistent {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

use serde::{Deserialize, Serialize};

/// Road-user classes (the union of inD's and rounD's vocabularies).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AgentClass {
    /// `car`
    Car,
    /// `truck_bus` (inD)
    TruckBus,
    /// `van` (rounD)
    Van,
    /// `truck` (rounD)
    Truck,
    /// `bus` (rounD)
    Bus,
    /// `trailer` (rounD)
    Trailer,
    /// `motorcycle` (rounD)
    Motorcycle,
    /// `bicycle`
    Bicycle,
    /// `pedestrian`
    Pedestrian,
}

impl AgentClass {
    /// The name as written in `tracksMeta.csv`.
    pub fn as_str(self) -> &'static str {
        match self {
            AgentClass::Car => "car",
            AgentClass::TruckBus => "truck_bus",
            AgentClass::Van => "van",
            AgentClass::Truck => "truck",
            AgentClass::Bus => "bus",
            AgentClass::Trailer => "trailer",
            AgentClass::Motorcycle => "motorcycle",
            AgentClass::Bicycle => "bicycle",
            AgentClass::Pedestrian => "pedestrian",
        }
    }

    /// Parses a `tracksMeta.csv` class name.
    pub fn parse(s: &str) -> Option<Self> {
        use AgentClass::*;
        [
            Car, TruckBus, Van, Truck, Bus, Trailer, Motorcycle, Bicycle, Pedestrian,
        ]
        .into_iter()
        .find(|c| c.as_str() == s)
    }
}

/// The state of one road user in one frame (inD conventions, local frame, SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AgentState {
    /// Recording-global frame index.
    pub frame: u32,
    /// Bounding-box centre x (m).
    pub x: f64,
    /// Bounding-box centre y (m).
    pub y: f64,
    /// Heading in radians, counter-clockwise from +x, wrapped to (−π, π].
    pub heading: f64,
    /// Velocity x (m/s, local frame).
    pub vx: f64,
    /// Velocity y.
    pub vy: f64,
    /// Acceleration x (m/s², local frame).
    pub ax: f64,
    /// Acceleration y.
    pub ay: f64,
    /// Longitudinal velocity (vehicle frame, signed).
    pub v_lon: f64,
    /// Lateral velocity (vehicle frame, positive to the left).
    pub v_lat: f64,
    /// Longitudinal acceleration (signed).
    pub a_lon: f64,
    /// Lateral acceleration.
    pub a_lat: f64,
}

/// One road user's track: contiguous frames from `initial_frame`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Track {
    /// `trackId`, unique within the recording.
    pub id: u32,
    /// Class.
    pub class: AgentClass,
    /// Width (m); 0 for inD pedestrians and bicycles.
    pub width: f64,
    /// Length (m); 0 for inD pedestrians and bicycles.
    pub length: f64,
    /// First frame.
    pub initial_frame: u32,
    /// States for frames `initial_frame ..= final_frame()`, one per frame.
    pub states: Vec<AgentState>,
}

impl Track {
    /// Last frame.
    pub fn final_frame(&self) -> u32 {
        // The count less one first: a track ending at frame u32::MAX does not overflow.
        self.initial_frame + (self.states.len() as u32 - 1)
    }

    /// The state at a recording-global frame, if the track exists then.
    pub fn at(&self, frame: u32) -> Option<&AgentState> {
        frame
            .checked_sub(self.initial_frame)
            .and_then(|i| self.states.get(i as usize))
    }

    /// GRIT's parked rule: first-to-last displacement below 1 m.
    pub fn is_parked(&self) -> bool {
        match (self.states.first(), self.states.last()) {
            (Some(a), Some(b)) => ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt() < 1.0,
            _ => true,
        }
    }
}

/// `XX_recordingMeta.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordingMeta {
    /// `recordingId`.
    pub id: u32,
    /// `locationId`.
    pub location_id: u32,
    /// `frameRate` (Hz).
    pub frame_rate: f64,
    /// `speedLimit` (m/s).
    pub speed_limit: f64,
    /// `weekday`.
    pub weekday: String,
    /// `startTime` (hour of day).
    pub start_time: f64,
    /// `duration` (s).
    pub duration: f64,
    /// `latLocation`.
    pub lat_location: f64,
    /// `lonLocation`.
    pub lon_location: f64,
    /// `xUtmOrigin`.
    pub x_utm_origin: f64,
    /// `yUtmOrigin`.
    pub y_utm_origin: f64,
    /// `orthoPxToMeter`.
    pub ortho_px_to_meter: f64,
}

/// A recording: meta data and all tracks (real inD/rounD or simulated by SUMO).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Recording {
    /// Recording meta data.
    pub meta: RecordingMeta,
    /// All tracks, ordered by id.
    pub tracks: Vec<Track>,
}

impl RecordingMeta {
    /// GRIT's frame count: `round(frameRate · duration) + 1` recording-global frames
    /// (`core/data_processing.py`), i.e. frames `0 ..= round(frameRate · duration)`; at most
    /// `u32::MAX` (a duration the reader accepts can claim more frames than a u32 counts).
    pub fn num_frames(&self) -> u32 {
        ((self.frame_rate * self.duration).round().max(0.0) as u32).saturating_add(1)
    }
}

impl Recording {
    /// The track with this id (tracks are ordered by id).
    pub fn track(&self, id: u32) -> Option<&Track> {
        self.tracks
            .binary_search_by_key(&id, |t| t.id)
            .ok()
            .map(|i| &self.tracks[i])
    }

    /// The last frame of any track (`None` without tracks).
    pub fn last_frame(&self) -> Option<u32> {
        self.tracks.iter().map(Track::final_frame).max()
    }
}
