//! The two adapters between command kinds, each the other's mirror:
//!
//! - [`TorqueToVoltage`]: a torque law drives a voltage plant through the
//!   inverse motor model ([`MotorParameters::voltage_for_torque`]); the
//!   applied voltage is reported back as the torque it stands for.
//! - [`VoltageToTorque`]: a voltage law (the Koivo–Guo STC) drives a torque
//!   plant through a transconductance (current-mode) amplifier model,
//!   `τ = G K_t u / R`; the applied torque is reported back as a voltage.
//!
//! Why no back-EMF in [`VoltageToTorque`]? Emulating it in the controller
//! means a damping `G² K_t K_e / R` applied from a velocity sampled every T:
//! on light joints (the bare PUMA wrist, 4e-5 kg m²) that sampled damping is
//! far beyond the stability limit `T b / J < 2` and the loop diverges within
//! a few steps (tested in `armctl-tests`). Physical back-EMF belongs to a
//! voltage plant.

use super::{InverseMotorTerms, MotorParameters};
use crate::interface::{Actuation, ControlError, Controller, ControllerInfo, Measurement, Reference};
use crate::util;

/// Wraps a torque controller so that it drives a voltage plant through the
/// inverse DC-motor model, optionally clamping to ±`voltage_limit`.
#[derive(Debug, Clone)]
pub struct TorqueToVoltage<C> {
    inner: C,
    motors: Vec<MotorParameters>,
    terms: InverseMotorTerms,
    voltage_limit: f64,
    torque: Vec<f64>,
    last_qd: Vec<f64>,
    /// The q̈ the last step's inverse model used (reference q̈, or 0).
    last_qdd: Vec<f64>,
    info: ControllerInfo,
}

impl<C: Controller> TorqueToVoltage<C> {
    /// Wraps `inner` (which must output torques) with one motor per joint.
    /// `voltage_limit` is the amplifier limit (V, > 0; `f64::INFINITY` = none).
    pub fn new(
        inner: C,
        motors: Vec<MotorParameters>,
        terms: InverseMotorTerms,
        voltage_limit: f64,
    ) -> Result<Self, ControlError> {
        if inner.info().output() != Actuation::Torque {
            return Err(ControlError::InvalidParameter {
                name: "inner".to_string(),
                reason: "the voltage adapter wraps a torque controller".to_string(),
            });
        }
        let n = inner.info().dof();
        if motors.len() != n {
            return Err(ControlError::DimensionMismatch {
                what: "motors".to_string(),
                expected: n,
                got: motors.len(),
            });
        }
        for (j, m) in motors.iter().enumerate() {
            m.validate(j)?;
        }
        if voltage_limit.is_nan() || voltage_limit <= 0.0 {
            return Err(ControlError::InvalidParameter {
                name: "voltage_limit".to_string(),
                reason: format!("must be positive (or infinite), got {voltage_limit}"),
            });
        }
        let info = inner
            .info()
            .adapted(format!("{}+motor", inner.info().name()), Actuation::Voltage);
        Ok(TorqueToVoltage {
            inner,
            motors,
            terms,
            voltage_limit,
            torque: vec![0.0; n],
            last_qd: vec![0.0; n],
            last_qdd: vec![0.0; n],
            info,
        })
    }

    /// The wrapped torque controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }

    /// The torque the wrapped controller asked for at the last step.
    pub fn last_torque(&self) -> &[f64] {
        &self.torque
    }
}

impl<C: Controller> Controller for TorqueToVoltage<C> {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {
        self.inner.reset();
        self.torque.iter_mut().for_each(|v| *v = 0.0);
        self.last_qd.iter_mut().for_each(|v| *v = 0.0);
        self.last_qdd.iter_mut().for_each(|v| *v = 0.0);
    }
    fn step(
        &mut self,
        measurement: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        // on any error the command is left all zeros (`Controller::step`)
        util::zeroed_on_error(command, |command| {
            let n = self.info.dof();
            util::check_command(command, n)?;
            util::check_measurement(measurement, n)?;
            self.inner.step(measurement, reference, &mut self.torque)?;
            for j in 0..n {
                let qd = measurement.qd[j];
                let qdd = match &reference.joint {
                    Some(s) if s.qdd.len() == n => s.qdd[j],
                    _ => 0.0,
                };
                let v = self.motors[j].voltage_for_torque(self.torque[j], qd, qdd, self.terms);
                command[j] = v.clamp(-self.voltage_limit, self.voltage_limit);
                self.last_qd[j] = qd;
                self.last_qdd[j] = qdd;
            }
            util::check_finite_command(measurement.t, command)
        })
    }
    /// Tells the inner controller the torque the applied voltage stands for,
    /// through the exact inverse of the map the last step used
    /// ([`MotorParameters::torque_for_voltage`]: same terms, same measured
    /// q̇, same q̈ — the reference's, since q̈ is not measured). So an
    /// unsaturated command reports back exactly the torque the inner
    /// controller asked for, and a clamped one the torque of the clamped
    /// voltage under the same model. (Before the second-pass review this
    /// used the forward model with q̈ = 0 and all friction terms, which
    /// reported τ + G² Jm q̈_d — and −G τ_f with friction compensation off —
    /// as "applied" even when nothing saturated.)
    fn applied(&mut self, applied: &[f64]) {
        let n = self.info.dof().min(applied.len());
        for j in 0..n {
            if applied[j].is_finite() {
                self.torque[j] = self.motors[j].torque_for_voltage(
                    applied[j],
                    self.last_qd[j],
                    self.last_qdd[j],
                    self.terms,
                );
            }
        }
        self.inner.applied(&self.torque[..n]);
    }
    fn parameter_names(&self) -> Vec<String> {
        self.inner.parameter_names()
    }
    fn parameters(&self, out: &mut [f64]) {
        self.inner.parameters(out)
    }
}

/// Wraps a voltage controller so it drives a torque plant: `τ = G K_t u / R`
/// per joint (a current-mode amplifier; module docs say why no back-EMF).
#[derive(Debug, Clone)]
pub struct VoltageToTorque<C> {
    inner: C,
    motors: Vec<MotorParameters>,
    voltage: Vec<f64>,
    info: ControllerInfo,
}

impl<C: Controller> VoltageToTorque<C> {
    /// Wraps `inner` (which must output voltages) with one motor (amplifier
    /// model) per joint.
    pub fn new(inner: C, motors: Vec<MotorParameters>) -> Result<Self, ControlError> {
        if inner.info().output() != Actuation::Voltage {
            return Err(ControlError::InvalidParameter {
                name: "inner".into(),
                reason: "the voltage-to-torque adapter wraps a voltage controller".into(),
            });
        }
        let n = inner.info().dof();
        if motors.len() != n {
            return Err(ControlError::DimensionMismatch {
                what: "motors".into(),
                expected: n,
                got: motors.len(),
            });
        }
        for (j, m) in motors.iter().enumerate() {
            m.validate(j)?;
        }
        let info = inner
            .info()
            .adapted(format!("{}+amplifier", inner.info().name()), Actuation::Torque);
        Ok(VoltageToTorque {
            inner,
            motors,
            voltage: vec![0.0; n],
            info,
        })
    }
    /// The wrapped voltage controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }
}

impl<C: Controller> Controller for VoltageToTorque<C> {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {
        self.inner.reset();
        self.voltage.fill(0.0);
    }
    fn step(
        &mut self,
        measurement: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        // on any error the command is left all zeros (`Controller::step`)
        util::zeroed_on_error(command, |command| {
            util::check_command(command, self.info.dof())?;
            self.inner.step(measurement, reference, &mut self.voltage)?;
            for j in 0..command.len() {
                command[j] = self.motors[j].torque_per_volt() * self.voltage[j];
            }
            Ok(())
        })
    }
    /// Tells the inner controller the voltage that would have produced the
    /// applied torque.
    fn applied(&mut self, applied: &[f64]) {
        for j in 0..applied.len().min(self.voltage.len()) {
            self.voltage[j] = applied[j] / self.motors[j].torque_per_volt();
        }
        self.inner.applied(&self.voltage);
    }
    fn parameter_names(&self) -> Vec<String> {
        self.inner.parameter_names()
    }
    fn parameters(&self, out: &mut [f64]) {
        self.inner.parameters(out)
    }
}
