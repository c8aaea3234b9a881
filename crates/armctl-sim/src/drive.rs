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
//! exactly the contract of `armctl_control::MotorParameters` (shared with the
//! controllers' inverse models), so
//! `τ = k_V V − (G² K_t K_e / R + G² B_m) q̇ − G τ_c(G q̇)` with
//! `k_V = G K_t / R`. `G` is the signed gear ratio (motor rad per joint rad,
//! or per joint metre for a prismatic joint). The one deliberate difference
//! from the controllers' model: the Coulomb sign is smoothed,
//! `sgn(x) → tanh(x / ε)`, so the right-hand side stays Lipschitz for the
//! explicit integrators (ε = [`DEFAULT_COULOMB_SMOOTHING`] rad/s or m/s of
//! joint speed unless set).

/// Velocity scale of the smoothed Coulomb sign, rad/s or m/s.
pub const DEFAULT_COULOMB_SMOOTHING: f64 = 0.05;

/// The DC motor contract shared with `armctl-control` (its module docs
/// hold the equations; this crate integrates exactly that model, with the
/// Coulomb sign smoothed).
pub use armctl_control::MotorParameters as DcMotor;

/// Joint-side coefficients of a geared DC motor (signed gear ratio, RTB
/// Coulomb signs: `Tc⁺ ≥ 0`, `Tc⁻ ≤ 0`).
pub trait ReflectedMotor {
    /// Joint torque per volt, `G K_t / R` (signed).
    fn torque_per_volt(&self) -> f64;
    /// Back-EMF damping at the joint, `G² K_t K_e / R`.
    fn back_emf_damping(&self) -> f64;
    /// Rotor inertia at the joint, `G² J_m`.
    fn reflected_inertia(&self) -> f64;
    /// Viscous friction at the joint, `G² B_m`.
    fn reflected_viscous(&self) -> f64;
    /// Coulomb friction magnitudes at the joint for positive, negative joint motion.
    fn reflected_coulomb(&self) -> (f64, f64);
}

impl ReflectedMotor for DcMotor {
    fn torque_per_volt(&self) -> f64 {
        self.gear_ratio * self.torque_constant / self.resistance
    }
    fn back_emf_damping(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.torque_constant * self.back_emf / self.resistance
    }
    fn reflected_inertia(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.rotor_inertia
    }
    fn reflected_viscous(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.viscous
    }
    fn reflected_coulomb(&self) -> (f64, f64) {
        // positive joint motion spins the motor with the sign of G
        let g = self.gear_ratio.abs();
        if self.gear_ratio > 0.0 {
            (g * self.coulomb.0, -g * self.coulomb.1)
        } else {
            (-g * self.coulomb.1, g * self.coulomb.0)
        }
    }
}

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
    pub motor: Option<DcMotor>,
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
    pub fn torque_with_rotor(limit: f64, motor: &DcMotor, friction: bool) -> Self {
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
    pub fn dc_motor(motor: DcMotor, voltage_limit: f64, friction: bool) -> Self {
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

/// PUMA 560 motor electrical constants (joint order), used with the
/// mechanical drive data of `armctl_dynamics::robots::puma560_drives()`.
///
/// Torque constants K_t (N m/A) and armature resistances R (Ω) after
/// P. I. Corke, *Visual Control of Robots* (1996), §2.3, and Corke &
/// Armstrong-Hélouvry (1994), "A search for consensus among model
/// parameters reported for the PUMA 560": joints 1–3 are the large
/// Pittman motors, 4–6 the small ones. K_e = K_t (SI). These are the values
/// the project uses; the sources disagree by ~10–20 %.
///
/// The presets use the magnitude of RTB's gear ratios (RTB's signs encode
/// motor wiring), so a positive voltage drives every joint positive.
pub const PUMA560_TORQUE_CONSTANT: [f64; 6] = [0.2611, 0.2282, 0.2375, 0.0749, 0.0707, 0.0660];
/// See [`PUMA560_TORQUE_CONSTANT`].
pub const PUMA560_RESISTANCE: [f64; 6] = [2.1, 2.1, 2.1, 6.7, 6.7, 6.7];

/// Motor presets by name, one [`DcMotor`] per joint.
pub mod presets {
    use super::{DcMotor, PUMA560_RESISTANCE, PUMA560_TORQUE_CONSTANT};
    use armctl_dynamics::robots;

    /// PUMA 560: RTB's `Jm`, `B`, `Tc` and |G| (`puma560_drives()`), with
    /// the K_t, R of [`PUMA560_TORQUE_CONSTANT`] and K_e = K_t.
    pub fn puma560() -> Vec<DcMotor> {
        robots::puma560_drives()
            .iter()
            .enumerate()
            .map(|(i, d)| {
                let flip = d.gear_ratio < 0.0;
                DcMotor {
                    torque_constant: PUMA560_TORQUE_CONSTANT[i],
                    back_emf: PUMA560_TORQUE_CONSTANT[i],
                    resistance: PUMA560_RESISTANCE[i],
                    gear_ratio: d.gear_ratio.abs(),
                    rotor_inertia: d.rotor_inertia,
                    viscous: d.viscous,
                    // a reversed motor sees the joint's positive motion as negative
                    coulomb: if flip {
                        (-d.coulomb.1, -d.coulomb.0)
                    } else {
                        d.coulomb
                    },
                }
            })
            .collect()
    }

    /// Stanford arm drives, sized so that ±40 V covers about 1.5× the peak
    /// voltage the Koivo–Guo line move demands (`docs/sim.md`, derived by
    /// `examples/stanford_drive_sizing.rs`). Joint 3 (prismatic) has its gear
    /// ratio in motor rad per joint metre.
    pub fn stanford() -> Vec<DcMotor> {
        let m = |kt: f64, r: f64, g: f64, jm: f64, b: f64, tc: f64| DcMotor {
            torque_constant: kt,
            back_emf: kt,
            resistance: r,
            gear_ratio: g,
            rotor_inertia: jm,
            viscous: b,
            coulomb: (tc, -tc),
        };
        STANFORD_TABLE
            .iter()
            .map(|r| m(r[0], r[1], r[2], r[3], r[4], r[5]))
            .collect()
    }

    /// `[K_t = K_e, R, G, J_m, B_m, T_c]` per Stanford joint (SI; see [`stanford`]).
    pub const STANFORD_TABLE: [[f64; 6]; 6] = [
        [0.2, 1.0, 4.0, 2.0e-4, 1.0e-3, 0.02],
        [0.2, 1.0, 8.0, 2.0e-4, 1.0e-3, 0.02],
        [0.2, 1.0, 30.0, 2.0e-4, 1.0e-3, 0.02],
        [0.05, 2.0, 10.0, 3.3e-5, 1.0e-4, 0.005],
        [0.05, 2.0, 10.0, 3.3e-5, 1.0e-4, 0.005],
        [0.05, 2.0, 10.0, 3.3e-5, 1.0e-4, 0.005],
    ];

    /// A preset by name for an `n`-joint robot.
    pub fn by_name(name: &str, n: usize) -> Result<Vec<DcMotor>, String> {
        let v = match name {
            "puma560" => puma560(),
            "stanford" => stanford(),
            other => return Err(format!("unknown motor preset `{other}` (puma560, stanford)")),
        };
        if v.len() != n {
            return Err(format!(
                "preset `{name}` has {} motors, the robot has {n} joints",
                v.len()
            ));
        }
        Ok(v)
    }
}
