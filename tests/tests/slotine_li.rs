//! Issue 13's Slotine–Li acceptance test: the PUMA 560 (ideal torque
//! plant, RK4 at 1 ms, perfect sensors) tracks a periodic Fourier
//! excitation with a controller whose initial model has every mass and
//! inertia +50 % (`Model::scale_masses(1.5)`). With adaptation the RMS
//! joint tracking error over the last period is at most a third of the same
//! controller with adaptation off (Γ = 0), and the estimate converges in the
//! excited directions: the torque error of θ̂ along the reference,
//! RMS ‖Y(q_d, q̇_d, q̇_d, q̈_d)(θ̂ − π)‖, falls well below that of θ̂(0) —
//! while θ̂ itself need not approach π (most of the 60 parameters are not
//! identifiable from one trajectory).
//!
//! Gains: Λ = 5/s on every joint, K_D = 20/s × M_jj(q = 0) per joint (the
//! same bandwidth on the heavy shoulder and the light wrist), Γ =
//! `relative_gamma(θ̂(0), 6, 2.0)` (every parameter at the same relative rate).

use armctl_control::{relative_gamma, SlotineLi, SlotineLiConfig};
use armctl_dynamics::{self as dynamics, robots, JointTerms, Model};
use armctl_sim::{RigidBodyPlant, RunConfig, Runner, TrajectoryReference};
use armctl_trajectory::excitation::FourierExcitation;
use armctl_trajectory::JointTrajectory;
use nalgebra::DVector;

const PERIOD_S: f64 = 4.0;
const PERIODS: f64 = 8.0;

fn excitation() -> FourierExcitation {
    // Two harmonics per joint, amplitudes (rad/s) well inside the PUMA's
    // limits; every joint moves, so every joint's gravity and inertia terms
    // are excited.
    let a = vec![
        vec![0.4, 0.2],
        vec![0.3, -0.2],
        vec![-0.4, 0.3],
        vec![0.6, 0.3],
        vec![-0.5, 0.4],
        vec![0.6, -0.3],
    ];
    let b = vec![
        vec![0.2, -0.1],
        vec![-0.3, 0.2],
        vec![0.2, 0.2],
        vec![-0.3, 0.4],
        vec![0.4, 0.2],
        vec![0.3, 0.5],
    ];
    let q0 = vec![0.0, -0.6, 0.4, 0.0, 0.5, 0.0];
    FourierExcitation::new(1.0 / PERIOD_S, q0, a, b, PERIODS).unwrap()
}

struct Outcome {
    /// RMS joint error over the last period (rad, all joints).
    rms_last: f64,
    /// RMS torque error of θ̂ along the reference, first vs final θ̂.
    torque_error_initial: f64,
    torque_error_final: f64,
}

/// RMS ‖Y(q_d, q̇_d, q̇_d, q̈_d)(θ − π)‖ over one period of the reference.
fn torque_error(model: &Model, theta: &[f64], truth: &[f64]) -> f64 {
    let reference = excitation();
    let mut d = model.data();
    let diff = DVector::from_iterator(theta.len(), theta.iter().zip(truth).map(|(a, b)| a - b));
    let n = model.nv();
    let mut sum = 0.0;
    let samples = 400;
    for k in 0..samples {
        let t = k as f64 * PERIOD_S / samples as f64;
        let s = reference.sample_at(t);
        let y = dynamics::torque_regressor(model, &mut d, s.q.as_slice(), s.qd.as_slice(), s.qdd.as_slice())
            .unwrap();
        sum += (y * &diff).norm_squared();
    }
    (sum / (samples * n) as f64).sqrt()
}

fn run(gamma: f64) -> Outcome {
    let plant_model = robots::puma560();
    let n = plant_model.nv();
    let nominal = plant_model.scale_masses(1.5).unwrap();
    let mut d = plant_model.data();
    let m0 = dynamics::crba(&plant_model, &mut d, &[0.0; 6]).unwrap().clone();
    let kd: Vec<f64> = (0..n).map(|j| 20.0 * m0[(j, j)]).collect();
    let period = 1e-3;
    let zeros = [0.0; 6];
    let theta_nominal = JointTerms::NONE.parameters(&nominal, &zeros, &zeros).unwrap();
    let cfg = SlotineLiConfig {
        gamma: relative_gamma(theta_nominal.as_slice(), n, gamma),
        ..SlotineLiConfig::new(period, vec![5.0; n], kd, 0.0)
    };
    let controller = SlotineLi::new(nominal, cfg).unwrap();
    let theta0 = controller.estimate().to_vec();
    let truth = JointTerms::NONE
        .parameters(&plant_model, &zeros, &zeros)
        .unwrap()
        .as_slice()
        .to_vec();
    let reference = excitation();
    let start = reference.sample_at(0.0);
    let mut plant = RigidBodyPlant::torque_driven(plant_model.clone()).unwrap();
    // Start on the reference with a small position error.
    let q_start: Vec<f64> = start.q.iter().map(|q| q + 0.05).collect();
    armctl_sim::Plant::set_state(&mut plant, 0.0, &q_start, start.qd.as_slice()).unwrap();
    let duration = PERIOD_S * PERIODS;
    let mut runner = Runner::new(
        plant,
        controller,
        TrajectoryReference::joint(excitation()),
        RunConfig::new(period, duration),
    )
    .unwrap();
    let log = runner.run().expect("run");
    let layout = log.layout;
    let (qc, rc) = (layout.q(), layout.qref());
    let mut sum = 0.0;
    let mut count = 0usize;
    for row in log.rows() {
        if row[0] >= duration - PERIOD_S {
            for j in 0..n {
                let e = row[qc + j] - row[rc + j];
                sum += e * e;
                count += 1;
            }
        }
    }
    let final_theta = runner.controller.estimate().to_vec();
    Outcome {
        rms_last: (sum / count as f64).sqrt(),
        torque_error_initial: torque_error(&plant_model, &theta0, &truth),
        torque_error_final: torque_error(&plant_model, &final_theta, &truth),
    }
}

#[test]
fn adaptation_cuts_the_tracking_error_of_a_fifty_percent_heavier_model_by_three() {
    let fixed = run(0.0);
    let adaptive = run(2.0);
    eprintln!(
        "PUMA 560, masses +50 %: last-period RMS joint error {:.3e} rad adaptive, {:.3e} rad fixed \
         (ratio {:.3}); torque error of θ̂ along the reference {:.3e} → {:.3e} N m",
        adaptive.rms_last,
        fixed.rms_last,
        adaptive.rms_last / fixed.rms_last,
        adaptive.torque_error_initial,
        adaptive.torque_error_final
    );
    assert!(
        adaptive.rms_last <= fixed.rms_last / 3.0,
        "adaptive {:.3e} vs fixed {:.3e}",
        adaptive.rms_last,
        fixed.rms_last
    );
    // Γ = 0 keeps θ̂(0).
    assert_eq!(fixed.torque_error_final, fixed.torque_error_initial);
    assert!(
        adaptive.torque_error_final <= 0.2 * adaptive.torque_error_initial,
        "{:.3e} → {:.3e}",
        adaptive.torque_error_initial,
        adaptive.torque_error_final
    );
}
