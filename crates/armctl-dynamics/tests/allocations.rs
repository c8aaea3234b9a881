//! Every kernel runs allocation-free on a preallocated `Data`: a counting
//! global allocator fails the test on the first allocation inside a kernel.
//! (The error paths allocate a joint name by design; they are not per-sample.)

mod common;

use armctl_test_support::{count_allocations, CountingAllocator};

use armctl_dynamics::{
    aba, coriolis_matrix, coriolis_times_qd, crba, forward_kinematics, frame_jacobian, frame_pose,
    frame_pose_jacobian, frame_position, frame_position_jacobian, gravity, jacobian_dot_times_qd,
    kinetic_energy, potential_energy, rnea, rnea_with_wrench, ReferenceFrame,
};
use nalgebra::Vector6;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn count<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let (r, n) = count_allocations(f);
    (n, r)
}

#[test]
fn kernels_do_not_allocate() {
    // the counter is installed and sees an allocation (else every count is 0)
    assert!(count_allocations(|| std::hint::black_box(vec![1u8; 8])).1 > 0);
    // One test function so no other test thread allocates concurrently.
    for m in common::robots() {
        let n = m.nv();
        let mut d = m.data();
        let q: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 0.7).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.2 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
        let w = Vector6::new(1.0, -2.0, 3.0, 0.1, 0.2, -0.3);
        let tip = m.tip();
        let checks: Vec<(&str, usize)> = vec![
            (
                "forward_kinematics",
                count(|| forward_kinematics(&m, &mut d, &q).unwrap()).0,
            ),
            ("frame_pose", count(|| frame_pose(&m, &d, tip).unwrap()).0),
            ("frame_position", count(|| frame_position(&m, &d, tip).unwrap()).0),
            (
                "frame_jacobian world",
                count(|| frame_jacobian(&m, &mut d, &q, tip, ReferenceFrame::WorldAligned).map(|_| ())).0,
            ),
            (
                "frame_jacobian local",
                count(|| frame_jacobian(&m, &mut d, &q, tip, ReferenceFrame::Local).map(|_| ())).0,
            ),
            (
                "frame_position_jacobian",
                count(|| frame_position_jacobian(&m, &mut d, &q, tip).map(|_| ())).0,
            ),
            (
                "frame_pose_jacobian",
                count(|| frame_pose_jacobian(&m, &mut d, &q, tip).map(|_| ())).0,
            ),
            (
                "jacobian_dot_times_qd",
                count(|| jacobian_dot_times_qd(&m, &mut d, &q, &qd, tip).map(|_| ())).0,
            ),
            ("rnea", count(|| rnea(&m, &mut d, &q, &qd, &qdd).map(|_| ())).0),
            (
                "rnea_with_wrench",
                count(|| rnea_with_wrench(&m, &mut d, &q, &qd, &qdd, tip, &w).map(|_| ())).0,
            ),
            ("gravity", count(|| gravity(&m, &mut d, &q).map(|_| ())).0),
            (
                "coriolis_times_qd",
                count(|| coriolis_times_qd(&m, &mut d, &q, &qd).map(|_| ())).0,
            ),
            (
                "coriolis_matrix",
                count(|| coriolis_matrix(&m, &mut d, &q, &qd).map(|_| ())).0,
            ),
            ("crba", count(|| crba(&m, &mut d, &q).map(|_| ())).0),
            ("aba", count(|| aba(&m, &mut d, &q, &qd, &qdd).map(|_| ())).0),
            (
                "kinetic_energy",
                count(|| kinetic_energy(&m, &mut d, &q, &qd).unwrap()).0,
            ),
            (
                "potential_energy",
                count(|| potential_energy(&m, &mut d, &q).unwrap()).0,
            ),
        ];
        for (name, allocs) in checks {
            assert_eq!(allocs, 0, "{} allocated {allocs} times on {}", name, m.name());
        }
    }
    // The counter works: an allocation is seen.
    let (n, v) = count(|| vec![1u8; 16]);
    assert!(n >= 1 && v.len() == 16);
}
