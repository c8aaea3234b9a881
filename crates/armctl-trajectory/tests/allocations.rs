//! Real-time discipline: sampling every path and profile, and a successful
//! IK solve, allocate nothing (a counting global allocator).

mod common;

use armctl_dynamics::{forward_kinematics, frame_pose};
use armctl_test_support::{count_allocations, CountingAllocator};
use armctl_trajectory::{
    paper, CartesianTrajectory, IkOptions, IkSolver, IkTarget, JointSample, JointTrajectory, QuinticJoint,
    QuinticSpline, Sequence, TrapezoidalJoint,
};
use nalgebra::DVector;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn count<R>(f: impl FnOnce() -> R) -> (R, usize) {
    count_allocations(f)
}

// One test function, so no other test thread allocates while counting.
#[test]
fn per_sample_paths_do_not_allocate() {
    // the counter is installed and sees an allocation (else every count is 0)
    assert!(count_allocations(|| std::hint::black_box(vec![1u8; 8])).1 > 0);
    let line = paper::koivo_guo_line_run().unwrap();
    let circle = paper::koivo_guo_circle_run().unwrap();
    let curve = paper::li_han_curve17_scaled(0.5).unwrap();
    let tri = paper::li_han_triangle().unwrap();
    let seq = Sequence::out_and_back(paper::li_han_smooth_curve(0.2).unwrap(), 2, 0.5).unwrap();
    let paths: [&dyn CartesianTrajectory; 5] = [&line, &circle, &curve, &tri, &seq];
    let (sum, n) = count(|| {
        let mut acc = 0.0;
        for p in paths {
            for k in 0..500 {
                let s = p.sample(p.duration() * f64::from(k) / 499.0);
                acc += s.position.x + s.velocity.y + s.angular_velocity.z;
            }
        }
        acc
    });
    assert!(sum.is_finite());
    assert_eq!(n, 0, "Cartesian sampling allocated {n} times");

    let q0 = DVector::from_vec(vec![0.1, -0.2, 0.3]);
    let q1 = DVector::from_vec(vec![1.0, 0.5, -0.4]);
    let quintic = QuinticJoint::rest_to_rest(&q0, &q1, 2.0).unwrap();
    let trap = TrapezoidalJoint::new(&q0, &q1, 2.0, 0.4).unwrap();
    let spline =
        QuinticSpline::through_via_points(&[0.0, 1.0, 2.5], &[q0.clone(), q1.clone(), q0.clone()]).unwrap();
    let trajs: [&dyn JointTrajectory; 3] = [&quintic, &trap, &spline];
    let mut out = JointSample::zeros(3);
    let ((), n) = count(|| {
        for j in trajs {
            for k in 0..500 {
                j.sample_into(j.duration() * f64::from(k) / 499.0, &mut out);
            }
        }
    });
    assert_eq!(n, 0, "joint sampling allocated {n} times");

    let model = common::puma();
    let mut data = model.data();
    let q = [0.3, 0.6, -2.4, 0.2, 0.7, -0.1];
    forward_kinematics(&model, &mut data, &q).unwrap();
    let pose = frame_pose(&model, &data, model.tip()).unwrap();
    let mut solver = IkSolver::for_tip(&model, IkOptions::path_following()).unwrap();
    let seed = [0.35, 0.55, -2.35, 0.25, 0.65, -0.05];
    let (res, n) = count(|| solver.solve(&model, &IkTarget::Pose(pose), &seed));
    assert!(res.is_ok());
    assert_eq!(n, 0, "IK solve allocated {n} times");
    let (res, n) = count(|| solver.solve(&model, &IkTarget::Position(pose.translation.vector), &seed));
    assert!(res.is_ok());
    assert_eq!(n, 0, "position IK solve allocated {n} times");
}
