//! SUMO scenarios in `sumo_nets/<name>/`: network, its plain-XML sources, the arms of the
//! junction, demand generation and the SUMO options a recording needs.
//!
//! A scenario file (`scenario.toml`) with `[source] kind = "sumo"` deserialises its source
//! table into [`SumoSource`]. The demand (a SUMO routes file with flows over every
//! origin–destination pair of arms) is generated from the scenario's parameters by
//! [`write_demand`], so that stress tests can vary density, driver imperfection, speed
//! deviation, goal shares and the truck share ([`DemandParams`]). [`sumo_args`] lists the
//! options of a recording run; [`RunReport`] reads SUMO's statistics, tripinfo and
//! lane-change outputs back and reports teleports, collisions, gridlock and goals reached.

use super::{Scenario, ScenarioError, Source};
use crate::util::compact_num;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The SUMO version the committed nets were generated with and the demand is written for.
pub const SUMO_VERSION: &str = "1.28.0";

/// A SUMO scenario's sources, relative to its directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SumoSource {
    /// The generated network (`*.net.xml`).
    pub net: PathBuf,
    /// The scenario's default demand as a routes file: what [`write_demand`] makes of
    /// `[source.demand]` (committed so that sumo can be run by hand; a test checks it is
    /// up to date).
    #[serde(default)]
    pub routes: Option<PathBuf>,
    /// The plain-XML sources the network is generated from with netconvert.
    #[serde(default)]
    pub plain: Option<Box<PlainSources>>,
    /// Extra netconvert options (besides the input and output files).
    #[serde(default)]
    pub netconvert_options: Vec<String>,
    /// The arms of the junction: where traffic enters and leaves.
    #[serde(default)]
    pub arms: Vec<Arm>,
    /// Weight of the arm a vehicle came from among its destinations, relative to that arm's
    /// share (a U-turn; roundabouts). 0, the default, means no U-turns.
    #[serde(default)]
    pub u_turn_weight: f64,
    /// The scenario's default demand parameters (boxed to keep [`super::Source`] small).
    #[serde(default)]
    pub demand: Box<DemandParams>,
    /// The scenario's default simulation settings.
    #[serde(default)]
    pub sim: SimSettings,
}

/// Plain-XML network sources (SUMO's `.nod.xml`, `.edg.xml`, optional `.con.xml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlainSources {
    /// Nodes (`*.nod.xml`).
    pub nodes: PathBuf,
    /// Edges (`*.edg.xml`), including `<roundabout>` declarations.
    pub edges: PathBuf,
    /// Connections (`*.con.xml`), if any.
    #[serde(default)]
    pub connections: Option<PathBuf>,
}

/// One arm of the junction: its entry edge (where vehicles depart), its exit edge (where they
/// arrive) and the goal on the exit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arm {
    /// Short name (`west`, `north`, ...), used as a key in [`DemandParams`].
    pub name: String,
    /// The edge vehicles depart on (absent for an exit-only arm).
    #[serde(default)]
    pub entry: Option<String>,
    /// The edge vehicles leave by (absent for an entry-only arm).
    #[serde(default)]
    pub exit: Option<String>,
    /// Index of the scenario goal that lies on the exit edge.
    #[serde(default)]
    pub goal: Option<usize>,
    /// Traffic entering by this arm (vehicles per hour) at density scale 1.
    #[serde(default)]
    pub vehs_per_hour: f64,
    /// Relative weight of this arm as a destination (goal share).
    #[serde(default = "one")]
    pub share: f64,
}

fn one() -> f64 {
    1.0
}

/// How vehicles are inserted by a flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Arrivals {
    /// Exponential headways (`period="exp(λ)"`).
    Poisson,
    /// One Bernoulli trial per second with the flow's probability (`probability="p"`).
    Binomial,
}

/// SUMO's `departSpeed` for generated vehicles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DepartSpeed {
    /// The vehicle's desired speed on the lane (speed limit × its speed factor).
    Desired,
    /// The highest speed that is safe at insertion.
    Max,
}

impl DepartSpeed {
    fn as_sumo(self) -> &'static str {
        match self {
            DepartSpeed::Desired => "desired",
            DepartSpeed::Max => "max",
        }
    }
}

/// Demand parameters. Every field has a default; a scenario's `[source.demand]` table gives
/// the scenario's defaults and a stress run overrides some of them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DemandParams {
    /// Multiplies every arm's vehicles per hour.
    pub density_scale: f64,
    /// Vehicles per hour per arm name, replacing [`Arm::vehs_per_hour`] for the arms listed.
    pub per_arm: Option<BTreeMap<String, f64>>,
    /// Krauss driver imperfection of cars and trucks (0 = perfect driving, SUMO default 0.5).
    pub sigma: f64,
    /// Standard deviation of the per-vehicle speed factor (SUMO default 0.1).
    pub speed_dev: f64,
    /// Destination weight per arm name, replacing [`Arm::share`] for the arms listed.
    pub goal_shares: Option<BTreeMap<String, f64>>,
    /// Fraction of trucks (vClass truck) among the vehicles.
    pub truck_share: f64,
    /// Junction impatience of drivers (0..1): willingness to force their way when waiting.
    pub impatience: f64,
    /// Poisson or binomial insertion.
    pub arrivals: Arrivals,
    /// Speed at insertion.
    pub depart_speed: DepartSpeed,
    /// Time at which the flows start (s).
    pub begin: f64,
    /// Time at which the flows end (s).
    pub end: f64,
}

impl DemandParams {
    /// Overrides the traffic settings given: the density multiplier, the driver imperfection
    /// and the speed deviation (as `--density`, `--sigma`, `--speed-dev` and their batch keys).
    pub fn set_settings(&mut self, density: Option<f64>, sigma: Option<f64>, speed_dev: Option<f64>) {
        if let Some(x) = density {
            self.density_scale = x;
        }
        if let Some(x) = sigma {
            self.sigma = x;
        }
        if let Some(x) = speed_dev {
            self.speed_dev = x;
        }
    }

    /// Sets the vehicles per hour of the arms given, keeping the other arms' rates.
    pub fn set_arm_rates(&mut self, rates: impl IntoIterator<Item = (String, f64)>) {
        self.per_arm.get_or_insert_with(BTreeMap::new).extend(rates);
    }
}

impl Default for DemandParams {
    fn default() -> Self {
        Self {
            density_scale: 1.0,
            per_arm: None,
            sigma: 0.5,
            speed_dev: 0.1,
            goal_shares: None,
            truck_share: 0.05,
            impatience: 0.0,
            arrivals: Arrivals::Poisson,
            depart_speed: DepartSpeed::Desired,
            begin: 0.0,
            end: 3600.0,
        }
    }
}

/// Simulation settings of a scenario (`[source.sim]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimSettings {
    /// Simulated seconds per recording (one recording per seed).
    pub duration: f64,
    /// Step length (s); 0.04 s is inD's 25 Hz.
    pub step_length: f64,
    /// Duration of a lane-change manoeuvre (s); 0 makes lane changes instantaneous jumps.
    pub lanechange_duration: f64,
    /// A vehicle standing still this long (s) counts as gridlocked.
    pub gridlock_after: f64,
}

impl Default for SimSettings {
    fn default() -> Self {
        Self {
            duration: 300.0,
            step_length: 0.04,
            lanechange_duration: 2.0,
            gridlock_after: 120.0,
        }
    }
}

/// One origin–destination flow of the demand.
#[derive(Debug, Clone, PartialEq)]
pub struct OdFlow {
    /// Flow id (`<origin>_<destination>`).
    pub id: String,
    /// Origin arm name.
    pub origin: String,
    /// Destination arm name.
    pub destination: String,
    /// Entry edge.
    pub from: String,
    /// Exit edge.
    pub to: String,
    /// Vehicles per hour.
    pub vehs_per_hour: f64,
}

/// The source of a SUMO scenario, or an error naming the scenario file.
pub fn sumo_source(scenario: &Scenario) -> Result<&SumoSource, ScenarioError> {
    match &scenario.source {
        Source::Sumo(s) => Ok(s),
        Source::Real(_) => Err(invalid(
            scenario,
            format!("scenario '{}' is not a SUMO scenario", scenario.name),
        )),
    }
}

/// The file a scenario was read from, for messages: `scenario.toml` of a SUMO scenario's
/// directory, or `<name>.toml` beside the other real scenarios.
fn scenario_file(scenario: &Scenario) -> PathBuf {
    let own = scenario.dir.join("scenario.toml");
    if !super::is_valid_name(&scenario.name) {
        return own;
    }
    let named = scenario.dir.join(format!("{}.toml", scenario.name));
    if !own.is_file() && named.is_file() {
        named
    } else {
        own
    }
}

/// Checks a SUMO scenario's arms against its net: every entry and exit edge is an edge of the
/// net (`edges`), an arm's goal lies on its exit edge, and no goal lies on an edge vehicles
/// depart on (where every vehicle would "reach" it at once). `goal_edges[g]` are the edges of
/// the lanes containing goal `g`. Errors name the scenario file, the arm and the edge.
pub fn check_arms_on_net(
    scenario: &Scenario,
    net: &Path,
    edges: &std::collections::BTreeSet<String>,
    goal_edges: &[std::collections::BTreeSet<String>],
) -> Result<(), ScenarioError> {
    let src = sumo_source(scenario)?;
    let goal_name = |g: usize| scenario.goals.get(g).map_or("?", |g| g.name.as_str());
    for arm in &src.arms {
        for (what, edge) in [("entry", &arm.entry), ("exit", &arm.exit)] {
            if let Some(e) = edge {
                if !edges.contains(e) {
                    return Err(invalid(
                        scenario,
                        format!(
                            "arm '{}': {what} edge '{e}' is not an edge of {}",
                            arm.name,
                            net.display()
                        ),
                    ));
                }
            }
        }
    }
    for arm in &src.arms {
        if let Some(entry) = &arm.entry {
            if let Some(g) = goal_edges.iter().position(|on| on.contains(entry)) {
                return Err(invalid(
                    scenario,
                    format!(
                        "goal {} lies on arm '{}''s entry edge '{entry}', where vehicles depart \
                         (each would reach it at once); goals belong on exit edges",
                        goal_name(g),
                        arm.name
                    ),
                ));
            }
        }
    }
    for arm in &src.arms {
        if let (Some(g), Some(exit)) = (arm.goal, &arm.exit) {
            if let Some(on) = goal_edges.get(g) {
                if !on.contains(exit) {
                    return Err(invalid(
                        scenario,
                        format!(
                            "arm '{}': goal {} does not lie on its exit edge '{exit}' (it lies on {})",
                            arm.name,
                            goal_name(g),
                            on.iter().cloned().collect::<Vec<_>>().join(", ")
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

fn invalid(scenario: &Scenario, message: String) -> ScenarioError {
    ScenarioError::Invalid {
        path: scenario_file(scenario),
        message,
    }
}

fn check_finite_nonneg(scenario: &Scenario, what: &str, v: f64) -> Result<(), ScenarioError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(
            scenario,
            format!("{what} must be a finite number ≥ 0, got {}", compact_num(v)),
        ))
    }
}

/// The most vehicles per hour one arm may send (an arm's own `vehs_per_hour`, a demand's
/// `per_arm`, `grit simulate --per-arm`), before the density multiplier: a lane carries about
/// 2 000 vehicles per hour, so this is the traffic of 50 lanes; beyond it a run only queues
/// vehicles that never fit (and SUMO keeps every one of them in memory).
pub const MAX_VEHS_PER_HOUR: f64 = 100_000.0;

/// Checks a rate in vehicles per hour: finite, in `[0, MAX_VEHS_PER_HOUR]`. The message says
/// the range.
pub fn check_vehs_per_hour(v: f64) -> Result<(), ScenarioError> {
    if v.is_finite() && (0.0..=MAX_VEHS_PER_HOUR).contains(&v) {
        Ok(())
    } else {
        Err(ScenarioError::VehsPerHour(v))
    }
}

fn check_rate(scenario: &Scenario, what: &str, v: f64) -> Result<(), ScenarioError> {
    if check_vehs_per_hour(v).is_ok() {
        Ok(())
    } else {
        Err(invalid(
            scenario,
            format!(
                "{what} must lie in [0, {MAX_VEHS_PER_HOUR}] vehicles per hour, got {}",
                compact_num(v)
            ),
        ))
    }
}

fn check_unit(scenario: &Scenario, what: &str, v: f64) -> Result<(), ScenarioError> {
    if v.is_finite() && (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(invalid(
            scenario,
            format!("{what} must lie in [0, 1], got {}", compact_num(v)),
        ))
    }
}

/// Checks the arms of a SUMO scenario against its goals: unique names, goal indices in range,
/// each goal on at most one arm, and that every arm has an entry or an exit.
pub fn validate_arms(scenario: &Scenario) -> Result<(), ScenarioError> {
    let src = sumo_source(scenario)?;
    check_finite_nonneg(scenario, "u_turn_weight", src.u_turn_weight)?;
    let mut names = std::collections::BTreeSet::new();
    let mut goals = std::collections::BTreeSet::new();
    for arm in &src.arms {
        if !names.insert(arm.name.as_str()) {
            return Err(invalid(scenario, format!("arm '{}' is listed twice", arm.name)));
        }
        if arm.entry.is_none() && arm.exit.is_none() {
            return Err(invalid(
                scenario,
                format!("arm '{}' has neither an entry nor an exit edge", arm.name),
            ));
        }
        check_rate(
            scenario,
            &format!("arm '{}' vehs_per_hour", arm.name),
            arm.vehs_per_hour,
        )?;
        check_finite_nonneg(scenario, &format!("arm '{}' share", arm.name), arm.share)?;
        if let Some(g) = arm.goal {
            if g >= scenario.goals.len() {
                return Err(invalid(
                    scenario,
                    format!(
                        "arm '{}' refers to goal {g}, but the scenario has {} goals",
                        arm.name,
                        scenario.goals.len()
                    ),
                ));
            }
            if arm.exit.is_none() {
                return Err(invalid(
                    scenario,
                    format!("arm '{}' has a goal but no exit edge", arm.name),
                ));
            }
            if !goals.insert(g) {
                return Err(invalid(scenario, format!("goal {g} is on more than one arm")));
            }
        }
    }
    Ok(())
}

/// Accepted range of the traffic density multiplier (`--density`, a manifest's `density`, a
/// stress sweep's `density`): beyond it a run only queues vehicles that never fit. Its start,
/// 0, is refused too ([`check_setting`]): a run without traffic.
pub const DENSITY_RANGE: std::ops::RangeInclusive<f64> = 0.0..=1000.0;
/// Accepted range of the driver imperfection (Krauss sigma).
pub const SIGMA_RANGE: std::ops::RangeInclusive<f64> = 0.0..=1.0;
/// Accepted range of the standard deviation of the drivers' speed factor.
pub const SPEED_DEV_RANGE: std::ops::RangeInclusive<f64> = 0.0..=10.0;

/// The accepted range of a traffic setting users vary (`density`, `sigma`, `speed_dev`).
pub fn setting_range(name: &str) -> Option<std::ops::RangeInclusive<f64>> {
    match name {
        "density" => Some(DENSITY_RANGE),
        "sigma" => Some(SIGMA_RANGE),
        "speed_dev" => Some(SPEED_DEV_RANGE),
        _ => None,
    }
}

/// Checks a value of a traffic setting against [`setting_range`]: the message says the range.
/// A density of 0 is refused as well ([`ScenarioError::ZeroDensity`]): a run without traffic
/// has nothing to record or recognise.
pub fn check_setting(name: &str, v: f64) -> Result<(), ScenarioError> {
    match setting_range(name) {
        Some(r) if !(v.is_finite() && r.contains(&v)) => Err(ScenarioError::SettingRange {
            name: name.to_string(),
            value: v,
            min: *r.start(),
            max: *r.end(),
        }),
        Some(_) if name == "density" && v == 0.0 => Err(ScenarioError::ZeroDensity),
        Some(_) => Ok(()),
        None => Err(ScenarioError::UnknownSetting(name.to_string())),
    }
}

/// The number of steps of `step_length` seconds in `duration` seconds, when it is a whole
/// number (up to rounding errors of the division); `None` otherwise.
pub fn whole_steps(duration: f64, step_length: f64) -> Option<f64> {
    let steps = duration / step_length;
    let n = steps.round();
    ((steps - n).abs() <= 1e-9_f64.max(steps.abs() * 1e-12)).then_some(n)
}

/// The whole-step durations just below and above `duration` (s), for messages; each rounded
/// to 1e-9 s, so that `10.040000000000001` reads `10.04`.
pub fn whole_steps_around(duration: f64, step_length: f64) -> (f64, f64) {
    let steps = duration / step_length;
    let at = |n: f64| (n * step_length * 1e9).round() / 1e9;
    (at(steps.floor()), at(steps.ceil()))
}

/// The whole-step durations to suggest for `duration` ([`whole_steps_around`]): `"A or B s"`,
/// or only `"B s"` when A would be 0 (a run has at least one step).
pub fn whole_steps_hint(duration: f64, step_length: f64) -> String {
    match whole_steps_around(duration, step_length) {
        (lo, hi) if lo > 0.0 => format!("{lo} or {hi} s"),
        (_, hi) => format!("{hi} s"),
    }
}

/// [`check_whole_steps`] with the scenario's step length (`[source.sim] step_length`): a run
/// of `duration` seconds of a SUMO scenario.
pub fn check_run_duration(scenario: &Scenario, duration: f64) -> Result<(), ScenarioError> {
    check_whole_steps(duration, sumo_source(scenario)?.sim.step_length)
}

/// Checks that a run of `duration` seconds is a whole number of steps of `step_length` s
/// ([`whole_steps`]): a recording has one frame per step, from 0 to `duration`, so any other
/// duration would be recorded as what was not simulated. The message names the whole-step
/// durations around it ([`ScenarioError::NotWholeSteps`]).
pub fn check_whole_steps(duration: f64, step_length: f64) -> Result<(), ScenarioError> {
    match whole_steps(duration, step_length) {
        Some(_) => Ok(()),
        None => Err(ScenarioError::NotWholeSteps {
            duration,
            step_length,
        }),
    }
}

/// Checks demand parameters against a scenario: finite, non-negative rates (per arm at most
/// [`MAX_VEHS_PER_HOUR`]), σ, speed deviation, truck share and impatience in range, known arm
/// names, binomial rates ≤ 3600/h.
pub fn validate_demand(scenario: &Scenario, params: &DemandParams) -> Result<(), ScenarioError> {
    let src = sumo_source(scenario)?;
    check_finite_nonneg(scenario, "density_scale", params.density_scale)?;
    // As `--density 0` (check_setting): a run without traffic has nothing to recognise.
    if params.density_scale == 0.0 {
        return Err(ScenarioError::ZeroDensity);
    }
    check_unit(scenario, "sigma", params.sigma)?;
    check_finite_nonneg(scenario, "speed_dev", params.speed_dev)?;
    check_unit(scenario, "truck_share", params.truck_share)?;
    check_unit(scenario, "impatience", params.impatience)?;
    check_finite_nonneg(scenario, "begin", params.begin)?;
    if !(params.end.is_finite() && params.end > params.begin) {
        return Err(invalid(
            scenario,
            format!(
                "demand end ({}) must be after begin ({})",
                compact_num(params.end),
                compact_num(params.begin)
            ),
        ));
    }
    for (label, map) in [("per_arm", &params.per_arm), ("goal_shares", &params.goal_shares)] {
        if let Some(map) = map {
            for (name, v) in map {
                if !src.arms.iter().any(|a| &a.name == name) {
                    let known: Vec<_> = src.arms.iter().map(|a| a.name.as_str()).collect();
                    return Err(invalid(
                        scenario,
                        format!("{label}: unknown arm '{name}' (arms: {})", known.join(", ")),
                    ));
                }
                if label == "per_arm" {
                    check_rate(scenario, &format!("{label}.{name}"), *v)?;
                } else {
                    check_finite_nonneg(scenario, &format!("{label}.{name}"), *v)?;
                }
            }
        }
    }
    // As a density of 0: every entry at 0 veh/h is a run without traffic.
    let entries: Vec<&Arm> = src.arms.iter().filter(|a| a.entry.is_some()).collect();
    let rate = |a: &Arm| {
        params
            .per_arm
            .as_ref()
            .and_then(|m| m.get(&a.name).copied())
            .unwrap_or(a.vehs_per_hour)
    };
    if !entries.is_empty() && entries.iter().all(|a| rate(a) == 0.0) {
        return Err(ScenarioError::NoTraffic {
            arms: entries
                .iter()
                .map(|a| a.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    Ok(())
}

/// The origin–destination flows of a demand: from every arm with an entry to every other arm
/// with an exit (the same arm too when the scenario's `u_turn_weight` is above 0), the
/// origin's vehicles per hour split in proportion to the destinations' shares. Flows with zero rate are left out.
/// The order is the arms' order in the scenario file.
pub fn od_flows(scenario: &Scenario, params: &DemandParams) -> Result<Vec<OdFlow>, ScenarioError> {
    validate_arms(scenario)?;
    validate_demand(scenario, params)?;
    let src = sumo_source(scenario)?;
    let share = |arm: &Arm| -> f64 {
        params
            .goal_shares
            .as_ref()
            .and_then(|m| m.get(&arm.name).copied())
            .unwrap_or(arm.share)
    };
    let mut flows = Vec::new();
    for origin in &src.arms {
        let Some(from) = &origin.entry else { continue };
        let rate = params
            .per_arm
            .as_ref()
            .and_then(|m| m.get(&origin.name).copied())
            .unwrap_or(origin.vehs_per_hour)
            * params.density_scale;
        let weight = |d: &Arm| -> f64 {
            if d.name == origin.name {
                share(d) * src.u_turn_weight
            } else {
                share(d)
            }
        };
        let dests: Vec<&Arm> = src.arms.iter().filter(|d| d.exit.is_some()).collect();
        let total: f64 = dests.iter().map(|d| weight(d)).sum();
        if rate == 0.0 {
            continue;
        }
        if !total.is_finite() {
            return Err(invalid(
                scenario,
                format!(
                    "arm '{}': its destinations' shares sum to {total}, not a finite number \
                     (use smaller shares: only their ratios matter)",
                    origin.name
                ),
            ));
        }
        if total <= 0.0 {
            return Err(invalid(
                scenario,
                format!(
                    "arm '{}' sends {rate} veh/h but every destination has share 0",
                    origin.name
                ),
            ));
        }
        for d in dests {
            let v = rate * weight(d) / total;
            if v <= 0.0 {
                continue;
            }
            // The demand file gives SUMO vehicles per second with 6 decimals: a positive rate
            // that would be written as 0 is refused (SUMO rejects `exp(0)`), not dropped.
            if num(v / 3600.0) == "0" {
                return Err(invalid(
                    scenario,
                    format!(
                        "flow {}→{}: {} veh/h is below the smallest rate a demand file gives \
                         SUMO (rates are written in veh/s with 6 decimals: below about 0.0018 \
                         veh/h they would be 0); raise the density or the share, or set the \
                         arm's rate to 0",
                        origin.name,
                        d.name,
                        compact_num(v)
                    ),
                ));
            }
            if params.arrivals == Arrivals::Binomial && v > 3600.0 {
                return Err(invalid(
                    scenario,
                    format!(
                        "flow {}→{}: {} veh/h exceeds one vehicle per second, \
                         the most a binomial flow can insert",
                        origin.name,
                        d.name,
                        compact_num(v)
                    ),
                ));
            }
            flows.push(OdFlow {
                id: format!("{}_{}", origin.name, d.name),
                origin: origin.name.clone(),
                destination: d.name.clone(),
                from: from.clone(),
                to: d.exit.clone().unwrap_or_default(),
                vehs_per_hour: v,
            });
        }
    }
    Ok(flows)
}

/// The expected number of vehicles a demand inserts (or tries to) in a run of `duration`
/// seconds from time 0: every flow's vehicles per hour ([`od_flows`], density included) times
/// the time its flows run within the run, `min(end, duration) − begin` (0 when negative).
/// Validates the demand as [`od_flows`] does.
pub fn expected_vehicles(
    scenario: &Scenario,
    params: &DemandParams,
    duration: f64,
) -> Result<f64, ScenarioError> {
    let flows = od_flows(scenario, params)?;
    let window = (params.end.min(duration) - params.begin).max(0.0);
    Ok(flows.iter().map(|f| f.vehs_per_hour).sum::<f64>() * window / 3600.0)
}

/// Accepted range of `[source.sim] step_length` (s): SUMO's clock counts milliseconds, so a
/// shorter step cannot be represented, and at more than 1 s (SUMO's default step) a recording
/// has too few frames to follow a vehicle through a junction (inD records at 25 Hz, 0.04 s).
pub const STEP_LENGTH_RANGE: std::ops::RangeInclusive<f64> = 0.001..=1.0;
/// The longest `[source.sim] duration` and `gridlock_after` (s), as for a batch job's
/// `duration`: 10⁷ s is almost four months of simulated time.
pub const MAX_SIM_SECONDS: f64 = crate::sumo::MAX_SIM_SECONDS;
/// The longest `[source.sim] lanechange_duration` (s): a lane change of more than a minute is
/// no manoeuvre SUMO's lane-change model describes.
pub const MAX_LANECHANGE_DURATION: f64 = 60.0;

/// Checks a SUMO scenario's `[source.sim]` settings: `duration` in (0, [`MAX_SIM_SECONDS`]]
/// and a whole number of steps ([`check_whole_steps`]), `step_length` in [`STEP_LENGTH_RANGE`], `lanechange_duration` in
/// [0, [`MAX_LANECHANGE_DURATION`]] (0: instantaneous), `gridlock_after` in
/// (0, [`MAX_SIM_SECONDS`]]. Errors name the key (`source.sim.step_length`, ...).
pub fn validate_sim(scenario: &Scenario) -> Result<(), ScenarioError> {
    let sim = &sumo_source(scenario)?.sim;
    let positive = |v: f64, hi: f64| v.is_finite() && v > 0.0 && v <= hi;
    let checks = [
        (
            "duration",
            sim.duration,
            positive(sim.duration, MAX_SIM_SECONDS),
            format!("(0, {MAX_SIM_SECONDS}]"),
        ),
        (
            "step_length",
            sim.step_length,
            sim.step_length.is_finite() && STEP_LENGTH_RANGE.contains(&sim.step_length),
            format!("[{}, {}]", STEP_LENGTH_RANGE.start(), STEP_LENGTH_RANGE.end()),
        ),
        (
            "lanechange_duration",
            sim.lanechange_duration,
            sim.lanechange_duration.is_finite()
                && (0.0..=MAX_LANECHANGE_DURATION).contains(&sim.lanechange_duration),
            format!("[0, {MAX_LANECHANGE_DURATION}]"),
        ),
        (
            "gridlock_after",
            sim.gridlock_after,
            positive(sim.gridlock_after, MAX_SIM_SECONDS),
            format!("(0, {MAX_SIM_SECONDS}]"),
        ),
    ];
    for (key, v, ok, range) in checks {
        if !ok {
            return Err(invalid(
                scenario,
                format!("source.sim.{key} must lie in {range} s, got {}", compact_num(v)),
            ));
        }
    }
    check_whole_steps(sim.duration, sim.step_length)
        .map_err(|e| invalid(scenario, format!("source.sim.duration: {e}")))
}

/// Formats a number for SUMO files: fixed decimals, no trailing noise, deterministic.
fn num(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Ids of the vehicle types in generated demand files.
pub const CAR_TYPE: &str = "car";
/// Id of the truck vehicle type in generated demand files.
pub const TRUCK_TYPE: &str = "truck";
/// Id of the vehicle-type distribution every flow draws from.
pub const TYPE_DISTRIBUTION: &str = "mix";

/// The routes file (SUMO XML) for a scenario and demand parameters: a `vTypeDistribution`
/// of cars and trucks with the given imperfection and speed deviation, and one flow per
/// origin–destination pair ([`od_flows`]) routed by SUMO from the entry to the exit edge,
/// `departLane="best"`. Deterministic: the same inputs give the same bytes.
pub fn demand_xml(scenario: &Scenario, params: &DemandParams) -> Result<String, ScenarioError> {
    let flows = od_flows(scenario, params)?;
    let mut x = String::new();
    // Writing to a String cannot fail.
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        "<!-- demand for scenario '{}', generated by grit-sumo for SUMO {SUMO_VERSION}: \
         density_scale={} sigma={} speed_dev={} truck_share={} impatience={} arrivals={:?} -->",
        scenario.name,
        num(params.density_scale),
        num(params.sigma),
        num(params.speed_dev),
        num(params.truck_share),
        num(params.impatience),
        params.arrivals
    );
    let _ = writeln!(
        x,
        r#"<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">"#
    );
    let car_p = 1.0 - params.truck_share;
    let _ = writeln!(x, r#"    <vTypeDistribution id="{TYPE_DISTRIBUTION}">"#);
    if car_p > 0.0 {
        let _ = writeln!(
            x,
            r#"        <vType id="{CAR_TYPE}" vClass="passenger" probability="{}" length="4.6" width="1.8" minGap="2.5" accel="2.6" decel="4.5" emergencyDecel="9" tau="1.0" sigma="{}" speedFactor="normc(1,{},0.2,2)" impatience="{}" lcStrategic="1.0" lcCooperative="1.0" lcSpeedGain="1.0" lcKeepRight="1.0"/>"#,
            num(car_p),
            num(params.sigma),
            num(params.speed_dev),
            num(params.impatience)
        );
    }
    if params.truck_share > 0.0 {
        let _ = writeln!(
            x,
            r#"        <vType id="{TRUCK_TYPE}" vClass="truck" probability="{}" length="9.0" width="2.5" minGap="3.0" accel="1.3" decel="4.0" emergencyDecel="7" tau="1.2" sigma="{}" speedFactor="normc(0.9,{},0.2,2)" impatience="{}" lcStrategic="1.0" lcCooperative="1.0" lcSpeedGain="0.5" lcKeepRight="1.0"/>"#,
            num(params.truck_share),
            num(params.sigma),
            num(params.speed_dev),
            num(params.impatience)
        );
    }
    let _ = writeln!(x, "    </vTypeDistribution>");
    for f in &flows {
        let rate = f.vehs_per_hour / 3600.0;
        let insertion = match params.arrivals {
            Arrivals::Poisson => format!(r#"period="exp({})""#, num(rate)),
            Arrivals::Binomial => format!(r#"probability="{}""#, num(rate)),
        };
        let _ = writeln!(
            x,
            r#"    <flow id="{}" type="{TYPE_DISTRIBUTION}" begin="{}" end="{}" from="{}" to="{}" {insertion} departLane="best" departPos="base" departSpeed="{}"/>"#,
            f.id,
            num(params.begin),
            num(params.end),
            f.from,
            f.to,
            params.depart_speed.as_sumo()
        );
    }
    let _ = writeln!(x, "</routes>");
    Ok(x)
}

/// Writes the routes file of [`demand_xml`] to `out`, atomically.
pub fn write_demand(scenario: &Scenario, params: &DemandParams, out: &Path) -> Result<(), crate::Error> {
    let xml = demand_xml(scenario, params)?;
    crate::util::write_bytes_atomic(out, xml.as_bytes())?;
    Ok(())
}

/// SUMO output files to write during a run (all optional).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SumoOutputs {
    /// `--statistic-output`: teleports, collisions, vehicle counts, insertion backlog.
    pub statistics: Option<PathBuf>,
    /// `--tripinfo-output` (with unfinished vehicles): arrival lanes, waiting times.
    pub tripinfo: Option<PathBuf>,
    /// `--summary-output`: per-step counts.
    pub summary: Option<PathBuf>,
    /// `--lanechange-output`: every lane change.
    pub lanechange: Option<PathBuf>,
    /// `--collision-output`: every collision.
    pub collisions: Option<PathBuf>,
    /// `--fcd-output`: every vehicle's state every step.
    pub fcd: Option<PathBuf>,
}

/// Options of one simulation run of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// SUMO's random seed (`--seed`): the recording's identity in a split.
    pub seed: u64,
    /// Start time (s).
    pub begin: f64,
    /// End time (s).
    pub end: f64,
    /// Step length (s).
    pub step_length: f64,
    /// Lane-change duration (s).
    pub lanechange_duration: f64,
    /// Output files.
    pub outputs: SumoOutputs,
}

impl SimOptions {
    /// The scenario's default settings for a seed: `[0, duration]` at its step length.
    pub fn for_scenario(src: &SumoSource, seed: u64) -> Self {
        Self {
            seed,
            begin: 0.0,
            end: src.sim.duration,
            step_length: src.sim.step_length,
            lanechange_duration: src.sim.lanechange_duration,
            outputs: SumoOutputs::default(),
        }
    }
}

/// The path of a scenario's committed default routes file, resolved against its directory.
pub fn routes_path(scenario: &Scenario) -> Result<Option<PathBuf>, ScenarioError> {
    Ok(sumo_source(scenario)?
        .routes
        .as_ref()
        .map(|r| scenario.dir.join(r)))
}

/// The path of a scenario's network, resolved against its directory.
pub fn net_path(scenario: &Scenario) -> Result<PathBuf, ScenarioError> {
    Ok(scenario.dir.join(&sumo_source(scenario)?.net))
}

/// The SUMO command-line options (without the program name) of a recording run: the
/// scenario's network, the given routes file, the seed, begin/end and step length,
/// teleporting **disabled** (`--time-to-teleport -1`: a stuck vehicle stays stuck, and
/// gridlock is detected by [`RunReport`] or a [`StallDetector`] instead), collisions checked
/// on junctions too and only reported (`--collision.action warn`), continuous lane changes
/// (`--lanechange.duration`), no step log, and the requested outputs. Nothing else is written
/// to stdout by these options (in-process libsumo shares the host's stdout); add
/// `--no-warnings true` to silence SUMO's warnings on stderr.
pub fn sumo_args(
    scenario: &Scenario,
    routes: &Path,
    opts: &SimOptions,
) -> Result<Vec<String>, ScenarioError> {
    if !(opts.step_length.is_finite() && opts.step_length > 0.0) {
        return Err(invalid(
            scenario,
            format!("step length must be > 0, got {}", opts.step_length),
        ));
    }
    if !(opts.begin.is_finite() && opts.end.is_finite() && opts.end > opts.begin) {
        return Err(invalid(
            scenario,
            format!("end ({}) must be after begin ({})", opts.end, opts.begin),
        ));
    }
    let net = net_path(scenario)?;
    let s = |p: &Path| p.to_string_lossy().into_owned();
    let mut a: Vec<String> = vec![
        "--net-file".into(),
        s(&net),
        "--route-files".into(),
        s(routes),
        "--seed".into(),
        opts.seed.to_string(),
        "--begin".into(),
        num(opts.begin),
        "--end".into(),
        num(opts.end),
        "--step-length".into(),
        num(opts.step_length),
        "--time-to-teleport".into(),
        "-1".into(),
        "--collision.action".into(),
        "warn".into(),
        "--collision.check-junctions".into(),
        "true".into(),
        "--lanechange.duration".into(),
        num(opts.lanechange_duration),
        "--no-step-log".into(),
        "true".into(),
    ];
    let o = &opts.outputs;
    let mut push = |flag: &str, p: &Option<PathBuf>| {
        if let Some(p) = p {
            a.push(flag.into());
            a.push(s(p));
        }
    };
    push("--statistic-output", &o.statistics);
    push("--tripinfo-output", &o.tripinfo);
    push("--summary-output", &o.summary);
    push("--lanechange-output", &o.lanechange);
    push("--collision-output", &o.collisions);
    push("--fcd-output", &o.fcd);
    if o.tripinfo.is_some() {
        a.push("--tripinfo-output.write-unfinished".into());
        a.push("true".into());
    }
    Ok(a)
}

/// The netconvert options (without the program name) that regenerate a scenario's network
/// from its plain-XML sources into `out`. Paths of the sources are given relative to the
/// scenario directory, so run netconvert with that directory as working directory.
pub fn netconvert_args(scenario: &Scenario, out: &Path) -> Result<Vec<String>, ScenarioError> {
    let src = sumo_source(scenario)?;
    let plain = src.plain.as_ref().ok_or_else(|| {
        invalid(
            scenario,
            "the SUMO source has no [source.plain] sources to generate the net from".into(),
        )
    })?;
    let s = |p: &Path| p.to_string_lossy().into_owned();
    let mut a = vec![
        "--node-files".to_string(),
        s(&plain.nodes),
        "--edge-files".to_string(),
        s(&plain.edges),
    ];
    if let Some(c) = &plain.connections {
        a.push("--connection-files".into());
        a.push(s(c));
    }
    a.extend(src.netconvert_options.iter().cloned());
    a.push("--output-file".into());
    a.push(s(out));
    Ok(a)
}

/// Where a SUMO program (`sumo`, `netconvert`) is: `$SUMO_HOME/bin/<name>` when `SUMO_HOME`
/// is set, otherwise the SUMO the build found or provisioned ([`crate::sumo::tools::binary`]).
/// `None` when it does not exist.
pub fn find_sumo_program(name: &str) -> Option<PathBuf> {
    crate::sumo::tools::binary(name).ok()
}

/// Removes the header comment netconvert writes (date, options, file names) so two nets can
/// be compared for content.
pub fn strip_net_header(net_xml: &str) -> &str {
    match net_xml.find("<!--") {
        Some(start) => match net_xml[start..].find("-->") {
            Some(end) => net_xml[start + end + 3..].trim_start(),
            None => net_xml,
        },
        None => net_xml,
    }
}

/// Tracks how long each vehicle has stood still without interruption, for gridlock detection
/// in a live simulation (teleporting is disabled, so a stuck vehicle never disappears).
#[derive(Debug, Clone, Default)]
pub struct StallDetector {
    since: BTreeMap<String, f64>,
    longest: f64,
    longest_vehicle: Option<String>,
}

/// Speed (m/s) at or below which a vehicle counts as standing (SUMO's waiting threshold).
pub const STANDING_SPEED: f64 = 0.1;

impl StallDetector {
    /// A detector with no vehicles.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records a vehicle's speed at a time; standing periods are measured from the first
    /// observation at or below [`STANDING_SPEED`].
    pub fn observe(&mut self, time: f64, vehicle: &str, speed: f64) {
        if speed <= STANDING_SPEED {
            let start = *self.since.entry(vehicle.to_string()).or_insert(time);
            let d = time - start;
            if d > self.longest {
                self.longest = d;
                self.longest_vehicle = Some(vehicle.to_string());
            }
        } else {
            self.since.remove(vehicle);
        }
    }

    /// Forgets a vehicle (it arrived).
    pub fn remove(&mut self, vehicle: &str) {
        self.since.remove(vehicle);
    }

    /// The longest uninterrupted standstill seen so far (s) and the vehicle.
    pub fn longest(&self) -> (f64, Option<&str>) {
        (self.longest, self.longest_vehicle.as_deref())
    }

    /// Whether some vehicle has stood still for at least `threshold` seconds.
    pub fn gridlocked(&self, threshold: f64) -> bool {
        self.longest >= threshold
    }
}

/// Waiting of a group of arrived vehicles (SUMO's tripinfo `waitingTime`: time spent at or
/// below 0.1 m/s).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WaitStats {
    /// Vehicles in the group.
    pub vehicles: u64,
    /// Vehicles that waited at all.
    pub waited: u64,
    /// Sum of their waiting times (s).
    pub total_waiting: f64,
}

impl WaitStats {
    /// Adds one vehicle with the given waiting time.
    pub fn add(&mut self, waiting: f64) {
        self.vehicles += 1;
        if waiting > 0.0 {
            self.waited += 1;
        }
        self.total_waiting += waiting;
    }

    /// Adds another group.
    pub fn merge(&mut self, other: &WaitStats) {
        self.vehicles += other.vehicles;
        self.waited += other.waited;
        self.total_waiting += other.total_waiting;
    }

    /// Fraction of the vehicles that waited (0 for an empty group).
    pub fn waited_share(&self) -> f64 {
        if self.vehicles == 0 {
            0.0
        } else {
            self.waited as f64 / self.vehicles as f64
        }
    }

    /// Mean waiting time per vehicle (s; 0 for an empty group).
    pub fn mean(&self) -> f64 {
        if self.vehicles == 0 {
            0.0
        } else {
            self.total_waiting / self.vehicles as f64
        }
    }
}

/// What a finished SUMO run reports, read from its statistics, tripinfo and lane-change
/// outputs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunReport {
    /// Vehicles loaded (flows expanded).
    pub loaded: u64,
    /// Vehicles inserted into the net.
    pub inserted: u64,
    /// Vehicles still running at the end.
    pub running: u64,
    /// Insertion backlog at the end: vehicles due but not inserted (their entry was blocked).
    pub backlog: u64,
    /// Teleports (should be 0 with teleporting disabled).
    pub teleports: u64,
    /// Collisions.
    pub collisions: u64,
    /// Emergency stops.
    pub emergency_stops: u64,
    /// Emergency braking events (deceleration beyond the vehicle's comfortable decel).
    pub emergency_braking: u64,
    /// Arrived vehicles per goal index (arrival edge → arm → goal).
    pub arrived_per_goal: BTreeMap<usize, u64>,
    /// Arrived vehicles in total.
    pub arrived: u64,
    /// Arrived vehicles whose arrival edge is no goal's exit.
    pub arrived_elsewhere: u64,
    /// Waiting (speed ≤ 0.1 m/s) of arrived vehicles by origin arm name.
    pub waiting_by_origin: BTreeMap<String, WaitStats>,
    /// Waiting of arrived vehicles by origin–destination pair, keyed `origin>destination`.
    pub waiting_by_od: BTreeMap<String, WaitStats>,
    /// Largest accumulated waiting time of any vehicle, finished or not (s).
    pub max_waiting: f64,
    /// Lane changes (from the lane-change output).
    pub lane_changes: u64,
    /// Lane changes per target lane id.
    pub lane_changes_to: BTreeMap<String, u64>,
    /// Simulated seconds per wall-clock second, when SUMO reported its speed factor.
    pub real_time_factor: Option<f64>,
}

impl RunReport {
    /// Whether the run gridlocked: some vehicle waited `threshold` seconds or more in total
    /// (with teleporting off it would otherwise sit forever), or the insertion backlog at the
    /// end exceeds `max(5, 5 % of inserted)` (the entries are blocked).
    pub fn gridlocked(&self, threshold: f64) -> bool {
        let backlog_limit = 5u64.max(self.inserted / 20);
        self.max_waiting >= threshold || self.backlog > backlog_limit
    }

    /// Reads the outputs of a run of `scenario`. `lanechange` may be absent.
    pub fn read(
        scenario: &Scenario,
        statistics: &Path,
        tripinfo: &Path,
        lanechange: Option<&Path>,
    ) -> Result<Self, ScenarioError> {
        let src = sumo_source(scenario)?;
        let mut r = RunReport::default();
        let stat = read_xml(statistics)?;
        let doc = parse_xml(statistics, &stat)?;
        let root = doc.root_element();
        let attr = |tag: &str, name: &str| -> Result<u64, ScenarioError> {
            let node =
                root.descendants()
                    .find(|n| n.has_tag_name(tag))
                    .ok_or_else(|| ScenarioError::Parse {
                        path: statistics.to_path_buf(),
                        message: format!("no <{tag}> element"),
                    })?;
            parse_count(statistics, node, name)
        };
        r.loaded = attr("vehicles", "loaded")?;
        r.inserted = attr("vehicles", "inserted")?;
        r.running = attr("vehicles", "running")?;
        r.backlog = attr("vehicles", "waiting")?;
        r.teleports = attr("teleports", "total")?;
        r.collisions = attr("safety", "collisions")?;
        r.emergency_stops = attr("safety", "emergencyStops")?;
        r.emergency_braking = attr("safety", "emergencyBraking")?;
        if let Some(perf) = root.descendants().find(|n| n.has_tag_name("performance")) {
            if let Some(f) = perf.attribute("realTimeFactor") {
                r.real_time_factor = f.parse().ok();
            }
        }

        let exit_goal: BTreeMap<&str, usize> = src
            .arms
            .iter()
            .filter_map(|a| Some((a.exit.as_deref()?, a.goal?)))
            .collect();
        let entry_arm: BTreeMap<&str, &str> = src
            .arms
            .iter()
            .filter_map(|a| Some((a.entry.as_deref()?, a.name.as_str())))
            .collect();
        let trip = read_xml(tripinfo)?;
        let doc = parse_xml(tripinfo, &trip)?;
        let exit_arm: BTreeMap<&str, &str> = src
            .arms
            .iter()
            .filter_map(|a| Some((a.exit.as_deref()?, a.name.as_str())))
            .collect();
        for t in doc.descendants().filter(|n| n.has_tag_name("tripinfo")) {
            let id = t.attribute("id").unwrap_or("?");
            let waiting = parse_attr(tripinfo, t, "waitingTime")?;
            if waiting < 0.0 {
                return Err(attr_error(
                    tripinfo,
                    t,
                    format!("attribute 'waitingTime' is negative: {}", compact_num(waiting)),
                ));
            }
            r.max_waiting = r.max_waiting.max(waiting);
            // SUMO writes `arrival="-1"` for a vehicle still running (write-unfinished).
            let arrived = match t.attribute("arrival") {
                None => false,
                Some(_) => parse_attr(tripinfo, t, "arrival")? >= 0.0,
            };
            if !arrived {
                continue;
            }
            r.arrived += 1;
            let lane = t.attribute("arrivalLane").ok_or_else(|| ScenarioError::Parse {
                path: tripinfo.to_path_buf(),
                message: format!("tripinfo '{id}' has no arrivalLane"),
            })?;
            let arrival_edge = lane_edge(lane);
            match exit_goal.get(arrival_edge) {
                Some(g) => *r.arrived_per_goal.entry(*g).or_insert(0) += 1,
                None => r.arrived_elsewhere += 1,
            }
            let depart_lane = t.attribute("departLane").unwrap_or("");
            let origin = entry_arm.get(lane_edge(depart_lane)).copied().unwrap_or("?");
            let dest = exit_arm.get(arrival_edge).copied().unwrap_or("?");
            r.waiting_by_origin
                .entry(origin.to_string())
                .or_default()
                .add(waiting);
            r.waiting_by_od
                .entry(format!("{origin}>{dest}"))
                .or_default()
                .add(waiting);
        }
        if let Some(lc) = lanechange {
            let text = read_xml(lc)?;
            let doc = parse_xml(lc, &text)?;
            for c in doc.descendants().filter(|n| n.has_tag_name("change")) {
                r.lane_changes += 1;
                let to = c.attribute("to").unwrap_or("?").to_string();
                *r.lane_changes_to.entry(to).or_insert(0) += 1;
            }
        }
        Ok(r)
    }
}

/// The edge id of a lane id (`E2C_1` → `E2C`).
pub fn lane_edge(lane: &str) -> &str {
    match lane.rfind('_') {
        Some(i) => &lane[..i],
        None => lane,
    }
}

fn read_xml(path: &Path) -> Result<String, ScenarioError> {
    std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn parse_xml<'a>(path: &Path, text: &'a str) -> Result<roxmltree::Document<'a>, ScenarioError> {
    roxmltree::Document::parse(text).map_err(|e| ScenarioError::Parse {
        path: path.to_path_buf(),
        message: crate::util::xml_error_message(&e, text),
    })
}

/// An error about `node` of the file at `path`: `line N: <tag> message`.
fn attr_error(path: &Path, node: roxmltree::Node, message: String) -> ScenarioError {
    let pos = node.document().text_pos_at(node.range().start);
    ScenarioError::Parse {
        path: path.to_path_buf(),
        message: format!("line {}: <{}> {message}", pos.row, node.tag_name().name()),
    }
}

/// A count attribute (SUMO writes them as whole numbers): a non-negative integer; a negative,
/// fractional or non-numeric value is an error naming the file, line, element and attribute
/// (it was read as a number and cast, `-5` counting as 0 and `2.5` as 2).
fn parse_count(path: &Path, node: roxmltree::Node, name: &str) -> Result<u64, ScenarioError> {
    parse_attr(path, node, name)?;
    let v = node.attribute(name).unwrap_or_default();
    v.trim().parse::<u64>().map_err(|_| {
        attr_error(
            path,
            node,
            format!("attribute '{name}' is not a count (a whole number ≥ 0): '{v}'"),
        )
    })
}

fn parse_attr(path: &Path, node: roxmltree::Node, name: &str) -> Result<f64, ScenarioError> {
    let pos = node.document().text_pos_at(node.range().start);
    let v = node.attribute(name).ok_or_else(|| ScenarioError::Parse {
        path: path.to_path_buf(),
        message: format!(
            "line {}: <{}> has no attribute '{name}'",
            pos.row,
            node.tag_name().name()
        ),
    })?;
    v.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| ScenarioError::Parse {
            path: path.to_path_buf(),
            message: format!(
                "line {}: <{}> attribute '{name}' is not a number: '{v}'",
                pos.row,
                node.tag_name().name()
            ),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_steps_despite_rounding_and_not_between_steps() {
        // Whole numbers of 0.04 s steps, including sums and products that do not come out
        // exact in binary (0.12 / 0.04 = 2.9999999999999996), and long runs at short steps.
        for (d, dt, n) in [
            (0.12, 0.04, 3.0),
            (300.0, 0.04, 7500.0),
            (251.0 * 0.04, 0.04, 251.0),
            (0.04 + 0.04 + 0.04, 0.04, 3.0),
            (1e7, 0.001, 1e10),
            (0.3, 0.1, 3.0),
        ] {
            assert_eq!(whole_steps(d, dt), Some(n), "{d} / {dt}");
            assert!(check_whole_steps(d, dt).is_ok());
        }
        for (d, dt) in [(10.01, 0.04), (0.5, 0.04), (0.02, 0.04), (1e7 + 0.0005, 0.001)] {
            assert_eq!(whole_steps(d, dt), None, "{d} / {dt}");
            assert!(matches!(
                check_whole_steps(d, dt),
                Err(ScenarioError::NotWholeSteps { .. })
            ));
        }
        assert_eq!(whole_steps_around(10.01, 0.04), (10.0, 10.04));
        assert_eq!(whole_steps_around(0.02, 0.04), (0.0, 0.04));
        assert_eq!(
            check_whole_steps(10.01, 0.04).unwrap_err().to_string(),
            "duration 10.01 s is not a whole number of 0.04 s steps (a recording has one frame \
             per step): use 10 or 10.04 s"
        );
        // Under one step: 0 is no run, so only the step itself is suggested.
        assert_eq!(whole_steps_hint(0.02, 0.04), "0.04 s");
        assert!(check_whole_steps(0.02, 0.04)
            .unwrap_err()
            .to_string()
            .ends_with("use 0.04 s"));
    }

    #[test]
    fn density_zero_is_refused_as_a_run_without_traffic() {
        assert!(matches!(
            check_setting("density", 0.0),
            Err(ScenarioError::ZeroDensity)
        ));
        assert!(matches!(
            check_setting("density", -0.0),
            Err(ScenarioError::ZeroDensity)
        ));
        assert!(check_setting("density", 1e-3).is_ok());
        // 0 is a value of the other settings.
        assert!(check_setting("sigma", 0.0).is_ok() && check_setting("speed_dev", 0.0).is_ok());
        // A scenario's own density_scale (or a library caller's) is refused the same way.
        let s = crate::scenario::Scenario::by_name("t_junction").unwrap();
        let mut d = sumo_source(&s).unwrap().demand.as_ref().clone();
        validate_demand(&s, &d).unwrap();
        d.density_scale = 0.0;
        assert!(matches!(validate_demand(&s, &d), Err(ScenarioError::ZeroDensity)));
        // So is every arm at 0 veh/h; one arm at 0 is a demand.
        d.density_scale = 1.0;
        let arms: Vec<String> = sumo_source(&s)
            .unwrap()
            .arms
            .iter()
            .map(|a| a.name.clone())
            .collect();
        let mut rates: BTreeMap<String, f64> = arms.iter().map(|a| (a.clone(), 0.0)).collect();
        d.per_arm = Some(rates.clone());
        let e = validate_demand(&s, &d).unwrap_err();
        assert!(matches!(e, ScenarioError::NoTraffic { .. }), "{e:?}");
        assert!(e.to_string().contains("a run without traffic"), "{e}");
        rates.insert(arms[0].clone(), 100.0);
        d.per_arm = Some(rates);
        validate_demand(&s, &d).unwrap();
    }

    #[test]
    fn extreme_values_are_shown_short_in_messages() {
        // A setting of 1e308 (`--density 1e308`, `--sweep density=1e308`) was shown with all
        // 309 of its digits, and a rate of 1e-30 veh/h with 30 zeros.
        let e = check_setting("density", 1e308).unwrap_err().to_string();
        assert_eq!(e, "density 1e308 is outside [0, 1000]");
        let e = check_setting("sigma", -1e-300).unwrap_err().to_string();
        assert_eq!(e, "sigma -1e-300 is outside [0, 1]");
        assert_eq!(
            check_vehs_per_hour(1e300).unwrap_err().to_string(),
            "1e300 vehicles per hour is outside [0, 100000]"
        );
        let s = crate::scenario::Scenario::by_name("t_junction").unwrap();
        let d = sumo_source(&s).unwrap().demand.as_ref().clone();
        let arm = sumo_source(&s).unwrap().arms[0].name.clone();
        let with = |f: &dyn Fn(&mut DemandParams)| {
            let mut d = d.clone();
            f(&mut d);
            validate_demand(&s, &d).unwrap_err().to_string()
        };
        let e = with(&|d| d.per_arm = Some([(arm.clone(), 1e300)].into()));
        assert!(e.ends_with("got 1e300"), "{e}");
        let e = with(&|d| d.truck_share = 1e308);
        assert!(e.ends_with("got 1e308"), "{e}");
        let e = with(&|d| d.end = -1e300);
        assert!(e.contains("demand end (-1e300) must be after begin (0)"), "{e}");
        let mut tiny = d.clone();
        tiny.per_arm = Some([(arm.clone(), 1e-30)].into());
        let e = od_flows(&s, &tiny).unwrap_err().to_string();
        assert!(e.contains(": 6.2500000000000005e-31 veh/h is below"), "{e}");
        // Ordinary values read as before.
        assert_eq!(
            check_setting("density", 1500.0).unwrap_err().to_string(),
            "density 1500 is outside [0, 1000]"
        );
        assert_eq!(
            check_setting("density", 1e9).unwrap_err().to_string(),
            "density 1000000000 is outside [0, 1000]"
        );
    }

    #[test]
    fn num_formats_without_noise() {
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(3600.0), "3600");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(1.0 / 3.0), "0.333333");
    }

    #[test]
    fn strip_header_removes_first_comment_only() {
        let a = "<?xml?>\n<!-- generated on A -->\n<net><!-- x --></net>";
        assert_eq!(strip_net_header(a), "<net><!-- x --></net>");
    }

    #[test]
    fn stall_detector_measures_uninterrupted_standstill() {
        let mut d = StallDetector::new();
        d.observe(0.0, "a", 0.0);
        d.observe(10.0, "a", 0.05);
        d.observe(11.0, "a", 3.0);
        d.observe(12.0, "a", 0.0);
        d.observe(15.0, "a", 0.0);
        assert_eq!(d.longest(), (10.0, Some("a")));
        assert!(d.gridlocked(10.0));
        assert!(!d.gridlocked(10.5));
    }

    #[test]
    fn lane_edge_strips_index() {
        assert_eq!(lane_edge("E2C.-35_1"), "E2C.-35");
        assert_eq!(lane_edge(":C_3_0"), ":C_3");
    }
}
