//! Cost of one PDRAMA filter step (Kamnik & Bajd 2007: predict and update, 7 states,
//! 9 measurements) on the host, in f32 and f64, batch and sequential, beside the
//! generated `f`, `F`, `h`, `H` alone, measured in the same run.

use criterion::{criterion_group, criterion_main, Criterion};
use exodyn_examples::pdrama_filter;
use exodyn_generated::pdrama;
use exodyn_runtime::estimate::EkfModel;
use std::hint::black_box;

fn step(c: &mut Criterion) {
    let x = [0.3, -0.2, 0.5, -0.1, 0.4, 40.0, 180.0];
    let u = [10.0, 200.0, 15.0, 150.0, 3.0, 4.0];
    let system64 = pdrama::System::<f64>::new();
    let z = system64.h(&x, &u);
    let (z32, u32) = (z.map(|v| v as f32), u.map(|v| v as f32));
    let system32 = pdrama::System::<f32>::new();
    let mut g = c.benchmark_group("pdrama_step");
    let mut f64_filter = pdrama_filter::<f64>();
    let mut f32_filter = pdrama_filter::<f32>();
    g.bench_function("batch_f64", |b| {
        b.iter(|| {
            black_box(f64_filter.predict(&system64, black_box(&u)));
            f64_filter.update_batch(&system64, black_box(&z), &u, &[true; 9])
        })
    });
    g.bench_function("batch_f32", |b| {
        b.iter(|| {
            black_box(f32_filter.predict(&system32, black_box(&u32)));
            f32_filter.update_batch(&system32, black_box(&z32), &u32, &[true; 9])
        })
    });
    let mut seq64 = pdrama_filter::<f64>();
    let mut seq32 = pdrama_filter::<f32>();
    g.bench_function("sequential_f64", |b| {
        b.iter(|| {
            black_box(seq64.predict(&system64, black_box(&u)));
            seq64.update_sequential(&system64, black_box(&z), &u, &[true; 9])
        })
    });
    g.bench_function("sequential_f32", |b| {
        b.iter(|| {
            black_box(seq32.predict(&system32, black_box(&u32)));
            seq32.update_sequential(&system32, black_box(&z32), &u32, &[true; 9])
        })
    });
    g.bench_function("generated_f_F_h_H_f64", |b| {
        b.iter(|| {
            let (x, u) = (black_box(&x), black_box(&u));
            (
                system64.f(x, u),
                system64.f_jacobian(x, u),
                system64.h(x, u),
                system64.h_jacobian(x, u),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, step);
criterion_main!(benches);
