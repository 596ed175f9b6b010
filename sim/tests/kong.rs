//! The findings of Kong et al. (2010) asserted on the shipped aquatic scenarios (SC1–SC3;
//! SEEDS V.1), in both drag laws, with the published law's violation measured.

use std::path::{Path, PathBuf};

use exodyn_codegen::description::{self, DragLaw, LoadedScenario, Motion, ScenarioKind};
use exodyn_sim::aquatic::AquaticRun;

fn load(name: &str) -> LoadedScenario {
    let path: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../descriptions/scenarios")
        .join(format!("{name}.yaml"));
    description::load_scenario(&path).unwrap_or_else(|d| panic!("{name} does not load:\n{d}"))
}

fn runs(loaded: &LoadedScenario) -> (AquaticRun, AquaticRun) {
    let runs = exodyn_sim::simulate_aquatic(loaded).unwrap_or_else(|e| panic!("{e}"));
    let pick = |law| {
        runs.iter()
            .find(|r| r.law == law)
            .expect("both laws")
            .clone()
    };
    (pick(DragLaw::Exact), pick(DragLaw::Published))
}

fn share(n: usize, of: usize) -> f64 {
    n as f64 / of as f64
}

/// Continuity: the largest change of torque between ticks is a small part of the torque,
/// and halves when the tick rate doubles (a jump would not).
fn assert_continuous(name: &str) {
    let loaded = load(name);
    let (exact, published) = runs(&loaded);
    let mut fast = load(name);
    fast.scenario.control_rate *= 2.0;
    let (fast_exact, _) = runs(&fast);
    for r in [&exact, &published] {
        for j in 0..3 {
            let f = &r.findings;
            assert!(
                f.largest_jump[j] < 0.2 * f.largest_torque[j],
                "{name} joint {j}: jump {} of {}",
                f.largest_jump[j],
                f.largest_torque[j]
            );
        }
    }
    for j in 0..3 {
        let ratio = fast_exact.findings.largest_jump[j] / exact.findings.largest_jump[j];
        assert!(
            (0.4..0.6).contains(&ratio),
            "{name} joint {j}: at twice the rate the jump is {ratio} of it"
        );
    }
}

#[test]
fn sc1_sit_to_stand_computed() {
    let loaded = load("kong_sc01_sts_computed");
    let (exact, published) = runs(&loaded);
    for r in [&exact, &published] {
        let f = &r.findings;
        assert_eq!(f.faults, 0);
        // Seated: f_sat ≈ 1 and the torques ≈ 0 (T_sat = 0).
        let seated: Vec<_> = r
            .samples
            .iter()
            .filter(|s| s.t < 0.4 || s.t > 5.8)
            .collect();
        assert!(seated.iter().all(|s| s.sitting > 0.99));
        assert!(
            f.seated_torque < 0.01 * f.largest_torque[1],
            "seated {}",
            f.seated_torque
        );
        // Standing: the knee is assisted in extension (negative), in every stance tick.
        assert!(
            f.stance_knee_mean < -10.0 && f.stance_knee_extending > 0.99,
            "{f:?}"
        );
        assert!(f.flexed_stance_extending > 0.99);
        // The slow motion's drag is small against buoyancy.
        assert!(
            f.largest_drag < 0.15 * f.largest_buoyancy,
            "{} vs {}",
            f.largest_drag,
            f.largest_buoyancy
        );
    }
    // Drag power: never positive for the exact law; positive in a share for the
    // published one (E2), reported in the README.
    assert_eq!(exact.findings.drag_power_positive, 0);
    let s = share(
        published.findings.active_power_positive,
        published.findings.active_evaluations,
    );
    assert!((0.1..0.5).contains(&s), "published drag adds energy in {s}");
    // The likelihoods of the run: f_sat + f_st + f_sw = 1 per leg at every sample.
    for x in &exact.samples {
        for l in &x.legs {
            assert!((x.sitting + l.stance + l.swing - 1.0).abs() < 1e-12);
        }
    }
    assert_continuous("kong_sc01_sts_computed");
}

#[test]
fn sc2_sit_to_stand_actuated() {
    let loaded = load("kong_sc02_sts_actuated");
    let (exact, published) = runs(&loaded);
    for r in [&exact, &published] {
        let f = &r.findings;
        // Sitting down the actuator's resistance helps the extension assist: |a u| < |T|;
        // standing up it opposes it: |a u| > |T| (Fig. 10(e), E19).
        assert!(f.flexing_ticks > 1000 && f.flexing_smaller > 0.99, "{f:?}");
        assert!(
            f.extending_ticks > 500 && f.extending_larger > 0.99,
            "{f:?}"
        );
        // The compensator delivers the desired torque through the modelled actuator, up
        // to the lag of its filtered acceleration.
        assert!(
            f.largest_delivery_error < 0.05 * f.largest_torque[1],
            "{}",
            f.largest_delivery_error
        );
        // SC1's pattern: extension assist in stance.
        assert!(f.stance_knee_mean < -5.0 && f.stance_knee_extending > 0.99);
    }
    // Seated between 0 and 1 s and from 11 s: f_sat ≈ 1, the GCF sum clearly lower.
    let x = &exact.samples;
    let seated = x.iter().find(|s| s.t >= 0.5).unwrap();
    let standing = x.iter().find(|s| s.t >= 4.5).unwrap();
    assert!(seated.sitting > 0.99 && standing.sitting < 0.01);
    let sum =
        |s: &exodyn_sim::aquatic::Sample| s.legs[0].motion.contact() + s.legs[1].motion.contact();
    assert!(sum(seated) < 0.5 * sum(standing));
    assert_eq!(exact.findings.drag_power_positive, 0);
    assert!(published.findings.drag_power_positive > 0);
    assert_continuous("kong_sc02_sts_actuated");
}

#[test]
fn sc3_walking() {
    let loaded = load("kong_sc03_walking");
    let (exact, published) = runs(&loaded);
    for r in [&exact, &published] {
        let f = &r.findings;
        // The right knee's buoyant torque: larger in stance than in swing, and extending
        // the flexed stance knee.
        assert!(
            f.stance_knee_buoyancy > 3.0 * f.swing_knee_buoyancy,
            "{f:?}"
        );
        assert!(f.flexed_stance_extending > 0.95, "{f:?}");
        // Reynolds numbers of walking (Kong §II-C: 2.5e5–7.5e5).
        assert!((1e5..1.5e6).contains(&f.reynolds_max), "{}", f.reynolds_max);
    }
    // The likelihoods change smoothly: a heel strike (the foot loaded to one body weight
    // within 120 ms) moves f_st by less than one half between 5 ms samples (the torque's
    // continuity is `assert_continuous`'s, below).
    let largest = exact
        .samples
        .windows(2)
        .map(|w| (w[1].legs[1].stance - w[0].legs[1].stance).abs())
        .fold(0.0, f64::max);
    assert!(largest < 0.5, "f_st changes by {largest} in one sample");
    // Never energy from the exact drag; the published law adds it in a share of the
    // evaluations (E2).
    assert_eq!(exact.findings.drag_power_positive, 0);
    let s = share(
        published.findings.active_power_positive,
        published.findings.active_evaluations,
    );
    assert!((0.1..0.9).contains(&s), "published drag adds energy in {s}");
    assert_continuous("kong_sc03_walking");
}

#[test]
fn walking_drag_grows_with_the_square_of_speed() {
    // The same gait at half the cycle rate: the exact drag torques fall by about four,
    // the buoyancy (posture only) not at all.
    let fast = load("kong_sc03_walking");
    let mut slow = load("kong_sc03_walking");
    let ScenarioKind::Aquatic(a) = &mut slow.scenario.kind else {
        panic!("aquatic")
    };
    let Motion::Walking { cycle, .. } = &mut a.motion else {
        panic!("walking")
    };
    *cycle *= 2.0;
    slow.scenario.duration = 1.0 + 4.0 * 4.0 + 1.0;
    let (f, _) = runs(&fast);
    let (s, _) = runs(&slow);
    let ratio = f.findings.largest_drag / s.findings.largest_drag;
    assert!((3.0..5.0).contains(&ratio), "drag ratio {ratio}");
    assert!((f.findings.largest_buoyancy / s.findings.largest_buoyancy - 1.0).abs() < 0.02);
}
