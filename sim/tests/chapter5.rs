//! The qualitative findings of Cass (2008), chapter 5, asserted on the shipped scenarios
//! (SC9–SC12; SEEDS V.3), and where our reproduction departs from them, the departure
//! as measured, so that a change of physics shows up here and in the README together.

use std::path::{Path, PathBuf};

use exodyn_codegen::description::{self, Direction, LoadedScenario};
use exodyn_sim::balance::{self, Run};

fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../descriptions/scenarios")
        .join(format!("{name}.yaml"))
}

fn load(name: &str) -> LoadedScenario {
    description::load_scenario(&scenario_path(name))
        .unwrap_or_else(|d| panic!("{name} does not load:\n{d}"))
}

fn runs(name: &str) -> Vec<Run> {
    exodyn_sim::simulate(&load(name), None)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .0
}

/// The value of sweep axis `key` of a run.
fn axis<'a>(r: &'a Run, key: &str) -> Option<&'a str> {
    r.spec
        .axes
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
}

fn direction(r: &Run) -> Direction {
    r.spec.push.as_ref().expect("a push").direction
}

/// The runs pushed in `d`, by authority from full to lowest.
fn by_falling_authority(runs: &[Run], d: Direction) -> Vec<&Run> {
    let mut v: Vec<&Run> = runs.iter().filter(|r| direction(r) == d).collect();
    v.sort_by(|a, b| b.spec.alpha[0].total_cmp(&a.spec.alpha[0]));
    v
}

const KNEE: usize = 2;
const DIRECTIONS: [Direction; 3] = [
    Direction::Anterior,
    Direction::Posterior,
    Direction::Lateral,
];

/// Every run stable, else the first that is not.
fn assert_all_stable(runs: &[Run]) {
    for r in runs {
        assert!(r.outcome.stable, "{}: {:?}", r.spec.label, r.outcome);
    }
}

#[test]
fn sc09_ideal_system_returns_upright_after_the_push() {
    let runs = runs("cass_sc09_ideal_push");
    assert_eq!(runs.len(), 1);
    let r = &runs[0];
    let o = &r.outcome;
    assert!(o.stable && !o.diverged, "{o:?}");
    // The COM moves with the push (anterior, +x), peaks after the push has ended and
    // control resumed, and comes back: 40 % of the peak, then to within a millimetre.
    let peak = r
        .samples
        .iter()
        .max_by(|a, b| a.com[0].total_cmp(&b.com[0]))
        .expect("samples");
    assert!(
        peak.com[0] > 0.005 && peak.com[0] < 0.05,
        "peak {}",
        peak.com[0]
    );
    assert!(o.peak_time > 0.6, "peak at {} s", o.peak_time);
    let onset = o.return40_from_onset.expect("returns to 40 %");
    let from_peak = o.return40_from_peak.expect("returns to 40 %");
    assert!(onset > from_peak && from_peak > 0.0);
    assert!((onset - from_peak - (o.peak_time - 0.5)).abs() < 1e-9);
    let last = r.samples.last().expect("samples");
    let com0 = r.samples[0].com;
    assert!((last.com[0] - com0[0]).abs() < 1e-3, "{:?}", last.com);
    assert!(o.lean_exceeded.iter().all(|x| !x) && !o.outside_support);
    // Our measured return (README): 1.08 s from onset against the thesis's 2.85 s.
    assert!((0.5..2.85).contains(&onset), "{onset}");
}

#[test]
fn sc10_every_plant_permutation_returns() {
    let runs = runs("cass_sc10_plant_variation");
    assert_eq!(runs.len(), 24, "8 permutations (E57) × 3 directions");
    assert_all_stable(&runs);
    // Little spread: within a direction the peak excursions stay within ±15 % of their
    // mean (Cass Figs. 5.4–5.15; measured: ±7 %).
    for d in DIRECTIONS {
        let peaks: Vec<f64> = runs
            .iter()
            .filter(|r| direction(r) == d)
            .map(|r| r.outcome.peak)
            .collect();
        let mean = peaks.iter().sum::<f64>() / peaks.len() as f64;
        for p in &peaks {
            assert!((p / mean - 1.0).abs() < 0.15, "{d:?}: {peaks:?}");
        }
    }
}

#[test]
fn sc11_lower_authority_settles_slower_and_flags_impossible_poses() {
    let runs = runs("cass_sc11_authority");
    assert_eq!(runs.len(), 30);
    assert_all_stable(&runs);
    for d in DIRECTIONS {
        let v = by_falling_authority(&runs, d);
        assert_eq!(v.len(), 10);
        // Overshoot grows strictly, settling never shortens by more than one output
        // sample (10 ms) and grows strongly overall (the controller is the only damping).
        for w in v.windows(2) {
            let (hi, lo) = (&w[0].outcome, &w[1].outcome);
            assert!(lo.peak > hi.peak, "{d:?}: {} vs {}", lo.peak, hi.peak);
            let (s_hi, s_lo) = (hi.settling.unwrap(), lo.settling.unwrap());
            assert!(s_lo >= s_hi - 0.0101, "{d:?}: settling {s_lo} after {s_hi}");
        }
        let first = v[0].outcome.settling.unwrap();
        let last = v[9].outcome.settling.unwrap();
        assert!(last > 3.0 * first, "{d:?}: settling {first} → {last}");
    }
    // Backward lean beyond 4° only for a < 0.2, and only after a posterior push, as in
    // the thesis.
    for r in &runs {
        let flagged = r.outcome.lean_exceeded[1];
        let expected = direction(r) == Direction::Posterior && r.spec.alpha[0] < 0.2;
        assert_eq!(flagged, expected, "{}", r.spec.label);
    }
    // Knee hyperextension (past 5°) grows as authority falls after sagittal pushes, and
    // once flagged stays flagged at every lower authority; lateral pushes leave the knee
    // alone.
    for d in [Direction::Anterior, Direction::Posterior] {
        let v = by_falling_authority(&runs, d);
        for w in v.windows(2) {
            let (hi, lo) = (&w[0].outcome, &w[1].outcome);
            assert!(lo.angle_range[KNEE].0 > hi.angle_range[KNEE].0, "{d:?}");
            assert!(!hi.hyperextension || lo.hyperextension, "{d:?}");
        }
    }
    let posterior = by_falling_authority(&runs, Direction::Posterior);
    let flagged: Vec<f64> = posterior
        .iter()
        .filter(|r| r.outcome.hyperextension)
        .map(|r| r.spec.alpha[0])
        .collect();
    assert_eq!(flagged, vec![0.1], "posterior push: hyperextension at");
    // The departure (README, SC11): after an anterior push our knee passes 5° already at
    // full authority (the thesis: only for a < 0.3).
    let anterior = by_falling_authority(&runs, Direction::Anterior);
    assert!(anterior.iter().all(|r| r.outcome.hyperextension));
    // Beyond the anatomical ranges of motion: only at the lowest authority (the hip
    // extended past 20° after an anterior push at a = 0.1).
    for r in &runs {
        let expected: Vec<usize> = if r.spec.label == "all_anterior_0.1" {
            vec![4]
        } else {
            vec![]
        };
        assert_eq!(r.outcome.out_of_range, expected, "{}", r.spec.label);
    }
    for r in by_falling_authority(&runs, Direction::Lateral) {
        assert!(!r.outcome.hyperextension);
        assert!(r.outcome.angle_range[KNEE].0.abs() < 1e-9);
    }
}

#[test]
fn sc12_saturation_thresholds() {
    let runs = runs("cass_sc12_saturation");
    assert_eq!(runs.len(), 13 * 4 * 3);
    let find = |d: &str, limit: f64, variant: &str| -> &Run {
        runs.iter()
            .find(|r| {
                axis(r, "direction") == Some(d)
                    && axis(r, "variant") == Some(variant)
                    && r.spec.saturation.map(|s| s.0) == Some(limit)
            })
            .unwrap_or_else(|| panic!("{d} {limit} {variant}"))
    };
    let variants = [
        "total_per_leg",
        "total_per_joint",
        "feedback_per_leg",
        "feedback_per_joint",
    ];
    // Per merged joint at 2 τ is per leg at τ (the merged joints have two actuators).
    for d in ["anterior", "posterior", "lateral"] {
        for scope in ["total", "feedback"] {
            for l in 1..=6 {
                let leg = find(d, f64::from(l), &format!("{scope}_per_leg"));
                let joint = find(d, f64::from(2 * l), &format!("{scope}_per_joint"));
                assert_eq!(leg.outcome, joint.outcome, "{d} {scope} {l}");
            }
        }
    }
    // Anterior and posterior pushes are mirror images (stability and excursion).
    for v in variants {
        for l in 1..=13 {
            let (a, p) = (
                find("anterior", f64::from(l), v),
                find("posterior", f64::from(l), v),
            );
            assert_eq!(a.outcome.stable, p.outcome.stable, "{v} {l}");
            assert!((a.outcome.peak - p.outcome.peak).abs() < 1e-9 * a.outcome.peak.max(1e-3));
        }
    }
    // Sagittal pushes: unstable at the lowest limit, stable at the highest, and once
    // stable, stable at every higher limit, in the default reading (total per leg) and
    // both feedback readings.
    for v in ["total_per_leg", "feedback_per_leg", "feedback_per_joint"] {
        let stable: Vec<bool> = (1..=13)
            .map(|l| find("anterior", f64::from(l), v).outcome.stable)
            .collect();
        assert!(!stable[0] && stable[12], "{v}: {stable:?}");
        let first = stable.iter().position(|s| *s).unwrap();
        assert!(stable[first..].iter().all(|s| *s), "{v}: {stable:?}");
    }
    // Clipping the total torque per merged joint never holds the body up to 13 N·m.
    assert!(
        (1..=13).all(|l| !find("anterior", f64::from(l), "total_per_joint")
            .outcome
            .stable)
    );
    // The thresholds we measure (README, SC12): total per leg from 12 N·m, feedback per
    // leg from 2, feedback per joint from 3; the thesis's 6/7 N·m is none of them.
    let threshold = |d: &str, v: &str| {
        (1..=13)
            .rev()
            .take_while(|&l| find(d, f64::from(l), v).outcome.stable)
            .last()
    };
    assert_eq!(threshold("anterior", "total_per_leg"), Some(12));
    assert_eq!(threshold("anterior", "feedback_per_leg"), Some(2));
    assert_eq!(threshold("anterior", "feedback_per_joint"), Some(3));
    // Lateral pushes: with the feedback clipped (gravity compensation whole) no run falls
    // at any limit, and at 1 N·m the COM leaves the base of support, as in the thesis.
    // With the total clipped they fall below 13 N·m per leg: holding the lateral lean
    // needs more torque than that (README).
    for v in ["feedback_per_leg", "feedback_per_joint"] {
        for l in 1..=13 {
            assert!(
                !find("lateral", f64::from(l), v).outcome.diverged,
                "{v} {l}"
            );
        }
        assert!(find("lateral", 1.0, v).outcome.outside_support, "{v}");
    }
    // … and, per merged joint, the coronal ankle leaves its range of motion (15°).
    assert_eq!(
        find("lateral", 1.0, "feedback_per_joint")
            .outcome
            .out_of_range,
        vec![0]
    );
    assert!(find("lateral", 1.0, "total_per_leg").outcome.diverged);
}

#[test]
fn sc12_summary_records_the_e60_reading_against_the_thesis() {
    let runs = runs("cass_sc12_saturation");
    let (md, json) = exodyn_sim::report::saturation_thresholds(&runs);
    let rows = json.as_array().expect("rows");
    assert_eq!(rows.len(), 4);
    let row = |v: &str| rows.iter().find(|r| r["variant"] == v).expect(v);
    assert_eq!(row("total_per_leg")["anterior"], 12.0);
    assert_eq!(row("feedback_per_leg")["lateral"], 2.0);
    assert!(row("total_per_joint")["anterior"].is_null());
    assert!(rows.iter().all(|r| r["matches_thesis"] == false));
    assert!(md.contains("| total per leg | 12 | 12 | 13 | no |"), "{md}");
}

/// The SC9 scenario with `edit` applied to its text.
/// SC9's plant, as the simulator prepares it.
fn sc09_plant() -> exodyn_sim::plant::JitPlant<5> {
    let loaded = load("cass_sc09_ideal_push");
    exodyn_sim::plant::balance(&loaded.loaded.model, &[])
        .unwrap_or_else(|e| panic!("{e}"))
        .plant::<5>()
        .expect("cass5 has five degrees of freedom")
}

fn sc09_with(edit: impl Fn(&str) -> String) -> Run {
    let path = scenario_path("cass_sc09_ideal_push");
    let text = edit(&std::fs::read_to_string(&path).expect("readable"));
    let loaded = description::parse_scenario(
        "cass_sc09_edited.yaml",
        &text,
        path.parent().expect("a folder"),
    )
    .unwrap_or_else(|d| panic!("{d}"));
    let (mut runs, _) = exodyn_sim::simulate(&loaded, None).expect("compiled");
    runs.remove(0)
}

#[test]
fn rk4_has_converged_at_one_step_per_control_period() {
    let one = sc09_with(|t| t.to_string());
    let four = sc09_with(|t| t.replace("duration: 10\n", "duration: 10\nsubsteps: 4\n"));
    assert_eq!(one.samples.len(), four.samples.len());
    let worst = one
        .samples
        .iter()
        .zip(&four.samples)
        .flat_map(|(a, b)| a.q.iter().zip(&b.q).map(|(x, y)| (x - y).abs()))
        .fold(0.0f64, f64::max);
    assert!(worst < 1e-9, "joint angles differ by {worst} rad");
    assert!((one.outcome.peak - four.outcome.peak).abs() < 1e-10);
    assert_eq!(
        one.outcome.return40_from_onset,
        four.outcome.return40_from_onset
    );
}

/// The push through `Jᵀ F` at the centre of mass: while it acts the feedback is
/// suspended and the gravity compensation cancels the nominal plant's gravity, so the
/// ankle's generalised momentum (the angular momentum about the sagittal ankle axis)
/// gains the push's moment `F · z_com · Δt`.
#[test]
fn the_push_delivers_its_impulse() {
    use exodyn_runtime::{CentreOfMass, RigidBodyDynamics};
    let run = sc09_with(|t| t.to_string());
    let plant = sc09_plant();
    let at = |t: f64| {
        run.samples
            .iter()
            .find(|s| (s.t - t).abs() < 1e-9)
            .expect("a sample")
    };
    let momentum = |s: &balance::Sample| -> [f64; 5] {
        let q: [f64; 5] = s.q.clone().try_into().unwrap();
        let m = plant.mass_matrix(&q);
        core::array::from_fn(|i| (0..5).map(|j| m[i][j] * s.qd[j]).sum())
    };
    let (before, after) = (at(0.5), at(0.6));
    assert!(before.qd.iter().all(|x| x.abs() < 1e-12), "{:?}", before.qd);
    let z = plant.centre_of_mass(&[0.0; 5])[2];
    let expected = 72.0 * z * 0.1;
    let gained = momentum(after)[1] - momentum(before)[1];
    assert!(
        (gained / expected - 1.0).abs() < 2e-3,
        "{gained} vs {expected}"
    );
}

/// E58's reading: `A_o d e_ankle` on the nominal plant accelerates the ankle alone, by
/// `d = F / (m h)`, while the feedback is suspended.
#[test]
fn the_inertia_push_accelerates_the_ankle_alone() {
    use exodyn_runtime::CentreOfMass;
    let run = sc09_with(|t| {
        t.replace(
            "at: com }",
            "model: inertia, ankle: { sagittal: ankle_sagittal, coronal: ankle_coronal } }",
        )
    });
    let plant = sc09_plant();
    let h = plant.centre_of_mass(&[0.0; 5])[2];
    let d = 72.0 / (plant.total_mass() * h);
    let s = run
        .samples
        .iter()
        .find(|s| (s.t - 0.6).abs() < 1e-9)
        .expect("a sample");
    assert!(
        (s.qd[1] / (d * 0.1) - 1.0).abs() < 2e-3,
        "{} vs {}",
        s.qd[1],
        d * 0.1
    );
    for (i, v) in s.qd.iter().enumerate().filter(|(i, _)| *i != 1) {
        assert!(v.abs() < 2e-3 * d * 0.1, "joint {i}: {v}");
    }
}

#[test]
fn runs_are_deterministic_across_threads() {
    // The sweep's runs on one thread and on three: the same runs, sample for sample.
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool")
            .install(|| runs("cass_sc10_plant_variation"))
    };
    let (a, b) = (on(1), on(3));
    assert!(!a.is_empty());
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.spec, y.spec);
        assert_eq!(x.samples, y.samples);
        assert_eq!(x.outcome, y.outcome);
    }
}

/// Slot training (S53): with a slow sinusoidal reference on the hip, the split law moves
/// the body along it (E65: it holds the pose `r` exactly at rest, and follows a slow `r`
/// closely).
#[test]
fn slot_training_follows_the_moving_reference() {
    let run = sc09_with(|t| {
        let t = t.replace(
            "  push: { start: 0.5, duration: 0.1, force: 72, direction: anterior, at: com }\n",
            "  slot: { period: 8, amplitude: { hip_sagittal: 5 deg } }\n",
        );
        t.replace("  report: { return_time: true }\n", "")
    });
    let hip = exodyn_generated::cass5::joint::HIP_SAGITTAL;
    let amplitude = 5f64.to_radians();
    let mut worst = 0.0f64;
    let mut reached = 0.0f64;
    for s in run.samples.iter().filter(|s| s.t >= 2.0) {
        let r = amplitude * (2.0 * std::f64::consts::PI * s.t / 8.0).sin();
        worst = worst.max((s.q[hip] - r).abs());
        reached = reached.max(s.q[hip].abs());
    }
    assert!(!run.outcome.diverged, "{:?}", run.outcome);
    assert!(worst < 0.1 * amplitude, "tracking error {worst} rad");
    assert!(
        (reached / amplitude - 1.0).abs() < 0.1,
        "reached {reached} rad"
    );
}
