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
    /// Why the default model does not load or does not fit the scenario, if it does not
    /// (then `model` is its path, and the table says `broken`).
    model_error: Option<String>,
    description: String,
    /// Why the scenario file does not load, if it does not.
    error: Option<String>,
}

/// Why the model file at `path` cannot be used for the scenario `sc` (`None` when it can):
/// it does not load ([`grit_sumo::tree::GritModel::load`]), or, when the scenario loaded, it
/// does not fit it ([`grit_sumo::pipeline::check_model`]). Models are small: this reads each.
fn model_error(path: &std::path::Path, sc: Option<&Scenario>) -> Option<String> {
    let r = match sc {
        Some(sc) => grit_sumo::pipeline::load_model(path, sc).map(|_| ()),
        None => grit_sumo::tree::GritModel::load(path)
            .map(|_| ())
            .map_err(grit_sumo::Error::from),
    };
    r.err().map(|e| e.to_string())
}

/// Runs `grit scenarios`: every scenario is listed, one that does not load with its error, a
/// default model that does not load (or does not fit its scenario) as `broken` with its error;
/// then the exit status is non-zero.
pub fn run(a: ScenariosArgs) -> anyhow::Result<()> {
    let dir = grit_sumo::embedded::data_dir()?;
    let mut rows = Vec::new();
    for name in Scenario::list_in(dir)? {
        let model_path = dir.join("models").join(format!("{name}.json"));
        let model = model_path.is_file().then(|| model_path.display().to_string());
        let loaded = Scenario::by_name_in(dir, &name);
        let model_error = model
            .as_ref()
            .and_then(|_| model_error(&model_path, loaded.as_ref().ok()));
        rows.push(match loaded {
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
                model_error,
            },
            Err(e) => Row {
                name,
                source: String::new(),
                goals: 0,
                model,
                model_error,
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
            "{:<w$}  {:<10}  {:>5}  {:<6}  description",
            "name",
            "source",
            "goals",
            "model"
        )?;
        for r in &rows {
            match &r.error {
                None => outln!(
                    "{:<w$}  {:<10}  {:>5}  {:<6}  {}",
                    r.name,
                    r.source,
                    r.goals,
                    match (&r.model, &r.model_error) {
                        (_, Some(_)) => "broken",
                        (Some(_), None) => "yes",
                        (None, None) => "no",
                    },
                    r.description
                ),
                Some(e) => outln!("{:<w$}  error: {e}", r.name),
            }?;
            if let Some(e) = &r.model_error {
                outln!("{:<w$}  model error: {e}", "")?;
            }
        }
    }
    let names = |f: fn(&Row) -> bool| -> Vec<&str> {
        rows.iter().filter(|r| f(r)).map(|r| r.name.as_str()).collect()
    };
    let mut problems = Vec::new();
    let broken = names(|r| r.error.is_some());
    if !broken.is_empty() {
        problems.push(format!(
            "{} scenario file(s) do not load: {}",
            broken.len(),
            broken.join(", ")
        ));
    }
    let broken = names(|r| r.model_error.is_some());
    if !broken.is_empty() {
        problems.push(format!(
            "{} default model(s) do not load or do not fit their scenario: {}",
            broken.len(),
            broken.join(", ")
        ));
    }
    if !problems.is_empty() {
        anyhow::bail!("{}", problems.join("; "));
    }
    Ok(())
}
