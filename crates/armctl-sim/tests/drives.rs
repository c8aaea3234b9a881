//! The motor presets: the Stanford drives give ±40 V a 1.5× margin over the
//! Koivo–Guo line's peak voltage demand (docs/sim.md), and the PUMA preset
//! drives every joint positive for a positive voltage.

use armctl_sim::drive::{presets, sizing, ReflectedMotor};

#[test]
fn stanford_drives_cover_the_line_with_a_1_5_margin() {
    let demand = sizing::koivo_guo_line_demand().unwrap();
    let motors = presets::stanford();
    for (i, m) in motors.iter().enumerate() {
        let p = sizing::peak_voltage(&demand, i, m);
        let margin = 40.0 / p.total;
        let (qd_peak, _, _) = demand.peaks(i);
        // a joint the line barely loads gets R capped at MAX_RESISTANCE and
        // keeps a larger margin
        let capped = m.resistance >= sizing::MAX_RESISTANCE * (1.0 - 1e-12);
        if qd_peak > 0.1 && !capped {
            assert!(
                (1.45..=1.55).contains(&margin),
                "joint {}: margin {margin:.3}",
                i + 1
            );
            // back-EMF is the larger part of the budget at these speeds
            assert!(
                p.back_emf > 0.45 * p.total,
                "joint {}: back-EMF {:.1} of {:.1} V",
                i + 1,
                p.back_emf,
                p.total
            );
        } else {
            assert!(margin >= 1.5, "joint {}: margin {margin:.3}", i + 1);
        }
        // the table is what the derivation gives
        let row = sizing::derive_row(&demand, i, presets::STANFORD_CLASS[i]);
        assert!(
            (row[0] - m.torque_constant).abs() < 1e-6 * m.torque_constant,
            "joint {} K_t",
            i + 1
        );
        assert!(
            (row[1] - m.resistance).abs() < 1e-6 * m.resistance,
            "joint {} R",
            i + 1
        );
    }
}

#[test]
fn puma_preset_is_wired_positive() {
    for (i, m) in presets::puma560().iter().enumerate() {
        assert!(m.gear_ratio > 0.0 && m.torque_per_volt() > 0.0, "joint {}", i + 1);
        let (pos, neg) = m.reflected_coulomb();
        assert!(pos > 0.0 && neg > 0.0, "joint {}", i + 1);
        m.validate(i).unwrap();
    }
}
