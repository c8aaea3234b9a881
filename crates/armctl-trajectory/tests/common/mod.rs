//! Shared helpers for the integration tests: a seeded generator, random
//! configurations inside joint limits, the robots under test.
#![allow(dead_code)]

use armctl_dynamics::{robots, Model};
use nalgebra::DVector;

/// The project's SplitMix64 stream, with the draws the tests need.
pub struct Rng(pub armctl_rng::SplitMix64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(armctl_rng::SplitMix64::new(seed))
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform_in(lo, hi)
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
