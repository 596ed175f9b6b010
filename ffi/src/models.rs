//! The generated models' dynamics: `cass5` and `cass12`, each in `f32` and `f64`.
//!
//! One thin `extern "C"` wrapper per function (cbindgen reads no macros), each over the
//! generic body below, which checks the buffers and calls the model's
//! [`RigidBodyDynamics`] implementation.

use exodyn_generated::{cass12, cass5};
use exodyn_runtime::RigidBodyDynamics;

use crate::buffer::{finite, input, matrix_output, output, status};
use crate::ExodynStatus::{self, EXODYN_NOT_FINITE};

/// Degrees of freedom of `cass5`: the length of its vectors.
pub const EXODYN_CASS5_DOF: usize = 5;
/// Degrees of freedom of `cass12`.
pub const EXODYN_CASS12_DOF: usize = 12;

const _: () = assert!(EXODYN_CASS5_DOF == cass5::DOF && EXODYN_CASS12_DOF == cass12::DOF);

/// `M(q)` through checked buffers; a non-finite input or result → nothing written.
///
/// # Safety
/// The crate's contract for `q` and `m_out`.
unsafe fn mass_matrix<P: RigidBodyDynamics<N>, const N: usize>(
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
unsafe fn gravity<P: RigidBodyDynamics<N>, const N: usize>(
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
unsafe fn inverse_dynamics<P: RigidBodyDynamics<N>, const N: usize>(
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
unsafe fn forward_dynamics<P: RigidBodyDynamics<N>, const N: usize>(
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

/// Joint-space inertia matrix `M(q)` of `cass5` in `f32`: `q` (5 joint angles, rad) in,
/// `m_out` (5×5 row-major, `EXODYN_CASS5_DOF * EXODYN_CASS5_DOF` elements) out.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass5_mass_matrix_f32(
    q: *const f32,
    q_len: usize,
    m_out: *mut f32,
    m_out_len: usize,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe { mass_matrix(cass5::Model::<f32>::new(), q, q_len, m_out, m_out_len) }
}

/// Gravity torques `g(q)` of `cass5` in `f32` (the torques that hold the pose, N·m):
/// `q` (5) in, `g_out` (5) out.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass5_gravity_f32(
    q: *const f32,
    q_len: usize,
    g_out: *mut f32,
    g_out_len: usize,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe { gravity(cass5::Model::<f32>::new(), q, q_len, g_out, g_out_len) }
}

/// Inverse dynamics (recursive Newton–Euler) of `cass5` in `f32`:
/// `tau = M(q) qdd + C(q, qd) qd + g(q)`; `q`, `qd`, `qdd` (5 each) in, `tau_out`
/// (5, N·m) out.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass5_inverse_dynamics_f32(
    q: *const f32,
    q_len: usize,
    qd: *const f32,
    qd_len: usize,
    qdd: *const f32,
    qdd_len: usize,
    tau_out: *mut f32,
    tau_out_len: usize,
) -> ExodynStatus {
    let model = cass5::Model::<f32>::new();
    // SAFETY: the caller's contract, passed on.
    unsafe {
        inverse_dynamics(
            model,
            [(q, q_len), (qd, qd_len), (qdd, qdd_len)],
            tau_out,
            tau_out_len,
        )
    }
}

/// Forward dynamics of `cass5` in `f32`: `qdd = M(q)⁻¹ (tau − C(q, qd) qd − g(q))`; `q`,
/// `qd`, `tau` (5 each) in, `qdd_out` (5, rad/s²) out. `EXODYN_NOT_FINITE` for a
/// non-finite input or result.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass5_forward_dynamics_f32(
    q: *const f32,
    q_len: usize,
    qd: *const f32,
    qd_len: usize,
    tau: *const f32,
    tau_len: usize,
    qdd_out: *mut f32,
    qdd_out_len: usize,
) -> ExodynStatus {
    let model = cass5::Model::<f32>::new();
    // SAFETY: the caller's contract, passed on.
    unsafe {
        forward_dynamics(
            model,
            [(q, q_len), (qd, qd_len), (tau, tau_len)],
            qdd_out,
            qdd_out_len,
        )
    }
}

/// Joint-space inertia matrix `M(q)` of `cass5` in `f64`: `q` (5 joint angles, rad) in,
/// `m_out` (5×5 row-major, `EXODYN_CASS5_DOF * EXODYN_CASS5_DOF` elements) out.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass5_mass_matrix_f64(
    q: *const f64,
    q_len: usize,
    m_out: *mut f64,
    m_out_len: usize,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe { mass_matrix(cass5::Model::<f64>::new(), q, q_len, m_out, m_out_len) }
}

/// Gravity torques `g(q)` of `cass5` in `f64` (the torques that hold the pose, N·m):
/// `q` (5) in, `g_out` (5) out.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass5_gravity_f64(
    q: *const f64,
    q_len: usize,
    g_out: *mut f64,
    g_out_len: usize,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe { gravity(cass5::Model::<f64>::new(), q, q_len, g_out, g_out_len) }
}

/// Inverse dynamics (recursive Newton–Euler) of `cass5` in `f64`:
/// `tau = M(q) qdd + C(q, qd) qd + g(q)`; `q`, `qd`, `qdd` (5 each) in, `tau_out`
/// (5, N·m) out.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass5_inverse_dynamics_f64(
    q: *const f64,
    q_len: usize,
    qd: *const f64,
    qd_len: usize,
    qdd: *const f64,
    qdd_len: usize,
    tau_out: *mut f64,
    tau_out_len: usize,
) -> ExodynStatus {
    let model = cass5::Model::<f64>::new();
    // SAFETY: the caller's contract, passed on.
    unsafe {
        inverse_dynamics(
            model,
            [(q, q_len), (qd, qd_len), (qdd, qdd_len)],
            tau_out,
            tau_out_len,
        )
    }
}

/// Forward dynamics of `cass5` in `f64`: `qdd = M(q)⁻¹ (tau − C(q, qd) qd − g(q))`; `q`,
/// `qd`, `tau` (5 each) in, `qdd_out` (5, rad/s²) out. `EXODYN_NOT_FINITE` for a
/// non-finite input or result.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass5_forward_dynamics_f64(
    q: *const f64,
    q_len: usize,
    qd: *const f64,
    qd_len: usize,
    tau: *const f64,
    tau_len: usize,
    qdd_out: *mut f64,
    qdd_out_len: usize,
) -> ExodynStatus {
    let model = cass5::Model::<f64>::new();
    // SAFETY: the caller's contract, passed on.
    unsafe {
        forward_dynamics(
            model,
            [(q, q_len), (qd, qd_len), (tau, tau_len)],
            qdd_out,
            qdd_out_len,
        )
    }
}

/// Joint-space inertia matrix `M(q)` of `cass12` in `f32`: `q` (12 joint angles, rad) in,
/// `m_out` (12×12 row-major, `EXODYN_CASS12_DOF * EXODYN_CASS12_DOF` elements) out.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass12_mass_matrix_f32(
    q: *const f32,
    q_len: usize,
    m_out: *mut f32,
    m_out_len: usize,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe { mass_matrix(cass12::Model::<f32>::new(), q, q_len, m_out, m_out_len) }
}

/// Gravity torques `g(q)` of `cass12` in `f32` (the torques that hold the pose, N·m):
/// `q` (12) in, `g_out` (12) out.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass12_gravity_f32(
    q: *const f32,
    q_len: usize,
    g_out: *mut f32,
    g_out_len: usize,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe { gravity(cass12::Model::<f32>::new(), q, q_len, g_out, g_out_len) }
}

/// Inverse dynamics (recursive Newton–Euler) of `cass12` in `f32`:
/// `tau = M(q) qdd + C(q, qd) qd + g(q)`; `q`, `qd`, `qdd` (12 each) in, `tau_out`
/// (12, N·m) out.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass12_inverse_dynamics_f32(
    q: *const f32,
    q_len: usize,
    qd: *const f32,
    qd_len: usize,
    qdd: *const f32,
    qdd_len: usize,
    tau_out: *mut f32,
    tau_out_len: usize,
) -> ExodynStatus {
    let model = cass12::Model::<f32>::new();
    // SAFETY: the caller's contract, passed on.
    unsafe {
        inverse_dynamics(
            model,
            [(q, q_len), (qd, qd_len), (qdd, qdd_len)],
            tau_out,
            tau_out_len,
        )
    }
}

/// Forward dynamics of `cass12` in `f32`: `qdd = M(q)⁻¹ (tau − C(q, qd) qd − g(q))`; `q`,
/// `qd`, `tau` (12 each) in, `qdd_out` (12, rad/s²) out. `EXODYN_NOT_FINITE` for a
/// non-finite input or result.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass12_forward_dynamics_f32(
    q: *const f32,
    q_len: usize,
    qd: *const f32,
    qd_len: usize,
    tau: *const f32,
    tau_len: usize,
    qdd_out: *mut f32,
    qdd_out_len: usize,
) -> ExodynStatus {
    let model = cass12::Model::<f32>::new();
    // SAFETY: the caller's contract, passed on.
    unsafe {
        forward_dynamics(
            model,
            [(q, q_len), (qd, qd_len), (tau, tau_len)],
            qdd_out,
            qdd_out_len,
        )
    }
}

/// Joint-space inertia matrix `M(q)` of `cass12` in `f64`: `q` (12 joint angles, rad) in,
/// `m_out` (12×12 row-major, `EXODYN_CASS12_DOF * EXODYN_CASS12_DOF` elements) out.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass12_mass_matrix_f64(
    q: *const f64,
    q_len: usize,
    m_out: *mut f64,
    m_out_len: usize,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe { mass_matrix(cass12::Model::<f64>::new(), q, q_len, m_out, m_out_len) }
}

/// Gravity torques `g(q)` of `cass12` in `f64` (the torques that hold the pose, N·m):
/// `q` (12) in, `g_out` (12) out.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass12_gravity_f64(
    q: *const f64,
    q_len: usize,
    g_out: *mut f64,
    g_out_len: usize,
) -> ExodynStatus {
    // SAFETY: the caller's contract, passed on.
    unsafe { gravity(cass12::Model::<f64>::new(), q, q_len, g_out, g_out_len) }
}

/// Inverse dynamics (recursive Newton–Euler) of `cass12` in `f64`:
/// `tau = M(q) qdd + C(q, qd) qd + g(q)`; `q`, `qd`, `qdd` (12 each) in, `tau_out`
/// (12, N·m) out.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass12_inverse_dynamics_f64(
    q: *const f64,
    q_len: usize,
    qd: *const f64,
    qd_len: usize,
    qdd: *const f64,
    qdd_len: usize,
    tau_out: *mut f64,
    tau_out_len: usize,
) -> ExodynStatus {
    let model = cass12::Model::<f64>::new();
    // SAFETY: the caller's contract, passed on.
    unsafe {
        inverse_dynamics(
            model,
            [(q, q_len), (qd, qd_len), (qdd, qdd_len)],
            tau_out,
            tau_out_len,
        )
    }
}

/// Forward dynamics of `cass12` in `f64`: `qdd = M(q)⁻¹ (tau − C(q, qd) qd − g(q))`; `q`,
/// `qd`, `tau` (12 each) in, `qdd_out` (12, rad/s²) out. `EXODYN_NOT_FINITE` for a
/// non-finite input or result.
///
/// # Safety
/// See the crate's contract: each non-null pointer holds its length's elements.
#[no_mangle]
pub unsafe extern "C" fn exodyn_cass12_forward_dynamics_f64(
    q: *const f64,
    q_len: usize,
    qd: *const f64,
    qd_len: usize,
    tau: *const f64,
    tau_len: usize,
    qdd_out: *mut f64,
    qdd_out_len: usize,
) -> ExodynStatus {
    let model = cass12::Model::<f64>::new();
    // SAFETY: the caller's contract, passed on.
    unsafe {
        forward_dynamics(
            model,
            [(q, q_len), (qd, qd_len), (tau, tau_len)],
            qdd_out,
            qdd_out_len,
        )
    }
}
