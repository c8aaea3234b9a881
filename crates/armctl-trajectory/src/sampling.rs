//! The discrete sequence a controller with period T consumes: times
//! t_k = k T for k = 0..=N, N = ⌈duration / T⌉, so the last sample is at or
//! just after the end (where every path holds its end point). Times are
//! computed as `k as f64 * T`, never accumulated, so they do not drift.

use crate::error::{positive, TrajectoryError};
use crate::sample::{CartesianSample, CartesianTrajectory, JointSample, JointTrajectory};

/// Sample times for a period and a duration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleClock {
    period: f64,
    steps: usize,
}

impl SampleClock {
    /// Clock covering [0, `duration`] with period `period` (both > 0).
    pub fn new(period: f64, duration: f64) -> Result<Self, TrajectoryError> {
        positive("sample period", period)?;
        if !duration.is_finite() || duration < 0.0 {
            return Err(TrajectoryError::OutOfRange {
                what: "duration",
                value: duration,
                expected: "finite and non-negative",
            });
        }
        // Guard against N being off by one from rounding (0.6 / 0.002 = 299.999…).
        let ratio = duration / period;
        let steps = (ratio - 1e-9 * ratio.max(1.0)).ceil().max(0.0) as usize;
        Ok(SampleClock { period, steps })
    }
    /// The period T (s).
    pub fn period(&self) -> f64 {
        self.period
    }
    /// Number of samples (N + 1).
    pub fn len(&self) -> usize {
        self.steps + 1
    }
    /// Always false (there is at least the sample at t = 0).
    pub fn is_empty(&self) -> bool {
        false
    }
    /// t_k = k T.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.period
    }
    /// Iterator over (k, t_k).
    pub fn times(&self) -> impl ExactSizeIterator<Item = (usize, f64)> + '_ {
        (0..self.len()).map(move |k| (k, self.time(k)))
    }
}

/// Iterator over the Cartesian samples of a path at a fixed period.
#[derive(Debug, Clone)]
pub struct CartesianSamples<'a, P: ?Sized> {
    path: &'a P,
    clock: SampleClock,
    next: usize,
}

impl<'a, P: CartesianTrajectory + ?Sized> CartesianSamples<'a, P> {
    /// Samples `path` every `period` s over its duration.
    pub fn new(path: &'a P, period: f64) -> Result<Self, TrajectoryError> {
        Ok(CartesianSamples {
            path,
            clock: SampleClock::new(period, path.duration())?,
            next: 0,
        })
    }
    /// The clock.
    pub fn clock(&self) -> SampleClock {
        self.clock
    }
}

impl<P: CartesianTrajectory + ?Sized> Iterator for CartesianSamples<'_, P> {
    type Item = (f64, CartesianSample);
    fn next(&mut self) -> Option<Self::Item> {
        if self.next >= self.clock.len() {
            return None;
        }
        let t = self.clock.time(self.next);
        self.next += 1;
        Some((t, self.path.sample(t)))
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.clock.len() - self.next;
        (n, Some(n))
    }
}

impl<P: CartesianTrajectory + ?Sized> ExactSizeIterator for CartesianSamples<'_, P> {}

/// A joint trajectory tabulated at a fixed period (one allocation, up front).
#[derive(Debug, Clone, PartialEq)]
pub struct JointTable {
    /// The clock the table was sampled on.
    pub clock: SampleClock,
    /// Samples in time order, `samples[k]` at `clock.time(k)`.
    pub samples: Vec<JointSample>,
}

impl JointTable {
    /// Tabulates `traj` every `period` s.
    pub fn new<J: JointTrajectory + ?Sized>(traj: &J, period: f64) -> Result<Self, TrajectoryError> {
        let clock = SampleClock::new(period, traj.duration())?;
        let samples = clock
            .times()
            .map(|(_, t)| {
                let mut s = JointSample::zeros(traj.dof());
                traj.sample_into(t, &mut s);
                s
            })
            .collect();
        Ok(JointTable { clock, samples })
    }
}
