//! Tracking metrics over a log or a time window of it: RMS, max and final
//! joint and hand errors, control effort, saturation, energy — computed
//! over a stored log, or row by row as a run goes ([`MetricsAccumulator`]).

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
        let mut acc = MetricsAccumulator::new(self.layout, &self.prismatic, self.period, t0, t1);
        for r in self.rows() {
            acc.push(r);
        }
        acc.finish()
    }
}

/// [`Metrics`] of the rows with `t0 ≤ t ≤ t1`, accumulated one row at a
/// time: what [`Log::metrics_window`] computes over a stored log, for a run
/// whose rows are not all kept (a streamed or decimated log). Fed the same
/// rows in the same order it gives the same bits. Allocates only in
/// [`MetricsAccumulator::new`] and [`MetricsAccumulator::finish`].
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    layout: Layout,
    prismatic: Vec<bool>,
    period: f64,
    lo: f64,
    hi: f64,
    m: usize,
    sq: Vec<f64>,
    mx: Vec<f64>,
    fin: Vec<f64>,
    usq: Vec<f64>,
    umx: Vec<f64>,
    sat: Vec<usize>,
    any_sat: usize,
    hsq: f64,
    hmx: f64,
    hfin: f64,
    rsq: f64,
    rmx: f64,
    rcount: usize,
    work: f64,
    rot_max: f64,
    /// (t, energy) of the first and last row in the window.
    first: Option<(f64, f64)>,
    last: Option<(f64, f64)>,
}

impl MetricsAccumulator {
    /// An empty window `[t0, t1]` over rows of `layout` (joint kinds
    /// `prismatic`, controller period `period` s).
    pub fn new(layout: Layout, prismatic: &[bool], period: f64, t0: f64, t1: f64) -> Self {
        let n = layout.n;
        let tol = 1e-9 * period.max(1e-9);
        MetricsAccumulator {
            layout,
            prismatic: prismatic.to_vec(),
            period,
            lo: t0 - tol,
            hi: t1 + tol,
            m: 0,
            sq: vec![0.0; n],
            mx: vec![0.0; n],
            fin: vec![f64::NAN; n],
            usq: vec![0.0; n],
            umx: vec![0.0; n],
            sat: vec![0; n],
            any_sat: 0,
            hsq: 0.0,
            hmx: 0.0,
            hfin: f64::NAN,
            rsq: 0.0,
            rmx: 0.0,
            rcount: 0,
            work: 0.0,
            rot_max: f64::NAN,
            first: None,
            last: None,
        }
    }

    /// Whether a row at time `t` belongs to the window.
    pub fn contains(&self, t: f64) -> bool {
        t >= self.lo && t <= self.hi
    }

    /// Adds a log row (ignored when its time is outside the window).
    pub fn push(&mut self, r: &[f64]) {
        let t = r[Layout::T];
        if !self.contains(t) {
            return;
        }
        let l = self.layout;
        let n = l.n;
        self.m += 1;
        let (a, b) = (
            &r[l.tip() + 3..l.tip() + 7],
            &r[l.tipref_rot()..l.tipref_rot() + 4],
        );
        if b[0].is_finite() {
            let dot = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3])
                .abs()
                .min(1.0);
            let angle = 2.0 * dot.acos();
            self.rot_max = if self.rot_max.is_nan() {
                angle
            } else {
                self.rot_max.max(angle)
            };
        }
        let mut s_any = false;
        for i in 0..n {
            let e = (r[l.q() + i] - r[l.qref() + i]).abs();
            self.sq[i] += e * e;
            self.mx[i] = self.mx[i].max(e);
            self.fin[i] = e;
            if !self.prismatic[i] {
                self.rsq += e * e;
                self.rmx = self.rmx.max(e);
                self.rcount += 1;
            }
            let ua = r[l.ua() + i];
            self.usq[i] += ua * ua;
            self.umx[i] = self.umx[i].max(ua.abs());
            if r[l.u() + i] != ua {
                self.sat[i] += 1;
                s_any = true;
            }
            self.work += (r[l.tau() + i] * r[l.qd() + i]).abs() * self.period;
        }
        if s_any {
            self.any_sat += 1;
        }
        let mut h2 = 0.0;
        for c in 0..3 {
            let d = r[l.tip() + c] - r[l.tipref() + c];
            h2 += d * d;
        }
        self.hsq += h2;
        // f64::max would drop a NaN (a plant without a tip pose): keep it
        self.hmx = if h2.is_nan() || self.hmx.is_nan() {
            f64::NAN
        } else {
            self.hmx.max(h2.sqrt())
        };
        self.hfin = h2.sqrt();
        let te = (t, r[l.energy()]);
        if self.first.is_none() {
            self.first = Some(te);
        }
        self.last = Some(te);
    }

    /// Samples in the window so far.
    pub fn samples(&self) -> usize {
        self.m
    }

    /// The metrics of the rows pushed so far.
    pub fn finish(&self) -> Metrics {
        let mf = self.m.max(1) as f64;
        let rc = self.rcount;
        Metrics {
            t0: self.first.map_or(f64::NAN, |f| f.0),
            t1: self.last.map_or(f64::NAN, |f| f.0),
            samples: self.m,
            rms_error_per_joint: self.sq.iter().map(|s| (s / mf).sqrt()).collect(),
            max_error_per_joint: self.mx.clone(),
            final_error_per_joint: self.fin.clone(),
            rms_error_revolute_rad: if rc > 0 {
                (self.rsq / rc as f64).sqrt()
            } else {
                f64::NAN
            },
            max_error_revolute_rad: if rc > 0 { self.rmx } else { f64::NAN },
            rms_hand_error_m: (self.hsq / mf).sqrt(),
            max_hand_error_m: self.hmx,
            final_hand_error_m: self.hfin,
            max_orientation_error_rad: self.rot_max,
            rms_command_per_joint: self.usq.iter().map(|s| (s / mf).sqrt()).collect(),
            max_command_per_joint: self.umx.clone(),
            saturated_fraction: self.any_sat as f64 / mf,
            saturated_fraction_per_joint: self.sat.iter().map(|&s| s as f64 / mf).collect(),
            actuator_work_j: self.work,
            energy_change_j: match (self.first, self.last) {
                (Some(a), Some(b)) => b.1 - a.1,
                _ => f64::NAN,
            },
        }
    }
}
