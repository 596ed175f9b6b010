//! Checked access to the caller's buffers: null and length checks, then unaligned
//! copies that form no reference, so buffers may overlap and sit at any address.

use exodyn_runtime::Real;

use crate::ExodynStatus::{self, EXODYN_BAD_LENGTH, EXODYN_NULL_POINTER, EXODYN_OK};

/// Collapses a checked body's result into a status code.
pub(crate) fn status(result: Result<(), ExodynStatus>) -> ExodynStatus {
    match result {
        Ok(()) => EXODYN_OK,
        Err(code) => code,
    }
}

/// Copies `N` elements in from a caller's buffer of `len` elements.
///
/// # Safety
/// A non-null `p` points to `len` readable elements.
pub(crate) unsafe fn input<T: Copy, const N: usize>(
    p: *const T,
    len: usize,
) -> Result<[T; N], ExodynStatus> {
    if p.is_null() {
        return Err(EXODYN_NULL_POINTER);
    }
    if len != N {
        return Err(EXODYN_BAD_LENGTH);
    }
    // SAFETY: non-null and, by the caller's contract, `len == N` readable elements; an
    // unaligned read accepts any address and creates no reference.
    Ok(unsafe { p.cast::<[T; N]>().read_unaligned() })
}

/// A checked output buffer of `N` elements of `T` (`T` itself an array for matrices).
pub(crate) struct Output<T>(*mut T);

/// Checks an output buffer for `N` elements of `T`.
pub(crate) fn output<T, const N: usize>(
    p: *mut T,
    len: usize,
) -> Result<Output<[T; N]>, ExodynStatus> {
    if p.is_null() {
        return Err(EXODYN_NULL_POINTER);
    }
    if len != N {
        return Err(EXODYN_BAD_LENGTH);
    }
    Ok(Output(p.cast()))
}

/// Checks an output buffer for an `N`×`N` row-major matrix (`len == N * N`).
pub(crate) fn matrix_output<T, const N: usize>(
    p: *mut T,
    len: usize,
) -> Result<Output<[[T; N]; N]>, ExodynStatus> {
    if p.is_null() {
        return Err(EXODYN_NULL_POINTER);
    }
    // `N` is a model's degrees of freedom (at most a few dozen): no overflow.
    if Some(len) != N.checked_mul(N) {
        return Err(EXODYN_BAD_LENGTH);
    }
    Ok(Output(p.cast()))
}

impl<T> Output<T> {
    /// Writes the whole buffer.
    ///
    /// # Safety
    /// The buffer was checked by [`output`] or [`matrix_output`], and by the caller's
    /// contract holds that many writable elements.
    pub(crate) unsafe fn write(self, value: T) {
        // SAFETY: as above; unaligned, no reference formed.
        unsafe { self.0.write_unaligned(value) }
    }
}

/// Whether every value is finite.
pub(crate) fn finite<T: Real>(values: &[T]) -> bool {
    values.iter().all(|x| x.is_finite())
}
