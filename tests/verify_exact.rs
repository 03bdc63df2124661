//! Exact rational printing, the S-expression reader, and replayable `.smt2` files.

#[path = "data/verify/support.rs"]
mod support;

use grit_sumo::verify::exact::{ratio_of, ratio_to_f64, smt_real};
use grit_sumo::verify::sexpr::{parse, parse_all, to_bool, to_rational, Sexp};
use grit_sumo::verify::{all_families, write_smt_files, Encoding, FamilyOptions};
use proptest::prelude::*;

fn roundtrip(x: f64) -> f64 {
    ratio_to_f64(&to_rational(&parse(&smt_real(x)).unwrap()).unwrap())
}

#[test]
fn exact_printing_known_values() {
    assert_eq!(smt_real(0.0), "0.0");
    assert_eq!(smt_real(3.0), "3.0");
    assert_eq!(smt_real(-2.0), "(- 2.0)");
    assert_eq!(smt_real(0.5), "(/ 1.0 2.0)");
    assert_eq!(smt_real(-0.375), "(- (/ 3.0 8.0))");
    // 0.1 is not 1/10: it is 3602879701896397 / 2^55.
    assert_eq!(smt_real(0.1), "(/ 3602879701896397.0 36028797018963968.0)");
    assert_eq!(smt_real(1e20), "100000000000000000000.0");
    // The smallest subnormal.
    let tiny = f64::from_bits(1);
    let s = smt_real(tiny);
    assert!(s.starts_with("(/ 1.0 ") && s.len() > 300, "{s}");
    assert_eq!(roundtrip(tiny), tiny);
}

proptest! {
    #[test]
    fn exact_printing_round_trips(bits in any::<u64>()) {
        let x = f64::from_bits(bits);
        prop_assume!(x.is_finite());
        let back = to_rational(&parse(&smt_real(x)).unwrap()).unwrap();
        prop_assert_eq!(&back, &ratio_of(x).unwrap());
        prop_assert_eq!(ratio_to_f64(&back).to_bits(), if x == 0.0 { 0.0f64.to_bits() } else { x.to_bits() });
    }
}

#[test]
fn sexpr_reader() {
    let v = parse("((x (/ 7.0 6.0)) (y (- 1.0)) (b true) (c false) (z 0.25) (w (- (/ 1.0 3.0))))").unwrap();
    let Sexp::List(items) = v else { panic!() };
    let val = |i: usize| match &items[i] {
        Sexp::List(kv) => kv[1].clone(),
        _ => panic!(),
    };
    let r = |i| to_rational(&val(i)).unwrap();
    assert_eq!(r(0), num_rational::BigRational::new(7.into(), 6.into()));
    assert_eq!(r(1), num_rational::BigRational::from_integer((-1).into()));
    assert!(to_bool(&val(2)).unwrap());
    assert!(!to_bool(&val(3)).unwrap());
    assert_eq!(r(4), num_rational::BigRational::new(1.into(), 4.into()));
    assert_eq!(r(5), num_rational::BigRational::new((-1).into(), 3.into()));
    // Comments, strings, quoted symbols.
    let all = parse_all("; c\n(echo \"a \"\" b\") |odd sym| x").unwrap();
    assert_eq!(all.len(), 3);
    assert_eq!(all[1], Sexp::Atom("odd sym".into()));
    // Malformed.
    assert!(parse("((x 1.0)").is_err());
    assert!(parse(")").is_err());
    assert!(to_rational(&parse("(/ 1.0 0.0)").unwrap()).is_err());
    assert!(to_rational(&parse("abc").unwrap()).is_err());
    assert!(to_bool(&parse("1.0").unwrap()).is_err());
}

/// Every query written by `write_smt_files` replays with `z3 file.smt2` to the verdict of the
/// native verifier, in every encoding.
#[test]
fn smt2_files_replay_with_z3() {
    let z3 = grit_sumo::verify::z3::find_z3().expect("z3 (provisioned into the cache)");
    let m = support::random_model(7, 4, 3, 0.3);
    for (enc, domain) in [
        (Encoding::Ranked, grit_sumo::verify::Domain::Reference),
        (Encoding::Ranked, grit_sumo::verify::Domain::Physical),
        (Encoding::Linear, grit_sumo::verify::Domain::Reference),
        (Encoding::Nonlinear, grit_sumo::verify::Domain::Physical),
    ] {
        let opts = FamilyOptions {
            domain,
            ..Default::default()
        };
        let props = all_families(&m, &opts).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let files = write_smt_files(&m, &props, enc, dir.path()).unwrap();
        assert_eq!(files.len(), props.len());
        let native =
            grit_sumo::verify::run(&m, &props, &mut grit_sumo::verify::native::NativeBackend).unwrap();
        for (f, v) in files.iter().zip(&native) {
            let text = std::fs::read_to_string(f).unwrap();
            assert!(text.contains("(set-logic QF_") && text.contains("(check-sat)"));
            // Numerals only as digits with `.0` style decimals: no exponents, no rounding.
            let exp_float = text
                .lines()
                .filter(|l| !l.starts_with(';'))
                .flat_map(|l| l.split(|c: char| c.is_whitespace() || c == '(' || c == ')'))
                .filter(|t| t.starts_with(|c: char| c.is_ascii_digit()))
                .any(|t| !t.bytes().all(|c| c.is_ascii_digit() || c == b'.'));
            assert!(!exp_float, "no exponent float syntax in {}", f.display());
            let out = std::process::Command::new(&z3).arg(f).output().unwrap();
            let ans = String::from_utf8_lossy(&out.stdout).trim().to_string();
            let expect = if matches!(v.status, grit_sumo::verify::Status::Verified) {
                "unsat"
            } else {
                "sat"
            };
            assert_eq!(ans, expect, "{}", f.display());
        }
    }
}
