//! What an [`Identification`] writes: `REPORT.md` (true against identified
//! base parameters with %σ, condition numbers, the PSD check per body for
//! plain LS and for the consistent fit, torque prediction on the fresh
//! validation trajectory against the noise floor), `identification.json`
//! ([`Summary`]), the figures and the identified URDF. Rendering only: the
//! callers (`armctl identify`, `cargo xtask reproduce`) write the files.

use super::pipeline::{BaseRow, Identification, ValidationResult};
use armctl_plot::{Figure, Panel, Series};
use std::fmt::Write as _;

/// Tolerance of the PSD check: the smallest pseudo-inertia eigenvalue, relative, ≥ −this.
pub const PSD_TOLERANCE: f64 = 1e-12;

/// `identification.json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Scenario name.
    pub name: String,
    /// Robot.
    pub robot: String,
    /// Base parameters (rank) of all parameters.
    pub base_parameters: usize,
    /// Parameters of the full vector (10 per body + per-joint terms).
    pub parameters: usize,
    /// Numerical rank gap of the base-parameter QR (R_rr / R_r+1,r+1).
    pub rank_gap: f64,
    /// Condition number of the optimised excitation (column-normalised base regressor).
    pub excitation_condition: f64,
    /// The same at the search's starting point.
    pub excitation_initial_condition: f64,
    /// Condition number of the weighted base regressor of the measured data.
    pub ls_condition: f64,
    /// Samples in the estimate.
    pub samples: usize,
    /// Per-joint residual σ̂ of the weighted LS.
    pub joint_sigma: Vec<f64>,
    /// One row per base parameter.
    pub rows: Vec<BaseRow>,
    /// Base parameters whose LS estimate is within 3σ of the truth.
    pub within_3_sigma: usize,
    /// Per body, min pseudo-inertia eigenvalue (relative) of the LS estimate completed with the prior.
    pub ls_min_eigenvalues: Vec<f64>,
    /// Bodies whose completed LS estimate is not PSD.
    pub ls_bodies_not_psd: usize,
    /// Per body, the same for the consistent fit (empty without it).
    pub consistent_min_eigenvalues: Vec<f64>,
    /// Iterations of the consistent fit (0 without it) and whether a stopping test ended them.
    pub consistent_iterations: usize,
    /// Whether a stopping test ended them.
    pub consistent_converged: bool,
    /// Validation.
    pub validation: ValidationResult,
    /// Validation RMS / noise floor per joint (LS).
    pub validation_ratio: Vec<f64>,
    /// Identified per-joint terms of the consistent fit (else LS completed),
    /// `{ "Ia1": …, "Fv1": …, … }` in joint order.
    pub joint_terms: Vec<(String, f64)>,
    /// The largest distance either simulated run took a joint beyond its limits (rad or m).
    pub max_joint_limit_violation: f64,
    /// Warnings.
    pub warnings: Vec<String>,
}

impl Identification {
    /// Base parameters whose LS estimate is within 3σ of the truth.
    pub fn within_3_sigma(&self) -> usize {
        self.rows.iter().filter(|r| r.z.abs() <= 3.0).count()
    }

    /// Validation RMS over the noise floor per joint (LS estimate).
    pub fn validation_ratio(&self) -> Vec<f64> {
        let v = &self.validation;
        v.rms_ls.iter().zip(&v.noise_floor).map(|(r, s)| r / s).collect()
    }

    /// The full parameter vector the URDF and the joint terms come from.
    fn identified_parameters(&self) -> &nalgebra::DVector<f64> {
        self.consistent
            .as_ref()
            .map_or(&self.ls_completed, |c| &c.parameters)
    }

    /// `identification.json`'s content.
    pub fn summary(&self) -> Summary {
        let body = 10 * self.nominal.nv();
        let names = self.terms.parameter_names(&self.nominal);
        let pi = self.identified_parameters();
        Summary {
            name: self.name.clone(),
            robot: self.spec.robot.model.clone(),
            base_parameters: self.base.rank(),
            parameters: self.base.n_parameters(),
            rank_gap: self.base.rank_gap(),
            excitation_condition: self.excitation.condition,
            excitation_initial_condition: self.excitation.initial_condition,
            ls_condition: self.ls.condition,
            samples: self.samples,
            joint_sigma: self.ls.joint_sigma.clone(),
            rows: self.rows.clone(),
            within_3_sigma: self.within_3_sigma(),
            ls_min_eigenvalues: self.ls_min_eigenvalues.clone(),
            ls_bodies_not_psd: self
                .ls_min_eigenvalues
                .iter()
                .filter(|e| **e < -PSD_TOLERANCE)
                .count(),
            consistent_min_eigenvalues: self
                .consistent
                .as_ref()
                .map_or(vec![], |c| c.min_eigenvalues.clone()),
            consistent_iterations: self.consistent.as_ref().map_or(0, |c| c.iterations),
            consistent_converged: self.consistent.as_ref().is_some_and(|c| c.converged),
            validation: self.validation.clone(),
            validation_ratio: self.validation_ratio(),
            joint_terms: (body..pi.len()).map(|k| (names[k].clone(), pi[k])).collect(),
            max_joint_limit_violation: self.max_joint_limit_violation,
            warnings: self.warnings.clone(),
        }
    }

    /// The identified model as URDF (rigid-body parameters; URDF has no
    /// armature or friction: those are in `identification.json`), if the
    /// parameters make a valid model.
    pub fn urdf(&self) -> Option<String> {
        self.identified.as_ref().map(|m| m.to_urdf())
    }

    /// The figures: `(file stem, caption, figure)`.
    pub fn figures(&self) -> Vec<(String, String, Figure)> {
        let v = &self.validation;
        let n = self.nominal.nv();
        let mut fig = Figure::new(
            format!("{}: joint torques on the validation trajectory", self.name),
            "t (s)",
        )
        .size(1000, 180 * n as u32 + 120);
        for j in 0..n {
            let unit = if self.nominal.joints()[j].joint_type.is_prismatic() {
                "N"
            } else {
                "N m"
            };
            fig = fig.panel(
                Panel::new(format!("τ{} ({unit})", j + 1))
                    .series(Series::new("measured", v.t.clone(), v.measured[j].clone()))
                    .series(Series::new("predicted (LS)", v.t.clone(), v.predicted[j].clone()).dashed()),
            );
        }
        let mut bars = Figure::new(
            format!("{}: base parameters, estimate − truth in σ", self.name),
            "base parameter",
        );
        let idx: Vec<f64> = (1..=self.rows.len()).map(|i| i as f64).collect();
        let z: Vec<f64> = self.rows.iter().map(|r| r.z).collect();
        bars = bars.panel(
            Panel::new("z = (β̂ − β) / σ")
                .series(Series::new("z", idx.clone(), z))
                .series(Series::new("+3σ", idx.clone(), vec![3.0; idx.len()]).dashed())
                .series(Series::new("−3σ", idx.clone(), vec![-3.0; idx.len()]).dashed()),
        );
        vec![
            (
                "validation_torques".into(),
                "Measured joint torques on the fresh validation trajectory against the LS estimate's prediction".into(),
                fig,
            ),
            (
                "base_parameter_errors".into(),
                "Error of each base parameter estimate in units of its σ, with the ±3σ band".into(),
                bars,
            ),
        ]
    }

    /// `REPORT.md`; `figures` names the figure files written beside it (embedded when given).
    pub fn report_markdown(&self, figures: &[(String, String)]) -> String {
        let mut md = String::new();
        let s = &self.spec;
        let n = self.nominal.nv();
        let _ = writeln!(md, "# Identification: {}\n", self.name);
        if let Some(d) = &self.description {
            let _ = writeln!(md, "{d}\n");
        }
        let f = &s.filter;
        let _ = writeln!(
            md,
            "Robot `{}` ({n} joints), tracked by `{}` every {} s; plant step {} s, integrator {:?}. \
             Excitation: optimised Fourier series, period {} s, {} harmonics, {} periods, |q̇| ≤ {} and \
             |q̈| ≤ {} per joint, within {} × each position range{}. Noise: σ_q = {:e}, σ_q̇ = {:e}, \
             σ_τ = {:?}, seed {}. q̇, q̈: {}; one sample in {} kept, {} s trimmed at each end. Estimator: \
             {} least squares on the base regressor{}.\n",
            s.robot.model,
            s.tracking.kind,
            s.tracking.period_s,
            s.plant.dt_s,
            s.plant.integrator,
            s.excitation.period_s,
            s.excitation.harmonics,
            s.excitation.periods,
            s.excitation.velocity_limit,
            s.excitation.acceleration_limit,
            s.excitation.limits_scale,
            s.excitation
                .position_bound
                .map_or(String::new(), |b| format!(", cut to ±{b}")),
            s.noise.position_sigma,
            s.noise.velocity_sigma,
            self.torque_sigma,
            s.seed,
            match f.derivatives {
                super::schema::Derivatives::Filtered => format!(
                    "measured q through a zero-phase Butterworth low-pass (order {} forward and backward, {} Hz), \
                     central differences",
                    f.order, f.cutoff_hz
                ),
                super::schema::Derivatives::Simulator =>
                    "the simulator's true states (a pipeline check, not an experiment)".to_string(),
            },
            f.decimate,
            f.trim_s,
            match s.estimator.weighting {
                super::schema::WeightingChoice::PerJoint => "per-joint weighted (1/σ̂_j, iterated)",
                super::schema::WeightingChoice::None => "ordinary",
            },
            if s.estimator.physical.enabled {
                format!(
                    " and the physically consistent fit (prior: the nominal model with masses × {})",
                    s.estimator.physical.prior_mass_scale
                )
            } else {
                String::new()
            },
        );
        let _ = writeln!(md, "## Summary\n");
        let _ = writeln!(
            md,
            "- {} base parameters of {} (rank gap {:.1e}), {} samples.",
            self.base.rank(),
            self.base.n_parameters(),
            self.base.rank_gap(),
            self.samples
        );
        let _ = writeln!(
            md,
            "- Condition number: excitation {:.1} (search start {:.1}); weighted base regressor of the data {:.1}.",
            self.excitation.condition, self.excitation.initial_condition, self.ls.condition
        );
        let _ = writeln!(
            md,
            "- {} of {} base parameters within 3σ of the truth.",
            self.within_3_sigma(),
            self.rows.len()
        );
        let ratio = self.validation_ratio();
        let _ = writeln!(
            md,
            "- Validation (fresh trajectory, condition {:.1}, {} samples): torque prediction RMS / noise floor \
             per joint {}; worst {:.2}×.",
            self.validation.condition,
            self.validation.samples,
            list(&ratio, 2),
            ratio.iter().copied().fold(0.0, f64::max)
        );
        let not_psd = self
            .ls_min_eigenvalues
            .iter()
            .filter(|e| **e < -PSD_TOLERANCE)
            .count();
        let _ = writeln!(
            md,
            "- PSD check (pseudo-inertia, per body): plain LS completed with the prior: {} of {n} bodies not PSD; {}.\n",
            not_psd,
            match &self.consistent {
                Some(c) => format!(
                    "consistent fit: {} of {n} not PSD ({} iterations, {})",
                    c.min_eigenvalues.iter().filter(|e| **e < -PSD_TOLERANCE).count(),
                    c.iterations,
                    if c.converged { "converged" } else { "iteration limit" }
                ),
                None => "consistent fit off".into(),
            }
        );
        for w in &self.warnings {
            let _ = writeln!(md, "> warning: {w}\n");
        }
        let _ = writeln!(md, "## Base parameters\n");
        let _ = writeln!(
            md,
            "| # | combination | true | LS estimate | σ | %σ | z | consistent fit |\n|---|---|---|---|---|---|---|---|"
        );
        for (i, r) in self.rows.iter().enumerate() {
            let _ = writeln!(
                md,
                "| {} | `{}` | {:.6e} | {:.6e} | {:.2e} | {:.3} | {:.2} | {} |",
                i + 1,
                r.name,
                r.truth,
                r.estimate,
                r.std_dev,
                r.percent_sigma,
                r.z,
                if r.consistent.is_nan() {
                    "–".to_string()
                } else {
                    format!("{:.6e}", r.consistent)
                }
            );
        }
        let _ = writeln!(
            md,
            "\n## Physical consistency (smallest pseudo-inertia eigenvalue, relative, per body)\n"
        );
        let _ = writeln!(
            md,
            "| body | plain LS (completed with the prior) | consistent fit |\n|---|---|---|"
        );
        for b in 0..n {
            let pc = self
                .consistent
                .as_ref()
                .map_or("–".to_string(), |c| format!("{:.3e}", c.min_eigenvalues[b]));
            let _ = writeln!(
                md,
                "| {} `{}` | {:.3e}{} | {pc} |",
                b + 1,
                self.nominal.joints()[b].name,
                self.ls_min_eigenvalues[b],
                if self.ls_min_eigenvalues[b] < -PSD_TOLERANCE {
                    " (not PSD)"
                } else {
                    ""
                }
            );
        }
        let v = &self.validation;
        let _ = writeln!(md, "\n## Validation: torque prediction on a fresh trajectory\n");
        let _ = writeln!(
            md,
            "| joint | noise floor σ_τ | RMS LS | RMS LS / σ_τ | RMS consistent | RMS LS vs noise-free torque |\n|---|---|---|---|---|---|"
        );
        for (j, r) in ratio.iter().enumerate() {
            let _ = writeln!(
                md,
                "| {} | {:.4} | {:.4} | {r:.2} | {:.4} | {:.4} |",
                j + 1,
                v.noise_floor[j],
                v.rms_ls[j],
                v.rms_consistent[j],
                v.rms_ls_noise_free[j]
            );
        }
        let summary = self.summary();
        if !summary.joint_terms.is_empty() {
            let _ = writeln!(md, "\n## Identified drive terms (not in the URDF)\n");
            let _ = writeln!(md, "| term | identified | true |\n|---|---|---|");
            let names = self.terms.parameter_names(&self.nominal);
            for (name, value) in &summary.joint_terms {
                let k = names.iter().position(|x| x == name).unwrap_or(0);
                let _ = writeln!(md, "| `{name}` | {value:.5e} | {:.5e} |", self.truth[k]);
            }
        }
        let _ = writeln!(
            md,
            "\n## Identified model\n\n{}\n",
            if self.identified.is_some() {
                "`identified.urdf`: the nominal kinematics with the identified inertial parameters (reloadable \
                 by armctl and Pinocchio). Directions the data do not determine come from the prior."
            } else {
                "Not written: the identified parameters are not a physical model."
            }
        );
        if !figures.is_empty() {
            let _ = writeln!(md, "## Figures\n");
            for (file, caption) in figures {
                let _ = writeln!(md, "![{caption}]({file})\n\n{caption}.\n");
            }
        }
        md
    }
}

fn list(v: &[f64], digits: usize) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.digits$}")).collect();
    format!("[{}]", items.join(", "))
}
