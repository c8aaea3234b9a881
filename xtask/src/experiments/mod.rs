//! The experiment registry: every experiment of both papers and the
//! baselines, with the paper's claim and the pass criterion derived from it.
//!
//! The criteria were written down before any result was seen; they are
//! restated in `docs/reproduce.md`. Changing one to make a result pass is
//! not allowed: change it only if it misreads the paper, and say so there
//! (the second pass, issue 11, changed those of `koivo_guo_repeat` and
//! `koivo_guo_payload`, which measured the wrong thing; see
//! `docs/reproduce.md`).

pub mod extras;
pub mod identify;
pub mod koivo_guo;
pub mod li_han;
pub mod li_han_puma;

use crate::model::{Ctx, Experiment, Kind, Outcome, Paper, RunFailure};

/// Which controller runs a task: the paper's, or a baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The paper's controller (STC for Koivo–Guo, Jᵀ law (14) for Li–Han).
    Paper,
    /// Independent joint PD servos on the IK-converted reference (Li–Han Fig. 1).
    JointPdIk,
    /// Computed torque (model-based inverse dynamics + PD on the IK reference).
    ComputedTorque,
}

impl Method {
    /// The id suffix of a baseline.
    pub fn suffix(self) -> &'static str {
        match self {
            Method::Paper => "",
            Method::JointPdIk => "_joint_pd_ik",
            Method::ComputedTorque => "_computed_torque",
        }
    }
}

/// Pass criterion shared by the Koivo–Guo tracking runs.
pub const KG_CONVERGENCE: &str = "for every joint, the RMS error over the second half of the run \
    (move + hold) is at most the RMS over the first half, and the final error is at most 10 σ of \
    the measurement noise (0.05 rad revolute, 0.5 in = 12.7 mm prismatic); the run does not diverge";

const LH_CURVE_CRITERION: &str = "max hand error after the first 1 s (start transient) ≤ 0.045 m \
    (the paper's ≈ 3 cm, +50 % because the paper gives neither the arm's masses nor β)";

const LH_PUMA_CRITERION: &str = "over two revolutions from rest, the max hand error after the settling time stated before the run (2 s) < 1 mm";

macro_rules! baseline {
    ($fn_name:ident, $task:path, $method:expr) => {
        fn $fn_name(ctx: &Ctx) -> Result<Outcome, RunFailure> {
            $task(ctx, $method)
        }
    };
}

macro_rules! paper_run {
    ($fn_name:ident, $task:path) => {
        fn $fn_name(ctx: &Ctx) -> Result<Outcome, RunFailure> {
            $task(ctx, Method::Paper)
        }
    };
}

paper_run!(kg_line, koivo_guo::line);
paper_run!(kg_circle, koivo_guo::circle);
baseline!(kg_line_pd, koivo_guo::line, Method::JointPdIk);
baseline!(kg_line_ct, koivo_guo::line, Method::ComputedTorque);
baseline!(kg_circle_pd, koivo_guo::circle, Method::JointPdIk);
baseline!(kg_circle_ct, koivo_guo::circle, Method::ComputedTorque);
paper_run!(lh_curve, li_han::curve_3dof);
baseline!(lh_curve_pd, li_han::curve_3dof, Method::JointPdIk);
baseline!(lh_curve_ct, li_han::curve_3dof, Method::ComputedTorque);
paper_run!(lh_lines, li_han::lines_3dof);
baseline!(lh_lines_pd, li_han::lines_3dof, Method::JointPdIk);
baseline!(lh_lines_ct, li_han::lines_3dof, Method::ComputedTorque);
paper_run!(lh_triangle, li_han::triangle_3dof);
baseline!(lh_triangle_pd, li_han::triangle_3dof, Method::JointPdIk);
baseline!(lh_triangle_ct, li_han::triangle_3dof, Method::ComputedTorque);
paper_run!(lh_moving, li_han::moving_target_3dof);
baseline!(lh_moving_pd, li_han::moving_target_3dof, Method::JointPdIk);
baseline!(lh_moving_ct, li_han::moving_target_3dof, Method::ComputedTorque);
paper_run!(lh_puma, li_han_puma::puma_curve17);
baseline!(lh_puma_pd, li_han_puma::puma_curve17, Method::JointPdIk);
baseline!(lh_puma_ct, li_han_puma::puma_curve17, Method::ComputedTorque);
paper_run!(lh_puma_fast, li_han_puma::puma_curve17_fast);
baseline!(lh_puma_fast_pd, li_han_puma::puma_curve17_fast, Method::JointPdIk);
baseline!(
    lh_puma_fast_ct,
    li_han_puma::puma_curve17_fast,
    Method::ComputedTorque
);

const BASELINE_PD: &str = "Baseline (not a claim of the paper): independent joint PD servos on the \
    IK-converted reference, the conventional scheme of Li–Han Fig. 1, judged by the task's criterion.";
const BASELINE_CT: &str = "Baseline (not a claim of the paper): computed torque (the model-based \
    scheme: inverse dynamics of the nominal model + PD on the IK-converted reference), judged by \
    the task's criterion.";

/// Every experiment, in report order.
pub fn registry() -> Vec<Experiment> {
    use Kind::{Baseline, Claim, Extra};
    use Paper::{KoivoGuo, LiHan};
    let e = |id, paper, kind, title, claim, criterion, run| Experiment {
        id,
        paper,
        kind,
        title,
        claim,
        criterion,
        run,
    };
    vec![
        // ---------------------------------------------------------------- Koivo–Guo
        e(
            "koivo_guo_line",
            KoivoGuo,
            Claim,
            "SISO self-tuning control, straight-line hand path (Trajectory 1, Fig. 3)",
            "With one STC per joint (eqs. 22–24) the response oscillates at first, then settles onto the nominal trajectory.",
            KG_CONVERGENCE,
            kg_line,
        ),
        e(
            "koivo_guo_circle",
            KoivoGuo,
            Claim,
            "SISO self-tuning control, circular hand path (Trajectory 2)",
            "With one STC per joint (eqs. 22–24) the response oscillates at first, then settles onto the nominal trajectory.",
            KG_CONVERGENCE,
            kg_circle,
        ),
        e(
            "koivo_guo_line_literal",
            KoivoGuo,
            Claim,
            "SISO STC with the paper's exact settings, straight line",
            "The paper's settings as printed (θ̂(0) = [1, 0, 0, 0], P(0) = 10⁴ I, ε = b̂⁰(k−1)², μ = 0.95, no floor on b̂⁰, no covariance guard, computed u in the regressor) give the Fig. 3 response.",
            "readings A (0/0 is an error) and B (0 V at 0/0) of the printed settings each meet the koivo_guo_line criterion; reading C (only b̂⁰(0) ≠ 0) is reported, not judged (it is not the printed setting)",
            koivo_guo::line_literal,
        ),
        e(
            "koivo_guo_repeat",
            KoivoGuo,
            Claim,
            "Estimator memory over a repeated move: start-up transient with and without the carried-over estimates",
            "The system memorises the parameter values along a trajectory by on-line tuning, which suits repeated work (the paper runs no repeat: the experiment is ours). The effect is in the start-up of a pass: starting from the previous pass's estimates should give a smaller transient than starting from θ̂(0).",
            "the RMS error (revolute joints) over the first 0.1 s of a pass, averaged over passes 2–5, is below that of the twin run whose estimator is reset to θ̂(0), P(0) at every pass; and every pass after the first, with memory, is at or below pass 1",
            koivo_guo::repeat,
        ),
        e(
            "koivo_guo_payload",
            KoivoGuo,
            Claim,
            "Payload 0–4 lb, straight line",
            "Payloads from 0 to 4 lb give similar responses.",
            "for every joint, the RMS error over the move (the transient) of the worst payload is at most 1.5 × that of the best",
            koivo_guo::payload,
        ),
        e(
            "koivo_guo_mimo_line",
            KoivoGuo,
            Claim,
            "Block MIMO self-tuning control, straight line (Case 2, eqs. 25–30)",
            "The block MIMO STC (two groups of 3 joints, full 3×3 A₂ blocks, law (30)) controls the arm; the paper omits the numbers.",
            KG_CONVERGENCE,
            koivo_guo::mimo_line,
        ),
        e(
            "koivo_guo_mimo_circle",
            KoivoGuo,
            Claim,
            "Block MIMO self-tuning control, circle (Case 2, eqs. 25–30)",
            "The block MIMO STC (two groups of 3 joints, full 3×3 A₂ blocks, law (30)) controls the arm; the paper omits the numbers.",
            KG_CONVERGENCE,
            koivo_guo::mimo_circle,
        ),
        e(
            "koivo_guo_period_sweep",
            KoivoGuo,
            Claim,
            "Sample period T ∈ {5, 10, 16} ms judged, 25 and 33 ms reported, straight line",
            "Sampling at 60 Hz or faster (T ≤ 16 ms) gives smooth control.",
            "at each of T = 5, 10 and 16 ms the line run meets the koivo_guo_line criterion (25 and 33 ms, slower than 60 Hz, are reported, not judged)",
            koivo_guo::period_sweep,
        ),
        e("koivo_guo_line_joint_pd_ik", KoivoGuo, Baseline, "Baseline: joint PD on the straight line", BASELINE_PD, KG_CONVERGENCE, kg_line_pd),
        e("koivo_guo_line_computed_torque", KoivoGuo, Baseline, "Baseline: computed torque on the straight line", BASELINE_CT, KG_CONVERGENCE, kg_line_ct),
        e("koivo_guo_circle_joint_pd_ik", KoivoGuo, Baseline, "Baseline: joint PD on the circle", BASELINE_PD, KG_CONVERGENCE, kg_circle_pd),
        e("koivo_guo_circle_computed_torque", KoivoGuo, Baseline, "Baseline: computed torque on the circle", BASELINE_CT, KG_CONVERGENCE, kg_circle_ct),
        // ---------------------------------------------------------------- Li–Han
        e(
            "li_han_3dof_curve",
            LiHan,
            Claim,
            "3-DOF arm, smooth space curve at 20 cm/s, constant gain (Fig. 3)",
            "The transpose-Jacobian law (14) tracks a smooth space curve at a hand speed of 20 cm/s with a maximum error of about 3 cm.",
            LH_CURVE_CRITERION,
            lh_curve,
        ),
        e(
            "li_han_3dof_speed_sweep",
            LiHan,
            Claim,
            "3-DOF arm, the curve at several hand speeds, constant and nonlinear gain",
            "The tracking error grows with the hand speed.",
            "with the constant gain, the max hand error after the start transient increases strictly with speed over 0.1, 0.2, 0.3, 0.4 m/s (the nonlinear gain (18) is reported beside it, not judged)",
            li_han::speed_sweep_3dof,
        ),
        e(
            "li_han_3dof_lines",
            LiHan,
            Claim,
            "3-DOF arm, three straight lines approaching the singular origin from top to bottom (Fig. 4)",
            "On three lines at the same speed, each closer to the singular origin and the last through it, the closer to the singularity, the larger the error, but the tracking trend is unchanged.",
            "the max hand error on the line through the origin exceeds that on the farthest line, and tracking continues: the hand error at the end of the last line's move is ≤ 0.03 m (the paper's error scale)",
            lh_lines,
        ),
        e(
            "li_han_3dof_triangle",
            LiHan,
            Claim,
            "3-DOF arm, the hard triangle (Fig. 5)",
            "On the triangle (0.5,0,0) → (0,0.5,0) → (0,0,0.5) → back, segments 1 and 2 track well and segment 3 fails; one singular value of J drops to zero on segment 3.",
            "max hand error on segment 3 > 2 × the larger of segments 1 and 2, and the smallest singular value of the 3×3 position Jacobian on segment 3 is ≤ 5 % of its value at the start of segment 1",
            lh_triangle,
        ),
        e(
            "li_han_3dof_moving_target",
            LiHan,
            Extra,
            "Extra: 3-DOF arm catching a moving target from rest",
            "Not a claim of the paper: its Fig. 6 (\"tracking a moving target from rest\") is the PUMA 560 on curve (17) (docs/papers.md, \"The simulations\"). Ours: starting at rest, the 3-DOF hand catches up with a target moving in a straight line and tracks it.",
            "the hand comes within 1 cm of the target and stays within 1 cm until the end of the run",
            lh_moving,
        ),
        e(
            "li_han_puma_curve17",
            LiHan,
            Claim,
            "PUMA 560, curve (17), nonlinear gain (18) (Fig. 6, tracking a moving target from rest)",
            "With the nonlinear gain (18) the PUMA 560 tracks curve (17), from rest, with an absolute error below 1 mm (\"the results are satisfactory, see Fig. 6\").",
            LH_PUMA_CRITERION,
            lh_puma,
        ),
        e(
            "li_han_puma_curve17_fast",
            LiHan,
            Claim,
            "PUMA 560, curve (17) time-scaled to 0.5 m/s peak, nonlinear gain (18) (Fig. 6)",
            "The text states a hand speed of 0.5 m/s with an error below 1 mm (curve (17) as written peaks near 0.18 m/s; this run is time-scaled to 0.5 m/s).",
            LH_PUMA_CRITERION,
            lh_puma_fast,
        ),
        e(
            "li_han_puma_curve17_constant_gain",
            LiHan,
            Claim,
            "PUMA 560, curve (17), constant gain β = 300 N/m",
            "A constant gain makes the restoring force vanish as ΔX → 0 and limits accuracy; the nonlinear gain (18) is what buys the < 1 mm.",
            "the max hand error after settling with the constant gain is larger than with the gain (18) on the same run (both run here)",
            li_han_puma::puma_curve17_constant_gain,
        ),
        e(
            "li_han_puma_curve17_fast_constant_gain",
            LiHan,
            Claim,
            "PUMA 560, curve (17) at 0.5 m/s, constant gain β = 300 N/m",
            "A constant gain makes the restoring force vanish as ΔX → 0 and limits accuracy; the nonlinear gain (18) is what buys the < 1 mm.",
            "the max hand error after settling with the constant gain is larger than with the gain (18) on the same run (both run here)",
            li_han_puma::puma_curve17_fast_constant_gain,
        ),
        e("li_han_3dof_curve_joint_pd_ik", LiHan, Baseline, "Baseline: joint PD, 3-DOF curve", BASELINE_PD, LH_CURVE_CRITERION, lh_curve_pd),
        e("li_han_3dof_curve_computed_torque", LiHan, Baseline, "Baseline: computed torque, 3-DOF curve", BASELINE_CT, LH_CURVE_CRITERION, lh_curve_ct),
        e(
            "li_han_3dof_lines_joint_pd_ik",
            LiHan,
            Baseline,
            "Baseline: joint PD, 3-DOF lines",
            BASELINE_PD,
            "as li_han_3dof_lines",
            lh_lines_pd,
        ),
        e(
            "li_han_3dof_lines_computed_torque",
            LiHan,
            Baseline,
            "Baseline: computed torque, 3-DOF lines",
            BASELINE_CT,
            "as li_han_3dof_lines",
            lh_lines_ct,
        ),
        e(
            "li_han_3dof_triangle_joint_pd_ik",
            LiHan,
            Baseline,
            "Baseline: joint PD, 3-DOF triangle",
            BASELINE_PD,
            "as li_han_3dof_triangle",
            lh_triangle_pd,
        ),
        e(
            "li_han_3dof_triangle_computed_torque",
            LiHan,
            Baseline,
            "Baseline: computed torque, 3-DOF triangle",
            BASELINE_CT,
            "as li_han_3dof_triangle",
            lh_triangle_ct,
        ),
        e(
            "li_han_3dof_moving_target_joint_pd_ik",
            LiHan,
            Baseline,
            "Baseline: joint PD, 3-DOF moving target",
            BASELINE_PD,
            "as li_han_3dof_moving_target",
            lh_moving_pd,
        ),
        e(
            "li_han_3dof_moving_target_computed_torque",
            LiHan,
            Baseline,
            "Baseline: computed torque, 3-DOF moving target",
            BASELINE_CT,
            "as li_han_3dof_moving_target",
            lh_moving_ct,
        ),
        e("li_han_puma_curve17_joint_pd_ik", LiHan, Baseline, "Baseline: joint PD, PUMA curve (17)", BASELINE_PD, LH_PUMA_CRITERION, lh_puma_pd),
        e(
            "li_han_puma_curve17_computed_torque",
            LiHan,
            Baseline,
            "Baseline: computed torque, PUMA curve (17)",
            BASELINE_CT,
            LH_PUMA_CRITERION,
            lh_puma_ct,
        ),
        e(
            "li_han_puma_curve17_fast_joint_pd_ik",
            LiHan,
            Baseline,
            "Baseline: joint PD, PUMA curve (17) at 0.5 m/s",
            BASELINE_PD,
            LH_PUMA_CRITERION,
            lh_puma_fast_pd,
        ),
        e(
            "li_han_puma_curve17_fast_computed_torque",
            LiHan,
            Baseline,
            "Baseline: computed torque, PUMA curve (17) at 0.5 m/s",
            BASELINE_CT,
            LH_PUMA_CRITERION,
            lh_puma_fast_ct,
        ),
        // ---------------------------------------------------------------- extras (issue 13)
        e(
            "slotine_li_puma560",
            Paper::Extra,
            Extra,
            "Extra: Slotine–Li adaptive control of the PUMA 560 from a +50 % mass model",
            "Issue 13 (not a paper claim): the Slotine–Li adaptive controller, started from a model with every mass and inertia +50 %, tracks after adaptation at least three times better than the same controller with adaptation off, and its estimate converges in the excited directions.",
            extras::SLOTINE_LI_CRITERION,
            extras::slotine_li_puma560,
        ),
        e(
            "identify_puma560",
            Paper::Extra,
            Extra,
            "Extra: simulated identification of the PUMA 560 (rigid body, armature, viscous friction)",
            "Issue 13 (not a paper claim): from measured positions and noisy drive torques of a simulated, optimised excitation, the base parameters are recovered within their stated σ, the estimate predicts the torques of a fresh trajectory to the noise floor, and the physically consistent estimate is PSD on every body.",
            identify::CRITERION,
            identify::identify_puma560,
        ),
        e(
            "identify_ur5",
            Paper::Extra,
            Extra,
            "Extra: simulated identification of the UR5 (rigid body)",
            "Issue 13 (not a paper claim): as identify_puma560, for the UR5.",
            identify::CRITERION,
            identify::identify_ur5,
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::registry;

    #[test]
    fn ids_are_unique_and_cover_the_issue() {
        let reg = registry();
        let mut ids: Vec<&str> = reg.iter().map(|e| e.id).collect();
        ids.sort_unstable();
        let n = ids.len();
        ids.dedup();
        assert_eq!(ids.len(), n, "duplicate ids");
        for required in [
            "koivo_guo_line",
            "koivo_guo_circle",
            "koivo_guo_line_literal",
            "koivo_guo_repeat",
            "koivo_guo_payload",
            "koivo_guo_mimo_line",
            "koivo_guo_mimo_circle",
            "koivo_guo_period_sweep",
            "li_han_3dof_curve",
            "li_han_3dof_speed_sweep",
            "li_han_3dof_lines",
            "li_han_3dof_triangle",
            "li_han_3dof_moving_target",
            "li_han_puma_curve17",
            "li_han_puma_curve17_fast",
            "li_han_puma_curve17_constant_gain",
            "li_han_puma_curve17_fast_constant_gain",
        ] {
            assert!(ids.contains(&required), "{required}");
            let is_baselined = !required.contains("literal")
                && !required.contains("repeat")
                && !required.contains("payload")
                && !required.contains("mimo")
                && !required.contains("sweep")
                && !required.contains("constant_gain");
            if is_baselined {
                for suffix in ["_joint_pd_ik", "_computed_torque"] {
                    let b = format!("{required}{suffix}");
                    assert!(ids.contains(&b.as_str()), "{b}");
                }
            }
        }
    }
}
