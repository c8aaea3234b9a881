//! One trajectory sample and one IK solve, with peers measured in the same
//! run: the analytic PUMA solver and one pose + Jacobian evaluation (the
//! cost of a single DLS iteration's kinematics).
//!
//! `cargo bench -p armctl-trajectory --bench trajectory`

use armctl_dynamics::{forward_kinematics, frame_pose, frame_pose_jacobian, robots};
use armctl_trajectory::{
    paper, CartesianTrajectory, IkOptions, IkSolver, IkTarget, JointSample, JointTrajectory, PumaIk,
    QuinticSpline,
};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::DVector;
use std::hint::black_box;

fn sampling(c: &mut Criterion) {
    let line = paper::koivo_guo_line().unwrap();
    let curve = paper::li_han_curve17().unwrap();
    let tri = paper::li_han_triangle().unwrap();
    let mut g = c.benchmark_group("sample");
    g.bench_function("koivo_guo_line (line + slerp)", |b| {
        b.iter(|| line.sample(black_box(0.2137)))
    });
    g.bench_function("li_han_curve17 (closures)", |b| {
        b.iter(|| curve.sample(black_box(3.21)))
    });
    g.bench_function("li_han_triangle (polyline)", |b| {
        b.iter(|| tri.sample(black_box(9.87)))
    });
    let knots: Vec<f64> = (0..=600).map(|k| k as f64 * 0.002).collect();
    let samples: Vec<JointSample> = knots
        .iter()
        .map(|t| {
            let mut s = JointSample::zeros(6);
            s.q = DVector::from_element(6, t.sin());
            s.qd = DVector::from_element(6, t.cos());
            s.qdd = DVector::from_element(6, -t.sin());
            s
        })
        .collect();
    let spline = QuinticSpline::hermite(&knots, &samples).unwrap();
    let mut out = JointSample::zeros(6);
    g.bench_function("quintic Hermite joint table (6 joints)", |b| {
        b.iter(|| spline.sample_into(black_box(0.5123), &mut out))
    });
    g.finish();
}

fn ik(c: &mut Criterion) {
    let model = robots::puma560();
    let mut data = model.data();
    let q = [0.3, 0.6, -2.4, 0.2, 0.7, -0.1];
    forward_kinematics(&model, &mut data, &q).unwrap();
    let pose = frame_pose(&model, &data, model.tip()).unwrap();
    let near = [0.31, 0.59, -2.39, 0.21, 0.69, -0.09];
    let far = [0.0, 0.0, -1.5, 0.0, 0.3, 0.0];
    let mut solver = IkSolver::for_tip(&model, IkOptions::path_following()).unwrap();
    let analytic = PumaIk::puma560().unwrap();
    let branch = analytic.branch_of(&q);
    let mut g = c.benchmark_group("ik_puma560");
    g.bench_function("pose + jacobian (peer: one DLS iteration's kinematics)", |b| {
        b.iter(|| frame_pose_jacobian(&model, &mut data, black_box(&q), model.tip()).map(|(p, _)| p))
    });
    g.bench_function("analytic, one branch (peer)", |b| {
        b.iter(|| analytic.solve(black_box(&pose), branch))
    });
    g.bench_function("DLS warm start (path following, 1e-2 rad away)", |b| {
        b.iter(|| {
            solver
                .solve(&model, black_box(&IkTarget::Pose(pose)), black_box(&near))
                .map(|s| s.iterations)
        })
    });
    g.bench_function("DLS cold start (1 rad away)", |b| {
        b.iter(|| {
            solver
                .solve(&model, black_box(&IkTarget::Pose(pose)), black_box(&far))
                .map(|s| s.iterations)
        })
    });
    g.finish();
}

criterion_group!(benches, sampling, ik);
criterion_main!(benches);
