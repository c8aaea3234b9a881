//! Base parameters: the identifiable combinations of the inertial (and
//! per-joint) parameters, found numerically from stacked regressors.
//!
//! Method (Gautier 1990): stack Y(q, q̇, q̈) at random states into W
//! (rows ≫ columns), scale every column to unit norm (columns below 1e-10
//! of the largest are rounding noise of structural zeros and are zeroed),
//! and factor
//! W D⁻¹ P = Q R by Householder QR with column pivoting (faer). The numerical
//! rank r is the number of |R_ii| above the tolerance
//! τ = max(rows, cols) · ε · |R_00| (MATLAB's `rank` rule on the scaled
//! matrix); the gap |R_{r−1,r−1}| / |R_{r,r}| is reported to show the rank is
//! unambiguous (≈ 1e10 or more on the built-in robots). With the pivoted
//! order split into independent (first r) and dependent columns,
//! R = [R₁ R₂; 0 ≈0] and W π = W_I β with
//!
//! β = π_I + D_I⁻¹ R₁⁻¹ R₂ D_D π_D  =  K π,
//!
//! K (r × p) being the regrouping matrix. Coefficients below 1e-9 in
//! magnitude are rounding noise of exact zeros and are set to zero. Each
//! base parameter is named after its terms, e.g. `Izz2 + 0.1866·m3 + Iyy3`.

use armctl_dynamics::{torque_regressor_into, JointTerms, Model};
use faer::Mat;
use nalgebra::{DMatrix, DVector};

use super::error::IdentificationError;
use armctl_rng::SplitMix64;

/// Columns with a norm below this fraction of the largest column's are
/// structurally zero (rounding noise).
const ZERO_COLUMN: f64 = 1e-10;
/// Regrouping coefficients smaller than this are exact zeros in rounding noise.
const COEFFICIENT_ZERO: f64 = 1e-9;
/// Base-parameter names with more terms than this are shortened.
const MAX_NAME_TERMS: usize = 6;

/// How the random states for [`BaseParameters::of_model`] are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseParameterOptions {
    /// Number of random states (each adds n rows). Default 0: 5 · columns / n + 20.
    pub states: usize,
    /// Seed of the state generator (deterministic).
    pub seed: u64,
    /// q̇ uniform in [−v, v] (rad/s or m/s). Default 2.
    pub max_velocity: f64,
    /// q̈ uniform in [−a, a] (rad/s² or m/s²). Default 5.
    pub max_acceleration: f64,
}

impl Default for BaseParameterOptions {
    fn default() -> Self {
        BaseParameterOptions {
            states: 0,
            seed: 0x1D_E17,
            max_velocity: 2.0,
            max_acceleration: 5.0,
        }
    }
}

/// The identifiable combinations β = K π of a parameter vector π.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseParameters {
    /// Columns of π kept as base-parameter anchors (pivot order).
    independent: Vec<usize>,
    /// The other columns (their effect is regrouped into the base parameters).
    dependent: Vec<usize>,
    /// K, r × p.
    regrouping: DMatrix<f64>,
    names: Vec<String>,
    tolerance: f64,
    r_diagonal: Vec<f64>,
}

impl BaseParameters {
    /// From a stacked regressor `w` (rows ≫ columns) whose columns are
    /// named by `names` (e.g. [`JointTerms::parameter_names`]).
    pub fn from_regressor(w: &DMatrix<f64>, names: &[String]) -> Result<BaseParameters, IdentificationError> {
        let (rows, p) = w.shape();
        if names.len() != p {
            return Err(IdentificationError::DimensionMismatch {
                what: "parameter names",
                expected: p,
                got: names.len(),
            });
        }
        if rows < p {
            return Err(IdentificationError::Underdetermined { rows, cols: p });
        }
        if let Some(k) = w.iter().position(|x| !x.is_finite()) {
            return Err(IdentificationError::NonFiniteData {
                what: "regressor",
                index: k % rows,
            });
        }
        // Columns at rounding-noise level (structural zeros computed through
        // placements like cos(π/2) = 6e-17) must stay zero, not be scaled up
        // into a unit column.
        let mut norms: Vec<f64> = w.column_iter().map(|c| c.norm()).collect();
        let largest = norms.iter().copied().fold(0.0, f64::max);
        for x in norms.iter_mut() {
            if *x <= ZERO_COLUMN * largest {
                *x = 0.0;
            }
        }
        let scaled = Mat::<f64>::from_fn(
            rows,
            p,
            |i, j| {
                if norms[j] > 0.0 {
                    w[(i, j)] / norms[j]
                } else {
                    0.0
                }
            },
        );
        let qr = scaled.col_piv_qr();
        let r = qr.R();
        let order: Vec<usize> = qr.P().arrays().0.to_vec();
        let size = rows.min(p);
        let r_diagonal: Vec<f64> = (0..size).map(|i| r[(i, i)].abs()).collect();
        let r00 = r_diagonal.first().copied().unwrap_or(0.0);
        if r00 == 0.0 {
            return Err(IdentificationError::NothingIdentifiable);
        }
        let tolerance = rows.max(p) as f64 * f64::EPSILON * r00;
        let rank = r_diagonal.iter().take_while(|d| **d > tolerance).count();
        let independent = order[..rank].to_vec();
        let dependent = order[rank..].to_vec();
        // R₁⁻¹ R₂ by back substitution on the upper-triangular R₁.
        let mut x = DMatrix::<f64>::zeros(rank, dependent.len());
        for c in 0..dependent.len() {
            for i in (0..rank).rev() {
                let mut s = r[(i, rank + c)];
                for k in i + 1..rank {
                    s -= r[(i, k)] * x[(k, c)];
                }
                x[(i, c)] = s / r[(i, i)];
            }
        }
        let mut regrouping = DMatrix::<f64>::zeros(rank, p);
        for (i, &col) in independent.iter().enumerate() {
            regrouping[(i, col)] = 1.0;
            for (c, &dep) in dependent.iter().enumerate() {
                let k = if norms[dep] > 0.0 {
                    x[(i, c)] * norms[dep] / norms[col]
                } else {
                    0.0
                };
                if k.abs() > COEFFICIENT_ZERO {
                    regrouping[(i, dep)] = k;
                }
            }
        }
        let names = (0..rank)
            .map(|i| combination_name(regrouping.row(i).iter().copied(), independent[i], names))
            .collect();
        Ok(BaseParameters {
            independent,
            dependent,
            regrouping,
            names,
            tolerance,
            r_diagonal,
        })
    }

    /// From `model`'s regressor (body columns, then `terms`) at random
    /// states: q uniform within the joint limits (±π where unlimited, ±1 m
    /// for unlimited prismatic joints), q̇ and q̈ uniform as `options` say.
    pub fn of_model(
        model: &Model,
        terms: JointTerms,
        options: &BaseParameterOptions,
    ) -> Result<BaseParameters, IdentificationError> {
        let w = random_regressor(model, terms, options)?;
        BaseParameters::from_regressor(&w, &terms.parameter_names(model))
    }

    /// Number of base parameters r.
    pub fn rank(&self) -> usize {
        self.independent.len()
    }
    /// Number of parameters p of the full vector π.
    pub fn n_parameters(&self) -> usize {
        self.regrouping.ncols()
    }
    /// Indices into π of the base parameters' anchor columns (W_b = W[:, these]).
    pub fn independent(&self) -> &[usize] {
        &self.independent
    }
    /// Indices into π that are regrouped into the base parameters.
    pub fn dependent(&self) -> &[usize] {
        &self.dependent
    }
    /// The regrouping matrix K (r × p): β = K π.
    pub fn regrouping(&self) -> &DMatrix<f64> {
        &self.regrouping
    }
    /// Names of the base parameters (`Izz1 + Iyy2 + 0.1866·m3`, …).
    pub fn names(&self) -> &[String] {
        &self.names
    }
    /// The rank tolerance on |R_ii| (of the column-normalised regressor).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }
    /// |R_ii| of the column-normalised, pivoted regressor, in pivot order.
    pub fn r_diagonal(&self) -> &[f64] {
        &self.r_diagonal
    }
    /// |R_{r−1,r−1}| / |R_{r,r}|: how clearly the rank is separated (∞ if full rank).
    pub fn rank_gap(&self) -> f64 {
        let r = self.rank();
        match self.r_diagonal.get(r) {
            Some(&next) if next > 0.0 => self.r_diagonal[r - 1] / next,
            _ => f64::INFINITY,
        }
    }
    /// β = K π.
    pub fn base_values(&self, pi: &[f64]) -> Result<DVector<f64>, IdentificationError> {
        if pi.len() != self.n_parameters() {
            return Err(IdentificationError::DimensionMismatch {
                what: "parameter vector",
                expected: self.n_parameters(),
                got: pi.len(),
            });
        }
        Ok(&self.regrouping * DVector::from_column_slice(pi))
    }
    /// The base regressor W_b = W[:, independent], with W π = W_b K π.
    pub fn base_regressor(&self, w: &DMatrix<f64>) -> Result<DMatrix<f64>, IdentificationError> {
        if w.ncols() != self.n_parameters() {
            return Err(IdentificationError::DimensionMismatch {
                what: "regressor columns",
                expected: self.n_parameters(),
                got: w.ncols(),
            });
        }
        Ok(w.select_columns(self.independent.iter()))
    }
}

/// `anchor + c₁·name₁ − name₂ …` from one row of K.
fn combination_name(row: impl Iterator<Item = f64>, anchor: usize, names: &[String]) -> String {
    let terms: Vec<(usize, f64)> = row
        .enumerate()
        .filter(|(j, k)| *j != anchor && *k != 0.0)
        .collect();
    let mut s = names[anchor].clone();
    for (j, k) in terms.iter().take(MAX_NAME_TERMS) {
        let (sign, mag) = if *k < 0.0 { ('−', -k) } else { ('+', *k) };
        if (mag - 1.0).abs() < 1e-9 {
            s.push_str(&format!(" {sign} {}", names[*j]));
        } else {
            s.push_str(&format!(" {sign} {}·{}", format_coefficient(mag), names[*j]));
        }
    }
    if terms.len() > MAX_NAME_TERMS {
        s.push_str(&format!(" + {} more", terms.len() - MAX_NAME_TERMS));
    }
    s
}

/// Four significant digits, no trailing zeros.
fn format_coefficient(x: f64) -> String {
    let digits = (3 - x.log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Y stacked at random states (the rows of [`BaseParameters::of_model`]).
pub(crate) fn random_regressor(
    model: &Model,
    terms: JointTerms,
    options: &BaseParameterOptions,
) -> Result<DMatrix<f64>, IdentificationError> {
    let n = model.nv();
    let p = terms.columns(model);
    for (what, value) in [
        ("max_velocity", options.max_velocity),
        ("max_acceleration", options.max_acceleration),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(IdentificationError::InvalidSetting { what, value });
        }
    }
    let states = if options.states == 0 {
        5 * p / n.max(1) + 20
    } else {
        options.states
    };
    let mut rng = SplitMix64::new(options.seed);
    let mut data = model.data();
    let mut w = DMatrix::<f64>::zeros(states * n, p);
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for s in 0..states {
        for (j, joint) in model.joints().iter().enumerate() {
            let (lo, hi) = sample_range(joint);
            q[j] = rng.uniform_in(lo, hi);
            qd[j] = rng.uniform_in(-options.max_velocity, options.max_velocity);
            qdd[j] = rng.uniform_in(-options.max_acceleration, options.max_acceleration);
        }
        torque_regressor_into(model, &mut data, &q, &qd, &qdd, terms, w.rows_mut(s * n, n))
            .map_err(|source| IdentificationError::Regressor { sample: s, source })?;
    }
    Ok(w)
}

/// Where random positions of a joint are drawn: its limits, or ±π / ±1 m.
pub(crate) fn sample_range(joint: &armctl_dynamics::Joint) -> (f64, f64) {
    let l = &joint.limits;
    if l.lower.is_finite() && l.upper.is_finite() && l.upper > l.lower {
        (l.lower, l.upper)
    } else if joint.joint_type.is_prismatic() {
        (-1.0, 1.0)
    } else {
        (-std::f64::consts::PI, std::f64::consts::PI)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_print_with_four_digits() {
        assert_eq!(format_coefficient(0.186_624), "0.1866");
        assert_eq!(format_coefficient(2.5), "2.5");
        assert_eq!(format_coefficient(1234.6), "1235");
        assert_eq!(format_coefficient(0.000_123_456), "0.0001235");
    }

    /// Two collinear columns and a zero column: rank 2, the collinear pair
    /// regrouped with its exact ratio.
    #[test]
    fn collinear_and_zero_columns_regroup() {
        let rows = 40;
        let mut rng = SplitMix64::new(3);
        let a: Vec<f64> = (0..rows).map(|_| rng.uniform_in(-1.0, 1.0)).collect();
        let b: Vec<f64> = (0..rows).map(|_| rng.uniform_in(-1.0, 1.0)).collect();
        // columns: a, 0.5 a, 0, b
        let w = DMatrix::from_fn(rows, 4, |i, j| match j {
            0 => a[i],
            1 => 0.5 * a[i],
            2 => 0.0,
            _ => b[i],
        });
        let names: Vec<String> = ["p", "q", "z", "s"].iter().map(|s| s.to_string()).collect();
        let base = BaseParameters::from_regressor(&w, &names).unwrap();
        assert_eq!(base.rank(), 2);
        assert!(base.rank_gap() > 1e10, "{}", base.rank_gap());
        let pi = [1.0, 2.0, 3.0, 4.0];
        let beta = base.base_values(&pi).unwrap();
        let wb = base.base_regressor(&w).unwrap();
        let err = (&wb * &beta - &w * DVector::from_column_slice(&pi)).amax();
        assert!(err < 1e-12, "{err}");
        let mut names = base.names().to_vec();
        names.sort();
        assert!(
            names == ["p + 0.5·q", "s"] || names == ["q + 2·p", "s"],
            "{names:?}"
        );
    }
}
