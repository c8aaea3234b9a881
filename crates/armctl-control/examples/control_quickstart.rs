//! Two controllers in a few lines each:
//!
//! 1. Li–Han (14) with the nonlinear gain (18) regulating the Li–Han 3-DOF
//!    arm to a Cartesian point, printing the tip error and the Lyapunov
//!    function (15) as it falls (the arm is integrated here with RK4 over
//!    `armctl_dynamics::aba`; `armctl-sim` has the full runner).
//! 2. The guarded Koivo–Guo SISO STC (22)–(24) learning an unknown
//!    first-order-plus-delay velocity plant of the form (22).
//!
//! Run: `cargo run -p armctl-control --example control_quickstart --release`

use armctl_control::{
    Controller, LiHanConfig, LiHanController, LiHanGain, Measurement, Reference, SisoStc, SisoStcConfig,
};
use armctl_dynamics::{self as dynamics, robots};
use armctl_trajectory::{CartesianSample, JointSample};
use nalgebra::{DVector, Vector3};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // --- 1. Li–Han Cartesian regulation -------------------------------
    let model = robots::li_han_3dof();
    let n = model.nv();
    let target = CartesianSample::at_rest(Vector3::new(0.45, 0.25, 0.2));
    let config = LiHanConfig::position(1e-3, LiHanGain::PAPER_NONLINEAR, vec![6.0, 6.0, 2.0]);
    let mut li_han = LiHanController::new(model.clone(), config)?;
    let reference = Reference {
        joint: None,
        cartesian: Some(target),
    };
    let mut data = model.data();
    let mut m = Measurement {
        t: 0.0,
        q: DVector::from_column_slice(&[0.0, 0.4, -0.8]),
        qd: DVector::zeros(n),
    };
    let mut tau = vec![0.0; n];
    let h = 1e-3;
    println!(
        "Li–Han (14)+(18) on li_han_3dof, target {:?} m",
        target.position.as_slice()
    );
    println!("{:>6} {:>12} {:>12}", "t (s)", "|dX| (m)", "V (J)");
    for k in 0..3000 {
        // RK4 with the continuous law evaluated at each stage.
        let f = |q: &DVector<f64>,
                 qd: &DVector<f64>,
                 c: &mut LiHanController,
                 d: &mut dynamics::Data,
                 tau: &mut [f64]| {
            let meas = Measurement {
                t: 0.0,
                q: q.clone(),
                qd: qd.clone(),
            };
            c.step(&meas, &reference, tau).expect("step");
            dynamics::aba(&model, d, q.as_slice(), qd.as_slice(), tau)
                .expect("aba")
                .clone()
        };
        let (q0, v0) = (m.q.clone(), m.qd.clone());
        let a1 = f(&q0, &v0, &mut li_han, &mut data, &mut tau);
        let (q2, v2) = (&q0 + &v0 * (h / 2.0), &v0 + &a1 * (h / 2.0));
        let a2 = f(&q2, &v2, &mut li_han, &mut data, &mut tau);
        let (q3, v3) = (&q0 + &v2 * (h / 2.0), &v0 + &a2 * (h / 2.0));
        let a3 = f(&q3, &v3, &mut li_han, &mut data, &mut tau);
        let (q4, v4) = (&q0 + &v3 * h, &v0 + &a3 * h);
        let a4 = f(&q4, &v4, &mut li_han, &mut data, &mut tau);
        m.q = &q0 + (&v0 + &v2 * 2.0 + &v3 * 2.0 + &v4) * (h / 6.0);
        m.qd = &v0 + (&a1 + &a2 * 2.0 + &a3 * 2.0 + &a4) * (h / 6.0);
        m.t += h;
        if k % 500 == 0 {
            // ΔX of the last RK4 stage, V at the new state.
            let v = li_han.lyapunov(m.q.as_slice(), m.qd.as_slice(), &target)?;
            let err = li_han.last_error().fixed_rows::<3>(0).norm();
            println!("{:>6.2} {:>12.3e} {:>12.4e}", m.t, err, v.total());
        }
    }

    // --- 2. Koivo–Guo SISO self-tuning control --------------------------
    // Unknown plant (22): v(k) = 0.6 v(k−2) + 0.15 u(k−1) + 0.05 u(k−2) − 0.2.
    let t = 0.016;
    let mut stc = SisoStc::new(1, SisoStcConfig::guarded(t, 1))?;
    let (mut y, mut v, mut v1, mut u1) = (0.0, 0.0, 0.0, 0.0);
    let mut cmd = [0.0];
    println!("\nKoivo–Guo SISO STC (guarded) on v(k) = 0.6 v(k−2) + 0.15 u(k−1) + 0.05 u(k−2) − 0.2");
    println!(
        "{:>6} {:>10} {:>10} {:>34}",
        "t (s)", "y_d", "y", "θ̂ = [a², b⁰, b¹, h]"
    );
    for k in 0..=1000 {
        let tk = k as f64 * t;
        let mut js = JointSample::zeros(1);
        js.q[0] = (0.5 * tk).sin();
        js.qd[0] = 0.5 * (0.5 * tk).cos();
        js.qdd[0] = -0.25 * (0.5 * tk).sin();
        let r = Reference {
            joint: Some(js),
            cartesian: None,
        };
        let meas = Measurement {
            t: tk,
            q: DVector::from_element(1, y),
            qd: DVector::from_element(1, v),
        };
        stc.step(&meas, &r, &mut cmd)?;
        if k % 200 == 0 {
            let th = stc.estimate(0).unwrap_or_default();
            println!(
                "{:>6.2} {:>10.4} {:>10.4}   [{:.3}, {:.3}, {:.3}, {:.3}]",
                tk,
                (0.5 * tk).sin(),
                y,
                th[0],
                th[1],
                th[2],
                th[3]
            );
        }
        let vn = 0.6 * v1 + 0.15 * cmd[0] + 0.05 * u1 - 0.2;
        v1 = v;
        u1 = cmd[0];
        v = vn;
        y += t * v;
    }
    Ok(())
}
