//! The firmware image's three loops for C: each controller behind the runtime's safety
//! supervisor with the settings the image runs (`exodyn_kit::loops`): per-joint
//! saturation and rate limits, the safe command while a fault is latched, the sensor
//! and timing checks, recovery after a clean interval. Once per period, `_tick` with
//! the period's timestamped frame of sensor channels; `_missed` instead when the
//! firmware's watchdog fires and no frame came. Both write the commands to apply and
//! the latched fault code (`EXODYN_FAULT_*` bits; zero when under control).
//!
//! One thin `extern "C"` wrapper per function (cbindgen reads no macros) over the
//! generic bodies `tick` and `missed`.

use exodyn_kit::loops::{self, AquaticLoop, BalanceLoop, Loop, PdramaLoop};
use exodyn_runtime::safety::{FaultCode, Frame, Supervisor, Timestamp};

use crate::buffer::{input, output, status};
use crate::controllers::{get, init, Opaque};
use crate::ExodynStatus::{self, EXODYN_INTERNAL, EXODYN_NULL_POINTER};

/// A channel read NaN or infinite.
pub const EXODYN_FAULT_NON_FINITE_SENSOR: u32 = 1 << 0;
/// An encoder, rate or load channel outside its plausible range.
pub const EXODYN_FAULT_OUT_OF_RANGE: u32 = 1 << 1;
/// A contact-force channel flagged invalid, non-finite or out of range.
pub const EXODYN_FAULT_CONTACT_DROPOUT: u32 = 1 << 2;
/// A timestamp repeated or behind the previous one.
pub const EXODYN_FAULT_STALE_TIMESTAMP: u32 = 1 << 3;
/// A frame late beyond the period and its tolerance, or no frame (`_missed`).
pub const EXODYN_FAULT_MISSED_TICK: u32 = 1 << 4;
/// The patient opposed the exoskeleton beyond the threshold (authority cut off).
pub const EXODYN_FAULT_OPPOSITION: u32 = 1 << 5;
/// The controller returned a non-finite command (or reported a fault of its own).
pub const EXODYN_FAULT_NON_FINITE_COMMAND: u32 = 1 << 6;
/// A channel other than a contact force flagged invalid by the caller.
pub const EXODYN_FAULT_SENSOR_INVALID: u32 = 1 << 7;

const _: () = assert!(
    EXODYN_FAULT_NON_FINITE_SENSOR == FaultCode::NON_FINITE_SENSOR.bits()
        && EXODYN_FAULT_OUT_OF_RANGE == FaultCode::OUT_OF_RANGE.bits()
        && EXODYN_FAULT_CONTACT_DROPOUT == FaultCode::CONTACT_DROPOUT.bits()
        && EXODYN_FAULT_STALE_TIMESTAMP == FaultCode::STALE_TIMESTAMP.bits()
        && EXODYN_FAULT_MISSED_TICK == FaultCode::MISSED_TICK.bits()
        && EXODYN_FAULT_OPPOSITION == FaultCode::OPPOSITION.bits()
        && EXODYN_FAULT_NON_FINITE_COMMAND == FaultCode::NON_FINITE_COMMAND.bits()
        && EXODYN_FAULT_SENSOR_INVALID == FaultCode::SENSOR_INVALID.bits()
);

/// Channels of the balance loop: the 5 joint angles (rad, ±0.6), then their rates
/// (rad/s, ±5), in the order of `EXODYN_BALANCE_JOINTS`.
pub const EXODYN_BALANCE_LOOP_CHANNELS: usize = 10;
/// Channels of the aquatic loop: the left leg's hip, knee, ankle angles (rad) and their
/// rates (rad/s), the same for the right leg, then the left and the right contact
/// forces (N).
pub const EXODYN_AQUATIC_LOOP_CHANNELS: usize = 14;
/// Channels of the PDRAMA loop: the filter's 9 measurements, then its 6 inputs.
pub const EXODYN_PDRAMA_LOOP_CHANNELS: usize = 15;
/// The valid bits of a frame with every channel valid (bit `i` for channel `i`).
pub const EXODYN_ALL_CHANNELS_VALID: u32 = u32::MAX;

/// Size of `ExodynBalanceLoop` in 64-bit words.
pub const EXODYN_BALANCE_LOOP_WORDS: usize = 128;
/// Size of `ExodynAquaticLoop` in 64-bit words.
pub const EXODYN_AQUATIC_LOOP_WORDS: usize = 256;
/// Size of `ExodynPdramaLoop` in 64-bit words.
pub const EXODYN_PDRAMA_LOOP_WORDS: usize = 320;

/// Opaque state of the supervised balance loop (1 kHz): `exodyn_balance_loop_init`,
/// then `exodyn_balance_loop_tick` every period.
#[repr(C)]
pub struct ExodynBalanceLoop {
    _opaque: [u64; EXODYN_BALANCE_LOOP_WORDS],
}

/// Opaque state of the supervised aquatic loop (1 kHz): `exodyn_aquatic_loop_init`,
/// then `exodyn_aquatic_loop_tick` every period.
#[repr(C)]
pub struct ExodynAquaticLoop {
    _opaque: [u64; EXODYN_AQUATIC_LOOP_WORDS],
}

/// Opaque state of the supervised PDRAMA loop (2 kHz): `exodyn_pdrama_loop_init`, then
/// `exodyn_pdrama_loop_tick` every period.
#[repr(C)]
pub struct ExodynPdramaLoop {
    _opaque: [u64; EXODYN_PDRAMA_LOOP_WORDS],
}

/// A loop and its supervisor.
pub(crate) struct Supervised<L, const S: usize, const N: usize> {
    pub(crate) controller: L,
    pub(crate) supervisor: Supervisor<f32, N, S>,
}

impl Opaque for ExodynBalanceLoop {
    type Inner = Supervised<BalanceLoop<f32>, EXODYN_BALANCE_LOOP_CHANNELS, 5>;
    const MARKER: u64 = u64::from_le_bytes(*b"exoBLP\x01\x5a");
}

impl Opaque for ExodynAquaticLoop {
    type Inner = Supervised<AquaticLoop<f32>, EXODYN_AQUATIC_LOOP_CHANNELS, 6>;
    const MARKER: u64 = u64::from_le_bytes(*b"exoALP\x01\x5a");
}

impl Opaque for ExodynPdramaLoop {
    type Inner = Supervised<PdramaLoop<f32>, EXODYN_PDRAMA_LOOP_CHANNELS, 2>;
    const MARKER: u64 = u64::from_le_bytes(*b"exoPLP\x01\x5a");
}

// Evaluated at compile time for this target: a state too small fails the build.
const _: () = {
    let () = <ExodynBalanceLoop as Opaque>::FITS;
    let () = <ExodynAquaticLoop as Opaque>::FITS;
    let () = <ExodynPdramaLoop as Opaque>::FITS;
};

/// A loop with the image's settings and a fresh supervisor.
fn make<L: Loop<f32, S, N> + Default, const S: usize, const N: usize>(
) -> Result<Supervised<L, S, N>, ExodynStatus> {
    let controller = L::default();
    let supervisor = controller.supervisor().map_err(|_| EXODYN_INTERNAL)?;
    Ok(Supervised {
        controller,
        supervisor,
    })
}

/// One supervised tick through checked buffers.
///
/// # Safety
/// The crate's contract for `state`, `channels`, `commands_out` and `fault_out`.
#[allow(clippy::too_many_arguments, reason = "the C signature, flattened")]
unsafe fn tick<St, L, const S: usize, const N: usize>(
    state: *mut St,
    timestamp_us: u32,
    channels: *const f32,
    channels_len: usize,
    valid: u32,
    commands_out: *mut f32,
    commands_out_len: usize,
    fault_out: *mut u32,
) -> ExodynStatus
where
    St: Opaque<Inner = Supervised<L, S, N>>,
    L: Loop<f32, S, N>,
{
    status((|| {
        // The state is checked first (the contract's order), but borrowed only after
        // the channels are copied in.
        // SAFETY: the caller's contract.
        unsafe { get(state) }?;
        // SAFETY: the caller's contract.
        let channels = unsafe { input::<_, S>(channels, channels_len) }?;
        let out = output::<_, N>(commands_out, commands_out_len)?;
        if fault_out.is_null() {
            return Err(EXODYN_NULL_POINTER);
        }
        // SAFETY: checked above; no other reference to the state is live.
        let inner = unsafe { get(state) }?;
        let frame = Frame {
            timestamp: Timestamp::from_micros(timestamp_us),
            channels,
            valid,
        };
        let result = loops::tick(&mut inner.controller, &mut inner.supervisor, &frame);
        // SAFETY: checked above; the caller's contract (`fault_out` one writable word).
        unsafe {
            out.write(result.command);
            fault_out.write_unaligned(result.latched.bits());
        }
        Ok(())
    })())
}

/// One supervised tick without a frame (the watchdog fired).
///
/// # Safety
/// The crate's contract for `state`, `commands_out` and `fault_out`.
unsafe fn missed<St, L, const S: usize, const N: usize>(
    state: *mut St,
    commands_out: *mut f32,
    commands_out_len: usize,
    fault_out: *mut u32,
) -> ExodynStatus
where
    St: Opaque<Inner = Supervised<L, S, N>>,
    L: Loop<f32, S, N>,
{
    status((|| {
        // SAFETY: the caller's contract.
        let inner = unsafe { get(state) }?;
        let out = output::<_, N>(commands_out, commands_out_len)?;
        if fault_out.is_null() {
            return Err(EXODYN_NULL_POINTER);
        }
        let result = inner.supervisor.step_without_frame(L::gravity);
        // SAFETY: checked above; the caller's contract (`fault_out` one writable word).
        unsafe {
            out.write(result.command);
            fault_out.write_unaligned(result.latched.bits());
        }
        Ok(())
    })())
}

/// Initialises the supervised balance loop: the balance controller of
/// `exodyn_balance_init` with 13 N·m per actuator, behind the supervisor with the
/// firmware image's settings (26 N·m and 5 000 N·m/s per joint, gravity-only safe
/// command, 1 ms ± 0.2 ms, recovery after 50 clean ticks). May be called again to
/// reset it.
///
/// # Safety
/// A non-null `state` points to a writable `ExodynBalanceLoop`.
#[no_mangle]
pub unsafe extern "C" fn exodyn_balance_loop_init(state: *mut ExodynBalanceLoop) -> ExodynStatus {
    // SAFETY: the caller's contract.
    status(unsafe { init(state, make) })
}

/// One 1 ms period of the supervised balance loop: the frame (`timestamp_us`, µs, may
/// wrap; `EXODYN_BALANCE_LOOP_CHANNELS` channels; `valid`, bit `i` set when channel `i`
/// is valid) in; the 5 torques to apply (N·m) into `commands_out` and the latched
/// fault code into `fault_out`. `EXODYN_OK` whenever the arguments are usable: a
/// sensor or timing fault is the fault code's, and the torques are then the safe ones.
///
/// # Safety
/// See the crate's contract; `fault_out` points to one writable `uint32_t`; `state` is
/// not used concurrently.
#[no_mangle]
pub unsafe extern "C" fn exodyn_balance_loop_tick(
    state: *mut ExodynBalanceLoop,
    timestamp_us: u32,
    channels: *const f32,
    channels_len: usize,
    valid: u32,
    commands_out: *mut f32,
    commands_out_len: usize,
    fault_out: *mut u32,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe {
        tick(
            state,
            timestamp_us,
            channels,
            channels_len,
            valid,
            commands_out,
            commands_out_len,
            fault_out,
        )
    }
}

/// A period of the supervised balance loop without a frame (the watchdog fired):
/// `EXODYN_FAULT_MISSED_TICK` is latched and the safe torques written.
///
/// # Safety
/// As `exodyn_balance_loop_tick`.
#[no_mangle]
pub unsafe extern "C" fn exodyn_balance_loop_missed(
    state: *mut ExodynBalanceLoop,
    commands_out: *mut f32,
    commands_out_len: usize,
    fault_out: *mut u32,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe { missed(state, commands_out, commands_out_len, fault_out) }
}

/// Initialises the supervised aquatic loop: the emulator of `exodyn_aquatic_init`
/// behind the supervisor with the firmware image's settings (150 N·m and 20 000 N·m/s
/// per motor, zero-torque safe command, the emulator's own sensor ranges, contact
/// forces from −10 % to 300 % of the body weight, 1 ms ± 0.2 ms, recovery after 100
/// clean ticks). May be called again to reset it.
///
/// # Safety
/// A non-null `state` points to a writable `ExodynAquaticLoop`.
#[no_mangle]
pub unsafe extern "C" fn exodyn_aquatic_loop_init(state: *mut ExodynAquaticLoop) -> ExodynStatus {
    // SAFETY: the caller's contract.
    status(unsafe { init(state, make) })
}

/// One 1 ms period of the supervised aquatic loop: the frame
/// (`EXODYN_AQUATIC_LOOP_CHANNELS` channels) in; the 6 motor commands (left hip, knee,
/// ankle, then right) into `commands_out`, the latched fault code into `fault_out`.
///
/// # Safety
/// As `exodyn_balance_loop_tick`.
#[no_mangle]
pub unsafe extern "C" fn exodyn_aquatic_loop_tick(
    state: *mut ExodynAquaticLoop,
    timestamp_us: u32,
    channels: *const f32,
    channels_len: usize,
    valid: u32,
    commands_out: *mut f32,
    commands_out_len: usize,
    fault_out: *mut u32,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe {
        tick(
            state,
            timestamp_us,
            channels,
            channels_len,
            valid,
            commands_out,
            commands_out_len,
            fault_out,
        )
    }
}

/// A period of the supervised aquatic loop without a frame (the watchdog fired).
///
/// # Safety
/// As `exodyn_balance_loop_tick`.
#[no_mangle]
pub unsafe extern "C" fn exodyn_aquatic_loop_missed(
    state: *mut ExodynAquaticLoop,
    commands_out: *mut f32,
    commands_out_len: usize,
    fault_out: *mut u32,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe { missed(state, commands_out, commands_out_len, fault_out) }
}

/// Initialises the supervised PDRAMA loop: the filter of `exodyn_pdrama_init` (its
/// sequential update) behind the supervisor with the firmware image's settings (the
/// support force limited to 1 500 N and 200 000 N/s, hold as the safe command,
/// 0.5 ms ± 0.1 ms, recovery after 200 clean ticks). May be called again to reset it.
///
/// # Safety
/// A non-null `state` points to a writable `ExodynPdramaLoop`.
#[no_mangle]
pub unsafe extern "C" fn exodyn_pdrama_loop_init(state: *mut ExodynPdramaLoop) -> ExodynStatus {
    // SAFETY: the caller's contract.
    status(unsafe { init(state, make) })
}

/// One 0.5 ms period of the supervised PDRAMA loop: the frame
/// (`EXODYN_PDRAMA_LOOP_CHANNELS` channels) in; the support force to command
/// `(f_y, f_z)` (N) into `commands_out`, the latched fault code into `fault_out`.
///
/// # Safety
/// As `exodyn_balance_loop_tick`.
#[no_mangle]
pub unsafe extern "C" fn exodyn_pdrama_loop_tick(
    state: *mut ExodynPdramaLoop,
    timestamp_us: u32,
    channels: *const f32,
    channels_len: usize,
    valid: u32,
    commands_out: *mut f32,
    commands_out_len: usize,
    fault_out: *mut u32,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe {
        tick(
            state,
            timestamp_us,
            channels,
            channels_len,
            valid,
            commands_out,
            commands_out_len,
            fault_out,
        )
    }
}

/// A period of the supervised PDRAMA loop without a frame (the watchdog fired).
///
/// # Safety
/// As `exodyn_balance_loop_tick`.
#[no_mangle]
pub unsafe extern "C" fn exodyn_pdrama_loop_missed(
    state: *mut ExodynPdramaLoop,
    commands_out: *mut f32,
    commands_out_len: usize,
    fault_out: *mut u32,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe { missed(state, commands_out, commands_out_len, fault_out) }
}
