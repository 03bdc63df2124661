//! Worker processes: run independent jobs (simulations, later batch jobs) in parallel child
//! processes, one SUMO per process (libsumo is a per-process singleton, and a SUMO crash only
//! takes its own child down).
//!
//! A job is a JSON value with a `kind` and `params`. The parent re-invokes the `grit` binary
//! with the hidden subcommand (`grit worker`), writes the job as JSON to the child's stdin and
//! reads one result line, `GRIT-WORKER-RESULT <json>`, from its stdout (anything else SUMO
//! prints there is ignored). A child that fails, crashes or prints no result is reported with
//! its error and the tail of its stderr, and the other jobs go on.
//!
//! The child side is [`serve`], given the handlers for the kinds it knows
//! ([`builtin_handlers`] has `sim.run`; callers add their own).
//!
//! # Temporary files
//! Each child runs with `TMPDIR` set to a scratch directory of its own (what it writes there,
//! e.g. a simulation's demand file, goes with it), which the pool removes when the child ends,
//! however it ends: a child killed with SIGKILL cannot remove its own temporary files. The
//! scratch directories live in a directory of the pool's, removed when [`WorkerPool::run_with`]
//! returns, under the system's temporary directory or under [`WorkerPool::scratch_dir`] (`grit
//! batch` uses a hidden directory of its output directory, which a later run into it sweeps:
//! so not even a batch killed with its workers leaves files behind for good).

use super::run::{run_simulation, SimRun};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The prefix of the result line a worker prints on stdout.
pub const RESULT_PREFIX: &str = "GRIT-WORKER-RESULT ";

/// How many lines of a failed child's stderr are kept.
const STDERR_TAIL_LINES: usize = 20;

/// One job for a worker process.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Job {
    /// Which handler runs it (e.g. `sim.run`).
    pub kind: String,
    /// The handler's parameters.
    pub params: Value,
}

impl Job {
    /// A job of `kind` with serialisable parameters.
    pub fn new(kind: impl Into<String>, params: impl Serialize) -> Result<Self, super::SumoError> {
        Ok(Job {
            kind: kind.into(),
            params: serde_json::to_value(params).map_err(|e| super::SumoError::Worker(e.to_string()))?,
        })
    }

    /// A `sim.run` job.
    pub fn sim(run: &SimRun) -> Self {
        Job {
            kind: "sim.run".into(),
            params: serde_json::to_value(run).expect("SimRun serialises"),
        }
    }
}

/// The reply a worker prints (after [`RESULT_PREFIX`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reply {
    /// The job's result.
    Ok(Value),
    /// The job's error message.
    Err(String),
}

/// Why a job failed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobFailure {
    /// The error: the job's own message, or how the child died.
    pub error: String,
    /// The child's exit code (`None` when killed by a signal or not started).
    pub exit_code: Option<i32>,
    /// The last lines of the child's stderr.
    pub stderr_tail: String,
}

impl std::fmt::Display for JobFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.error)?;
        if !self.stderr_tail.is_empty() {
            write!(f, "\n  stderr:\n    {}", self.stderr_tail.replace('\n', "\n    "))?;
        }
        Ok(())
    }
}

/// A job handler of the worker side: parameters in, result or error message out.
// The error stays a `String`: it is the message sent back over the worker protocol.
pub type Handler = fn(&Value) -> Result<Value, String>;

/// The handlers every `grit worker` knows: `sim.run` (a [`SimRun`] → [`super::SimSummary`]).
pub fn builtin_handlers() -> Vec<(&'static str, Handler)> {
    vec![("sim.run", handle_sim_run)]
}

// A `Handler`: its `String` error is the message sent back over the worker protocol.
fn handle_sim_run(params: &Value) -> Result<Value, String> {
    let run: SimRun =
        serde_json::from_value(params.clone()).map_err(|e| format!("sim.run parameters: {e}"))?;
    let summary = run_simulation(&run, |_, _| {}).map_err(|e| e.to_string())?;
    serde_json::to_value(summary).map_err(|e| e.to_string())
}

/// The worker side: reads one [`Job`] from stdin, runs its handler, prints the reply line on
/// stdout. Returns the process exit code (0 on success, 1 on a failed job, 2 on a bad request).
pub fn serve(handlers: &[(&str, Handler)]) -> i32 {
    let mut input = String::new();
    let reply = match std::io::stdin().read_to_string(&mut input) {
        Err(e) => (2, Reply::Err(format!("reading the job from stdin: {e}"))),
        Ok(_) => match serde_json::from_str::<Job>(&input) {
            Err(e) => (2, Reply::Err(format!("malformed job JSON: {e}"))),
            Ok(job) => match handlers.iter().find(|(k, _)| *k == job.kind) {
                None => (
                    2,
                    Reply::Err(format!(
                        "unknown job kind {:?} (known: {})",
                        job.kind,
                        handlers.iter().map(|(k, _)| *k).collect::<Vec<_>>().join(", ")
                    )),
                ),
                Some((kind, h)) => {
                    // Context for the parent's stderr tail should the job crash the process:
                    // the kind and the parameters, less an `out` key (a batch job's output
                    // directory), which would make a failed job's record differ between output
                    // directories and merged shards.
                    let mut shown = job.params.clone();
                    if let Some(m) = shown.as_object_mut() {
                        m.remove("out");
                    }
                    eprintln!("grit worker: running {kind} {shown}");
                    match h(&job.params) {
                        Ok(v) => (0, Reply::Ok(v)),
                        Err(e) => (1, Reply::Err(e)),
                    }
                }
            },
        },
    };
    let line = serde_json::to_string(&reply.1).unwrap_or_else(|e| format!("{{\"err\":\"{e}\"}}"));
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "{RESULT_PREFIX}{line}");
    let _ = out.flush();
    reply.0
}

/// Runs jobs in child processes of `exe` (`exe <worker_args> ...`, e.g. `grit worker`).
#[derive(Debug, Clone)]
pub struct WorkerPool {
    exe: PathBuf,
    args: Vec<String>,
    workers: usize,
    scratch: Option<PathBuf>,
}

impl WorkerPool {
    /// A pool that starts `exe worker` children, at most `workers` (≥ 1) at once.
    pub fn new(exe: impl Into<PathBuf>, workers: usize) -> Self {
        WorkerPool {
            exe: exe.into(),
            args: vec!["worker".into()],
            workers: workers.max(1),
            scratch: None,
        }
    }

    /// A pool of the running executable (`std::env::current_exe()`), for use inside `grit`.
    pub fn current_exe(workers: usize) -> Result<Self, super::SumoError> {
        let exe =
            std::env::current_exe().map_err(|e| super::SumoError::Worker(format!("current exe: {e}")))?;
        Ok(Self::new(exe, workers))
    }

    /// Replaces the arguments that select the worker subcommand (default `["worker"]`).
    pub fn worker_args(mut self, args: Vec<String>) -> Self {
        self.args = args;
        self
    }

    /// Puts the children's scratch directories (their `TMPDIR`, see the module docs) under
    /// `dir` (created when missing) instead of the system's temporary directory.
    pub fn scratch_dir(mut self, dir: impl Into<PathBuf>) -> Self {
        self.scratch = Some(dir.into());
        self
    }

    /// Runs every job; results in job order. Never fails as a whole: each job's outcome is its
    /// own.
    pub fn run(&self, jobs: &[Job]) -> Vec<Result<Value, JobFailure>> {
        self.run_with(jobs, &|_, _| {})
    }

    /// [`Self::run`], calling `on_done(i, outcome)` as each job `i` finishes (in the order
    /// they finish, from the pool's threads): for progress.
    pub fn run_with(
        &self,
        jobs: &[Job],
        on_done: &(dyn Fn(usize, &Result<Value, JobFailure>) + Sync),
    ) -> Vec<Result<Value, JobFailure>> {
        let scratch = match self.scratch_root() {
            Ok(d) => d,
            Err(error) => {
                let fail = JobFailure {
                    error,
                    exit_code: None,
                    stderr_tail: String::new(),
                };
                return jobs
                    .iter()
                    .enumerate()
                    .map(|(i, _)| {
                        let r = Err(fail.clone());
                        on_done(i, &r);
                        r
                    })
                    .collect();
            }
        };
        let next = AtomicUsize::new(0);
        let results: Mutex<Vec<Option<Result<Value, JobFailure>>>> = Mutex::new(vec![None; jobs.len()]);
        std::thread::scope(|s| {
            for _ in 0..self.workers.min(jobs.len()) {
                s.spawn(|| loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    if i >= jobs.len() {
                        break;
                    }
                    let tmp = scratch.path().join(format!("job-{i}"));
                    let r = match std::fs::create_dir(&tmp) {
                        Ok(()) => run_child(&self.exe, &self.args, &jobs[i], &tmp),
                        Err(e) => Err(JobFailure {
                            error: format!("scratch directory {}: {e}", tmp.display()),
                            exit_code: None,
                            stderr_tail: String::new(),
                        }),
                    };
                    // Whatever the child left, however it ended.
                    let _ = std::fs::remove_dir_all(&tmp);
                    on_done(i, &r);
                    results.lock().unwrap_or_else(|p| p.into_inner())[i] = Some(r);
                });
            }
        });
        results
            .into_inner()
            .unwrap_or_else(|p| p.into_inner())
            .into_iter()
            .map(|r| {
                r.unwrap_or_else(|| {
                    Err(JobFailure {
                        error: "job was not run".into(),
                        exit_code: None,
                        stderr_tail: String::new(),
                    })
                })
            })
            .collect()
    }
}

impl WorkerPool {
    /// The directory of this run's scratch directories (removed when dropped).
    fn scratch_root(&self) -> Result<tempfile::TempDir, String> {
        let mut b = tempfile::Builder::new();
        b.prefix("grit-workers-");
        match &self.scratch {
            None => b.tempdir(),
            Some(d) => std::fs::create_dir_all(d).and_then(|()| b.tempdir_in(d)),
        }
        .map_err(|e| {
            let parent = self.scratch.clone().unwrap_or_else(std::env::temp_dir);
            format!("scratch directory in {}: {e}", parent.display())
        })
    }
}

/// Makes the child die (SIGKILL) when the thread that starts it ends: a `grit batch` or
/// `grit stress` killed with SIGKILL would otherwise leave its workers running, writing into
/// the output directory after it is gone. (The starting thread waits for the child, so it ends
/// before the child only when the whole process dies.) Linux only: elsewhere the children
/// finish their job as before.
fn die_with_parent(cmd: &mut Command) {
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::process::CommandExt;
        let parent = std::process::id() as libc::pid_t;
        // SAFETY: between fork and exec the closure calls only the async-signal-safe
        // `prctl`, `getppid` and `_exit`, and touches no memory but its copied `parent`.
        unsafe {
            cmd.pre_exec(move || {
                if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL, 0, 0, 0) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                // The parent died before the request took effect: nobody waits for this child.
                if libc::getppid() != parent {
                    libc::_exit(1);
                }
                Ok(())
            });
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = cmd;
}

fn tail_lines(text: &str, n: usize) -> String {
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

fn run_child(exe: &Path, args: &[String], job: &Job, tmp: &Path) -> Result<Value, JobFailure> {
    let fail = |error: String, code: Option<i32>, stderr: &str| JobFailure {
        error,
        exit_code: code,
        stderr_tail: tail_lines(stderr, STDERR_TAIL_LINES),
    };
    let input = serde_json::to_vec(job).map_err(|e| fail(format!("serialising the job: {e}"), None, ""))?;
    let mut cmd = Command::new(exe);
    cmd.args(args)
        .env("TMPDIR", tmp)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    die_with_parent(&mut cmd);
    let mut child = cmd
        .spawn()
        .map_err(|e| fail(format!("cannot start worker {}: {e}", exe.display()), None, ""))?;
    if let Some(mut stdin) = child.stdin.take() {
        // A child that dies before reading gives a broken pipe; its exit status tells why.
        let _ = stdin.write_all(&input);
    }
    let out = child
        .wait_with_output()
        .map_err(|e| fail(format!("waiting for worker: {e}"), None, ""))?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let reply = stdout
        .lines()
        .rev()
        .find_map(|l| l.strip_prefix(RESULT_PREFIX))
        .map(serde_json::from_str::<Reply>);
    let code = out.status.code();
    match reply {
        Some(Ok(Reply::Ok(v))) if out.status.success() => Ok(v),
        Some(Ok(Reply::Err(e))) => Err(fail(e, code, &stderr)),
        Some(Ok(Reply::Ok(_))) => Err(fail(
            format!("worker reported success but exited with {}", out.status),
            code,
            &stderr,
        )),
        Some(Err(e)) => Err(fail(format!("malformed worker reply: {e}"), code, &stderr)),
        None => Err(fail(
            format!("worker died without a result ({})", describe_status(&out.status)),
            code,
            &stderr,
        )),
    }
}

fn describe_status(status: &std::process::ExitStatus) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = status.signal() {
            return format!("killed by signal {sig}");
        }
    }
    status.to_string()
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    /// A job run by `/bin/sh -c SCRIPT` (the job's JSON on its stdin is not read).
    fn sh(script: &str, workers: usize) -> WorkerPool {
        WorkerPool::new("/bin/sh", workers).worker_args(vec!["-c".into(), script.into()])
    }

    fn job() -> Job {
        Job::new("test", serde_json::json!({})).unwrap()
    }

    #[test]
    fn a_child_killed_with_sigkill_leaves_no_temporary_files() {
        let outside = tempfile::tempdir().unwrap();
        let scratch = outside.path().join("scratch");
        let where_ = outside.path().join("where");
        // The child records its TMPDIR, writes a file there, and kills itself: it can remove
        // nothing.
        let script = format!(
            "printf %s \"$TMPDIR\" > '{}'; echo left > \"$TMPDIR/left\"; kill -KILL $$",
            where_.display()
        );
        // Looked at as the job is reported done, while the pool (and its directory) lives on.
        let seen = Mutex::new(None);
        let r = sh(&script, 1).scratch_dir(&scratch).run_with(&[job()], &|_, _| {
            let tmp = PathBuf::from(std::fs::read_to_string(&where_).unwrap());
            *seen.lock().unwrap() = Some((tmp.exists(), tmp));
        });
        let f = r[0].as_ref().expect_err("killed");
        assert!(f.error.contains("without a result"), "{}", f.error);
        let (exists, tmp) = seen.into_inner().unwrap().expect("reported");
        assert!(
            tmp.starts_with(&scratch),
            "TMPDIR {} not under {}",
            tmp.display(),
            scratch.display()
        );
        assert!(!exists, "{} left behind", tmp.display());
        // Nothing at all is left in the scratch directory once the run is over.
        let left: Vec<_> = std::fs::read_dir(&scratch).unwrap().collect();
        assert!(left.is_empty(), "{left:?}");
    }

    #[test]
    fn every_child_has_its_own_scratch_directory() {
        let outside = tempfile::tempdir().unwrap();
        let log = outside.path().join("log");
        let script = format!("printf '%s\\n' \"$TMPDIR\" >> '{}'", log.display());
        let r = sh(&script, 2)
            .scratch_dir(outside.path().join("s"))
            .run(&[job(), job(), job()]);
        assert_eq!(r.len(), 3);
        let dirs: std::collections::BTreeSet<String> = std::fs::read_to_string(&log)
            .unwrap()
            .lines()
            .map(String::from)
            .collect();
        assert_eq!(dirs.len(), 3, "{dirs:?}");
    }

    #[test]
    fn an_unusable_scratch_directory_fails_every_job_with_its_path() {
        let outside = tempfile::tempdir().unwrap();
        let file = outside.path().join("a-file");
        std::fs::write(&file, "").unwrap();
        let done = Mutex::new(Vec::new());
        let r = sh("exit 0", 1)
            .scratch_dir(&file)
            .run_with(&[job(), job()], &|i, _| done.lock().unwrap().push(i));
        assert_eq!(r.len(), 2);
        for x in &r {
            let e = &x.as_ref().expect_err("no scratch").error;
            assert!(e.contains("scratch directory") && e.contains("a-file"), "{e}");
        }
        assert_eq!(*done.lock().unwrap(), vec![0, 1]);
    }

    #[test]
    fn a_failure_shows_its_error_then_the_indented_stderr_tail() {
        let mut f = JobFailure {
            error: "worker exited with status 3".into(),
            exit_code: Some(3),
            stderr_tail: "first\nsecond".into(),
        };
        assert_eq!(
            f.to_string(),
            "worker exited with status 3\n  stderr:\n    first\n    second"
        );
        f.stderr_tail.clear();
        assert_eq!(f.to_string(), "worker exited with status 3");
    }

    #[test]
    fn the_last_result_line_and_the_exit_status_decide_a_job() {
        let run = |script: &str| sh(script, 1).run_with(&[job()], &|_, _| {}).remove(0);
        // Other output is ignored and the last result line counts.
        let ok = run(r#"echo noise; echo 'GRIT-WORKER-RESULT {"ok":1}'; echo 'GRIT-WORKER-RESULT {"ok":2}'"#);
        assert_eq!(ok.unwrap(), serde_json::json!(2));
        // Success on stdout but a failing exit status is a failure.
        let f = run(r#"echo 'GRIT-WORKER-RESULT {"ok":1}'; echo oops >&2; exit 3"#).unwrap_err();
        assert!(f.error.contains("reported success but exited"), "{}", f.error);
        assert_eq!((f.exit_code, f.stderr_tail.as_str()), (Some(3), "oops"));
        let f = run(r#"echo 'GRIT-WORKER-RESULT {"err":"no such goal"}'; exit 1"#).unwrap_err();
        assert_eq!((f.error.as_str(), f.exit_code), ("no such goal", Some(1)));
        let f = run("echo 'GRIT-WORKER-RESULT {'").unwrap_err();
        assert!(f.error.starts_with("malformed worker reply: "), "{}", f.error);
    }
}
