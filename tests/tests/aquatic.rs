//! The aquatic-therapy runtime (Kong et al. 2010) on the generated sub-models of
//! `kong7.yaml`: legs assembled from swing and stance sub-models, the pelvis the stance
//! chain places against the full model's kinematics, blending, the knee's extension
//! assist in stance, faults and run-time settings, f32 against f64.

mod common;

use common::reference::Reference;
use exodyn_codegen::description;
use exodyn_generated::kong7;
use exodyn_runtime::aquatic::{
    AquaticEmulator, AquaticFault, AquaticInput, AquaticSettings, Leg, LegError, LegModels,
    LegSensors, Pelvis, PelvisSource, Side,
};
use exodyn_runtime::{DragMode, Hydrodynamics, Real};

type LeftLeg<T> = Leg<kong7::swing_left::Model<T>, kong7::stance_left::Model<T>, 6, 3>;
type RightLeg<T> = Leg<kong7::swing_right::Model<T>, kong7::stance_right::Model<T>, 6, 3>;

fn legs<T: Real>() -> (LeftLeg<T>, RightLeg<T>) {
    (
        Leg::new(
            kong7::swing_left::Model::new(),
            kong7::stance_left::Model::new(),
            "hat",
        )
        .unwrap(),
        Leg::new(
            kong7::swing_right::Model::new(),
            kong7::stance_right::Model::new(),
            "hat",
        )
        .unwrap(),
    )
}

/// The patient's weight (N), from the generated full model.
fn weight() -> f64 {
    kong7::total_mass::<f64>() * 9.81
}

fn emulator<T: Real>() -> AquaticEmulator<LeftLeg<T>, RightLeg<T>> {
    let (l, r) = legs::<T>();
    AquaticEmulator::new(l, r, AquaticSettings::for_body_weight(T::lit(weight())))
}

fn leg(angle: [f64; 3], rate: [f64; 3], contact: f64) -> LegSensors<f64> {
    LegSensors {
        angle,
        rate,
        contact,
    }
}

#[test]
fn legs_assemble_from_their_sub_models_and_refuse_mismatches() {
    assert!(legs::<f64>()
        .0
        .stance(&[0.0; 3], &[0.0; 3], 1.0, DragMode::Exact)
        .buoyancy
        .iter()
        .all(|v| *v == 0.0));
    // A stance model as the swing one, the other side's stance, a missing frame.
    let e = Leg::<_, _, 3, 3>::new(
        kong7::stance_left::Model::<f64>::new(),
        kong7::stance_left::Model::new(),
        "hat",
    );
    assert_eq!(e.unwrap_err(), LegError::SwingBase);
    let e = Leg::<_, _, 6, 3>::new(
        kong7::swing_left::Model::<f64>::new(),
        kong7::stance_right::Model::new(),
        "hat",
    );
    assert_eq!(e.unwrap_err(), LegError::JointsDiffer);
    let e = Leg::<_, _, 6, 3>::new(
        kong7::swing_left::Model::<f64>::new(),
        kong7::stance_left::Model::new(),
        "pelvis",
    );
    assert_eq!(e.unwrap_err(), LegError::PelvisFrame);
    assert!(LegError::SwingBase.to_string().contains("planar"));
}

#[test]
fn the_stance_chain_places_the_pelvis_as_the_full_model_does() {
    let path = std::path::Path::new("../descriptions/models/kong7.yaml");
    let full = description::load(path, None).unwrap().model;
    let r = Reference { model: &full };
    let (left, _) = legs::<f64>();
    let (foot, hat) = (
        full.link_index("foot_left").unwrap(),
        full.link_index("hat").unwrap(),
    );
    for (k, angle) in [[0.3, 0.5, 0.2], [-0.2, 0.1, -0.3], [1.4, 1.5, 0.1]]
        .into_iter()
        .enumerate()
    {
        let mut q = vec![0.0; full.dof()];
        q[..3].copy_from_slice(&angle);
        let poses = r.world_from_links(&q);
        // The HAT's orientation relative to the foot; its pitch about −y (BASE_AXES).
        let rel = common::reference::mat_mul(
            &common::reference::transpose(&poses[foot].rot),
            &poses[hat].rot,
        );
        let expected = (-rel[0][2]).atan2(rel[0][0]);
        let rate = [0.4, -0.7, 0.9];
        let p = left.pelvis(&angle, &rate);
        assert!(
            (p.pitch - expected).abs() < 1e-12,
            "case {k}: {} vs {expected}",
            p.pitch
        );
        // Rates by central differences of the placed pelvis.
        let h = 1e-6;
        let shifted =
            |s: f64| left.pelvis(&core::array::from_fn(|j| angle[j] + s * rate[j]), &rate);
        let (a, b) = (shifted(h), shifted(-h));
        let fd = |x: f64, y: f64| (x - y) / (2.0 * h);
        assert!((p.pitch_rate - fd(a.pitch, b.pitch)).abs() < 1e-6);
        for i in 0..2 {
            assert!((p.velocity[i] - fd(a.position[i], b.position[i])).abs() < 1e-6);
        }
    }
    // Upright stance: the pelvis at its zero pose, still.
    assert_eq!(left.pelvis(&[0.0; 3], &[0.0; 3]), Pelvis::default());
}

#[test]
fn blending_follows_the_contacts_and_the_stance_knee_is_assisted_in_extension() {
    let w = weight();
    let mut e = emulator::<f64>();
    let crouch = [0.35, 0.6, 0.25]; // hip, knee flexed, ankle dorsiflexed: a half squat
                                    // Standing on both feet: both legs in stance, the knee torque extends (negative).
    let out = e.step(&AquaticInput {
        left: leg(crouch, [0.0; 3], 0.5 * w),
        right: leg(crouch, [0.0; 3], 0.5 * w),
    });
    assert!(out.fault.is_none());
    assert!(out.left.phase.stance > 0.99);
    // T_a = J F (eqs. 19–22), T_sat = 0.
    let blend = |o: &exodyn_runtime::aquatic::LegOutput<f64>, j: usize| {
        o.phase.stance * o.stance.total()[j] + o.phase.swing * o.swing.total()[j]
    };
    for j in 0..3 {
        assert!((out.left.torque[j] - blend(&out.left, j)).abs() < 1e-12);
        assert!(
            (out.left.torque[j] - out.left.stance.total()[j]).abs()
                < 0.02 * out.left.stance.total()[j].abs() + 0.05
        );
    }
    assert!(
        out.left.torque[1] < -5.0,
        "extension assist {:?}",
        out.left.torque
    );
    // The buoyant knee torque is larger in stance (carrying the HAT) than in swing.
    assert!(out.left.stance.buoyancy[1].abs() > 3.0 * out.left.swing.buoyancy[1].abs());
    // Seated: the feet carry little, the torque is the sitting torque, zero.
    let seated = [1.5, 1.5, 0.1];
    let out = e.step(&AquaticInput {
        left: leg(seated, [0.0; 3], 0.1 * w),
        right: leg(seated, [0.0; 3], 0.1 * w),
    });
    assert!(out.phases.sitting > 0.99);
    assert!(
        out.left.torque.iter().all(|t| t.abs() < 0.05),
        "{:?}",
        out.left.torque
    );
    // Right foot off the ground: the right leg swings.
    let out = e.step(&AquaticInput {
        left: leg(crouch, [0.0; 3], w),
        right: leg(crouch, [0.0; 3], 0.0),
    });
    assert!(out.right.phase.swing > 0.99 && out.left.phase.stance > 0.99);
    for j in 0..3 {
        assert!((out.right.torque[j] - blend(&out.right, j)).abs() < 1e-12);
    }
}

#[test]
fn the_swing_leg_hangs_from_the_pelvis_it_is_given() {
    let (left, _) = legs::<f64>();
    let m = kong7::swing_left::Model::<f64>::new();
    let (angle, rate) = ([0.4, 0.8, -0.1], [1.0, -2.0, 0.5]);
    let pelvis = Pelvis {
        position: [0.1, -0.05],
        pitch: 0.2,
        velocity: [0.3, -0.1],
        pitch_rate: 0.4,
    };
    let t = left.swing(&angle, &rate, &pelvis, 0.7, DragMode::Exact);
    let q = [0.1, -0.05, 0.2, 0.4, 0.8, -0.1];
    let qd = [0.3, -0.1, 0.4, 1.0, -2.0, 0.5];
    let (b, d) = (m.buoyancy(&q, 0.7), m.drag(&q, &qd, DragMode::Exact));
    assert_eq!(t.buoyancy, [b[3], b[4], b[5]]);
    assert_eq!(t.drag, [d[3], d[4], d[5]]);
    // `base_pitch` turns about −y as hip flexion does: the thigh's absolute angle is
    // their sum, so a pelvis pitched by 0.1 with the hip 0.1 less buoys the leg alike.
    let a = left.swing(
        &[0.5, 0.8, -0.1],
        &[0.0; 3],
        &Pelvis::default(),
        1.0,
        DragMode::Exact,
    );
    let b = left.swing(
        &[0.4, 0.8, -0.1],
        &[0.0; 3],
        &Pelvis {
            pitch: 0.1,
            ..Pelvis::default()
        },
        1.0,
        DragMode::Exact,
    );
    for j in 0..3 {
        assert!((a.buoyancy[j] - b.buoyancy[j]).abs() < 1e-12, "{a:?} {b:?}");
    }
    assert!(a.buoyancy[0].abs() > 1.0);
}

#[test]
fn faults_give_zero_commands_and_settings_change_at_run_time() {
    let w = weight();
    let mut e = emulator::<f64>();
    let good = AquaticInput {
        left: leg([0.3, 0.5, 0.2], [0.5, -0.5, 0.1], 0.5 * w),
        right: leg([0.3, 0.5, 0.2], [0.5, -0.5, 0.1], 0.5 * w),
    };
    let mut bad = good;
    bad.left.rate[1] = f64::NAN;
    let out = e.step(&bad);
    assert_eq!(out.fault, Some(AquaticFault::NonFiniteInput));
    assert!(out
        .left
        .command
        .iter()
        .chain(&out.right.command)
        .all(|u| *u == 0.0));
    let mut bad = good;
    bad.right.angle[0] = 3.0;
    assert_eq!(
        e.step(&bad).fault,
        Some(AquaticFault::AngleOutOfRange {
            side: Side::Right,
            joint: 0
        })
    );
    let mut bad = good;
    bad.left.rate[2] = 100.0;
    assert_eq!(
        e.step(&bad).fault,
        Some(AquaticFault::RateOutOfRange {
            side: Side::Left,
            joint: 2
        })
    );
    let mut bad = good;
    bad.right.contact = 1e6;
    assert_eq!(
        e.step(&bad).fault,
        Some(AquaticFault::ContactOutOfRange { side: Side::Right })
    );
    // Back to valid input: commands again.
    let out = e.step(&good);
    assert!(out.fault.is_none() && out.left.command[1] != 0.0);
    // Immersion: clamped, and buoyancy scales with it.
    let b3 = out.left.stance.buoyancy[1];
    e.set_immersion(0.6);
    let b6 = e.step(&good).left.stance.buoyancy[1];
    assert!((b6 / b3 - 2.0).abs() < 1e-12);
    e.set_immersion(7.0);
    assert_eq!(e.settings().immersion, 1.0);
    e.set_immersion(f64::NAN);
    assert_eq!(e.settings().immersion, 1.0);
    // Drag mode: the published form differs.
    let exact = e.step(&good).left.stance.drag;
    e.set_drag_mode(DragMode::Published);
    assert_ne!(e.step(&good).left.stance.drag, exact);
    // Saturation: a tiny command limit clips and says so.
    e.settings_mut().command_limit = [0.5; 3];
    let out = e.step(&good);
    assert!(out.saturated && out.left.command.iter().all(|u| u.abs() <= 0.5));
    // Settings that cannot work are a fault, not a silent pass-through.
    e.settings_mut().command_limit = [f64::NAN, 1.0, 1.0];
    assert_eq!(e.step(&good).fault, Some(AquaticFault::InvalidSettings));
    e.settings_mut().command_limit = [-5.0, 1.0, 1.0];
    assert_eq!(e.step(&good).fault, Some(AquaticFault::InvalidSettings));
    e.settings_mut().command_limit = [0.5; 3];
    e.settings_mut().period = 0.0;
    assert_eq!(e.step(&good).fault, Some(AquaticFault::InvalidSettings));
    e.settings_mut().period = 1e-3;
    // The pelvis source: upright leaves the pelvis at rest.
    e.settings_mut().pelvis = PelvisSource::Upright;
    assert_eq!(e.step(&good).pelvis, Pelvis::default());
}

#[test]
fn f32_ticks_track_f64() {
    let w = weight();
    let (mut e64, mut e32) = (emulator::<f64>(), emulator::<f32>());
    let mut worst = 0.0f64;
    for k in 0..2000 {
        let t = k as f64 * 1e-3;
        let s = |phase: f64| {
            let a = [
                0.3 + 0.3 * (3.0 * t + phase).sin(),
                0.6 + 0.5 * (3.0 * t + phase).cos(),
                0.1 * (6.0 * t).sin(),
            ];
            let r = [
                0.9 * (3.0 * t + phase).cos(),
                -1.5 * (3.0 * t + phase).sin(),
                0.6 * (6.0 * t).cos(),
            ];
            (a, r, w * (0.5 + 0.5 * (2.0 * t + phase).sin()))
        };
        let (al, rl, cl) = s(0.0);
        let (ar, rr, cr) = s(std::f64::consts::PI);
        let i64 = AquaticInput {
            left: leg(al, rl, cl),
            right: leg(ar, rr, cr),
        };
        let f = |v: [f64; 3]| v.map(|x| x as f32);
        let i32 = AquaticInput {
            left: LegSensors {
                angle: f(al),
                rate: f(rl),
                contact: cl as f32,
            },
            right: LegSensors {
                angle: f(ar),
                rate: f(rr),
                contact: cr as f32,
            },
        };
        let (o64, o32) = (e64.step(&i64), e32.step(&i32));
        for (a, b) in o64
            .left
            .command
            .iter()
            .chain(&o64.right.command)
            .zip(o32.left.command.iter().chain(&o32.right.command))
        {
            worst = worst.max((a - *b as f64).abs() / (1.0 + a.abs()));
        }
    }
    assert!(worst < 1e-3, "f32 departs from f64 by {worst}");
}
