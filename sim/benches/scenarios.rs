//! Wall time of the thesis's chapter 5 (SC9–SC13, 240 runs of 10–20 s at 1 kHz, in
//! parallel on every core), of each scenario alone, and of one run of SC9 on one thread
//! beside the plant's own cost per control period (four forward dynamics for RK4) in the
//! same process. Outputs are not written: this is the simulation alone.

use criterion::{criterion_group, criterion_main, Criterion};
use exodyn_codegen::description::{self, LoadedScenario};
use exodyn_runtime::RigidBodyDynamics;
use exodyn_sim::plants::cass5_for_cass_thesis::Model;
use std::hint::black_box;
use std::time::Duration;

const SCENARIOS: [&str; 5] = [
    "cass_sc09_ideal_push",
    "cass_sc10_plant_variation",
    "cass_sc11_authority",
    "cass_sc12_saturation",
    "cass_sc13_torque_tables",
];

fn load(name: &str) -> LoadedScenario {
    let path = format!(
        "{}/../descriptions/scenarios/{name}.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    description::load_scenario(std::path::Path::new(&path)).unwrap_or_else(|d| panic!("{d}"))
}

fn suite(c: &mut Criterion) {
    let loaded: Vec<LoadedScenario> = SCENARIOS.iter().map(|s| load(s)).collect();
    let runs: usize = loaded
        .iter()
        .map(|l| exodyn_sim::simulate(l, false).expect("compiled").0.len())
        .sum();
    eprintln!("chapter 5: {runs} runs");
    let mut g = c.benchmark_group("chapter5");
    g.sample_size(10).measurement_time(Duration::from_secs(40));
    g.bench_function("sc09_to_sc13", |b| {
        b.iter(|| {
            for l in &loaded {
                black_box(exodyn_sim::simulate(l, false).expect("compiled"));
            }
        })
    });
    for (name, l) in SCENARIOS.iter().zip(&loaded) {
        g.bench_function(*name, |b| {
            b.iter(|| black_box(exodyn_sim::simulate(l, false).expect("compiled")))
        });
    }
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
    let mut g = c.benchmark_group("one_run");
    g.sample_size(20);
    g.bench_function("sc09_10s_1khz", |bench| {
        bench.iter(|| exodyn_sim::balance::run::<Model<f64>, 5>(&sc09.scenario, b, &spec, support))
    });
    let plant = Model::<f64>::default();
    let (q, qd, tau) = ([0.01, 0.02, -0.01, 0.0, 0.03], [0.1; 5], [1.0; 5]);
    g.bench_function("plant_forward_dynamics_x4", |bench| {
        bench.iter(|| {
            for _ in 0..4 {
                black_box(plant.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)));
            }
        })
    });
    g.finish();
}

criterion_group!(benches, suite);
criterion_main!(benches);
