//! The extra steps of `grit demo` that go beyond the offline evaluation: formal verification
//! of the trained model and one explained prediction (the online-scoring step lives in
//! [`crate::cosim`]). Each is a [`DemoStep`] that writes its own files into the report
//! directory and returns a Markdown section.

use crate::error::Error;
use crate::explain;
use crate::pipeline::{DemoContext, DemoStep, Progress, StepReport};
use crate::verify::{self, native::NativeBackend, props, query::Domain, smt::Encoding, z3, Status};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Verifies the proposition families (the paper's four and the reference's proposition 8) on
/// the trained model with the native exact verifier and, when a z3 binary can be found or
/// provisioned, with Z3 too (and checks that the two agree). Writes `verify/report.md` and every query as `verify/smt/*.smt2`.
#[derive(Debug, Clone, Copy)]
pub struct VerifyStep {
    /// Domain constraints used (physical by default: the reference's spurious counterexamples,
    /// negative speeds and the like, are excluded).
    pub domain: Domain,
}

impl Default for VerifyStep {
    fn default() -> Self {
        VerifyStep {
            domain: Domain::Physical,
        }
    }
}

impl DemoStep for VerifyStep {
    fn name(&self) -> &str {
        "verification"
    }

    fn output_files(&self, out: &Path) -> Vec<PathBuf> {
        vec![out.join("verify").join("report.md")]
    }

    fn run(&self, ctx: &DemoContext<'_>, progress: &dyn Progress) -> Result<StepReport, Error> {
        let opts = props::FamilyOptions {
            domain: self.domain,
            ..Default::default()
        };
        let props = props::all_families(ctx.model, &opts)?;
        progress.stage("verification", props.len() as u64);
        let native = verify::run(ctx.model, &props, &mut NativeBackend)?;
        // Z3 is optional here: the native verifier is exact; Z3 is a cross-check.
        let (backend, z3_note, native) =
            match z3::Z3Backend::new(Encoding::default(), Duration::from_secs(20)) {
                Ok(mut b) => {
                    let z = verify::run(ctx.model, &props, &mut b)?;
                    verify::check_agreement(&native, &z)?;
                    // The native verdicts, and z3's where the native search gave up.
                    let (merged, both) = verify::merge_verdicts(&native, &z);
                    let agree = verify::agreement(both, native.len());
                    let label = format!("z3+native ({agree})");
                    let note = match both == native.len() {
                        true => "Z3 and the native verifier agree on every proposition".to_string(),
                        false => format!("Z3 and the native verifier {agree}"),
                    };
                    (label, note, merged)
                }
                Err(e) => (
                    "native".to_string(),
                    format!("Z3 not available ({e}); native verifier only"),
                    native,
                ),
            };
        progress.finish();
        let dir = ctx.out.join("verify");
        let files = verify::write_smt_files(ctx.model, &props, Encoding::default(), &dir.join("smt"))?;
        let rep = verify::report(ctx.model, &backend, self.domain, &native);
        crate::util::write_bytes_atomic(&dir.join("report.md"), rep.as_bytes())?;
        let counts = verify::counts(&native);
        let mut md = String::new();
        let _ = writeln!(md, "Domain: {:?}. {z3_note}.\n", self.domain);
        let _ = writeln!(md, "| proposition family | verified |\n|---|---|");
        for (family, ok, n) in &counts {
            let _ = writeln!(
                md,
                "| {family} | {ok} of {n}{} |",
                verify::undecided_note(&native, family)
            );
        }
        if let Some(v) = native.iter().find(|v| matches!(v.status, Status::Violated(_))) {
            if let Status::Violated(c) = &v.status {
                let _ = writeln!(md, "\nA counterexample to `{}` ({}):\n", v.name, v.description);
                let _ = writeln!(md, "```\n{}```", c.table(v.multi_scene));
            }
        }
        let _ = writeln!(
            md,
            "\nEvery query is in `verify/smt/` ({} files, replayable with `z3 FILE`); details in `verify/report.md`.",
            files.len()
        );
        let summary = format!(
            "{} ({})",
            counts
                .iter()
                .map(|(f, ok, n)| format!("{f} {ok}/{n}"))
                .collect::<Vec<_>>()
                .join(", "),
            // "z3+native (agree)" as "z3 + native agree", and so on.
            backend
                .replacen('+', " + ", 1)
                .replace(" (", " ")
                .replace(')', "")
        );
        Ok(StepReport {
            markdown: md,
            summary,
        })
    }
}

/// Explains one real prediction from the test split: the first test vehicle (in episode,
/// vehicle, frame order) observed half-way (fraction 0.5) with at least two reachable goals.
/// Writes the trees of its goals as SVG and DOT into `explain/`.
#[derive(Debug, Clone, Copy, Default)]
pub struct ExplainStep;

impl DemoStep for ExplainStep {
    fn name(&self) -> &str {
        "an explained prediction"
    }

    fn run(&self, ctx: &DemoContext<'_>, _progress: &dyn Progress) -> Result<StepReport, Error> {
        let mut keys: Vec<(u32, u32, u32)> = ctx
            .test_rows
            .iter()
            .filter(|r| (r.fraction_observed - 0.5).abs() < 1e-9)
            .map(|r| (r.episode, r.agent_id, r.frame_id))
            .collect();
        keys.sort_unstable();
        keys.dedup();
        let pick = keys.into_iter().find(|k| {
            ctx.test_rows
                .iter()
                .filter(|r| (r.episode, r.agent_id, r.frame_id) == *k)
                .count()
                >= 2
        });
        let Some(key) = pick else {
            return Ok(StepReport {
                markdown: "No test sample at fraction 0.5 with two or more goals.\n".into(),
                summary: "no suitable test sample".into(),
            });
        };
        let rows: Vec<_> = ctx
            .test_rows
            .iter()
            .filter(|r| (r.episode, r.agent_id, r.frame_id) == key)
            .collect();
        let cands: Vec<_> = rows
            .iter()
            .map(|r| (r.possible_goal, r.goal_type, r.features))
            .collect();
        let ex = explain::explain_prediction(ctx.model, &cands)?;
        let true_goal = rows[0].true_goal;
        let dir = ctx.out.join("explain");
        for e in &ex {
            if let Some(t) = ctx
                .model
                .trees
                .iter()
                .find(|t| t.goal == e.goal && t.goal_type == e.goal_type)
            {
                let stem = format!("tree-G{}-{}", t.goal, t.goal_type);
                crate::util::write_bytes_atomic(
                    &dir.join(format!("{stem}.svg")),
                    explain::tree_svg(t).as_bytes(),
                )?;
                crate::util::write_bytes_atomic(
                    &dir.join(format!("{stem}.dot")),
                    explain::tree_dot(t).as_bytes(),
                )?;
            }
        }
        let mut md = String::new();
        let _ = writeln!(
            md,
            "Recording {}, vehicle {}, frame {} (half of its trajectory observed); true goal G{true_goal}.\n",
            key.0, key.1, key.2
        );
        let _ = writeln!(md, "```\n{}```", explain::render_explanation(&ex));
        let _ = writeln!(
            md,
            "\nThe trees of these goals are drawn in `explain/` (SVG and DOT)."
        );
        let best = ex
            .iter()
            .max_by(|a, b| a.posterior.total_cmp(&b.posterior).then(b.goal.cmp(&a.goal)))
            .expect("at least two goals");
        let summary = format!(
            "vehicle {} predicted G{} (P = {:.2}, true G{true_goal}): {}",
            key.1, best.goal, best.posterior, best.sentence
        );
        Ok(StepReport {
            markdown: md,
            summary,
        })
    }
}

/// Online scoring inside the running simulation: re-runs the test seeds in SUMO with GRIT
/// predicting every vehicle at every step ([`crate::cosim::online_evaluation`]), scores the
/// predictions with the metrics of the offline evaluation, and compares the two (they use the
/// same samples, so they should agree). Writes `online/`.
#[derive(Debug, Clone, Copy, Default)]
pub struct OnlineStep;

impl DemoStep for OnlineStep {
    fn name(&self) -> &str {
        "online scoring in the running simulation"
    }

    fn output_files(&self, out: &Path) -> Vec<PathBuf> {
        crate::cosim::online_report_files(&out.join("online"), true)
    }

    fn run(&self, ctx: &DemoContext<'_>, progress: &dyn Progress) -> Result<StepReport, Error> {
        let seeds: Vec<u64> = ctx.test_recordings.iter().map(|r| r.meta.id as u64).collect();
        let duration = ctx.test_recordings.first().map(|r| r.meta.duration);
        progress.stage("online scoring", seeds.len() as u64);
        let online = crate::cosim::online_evaluation(
            ctx.scenario,
            ctx.map,
            ctx.model,
            &seeds,
            duration,
            1,
            // Inline: the report's overhead is then GRIT's cost on SUMO's thread (on a second
            // thread GRIT's CPU time comes out higher, and the few seconds of these runs gain
            // nothing from the overlap).
            false,
            |_, _, _| {},
        )?;
        progress.finish();
        let dir = ctx.out.join("online");
        crate::cosim::write_online_report(
            &dir,
            &format!("{} online", ctx.scenario.name),
            &online.runs,
            &online.evals,
        )?;
        let offline = ctx.evaluation.mean_accuracy();
        let mut md = String::new();
        let _ = writeln!(
            md,
            "Test seeds {}, GRIT predicting every vehicle at every step (25 Hz).\n",
            crate::util::comma_list(&seeds)
        );
        let _ = writeln!(
            md,
            "| method | online accuracy (mean over fractions) | offline accuracy |\n|---|---|---|"
        );
        for e in &online.evals {
            let off = offline
                .iter()
                .find(|(m, _)| *m == e.method)
                .map_or(f64::NAN, |(_, a)| *a);
            let _ = writeln!(
                md,
                "| {} | {:.3} | {:.3} |",
                e.method,
                e.bin_average(|m| m.accuracy),
                off
            );
        }
        let ratio = online.overhead.ratio();
        let _ = writeln!(
            md,
            "\nOverhead (SUMO step + state read + GRIT) / (SUMO step + state read) in this run: \
             {ratio:.2} (summed times; the wall-clock ratio is in `online/overhead.txt`)."
        );
        let grit_online = online
            .evals
            .first()
            .map_or(f64::NAN, |e| e.bin_average(|m| m.accuracy));
        let summary = format!("GRIT accuracy {grit_online:.3} online (overhead ×{ratio:.2})");
        Ok(StepReport {
            markdown: md,
            summary,
        })
    }
}
