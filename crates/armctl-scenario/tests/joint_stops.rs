//! `[plant] joint_stops` in scenarios. Off by default: a scenario without
//! it gives, bit for bit, the log it gave before stops existed (the digest
//! was recorded from this scenario on the commit before the stop model
//! landed, main 8dda66f; a change means the default plant changed). The
//! digest also covers the warnings' text. Re-recorded twice in session 4
//! (arch4), each time for a stated cause and nothing else: (1) the
//! simulated-state warning switched to joints from 0 — the log part was
//! checked unchanged by hashing the new warnings renumbered to the old
//! text, which gave the old digest 0x4689d34ec131e3d9; (2) the plant moved
//! from CRBA + Cholesky to ABA with the rotors as armature, a round-off
//! change for this geared PUMA (the reproduce summary moved by at most
//! 3.6e-11 relative, docs/decisions.md); that digest was 0xbf2df8662b165c3c. On, it
//! holds a joint commanded past its limit near the limit; an unknown key
//! inside it is refused with file:line:col, a bad value with the key.

use armctl_scenario::{build, error_chain, load_str, run};
use std::path::Path;

/// A PUMA 560 PD run whose target puts joint 5 beyond its ±100° limit, so
/// the unstopped plant does leave its limits (and the monitor says so).
pub const BEYOND: &str = r#"
seed = 3
[robot]
model = "puma560"
[plant]
dt_s = 0.0025
[plant.drive]
motors = "puma560"
[plant.sensors]
position_sigma_revolute_rad = 0.001
velocity_sigma_revolute_rad_s = 0.002
[controller]
kind = "pd_gravity"
period_s = 0.01
kp = [200, 200, 200, 20, 20, 20]
kv = [20, 20, 20, 2, 2, 2]

[reference]
kind = "joint_quintic"
q_start = [0, 0, 0, 0, 0, 0]
q_target = [0.3, -0.4, 0.5, 0.2, 2.0, -0.2]
duration_s = 0.5
hold = 0.5
"#;

/// FNV-1a over the bits of every logged number, the warnings and the
/// joint-limit violations of the summary.
fn digest(text: &str) -> (u64, f64) {
    let out = run(&load_str(text, "t.toml", Path::new(".")).unwrap()).unwrap();
    assert!(out.is_ok(), "{:?}", out.summary.error);
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for b in bytes {
            h = (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3);
        }
    };
    for row in out.log.rows() {
        for x in row {
            eat(&x.to_bits().to_le_bytes());
        }
    }
    for w in &out.summary.warnings {
        eat(w.as_bytes());
    }
    for v in &out.summary.joint_limit_violation_per_joint {
        eat(&v.to_bits().to_le_bytes());
    }
    (h, out.summary.max_joint_limit_violation)
}

/// The warnings say what the plant does at a limit: without stops it does
/// not enforce them, with stops it holds the joint there. Joints from 0
/// (docs/decisions.md), named.
#[test]
fn the_limit_warnings_depend_on_the_joint_stops() {
    let warnings = |text: &str| {
        let out = run(&load_str(text, "t.toml", Path::new(".")).unwrap()).unwrap();
        out.summary.warnings
    };
    let free = warnings(BEYOND);
    assert_eq!(free.len(), 2, "{free:?}");
    assert!(free.iter().all(|w| w.contains("joint 4 `link5`")), "{free:?}");
    assert!(
        free.iter()
            .all(|w| w.ends_with("the plant does not enforce joint limits")),
        "{free:?}"
    );
    let stopped = warnings(&with_stops("{ stiffness = 2e4, damping = 100 }"));
    assert_eq!(stopped.len(), 2, "{stopped:?}");
    assert!(stopped
        .iter()
        .all(|w| w.contains("joint 4 `link5`") && w.contains("joint stops")));
    assert!(
        !stopped.iter().any(|w| w.contains("does not enforce")),
        "{stopped:?}"
    );
}

#[test]
fn without_joint_stops_the_log_is_bit_identical_to_before() {
    let (h, violation) = digest(BEYOND);
    // the unstopped wrist runs about 0.25 rad past its limit
    assert!(violation > 0.2, "violation {violation}");
    assert_eq!(h, GOLDEN, "digest {h:#018x}");
}

const GOLDEN: u64 = 0x42e7_9003_9006_542e;

fn with_stops(stops: &str) -> String {
    BEYOND.replacen(
        "dt_s = 0.0025",
        &format!("dt_s = 0.0025\njoint_stops = {stops}"),
        1,
    )
}

#[test]
fn a_scenario_with_joint_stops_holds_the_joint_near_its_limit() {
    let k = 2.0e4;
    let (h, violation) = digest(&with_stops(&format!("{{ stiffness = {k}, damping = 100 }}")));
    assert_ne!(h, GOLDEN);
    // PD on joint 5 pulls with kp·(2.0 − 1.745) ≈ 5.1 N m: static deflection
    // ≈ 2.5e-4 rad; the approach adds overshoot (≈ 1e-2 rad measured), but
    // the unstopped run's ≈ 0.25 rad is more than ten times that
    let (_, free) = digest(BEYOND);
    let static_deflection = 20.0 * (2.0 - 100f64.to_radians()) / k;
    assert!(violation > 0.5 * static_deflection, "violation {violation}");
    assert!(
        violation < 0.1 * free,
        "violation {violation}, without stops {free}"
    );
}

#[test]
fn an_unknown_key_inside_joint_stops_is_refused_with_its_position() {
    let text = with_stops("{ stiffness = 1e4, damping = 50, stifness = 1 }");
    let e = match load_str(&text, "t.toml", Path::new(".")) {
        Err(e) => error_chain(&e),
        Ok(l) => panic!("accepted; build gives {:?}", build(&l).err()),
    };
    assert!(e.contains("t.toml:7:48: unknown field `stifness`"), "{e}");
}

#[test]
fn bad_joint_stop_settings_name_the_key() {
    for (stops, what) in [
        ("{ stiffness = 0.0 }", "joint_stops.stiffness"),
        ("{ stiffness = 1e4, damping = -1.0 }", "joint_stops.damping"),
        ("{ stiffness = nan }", "joint_stops.stiffness"),
    ] {
        let l = load_str(&with_stops(stops), "t.toml", Path::new(".")).unwrap();
        let e = match build(&l) {
            Err(e) => error_chain(&e),
            Ok(_) => panic!("{stops}: accepted"),
        };
        assert!(
            e.contains("plant.joint_stops") && e.contains(what),
            "{stops}: {e}"
        );
    }
    // stiffness is required
    let e = match load_str(&with_stops("{ damping = 1.0 }"), "t.toml", Path::new(".")) {
        Err(e) => error_chain(&e),
        Ok(_) => panic!("accepted without stiffness"),
    };
    assert!(e.contains("t.toml:7:") && e.contains("stiffness"), "{e}");
}
