//! Joint-limit monitoring of the *simulated* state: every plant step, each
//! joint position is compared with the model's limits, and every excursion
//! is kept (first time, worst value, how long). By default the simulator
//! does not enforce joint stops (optional ones: [`crate::stops`]); this is
//! what reports a run that wanders outside them, or how far a stopped joint
//! still penetrates ([`JointLimitMonitor::status`] says where each joint is now).
//!
//! Allocation-free after construction: [`JointLimitMonitor::observe`] runs
//! inside the runner's step loop.

use armctl_dynamics::Model;

/// Where a joint is relative to its limits after the last observation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LimitStatus {
    /// Inside `[lower, upper]`.
    Inside,
    /// Below the lower limit by this much (rad or m, > 0).
    BelowLower(f64),
    /// Above the upper limit by this much (rad or m, > 0).
    AboveUpper(f64),
}

/// One joint's time outside its limits over a run (all excursions of that
/// joint merged: first entry, worst point, total count).
#[derive(Debug, Clone, PartialEq)]
pub struct LimitExcursion {
    /// Joint index (0-based).
    pub joint: usize,
    /// Joint name.
    pub name: String,
    /// Lower limit (rad or m).
    pub lower: f64,
    /// Upper limit (rad or m).
    pub upper: f64,
    /// First observation outside the limits (s).
    pub first_time: f64,
    /// Last observation outside the limits (s).
    pub last_time: f64,
    /// The position furthest outside (rad or m).
    pub worst_value: f64,
    /// When it was reached (s).
    pub worst_time: f64,
    /// How far outside that is (rad or m, > 0).
    pub worst_violation: f64,
    /// Observations (plant steps) outside the limits.
    pub steps_outside: u64,
    /// Observations in all (so `steps_outside / steps_observed` is the
    /// fraction of the run spent outside).
    pub steps_observed: u64,
    /// Whether the plant had joint stops on ([`JointLimitMonitor::with_stops`]):
    /// then an excursion is the stop's penetration, else a joint running
    /// free past its limit. Changes only the message.
    pub stops: bool,
}

impl std::fmt::Display for LimitExcursion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "joint {} `{}` left its limits [{:.4}, {:.4}] at t = {:.3} s and was outside for {} of {} steps \
             (last at t = {:.3} s; worst {:.4} at t = {:.3} s, {:.4} beyond); {}",
            self.joint,
            self.name,
            self.lower,
            self.upper,
            self.first_time,
            self.steps_outside,
            self.steps_observed,
            self.last_time,
            self.worst_value,
            self.worst_time,
            self.worst_violation,
            if self.stops {
                "the plant's joint stops (a spring-damper) let it penetrate this far"
            } else {
                "the plant does not enforce joint limits"
            }
        )
    }
}

#[derive(Debug, Clone, Copy)]
struct Track {
    status: LimitStatus,
    first_time: f64,
    last_time: f64,
    worst_value: f64,
    worst_time: f64,
    worst_violation: f64,
    steps_outside: u64,
}

impl Track {
    const NEW: Track = Track {
        status: LimitStatus::Inside,
        first_time: f64::NAN,
        last_time: f64::NAN,
        worst_value: f64::NAN,
        worst_time: f64::NAN,
        worst_violation: 0.0,
        steps_outside: 0,
    };
}

/// Watches joint positions against `[lower, upper]` per joint.
#[derive(Debug, Clone)]
pub struct JointLimitMonitor {
    names: Vec<String>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    tracks: Vec<Track>,
    observed: u64,
    stops: bool,
}

impl JointLimitMonitor {
    /// The limits of `model`'s joints (infinite limits never trigger).
    pub fn for_model(model: &Model) -> Self {
        let joints = model.joints();
        JointLimitMonitor {
            names: joints.iter().map(|j| j.name.clone()).collect(),
            lower: joints.iter().map(|j| j.limits.lower).collect(),
            upper: joints.iter().map(|j| j.limits.upper).collect(),
            tracks: vec![Track::NEW; joints.len()],
            observed: 0,
            stops: false,
        }
    }

    /// Says whether the watched plant has joint stops on (the default:
    /// off), for the excursions' message only.
    pub fn with_stops(mut self, stops: bool) -> Self {
        self.stops = stops;
        self
    }

    /// Number of joints watched.
    pub fn dof(&self) -> usize {
        self.lower.len()
    }

    /// Compares `q` (one entry per joint; extra entries are ignored, missing
    /// ones are not checked) with the limits at time `t`. Allocation-free.
    pub fn observe(&mut self, t: f64, q: &[f64]) {
        self.observed += 1;
        for (j, (&x, track)) in q.iter().zip(self.tracks.iter_mut()).enumerate() {
            let (lo, hi) = (self.lower[j], self.upper[j]);
            let status = if x < lo {
                LimitStatus::BelowLower(lo - x)
            } else if x > hi {
                LimitStatus::AboveUpper(x - hi)
            } else {
                LimitStatus::Inside
            };
            track.status = status;
            let by = match status {
                LimitStatus::Inside => continue,
                LimitStatus::BelowLower(d) | LimitStatus::AboveUpper(d) => d,
            };
            if track.steps_outside == 0 {
                track.first_time = t;
            }
            track.steps_outside += 1;
            track.last_time = t;
            if by > track.worst_violation {
                track.worst_violation = by;
                track.worst_value = x;
                track.worst_time = t;
            }
        }
    }

    /// Where joint `joint` was at the last observation (`Inside` before any,
    /// or for an index out of range).
    pub fn status(&self, joint: usize) -> LimitStatus {
        self.tracks.get(joint).map_or(LimitStatus::Inside, |t| t.status)
    }

    /// The largest distance any joint went beyond a limit (rad or m; 0 when
    /// none did).
    pub fn max_violation(&self) -> f64 {
        self.tracks.iter().map(|t| t.worst_violation).fold(0.0, f64::max)
    }

    /// True if no joint has left its limits.
    pub fn is_clean(&self) -> bool {
        self.tracks.iter().all(|t| t.steps_outside == 0)
    }

    /// One entry per joint that left its limits, in joint order.
    pub fn excursions(&self) -> Vec<LimitExcursion> {
        self.tracks
            .iter()
            .enumerate()
            .filter(|(_, t)| t.steps_outside > 0)
            .map(|(j, t)| LimitExcursion {
                joint: j,
                name: self.names[j].clone(),
                lower: self.lower[j],
                upper: self.upper[j],
                first_time: t.first_time,
                last_time: t.last_time,
                worst_value: t.worst_value,
                worst_time: t.worst_time,
                worst_violation: t.worst_violation,
                steps_outside: t.steps_outside,
                steps_observed: self.observed,
                stops: self.stops,
            })
            .collect()
    }

    /// Forgets every observation (for a new run with the same model).
    pub fn reset(&mut self) {
        self.tracks.fill(Track::NEW);
        self.observed = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use armctl_dynamics::robots;

    #[test]
    fn inside_the_limits_nothing_is_reported() {
        let model = robots::puma560();
        let mut m = JointLimitMonitor::for_model(&model);
        for k in 0..100 {
            m.observe(k as f64 * 0.01, &[0.1, 0.5, -1.0, 0.0, 0.3, 0.0]);
        }
        assert!(m.is_clean());
        assert_eq!(m.max_violation(), 0.0);
        assert!(m.excursions().is_empty());
        assert_eq!(m.status(0), LimitStatus::Inside);
    }

    #[test]
    fn an_excursion_keeps_first_time_worst_point_and_duration() {
        // PUMA joint 1: ±160°.
        let model = robots::puma560();
        let upper = model.joints()[0].limits.upper;
        let mut m = JointLimitMonitor::for_model(&model);
        let mut q = [0.0, 0.5, -1.0, 0.0, 0.3, 0.0];
        let samples = [
            upper - 0.1,
            upper + 0.2,
            upper + 0.5,
            upper + 0.3,
            upper - 0.2,
            upper + 0.1,
        ];
        for (k, x) in samples.iter().enumerate() {
            q[0] = *x;
            m.observe(k as f64, &q);
        }
        let e = m.excursions();
        assert_eq!(e.len(), 1);
        let e = &e[0];
        assert_eq!(e.joint, 0);
        assert_eq!(e.first_time, 1.0);
        assert_eq!(e.last_time, 5.0);
        assert_eq!(e.steps_outside, 4);
        assert_eq!(e.steps_observed, 6);
        assert_eq!(e.worst_time, 2.0);
        assert!((e.worst_value - (upper + 0.5)).abs() < 1e-15);
        assert!((e.worst_violation - 0.5).abs() < 1e-12);
        assert!((m.max_violation() - 0.5).abs() < 1e-12);
        assert!(matches!(m.status(0), LimitStatus::AboveUpper(d) if (d - 0.1).abs() < 1e-12));
        // joints from 0, as in the log and every other message (docs/decisions.md)
        assert!(e.to_string().contains("joint 0 `link1`"), "{e}");
        assert!(
            e.to_string().ends_with("the plant does not enforce joint limits"),
            "{e}"
        );
        let stopped = JointLimitMonitor::for_model(&model).with_stops(true);
        let mut stopped = stopped;
        stopped.observe(0.0, &[upper + 0.01, 0.5, -1.0, 0.0, 0.3, 0.0]);
        let text = stopped.excursions()[0].to_string();
        assert!(
            text.contains("joint stops") && !text.contains("does not enforce"),
            "{text}"
        );
        m.reset();
        assert!(m.is_clean());
    }

    #[test]
    fn below_the_lower_limit_of_a_prismatic_joint_in_metres() {
        // Stanford joint 3: 0.3048–1.27 m.
        let model = robots::stanford();
        let mut m = JointLimitMonitor::for_model(&model);
        m.observe(0.0, &[0.0, 0.0, 0.176, 0.0, 0.0, 0.0]);
        assert!(matches!(m.status(2), LimitStatus::BelowLower(d) if (d - (0.3048 - 0.176)).abs() < 1e-12));
        assert!((m.max_violation() - (0.3048 - 0.176)).abs() < 1e-12);
    }
}
