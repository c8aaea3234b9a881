//! Zero-phase low-pass filtering and differentiation of measured joint
//! positions: q̇ and q̈ for identification come from the measured q, not
//! from a simulator or a velocity sensor.
//!
//! **The filter**: a Butterworth low-pass of even order N (cascaded
//! second-order sections, bilinear transform with the cutoff pre-warped,
//! unit gain at DC) run forward and then backward over the record
//! (`filtfilt`): zero phase, magnitude |H(f)|² = 1 / (1 + (f/f_c)^{2N}) —
//! with the default N = 4 an effective 8th-order response, −6 dB at f_c.
//! The record is extended at both ends by odd reflection about its end
//! values (6 f_s/f_c samples, at most the record length − 1) and each
//! section starts in its steady state for the first value, so the ends
//! carry no start-up transient; the kink in curvature at the reflection
//! still leaves a small one that decays with the least damped pole pair
//! (rate sin(π/2N)·2π f_c): drop ~1 s at each end at f_c = 10 Hz. **Differentiation**: second-order central
//! differences of the filtered positions, q̇_k = (q_{k+1} − q_{k−1}) / 2h and
//! q̈_k = (q_{k+1} − 2q_k + q_{k−1}) / h² (one-sided at the two ends; drop a
//! few samples there).

use super::error::IdentificationError;

/// One second-order section, transposed direct form II.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    /// Runs the section over `x` in place, starting at steady state for x[0].
    fn run(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else {
            return;
        };
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let mut z2 = (b2 - a2) * x0;
        let mut z1 = (b1 - a1) * x0 + z2;
        for v in x.iter_mut() {
            let u = *v;
            let y = b0 * u + z1;
            z1 = b1 * u - a1 * y + z2;
            z2 = b2 * u - a2 * y;
            *v = y;
        }
    }
}

/// A zero-phase (forward–backward) Butterworth low-pass filter.
#[derive(Debug, Clone, PartialEq)]
pub struct ZeroPhaseLowPass {
    sections: Vec<Biquad>,
    order: usize,
    cutoff_hz: f64,
    sample_hz: f64,
}

impl ZeroPhaseLowPass {
    /// A Butterworth low-pass of even `order` (2, 4, 6 or 8) with cutoff
    /// `cutoff_hz` < `sample_hz` / 2, applied forward and backward.
    pub fn butterworth(order: usize, cutoff_hz: f64, sample_hz: f64) -> Result<Self, IdentificationError> {
        if !matches!(order, 2 | 4 | 6 | 8) {
            return Err(IdentificationError::InvalidSetting {
                what: "filter order (2, 4, 6 or 8)",
                value: order as f64,
            });
        }
        if !(sample_hz.is_finite() && sample_hz > 0.0) {
            return Err(IdentificationError::InvalidSetting {
                what: "sample rate (Hz)",
                value: sample_hz,
            });
        }
        if !(cutoff_hz.is_finite() && cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_hz) {
            return Err(IdentificationError::InvalidSetting {
                what: "cutoff (Hz, below the Nyquist frequency)",
                value: cutoff_hz,
            });
        }
        // Pre-warped analog cutoff; bilinear transform s = K (1 − z⁻¹)/(1 + z⁻¹).
        let k = 2.0 * sample_hz;
        let w = k * (std::f64::consts::PI * cutoff_hz / sample_hz).tan();
        let sections = (0..order / 2)
            .map(|i| {
                // Pole pair damping ζ = sin(π (2i + 1) / 2N).
                let zeta = (std::f64::consts::PI * (2 * i + 1) as f64 / (2 * order) as f64).sin();
                let a0 = k * k + 2.0 * zeta * w * k + w * w;
                let b = w * w / a0;
                Biquad {
                    b: [b, 2.0 * b, b],
                    a: [
                        2.0 * (w * w - k * k) / a0,
                        (k * k - 2.0 * zeta * w * k + w * w) / a0,
                    ],
                }
            })
            .collect();
        Ok(ZeroPhaseLowPass {
            sections,
            order,
            cutoff_hz,
            sample_hz,
        })
    }

    /// Order of the one-way filter.
    pub fn order(&self) -> usize {
        self.order
    }
    /// Cutoff frequency (Hz).
    pub fn cutoff_hz(&self) -> f64 {
        self.cutoff_hz
    }
    /// Sample rate (Hz).
    pub fn sample_hz(&self) -> f64 {
        self.sample_hz
    }

    /// Magnitude of the zero-phase response at `f_hz` (|H|², the
    /// discrete-time filter's, evaluated exactly).
    pub fn gain(&self, f_hz: f64) -> f64 {
        let th = 2.0 * std::f64::consts::PI * f_hz / self.sample_hz;
        let (c1, s1, c2, s2) = (th.cos(), th.sin(), (2.0 * th).cos(), (2.0 * th).sin());
        self.sections
            .iter()
            .map(|q| {
                let num = (q.b[0] + q.b[1] * c1 + q.b[2] * c2, -(q.b[1] * s1 + q.b[2] * s2));
                let den = (1.0 + q.a[0] * c1 + q.a[1] * c2, -(q.a[0] * s1 + q.a[1] * s2));
                (num.0 * num.0 + num.1 * num.1) / (den.0 * den.0 + den.1 * den.1)
            })
            .product()
    }

    /// The filtered record (same length), forward and backward.
    pub fn apply(&self, x: &[f64]) -> Result<Vec<f64>, IdentificationError> {
        if let Some(index) = x.iter().position(|v| !v.is_finite()) {
            return Err(IdentificationError::NonFiniteData {
                what: "signal",
                index,
            });
        }
        let n = x.len();
        if n < 2 {
            return Ok(x.to_vec());
        }
        let pad = ((6.0 * self.sample_hz / self.cutoff_hz).ceil() as usize).min(n - 1);
        let mut y = Vec::with_capacity(n + 2 * pad);
        // Odd reflection about the end values keeps value and slope continuous.
        y.extend((1..=pad).rev().map(|i| 2.0 * x[0] - x[i]));
        y.extend_from_slice(x);
        y.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
        for s in &self.sections {
            s.run(&mut y);
        }
        y.reverse();
        for s in &self.sections {
            s.run(&mut y);
        }
        y.reverse();
        Ok(y[pad..pad + n].to_vec())
    }
}

/// First derivative by central differences (one-sided at the ends).
pub fn central_difference(x: &[f64], dt: f64) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return vec![0.0; n];
    }
    (0..n)
        .map(|k| match k {
            0 => (x[1] - x[0]) / dt,
            k if k == n - 1 => (x[n - 1] - x[n - 2]) / dt,
            k => (x[k + 1] - x[k - 1]) / (2.0 * dt),
        })
        .collect()
}

/// Second derivative by central differences (the neighbours' value at the ends).
pub fn second_difference(x: &[f64], dt: f64) -> Vec<f64> {
    let n = x.len();
    if n < 3 {
        return vec![0.0; n];
    }
    let mut d: Vec<f64> = (0..n)
        .map(|k| {
            let k = k.clamp(1, n - 2);
            (x[k + 1] - 2.0 * x[k] + x[k - 1]) / (dt * dt)
        })
        .collect();
    d[0] = d[1];
    d[n - 1] = d[n - 2];
    d
}

/// Filtered positions, velocities and accelerations of a record of joint
/// positions (`positions[k]` = q at sample k, all of one length), sampled
/// every `dt`: each joint's series filtered by `filter`, then differentiated.
pub fn joint_derivatives(
    positions: &[Vec<f64>],
    dt: f64,
    filter: &ZeroPhaseLowPass,
) -> Result<[Vec<Vec<f64>>; 3], IdentificationError> {
    let n = positions.first().map_or(0, Vec::len);
    if let Some(k) = positions.iter().position(|q| q.len() != n) {
        return Err(IdentificationError::DimensionMismatch {
            what: "joint positions per sample",
            expected: n,
            got: positions[k].len(),
        });
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(IdentificationError::InvalidSetting {
            what: "sample period (s)",
            value: dt,
        });
    }
    let len = positions.len();
    let mut out = [
        vec![vec![0.0; n]; len],
        vec![vec![0.0; n]; len],
        vec![vec![0.0; n]; len],
    ];
    for j in 0..n {
        let series: Vec<f64> = positions.iter().map(|q| q[j]).collect();
        let q = filter.apply(&series)?;
        let qd = central_difference(&q, dt);
        let qdd = second_difference(&q, dt);
        for k in 0..len {
            out[0][k][j] = q[k];
            out[1][k][j] = qd[k];
            out[2][k][j] = qdd[k];
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sine(f: f64, fs: f64, n: usize) -> Vec<f64> {
        (0..n).map(|k| (2.0 * PI * f * k as f64 / fs).sin()).collect()
    }

    #[test]
    fn passband_is_kept_without_phase_and_the_stopband_follows_butterworth() {
        let (fs, fc) = (1000.0, 10.0);
        let f = ZeroPhaseLowPass::butterworth(4, fc, fs).unwrap();
        assert!((f.gain(0.0) - 1.0).abs() < 1e-12);
        // −6 dB (|H|² = ½) at the cutoff, analog Butterworth shape (pre-warped).
        assert!((f.gain(fc) - 0.5).abs() < 1e-9, "{}", f.gain(fc));
        let x = sine(0.5, fs, 4000);
        let y = f.apply(&x).unwrap();
        let err = |range: std::ops::Range<usize>| range.map(|k| (x[k] - y[k]).abs()).fold(0.0, f64::max);
        // Zero phase and unit gain inside; the reflected ends leave a small
        // transient that decays with the least damped pole pair,
        // e^(−sin(π/8)·2π f_c t) for order 4 (≈ 1e-4 per 0.4 s at 10 Hz).
        assert!(
            err(1000..3000) < 1e-9,
            "passband error (gain and phase) {:e}",
            err(1000..3000)
        );
        assert!(err(0..4000) < 1e-4, "end transient {:e}", err(0..4000));
        // A 40 Hz sine comes out scaled by |H(40)|² ≈ 1 / (1 + 4⁸), in phase.
        let x = sine(40.0, fs, 4000);
        let y = f.apply(&x).unwrap();
        let g = f.gain(40.0);
        assert!((g * (1.0 + 4f64.powi(8)) - 1.0).abs() < 0.05, "{g}");
        let mid = 1000..3000;
        let err = mid.map(|k| (y[k] - g * x[k]).abs()).fold(0.0, f64::max);
        assert!(err < 1e-3 * g.max(1e-6) + 1e-9, "stopband {err:e}");
    }

    #[test]
    fn derivatives_of_a_filtered_sine() {
        let (fs, fc, w) = (1000.0, 20.0, 2.0 * PI * 0.7);
        let dt = 1.0 / fs;
        let q: Vec<Vec<f64>> = (0..3000).map(|k| vec![(w * k as f64 * dt).sin(), 0.3]).collect();
        let f = ZeroPhaseLowPass::butterworth(4, fc, fs).unwrap();
        let [qf, qd, qdd] = joint_derivatives(&q, dt, &f).unwrap();
        for k in 300..2700 {
            let t = k as f64 * dt;
            assert!((qf[k][0] - (w * t).sin()).abs() < 1e-6);
            assert!((qd[k][0] - w * (w * t).cos()).abs() < 1e-4, "{k}");
            assert!((qdd[k][0] + w * w * (w * t).sin()).abs() < 1e-3, "{k}");
            assert!((qf[k][1] - 0.3).abs() < 1e-12 && qd[k][1].abs() < 1e-9);
        }
    }

    #[test]
    fn bad_settings_are_typed_errors() {
        assert!(ZeroPhaseLowPass::butterworth(3, 10.0, 1000.0).is_err());
        assert!(ZeroPhaseLowPass::butterworth(4, 600.0, 1000.0).is_err());
        assert!(ZeroPhaseLowPass::butterworth(4, 10.0, f64::NAN).is_err());
        let f = ZeroPhaseLowPass::butterworth(2, 10.0, 1000.0).unwrap();
        assert!(matches!(
            f.apply(&[0.0, f64::INFINITY]),
            Err(IdentificationError::NonFiniteData { index: 1, .. })
        ));
        assert!(joint_derivatives(&[vec![0.0], vec![0.0, 1.0]], 0.01, &f).is_err());
    }
}
