//! Cost of one control period of the balance controller on the host, in f32 and f64,
//! beside baselines measured in the same run: the generated gravity alone (which the
//! step contains), the same law written on plain arrays, and the law's two 5×5
//! matrix-vector products with nalgebra against plain arrays.

use criterion::{criterion_group, criterion_main, Criterion};
use exodyn_examples::{
    balance_controller, balance_controller_f32, balance_step_arrays, exodyn_law_arrays_f32,
    exodyn_law_nalgebra_f32,
};
use exodyn_generated::cass5;
use exodyn_runtime::control::BalanceInput;
use exodyn_runtime::linalg::{from_rows, Vector};
use exodyn_runtime::RigidBodyDynamics;
use std::hint::black_box;

fn controller(c: &mut Criterion) {
    let q = [0.01, 0.03, -0.02, 0.005, 0.04];
    let qd = [0.1, -0.2, 0.05, 0.0, 0.3];
    let (q32, qd32) = (q.map(|x| x as f32), qd.map(|x| x as f32));
    let mut c64 = balance_controller::<f64>(13.0);
    let mut c32 = balance_controller_f32(13.0);
    let mut g = c.benchmark_group("balance_step");
    g.bench_function("controller_f64", |b| {
        b.iter(|| {
            c64.step(&BalanceInput::upright(
                Vector::from(black_box(q)),
                Vector::from(black_box(qd)),
            ))
        })
    });
    g.bench_function("controller_f32", |b| {
        b.iter(|| {
            c32.step(&BalanceInput::upright(
                Vector::from(black_box(q32)),
                Vector::from(black_box(qd32)),
            ))
        })
    });
    g.bench_function("arrays_f64", |b| {
        b.iter(|| balance_step_arrays(black_box(&q), black_box(&qd), &[26.0; 5]))
    });
    g.bench_function("arrays_f32", |b| {
        b.iter(|| balance_step_arrays(black_box(&q32), black_box(&qd32), &[26.0; 5]))
    });
    g.bench_function("gravity_f64", |b| {
        let m = cass5::Model::<f64>::new();
        b.iter(|| m.gravity(black_box(&q)))
    });
    g.bench_function("gravity_f32", |b| {
        let m = cass5::Model::<f32>::new();
        b.iter(|| m.gravity(black_box(&q32)))
    });
    g.finish();

    let rows: [[f32; 5]; 5] =
        core::array::from_fn(|i| core::array::from_fn(|j| 0.1 * (i * 5 + j) as f32));
    let (s, d) = (from_rows(&rows), from_rows(&rows));
    let (e, ed) = (Vector::from(q32), Vector::from(qd32));
    let mut g = c.benchmark_group("law_products_5x5_f32");
    g.bench_function("nalgebra", |b| {
        b.iter(|| {
            exodyn_law_nalgebra_f32(black_box(&s), black_box(&d), black_box(&e), black_box(&ed))
        })
    });
    g.bench_function("arrays", |b| {
        b.iter(|| {
            exodyn_law_arrays_f32(
                black_box(&rows),
                black_box(&rows),
                black_box(&q32),
                black_box(&qd32),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, controller);
criterion_main!(benches);
