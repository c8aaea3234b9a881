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
use armctl_trajectory::FourierExcitation;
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

/// The plant model, the controller (initial model +50 %, the gains of the
/// module docs, Γ = `relative_gamma(θ̂(0), 6, gamma)`, optionally
/// composite) and the true π.
fn setup(gamma: f64, composite: Option<armctl_control::CompositeConfig>) -> (Model, SlotineLi, DVector<f64>) {
    let plant_model = robots::puma560();
    let n = plant_model.nv();
    let nominal = plant_model.scale_masses(1.5).unwrap();
    let mut d = plant_model.data();
    let m0 = dynamics::crba(&plant_model, &mut d, &[0.0; 6]).unwrap().clone();
    let kd: Vec<f64> = (0..n).map(|j| 20.0 * m0[(j, j)]).collect();
    let zeros = [0.0; 6];
    let theta_nominal = JointTerms::NONE.parameters(&nominal, &zeros, &zeros).unwrap();
    let cfg = SlotineLiConfig {
        gamma: relative_gamma(theta_nominal.as_slice(), n, gamma),
        composite,
        ..SlotineLiConfig::new(PERIOD, vec![5.0; n], kd, 0.0)
    };
    let controller = SlotineLi::new(nominal, cfg).unwrap();
    let truth = JointTerms::NONE.parameters(&plant_model, &zeros, &zeros).unwrap();
    (plant_model, controller, truth)
}

/// Controller period and plant step (s).
const PERIOD: f64 = 1e-3;

fn run(gamma: f64) -> Outcome {
    let (plant_model, controller, truth) = setup(gamma, None);
    let n = plant_model.nv();
    let period = PERIOD;
    let theta0 = controller.estimate().to_vec();
    let truth = truth.as_slice().to_vec();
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

/// The composite law's filter and step on the same PUMA 560 run, stepped by
/// hand (controller, then the plant over one held period), recording θ̂
/// after every reference period; `composite` = (a, κ).
struct Composite {
    /// RMS torque error of θ̂ along the reference after 0, 1, …, 8 periods.
    torque_error: Vec<f64>,
    /// max_k ‖W(k) π − τ_f(k)‖ / max_k ‖τ_f(k)‖ (composite runs).
    identity_residual: f64,
    /// The same with π's masses and inertias × 1.01 (a wrong π).
    wrong_residual: f64,
    /// RMS joint error over the last period (rad).
    rms_last: f64,
}

fn run_by_hand(gamma: f64, composite: Option<armctl_control::CompositeConfig>) -> Composite {
    use armctl_control::{Controller, Reference};
    use armctl_sim::Plant;
    let (plant_model, mut controller, truth) = setup(gamma, composite);
    let n = plant_model.nv();
    let (period, zeros) = (PERIOD, [0.0; 6]);
    let wrong = JointTerms::NONE
        .parameters(&plant_model.scale_masses(1.01).unwrap(), &zeros, &zeros)
        .unwrap();
    let reference = excitation();
    let start = reference.sample_at(0.0);
    let mut plant = RigidBodyPlant::torque_driven(plant_model.clone()).unwrap();
    let q_start: Vec<f64> = start.q.iter().map(|q| q + 0.05).collect();
    plant.set_state(0.0, &q_start, start.qd.as_slice()).unwrap();
    let per_period = (PERIOD_S / period).round() as usize;
    let steps = per_period * PERIODS as usize;
    let mut m = armctl_control::Measurement::zeros(n);
    let mut tau = vec![0.0; n];
    let mut out = Composite {
        torque_error: vec![torque_error(
            &plant_model,
            controller.estimate(),
            truth.as_slice(),
        )],
        identity_residual: 0.0,
        wrong_residual: 0.0,
        rms_last: 0.0,
    };
    let (mut worst, mut worst_wrong, mut biggest) = (0.0f64, 0.0f64, 0.0f64);
    let mut sum = 0.0;
    for k in 0..steps {
        let t = k as f64 * period;
        plant.measure(&mut m).unwrap();
        m.t = t;
        let r = Reference {
            joint: Some(reference.sample_at(t)),
            cartesian: None,
        };
        controller.step(&m, &r, &mut tau).unwrap();
        controller.applied(&tau);
        if let Some((w, tau_f, _)) = controller.filtered_regression() {
            let tau_f = DVector::from_column_slice(tau_f);
            worst = worst.max((w * &truth - &tau_f).norm());
            worst_wrong = worst_wrong.max((w * &wrong - &tau_f).norm());
            biggest = biggest.max(tau_f.norm());
        }
        if k >= steps - per_period {
            let q_d = &r.joint.as_ref().unwrap().q;
            sum += (0..n).map(|j| (m.q[j] - q_d[j]).powi(2)).sum::<f64>();
        }
        plant.step(&tau, period).unwrap();
        if (k + 1) % per_period == 0 {
            out.torque_error.push(torque_error(
                &plant_model,
                controller.estimate(),
                truth.as_slice(),
            ));
        }
    }
    out.identity_residual = worst / biggest.max(f64::MIN_POSITIVE);
    out.wrong_residual = worst_wrong / biggest.max(f64::MIN_POSITIVE);
    out.rms_last = (sum / (per_period * n) as f64).sqrt();
    out
}

/// Composite Slotine–Li (Slotine & Li 1989) on the run above: (1) the
/// filtered-torque regression of the controller's own filters holds with
/// the true π, τ_f = W π, up to the first-order-hold error (and a π off by
/// 1 % misses it by far more); (3) the torque error of θ̂ along the
/// reference falls faster than with the plain law (same Γ, same run), and
/// tracking stays as good (within 5 %).
#[test]
fn composite_adaptation_learns_the_torque_faster_than_plain() {
    let composite = armctl_control::CompositeConfig {
        filter_bandwidth: COMPOSITE_A,
        kappa: COMPOSITE_KAPPA,
    };
    let plain = run_by_hand(2.0, None);
    let comp = run_by_hand(2.0, Some(composite));
    eprintln!(
        "PUMA 560, masses +50 %, Γ = relative_gamma(2): torque error of θ̂ along the reference per \
         period (N m), plain {:.3?}, composite (a = {COMPOSITE_A}, κ = {COMPOSITE_KAPPA:e}) {:.3?}; \
         last-period RMS joint error plain {:.3e}, composite {:.3e} rad; τ_f = W π residual {:.2e} \
         (π × 1.01: {:.2e}) of max ‖τ_f‖",
        plain.torque_error,
        comp.torque_error,
        plain.rms_last,
        comp.rms_last,
        comp.identity_residual,
        comp.wrong_residual
    );
    assert!(comp.identity_residual < 1e-5, "{:e}", comp.identity_residual);
    assert!(comp.wrong_residual > 100.0 * comp.identity_residual);
    assert_eq!(plain.torque_error[0], comp.torque_error[0]);
    for k in 1..plain.torque_error.len() {
        assert!(
            comp.torque_error[k] < plain.torque_error[k],
            "after {k} periods: composite {:.3e}, plain {:.3e}",
            comp.torque_error[k],
            plain.torque_error[k]
        );
    }
    // Measured (docs/identification.md): 0.57× after one period, 0.66×
    // after eight; composite reaches plain's eight-period error in one.
    assert!(comp.torque_error[1] <= 0.6 * plain.torque_error[1]);
    assert!(comp.torque_error[8] <= 0.7 * plain.torque_error[8]);
    assert!(comp.torque_error[1] <= plain.torque_error[8]);
    // Tracking is not what the composite term buys (s already drives θ̂):
    // it stays within 5 % of the plain law's.
    assert!(comp.rms_last <= 1.05 * plain.rms_last);
}

/// The composite settings of the test above (also the scenario file's):
/// κ = 0.1 is a factor 3–10 inside the stability limit of the Euler update
/// with this Γ (κ = 0.3 runs, κ = 1 diverges).
const COMPOSITE_A: f64 = 20.0;
const COMPOSITE_KAPPA: f64 = 0.1;
