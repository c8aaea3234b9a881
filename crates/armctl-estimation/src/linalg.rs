//! Small dense kernels shared by the estimators: UDUᵀ factorisation (the
//! positive-definiteness check of P(0) and the initial factors of the UD
//! form), input checks and the scalar "plan" of one forgetting step that the
//! covariance and UD forms share so they implement the same update.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector};

use crate::error::EstimationError;
use crate::guards::Forgetting;

/// |x| without relying on std float methods (keeps `no_std` builds free of
/// libm).
#[inline]
pub(crate) fn abs(x: f64) -> f64 {
    if x < 0.0 {
        -x
    } else {
        x
    }
}

/// x − x: exactly 0 when x is finite, NaN when it is ±∞ or NaN. Summing
/// these over several values and comparing the sum with 0 tests all of them
/// with one branch (and vectorises, unlike per-value `is_finite`).
#[inline]
#[allow(clippy::eq_op)]
pub(crate) fn nan_unless_finite(x: f64) -> f64 {
    x - x
}

/// a · b over equal-length slices, summed in index order from the first
/// product (0 for empty slices). Starting from the first product rather than
/// from +0 gives the same number except for the sign of an exactly-zero sum
/// whose every product is −0 (then −0, the IEEE sum of the terms, rather
/// than +0): no nonzero value anywhere downstream can differ.
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut terms = a.iter().zip(b);
    match terms.next() {
        Some((x, y)) => terms.fold(x * y, |s, (x, y)| s + x * y),
        None => 0.0,
    }
}

/// Index of the first non-finite entry.
#[inline]
pub(crate) fn first_non_finite(x: &[f64]) -> Option<usize> {
    x.iter().position(|v| !v.is_finite())
}

/// Check that `p` is finite and symmetric (to a relative 1e-12), then
/// symmetrise it exactly.
pub(crate) fn check_symmetric<D: Dim>(p: &mut OMatrix<f64, D, D>) -> Result<(), EstimationError>
where
    DefaultAllocator: Allocator<D, D>,
{
    let n = p.nrows();
    for i in 0..n {
        for j in 0..n {
            let v = p[(i, j)];
            if !v.is_finite() {
                return Err(EstimationError::InvalidSetting {
                    what: "initial covariance entry",
                    value: v,
                });
            }
        }
    }
    for i in 0..n {
        for j in (i + 1)..n {
            let (a, b) = (p[(i, j)], p[(j, i)]);
            let asym = abs(a - b);
            let size = abs(a).max(abs(b));
            if asym > 1e-12 * size {
                return Err(EstimationError::NotSymmetric {
                    row: i,
                    col: j,
                    asymmetry: asym,
                });
            }
            let m = 0.5 * (a + b);
            p[(i, j)] = m;
            p[(j, i)] = m;
        }
    }
    Ok(())
}

/// Factor a symmetric `p = U diag(d) Uᵀ` with `U` unit upper triangular
/// (Bierman 1977, the factorisation the UD filter propagates). Fails with
/// the first pivot that is not strictly positive, so it doubles as the
/// positive-definiteness test. Only the upper triangle of `p` is read.
pub(crate) fn udu_factor<D: Dim>(
    p: &OMatrix<f64, D, D>,
    u: &mut OMatrix<f64, D, D>,
    d: &mut OVector<f64, D>,
) -> Result<(), EstimationError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    let n = p.nrows();
    u.fill(0.0);
    for j in (0..n).rev() {
        let mut dj = p[(j, j)];
        for k in (j + 1)..n {
            dj -= d[k] * u[(j, k)] * u[(j, k)];
        }
        // Relative pivot test: a pivot that is positive only by rounding is
        // not positive definite in any useful sense.
        if !(dj > 1e-14 * abs(p[(j, j)])) || !dj.is_finite() {
            return Err(EstimationError::NotPositiveDefinite { index: j, value: dj });
        }
        d[j] = dj;
        u[(j, j)] = 1.0;
        for i in 0..j {
            let mut s = p[(i, j)];
            for k in (j + 1)..n {
                s -= d[k] * u[(i, k)] * u[(j, k)];
            }
            u[(i, j)] = s / dj;
        }
    }
    Ok(())
}

/// The constants of one estimator's forgetting step, resolved once at
/// construction (the divisions and products that do not change per sample).
#[derive(Debug, Clone, Copy)]
pub struct Forget {
    /// Exponential or directional.
    pub mode: Forgetting,
    /// μ.
    pub mu: f64,
    /// 1/μ.
    pub inv_mu: f64,
    /// Absolute trace ceiling (∞ if none).
    pub ceiling: f64,
    /// ceiling · μ, the threshold on tr[P − ggᵀ/(μ + r)].
    pub ceiling_mu: f64,
}

impl Forget {
    pub(crate) fn new(mode: Forgetting, mu: f64, ceiling: f64) -> Self {
        Self {
            mode,
            mu,
            inv_mu: 1.0 / mu,
            ceiling,
            ceiling_mu: ceiling * mu,
        }
    }

    /// A plain measurement update (μ = 1, no ceiling): what the second and
    /// later rows of a multi-row sample use, so that the information of one
    /// sample of q rows is R(k) = μ R(k−1) + Σ φᵢφᵢᵀ (forgetting once per
    /// sample, not once per row). The trace cannot grow in such a step, so no
    /// ceiling is needed.
    pub(crate) fn unit() -> Self {
        Self::new(Forgetting::Exponential, 1.0, f64::INFINITY)
    }
}

/// The scalar part of one forgetting step, shared by the covariance and UD
/// forms. With g = P(k−1)φ and r = φᵀP(k−1)φ the new covariance is
///
/// P(k) = scale · (P(k−1) − g gᵀ / (alpha0 + r)) + extra · g gᵀ
///      = scale · P(k−1) − coef · g gᵀ,
///
/// and the gain of Koivo–Guo (11) is P(k)φ = kscale · g.
#[derive(Debug, Clone, Copy)]
pub struct Plan {
    /// Weight of the measurement update (Bierman's "noise variance").
    pub alpha0: f64,
    /// Factor on P(k−1).
    pub scale: f64,
    /// Positive rank-one term added after the measurement update
    /// (directional forgetting's Agee–Turner step).
    pub extra: f64,
    /// Coefficient of g gᵀ in the covariance form.
    pub coef: f64,
    /// P(k)φ = kscale · g.
    pub kscale: f64,
    /// The forgetting factor actually used.
    pub mu_eff: f64,
    /// The trace ceiling limited the forgetting.
    pub ceiling_active: bool,
}

/// Below this, φᵀPφ is treated as "no excitation" by directional forgetting.
const NO_EXCITATION: f64 = 1e-300;

/// Plan one step. `trace` = tr P(k−1); `gg` gives gᵀg, asked for only when
/// the trace ceiling could be active (exponential forgetting with
/// tr P(k−1) above C·μ — tr[P − ggᵀ/(μ + r)] ≤ tr P — or directional
/// forgetting). Returns `None` if the inputs show a broken covariance
/// (r < 0 or non-finite, a non-finite trace or gᵀg). An overflowing gᵀg that
/// is not asked for is caught by the forms' pre-check instead (it makes a
/// candidate diagonal entry −∞ or NaN), so the sample is refused either way.
#[inline]
pub(crate) fn plan(f: &Forget, r: f64, trace: f64, gg: impl FnOnce() -> f64) -> Option<Plan> {
    if !(r >= 0.0) || nan_unless_finite(r) + nan_unless_finite(trace) != 0.0 {
        return None;
    }
    let mu = f.mu;
    match f.mode {
        Forgetting::Exponential => {
            // Koivo–Guo (12): P(k) = [P − g gᵀ/(μ + r)] / μ. One division on
            // the common path (1/μ is resolved at construction).
            let inv_den = 1.0 / (mu + r);
            if trace > f.ceiling_mu {
                let gg = finite(gg())?;
                let tr_minus = trace - gg * inv_den;
                if tr_minus > f.ceiling_mu {
                    return Some(capped(f.ceiling, r, trace, gg, mu));
                }
            }
            let scale = f.inv_mu;
            Some(Plan {
                alpha0: mu,
                scale,
                extra: 0.0,
                coef: scale * inv_den,
                kscale: inv_den,
                mu_eff: mu,
                ceiling_active: false,
            })
        }
        Forgetting::Directional => Some(directional(f, r, trace, finite(gg())?)),
    }
}

#[inline]
fn finite(x: f64) -> Option<f64> {
    (nan_unless_finite(x) == 0.0).then_some(x)
}

/// Trace ceiling: an exact RLS step with the forgetting factor
/// μ_eff ∈ (μ, 1] for which tr P(k) = C, i.e.
/// tr[P − ggᵀ/(μ_eff + r)]/μ_eff = C ⇔
/// C μ_eff² + (C r − T) μ_eff + (‖g‖² − r T) = 0, whose constant term is
/// ≤ 0 (‖Pφ‖² ≤ λ_max φᵀPφ ≤ T r): one positive root, taken in the
/// cancellation-free form.
#[cold]
fn capped(ceiling: f64, r: f64, trace: f64, gg: f64, mu: f64) -> Plan {
    let (a, b, c) = (ceiling, ceiling * r - trace, gg - r * trace);
    let disc = sqrt((b * b - 4.0 * a * c).max(0.0));
    let root = if b <= 0.0 {
        (disc - b) / (2.0 * a)
    } else {
        (2.0 * c) / (-b - disc)
    };
    // Not finite / not above μ only through rounding: fall back to 1.
    let mu_eff = if root.is_finite() && root > mu {
        root.min(1.0)
    } else {
        1.0
    };
    let scale = 1.0 / mu_eff;
    let inv_den = 1.0 / (mu_eff + r);
    Plan {
        alpha0: mu_eff,
        scale,
        extra: 0.0,
        coef: scale * inv_den,
        kscale: inv_den,
        mu_eff,
        ceiling_active: true,
    }
}

/// Directional forgetting (Kulhavý 1987; Bittanti, Bolzern & Campi 1990).
fn directional(f: &Forget, r: f64, trace: f64, gg: f64) -> Plan {
    let mu = f.mu;
    if r <= NO_EXCITATION {
        // Nothing to learn and nothing to forget along φ ≈ 0.
        return Plan {
            alpha0: 1.0,
            scale: 1.0,
            extra: 0.0,
            coef: 0.0,
            kscale: 1.0 / (mu + r),
            mu_eff: mu,
            ceiling_active: false,
        };
    }
    // R(k) = R(k−1) + ε φφᵀ with ε = 1 − (1 − μ)/r, so by
    // Sherman–Morrison P(k) = P − ε g gᵀ/(1 + ε r), 1 + ε r = μ + r.
    let den = mu + r;
    let eps = 1.0 - (1.0 - mu) / r;
    let coef = eps / den;
    if trace - coef * gg > f.ceiling {
        // No room to forget: plain μ = 1 measurement update.
        let den1 = 1.0 + r;
        return Plan {
            alpha0: 1.0,
            scale: 1.0,
            extra: 0.0,
            coef: 1.0 / den1,
            kscale: 1.0 / den1,
            mu_eff: 1.0,
            ceiling_active: true,
        };
    }
    Plan {
        alpha0: 1.0,
        scale: 1.0,
        // 1/(1+r) − ε/(μ+r) = (1−μ) / (r (1+r) (μ+r)) ≥ 0
        extra: (1.0 - mu) / (r * (1.0 + r) * den),
        coef,
        kscale: 1.0 / den,
        mu_eff: mu,
        ceiling_active: false,
    }
}

/// Validate a forgetting factor: 0 < μ ≤ 1.
pub(crate) fn check_mu(mu: f64) -> Result<(), EstimationError> {
    if mu > 0.0 && mu <= 1.0 {
        Ok(())
    } else {
        Err(EstimationError::ForgettingFactorOutOfRange { mu })
    }
}

/// Square root of a non-negative finite `x`: the hardware instruction with
/// `std`; without it (no libm in `core`), Newton's iteration from an
/// exponent-halving first guess, which converges to within an ulp.
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sqrt()
    }
    #[cfg(not(feature = "std"))]
    {
        if !(x > 0.0) || x == f64::INFINITY {
            return x;
        }
        // Halving the biased exponent gives a guess within a factor of 2.
        let mut y = f64::from_bits((x.to_bits() >> 1) + (1023u64 << 51));
        for _ in 0..6 {
            y = 0.5 * (y + x / y);
        }
        y
    }
}
