//! Scalar time laws s(t): rest-to-rest progress from 0 to 1 over a duration,
//! with exact first and second derivatives. Every Cartesian segment and
//! point-to-point joint profile in this crate is "geometry × time law".

use crate::error::{positive, TrajectoryError};

/// Progress along a segment at one instant: s ∈ [0, 1] and its derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Fraction of the segment covered.
    pub s: f64,
    /// ds/dt (1/s).
    pub sd: f64,
    /// d²s/dt² (1/s²).
    pub sdd: f64,
}

/// A rest-to-rest time law on [0, duration]: s(0) = 0, s(T) = 1, ṡ = 0 at both
/// ends. Before 0 it is 0, after T it is 1, at rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeLaw {
    /// Triangular speed profile: uniform acceleration from rest to the peak
    /// speed at `peak_time`, then uniform deceleration to rest at `duration`
    /// (Koivo–Guo trajectory 1: T = 0.6 s, peak at 0.33 s). Peak ṡ = 2/T.
    Triangular {
        /// Total time (s).
        duration: f64,
        /// Time of peak speed, 0 < t_p < T (s).
        peak_time: f64,
    },
    /// Trapezoidal speed profile: uniform acceleration for `accel_time`,
    /// constant speed, uniform deceleration for `decel_time`.
    /// Peak ṡ = 1 / (T − (t_a + t_d)/2).
    Trapezoidal {
        /// Total time (s).
        duration: f64,
        /// Acceleration phase (s).
        accel_time: f64,
        /// Deceleration phase (s).
        decel_time: f64,
    },
    /// Quintic s = 10τ³ − 15τ⁴ + 6τ⁵ (τ = t/T): zero velocity and
    /// acceleration at both ends. Peak ṡ = 15/(8T).
    Quintic {
        /// Total time (s).
        duration: f64,
    },
    /// Constant speed s = t/T (not rest-to-rest: ṡ jumps at the ends). Used
    /// for closed curves traversed at a uniform speed inside a sequence.
    Linear {
        /// Total time (s).
        duration: f64,
    },
}

impl Progress {
    /// Constant acceleration `a` from rest at s = 0, `t` after the start.
    fn accelerating(a: f64, t: f64) -> Progress {
        Progress {
            s: 0.5 * a * t * t,
            sd: a * t,
            sdd: a,
        }
    }
    /// Constant deceleration `a` to rest at s = 1, `r` before the end.
    fn decelerating(a: f64, r: f64) -> Progress {
        Progress {
            s: 1.0 - 0.5 * a * r * r,
            sd: a * r,
            sdd: -a,
        }
    }
}

impl TimeLaw {
    /// Triangular profile; errors unless 0 < `peak_time` < `duration`.
    pub fn triangular(duration: f64, peak_time: f64) -> Result<Self, TrajectoryError> {
        positive("duration", duration)?;
        positive("peak_time", peak_time)?;
        if peak_time >= duration {
            return Err(TrajectoryError::OutOfRange {
                what: "peak_time",
                value: peak_time,
                expected: "0 < peak_time < duration",
            });
        }
        Ok(TimeLaw::Triangular { duration, peak_time })
    }

    /// Symmetric trapezoid; errors unless 0 < 2·`blend_time` ≤ `duration`.
    pub fn trapezoidal(duration: f64, blend_time: f64) -> Result<Self, TrajectoryError> {
        Self::trapezoidal_asymmetric(duration, blend_time, blend_time)
    }

    /// Trapezoid with separate acceleration and deceleration times.
    pub fn trapezoidal_asymmetric(
        duration: f64,
        accel_time: f64,
        decel_time: f64,
    ) -> Result<Self, TrajectoryError> {
        positive("duration", duration)?;
        positive("accel_time", accel_time)?;
        positive("decel_time", decel_time)?;
        if accel_time + decel_time > duration * (1.0 + 1e-12) {
            return Err(TrajectoryError::OutOfRange {
                what: "accel_time + decel_time",
                value: accel_time + decel_time,
                expected: "at most the duration",
            });
        }
        Ok(TimeLaw::Trapezoidal {
            duration,
            accel_time,
            decel_time: decel_time.min(duration - accel_time),
        })
    }

    /// Trapezoid covering `length` at cruise speed `speed` with symmetric
    /// blends of `blend_time`: T = length/speed + blend_time. A segment too
    /// short to reach `speed` (length < speed · blend_time) gets a symmetric
    /// triangle with the same acceleration speed/blend_time instead, so
    /// `speed` is never exceeded: T = 2 √(length · blend_time / speed).
    pub fn trapezoidal_for_speed(length: f64, speed: f64, blend_time: f64) -> Result<Self, TrajectoryError> {
        positive("length", length)?;
        positive("speed", speed)?;
        positive("blend_time", blend_time)?;
        if length < speed * blend_time {
            let duration = 2.0 * (length * blend_time / speed).sqrt();
            return Self::triangular(duration, 0.5 * duration);
        }
        Self::trapezoidal(length / speed + blend_time, blend_time)
    }

    /// Quintic profile.
    pub fn quintic(duration: f64) -> Result<Self, TrajectoryError> {
        positive("duration", duration)?;
        Ok(TimeLaw::Quintic { duration })
    }

    /// Constant-speed law.
    pub fn linear(duration: f64) -> Result<Self, TrajectoryError> {
        positive("duration", duration)?;
        Ok(TimeLaw::Linear { duration })
    }

    /// Total time (s).
    pub fn duration(&self) -> f64 {
        match *self {
            TimeLaw::Triangular { duration, .. }
            | TimeLaw::Trapezoidal { duration, .. }
            | TimeLaw::Quintic { duration }
            | TimeLaw::Linear { duration } => duration,
        }
    }

    /// Peak ṡ over the profile (1/s).
    pub fn peak_rate(&self) -> f64 {
        match *self {
            TimeLaw::Triangular { duration, .. } => 2.0 / duration,
            TimeLaw::Trapezoidal {
                duration,
                accel_time,
                decel_time,
            } => 1.0 / (duration - 0.5 * (accel_time + decel_time)),
            TimeLaw::Quintic { duration } => 15.0 / (8.0 * duration),
            TimeLaw::Linear { duration } => 1.0 / duration,
        }
    }

    /// True when ṡ = 0 at both ends.
    pub fn is_rest_to_rest(&self) -> bool {
        !matches!(self, TimeLaw::Linear { .. })
    }

    /// s, ṡ, s̈ at time `t` (clamped outside [0, T], at rest there).
    pub fn eval(&self, t: f64) -> Progress {
        let big_t = self.duration();
        if t <= 0.0 {
            return Progress {
                s: 0.0,
                sd: 0.0,
                sdd: 0.0,
            };
        }
        if t >= big_t {
            return Progress {
                s: 1.0,
                sd: 0.0,
                sdd: 0.0,
            };
        }
        match *self {
            TimeLaw::Triangular { duration, peak_time } => {
                let v = 2.0 / duration;
                let a1 = v / peak_time;
                let a2 = v / (duration - peak_time);
                if t < peak_time {
                    Progress::accelerating(a1, t)
                } else {
                    Progress::decelerating(a2, duration - t)
                }
            }
            TimeLaw::Trapezoidal {
                duration,
                accel_time,
                decel_time,
            } => {
                let v = 1.0 / (duration - 0.5 * (accel_time + decel_time));
                let a1 = v / accel_time;
                let a2 = v / decel_time;
                if t < accel_time {
                    Progress::accelerating(a1, t)
                } else if t <= duration - decel_time {
                    Progress {
                        s: 0.5 * v * accel_time + v * (t - accel_time),
                        sd: v,
                        sdd: 0.0,
                    }
                } else {
                    Progress::decelerating(a2, duration - t)
                }
            }
            TimeLaw::Quintic { duration } => {
                let tau = t / duration;
                let t2 = tau * tau;
                let t3 = t2 * tau;
                Progress {
                    s: t3 * (10.0 - 15.0 * tau + 6.0 * t2),
                    sd: 30.0 * t2 * (1.0 - tau) * (1.0 - tau) / duration,
                    sdd: 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (duration * duration),
                }
            }
            TimeLaw::Linear { duration } => Progress {
                s: t / duration,
                sd: 1.0 / duration,
                sdd: 0.0,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn koivo_guo_triangle_peak() {
        let law = TimeLaw::triangular(0.6, 0.33).unwrap();
        let p = law.eval(0.33);
        assert!((p.sd - 2.0 / 0.6).abs() < 1e-12);
        assert!((law.eval(0.6).s - 1.0).abs() < 1e-15);
        assert!(TimeLaw::triangular(0.6, 0.6).is_err());
        assert!(TimeLaw::triangular(0.0, 0.3).is_err());
        assert!(TimeLaw::triangular(f64::NAN, 0.3).is_err());
    }

    #[test]
    fn trapezoid_continuity() {
        let law = TimeLaw::trapezoidal(2.0, 0.5).unwrap();
        let a = law.eval(0.5 - 1e-9);
        let b = law.eval(0.5 + 1e-9);
        assert!((a.s - b.s).abs() < 1e-8 && (a.sd - b.sd).abs() < 1e-8);
        assert!(TimeLaw::trapezoidal(1.0, 0.6).is_err());
    }
}
