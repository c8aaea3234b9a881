//! Extra rows `identify_puma560` and `identify_ur5` (issue 13, `"kind":
//! "extra"`): the `armctl identify` pipeline (`armctl_scenario::identify`)
//! on `xtask/scenarios/identify_*.toml`. Each writes, beside the report's
//! figures, `identify/<id>/REPORT.md`, `identification.json` and
//! `identified.urdf`: the same files `armctl identify` writes.

use crate::figures;
use crate::model::{Ctx, Outcome, RunFailure};
use crate::scenarios;
use armctl_scenario::error_chain;
use armctl_scenario::identify::{self, Identification};

/// The pass criterion (issue 13, fixed before the run).
pub const CRITERION: &str = "at least 95 % of the base parameters' weighted LS estimates within 3σ of \
    the truth; the torque prediction RMS on the fresh validation trajectory within 1.5× the torque \
    noise floor σ_τ on every joint; the physically consistent estimate PSD on every body";

/// Periods of the identification run in quick mode (the file's `excitation.periods` otherwise).
const QUICK_PERIODS: f64 = 1.0;

/// `identify_puma560`.
pub fn identify_puma560(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    row(ctx, "identify_puma560")
}

/// `identify_ur5`.
pub fn identify_ur5(ctx: &Ctx) -> Result<Outcome, RunFailure> {
    row(ctx, "identify_ur5")
}

fn row(ctx: &Ctx, id: &str) -> Result<Outcome, RunFailure> {
    let path = scenarios::path(ctx, &format!("{id}.toml"))?;
    let mut loaded = identify::load_identification(&path).map_err(|e| RunFailure(error_chain(&e)))?;
    if ctx.quick {
        loaded.spec.excitation.periods = QUICK_PERIODS;
        loaded.spec.excitation.evaluations = loaded.spec.excitation.evaluations.min(20);
    }
    let started = std::time::Instant::now();
    let idn = identify::identify(&loaded, &mut |_, _, _| {})
        .map_err(|e| RunFailure(format!("{}: {}", path.display(), error_chain(&e))))?;
    let elapsed = started.elapsed().as_secs_f64();
    let s = &loaded.spec;
    let mut out = Outcome {
        setup: format!(
            "`armctl identify {id}.toml` ({}): {}; {} s excitation ({} periods of {} s), validation on a fresh \
             {} s trajectory; files in `identify/{id}/`.",
            s.robot.model,
            s.description.as_deref().unwrap_or(""),
            s.excitation.periods * s.excitation.period_s,
            s.excitation.periods,
            s.excitation.period_s,
            s.validation.periods * s.excitation.period_s,
        ),
        pass: true,
        ..Outcome::default()
    };
    out.joint_limit_violation = Some(idn.max_joint_limit_violation);
    judge(&mut out, &idn);
    out.note(format!("pipeline wall time {elapsed:.1} s on this machine (excitation search, two simulated runs, LS, consistent fit)"));
    write_files(ctx, &mut out, id, &idn)?;
    Ok(out)
}

/// Metrics and the criterion.
fn judge(out: &mut Outcome, idn: &Identification) {
    let within = idn.within_3_sigma();
    let total = idn.rows.len();
    out.number("base_parameters", total as f64);
    out.number("within_3_sigma_fraction", within as f64 / total.max(1) as f64);
    out.number("excitation_condition", idn.excitation.condition);
    out.number("ls_condition", idn.ls.condition);
    let ratio = idn.validation_ratio();
    // NaN in any joint makes the worst NaN (and fails)
    let worst = ratio.iter().copied().fold(0.0, |w: f64, r| {
        if r.is_nan() || w.is_nan() {
            f64::NAN
        } else {
            w.max(r)
        }
    });
    out.list("validation_rms_over_noise_floor", ratio.clone());
    out.number("worst_validation_rms_over_noise_floor", worst);
    out.list("validation_rms_n_m", idn.validation.rms_ls.clone());
    let ls_not_psd = idn
        .ls_min_eigenvalues
        .iter()
        .filter(|e| **e < -identify::report::PSD_TOLERANCE)
        .count();
    out.number("ls_bodies_not_psd", ls_not_psd as f64);
    if (within as f64) < 0.95 * total as f64 {
        out.fail(format!("only {within} of {total} base parameters within 3σ"));
    }
    if worst.is_nan() || worst > 1.5 {
        out.fail(format!(
            "validation torque RMS {worst:.2}× the noise floor on the worst joint"
        ));
    }
    match &idn.consistent {
        Some(c) => {
            let bad = c
                .min_eigenvalues
                .iter()
                .filter(|e| **e < -identify::report::PSD_TOLERANCE)
                .count();
            out.number("consistent_bodies_not_psd", bad as f64);
            if bad > 0 {
                out.fail(format!("the consistent fit leaves {bad} bodies not PSD"));
            }
        }
        None => out.fail("the scenario turns the physically consistent fit off"),
    }
    for w in &idn.warnings {
        out.note(format!("warning: {w}"));
    }
}

/// REPORT.md, identification.json, identified.urdf under `identify/<id>/`;
/// the figures go with the report's others.
fn write_files(ctx: &Ctx, out: &mut Outcome, id: &str, idn: &Identification) -> Result<(), RunFailure> {
    let dir = ctx.out_dir.join("identify").join(id);
    std::fs::create_dir_all(&dir).map_err(|e| RunFailure(format!("{}: {e}", dir.display())))?;
    let write = |name: &str, text: &str| -> Result<(), RunFailure> {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| RunFailure(format!("{}: {e}", p.display())))
    };
    let json = serde_json::to_string_pretty(&idn.summary()).map_err(|e| RunFailure(e.to_string()))?;
    write("identification.json", &format!("{json}\n"))?;
    if let Some(urdf) = idn.urdf() {
        write("identified.urdf", &urdf)?;
    }
    let mut linked = Vec::new();
    for (stem, caption, fig) in idn.figures() {
        linked.push((format!("../../figures/{id}_{stem}.png"), caption.clone()));
        out.figures.push(figures::out(&stem, caption, fig));
    }
    write("REPORT.md", &idn.report_markdown(&linked))?;
    out.note(format!(
        "The pipeline's own report: [`identify/{id}/REPORT.md`](identify/{id}/REPORT.md), with \
         `identification.json` and `identified.urdf` beside it."
    ));
    Ok(())
}
