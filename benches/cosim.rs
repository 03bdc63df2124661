//! Benchmark: the overhead of online GRIT inside a live SUMO run. For each scenario, one
//! co-simulation at the default density (the scenario's demand and duration) times SUMO's
//! steps, the state snapshot (pose and motion: the fields GRIT reads) and the GRIT work
//! (features, two posteriors per vehicle and step, bookkeeping, scoring) in the same run, and
//! prints (SUMO + GRIT) / SUMO with SUMO = step + snapshot (target ≤ 1.10), the strict ratio
//! against the steps alone, and the GRIT time per vehicle-step; for posteriors every step,
//! every 5 steps (5 Hz), and every step with GRIT on its own thread (`pipe`): `wall` is the
//! whole loop's wall-clock time / (SUMO step + snapshot), the slowdown a user sees (inline ≈
//! `ratio`; pipelined, GRIT's time overlaps SUMO's when a core is free). The time split of
//! GRIT (features, inference, scoring) follows.
//!
//! The model is `models/<scenario>.json` when present, else one trained on two short
//! simulated runs (seeds 1 and 2, 120 s). Run: `cargo bench --bench cosim` (env
//! `GRIT_BENCH_SCENARIOS=t_junction,roundabout`, `GRIT_BENCH_DURATION=300`,
//! `GRIT_BENCH_CONFIGS=1,5,1p`: the runs, K = posteriors every K steps, `p` = pipelined).

use grit_sumo::cosim::{self, CosimConfig};
use grit_sumo::scenario::Scenario;
use grit_sumo::tree::GritModel;

fn main() {
    let names = std::env::var("GRIT_BENCH_SCENARIOS")
        .unwrap_or_else(|_| "t_junction,crossroad_marked,crossroad_unmarked,roundabout".into());
    let duration: Option<f64> = std::env::var("GRIT_BENCH_DURATION")
        .ok()
        .and_then(|v| v.parse().ok());
    // `GRIT_BENCH_CONFIGS=1,5,1p`: posteriors every K steps, `p` = pipelined.
    let configs: Vec<(u32, bool)> = std::env::var("GRIT_BENCH_CONFIGS")
        .unwrap_or_else(|_| "1,5,1p".into())
        .split(',')
        .map(|c| {
            let c = c.trim();
            let pipe = c.ends_with('p');
            let k = c
                .trim_end_matches('p')
                .parse()
                .expect("GRIT_BENCH_CONFIGS: K or Kp, comma-separated");
            (k, pipe)
        })
        .collect();
    println!(
        "{:<20} {:>5} {:>4} {:>8} {:>10} {:>10} {:>10} {:>8} {:>8} {:>8} {:>10} {:>8} {:>8} {:>8}",
        "scenario",
        "every",
        "pipe",
        "veh/step",
        "sumo s",
        "snap s",
        "grit s",
        "ratio",
        "wall",
        "strict",
        "us/veh",
        "feat s",
        "infer s",
        "score s"
    );
    for name in names.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let scenario = Scenario::by_name(name).expect("scenario");
        let pm = cosim::prepared_map(&scenario).expect("map");
        let path = grit_sumo::util::repo_dir()
            .join("models")
            .join(format!("{name}.json"));
        let model = if path.is_file() {
            GritModel::load(&path).expect("model")
        } else {
            cosim::train_on_simulations(&scenario, &pm, &[1, 2], 120.0).expect("training")
        };
        for &(every, pipeline) in &configs {
            let mut cfg =
                CosimConfig::for_scenario(&scenario, scenario.split.test[0] as u64).expect("config");
            if let Some(d) = duration {
                cfg.duration = d;
            }
            cfg.every = every;
            cfg.pipeline = pipeline;
            let run = cosim::run_cosim(&scenario, &pm, &model, &cfg, |_, _| {}).expect("cosim");
            let o = run.overhead;
            println!(
                "{:<20} {:>5} {:>4} {:>8.1} {:>10.3} {:>10.3} {:>10.3} {:>8.3} {:>8.3} {:>8.3} {:>10.2} {:>8.3} {:>8.3} {:>8.3}",
                name,
                every,
                if pipeline { "yes" } else { "no" },
                o.vehicle_steps as f64 / o.steps as f64,
                o.sumo_step_s,
                o.snapshot_s,
                o.grit_s,
                o.ratio(),
                o.ratio_wall(),
                o.ratio_strict(),
                1e6 * o.grit_s / o.vehicle_steps.max(1) as f64,
                o.features_s,
                o.inference_s,
                o.scoring_s
            );
        }
    }
}
