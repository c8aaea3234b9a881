//! Li–Han experiments: the transpose-Jacobian law (14) with constant and
//! nonlinear (18) gain on the 3-DOF arm and the PUMA 560.

use super::Method;
use crate::model::{Ctx, Outcome, RunFailure};

fn pending(what: &str) -> Result<Outcome, RunFailure> {
    Err(RunFailure(format!(
        "{what}: not wired yet (waiting for armctl_sim::scenario)"
    )))
}

/// `li_han_3dof_curve` and its baselines.
pub fn curve_3dof(_ctx: &Ctx, _m: Method) -> Result<Outcome, RunFailure> {
    pending("li_han_3dof_curve")
}
/// `li_han_3dof_speed_sweep`.
pub fn speed_sweep_3dof(_ctx: &Ctx) -> Result<Outcome, RunFailure> {
    pending("li_han_3dof_speed_sweep")
}
/// `li_han_3dof_lines` and its baselines.
pub fn lines_3dof(_ctx: &Ctx, _m: Method) -> Result<Outcome, RunFailure> {
    pending("li_han_3dof_lines")
}
/// `li_han_3dof_triangle` and its baselines.
pub fn triangle_3dof(_ctx: &Ctx, _m: Method) -> Result<Outcome, RunFailure> {
    pending("li_han_3dof_triangle")
}
/// `li_han_3dof_moving_target` and its baselines.
pub fn moving_target_3dof(_ctx: &Ctx, _m: Method) -> Result<Outcome, RunFailure> {
    pending("li_han_3dof_moving_target")
}
/// `li_han_puma_curve17` and its baselines.
pub fn puma_curve17(_ctx: &Ctx, _m: Method) -> Result<Outcome, RunFailure> {
    pending("li_han_puma_curve17")
}
/// `li_han_puma_curve17_fast` and its baselines.
pub fn puma_curve17_fast(_ctx: &Ctx, _m: Method) -> Result<Outcome, RunFailure> {
    pending("li_han_puma_curve17_fast")
}
/// `li_han_puma_curve17_constant_gain`.
pub fn puma_curve17_constant_gain(_ctx: &Ctx) -> Result<Outcome, RunFailure> {
    pending("li_han_puma_curve17_constant_gain")
}
/// `li_han_puma_curve17_fast_constant_gain`.
pub fn puma_curve17_fast_constant_gain(_ctx: &Ctx) -> Result<Outcome, RunFailure> {
    pending("li_han_puma_curve17_fast_constant_gain")
}
