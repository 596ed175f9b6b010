//! The extended Kalman filter (after Welch and Bishop's formulation, which Kamnik & Bajd
//! 2007 implement: SEEDS S29–S31), written for fixed sizes and firmware:
//!
//! - time update: `x⁻ = f(x, u)`, `P⁻ = F P Fᵀ + Q`, `F = ∂f/∂x` at `(x, u)`;
//! - batch measurement update: `S = H P⁻ Hᵀ + R`, `K = P⁻ Hᵀ S⁻¹`,
//!   `x = x⁻ + K (z − h(x⁻, u))`, and the Joseph form
//!   `P = (I − K H) P⁻ (I − K H)ᵀ + K R Kᵀ`, which stays symmetric and positive
//!   semi-definite under rounding where `(I − K H) P⁻` does not;
//! - sequential measurement update (diagonal `R`, for firmware): one scalar update per
//!   measurement, `k = P h / s`, `P ← P − k (P h)ᵀ` (`O(N²)`). The gain comes from
//!   `P h` and `s` in the same step, so the Joseph form's insensitivity to an error in
//!   the gain buys nothing here, and its expanded scalar form cancels exactly where
//!   this one does; positive definiteness is instead checked once a cycle (below).
//!   Measurements whose rows of `H` are the same expression share one covariance step
//!   ([`Ekf::update_sequential`]);
//! - the covariance is kept as its lower triangle, which every step reads and writes
//!   (so it is exactly symmetric); [`Ekf::covariance`] returns the symmetric matrix.
//!   [`EkfModel`]'s kernels do the covariance arithmetic: generated systems bring
//!   straight-line versions unrolled over `F`'s and `H`'s structure;
//! - a measurement is used only where its mask is set, it is finite, and its normalised
//!   innovation passes the gate (`ν² / S_jj` per measurement in the sequential update,
//!   `νᵀ S⁻¹ ν` over the set in the batch update); every rejection is counted in
//!   [`EkfStats`] and leaves the state untouched;
//! - before a measurement update computes its first gain, `P` is checked for positive
//!   definiteness (the pivots of an `L D Lᵀ` factorisation) if it changed since the
//!   last check, and reset to the initial covariance if it is not (the event counted):
//!   one factorisation per cycle; within the update, a scalar step whose variance is not
//!   positive is refused. A time update only propagates `P` and refuses a prediction
//!   whose state or variances are not finite (state and covariance stay as they were);
//!   a non-finite entry off the diagonal fails the next check. An updated `P` that is
//!   not finite is reset at once.
//!
//! `N` states, `M` measurements, `U` inputs.

use crate::linalg::{all_finite, from_rows, lower_finite, Ldlt, Matrix, Scalar, Vector};
use crate::Real;

/// A discrete-time system `x_{k+1} = f(x_k, u_k)`, `z_k = h(x_k, u_k)` with its state
/// Jacobians, row-major as generated code returns them.
///
/// The covariance kernels and the row structure have dense, structure-blind defaults;
/// generated systems replace them by straight-line code unrolled at generation time
/// (`F`'s and `H`'s structural zeros and constant entries folded) and by the rows of `H`
/// they know to be the same expression, which is what makes the filter cheap enough for
/// a 2 kHz firmware loop. An implementation must give the defaults' results up to
/// rounding, and chain only rows that are equal for every `x` and `u` (the sequential
/// update then takes them in chain order, [`Ekf::update_sequential`]). Every kernel
/// reads a covariance from its lower triangle only (the filter's storage; the upper
/// triangle is not kept up to date).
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

    /// The time update of the covariance: replaces `p` by `F P Fᵀ + Q`, `F = ∂f/∂x` at
    /// `(x, u)`, if its diagonal is finite, and returns whether it did (`p` unchanged if
    /// not). A non-finite entry of `F` makes its row's variance non-finite (IEEE
    /// arithmetic: `∞ · 0` is NaN); a non-finite entry off the diagonal otherwise fails
    /// the positive-definiteness check before the covariance is used.
    fn covariance_predict(
        &self,
        x: &[Self::Real; N],
        u: &[Self::Real; U],
        p: &mut Matrix<Self::Real, N, N>,
        q: &Matrix<Self::Real, N, N>,
    ) -> bool {
        let f = from_rows(&self.f_jacobian(x, u));
        let predicted = f * mirrored(p) * f.transpose() + mirrored(q);
        let finite = predicted.diagonal().iter().all(|v| Real::is_finite(*v));
        if finite {
            *p = predicted;
        }
        finite
    }

    /// For measurement `j` with Jacobian row `h` and the state change `dx` so far:
    /// `P h` into `ph`, and `(h P hᵀ, h dx)`.
    fn covariance_column(
        &self,
        j: usize,
        p: &Matrix<Self::Real, N, N>,
        h: &[Self::Real; N],
        dx: &[Self::Real; N],
        ph: &mut [Self::Real; N],
    ) -> (Self::Real, Self::Real) {
        let _ = j;
        let zero = <Self::Real as Real>::zero();
        for (a, v) in (0..N).zip(ph.iter_mut()) {
            *v = zero;
            for (c, &hc) in (0..N).zip(h) {
                *v += p[(a.max(c), a.min(c))] * hc;
            }
        }
        let dot = |v: &[Self::Real; N]| h.iter().zip(v).fold(zero, |acc, (a, b)| acc + *a * *b);
        (dot(ph), dot(dx))
    }

    /// The measurement update's step along `ph` (= P h): `P ← P − a ph phᵀ` and
    /// `dx ← dx + b ph` (one scalar update: `a = 1/s`, `b = ν/s`).
    fn covariance_update(
        &self,
        p: &mut Matrix<Self::Real, N, N>,
        dx: &mut [Self::Real; N],
        ph: &[Self::Real; N],
        a: Self::Real,
        b: Self::Real,
    ) {
        let ph = Vector::from(*ph);
        // nalgebra's symmetric rank-one update: the lower triangle only.
        let (one, minus_one) = (<Self::Real as Real>::one(), -<Self::Real as Real>::one());
        p.syger(minus_one, &(ph * a), &ph, one);
        for (d, v) in dx.iter_mut().zip(ph.iter()) {
            *d += *v * b;
        }
    }

    /// Whether `p` is positive definite: finite, and every pivot of its `L D Lᵀ`
    /// factorisation positive and finite.
    fn is_positive_definite(&self, p: &Matrix<Self::Real, N, N>) -> bool {
        lower_finite(p) && Ldlt::new(p).is_some()
    }

    /// The next measurement after `j` whose row of `H` is the same expression as row
    /// `j`'s (so equal for every `x` and `u`), if any: the chains of measurements the
    /// sequential update takes in one covariance step.
    fn next_with_row(&self, j: usize) -> Option<usize> {
        let _ = j;
        None
    }
}

/// The symmetric matrix of `p`'s lower triangle.
fn mirrored<T: Scalar, const N: usize>(p: &Matrix<T, N, N>) -> Matrix<T, N, N> {
    let mut m = *p;
    m.fill_upper_triangle_with_lower_triangle();
    m
}

/// What the filter has done and refused to do since it was built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EkfStats<const M: usize> {
    /// Time updates applied. Every counter saturates at `u32::MAX` (24 days at 2 kHz)
    /// rather than wrap.
    pub predictions: u32,
    /// Time updates refused (a non-finite `f`, or a non-finite predicted variance, which
    /// a non-finite `F` gives).
    pub failed_predictions: u32,
    /// Measurements used, per measurement.
    pub used: [u32; M],
    /// Measurements masked out by the caller, per measurement.
    pub masked: [u32; M],
    /// Non-finite measurements refused, per measurement (the value, or its innovation).
    pub non_finite: [u32; M],
    /// Measurements refused because their innovation covariance could not be factorised
    /// in this precision (not positive, or too ill-conditioned: an `f32` batch update on
    /// a first step with a large `P₀`), per measurement; in a batch update every
    /// unmasked measurement of the refused set.
    pub ill_conditioned: [u32; M],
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
    /// The covariance: its lower triangle (the upper one is not kept up to date).
    p: Matrix<T, N, N>,
    p0: Matrix<T, N, N>,
    q: Matrix<T, N, N>,
    r: Matrix<T, M, M>,
    /// Whether `r` is diagonal (a cheaper `K R Kᵀ`).
    r_is_diagonal: bool,
    /// The diagonal of `r` (the sequential update's variances).
    r_diagonal: [T; M],
    gate: Option<T>,
    stats: EkfStats<M>,
    /// Whether `p` changed since it was last checked for positive definiteness.
    unchecked: bool,
}

/// `(p + pᵀ) / 2`.
fn symmetrise<T: Scalar, const N: usize>(p: &Matrix<T, N, N>) -> Matrix<T, N, N> {
    (p + p.transpose()) * <T as Real>::lit(0.5)
}

impl<T: Scalar, const N: usize, const M: usize> Ekf<T, N, M> {
    /// A filter at `x0` with covariance `p0`, process noise `q` and measurement noise `r`
    /// (covariances; `p0` is also what the covariance is reset to), no gate.
    pub fn new(x0: [T; N], p0: Matrix<T, N, N>, q: Matrix<T, N, N>, r: Matrix<T, M, M>) -> Self {
        let r_is_diagonal =
            (0..M).all(|i| (0..M).all(|j| i == j || r[(i, j)] == <T as Real>::zero()));
        Self {
            x: Vector::from(x0),
            p: symmetrise(&p0),
            p0: symmetrise(&p0),
            q: symmetrise(&q),
            r: symmetrise(&r),
            r_is_diagonal,
            r_diagonal: core::array::from_fn(|j| r[(j, j)]),
            gate: None,
            stats: EkfStats {
                predictions: 0,
                failed_predictions: 0,
                used: [0; M],
                masked: [0; M],
                non_finite: [0; M],
                ill_conditioned: [0; M],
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

    /// The error covariance (the filter keeps its lower triangle; this is the symmetric
    /// matrix). Checked for positive definiteness before every update uses it, so after
    /// a [`predict`](Self::predict) or an update it may not be yet.
    pub fn covariance(&self) -> Matrix<T, N, N> {
        mirrored(&self.p)
    }

    /// The counters.
    pub fn stats(&self) -> &EkfStats<M> {
        &self.stats
    }

    /// Replaces the state estimate (a finite one; returns whether it was taken).
    #[must_use = "a non-finite state is refused"]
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
    fn check_before_update<S, const U: usize>(&mut self, model: &S) -> bool
    where
        S: EkfModel<N, M, U, Real = T>,
    {
        self.unchecked && self.recover(model)
    }

    /// After an update that changed the covariance: it is checked before the next
    /// update, and reset at once if it overflowed.
    fn updated<S, const U: usize>(&mut self, model: &S) -> bool
    where
        S: EkfModel<N, M, U, Real = T>,
    {
        self.unchecked = true;
        !lower_finite(&self.p) && self.recover(model)
    }

    /// Resets the covariance to its initial value if it is not positive definite.
    fn recover<S, const U: usize>(&mut self, model: &S) -> bool
    where
        S: EkfModel<N, M, U, Real = T>,
    {
        self.unchecked = false;
        let healthy = model.is_positive_definite(&self.p);
        if !healthy {
            self.p = self.p0;
            self.stats.recoveries = self.stats.recoveries.saturating_add(1);
        }
        !healthy
    }

    /// The time update with input `u`. Returns `false` (and changes nothing) when `f` or
    /// a predicted variance is not finite (a non-finite entry of `F` makes its row's
    /// variance so; one off the diagonal otherwise fails the next update's check).
    ///
    /// The predicted covariance is checked for positive definiteness (and reset if it
    /// is not) by the next measurement update, before it computes a gain.
    #[must_use = "a time update can be refused (a non-finite f or F)"]
    pub fn predict<S, const U: usize>(&mut self, model: &S, u: &[T; U]) -> bool
    where
        S: EkfModel<N, M, U, Real = T>,
    {
        let x: [T; N] = self.x.into();
        let fx = Vector::from(model.f(&x, u));
        if !(all_finite(&fx) && model.covariance_predict(&x, u, &mut self.p, &self.q)) {
            self.stats.failed_predictions = self.stats.failed_predictions.saturating_add(1);
            return false;
        }
        self.x = fx;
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
    /// `R` this form is for). `h` and `H` are evaluated once, at the prediction; a
    /// measurement whose `h`, row of `H` or innovation variance is not finite, or whose
    /// variance is not positive, is refused (counted as non-finite).
    ///
    /// Measurements are taken in index order, except that a chain of measurements whose
    /// rows of `H` are the same expression ([`EkfModel::next_with_row`]) is taken at its
    /// first one's turn, in index order within the chain: each is gated on its own
    /// innovation and variance in that order, and the accepted ones change the
    /// covariance in one step along their common `P h`, exactly (in exact arithmetic)
    /// as one scalar update after the other in that order would. The order matters only
    /// to the gate and to what [`UpdateReport`] says of the measurements in between: with
    /// the same measurements accepted, any order gives the same estimate in exact
    /// arithmetic.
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
        let (zero, one) = (<T as Real>::zero(), <T as Real>::one());
        let mut report = UpdateReport::nothing();
        report.recovered = self.check_before_update(model);
        let ok = self.admissible(z, mask);
        let x: [T; N] = self.x.into();
        let hx = model.h(&x, u);
        let h = model.h_jacobian(&x, u);
        // Linearised about the prediction: the innovation of measurement j after the
        // earlier ones is z_j − h_j(x⁻) − H_j dx, dx the state change so far.
        let mut dx = [zero; N];
        let mut changed = false;
        // Each measurement is taken once: at its turn, or before it in an earlier chain.
        let mut done = [false; M];
        for (first, row) in (0..M).zip(h.iter()) {
            if done.get(first).copied().unwrap_or(true) {
                continue;
            }
            // The chain of measurements sharing this row h. After the accepted ones so
            // far, P = P₀ − a ph phᵀ and dx = dx₀ + b ph (ph = P₀ h), so that P h = c ph,
            // h P hᵀ = hph and h dx = hdx: one scalar update of variance s and
            // innovation ν adds c²/s to a and c ν/s to b, adds hph ν/s to hdx, and
            // scales c and hph by r/s (= 1 − hph/s).
            let mut ph = [zero; N];
            let (mut hph, mut hdx) = model.covariance_column(first, &self.p, row, &dx, &mut ph);
            let (mut a, mut b, mut c) = (zero, zero, one);
            let mut next = Some(first);
            while let Some(j) = next {
                // A chain runs forward through measurements not yet taken, whatever the
                // model says.
                if j >= M || done[j] {
                    break;
                }
                done[j] = true;
                next = model.next_with_row(j).filter(|&n| n > j);
                if !ok[j] {
                    continue;
                }
                let r = self.r_diagonal[j];
                let s = hph + r;
                let nu = z[j] - hx[j] - hdx;
                if !(Real::is_finite(s) && s > zero) {
                    self.stats.ill_conditioned[j] = self.stats.ill_conditioned[j].saturating_add(1);
                    continue;
                }
                if !Real::is_finite(nu) {
                    self.stats.non_finite[j] = self.stats.non_finite[j].saturating_add(1);
                    continue;
                }
                let inverse = one / s;
                let nis = nu * nu * inverse;
                report.nis[j] = nis;
                if self.refuses(nis) {
                    self.stats.gated[j] = self.stats.gated[j].saturating_add(1);
                    continue;
                }
                report.used[j] = true;
                report.innovation[j] = nu;
                self.stats.used[j] = self.stats.used[j].saturating_add(1);
                let c_inverse = c * inverse;
                a += c * c_inverse;
                b += nu * c_inverse;
                hdx += hph * nu * inverse;
                let rho = r * inverse;
                hph *= rho;
                c *= rho;
                changed = true;
            }
            if a != zero || b != zero {
                model.covariance_update(&mut self.p, &mut dx, &ph, a, b);
            }
        }
        if changed {
            self.x += Vector::from(dx);
            report.recovered |= self.updated(model);
        }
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
        report.recovered = self.check_before_update(model);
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
        let p = mirrored(&self.p);
        let hp = h * p;
        let s = hp * h.transpose() + r;
        let Some(chol) = Ldlt::new(&s) else {
            Self::count(&mut self.stats.ill_conditioned, &ok);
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
        let krk = if self.r_is_diagonal {
            Matrix::<T, N, M>::from_fn(|i, j| k[(i, j)] * r[(j, j)]) * k.transpose()
        } else {
            k * r * k.transpose()
        };
        self.p = symmetrise(&(ikh * p * ikh.transpose() + krk));
        self.x += k * nu;
        for j in 0..M {
            if ok[j] {
                report.used[j] = true;
                report.innovation[j] = nu[j];
                self.stats.used[j] = self.stats.used[j].saturating_add(1);
            }
        }
        report.recovered |= self.updated(model);
        report
    }
}
