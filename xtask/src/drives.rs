//! `cargo xtask drives`: the derivation of the Stanford arm's DC-motor
//! preset (`armctl_control::STANFORD_TABLE`) for the Koivo–Guo line,
//! and the check that the shipped table is what it gives.
//!
//! The line (0.6 s, triangular speed, 84° hand turn) is converted to joint
//! references by IK; the rigid-body torque it needs is computed with the
//! worst-case 4 lb payload; the armature voltage at every 2.5 ms step is
//! `V = R/(G K_t)·(τ + G² J_m q̈ + G² B q̇ + G T_c sgn q̇) + K_e G q̇`.
//! Design rule (`docs/sim.md`): for the chosen gear ratio G, rotor and
//! friction class, set `K_e G` so the peak back-EMF is 20 V, then raise R
//! until the peak total voltage is 40/1.5 = 26.7 V (so ±40 V covers 1.5×
//! the demand).

use armctl_control::{MotorParameters, MotorPreset};
use armctl_dynamics::units::pounds;
use armctl_dynamics::{rnea, robots, DynamicsError, ModelError};
use armctl_trajectory::{
    cartesian_to_joint, ConversionOptions, JointSample, JointTrajectory, TrajectoryError,
};
use std::fmt::Write;

/// Voltage budget of the design: 40 V / 1.5.
pub const TARGET_PEAK_V: f64 = 40.0 / 1.5;
/// Back-EMF budget at the peak joint speed.
pub const TARGET_BACK_EMF_V: f64 = 20.0;
/// Largest armature resistance the sizing picks (Ω): a joint the line
/// barely loads (joints 5, 6) keeps a larger margin instead of a silly R.
pub const MAX_RESISTANCE: f64 = 2.0;
const STEP: f64 = 0.0025;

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

/// Why the demand could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum DemandError {
    /// The payload could not be added.
    #[error("the 4 lb payload")]
    Payload(#[source] ModelError),
    /// The line or its IK conversion failed.
    #[error("the Koivo–Guo line")]
    Path(#[source] TrajectoryError),
    /// The inverse dynamics failed.
    #[error("the rigid-body torque")]
    Dynamics(#[source] DynamicsError),
}

/// The line's joint motion and rigid-body torque at every 2.5 ms step.
#[derive(Debug, Clone)]
pub struct Demand {
    /// Joint velocity per step, per joint.
    pub qd: Vec<Vec<f64>>,
    /// Joint acceleration per step, per joint.
    pub qdd: Vec<Vec<f64>>,
    /// Rigid-body joint torque (4 lb payload) per step, per joint.
    pub tau: Vec<Vec<f64>>,
    /// Joints whose IK reference leaves their limits.
    pub limit_violations: Vec<usize>,
}

impl Demand {
    /// Peak |q̇|, |q̈|, |τ| of joint `i`.
    pub fn peaks(&self, i: usize) -> (f64, f64, f64) {
        let pk = |v: &Vec<f64>| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        (pk(&self.qd[i]), pk(&self.qdd[i]), pk(&self.tau[i]))
    }
}

/// IK of `armctl_trajectory::paper::koivo_guo_line` on the Stanford arm
/// (from the mid-range seed, as the scenarios), and the torque
/// `rnea(q, q̇, q̈)` with a 4 lb payload at the hand.
pub fn koivo_guo_line_demand() -> Result<Demand, DemandError> {
    let model = robots::stanford();
    let truth = model
        .with_payload(pounds(4.0), nalgebra::Vector3::zeros())
        .map_err(DemandError::Payload)?;
    let line = armctl_trajectory::paper::koivo_guo_line().map_err(DemandError::Path)?;
    let seed = armctl_trajectory::mid_range(&model);
    let path = cartesian_to_joint(&model, model.tip(), &line, &seed, &ConversionOptions::new(STEP))
        .map_err(DemandError::Path)?;
    let jref = path.trajectory;
    let n = model.nv();
    let mut data = truth.data();
    let mut s = JointSample::zeros(n);
    let steps = (jref.duration() / STEP).round() as usize;
    let mut d = Demand {
        qd: vec![Vec::new(); n],
        qdd: vec![Vec::new(); n],
        tau: vec![Vec::new(); n],
        limit_violations: path.report.limit_violations.iter().map(|v| v.joint).collect(),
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
        .map_err(DemandError::Dynamics)?;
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
pub fn peak_voltage(demand: &Demand, i: usize, m: &MotorParameters) -> VoltagePeak {
    let g = m.gear_ratio;
    let mut p = VoltagePeak {
        back_emf: 0.0,
        total: 0.0,
        current: 0.0,
    };
    for k in 0..demand.qd[i].len() {
        let (qd, qdd, tau) = (demand.qd[i][k], demand.qdd[i][k], demand.tau[i][k]);
        let coulomb = m.coulomb_torque(qd);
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
    let motor = |r: f64| MotorParameters {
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

/// The peaks, the derived table and the shipped preset's margins, as Markdown.
pub fn report(demand: &Demand) -> String {
    let mut out = String::new();
    let n = demand.qd.len();
    for j in &demand.limit_violations {
        let _ = writeln!(out, "note: the IK reference of joint {} leaves its limits", j + 1);
    }
    let _ = writeln!(
        out,
        "| joint | peak q̇ | peak q̈ | peak τ rigid body (4 lb) |\n|---|---|---|---|"
    );
    for i in 0..n {
        let (qd, qdd, tau) = demand.peaks(i);
        let _ = writeln!(out, "| {} | {qd:.3} | {qdd:.1} | {tau:.1} |", i + 1);
    }
    let _ = writeln!(out, "\nderived table [K_t = K_e, R, G, J_m, B_m, T_c]:");
    for (i, class) in STANFORD_CLASS.iter().enumerate().take(n) {
        let r = derive_row(demand, i, *class);
        let _ = writeln!(
            out,
            "    [{:.6e}, {:.6e}, {}, {:e}, {:e}, {:e}],",
            r[0], r[1], r[2], r[3], r[4], r[5]
        );
    }
    let _ = writeln!(
        out,
        "\nshipped preset:\n| joint | K_t = K_e | R (Ω) | G | peak back-EMF (V) | peak V (V) | 40 V / peak | peak current (A) |\n|---|---|---|---|---|---|---|---|"
    );
    for (i, motor) in MotorPreset::Stanford.motors().iter().enumerate() {
        let p = peak_voltage(demand, i, motor);
        let _ = writeln!(
            out,
            "| {} | {:.4} | {:.4} | {} | {:.1} | {:.1} | {:.2} | {:.0} |",
            i + 1,
            motor.torque_constant,
            motor.resistance,
            motor.gear_ratio,
            p.back_emf,
            p.total,
            40.0 / p.total,
            p.current
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Stanford drives give ±40 V a 1.5× margin over the Koivo–Guo
    /// line's peak demand, and the shipped table is what the derivation gives.
    #[test]
    fn stanford_drives_cover_the_line_with_a_1_5_margin() {
        let demand = koivo_guo_line_demand().unwrap();
        for (i, m) in MotorPreset::Stanford.motors().iter().enumerate() {
            let p = peak_voltage(&demand, i, m);
            let margin = 40.0 / p.total;
            let (qd_peak, _, _) = demand.peaks(i);
            // a joint the line barely loads gets R capped at MAX_RESISTANCE
            // and keeps a larger margin
            let capped = m.resistance >= MAX_RESISTANCE * (1.0 - 1e-12);
            if qd_peak > 0.1 && !capped {
                assert!(
                    (1.45..=1.55).contains(&margin),
                    "joint {}: margin {margin:.3}",
                    i + 1
                );
                // back-EMF is the larger part of the budget at these speeds
                assert!(p.back_emf > 0.45 * p.total, "joint {}", i + 1);
            } else {
                assert!(margin >= 1.5, "joint {}: margin {margin:.3}", i + 1);
            }
            let row = derive_row(&demand, i, STANFORD_CLASS[i]);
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
}
