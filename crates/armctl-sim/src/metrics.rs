//! Tracking metrics over a log or a time window of it: RMS, max and final
//! joint and hand errors, control effort, saturation, energy.

use crate::log::{Layout, Log};

/// Metrics of a run (or a window `[t0, t1]` of it). Joint errors are in rad
/// for revolute and m for prismatic joints, hand errors in m.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Metrics {
    /// Window start (s).
    pub t0: f64,
    /// Window end (s).
    pub t1: f64,
    /// Samples in the window.
    pub samples: usize,
    /// RMS of `q − q_ref` per joint.
    pub rms_error_per_joint: Vec<f64>,
    /// Max |q − q_ref| per joint.
    pub max_error_per_joint: Vec<f64>,
    /// |q − q_ref| per joint at the last sample of the window.
    pub final_error_per_joint: Vec<f64>,
    /// RMS over the revolute joints of `q − q_ref` (rad; NaN if none).
    pub rms_error_revolute_rad: f64,
    /// Max over the revolute joints (rad).
    pub max_error_revolute_rad: f64,
    /// RMS hand position error ‖p − p_ref‖ (m).
    pub rms_hand_error_m: f64,
    /// Max hand position error (m).
    pub max_hand_error_m: f64,
    /// Hand position error at the last sample (m).
    pub final_hand_error_m: f64,
    /// Max angle between the tip orientation and the reference's (rad; NaN
    /// when the reference prescribes no orientation).
    pub max_orientation_error_rad: f64,
    /// RMS of the applied command per joint (N m, N or V).
    pub rms_command_per_joint: Vec<f64>,
    /// Max |applied command| per joint.
    pub max_command_per_joint: Vec<f64>,
    /// Fraction of samples at which at least one joint's command was saturated.
    pub saturated_fraction: f64,
    /// Fraction of samples saturated, per joint.
    pub saturated_fraction_per_joint: Vec<f64>,
    /// Σ_k Σ_i |τ_i q̇_i| T: mechanical work the drives did (J, sample-rate estimate).
    pub actuator_work_j: f64,
    /// Mechanical energy at the last sample minus the first (J).
    pub energy_change_j: f64,
}

impl Log {
    /// Metrics over the whole log.
    pub fn metrics(&self) -> Metrics {
        self.metrics_window(f64::NEG_INFINITY, f64::INFINITY)
    }

    /// Metrics over the samples with `t0 ≤ t ≤ t1` (a small tolerance on the ends).
    pub fn metrics_window(&self, t0: f64, t1: f64) -> Metrics {
        let l: Layout = self.layout;
        let n = l.n;
        let tol = 1e-9 * self.period.max(1e-9);
        let rows: Vec<&[f64]> = self
            .rows()
            .filter(|r| r[Layout::T] >= t0 - tol && r[Layout::T] <= t1 + tol)
            .collect();
        let m = rows.len();
        let mut sq = vec![0.0; n];
        let mut mx = vec![0.0f64; n];
        let mut fin = vec![f64::NAN; n];
        let mut usq = vec![0.0; n];
        let mut umx = vec![0.0f64; n];
        let mut sat = vec![0usize; n];
        let mut any_sat = 0usize;
        let (mut hsq, mut hmx, mut hfin) = (0.0, 0.0f64, f64::NAN);
        let (mut rsq, mut rmx, mut rcount) = (0.0, 0.0f64, 0usize);
        let mut work = 0.0;
        let mut rot_max = f64::NAN;
        for r in &rows {
            let (a, b) = (
                &r[l.tip() + 3..l.tip() + 7],
                &r[l.tipref_rot()..l.tipref_rot() + 4],
            );
            if b[0].is_finite() {
                let dot = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3])
                    .abs()
                    .min(1.0);
                let angle = 2.0 * dot.acos();
                rot_max = if rot_max.is_nan() {
                    angle
                } else {
                    rot_max.max(angle)
                };
            }
            let mut s_any = false;
            for i in 0..n {
                let e = (r[l.q() + i] - r[l.qref() + i]).abs();
                sq[i] += e * e;
                mx[i] = mx[i].max(e);
                fin[i] = e;
                if !self.prismatic[i] {
                    rsq += e * e;
                    rmx = rmx.max(e);
                    rcount += 1;
                }
                let ua = r[l.ua() + i];
                usq[i] += ua * ua;
                umx[i] = umx[i].max(ua.abs());
                if r[l.u() + i] != ua {
                    sat[i] += 1;
                    s_any = true;
                }
                work += (r[l.tau() + i] * r[l.qd() + i]).abs() * self.period;
            }
            if s_any {
                any_sat += 1;
            }
            let mut h2 = 0.0;
            for c in 0..3 {
                let d = r[l.tip() + c] - r[l.tipref() + c];
                h2 += d * d;
            }
            hsq += h2;
            hmx = hmx.max(h2.sqrt());
            hfin = h2.sqrt();
        }
        let mf = m.max(1) as f64;
        let energy_change = match (rows.first(), rows.last()) {
            (Some(a), Some(b)) => b[l.energy()] - a[l.energy()],
            _ => f64::NAN,
        };
        Metrics {
            t0: rows.first().map_or(f64::NAN, |r| r[Layout::T]),
            t1: rows.last().map_or(f64::NAN, |r| r[Layout::T]),
            samples: m,
            rms_error_per_joint: sq.iter().map(|s| (s / mf).sqrt()).collect(),
            max_error_per_joint: mx,
            final_error_per_joint: fin,
            rms_error_revolute_rad: if rcount > 0 {
                (rsq / rcount as f64).sqrt()
            } else {
                f64::NAN
            },
            max_error_revolute_rad: if rcount > 0 { rmx } else { f64::NAN },
            rms_hand_error_m: (hsq / mf).sqrt(),
            max_hand_error_m: hmx,
            final_hand_error_m: hfin,
            max_orientation_error_rad: rot_max,
            rms_command_per_joint: usq.iter().map(|s| (s / mf).sqrt()).collect(),
            max_command_per_joint: umx,
            saturated_fraction: any_sat as f64 / mf,
            saturated_fraction_per_joint: sat.iter().map(|&s| s as f64 / mf).collect(),
            actuator_work_j: work,
            energy_change_j: energy_change,
        }
    }
}
