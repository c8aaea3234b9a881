//! Shared helpers for the integration tests: a seeded generator, random
//! configurations inside joint limits, the robots under test.
#![allow(dead_code)]

use armctl_dynamics::{robots, Model};
use nalgebra::DVector;

/// SplitMix64: deterministic, dependency-free.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    /// A configuration inside the limits, `margin` (fraction) away from them.
    pub fn configuration(&mut self, model: &Model, margin: f64) -> DVector<f64> {
        DVector::from_iterator(
            model.nv(),
            model.joints().iter().map(|j| {
                let lo = if j.limits.lower.is_finite() {
                    j.limits.lower
                } else {
                    -std::f64::consts::PI
                };
                let hi = if j.limits.upper.is_finite() {
                    j.limits.upper
                } else {
                    std::f64::consts::PI
                };
                let m = margin * (hi - lo);
                self.uniform(lo + m, hi - m)
            }),
        )
    }
}

pub fn ur5() -> Model {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../armctl-dynamics/urdf/ur5.urdf");
    Model::from_urdf_file(path).unwrap().with_tip("tool0").unwrap()
}

pub fn puma() -> Model {
    robots::puma560()
}

pub fn stanford() -> Model {
    robots::stanford()
}

pub fn li_han() -> Model {
    robots::li_han_3dof()
}
