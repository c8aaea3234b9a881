//! The trace ceiling of `Guards::default()` makes each capped step an exact
//! RLS update, Koivo–Guo (11)–(12), with the reported forgetting factor
//! μ_eff: P(k) = [P − ggᵀ/(μ_eff + r)]/μ_eff, θ̂(k) = θ̂ + P(k)φ e, and
//! tr P(k) equals the ceiling. Checked against a hand computation
//! (P(0) = I, μ = 0.5, φ = [1, 0]: μ_eff = 1/√2) and against the textbook
//! formula on a generic capped step, in both the covariance and UD forms.

use armctl_estimation::{FixedRls, FixedUdRls, Guards, RecursiveEstimator};
use nalgebra::{Matrix3, Vector3};

#[test]
fn capped_step_is_exact_rls_with_the_reported_forgetting_factor_hand_case() {
    // tr P(0) = 2 = ceiling; T = 2, g = [1, 0], r = 1, ‖g‖² = 1:
    // 2 μ² + 0·μ + (1 − 2) = 0 ⇒ μ_eff = 1/√2 (the old rule gave 2/3).
    let mut cov = FixedRls::<2>::from_array(0.5, [0.0, 0.0], 1.0, Guards::default()).unwrap();
    let mut ud = FixedUdRls::<2>::from_array(0.5, [0.0, 0.0], 1.0, Guards::default()).unwrap();
    cov.update(&[1.0, 0.0], 3.0).unwrap();
    ud.update(&[1.0, 0.0], 3.0).unwrap();
    let (rc, ru) = (cov.last_report().unwrap(), ud.last_report().unwrap());
    let mu = std::f64::consts::FRAC_1_SQRT_2;
    for rep in [rc, ru] {
        assert!(rep.ceiling_active);
        assert!(
            (rep.effective_forgetting - mu).abs() < 1e-15,
            "{}",
            rep.effective_forgetting
        );
    }
    // P(k) = diag(1 − 1/(μ+1), 1)/μ, θ̂ = P(k)φ · 3 = [3/(μ+1), 0].
    let p00 = (1.0 - 1.0 / (mu + 1.0)) / mu;
    let p11 = 1.0 / mu;
    assert!((cov.covariance()[(0, 0)] - p00).abs() < 1e-15);
    assert!((cov.covariance()[(1, 1)] - p11).abs() < 1e-15);
    assert!((p00 + p11 - 2.0).abs() < 1e-15, "tr P(k) on the ceiling");
    for th in [cov.parameters(), ud.parameters()] {
        assert!((th[0] - 3.0 / (mu + 1.0)).abs() < 1e-14, "{th:?}");
        assert!(th[1].abs() < 1e-15);
    }
    let pu = ud.covariance();
    assert!((pu[(0, 0)] - p00).abs() < 1e-14 && (pu[(1, 1)] - p11).abs() < 1e-14);
}

#[test]
fn capped_steps_match_the_textbook_update_with_mu_eff() {
    let mut est = FixedRls::<3>::from_array(0.9, [0.1, -0.2, 0.3], 10.0, Guards::default()).unwrap();
    let mut ud = FixedUdRls::<3>::from_array(0.9, [0.1, -0.2, 0.3], 10.0, Guards::default()).unwrap();
    let ceiling = 30.0;
    let mut capped = 0;
    for k in 0..400 {
        let x = k as f64;
        // Excitation mostly along one direction: the others forget up to the cap.
        let phi = [1.0 + 0.1 * (0.3 * x).sin(), 1e-3 * (0.7 * x).cos(), 0.0];
        let y = 0.5 * phi[0] - 0.2 * phi[1] + 0.01 * (1.3 * x).sin();
        let p = *est.covariance();
        let th = *est.theta();
        let f = Vector3::from(phi);
        est.update(&phi, y).unwrap();
        let rep = est.last_report().unwrap();
        ud.update(&phi, y).unwrap();
        let tr = est.covariance().trace();
        assert!(tr <= ceiling * (1.0 + 1e-12), "k = {k}: tr P = {tr}");
        if rep.ceiling_active {
            capped += 1;
            let m = rep.effective_forgetting;
            let g = p * f;
            let r = f.dot(&g);
            let want_p: Matrix3<f64> = (p - g * g.transpose() / (m + r)) / m;
            let e = y - th.dot(&f);
            let want_th = th + want_p * f * e;
            let dp = (est.covariance() - want_p).abs().max();
            assert!(dp <= 1e-12 * want_p.abs().max(), "k = {k}: P off by {dp}");
            assert!((est.theta() - want_th).abs().max() < 1e-10, "k = {k}: θ̂");
            assert!((tr - ceiling).abs() <= 1e-9 * ceiling, "k = {k}: on the ceiling");
        }
        let dud = (ud.covariance() - est.covariance()).abs().max();
        assert!(dud <= 1e-9 * ceiling, "k = {k}: UD vs covariance {dud}");
    }
    assert!(
        capped > 100,
        "the ceiling must be exercised ({capped} capped steps)"
    );
}
