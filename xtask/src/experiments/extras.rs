//! Extra rows (issue 13, `"kind": "extra"`): armctl's own results beside
//! the papers', not claims of either paper and not counted with them.
//! `slotine_li_puma560`: the Slotine–Li adaptive controller against the
//! same controller with adaptation off, both starting from a model with
//! every mass and inertia +50 %.

use crate::figures;
use crate::model::{Ctx, Outcome, RunFailure};
use crate::scenarios::{self, float, Run};
use armctl_dynamics::{robots, torque_regressor};
use armctl_scenario::schema::PathSpec;
use armctl_trajectory::FourierExcitation;
use armctl_trajectory::JointTrajectory;
use nalgebra::DVector;

/// The scenario file of `slotine_li_puma560`.
pub const SLOTINE_LI_FILE: &str = "slotine_li_puma560.toml";
/// Its reference period (s) and periods (the file's `base_hz`, `periods`).
const PERIOD_S: f64 = 4.0;
const PERIODS: f64 = 8.0;
/// Periods in quick mode.
const QUICK_PERIODS: f64 = 2.0;

/// The pass criterion (issue 13, fixed before the run).
pub const SLOTINE_LI_CRITERION: &str = "the RMS joint tracking error over the last reference period \
    with adaptation is at most a third of the same controller with adaptation off (adaptation_rate = 0), \
    and the RMS torque error of the estimate along the reference, ‖Y(q_d, q̇_d, q̈_d)(θ̂ − π)‖, at the end \
    is at most 0.2 × that of θ̂(0) (the estimate converges in the excited directions); neither run diverges";

/// `slotine_li_puma560`.
pub fn slotine_li_puma560(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    let periods = if ctx.quick { QUICK_PERIODS } else { PERIODS };
    let base = vec![float("reference.periods", periods)];
    let adaptive = scenarios::run(ctx, SLOTINE_LI_FILE, &base)?;
    let mut fixed_ov = base.clone();
    fixed_ov.push(float("controller.adaptation_rate", 0.0));
    let fixed = scenarios::run(ctx, SLOTINE_LI_FILE, &fixed_ov)?;
    let mut out = Outcome {
        setup: format!(
            "{} against {}: PUMA 560 (ideal torque sources, RK4 at 1 ms, perfect sensors), the \
             controller's initial model with every mass and inertia +50 %, joint Fourier excitation \
             ({PERIOD_S} s period, {periods} periods).",
            adaptive.describe(),
            fixed.describe()
        ),
        pass: true,
        ..Outcome::default()
    };
    for (run, what) in [(&adaptive, "adaptive"), (&fixed, "adaptation off")] {
        scenarios::observe(&mut out, run);
        if let Some(e) = run.error() {
            out.fail(format!("{what}: the run stopped: {e}"));
        }
    }
    let t1 = periods * PERIOD_S;
    let last = |r: &Run| {
        r.log
            .metrics_window(t1 - PERIOD_S, t1 + 1e-9)
            .rms_error_revolute_rad
    };
    let (ea, ef) = (last(&adaptive), last(&fixed));
    out.number("rms_joint_error_last_period_rad", ea);
    out.number("rms_joint_error_last_period_adaptation_off_rad", ef);
    out.number("error_ratio_adaptive_over_off", ea / ef.max(f64::MIN_POSITIVE));
    // NaN fails too
    if ea.is_nan() || ea > ef / 3.0 {
        out.fail(format!(
            "adaptive error {ea:.3e} rad is not at most a third of {ef:.3e} rad (adaptation off)"
        ));
    }
    let (e0, e1) = estimate_errors(ctx, &adaptive.log, periods)?;
    out.number("estimate_torque_error_initial_n_m", e0);
    out.number("estimate_torque_error_final_n_m", e1);
    if e1.is_nan() || e1 > 0.2 * e0 {
        out.fail(format!(
            "the estimate's torque error along the reference fell only from {e0:.3e} to {e1:.3e} N m"
        ));
    }
    out.note(
        "θ̂ need not approach π: one trajectory excites only some directions of the 60 parameters; \
         the torque error along the reference measures convergence in those directions."
            .to_string(),
    );
    out.figures.push(figures::out(
        "joint_error",
        "PUMA 560 from a +50 % mass model: joint error norm ‖q − q_d‖ with Slotine–Li adaptation and with adaptation off",
        figures::xy(
            "Slotine–Li, PUMA 560, masses +50 %: ‖q − q_d‖",
            "t (s)",
            "rad",
            vec![
                error_series("adaptive", &adaptive),
                error_series("adaptation off", &fixed),
            ],
        ),
    ));
    scenarios::write_log(ctx, &mut out, "slotine_li_puma560", &adaptive.log)?;
    Ok(out)
}

/// (t, ‖q − q_d‖) of a run.
fn error_series(name: &str, run: &Run) -> (String, Vec<f64>, Vec<f64>) {
    let layout = run.log.layout;
    let n = layout.n;
    let (t, e) = run
        .log
        .rows()
        .map(|row| {
            let e2: f64 = (0..n)
                .map(|j| (row[layout.q() + j] - row[layout.qref() + j]).powi(2))
                .sum();
            (row[0], e2.sqrt())
        })
        .unzip();
    (name.to_string(), t, e)
}

/// RMS torque error ‖Y(q_d, q̇_d, q̈_d)(θ̂ − π)‖ over one reference period
/// for θ̂(0) (first logged row) and θ̂ at the end (last row).
fn estimate_errors(ctx: &Ctx, log: &armctl_sim::Log, periods: f64) -> Result<(f64, f64), RunFailure> {
    let model = robots::puma560();
    let truth = model.dynamic_parameters();
    let p = truth.len();
    let layout = log.layout;
    if layout.p != p || log.is_empty() {
        return Err(RunFailure(format!(
            "the log has {} parameters, the PUMA 560 {p}",
            layout.p
        )));
    }
    let theta = |k: usize| DVector::from_column_slice(&log.row(k)[layout.params()..layout.params() + p]);
    let reference = excitation(ctx, periods)?;
    let mut data = model.data();
    let rms = |d: &DVector<f64>, data: &mut armctl_dynamics::Data| -> Result<f64, RunFailure> {
        let samples = 400;
        let mut sum = 0.0;
        for k in 0..samples {
            let s = reference.sample_at(k as f64 * PERIOD_S / samples as f64);
            let y = torque_regressor(&model, data, s.q.as_slice(), s.qd.as_slice(), s.qdd.as_slice())?;
            sum += (y * d).norm_squared();
        }
        Ok((sum / (samples * model.nv()) as f64).sqrt())
    };
    let e0 = rms(&(theta(0) - &truth), &mut data)?;
    let e1 = rms(&(theta(log.len() - 1) - &truth), &mut data)?;
    Ok((e0, e1))
}

/// The reference of the scenario file, from its typed `[reference]`
/// table (one source for the run and for this check).
fn excitation(ctx: &Ctx, periods: f64) -> Result<FourierExcitation, RunFailure> {
    let path = scenarios::path(ctx, SLOTINE_LI_FILE)?;
    let loaded = armctl_scenario::load(&path).map_err(|e| RunFailure(armctl_scenario::error_chain(&e)))?;
    match &loaded.scenario.reference.path {
        PathSpec::JointFourier {
            base_hz,
            q_centre,
            a,
            b,
            ..
        } => FourierExcitation::new(*base_hz, q_centre.clone(), a.clone(), b.clone(), periods)
            .map_err(|e| RunFailure(e.to_string())),
        _ => Err(RunFailure(format!(
            "{SLOTINE_LI_FILE}: the reference is not `joint_fourier`"
        ))),
    }
}
