//! Multi-rate timing over random periods: the plant clock lands exactly on
//! every sample instant, each interval takes `T/dt` whole steps plus at most
//! one shorter one (RK4: four evaluations each), and the number of samples
//! is ⌊duration/T⌋ + 1.

use armctl_control::{
    Actuation, ControlError, Controller, ControllerInfo, Measurement, Reference, ReferenceKind,
};
use armctl_dynamics::robots;
use armctl_sim::reference::TrajectoryReference;
use armctl_sim::runner::Observer;
use armctl_sim::{Plant, RigidBodyPlant, RunConfig, Runner};
use armctl_trajectory::JointSetpoint;
use proptest::prelude::*;

struct Zero(ControllerInfo);
impl Zero {
    fn new(period: f64) -> Self {
        Zero(ControllerInfo::new("zero", 2, period, ReferenceKind::Joint, Actuation::Torque).unwrap())
    }
}
impl Controller for Zero {
    fn info(&self) -> &ControllerInfo {
        &self.0
    }
    fn reset(&mut self) {}
    fn step(&mut self, _m: &Measurement, _r: &Reference, c: &mut [f64]) -> Result<(), ControlError> {
        c.fill(0.0);
        Ok(())
    }
}

struct Times(Vec<f64>);
impl Observer for Times {
    fn on_sample(&mut self, _k: usize, _total: usize, row: &[f64]) {
        self.0.push(row[0]);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn sample_instants_are_exact(ratio in 1.0f64..12.0, duration in 0.05f64..0.4) {
        let dt = 0.0025;
        let period = ratio * dt;
        let model = robots::planar_2r(1.0, 1.0, 1.0, 1.0);
        let plant = RigidBodyPlant::torque_driven(model).unwrap();
        let reference = TrajectoryReference::joint(JointSetpoint::new(vec![0.0, 0.0]).unwrap());
        let mut r = Runner::new(plant, Zero::new(period), reference, RunConfig::new(dt, duration)).unwrap();
        let plan = r.step_plan();
        prop_assert!(plan.remainder >= 0.0 && plan.remainder < dt);
        prop_assert!((plan.full as f64 * dt + plan.remainder - period).abs() < 1e-12);
        let mut times = Times(Vec::new());
        let log = r.run_observed(&mut times).unwrap();
        let expected = (duration / period + 1e-9).floor() as usize + 1;
        prop_assert_eq!(log.len(), expected);
        for (k, t) in times.0.iter().enumerate() {
            prop_assert!((t - k as f64 * period).abs() < 1e-12);
        }
        prop_assert!((r.plant.time() - (expected - 1) as f64 * period).abs() < 1e-12);
        prop_assert_eq!(r.plant.evaluations(), 4 * (plan.steps() * (expected - 1)) as u64);
    }
}
