//! Exact rational arithmetic for thresholds, leaf values and priors.
//!
//! Every finite `f64` is a dyadic rational `m · 2^e`. The SMT-LIB2 text of a value is that
//! rational written exactly as `(/ M.0 D.0)` with `D = 2^k` (or an integer `N.0`), never a rounded
//! decimal, so the solver decides exactly the comparisons the trees make in `f64`.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive};

/// The exact rational value of a finite `f64`; `None` for NaN and infinities.
pub fn ratio_of(x: f64) -> Option<BigRational> {
    BigRational::from_float(x)
}

/// Decomposes a finite `f64` as `(negative, m, k)` with `|x| = m / 2^k`, `m` odd or `k = 0`.
fn dyadic(x: f64) -> (bool, u64, i32) {
    let bits = x.to_bits();
    let negative = bits >> 63 == 1;
    let exp_bits = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1u64 << 52) - 1);
    let (mut m, mut e) = if exp_bits == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), exp_bits - 1075)
    };
    if m == 0 {
        return (negative, 0, 0);
    }
    while m & 1 == 0 && e < 0 {
        m >>= 1;
        e += 1;
    }
    // |x| = m · 2^e; for e < 0 that is m / 2^(−e).
    (negative, m, -e)
}

/// The SMT-LIB2 text of a finite `f64`, exact: `0.0`, `3.0`, `(/ 7.0 8.0)`, `(- (/ 1.0 2.0))`.
///
/// Panics are impossible; non-finite inputs are the caller's responsibility (checked when a
/// model is validated) and are written as `0.0` with `debug_assert`.
pub fn smt_real(x: f64) -> String {
    let mut s = String::new();
    write_smt_real(&mut s, x);
    s
}

/// Appends [`smt_real`]'s text to `out` (no temporary strings for ordinary sizes).
pub fn write_smt_real(out: &mut String, x: f64) {
    use std::fmt::Write as _;
    debug_assert!(x.is_finite(), "non-finite value {x} in SMT text");
    if !x.is_finite() || x == 0.0 {
        out.push_str("0.0");
        return;
    }
    let (negative, m, k) = dyadic(x);
    if negative {
        out.push_str("(- ");
    }
    // In u128 where it fits (thresholds, likelihoods and priors of ordinary size), with big
    // integers otherwise; the same text either way.
    let _ = if k <= 0 {
        // Integer: m · 2^(−k).
        let shift = (-k) as u32;
        if m.leading_zeros() + 64 > shift {
            write!(out, "{}.0", (m as u128) << shift)
        } else {
            write!(out, "{}.0", BigInt::from(m) << (shift as usize))
        }
    } else if k < 128 {
        write!(out, "(/ {m}.0 {}.0)", 1u128 << k)
    } else {
        let d = BigInt::one() << (k as usize);
        write!(out, "(/ {m}.0 {d}.0)")
    };
    if negative {
        out.push(')');
    }
}

/// The SMT-LIB2 text of an exact rational (`(/ n.0 d.0)`, negated with `(- ...)`).
pub fn smt_ratio(r: &BigRational) -> String {
    let neg = r.is_negative();
    let a = r.abs();
    let body = if a.denom().is_one() {
        format!("{}.0", a.numer())
    } else {
        format!("(/ {}.0 {}.0)", a.numer(), a.denom())
    };
    if neg {
        format!("(- {body})")
    } else {
        body
    }
}

/// The `f64` nearest to a rational (ties and huge values as `BigRational::to_f64` does).
pub fn ratio_to_f64(r: &BigRational) -> f64 {
    r.to_f64().unwrap_or(if r.is_negative() {
        f64::NEG_INFINITY
    } else {
        f64::INFINITY
    })
}

/// Whether a rational is exactly representable as an `f64` (then `ratio_to_f64` is exact).
pub fn is_exact_f64(r: &BigRational) -> bool {
    let f = ratio_to_f64(r);
    f.is_finite() && ratio_of(f).as_ref() == Some(r)
}

/// A value for counterexample tables: the shortest decimal that reads back as exactly this
/// `f64` (so a reader can place it against a tree's thresholds, however close), without an
/// exponent between 1e-9 and 1e15; whole numbers without decimals; ±∞ as `∞`.
pub fn short(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "∞" } else { "-∞" }.into();
    }
    // Exact either way; an exponent only where plain digits would run to dozens of zeros.
    if x.abs() < 1e-9 || x.abs() >= 1e15 {
        return format!("{x:e}");
    }
    format!("{x}")
}
