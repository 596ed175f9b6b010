//! LQR synthesis against an independent second method: the design model built from the
//! independent numeric dynamics (CRBA, and central differences of its RNEA gravity), and
//! the Riccati equation solved by integrating the Riccati differential equation
//! `−Ṗ = AᵀP + PA − P S P + Q` from `P = 0` to its steady state with RK4 (Kalman 1960:
//! the limit is the stabilising solution for stabilisable, detectable data) — nothing
//! shared with the sign-function and Newton–Kleinman solver of `exodyn_codegen::control`.
//!
//! (Newton–Kleinman iteration from a PD gain, tried first as the second method, stalls
//! at a relative residual of 1e-7 on the thesis's weights: its Lyapunov equations are as
//! ill-conditioned as `P`, condition 5e10. The fixed-point iteration of the ODE does not
//! accumulate that error and reaches 1e-11.)

mod common;

use common::models::random_model;
use common::reference::Reference;
use exodyn_codegen::control::{self, CareError, LqrError};
use exodyn_codegen::description::{self, LqrSpec, Model};
use nalgebra::DMatrix;

fn load(path: &str) -> Model {
    description::load(std::path::Path::new(&format!("../{path}")), None)
        .unwrap_or_else(|e| panic!("{e}"))
        .model
}

fn diagonal(v: &[f64]) -> Vec<Vec<f64>> {
    (0..v.len())
        .map(|i| {
            (0..v.len())
                .map(|j| if i == j { v[i] } else { 0.0 })
                .collect()
        })
        .collect()
}

/// `A`, `B` of the design model from the reference: `M(q*)` by its CRBA, `∂g/∂q` by
/// central differences of its gravity (step 1e-6 rad: truncation ~1e-12, rounding
/// ~1e-10 relative).
fn reference_design_model(model: &Model, pose: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = model.dof();
    let r = Reference { model };
    let m = r.mass_matrix(pose);
    let h = 1e-6;
    let mut dg = DMatrix::zeros(n, n);
    for j in 0..n {
        let (mut up, mut down) = (pose.to_vec(), pose.to_vec());
        up[j] += h;
        down[j] -= h;
        let col = (r.gravity(&up) - r.gravity(&down)) / (2.0 * h);
        dg.set_column(j, &col);
    }
    let m_inv = m.clone().try_inverse().unwrap();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-(&m_inv * &dg)));
    let mut b = DMatrix::zeros(2 * n, n);
    b.view_mut((n, 0), (n, n)).copy_from(&m_inv);
    (a, b)
}

/// The Riccati solution by Newton–Kleinman iteration (Kleinman 1968) from `u = −K₀ x`,
/// `K₀` placing the linearised joints at `ω²` (`ζ = 1`) through `M(q*)`:
/// `τ = −(∂g/∂q + ω² M) δq − 2 ω M qd`; each step a Lyapunov equation of the closed loop
/// solved by its Kronecker form with iterative refinement.
fn kleinman(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> DMatrix<f64> {
    let n = b.ncols();
    let m = b.view((n, 0), (n, n)).into_owned().try_inverse().unwrap();
    let dg = -(&m * a.view((n, 0), (n, n)));
    let omega = 20.0;
    let mut k = DMatrix::zeros(n, 2 * n);
    k.view_mut((0, 0), (n, n))
        .copy_from(&(&dg + &m * (omega * omega)));
    k.view_mut((0, n), (n, n)).copy_from(&(&m * (2.0 * omega)));
    let r_inv = r.clone().try_inverse().unwrap();
    let s = 2 * n;
    let mut p = DMatrix::zeros(s, s);
    for _ in 0..40 {
        let ac = a - b * &k;
        let c = -(q + k.transpose() * r * &k);
        // (I ⊗ Acᵀ + Acᵀ ⊗ I) vec P = vec C, column-major: row (i, j) of vec P is
        // (Acᵀ P)_ij + (P Ac)_ij = Σ_l Ac_li P_lj + Σ_l P_il Ac_lj.
        let mut big = DMatrix::zeros(s * s, s * s);
        for i in 0..s {
            for j in 0..s {
                for l in 0..s {
                    big[(j * s + i, j * s + l)] += ac[(l, i)];
                    big[(j * s + i, l * s + i)] += ac[(l, j)];
                }
            }
        }
        let lu = big.clone().full_piv_lu();
        let rhs = nalgebra::DVector::from_column_slice(c.as_slice());
        let mut x = lu.solve(&rhs).expect("Lyapunov equation of a stable loop");
        for _ in 0..2 {
            let residual = &rhs - &big * &x;
            x += lu.solve(&residual).expect("same operator");
        }
        let next = DMatrix::from_column_slice(s, s, x.as_slice());
        let next = (&next + next.transpose()) * 0.5;
        let change = (&next - &p).norm() / next.norm();
        p = next;
        k = &r_inv * b.transpose() * &p;
        if change < 1e-13 {
            break;
        }
    }
    p
}

fn relative(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

/// The second method a case is checked against.
#[derive(Clone, Copy, Debug)]
enum Second {
    /// The Riccati ODE to steady state (well suited to badly conditioned `P`).
    RiccatiOde,
    /// Newton–Kleinman iteration (quadratic once close, limited by its Lyapunov solves).
    Kleinman,
}

fn check(model: &Model, spec: &LqrSpec, second: Second, tol: f64) {
    let design = control::design(model, spec).unwrap_or_else(|e| panic!("{}: {e}", model.name));
    assert!(
        design.care.residual < 1e-9,
        "{}: residual {}",
        model.name,
        design.care.residual
    );
    let (a, b) = reference_design_model(model, &spec.pose);
    assert!(
        relative(&design.a, &a) < 1e-8,
        "{}: A differs by {}",
        model.name,
        relative(&design.a, &a)
    );
    assert!(relative(&design.b, &b) < 1e-12, "{}: B", model.name);
    let q = DMatrix::from_fn(a.nrows(), a.nrows(), |i, j| spec.q[i][j]);
    let r = DMatrix::from_fn(b.ncols(), b.ncols(), |i, j| spec.r[i][j]);
    let r_inv = r.clone().try_inverse().unwrap();
    let s = &b * &r_inv * b.transpose();
    let p = match second {
        Second::RiccatiOde => riccati_ode(&a, &s, &q, 2e-3, 6_000),
        Second::Kleinman => kleinman(&a, &b, &q, &r),
    };
    let k = r_inv * b.transpose() * &p;
    let gap = relative(&design.care.k, &k);
    assert!(
        gap < tol,
        "{}: K differs from {second:?}'s by {gap:e}",
        model.name
    );
    // Both solve the independent design model's equation.
    assert!(control::care::residual(&a, &s, &q, &design.care.p) < 1e-9);
    let closed = (&a - &b * &k).complex_eigenvalues();
    assert!(closed.iter().all(|e| e.re < 0.0));
}

/// The thesis's weights on the Cass models (E39: rates unweighted, P condition ~1e10).
#[test]
fn cass_models_match_a_second_method() {
    for path in [
        "descriptions/reference/cass5_fixed.yaml",
        "descriptions/models/cass5.yaml",
    ] {
        let model = load(path);
        let spec = model
            .lqr
            .clone()
            .expect("the Cass models carry the thesis's weights");
        assert_eq!(
            spec.q,
            diagonal(&[1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        );
        assert_eq!(spec.r, diagonal(&[5.0, 5.0, 0.35, 5.3, 5.3]));
        check(&model, &spec, Second::RiccatiOde, 1e-8);
    }
    // cass12 (24 states): both second methods are too slow or too inexact there in a debug
    // build, so its design is checked for solving the independent design model's equation.
    let model = load("descriptions/reference/cass12_fixed.yaml");
    let n = model.dof();
    let q: Vec<f64> = (0..2 * n).map(|i| if i < n { 1.0 } else { 0.0 }).collect();
    let spec = LqrSpec {
        joints: vec![],
        q: diagonal(&q),
        r: diagonal(&vec![2.0; n]),
        pose: vec![0.0; n],
    };
    let design = control::design(&model, &spec).unwrap();
    let (a, b) = reference_design_model(&model, &spec.pose);
    let s = &b * DMatrix::from_diagonal_element(n, n, 0.5) * b.transpose();
    let qm = DMatrix::from_fn(2 * n, 2 * n, |i, j| spec.q[i][j]);
    assert!(control::care::residual(&a, &s, &qm, &design.care.p) < 1e-9);
    assert!((&a - &b * &design.care.k)
        .complex_eigenvalues()
        .iter()
        .all(|e| e.re < 0.0));
}

/// Random trees (branches, prismatic joints, tilted gravity) at random poses, with full
/// random weights.
#[test]
fn random_models_match_newton_kleinman() {
    for seed in 0..6 {
        let model = random_model(seed);
        let n = model.dof();
        let mut rng = exodyn_tests::Rng::new(900 + seed);
        let pose: Vec<f64> = (0..n).map(|_| rng.uniform(-0.3, 0.3)).collect();
        let g = DMatrix::from_fn(2 * n, 2 * n, |_, _| rng.uniform(-1.0, 1.0));
        let q = &g * g.transpose() + DMatrix::identity(2 * n, 2 * n) * 0.1;
        let h = DMatrix::from_fn(n, n, |_, _| rng.uniform(-1.0, 1.0));
        let r = &h * h.transpose() + DMatrix::identity(n, n);
        let rows = |m: &DMatrix<f64>| -> Vec<Vec<f64>> {
            (0..m.nrows())
                .map(|i| m.row(i).iter().copied().collect())
                .collect()
        };
        let spec = LqrSpec {
            joints: vec![],
            q: rows(&q),
            r: rows(&r),
            pose,
        };
        check(&model, &spec, Second::Kleinman, 1e-8);
    }
}

/// The generated constants are the design's, bit for bit, and so are `exodyn lqr`'s JSON
/// (the command prints `exodyn_cli::commands::lqr::json`).
#[test]
fn generated_gains_are_the_designed_ones() {
    use exodyn_generated::cass5_fixed::lqr;
    let model = load("descriptions/reference/cass5_fixed.yaml");
    let design = control::design(&model, model.lqr.as_ref().unwrap()).unwrap();
    for i in 0..5 {
        for j in 0..10 {
            assert_eq!(lqr::K[i][j], design.care.k[(i, j)], "K[{i}][{j}]");
        }
        for j in 0..5 {
            assert_eq!(lqr::SPLIT_STIFFNESS[i][j], design.split_stiffness()[(i, j)]);
            assert_eq!(
                lqr::GRAVITY_STIFFNESS[i][j],
                design.gravity_stiffness[(i, j)]
            );
        }
    }
    const { assert!(lqr::RICCATI_RESIDUAL < 1e-9) };
    assert_eq!(lqr::JOINTS, exodyn_generated::cass5_fixed::JOINT_NAMES);
    let json: serde_json::Value =
        serde_json::from_str(&exodyn_cli::commands::lqr::json(&design)).unwrap();
    for i in 0..5 {
        for j in 0..10 {
            assert_eq!(json["K"][i][j].as_f64(), Some(lqr::K[i][j]));
        }
    }
    assert_eq!(
        json["closed_loop_eigenvalues"]["re"]
            .as_array()
            .unwrap()
            .len(),
        10
    );
    assert!(json["riccati_residual_relative"].as_f64().unwrap() < 1e-9);
}

/// The thesis's weights are small beside the gravity stiffness: the design sits at the
/// expensive-control limit, where LQR moves each unstable open-loop eigenvalue to its
/// mirror image and leaves the stable ones. The closed loop's speed is then the body's
/// own (`√(stiffness / inertia)`), not the weights' — the README's reading of SC9's
/// return time.
#[test]
fn thesis_weights_mirror_the_unstable_modes() {
    for path in [
        "descriptions/models/cass5.yaml",
        "descriptions/reference/cass5_fixed.yaml",
    ] {
        let model = load(path);
        let design = control::design(&model, model.lqr.as_ref().unwrap()).unwrap();
        let mut open: Vec<f64> = design.open_loop().iter().map(|e| e.re.abs()).collect();
        let mut closed: Vec<f64> = design.care.closed_loop.iter().map(|e| e.re.abs()).collect();
        open.sort_by(f64::total_cmp);
        closed.sort_by(f64::total_cmp);
        assert!(
            design.open_loop().iter().all(|e| e.im.abs() < 1e-9),
            "{path}: real modes"
        );
        for (o, c) in open.iter().zip(&closed) {
            assert!((c / o - 1.0).abs() < 0.01, "{path}: {open:?} vs {closed:?}");
        }
        let json: serde_json::Value =
            serde_json::from_str(&exodyn_cli::commands::lqr::json(&design)).unwrap();
        assert_eq!(
            json["open_loop_eigenvalues"]["re"]
                .as_array()
                .unwrap()
                .len(),
            10
        );
    }
}

/// No input weight in Q on the unstable modes: an error naming them, never a wrong gain.
#[test]
fn undetectable_weights_are_an_error_naming_the_modes() {
    let model = load("descriptions/reference/cass5_fixed.yaml");
    let spec = LqrSpec {
        joints: vec![],
        q: diagonal(&[0.0; 10]),
        r: diagonal(&[1.0; 5]),
        pose: vec![0.0; 5],
    };
    match control::design(&model, &spec) {
        Err(LqrError::Care {
            error: CareError::NotDetectable(modes),
            states,
        }) => {
            assert!(!modes.is_empty());
            assert!(modes.iter().all(|m| m.eigenvalue.re > 0.0));
            let text = states.join("; ");
            assert!(text.contains("q_ankle_sagittal"), "{text}");
        }
        other => panic!("expected an undetectable-mode error, got {other:?}"),
    }
}

/// The Riccati differential equation integrated backward in time (forward in `τ = T − t`)
/// from `P = 0` by RK4: `dP/dτ = AᵀP + PA − P S P + Q`.
fn riccati_ode(
    a: &DMatrix<f64>,
    s: &DMatrix<f64>,
    q: &DMatrix<f64>,
    dt: f64,
    steps: usize,
) -> DMatrix<f64> {
    let f = |p: &DMatrix<f64>| -> DMatrix<f64> {
        let atp = a.transpose() * p;
        &atp + atp.transpose() - p * s * p + q
    };
    let mut p = DMatrix::zeros(a.nrows(), a.nrows());
    for _ in 0..steps {
        let k1 = f(&p);
        let k2 = f(&(&p + &k1 * (dt / 2.0)));
        let k3 = f(&(&p + &k2 * (dt / 2.0)));
        let k4 = f(&(&p + &k3 * dt));
        p += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        p = (&p + p.transpose()) * 0.5;
    }
    p
}
