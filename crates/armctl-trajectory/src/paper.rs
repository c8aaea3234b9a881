//! The papers' reference paths by name. Experiment runners use exactly these
//! constructors; the choices the papers leave open (hand point, base frame,
//! rotation axis, timing of the Li–Han paths) are documented here and in
//! `docs/trajectory.md`.
//!
//! Frames:
//! * Koivo–Guo paths are in the base frame of
//!   `armctl_dynamics::robots::stanford()` (RTB Stanford arm: origin on the
//!   floor under joint 1, z up, shoulder 0.412 m up); the hand point is the
//!   wrist centre = the link-6 DH origin (d₆ = 0, the model's tip).
//! * Li–Han 3-DOF paths are in the base frame of `li_han_3dof()`, which is
//!   at the shoulder; its origin is the singular point.
//! * Curve (17) is centred on the base axis at shoulder height: for the PUMA
//!   560 (base on the mounting surface, shoulder 0.6718 m up) use
//!   [`li_han_curve17_puma`], which shifts it by [`PUMA560_SHOULDER`].

use crate::circle::CircleArc;
use crate::compose::Hold;
use crate::curve::ParametricCurve;
use crate::error::TrajectoryError;
use crate::line::LinePath;
use crate::orientation::{OrientationPath, Oriented};
use crate::polyline::{Polyline, SegmentTiming};
use crate::profile::TimeLaw;
use armctl_dynamics::units::{degrees, inches, inches3};
use nalgebra::{UnitQuaternion, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

/// Koivo–Guo trajectory 1 start P1 = (42.5, 2.4, 23.2) in, in metres.
pub fn koivo_guo_p1() -> Vector3<f64> {
    inches3(42.5, 2.4, 23.2)
}
/// Koivo–Guo trajectory 1 end P2 = (−12.3, −10.5, 20.0) in, in metres.
pub fn koivo_guo_p2() -> Vector3<f64> {
    inches3(-12.3, -10.5, 20.0)
}
/// Koivo–Guo trajectory 1 duration (s).
pub const KOIVO_GUO_LINE_DURATION: f64 = 0.6;
/// Koivo–Guo trajectory 1 time of peak speed (s).
pub const KOIVO_GUO_LINE_PEAK_TIME: f64 = 0.33;
/// Koivo–Guo hand rotation over trajectory 1 (deg).
pub const KOIVO_GUO_HAND_ROTATION_DEG: f64 = 84.0;
/// Koivo–Guo trajectory 2 duration (s).
pub const KOIVO_GUO_CIRCLE_DURATION: f64 = 0.8;

/// The hand orientation both Koivo–Guo paths start from: the world axes
/// (approach axis, tool z, pointing straight up; tool x along world +x).
/// With a vertical approach axis the wrist bend q₅ is the angle between the
/// boom and the vertical, whatever joint 1 does, so on the Stanford arm it
/// stays inside ±90° (|q₅| 48°–81° along the line, 62°–84° on the circle) and
/// away from the wrist singularity q₅ = 0; pointing down would need
/// |q₅| > 90°.
pub fn koivo_guo_hand_start() -> UnitQuaternion<f64> {
    UnitQuaternion::identity()
}

/// Koivo–Guo trajectory 1: the hand's wrist centre on a straight line from
/// P1 to P2 in 0.6 s with a triangular speed profile peaking at 0.33 s,
/// while the hand turns 84° about the world vertical, which is its own
/// approach axis ([`koivo_guo_hand_start`]), clockwise seen from above
/// (−84° about +z: the direction joint 1 swings, so the hand turns 84° and
/// joint 6 only has to take up the 71° difference to joint 1's 155°). The
/// rotation uses the same triangular law, so turn and travel stay in step.
/// Peak speed 4.77 m/s (188 in/s) from the geometry; the paper's text says
/// 98 in/s (see `docs/trajectory.md`).
pub fn koivo_guo_line() -> Result<Oriented<LinePath>, TrajectoryError> {
    let law = TimeLaw::triangular(KOIVO_GUO_LINE_DURATION, KOIVO_GUO_LINE_PEAK_TIME)?;
    let line = LinePath::new(koivo_guo_p1(), koivo_guo_p2(), law)?;
    let turn = OrientationPath::about_axis(
        koivo_guo_hand_start(),
        Vector3::z(),
        -degrees(KOIVO_GUO_HAND_ROTATION_DEG),
        law,
    )?;
    Ok(Oriented::new(line, turn))
}

/// A Koivo–Guo run: [`koivo_guo_line`] followed by a hold at P2 for as long
/// as the move took (1.2 s in all).
pub fn koivo_guo_line_run() -> Result<Hold<Oriented<LinePath>>, TrajectoryError> {
    Ok(Hold::as_long_as_move(koivo_guo_line()?))
}

/// Koivo–Guo trajectory 2: centre (−30, 8.5, 20) in, diameter 25 in, in the
/// plane x = −30 in; starting at rest at the top (−30, 8.5, 32.5) in and
/// turning 90° towards +y (right-handed about −x, ending at
/// (−30, 21, 20) in) in 0.8 s with a symmetric triangular law on the
/// angle (peak at 0.4 s; the paper gives only "from rest, 90° in 0.8 s", and
/// the triangle is the law of its trajectory 1). The hand keeps the start
/// orientation of [`koivo_guo_hand_start`]. Turning towards +y keeps joint
/// 1 of the Stanford arm between 137° and 154°; towards −y it would swing
/// past 170° and leave its ±170° range.
pub fn koivo_guo_circle() -> Result<Oriented<CircleArc>, TrajectoryError> {
    let law = TimeLaw::triangular(KOIVO_GUO_CIRCLE_DURATION, 0.5 * KOIVO_GUO_CIRCLE_DURATION)?;
    let arc = CircleArc::with_radius(
        inches3(-30.0, 8.5, 20.0),
        -Vector3::x(),
        inches(12.5),
        inches3(-30.0, 8.5, 32.5),
        FRAC_PI_2,
        law,
    )?;
    let hold = OrientationPath::constant(koivo_guo_hand_start(), KOIVO_GUO_CIRCLE_DURATION)?;
    Ok(Oriented::new(arc, hold))
}

/// A Koivo–Guo run of the circle: the arc then a hold of 0.8 s.
pub fn koivo_guo_circle_run() -> Result<Hold<Oriented<CircleArc>>, TrajectoryError> {
    Ok(Hold::as_long_as_move(koivo_guo_circle()?))
}

/// Angular rate of curve (17), 0.1π rad/s (period 20 s).
pub const CURVE17_RATE: f64 = 0.1 * PI;
/// Duration of one revolution of curve (17) (s).
pub const CURVE17_PERIOD: f64 = 20.0;

/// Li–Han curve (17), one revolution (20 s), in a frame at the shoulder:
/// x = 0.5 cos(0.1πt), y = 0.5 sin(0.1πt), z = 0.3 sin(0.1πt) (m). It does
/// not start at rest (initial speed 0.183 m/s, its peak). Velocity and
/// acceleration are the analytic derivatives.
pub fn li_han_curve17() -> Result<ParametricCurve, TrajectoryError> {
    let w = CURVE17_RATE;
    ParametricCurve::new(
        CURVE17_PERIOD,
        move |t| {
            let (s, c) = (w * t).sin_cos();
            Vector3::new(0.5 * c, 0.5 * s, 0.3 * s)
        },
        move |t| {
            let (s, c) = (w * t).sin_cos();
            Vector3::new(-0.5 * s, 0.5 * c, 0.3 * c) * w
        },
        move |t| {
            let (s, c) = (w * t).sin_cos();
            Vector3::new(-0.5 * c, -0.5 * s, -0.3 * s) * (w * w)
        },
    )
}

/// Curve (17) time-scaled to reach `peak_speed` (m/s); the paper's text
/// quotes 0.5 m/s, which the curve as written does not reach.
pub fn li_han_curve17_scaled(peak_speed: f64) -> Result<ParametricCurve, TrajectoryError> {
    li_han_curve17()?.with_peak_speed(peak_speed)
}

/// PUMA 560 shoulder point in its base frame (RTB `Puma560`: d₁ = 0.6718 m,
/// joint 2's axis meets joint 1's there).
pub const PUMA560_SHOULDER: Vector3<f64> = Vector3::new(0.0, 0.0, 0.6718);

/// Curve (17) for the PUMA 560 (`armctl_dynamics::robots::puma560()`): the
/// shoulder frame is the base frame shifted up by [`PUMA560_SHOULDER`]; the
/// hand point is the wrist centre (the tip frame origin, d₆ = 0).
/// `peak_speed = None` runs the curve as written.
pub fn li_han_curve17_puma(peak_speed: Option<f64>) -> Result<ParametricCurve, TrajectoryError> {
    let curve = match peak_speed {
        Some(v) => li_han_curve17_scaled(v)?,
        None => li_han_curve17()?,
    };
    curve.with_origin(PUMA560_SHOULDER)
}

/// Centre of the Li–Han smooth curve (m, shoulder frame).
pub const SMOOTH_CURVE_CENTRE: Vector3<f64> = Vector3::new(0.45, 0.0, 0.2);
/// Radius of the Li–Han smooth curve (m).
pub const SMOOTH_CURVE_RADIUS: f64 = 0.15;
/// Blend (acceleration, deceleration) time of the Li–Han paths (s).
pub const LI_HAN_BLEND_TIME: f64 = 0.5;

/// Li–Han Fig. 3, "a smooth space curve at hand speed v": the paper gives no
/// curve, so armctl uses a full circle of radius 0.15 m about
/// (0.45, 0, 0.2) m in a plane tilted 45° about the y axis (normal
/// (1, 0, 1)/√2), starting at rest at (0.45, −0.15, 0.2), accelerating to
/// `speed` in 0.5 s, cruising, and stopping in 0.5 s back at the start. It
/// stays 0.3 m or more from the base axis and inside the reach of
/// `li_han_3dof` (0.58–0.80 of 0.8636 m), away from every singularity, so
/// the tracking error measures speed alone. Valid for 0 < speed ≤ 1.88 m/s.
pub fn li_han_smooth_curve(speed: f64) -> Result<CircleArc, TrajectoryError> {
    let length = 2.0 * PI * SMOOTH_CURVE_RADIUS;
    let law = TimeLaw::trapezoidal_for_speed(length, speed, LI_HAN_BLEND_TIME)?;
    CircleArc::with_radius(
        SMOOTH_CURVE_CENTRE,
        Vector3::new(1.0, 0.0, 1.0),
        SMOOTH_CURVE_RADIUS,
        SMOOTH_CURVE_CENTRE - Vector3::y() * SMOOTH_CURVE_RADIUS,
        2.0 * PI,
        law,
    )
}

/// Hand speed of the Li–Han Fig. 3 run (m/s): 20 cm/s.
pub const LI_HAN_FIG3_SPEED: f64 = 0.2;

/// Li–Han Fig. 4: three straight lines at shoulder height (z = 0), each
/// parallel to y from y = −0.35 to +0.35 m, at x = 0.2, 0.1 and 0 m: the
/// closest approach to the singular origin is 0.2, 0.1 and 0 m (the last
/// passes through it). Each is a separate run from rest, cruising at
/// 0.2 m/s with 0.5 s blends (4.0 s). On the third line the arm can keep
/// q₁ = −90° and swing the upper arm through the vertical (it reaches over
/// its head for y > 0); an IK that flips q₁ by 180° instead is equally valid.
pub fn li_han_lines() -> Result<[LinePath; 3], TrajectoryError> {
    let line = |x: f64| {
        LinePath::at_speed(
            Vector3::new(x, -0.35, 0.0),
            Vector3::new(x, 0.35, 0.0),
            LI_HAN_FIG3_SPEED,
            LI_HAN_BLEND_TIME,
        )
    };
    Ok([line(0.2)?, line(0.1)?, line(0.0)?])
}

/// Li–Han Fig. 5, the "hard" triangle (0.5, 0, 0) → (0, 0.5, 0) →
/// (0, 0, 0.5) → back (m), stopping at every corner, each side at 0.2 m/s
/// cruise with 0.5 s blends (4.04 s per side). The third vertex is on the
/// base axis (a shoulder singularity), so q₁ is undetermined there and must
/// turn 90° between sides 2 and 3 while the hand is at rest.
pub fn li_han_triangle() -> Result<Polyline, TrajectoryError> {
    Polyline::stop_at_corners(
        &[
            Vector3::new(0.5, 0.0, 0.0),
            Vector3::new(0.0, 0.5, 0.0),
            Vector3::new(0.0, 0.0, 0.5),
            Vector3::new(0.5, 0.0, 0.0),
        ],
        SegmentTiming::Speed {
            speed: LI_HAN_FIG3_SPEED,
            blend_time: LI_HAN_BLEND_TIME,
        },
    )
}

/// Start of the Li–Han Fig. 6 target (m).
pub const MOVING_TARGET_START: Vector3<f64> = Vector3::new(0.5, -0.3, 0.1);
/// Constant velocity of the Li–Han Fig. 6 target (m/s).
pub const MOVING_TARGET_VELOCITY: Vector3<f64> = Vector3::new(0.0, 0.1, 0.05);
/// Duration of the Li–Han Fig. 6 run (s).
pub const MOVING_TARGET_DURATION: f64 = 6.0;

/// Li–Han Fig. 6, "from rest, tracking a moving target": a target moving at
/// a constant 0.112 m/s from (0.5, −0.3, 0.1) to (0.5, 0.3, 0.4) m over 6 s;
/// it is already moving at t = 0. The arm starts at rest at q = 0 (hand at
/// (0.4318, 0, 0.4318), 0.46 m from the target), so the run shows the
/// capture transient and then tracking.
pub fn li_han_moving_target() -> Result<ParametricCurve, TrajectoryError> {
    ParametricCurve::new(
        MOVING_TARGET_DURATION,
        |t| MOVING_TARGET_START + MOVING_TARGET_VELOCITY * t,
        |_| MOVING_TARGET_VELOCITY,
        |_| Vector3::zeros(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::CartesianTrajectory;

    #[test]
    fn all_constructors_build() {
        let line = koivo_guo_line().unwrap();
        let s = line.sample(KOIVO_GUO_LINE_PEAK_TIME);
        // Geometry and timing: peak = 2 L / T.
        let l = (koivo_guo_p2() - koivo_guo_p1()).norm();
        assert!((s.velocity.norm() - 2.0 * l / 0.6).abs() < 1e-9);
        assert!((armctl_dynamics::units::to_inches(s.velocity.norm()) - 188.0).abs() < 1.0);
        let end = line.sample(0.6).orientation.unwrap();
        let start = koivo_guo_hand_start();
        assert!(((end * start.inverse()).angle() - degrees(84.0)).abs() < 1e-12);
        let c = koivo_guo_circle().unwrap();
        let e = c.sample(0.8).position;
        assert!((e - inches3(-30.0, 21.0, 20.0)).norm() < 1e-12);
        assert!((li_han_curve17().unwrap().peak_speed() - 0.1 * PI * 0.34f64.sqrt()).abs() < 1e-9);
        assert!((li_han_curve17_scaled(0.5).unwrap().peak_speed() - 0.5).abs() < 1e-9);
        assert!(li_han_smooth_curve(0.2).is_ok());
        assert!(li_han_smooth_curve(0.0).is_err());
        assert_eq!(li_han_lines().unwrap().len(), 3);
        assert_eq!(li_han_triangle().unwrap().segment_count(), 3);
        assert!(li_han_moving_target().is_ok());
        assert_eq!(li_han_curve17_puma(None).unwrap().sample(0.0).position.z, 0.6718);
    }
}

/// IK seeds that pick the branch the experiments use (joint order, rad / m).
/// Each lies close to the solution at its path's start; the conversion
/// tests check the branch stays continuous from there.
pub mod seeds {
    /// Stanford arm at the start of [`super::koivo_guo_line`]: front
    /// shoulder (q₁ ≈ −4°, q₂ ≈ 81°, boom 1.087 m), wrist q₄ = 90°,
    /// q₅ ≈ −81°.
    pub const KOIVO_GUO_LINE: [f64; 6] = [-0.07, 1.48, 1.08, std::f64::consts::FRAC_PI_2, 1.4, 0.0];
    /// Stanford arm at the start of [`super::koivo_guo_circle`] (q₁ ≈ 154°).
    pub const KOIVO_GUO_CIRCLE: [f64; 6] = [2.8, 1.2, 1.0, 0.0, 1.0, 0.0];
    /// Li–Han 3-DOF arm, front elbow-up branch at the start (y = −0.35) of
    /// each of [`super::li_han_lines`].
    pub const LI_HAN_LINES: [[f64; 3]; 3] = [
        [-1.05, 1.08, 2.55],
        [-1.29, 1.13, 2.47],
        [-std::f64::consts::FRAC_PI_2, 1.15, 2.42],
    ];
    /// Li–Han 3-DOF arm near the start of [`super::li_han_smooth_curve`] and
    /// [`super::li_han_triangle`].
    pub const LI_HAN: [f64; 3] = [0.0, 0.5, -1.0];
    /// Li–Han 3-DOF arm near the start of [`super::li_han_moving_target`].
    pub const LI_HAN_MOVING_TARGET: [f64; 3] = [-0.5, 0.3, -1.0];
    /// PUMA 560 near the start of curve (17) (left arm, elbow up, wrist
    /// q₅ = 0.5 rad off its singularity).
    pub const PUMA_CURVE17: [f64; 6] = [0.0, 0.8, -2.5, 0.0, 0.5, 0.0];
}
