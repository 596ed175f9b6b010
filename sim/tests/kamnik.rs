//! The findings of Kamnik & Bajd (2007) asserted on the shipped standing-up scenarios
//! (SEEDS SC5–SC8), the sensors checked against the filter's own model, and the
//! hand-written kinematics against the generated plant.

use std::path::{Path, PathBuf};

use exodyn_codegen::description::{self, LoadedScenario, ScenarioKind, Standing, Support};
use exodyn_runtime::estimate::EkfModel;
use exodyn_runtime::{Kinematics, RigidBodyDynamics};
use exodyn_sim::standing::{self, StandingRun};

fn load(name: &str) -> LoadedScenario {
    let path: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../descriptions/scenarios")
        .join(format!("{name}.yaml"));
    description::load_scenario(&path).unwrap_or_else(|d| panic!("{name} does not load:\n{d}"))
}

fn standing_of(l: &LoadedScenario) -> &Standing {
    let ScenarioKind::Standing(st) = &l.scenario.kind else {
        panic!("not a standing scenario")
    };
    st
}

fn runs(l: &LoadedScenario) -> Vec<StandingRun> {
    exodyn_sim::simulate_standing(l)
        .unwrap_or_else(|e| panic!("{e}"))
        .0
}

fn run<'a>(runs: &'a [StandingRun], label: &str) -> &'a StandingRun {
    runs.iter()
        .find(|r| r.label == label)
        .unwrap_or_else(|| panic!("no run {label}"))
}

/// SC5: standing up on the arms alone, the trunk tracked closely.
#[test]
fn sc5_she_stands_up_on_her_arms_alone() {
    let l = load("kamnik_sc05_unsupported");
    let r = runs(&l);
    let f = &run(&r, "unsupported").findings;
    assert!(f.stood, "{f:?}");
    assert!(
        f.max_position_error < 0.04 && f.max_angle_error < 4f64.to_radians(),
        "{f:?}"
    );
    // Nothing else holds her once she has left the seat.
    assert!(
        (f.arm_share - 1.0).abs() < 1e-12 && f.mean_robot_vertical == 0.0,
        "{f:?}"
    );
    // The arms carry most of her weight (the whole model, 73.06 kg: the ankle pin and
    // her crouched legs take the rest) while rising.
    let weight = 73.06 * 9.81;
    assert!(
        f.mean_arm_vertical > 0.6 * weight && f.peak_arm_force < weight,
        "{f:?}"
    );
}

/// SC6: the position-controlled seat loads up as the rise starts, PDRAMA holds the
/// seated load; the arms work harder at the initiation with PDRAMA; the support is
/// mainly vertical; both complete the rise.
#[test]
fn sc6_pdrama_has_no_initial_interaction_rise_and_more_arm_activity() {
    let l = load("kamnik_sc06_pdrama_vs_position");
    let r = runs(&l);
    let (pos, pd) = (
        &run(&r, "position").findings,
        &run(&r, "pdrama_s1.00").findings,
    );
    assert!(pos.stood && pd.stood, "{pos:?}\n{pd:?}");
    let rise = |f: &standing::Findings| f.initial_peak - f.seated_robot_force;
    assert!(
        rise(pos) > 40.0 && rise(pd) < 0.25 * rise(pos),
        "{pos:?}\n{pd:?}"
    );
    assert!(
        pd.initial_arm_peak > 1.2 * pos.initial_arm_peak,
        "{pos:?}\n{pd:?}"
    );
    for f in [pos, pd] {
        assert!(
            f.mean_robot_vertical > 4.0 * f.mean_robot_horizontal,
            "{f:?}"
        );
    }
}

/// SC7: the arms' share of the support grows with the scaling factor, the robot's falls.
#[test]
fn sc7_support_moves_from_robot_to_arms_as_the_factor_grows() {
    let l = load("kamnik_sc07_arm_scaling");
    let r = runs(&l);
    let f: Vec<&standing::Findings> = ["pdrama_s0.50", "pdrama_s1.00", "pdrama_s1.50"]
        .iter()
        .map(|n| &run(&r, n).findings)
        .collect();
    for w in f.windows(2) {
        assert!(w[1].arm_share > w[0].arm_share + 0.1, "{w:?}");
        assert!(w[1].mean_robot_vertical < w[0].mean_robot_vertical, "{w:?}");
    }
    assert!(f.iter().all(|x| x.stood), "{f:?}");
    // Below 1 the robot takes over nearly all; above 1 it hands everything back.
    assert!(f[0].arm_share < 0.1 && f[2].arm_share > 0.9, "{f:?}");
}

/// SC8: the filter recovers the seat's known, changing force (the seat's force is only
/// observed, never fed back).
#[test]
fn sc8_the_filter_recovers_a_known_support_force() {
    let l = load("kamnik_sc08_ekf");
    let r = runs(&l);
    let pos = run(&r, "position");
    let swing = pos
        .samples
        .iter()
        .map(|s| s.robot_force[1])
        .fold(f64::NEG_INFINITY, f64::max)
        - pos
            .samples
            .iter()
            .filter(|s| s.t > 0.5)
            .map(|s| s.robot_force[1])
            .fold(f64::INFINITY, f64::min);
    assert!(swing > 100.0, "the seat's force hardly changes: {swing}");
    assert!(pos.findings.estimate_rms_error < 10.0, "{:?}", pos.findings);
    assert_eq!(pos.findings.refused, 0);
}

/// The standing plant, as the simulator prepares it.
fn standing_plant(l: &LoadedScenario) -> exodyn_sim::plant::JitPlant<3> {
    exodyn_sim::plant::compile(&l.loaded.model)
        .unwrap_or_else(|e| panic!("{e}"))
        .plant::<3>()
        .expect("three degrees of freedom")
}

/// The sensors the simulator synthesises are the paper's measurement model at the true
/// state: `h(x, u) = z` to rounding, at random states and loads. The hip forces come from
/// the same balance as rows 4–7 of `h`, so the independent part is the moment rows 8–9
/// (the signs of every lever arm and moment) and the accelerometer rows.
#[test]
fn the_sensors_are_the_filters_measurement_model_at_the_true_state() {
    let l = load("kamnik_sc08_ekf");
    let st = standing_of(&l);
    let body = standing::body::Body::new(&l.loaded.model, st.passive).expect("planar body");
    let path = st.filter.as_ref().expect("SC8 has a filter");
    let system = description::load_system(path).unwrap_or_else(|d| panic!("{d}"));
    let filter = exodyn_sim::plant::JitSystem::<7, 9, 6>::new(&system).expect("compiled");
    let plant = standing_plant(&l);
    let mut g = standing::Gaussian::new(7);
    for _ in 0..50 {
        let q = [
            0.2 * g.normal(),
            -0.8 + 0.5 * g.normal(),
            0.8 + 0.5 * g.normal(),
        ];
        let qd = [g.normal(), g.normal(), g.normal()];
        let loads = standing::Loads {
            shoulder: [100.0 * g.normal(), 300.0 + 100.0 * g.normal()],
            shoulder_moment: 20.0 * g.normal(),
            robot: [50.0 * g.normal(), 300.0 + 100.0 * g.normal()],
        };
        let (tau, passive) = standing::generalised_forces(&body, &q, &qd, &loads);
        let qdd = plant.forward_dynamics(&q, &qd, &tau).expect("finite");
        let s = standing::sense(&body, &q, &qd, &qdd, &loads, passive[2]);
        let h = filter.h(&s.truth, &standing::inputs(&s.z));
        for (i, (hi, zi)) in h.iter().zip(&s.z).enumerate() {
            assert!(
                (hi - zi).abs() < 1e-9 * (1.0 + zi.abs()),
                "row {i}: h {hi} z {zi}"
            );
        }
    }
}

/// The hand-written planar kinematics agree with the generated plant's poses and
/// Jacobians (the shoulders frame and the HAT's origin, the hip).
#[test]
fn hand_kinematics_match_the_generated_plant() {
    let l = load("kamnik_sc05_unsupported");
    let st = standing_of(&l);
    let body = standing::body::Body::new(&l.loaded.model, st.passive).expect("planar body");
    let plant = standing_plant(&l);
    let mut g = standing::Gaussian::new(3);
    for _ in 0..20 {
        let q = [g.normal(), g.normal(), g.normal()];
        for (frame, local) in [("shoulders", body.shoulders), ("hat", (0.0, 0.0))] {
            let i = plant.frame_index(frame).expect("frame");
            let pose = plant.frame_pose(i, &q).expect("pose");
            let p = body.point(2, local, &q, &[0.0; 3], &[0.0; 3]).p;
            assert!((pose[0][3] - p.0).abs() < 1e-12 && (pose[2][3] - p.1).abs() < 1e-12);
            let j = plant
                .frame_jacobian(plant.jacobian_index(frame).expect("jacobian"), &q)
                .expect("J");
            let mine = body.jacobian(2, local, &q);
            for c in 0..3 {
                assert!(
                    (j[3][c] - mine[0][c]).abs() < 1e-12 && (j[5][c] - mine[1][c]).abs() < 1e-12
                );
            }
        }
    }
}

/// S34's force rows applied in the loop (SC8's PDRAMA run): the applied force is the
/// running sum of the estimation errors, so it wanders; and with the arm loads scaled
/// by 0.5 the loop is a 2 kHz integrator of the arm force that the arms' PD cannot
/// hold — why SC6 and SC7 run the random-walk rows.
#[test]
fn s34_force_rows_make_the_closed_loop_an_integrator() {
    let l = load("kamnik_sc08_ekf");
    let r = runs(&l);
    let pd = run(&r, "pdrama_s1.00");
    let seated = pd.findings.seated_robot_force;
    let wander = pd
        .samples
        .iter()
        .filter(|s| s.t > 1.0)
        .map(|s| (s.robot_force[0].hypot(s.robot_force[1]) - seated).abs())
        .fold(0.0, f64::max);
    assert!(
        wander > 50.0,
        "the applied force stays within {wander} N of the seated load"
    );
    let mut scaled = load("kamnik_sc08_ekf");
    let ScenarioKind::Standing(st) = &mut scaled.scenario.kind else {
        unreachable!()
    };
    st.support = vec![Support::Pdrama];
    st.scaling = vec![0.5];
    let r = runs(&scaled);
    let run = &r[0];
    // The support integrates the arm force every period: it soon exceeds twice her
    // weight and the trunk is thrown off its reference.
    let weight = 73.06 * 9.81;
    let peak = run
        .samples
        .iter()
        .map(|s| s.robot_force[1])
        .fold(0.0, f64::max);
    assert!(peak > 2.0 * weight, "peak support {peak} N");
    assert!(run.findings.max_position_error > 0.1, "{:?}", run.findings);
}
