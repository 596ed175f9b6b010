//! Firmware-style wiring of generated code and the runtime, `no_std`, in both `f32` (the
//! Cortex-M4F's single-precision FPU) and `f64`: the model quantities of one control tick
//! and the plain-array baselines the runtime's nalgebra API is measured against, beside
//! the project's three controllers and loops, which live in `exodyn-kit` (re-exported
//! here for the benchmarks: [`exodyn_balance_step_f32`], [`exodyn_aquatic_tick_f32`],
//! [`exodyn_pdrama_step_f32`], [`loops`]). CI builds this crate for
//! `thumbv7em-none-eabihf`, which proves the generated code and the controller compile,
//! monomorphised, without `std` and without a heap; `firmware/` links them into an image
//! with no reachable panic.
#![no_std]
#![deny(missing_docs)]

pub use exodyn_kit::{
    aquatic_emulator, balance_controller, balance_controller_f32, exodyn_aquatic_tick_f32,
    exodyn_balance_step_f32, exodyn_pdrama_step_f32, loops, pdrama_filter, AquaticF32, BalanceF32,
    KongLeftLeg, KongRightLeg, PdramaEkf,
};

use exodyn_generated::{cass5, cass5_fixed};
use exodyn_runtime::linalg::{Matrix, Vector};
use exodyn_runtime::{CentreOfMass, Real, RigidBodyDynamics};

/// What a balance controller needs from the model in one control tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TickState<T> {
    /// Joint-space inertia matrix.
    pub mass_matrix: [[T; 5]; 5],
    /// `C(q, qd) qd + g(q)`.
    pub bias: [T; 5],
    /// Whole-body centre of mass (m).
    pub com: [T; 3],
    /// Its Jacobian.
    pub com_jacobian: [[T; 5]; 3],
}

/// One tick of the 5-DOF Cass balance model: the model quantities a controller needs,
/// the inertia matrix and bias sharing one evaluation of the joint sines and cosines.
pub fn tick<T: Real>(q: &[T; 5], qd: &[T; 5]) -> TickState<T> {
    let mut s = TickState {
        mass_matrix: [[T::zero(); 5]; 5],
        bias: [T::zero(); 5],
        com: [T::zero(); 3],
        com_jacobian: [[T::zero(); 5]; 3],
    };
    cass5_fixed::mass_matrix_and_bias(q, qd, &mut s.mass_matrix, &mut s.bias);
    let model = cass5_fixed::Model::<T>::new();
    s.com = model.centre_of_mass(q);
    s.com_jacobian = model.com_jacobian(q);
    s
}

/// Gravity compensation in `f32`: the torques that hold `q`.
pub fn gravity_compensation_f32(q: &[f32; 5]) -> [f32; 5] {
    cass5_fixed::Model::new().gravity(q)
}

/// Gravity compensation in `f64`.
pub fn gravity_compensation_f64(q: &[f64; 5]) -> [f64; 5] {
    cass5_fixed::Model::new().gravity(q)
}

/// Forward dynamics in `f32`, as a simulator on the target would call it; `None` for a
/// non-finite input.
pub fn forward_dynamics_f32(q: &[f32; 5], qd: &[f32; 5], tau: &[f32; 5]) -> Option<[f32; 5]> {
    cass5_fixed::Model::new().forward_dynamics(q, qd, tau)
}

/// [`tick`] in `f32`, kept as a non-generic symbol so the target build compiles it.
pub fn tick_f32(q: &[f32; 5], qd: &[f32; 5]) -> TickState<f32> {
    tick(q, qd)
}

/// [`tick`] in `f64`.
pub fn tick_f64(q: &[f64; 5], qd: &[f64; 5]) -> TickState<f64> {
    tick(q, qd)
}

/// The same control period on plain arrays, without nalgebra: full authority, the
/// total torque clipped to `±limits`, no suspension. The baseline against which the
/// runtime's nalgebra API is measured (BENCHMARKS.md: host and Cortex-M4F), and a
/// cross-check of its arithmetic. Gains are the generated `cass5::lqr` constants.
pub fn balance_step_arrays<T: Real>(q: &[T; 5], qd: &[T; 5], limits: &[T; 5]) -> [T; 5] {
    let g = cass5::Model::<T>::new().gravity(q);
    let mut tau = [T::zero(); 5];
    for i in 0..5 {
        let mut u = g[i];
        for j in 0..5 {
            u -= T::lit(cass5::lqr::SPLIT_STIFFNESS[i][j]) * q[j]
                + T::lit(cass5::lqr::KD[i][j]) * qd[j];
        }
        tau[i] = u.clamp_to(-limits[i], limits[i]);
    }
    tau
}

/// [`balance_step_arrays`] in `f32`, a symbol of its own for the instruction counts.
#[no_mangle]
#[inline(never)]
pub fn exodyn_balance_step_arrays_f32(q: &[f32; 5], qd: &[f32; 5], limits: &[f32; 5]) -> [f32; 5] {
    balance_step_arrays(q, qd, limits)
}

/// The feedback law's linear algebra alone, `S e_q + D e_qd` (5×5), with nalgebra's
/// fixed-size types: half of the nalgebra-against-arrays measurement (BENCHMARKS.md).
#[no_mangle]
#[inline(never)]
pub fn exodyn_law_nalgebra_f32(
    s: &Matrix<f32, 5, 5>,
    d: &Matrix<f32, 5, 5>,
    e_q: &Vector<f32, 5>,
    e_qd: &Vector<f32, 5>,
) -> Vector<f32, 5> {
    s * e_q + d * e_qd
}

/// The same on plain row-major arrays: the other half.
#[no_mangle]
#[inline(never)]
pub fn exodyn_law_arrays_f32(
    s: &[[f32; 5]; 5],
    d: &[[f32; 5]; 5],
    e_q: &[f32; 5],
    e_qd: &[f32; 5],
) -> [f32; 5] {
    core::array::from_fn(|i| (0..5).map(|j| s[i][j] * e_q[j] + d[i][j] * e_qd[j]).sum())
}

#[cfg(test)]
mod tests {
    use super::*;
    use exodyn_runtime::control::{BalanceGains, BalanceInput};
    use exodyn_runtime::LqrDesign;

    #[test]
    fn f32_and_f64_ticks_agree() {
        for q in [
            [0.0; 5],
            [0.1, -0.2, 0.3, 0.05, -0.4],
            [-0.3, 0.5, -1.0, 0.2, 0.8],
        ] {
            let qd = [0.2, -0.1, 0.4, 0.0, 0.3];
            let a = tick_f64(&q, &qd);
            let b = tick_f32(&q.map(|x| x as f32), &qd.map(|x| x as f32));
            for i in 0..5 {
                // f32 rounding relative to the largest entry (tens of N·m, kg·m²).
                assert!((a.bias[i] - f64::from(b.bias[i])).abs() < 1e-3, "{q:?}");
                for j in 0..5 {
                    assert!((a.mass_matrix[i][j] - f64::from(b.mass_matrix[i][j])).abs() < 1e-4);
                }
            }
            let g = gravity_compensation_f64(&q);
            let g32 = gravity_compensation_f32(&q.map(|x| x as f32));
            for i in 0..5 {
                assert!((g[i] - f64::from(g32[i])).abs() < 1e-3);
            }
        }
        // Upright and at rest: the centre of mass is above the feet.
        let s = tick_f64(&[0.0; 5], &[0.0; 5]);
        assert!(s.com[0].abs() < 1e-12 && s.com[1].abs() < 1e-12 && s.com[2] > 0.8);
        let qdd = forward_dynamics_f32(&[0.0; 5], &[0.0; 5], &[0.0; 5]).expect("finite");
        assert_eq!(
            forward_dynamics_f32(&[f32::NAN; 5], &[0.0; 5], &[0.0; 5]),
            None
        );
        assert!(
            qdd.iter().all(|a| a.abs() < 1e-5),
            "upright is an equilibrium: {qdd:?}"
        );
    }

    /// The f32 controller closes the loop around the f64 plant as the f64 controller
    /// does: from a 2° forward lean both return upright along the same path.
    #[test]
    fn f32_controller_tracks_the_f64_one_in_closed_loop() {
        use exodyn_runtime::control::BalanceController;
        let plant = cass5::Model::<f64>::new();
        let gains = BalanceGains::from_lqr(&plant.lqr_split_stiffness(), &plant.lqr_kd());
        let mut c64 = BalanceController::new(cass5::Model::<f64>::new(), gains);
        let mut c32 = balance_controller_f32(1000.0);
        let lean = 2.0f64.to_radians();
        let (mut x64, mut x32) = (
            ([0.0, lean, 0.0, 0.0, 0.0], [0.0; 5]),
            ([0.0, lean, 0.0, 0.0, 0.0], [0.0; 5]),
        );
        let dt = 1e-3;
        let mut worst = 0.0f64;
        // Semi-implicit Euler at 1 kHz is enough to compare the two controllers.
        let step = |x: &mut ([f64; 5], [f64; 5]), tau: [f64; 5]| {
            let a = plant.forward_dynamics(&x.0, &x.1, &tau).expect("finite");
            for ((q, v), a) in x.0.iter_mut().zip(x.1.iter_mut()).zip(a) {
                *v += dt * a;
                *q += dt * *v;
            }
        };
        for _ in 0..3000 {
            let t64: [f64; 5] = c64
                .step(&BalanceInput::upright(
                    Vector::from(x64.0),
                    Vector::from(x64.1),
                ))
                .total
                .into();
            let out = exodyn_balance_step_f32(
                &mut c32,
                &x32.0.map(|v| v as f32),
                &x32.1.map(|v| v as f32),
            );
            assert!(out.fault.is_none());
            let t32: [f32; 5] = out.total.into();
            step(&mut x64, t64);
            step(&mut x32, t32.map(f64::from));
            for i in 0..5 {
                worst = worst.max((x64.0[i] - x32.0[i]).abs());
            }
        }
        // Measured: 1.4e-8 rad.
        assert!(worst < 1e-6, "f32 and f64 paths differ by {worst} rad");
        assert!(
            x64.0.iter().all(|v| v.abs() < 0.2 * lean),
            "not upright: {:?}",
            x64.0
        );
        let nan = exodyn_balance_step_f32(&mut c32, &[f32::NAN; 5], &[0.0; 5]);
        assert!(nan.fault.is_some() && nan.total.iter().all(|t| *t == 0.0));
    }

    /// The nalgebra controller and the plain-array law agree (to f32 rounding), clipped
    /// or not.
    #[test]
    fn nalgebra_and_array_laws_agree() {
        let mut c = balance_controller_f32(13.0);
        for k in 0..50 {
            let x = (k as f32 - 25.0) * 0.004;
            let q = [0.3 * x, x, -0.5 * x, 0.2 * x, 0.7 * x];
            let qd = [x, -2.0 * x, 0.5 * x, 0.0, 3.0 * x];
            let a: [f32; 5] = exodyn_balance_step_f32(&mut c, &q, &qd).total.into();
            let b = exodyn_balance_step_arrays_f32(&q, &qd, &[26.0; 5]);
            for i in 0..5 {
                assert!(
                    (a[i] - b[i]).abs() <= 1e-4 * (1.0 + a[i].abs()),
                    "{k} {i}: {a:?} {b:?}"
                );
            }
        }
    }

    #[test]
    fn nalgebra_and_array_products_agree() {
        let s: [[f32; 5]; 5] =
            core::array::from_fn(|i| core::array::from_fn(|j| (i * 5 + j) as f32 - 12.0));
        let d: [[f32; 5]; 5] =
            core::array::from_fn(|i| core::array::from_fn(|j| 0.5 * (i as f32 - j as f32)));
        let (e, ed) = ([0.1, -0.2, 0.3, 0.0, 0.5], [1.0, 0.0, -1.0, 2.0, 0.25]);
        let a = exodyn_law_nalgebra_f32(
            &exodyn_runtime::linalg::from_rows(&s),
            &exodyn_runtime::linalg::from_rows(&d),
            &Vector::from(e),
            &Vector::from(ed),
        );
        let b = exodyn_law_arrays_f32(&s, &d, &e, &ed);
        for i in 0..5 {
            assert!((a[i] - b[i]).abs() < 1e-5, "{a:?} {b:?}");
        }
    }
}
