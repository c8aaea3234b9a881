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

    /// Stanford arm drives, sized so that ±40 V covers 1.5× the peak
    /// voltage the Koivo–Guo line move demands with a 4 lb payload
    /// (`docs/sim.md`; derived by [`super::sizing::derive_row`], printed by
    /// `examples/stanford_drive_sizing.rs`, checked by a test). Joint 3
    /// (prismatic) has its gear ratio in motor rad per joint metre.
    pub fn stanford() -> Vec<DcMotor> {
        STANFORD_TABLE
            .iter()
            .map(|r| DcMotor {
                torque_constant: r[0],
                back_emf: r[0],
                resistance: r[1],
                gear_ratio: r[2],
                rotor_inertia: r[3],
                viscous: r[4],
                coulomb: (r[5], -r[5]),
            })
            .collect()
    }

    /// The chosen mechanical class per Stanford joint: `[G, J_m, B_m, T_c,
    /// speed floor]` — gear ratio, rotor inertia (kg m²), viscous (N m s/rad)
    /// and Coulomb (N m) friction on the motor side (PUMA-like large motors
    /// for joints 1–3, small for 4–6), and the smallest speed the back-EMF
    /// is sized for (joints 5 and 6 turn slowly on the line).
    pub const STANFORD_CLASS: [[f64; 5]; 6] = [
        [100.0, 2.0e-4, 1.5e-3, 0.2, 2.0],
        [100.0, 2.0e-4, 1.5e-3, 0.2, 2.0],
        [100.0, 2.0e-4, 1.5e-3, 0.2, 0.5],
        [50.0, 3.3e-5, 8.0e-5, 0.01, 10.0],
        [50.0, 3.3e-5, 8.0e-5, 0.01, 10.0],
        [50.0, 3.3e-5, 8.0e-5, 0.01, 10.0],
    ];

    /// `[K_t = K_e, R, G, J_m, B_m, T_c]` per Stanford joint (SI; see [`stanford`]).
    pub const STANFORD_TABLE: [[f64; 6]; 6] = [
        [8.189448e-3, 7.439530e-3, 100.0, 2e-4, 1.5e-3, 2e-1],
        [3.460354e-2, 4.920258e-2, 100.0, 2e-4, 1.5e-3, 2e-1],
        [7.075541e-2, 6.065128e-1, 100.0, 2e-4, 1.5e-3, 2e-1],
        [1.877292e-2, 2.909719e-1, 50.0, 3.3e-5, 8e-5, 1e-2],
        [4.000000e-2, 2.0, 50.0, 3.3e-5, 8e-5, 1e-2],
        [4.000000e-2, 2.0, 50.0, 3.3e-5, 8e-5, 1e-2],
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

/// Drive sizing for the Koivo–Guo line (the Stanford preset's derivation).
pub mod sizing {
    use super::DcMotor;
    use armctl_dynamics::{rnea, robots};
    use armctl_trajectory::{JointSample, JointTrajectory};
    use std::sync::Arc;

    /// Voltage budget of the design: 40 V / 1.5.
    pub const TARGET_PEAK_V: f64 = 40.0 / 1.5;
    /// Back-EMF budget at the peak joint speed.
    pub const TARGET_BACK_EMF_V: f64 = 20.0;
    const STEP: f64 = 0.0025;
    /// Largest armature resistance the sizing picks (Ω): a joint the line
    /// barely loads (joints 5, 6) keeps a larger margin instead of a silly R.
    pub const MAX_RESISTANCE: f64 = 2.0;

    /// The line's joint motion and rigid-body torque at every 2.5 ms step.
    #[derive(Debug, Clone)]
    pub struct Demand {
        /// Joint velocity per step, per joint.
        pub qd: Vec<Vec<f64>>,
        /// Joint acceleration per step, per joint.
        pub qdd: Vec<Vec<f64>>,
        /// Rigid-body joint torque (4 lb payload) per step, per joint.
        pub tau: Vec<Vec<f64>>,
        /// IK findings (joint limits left).
        pub warnings: Vec<String>,
    }

    impl Demand {
        /// Peak |q̇|, |q̈|, |τ| of joint `i`.
        pub fn peaks(&self, i: usize) -> (f64, f64, f64) {
            let pk = |v: &Vec<f64>| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            (pk(&self.qd[i]), pk(&self.qdd[i]), pk(&self.tau[i]))
        }
    }

    /// IK of `armctl_trajectory::paper::koivo_guo_line` on the Stanford arm,
    /// and the torque `rnea(q, q̇, q̈)` with a 4 lb payload at the hand.
    pub fn koivo_guo_line_demand() -> Result<Demand, String> {
        let model = robots::stanford();
        let truth = model
            .with_payload(crate::units::pounds(4.0), nalgebra::Vector3::zeros())
            .map_err(|e| e.to_string())?;
        let line = Arc::new(armctl_trajectory::paper::koivo_guo_line().map_err(|e| e.to_string())?);
        let seed = crate::ik::default_seed(&model);
        let (jref, warnings) = crate::ik::joint_reference_with_warnings(&model, line, STEP, &seed)?;
        let n = model.nv();
        let mut data = truth.data();
        let mut s = JointSample::zeros(n);
        let steps = (jref.duration() / STEP).round() as usize;
        let mut d = Demand {
            qd: vec![Vec::new(); n],
            qdd: vec![Vec::new(); n],
            tau: vec![Vec::new(); n],
            warnings,
        };
        for k in 0..=steps {
            jref.sample_into(k as f64 * STEP, &mut s);
            let tau = rnea(
                &truth,
                &mut data,
                s.q.as_slice(),
                s.qd.as_slice(),
                s.qdd.as_slice(),
            )
            .map_err(|e| e.to_string())?;
            for i in 0..n {
                d.qd[i].push(s.qd[i]);
                d.qdd[i].push(s.qdd[i]);
                d.tau[i].push(tau[i]);
            }
        }
        Ok(d)
    }

    /// Peaks of one joint's voltage budget.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct VoltagePeak {
        /// Peak |K_e G q̇| (V).
        pub back_emf: f64,
        /// Peak |V| (V).
        pub total: f64,
        /// Peak |i| (A).
        pub current: f64,
    }

    /// Peak voltage joint `i` of `demand` needs with motor `m`.
    pub fn peak_voltage(demand: &Demand, i: usize, m: &DcMotor) -> VoltagePeak {
        let g = m.gear_ratio;
        let mut p = VoltagePeak {
            back_emf: 0.0,
            total: 0.0,
            current: 0.0,
        };
        for k in 0..demand.qd[i].len() {
            let (qd, qdd, tau) = (demand.qd[i][k], demand.qdd[i][k], demand.tau[i][k]);
            let coulomb = if qd > 0.0 {
                m.coulomb.0
            } else if qd < 0.0 {
                m.coulomb.1
            } else {
                0.0
            };
            let motor_torque = tau / g + m.rotor_inertia * g * qdd + m.viscous * g * qd + coulomb;
            let current = motor_torque / m.torque_constant;
            let emf = m.back_emf * g * qd;
            p.back_emf = p.back_emf.max(emf.abs());
            p.total = p.total.max((m.resistance * current + emf).abs());
            p.current = p.current.max(current.abs());
        }
        p
    }

    /// Derives `[K_t = K_e, R, G, J_m, B_m, T_c]` for joint `i` from its class
    /// `[G, J_m, B_m, T_c, speed floor]`: `K_e G = 20 V / max(peak q̇, floor)`,
    /// then R by bisection so the peak voltage is [`TARGET_PEAK_V`] (at most [`MAX_RESISTANCE`]).
    pub fn derive_row(demand: &Demand, i: usize, class: [f64; 5]) -> [f64; 6] {
        let [g, jm, b, tc, floor] = class;
        let (qd_pk, _, _) = demand.peaks(i);
        let kt = TARGET_BACK_EMF_V / qd_pk.max(floor) / g;
        let motor = |r: f64| DcMotor {
            torque_constant: kt,
            back_emf: kt,
            resistance: r,
            gear_ratio: g,
            rotor_inertia: jm,
            viscous: b,
            coulomb: (tc, -tc),
        };
        let (mut lo, mut hi) = (1e-9f64, 1e3f64);
        for _ in 0..200 {
            let mid = (lo * hi).sqrt();
            if peak_voltage(demand, i, &motor(mid)).total > TARGET_PEAK_V {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        [kt, lo.min(MAX_RESISTANCE), g, jm, b, tc]
    }
}
