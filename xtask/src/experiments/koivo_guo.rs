//! Koivo–Guo experiments: the Stanford arm behind voltage-driven DC motors,
//! SISO and block-MIMO self-tuning control on the paper's two hand paths.

use super::Method;
use crate::model::{Ctx, Outcome, RunFailure};

fn pending(what: &str) -> Result<Outcome, RunFailure> {
    Err(RunFailure(format!(
        "{what}: not wired yet (waiting for armctl_sim::scenario)"
    )))
}

/// `koivo_guo_line` and its baselines.
pub fn line(_ctx: &Ctx, _m: Method) -> Result<Outcome, RunFailure> {
    pending("koivo_guo_line")
}
/// `koivo_guo_circle` and its baselines.
pub fn circle(_ctx: &Ctx, _m: Method) -> Result<Outcome, RunFailure> {
    pending("koivo_guo_circle")
}
/// `koivo_guo_line_literal`.
pub fn line_literal(_ctx: &Ctx) -> Result<Outcome, RunFailure> {
    pending("koivo_guo_line_literal")
}
/// `koivo_guo_repeat`.
pub fn repeat(_ctx: &Ctx) -> Result<Outcome, RunFailure> {
    pending("koivo_guo_repeat")
}
/// `koivo_guo_payload`.
pub fn payload(_ctx: &Ctx) -> Result<Outcome, RunFailure> {
    pending("koivo_guo_payload")
}
/// `koivo_guo_mimo_line`.
pub fn mimo_line(_ctx: &Ctx) -> Result<Outcome, RunFailure> {
    pending("koivo_guo_mimo_line")
}
/// `koivo_guo_mimo_circle`.
pub fn mimo_circle(_ctx: &Ctx) -> Result<Outcome, RunFailure> {
    pending("koivo_guo_mimo_circle")
}
/// `koivo_guo_period_sweep`.
pub fn period_sweep(_ctx: &Ctx) -> Result<Outcome, RunFailure> {
    pending("koivo_guo_period_sweep")
}
