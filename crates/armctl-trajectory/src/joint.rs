//! Joint-space profiles implementing [`JointTrajectory`]: quintic and
//! trapezoidal point-to-point, quintic segments through via points, and the
//! quintic-Hermite table that Cartesian-to-joint conversion produces.

use crate::error::{positive, TrajectoryError};
use crate::profile::TimeLaw;
use crate::sample::{JointSample, JointTrajectory};
use nalgebra::DVector;

fn check_vector(what: &'static str, v: &DVector<f64>, n: usize) -> Result<(), TrajectoryError> {
    if v.len() != n {
        return Err(TrajectoryError::DimensionMismatch {
            what,
            expected: n,
            got: v.len(),
        });
    }
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(TrajectoryError::NonFinite { what })
    }
}

/// Coefficients of the quintic x(τ) = Σ cᵢ τⁱ on τ ∈ [0, h] matching
/// position, velocity and acceleration at both ends.
fn quintic_coefficients(h: f64, x0: f64, v0: f64, a0: f64, x1: f64, v1: f64, a1: f64) -> [f64; 6] {
    let h2 = h * h;
    let h3 = h2 * h;
    let h4 = h3 * h;
    let h5 = h4 * h;
    let c3 = (20.0 * (x1 - x0) - (8.0 * v1 + 12.0 * v0) * h - (3.0 * a0 - a1) * h2) / (2.0 * h3);
    let c4 = (30.0 * (x0 - x1) + (14.0 * v1 + 16.0 * v0) * h + (3.0 * a0 - 2.0 * a1) * h2) / (2.0 * h4);
    let c5 = (12.0 * (x1 - x0) - 6.0 * (v1 + v0) * h - (a0 - a1) * h2) / (2.0 * h5);
    [x0, v0, 0.5 * a0, c3, c4, c5]
}

fn eval_quintic(c: &[f64; 6], tau: f64) -> (f64, f64, f64) {
    let x = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
    let v = c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
    let a = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
    (x, v, a)
}

/// Point-to-point quintic per joint, matching position, velocity and
/// acceleration at both ends (rest-to-rest by default).
#[derive(Debug, Clone, PartialEq)]
pub struct QuinticJoint {
    duration: f64,
    /// coefficients[j] for joint j.
    coefficients: Vec<[f64; 6]>,
}

impl QuinticJoint {
    /// From `q0` at rest to `q1` at rest in `duration` s.
    pub fn rest_to_rest(
        q0: &DVector<f64>,
        q1: &DVector<f64>,
        duration: f64,
    ) -> Result<Self, TrajectoryError> {
        let n = q0.len();
        let z = DVector::zeros(n);
        Self::new(
            &JointSample {
                q: q0.clone(),
                qd: z.clone(),
                qdd: z.clone(),
            },
            &JointSample {
                q: q1.clone(),
                qd: z.clone(),
                qdd: z,
            },
            duration,
        )
    }

    /// Between two full samples (position, velocity, acceleration).
    pub fn new(start: &JointSample, end: &JointSample, duration: f64) -> Result<Self, TrajectoryError> {
        positive("duration", duration)?;
        let n = start.q.len();
        check_vector("start q", &start.q, n)?;
        check_vector("start qd", &start.qd, n)?;
        check_vector("start qdd", &start.qdd, n)?;
        check_vector("end q", &end.q, n)?;
        check_vector("end qd", &end.qd, n)?;
        check_vector("end qdd", &end.qdd, n)?;
        let coefficients = (0..n)
            .map(|j| {
                quintic_coefficients(
                    duration,
                    start.q[j],
                    start.qd[j],
                    start.qdd[j],
                    end.q[j],
                    end.qd[j],
                    end.qdd[j],
                )
            })
            .collect();
        Ok(QuinticJoint {
            duration,
            coefficients,
        })
    }
}

impl JointTrajectory for QuinticJoint {
    fn dof(&self) -> usize {
        self.coefficients.len()
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) {
        let tau = t.clamp(0.0, self.duration);
        let outside = t < 0.0 || t > self.duration;
        for (j, c) in self.coefficients.iter().enumerate() {
            let (x, v, a) = eval_quintic(c, tau);
            out.q[j] = x;
            out.qd[j] = if outside { 0.0 } else { v };
            out.qdd[j] = if outside { 0.0 } else { a };
        }
    }
}

/// Synchronised trapezoidal point-to-point: every joint follows the same
/// trapezoidal time law, so all joints start, cruise and stop together and
/// the path is a straight line in joint space.
#[derive(Debug, Clone, PartialEq)]
pub struct TrapezoidalJoint {
    q0: DVector<f64>,
    delta: DVector<f64>,
    law: TimeLaw,
}

impl TrapezoidalJoint {
    /// From `q0` to `q1` in `duration` s with blends of `blend_time` s.
    pub fn new(
        q0: &DVector<f64>,
        q1: &DVector<f64>,
        duration: f64,
        blend_time: f64,
    ) -> Result<Self, TrajectoryError> {
        let n = q0.len();
        check_vector("q0", q0, n)?;
        check_vector("q1", q1, n)?;
        Ok(TrapezoidalJoint {
            q0: q0.clone(),
            delta: q1 - q0,
            law: TimeLaw::trapezoidal(duration, blend_time)?,
        })
    }

    /// The fastest synchronised trapezoid within per-joint speed and
    /// acceleration limits (`vmax`, `amax` > 0 per joint).
    pub fn within_limits(
        q0: &DVector<f64>,
        q1: &DVector<f64>,
        vmax: &DVector<f64>,
        amax: &DVector<f64>,
    ) -> Result<Self, TrajectoryError> {
        let n = q0.len();
        check_vector("q0", q0, n)?;
        check_vector("q1", q1, n)?;
        check_vector("vmax", vmax, n)?;
        check_vector("amax", amax, n)?;
        // A shared law with blend t_b and duration T gives joint j the speed
        // D_j/(T − t_b) and acceleration D_j/(t_b (T − t_b)). With
        // A = max D_j/vmax_j and B = max D_j/amax_j the fastest admissible law
        // is t_b = B/A, T = A + B/A when B ≤ A² (trapezoid), else the triangle
        // t_b = √B, T = 2√B.
        let (mut a_time, mut b_time) = (0.0f64, 0.0f64);
        for j in 0..n {
            positive("vmax", vmax[j])?;
            positive("amax", amax[j])?;
            let d = (q1[j] - q0[j]).abs();
            a_time = a_time.max(d / vmax[j]);
            b_time = b_time.max(d / amax[j]);
        }
        if a_time == 0.0 {
            return Err(TrajectoryError::ZeroLength { segment: 0 });
        }
        let (duration, blend) = if b_time <= a_time * a_time {
            (a_time + b_time / a_time, b_time / a_time)
        } else {
            (2.0 * b_time.sqrt(), b_time.sqrt())
        };
        Self::new(q0, q1, duration, blend.min(0.5 * duration))
    }
}

impl JointTrajectory for TrapezoidalJoint {
    fn dof(&self) -> usize {
        self.q0.len()
    }
    fn duration(&self) -> f64 {
        self.law.duration()
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) {
        let p = self.law.eval(t);
        for j in 0..self.q0.len() {
            out.q[j] = self.q0[j] + self.delta[j] * p.s;
            out.qd[j] = self.delta[j] * p.sd;
            out.qdd[j] = self.delta[j] * p.sdd;
        }
    }
}

/// Piecewise quintic through knots (tᵢ, qᵢ, q̇ᵢ, q̈ᵢ): C² continuous. The
/// common table behind via-point paths and Cartesian-to-joint conversion.
#[derive(Debug, Clone, PartialEq)]
pub struct QuinticSpline {
    times: Vec<f64>,
    /// coefficients[i * dof + j]: segment i, joint j.
    coefficients: Vec<[f64; 6]>,
    dof: usize,
    /// Knot spacing when uniform (lets sampling skip the binary search).
    uniform_step: Option<f64>,
}

impl QuinticSpline {
    /// Quintic Hermite interpolation of full samples at increasing `times`.
    pub fn hermite(times: &[f64], knots: &[JointSample]) -> Result<Self, TrajectoryError> {
        if times.len() < 2 {
            return Err(TrajectoryError::TooFewPoints {
                what: "spline knots",
                got: times.len(),
                need: 2,
            });
        }
        if knots.len() != times.len() {
            return Err(TrajectoryError::DimensionMismatch {
                what: "spline knot samples",
                expected: times.len(),
                got: knots.len(),
            });
        }
        let dof = knots[0].q.len();
        for k in knots {
            check_vector("knot q", &k.q, dof)?;
            check_vector("knot qd", &k.qd, dof)?;
            check_vector("knot qdd", &k.qdd, dof)?;
        }
        for (i, w) in times.windows(2).enumerate() {
            if !w[0].is_finite() || !w[1].is_finite() {
                return Err(TrajectoryError::NonFinite { what: "knot time" });
            }
            if w[1] <= w[0] {
                return Err(TrajectoryError::ZeroLength { segment: i });
            }
        }
        let mut coefficients = Vec::with_capacity((times.len() - 1) * dof);
        for i in 0..times.len() - 1 {
            let h = times[i + 1] - times[i];
            let (a, b) = (&knots[i], &knots[i + 1]);
            for j in 0..dof {
                coefficients.push(quintic_coefficients(
                    h, a.q[j], a.qd[j], a.qdd[j], b.q[j], b.qd[j], b.qdd[j],
                ));
            }
        }
        let h0 = times[1] - times[0];
        let uniform = times
            .windows(2)
            .all(|w| ((w[1] - w[0]) - h0).abs() <= 1e-12 * h0.max(1.0))
            && times[0] == 0.0;
        Ok(QuinticSpline {
            times: times.to_vec(),
            coefficients,
            dof,
            uniform_step: uniform.then_some(h0),
        })
    }

    /// Through via points `points` at `times`, starting and ending at rest.
    /// Interior velocities: Craig's heuristic (mean of the adjacent segment
    /// slopes, zero where the slope changes sign, so there is no overshoot
    /// at a turning point); interior accelerations zero.
    #[allow(clippy::needless_range_loop)] // joint index j runs over three arrays
    pub fn through_via_points(times: &[f64], points: &[DVector<f64>]) -> Result<Self, TrajectoryError> {
        if points.len() != times.len() {
            return Err(TrajectoryError::DimensionMismatch {
                what: "via points",
                expected: times.len(),
                got: points.len(),
            });
        }
        if points.len() < 2 {
            return Err(TrajectoryError::TooFewPoints {
                what: "via points",
                got: points.len(),
                need: 2,
            });
        }
        let n = points[0].len();
        for p in points {
            check_vector("via point", p, n)?;
        }
        for (i, w) in times.windows(2).enumerate() {
            if !w[0].is_finite() || !w[1].is_finite() || w[1] <= w[0] {
                return Err(TrajectoryError::ZeroLength { segment: i });
            }
        }
        let m = points.len();
        let knots: Vec<JointSample> = (0..m)
            .map(|i| {
                let mut s = JointSample::zeros(n);
                s.q.copy_from(&points[i]);
                if i > 0 && i + 1 < m {
                    for j in 0..n {
                        let before = (points[i][j] - points[i - 1][j]) / (times[i] - times[i - 1]);
                        let after = (points[i + 1][j] - points[i][j]) / (times[i + 1] - times[i]);
                        s.qd[j] = if before * after > 0.0 {
                            0.5 * (before + after)
                        } else {
                            0.0
                        };
                    }
                }
                s
            })
            .collect();
        Self::hermite(times, &knots)
    }

    /// Knot times (s).
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    fn segment(&self, t: f64) -> usize {
        let last = self.times.len() - 2;
        match self.uniform_step {
            Some(h) => ((t / h).floor().max(0.0) as usize).min(last),
            None => self
                .times
                .partition_point(|&s| s <= t)
                .saturating_sub(1)
                .min(last),
        }
    }
}

impl JointTrajectory for QuinticSpline {
    fn dof(&self) -> usize {
        self.dof
    }
    fn duration(&self) -> f64 {
        self.times[self.times.len() - 1] - self.times[0]
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) {
        let t0 = self.times[0];
        let t_end = self.times[self.times.len() - 1];
        let tc = t.clamp(t0, t_end);
        let outside = t < t0 || t > t_end;
        let i = self.segment(tc - t0);
        let tau = tc - self.times[i];
        for j in 0..self.dof {
            let (x, v, a) = eval_quintic(&self.coefficients[i * self.dof + j], tau);
            out.q[j] = x;
            out.qd[j] = if outside { 0.0 } else { v };
            out.qdd[j] = if outside { 0.0 } else { a };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quintic_matches_boundary() {
        let c = quintic_coefficients(2.0, 1.0, 0.5, -0.3, 2.0, -0.2, 0.7);
        let (x, v, a) = eval_quintic(&c, 0.0);
        assert!((x - 1.0).abs() < 1e-14 && (v - 0.5).abs() < 1e-14 && (a + 0.3).abs() < 1e-14);
        let (x, v, a) = eval_quintic(&c, 2.0);
        assert!((x - 2.0).abs() < 1e-12 && (v + 0.2).abs() < 1e-12 && (a - 0.7).abs() < 1e-12);
    }
}
