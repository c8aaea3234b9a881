//! Draws a million standard-normal deviates and prints their mean and
//! variance (0 and 1 up to sampling error), and the same seed's first
//! values twice (identical).
//!
//! `cargo run -p armctl-rng --example moments`

use armctl_rng::Rng;

fn main() {
    let mut r = Rng::seed_from_u64(2024);
    let n = 1_000_000;
    let (mut s1, mut s2) = (0.0, 0.0);
    for _ in 0..n {
        let z = r.standard_normal();
        s1 += z;
        s2 += z * z;
    }
    let mean = s1 / n as f64;
    println!(
        "mean {mean:+.5}, variance {:.5} over {n} draws",
        s2 / n as f64 - mean * mean
    );
    let first = |seed| {
        let mut r = Rng::seed_from_u64(seed);
        [r.uniform(), r.uniform(), r.uniform()]
    };
    println!("seed 7 twice: {:?} {:?}", first(7), first(7));
}
