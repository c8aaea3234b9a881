//! The Li–Han Lyapunov Cartesian controller (Li & Han, eq. 14): a spring of
//! stiffness β(‖ΔX‖) pulling the tip to X_d, mapped to joints by Jᵀ, joint
//! dampers K_d, and gravity compensation from the controller's own model —
//! plus the Lyapunov function (15) with the potential of the gain, for
//! tests and reports.

use crate::cartesian::{TaskKinematics, TaskSpace};
use crate::interface::{
    Actuation, ControlError, Controller, ControllerInfo, Measurement, Reference, ReferenceKind,
};
use crate::util;
use armctl_dynamics::{self as dynamics, Data, FrameId, Model};
use armctl_trajectory::CartesianSample;
use nalgebra::Vector6;

/// The spring gain β as a function of the error norm r = ‖ΔX‖. In a
/// scenario file: `{ constant = 300.0 }` or `{ nonlinear = { k = 300.0, c = 0.07 } }`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
pub enum LiHanGain {
    /// Constant β (N/m for position, N m/rad for orientation): Li–Han (14).
    Constant(f64),
    /// β(r) = k (1 + 1 / (c + r)): Li–Han (18) is `k = 300, c = 0.07`.
    Nonlinear {
        /// Scale k.
        k: f64,
        /// Offset c (m or rad), > 0.
        c: f64,
    },
}

impl LiHanGain {
    /// The paper's nonlinear gain (18): β(r) = 300 (1 + 1/(0.07 + r)).
    pub const PAPER_NONLINEAR: LiHanGain = LiHanGain::Nonlinear { k: 300.0, c: 0.07 };

    /// Checks the gain's constants (finite, positive).
    pub fn validate(&self, name: &str) -> Result<(), ControlError> {
        match *self {
            LiHanGain::Constant(beta) => util::positive(name, beta).map(|_| ()),
            LiHanGain::Nonlinear { k, c } => {
                util::positive(&format!("{name}.k"), k)?;
                util::positive(&format!("{name}.c"), c).map(|_| ())
            }
        }
    }

    /// β(r).
    pub fn beta(&self, r: f64) -> f64 {
        match *self {
            LiHanGain::Constant(beta) => beta,
            LiHanGain::Nonlinear { k, c } => k * (1.0 + 1.0 / (c + r)),
        }
    }

    /// The potential P(r) = ∫₀ʳ s β(s) ds, so that ∇ₓ P(‖ΔX‖) = β ΔX:
    /// ½ β r² for a constant gain; k r²/2 + k r − k c ln(1 + r/c) for the
    /// nonlinear gain, i.e. 150 r² + 300 r − 21 ln(1 + r/0.07) for (18).
    pub fn potential(&self, r: f64) -> f64 {
        match *self {
            LiHanGain::Constant(beta) => 0.5 * beta * r * r,
            LiHanGain::Nonlinear { k, c } => 0.5 * k * r * r + k * r - k * c * (r / c).ln_1p(),
        }
    }
}

/// Where the gravity term G(q) of (14) comes from.
#[derive(Debug, Clone)]
pub enum GravityCompensation {
    /// No gravity term (e.g. a plant without gravity).
    None,
    /// The controller's kinematic model.
    KinematicModel,
    /// A separate model (e.g. with a wrong payload) with the same joints.
    Model(Box<Model>),
}

/// Settings of [`LiHanController`].
#[derive(Debug, Clone)]
pub struct LiHanConfig {
    /// Sample period T (s).
    pub period: f64,
    /// Position or full pose.
    pub space: TaskSpace,
    /// β for the position error (Li–Han (14) / (18)).
    pub position_gain: LiHanGain,
    /// β for the orientation error (used with [`TaskSpace::Pose`]).
    pub orientation_gain: LiHanGain,
    /// K_d, one entry per joint (N m s/rad), ≥ 0. Per joint because the
    /// PUMA wrist inertias are tiny (docs/papers.md, "Practical notes").
    pub joint_damping: Vec<f64>,
    /// NOT in the paper: extra task-space damping −K_x Jᵀ (J q̇ − Ẋ_d) for
    /// tracking. 0 (default) keeps the pure law (14).
    pub task_damping: f64,
    /// Source of G(q).
    pub gravity: GravityCompensation,
    /// Tip frame (None = the model's default tip).
    pub tip: Option<FrameId>,
}

impl LiHanConfig {
    /// Position-only pure (14) with the given gain and damping, gravity
    /// from the kinematic model, default tip.
    pub fn position(period: f64, gain: LiHanGain, joint_damping: Vec<f64>) -> Self {
        LiHanConfig {
            period,
            space: TaskSpace::Position,
            position_gain: gain,
            orientation_gain: LiHanGain::Constant(1.0),
            joint_damping,
            task_damping: 0.0,
            gravity: GravityCompensation::KinematicModel,
            tip: None,
        }
    }
}

/// Li–Han (14): τ = −β(‖ΔX‖) Jᵀ(q) ΔX − K_d q̇ + G(q), ΔX = f(q) − X_d.
#[derive(Debug, Clone)]
pub struct LiHanController {
    kin: TaskKinematics,
    gravity_model: Option<(Model, Data)>,
    use_kinematic_gravity: bool,
    info: ControllerInfo,
    position_gain: LiHanGain,
    orientation_gain: LiHanGain,
    joint_damping: Vec<f64>,
    task_damping: f64,
}

impl LiHanController {
    /// Builds the controller over `model` (kinematics, and gravity unless
    /// configured otherwise); validates every gain and dimension.
    pub fn new(model: Model, config: LiHanConfig) -> Result<Self, ControlError> {
        let n = model.nv();
        config.position_gain.validate("position_gain")?;
        config.orientation_gain.validate("orientation_gain")?;
        let joint_damping = util::joint_gains("joint_damping", &config.joint_damping, n)?;
        let task_damping = util::non_negative("task_damping", config.task_damping)?;
        let (gravity_model, use_kinematic_gravity) = match config.gravity {
            GravityCompensation::None => (None, false),
            GravityCompensation::KinematicModel => (None, true),
            GravityCompensation::Model(m) => {
                util::same_dof("gravity model joints", n, &m)?;
                let d = m.data();
                (Some((*m, d)), false)
            }
        };
        let name = match (config.space, task_damping > 0.0) {
            (TaskSpace::Position, false) => "li_han",
            (TaskSpace::Pose, false) => "li_han_pose",
            (TaskSpace::Position, true) => "li_han+task_damping",
            (TaskSpace::Pose, true) => "li_han_pose+task_damping",
        };
        let info = ControllerInfo::new(
            name,
            n,
            config.period,
            ReferenceKind::Cartesian,
            Actuation::Torque,
        )?;
        let kin = TaskKinematics::new(model, config.tip, config.space)?;
        Ok(LiHanController {
            kin,
            gravity_model,
            use_kinematic_gravity,
            info,
            position_gain: config.position_gain,
            orientation_gain: config.orientation_gain,
            joint_damping,
            task_damping,
        })
    }

    /// The tip frame used.
    pub fn tip(&self) -> FrameId {
        self.kin.tip
    }

    /// ΔX = X − X_d of the last step (3 or 6 entries used).
    pub fn last_error(&self) -> &Vector6<f64> {
        &self.kin.error
    }

    /// The Lyapunov function (15) of this controller at (q, q̇) for a
    /// constant target, using the controller's model for M(q) and f(q).
    pub fn lyapunov(
        &mut self,
        q: &[f64],
        qd: &[f64],
        target: &CartesianSample,
    ) -> Result<Lyapunov, ControlError> {
        lyapunov(
            &self.kin.model,
            &mut self.kin.data,
            self.kin.tip,
            self.kin.space,
            self.position_gain,
            self.orientation_gain,
            q,
            qd,
            target,
        )
    }
}

/// The two terms of the Li–Han Lyapunov function (15).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lyapunov {
    /// ½ q̇ᵀ M(q) q̇ (J).
    pub kinetic: f64,
    /// P_p(‖Δp‖) (+ P_o(‖φ‖) for full pose) (J).
    pub potential: f64,
}

impl Lyapunov {
    /// V = kinetic + potential.
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential
    }
}

/// The Lyapunov function (15) V = ½ q̇ᵀ M q̇ + P(‖ΔX‖) with P the
/// potential of the gain ([`LiHanGain::potential`]); along the closed loop
/// of (14) with exact gravity compensation and a constant target,
/// dV/dt = −q̇ᵀ K_d q̇ − q̇ᵀ F (16). For [`TaskSpace::Pose`] the orientation
/// term P_o(‖φ‖) is added (see [`armctl_trajectory::orientation_error`]).
#[allow(clippy::too_many_arguments)]
pub fn lyapunov(
    model: &Model,
    data: &mut Data,
    tip: FrameId,
    space: TaskSpace,
    position_gain: LiHanGain,
    orientation_gain: LiHanGain,
    q: &[f64],
    qd: &[f64],
    target: &CartesianSample,
) -> Result<Lyapunov, ControlError> {
    let err = util::model_error(f64::NAN);
    let kinetic = dynamics::kinetic_energy(model, data, q, qd).map_err(&err)?;
    dynamics::forward_kinematics(model, data, q).map_err(&err)?;
    let pose = dynamics::frame_pose(model, data, tip).map_err(&err)?;
    let mut potential = position_gain.potential((pose.translation.vector - target.position).norm());
    if space == TaskSpace::Pose {
        let qdes = target
            .orientation
            .ok_or(ControlError::MissingOrientation { t: f64::NAN })?;
        let phi = armctl_trajectory::orientation_error(&pose.rotation, &qdes);
        potential += orientation_gain.potential(phi.norm());
    }
    Ok(Lyapunov { kinetic, potential })
}

impl Controller for LiHanController {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {
        self.kin.error.fill(0.0);
    }
    fn step(
        &mut self,
        measurement: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        util::zeroed_on_error(command, |command| {
            let t = measurement.t;
            util::check_command(command, self.info.dof())?;
            util::check_measurement(measurement, self.info.dof())?;
            let target = *self.kin.target(t, reference)?;
            self.kin.update(measurement, &target)?;

            // Li–Han (14) spring force β(‖ΔX‖) ΔX, per block (position, orientation).
            let mut force = Vector6::zeros();
            let dp = self.kin.error.fixed_rows::<3>(0).into_owned();
            force
                .fixed_rows_mut::<3>(0)
                .copy_from(&(dp * self.position_gain.beta(dp.norm())));
            if self.kin.space == TaskSpace::Pose {
                let phi = self.kin.error.fixed_rows::<3>(3).into_owned();
                force
                    .fixed_rows_mut::<3>(3)
                    .copy_from(&(phi * self.orientation_gain.beta(phi.norm())));
            }
            if self.task_damping > 0.0 {
                let v = self.kin.task_velocity(measurement.qd.as_slice());
                let mut desired = Vector6::zeros();
                desired.fixed_rows_mut::<3>(0).copy_from(&target.velocity);
                desired.fixed_rows_mut::<3>(3).copy_from(&target.angular_velocity);
                force += (v - desired) * self.task_damping;
            }
            command.iter_mut().for_each(|c| *c = 0.0);
            self.kin.add_jt_times(&force, -1.0, command);
            for (j, c) in command.iter_mut().enumerate() {
                *c -= self.joint_damping[j] * measurement.qd[j];
            }
            let q = measurement.q.as_slice();
            if self.use_kinematic_gravity {
                let g = dynamics::gravity(&self.kin.model, &mut self.kin.data, q)
                    .map_err(util::model_error(t))?;
                command.iter_mut().zip(g.iter()).for_each(|(c, g)| *c += g);
            } else if let Some((gm, gd)) = self.gravity_model.as_mut() {
                let g = dynamics::gravity(gm, gd, q).map_err(util::model_error(t))?;
                command.iter_mut().zip(g.iter()).for_each(|(c, g)| *c += g);
            }
            util::check_finite_command(t, command)
        })
    }
    fn parameter_names(&self) -> Vec<String> {
        (0..self.kin.space.dim()).map(|i| format!("dX[{i}]")).collect()
    }
    fn parameters(&self, out: &mut [f64]) {
        for (o, e) in out.iter_mut().zip(self.kin.error.iter()) {
            *o = *e;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nonlinear_potential_derivative_is_r_beta() {
        let g = LiHanGain::PAPER_NONLINEAR;
        for &r in &[1e-3, 0.05, 0.3, 1.7] {
            let h = 1e-6;
            let dp = (g.potential(r + h) - g.potential(r - h)) / (2.0 * h);
            assert!(
                (dp - r * g.beta(r)).abs() < 1e-5 * (1.0 + r * g.beta(r)),
                "r = {r}"
            );
        }
        // The closed form of docs/papers.md, "The nonlinear gain (18)".
        let r: f64 = 0.42;
        let closed = 150.0 * r * r + 300.0 * r - 21.0 * (1.0 + r / 0.07).ln();
        assert!((g.potential(r) - closed).abs() < 1e-12);
        assert_eq!(g.potential(0.0), 0.0);
    }

    #[test]
    fn gains_are_validated() {
        assert!(LiHanGain::Constant(-1.0).validate("b").is_err());
        assert!(LiHanGain::Constant(f64::NAN).validate("b").is_err());
        assert!(LiHanGain::Nonlinear { k: 300.0, c: 0.0 }.validate("b").is_err());
        assert!(LiHanGain::PAPER_NONLINEAR.validate("b").is_ok());
    }
}
