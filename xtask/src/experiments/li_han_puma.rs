//! Li–Han on the PUMA 560: curve (17) as written and time-scaled to
//! 0.5 m/s, two revolutions from rest, the nonlinear gain (18) against a
//! constant gain, the baselines on the same task, and the sweeps that show
//! what the < 1 mm claim needs (K_d scale, controller period, settling
//! window, the reflected rotor inertia).

use super::li_han::{
    damping_figure, hand_figures, method_name, notes, quick, rule_damping, scaled_damping, setup, stopped,
    DAMPING_SCALES, QUICK_DURATION_S,
};
use super::Method;
use crate::figures;
use crate::gains::{BETA18_AT_ZERO, PUMA_SETTLING_S};
use crate::model::{Ctx, Outcome, RunFailure};
use crate::scenarios::{self, float, floats, Override, Run};
use armctl_scenario::figures as plots;
use armctl_sim::Layout;

/// The claim: absolute error below 1 mm (m).
pub const CLAIM_M: f64 = 1e-3;
/// The short controller period (and plant step) of the period sweep (s).
pub const SHORT_PERIOD_S: f64 = 0.0005;
/// Settling windows of the settling sweep (s), each with the rule's K_d for it.
pub const SETTLING_SWEEP_S: [f64; 3] = [2.0, 5.0, 10.0];

fn puma_file(m: Method, constant_gain: bool) -> &'static str {
    match (m, constant_gain) {
        (Method::Paper, false) => "puma_curve17.toml",
        (Method::Paper, true) => "puma_curve17_constant.toml",
        (Method::JointPdIk, _) => "puma_joint_pd.toml",
        (Method::ComputedTorque, _) => "puma_computed_torque.toml",
    }
}

fn speed(fast: bool, mut ov: Vec<Override>) -> Vec<Override> {
    if fast {
        ov.push(float("reference.peak_speed_m_s", 0.5));
    }
    ov
}

fn puma_run(ctx: &Ctx, file: &str, fast: bool, extra: Vec<Override>) -> Result<Run, RunFailure> {
    scenarios::run(ctx, file, &quick(ctx, speed(fast, extra)))
}

/// Max hand error after `t_s` (−1 for a run that stopped).
fn error_after(run: &Run, t_s: f64) -> f64 {
    if run.ok() {
        run.log.metrics_window(t_s, f64::INFINITY).max_hand_error_m
    } else {
        -1.0
    }
}

fn puma_metrics(out: &mut Outcome, run: &Run, prefix: &str) -> f64 {
    let after = run.log.metrics_window(PUMA_SETTLING_S, f64::INFINITY);
    out.number(&format!("{prefix}max_hand_error_m"), after.max_hand_error_m);
    out.number(
        &format!("{prefix}rms_hand_error_after_settling_m"),
        after.rms_hand_error_m,
    );
    out.number(
        &format!("{prefix}max_hand_error_whole_run_m"),
        run.summary.all.max_hand_error_m,
    );
    out.number(
        &format!("{prefix}rms_hand_error_whole_run_m"),
        run.summary.all.rms_hand_error_m,
    );
    after.max_hand_error_m
}

fn peak_reference_speed(run: &Run) -> f64 {
    let l = run.log.layout;
    let rows: Vec<&[f64]> = run.log.rows().collect();
    rows.windows(2)
        .map(|w| {
            let dt = w[1][Layout::T] - w[0][Layout::T];
            let d: f64 = (0..3)
                .map(|c| (w[1][l.tipref() + c] - w[0][l.tipref() + c]).powi(2))
                .sum();
            if dt > 0.0 {
                d.sqrt() / dt
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

/// The hand error against time on a log axis with the 1 mm claim and the
/// settling cut drawn in.
fn error_figure(what: &str, run: &Run) -> armctl_plot::Figure {
    let mut fig = plots::hand_errors(
        &format!("{what}: hand error"),
        &[(what.to_string(), &run.log)],
        true,
    );
    let t = plots::times(&run.log);
    let t_end = t.last().copied().unwrap_or(1.0);
    let e = plots::hand_error(&run.log);
    let peak = e.iter().copied().fold(CLAIM_M, f64::max);
    let floor = (peak * 1e-4).max(1e-12);
    if let Some(p) = fig.panels.first_mut() {
        p.series.push(
            armctl_plot::Series::new("1 mm (the claim)", vec![0.0, t_end], vec![CLAIM_M, CLAIM_M]).dashed(),
        );
        p.series.push(
            armctl_plot::Series::new(
                format!("settling cut ({PUMA_SETTLING_S} s)"),
                vec![PUMA_SETTLING_S, PUMA_SETTLING_S],
                vec![floor, peak],
            )
            .dashed(),
        );
    }
    fig
}

fn puma(ctx: &Ctx, m: Method, fast: bool) -> Result<Outcome, RunFailure> {
    let run = puma_run(ctx, puma_file(m, false), fast, Vec::new())?;
    let what = if fast {
        "curve (17) at 0.5 m/s peak"
    } else {
        "curve (17)"
    };
    let mut out = Outcome {
        setup: setup(
            &run,
            m,
            &format!("PUMA 560 (rigid body, the paper's model), {what}, two revolutions from rest at the curve's start"),
        ),
        pass: true,
        ..Outcome::default()
    };
    out.number("settling_time_s", PUMA_SETTLING_S);
    let e = puma_metrics(&mut out, &run, "");
    out.number("peak_reference_speed_m_per_s", peak_reference_speed(&run));
    notes(&mut out, &run);
    stopped(&mut out, &run, what);
    if e >= CLAIM_M {
        out.fail(format!(
            "max hand error after {PUMA_SETTLING_S} s is {e:.3e} m, not below 1 mm"
        ));
    }
    let title = format!("{} — PUMA {what}", method_name(m));
    out.figures.push(figures::out(
        "hand_error",
        format!("{title}: hand position error ‖X − X_d‖ against time; dashed: the 1 mm claim and the {PUMA_SETTLING_S} s settling cut (the error is judged after it)"),
        error_figure(&title, &run),
    ));
    hand_figures(&mut out, &run, &title, true);
    // hand_figures added its own error plot; keep the marked one only.
    if let Some(i) = out.figures.iter().rposition(|f| f.stem == "hand_error") {
        if i > 0 {
            out.figures.remove(i);
        }
    }
    if m == Method::Paper {
        sweeps(ctx, &mut out, fast)?;
    }
    let id = format!(
        "li_han_puma_curve17{}{}",
        if fast { "_fast" } else { "" },
        m.suffix()
    );
    scenarios::write_log(ctx, &mut out, &id, &run.log)?;
    Ok(out)
}

/// The sweeps of the paper's run (supplementary, not judged): K_d scale at
/// the reproduction's T = 2.5 ms and at T = 0.5 ms, the settling window
/// with the rule's K_d for each, and the plant with reflected rotor inertia.
fn sweeps(ctx: &Ctx, out: &mut Outcome, fast: bool) -> Result<(), RunFailure> {
    let base = rule_damping("puma_curve17.toml")?;
    let starts = crate::gains::starts().map_err(RunFailure)?;
    let puma = armctl_dynamics::robots::puma560();
    let (_, zeta) = armctl_control::tuning::li_han_damping_balanced(
        &puma,
        &starts.puma,
        &[],
        BETA18_AT_ZERO,
        PUMA_SETTLING_S,
    )
    .map_err(|e| RunFailure(e.to_string()))?;
    let sprung: Vec<bool> = zeta.iter().map(|z| !z.is_nan()).collect();
    let short = [
        float("plant.dt_s", SHORT_PERIOD_S),
        float("controller.period_s", SHORT_PERIOD_S),
    ];
    let mut at_2_5 = Vec::new();
    let mut at_0_5 = Vec::new();
    for k in DAMPING_SCALES {
        let kd = vec![floats(
            "controller.joint_damping",
            &scaled_damping(&base, &sprung, k),
        )];
        let r = puma_run(ctx, "puma_curve17.toml", fast, kd.clone())?;
        scenarios::observe_sweep(out, &r);
        at_2_5.push(error_after(&r, PUMA_SETTLING_S));
        let mut ov = kd;
        ov.extend(short.iter().cloned());
        let r = puma_run(ctx, "puma_curve17.toml", fast, ov)?;
        scenarios::observe_sweep(out, &r);
        at_0_5.push(error_after(&r, PUMA_SETTLING_S));
    }
    out.list("damping_scales", DAMPING_SCALES.to_vec());
    out.list("max_hand_error_m_per_damping_scale", at_2_5.clone());
    out.list("max_hand_error_m_per_damping_scale_period_0_5ms", at_0_5.clone());
    if at_2_5.iter().chain(&at_0_5).any(|e| *e < 0.0) {
        out.note("A damping-sweep error of −1 marks a run that stopped (diverged).");
    }
    let best = |v: &[f64]| {
        v.iter()
            .copied()
            .filter(|e| *e > 0.0)
            .fold(f64::INFINITY, f64::min)
    };
    out.number("best_max_hand_error_m_over_damping", best(&at_2_5));
    out.number("best_max_hand_error_m_over_damping_period_0_5ms", best(&at_0_5));
    // Settling windows: the rule's K_d for each window, at T = 0.5 ms (at
    // 2.5 ms the lighter damping they give is below the sample-and-hold's
    // negative damping K T/2 on joint 3). Skipped in quick mode (the runs
    // are shorter than the windows).
    if !ctx.quick {
        let mut per_window = Vec::new();
        for ts in SETTLING_SWEEP_S {
            let (kd, _) =
                armctl_control::tuning::li_han_damping_balanced(&puma, &starts.puma, &[], BETA18_AT_ZERO, ts)
                    .map_err(|e| RunFailure(e.to_string()))?;
            let kd: Vec<f64> = kd.into_iter().map(crate::gains::round3).collect();
            let mut ov = vec![floats("controller.joint_damping", &kd)];
            ov.extend(short.iter().cloned());
            let r = puma_run(ctx, "puma_curve17.toml", fast, ov)?;
            scenarios::observe_sweep(out, &r);
            per_window.push(error_after(&r, ts));
        }
        out.list("settling_times_s", SETTLING_SWEEP_S.to_vec());
        out.list("max_hand_error_m_per_settling_time", per_window);
    } else {
        out.note(format!(
            "Quick mode: the settling-window sweep is skipped (runs cut to {QUICK_DURATION_S} s)."
        ));
    }
    // The plant with reflected rotor inertia, K_d by the rule on its M_ii.
    let rotor = puma_run(ctx, "puma_curve17_rotor.toml", fast, Vec::new())?;
    notes(out, &rotor);
    stopped(out, &rotor, "rotor-inertia reading");
    puma_metrics(out, &rotor, "rotor_inertia_");
    out.figures.push(figures::out(
        "error_vs_damping",
        format!(
            "PUMA {}: max hand error after {PUMA_SETTLING_S} s against the K_d scale (1 = the balanced-damping rule), at the reproduction's T = 2.5 ms and at T = 0.5 ms; dashed: the 1 mm claim. Below scale ≈ 0.7 at 2.5 ms the loop is unstable: the sample-and-hold adds a negative damping ≈ K T/2 (joint 3: 857 N m/rad × 1.25 ms ≈ 1.07 N m s/rad against the rule's 1.03).",
            if fast { "curve (17) at 0.5 m/s" } else { "curve (17)" }
        ),
        damping_figure(
            "PUMA curve (17): error against K_d",
            CLAIM_M,
            vec![
                ("T = 2.5 ms".into(), at_2_5),
                ("T = 0.5 ms".into(), at_0_5),
            ],
        ),
    ));
    Ok(())
}

/// `li_han_puma_curve17` and its baselines.
pub fn puma_curve17(ctx: &Ctx, m: Method) -> Result<Outcome, RunFailure> {
    puma(ctx, m, false)
}

/// `li_han_puma_curve17_fast` and its baselines.
pub fn puma_curve17_fast(ctx: &Ctx, m: Method) -> Result<Outcome, RunFailure> {
    puma(ctx, m, true)
}

fn puma_constant(ctx: &Ctx, fast: bool) -> Result<Outcome, RunFailure> {
    let constant = puma_run(ctx, puma_file(Method::Paper, true), fast, Vec::new())?;
    let nonlinear = puma_run(ctx, puma_file(Method::Paper, false), fast, Vec::new())?;
    let what = if fast {
        "curve (17) at 0.5 m/s peak"
    } else {
        "curve (17)"
    };
    let mut out = Outcome {
        setup: format!(
            "{} (constant β = 300 N/m, the base gain of (18)) against {} (gain (18)): PUMA 560 (rigid body), {what}, two revolutions; each with the balanced-damping K_d of its own gain.",
            constant.describe(),
            nonlinear.describe()
        ),
        pass: true,
        ..Outcome::default()
    };
    out.number("settling_time_s", PUMA_SETTLING_S);
    out.number("beta_n_per_m", 300.0);
    let ec = puma_metrics(&mut out, &constant, "");
    let en = puma_metrics(&mut out, &nonlinear, "gain18_");
    out.number("error_ratio_constant_over_gain18", ec / en.max(f64::MIN_POSITIVE));
    notes(&mut out, &constant);
    notes(&mut out, &nonlinear);
    stopped(&mut out, &constant, "constant gain");
    stopped(&mut out, &nonlinear, "gain (18)");
    if ec <= en {
        out.fail(format!(
            "constant gain error {ec:.3e} m is not above the gain-(18) error {en:.3e} m"
        ));
    }
    out.figures.push(figures::out(
        "hand_error",
        format!(
            "PUMA 560, {what}: hand error with a constant gain β = 300 N/m and with the nonlinear gain (18)"
        ),
        plots::hand_errors(
            &format!("PUMA {what}: constant gain against (18)"),
            &[
                ("constant β = 300 N/m".into(), &constant.log),
                ("gain (18)".into(), &nonlinear.log),
            ],
            true,
        ),
    ));
    let id = format!(
        "li_han_puma_curve17{}_constant_gain",
        if fast { "_fast" } else { "" }
    );
    scenarios::write_log(ctx, &mut out, &id, &constant.log)?;
    Ok(out)
}

/// `li_han_puma_curve17_constant_gain`.
pub fn puma_curve17_constant_gain(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    puma_constant(ctx, false)
}

/// `li_han_puma_curve17_fast_constant_gain`.
pub fn puma_curve17_fast_constant_gain(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    puma_constant(ctx, true)
}
