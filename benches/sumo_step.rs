//! Benchmark: read every vehicle's state after every step, through the Rust API
//! (`Simulation::step` + `Simulation::snapshot`, i.e. Rust → C shim → libsumo, with interning
//! and the centre/heading conversion in Rust) and through the same loop in plain C++ inside the
//! shim (`grit_bench_cpp_loop`: the same getters and the same conversion, no FFI crossing).
//! Both run in this one process, one simulation at a time, alternating, on the T-junction with
//! dense demand. Prints the wall times, the per-vehicle costs and the ratio Rust / C++.
//!
//! Run: `cargo bench --bench sumo_step` (env `GRIT_BENCH_STEPS`, `GRIT_BENCH_REPS`).

use grit_sumo::sumo::{SimConfig, Simulation, Snapshot, SnapshotFields};
use std::path::PathBuf;
use std::time::Instant;

fn config() -> SimConfig {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/sumo");
    SimConfig::new(d.join("tjunction.net.xml"))
        .route_file(d.join("tjunction_dense.rou.xml"))
        .seed(1)
}

/// CPU time of this thread (ns) from /proc/thread-self/schedstat (time on the CPU), which other
/// processes on the shared machine disturb far less than wall time; wall time if unavailable.
fn cpu_ns() -> f64 {
    static START: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse::<f64>().ok()))
        .unwrap_or_else(|| START.get_or_init(Instant::now).elapsed().as_nanos() as f64)
}

/// A timer measuring (wall s, CPU s).
struct Timer(Instant, f64);

impl Timer {
    fn start() -> Self {
        Timer(Instant::now(), cpu_ns())
    }
    fn stop(&self) -> (f64, f64) {
        (self.0.elapsed().as_secs_f64(), (cpu_ns() - self.1) * 1e-9)
    }
}

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Steps only (no reads): the simulation's own cost.
fn step_only(steps: u64) -> (f64, f64) {
    let mut sim = Simulation::start(&config()).expect("start");
    let t = Timer::start();
    for _ in 0..steps {
        sim.step().expect("step");
    }
    t.stop()
}

/// The Rust API loop. Returns ((wall s, CPU s), checksum, vehicle states).
fn rust_loop(steps: u64) -> ((f64, f64), f64, u64) {
    let mut sim = Simulation::start(&config()).expect("start");
    let mut snap = Snapshot::default();
    let mut sum = 0.0;
    let mut n = 0u64;
    let t = Timer::start();
    for _ in 0..steps {
        sim.step().expect("step");
        sim.snapshot(&mut snap).expect("snapshot");
        for v in &snap.vehicles {
            sum += v.x + v.y + v.heading + v.speed + v.accel + v.lat_speed + v.lane_pos.unwrap_or(0.0);
        }
        n += snap.vehicles.len() as u64;
    }
    (t.stop(), sum, n)
}

/// The Rust API loop reading pose and motion only (`SnapshotFields::Motion`, what recordings
/// and online GRIT read). Returns ((wall s, CPU s), vehicle states).
fn motion_loop(steps: u64) -> ((f64, f64), u64) {
    let mut sim = Simulation::start(&config()).expect("start");
    let mut snap = Snapshot::default();
    let mut n = 0u64;
    let t = Timer::start();
    for _ in 0..steps {
        sim.step().expect("step");
        sim.snapshot_fields(&mut snap, SnapshotFields::Motion)
            .expect("snapshot");
        n += snap.vehicles.len() as u64;
    }
    (t.stop(), n)
}

/// The C++ loop inside the shim. Returns ((wall s, CPU s), checksum, vehicle states).
fn cpp_loop(steps: u64) -> ((f64, f64), f64, u64) {
    let mut sim = Simulation::start(&config()).expect("start");
    let t = Timer::start();
    let (sum, n) = sim.bench_cpp_loop(steps).expect("C++ loop");
    (t.stop(), sum, n)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` runs this too (then with few steps).
    let quick = std::env::args().all(|a| a != "--bench");
    let steps = env_u64("GRIT_BENCH_STEPS", if quick { 200 } else { 5000 });
    let reps = env_u64("GRIT_BENCH_REPS", if quick { 1 } else { 7 }) as usize;
    let (mut t_step, mut t_rust, mut t_cpp, mut t_motion) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut states = 0;
    for rep in 0..reps {
        // Alternate the order so that drifts of the shared machine hit both alike.
        let (r, c) = if rep % 2 == 0 {
            let r = rust_loop(steps);
            (r, cpp_loop(steps))
        } else {
            let c = cpp_loop(steps);
            (rust_loop(steps), c)
        };
        assert_eq!(r.2, c.2, "both loops read the same vehicle states");
        assert!(
            (r.1 - c.1).abs() <= 1e-9 * r.1.abs().max(1.0),
            "checksums differ: Rust {} vs C++ {}",
            r.1,
            c.1
        );
        states = r.2;
        t_rust.push(r.0);
        t_cpp.push(c.0);
        t_step.push(step_only(steps));
        let m = motion_loop(steps);
        assert_eq!(m.1, r.2, "the motion-only read sees the same vehicles");
        t_motion.push(m.0);
    }
    let wall = |v: &[(f64, f64)]| median(v.iter().map(|x| x.0).collect());
    let cpu = |v: &[(f64, f64)]| min(&v.iter().map(|x| x.1).collect::<Vec<_>>());
    println!(
        "sumo_step: {steps} steps x {reps} reps, {states} vehicle states per run ({:.1} vehicles/step)",
        states as f64 / steps as f64
    );
    for (label, f) in [
        ("CPU time, min of reps", &cpu as &dyn Fn(&[(f64, f64)]) -> f64),
        ("wall time, median", &wall),
    ] {
        let (s, r, c, m) = (f(&t_step), f(&t_rust), f(&t_cpp), f(&t_motion));
        let per = |t: f64| (t - s).max(0.0) / states.max(1) as f64 * 1e9;
        println!("  [{label}]");
        println!("    step only (no reads):           {:8.1} ms", s * 1e3);
        println!(
            "    C++ loop (libsumo getters):     {:8.1} ms  ({:.0} ns per vehicle-state read)",
            c * 1e3,
            per(c)
        );
        println!(
            "    Rust API (step + snapshot):     {:8.1} ms  ({:.0} ns per vehicle-state read)",
            r * 1e3,
            per(r)
        );
        println!(
            "    ratio Rust / C++ (whole loop):  {:8.3}  (target <= 1.10)",
            r / c
        );
        if c > s {
            println!(
                "    ratio of read overheads:        {:8.3}  ((Rust - step) / (C++ - step))",
                (r - s) / (c - s)
            );
        }
        println!(
            "    Rust API, pose and motion only: {:8.1} ms  ({:.0} ns per vehicle-state read)",
            m * 1e3,
            per(m)
        );
        if r > s {
            println!(
                "    motion-only / full read:        {:8.3}  ((motion - step) / (Rust - step))",
                (m - s) / (r - s)
            );
        }
    }
}
