//! Shared helpers for the integration tests (included with `mod common;`).
#![allow(dead_code)]

use armctl_dynamics::Model;

/// UR5 with tip `tool0`.
pub fn ur5() -> Model {
    Model::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/ur5.urdf"))
        .unwrap()
        .with_tip("tool0")
        .unwrap()
}

/// Panda with tip `panda_hand`.
pub fn panda() -> Model {
    Model::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/panda.urdf"))
        .unwrap()
        .with_tip("panda_hand")
        .unwrap()
}

/// Max abs difference scaled by max(1, |reference|).
/// Scaled max error.
pub fn scaled_err(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    got.iter()
        .zip(want)
        .map(|(g, w)| (g - w).abs() / w.abs().max(1.0))
        .fold(0.0, f64::max)
}
