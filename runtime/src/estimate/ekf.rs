//! The extended Kalman filter (after Welch and Bishop's formulation, which Kamnik & Bajd
//! 2007 implement: SEEDS S29–S31), written for fixed sizes and firmware:
//!
//! - time update: `x⁻ = f(x, u)`, `P⁻ = F P Fᵀ + Q`, `F = ∂f/∂x` at `(x, u)`;
//! - measurement update: `S = H P⁻ Hᵀ + R`, `K = P⁻ Hᵀ S⁻¹`, `x = x⁻ + K (z − h(x⁻, u))`,
//!   and the Joseph form `P = (I − K H) P⁻ (I − K H)ᵀ + K R Kᵀ`, which stays symmetric
//!   and positive semi-definite under rounding where `(I − K H) P⁻` does not;
//! - `P` is symmetrised after every step;
//! - a measurement is used only where its mask is set, it is finite, and its normalised
//!   innovation passes the gate (`ν² / S_jj` per measurement in the sequential update,
//!   `νᵀ S⁻¹ ν` over the set in the batch update); every rejection is counted in
//!   [`EkfStats`] and leaves the state untouched;
//! - the sequential update is written for firmware: a measurement with `P h = 0`
//!   carries no information and changes nothing, and the Joseph form of a scalar
//!   update is evaluated as `P − (k wᵀ + w kᵀ)`, `w = P h − (s/2) k` (`O(N²)`;
//!   algebraically the Joseph form for any `k`, so an error in `k` still changes `P`
//!   only to second order);
//! - before a measurement update computes a gain, `P` is checked for positive
//!   definiteness (an `L D Lᵀ` factorisation) if it changed since the last check, and
//!   reset to the initial covariance if it is not (the event counted): one
//!   factorisation per cycle. A time update only propagates `P` (finite, checked); an
//!   updated `P` that is not finite is reset at once. A non-finite prediction leaves
//!   state and covariance as they were.
//!
//! `N` states, `M` measurements, `U` inputs.

use crate::linalg::{all_finite, from_rows, Ldlt, Matrix, Scalar, Vector};
use crate::Real;

/// A discrete-time system `x_{k+1} = f(x_k, u_k)`, `z_k = h(x_k, u_k)` with its state
/// Jacobians, row-major as generated code returns them.
pub trait EkfModel<const N: usize, const M: usize, const U: usize> {
    /// The scalar type.
    type Real: Scalar;
    /// The state transition `f`.
    fn f(&self, x: &[Self::Real; N], u: &[Self::Real; U]) -> [Self::Real; N];
    /// `F = ∂f/∂x` (N×N).
    fn f_jacobian(&self, x: &[Self::Real; N], u: &[Self::Real; U]) -> [[Self::Real; N]; N];
    /// The measurement function `h`.
    fn h(&self, x: &[Self::Real; N], u: &[Self::Real; U]) -> [Self::Real; M];
    /// `H = ∂h/∂x` (M×N).
    fn h_jacobian(&self, x: &[Self::Real; N], u: &[Self::Real; U]) -> [[Self::Real; N]; M];
}

/// What the filter has done and refused to do since it was built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EkfStats<const M: usize> {
    /// Time updates applied. Every counter saturates at `u32::MAX` (24 days at 2 kHz)
    /// rather than wrap.
    pub predictions: u32,
    /// Time updates refused (a non-finite `f`, `F` or result).
    pub failed_predictions: u32,
    /// Measurements used, per measurement.
    pub used: [u32; M],
    /// Measurements masked out by the caller, per measurement.
    pub masked: [u32; M],
    /// Non-finite measurements refused, per measurement.
    pub non_finite: [u32; M],
    /// Measurements refused by the gate, per measurement (in a batch update every
    /// unmasked measurement of a refused set).
    pub gated: [u32; M],
    /// Covariance resets after it stopped being positive definite.
    pub recoveries: u32,
}

/// What one update did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpdateReport<T, const M: usize> {
    /// Which measurements were used.
    pub used: [bool; M],
    /// The innovation `z − h(x⁻)` (zero where not used).
    pub innovation: [T; M],
    /// The normalised innovation squared: per measurement in a sequential update, of the
    /// whole set (in element 0) in a batch update.
    pub nis: [T; M],
    /// Whether the covariance had to be reset: the one this update started from was not
    /// positive definite, or the update's result not finite.
    pub recovered: bool,
}

impl<T: Scalar, const M: usize> UpdateReport<T, M> {
    /// An update that used nothing.
    fn nothing() -> Self {
        let zero = <T as Real>::zero();
        Self {
            used: [false; M],
            innovation: [zero; M],
            nis: [zero; M],
            recovered: false,
        }
    }
}

/// An extended Kalman filter with `N` states and `M` measurements.
#[derive(Clone, Debug)]
pub struct Ekf<T: Scalar, const N: usize, const M: usize> {
    x: Vector<T, N>,
    p: Matrix<T, N, N>,
    p0: Matrix<T, N, N>,
    q: Matrix<T, N, N>,
    r: Matrix<T, M, M>,
    /// Whether `r` is diagonal (a cheaper `K R Kᵀ`).
    r_diagonal: bool,
    gate: Option<T>,
    stats: EkfStats<M>,
    /// Whether `p` changed since it was last checked for positive definiteness.
    unchecked: bool,
}

fn symmetrise<T: Scalar, const N: usize>(p: &Matrix<T, N, N>) -> Matrix<T, N, N> {
    (p + p.transpose()) * <T as Real>::lit(0.5)
}

impl<T: Scalar, const N: usize, const M: usize> Ekf<T, N, M> {
    /// A filter at `x0` with covariance `p0`, process noise `q` and measurement noise `r`
    /// (covariances; `p0` is also what the covariance is reset to), no gate.
    pub fn new(x0: [T; N], p0: Matrix<T, N, N>, q: Matrix<T, N, N>, r: Matrix<T, M, M>) -> Self {
        let r_diagonal = (0..M).all(|i| (0..M).all(|j| i == j || r[(i, j)] == <T as Real>::zero()));
        Self {
            x: Vector::from(x0),
            p: symmetrise(&p0),
            p0: symmetrise(&p0),
            q: symmetrise(&q),
            r: symmetrise(&r),
            r_diagonal,
            gate: None,
            stats: EkfStats {
                predictions: 0,
                failed_predictions: 0,
                used: [0; M],
                masked: [0; M],
                non_finite: [0; M],
                gated: [0; M],
                recoveries: 0,
            },
            unchecked: false,
        }
    }

    /// A filter with diagonal covariances given by their diagonals.
    pub fn diagonal(x0: [T; N], p0: [T; N], q: [T; N], r: [T; M]) -> Self {
        Self::new(
            x0,
            Matrix::from_diagonal(&Vector::from(p0)),
            Matrix::from_diagonal(&Vector::from(q)),
            Matrix::from_diagonal(&Vector::from(r)),
        )
    }

    /// Refuse innovations whose normalised square exceeds `threshold` (a chi-square
    /// quantile: 1 degree of freedom per measurement in a sequential update, the set's
    /// count in a batch one); `None` accepts all.
    pub fn set_gate(&mut self, threshold: Option<T>) {
        self.gate = threshold;
    }

    /// The state estimate.
    pub fn state(&self) -> [T; N] {
        self.x.into()
    }

    /// The error covariance. Checked for positive definiteness before every update uses
    /// it, so after a [`predict`](Self::predict) or an update it may not be yet.
    pub fn covariance(&self) -> &Matrix<T, N, N> {
        &self.p
    }

    /// The counters.
    pub fn stats(&self) -> &EkfStats<M> {
        &self.stats
    }

    /// Replaces the state estimate (a finite one; returns whether it was taken).
    pub fn set_state(&mut self, x: [T; N]) -> bool {
        let v = Vector::from(x);
        if all_finite(&v) {
            self.x = v;
        }
        all_finite(&v)
    }

    /// Whether the gate refuses a normalised innovation squared (a NaN is refused).
    fn refuses(&self, nis: T) -> bool {
        use core::cmp::Ordering::{Equal, Less};
        self.gate
            .is_some_and(|g| !matches!(nis.partial_cmp(&g), Some(Less | Equal)))
    }

    /// Adds one to each counter whose measurement was admissible.
    fn count(counters: &mut [u32; M], admissible: &[bool; M]) {
        for (c, &a) in counters.iter_mut().zip(admissible) {
            *c = c.saturating_add(u32::from(a));
        }
    }

    /// Checks the covariance before an update uses it, if it changed since the last
    /// check.
    fn check_before_update(&mut self) -> bool {
        self.unchecked && self.recover()
    }

    /// After an update that changed the covariance: it is checked before the next
    /// update, and reset at once if it overflowed.
    fn updated(&mut self) -> bool {
        self.unchecked = true;
        !all_finite(&self.p) && self.recover()
    }

    /// Resets the covariance to its initial value if it is not positive definite.
    fn recover(&mut self) -> bool {
        self.unchecked = false;
        let healthy = all_finite(&self.p) && Ldlt::new(&self.p).is_some();
        if !healthy {
            self.p = self.p0;
            self.stats.recoveries = self.stats.recoveries.saturating_add(1);
        }
        !healthy
    }

    /// The time update with input `u`. Returns `false` (and changes nothing) when `f`,
    /// `F` or the predicted covariance is not finite.
    ///
    /// The predicted covariance is checked for positive definiteness (and reset if it
    /// is not) by the next measurement update, before it computes a gain.
    pub fn predict<S, const U: usize>(&mut self, model: &S, u: &[T; U]) -> bool
    where
        S: EkfModel<N, M, U, Real = T>,
    {
        let x: [T; N] = self.x.into();
        let fx = Vector::from(model.f(&x, u));
        let f = from_rows(&model.f_jacobian(&x, u));
        // (F P) Fᵀ + Q, symmetrised: exactly symmetric whatever the rounding.
        let p = symmetrise(&(f * self.p * f.transpose() + self.q));
        if !(all_finite(&fx) && all_finite(&p)) {
            self.stats.failed_predictions = self.stats.failed_predictions.saturating_add(1);
            return false;
        }
        self.x = fx;
        self.p = p;
        self.stats.predictions = self.stats.predictions.saturating_add(1);
        self.unchecked = true;
        true
    }

    /// Which measurements of `z` may be used: masked in and finite (the others are
    /// counted).
    fn admissible(&mut self, z: &[T; M], mask: &[bool; M]) -> [bool; M] {
        let mut ok = [false; M];
        for j in 0..M {
            if !mask[j] {
                self.stats.masked[j] = self.stats.masked[j].saturating_add(1);
            } else if !Real::is_finite(z[j]) {
                self.stats.non_finite[j] = self.stats.non_finite[j].saturating_add(1);
            } else {
                ok[j] = true;
            }
        }
        ok
    }

    /// The admissible measurements, `h(x⁻)` and `H(x⁻)`; `None` when `h` or `H` is not
    /// finite.
    #[allow(
        clippy::type_complexity,
        reason = "a private tuple of the update's three inputs"
    )]
    fn linearise<S, const U: usize>(
        &mut self,
        model: &S,
        z: &[T; M],
        u: &[T; U],
        mask: &[bool; M],
    ) -> Option<([bool; M], [T; M], Matrix<T, M, N>)>
    where
        S: EkfModel<N, M, U, Real = T>,
    {
        let ok = self.admissible(z, mask);
        let x: [T; N] = self.x.into();
        let hx = model.h(&x, u);
        let h = from_rows(&model.h_jacobian(&x, u));
        (hx.iter().all(|v| Real::is_finite(*v)) && all_finite(&h)).then_some((ok, hx, h))
    }

    /// The measurement update, one measurement at a time (each a scalar update with its
    /// own gate; `R`'s off-diagonal entries are ignored, which is exact for the diagonal
    /// `R` this form is for). `h` and `H` are evaluated once, at the prediction.
    pub fn update_sequential<S, const U: usize>(
        &mut self,
        model: &S,
        z: &[T; M],
        u: &[T; U],
        mask: &[bool; M],
    ) -> UpdateReport<T, M>
    where
        S: EkfModel<N, M, U, Real = T>,
    {
        let zero = <T as Real>::zero();
        let mut report = UpdateReport::nothing();
        report.recovered = self.check_before_update();
        let Some((ok, hx, h)) = self.linearise(model, z, u, mask) else {
            return report;
        };
        // Linearised about the prediction: the innovation of measurement j after the
        // earlier ones is z_j − h_j(x⁻) − H_j (x − x⁻).
        let prior = self.x;
        for j in 0..M {
            if !ok[j] {
                continue;
            }
            // Element access goes through nalgebra's column operations (`axpy`, `dot`,
            // `syger`): hand-written element loops of these steps gave different bits on
            // x86-64 at opt-level 3 with rustc 1.95 than at lower levels and on the
            // Cortex-M4F (found by the firmware check; BENCHMARKS.md).
            let hj = h.row(j).transpose();
            // P h over h's non-zero entries (generated Jacobian rows are sparse).
            let mut ph = Vector::<T, N>::zeros();
            for (c, &hc) in (0..N).zip(hj.iter()) {
                if hc != zero {
                    ph.axpy(hc, &self.p.column(c), <T as Real>::one());
                }
            }
            let hph = hj.dot(&ph);
            let hdx = hj.dot(&(self.x - prior));
            let s = hph + self.r[(j, j)];
            if !(Real::is_finite(s) && s > zero) {
                self.stats.non_finite[j] = self.stats.non_finite[j].saturating_add(1);
                continue;
            }
            let nu = z[j] - hx[j] - hdx;
            let nis = nu * nu / s;
            report.nis[j] = nis;
            if self.refuses(nis) {
                self.stats.gated[j] = self.stats.gated[j].saturating_add(1);
                continue;
            }
            report.used[j] = true;
            report.innovation[j] = nu;
            self.stats.used[j] = self.stats.used[j].saturating_add(1);
            if ph.iter().all(|v| *v == zero) {
                // k = 0: neither the state nor the covariance changes.
                continue;
            }
            let inverse = <T as Real>::one() / s;
            let k = ph * inverse;
            // (I − k hᵀ) P (I − k hᵀ)ᵀ + r k kᵀ = P − k phᵀ − ph kᵀ + s k kᵀ
            //   = P − (k wᵀ + w kᵀ) with w = ph − (s/2) k, for any k.
            let half_s = s * <T as Real>::lit(0.5);
            let w = ph - k * half_s;
            // In place on the lower triangle (nalgebra's symmetric rank-one updates),
            // then mirrored: P stays exactly symmetric.
            let minus_one = -<T as Real>::one();
            self.p.syger(minus_one, &k, &w, <T as Real>::one());
            self.p.syger(minus_one, &w, &k, <T as Real>::one());
            self.p.fill_upper_triangle_with_lower_triangle();
            self.x += k * nu;
        }
        report.recovered |= self.updated();
        report
    }

    /// The measurement update of the admissible measurements together (full `R`), gated
    /// on `νᵀ S⁻¹ ν`: a refused set changes nothing.
    pub fn update_batch<S, const U: usize>(
        &mut self,
        model: &S,
        z: &[T; M],
        u: &[T; U],
        mask: &[bool; M],
    ) -> UpdateReport<T, M>
    where
        S: EkfModel<N, M, U, Real = T>,
    {
        let zero = <T as Real>::zero();
        let mut report = UpdateReport::nothing();
        report.recovered = self.check_before_update();
        let Some((ok, hx, mut h)) = self.linearise(model, z, u, mask) else {
            return report;
        };
        if !ok.iter().any(|&b| b) {
            return report;
        }
        // Measurements not used: a zero row of H, a zero innovation and an uncorrelated
        // unit noise, so that they change neither the gain of the others nor the state.
        let mut r = self.r;
        let mut nu = Vector::<T, M>::zeros();
        for j in 0..M {
            if ok[j] {
                nu[j] = z[j] - hx[j];
            } else {
                h.row_mut(j).fill(zero);
                r.row_mut(j).fill(zero);
                r.column_mut(j).fill(zero);
                r[(j, j)] = <T as Real>::one();
            }
        }
        let hp = h * self.p;
        let s = hp * h.transpose() + r;
        let Some(chol) = Ldlt::new(&s) else {
            Self::count(&mut self.stats.non_finite, &ok);
            return report;
        };
        let s_inv_nu = chol.solve_vector(&nu);
        let nis = nu.dot(&s_inv_nu);
        report.nis[0] = nis;
        if self.refuses(nis) {
            Self::count(&mut self.stats.gated, &ok);
            return report;
        }
        // K = P Hᵀ S⁻¹, from S Kᵀ = H P.
        let k = chol.solve(&hp).transpose();
        let ikh = Matrix::<T, N, N>::identity() - k * h;
        // K R Kᵀ, a scaling of K's columns when R is diagonal.
        let krk = if self.r_diagonal {
            Matrix::<T, N, M>::from_fn(|i, j| k[(i, j)] * r[(j, j)]) * k.transpose()
        } else {
            k * r * k.transpose()
        };
        self.p = symmetrise(&(ikh * self.p * ikh.transpose() + krk));
        self.x += k * nu;
        for j in 0..M {
            if ok[j] {
                report.used[j] = true;
                report.innovation[j] = nu[j];
                self.stats.used[j] = self.stats.used[j].saturating_add(1);
            }
        }
        report.recovered |= self.updated();
        report
    }
}
