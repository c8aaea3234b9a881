//! Koivo–Guo experiments: the Stanford arm behind voltage-driven DC motors,
//! SISO and block-MIMO self-tuning control on the paper's two hand paths,
//! and the baselines on the same tasks.

use super::Method;
use crate::figures;
use crate::model::{Ctx, Outcome, RunFailure};
use crate::scenarios::{self, boolean, float, floats, string, Run};
use armctl_scenario::figures as plots;

/// 10 σ of the Koivo–Guo measurement noise: 0.05 rad (revolute).
pub const SETTLED_REVOLUTE_RAD: f64 = 10.0 * 0.005;
/// 10 σ of the Koivo–Guo measurement noise: 0.5 in (prismatic), in m.
pub const SETTLED_PRISMATIC_M: f64 = 10.0 * 0.05 * 0.0254;

/// The scenario of a task for a method, and the overrides that select the task.
fn task_file(task: &str, method: Method) -> (&'static str, Vec<scenarios::Override>) {
    let path = |p: &str| vec![string("reference.kind", p)];
    match (task, method) {
        ("line", Method::Paper) => ("kg_line_siso.toml", vec![]),
        ("circle", Method::Paper) => ("kg_circle_siso.toml", vec![]),
        (t, Method::JointPdIk) => ("kg_joint_pd.toml", path(&format!("koivo_guo_{t}"))),
        (t, Method::ComputedTorque) => ("kg_computed_torque.toml", path(&format!("koivo_guo_{t}"))),
        (t, Method::Paper) => unreachable!("no paper scenario for {t}"),
    }
}

/// Checks the convergence criterion ([`super::KG_CONVERGENCE`]); returns the
/// reasons it fails.
pub fn convergence_failures(run: &Run) -> Vec<String> {
    let mut why = Vec::new();
    if let Some(e) = run.error() {
        why.push(format!("the run stopped: {e}"));
        return why;
    }
    let s = &run.summary;
    for j in 0..s.joint_names.len() {
        let (a, b) = (
            s.first_half.rms_error_per_joint[j],
            s.second_half.rms_error_per_joint[j],
        );
        if b > a {
            why.push(format!(
                "joint {}: RMS error grew from {a:.4} (first half) to {b:.4} (second half)",
                j + 1
            ));
        }
        let limit = if run.log.prismatic[j] {
            SETTLED_PRISMATIC_M
        } else {
            SETTLED_REVOLUTE_RAD
        };
        let f = s.all.final_error_per_joint[j];
        if f > limit {
            why.push(format!(
                "joint {}: final error {f:.4} {} > {limit:.4}",
                j + 1,
                plots::unit(&run.log, j)
            ));
        }
    }
    why
}

/// The standard Koivo–Guo metrics of a run, with `prefix` on every name.
pub fn tracking_metrics(out: &mut Outcome, run: &Run, prefix: &str) {
    let s = &run.summary;
    out.list(
        &format!("{prefix}rms_error_first_half_per_joint"),
        s.first_half.rms_error_per_joint.clone(),
    );
    out.list(
        &format!("{prefix}rms_error_second_half_per_joint"),
        s.second_half.rms_error_per_joint.clone(),
    );
    out.list(
        &format!("{prefix}max_error_per_joint"),
        s.all.max_error_per_joint.clone(),
    );
    out.list(
        &format!("{prefix}final_error_per_joint"),
        s.all.final_error_per_joint.clone(),
    );
    out.number(&format!("{prefix}max_hand_error_m"), s.all.max_hand_error_m);
    out.number(&format!("{prefix}saturated_fraction"), saturated_fraction(run));
}

/// Fraction of samples at which some joint's applied voltage is at the
/// ±40 V limit. (The STC clamps its own command to the same limit, so the
/// simulator's "command ≠ applied" count would read 0.)
pub fn saturated_fraction(run: &Run) -> f64 {
    let l = run.log.layout;
    let n = run.log.len().max(1) as f64;
    let at_limit = run
        .log
        .rows()
        .filter(|r| (0..l.n).any(|j| r[l.ua() + j].abs() >= VOLTAGE_LIMIT_V * (1.0 - 1e-9)))
        .count();
    at_limit as f64 / n
}

/// The D/A limit of every Koivo–Guo scenario (V).
pub const VOLTAGE_LIMIT_V: f64 = 40.0;

fn warnings_and_status(out: &mut Outcome, run: &Run) {
    scenarios::observe(out, run);
}

/// The figures of a tracking run: Fig. 3 (joints 3 and 4), all joints,
/// commands, and the estimated parameters when the controller has any.
fn tracking_figures(out: &mut Outcome, run: &Run, what: &str) {
    if run.log.len() < 2 {
        return;
    }
    out.figures.push(figures::out(
        "joints_3_4",
        format!("{what}: joints 3 (prismatic, m) and 4 (rad), actual against nominal — the paper's Fig. 3"),
        plots::joint_tracking(
            &format!("{what}: joints 3 and 4"),
            &run.log,
            &[2, 3],
            "nominal",
            plots::Numbering::Paper,
        ),
    ));
    let all: Vec<usize> = (0..run.log.layout.n).collect();
    out.figures.push(figures::out(
        "joints_all",
        format!("{what}: every joint, actual against nominal"),
        plots::joint_tracking(
            &format!("{what}: all joints"),
            &run.log,
            &all,
            "nominal",
            plots::Numbering::Paper,
        ),
    ));
    out.figures.push(figures::out(
        "commands",
        format!("{what}: applied motor voltages (after the ±40 V limit)"),
        plots::applied_commands(
            &format!("{what}: commands"),
            &run.log,
            "V",
            plots::Numbering::Paper,
        ),
    ));
    if let Some(f) = plots::parameters(
        &format!("{what}: estimated parameters"),
        &run.log,
        plots::Numbering::Paper,
    ) {
        out.figures.push(figures::out(
            "parameters",
            if run.log.parameter_names().iter().any(|n| n.contains('[')) {
                format!("{what}: the estimates of the block model (26): each joint's row of Â₂ (its coefficients on the group's v(k−2), labelled v1…v6), b̂⁰, b̂¹, ĥ")
            } else {
                format!("{what}: the estimates θ̂ = (â², b̂⁰, b̂¹, ĥ) of every joint's model (22)")
            },
            f,
        ));
    }
}

fn method_name(m: Method) -> &'static str {
    match m {
        Method::Paper => "SISO STC",
        Method::JointPdIk => "joint PD (IK reference)",
        Method::ComputedTorque => "computed torque (IK reference)",
    }
}

fn tracking_task(ctx: &Ctx, task: &str, method: Method, id: &str) -> Result<Outcome, RunFailure> {
    let (file, ov) = task_file(task, method);
    let run = scenarios::run(ctx, file, &ov)?;
    let mut out = Outcome {
        setup: format!(
            "{}: Stanford arm ({} samples, T = {} ms, plant step {} ms), {}.",
            run.describe(),
            run.summary.samples,
            run.summary.period_s * 1e3,
            run.summary.dt_s * 1e3,
            method_name(method)
        ),
        pass: true,
        ..Outcome::default()
    };
    tracking_metrics(&mut out, &run, "");
    if task == "line" && method == Method::Paper {
        // docs/papers.md, "Trajectory 1": the text says 98 in/s, geometry and timing give ≈ 188 in/s.
        use armctl_trajectory::CartesianTrajectory;
        let path = armctl_trajectory::paper::koivo_guo_line().map_err(|e| RunFailure(e.to_string()))?;
        let v = path
            .sample(armctl_trajectory::paper::KOIVO_GUO_LINE_PEAK_TIME)
            .velocity
            .norm();
        out.number("peak_hand_speed_m_per_s", v);
        out.number("peak_hand_speed_in_per_s", v / 0.0254);
        out.note(format!(
            "Peak hand speed of the reference: {v:.3} m/s = {:.0} in/s from the geometry and timing (P1 → P2 in 0.6 s, triangular profile peaking at 0.33 s); the paper's text says 98 in/s (2.49 m/s). The run follows the geometry and timing.",
            v / 0.0254
        ));
    }
    warnings_and_status(&mut out, &run);
    for why in convergence_failures(&run) {
        out.fail(why);
    }
    tracking_figures(&mut out, &run, &format!("{} — {}", method_name(method), task));
    scenarios::write_log(ctx, &mut out, id, &run.log)?;
    Ok(out)
}

/// `koivo_guo_line` and its baselines.
pub fn line(ctx: &Ctx, m: Method) -> Result<Outcome, RunFailure> {
    tracking_task(ctx, "line", m, &format!("koivo_guo_line{}", m.suffix()))
}

/// `koivo_guo_circle` and its baselines.
pub fn circle(ctx: &Ctx, m: Method) -> Result<Outcome, RunFailure> {
    tracking_task(ctx, "circle", m, &format!("koivo_guo_circle{}", m.suffix()))
}

/// b̂⁰(0) of reading C of the literal settings: the guarded preset's start
/// (`armctl_control::SisoStcConfig::guarded`), the one printed number changed.
pub const LITERAL_C_B0: f64 = 0.05;

/// `koivo_guo_line_literal`: the printed settings at the first sample's 0/0
/// — (A) stop with an error, (B) command zero and go on — and (C) the
/// smallest change that starts: only b̂⁰(0) ≠ 0.
pub fn line_literal(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    let stop = scenarios::run(ctx, "kg_line_literal.toml", &[])?;
    let go_on = scenarios::run(
        ctx,
        "kg_line_literal.toml",
        &[string("controller.stc.on_degenerate", "zero_command")],
    )?;
    let b0 = scenarios::run(
        ctx,
        "kg_line_literal.toml",
        &[floats(
            "controller.initial_estimate",
            &[1.0, LITERAL_C_B0, 0.0, 0.0],
        )],
    )?;
    let mut out = Outcome {
        setup: format!(
            "{} (reading A: the 0/0 of (24) is an error), {} (reading B: command 0 V at 0/0 and continue), and {} (reading C, not the printed settings: only b̂⁰(0) changed, to the guarded preset's {LITERAL_C_B0}). Everything else as koivo_guo_line.",
            stop.describe(),
            go_on.describe(),
            b0.describe()
        ),
        pass: true,
        ..Outcome::default()
    };
    out.number("samples_run", stop.summary.samples as f64);
    out.number("simulated_s", stop.summary.simulated_s);
    out.number("zero_command_samples_run", go_on.summary.samples as f64);
    out.number("zero_command_simulated_s", go_on.summary.simulated_s);
    if go_on.log.len() >= 2 {
        tracking_metrics(&mut out, &go_on, "zero_command_");
    }
    out.number("b0_start_value", LITERAL_C_B0);
    out.number("b0_start_samples_run", b0.summary.samples as f64);
    if b0.log.len() >= 2 {
        tracking_metrics(&mut out, &b0, "b0_start_");
    }
    for r in [&stop, &go_on, &b0] {
        warnings_and_status(&mut out, r);
    }
    match stop.error() {
        Some(e) => out.fail(format!("reading A stops: {e}")),
        None => {
            for why in convergence_failures(&stop) {
                out.fail(format!("reading A: {why}"));
            }
        }
    }
    for why in convergence_failures(&go_on) {
        out.fail(format!("reading B: {why}"));
    }
    let c = convergence_failures(&b0);
    out.note(if c.is_empty() {
        format!("Reading C (only b̂⁰(0) = {LITERAL_C_B0} instead of the printed 0, nothing else changed) meets the convergence criterion: the printed settings fail only at their first sample. Not judged: it is not the printed setting.")
    } else {
        format!("Reading C (only b̂⁰(0) = {LITERAL_C_B0}) does not meet the criterion either: {}", c.join("; "))
    });
    tracking_figures(&mut out, &go_on, "Paper's literal settings, 0 V at 0/0");
    let mut c_figs = Outcome::default();
    tracking_figures(
        &mut c_figs,
        &b0,
        &format!("Literal settings with b̂⁰(0) = {LITERAL_C_B0}"),
    );
    for mut f in c_figs
        .figures
        .into_iter()
        .filter(|f| f.stem == "joints_3_4" || f.stem == "parameters")
    {
        f.stem = format!("b0_start_{}", f.stem);
        out.figures.push(f);
    }
    scenarios::write_log(
        ctx,
        &mut out,
        "koivo_guo_line_literal_error_at_degenerate",
        &stop.log,
    )?;
    scenarios::write_log(ctx, &mut out, "koivo_guo_line_literal_zero_command", &go_on.log)?;
    scenarios::write_log(ctx, &mut out, "koivo_guo_line_literal_b0_start", &b0.log)?;
    Ok(out)
}

/// Start-up window of the memory experiment (s): the first 0.1 s of a
/// pass, 10 samples at T = 10 ms, half the ≈ 20-sample memory of μ = 0.95.
pub const STARTUP_WINDOW_S: f64 = 0.1;

/// RMS error over the revolute joints in the first [`STARTUP_WINDOW_S`] of
/// every pass.
fn startup_rms(run: &Run) -> Vec<f64> {
    run.summary
        .repeats
        .iter()
        .map(|w| {
            run.log
                .metrics_window(w.metrics.t0, w.metrics.t0 + STARTUP_WINDOW_S)
                .rms_error_revolute_rad
        })
        .collect()
}

/// `koivo_guo_repeat`: the start-up transient of each pass with the
/// estimator kept (memory) and reset to θ̂(0), P(0) at every pass (twin).
pub fn repeat(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    let run = scenarios::run(ctx, "kg_repeat.toml", &[])?;
    let twin = scenarios::run(
        ctx,
        "kg_repeat.toml",
        &[boolean("controller.reset_at_repeats", true)],
    )?;
    let mut out = Outcome {
        setup: format!(
            "{}: SISO STC (guarded), the line out and back 5 times, estimator never reset ({} samples); its twin {} resets the estimator to θ̂(0), P(0) at the start of every pass after the first. Start-up window: the first {STARTUP_WINDOW_S} s of each pass.",
            run.describe(),
            run.summary.samples,
            twin.describe()
        ),
        pass: true,
        ..Outcome::default()
    };
    let mem = startup_rms(&run);
    let reset = startup_rms(&twin);
    out.number("startup_window_s", STARTUP_WINDOW_S);
    out.list("startup_rms_error_per_repeat_rad", mem.clone());
    out.list("startup_rms_error_reset_per_repeat_rad", reset.clone());
    let whole = |r: &Run| -> Vec<f64> {
        r.summary
            .repeats
            .iter()
            .map(|w| w.metrics.rms_error_revolute_rad)
            .collect()
    };
    out.list("rms_error_per_repeat_rad", whole(&run));
    out.list("rms_error_reset_per_repeat_rad", whole(&twin));
    out.list(
        "max_error_per_repeat_rad",
        run.summary
            .repeats
            .iter()
            .map(|w| w.metrics.max_error_revolute_rad)
            .collect(),
    );
    warnings_and_status(&mut out, &run);
    warnings_and_status(&mut out, &twin);
    for (r, what) in [(&run, "memory run"), (&twin, "reset twin")] {
        if let Some(e) = r.error() {
            out.fail(format!("the {what} stopped: {e}"));
        }
    }
    if mem.len() < 2 || mem.len() != reset.len() {
        out.fail(format!("{} / {} pass windows completed", mem.len(), reset.len()));
    } else {
        let n = (mem.len() - 1) as f64;
        let mean_mem = mem[1..].iter().sum::<f64>() / n;
        let mean_reset = reset[1..].iter().sum::<f64>() / n;
        out.number("startup_rms_mean_later_passes_rad", mean_mem);
        out.number("startup_rms_mean_later_passes_reset_rad", mean_reset);
        if mean_mem >= mean_reset {
            out.fail(format!(
                "start-up RMS of passes 2–{} averages {mean_mem:.4} rad with memory, not below the reset twin's {mean_reset:.4} rad",
                mem.len()
            ));
        }
        for (k, r) in mem.iter().enumerate().skip(1) {
            if *r > mem[0] {
                out.fail(format!(
                    "pass {} start-up RMS {r:.4} rad > pass 1's {:.4} rad",
                    k + 1,
                    mem[0]
                ));
            }
        }
    }
    let passes: Vec<f64> = (1..=mem.len()).map(|k| k as f64).collect();
    out.figures.push(figures::out(
        "startup_per_pass",
        format!("RMS error (revolute joints) over the first {STARTUP_WINDOW_S} s of each pass: estimator kept across passes (memory) and reset to θ̂(0) at every pass (twin)"),
        figures::xy(
            "Koivo–Guo memory: start-up transient per pass",
            "pass",
            "start-up RMS error (rad)",
            vec![
                ("estimator kept (memory)".into(), passes.clone(), mem),
                ("reset every pass (twin)".into(), passes, reset),
            ],
        ),
    ));
    tracking_figures(&mut out, &run, "SISO STC, 5 repeats");
    scenarios::write_log(ctx, &mut out, "koivo_guo_repeat", &run.log)?;
    scenarios::write_log(ctx, &mut out, "koivo_guo_repeat_reset", &twin.log)?;
    Ok(out)
}

/// `koivo_guo_payload`: the line with 0–4 lb at the hand.
pub fn payload(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    let mut out = Outcome {
        pass: true,
        ..Outcome::default()
    };
    let mut max_err = Vec::new();
    let mut runs = Vec::new();
    for lb in [0.0, 1.0, 2.0, 3.0, 4.0] {
        let run = scenarios::run(ctx, "kg_line_siso.toml", &[float("plant.payload_lb", lb)])?;
        warnings_and_status(&mut out, &run);
        if let Some(e) = run.error() {
            out.fail(format!("{lb} lb: the run stopped: {e}"));
        }
        max_err.push(run.summary.all.max_error_revolute_rad);
        runs.push((lb, run));
    }
    out.setup = format!(
        "`xtask/scenarios/kg_line_siso.toml` with `plant.payload_lb` = 0, 1, 2, 3, 4 (a point mass at the hand, unknown to the controller); SISO STC (guarded), T = {} ms.",
        runs[0].1.summary.period_s * 1e3
    );
    out.list("payloads_lb", vec![0.0, 1.0, 2.0, 3.0, 4.0]);
    out.list("max_error_per_payload_rad", max_err.clone());
    out.list(
        "rms_error_per_payload_rad",
        runs.iter()
            .map(|(_, r)| r.summary.all.rms_error_revolute_rad)
            .collect(),
    );
    let (lo, hi) = max_err
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    out.number("max_over_min_ratio", hi / lo);
    // The transient per joint: RMS error over the move (the hold is the
    // noise floor), one row per payload.
    let table: Vec<Vec<f64>> = runs
        .iter()
        .map(|(_, r)| {
            r.summary.parts.iter().find(|p| p.label == "move").map_or_else(
                || r.summary.first_half.rms_error_per_joint.clone(),
                |p| p.metrics.rms_error_per_joint.clone(),
            )
        })
        .collect();
    let n = table.first().map_or(0, Vec::len);
    let ratios: Vec<f64> = (0..n)
        .map(|j| {
            let (lo, hi) = table
                .iter()
                .map(|row| row[j])
                .fold((f64::INFINITY, 0.0f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
            hi / lo
        })
        .collect();
    out.table("rms_error_per_payload_per_joint_rad", table);
    out.list("max_over_min_ratio_per_joint", ratios.clone());
    for (j, r) in ratios.iter().enumerate() {
        if *r > 1.5 {
            out.fail(format!(
                "joint {}: the move's RMS error varies {r:.2}× over the payloads (> 1.5)",
                j + 1
            ));
        }
    }
    out.note("`rms_error_per_payload_per_joint_rad`: one row per payload (0–4 lb), one column per joint, RMS error over the move; the prismatic joint 3 in m. The drives were sized with the 4 lb payload included (±40 V is 1.5× its peak demand), so the payload never saturates them beyond the unloaded case: to the STC it is a change of b⁰ (through the total inertia M_ii + G²Jm of joints 1–3) and of h (mostly joint 2's gravity torque), which (22) identifies within its memory; the wrist joints see none of it (the hand point is the wrist centre).");
    // Joint 4 (revolute) of every payload against the nominal.
    let t = plots::times(&runs[0].1.log);
    let (_, nominal) = plots::joint(&runs[0].1.log, 3);
    let mut panel = armctl_plot::Panel::new("q4 (rad)");
    for (lb, run) in &runs {
        let (q, _) = plots::joint(&run.log, 3);
        panel = panel.series(armctl_plot::Series::new(
            format!("{lb} lb"),
            plots::times(&run.log),
            q,
        ));
    }
    panel = panel.series(armctl_plot::Series::new("nominal", t, nominal).dashed());
    out.figures.push(figures::out(
        "joint4_payloads",
        "Joint 4 for payloads 0–4 lb against the nominal (SISO STC, line)",
        armctl_plot::Figure::new("Payload 0–4 lb: joint 4", "time (s)").panel(panel),
    ));
    for (lb, run) in &runs {
        scenarios::write_log(ctx, &mut out, &format!("koivo_guo_payload_{lb}lb"), &run.log)?;
    }
    Ok(out)
}

fn mimo(ctx: &Ctx, task: &str) -> Result<Outcome, RunFailure> {
    let ov = if task == "circle" {
        vec![string("reference.kind", "koivo_guo_circle")]
    } else {
        vec![]
    };
    let run = scenarios::run(ctx, "kg_line_mimo.toml", &ov)?;
    let siso_file = if task == "circle" {
        "kg_circle_siso.toml"
    } else {
        "kg_line_siso.toml"
    };
    let siso = scenarios::run(ctx, siso_file, &[])?;
    let mut out = Outcome {
        setup: format!(
            "{}: block MIMO STC (guarded), groups {{1,2,3}} and {{4,5,6}}; compared with SISO ({}).",
            run.describe(),
            siso.describe()
        ),
        pass: true,
        ..Outcome::default()
    };
    tracking_metrics(&mut out, &run, "");
    out.list(
        "siso_max_error_per_joint",
        siso.summary.all.max_error_per_joint.clone(),
    );
    out.list(
        "siso_rms_error_second_half_per_joint",
        siso.summary.second_half.rms_error_per_joint.clone(),
    );
    out.number("siso_max_hand_error_m", siso.summary.all.max_hand_error_m);
    warnings_and_status(&mut out, &run);
    for why in convergence_failures(&run) {
        out.fail(why);
    }
    tracking_figures(&mut out, &run, &format!("Block MIMO STC — {task}"));
    scenarios::write_log(ctx, &mut out, &format!("koivo_guo_mimo_{task}"), &run.log)?;
    Ok(out)
}

/// `koivo_guo_mimo_line`.
pub fn mimo_line(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    mimo(ctx, "line")
}

/// `koivo_guo_mimo_circle`.
pub fn mimo_circle(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    mimo(ctx, "circle")
}

/// `koivo_guo_period_sweep`: T ∈ {5, 10, 16} ms judged, and 25, 33 ms
/// (slower than the paper's 60 Hz) reported, on the line; plant step 1 ms
/// (16, 25 and 33 ms are not multiples of the paper's 2.5 ms).
pub fn period_sweep(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    let periods = [0.005, 0.010, 0.016, 0.025, 0.033];
    let judged = 3;
    let mut out = Outcome {
        setup: "`xtask/scenarios/kg_line_siso.toml` with `controller.period_s` = 0.005, 0.010, 0.016 (judged) and 0.025, 0.033 (slower than 60 Hz, reported), `plant.dt_s = 0.001` (1 ms divides them all; the paper's 2.5 ms does not divide 16, 25 or 33 ms). SISO STC (guarded).".into(),
        pass: true,
        ..Outcome::default()
    };
    let mut max_err = Vec::new();
    let mut runs = Vec::new();
    for (i, t) in periods.iter().copied().enumerate() {
        let run = scenarios::run(
            ctx,
            "kg_line_siso.toml",
            &[float("controller.period_s", t), float("plant.dt_s", 0.001)],
        )?;
        warnings_and_status(&mut out, &run);
        let why = convergence_failures(&run);
        if i < judged {
            for w in why {
                out.fail(format!("T = {} ms: {w}", t * 1e3));
            }
        } else if why.is_empty() {
            out.note(format!(
                "T = {} ms (not judged) also meets the convergence criterion.",
                t * 1e3
            ));
        } else {
            out.note(format!("T = {} ms (not judged): {}", t * 1e3, why.join("; ")));
        }
        max_err.push(run.summary.all.max_error_revolute_rad);
        runs.push((t, run));
    }
    out.list("periods_s", periods.to_vec());
    out.list("judged_periods_s", periods[..judged].to_vec());
    out.list("max_error_per_period_rad", max_err);
    out.list(
        "rms_error_second_half_per_period_rad",
        runs.iter()
            .map(|(_, r)| r.summary.second_half.rms_error_revolute_rad)
            .collect(),
    );
    out.list(
        "saturated_fraction_per_period",
        runs.iter().map(|(_, r)| saturated_fraction(r)).collect(),
    );
    let mut panel = armctl_plot::Panel::new("q4 (rad)");
    for (t, run) in &runs {
        let (q, _) = plots::joint(&run.log, 3);
        panel = panel.series(armctl_plot::Series::new(
            format!("T = {} ms", t * 1e3),
            plots::times(&run.log),
            q,
        ));
    }
    let (_, nominal) = plots::joint(&runs[0].1.log, 3);
    panel = panel.series(armctl_plot::Series::new("nominal", plots::times(&runs[0].1.log), nominal).dashed());
    out.figures.push(figures::out(
        "joint4_periods",
        "Joint 4 at sample periods 5, 10, 16, 25, 33 ms against the nominal (SISO STC, line)",
        armctl_plot::Figure::new("Sample period sweep: joint 4", "time (s)").panel(panel),
    ));
    for (t, run) in &runs {
        scenarios::write_log(
            ctx,
            &mut out,
            &format!("koivo_guo_period_{}ms", t * 1e3),
            &run.log,
        )?;
    }
    Ok(out)
}
