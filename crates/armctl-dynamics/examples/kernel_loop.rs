//! Runs one kernel in a loop over the benchmark's 256 pseudo-random states,
//! for instruction counting and profiling (the criterion benches are for
//! timing). The loop is the never-inlined function `run_kernel`, so
//!
//! ```text
//! cargo build --profile bench -p armctl-dynamics --example kernel_loop
//! valgrind --tool=callgrind --toggle-collect='*run_kernel*' \
//!     target/release/examples/kernel_loop ur5 crba 10000
//! ```
//!
//! counts exactly the kernel calls (divide the total by the call count; the
//! count is deterministic, so it is usable on a loaded machine).
//!
//! Usage: `kernel_loop ROBOT KERNEL [CALLS [BATCHES]]`, ROBOT = `ur5` |
//! `panda` | any built-in name, KERNEL = `rnea` | `aba` | `crba` | `fk` |
//! `jacobian` | `gravity` | `coriolis_matrix` | `torque_regressor`. With BATCHES it also times
//! BATCHES batches of CALLS calls and prints the minimum and median ns per
//! call (a quick look only: the criterion benches are the measurement).

use std::hint::black_box;

use armctl_dynamics::{
    aba, coriolis_matrix, crba, forward_kinematics, frame_jacobian, gravity, rnea, robots, torque_regressor,
    Data, DynamicsError, Model, ReferenceFrame,
};

const STATES: usize = 256;

/// The states of `benches/dynamics.rs` (SplitMix64, q ∈ [−3, 3], the rest ∈ [−1, 1]).
fn states(n: usize) -> [Vec<Vec<f64>>; 3] {
    let mut s = 0x5EEDu64;
    let mut next = |lo: f64, hi: f64| {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    };
    let mut draw = |lo, hi| -> Vec<Vec<f64>> {
        (0..STATES)
            .map(|_| (0..n).map(|_| next(lo, hi)).collect())
            .collect()
    };
    [draw(-3.0, 3.0), draw(-1.0, 1.0), draw(-1.0, 1.0)]
}

/// The measured loop: `calls` calls of `kernel(state index)`.
#[inline(never)]
fn run_kernel(calls: usize, mut kernel: impl FnMut(usize) -> f64) -> f64 {
    let mut acc = 0.0;
    for k in 0..calls {
        acc += kernel(k & (STATES - 1));
    }
    acc
}

fn run(m: &Model, d: &mut Data, kernel: &str, calls: usize, s: &[Vec<Vec<f64>>; 3]) -> Option<f64> {
    let [q, v, a] = s;
    let tip = m.tip();
    let ok = |x: Result<f64, DynamicsError>| black_box(x.unwrap_or(f64::NAN));
    Some(match kernel {
        "rnea" => run_kernel(calls, |i| ok(rnea(m, d, &q[i], &v[i], &a[i]).map(|t| t[0]))),
        "aba" => run_kernel(calls, |i| ok(aba(m, d, &q[i], &v[i], &a[i]).map(|t| t[0]))),
        "crba" => run_kernel(calls, |i| ok(crba(m, d, &q[i]).map(|x| x[(0, 0)]))),
        "fk" => run_kernel(calls, |i| {
            let r = forward_kinematics(m, d, &q[i]);
            ok(r.map(|()| d.body_poses[0].translation.x))
        }),
        "jacobian" => run_kernel(calls, |i| {
            ok(frame_jacobian(m, d, &q[i], tip, ReferenceFrame::WorldAligned).map(|j| j[(0, 0)]))
        }),
        "gravity" => run_kernel(calls, |i| ok(gravity(m, d, &q[i]).map(|g| g[0]))),
        "coriolis_matrix" => run_kernel(calls, |i| {
            ok(coriolis_matrix(m, d, &q[i], &v[i]).map(|c| c[(0, 0)]))
        }),
        "torque_regressor" => run_kernel(calls, |i| {
            ok(torque_regressor(m, d, &q[i], &v[i], &a[i]).map(|y| y[(0, 0)]))
        }),
        _ => return None,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(robot), Some(kernel)) = (args.get(1), args.get(2)) else {
        return Err("usage: kernel_loop ROBOT KERNEL [CALLS]".into());
    };
    let calls: usize = args.get(3).map_or(Ok(10_000), |c| c.parse())?;
    let model = robots::by_name(robot)?;
    let mut data = model.data();
    let s = states(model.nv());
    let batches: usize = args.get(4).map_or(Ok(0), |c| c.parse())?;
    let acc =
        run(&model, &mut data, kernel, calls, &s).ok_or_else(|| format!("unknown kernel `{kernel}`"))?;
    println!("{robot} {kernel} {calls} calls, checksum {acc:.6e}");
    if batches > 0 {
        let mut t: Vec<f64> = (0..batches)
            .map(|_| {
                let t0 = std::time::Instant::now();
                black_box(run(&model, &mut data, kernel, calls, &s));
                t0.elapsed().as_secs_f64() * 1e9 / calls as f64
            })
            .collect();
        t.sort_by(f64::total_cmp);
        println!(
            "{robot} {kernel} min {:.1} ns, median {:.1} ns",
            t[0],
            t[batches / 2]
        );
    }
    Ok(())
}
