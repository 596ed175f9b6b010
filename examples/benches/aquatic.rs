//! Cost of one aquatic-emulator tick for both legs (Kong et al. 2010, S22) on the host,
//! in f32 and f64, beside baselines measured in the same run: the generated buoyancy and
//! exact drag of the four sub-models alone (what the tick evaluates), and the phase
//! likelihoods alone.

use criterion::{criterion_group, criterion_main, Criterion};
use exodyn_examples::aquatic_emulator;
use exodyn_generated::kong7;
use exodyn_runtime::aquatic::{AquaticInput, LegSensors, PhaseParams};
use exodyn_runtime::{DragMode, Hydrodynamics, Real};
use std::hint::black_box;

fn input<T: Real>() -> AquaticInput<T> {
    let l = |a: [f64; 3], r: [f64; 3], c: f64| LegSensors {
        angle: a.map(T::lit),
        rate: r.map(T::lit),
        contact: T::lit(c),
    };
    // Mid-stance on the left, mid-swing on the right (every sub-model active).
    AquaticInput {
        left: l([0.1, 0.2, 0.1], [-0.8, 0.3, 0.5], 600.0),
        right: l([0.3, 0.9, -0.1], [1.5, -3.0, 1.0], 40.0),
    }
}

fn tick(c: &mut Criterion) {
    let mut e64 = aquatic_emulator::<f64>().expect("kong7's legs");
    let mut e32 = aquatic_emulator::<f32>().expect("kong7's legs");
    let (i64, i32) = (input::<f64>(), input::<f32>());
    let mut g = c.benchmark_group("aquatic_tick");
    g.bench_function("emulator_f64", |b| b.iter(|| e64.step(black_box(&i64))));
    g.bench_function("emulator_f32", |b| b.iter(|| e32.step(black_box(&i32))));
    fn terms<T: Real>() -> impl FnMut() -> T {
        let (sl, sr) = (
            kong7::stance_left::Model::<T>::new(),
            kong7::stance_right::Model::<T>::new(),
        );
        let (wl, wr) = (
            kong7::swing_left::Model::<T>::new(),
            kong7::swing_right::Model::<T>::new(),
        );
        let q3 = [0.1, 0.2, 0.1].map(T::lit);
        let qd3 = [0.5, 0.3, -0.8].map(T::lit);
        let q6 = [0.0, 0.0, 0.02, 0.3, 0.9, -0.1].map(T::lit);
        let qd6 = [0.4, 0.0, 0.1, 1.5, -3.0, 1.0].map(T::lit);
        let beta = T::lit(0.3);
        move || {
            let (q3, qd3, q6, qd6) = (
                black_box(&q3),
                black_box(&qd3),
                black_box(&q6),
                black_box(&qd6),
            );
            sl.buoyancy(q3, beta)[0]
                + sl.drag(q3, qd3, DragMode::Exact)[0]
                + sr.buoyancy(q3, beta)[0]
                + sr.drag(q3, qd3, DragMode::Exact)[0]
                + wl.buoyancy(q6, beta)[3]
                + wl.drag(q6, qd6, DragMode::Exact)[3]
                + wr.buoyancy(q6, beta)[3]
                + wr.drag(q6, qd6, DragMode::Exact)[3]
        }
    }
    let mut t64 = terms::<f64>();
    let mut t32 = terms::<f32>();
    g.bench_function("generated_terms_f64", |b| b.iter(&mut t64));
    g.bench_function("generated_terms_f32", |b| b.iter(&mut t32));
    let p = PhaseParams::<f64>::for_body_weight(736.0);
    g.bench_function("likelihoods_f64", |b| {
        b.iter(|| p.phases(black_box(600.0), black_box(40.0)))
    });
    g.finish();
}

criterion_group!(benches, tick);
criterion_main!(benches);
