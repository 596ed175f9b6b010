//! Sanity checks of the traced algorithms against closed forms and identities, through
//! the interpreter. The thorough cross-checks against an independent numeric
//! implementation live in `tests/`.

use super::{Derivation, FunctionId};
use crate::description::{Joint, JointKind, Link, MassDistribution, Model, Pose, QuantityKind};
use crate::symbolic::{Bindings, EvalOptions, Id};

/// Two links hanging from y-axis joints: link 1 of length 0.4 along -z, COMs halfway.
pub(crate) fn pendulum() -> Model {
    let link = |name: &str, parent, z: f64, m: f64, lc: f64, dof| Link {
        name: name.into(),
        parent,
        joint: Joint {
            name: format!("{name}_joint"),
            kind: JointKind::Revolute,
            origin: Pose::from_translation([0.0, 0.0, z]),
            axis: [0.0, 1.0, 0.0],
            dof: Some(dof),
        },
        inertial: MassDistribution {
            mass: m,
            com: [0.0, 0.0, -lc],
            inertia: [[0.03, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.001]],
        },
    };
    Model {
        name: "pendulum".into(),
        source: "test".into(),
        source_text: String::new(),
        gravity: [0.0, 0.0, -9.81],
        links: vec![
            link("l1", None, 0.0, 2.0, 0.2, 0),
            link("l2", Some(0), -0.4, 1.5, 0.25, 1),
        ],
        frames: vec![],
        quantities: QuantityKind::ALL.to_vec(),
        jacobian_frames: vec!["l2".into()],
        linearisation_pose: vec![0.0, 0.0],
        symbolic: vec![],
        patient: None,
        lqr: None,
        hydro: None,
        sub_model_of: None,
    }
}

fn eval(
    d: &Derivation,
    id: FunctionId,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &[f64],
) -> Vec<f64> {
    let f = d
        .function(&id)
        .unwrap_or_else(|| panic!("no function {id}"));
    let roots: Vec<Id> = f.roots();
    let b = Bindings::new()
        .with_all(&d.q, q)
        .with_all(&d.qd, qd)
        .with_all(&d.qdd, qdd)
        .with_all(&d.tau, tau);
    d.graph
        .eval(
            &roots,
            &b,
            EvalOptions {
                require_finite: true,
            },
        )
        .unwrap()
}

#[test]
fn pendulum_matches_the_closed_form() {
    let d = Derivation::new(&pendulum()).unwrap();
    let (q, qd) = ([0.3, -0.8], [0.7, -1.1]);
    let (m1, m2, l1, c1, c2, i1, i2) = (2.0, 1.5, 0.4, 0.2, 0.25, 0.02, 0.02);
    // Angles about +y tilt the links from -z towards -x: a pendulum with θ = q.
    let (s1, s12, c2q) = (f64::sin(q[0]), f64::sin(q[0] + q[1]), f64::cos(q[1]));
    let g = eval(&d, FunctionId::Gravity, &q, &[0.0; 2], &[0.0; 2], &[0.0; 2]);
    let g1 = 9.81 * m2 * c2 * s12;
    let g0 = 9.81 * (m1 * c1 + m2 * l1) * s1 + g1;
    assert!(
        (g[0] - g0).abs() < 1e-12 && (g[1] - g1).abs() < 1e-12,
        "{g:?} vs {g0}, {g1}"
    );
    let m = eval(
        &d,
        FunctionId::MassMatrix,
        &q,
        &[0.0; 2],
        &[0.0; 2],
        &[0.0; 2],
    );
    let m11 = i2 + m2 * c2 * c2;
    let m01 = m11 + m2 * l1 * c2 * c2q;
    let m00 = i1 + m1 * c1 * c1 + m2 * l1 * l1 + 2.0 * m2 * l1 * c2 * c2q + m11;
    for (got, want) in m.iter().zip([m00, m01, m01, m11]) {
        assert!((got - want).abs() < 1e-12, "{m:?}");
    }
    // Spong's h = -m2 l1 lc2 sin(q1): C qd = [h (2 qd0 qd1 + qd1²), -h qd0²].
    let h = -m2 * l1 * c2 * f64::sin(q[1]);
    let c = eval(&d, FunctionId::Coriolis, &q, &qd, &[0.0; 2], &[0.0; 2]);
    let want = [
        h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
        -h * qd[0] * qd[0],
    ];
    assert!(
        (c[0] - want[0]).abs() < 1e-12 && (c[1] - want[1]).abs() < 1e-12,
        "{c:?} vs {want:?}"
    );
}

#[test]
fn identities_hold_at_a_state() {
    let d = Derivation::new(&pendulum()).unwrap();
    let (q, qd, qdd) = ([0.9, 0.4], [-0.3, 1.7], [0.5, -2.0]);
    let z = [0.0; 2];
    let m = eval(&d, FunctionId::MassMatrix, &q, &z, &z, &z);
    let c = eval(&d, FunctionId::Coriolis, &q, &qd, &z, &z);
    let cm = eval(&d, FunctionId::CoriolisMatrix, &q, &qd, &z, &z);
    let g = eval(&d, FunctionId::Gravity, &q, &z, &z, &z);
    let tau = eval(&d, FunctionId::InverseDynamics, &q, &qd, &qdd, &z);
    for i in 0..2 {
        let mq = m[2 * i] * qdd[0] + m[2 * i + 1] * qdd[1];
        assert!((tau[i] - (mq + c[i] + g[i])).abs() < 1e-12);
        let cq = cm[2 * i] * qd[0] + cm[2 * i + 1] * qd[1];
        assert!((cq - c[i]).abs() < 1e-12);
    }
    let back = eval(&d, FunctionId::ForwardDynamics, &q, &qd, &z, &tau);
    assert!(
        (back[0] - qdd[0]).abs() < 1e-10 && (back[1] - qdd[1]).abs() < 1e-10,
        "{back:?}"
    );
    let ke = eval(&d, FunctionId::KineticEnergy, &q, &qd, &z, &z)[0];
    let quad =
        0.5 * (qd[0] * (m[0] * qd[0] + m[1] * qd[1]) + qd[1] * (m[2] * qd[0] + m[3] * qd[1]));
    assert!((ke - quad).abs() < 1e-12, "{ke} vs {quad}");
    // Cass form reproduces C qd and G = -g.
    let cass = eval(&d, FunctionId::CassForm, &q, &qd, &z, &z);
    // A (4), B (2×1), C (2×2), G (2).
    let (b, cc, big_g) = (&cass[4..6], &cass[6..10], &cass[10..12]);
    for i in 0..2 {
        let v = b[i] * qd[0] * qd[1] + cc[2 * i] * qd[0] * qd[0] + cc[2 * i + 1] * qd[1] * qd[1];
        assert!((v - c[i]).abs() < 1e-12);
        assert!((big_g[i] + g[i]).abs() < 1e-12);
    }
}

/// An `n`-link chain: joints about `axes[i % len]`, links 0.3 m along z with offset COMs.
pub(crate) fn chain(n: usize, axes: &[[f64; 3]]) -> Model {
    let links = (0..n)
        .map(|i| Link {
            name: format!("link{i}"),
            parent: i.checked_sub(1),
            joint: Joint {
                name: format!("joint{i}"),
                kind: JointKind::Revolute,
                origin: Pose::from_translation([0.0, 0.0, if i == 0 { 0.0 } else { 0.3 }]),
                axis: axes[i % axes.len()],
                dof: Some(i),
            },
            inertial: MassDistribution {
                mass: 1.0 + 0.1 * i as f64,
                com: [0.01, 0.02, 0.15],
                inertia: [[0.01, 0.001, 0.0], [0.001, 0.012, 0.0], [0.0, 0.0, 0.005]],
            },
        })
        .collect();
    Model {
        name: format!("chain{n}"),
        source: "test".into(),
        source_text: String::new(),
        gravity: [0.0, 0.0, -9.81],
        links,
        frames: vec![],
        quantities: vec![QuantityKind::MassMatrix, QuantityKind::InverseDynamics],
        jacobian_frames: vec![],
        linearisation_pose: vec![0.0; n],
        symbolic: vec![],
        patient: None,
        lqr: None,
        hydro: None,
        sub_model_of: None,
    }
}

/// Operation counts of one function of a chain.
fn arithmetic(n: usize, axes: &[[f64; 3]], function: FunctionId) -> usize {
    let d = Derivation::new(&chain(n, axes)).unwrap();
    let f = d.function(&function).unwrap();
    let roots: Vec<Id> = f.roots();
    d.graph.op_counts(&roots).arithmetic()
}

/// The scaling targets of issue 3: RNEA linear (30 links at most 2.2 times 15 links),
/// at most 60 operations per joint of a planar chain, `M` quadratic.
#[test]
fn operation_counts_scale_as_the_algorithms() {
    let spatial = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let planar = [[0.0, 1.0, 0.0]];
    let (r15, r30) = (
        arithmetic(15, &spatial, FunctionId::InverseDynamics),
        arithmetic(30, &spatial, FunctionId::InverseDynamics),
    );
    assert!(r30 as f64 <= 2.2 * r15 as f64, "RNEA {r15} -> {r30}");
    let p30 = arithmetic(30, &planar, FunctionId::InverseDynamics);
    assert!(p30 <= 60 * 30, "planar RNEA {p30} for 30 joints");
    let (m15, m30) = (
        arithmetic(15, &spatial, FunctionId::MassMatrix),
        arithmetic(30, &spatial, FunctionId::MassMatrix),
    );
    let ratio = m30 as f64 / m15 as f64;
    assert!((3.0..=4.5).contains(&ratio), "M {m15} -> {m30}");
}

#[test]
fn broken_hand_built_models_are_errors_not_panics() {
    let mut m = pendulum();
    m.links[0].parent = Some(1);
    assert!(matches!(
        Derivation::new(&m),
        Err(super::DerivationError::InvalidModel(_))
    ));
    let invalid = |m: &Model| match Derivation::new(m) {
        Err(super::DerivationError::InvalidModel(message)) => message,
        other => panic!("expected an invalid-model error, got {other:?}"),
    };
    let mut m = pendulum();
    m.links[1].joint.dof = Some(7);
    assert!(invalid(&m).contains("coordinate 7 is out of 0..2"));
    let mut m = pendulum();
    m.links[1].inertial.mass = f64::NAN;
    assert!(invalid(&m).contains("numbers must be finite"));
    let mut m = pendulum();
    m.linearisation_pose.pop();
    assert!(matches!(
        crate::generate(&m, &Default::default()),
        Err(crate::GenerateError::Derivation(super::DerivationError::InvalidModel(message)))
            if message.contains("linearisation pose needs 2 values")
    ));
    // Too large for its node limit: a size error naming what was traced, not an abort.
    let m = chain(12, &[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    match Derivation::with_node_limit(&m, 5_000) {
        Err(super::DerivationError::TooLarge {
            dof: 12,
            limit: 5_000,
            estimated,
            ..
        }) => {
            assert!(estimated, "the estimate alone rules this one out");
        }
        other => panic!("expected a size error, got {other:?}"),
    }
    let small = super::estimated_nodes(&m);
    match Derivation::with_node_limit(&m, small) {
        Ok(d) => assert!(d.graph.len() <= small, "the estimate bounds the graph"),
        Err(e) => panic!("within its estimate: {e}"),
    }
}

/// SEEDS E2's check values for the sign-preserving drag integrals, oddness, and
/// agreement with the squared form where the flow keeps its sign.
#[test]
fn drag_integrals_keep_the_sign_of_the_flow() {
    use super::drag_integrals;
    let m = |a, b| drag_integrals(a, b, 0.4)[1];
    assert!((m(0.5, -2.0) - -3.2917e-4).abs() < 5e-8, "{}", m(0.5, -2.0));
    assert!(
        (m(-0.5, -2.0) - -8.8267e-2).abs() < 5e-6,
        "{}",
        m(-0.5, -2.0)
    );
    let published = |a: f64, b: f64, l: f64| {
        l * l * (a * a / 2.0 + 2.0 * l * a * b / 3.0 + l * l * b * b / 4.0)
    };
    assert!((published(0.5, -2.0, 0.4) - 2.9333e-3).abs() < 5e-8);
    for (a, b) in [
        (0.3, 1.1),
        (-0.7, 0.4),
        (1.5, -0.2),
        (0.0, 2.0),
        (-0.1, -0.05),
    ] {
        let [f, m1, n] = drag_integrals(a, b, 0.4);
        let [gf, gm, gn] = drag_integrals(-a, -b, 0.4);
        assert_eq!((f, m1, n), (-gf, -gm, -gn), "odd in (a, b)");
        if a * (a + 0.4 * b) >= 0.0 {
            let s = (a + (a + 0.4 * b)).signum();
            assert!(
                (m1 - s * published(a, b, 0.4)).abs() < 1e-15,
                "±P where u keeps its sign"
            );
        }
    }
    // Continuous through the crossing at an end of the line.
    let left = drag_integrals(0.8 + 1e-9, -2.0, 0.4);
    let right = drag_integrals(0.8 - 1e-9, -2.0, 0.4);
    for k in 0..3 {
        assert!((left[k] - right[k]).abs() < 1e-8, "{k}: {left:?} {right:?}");
    }
    assert_eq!(drag_integrals(0.0, 0.0, 0.4), [0.0; 3]);
}
