//! Datasets: samples × reachable goals with the nine features (one row per (sample, goal)),
//! as the reference's `core/data_processing.py` (reference-grit.md §6), "fixed" mode.
//!
//! Per target track (classes [`DEFAULT_TARGETS`]):
//! 1. **Label** ([`label_track`]): per goal, the first state within the goal's radius (the
//!    scenario's `goal_radius` unless the goal has its own; reference: 1.5 m everywhere, Q6);
//!    true goal = the goal reached last; tracks reaching none are dropped.
//! 2. **Trim** to the states up to **and including** the frame the true goal is reached (Q5
//!    fixed; the reference excludes the goal frame).
//! 3. **Multi-goal prefix** ([`multi_goal_prefix`]): the leading states from which more than
//!    one goal is reachable.
//! 4. **Include** when `len(prefix) > 10` and the true goal is reachable from the first state.
//!    The true goal type is the goal type at t = 0.
//! 5. **Samples** ([`sample_indices`]): `idx = k · ((len(prefix) − 1) / 10)`, k = 0..10,
//!    `fraction_observed = k / 10` (relative to the prefix, as the reference).
//! 6. **Rows**: one per (sample, reachable goal at that sample), features from
//!    [`crate::features`], goal types from the first state; `episode` = the recording id.
//!
//! Other road users (front/oncoming) are all tracks but pedestrians and parked tracks.
//!
//! Datasets are written and read as CSV ([`write_csv`], [`read_csv`]). A CSV used for a
//! scenario is read with [`read_csv_for`], which rejects rows that no dataset of the scenario
//! can hold (a dataset of another scenario): a goal index the scenario does not have, or a
//! goal type other than the only one a goal configures; it names the file, line and value.
//! [`check_rows`] does the same check on rows in memory. A computed goal type that a goal with
//! several configured types does not configure is kept, as in building (reference Q13).

use crate::features::NUM_FEATURES;
use crate::scenario::GoalType;
use serde::{Deserialize, Serialize};

/// One dataset row: a sample (vehicle at a frame) paired with one reachable goal. Column order
/// in CSV: the nine features, then `goal_type, agent_id, possible_goal, true_goal,
/// true_goal_type, frame_id, initial_frame_id, fraction_observed, episode` (as the reference).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The nine features in [`crate::features::FEATURE_NAMES`] order (`in_correct_lane` as 0/1).
    pub features: [f64; NUM_FEATURES],
    /// Goal type of `possible_goal` for this vehicle.
    pub goal_type: GoalType,
    /// Track id of the vehicle.
    pub agent_id: u32,
    /// The goal this row is about.
    pub possible_goal: usize,
    /// The vehicle's true goal.
    pub true_goal: usize,
    /// The true goal's type.
    pub true_goal_type: GoalType,
    /// Frame of the sample.
    pub frame_id: u32,
    /// The vehicle's first frame.
    pub initial_frame_id: u32,
    /// Fraction of the (multi-goal prefix of the) trajectory observed: 0, 0.1, ..., 1.
    pub fraction_observed: f64,
    /// Recording (episode) id.
    pub episode: u32,
}

use crate::data::{AgentClass, AgentState, Recording, Track};
use crate::features::{FeatureExtractor, FrameView, FEATURE_NAMES, IN_CORRECT_LANE};
use crate::goals;
use crate::map::PreparedMap;
use crate::scenario::Scenario;
use crate::util::CsvLineCounter;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Number of samples per trajectory (fraction observed 0, 0.1, ..., 1).
pub const SAMPLES_PER_TRAJECTORY: usize = 11;
/// Minimum multi-goal prefix length: trajectories need `len(prefix) > MIN_PREFIX`.
pub const MIN_PREFIX: usize = 10;

/// Classes whose tracks become dataset rows by default: inD's `car`, `truck_bus` and rounD's
/// `van`, `truck`, `bus` (reference Q14 fixed: the reference keeps `car` and `truck_bus` only,
/// which on rounD keeps only cars).
pub const DEFAULT_TARGETS: [AgentClass; 5] = [
    AgentClass::Car,
    AgentClass::TruckBus,
    AgentClass::Van,
    AgentClass::Truck,
    AgentClass::Bus,
];

/// The CSV header, in the reference's column order.
pub const CSV_COLUMNS: [&str; 18] = [
    "path_to_goal_length",
    "in_correct_lane",
    "speed",
    "acceleration",
    "angle_in_lane",
    "vehicle_in_front_dist",
    "vehicle_in_front_speed",
    "oncoming_vehicle_dist",
    "oncoming_vehicle_speed",
    "goal_type",
    "agent_id",
    "possible_goal",
    "true_goal",
    "true_goal_type",
    "frame_id",
    "initial_frame_id",
    "fraction_observed",
    "episode",
];

/// An error while building, writing or reading a dataset.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DatasetError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A CSV row or header is malformed.
    #[error("{path}:{line}: {message}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// A CSV row that no dataset of the scenario it is used for can hold (typically a dataset
    /// of another scenario): its `possible_goal` or `true_goal` is not a goal of the scenario,
    /// or its `goal_type` or `true_goal_type` is not the only type the scenario configures for
    /// that goal.
    #[error("{path}:{line}: {message}; is this a dataset of another scenario?")]
    Scenario {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// The scenario's name.
        scenario: String,
        /// What is wrong: the column, its value and what the scenario has instead.
        message: String,
    },
    /// A dataset CSV with a header and no rows, where rows are needed ([`require_rows`]).
    #[error("{path}: the file has a header but no rows; {what} needs at least one")]
    NoRows {
        /// The file.
        path: PathBuf,
        /// What needs the rows (e.g. `training`).
        what: String,
    },
    /// The inputs are inconsistent (e.g. a non-finite state value in a recording).
    #[error("{0}")]
    Invalid(String),
    /// A dataset CSV whose provenance file ([`meta_path`]) says it was built for another
    /// scenario.
    #[error("{path} is a dataset of scenario '{built_for}' (says {meta}), not of '{scenario}'")]
    OtherScenario {
        /// The CSV.
        path: PathBuf,
        /// Its provenance file.
        meta: PathBuf,
        /// The scenario it was built for.
        built_for: String,
        /// The scenario it is used for.
        scenario: String,
    },
}

/// The provenance of a dataset CSV, written beside it by [`write_csv_for`] as
/// `<file>.meta.json` ([`meta_path`]): which scenario and recordings it was built from, and
/// the SHA-256 of the CSV it describes, so that a CSV of one scenario is not used for another
/// ([`read_csv_for`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetMeta {
    /// The scenario's name.
    pub scenario: String,
    /// The recordings (ids) the rows come from.
    pub recordings: Vec<u32>,
    /// Number of rows.
    pub rows: usize,
    /// SHA-256 of the CSV's bytes, lower-case hex.
    pub sha256: String,
}

/// The provenance file of a dataset CSV: its name with `.meta.json` appended
/// (`train.csv` → `train.csv.meta.json`).
pub fn meta_path(csv: &Path) -> PathBuf {
    let mut name = csv.file_name().unwrap_or_default().to_os_string();
    name.push(".meta.json");
    csv.with_file_name(name)
}

/// Writes rows as CSV ([`write_csv`]) and, beside it, their provenance ([`DatasetMeta`] at
/// [`meta_path`]); both atomically, the CSV first.
pub fn write_csv_for(
    path: &Path,
    scenario: &Scenario,
    recordings: &[u32],
    rows: &[Row],
) -> Result<(), DatasetError> {
    let mut bytes = Vec::new();
    write_csv_to(&mut bytes, rows).map_err(|source| DatasetError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let io = |e: crate::util::IoError| DatasetError::Io {
        path: e.path,
        source: e.source,
    };
    crate::util::write_bytes_atomic(path, &bytes).map_err(io)?;
    let meta = DatasetMeta {
        scenario: scenario.name.clone(),
        recordings: recordings.to_vec(),
        rows: rows.len(),
        sha256: crate::util::sha256_hex(&bytes),
    };
    let mut text = serde_json::to_string_pretty(&meta).expect("plain data serialises");
    text.push('\n');
    crate::util::write_bytes_atomic(&meta_path(path), text.as_bytes()).map_err(io)
}

/// The provenance of the dataset CSV at `path` when its provenance file exists and describes
/// this very file (same SHA-256); `None` without one. A provenance file of other bytes (the
/// CSV was edited or replaced) is ignored with a warning; one that does not parse is an error
/// naming it.
pub fn read_meta(path: &Path) -> Result<Option<DatasetMeta>, DatasetError> {
    let mp = meta_path(path);
    let text = match std::fs::read_to_string(&mp) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(source) => return Err(DatasetError::Io { path: mp, source }),
    };
    let meta: DatasetMeta = serde_json::from_str(&text).map_err(|e| DatasetError::Csv {
        path: mp.clone(),
        line: e.line() as u64,
        message: format!("not a dataset provenance file: {e}"),
    })?;
    let bytes = std::fs::read(path).map_err(|source| DatasetError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    if crate::util::sha256_hex(&bytes) != meta.sha256 {
        tracing::warn!(
            "{} describes other bytes than {} (edited or replaced since grit dataset wrote it); \
             its scenario '{}' is not checked",
            mp.display(),
            path.display(),
            meta.scenario
        );
        return Ok(None);
    }
    Ok(Some(meta))
}

/// Options of [`build_dataset_with`].
#[derive(Debug, Clone, PartialEq)]
pub struct DatasetOptions {
    /// Classes that become rows (targets).
    pub targets: Vec<AgentClass>,
}

impl Default for DatasetOptions {
    fn default() -> Self {
        DatasetOptions {
            targets: DEFAULT_TARGETS.to_vec(),
        }
    }
}

/// The labelled trajectory of one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Labelled {
    /// The true goal (the last goal reached).
    pub true_goal: usize,
    /// Index (into the track's states) of the frame the true goal was first reached.
    pub goal_index: usize,
    /// Number of states kept after trimming: `goal_index + 1` (the goal frame is included, Q5
    /// fixed; the reference excludes it).
    pub trimmed_len: usize,
}

/// GRIT's goal detector: for each goal, the first state within its radius; the true goal is
/// the goal reached last (ties at one frame: the higher goal index). `None` when no goal is
/// reached.
pub fn label_track(scenario: &Scenario, states: &[AgentState]) -> Option<Labelled> {
    let mut best: Option<(usize, usize)> = None; // (state index, goal)
    for (g, goal) in scenario.goals.iter().enumerate() {
        let r = goal.radius_or(scenario.goal_radius);
        let first = states
            .iter()
            .position(|s| ((s.x - goal.x).powi(2) + (s.y - goal.y).powi(2)).sqrt() <= r);
        if let Some(i) = first {
            if best.is_none_or(|(bi, _)| i >= bi) {
                best = Some((i, g));
            }
        }
    }
    best.map(|(i, g)| Labelled {
        true_goal: g,
        goal_index: i,
        trimmed_len: i + 1,
    })
}

/// Why the rows of the recordings `ids` are no dataset, when they are empty: no trajectory
/// gives a sample (which `grit train` and `grit eval` could not use either). The message counts
/// the vehicle tracks that start on a lane of the map and advises what to do; `None` when there
/// are rows.
pub fn no_samples_problem(
    rows: &[Row],
    ids: &[u32],
    scenario: &Scenario,
    recs: &[Recording],
    pm: &PreparedMap,
) -> Option<String> {
    if !rows.is_empty() {
        return None;
    }
    let which = ids
        .iter()
        .map(|i| format!("{i:02}"))
        .collect::<Vec<_>>()
        .join(",");
    // How many vehicle tracks start on a lane of the map: none means the recordings and the
    // map do not belong together (another site, or a wrong origin).
    let targets = DEFAULT_TARGETS;
    let (mut on_map, mut vehicles) = (0usize, 0usize);
    for t in recs
        .iter()
        .flat_map(|r| &r.tracks)
        .filter(|t| targets.contains(&t.class))
    {
        if let Some(s) = t.states.first() {
            vehicles += 1;
            let p = crate::map::Point::new(s.x, s.y);
            on_map += usize::from(!pm.candidate_lanes(&p, s.heading).is_empty());
        }
    }
    let advice = match scenario.source {
        crate::scenario::Source::Sumo(_) => "simulate longer with --duration, or use other recordings",
        crate::scenario::Source::Real(_) => {
            "use other recordings, or check that they and the map are this site's (the map's origin \
             is the scenario file's)"
        }
    };
    Some(format!(
        "recordings {which} of scenario '{}' give no samples: no vehicle reached a goal after more \
         than 10 frames with several goals reachable; {on_map} of {vehicles} vehicle tracks start \
         on a lane of the map ({advice})",
        scenario.name
    ))
}

/// The multi-goal prefix length: the number of leading states from which more than one goal
/// is reachable.
pub fn multi_goal_prefix(pm: &PreparedMap, states: &[AgentState]) -> usize {
    states
        .iter()
        .position(|s| goals::reachable_count(pm, s.x, s.y, s.heading) <= 1)
        .unwrap_or(states.len())
}

/// The 11 sample indices `k · ((len − 1) / 10)` for a prefix of length `len`.
pub fn sample_indices(len: usize) -> [usize; SAMPLES_PER_TRAJECTORY] {
    let step = len.saturating_sub(1) / 10;
    std::array::from_fn(|k| k * step)
}

/// Builds the dataset of a scenario from recordings with the default options.
pub fn build_dataset(
    scenario: &Scenario,
    pm: &PreparedMap,
    recordings: &[Recording],
) -> Result<Vec<Row>, DatasetError> {
    build_dataset_with(scenario, pm, recordings, &DatasetOptions::default())
}

/// Builds the dataset: for every target track, label, trim, take the multi-goal prefix, keep it
/// when `len(prefix) > 10` and the true goal is reachable at t = 0, take 11 samples and write
/// one [`Row`] per (sample, reachable goal). Parallel over trajectories; rows are in recording
/// order, then track order, then sample, then goal.
pub fn build_dataset_with(
    scenario: &Scenario,
    pm: &PreparedMap,
    recordings: &[Recording],
    opts: &DatasetOptions,
) -> Result<Vec<Row>, DatasetError> {
    if pm.num_goals() != scenario.goals.len() {
        return Err(DatasetError::Invalid(format!(
            "scenario {} has {} goals but the prepared map has {}",
            scenario.name,
            scenario.goals.len(),
            pm.num_goals()
        )));
    }
    for rec in recordings {
        for t in &rec.tracks {
            if let Some(s) = t.states.iter().find(|s| {
                ![s.x, s.y, s.heading, s.v_lon, s.a_lon]
                    .iter()
                    .all(|v| v.is_finite())
            }) {
                return Err(DatasetError::Invalid(format!(
                    "recording {} track {} frame {}: non-finite state value",
                    rec.meta.id, t.id, s.frame
                )));
            }
        }
    }
    let jobs: Vec<(usize, usize)> = recordings
        .iter()
        .enumerate()
        .flat_map(|(ri, r)| {
            r.tracks
                .iter()
                .enumerate()
                .filter(|(_, t)| opts.targets.contains(&t.class) && !t.states.is_empty())
                .map(move |(ti, _)| (ri, ti))
        })
        .collect();
    let per: Vec<Vec<Row>> = jobs
        .par_iter()
        .map(|&(ri, ti)| trajectory_rows(scenario, pm, &recordings[ri], &recordings[ri].tracks[ti]))
        .collect();
    Ok(per.into_iter().flatten().collect())
}

/// The rows of one trajectory (empty when it is not included).
pub fn trajectory_rows(scenario: &Scenario, pm: &PreparedMap, rec: &Recording, track: &Track) -> Vec<Row> {
    let Some(lab) = label_track(scenario, &track.states) else {
        return Vec::new();
    };
    let traj = &track.states[..lab.trimmed_len];
    let first = &traj[0];
    let prefix = multi_goal_prefix(pm, traj);
    if prefix <= MIN_PREFIX {
        return Vec::new();
    }
    let goals0 = goals::reachable_goals(pm, first, first);
    let Some(true0) = goals0.iter().find(|g| g.goal == lab.true_goal) else {
        return Vec::new();
    };
    let true_goal_type = true0.goal_type;
    let fx = FeatureExtractor::new(pm);
    let mut rows = Vec::new();
    for (k, idx) in sample_indices(prefix).into_iter().enumerate() {
        let st = &traj[idx];
        let frame = FrameView::from_recording(pm, rec, st.frame);
        for gf in fx.features_all(track.id, st, first, &frame) {
            rows.push(Row {
                features: gf.features,
                goal_type: gf.goal.goal_type,
                agent_id: track.id,
                possible_goal: gf.goal.goal,
                true_goal: lab.true_goal,
                true_goal_type,
                frame_id: st.frame,
                initial_frame_id: track.initial_frame,
                fraction_observed: k as f64 / 10.0,
                episode: rec.meta.id,
            });
        }
    }
    rows
}

/// Writes rows as CSV (header [`CSV_COLUMNS`]; `in_correct_lane` as `True`/`False` like the
/// reference's pandas output; floats in Rust's shortest round-trip form), atomically.
pub fn write_csv(path: &Path, rows: &[Row]) -> Result<(), DatasetError> {
    crate::util::write_atomic(path, |w| write_csv_to(w, rows)).map_err(|e| DatasetError::Io {
        path: e.path,
        source: e.source,
    })
}

/// Writes rows as CSV to a writer.
pub fn write_csv_to(w: &mut dyn std::io::Write, rows: &[Row]) -> std::io::Result<()> {
    writeln!(w, "{}", CSV_COLUMNS.join(","))?;
    for r in rows {
        for (i, v) in r.features.iter().enumerate() {
            if i == IN_CORRECT_LANE {
                write!(w, "{},", if *v > 0.5 { "True" } else { "False" })?;
            } else {
                write!(w, "{v},")?;
            }
        }
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{}",
            r.goal_type,
            r.agent_id,
            r.possible_goal,
            r.true_goal,
            r.true_goal_type,
            r.frame_id,
            r.initial_frame_id,
            r.fraction_observed,
            r.episode
        )?;
    }
    Ok(())
}

/// What is wrong with a row for `scenario`, or `None` when a dataset of the scenario can hold
/// it: a `possible_goal` or `true_goal` that is not a goal of the scenario, or a goal type
/// other than the only one a goal configures (such a goal always gets that type,
/// [`goals::goal_type`]). A goal with several configured types may get a computed type it does
/// not configure (kept, as the reference does: it has no prior, [`unconfigured_type`]).
fn row_mismatch(scenario: &Scenario, row: &Row) -> Option<String> {
    let n = scenario.goals.len();
    let pairs = [
        ("possible_goal", row.possible_goal, "goal_type", row.goal_type),
        ("true_goal", row.true_goal, "true_goal_type", row.true_goal_type),
    ];
    for (goal_col, g, type_col, t) in pairs {
        let Some(goal) = scenario.goals.get(g) else {
            let has = match n {
                0 => "it has no goals".to_string(),
                1 => "its only goal is 0".to_string(),
                _ => format!("its goals are 0 to {}", n - 1),
            };
            return Some(format!(
                "column {goal_col}: {g} is not a goal of scenario '{}' ({has})",
                scenario.name
            ));
        };
        if let [only] = goal.types[..] {
            if t != only {
                return Some(format!(
                    "column {type_col}: {t} is not the goal type of goal {g} ({}) in scenario \
                     '{}' (its only type is {only})",
                    goal.name, scenario.name
                ));
            }
        }
    }
    None
}

/// Whether a row's `goal_type` or `true_goal_type` is one the scenario does not configure for
/// the goal (possible in a dataset of the scenario; such a pair has no prior and no tree).
fn unconfigured_type(scenario: &Scenario, row: &Row) -> bool {
    let configured =
        |g: usize, t: GoalType| scenario.goals.get(g).is_some_and(|goal| goal.types.contains(&t));
    !configured(row.possible_goal, row.goal_type) || !configured(row.true_goal, row.true_goal_type)
}

/// Checks that every row can come from a dataset of `scenario` (goal indices below the number
/// of goals; a goal that configures one type has that type); `what` names the rows in the
/// error (e.g. `training`), with the row's 0-based index, episode, agent and frame. For rows
/// read from a CSV, [`read_csv_for`] gives the file and line instead.
pub fn check_rows(scenario: &Scenario, rows: &[Row], what: &str) -> Result<(), DatasetError> {
    for (i, r) in rows.iter().enumerate() {
        if let Some(m) = row_mismatch(scenario, r) {
            return Err(DatasetError::Invalid(format!(
                "{what} row {i} (episode {}, agent {}, frame {}): {m}",
                r.episode, r.agent_id, r.frame_id
            )));
        }
    }
    Ok(())
}

/// Reads a dataset CSV written by [`write_csv`] (or the reference, with the same columns;
/// `in_correct_lane` may be `True`/`False`/`1`/`0`, goal types snake_case or hyphenated; LF or
/// CRLF line endings). Values no dataset can hold are errors naming the file, line, column
/// and value ([`DatasetError::Csv`]): a number that is not finite (`NaN`, `inf`, `1e999`), a
/// feature beyond the float32 range the trees are trained in, an `angle_in_lane` outside
/// [−π, π], a `vehicle_in_front_dist` that is not positive, an `oncoming_vehicle_dist` above
/// [`crate::features::DEFAULT_DIST`] (its value when there is none), a `fraction_observed`
/// outside [0, 1], a `frame_id` before the `initial_frame_id`. Other features are unbounded
/// (path lengths are negative past the goal, speeds negative when reversing).
/// The rows are not checked against a scenario; [`read_csv_for`] does that.
pub fn read_csv(path: &Path) -> Result<Vec<Row>, DatasetError> {
    read_csv_from(open_csv(path)?, path)
}

/// Reads a dataset CSV for `scenario` ([`read_csv`]) and rejects the first row that cannot
/// come from a dataset of the scenario ([`DatasetError::Scenario`], naming the file, the line,
/// the column and its value, see [`check_rows`]): a `possible_goal` or `true_goal` that is not
/// a goal of the scenario, or a `goal_type` / `true_goal_type` other than the only type a goal
/// configures. Rows with a computed type their goal does not configure are kept (as in
/// [`build_dataset`]) and counted in a warning naming the first one's line. A CSV with a
/// provenance file ([`read_meta`]) of another scenario is refused before any row is read
/// ([`DatasetError::OtherScenario`]).
pub fn read_csv_for(path: &Path, scenario: &Scenario) -> Result<Vec<Row>, DatasetError> {
    match read_meta(path)? {
        Some(meta) if meta.scenario != scenario.name => {
            return Err(DatasetError::OtherScenario {
                path: path.to_path_buf(),
                meta: meta_path(path),
                built_for: meta.scenario,
                scenario: scenario.name.clone(),
            });
        }
        Some(_) => {}
        // A copied CSV without its provenance file, or one of another tool: only the goal
        // columns can be checked, and another scenario's rows whose goals fit would pass.
        None if meta_path(path).exists() => {}
        None => tracing::warn!(
            "{} has no provenance file ({}), so its scenario is not checked: only that its goals \
             and goal types fit scenario '{}'",
            path.display(),
            meta_path(path).display(),
            scenario.name
        ),
    }
    read_csv_for_from(open_csv(path)?, path, scenario)
}

/// [`read_csv_for`] from a reader; `path` names it in errors.
pub fn read_csv_for_from(
    r: impl std::io::Read,
    path: &Path,
    scenario: &Scenario,
) -> Result<Vec<Row>, DatasetError> {
    let rows = read_rows(r, path)?;
    if let Some((line, m)) = rows
        .iter()
        .find_map(|(line, row)| row_mismatch(scenario, row).map(|m| (*line, m)))
    {
        return Err(DatasetError::Scenario {
            path: path.to_path_buf(),
            line,
            scenario: scenario.name.clone(),
            message: m,
        });
    }
    let mut unconfigured = rows.iter().filter(|(_, row)| unconfigured_type(scenario, row));
    if let Some((first, _)) = unconfigured.next() {
        let which = match unconfigured.count() {
            0 => format!("line {first} has"),
            more => format!("{} rows (the first on line {first}) have", more + 1),
        };
        tracing::warn!(
            "{}: {which} a goal type that scenario '{}' does not configure for the goal (kept, \
             as by `grit dataset`: such a goal has no prior and gets probability 0)",
            path.display(),
            scenario.name
        );
    }
    Ok(rows.into_iter().map(|(_, row)| row).collect())
}

/// Checks that a dataset read from `path` has rows: a header-only file is
/// [`DatasetError::NoRows`], naming the file and `what` needs the rows (e.g. `training`).
pub fn require_rows(path: &Path, rows: &[Row], what: &str) -> Result<(), DatasetError> {
    if rows.is_empty() {
        return Err(DatasetError::NoRows {
            path: path.to_path_buf(),
            what: what.to_string(),
        });
    }
    Ok(())
}

/// Why `v` (read as `text`) cannot be a value of CSV column `i` in a dataset (see
/// [`read_csv`]), or `None`.
fn value_problem(i: usize, v: f64, text: &str) -> Option<String> {
    use std::f64::consts::PI;
    if !v.is_finite() {
        return Some(format!("{text} is not a finite number"));
    }
    if i < NUM_FEATURES && (v as f32).is_infinite() {
        return Some(format!(
            "{v:e} is out of range (beyond ±{:e}, the float32 range the trees are trained in)",
            f32::MAX
        ));
    }
    match CSV_COLUMNS[i] {
        "angle_in_lane" if !(-PI..=PI).contains(&v) => Some(format!("{v} is not an angle in [-π, π]")),
        "vehicle_in_front_dist" if v <= 0.0 => Some(format!(
            "{v} is not positive (the vehicle in front is ahead; {} when there is none)",
            crate::features::DEFAULT_DIST
        )),
        "oncoming_vehicle_dist" if v > crate::features::DEFAULT_DIST => Some(format!(
            "{v} is more than {} (the distance when there is no oncoming vehicle)",
            crate::features::DEFAULT_DIST
        )),
        "fraction_observed" if !(0.0..=1.0).contains(&v) => Some(format!("{v} is not in [0, 1]")),
        _ => None,
    }
}

fn open_csv(path: &Path) -> Result<std::fs::File, DatasetError> {
    std::fs::File::open(path).map_err(|e| DatasetError::Io {
        path: path.to_path_buf(),
        source: e,
    })
}

/// Reads a dataset CSV from a reader; `path` names it in errors.
pub fn read_csv_from(r: impl std::io::Read, path: &Path) -> Result<Vec<Row>, DatasetError> {
    Ok(read_rows(r, path)?.into_iter().map(|(_, row)| row).collect())
}

/// The rows of a dataset CSV with the 1-based line each starts on.
fn read_rows(mut r: impl std::io::Read, path: &Path) -> Result<Vec<(u64, Row)>, DatasetError> {
    let err = |line: u64, message: String| DatasetError::Csv {
        path: path.to_path_buf(),
        line,
        message,
    };
    // The whole file: lines are counted from byte offsets ([`CsvLineCounter`]; the `csv`
    // crate's own count is one short in CRLF files).
    let mut bytes = Vec::new();
    r.read_to_end(&mut bytes).map_err(|e| DatasetError::Io {
        path: path.to_path_buf(),
        source: e,
    })?;
    let line_of = |lines: &mut CsvLineCounter, p: Option<&csv::Position>| {
        p.map_or(0, |p| lines.line_at(&bytes, p.byte() as usize))
    };
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(err(
            1,
            "empty file: expected the dataset header line (as `grit dataset` writes)".to_string(),
        ));
    }
    let mut lines = CsvLineCounter::new();
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(bytes.as_slice());
    let headers = rd.headers().map_err(|e| err(1, e.to_string()))?.clone();
    let got: Vec<&str> = headers.iter().collect();
    if got != CSV_COLUMNS {
        return Err(err(
            1,
            format!("unexpected header {got:?}; expected {CSV_COLUMNS:?}"),
        ));
    }
    // A value in a message: a NUL, a byte order mark or another character that does not
    // print is shown escaped (`\0`, `\u{feff}`), else `'\u{feff}1.5'` reads `'1.5'`.
    let shown = crate::util::escape_unprintable;
    let mut rows = Vec::new();
    for rec in rd.records() {
        let rec = rec.map_err(|e| err(line_of(&mut CsvLineCounter::new(), e.position()), e.to_string()))?;
        let line = line_of(&mut lines, rec.position());
        let field = |i: usize| rec.get(i).unwrap_or("");
        let num = |i: usize| -> Result<f64, DatasetError> {
            let s = field(i);
            let v: f64 = s.trim().parse().map_err(|_| {
                err(
                    line,
                    format!("column {}: not a number: '{}'", CSV_COLUMNS[i], shown(s)),
                )
            })?;
            if v.is_nan() {
                return Err(err(line, format!("column {}: NaN", CSV_COLUMNS[i])));
            }
            if let Some(m) = value_problem(i, v, s.trim()) {
                return Err(err(line, format!("column {}: {m}", CSV_COLUMNS[i])));
            }
            Ok(v)
        };
        let int = |i: usize| -> Result<u64, DatasetError> {
            let s = field(i);
            s.trim().parse().map_err(|_| {
                err(
                    line,
                    format!("column {}: not an integer: '{}'", CSV_COLUMNS[i], shown(s)),
                )
            })
        };
        let gt = |i: usize| -> Result<crate::scenario::GoalType, DatasetError> {
            field(i)
                .trim()
                .parse()
                .map_err(|e: String| err(line, format!("column {}: {}", CSV_COLUMNS[i], shown(&e))))
        };
        let mut features = [0.0; crate::features::NUM_FEATURES];
        for (i, f) in features.iter_mut().enumerate() {
            *f = if i == IN_CORRECT_LANE {
                match field(i).trim() {
                    "True" | "true" | "1" | "1.0" => 1.0,
                    "False" | "false" | "0" | "0.0" => 0.0,
                    s => {
                        return Err(err(
                            line,
                            format!("column {}: not a boolean: '{}'", FEATURE_NAMES[i], shown(s)),
                        ))
                    }
                }
            } else {
                num(i)?
            };
        }
        let u32_of = |i: usize| -> Result<u32, DatasetError> {
            let v = int(i)?;
            u32::try_from(v).map_err(|_| err(line, format!("column {}: out of range", CSV_COLUMNS[i])))
        };
        let row = Row {
            features,
            goal_type: gt(9)?,
            agent_id: u32_of(10)?,
            possible_goal: int(11)? as usize,
            true_goal: int(12)? as usize,
            true_goal_type: gt(13)?,
            frame_id: u32_of(14)?,
            initial_frame_id: u32_of(15)?,
            fraction_observed: num(16)?,
            episode: u32_of(17)?,
        };
        if row.frame_id < row.initial_frame_id {
            return Err(err(
                line,
                format!(
                    "column frame_id: {} is before initial_frame_id {}",
                    row.frame_id, row.initial_frame_id
                ),
            ));
        }
        rows.push((line, row));
    }
    Ok(rows)
}
