//! `armctl inspect --model M [--tip LINK]`: prints a model as a human-readable
//! report — its joints (name, type, axis, parent body, limits), the bodies
//! they move with masses and centres of mass, total mass, the tip frame,
//! gravity, and every warning the loader raised (for example a link without
//! `<inertial>` treated as massless).

use std::fmt::Write as _;

use armctl_dynamics::{JointType, Model};

use crate::dynamics_cmd::{load_model, ModelArgs};
use crate::CliError;

/// Arguments of `armctl inspect`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    armctl inspect --model puma560\n  \
    armctl inspect --model robot.urdf --tip tool0\n  \
    xacro robot.xacro | armctl inspect --model -")]
pub struct InspectArgs {
    #[command(flatten)]
    model: ModelArgs,
}

/// Runs the subcommand.
pub fn main(args: InspectArgs) -> Result<(), CliError> {
    let model = load_model(&args.model)?;
    crate::io::print(&report(&model))
}

fn fmt_limit(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else if x > 0.0 {
        "inf".to_string()
    } else {
        "-inf".to_string()
    }
}

fn fmt_vec(v: &nalgebra::Vector3<f64>) -> String {
    format!("({:.4}, {:.4}, {:.4})", v.x, v.y, v.z)
}

/// The full report, one item per line.
pub(crate) fn report(model: &Model) -> String {
    let mut s = String::new();
    let bodies = model.body_names();
    let body_of = |parent: Option<usize>| match parent {
        Some(j) => bodies.get(j).cloned().unwrap_or_else(|| format!("#{j}")),
        None => "base".to_string(),
    };
    let _ = writeln!(s, "model: {}", model.name());
    let _ = writeln!(
        s,
        "joints: {} (nq = nv = {}; revolute limits in rad, rad/s, N m; prismatic in m, m/s, N)",
        model.joints().len(),
        model.nv()
    );
    let _ = writeln!(
        s,
        "  {:>2}  {:<24} {:<10} {:<26} {:<22} {:>9} {:>9} {:>9} {:>9}",
        "#", "joint", "type", "axis (joint frame)", "parent body", "lower", "upper", "velocity", "effort"
    );
    for (i, j) in model.joints().iter().enumerate() {
        let (kind, axis) = match j.joint_type {
            JointType::Revolute { axis } => {
                let unbounded = !j.limits.lower.is_finite() && !j.limits.upper.is_finite();
                (if unbounded { "continuous" } else { "revolute" }, axis)
            }
            JointType::Prismatic { axis } => ("prismatic", axis),
        };
        let _ = writeln!(
            s,
            "  {:>2}  {:<24} {:<10} {:<26} {:<22} {:>9} {:>9} {:>9} {:>9}",
            i,
            j.name,
            kind,
            fmt_vec(&axis),
            body_of(j.parent),
            fmt_limit(j.limits.lower),
            fmt_limit(j.limits.upper),
            fmt_limit(j.limits.velocity),
            fmt_limit(j.limits.effort),
        );
    }
    let _ = writeln!(s, "bodies (moved by each joint, fixed children merged):");
    let _ = writeln!(
        s,
        "  {:>2}  {:<24} {:>10}  {:<28} principal inertia about COM (kg m^2)",
        "#", "body", "mass (kg)", "centre of mass (m, body)"
    );
    for (i, j) in model.joints().iter().enumerate() {
        let mut eig: Vec<f64> = nalgebra::SymmetricEigen::new(j.inertia.inertia_com)
            .eigenvalues
            .iter()
            .copied()
            .collect();
        eig.sort_by(f64::total_cmp);
        let _ = writeln!(
            s,
            "  {:>2}  {:<24} {:>10.4}  {:<28} {:.4e}, {:.4e}, {:.4e}",
            i,
            body_of(Some(i)),
            j.inertia.mass,
            fmt_vec(&j.inertia.com),
            eig[0],
            eig[1],
            eig[2],
        );
    }
    let _ = writeln!(
        s,
        "base: {:.4} kg (fixed to the world, not in the dynamics)",
        model.base_inertia().mass
    );
    let _ = writeln!(
        s,
        "total mass: {:.4} kg (moving {:.4} kg)",
        model.total_mass(),
        model.moving_mass()
    );
    let tip = model.tip();
    match model.frames().get(tip) {
        Some(f) => {
            let _ = writeln!(s, "tip: {} (on body {})", f.name, body_of(f.parent));
        }
        None => {
            let _ = writeln!(s, "tip: frame #{tip}");
        }
    }
    let g = model.gravity();
    let _ = writeln!(s, "gravity: ({}, {}, {}) m/s^2", g.x, g.y, g.z);
    let names: Vec<&str> = model.frames().iter().map(|f| f.name.as_str()).collect();
    let _ = writeln!(s, "frames ({}): {}", names.len(), names.join(", "));
    if model.warnings().is_empty() {
        let _ = writeln!(s, "warnings: none");
    } else {
        let _ = writeln!(s, "warnings ({}):", model.warnings().len());
        for w in model.warnings() {
            let _ = writeln!(s, "  - {w}");
        }
    }
    s
}
