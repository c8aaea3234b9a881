//! Test helpers: the project's seeded generator with the draw these tests
//! use, and a positive-definiteness check.
#![allow(dead_code, clippy::neg_cmp_op_on_partial_ord)]

/// `armctl_rng::Rng` drawing uniformly in [-1, 1).
pub struct Rng(armctl_rng::Rng);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(armctl_rng::Rng::seed_from_u64(seed))
    }
    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0.uniform_in(-1.0, 1.0)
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
