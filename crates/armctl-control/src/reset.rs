//! [`ResetSchedule`]: a controller that forgets — it calls the wrapped
//! controller's [`Controller::reset`] at given times, so an adaptive
//! controller restarts from its initial estimates there. The control-free
//! twin of a run with memory: the Koivo–Guo reproduction repeats a move
//! with the estimator kept across passes, and again reset at the start of
//! every pass, to measure what the estimates carried over (Koivo–Guo,
//! "memorises the parameter values along a trajectory").

use crate::interface::{ControlError, Controller, ControllerInfo, Measurement, Reference};

/// Resets `inner` the first time a sample's time reaches each of the
/// `times` (s, measurement clock). Everything else is `inner`'s; `step`
/// allocates nothing.
#[derive(Debug, Clone)]
pub struct ResetSchedule<C> {
    inner: C,
    times: Vec<f64>,
    next: usize,
    resets: usize,
}

impl<C: Controller> ResetSchedule<C> {
    /// Wraps `inner`; `times` must be finite and increasing (a reset at or
    /// before the first sample changes nothing: the controller starts from
    /// its initial state anyway).
    pub fn new(inner: C, times: Vec<f64>) -> Result<Self, ControlError> {
        let increasing = times.windows(2).all(|w| w[0] < w[1]);
        if !times.iter().all(|t| t.is_finite()) || !increasing {
            return Err(ControlError::InvalidParameter {
                name: "reset times".into(),
                reason: format!("must be finite and increasing, got {times:?}"),
            });
        }
        Ok(ResetSchedule {
            inner,
            times,
            next: 0,
            resets: 0,
        })
    }

    /// The wrapped controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }

    /// Resets done so far.
    pub fn resets(&self) -> usize {
        self.resets
    }
}

impl<C: Controller> Controller for ResetSchedule<C> {
    fn info(&self) -> &ControllerInfo {
        self.inner.info()
    }
    fn reset(&mut self) {
        self.inner.reset();
        self.next = 0;
        self.resets = 0;
    }
    fn step(
        &mut self,
        measurement: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        // Half a period of slack: sample times are k·T in floating point.
        let slack = 0.5 * self.inner.info().period();
        let mut due = false;
        while self.next < self.times.len() && measurement.t >= self.times[self.next] - slack {
            due = true;
            self.next += 1;
        }
        if due {
            self.inner.reset();
            self.resets += 1;
        }
        self.inner.step(measurement, reference, command)
    }
    fn applied(&mut self, applied: &[f64]) {
        self.inner.applied(applied)
    }
    fn parameter_names(&self) -> Vec<String> {
        self.inner.parameter_names()
    }
    fn parameters(&self, out: &mut [f64]) {
        self.inner.parameters(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interface::{Actuation, ReferenceKind};

    /// Counts steps since its last reset.
    struct Counter(f64, ControllerInfo);
    impl Counter {
        fn new() -> Self {
            let info =
                ControllerInfo::new("counter", 1, 0.01, ReferenceKind::Joint, Actuation::Torque).unwrap();
            Counter(0.0, info)
        }
    }
    impl Controller for Counter {
        fn info(&self) -> &ControllerInfo {
            &self.1
        }
        fn reset(&mut self) {
            self.0 = 0.0;
        }
        fn step(&mut self, _m: &Measurement, _r: &Reference, c: &mut [f64]) -> Result<(), ControlError> {
            self.0 += 1.0;
            c[0] = self.0;
            Ok(())
        }
    }

    #[test]
    fn resets_once_at_each_time() {
        let mut c = ResetSchedule::new(Counter::new(), vec![0.05, 0.12]).unwrap();
        let r = Reference {
            joint: None,
            cartesian: None,
        };
        let mut m = Measurement::zeros(1);
        let mut out = [0.0];
        let mut seen = Vec::new();
        for k in 0..20 {
            m.t = k as f64 * 0.01;
            c.step(&m, &r, &mut out).unwrap();
            seen.push(out[0]);
        }
        // samples 0..4 count 1..5; reset at t = 0.05 (sample 5) and 0.12 (sample 12)
        assert_eq!(&seen[..6], &[1.0, 2.0, 3.0, 4.0, 5.0, 1.0]);
        assert_eq!(seen[11], 7.0);
        assert_eq!(seen[12], 1.0);
        assert_eq!(seen[19], 8.0);
        assert_eq!(c.resets(), 2);
        c.reset();
        assert_eq!(c.resets(), 0);
    }

    #[test]
    fn times_must_increase() {
        assert!(ResetSchedule::new(Counter::new(), vec![0.2, 0.1]).is_err());
        assert!(ResetSchedule::new(Counter::new(), vec![f64::NAN]).is_err());
        assert!(ResetSchedule::new(Counter::new(), vec![]).is_ok());
    }
}
