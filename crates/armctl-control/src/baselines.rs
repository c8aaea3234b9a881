//! The standard controllers the papers' laws are judged against, on the
//! same [`Controller`] trait: independent joint PD servos on IK-converted
//! references (Li–Han Fig. 1 "conventional"), PD + gravity, computed
//! torque, resolved-motion rate control with damped least squares, and
//! Khatib's operational-space control.

use crate::cartesian::{TaskKinematics, TaskSpace};
use crate::interface::{
    Actuation, ControlError, Controller, ControllerInfo, Measurement, Reference, ReferenceKind,
};
use crate::util;
use armctl_dynamics::{self as dynamics, Data, FrameId, Model};
use nalgebra::{DMatrix, DVector, Vector6};

/// Independent joint PD servos τᵢ = Kpᵢ (q_dᵢ − qᵢ) + Kvᵢ (q̇_dᵢ − q̇ᵢ)
/// (Li–Han Fig. 1, "Kp + s Kv"), optionally + g(q) from a model.
#[derive(Debug, Clone)]
pub struct JointPd {
    kp: Vec<f64>,
    kv: Vec<f64>,
    info: ControllerInfo,
    gravity: Option<(Model, Data)>,
}

impl JointPd {
    /// Pure PD servos (no model).
    pub fn new(period: f64, kp: &[f64], kv: &[f64]) -> Result<Self, ControlError> {
        let n = kp.len();
        Ok(JointPd {
            kp: util::joint_gains("kp", kp, n)?,
            kv: util::joint_gains("kv", kv, n)?,
            info: ControllerInfo::new("joint_pd", n, period, ReferenceKind::Joint, Actuation::Torque)?,
            gravity: None,
        })
    }

    /// PD + gravity compensation g(q) from `model` (which may differ from the plant's).
    pub fn with_gravity(period: f64, kp: &[f64], kv: &[f64], model: Model) -> Result<Self, ControlError> {
        let mut pd = JointPd::new(period, kp, kv)?;
        util::same_dof("gravity model joints", kp.len(), &model)?;
        let data = model.data();
        pd.gravity = Some((model, data));
        pd.info = pd.info.adapted("pd_gravity", Actuation::Torque);
        Ok(pd)
    }
}

impl Controller for JointPd {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {}
    fn step(
        &mut self,
        m: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        util::zeroed_on_error(command, |command| {
            let n = self.info.dof();
            util::check_command(command, n)?;
            util::check_measurement(m, n)?;
            let r = util::joint_reference(reference, n)?;
            for j in 0..n {
                command[j] = self.kp[j] * (r.q[j] - m.q[j]) + self.kv[j] * (r.qd[j] - m.qd[j]);
            }
            if let Some((model, data)) = self.gravity.as_mut() {
                let g = dynamics::gravity(model, data, m.q.as_slice()).map_err(util::model_error(m.t))?;
                command.iter_mut().zip(g.iter()).for_each(|(c, g)| *c += g);
            }
            util::check_finite_command(m.t, command)
        })
    }
}

/// Computed torque τ = M(q)(q̈_d + Kv ė + Kp e) + C(q, q̇) q̇ + g(q),
/// e = q_d − q, from a model that may differ from the plant's (evaluated
/// as one RNEA pass with the commanded acceleration).
#[derive(Debug, Clone)]
pub struct ComputedTorque {
    model: Model,
    data: Data,
    kp: Vec<f64>,
    kv: Vec<f64>,
    info: ControllerInfo,
    accel: Vec<f64>,
}

impl ComputedTorque {
    /// Per-joint Kp (1/s²) and Kv (1/s).
    pub fn new(model: Model, period: f64, kp: &[f64], kv: &[f64]) -> Result<Self, ControlError> {
        let n = model.nv();
        let data = model.data();
        Ok(ComputedTorque {
            kp: util::joint_gains("kp", kp, n)?,
            kv: util::joint_gains("kv", kv, n)?,
            info: ControllerInfo::new(
                "computed_torque",
                n,
                period,
                ReferenceKind::Joint,
                Actuation::Torque,
            )?,
            accel: vec![0.0; n],
            model,
            data,
        })
    }
}

impl Controller for ComputedTorque {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {}
    fn step(
        &mut self,
        m: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        util::zeroed_on_error(command, |command| {
            let n = self.info.dof();
            util::check_command(command, n)?;
            util::check_measurement(m, n)?;
            let r = util::joint_reference(reference, n)?;
            for j in 0..n {
                self.accel[j] = r.qdd[j] + self.kv[j] * (r.qd[j] - m.qd[j]) + self.kp[j] * (r.q[j] - m.q[j]);
            }
            let tau = dynamics::rnea(
                &self.model,
                &mut self.data,
                m.q.as_slice(),
                m.qd.as_slice(),
                &self.accel,
            )
            .map_err(util::model_error(m.t))?;
            command.copy_from_slice(tau.as_slice());
            util::check_finite_command(m.t, command)
        })
    }
}

/// Settings of [`ResolvedRate`].
#[derive(Debug, Clone)]
pub struct ResolvedRateConfig {
    /// Sample period (s).
    pub period: f64,
    /// Position or full pose.
    pub space: TaskSpace,
    /// Cartesian error gain Kx (1/s): ẋ_cmd = ẋ_d − Kx ΔX.
    pub task_gain: f64,
    /// Damping λ of the least-squares inverse (m or rad), ≥ 0.
    pub damping: f64,
    /// Joint position gains on the integrated joint reference.
    pub kp: Vec<f64>,
    /// Joint velocity gains.
    pub kv: Vec<f64>,
    /// Add g(q) from the controller's model.
    pub gravity: bool,
    /// Tip frame (None = model default).
    pub tip: Option<FrameId>,
}

/// Resolved-motion rate control (Whitney) with damped least squares:
/// q̇_r = Jᵀ (J Jᵀ + λ² I)⁻¹ (ẋ_d − Kx ΔX), q_r integrated from the
/// measured start, then the joint servo τ = Kp (q_r − q) + Kv (q̇_r − q̇) (+ g).
#[derive(Debug, Clone)]
pub struct ResolvedRate {
    kin: TaskKinematics,
    cfg: ResolvedRateConfig,
    gram: DMatrix<f64>,
    qd_ref: Vec<f64>,
    q_ref: Vec<f64>,
    started: bool,
    info: ControllerInfo,
}

impl ResolvedRate {
    /// Validates gains, damping and dimensions.
    pub fn new(model: Model, config: ResolvedRateConfig) -> Result<Self, ControlError> {
        let n = model.nv();
        let info = ControllerInfo::new(
            "resolved_rate_dls",
            n,
            config.period,
            ReferenceKind::Cartesian,
            Actuation::Torque,
        )?;
        util::non_negative("task_gain", config.task_gain)?;
        util::non_negative("damping", config.damping)?;
        util::joint_gains("kp", &config.kp, n)?;
        util::joint_gains("kv", &config.kv, n)?;
        let m = config.space.dim();
        let kin = TaskKinematics::new(model, config.tip, config.space)?;
        Ok(ResolvedRate {
            kin,
            cfg: config,
            gram: DMatrix::zeros(m, m),
            qd_ref: vec![0.0; n],
            q_ref: vec![0.0; n],
            started: false,
            info,
        })
    }

    /// The joint velocity reference of the last step.
    pub fn joint_velocity_reference(&self) -> &[f64] {
        &self.qd_ref
    }
}

impl Controller for ResolvedRate {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {
        self.started = false;
        self.qd_ref.iter_mut().for_each(|v| *v = 0.0);
    }
    fn step(
        &mut self,
        m: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        util::zeroed_on_error(command, |command| {
            let (n, t) = (self.info.dof(), m.t);
            util::check_command(command, n)?;
            util::check_measurement(m, n)?;
            let target = *self.kin.target(t, reference)?;
            self.kin.update(m, &target)?;
            if !self.started {
                self.q_ref.copy_from_slice(m.q.as_slice());
                self.started = true;
            }
            let dim = self.cfg.space.dim();
            let mut xdot = Vector6::zeros();
            xdot.fixed_rows_mut::<3>(0).copy_from(&target.velocity);
            xdot.fixed_rows_mut::<3>(3).copy_from(&target.angular_velocity);
            let mut w = [0.0; 6];
            for r in 0..dim {
                w[r] = xdot[r] - self.cfg.task_gain * self.kin.error[r];
            }
            // (J Jᵀ + λ² I) y = ẋ_cmd, then q̇_r = Jᵀ y.
            let j = &self.kin.data.jacobian;
            let lambda2 = self.cfg.damping * self.cfg.damping;
            for a in 0..dim {
                for b in 0..=a {
                    let mut s = 0.0;
                    for c in 0..n {
                        s += j[(a, c)] * j[(b, c)];
                    }
                    self.gram[(a, b)] = s + if a == b { lambda2 } else { 0.0 };
                }
            }
            if !util::cholesky_in_place(&mut self.gram, dim) {
                return Err(ControlError::DegenerateLaw {
                    t,
                    joint: 0,
                    what: "J Jᵀ + λ² I not positive definite (singular Jacobian with zero damping)",
                });
            }
            util::cholesky_solve(&self.gram, dim, &mut w[..dim]);
            let mut y = Vector6::zeros();
            y.as_mut_slice()[..dim].copy_from_slice(&w[..dim]);
            self.qd_ref.iter_mut().for_each(|v| *v = 0.0);
            self.kin.add_jt_times(&y, 1.0, &mut self.qd_ref);
            for c in 0..n {
                command[c] =
                    self.cfg.kp[c] * (self.q_ref[c] - m.q[c]) + self.cfg.kv[c] * (self.qd_ref[c] - m.qd[c]);
                self.q_ref[c] += self.cfg.period * self.qd_ref[c];
            }
            if self.cfg.gravity {
                let g = dynamics::gravity(&self.kin.model, &mut self.kin.data, m.q.as_slice())
                    .map_err(util::model_error(t))?;
                command.iter_mut().zip(g.iter()).for_each(|(c, g)| *c += g);
            }
            util::check_finite_command(t, command)
        })
    }
}

/// Settings of [`OperationalSpace`].
#[derive(Debug, Clone)]
pub struct OperationalSpaceConfig {
    /// Sample period (s).
    pub period: f64,
    /// Position or full pose.
    pub space: TaskSpace,
    /// Task stiffness Kp (1/s²), applied to every task coordinate.
    pub kp: f64,
    /// Task damping Kv (1/s).
    pub kv: f64,
    /// Damping added to the diagonal of Λ⁻¹ = J M⁻¹ Jᵀ before inversion
    /// (near singularities), ≥ 0. This value *is* λ² (units of J M⁻¹ Jᵀ:
    /// 1/kg on position rows) — unlike [`ResolvedRateConfig::damping`],
    /// which is λ and is squared inside.
    pub damping: f64,
    /// Null-space joint damping τ₀ = −K_null q̇ (redundant arms), projected by Nᵀ.
    pub null_damping: f64,
    /// Tip frame (None = model default).
    pub tip: Option<FrameId>,
}

/// Khatib's operational-space control: Λ = (J M⁻¹ Jᵀ + λ² I)⁻¹,
/// F = Λ (ẍ_d + Kv ė + Kp e − J̇ q̇), τ = Jᵀ F + C q̇ + g + Nᵀ τ₀ with
/// Nᵀ = I − Jᵀ J̄ᵀ, J̄ = M⁻¹ Jᵀ Λ. For a square, non-singular J this equals
/// Khatib's F = Λ ẍ* + μ + p; for a redundant arm the difference lies in
/// the null space.
#[derive(Debug, Clone)]
pub struct OperationalSpace {
    kin: TaskKinematics,
    cfg: OperationalSpaceConfig,
    mass_chol: DMatrix<f64>,
    /// M⁻¹ Jᵀ (n×m).
    minv_jt: DMatrix<f64>,
    lambda_inv: DMatrix<f64>,
    column: DVector<f64>,
    zeros: Vec<f64>,
    info: ControllerInfo,
}

impl OperationalSpace {
    /// Validates gains, damping and dimensions.
    pub fn new(model: Model, config: OperationalSpaceConfig) -> Result<Self, ControlError> {
        let n = model.nv();
        let info = ControllerInfo::new(
            "operational_space",
            n,
            config.period,
            ReferenceKind::Cartesian,
            Actuation::Torque,
        )?;
        util::non_negative("kp", config.kp)?;
        util::non_negative("kv", config.kv)?;
        util::non_negative("damping", config.damping)?;
        util::non_negative("null_damping", config.null_damping)?;
        let m = config.space.dim();
        let kin = TaskKinematics::new(model, config.tip, config.space)?;
        Ok(OperationalSpace {
            kin,
            cfg: config,
            mass_chol: DMatrix::zeros(n, n),
            minv_jt: DMatrix::zeros(n, m),
            lambda_inv: DMatrix::zeros(m, m),
            column: DVector::zeros(n),
            zeros: vec![0.0; n],
            info,
        })
    }
}

impl Controller for OperationalSpace {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {}
    fn step(
        &mut self,
        m: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        util::zeroed_on_error(command, |command| {
            let (n, t) = (self.info.dof(), m.t);
            util::check_command(command, n)?;
            util::check_measurement(m, n)?;
            let target = *self.kin.target(t, reference)?;
            let (q, qd) = (m.q.as_slice(), m.qd.as_slice());
            let err = util::model_error(t);
            let dim = self.cfg.space.dim();

            // M(q), factored in place.
            let mass = dynamics::crba(&self.kin.model, &mut self.kin.data, q).map_err(&err)?;
            self.mass_chol.copy_from(mass);
            if !util::cholesky_in_place(&mut self.mass_chol, n) {
                return Err(ControlError::DegenerateLaw {
                    t,
                    joint: 0,
                    what: "mass matrix not positive definite",
                });
            }
            // J̇ q̇, then J and ΔX (update runs the Jacobian last so data.jacobian is current).
            let jdqd =
                *dynamics::jacobian_dot_times_qd(&self.kin.model, &mut self.kin.data, q, qd, self.kin.tip)
                    .map_err(&err)?;
            self.kin.update(m, &target)?;
            let v = self.kin.task_velocity(qd);

            // M⁻¹ Jᵀ column by column, then Λ⁻¹ = J M⁻¹ Jᵀ + λ² I.
            for r in 0..dim {
                for c in 0..n {
                    self.column[c] = self.kin.data.jacobian[(r, c)];
                }
                util::cholesky_solve(&self.mass_chol, n, self.column.as_mut_slice());
                self.minv_jt.set_column(r, &self.column);
            }
            for a in 0..dim {
                for b in 0..=a {
                    let mut s = 0.0;
                    for c in 0..n {
                        s += self.kin.data.jacobian[(a, c)] * self.minv_jt[(c, b)];
                    }
                    if a == b {
                        s += self.cfg.damping;
                    }
                    self.lambda_inv[(a, b)] = s;
                }
            }
            if !util::cholesky_in_place(&mut self.lambda_inv, dim) {
                return Err(ControlError::DegenerateLaw {
                    t,
                    joint: 0,
                    what: "J M⁻¹ Jᵀ + λ² I not positive definite (singular Jacobian with zero damping)",
                });
            }
            // a* = ẍ_d + Kv (ẋ_d − J q̇) + Kp (X_d − X) − J̇ q̇ ; F = Λ a*.
            let mut xdot = Vector6::zeros();
            xdot.fixed_rows_mut::<3>(0).copy_from(&target.velocity);
            xdot.fixed_rows_mut::<3>(3).copy_from(&target.angular_velocity);
            let mut xddot = Vector6::zeros();
            xddot.fixed_rows_mut::<3>(0).copy_from(&target.acceleration);
            xddot
                .fixed_rows_mut::<3>(3)
                .copy_from(&target.angular_acceleration);
            let mut f = [0.0; 6];
            for r in 0..dim {
                f[r] = xddot[r] + self.cfg.kv * (xdot[r] - v[r]) - self.cfg.kp * self.kin.error[r] - jdqd[r];
            }
            util::cholesky_solve(&self.lambda_inv, dim, &mut f[..dim]);
            let mut force = Vector6::zeros();
            force.as_mut_slice()[..dim].copy_from_slice(&f[..dim]);

            // C q̇ + g in one RNEA pass with zero acceleration.
            let h = dynamics::rnea(&self.kin.model, &mut self.kin.data, q, qd, &self.zeros).map_err(&err)?;
            command.copy_from_slice(h.as_slice());
            self.kin.add_jt_times(&force, 1.0, command);

            // Null space: τ₀ − Jᵀ Λ (M⁻¹Jᵀ)ᵀ τ₀ with τ₀ = −K_null q̇.
            if self.cfg.null_damping > 0.0 && n > dim {
                let mut s = [0.0; 6];
                for r in 0..dim {
                    let mut acc = 0.0;
                    for c in 0..n {
                        acc += self.minv_jt[(c, r)] * (-self.cfg.null_damping * qd[c]);
                    }
                    s[r] = acc;
                }
                util::cholesky_solve(&self.lambda_inv, dim, &mut s[..dim]);
                let mut sv = Vector6::zeros();
                sv.as_mut_slice()[..dim].copy_from_slice(&s[..dim]);
                for c in 0..n {
                    command[c] -= self.cfg.null_damping * qd[c];
                }
                self.kin.add_jt_times(&sv, -1.0, command);
            }
            util::check_finite_command(t, command)
        })
    }
}
