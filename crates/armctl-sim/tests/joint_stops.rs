//! Joint stops (issue 12 item 7) against closed forms on a one-link arm: a
//! joint pushed into its stop penetrates by no more than the work–energy
//! bound and settles at the static deflection τ/k; a link falling under
//! gravity onto its stop settles at the limit plus τ_g/k; with damping the
//! total energy (arm + stop springs) never rises; bad settings are refused.

use armctl_dynamics::Model;
use armctl_sim::{JointStops, Plant, PlantIntrospection, RigidBodyPlant, SimError};

const M: f64 = 1.0; // link mass (kg)
const L: f64 = 0.5; // centre of mass from the axis (m)
const IC: f64 = 0.01; // inertia about the centre of mass (kg m²)
const UPPER: f64 = 0.5; // upper limit (rad)
const G: f64 = 9.81;

/// One link, joint axis `axis`, limits [−0.5, 0.5] rad: about z gravity has
/// no moment; about y the link falls towards +q (z = −L sin q).
fn one_link(axis: &str) -> Model {
    let urdf = format!(
        r#"<robot name="one_link">
  <link name="base"/>
  <link name="arm">
    <inertial><origin xyz="{L} 0 0"/><mass value="{M}"/>
      <inertia ixx="{IC}" iyy="{IC}" izz="{IC}" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="{axis}"/>
    <limit lower="-{UPPER}" upper="{UPPER}" effort="1000" velocity="10"/>
  </joint>
</robot>"#
    );
    Model::from_urdf_str(&urdf).unwrap()
}

/// Runs `steps` steps of `dt` under constant `tau`, returning (max q, final q, final q̇).
fn run(p: &mut RigidBodyPlant, tau: f64, dt: f64, steps: usize) -> (f64, f64, f64) {
    let mut max_q = f64::NEG_INFINITY;
    for _ in 0..steps {
        p.step(&[tau], dt).unwrap();
        max_q = max_q.max(p.q()[0]);
    }
    (max_q, p.q()[0], p.qd()[0])
}

#[test]
fn a_joint_pushed_into_its_stop_stays_within_the_predicted_overshoot() {
    let (k, c, tau, d0) = (1.0e4, 20.0, 20.0, 0.2);
    let start = UPPER - d0;
    let mut free = RigidBodyPlant::torque_driven(one_link("0 0 1")).unwrap();
    free.set_state(0.0, &[start], &[0.0]).unwrap();
    let mut stopped = RigidBodyPlant::torque_driven(one_link("0 0 1"))
        .unwrap()
        .with_joint_stops(JointStops::new(k, c).unwrap())
        .unwrap();
    stopped.set_state(0.0, &[start], &[0.0]).unwrap();
    let (dt, steps) = (0.0005, 4000); // 2 s; √(k/I)·dt ≈ 0.1
    let (max_free, _, _) = run(&mut free, tau, dt, steps);
    let (max_q, q_end, v_end) = run(&mut stopped, tau, dt, steps);
    // work–energy without damping: τ (d0 + δ) = ½ k δ² bounds the penetration
    let bound = (tau + (tau * tau + 2.0 * k * tau * d0).sqrt()) / k;
    let pen = max_q - UPPER;
    assert!(
        pen > 0.0 && pen <= bound * 1.001,
        "penetration {pen}, bound {bound}"
    );
    // with ζ ≈ 0.2 damping it is well below the elastic bound but of its order
    assert!(pen > 0.3 * bound, "penetration {pen} vs bound {bound}");
    // settled at the static deflection τ/k
    let static_q = UPPER + tau / k;
    assert!(
        (q_end - static_q).abs() < 1e-6,
        "q_end {q_end}, expected {static_q}"
    );
    assert!(v_end.abs() < 1e-4, "v_end {v_end}");
    // without stops the same push goes far beyond
    assert!(max_free - UPPER > 100.0 * bound, "free run reached {max_free}");
}

#[test]
fn a_link_falling_onto_its_stop_settles_at_the_limit_plus_the_gravity_deflection() {
    let (k, c) = (5.0e3, 15.0);
    let mut p = RigidBodyPlant::torque_driven(one_link("0 1 0"))
        .unwrap()
        .with_joint_stops(JointStops::new(k, c).unwrap())
        .unwrap();
    p.set_state(0.0, &[0.0], &[0.0]).unwrap();
    let (_, q_end, v_end) = run(&mut p, 0.0, 0.0005, 8000);
    // static balance k δ = m g L cos(q), q = UPPER + δ, solved by fixed point
    let mut d = 0.0;
    for _ in 0..50 {
        d = M * G * L * (UPPER + d).cos() / k;
    }
    let first_order = M * G * L * UPPER.cos() / k; // τ_g / k
    assert!((d - first_order).abs() < 0.01 * first_order);
    assert!(
        (q_end - (UPPER + d)).abs() < 1e-7,
        "q_end {q_end}, expected {}",
        UPPER + d
    );
    assert!(v_end.abs() < 1e-4);
}

#[test]
fn with_damping_the_total_energy_never_rises_and_without_it_is_kept() {
    for (c, integrator_tol) in [(15.0, 1e-9), (0.0, 0.0)] {
        let mut p = RigidBodyPlant::torque_driven(one_link("0 1 0"))
            .unwrap()
            .with_joint_stops(JointStops::new(5.0e3, c).unwrap())
            .unwrap();
        p.set_state(0.0, &[-0.3], &[0.0]).unwrap();
        let e0 = p.energy().unwrap();
        let mut prev = e0;
        let mut touched = false;
        for _ in 0..4000 {
            p.step(&[0.0], 0.0005).unwrap();
            let e = p.energy().unwrap();
            touched |= p.q()[0] > UPPER;
            if c > 0.0 {
                assert!(
                    e <= prev + integrator_tol,
                    "energy rose {prev} → {e} at t = {}",
                    p.time()
                );
            } else {
                // elastic stop: RK4 keeps the energy to a small fraction of the drop height
                assert!(
                    (e - e0).abs() < 1e-3 * M * G * L,
                    "energy {e} vs {e0} at t = {}",
                    p.time()
                );
            }
            prev = e;
        }
        assert!(touched);
        if c > 0.0 {
            assert!(
                prev < e0 - 0.5 * M * G * L * (UPPER.sin() + 0.3f64.sin()),
                "too little dissipated"
            );
        }
    }
}

#[test]
fn bad_stop_settings_are_typed_errors() {
    for (k, c, what) in [
        (0.0, 1.0, "joint_stops.stiffness"),
        (-1.0, 1.0, "joint_stops.stiffness"),
        (f64::NAN, 1.0, "joint_stops.stiffness"),
        (f64::INFINITY, 1.0, "joint_stops.stiffness"),
        (1.0, -1.0, "joint_stops.damping"),
        (1.0, f64::NAN, "joint_stops.damping"),
    ] {
        match JointStops::new(k, c) {
            Err(SimError::InvalidSetting { what: w, .. }) => assert_eq!(w, what),
            other => panic!("({k}, {c}): {other:?}"),
        }
        // the plant checks them too (the fields are public)
        let p = RigidBodyPlant::torque_driven(one_link("0 0 1")).unwrap();
        let e = p
            .with_joint_stops(JointStops {
                stiffness: k,
                damping: c,
            })
            .unwrap_err();
        assert!(matches!(e, SimError::InvalidSetting { .. }));
    }
}

#[test]
fn stops_are_off_by_default_and_a_run_inside_the_limits_is_unchanged() {
    let plain = RigidBodyPlant::torque_driven(one_link("0 1 0")).unwrap();
    assert_eq!(plain.joint_stops(), None);
    let mut a = plain.clone();
    let mut b = plain
        .with_joint_stops(JointStops::new(1e4, 10.0).unwrap())
        .unwrap();
    // a swing from −0.45 stays inside [−0.5, 0.5] for the first 0.1 s
    for p in [&mut a, &mut b] {
        p.set_state(0.0, &[-0.45], &[0.0]).unwrap();
        run(p, 0.0, 0.001, 100);
    }
    assert!(a.q()[0] < UPPER);
    assert_eq!(a.q()[0].to_bits(), b.q()[0].to_bits());
    assert_eq!(a.qd()[0].to_bits(), b.qd()[0].to_bits());
}
