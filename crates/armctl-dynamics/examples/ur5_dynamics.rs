//! Load the UR5 (the URDF embedded in the library, `robots::ur5()`; any
//! URDF file loads the same way with `Model::from_urdf_file`), then compute — allocation-free on one
//! preallocated workspace — the tip pose and Jacobian, M(q), g(q), C(q, q̇)q̇,
//! inverse and forward dynamics.
//!
//! Run: `cargo run -p armctl-dynamics --example ur5_dynamics`

use armctl_dynamics::{
    aba, coriolis_times_qd, crba, frame_jacobian, frame_pose, frame_position_jacobian, gravity, rnea,
    ReferenceFrame,
};

/// `[a, b, c]` with four decimals.
fn fmt(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
    format!("[{}]", parts.join(", "))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = armctl_dynamics::robots::ur5().with_tip("tool0")?;
    println!(
        "{}: {} joints, moving mass {:.3} kg, tip '{}'",
        model.name(),
        model.nv(),
        model.moving_mass(),
        model.frames()[model.tip()].name
    );
    for w in model.warnings() {
        println!("  note: {w}");
    }
    let mut data = model.data();
    let q = [0.3, -1.2, 1.5, -0.4, 1.1, 0.2]; // rad
    let qd = [0.5, -0.2, 0.3, 0.1, -0.4, 0.2]; // rad/s
    let qdd = [0.0; 6];

    let jac = frame_jacobian(&model, &mut data, &q, model.tip(), ReferenceFrame::WorldAligned)?;
    println!("tip Jacobian (rows v; ω, world axes):{jac:.4}");
    let pose = frame_pose(&model, &data, model.tip())?;
    println!("tip position: {} m", fmt(pose.translation.vector.as_slice()));
    let (p, jp) = frame_position_jacobian(&model, &mut data, &q, model.tip())?;
    println!("position {} m and its 3×6 Jacobian:{jp:.4}", fmt(p.as_slice()));

    let m = crba(&model, &mut data, &q)?;
    println!("M(q):{m:.4}");
    let g = gravity(&model, &mut data, &q)?;
    println!("g(q): {} N m", fmt(g.as_slice()));
    let c = coriolis_times_qd(&model, &mut data, &q, &qd)?;
    println!("C(q, q̇) q̇: {} N m", fmt(c.as_slice()));
    let tau = rnea(&model, &mut data, &q, &qd, &qdd)?.clone();
    println!("τ for q̈ = 0: {} N m", fmt(tau.as_slice()));
    let back = aba(&model, &mut data, &q, &qd, tau.as_slice())?;
    println!("ABA of that τ (≈ 0): {:.2e}", back.amax());
    Ok(())
}
