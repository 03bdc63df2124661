//! The native verifier agrees with Z3 on every proposition: on random small trees
//! (proptest), on a fixed set of random models, and on every committed `models/*.json`.

#[path = "data/verify/support.rs"]
mod support;

use grit_sumo::tree::GritModel;
use grit_sumo::verify::native::NativeBackend;
use grit_sumo::verify::z3::Z3Backend;
use grit_sumo::verify::{all_families, check_agreement, run, Domain, Encoding, FamilyOptions, Status};
use proptest::prelude::*;
use std::time::Duration;

fn agree(m: &GritModel, domain: Domain, enc: Encoding) -> (usize, usize) {
    let opts = FamilyOptions {
        domain,
        ..Default::default()
    };
    let props = all_families(m, &opts).unwrap();
    let native = run(m, &props, &mut NativeBackend).unwrap();
    let mut z = Z3Backend::new(enc, Duration::from_secs(30)).expect("z3");
    let z3 = run(m, &props, &mut z).unwrap();
    check_agreement(&native, &z3).unwrap();
    let mut verified = 0;
    for v in native.iter().chain(&z3) {
        assert!(
            !matches!(v.status, Status::Unknown(_)),
            "{}: {:?}",
            v.name,
            v.status
        );
        if let Status::Violated(c) = &v.status {
            assert!(
                c.replay_ok,
                "{} does not replay:\n{}",
                v.name,
                c.table(v.multi_scene)
            );
        } else {
            verified += 1;
        }
    }
    (verified / 2, props.len())
}

#[test]
fn agreement_on_fixed_random_models() {
    let mut both = [0usize; 2];
    for seed in 0..6u64 {
        let m = support::random_model(seed, 4, 4, 0.25);
        for (domain, enc) in [
            (Domain::Reference, Encoding::Ranked),
            (Domain::Physical, Encoding::Ranked),
            (Domain::Reference, Encoding::Linear),
            (Domain::Physical, Encoding::Nonlinear),
        ] {
            let (v, n) = agree(&m, domain, enc);
            both[0] += v;
            both[1] += n - v;
        }
    }
    // Both outcomes occur, so agreement is not trivial.
    assert!(both[0] > 0 && both[1] > 0, "verified/violated = {both:?}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]
    #[test]
    fn agreement_on_random_small_trees(seed in any::<u64>(), n in 2usize..4, depth in 1usize..4, phys in any::<bool>()) {
        let m = support::random_model(seed, n, depth, 0.3);
        let domain = if phys { Domain::Physical } else { Domain::Reference };
        let enc = if seed % 2 == 0 { Encoding::Ranked } else { Encoding::Linear };
        agree(&m, domain, enc);
    }
}

#[test]
fn agreement_on_committed_models() {
    let dir = grit_sumo::util::repo_dir().join("models");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "json"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    if files.is_empty() {
        println!("skipping: no committed models in {}", dir.display());
        return;
    }
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let m: GritModel = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        for (domain, enc) in [
            (Domain::Reference, Encoding::Ranked),
            (Domain::Physical, Encoding::Ranked),
            (Domain::Reference, Encoding::Linear),
        ] {
            let (v, n) = agree(&m, domain, enc);
            println!(
                "{} {domain:?} {enc:?}: {v} of {n} verified, backends agree",
                f.display()
            );
        }
    }
}

#[test]
fn counterexamples_replay_when_z3_picks_values_closer_than_floats() {
    // With every prior 1e-6 (the posteriors are those of uniform priors), z3 answers some
    // "path lengths shorter at t1" queries with path lengths a hair apart, or a hair below a
    // threshold: the counterexample's floats must keep those comparisons (they used to round
    // onto each other, and the replay failed).
    let path = grit_sumo::util::repo_dir().join("models/t_junction.json");
    let Ok(text) = std::fs::read_to_string(&path) else {
        println!("skipping: no {}", path.display());
        return;
    };
    let mut m: GritModel = serde_json::from_str(&text).unwrap();
    for p in &mut m.priors {
        p.prior = 1e-6;
    }
    let (v, n) = agree(&m, Domain::Reference, Encoding::Ranked);
    assert!(v < n, "some propositions are violated: {v} of {n} verified");
}
