//! The covariance kernels a generated system brings to the filter (`covariance_predict`,
//! `covariance_update`, `measurement_column_j`, `covariance_pivots`: straight-line code
//! traced on the system's graph) against the runtime's dense defaults and the plain
//! formulas: kernel by kernel on random covariances, and whole filter runs of Kamnik's
//! PDRAMA filter in f64 and f32.

mod common;

use common::Rng;
use exodyn_generated::pdrama;
use exodyn_runtime::estimate::{Ekf, EkfModel};
use exodyn_runtime::linalg::{Matrix, Scalar, Vector};

/// PDRAMA's f, h and Jacobians with the trait's dense kernels.
struct Dense<T>(pdrama::System<T>);

impl<T: Scalar> EkfModel<7, 9, 6> for Dense<T> {
    type Real = T;
    fn f(&self, x: &[T; 7], u: &[T; 6]) -> [T; 7] {
        self.0.f(x, u)
    }
    fn f_jacobian(&self, x: &[T; 7], u: &[T; 6]) -> [[T; 7]; 7] {
        self.0.f_jacobian(x, u)
    }
    fn h(&self, x: &[T; 7], u: &[T; 6]) -> [T; 9] {
        self.0.h(x, u)
    }
    fn h_jacobian(&self, x: &[T; 7], u: &[T; 6]) -> [[T; 7]; 9] {
        self.0.h_jacobian(x, u)
    }
}

/// A random symmetric positive-definite matrix `A Aᵀ + εI` with entries of very
/// different scales (as the filter's are: rad² next to N²).
fn spd(rng: &mut Rng) -> Matrix<f64, 7, 7> {
    let scale = [0.1, 1.0, 3.0, 1.0, 1.0, 100.0, 100.0];
    let a = Matrix::<f64, 7, 7>::from_fn(|i, j| rng.next() * scale[i] * (1.0 + (j as f64)));
    a * a.transpose() + Matrix::from_diagonal(&Vector::from(scale.map(|s| 1e-3 * s * s)))
}

fn state(rng: &mut Rng) -> ([f64; 7], [f64; 6]) {
    let x = [
        0.8 * rng.next(),
        2.0 * rng.next(),
        10.0 * rng.next(),
        3.0 * rng.next(),
        3.0 * rng.next(),
        300.0 * rng.next(),
        300.0 * rng.next(),
    ];
    let u = [
        200.0 * rng.next(),
        400.0 * rng.next(),
        100.0 * rng.next(),
        300.0 * rng.next(),
        50.0 * rng.next(),
        20.0 * rng.next(),
    ];
    (x, u)
}

/// `p` with NaN above the diagonal: the kernels must read the lower triangle only.
fn lower_only(p: &Matrix<f64, 7, 7>) -> Matrix<f64, 7, 7> {
    Matrix::from_fn(|i, j| if j > i { f64::NAN } else { p[(i, j)] })
}

/// The symmetric matrix of `p`'s lower triangle.
fn mirror(p: &Matrix<f64, 7, 7>) -> Matrix<f64, 7, 7> {
    Matrix::from_fn(|i, j| p[(i.max(j), i.min(j))])
}

/// `|a − b| ≤ tol · max(1, max |b|)` over all entries.
fn close(what: &str, a: &[f64], b: &[f64], tol: f64) {
    let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * scale,
            "{what}[{i}]: {x} vs {y} (scale {scale})"
        );
    }
}

#[test]
fn generated_kernels_equal_the_dense_defaults() {
    let generated = pdrama::System::<f64>::new();
    let dense = Dense(pdrama::System::<f64>::new());
    let mut rng = Rng(7);
    for trial in 0..500 {
        let (x, u) = state(&mut rng);
        let (p, q) = (spd(&mut rng), spd(&mut rng));
        let what = |k: &str| format!("trial {trial}: {k}");
        // F P Fᵀ + Q (lower triangles), also against the plain product.
        let (mut a, mut b) = (lower_only(&p), lower_only(&p));
        assert!(generated.covariance_predict(&x, &u, &mut a, &q));
        assert!(dense.covariance_predict(&x, &u, &mut b, &q));
        let f = Matrix::<f64, 7, 7>::from_fn(|i, j| generated.f_jacobian(&x, &u)[i][j]);
        let plain = f * p * f.transpose() + q;
        close(
            &what("F P Fᵀ + Q"),
            mirror(&a).as_slice(),
            mirror(&b).as_slice(),
            1e-13,
        );
        close(
            &what("F P Fᵀ + Q (plain)"),
            mirror(&a).as_slice(),
            plain.as_slice(),
            1e-13,
        );
        // A non-finite prediction leaves P alone.
        let mut bad_u = u;
        bad_u[0] = f64::INFINITY;
        let mut c = lower_only(&p);
        assert!(!generated.covariance_predict(&x, &bad_u, &mut c, &q));
        assert_eq!(mirror(&c), p, "{}", what("P unchanged"));
        // The scalar step on the lower triangle (the upper is the caller's) and dx,
        // against the defaults and against the plain formulas.
        let ph: [f64; 7] = core::array::from_fn(|_| 10.0 * rng.next());
        let (sa, sb) = (0.5 + rng.uniform(), rng.next());
        let dx0: [f64; 7] = core::array::from_fn(|_| rng.next());
        let (mut a, mut b, mut dx_a, mut dx_b) = (lower_only(&p), lower_only(&p), dx0, dx0);
        generated.covariance_update(&mut a, &mut dx_a, &ph, sa, sb);
        dense.covariance_update(&mut b, &mut dx_b, &ph, sa, sb);
        close(
            &what("P − a ph phᵀ"),
            mirror(&a).as_slice(),
            mirror(&b).as_slice(),
            1e-13,
        );
        close(&what("dx + b ph"), &dx_a, &dx_b, 1e-13);
        let phv = Vector::from(ph);
        let plain = p - phv * phv.transpose() * sa;
        close(
            &what("P − a ph phᵀ (plain)"),
            mirror(&a).as_slice(),
            plain.as_slice(),
            1e-13,
        );
        let plain_dx: Vec<f64> = (0..7).map(|i| dx0[i] + ph[i] * sb).collect();
        close(&what("dx + b ph (plain)"), &dx_a, &plain_dx, 1e-13);
        // P h, h P hᵀ, h dx per measurement, from the lower triangle only: the upper is
        // made garbage first.
        let h = generated.h_jacobian(&x, &u);
        let dx: [f64; 7] = core::array::from_fn(|_| rng.next());
        let stale = lower_only(&p);
        for (j, row) in h.iter().enumerate() {
            let (mut ph, mut ph_d) = ([0.0; 7], [0.0; 7]);
            let (hph, hdx) = generated.covariance_column(j, &stale, row, &dx, &mut ph);
            let (hph_d, hdx_d) = dense.covariance_column(j, &stale, row, &dx, &mut ph_d);
            close(&what(&format!("P h{j}")), &ph, &ph_d, 1e-13);
            close(&what(&format!("h{j} P h{j}")), &[hph], &[hph_d], 1e-13);
            close(&what(&format!("h{j} dx")), &[hdx], &[hdx_d], 1e-13);
            // Against the plain product of the full matrices.
            let hv = Vector::from(*row);
            close(
                &what(&format!("P h{j} (full)")),
                &ph,
                (p * hv).as_slice(),
                1e-13,
            );
        }
        // Positive definiteness: this P, and P pushed past indefinite along a random
        // direction (v vᵀ scaled by a multiple of 1 / (vᵀ P⁻¹ v): definite below 1).
        assert!(
            generated.is_positive_definite(&lower_only(&p)),
            "{}",
            what("P is PD")
        );
        let v = Vector::<f64, 7>::from_fn(|_, _| rng.next());
        let limit = 1.0 / v.dot(&(p.try_inverse().expect("invertible") * v));
        for factor in [0.5, 0.99, 1.01, 2.0] {
            let m = lower_only(&(p - v * v.transpose() * (factor * limit)));
            assert_eq!(
                generated.is_positive_definite(&m),
                dense.is_positive_definite(&m),
                "{}",
                what(&format!("PD at {factor}"))
            );
            assert_eq!(generated.is_positive_definite(&m), factor < 1.0);
        }
        for bad in [f64::NAN, f64::INFINITY, -f64::INFINITY] {
            let mut m = lower_only(&p);
            let (i, j) = (trial % 7, (trial / 7) % 7);
            m[(i.max(j), i.min(j))] = bad;
            assert!(
                !generated.is_positive_definite(&m),
                "{}",
                what("non-finite")
            );
        }
    }
    // An index past the measurements gives NaN (the update refuses it), not a panic.
    let p = spd(&mut rng);
    let mut ph = [0.0; 7];
    let (hph, _) = generated.covariance_column(9, &p, &[1.0; 7], &[0.0; 7], &mut ph);
    assert!(ph.iter().all(|v| v.is_nan()) && hph.is_nan());
}

/// Loads `u`, a state trajectory from the generated `f` itself and noisy measurements
/// of it: data the filter's model fits exactly.
fn run<T: Scalar, S: EkfModel<7, 9, 6, Real = T>>(model: &S, steps: usize) -> Vec<[f64; 7]> {
    let truth_model = pdrama::System::<f64>::new();
    let sigma = [0.01, 0.05, 0.05, 2.0, 2.0, 2.0, 2.0, 0.5, 0.5];
    let lit7 = |v: [f64; 7]| v.map(T::lit);
    let mut e = Ekf::<T, 7, 9>::diagonal(
        lit7([0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        lit7([0.01, 0.01, 1.0, 1.0, 1.0, 1e4, 1e4]),
        lit7([1e-9, 1e-7, 1e-2, 1e-2, 1e-2, 1e-1, 1e-1]),
        sigma.map(|s| T::lit(s * s)),
    );
    e.set_gate(Some(T::lit(40.0)));
    let mut rng = Rng(3);
    let mut x = [0.5, 0.0, 0.0, 0.0, 0.0, 40.0, 180.0];
    let mut out = Vec::with_capacity(steps);
    for k in 0..steps {
        let t = k as f64 * pdrama::PERIOD;
        let u = [
            -40.0 + 10.0 * t.sin(),
            420.0 + 30.0 * (2.0 * t).cos(),
            20.0 * t.sin(),
            150.0 + 30.0 * (3.0 * t).cos(),
            2.0 * (1.3 * t).sin(),
            5.0 * t.cos(),
        ];
        x = truth_model.f(&x, &u);
        let z = truth_model.h(&x, &u);
        let z: [T; 9] = core::array::from_fn(|j| T::lit(z[j] + sigma[j] * rng.normal()));
        let u_t = u.map(T::lit);
        assert!(e.predict(model, &u_t));
        e.update_sequential(model, &z, &u_t, &[true; 9]);
        out.push(e.state().map(|v| v.to_f64()));
    }
    out
}

#[test]
fn generated_and_dense_filters_agree_over_a_long_run() {
    let steps = 4000;
    let g64 = run(&pdrama::System::<f64>::new(), steps);
    let d64 = run(&Dense(pdrama::System::<f64>::new()), steps);
    let g32 = run(&pdrama::System::<f32>::new(), steps);
    let d32 = run(&Dense(pdrama::System::<f32>::new()), steps);
    let worst = |a: &[[f64; 7]], b: &[[f64; 7]], i: usize| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x[i] - y[i]).abs())
            .fold(0.0, f64::max)
    };
    for i in 0..7 {
        let scale = g64.iter().map(|x| x[i].abs()).fold(1.0, f64::max);
        let f64_gap = worst(&g64, &d64, i) / scale;
        let (g, d) = (worst(&g32, &g64, i) / scale, worst(&d32, &d64, i) / scale);
        println!("state {i}: f64 generated vs dense {f64_gap:.2e}; f32 error generated {g:.2e}, dense {d:.2e}");
        assert!(f64_gap < 1e-9, "state {i}: f64 {f64_gap}");
        // f32 with the kernels is as accurate as f32 with the dense code (within 3×
        // or 1e-5 of the scale).
        assert!(g < (3.0 * d).max(1e-5), "state {i}: f32 {g} vs dense {d}");
    }
}

#[test]
fn pdramas_shared_rows_of_h_are_equal_and_chained() {
    let m = pdrama::System::<f64>::new();
    let mut rng = Rng(11);
    for _ in 0..200 {
        let (x, u) = state(&mut rng);
        let h = m.h_jacobian(&x, &u);
        for j in 0..9 {
            if let Some(next) = m.next_with_row(j) {
                assert!(next > j);
                assert_eq!(h[next], h[j], "rows {j} and {next}");
            }
        }
    }
    // Kamnik's shoulder and hip loads measure the same combination of the state.
    let chains: Vec<_> = (0..9)
        .filter_map(|j| m.next_with_row(j).map(|n| (j, n)))
        .collect();
    assert_eq!(chains, [(3, 5), (4, 6), (7, 8)]);
}

/// A cart (position, velocity) seen through its position three times (offsets differ)
/// and once through a mix, with the chains its function declares.
struct Cart(fn(usize) -> Option<usize>);

/// No chains.
const PLAIN: Cart = Cart(|_| None);
/// The shared row of measurements 0, 1, 2 chained.
const CHAINED: Cart = Cart(|j| (j < 2).then_some(j + 1));

impl EkfModel<2, 4, 1> for Cart {
    type Real = f64;
    fn f(&self, x: &[f64; 2], u: &[f64; 1]) -> [f64; 2] {
        [x[0] + 0.01 * x[1], x[1] + 0.01 * u[0]]
    }
    fn f_jacobian(&self, _: &[f64; 2], _: &[f64; 1]) -> [[f64; 2]; 2] {
        [[1.0, 0.01], [0.0, 1.0]]
    }
    fn h(&self, x: &[f64; 2], _: &[f64; 1]) -> [f64; 4] {
        [x[0], x[0] + 0.5, x[0] - 0.2, x[1] + 0.3 * x[0]]
    }
    fn h_jacobian(&self, _: &[f64; 2], _: &[f64; 1]) -> [[f64; 2]; 4] {
        [[1.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.3, 1.0]]
    }
    fn next_with_row(&self, j: usize) -> Option<usize> {
        (self.0)(j)
    }
}

/// The same cart with its measurements in another order, `ORDER[k]` of `Cart` at `k`,
/// and the position ones chained where they are: rows 0, 2 and 3 are the position.
struct Shuffled<const CHAINED: bool>;

const ORDER: [usize; 4] = [0, 3, 1, 2];

impl<const CHAINED: bool> EkfModel<2, 4, 1> for Shuffled<CHAINED> {
    type Real = f64;
    fn f(&self, x: &[f64; 2], u: &[f64; 1]) -> [f64; 2] {
        PLAIN.f(x, u)
    }
    fn f_jacobian(&self, x: &[f64; 2], u: &[f64; 1]) -> [[f64; 2]; 2] {
        PLAIN.f_jacobian(x, u)
    }
    fn h(&self, x: &[f64; 2], u: &[f64; 1]) -> [f64; 4] {
        let z = PLAIN.h(x, u);
        ORDER.map(|k| z[k])
    }
    fn h_jacobian(&self, x: &[f64; 2], u: &[f64; 1]) -> [[f64; 2]; 4] {
        let h = PLAIN.h_jacobian(x, u);
        ORDER.map(|k| h[k])
    }
    fn next_with_row(&self, j: usize) -> Option<usize> {
        match j {
            0 if CHAINED => Some(2),
            2 if CHAINED => Some(3),
            _ => None,
        }
    }
}

/// Runs two filters on the same noisy data, the second seeing the measurements in the
/// order `order` (its measurement k is the first's `order[k]`), and asserts that they
/// make the same decisions and, to rounding, the same estimates, with masks, non-finite
/// values and a gate that bites.
fn same_filter<A, B>(a_model: &A, b_model: &B, order: [usize; 4])
where
    A: EkfModel<2, 4, 1, Real = f64>,
    B: EkfModel<2, 4, 1, Real = f64>,
{
    let sigma = [0.05, 0.2, 0.1, 0.3];
    let new = |sigma: [f64; 4]| {
        let mut e =
            Ekf::<f64, 2, 4>::diagonal([0.0, 0.0], [1.0, 1.0], [1e-6, 1e-4], sigma.map(|s| s * s));
        e.set_gate(Some(6.0));
        e
    };
    let (mut a, mut b) = (new(sigma), new(order.map(|k| sigma[k])));
    let mut rng = Rng(5);
    let (mut used, mut gated) = (0, 0);
    let mut truth = [0.3, -0.2];
    for k in 0..5000 {
        let u = [(0.01 * k as f64).sin()];
        truth = PLAIN.f(&truth, &u);
        let mut z = PLAIN.h(&truth, &u);
        for (j, v) in z.iter_mut().enumerate() {
            // Heavy tails: one in twenty measurements is an outlier the gate should stop.
            let outlier = if rng.uniform() < 0.05 { 20.0 } else { 1.0 };
            *v += outlier * sigma[j] * rng.normal();
        }
        if k % 97 == 0 {
            z[1] = f64::NAN;
        }
        let mask = [k % 7 != 0, k % 5 != 0, true, k % 3 != 0];
        assert!(a.predict(a_model, &u));
        assert!(b.predict(b_model, &u));
        let ra = a.update_sequential(a_model, &z, &u, &mask);
        let rb = b.update_sequential(b_model, &order.map(|j| z[j]), &u, &order.map(|j| mask[j]));
        for (kb, &ka) in order.iter().enumerate() {
            assert_eq!(ra.used[ka], rb.used[kb], "step {k}: measurement {ka} used");
            let scale = rb.nis[kb].abs().max(1.0);
            assert!(
                (ra.nis[ka] - rb.nis[kb]).abs() <= 1e-9 * scale,
                "step {k}: nis {ka}"
            );
        }
        let (xa, xb) = (a.state(), b.state());
        assert!(
            (xa[0] - xb[0]).abs() < 1e-10 && (xa[1] - xb[1]).abs() < 1e-9,
            "step {k}: {xa:?} vs {xb:?}"
        );
        let (pa, pb) = (a.covariance(), b.covariance());
        assert!(
            (pa - pb).abs().max() <= 1e-12 * pb.abs().max(),
            "step {k}: P"
        );
        used += ra.used.iter().filter(|&&u| u).count();
        gated += ra.used.iter().zip(&mask).filter(|(&u, &m)| m && !u).count();
    }
    let (sa, sb) = (a.stats(), b.stats());
    assert_eq!(order.map(|j| sa.used[j]), sb.used);
    assert_eq!(order.map(|j| sa.gated[j]), sb.gated);
    assert_eq!(order.map(|j| sa.non_finite[j]), sb.non_finite);
    // The run exercised both paths.
    assert!(used > 10_000 && gated > 500, "used {used}, refused {gated}");
}

/// A chain of adjacent shared rows is the one-by-one sequential update.
#[test]
fn a_chain_of_shared_rows_is_the_sequential_update() {
    same_filter(&CHAINED, &PLAIN, [0, 1, 2, 3]);
}

/// A chain that skips a measurement takes its members at the first one's turn: the
/// one-by-one sequential update in that order (0, 2, 3, then 1 of `Shuffled`), which
/// is `Cart`'s index order.
#[test]
fn a_chain_across_other_measurements_is_the_sequential_update_in_chain_order() {
    same_filter(&PLAIN, &Shuffled::<true>, ORDER);
    // Unchained, the shuffled filter takes 1 before 2 and 3: other gate decisions.
    let shuffled = Shuffled::<false>;
    let mut e = Ekf::<f64, 2, 4>::diagonal([0.0, 0.0], [1.0, 1.0], [1e-6, 1e-4], [0.01; 4]);
    assert!(e.predict(&shuffled, &[0.0]));
    let r = e.update_sequential(&shuffled, &[0.0, 1.0, 0.0, 0.0], &[0.0], &[true; 4]);
    let mut c = Ekf::<f64, 2, 4>::diagonal([0.0, 0.0], [1.0, 1.0], [1e-6, 1e-4], [0.01; 4]);
    assert!(c.predict(&Shuffled::<true>, &[0.0]));
    let rc = c.update_sequential(&Shuffled::<true>, &[0.0, 1.0, 0.0, 0.0], &[0.0], &[true; 4]);
    assert!(
        (r.nis[1] - rc.nis[1]).abs() > 1e-3,
        "the order shows in measurement 1's NIS"
    );
}

/// A model whose chains are inconsistent (backwards, cyclic, out of range) still has
/// every measurement taken exactly once and nothing panics.
#[test]
fn malformed_chains_take_every_measurement_once() {
    // Backwards, cyclic and out of range.
    let loopy = Cart(|j| {
        [Some(1), Some(0), Some(99), Some(1)]
            .get(j)
            .copied()
            .flatten()
    });
    let mut e = Ekf::<f64, 2, 4>::diagonal([0.0, 0.0], [1.0, 1.0], [1e-6, 1e-4], [0.01; 4]);
    for _ in 0..10 {
        assert!(e.predict(&loopy, &[0.0]));
        e.update_sequential(&loopy, &[0.1, 0.6, -0.1, 0.0], &[0.0], &[true; 4]);
    }
    assert_eq!(e.stats().used, [10; 4]);
}
