//! Drive trains: an ideal torque source, or a voltage-driven permanent-magnet
//! DC motor behind a gear, reduced to joint-side coefficients.
//!
//! DC motor (armature inductance neglected, so the current follows the
//! voltage instantly):
//!
//! ```text
//! ω_m    = G q̇                                     motor speed
//! i      = (V − K_e ω_m) / R                       armature current (A)
//! τ      = G (K_t i − B_m ω_m − τ_c(ω_m))          joint torque on the rigid body
//! M(q)  += diag(G² J_m)                            rotor inertia reflected to the joint
//! ```
//!
//! exactly the contract of `armctl_control::MotorParameters` (the one motor
//! model, shared with the controllers' inverse models; presets in
//! `armctl_control::MotorPreset`), so
//! `τ = k_V V − (G² K_t K_e / R + G² B_m) q̇ − G τ_c(G q̇)` with
//! `k_V = G K_t / R`. `G` is the signed gear ratio (motor rad per joint rad,
//! or per joint metre for a prismatic joint). The one deliberate difference
//! from the controllers' model: the Coulomb sign is smoothed,
//! `sgn(x) → tanh(x / ε)`, so the right-hand side stays Lipschitz for the
//! explicit integrators (ε = [`DEFAULT_COULOMB_SMOOTHING`] rad/s or m/s of
//! joint speed unless set).

use armctl_control::MotorParameters;

/// Velocity scale of the smoothed Coulomb sign, rad/s or m/s.
pub const DEFAULT_COULOMB_SMOOTHING: f64 = 0.05;

/// The drive of one joint reduced to what the rigid-body plant needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointDrive {
    /// Input gain: joint torque per unit input (1 for a torque source, `G K_t/R` for a motor).
    pub input_gain: f64,
    /// Joint-side viscous coefficient (back-EMF plus reflected viscous friction).
    pub damping: f64,
    /// Joint-side Coulomb friction magnitudes for positive, negative motion.
    pub coulomb: (f64, f64),
    /// Inertia added to the joint's diagonal of M(q) (reflected rotor).
    pub armature: f64,
    /// Symmetric input limit (N m, N or V); infinite = none.
    pub limit: f64,
    /// The motor, when the joint is voltage driven.
    pub motor: Option<MotorParameters>,
}

impl JointDrive {
    /// An ideal torque (force) source with a symmetric limit and no drive dynamics.
    pub fn torque(limit: f64) -> Self {
        JointDrive {
            input_gain: 1.0,
            damping: 0.0,
            coulomb: (0.0, 0.0),
            armature: 0.0,
            limit,
            motor: None,
        }
    }
    /// A torque source that also carries a geared rotor's inertia and friction
    /// (the plant a torque-controlled amplifier gives: current loop ideal).
    pub fn torque_with_rotor(limit: f64, motor: &MotorParameters, friction: bool) -> Self {
        JointDrive {
            input_gain: 1.0,
            damping: if friction { motor.reflected_viscous() } else { 0.0 },
            coulomb: if friction {
                motor.reflected_coulomb()
            } else {
                (0.0, 0.0)
            },
            armature: motor.reflected_inertia(),
            limit,
            motor: None,
        }
    }
    /// A voltage-driven DC motor with a symmetric voltage limit.
    pub fn dc_motor(motor: MotorParameters, voltage_limit: f64, friction: bool) -> Self {
        JointDrive {
            input_gain: motor.torque_per_volt(),
            damping: motor.back_emf_damping() + if friction { motor.reflected_viscous() } else { 0.0 },
            coulomb: if friction {
                motor.reflected_coulomb()
            } else {
                (0.0, 0.0)
            },
            armature: motor.reflected_inertia(),
            limit: voltage_limit,
            motor: Some(motor),
        }
    }
    /// Joint torque for input `u` at joint velocity `qd`; `eps` smooths Coulomb friction.
    #[inline]
    pub fn joint_torque(&self, u: f64, qd: f64, eps: f64) -> f64 {
        let mut tau = self.input_gain * u - self.damping * qd;
        if self.coulomb.0 != 0.0 || self.coulomb.1 != 0.0 {
            let s = (qd / eps).tanh();
            let c = if s >= 0.0 { self.coulomb.0 } else { self.coulomb.1 };
            tau -= c * s;
        }
        tau
    }
}
