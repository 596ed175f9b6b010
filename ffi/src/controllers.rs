//! The three controllers of the firmware, in `f32`, behind opaque states the caller
//! allocates: the balance controller on `cass5` (1 kHz), Kong's aquatic emulator for
//! both legs of `kong7` (1 kHz), Kamnik's PDRAMA filter (2 kHz). Each step is the
//! `exodyn-kit` function the no-panic firmware image links
//! ([`exodyn_kit::exodyn_balance_step_f32`], …), so the C ABI runs the same code.

use core::mem::{align_of, needs_drop, size_of, MaybeUninit};

use exodyn_kit::{
    aquatic_emulator, balance_controller_f32, exodyn_aquatic_tick_f32, exodyn_balance_step_f32,
    exodyn_pdrama_step_f32, pdrama_filter, AquaticF32, BalanceF32, PdramaEkf,
};
use exodyn_runtime::aquatic::{AquaticFault, AquaticInput, LegSensors};
use exodyn_runtime::control::Fault;
use exodyn_runtime::DragMode;

use crate::buffer::{finite, input, output, status};
use crate::ExodynStatus::{
    self, EXODYN_BAD_VALUE, EXODYN_INTERNAL, EXODYN_MISALIGNED, EXODYN_NOT_FINITE,
    EXODYN_NOT_INITIALISED, EXODYN_NULL_POINTER, EXODYN_OUT_OF_RANGE,
};

// The states' sizes are the same on every target (the header has one value), with room
// for the controllers to grow: a state too small for its controller fails the build.
// Measured (x86_64 and thumbv7em): 288, 600 and 1120 bytes with the marker; the
// supervised loops' (`supervised.rs`) 632, 1024 and 1464.

/// Size of `ExodynBalance` in 64-bit words.
pub const EXODYN_BALANCE_WORDS: usize = 64;
/// Size of `ExodynAquatic` in 64-bit words.
pub const EXODYN_AQUATIC_WORDS: usize = 128;
/// Size of `ExodynPdrama` in 64-bit words.
pub const EXODYN_PDRAMA_WORDS: usize = 256;

/// Joints of the balance controller (`cass5`: ankle coronal, ankle sagittal, knee, hip
/// coronal, hip sagittal): the length of its angles, rates and torques.
pub const EXODYN_BALANCE_JOINTS: usize = 5;
/// Sensor values per leg of the aquatic emulator: hip, knee, ankle angles (rad,
/// flexion and dorsiflexion positive), the same joints' rates (rad/s), the foot's
/// summed contact force (N).
pub const EXODYN_AQUATIC_LEG_SENSORS: usize = 7;
/// Motor commands of one aquatic tick: left hip, knee, ankle, then right.
pub const EXODYN_AQUATIC_COMMANDS: usize = 6;
/// The aquatic emulator's exact drag law (the default: it never adds energy).
pub const EXODYN_DRAG_EXACT: i32 = 0;
/// Kong's published drag recursion (to reproduce the paper's figures).
pub const EXODYN_DRAG_PUBLISHED: i32 = 1;
/// Measurements of the PDRAMA filter, in its system's order (`pdrama.yaml`).
pub const EXODYN_PDRAMA_MEASUREMENTS: usize = 9;
/// Inputs of the PDRAMA filter: the measured shoulder and hip loads.
pub const EXODYN_PDRAMA_INPUTS: usize = 6;
/// States of the PDRAMA filter; the last two are the support force `(f_y, f_z)` (N).
pub const EXODYN_PDRAMA_STATES: usize = 7;
/// The support-force estimate the PDRAMA step writes: `(f_y, f_z)` (N).
pub const EXODYN_PDRAMA_SUPPORT: usize = 2;

/// Opaque state of the balance controller: allocate it (statically is best), pass it to
/// `exodyn_balance_init`, then to `exodyn_balance_step` once per control period.
/// Its contents are private.
#[repr(C)]
pub struct ExodynBalance {
    _opaque: [u64; EXODYN_BALANCE_WORDS],
}

/// Opaque state of the aquatic emulator (both legs of `kong7`): `exodyn_aquatic_init`,
/// then `exodyn_aquatic_tick` every 1 ms tick.
#[repr(C)]
pub struct ExodynAquatic {
    _opaque: [u64; EXODYN_AQUATIC_WORDS],
}

/// Opaque state of the PDRAMA extended Kalman filter: `exodyn_pdrama_init`, then
/// `exodyn_pdrama_step` every 0.5 ms.
#[repr(C)]
pub struct ExodynPdrama {
    _opaque: [u64; EXODYN_PDRAMA_WORDS],
}

/// What an opaque state holds: its marker word, then the Rust value.
#[repr(C)]
pub(crate) struct Slot<T> {
    marker: u64,
    value: MaybeUninit<T>,
}

/// An opaque state and the Rust value inside it.
pub(crate) trait Opaque: Sized {
    /// The controller.
    type Inner;
    /// The marker `_init` writes last; one per type, so that one controller's state is
    /// not taken for another's.
    const MARKER: u64;
    /// The layout holds: the slot fits, is no more aligned than the struct, and
    /// overwriting it without dropping loses nothing.
    const FITS: () = assert!(
        size_of::<Slot<Self::Inner>>() <= size_of::<Self>()
            && align_of::<Slot<Self::Inner>>() <= align_of::<Self>()
            && !needs_drop::<Self::Inner>()
    );
}

impl Opaque for ExodynBalance {
    type Inner = BalanceF32;
    const MARKER: u64 = u64::from_le_bytes(*b"exoBAL\x01\x5a");
}

impl Opaque for ExodynAquatic {
    type Inner = AquaticF32;
    const MARKER: u64 = u64::from_le_bytes(*b"exoAQU\x01\x5a");
}

impl Opaque for ExodynPdrama {
    type Inner = PdramaEkf<f32>;
    const MARKER: u64 = u64::from_le_bytes(*b"exoPDR\x01\x5a");
}

// Evaluated at compile time for this target: a state too small fails the build.
const _: () = {
    let () = <ExodynBalance as Opaque>::FITS;
    let () = <ExodynAquatic as Opaque>::FITS;
    let () = <ExodynPdrama as Opaque>::FITS;
};

/// The slot behind a state pointer, checked for null and alignment.
fn slot_ptr<S: Opaque>(state: *mut S) -> Result<*mut Slot<S::Inner>, ExodynStatus> {
    if state.is_null() {
        return Err(EXODYN_NULL_POINTER);
    }
    if !state.is_aligned() {
        return Err(EXODYN_MISALIGNED);
    }
    Ok(state.cast())
}

/// Initialises the state behind `state` with `make()`'s value, marker last.
///
/// # Safety
/// A non-null `state` points to a writable `S`.
pub(crate) unsafe fn init<S: Opaque>(
    state: *mut S,
    make: impl FnOnce() -> Result<S::Inner, ExodynStatus>,
) -> Result<(), ExodynStatus> {
    let slot = slot_ptr(state)?;
    let value = make()?;
    // SAFETY: non-null, aligned and, by the caller's contract, `size_of::<S>()` writable
    // bytes, which hold a `Slot<S::Inner>` (`Opaque::FITS`); the old value needs no drop.
    unsafe {
        core::ptr::addr_of_mut!((*slot).value).write(MaybeUninit::new(value));
        core::ptr::addr_of_mut!((*slot).marker).write(S::MARKER);
    }
    Ok(())
}

/// The initialised controller behind `state`.
///
/// # Safety
/// A non-null `state` points to a readable and writable `S` that no other reference
/// reaches during the returned borrow.
pub(crate) unsafe fn get<'a, S: Opaque>(state: *mut S) -> Result<&'a mut S::Inner, ExodynStatus> {
    let slot = slot_ptr(state)?;
    // SAFETY: non-null, aligned, `size_of::<S>()` bytes (the caller's contract).
    let marker = unsafe { core::ptr::addr_of!((*slot).marker).read() };
    if marker != S::MARKER {
        return Err(EXODYN_NOT_INITIALISED);
    }
    // SAFETY: the marker is written only after the value (`init`), so the value is
    // initialised; exclusive by the caller's contract.
    Ok(unsafe { (*slot).value.assume_init_mut() })
}

/// Initialises the balance controller: the generated LQR gains of `cass5` (the thesis's
/// weights), full authority, the total torque of each joint clipped to `tau_max` N·m
/// per actuator, two actuators (one per leg) on every merged joint. May be called
/// again to reset it.
///
/// `EXODYN_BAD_VALUE` if `tau_max` is not a finite number above zero.
///
/// # Safety
/// A non-null `state` points to a writable `ExodynBalance`.
#[no_mangle]
pub unsafe extern "C" fn exodyn_balance_init(
    state: *mut ExodynBalance,
    tau_max: f32,
) -> ExodynStatus {
    // SAFETY: the caller's contract.
    status(unsafe {
        init(state, || {
            if tau_max.is_finite() && tau_max > 0.0 {
                Ok(balance_controller_f32(tau_max))
            } else {
                Err(EXODYN_BAD_VALUE)
            }
        })
    })
}

/// One control period of the balance controller: `q` (5 joint angles, rad) and `qd`
/// (5 rates, rad/s) in the order of `EXODYN_BALANCE_JOINTS`, the 5 torques to apply
/// (N·m, after saturation) into `tau_out`.
///
/// `EXODYN_NOT_FINITE` for a non-finite input or result: `tau_out` then holds zero
/// torques.
///
/// # Safety
/// See the crate's contract; `state` is not used concurrently.
#[no_mangle]
pub unsafe extern "C" fn exodyn_balance_step(
    state: *mut ExodynBalance,
    q: *const f32,
    q_len: usize,
    qd: *const f32,
    qd_len: usize,
    tau_out: *mut f32,
    tau_out_len: usize,
) -> ExodynStatus {
    status((|| {
        // SAFETY: the caller's contract.
        let controller = unsafe { get(state) }?;
        // SAFETY: the caller's contract.
        let (q, qd) = unsafe {
            (
                input::<_, EXODYN_BALANCE_JOINTS>(q, q_len)?,
                input::<_, EXODYN_BALANCE_JOINTS>(qd, qd_len)?,
            )
        };
        let out = output::<_, EXODYN_BALANCE_JOINTS>(tau_out, tau_out_len)?;
        let result = exodyn_balance_step_f32(controller, &q, &qd);
        // SAFETY: checked above; the caller's contract.
        unsafe { out.write(result.total.into()) };
        match result.fault {
            None => Ok(()),
            Some(Fault::NonFiniteInput | Fault::NonFiniteOutput) => Err(EXODYN_NOT_FINITE),
        }
    })())
}

/// Initialises the aquatic emulator for both legs of `kong7` (its 75 kg, 1.75 m
/// patient) with Kong's actuated setting: immersion `β_b = 0.3`, the exact drag law,
/// ideal actuators. May be called again to reset it.
///
/// # Safety
/// A non-null `state` points to a writable `ExodynAquatic`.
#[no_mangle]
pub unsafe extern "C" fn exodyn_aquatic_init(state: *mut ExodynAquatic) -> ExodynStatus {
    // SAFETY: the caller's contract.
    status(unsafe {
        init(state, || {
            aquatic_emulator::<f32>().map_err(|_| EXODYN_INTERNAL)
        })
    })
}

/// One 1 ms tick of the aquatic emulator for both legs: each leg's
/// `EXODYN_AQUATIC_LEG_SENSORS` values (hip, knee, ankle angles; their rates; the
/// contact force) in, the 6 motor commands (left hip, knee, ankle, right hip, knee,
/// ankle) into `commands_out`.
///
/// `EXODYN_NOT_FINITE` for a non-finite sensor or result, `EXODYN_OUT_OF_RANGE` for
/// an angle, rate or contact force outside its plausible range, `EXODYN_BAD_VALUE`
/// for unusable settings: `commands_out` then holds zero commands.
///
/// # Safety
/// See the crate's contract; `state` is not used concurrently.
#[no_mangle]
pub unsafe extern "C" fn exodyn_aquatic_tick(
    state: *mut ExodynAquatic,
    left: *const f32,
    left_len: usize,
    right: *const f32,
    right_len: usize,
    commands_out: *mut f32,
    commands_out_len: usize,
) -> ExodynStatus {
    status((|| {
        // SAFETY: the caller's contract.
        let emulator = unsafe { get(state) }?;
        // SAFETY: the caller's contract.
        let (left, right) = unsafe {
            (
                input::<_, EXODYN_AQUATIC_LEG_SENSORS>(left, left_len)?,
                input::<_, EXODYN_AQUATIC_LEG_SENSORS>(right, right_len)?,
            )
        };
        let out = output::<_, EXODYN_AQUATIC_COMMANDS>(commands_out, commands_out_len)?;
        let sensors = |[a0, a1, a2, r0, r1, r2, contact]: [f32; 7]| LegSensors {
            angle: [a0, a1, a2],
            rate: [r0, r1, r2],
            contact,
        };
        let input = AquaticInput {
            left: sensors(left),
            right: sensors(right),
        };
        let result = exodyn_aquatic_tick_f32(emulator, &input);
        let ([l0, l1, l2], [r0, r1, r2]) = (result.left.command, result.right.command);
        // SAFETY: checked above; the caller's contract.
        unsafe { out.write([l0, l1, l2, r0, r1, r2]) };
        match result.fault {
            None => Ok(()),
            Some(AquaticFault::NonFiniteInput | AquaticFault::NonFiniteOutput) => {
                Err(EXODYN_NOT_FINITE)
            }
            Some(
                AquaticFault::AngleOutOfRange { .. }
                | AquaticFault::RateOutOfRange { .. }
                | AquaticFault::ContactOutOfRange { .. },
            ) => Err(EXODYN_OUT_OF_RANGE),
            Some(AquaticFault::InvalidSettings) => Err(EXODYN_BAD_VALUE),
        }
    })())
}

/// Sets the aquatic emulator's immersion `β_b` (0 dry … 1 fully immersed) for the
/// following ticks; `EXODYN_BAD_VALUE` (and no change) outside `[0, 1]` or NaN.
///
/// # Safety
/// See the crate's contract; `state` is not used concurrently.
#[no_mangle]
pub unsafe extern "C" fn exodyn_aquatic_set_immersion(
    state: *mut ExodynAquatic,
    immersion: f32,
) -> ExodynStatus {
    status((|| {
        // SAFETY: the caller's contract.
        let emulator = unsafe { get(state) }?;
        if !(0.0..=1.0).contains(&immersion) {
            return Err(EXODYN_BAD_VALUE);
        }
        emulator.set_immersion(immersion);
        Ok(())
    })())
}

/// Sets the aquatic emulator's drag law for the following ticks:
/// `EXODYN_DRAG_EXACT` or `EXODYN_DRAG_PUBLISHED`; `EXODYN_BAD_VALUE` (and no
/// change) for any other value.
///
/// # Safety
/// See the crate's contract; `state` is not used concurrently.
#[no_mangle]
pub unsafe extern "C" fn exodyn_aquatic_set_drag(
    state: *mut ExodynAquatic,
    drag: i32,
) -> ExodynStatus {
    status((|| {
        // SAFETY: the caller's contract.
        let emulator = unsafe { get(state) }?;
        emulator.settings_mut().drag = match drag {
            EXODYN_DRAG_EXACT => DragMode::Exact,
            EXODYN_DRAG_PUBLISHED => DragMode::Published,
            _ => return Err(EXODYN_BAD_VALUE),
        };
        Ok(())
    })())
}

/// Initialises the PDRAMA filter at rest (HAT upright, no support force) with the
/// placeholder tuning of [`exodyn_kit::pdrama_filter`]. May be called again to
/// reset it.
///
/// # Safety
/// A non-null `state` points to a writable `ExodynPdrama`.
#[no_mangle]
pub unsafe extern "C" fn exodyn_pdrama_init(state: *mut ExodynPdrama) -> ExodynStatus {
    // SAFETY: the caller's contract.
    status(unsafe { init(state, || Ok(pdrama_filter::<f32>())) })
}

/// One 0.5 ms step of the PDRAMA filter (predict with the loads `u`, update with the
/// measurements `z`): `z` (`EXODYN_PDRAMA_MEASUREMENTS`) and `u`
/// (`EXODYN_PDRAMA_INPUTS`) in, the estimated support force `(f_y, f_z)` (N) into
/// `support_out`.
///
/// `EXODYN_NOT_FINITE` when an input is not finite: a non-finite `u` leaves the
/// filter as it was, a non-finite measurement is refused (counted by the filter) and
/// the others used; `support_out` holds the filter's estimate either way.
///
/// # Safety
/// See the crate's contract; `state` is not used concurrently.
#[no_mangle]
pub unsafe extern "C" fn exodyn_pdrama_step(
    state: *mut ExodynPdrama,
    z: *const f32,
    z_len: usize,
    u: *const f32,
    u_len: usize,
    support_out: *mut f32,
    support_out_len: usize,
) -> ExodynStatus {
    status((|| {
        // SAFETY: the caller's contract.
        let filter = unsafe { get(state) }?;
        // SAFETY: the caller's contract.
        let (z, u) = unsafe {
            (
                input::<_, EXODYN_PDRAMA_MEASUREMENTS>(z, z_len)?,
                input::<_, EXODYN_PDRAMA_INPUTS>(u, u_len)?,
            )
        };
        let out = output::<_, EXODYN_PDRAMA_SUPPORT>(support_out, support_out_len)?;
        if !finite(&u) {
            let [.., f_y, f_z] = filter.state();
            // SAFETY: checked above; the caller's contract.
            unsafe { out.write([f_y, f_z]) };
            return Err(EXODYN_NOT_FINITE);
        }
        let support = exodyn_pdrama_step_f32(filter, &z, &u);
        // SAFETY: checked above; the caller's contract.
        unsafe { out.write(support) };
        if finite(&z) {
            Ok(())
        } else {
            Err(EXODYN_NOT_FINITE)
        }
    })())
}

/// The PDRAMA filter's whole state estimate (`EXODYN_PDRAMA_STATES` values, in its
/// system's order) into `x_out`.
///
/// # Safety
/// See the crate's contract; `state` is not used concurrently.
#[no_mangle]
pub unsafe extern "C" fn exodyn_pdrama_state(
    state: *mut ExodynPdrama,
    x_out: *mut f32,
    x_out_len: usize,
) -> ExodynStatus {
    status((|| {
        // SAFETY: the caller's contract.
        let filter = unsafe { get(state) }?;
        let out = output::<_, EXODYN_PDRAMA_STATES>(x_out, x_out_len)?;
        // SAFETY: checked above; the caller's contract.
        unsafe { out.write(filter.state()) };
        Ok(())
    })())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// How much room each state leaves (run with `--nocapture` to see the sizes).
    #[test]
    fn states_have_room() {
        for (name, inner, outer) in [
            (
                "balance",
                size_of::<Slot<BalanceF32>>(),
                size_of::<ExodynBalance>(),
            ),
            (
                "aquatic",
                size_of::<Slot<AquaticF32>>(),
                size_of::<ExodynAquatic>(),
            ),
            (
                "pdrama",
                size_of::<Slot<PdramaEkf<f32>>>(),
                size_of::<ExodynPdrama>(),
            ),
            (
                "balance loop",
                size_of::<Slot<<crate::ExodynBalanceLoop as Opaque>::Inner>>(),
                size_of::<crate::ExodynBalanceLoop>(),
            ),
            (
                "aquatic loop",
                size_of::<Slot<<crate::ExodynAquaticLoop as Opaque>::Inner>>(),
                size_of::<crate::ExodynAquaticLoop>(),
            ),
            (
                "pdrama loop",
                size_of::<Slot<<crate::ExodynPdramaLoop as Opaque>::Inner>>(),
                size_of::<crate::ExodynPdramaLoop>(),
            ),
        ] {
            std::println!("{name}: {inner} of {outer} bytes");
            assert!(inner <= outer);
        }
    }
}
