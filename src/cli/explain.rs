//! `grit explain`: tree figures (DOT and SVG), tree statistics, and one explained prediction.

use anyhow::{bail, Context, Result};
use clap::Args as ClapArgs;
use grit_sumo::explain;
use grit_sumo::features::NUM_FEATURES;
use grit_sumo::scenario::GoalType;
use std::path::PathBuf;

/// Arguments of `grit explain`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// The model file (`models/<scenario>.json`).
    #[arg(long)]
    pub model: PathBuf,
    /// Write every tree as `tree-G<goal>-<type>.dot` and `.svg` into this directory.
    #[arg(long, value_parser = super::out_dir_arg)]
    pub out: Option<PathBuf>,
    /// A feature row per possible goal: `G1:straight_on:f1,...,f9` (features in the model's
    /// order; in_correct_lane as 0/1 or true/false). Repeat per goal.
    #[arg(long = "features", value_name = "GOAL:TYPE:F1,...,F9")]
    pub features: Vec<String>,
    /// Rows from a JSON file: `[{"goal": 1, "goal_type": "straight_on", "features": [9
    /// values]}]` (in_correct_lane as 0/1 or true/false); may be given with `--features`, its
    /// rows follow theirs.
    #[arg(long)]
    pub features_json: Option<PathBuf>,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Row {
    goal: usize,
    goal_type: GoalType,
    features: Vec<Value>,
}

/// A feature value of a JSON row: a number, or a Boolean for `in_correct_lane` (as
/// `--features` takes `true`/`false`).
#[derive(serde::Deserialize)]
#[serde(untagged, expecting = "a number, or true/false for in_correct_lane")]
enum Value {
    Number(f64),
    Bool(bool),
}

impl Value {
    fn get(&self) -> f64 {
        match *self {
            Value::Number(x) => x,
            Value::Bool(b) => f64::from(u8::from(b)),
        }
    }
}

/// Parses one `--features` value; `flag` names it in errors (`--features 'G1:…'`, with its
/// occurrence when the flag is given several times).
fn parse_row(s: &str, flag: &str) -> Result<(usize, GoalType, [f64; NUM_FEATURES])> {
    let mut it = s.splitn(3, ':');
    let (Some(g), Some(t), Some(f)) = (it.next(), it.next(), it.next()) else {
        bail!("{flag}: expected GOAL:TYPE:F1,...,F9 (e.g. G1:straight_on:…)");
    };
    // `G<index>` as everywhere else (`--pairs`, proposition files); a bare index is taken too.
    let goal: usize = g
        .trim()
        .strip_prefix('G')
        .unwrap_or(g.trim())
        .parse()
        .map_err(|_| {
            anyhow::anyhow!(
                "{flag}: bad goal '{}': expected G<index>, e.g. G1",
                grit_sumo::util::escape_unprintable(g)
            )
        })?;
    let ty: GoalType = t
        .trim()
        .parse()
        .map_err(|e: String| anyhow::anyhow!("{flag}: {e}"))?;
    let vals: Vec<f64> = f
        .split(',')
        .map(|v| match v.trim() {
            "true" | "True" => Ok(1.0),
            "false" | "False" => Ok(0.0),
            x => x.parse::<f64>().map_err(|_| {
                anyhow::anyhow!("{flag}: bad number '{}'", grit_sumo::util::escape_unprintable(x))
            }),
        })
        .collect::<Result<_>>()?;
    let x: [f64; NUM_FEATURES] = vals
        .try_into()
        .map_err(|v: Vec<f64>| anyhow::anyhow!("{flag}: {} values, expected {NUM_FEATURES}", v.len()))?;
    explain::check_feature_row(&x).map_err(|e| anyhow::anyhow!("{flag}: {e}"))?;
    Ok((goal, ty, x))
}

/// Runs `grit explain`.
pub fn run(a: Args) -> Result<()> {
    let m = super::verify::load_model(&a.model)?;
    // The feature rows are read before anything is printed or written.
    let mut rows = Vec::new();
    // Where each row came from, for messages about its goal: the flag (with its occurrence
    // when there are several) or the file and row.
    let mut origins: Vec<String> = Vec::new();
    for (i, f) in a.features.iter().enumerate() {
        let shown = grit_sumo::util::escape_unprintable(f);
        let flag = if a.features.len() > 1 {
            format!("--features #{} '{shown}'", i + 1)
        } else {
            format!("--features '{shown}'")
        };
        rows.push(parse_row(f, &flag)?);
        origins.push(flag);
    }
    if let Some(p) = &a.features_json {
        let text = std::fs::read_to_string(p).with_context(|| format!("{}", p.display()))?;
        let js: Vec<Row> = serde_json::from_str(grit_sumo::util::strip_bom(&text))
            .with_context(|| format!("{}: bad feature rows", p.display()))?;
        anyhow::ensure!(
            !js.is_empty(),
            "{}: no feature rows (expected a JSON list of {{goal, goal_type, features}})",
            p.display()
        );
        for (i, r) in js.into_iter().enumerate() {
            // Rows are numbered from 1, as a reader counts them.
            let n = i + 1;
            let vals: Vec<f64> = r.features.iter().map(Value::get).collect();
            let x: [f64; NUM_FEATURES] = vals.try_into().map_err(|v: Vec<f64>| {
                anyhow::anyhow!(
                    "{}: row {n}: {} features, expected {NUM_FEATURES}",
                    p.display(),
                    v.len()
                )
            })?;
            explain::check_feature_row(&x).map_err(|e| anyhow::anyhow!("{}: row {n}: {e}", p.display()))?;
            rows.push((r.goal, r.goal_type, x));
            origins.push(format!("{}: row {n}", p.display()));
        }
    }
    // Each row's (goal, type) checked with the row's origin (the library's checks say which
    // goal, not where it was given): a goal or a (goal, type) the model does not have, and a
    // (goal, type) given twice.
    for (k, ((g, ty, _), at)) in rows.iter().zip(&origins).enumerate() {
        explain::check_row_pair(&m, *g, *ty).map_err(|e| anyhow::anyhow!("{at}: {e}"))?;
        if let Some(first) = rows[..k].iter().position(|(h, t, _)| h == g && t == ty) {
            bail!(
                "{at}: G{g} {ty} is given twice (also in {}); give one row per (goal, type)",
                origins[first]
            );
        }
    }
    let ex = if rows.is_empty() {
        None
    } else {
        Some(explain::explain_prediction(&m, &rows)?)
    };
    let tree_file = |dir: &std::path::Path, gt: &grit_sumo::tree::GoalTree, ext: &str| {
        dir.join(format!("tree-G{}-{}.{ext}", gt.goal, gt.goal_type))
    };
    // The output names are checked before anything is written: one taken by a directory is
    // refused with nothing written.
    if let Some(dir) = &a.out {
        let targets: Vec<_> = m
            .trees
            .iter()
            .flat_map(|gt| [tree_file(dir, gt, "dot"), tree_file(dir, gt, "svg")])
            .collect();
        grit_sumo::util::check_file_targets(&targets)?;
    }
    let stats = explain::tree_stats(&m);
    outln!("{}", explain::stats_table(&stats))?;
    if let Some(dir) = &a.out {
        for gt in &m.trees {
            grit_sumo::util::write_bytes_atomic(
                &tree_file(dir, gt, "dot"),
                explain::tree_dot(gt).as_bytes(),
            )?;
            grit_sumo::util::write_bytes_atomic(
                &tree_file(dir, gt, "svg"),
                explain::tree_svg(gt).as_bytes(),
            )?;
        }
        outln!(
            "wrote {} trees as DOT and SVG into {}",
            m.trees.len(),
            dir.display()
        )?;
    }
    if let Some(ex) = ex {
        outln!("{}", explain::render_explanation(&ex))?;
    }
    Ok(())
}
