//! Li–Han (14)–(16): the Lyapunov function V = ½ q̇ᵀ M q̇ + P(‖ΔX‖) never
//! increases along the closed loop (exact gravity compensation, no friction,
//! constant target), dV/dt = −q̇ᵀ K_d q̇, convergence where J has full rank,
//! and the spurious equilibrium at a singularity. Random cases also cover
//! the full-pose variant (orientation error log(R R_dᵀ), V gains the term
//! ½ β_o ‖φ‖²).
//!
//! Integration: the tests integrate the *continuous-time* closed loop
//! (the setting of the proof) with classical RK4 over `armctl_dynamics::aba`,
//! evaluating the controller at every RK4 stage, instead of the sim runner
//! (which holds the torque over a sample period: a zero-order hold adds an
//! O(T) energy error the paper's proof does not cover).
//!
//! Tolerance law: each step of size h is also taken as two steps of h/2;
//! δ_k = |V(x_h) − V(x_{h/2,h/2})| estimates V's local integration error
//! (Richardson: error(x_h) ≈ 16/15 · δ_k). The test asserts
//! V(k+1) − V(k) ≤ 2 δ_k + 10⁻¹² (1 + V(k)): any increase beyond twice the
//! integrator's own error estimate (plus a rounding floor) fails.
#![allow(clippy::needless_range_loop)]

use armctl_control::{
    Controller, GravityCompensation, LiHanConfig, LiHanController, LiHanGain, Measurement, Reference,
    TaskSpace,
};
use armctl_dynamics::{self as dynamics, robots, Model, ReferenceFrame};
use armctl_trajectory::CartesianSample;
use nalgebra::{DVector, UnitQuaternion, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// The continuous closed loop plant(model) + Li–Han(controller).
struct ClosedLoop {
    model: Model,
    data: dynamics::Data,
    controller: LiHanController,
    reference: Reference,
    target: CartesianSample,
    measurement: Measurement,
    tau: Vec<f64>,
}

impl ClosedLoop {
    fn new(model: Model, gain: LiHanGain, kd: Vec<f64>, target: Vector3<f64>) -> Self {
        Self::with_orientation(model, gain, kd, target, None)
    }

    /// Full-pose variant when `orientation` = Some((target orientation, β_o)).
    fn with_orientation(
        model: Model,
        gain: LiHanGain,
        kd: Vec<f64>,
        target: Vector3<f64>,
        orientation: Option<(UnitQuaternion<f64>, f64)>,
    ) -> Self {
        let n = model.nv();
        let mut cfg = LiHanConfig {
            gravity: GravityCompensation::KinematicModel,
            ..LiHanConfig::position(1e-3, gain, kd)
        };
        let mut target = CartesianSample::at_rest(target);
        if let Some((rot, beta_o)) = orientation {
            cfg.space = TaskSpace::Pose;
            cfg.orientation_gain = LiHanGain::Constant(beta_o);
            target.orientation = Some(rot);
        }
        let controller = LiHanController::new(model.clone(), cfg).expect("valid controller");
        ClosedLoop {
            data: model.data(),
            model,
            controller,
            reference: Reference {
                joint: None,
                cartesian: Some(target),
            },
            target,
            measurement: Measurement::zeros(n),
            tau: vec![0.0; n],
        }
    }

    fn accel(&mut self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        self.measurement.q.copy_from_slice(q);
        self.measurement.qd.copy_from_slice(qd);
        self.controller
            .step(&self.measurement, &self.reference, &mut self.tau)
            .expect("controller step");
        dynamics::aba(&self.model, &mut self.data, q, qd, &self.tau)
            .expect("aba")
            .as_slice()
            .to_vec()
    }

    fn rk4(&mut self, q: &[f64], qd: &[f64], h: f64) -> (Vec<f64>, Vec<f64>) {
        let n = q.len();
        let axpy = |x: &[f64], a: f64, y: &[f64]| -> Vec<f64> { (0..n).map(|i| x[i] + a * y[i]).collect() };
        let k1v = qd.to_vec();
        let k1a = self.accel(q, qd);
        let (q2, v2) = (axpy(q, h / 2.0, &k1v), axpy(qd, h / 2.0, &k1a));
        let k2a = self.accel(&q2, &v2);
        let (q3, v3) = (axpy(q, h / 2.0, &v2), axpy(qd, h / 2.0, &k2a));
        let k3a = self.accel(&q3, &v3);
        let (q4, v4) = (axpy(q, h, &v3), axpy(qd, h, &k3a));
        let k4a = self.accel(&q4, &v4);
        let qn = (0..n)
            .map(|i| q[i] + h / 6.0 * (k1v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]))
            .collect();
        let vn = (0..n)
            .map(|i| qd[i] + h / 6.0 * (k1a[i] + 2.0 * k2a[i] + 2.0 * k3a[i] + k4a[i]))
            .collect();
        (qn, vn)
    }

    fn v(&mut self, q: &[f64], qd: &[f64]) -> f64 {
        let target = self.target;
        self.controller
            .lyapunov(q, qd, &target)
            .expect("lyapunov")
            .total()
    }

    fn tip_error(&mut self, q: &[f64]) -> f64 {
        dynamics::forward_kinematics(&self.model, &mut self.data, q).unwrap();
        let p = dynamics::frame_pose(&self.model, &self.data, self.model.tip()).unwrap();
        (p.translation.vector - self.target.position).norm()
    }
}

fn tip(model: &Model, q: &[f64]) -> Vector3<f64> {
    let mut d = model.data();
    dynamics::forward_kinematics(model, &mut d, q).unwrap();
    dynamics::frame_pose(model, &d, model.tip())
        .unwrap()
        .translation
        .vector
}

fn tip_rotation(model: &Model, q: &[f64]) -> UnitQuaternion<f64> {
    let mut d = model.data();
    dynamics::forward_kinematics(model, &mut d, q).unwrap();
    dynamics::frame_pose(model, &d, model.tip()).unwrap().rotation
}

fn mass_diagonal(model: &Model, q: &[f64]) -> Vec<f64> {
    let mut d = model.data();
    let m = dynamics::crba(model, &mut d, q).unwrap();
    (0..q.len()).map(|i| m[(i, i)]).collect()
}

fn smallest_singular_value_of_position_jacobian(model: &Model, q: &[f64]) -> f64 {
    let mut d = model.data();
    let j = dynamics::frame_jacobian(model, &mut d, q, model.tip(), ReferenceFrame::WorldAligned).unwrap();
    let jp = j.fixed_rows::<3>(0).into_owned();
    let jjt = &jp * jp.transpose();
    jjt.symmetric_eigenvalues().min().max(0.0).sqrt()
}

#[derive(Debug, Clone)]
struct Case {
    robot: usize,
    l: (f64, f64, f64, f64),
    q0: Vec<f64>,
    qd0: Vec<f64>,
    q_target: Vec<f64>,
    target_offset: Vector3<f64>,
    nonlinear: bool,
    beta: f64,
    damping_ratio: Vec<f64>,
    /// Full pose: (random rotation of the target orientation away from the
    /// one at q_target, as a rotation vector of norm ≤ 0.8 rad; β_o).
    pose: Option<(Vector3<f64>, f64)>,
}

fn model_of(case: &Case) -> Model {
    match case.robot {
        0 => robots::planar_2r(case.l.0, case.l.1, case.l.2, case.l.3),
        1 => robots::li_han_3dof(),
        _ => robots::puma560(),
    }
}

fn case_strategy() -> impl Strategy<Value = Case> {
    (0usize..3).prop_flat_map(|robot| {
        let n = [2, 3, 6][robot];
        (
            Just(robot),
            (0.3f64..1.0, 0.3f64..1.0, 0.5f64..5.0, 0.5f64..5.0),
            prop::collection::vec(-1.5f64..1.5, n),
            prop::collection::vec(-1.0f64..1.0, n),
            prop::collection::vec(-1.5f64..1.5, n),
            (-0.1f64..0.1, -0.1f64..0.1, -0.1f64..0.1),
            any::<bool>(),
            50.0f64..600.0,
            prop::collection::vec(5.0f64..40.0, n),
            prop::option::of(((-0.45f64..0.45, -0.45f64..0.45, -0.45f64..0.45), 0.5f64..20.0)),
        )
            .prop_map(
                move |(robot, l, q0, qd0, q_target, off, nonlinear, beta, damping_ratio, pose)| Case {
                    robot,
                    l,
                    // Full pose: start near the target so the orientation
                    // error stays below π (log map's cut, where the force
                    // flips and V is only continuous, not differentiable).
                    q0: if pose.is_some() {
                        q0.iter().zip(&q_target).map(|(a, b)| b + 0.25 * a).collect()
                    } else {
                        q0
                    },
                    qd0,
                    q_target,
                    // the planar arm moves in z = 0: keep its target there
                    target_offset: Vector3::new(off.0, off.1, if robot == 0 { 0.0 } else { off.2 }),
                    nonlinear,
                    beta,
                    damping_ratio,
                    pose: pose.map(|(r, b)| (Vector3::new(r.0, r.1, r.2), b)),
                },
            )
    })
}

fn config() -> Config {
    Config {
        cases: 32,
        rng_seed: RngSeed::Fixed(0x11_4a_17),
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// V never increases (within the integrator's error) and its finite-
    /// difference derivative matches −q̇ᵀ K_d q̇ (16) with F = 0.
    #[test]
    fn lyapunov_function_never_increases(case in case_strategy()) {
        let model = model_of(&case);
        let n = model.nv();
        // K_d per joint = (rate in 1/s) × M_jj(q0): well-conditioned on the
        // PUMA wrist whose inertias are down to ~4e-5 kg m² (docs/papers.md,
        // "Practical notes").
        let mdiag = mass_diagonal(&model, &case.q0);
        let kd: Vec<f64> = (0..n).map(|j| case.damping_ratio[j] * mdiag[j]).collect();
        let gain = if case.nonlinear { LiHanGain::PAPER_NONLINEAR } else { LiHanGain::Constant(case.beta) };
        let target = tip(&model, &case.q_target) + case.target_offset;
        let orientation = case
            .pose
            .map(|(rv, beta_o)| (UnitQuaternion::from_scaled_axis(rv) * tip_rotation(&model, &case.q_target), beta_o));
        let mut cl = ClosedLoop::with_orientation(model, gain, kd.clone(), target, orientation);

        let h = 5e-4;
        let steps = 800;
        let (mut q, mut qd) = (case.q0.clone(), case.qd0.clone());
        let mut vs = Vec::with_capacity(steps + 1);
        let mut dissipation = Vec::with_capacity(steps + 1);
        let v0 = cl.v(&q, &qd);
        vs.push(v0);
        dissipation.push(-(0..n).map(|j| kd[j] * qd[j] * qd[j]).sum::<f64>());
        for k in 0..steps {
            let (q_full, qd_full) = cl.rk4(&q, &qd, h);
            let (q_mid, qd_mid) = cl.rk4(&q, &qd, h / 2.0);
            let (q_half, qd_half) = cl.rk4(&q_mid, &qd_mid, h / 2.0);
            let v_full = cl.v(&q_full, &qd_full);
            let v_half = cl.v(&q_half, &qd_half);
            let v_prev = vs[k];
            let delta = (v_full - v_half).abs();
            let allowed = 2.0 * delta + 1e-12 * (1.0 + v_prev.abs());
            prop_assert!(
                v_full - v_prev <= allowed,
                "step {}: V rose by {:e} (allowed {:e}, integrator estimate {:e})",
                k, v_full - v_prev, allowed, delta
            );
            q = q_full;
            qd = qd_full;
            vs.push(v_full);
            dissipation.push(-(0..n).map(|j| kd[j] * qd[j] * qd[j]).sum::<f64>());
        }
        // dV/dt by fourth-order central differences (error O(h⁴)) vs −q̇ᵀ K_d q̇.
        let scale = dissipation.iter().fold(0.0f64, |a, d| a.max(d.abs())) + 1e-9;
        let mut worst = 0.0f64;
        for k in 2..steps - 1 {
            let fd = (-vs[k + 2] + 8.0 * vs[k + 1] - 8.0 * vs[k - 1] + vs[k - 2]) / (12.0 * h);
            worst = worst.max((fd - dissipation[k]).abs() / scale);
        }
        prop_assert!(worst < 1e-3, "dV/dt vs -qd'Kd qd: worst relative mismatch {worst:e}");
        prop_assert!(vs[steps] <= vs[0] + 1e-9 * (1.0 + vs[0]));
    }
}

/// Where J has full rank the arm converges to the target (V → 0).
#[test]
fn converges_to_the_target_where_the_jacobian_has_full_rank() {
    let model = robots::li_han_3dof();
    let cases: [([f64; 3], [f64; 3]); 3] = [
        ([0.3, 0.5, -0.6], [0.2, 0.2, 0.2]),
        ([-0.8, 1.2, -1.2], [-0.25, 0.1, 0.3]),
        ([1.4, 0.2, 0.4], [0.1, -0.3, -0.2]),
    ];
    for (q_target, delta) in cases {
        assert!(smallest_singular_value_of_position_jacobian(&model, &q_target) > 0.05);
        let target = tip(&model, &q_target);
        for gain in [LiHanGain::Constant(300.0), LiHanGain::PAPER_NONLINEAR] {
            let mut cl = ClosedLoop::new(model.clone(), gain, vec![4.0, 4.0, 1.5], target);
            let mut q: Vec<f64> = (0..3).map(|i| q_target[i] + delta[i]).collect();
            let mut qd = vec![0.0; 3];
            let e0 = cl.tip_error(&q);
            for _ in 0..12_000 {
                let (qn, qdn) = cl.rk4(&q, &qd, 1e-3);
                q = qn;
                qd = qdn;
            }
            let e = cl.tip_error(&q);
            let speed = qd.iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!(e < 1e-4, "{gain:?} from {e0:.3} m: final tip error {e:e} m");
            assert!(speed < 1e-3, "{gain:?}: final joint speed {speed:e}");
        }
    }
}

/// Li–Han 3-DOF stretched straight (q₃ = −π/2, hand 2·0.4318 m from the
/// shoulder) with the target on the same ray but closer in: ΔX is radial,
/// the hand cannot move radially (J loses rank), so Jᵀ ΔX = 0 and the arm
/// stays put with ΔX ≠ 0 — a spurious equilibrium of (14). A perturbation
/// off it escapes to the target, showing it is unstable.
#[test]
fn spurious_equilibrium_at_the_stretched_singularity() {
    let model = robots::li_han_3dof();
    let q_star = [0.4, 0.3, -std::f64::consts::FRAC_PI_2];
    let hand = tip(&model, &q_star);
    assert!(
        (hand.norm() - 2.0 * 0.4318).abs() < 1e-9,
        "stretched: |hand| = {}",
        hand.norm()
    );
    assert!(smallest_singular_value_of_position_jacobian(&model, &q_star) < 1e-9);
    let target = hand * 0.6; // same ray, 0.35 m closer to the shoulder
    let mut cl = ClosedLoop::new(
        model.clone(),
        LiHanGain::Constant(300.0),
        vec![5.0, 5.0, 2.0],
        target,
    );

    // The controller's torque is pure gravity there: the spring term vanishes.
    let mut d = model.data();
    let g = dynamics::gravity(&model, &mut d, &q_star).unwrap().clone();
    let mut tau = vec![0.0; 3];
    let m = Measurement {
        t: 0.0,
        q: DVector::from_column_slice(&q_star),
        qd: DVector::zeros(3),
    };
    cl.controller.step(&m, &cl.reference.clone(), &mut tau).unwrap();
    for j in 0..3 {
        assert!(
            (tau[j] - g[j]).abs() < 1e-9,
            "joint {j}: spring torque {} ≠ 0",
            tau[j] - g[j]
        );
    }

    let (mut q, mut qd) = (q_star.to_vec(), vec![0.0; 3]);
    for _ in 0..3000 {
        let (qn, qdn) = cl.rk4(&q, &qd, 1e-3);
        q = qn;
        qd = qdn;
    }
    let drift: f64 = (0..3).map(|j| (q[j] - q_star[j]).abs()).fold(0.0, f64::max);
    let stuck_error = cl.tip_error(&q);
    assert!(
        drift < 1e-8,
        "the arm left the spurious equilibrium: drift {drift:e} rad"
    );
    assert!(
        (stuck_error - 0.4 * hand.norm()).abs() < 1e-8,
        "ΔX stays ≠ 0: {stuck_error} m"
    );

    // Unstable: bend the elbow by 1 mrad and the arm folds in to the target.
    let (mut q, mut qd) = (vec![q_star[0], q_star[1], q_star[2] + 1e-3], vec![0.0; 3]);
    for _ in 0..8000 {
        let (qn, qdn) = cl.rk4(&q, &qd, 1e-3);
        q = qn;
        qd = qdn;
    }
    let e = cl.tip_error(&q);
    assert!(
        e < 1e-3,
        "perturbed start should escape to the target, tip error {e} m"
    );
}

/// A constant Cartesian target for the sim runner.
struct Fixed(CartesianSample);
impl armctl_trajectory::CartesianTrajectory for Fixed {
    fn duration(&self) -> f64 {
        0.0
    }
    fn sample(&self, _t: f64) -> CartesianSample {
        self.0
    }
}

/// The same regulation through the `armctl-sim` runner (torque plant, RK4
/// at dt = 0.2 ms, controller sampled at T = 1 ms with zero-order hold): V
/// decreases to zero up to the hold's O(T) energy error, and the tip
/// converges.
#[test]
fn li_han_regulation_through_the_sim_runner() {
    use armctl_sim::{Plant, RigidBodyPlant, RunConfig, Runner, TrajectoryReference};
    let model = robots::li_han_3dof();
    let q_target = [0.3, 0.5, -0.6];
    let target = CartesianSample::at_rest(tip(&model, &q_target));
    let kd = vec![4.0, 4.0, 1.5];
    let cfg = LiHanConfig::position(1e-3, LiHanGain::PAPER_NONLINEAR, kd.clone());
    let controller = LiHanController::new(model.clone(), cfg.clone()).unwrap();
    let mut plant = RigidBodyPlant::torque_driven(model.clone()).unwrap();
    plant.set_state(0.0, &[0.6, 0.2, -0.3], &[0.0; 3]).unwrap();
    let reference = TrajectoryReference::cartesian(Fixed(target));
    let mut runner = Runner::new(plant, controller, reference, RunConfig::new(2e-4, 12.0)).unwrap();
    let log = runner.run().expect("run");
    let mut judge = LiHanController::new(model.clone(), cfg).unwrap();
    let (q0, qd0) = (log.layout.q(), log.layout.qd());
    let vs: Vec<f64> = log
        .rows()
        .map(|row| {
            judge
                .lyapunov(&row[q0..q0 + 3], &row[qd0..qd0 + 3], &target)
                .unwrap()
                .total()
        })
        .collect();
    let worst_rise = vs
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::NEG_INFINITY, f64::max);
    eprintln!(
        "runner: V(0) = {:.4e} J, V(end) = {:.3e} J, worst per-sample rise {worst_rise:.3e} J",
        vs[0],
        vs[vs.len() - 1]
    );
    assert!(
        worst_rise <= 1e-4 * vs[0],
        "V rose by {worst_rise:e} J in one 1 ms sample"
    );
    assert!(vs[vs.len() - 1] < 1e-6 * vs[0], "V(end) = {:e}", vs[vs.len() - 1]);
    let last = log.row(log.len() - 1);
    let e = (0..3)
        .map(|i| (last[log.layout.tip() + i] - target.position[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(e < 1e-4, "final tip error {e:e} m");
}
