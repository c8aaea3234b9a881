//! The joint-torque regressor: τ = Y(q, q̇, q̈) π, the rigid-body dynamics
//! written linearly in the inertial parameters π (10 per moving body, in
//! Pinocchio's order `m, m·c_x, m·c_y, m·c_z, I_xx, I_xy, I_yy, I_xz, I_yz,
//! I_zz`, inertia about the body frame's origin in its axes; see
//! [`Model::dynamic_parameters`]), and the Slotine–Li regressor
//! Y(q, q̇, q̇_r, q̈_r) π = M(q) q̈_r + C(q, q̇) q̇_r + g(q) with the
//! Christoffel-consistent C of [`crate::coriolis_matrix`].
//!
//! One forward pass (Featherstone 2008, Table 5.1, body coordinates, gravity
//! as a base acceleration −g) gives every body's velocity and acceleration.
//! A body's spatial force is linear in its ten parameters,
//! f_k = Σ_c π_{k,c} φ_{k,c}; the ten "column forces" φ are sparse (the mass
//! column has no moment, the six rotational-inertia columns no force), 39
//! numbers per body. Joint i's torque is τ_i = S_iᵀ Σ_{k ∈ subtree(i)}
//! X*_{i←k} f_k, so Y[i, 10k + c] = (X_{k←i} S_i)ᵀ φ_{k,c}: instead of
//! moving ten forces up the tree per ancestor (Pinocchio's
//! `computeJointTorqueRegressor`), joint i's motion subspace is moved down
//! its subtree once (one motion transform per ancestor/descendant pair) and
//! paired with the 39 numbers. The subtree of a joint is a contiguous index
//! range in depth-first order.
//!
//! For the Slotine–Li regressor the forces are f = I a_r + B(v) v_r with
//! B(v) = ½[(v×*) I − I (v×) + (I v)×̄] (Echeandia & Wensing 2021), v the
//! actual and v_r the reference velocity, a_r = J q̈_r + J̇(q, q̇) q̇_r; with
//! q̇_r = q̇, q̈_r = q̈ it is the torque regressor.
//!
//! Optional per-joint columns ([`JointTerms`]): armature (τ_i += I_a,i q̈_i,
//! the convention of RNEA with armature), viscous (F_v,i q̇_i) and Coulomb
//! (F_c,i sign q̇_i) friction.

use nalgebra::{DMatrix, DMatrixViewMut, DVector};

use crate::data::{check_arg, check_data, Data};
use crate::error::DynamicsError;
use crate::model::Model;
use crate::regressor_pass::{any_non_finite, forward_pass, project, Pass, SAFE_MOTION};

/// Inertial parameters per moving body.
pub const PARAMETERS_PER_BODY: usize = 10;

/// Per-joint columns appended after the body columns of a regressor.
///
/// Per joint j (in joint order) the enabled terms follow each other in the
/// order armature, viscous, Coulomb: with all three, joint j's columns are
/// `10·n_bodies + 3j + {0, 1, 2}`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct JointTerms {
    /// Rotor inertia reflected to the joint: column q̈_j (q̈_r,j for Slotine–Li).
    pub armature: bool,
    /// Viscous friction: column q̇_j (q̇_r,j for Slotine–Li).
    pub viscous: bool,
    /// Coulomb friction: column sign(q̇_j) (0 at rest), the actual velocity in
    /// both regressors, so a Slotine–Li controller cancels it exactly.
    pub coulomb: bool,
}

impl JointTerms {
    /// Body columns only.
    pub const NONE: JointTerms = JointTerms {
        armature: false,
        viscous: false,
        coulomb: false,
    };
    /// Armature, viscous and Coulomb columns.
    pub const ALL: JointTerms = JointTerms {
        armature: true,
        viscous: true,
        coulomb: true,
    };

    /// Number of columns per joint.
    pub fn per_joint(&self) -> usize {
        usize::from(self.armature) + usize::from(self.viscous) + usize::from(self.coulomb)
    }

    /// Total columns of a regressor of `model` with these terms.
    pub fn columns(&self, model: &Model) -> usize {
        PARAMETERS_PER_BODY * model.nv() + self.per_joint() * model.nv()
    }

    /// Names of every column of a regressor of `model` with these terms:
    /// [`Model::dynamic_parameter_names`], then per joint `Ia`, `Fv`, `Fc`
    /// (armature, viscous, Coulomb) suffixed with the 1-based joint index.
    pub fn parameter_names(&self, model: &Model) -> Vec<String> {
        let mut names = model.dynamic_parameter_names();
        for j in 1..=model.nv() {
            for (on, name) in [(self.armature, "Ia"), (self.viscous, "Fv"), (self.coulomb, "Fc")] {
                if on {
                    names.push(format!("{name}{j}"));
                }
            }
        }
        names
    }

    /// The full parameter vector of `model` for these columns: its
    /// [`Model::dynamic_parameters`], then per joint its armature, `viscous`
    /// and `coulomb` (N m s/rad, N m) where these terms ask for them (the
    /// model stores no friction, so the caller gives it; zeros for none).
    ///
    /// Errors: [`DynamicsError::DimensionMismatch`] if `viscous` or
    /// `coulomb` is not one value per joint.
    pub fn parameters(
        &self,
        model: &Model,
        viscous: &[f64],
        coulomb: &[f64],
    ) -> Result<DVector<f64>, DynamicsError> {
        let n = model.nv();
        for (argument, v) in [("viscous", viscous), ("coulomb", coulomb)] {
            if v.len() != n {
                return Err(DynamicsError::DimensionMismatch {
                    argument,
                    expected: n,
                    got: v.len(),
                });
            }
        }
        let mut pi = model.dynamic_parameters().as_slice().to_vec();
        for j in 0..n {
            for (on, v) in [
                (self.armature, model.armature()[j]),
                (self.viscous, viscous[j]),
                (self.coulomb, coulomb[j]),
            ] {
                if on {
                    pi.push(v);
                }
            }
        }
        Ok(DVector::from_vec(pi))
    }
}

/// Body columns of the regressor into `data.torque_regressor`.
fn body_regressor(
    m: &Model,
    d: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    pass: Pass<'_>,
    kernel: &'static str,
) -> Result<(), DynamicsError> {
    let bound = forward_pass(m, &mut d.regressor, q, qd, qdd, pass);
    let n = m.nv();
    let y = d.torque_regressor.as_mut_slice();
    project(m, &mut d.regressor, y, n, pass);
    let unsafe_motion = bound.is_nan() || bound >= SAFE_MOTION;
    if unsafe_motion && any_non_finite(d.torque_regressor.as_slice()) {
        return Err(DynamicsError::NonFiniteResult { kernel });
    }
    Ok(())
}

/// Joint-torque regressor Y(q, q̇, q̈) (n × 10·n, body columns only) with
/// τ = Y π = RNEA(q, q̇, q̈) for π = [`Model::dynamic_parameters`], into
/// `data.torque_regressor`. Gravity is included; the same matrix as
/// Pinocchio's `computeJointTorqueRegressor`.
///
/// ```
/// use armctl_dynamics::{rnea, torque_regressor, Model};
/// let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/ur5.urdf");
/// let model = Model::from_urdf_file(urdf)?;
/// let mut data = model.data();
/// let (q, qd, qdd) = ([0.3, -1.2, 1.5, -0.4, 1.1, 0.2], [0.5; 6], [-1.0; 6]);
/// let pi = model.dynamic_parameters(); // 10 per body: m, m c, I about the joint frame
/// let tau = torque_regressor(&model, &mut data, &q, &qd, &qdd)? * &pi;
/// let want = rnea(&model, &mut data, &q, &qd, &qdd)?;
/// assert!((tau - want).amax() < 1e-9);
/// let heavier = model.with_dynamic_parameters((&pi * 1.5).as_slice())?; // a model from π
/// assert!((heavier.moving_mass() - 1.5 * model.moving_mass()).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn torque_regressor<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<&'d DMatrix<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_arg(m, "qd", qd)?;
    check_arg(m, "qdd", qdd)?;
    body_regressor(m, d, q, qd, qdd, Pass::Torque, "torque_regressor")?;
    Ok(&d.torque_regressor)
}

/// Slotine–Li regressor Y(q, q̇, q̇_r, q̈_r) (n × 10·n, body columns only)
/// with Y π = M(q) q̈_r + C(q, q̇) q̇_r + g(q), C the Christoffel-consistent
/// Coriolis matrix (Ṁ − 2C skew-symmetric, so the adaptive law's Lyapunov
/// argument holds), into `data.torque_regressor`.
pub fn slotine_li_regressor<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    qd_ref: &[f64],
    qdd_ref: &[f64],
) -> Result<&'d DMatrix<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_arg(m, "qd", qd)?;
    check_arg(m, "qd_ref", qd_ref)?;
    check_arg(m, "qdd_ref", qdd_ref)?;
    body_regressor(
        m,
        d,
        q,
        qd,
        qdd_ref,
        Pass::SlotineLi { qd_ref },
        "slotine_li_regressor",
    )?;
    Ok(&d.torque_regressor)
}

/// Momentum regressor: the generalised momentum M(q) q̇ = Y_p(q, q̇) π
/// (n × 10·n, body columns only), into `data.torque_regressor`. With
/// [`coriolis_transpose_regressor`] and the gravity regressor
/// (`torque_regressor` at q̇ = q̈ = 0) it writes the dynamics without q̈,
/// τ = d/dt(M q̇) − C(q, q̇)ᵀ q̇ + g(q), which filtered-regressor (composite)
/// adaptive laws use.
pub fn momentum_regressor<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<&'d DMatrix<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_arg(m, "qd", qd)?;
    body_regressor(m, d, q, qd, qd, Pass::Momentum, "momentum_regressor")?;
    Ok(&d.torque_regressor)
}

/// C(q, q̇)ᵀ q̇ = ∂T/∂q = Y_c(q, q̇) π (n × 10·n, body columns only), with
/// C the Christoffel-consistent Coriolis matrix, into
/// `data.torque_regressor`: ∂T/∂q_i = Σ_{b ∈ subtree(i)} (I_b v_b) ·
/// X_{b←i}(v_i × S_i), the same subtree transport as the torque regressor
/// with v_i × S_i in place of S_i.
pub fn coriolis_transpose_regressor<'d>(
    m: &Model,
    d: &'d mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<&'d DMatrix<f64>, DynamicsError> {
    check_data(m, d)?;
    check_arg(m, "q", q)?;
    check_arg(m, "qd", qd)?;
    body_regressor(
        m,
        d,
        q,
        qd,
        qd,
        Pass::CoriolisTranspose,
        "coriolis_transpose_regressor",
    )?;
    Ok(&d.torque_regressor)
}

/// Checks `out` has n rows and `terms.columns(model)` columns.
fn check_out(m: &Model, terms: JointTerms, out: &DMatrixViewMut<'_, f64>) -> Result<(), DynamicsError> {
    let n = m.nv();
    if out.nrows() != n {
        return Err(DynamicsError::DimensionMismatch {
            argument: "out (rows)",
            expected: n,
            got: out.nrows(),
        });
    }
    let cols = terms.columns(m);
    if out.ncols() != cols {
        return Err(DynamicsError::DimensionMismatch {
            argument: "out (columns)",
            expected: cols,
            got: out.ncols(),
        });
    }
    Ok(())
}

/// Copies the body columns from `data.torque_regressor` and writes the joint
/// terms' diagonal blocks; `value(j)` gives joint j's (armature, viscous,
/// Coulomb) column entries.
fn write_out(
    m: &Model,
    d: &Data,
    terms: JointTerms,
    value: impl Fn(usize) -> [f64; 3],
    out: &mut DMatrixViewMut<'_, f64>,
) {
    let n = m.nv();
    let nb = PARAMETERS_PER_BODY * n;
    out.columns_mut(0, nb).copy_from(&d.torque_regressor);
    let per = terms.per_joint();
    if per == 0 {
        return;
    }
    out.columns_mut(nb, per * n).fill(0.0);
    for j in 0..n {
        let mut c = nb + per * j;
        for (on, v) in [terms.armature, terms.viscous, terms.coulomb]
            .into_iter()
            .zip(value(j))
        {
            if on {
                out[(j, c)] = v;
                c += 1;
            }
        }
    }
}

/// sign(x), 0 at 0.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The torque regressor with optional per-joint columns, written into `out`
/// (n × `terms.columns(model)`, e.g. a block of rows of a stacked
/// identification matrix: `torque_regressor_into(.., big.rows_mut(r, n))`).
/// Also leaves the body columns in `data.torque_regressor`.
#[allow(clippy::too_many_arguments)]
pub fn torque_regressor_into(
    m: &Model,
    d: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    terms: JointTerms,
    mut out: DMatrixViewMut<'_, f64>,
) -> Result<(), DynamicsError> {
    check_out(m, terms, &out)?;
    torque_regressor(m, d, q, qd, qdd)?;
    write_out(m, d, terms, |j| [qdd[j], qd[j], sign(qd[j])], &mut out);
    Ok(())
}

/// The Slotine–Li regressor with optional per-joint columns (armature ·
/// q̈_r, viscous · q̇_r, Coulomb · sign q̇), written into `out`
/// (n × `terms.columns(model)`). Also leaves the body columns in
/// `data.torque_regressor`.
#[allow(clippy::too_many_arguments)]
pub fn slotine_li_regressor_into(
    m: &Model,
    d: &mut Data,
    q: &[f64],
    qd: &[f64],
    qd_ref: &[f64],
    qdd_ref: &[f64],
    terms: JointTerms,
    mut out: DMatrixViewMut<'_, f64>,
) -> Result<(), DynamicsError> {
    check_out(m, terms, &out)?;
    slotine_li_regressor(m, d, q, qd, qd_ref, qdd_ref)?;
    write_out(m, d, terms, |j| [qdd_ref[j], qd_ref[j], sign(qd[j])], &mut out);
    Ok(())
}

/// The momentum regressor with optional per-joint columns (armature · q̇;
/// the friction columns are zero: friction stores no momentum), into `out`
/// (n × `terms.columns(model)`). Also leaves the body columns in
/// `data.torque_regressor`.
pub fn momentum_regressor_into(
    m: &Model,
    d: &mut Data,
    q: &[f64],
    qd: &[f64],
    terms: JointTerms,
    mut out: DMatrixViewMut<'_, f64>,
) -> Result<(), DynamicsError> {
    check_out(m, terms, &out)?;
    momentum_regressor(m, d, q, qd)?;
    write_out(m, d, terms, |j| [qd[j], 0.0, 0.0], &mut out);
    Ok(())
}

/// The C(q, q̇)ᵀ q̇ regressor with per-joint columns (all zero: neither the
/// armature nor friction enter ∂T/∂q of the links), into `out`
/// (n × `terms.columns(model)`). Also leaves the body columns in
/// `data.torque_regressor`.
pub fn coriolis_transpose_regressor_into(
    m: &Model,
    d: &mut Data,
    q: &[f64],
    qd: &[f64],
    terms: JointTerms,
    mut out: DMatrixViewMut<'_, f64>,
) -> Result<(), DynamicsError> {
    check_out(m, terms, &out)?;
    coriolis_transpose_regressor(m, d, q, qd)?;
    write_out(m, d, terms, |_| [0.0; 3], &mut out);
    Ok(())
}
