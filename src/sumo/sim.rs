//! The safe simulation handle over the C shim.

use super::ffi;
use super::SumoError;
use std::cell::Cell;
use std::collections::HashMap;
use std::ffi::{CStr, CString};
use std::marker::PhantomData;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// The default step length: 0.04 s, the 25 Hz frame rate of inD/rounD.
pub const DEFAULT_STEP_LENGTH: f64 = 0.04;

/// SUMO's `INVALID_DOUBLE_VALUE` (−2^30).
const INVALID: f64 = -1_073_741_824.0;

static RUNNING: AtomicBool = AtomicBool::new(false);

/// Turns a shim status into a `Result`, with SUMO's message on error.
pub(crate) fn check(status: i32) -> Result<(), SumoError> {
    if status == ffi::GRIT_OK as i32 {
        return Ok(());
    }
    // SAFETY: grit_last_error never returns null; the string lives until the next shim call.
    let msg = unsafe { CStr::from_ptr(ffi::grit_last_error()) }
        .to_string_lossy()
        .trim()
        .to_string();
    Err(SumoError::Sumo(msg))
}

fn cstring(s: &str, what: &str) -> Result<CString, SumoError> {
    CString::new(s).map_err(|_| SumoError::Config(format!("{what} {s:?} contains a NUL byte")))
}

/// Converts SUMO's navigation angle (degrees, 0 = north, clockwise) to a heading in radians in
/// the maths convention (0 = east, counter-clockwise), wrapped to (−π, π].
pub fn heading_from_sumo_angle(angle_deg: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI, TAU};
    let a = angle_deg.to_radians();
    let mut h = (FRAC_PI_2 - a + PI).rem_euclid(TAU) - PI;
    if h == -PI {
        h = PI;
    }
    h
}

/// The inverse of [`heading_from_sumo_angle`]: navigation degrees in [0, 360).
pub fn sumo_angle_from_heading(heading: f64) -> f64 {
    (90.0 - heading.to_degrees()).rem_euclid(360.0)
}

/// A typed SUMO configuration (the command line of one simulation).
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// The network (`.net.xml`).
    pub net: PathBuf,
    /// Route / flow files (`-r`, comma-joined).
    pub routes: Vec<PathBuf>,
    /// Random seed (`--seed`); SUMO's own default (23423) when `None`.
    pub seed: Option<u64>,
    /// Step length (s).
    pub step_length: f64,
    /// Begin time (s).
    pub begin: f64,
    /// End time (s); libsumo does not enforce it, see [`Simulation::reached_end`].
    pub end: Option<f64>,
    /// Teleporting of stuck vehicles; off (`--time-to-teleport -1`) by default.
    pub teleporting: bool,
    /// Silence SUMO's step log and warnings on stdout/stderr (default true).
    pub quiet: bool,
    /// Further SUMO arguments, appended last.
    pub extra_args: Vec<String>,
}

impl SimConfig {
    /// A configuration for `net` with the defaults: no routes, SUMO's default seed, 0.04 s
    /// steps, begin 0, no end, teleporting off, quiet.
    pub fn new(net: impl Into<PathBuf>) -> Self {
        SimConfig {
            net: net.into(),
            routes: Vec::new(),
            seed: None,
            step_length: DEFAULT_STEP_LENGTH,
            begin: 0.0,
            end: None,
            teleporting: false,
            quiet: true,
            extra_args: Vec::new(),
        }
    }

    /// Adds a route or flow file.
    pub fn route_file(mut self, path: impl Into<PathBuf>) -> Self {
        self.routes.push(path.into());
        self
    }

    /// Sets the random seed.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = Some(seed);
        self
    }

    /// Sets the step length (s).
    pub fn step_length(mut self, dt: f64) -> Self {
        self.step_length = dt;
        self
    }

    /// Sets the begin time (s).
    pub fn begin(mut self, t: f64) -> Self {
        self.begin = t;
        self
    }

    /// Sets the end time (s).
    pub fn end(mut self, t: f64) -> Self {
        self.end = Some(t);
        self
    }

    /// Turns SUMO's teleporting of stuck vehicles on or off.
    pub fn teleporting(mut self, on: bool) -> Self {
        self.teleporting = on;
        self
    }

    /// Silences (or not) SUMO's own log output.
    pub fn quiet(mut self, quiet: bool) -> Self {
        self.quiet = quiet;
        self
    }

    /// Appends one SUMO argument.
    pub fn arg(mut self, arg: impl Into<String>) -> Self {
        self.extra_args.push(arg.into());
        self
    }

    /// Appends SUMO arguments.
    pub fn args<I, S>(mut self, args: I) -> Self
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        self.extra_args.extend(args.into_iter().map(Into::into));
        self
    }

    /// Checks the configuration before SUMO sees it.
    pub fn validate(&self) -> Result<(), SumoError> {
        if !self.net.is_file() {
            return Err(SumoError::Config(format!(
                "network file {} {}",
                self.net.display(),
                crate::util::why_not_a_file(&self.net)
            )));
        }
        for r in &self.routes {
            if !r.is_file() {
                return Err(SumoError::Config(format!(
                    "route file {} {}",
                    r.display(),
                    crate::util::why_not_a_file(r)
                )));
            }
        }
        if !(self.step_length.is_finite() && self.step_length > 0.0) {
            return Err(SumoError::Config(format!(
                "step length must be a positive number, got {}",
                self.step_length
            )));
        }
        if !self.begin.is_finite() {
            return Err(SumoError::Config(format!(
                "begin time must be finite, got {}",
                self.begin
            )));
        }
        if let Some(end) = self.end {
            if !(end.is_finite() && end > self.begin) {
                return Err(SumoError::Config(format!(
                    "end time must be finite and after begin ({}), got {end}",
                    self.begin
                )));
            }
        }
        Ok(())
    }

    /// The SUMO command line (argv, `argv[0]` = "sumo") for this configuration.
    pub fn to_args(&self) -> Vec<String> {
        let mut a = vec!["sumo".to_string(), "-n".into(), self.net.display().to_string()];
        if !self.routes.is_empty() {
            a.push("-r".into());
            a.push(
                self.routes
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(","),
            );
        }
        if let Some(seed) = self.seed {
            a.push("--seed".into());
            a.push(seed.to_string());
        }
        a.extend(["--step-length".into(), format!("{}", self.step_length)]);
        a.extend(["--begin".into(), format!("{}", self.begin)]);
        if let Some(end) = self.end {
            a.extend(["--end".into(), format!("{end}")]);
        }
        if !self.teleporting {
            a.extend(["--time-to-teleport".into(), "-1".into()]);
        }
        if self.quiet {
            a.extend(
                [
                    "--no-step-log",
                    "true",
                    "--no-warnings",
                    "true",
                    "--duration-log.disable",
                    "true",
                    "--verbose",
                    "false",
                ]
                .map(String::from),
            );
        }
        a.extend(self.extra_args.iter().cloned());
        a
    }
}

/// An interned string (vehicle, lane, edge, type or class name) of one [`Simulation`]; resolve
/// it with [`Simulation::name`]. Equal names have equal symbols within one simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Sym(pub u32);

/// One vehicle's state in one step, in the project's conventions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleState {
    /// Vehicle id.
    pub id: Sym,
    /// Bounding-box centre x (m, network coordinates). SUMO reports the front bumper; this is
    /// `front − (length/2)·(cos heading, sin heading)`.
    pub x: f64,
    /// Bounding-box centre y (m).
    pub y: f64,
    /// Front-bumper x as SUMO reports it (m).
    pub front_x: f64,
    /// Front-bumper y (m).
    pub front_y: f64,
    /// Heading in radians, 0 = east, counter-clockwise, in (−π, π].
    pub heading: f64,
    /// Speed (m/s).
    pub speed: f64,
    /// Longitudinal acceleration (m/s²).
    pub accel: f64,
    /// Lateral speed (m/s, positive to the left).
    pub lat_speed: f64,
    /// Lane id, `None` when on no lane (free placement by moveToXY) or not read
    /// ([`SnapshotFields::Motion`]; likewise the other lane fields and `edge`).
    pub lane: Option<Sym>,
    /// Lane index (0 = outermost), `None` when on no lane.
    pub lane_index: Option<u32>,
    /// Position of the front bumper along the lane (m), `None` when on no lane.
    pub lane_pos: Option<f64>,
    /// Lateral offset from the lane centre (m, positive left), `None` when on no lane.
    pub lat_offset: Option<f64>,
    /// Edge id, `None` when on no edge.
    pub edge: Option<Sym>,
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
    /// SUMO vehicle class (`passenger`, `truck`, ...).
    pub vclass: Sym,
    /// Vehicle type id.
    pub vtype: Sym,
}

/// Which fields [`Simulation::snapshot_fields`] reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SnapshotFields {
    /// Every field of [`VehicleState`].
    #[default]
    All,
    /// Pose and motion only (position, heading, speed, acceleration, lateral speed, and the
    /// per-vehicle constants); the lane fields are `None`. What recordings and online GRIT
    /// need.
    Motion,
}

/// A reusable buffer for the state of every vehicle in one step.
#[derive(Debug, Clone, Default)]
pub struct Snapshot {
    /// Time (s) of this state as SUMO's own outputs (FCD, tripinfo departures) label it: the
    /// start of the step just taken, i.e. [`Simulation::time`] − step length. The snapshot
    /// after the first step is at the begin time.
    pub time: f64,
    /// All vehicles in the network, in SUMO's id order.
    pub vehicles: Vec<VehicleState>,
    /// Vehicles in the network whose position SUMO reported as invalid (left out of `vehicles`).
    pub invalid: usize,
    raw: Vec<ffi::GritVehicleRaw>,
}

impl Snapshot {
    /// Refills `vehicles` from the first `count` raw states, counting those SUMO reported
    /// without a valid position in `invalid`.
    fn fill_from_raw(&mut self, count: usize) {
        self.vehicles.clear();
        self.invalid = 0;
        for r in &self.raw[..count] {
            match VehicleState::from_raw(r) {
                Some(v) => self.vehicles.push(v),
                None => self.invalid += 1,
            }
        }
    }
}

fn opt(v: f64) -> Option<f64> {
    (v != INVALID && v.is_finite()).then_some(v)
}

impl VehicleState {
    fn from_raw(r: &ffi::GritVehicleRaw) -> Option<Self> {
        if r.x == INVALID || r.y == INVALID || !r.x.is_finite() || !r.y.is_finite() {
            return None;
        }
        let heading = heading_from_sumo_angle(r.angle);
        // SUMO's angle a (navigation) gives the direction (sin a, cos a) = (cos h, sin h).
        let a = r.angle.to_radians();
        let half = 0.5 * r.length;
        let x = r.x - half * a.sin();
        let y = r.y - half * a.cos();
        let on_lane = r.lane != 0;
        Some(VehicleState {
            id: Sym(r.id),
            x,
            y,
            front_x: r.x,
            front_y: r.y,
            heading,
            speed: r.speed,
            accel: r.accel,
            lat_speed: r.lat_speed,
            lane: on_lane.then_some(Sym(r.lane)),
            lane_index: if on_lane && r.lane_index >= 0 {
                Some(r.lane_index as u32)
            } else {
                None
            },
            lane_pos: if on_lane { opt(r.lane_pos) } else { None },
            lat_offset: if on_lane { opt(r.lat_pos) } else { None },
            edge: (r.edge != 0).then_some(Sym(r.edge)),
            length: r.length,
            width: r.width,
            vclass: Sym(r.vclass),
            vtype: Sym(r.vtype),
        })
    }
}

/// State of one vehicle read with SUMO's individual getters (raw SUMO conventions); for
/// cross-checks against [`Simulation::snapshot`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GetterState {
    /// `Vehicle::getPosition` x (front bumper).
    pub x: f64,
    /// `Vehicle::getPosition` y.
    pub y: f64,
    /// `Vehicle::getAngle` (navigation degrees).
    pub angle: f64,
    /// `Vehicle::getSpeed`.
    pub speed: f64,
    /// `Vehicle::getAcceleration`.
    pub accel: f64,
    /// `Vehicle::getLateralSpeed`.
    pub lat_speed: f64,
    /// `Vehicle::getLanePosition`.
    pub lane_pos: f64,
    /// `Vehicle::getLength`.
    pub length: f64,
    /// `Vehicle::getWidth`.
    pub width: f64,
}

/// Totals since the start of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counters {
    /// Steps taken.
    pub steps: u64,
    /// Vehicles inserted.
    pub departed: u64,
    /// Vehicles arrived.
    pub arrived: u64,
    /// Teleports started.
    pub teleports: u64,
}

/// The one running SUMO simulation of this process (RAII: closed on drop, which flushes SUMO's
/// outputs). Not `Sync`: libsumo must not be called concurrently.
#[derive(Debug)]
pub struct Simulation {
    strings: Vec<String>,
    ids: Vec<u32>,
    lengths: HashMap<String, f64>,
    end: Option<f64>,
    step_length: f64,
    delta_t: f64,
    closed: bool,
    _not_sync: PhantomData<Cell<()>>,
}

impl Simulation {
    /// Starts SUMO with `config`. Fails with [`SumoError::AlreadyRunning`] while another
    /// simulation of this process is alive, with [`SumoError::Config`] for a missing file, and
    /// with SUMO's own message (from its error log) when SUMO refuses the inputs.
    pub fn start(config: &SimConfig) -> Result<Self, SumoError> {
        config.validate()?;
        Self::start_args(&config.to_args(), config.end, config.step_length).map_err(|e| match e {
            SumoError::Sumo(m) => {
                let routes: Vec<String> = config.routes.iter().map(|r| r.display().to_string()).collect();
                let routes = if routes.is_empty() {
                    String::new()
                } else {
                    format!(" and routes {}", routes.join(", "))
                };
                SumoError::Sumo(format!(
                    "starting with network {}{routes}: {m}",
                    config.net.display()
                ))
            }
            other => other,
        })
    }

    /// Starts SUMO with a raw command line (`argv[0]` is ignored); `end` and `step_length` are
    /// what the command line says (used by [`Simulation::reached_end`]).
    pub fn start_args(args: &[String], end: Option<f64>, step_length: f64) -> Result<Self, SumoError> {
        if RUNNING
            .compare_exchange(false, true, Ordering::SeqCst, Ordering::SeqCst)
            .is_err()
        {
            return Err(SumoError::AlreadyRunning);
        }
        // From here on RUNNING is ours; `sim` releases it on drop, also on the error paths.
        let mut sim = Simulation {
            strings: vec![String::new()],
            ids: Vec::new(),
            lengths: HashMap::new(),
            end,
            step_length,
            delta_t: step_length,
            closed: true,
            _not_sync: PhantomData,
        };
        let c_args = args
            .iter()
            .map(|a| cstring(a, "SUMO argument"))
            .collect::<Result<Vec<_>, _>>()?;
        let ptrs: Vec<*const std::os::raw::c_char> = c_args.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: ptrs holds argc valid NUL-terminated strings that outlive the call.
        let status = unsafe { ffi::grit_start(ptrs.as_ptr(), ptrs.len()) };
        if let Err(e) = check(status) {
            // SAFETY: plain call; closes whatever half-loaded state SUMO kept.
            unsafe { ffi::grit_close() };
            return Err(e);
        }
        sim.closed = false;
        sim.delta_t = sim.delta_t()?;
        Ok(sim)
    }

    /// True while a simulation is alive in this process.
    pub fn is_running() -> bool {
        RUNNING.load(Ordering::SeqCst)
    }

    /// Advances one step.
    pub fn step(&mut self) -> Result<(), SumoError> {
        // SAFETY: plain call into the shim.
        let status = unsafe { ffi::grit_step() };
        check(status)
    }

    /// Current simulation time (s).
    pub fn time(&self) -> Result<f64, SumoError> {
        let mut t = 0.0;
        // SAFETY: valid output pointer.
        check(unsafe { ffi::grit_time(&mut t) })?;
        Ok(t)
    }

    /// The step length (s) SUMO uses.
    pub fn delta_t(&self) -> Result<f64, SumoError> {
        let mut t = 0.0;
        // SAFETY: valid output pointer.
        check(unsafe { ffi::grit_delta_t(&mut t) })?;
        Ok(t)
    }

    /// The configured end time, if any.
    pub fn end_time(&self) -> Option<f64> {
        self.end
    }

    /// True once the configured end time is reached (libsumo itself does not stop at `--end`),
    /// or, without an end time, once no vehicles are running or waiting.
    pub fn reached_end(&self) -> Result<bool, SumoError> {
        match self.end {
            Some(end) => Ok(self.time()? >= end - 0.5 * self.step_length),
            None => Ok(self.min_expected()? == 0),
        }
    }

    /// Vehicles running plus waiting to be inserted.
    pub fn min_expected(&self) -> Result<usize, SumoError> {
        let mut n = 0i32;
        // SAFETY: valid output pointer.
        check(unsafe { ffi::grit_min_expected(&mut n) })?;
        Ok(n.max(0) as usize)
    }

    /// Number of vehicles in the network now.
    pub fn vehicle_count(&self) -> Result<usize, SumoError> {
        let mut n = 0usize;
        // SAFETY: valid output pointer.
        check(unsafe { ffi::grit_vehicle_count(&mut n) })?;
        Ok(n)
    }

    /// Totals since the start (steps, inserted, arrived, teleports).
    pub fn counters(&self) -> Result<Counters, SumoError> {
        let mut c = ffi::GritCounters {
            steps: 0,
            departed: 0,
            arrived: 0,
            teleports: 0,
        };
        // SAFETY: valid output pointer.
        check(unsafe { ffi::grit_counters(&mut c) })?;
        Ok(Counters {
            steps: c.steps,
            departed: c.departed,
            arrived: c.arrived,
            teleports: c.teleports,
        })
    }

    /// Brings the local copy of the shim's string table up to date.
    fn sync_strings(&mut self) -> Result<(), SumoError> {
        let mut n = 0usize;
        // SAFETY: valid output pointer.
        check(unsafe { ffi::grit_string_count(&mut n) })?;
        while self.strings.len() < n {
            let mut ptr: *const std::os::raw::c_char = std::ptr::null();
            let mut len = 0usize;
            let i = self.strings.len() as u32;
            // SAFETY: valid output pointers; index < count.
            check(unsafe { ffi::grit_string(i, &mut ptr, &mut len) })?;
            // SAFETY: the shim returned `len` readable bytes at `ptr`, valid until the next call.
            let bytes = unsafe { std::slice::from_raw_parts(ptr as *const u8, len) };
            self.strings.push(String::from_utf8_lossy(bytes).into_owned());
        }
        Ok(())
    }

    /// Every interned name of this simulation, indexed by [`Sym`] (the table only grows).
    pub fn symbol_names(&self) -> &[String] {
        &self.strings
    }

    /// The name behind an interned symbol of this simulation ("" for an unknown symbol).
    pub fn name(&self, sym: Sym) -> &str {
        self.strings.get(sym.0 as usize).map(String::as_str).unwrap_or("")
    }

    /// The symbol of a name, if this simulation has reported it.
    pub fn lookup(&self, name: &str) -> Option<Sym> {
        self.strings.iter().position(|s| s == name).map(|i| Sym(i as u32))
    }

    /// All interned names, indexed by [`Sym`].
    pub fn strings(&self) -> &[String] {
        &self.strings
    }

    /// Fills `snap` with the state of every vehicle now in the network (one FFI call for all
    /// vehicles), reusing its buffers: every field ([`SnapshotFields::All`]).
    pub fn snapshot(&mut self, snap: &mut Snapshot) -> Result<(), SumoError> {
        self.snapshot_fields(snap, SnapshotFields::All)
    }

    /// [`Self::snapshot`] reading only `fields`: with [`SnapshotFields::Motion`] the lane
    /// fields of every [`VehicleState`] (`lane`, `lane_index`, `lane_pos`, `lat_offset`,
    /// `edge`) are `None`, and the five libsumo getters behind them are not called (half of
    /// the getters per vehicle). The other fields are the same as with [`Self::snapshot`].
    pub fn snapshot_fields(&mut self, snap: &mut Snapshot, fields: SnapshotFields) -> Result<(), SumoError> {
        let bits = match fields {
            SnapshotFields::All => ffi::GRIT_FIELDS_MOTION | ffi::GRIT_FIELDS_LANE,
            SnapshotFields::Motion => ffi::GRIT_FIELDS_MOTION,
        };
        // The buffer only grows; when SUMO has more vehicles than it holds, the shim says how
        // many (GRIT_ERR_BUFFER, nothing filled) and the call is repeated once.
        if snap.raw.is_empty() {
            snap.raw.resize(16, zero_raw());
        }
        let count = loop {
            let mut n = 0usize;
            // SAFETY: snap.raw has snap.raw.len() writable elements.
            let status = unsafe { ffi::grit_snapshot(snap.raw.as_mut_ptr(), snap.raw.len(), &mut n, bits) };
            if status == ffi::GRIT_ERR_BUFFER as i32 {
                snap.raw.resize(n.max(snap.raw.len()) * 2, zero_raw());
                continue;
            }
            check(status)?;
            break n;
        };
        self.sync_strings()?;
        // SUMO keeps time in whole milliseconds.
        snap.time = ((self.time()? - self.delta_t) * 1000.0).round() / 1000.0;
        snap.fill_from_raw(count);
        Ok(())
    }

    fn id_list(&mut self, which: ffi::GritIdList) -> Result<Vec<String>, SumoError> {
        loop {
            let mut n = 0usize;
            let cap = self.ids.len();
            // SAFETY: self.ids has cap writable elements.
            let status = unsafe { ffi::grit_ids(which, self.ids.as_mut_ptr(), cap, &mut n) };
            if status == ffi::GRIT_ERR_BUFFER as i32 {
                self.ids.resize(n, 0);
                continue;
            }
            check(status)?;
            self.sync_strings()?;
            return Ok(self.ids[..n]
                .iter()
                .map(|&i| self.strings[i as usize].clone())
                .collect());
        }
    }

    /// Vehicles inserted in the last step.
    pub fn departed_ids(&mut self) -> Result<Vec<String>, SumoError> {
        self.id_list(ffi::GRIT_IDS_DEPARTED)
    }

    /// Vehicles that arrived (left the network) in the last step.
    pub fn arrived_ids(&mut self) -> Result<Vec<String>, SumoError> {
        self.id_list(ffi::GRIT_IDS_ARRIVED)
    }

    /// Vehicles that started teleporting in the last step.
    pub fn teleported_ids(&mut self) -> Result<Vec<String>, SumoError> {
        self.id_list(ffi::GRIT_IDS_TELEPORT_STARTED)
    }

    /// Vehicles in the network now.
    pub fn vehicle_ids(&mut self) -> Result<Vec<String>, SumoError> {
        self.id_list(ffi::GRIT_IDS_RUNNING)
    }

    /// Reads one vehicle with SUMO's separate getters (slow; for cross-checks).
    pub fn getter_state(&self, id: &str) -> Result<GetterState, SumoError> {
        let c = cstring(id, "vehicle id")?;
        let mut out = ffi::GritVehicleCheck {
            x: 0.0,
            y: 0.0,
            angle: 0.0,
            speed: 0.0,
            accel: 0.0,
            lat_speed: 0.0,
            lane_pos: 0.0,
            length: 0.0,
            width: 0.0,
        };
        // SAFETY: valid C string and output pointer.
        check(unsafe { ffi::grit_vehicle_check(c.as_ptr(), &mut out) })?;
        Ok(GetterState {
            x: out.x,
            y: out.y,
            angle: out.angle,
            speed: out.speed,
            accel: out.accel,
            lat_speed: out.lat_speed,
            lane_pos: out.lane_pos,
            length: out.length,
            width: out.width,
        })
    }

    /// Adds an externally driven vehicle (co-simulation): a route over `edges` and a vehicle of
    /// type `vtype` (SUMO's default type when `None`) departing now, with speed and lane-change
    /// modes 0 so that it goes exactly where [`Simulation::move_to_pose`] puts it.
    pub fn add_external_vehicle(
        &mut self,
        id: &str,
        edges: &[&str],
        vtype: Option<&str>,
    ) -> Result<(), SumoError> {
        if edges.is_empty() {
            return Err(SumoError::Config(format!("vehicle {id}: empty route")));
        }
        let cid = cstring(id, "vehicle id")?;
        let route = cstring(&format!("grit_route_{id}"), "route id")?;
        let c_edges = edges
            .iter()
            .map(|e| cstring(e, "edge id"))
            .collect::<Result<Vec<_>, _>>()?;
        let ptrs: Vec<*const std::os::raw::c_char> = c_edges.iter().map(|c| c.as_ptr()).collect();
        let vt = cstring(vtype.unwrap_or(""), "vehicle type")?;
        // SAFETY: all pointers are valid NUL-terminated strings that outlive the call.
        let status = unsafe {
            ffi::grit_add_vehicle(
                cid.as_ptr(),
                route.as_ptr(),
                ptrs.as_ptr(),
                ptrs.len(),
                vt.as_ptr(),
                1,
            )
        };
        check(status)
    }

    /// Places vehicle `id` for the next step with its **centre** at (x, y) and the given
    /// heading (radians, maths convention): converted to SUMO's front bumper and navigation
    /// angle, then `moveToXY(id, "", -1, x, y, angle, keepRoute = 2)` (free placement). Call it
    /// every step before [`Simulation::step`].
    pub fn move_to_pose(&mut self, id: &str, x: f64, y: f64, heading: f64) -> Result<(), SumoError> {
        if !(x.is_finite() && y.is_finite() && heading.is_finite()) {
            return Err(SumoError::Config(format!(
                "vehicle {id}: pose ({x}, {y}, {heading}) is not finite"
            )));
        }
        let cid = cstring(id, "vehicle id")?;
        let length = match self.lengths.get(id) {
            Some(&l) => l,
            None => {
                let mut l = 0.0;
                // SAFETY: valid C string and output pointer.
                let status = unsafe { ffi::grit_vehicle_length(cid.as_ptr(), &mut l) };
                check(status)?;
                self.lengths.insert(id.to_string(), l);
                l
            }
        };
        let fx = x + 0.5 * length * heading.cos();
        let fy = y + 0.5 * length * heading.sin();
        let angle = sumo_angle_from_heading(heading);
        let empty = c"";
        // SAFETY: valid C strings.
        let status = unsafe { ffi::grit_move_to_xy(cid.as_ptr(), empty.as_ptr(), -1, fx, fy, angle, 2) };
        check(status)
    }

    /// Runs the pure-C++ benchmark loop (see `grit_bench_cpp_loop` in the shim): `steps` steps
    /// reading every vehicle each step without crossing into Rust. Returns (checksum, number
    /// of vehicle states read).
    pub fn bench_cpp_loop(&mut self, steps: u64) -> Result<(f64, u64), SumoError> {
        let mut sum = 0.0;
        let mut n = 0u64;
        // SAFETY: valid output pointers.
        let status = unsafe { ffi::grit_bench_cpp_loop(steps, &mut sum, &mut n) };
        check(status)?;
        Ok((sum, n))
    }

    /// Closes SUMO (flushing its outputs) and reports an error SUMO raises while closing.
    /// Dropping the handle closes it too, ignoring such an error.
    pub fn close(mut self) -> Result<(), SumoError> {
        self.close_inner()
    }

    fn close_inner(&mut self) -> Result<(), SumoError> {
        if self.closed {
            return Ok(());
        }
        self.closed = true;
        // SAFETY: plain call; safe when nothing is loaded.
        check(unsafe { ffi::grit_close() })
    }
}

impl Drop for Simulation {
    fn drop(&mut self) {
        if let Err(e) = self.close_inner() {
            tracing::warn!("closing SUMO: {e}");
        }
        RUNNING.store(false, Ordering::SeqCst);
    }
}

fn zero_raw() -> ffi::GritVehicleRaw {
    ffi::GritVehicleRaw {
        id: 0,
        lane: 0,
        edge: 0,
        vtype: 0,
        vclass: 0,
        lane_index: 0,
        x: 0.0,
        y: 0.0,
        angle: 0.0,
        speed: 0.0,
        accel: 0.0,
        lat_speed: 0.0,
        lane_pos: 0.0,
        lat_pos: 0.0,
        length: 0.0,
        width: 0.0,
    }
}

/// Reads a file as text for error messages, tagging errors with the path.
pub(crate) fn read_text(path: &Path) -> Result<String, SumoError> {
    std::fs::read_to_string(path).map_err(|e| SumoError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn heading_conversion() {
        assert!((heading_from_sumo_angle(90.0) - 0.0).abs() < 1e-12); // east
        assert!((heading_from_sumo_angle(0.0) - FRAC_PI_2).abs() < 1e-12); // north
        assert!((heading_from_sumo_angle(180.0) + FRAC_PI_2).abs() < 1e-12); // south
        assert!((heading_from_sumo_angle(270.0) - PI).abs() < 1e-12); // west → +π
        assert!((heading_from_sumo_angle(45.0) - PI / 4.0).abs() < 1e-12); // north-east
        for a in [0.0, 13.0, 90.0, 181.5, 359.0] {
            let back = sumo_angle_from_heading(heading_from_sumo_angle(a));
            assert!((back - a).abs() < 1e-9, "{a} -> {back}");
        }
    }

    #[test]
    fn config_args_and_validation() {
        let c = SimConfig::new("net.xml")
            .route_file("a.rou.xml")
            .route_file("b.rou.xml")
            .seed(3)
            .end(10.0);
        let a = c.to_args();
        let s = a.join(" ");
        assert!(
            s.contains("-n net.xml -r a.rou.xml,b.rou.xml --seed 3 --step-length 0.04 --begin 0 --end 10")
        );
        assert!(s.contains("--time-to-teleport -1"));
        assert!(!SimConfig::new("net.xml")
            .teleporting(true)
            .to_args()
            .join(" ")
            .contains("time-to-teleport"));
        match SimConfig::new("/nonexistent/x.net.xml").validate() {
            Err(SumoError::Config(m)) => assert!(m.contains("/nonexistent/x.net.xml"), "{m}"),
            other => panic!("{other:?}"),
        }
        // Times: the step length positive and finite, begin finite, end finite and after begin.
        let net = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/sumo/tjunction.net.xml");
        let ok = SimConfig::new(net).begin(2.0).end(2.04);
        assert!(ok.validate().is_ok());
        for bad in [
            SimConfig::new(net).end(f64::INFINITY),
            SimConfig::new(net).end(f64::NAN),
            SimConfig::new(net).begin(2.0).end(2.0),
            SimConfig::new(net).begin(f64::NEG_INFINITY),
            SimConfig::new(net).step_length(0.0),
            SimConfig::new(net).step_length(f64::INFINITY),
        ] {
            assert!(matches!(bad.validate(), Err(SumoError::Config(_))), "{bad:?}");
        }
    }

    fn raw() -> ffi::GritVehicleRaw {
        ffi::GritVehicleRaw {
            id: 1,
            lane: 2,
            edge: 3,
            vtype: 4,
            vclass: 5,
            lane_index: 1,
            x: 10.0,
            y: 20.0,
            angle: 90.0,
            speed: 5.0,
            accel: 0.5,
            lat_speed: 0.0,
            lane_pos: 12.0,
            lat_pos: -0.25,
            length: 4.0,
            width: 1.8,
        }
    }

    #[test]
    fn a_snapshot_counts_vehicles_without_a_valid_position_and_keeps_the_rest() {
        let mut snap = Snapshot {
            raw: vec![
                raw(),
                ffi::GritVehicleRaw { x: INVALID, ..raw() },
                ffi::GritVehicleRaw { y: INVALID, ..raw() },
                ffi::GritVehicleRaw { id: 9, ..raw() },
                ffi::GritVehicleRaw { id: 10, ..raw() },
            ],
            ..Snapshot::default()
        };
        for _ in 0..2 {
            // Only the first `count` states are read; a refill starts afresh.
            snap.fill_from_raw(4);
            let ids: Vec<u32> = snap.vehicles.iter().map(|v| v.id.0).collect();
            assert_eq!((ids, snap.invalid), (vec![1, 9], 2));
        }
        snap.fill_from_raw(1);
        assert_eq!((snap.vehicles.len(), snap.invalid), (1, 0));
    }

    #[test]
    fn raw_states_become_centre_positions_and_sumo_s_invalid_value_none() {
        // Heading east, 4 m long: the centre is 2 m behind the front bumper.
        let v = VehicleState::from_raw(&raw()).unwrap();
        assert!((v.x - 8.0).abs() < 1e-12 && (v.y - 20.0).abs() < 1e-12, "{v:?}");
        assert_eq!((v.front_x, v.front_y), (10.0, 20.0));
        assert_eq!(
            (v.lane, v.lane_index, v.edge),
            (Some(Sym(2)), Some(1), Some(Sym(3)))
        );
        assert_eq!((v.lane_pos, v.lat_offset), (Some(12.0), Some(-0.25)));
        // SUMO's INVALID_DOUBLE_VALUE is −2^30 (−1073741824): such a position drops the vehicle,
        // such a lane position is None; +2^30 is a valid (if far) value.
        assert_eq!(INVALID, -1_073_741_824.0);
        for (x, y) in [
            (INVALID, 0.0),
            (0.0, INVALID),
            (f64::NAN, 0.0),
            (0.0, f64::INFINITY),
        ] {
            assert!(VehicleState::from_raw(&ffi::GritVehicleRaw { x, y, ..raw() }).is_none());
        }
        let far = VehicleState::from_raw(&ffi::GritVehicleRaw {
            x: 1_073_741_824.0,
            lane_pos: INVALID,
            lat_pos: f64::NAN,
            ..raw()
        })
        .unwrap();
        assert_eq!((far.lane_pos, far.lat_offset), (None, None));
        assert_eq!(
            VehicleState::from_raw(&ffi::GritVehicleRaw {
                lane_pos: -INVALID,
                ..raw()
            })
            .unwrap()
            .lane_pos,
            Some(-INVALID)
        );
        // Off any lane (moveToXY free placement): no lane fields.
        let off = VehicleState::from_raw(&ffi::GritVehicleRaw {
            lane: 0,
            edge: 0,
            ..raw()
        })
        .unwrap();
        assert_eq!(
            (off.lane, off.lane_index, off.lane_pos, off.lat_offset, off.edge),
            (None, None, None, None, None)
        );
        let no_index = VehicleState::from_raw(&ffi::GritVehicleRaw {
            lane_index: -1_073_741_824,
            ..raw()
        })
        .unwrap();
        assert_eq!(no_index.lane_index, None);
    }
}
