//! Slotine–Li: along closed-loop runs V = ½ sᵀ M s + ½ θ̃ᵀ Γ⁻¹ θ̃ never
//! increases beyond integration error, and V(t) − V(0) = −∫ sᵀ K_D s dt
//! (the proof's identity V̇ = −sᵀ K_D s); the sampled controller's step is
//! the law plus an Euler step of θ̂; the law equals its definition through
//! RNEA; bad settings are typed errors.
//!
//! Integration: as in `tests/lyapunov.rs` of the workspace, the
//! *continuous-time* closed loop (the setting of the proof) is integrated
//! with classical RK4 over `armctl_dynamics::aba`, the state being
//! (q, q̇, θ̂) and the law evaluated at every stage — a zero-order hold adds
//! an O(T) error the proof does not cover.
//!
//! Tolerance law: each step of size h is also taken as two steps of h/2;
//! δ_k = |V(x_h) − V(x_{h/2,h/2})| estimates V's local integration error.
//! The test asserts V(k+1) − V(k) ≤ 2 δ_k + 10⁻¹² (1 + V(k)), and the energy
//! balance |V(t_f) − V(0) + ∫ sᵀ K_D s| ≤ 10⁻³ ∫ sᵀ K_D s + 10⁻⁹ (1 + V(0))
//! (∫ by Simpson's rule on the half steps).
//!
//! Composite law (Slotine & Li 1989): the filter states H[Y_p], H[D] and
//! τ_f = H[τ] join the state and are integrated with it; the dissipation
//! is then sᵀ K_D s + κ |e|², e = W θ̂ − τ_f, and the same bounds apply.
#![allow(clippy::needless_range_loop)]

use armctl_control::{CompositeConfig, Controller, Measurement, Reference, SlotineLi, SlotineLiConfig};
use armctl_dynamics::{self as dynamics, robots, JointTerms, Model};
use armctl_trajectory::JointSample;
use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// A sinusoidal joint reference q_d = q0 + a sin(ω t + φ).
#[derive(Debug, Clone)]
struct Sine {
    q0: Vec<f64>,
    a: Vec<f64>,
    w: Vec<f64>,
    phase: Vec<f64>,
}

impl Sine {
    fn at(&self, t: f64, out: &mut JointSample) {
        for j in 0..self.q0.len() {
            let (s, c) = (self.w[j] * t + self.phase[j]).sin_cos();
            out.q[j] = self.q0[j] + self.a[j] * s;
            out.qd[j] = self.a[j] * self.w[j] * c;
            out.qdd[j] = -self.a[j] * self.w[j] * self.w[j] * s;
        }
    }
}

/// The continuous closed loop: plant `plant` (true θ), controller built on
/// another model (its initial θ̂).
struct Loop {
    plant: Model,
    data: dynamics::Data,
    controller: SlotineLi,
    truth: Vec<f64>,
    reference: Sine,
    r: JointSample,
    kd: Vec<f64>,
    tau: Vec<f64>,
    /// +1: the controller's θ̂̇; −1: the wrong-sign law (the failing check).
    sign: f64,
    /// Composite law: (a, κ) and scratch for Y_p, D, W.
    composite: Option<(f64, f64)>,
    /// Count κ |e|² in the dissipation (false: the failing check).
    count_prediction: bool,
    yp: DMatrix<f64>,
    direct: DMatrix<f64>,
    w: DMatrix<f64>,
    e: Vec<f64>,
}

#[derive(Clone)]
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    theta: Vec<f64>,
    /// Composite filter states, column-major: H[Y_p] (n·p), H[D] (n·p),
    /// τ_f (n); empty for the plain law.
    filt: Vec<f64>,
}

impl Loop {
    /// Y_p, D and W = a (Y_p − H[Y_p]) + H[D] at the state; τ_f's slice.
    fn regression<'x>(&mut self, a: f64, x: &'x State) -> &'x [f64] {
        self.controller
            .composite_signals(&x.q, &x.qd, &mut self.yp, &mut self.direct)
            .expect("signals");
        let np = self.yp.len();
        let (hp, rest) = x.filt.split_at(np);
        let (hd, tau_f) = rest.split_at(np);
        for i in 0..np {
            self.w.as_mut_slice()[i] = a * (self.yp.as_slice()[i] - hp[i]) + hd[i];
        }
        tau_f
    }

    fn deriv(&mut self, t: f64, x: &State) -> State {
        self.reference.at(t, &mut self.r);
        let mut theta_dot = vec![0.0; x.theta.len()];
        let mut filt = vec![0.0; x.filt.len()];
        if let Some((a, _)) = self.composite {
            let tau_f = self.regression(a, x);
            self.controller
                .composite_law(
                    &x.q,
                    &x.qd,
                    &self.r,
                    &x.theta,
                    &self.w,
                    tau_f,
                    &mut self.tau,
                    &mut theta_dot,
                    &mut self.e,
                )
                .expect("composite law");
            let np = self.yp.len();
            for i in 0..np {
                filt[i] = a * (self.yp.as_slice()[i] - x.filt[i]);
                filt[np + i] = a * (self.direct.as_slice()[i] - x.filt[np + i]);
            }
            for j in 0..self.tau.len() {
                filt[2 * np + j] = a * (self.tau[j] - x.filt[2 * np + j]);
            }
        } else {
            self.controller
                .law(&x.q, &x.qd, &self.r, &x.theta, &mut self.tau, &mut theta_dot)
                .expect("law");
        }
        let qdd = dynamics::aba(&self.plant, &mut self.data, &x.q, &x.qd, &self.tau)
            .expect("aba")
            .as_slice()
            .to_vec();
        theta_dot.iter_mut().for_each(|d| *d *= self.sign);
        State {
            q: x.qd.clone(),
            qd: qdd,
            theta: theta_dot,
            filt,
        }
    }

    fn rk4(&mut self, t: f64, x: &State, h: f64) -> State {
        let add = |x: &State, a: f64, k: &State| State {
            q: x.q.iter().zip(&k.q).map(|(x, k)| x + a * k).collect(),
            qd: x.qd.iter().zip(&k.qd).map(|(x, k)| x + a * k).collect(),
            theta: x.theta.iter().zip(&k.theta).map(|(x, k)| x + a * k).collect(),
            filt: x.filt.iter().zip(&k.filt).map(|(x, k)| x + a * k).collect(),
        };
        let k1 = self.deriv(t, x);
        let k2 = self.deriv(t + h / 2.0, &add(x, h / 2.0, &k1));
        let k3 = self.deriv(t + h / 2.0, &add(x, h / 2.0, &k2));
        let k4 = self.deriv(t + h, &add(x, h, &k3));
        let mut out = x.clone();
        for (i, o) in out.q.iter_mut().enumerate() {
            *o += h / 6.0 * (k1.q[i] + 2.0 * k2.q[i] + 2.0 * k3.q[i] + k4.q[i]);
        }
        for (i, o) in out.qd.iter_mut().enumerate() {
            *o += h / 6.0 * (k1.qd[i] + 2.0 * k2.qd[i] + 2.0 * k3.qd[i] + k4.qd[i]);
        }
        for (i, o) in out.theta.iter_mut().enumerate() {
            *o += h / 6.0 * (k1.theta[i] + 2.0 * k2.theta[i] + 2.0 * k3.theta[i] + k4.theta[i]);
        }
        for (i, o) in out.filt.iter_mut().enumerate() {
            *o += h / 6.0 * (k1.filt[i] + 2.0 * k2.filt[i] + 2.0 * k3.filt[i] + k4.filt[i]);
        }
        out
    }

    /// (V, sᵀ K_D s) at time t.
    fn v(&mut self, t: f64, x: &State) -> (f64, f64) {
        self.reference.at(t, &mut self.r);
        let truth = self.truth.clone();
        let v = self
            .controller
            .lyapunov(&x.q, &x.qd, &self.r, &x.theta, &truth)
            .expect("lyapunov");
        // s = ė + Λ e with the controller's Λ, recomputed here independently.
        let mut dissipation = 0.0;
        for j in 0..x.q.len() {
            let s = (x.qd[j] - self.r.qd[j]) + LAMBDA[j % LAMBDA.len()] * (x.q[j] - self.r.q[j]);
            dissipation += self.kd[j] * s * s;
        }
        // κ |e|², e = W θ̂ − τ_f recomputed from the state.
        if let (Some((a, kappa)), true) = (self.composite, self.count_prediction) {
            let tau_f = self.regression(a, x).to_vec();
            let e = &self.w * nalgebra::DVector::from_column_slice(&x.theta)
                - nalgebra::DVector::from_column_slice(&tau_f);
            dissipation += kappa * e.norm_squared();
        }
        (v, dissipation)
    }
}

const LAMBDA: [f64; 3] = [4.0, 6.0, 5.0];

fn lambda(n: usize) -> Vec<f64> {
    (0..n).map(|j| LAMBDA[j % LAMBDA.len()]).collect()
}

/// Runs the loop for `steps` RK4 steps of `h`; returns (largest excess of
/// ΔV over its tolerance, energy-balance residual, ∫ sᵀ K_D s, V(0)).
fn run(mut lp: Loop, x0: State, h: f64, steps: usize) -> (f64, f64, f64, f64) {
    let mut x = x0;
    let (v0, mut d_prev) = lp.v(0.0, &x);
    let mut v_prev = v0;
    let mut worst = f64::NEG_INFINITY;
    let mut dissipated = 0.0;
    for k in 0..steps {
        let t = k as f64 * h;
        let full = lp.rk4(t, &x, h);
        let mid = lp.rk4(t, &x, h / 2.0);
        let half = lp.rk4(t + h / 2.0, &mid, h / 2.0);
        let (v_full, _) = lp.v(t + h, &full);
        let (_, d_mid) = lp.v(t + h / 2.0, &mid);
        let (v_half, d_half) = lp.v(t + h, &half);
        let delta = (v_full - v_half).abs();
        let tol = 2.0 * delta + 1e-12 * (1.0 + v_prev);
        worst = worst.max((v_half - v_prev) - tol);
        dissipated += h / 6.0 * (d_prev + 4.0 * d_mid + d_half);
        x = half;
        v_prev = v_half;
        d_prev = d_half;
    }
    (worst, v_prev - v0 + dissipated, dissipated, v0)
}

fn robot(index: usize) -> Model {
    match index {
        0 => robots::planar_2r(1.0, 0.8, 2.0, 1.5),
        1 => robots::li_han_3dof(),
        _ => robots::puma560(),
    }
}

fn case(robot_index: usize, scale: f64, kd: f64, gamma: f64, seed: u64) -> (Loop, State) {
    composite_case(robot_index, scale, kd, gamma, seed, None)
}

/// `composite`: (a, κ_rel) with κ = κ_rel / Σ_c Γ_c |Y_c|² of the torque
/// regressor at the start (so κ Γ Wᵀ W is about κ_rel/s whatever the robot).
fn composite_case(
    robot_index: usize,
    scale: f64,
    kd: f64,
    gamma: f64,
    seed: u64,
    composite: Option<(f64, f64)>,
) -> (Loop, State) {
    let plant = robot(robot_index);
    let n = plant.nv();
    // K_D per joint = rate × M_jj(q = 0): the same closed-loop bandwidth on
    // every joint (the PUMA's wrist inertias are 10⁻³ of its shoulder's; a
    // uniform K_D would make the loop stiff for RK4).
    let mut d = plant.data();
    let m0 = dynamics::crba(&plant, &mut d, &vec![0.0; n]).unwrap().clone();
    let kd: Vec<f64> = (0..n).map(|j| kd * m0[(j, j)]).collect();
    let zeros = vec![0.0; n];
    let truth = JointTerms::NONE
        .parameters(&plant, &zeros, &zeros)
        .unwrap()
        .as_slice()
        .to_vec();
    // θ̂(0) = scale · π: every mass and inertia scaled, centres of mass kept.
    let initial: Vec<f64> = truth.iter().map(|p| scale * p).collect();
    let cfg = SlotineLiConfig {
        gamma: armctl_control::relative_gamma(&initial, n, gamma),
        initial: Some(initial),
        ..SlotineLiConfig::new(1e-3, lambda(n), kd.clone(), 0.0)
    };
    let gammas = cfg.gamma.clone();
    let mut controller = SlotineLi::new(plant.clone(), cfg.clone()).unwrap();
    let mut rng = armctl_rng::SplitMix64::new(seed);
    let mut next = || rng.uniform();
    let reference = Sine {
        q0: (0..n).map(|_| 0.6 * (next() - 0.5)).collect(),
        a: (0..n).map(|_| 0.2 + 0.3 * next()).collect(),
        w: (0..n).map(|_| 1.0 + 2.0 * next()).collect(),
        phase: (0..n).map(|_| 6.0 * next()).collect(),
    };
    let mut r = JointSample::zeros(n);
    reference.at(0.0, &mut r);
    let mut x0 = State {
        q: (0..n).map(|j| r.q[j] + 0.2 * (next() - 0.5)).collect(),
        qd: (0..n).map(|j| r.qd[j] + 0.4 * (next() - 0.5)).collect(),
        theta: controller.estimate().to_vec(),
        filt: Vec::new(),
    };
    let p = controller.n_params();
    let (mut yp, mut direct) = (DMatrix::zeros(n, p), DMatrix::zeros(n, p));
    let composite = composite.map(|(a, kappa_rel)| {
        let y = dynamics::torque_regressor(&plant, &mut d, &x0.q, &x0.qd, &vec![0.0; n]).unwrap();
        let scale: f64 = (0..p).map(|c| gammas[c] * y.column(c).norm_squared()).sum();
        let kappa = kappa_rel / scale;
        controller = SlotineLi::new(
            plant.clone(),
            SlotineLiConfig {
                composite: Some(CompositeConfig {
                    filter_bandwidth: a,
                    kappa,
                }),
                ..cfg.clone()
            },
        )
        .unwrap();
        // The filters start at rest except H[Y_p] = Y_p(0) (τ_f = W π exactly).
        controller
            .composite_signals(&x0.q, &x0.qd, &mut yp, &mut direct)
            .unwrap();
        x0.filt = yp.as_slice().to_vec();
        x0.filt.extend(std::iter::repeat_n(0.0, n * p + n));
        (a, kappa)
    });
    let lp = Loop {
        data: plant.data(),
        plant,
        controller,
        truth,
        reference,
        r,
        kd,
        tau: vec![0.0; n],
        sign: 1.0,
        composite,
        count_prediction: true,
        yp,
        direct,
        w: DMatrix::zeros(n, p),
        e: vec![0.0; n],
    };
    (lp, x0)
}

proptest! {
    #![proptest_config(Config {
        cases: 24,
        rng_seed: RngSeed::Fixed(0x5107_1e11),
        failure_persistence: None,
        ..Config::default()
    })]

    /// V never rises beyond twice RK4's own error estimate and its decrease
    /// is the dissipation ∫ sᵀ K_D s, for random robots, model errors
    /// (masses and inertias × 0.5–1.6), gains (Γ = `relative_gamma`, rate
    /// 0.01–1), references and initial errors.
    #[test]
    fn lyapunov_never_increases(
        robot_index in 0usize..3,
        scale in 0.5f64..1.6,
        kd in 2.0f64..30.0,
        gamma in 0.01f64..1.0,
        seed in any::<u64>(),
    ) {
        let (lp, x0) = case(robot_index, scale, kd, gamma, seed);
        let (worst, balance, dissipated, v0) = run(lp, x0, 2e-3, 400);
        prop_assert!(worst <= 0.0, "V rose beyond integration error by {worst:e}");
        prop_assert!(dissipated > 0.0);
        prop_assert!(
            balance.abs() <= 1e-3 * dissipated + 1e-9 * (1.0 + v0),
            "V(t) − V(0) + ∫ sᵀK_D s = {balance:e} (∫ = {dissipated:e})"
        );
    }
}

proptest! {
    #![proptest_config(Config {
        cases: 12,
        rng_seed: RngSeed::Fixed(0x000c_04b0_517e),
        failure_persistence: None,
        ..Config::default()
    })]

    /// The composite law (Slotine & Li 1989): the same V never rises beyond
    /// RK4's error and falls by ∫ sᵀK_D s + κ|e|², for random robots,
    /// model errors, gains, filter bandwidths a = 2–30 rad/s and
    /// κ = κ_rel / Σ Γ_c |Y_c|², κ_rel = 1–50.
    #[test]
    fn composite_lyapunov_never_increases(
        robot_index in 0usize..3,
        scale in 0.5f64..1.6,
        kd in 2.0f64..30.0,
        gamma in 0.01f64..1.0,
        a in 2.0f64..30.0,
        kappa_rel in 1.0f64..50.0,
        seed in any::<u64>(),
    ) {
        let (lp, x0) = composite_case(robot_index, scale, kd, gamma, seed, Some((a, kappa_rel)));
        let (worst, balance, dissipated, v0) = run(lp, x0, 2e-3, 400);
        prop_assert!(worst <= 0.0, "V rose beyond integration error by {worst:e}");
        prop_assert!(dissipated > 0.0);
        prop_assert!(
            balance.abs() <= 1e-3 * dissipated + 1e-9 * (1.0 + v0),
            "V(t) − V(0) + ∫ (sᵀK_D s + κ|e|²) = {balance:e} (∫ = {dissipated:e})"
        );
    }
}

/// Leaving κ |e|² out of the dissipation breaks the composite balance: the
/// prediction term really does the work the property credits it with.
#[test]
fn the_composite_term_dissipates() {
    let (lp, x0) = composite_case(2, 1.5, 10.0, 0.5, 11, Some((10.0, 30.0)));
    let (_, with, dissipated, _) = run(lp, x0, 2e-3, 200);
    assert!(with.abs() <= 1e-3 * dissipated, "{with:e} vs {dissipated:e}");
    let (mut lp, x0) = composite_case(2, 1.5, 10.0, 0.5, 11, Some((10.0, 30.0)));
    lp.count_prediction = false;
    let (_, without, tracking, _) = run(lp, x0, 2e-3, 200);
    assert!(
        without < -1e-2 * tracking,
        "V fell by only ∫ sᵀK_D s: {without:e} vs {tracking:e}"
    );
}

/// The sign of the adaptation matters: with θ̂̇ = +Γ Yᵀ s (a wrong law)
/// V̇ = −sᵀK_D s + 2 θ̃ᵀ Yᵀ s and the balance fails, so the property above can fail.
#[test]
fn a_wrong_adaptation_sign_breaks_the_property() {
    let (mut lp, x0) = case(2, 1.5, 10.0, 1e-3, 7);
    lp.sign = -1.0;
    let (_, balance, dissipated, _) = run(lp, x0, 2e-3, 20);
    assert!(
        balance.abs() > 1e-2 * dissipated,
        "balance {balance:e} vs ∫ {dissipated:e}"
    );
}

/// `step` = the law at θ̂(k), then θ̂(k+1) = θ̂(k) + T θ̂̇(k); the law's τ is
/// M q̈_r + C q̇_r + g − K_D s through the plant's own kernels when θ̂ = π.
#[test]
fn step_is_the_law_plus_an_euler_step_and_the_law_is_its_definition() {
    let plant = robots::puma560();
    let n = plant.nv();
    let t = 2e-3;
    let kd = vec![7.0; n];
    let cfg = SlotineLiConfig::new(t, lambda(n), kd.clone(), 0.3);
    let mut c = SlotineLi::new(plant.clone(), cfg).unwrap();
    let mut r = JointSample::zeros(n);
    for j in 0..n {
        r.q[j] = 0.1 * j as f64;
        r.qd[j] = 0.3 - 0.05 * j as f64;
        r.qdd[j] = -0.4 + 0.1 * j as f64;
    }
    let mut m = Measurement::zeros(n);
    for j in 0..n {
        m.q[j] = r.q[j] + 0.05 * (j as f64 - 2.0);
        m.qd[j] = r.qd[j] - 0.1;
    }
    let theta0 = c.estimate().to_vec();
    let (mut tau_law, mut rate) = (vec![0.0; n], vec![0.0; c.n_params()]);
    c.law(
        m.q.as_slice(),
        m.qd.as_slice(),
        &r,
        &theta0,
        &mut tau_law,
        &mut rate,
    )
    .unwrap();
    let reference = Reference {
        joint: Some(r.clone()),
        cartesian: None,
    };
    let mut tau = vec![0.0; n];
    c.step(&m, &reference, &mut tau).unwrap();
    assert_eq!(tau, tau_law);
    for (k, th) in c.estimate().iter().enumerate() {
        assert_eq!(*th, theta0[k] + t * rate[k]);
    }
    // The definition: M q̈_r + C q̇_r + g − K_D s from CRBA, the Christoffel
    // C and g of the dynamics crate.
    let mut d = plant.data();
    let (mut qd_ref, mut qdd_ref, mut s) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        let (e, ed) = (m.q[j] - r.q[j], m.qd[j] - r.qd[j]);
        qd_ref[j] = r.qd[j] - lambda(n)[j] * e;
        qdd_ref[j] = r.qdd[j] - lambda(n)[j] * ed;
        s[j] = ed + lambda(n)[j] * e;
    }
    let mass = dynamics::crba(&plant, &mut d, m.q.as_slice()).unwrap().clone();
    let cor = dynamics::coriolis_matrix(&plant, &mut d, m.q.as_slice(), m.qd.as_slice())
        .unwrap()
        .clone();
    let g = dynamics::gravity(&plant, &mut d, m.q.as_slice()).unwrap().clone();
    let want = &mass * nalgebra::DVector::from_vec(qdd_ref) + &cor * nalgebra::DVector::from_vec(qd_ref) + g
        - nalgebra::DVector::from_fn(n, |j, _| kd[j] * s[j]);
    let err = (nalgebra::DVector::from_vec(tau_law) - &want).amax();
    assert!(err < 1e-10 * (1.0 + want.amax()), "{err:e}");
    // Reset returns θ̂(0).
    c.reset();
    assert_eq!(c.estimate(), theta0.as_slice());
}

#[test]
fn settings_are_validated() {
    let model = robots::planar_2r(1.0, 1.0, 1.0, 1.0);
    let ok = SlotineLiConfig::new(1e-3, vec![1.0; 2], vec![1.0; 2], 0.1);
    assert!(SlotineLi::new(model.clone(), ok.clone()).is_ok());
    for bad in [
        SlotineLiConfig {
            period: 0.0,
            ..ok.clone()
        },
        SlotineLiConfig {
            lambda: vec![1.0, 0.0],
            ..ok.clone()
        },
        SlotineLiConfig {
            lambda: vec![1.0],
            ..ok.clone()
        },
        SlotineLiConfig {
            kd: vec![1.0, -1.0],
            ..ok.clone()
        },
        SlotineLiConfig {
            gamma: vec![f64::NAN],
            ..ok.clone()
        },
        SlotineLiConfig {
            gamma: vec![0.1; 3],
            ..ok.clone()
        },
        SlotineLiConfig {
            initial: Some(vec![0.0; 19]),
            ..ok.clone()
        },
        SlotineLiConfig {
            initial: Some(vec![f64::INFINITY; 20]),
            ..ok.clone()
        },
    ] {
        assert!(SlotineLi::new(model.clone(), bad.clone()).is_err(), "{bad:?}");
    }
    let mut c = SlotineLi::new(model, ok).unwrap();
    let r = Reference {
        joint: None,
        cartesian: None,
    };
    let mut tau = [0.0; 2];
    assert!(c.step(&Measurement::zeros(2), &r, &mut tau).is_err());
    let mut m = Measurement::zeros(2);
    m.q[1] = f64::NAN;
    let r = Reference {
        joint: Some(JointSample::zeros(2)),
        cartesian: None,
    };
    assert!(c.step(&m, &r, &mut tau).is_err());
    assert!(c.set_estimate(&[0.0; 3]).is_err());
}

#[test]
fn relative_gamma_scales_by_each_parameters_magnitude() {
    // One body (10 columns) with a structural zero, then two joint columns.
    let theta = [2.0, 0.0, -0.5, 1.0, 0.1, 0.0, 0.1, 0.0, 0.0, 0.2, 0.03, 0.0];
    let g = armctl_control::relative_gamma(&theta, 1, 3.0);
    assert_eq!(g.len(), 12);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    assert!(close(g[0], 3.0 * 4.0));
    assert!(close(g[2], 3.0 * 0.25));
    // Zeros get the floor 10⁻³ · the body's largest |θ| (2.0).
    assert!(close(g[1], 3.0 * 4e-6));
    assert!(close(g[10], 3.0 * 9e-4));
    assert!(close(g[11], 3.0 * 9e-10));
}
