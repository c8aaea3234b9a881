//! Straight-line Cartesian segments: p(t) = p₀ + s(t)(p₁ − p₀) for a time
//! law s (triangular as in Koivo–Guo trajectory 1, trapezoidal, quintic).

use crate::error::{finite3, TrajectoryError};
use crate::profile::TimeLaw;
use crate::sample::{CartesianSample, CartesianTrajectory};
use nalgebra::Vector3;

/// A straight line from `start` to `end` timed by a [`TimeLaw`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinePath {
    start: Vector3<f64>,
    end: Vector3<f64>,
    law: TimeLaw,
}

impl LinePath {
    /// A line with any time law; errors on non-finite or coincident end points.
    pub fn new(start: Vector3<f64>, end: Vector3<f64>, law: TimeLaw) -> Result<Self, TrajectoryError> {
        finite3("line start", &start)?;
        finite3("line end", &end)?;
        if (end - start).norm() <= f64::EPSILON * (1.0 + start.norm()) {
            return Err(TrajectoryError::ZeroLength { segment: 0 });
        }
        Ok(LinePath { start, end, law })
    }

    /// Triangular speed profile peaking at `peak_time` (Koivo–Guo: 0.6 s, 0.33 s).
    pub fn triangular(
        start: Vector3<f64>,
        end: Vector3<f64>,
        duration: f64,
        peak_time: f64,
    ) -> Result<Self, TrajectoryError> {
        Self::new(start, end, TimeLaw::triangular(duration, peak_time)?)
    }

    /// Symmetric trapezoidal speed profile with blends of `blend_time`.
    pub fn trapezoidal(
        start: Vector3<f64>,
        end: Vector3<f64>,
        duration: f64,
        blend_time: f64,
    ) -> Result<Self, TrajectoryError> {
        Self::new(start, end, TimeLaw::trapezoidal(duration, blend_time)?)
    }

    /// Trapezoid at cruise speed `speed` (m/s) with blends of `blend_time`.
    pub fn at_speed(
        start: Vector3<f64>,
        end: Vector3<f64>,
        speed: f64,
        blend_time: f64,
    ) -> Result<Self, TrajectoryError> {
        finite3("line start", &start)?;
        finite3("line end", &end)?;
        let length = (end - start).norm();
        if length == 0.0 {
            return Err(TrajectoryError::ZeroLength { segment: 0 });
        }
        Self::new(
            start,
            end,
            TimeLaw::trapezoidal_for_speed(length, speed, blend_time)?,
        )
    }

    /// Start point (m).
    pub fn start(&self) -> Vector3<f64> {
        self.start
    }
    /// End point (m).
    pub fn end(&self) -> Vector3<f64> {
        self.end
    }
    /// Length (m).
    pub fn length(&self) -> f64 {
        (self.end - self.start).norm()
    }
    /// The time law.
    pub fn law(&self) -> TimeLaw {
        self.law
    }
    /// Peak speed (m/s).
    pub fn peak_speed(&self) -> f64 {
        self.length() * self.law.peak_rate()
    }
}

impl CartesianTrajectory for LinePath {
    fn duration(&self) -> f64 {
        self.law.duration()
    }
    fn sample(&self, t: f64) -> CartesianSample {
        let p = self.law.eval(t);
        let d = self.end - self.start;
        CartesianSample {
            position: self.start + d * p.s,
            velocity: d * p.sd,
            acceleration: d * p.sdd,
            ..CartesianSample::at_rest(self.start)
        }
    }
}
