//! Adapters between command kinds. A torque law on a voltage plant goes
//! through `armctl_control::VoltageAdapter` (the inverse motor model); a
//! voltage law (the Koivo–Guo STC) on a torque plant goes through
//! [`VoltageToTorque`]: its voltage is turned into torque by a
//! transconductance (current-mode) amplifier model, `τ = G K_t u / R`.
//!
//! Why not the full motor model with back-EMF? Emulating the back-EMF in
//! the controller means a damping `G² K_t K_e / R` applied from a velocity
//! sampled every T: on light joints (the bare PUMA wrist, 4e-5 kg m²) that
//! sampled damping is far beyond the stability limit `T b / J < 2` and the
//! loop diverges within a few steps (tested). Physical back-EMF belongs to a
//! voltage plant (`plant.drive.kind = "dc_motor"`).

use crate::drive::{DcMotor, ReflectedMotor};
use armctl_control::{Actuation, ControlError, Controller, Measurement, Reference, ReferenceKind};

/// Wraps a voltage controller so it drives a torque plant: `τ = G K_t u / R`
/// per joint (a current-mode amplifier; module docs say why no back-EMF).
#[derive(Debug, Clone)]
pub struct VoltageToTorque<C> {
    inner: C,
    motors: Vec<DcMotor>,
    voltage: Vec<f64>,
    last_qd: Vec<f64>,
    name: String,
}

impl<C: Controller> VoltageToTorque<C> {
    /// Wraps `inner` (which must output voltages) with one motor per joint.
    pub fn new(inner: C, motors: Vec<DcMotor>) -> Result<Self, ControlError> {
        if inner.output_kind() != Actuation::Voltage {
            return Err(ControlError::InvalidParameter {
                name: "inner".into(),
                reason: "the voltage-to-torque adapter wraps a voltage controller".into(),
            });
        }
        let n = inner.dof();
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
        let name = format!("{}+amplifier", inner.name());
        Ok(VoltageToTorque {
            inner,
            motors,
            voltage: vec![0.0; n],
            last_qd: vec![0.0; n],
            name,
        })
    }
    /// The wrapped voltage controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }
}

impl<C: Controller> Controller for VoltageToTorque<C> {
    fn name(&self) -> &str {
        &self.name
    }
    fn dof(&self) -> usize {
        self.inner.dof()
    }
    fn period(&self) -> f64 {
        self.inner.period()
    }
    fn reference_kind(&self) -> ReferenceKind {
        self.inner.reference_kind()
    }
    fn output_kind(&self) -> Actuation {
        Actuation::Torque
    }
    fn reset(&mut self) {
        self.inner.reset();
        self.voltage.fill(0.0);
        self.last_qd.fill(0.0);
    }
    fn step(
        &mut self,
        measurement: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        self.inner.step(measurement, reference, &mut self.voltage)?;
        for j in 0..command.len() {
            command[j] = self.motors[j].torque_per_volt() * self.voltage[j];
            self.last_qd[j] = measurement.qd[j];
        }
        Ok(())
    }
    fn applied(&mut self, applied: &[f64]) {
        // back to the voltage that would have produced the applied torque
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
