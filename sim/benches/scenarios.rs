//! The thesis's chapter 5 (SC9–SC13, 240 runs of 10–20 s at 1 kHz, in parallel on every
//! core) on the plants the simulator prepares at run time and, in the same process, on
//! their compiled twin (`exodyn_generated::cass5_balance_plant`, the same derivation
//! emitted as Rust and built by rustc); one run of SC9 on one thread and the plant's
//! own cost per control period (four forward dynamics for RK4) on both; and what
//! preparing a plant costs (load, derive, compile: cass5's balance plant, cass12).
//! Outputs are not written: this is the simulation alone.

use criterion::{criterion_group, criterion_main, Criterion};
use exodyn_codegen::description::{self, LoadedScenario};
use exodyn_generated::cass5_balance_plant::Model as Compiled;
use exodyn_runtime::RigidBodyDynamics;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

const SCENARIOS: [&str; 5] = [
    "cass_sc09_ideal_push",
    "cass_sc10_plant_variation",
    "cass_sc11_authority",
    "cass_sc12_saturation",
    "cass_sc13_torque_tables",
];

fn path(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel)
}

fn load(name: &str) -> LoadedScenario {
    description::load_scenario(&path(&format!("descriptions/scenarios/{name}.yaml")))
        .unwrap_or_else(|d| panic!("{d}"))
}

fn suite(c: &mut Criterion) {
    let loaded: Vec<LoadedScenario> = SCENARIOS.iter().map(|s| load(s)).collect();
    let runs: usize = loaded
        .iter()
        .map(|l| exodyn_sim::simulate(l, None).expect("runs").0.len())
        .sum();
    eprintln!("chapter 5: {runs} runs");
    let compiled = Compiled::<f64>::default();
    let mut g = c.benchmark_group("chapter5");
    g.sample_size(10).measurement_time(Duration::from_secs(40));
    g.bench_function("sc09_to_sc13_compiled", |b| {
        b.iter(|| {
            for l in &loaded {
                black_box(exodyn_sim::simulate_on(l, &compiled, None).expect("runs"));
            }
        })
    });
    // Each scenario prepares its own plant (derive, compile), as `exodyn simulate` does.
    g.bench_function("sc09_to_sc13_runtime", |b| {
        b.iter(|| {
            for l in &loaded {
                black_box(exodyn_sim::simulate(l, None).expect("runs"));
            }
        })
    });
    g.finish();

    // One 10 s run on this thread: 10 000 control periods.
    let sc09 = &loaded[0];
    let description::ScenarioKind::Balance(b) = &sc09.scenario.kind else {
        panic!("SC9 is a balance scenario");
    };
    let spec = exodyn_sim::sweep::specs(b).remove(0);
    let support = exodyn_sim::balance::Support {
        anterior: 0.2,
        posterior: 0.05,
        lateral: 0.15,
    };
    let runtime = exodyn_sim::plant::balance(&sc09.loaded.model, &[])
        .expect("plant")
        .plant::<5>()
        .expect("five degrees of freedom");
    let mut g = c.benchmark_group("one_run");
    g.sample_size(20);
    g.bench_function("sc09_10s_1khz_compiled", |bench| {
        bench.iter(|| exodyn_sim::balance::run(&compiled, &sc09.scenario, b, &spec, support))
    });
    g.bench_function("sc09_10s_1khz_runtime", |bench| {
        bench.iter(|| exodyn_sim::balance::run(&runtime, &sc09.scenario, b, &spec, support))
    });
    let (q, qd, tau) = ([0.01, 0.02, -0.01, 0.0, 0.03], [0.1; 5], [1.0; 5]);
    g.bench_function("plant_forward_dynamics_x4_compiled", |bench| {
        bench.iter(|| {
            for _ in 0..4 {
                black_box(compiled.forward_dynamics(
                    black_box(&q),
                    black_box(&qd),
                    black_box(&tau),
                ));
            }
        })
    });
    g.bench_function("plant_forward_dynamics_x4_runtime", |bench| {
        bench.iter(|| {
            for _ in 0..4 {
                black_box(runtime.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)));
            }
        })
    });
    g.finish();

    // Preparing a plant: load (model and patient), derive, design the LQR gains, compile.
    let mut g = c.benchmark_group("prepare");
    g.sample_size(10);
    g.bench_function("cass5_balance_plant", |bench| {
        bench.iter(|| {
            let l = load("cass_sc09_ideal_push");
            black_box(exodyn_sim::plant::balance(&l.loaded.model, &[]).expect("plant"))
        })
    });
    g.bench_function("cass12", |bench| {
        bench.iter(|| {
            let l = description::load(&path("descriptions/models/cass12.yaml"), None)
                .unwrap_or_else(|d| panic!("{d}"));
            black_box(exodyn_sim::plant::compile(&l.model).expect("plant"))
        })
    });
    g.finish();
}

criterion_group!(benches, suite);
criterion_main!(benches);
