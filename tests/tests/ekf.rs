//! The runtime's extended Kalman filter against a plainly written dense EKF (textbook
//! formulas on `Vec<Vec<f64>>`, Gauss–Jordan inverse) on long runs; sequential against
//! batch updates; masks, non-finite measurements, the Mahalanobis gate and covariance
//! recovery; the filter's consistency (NEES within its chi-square band) on a linear
//! Gaussian system; f32 against f64.
#![allow(
    clippy::needless_range_loop,
    reason = "the textbook filter indexes as the formulas do"
)]

mod common;

use common::Rng;
use exodyn_runtime::estimate::{Ekf, EkfModel};
use exodyn_runtime::linalg::{Matrix, Scalar};
use exodyn_runtime::Real;

/// A damped pendulum sampled at `dt`, torque input, measured by the bob's horizontal
/// position, the rate and the bob's height: nonlinear in both `f` and `h`.
struct Pendulum {
    dt: f64,
}

impl<T: Scalar> EkfModel<2, 3, 1> for PendulumT<T> {
    type Real = T;
    fn f(&self, x: &[T; 2], u: &[T; 1]) -> [T; 2] {
        let dt = T::lit(self.0.dt);
        [
            x[0] + dt * x[1],
            x[1] + dt * (T::lit(-9.81 / 0.8) * Real::sin(x[0]) - T::lit(0.3) * x[1] + u[0]),
        ]
    }
    fn f_jacobian(&self, x: &[T; 2], _u: &[T; 1]) -> [[T; 2]; 2] {
        let dt = T::lit(self.0.dt);
        [
            [T::lit(1.0), dt],
            [
                dt * T::lit(-9.81 / 0.8) * Real::cos(x[0]),
                T::lit(1.0) - dt * T::lit(0.3),
            ],
        ]
    }
    fn h(&self, x: &[T; 2], _u: &[T; 1]) -> [T; 3] {
        [
            T::lit(0.8) * Real::sin(x[0]),
            x[1],
            T::lit(-0.8) * Real::cos(x[0]),
        ]
    }
    fn h_jacobian(&self, x: &[T; 2], _u: &[T; 1]) -> [[T; 2]; 3] {
        [
            [T::lit(0.8) * Real::cos(x[0]), T::lit(0.0)],
            [T::lit(0.0), T::lit(1.0)],
            [T::lit(0.8) * Real::sin(x[0]), T::lit(0.0)],
        ]
    }
}

struct PendulumT<T>(Pendulum, std::marker::PhantomData<T>);

fn pendulum<T>() -> PendulumT<T> {
    PendulumT(Pendulum { dt: 0.01 }, std::marker::PhantomData)
}

type Dense = Vec<Vec<f64>>;

fn mat(r: usize, c: usize) -> Dense {
    vec![vec![0.0; c]; r]
}
fn mul(a: &Dense, b: &Dense) -> Dense {
    let mut m = mat(a.len(), b[0].len());
    for i in 0..a.len() {
        for j in 0..b[0].len() {
            m[i][j] = (0..b.len()).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}
fn t(a: &Dense) -> Dense {
    (0..a[0].len())
        .map(|j| (0..a.len()).map(|i| a[i][j]).collect())
        .collect()
}
fn add(a: &Dense, b: &Dense) -> Dense {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p + q).collect())
        .collect()
}
fn sub(a: &Dense, b: &Dense) -> Dense {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p - q).collect())
        .collect()
}
fn eye(n: usize) -> Dense {
    (0..n)
        .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
        .collect()
}
/// Gauss–Jordan with partial pivoting.
fn inverse(a: &Dense) -> Dense {
    let n = a.len();
    let mut m: Dense = a
        .iter()
        .zip(eye(n))
        .map(|(r, e)| r.iter().copied().chain(e).collect())
        .collect();
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))
            .unwrap();
        m.swap(c, p);
        let d = m[c][c];
        for v in m[c].iter_mut() {
            *v /= d;
        }
        for r in 0..n {
            if r != c {
                let f = m[r][c];
                let row = m[c].clone();
                for (v, w) in m[r].iter_mut().zip(row) {
                    *v -= f * w;
                }
            }
        }
    }
    m.into_iter().map(|r| r[n..].to_vec()).collect()
}
fn col(v: &[f64]) -> Dense {
    v.iter().map(|x| vec![*x]).collect()
}

/// The textbook EKF: the reference the runtime's filter is held to.
struct DenseEkf {
    x: Vec<f64>,
    p: Dense,
    q: Dense,
    r: Dense,
}

impl DenseEkf {
    fn predict(&mut self, m: &PendulumT<f64>, u: &[f64; 1]) {
        let x: [f64; 2] = self.x.clone().try_into().unwrap();
        let f: Dense = m.f_jacobian(&x, u).iter().map(|r| r.to_vec()).collect();
        self.x = m.f(&x, u).to_vec();
        self.p = add(&mul(&mul(&f, &self.p), &t(&f)), &self.q);
    }
    /// The update with the measurements `rows` only.
    fn update(&mut self, m: &PendulumT<f64>, z: &[f64; 3], rows: &[usize]) {
        let x: [f64; 2] = self.x.clone().try_into().unwrap();
        let hx = m.h(&x, &[0.0]);
        let hfull = m.h_jacobian(&x, &[0.0]);
        let h: Dense = rows.iter().map(|&j| hfull[j].to_vec()).collect();
        let r: Dense = rows
            .iter()
            .map(|&i| rows.iter().map(|&j| self.r[i][j]).collect())
            .collect();
        let nu: Vec<f64> = rows.iter().map(|&j| z[j] - hx[j]).collect();
        let s = add(&mul(&mul(&h, &self.p), &t(&h)), &r);
        let k = mul(&mul(&self.p, &t(&h)), &inverse(&s));
        let dx = mul(&k, &col(&nu));
        for i in 0..2 {
            self.x[i] += dx[i][0];
        }
        let ikh = sub(&eye(2), &mul(&k, &h));
        self.p = add(
            &mul(&mul(&ikh, &self.p), &t(&ikh)),
            &mul(&mul(&k, &r), &t(&k)),
        );
    }
}

/// Simulated truth and noisy measurements of the pendulum (σ of each measurement).
fn trajectory(steps: usize, sigma: [f64; 3], seed: u64) -> Vec<([f64; 1], [f64; 3])> {
    let m = pendulum::<f64>();
    let mut rng = Rng(seed);
    let mut x = [0.6, 0.0];
    (0..steps)
        .map(|k| {
            let u = [0.5 * (0.01 * k as f64).sin()];
            x = m.f(&x, &u);
            x[1] += 0.01 * rng.normal();
            let h = m.h(&x, &u);
            (u, std::array::from_fn(|j| h[j] + sigma[j] * rng.normal()))
        })
        .collect()
}

const SIGMA: [f64; 3] = [0.02, 0.05, 0.02];

fn filters() -> (Ekf<f64, 2, 3>, DenseEkf) {
    let r = SIGMA.map(|s| s * s);
    let ekf = Ekf::diagonal([0.5, 0.1], [0.1, 0.1], [1e-6, 1e-4], r);
    let dense = DenseEkf {
        x: vec![0.5, 0.1],
        p: vec![vec![0.1, 0.0], vec![0.0, 0.1]],
        q: vec![vec![1e-6, 0.0], vec![0.0, 1e-4]],
        r: (0..3)
            .map(|i| (0..3).map(|j| if i == j { r[i] } else { 0.0 }).collect())
            .collect(),
    };
    (ekf, dense)
}

#[test]
fn the_test_model_jacobians_are_its_derivatives() {
    let m = pendulum::<f64>();
    let (x, u, h) = ([0.7, -0.4], [0.2], 1e-6);
    let (fj, hj) = (m.f_jacobian(&x, &u), m.h_jacobian(&x, &u));
    for c in 0..2 {
        let (mut a, mut b) = (x, x);
        a[c] += h;
        b[c] -= h;
        for r in 0..2 {
            assert!((fj[r][c] - (m.f(&a, &u)[r] - m.f(&b, &u)[r]) / (2.0 * h)).abs() < 1e-8);
        }
        for r in 0..3 {
            assert!((hj[r][c] - (m.h(&a, &u)[r] - m.h(&b, &u)[r]) / (2.0 * h)).abs() < 1e-8);
        }
    }
}

#[test]
fn batch_and_sequential_updates_agree_with_the_textbook_filter_over_a_long_run() {
    let m = pendulum::<f64>();
    let (mut batch, mut dense) = filters();
    let (mut sequential, _) = filters();
    let all = [true; 3];
    let (mut worst_dense, mut worst_seq) = (0.0f64, 0.0f64);
    for (u, z) in trajectory(20_000, SIGMA, 7) {
        assert!(batch.predict(&m, &u));
        assert!(sequential.predict(&m, &u));
        dense.predict(&m, &u);
        batch.update_batch(&m, &z, &u, &all);
        sequential.update_sequential(&m, &z, &u, &all);
        dense.update(&m, &z, &[0, 1, 2]);
        let (b, s) = (batch.state(), sequential.state());
        for i in 0..2 {
            worst_dense = worst_dense.max((b[i] - dense.x[i]).abs());
            worst_seq = worst_seq.max((b[i] - s[i]).abs());
            for j in 0..2 {
                let p = batch.covariance()[(i, j)];
                worst_dense =
                    worst_dense.max((p - dense.p[i][j]).abs() / dense.p[i][i].abs().max(1e-12));
            }
        }
    }
    assert!(
        worst_dense < 1e-9,
        "batch EKF departs from the textbook one by {worst_dense}"
    );
    assert!(
        worst_seq < 1e-9,
        "sequential departs from batch by {worst_seq}"
    );
    assert_eq!(batch.stats().used, [20_000; 3]);
    assert_eq!(batch.stats().recoveries, 0);
}

#[test]
fn masks_non_finite_measurements_and_the_gate_leave_the_state_alone() {
    let m = pendulum::<f64>();
    let data = trajectory(3000, SIGMA, 11);
    // Measurement 1 dropped out for a stretch: the same as the textbook filter without it.
    let (mut e, mut dense) = filters();
    for (k, (u, z)) in data.iter().enumerate() {
        let gap = (1000..2000).contains(&k);
        assert!(e.predict(&m, u));
        dense.predict(&m, u);
        e.update_batch(&m, z, u, &[true, !gap, true]);
        dense.update(&m, z, if gap { &[0, 2] } else { &[0, 1, 2] });
        for i in 0..2 {
            assert!((e.state()[i] - dense.x[i]).abs() < 1e-9, "step {k}");
        }
    }
    assert_eq!(e.stats().masked, [0, 1000, 0]);
    // A NaN is refused and counted, exactly as if it were masked.
    let (mut a, _) = filters();
    let (mut b, _) = filters();
    for (k, (u, z)) in data.iter().enumerate() {
        assert!(a.predict(&m, u));
        assert!(b.predict(&m, u));
        let mut bad = *z;
        if k % 10 == 0 {
            bad[2] = f64::NAN;
        }
        a.update_sequential(&m, &bad, u, &[true; 3]);
        b.update_sequential(&m, z, u, &[true, true, k % 10 != 0]);
        assert_eq!(a.state(), b.state());
    }
    assert_eq!(a.stats().non_finite, [0, 0, 300]);
    assert!(a.state().iter().all(|x| x.is_finite()));
    // An outlier beyond the gate is refused (sequential: one measurement; batch: the set).
    for batch in [false, true] {
        let (mut e, _) = filters();
        e.set_gate(Some(if batch { 16.27 } else { 10.83 })); // χ² 0.999 quantiles, 3 and 1 dof
        let mut before = [0.0; 2];
        for (k, (u, z)) in data.iter().enumerate() {
            assert!(e.predict(&m, u));
            let mut z = *z;
            if k == 2500 {
                z[0] += 100.0 * SIGMA[0];
                before = e.state();
            }
            let report = if batch {
                e.update_batch(&m, &z, u, &[k == 2500, k != 2500, k != 2500])
            } else {
                e.update_sequential(&m, &z, u, &[k == 2500, k != 2500, k != 2500])
            };
            if k == 2500 {
                assert!(!report.used[0] && report.nis[0] > 1000.0);
                assert_eq!(e.state(), before, "an outlier never reaches the state");
            }
        }
        assert_eq!(e.stats().gated[0], 1, "batch {batch}");
        assert!(
            e.stats().gated[1] + e.stats().gated[2] < 10,
            "few gated otherwise: {:?}",
            e.stats()
        );
    }
}

#[test]
fn a_covariance_that_stops_being_positive_definite_is_reset() {
    let m = pendulum::<f64>();
    // A negative process noise drives P indefinite; the filter resets it to P₀.
    let mut e =
        Ekf::<f64, 2, 3>::diagonal([0.5, 0.1], [0.1, 0.1], [-0.5, -0.5], SIGMA.map(|s| s * s));
    for (u, z) in trajectory(50, SIGMA, 3) {
        let _ = e.predict(&m, &u);
        e.update_batch(&m, &z, &u, &[true; 3]);
        assert!(nalgebra::Cholesky::new(e.covariance()).is_some());
    }
    assert!(e.stats().recoveries > 0);
    assert!(e.state().iter().all(|x| x.is_finite()));
    // A non-finite input refuses the prediction and changes nothing.
    let before = e.state();
    assert!(!e.predict(&m, &[f64::NAN]));
    assert_eq!(e.state(), before);
    assert_eq!(e.stats().failed_predictions, 1);
}

/// One state measured twice by sensors so precise that, with a vague `P₀`, the
/// innovation covariance `S = P₀ [1 1; 1 1] + R` is singular in `f32` (`1000 + 1e-12`
/// rounds to `1000`) and merely ill-conditioned in `f64`.
struct TwiceMeasured<T>(std::marker::PhantomData<T>);

impl<T: Scalar> EkfModel<1, 2, 0> for TwiceMeasured<T> {
    type Real = T;
    fn f(&self, x: &[T; 1], _: &[T; 0]) -> [T; 1] {
        *x
    }
    fn f_jacobian(&self, _: &[T; 1], _: &[T; 0]) -> [[T; 1]; 1] {
        [[T::lit(1.0)]]
    }
    fn h(&self, x: &[T; 1], _: &[T; 0]) -> [T; 2] {
        [x[0], x[0]]
    }
    fn h_jacobian(&self, _: &[T; 1], _: &[T; 0]) -> [[T; 1]; 2] {
        [[T::lit(1.0)], [T::lit(1.0)]]
    }
}

#[test]
fn an_innovation_covariance_that_cannot_be_factorised_is_named_as_such() {
    let m32 = TwiceMeasured::<f32>(std::marker::PhantomData);
    let mut e32 = Ekf::<f32, 1, 2>::diagonal([0.0], [1000.0], [0.0], [1e-12, 1e-12]);
    let report = e32.update_batch(&m32, &[0.5, 0.5], &[], &[true; 2]);
    assert_eq!(report.used, [false; 2]);
    assert_eq!(e32.state(), [0.0], "a refused update changes nothing");
    let s = e32.stats();
    assert_eq!(s.ill_conditioned, [1, 1]);
    assert_eq!(s.non_finite, [0, 0], "the measurements were finite");
    // The same update in f64 factorises and is used.
    let m64 = TwiceMeasured::<f64>(std::marker::PhantomData);
    let mut e64 = Ekf::<f64, 1, 2>::diagonal([0.0], [1000.0], [0.0], [1e-12, 1e-12]);
    assert_eq!(
        e64.update_batch(&m64, &[0.5, 0.5], &[], &[true; 2]).used,
        [true; 2]
    );
    assert!((e64.state()[0] - 0.5).abs() < 1e-9);
    assert_eq!(e64.stats().ill_conditioned, [0, 0]);
}

/// A constant-velocity target with white acceleration, position measured: linear and
/// Gaussian, so a well-tuned filter's NEES averages the state dimension.
struct ConstantVelocity;

impl EkfModel<2, 1, 0> for ConstantVelocity {
    type Real = f64;
    fn f(&self, x: &[f64; 2], _: &[f64; 0]) -> [f64; 2] {
        [x[0] + 0.1 * x[1], x[1]]
    }
    fn f_jacobian(&self, _: &[f64; 2], _: &[f64; 0]) -> [[f64; 2]; 2] {
        [[1.0, 0.1], [0.0, 1.0]]
    }
    fn h(&self, x: &[f64; 2], _: &[f64; 0]) -> [f64; 1] {
        [x[0]]
    }
    fn h_jacobian(&self, _: &[f64; 2], _: &[f64; 0]) -> [[f64; 2]; 1] {
        [[1.0, 0.0]]
    }
}

#[test]
fn the_filter_is_consistent_on_a_linear_gaussian_system() {
    // Q of white acceleration σ_a = 0.5 m/s² over dt = 0.1 s; R of σ = 0.2 m.
    let (dt, sa, sr) = (0.1f64, 0.5f64, 0.2f64);
    let q = Matrix::<f64, 2, 2>::new(
        dt.powi(4) / 4.0,
        dt.powi(3) / 2.0,
        dt.powi(3) / 2.0,
        dt * dt,
    ) * (sa * sa);
    // Q = G Gᵀ σ_a² is of rank one: the noise is G a with a ~ N(0, σ_a²).
    let g = nalgebra::Vector2::new(dt * dt / 2.0, dt);
    let mut nees_sum = 0.0;
    let (runs, steps) = (50, 200);
    for run in 0..runs {
        let mut rng = Rng(100 + run);
        let mut x = nalgebra::Vector2::new(0.0, 1.0);
        let p0 = Matrix::<f64, 2, 2>::from_diagonal(&nalgebra::Vector2::new(1.0, 1.0));
        let x0 = x + chol_of(&p0) * nalgebra::Vector2::new(rng.normal(), rng.normal());
        let mut e = Ekf::<f64, 2, 1>::new([x0[0], x0[1]], p0, q, Matrix::<f64, 1, 1>::new(sr * sr));
        for _ in 0..steps {
            x = nalgebra::Vector2::new(x[0] + dt * x[1], x[1]) + g * (sa * rng.normal());
            let z = [x[0] + sr * rng.normal()];
            assert!(e.predict(&ConstantVelocity, &[]));
            e.update_batch(&ConstantVelocity, &z, &[], &[true]);
            let err = x - nalgebra::Vector2::from(e.state());
            nees_sum += err.dot(&(e.covariance().try_inverse().unwrap() * err));
        }
    }
    // The mean of runs × steps NEES values, each χ² with 2 dof: 2 ± 3σ of the mean of
    // 10 000 (correlated in time, so the band is widened by √10).
    let mean = nees_sum / f64::from(runs as u32 * steps);
    let band = 3.0 * (4.0f64 / 10_000.0).sqrt() * 10f64.sqrt();
    eprintln!("NEES mean {mean} (2 ± {band})");
    assert!(
        (mean - 2.0).abs() < band,
        "NEES mean {mean}, expected 2 ± {band}"
    );
}

fn chol_of(p: &Matrix<f64, 2, 2>) -> Matrix<f64, 2, 2> {
    nalgebra::Cholesky::new(*p).unwrap().l()
}

#[test]
fn f32_tracks_f64() {
    let (m64, m32) = (pendulum::<f64>(), pendulum::<f32>());
    let (mut e64, _) = filters();
    let mut e32 = Ekf::<f32, 2, 3>::diagonal(
        [0.5, 0.1],
        [0.1, 0.1],
        [1e-6, 1e-4],
        SIGMA.map(|s| (s * s) as f32),
    );
    let mut worst = 0.0f64;
    for (u, z) in trajectory(5000, SIGMA, 5) {
        assert!(e64.predict(&m64, &u));
        assert!(e32.predict(&m32, &[u[0] as f32]));
        e64.update_sequential(&m64, &z, &u, &[true; 3]);
        e32.update_sequential(&m32, &z.map(|v| v as f32), &[u[0] as f32], &[true; 3]);
        for i in 0..2 {
            worst = worst.max((e64.state()[i] - f64::from(e32.state()[i])).abs());
        }
    }
    assert!(worst < 1e-3, "f32 departs by {worst} rad");
}
