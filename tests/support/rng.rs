//! A tiny deterministic xorshift64 generator for tests that sample many inputs.

/// Uniform values in [0, 1) from a xorshift64 sequence started at `seed` (non-zero).
pub fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut rng = seed;
    move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64
    }
}
