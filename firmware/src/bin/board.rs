//! The firmware example: boots on an STM32F405 (QEMU's `netduinoplus2`, a 168 MHz
//! Cortex-M4F), runs the three control loops on their scripted sensor sequences through
//! the `Board` trait, prints every command over semihosting, and measures what each
//! tick and each generated function costs: SysTick counts (under `-icount` they count
//! instructions, see `check`), and stack bytes by painting the stack below each measured
//! call.
//!
//! The panic handler calls a function that does not exist: the image links only if no
//! panic is reachable (CI also builds it with `--features reachable-panic` and expects
//! the link to fail). No allocator is linked. With `-append profile` the image also
//! brackets one run of each measured item by calls to `exodyn_mark`, for the exact
//! instruction trace `check --trace` reads. On the host this binary only says how to
//! build and run it.
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(target_os = "none")]
mod image {
    use core::arch::{asm, global_asm};
    use core::hint::black_box;
    use core::ptr::{addr_of, read_volatile, write_volatile};

    use exodyn_firmware::loops::{self, AquaticLoop, BalanceLoop, PdramaLoop};
    use exodyn_firmware::script::{AquaticScript, BalanceScript, Noise, PdramaScript, Script};
    use exodyn_firmware::wire::Line;
    use exodyn_firmware::{Board, Loop};
    use exodyn_generated::{cass12, cass5, kong7};
    use exodyn_runtime::linalg::Scalar;
    use exodyn_runtime::safety::{FaultCode, Frame, Supervisor};

    // The vector table (initial stack pointer, reset, then the faults), and the reset
    // handler: enable the FPU (CPACR, CP10 and CP11 full access) before any
    // floating-point instruction, copy .data, zero .bss, call `firmware_main`.
    global_asm!(
        ".section .vector_table, \"a\", %progbits",
        ".global __vectors",
        "__vectors:",
        ".word _stack_top",
        ".word reset_handler",
        ".rept 14",
        ".word fault_handler",
        ".endr",
        ".section .text.reset_handler, \"ax\", %progbits",
        ".global reset_handler",
        ".thumb_func",
        "reset_handler:",
        "ldr r0, =0xE000ED88",
        "ldr r1, [r0]",
        "orr r1, r1, #0xF00000",
        "str r1, [r0]",
        "dsb",
        "isb",
        "ldr r0, =__sdata",
        "ldr r1, =__edata",
        "ldr r2, =__sidata",
        "1:",
        "cmp r0, r1",
        "bhs 2f",
        "ldr r3, [r2], #4",
        "str r3, [r0], #4",
        "b 1b",
        "2:",
        "ldr r0, =__sbss",
        "ldr r1, =__ebss",
        "movs r2, #0",
        "3:",
        "cmp r0, r1",
        "bhs 4f",
        "str r2, [r0], #4",
        "b 3b",
        "4:",
        "bl firmware_main",
        "b .",
        ".thumb_func",
        ".global fault_handler",
        "fault_handler:",
        "movs r0, #0x18",
        "ldr r1, =0x20023",
        "bkpt 0xab",
        "b .",
    );

    extern "C" {
        static __ebss: u32;
    }

    /// A semihosting call (ARM's `bkpt 0xab`).
    fn semihost(op: u32, arg: usize) -> u32 {
        let r;
        // SAFETY: the debugger (QEMU) services the breakpoint; r0 and r1 are its ABI.
        unsafe { asm!("bkpt 0xab", inout("r0") op => r, in("r1") arg, options(nostack)) };
        r
    }

    fn print(line: &mut Line) {
        let bytes = line.terminated();
        // SYS_WRITE0: a NUL-terminated string.
        semihost(0x04, bytes.as_ptr() as usize);
    }

    fn exit(success: bool) -> ! {
        // SYS_EXIT with ADP_Stopped_ApplicationExit, or RunTimeErrorUnknown.
        semihost(0x18, if success { 0x20026 } else { 0x20023 });
        loop {}
    }

    /// Whether the command line (`-append`) asks for the profile run.
    fn profile_requested() -> bool {
        let mut buf = [0u8; 128];
        let mut block = [buf.as_mut_ptr() as usize, buf.len()];
        // SYS_GET_CMDLINE fills buf and sets block[1] to the length.
        if semihost(0x15, block.as_mut_ptr() as usize) != 0 {
            return false;
        }
        let len = block[1].min(buf.len());
        buf.get(..len)
            .is_some_and(|s| s.windows(7).any(|w| w == b"profile"))
    }

    // SysTick: a 24-bit down-counter clocked by the core clock.
    const SYST_CSR: *mut u32 = 0xE000_E010 as *mut u32;
    const SYST_RVR: *mut u32 = 0xE000_E014 as *mut u32;
    const SYST_CVR: *mut u32 = 0xE000_E018 as *mut u32;

    fn systick_start() {
        // SAFETY: the SysTick registers of the Cortex-M4's system control space.
        unsafe {
            write_volatile(SYST_RVR, 0x00ff_ffff);
            write_volatile(SYST_CVR, 0);
            write_volatile(SYST_CSR, 0b101);
        }
    }

    #[inline(always)]
    fn now() -> u32 {
        // SAFETY: as above.
        unsafe { read_volatile(SYST_CVR) }
    }

    #[inline(always)]
    fn elapsed(start: u32, end: u32) -> u32 {
        start.wrapping_sub(end) & 0x00ff_ffff
    }

    #[inline(always)]
    fn stack_pointer() -> usize {
        let sp: usize;
        // SAFETY: reads the stack pointer.
        unsafe { asm!("mov {}, sp", out(reg) sp, options(nomem, nostack)) };
        sp
    }

    const PAINT: u32 = 0x5afe_57ac;

    use exodyn_firmware::wire::STACK_PROBE_BYTES as PROBE_BYTES;

    /// The stack below the caller's stack pointer, painted for one measured call.
    #[derive(Clone, Copy)]
    struct StackProbe {
        sp: usize,
        bottom: usize,
    }

    impl StackProbe {
        /// Paints `PROBE_BYTES` below the stack pointer of the function this is inlined
        /// into (its frame is fixed, so that is where the measured call starts).
        #[inline(always)]
        fn paint() -> Self {
            let sp = stack_pointer() & !3;
            let bottom = sp
                .saturating_sub(PROBE_BYTES)
                .max(addr_of!(__ebss) as usize);
            // SAFETY: the words below the stack pointer and above .bss are free; no
            // interrupt is enabled, so nothing else uses them.
            unsafe {
                let mut p = bottom;
                while p < sp {
                    write_volatile(p as *mut u32, PAINT);
                    // `p < sp ≤ usize::MAX`, `sp` a multiple of 4: no wrap.
                    p = p.wrapping_add(4);
                }
            }
            Self { sp, bottom }
        }

        /// The bytes used below the stack pointer since [`StackProbe::paint`]: up to
        /// the lowest word no longer painted.
        #[inline(always)]
        fn used(&self) -> usize {
            // SAFETY: as in `paint`; reads only.
            unsafe {
                let mut p = self.bottom;
                while p < self.sp && read_volatile(p as *const u32) == PAINT {
                    p = p.wrapping_add(4);
                }
                self.sp.saturating_sub(p)
            }
        }
    }

    #[derive(Clone, Copy)]
    struct Stats {
        runs: u32,
        min: u32,
        max: u32,
        sum: u64,
    }

    impl Stats {
        const fn new() -> Self {
            Self {
                runs: 0,
                min: u32::MAX,
                max: 0,
                sum: 0,
            }
        }

        fn add(&mut self, ticks: u32) {
            self.runs = self.runs.saturating_add(1);
            self.min = self.min.min(ticks);
            self.max = self.max.max(ticks);
            self.sum = self.sum.saturating_add(u64::from(ticks));
        }

        fn report(&self, item: &str, stack: usize) {
            let mut l = Line::new();
            l.word("cost").word(item).dec(u64::from(self.runs));
            l.dec(u64::from(self.min))
                .dec(u64::from(self.max))
                .dec(self.sum);
            l.dec(stack as u64);
            print(&mut l);
        }
    }

    /// Marks the start and the end of one profiled item in the instruction trace.
    #[no_mangle]
    #[inline(never)]
    pub extern "C" fn exodyn_mark() {
        core::sync::atomic::compiler_fence(core::sync::atomic::Ordering::SeqCst);
    }

    /// The scripted board: frames from a script, commands printed. SysTick brackets
    /// each tick from the end of `read` to the start of `write`, and the stack below
    /// the loop's frame is painted in `read` and measured in `write` (both inlined into
    /// the loop, so the script and the printing count in neither).
    struct Scripted<Sc> {
        name: &'static str,
        script: Sc,
        period: u32,
        periods: u32,
        started: u32,
        probe: Option<StackProbe>,
        stack: usize,
        stats: Stats,
    }

    impl<Sc: Script<S>, const S: usize, const N: usize> Board<f32, S, N> for Scripted<Sc> {
        #[inline(always)]
        fn read(&mut self) -> Option<Frame<f32, S>> {
            if self.period >= self.periods {
                return None;
            }
            let frame = self.script.frame(self.period);
            self.probe = Some(StackProbe::paint());
            self.started = now();
            Some(frame)
        }

        #[inline(always)]
        fn write(&mut self, command: &[f32; N], fault: FaultCode) {
            let ticks = elapsed(self.started, now());
            if let Some(probe) = self.probe.take() {
                self.stack = self.stack.max(probe.used());
            }
            self.stats.add(ticks);
            let mut l = Line::new();
            l.word("out").word(self.name).dec(u64::from(self.period));
            l.hex(fault.bits());
            for c in command {
                l.f32(*c);
            }
            print(&mut l);
            self.period = self.period.saturating_add(1);
        }
    }

    /// Runs a loop on its script: every command printed, the tick's cost reported.
    fn run_loop<Sc, L, const S: usize, const N: usize>(script: Sc, mut controller: L) -> bool
    where
        Sc: Script<S>,
        L: Loop<f32, S, N>,
    {
        let Ok(mut supervisor) = controller.supervisor() else {
            return false;
        };
        let mut board = Scripted {
            name: L::NAME,
            script,
            period: 0,
            periods: Sc::PERIODS,
            started: 0,
            probe: None,
            stack: 0,
            stats: Stats::new(),
        };
        run_periods(&mut board, &mut controller, &mut supervisor);
        board.stats.report(L::NAME, board.stack);
        true
    }

    #[inline(never)]
    fn run_periods<B, L, const S: usize, const N: usize>(
        board: &mut B,
        controller: &mut L,
        supervisor: &mut Supervisor<f32, N, S>,
    ) where
        B: Board<f32, S, N>,
        L: Loop<f32, S, N>,
    {
        loops::run(board, controller, supervisor);
    }

    /// Measures `f` on `runs` inputs made by `input` (outside the bracket): SysTick
    /// counts and stack bytes; in the profile run, one more run between marks.
    fn measure<I, R>(
        item: &str,
        profile: bool,
        runs: u32,
        mut input: impl FnMut(u32) -> I,
        mut f: impl FnMut(&I) -> R,
    ) {
        let mut stats = Stats::new();
        let mut stack = 0;
        // The profile run is for the trace alone: one run, no counts.
        let runs = if profile { 0 } else { runs };
        for k in 0..runs {
            let x = black_box(input(k));
            let probe = StackProbe::paint();
            let t0 = now();
            let r = f(&x);
            let t1 = now();
            stack = stack.max(probe.used());
            black_box(r);
            stats.add(elapsed(t0, t1));
        }
        if !profile {
            stats.report(item, stack);
        } else {
            let x = black_box(input(0));
            let mut l = Line::new();
            l.word("mark").word(item);
            print(&mut l);
            exodyn_mark();
            let r = f(&x);
            exodyn_mark();
            black_box(r);
        }
    }

    /// Straight-line blocks of 1 000 and 4 000 `nop`s, to convert SysTick counts to
    /// instructions (`check` fits the line).
    fn calibrate() {
        for (n, ticks) in [
            (1000u64, {
                let t0 = now();
                // SAFETY: no operands, no effect.
                unsafe { asm!(".rept 1000", "nop", ".endr", options(nomem, nostack)) };
                elapsed(t0, now())
            }),
            (4000, {
                let t0 = now();
                // SAFETY: as above.
                unsafe { asm!(".rept 4000", "nop", ".endr", options(nomem, nostack)) };
                elapsed(t0, now())
            }),
            (0, {
                let t0 = now();
                elapsed(t0, now())
            }),
        ] {
            let mut l = Line::new();
            l.word("calibrate").dec(n).dec(u64::from(ticks));
            print(&mut l);
        }
    }

    fn joints<const N: usize>(noise: &mut Noise, scale: f32) -> [f32; N] {
        core::array::from_fn(|_| scale * noise.sample())
    }

    /// The generated functions alone, each on 16 random states.
    fn measure_functions(profile: bool) {
        const RUNS: u32 = 16;
        let mut noise = Noise::new(0x5eed);
        let mut state5 = move |_| (joints::<5>(&mut noise, 0.5), joints::<5>(&mut noise, 1.0));
        measure(
            "cass5.mass_matrix",
            profile,
            RUNS,
            &mut state5,
            |x| m5(&x.0),
        );
        measure("cass5.gravity", profile, RUNS, &mut state5, |x| g5(&x.0));
        measure("cass5.inverse_dynamics", profile, RUNS, &mut state5, |x| {
            rnea5(&x.0, &x.1, &x.1)
        });
        measure("cass5.forward_dynamics", profile, RUNS, &mut state5, |x| {
            fd5(&x.0, &x.1, &x.1)
        });
        measure(
            "cass5.forward_dynamics_aba",
            profile,
            RUNS,
            &mut state5,
            |x| aba5(&x.0, &x.1, &x.1),
        );
        let mut noise = Noise::new(0x5eed12);
        let mut state12 = move |_| (joints::<12>(&mut noise, 0.5), joints::<12>(&mut noise, 1.0));
        measure("cass12.mass_matrix", profile, RUNS, &mut state12, |x| {
            m12(&x.0)
        });
        measure("cass12.gravity", profile, RUNS, &mut state12, |x| g12(&x.0));
        measure(
            "cass12.inverse_dynamics",
            profile,
            RUNS,
            &mut state12,
            |x| rnea12(&x.0, &x.1, &x.1),
        );
        measure(
            "cass12.forward_dynamics",
            profile,
            RUNS,
            &mut state12,
            |x| fd12(&x.0, &x.1, &x.1),
        );
        measure(
            "cass12.forward_dynamics_aba",
            profile,
            RUNS,
            &mut state12,
            |x| aba12(&x.0, &x.1, &x.1),
        );
        let mut noise = Noise::new(0x5eed3);
        let mut leg = move |_| (joints::<3>(&mut noise, 0.5), joints::<3>(&mut noise, 2.0));
        measure("kong7.stance.drag", profile, RUNS, &mut leg, |x| {
            stance_drag(&x.0, &x.1)
        });
        measure("kong7.stance.buoyancy", profile, RUNS, &mut leg, |x| {
            stance_buoyancy(&x.0)
        });
        let mut noise = Noise::new(0x5eed6);
        let mut swing = move |_| (joints::<6>(&mut noise, 0.5), joints::<6>(&mut noise, 2.0));
        measure("kong7.swing.drag", profile, RUNS, &mut swing, |x| {
            swing_drag(&x.0, &x.1)
        });
        measure("kong7.swing.buoyancy", profile, RUNS, &mut swing, |x| {
            swing_buoyancy(&x.0)
        });
        // The balance law's products, nalgebra against plain arrays (BENCHMARKS.md).
        let mut noise = Noise::new(0x5eed5);
        let mut law = move |_| {
            let gains: [[f32; 5]; 5] = core::array::from_fn(|_| joints(&mut noise, 100.0));
            (
                gains,
                joints::<5>(&mut noise, 0.1),
                joints::<5>(&mut noise, 1.0),
            )
        };
        measure("law.nalgebra", profile, RUNS, &mut law, |x| {
            let m = exodyn_runtime::linalg::from_rows(&x.0);
            let v = |a: [f32; 5]| exodyn_runtime::linalg::Vector::from(a);
            exodyn_examples::exodyn_law_nalgebra_f32(&m, &m, &v(x.1), &v(x.2))
        });
        measure("law.arrays", profile, RUNS, &mut law, |x| {
            exodyn_examples::exodyn_law_arrays_f32(&x.0, &x.0, &x.1, &x.2)
        });
        // Single-precision sine and cosine, the runtime's against libm's (which computes
        // in soft-float f64 on this FPU), on joint angles in ±π.
        let mut noise = Noise::new(0x5eed7);
        let mut angle = move |_| core::f32::consts::PI * noise.sample();
        measure("trig.sin_cos", profile, RUNS, &mut angle, |x| {
            sin_cos_runtime(*x)
        });
        measure("trig.libm_sincosf", profile, RUNS, &mut angle, |x| {
            sin_cos_libm(*x)
        });
        // The square root, the FPU's `vsqrt.f32` (the runtime's) against libm's.
        let mut noise = Noise::new(0x5eed8);
        let mut positive = move |_| 100.0 * (noise.sample() + 1.0);
        measure("sqrt.runtime", profile, RUNS, &mut positive, |x| {
            sqrt_runtime(*x)
        });
        measure("sqrt.libm_sqrtf", profile, RUNS, &mut positive, |x| {
            sqrt_libm(*x)
        });
        // The EKF step alone (predict, then the sequential or the batch update), on the
        // PDRAMA script's frames.
        let mut script = PdramaScript::default();
        let mut filter = PdramaLoop::<f32>::new();
        let mut k = 0u32;
        let mut frames = move |_| {
            k = k.wrapping_add(1);
            script.frame(k).channels
        };
        measure("pdrama.ekf_step", profile, RUNS, &mut frames, |ch| {
            ekf_step(&mut filter, ch)
        });
        let mut batch = exodyn_kit::pdrama_filter::<f32>();
        measure("pdrama.ekf_step_batch", profile, RUNS, &mut frames, |ch| {
            ekf_step_batch(&mut batch, ch)
        });
    }

    #[inline(never)]
    fn sin_cos_runtime(x: f32) -> (f32, f32) {
        exodyn_runtime::Real::sin_cos(x)
    }
    #[inline(never)]
    fn sin_cos_libm(x: f32) -> (f32, f32) {
        libm::sincosf(x)
    }
    #[inline(never)]
    fn sqrt_runtime(x: f32) -> f32 {
        exodyn_runtime::Real::sqrt(x)
    }
    #[inline(never)]
    fn sqrt_libm(x: f32) -> f32 {
        libm::sqrtf(x)
    }
    #[inline(never)]
    fn m5(q: &[f32; 5]) -> [[f32; 5]; 5] {
        cass5::mass_matrix(q)
    }
    #[inline(never)]
    fn g5(q: &[f32; 5]) -> [f32; 5] {
        cass5::gravity(q)
    }
    #[inline(never)]
    fn rnea5(q: &[f32; 5], qd: &[f32; 5], qdd: &[f32; 5]) -> [f32; 5] {
        cass5::inverse_dynamics(q, qd, qdd)
    }
    #[inline(never)]
    fn fd5(q: &[f32; 5], qd: &[f32; 5], tau: &[f32; 5]) -> [f32; 5] {
        cass5::forward_dynamics(q, qd, tau)
    }
    #[inline(never)]
    fn aba5(q: &[f32; 5], qd: &[f32; 5], tau: &[f32; 5]) -> [f32; 5] {
        cass5::forward_dynamics_aba(q, qd, tau)
    }
    #[inline(never)]
    fn m12(q: &[f32; 12]) -> [[f32; 12]; 12] {
        cass12::mass_matrix(q)
    }
    #[inline(never)]
    fn g12(q: &[f32; 12]) -> [f32; 12] {
        cass12::gravity(q)
    }
    #[inline(never)]
    fn rnea12(q: &[f32; 12], qd: &[f32; 12], qdd: &[f32; 12]) -> [f32; 12] {
        cass12::inverse_dynamics(q, qd, qdd)
    }
    #[inline(never)]
    fn fd12(q: &[f32; 12], qd: &[f32; 12], tau: &[f32; 12]) -> [f32; 12] {
        cass12::forward_dynamics(q, qd, tau)
    }
    #[inline(never)]
    fn aba12(q: &[f32; 12], qd: &[f32; 12], tau: &[f32; 12]) -> [f32; 12] {
        cass12::forward_dynamics_aba(q, qd, tau)
    }
    #[inline(never)]
    fn stance_drag(q: &[f32; 3], qd: &[f32; 3]) -> [f32; 3] {
        kong7::stance_left::drag(q, qd)
    }
    #[inline(never)]
    fn stance_buoyancy(q: &[f32; 3]) -> [f32; 3] {
        kong7::stance_left::buoyancy(q, 0.3)
    }
    #[inline(never)]
    fn swing_drag(q: &[f32; 6], qd: &[f32; 6]) -> [f32; 6] {
        kong7::swing_left::drag(q, qd)
    }
    #[inline(never)]
    fn swing_buoyancy(q: &[f32; 6]) -> [f32; 6] {
        kong7::swing_left::buoyancy(q, 0.3)
    }
    #[inline(never)]
    fn ekf_step_batch(filter: &mut exodyn_kit::PdramaEkf<f32>, ch: &[f32; 15]) -> [f32; 2] {
        let system = exodyn_generated::pdrama::System::<f32>::new();
        let z: [f32; 9] = core::array::from_fn(|i| ch[i]);
        let u: [f32; 6] = core::array::from_fn(|i| ch[9 + i]);
        // A refused time update keeps the estimate; the filter's stats count it.
        let _ = filter.predict(&system, &u);
        filter.update_batch(&system, &z, &u, &[true; 9]);
        let x = filter.state();
        [x[5], x[6]]
    }
    #[inline(never)]
    fn ekf_step(filter: &mut PdramaLoop<f32>, ch: &[f32; 15]) -> [f32; 2] {
        filter.control(ch)
    }

    /// One profiled period of each loop (the 10th of its script), between marks.
    fn profile_loops() {
        fn one<Sc: Script<S> + Default, L: Loop<f32, S, N>, const S: usize, const N: usize>(
            mut controller: L,
        ) where
            f32: Scalar,
        {
            let Ok(mut supervisor) = controller.supervisor() else {
                return;
            };
            let mut script = Sc::default();
            for k in 0..10 {
                let frame = script.frame(k);
                let out = loops::tick(&mut controller, &mut supervisor, &frame);
                black_box(out);
            }
            let frame = black_box(script.frame(10));
            let mut l = Line::new();
            l.word("mark").word(L::NAME);
            print(&mut l);
            exodyn_mark();
            let out = profiled_tick(&mut controller, &mut supervisor, &frame);
            exodyn_mark();
            black_box(out);
        }
        one::<BalanceScript, _, 10, 5>(BalanceLoop::<f32>::new());
        one::<AquaticScript, _, 14, 6>(AquaticLoop::<f32>::new());
        one::<PdramaScript, _, 15, 2>(PdramaLoop::<f32>::new());
    }

    #[inline(never)]
    fn profiled_tick<L: Loop<f32, S, N>, const S: usize, const N: usize>(
        controller: &mut L,
        supervisor: &mut Supervisor<f32, N, S>,
        frame: &Frame<f32, S>,
    ) -> exodyn_runtime::safety::Supervised<f32, N> {
        loops::tick(controller, supervisor, frame)
    }

    #[no_mangle]
    pub extern "C" fn firmware_main() -> ! {
        systick_start();
        let profile = profile_requested();
        let mut l = Line::new();
        l.word("exodyn-firmware").word(env!("CARGO_PKG_VERSION"));
        l.word(if profile { "profile" } else { "run" });
        print(&mut l);
        calibrate();
        let mut ok = true;
        if profile {
            // One marked run of each item, for the instruction trace.
            measure_functions(true);
            profile_loops();
        } else {
            ok &= run_loop(BalanceScript::default(), BalanceLoop::<f32>::new());
            ok &= run_loop(AquaticScript::default(), AquaticLoop::<f32>::new());
            ok &= run_loop(PdramaScript::default(), PdramaLoop::<f32>::new());
            measure_functions(false);
        }
        #[cfg(feature = "reachable-panic")]
        {
            static mut INDEX: usize = 7;
            // SAFETY: single-threaded; read once.
            let i = unsafe { read_volatile(addr_of!(INDEX)) };
            let a = [1u8; 4];
            black_box(a[i]);
        }
        let mut l = Line::new();
        l.word("done").dec(u64::from(ok));
        print(&mut l);
        exit(ok)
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
        "board is a Cortex-M4F image: cargo build --profile firmware --target thumbv7em-none-eabihf -p exodyn-firmware --bin board, then run it with firmware/run-qemu.sh"
    );
}
