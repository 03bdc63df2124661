//! `grit simulate`: one synthetic inD-format recording of a SUMO scenario.

use anyhow::Context;
use clap::Args;
use grit_sumo::map::render::GoalMark;
use grit_sumo::map::Point;
use grit_sumo::scenario::{synthetic, Scenario};
use grit_sumo::simulate::{simulate_scenario, SimulateParams};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;

/// `grit simulate`: run a SUMO scenario headless at its step length (25 Hz) and write an
/// inD-format recording (`<id>_tracks.csv`, `<id>_tracksMeta.csv`, `<id>_recordingMeta.csv`,
/// id = seed), the lane map it used (`.net.xml` and `map.svg` with the goals) and
/// `summary.json` into `--out`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Scenario name (`sumo_nets/<name>/scenario.toml`).
    #[arg(long)]
    pub scenario: String,
    /// SUMO seed, also the recording id (at most 2147483647).
    #[arg(long, value_parser = super::seed_arg)]
    pub seed: u64,
    /// Simulated seconds (default: the scenario's `[source.sim] duration`), a whole number of
    /// the scenario's steps (0.04 s at 25 Hz).
    #[arg(long, value_parser = super::duration_arg)]
    pub duration: Option<f64>,
    /// Output directory (created if needed).
    #[arg(long, value_parser = super::out_dir_arg)]
    pub out: PathBuf,
    /// Multiplies every arm's traffic density (vehicles per hour), in (0, 1000].
    #[arg(long, value_parser = super::density_arg)]
    pub density: Option<f64>,
    /// Driver imperfection (Krauss sigma, 0..1).
    #[arg(long, value_parser = super::sigma_arg)]
    pub sigma: Option<f64>,
    /// Standard deviation of the drivers' speed factor, 0..10.
    #[arg(long, value_parser = super::speed_dev_arg)]
    pub speed_dev: Option<f64>,
    /// Destination weights per goal, in goal order: `a,b,c` (one per goal).
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub goal_shares: Option<Vec<f64>>,
    /// Vehicles per hour per arm: `ARM=VPH[,ARM=VPH...]` (replaces the scenario's values;
    /// each arm once, 0..100000 vehicles per hour).
    #[arg(long, value_delimiter = ',', value_parser = parse_arm_rate, num_args = 1..)]
    pub per_arm: Option<Vec<(String, f64)>>,
    /// Print the summary as JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

// A clap value parser: its `String` error is the message clap shows.
fn parse_arm_rate(s: &str) -> Result<(String, f64), String> {
    let (name, v) = s
        .split_once('=')
        .ok_or_else(|| format!("expected ARM=VEHICLES_PER_HOUR, got '{s}'"))?;
    let v: f64 = v
        .trim()
        .parse()
        .map_err(|_| format!("'{v}' in '{s}' is not a number"))?;
    if synthetic::check_vehs_per_hour(v).is_err() {
        return Err(format!(
            "'{s}': vehicles per hour must lie in [0, {}]",
            synthetic::MAX_VEHS_PER_HOUR
        ));
    }
    Ok((name.trim().to_string(), v))
}

/// Runs `grit simulate`.
pub fn run(a: SimulateArgs) -> anyhow::Result<()> {
    let scenario = Scenario::by_name(&a.scenario)?;
    let mut params = SimulateParams::for_scenario(&scenario, a.seed)?;
    if let Some(d) = a.duration {
        params.duration = d;
    }
    params.demand.set_settings(a.density, a.sigma, a.speed_dev);
    if let Some(shares) = &a.goal_shares {
        params.set_goal_shares(&scenario, shares)?;
    }
    if let Some(rates) = &a.per_arm {
        let names: Vec<String> = rates.iter().map(|(n, _)| format!("'{n}'")).collect();
        super::check_distinct("--per-arm: arm", &names, "one rate per arm")?;
        params.demand.set_arm_rates(rates.iter().cloned());
    }
    // The run is checked as it will be, before anything: the demand and its size, a
    // duration of whole steps.
    grit_sumo::simulate::check_params(&scenario, &params)?;
    // Every output is checked before the run and before anything is written: a refused one
    // leaves --out as it was.
    let net = synthetic::net_path(&scenario)?;
    let net_name = net.file_name().context("the scenario's net has no file name")?;
    let id = u32::try_from(a.seed).context("the seed is not a recording id")?;
    let mut targets: Vec<PathBuf> = grit_sumo::data::ind::file_names(id)
        .iter()
        .map(|n| a.out.join(n))
        .collect();
    targets.extend([net_name, "map.svg".as_ref(), "summary.json".as_ref()].map(|n| a.out.join(n)));
    grit_sumo::util::check_file_targets(&targets)?;

    let bar = ProgressBar::new(1000);
    if std::io::stderr().is_terminal() && std::env::var_os("CI").is_none() {
        bar.set_style(
            ProgressStyle::with_template("simulating {msg} [{bar:40}] {percent}% ({elapsed}, eta {eta})")
                .expect("valid template")
                .progress_chars("=> "),
        );
    } else {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    let (recording, summary) = simulate_scenario(&scenario, &params, |t, end| {
        bar.set_position(((t / end).clamp(0.0, 1.0) * 1000.0) as u64);
        bar.set_message(format!("{} {t:.0}/{end:.0} s", scenario.name));
    })
    .with_context(|| format!("simulating scenario '{}' with seed {}", scenario.name, a.seed))?;
    bar.finish_and_clear();

    anyhow::ensure!(
        recording.meta.id == id,
        "recording id {} is not the seed {id}",
        recording.meta.id
    );
    grit_sumo::data::write_recording(&a.out, &recording)?;
    let net_bytes = std::fs::read(&net).with_context(|| format!("reading {}", net.display()))?;
    grit_sumo::util::write_bytes_atomic(&a.out.join(net_name), &net_bytes)?;
    let map = grit_sumo::map::load_sumo_net(&net)?;
    let goals: Vec<GoalMark> = scenario
        .goals
        .iter()
        .map(|g| GoalMark {
            name: g.name.clone(),
            point: Point::new(g.x, g.y),
            radius: g.radius_or(scenario.goal_radius),
        })
        .collect();
    grit_sumo::map::render::write_svg(&map, &goals, &a.out.join("map.svg"))?;
    let json = serde_json::to_string_pretty(&summary)? + "\n";
    grit_sumo::util::write_bytes_atomic(&a.out.join("summary.json"), json.as_bytes())?;

    if a.json {
        out!("{json}")?;
    } else {
        out!("{}", summary.to_text())?;
        outln!("wrote {}", a.out.display())?;
    }
    Ok(())
}
