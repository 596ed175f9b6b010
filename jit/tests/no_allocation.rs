//! The run-time plants allocate nothing per call: a counting global allocator sees no
//! allocation across every model-trait method of a compiled cass5 plant, a thousand
//! balance-controller steps on it (pushes, saturation, authority, a NaN), a thousand
//! aquatic-emulator ticks on kong7's compiled sub-models, and a thousand EKF steps on the
//! compiled PDRAMA filter.
//!
//! These are the calls the simulator makes a million times a run, in a `std` crate that
//! could allocate. The runtime and the generated code need no such test: they are
//! `no_std` without `alloc`, so they cannot allocate (the Cortex-M4F images link without
//! an allocator).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use exodyn_codegen::description;
use exodyn_jit::plant::{JitModel, JitPlant};
use exodyn_jit::system::JitSystem;
use exodyn_runtime::aquatic::{AquaticEmulator, AquaticInput, AquaticSettings, Leg, LegSensors};
use exodyn_runtime::control::{
    Authority, BalanceController, BalanceGains, BalanceInput, FaultResponse, Saturation,
    SaturationScope,
};
use exodyn_runtime::estimate::Ekf;
use exodyn_runtime::linalg::Vector;
use exodyn_runtime::{
    CentreOfMass, DragMode, Energy, Kinematics, Linearisation, LqrDesign, RigidBodyDynamics,
};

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

fn path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel)
}

fn model(name: &str) -> description::Model {
    description::load(&path(&format!("descriptions/models/{name}.yaml")), None)
        .unwrap_or_else(|d| panic!("{d}"))
        .model
}

fn cass5() -> JitPlant<5> {
    Arc::new(JitModel::new(&model("cass5")).expect("compiles"))
        .plant::<5>()
        .expect("five degrees of freedom")
}

#[test]
fn the_counter_counts() {
    let (v, allocations) = counting(|| vec![1u8; 16]);
    assert_eq!((v.len(), allocations), (16, 1));
}

#[test]
fn every_trait_method_of_a_run_time_plant_allocates_nothing() {
    let p = cass5();
    let q: [f64; 5] = core::array::from_fn(|i| 0.1 * i as f64);
    let qd = [0.2; 5];
    let (sum, allocations) = counting(|| {
        let tau = p.inverse_dynamics(&q, &qd, &qd);
        let mut s = p.mass_matrix(&q)[0][0] + p.coriolis(&q, &qd)[0] + p.gravity(&q)[0];
        s += p.nonlinear_effects(&q, &qd)[0] + p.mass_matrix_and_bias(&q, &qd).1[0];
        s += p.forward_dynamics(&q, &qd, &tau).map_or(f64::NAN, |a| a[0]);
        s += p.centre_of_mass(&q)[2] + p.com_jacobian(&q)[0][0] + p.total_mass();
        s += p.kinetic_energy(&q, &qd) + p.potential_energy(&q);
        s += p.linearised_mass_matrix()[0][0] + p.gravity_stiffness()[0][0];
        s += p.lqr_kd()[0][0] + p.lqr_split_stiffness()[0][0];
        for k in 0..p.frame_names().len() {
            s += p.frame_pose(k, &q).map_or(f64::NAN, |f| f[2][3]);
        }
        for k in 0..p.jacobian_frame_names().len() {
            s += p.frame_jacobian(k, &q).map_or(f64::NAN, |j| j[0][0]);
        }
        s
    });
    assert!(sum.is_finite(), "{sum}");
    assert_eq!(allocations, 0, "the run-time plant allocated");
}

#[test]
fn balance_controller_steps_on_a_run_time_plant_allocate_nothing() {
    let p = cass5();
    let gains = BalanceGains::<f64, 5>::from_lqr(&p.lqr_split_stiffness(), &p.lqr_kd());
    let mut c = BalanceController::new(p, gains);
    let (sum, allocations) = counting(|| {
        let mut sum = 0.0;
        for tick in 0..1000u32 {
            match tick {
                100 => c.suspend(100),
                300 => c.set_saturation(Some(Saturation::per_leg(
                    SaturationScope::Total,
                    7.0,
                    &[2; 5],
                ))),
                500 => c.set_authority(Authority::feedback(0.3)),
                700 => c.set_fault_response(FaultResponse::GravityOnly),
                _ => {}
            }
            let x = 0.01 * f64::from(tick % 17);
            let mut q = Vector::<f64, 5>::repeat(x);
            if tick % 97 == 0 {
                q[2] = f64::NAN;
            }
            let out = c.step(&BalanceInput::upright(q, Vector::repeat(x)));
            if out.total[1].is_finite() {
                sum += out.total[1];
            }
        }
        sum
    });
    assert!(sum.is_finite());
    assert_eq!(
        allocations, 0,
        "the controller on a run-time plant allocated"
    );
}

#[test]
fn aquatic_ticks_on_run_time_sub_models_allocate_nothing() {
    let kong = model("kong7");
    let hydro = kong.hydro.as_ref().expect("kong7 has hydrodynamics");
    let sub = |name: &str| -> Arc<JitModel> {
        let spec = hydro
            .sub_models
            .iter()
            .find(|s| s.name == name)
            .expect(name);
        let m = kong.sub_model(spec).expect("sub-model");
        Arc::new(JitModel::new(&m).expect("compiles"))
    };
    let leg = |side: &str| {
        let swing = sub(&format!("swing_{side}")).plant::<6>().expect("6 dof");
        let stance = sub(&format!("stance_{side}")).plant::<3>().expect("3 dof");
        Leg::<_, _, 6, 3>::new(swing, stance, "hat").expect("the legs assemble")
    };
    let mut e = AquaticEmulator::new(
        leg("left"),
        leg("right"),
        AquaticSettings::for_body_weight(736.0),
    );
    let (sum, allocations) = counting(|| {
        let mut sum = 0.0;
        for tick in 0..1000u32 {
            match tick {
                400 => e.set_drag_mode(DragMode::Published),
                600 => e.set_immersion(0.8),
                _ => {}
            }
            let x = 0.002 * f64::from(tick % 300);
            let mut sensors = LegSensors {
                angle: [x, 2.0 * x, 0.2 * x],
                rate: [1.0, -1.0, 0.5],
                contact: f64::from(tick % 800),
            };
            if tick == 500 {
                sensors.rate[0] = f64::NAN;
            }
            let out = e.step(&AquaticInput {
                left: sensors,
                right: sensors,
            });
            sum += out.left.command[1] + out.right.command[0];
        }
        sum
    });
    assert!(sum.is_finite());
    assert_eq!(
        allocations, 0,
        "the aquatic emulator on run-time plants allocated"
    );
}

#[test]
fn ekf_steps_on_a_run_time_filter_allocate_nothing() {
    let system = description::load_system(&path("descriptions/systems/pdrama.yaml"))
        .unwrap_or_else(|d| panic!("{d}"));
    let m = JitSystem::<7, 9, 6>::new(&system).expect("compiles");
    let mut e = Ekf::<f64, 7, 9>::diagonal([0.0; 7], [0.01; 7], [1e-6; 7], [1e-2; 9]);
    e.set_gate(Some(50.0));
    let u = [0.0; 6];
    let (sum, allocations) = counting(|| {
        let mut sum = 0.0;
        for tick in 0..1000u32 {
            let t = 0.001 * f64::from(tick);
            let mut z = [0.01 * t.sin(); 9];
            if tick % 97 == 0 {
                z[3] = f64::NAN;
            }
            assert!(e.predict(&m, &u));
            if tick % 2 == 0 {
                e.update_batch(&m, &z, &u, &[true; 9]);
            } else {
                e.update_sequential(&m, &z, &u, &[true; 9]);
            }
            sum += e.state()[0];
        }
        sum
    });
    assert!(sum.is_finite(), "{sum}");
    assert_eq!(allocations, 0, "the EKF on a run-time filter allocated");
}
