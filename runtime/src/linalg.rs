//! Fixed-size linear algebra for controllers and estimators: nalgebra's `SMatrix` and
//! `SVector` (no heap, `no_std` with `libm`), and conversions from the generated code's
//! arrays.
//!
//! Generated functions keep plain arrays (row-major `[[T; C]; R]`), which are what the
//! emitted straight-line code reads and writes fastest; controllers use nalgebra at their
//! API. A vector converts by a move (`Vector::from(array)`, the same layout); a symmetric
//! matrix such as `M(q)` converts without a transpose ([`symmetric`]); other matrices are
//! transposed once ([`from_rows`]), which controllers do at construction, not per tick.
//! BENCHMARKS.md compares the two on the host and by instruction count on the Cortex-M4F.

use crate::Real;

/// A scalar usable by the runtime's controllers: the generated code's [`Real`] and
/// nalgebra's `RealField` (implemented for `f32` and `f64`).
pub trait Scalar: Real + nalgebra::RealField + Copy {}

impl Scalar for f32 {}
impl Scalar for f64 {}

/// An `N`-vector.
pub type Vector<T, const N: usize> = nalgebra::SVector<T, N>;
/// An `R`×`C` matrix (column-major storage).
pub type Matrix<T, const R: usize, const C: usize> = nalgebra::SMatrix<T, R, C>;

/// A generated array as a vector (a move: same layout).
#[inline(always)]
pub fn vector<T: Scalar, const N: usize>(a: [T; N]) -> Vector<T, N> {
    Vector::from(a)
}

/// A row-major array as a matrix (a transpose copy).
#[inline]
pub fn from_rows<T: Scalar, const R: usize, const C: usize>(rows: &[[T; C]; R]) -> Matrix<T, R, C> {
    Matrix::from_fn(|i, j| rows[i][j])
}

/// A symmetric row-major array (such as `M(q)`) as a matrix, without a transpose: the
/// rows of a symmetric matrix are its columns.
#[inline(always)]
pub fn symmetric<T: Scalar, const N: usize>(m: [[T; N]; N]) -> Matrix<T, N, N> {
    Matrix::from_array_storage(nalgebra::ArrayStorage(m))
}

/// Generated `f64` constants (row-major, such as the LQR gains) as a matrix in `T`.
#[inline]
pub fn from_f64_rows<T: Scalar, const R: usize, const C: usize>(
    rows: &[[f64; C]; R],
) -> Matrix<T, R, C> {
    Matrix::from_fn(|i, j| T::lit(rows[i][j]))
}

/// Whether every entry is finite.
#[inline]
pub fn all_finite<T: Scalar, const R: usize, const C: usize>(m: &Matrix<T, R, C>) -> bool {
    // The storage as one slice: a plain loop (nalgebra's strided iterator costs several
    // times as many instructions per entry on a Cortex-M4F).
    m.as_slice().iter().all(|x| Real::is_finite(*x))
}

/// Whether every entry on or below the diagonal of `m` is finite: of a symmetric matrix,
/// whether it is finite, at about half the cost of [`all_finite`].
pub fn lower_finite<T: Scalar, const N: usize>(m: &Matrix<T, N, N>) -> bool {
    // Column by column (nalgebra's storage), from the diagonal down.
    (0..N).all(|c| {
        m.as_slice()[c * N + c..(c + 1) * N]
            .iter()
            .all(|x| Real::is_finite(*x))
    })
}

/// The `L D Lᵀ` factorisation of a symmetric positive-definite matrix (`L` unit lower
/// triangular, `D` diagonal), without square roots: what the filter solves with and
/// checks positive definiteness by. Reads the lower triangle only.
#[derive(Clone, Copy, Debug)]
pub struct Ldlt<T, const N: usize> {
    /// `L` below the diagonal, row-major (the diagonal is one).
    l: [[T; N]; N],
    /// `D`.
    d: [T; N],
}

impl<T: Scalar, const N: usize> Ldlt<T, N> {
    /// Factorises `a`; `None` unless every pivot is positive and finite, which holds
    /// exactly when `a` is (numerically) positive definite.
    #[must_use]
    pub fn new(a: &Matrix<T, N, N>) -> Option<Self> {
        let zero = <T as Real>::zero();
        let mut l = [[zero; N]; N];
        let mut d = [zero; N];
        for j in 0..N {
            // Row j of L times D, left of the diagonal; then the pivot.
            let mut ld = [zero; N];
            let mut pivot = a[(j, j)];
            for k in 0..j {
                ld[k] = l[j][k] * d[k];
                pivot -= l[j][k] * ld[k];
            }
            if !(Real::is_finite(pivot) && pivot > zero) {
                return None;
            }
            d[j] = pivot;
            let inverse = <T as Real>::one() / pivot;
            // The rows below: l_ij = (a_ij − Σ_k l_ik l_jk d_k) / d_j.
            for i in j + 1..N {
                let mut v = a[(i, j)];
                for k in 0..j {
                    v -= l[i][k] * ld[k];
                }
                l[i][j] = v * inverse;
            }
        }
        Some(Self { l, d })
    }

    /// `x` with `A x = b`.
    pub fn solve_vector(&self, b: &Vector<T, N>) -> Vector<T, N> {
        let mut x = *b;
        for i in 0..N {
            for k in 0..i {
                let v = self.l[i][k] * x[k];
                x[i] -= v;
            }
        }
        for i in 0..N {
            x[i] /= self.d[i];
        }
        for i in (0..N).rev() {
            for k in i + 1..N {
                let v = self.l[k][i] * x[k];
                x[i] -= v;
            }
        }
        x
    }

    /// `X` with `A X = B`, column by column.
    pub fn solve<const C: usize>(&self, b: &Matrix<T, N, C>) -> Matrix<T, N, C> {
        let mut x = *b;
        for c in 0..C {
            let column = self.solve_vector(&b.column(c).into_owned());
            x.set_column(c, &column);
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ldlt_solves_and_detects_indefinite_matrices() {
        let a = from_rows(&[[4.0, 2.0, -1.0], [2.0, 5.0, 0.5], [-1.0, 0.5, 3.0]]);
        let f = Ldlt::new(&a).expect("positive definite");
        let b = Vector::from([1.0, -2.0, 0.5]);
        let x = f.solve_vector(&b);
        assert!((a * x - b).norm() < 1e-14);
        let bb = from_rows(&[[1.0, 0.0], [0.0, 1.0], [2.0, -1.0]]);
        assert!((a * f.solve(&bb) - bb).norm() < 1e-14);
        let indefinite = from_rows(&[[1.0, 2.0], [2.0, 1.0]]);
        assert!(Ldlt::new(&indefinite).is_none());
        assert!(Ldlt::new(&from_rows(&[[f64::NAN]])).is_none());
        assert!(Ldlt::new(&from_rows(&[[0.0]])).is_none());
    }
}
