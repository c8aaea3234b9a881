//! Fixed-step RK4, semi-implicit (symplectic) Euler, and adaptive
//! Dormand–Prince 5(4) over a second-order system `x = [q; v]`, `ẋ = [v; a]`.
//!
//! Every integrator works in preallocated stage buffers ([`IntegratorWorkspace`])
//! so a step allocates nothing. The input is held constant over a call
//! (zero-order hold), which is what a sampled controller gives the plant.

use std::fmt;

/// A continuous second-order system: positions `q` and velocities `v` of
/// equal length, and accelerations `a = f(q, v)` under the held input.
pub trait SecondOrderSystem {
    /// Number of position (and velocity) coordinates.
    fn dim(&self) -> usize;
    /// Accelerations at `(q, v)` into `a`. Errors abort the step.
    fn acceleration(&mut self, q: &[f64], v: &[f64], a: &mut [f64]) -> Result<(), StepFailure>;
}

/// Why an integration step could not be completed (wrapped by the plant
/// into a [`PlantError`](crate::error::PlantError)).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum StepFailure {
    /// The right-hand side failed: the dynamics error is the
    /// [`source`](std::error::Error::source).
    Dynamics(armctl_dynamics::DynamicsError),
    /// An adaptive step produced a non-finite state estimate.
    NonFiniteState,
    /// The adaptive step size fell below its minimum.
    StepSizeUnderflow {
        /// Step size reached (s).
        h: f64,
    },
}

impl fmt::Display for StepFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepFailure::Dynamics(_) => f.write_str("dynamics failed"),
            StepFailure::NonFiniteState => f.write_str("non-finite state during adaptive step"),
            StepFailure::StepSizeUnderflow { h } => {
                write!(f, "adaptive step size underflow (h = {h:e} s)")
            }
        }
    }
}

impl std::error::Error for StepFailure {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            StepFailure::Dynamics(e) => Some(e),
            _ => None,
        }
    }
}

/// Integration method of a plant. In a scenario file: `"rk4"`,
/// `"semi_implicit_euler"` or `{ rk45 = { rtol = 1e-8, atol = 1e-10 } }`
/// (`h_min` 1e-12 s unless given).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta, one step of `dt` (four evaluations).
    Rk4,
    /// Semi-implicit Euler: `v⁺ = v + h a(q, v)`, `q⁺ = q + h v⁺` (one evaluation, symplectic).
    SemiImplicitEuler,
    /// Dormand–Prince 5(4) with FSAL and error control over each `dt` interval.
    #[cfg_attr(feature = "serde", serde(rename = "rk45"))]
    DormandPrince {
        /// Relative tolerance.
        #[cfg_attr(feature = "serde", serde(default = "default_rtol"))]
        rtol: f64,
        /// Absolute tolerance.
        #[cfg_attr(feature = "serde", serde(default = "default_atol"))]
        atol: f64,
        /// Smallest step allowed before failing (s).
        #[cfg_attr(feature = "serde", serde(default = "default_h_min"))]
        h_min: f64,
    },
}

#[cfg(feature = "serde")]
fn default_rtol() -> f64 {
    1e-8
}
#[cfg(feature = "serde")]
fn default_atol() -> f64 {
    1e-10
}
#[cfg(feature = "serde")]
fn default_h_min() -> f64 {
    1e-12
}

impl Integrator {
    /// Dormand–Prince with tolerances and `h_min = 1e-12` s.
    pub fn dormand_prince(rtol: f64, atol: f64) -> Self {
        Integrator::DormandPrince {
            rtol,
            atol,
            h_min: 1e-12,
        }
    }
    /// Short name used in logs (`rk4`, `semi_implicit_euler`, `rk45`).
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Rk4 => "rk4",
            Integrator::SemiImplicitEuler => "semi_implicit_euler",
            Integrator::DormandPrince { .. } => "rk45",
        }
    }
}

/// Stage buffers for any of the integrators, sized once.
#[derive(Debug, Clone)]
pub struct IntegratorWorkspace {
    n: usize,
    // seven stages of [dq; dv] plus trial state
    k: [Vec<f64>; 7],
    xq: Vec<f64>,
    xv: Vec<f64>,
    yq: Vec<f64>,
    yv: Vec<f64>,
    a: Vec<f64>,
    /// Last accepted adaptive step size (carried between calls).
    h_last: f64,
    /// Right-hand-side evaluations since creation (for overhead measurement).
    pub evaluations: u64,
}

impl IntegratorWorkspace {
    /// Buffers for a system with `n` coordinates.
    pub fn new(n: usize) -> Self {
        let v = || vec![0.0; 2 * n];
        IntegratorWorkspace {
            n,
            k: [v(), v(), v(), v(), v(), v(), v()],
            xq: vec![0.0; n],
            xv: vec![0.0; n],
            yq: vec![0.0; n],
            yv: vec![0.0; n],
            a: vec![0.0; n],
            h_last: 0.0,
            evaluations: 0,
        }
    }
    /// Forget the adaptive step-size memory (after the state is set from outside).
    pub fn invalidate(&mut self) {
        self.h_last = 0.0;
    }
}

/// Evaluate `[q̇; v̇] = [v; a(q, v)]` into `out`.
fn eval<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    q: &[f64],
    v: &[f64],
    a: &mut [f64],
    out: &mut [f64],
    counter: &mut u64,
) -> Result<(), StepFailure> {
    let n = q.len();
    sys.acceleration(q, v, a)?;
    *counter += 1;
    out[..n].copy_from_slice(v);
    out[n..].copy_from_slice(a);
    Ok(())
}

/// Advances `(q, v)` by `dt` with `method`; returns the number of internal steps taken.
pub fn integrate<S: SecondOrderSystem + ?Sized>(
    method: Integrator,
    sys: &mut S,
    ws: &mut IntegratorWorkspace,
    q: &mut [f64],
    v: &mut [f64],
    dt: f64,
) -> Result<usize, StepFailure> {
    debug_assert_eq!(q.len(), ws.n);
    match method {
        Integrator::Rk4 => rk4(sys, ws, q, v, dt).map(|_| 1),
        Integrator::SemiImplicitEuler => {
            let IntegratorWorkspace { a, evaluations, .. } = ws;
            sys.acceleration(q, v, a)?;
            *evaluations += 1;
            for i in 0..q.len() {
                v[i] += dt * a[i];
                q[i] += dt * v[i];
            }
            Ok(1)
        }
        Integrator::DormandPrince { rtol, atol, h_min } => dopri(sys, ws, q, v, dt, rtol, atol, h_min),
    }
}

fn rk4<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    ws: &mut IntegratorWorkspace,
    q: &mut [f64],
    v: &mut [f64],
    h: f64,
) -> Result<(), StepFailure> {
    let n = ws.n;
    let IntegratorWorkspace {
        k,
        xq,
        xv,
        a,
        evaluations,
        ..
    } = ws;
    let [k1, k2, k3, k4, ..] = k;
    eval(sys, q, v, a, k1, evaluations)?;
    for i in 0..n {
        xq[i] = q[i] + 0.5 * h * k1[i];
        xv[i] = v[i] + 0.5 * h * k1[n + i];
    }
    eval(sys, xq, xv, a, k2, evaluations)?;
    for i in 0..n {
        xq[i] = q[i] + 0.5 * h * k2[i];
        xv[i] = v[i] + 0.5 * h * k2[n + i];
    }
    eval(sys, xq, xv, a, k3, evaluations)?;
    for i in 0..n {
        xq[i] = q[i] + h * k3[i];
        xv[i] = v[i] + h * k3[n + i];
    }
    eval(sys, xq, xv, a, k4, evaluations)?;
    let c = h / 6.0;
    for i in 0..n {
        q[i] += c * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        v[i] += c * (k1[n + i] + 2.0 * k2[n + i] + 2.0 * k3[n + i] + k4[n + i]);
    }
    Ok(())
}

// Dormand–Prince 5(4) tableau (Hairer, Nørsett & Wanner, Table 5.2).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights minus fourth-order weights (error estimate).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

#[allow(clippy::too_many_arguments)]
fn dopri<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    ws: &mut IntegratorWorkspace,
    q: &mut [f64],
    v: &mut [f64],
    dt: f64,
    rtol: f64,
    atol: f64,
    h_min: f64,
) -> Result<usize, StepFailure> {
    let _ = C; // the system is autonomous under a held input; nodes kept for reference
    let n = ws.n;
    let mut t = 0.0;
    let mut h = if ws.h_last > 0.0 { ws.h_last.min(dt) } else { dt };
    let mut steps = 0;
    let IntegratorWorkspace {
        k,
        yq,
        yv,
        a,
        evaluations,
        h_last,
        ..
    } = ws;
    // The held input may have changed since the last call, so the first
    // stage is always re-evaluated (FSAL is used only inside an interval).
    eval(sys, q, v, a, &mut k[0], evaluations)?;
    while t < dt * (1.0 - 1e-12) {
        let last = t + h >= dt * (1.0 - 1e-12);
        if last {
            h = dt - t;
        }
        // stages 2..7
        for s in 1..7 {
            for i in 0..n {
                let mut dq = 0.0;
                let mut dv = 0.0;
                for (j, &aij) in A[s].iter().enumerate().take(s) {
                    if aij != 0.0 {
                        dq += aij * k[j][i];
                        dv += aij * k[j][n + i];
                    }
                }
                yq[i] = q[i] + h * dq;
                yv[i] = v[i] + h * dv;
            }
            let (done, rest) = k.split_at_mut(s);
            let _ = done;
            eval(sys, yq, yv, a, &mut rest[0], evaluations)?;
        }
        // yq, yv now hold the fifth-order solution (stage 7 is at it: FSAL)
        let mut err2 = 0.0;
        for i in 0..2 * n {
            let mut e = 0.0;
            for (j, &ej) in E.iter().enumerate() {
                e += ej * k[j][i];
            }
            e *= h;
            let (x0, x1) = if i < n {
                (q[i], yq[i])
            } else {
                (v[i - n], yv[i - n])
            };
            let sc = atol + rtol * x0.abs().max(x1.abs());
            err2 += (e / sc) * (e / sc);
        }
        let err = (err2 / (2 * n) as f64).sqrt();
        if !err.is_finite() {
            return Err(StepFailure::NonFiniteState);
        }
        if err <= 1.0 {
            t += h;
            q.copy_from_slice(yq);
            v.copy_from_slice(yv);
            k.swap(0, 6);
            steps += 1;
            let fac = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            if !last {
                *h_last = h * fac;
            } else {
                // a short final step says little about the next interval
                *h_last = (*h_last).max(h * fac).min(dt);
            }
            h *= fac;
        } else {
            h *= (0.9 * err.powf(-0.2)).clamp(0.1, 1.0);
            if h < h_min {
                return Err(StepFailure::StepSizeUnderflow { h });
            }
        }
    }
    Ok(steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator q̈ = −ω² q.
    struct Oscillator {
        w2: f64,
    }
    impl SecondOrderSystem for Oscillator {
        fn dim(&self) -> usize {
            1
        }
        fn acceleration(&mut self, q: &[f64], _v: &[f64], a: &mut [f64]) -> Result<(), StepFailure> {
            a[0] = -self.w2 * q[0];
            Ok(())
        }
    }

    fn run(method: Integrator, dt: f64, t_end: f64) -> f64 {
        let mut sys = Oscillator { w2: 4.0 };
        let mut ws = IntegratorWorkspace::new(1);
        let (mut q, mut v) = ([1.0], [0.0]);
        let steps = (t_end / dt).round() as usize;
        for _ in 0..steps {
            integrate(method, &mut sys, &mut ws, &mut q, &mut v, dt).unwrap();
        }
        (q[0] - (2.0 * t_end).cos()).abs()
    }

    #[test]
    fn rk4_is_fourth_order() {
        let e1 = run(Integrator::Rk4, 0.01, 2.0);
        let e2 = run(Integrator::Rk4, 0.005, 2.0);
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.2, "order {order}");
    }

    #[test]
    fn semi_implicit_euler_is_first_order() {
        let e1 = run(Integrator::SemiImplicitEuler, 0.002, 2.0);
        let e2 = run(Integrator::SemiImplicitEuler, 0.001, 2.0);
        let order = (e1 / e2).log2();
        assert!((order - 1.0).abs() < 0.2, "order {order}");
    }

    #[test]
    fn dormand_prince_meets_tolerance() {
        for tol in [1e-6, 1e-9] {
            let e = run(Integrator::dormand_prince(tol, tol), 0.1, 2.0);
            assert!(e < 50.0 * tol, "tol {tol}: error {e}");
        }
    }
}
