//! Median time per proposition per tree (or goal pair) with Z3 (one piped process, push/pop per
//! query, queries pipelined as `grit verify` sends them; also one at a time, in the same run)
//! and with the native verifier, on a realistic hand-generated model: 12 random trees
//! of depth up to 7. Prints a table (wall-clock medians; for Z3 also the solver's own CPU time
//! per query, mean over the family, from /proc); first the same medians over the committed
//! models (`models/*.json`, trees trained on the scenarios) and, per family, where a Z3 query's
//! time goes (encoding, check-sat, get-value); then divan times single queries.
//!
//! Run: `cargo bench --bench verify`.

#[path = "../tests/data/verify/support.rs"]
mod support;

use grit_sumo::tree::GritModel;
use grit_sumo::verify::native::NativeBackend;
use grit_sumo::verify::z3::Z3Backend;
use grit_sumo::verify::{
    all_families, family_queries, Backend, Domain, Encoding, Family, FamilyOptions, Proposition,
};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

fn model() -> &'static GritModel {
    static M: OnceLock<GritModel> = OnceLock::new();
    M.get_or_init(|| support::random_model(2021, 12, 7, 0.12))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median over queries of the per-query median over `reps` repetitions, in microseconds.
fn per_query(m: &GritModel, props: &[Proposition], b: &mut dyn Backend, reps: usize) -> f64 {
    let mut meds = Vec::new();
    for p in props {
        let mut ts = Vec::new();
        for _ in 0..reps {
            let t = Instant::now();
            let o = b.check(m, &p.query).expect("query decided");
            ts.push(t.elapsed().as_secs_f64() * 1e6);
            std::hint::black_box(o);
        }
        meds.push(median(ts));
    }
    median(meds)
}

/// Per query, the time from the previous query's decision to its own when `b` decides the
/// queries in one [`Backend::check_each`] call (pipelined for z3: the cost per proposition of
/// a whole run, as `grit verify` reports it), in microseconds.
fn intervals(m: &GritModel, props: &[Proposition], b: &mut dyn Backend) -> Vec<f64> {
    let qs: Vec<_> = props.iter().map(|p| &p.query).collect();
    let mut out = vec![0.0; qs.len()];
    let mut last = Instant::now();
    b.check_each(m, &qs, &mut |i, o| {
        let now = Instant::now();
        out[i] = (now - last).as_secs_f64() * 1e6;
        last = now;
        std::hint::black_box(o);
        Ok(())
    })
    .expect("queries decided");
    out
}

/// Per query, its time alone (submitted, then waited for) with [`Backend::check`].
fn one_at_a_time(m: &GritModel, props: &[Proposition], b: &mut dyn Backend) -> Vec<f64> {
    props
        .iter()
        .map(|p| {
            let t = Instant::now();
            let o = b.check(m, &p.query).expect("query decided");
            std::hint::black_box(o);
            t.elapsed().as_secs_f64() * 1e6
        })
        .collect()
}

/// Median over queries of the per-query median over the repetitions (`runs[rep][query]`).
fn median_of_medians(runs: &[Vec<f64>]) -> f64 {
    let n = runs[0].len();
    median(
        (0..n)
            .map(|q| median(runs.iter().map(|r| r[q]).collect()))
            .collect(),
    )
}

/// The committed models (`models/*.json`, trees trained by the pipeline), sorted by path.
fn committed_model_paths() -> Vec<std::path::PathBuf> {
    let dir = grit_sumo::util::repo_dir().join("models");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    paths.retain(|p| p.extension().is_some_and(|e| e == "json"));
    paths.sort();
    paths
}

/// The same table over the committed models.
fn committed_models() {
    let paths = committed_model_paths();
    if paths.is_empty() {
        println!(
            "no committed models under {}",
            grit_sumo::util::repo_dir().join("models").display()
        );
        return;
    }
    println!(
        "{:<20} {:<18} {:>8} {:>8} {:>13} {:>13} {:>13} {:>10} {:>9}",
        "model",
        "family",
        "domain",
        "queries",
        "z3 ranked µs",
        "one-by-one µs",
        "z3 linear µs",
        "native µs",
        "z3/native"
    );
    let (mut all_z, mut all_o, mut all_l, mut all_n) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for path in &paths {
        let m = GritModel::load(path).expect("model");
        // Per model (as `grit verify` runs), one z3 process per encoding. Each repetition runs
        // the family pipelined in the ranked encoding (as `grit verify` does), one query at a
        // time in the same process, and pipelined in the linear encoding, so that the three
        // see the same machine.
        let mut z3r = Z3Backend::new(Encoding::Ranked, Duration::from_secs(60)).expect("z3");
        let mut z3l = Z3Backend::new(Encoding::Linear, Duration::from_secs(60)).expect("z3");
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        for domain in [Domain::Reference, Domain::Physical] {
            let opts = FamilyOptions {
                domain,
                ..Default::default()
            };
            for fam in Family::ALL {
                let props = family_queries(&m, fam, &opts).unwrap();
                if props.is_empty() {
                    continue;
                }
                let (mut rr, mut ro, mut rl) = (Vec::new(), Vec::new(), Vec::new());
                for _ in 0..3 {
                    rr.push(intervals(&m, &props, &mut z3r));
                    ro.push(one_at_a_time(&m, &props, &mut z3r));
                    rl.push(intervals(&m, &props, &mut z3l));
                }
                let (zr, zo, zl) = (
                    median_of_medians(&rr),
                    median_of_medians(&ro),
                    median_of_medians(&rl),
                );
                let nat = per_query(&m, &props, &mut NativeBackend, 21);
                all_z.push(zr);
                all_o.push(zo);
                all_l.push(zl);
                all_n.push(nat);
                println!(
                    "{:<20} {:<18} {:>8} {:>8} {:>13.1} {:>13.1} {:>13.1} {:>10.2} {:>9.0}",
                    name,
                    fam.id(),
                    format!("{domain:?}").to_lowercase(),
                    props.len(),
                    zr,
                    zo,
                    zl,
                    nat,
                    zr / nat
                );
            }
        }
    }
    println!(
        "committed models, median per proposition per tree over (model, family, domain): z3 {:.1} µs (target < 1000; one query at a time {:.1} µs, ratio {:.2}; linear encoding {:.1} µs), native {:.2} µs (target < 10)",
        median(all_z.clone()),
        median(all_o.clone()),
        median(all_z) / median(all_o),
        median(all_l),
        median(all_n)
    );
}

/// Where a Z3 query's time goes, per family over the committed models (reference domain; one
/// z3 process; medians over the queries): encoding in Rust, sending the query's base-level
/// definitions not yet sent (one round trip; 0 µs-ish when all are reused), the round trip
/// push, body, check-sat, pop, and the same with the counterexample's `get-value` (a model is
/// built on sat).
fn z3_breakdown() {
    use grit_sumo::verify::smt::encode;
    use grit_sumo::verify::z3::Z3Process;
    let paths = committed_model_paths();
    let mut z = Z3Process::start_default(Duration::from_secs(60)).expect("z3");
    // The fixed cost of a round trip: push, an empty body, check-sat (sat at once), pop.
    let rt: Vec<f64> = (0..200)
        .map(|_| {
            let t = Instant::now();
            let r = z.check_text("", "(get-value (true))\n").expect("z3");
            assert!(matches!(r, Ok(Some(_))), "an empty query is sat");
            t.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    println!(
        "round trip of an empty query (push, check-sat, get-value, pop): {:.1} µs (median of 200)",
        median(rt)
    );
    println!(
        "{:<18} {:>8} {:>10} {:>12} {:>10} {:>16} {:>8}",
        "family", "queries", "encode µs", "new defs µs", "check µs", "check+value µs", "sat"
    );
    for fam in Family::ALL {
        let (mut te, mut td, mut tc, mut tv, mut n, mut sat) = (vec![], vec![], vec![], vec![], 0, 0);
        for path in &paths {
            let m = GritModel::load(path).expect("model");
            for p in family_queries(&m, fam, &FamilyOptions::default()).unwrap() {
                let t = Instant::now();
                let e = encode(&m, &p.query, Encoding::Ranked);
                te.push(t.elapsed().as_secs_f64() * 1e6);
                let t = Instant::now();
                z.define(&e.prelude).expect("z3");
                td.push(t.elapsed().as_secs_f64() * 1e6);
                let t = Instant::now();
                let r = z.check_with_definitions(&[], &e.body, "").expect("z3");
                tc.push(t.elapsed().as_secs_f64() * 1e6);
                let t = Instant::now();
                let v = z
                    .check_with_definitions(&[], &e.body, &e.get_value_command())
                    .expect("z3");
                assert_eq!(v.is_ok(), r.is_ok(), "{}: the same verdict", p.query.name);
                tv.push(t.elapsed().as_secs_f64() * 1e6);
                n += 1;
                sat += usize::from(matches!(r, Ok(Some(_))));
            }
        }
        if n > 0 {
            println!(
                "{:<18} {:>8} {:>10.1} {:>12.1} {:>10.1} {:>16.1} {:>8}",
                fam.id(),
                n,
                median(te),
                median(td),
                median(tc),
                median(tv),
                sat
            );
        }
    }
}

fn main() {
    committed_models();
    z3_breakdown();
    let m = model();
    let st = grit_sumo::explain::tree_stats(m);
    println!(
        "model: {} trees, average depth {:.2}, {} leaves in total",
        st.len(),
        grit_sumo::explain::average_depth(&st),
        st.iter().map(|s| s.leaves).sum::<usize>()
    );
    println!(
        "{:<18} {:>8} {:>8} {:>14} {:>13} {:>14} {:>14} {:>9}",
        "family", "domain", "queries", "z3 ranked µs", "z3 CPU µs", "z3 nonlin µs", "native µs", "z3/native"
    );
    let mut z3l = Z3Backend::new(Encoding::Ranked, Duration::from_secs(60)).expect("z3");
    let mut z3n = Z3Backend::new(Encoding::Nonlinear, Duration::from_secs(60)).expect("z3");
    let mut all_z = Vec::new();
    let mut all_n = Vec::new();
    for domain in [Domain::Reference, Domain::Physical] {
        let opts = FamilyOptions {
            domain,
            ..Default::default()
        };
        for fam in Family::ALL {
            let props = family_queries(m, fam, &opts).unwrap();
            let cpu0 = z3l.solver_cpu_seconds().unwrap_or(f64::NAN);
            let runs: Vec<Vec<f64>> = (0..3).map(|_| intervals(m, &props, &mut z3l)).collect();
            let zl = median_of_medians(&runs);
            let cpu = (z3l.solver_cpu_seconds().unwrap_or(f64::NAN) - cpu0) * 1e6 / (3 * props.len()) as f64;
            let zn = per_query(m, &props, &mut z3n, 1);
            let nat = per_query(m, &props, &mut NativeBackend, 21);
            all_z.push(zl);
            all_n.push(nat);
            println!(
                "{:<18} {:>8} {:>8} {:>14.1} {:>13.0} {:>14.1} {:>14.2} {:>9.0}",
                fam.id(),
                format!("{domain:?}").to_lowercase(),
                props.len(),
                zl,
                cpu,
                zn,
                nat,
                zl / nat
            );
        }
    }
    println!(
        "median per proposition per tree over the families: z3 {:.1} µs (target < 1000), native {:.2} µs (target < 10); paper: 65.2 ms",
        median(all_z),
        median(all_n)
    );
    divan::main();
}

fn queries(fam: Family) -> Vec<Proposition> {
    family_queries(model(), fam, &FamilyOptions::default()).unwrap()
}

#[divan::bench(args = [Family::LaneLikelihood, Family::Oncoming, Family::CorrectLaneHighest, Family::Entropy])]
fn native_one_query(b: divan::Bencher, fam: Family) {
    let props = queries(fam);
    let q = &props[0].query;
    b.bench(|| NativeBackend.check(model(), q).unwrap());
}

#[divan::bench(args = [Family::LaneLikelihood, Family::CorrectLaneHighest], sample_count = 20)]
fn z3_one_query(b: divan::Bencher, fam: Family) {
    let props = queries(fam);
    let q = &props[0].query;
    let mut z = Z3Backend::new(Encoding::Ranked, Duration::from_secs(60)).unwrap();
    b.bench_local(|| z.check(model(), q).unwrap());
}

#[divan::bench(sample_count = 5)]
fn native_all_families(b: divan::Bencher) {
    let props = all_families(model(), &FamilyOptions::default()).unwrap();
    b.bench(|| grit_sumo::verify::run(model(), &props, &mut NativeBackend).unwrap());
}
