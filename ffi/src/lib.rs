//! The C ABI of exodyn: the generated models' dynamics and the three controllers the
//! firmware runs, callable from C, in `f32` (the Cortex-M4F's scalar; the models also in
//! `f64`): each controller alone, and each as the firmware image's loop behind the
//! runtime's safety supervisor (`exodyn_*_loop_*`: a timestamped frame of channels in,
//! commands and a fault code out).
//!
//! Built as a static library (`libexodyn_ffi.a`) with the header `include/exodyn.h`,
//! which `cbindgen` writes from this crate's sources (`tests/header.rs` fails when the
//! committed header is stale; `EXODYN_BLESS=1 cargo test -p exodyn-ffi --test header`
//! rewrites it). `c/example.c` calls every function; `tests/c_example.rs` compiles it
//! with the host's `cc`, runs it and compares what it prints with the same calls made
//! in Rust; `c/build-arm.sh` links it for the Cortex-M4F with `arm-none-eabi-gcc`.
//!
//! # The contract of every function
//!
//! - Every function returns an [`ExodynStatus`]: `EXODYN_OK` (zero) or a negative code.
//!   Arguments are checked in parameter order: an opaque state for null, alignment and
//!   initialisation; a buffer for null, then its length (a number of elements, which
//!   must equal the documented size exactly). The first failure is returned and nothing
//!   is written. Only then are values checked (`EXODYN_BAD_VALUE`, `EXODYN_NOT_FINITE`,
//!   `EXODYN_OUT_OF_RANGE`).
//! - A model function that fails writes nothing. A controller step always writes its
//!   output once the pointers and lengths passed: on `EXODYN_NOT_FINITE` or
//!   `EXODYN_OUT_OF_RANGE` that output is the controller's safe one (zero torques,
//!   zero commands, the filter's last estimate), which the caller should apply.
//! - Buffers may be at any address and may overlap one another: inputs are copied in
//!   before anything is written. They must not overlap a controller's state. Matrices
//!   are row-major.
//! - No function allocates, blocks, panics or unwinds; state lives in opaque structs
//!   (`ExodynBalance`, `ExodynAquatic`, `ExodynPdrama`) that the caller allocates
//!   (statically, on the stack, anywhere: sizes and alignment are in the header) and
//!   initialises with the matching `_init`. A struct that was never initialised, or
//!   that holds another controller, is refused with `EXODYN_NOT_INITIALISED` (a
//!   64-bit marker written last by `_init`; garbage matches it with probability 2⁻⁶⁴).
//! - A state may be used by one caller at a time: calls on the same struct must not
//!   run concurrently (an interrupt and the main loop); different structs are
//!   independent. Model functions are reentrant.
//!
//! # Safety
//!
//! A non-null pointer must point to at least as many readable (inputs) or writable
//! (outputs, states) elements as its length says (`sizeof` of the struct for states).
//! Null pointers and wrong lengths are detected; a dangling pointer, or a buffer shorter
//! than the length passed with it, cannot be, and is undefined behaviour as in any C API.
//!
//! # Panics
//!
//! Nothing here panics on any input: no indexing, no `unwrap`, no arithmetic that can
//! overflow. A panic would abort (on the host, a panic cannot leave an `extern "C"`
//! function) or, on bare-metal targets, enter this crate's panic handler: a permanently
//! undefined instruction on Arm, so the firmware's fault handler runs. With feature
//! `panic-link-check` the handler calls a function that does not exist, and
//! `c/build-arm.sh` links the C program with it: the link succeeds only if no panic is
//! reachable from the C ABI (feature `reachable-panic` plants one, and CI checks that
//! the link then fails).
//!
//! The crate is for C callers: a static library needs a panic handler, so on bare-metal
//! targets this one defines it, and a Rust image, which has its own, uses
//! `exodyn-kit` and `exodyn-runtime` directly instead.
#![no_std]
#![deny(missing_docs, unsafe_op_in_unsafe_fn)]

// The host's static library links std, whose panic runtime (abort at the `extern "C"`
// boundary) a static library needs; bare-metal targets use the handler below.
#[cfg(not(target_os = "none"))]
extern crate std;

mod buffer;
mod controllers;
mod dynamics;
mod models;
mod supervised;

pub use controllers::*;
pub use models::*;
pub use supervised::*;

/// A function's result: `EXODYN_OK` (zero) or a negative code (an `int32_t` in C).
#[repr(i32)]
#[allow(
    non_camel_case_types,
    reason = "the codes' C names, which the header declares"
)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ExodynStatus {
    /// Success.
    EXODYN_OK = 0,
    /// A pointer argument was null.
    EXODYN_NULL_POINTER = -1,
    /// A length argument was not the documented number of elements.
    EXODYN_BAD_LENGTH = -2,
    /// An opaque state was not aligned to its type's alignment.
    EXODYN_MISALIGNED = -3,
    /// An opaque state was not initialised by its `_init` function (or holds another
    /// controller).
    EXODYN_NOT_INITIALISED = -4,
    /// A setting was outside its documented range (a limit not above zero, an
    /// immersion outside `[0, 1]`, an unknown drag law).
    EXODYN_BAD_VALUE = -5,
    /// An input, or the result, was NaN or infinite. Model functions wrote nothing;
    /// controllers wrote their safe output.
    EXODYN_NOT_FINITE = -6,
    /// A sensor value was outside its plausible range (the aquatic emulator's joint
    /// angles, rates and contact forces); zero commands were written.
    EXODYN_OUT_OF_RANGE = -7,
    /// The generated models did not fit together (never with the shipped models).
    EXODYN_INTERNAL = -8,
}

use ExodynStatus::*;

/// The library's version (`major.minor.patch`, the workspace's), a static
/// NUL-terminated string.
#[no_mangle]
pub extern "C" fn exodyn_version() -> *const core::ffi::c_char {
    #[cfg(feature = "reachable-panic")]
    {
        static mut INDEX: usize = 7;
        // SAFETY: a read of a plain static, volatile so that the index stays unknown.
        let i = unsafe { core::ptr::read_volatile(core::ptr::addr_of!(INDEX)) };
        core::hint::black_box([1u8; 4][i]);
    }
    const VERSION: &[u8] = concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes();
    VERSION.as_ptr().cast()
}

/// The name of a status code (`"EXODYN_OK"`, …; `"EXODYN_UNKNOWN"` for any other
/// value), a static NUL-terminated string.
#[no_mangle]
pub extern "C" fn exodyn_status_name(status: i32) -> *const core::ffi::c_char {
    const CODES: [ExodynStatus; 9] = [
        EXODYN_OK,
        EXODYN_NULL_POINTER,
        EXODYN_BAD_LENGTH,
        EXODYN_MISALIGNED,
        EXODYN_NOT_INITIALISED,
        EXODYN_BAD_VALUE,
        EXODYN_NOT_FINITE,
        EXODYN_OUT_OF_RANGE,
        EXODYN_INTERNAL,
    ];
    let name = CODES
        .iter()
        .find(|code| **code as i32 == status)
        .map_or(b"EXODYN_UNKNOWN\0".as_slice(), |code| code.name_with_nul());
    name.as_ptr().cast()
}

impl ExodynStatus {
    /// The code's C name, NUL-terminated.
    const fn name_with_nul(self) -> &'static [u8] {
        match self {
            EXODYN_OK => b"EXODYN_OK\0",
            EXODYN_NULL_POINTER => b"EXODYN_NULL_POINTER\0",
            EXODYN_BAD_LENGTH => b"EXODYN_BAD_LENGTH\0",
            EXODYN_MISALIGNED => b"EXODYN_MISALIGNED\0",
            EXODYN_NOT_INITIALISED => b"EXODYN_NOT_INITIALISED\0",
            EXODYN_BAD_VALUE => b"EXODYN_BAD_VALUE\0",
            EXODYN_NOT_FINITE => b"EXODYN_NOT_FINITE\0",
            EXODYN_OUT_OF_RANGE => b"EXODYN_OUT_OF_RANGE\0",
            EXODYN_INTERNAL => b"EXODYN_INTERNAL\0",
        }
    }
}

/// The bare-metal panic handler of the static library (see the crate documentation).
#[cfg(all(target_os = "none", not(test)))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    #[cfg(feature = "panic-link-check")]
    {
        extern "C" {
            /// Deliberately undefined: referenced only if a panic is reachable.
            fn exodyn_ffi_panic_is_reachable() -> !;
        }
        // SAFETY: never linked; the call exists to fail the link.
        unsafe { exodyn_ffi_panic_is_reachable() }
    }
    #[cfg(all(not(feature = "panic-link-check"), target_arch = "arm"))]
    // SAFETY: `udf` raises a UsageFault (or HardFault), the firmware's to handle.
    unsafe {
        core::arch::asm!("udf #0", options(noreturn, nomem, nostack))
    }
    #[cfg(all(not(feature = "panic-link-check"), not(target_arch = "arm")))]
    loop {
        core::hint::spin_loop();
    }
}
