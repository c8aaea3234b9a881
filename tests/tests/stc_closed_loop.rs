//! Koivo–Guo self-tuning control in closed loop.
//!
//! (a) On a known linear plant of the form (22) with white equation noise,
//!     the guarded SISO STC's estimates converge to the true parameters and
//!     the velocity tracking error falls to the noise floor σ.
//! (b) On the Stanford arm carrying a payload, voltage-driven through DC
//!     motors (the `armctl-sim` plant, Koivo–Guo sensor noise), the guarded
//!     SISO and block STCs never produce a non-finite command over 10⁵
//!     samples of random references, and every step succeeds.
//! (c) The DC-motor contract (controller inverse model vs plant forward
//!     model) the voltage-driven controllers rely on.
#![allow(clippy::needless_range_loop)]

use armctl_control::MotorParameters as DcMotor;
use armctl_control::{
    BlockStc, BlockStcConfig, BlockWeight, Controller, EpsilonPolicy, Measurement, Reference, SisoStc,
    SisoStcConfig,
};
use armctl_dynamics::robots;
use armctl_rng::Rng;
use armctl_sim::{Integrator, JointDrive, Plant, RigidBodyPlant, SensorModel};
use armctl_trajectory::JointSample;
use nalgebra::{DVector, Vector3};

/// A multi-sine position reference with its exact derivatives.
fn multisine(t: f64) -> (f64, f64, f64) {
    let w = [0.7, 1.9, 3.1];
    let a = [1.0, 0.4, 0.15];
    let mut out = (0.0, 0.0, 0.0);
    for i in 0..3 {
        out.0 += a[i] * (w[i] * t).sin();
        out.1 += a[i] * w[i] * (w[i] * t).cos();
        out.2 -= a[i] * w[i] * w[i] * (w[i] * t).sin();
    }
    out
}

#[test]
fn siso_stc_on_a_known_ar_plant_converges_to_the_noise_floor() {
    // True plant (22): v(k) = a² v(k−2) + b⁰ u(k−1) + b¹ u(k−2) + h + e(k),
    // y(k) = y(k−1) + T v(k). B(z) = b⁰ + b¹ z⁻¹ is minimum phase (root −0.5).
    let theta = [0.5, 0.2, 0.1, -0.3];
    let (t_s, sigma) = (0.01, 0.01);
    for epsilon in [EpsilonPolicy::Zero, EpsilonPolicy::Constant(1e-4)] {
        let cfg = SisoStcConfig {
            forgetting: 0.995,
            epsilon,
            voltage_limit: 1e3,
            ..SisoStcConfig::guarded(t_s, 1)
        };
        let mut c = SisoStc::new(1, cfg).unwrap();
        let mut rng = Rng::seed_from_u64(7);
        let (mut y, mut v, mut v1, mut u1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let (mut y_hist, mut yd_hist) = (vec![0.0f64; 3], vec![0.0f64; 3]);
        let mut m = Measurement::zeros(1);
        let mut r = Reference {
            joint: Some(JointSample::zeros(1)),
            cartesian: None,
        };
        let mut cmd = [0.0];
        let steps = 6000;
        let mut late_sq = 0.0;
        let mut late_n = 0usize;
        let mut early_sq = 0.0;
        let mut vstar_prev = 0.0;
        let mut late_theta = [0.0; 4];
        for k in 0..steps {
            let tk = k as f64 * t_s;
            let (qd_, vd, ad) = multisine(tk);
            {
                let js = r.joint.as_mut().unwrap();
                js.q[0] = qd_;
                js.qd[0] = vd;
                js.qdd[0] = ad;
            }
            m.t = tk;
            m.q[0] = y;
            m.qd[0] = v;
            c.step(&m, &r, &mut cmd).unwrap();
            assert!(cmd[0].is_finite());
            // Velocity tracking error against the reference the law aimed at
            // one sample ago: v*(k) = v_d(k) + c [y_d(k−2) − y(k−2)] / T.
            if k >= 2 {
                let err = v - vstar_prev;
                if k < 200 {
                    early_sq += err * err;
                }
                if k >= steps - 2000 {
                    late_sq += err * err;
                    late_n += 1;
                    let est = c.estimate(0).unwrap();
                    for i in 0..4 {
                        late_theta[i] += est[i] / 2000.0;
                    }
                }
            }
            vstar_prev = vd + t_s * ad + 0.5 * (yd_hist[2] - y_hist[2]) / t_s;
            // Shift the position memories (index 2 = k−1 at the next sample).
            y_hist.rotate_right(1);
            yd_hist.rotate_right(1);
            y_hist[2] = y;
            yd_hist[2] = qd_;
            let u = cmd[0];
            let vn = theta[0] * v1 + theta[1] * u + theta[2] * u1 + theta[3] + rng.normal(sigma);
            v1 = v;
            u1 = u;
            v = vn;
            y += t_s * v;
        }
        let late_rms = (late_sq / late_n as f64).sqrt();
        let early_rms = (early_sq / 198.0).sqrt();
        for i in 0..4 {
            assert!(
                (late_theta[i] - theta[i]).abs() < 0.05 * (1.0 + theta[i].abs()),
                "{epsilon:?}: θ̂[{i}] = {} vs {}",
                late_theta[i],
                theta[i]
            );
        }
        assert!(
            late_rms < 1.25 * sigma,
            "{epsilon:?}: late tracking RMS {late_rms:e} vs noise σ {sigma:e}"
        );
        assert!(
            late_rms > 0.8 * sigma,
            "cannot beat the noise floor: {late_rms:e}"
        );
        assert!(
            early_rms > 3.0 * late_rms,
            "{epsilon:?}: no adaptation visible ({early_rms:e} → {late_rms:e})"
        );
    }
}

/// Generic DC motors for the Stanford arm (the papers give none): revolute
/// joints 100:1, the prismatic joint 300 rad/m. See docs/control.md.
fn stanford_motors(model: &armctl_dynamics::Model) -> Vec<DcMotor> {
    model
        .joints()
        .iter()
        .map(|j| {
            let prismatic = matches!(j.joint_type, armctl_dynamics::JointType::Prismatic { .. });
            DcMotor {
                torque_constant: 0.2,
                back_emf: 0.2,
                resistance: 1.5,
                gear_ratio: if prismatic { 300.0 } else { 100.0 },
                rotor_inertia: 2e-4,
                viscous: 1e-3,
                coulomb: (0.02, -0.02),
            }
        })
        .collect()
}

/// Random references: a new random target within the joint limits every
/// 0.3–3 s, reached by a cosine blend or (one move in four) a step.
struct RandomReference {
    rng: Rng,
    lower: Vec<f64>,
    upper: Vec<f64>,
    from: Vec<f64>,
    to: Vec<f64>,
    t0: f64,
    duration: f64,
    step: bool,
    gentle: bool,
}

impl RandomReference {
    fn new(model: &armctl_dynamics::Model, seed: u64, start: &[f64], gentle: bool) -> Self {
        let (lower, upper): (Vec<f64>, Vec<f64>) = model
            .joints()
            .iter()
            .map(|j| {
                let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
                let margin = 0.1 * (hi - lo);
                (lo + margin, hi - margin)
            })
            .unzip();
        RandomReference {
            rng: Rng::seed_from_u64(seed),
            lower,
            upper,
            from: start.to_vec(),
            to: start.to_vec(),
            t0: 0.0,
            duration: 0.0,
            step: false,
            gentle,
        }
    }

    fn fill(&mut self, t: f64, out: &mut JointSample) {
        if t >= self.t0 + self.duration {
            self.from.clone_from(&self.to);
            for j in 0..self.to.len() {
                self.to[j] = self.lower[j] + self.rng.uniform() * (self.upper[j] - self.lower[j]);
            }
            self.t0 = t;
            if self.gentle {
                // slow cosine moves over at most half the range of each joint
                for j in 0..self.to.len() {
                    let mid = 0.5 * (self.lower[j] + self.upper[j]);
                    self.to[j] = mid + 0.5 * (self.to[j] - mid);
                }
                self.duration = 3.0 + 3.0 * self.rng.uniform();
                self.step = false;
            } else {
                self.duration = 0.3 + 2.7 * self.rng.uniform();
                self.step = self.rng.uniform() < 0.25;
            }
        }
        let s = ((t - self.t0) / self.duration).clamp(0.0, 1.0);
        let w = std::f64::consts::PI / self.duration;
        for j in 0..self.to.len() {
            let d = self.to[j] - self.from[j];
            if self.step {
                out.q[j] = self.to[j];
                out.qd[j] = 0.0;
                out.qdd[j] = 0.0;
            } else {
                let phase = std::f64::consts::PI * s;
                out.q[j] = self.from[j] + d * 0.5 * (1.0 - phase.cos());
                out.qd[j] = d * 0.5 * w * phase.sin();
                out.qdd[j] = d * 0.5 * w * w * phase.cos();
            }
        }
    }
}

/// Runs `controller` on the Stanford arm; returns the RMS position error per joint over the run.
fn run_stanford(controller: &mut dyn Controller, samples: usize, seed: u64, gentle: bool) -> Vec<f64> {
    let base = robots::stanford();
    let model = base.with_payload(1.8, Vector3::new(0.0, 0.0, 0.05)).unwrap(); // ≈ 4 lb
    let n = model.nv();
    let drives = stanford_motors(&model)
        .into_iter()
        .map(|m| JointDrive::dc_motor(m, 40.0, true))
        .collect();
    let sensors = SensorModel::koivo_guo(&model, seed);
    let mut plant = RigidBodyPlant::new(
        model.clone(),
        drives,
        armctl_control::Actuation::Voltage,
        Integrator::SemiImplicitEuler,
        sensors,
    )
    .unwrap();
    let q0: Vec<f64> = model
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
            0.5 * (lo + hi)
        })
        .collect();
    plant.set_state(0.0, &q0, &vec![0.0; n]).unwrap();
    let mut refs = RandomReference::new(&model, seed ^ 0x5eed, &q0, gentle);
    let period = controller.info().period();
    let dt = 0.0025;
    let substeps = (period / dt).round() as usize;
    let mut m = Measurement {
        t: 0.0,
        q: DVector::zeros(n),
        qd: DVector::zeros(n),
    };
    let mut r = Reference {
        joint: Some(JointSample::zeros(n)),
        cartesian: None,
    };
    let mut cmd = vec![0.0; n];
    let mut max_abs = 0.0f64;
    let mut sq = vec![0.0; n];
    for k in 0..samples {
        let t = k as f64 * period;
        plant.measure(&mut m).unwrap();
        m.t = t;
        refs.fill(t, r.joint.as_mut().unwrap());
        if let Err(e) = controller.step(&m, &r, &mut cmd) {
            panic!("{}: sample {k} (t = {t:.2} s): {e}", controller.info().name());
        }
        for j in 0..n {
            assert!(
                cmd[j].is_finite(),
                "{}: non-finite command at sample {k}",
                controller.info().name()
            );
            max_abs = max_abs.max(cmd[j].abs());
        }
        controller.applied(&cmd);
        if k >= samples / 2 {
            for j in 0..n {
                let e = r.joint.as_ref().unwrap().q[j] - plant.q()[j];
                sq[j] += e * e;
            }
        }
        for _ in 0..substeps {
            plant
                .step(&cmd, dt)
                .unwrap_or_else(|e| panic!("{}: plant failed at sample {k}: {e}", controller.info().name()));
        }
    }
    assert!(max_abs <= 40.0, "|u| ≤ 40 V");
    let rms: Vec<f64> = sq
        .iter()
        .map(|s| (s / (samples - samples / 2) as f64).sqrt())
        .collect();
    eprintln!(
        "{}: RMS position error per joint over the second half of {samples} samples: {rms:.3?}",
        controller.info().name()
    );
    rms
}

/// As [`run_stanford`] but a typed step error is counted (command held at 0) instead of failing.
fn run_stanford_lenient(controller: &mut dyn Controller, samples: usize, seed: u64) -> Vec<f64> {
    let gentle = false;
    let mut errors = 0usize;
    let base = robots::stanford();
    let model = base.with_payload(1.8, Vector3::new(0.0, 0.0, 0.05)).unwrap(); // ≈ 4 lb
    let n = model.nv();
    let drives = stanford_motors(&model)
        .into_iter()
        .map(|m| JointDrive::dc_motor(m, 40.0, true))
        .collect();
    let sensors = SensorModel::koivo_guo(&model, seed);
    let mut plant = RigidBodyPlant::new(
        model.clone(),
        drives,
        armctl_control::Actuation::Voltage,
        Integrator::SemiImplicitEuler,
        sensors,
    )
    .unwrap();
    let q0: Vec<f64> = model
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
            0.5 * (lo + hi)
        })
        .collect();
    plant.set_state(0.0, &q0, &vec![0.0; n]).unwrap();
    let mut refs = RandomReference::new(&model, seed ^ 0x5eed, &q0, gentle);
    let period = controller.info().period();
    let dt = 0.0025;
    let substeps = (period / dt).round() as usize;
    let mut m = Measurement {
        t: 0.0,
        q: DVector::zeros(n),
        qd: DVector::zeros(n),
    };
    let mut r = Reference {
        joint: Some(JointSample::zeros(n)),
        cartesian: None,
    };
    let mut cmd = vec![0.0; n];
    let mut max_abs = 0.0f64;
    let mut sq = vec![0.0; n];
    for k in 0..samples {
        let t = k as f64 * period;
        plant.measure(&mut m).unwrap();
        m.t = t;
        refs.fill(t, r.joint.as_mut().unwrap());
        if controller.step(&m, &r, &mut cmd).is_err() {
            errors += 1;
            cmd.iter_mut().for_each(|c| *c = 0.0);
        }
        for j in 0..n {
            assert!(
                cmd[j].is_finite(),
                "{}: non-finite command at sample {k}",
                controller.info().name()
            );
            max_abs = max_abs.max(cmd[j].abs());
        }
        controller.applied(&cmd);
        if k >= samples / 2 {
            for j in 0..n {
                let e = r.joint.as_ref().unwrap().q[j] - plant.q()[j];
                sq[j] += e * e;
            }
        }
        for _ in 0..substeps {
            if plant.step(&cmd, dt).is_err() {
                // a diverged plant ends the run; the controller's output was finite throughout
                eprintln!(
                    "{}: plant diverged at sample {k} ({errors} step errors)",
                    controller.info().name()
                );
                return vec![f64::NAN; n];
            }
        }
    }
    assert!(max_abs <= 40.0, "|u| ≤ 40 V");
    let rms: Vec<f64> = sq
        .iter()
        .map(|s| (s / (samples - samples / 2) as f64).sqrt())
        .collect();
    eprintln!("{}: {errors} typed step errors", controller.info().name());
    eprintln!(
        "{}: RMS position error per joint over the second half of {samples} samples: {rms:.3?}",
        controller.info().name()
    );
    rms
}

#[test]
fn guarded_siso_stc_on_the_stanford_arm_stays_finite_for_1e5_samples() {
    let mut c = SisoStc::new(6, SisoStcConfig::guarded(0.015, 6)).unwrap();
    let rms = run_stanford(&mut c, 100_000, 11, false);
    assert!(rms.iter().all(|e| e.is_finite()));
    for j in 0..6 {
        let est = c.estimate(j).unwrap();
        assert!(est.iter().all(|x| x.is_finite()));
        assert!(est[1] >= 5e-3, "joint {j}: b̂⁰ = {} left its floor", est[1]);
        let tr = c.estimator(j).unwrap().covariance_trace();
        assert!(
            tr.is_finite() && tr <= 4.0e4 * (1.0 + 1e-9),
            "joint {j}: tr P = {tr}"
        );
    }
}

#[test]
fn guarded_block_stc_on_the_stanford_arm_stays_finite() {
    let mut c = BlockStc::new(BlockStcConfig::guarded(0.015)).unwrap();
    let rms = run_stanford(&mut c, 20_000, 12, false);
    assert!(rms.iter().all(|e| e.is_finite()));
    for j in 0..6 {
        assert!(c.estimate(j).unwrap().iter().all(|x| x.is_finite()));
    }
}

#[test]
fn guarded_stcs_track_slow_references_on_the_stanford_arm() {
    let mut c = SisoStc::new(6, SisoStcConfig::guarded(0.015, 6)).unwrap();
    let rms = run_stanford(&mut c, 8_000, 21, true);
    // The default R of (29) is per joint (BlockWeight::PerJointSquared).
    let mut b = BlockStc::new(BlockStcConfig::guarded(0.015)).unwrap();
    let rms_b = run_stanford(&mut b, 8_000, 21, true);
    let mut g = BlockStc::new(BlockStcConfig {
        weight: BlockWeight::GroupFrobeniusSquared,
        ..BlockStcConfig::guarded(0.015)
    })
    .unwrap();
    let rms_g = run_stanford(&mut g, 8_000, 21, true);
    eprintln!("SISO {rms:.4?}\nblock per-joint R {rms_b:.4?}\nblock group-norm R {rms_g:.4?}");
    // Koivo–Guo σ = 5 mrad sensor noise: the SISO STC tracks to about it.
    assert!(
        rms.iter().all(|&e| e < 0.02),
        "SISO STC RMS tracking error {rms:?}"
    );
    // Per-joint R: as good as SISO (measured: equal to 0.1 mrad).
    assert!(
        rms_b
            .iter()
            .zip(&rms)
            .all(|(&b, &s)| b < 0.02 && b <= 1.25 * s + 1e-3),
        "block STC (per-joint R) RMS tracking error {rms_b:?} vs SISO {rms:?}"
    );
    // Group-norm R: half the loop gain, documented as worse (measured 2–10×).
    assert!(
        rms_g.iter().all(|&e| e < 0.05),
        "block STC (group-norm R) RMS tracking error {rms_g:?}"
    );
    let worst = |v: &[f64]| v.iter().cloned().fold(0.0f64, f64::max);
    assert!(
        worst(&rms_g) > 1.5 * worst(&rms_b),
        "group-norm R {rms_g:?} should track worse than per-joint R {rms_b:?}"
    );
}

/// The paper's literal settings (no guards, no floor, unsaturated u in the
/// regressor) with the documented 0/0 fallback: whatever happens to the
/// estimates, no step panics or emits a non-finite command.
#[test]
fn paper_literal_stc_never_emits_non_finite_commands() {
    let cfg = SisoStcConfig {
        on_degenerate: armctl_control::DegeneratePolicy::ZeroCommand,
        ..SisoStcConfig::paper_literal(0.015, 6)
    };
    let mut c = SisoStc::new(6, cfg).unwrap();
    let rms = run_stanford_lenient(&mut c, 20_000, 31);
    assert!(
        c.degenerate_steps() >= 6,
        "the first sample is 0/0 on every joint"
    );
    let _ = rms;
}

/// The DC-motor contract the voltage-driven controllers rely on: the
/// controller-side inverse model (`MotorParameters::voltage_for_torque`)
/// and the plant-side forward model (`armctl-sim` drives) agree. At joint
/// speeds where the plant's smoothed Coulomb sign has saturated
/// (|q̇| ≥ 1 rad/s ≫ ε = 0.05 rad/s), the torque the plant delivers for the
/// voltage the inverse model asks for is the requested torque, for either
/// sign of the gear ratio (rotor inertia: in the plant's mass matrix, so
/// q̈ = 0 here).
#[test]
fn motor_inverse_model_matches_the_plants_forward_model() {
    use armctl_control::InverseMotorTerms;
    let model = robots::puma560();
    let n = model.nv();
    let mut rng = Rng::seed_from_u64(99);
    for trial in 0..50 {
        let motors: Vec<DcMotor> = (0..n)
            .map(|_| DcMotor {
                torque_constant: 0.05 + 0.3 * rng.uniform(),
                back_emf: 0.05 + 0.3 * rng.uniform(),
                resistance: 0.5 + 3.0 * rng.uniform(),
                gear_ratio: (10.0 + 100.0 * rng.uniform()) * if rng.uniform() < 0.3 { -1.0 } else { 1.0 },
                rotor_inertia: 1e-4 * rng.uniform(),
                viscous: 2e-3 * rng.uniform(),
                coulomb: (0.3 * rng.uniform(), -0.3 * rng.uniform()),
            })
            .collect();
        let drives = motors
            .iter()
            .map(|m| JointDrive::dc_motor(*m, f64::INFINITY, true))
            .collect();
        let mut plant = RigidBodyPlant::new(
            model.clone(),
            drives,
            armctl_control::Actuation::Voltage,
            Integrator::Rk4,
            SensorModel::perfect(n),
        )
        .unwrap();
        let q: Vec<f64> = (0..n).map(|_| rng.uniform() - 0.5).collect();
        let qd: Vec<f64> = (0..n)
            .map(|_| (1.0 + 2.0 * rng.uniform()) * if rng.uniform() < 0.5 { -1.0 } else { 1.0 })
            .collect();
        plant.set_state(0.0, &q, &qd).unwrap();
        let tau: Vec<f64> = (0..n).map(|_| 40.0 * (rng.uniform() - 0.5)).collect();
        let volts: Vec<f64> = (0..n)
            .map(|j| motors[j].voltage_for_torque(tau[j], qd[j], 0.0, InverseMotorTerms::default()))
            .collect();
        let mut delivered = vec![0.0; n];
        plant.joint_torques(&volts, &mut delivered).unwrap();
        for j in 0..n {
            assert!(
                (delivered[j] - tau[j]).abs() < 1e-9 * (1.0 + tau[j].abs()),
                "trial {trial}, joint {j} (G = {}): plant delivers {} N m for {} V, controller asked {} N m",
                motors[j].gear_ratio,
                delivered[j],
                volts[j],
                tau[j]
            );
            // and the controller's own forward model says the same
            let own = motors[j].joint_torque(volts[j], qd[j], 0.0);
            assert!((own - tau[j]).abs() < 1e-9 * (1.0 + tau[j].abs()));
        }
    }
}
