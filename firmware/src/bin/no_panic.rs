//! Link-time proof that the balance controller's control period, the aquatic emulator's
//! tick for both legs and the PDRAMA filter's step have no panic path on the Cortex-M4F: the image's panic handler calls a function that does not exist, so
//! the link fails if, after optimisation, anything in the loop can still panic
//! (a bounds check, an overflow check, an `unwrap`, an assertion inside nalgebra).
//!
//! `cargo build --profile firmware --target thumbv7em-none-eabihf -p exodyn-firmware`
//! links it; CI also builds it with `--features reachable-panic` and expects that to
//! fail. On the host this binary only says how to build it.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(target_os = "none")]
mod image {
    use core::ptr::{addr_of, addr_of_mut, read_volatile, write_volatile};

    use exodyn_examples::{
        aquatic_emulator, balance_controller_f32, exodyn_aquatic_tick_f32,
        exodyn_balance_step_arrays_f32, exodyn_balance_step_f32, exodyn_law_arrays_f32,
        exodyn_law_nalgebra_f32, exodyn_pdrama_step_f32, forward_dynamics_f32, pdrama_filter,
    };
    use exodyn_runtime::aquatic::AquaticInput;
    use exodyn_runtime::linalg::{from_rows, Vector};

    // Measurements and commands as memory a driver would fill and read; volatile
    // accesses keep the compiler from knowing their values.
    static mut ANGLES: [f32; 5] = [0.0; 5];
    static mut RATES: [f32; 5] = [0.0; 5];
    static mut TORQUES: [f32; 5] = [0.0; 5];
    static mut STATUS: u32 = 0;
    static mut ACCELERATIONS: [f32; 5] = [0.0; 5];
    static mut PLAIN: [f32; 5] = [0.0; 5];
    static mut PRODUCTS: [[f32; 5]; 2] = [[0.0; 5]; 2];
    // The aquatic loop's sensors (angles, rates, contact per leg) and motor commands.
    static mut LEGS: [[f32; 7]; 2] = [[0.0; 7]; 2];
    static mut COMMANDS: [[f32; 3]; 2] = [[0.0; 3]; 2];
    // The PDRAMA filter's measurements and inputs, and the support force it estimates.
    static mut PDRAMA_Z: [f32; 9] = [0.0; 9];
    static mut PDRAMA_U: [f32; 6] = [0.0; 6];
    static mut SUPPORT: [f32; 2] = [0.0; 2];

    /// The control loop: one controller step per period, the same law on plain arrays,
    /// the plant's forward dynamics as an on-target simulator would call it, and one
    /// aquatic-emulator tick for both legs.
    #[no_mangle]
    pub extern "C" fn _start() -> ! {
        let mut controller = balance_controller_f32(13.0);
        let mut aquatic = aquatic_emulator::<f32>().ok();
        let mut filter = pdrama_filter::<f32>();
        loop {
            // SAFETY: single-threaded image; the statics are only accessed here.
            let (q, qd) = unsafe {
                (
                    read_volatile(addr_of!(ANGLES)),
                    read_volatile(addr_of!(RATES)),
                )
            };
            let out = exodyn_balance_step_f32(&mut controller, &q, &qd);
            let status = out.saturated | (u32::from(out.fault.is_some()) << 31);
            let qdd = forward_dynamics_f32(&q, &qd, &out.total.into()).unwrap_or([0.0; 5]);
            // The same law on plain arrays (the nalgebra baseline of BENCHMARKS.md).
            let plain = exodyn_balance_step_arrays_f32(&q, &qd, &[26.0; 5]);
            // The law's products alone, nalgebra against arrays.
            let gains = [q, qd, q, qd, q];
            let by_nalgebra = exodyn_law_nalgebra_f32(
                &from_rows(&gains),
                &from_rows(&gains),
                &Vector::from(q),
                &Vector::from(qd),
            );
            let by_arrays = exodyn_law_arrays_f32(&gains, &gains, &q, &qd);
            // SAFETY: as above.
            let legs = unsafe { read_volatile(addr_of!(LEGS)) };
            let sensors = |l: &[f32; 7]| exodyn_runtime::aquatic::LegSensors {
                angle: [l[0], l[1], l[2]],
                rate: [l[3], l[4], l[5]],
                contact: l[6],
            };
            let input = AquaticInput {
                left: sensors(&legs[0]),
                right: sensors(&legs[1]),
            };
            let commands = match aquatic.as_mut() {
                Some(e) => {
                    let out = exodyn_aquatic_tick_f32(e, &input);
                    [out.left.command, out.right.command]
                }
                None => [[0.0; 3]; 2],
            };
            // SAFETY: as above.
            let (z, u) = unsafe {
                (
                    read_volatile(addr_of!(PDRAMA_Z)),
                    read_volatile(addr_of!(PDRAMA_U)),
                )
            };
            let support = exodyn_pdrama_step_f32(&mut filter, &z, &u);
            #[cfg(feature = "reachable-panic")]
            let qdd = [qdd[status as usize]; 5];
            // SAFETY: as above.
            unsafe {
                write_volatile(addr_of_mut!(TORQUES), out.total.into());
                write_volatile(addr_of_mut!(STATUS), status);
                write_volatile(addr_of_mut!(ACCELERATIONS), qdd);
                write_volatile(addr_of_mut!(PLAIN), plain);
                write_volatile(addr_of_mut!(PRODUCTS), [by_nalgebra.into(), by_arrays]);
                write_volatile(addr_of_mut!(COMMANDS), commands);
                write_volatile(addr_of_mut!(SUPPORT), support);
            }
        }
    }

    extern "C" {
        /// Deliberately undefined: referenced only if a panic is reachable.
        fn exodyn_firmware_panic_is_reachable() -> !;
    }

    #[panic_handler]
    fn panic(_: &core::panic::PanicInfo) -> ! {
        // SAFETY: never linked; the call exists to fail the link.
        unsafe { exodyn_firmware_panic_is_reachable() }
    }
}

#[cfg(not(target_os = "none"))]
fn main() {
    println!(
        "no_panic is a Cortex-M4F image: cargo build --profile firmware --target thumbv7em-none-eabihf -p exodyn-firmware"
    );
}
