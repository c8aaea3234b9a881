//! Polylines through waypoints. Corner behaviour: the hand stops at every
//! corner (each segment is a rest-to-rest straight line), so velocity is
//! continuous (zero) at the corners and the path never cuts a corner —
//! what the Li–Han "hard" triangle needs to expose segment-wise behaviour.

use crate::error::{finite3, TrajectoryError};
use crate::line::LinePath;
use crate::profile::TimeLaw;
use crate::sample::{CartesianSample, CartesianTrajectory};
use nalgebra::Vector3;

/// How each segment of a [`Polyline`] is timed.
#[derive(Debug, Clone, PartialEq)]
pub enum SegmentTiming {
    /// Trapezoid at cruise `speed` (m/s) with blends of `blend_time` (s).
    Speed {
        /// Cruise speed (m/s).
        speed: f64,
        /// Acceleration and deceleration time per segment (s).
        blend_time: f64,
    },
    /// The same quintic time law of `duration` (s) on every segment.
    Quintic {
        /// Per-segment duration (s).
        duration: f64,
    },
    /// One time law per segment.
    Laws(Vec<TimeLaw>),
}

/// Straight segments between waypoints, stopping at every corner.
#[derive(Debug, Clone, PartialEq)]
pub struct Polyline {
    segments: Vec<LinePath>,
    /// Start time of each segment; `starts[i+1] = starts[i] + T_i`.
    starts: Vec<f64>,
    duration: f64,
}

impl Polyline {
    /// Rest-to-rest segments through `waypoints` (at least two; consecutive
    /// points distinct). A closed loop repeats the first point at the end.
    pub fn stop_at_corners(
        waypoints: &[Vector3<f64>],
        timing: SegmentTiming,
    ) -> Result<Self, TrajectoryError> {
        if waypoints.len() < 2 {
            return Err(TrajectoryError::TooFewPoints {
                what: "polyline waypoints",
                got: waypoints.len(),
                need: 2,
            });
        }
        for w in waypoints {
            finite3("polyline waypoint", w)?;
        }
        let n = waypoints.len() - 1;
        if let SegmentTiming::Laws(laws) = &timing {
            if laws.len() != n {
                return Err(TrajectoryError::DimensionMismatch {
                    what: "polyline time laws",
                    expected: n,
                    got: laws.len(),
                });
            }
        }
        let mut segments = Vec::with_capacity(n);
        let mut starts = Vec::with_capacity(n);
        let mut t = 0.0;
        for i in 0..n {
            let (a, b) = (waypoints[i], waypoints[i + 1]);
            let length = (b - a).norm();
            if length <= f64::EPSILON * (1.0 + a.norm()) {
                return Err(TrajectoryError::ZeroLength { segment: i });
            }
            let law = match &timing {
                SegmentTiming::Speed { speed, blend_time } => {
                    TimeLaw::trapezoidal_for_speed(length, *speed, *blend_time)?
                }
                SegmentTiming::Quintic { duration } => TimeLaw::quintic(*duration)?,
                SegmentTiming::Laws(laws) => laws[i],
            };
            let seg = LinePath::new(a, b, law).map_err(|e| match e {
                TrajectoryError::ZeroLength { .. } => TrajectoryError::ZeroLength { segment: i },
                other => other,
            })?;
            starts.push(t);
            t += seg.duration();
            segments.push(seg);
        }
        Ok(Polyline {
            segments,
            starts,
            duration: t,
        })
    }

    /// Number of segments.
    pub fn segment_count(&self) -> usize {
        self.segments.len()
    }

    /// The segments.
    pub fn segments(&self) -> &[LinePath] {
        &self.segments
    }

    /// Start time of each segment (s).
    pub fn segment_starts(&self) -> &[f64] {
        &self.starts
    }

    /// Index of the segment active at `t` (a corner time belongs to the
    /// segment that starts there; clamped to the first/last segment).
    pub fn segment_at(&self, t: f64) -> usize {
        // starts is sorted; partition_point counts starts <= t.
        let k = self.starts.partition_point(|&s| s <= t);
        k.saturating_sub(1).min(self.segments.len() - 1)
    }
}

impl CartesianTrajectory for Polyline {
    fn duration(&self) -> f64 {
        self.duration
    }
    fn sample(&self, t: f64) -> CartesianSample {
        let i = self.segment_at(t);
        self.segments[i].sample(t - self.starts[i])
    }
}
