//! Draws a two-panel figure (joint 3 and joint 4, actual against nominal, as
//! in Koivo–Guo Fig. 3) and a log-scale error plot, as PNG and SVG.
//!
//! `cargo run -p armctl-plot --example joints -- [OUT_DIR]` (default: the
//! system temporary directory).

use armctl_plot::{Figure, Panel, PlotError, Series};
use std::path::PathBuf;

fn main() -> Result<(), PlotError> {
    let out = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    let t: Vec<f64> = (0..=1200).map(|i| i as f64 * 1e-3).collect();
    // A nominal move and a response that oscillates, then settles onto it.
    let nominal = |t: f64, a: f64| a * (1.0 - (std::f64::consts::PI * t.min(0.6) / 0.6).cos()) / 2.0;
    let actual = |t: f64, a: f64| nominal(t, a) + 0.2 * a * (-6.0 * t).exp() * (40.0 * t).sin();
    let panel = |name: &str, unit: &str, a: f64| {
        Panel::new(format!("{name} ({unit})"))
            .title(name.to_string())
            .series(Series::new(
                "actual",
                t.clone(),
                t.iter().map(|&t| actual(t, a)).collect(),
            ))
            .series(Series::new("nominal", t.clone(), t.iter().map(|&t| nominal(t, a)).collect()).dashed())
    };
    let fig = Figure::new("Joints 3 and 4: actual vs nominal", "time (s)")
        .panel(panel("joint 3", "m", 0.12))
        .panel(panel("joint 4", "rad", 1.1));
    fig.save_png(out.join("joints.png"))?;
    fig.save_svg(out.join("joints.svg"))?;

    let err: Vec<f64> = t.iter().map(|&t| 1e-3 + 0.2 * (-6.0 * t).exp()).collect();
    let log = Figure::new("Tracking error", "time (s)").panel(
        Panel::new("|error| (m)")
            .log_y()
            .series(Series::new("hand error", t.clone(), err)),
    );
    log.save_png(out.join("error_log.png"))?;
    println!("wrote {}", out.join("joints.png").display());
    Ok(())
}
