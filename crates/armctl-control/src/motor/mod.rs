//! Permanent-magnet DC motor drives, in one place: the parameters both the
//! plant (forward model, integrated by `armctl-sim`) and the controllers
//! (inverse model) use, their joint-side (reflected) quantities, the
//! presets ([`MotorPreset`]), and the two adapters between command kinds
//! ([`TorqueToVoltage`], [`VoltageToTorque`]).
//!
//! # The drive model (shared contract with `armctl-sim`)
//!
//! Per joint, with gear ratio `G` (motor turns per joint turn), joint
//! position `q`, velocity `q̇`, acceleration `q̈`, armature inductance
//! neglected (electrical time constant ≪ sample period):
//!
//! ```text
//! ω_m  = G q̇                                   motor speed (rad/s)
//! i    = (V − Ke ω_m) / R                       armature current (A)
//! τ_m  = Kt i                                   motor torque (N m)
//! τ_fm = Bm ω_m + τ_c(ω_m)                      motor-side friction (N m)
//! τ_c(ω) = Tc⁺ if ω > 0, Tc⁻ if ω < 0, 0 at ω = 0   (Tc⁺ ≥ 0, Tc⁻ ≤ 0, as RTB)
//! τ    = G (τ_m − τ_fm − Jm G q̈)                torque delivered to the link
//! ```
//!
//! so the link dynamics become `M(q) q̈ + C q̇ + g = τ`, i.e.
//! `(M + G² Jm) q̈ + C q̇ + g + G² Bm q̇ + G τ_c(G q̇) = G Kt (V − Ke G q̇) / R`.
//! The inverse (what [`MotorParameters::voltage_for_torque`] computes) is
//!
//! ```text
//! V = R / (Kt G) · [τ + G² Jm q̈ + G² Bm q̇ + G τ_c(G q̇)] + Ke G q̇
//! ```
//!
//! Rotor inertia and friction terms in the inverse are optional
//! ([`InverseMotorTerms`]): a controller rarely knows q̈, so by default it
//! uses the reference acceleration when one is given, else zero.
//! [`MotorParameters::torque_for_voltage`] is the exact inverse of that map
//! (same terms, same q̈), which [`TorqueToVoltage`] uses to report the
//! applied torque back to the controller it wraps.
//!
//! # Joint-side (reflected) coefficients
//!
//! With the signed gear ratio G: torque per volt `G K_t / R`, back-EMF
//! damping `G² K_t K_e / R`, rotor inertia `G² J_m` (the armature added to
//! the joint's diagonal of M(q)), viscous friction `G² B_m`, and the Coulomb
//! magnitudes for positive and negative joint motion
//! ([`MotorParameters::reflected_coulomb`]).

mod adapter;
mod presets;

pub use adapter::{TorqueToVoltage, VoltageToTorque};
pub use presets::{MotorPreset, PUMA560_RESISTANCE, PUMA560_TORQUE_CONSTANT, STANFORD_TABLE};

use crate::interface::ControlError;
use crate::util;

/// One joint's DC motor and gearbox (SI units; motor-side friction and
/// inertia, as in Corke's Robotics Toolbox `Jm`, `B`, `Tc`, `G`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorParameters {
    /// Torque constant Kt (N m / A), > 0.
    pub torque_constant: f64,
    /// Back-EMF constant Ke (V s / rad), ≥ 0 (equal to Kt in SI for an ideal motor).
    pub back_emf: f64,
    /// Armature resistance R (Ω), > 0.
    pub resistance: f64,
    /// Gear ratio G (motor turns per joint turn), finite and non-zero; its sign maps motor to joint direction.
    pub gear_ratio: f64,
    /// Rotor inertia Jm (kg m², motor side), ≥ 0.
    pub rotor_inertia: f64,
    /// Viscous friction Bm (N m s / rad, motor side), ≥ 0.
    pub viscous: f64,
    /// Coulomb friction (N m, motor side) for positive motion (Tc⁺ ≥ 0) and negative motion (Tc⁻ ≤ 0).
    pub coulomb: (f64, f64),
}

impl MotorParameters {
    /// Checks every field; `joint` names the joint in the error.
    pub fn validate(&self, joint: usize) -> Result<(), ControlError> {
        let n = |f: &str| format!("motor[{joint}].{f}");
        util::positive(&n("torque_constant"), self.torque_constant)?;
        util::non_negative(&n("back_emf"), self.back_emf)?;
        util::positive(&n("resistance"), self.resistance)?;
        if !self.gear_ratio.is_finite() || self.gear_ratio == 0.0 {
            return Err(ControlError::InvalidParameter {
                name: n("gear_ratio"),
                reason: format!("must be finite and non-zero, got {}", self.gear_ratio),
            });
        }
        util::non_negative(&n("rotor_inertia"), self.rotor_inertia)?;
        util::non_negative(&n("viscous"), self.viscous)?;
        util::non_negative(&n("coulomb.0"), self.coulomb.0)?;
        util::non_negative(&n("coulomb.1 (negated)"), -self.coulomb.1)?;
        Ok(())
    }

    /// Motor-side Coulomb torque τ_c(ω_m).
    pub fn coulomb_torque(&self, motor_speed: f64) -> f64 {
        if motor_speed > 0.0 {
            self.coulomb.0
        } else if motor_speed < 0.0 {
            self.coulomb.1
        } else {
            0.0
        }
    }

    /// Forward model: torque delivered to the link for armature voltage
    /// `voltage` at joint velocity `qd` and acceleration `qdd` (module docs).
    pub fn joint_torque(&self, voltage: f64, qd: f64, qdd: f64) -> f64 {
        let g = self.gear_ratio;
        let wm = g * qd;
        let current = (voltage - self.back_emf * wm) / self.resistance;
        let tau_m = self.torque_constant * current;
        let friction = self.viscous * wm + self.coulomb_torque(wm);
        g * (tau_m - friction - self.rotor_inertia * g * qdd)
    }

    /// Inverse model: the voltage that delivers joint torque `tau` at joint
    /// velocity `qd` and acceleration `qdd` (module docs), with the
    /// optional terms chosen by `terms`.
    pub fn voltage_for_torque(&self, tau: f64, qd: f64, qdd: f64, terms: InverseMotorTerms) -> f64 {
        let g = self.gear_ratio;
        let wm = g * qd;
        let mut motor_torque = tau / g;
        if terms.rotor_inertia {
            motor_torque += self.rotor_inertia * g * qdd;
        }
        if terms.friction {
            motor_torque += self.viscous * wm + self.coulomb_torque(wm);
        }
        self.resistance / self.torque_constant * motor_torque + self.back_emf * wm
    }

    /// Exact inverse of [`MotorParameters::voltage_for_torque`] with the
    /// same `terms`: the joint torque τ for which
    /// `voltage_for_torque(τ, qd, qdd, terms) == voltage`, i.e.
    /// τ = G [Kt (V − Ke G q̇)/R − (G Jm q̈) − (Bm G q̇ + τ_c(G q̇))], the
    /// bracketed terms only where `terms` compensates them. With both terms
    /// on and the true q̈ this is [`MotorParameters::joint_torque`]; with a
    /// term off it is the torque the *model that produced the voltage*
    /// attributes to it (what a torque controller behind
    /// [`TorqueToVoltage`] should be told it applied).
    pub fn torque_for_voltage(&self, voltage: f64, qd: f64, qdd: f64, terms: InverseMotorTerms) -> f64 {
        let g = self.gear_ratio;
        let wm = g * qd;
        let mut motor_torque = self.torque_constant * (voltage - self.back_emf * wm) / self.resistance;
        if terms.rotor_inertia {
            motor_torque -= self.rotor_inertia * g * qdd;
        }
        if terms.friction {
            motor_torque -= self.viscous * wm + self.coulomb_torque(wm);
        }
        g * motor_torque
    }

    /// Joint torque per volt, `G K_t / R` (signed).
    pub fn torque_per_volt(&self) -> f64 {
        self.gear_ratio * self.torque_constant / self.resistance
    }
    /// Back-EMF damping at the joint, `G² K_t K_e / R`.
    pub fn back_emf_damping(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.torque_constant * self.back_emf / self.resistance
    }
    /// Rotor inertia at the joint, `G² J_m` (the armature).
    pub fn reflected_inertia(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.rotor_inertia
    }
    /// Viscous friction at the joint, `G² B_m`.
    pub fn reflected_viscous(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.viscous
    }
    /// Coulomb friction magnitudes at the joint for positive, negative joint motion.
    pub fn reflected_coulomb(&self) -> (f64, f64) {
        // positive joint motion spins the motor with the sign of G
        let g = self.gear_ratio.abs();
        if self.gear_ratio > 0.0 {
            (g * self.coulomb.0, -g * self.coulomb.1)
        } else {
            (-g * self.coulomb.1, g * self.coulomb.0)
        }
    }
}

/// Which optional terms the inverse motor model compensates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InverseMotorTerms {
    /// Add `G² Jm q̈` (q̈ from the joint reference, zero when absent).
    pub rotor_inertia: bool,
    /// Add the viscous and Coulomb motor friction.
    pub friction: bool,
}

impl Default for InverseMotorTerms {
    /// Both on: the plant's drive model inverted as far as the controller can.
    fn default() -> Self {
        InverseMotorTerms {
            rotor_inertia: true,
            friction: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motor() -> MotorParameters {
        MotorParameters {
            torque_constant: 0.228,
            back_emf: 0.228,
            resistance: 1.6,
            gear_ratio: 62.6111,
            rotor_inertia: 2.0e-4,
            viscous: 1.48e-3,
            coulomb: (0.395, -0.435),
        }
    }

    #[test]
    fn inverse_then_forward_is_identity() {
        let m = motor();
        for &(tau, qd, qdd) in &[
            (10.0, 0.3, 1.0),
            (-4.0, -0.2, 0.5),
            (0.0, 0.0, 0.0),
            (55.0, 1.2, -3.0),
        ] {
            let v = m.voltage_for_torque(tau, qd, qdd, InverseMotorTerms::default());
            let back = m.joint_torque(v, qd, qdd);
            assert!(
                (back - tau).abs() < 1e-9 * (1.0 + tau.abs()),
                "{tau} -> {v} -> {back}"
            );
        }
    }

    #[test]
    fn stall_voltage_matches_hand_computation() {
        let m = motor();
        // At rest, no inertia term: V = R τ / (Kt G).
        let v = m.voltage_for_torque(10.0, 0.0, 0.0, InverseMotorTerms::default());
        assert!((v - 1.6 * 10.0 / (0.228 * 62.6111)).abs() < 1e-12);
    }

    #[test]
    fn invalid_motor_is_rejected() {
        let mut m = motor();
        m.resistance = -1.0;
        assert!(matches!(
            m.validate(2),
            Err(ControlError::InvalidParameter { .. })
        ));
        let mut m = motor();
        m.gear_ratio = 0.0;
        assert!(m.validate(0).is_err());
        let mut m = motor();
        m.coulomb = (0.1, 0.2);
        assert!(m.validate(0).is_err());
    }
}
