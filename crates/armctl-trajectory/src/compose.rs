//! Composition of paths. Cartesian: holding still, running a path
//! backwards, time scaling, and sequences (move, hold, come back, repeat);
//! Koivo–Guo runs are the move followed by a hold for as long as the move
//! took. Joint space: a set-point, a hold after a profile. Both traits are
//! implemented for `Arc`, `Box` and `&` of any implementor, so shared and
//! boxed paths compose like owned ones.

use crate::error::{finite, positive, TrajectoryError};
use crate::sample::{CartesianSample, CartesianTrajectory, JointSample, JointTrajectory};
use std::fmt;
use std::sync::Arc;

/// A shareable, thread-safe Cartesian path.
pub type SharedPath = Arc<dyn CartesianTrajectory + Send + Sync>;

/// Position gap (m) above which consecutive sequence parts are rejected.
pub const CONTINUITY_TOLERANCE: f64 = 1e-9;

/// Runs `path`, then holds its end point at rest for `hold_time` s.
#[derive(Debug, Clone, PartialEq)]
pub struct Hold<P> {
    path: P,
    hold_time: f64,
}

impl<P: CartesianTrajectory> Hold<P> {
    /// `path` followed by `hold_time` ≥ 0 s at rest at its end.
    pub fn new(path: P, hold_time: f64) -> Result<Self, TrajectoryError> {
        if !hold_time.is_finite() {
            return Err(TrajectoryError::NonFinite { what: "hold time" });
        }
        if hold_time < 0.0 {
            return Err(TrajectoryError::NotPositive {
                what: "hold time",
                value: hold_time,
            });
        }
        Ok(Hold { path, hold_time })
    }
    /// Holds for as long as the move takes (total = 2 × move duration).
    pub fn as_long_as_move(path: P) -> Self {
        let hold_time = path.duration();
        Hold { path, hold_time }
    }
    /// The wrapped path.
    pub fn path(&self) -> &P {
        &self.path
    }
    /// Time at which the hold starts (s).
    pub fn move_duration(&self) -> f64 {
        self.path.duration()
    }
}

impl<P: CartesianTrajectory> CartesianTrajectory for Hold<P> {
    fn duration(&self) -> f64 {
        self.path.duration() + self.hold_time
    }
    fn sample(&self, t: f64) -> CartesianSample {
        let end = self.path.duration();
        if t > end {
            at_rest(self.path.sample(end))
        } else {
            self.path.sample(t)
        }
    }
}

/// `path` run backwards: p(T − t), velocity negated.
#[derive(Debug, Clone, PartialEq)]
pub struct Reversed<P> {
    path: P,
}

impl<P: CartesianTrajectory> Reversed<P> {
    /// Reverses `path`.
    pub fn new(path: P) -> Self {
        Reversed { path }
    }
}

impl<P: CartesianTrajectory> CartesianTrajectory for Reversed<P> {
    fn duration(&self) -> f64 {
        self.path.duration()
    }
    fn sample(&self, t: f64) -> CartesianSample {
        let d = self.path.duration();
        let mut s = self.path.sample(d - t.clamp(0.0, d));
        if t < 0.0 || t > d {
            return at_rest(s);
        }
        s.velocity = -s.velocity;
        s.angular_velocity = -s.angular_velocity;
        s
    }
}

/// A point (and orientation) held for a duration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stationary {
    sample: CartesianSample,
    duration: f64,
}

impl Stationary {
    /// Holds `sample`'s position and orientation (velocities dropped) for
    /// `duration` > 0 s.
    pub fn new(sample: CartesianSample, duration: f64) -> Result<Self, TrajectoryError> {
        positive("stationary duration", duration)?;
        if !sample.position.iter().all(|x| x.is_finite()) {
            return Err(TrajectoryError::NonFinite {
                what: "stationary position",
            });
        }
        Ok(Stationary {
            sample: at_rest(sample),
            duration,
        })
    }
}

impl CartesianTrajectory for Stationary {
    fn duration(&self) -> f64 {
        self.duration
    }
    fn sample(&self, _t: f64) -> CartesianSample {
        self.sample
    }
}

fn at_rest(mut s: CartesianSample) -> CartesianSample {
    s.velocity = nalgebra::Vector3::zeros();
    s.acceleration = nalgebra::Vector3::zeros();
    s.angular_velocity = nalgebra::Vector3::zeros();
    s.angular_acceleration = nalgebra::Vector3::zeros();
    s
}

/// Paths run one after the other; each part starts where the previous one
/// ends (checked to [`CONTINUITY_TOLERANCE`]).
#[derive(Clone)]
pub struct Sequence {
    parts: Vec<SharedPath>,
    starts: Vec<f64>,
    duration: f64,
}

impl fmt::Debug for Sequence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Sequence")
            .field("starts", &self.starts)
            .field("duration", &self.duration)
            .finish_non_exhaustive()
    }
}

impl Sequence {
    /// The parts in order (at least one).
    pub fn new(parts: Vec<SharedPath>) -> Result<Self, TrajectoryError> {
        if parts.is_empty() {
            return Err(TrajectoryError::TooFewPoints {
                what: "sequence parts",
                got: 0,
                need: 1,
            });
        }
        let mut starts = Vec::with_capacity(parts.len());
        let mut t = 0.0;
        for (i, p) in parts.iter().enumerate() {
            let d = p.duration();
            positive("sequence part duration", d)?;
            if i > 0 {
                let prev = &parts[i - 1];
                let gap = (prev.sample(prev.duration()).position - p.sample(0.0).position).norm();
                if gap.is_nan() || gap > CONTINUITY_TOLERANCE {
                    return Err(TrajectoryError::Discontinuous { part: i, gap });
                }
            }
            starts.push(t);
            t += d;
        }
        Ok(Sequence {
            parts,
            starts,
            duration: t,
        })
    }

    /// `repeats` × (out, hold, back, hold), holding `hold_time` s (0 = no
    /// hold) at each end. `path` should be rest-to-rest.
    pub fn out_and_back<P>(path: P, repeats: usize, hold_time: f64) -> Result<Self, TrajectoryError>
    where
        P: CartesianTrajectory + Clone + Send + Sync + 'static,
    {
        if repeats == 0 {
            return Err(TrajectoryError::TooFewPoints {
                what: "out-and-back repeats",
                got: 0,
                need: 1,
            });
        }
        let out: SharedPath = Arc::new(path.clone());
        let back: SharedPath = Arc::new(Reversed::new(path.clone()));
        let mut parts: Vec<SharedPath> = Vec::with_capacity(4 * repeats);
        for _ in 0..repeats {
            parts.push(out.clone());
            if hold_time > 0.0 {
                parts.push(Arc::new(Stationary::new(
                    path.sample(path.duration()),
                    hold_time,
                )?));
            }
            parts.push(back.clone());
            if hold_time > 0.0 {
                parts.push(Arc::new(Stationary::new(path.sample(0.0), hold_time)?));
            }
        }
        Sequence::new(parts)
    }

    /// Index of the part active at `t`.
    pub fn part_at(&self, t: f64) -> usize {
        let k = self.starts.partition_point(|&s| s <= t);
        k.saturating_sub(1).min(self.parts.len() - 1)
    }

    /// Start time of each part (s).
    pub fn part_starts(&self) -> &[f64] {
        &self.starts
    }
}

impl CartesianTrajectory for Sequence {
    fn duration(&self) -> f64 {
        self.duration
    }
    fn sample(&self, t: f64) -> CartesianSample {
        let i = self.part_at(t);
        let s = self.parts[i].sample(t - self.starts[i]);
        if t > self.duration {
            at_rest(s)
        } else {
            s
        }
    }
}

impl<T: CartesianTrajectory + ?Sized> CartesianTrajectory for Arc<T> {
    fn duration(&self) -> f64 {
        (**self).duration()
    }
    fn sample(&self, t: f64) -> CartesianSample {
        (**self).sample(t)
    }
}

impl<T: CartesianTrajectory + ?Sized> CartesianTrajectory for Box<T> {
    fn duration(&self) -> f64 {
        (**self).duration()
    }
    fn sample(&self, t: f64) -> CartesianSample {
        (**self).sample(t)
    }
}

impl<T: CartesianTrajectory + ?Sized> CartesianTrajectory for &T {
    fn duration(&self) -> f64 {
        (**self).duration()
    }
    fn sample(&self, t: f64) -> CartesianSample {
        (**self).sample(t)
    }
}

impl<T: JointTrajectory + ?Sized> JointTrajectory for Arc<T> {
    fn dof(&self) -> usize {
        (**self).dof()
    }
    fn duration(&self) -> f64 {
        (**self).duration()
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) {
        (**self).sample_into(t, out)
    }
}

impl<T: JointTrajectory + ?Sized> JointTrajectory for Box<T> {
    fn dof(&self) -> usize {
        (**self).dof()
    }
    fn duration(&self) -> f64 {
        (**self).duration()
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) {
        (**self).sample_into(t, out)
    }
}

impl<T: JointTrajectory + ?Sized> JointTrajectory for &T {
    fn dof(&self) -> usize {
        (**self).dof()
    }
    fn duration(&self) -> f64 {
        (**self).duration()
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) {
        (**self).sample_into(t, out)
    }
}

/// A Cartesian path run `scale` times slower (`scale` < 1: faster):
/// `p_s(t) = p(t/scale)`, velocities ÷ scale, accelerations ÷ scale².
#[derive(Debug, Clone, PartialEq)]
pub struct TimeScaled<P> {
    inner: P,
    scale: f64,
}

impl<P: CartesianTrajectory> TimeScaled<P> {
    /// `inner` stretched in time by `scale` > 0.
    pub fn new(inner: P, scale: f64) -> Result<Self, TrajectoryError> {
        positive("time scale", scale)?;
        Ok(TimeScaled { inner, scale })
    }
}

impl<P: CartesianTrajectory> CartesianTrajectory for TimeScaled<P> {
    fn duration(&self) -> f64 {
        self.inner.duration() * self.scale
    }
    fn sample(&self, t: f64) -> CartesianSample {
        let mut s = self.inner.sample(t / self.scale);
        let k = 1.0 / self.scale;
        s.velocity *= k;
        s.acceleration *= k * k;
        s.angular_velocity *= k;
        s.angular_acceleration *= k * k;
        s
    }
}

/// Peak hand speed of a path, sampled at 2000 points over its duration (m/s).
pub fn peak_speed(p: &dyn CartesianTrajectory) -> f64 {
    let d = p.duration();
    (0..=2000)
        .map(|k| p.sample(d * k as f64 / 2000.0).velocity.norm())
        .fold(0.0, f64::max)
}

/// A constant joint set-point (regulation), at rest; its duration is 0.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSetpoint {
    q: Vec<f64>,
}

impl JointSetpoint {
    /// The set-point `q` (finite).
    pub fn new(q: Vec<f64>) -> Result<Self, TrajectoryError> {
        for &x in &q {
            finite("set-point", x)?;
        }
        Ok(JointSetpoint { q })
    }
    /// The target positions.
    pub fn target(&self) -> &[f64] {
        &self.q
    }
}

impl JointTrajectory for JointSetpoint {
    fn dof(&self) -> usize {
        self.q.len()
    }
    fn duration(&self) -> f64 {
        0.0
    }
    fn sample_into(&self, _t: f64, out: &mut JointSample) {
        for (i, &v) in self.q.iter().enumerate() {
            out.q[i] = v;
            out.qd[i] = 0.0;
            out.qdd[i] = 0.0;
        }
    }
}

/// A joint trajectory followed by a hold of its end for `hold_time` s: the
/// joint counterpart of [`Hold`] (every joint trajectory holds its end
/// after its duration; this one reports the longer duration).
#[derive(Debug, Clone, PartialEq)]
pub struct HoldJoint<J> {
    inner: J,
    hold_time: f64,
}

impl<J: JointTrajectory> HoldJoint<J> {
    /// `inner`, then `hold_time` ≥ 0 s at rest at its end.
    pub fn new(inner: J, hold_time: f64) -> Result<Self, TrajectoryError> {
        finite("hold time", hold_time)?;
        if hold_time < 0.0 {
            return Err(TrajectoryError::NotPositive {
                what: "hold time",
                value: hold_time,
            });
        }
        Ok(HoldJoint { inner, hold_time })
    }
}

impl<J: JointTrajectory> JointTrajectory for HoldJoint<J> {
    fn dof(&self) -> usize {
        self.inner.dof()
    }
    fn duration(&self) -> f64 {
        self.inner.duration() + self.hold_time
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) {
        self.inner.sample_into(t, out)
    }
}
