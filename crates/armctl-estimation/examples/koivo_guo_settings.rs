//! Koivo–Guo's paper settings on data from a known model of the form (22),
//! with noise, tracking a parameter jump (a payload change), then an idle
//! phase where the literal update's covariance explodes and the guarded one
//! does not.
//!
//! Run: `cargo run -p armctl-estimation --example koivo_guo_settings`
//!
//! Model (22): v(k) = a² v(k−2) + b⁰ u(k−1) + b¹ u(k−2) + h + e(k),
//! θ = [a², b⁰, b¹, h], φ(k−1) = [v(k−2), u(k−1), u(k−2), 1].
//! Settings (Example 1): μ = 0.95, P(0) = 10⁴ I, θ̂(0) = [1, 0, 0, 0].

use armctl_estimation::{FixedRls, FixedUdRls, Guards, ParamBound, RecursiveEstimator, UpdateStatus};

fn main() -> Result<(), armctl_estimation::EstimationError> {
    const MU: f64 = 0.95;
    const P0: f64 = 1e4;
    const THETA0: [f64; 4] = [1.0, 0.0, 0.0, 0.0];
    const SIGMA: f64 = 0.005; // rad/s, cf. the paper's 0.005 rad measurement noise
    let before = [0.6, 0.8, 0.3, 0.05];
    let after = [0.5, 1.2, 0.2, -0.1]; // "payload" change at k = 600
    let (n_excited, n_idle) = (1200usize, 20_000usize);

    let mut guarded = FixedRls::<4>::from_array(MU, THETA0, P0, Guards::default())?;
    let mut ud = FixedUdRls::<4>::from_array(MU, THETA0, P0, Guards::default())?;
    let mut directional = FixedUdRls::<4>::from_array(MU, THETA0, P0, Guards::directional())?;
    let mut literal = FixedRls::<4>::from_array(MU, THETA0, P0, Guards::none())?;
    // The STC needs b̂⁰ away from zero with its known sign (docs/papers.md, "Hazards").
    guarded.set_bound(1, ParamBound::at_least(0.05))?;
    ud.set_bound(1, ParamBound::at_least(0.05))?;
    directional.set_bound(1, ParamBound::at_least(0.05))?;

    let mut rng = armctl_rng::Rng::seed_from_u64(0x5EED_1983);
    let (mut v1, mut v2, mut u1, mut u2) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    println!("Koivo-Guo (22), mu = {MU}, P(0) = {P0:e} I, theta0 = {THETA0:?}, noise sigma = {SIGMA}");
    println!("true theta = {before:?} for k < 600, {after:?} after\n");
    println!(
        "{:>6}  {:>34}  {:>34}  {:>34}  {:>9}",
        "k", "default guards [a2 b0 b1 h]", "directional (UD)", "literal Guards::none", "tr P lit."
    );
    let mut first_breakdown = None;
    let err = |t: &[f64]| {
        t.iter()
            .zip(after)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f64, f64::max)
    };
    let mut at_end_of_excitation = [0.0; 4];
    for k in 0..n_excited + n_idle {
        let truth = if k < 600 { before } else { after };
        // Excitation: a square wave plus a small random component; then idle.
        let u = if k < n_excited {
            (if (k / 15) % 2 == 0 { 1.0 } else { -1.0 }) + 0.3 * rng.standard_normal()
        } else {
            0.0
        };
        let phi = [v2, u1, u2, 1.0];
        let v = truth.iter().zip(phi).map(|(a, b)| a * b).sum::<f64>() + SIGMA * rng.standard_normal();
        guarded.update(&phi, v)?;
        ud.update(&phi, v)?;
        directional.update(&phi, v)?;
        let status = literal.update(&phi, v)?;
        if status != UpdateStatus::Applied && first_breakdown.is_none() {
            first_breakdown = Some((k, status));
        }
        if k % 100 == 0 && k <= n_excited || k % 4000 == 0 || k == n_excited + n_idle - 1 {
            let f = |t: &[f64]| format!("[{:7.4} {:7.4} {:7.4} {:7.4}]", t[0], t[1], t[2], t[3]);
            println!(
                "{k:>6}  {:>34}  {:>34}  {:>34}  {:>9.2e}",
                f(guarded.parameters()),
                f(directional.parameters()),
                f(literal.parameters()),
                literal.covariance_trace()
            );
        }
        (v2, v1, u2, u1) = (v1, v, u1, u);
        if k == n_excited - 1 {
            at_end_of_excitation = [
                err(guarded.parameters()),
                err(ud.parameters()),
                err(directional.parameters()),
                err(literal.parameters()),
            ];
            println!("--- idle from here: u = 0, the joint comes to rest (poor excitation) ---");
        }
    }
    println!();
    println!("max |theta_hat - theta_true|   default   UD(default)  directional  literal");
    let row = |name: &str, e: [f64; 4]| {
        println!(
            "{name:<29} {:.2e}  {:.2e}     {:.2e}     {:.2e}",
            e[0], e[1], e[2], e[3]
        );
    };
    row("end of excitation", at_end_of_excitation);
    row(
        "end of idle phase",
        [
            err(guarded.parameters()),
            err(ud.parameters()),
            err(directional.parameters()),
            err(literal.parameters()),
        ],
    );
    println!(
        "directional: tr P = {:.3e} at the end (P frozen while idle)",
        directional.covariance_trace()
    );
    println!(
        "guarded: tr P = {:.3e} (ceiling {:.1e}), ceiling hits {}, breakdowns {}",
        guarded.covariance_trace(),
        guarded.trace_ceiling(),
        guarded.stats().ceiling_hits,
        guarded.stats().breakdowns
    );
    match first_breakdown {
        Some((k, status)) => println!(
            "literal (Guards::none): tr P grew like mu^-k and overflowed at k = {k} \
             ({:.0} s at T = 16 ms): {status:?}; {} samples refused since",
            (k - n_excited) as f64 * 0.016,
            literal.stats().breakdowns
        ),
        None => println!("literal: no overflow within the run"),
    }
    Ok(())
}
