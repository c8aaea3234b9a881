//! The optimised update path equals, bit for bit, a plain transcription of
//! the covariance-form update as it was written before the speed work (one
//! loop per equation, no caching, no lazy checks, no double buffer): θ̂, every
//! entry of P, every report field and every counter, over long random runs
//! that visit every branch — exponential and directional forgetting, the
//! trace ceiling, resets (periodic, trace floor, residual, on breakdown),
//! projection, non-finite regressors and targets, zero excitation and the
//! overflow of the unguarded update. Single output (fixed and dynamic size)
//! and shared-P multi-output. (The only possible difference, none of these
//! runs meets it: the optimised sums start from their first term instead of
//! +0, so a sum whose every term is −0 is −0 rather than +0.)

// The reference is written the way the equations read, index loops and all.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

mod common;

use armctl_estimation::{
    DynMultiRls, DynRls, EstimatorDiagnostics, FixedRls, Forgetting, Guards, MultiOutputDiagnostics,
    MultiOutputEstimator, ParamBound, RecursiveEstimator, ResetPolicy, SkipReason, TraceCeiling,
    UpdateReport, UpdateStatus,
};
use common::Rng;

/// The reference: Koivo–Guo (11)–(12) with the guards, written out.
struct Reference {
    mu: f64,
    guards: Guards,
    ceiling: f64,
    /// Θ column-major p × m.
    theta: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// P column-major p × p.
    p: Vec<f64>,
    p0: Vec<f64>,
    n: usize,
    m: usize,
    applied: u64,
    skipped: u64,
    breakdowns: u64,
    ceiling_hits: u64,
    projections: u64,
    resets: u64,
}

struct Plan {
    scale: f64,
    coef: f64,
    kscale: f64,
    mu_eff: f64,
    ceiling_active: bool,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |s, (x, y)| s + x * y)
}

impl Reference {
    fn new(mu: f64, theta0: &[f64], m: usize, p0: f64, guards: Guards) -> Self {
        let n = theta0.len() / m;
        let mut p = vec![0.0; n * n];
        for i in 0..n {
            p[i * n + i] = p0;
        }
        let trace0: f64 = (0..n).fold(0.0, |t, i| t + p[i * n + i]);
        let ceiling = match guards.trace_ceiling {
            TraceCeiling::None => f64::INFINITY,
            TraceCeiling::RelativeToInitial(f) => f * trace0,
            TraceCeiling::Absolute(c) => c,
            _ => unreachable!(),
        };
        Self {
            mu,
            guards,
            ceiling,
            theta: theta0.to_vec(),
            lower: vec![f64::NEG_INFINITY; n * m],
            upper: vec![f64::INFINITY; n * m],
            p0: p.clone(),
            p,
            n,
            m,
            applied: 0,
            skipped: 0,
            breakdowns: 0,
            ceiling_hits: 0,
            projections: 0,
            resets: 0,
        }
    }

    fn plan(&self, r: f64, trace: f64, gg: f64) -> Option<Plan> {
        if !(r >= 0.0) || !r.is_finite() || !gg.is_finite() || !trace.is_finite() {
            return None;
        }
        let (mu, ceiling) = (self.mu, self.ceiling);
        match self.guards.forgetting {
            Forgetting::Exponential => {
                let inv_den = 1.0 / (mu + r);
                let tr_minus = trace - gg * inv_den;
                if tr_minus > ceiling * mu {
                    let (a, b, c) = (ceiling, ceiling * r - trace, gg - r * trace);
                    let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
                    let root = if b <= 0.0 {
                        (disc - b) / (2.0 * a)
                    } else {
                        (2.0 * c) / (-b - disc)
                    };
                    let mu_eff = if root.is_finite() && root > mu {
                        root.min(1.0)
                    } else {
                        1.0
                    };
                    let scale = 1.0 / mu_eff;
                    let inv_den = 1.0 / (mu_eff + r);
                    return Some(Plan {
                        scale,
                        coef: scale * inv_den,
                        kscale: inv_den,
                        mu_eff,
                        ceiling_active: true,
                    });
                }
                let scale = 1.0 / mu;
                Some(Plan {
                    scale,
                    coef: scale * inv_den,
                    kscale: inv_den,
                    mu_eff: mu,
                    ceiling_active: false,
                })
            }
            Forgetting::Directional => {
                if r <= 1e-300 {
                    return Some(Plan {
                        scale: 1.0,
                        coef: 0.0,
                        kscale: 1.0 / (mu + r),
                        mu_eff: mu,
                        ceiling_active: false,
                    });
                }
                let den = mu + r;
                let eps = 1.0 - (1.0 - mu) / r;
                let coef = eps / den;
                if trace - coef * gg > ceiling {
                    let den1 = 1.0 + r;
                    return Some(Plan {
                        scale: 1.0,
                        coef: 1.0 / den1,
                        kscale: 1.0 / den1,
                        mu_eff: 1.0,
                        ceiling_active: true,
                    });
                }
                Some(Plan {
                    scale: 1.0,
                    coef,
                    kscale: 1.0 / den,
                    mu_eff: mu,
                    ceiling_active: false,
                })
            }
            _ => unreachable!(),
        }
    }

    fn skipped(&self, status: UpdateStatus) -> UpdateReport {
        UpdateReport {
            status,
            prior_residual: 0.0,
            posterior_residual: 0.0,
            excitation: 0.0,
            effective_forgetting: self.mu,
            ceiling_active: false,
            projected: false,
            covariance_reset: false,
        }
    }

    fn breakdown(&mut self) -> UpdateReport {
        self.breakdowns += 1;
        let mut rep = self.skipped(UpdateStatus::Skipped(SkipReason::NumericalBreakdown));
        if self.guards.reset.on_breakdown {
            self.p.copy_from_slice(&self.p0);
            self.resets += 1;
            rep.covariance_reset = true;
        }
        rep
    }

    fn update(&mut self, phi: &[f64], y: &[f64]) -> UpdateReport {
        let (n, m) = (self.n, self.m);
        if let Some(index) = phi.iter().position(|v| !v.is_finite()) {
            self.skipped += 1;
            return self.skipped(UpdateStatus::Skipped(SkipReason::NonFiniteRegressor { index }));
        }
        if let Some(output) = y.iter().position(|v| !v.is_finite()) {
            self.skipped += 1;
            return self.skipped(UpdateStatus::Skipped(SkipReason::NonFiniteTarget { output }));
        }
        let prior: Vec<f64> = (0..m)
            .map(|i| y[i] - dot(&self.theta[i * n..(i + 1) * n], phi))
            .collect();
        let emax = prior.iter().fold(0.0f64, |a, e| a.max(e.abs()));
        let mut g = vec![0.0; n];
        let (mut r, mut gg, mut trace) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let s = dot(&self.p[i * n..(i + 1) * n], phi);
            g[i] = s;
            r += phi[i] * s;
            gg += s * s;
            trace += self.p[i * n + i];
        }
        let Some(pl) = self.plan(r, trace, gg) else {
            return self.breakdown();
        };
        let mut new_trace = 0.0;
        let mut ok = true;
        for i in 0..n {
            let dii = pl.scale * self.p[i * n + i] - pl.coef * (g[i] * g[i]);
            ok &= dii > 0.0 && dii.is_finite() && (pl.kscale * emax * g[i]).is_finite();
            new_trace += dii;
        }
        if !ok || !new_trace.is_finite() {
            return self.breakdown();
        }
        for i in 0..m {
            let step = pl.kscale * prior[i];
            for j in 0..n {
                self.theta[i * n + j] += step * g[j];
            }
        }
        for j in 0..n {
            for i in 0..n {
                self.p[j * n + i] = pl.scale * self.p[j * n + i] - pl.coef * (g[i] * g[j]);
            }
        }
        let mut projected = false;
        for k in 0..n * m {
            let (v, moved) = ParamBound::interval(self.lower[k], self.upper[k]).project(self.theta[k]);
            self.theta[k] = v;
            projected |= moved;
        }
        let post: Vec<f64> = (0..m)
            .map(|i| y[i] - dot(&self.theta[i * n..(i + 1) * n], phi))
            .collect();
        self.applied += 1;
        self.ceiling_hits += pl.ceiling_active as u64;
        self.projections += projected as u64;
        let rp = self.guards.reset;
        let reset = rp.every.is_some_and(|k| self.applied % k == 0)
            || rp.trace_below.is_some_and(|t| new_trace < t)
            || rp.prior_residual_above.is_some_and(|t| emax > t);
        if reset {
            self.p.copy_from_slice(&self.p0);
            self.resets += 1;
        }
        let largest = |x: &[f64]| {
            x.iter()
                .fold(0.0f64, |a, &v| if v.abs() > a.abs() { v } else { a })
        };
        UpdateReport {
            status: UpdateStatus::Applied,
            prior_residual: if m == 1 { prior[0] } else { largest(&prior) },
            posterior_residual: if m == 1 { post[0] } else { largest(&post) },
            excitation: r,
            effective_forgetting: pl.mu_eff,
            ceiling_active: pl.ceiling_active,
            projected,
            covariance_reset: reset,
        }
    }
}

fn same_bits(what: &str, k: usize, a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(
            x.to_bits(),
            y.to_bits(),
            "step {k}: {what}[{i}] = {x:e} vs reference {y:e}"
        );
    }
}

/// Reports agree field by field (residuals to the bit, except that the
/// multi-output "largest residual" may differ in the sign of a zero).
fn same_report(k: usize, a: &UpdateReport, b: &UpdateReport, exact_sign: bool) {
    assert_eq!(a.status, b.status, "step {k}");
    for (name, x, y) in [
        ("prior", a.prior_residual, b.prior_residual),
        ("posterior", a.posterior_residual, b.posterior_residual),
        ("excitation", a.excitation, b.excitation),
        ("mu_eff", a.effective_forgetting, b.effective_forgetting),
    ] {
        if exact_sign {
            assert_eq!(x.to_bits(), y.to_bits(), "step {k}: {name} {x:e} vs {y:e}");
        } else {
            assert!(x == y, "step {k}: {name} {x:e} vs {y:e}");
        }
    }
    assert_eq!(
        (a.ceiling_active, a.projected, a.covariance_reset),
        (b.ceiling_active, b.projected, b.covariance_reset),
        "step {k}"
    );
}

fn guard_sets() -> Vec<Guards> {
    let reset = ResetPolicy {
        every: Some(97),
        trace_below: Some(1e-3),
        prior_residual_above: Some(50.0),
        on_breakdown: true,
    };
    vec![
        Guards::default(),
        Guards::none(),
        Guards::directional(),
        Guards::default().with_trace_ceiling(TraceCeiling::Absolute(3.0)),
        Guards::directional().with_trace_ceiling(TraceCeiling::Absolute(2.0)),
        Guards::default().with_reset(reset),
        Guards::none().with_reset(ResetPolicy {
            on_breakdown: true,
            ..ResetPolicy::default()
        }),
    ]
}

/// Sample k of a script that visits every branch: rich excitation, a
/// stretch exciting only two directions (the ceiling), zero excitation,
/// non-finite regressor and target entries, an outlier (residual reset).
fn sample(rng: &mut Rng, k: usize, phi: &mut [f64], y: &mut [f64]) {
    let phase = (k / 150) % 4;
    for (i, v) in phi.iter_mut().enumerate() {
        *v = match phase {
            1 if i > 1 => 0.0,
            2 => 0.0,
            _ => rng.uniform() * (1.0 + i as f64),
        };
    }
    for (i, v) in y.iter_mut().enumerate() {
        *v = 0.7 * phi[0] - 0.3 * phi[phi.len() - 1] + 0.1 * i as f64 + 0.05 * rng.uniform();
    }
    match k % 53 {
        7 => phi[k % phi.len()] = f64::NAN,
        19 => y[k % y.len()] = f64::INFINITY,
        31 => phi[0] = f64::NEG_INFINITY,
        41 => y[0] = 1e3,
        _ => {}
    }
}

fn run_single<E: RecursiveEstimator + EstimatorDiagnostics>(
    mut est: E,
    mu: f64,
    guards: Guards,
    seed: u64,
) -> armctl_estimation::EstimatorStats {
    let n = est.n_params();
    let theta0 = est.parameters().to_vec();
    let mut reference = Reference::new(mu, &theta0, 1, 10.0, guards);
    est.set_bound(1, ParamBound::interval(-0.2, 0.25)).unwrap();
    reference.lower[1] = -0.2;
    reference.upper[1] = 0.25;
    reference.theta[1] = ParamBound::interval(-0.2, 0.25).project(reference.theta[1]).0;
    let mut rng = Rng::new(seed);
    let (mut phi, mut y) = (vec![0.0; n], [0.0]);
    for k in 0..3000 {
        sample(&mut rng, k, &mut phi, &mut y);
        let status = est.update(&phi, y[0]).unwrap();
        let want = reference.update(&phi, &y);
        let got = est.last_report().unwrap();
        assert_eq!(status, got.status);
        same_report(k, &got, &want, true);
        same_bits("theta", k, est.parameters(), &reference.theta);
        let p: Vec<f64> = (0..n * n)
            .map(|i| est.covariance_entry(i % n, i / n).unwrap())
            .collect();
        same_bits("P", k, &p, &reference.p);
        let trace = (0..n).fold(0.0, |t, i| t + reference.p[i * n + i]);
        assert_eq!(
            est.covariance_trace().to_bits(),
            f64::to_bits(trace),
            "step {k}: trace"
        );
    }
    let s = est.stats();
    assert_eq!(
        (
            s.applied,
            s.skipped_non_finite,
            s.breakdowns,
            s.ceiling_hits,
            s.projections,
            s.resets
        ),
        (
            reference.applied,
            reference.skipped,
            reference.breakdowns,
            reference.ceiling_hits,
            reference.projections,
            reference.resets
        )
    );
    assert!(s.applied > 500 && s.skipped_non_finite > 100, "{s:?}");
    s
}

#[test]
fn single_output_update_equals_the_reference_bit_for_bit() {
    let mut total = armctl_estimation::EstimatorStats::default();
    for (g, guards) in guard_sets().into_iter().enumerate() {
        for mu in [0.95, 0.6] {
            let seed = 17 + g as u64;
            let runs = [
                run_single(
                    FixedRls::<5>::from_array(mu, [0.5, 0.1, 0.0, -0.3, 1.0], 10.0, guards).unwrap(),
                    mu,
                    guards,
                    seed,
                ),
                run_single(
                    DynRls::from_slice(mu, &[0.5, 0.1, 0.0], 10.0, guards).unwrap(),
                    mu,
                    guards,
                    seed,
                ),
            ];
            for s in runs {
                total.breakdowns += s.breakdowns;
                total.ceiling_hits += s.ceiling_hits;
                total.projections += s.projections;
                total.resets += s.resets;
            }
        }
    }
    // Every branch was visited somewhere.
    assert!(
        total.breakdowns > 0 && total.ceiling_hits > 0 && total.projections > 0 && total.resets > 0,
        "{total:?}"
    );
}

#[test]
fn the_unguarded_overflow_is_refused_exactly_as_the_reference_refuses_it() {
    let mu = 0.5;
    let guards = Guards::none();
    let mut est = FixedRls::<3>::from_array(mu, [0.0; 3], 10.0, guards).unwrap();
    let mut reference = Reference::new(mu, &[0.0; 3], 1, 10.0, guards);
    for k in 0..1200 {
        let status = est.update(&[0.0; 3], 0.5).unwrap();
        let want = reference.update(&[0.0; 3], &[0.5]);
        same_report(k, &est.last_report().unwrap(), &want, true);
        assert_eq!(status, want.status);
        same_bits("theta", k, est.parameters(), &reference.theta);
    }
    assert!(reference.breakdowns > 0, "the overflow was not reached");
    assert_eq!(est.stats().breakdowns, reference.breakdowns);
}

#[test]
fn shared_p_multi_output_update_equals_the_reference_bit_for_bit() {
    let (n, m) = (4, 3);
    for (g, guards) in guard_sets().into_iter().enumerate() {
        let mu = 0.9;
        let theta0: Vec<f64> = (0..n * m).map(|i| 0.1 * i as f64).collect();
        let mut est = DynMultiRls::new(
            mu,
            nalgebra::DMatrix::from_column_slice(n, m, &theta0),
            10.0,
            guards,
        )
        .unwrap();
        let mut reference = Reference::new(mu, &theta0, m, 10.0, guards);
        est.set_bound(2, 1, ParamBound::at_least(0.3)).unwrap();
        reference.lower[2 + n] = 0.3;
        reference.theta[2 + n] = reference.theta[2 + n].max(0.3);
        let mut rng = Rng::new(99 + g as u64);
        let (mut phi, mut y) = (vec![0.0; n], vec![0.0; m]);
        for k in 0..2000 {
            sample(&mut rng, k, &mut phi, &mut y);
            let status = est.update(&phi, &y).unwrap();
            let want = reference.update(&phi, &y);
            let got = est.last_report().unwrap();
            assert_eq!(status, got.status);
            same_report(k, &got, &want, false);
            same_bits("theta", k, est.parameters(), &reference.theta);
            same_bits("P", k, est.covariance().as_slice(), &reference.p);
            if status.is_applied() {
                for i in 0..m {
                    let e = y[i] - dot(&reference.theta[i * n..(i + 1) * n], &phi);
                    assert_eq!(est.posterior_residual(i).unwrap().to_bits(), e.to_bits());
                }
            } else {
                assert_eq!(est.prior_residual(0), None);
            }
        }
        assert_eq!(est.stats().applied, reference.applied);
        assert_eq!(est.stats().resets, reference.resets);
    }
}
