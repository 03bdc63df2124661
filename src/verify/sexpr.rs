//! A small S-expression reader for solver answers (`((x (/ 7.0 6.0)) (b true))`).

use super::VerifyError;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};

/// An S-expression.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Sexp {
    /// A symbol, numeral, decimal or string literal (strings keep their quotes).
    Atom(String),
    /// A parenthesised list.
    List(Vec<Sexp>),
}

/// Parses all S-expressions in `text`.
pub fn parse_all(text: &str) -> Result<Vec<Sexp>, VerifyError> {
    let chars: Vec<char> = text.chars().collect();
    let mut pos = 0usize;
    let mut out = Vec::new();
    loop {
        skip_ws(&chars, &mut pos);
        if pos >= chars.len() {
            return Ok(out);
        }
        out.push(parse_one(&chars, &mut pos)?);
    }
}

/// Parses exactly one S-expression.
pub fn parse(text: &str) -> Result<Sexp, VerifyError> {
    let mut v = parse_all(text)?;
    if v.len() != 1 {
        return Err(VerifyError::Solver(format!(
            "expected one S-expression, found {} in {text:?}",
            v.len()
        )));
    }
    Ok(v.remove(0))
}

fn skip_ws(c: &[char], pos: &mut usize) {
    while *pos < c.len() {
        if c[*pos].is_whitespace() {
            *pos += 1;
        } else if c[*pos] == ';' {
            while *pos < c.len() && c[*pos] != '\n' {
                *pos += 1;
            }
        } else {
            break;
        }
    }
}

fn parse_one(c: &[char], pos: &mut usize) -> Result<Sexp, VerifyError> {
    skip_ws(c, pos);
    let bad = |m: &str, p: usize| VerifyError::Solver(format!("S-expression: {m} at offset {p}"));
    match c.get(*pos) {
        None => Err(bad("unexpected end", *pos)),
        Some(')') => Err(bad("unexpected ')'", *pos)),
        Some('(') => {
            *pos += 1;
            let mut items = Vec::new();
            loop {
                skip_ws(c, pos);
                match c.get(*pos) {
                    None => return Err(bad("unclosed '('", *pos)),
                    Some(')') => {
                        *pos += 1;
                        return Ok(Sexp::List(items));
                    }
                    _ => items.push(parse_one(c, pos)?),
                }
            }
        }
        Some('"') => {
            let start = *pos;
            *pos += 1;
            while *pos < c.len() {
                if c[*pos] == '"' {
                    // SMT-LIB escapes a quote by doubling it.
                    if c.get(*pos + 1) == Some(&'"') {
                        *pos += 2;
                        continue;
                    }
                    *pos += 1;
                    return Ok(Sexp::Atom(c[start..*pos].iter().collect()));
                }
                *pos += 1;
            }
            Err(bad("unclosed string", start))
        }
        Some('|') => {
            let start = *pos;
            *pos += 1;
            while *pos < c.len() && c[*pos] != '|' {
                *pos += 1;
            }
            if *pos >= c.len() {
                return Err(bad("unclosed |symbol|", start));
            }
            *pos += 1;
            Ok(Sexp::Atom(c[start + 1..*pos - 1].iter().collect()))
        }
        Some(_) => {
            let start = *pos;
            while *pos < c.len() && !c[*pos].is_whitespace() && !"()\";".contains(c[*pos]) {
                *pos += 1;
            }
            Ok(Sexp::Atom(c[start..*pos].iter().collect()))
        }
    }
}

/// A numeral or decimal (`3`, `3.0`, `0.125`) as an exact rational.
pub fn decimal(s: &str) -> Option<BigRational> {
    let (int, frac) = match s.split_once('.') {
        Some((a, b)) => (a, b),
        None => (s, ""),
    };
    if int.is_empty() || !int.bytes().all(|b| b.is_ascii_digit()) || !frac.bytes().all(|b| b.is_ascii_digit())
    {
        return None;
    }
    let digits = format!("{int}{frac}");
    let n: BigInt = digits.parse().ok()?;
    let d = num_traits::pow(BigInt::from(10), frac.len());
    Some(BigRational::new(n, d))
}

/// A real value in solver syntax: decimals, `(- x)`, `(/ a b)`, `(- a b)`, `(+ a b)`, `(* a b)`.
pub fn to_rational(e: &Sexp) -> Result<BigRational, VerifyError> {
    let bad = || VerifyError::Solver(format!("not a rational value: {e:?}"));
    match e {
        Sexp::Atom(a) => decimal(a).ok_or_else(bad),
        Sexp::List(v) => {
            let (Some(Sexp::Atom(op)), args) = (v.first(), &v[1.min(v.len())..]) else {
                return Err(bad());
            };
            let vals: Result<Vec<_>, _> = args.iter().map(to_rational).collect();
            let vals = vals?;
            match (op.as_str(), vals.len()) {
                ("-", 1) => Ok(-vals[0].clone()),
                ("-", n) if n >= 2 => Ok(vals[1..].iter().fold(vals[0].clone(), |a, b| a - b)),
                ("+", _) => Ok(vals.iter().fold(BigRational::zero(), |a, b| a + b)),
                ("*", _) => Ok(vals.iter().fold(BigRational::one(), |a, b| a * b)),
                ("/", 2) if !vals[1].is_zero() => Ok(&vals[0] / &vals[1]),
                _ => Err(bad()),
            }
        }
    }
}

/// The `f64` nearest to a real value in solver syntax (as [`to_rational`] then
/// [`ratio_to_f64`](super::exact::ratio_to_f64)), without big-number arithmetic for the forms
/// z3 prints for these models: an integer `N.0`, `(/ N.0 D.0)` with both at most 2^53 or `D` a
/// power of two (one rounding: the `u128 → f64` conversion and IEEE division are correctly
/// rounded, and dividing by a power of two is exact here), and their negations `(- x)`.
pub fn to_f64(e: &Sexp) -> Result<f64, VerifyError> {
    fn int(a: &Sexp) -> Option<u128> {
        let Sexp::Atom(a) = a else { return None };
        let digits = a.strip_suffix(".0")?;
        if digits.is_empty() || digits.len() > 38 || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        digits.parse().ok()
    }
    fn fast(e: &Sexp) -> Option<f64> {
        if let Some(n) = int(e) {
            return Some(n as f64);
        }
        let Sexp::List(v) = e else { return None };
        match (v.first(), v.len()) {
            (Some(Sexp::Atom(op)), 2) if op == "-" => fast(&v[1]).map(|x| if x == 0.0 { 0.0 } else { -x }),
            (Some(Sexp::Atom(op)), 3) if op == "/" => {
                let (n, d) = (int(&v[1])?, int(&v[2])?);
                const EXACT: u128 = 1 << 53;
                ((d != 0 && n <= EXACT && d <= EXACT) || d.is_power_of_two()).then(|| n as f64 / d as f64)
            }
            _ => None,
        }
    }
    match fast(e) {
        Some(x) => Ok(x),
        None => Ok(super::exact::ratio_to_f64(&to_rational(e)?)),
    }
}

/// A Boolean value (`true` / `false`).
pub fn to_bool(e: &Sexp) -> Result<bool, VerifyError> {
    match e {
        Sexp::Atom(a) if a == "true" => Ok(true),
        Sexp::Atom(a) if a == "false" => Ok(false),
        _ => Err(VerifyError::Solver(format!("not a Boolean value: {e:?}"))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn slow(e: &Sexp) -> f64 {
        crate::verify::exact::ratio_to_f64(&to_rational(e).unwrap())
    }

    fn ratio(n: u128, d: u128, neg: bool) -> Sexp {
        let r = if d == 1 {
            format!("{n}.0")
        } else {
            format!("(/ {n}.0 {d}.0)")
        };
        let text = if neg { format!("(- {r})") } else { r };
        parse_all(&text).unwrap().remove(0)
    }

    #[test]
    fn fast_values_equal_the_exact_rounding_on_z3_forms() {
        for (n, d) in [
            (0, 1),
            (3, 1),
            (192421302269969651653, 2305843009213693952),
            (13298273, 131072),
            (1, 3),
            (2, 3),
            ((1 << 53) + 1, 1),
            ((1 << 53) + 1, 1 << 60),
            (u128::MAX / 3, 1 << 100),
        ] {
            for neg in [false, true] {
                let e = ratio(n, d, neg);
                assert_eq!(to_f64(&e).unwrap().to_bits(), slow(&e).to_bits(), "{e:?}");
            }
        }
        // Not a fast form (a non-dyadic denominator above 2^53): the exact path.
        let e = ratio(1, (1 << 60) + 1, false);
        assert_eq!(to_f64(&e).unwrap(), slow(&e));
        assert!(to_f64(&parse_all("(/ 1.0 0.0)").unwrap()[0]).is_err());
    }

    proptest! {
        #[test]
        fn fast_values_equal_the_exact_rounding(n in any::<u128>(), k in 0u32..127, small in 1u64..(1 << 53), neg: bool) {
            let n = n >> (n % 7 * 16);
            let e = ratio(n, 1u128 << k, neg);
            prop_assert_eq!(to_f64(&e).unwrap().to_bits(), slow(&e).to_bits());
            let e = ratio(n % (1 << 53), small as u128, neg);
            prop_assert_eq!(to_f64(&e).unwrap().to_bits(), slow(&e).to_bits());
        }
    }
}
