//! The host side of the firmware proof. Reads what the board image printed under QEMU
//! and:
//! - runs the same loops on the same scripted frames on the host, in `f32` (which must
//!   give the image's commands bit for bit) and in `f64` (the reference): prints the
//!   worst absolute and relative `f32` error per output and fails when one exceeds its
//!   bound (`BOUNDS`); checks that the fault codes agree, name every injected fault in
//!   its first period, and latch nothing no injection explains;
//! - converts the image's SysTick counts to instructions (the `calibrate` lines) and
//!   prints the cost table; fails a tick above its budget (`BUDGETS_US`, with the
//!   trace) or a stack figure that reached the image's painted probe;
//! - with `--trace` (QEMU's `-d exec,nochain` log of the `profile` run, one
//!   instruction per translation block) and
//!   `--disasm` (`arm-none-eabi-objdump -d` of the image), counts each item's executed
//!   instructions exactly, estimates its cycles with the Cortex-M4F model of
//!   `cycles`, and sums the bytes of the functions it executes.
//!
//! `check OUTPUT [--profile PROFILE_OUTPUT --trace TRACE --disasm DISASM]`; exit status 1
//! on a failed check, 2 on unusable input.
#![cfg_attr(target_os = "none", no_std, no_main)]
#![forbid(unsafe_code)]

#[cfg(target_os = "none")]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

#[cfg(not(target_os = "none"))]
fn main() {
    std::process::exit(host::main());
}

#[cfg(not(target_os = "none"))]
mod host {
    use std::collections::{BTreeMap, BTreeSet, HashMap};
    use std::fmt::Write as _;

    use exodyn_firmware::loops::{self, AquaticLoop, BalanceLoop, PdramaLoop};
    use exodyn_firmware::script::{AquaticScript, BalanceScript, PdramaScript, Script};
    use exodyn_firmware::Loop;
    use exodyn_runtime::linalg::Scalar;
    use exodyn_runtime::safety::Frame;

    /// The largest `f32` error allowed per loop and output, absolute (the command's
    /// units) and relative (the absolute error over the output's largest `f64`
    /// magnitude in the sequence); both must hold. About ten times the worst errors
    /// measured (BENCHMARKS.md), so a change that loses a digit fails.
    pub const BOUNDS: &[(&str, f64, f64)] = &[
        ("balance", 1e-4, 5e-6),
        ("aquatic", 3e-4, 1.5e-5),
        ("pdrama", 5e-2, 5e-4),
    ];

    /// The most a loop's tick may cost in modelled µs: 10 % of its period, the target
    /// (1 kHz for the balance and aquatic ticks, 2 kHz for the PDRAMA tick). With a
    /// trace, a budgeted item missing from it fails too.
    pub const BUDGETS_US: &[(&str, f64)] =
        &[("balance", 100.0), ("aquatic", 100.0), ("pdrama", 50.0)];

    /// `check` fails a stack figure that reaches the image's painted probe.
    const PROBE_BYTES: u64 = exodyn_firmware::wire::STACK_PROBE_BYTES as u64;

    /// Clock of the modelled STM32F405 (Hz).
    const CLOCK_HZ: f64 = 168e6;

    struct Printed {
        outputs: BTreeMap<String, Vec<(u32, u32, Vec<u32>)>>,
        costs: Vec<Cost>,
        calibration: Vec<(f64, f64)>,
        marks: Vec<String>,
        done: bool,
    }

    struct Cost {
        item: String,
        runs: u64,
        max: f64,
        mean: f64,
        stack: u64,
    }

    fn parse(text: &str) -> Result<Printed, String> {
        let mut p = Printed {
            outputs: BTreeMap::new(),
            costs: Vec::new(),
            calibration: Vec::new(),
            marks: Vec::new(),
            done: false,
        };
        for (n, line) in text.lines().enumerate() {
            let w: Vec<&str> = line.split_whitespace().collect();
            let bad = || format!("line {}: cannot read {line:?}", n + 1);
            let num = |s: &str| s.parse::<u64>().map_err(|_| bad());
            let hex = |s: &str| u32::from_str_radix(s, 16).map_err(|_| bad());
            match w.first().copied() {
                Some("out") if w.len() >= 4 => {
                    let bits = w[4..].iter().map(|s| hex(s)).collect::<Result<_, _>>()?;
                    let period = u32::try_from(num(w[2])?).map_err(|_| bad())?;
                    p.outputs
                        .entry(w[1].to_string())
                        .or_default()
                        .push((period, hex(w[3])?, bits));
                }
                Some("cost") if w.len() == 7 => {
                    let runs = num(w[2])?;
                    p.costs.push(Cost {
                        item: w[1].to_string(),
                        runs,
                        max: num(w[4])? as f64,
                        mean: num(w[5])? as f64 / runs.max(1) as f64,
                        stack: num(w[6])?,
                    });
                }
                Some("calibrate") if w.len() == 3 => {
                    p.calibration.push((num(w[1])? as f64, num(w[2])? as f64));
                }
                Some("mark") if w.len() == 2 => p.marks.push(w[1].to_string()),
                Some("done") => p.done = w.get(1) == Some(&"1"),
                _ => {}
            }
        }
        Ok(p)
    }

    /// Runs a loop on its script on the host: every period's fault bits and commands.
    fn host_run<
        T: Scalar,
        Sc: Script<S> + Default,
        L: Loop<T, S, N>,
        const S: usize,
        const N: usize,
    >(
        mut controller: L,
        convert: impl Fn(f32) -> T,
    ) -> Vec<(u32, [T; N])> {
        let mut supervisor = controller
            .supervisor()
            .expect("the shipped settings are valid");
        let mut script = Sc::default();
        (0..Sc::PERIODS)
            .map(|k| {
                let f = script.frame(k);
                let frame = Frame {
                    timestamp: f.timestamp,
                    channels: f.channels.map(&convert),
                    valid: f.valid,
                };
                let out = loops::tick(&mut controller, &mut supervisor, &frame);
                (out.latched.bits(), out.command)
            })
            .collect()
    }

    /// Compares one loop; returns the report rows and whether every check passed.
    fn compare<Sc, L32, L64, const S: usize, const N: usize>(
        name: &str,
        printed: &Printed,
        report: &mut String,
        l32: L32,
        l64: L64,
    ) -> bool
    where
        Sc: Script<S> + Default,
        L32: Loop<f32, S, N>,
        L64: Loop<f64, S, N>,
    {
        let Some(target) = printed.outputs.get(name) else {
            println!("FAIL {name}: the image printed no commands");
            return false;
        };
        let l32_recovery = l32.safety().recovery_ticks;
        let host32 = host_run::<f32, Sc, L32, S, N>(l32, |x| x);
        let host64 = host_run::<f64, Sc, L64, S, N>(l64, f64::from);
        let mut ok = true;
        if target.len() != host64.len() {
            println!(
                "FAIL {name}: {} periods printed, {} expected",
                target.len(),
                host64.len()
            );
            return false;
        }
        let (mut bit_equal, mut faults_differ) = (0usize, 0usize);
        let mut worst_abs = [0.0f64; N];
        let mut scale = [0.0f64; N];
        for ((period, fault, bits), ((f32_fault, c32), (f64_fault, c64))) in
            target.iter().zip(host32.iter().zip(&host64))
        {
            let c: Vec<f32> = bits.iter().map(|b| f32::from_bits(*b)).collect();
            if c.len() != N {
                println!("FAIL {name}: period {period} has {} commands", c.len());
                return false;
            }
            if c.iter().zip(c32).all(|(a, b)| a.to_bits() == b.to_bits()) && fault == f32_fault {
                bit_equal += 1;
            } else if bit_equal == *period as usize {
                println!("{name}: first difference at period {period}: image {c:?} (fault {fault:#x}), host f32 {c32:?} (fault {f32_fault:#x})");
            }
            if fault != f64_fault {
                faults_differ += 1;
            }
            for i in 0..N {
                worst_abs[i] = worst_abs[i].max((f64::from(c[i]) - c64[i]).abs());
                scale[i] = scale[i].max(c64[i].abs());
            }
        }
        let (_, abs_bound, rel_bound) = BOUNDS
            .iter()
            .find(|b| b.0 == name)
            .copied()
            .unwrap_or((name, 0.0, 0.0));
        for i in 0..N {
            let rel = worst_abs[i] / scale[i].max(f64::MIN_POSITIVE);
            let pass = worst_abs[i] <= abs_bound && rel <= rel_bound;
            ok &= pass;
            let _ = writeln!(
                report,
                "| {name} | {i} | {:.3} | {:.2e} | {:.2e} | {} |",
                scale[i],
                worst_abs[i],
                rel,
                if pass { "ok" } else { "EXCEEDS" }
            );
        }
        println!(
            "{name}: {} periods; image = host f32 bit for bit in {bit_equal}; fault codes differ from f64 in {faults_differ}; bound {abs_bound:e} abs, {rel_bound:e} rel",
            target.len()
        );
        if bit_equal != target.len() {
            println!("FAIL {name}: the image and the host's f32 run differ");
            ok = false;
        }
        if faults_differ != 0 {
            println!("FAIL {name}: f32 and f64 runs took different fault decisions");
            ok = false;
        }
        // Every latched cause must be one injected, from its first period until it may
        // still be latched (its last period, then `recovery_ticks` clean ticks).
        let recovery = l32_recovery;
        for (period, fault, _) in target {
            for bit in (0..32).map(|b| 1u32 << b).filter(|b| fault & b != 0) {
                let explained = Sc::INJECTIONS.iter().any(|inj| {
                    // Latched through its last period and `recovery` clean ticks; the
                    // tick after those clears it.
                    let end = u64::from(inj.at) + u64::from(inj.periods) + u64::from(recovery);
                    inj.cause.bits() & bit != 0 && *period >= inj.at && u64::from(*period) < end
                });
                if !explained {
                    println!(
                        "FAIL {name}: period {period} latches fault bit {bit:#x}, which no injection explains"
                    );
                    ok = false;
                }
            }
        }
        for inj in Sc::INJECTIONS {
            let named = target
                .iter()
                .find(|(p, ..)| *p == inj.at)
                .is_some_and(|(_, f, _)| f & inj.cause.bits() != 0);
            if !named {
                println!(
                    "FAIL {name}: the fault injected at period {} was not named",
                    inj.at
                );
                ok = false;
            }
        }
        ok
    }

    /// Instructions per SysTick count and the bracket's own count, fitted to the
    /// calibration blocks (least squares).
    fn calibration(points: &[(f64, f64)]) -> Option<(f64, f64)> {
        let n = points.len() as f64;
        let (sx, sy) = points
            .iter()
            .fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
        let sxx: f64 = points.iter().map(|p| p.0 * p.0).sum();
        let sxy: f64 = points.iter().map(|p| p.0 * p.1).sum();
        let d = n * sxx - sx * sx;
        if points.len() < 2 || d == 0.0 {
            return None;
        }
        let slope = (n * sxy - sx * sy) / d;
        let intercept = (sy - slope * sx) / n;
        Some((slope, intercept))
    }

    /// One disassembled instruction.
    struct Insn {
        mnemonic: String,
        operands: String,
        size: u32,
        function: usize,
    }

    struct Disasm {
        insns: HashMap<u32, Insn>,
        functions: Vec<(String, u32, u32)>,
        mark: Option<u32>,
    }

    fn disassembly(text: &str) -> Disasm {
        let mut d = Disasm {
            insns: HashMap::new(),
            functions: Vec::new(),
            mark: None,
        };
        let mut last: Option<u32> = None;
        for line in text.lines() {
            if let Some((addr, rest)) = line.split_once(" <") {
                if let (Ok(a), Some(name)) = (
                    u32::from_str_radix(addr.trim(), 16),
                    rest.strip_suffix(">:"),
                ) {
                    if name == "exodyn_mark" {
                        d.mark = Some(a);
                    }
                    d.functions.push((name.to_string(), a, a));
                    last = None;
                    continue;
                }
            }
            let Some((addr, rest)) = line.split_once(":\t") else {
                continue;
            };
            let Ok(a) = u32::from_str_radix(addr.trim(), 16) else {
                continue;
            };
            let mut parts = rest.splitn(2, '\t');
            let mnemonic = parts.next().unwrap_or("").trim().to_string();
            let operands = parts.next().unwrap_or("").trim().to_string();
            if let Some(prev) = last {
                if let Some(p) = d.insns.get_mut(&prev) {
                    p.size = a - prev;
                }
            }
            let function = d.functions.len().saturating_sub(1);
            if let Some(f) = d.functions.last_mut() {
                f.2 = a + 2;
            }
            // Thumb-2: 32-bit encodings show as two halfwords; sizes are fixed up from the
            // next address, the last of a function assumed 4 bytes.
            d.insns.insert(
                a,
                Insn {
                    mnemonic,
                    operands,
                    size: 4,
                    function,
                },
            );
            last = Some(a);
        }
        d
    }

    /// Cycles of one instruction on a Cortex-M4F with zero wait states (ARM's Cortex-M4
    /// Technical Reference Manual, r0p1, tables 3-1 and 7-1): `taken` is whether it
    /// changed the flow (from the trace). Loads and stores count 2 (no pipelining
    /// credit), taken branches 1 + P with P = 1, divisions their worst case.
    pub fn cycles(mnemonic: &str, operands: &str, taken: bool) -> f64 {
        let m = mnemonic.split('.').next().unwrap_or(mnemonic);
        let regs = || {
            operands
                .split_once('{')
                .and_then(|(_, r)| r.split_once('}'))
                .map(|(r, _)| {
                    r.split(',')
                        .map(|x| {
                            // Ranges such as s16-s23.
                            x.split_once('-').map_or(1, |(a, b)| {
                                let n = |s: &str| {
                                    s.trim()
                                        .trim_start_matches(['r', 's', 'd'])
                                        .parse::<i32>()
                                        .unwrap_or(0)
                                };
                                (n(b) - n(a)).abs() + 1
                            })
                        })
                        .sum::<i32>()
                })
                .unwrap_or(1) as f64
        };
        let branch = if taken { 2.0 } else { 1.0 };
        match m {
            "vdiv" | "vsqrt" => 14.0,
            "vmla" | "vmls" | "vnmla" | "vnmls" | "vfma" | "vfms" | "vfnma" | "vfnms" => 3.0,
            "vldr" | "vstr" => 2.0,
            "vldmia" | "vldmdb" | "vstmia" | "vstmdb" | "vpush" | "vpop" | "vldm" | "vstm" => {
                1.0 + regs()
            }
            "vmov" if operands.matches(',').count() >= 3 => 2.0,
            "ldrd" | "strd" => 3.0,
            "push" | "stmia" | "stmdb" | "stm" | "ldmia" | "ldm" | "ldmdb" => 1.0 + regs(),
            "pop" => 1.0 + regs() + if operands.contains("pc") { 1.0 } else { 0.0 },
            "sdiv" | "udiv" => 12.0,
            _ if m.starts_with("ldr") || m.starts_with("str") => 2.0,
            "b" | "bl" | "bx" | "blx" | "cbz" | "cbnz" | "tbb" | "tbh" => branch,
            _ if m.starts_with('b') && m.len() == 3 => branch,
            _ => 1.0,
        }
    }

    /// An item's exact counts from the trace.
    #[derive(Default)]
    struct Traced {
        instructions: u64,
        fpu: u64,
        core_cycles: f64,
        flash_stalls: f64,
        /// The functions executed, for the flash bytes: the item's code, without the
        /// harness that calls it between the marks.
        functions: BTreeSet<usize>,
        /// The function the trace returns to from the opening mark: the harness.
        harness: Option<usize>,
    }

    /// The STM32F405's flash at 168 MHz: 5 wait states (6 cycles per 128-bit line), the
    /// ART accelerator's 64-line instruction cache (modelled fully associative, LRU)
    /// and its prefetch of the next line. A line not cached costs its access less the
    /// cycles already spent since the prefetch of the previous line, if sequential.
    struct Flash {
        lru: Vec<u32>,
        line: Option<u32>,
        since: f64,
    }

    impl Flash {
        fn fetch(&mut self, addr: u32) -> f64 {
            let line = addr >> 4;
            if self.line == Some(line) {
                return 0.0;
            }
            let sequential = self.line.is_some_and(|l| l + 1 == line);
            let stall = if let Some(i) = self.lru.iter().position(|l| *l == line) {
                self.lru.remove(i);
                0.0
            } else if sequential {
                (6.0 - self.since).max(0.0)
            } else {
                6.0
            };
            self.lru.insert(0, line);
            self.lru.truncate(64);
            self.line = Some(line);
            self.since = 0.0;
            stall
        }
    }

    fn trace(text: &str, d: &Disasm, marks: &[String]) -> Result<BTreeMap<String, Traced>, String> {
        let mark = d.mark.ok_or("the disassembly has no exodyn_mark")?;
        let mut pcs = Vec::new();
        for line in text.lines() {
            // Trace 0: 0x7f… [00000000/0800abcd/00000000/ff200000] symbol
            if let Some(rest) = line.strip_prefix("Trace ") {
                if let Some(pc) = rest.split('/').nth(1) {
                    if let Ok(pc) = u32::from_str_radix(pc, 16) {
                        pcs.push(pc);
                    }
                }
            }
        }
        let mut items = BTreeMap::new();
        let mut segment = 0usize;
        let mut current: Option<Traced> = None;
        let mut flash = Flash {
            lru: Vec::new(),
            line: None,
            since: 0.0,
        };
        for (i, &pc) in pcs.iter().enumerate() {
            if pc == mark {
                if let Some(t) = current.take() {
                    let name = marks
                        .get(segment)
                        .cloned()
                        .ok_or("more marked segments than marks")?;
                    items.insert(name, t);
                    segment += 1;
                } else {
                    current = Some(Traced::default());
                }
                continue;
            }
            let Some(t) = current.as_mut() else { continue };
            let Some(insn) = d.insns.get(&pc) else {
                return Err(format!(
                    "the trace executes {pc:#x}, which the disassembly lacks"
                ));
            };
            // The rest of the mark itself is the bracket, not the item.
            if d.functions.get(insn.function).is_some_and(|f| f.1 == mark) {
                continue;
            }
            let harness = *t.harness.get_or_insert(insn.function);
            let next = pcs.get(i + 1).copied().unwrap_or(pc);
            let taken = next != pc + insn.size;
            let c = cycles(&insn.mnemonic, &insn.operands, taken);
            let stall = flash.fetch(pc);
            flash.since += c;
            t.instructions += 1;
            t.fpu += u64::from(insn.mnemonic.starts_with('v'));
            t.core_cycles += c;
            t.flash_stalls += stall;
            if insn.function != harness {
                t.functions.insert(insn.function);
            }
        }
        Ok(items)
    }

    fn read(path: &str) -> Result<String, String> {
        std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))
    }

    pub fn main() -> i32 {
        match run() {
            Ok(true) => 0,
            Ok(false) => 1,
            Err(e) => {
                eprintln!("error: {e}");
                2
            }
        }
    }

    /// Compares the firmware image's output with the host's f32 and f64 runs of the same
    /// scripts and prints the error and cost tables.
    #[derive(clap::Parser)]
    #[command(name = "check")]
    struct Args {
        /// The image's semihosting output.
        output: String,
        /// The profiling image's output (its marks), with `--trace` and `--disasm`.
        #[arg(long, requires_all = ["trace", "disasm"])]
        profile: Option<String>,
        /// QEMU's instruction trace of the profiling image.
        #[arg(long, requires = "profile")]
        trace: Option<String>,
        /// The profiling image's disassembly.
        #[arg(long, requires = "profile")]
        disasm: Option<String>,
    }

    fn run() -> Result<bool, String> {
        // Bad arguments: clap prints the usage and exits with status 2.
        let args = <Args as clap::Parser>::parse();
        let Args {
            output,
            profile,
            trace: trace_path,
            disasm: disasm_path,
        } = args;
        let printed = parse(&read(&output)?)?;
        let mut ok = printed.done;
        if !printed.done {
            println!("FAIL the image did not report success (no `done 1` line)");
        }
        let mut errors = String::new();
        errors.push_str("| loop | output | largest |f64| | worst abs error | worst rel error | bound |\n|---|---|---|---|---|---|\n");
        ok &= compare::<BalanceScript, _, _, 10, 5>(
            "balance",
            &printed,
            &mut errors,
            BalanceLoop::<f32>::new(),
            BalanceLoop::<f64>::new(),
        );
        ok &= compare::<AquaticScript, _, _, 14, 6>(
            "aquatic",
            &printed,
            &mut errors,
            AquaticLoop::<f32>::new(),
            AquaticLoop::<f64>::new(),
        );
        ok &= compare::<PdramaScript, _, _, 15, 2>(
            "pdrama",
            &printed,
            &mut errors,
            PdramaLoop::<f32>::new(),
            PdramaLoop::<f64>::new(),
        );
        println!("\nf32 error against the host's f64 run of the same frames:\n\n{errors}");

        let Some((slope, intercept)) = calibration(&printed.calibration) else {
            println!("FAIL no usable calibration lines");
            return Ok(false);
        };
        println!(
            "SysTick: {slope:.5} counts per instruction, {intercept:.1} counts of bracket (fit of {} blocks)\n",
            printed.calibration.len()
        );
        let instructions = |ticks: f64| ((ticks - intercept) / slope).max(0.0);

        let traced = match (profile, trace_path, disasm_path) {
            (Some(p), Some(t), Some(d)) => {
                let marks = parse(&read(&p)?)?.marks;
                let d = disassembly(&read(&d)?);
                let items = trace(&read(&t)?, &d, &marks)?;
                Some((items, d))
            }
            _ => None,
        };
        let mut table = String::from(
            "| item | runs | instructions (max; mean) | traced instructions (FPU) | cycles: core + flash stalls | µs at 168 MHz | share of 1 kHz / 2 kHz | flash bytes | stack bytes |\n|---|---|---|---|---|---|---|---|---|\n",
        );
        let mut budget_failures = Vec::new();
        for c in &printed.costs {
            let (max, mean) = (instructions(c.max), instructions(c.mean));
            let mut row = format!("| {} | {} | {:.0}; {:.0} |", c.item, c.runs, max, mean);
            if let Some((items, d)) = &traced {
                if let Some(t) = items.get(&c.item) {
                    // The traced run is one input; the heaviest run scales by its count.
                    let per = (t.core_cycles + t.flash_stalls) / t.instructions.max(1) as f64;
                    let cyc = per * max;
                    let flash: u32 = t
                        .functions
                        .iter()
                        .filter_map(|f| d.functions.get(*f))
                        .map(|f| f.2 - f.1)
                        .sum();
                    let us = cyc / CLOCK_HZ * 1e6;
                    if let Some((_, budget)) = BUDGETS_US.iter().find(|b| b.0 == c.item) {
                        if us > *budget {
                            budget_failures.push(format!(
                                "FAIL {}: {us:.1} µs modelled, above its budget of {budget} µs",
                                c.item
                            ));
                        }
                    }
                    let _ = write!(
                        row,
                        " {} ({}) | {:.0} + {:.0} | {:.1} | {:.2} % / {:.2} % | {} |",
                        t.instructions,
                        t.fpu,
                        t.core_cycles,
                        t.flash_stalls,
                        us,
                        us / 10.0,
                        us / 5.0,
                        flash
                    );
                } else {
                    if BUDGETS_US.iter().any(|b| b.0 == c.item) {
                        budget_failures
                            .push(format!("FAIL {}: budgeted, but not in the trace", c.item));
                    }
                    row.push_str(" – | – | – | – | – |");
                }
            } else {
                row.push_str(" – | – | – | – | – |");
            }
            let _ = write!(row, " {} |", c.stack);
            if c.stack >= PROBE_BYTES {
                budget_failures.push(format!(
                    "FAIL {}: the stack reached the painted probe ({PROBE_BYTES} bytes)",
                    c.item
                ));
            }
            table.push_str(&row);
            table.push('\n');
        }
        println!("Cost on the emulated Cortex-M4F:\n\n{table}");
        for f in &budget_failures {
            println!("{f}");
        }
        ok &= budget_failures.is_empty();
        if let Some((items, _)) = &traced {
            for (name, t) in items {
                if !printed.costs.iter().any(|c| &c.item == name) {
                    println!("traced only: {name}: {} instructions", t.instructions);
                }
            }
        }
        println!(
            "{}",
            if ok {
                "firmware check passed"
            } else {
                "firmware check FAILED"
            }
        );
        Ok(ok)
    }
}
