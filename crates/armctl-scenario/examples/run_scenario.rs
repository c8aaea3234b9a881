//! Runs a scenario file and prints its summary: the library path the CLI's
//! `armctl run` and the reproduce harness use.
//!
//! `cargo run -p armctl-scenario --example run_scenario -- examples/puma560_computed_torque.toml`

use armctl_scenario as scenario;

fn main() {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/puma560_computed_torque.toml"
        )
        .to_string()
    });
    let loaded = match scenario::load(&path) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    match scenario::run(&loaded) {
        Ok(out) => {
            let s = &out.summary;
            println!(
                "{}: status {}, {} samples, {} s simulated",
                s.name, s.status, s.samples, s.simulated_s
            );
            if let Some(e) = &s.error {
                println!("error: {e}");
            }
            for w in &s.warnings {
                println!("warning: {w}");
            }
            println!("max joint error per joint: {:?}", s.all.max_error_per_joint);
            println!(
                "RMS hand error {:.3e} m, max {:.3e} m, final {:.3e} m",
                s.all.rms_hand_error_m, s.all.max_hand_error_m, s.all.final_hand_error_m
            );
            println!("saturated fraction {:.3}", s.all.saturated_fraction);
        }
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
