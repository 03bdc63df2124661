//! `grit batch`: run a manifest of jobs on worker processes, shard it, merge shards.

use anyhow::Context;
use clap::{Args, Subcommand};
use grit_sumo::batch::{self, Manifest, RunOptions, Shard};
use std::io::IsTerminal;
use std::path::PathBuf;

/// `grit batch MANIFEST [--workers N] [--shard i/N] [--out DIR]`, `grit batch merge DIR... --out DIR`.
///
/// Jobs run in child processes (one SUMO each); each job's outputs go to `DIR/jobs/<id>/`
/// with `result.json` written last; a rerun skips finished jobs. Exit status 1 when a job
/// failed. The manifest format is in the README ("Batch runs on workers, Slurm and Kubernetes")
/// and the grit_sumo::batch module docs.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct BatchArgs {
    /// The manifest: TOML, or JSON when its name ends in `.json`.
    #[arg(required = true)]
    pub manifest: Option<PathBuf>,
    /// Worker processes at once (default: the number of cores).
    #[arg(long, value_parser = super::workers_arg)]
    pub workers: Option<usize>,
    /// Run only the jobs whose index mod N == i (0-based), e.g. `--shard 0/4`.
    #[arg(long)]
    pub shard: Option<Shard>,
    /// Output directory (default: `batch-out/<manifest name>`).
    #[arg(long, value_parser = super::out_dir_arg)]
    pub out: Option<PathBuf>,
    /// `merge`, or the hidden worker side.
    #[command(subcommand)]
    pub command: Option<BatchCommand>,
}

/// Subcommands of `grit batch`.
#[derive(Debug, Subcommand)]
pub enum BatchCommand {
    /// Join shard directories into one report (the same report as an unsharded run).
    Merge(MergeArgs),
    /// Worker-process side of a batch job (internal: job JSON on stdin, result on stdout).
    #[command(hide = true)]
    Worker,
}

/// `grit batch merge DIR1 DIR2 ... --out DIR`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shards' output directories.
    #[arg(required = true, num_args = 1..)]
    pub dirs: Vec<PathBuf>,
    /// The merged directory.
    #[arg(long, value_parser = super::out_dir_arg)]
    pub out: PathBuf,
}

/// Runs `grit batch`.
pub fn run(a: BatchArgs) -> anyhow::Result<()> {
    match a.command {
        Some(BatchCommand::Worker) => {
            let code = grit_sumo::sumo::worker::serve(&batch::worker_handlers());
            std::process::exit(code)
        }
        Some(BatchCommand::Merge(m)) => {
            let s = batch::merge(&m.dirs, &m.out)?;
            for u in &s.unreadable {
                eprintln!(
                    "warning: {}: unusable result of job {}: {}{}",
                    u.path.display(),
                    u.job,
                    u.message,
                    if u.done_elsewhere {
                        " (done in another directory)"
                    } else {
                        " (counted as missing; `grit batch` on that directory runs it again)"
                    }
                );
            }
            for p in &s.partial {
                eprintln!(
                    "warning: {}: neither a result nor a failure (a run killed mid-job, or still \
                     running); counted as missing unless done in another directory",
                    p.display()
                );
            }
            outln!(
                "merged {} into {}: {} done, {} failed, {} missing",
                plural(s.sources.len(), "directory", "directories"),
                m.out.display(),
                s.done,
                s.failed,
                s.missing
            )?;
            if s.failed > 0 || s.missing > 0 {
                let mut what = Vec::new();
                if s.failed > 0 {
                    what.push(format!(
                        "{} failed ({}; see their failure.json)",
                        plural(s.failed, "job", "jobs"),
                        id_list(&s.failed_jobs)
                    ));
                }
                if s.missing > 0 {
                    what.push(format!(
                        "{} missing ({}): not run, or killed; run `grit batch MANIFEST --out DIR` \
                         again with the --shard of the directory that should hold them (it skips \
                         finished jobs), then merge again",
                        plural(s.missing, "job is", "jobs are"),
                        id_list(&s.missing_jobs)
                    ));
                }
                anyhow::bail!("{}", what.join("; "));
            }
            Ok(())
        }
        None => {
            let path = a.manifest.context("a manifest is required")?;
            let manifest = Manifest::load(&path)?;
            let out = a.out.unwrap_or_else(|| {
                let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
                PathBuf::from("batch-out").join(stem.unwrap_or_else(|| "batch".into()))
            });
            let workers = a
                .workers
                .unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1))
                .max(1);
            let opts = RunOptions {
                workers,
                shard: a.shard,
                out: out.clone(),
                exe: std::env::current_exe().context("locating the grit executable")?,
                progress: std::io::stderr().is_terminal() && std::env::var_os("CI").is_none(),
            };
            let summary = batch::run_batch(&manifest, &opts)?;
            out!("{}", summary.to_text())?;
            outln!("wrote {}", out.display())?;
            if summary.failed > 0 {
                anyhow::bail!("{} of {} jobs failed", summary.failed, summary.jobs);
            }
            Ok(())
        }
    }
}

/// `n` with the singular or plural noun: `1 directory`, `2 directories`.
fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// Job ids for a message: all of them up to 10, then how many more.
fn id_list(ids: &[String]) -> String {
    const SHOWN: usize = 10;
    let mut s = ids.iter().take(SHOWN).cloned().collect::<Vec<_>>().join(", ");
    if ids.len() > SHOWN {
        s.push_str(&format!(" and {} more", ids.len() - SHOWN));
    }
    s
}
