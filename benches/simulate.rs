//! Benchmark: simulated seconds per wall (and CPU) second of `simulate_scenario` — SUMO in
//! process at 25 Hz, every vehicle recorded every step into inD tracks, goal counts — for each
//! scenario at its default density, plus the writing of the three CSV files. Baseline in the
//! same run: the same simulation only stepping SUMO (`step_only`, no snapshots, no recording);
//! the ratio recording-on / stepping-only is the cost of recording. The runs alternate, each
//! figure is the best of `GRIT_BENCH_REPS` (default 3) repetitions of `GRIT_BENCH_DURATION`
//! simulated seconds (default 300), seed 1. Target: ≥ 50× real time including the recording.
//!
//! Run: `cargo bench --bench simulate`.

use grit_sumo::scenario::Scenario;
use grit_sumo::simulate::{simulate_scenario, step_only, SimulateParams};
use std::time::Instant;

/// CPU time of this thread (s) from /proc/thread-self/schedstat (less disturbed by the other
/// processes of a shared machine than wall time); wall time if unavailable.
fn cpu_s() -> f64 {
    static START: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse::<f64>().ok()))
        .map(|ns| ns * 1e-9)
        .unwrap_or_else(|| START.get_or_init(Instant::now).elapsed().as_secs_f64())
}

fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let (w, c) = (Instant::now(), cpu_s());
    let r = f();
    (r, w.elapsed().as_secs_f64(), cpu_s() - c)
}

fn env_or(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` runs this as a smoke test.
    let quick = !std::env::args().any(|a| a == "--bench");
    let duration = if quick {
        10.0
    } else {
        env_or("GRIT_BENCH_DURATION", 300.0)
    };
    let reps = if quick {
        1
    } else {
        env_or("GRIT_BENCH_REPS", 3.0) as usize
    };
    println!("simulate benchmark: {duration} simulated s per run, best of {reps}, seed 1, default density");
    println!(
        "{:<20} {:>8} {:>9} {:>12} {:>12} {:>12} {:>12} {:>10}",
        "scenario",
        "tracks",
        "states",
        "rec sim/wall",
        "rec sim/cpu",
        "step sim/cpu",
        "+csv sim/cpu",
        "rec/step"
    );
    for name in [
        "t_junction",
        "crossroad_marked",
        "crossroad_unmarked",
        "roundabout",
    ] {
        let sc = Scenario::by_name(name).expect("scenario loads");
        let mut p = SimulateParams::for_scenario(&sc, 1).expect("SUMO scenario");
        p.duration = duration;
        let (mut rec_wall, mut rec_cpu, mut step_cpu, mut csv_cpu) =
            (f64::INFINITY, f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut sizes = (0, 0);
        for _ in 0..reps {
            let ((rec, summary), w, c) =
                timed(|| simulate_scenario(&sc, &p, |_, _| {}).expect("simulation runs"));
            rec_wall = rec_wall.min(w);
            rec_cpu = rec_cpu.min(c);
            sizes = (summary.tracks, summary.states);
            let dir = tempfile::tempdir().expect("temp dir");
            let (_, _, c) = timed(|| grit_sumo::data::write_recording(dir.path(), &rec).expect("written"));
            csv_cpu = csv_cpu.min(c);
            let (_, _, c) = timed(|| step_only(&sc, &p).expect("simulation runs"));
            step_cpu = step_cpu.min(c);
        }
        println!(
            "{:<20} {:>8} {:>9} {:>11.0}x {:>11.0}x {:>11.0}x {:>11.0}x {:>10.3}",
            name,
            sizes.0,
            sizes.1,
            duration / rec_wall,
            duration / rec_cpu,
            duration / step_cpu,
            duration / (rec_cpu + csv_cpu),
            rec_cpu / step_cpu
        );
    }
    println!("rec = simulate_scenario (SUMO + recording + goal counts); step = SUMO stepping only;");
    println!("+csv = rec plus write_recording; rec/step = CPU time ratio (cost of recording).");
}
