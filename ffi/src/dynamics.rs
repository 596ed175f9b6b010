//! The checked bodies behind the C ABI's model functions (`models.rs`, generated): each
//! checks the buffers, calls the model's [`RigidBodyDynamics`] implementation and writes
//! the result only if everything is finite. One body per function of the catalogue the
//! C ABI exports, named after it; generic over the model and its degrees of freedom.

use exodyn_runtime::RigidBodyDynamics;

use crate::buffer::{finite, input, matrix_output, output, status};
use crate::ExodynStatus::{self, EXODYN_NOT_FINITE};

/// `M(q)` through checked buffers; a non-finite input or result → nothing written.
///
/// # Safety
/// The crate's contract for `q` and `m_out`.
pub(crate) unsafe fn mass_matrix<P: RigidBodyDynamics<N>, const N: usize>(
    model: P,
    q: *const P::Real,
    q_len: usize,
    m_out: *mut P::Real,
    m_out_len: usize,
) -> ExodynStatus {
    status((|| {
        // SAFETY: the caller's contract.
        let q = unsafe { input::<_, N>(q, q_len) }?;
        let out = matrix_output::<_, N>(m_out, m_out_len)?;
        if !finite(&q) {
            return Err(EXODYN_NOT_FINITE);
        }
        let m = model.mass_matrix(&q);
        if !m.iter().all(|row| finite(row)) {
            return Err(EXODYN_NOT_FINITE);
        }
        // SAFETY: checked above; the caller's contract.
        unsafe { out.write(m) };
        Ok(())
    })())
}

/// `g(q)` through checked buffers; a non-finite input or result → nothing written.
///
/// # Safety
/// The crate's contract for `q` and `g_out`.
pub(crate) unsafe fn gravity<P: RigidBodyDynamics<N>, const N: usize>(
    model: P,
    q: *const P::Real,
    q_len: usize,
    g_out: *mut P::Real,
    g_out_len: usize,
) -> ExodynStatus {
    status((|| {
        // SAFETY: the caller's contract.
        let q = unsafe { input::<_, N>(q, q_len) }?;
        let out = output::<_, N>(g_out, g_out_len)?;
        if !finite(&q) {
            return Err(EXODYN_NOT_FINITE);
        }
        let g = model.gravity(&q);
        if !finite(&g) {
            return Err(EXODYN_NOT_FINITE);
        }
        // SAFETY: checked above; the caller's contract.
        unsafe { out.write(g) };
        Ok(())
    })())
}

/// The three checked input vectors of a dynamics function, all finite.
///
/// # Safety
/// The crate's contract for each `(pointer, length)`.
unsafe fn three<T: exodyn_runtime::Real, const N: usize>(
    inputs: [(*const T, usize); 3],
) -> Result<[[T; N]; 3], ExodynStatus> {
    let [(a, a_len), (b, b_len), (c, c_len)] = inputs;
    // SAFETY: the caller's contract.
    let values = unsafe { [input(a, a_len)?, input(b, b_len)?, input(c, c_len)?] };
    Ok(values)
}

/// `tau(q, qd, qdd)` through checked buffers; a non-finite input or result → nothing
/// written.
///
/// # Safety
/// The crate's contract for each input and `tau_out`.
pub(crate) unsafe fn inverse_dynamics<P: RigidBodyDynamics<N>, const N: usize>(
    model: P,
    inputs: [(*const P::Real, usize); 3],
    tau_out: *mut P::Real,
    tau_out_len: usize,
) -> ExodynStatus {
    status((|| {
        // SAFETY: the caller's contract.
        let [q, qd, qdd] = unsafe { three::<_, N>(inputs) }?;
        let out = output::<_, N>(tau_out, tau_out_len)?;
        if !(finite(&q) && finite(&qd) && finite(&qdd)) {
            return Err(EXODYN_NOT_FINITE);
        }
        let tau = model.inverse_dynamics(&q, &qd, &qdd);
        if !finite(&tau) {
            return Err(EXODYN_NOT_FINITE);
        }
        // SAFETY: checked above; the caller's contract.
        unsafe { out.write(tau) };
        Ok(())
    })())
}

/// `qdd(q, qd, tau)` through checked buffers; not finite → nothing written.
///
/// # Safety
/// The crate's contract for each input and `qdd_out`.
pub(crate) unsafe fn forward_dynamics<P: RigidBodyDynamics<N>, const N: usize>(
    model: P,
    inputs: [(*const P::Real, usize); 3],
    qdd_out: *mut P::Real,
    qdd_out_len: usize,
) -> ExodynStatus {
    status((|| {
        // SAFETY: the caller's contract.
        let [q, qd, tau] = unsafe { three::<_, N>(inputs) }?;
        let out = output::<_, N>(qdd_out, qdd_out_len)?;
        let qdd = model
            .forward_dynamics(&q, &qd, &tau)
            .ok_or(EXODYN_NOT_FINITE)?;
        // SAFETY: checked above; the caller's contract.
        unsafe { out.write(qdd) };
        Ok(())
    })())
}
