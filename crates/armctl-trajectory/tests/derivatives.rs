//! Derivative consistency and boundary conditions of every path and profile,
//! as property tests over random parameters: velocity and acceleration equal
//! finite differences of position (and angular velocity/acceleration of
//! orientation); rest-to-rest paths start and end exactly at their end
//! points at rest.

use armctl_trajectory::paper;
use armctl_trajectory::{
    CartesianSample, CartesianTrajectory, CircleArc, Hold, JointSample, JointTrajectory, LinePath,
    OrientationPath, Oriented, Polyline, QuinticJoint, QuinticSpline, SegmentTiming, Sequence, TimeLaw,
    TrapezoidalJoint,
};
use nalgebra::{DVector, UnitQuaternion, Vector3};
use proptest::prelude::*;

const H: f64 = 1e-6;

/// min over left, right and central differences: at a jump of the next
/// derivative (triangle, trapezoid corners) the value equals one side.
fn fd_error(f: impl Fn(f64) -> Vector3<f64>, df: Vector3<f64>, t: f64) -> f64 {
    let c = (f(t + H) - f(t - H)) / (2.0 * H);
    let l = (f(t) - f(t - H)) / H;
    let r = (f(t + H) - f(t)) / H;
    (c - df).norm().min((l - df).norm()).min((r - df).norm())
}

fn check_cartesian(path: &dyn CartesianTrajectory, t: f64) -> Result<(), TestCaseError> {
    let s = path.sample(t);
    let scale = 1.0 + s.velocity.norm() + s.acceleration.norm();
    let ev = fd_error(|x| path.sample(x).position, s.velocity, t);
    prop_assert!(ev < 1e-5 * scale, "velocity FD error {ev} at t = {t}");
    let ea = fd_error(|x| path.sample(x).velocity, s.acceleration, t);
    prop_assert!(ea < 1e-4 * scale, "acceleration FD error {ea} at t = {t}");
    if let Some(q) = s.orientation {
        let rot = |x: f64| -> UnitQuaternion<f64> { path.sample(x).orientation.unwrap() };
        // ω from the world-frame increment q(t+h) q(t)⁻¹, one-sided both ways.
        let w_r = (rot(t + H) * q.inverse()).scaled_axis() / H;
        let w_l = (q * rot(t - H).inverse()).scaled_axis() / H;
        let ew = (w_r - s.angular_velocity)
            .norm()
            .min((w_l - s.angular_velocity).norm());
        prop_assert!(ew < 1e-5 * (1.0 + s.angular_velocity.norm() + s.angular_acceleration.norm()));
        let ealpha = fd_error(|x| path.sample(x).angular_velocity, s.angular_acceleration, t);
        prop_assert!(ealpha < 1e-4 * (1.0 + s.angular_acceleration.norm()));
    }
    Ok(())
}

fn check_rest_to_rest(
    path: &dyn CartesianTrajectory,
    start: Vector3<f64>,
    end: Vector3<f64>,
) -> Result<(), TestCaseError> {
    let a: CartesianSample = path.sample(0.0);
    let b = path.sample(path.duration());
    prop_assert!((a.position - start).norm() < 1e-12 * (1.0 + start.norm()));
    prop_assert!((b.position - end).norm() < 1e-12 * (1.0 + end.norm()));
    prop_assert!(a.velocity.norm() < 1e-12 && b.velocity.norm() < 1e-9);
    let after = path.sample(path.duration() + 1.0);
    prop_assert!((after.position - end).norm() < 1e-12 * (1.0 + end.norm()) && after.velocity.norm() == 0.0);
    Ok(())
}

fn vec3() -> impl Strategy<Value = Vector3<f64>> {
    (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

fn law() -> impl Strategy<Value = TimeLaw> {
    (0.05..5.0f64, 0.02..0.98f64, 0u8..3).prop_map(|(d, f, kind)| match kind {
        0 => TimeLaw::triangular(d, f * d).unwrap(),
        1 => TimeLaw::trapezoidal(d, 0.5 * f * d).unwrap(),
        _ => TimeLaw::quintic(d).unwrap(),
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn line_derivatives_and_ends(a in vec3(), b in vec3(), law in law(), f in 0.0..1.0f64) {
        prop_assume!((b - a).norm() > 1e-3);
        let line = LinePath::new(a, b, law).unwrap();
        check_cartesian(&line, f * line.duration())?;
        check_rest_to_rest(&line, a, b)?;
    }

    #[test]
    fn circle_derivatives_and_ends(c in vec3(), n in vec3(), r in 0.05..1.0f64, sweep in -7.0..7.0f64, law in law(), f in 0.0..1.0f64) {
        prop_assume!(n.norm() > 1e-2 && sweep.abs() > 1e-3);
        // a start point on the circle: any unit vector perpendicular to n.
        let u = n.cross(&Vector3::new(0.3, -0.5, 0.81)).normalize();
        let start = c + u * r;
        let arc = CircleArc::new(c, n, start, sweep, law).unwrap();
        check_cartesian(&arc, f * arc.duration())?;
        let end = arc.sample(arc.duration()).position;
        prop_assert!(((end - c).norm() - r).abs() < 1e-12 * (1.0 + c.norm()));
        let expected = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(n), sweep) * (u * r) + c;
        check_rest_to_rest(&arc, start, expected)?;
    }

    #[test]
    fn oriented_line_angular_consistency(a in vec3(), b in vec3(), axis in vec3(), angle in -4.0..4.0f64, law in law(), f in 0.0..1.0f64) {
        prop_assume!((b - a).norm() > 1e-3 && axis.norm() > 1e-2);
        let q0 = UnitQuaternion::from_scaled_axis(a);
        let path = Oriented::new(
            LinePath::new(a, b, law).unwrap(),
            OrientationPath::about_axis(q0, axis, angle, law).unwrap(),
        );
        check_cartesian(&path, f * path.duration())?;
        let end = path.sample(path.duration()).orientation.unwrap();
        let expect = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle) * q0;
        prop_assert!(end.angle_to(&expect) < 1e-9);
        prop_assert!(path.sample(0.0).orientation.unwrap().angle_to(&q0) < 1e-12);
    }

    #[test]
    fn slerp_reaches_target(a in vec3(), b in vec3(), law in law(), f in 0.0..1.0f64) {
        let (q0, q1) = (UnitQuaternion::from_scaled_axis(a), UnitQuaternion::from_scaled_axis(b));
        let o = OrientationPath::slerp(q0, q1, law).unwrap();
        prop_assert!(o.eval(o.duration()).0.angle_to(&q1) < 1e-9);
        prop_assert!(o.angle() <= std::f64::consts::PI + 1e-12);
        let t = f * o.duration();
        let (_, w, alpha) = o.eval(t);
        let wr = (o.eval(t + H).0 * o.eval(t).0.inverse()).scaled_axis() / H;
        let wl = (o.eval(t).0 * o.eval(t - H).0.inverse()).scaled_axis() / H;
        prop_assert!((wr - w).norm().min((wl - w).norm()) < 1e-5 * (1.0 + w.norm() + alpha.norm()));
    }

    #[test]
    fn polyline_segments(p in prop::collection::vec(vec3(), 2..6), speed in 0.1..2.0f64, blend in 0.01..0.3f64, f in 0.0..1.0f64) {
        prop_assume!(p.windows(2).all(|w| (w[1] - w[0]).norm() > 0.05));
        let poly = Polyline::stop_at_corners(&p, SegmentTiming::Speed { speed, blend_time: blend }).unwrap();
        let t = f * poly.duration();
        check_cartesian(&poly, t)?;
        check_rest_to_rest(&poly, p[0], *p.last().unwrap())?;
        // at every corner: at the waypoint and at rest.
        for (i, &t0) in poly.segment_starts().iter().enumerate() {
            let s = poly.sample(t0);
            prop_assert!((s.position - p[i]).norm() < 1e-12 * (1.0 + p[i].norm()));
            prop_assert!(s.velocity.norm() < 1e-12);
            prop_assert_eq!(poly.segment_at(t0 + 1e-9), i);
        }
        // cruise speed is never exceeded.
        prop_assert!(poly.sample(t).velocity.norm() <= speed * (1.0 + 1e-12));
    }

    #[test]
    fn curve17_scaled(speed in 0.05..1.0f64, f in 0.0..1.0f64) {
        let c = paper::li_han_curve17_scaled(speed).unwrap();
        prop_assert!((c.peak_speed() - speed).abs() < 1e-9 * speed);
        let t = f * c.duration();
        check_cartesian(&c, t)?;
        prop_assert!(c.sample(t).velocity.norm() <= speed * (1.0 + 1e-9));
    }

    #[test]
    fn out_and_back_sequence(a in vec3(), b in vec3(), law in law(), hold in 0.0..1.0f64, f in 0.0..1.0f64) {
        prop_assume!((b - a).norm() > 1e-3);
        let line = LinePath::new(a, b, law).unwrap();
        let seq = Sequence::out_and_back(line, 2, hold).unwrap();
        let t = f * seq.duration();
        check_cartesian(&seq, t)?;
        let period = 2.0 * (law.duration() + hold);
        prop_assert!((seq.duration() - 2.0 * period).abs() < 1e-12);
        check_rest_to_rest(&seq, a, a)?;
        let mid = seq.sample(law.duration() + 0.5 * hold);
        prop_assert!((mid.position - b).norm() < 1e-12 * (1.0 + b.norm()) && mid.velocity.norm() < 1e-9);
        let held = Hold::new(line, hold).unwrap();
        prop_assert!((held.duration() - law.duration() - hold).abs() < 1e-15);
    }

    #[test]
    fn joint_profiles(q0 in prop::collection::vec(-3.0..3.0f64, 1..7), dq in prop::collection::vec(-2.0..2.0f64, 7), d in 0.1..4.0f64, f in 0.0..1.0f64, kind in 0u8..2) {
        let n = q0.len();
        let q0 = DVector::from_vec(q0);
        let q1 = &q0 + DVector::from_iterator(n, dq.into_iter().take(n));
        let traj: Box<dyn JointTrajectory> = if kind == 0 {
            Box::new(QuinticJoint::rest_to_rest(&q0, &q1, d).unwrap())
        } else {
            Box::new(TrapezoidalJoint::new(&q0, &q1, d, 0.3 * d).unwrap())
        };
        check_joint(traj.as_ref(), f * d)?;
        let (a, b) = (traj.sample_at(0.0), traj.sample_at(d));
        prop_assert!((a.q - &q0).norm() < 1e-12 && (b.q - &q1).norm() < 1e-9);
        prop_assert!(a.qd.norm() < 1e-12 && b.qd.norm() < 1e-9);
    }

    #[test]
    fn trapezoid_within_limits(q0 in prop::collection::vec(-3.0..3.0f64, 1..7), dq in prop::collection::vec(-2.0..2.0f64, 7), v in prop::collection::vec(0.2..3.0f64, 7), a in prop::collection::vec(0.5..10.0f64, 7), f in 0.0..1.0f64) {
        let n = q0.len();
        let q0 = DVector::from_vec(q0);
        let q1 = &q0 + DVector::from_iterator(n, dq.into_iter().take(n));
        prop_assume!((&q1 - &q0).amax() > 1e-3);
        let vmax = DVector::from_iterator(n, v.into_iter().take(n));
        let amax = DVector::from_iterator(n, a.into_iter().take(n));
        let traj = TrapezoidalJoint::within_limits(&q0, &q1, &vmax, &amax).unwrap();
        let s = traj.sample_at(f * traj.duration());
        for j in 0..n {
            prop_assert!(s.qd[j].abs() <= vmax[j] * (1.0 + 1e-9));
            prop_assert!(s.qdd[j].abs() <= amax[j] * (1.0 + 1e-9));
        }
        prop_assert!((traj.sample_at(traj.duration()).q - &q1).norm() < 1e-9);
        check_joint(&traj, f * traj.duration())?;
    }

    #[test]
    fn via_points_pass_through(pts in prop::collection::vec(prop::collection::vec(-2.0..2.0f64, 3), 2..6), dt in prop::collection::vec(0.2..2.0f64, 6), f in 0.0..1.0f64) {
        let points: Vec<DVector<f64>> = pts.into_iter().map(DVector::from_vec).collect();
        let mut times = vec![0.0];
        for i in 1..points.len() { times.push(times[i - 1] + dt[i - 1]); }
        let spline = QuinticSpline::through_via_points(&times, &points).unwrap();
        for (t, p) in times.iter().zip(&points) {
            prop_assert!((spline.sample_at(*t).q - p).norm() < 1e-9);
        }
        check_joint(&spline, f * spline.duration())?;
        prop_assert!(spline.sample_at(0.0).qd.norm() < 1e-12);
        prop_assert!(spline.sample_at(spline.duration()).qd.norm() < 1e-9);
    }
}

fn check_joint(traj: &dyn JointTrajectory, t: f64) -> Result<(), TestCaseError> {
    let mut s = JointSample::zeros(traj.dof());
    traj.sample_into(t, &mut s);
    let at = |x: f64| traj.sample_at(x);
    for j in 0..traj.dof() {
        let fd = |g: &dyn Fn(&JointSample) -> f64, d: f64| {
            let c = (g(&at(t + H)) - g(&at(t - H))) / (2.0 * H);
            let l = (g(&at(t)) - g(&at(t - H))) / H;
            let r = (g(&at(t + H)) - g(&at(t))) / H;
            (c - d).abs().min((l - d).abs()).min((r - d).abs())
        };
        let scale = 1.0 + s.qd[j].abs() + s.qdd[j].abs();
        prop_assert!(fd(&|x| x.q[j], s.qd[j]) < 1e-5 * scale);
        prop_assert!(fd(&|x| x.qd[j], s.qdd[j]) < 1e-4 * scale);
    }
    Ok(())
}

#[test]
fn paper_paths_are_consistent() {
    let paths: Vec<Box<dyn CartesianTrajectory>> = vec![
        Box::new(paper::koivo_guo_line_run().unwrap()),
        Box::new(paper::koivo_guo_circle_run().unwrap()),
        Box::new(paper::li_han_curve17().unwrap()),
        Box::new(paper::li_han_smooth_curve(0.2).unwrap()),
        Box::new(paper::li_han_triangle().unwrap()),
        Box::new(paper::li_han_moving_target().unwrap()),
    ];
    for p in &paths {
        for k in 1..200 {
            let t = p.duration() * f64::from(k) / 200.0 + 1.3e-4;
            check_cartesian(p.as_ref(), t).unwrap();
        }
    }
}

#[test]
fn bad_input_errors() {
    use armctl_trajectory::TrajectoryError as E;
    let a = Vector3::new(0.1, 0.2, 0.3);
    assert!(matches!(
        LinePath::triangular(a, a, 1.0, 0.5),
        Err(E::ZeroLength { segment: 0 })
    ));
    assert!(matches!(
        LinePath::triangular(a, -a, 0.0, 0.5),
        Err(E::NotPositive { .. })
    ));
    assert!(matches!(
        LinePath::triangular(a, -a, 1.0, 1.5),
        Err(E::OutOfRange { .. })
    ));
    assert!(matches!(
        LinePath::triangular(Vector3::new(f64::NAN, 0.0, 0.0), a, 1.0, 0.5),
        Err(E::NonFinite { .. })
    ));
    let law = TimeLaw::quintic(1.0).unwrap();
    assert!(matches!(
        CircleArc::with_radius(
            Vector3::zeros(),
            Vector3::z(),
            1.0,
            Vector3::new(1.0, 0.0, 0.01),
            1.0,
            law
        ),
        Err(E::StartNotOnCircle { .. })
    ));
    assert!(matches!(
        CircleArc::with_radius(
            Vector3::zeros(),
            Vector3::z(),
            1.0,
            Vector3::new(0.9, 0.0, 0.0),
            1.0,
            law
        ),
        Err(E::StartNotOnCircle { .. })
    ));
    assert!(matches!(
        CircleArc::new(Vector3::zeros(), Vector3::z(), Vector3::x(), 0.0, law),
        Err(E::ZeroLength { .. })
    ));
    assert!(matches!(
        CircleArc::new(Vector3::zeros(), Vector3::zeros(), Vector3::x(), 1.0, law),
        Err(E::NotPositive { .. })
    ));
    let w = [a, a * 2.0, a * 2.0];
    assert!(matches!(
        Polyline::stop_at_corners(&w, SegmentTiming::Quintic { duration: 1.0 }),
        Err(E::ZeroLength { segment: 1 })
    ));
    assert!(matches!(
        Polyline::stop_at_corners(&w[..1], SegmentTiming::Quintic { duration: 1.0 }),
        Err(E::TooFewPoints { .. })
    ));
    let l1 = std::sync::Arc::new(LinePath::new(a, -a, law).unwrap());
    let l2 = std::sync::Arc::new(LinePath::new(a, 2.0 * a, law).unwrap());
    assert!(matches!(
        Sequence::new(vec![l1, l2]),
        Err(E::Discontinuous { part: 1, .. })
    ));
    assert!(paper::li_han_curve17()
        .unwrap()
        .time_scaled(f64::INFINITY)
        .is_err());
    assert!(paper::li_han_curve17().unwrap().with_peak_speed(-1.0).is_err());
    let q = DVector::from_vec(vec![0.0, 1.0]);
    assert!(matches!(
        QuinticJoint::rest_to_rest(&q, &DVector::zeros(3), 1.0),
        Err(E::DimensionMismatch { .. })
    ));
    assert!(matches!(
        QuinticSpline::through_via_points(&[0.0, 0.0], &[q.clone(), q.clone()]),
        Err(E::ZeroLength { .. })
    ));
    assert!(armctl_trajectory::SampleClock::new(0.0, 1.0).is_err());
}

#[test]
fn sample_clock_counts() {
    let line = paper::koivo_guo_line().unwrap();
    let samples: Vec<_> = line.samples(0.002).unwrap().collect();
    assert_eq!(samples.len(), 301); // 0.6 / 0.002 = 300 steps, t = 0 .. 0.6
    assert!((samples[300].0 - 0.6).abs() < 1e-12);
    let clock = armctl_trajectory::SampleClock::new(0.016, 0.6).unwrap();
    assert_eq!(clock.len(), 39); // ⌈37.5⌉ + 1: the last sample (0.608 s) holds the end
}
