//! Simulated identification of the PUMA 560 and the UR5 end to end, through
//! the `armctl identify` pipeline (`armctl_scenario::identify`) on the
//! scenario files `cargo xtask reproduce` runs (`xtask/scenarios/
//! identify_*.toml`: the settings are stated there): base parameters of the
//! nominal model, an optimised excitation, a closed-loop RK4 simulation
//! through the project's `Runner` + `RigidBodyPlant`, weighted least squares
//! and the physically consistent fit, validation on a fresh trajectory.
//!
//! The checks are independent of the pipeline: the truth comes from the
//! models and drive tables here (`robots::puma560()`, RTB's
//! `puma560_drives()`), not from the pipeline's record of the plant;
//! coverage is counted from the estimates and σ; the validation RMS is
//! compared with the σ_τ of the file; the identified URDF is reloaded.

use armctl_dynamics::{robots, JointTerms, Model};
use armctl_estimation::identification::{pseudo_inertia_min_eigenvalues, IdentificationData};
use armctl_scenario::identify::{self, schema::Derivatives, schema::NoiseSpec, Identification};
use armctl_scenario::schema::PerJoint;
use nalgebra::DVector;
use std::path::PathBuf;

fn scenario(name: &str) -> identify::LoadedIdentification {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../xtask/scenarios")
        .join(format!("identify_{name}.toml"));
    identify::load_identification(&path).unwrap()
}

/// The true full parameter vector, from the model and RTB's drive table.
fn truth(name: &str, terms: JointTerms) -> DVector<f64> {
    match name {
        "puma560" => {
            let drives = robots::puma560_drives();
            let armature: Vec<f64> = drives.iter().map(|d| d.reflected_inertia()).collect();
            let viscous: Vec<f64> = drives
                .iter()
                .map(|d| d.viscous * d.gear_ratio * d.gear_ratio)
                .collect();
            let m = robots::puma560().with_armature(&armature).unwrap();
            IdentificationData::parameters_of(&m, terms, &viscous, &[0.0; 6]).unwrap()
        }
        "ur5" => IdentificationData::parameters_of(&robots::ur5(), terms, &[0.0; 6], &[0.0; 6]).unwrap(),
        _ => unreachable!(),
    }
}

fn run(loaded: &identify::LoadedIdentification) -> Identification {
    identify::identify(loaded, &mut |_, _, _| {}).unwrap()
}

fn noise_free_recovery(name: &str) {
    let mut loaded = scenario(name);
    loaded.spec.noise = NoiseSpec {
        torque_sigma: PerJoint::All(0.0),
        ..NoiseSpec::default()
    };
    loaded.spec.filter.derivatives = Derivatives::Simulator;
    loaded.spec.estimator.physical.enabled = false;
    let id = run(&loaded);
    let beta = id.base.base_values(truth(name, id.terms).as_slice()).unwrap();
    let mut worst = 0.0f64;
    for (i, r) in id.rows.iter().enumerate() {
        let err = (r.estimate - beta[i]).abs() / beta[i].abs().max(1e-6);
        worst = worst.max(err);
        assert!(
            err <= 1e-6,
            "{name}: {} = {} vs {} ({err:e})",
            r.name,
            r.estimate,
            beta[i]
        );
    }
    eprintln!(
        "{name}: noise-free worst relative error {worst:e} over {} base parameters; excitation condition {:.1}",
        id.rows.len(),
        id.excitation.condition
    );
    assert!(id.excitation.condition < 1e4);
}

#[test]
fn puma560_noise_free_recovers_base_parameters() {
    noise_free_recovery("puma560");
}

#[test]
fn ur5_noise_free_recovers_base_parameters() {
    noise_free_recovery("ur5");
}

fn noisy_identification(name: &str) {
    let loaded = scenario(name);
    let id = run(&loaded);
    let n = id.nominal.nv();
    let beta = id.base.base_values(truth(name, id.terms).as_slice()).unwrap();
    let z: Vec<f64> = (0..id.base.rank())
        .map(|i| (id.ls.parameters[i] - beta[i]) / id.ls.std_dev[i])
        .collect();
    let within = z.iter().filter(|z| z.abs() <= 3.0).count();
    for (i, r) in id.rows.iter().enumerate() {
        eprintln!(
            "  {:40} true {:>12.5e}  est {:>12.5e}  %σ {:>8.3}  z {:>6.2}",
            r.name, beta[i], r.estimate, r.percent_sigma, z[i]
        );
    }
    eprintln!("{name}: {within}/{} base parameters within 3σ", z.len());
    assert!(
        within as f64 >= 0.95 * z.len() as f64,
        "{name}: {within}/{}",
        z.len()
    );
    // the pipeline's own truth and z agree with the independent ones
    for (i, r) in id.rows.iter().enumerate() {
        assert!(
            (r.truth - beta[i]).abs() <= 1e-9 * beta[i].abs().max(1.0),
            "{name}: {}",
            r.name
        );
    }

    // Validation on the fresh trajectory against the file's σ_τ.
    let sigma = match &loaded.spec.noise.torque_sigma {
        PerJoint::Each(v) => v.clone(),
        PerJoint::All(s) => vec![*s; n],
    };
    for (j, (rms, s)) in id.validation.rms_ls.iter().zip(&sigma).enumerate() {
        eprintln!(
            "{name}: joint {}: validation torque RMS {rms:.4} vs noise floor {s:.4} ({:.2}×)",
            j + 1,
            rms / s
        );
        assert!(*rms <= 1.5 * s, "{name} joint {}", j + 1);
    }

    // The consistent fit: every body PSD (recomputed here), its base values within 3σ_LS.
    let fit = id.consistent.as_ref().expect("the files turn the fit on");
    let eig = pseudo_inertia_min_eigenvalues(fit.parameters.as_slice(), n);
    assert!(eig.iter().all(|e| *e >= -1e-12), "{name}: {eig:?}");
    let beta_pc = id.base.base_values(fit.parameters.as_slice()).unwrap();
    let within_pc = (0..id.base.rank())
        .filter(|&i| ((beta_pc[i] - beta[i]) / id.ls.std_dev[i]).abs() <= 3.0)
        .count();
    let ls_not_psd = id.ls_min_eigenvalues.iter().filter(|e| **e < -1e-12).count();
    eprintln!(
        "{name}: consistent fit ({} iterations): {within_pc}/{} within 3σ_LS; plain LS completed with the prior: {ls_not_psd} bodies not PSD",
        fit.iterations,
        beta.len()
    );
    assert!(
        within_pc as f64 >= 0.95 * beta.len() as f64,
        "{name}: {within_pc}"
    );

    // The identified URDF reloads to the identified parameters.
    let urdf = id.urdf().expect("a consistent model");
    let reloaded = Model::from_urdf_str(&urdf).unwrap();
    let written = id.identified.as_ref().unwrap().dynamic_parameters();
    let back = reloaded.dynamic_parameters();
    assert_eq!(reloaded.nv(), n);
    let scale = written.amax();
    assert!(
        (back - &written).amax() <= 1e-9 * scale,
        "{name}: URDF round trip"
    );
    assert_eq!(
        &written,
        &DVector::from_column_slice(&fit.parameters.as_slice()[..10 * n])
    );

    // The report and the JSON name the same numbers.
    let md = id.report_markdown(&[]);
    assert!(
        md.contains(&format!("{within} of {} base parameters within 3σ", z.len())),
        "{md}"
    );
    let summary = id.summary();
    assert_eq!(summary.within_3_sigma, within);
    assert_eq!(summary.validation.rms_ls, id.validation.rms_ls);
}

#[test]
fn puma560_noisy_identification() {
    noisy_identification("puma560");
}

#[test]
fn ur5_noisy_identification() {
    noisy_identification("ur5");
}

#[test]
fn identification_is_deterministic() {
    let mut loaded = scenario("ur5");
    // short: one 5 s period, few evaluations (determinism, not accuracy)
    loaded.spec.excitation.period_s = 5.0;
    loaded.spec.excitation.periods = 1.0;
    loaded.spec.excitation.evaluations = 5;
    loaded.spec.validation.evaluations = 2;
    loaded.spec.estimator.physical.enabled = false;
    // Debug text: exact (round-trip) numbers, and NaN (no consistent fit) equal to itself
    let a = format!("{:?}", run(&loaded).summary());
    let b = format!("{:?}", run(&loaded).summary());
    assert!(a == b, "two runs of one scenario differ");
}
