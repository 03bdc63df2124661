//! `grit scenarios`: the scenarios of the data directory, with their goals and default models.

use clap::Args;
use grit_sumo::scenario::Scenario;
use serde::Serialize;

/// List the scenarios (SUMO junctions and real inD/rounD sites) of the data directory.
#[derive(Debug, Args)]
pub struct ScenariosArgs {
    /// Print JSON (an array with one object per scenario) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// One scenario as listed.
#[derive(Debug, Serialize)]
struct Row {
    name: String,
    /// `SUMO`, `inD site` or `rounD site` (empty when the file does not load).
    source: String,
    goals: usize,
    /// The default model (`models/<name>.json`) when it exists.
    model: Option<String>,
    description: String,
    /// Why the scenario file does not load, if it does not.
    error: Option<String>,
}

/// Runs `grit scenarios`: every scenario is listed, one that does not load with its error
/// (then the exit status is non-zero).
pub fn run(a: ScenariosArgs) -> anyhow::Result<()> {
    let dir = grit_sumo::embedded::data_dir()?;
    let mut rows = Vec::new();
    for name in Scenario::list_in(dir)? {
        let model = dir.join("models").join(format!("{name}.json"));
        let model = model.is_file().then(|| model.display().to_string());
        rows.push(match Scenario::by_name_in(dir, &name) {
            Ok(sc) => Row {
                source: match sc.real() {
                    Some(r) => format!(
                        "{} site",
                        r.kind().map(|k| k.display_name()).unwrap_or(&r.dataset)
                    ),
                    None => "SUMO".to_string(),
                },
                goals: sc.goals.len(),
                description: sc.description.clone(),
                error: None,
                name,
                model,
            },
            Err(e) => Row {
                name,
                source: String::new(),
                goals: 0,
                model,
                description: String::new(),
                error: Some(e.to_string()),
            },
        });
    }
    if rows.is_empty() {
        // Most likely GRIT_DATA_DIR points at the wrong directory.
        eprintln!(
            "warning: no scenarios in {} (looked for sumo_nets/*/scenario.toml and scenarios/*.toml)",
            dir.display()
        );
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&rows)?)?;
    } else {
        outln!("scenarios in {}", dir.display())?;
        let w = rows.iter().map(|r| r.name.len()).max().unwrap_or(4).max(4);
        outln!(
            "{:<w$}  {:<10}  {:>5}  {:<5}  description",
            "name",
            "source",
            "goals",
            "model"
        )?;
        for r in &rows {
            match &r.error {
                None => outln!(
                    "{:<w$}  {:<10}  {:>5}  {:<5}  {}",
                    r.name,
                    r.source,
                    r.goals,
                    if r.model.is_some() { "yes" } else { "no" },
                    r.description
                ),
                Some(e) => outln!("{:<w$}  error: {e}", r.name),
            }?;
        }
    }
    let broken: Vec<&str> = rows
        .iter()
        .filter(|r| r.error.is_some())
        .map(|r| r.name.as_str())
        .collect();
    if !broken.is_empty() {
        anyhow::bail!(
            "{} scenario file(s) do not load: {}",
            broken.len(),
            broken.join(", ")
        );
    }
    Ok(())
}
