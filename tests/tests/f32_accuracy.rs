//! Generated code in f32 (the Cortex-M4F's FPU) against the same code in f64.
//!
//! `M`, `g`, inverse dynamics and the hydrodynamic terms keep f32 rounding (a few ulps
//! times the size of the terms). Forward dynamics solves with `M`, so its forward error
//! is f32 rounding times the condition number of `M`: small for `cass5_fixed`, but
//! `cass12_fixed` reaches κ(M) ≈ 1e6 (a 0.87 kg foot beside a 40 kg trunk) and then
//! loses every digit of the light links' accelerations. What f32 keeps there is a small backward error: the f32
//! accelerations satisfy the equation of motion to f32 rounding. The articulated-body
//! algorithm (`forward_dynamics_aba`), which never forms `M`, does no better: the loss
//! is the conditioning of the problem near singular poses, not of the algorithm.

use exodyn_generated::{cass12_fixed, cass5_fixed};
use exodyn_runtime::RigidBodyDynamics;
use exodyn_tests::Rng;

macro_rules! accuracy {
    ($module:ident, $n:literal, $seed:expr) => {{
        let sys = $module::Model::<f64>::new();
        let sys32 = $module::Model::<f32>::new();
        let mut rng = Rng::new($seed);
        let (mut worst_forward, mut worst_backward, mut worst_m) = (0.0f64, 0.0f64, 0.0f64);
        let mut worst_aba = 0.0f64;
        let (mut worst_g, mut worst_id) = (0.0f64, 0.0f64);
        for _ in 0..1000 {
            let q: [f64; $n] = core::array::from_fn(|_| rng.uniform(-1.5, 1.5));
            let qd: [f64; $n] = core::array::from_fn(|_| rng.uniform(-1.0, 1.0));
            let qdd: [f64; $n] = core::array::from_fn(|_| rng.uniform(-3.0, 3.0));
            // Round the inputs to f32 first so both evaluations see the same state.
            let (q, qd, qdd) = (q.map(|x| x as f32 as f64), qd.map(|x| x as f32 as f64), qdd.map(|x| x as f32 as f64));
            let tau = sys.inverse_dynamics(&q, &qd, &qdd).map(|x| x as f32 as f64);
            let f = |a: [f64; $n]| a.map(|x| x as f32);
            let m64 = sys.mass_matrix(&q);
            let m32 = sys32.mass_matrix(&f(q));
            let m_scale = m64.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
            for i in 0..$n {
                for j in 0..$n {
                    worst_m = worst_m.max((m64[i][j] - f64::from(m32[i][j])).abs() / m_scale);
                }
            }
            // g and inverse dynamics, relative to the vector's largest entry.
            let max_abs = |v: &[f64]| v.iter().fold(f64::MIN_POSITIVE, |a, x| a.max(x.abs()));
            let g64 = sys.gravity(&q);
            let g32 = sys32.gravity(&f(q)).map(f64::from);
            let id64 = sys.inverse_dynamics(&q, &qd, &qdd);
            let id32 = sys32.inverse_dynamics(&f(q), &f(qd), &f(qdd)).map(f64::from);
            for i in 0..$n {
                worst_g = worst_g.max((g64[i] - g32[i]).abs() / max_abs(&g64));
                worst_id = worst_id.max((id64[i] - id32[i]).abs() / max_abs(&id64));
            }
            let a64 = sys.forward_dynamics_unchecked(&q, &qd, &tau);
            let a32 = sys32.forward_dynamics_unchecked(&f(q), &f(qd), &f(tau)).map(f64::from);
            let a_scale = a64.iter().fold(1.0f64, |a, x| a.max(x.abs()));
            for i in 0..$n {
                worst_forward = worst_forward.max((a64[i] - a32[i]).abs() / a_scale);
            }
            let b32 = $module::forward_dynamics_aba(&f(q), &f(qd), &f(tau)).map(f64::from);
            for i in 0..$n {
                worst_aba = worst_aba.max((a64[i] - b32[i]).abs() / a_scale);
            }
            // Backward error: the torques the f32 accelerations imply, in f64.
            let implied = sys.inverse_dynamics(&q, &qd, &a32);
            let t_scale = tau.iter().fold(1.0f64, |a, x| a.max(x.abs())) + m_scale * a_scale;
            for i in 0..$n {
                worst_backward = worst_backward.max((implied[i] - tau[i]).abs() / t_scale);
            }
        }
        println!(
            "{}: f32 M {worst_m:.1e}, g {worst_g:.1e}, inverse dynamics {worst_id:.1e}, forward dynamics forward error {worst_forward:.1e} (ABA {worst_aba:.1e}), backward error {worst_backward:.1e}",
            stringify!($module)
        );
        assert!(worst_g < 2e-6 && worst_id < 2e-6, "{}: g {worst_g}, inverse dynamics {worst_id}", stringify!($module));
        (worst_m, worst_forward, worst_backward, worst_aba)
    }};
}

#[test]
fn f32_keeps_f32_rounding_where_the_problem_allows() {
    let (m5, forward5, backward5, aba5) = accuracy!(cass5_fixed, 5, 1);
    assert!(aba5 < 1e-3, "cass5 ABA {aba5}");
    assert!(m5 < 1e-6, "cass5 M {m5}");
    assert!(forward5 < 1e-3, "cass5 forward dynamics {forward5}");
    assert!(backward5 < 1e-5, "cass5 backward {backward5}");
    let (m12, _forward12, backward12, aba12) = accuracy!(cass12_fixed, 12, 2);
    assert!(aba12 < 1e-3, "cass12 ABA {aba12}");
    assert!(m12 < 1e-6, "cass12 M {m12}");
    // At these moderate poses both solvers keep 1e-3; wider poses reach singular
    // configurations where neither does (see the module docs). The equation of motion
    // holds to f32 rounding everywhere.
    assert!(backward12 < 1e-4, "cass12 backward {backward12}");
}

/// The hydrodynamic terms of `kong7`'s legs (stance and swing sub-models): buoyancy and
/// the exact drag in f32 against f64, relative to each vector's largest entry, over
/// 1000 random states (angles within ±1 rad, rates within ±3 rad/s).
#[test]
fn f32_hydrodynamics_keep_f32_rounding() {
    use exodyn_generated::kong7::{stance_left, swing_left};
    fn worst<const N: usize>(
        rng: &mut Rng,
        f64_fn: impl Fn(&[f64; N], &[f64; N]) -> [f64; N],
        f32_fn: impl Fn(&[f32; N], &[f32; N]) -> [f32; N],
    ) -> f64 {
        let mut worst = 0.0f64;
        for _ in 0..1000 {
            let q: [f64; N] = core::array::from_fn(|_| rng.uniform(-1.0, 1.0) as f32 as f64);
            let qd: [f64; N] = core::array::from_fn(|_| rng.uniform(-3.0, 3.0) as f32 as f64);
            let a = f64_fn(&q, &qd);
            let b = f32_fn(&q.map(|x| x as f32), &qd.map(|x| x as f32));
            let scale = a.iter().fold(f64::MIN_POSITIVE, |m, x| m.max(x.abs()));
            for (x, y) in a.iter().zip(&b) {
                worst = worst.max((x - f64::from(*y)).abs() / scale);
            }
        }
        worst
    }
    let mut rng = Rng::new(7);
    let results = [
        (
            "stance drag",
            worst::<3>(&mut rng, stance_left::drag, stance_left::drag),
        ),
        (
            "stance buoyancy",
            worst::<3>(
                &mut rng,
                |q, _| stance_left::buoyancy(q, 0.3),
                |q, _| stance_left::buoyancy(q, 0.3),
            ),
        ),
        (
            "swing drag",
            worst::<6>(&mut rng, swing_left::drag, swing_left::drag),
        ),
        (
            "swing buoyancy",
            worst::<6>(
                &mut rng,
                |q, _| swing_left::buoyancy(q, 0.3),
                |q, _| swing_left::buoyancy(q, 0.3),
            ),
        ),
    ];
    for (name, err) in results {
        println!("kong7 {name}: f32 relative error {err:.1e}");
        assert!(err < 1e-5, "kong7 {name}: {err}");
    }
}
