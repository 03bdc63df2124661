//! `grit verify`: prove or refute propositions over a model's trees with Z3 and/or the
//! native verifier.

use anyhow::{bail, Context, Result};
use clap::{Args as ClapArgs, ValueEnum};
use grit_sumo::tree::GritModel;
use grit_sumo::verify::native::NativeBackend;
use grit_sumo::verify::z3::Z3Backend;
use grit_sumo::verify::{self, props, Domain, Encoding, Family, FamilyOptions, Proposition, Status, Verdict};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Which decision procedure to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BackendChoice {
    /// The z3 binary over a pipe.
    Z3,
    /// The native exact verifier.
    Native,
    /// Both, checking that they agree.
    Both,
}

/// Arguments of `grit verify`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// The model file (`models/<scenario>.json`).
    #[arg(long)]
    pub model: PathBuf,
    /// A proposition file, one `NAME: forall BINDINGS: FORMULA` per line (syntax: the README's
    /// Verification section).
    #[arg(long)]
    pub props: Option<PathBuf>,
    /// Proposition families to run: `all`, `none`, or a comma list of lane_highest,
    /// lane_bound, entropy, lane_likelihood, oncoming, stopped, each at most once (see the
    /// README's Verification section). `all` and `none` stand alone: `all` already names
    /// every family, so no list contains it.
    #[arg(long, default_value = "all")]
    pub families: String,
    /// Backend.
    #[arg(long, value_enum, default_value_t = BackendChoice::Both)]
    pub backend: BackendChoice,
    /// Domain constraints: `reference` (none, as the reference) or `physical`.
    #[arg(long, default_value = "reference")]
    pub domain: Domain,
    /// Encoding for Z3: `ranked` (linear, comparisons of two tree values decided on the
    /// ranks of their values, features on the ranks of their thresholds), `linear` (denominators multiplied out, exact likelihoods) or
    /// `nonlinear` (posteriors as divisions, the reference's form).
    #[arg(long, default_value = "ranked")]
    pub encoding: Encoding,
    /// The bound of the relaxed correct-lane family.
    #[arg(long, default_value_t = 0.2, value_parser = super::probability_arg)]
    pub bound: f64,
    /// Two-goal situations: comma list of `G1.straight_on:G2.turn_left`, trees of two
    /// different goals, each situation once; the order within a pair does not matter (both
    /// orders are checked, as by default). Default: every pair of trees with distinct goals.
    #[arg(long)]
    pub pairs: Option<String>,
    /// Per-query z3 timeout in milliseconds, 1 to 4294967295 (z3's limit); there is no
    /// "no timeout", and 0 is refused. A query z3 does not decide in time is undecided, so
    /// verdicts near the limit can differ between machines and runs (the native verifier stops
    /// after a fixed number of tree nodes instead, the same everywhere).
    #[arg(long, default_value_t = 30000, value_parser = timeout_ms_arg)]
    pub timeout_ms: u64,
    /// Output directory: `report.md` and every query as `smt/<name>.smt2` (queries an earlier
    /// run wrote into `smt/` are removed; other files stay).
    #[arg(long, value_parser = super::out_dir_arg)]
    pub out: Option<PathBuf>,
}

/// `--timeout-ms`: 1 ..= `u32::MAX` milliseconds (z3's `:timeout` is an unsigned 32-bit
/// number; with 0, every query would race a timeout that has already passed).
fn timeout_ms_arg(s: &str) -> Result<u64, String> {
    let v: u64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a whole number of milliseconds"))?;
    if v == 0 {
        return Err("must be at least 1 ms (there is no \"no timeout\"; give e.g. 30000)".into());
    }
    if v > u64::from(u32::MAX) {
        return Err(format!("{v} ms is more than z3's limit of {} ms", u32::MAX));
    }
    Ok(v)
}

/// The `--families` value as families: `all`, `none`, or a comma list of family names (each
/// once; `all` and `none` only alone). Errors name the flag and list the accepted names.
fn parse_families(s: &str) -> Result<Vec<Family>> {
    let known = || {
        let ids: Vec<&str> = Family::ALL.iter().map(|f| f.id()).collect();
        format!("{}; or `all` or `none` alone", ids.join(", "))
    };
    let fams: Vec<Family> = match s.trim() {
        "all" => Family::ALL.to_vec(),
        "none" => vec![],
        list => list
            .split(',')
            .map(|f| {
                let f = f.trim();
                if f.is_empty() {
                    bail!(
                        "--families {}: an empty name in the list (accepted: {})",
                        grit_sumo::util::escape_unprintable(s),
                        known()
                    );
                }
                if f == "all" || f == "none" {
                    bail!(
                        "--families {}: `{f}` stands alone, not in a list (accepted: {})",
                        grit_sumo::util::escape_unprintable(s),
                        known()
                    );
                }
                Family::ALL.into_iter().find(|x| x.id() == f).with_context(|| {
                    format!(
                        "--families: unknown family '{}' (accepted: {})",
                        grit_sumo::util::escape_unprintable(f),
                        known()
                    )
                })
            })
            .collect::<Result<_>>()?,
    };
    let ids: Vec<&str> = fams.iter().map(|f| f.id()).collect();
    super::check_distinct("--families", &ids, "each family runs once")?;
    Ok(fams)
}

/// Reads a model file with the checks every command applies ([`GritModel::load`]: schema,
/// feature names, well-formed trees, likelihoods and priors in range) and, when the model's
/// scenario is one of the repository's, checks it against that scenario's goals and goal
/// types ([`grit_sumo::pipeline::check_model`]).
pub fn load_model(path: &Path) -> Result<GritModel> {
    let m = GritModel::load(path)?;
    if let Ok(scenario) = grit_sumo::scenario::Scenario::by_name(&m.scenario) {
        grit_sumo::pipeline::check_model(&m, &scenario, path)?;
    }
    Ok(m)
}

/// The `--pairs` list as pairs of tree indices; errors say `--pairs` and, for a tree the
/// model lacks, name the model file and the trees it has.
fn parse_pairs(m: &GritModel, model_path: &Path, s: &str) -> Result<Vec<(usize, usize)>> {
    let find = |g: &str| -> Result<usize> {
        let (goal, ty) = g
            .split_once('.')
            .with_context(|| format!("--pairs: bad goal '{g}' (expected e.g. G1.turn_left)"))?;
        let goal: usize =
            goal.strip_prefix('G').unwrap_or(goal).parse().map_err(|_| {
                anyhow::anyhow!("--pairs: bad goal index in '{g}' (expected e.g. G1.turn_left)")
            })?;
        let ty: grit_sumo::scenario::GoalType = ty
            .parse()
            .map_err(|e: String| anyhow::anyhow!("--pairs: '{g}': {e}"))?;
        m.trees
            .iter()
            .position(|t| t.goal == goal && t.goal_type == ty)
            .with_context(|| {
                let has: Vec<String> = m
                    .trees
                    .iter()
                    .map(|t| format!("G{}.{}", t.goal, t.goal_type))
                    .collect();
                format!(
                    "--pairs: model {} has no tree for {g} (its trees: {})",
                    model_path.display(),
                    has.join(", ")
                )
            })
    };
    let pairs: Vec<(usize, usize)> = s
        .split(',')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let (a, b) = p.trim().split_once(':').with_context(|| {
                format!("--pairs: bad pair '{p}' (expected A:B, e.g. G0.straight_on:G1.turn_left)")
            })?;
            Ok((find(a.trim())?, find(b.trim())?))
        })
        .collect::<Result<_>>()?;
    if pairs.is_empty() {
        bail!("--pairs: no pair given (expected e.g. G0.straight_on:G1.turn_left)");
    }
    props::check_pairs(m, &pairs).map_err(|e| anyhow::anyhow!("--pairs: {e}"))?;
    Ok(pairs)
}

/// Builds the propositions selected by the arguments.
fn propositions(m: &GritModel, a: &Args) -> Result<Vec<Proposition>> {
    let opts = FamilyOptions {
        domain: a.domain,
        bound: a.bound,
        pairs: a
            .pairs
            .as_deref()
            .map(|s| parse_pairs(m, &a.model, s))
            .transpose()?,
    };
    let fams = parse_families(&a.families)?;
    let mut out = Vec::new();
    for f in fams {
        // The library names the query; the model file is the CLI's to name.
        out.extend(verify::family_queries(m, f, &opts).with_context(|| a.model.display().to_string())?);
    }
    if let Some(p) = &a.props {
        for up in props::load_props(p)? {
            out.extend(props::instantiate(m, p, &up, a.domain)?);
        }
    }
    Ok(out)
}

fn print_verdicts(label: &str, v: &[Verdict]) -> Result<()> {
    outln!("== {label}")?;
    for (g, ok, n) in verify::counts(v) {
        outln!("{g}: verified for {ok} of {n}{}", verify::undecided_note(v, &g))?;
    }
    let mut times: Vec<f64> = v.iter().map(|x| x.micros).collect();
    times.sort_by(f64::total_cmp);
    if !times.is_empty() {
        outln!("median time per proposition: {:.1} µs", times[times.len() / 2])?;
    }
    Ok(())
}

/// Runs `grit verify`.
pub fn run(a: Args) -> Result<()> {
    let m = load_model(&a.model)?;
    let props = propositions(&m, &a)?;
    if props.is_empty() {
        bail!("no propositions selected");
    }
    // The output names are checked before any query runs: one taken by a directory is refused
    // with nothing written.
    if let Some(dir) = &a.out {
        let mut targets = vec![dir.join("report.md")];
        targets.extend(props.iter().map(|p| verify::smt_file_path(&dir.join("smt"), p)));
        grit_sumo::util::check_file_targets(&targets)?;
    }
    let timeout = Duration::from_millis(a.timeout_ms);
    let native = matches!(a.backend, BackendChoice::Native | BackendChoice::Both)
        .then(|| verify::run(&m, &props, &mut NativeBackend))
        .transpose()?;
    let z3 = if matches!(a.backend, BackendChoice::Z3 | BackendChoice::Both) {
        let mut b = Z3Backend::new(a.encoding, timeout)?;
        Some(verify::run(&m, &props, &mut b)?)
    } else {
        None
    };
    if let (Some(n), Some(z)) = (&native, &z3) {
        verify::check_agreement(n, z)?;
    }
    // Both: z3's verdicts, and the native one where z3 gave up (and the other way round).
    let (name, main) = match (&z3, &native) {
        (Some(z), Some(n)) => {
            let (merged, both) = verify::merge_verdicts(z, n);
            (
                format!("z3+native ({})", verify::agreement(both, z.len())),
                merged,
            )
        }
        (Some(z), None) => ("z3".to_string(), z.clone()),
        (None, Some(n)) => ("native".to_string(), n.clone()),
        (None, None) => unreachable!("a backend is always selected"),
    };
    let main = &main;
    for v in main {
        let st = match &v.status {
            Status::Verified => "verified".to_string(),
            Status::Violated(c) => format!("violated{}", if c.replay_ok { "" } else { " (replay FAILED)" }),
            Status::Unknown(w) => format!("unknown ({w})"),
        };
        outln!("{:<60} {st}", v.name)?;
    }
    for v in main {
        if let Status::Violated(c) = &v.status {
            outln!(
                "\ncounterexample to {}: {}\n{}",
                v.name,
                v.description,
                c.table(v.multi_scene)
            )?;
        }
    }
    if let Some(n) = &native {
        print_verdicts("native", n)?;
    }
    if let Some(z) = &z3 {
        print_verdicts("z3", z)?;
    }
    if let Some(dir) = &a.out {
        let smt_dir = dir.join("smt");
        let files = verify::write_smt_files(&m, &props, a.encoding, &smt_dir)?;
        let rep = verify::report(&m, &name, a.domain, main);
        grit_sumo::util::write_bytes_atomic(&dir.join("report.md"), rep.as_bytes())?;
        // Queries an earlier `grit verify` wrote into the same directory are not this report's:
        // removed, so that `smt/` holds exactly the queries `report.md` lists. Only ours (their
        // first line is the header `write_smt_files` writes); other .smt2 files stay.
        let stale: Vec<PathBuf> = std::fs::read_dir(&smt_dir)
            .with_context(|| format!("listing {}", smt_dir.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "smt2") && !files.contains(p))
            .filter(|p| written_by_verify(p))
            .collect();
        let removed = grit_sumo::util::remove_stale_files(&stale)?;
        let files_text = |n: usize| format!("{n} .smt2 file{}", if n == 1 { "" } else { "s" });
        outln!(
            "wrote {} and {} in {}{}",
            dir.join("report.md").display(),
            files_text(files.len()),
            smt_dir.display(),
            match removed.len() {
                0 => String::new(),
                n => format!(" (removed {} of an earlier run)", files_text(n)),
            }
        )?;
    }
    if main
        .iter()
        .any(|v| matches!(&v.status, Status::Violated(c) if !c.replay_ok))
    {
        bail!("a counterexample did not replay through inference (a verifier bug)");
    }
    Ok(())
}

/// Whether the file at `p` is a query `grit verify` wrote: its first line is the header of
/// [`verify::write_smt_files`] (`; grit verify: …`).
fn written_by_verify(p: &Path) -> bool {
    use std::io::BufRead;
    let Ok(f) = std::fs::File::open(p) else {
        return false;
    };
    let mut first = String::new();
    std::io::BufReader::new(f).read_line(&mut first).is_ok() && first.starts_with(verify::SMT_HEADER_START)
}
