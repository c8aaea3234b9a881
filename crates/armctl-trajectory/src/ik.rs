//! Numerical inverse kinematics on any `armctl-dynamics` model and frame:
//! damped least squares (Levenberg–Marquardt) with a singular-value-based
//! adaptive damping, joint-limit projection, position-only or full-pose
//! targets, warm starts, and deterministic random restarts.
//!
//! Step: Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e (or (JᵀJ + λ² I)⁻¹ Jᵀ e when the
//! model has fewer joints than task rows), with
//! λ² = λ²_max (1 − (σ_min/ε)²) when σ_min < ε, else 0 — the
//! singular-value-based damping of Maciejewski & Klein (1988) / Chiaverini
//! (1997) — plus a Levenberg–Marquardt term μ that grows when a step does
//! not reduce the error and shrinks when it does. Away from singularities
//! the step is Gauss–Newton, which converges quadratically; near them the
//! damping bounds joint speeds. After each step q is projected onto the
//! joint limits (when enforced).
//!
//! All scratch lives in [`IkSolver`]: a solve allocates nothing unless it
//! fails (the error carries a copy of the closest configuration).

use crate::error::{IkError, IkErrorKind, TrajectoryError};
use crate::orientation::orientation_error;
use armctl_dynamics::{frame_pose_jacobian, frame_position_jacobian, FrameId, Model};
use armctl_rng::SplitMix64;
use nalgebra::{DVector, Isometry3, Matrix6, Matrix6xX, Vector3, Vector6};

/// An undamped step up to this multiple of `max_step` is taken (scaled down
/// to `max_step`); a longer one gets the singular-value damping.
const TRUST_FACTOR: f64 = 20.0;

/// What the IK should reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkTarget {
    /// The frame origin at a world position (m); orientation free.
    Position(Vector3<f64>),
    /// Frame origin and orientation (world).
    Pose(Isometry3<f64>),
}

impl IkTarget {
    fn rows(&self) -> usize {
        match self {
            IkTarget::Position(_) => 3,
            IkTarget::Pose(_) => 6,
        }
    }
    fn is_finite(&self) -> bool {
        match self {
            IkTarget::Position(p) => p.iter().all(|x| x.is_finite()),
            IkTarget::Pose(p) => {
                p.translation.vector.iter().all(|x| x.is_finite())
                    && p.rotation.coords.iter().all(|x| x.is_finite())
            }
        }
    }
}

/// The mid-range configuration: the middle of each joint's finite limits,
/// 0 where a joint is unlimited (the scenarios' default IK seed).
pub fn mid_range(model: &Model) -> Vec<f64> {
    model
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = (j.limits.lower, j.limits.upper);
            if lo.is_finite() && hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                0.0
            }
        })
        .collect()
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Success when the position residual is below this (m).
    pub position_tolerance: f64,
    /// Success when the orientation residual is below this (rad).
    pub orientation_tolerance: f64,
    /// Iteration budget per attempt.
    pub max_iterations: usize,
    /// Extra attempts from random configurations inside the limits when the
    /// first attempt (from the seed) fails. 0 for path following, where a
    /// restart could jump to another branch.
    pub restarts: usize,
    /// Seed of the restart generator (deterministic).
    pub restart_seed: u64,
    /// σ_min below which damping switches on (ε).
    pub singular_threshold: f64,
    /// Damping at σ_min = 0 (λ_max).
    pub max_damping: f64,
    /// Largest joint change per iteration (rad or m, ∞-norm).
    pub max_step: f64,
    /// Project onto the joint limits after every step.
    pub enforce_limits: bool,
    /// Attempts from the seed perturbed by up to ±`local_perturbation`
    /// (uniform, per joint) after the seed itself fails and before any
    /// global restart. They stay on the seed's branch while moving off a
    /// singular configuration where the Jacobian cannot see the error (a hand
    /// on a base axis that has to turn about it).
    pub local_restarts: usize,
    /// Size of the local perturbation (rad or m).
    pub local_perturbation: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            position_tolerance: 1e-10,
            orientation_tolerance: 1e-10,
            max_iterations: 100,
            restarts: 40,
            restart_seed: 0x5eed_1c0d,
            singular_threshold: 0.02,
            max_damping: 0.05,
            max_step: 0.5,
            enforce_limits: true,
            local_restarts: 0,
            local_perturbation: 0.05,
        }
    }
}

impl IkOptions {
    /// Defaults for following a path from a warm start: no global restarts
    /// (they could jump branch), 4 local restarts.
    pub fn path_following() -> Self {
        IkOptions {
            restarts: 0,
            local_restarts: 4,
            ..IkOptions::default()
        }
    }
}

/// Statistics of a successful solve; the solution is [`IkSolver::solution`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkStats {
    /// Iterations used, over all attempts.
    pub iterations: usize,
    /// Attempts used (1 = converged from the seed).
    pub attempts: usize,
    /// Position residual (m).
    pub position_residual: f64,
    /// Orientation residual (rad; 0 for position targets).
    pub orientation_residual: f64,
    /// Smallest singular value of the task Jacobian at the solution.
    pub min_singular_value: f64,
}

/// Preallocated IK workspace for one model and frame.
#[derive(Debug, Clone)]
pub struct IkSolver {
    data: armctl_dynamics::Data,
    frame: FrameId,
    nv: usize,
    lower: DVector<f64>,
    upper: DVector<f64>,
    options: IkOptions,
    jac: Matrix6xX<f64>,
    q: DVector<f64>,
    trial: DVector<f64>,
    dq: DVector<f64>,
    best: DVector<f64>,
    rng: SplitMix64,
}

/// Result of evaluating the error at a configuration.
#[derive(Debug, Clone, Copy)]
struct Eval {
    e: Vector6<f64>,
    pos: f64,
    ori: f64,
    cost: f64,
}

impl IkSolver {
    /// A solver for `frame` of `model`.
    pub fn new(model: &Model, frame: FrameId, options: IkOptions) -> Result<Self, TrajectoryError> {
        if frame >= model.frames().len() {
            return Err(TrajectoryError::Dynamics {
                step: 0,
                source: armctl_dynamics::DynamicsError::UnknownFrame { id: frame },
            });
        }
        for (what, x) in [
            ("position_tolerance", options.position_tolerance),
            ("orientation_tolerance", options.orientation_tolerance),
            ("singular_threshold", options.singular_threshold),
            ("max_step", options.max_step),
        ] {
            crate::error::positive(what, x)?;
        }
        if !(options.local_perturbation.is_finite() && options.local_perturbation >= 0.0) {
            return Err(TrajectoryError::OutOfRange {
                what: "local_perturbation",
                value: options.local_perturbation,
                expected: "finite and non-negative",
            });
        }
        if !(options.max_damping.is_finite() && options.max_damping >= 0.0) {
            return Err(TrajectoryError::OutOfRange {
                what: "max_damping",
                value: options.max_damping,
                expected: "finite and non-negative",
            });
        }
        let n = model.nv();
        let lower = DVector::from_iterator(n, model.joints().iter().map(|j| j.limits.lower));
        let upper = DVector::from_iterator(n, model.joints().iter().map(|j| j.limits.upper));
        Ok(IkSolver {
            data: model.data(),
            frame,
            nv: n,
            lower,
            upper,
            options,
            jac: Matrix6xX::zeros(n),
            q: DVector::zeros(n),
            trial: DVector::zeros(n),
            dq: DVector::zeros(n),
            best: DVector::zeros(n),
            rng: SplitMix64::new(options.restart_seed),
        })
    }

    /// A solver for the model's tip frame.
    pub fn for_tip(model: &Model, options: IkOptions) -> Result<Self, TrajectoryError> {
        Self::new(model, model.tip(), options)
    }

    /// The settings.
    pub fn options(&self) -> &IkOptions {
        &self.options
    }
    /// Changes the settings.
    pub fn set_options(&mut self, options: IkOptions) {
        self.options = options;
    }
    /// The frame being solved for.
    pub fn frame(&self) -> FrameId {
        self.frame
    }
    /// The last solution (or the closest configuration of a failed solve).
    pub fn solution(&self) -> &DVector<f64> {
        &self.best
    }

    /// Solves for `target` starting from `seed`; on success the solution is
    /// in [`IkSolver::solution`]. Allocation-free on success.
    pub fn solve(&mut self, model: &Model, target: &IkTarget, seed: &[f64]) -> Result<IkStats, IkError> {
        if model.nv() != self.nv || seed.len() != self.nv {
            return Err(self.bad_input("seed length or model does not match the solver"));
        }
        if !target.is_finite() {
            return Err(self.bad_input("target is not finite"));
        }
        if !seed.iter().all(|x| x.is_finite()) {
            return Err(self.bad_input("seed is not finite"));
        }
        let mut iterations = 0;
        let mut best_cost = f64::INFINITY;
        let mut best_eval = None;
        let local = self.options.local_restarts;
        for attempt in 0..=local + self.options.restarts {
            if attempt == 0 {
                self.q.copy_from_slice(seed);
            } else if attempt <= local {
                for (j, x) in self.q.iter_mut().enumerate() {
                    let u = 2.0 * self.rng.uniform() - 1.0;
                    *x = seed[j] + self.options.local_perturbation * u;
                }
            } else {
                self.random_configuration();
            }
            if self.options.enforce_limits {
                project(&mut self.q, &self.lower, &self.upper);
            }
            let (ev, its) = match self.attempt(model, target) {
                Ok(x) => x,
                Err(e) => {
                    return Err(IkError {
                        kind: IkErrorKind::Dynamics(e),
                        closest: self.q.clone(),
                        position_residual: f64::INFINITY,
                        orientation_residual: f64::INFINITY,
                        iterations,
                    })
                }
            };
            iterations += its;
            if ev.cost < best_cost {
                best_cost = ev.cost;
                best_eval = Some(ev);
                self.best.copy_from(&self.q);
            }
            if self.converged(&ev) {
                let sigma = self.min_singular_value(target.rows());
                return Ok(IkStats {
                    iterations,
                    attempts: attempt + 1,
                    position_residual: ev.pos,
                    orientation_residual: ev.ori,
                    min_singular_value: sigma,
                });
            }
        }
        let ev = best_eval.unwrap_or(Eval {
            e: Vector6::zeros(),
            pos: f64::INFINITY,
            ori: f64::INFINITY,
            cost: f64::INFINITY,
        });
        Err(IkError {
            kind: IkErrorKind::NotConverged,
            closest: self.best.clone(),
            position_residual: ev.pos,
            orientation_residual: ev.ori,
            iterations,
        })
    }

    fn bad_input(&self, what: &'static str) -> IkError {
        IkError {
            kind: IkErrorKind::BadInput { what },
            closest: self.best.clone(),
            position_residual: f64::INFINITY,
            orientation_residual: f64::INFINITY,
            iterations: 0,
        }
    }

    fn converged(&self, ev: &Eval) -> bool {
        ev.pos <= self.options.position_tolerance && ev.ori <= self.options.orientation_tolerance
    }

    /// Evaluates the error and the task Jacobian at `q` (or `trial`).
    fn evaluate(
        &mut self,
        model: &Model,
        target: &IkTarget,
        use_trial: bool,
    ) -> Result<Eval, armctl_dynamics::DynamicsError> {
        let q = if use_trial {
            self.trial.as_slice()
        } else {
            self.q.as_slice()
        };
        let mut e = Vector6::zeros();
        let (pos, ori) = match target {
            IkTarget::Position(p) => {
                let (x, j) = frame_position_jacobian(model, &mut self.data, q, self.frame)?;
                self.jac.fixed_rows_mut::<3>(0).copy_from(j);
                self.jac.fixed_rows_mut::<3>(3).fill(0.0);
                let ep = p - x;
                e.fixed_rows_mut::<3>(0).copy_from(&ep);
                (ep.norm(), 0.0)
            }
            IkTarget::Pose(t) => {
                let (x, j) = frame_pose_jacobian(model, &mut self.data, q, self.frame)?;
                self.jac.copy_from(j);
                let ep = t.translation.vector - x.translation.vector;
                // the error the step reduces: target − current, i.e. −φ
                let eo = -orientation_error(&x.rotation, &t.rotation);
                e.fixed_rows_mut::<3>(0).copy_from(&ep);
                e.fixed_rows_mut::<3>(3).copy_from(&eo);
                (ep.norm(), eo.norm())
            }
        };
        Ok(Eval {
            e,
            pos,
            ori,
            cost: e.norm_squared(),
        })
    }

    /// One attempt from `self.q`; leaves the best iterate in `self.q`.
    fn attempt(
        &mut self,
        model: &Model,
        target: &IkTarget,
    ) -> Result<(Eval, usize), armctl_dynamics::DynamicsError> {
        let rows = target.rows();
        let mut ev = self.evaluate(model, target, false)?;
        let mut mu = 0.0;
        let mut its = 0;
        let mut checkpoint = ev.cost;
        while its < self.options.max_iterations && !self.converged(&ev) {
            its += 1;
            // A converging Gauss–Newton run gains orders of magnitude every
            // few iterations; one that has stalled (a local minimum, a limit)
            // is better restarted.
            if its % 15 == 0 {
                if ev.cost > 0.5 * checkpoint && self.options.restarts + self.options.local_restarts > 0 {
                    break;
                }
                checkpoint = ev.cost;
            }
            if !self.compute_step(rows, &ev.e, mu) {
                mu = (mu * 10.0).max(1e-9);
                continue;
            }
            if self.options.enforce_limits && self.release_blocked_joints(rows, &ev.e, mu) {
                // Every remaining direction is blocked by a limit.
                break;
            }
            // Trial point with step limiting and projection.
            let inf = self.dq.amax();
            let scale = if inf > self.options.max_step {
                self.options.max_step / inf
            } else {
                1.0
            };
            self.trial.copy_from(&self.q);
            self.trial.axpy(scale, &self.dq, 1.0);
            if self.options.enforce_limits {
                project(&mut self.trial, &self.lower, &self.upper);
            }
            let trial_ev = self.evaluate(model, target, true)?;
            if trial_ev.cost < ev.cost {
                std::mem::swap(&mut self.q, &mut self.trial);
                ev = trial_ev;
                mu *= 0.1;
                if mu < 1e-12 {
                    mu = 0.0;
                }
            } else {
                // Restore the Jacobian at q and damp harder.
                ev = self.evaluate(model, target, false)?;
                mu = (mu * 10.0).max(1e-6 * (1.0 + ev.cost.sqrt()));
                if mu > 1e6 {
                    break;
                }
            }
        }
        Ok((ev, its))
    }

    /// Δq into `self.dq`: the Gauss–Newton/LM step with damping μ when it is
    /// finite and within `max_step`, otherwise the step with the adaptive
    /// singular-value damping added. False if neither can be computed.
    fn compute_step(&mut self, rows: usize, e: &Vector6<f64>, mu: f64) -> bool {
        let (gram, small) = self.gram(rows);
        if self.step(&gram, small, rows, e, mu) && self.dq.amax() <= TRUST_FACTOR * self.options.max_step {
            return true;
        }
        let lambda2 = adaptive_damping(
            gram_sigma_min(&gram),
            self.options.singular_threshold,
            self.options.max_damping,
        );
        self.step(&gram, small, rows, e, mu + lambda2.max(1e-12))
    }

    /// Joints sitting on a limit whose step points outwards are frozen (their
    /// Jacobian column zeroed) and the step recomputed, so the other joints
    /// take up the motion instead of the projection stalling the iteration.
    /// Returns true when no joint can move.
    fn release_blocked_joints(&mut self, rows: usize, e: &Vector6<f64>, mu: f64) -> bool {
        for _ in 0..self.nv {
            let mut changed = false;
            for j in 0..self.nv {
                let blocked = (self.q[j] <= self.lower[j] && self.dq[j] < 0.0)
                    || (self.q[j] >= self.upper[j] && self.dq[j] > 0.0);
                if blocked && self.jac.column(j).iter().any(|x| *x != 0.0) {
                    self.jac.column_mut(j).fill(0.0);
                    changed = true;
                }
            }
            if !changed {
                return false;
            }
            if !self.compute_step(rows, e, mu) {
                return true;
            }
        }
        self.dq.amax() == 0.0
    }

    fn gram(&self, rows: usize) -> (Matrix6<f64>, bool) {
        gram(&self.jac, self.nv, rows)
    }

    fn step(&mut self, g: &Matrix6<f64>, small: bool, rows: usize, e: &Vector6<f64>, damp: f64) -> bool {
        damped_step(&self.jac, self.nv, rows, g, small, e, damp, &mut self.dq)
    }

    fn min_singular_value(&self, rows: usize) -> f64 {
        let (g, small) = self.gram(rows);
        let k = if small { self.nv } else { rows };
        if k == 0 {
            return 0.0;
        }
        g.symmetric_eigenvalues().min().max(0.0).sqrt()
    }

    /// A configuration drawn uniformly inside the limits (±π or ±1 m where
    /// a joint is unlimited), from the solver's deterministic generator.
    fn random_configuration(&mut self) {
        for j in 0..self.nv {
            let (lo, hi) = finite_range(self.lower[j], self.upper[j]);
            let u = self.rng.uniform();
            self.q[j] = lo + (hi - lo) * u;
        }
    }

    /// Resets the restart generator (so repeated runs are bit-identical).
    pub fn reseed(&mut self, seed: u64) {
        self.rng = SplitMix64::new(seed);
    }
}

fn finite_range(lo: f64, hi: f64) -> (f64, f64) {
    let lo = if lo.is_finite() { lo } else { -std::f64::consts::PI };
    let hi = if hi.is_finite() { hi } else { std::f64::consts::PI };
    if hi > lo {
        (lo, hi)
    } else {
        (lo, lo)
    }
}

fn project(q: &mut DVector<f64>, lower: &DVector<f64>, upper: &DVector<f64>) {
    for ((x, lo), hi) in q.iter_mut().zip(lower.iter()).zip(upper.iter()) {
        if *x < *lo {
            *x = *lo;
        } else if *x > *hi {
            *x = *hi;
        }
    }
}

/// The k×k Gram matrix (J Jᵀ when n ≥ rows, else JᵀJ) of the first `rows`
/// rows of `jac`, padded to 6×6 with 1 + trace on the unused diagonal, which
/// exceeds every eigenvalue of the k×k block, so the smallest eigenvalue of
/// the padded matrix is σ²_min of J. Returns (matrix, n < rows).
pub(crate) fn gram(jac: &Matrix6xX<f64>, n: usize, rows: usize) -> (Matrix6<f64>, bool) {
    let mut g = Matrix6::zeros();
    let small = n < rows;
    let k = if small { n } else { rows };
    for r in 0..k {
        for c in 0..=r {
            let mut s = 0.0;
            if small {
                for i in 0..rows {
                    s += jac[(i, r)] * jac[(i, c)];
                }
            } else {
                for i in 0..n {
                    s += jac[(r, i)] * jac[(c, i)];
                }
            }
            g[(r, c)] = s;
            g[(c, r)] = s;
        }
    }
    let pad = 1.0 + g.trace();
    for i in k..6 {
        g[(i, i)] = pad;
    }
    (g, small)
}

/// σ_min of the task Jacobian from its padded Gram matrix.
pub(crate) fn gram_sigma_min(g: &Matrix6<f64>) -> f64 {
    g.symmetric_eigenvalues().min().max(0.0).sqrt()
}

/// Damped least-squares solve: `out` = Jᵀ (J Jᵀ + d I)⁻¹ e (n ≥ rows) or
/// (JᵀJ + d I)⁻¹ Jᵀ e (n < rows). False if singular or non-finite.
#[allow(clippy::too_many_arguments)]
pub(crate) fn damped_step(
    jac: &Matrix6xX<f64>,
    n: usize,
    rows: usize,
    g: &Matrix6<f64>,
    small: bool,
    e: &Vector6<f64>,
    damp: f64,
    out: &mut DVector<f64>,
) -> bool {
    let k = if small { n } else { rows };
    let mut a = *g;
    for i in 0..k {
        a[(i, i)] += damp;
    }
    let Some(chol) = a.cholesky() else {
        return false;
    };
    if small {
        let mut b = Vector6::zeros();
        for c in 0..n {
            let mut s = 0.0;
            for i in 0..rows {
                s += jac[(i, c)] * e[i];
            }
            b[c] = s;
        }
        let z = chol.solve(&b);
        for c in 0..n {
            out[c] = z[c];
        }
    } else {
        let y = chol.solve(e);
        for c in 0..n {
            let mut s = 0.0;
            for i in 0..rows {
                s += jac[(i, c)] * y[i];
            }
            out[c] = s;
        }
    }
    out.iter().all(|x| x.is_finite())
}

/// Adaptive damping λ² = λ²_max (1 − (σ_min/ε)²) below ε, else 0.
pub(crate) fn adaptive_damping(sigma_min: f64, eps: f64, max_damping: f64) -> f64 {
    if sigma_min < eps {
        max_damping * max_damping * (1.0 - (sigma_min / eps).powi(2))
    } else {
        0.0
    }
}
