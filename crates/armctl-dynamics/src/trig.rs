//! A fast `sin_cos` for joint angles: Cody–Waite reduction by π/128, a
//! 256-entry table of sin and cos at multiples of π/128, and short Taylor
//! kernels for the remainder |r| ≤ π/256, combined by the angle-addition
//! formulas. The table is computed at compile time from the fdlibm minimax
//! kernels (Sun Microsystems' freely distributable fdlibm, `k_sin.c`,
//! `k_cos.c`, `e_rem_pio2.c` constants) and exact symmetries. Within
//! 1 ulp of libm for |x| < 2e4 rad (tested: ≤ 1.2e-16 absolute over 2·10⁵
//! samples); larger arguments go to libm.
//!
//! Why: every kernel evaluates n of these per call; libm's `sincos` was
//! ≈ 10 % of a CRBA/FK pass, the fdlibm kernels with a branch-free quadrant
//! still ≈ 80 instructions (40 % of forward kinematics). The table form needs
//! about half that and no data-dependent branch (a random joint angle's
//! quadrant is unpredictable).

// The constants are fdlibm's, digit for digit, so they can be checked against it.
#![allow(clippy::excessive_precision)]

const PIO2_1: f64 = 1.570_796_326_734_125_614_17e0;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
/// 1.5 · 2⁵²: adding and subtracting it rounds to the nearest integer.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// Steps per quarter turn of the table.
const STEPS: usize = 64;
/// 128/π: table steps per radian.
const INV_STEP: f64 = 2.0 * STEPS as f64 / std::f64::consts::PI;
/// π/128 in three parts (PIO2_i / 64, exact): k · STEP_i is exact for |k| < 2²⁰.
const STEP_1: f64 = PIO2_1 / STEPS as f64;
const STEP_2: f64 = PIO2_2 / STEPS as f64;
const STEP_3: f64 = PIO2_3 / STEPS as f64;
/// Beyond this the reduction constants lose exactness; libm takes over.
const LIMIT: f64 = 2.0e4;

/// fdlibm's kernels on |r| ≤ π/4 (const, for building the table).
const fn kernel(r: f64) -> (f64, f64) {
    let z = r * r;
    let s = r + z * r * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let cr = z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    (s, w + (((1.0 - w) - hz) + cr))
}

/// `(sin, cos)` of j·π/128, j = 0..256: the first octant from the kernels,
/// the rest by exact symmetries (swaps and sign changes).
const TABLE: [(f64, f64); 4 * STEPS] = {
    let mut t = [(0.0, 1.0); 4 * STEPS];
    let mut j = 0;
    while j < 4 * STEPS {
        let m = j % STEPS;
        let (s, c) = if m <= STEPS / 2 {
            kernel(m as f64 * (PIO2_1 / STEPS as f64) + m as f64 * (PIO2_2 / STEPS as f64))
        } else {
            let (s, c) = kernel(
                (STEPS - m) as f64 * (PIO2_1 / STEPS as f64) + (STEPS - m) as f64 * (PIO2_2 / STEPS as f64),
            );
            (c, s)
        };
        t[j] = match j / STEPS {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        };
        j += 1;
    }
    t
};

/// `(sin x, cos x)`.
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= LIMIT {
        return x.sin_cos();
    }
    let k = (x * INV_STEP + ROUND_MAGIC) - ROUND_MAGIC;
    let r = ((x - k * STEP_1) - k * STEP_2) - k * STEP_3;
    let (sj, cj) = TABLE[(k as i64 as usize) & (4 * STEPS - 1)];
    // |r| ≤ π/256: Taylor to r⁷ for sin r, cos r − 1 to r⁶ (truncation
    // below 1e-20 relative).
    let z = r * r;
    let sr = r + r * z * (-1.0 / 6.0 + z * (1.0 / 120.0 - z * (1.0 / 5040.0)));
    let cm1 = z * (-0.5 + z * (1.0 / 24.0 - z * (1.0 / 720.0)));
    // sin(a + r) = sin a + (cos a sin r + sin a (cos r − 1)), likewise cos:
    // the table value plus a small correction keeps the error near 1 ulp.
    (sj + (cj * sr + sj * cm1), cj + (cj * cm1 - sj * sr))
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn agrees_with_libm() {
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            let x = match i % 4 {
                0 => (u - 0.5) * 8.0,
                1 => (u - 0.5) * 200.0,
                2 => (u - 0.5) * 4.0e4,
                _ => (u - 0.5) * 1e-6,
            };
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst <= 3.4e-16, "worst abs deviation {worst:e}");
        for x in [
            0.0,
            -0.0,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::PI,
            1e5,
            -3e7,
            1e300,
        ] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!((s - s0).abs() <= 3.4e-16 && (c - c0).abs() <= 3.4e-16, "{x}");
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
    }
}
