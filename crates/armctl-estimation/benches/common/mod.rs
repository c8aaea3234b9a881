//! Shared by the criterion bench (`rls.rs`) and the instruction-count
//! driver (`rls_count.rs`): the data ring and the textbook peers, so both
//! measure exactly the same work.
#![allow(dead_code)]

use nalgebra::{SMatrix, SVector};

/// Samples in the data ring (a power of two: the index wraps with a mask).
pub const RING: usize = 1024;

/// Deterministic persistently exciting data ring (the project's seeded
/// `armctl_rng::Rng`): `RING` regressors of length `p` and `RING` × `m`
/// targets, uniform in [−0.5, 0.5).
pub fn data(p: usize, m: usize) -> (Vec<f64>, Vec<f64>) {
    let mut rng = armctl_rng::Rng::seed_from_u64(0x1983);
    let mut u = move || rng.uniform_in(-0.5, 0.5);
    let phi: Vec<f64> = (0..RING * p).map(|_| u()).collect();
    let y: Vec<f64> = (0..RING * m).map(|_| u()).collect();
    (phi, y)
}

/// The block model's data: 19 regressors with the constant last entry, 6
/// targets.
pub fn block_data() -> (Vec<f64>, Vec<f64>) {
    let (mut phi, y) = data(19, 6);
    for k in 0..RING {
        phi[19 * k + 18] = 1.0;
    }
    (phi, y)
}

/// The peer: the textbook three-line update of Koivo–Guo (11)–(12) with
/// nalgebra fixed-size operators; no checks, no guards, no report.
#[derive(Clone)]
pub struct Textbook<const N: usize> {
    pub theta: SVector<f64, N>,
    pub p: SMatrix<f64, N, N>,
    pub mu: f64,
}

impl<const N: usize> Textbook<N> {
    pub fn new(theta0: [f64; N], p0: f64, mu: f64) -> Self {
        Self {
            theta: SVector::from(theta0),
            p: SMatrix::identity() * p0,
            mu,
        }
    }

    #[inline]
    pub fn update(&mut self, f: SVector<f64, N>, y: f64) {
        let e = y - self.theta.dot(&f);
        let g = self.p * f;
        self.p = (self.p - g * g.transpose() / (self.mu + f.dot(&g))) / self.mu;
        self.theta += self.p * f * e;
    }
}

/// The block peer: six textbook p = 6 updates on the selected entries of
/// the 19-regressor φ.
pub struct TextbookBlock {
    pub sel: [[usize; 6]; 6],
    pub est: [Textbook<6>; 6],
}

impl TextbookBlock {
    pub fn new() -> Self {
        let mut sel = [[0; 6]; 6];
        for (i, s) in sel.iter_mut().enumerate() {
            *s = armctl_estimation::koivo_guo_block_selection(i).unwrap();
        }
        let est = core::array::from_fn(|i| {
            let mut th = [0.0; 6];
            th[i % 3] = 1.0;
            Textbook::new(th, 1e4, 0.95)
        });
        Self { sel, est }
    }

    #[inline]
    pub fn update(&mut self, row: &[f64], y: &[f64]) {
        for ((sel, est), &yi) in self.sel.iter().zip(&mut self.est).zip(y) {
            let f = SVector::<f64, 6>::from_fn(|j, _| row[sel[j]]);
            est.update(f, yi);
        }
    }
}

/// θ̂(0) of the SISO joint model (22) in the paper's Example 1.
pub const TH0: [f64; 4] = [1.0, 0.0, 0.0, 0.0];

/// Calls `$run!(name, estimator)` for every SISO case, p = 4 (one list for
/// both benches).
#[macro_export]
macro_rules! siso_cases {
    ($run:ident) => {{
        use armctl_estimation::{
            DynRls, DynUdRls, FixedRls, FixedUdRls, Guards, ParamBound, RecursiveEstimator,
        };
        use common::TH0;
        $run!(
            "fixed_cov_default",
            FixedRls::<4>::from_array(0.95, TH0, 1e4, Guards::default()).unwrap()
        );
        // What the SISO STC runs: default guards and the b̂⁰ floor.
        $run!("fixed_cov_default_b0_floor", {
            let mut e = FixedRls::<4>::from_array(0.95, TH0, 1e4, Guards::default()).unwrap();
            e.set_bound(1, ParamBound::at_least(1e-3)).unwrap();
            e
        });
        $run!(
            "fixed_cov_literal",
            FixedRls::<4>::from_array(0.95, TH0, 1e4, Guards::none()).unwrap()
        );
        $run!(
            "fixed_cov_directional",
            FixedRls::<4>::from_array(0.95, TH0, 1e4, Guards::directional()).unwrap()
        );
        $run!(
            "fixed_ud_default",
            FixedUdRls::<4>::from_array(0.95, TH0, 1e4, Guards::default()).unwrap()
        );
        $run!(
            "fixed_ud_directional",
            FixedUdRls::<4>::from_array(0.95, TH0, 1e4, Guards::directional()).unwrap()
        );
        $run!(
            "dyn_cov_default",
            DynRls::from_slice(0.95, &TH0, 1e4, Guards::default()).unwrap()
        );
        $run!(
            "dyn_ud_default",
            DynUdRls::from_slice(0.95, &TH0, 1e4, Guards::default()).unwrap()
        );
    }};
}

/// Calls `$run!(name, estimator)` for every block-model case (19
/// regressors, 6 outputs).
#[macro_export]
macro_rules! block_cases {
    ($run:ident) => {{
        use armctl_estimation::{DynMultiRls, DynRls, FixedRls, FixedUdRls, Guards, StructuredRls};
        let g = Guards::default();
        $run!(
            "structured_fixed_cov",
            StructuredRls::koivo_guo_block(|_, th| FixedRls::<6>::from_array(0.95, th, 1e4, g)).unwrap()
        );
        $run!(
            "structured_fixed_ud",
            StructuredRls::koivo_guo_block(|_, th| FixedUdRls::<6>::from_array(0.95, th, 1e4, g)).unwrap()
        );
        $run!(
            "structured_dyn_cov",
            StructuredRls::koivo_guo_block(|_, th| DynRls::from_slice(0.95, &th, 1e4, g)).unwrap()
        );
        $run!(
            "unstructured_shared_p_dyn",
            DynMultiRls::new(0.95, nalgebra::DMatrix::zeros(19, 6), 1e4, g).unwrap()
        );
    }};
}
