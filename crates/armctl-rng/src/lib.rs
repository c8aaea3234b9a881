//! The seeded random generators of armctl, in one place: every random draw
//! of the project (sensor noise, IK restarts, test and benchmark data) comes
//! from here, so the same seed gives the same stream on every platform and
//! with every dependency version (no `rand`): the algorithms are fixed here
//! and use integer arithmetic plus `ln` and `sqrt` on f64.
//!
//! - [`SplitMix64`] (Steele, Lea & Flood 2014): one 64-bit word of state,
//!   the seeder of [`Rng`] and a fast generator where a short stream is
//!   enough (IK restarts, test data).
//! - [`Rng`]: xoshiro256** (Blackman & Vigna 2018) seeded through
//!   SplitMix64, with uniform and Gaussian (polar Box–Muller) draws.
//!
//! ```
//! use armctl_rng::Rng;
//! let mut a = Rng::seed_from_u64(7);
//! let mut b = Rng::seed_from_u64(7);
//! assert_eq!(a.normal(0.1), b.normal(0.1));
//! let u = a.uniform();
//! assert!((0.0..1.0).contains(&u));
//! ```

/// SplitMix64: a 64-bit counter through a bijective mixer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// The stream that starts after `seed`.
    pub const fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        unit(self.next_u64())
    }

    /// Uniform in [lo, hi).
    pub fn uniform_in(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

/// The top 53 bits of `bits` as a number in [0, 1).
fn unit(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// xoshiro256** with a cached second normal deviate.
#[derive(Debug, Clone, PartialEq)]
pub struct Rng {
    s: [u64; 4],
    spare_normal: Option<f64>,
}

impl Rng {
    /// A generator whose whole stream is fixed by `seed`.
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut sm = SplitMix64::new(seed);
        let s = [sm.next_u64(), sm.next_u64(), sm.next_u64(), sm.next_u64()];
        Rng {
            s,
            spare_normal: None,
        }
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let result = self.s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = self.s[1] << 17;
        self.s[2] ^= self.s[0];
        self.s[3] ^= self.s[1];
        self.s[1] ^= self.s[2];
        self.s[0] ^= self.s[3];
        self.s[2] ^= t;
        self.s[3] = self.s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        unit(self.next_u64())
    }

    /// Uniform in [lo, hi).
    pub fn uniform_in(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Standard normal deviate (polar Box–Muller; the pair's second value is cached).
    pub fn standard_normal(&mut self) -> f64 {
        if let Some(z) = self.spare_normal.take() {
            return z;
        }
        loop {
            let u = 2.0 * self.uniform() - 1.0;
            let v = 2.0 * self.uniform() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let m = (-2.0 * s.ln() / s).sqrt();
                self.spare_normal = Some(v * m);
                return u * m;
            }
        }
    }

    /// Normal deviate with standard deviation `sigma` (zero mean; exactly 0
    /// for `sigma = 0`, without drawing).
    pub fn normal(&mut self, sigma: f64) -> f64 {
        if sigma == 0.0 {
            0.0
        } else {
            sigma * self.standard_normal()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xoshiro_reference_stream() {
        // Reference values of xoshiro256** for state [1, 2, 3, 4]
        // (from the authors' C implementation, prng.di.unimi.it).
        let mut r = Rng {
            s: [1, 2, 3, 4],
            spare_normal: None,
        };
        let expect = [11520u64, 0, 1509978240, 1215971899390074240, 1216172134540287360];
        for e in expect {
            assert_eq!(r.next_u64(), e);
        }
    }

    #[test]
    fn splitmix_reference_stream() {
        // SplitMix64 from seed 0 (Vigna's reference implementation, splitmix64.c)
        let mut s = SplitMix64::new(0);
        assert_eq!(s.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(s.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(s.next_u64(), 0x06C4_5D18_8009_454F);
    }

    #[test]
    fn normal_moments() {
        let mut r = Rng::seed_from_u64(42);
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let z = r.standard_normal();
            s1 += z;
            s2 += z * z;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "var {var}");
    }

    #[test]
    fn uniform_stays_in_its_interval_and_fills_it() {
        let mut r = Rng::seed_from_u64(3);
        let mut s = SplitMix64::new(3);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for _ in 0..10_000 {
            for u in [r.uniform_in(-2.0, 5.0), s.uniform_in(-2.0, 5.0)] {
                assert!((-2.0..5.0).contains(&u));
                lo = lo.min(u);
                hi = hi.max(u);
            }
        }
        assert!(lo < -1.99 && hi > 4.99, "{lo} {hi}");
    }

    #[test]
    fn same_seed_same_stream() {
        let mut a = Rng::seed_from_u64(7);
        let mut b = Rng::seed_from_u64(7);
        for _ in 0..100 {
            assert_eq!(a.normal(0.3).to_bits(), b.normal(0.3).to_bits());
        }
    }
}

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
