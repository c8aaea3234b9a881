//! The runner's joint-limit monitor sees the simulated state: a PUMA 560
//! driven by a constant torque on joint 1 (and falling under gravity) runs
//! past its limits; with T = dt every plant step is a logged sample, so the
//! monitor's findings must equal what the log shows, joint by joint.

use armctl_control::{
    Actuation, ControlError, Controller, ControllerInfo, Measurement, Reference, ReferenceKind,
};
use armctl_dynamics::robots;
use armctl_sim::{JointLimitMonitor, Plant, RigidBodyPlant, RunConfig, Runner, TrajectoryReference};
use armctl_trajectory::JointSetpoint;

/// Constant torque on joint 1, nothing elsewhere.
struct Push(f64, ControllerInfo);
impl Push {
    fn new(torque: f64) -> Self {
        let info = ControllerInfo::new("push", 6, 0.0025, ReferenceKind::Joint, Actuation::Torque).unwrap();
        Push(torque, info)
    }
}
impl Controller for Push {
    fn info(&self) -> &ControllerInfo {
        &self.1
    }
    fn reset(&mut self) {}
    fn step(&mut self, _m: &Measurement, _r: &Reference, c: &mut [f64]) -> Result<(), ControlError> {
        c.fill(0.0);
        c[0] = self.0;
        Ok(())
    }
}

#[test]
fn the_monitor_reports_what_the_log_shows() {
    let model = robots::puma560();
    let monitor = JointLimitMonitor::for_model(&model);
    let limits: Vec<(f64, f64)> = model
        .joints()
        .iter()
        .map(|j| (j.limits.lower, j.limits.upper))
        .collect();
    let mut plant = RigidBodyPlant::torque_driven(model).unwrap();
    plant
        .set_state(0.0, &[2.5, 0.3, -0.5, 0.0, 0.4, 0.0], &[0.0; 6])
        .unwrap();
    let reference = TrajectoryReference::joint(JointSetpoint::new(vec![0.0; 6]).unwrap());
    let mut runner = Runner::new(plant, Push::new(20.0), reference, RunConfig::new(0.0025, 1.5))
        .unwrap()
        .with_joint_limits(monitor)
        .unwrap();
    let log = runner.run().unwrap();
    let found = runner.joint_limits().unwrap().excursions();
    let l = log.layout;
    let mut any = false;
    for (j, (lo, hi)) in limits.iter().enumerate() {
        let outside: Vec<(f64, f64)> = log
            .rows()
            .map(|r| (r[0], r[l.q() + j]))
            .filter(|(_, q)| q < lo || q > hi)
            .collect();
        let e = found.iter().find(|e| e.joint == j);
        if outside.is_empty() {
            assert!(e.is_none(), "joint {j}: reported but never outside in the log");
            continue;
        }
        any = true;
        let e = e.unwrap_or_else(|| panic!("joint {j}: outside in the log, not reported"));
        assert_eq!(e.steps_outside as usize, outside.len(), "joint {j}");
        assert_eq!(e.steps_observed as usize, log.len());
        assert!((e.first_time - outside[0].0).abs() < 1e-9, "joint {j}");
        let worst = outside
            .iter()
            .map(|(_, q)| (lo - q).max(q - hi))
            .fold(0.0, f64::max);
        assert!((e.worst_violation - worst).abs() < 1e-12, "joint {j}");
    }
    // Joint 1 starts at 143° and is pushed past +160°.
    assert!(any && found.iter().any(|e| e.joint == 0 && e.worst_value > limits[0].1));
    let max = runner.joint_limits().unwrap().max_violation();
    assert_eq!(max, found.iter().map(|e| e.worst_violation).fold(0.0, f64::max));
}

#[test]
fn a_monitor_for_another_robot_is_rejected() {
    let plant = RigidBodyPlant::torque_driven(robots::puma560()).unwrap();
    let reference = TrajectoryReference::joint(JointSetpoint::new(vec![0.0; 6]).unwrap());
    let runner = Runner::new(plant, Push::new(0.0), reference, RunConfig::new(0.0025, 0.1)).unwrap();
    let three = JointLimitMonitor::for_model(&robots::li_han_3dof());
    assert!(runner.with_joint_limits(three).is_err());
}
