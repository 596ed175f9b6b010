//! Buoyancy and drag (Kong et al. 2010; SEEDS S3–S12, E2–E8, SC4) against plainly
//! written numerics: drag by Gauss–Legendre quadrature along every line with the
//! independent point Jacobians of `common/reference`, buoyancy by statics and against
//! Kong's eqs. 2–3 written out verbatim; the sub-models' re-rooting against the full
//! model's kinematics and potential energy; drag's physics (never adds energy, odd,
//! quadratic); the published form's disagreement, shown.

mod common;

use common::reference::{cross, dot, Reference, V3};
use common::Rng;
use exodyn_codegen::description::{self, Model, QuantityKind};
use exodyn_codegen::mechanics::{Derivation, FunctionId};
use exodyn_codegen::symbolic::{Bindings, Tape};
use exodyn_generated::kong7;
use exodyn_runtime::{DragMode, Hydrodynamics, Kinematics, RigidBodyDynamics};

fn load(path: &str) -> Model {
    description::load(std::path::Path::new(&format!("../{path}")), None)
        .unwrap_or_else(|e| panic!("{e}"))
        .model
}

fn sub_model(model: &Model, name: &str) -> Model {
    let spec = model
        .hydro
        .as_ref()
        .and_then(|h| h.sub_models.iter().find(|s| s.name == name))
        .unwrap_or_else(|| panic!("no sub-model {name}"));
    model.sub_model(spec).unwrap_or_else(|e| panic!("{e}"))
}

/// Gauss–Legendre nodes and weights on [-1, 1] (Newton on the Legendre polynomial).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// The plane normal: the world axis of the first revolute joint at the zero pose.
fn plane_normal(r: &Reference) -> V3 {
    let zero = vec![0.0; r.dof()];
    let poses = r.world_from_links(&zero);
    let (k, l) = r
        .model
        .links
        .iter()
        .enumerate()
        .find(|(_, l)| l.joint.kind == description::JointKind::Revolute)
        .expect("a revolute joint");
    common::reference::mat_vec(&poses[k].rot, l.joint.axis)
}

/// The generalised force of the drag, by quadrature of `−½ ρ C_d w(s) |u| u n · ∂p/∂q`
/// along every line, split at the zero crossing of `u`.
fn drag_by_quadrature(model: &Model, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let r = Reference { model };
    let h = model.hydro.as_ref().expect("hydrodynamics");
    let e = plane_normal(&r);
    let poses = r.world_from_links(q);
    let rule = gauss_legendre(24);
    let mut out = vec![0.0; r.dof()];
    for line in &h.lines {
        let pose = poses[line.link];
        let dir = common::reference::mat_vec(&pose.rot, line.direction);
        let n = cross(e, dir);
        let point = |s: f64| pose.apply([0, 1, 2].map(|i| line.start[i] + s * line.direction[i]));
        let normal_speed = |s: f64| {
            let (lin, _) = r.point_jacobian(q, line.link, point(s));
            let v: V3 = [0, 1, 2].map(|k| (0..qd.len()).map(|i| lin[i][k] * qd[i]).sum());
            dot(v, n)
        };
        let (u0, ul) = (normal_speed(0.0), normal_speed(line.length));
        let mut pieces = vec![(0.0, line.length)];
        if u0 * ul < 0.0 {
            let crossing = line.length * u0 / (u0 - ul);
            pieces = vec![(0.0, crossing), (crossing, line.length)];
        }
        for (lo, hi) in pieces {
            for &(x, w) in &rule {
                let s = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x;
                let weight = 0.5 * (hi - lo) * w;
                let width = line.width[0] + (line.width[1] - line.width[0]) * s / line.length;
                let u = normal_speed(s);
                let f = -0.5 * h.water_density * line.coefficient * width * u.abs() * u;
                let (lin, _) = r.point_jacobian(q, line.link, point(s));
                for (i, o) in out.iter_mut().enumerate() {
                    *o += weight * f * dot(lin[i], n);
                }
            }
        }
    }
    out
}

/// The generalised force of buoyancy, by statics: `Σ ρ_w V β (∂c/∂q)ᵀ (−g⃗)`.
fn buoyancy_by_statics(model: &Model, q: &[f64], beta: f64) -> Vec<f64> {
    let r = Reference { model };
    let h = model.hydro.as_ref().expect("hydrodynamics");
    let poses = r.world_from_links(q);
    let mut out = vec![0.0; r.dof()];
    for b in &h.bodies {
        let c = poses[b.link].apply(b.centre);
        let (lin, _) = r.point_jacobian(q, b.link, c);
        let force = model
            .gravity
            .map(|x| -x * h.water_density * b.volume * beta);
        for (i, o) in out.iter_mut().enumerate() {
            *o += dot(lin[i], force);
        }
    }
    out
}

/// A function of a derivation, by the interpreter.
fn interpret(d: &Derivation, id: &FunctionId, q: &[f64], qd: &[f64], beta: f64) -> Vec<f64> {
    let f = d.function(id).unwrap_or_else(|| panic!("{id} not derived"));
    let tape = Tape::new(&d.graph, &f.roots()).unwrap();
    let mut b = Bindings::new().with_all(&d.q, q).with_all(&d.qd, qd);
    if let Some(s) = d.immersion {
        b = b.with(s, beta);
    }
    tape.eval(&d.graph, &b, Default::default()).unwrap()
}

fn close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    let scale = b.iter().fold(1e-6f64, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * scale,
            "{what}[{i}]: {x} vs {y} (scale {scale})\n{a:?}\n{b:?}"
        );
    }
}

const KONG7_SUB_MODELS: [&str; 4] = ["swing_left", "stance_left", "swing_right", "stance_right"];

#[test]
fn drag_matches_quadrature_and_buoyancy_matches_statics_at_random_states() {
    let full = load("descriptions/models/kong7.yaml");
    let mut rng = Rng(20261216);
    for name in KONG7_SUB_MODELS {
        let sub = sub_model(&full, name);
        let d = Derivation::new(&sub).unwrap();
        let n = sub.dof();
        for _ in 0..40 {
            let q = rng.vec(n, 1.2);
            let qd = rng.vec(n, 3.0);
            let beta = 0.5 + 0.5 * rng.next();
            let drag = interpret(&d, &FunctionId::Drag, &q, &qd, beta);
            close(
                &drag,
                &drag_by_quadrature(&sub, &q, &qd),
                1e-9,
                &format!("{name} drag"),
            );
            let b = interpret(&d, &FunctionId::Buoyancy, &q, &qd, beta);
            close(
                &b,
                &buoyancy_by_statics(&sub, &q, beta),
                1e-12,
                &format!("{name} buoyancy"),
            );
        }
    }
}

#[test]
fn compiled_sub_models_match_the_interpreter_in_f64_and_f32() {
    let full = load("descriptions/models/kong7.yaml");
    let sub = sub_model(&full, "swing_left");
    let d = Derivation::new(&sub).unwrap();
    let m = kong7::swing_left::Model::<f64>::new();
    let m32 = kong7::swing_left::Model::<f32>::new();
    let mut rng = Rng(7);
    for _ in 0..50 {
        let q: [f64; 6] = rng.vec(6, 1.0).try_into().unwrap();
        let qd: [f64; 6] = rng.vec(6, 2.5).try_into().unwrap();
        let drag = m.drag(&q, &qd, DragMode::Exact);
        close(
            &drag,
            &interpret(&d, &FunctionId::Drag, &q, &qd, 0.3),
            1e-12,
            "compiled drag",
        );
        let published = m.drag(&q, &qd, DragMode::Published);
        close(
            &published,
            &interpret(&d, &FunctionId::DragPublished, &q, &qd, 0.3),
            1e-12,
            "compiled published drag",
        );
        let b = m.buoyancy(&q, 0.3);
        close(
            &b,
            &interpret(&d, &FunctionId::Buoyancy, &q, &qd, 0.3),
            1e-12,
            "compiled buoyancy",
        );
        // f32: relative to the largest entry, a few f32 roundings.
        let d32 = m32.drag(&q.map(|x| x as f32), &qd.map(|x| x as f32), DragMode::Exact);
        let widened: Vec<f64> = d32.iter().map(|&x| f64::from(x)).collect();
        close(&widened, &drag, 2e-5, "f32 drag");
    }
}

#[test]
fn buoyancy_is_the_scaled_holding_torque_and_kongs_equations_2_and_3() {
    // Uniform density: β (ρ_w/ρ_b) g(q) of every sub-model (SEEDS E8, SC4).
    let ratio: f64 = 995.7 / 1041.0;
    assert!((ratio - 0.95648).abs() < 5e-6);
    assert!((9.81 * ratio - 9.3831).abs() < 5e-5, "κ at β = 1");
    let mut rng = Rng(3);
    for _ in 0..20 {
        let q: [f64; 3] = rng.vec(3, 1.0).try_into().unwrap();
        let beta = 0.3;
        let stance = kong7::stance_left::Model::<f64>::new();
        let g = stance.gravity(&q);
        close(
            &stance.buoyancy(&q, beta),
            &g.map(|x| beta * ratio * x),
            1e-12,
            "stance",
        );
        let q6: [f64; 6] = rng.vec(6, 1.0).try_into().unwrap();
        let swing = kong7::swing_right::Model::<f64>::new();
        let g = swing.gravity(&q6);
        close(
            &swing.buoyancy(&q6, beta),
            &g.map(|x| beta * ratio * x),
            1e-12,
            "swing",
        );
    }
    // Kong's eqs. 2 (swing, angles from the downward vertical) and 3 (stance, from the
    // upward vertical) with absolute angles, on a chain whose centres of mass lie on
    // the link axes as the paper assumes: eq. 2 is our buoyancy, eq. 3 its negative.
    let chain = load("tests/fixtures/hydro/chain3.yaml");
    let (swing, stance) = (sub_model(&chain, "swing"), sub_model(&chain, "stance"));
    let (ds, dt) = (
        Derivation::new(&swing).unwrap(),
        Derivation::new(&stance).unwrap(),
    );
    let m = |name: &str| chain.links[chain.link_index(name).unwrap()].inertial.mass;
    let (m_hat, m_t, m_s, m_f) = (m("pelvis"), m("thigh"), m("shank"), m("foot"));
    let (l_t, l_s) = (0.42, 0.41);
    let (at, as_, af) = (0.18 / l_t, 0.17 / l_s, 0.06);
    let (a_hat_l_hat, one_minus_at_lt, one_minus_as_ls) = (0.3, l_t - 0.18, l_s - 0.17);
    for _ in 0..20 {
        let beta = 0.5;
        let kappa = beta * 995.7 * 9.81 / 1041.0;
        let q: [f64; 3] = rng.vec(3, 1.0).try_into().unwrap(); // hip, knee, ankle
                                                               // Swing: absolute angles of thigh, shank, foot from the downward vertical.
        let (th_t, th_s, th_f) = (q[0], q[0] + q[1], q[0] + q[1] + q[2]);
        let ankle = kappa * af * m_f * th_f.sin();
        let knee = kappa * (as_ * m_s + m_f) * l_s * th_s.sin() + ankle;
        let hip = kappa * (at * m_t + m_s + m_f) * l_t * th_t.sin() + knee;
        let ours = interpret(&ds, &FunctionId::Buoyancy, &q, &[0.0; 3], beta);
        close(&ours, &[hip, knee, ankle], 1e-12, "eq. 2");
        // Stance: coordinates ankle, knee, hip (the chain from the foot); absolute
        // angles of shank, thigh, HAT from the upward vertical.
        let qs = [q[2], q[1], q[0]];
        let (th_s, th_t, th_hat) = (qs[0], qs[0] + qs[1], qs[0] + qs[1] + qs[2]);
        let hip = kappa * a_hat_l_hat * m_hat * th_hat.sin();
        let knee = kappa * (one_minus_at_lt / l_t * m_t + m_hat) * l_t * th_t.sin() + hip;
        let ankle = kappa * (one_minus_as_ls / l_s * m_s + m_t + m_hat) * l_s * th_s.sin() + knee;
        let ours = interpret(&dt, &FunctionId::Buoyancy, &qs, &[0.0; 3], beta);
        close(&ours, &[-ankle, -knee, -hip], 1e-12, "−eq. 3");
    }
}

#[test]
fn drag_never_adds_energy_is_odd_and_quadratic_and_the_published_form_does() {
    let mut rng = Rng(11);
    let m = kong7::swing_left::Model::<f64>::new();
    let (mut violations, trials) = (0usize, 2000usize);
    for _ in 0..trials {
        let q: [f64; 6] = rng.vec(6, 1.2).try_into().unwrap();
        let qd: [f64; 6] = rng.vec(6, 3.0).try_into().unwrap();
        let drag = m.drag(&q, &qd, DragMode::Exact);
        let power: f64 = drag.iter().zip(&qd).map(|(t, v)| t * v).sum();
        assert!(power <= 1e-12, "drag power {power} at {q:?} {qd:?}");
        let back = m.drag(&q, &qd.map(|v| -v), DragMode::Exact);
        close(&back, &drag.map(|t| -t), 1e-12, "odd");
        let fast = m.drag(&q, &qd.map(|v| 2.0 * v), DragMode::Exact);
        close(&fast, &drag.map(|t| 4.0 * t), 1e-12, "quadratic");
        let published = m.drag(&q, &qd, DragMode::Published);
        let p_power: f64 = published.iter().zip(&qd).map(|(t, v)| t * v).sum();
        if p_power > 1e-9 {
            violations += 1;
        }
    }
    // The printed form adds energy in a share of states (SEEDS E2; reported in the
    // README).
    let share = violations as f64 / trials as f64;
    assert!(
        share > 0.1 && share < 0.9,
        "published drag adds energy in {share} of states"
    );
    // Where they disagree, plainly: the knee swinging forward and backward at the same
    // speed, the hip and base at rest. The exact drag resists both ways; the printed
    // one gives the same torque both ways.
    let q = [0.0; 6];
    let forward = [0.0, 0.0, 0.0, 0.0, -2.0, 0.0];
    let backward = [0.0, 0.0, 0.0, 0.0, 2.0, 0.0];
    let (ef, eb) = (
        m.drag(&q, &forward, DragMode::Exact),
        m.drag(&q, &backward, DragMode::Exact),
    );
    assert!(ef[4] > 0.0 && eb[4] < 0.0, "exact resists: {ef:?} {eb:?}");
    let (pf, pb) = (
        m.drag(&q, &forward, DragMode::Published),
        m.drag(&q, &backward, DragMode::Published),
    );
    assert_eq!(pf[4], pb[4], "published is even in the rate");
    assert!(pf[4] < 0.0);
}

#[test]
fn drag_is_continuous_where_the_flow_turns_inside_a_segment() {
    // Sweep the thigh's base velocity through the values at which the normal velocity's
    // zero crosses the ends of the thigh line: no jump between neighbouring samples.
    let m = kong7::swing_left::Model::<f64>::new();
    let q = [0.0, 0.0, 0.0, 0.3, 0.4, 0.1];
    // A jump shows as one difference between neighbouring samples much larger than the
    // differences on either side; a smooth (or merely kinked) curve has none.
    let samples: Vec<[f64; 6]> = (0..=20_000)
        .map(|k| {
            let v = -3.0 + 6.0 * k as f64 / 20_000.0;
            m.drag(&q, &[v, 0.0, 0.0, 1.5, 0.0, 0.0], DragMode::Exact)
        })
        .collect();
    assert!(samples.iter().flatten().all(|x| x.is_finite()));
    for i in 0..6 {
        let diffs: Vec<f64> = samples
            .windows(2)
            .map(|w| (w[1][i] - w[0][i]).abs())
            .collect();
        for k in 1..diffs.len() - 1 {
            let neighbours = diffs[k - 1].max(diffs[k + 1]);
            assert!(
                diffs[k] <= 2.0 * neighbours + 1e-12,
                "jump in drag[{i}] at sample {k}: {} against {neighbours}",
                diffs[k]
            );
        }
    }
    // At rest and with a vanishing rate gradient nothing is NaN, in f32 either.
    let m32 = kong7::stance_right::Model::<f32>::new();
    for qd in [[0.0f32; 3], [1e-30, 0.0, 0.0], [0.0, 1e-38, -1e-38]] {
        assert!(m32
            .drag(&[0.1, 0.2, 0.3], &qd, DragMode::Exact)
            .iter()
            .all(|x| x.is_finite()));
    }
}

#[test]
fn sub_models_are_the_full_models_chains_re_rooted() {
    let full = load("descriptions/models/kong7.yaml");
    let r_full = Reference { model: &full };
    let n = full.dof();
    let mut rng = Rng(5);
    let foot = full.link_index("foot_left").unwrap();
    let thigh_left = full.link_index("thigh_left").unwrap();
    let stance = sub_model(&full, "stance_left");
    assert_eq!(
        stance.sub_model_of.as_ref().unwrap().coordinates,
        vec![Some(2), Some(1), Some(0)],
        "ankle, knee, hip of the left leg"
    );
    let sm = kong7::stance_left::Model::<f64>::new();
    let zero_foot = r_full.world_from_links(&vec![0.0; n])[foot];
    for _ in 0..10 {
        let leg: [f64; 3] = rng.vec(3, 0.8).try_into().unwrap(); // hip, knee, ankle
        let mut q = vec![0.0; n];
        q[..3].copy_from_slice(&leg);
        // The full model's poses seen from a foot held where the zero pose puts it.
        let poses = r_full.world_from_links(&q);
        let ground = |p: V3| {
            let f = poses[foot];
            let local = common::reference::mat_t_vec(&f.rot, common::reference::sub(p, f.pos));
            zero_foot.apply(local)
        };
        let qs = [leg[2], leg[1], leg[0]];
        let hip = sm.frame_pose(sm.frame_index("hat").unwrap(), &qs).unwrap();
        // Re-rooted frames sit at the joints: the HAT's frame at the left hip, where the
        // full model's thigh frame is.
        let expected = ground(poses[thigh_left].pos);
        for k in 0..3 {
            assert!(
                (hip[k][3] - expected[k]).abs() < 1e-12,
                "hip position {hip:?} vs {expected:?} at {leg:?}"
            );
        }
        // Potential energy of shank, thigh and HAT over that ground, differentiated by
        // central differences: the stance gravity torques.
        let potential = |leg: [f64; 3]| -> f64 {
            let mut q = vec![0.0; n];
            q[..3].copy_from_slice(&leg);
            let poses = r_full.world_from_links(&q);
            let f = poses[foot];
            ["shank_left", "thigh_left", "hat"]
                .iter()
                .map(|name| {
                    let k = full.link_index(name).unwrap();
                    let c = poses[k].apply(full.links[k].inertial.com);
                    let local =
                        common::reference::mat_t_vec(&f.rot, common::reference::sub(c, f.pos));
                    full.links[k].inertial.mass * 9.81 * zero_foot.apply(local)[2]
                })
                .sum()
        };
        let g = sm.gravity(&qs);
        let h = 1e-6;
        for (i, full_index) in [2usize, 1, 0].into_iter().enumerate() {
            let (mut a, mut b) = (leg, leg);
            a[full_index] += h;
            b[full_index] -= h;
            let dv = (potential(a) - potential(b)) / (2.0 * h);
            assert!(
                (g[i] - dv).abs() < 1e-5 * (1.0 + dv.abs()),
                "g[{i}] {} vs {dv}",
                g[i]
            );
        }
    }
    // The swing leg with its base at rest is the full model's leg.
    let swing = kong7::swing_right::Model::<f64>::new();
    let thigh = full.link_index("thigh_right").unwrap();
    for _ in 0..10 {
        let leg: [f64; 3] = rng.vec(3, 0.8).try_into().unwrap();
        let mut q = vec![0.0; n];
        q[3..].copy_from_slice(&leg);
        let poses = r_full.world_from_links(&q);
        let qs = [0.0, 0.0, 0.0, leg[0], leg[1], leg[2]];
        for (name, k) in [
            ("thigh_right", thigh),
            ("foot_right", full.link_index("foot_right").unwrap()),
        ] {
            let p = swing
                .frame_pose(swing.frame_index(name).unwrap(), &qs)
                .unwrap();
            for (row, expected) in p.iter().zip(poses[k].pos) {
                assert!((row[3] - expected).abs() < 1e-12, "{name}");
            }
        }
    }
    assert!(stance.quantities.contains(&QuantityKind::Drag));
}

#[test]
fn reynolds_numbers_of_a_walking_leg() {
    // SC4: v = 1 and 3 m/s across a 0.2 m segment in water at 30 °C.
    for (v, expected) in [(1.0f64, 2.497e5f64), (3.0, 7.491e5)] {
        let re = v * 0.2 / 8.009e-7;
        assert!((re / expected - 1.0).abs() < 2e-4, "{re}");
    }
    // The generated diagnostic: a thigh swinging at 2 rad/s about a hip at rest.
    let m = kong7::swing_left::Model::<f64>::new();
    let re = m.reynolds_max(&[0.0; 6], &[0.0, 0.0, 0.0, 2.0, 0.0, 0.0]);
    let lines = kong7::swing_left::reynolds(&[0.0; 6], &[0.0, 0.0, 0.0, 2.0, 0.0, 0.0]);
    assert_eq!(lines.len(), kong7::swing_left::DRAG_LINES.len());
    assert!(re > 1e5 && re < 1e7, "{re}");
    assert_eq!(re, lines.iter().fold(0.0f64, |a, &b| a.max(b)));
}
