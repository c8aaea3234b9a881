//! Excitation trajectories for identification: a finite Fourier series per
//! joint (Swevers, Ganseman, Tükel, De Schutter & Van Brussel 1997),
//! optimised for the condition number of the base regressor within
//! position, velocity and acceleration limits.
//!
//! q_j(t) = q₀_j + Σ_{l=1}^{L} [ a_{jl}/(ω l) sin(ω l t) − b_{jl}/(ω l) cos(ω l t) ],
//! ω = 2π f_base, so q̇_j = Σ a_{jl} cos(ω l t) + b_{jl} sin(ω l t). The
//! series is periodic (period 1/f_base), so repeated periods can be
//! averaged, and it is made to start and end at rest: a_{j1} = −Σ_{l≥2} a_{jl}
//! (q̇(0) = 0) and b_{j1} = −Σ_{l≥2} l b_{jl} (q̈(0) = 0).
//!
//! **Limits** are met by construction: after every change of the
//! coefficients each joint's series is scaled by one factor so that its
//! largest |q − q₀|, |q̇| and |q̈| — evaluated on a grid of
//! [`ExcitationOptions::check_points`] per period — stay within 98 % of
//! the room (a margin for the peaks between grid points).
//!
//! **Criterion**: the 2-norm condition number of the base regressor
//! W_b = [Y(q(t_k), q̇(t_k), q̈(t_k))]_{base columns} stacked over
//! [`ExcitationOptions::samples`] instants per period, after scaling every
//! column to unit norm (so the number measures excitation, not the choice
//! of units). It is minimised by a seeded (1+1) evolution strategy with the
//! 1/5 success rule over all coefficients (derivative-free: the condition
//! number is not smooth where singular values cross).

use armctl_dynamics::{torque_regressor_into, JointTerms, Model};
use nalgebra::DMatrix;

use crate::sample::{JointSample, JointTrajectory};

/// Errors of the excitation design.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ExcitationError {
    /// A setting or limit out of range.
    InvalidSetting {
        /// Which.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// Sizes that must agree do not.
    DimensionMismatch {
        /// What was checked.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Given size.
        got: usize,
    },
    /// A base column index beyond the regressor.
    ColumnOutOfRange {
        /// The index.
        index: usize,
        /// Columns of the regressor.
        columns: usize,
    },
    /// The regressor could not be evaluated on the trajectory.
    Regressor(armctl_dynamics::DynamicsError),
}

impl std::fmt::Display for ExcitationError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::InvalidSetting { what, value } => write!(f, "invalid {what}: {value}"),
            Self::DimensionMismatch { what, expected, got } => {
                write!(f, "{what}: expected {expected}, got {got}")
            }
            Self::ColumnOutOfRange { index, columns } => {
                write!(
                    f,
                    "base column {index} is beyond the regressor's {columns} columns"
                )
            }
            Self::Regressor(_) => write!(f, "regressor on the excitation trajectory"),
        }
    }
}

impl std::error::Error for ExcitationError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Regressor(e) => Some(e),
            _ => None,
        }
    }
}

/// A finite Fourier series per joint (see the module notes).
#[derive(Debug, Clone, PartialEq)]
pub struct FourierExcitation {
    base_hz: f64,
    q0: Vec<f64>,
    /// a[j][l], b[j][l] for harmonic l + 1 (rad/s or m/s).
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
    periods: f64,
}

impl FourierExcitation {
    /// From centre positions, coefficients (`a[j][l]`, `b[j][l]` for
    /// harmonic l + 1, rad/s) and the base frequency; `periods` periods long.
    /// The coefficients are used as given (no rest constraint applied).
    pub fn new(
        base_hz: f64,
        q0: Vec<f64>,
        a: Vec<Vec<f64>>,
        b: Vec<Vec<f64>>,
        periods: f64,
    ) -> Result<Self, ExcitationError> {
        if !(base_hz.is_finite() && base_hz > 0.0) {
            return Err(ExcitationError::InvalidSetting {
                what: "base frequency (Hz)",
                value: base_hz,
            });
        }
        if !(periods.is_finite() && periods > 0.0) {
            return Err(ExcitationError::InvalidSetting {
                what: "periods",
                value: periods,
            });
        }
        let n = q0.len();
        let harmonics = a.first().map_or(0, Vec::len);
        for (what, rows) in [("a", &a), ("b", &b)] {
            if rows.len() != n {
                return Err(ExcitationError::DimensionMismatch {
                    what: if what == "a" {
                        "a rows (joints)"
                    } else {
                        "b rows (joints)"
                    },
                    expected: n,
                    got: rows.len(),
                });
            }
            if let Some(r) = rows.iter().find(|r| r.len() != harmonics) {
                return Err(ExcitationError::DimensionMismatch {
                    what: "harmonics per joint",
                    expected: harmonics,
                    got: r.len(),
                });
            }
        }
        if let Some(x) = q0
            .iter()
            .chain(a.iter().flatten())
            .chain(b.iter().flatten())
            .find(|x| !x.is_finite())
        {
            return Err(ExcitationError::InvalidSetting {
                what: "coefficient",
                value: *x,
            });
        }
        Ok(FourierExcitation {
            base_hz,
            q0,
            a,
            b,
            periods,
        })
    }

    /// Base frequency (Hz).
    pub fn base_frequency(&self) -> f64 {
        self.base_hz
    }
    /// One period (s).
    pub fn period(&self) -> f64 {
        1.0 / self.base_hz
    }
    /// Harmonics per joint.
    pub fn harmonics(&self) -> usize {
        self.a.first().map_or(0, Vec::len)
    }
    /// Centre positions q₀.
    pub fn centre(&self) -> &[f64] {
        &self.q0
    }
    /// Sine coefficients a[j][l] (harmonic l + 1).
    pub fn a(&self) -> &[Vec<f64>] {
        &self.a
    }
    /// Cosine coefficients b[j][l] (harmonic l + 1).
    pub fn b(&self) -> &[Vec<f64>] {
        &self.b
    }
    /// The same series, `periods` periods long.
    pub fn with_periods(mut self, periods: f64) -> Result<Self, ExcitationError> {
        if !(periods.is_finite() && periods > 0.0) {
            return Err(ExcitationError::InvalidSetting {
                what: "periods",
                value: periods,
            });
        }
        self.periods = periods;
        Ok(self)
    }

    /// Position, velocity and acceleration of joint `j` at `t`.
    #[inline]
    pub fn joint(&self, j: usize, t: f64) -> (f64, f64, f64) {
        let w = 2.0 * std::f64::consts::PI * self.base_hz;
        let (mut q, mut qd, mut qdd) = (self.q0[j], 0.0, 0.0);
        for (l, (a, b)) in self.a[j].iter().zip(&self.b[j]).enumerate() {
            let wl = w * (l + 1) as f64;
            let (s, c) = (wl * t).sin_cos();
            q += (a * s - b * c) / wl;
            qd += a * c + b * s;
            qdd += wl * (b * c - a * s);
        }
        (q, qd, qdd)
    }

    /// Largest |q − q₀|, |q̇|, |q̈| of joint `j` on `points` instants of a period.
    fn extremes(&self, j: usize, points: usize) -> (f64, f64, f64) {
        let t_step = self.period() / points as f64;
        (0..points).fold((0.0f64, 0.0f64, 0.0f64), |(p, v, a), k| {
            let (q, qd, qdd) = self.joint(j, k as f64 * t_step);
            (p.max((q - self.q0[j]).abs()), v.max(qd.abs()), a.max(qdd.abs()))
        })
    }
}

impl JointTrajectory for FourierExcitation {
    fn dof(&self) -> usize {
        self.q0.len()
    }
    fn duration(&self) -> f64 {
        self.periods / self.base_hz
    }
    fn sample_into(&self, t: f64, out: &mut JointSample) {
        for j in 0..self.q0.len() {
            let (q, qd, qdd) = self.joint(j, t);
            out.q[j] = q;
            out.qd[j] = qd;
            out.qdd[j] = qdd;
        }
    }
}

/// Position, velocity and acceleration room per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationLimits {
    /// Lower position limits.
    pub lower: Vec<f64>,
    /// Upper position limits.
    pub upper: Vec<f64>,
    /// |q̇| limits.
    pub velocity: Vec<f64>,
    /// |q̈| limits.
    pub acceleration: Vec<f64>,
}

impl ExcitationLimits {
    /// The model's joint limits where finite; ±π (revolute) or ±0.5 m
    /// (prismatic) where not, and `velocity` / `acceleration` where the
    /// model gives none (acceleration limits are never in a URDF).
    pub fn from_model(model: &Model, velocity: f64, acceleration: f64) -> Self {
        let mut l = ExcitationLimits {
            lower: vec![],
            upper: vec![],
            velocity: vec![],
            acceleration: vec![acceleration; model.nv()],
        };
        for j in model.joints() {
            let lim = &j.limits;
            let default = if j.joint_type.is_prismatic() {
                0.5
            } else {
                std::f64::consts::PI
            };
            l.lower.push(if lim.lower.is_finite() {
                lim.lower
            } else {
                -default
            });
            l.upper
                .push(if lim.upper.is_finite() { lim.upper } else { default });
            l.velocity
                .push(if lim.velocity.is_finite() && lim.velocity > 0.0 {
                    lim.velocity.min(velocity)
                } else {
                    velocity
                });
        }
        l
    }
}

/// Options of [`optimise_excitation`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationOptions {
    /// Base frequency (Hz). Default 0.1 (a 10 s period).
    pub base_frequency_hz: f64,
    /// Harmonics per joint. Default 5.
    pub harmonics: usize,
    /// Regressor instants per period for the condition number. Default 50.
    pub samples: usize,
    /// Grid points per period for the limit check. Default 2000.
    pub check_points: usize,
    /// Objective evaluations of the search. Default 600.
    pub evaluations: usize,
    /// Seed of the search (deterministic).
    pub seed: u64,
    /// Periods of the returned trajectory. Default 1.
    pub periods: f64,
    /// Centre positions; default (None) the middle of the position limits.
    pub centre: Option<Vec<f64>>,
}

impl Default for ExcitationOptions {
    fn default() -> Self {
        ExcitationOptions {
            base_frequency_hz: 0.1,
            harmonics: 5,
            samples: 50,
            check_points: 2000,
            evaluations: 600,
            seed: 0xE_C17E,
            periods: 1.0,
            centre: None,
        }
    }
}

/// The optimised trajectory and what it achieved.
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationDesign {
    /// The trajectory (within the limits, at rest at t = 0 and every period).
    pub trajectory: FourierExcitation,
    /// Condition number of the column-normalised base regressor on it.
    pub condition: f64,
    /// The same for the starting point of the search.
    pub initial_condition: f64,
    /// Objective evaluations made.
    pub evaluations: usize,
}

/// Condition number of the column-normalised base regressor (`columns` of
/// Y with `terms`) on `samples` instants of one period of `trajectory`.
pub fn excitation_condition(
    model: &Model,
    terms: JointTerms,
    columns: &[usize],
    trajectory: &FourierExcitation,
    samples: usize,
) -> Result<f64, ExcitationError> {
    let n = model.nv();
    if trajectory.dof() != n {
        return Err(ExcitationError::DimensionMismatch {
            what: "trajectory joints",
            expected: n,
            got: trajectory.dof(),
        });
    }
    let p = terms.columns(model);
    if let Some(&index) = columns.iter().find(|&&c| c >= p) {
        return Err(ExcitationError::ColumnOutOfRange { index, columns: p });
    }
    let mut data = model.data();
    let mut y = DMatrix::zeros(n, p);
    let mut wb = DMatrix::zeros(samples * n, columns.len());
    let mut s = JointSample::zeros(n);
    let dt = trajectory.period() / samples as f64;
    for k in 0..samples {
        trajectory.sample_into(k as f64 * dt, &mut s);
        torque_regressor_into(
            model,
            &mut data,
            s.q.as_slice(),
            s.qd.as_slice(),
            s.qdd.as_slice(),
            terms,
            y.rows_mut(0, n),
        )
        .map_err(ExcitationError::Regressor)?;
        for (c, &col) in columns.iter().enumerate() {
            for i in 0..n {
                wb[(k * n + i, c)] = y[(i, col)];
            }
        }
    }
    for mut c in wb.column_iter_mut() {
        let norm = c.norm();
        if norm > 0.0 {
            c /= norm;
        }
    }
    let sv = wb.singular_values();
    let (hi, lo) = (sv.max(), sv.min());
    Ok(if lo > 0.0 { hi / lo } else { f64::INFINITY })
}

/// The project's seeded SplitMix64 stream with Gaussian draws (Box–Muller,
/// cosine branch: the same stream the excitation was tuned with).
struct Rng(armctl_rng::SplitMix64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0.uniform()
    }
    fn normal(&mut self) -> f64 {
        let u1 = self.uniform().max(f64::MIN_POSITIVE);
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// Coefficients (a, b) of a joint from the free vector x (harmonics 2..L),
/// with harmonic 1 fixed by the rest constraint.
fn joint_coefficients(x: &[f64], harmonics: usize) -> (Vec<f64>, Vec<f64>) {
    let (mut a, mut b) = (vec![0.0; harmonics], vec![0.0; harmonics]);
    for l in 1..harmonics {
        a[l] = x[2 * (l - 1)];
        b[l] = x[2 * (l - 1) + 1];
    }
    a[0] = -a[1..].iter().sum::<f64>();
    b[0] = -(1..harmonics).map(|l| (l + 1) as f64 * b[l]).sum::<f64>();
    if harmonics == 1 {
        // One harmonic cannot start at rest with a non-zero amplitude;
        // keep its velocity zero at t = 0 only.
        b[0] = x.first().copied().unwrap_or(0.0);
    }
    (a, b)
}

/// The trajectory for the free vector `x`, each joint scaled into its room.
fn build(
    x: &[f64],
    q0: &[f64],
    limits: &ExcitationLimits,
    options: &ExcitationOptions,
) -> Result<FourierExcitation, ExcitationError> {
    let n = q0.len();
    let per = free_per_joint(options.harmonics);
    let (mut a, mut b) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for j in 0..n {
        let (aj, bj) = joint_coefficients(&x[j * per..(j + 1) * per], options.harmonics);
        a.push(aj);
        b.push(bj);
    }
    let mut traj = FourierExcitation::new(options.base_frequency_hz, q0.to_vec(), a, b, options.periods)?;
    for (j, &centre) in q0.iter().enumerate() {
        let (pos, vel, acc) = traj.extremes(j, options.check_points);
        let room = (limits.upper[j] - centre).min(centre - limits.lower[j]);
        let ratios = [room / pos, limits.velocity[j] / vel, limits.acceleration[j] / acc];
        let scale = 0.98
            * ratios
                .iter()
                .copied()
                .filter(|r| r.is_finite())
                .fold(f64::INFINITY, f64::min);
        let scale = if scale.is_finite() { scale } else { 1.0 };
        for v in traj.a[j].iter_mut().chain(traj.b[j].iter_mut()) {
            *v *= scale;
        }
    }
    Ok(traj)
}

fn free_per_joint(harmonics: usize) -> usize {
    (2 * harmonics.saturating_sub(1)).max(1)
}

/// Optimises a Fourier excitation for the condition number of the base
/// regressor (`columns` of Y with `terms`, e.g. the independent columns of
/// a base-parameter analysis), within `limits`.
pub fn optimise_excitation(
    model: &Model,
    terms: JointTerms,
    columns: &[usize],
    limits: &ExcitationLimits,
    options: &ExcitationOptions,
) -> Result<ExcitationDesign, ExcitationError> {
    let n = model.nv();
    for (what, v) in [
        ("lower limits", limits.lower.len()),
        ("upper limits", limits.upper.len()),
        ("velocity limits", limits.velocity.len()),
        ("acceleration limits", limits.acceleration.len()),
    ] {
        if v != n {
            return Err(ExcitationError::DimensionMismatch {
                what,
                expected: n,
                got: v,
            });
        }
    }
    for j in 0..n {
        for (what, v) in [
            ("velocity limit", limits.velocity[j]),
            ("acceleration limit", limits.acceleration[j]),
            ("position range", limits.upper[j] - limits.lower[j]),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ExcitationError::InvalidSetting { what, value: v });
            }
        }
    }
    if options.harmonics == 0 || options.samples == 0 || options.check_points < 8 {
        return Err(ExcitationError::InvalidSetting {
            what: "harmonics, samples or check points",
            value: 0.0,
        });
    }
    let q0: Vec<f64> = match &options.centre {
        Some(c) if c.len() != n => {
            return Err(ExcitationError::DimensionMismatch {
                what: "centre positions",
                expected: n,
                got: c.len(),
            })
        }
        Some(c) => c.clone(),
        None => (0..n)
            .map(|j| 0.5 * (limits.lower[j] + limits.upper[j]))
            .collect(),
    };
    if let Some(j) = (0..n).find(|&j| !(q0[j] > limits.lower[j] && q0[j] < limits.upper[j])) {
        return Err(ExcitationError::InvalidSetting {
            what: "centre position (inside the limits)",
            value: q0[j],
        });
    }
    let per = free_per_joint(options.harmonics);
    let mut rng = Rng(armctl_rng::SplitMix64::new(options.seed));
    // Coefficients are rescaled into the limits anyway: start at unit scale.
    let mut x: Vec<f64> = (0..n * per).map(|_| rng.normal()).collect();
    let objective = |x: &[f64]| -> Result<(f64, FourierExcitation), ExcitationError> {
        let traj = build(x, &q0, limits, options)?;
        let c = excitation_condition(model, terms, columns, &traj, options.samples)?;
        Ok((c, traj))
    };
    let (mut best, mut best_traj) = objective(&x)?;
    let initial_condition = best;
    let mut sigma = 0.3;
    let mut evaluations = 1;
    while evaluations < options.evaluations {
        let trial: Vec<f64> = x.iter().map(|v| v + sigma * rng.normal()).collect();
        let (c, traj) = objective(&trial)?;
        evaluations += 1;
        if c < best {
            best = c;
            best_traj = traj;
            x = trial;
            sigma *= 1.5;
        } else {
            // 1/5 success rule: a success multiplies σ by 1.5, a failure by 1.5^(−1/4).
            sigma *= 1.5f64.powf(-0.25);
        }
        sigma = sigma.clamp(1e-4, 3.0);
    }
    Ok(ExcitationDesign {
        trajectory: best_traj,
        condition: best,
        initial_condition,
        evaluations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn optimised_excitation_is_within_limits_at_rest_and_better_conditioned() {
        let model = armctl_dynamics::robots::puma560();
        let limits = ExcitationLimits::from_model(&model, 1.0, 3.0);
        // Izz1, m·c_x2, m·c_y2, Izz2, m·c_y3: independent for the PUMA.
        let columns = [9, 11, 12, 19, 22];
        let options = ExcitationOptions {
            evaluations: 40,
            samples: 30,
            ..Default::default()
        };
        let d = optimise_excitation(&model, JointTerms::NONE, &columns, &limits, &options).unwrap();
        assert!(d.condition.is_finite() && d.condition <= d.initial_condition && d.evaluations == 40);
        let t = &d.trajectory;
        for j in 0..model.nv() {
            let (_, v0, a0) = t.joint(j, 0.0);
            assert!(v0.abs() < 1e-12 && a0.abs() < 1e-12, "joint {j} not at rest");
            let (q_end, v_end, _) = t.joint(j, t.period());
            assert!((q_end - t.joint(j, 0.0).0).abs() < 1e-9 && v_end.abs() < 1e-9);
            for k in 0..10_000 {
                let (q, qd, qdd) = t.joint(j, k as f64 * t.period() / 10_000.0);
                assert!(q >= limits.lower[j] && q <= limits.upper[j], "joint {j} position");
                assert!(qd.abs() <= limits.velocity[j] && qdd.abs() <= limits.acceleration[j]);
            }
        }
        let again = excitation_condition(&model, JointTerms::NONE, &columns, t, options.samples).unwrap();
        eprintln!("condition {} (start {})", d.condition, d.initial_condition);
        assert_eq!(again, d.condition);
    }

    #[test]
    fn bad_settings_are_typed_errors() {
        let model = armctl_dynamics::robots::puma560();
        let limits = ExcitationLimits::from_model(&model, 1.0, 3.0);
        let o = ExcitationOptions::default();
        let e = optimise_excitation(&model, JointTerms::NONE, &[600], &limits, &o).unwrap_err();
        assert!(
            matches!(e, ExcitationError::ColumnOutOfRange { index: 600, .. }),
            "{e}"
        );
        let mut bad = limits.clone();
        bad.velocity[2] = 0.0;
        assert!(optimise_excitation(&model, JointTerms::NONE, &[0], &bad, &o).is_err());
        assert!(FourierExcitation::new(0.0, vec![0.0], vec![vec![1.0]], vec![vec![0.0]], 1.0).is_err());
        assert!(FourierExcitation::new(0.1, vec![0.0], vec![vec![1.0]], vec![vec![0.0, 1.0]], 1.0).is_err());
    }
}
