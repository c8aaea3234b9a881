//! The block MIMO Koivo–Guo STC (25)–(30): one structured estimator over
//! the groups, the law (30) per row.

use super::{
    estimation_error, floor_bound, joint_reference, koivo_guo_law, resolve_law, validate_common,
    velocity_reference, DegeneratePolicy, GainFloor, History, VelocityReference,
};
use crate::interface::{
    Actuation, ControlError, Controller, ControllerInfo, Measurement, Reference, ReferenceKind,
};
use crate::util;
use armctl_estimation::{
    CovarianceForm, DynRls, Guards, MultiOutputEstimator, RecursiveEstimator, Rls, Single, StructuredRls,
};
use nalgebra::Dyn;

/// The input weight R of the block cost (29), R = diag(‖B̂₀‖²).
///
/// Koivo–Guo (29) is ambiguous about what ‖B̂₀‖ is; both readings are here.
/// With b̂⁰(k−1) in R (as ε in the SISO case) and diagonal B̂₀, (30) is,
/// per joint j of a group g, uⱼ = b̂⁰ⱼ / (b̂⁰ⱼ² + Rⱼⱼ) · eⱼ:
///
/// * [`BlockWeight::PerJointSquared`] (the default of
///   [`BlockStcConfig::guarded`]): Rⱼⱼ = b̂⁰ⱼ², so uⱼ = eⱼ / (2 b̂⁰ⱼ) —
///   exactly the SISO law (24) with ε = b̂⁰²;
/// * [`BlockWeight::GroupFrobeniusSquared`]: Rⱼⱼ = Σ_{l∈g} b̂⁰ₗ², so with
///   three similar gains uⱼ ≈ eⱼ / (4 b̂⁰ⱼ): half the SISO loop gain.
///
/// Measured (docs/control.md): on the Koivo–Guo line the group reading
/// tracks ten times worse than SISO (max hand error 0.51 m vs 0.045 m for
/// the per-joint reading, 0.049 m for SISO).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum BlockWeight {
    /// R = ‖B̂₀,g‖² I per group g, ‖·‖ the Frobenius norm of the group's
    /// diagonal B̂₀ (= √Σ b̂⁰ⱼ²); for a single joint it is the SISO
    /// ε = b̂⁰². Halves the loop gain of a group of three similar joints
    /// relative to SISO. Was the default before the per-joint reading.
    GroupFrobeniusSquared,
    /// R = diag(b̂⁰ⱼ²): each joint weighted by its own gain, so (30) reduces
    /// row by row to the SISO law (24) with ε = b̂⁰² (the default).
    #[default]
    PerJointSquared,
    /// R = r I, r ≥ 0.
    Constant(f64),
}

/// Settings of [`BlockStc`].
#[derive(Debug, Clone)]
pub struct BlockStcConfig {
    /// Sample period T (s).
    pub period: f64,
    /// Joint groups (a partition of 0..n); the paper: `[[0, 1, 2], [3, 4, 5]]`.
    pub groups: Vec<Vec<usize>>,
    /// Forgetting factor μ.
    pub forgetting: f64,
    /// Initial diagonal of Â₂ (off-diagonals start at 0).
    pub initial_a2: f64,
    /// Initial b̂⁰ (times the joint's sign).
    pub initial_b0: f64,
    /// P(0) = this · I per output.
    pub initial_covariance: f64,
    /// Covariance guards.
    pub guards: Guards,
    /// Known sign of b⁰ per joint.
    pub b0_sign: Vec<f64>,
    /// Floor on |b̂⁰|.
    pub b0_floor: Option<GainFloor>,
    /// R of (29).
    pub weight: BlockWeight,
    /// c of the velocity reference.
    pub position_gain: f64,
    /// Velocity reference reading.
    pub velocity_reference: VelocityReference,
    /// |u| ≤ this (V).
    pub voltage_limit: f64,
    /// Regress on the saturated / applied u.
    pub regress_on_applied: bool,
    /// What to do at 0/0.
    pub on_degenerate: DegeneratePolicy,
}

impl BlockStcConfig {
    /// The paper's two groups (joints 1–3, 4–6) with the guarded settings
    /// of [`SisoStcConfig::guarded`] and R = diag(b̂⁰ⱼ²)
    /// ([`BlockWeight::PerJointSquared`], the reading that reduces to the
    /// SISO law; see [`BlockWeight`]).
    pub fn guarded(period: f64) -> Self {
        BlockStcConfig {
            period,
            groups: vec![vec![0, 1, 2], vec![3, 4, 5]],
            forgetting: 0.95,
            initial_a2: 1.0,
            initial_b0: 0.05,
            initial_covariance: 1e4,
            guards: Guards::default(),
            b0_sign: vec![1.0; 6],
            b0_floor: Some(GainFloor { floor: 5e-3 }),
            weight: BlockWeight::default(),
            position_gain: 0.5,
            velocity_reference: VelocityReference::Nominal,
            voltage_limit: 40.0,
            regress_on_applied: true,
            on_degenerate: DegeneratePolicy::ZeroCommand,
        }
    }

    /// The paper's literal start for the block case: Â₂(0) = I, B̂ = 0,
    /// ĥ = 0, P(0) = 10⁴ I, μ = 0.95, no guards; 0/0 is an error. R as in
    /// [`BlockStcConfig::guarded`].
    pub fn paper_literal(period: f64) -> Self {
        BlockStcConfig {
            initial_b0: 0.0,
            guards: Guards::none(),
            b0_floor: None,
            regress_on_applied: false,
            on_degenerate: DegeneratePolicy::Error,
            ..BlockStcConfig::guarded(period)
        }
    }
}

/// Block MIMO Koivo–Guo STC (25)–(30): within a group of m joints,
/// v(k) = A₂ v(k−2) + B₀ u(k−1) + B₁ u(k−2) + h + e(k) with A₂ a full m×m
/// block and B₀, B₁ diagonal; no coupling between groups.
///
/// Identification: `armctl_estimation::StructuredRls` over the full
/// regressor φ(k−1) = [v(k−2); u(k−1); u(k−2); 1] (3n + 1 entries, (28));
/// output j regresses on its subset [v_group(k−2); uⱼ(k−1); uⱼ(k−2); 1]
/// (m + 3 entries): row j of Â₂, b̂⁰ⱼ, b̂¹ⱼ, ĥⱼ. The structural zeros of (25)
/// and of the diagonal B's stay exactly zero (never estimated): 6 free
/// parameters per output, 36 for the paper's 6 joints (27). Since B̂₀ and R
/// are diagonal, (30) u* = [B̂₀² + R]⁻¹ B̂₀ [v* − Â₂ v(k−1) − B̂₁ u(k−1) − ĥ]
/// is evaluated per row without a matrix inverse.
///
/// Generic over the per-output estimator `E`: the covariance form
/// [`DynRls`] by default, the UD form with
/// `BlockStc::<DynUdRls>::new_in_form`.
#[derive(Debug, Clone)]
pub struct BlockStc<E: RecursiveEstimator = DynRls> {
    cfg: BlockStcConfig,
    /// Group and position within the group, per joint.
    membership: Vec<(usize, usize)>,
    estimator: StructuredRls<E>,
    initial: StructuredRls<E>,
    history: Vec<History>,
    b0_prev: Vec<f64>,
    group_weight: Vec<f64>,
    regressor: Vec<f64>,
    samples: u64,
    degenerate: u64,
    info: ControllerInfo,
}

impl BlockStc {
    /// Builds from `config` with covariance-form estimators; the groups
    /// must partition 0..n.
    pub fn new(config: BlockStcConfig) -> Result<Self, ControlError> {
        Self::new_in_form(config)
    }
}

impl<F: CovarianceForm<Dyn>> BlockStc<Rls<Dyn, F, Single>> {
    /// Builds from `config` with each output's estimator in the form `F`
    /// (covariance or UD); the groups must partition 0..n.
    pub fn new_in_form(config: BlockStcConfig) -> Result<Self, ControlError> {
        let n: usize = config.groups.iter().map(Vec::len).sum();
        validate_common(
            n,
            config.period,
            &config.b0_sign,
            config.b0_floor,
            config.position_gain,
            config.voltage_limit,
        )?;
        if let BlockWeight::Constant(r) = config.weight {
            util::non_negative("weight", r)?;
        }
        for (name, v) in [
            ("initial_a2", config.initial_a2),
            ("initial_b0", config.initial_b0),
        ] {
            if !v.is_finite() {
                return Err(ControlError::InvalidParameter {
                    name: name.to_string(),
                    reason: "must be finite".to_string(),
                });
            }
        }
        let mut membership = vec![(usize::MAX, 0); n];
        for (g, group) in config.groups.iter().enumerate() {
            if group.is_empty() {
                return Err(ControlError::InvalidParameter {
                    name: format!("groups[{g}]"),
                    reason: "empty group".to_string(),
                });
            }
            for (pos, &j) in group.iter().enumerate() {
                if j >= n || membership[j].0 != usize::MAX {
                    return Err(ControlError::InvalidParameter {
                        name: format!("groups[{g}]"),
                        reason: format!(
                            "joint {j} out of range or in two groups (groups must partition 0..{n})"
                        ),
                    });
                }
                membership[j] = (g, pos);
            }
        }
        let mut outputs = Vec::with_capacity(n);
        for j in 0..n {
            let (g, pos) = membership[j];
            let group = &config.groups[g];
            let m = group.len();
            let mut theta = vec![0.0; m + 3];
            theta[pos] = config.initial_a2;
            theta[m] = config.initial_b0 * config.b0_sign[j];
            let mut est = Rls::<Dyn, F, Single>::from_slice(
                config.forgetting,
                &theta,
                config.initial_covariance,
                config.guards,
            )
            .map_err(estimation_error(f64::NAN, j))?;
            if let Some(f) = config.b0_floor {
                est.set_bound(m, floor_bound(config.b0_sign[j], f.floor))
                    .map_err(estimation_error(f64::NAN, j))?;
            }
            // Koivo–Guo (28) subset: v_group(k−2), uⱼ(k−1), uⱼ(k−2), 1.
            let mut selection: Vec<usize> = group.clone();
            selection.extend([n + j, 2 * n + j, 3 * n]);
            outputs.push((selection, est));
        }
        // the selections follow from groups checked above: an error here is
        // the estimator's (reported for group 0)
        let estimator = StructuredRls::new(3 * n + 1, outputs).map_err(estimation_error(f64::NAN, 0))?;
        let b0_prev = (0..n)
            .map(|j| {
                let m = config.groups[membership[j].0].len();
                estimator.output(j).map_or(0.0, |e| e.parameters()[m])
            })
            .collect();
        Ok(BlockStc {
            initial: estimator.clone(),
            estimator,
            history: vec![History::default(); n],
            b0_prev,
            group_weight: vec![0.0; config.groups.len()],
            regressor: vec![0.0; 3 * n + 1],
            samples: 0,
            degenerate: 0,
            membership,
            info: ControllerInfo::new(
                "koivo_guo_block",
                n,
                config.period,
                ReferenceKind::Joint,
                Actuation::Voltage,
            )?,
            cfg: config,
        })
    }
}

impl<E: RecursiveEstimator> BlockStc<E> {
    /// Row j of Â₂ (group-local columns), b̂⁰ⱼ, b̂¹ⱼ, ĥⱼ as one slice.
    pub fn estimate(&self, j: usize) -> Option<&[f64]> {
        self.estimator.output(j).map(|e| e.parameters())
    }

    /// The structured estimator: Θ̂ (3n+1 × n, structural zeros exact) via
    /// `MultiOutputEstimator::parameters`, per-output covariances and stats.
    pub fn estimator(&self) -> &StructuredRls<E> {
        &self.estimator
    }

    /// Samples where (30) was 0/0 and [`DegeneratePolicy::ZeroCommand`] applied.
    pub fn degenerate_steps(&self) -> u64 {
        self.degenerate
    }

    fn b0_index(&self, j: usize) -> usize {
        self.cfg.groups[self.membership[j].0].len()
    }
}

impl<E: RecursiveEstimator + Clone> Controller for BlockStc<E> {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {
        self.estimator.clone_from(&self.initial);
        self.history.iter_mut().for_each(|h| *h = History::default());
        for j in 0..self.info.dof() {
            self.b0_prev[j] = self.estimate(j).map_or(0.0, |p| p[self.b0_index(j)]);
        }
        self.samples = 0;
        self.degenerate = 0;
    }
    fn step(
        &mut self,
        m: &Measurement,
        reference: &Reference,
        command: &mut [f64],
    ) -> Result<(), ControlError> {
        util::zeroed_on_error(command, |command| {
            let (n, t, period) = (self.info.dof(), m.t, self.cfg.period);
            util::check_command(command, n)?;
            util::check_measurement(m, n)?;
            let r = joint_reference(reference, n)?;
            if self.samples == 0 {
                for j in 0..n {
                    self.history[j] = History {
                        v1: m.qd[j],
                        v2: m.qd[j],
                        u1: 0.0,
                        u2: 0.0,
                        y1: m.q[j],
                        yd1: r.q[j],
                    };
                }
            }
            // 1. Koivo–Guo (26)–(28): φ(k−1) = [v(k−2); u(k−1); u(k−2); 1], target v(k).
            if self.samples >= 2 {
                for j in 0..n {
                    let h = &self.history[j];
                    self.regressor[j] = h.v2;
                    self.regressor[n + j] = h.u1;
                    self.regressor[2 * n + j] = h.u2;
                }
                self.regressor[3 * n] = 1.0;
                self.estimator
                    .update(&self.regressor, m.qd.as_slice())
                    .map_err(estimation_error(t, 0))?;
            }
            // 2. R of (29) per group, from b̂⁰(k−1).
            for (g, group) in self.cfg.groups.iter().enumerate() {
                self.group_weight[g] = match self.cfg.weight {
                    BlockWeight::GroupFrobeniusSquared => {
                        group.iter().map(|&j| self.b0_prev[j] * self.b0_prev[j]).sum()
                    }
                    BlockWeight::PerJointSquared | BlockWeight::Constant(_) => 0.0,
                };
            }
            // 3. Law (30), row by row (B̂₀ and R diagonal).
            for j in 0..n {
                let (g, _) = self.membership[j];
                let group = &self.cfg.groups[g];
                let mg = group.len();
                // The estimator is built with one output per joint (`new`).
                let Some(est) = self.estimator.output(j) else {
                    return Err(ControlError::DimensionMismatch {
                        what: format!("block estimator outputs (none for joint {j})"),
                        expected: n,
                        got: j,
                    });
                };
                let theta = est.parameters();
                if theta.iter().any(|x| !x.is_finite()) {
                    return Err(ControlError::NonFiniteCommand { t, joint: j });
                }
                let h = self.history[j];
                let mut a2v = 0.0;
                for (c, &l) in group.iter().enumerate() {
                    a2v += theta[c] * self.history[l].v1;
                }
                let (b0, b1, hh) = (theta[mg], theta[mg + 1], theta[mg + 2]);
                let weight = match self.cfg.weight {
                    BlockWeight::GroupFrobeniusSquared => self.group_weight[g],
                    BlockWeight::PerJointSquared => self.b0_prev[j] * self.b0_prev[j],
                    BlockWeight::Constant(r) => r,
                };
                let vstar = velocity_reference(
                    self.cfg.velocity_reference,
                    self.cfg.position_gain,
                    period,
                    r,
                    j,
                    &h,
                );
                let innovation = vstar - a2v - b1 * h.u1 - hh;
                let u = resolve_law(
                    koivo_guo_law(b0, weight, innovation),
                    self.cfg.on_degenerate,
                    &mut self.degenerate,
                    t,
                    j,
                    "B̂₀² + R singular in Koivo–Guo (30)",
                )?;
                let limit = self.cfg.voltage_limit;
                command[j] = u.clamp(-limit, limit);
                self.b0_prev[j] = b0;
                // Stash u for the shift below (u1 must stay u(k−1) until all rows are done).
                self.history[j].u2 = if self.cfg.regress_on_applied {
                    command[j]
                } else {
                    u
                };
            }
            // 4. Shift histories (u2 holds the new u(k) from step 3).
            for j in 0..n {
                let h = self.history[j];
                self.history[j] = History {
                    v1: m.qd[j],
                    v2: h.v1,
                    u1: h.u2,
                    u2: h.u1,
                    y1: m.q[j],
                    yd1: r.q[j],
                };
            }
            self.samples += 1;
            util::check_finite_command(t, command)
        })
    }
    fn applied(&mut self, applied: &[f64]) {
        if !self.cfg.regress_on_applied {
            return;
        }
        for (h, &u) in self.history.iter_mut().zip(applied) {
            if u.is_finite() {
                h.u1 = u;
            }
        }
    }
    fn parameter_names(&self) -> Vec<String> {
        let mut names = Vec::new();
        for j in 0..self.info.dof() {
            let (g, _) = self.membership[j];
            for &l in &self.cfg.groups[g] {
                names.push(format!("joint{j}.a2[{l}]"));
            }
            for p in ["b0", "b1", "h"] {
                names.push(format!("joint{j}.{p}"));
            }
        }
        names
    }
    fn parameters(&self, out: &mut [f64]) {
        let mut i = 0;
        for e in (0..self.info.dof()).filter_map(|j| self.estimator.output(j)) {
            for &p in e.parameters() {
                if i < out.len() {
                    out[i] = p;
                }
                i += 1;
            }
        }
    }
}
