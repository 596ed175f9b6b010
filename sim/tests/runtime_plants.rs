//! The run-time plant against its compiled twin: SC9 simulated on the plant the
//! simulator derives and compiles when the scenario is loaded, and on
//! `exodyn_generated::cass5_balance_plant` (the same derivation emitted as Rust by the
//! generator and built by rustc). Every recorded sample must agree to 1e-12 relative
//! (in practice they are equal bit for bit: same schedule, same libm).

use std::path::Path;

use exodyn_codegen::description;

#[test]
fn sc09_on_the_run_time_plant_follows_the_compiled_plant() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../descriptions/scenarios/cass_sc09_ideal_push.yaml");
    let loaded = description::load_scenario(&path).unwrap_or_else(|d| panic!("{d}"));
    let compiled = exodyn_generated::cass5_balance_plant::Model::<f64>::default();
    let (reference, _) = exodyn_sim::simulate_on(&loaded, &compiled, None).expect("compiled");
    let (runs, _) = exodyn_sim::simulate(&loaded, None).expect("run time");
    assert_eq!(runs.len(), reference.len());
    let mut compared = 0usize;
    let mut worst = 0.0f64;
    for (a, b) in runs.iter().zip(&reference) {
        assert_eq!(a.samples.len(), b.samples.len());
        assert!(a.samples.len() >= 1000, "{} samples", a.samples.len());
        for (x, y) in a.samples.iter().zip(&b.samples) {
            let values = |s: &exodyn_sim::balance::Sample| -> Vec<f64> {
                [&s.q, &s.qd, &s.feedback, &s.gravity, &s.total]
                    .into_iter()
                    .flatten()
                    .copied()
                    .chain(s.com)
                    .collect()
            };
            for (u, v) in values(x).iter().zip(values(y)) {
                let scale = u.abs().max(v.abs()).max(1e-3);
                worst = worst.max((u - v).abs() / scale);
                compared += 1;
            }
        }
        assert_eq!(a.outcome, b.outcome);
    }
    assert!(worst <= 1e-12, "largest relative difference {worst:e}");
    assert!(compared > 10_000, "{compared} values compared");
}
