//! Bad calls into a plant get a typed [`PlantError`] and change nothing —
//! the panics and quiet failures issue 10 lists: a 2-entry input on a
//! 3-joint arm (was a `copy_from_slice` panic), wrong-sized measurement and
//! torque buffers (panics), a short q for the tip pose (a wrong pose), a
//! negative dt (time ran backwards) and a NaN dt (blamed on q). A failing
//! step keeps its cause down to the dynamics kernel's error.

use std::error::Error;

use armctl_control::Measurement;
use armctl_dynamics::{robots, DynamicsError};
use armctl_sim::StepFailure;
use armctl_sim::{Plant, PlantError, PlantIntrospection, RigidBodyPlant};

fn arm() -> RigidBodyPlant {
    let mut p = RigidBodyPlant::torque_driven(robots::li_han_3dof()).unwrap();
    p.set_state(0.25, &[0.1, -0.2, 0.3], &[0.0, 0.5, 0.0]).unwrap();
    p
}

/// State and time of a plant, to check that a refused call left them alone.
fn snapshot(p: &RigidBodyPlant) -> (f64, Vec<f64>, Vec<f64>) {
    (p.time(), p.q().to_vec(), p.qd().to_vec())
}

#[test]
fn a_short_input_is_refused() {
    let mut p = arm();
    let before = snapshot(&p);
    assert_eq!(
        p.step(&[1.0, 2.0], 1e-3),
        Err(PlantError::Length {
            what: "input",
            expected: 3,
            got: 2
        })
    );
    assert_eq!(snapshot(&p), before);
}

#[test]
fn negative_zero_and_nan_steps_are_refused() {
    let mut p = arm();
    let before = snapshot(&p);
    for dt in [-1e-3, 0.0, f64::NAN, f64::INFINITY] {
        match p.step(&[0.0; 3], dt) {
            Err(PlantError::InvalidStep { dt: got }) => assert!(got.to_bits() == dt.to_bits()),
            other => panic!("dt = {dt}: {other:?}"),
        }
        assert_eq!(snapshot(&p), before, "dt = {dt}");
    }
    // a good step still runs and advances time by dt
    p.step(&[0.0; 3], 1e-3).unwrap();
    assert!((p.time() - 0.251).abs() < 1e-15);
}

#[test]
fn wrong_sized_buffers_are_refused_and_left_untouched() {
    let mut p = arm();
    let mut m = Measurement::zeros(2);
    m.t = -7.0;
    assert_eq!(
        p.measure(&mut m),
        Err(PlantError::Length {
            what: "measurement.q",
            expected: 3,
            got: 2
        })
    );
    assert_eq!(m, {
        let mut z = Measurement::zeros(2);
        z.t = -7.0;
        z
    });
    let mut m = Measurement::zeros(3);
    p.measure(&mut m).unwrap();
    assert_eq!(m.q.as_slice(), p.q());
    assert_eq!(m.t, 0.25);

    let mut out = [9.0; 2];
    assert!(matches!(
        p.joint_torques(&[1.0; 3], &mut out),
        Err(PlantError::Length { what: "out", .. })
    ));
    assert_eq!(out, [9.0; 2]);
    let mut out = [9.0; 3];
    assert!(matches!(
        p.joint_torques(&[1.0; 4], &mut out),
        Err(PlantError::Length { what: "input", .. })
    ));
    assert_eq!(out, [9.0; 3]);
    // ideal torque sources: the torque is the input
    p.joint_torques(&[1.0, -2.0, 3.0], &mut out).unwrap();
    assert_eq!(out, [1.0, -2.0, 3.0]);
}

#[test]
fn tip_pose_of_a_short_or_nan_q_is_refused() {
    let mut p = arm();
    assert!(matches!(
        p.tip_pose_at(&[0.1, -0.2]),
        Err(PlantError::Length {
            what: "q",
            expected: 3,
            got: 2
        })
    ));
    let e = p.tip_pose_at(&[0.1, f64::NAN, 0.3]).unwrap_err();
    assert!(
        matches!(e, PlantError::Dynamics(DynamicsError::NonFinite { .. })),
        "{e:?}"
    );
    // at the plant's own q it is the true tip pose
    let q = p.q().to_vec();
    assert_eq!(p.tip_pose_at(&q).unwrap(), p.tip_pose());
}

#[test]
fn a_failing_step_keeps_its_cause_down_to_the_dynamics() {
    // velocities so large that the bias forces overflow: finite inputs, a
    // non-finite result, reported by the kernel
    let mut p = RigidBodyPlant::torque_driven(robots::li_han_3dof()).unwrap();
    p.set_state(0.0, &[0.1, -0.2, 0.3], &[1e200, 1e200, 1e200])
        .unwrap();
    let e = p.step(&[0.0; 3], 1e-3).unwrap_err();
    assert!(
        matches!(e, PlantError::Integration(StepFailure::Dynamics(_))),
        "{e:?}"
    );
    let mut lowest: &(dyn Error + 'static) = &e;
    while let Some(next) = lowest.source() {
        lowest = next;
    }
    assert!(lowest.downcast_ref::<DynamicsError>().is_some(), "{lowest}");
}
