//! Motor presets: the PUMA 560's (RTB drive data with Corke's electrical
//! constants) and the Stanford arm's (sized for the Koivo–Guo line; the
//! derivation is `cargo xtask drives`, `docs/sim.md`).

use super::MotorParameters;
use crate::interface::ControlError;
use armctl_dynamics::robots;

/// PUMA 560 motor torque constants K_t (N m/A), joint order.
///
/// After P. I. Corke, *Visual Control of Robots* (1996), §2.3, and Corke &
/// Armstrong-Hélouvry (1994), "A search for consensus among model
/// parameters reported for the PUMA 560": joints 1–3 are the large Pittman
/// motors, 4–6 the small ones. K_e = K_t (SI). These are the values the
/// project uses; the sources disagree by ~10–20 %.
pub const PUMA560_TORQUE_CONSTANT: [f64; 6] = [0.2611, 0.2282, 0.2375, 0.0749, 0.0707, 0.0660];
/// PUMA 560 armature resistances R (Ω); see [`PUMA560_TORQUE_CONSTANT`].
pub const PUMA560_RESISTANCE: [f64; 6] = [2.1, 2.1, 2.1, 6.7, 6.7, 6.7];

/// `[K_t = K_e, R, G, J_m, B_m, T_c]` per Stanford joint (SI, motor side):
/// ±40 V covers 1.5× the peak voltage of the Koivo–Guo line with a 4 lb
/// payload (`docs/sim.md`; derived and checked by `cargo xtask drives`).
/// Joint 3 (prismatic) has its gear ratio in motor rad per joint metre.
pub const STANFORD_TABLE: [[f64; 6]; 6] = [
    [8.189448e-3, 7.439530e-3, 100.0, 2e-4, 1.5e-3, 2e-1],
    [3.460354e-2, 4.920258e-2, 100.0, 2e-4, 1.5e-3, 2e-1],
    [7.075541e-2, 6.065128e-1, 100.0, 2e-4, 1.5e-3, 2e-1],
    [1.877292e-2, 2.909719e-1, 50.0, 3.3e-5, 8e-5, 1e-2],
    [4.000000e-2, 2.0, 50.0, 3.3e-5, 8e-5, 1e-2],
    [4.000000e-2, 2.0, 50.0, 3.3e-5, 8e-5, 1e-2],
];

/// A named set of motors, one per joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum MotorPreset {
    /// PUMA 560: RTB's `Jm`, `B`, `Tc` and |G| (`robots::puma560_drives()`),
    /// with the K_t, R of [`PUMA560_TORQUE_CONSTANT`] and K_e = K_t. The
    /// magnitude of RTB's gear ratios is used (RTB's signs encode motor
    /// wiring), so a positive voltage drives every joint positive.
    Puma560,
    /// The Stanford arm's drives of [`STANFORD_TABLE`].
    Stanford,
}

impl MotorPreset {
    /// Every preset.
    pub const ALL: [MotorPreset; 2] = [MotorPreset::Puma560, MotorPreset::Stanford];

    /// Its name (`puma560`, `stanford`).
    pub fn name(self) -> &'static str {
        match self {
            MotorPreset::Puma560 => "puma560",
            MotorPreset::Stanford => "stanford",
        }
    }

    /// The preset called `name`, if any.
    pub fn from_name(name: &str) -> Option<MotorPreset> {
        MotorPreset::ALL.into_iter().find(|p| p.name() == name)
    }

    /// Its motors, joint order.
    pub fn motors(self) -> Vec<MotorParameters> {
        match self {
            MotorPreset::Puma560 => puma560(),
            MotorPreset::Stanford => STANFORD_TABLE
                .iter()
                .map(|r| MotorParameters {
                    torque_constant: r[0],
                    back_emf: r[0],
                    resistance: r[1],
                    gear_ratio: r[2],
                    rotor_inertia: r[3],
                    viscous: r[4],
                    coulomb: (r[5], -r[5]),
                })
                .collect(),
        }
    }

    /// Its motors for an `n`-joint robot: a typed error if it has another number.
    pub fn motors_for(self, n: usize) -> Result<Vec<MotorParameters>, ControlError> {
        let m = self.motors();
        if m.len() != n {
            return Err(ControlError::DimensionMismatch {
                what: format!("motor preset `{}`", self.name()),
                expected: n,
                got: m.len(),
            });
        }
        Ok(m)
    }
}

fn puma560() -> Vec<MotorParameters> {
    robots::puma560_drives()
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let flip = d.gear_ratio < 0.0;
            MotorParameters {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn puma_preset_is_wired_positive() {
        for (i, m) in MotorPreset::Puma560.motors().iter().enumerate() {
            assert!(m.gear_ratio > 0.0 && m.torque_per_volt() > 0.0, "joint {}", i + 1);
            let (pos, neg) = m.reflected_coulomb();
            assert!(pos > 0.0 && neg > 0.0, "joint {}", i + 1);
            m.validate(i).unwrap();
        }
    }

    #[test]
    fn presets_by_name_and_size() {
        for p in MotorPreset::ALL {
            assert_eq!(MotorPreset::from_name(p.name()), Some(p));
            assert!(p.motors_for(6).is_ok());
            assert!(matches!(
                p.motors_for(3),
                Err(ControlError::DimensionMismatch {
                    expected: 3,
                    got: 6,
                    ..
                })
            ));
        }
        assert_eq!(MotorPreset::from_name("ur5"), None);
    }
}
