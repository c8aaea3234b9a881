//! The papers' reference paths by name. Experiment runners use exactly these
//! constructors; the choices the papers leave open (hand point, base frame,
//! rotation axis, timing of the Li–Han paths) are documented here and in
//! `docs/trajectory.md`.
//!
//! Frames:
//! * Koivo–Guo points are read in a frame at the shoulder of
//!   `armctl_dynamics::robots::stanford()` (RTB Stanford arm: base origin on
//!   the floor under joint 1, z up; the shoulder, where joint 2's axis meets
//!   joint 1's, is [`STANFORD_SHOULDER`] = 0.412 m up), so the paths below
//!   are those points shifted up by it, in the model's base frame. In the
//!   base frame itself the line would retract the prismatic joint 3 to
//!   0.176 m, below its 0.3048 m stop; from the shoulder it stays at
//!   0.544–1.224 m. The hand point is the wrist centre = the link-6 DH
//!   origin (d₆ = 0, the model's tip).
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

/// The Stanford arm's shoulder in its base frame (d₁ = 0.412 m up the base
/// axis): the origin of the frame the Koivo–Guo points are given in.
pub const STANFORD_SHOULDER: Vector3<f64> = Vector3::new(0.0, 0.0, 0.412);

/// Koivo–Guo trajectory 1 start P1 = (42.5, 2.4, 23.2) in, in metres, in
/// the shoulder frame (add [`STANFORD_SHOULDER`] for the base frame).
pub fn koivo_guo_p1() -> Vector3<f64> {
    inches3(42.5, 2.4, 23.2)
}
/// Koivo–Guo trajectory 1 end P2 = (−12.3, −10.5, 20.0) in, in metres, in
/// the shoulder frame.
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

/// The hand orientation of the Koivo–Guo circle: the world axes (approach
/// axis, tool z, pointing straight up; tool x along world +x). With a
/// vertical approach axis the wrist bend q₅ is the angle between the boom
/// and the vertical, whatever joint 1 does, so on the Stanford arm it stays
/// inside ±90° (43°–61° on the circle) and away from the wrist singularity
/// q₅ = 0.
pub fn koivo_guo_hand_start() -> UnitQuaternion<f64> {
    UnitQuaternion::identity()
}

/// Azimuth of the hand's approach axis at the start of the Koivo–Guo line
/// (deg, about the vertical from world +x): horizontal, pointing
/// forward-right.
pub const KOIVO_GUO_LINE_APPROACH_AZIMUTH_DEG: f64 = -45.0;

/// The hand orientation at the start of the Koivo–Guo line: the vertical
/// tool frame of [`koivo_guo_hand_start`] tipped by the shortest rotation
/// that lays its approach axis (tool z) horizontal at
/// [`KOIVO_GUO_LINE_APPROACH_AZIMUTH_DEG`].
///
/// Why (the paper gives no hand orientation, only "the hand turns 84°",
/// and its Fig. 3(b) shows joint 4 following a trajectory): with the
/// approach axis vertical and the turn about it, the wrist roll q₄ stays at
/// ±90° and Fig. 3(b) would show only regulation noise. Candidates were
/// scanned (approach elevation −60°…90°, azimuth every 15°, turn about the
/// vertical or the tool axis) keeping those with every joint ≥ 10° inside
/// its limits, |q₅| ≥ 15° and q₄ moving ≥ 30°; the horizontal ones are the
/// azimuths −30°, −45° and −60°, and −45° is the middle (q₄ 24°…126°,
/// q₅ 49°…77°, q₆ 24°…95°). `docs/decisions.md`.
pub fn koivo_guo_line_hand_start() -> UnitQuaternion<f64> {
    let a = degrees(KOIVO_GUO_LINE_APPROACH_AZIMUTH_DEG);
    let approach = Vector3::new(a.cos(), a.sin(), 0.0);
    UnitQuaternion::rotation_between(&Vector3::z(), &approach).unwrap_or_else(UnitQuaternion::identity)
}

/// Koivo–Guo trajectory 1: the hand's wrist centre on a straight line from
/// P1 to P2 (shoulder frame, so [`STANFORD_SHOULDER`] is added) in 0.6 s
/// with a triangular speed profile peaking at 0.33 s, while the hand, its
/// approach axis horizontal ([`koivo_guo_line_hand_start`]), turns 84°
/// about the world vertical, clockwise seen from above (−84° about +z: the
/// direction joint 1 swings 155°), ending with the approach axis at −129°
/// azimuth. The rotation uses the same triangular law, so turn and travel
/// stay in step. Peak speed 4.77 m/s (188 in/s) from the geometry; the
/// paper's text says 98 in/s (see `docs/trajectory.md`).
pub fn koivo_guo_line() -> Result<Oriented<LinePath>, TrajectoryError> {
    let law = TimeLaw::triangular(KOIVO_GUO_LINE_DURATION, KOIVO_GUO_LINE_PEAK_TIME)?;
    let line = LinePath::new(
        koivo_guo_p1() + STANFORD_SHOULDER,
        koivo_guo_p2() + STANFORD_SHOULDER,
        law,
    )?;
    let turn = OrientationPath::about_axis(
        koivo_guo_line_hand_start(),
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

/// Koivo–Guo trajectory 2 (shoulder frame, like the line): centre
/// (−30, 8.5, 20) in, diameter 25 in, in the plane x = −30 in; starting at
/// rest at the top (−30, 8.5, 32.5) in and turning 90° towards +y
/// (right-handed about −x, ending at (−30, 21, 20) in) in 0.8 s with a
/// symmetric triangular law on the angle (peak at 0.4 s; the paper gives
/// only "from rest, 90° in 0.8 s", and the triangle is the law of its
/// trajectory 1). The hand keeps the vertical orientation of
/// [`koivo_guo_hand_start`] (a horizontal approach at the line's −45° has
/// no IK path inside the limits here). Turning towards +y keeps joint 1 of
/// the Stanford arm between 137° and 154°; towards −y it would swing past
/// 170° and leave its ±170° range.
pub fn koivo_guo_circle() -> Result<Oriented<CircleArc>, TrajectoryError> {
    let law = TimeLaw::triangular(KOIVO_GUO_CIRCLE_DURATION, 0.5 * KOIVO_GUO_CIRCLE_DURATION)?;
    let arc = CircleArc::with_radius(
        inches3(-30.0, 8.5, 20.0) + STANFORD_SHOULDER,
        -Vector3::x(),
        inches(12.5),
        inches3(-30.0, 8.5, 32.5) + STANFORD_SHOULDER,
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
    li_han_curve17_turns(1.0)
}

/// Curve (17) run for `revolutions` turns (> 0; `revolutions × 20` s). The
/// reproduction runs two: the first to catch up from rest, the second to
/// judge.
pub fn li_han_curve17_turns(revolutions: f64) -> Result<ParametricCurve, TrajectoryError> {
    crate::error::positive("curve (17) revolutions", revolutions)?;
    let w = CURVE17_RATE;
    ParametricCurve::new(
        revolutions * CURVE17_PERIOD,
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
    li_han_curve17_puma_turns(peak_speed, 1.0)
}

/// [`li_han_curve17_puma`] for `revolutions` turns.
pub fn li_han_curve17_puma_turns(
    peak_speed: Option<f64>,
    revolutions: f64,
) -> Result<ParametricCurve, TrajectoryError> {
    let curve = li_han_curve17_turns(revolutions)?;
    let curve = match peak_speed {
        Some(v) => curve.with_peak_speed(v)?,
        None => curve,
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

/// Heights of the three Li–Han Fig. 4 lines above the singular origin (m),
/// "from top to bottom".
pub const LI_HAN_LINE_HEIGHTS: [f64; 3] = [0.2, 0.1, 0.0];
/// Start x of every Li–Han line (m).
pub const LI_HAN_LINE_START_X: f64 = 0.5;
/// End x of every Li–Han line (m).
pub const LI_HAN_LINE_END_X: f64 = -0.1;

/// A Li–Han Fig. 4 line at `height` (m) above the singular origin: in the
/// vertical plane y = 0, which contains the base axis, horizontal from
/// x = [`LI_HAN_LINE_START_X`] to [`LI_HAN_LINE_END_X`] (0.6 m), cruising at
/// 0.2 m/s with 0.5 s blends (3.5 s). Its closest approach to the origin is
/// `height` (at x = 0, 0.1 m before the end). The arm's plane never has to
/// turn, so joint 1 stays put and only the distance to the origin changes
/// from line to line. The ends keep the elbow-up branch (upper arm above
/// the shoulder–hand line) inside joint 2's [−45°, 225°]: a line reaching
/// further behind the base axis at 0.1 m height needs q₂ > 225°.
pub fn li_han_line_at(height: f64) -> Result<LinePath, TrajectoryError> {
    LinePath::at_speed(
        Vector3::new(LI_HAN_LINE_START_X, 0.0, height),
        Vector3::new(LI_HAN_LINE_END_X, 0.0, height),
        LI_HAN_FIG3_SPEED,
        LI_HAN_BLEND_TIME,
    )
}

/// Li–Han Fig. 4: three straight lines, each closer to the singular origin,
/// the last through it: [`li_han_line_at`] the heights
/// [`LI_HAN_LINE_HEIGHTS`] = 0.2, 0.1, 0 m. Same speed, length and direction;
/// each is a separate run from rest (the reproduction holds 1 s at the end).
pub fn li_han_lines() -> Result<[LinePath; 3], TrajectoryError> {
    let [a, b, c] = LI_HAN_LINE_HEIGHTS;
    Ok([li_han_line_at(a)?, li_han_line_at(b)?, li_han_line_at(c)?])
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
        let start = koivo_guo_line_hand_start();
        assert!(((end * start.inverse()).angle() - degrees(84.0)).abs() < 1e-12);
        let c = koivo_guo_circle().unwrap();
        let e = c.sample(0.8).position;
        assert!((e - inches3(-30.0, 21.0, 20.0) - STANFORD_SHOULDER).norm() < 1e-12);
        assert!((li_han_curve17().unwrap().peak_speed() - 0.1 * PI * 0.34f64.sqrt()).abs() < 1e-9);
        assert!((li_han_curve17_scaled(0.5).unwrap().peak_speed() - 0.5).abs() < 1e-9);
        assert!(li_han_smooth_curve(0.2).is_ok());
        assert!(li_han_smooth_curve(0.0).is_err());
        assert_eq!(li_han_lines().unwrap().len(), 3);
        assert_eq!(li_han_triangle().unwrap().segment_count(), 3);
        assert!(li_han_moving_target().is_ok());
        assert_eq!(li_han_curve17_puma(None).unwrap().sample(0.0).position.z, 0.6718);
        let two = li_han_curve17_puma_turns(Some(0.5), 2.0).unwrap();
        assert!((two.peak_speed() - 0.5).abs() < 1e-9);
        assert!((two.duration() - 2.0 * li_han_curve17_puma(Some(0.5)).unwrap().duration()).abs() < 1e-9);
        assert!(li_han_curve17_turns(0.0).is_err());
        // the line's points are the paper's, shifted from the shoulder to the base frame
        assert!((line.sample(0.0).position - koivo_guo_p1() - STANFORD_SHOULDER).norm() < 1e-15);
        let approach = line.sample(0.0).orientation.unwrap() * Vector3::z();
        assert!(approach.z.abs() < 1e-12 && (approach.y.atan2(approach.x) + degrees(45.0)).abs() < 1e-12);
        for (l, h) in li_han_lines().unwrap().iter().zip(LI_HAN_LINE_HEIGHTS) {
            assert_eq!(l.start().z, h);
            assert!((l.length() - 0.6).abs() < 1e-12);
        }
    }
}

/// IK seeds that pick the branch the experiments use (joint order, rad / m).
/// Each lies close to the solution at its path's start; the conversion
/// tests check the branch stays continuous from there.
pub mod seeds {
    /// Stanford arm near the start of [`super::koivo_guo_line`] (q₁ ≈ −4°).
    pub const KOIVO_GUO_LINE: [f64; 6] = [-0.07, 1.0, 1.2, 0.0, 1.0, 0.0];
    /// Stanford arm at the start of [`super::koivo_guo_circle`] (q₁ ≈ 154°).
    pub const KOIVO_GUO_CIRCLE: [f64; 6] = [2.8, 1.2, 1.0, 0.0, 1.0, 0.0];
    /// Li–Han 3-DOF arm, elbow-up branch (upper arm above the shoulder–hand
    /// line, q₁ = 0) near the start (x = 0.5 m) of any of
    /// [`super::li_han_line_at`].
    pub const LI_HAN_LINE_ELBOW_UP: [f64; 3] = [0.0, 1.6, 1.6];
    /// [`LI_HAN_LINE_ELBOW_UP`] for each of [`super::li_han_lines`].
    pub const LI_HAN_LINES: [[f64; 3]; 3] = [LI_HAN_LINE_ELBOW_UP; 3];
    /// Li–Han 3-DOF arm near the start of [`super::li_han_smooth_curve`].
    pub const LI_HAN: [f64; 3] = [0.0, 0.5, -1.0];
    /// Li–Han 3-DOF arm near the start (0.5, 0, 0) m of
    /// [`super::li_han_triangle`], elbow up (q₂ ≈ 55°; the elbow-down twin
    /// q₂ ≈ −55° is below joint 2's −45° limit).
    pub const LI_HAN_TRIANGLE: [f64; 3] = [0.0, 0.95, 2.8];
    /// Li–Han 3-DOF arm near the start of [`super::li_han_moving_target`].
    pub const LI_HAN_MOVING_TARGET: [f64; 3] = [-0.5, 0.3, -1.0];
    /// PUMA 560 near the start of curve (17) (left arm, elbow up, wrist
    /// q₅ = 0.5 rad off its singularity).
    pub const PUMA_CURVE17: [f64; 6] = [0.0, 0.8, -2.5, 0.0, 0.5, 0.0];
}
