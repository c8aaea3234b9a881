//! Cartesian → joint trajectories. At every sample time t_k = k T: solve IK
//! warm-started from the previous solution (so the branch stays
//! continuous), then q̇ = J⁺ ẋ and q̈ = J⁺ (ẍ − J̇ q̇) with the Jacobian and
//! J̇q̇ of `armctl-dynamics` (not by differencing), J⁺ the damped
//! pseudo-inverse of [`crate::ik`] (exact away from singularities). The
//! samples are joined by quintic Hermite segments ([`QuinticSpline`]), which
//! reproduce q, q̇, q̈ exactly at the samples. A [`ConversionReport`] lists
//! residuals, the smallest singular value, joint-limit violations and IK
//! failures: nothing is clamped or dropped silently.

use crate::error::TrajectoryError;
use crate::ik::{adaptive_damping, damped_step, gram, gram_sigma_min, IkOptions, IkSolver, IkTarget};
use crate::joint::QuinticSpline;
use crate::sample::{CartesianTrajectory, JointSample};
use crate::sampling::SampleClock;
use crate::singularity::{singular_values, TaskRows};
use armctl_dynamics::{frame_pose_jacobian, frame_position_jacobian, jacobian_dot_times_qd, FrameId, Model};
use nalgebra::{DVector, Isometry3, Matrix6xX, Translation3, Vector6};

/// Which part of the Cartesian path the joints must follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrientationMode {
    /// Position and, where the path prescribes one, orientation.
    FollowPath,
    /// Position only (orientation left free; for 3-DOF arms).
    PositionOnly,
}

/// What to do with joint limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitPolicy {
    /// Follow the path exactly even outside the limits, and list every
    /// violation in the report.
    Report,
    /// Keep the solution inside the limits (the IK projects onto them); the
    /// path error this causes appears as residual and IK failures.
    Enforce,
}

/// Settings of [`cartesian_to_joint`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConversionOptions {
    /// Sample period T (s).
    pub period: f64,
    /// Orientation handling.
    pub orientation: OrientationMode,
    /// Joint-limit handling.
    pub limits: LimitPolicy,
    /// IK settings (global restarts are used only for the first sample; later
    /// samples use at least the local restarts of [`IkOptions::path_following`]).
    pub ik: IkOptions,
}

impl ConversionOptions {
    /// Period `period`, orientation followed, limits reported.
    pub fn new(period: f64) -> Self {
        ConversionOptions {
            period,
            orientation: OrientationMode::FollowPath,
            limits: LimitPolicy::Report,
            ik: IkOptions::default(),
        }
    }
}

/// One joint's excursion beyond its limits.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitViolation {
    /// Joint index.
    pub joint: usize,
    /// Joint name.
    pub name: String,
    /// First time outside the limits (s).
    pub first_time: f64,
    /// The value furthest outside (rad or m).
    pub worst_value: f64,
    /// Time of the worst value (s).
    pub worst_time: f64,
    /// Lower limit.
    pub lower: f64,
    /// Upper limit.
    pub upper: f64,
    /// Number of samples outside.
    pub samples: usize,
}

/// One sample at which IK missed its tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkFailure {
    /// Sample index.
    pub step: usize,
    /// Time (s).
    pub time: f64,
    /// Position residual of the closest solution used (m).
    pub position_residual: f64,
    /// Orientation residual (rad).
    pub orientation_residual: f64,
}

/// What happened along a conversion.
#[derive(Debug, Clone, PartialEq)]
pub struct ConversionReport {
    /// Number of samples.
    pub samples: usize,
    /// Largest IK position residual over the samples (m).
    pub max_position_residual: f64,
    /// Largest IK orientation residual (rad).
    pub max_orientation_residual: f64,
    /// Smallest singular value of the task Jacobian and its time.
    pub min_singular_value: (f64, f64),
    /// Singular values (descending) at every sample.
    pub singular_values: Vec<Vec<f64>>,
    /// Joint-limit violations, one entry per offending joint.
    pub limit_violations: Vec<LimitViolation>,
    /// Samples at which IK did not converge (the closest solution was used).
    pub ik_failures: Vec<IkFailure>,
    /// Largest joint change between consecutive samples, its joint and time
    /// (a continuity check: a branch jump shows as a large step).
    pub max_joint_step: (f64, usize, f64),
    /// Per-joint (min, max) over the path.
    pub joint_ranges: Vec<(f64, f64)>,
    /// Per-joint largest |q̇|.
    pub max_joint_speed: Vec<f64>,
}

impl ConversionReport {
    /// Errors on the first limit violation or IK failure.
    pub fn ensure_clean(&self) -> Result<(), TrajectoryError> {
        if let Some(v) = self.limit_violations.first() {
            return Err(TrajectoryError::OutOfRange {
                what: "joint position along the path",
                value: v.worst_value,
                expected: "inside the joint limits (see the conversion report)",
            });
        }
        if let Some(f) = self.ik_failures.first() {
            return Err(TrajectoryError::OutOfRange {
                what: "IK residual along the path",
                value: f.position_residual.max(f.orientation_residual),
                expected: "below the IK tolerance (see the conversion report)",
            });
        }
        Ok(())
    }
}

/// A converted path: the knots, their interpolant, and the report.
#[derive(Debug, Clone, PartialEq)]
pub struct JointPath {
    /// Quintic-Hermite interpolant of the samples (a [`crate::JointTrajectory`]).
    pub trajectory: QuinticSpline,
    /// Sample times (s).
    pub times: Vec<f64>,
    /// q, q̇, q̈ at each sample.
    pub samples: Vec<JointSample>,
    /// What happened.
    pub report: ConversionReport,
}

/// Converts `path` to joint space for `frame` of `model`, starting the IK
/// from `q_start` (which picks the branch).
pub fn cartesian_to_joint(
    model: &Model,
    frame: FrameId,
    path: &dyn CartesianTrajectory,
    q_start: &[f64],
    options: &ConversionOptions,
) -> Result<JointPath, TrajectoryError> {
    let n = model.nv();
    if q_start.len() != n {
        return Err(TrajectoryError::DimensionMismatch {
            what: "q_start",
            expected: n,
            got: q_start.len(),
        });
    }
    if !q_start.iter().all(|x| x.is_finite()) {
        return Err(TrajectoryError::NonFinite { what: "q_start" });
    }
    let clock = SampleClock::new(options.period, path.duration())?;
    // The first sample is always solved inside the limits (a valid start,
    // with restarts); later samples follow the path warm-started.
    let mut ik_opts = options.ik;
    ik_opts.enforce_limits = true;
    let mut solver = IkSolver::new(model, frame, ik_opts)?;
    let mut data = model.data();
    let mut jac = Matrix6xX::zeros(n);
    let mut q = DVector::from_column_slice(q_start);
    let mut times = Vec::with_capacity(clock.len());
    let mut samples: Vec<JointSample> = Vec::with_capacity(clock.len());
    let mut report = ConversionReport {
        samples: clock.len(),
        max_position_residual: 0.0,
        max_orientation_residual: 0.0,
        min_singular_value: (f64::INFINITY, 0.0),
        singular_values: Vec::with_capacity(clock.len()),
        limit_violations: Vec::new(),
        ik_failures: Vec::new(),
        max_joint_step: (0.0, 0, 0.0),
        joint_ranges: vec![(f64::INFINITY, f64::NEG_INFINITY); n],
        max_joint_speed: vec![0.0; n],
    };
    let dyn_err = |step: usize| move |source| TrajectoryError::Dynamics { step, source };
    for (k, t) in clock.times() {
        let cs = path.sample(t);
        let follow_orientation =
            options.orientation == OrientationMode::FollowPath && cs.orientation.is_some();
        let target = match (follow_orientation, cs.orientation) {
            (true, Some(r)) => IkTarget::Pose(Isometry3::from_parts(Translation3::from(cs.position), r)),
            _ => IkTarget::Position(cs.position),
        };
        if k == 1 {
            ik_opts.restarts = 0;
            ik_opts.local_restarts = ik_opts
                .local_restarts
                .max(IkOptions::path_following().local_restarts);
            ik_opts.enforce_limits = options.limits == LimitPolicy::Enforce;
            solver.set_options(ik_opts);
        }
        match solver.solve(model, &target, q.as_slice()) {
            Ok(stats) => {
                q.copy_from(solver.solution());
                report.max_position_residual = report.max_position_residual.max(stats.position_residual);
                report.max_orientation_residual =
                    report.max_orientation_residual.max(stats.orientation_residual);
            }
            Err(e) => {
                if !e.closest.iter().all(|x| x.is_finite()) || e.closest.len() != n {
                    return Err(TrajectoryError::NonFinite { what: "IK solution" });
                }
                q.copy_from(&e.closest);
                report.max_position_residual = report.max_position_residual.max(e.position_residual);
                report.max_orientation_residual = report.max_orientation_residual.max(e.orientation_residual);
                report.ik_failures.push(IkFailure {
                    step: k,
                    time: t,
                    position_residual: e.position_residual,
                    orientation_residual: e.orientation_residual,
                });
            }
        }
        // Velocity and acceleration through the Jacobian.
        let rows = if follow_orientation { 6 } else { 3 };
        if rows == 6 {
            let (_, j) = frame_pose_jacobian(model, &mut data, q.as_slice(), frame).map_err(dyn_err(k))?;
            jac.copy_from(j);
        } else {
            let (_, j) =
                frame_position_jacobian(model, &mut data, q.as_slice(), frame).map_err(dyn_err(k))?;
            jac.fixed_rows_mut::<3>(0).copy_from(j);
            jac.fixed_rows_mut::<3>(3).fill(0.0);
        }
        let (g, small) = gram(&jac, n, rows);
        let sigma = gram_sigma_min(&g);
        let damp = adaptive_damping(sigma, ik_opts.singular_threshold, ik_opts.max_damping);
        let mut xd = Vector6::zeros();
        xd.fixed_rows_mut::<3>(0).copy_from(&cs.velocity);
        if rows == 6 {
            xd.fixed_rows_mut::<3>(3).copy_from(&cs.angular_velocity);
        }
        let mut sample = JointSample::zeros(n);
        sample.q.copy_from(&q);
        let ok_v = damped_step(&jac, n, rows, &g, small, &xd, damp.max(1e-14), &mut sample.qd);
        let bias = *jacobian_dot_times_qd(model, &mut data, q.as_slice(), sample.qd.as_slice(), frame)
            .map_err(dyn_err(k))?;
        let mut rhs = Vector6::zeros();
        rhs.fixed_rows_mut::<3>(0)
            .copy_from(&(cs.acceleration - bias.fixed_rows::<3>(0)));
        if rows == 6 {
            rhs.fixed_rows_mut::<3>(3)
                .copy_from(&(cs.angular_acceleration - bias.fixed_rows::<3>(3)));
        }
        let ok_a = damped_step(&jac, n, rows, &g, small, &rhs, damp.max(1e-14), &mut sample.qdd);
        if !ok_v || !ok_a {
            return Err(TrajectoryError::NonFinite {
                what: "joint velocity or acceleration (Jacobian rank-deficient)",
            });
        }
        // Report bookkeeping.
        let task = if rows == 6 {
            TaskRows::Pose
        } else {
            TaskRows::Position
        };
        let sv = singular_values(model, &mut data, q.as_slice(), frame, task).map_err(|e| match e {
            TrajectoryError::Dynamics { source, .. } => TrajectoryError::Dynamics { step: k, source },
            other => other,
        })?;
        if let Some(&m) = sv.last() {
            if m < report.min_singular_value.0 {
                report.min_singular_value = (m, t);
            }
        }
        report.singular_values.push(sv);
        for (j, joint) in model.joints().iter().enumerate() {
            let x = q[j];
            let r = &mut report.joint_ranges[j];
            r.0 = r.0.min(x);
            r.1 = r.1.max(x);
            report.max_joint_speed[j] = report.max_joint_speed[j].max(sample.qd[j].abs());
            let (lo, hi) = (joint.limits.lower, joint.limits.upper);
            if x < lo || x > hi {
                let outside = if x < lo { lo - x } else { x - hi };
                match report.limit_violations.iter_mut().find(|v| v.joint == j) {
                    Some(v) => {
                        v.samples += 1;
                        let prev = if v.worst_value < lo {
                            lo - v.worst_value
                        } else {
                            v.worst_value - hi
                        };
                        if outside > prev {
                            v.worst_value = x;
                            v.worst_time = t;
                        }
                    }
                    None => report.limit_violations.push(LimitViolation {
                        joint: j,
                        name: joint.name.clone(),
                        first_time: t,
                        worst_value: x,
                        worst_time: t,
                        lower: lo,
                        upper: hi,
                        samples: 1,
                    }),
                }
            }
            if let Some(prev) = samples.last() {
                let step = (x - prev.q[j]).abs();
                if step > report.max_joint_step.0 {
                    report.max_joint_step = (step, j, t);
                }
            }
        }
        times.push(t);
        samples.push(sample);
    }
    if times.len() < 2 {
        return Err(TrajectoryError::TooFewPoints {
            what: "samples (duration shorter than one period)",
            got: times.len(),
            need: 2,
        });
    }
    let trajectory = QuinticSpline::hermite(&times, &samples)?;
    Ok(JointPath {
        trajectory,
        times,
        samples,
        report,
    })
}
