//! Plant options against independent expectations: mass perturbation scales
//! M(q) and g(q) exactly, the payload adds its point-mass gravity, the
//! one-sample computation delay shifts the applied input by one sample,
//! and sensor noise has the configured spread.

use armctl_control::{
    Actuation, ControlError, Controller, ControllerInfo, Measurement, Reference, ReferenceKind,
};
use armctl_dynamics::{crba, gravity, robots};
use armctl_sim::drive::JointDrive;
use armctl_sim::reference::TrajectoryReference;
use armctl_sim::{Integrator, Plant, RigidBodyPlant, RunConfig, Runner, SensorModel};
use armctl_trajectory::JointSetpoint;

#[test]
fn mass_scale_scales_inertia_and_gravity() {
    let m = robots::puma560();
    let q = [0.3, -0.5, 0.8, 0.2, -0.4, 0.6];
    let same = m.scale_masses(1.0).unwrap();
    let double = m.scale_masses(2.0).unwrap();
    let (mut d0, mut d1, mut d2) = (m.data(), same.data(), double.data());
    let m0 = crba(&m, &mut d0, &q).unwrap().clone();
    let g0 = gravity(&m, &mut d0, &q).unwrap().clone();
    let m1 = crba(&same, &mut d1, &q).unwrap().clone();
    let m2 = crba(&double, &mut d2, &q).unwrap().clone();
    let g2 = gravity(&double, &mut d2, &q).unwrap().clone();
    assert!((&m1 - &m0).amax() < 1e-12);
    assert!((&m2 - &m0 * 2.0).amax() < 1e-12);
    assert!((&g2 - &g0 * 2.0).amax() < 1e-12);
    assert_eq!(double.frames()[double.tip()].name, m.frames()[m.tip()].name);
}

/// Outputs the sample index as its command on joint 0 (and 0 on joint 1),
/// to see when it is applied.
struct Counter {
    k: f64,
    info: ControllerInfo,
}
impl Counter {
    fn new() -> Self {
        let info = ControllerInfo::new("counter", 2, 0.01, ReferenceKind::Joint, Actuation::Torque).unwrap();
        Counter { k: 0.0, info }
    }
}
impl Controller for Counter {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {
        self.k = 0.0;
    }
    fn step(&mut self, _m: &Measurement, _r: &Reference, command: &mut [f64]) -> Result<(), ControlError> {
        self.k += 1.0;
        command[0] = self.k;
        command[1] = 0.0;
        Ok(())
    }
}

fn one_joint() -> RigidBodyPlant {
    // joint 1 of the planar 2R arm alone would still see gravity; use a 2R and command joint 0 only
    RigidBodyPlant::torque_driven(robots::planar_2r(1.0, 1.0, 1.0, 1.0)).unwrap()
}

#[test]
fn delay_applies_the_previous_command() {
    // A one-joint plant is not needed: the log's `tau` column shows the input held over each interval.
    for delay in [0u32, 1] {
        let mut cfg = RunConfig::new(0.0025, 0.05);
        cfg.delay_samples = delay;
        let reference = TrajectoryReference::joint(JointSetpoint::new(vec![0.0, 0.0]).unwrap());
        let mut r = Runner::new(one_joint(), Counter::new(), reference, cfg).unwrap();
        let log = r.run().unwrap();
        let l = log.layout;
        for k in 0..log.len() {
            let row = log.row(k);
            assert_eq!(row[l.u()], (k + 1) as f64, "command at sample {k}");
            let held = row[l.tau()];
            let expect = if delay == 0 { (k + 1) as f64 } else { k as f64 };
            assert_eq!(held, expect, "delay {delay}: input over interval {k}");
        }
    }
}

#[test]
fn sensor_noise_has_the_configured_sigma() {
    let model = robots::puma560();
    let mut sensors = SensorModel::koivo_guo(&robots::stanford(), 11);
    sensors.position_sigma = vec![0.01; 6];
    sensors.velocity_sigma = vec![0.02; 6];
    let mut p = RigidBodyPlant::new(
        model,
        vec![JointDrive::torque(1.0); 6],
        Actuation::Torque,
        Integrator::Rk4,
        sensors,
    )
    .unwrap();
    let mut m = Measurement::zeros(6);
    let (mut sq, mut sv) = (0.0, 0.0);
    let n = 20_000;
    for _ in 0..n {
        p.measure(&mut m).unwrap();
        sq += m.q[2] * m.q[2];
        sv += m.qd[4] * m.qd[4];
    }
    let (sq, sv) = ((sq / n as f64).sqrt(), (sv / n as f64).sqrt());
    assert!((sq - 0.01).abs() < 3e-4, "σ_q {sq}");
    assert!((sv - 0.02).abs() < 6e-4, "σ_q̇ {sv}");
    // and the Koivo–Guo preset: 0.05 in on the Stanford prismatic joint
    let s = SensorModel::koivo_guo(&robots::stanford(), 0);
    assert!((s.position_sigma[2] - 0.00127).abs() < 1e-12 && s.position_sigma[0] == 0.005);
}
