//! Li–Han experiments: the transpose-Jacobian law (14) with constant and
//! nonlinear (18) gain on the 3-DOF arm and the PUMA 560, and the baselines
//! on the same tasks.

use super::Method;
use crate::figures;
use crate::model::{Ctx, Outcome, RunFailure};
use crate::scenarios::{self, float, floats, integer, string, Override, Run};
use armctl_scenario::figures as plots;
use armctl_sim::log::Layout;

/// Start transient excluded from the 3-DOF curve's max error (s).
pub const CURVE_TRANSIENT_S: f64 = 1.0;
/// Settling time of the PUMA curve (17) runs (s); the issue allows ≤ 2 s.
pub const PUMA_SETTLING_S: f64 = 2.0;
/// Durations in quick mode (s): long runs are cut to this.
const QUICK_DURATION_S: f64 = 3.0;

fn method_name(m: Method) -> &'static str {
    match m {
        Method::Paper => "Li–Han law (14)",
        Method::JointPdIk => "joint PD (IK reference)",
        Method::ComputedTorque => "computed torque (IK reference)",
    }
}

/// 3-DOF scenario of a method; `reference` overrides select the task.
fn lh3_file(paper_file: &'static str, m: Method) -> &'static str {
    match m {
        Method::Paper => paper_file,
        Method::JointPdIk => "lh3_joint_pd.toml",
        Method::ComputedTorque => "lh3_computed_torque.toml",
    }
}

fn quick(ctx: &Ctx, mut ov: Vec<Override>) -> Vec<Override> {
    if ctx.quick {
        ov.push(float("sim.duration_s", QUICK_DURATION_S));
    }
    ov
}

fn notes(out: &mut Outcome, run: &Run) {
    for w in &run.summary.warnings {
        out.note(format!("Simulator warning ({}): {w}", run.file));
    }
    if let Some(e) = run.error() {
        out.note(format!(
            "Run {} stopped at t = {:.3} s after {} samples: {e}",
            run.describe(),
            run.summary.simulated_s,
            run.summary.samples
        ));
    }
}

fn stopped(out: &mut Outcome, run: &Run, what: &str) {
    if let Some(e) = run.error() {
        out.fail(format!("{what}: the run stopped: {e}"));
    }
}

fn setup(run: &Run, m: Method, robot: &str) -> String {
    format!(
        "{}: {robot}, {} ({} samples, T = {} ms, plant step {} ms).",
        run.describe(),
        method_name(m),
        run.summary.samples,
        run.summary.period_s * 1e3,
        run.summary.dt_s * 1e3
    )
}

fn hand_figures(out: &mut Outcome, run: &Run, what: &str, log_y: bool) {
    if run.log.len() < 2 {
        return;
    }
    out.figures.push(figures::out(
        "hand_error",
        format!("{what}: hand position error ‖X − X_d‖ against time"),
        plots::hand_errors(
            &format!("{what}: hand error"),
            &[(what.to_string(), &run.log)],
            log_y,
        ),
    ));
    out.figures.push(figures::out(
        "hand_path",
        format!("{what}: hand position x, y, z against the reference"),
        plots::hand_path(&format!("{what}: hand path"), &run.log),
    ));
}

// ------------------------------------------------------------------ 3-DOF curve

fn curve_run(ctx: &Ctx, file: &str, speed: Option<f64>) -> Result<Run, RunFailure> {
    let mut ov = vec![string("reference.kind", "li_han_smooth_curve")];
    if let Some(v) = speed {
        ov.push(float("reference.speed_m_s", v));
    }
    scenarios::run(ctx, file, &quick(ctx, ov))
}

/// `li_han_3dof_curve` and its baselines.
pub fn curve_3dof(ctx: &Ctx, m: Method) -> Result<Outcome, RunFailure> {
    let run = curve_run(ctx, lh3_file("lh3_curve.toml", m), Some(0.2))?;
    let mut out = Outcome {
        setup: setup(&run, m, "Li–Han 3-DOF arm, smooth curve at 0.2 m/s"),
        pass: true,
        ..Outcome::default()
    };
    let after = run.log.metrics_window(CURVE_TRANSIENT_S, f64::INFINITY);
    out.number("transient_s", CURVE_TRANSIENT_S);
    out.number("max_hand_error_m", after.max_hand_error_m);
    out.number("rms_hand_error_m", after.rms_hand_error_m);
    out.number("max_hand_error_whole_run_m", run.summary.all.max_hand_error_m);
    if m == Method::Paper {
        out.number("beta_n_per_m", 300.0);
    }
    notes(&mut out, &run);
    stopped(&mut out, &run, "curve");
    if after.max_hand_error_m > 0.045 {
        out.fail(format!(
            "max hand error after {CURVE_TRANSIENT_S} s is {:.4} m > 0.045 m",
            after.max_hand_error_m
        ));
    }
    hand_figures(
        &mut out,
        &run,
        &format!("{} — 3-DOF curve", method_name(m)),
        false,
    );
    scenarios::write_log(
        ctx,
        &mut out,
        &format!("li_han_3dof_curve{}", m.suffix()),
        &run.log,
    )?;
    Ok(out)
}

/// `li_han_3dof_speed_sweep`: constant gain and gain (18) at 0.1–0.4 m/s.
pub fn speed_sweep_3dof(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    let speeds = [0.1, 0.2, 0.3, 0.4];
    let mut out = Outcome {
        setup: "`xtask/scenarios/lh3_curve.toml` (constant β = 300 N/m) and `lh3_curve_gain18.toml` (gain (18)) with `reference.speed_m_s` = 0.1, 0.2, 0.3, 0.4; max hand error after the first 1 s.".into(),
        pass: true,
        ..Outcome::default()
    };
    let mut constant = Vec::new();
    let mut gain18 = Vec::new();
    for v in speeds {
        for (file, into) in [
            ("lh3_curve.toml", &mut constant),
            ("lh3_curve_gain18.toml", &mut gain18),
        ] {
            let run = curve_run(ctx, file, Some(v))?;
            notes(&mut out, &run);
            stopped(&mut out, &run, &format!("{file} at {v} m/s"));
            into.push(
                run.log
                    .metrics_window(CURVE_TRANSIENT_S, f64::INFINITY)
                    .max_hand_error_m,
            );
        }
    }
    out.list("speeds_m_per_s", speeds.to_vec());
    out.list("max_hand_error_m_per_speed", constant.clone());
    out.list("max_hand_error_m_per_speed_gain18", gain18.clone());
    for k in 1..constant.len() {
        if constant[k] <= constant[k - 1] {
            out.fail(format!(
                "constant gain: error at {} m/s ({:.4} m) is not above that at {} m/s ({:.4} m)",
                speeds[k],
                constant[k],
                speeds[k - 1],
                constant[k - 1]
            ));
        }
    }
    out.figures.push(figures::out(
        "error_vs_speed",
        "Max hand error after the start transient against hand speed: constant gain β = 300 N/m and the nonlinear gain (18)",
        figures::xy(
            "3-DOF curve: error against speed",
            "hand speed (m/s)",
            "max hand error (m)",
            vec![
                ("constant β = 300 N/m".into(), speeds.to_vec(), constant),
                ("gain (18)".into(), speeds.to_vec(), gain18),
            ],
        ),
    ));
    Ok(out)
}

// ------------------------------------------------------------------ 3-DOF lines

/// `li_han_3dof_lines` and its baselines.
pub fn lines_3dof(ctx: &Ctx, m: Method) -> Result<Outcome, RunFailure> {
    let file = lh3_file("lh3_lines.toml", m);
    let mut runs = Vec::new();
    for i in 0..3 {
        let ov = vec![
            string("reference.kind", "li_han_line"),
            integer("reference.index", i),
        ];
        runs.push(scenarios::run(ctx, file, &quick(ctx, ov))?);
    }
    let mut out = Outcome {
        setup: format!(
            "{} with `reference.index` = 0, 1, 2 (lines at x = 0.2, 0.1, 0 m; the last through the singular origin): Li–Han 3-DOF arm, {}.",
            runs[0].describe(),
            method_name(m)
        ),
        pass: true,
        ..Outcome::default()
    };
    let max_err: Vec<f64> = runs.iter().map(|r| r.summary.all.max_hand_error_m).collect();
    let min_dist: Vec<f64> = runs
        .iter()
        .map(|r| {
            let l = r.log.layout;
            r.log
                .rows()
                .map(|row| (0..3).map(|c| row[l.tip() + c].powi(2)).sum::<f64>().sqrt())
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    out.list("max_hand_error_m_per_line", max_err.clone());
    out.list("min_distance_to_origin_m_per_line", min_dist);
    out.list(
        "final_hand_error_m_per_line",
        runs.iter().map(|r| r.summary.all.final_hand_error_m).collect(),
    );
    out.list(
        "min_singular_value_per_line",
        runs.iter()
            .map(|r| min_singular_value(r, f64::NEG_INFINITY, f64::INFINITY))
            .collect(),
    );
    for (i, r) in runs.iter().enumerate() {
        notes(&mut out, r);
        stopped(&mut out, r, &format!("line {}", i + 1));
    }
    if max_err[2] <= max_err[0] {
        out.fail(format!(
            "error on the line through the origin ({:.4} m) is not above the farthest line's ({:.4} m)",
            max_err[2], max_err[0]
        ));
    }
    let final3 = runs[2].summary.all.final_hand_error_m;
    if final3 > 0.03 {
        out.fail(format!(
            "hand error at the end of line 3 is {final3:.4} m > 0.03 m: tracking did not continue"
        ));
    }
    let what = format!("{} — 3 lines", method_name(m));
    let named: Vec<(String, &armctl_sim::Log)> = runs
        .iter()
        .enumerate()
        .map(|(i, r)| (format!("line {} (x = {} m)", i + 1, [0.2, 0.1, 0.0][i]), &r.log))
        .collect();
    out.figures.push(figures::out(
        "hand_error",
        format!("{what}: hand error on each line; line 3 passes through the singular origin"),
        plots::hand_errors(&format!("{what}: hand error"), &named, false),
    ));
    out.figures.push(figures::out(
        "line3_path",
        format!("{what}: line 3 (through the origin), hand x, y, z against the reference"),
        plots::hand_path(&format!("{what}: line 3"), &runs[2].log),
    ));
    for (i, r) in runs.iter().enumerate() {
        scenarios::write_log(
            ctx,
            &mut out,
            &format!("li_han_3dof_lines{}_line{}", m.suffix(), i + 1),
            &r.log,
        )?;
    }
    Ok(out)
}

// ------------------------------------------------------------------ 3-DOF triangle

/// Smallest singular value of the 3×n position Jacobian per logged sample.
fn singular_values(run: &Run) -> Vec<f64> {
    let model = armctl_dynamics::robots::li_han_3dof();
    let mut data = model.data();
    let l = run.log.layout;
    run.log
        .rows()
        .map(|r| {
            let q = &r[l.q()..l.q() + l.n];
            match armctl_dynamics::frame_position_jacobian(&model, &mut data, q, model.tip()) {
                Ok((_, j)) => {
                    let j = nalgebra::DMatrix::from_fn(3, j.ncols(), |a, b| j[(a, b)]);
                    j.singular_values().iter().cloned().fold(f64::INFINITY, f64::min)
                }
                Err(_) => f64::NAN,
            }
        })
        .collect()
}

fn min_singular_value(run: &Run, t0: f64, t1: f64) -> f64 {
    let t = plots::times(&run.log);
    singular_values(run)
        .into_iter()
        .zip(t)
        .filter(|(_, t)| *t >= t0 && *t <= t1)
        .map(|(s, _)| s)
        .fold(f64::INFINITY, f64::min)
}

/// `li_han_3dof_triangle` and its baselines.
pub fn triangle_3dof(ctx: &Ctx, m: Method) -> Result<Outcome, RunFailure> {
    let file = lh3_file("lh3_triangle.toml", m);
    let ov = vec![string("reference.kind", "li_han_triangle")];
    // The quick cut would drop segment 3; run the triangle whole (12 s).
    let run = match scenarios::run(ctx, file, &ov) {
        Ok(r) => r,
        // The IK-based baselines need a joint path before they can start; the
        // third vertex is on the shoulder singularity. That is a result about
        // the method (the paper's point against IK), not a broken setup.
        Err(RunFailure(msg)) if m != Method::Paper && msg.contains("IK conversion") => {
            let mut out = Outcome {
                setup: format!(
                    "`xtask/scenarios/{file}` with `reference.kind = \"li_han_triangle\"`: Li–Han 3-DOF arm, {}.",
                    method_name(m)
                ),
                pass: true,
                ..Outcome::default()
            };
            out.fail(format!(
                "the IK-converted reference does not exist, so the method cannot run this task: {msg}"
            ));
            out.note("No metrics: the simulation never starts, because inverse kinematics finds no joint path through the vertex (0, 0, 0.5) m on the base axis (a shoulder singularity). The transpose-Jacobian law needs no IK and runs through it.");
            return Ok(out);
        }
        Err(e) => return Err(e),
    };
    let mut out = Outcome {
        setup: setup(&run, m, "Li–Han 3-DOF arm, the hard triangle"),
        pass: true,
        ..Outcome::default()
    };
    let segments: Vec<&armctl_scenario::WindowMetrics> = run
        .summary
        .parts
        .iter()
        .filter(|p| p.label.starts_with("segment"))
        .collect();
    let err: Vec<f64> = segments.iter().map(|w| w.metrics.max_hand_error_m).collect();
    let sv: Vec<f64> = segments.iter().map(|w| w.min_singular_value).collect();
    let sv_all = singular_values(&run);
    let sv_start = sv_all.first().copied().unwrap_or(f64::NAN);
    out.list("max_hand_error_m_per_segment", err.clone());
    out.list("min_singular_value_per_segment", sv.clone());
    out.number("singular_value_at_start", sv_start);
    notes(&mut out, &run);
    stopped(&mut out, &run, "triangle");
    if err.len() != 3 {
        out.fail(format!("{} segment windows, expected 3", err.len()));
    } else {
        if err[2] <= 2.0 * err[0].max(err[1]) {
            out.fail(format!(
                "segment 3 error {:.4} m is not above 2 × max(segment 1, 2) = {:.4} m",
                err[2],
                2.0 * err[0].max(err[1])
            ));
        }
        if sv[2] > 0.05 * sv_start {
            out.fail(format!(
                "smallest singular value on segment 3 is {:.4}, above 5 % of its start value {:.4}",
                sv[2], sv_start
            ));
        }
    }
    let what = format!("{} — triangle", method_name(m));
    let t = plots::times(&run.log);
    if t.len() >= 2 {
        out.figures.push(figures::out(
            "singular_values",
            format!("{what}: smallest singular value of the 3×3 position Jacobian along the run (segments of ~4 s each)"),
            figures::xy(
                &format!("{what}: smallest singular value of J"),
                "time (s)",
                "σ_min (m)",
                vec![("σ_min(J)".into(), t, sv_all)],
            ),
        ));
    }
    hand_figures(&mut out, &run, &what, false);
    scenarios::write_log(
        ctx,
        &mut out,
        &format!("li_han_3dof_triangle{}", m.suffix()),
        &run.log,
    )?;
    Ok(out)
}

// ------------------------------------------------------------------ moving target

/// `li_han_3dof_moving_target` and its baselines.
pub fn moving_target_3dof(ctx: &Ctx, m: Method) -> Result<Outcome, RunFailure> {
    let file = lh3_file("lh3_moving_target.toml", m);
    let mut ov = vec![string("reference.kind", "li_han_moving_target")];
    if m != Method::Paper {
        // Same start as the paper's run: at rest at q = 0, 0.46 m from the target.
        ov.push(float("metrics.within_m", 0.01));
        ov.push(floats("initial.q", &[0.0, 0.0, 0.0]));
    }
    let run = scenarios::run(ctx, file, &ov)?;
    let mut out = Outcome {
        setup: setup(&run, m, "Li–Han 3-DOF arm, moving target from rest"),
        pass: true,
        ..Outcome::default()
    };
    notes(&mut out, &run);
    stopped(&mut out, &run, "moving target");
    let duration = run.summary.duration_s;
    match run.summary.time_to_within_s {
        Some(t) => out.number("time_to_within_1cm_s", t),
        None => {
            out.number("time_to_within_1cm_s", duration);
            out.fail(format!(
                "the hand never stayed within 1 cm (time_to_within_1cm_s reported as the run length, {duration} s)"
            ));
        }
    }
    out.number("max_hand_error_m", run.summary.all.max_hand_error_m);
    out.number("final_hand_error_m", run.summary.all.final_hand_error_m);
    hand_figures(
        &mut out,
        &run,
        &format!("{} — moving target", method_name(m)),
        true,
    );
    scenarios::write_log(
        ctx,
        &mut out,
        &format!("li_han_3dof_moving_target{}", m.suffix()),
        &run.log,
    )?;
    Ok(out)
}

// ------------------------------------------------------------------ PUMA curve (17)

fn puma_file(m: Method, constant_gain: bool) -> &'static str {
    match (m, constant_gain) {
        (Method::Paper, false) => "puma_curve17.toml",
        (Method::Paper, true) => "puma_curve17_constant.toml",
        (Method::JointPdIk, _) => "puma_joint_pd.toml",
        (Method::ComputedTorque, _) => "puma_computed_torque.toml",
    }
}

fn puma_run(ctx: &Ctx, file: &str, fast: bool) -> Result<Run, RunFailure> {
    let mut ov = vec![string("reference.kind", "li_han_curve17")];
    if fast {
        ov.push(float("reference.peak_speed_m_s", 0.5));
    }
    scenarios::run(ctx, file, &quick(ctx, ov))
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

fn puma(ctx: &Ctx, m: Method, fast: bool) -> Result<Outcome, RunFailure> {
    let run = puma_run(ctx, puma_file(m, false), fast)?;
    let what = if fast {
        "curve (17) at 0.5 m/s peak"
    } else {
        "curve (17)"
    };
    let mut out = Outcome {
        setup: setup(
            &run,
            m,
            &format!("PUMA 560 with reflected rotor inertia, {what}, from rest on the curve"),
        ),
        pass: true,
        ..Outcome::default()
    };
    out.number("settling_time_s", PUMA_SETTLING_S);
    let e = puma_metrics(&mut out, &run, "");
    out.number("peak_reference_speed_m_per_s", peak_reference_speed(&run));
    notes(&mut out, &run);
    stopped(&mut out, &run, what);
    if e >= 1e-3 {
        out.fail(format!(
            "max hand error after {PUMA_SETTLING_S} s is {e:.3e} m, not below 1 mm"
        ));
    }
    hand_figures(&mut out, &run, &format!("{} — PUMA {what}", method_name(m)), true);
    if m == Method::Paper {
        damping_sensitivity(ctx, &mut out, fast)?;
    }
    let id = format!(
        "li_han_puma_curve17{}{}",
        if fast { "_fast" } else { "" },
        m.suffix()
    );
    scenarios::write_log(ctx, &mut out, &id, &run.log)?;
    Ok(out)
}

/// Supplementary (not judged): the same run with the joint damping K_d of
/// the rule scaled down, since the paper gives no K_d and the law's lag on a
/// moving target grows with K_d q̇ / β.
fn damping_sensitivity(ctx: &Ctx, out: &mut Outcome, fast: bool) -> Result<(), RunFailure> {
    let base = crate::gains::scenario_gains()
        .map_err(|e| RunFailure(e.to_string()))?
        .into_iter()
        .find(|(f, k, _)| *f == "puma_curve17.toml" && *k == "controller.joint_damping")
        .map(|(_, _, v)| v)
        .ok_or_else(|| RunFailure("no damping rule for puma_curve17.toml".into()))?;
    let scales = [1.0, 0.3, 0.1, 0.03];
    let mut errors = Vec::new();
    for k in scales {
        let kd: Vec<f64> = base.iter().map(|d| d * k).collect();
        let mut ov = vec![
            string("reference.kind", "li_han_curve17"),
            floats("controller.joint_damping", &kd),
        ];
        if fast {
            ov.push(float("reference.peak_speed_m_s", 0.5));
        }
        let run = scenarios::run(ctx, "puma_curve17.toml", &quick(ctx, ov))?;
        let e = run
            .log
            .metrics_window(PUMA_SETTLING_S, f64::INFINITY)
            .max_hand_error_m;
        errors.push(if run.ok() { e } else { f64::NAN });
        if let Some(err) = run.error() {
            out.note(format!("Damping × {k}: the run stopped: {err}"));
        }
    }
    out.list("damping_scales", scales.to_vec());
    // A diverged run has no meaningful error; report it as −1 (and say so).
    if errors.iter().any(|e| e.is_nan()) {
        out.note("`max_hand_error_m_per_damping_scale` = −1 marks a scale whose run diverged.");
    }
    out.list(
        "max_hand_error_m_per_damping_scale",
        errors
            .iter()
            .map(|e| if e.is_nan() { -1.0 } else { *e })
            .collect(),
    );
    out.note(format!(
        "Supplementary, not judged: with K_d of the rule scaled by {scales:?} the max hand error after settling is {:?} m. The lag of law (14) on a moving target is about K_d q̇ / (β |J|), so the paper's < 1 mm needs a much lighter damping than ζ = 0.7; it gives no K_d.",
        errors.iter().map(|e| crate::model::Metric::Number(*e).to_string()).collect::<Vec<_>>()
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
    let constant = puma_run(ctx, puma_file(Method::Paper, true), fast)?;
    let nonlinear = puma_run(ctx, puma_file(Method::Paper, false), fast)?;
    let what = if fast {
        "curve (17) at 0.5 m/s peak"
    } else {
        "curve (17)"
    };
    let mut out = Outcome {
        setup: format!(
            "{} (constant β = 300 N/m, the base gain of (18)) against {} (gain (18)): PUMA 560, {what}.",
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
