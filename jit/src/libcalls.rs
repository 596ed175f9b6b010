//! The elementary functions compiled code calls: the runtime's own `f64` [`Real`]
//! implementation (`libm`), so that run-time and generated code round alike.
//! Square root and absolute value are instructions (both exact in IEEE 754, as `libm`'s
//! are); everything else is a call to one of these.

use exodyn_runtime::Real;

pub(crate) extern "C" fn sin(x: f64) -> f64 {
    Real::sin(x)
}

pub(crate) extern "C" fn cos(x: f64) -> f64 {
    Real::cos(x)
}

pub(crate) extern "C" fn tan(x: f64) -> f64 {
    Real::tan(x)
}

pub(crate) extern "C" fn tanh(x: f64) -> f64 {
    Real::tanh(x)
}

pub(crate) extern "C" fn exp(x: f64) -> f64 {
    Real::exp(x)
}

pub(crate) extern "C" fn sgn(x: f64) -> f64 {
    Real::sgn(x)
}

pub(crate) extern "C" fn atan2(y: f64, x: f64) -> f64 {
    Real::atan2(y, x)
}

pub(crate) extern "C" fn fmin(a: f64, b: f64) -> f64 {
    Real::min(a, b)
}

pub(crate) extern "C" fn fmax(a: f64, b: f64) -> f64 {
    Real::max(a, b)
}

/// `Real::sin_cos` of `x`: the sine into `out[0]`, the cosine into `out[1]`.
///
/// # Safety
/// `out` points to two writable, aligned `f64`s (the compiled function's own stack slot).
pub(crate) unsafe extern "C" fn sin_cos(x: f64, out: *mut f64) {
    let (s, c) = Real::sin_cos(x);
    // SAFETY: the caller passes a 16-byte, 8-aligned stack slot (lower.rs).
    unsafe {
        out.write(s);
        out.add(1).write(c);
    }
}

/// The imported functions, by the symbol name the compiled code calls them by.
pub(crate) fn symbols() -> [(&'static str, *const u8); 10] {
    [
        ("exodyn_sin", sin as *const u8),
        ("exodyn_cos", cos as *const u8),
        ("exodyn_tan", tan as *const u8),
        ("exodyn_tanh", tanh as *const u8),
        ("exodyn_exp", exp as *const u8),
        ("exodyn_sgn", sgn as *const u8),
        ("exodyn_atan2", atan2 as *const u8),
        ("exodyn_fmin", fmin as *const u8),
        ("exodyn_fmax", fmax as *const u8),
        ("exodyn_sin_cos", sin_cos as *const u8),
    ]
}
