//! The project's three controllers on its shipped models, and the firmware loops that run
//! them behind the runtime's safety supervisor: what the Cortex-M4F image (`firmware/`)
//! and the C ABI (`ffi/`) link, so both run the same code. `no_std`, no heap, no panic,
//! `f32` or `f64`.
//!
//! - The thesis's balance controller on the generated `cass5` model
//!   ([`balance_controller`], [`exodyn_balance_step_f32`], one call per 1 kHz period).
//! - Kong's aquatic-therapy emulator for both legs on the generated sub-models of
//!   `kong7` ([`aquatic_emulator`], [`exodyn_aquatic_tick_f32`], one call per 1 ms tick).
//! - Kamnik's PDRAMA extended Kalman filter on the generated `pdrama` system
//!   ([`pdrama_filter`], [`exodyn_pdrama_step_f32`], one call per 0.5 ms).
//! - [`loops`]: the [`loops::Board`] hardware-abstraction trait, the [`loops::Loop`]
//!   trait and the three as supervised loops, one `tick` per period.
#![no_std]
#![deny(missing_docs)]

pub mod loops;

use exodyn_generated::{cass5, kong7, pdrama};
use exodyn_runtime::aquatic::{
    AquaticEmulator, AquaticInput, AquaticOutput, AquaticSettings, Leg, LegError,
};
use exodyn_runtime::control::{
    BalanceController, BalanceGains, BalanceInput, BalanceOutput, Saturation, SaturationScope,
};
use exodyn_runtime::estimate::Ekf;
use exodyn_runtime::linalg::Vector;
use exodyn_runtime::{LqrDesign, Real};

/// The thesis's balance controller (Cass 2008, §4.3) on the generated model of its
/// patient, in `f32` as a Cortex-M4F runs it.
pub type BalanceF32 = BalanceController<cass5::Model<f32>, 5>;

/// The controller with the generated LQR gains (`cass5::lqr`, the thesis's weights),
/// full authority, and each actuator limited to `tau_max` N·m on the total torque, two
/// actuators (one per leg) on every merged joint (E60's default reading).
pub fn balance_controller<T: exodyn_runtime::linalg::Scalar>(
    tau_max: T,
) -> BalanceController<cass5::Model<T>, 5> {
    let model = cass5::Model::<T>::new();
    let gains = BalanceGains::from_lqr(&model.lqr_split_stiffness(), &model.lqr_kd());
    let mut c = BalanceController::new(model, gains);
    c.set_saturation(Some(Saturation::per_leg(
        SaturationScope::Total,
        tau_max,
        &[2; 5],
    )));
    c
}

/// [`balance_controller`] in `f32`, as a Cortex-M4F runs it.
pub fn balance_controller_f32(tau_max: f32) -> BalanceF32 {
    balance_controller(tau_max)
}

/// One control period of the firmware's loop (1 kHz): the measured joint angles and
/// rates in, the torques out (controller and gravity compensation apart, the applied
/// torque after saturation, a fault flag for non-finite input). Holds upright.
#[no_mangle]
#[inline(never)]
pub fn exodyn_balance_step_f32(
    controller: &mut BalanceF32,
    q: &[f32; 5],
    qd: &[f32; 5],
) -> BalanceOutput<f32, 5> {
    controller.step(&BalanceInput::upright(Vector::from(*q), Vector::from(*qd)))
}

/// The left leg of `kong7`: its generated swing and stance sub-models.
pub type KongLeftLeg<T> = Leg<kong7::swing_left::Model<T>, kong7::stance_left::Model<T>, 6, 3>;
/// The right leg of `kong7`.
pub type KongRightLeg<T> = Leg<kong7::swing_right::Model<T>, kong7::stance_right::Model<T>, 6, 3>;
/// Kong's emulator for both legs of `kong7`.
pub type AquaticF32 = AquaticEmulator<KongLeftLeg<f32>, KongRightLeg<f32>>;

/// The emulator of both legs of `kong7` (the 75 kg, 1.75 m default patient) with Kong's
/// actuated setting (`β_b = 0.3`, exact drag, ideal actuators; see
/// [`AquaticSettings::for_body_weight`]).
///
/// # Errors
/// [`LegError`] if the generated sub-models did not fit together (they do).
pub fn aquatic_emulator<T: Real>(
) -> Result<AquaticEmulator<KongLeftLeg<T>, KongRightLeg<T>>, LegError> {
    let left = Leg::new(
        kong7::swing_left::Model::new(),
        kong7::stance_left::Model::new(),
        "hat",
    )?;
    let right = Leg::new(
        kong7::swing_right::Model::new(),
        kong7::stance_right::Model::new(),
        "hat",
    )?;
    let weight = kong7::total_mass::<T>() * T::lit(9.81);
    Ok(AquaticEmulator::new(
        left,
        right,
        AquaticSettings::for_body_weight(weight),
    ))
}

/// One 1 ms tick of the aquatic-therapy loop for both legs (Kong S22): joint angles,
/// rates and contact forces in, motor commands out.
#[no_mangle]
#[inline(never)]
pub fn exodyn_aquatic_tick_f32(
    emulator: &mut AquaticF32,
    input: &AquaticInput<f32>,
) -> AquaticOutput<f32> {
    emulator.step(input)
}

/// Kamnik's PDRAMA filter: 7 states, 9 measurements.
pub type PdramaEkf<T> = Ekf<T, 7, 9>;

/// The PDRAMA filter at rest (HAT upright, no support force) with our placeholder tuning
/// (the paper gives none, SEEDS E33): process noise small on the integrated angle and
/// rate, larger on the accelerations and the support force; measurement noise of a MEMS
/// gyroscope and accelerometers and of inverse-dynamics loads (2 N, 0.5 N·m).
pub fn pdrama_filter<T: exodyn_runtime::linalg::Scalar>() -> PdramaEkf<T> {
    let lit = |v: [f64; 7]| v.map(T::lit);
    Ekf::diagonal(
        lit([0.0; 7]),
        lit([0.01, 0.01, 1.0, 1.0, 1.0, 1e4, 1e4]),
        lit([1e-9, 1e-7, 1e-2, 1e-2, 1e-2, 1e-1, 1e-1]),
        [1e-4, 2.5e-3, 2.5e-3, 4.0, 4.0, 4.0, 4.0, 0.25, 0.25].map(T::lit),
    )
}

/// One 0.5 ms step of the PDRAMA filter (Kamnik S29–S31): predict with the measured
/// shoulder and hip loads `u`, update with the nine measurements `z` (all present) one
/// at a time (`R` is diagonal, so this equals the batch update in exact arithmetic, at
/// less than half its cost on the Cortex-M4F: BENCHMARKS.md); returns the estimated support
/// force `(f_y, f_z)` (N), the robot's force reference.
#[no_mangle]
#[inline(never)]
pub fn exodyn_pdrama_step_f32(filter: &mut PdramaEkf<f32>, z: &[f32; 9], u: &[f32; 6]) -> [f32; 2] {
    let system = pdrama::System::<f32>::new();
    // A refused time update keeps the estimate; the filter's stats count it.
    let _ = filter.predict(&system, u);
    filter.update_sequential(&system, z, u, &[true; 9]);
    let x = filter.state();
    [x[5], x[6]]
}
