//! Physics of the plant against independent references: energy
//! conservation of the free frictionless PUMA 560, RK4 convergence order
//! against a tight Dormand–Prince reference, and a DC-motor joint against
//! its closed-form first-order response.

use armctl_control::Actuation;
use armctl_control::MotorParameters as DcMotor;
use armctl_dynamics::{robots, Inertia, JointLimits, JointType, ModelBuilder};
use armctl_sim::JointDrive;
use armctl_sim::{Integrator, Plant, PlantIntrospection, RigidBodyPlant, SensorModel};
use nalgebra::{Isometry3, Matrix3, Unit, Vector3};

const Q0: [f64; 6] = [0.3, -0.6, 0.9, 0.4, -0.8, 0.5];

fn free_puma(integrator: Integrator) -> RigidBodyPlant {
    let model = robots::puma560();
    let n = model.nv();
    let mut p = RigidBodyPlant::new(
        model,
        vec![JointDrive::torque(f64::INFINITY); n],
        Actuation::Torque,
        integrator,
        SensorModel::perfect(n),
    )
    .unwrap();
    p.set_state(0.0, &Q0, &[0.0; 6]).unwrap();
    p
}

/// Free fall from rest under gravity for `t_end` s: q(t_end).
fn fall(integrator: Integrator, dt: f64, t_end: f64) -> Vec<f64> {
    let mut p = free_puma(integrator);
    let steps = (t_end / dt).round() as usize;
    for _ in 0..steps {
        p.step(&[0.0; 6], dt).unwrap();
    }
    p.q().to_vec()
}

#[test]
fn free_frictionless_puma_conserves_energy_rk4() {
    // 10 s, RK4 at 2.5 ms, zero input: the arm swings under gravity.
    let mut p = free_puma(Integrator::Rk4);
    let e0 = p.energy().unwrap();
    let (mut drift, mut ke_max) = (0.0f64, 0.0f64);
    let model = robots::puma560();
    let mut data = model.data();
    for _ in 0..4000 {
        p.step(&[0.0; 6], 0.0025).unwrap();
        drift = drift.max((p.energy().unwrap() - e0).abs());
        ke_max = ke_max.max(armctl_dynamics::kinetic_energy(&model, &mut data, p.q(), p.qd()).unwrap());
    }
    let relative = drift / ke_max;
    eprintln!("PUMA 560 free swing, 10 s RK4 @ 2.5 ms: max |E − E0| = {drift:.3e} J, peak KE {ke_max:.3} J, relative drift {relative:.3e}");
    assert!(ke_max > 1.0, "the arm must actually move (peak KE {ke_max} J)");
    assert!(relative < 1e-3, "relative energy drift {relative:e}");
}

#[test]
fn rk4_converges_at_fourth_order_against_rk45_reference() {
    let t_end = 0.5;
    let reference = fall(Integrator::dormand_prince(1e-13, 1e-13), 0.0025, t_end);
    let err = |dt: f64| {
        let q = fall(Integrator::Rk4, dt, t_end);
        q.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (err(0.01), err(0.005));
    let order = (e1 / e2).log2();
    eprintln!(
        "RK4 vs DOPRI45(1e-13): err(10 ms) = {e1:.3e}, err(5 ms) = {e2:.3e}, observed order {order:.2}"
    );
    assert!((3.5..4.6).contains(&order), "observed order {order}");
    // and the adaptive method at a loose tolerance agrees with the reference to that tolerance
    let loose = fall(Integrator::dormand_prince(1e-7, 1e-9), 0.0025, t_end);
    let e = loose
        .iter()
        .zip(&reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(e < 1e-5, "rk45(1e-7) vs reference: {e:e}");
    // semi-implicit Euler is first order
    let se = |dt: f64| {
        let q = fall(Integrator::SemiImplicitEuler, dt, t_end);
        q.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let o1 = (se(0.0005) / se(0.00025)).log2();
    assert!((0.8..1.3).contains(&o1), "semi-implicit Euler order {o1}");
}

#[test]
fn dc_motor_joint_matches_first_order_closed_form() {
    // One revolute joint about z, no gravity, link inertia J about the axis.
    let j_link = 0.05;
    let mut b = ModelBuilder::new("motor_test").gravity(Vector3::zeros());
    let inertia = Inertia {
        mass: 1.0,
        com: Vector3::zeros(),
        inertia_com: Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, j_link)),
    };
    let lim = JointLimits {
        lower: -1e9,
        upper: 1e9,
        velocity: f64::INFINITY,
        effort: f64::INFINITY,
    };
    b.add_joint(
        "j",
        None,
        JointType::Revolute {
            axis: Unit::new_normalize(Vector3::z()),
        },
        Isometry3::identity(),
        lim,
        "body",
        inertia,
    )
    .unwrap();
    let model = b.build().unwrap();
    let motor = DcMotor {
        torque_constant: 0.05,
        back_emf: 0.05,
        resistance: 1.2,
        gear_ratio: 20.0,
        rotor_inertia: 1e-5,
        viscous: 1e-5,
        coulomb: (0.0, 0.0),
    };
    let mut p = RigidBodyPlant::new(
        model,
        vec![JointDrive::dc_motor(motor, 24.0, true)],
        Actuation::Voltage,
        Integrator::Rk4,
        SensorModel::perfect(1),
    )
    .unwrap();
    p.set_state(0.0, &[0.0], &[0.0]).unwrap();
    // J_tot ω̇ = (G Kt/R) V − G² (Kt Ke/R + B) ω
    let g = motor.gear_ratio;
    let j_tot = j_link + g * g * motor.rotor_inertia;
    let damping = g * g * (motor.torque_constant * motor.back_emf / motor.resistance + motor.viscous);
    let tau = j_tot / damping;
    let v = 12.0;
    let w_ss = g * motor.torque_constant / motor.resistance * v / damping;
    let dt = 1e-3;
    let mut worst = 0.0f64;
    for k in 1..=2000 {
        p.step(&[v], dt).unwrap();
        let t = k as f64 * dt;
        let w = w_ss * (1.0 - (-t / tau).exp());
        let q = w_ss * (t - tau * (1.0 - (-t / tau).exp()));
        worst = worst
            .max((p.qd()[0] - w).abs() / w_ss)
            .max((p.q()[0] - q).abs() / (w_ss * 2.0));
    }
    eprintln!("DC motor: τ = {tau:.4} s, ω_ss = {w_ss:.3} rad/s, worst relative error {worst:.2e}");
    assert!(worst < 1e-9, "worst relative error {worst:e}");
}

/// The free frictionless PUMA 560 behind geared rotors (torque sources
/// carrying the RTB drives' reflected inertia G²J_m, no friction): the
/// plant folds the rotors into the model's armature and integrates by ABA,
/// and its energy counts the rotor kinetic energy once — it equals the bare
/// arm's ½q̇ᵀMq̇ + ½Σ G²J_m q̇² + potential (closed form), and it is
/// conserved over a 10 s swing (counting the rotors twice, or not at all,
/// would not be: they spin up as the arm falls).
#[test]
fn geared_rotors_are_armature_and_their_energy_counts_once() {
    let model = robots::puma560();
    let motors = armctl_control::MotorPreset::Puma560.motors();
    let drives: Vec<JointDrive> = motors
        .iter()
        .map(|m| JointDrive::torque_with_rotor(f64::INFINITY, m, false))
        .collect();
    let rotor: Vec<f64> = drives.iter().map(|d| d.armature).collect();
    assert!(rotor.iter().all(|&r| r > 0.0));
    let mut p = RigidBodyPlant::new(
        model.clone(),
        drives,
        Actuation::Torque,
        Integrator::Rk4,
        SensorModel::perfect(6),
    )
    .unwrap();
    assert_eq!(p.model().armature(), rotor.as_slice());
    p.set_state(0.0, &Q0, &[0.0; 6]).unwrap();
    let e0 = p.energy().unwrap();
    let mut data = model.data();
    let (mut drift, mut rotor_ke_max) = (0.0f64, 0.0f64);
    for k in 0..4000 {
        p.step(&[0.0; 6], 0.0025).unwrap();
        let e = p.energy().unwrap();
        drift = drift.max((e - e0).abs());
        let (q, qd) = (p.q().to_vec(), p.qd().to_vec());
        let rotor_ke: f64 = rotor.iter().zip(&qd).map(|(r, v)| 0.5 * r * v * v).sum();
        rotor_ke_max = rotor_ke_max.max(rotor_ke);
        if k % 500 == 0 {
            let closed = armctl_dynamics::kinetic_energy(&model, &mut data, &q, &qd).unwrap()
                + rotor_ke
                + armctl_dynamics::potential_energy(&model, &mut data, &q).unwrap();
            assert!(
                (e - closed).abs() <= 1e-12 * (1.0 + closed.abs()),
                "t = {}: {e} vs {closed}",
                p.time()
            );
        }
    }
    eprintln!(
        "PUMA 560 with rotors, 10 s RK4: max |E − E0| = {drift:.3e} J, peak rotor KE {rotor_ke_max:.3} J"
    );
    assert!(rotor_ke_max > 0.1, "the rotors must spin (peak {rotor_ke_max} J)");
    assert!(drift < 1e-3 * rotor_ke_max, "drift {drift:e} J");
}
