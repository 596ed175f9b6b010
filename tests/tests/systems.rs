//! State-space systems written as formulas (`descriptions/systems/`): the generated
//! Jacobians against central differences of the generated functions, Kamnik's PDRAMA
//! filter against eqs. 14 and 16 as SEEDS prints them, the discretisations of a
//! continuous system against their formulas, and the PDRAMA EKF recovering a known robot
//! force from consistent synthetic data (SC8).

mod common;

use common::Rng;
use exodyn_codegen::description::{parse_system, Discretisation};
use exodyn_codegen::generate::{generate_system, GeneratedSystem};
use exodyn_codegen::symbolic::{Bindings, EvalOptions};
use exodyn_generated::pdrama;
use exodyn_runtime::estimate::{Ekf, EkfModel};

const G: f64 = 9.81;

/// Subject MT's HAT as the link model has it, read here from the model's inertial data
/// (not through the system file's references): mass, inertia about y, and the hip and
/// shoulder from the HAT's COM in (forward, up).
struct Hat {
    mass: f64,
    inertia: f64,
    hip: (f64, f64),
    shoulder: (f64, f64),
}

fn hat() -> &'static Hat {
    static HAT: std::sync::OnceLock<Hat> = std::sync::OnceLock::new();
    HAT.get_or_init(|| {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let m = exodyn_codegen::load(&root.join("descriptions/models/kamnik3.yaml"), None)
            .expect("kamnik3 loads")
            .model;
        let link = m
            .links
            .iter()
            .find(|l| l.name == "hat")
            .expect("a hat link");
        let frame = m
            .frames
            .iter()
            .find(|f| f.name == "shoulders")
            .expect("shoulders");
        let c = link.inertial.com;
        let s = frame.offset.translation;
        Hat {
            mass: link.inertial.mass,
            inertia: link.inertial.inertia[1][1],
            hip: (-c[0], -c[2]),
            shoulder: (s[0] - c[0], s[2] - c[2]),
        }
    })
}

/// The moment about x of a load at a HAT-frame point (SEEDS S33's M_P).
fn moment((ry, rz): (f64, f64), phi: f64, fy: f64, fz: f64) -> f64 {
    (ry * phi.cos() - rz * phi.sin()) * fz - (ry * phi.sin() + rz * phi.cos()) * fy
}

#[test]
fn pdrama_jacobians_are_the_derivatives_of_f_and_h() {
    let m = pdrama::System::<f64>::new();
    let mut rng = Rng(3);
    for _ in 0..20 {
        let x: [f64; 7] =
            std::array::from_fn(|i| [0.6, 2.0, 10.0, 3.0, 3.0, 300.0, 300.0][i] * rng.next());
        let u: [f64; 6] = std::array::from_fn(|_| 200.0 * rng.next());
        let (fj, hj) = (m.f_jacobian(&x, &u), m.h_jacobian(&x, &u));
        for c in 0..7 {
            let h = 1e-6 * (1.0 + x[c].abs());
            let (mut a, mut b) = (x, x);
            a[c] += h;
            b[c] -= h;
            let (fa, fb, ha, hb) = (m.f(&a, &u), m.f(&b, &u), m.h(&a, &u), m.h(&b, &u));
            for r in 0..7 {
                let fd = (fa[r] - fb[r]) / (2.0 * h);
                assert!(
                    (fj[r][c] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "F[{r}][{c}]: {} vs {fd}",
                    fj[r][c]
                );
            }
            for r in 0..9 {
                let fd = (ha[r] - hb[r]) / (2.0 * h);
                assert!(
                    (hj[r][c] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "H[{r}][{c}]: {} vs {fd}",
                    hj[r][c]
                );
            }
        }
    }
}

#[test]
fn pdrama_rows_are_kamniks_equations_as_seeds_prints_them() {
    let m = pdrama::System::<f64>::new();
    let mut rng = Rng(9);
    for _ in 0..20 {
        let x: [f64; 7] =
            std::array::from_fn(|i| [0.6, 2.0, 10.0, 3.0, 3.0, 300.0, 300.0][i] * rng.next());
        let u: [f64; 6] = std::array::from_fn(|_| 200.0 * rng.next());
        let [phi, phi_d, phi_dd, a_y, a_z, fy_r, fz_r] = x;
        let [fy_h, fz_h, fy_s, fz_s, mx_h, mx_s] = u;
        let (c, s) = (phi.cos(), phi.sin());
        let ((ryh, rzh), (rys, rzs), (ryr, rzr)) = (hat().hip, hat().shoulder, hat().hip);
        // Eq. 14's left-hand side, written out as printed (S33).
        let eq14 = mx_h + mx_s - rzh * c * fy_h + ryh * c * fz_h - ryh * s * fy_h - rzh * s * fz_h
            + rys * c * fz_s
            - rzs * c * fy_s
            - rys * s * fy_s
            - rzs * s * fz_s
            - rzr * c * fy_r
            + ryr * c * fz_r
            - ryr * s * fy_r
            - rzr * s * fz_r;
        let f = m.f(&x, &u);
        let dt = pdrama::PERIOD;
        let expected_f = [
            phi + dt * phi_d + 0.5 * dt * dt * phi_dd,
            phi_d + dt * phi_dd,
            eq14 / hat().inertia,
            (fy_h + fy_s + fy_r) / hat().mass,
            (fz_h + fz_r + fz_s - G * hat().mass) / hat().mass,
            hat().mass * a_y - fy_h - fy_s,
            hat().mass * G + hat().mass * a_z - fz_h - fz_s,
        ];
        // h₈ as printed in S35, h₉ with −m_x,sh in place of −m_x,hip.
        let h8 = hat().inertia * phi_dd + rzh * c * fy_h - ryh * c * fz_h + rzr * c * fy_r
            - ryr * c * fz_r
            - mx_h
            - c * fz_s * rys
            + c * fy_s * rzs
            + ryh * fy_h * s
            + rzh * fz_h * s
            + ryr * fy_r * s
            + rzr * fz_r * s
            + fy_s * rys * s
            + fz_s * rzs * s;
        let h9 = h8 + mx_h - mx_s;
        let expected_h = [
            phi_d,
            a_y * c + a_z * s,
            -a_y * s + a_z * c,
            a_y * hat().mass - fy_r - fy_h,
            hat().mass * G + a_z * hat().mass - fz_r - fz_h,
            a_y * hat().mass - fy_s - fy_r,
            hat().mass * G + a_z * hat().mass - fz_s - fz_r,
            h8,
            h9,
        ];
        let h = m.h(&x, &u);
        for (i, (a, b)) in f.iter().zip(expected_f).enumerate() {
            assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "f[{i}] {a} vs {b}");
        }
        for (i, (a, b)) in h.iter().zip(expected_h).enumerate() {
            assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "h[{i}] {a} vs {b}");
        }
        // The moment helper is eq. 14's compact form.
        let compact = mx_h
            + mx_s
            + moment(hat().hip, phi, fy_h, fz_h)
            + moment(hat().shoulder, phi, fy_s, fz_s)
            + moment(hat().hip, phi, fy_r, fz_r);
        assert!((compact - eq14).abs() < 1e-9 * (1.0 + eq14.abs()));
        // The literal rows (f₁ = φ, f₂ = φ̇) are one parameter away.
        let mut literal = pdrama::System::<f64>::new();
        literal.p = [0.0, 1.0];
        let fl = literal.f(&x, &u);
        assert_eq!((fl[0], fl[1]), (phi, phi_d));
        // The random-walk force rows (ours) hold the force; the other rows do not move.
        let mut walk = pdrama::System::<f64>::new();
        walk.p = [1.0, 0.0];
        let fw = walk.f(&x, &u);
        let fs = pdrama::System::<f64>::new().f(&x, &u);
        assert_eq!((fw[5], fw[6]), (x[5], x[6]));
        assert_eq!(fw[..5], fs[..5]);
    }
    assert_eq!(pdrama::SIZES, (7, 9, 6));
    assert_eq!(pdrama::MEASUREMENT_NAMES[7], "m_x_sh");
}

fn eval(g: &GeneratedSystem, name: &str, values: &[(&str, f64)]) -> Vec<f64> {
    let outputs = g.outputs(name).expect("a function");
    let roots: Vec<_> = outputs
        .iter()
        .flat_map(|q| q.entries.iter().copied())
        .collect();
    let mut b = Bindings::new();
    for (n, v) in values {
        b = b.with(g.graph.find_symbol(n).expect("symbol"), *v);
    }
    g.graph
        .eval(&roots, &b, EvalOptions::default())
        .expect("finite")
}

#[test]
fn continuous_systems_are_discretised_as_documented() {
    let text = std::fs::read_to_string("fixtures/systems/pendulum.yaml").unwrap();
    let mut system =
        parse_system("fixtures/systems/pendulum.yaml", &text).unwrap_or_else(|d| panic!("{d}"));
    let rate = |th: f64, om: f64, tq: f64| [om, -9.81 / 0.8 * th.sin() - 0.3 * om + tq];
    let dt = 0.01;
    for method in [Discretisation::Heun, Discretisation::Euler] {
        system.continuous = Some(method);
        let g = generate_system(&system, &Default::default()).unwrap();
        let at = |th: f64, om: f64, tq: f64| {
            eval(&g, "f", &[("theta", th), ("omega", om), ("torque", tq)])
        };
        let (th, om, tq) = (0.7, -1.2, 0.4);
        let k1 = rate(th, om, tq);
        let expected = match method {
            Discretisation::Euler => [th + dt * k1[0], om + dt * k1[1]],
            Discretisation::Heun => {
                let k2 = rate(th + dt * k1[0], om + dt * k1[1], tq);
                [
                    th + 0.5 * dt * (k1[0] + k2[0]),
                    om + 0.5 * dt * (k1[1] + k2[1]),
                ]
            }
        };
        let f = at(th, om, tq);
        for i in 0..2 {
            assert!((f[i] - expected[i]).abs() < 1e-14, "{method:?} f[{i}]");
        }
        // F and ∂f/∂u by central differences.
        let fx = eval(
            &g,
            "f_jacobian",
            &[("theta", th), ("omega", om), ("torque", tq)],
        );
        let fu = eval(
            &g,
            "f_input_jacobian",
            &[("theta", th), ("omega", om), ("torque", tq)],
        );
        let h = 1e-6;
        for (c, shift) in [(0, [h, 0.0, 0.0]), (1, [0.0, h, 0.0]), (2, [0.0, 0.0, h])] {
            let a = at(th + shift[0], om + shift[1], tq + shift[2]);
            let b = at(th - shift[0], om - shift[1], tq - shift[2]);
            for r in 0..2 {
                let fd = (a[r] - b[r]) / (2.0 * h);
                let analytic = if c < 2 { fx[2 * r + c] } else { fu[r] };
                assert!((analytic - fd).abs() < 1e-8, "{method:?} ∂f{r}/∂{c}");
            }
        }
        assert!(g.code.contains("pub fn f_input_jacobian"));
    }
}

/// A HAT moving through a standing-up-like motion with the robot pushing a known force:
/// the shoulder load and moment chosen, the hip load and moment what the balance then
/// needs (eqs. 12–14), the sensors noisy.
#[test]
fn the_pdrama_filter_recovers_a_known_robot_force() {
    let m = pdrama::System::<f64>::new();
    let dt = pdrama::PERIOD;
    let robot = [40.0, 180.0]; // N, the force to recover
    let sigma = [0.01, 0.05, 0.05, 2.0, 2.0, 2.0, 2.0, 0.5, 0.5];
    let mut rng = Rng(21);
    let x0 = [0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut e = Ekf::<f64, 7, 9>::diagonal(
        x0,
        [0.01, 0.01, 1.0, 1.0, 1.0, 1e4, 1e4],
        [1e-9, 1e-7, 1e-2, 1e-2, 1e-2, 1e-1, 1e-1],
        sigma.map(|s| s * s),
    );
    e.set_gate(Some(40.0));
    let steps = 4000; // 2 s at 2 kHz
    let mut last = [0.0; 7];
    for k in 0..steps {
        let t = k as f64 * dt;
        // φ from 0.5 rad (leaning forward) to upright, the COM accelerating up and back.
        let phi = 0.5 * (1.0 - (0.5 * std::f64::consts::PI * t / 2.0).sin());
        let phi_d = -0.5
            * (0.5 * std::f64::consts::PI / 2.0)
            * (0.5 * std::f64::consts::PI * t / 2.0).cos();
        let phi_dd = 0.5
            * (0.5 * std::f64::consts::PI / 2.0f64).powi(2)
            * (0.5 * std::f64::consts::PI * t / 2.0).sin();
        let (a_y, a_z) = (-0.3 * (2.0 * t).sin(), 0.8 * (1.5 * t).cos());
        let (fy_s, fz_s) = (20.0 * t.sin(), 150.0 + 30.0 * (3.0 * t).cos());
        let (fy_h, fz_h) = (
            hat().mass * a_y - fy_s - robot[0],
            hat().mass * (a_z + G) - fz_s - robot[1],
        );
        let mx_s = 5.0 * t.cos();
        let mx_h = hat().inertia * phi_dd
            - mx_s
            - moment(hat().hip, phi, fy_h, fz_h)
            - moment(hat().shoulder, phi, fy_s, fz_s)
            - moment(hat().hip, phi, robot[0], robot[1]);
        let truth = [phi, phi_d, phi_dd, a_y, a_z, robot[0], robot[1]];
        let u = [fy_h, fz_h, fy_s, fz_s, mx_h, mx_s];
        // The filter's h at the truth reproduces the measured loads exactly.
        let z_true = m.h(&truth, &u);
        for (j, (zt, ut)) in z_true[3..]
            .iter()
            .zip([fy_s, fz_s, fy_h, fz_h, mx_s, mx_h])
            .enumerate()
        {
            assert!((zt - ut).abs() < 1e-6, "h[{}] at the truth", j + 3);
        }
        let z: [f64; 9] = std::array::from_fn(|j| z_true[j] + sigma[j] * rng.normal());
        let u_noisy: [f64; 6] =
            std::array::from_fn(|j| u[j] + [2.0, 2.0, 2.0, 2.0, 0.5, 0.5][j] * rng.normal());
        assert!(e.predict(&m, &u_noisy));
        e.update_batch(&m, &z, &u_noisy, &[true; 9]);
        last = e.state();
    }
    let s = e.stats();
    eprintln!(
        "robot force estimate {:?} (truth {robot:?}), gated {:?}",
        &last[5..],
        s.gated
    );
    assert_eq!(s.failed_predictions, 0);
    assert_eq!(s.recoveries, 0);
    assert!(
        (last[5] - robot[0]).abs() < 5.0 && (last[6] - robot[1]).abs() < 5.0,
        "estimated robot force {:?}",
        &last[5..]
    );
    assert!(s.gated.iter().all(|&n| n < steps as u32 / 20), "{s:?}");
}

/// SC8's consistency: truth drawn from the filter's own model (`x_{k+1} = f(x_k, u_k) +
/// w`, `z = h(x, u) + v`, `w`, `v`, `x₀` Gaussian with the filter's `Q`, `R`, `P₀`),
/// so the NEES of a consistent filter averages the state dimension, 7.
#[test]
fn the_pdrama_filter_is_consistent_with_its_own_noise_model() {
    let m = pdrama::System::<f64>::new();
    let q: [f64; 7] = [1e-8, 1e-6, 1e-2, 1e-3, 1e-3, 1.0, 1.0];
    let r: [f64; 9] = [1e-4, 2.5e-3, 2.5e-3, 4.0, 4.0, 4.0, 4.0, 0.25, 0.25];
    let p0: [f64; 7] = [1e-3, 1e-3, 1.0, 0.1, 0.1, 100.0, 100.0];
    let (runs, steps) = (30u32, 400u32);
    let mut sum = 0.0;
    for run in 0..runs {
        let mut rng = Rng(1000 + u64::from(run));
        let mean = [0.3, 0.0, 0.0, 0.0, 0.0, 40.0, 180.0];
        let mut x: [f64; 7] = std::array::from_fn(|i| mean[i] + p0[i].sqrt() * rng.normal());
        let mut e = Ekf::<f64, 7, 9>::diagonal(mean, p0, q, r);
        for k in 0..steps {
            let t = f64::from(k) * pdrama::PERIOD;
            let u = [
                -40.0 + 5.0 * t,
                300.0,
                3.0 * (5.0 * t).sin(),
                20.0,
                1.0,
                2.0,
            ];
            let next = m.f(&x, &u);
            x = std::array::from_fn(|i| next[i] + q[i].sqrt() * rng.normal());
            let h = m.h(&x, &u);
            let z: [f64; 9] = std::array::from_fn(|j| h[j] + r[j].sqrt() * rng.normal());
            assert!(e.predict(&m, &u));
            e.update_batch(&m, &z, &u, &[true; 9]);
            let err =
                nalgebra::SVector::<f64, 7>::from(x) - nalgebra::SVector::<f64, 7>::from(e.state());
            sum += err.dot(&(e.covariance().try_inverse().expect("P invertible") * err));
        }
    }
    let mean = sum / f64::from(runs * steps);
    let band = 3.0 * (14.0 / f64::from(runs * steps)).sqrt() * 10f64.sqrt();
    eprintln!("PDRAMA NEES mean {mean} (7 ± {band})");
    assert!(
        (mean - 7.0).abs() < band,
        "NEES mean {mean}, expected 7 ± {band}"
    );
}

/// A system attached to a link model reads its coordinate-dependent quantities by name:
/// positions and rotations equal the generated kinematics, velocities and accelerations
/// the central differences of the positions along the motion; `10 deg` is an angle.
#[test]
fn formulas_read_a_link_models_kinematics() {
    use exodyn_generated::kamnik3;
    let s = exodyn_codegen::description::load_system(std::path::Path::new(
        "fixtures/systems/kamnik3_kinematics.yaml",
    ))
    .unwrap_or_else(|d| panic!("{d}"));
    let g = generate_system(&s, &Default::default()).expect("generates");
    let h_at = |q: [f64; 3], qd: [f64; 3], qdd: [f64; 3]| {
        let names = [
            "q_a", "q_k", "q_h", "qd_a", "qd_k", "qd_h", "qdd_a", "qdd_k", "qdd_h",
        ];
        let values: Vec<(&str, f64)> = names
            .iter()
            .zip(q.iter().chain(&qd).chain(&qdd))
            .map(|(n, v)| (*n, *v))
            .chain([("t", 0.0)])
            .collect();
        eval(&g, "h", &values)
    };
    let mut rng = Rng(11);
    for _ in 0..20 {
        let q: [f64; 3] = std::array::from_fn(|_| rng.next());
        let qd: [f64; 3] = std::array::from_fn(|_| 2.0 * rng.next());
        let qdd: [f64; 3] = std::array::from_fn(|_| 5.0 * rng.next());
        let h = h_at(q, qd, qdd);
        let com = kamnik3::link_centres_of_mass(&q)[2];
        let sh = kamnik3::world_from_shoulders(&q);
        let hat = kamnik3::world_from_hat(&q);
        let close = |a: f64, b: f64, tol: f64| assert!((a - b).abs() < tol, "{a} vs {b}");
        close(h[0], com[0], 1e-12);
        close(h[1], com[2], 1e-12);
        close(h[4], sh[2][3], 1e-12);
        close(h[6], hat[0][2], 1e-12);
        close(h[7], 10f64.to_radians(), 1e-15);
        // Along the motion q(τ) = q + qd τ + qdd τ²/2: d/dτ and d²/dτ² at τ = 0.
        let e = 1e-4;
        let at = |tau: f64| {
            let qt: [f64; 3] =
                std::array::from_fn(|i| q[i] + qd[i] * tau + 0.5 * qdd[i] * tau * tau);
            let qdt: [f64; 3] = std::array::from_fn(|i| qd[i] + qdd[i] * tau);
            h_at(qt, qdt, qdd)
        };
        let (m, p) = (at(-e), at(e));
        close(h[2], (p[0] - m[0]) / (2.0 * e), 1e-6);
        close(h[3], (p[1] - 2.0 * h[1] + m[1]) / (e * e), 1e-4);
        let shoulder_x = |tau: f64| {
            let qt: [f64; 3] =
                std::array::from_fn(|i| q[i] + qd[i] * tau + 0.5 * qdd[i] * tau * tau);
            kamnik3::world_from_shoulders(&qt)[0][3]
        };
        let fd = (shoulder_x(e) - 2.0 * shoulder_x(0.0) + shoulder_x(-e)) / (e * e);
        close(h[5], fd, 1e-4);
    }
}

/// States, inputs and parameters may be named like the generated functions' arguments
/// (`x`, `u`, `p`) or the filter kernels' (`cov`, `ph`, `dx`, …): the arguments give way.
#[test]
fn names_like_the_generated_arguments_are_fine() {
    let text = std::fs::read_to_string("fixtures/systems/pendulum.yaml")
        .unwrap()
        .replace("theta", "x")
        .replace("omega", "cov")
        .replace("torque", "u")
        .replace("bob_x", "dx")
        .replace("{ g: 9.81", "{ p: 1.0, ph: 2.0, g: 9.81")
        .replace("c * cov", "c * cov * p / ph * 2.0")
        + "runtime_parameters: [p, ph]\n";
    let system = parse_system("pendulum_renamed.yaml", &text).unwrap_or_else(|d| panic!("{d}"));
    let g = generate_system(&system, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        g.code
            .contains("pub fn f<T: exodyn_runtime::Real>(x_: &[T; 2], u_: &[T; 1], p_: &[T; 2])"),
        "{}",
        &g.code[..2000]
    );
    assert!(
        g.code.contains("cov_: &[T; 4]"),
        "the covariance as a column-major slice"
    );
    // The same numbers as the pendulum under its own names.
    let f = eval(
        &g,
        "f",
        &[
            ("x", 0.7),
            ("cov", -1.2),
            ("u", 0.4),
            ("p", 1.0),
            ("ph", 2.0),
        ],
    );
    let original = std::fs::read_to_string("fixtures/systems/pendulum.yaml").unwrap();
    let plain = generate_system(
        &parse_system("pendulum.yaml", &original).unwrap(),
        &Default::default(),
    )
    .unwrap();
    let want = eval(
        &plain,
        "f",
        &[("theta", 0.7), ("omega", -1.2), ("torque", 0.4)],
    );
    for (a, b) in f.iter().zip(&want) {
        assert!(
            (a - b).abs() <= 1e-14 * b.abs().max(1.0),
            "{f:?} vs {want:?}"
        );
    }
}
