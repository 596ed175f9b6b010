//! `exodyn eval` on its fast path: 100 000 states of `two_link_pendulum.yaml` (every state
//! with `qdd` and `tau`), the model derived and compiled once, then the two passes the
//! command makes: `check` (every state evaluated, nothing written) and `write` (evaluated
//! again and written as pretty JSON). The states are in memory: this is the command's
//! work without the file system.

use criterion::{criterion_group, criterion_main, Criterion};
use exodyn_cli::commands::eval::Evaluator;
use std::fmt::Write as _;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

const STATES: usize = 100_000;

fn states() -> String {
    let mut s = String::from("[");
    for k in 0..STATES {
        let x = (k % 1000) as f64 * 1e-3;
        let sep = if k == 0 { "" } else { "," };
        let _ = write!(
            s,
            "{sep}{{\"q\":[{x},{}],\"qd\":[0.5,{x}],\"qdd\":[1.0,-1.0],\"tau\":[2.0,{}]}}",
            -x,
            0.5 * x
        );
    }
    s.push(']');
    s
}

fn eval(c: &mut Criterion) {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../descriptions/models/two_link_pendulum.yaml");
    let model = exodyn_codegen::load(&path, None)
        .unwrap_or_else(|d| panic!("{d}"))
        .model;
    let input = states();
    let mut g = c.benchmark_group("eval_100k_states");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("prepare", |b| {
        b.iter(|| black_box(Evaluator::new(&model).expect("compiles")))
    });
    let evaluator = Evaluator::new(&model).expect("compiles");
    g.bench_function("check", |b| {
        b.iter(|| {
            black_box(
                evaluator
                    .check("states.json", input.as_bytes())
                    .expect("valid"),
            )
        })
    });
    let mut out = Vec::with_capacity(64 << 20);
    g.bench_function("write", |b| {
        b.iter(|| {
            out.clear();
            black_box(
                evaluator
                    .write("states.json", input.as_bytes(), &mut out)
                    .expect("valid"),
            )
        })
    });
    // What `exodyn eval` does: prepare, check, write.
    g.bench_function("command", |b| {
        b.iter(|| {
            let e = Evaluator::new(&model).expect("compiles");
            e.check("states.json", input.as_bytes()).expect("valid");
            out.clear();
            black_box(
                e.write("states.json", input.as_bytes(), &mut out)
                    .expect("valid"),
            )
        })
    });
    g.finish();
    eprintln!("output: {} MB", out.len() >> 20);
}

criterion_group!(benches, eval);
criterion_main!(benches);
