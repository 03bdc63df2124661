//! Finding (or provisioning) a `z3` binary, and talking to it over a pipe.
//!
//! Search order ([`find_z3`]):
//! 1. `GRIT_Z3`: path of a z3 binary (an error if set but not runnable);
//! 2. `z3` on `PATH`;
//! 3. the project cache `${GRIT_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/grit-sumo}/z3-solver-5.4.0.0`
//!    (a `pip --target` layout of the pinned `z3-solver==5.4.0.0` wheel; the binary is `bin/z3`);
//! 4. otherwise that directory is provisioned with
//!    `python3 -m pip install --no-deps --target <dir> z3-solver==5.4.0.0` and searched again.
//!
//! [`Z3Process`] keeps one `z3 -in -smt2` child for many queries, one round trip each: the
//! query's new base-level definitions (feature declarations and tree terms; see
//! [`super::smt`]), then `(push 1)` … `(check-sat)` `(echo "<verdict mark>")` `(get-value …)`
//! `(get-info :reason-unknown)` `(pop 1)` `(echo "<sentinel>")`. The mark separates the verdict
//! from the answers after it (on unsat z3 answers the `get-value` with an error, which is
//! ignored); the sentinel ends the answer. z3's `:timeout` bounds each check-sat (it answers
//! unknown); a child silent for the timeout plus a grace period is killed and
//! is replaced by a fresh one, as is a child that answered with an error. The child runs with
//! [`SOLVER_OPTIONS`](super::smt::SOLVER_OPTIONS).

use super::query::{Assignment, Query};
use super::sexpr::{parse_all, to_bool, to_f64, to_rational, Sexp};
use super::smt::{encode, Encoding, SmtQuery};
use super::{Backend, Outcome, VerifyError};
use crate::features::IN_CORRECT_LANE;
use crate::tree::GritModel;
use num_rational::BigRational;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::Duration;

/// The pinned wheel.
pub const Z3_WHEEL: &str = "z3-solver==5.4.0.0";
/// Its cache directory name.
pub const Z3_CACHE_NAME: &str = "z3-solver-5.4.0.0";

/// The project cache directory: `$GRIT_CACHE_DIR`, else `$XDG_CACHE_HOME/grit-sumo`, else
/// `$HOME/.cache/grit-sumo`.
pub fn cache_dir() -> Option<PathBuf> {
    crate::embedded::cache_dir()
}

fn runs(path: &Path) -> bool {
    Command::new(path)
        .arg("--version")
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .output()
        .map(|o| o.status.success() && String::from_utf8_lossy(&o.stdout).contains("Z3"))
        .unwrap_or(false)
}

fn in_wheel_dir(dir: &Path) -> Option<PathBuf> {
    ["bin/z3", "z3/bin/z3"]
        .iter()
        .map(|c| dir.join(c))
        .find(|p| p.is_file() && runs(p))
}

/// Finds a runnable z3 binary (see the module docs), provisioning the pinned wheel into the
/// project cache when there is none.
pub fn find_z3() -> Result<PathBuf, VerifyError> {
    if let Some(p) = std::env::var_os("GRIT_Z3").filter(|v| !v.is_empty()) {
        let p = PathBuf::from(p);
        return if runs(&p) {
            Ok(p)
        } else {
            Err(VerifyError::Solver(format!(
                "GRIT_Z3={} is not a runnable z3 binary",
                p.display()
            )))
        };
    }
    if let Some(path) = std::env::var_os("PATH") {
        for d in std::env::split_paths(&path) {
            let p = d.join("z3");
            if p.is_file() && runs(&p) {
                return Ok(p);
            }
        }
    }
    let Some(cache) = cache_dir() else {
        return Err(not_found(
            "no cache directory (GRIT_CACHE_DIR, XDG_CACHE_HOME and HOME unset)",
        ));
    };
    let dir = cache.join(Z3_CACHE_NAME);
    if let Some(p) = in_wheel_dir(&dir) {
        return Ok(p);
    }
    let mut why = String::new();
    for py in ["python3", "python"] {
        let st = Command::new(py)
            .args(["-m", "pip", "install", "--quiet", "--no-deps", "--target"])
            .arg(&dir)
            .arg(Z3_WHEEL)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .output();
        match st {
            Ok(o) if o.status.success() => {
                if let Some(p) = in_wheel_dir(&dir) {
                    return Ok(p);
                }
                why = format!(
                    "{py} -m pip installed {Z3_WHEEL} into {} but no runnable bin/z3 is there",
                    dir.display()
                );
            }
            Ok(o) => {
                why = format!(
                    "{py} -m pip install {Z3_WHEEL} failed: {}",
                    String::from_utf8_lossy(&o.stderr).trim()
                )
            }
            Err(e) => why = format!("{py}: {e}"),
        }
    }
    Err(not_found(&format!(
        "provisioning into {} failed: {why}",
        dir.display()
    )))
}

fn not_found(detail: &str) -> VerifyError {
    VerifyError::Solver(format!(
        "no z3 binary: set GRIT_Z3 to a z3 binary, put z3 on PATH, or let grit provision {Z3_WHEEL} with pip into \
         $GRIT_CACHE_DIR (default $XDG_CACHE_HOME/grit-sumo or ~/.cache/grit-sumo)/{Z3_CACHE_NAME}; {detail}"
    ))
}

const SENTINEL: &str = "@@grit-end@@";
/// Extra time beyond the query timeout before a silent child counts as hung.
const GRACE: Duration = Duration::from_secs(2);
/// Printed right after the verdict of a query.
const VERDICT: &str = "@@grit-verdict@@";

/// A running `z3 -in -smt2` child.
pub struct Z3Process {
    path: PathBuf,
    child: Child,
    stdin: ChildStdin,
    /// Answers from the child's stdout, one block of lines per sentinel (one wake-up per
    /// query, not one per line), and the lines of the current block not yet consumed.
    lines: Receiver<Vec<String>>,
    pending: std::collections::VecDeque<String>,
    timeout: Duration,
    /// Queries sent ([`Self::submit`]) whose answers have not been read yet.
    in_flight: usize,
    /// When the child started on the oldest query in flight, at the latest: when it was
    /// sent to an idle child, or when the answer before it arrived.
    busy_since: std::time::Instant,
    /// Names defined at the base level (feature declarations, tree terms), reused across
    /// queries, with the text that defined them.
    defined: Definitions,
}

/// The base-level definitions a solver process has been sent: name → text.
#[derive(Debug, Default)]
struct Definitions(std::collections::HashMap<String, String>);

impl Definitions {
    /// The text of those of `defs` not defined yet, which are then taken as defined. A name
    /// already defined with another text is an error: tree terms are named after a 64-bit hash
    /// of their text, and a collision must not reuse the wrong definition.
    fn pending(&mut self, defs: &[(String, String)]) -> Result<String, VerifyError> {
        use std::collections::hash_map::Entry;
        let mut text = String::new();
        for (n, d) in defs {
            match self.0.entry(n.clone()) {
                Entry::Vacant(e) => {
                    text.push_str(d);
                    e.insert(d.clone());
                }
                Entry::Occupied(e) if e.get() != d => {
                    return Err(VerifyError::Solver(format!(
                        "two different definitions named {n} in one z3 session (hash collision)"
                    )));
                }
                Entry::Occupied(_) => {}
            }
        }
        Ok(text)
    }
}

impl Z3Process {
    /// Starts z3 from `path` with a per-query timeout.
    pub fn start(path: &Path, timeout: Duration) -> Result<Self, VerifyError> {
        let mut child = Command::new(path)
            .args(["-in", "-smt2"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| VerifyError::Solver(format!("cannot start {}: {e}", path.display())))?;
        let stdin = child.stdin.take().expect("piped stdin");
        let stdout = child.stdout.take().expect("piped stdout");
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut block = Vec::new();
            for line in BufReader::new(stdout).lines() {
                let Ok(line) = line else { break };
                let end = line.trim() == SENTINEL;
                block.push(line);
                if end && tx.send(std::mem::take(&mut block)).is_err() {
                    return;
                }
            }
            // What came before the end of the output (the child died mid-answer).
            if !block.is_empty() {
                let _ = tx.send(block);
            }
        });
        let mut p = Z3Process {
            path: path.to_path_buf(),
            child,
            stdin,
            lines: rx,
            pending: Default::default(),
            timeout,
            in_flight: 0,
            busy_since: std::time::Instant::now(),
            defined: Default::default(),
        };
        // z3's own `:timeout` bounds the solving (it answers unknown); the round-trip deadline
        // (timeout plus a grace period for parsing and models) only catches a hung child.
        let ms = timeout.as_millis().max(1);
        p.send(&format!(
            "(set-option :print-success false)\n(set-option :produce-models true)\n{}(set-option :timeout {ms})\n",
            super::smt::SOLVER_OPTIONS
        ))?;
        Ok(p)
    }

    /// Finds z3 ([`find_z3`]) and starts it.
    pub fn start_default(timeout: Duration) -> Result<Self, VerifyError> {
        Self::start(&find_z3()?, timeout)
    }

    /// CPU time (user + system) the z3 child has used so far, from `/proc` (Linux); `None`
    /// where unavailable. Assumes the usual 100 clock ticks per second.
    pub fn cpu_seconds(&self) -> Option<f64> {
        let stat = std::fs::read_to_string(format!("/proc/{}/stat", self.child.id())).ok()?;
        // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
        let rest = &stat[stat.rfind(')')? + 2..];
        let f: Vec<&str> = rest.split_whitespace().collect();
        let ut: f64 = f.get(11)?.parse().ok()?;
        let st: f64 = f.get(12)?.parse().ok()?;
        Some((ut + st) / 100.0)
    }

    fn send(&mut self, text: &str) -> Result<(), VerifyError> {
        self.stdin
            .write_all(text.as_bytes())
            .and_then(|_| self.stdin.flush())
            .map_err(|e| VerifyError::Solver(format!("writing to z3: {e}")))
    }

    /// Sends `text` followed by the sentinel echo and returns the lines answered before it;
    /// `None` on timeout (the child is then restarted).
    fn round_trip(&mut self, text: &str) -> Result<Option<Vec<String>>, VerifyError> {
        if self.in_flight > 0 {
            return Err(VerifyError::Solver(
                "a z3 round trip while queries are in flight".into(),
            ));
        }
        self.send(&format!("{text}(echo \"{SENTINEL}\")\n"))?;
        let deadline = std::time::Instant::now() + self.timeout + GRACE;
        let mut out = Vec::new();
        loop {
            match self.next_line(deadline) {
                Ok(l) if l.trim() == SENTINEL => return Ok(Some(out)),
                Ok(l) => {
                    if l.trim_start().starts_with("(error") {
                        // A fresh child, so that the unread rest of this answer (and any
                        // definitions marked as sent) cannot reach the next query.
                        let msg = format!("z3: {}", l.trim());
                        self.restart()?;
                        return Err(VerifyError::Solver(msg));
                    }
                    if !l.trim().is_empty() {
                        out.push(l);
                    }
                }
                Err(RecvTimeoutError::Timeout) => {
                    self.restart()?;
                    return Ok(None);
                }
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(VerifyError::Solver("z3 exited unexpectedly".into()))
                }
            }
        }
    }

    /// The next line of the child's answers, waiting until `deadline` for the next block.
    fn next_line(&mut self, deadline: std::time::Instant) -> Result<String, RecvTimeoutError> {
        loop {
            if let Some(l) = self.pending.pop_front() {
                return Ok(l);
            }
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            let block = self.lines.recv_timeout(left)?;
            self.pending.extend(block);
        }
    }

    fn restart(&mut self) -> Result<(), VerifyError> {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let path = self.path.clone();
        *self = Z3Process::start(&path, self.timeout)?;
        Ok(())
    }

    /// Defines `(name, text)` at the base level unless already defined in this process.
    pub fn define(&mut self, defs: &[(String, String)]) -> Result<(), VerifyError> {
        let text = self.pending_definitions(defs)?;
        if text.is_empty() {
            return Ok(());
        }
        match self.round_trip(&text)? {
            Some(_) => Ok(()),
            None => Err(VerifyError::Solver(
                "timeout while sending base-level definitions".into(),
            )),
        }
    }

    /// The text of the definitions in `defs` not yet sent to this process, which are then
    /// taken as defined (the caller sends the text before anything that uses them).
    fn pending_definitions(&mut self, defs: &[(String, String)]) -> Result<String, VerifyError> {
        self.defined.pending(defs)
    }

    /// Checks an encoded query: `Ok(None)` for unsat, `Ok(Some(values))` for sat with the
    /// `get-value` answer, `Err` for unknown/timeouts (as [`Outcome::Unknown`] by the backend).
    pub fn check_text(
        &mut self,
        body: &str,
        get_value: &str,
    ) -> Result<Result<Option<Sexp>, String>, VerifyError> {
        self.check_with_definitions(&[], body, get_value)
    }

    /// [`Self::check_text`] after the definitions `defs` not yet sent, all in one round trip:
    /// `defs (push 1) body (check-sat) (echo mark) (get-value …) (get-info :reason-unknown)
    /// (pop 1) (echo sentinel)`. On unsat z3 answers the `get-value` with an error ("model is
    /// not available"), which is expected and ignored; an error before the verdict is a
    /// solver error.
    pub fn check_with_definitions(
        &mut self,
        defs: &[(String, String)],
        body: &str,
        get_value: &str,
    ) -> Result<Result<Option<Sexp>, String>, VerifyError> {
        self.submit(defs, body, get_value)?;
        self.receive()
    }

    /// Sends a query as [`Self::check_with_definitions`] does, without waiting for its
    /// answer: queries submitted before their predecessors are answered keep the child busy
    /// (it reads the next query as soon as it has answered one, instead of waiting for the
    /// caller to read the answer and send the next). [`Self::receive`] reads the answers in
    /// the order sent.
    pub fn submit(
        &mut self,
        defs: &[(String, String)],
        body: &str,
        get_value: &str,
    ) -> Result<(), VerifyError> {
        let pending = self.pending_definitions(defs)?;
        let mut text = String::with_capacity(pending.len() + body.len() + get_value.len() + 128);
        text.push_str(&pending);
        text.push_str("(push 1)\n");
        text.push_str(body);
        text.push_str("(check-sat)\n(echo \"");
        text.push_str(VERDICT);
        text.push_str("\")\n");
        text.push_str(get_value);
        text.push_str("(get-info :reason-unknown)\n(pop 1)\n(echo \"");
        text.push_str(SENTINEL);
        text.push_str("\")\n");
        if self.in_flight == 0 {
            self.busy_since = std::time::Instant::now();
        }
        self.send(&text)?;
        self.in_flight += 1;
        Ok(())
    }

    /// Queries submitted and not yet answered. A timeout or an error restarts the child, and
    /// the queries submitted after the one that failed are then lost (0 in flight): the caller
    /// submits them again.
    pub fn in_flight(&self) -> usize {
        self.in_flight
    }

    /// The answer to the oldest query in flight ([`Self::submit`]), as
    /// [`Self::check_with_definitions`] returns it. Its deadline runs from when the child
    /// could start on it (the previous answer, or its submission to an idle child).
    pub fn receive(&mut self) -> Result<Result<Option<Sexp>, String>, VerifyError> {
        if self.in_flight == 0 {
            return Err(VerifyError::Solver("no z3 query in flight".into()));
        }
        let deadline = self.busy_since + self.timeout + GRACE;
        let mut before: Vec<String> = Vec::new();
        let mut after: Vec<String> = Vec::new();
        let mut seen_mark = false;
        loop {
            match self.next_line(deadline) {
                Ok(l) if l.trim() == SENTINEL => break,
                Ok(l) if l.trim() == VERDICT => seen_mark = true,
                Ok(l) => {
                    if l.trim().is_empty() {
                        continue;
                    }
                    if seen_mark {
                        after.push(l);
                    } else if l.trim_start().starts_with("(error") {
                        // A fresh child, so that neither unread answers nor half-made
                        // definitions reach the next query.
                        let msg = format!("z3: {}", l.trim());
                        self.restart()?;
                        return Err(VerifyError::Solver(msg));
                    } else {
                        before.push(l);
                    }
                }
                Err(RecvTimeoutError::Timeout) => {
                    self.restart()?;
                    return Ok(Err(format!("timeout after {:?}", self.timeout)));
                }
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(VerifyError::Solver("z3 exited unexpectedly".into()))
                }
            }
        }
        self.in_flight -= 1;
        self.busy_since = std::time::Instant::now();
        let verdict = before.first().map(|s| s.trim().to_string()).unwrap_or_default();
        // After the mark: the get-value answer (sat) or an error line (otherwise), then the
        // reason-unknown answer, one S-expression each.
        let answers = parse_all(&after.join("\n")).unwrap_or_default();
        match verdict.as_str() {
            "unsat" => Ok(Ok(None)),
            "sat" => match answers.into_iter().next() {
                Some(v @ Sexp::List(_)) if !is_error(&v) => Ok(Ok(Some(v))),
                other => Err(VerifyError::Solver(format!(
                    "no get-value answer after sat: {other:?}"
                ))),
            },
            "unknown" => {
                let why = answers
                    .iter()
                    .rev()
                    .find(|a| !is_error(a))
                    .map(|a| format!("{a:?}"))
                    .unwrap_or_default();
                Ok(Err(format!("unknown {why}")))
            }
            other => {
                // Out of step with the child: start afresh.
                let msg = format!("unexpected z3 answer {other:?}");
                self.restart()?;
                Err(VerifyError::Solver(msg))
            }
        }
    }
}

/// Whether an answer is z3's `(error "...")`.
fn is_error(s: &Sexp) -> bool {
    matches!(s, Sexp::List(v) if v.first() == Some(&Sexp::Atom("error".into())))
}

impl Drop for Z3Process {
    fn drop(&mut self) {
        let _ = self.stdin.write_all(b"(exit)\n");
        let _ = self.stdin.flush();
        // Give z3 a moment to exit on its own, then make sure it is gone.
        for _ in 0..20 {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The Z3 backend: encodes each query ([`encode`]) and checks it in one long-lived child.
pub struct Z3Backend {
    proc: Z3Process,
    /// The posterior encoding used.
    pub encoding: Encoding,
}

impl Z3Backend {
    /// Starts z3 (found with [`find_z3`]).
    pub fn new(encoding: Encoding, timeout: Duration) -> Result<Self, VerifyError> {
        Ok(Z3Backend {
            proc: Z3Process::start_default(timeout)?,
            encoding,
        })
    }
}

impl Z3Backend {
    /// A backend over a process already started (for example, with [`Z3Process::start`] on a
    /// particular binary).
    pub fn from_process(proc: Z3Process, encoding: Encoding) -> Self {
        Z3Backend { proc, encoding }
    }

    /// CPU seconds used by the z3 child so far (see [`Z3Process::cpu_seconds`]).
    pub fn solver_cpu_seconds(&self) -> Option<f64> {
        self.proc.cpu_seconds()
    }
}

impl Backend for Z3Backend {
    fn name(&self) -> &'static str {
        "z3"
    }

    fn check(&mut self, model: &GritModel, q: &Query) -> Result<Outcome, VerifyError> {
        let enc = encode(model, q, self.encoding);
        let answer = self
            .proc
            .check_with_definitions(&enc.prelude, &enc.body, &enc.get_value_command())?;
        outcome(&enc, answer)
    }

    /// Pipelined: up to two queries (`WINDOW`) are sent ahead, so z3 goes from one query to the
    /// next without waiting for this process to read an answer, and the next query is
    /// encoded while z3 solves the current one (on the other core).
    fn check_each(
        &mut self,
        model: &GritModel,
        queries: &[&Query],
        done: &mut dyn FnMut(usize, Outcome) -> Result<(), VerifyError>,
    ) -> Result<(), VerifyError> {
        let mut in_flight: std::collections::VecDeque<(usize, SmtQuery)> = Default::default();
        let mut next = 0;
        while next < queries.len() || !in_flight.is_empty() {
            while next < queries.len() && in_flight.len() < WINDOW {
                let enc = encode(model, queries[next], self.encoding);
                self.proc
                    .submit(&enc.prelude, &enc.body, &enc.get_value_command())?;
                in_flight.push_back((next, enc));
                next += 1;
            }
            let Some((i, enc)) = in_flight.pop_front() else {
                break;
            };
            let answer = self.proc.receive()?;
            if self.proc.in_flight() < in_flight.len() {
                // The child was restarted (a hung query): the queries sent after this one
                // went with it, so they are sent again, in order.
                for (_, e) in &in_flight {
                    self.proc.submit(&e.prelude, &e.body, &e.get_value_command())?;
                }
            }
            done(i, outcome(&enc, answer)?)?;
        }
        Ok(())
    }
}

/// How many queries [`Z3Backend::check_each`] keeps sent ahead of the answer it waits for:
/// two are enough for z3 never to wait (one being solved, one queued behind it).
const WINDOW: usize = 2;

/// The outcome of an encoded query from z3's answer (the counterexample from its
/// `get-value`, with the values the facts fix).
fn outcome(enc: &SmtQuery, answer: Result<Option<Sexp>, String>) -> Result<Outcome, VerifyError> {
    match answer {
        Err(why) => Ok(Outcome::Unknown(why)),
        Ok(None) => Ok(Outcome::Verified),
        Ok(Some(sexp)) => {
            let Sexp::List(pairs) = sexp else {
                return Err(VerifyError::Solver("get-value answer is not a list".into()));
            };
            let mut a = Assignment::default();
            for (members, x) in &enc.fixed {
                for v in members {
                    a.values.insert(*v, *x);
                }
            }
            // Unranked real values, exact, per feature: embedded in floats together so that
            // comparisons with constants and between them keep their truth.
            let mut exact: Vec<Vec<(usize, BigRational)>> = vec![Vec::new(); enc.feature_constants.len()];
            let mut floats: Vec<(usize, f64)> = Vec::new();
            for (n, (pair, (name, members))) in pairs.iter().zip(&enc.values).enumerate() {
                let Sexp::List(kv) = pair else {
                    return Err(VerifyError::Solver(format!("bad get-value entry {pair:?}")));
                };
                if kv.len() != 2 || kv[0] != Sexp::Atom(name.clone()) {
                    return Err(VerifyError::Solver(format!(
                        "get-value entry {pair:?} is not for {name}"
                    )));
                }
                let Some(first) = members.first() else { continue };
                if first.feature == IN_CORRECT_LANE {
                    floats.push((n, if to_bool(&kv[1])? { 1.0 } else { 0.0 }));
                } else if let Some(Some(points)) = enc.value_points.get(n) {
                    floats.push((n, super::smt::unrank(points, to_f64(&kv[1])?)));
                } else if let Some(e) = exact.get_mut(first.feature) {
                    e.push((n, to_rational(&kv[1])?));
                } else {
                    floats.push((n, to_f64(&kv[1])?));
                }
            }
            for (f, vals) in exact.iter().enumerate() {
                let xs: Vec<BigRational> = vals.iter().map(|(_, x)| x.clone()).collect();
                let ys = super::smt::embed_exact(&enc.feature_constants[f], &xs);
                floats.extend(vals.iter().map(|(n, _)| *n).zip(ys));
            }
            for (n, x) in floats {
                for v in &enc.values[n].1 {
                    a.values.insert(*v, x);
                }
            }
            Ok(Outcome::Violated(a))
        }
    }
}

#[cfg(test)]
mod definition_tests {
    use super::Definitions;

    #[test]
    fn definitions_are_sent_once_and_a_name_clash_is_an_error() {
        let mut d = Definitions::default();
        let a = (
            "Lterm_1".to_string(),
            "(define-fun Lterm_1 () Real 1.0)\n".to_string(),
        );
        let b = (
            "Lterm_2".to_string(),
            "(define-fun Lterm_2 () Real 2.0)\n".to_string(),
        );
        assert_eq!(d.pending(std::slice::from_ref(&a)).unwrap(), a.1);
        // Already sent: nothing to send again; a new one is sent alone.
        assert_eq!(d.pending(&[a.clone(), b.clone()]).unwrap(), b.1);
        assert_eq!(d.pending(&[a.clone(), b.clone()]).unwrap(), "");
        // The same name with another text.
        let clash = (
            "Lterm_1".to_string(),
            "(define-fun Lterm_1 () Real 3.0)\n".to_string(),
        );
        let e = d.pending(&[clash]).unwrap_err().to_string();
        assert!(e.contains("Lterm_1") && e.contains("collision"), "{e}");
    }
}
