//! Sizes the Stanford arm's DC drives for the Koivo–Guo line and checks the
//! shipped preset against it.
//!
//! The line (0.6 s, triangular speed, 84° hand turn) is converted to joint
//! references by IK; the rigid-body torque it needs is computed with the
//! worst-case 4 lb payload; the armature voltage at every 2.5 ms step is
//! `V = R/(G K_t)·(τ + G² J_m q̈ + G² B q̇ + G T_c sgn q̇) + K_e G q̇`.
//! Design rule (docs/sim.md): for the chosen gear ratio G, rotor and
//! friction class, set `K_e G` so the peak back-EMF is 20 V, then raise R
//! until the peak total voltage is 40/1.5 = 26.7 V (so ±40 V covers 1.5×
//! the demand). Prints the derived table and, for the shipped
//! `presets::STANFORD_TABLE`, the peak voltage and the margin 40 V / peak.
//!
//! `cargo run -p armctl-sim --release --example stanford_drive_sizing`

use armctl_dynamics::robots;
use armctl_sim::drive::{presets, sizing};

fn main() {
    let demand = sizing::koivo_guo_line_demand().expect("IK of the Koivo–Guo line");
    for w in &demand.warnings {
        println!("warning: {w}");
    }
    let n = robots::stanford().nv();
    println!("| joint | peak q̇ | peak q̈ | peak τ rigid body (4 lb) |");
    println!("|---|---|---|---|");
    for i in 0..n {
        let (qd, qdd, tau) = demand.peaks(i);
        println!("| {} | {qd:.3} | {qdd:.1} | {tau:.1} |", i + 1);
    }
    println!("\nderived table [K_t = K_e, R, G, J_m, B_m, T_c]:");
    for i in 0..n {
        let row = sizing::derive_row(&demand, i, presets::STANFORD_CLASS[i]);
        println!(
            "    [{:.6e}, {:.6e}, {}, {:e}, {:e}, {:e}],",
            row[0], row[1], row[2], row[3], row[4], row[5]
        );
    }
    println!("\nshipped preset:");
    println!(
        "| joint | K_t = K_e | R (Ω) | G | peak back-EMF (V) | peak V (V) | 40 V / peak | peak current (A) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let motors = presets::stanford();
    for (i, motor) in motors.iter().enumerate() {
        let p = sizing::peak_voltage(&demand, i, motor);
        println!(
            "| {} | {:.4} | {:.4} | {} | {:.1} | {:.1} | {:.2} | {:.0} |",
            i + 1,
            motor.torque_constant,
            motor.resistance,
            motor.gear_ratio,
            p.back_emf,
            p.total,
            40.0 / p.total,
            p.current
        );
    }
}
