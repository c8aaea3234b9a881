//! Simulated identification of the PUMA 560 and the UR5 end to end: base
//! parameters of the model, an excitation optimised for their condition
//! number, a closed-loop RK4 simulation tracking it, then weighted least
//! squares and the physically consistent fit, checked against the truth.
//!
//! Plant: ABA of the true model (the PUMA with its drives' reflected rotor
//! inertia Jm·G² as armature and viscous friction B·G², both from RTB; the
//! UR5 rigid body only), RK4 at 1 kHz, torques held over each step. The
//! tracking controller is computed torque on a nominal model (every mass
//! and inertia +20 %) plus PD (ω = 10 rad/s, critically damped) on the
//! *measured* state. Measurements (the
//! project's sensor model: zero-mean Gaussian, seeded): joint positions
//! with σ_q = 1e-4 rad (a 16-bit encoder's resolution order), the
//! controller's velocity with σ_v = 1e-3 rad/s, joint torques with σ_τ per
//! joint (below). q̇ and q̈ for identification come from the measured q
//! through the zero-phase Butterworth filter (order 4, 10 Hz, forward and
//! backward) and central differences, decimated to 100 Hz, one second
//! dropped at each end.

// Index loops over joints read like the equations.
#![allow(clippy::needless_range_loop)]

use armctl_dynamics::{aba, crba, rnea, robots, JointTerms, Model};
use armctl_estimation::identification::{
    joint_derivatives, least_squares, physically_consistent_fit, pseudo_inertia_min_eigenvalues,
    BaseParameterOptions, BaseParameters, IdentificationData, LeastSquaresOptions, LsEstimate,
    PhysicalOptions, ZeroPhaseLowPass,
};
use armctl_rng::Rng;
use armctl_trajectory::excitation::{
    optimise_excitation, ExcitationLimits, ExcitationOptions, FourierExcitation,
};
use armctl_trajectory::JointTrajectory;
use nalgebra::DVector;

const DT: f64 = 1e-3;
const DECIMATION: usize = 10;
const SIGMA_Q: f64 = 1e-4;
const SIGMA_V: f64 = 1e-3;

/// One identification case: the true arm and what is known about it.
struct Case {
    name: &'static str,
    truth: Model,
    viscous: Vec<f64>,
    terms: JointTerms,
    sigma_tau: Vec<f64>,
    limits: ExcitationLimits,
}

fn puma() -> Case {
    let drives = robots::puma560_drives();
    let armature: Vec<f64> = drives.iter().map(|d| d.reflected_inertia()).collect();
    let viscous = drives
        .iter()
        .map(|d| d.viscous * d.gear_ratio * d.gear_ratio)
        .collect();
    let truth = robots::puma560().with_armature(&armature).unwrap();
    let limits = ExcitationLimits::from_model(&truth, 1.0, 3.0);
    Case {
        name: "puma560",
        truth,
        viscous,
        terms: JointTerms {
            armature: true,
            viscous: true,
            coulomb: false,
        },
        sigma_tau: vec![0.5, 0.5, 0.5, 0.05, 0.05, 0.05],
        limits,
    }
}

fn ur5() -> Case {
    let truth = robots::ur5();
    let mut limits = ExcitationLimits::from_model(&truth, 1.0, 3.0);
    // Keep the elbow off its stretched-out singularity and the wrist busy but bounded.
    for j in 0..6 {
        limits.lower[j] = limits.lower[j].max(-2.5);
        limits.upper[j] = limits.upper[j].min(2.5);
    }
    Case {
        name: "ur5",
        viscous: vec![0.0; 6],
        truth,
        terms: JointTerms::NONE,
        sigma_tau: vec![0.5, 0.5, 0.5, 0.05, 0.05, 0.05],
        limits,
    }
}

/// A record sampled every step: true state, true q̈, applied and measured
/// torques, measured positions.
struct Record {
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
    qdd: Vec<Vec<f64>>,
    tau: Vec<Vec<f64>>,
    q_meas: Vec<Vec<f64>>,
    tau_meas: Vec<Vec<f64>>,
}

/// Closed-loop RK4 simulation of `case` tracking `reference`.
fn simulate(case: &Case, reference: &FourierExcitation, seed: u64) -> Record {
    let plant = &case.truth;
    let n = plant.nv();
    let nominal = plant.scale_masses(1.2).unwrap();
    let mut pd = plant.data();
    let mut nd = nominal.data();
    let mut rng = Rng::seed_from_u64(seed);
    let steps = (reference.duration() / DT).round() as usize;
    let s0 = reference.sample_at(0.0);
    let (mut q, mut qd) = (s0.q.as_slice().to_vec(), s0.qd.as_slice().to_vec());
    let m0 = crba(&nominal, &mut nd, &q).unwrap().clone();
    let gains: Vec<(f64, f64)> = (0..n)
        .map(|j| {
            let inertia = m0[(j, j)] + nominal.armature()[j];
            // ω = 10 rad/s, ζ = 1: stiff enough to track, soft enough that
            // the feedback on measurement noise stays well below σ_τ.
            (inertia * 100.0, inertia * 20.0)
        })
        .collect();
    let accel = |pd: &mut armctl_dynamics::Data, q: &[f64], qd: &[f64], tau: &[f64]| -> Vec<f64> {
        let net: Vec<f64> = (0..n).map(|j| tau[j] - case.viscous[j] * qd[j]).collect();
        aba(plant, pd, q, qd, &net).unwrap().as_slice().to_vec()
    };
    let mut rec = Record {
        q: vec![],
        qd: vec![],
        qdd: vec![],
        tau: vec![],
        q_meas: vec![],
        tau_meas: vec![],
    };
    for k in 0..=steps {
        let t = k as f64 * DT;
        let r = reference.sample_at(t);
        let q_meas: Vec<f64> = q.iter().map(|x| x + rng.normal(SIGMA_Q)).collect();
        let qd_meas: Vec<f64> = qd.iter().map(|x| x + rng.normal(SIGMA_V)).collect();
        let ff = rnea(
            &nominal,
            &mut nd,
            r.q.as_slice(),
            r.qd.as_slice(),
            r.qdd.as_slice(),
        )
        .unwrap()
        .clone();
        let tau: Vec<f64> = (0..n)
            .map(|j| {
                ff[j]
                    + 1.2 * case.viscous[j] * r.qd[j]
                    + gains[j].0 * (r.q[j] - q_meas[j])
                    + gains[j].1 * (r.qd[j] - qd_meas[j])
            })
            .collect();
        let qdd = accel(&mut pd, &q, &qd, &tau);
        rec.tau_meas
            .push((0..n).map(|j| tau[j] + rng.normal(case.sigma_tau[j])).collect());
        rec.q.push(q.clone());
        rec.qd.push(qd.clone());
        rec.qdd.push(qdd.clone());
        rec.tau.push(tau.clone());
        rec.q_meas.push(q_meas);
        if k == steps {
            break;
        }
        // RK4 with τ held.
        let add =
            |x: &[f64], d: &[f64], h: f64| -> Vec<f64> { x.iter().zip(d).map(|(a, b)| a + h * b).collect() };
        let k1v = qdd;
        let k1q = qd.clone();
        let q2 = add(&q, &k1q, 0.5 * DT);
        let v2 = add(&qd, &k1v, 0.5 * DT);
        let k2v = accel(&mut pd, &q2, &v2, &tau);
        let q3 = add(&q, &v2, 0.5 * DT);
        let v3 = add(&qd, &k2v, 0.5 * DT);
        let k3v = accel(&mut pd, &q3, &v3, &tau);
        let q4 = add(&q, &v3, DT);
        let v4 = add(&qd, &k3v, DT);
        let k4v = accel(&mut pd, &q4, &v4, &tau);
        for j in 0..n {
            q[j] += DT / 6.0 * (k1q[j] + 2.0 * v2[j] + 2.0 * v3[j] + v4[j]);
            qd[j] += DT / 6.0 * (k1v[j] + 2.0 * k2v[j] + 2.0 * k3v[j] + k4v[j]);
        }
    }
    rec
}

/// Identification data from a record: exact simulator states (noise-free)
/// or filtered measured positions and measured torques (noisy).
fn data_from(case: &Case, rec: &Record, noisy: bool) -> IdentificationData {
    let len = rec.q.len();
    let mut data = IdentificationData::with_capacity(&case.truth, case.terms, len / DECIMATION + 1);
    let skip = (1.0 / DT) as usize;
    if noisy {
        let filter = ZeroPhaseLowPass::butterworth(4, 10.0, 1.0 / DT).unwrap();
        let [q, qd, qdd] = joint_derivatives(&rec.q_meas, DT, &filter).unwrap();
        for k in (skip..len - skip).step_by(DECIMATION) {
            data.push(&q[k], &qd[k], &qdd[k], &rec.tau_meas[k]).unwrap();
        }
    } else {
        for k in (0..len).step_by(DECIMATION) {
            data.push(&rec.q[k], &rec.qd[k], &rec.qdd[k], &rec.tau[k])
                .unwrap();
        }
    }
    assert_eq!(data.regressor().ncols(), case.terms.columns(&case.truth));
    data
}

struct Identified {
    base: BaseParameters,
    truth: DVector<f64>,
    ls: LsEstimate,
    data: IdentificationData,
    condition: f64,
}

fn identify(case: &Case, noisy: bool, seed: u64) -> Identified {
    let base = BaseParameters::of_model(&case.truth, case.terms, &BaseParameterOptions::default()).unwrap();
    let design = optimise_excitation(
        &case.truth,
        case.terms,
        base.independent(),
        &case.limits,
        &ExcitationOptions {
            evaluations: 150,
            periods: 2.0,
            seed,
            ..Default::default()
        },
    )
    .unwrap();
    let rec = simulate(case, &design.trajectory, seed);
    let data = data_from(case, &rec, noisy);
    let wb = base.base_regressor(&data.regressor()).unwrap();
    let ls = least_squares(
        &wb,
        data.torques(),
        case.truth.nv(),
        &LeastSquaresOptions::default(),
    )
    .unwrap();
    let pi_truth =
        IdentificationData::parameters_of(&case.truth, case.terms, &case.viscous, &[0.0; 6]).unwrap();
    let truth = base.base_values(pi_truth.as_slice()).unwrap();
    eprintln!(
        "{}: {} base parameters of {} (rank gap {:.1e}); excitation condition {:.1} (start {:.1}); LS condition {:.1}",
        case.name,
        base.rank(),
        base.n_parameters(),
        base.rank_gap(),
        design.condition,
        design.initial_condition,
        ls.condition
    );
    Identified {
        base,
        truth,
        ls,
        data,
        condition: design.condition,
    }
}

fn noise_free_recovery(case: Case) {
    let id = identify(&case, false, 21);
    let mut worst = 0.0f64;
    for (i, (est, tru)) in id.ls.parameters.iter().zip(id.truth.iter()).enumerate() {
        let err = (est - tru).abs() / tru.abs().max(1e-6);
        worst = worst.max(err);
        assert!(
            err <= 1e-6,
            "{}: {} = {est} vs {tru} ({err:e})",
            case.name,
            id.base.names()[i]
        );
    }
    eprintln!("{}: noise-free worst relative error {worst:e}", case.name);
    assert!(id.condition < 1e4);
}

#[test]
fn puma560_noise_free_recovers_base_parameters() {
    noise_free_recovery(puma());
}

#[test]
fn ur5_noise_free_recovers_base_parameters() {
    noise_free_recovery(ur5());
}

fn noisy_identification(case: Case) {
    let id = identify(&case, true, 33);
    let n = case.truth.nv();
    let z: Vec<f64> = (0..id.base.rank())
        .map(|i| (id.ls.parameters[i] - id.truth[i]) / id.ls.std_dev[i])
        .collect();
    let within = z.iter().filter(|z| z.abs() <= 3.0).count();
    let pct = id.ls.relative_std_percent();
    for i in 0..id.base.rank() {
        eprintln!(
            "  {:40} true {:>12.5e}  est {:>12.5e}  %σ {:>8.3}  z {:>6.2}",
            id.base.names()[i],
            id.truth[i],
            id.ls.parameters[i],
            pct[i],
            z[i]
        );
    }
    eprintln!(
        "{}: {within}/{} base parameters within 3σ; joint σ̂ {:?}",
        case.name,
        z.len(),
        id.ls.joint_sigma
    );
    assert!(
        within as f64 >= 0.95 * z.len() as f64,
        "{}: {within}/{}",
        case.name,
        z.len()
    );

    // Validation on a fresh trajectory (another seed), measured and filtered the same way.
    let fresh = identify_validation(&case, &id);
    for j in 0..n {
        eprintln!(
            "{}: joint {j}: validation torque RMS {:.4} vs noise floor σ_τ {:.4} ({:.2}×)",
            case.name,
            fresh[j],
            case.sigma_tau[j],
            fresh[j] / case.sigma_tau[j]
        );
        assert!(fresh[j] <= 1.5 * case.sigma_tau[j], "{} joint {j}", case.name);
    }

    // Physically consistent estimate against a +30 % prior.
    let prior_model = case.truth.scale_masses(1.3).unwrap();
    let viscous_prior: Vec<f64> = case.viscous.iter().map(|v| 1.3 * v).collect();
    let prior =
        IdentificationData::parameters_of(&prior_model, case.terms, &viscous_prior, &[0.0; 6]).unwrap();
    let w = id.data.regressor();
    let rows = w.nrows();
    let weights: Vec<f64> = (0..rows).map(|k| 1.0 / id.ls.joint_sigma[k % n]).collect();
    let fit = physically_consistent_fit(
        &w,
        id.data.torques(),
        &weights,
        n,
        &PhysicalOptions::with_prior(prior.clone()),
    )
    .unwrap();
    assert!(
        fit.min_eigenvalues.iter().all(|e| *e >= -1e-12),
        "{}: {:?}",
        case.name,
        fit.min_eigenvalues
    );
    // The plain LS estimate completed with the same prior (π₀ + K⁺(β̂ − K π₀)).
    let k = id.base.regrouping();
    let kkt = k * k.transpose();
    let correction = k.transpose() * kkt.cholesky().unwrap().solve(&(&id.ls.parameters - k * &prior));
    let pi_ls = &prior + correction;
    let ls_eigs = pseudo_inertia_min_eigenvalues(pi_ls.as_slice(), n);
    let consistent_base = id.base.base_values(fit.parameters.as_slice()).unwrap();
    let z_pc: Vec<f64> = (0..id.base.rank())
        .map(|i| (consistent_base[i] - id.truth[i]) / id.ls.std_dev[i])
        .collect();
    let within_pc = z_pc.iter().filter(|z| z.abs() <= 3.0).count();
    let not_psd = ls_eigs.iter().filter(|e| **e < -1e-12).count();
    eprintln!(
        "{}: physically consistent fit ({} iterations, converged {}): min pseudo-inertia eigenvalues {:?}, {within_pc}/{} base parameters within 3σ_LS of truth; plain LS completed with the same prior: {:?} ({not_psd} bodies not PSD)",
        case.name,
        fit.iterations,
        fit.converged,
        fit.min_eigenvalues.iter().map(|e| format!("{e:.2e}")).collect::<Vec<_>>(),
        z_pc.len(),
        ls_eigs.iter().map(|e| format!("{e:.2e}")).collect::<Vec<_>>(),
    );
    assert!(
        within_pc as f64 >= 0.95 * z_pc.len() as f64,
        "{}: {within_pc}/{}",
        case.name,
        z_pc.len()
    );
}

/// Torque RMS per joint of the LS estimate on a fresh excitation.
fn identify_validation(case: &Case, id: &Identified) -> Vec<f64> {
    let design = optimise_excitation(
        &case.truth,
        case.terms,
        id.base.independent(),
        &case.limits,
        &ExcitationOptions {
            evaluations: 20,
            periods: 1.0,
            seed: 4242,
            ..Default::default()
        },
    )
    .unwrap();
    let rec = simulate(case, &design.trajectory, 4242);
    let data = data_from(case, &rec, true);
    let wb = id.base.base_regressor(&data.regressor()).unwrap();
    let pred = &wb * &id.ls.parameters;
    let n = case.truth.nv();
    (0..n)
        .map(|j| {
            let (s, c) = (j..pred.len()).step_by(n).fold((0.0, 0), |(s, c), k| {
                (s + (pred[k] - data.torques()[k]).powi(2), c + 1)
            });
            (s / c as f64).sqrt()
        })
        .collect()
}

#[test]
fn puma560_noisy_identification() {
    noisy_identification(puma());
}

#[test]
fn ur5_noisy_identification() {
    noisy_identification(ur5());
}
