//! The papers' paths converted to joint space on the robots the experiments
//! use (the constructors and seeds in `armctl_trajectory::paper`): the joint
//! solution is continuous (every step bounded by the Jacobian velocities),
//! the velocities are consistent with the positions, the IK residual is
//! tiny, and joint-limit violations and singularities are reported where
//! the geometry implies them (docs/trajectory.md).

mod common;

use armctl_dynamics::units::to_degrees;
use armctl_dynamics::{forward_kinematics, frame_position, Model};
use armctl_trajectory::{
    cartesian_to_joint, paper, CartesianTrajectory, ConversionOptions, JointPath, JointTrajectory,
    OrientationMode,
};

fn convert(
    model: &Model,
    path: &dyn CartesianTrajectory,
    seed: &[f64],
    mode: OrientationMode,
    period: f64,
) -> JointPath {
    let mut opts = ConversionOptions::new(period);
    opts.orientation = mode;
    cartesian_to_joint(model, model.tip(), path, seed, &opts).unwrap()
}

/// Every joint step between samples is bounded by what the Jacobian
/// velocities and accelerations allow, and Δq/T matches the mean velocity:
/// no branch jumps, and q̇ = J⁺ẋ is consistent with q. `skip(t)` exempts
/// intervals; so does a smallest singular value below the IK's damping
/// threshold (0.02), where J⁺ is damped and q̇ only approximate.
fn assert_continuous(name: &str, out: &JointPath, skip: impl Fn(f64) -> bool) {
    let period = out.times[1] - out.times[0];
    let damped = |k: usize| out.report.singular_values[k].last().copied().unwrap_or(0.0) < 0.02;
    for k in 0..out.samples.len() - 1 {
        let (a, b) = (&out.samples[k], &out.samples[k + 1]);
        if skip(out.times[k]) || damped(k) || damped(k + 1) {
            continue;
        }
        for j in 0..a.q.len() {
            let dq = b.q[j] - a.q[j];
            let vmax = a.qd[j].abs().max(b.qd[j].abs());
            let amax = a.qdd[j].abs().max(b.qdd[j].abs());
            let bound = period * vmax + period * period * amax + 1e-9;
            assert!(
                dq.abs() <= bound,
                "{name}: joint {} jumps {dq:e} at t = {} (bound {bound:e})",
                j + 1,
                out.times[k]
            );
            let mean_v = 0.5 * (a.qd[j] + b.qd[j]);
            let err = (dq / period - mean_v).abs();
            let tol = 1e-3 * (1.0 + vmax) + period * (b.qdd[j] - a.qdd[j]).abs() + period * period * amax;
            assert!(
                err <= tol,
                "{name}: joint {} Δq/T − q̇ = {err:e} at t = {} (tol {tol:e})",
                j + 1,
                out.times[k]
            );
        }
    }
}

/// FK of the interpolated joint path follows the Cartesian path between
/// samples too.
fn assert_tracks(model: &Model, out: &JointPath, path: &dyn CartesianTrajectory, tol: f64) {
    let mut d = model.data();
    for k in 0..out.times.len() - 1 {
        let t = 0.5 * (out.times[k] + out.times[k + 1]);
        let q = out.trajectory.sample_at(t).q;
        forward_kinematics(model, &mut d, q.as_slice()).unwrap();
        let p = frame_position(model, &d, model.tip()).unwrap();
        let e = (p - path.sample(t).position).norm();
        assert!(e < tol, "interpolated path off by {e:e} m at t = {t}");
    }
}

#[test]
fn koivo_guo_line_on_stanford() {
    let model = common::stanford();
    let path = paper::koivo_guo_line_run().unwrap();
    let out = convert(
        &model,
        &path,
        &paper::seeds::KOIVO_GUO_LINE,
        OrientationMode::FollowPath,
        0.002,
    );
    let r = &out.report;
    assert!(r.ik_failures.is_empty());
    assert!(r.max_position_residual < 1e-9 && r.max_orientation_residual < 1e-9);
    assert_continuous("KG line", &out, |_| false);
    // (the quintic Hermite interpolant is O(T² Δa) off where the triangular
    // profile's acceleration jumps at the peak)
    assert_tracks(&model, &out, &path, 1e-5);
    // Geometry (docs/papers.md, "Geometry check"): the line passes close to
    // the base axis, so joint 1 swings about 155° at up to ≈ 24 rad/s. With
    // the points in the shoulder frame the boom stays 0.544–1.224 m (in the
    // base frame it would retract to 0.176 m, below its 0.3048 m stop).
    let (lo, hi) = r.joint_ranges[0];
    let swing = to_degrees(hi - lo);
    assert!((150.0..160.0).contains(&swing), "joint 1 swing {swing}°");
    assert!((20.0..28.0).contains(&r.max_joint_speed[0]));
    let (b_lo, b_hi) = r.joint_ranges[2];
    assert!(b_lo > 0.54 && b_hi < 1.23, "boom [{b_lo}, {b_hi}] m");
    assert!(r.limit_violations.is_empty(), "{:?}", r.limit_violations);
    assert!(r.ensure_clean().is_ok());
    // With the approach axis horizontal the wrist roll q4 follows a real
    // trajectory (the paper's Fig. 3(b)), about 100°, and the wrist bend q5
    // stays clear of its singularity q5 = 0.
    let (q4lo, q4hi) = r.joint_ranges[3];
    assert!(to_degrees(q4hi - q4lo) > 90.0, "q4 in [{q4lo}, {q4hi}]");
    let (q5lo, q5hi) = r.joint_ranges[4];
    assert!(
        q5lo.abs().min(q5hi.abs()) > 0.8 && q5lo * q5hi > 0.0,
        "q5 in [{q5lo}, {q5hi}]"
    );
}

#[test]
fn koivo_guo_circle_on_stanford() {
    let model = common::stanford();
    let path = paper::koivo_guo_circle_run().unwrap();
    let out = convert(
        &model,
        &path,
        &paper::seeds::KOIVO_GUO_CIRCLE,
        OrientationMode::FollowPath,
        0.002,
    );
    assert!(out.report.ik_failures.is_empty());
    assert!(out.report.max_position_residual < 1e-9);
    assert!(
        out.report.limit_violations.is_empty(),
        "{:?}",
        out.report.limit_violations
    );
    assert_continuous("KG circle", &out, |_| false);
    assert_tracks(&model, &out, &path, 1e-6);
}

#[test]
fn li_han_paths_on_the_3dof_arm() {
    let model = common::li_han();
    let smooth = paper::li_han_smooth_curve(paper::LI_HAN_FIG3_SPEED).unwrap();
    let target = paper::li_han_moving_target().unwrap();
    let runs: Vec<(&str, &dyn CartesianTrajectory, [f64; 3])> = vec![
        ("smooth curve", &smooth, paper::seeds::LI_HAN),
        ("moving target", &target, paper::seeds::LI_HAN_MOVING_TARGET),
    ];
    for (name, path, seed) in runs {
        let out = convert(&model, path, &seed, OrientationMode::PositionOnly, 0.005);
        assert!(out.report.ik_failures.is_empty(), "{name}");
        assert!(out.report.limit_violations.is_empty(), "{name}");
        assert!(out.report.min_singular_value.0 > 0.1, "{name}");
        assert_continuous(name, &out, |_| false);
        assert_tracks(&model, &out, path, 1e-6);
    }
    let lines = paper::li_han_lines().unwrap();
    let mut min_sv = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let out = convert(
            &model,
            line,
            &paper::seeds::LI_HAN_LINES[i],
            OrientationMode::PositionOnly,
            0.005,
        );
        assert!(out.report.ik_failures.is_empty(), "line {}", i + 1);
        assert!(out.report.limit_violations.is_empty(), "line {}", i + 1);
        assert_continuous("line", &out, |_| false);
        // every line crosses the base axis (x = 0) in the plane y = 0, where
        // joint 1 cannot move the hand: the smallest singular value is 0
        // there on all three, harmlessly (no motion out of the plane is
        // needed). The second one is the in-plane arm's.
        let (t, second) = out
            .times
            .iter()
            .zip(&out.report.singular_values)
            .map(|(t, s)| (*t, s[1]))
            .fold((0.0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        assert!(out.report.min_singular_value.0 < 1e-9, "line {}", i + 1);
        min_sv.push((second, t));
    }
    // each line closer to the singular origin: the in-plane singular value
    // falls line by line and reaches zero on the third where it crosses the
    // origin (x = 0, 0.5 m along: 0.5 s blend + 0.45 m at 0.2 m/s = 2.75 s).
    assert!(
        min_sv[0].0 > min_sv[1].0 && min_sv[1].0 > min_sv[2].0,
        "{min_sv:?}"
    );
    assert!(
        min_sv[2].0 < 1e-6 && (min_sv[2].1 - 2.75).abs() < 0.01,
        "{min_sv:?}"
    );
}

#[test]
fn li_han_triangle_singularity_on_side_three() {
    let model = common::li_han();
    let tri = paper::li_han_triangle().unwrap();
    let out = convert(
        &model,
        &tri,
        &paper::seeds::LI_HAN,
        OrientationMode::PositionOnly,
        0.005,
    );
    let starts = tri.segment_starts().to_vec();
    let r = &out.report;
    // one singular value drops to zero where side 3 starts, on the base axis.
    assert!(r.min_singular_value.0 < 1e-6);
    assert!(
        (r.min_singular_value.1 - starts[2]).abs() < 0.02,
        "{:?} vs {}",
        r.min_singular_value,
        starts[2]
    );
    // Away from the third vertex the joint path is continuous. At the vertex
    // the hand is at rest on the base axis and q1 must turn from 90° (side
    // 2) to 0° (side 3): the IK does it in one sample, which the report
    // shows as the largest joint step — a quarter turn of joint 1 there.
    assert_continuous("triangle", &out, |t| (t - starts[2]).abs() < 0.6);
    // (the local restarts of the IK move it off the axis so it can turn q1)
    assert!(r.ik_failures.is_empty(), "{:?}", r.ik_failures.first());
    assert!(r.max_position_residual < 1e-9);
    let (step, joint, at) = r.max_joint_step;
    assert_eq!(joint, 0);
    assert!((step - std::f64::consts::FRAC_PI_2).abs() < 1e-3, "step {step}");
    assert!((at - starts[2]).abs() < 0.02, "at {at} vs {}", starts[2]);
}

#[test]
fn curve17_on_puma560() {
    let model = common::puma();
    for speed in [None, Some(0.5)] {
        let path = paper::li_han_curve17_puma(speed).unwrap();
        let out = convert(
            &model,
            &path,
            &paper::seeds::PUMA_CURVE17,
            OrientationMode::PositionOnly,
            0.01,
        );
        let r = &out.report;
        assert!(r.ik_failures.is_empty());
        assert!(r.max_position_residual < 1e-9);
        // curve (17) ends moving; the hold after it starts at rest, so the
        // last interval has a velocity jump by construction.
        let end = path.duration();
        assert_continuous("curve 17", &out, |t| t > end - 0.02);
        // a full turn about the base axis: joint 1 spans 360°, which no
        // ±160° joint can do — reported, not hidden.
        let (lo, hi) = r.joint_ranges[0];
        assert!((to_degrees(hi - lo) - 360.0).abs() < 0.5);
        assert!(r.limit_violations.iter().any(|v| v.joint == 0));
    }
}

#[test]
fn singular_values_along_the_joint_path_match_the_report() {
    use armctl_trajectory::{singular_values_along, TaskRows};
    let model = common::li_han();
    let line = &paper::li_han_lines().unwrap()[2];
    let out = convert(
        &model,
        line,
        &paper::seeds::LI_HAN_LINES[2],
        OrientationMode::PositionOnly,
        0.01,
    );
    let profile =
        singular_values_along(&model, model.tip(), &out.trajectory, 0.01, TaskRows::Position).unwrap();
    assert_eq!(profile.values.len(), out.report.singular_values.len());
    for (a, b) in profile.values.iter().zip(&out.report.singular_values) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < 1e-9);
        }
    }
    let (min, at) = profile.minimum();
    assert!(min < 1e-6 && (at - 2.75).abs() < 0.011);
    // and the tabulated joint path is the spline at the clock's times.
    let table = out.trajectory.tabulate(0.01).unwrap();
    assert_eq!(table.samples.len(), out.samples.len());
    for (a, b) in table.samples.iter().zip(&out.samples) {
        assert!((&a.q - &b.q).norm() < 1e-12 && (&a.qd - &b.qd).norm() < 1e-9);
    }
}
