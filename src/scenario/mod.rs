//! Scenario files: a junction's goals, allowed goal types, recording split, and where its map
//! and traffic come from (a SUMO scenario in `sumo_nets/`, or a real inD/rounD site).

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// GRIT's goal types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GoalType {
    /// |heading change| < π/8.
    StraightOn,
    /// −3π/4 < a ≤ −π/8 (a = start heading − goal-lane heading).
    TurnLeft,
    /// π/8 ≤ a < 3π/4.
    TurnRight,
    /// Otherwise.
    UTurn,
}

impl GoalType {
    /// All goal types in a fixed order.
    pub const ALL: [GoalType; 4] = [
        GoalType::StraightOn,
        GoalType::TurnLeft,
        GoalType::TurnRight,
        GoalType::UTurn,
    ];

    /// The snake_case name used in files (`straight_on`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            GoalType::StraightOn => "straight_on",
            GoalType::TurnLeft => "turn_left",
            GoalType::TurnRight => "turn_right",
            GoalType::UTurn => "u_turn",
        }
    }
}

impl std::fmt::Display for GoalType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for GoalType {
    // `Err = String`: a parse message that clap shows as-is and library callers wrap.
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        GoalType::ALL
            .into_iter()
            .find(|t| t.as_str() == s || t.as_str().replace('_', "-") == s)
            .ok_or_else(|| {
                format!("unknown goal type '{s}' (expected straight_on, turn_left, turn_right or u_turn)")
            })
    }
}

/// A goal: a point on an exit with a radius, and the goal types allowed for it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Goal {
    /// Display name, e.g. `G0`.
    pub name: String,
    /// Goal point in the map's local frame (metres).
    pub x: f64,
    /// Goal point y.
    pub y: f64,
    /// Radius within which the goal counts as reached (metres); scenario default if absent.
    #[serde(default)]
    pub radius: Option<f64>,
    /// The goal types allowed for this goal.
    pub types: Vec<GoalType>,
}

/// An error in a scenario file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file does not parse.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// The file parses but is inconsistent.
    #[error("{path}: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The user's dataset copy lacks what a real site needs (recordings or map).
    #[error("{path}: {message}")]
    Dataset {
        /// The dataset directory given (`--data DIR`).
        path: PathBuf,
        /// What is expected where.
        message: String,
    },
    /// A recording id that is not one of a real site's recordings.
    #[error("recording {id:02} is not a recording of this {dataset} site (recordings {recordings})")]
    NotARecording {
        /// The id asked for.
        id: u32,
        /// The dataset's name (inD, rounD).
        dataset: String,
        /// The site's recording ids.
        recordings: String,
    },
    /// The data directory with the scenarios and models could not be found or written
    /// ([`crate::embedded::data_dir`]).
    #[error(transparent)]
    DataDir(#[from] crate::embedded::EmbeddedError),
    /// A named scenario does not exist.
    #[error("unknown scenario '{name}' (known: {known})")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The known names.
        known: String,
    },
    /// A rate in vehicles per hour is not finite or not in 0 ..=
    /// [`synthetic::MAX_VEHS_PER_HOUR`] ([`synthetic::check_vehs_per_hour`]).
    #[error(
        "{} vehicles per hour is outside [0, {max}]",
        crate::util::compact_num(*.0),
        max = synthetic::MAX_VEHS_PER_HOUR
    )]
    VehsPerHour(f64),
    /// A traffic setting is not finite or outside its range ([`synthetic::check_setting`]).
    #[error("{name} {} is outside [{min}, {max}]", crate::util::compact_num(*value))]
    SettingRange {
        /// The setting (`density`, `sigma`, `speed_dev`).
        name: String,
        /// The value given.
        value: f64,
        /// The least value accepted ([`synthetic::setting_range`]).
        min: f64,
        /// The greatest value accepted.
        max: f64,
    },
    /// A traffic setting that is not one of `density`, `sigma`, `speed_dev`
    /// ([`synthetic::check_setting`]).
    #[error("unknown setting {0:?}")]
    UnknownSetting(String),
    /// A density of 0: a run without traffic ([`synthetic::check_setting`]).
    #[error("density must be > 0, got 0 (a run without traffic)")]
    ZeroDensity,
    /// Every entry arm's rate is 0 (`per_arm`, or the scenario's own `vehs_per_hour`): a run
    /// without traffic ([`synthetic::validate_demand`]).
    #[error("every arm's rate is 0 veh/h ({arms}): a run without traffic; give one arm a rate above 0")]
    NoTraffic {
        /// The entry arms, comma-separated.
        arms: String,
    },
    /// A duration that is not a whole number of simulation steps
    /// ([`synthetic::check_whole_steps`]): a recording has one frame per step, so its
    /// duration would not be what was simulated.
    #[error(
        "duration {duration} s is not a whole number of {step_length} s steps (a recording has \
         one frame per step): use {}",
        synthetic::whole_steps_hint(*duration, *step_length)
    )]
    NotWholeSteps {
        /// The duration given (s).
        duration: f64,
        /// The step length (s).
        step_length: f64,
    },
}

pub mod real;
pub mod synthetic;

/// Default goal radius (metres) when neither the goal nor the scenario gives one (GRIT: 1.5 m).
pub const DEFAULT_GOAL_RADIUS: f64 = 1.5;

/// Which recordings (synthetic: seeds; real: recording ids) are train, valid and test.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Split {
    /// Training recordings.
    pub train: Vec<u32>,
    /// Validation recordings (hyper-parameter selection).
    pub valid: Vec<u32>,
    /// Test recordings.
    pub test: Vec<u32>,
}

/// Where a scenario's map and recordings come from: the `[source]` table, whose `kind` key
/// (`sumo` or `real`) says which.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Source {
    /// A SUMO scenario in `sumo_nets/<name>/`: recordings are simulated, one per seed.
    Sumo(synthetic::SumoSource),
    /// A real inD/rounD site: recordings come from the user's dataset copy (`--data DIR`).
    Real(real::RealSource),
}

/// The `kind` of a [`Source`].
#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum SourceKind {
    Sumo,
    Real,
}

// By hand rather than serde's internally tagged enum, which buffers the table and so loses
// the positions of its keys: an unknown key in `[source]` was reported at the table's header.
// When `kind` is the table's first key (as in every scenario file here) the rest of the
// table is read straight into the variant, so that errors point at the key; otherwise the
// table is buffered first, as serde would, and its errors name the key instead.
impl<'de> Deserialize<'de> for Source {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Source;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a source table with a `kind` (sumo or real)")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Source, A::Error> {
                use serde::de::value::MapAccessDeserializer;
                use serde::de::Error as _;
                let first: Option<String> = map.next_key()?;
                if first.as_deref() == Some("kind") {
                    let kind: SourceKind = map.next_value()?;
                    let rest = MapAccessDeserializer::new(map);
                    return Ok(match kind {
                        SourceKind::Sumo => Source::Sumo(synthetic::SumoSource::deserialize(rest)?),
                        SourceKind::Real => Source::Real(real::RealSource::deserialize(rest)?),
                    });
                }
                // `kind` later in the table (or missing): buffered as serde's own values
                // (TOML's `nan` stays a number, JSON's null an unset option); an error is then
                // at the table's header and names the key.
                let mut table = std::collections::BTreeMap::new();
                let mut key = first;
                while let Some(k) = key {
                    let v: serde_value::Value = map.next_value()?;
                    table.insert(serde_value::Value::String(k), v);
                    key = map.next_key()?;
                }
                let kind = table
                    .remove(&serde_value::Value::String("kind".into()))
                    .ok_or_else(|| A::Error::missing_field("kind"))?;
                let kind = SourceKind::deserialize(kind).map_err(A::Error::custom)?;
                let rest = serde_value::Value::Map(table);
                let keyed = |e: serde_path_to_error::Error<serde_value::DeserializerError>| {
                    // Named from the file's top, as validation names keys (`source.sim.…`).
                    let path = match e.path().to_string() {
                        p if p == "." => "source".to_string(),
                        p => format!("source.{p}"),
                    };
                    // serde's wording, as the unbuffered table's errors have it.
                    let inner: serde::de::value::Error = e.into_inner().into_error();
                    A::Error::custom(format_args!("key `{path}`: {inner}"))
                };
                Ok(match kind {
                    SourceKind::Sumo => Source::Sumo(serde_path_to_error::deserialize(rest).map_err(keyed)?),
                    SourceKind::Real => Source::Real(serde_path_to_error::deserialize(rest).map_err(keyed)?),
                })
            }
        }
        d.deserialize_map(V)
    }
}

/// A scenario's training grid (`[training]`): each list, when given, replaces the default
/// grid's values of that hyper-parameter.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Training {
    /// Laplace α values (each positive and finite, each once).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alphas: Option<Vec<f64>>,
    /// ccp_alpha values (each non-negative and finite, each once).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ccp_alphas: Option<Vec<f64>>,
}

/// A scenario: goals, goal types, split, and the source of map and recordings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name (`t_junction`, `heckstrasse`, ...).
    pub name: String,
    /// One line for people.
    #[serde(default)]
    pub description: String,
    /// Goal radius used when a goal has none (metres).
    #[serde(default = "default_goal_radius")]
    pub goal_radius: f64,
    /// The goals, in index order (G0, G1, ...).
    pub goals: Vec<Goal>,
    /// The recording split.
    pub split: Split,
    /// Map and recordings.
    pub source: Source,
    /// The grid `grit train` searches when no `--alphas` / `--ccp-alphas` are given
    /// (`[training]`; absent: the default grid). The real sites give the reference's fixed
    /// values (α = 1 and their `dt_config` ccp_alpha), so that a model trained on them is the
    /// reference's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub training: Option<Training>,
    /// The directory the scenario file was read from (relative paths resolve against it).
    #[serde(skip)]
    pub dir: PathBuf,
}

fn default_goal_radius() -> f64 {
    DEFAULT_GOAL_RADIUS
}

impl Goal {
    /// This goal's radius, falling back to the scenario's.
    pub fn radius_or(&self, default: f64) -> f64 {
        self.radius.unwrap_or(default)
    }
}

/// Where [`Scenario::by_name`] looks, relative to a repository root: `sumo_nets/<name>/` holding
/// this file (SUMO scenarios)...
pub const SUMO_SCENARIO_FILE: &str = "scenario.toml";
/// ... then `scenarios/<name>.toml` (real inD/rounD sites).
pub const REAL_SCENARIO_DIR: &str = "scenarios";
/// The directory of SUMO scenarios under the repository root.
pub const SUMO_NETS_DIR: &str = "sumo_nets";

/// Whether `name` is a valid scenario name: non-empty, ASCII letters, digits, `_` and `-` only
/// (scenario names become parts of file names: `scenarios/<name>.toml`, `models/<name>.json`,
/// `out/recordings/<name>`).
pub fn is_valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

fn invalid_name_message(name: &str) -> String {
    format!(
        "name '{name}' is not a valid scenario name (ASCII letters, digits, '_' and '-'; \
         it becomes part of file names)"
    )
}

impl Scenario {
    /// Reads a scenario file (TOML; `.json` files as JSON) and sets [`Scenario::dir`] to its
    /// directory. Checks only the `name` ([`is_valid_name`], since file names are built from
    /// it); the rest is [`Scenario::validate`]'s.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        let is_json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let mut sc: Scenario = if is_json {
            let sc = serde_json::from_str(&text).map_err(|e| ScenarioError::Parse {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
            // serde_json would keep the last of a key given twice; TOML refuses it.
            if let Some(d) = crate::util::json_duplicate_key(&text) {
                return Err(ScenarioError::Parse {
                    path: path.to_path_buf(),
                    message: format!(
                        "{}: given twice in one object (line {}, column {})",
                        d.path, d.line, d.column
                    ),
                });
            }
            sc
        } else {
            toml::from_str(&text).map_err(|e| ScenarioError::Parse {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?
        };
        if !is_valid_name(&sc.name) {
            return Err(ScenarioError::Invalid {
                path: path.to_path_buf(),
                message: invalid_name_message(&sc.name),
            });
        }
        sc.dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        Ok(sc)
    }

    /// Reads and validates a scenario file; errors name the file.
    pub fn load_validated(path: &Path) -> Result<Scenario, ScenarioError> {
        let sc = Scenario::load(path)?;
        sc.validate().map_err(|e| match e {
            ScenarioError::Invalid { message, .. } => ScenarioError::Invalid {
                path: path.to_path_buf(),
                message,
            },
            other => other,
        })?;
        Ok(sc)
    }

    /// Checks the scenario's consistency: a valid name ([`is_valid_name`]); at least two goals with unique names, finite
    /// points, a non-empty list of distinct goal types and a positive radius; a positive
    /// default radius; a split with non-empty train and test parts and no recording in two
    /// parts or twice in one; for real sites a known dataset (`ind`/`round`), distinct
    /// recording ids that contain every split id, at least one relative map file name without
    /// `..`, and an origin with a valid latitude/longitude; for SUMO scenarios a net file that
    /// exists relative to [`Scenario::dir`], valid arms ([`synthetic::validate_arms`]), default
    /// demand ([`synthetic::validate_demand`]) and `[source.sim]` settings
    /// ([`synthetic::validate_sim`]). Whether the goals lie on the net's lanes is the map's to
    /// say (the scenario module does not read maps): recording runs, evaluation and
    /// co-simulation check it before they start. Errors are [`ScenarioError::Invalid`] naming
    /// [`Scenario::dir`] (use [`Scenario::load_validated`] for the file's name).
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let bad = |message: String| ScenarioError::Invalid {
            path: self.dir.clone(),
            message: format!("scenario '{}': {message}", self.name),
        };
        if !is_valid_name(&self.name) {
            return Err(ScenarioError::Invalid {
                path: self.dir.clone(),
                message: invalid_name_message(&self.name),
            });
        }
        if !(self.goal_radius.is_finite() && self.goal_radius > 0.0) {
            return Err(bad(format!(
                "goal_radius must be positive, got {}",
                crate::util::compact_num(self.goal_radius)
            )));
        }
        if self.goals.len() < 2 {
            return Err(bad(format!("needs at least two goals, has {}", self.goals.len())));
        }
        for (i, g) in self.goals.iter().enumerate() {
            if g.name.trim().is_empty() {
                return Err(bad(format!("goal {i} has an empty name")));
            }
            if let Some(j) = self.goals[..i].iter().position(|h| h.name == g.name) {
                return Err(bad(format!("goals {j} and {i} share the name '{}'", g.name)));
            }
            if !(g.x.is_finite() && g.y.is_finite()) {
                return Err(bad(format!("goal {} has a non-finite point", g.name)));
            }
            if g.types.is_empty() {
                return Err(bad(format!("goal {} allows no goal type", g.name)));
            }
            for (k, t) in g.types.iter().enumerate() {
                if g.types[..k].contains(t) {
                    return Err(bad(format!("goal {} lists goal type {t} twice", g.name)));
                }
            }
            if let Some(r) = g.radius {
                if !(r.is_finite() && r > 0.0) {
                    return Err(bad(format!(
                        "goal {} radius must be positive, got {}",
                        g.name,
                        crate::util::compact_num(r)
                    )));
                }
            }
        }
        if let Some(t) = &self.training {
            let lists = [("alphas", &t.alphas, false), ("ccp_alphas", &t.ccp_alphas, true)];
            for (key, values, zero_ok) in lists {
                let Some(v) = values else { continue };
                if v.is_empty() {
                    return Err(bad(format!(
                        "training.{key} is empty (leave it out for the default grid)"
                    )));
                }
                for (i, &x) in v.iter().enumerate() {
                    if !(x.is_finite() && (x > 0.0 || (zero_ok && x == 0.0))) {
                        let want = if zero_ok { "non-negative" } else { "positive" };
                        return Err(bad(format!("training.{key}: {x} is not {want} and finite")));
                    }
                    if v[..i].contains(&x) {
                        return Err(bad(format!("training.{key}: {x} is listed twice")));
                    }
                }
            }
        }
        let sp = &self.split;
        if sp.train.is_empty() {
            return Err(bad("split.train is empty".into()));
        }
        if sp.test.is_empty() {
            return Err(bad("split.test is empty".into()));
        }
        let parts = [("train", &sp.train), ("valid", &sp.valid), ("test", &sp.test)];
        let mut seen: std::collections::BTreeMap<u32, &str> = Default::default();
        for (part, ids) in parts {
            for &id in ids.iter() {
                if let Some(prev) = seen.insert(id, part) {
                    return Err(bad(format!(
                        "recording {id} is listed in split.{prev} and split.{part}"
                    )));
                }
            }
        }
        if let Source::Sumo(_) = &self.source {
            // A SUMO scenario's recordings are simulated with their id as the seed.
            if let Some((&id, part)) = seen
                .iter()
                .find(|(&id, _)| crate::sumo::check_seed(u64::from(id)).is_err())
            {
                return Err(bad(format!(
                    "split.{part} seed {id} is too large: SUMO takes seeds up to {}",
                    crate::sumo::MAX_SEED
                )));
            }
        }
        match &self.source {
            Source::Real(r) => {
                if r.kind().is_none() {
                    return Err(bad(format!(
                        "source.dataset '{}' is not 'ind' or 'round'",
                        r.dataset
                    )));
                }
                if r.recordings.is_empty() {
                    return Err(bad("source.recordings is empty".into()));
                }
                for (k, id) in r.recordings.iter().enumerate() {
                    if r.recordings[..k].contains(id) {
                        return Err(bad(format!("source.recordings lists {id} twice")));
                    }
                }
                for (&id, part) in &seen {
                    if !r.recordings.contains(&id) {
                        return Err(bad(format!(
                            "split.{part} recording {id} is not in source.recordings"
                        )));
                    }
                }
                if r.map_files.is_empty() {
                    return Err(bad("source.map_files is empty".into()));
                }
                for m in &r.map_files {
                    if m.as_os_str().is_empty()
                        || m.is_absolute()
                        || m.components()
                            .any(|c| matches!(c, std::path::Component::ParentDir))
                    {
                        return Err(bad(format!(
                            "source.map_files entry '{}' must be a relative path inside the dataset",
                            m.display()
                        )));
                    }
                }
                let o = r.origin;
                if !(o.lat.is_finite() && o.lon.is_finite()) || o.lat.abs() > 90.0 || o.lon.abs() > 180.0 {
                    return Err(bad(format!(
                        "source.origin ({}, {}) is not a valid latitude/longitude",
                        o.lat, o.lon
                    )));
                }
            }
            Source::Sumo(s) => {
                if s.net.as_os_str().is_empty() {
                    return Err(bad("source.net is empty".into()));
                }
                let net = self.dir.join(&s.net);
                if !net.is_file() {
                    return Err(bad(format!("network file {} not found", net.display())));
                }
                synthetic::validate_arms(self)?;
                synthetic::validate_demand(self, &s.demand)?;
                synthetic::validate_sim(self)?;
            }
        }
        Ok(())
    }

    /// This goal's radius (the goal's own, else the scenario's `goal_radius`).
    pub fn radius_of(&self, goal: usize) -> Option<f64> {
        self.goals.get(goal).map(|g| g.radius_or(self.goal_radius))
    }

    /// The real-site source, if this is a real inD/rounD site.
    pub fn real(&self) -> Option<&real::RealSource> {
        match &self.source {
            Source::Real(r) => Some(r),
            Source::Sumo(_) => None,
        }
    }

    /// Finds, loads and validates the scenario `name` of the data directory
    /// ([`crate::embedded::data_dir`]: the repository when run from it):
    /// `sumo_nets/<name>/scenario.toml`, then `scenarios/<name>.toml`.
    pub fn by_name(name: &str) -> Result<Scenario, ScenarioError> {
        Scenario::by_name_in(crate::embedded::data_dir()?, name)
    }

    /// [`Scenario::by_name`] under another repository root. The file's `name` must equal `name`.
    pub fn by_name_in(root: &Path, name: &str) -> Result<Scenario, ScenarioError> {
        let valid_name = is_valid_name(name);
        let unknown = || -> ScenarioError {
            ScenarioError::Unknown {
                name: name.to_string(),
                known: Scenario::list_in(root).map(|v| v.join(", ")).unwrap_or_default(),
            }
        };
        if !valid_name {
            return Err(unknown());
        }
        let candidates = [
            root.join(SUMO_NETS_DIR).join(name).join(SUMO_SCENARIO_FILE),
            root.join(REAL_SCENARIO_DIR).join(format!("{name}.toml")),
        ];
        let Some(path) = candidates.iter().find(|p| p.is_file()) else {
            return Err(unknown());
        };
        let sc = Scenario::load_validated(path)?;
        if sc.name != name {
            return Err(ScenarioError::Invalid {
                path: path.clone(),
                message: format!("the file's name is '{}', expected '{name}'", sc.name),
            });
        }
        Ok(sc)
    }

    /// The names of the data directory's scenarios (SUMO and real), sorted, without
    /// duplicates.
    pub fn list() -> Result<Vec<String>, ScenarioError> {
        Scenario::list_in(crate::embedded::data_dir()?)
    }

    /// [`Scenario::list`] under another repository root.
    pub fn list_in(root: &Path) -> Result<Vec<String>, ScenarioError> {
        let mut names = Vec::new();
        let sumo = root.join(SUMO_NETS_DIR);
        if sumo.is_dir() {
            for e in read_dir_sorted(&sumo)? {
                if e.join(SUMO_SCENARIO_FILE).is_file() {
                    if let Some(n) = e.file_name() {
                        names.push(n.to_string_lossy().into_owned());
                    }
                }
            }
        }
        let real = root.join(REAL_SCENARIO_DIR);
        if real.is_dir() {
            for e in read_dir_sorted(&real)? {
                if e.is_file() && e.extension().is_some_and(|x| x == "toml") {
                    if let Some(n) = e.file_stem() {
                        names.push(n.to_string_lossy().into_owned());
                    }
                }
            }
        }
        names.sort();
        names.dedup();
        Ok(names)
    }
}

fn read_dir_sorted(dir: &Path) -> Result<Vec<PathBuf>, ScenarioError> {
    let rd = std::fs::read_dir(dir).map_err(|e| ScenarioError::Io {
        path: dir.to_path_buf(),
        source: e,
    })?;
    let mut v = Vec::new();
    for e in rd {
        let e = e.map_err(|err| ScenarioError::Io {
            path: dir.to_path_buf(),
            source: err,
        })?;
        v.push(e.path());
    }
    v.sort();
    Ok(v)
}
