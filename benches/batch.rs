//! `grit batch` throughput: the same batch of 8 simulate jobs on 1 worker and on 2 workers, in
//! one run, alternating (1, 2, 1, 2, ...) so both see the same machine load. Prints the wall
//! times, the speed-up (target ≥ 1.8× on 2 workers) and the load average, because on a shared
//! machine the figure is only as good as the idle cores. Whole-process runs (spawn, SUMO start,
//! recording written), so timed by hand rather than with divan's per-iteration sampling.
//!
//! `cargo bench --bench batch` (env `GRIT_BATCH_BENCH_ROUNDS`, default 3; `..._DURATION`,
//! simulated seconds per job, default 600).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

const GRIT: &str = env!("CARGO_BIN_EXE_grit");

fn loadavg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "n/a".into())
}

/// Wall seconds of the batch, and the sum of its jobs' wall seconds (from `summary.json`).
fn run(manifest: &Path, out: &Path, workers: usize) -> (f64, f64) {
    if out.exists() {
        std::fs::remove_dir_all(out).expect("clear the output");
    }
    let t0 = Instant::now();
    let o = Command::new(GRIT)
        .args([
            "batch",
            manifest.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(["--workers", &workers.to_string()])
        .env("CI", "1")
        .output()
        .expect("grit runs");
    let wall = t0.elapsed().as_secs_f64();
    assert!(
        o.status.success(),
        "grit batch failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary.json"))
            .expect("summary.json parses");
    (wall, summary["job_wall_s"].as_f64().unwrap_or(f64::NAN))
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    let rounds: usize = std::env::var("GRIT_BATCH_BENCH_ROUNDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let duration: f64 = std::env::var("GRIT_BATCH_BENCH_DURATION")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(600.0);
    let tmp = tempfile::tempdir().expect("temp dir");
    let manifest = tmp.path().join("bench.toml");
    std::fs::write(
        &manifest,
        format!(
            "base_seed = 1\n[[jobs]]\nname = \"b\"\nkind = \"simulate\"\nscenario = \"t_junction\"\n\
             replicates = 8\n[jobs.params]\nduration = {duration}\n"
        ),
    )
    .expect("write the manifest");
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    println!("batch of 8 simulate jobs (t_junction, {duration} s each), {rounds} rounds, {cores} cores");
    // Warm-up (page cache, first SUMO start).
    let _ = run(&manifest, &tmp.path().join("warm"), 2);
    let (mut one, mut two) = (Vec::new(), Vec::new());
    for r in 0..rounds {
        let l = loadavg();
        let (a, ja) = run(&manifest, &tmp.path().join("one"), 1);
        let (b, jb) = run(&manifest, &tmp.path().join("two"), 2);
        // With 2 idle cores a job takes as long on 2 workers as on 1 (ratio ~1); a ratio near
        // 2 means the two workers shared about one core's worth of CPU.
        println!(
            "round {r}: 1 worker {a:7.3} s   2 workers {b:7.3} s   speed-up {:.2}x   \
             per-job time 2w/1w {:.2}   (load before: {l})",
            a / b,
            jb / ja
        );
        one.push(a);
        two.push(b);
    }
    let (m1, m2) = (median(&mut one), median(&mut two));
    println!(
        "median: 1 worker {m1:.3} s ({:.3} s/job), 2 workers {m2:.3} s; speed-up {:.2}x (target >= 1.8x); load now {}",
        m1 / 8.0,
        m1 / m2,
        loadavg()
    );
}
