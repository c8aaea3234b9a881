//! Writers for `REPORT.md` and `summary.json`.

use crate::model::{Experiment, Kind, Outcome, Record};
use serde::Serialize;
use std::fmt::Write as _;

/// `summary.json`: `{"experiments": [...]}` plus run information.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// One record per experiment run, in registry order.
    pub experiments: Vec<Record>,
    /// Whether durations were shortened (`--quick`).
    pub quick: bool,
    /// Wall time of the whole reproduce (s).
    pub wall_time_s: f64,
    /// Worker threads used.
    pub threads: usize,
}

impl Summary {
    /// Ids of experiments that could not run.
    pub fn run_failures(&self) -> Vec<&str> {
        self.experiments
            .iter()
            .filter(|r| r.run_failed)
            .map(|r| r.id.as_str())
            .collect()
    }
    /// Ids of claims that ran but were not met.
    pub fn claims_not_met(&self) -> Vec<&str> {
        self.experiments
            .iter()
            .filter(|r| !r.run_failed && r.pass == Some(false))
            .map(|r| r.id.as_str())
            .collect()
    }
    /// (claims met, claims) — the headline count.
    pub fn claims_met(&self) -> (usize, usize) {
        let claims = self.experiments.iter().filter(|r| r.kind == Kind::Claim);
        let met = claims.clone().filter(|r| r.pass == Some(true)).count();
        (met, claims.count())
    }
    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("summary is plain data")
    }
}

/// One experiment's result as the report needs it.
pub struct Section<'a> {
    /// Registry entry.
    pub experiment: &'a Experiment,
    /// The outcome, or why it could not run.
    pub outcome: Result<&'a Outcome, &'a str>,
    /// The summary record.
    pub record: &'a Record,
    /// (PNG path relative to the report, caption) per figure.
    pub figures: Vec<(String, String)>,
}

fn status(r: &Record) -> &'static str {
    match (r.run_failed, r.kind, r.criterion_met) {
        (true, _, _) => "**DID NOT RUN**",
        (false, Kind::Claim, true) => "PASS",
        (false, Kind::Claim, false) => "**FAIL**",
        (false, _, true) => "meets criterion",
        (false, _, false) => "misses criterion",
    }
}

fn escape_cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// The metrics shown in the summary table for an experiment id.
fn headline(id: &str) -> &'static [&'static str] {
    if id == "koivo_guo_line_literal" {
        &[
            "samples_run",
            "zero_command_max_hand_error_m",
            "b0_start_max_hand_error_m",
        ]
    } else if id == "koivo_guo_repeat" {
        &[
            "startup_rms_error_per_repeat_rad",
            "startup_rms_error_reset_per_repeat_rad",
        ]
    } else if id == "koivo_guo_payload" {
        &["max_over_min_ratio_per_joint"]
    } else if id == "koivo_guo_period_sweep" {
        &["periods_s", "max_error_per_period_rad"]
    } else if id.starts_with("koivo_guo") {
        &["max_hand_error_m", "final_error_per_joint"]
    } else if id == "li_han_3dof_speed_sweep" {
        &["max_hand_error_m_per_speed", "max_hand_error_m_per_speed_gain18"]
    } else if id == "li_han_3dof_curve" {
        &["max_hand_error_m", "best_max_hand_error_m_over_damping"]
    } else if id == "li_han_3dof_lines" {
        &["max_hand_error_m_per_line", "max_hand_error_m_per_distance"]
    } else if id.starts_with("li_han_3dof_lines") {
        &["max_hand_error_m_per_line"]
    } else if id.starts_with("li_han_3dof_triangle") {
        &["max_hand_error_m_per_segment", "min_singular_value_per_segment"]
    } else if id.starts_with("li_han_3dof_moving_target") {
        &["time_to_within_1cm_s", "final_hand_error_m"]
    } else if id.starts_with("identify_") {
        &[
            "within_3_sigma_fraction",
            "worst_validation_rms_over_noise_floor",
            "ls_bodies_not_psd",
        ]
    } else if id == "slotine_li_puma560" {
        &["error_ratio_adaptive_over_off", "estimate_torque_error_final_n_m"]
    } else if id.contains("constant_gain") {
        &["max_hand_error_m", "gain18_max_hand_error_m"]
    } else if id == "li_han_puma_curve17" || id == "li_han_puma_curve17_fast" {
        &[
            "max_hand_error_m",
            "best_max_hand_error_m_over_damping",
            "best_max_hand_error_m_over_damping_period_0_5ms",
            "max_joint_limit_violation",
        ]
    } else {
        &["max_hand_error_m"]
    }
}

fn summary_row(md: &mut String, r: &Record) {
    let numbers: Vec<String> = headline(&r.id)
        .iter()
        .filter_map(|name| r.metrics.get(*name).map(|m| format!("`{name}` {m}")))
        .collect();
    let _ = writeln!(
        md,
        "| [`{}`](#{}) | {} | {} | {} |",
        r.id,
        r.id,
        r.paper.id(),
        status(r),
        escape_cell(&numbers.join("; "))
    );
}

/// Renders `REPORT.md`.
pub fn report_markdown(summary: &Summary, sections: &[Section<'_>]) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# armctl — reproduction of Koivo & Guo (1983) and Li & Han (~1990)\n"
    );
    let (met, claims) = summary.claims_met();
    let count = |k: Kind| summary.experiments.iter().filter(|r| r.kind == k).count();
    let _ = writeln!(
        md,
        "**{met} of {claims} claims reproduced.**\n\n\
         Generated by `cargo xtask reproduce{}`: {} entries — the papers' claims ({met} met, \
         {} not met), {} baselines (other methods on the papers' tasks) and {} extras \
         (experiments the papers do not run); baselines and extras are judged by the same \
         criteria for comparison and not counted. {} could not run; {:.1} s wall time on {} \
         worker threads.\n",
        if summary.quick { " --quick" } else { "" },
        summary.experiments.len(),
        summary.claims_not_met().len(),
        count(Kind::Baseline),
        count(Kind::Extra),
        summary.run_failures().len(),
        summary.wall_time_s,
        summary.threads,
    );
    if summary.quick {
        let _ = writeln!(
            md,
            "> **Quick mode**: durations are shortened; the numbers below are *not* the \
             reproduction. Run without `--quick` for that.\n"
        );
    }
    let _ = writeln!(
        md,
        "Pass criteria are derived from each paper's claim and were fixed before the \
         results were seen ([`docs/reproduce.md`](../../docs/reproduce.md), which also lists every reading of the papers and every setting chosen where they are silent). A claim that is not met is reported as \
         FAIL, with the reason; it is not a failure of the command. An experiment that \
         could not run at all (missing or broken scenario, internal error) makes \
         `cargo xtask reproduce` exit non-zero. All units SI (m, rad, s, V, N m).\n"
    );
    for (kind, heading) in [
        (Kind::Claim, "## Claims"),
        (Kind::Baseline, "## Baselines (not counted)"),
        (Kind::Extra, "## Extras (not counted)"),
    ] {
        if !sections.iter().any(|s| s.record.kind == kind) {
            continue;
        }
        let _ = writeln!(md, "{heading}\n");
        let _ = writeln!(md, "| experiment | paper | result | headline numbers (SI) |");
        let _ = writeln!(md, "|---|---|---|---|");
        for s in sections.iter().filter(|s| s.record.kind == kind) {
            summary_row(&mut md, s.record);
        }
        md.push('\n');
    }
    for s in sections {
        let e = s.experiment;
        let r = s.record;
        let _ = writeln!(md, "<a id=\"{}\"></a>\n## `{}` — {}\n", e.id, e.id, e.title);
        let _ = writeln!(md, "*{}* — {}\n", e.paper.citation(), e.kind.id());
        let _ = writeln!(md, "- **Claim**: {}", e.claim);
        let _ = writeln!(md, "- **Pass criterion**: {}", e.criterion);
        let _ = writeln!(md, "- **Result**: {} ({:.2} s)", status(r), r.wall_time_s);
        if let Some(err) = &r.error {
            let _ = writeln!(md, "- **Why**: {err}");
        }
        md.push('\n');
        match s.outcome {
            Err(msg) => {
                let _ = writeln!(md, "The experiment could not run: `{msg}`\n");
            }
            Ok(o) => {
                if !o.setup.is_empty() {
                    let _ = writeln!(md, "**Setup.** {}\n", o.setup);
                }
                if !o.metrics.is_empty() {
                    let _ = writeln!(md, "| metric | value |");
                    let _ = writeln!(md, "|---|---|");
                    for (name, m) in &o.metrics {
                        let _ = writeln!(md, "| `{name}` | {m} |");
                    }
                    md.push('\n');
                }
                for n in &o.notes {
                    let _ = writeln!(md, "- {n}");
                }
                if !o.notes.is_empty() {
                    md.push('\n');
                }
                for (png, caption) in &s.figures {
                    let _ = writeln!(md, "![{}]({png})\n", escape_cell(caption));
                    let _ = writeln!(md, "*{caption}* ([SVG]({}))\n", png.replace(".png", ".svg"));
                }
                if !o.logs.is_empty() {
                    let logs: Vec<String> = o.logs.iter().map(|l| format!("[`{l}`]({l})")).collect();
                    let _ = writeln!(md, "Logs: {}\n", logs.join(", "));
                }
            }
        }
    }
    md
}
