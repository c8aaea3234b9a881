//! The identification pipeline: base parameters → excitation → simulated,
//! measured run → filtered q, q̇, q̈ → weighted LS and the physically
//! consistent fit → validation on a fresh trajectory.

use super::schema::{Derivatives, FilterSpec, IdentifySpec, WeightingChoice};
use super::simulate::{simulate, Record, Stage};
use super::{IdentifyError, LoadedIdentification};
use crate::build::per_joint;
use crate::build::robot;
use crate::error::{Problem, ScenarioError};
use armctl_dynamics::{aba, JointTerms, Model};
use armctl_estimation::identification::{
    joint_derivatives, least_squares, physically_consistent_fit, pseudo_inertia_min_eigenvalues,
    BaseParameterOptions, BaseParameters, IdentificationData, IdentificationError, LeastSquaresOptions,
    LsEstimate, PhysicalEstimate, PhysicalOptions, Weighting, ZeroPhaseLowPass,
};
use armctl_trajectory::{optimise_excitation, ExcitationDesign, ExcitationLimits, ExcitationOptions};
use nalgebra::{DMatrix, DVector};

/// One base parameter: truth, estimate, σ.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BaseRow {
    /// Its name (`m2 + m3`, …).
    pub name: String,
    /// The true value (from the plant's model and drives).
    pub truth: f64,
    /// The weighted LS estimate.
    pub estimate: f64,
    /// Its standard deviation.
    pub std_dev: f64,
    /// 100 σ / |estimate|.
    pub percent_sigma: f64,
    /// (estimate − truth) / σ.
    pub z: f64,
    /// The physically consistent estimate's value of this combination (NaN without the fit).
    pub consistent: f64,
}

/// Torque prediction on the validation trajectory, per joint.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ValidationResult {
    /// RMS of measured − predicted (LS estimate), N m or N.
    pub rms_ls: Vec<f64>,
    /// The same for the physically consistent estimate (NaN without it).
    pub rms_consistent: Vec<f64>,
    /// RMS of noise-free drive torque − predicted (LS): the model error alone.
    pub rms_ls_noise_free: Vec<f64>,
    /// The noise floor: the torque sensor's σ_τ.
    pub noise_floor: Vec<f64>,
    /// Samples compared.
    pub samples: usize,
    /// Condition number of the validation trajectory's design.
    pub condition: f64,
    /// Sample times, measured and predicted (LS) torques per joint (for the figure).
    #[serde(skip)]
    pub t: Vec<f64>,
    /// Measured torques, `[joint][sample]`.
    #[serde(skip)]
    pub measured: Vec<Vec<f64>>,
    /// Predicted torques (LS), `[joint][sample]`.
    #[serde(skip)]
    pub predicted: Vec<Vec<f64>>,
}

/// Everything an identification found.
#[derive(Debug, Clone)]
pub struct Identification {
    /// Scenario name.
    pub name: String,
    /// Its description.
    pub description: Option<String>,
    /// The nominal model (the regressor's kinematics).
    pub nominal: Model,
    /// The per-joint regressor columns.
    pub terms: JointTerms,
    /// The base-parameter analysis.
    pub base: BaseParameters,
    /// The identification excitation.
    pub excitation: ExcitationDesign,
    /// One row per base parameter.
    pub rows: Vec<BaseRow>,
    /// The weighted LS estimate.
    pub ls: LsEstimate,
    /// The physically consistent fit (None when off).
    pub consistent: Option<PhysicalEstimate>,
    /// Per body, the smallest pseudo-inertia eigenvalue of the LS estimate
    /// completed with the prior (π₀ + K⁺(β̂ − K π₀)).
    pub ls_min_eigenvalues: Vec<f64>,
    /// That completed LS estimate (full parameter vector).
    pub ls_completed: DVector<f64>,
    /// The prior of the consistent fit (and of the LS completion).
    pub prior: DVector<f64>,
    /// The true full parameter vector.
    pub truth: DVector<f64>,
    /// The validation.
    pub validation: ValidationResult,
    /// The identified model (consistent fit, else the completed LS) with
    /// its armature, when it is a valid model.
    pub identified: Option<Model>,
    /// Samples in the estimate.
    pub samples: usize,
    /// The torque sensor's σ per joint.
    pub torque_sigma: Vec<f64>,
    /// The settings, as read.
    pub spec: IdentifySpec,
    /// Findings that did not stop the pipeline.
    pub warnings: Vec<String>,
    /// The largest distance either simulated run took a joint beyond its limits (rad or m).
    pub max_joint_limit_violation: f64,
}

/// Runs the whole pipeline; `progress(stage, k, total)` is called on every
/// simulated sample.
pub fn identify(
    loaded: &LoadedIdentification,
    progress: &mut dyn FnMut(Stage, usize, usize),
) -> Result<Identification, IdentifyError> {
    let spec = &loaded.spec;
    let nominal = robot::model_of(&spec.robot, &loaded.base_dir)?;
    let n = nominal.nv();
    check(spec)?;
    let torque_sigma = per_joint("noise.torque_sigma", &spec.noise.torque_sigma, n)?;
    if let Some(j) = torque_sigma.iter().position(|s| !(s.is_finite() && *s >= 0.0)) {
        return Err(ScenarioError::invalid(
            format!("noise.torque_sigma[{j}]"),
            Problem::Negative(torque_sigma[j]),
        )
        .into());
    }
    let e = &spec.estimator;
    let terms = JointTerms {
        armature: e.armature,
        viscous: e.viscous,
        coulomb: e.coulomb,
    };
    let base = BaseParameters::of_model(&nominal, terms, &BaseParameterOptions::default())
        .map_err(estimation("base parameters of the nominal model"))?;
    let x = &spec.excitation;
    let limits = limits(&nominal, spec);
    let options = |evaluations, seed, periods| ExcitationOptions {
        base_frequency_hz: 1.0 / x.period_s,
        harmonics: x.harmonics,
        samples: x.samples,
        evaluations,
        seed,
        periods,
        ..ExcitationOptions::default()
    };
    let design = optimise_excitation(
        &nominal,
        terms,
        base.independent(),
        &limits,
        &options(x.evaluations, x.search_seed.unwrap_or(spec.seed), x.periods),
    )
    .map_err(|source| ScenarioError::Excitation {
        key: "excitation".into(),
        source,
    })?;
    let rec = simulate(
        spec,
        &loaded.base_dir,
        &design.trajectory,
        spec.seed,
        &torque_sigma,
        Stage::Identification,
        progress,
    )?;
    let mut warnings = rec.warnings.clone();
    if !rec.drives.asymmetric_coulomb.is_empty() && terms.coulomb {
        warnings.push(format!(
            "joints {:?} have direction-dependent Coulomb friction; the regressor's column is symmetric \
             (the truth reported is the mean)",
            rec.drives
                .asymmetric_coulomb
                .iter()
                .map(|j| j + 1)
                .collect::<Vec<_>>()
        ));
    }
    let (data, _, _) = measured_data(&nominal, terms, &rec, &spec.filter)?;
    let w = data.regressor();
    let wb = base.base_regressor(&w).map_err(estimation("base regressor"))?;
    let ls = least_squares(
        &wb,
        data.torques(),
        n,
        &LeastSquaresOptions {
            weighting: match e.weighting {
                WeightingChoice::PerJoint => Weighting::PerJoint,
                WeightingChoice::None => Weighting::None,
            },
            max_condition: e
                .max_condition
                .unwrap_or(LeastSquaresOptions::default().max_condition),
        },
    )
    .map_err(estimation("weighted least squares"))?;

    // Truth and prior, full parameter vectors.
    let d = &rec.drives;
    let truth_model = rec
        .truth
        .with_armature(&d.armature)
        .map_err(|s| ScenarioError::rejected("plant", s))?;
    let truth = IdentificationData::parameters_of(&truth_model, terms, &d.viscous, &d.coulomb)
        .map_err(estimation("true parameters"))?;
    let beta_truth = base
        .base_values(truth.as_slice())
        .map_err(estimation("true base parameters"))?;
    let ps = &e.physical;
    let scale = ps.prior_mass_scale;
    let scaled = |v: &[f64]| v.iter().map(|x| x * scale).collect::<Vec<f64>>();
    // a scale of 1 leaves the model as it is (scale_masses rejects some point-mass links)
    let prior_model = if scale == 1.0 {
        Ok(nominal.clone())
    } else {
        nominal.scale_masses(scale)
    }
    .and_then(|m| m.with_armature(&scaled(&d.armature)))
    .map_err(|s| ScenarioError::rejected("estimator.physical.prior_mass_scale", s))?;
    let prior =
        IdentificationData::parameters_of(&prior_model, terms, &scaled(&d.viscous), &scaled(&d.coulomb))
            .map_err(estimation("prior parameters"))?;

    let consistent = if ps.enabled {
        let rows = w.nrows();
        let weights: Vec<f64> = (0..rows).map(|k| 1.0 / ls.joint_sigma[k % n]).collect();
        let mut opts = PhysicalOptions::with_prior(prior.clone());
        if let Some(g) = ps.prior_weight {
            opts.prior_weight = g;
        }
        if let Some(it) = ps.max_iterations {
            opts.max_iterations = it;
        }
        Some(
            physically_consistent_fit(&w, data.torques(), &weights, n, &opts)
                .map_err(estimation("physically consistent fit"))?,
        )
    } else {
        None
    };
    let pi_ls = complete(&base, &ls.parameters, &prior).map_err(estimation("completing the LS estimate"))?;
    let ls_min_eigenvalues = pseudo_inertia_min_eigenvalues(pi_ls.as_slice(), n);
    let beta_pc = match &consistent {
        Some(c) => Some(
            base.base_values(c.parameters.as_slice())
                .map_err(estimation("consistent base values"))?,
        ),
        None => None,
    };
    let pct = ls.relative_std_percent();
    let rows = (0..base.rank())
        .map(|i| BaseRow {
            name: base.names()[i].clone(),
            truth: beta_truth[i],
            estimate: ls.parameters[i],
            std_dev: ls.std_dev[i],
            percent_sigma: pct[i],
            z: (ls.parameters[i] - beta_truth[i]) / ls.std_dev[i],
            consistent: beta_pc.as_ref().map_or(f64::NAN, |b| b[i]),
        })
        .collect();

    // Validation on a fresh trajectory, measured and filtered the same way.
    let v = &spec.validation;
    let fresh = optimise_excitation(
        &nominal,
        terms,
        base.independent(),
        &limits,
        &options(v.evaluations, v.search_seed, v.periods),
    )
    .map_err(|source| ScenarioError::Excitation {
        key: "validation".into(),
        source,
    })?;
    let vrec = simulate(
        spec,
        &loaded.base_dir,
        &fresh.trajectory,
        spec.seed.wrapping_add(1),
        &torque_sigma,
        Stage::Validation,
        progress,
    )?;
    warnings.extend(vrec.warnings.iter().cloned());
    let (vdata, vclean, vt) = measured_data(&nominal, terms, &vrec, &spec.filter)?;
    let vw = vdata.regressor();
    let pred_ls = base
        .base_regressor(&vw)
        .map_err(estimation("validation regressor"))?
        * &ls.parameters;
    let pred_pc = consistent.as_ref().map(|c| &vw * &c.parameters);
    let measured = vdata.torques();
    let rms = |pred: &DVector<f64>, against: &[f64]| -> Vec<f64> {
        (0..n)
            .map(|j| {
                let (s, c) = (j..pred.len()).step_by(n).fold((0.0, 0usize), |(s, c), k| {
                    (s + (pred[k] - against[k]).powi(2), c + 1)
                });
                (s / c.max(1) as f64).sqrt()
            })
            .collect()
    };
    let per_joint_series = |x: &[f64]| -> Vec<Vec<f64>> {
        (0..n)
            .map(|j| x.iter().skip(j).step_by(n).copied().collect())
            .collect()
    };
    let validation = ValidationResult {
        rms_ls: rms(&pred_ls, measured),
        rms_consistent: pred_pc.as_ref().map_or(vec![f64::NAN; n], |p| rms(p, measured)),
        rms_ls_noise_free: rms(&pred_ls, &vclean),
        noise_floor: torque_sigma.clone(),
        samples: vdata.samples(),
        condition: fresh.condition,
        t: vt,
        measured: per_joint_series(measured),
        predicted: per_joint_series(pred_ls.as_slice()),
    };

    // The identified model: the consistent fit, else the completed LS.
    let identified = identified_model(
        &nominal,
        terms,
        consistent.as_ref().map_or(&pi_ls, |c| &c.parameters),
    );
    if identified.is_none() {
        warnings.push(
            "the identified parameters are not a physical model (some body's inertia is not valid): \
             no URDF written; turn on `[estimator.physical]`"
                .into(),
        );
    }
    Ok(Identification {
        name: spec.name.clone().unwrap_or_else(|| "identify".into()),
        description: spec.description.clone(),
        nominal,
        terms,
        base,
        excitation: design,
        rows,
        ls,
        consistent,
        ls_min_eigenvalues,
        ls_completed: pi_ls,
        prior,
        truth,
        validation,
        identified,
        samples: data.samples(),
        torque_sigma,
        spec: spec.clone(),
        warnings,
        max_joint_limit_violation: rec.limit_violation.max(vrec.limit_violation),
    })
}

/// The settings the schema's types do not already bound.
fn check(spec: &IdentifySpec) -> Result<(), ScenarioError> {
    let x = &spec.excitation;
    let f = &spec.filter;
    let positive = [
        ("excitation.period_s", x.period_s),
        ("excitation.periods", x.periods),
        ("excitation.velocity_limit", x.velocity_limit),
        ("excitation.acceleration_limit", x.acceleration_limit),
        ("filter.cutoff_hz", f.cutoff_hz),
        ("validation.periods", spec.validation.periods),
    ];
    for (key, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return Err(ScenarioError::invalid(key, Problem::NotPositive(v)));
        }
    }
    for (key, v) in [
        ("noise.position_sigma", spec.noise.position_sigma),
        ("noise.velocity_sigma", spec.noise.velocity_sigma),
        ("filter.trim_s", f.trim_s),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(ScenarioError::invalid(key, Problem::Negative(v)));
        }
    }
    if let Some(b) = x.position_bound {
        if !(b.is_finite() && b > 0.0) {
            return Err(ScenarioError::invalid(
                "excitation.position_bound",
                Problem::NotPositive(b),
            ));
        }
    }
    if !(x.limits_scale > 0.0 && x.limits_scale <= 1.0) {
        return Err(ScenarioError::invalid(
            "excitation.limits_scale",
            Problem::OutOfRange {
                value: x.limits_scale,
                expected: "in (0, 1]",
            },
        ));
    }
    for (key, v) in [
        ("excitation.harmonics", x.harmonics),
        ("excitation.samples", x.samples),
        ("filter.order", f.order),
        ("filter.decimate", f.decimate),
    ] {
        if v == 0 {
            return Err(ScenarioError::invalid(key, Problem::NotPositive(0.0)));
        }
    }
    if f.cutoff_hz >= 0.5 / spec.tracking.period_s {
        return Err(ScenarioError::invalid(
            "filter.cutoff_hz",
            Problem::OutOfRange {
                value: f.cutoff_hz,
                expected: "below the Nyquist frequency 1/(2 tracking.period_s)",
            },
        ));
    }
    if f.derivatives == Derivatives::Simulator && spec.plant.joint_stops.is_some() {
        return Err(ScenarioError::invalid(
            "filter.derivatives",
            Problem::Conflicts {
                with: "plant.joint_stops",
            },
        ));
    }
    Ok(())
}

/// The model's limits with the excitation's velocity and acceleration
/// limits, each position range shrunk about its middle by `limits_scale`.
fn limits(model: &Model, spec: &IdentifySpec) -> ExcitationLimits {
    let x = &spec.excitation;
    let mut l = ExcitationLimits::from_model(model, x.velocity_limit, x.acceleration_limit);
    for j in 0..model.nv() {
        let (mid, half) = (0.5 * (l.lower[j] + l.upper[j]), 0.5 * (l.upper[j] - l.lower[j]));
        l.lower[j] = mid - x.limits_scale * half;
        l.upper[j] = mid + x.limits_scale * half;
        if let Some(b) = x.position_bound {
            l.lower[j] = l.lower[j].max(-b);
            l.upper[j] = l.upper[j].min(b);
        }
    }
    l
}

fn estimation(step: &'static str) -> impl Fn(IdentificationError) -> IdentifyError {
    move |source| IdentifyError::Estimation { step, source }
}

/// The estimator's data from a record: the filtered measured positions
/// (or the simulator's states), decimated and trimmed; also the noise-free
/// drive torques of the same rows and their times.
fn measured_data(
    nominal: &Model,
    terms: JointTerms,
    rec: &Record,
    f: &FilterSpec,
) -> Result<(IdentificationData, Vec<f64>, Vec<f64>), IdentifyError> {
    let len = rec.t.len();
    let skip = (f.trim_s / rec.period).round() as usize;
    if len <= 2 * skip + 1 {
        return Err(ScenarioError::invalid(
            "filter.trim_s",
            Problem::OutOfRange {
                value: f.trim_s,
                expected: "shorter than half the run",
            },
        )
        .into());
    }
    let mut data = IdentificationData::with_capacity(nominal, terms, (len - 2 * skip) / f.decimate + 1);
    let mut clean = Vec::new();
    let mut times = Vec::new();
    let keep = (skip..len - skip).step_by(f.decimate);
    match f.derivatives {
        Derivatives::Filtered => {
            let filter = ZeroPhaseLowPass::butterworth(f.order, f.cutoff_hz, 1.0 / rec.period)
                .map_err(estimation("the low-pass filter"))?;
            let [q, qd, qdd] =
                joint_derivatives(&rec.q_meas, rec.period, &filter).map_err(estimation("filtering"))?;
            for k in keep {
                data.push(&q[k], &qd[k], &qdd[k], &rec.tau_meas[k])
                    .map_err(estimation("the regressor of a sample"))?;
                clean.extend_from_slice(&rec.tau_drive[k]);
                times.push(rec.t[k]);
            }
        }
        Derivatives::Simulator => {
            let plant = rec
                .truth
                .with_armature(&rec.drives.armature)
                .map_err(|s| ScenarioError::rejected("plant", s))?;
            let mut pd = plant.data();
            for k in keep {
                let qdd = aba(&plant, &mut pd, &rec.q[k], &rec.qd[k], &rec.tau_body[k])
                    .map_err(|source| IdentificationError::Regressor { sample: k, source })
                    .map_err(estimation("the simulator's accelerations"))?
                    .as_slice()
                    .to_vec();
                data.push(&rec.q[k], &rec.qd[k], &qdd, &rec.tau_meas[k])
                    .map_err(estimation("the regressor of a sample"))?;
                clean.extend_from_slice(&rec.tau_drive[k]);
                times.push(rec.t[k]);
            }
        }
    }
    Ok((data, clean, times))
}

/// π₀ + Kᵀ(K Kᵀ)⁻¹(β̂ − K π₀): the full vector nearest the prior with the estimated base values.
fn complete(
    base: &BaseParameters,
    beta: &DVector<f64>,
    prior: &DVector<f64>,
) -> Result<DVector<f64>, IdentificationError> {
    let k: &DMatrix<f64> = base.regrouping();
    let kkt = k * k.transpose();
    // K has full row rank by construction; a failure means a degenerate analysis
    let chol = kkt.cholesky().ok_or(IdentificationError::NothingIdentifiable)?;
    Ok(prior + k.transpose() * chol.solve(&(beta - k * prior)))
}

/// The nominal model with the rigid-body parameters (and armature) of `pi`, if valid.
fn identified_model(nominal: &Model, terms: JointTerms, pi: &DVector<f64>) -> Option<Model> {
    let n = nominal.nv();
    let body = 10 * n;
    let m = nominal.with_dynamic_parameters(&pi.as_slice()[..body]).ok()?;
    if terms.armature {
        // per joint: Ia first, then Fv, Fc where on
        let armature: Vec<f64> = (0..n).map(|j| pi[body + j * terms.per_joint()]).collect();
        m.with_armature(&armature).ok()
    } else {
        Some(m)
    }
}
