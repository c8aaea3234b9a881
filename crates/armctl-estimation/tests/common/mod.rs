//! Test helpers: a seeded generator and a positive-definiteness check.
#![allow(dead_code, clippy::neg_cmp_op_on_partial_ord)]

/// xorshift64* — deterministic, seeded, no dependency.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        let mut s = self.0;
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        self.0 = s;
        (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// Cholesky-based test: `p` (n × n, row-major via the closure) is
/// symmetric positive definite.
pub fn is_spd(n: usize, p: impl Fn(usize, usize) -> f64) -> bool {
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            if p(i, j) != p(j, i) {
                return false;
            }
        }
    }
    for j in 0..n {
        let mut d = p(j, j);
        for k in 0..j {
            d -= l[j * n + k] * l[j * n + k];
        }
        if !(d > 0.0) || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        l[j * n + j] = d;
        for i in (j + 1)..n {
            let mut s = p(i, j);
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = s / d;
        }
    }
    true
}
