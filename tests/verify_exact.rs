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

/// Parses one S-expression that must be well formed.
fn sx(text: &str) -> Sexp {
    parse(text).unwrap()
}

fn atom(s: &str) -> Sexp {
    Sexp::Atom(s.into())
}

#[test]
fn sexpr_reader_token_edges() {
    // Pins the reader's lexical cases one by one (mutation testing found each unchecked):
    // empty lists, atoms ending the text, comments at the end without a newline, strings
    // with doubled quotes and the empty string, quoted symbols, and the errors for each
    // unclosed form (errors, not panics).
    assert_eq!(sx("()"), Sexp::List(vec![]));
    assert_eq!(
        sx("(a (b) ())"),
        Sexp::List(vec![atom("a"), Sexp::List(vec![atom("b")]), Sexp::List(vec![])])
    );
    // Atoms stop at parentheses, quotes, comments and whitespace.
    assert_eq!(
        parse_all("ab(cd)ef;gh\nij\t\"k\"").unwrap(),
        vec![
            atom("ab"),
            Sexp::List(vec![atom("cd")]),
            atom("ef"),
            atom("ij"),
            atom("\"k\"")
        ]
    );
    assert_eq!(parse_all("x ; to the end").unwrap(), vec![atom("x")]);
    assert_eq!(parse_all("; only a comment").unwrap(), vec![]);
    assert_eq!(parse_all("  \n ").unwrap(), vec![]);
    // Strings keep their quotes; a doubled quote is one quote inside the string.
    assert_eq!(sx("\"\""), atom("\"\""));
    assert_eq!(sx("\"ab\""), atom("\"ab\""));
    assert_eq!(
        parse_all("\"a\"\"b\" c").unwrap(),
        vec![atom("\"a\"\"b\""), atom("c")]
    );
    assert_eq!(parse_all("\"\" \"\"").unwrap(), vec![atom("\"\""), atom("\"\"")]);
    assert_eq!(
        sx("(error \"x (y)\")"),
        Sexp::List(vec![atom("error"), atom("\"x (y)\"")])
    );
    // A quoted symbol loses its bars and may hold anything but a bar.
    assert_eq!(sx("|ab|"), atom("ab"));
    assert_eq!(
        parse_all("|a (b) \"c| d").unwrap(),
        vec![atom("a (b) \"c"), atom("d")]
    );
    assert_eq!(sx("||"), atom(""));
    // Exactly one expression for `parse`.
    assert!(parse("a b").is_err());
    assert!(parse("").is_err());
    assert!(parse("; nothing").is_err());
    assert_eq!(sx(" a "), atom("a"));
    // Unclosed forms: errors that say what is unclosed.
    for (text, needle) in [
        ("(a", "unclosed '('"),
        ("(", "unclosed '('"),
        ("\"ab", "unclosed string"),
        ("\"", "unclosed string"),
        ("\"a\"\"", "unclosed string"),
        ("|ab", "unclosed |symbol|"),
        ("|", "unclosed |symbol|"),
        (")", "unexpected ')'"),
        ("a)", "unexpected ')'"),
    ] {
        let e = parse_all(text).unwrap_err().to_string();
        assert!(e.contains(needle), "{text:?}: {e}");
    }
}

#[test]
fn sexpr_values_operators_and_signs() {
    use grit_sumo::verify::sexpr::{decimal, to_f64};
    use num_rational::BigRational;
    let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    let r = |t: &str| to_rational(&sx(t));
    // Pins each operator of `to_rational` with values no other operator gives.
    assert_eq!(r("(- 3.0)").unwrap(), q(-3, 1));
    assert_eq!(r("(- 5.0 3.0)").unwrap(), q(2, 1));
    assert_eq!(r("(- 10.0 3.0 2.0)").unwrap(), q(5, 1));
    assert_eq!(r("(+ 1.0 2.0)").unwrap(), q(3, 1));
    assert_eq!(r("(+ 1.5 2.0 0.25)").unwrap(), q(15, 4));
    assert_eq!(r("(* 2.0 5.0)").unwrap(), q(10, 1));
    assert_eq!(r("(* 2.0 5.0 0.5)").unwrap(), q(5, 1));
    assert_eq!(r("(/ 7.0 2.0)").unwrap(), q(7, 2));
    assert_eq!(r("(/ (- 7.0) (+ 1.0 1.0))").unwrap(), q(-7, 2));
    // Not values: no operands for `-`, a division by zero or with other than two operands,
    // an unknown operator, a list not headed by an operator.
    for t in [
        "(-)",
        "(/ 1.0 0.0)",
        "(/ 6.0)",
        "(/ 8.0 2.0 2.0)",
        "(% 7.0 2.0)",
        "((- 1.0) 2.0)",
        "()",
        "true",
    ] {
        assert!(r(t).is_err(), "{t}");
    }
    // Decimals: digits, optionally a point and more digits; no sign, no exponent, no
    // separators (a sign is written `(- x)` in solver syntax).
    assert_eq!(decimal("3"), Some(q(3, 1)));
    assert_eq!(decimal("0.125"), Some(q(1, 8)));
    assert_eq!(decimal("12.50"), Some(q(25, 2)));
    for s in [
        "", ".5", "-3", "+3", "-3.5", "3.-5", "3.+5", "1e3", "1_0", "3.x", "x.5", "3.5.1",
    ] {
        assert_eq!(decimal(s), None, "{s:?}");
    }
    // `to_f64`: the nearest f64 of the same value, whichever form the value takes.
    let f = |t: &str| to_f64(&sx(t)).unwrap();
    assert_eq!(f("5.0"), 5.0);
    assert_eq!(f("(- 3.0)"), -3.0);
    assert_eq!(f("(- 0.0)").to_bits(), 0.0f64.to_bits());
    assert_eq!(f("(+ 5.0)"), 5.0);
    assert_eq!(f("(* 2.0 3.0)"), 6.0);
    assert_eq!(f("(- 5.0 3.0)"), 2.0);
    assert_eq!(f("(/ 1.0 4.0)"), 0.25);
    for t in ["+5.0", "(/ 1.0 0.0)", "(/ (- 1.0) 0.0)", "abc.0"] {
        assert!(to_f64(&sx(t)).is_err(), "{t}");
    }
    // A numerator above 2^53 over a small denominator: (2^53 + 1) / 3 is the integer
    // 3002399751580331 (below 2^53, so exactly an f64); rounding the numerator first (to
    // 2^53) would give 2^53 / 3 rounded, 3002399751580330.5.
    assert_eq!(f("(/ 9007199254740993.0 3.0)"), 3002399751580331.0);
    // A denominator above 2^53: (2^53 − 1) / (2^53 + 1) = 1 − 2^-52 + about 2^-105, nearest
    // f64 1 − 2^-52; rounding the denominator first (to 2^53) would give 1 − 2^-53.
    assert_eq!(f("(/ 9007199254740991.0 9007199254740993.0)"), 1.0 - f64::EPSILON);
    // Booleans are exactly `true` and `false`.
    assert!(to_bool(&atom("true")).unwrap());
    assert!(!to_bool(&atom("false")).unwrap());
    for t in ["True", "0", "1", "\"true\"", "(true)"] {
        assert!(to_bool(&sx(t)).is_err(), "{t}");
    }
}
