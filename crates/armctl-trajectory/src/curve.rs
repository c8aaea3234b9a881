//! Arbitrary parametric curves from closures (position, velocity,
//! acceleration as functions of the curve parameter), with a uniform time
//! scaling and an origin offset. Li–Han curve (17) is the named example.

use crate::error::{finite3, positive, TrajectoryError};
use crate::sample::{CartesianSample, CartesianTrajectory};
use nalgebra::Vector3;
use std::fmt;
use std::sync::Arc;

/// A curve-parameter → vector function (shared, thread-safe).
pub type CurveFn = Arc<dyn Fn(f64) -> Vector3<f64> + Send + Sync>;

/// A curve c(τ), τ ∈ [0, τ_end], run as p(t) = origin + c(k t) for
/// t ∈ [0, τ_end / k]: velocity k c'(k t), acceleration k² c''(k t). The
/// caller supplies c, c' and c'' (analytically, so there is no differencing);
/// the derivative-consistency tests check them against finite differences.
/// Outside [0, duration] the curve holds its end point at rest (at exactly
/// 0 and the duration it reports the curve's own velocity, which need not
/// be zero: curve (17) starts moving).
#[derive(Clone)]
pub struct ParametricCurve {
    position: CurveFn,
    velocity: CurveFn,
    acceleration: CurveFn,
    parameter_end: f64,
    rate: f64,
    origin: Vector3<f64>,
}

impl fmt::Debug for ParametricCurve {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ParametricCurve")
            .field("parameter_end", &self.parameter_end)
            .field("rate", &self.rate)
            .field("origin", &self.origin)
            .finish_non_exhaustive()
    }
}

impl ParametricCurve {
    /// A curve over τ ∈ [0, `parameter_end`] (seconds at rate 1). Checks that
    /// the closures return finite values at the start, the end and a few
    /// interior points.
    pub fn new(
        parameter_end: f64,
        position: impl Fn(f64) -> Vector3<f64> + Send + Sync + 'static,
        velocity: impl Fn(f64) -> Vector3<f64> + Send + Sync + 'static,
        acceleration: impl Fn(f64) -> Vector3<f64> + Send + Sync + 'static,
    ) -> Result<Self, TrajectoryError> {
        positive("curve duration", parameter_end)?;
        let curve = ParametricCurve {
            position: Arc::new(position),
            velocity: Arc::new(velocity),
            acceleration: Arc::new(acceleration),
            parameter_end,
            rate: 1.0,
            origin: Vector3::zeros(),
        };
        for i in 0..=8 {
            let tau = parameter_end * f64::from(i) / 8.0;
            finite3("curve position", &(curve.position)(tau))?;
            finite3("curve velocity", &(curve.velocity)(tau))?;
            finite3("curve acceleration", &(curve.acceleration)(tau))?;
        }
        Ok(curve)
    }

    /// Runs the curve `rate` times faster (rate > 1 shortens the duration).
    pub fn time_scaled(mut self, rate: f64) -> Result<Self, TrajectoryError> {
        positive("time-scaling rate", rate)?;
        self.rate *= rate;
        Ok(self)
    }

    /// Time-scales so that the peak hand speed equals `speed` (m/s).
    pub fn with_peak_speed(self, speed: f64) -> Result<Self, TrajectoryError> {
        positive("peak speed", speed)?;
        let current = self.peak_speed();
        positive("curve peak speed", current)?;
        self.time_scaled(speed / current)
    }

    /// Expresses the curve in a frame whose origin is at `origin` (world
    /// axes): every position is shifted by it.
    pub fn with_origin(mut self, origin: Vector3<f64>) -> Result<Self, TrajectoryError> {
        finite3("curve origin", &origin)?;
        self.origin = origin;
        Ok(self)
    }

    /// The origin offset (m).
    pub fn origin(&self) -> Vector3<f64> {
        self.origin
    }

    /// The time-scaling rate k.
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// Peak speed over the run (m/s): a 4001-point scan refined by golden
    /// section around the best grid point.
    pub fn peak_speed(&self) -> f64 {
        let end = self.parameter_end;
        let speed = |tau: f64| (self.velocity)(tau).norm() * self.rate;
        let n = 4000;
        let (mut best_i, mut best) = (0usize, f64::NEG_INFINITY);
        for i in 0..=n {
            let v = speed(end * i as f64 / n as f64);
            if v > best {
                best = v;
                best_i = i;
            }
        }
        let h = end / n as f64;
        let (mut a, mut b) = (
            (best_i as f64 - 1.0).max(0.0) * h,
            ((best_i + 1) as f64 * h).min(end),
        );
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..60 {
            let c = b - g * (b - a);
            let d = a + g * (b - a);
            if speed(c) > speed(d) {
                b = d;
            } else {
                a = c;
            }
        }
        best.max(speed(0.5 * (a + b)))
    }
}

impl CartesianTrajectory for ParametricCurve {
    fn duration(&self) -> f64 {
        self.parameter_end / self.rate
    }
    fn sample(&self, t: f64) -> CartesianSample {
        let k = self.rate;
        let tau = k * t;
        if tau < 0.0 || tau > self.parameter_end {
            let end = if tau < 0.0 { 0.0 } else { self.parameter_end };
            return CartesianSample::at_rest(self.origin + (self.position)(end));
        }
        CartesianSample {
            position: self.origin + (self.position)(tau),
            velocity: (self.velocity)(tau) * k,
            acceleration: (self.acceleration)(tau) * (k * k),
            ..CartesianSample::at_rest(self.origin)
        }
    }
}
