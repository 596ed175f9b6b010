//! Generated code and the runtime's controllers never allocate: a counting global
//! allocator sees no allocation across every generated call of the Cass models and a
//! thousand balance-controller steps (pushes, saturation, faults) and aquatic-emulator
//! ticks (Kong) and EKF steps, in f64 and f32.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use exodyn_generated::{cass12_fixed, cass5_fixed};
use exodyn_runtime::control::{
    Authority, BalanceController, BalanceGains, BalanceInput, FaultResponse, Saturation,
    SaturationScope,
};
use exodyn_runtime::linalg::{Scalar, Vector};
use exodyn_runtime::{CentreOfMass, Energy, LqrDesign, Real, RigidBodyDynamics};

struct Counting;

thread_local! {
    /// Allocations made by this thread while counting (other test threads allocate too).
    static COUNT: Cell<Option<usize>> = const { Cell::new(None) };
}

// SAFETY: forwards to the system allocator unchanged; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: the thread-local may be gone while the thread shuts down.
        let _ = COUNT.try_with(|c| c.set(c.get().map(|n| n + 1)));
        // SAFETY: the caller upholds `alloc`'s contract, which `System` shares.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// `f`'s result and the number of allocations this thread made while it ran.
fn counting<R>(f: impl FnOnce() -> R) -> (R, usize) {
    COUNT.with(|c| c.set(Some(0)));
    let r = f();
    let n = COUNT.with(|c| c.take()).unwrap_or(0);
    (r, n)
}

macro_rules! every_call {
    ($module:ident, $n:literal, $t:ty) => {{
        let sys = $module::Model::<$t>::new();
        let q: [$t; $n] = core::array::from_fn(|i| 0.1 * i as $t);
        let qd: [$t; $n] = [0.2; $n];
        let mut sink: $t = 0.0;
        let tau = sys.inverse_dynamics(&q, &qd, &qd);
        sink += sys.mass_matrix(&q)[0][0] + sys.coriolis(&q, &qd)[0] + sys.gravity(&q)[0];
        sink += sys.nonlinear_effects(&q, &qd)[0]
            + sys.forward_dynamics(&q, &qd, &tau).map_or(0.0, |a| a[0]);
        sink += sys.centre_of_mass(&q)[2] + sys.com_jacobian(&q)[0][0] + sys.total_mass();
        sink += sys.kinetic_energy(&q, &qd) + sys.potential_energy(&q);
        sink += $module::coriolis_matrix(&q, &qd)[0][0];
        let (mut m, mut b) = ([[0.0; $n]; $n], [0.0; $n]);
        $module::mass_matrix_and_bias(&q, &qd, &mut m, &mut b);
        sink += m[0][0] + b[0];
        $module::linearisation(&mut m, &mut [[0.0; $n]; $n]);
        sink += m[0][0];
        let mut cass_b = [[0.0; $n * ($n - 1) / 2]; $n];
        $module::cass_form(&q, &mut m, &mut cass_b, &mut [[0.0; $n]; $n], &mut b);
        sink += cass_b[0][0] + b[0];
        sink
    }};
}

#[test]
fn generated_calls_do_not_allocate() {
    let ((a, b, c, d), allocations) = counting(|| {
        (
            every_call!(cass5_fixed, 5, f64),
            every_call!(cass12_fixed, 12, f64),
            every_call!(cass5_fixed, 5, f32),
            every_call!(cass12_fixed, 12, f32),
        )
    });
    assert!(a.is_finite() && b.is_finite() && c.is_finite() && d.is_finite());
    assert_eq!(allocations, 0, "generated code allocated");
}

#[test]
fn the_counter_counts() {
    let (v, allocations) = counting(|| vec![1u8; 16]);
    assert_eq!((v.len(), allocations), (16, 1));
}

/// A thousand control periods of the balance controller on the thesis's model: upright,
/// pushed (suspended), saturated, at low authority, and fed a NaN; returns a checksum.
fn balance_steps<T: Scalar>() -> T {
    let model = cass5_fixed::Model::<T>::new();
    let gains = BalanceGains::<T, 5>::from_lqr(&model.lqr_split_stiffness(), &model.lqr_kd());
    let mut c = BalanceController::new(model, gains);
    let mut sum = <T as Real>::zero();
    for tick in 0..1000u32 {
        match tick {
            100 => c.suspend(100),
            300 => c.set_saturation(Some(Saturation::per_leg(
                SaturationScope::Total,
                T::lit(7.0),
                &[2; 5],
            ))),
            500 => c.set_authority(Authority::feedback(T::lit(0.3))),
            700 => c.set_fault_response(FaultResponse::GravityOnly),
            _ => {}
        }
        let x = T::lit(0.01) * T::lit(f64::from(tick % 17));
        let mut q = Vector::<T, 5>::repeat(x);
        if tick % 97 == 0 {
            q[2] = T::lit(f64::NAN);
        }
        let out = c.step(&BalanceInput::upright(q, Vector::repeat(x)));
        if Real::is_finite(out.total[1]) {
            sum += out.total[1];
        }
    }
    sum
}

#[test]
fn balance_controller_steps_do_not_allocate() {
    let ((a, b), allocations) = counting(|| (balance_steps::<f64>(), balance_steps::<f32>()));
    assert!(a.is_finite() && b.is_finite());
    assert_eq!(allocations, 0, "the controller allocated");
}

/// A thousand aquatic-emulator ticks for both legs (Kong): sitting, standing, walking
/// contacts, both drag modes, an immersion change, a NaN and an out-of-range angle.
fn aquatic_ticks<T: Real>() -> T {
    use exodyn_generated::kong7;
    use exodyn_runtime::aquatic::{
        AquaticEmulator, AquaticInput, AquaticSettings, Leg, LegSensors,
    };
    use exodyn_runtime::DragMode;
    let left = Leg::<_, _, 6, 3>::new(
        kong7::swing_left::Model::<T>::new(),
        kong7::stance_left::Model::new(),
        "hat",
    );
    let right = Leg::<_, _, 6, 3>::new(
        kong7::swing_right::Model::<T>::new(),
        kong7::stance_right::Model::new(),
        "hat",
    );
    let (Ok(left), Ok(right)) = (left, right) else {
        return T::lit(f64::NAN);
    };
    let mut e = AquaticEmulator::new(left, right, AquaticSettings::for_body_weight(T::lit(736.0)));
    let mut sum = T::zero();
    for tick in 0..1000u32 {
        match tick {
            400 => e.set_drag_mode(DragMode::Published),
            600 => e.set_immersion(T::lit(0.8)),
            _ => {}
        }
        let x = T::lit(0.002 * f64::from(tick % 300));
        let mut sensors = LegSensors {
            angle: [x, T::lit(2.0) * x, T::lit(0.2) * x],
            rate: [T::one(), -T::one(), T::lit(0.5)],
            contact: T::lit(f64::from(tick % 800)),
        };
        if tick == 500 {
            sensors.rate[0] = T::lit(f64::NAN);
        }
        if tick == 501 {
            sensors.angle[1] = T::lit(4.0);
        }
        let out = e.step(&AquaticInput {
            left: sensors,
            right: sensors,
        });
        sum += out.left.command[1] + out.right.command[0];
    }
    sum
}

#[test]
fn aquatic_ticks_do_not_allocate() {
    let ((a, b), allocations) = counting(|| (aquatic_ticks::<f64>(), aquatic_ticks::<f32>()));
    assert!(a.is_finite() && b.is_finite());
    assert_eq!(allocations, 0, "the aquatic emulator allocated");
}

/// A thousand EKF steps (predict, batch and sequential updates, a mask, a NaN, a gated
/// outlier, a covariance reset) on a small nonlinear model, in f64 and f32.
fn ekf_steps<T: Scalar>() -> T {
    use exodyn_runtime::estimate::{Ekf, EkfModel};
    struct Swing;
    impl<T: Scalar> EkfModel<2, 2, 1> for SwingT<T> {
        type Real = T;
        fn f(&self, x: &[T; 2], u: &[T; 1]) -> [T; 2] {
            let dt = T::lit(0.01);
            [
                x[0] + dt * x[1],
                x[1] - dt * (T::lit(9.81) * Real::sin(x[0]) - u[0]),
            ]
        }
        fn f_jacobian(&self, x: &[T; 2], _: &[T; 1]) -> [[T; 2]; 2] {
            let dt = T::lit(0.01);
            [
                [<T as Real>::one(), dt],
                [-dt * T::lit(9.81) * Real::cos(x[0]), <T as Real>::one()],
            ]
        }
        fn h(&self, x: &[T; 2], _: &[T; 1]) -> [T; 2] {
            [Real::sin(x[0]), x[1]]
        }
        fn h_jacobian(&self, x: &[T; 2], _: &[T; 1]) -> [[T; 2]; 2] {
            [
                [Real::cos(x[0]), <T as Real>::zero()],
                [<T as Real>::zero(), <T as Real>::one()],
            ]
        }
    }
    struct SwingT<T>(Swing, std::marker::PhantomData<T>);
    let m = SwingT::<T>(Swing, std::marker::PhantomData);
    let mut e = Ekf::<T, 2, 2>::diagonal(
        [T::lit(0.3), <T as Real>::zero()],
        [T::lit(0.1); 2],
        [T::lit(1e-5); 2],
        [T::lit(1e-3); 2],
    );
    e.set_gate(Some(T::lit(20.0)));
    let mut sum = <T as Real>::zero();
    for tick in 0..1000u32 {
        let t = T::lit(0.01 * f64::from(tick));
        let mut z = [T::lit(0.3) * Real::cos(t), T::lit(-0.3) * Real::sin(t)];
        if tick % 97 == 0 {
            z[1] = T::lit(f64::NAN);
        }
        if tick == 500 {
            z[0] = T::lit(50.0);
        }
        e.predict(&m, &[<T as Real>::zero()]);
        if tick % 2 == 0 {
            e.update_batch(&m, &z, &[<T as Real>::zero()], &[true, tick % 5 != 0]);
        } else {
            e.update_sequential(&m, &z, &[<T as Real>::zero()], &[true; 2]);
        }
        sum += e.state()[0];
    }
    sum
}

#[test]
fn ekf_steps_do_not_allocate() {
    let ((a, b), allocations) = counting(|| (ekf_steps::<f64>(), ekf_steps::<f32>()));
    assert!(Real::is_finite(a) && Real::is_finite(b));
    assert_eq!(allocations, 0, "the EKF allocated");
}
