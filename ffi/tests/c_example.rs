//! `c/example.c` against the Rust API: the C program is compiled with the host's C
//! compiler (`$CC`, else `cc`) against the static library cargo built beside this test
//! (`libexodyn_ffi-*.a` in `deps/`), run, and every call it prints is made again in
//! Rust, on the generated models and the `exodyn-kit` controllers directly (not
//! through the C ABI). The results must be the same bits: the C ABI adds no arithmetic,
//! and both sides run the same compiled code. Every check of the error paths the
//! program makes must pass.
//!
//! The program's output is kept in `target/tmp/exodyn-ffi-c-example/output.txt`, which
//! `c/build-arm.sh` compares with what the Cortex-M4F build prints under QEMU.

use std::path::{Path, PathBuf};
use std::process::Command;

use exodyn_ffi::ExodynStatus::{
    self, EXODYN_BAD_VALUE, EXODYN_NOT_FINITE, EXODYN_OK, EXODYN_OUT_OF_RANGE,
};
use exodyn_generated::{cass12, cass5};
use exodyn_kit::loops::{self, AquaticLoop, BalanceLoop, Loop, PdramaLoop};
use exodyn_kit::{
    aquatic_emulator, balance_controller_f32, exodyn_aquatic_tick_f32, exodyn_balance_step_f32,
    exodyn_pdrama_step_f32, pdrama_filter, AquaticF32, BalanceF32, PdramaEkf,
};
use exodyn_runtime::aquatic::{AquaticFault, AquaticInput, LegSensors};
use exodyn_runtime::safety::{Frame, Supervisor, Timestamp};
use exodyn_runtime::{DragMode, RigidBodyDynamics};

/// The newest `libexodyn_ffi*.a` beside this test's executable (cargo builds the
/// library's `staticlib` and `rlib` together, so the one this test links was built
/// with it).
fn static_library() -> PathBuf {
    let exe = std::env::current_exe().expect("the test's path");
    let deps = exe.parent().expect("deps/");
    let mut found: Vec<(std::time::SystemTime, PathBuf)> = std::fs::read_dir(deps)
        .expect("deps/")
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let lib = name.starts_with("libexodyn_ffi") && name.ends_with(".a");
            lib.then(|| (e.metadata().and_then(|m| m.modified()).ok(), e.path()))
        })
        .filter_map(|(t, p)| Some((t?, p)))
        .collect();
    found.sort();
    found
        .pop()
        .map(|(_, p)| p)
        .unwrap_or_else(|| panic!("no libexodyn_ffi*.a in {}", deps.display()))
}

/// The system libraries a Rust static library with std needs
/// (`rustc --print native-static-libs`).
fn system_libraries() -> &'static [&'static str] {
    if cfg!(target_os = "macos") {
        &["-lSystem", "-lc", "-lm"]
    } else {
        &[
            "-lgcc_s",
            "-lutil",
            "-lrt",
            "-lpthread",
            "-lm",
            "-ldl",
            "-lc",
        ]
    }
}

/// Compiles and runs the C example; `None` (after a loud note) without a C compiler.
fn run_c_example() -> Option<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("exodyn-ffi-c-example");
    std::fs::create_dir_all(&dir).expect("scratch directory");
    let exe = dir.join("example");
    let cc = std::env::var_os("CC").unwrap_or_else(|| "cc".into());
    let mut compile = Command::new(&cc);
    compile
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"])
        // Both builds (host and Cortex-M4F) compute the inputs without fused multiply-adds.
        .args(["-ffp-contract=off", "-O1"])
        .arg("-I")
        .arg(root.join("include"))
        .arg(root.join("c/example.c"))
        .arg(static_library())
        .args(system_libraries())
        .arg("-o")
        .arg(&exe);
    let out = match compile.output() {
        Ok(out) => out,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            // CI never passes on a check it did not run.
            assert!(
                std::env::var_os("CI").is_none(),
                "no C compiler ({}), and CI is set: the C example must run in CI",
                cc.to_string_lossy()
            );
            eprintln!(
                "WARNING: ****************************************************************\n\
                 WARNING: no C compiler ({}): the C example was NOT compiled or checked.\n\
                 WARNING: ****************************************************************",
                cc.to_string_lossy()
            );
            return None;
        }
        Err(e) => panic!("cannot run {}: {e}", cc.to_string_lossy()),
    };
    assert!(
        out.status.success(),
        "compiling c/example.c failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().expect("run the C example");
    let stdout = String::from_utf8(run.stdout).expect("UTF-8 output");
    std::fs::write(dir.join("output.txt"), &stdout).expect("keep the output");
    assert!(
        run.status.success(),
        "the C example failed ({}):\n{stdout}\n{}",
        run.status,
        String::from_utf8_lossy(&run.stderr)
    );
    Some(stdout)
}

/// One `call` record: name, status, inputs and outputs as printed.
struct Call<'a> {
    name: &'a str,
    status: i32,
    inputs: Vec<&'a str>,
    outputs: Vec<&'a str>,
}

fn parse_call(line: &str) -> Call<'_> {
    let words: Vec<&str> = line.split(' ').collect();
    assert_eq!(words.first(), Some(&"call"), "{line}");
    call_from_words(&words[1..], line)
}

/// `<name> <status> in <n> <values...> out <m> <values...>`.
fn call_from_words<'a>(words: &[&'a str], line: &str) -> Call<'a> {
    let mut words = words.iter().copied();
    let mut next = || {
        words
            .next()
            .unwrap_or_else(|| panic!("short record: {line}"))
    };
    let name = next();
    let status = next().parse().expect("a status");
    let mut list = |tag: &str| {
        assert_eq!(next(), tag, "{line}");
        let n: usize = next().parse().expect("a count");
        (0..n).map(|_| next()).collect::<Vec<_>>()
    };
    let inputs = list("in");
    let outputs = list("out");
    Call {
        name,
        status,
        inputs,
        outputs,
    }
}

/// Values as one scalar type, bit-comparable.
trait Bits: Copy + std::str::FromStr + std::fmt::Debug {
    fn bits(self) -> u64;
    fn to_f64(self) -> f64;
}
impl Bits for f32 {
    fn bits(self) -> u64 {
        u64::from(self.to_bits())
    }
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
}
impl Bits for f64 {
    fn bits(self) -> u64 {
        self.to_bits()
    }
    fn to_f64(self) -> f64 {
        self
    }
}

fn values<T: Bits>(words: &[&str]) -> Vec<T> {
    words
        .iter()
        .map(|w| w.parse().unwrap_or_else(|_| panic!("not a number: {w:?}")))
        .collect()
}

fn array<T: Bits, const N: usize>(v: &[T]) -> [T; N] {
    v.try_into()
        .unwrap_or_else(|_| panic!("{} values, not {N}", v.len()))
}

/// One `loop` record: a supervised loop's period.
struct LoopRecord<'a> {
    call: Call<'a>,
    timestamp_us: u32,
    valid: u32,
    fault: u32,
}

fn parse_loop(line: &str) -> LoopRecord<'_> {
    // `loop <name> <status> <timestamp> <valid> <fault> in … out …`: the `call` format
    // with three more numbers.
    let mut words: Vec<&str> = line.split(' ').collect();
    assert!(words.len() > 6 && words[0] == "loop", "{line}");
    let num = |w: &str| -> u32 { w.parse().unwrap_or_else(|_| panic!("not a u32: {w}")) };
    let (timestamp_us, valid, fault) = (num(words[3]), num(words[4]), num(words[5]));
    words.drain(3..6);
    LoopRecord {
        call: call_from_words(&words[1..], line),
        timestamp_us,
        valid,
        fault,
    }
}

/// A loop and its supervisor, as the C ABI's state holds them.
struct Supervised<L, const S: usize, const N: usize> {
    controller: L,
    supervisor: Supervisor<f32, N, S>,
}

impl<L: Loop<f32, S, N> + Default, const S: usize, const N: usize> Supervised<L, S, N> {
    fn new() -> Self {
        let controller = L::default();
        let supervisor = controller.supervisor().expect("the shipped settings");
        Self {
            controller,
            supervisor,
        }
    }

    /// The commands and the latched fault bits of one period (`None`: no frame).
    fn period(&mut self, frame: Option<Frame<f32, S>>) -> ([f32; N], u32) {
        let out = match frame {
            Some(frame) => loops::tick(&mut self.controller, &mut self.supervisor, &frame),
            None => self.supervisor.step_without_frame(L::gravity),
        };
        (out.command, out.latched.bits())
    }
}

/// The comparison of everything the C program printed with the Rust calls.
#[derive(Default)]
struct Replay {
    balance: Option<BalanceF32>,
    aquatic: Option<AquaticF32>,
    pdrama: Option<PdramaEkf<f32>>,
    balance_loop: Option<Supervised<BalanceLoop<f32>, 10, 5>>,
    aquatic_loop: Option<Supervised<AquaticLoop<f32>, 14, 6>>,
    pdrama_loop: Option<Supervised<PdramaLoop<f32>, 15, 2>>,
    loops: usize,
    calls: usize,
    values: usize,
    mismatches: Vec<String>,
}

impl Replay {
    fn compare<T: Bits>(&mut self, call: &Call, status: ExodynStatus, expected: &[T]) {
        self.calls += 1;
        let got: Vec<T> = values(&call.outputs);
        if call.status != status as i32 || got.len() != expected.len() {
            self.mismatches.push(format!(
                "{}: status {} ({} values), expected {status:?} ({} values)",
                call.name,
                call.status,
                got.len(),
                expected.len()
            ));
            return;
        }
        for (i, (g, e)) in got.iter().zip(expected).enumerate() {
            self.values += 1;
            if g.bits() != e.bits() {
                let (g, e) = (g.to_f64(), e.to_f64());
                self.mismatches.push(format!(
                    "{}[{i}]: C {g:e}, Rust {e:e} (relative {:e})",
                    call.name,
                    (g - e).abs() / e.abs().max(f64::MIN_POSITIVE)
                ));
            }
        }
    }

    /// A supervised loop's record: its commands and fault bits against Rust's.
    fn supervised_loop(&mut self, r: &LoopRecord) {
        fn period<L: Loop<f32, S, N> + Default, const S: usize, const N: usize>(
            state: &mut Option<Supervised<L, S, N>>,
            r: &LoopRecord,
            what: &str,
        ) -> Option<([f32; N], u32)> {
            match what {
                "init" => {
                    *state = Some(Supervised::new());
                    None
                }
                "tick" => {
                    let frame = Frame {
                        timestamp: Timestamp::from_micros(r.timestamp_us),
                        channels: array(&values::<f32>(&r.call.inputs)),
                        valid: r.valid,
                    };
                    Some(state.as_mut().expect("initialised").period(Some(frame)))
                }
                "missed" => Some(state.as_mut().expect("initialised").period(None)),
                _ => panic!("unknown loop call {}", r.call.name),
            }
        }
        self.loops += 1;
        let (name, what) = r.call.name.rsplit_once('_').expect("a loop call");
        let result: Option<(Vec<f32>, u32)> = match name {
            "balance_loop" => period(&mut self.balance_loop, r, what).map(|(c, f)| (c.to_vec(), f)),
            "aquatic_loop" => period(&mut self.aquatic_loop, r, what).map(|(c, f)| (c.to_vec(), f)),
            "pdrama_loop" => period(&mut self.pdrama_loop, r, what).map(|(c, f)| (c.to_vec(), f)),
            _ => panic!("unknown loop {}", r.call.name),
        };
        let (commands, fault) = result.unwrap_or_default();
        if fault != r.fault {
            self.mismatches.push(format!(
                "{} at {} µs: C fault {:#x}, Rust {fault:#x}",
                r.call.name, r.timestamp_us, r.fault
            ));
        }
        self.compare(&r.call, EXODYN_OK, &commands);
    }

    fn model<P: RigidBodyDynamics<N>, const N: usize>(&mut self, call: &Call, model: &P, what: &str)
    where
        P::Real: Bits,
    {
        let v: Vec<P::Real> = values(&call.inputs);
        let q: [P::Real; N] = array(&v[..N]);
        match what {
            "mass_matrix" => {
                let m: Vec<P::Real> = model.mass_matrix(&q).concat();
                self.compare(call, EXODYN_OK, &m)
            }
            "gravity" => self.compare(call, EXODYN_OK, &model.gravity(&q)),
            "inverse_dynamics" => {
                let (qd, qdd) = (array(&v[N..2 * N]), array(&v[2 * N..]));
                self.compare(call, EXODYN_OK, &model.inverse_dynamics(&q, &qd, &qdd))
            }
            "forward_dynamics" => {
                let (qd, tau) = (array(&v[N..2 * N]), array(&v[2 * N..]));
                let qdd = model.forward_dynamics(&q, &qd, &tau).expect("finite");
                self.compare(call, EXODYN_OK, &qdd)
            }
            _ => panic!("unknown model function {}", call.name),
        }
    }

    fn call(&mut self, call: &Call) {
        let f: fn(&[&str]) -> Vec<f32> = values::<f32>;
        let (model, rest) = call.name.split_once('_').expect("a name");
        match model {
            "cass5" | "cass12" => {
                let (what, scalar) = rest.rsplit_once('_').expect("a scalar suffix");
                match (model, scalar) {
                    ("cass5", "f32") => self.model(call, &cass5::Model::<f32>::new(), what),
                    ("cass5", "f64") => self.model(call, &cass5::Model::<f64>::new(), what),
                    ("cass12", "f32") => self.model(call, &cass12::Model::<f32>::new(), what),
                    ("cass12", "f64") => self.model(call, &cass12::Model::<f64>::new(), what),
                    _ => panic!("unknown scalar of {}", call.name),
                }
            }
            _ => match call.name {
                "balance_init" => {
                    self.balance = Some(balance_controller_f32(f(&call.inputs)[0]));
                    self.compare::<f32>(call, EXODYN_OK, &[]);
                }
                "balance_step" => {
                    let v = f(&call.inputs);
                    let c = self.balance.as_mut().expect("initialised");
                    let out = exodyn_balance_step_f32(c, &array(&v[..5]), &array(&v[5..]));
                    let status = if out.fault.is_some() {
                        EXODYN_NOT_FINITE
                    } else {
                        EXODYN_OK
                    };
                    let tau: [f32; 5] = out.total.into();
                    self.compare(call, status, &tau);
                }
                "aquatic_init" => {
                    self.aquatic = Some(aquatic_emulator::<f32>().expect("the legs fit"));
                    self.compare::<f32>(call, EXODYN_OK, &[]);
                }
                "aquatic_set_immersion" => {
                    let x = f(&call.inputs)[0];
                    self.aquatic.as_mut().expect("initialised").set_immersion(x);
                    self.compare::<f32>(call, EXODYN_OK, &[]);
                }
                "aquatic_set_drag" => {
                    let mode = if f(&call.inputs)[0] == 1.0 {
                        DragMode::Published
                    } else {
                        DragMode::Exact
                    };
                    self.aquatic
                        .as_mut()
                        .expect("initialised")
                        .settings_mut()
                        .drag = mode;
                    self.compare::<f32>(call, EXODYN_OK, &[]);
                }
                "aquatic_tick" => {
                    let v = f(&call.inputs);
                    let leg = |s: &[f32]| LegSensors {
                        angle: array(&s[..3]),
                        rate: array(&s[3..6]),
                        contact: s[6],
                    };
                    let input = AquaticInput {
                        left: leg(&v[..7]),
                        right: leg(&v[7..]),
                    };
                    let e = self.aquatic.as_mut().expect("initialised");
                    let out = exodyn_aquatic_tick_f32(e, &input);
                    let status = match out.fault {
                        None => EXODYN_OK,
                        Some(AquaticFault::NonFiniteInput | AquaticFault::NonFiniteOutput) => {
                            EXODYN_NOT_FINITE
                        }
                        Some(AquaticFault::InvalidSettings) => EXODYN_BAD_VALUE,
                        Some(_) => EXODYN_OUT_OF_RANGE,
                    };
                    let commands = [out.left.command, out.right.command].concat();
                    self.compare(call, status, &commands);
                }
                "pdrama_init" => {
                    self.pdrama = Some(pdrama_filter::<f32>());
                    self.compare::<f32>(call, EXODYN_OK, &[]);
                }
                "pdrama_step" => {
                    let v = f(&call.inputs);
                    let p = self.pdrama.as_mut().expect("initialised");
                    let support = exodyn_pdrama_step_f32(p, &array(&v[..9]), &array(&v[9..]));
                    self.compare(call, EXODYN_OK, &support);
                }
                "pdrama_state" => {
                    let x = self.pdrama.as_ref().expect("initialised").state();
                    self.compare(call, EXODYN_OK, &x);
                }
                other => panic!("unknown call {other}"),
            },
        }
    }
}

/// Replays a C example's output in Rust; returns (calls, loop records, values, checks).
fn replay(output: &str) -> (usize, usize, usize, usize) {
    let mut r = Replay::default();
    let mut checks = 0;
    let mut done = false;
    for line in output.lines() {
        match line.split(' ').next() {
            Some("version") => assert_eq!(
                line.strip_prefix("version "),
                Some(env!("CARGO_PKG_VERSION")),
                "the C program's library is another version"
            ),
            Some("call") => r.call(&parse_call(line)),
            Some("loop") => r.supervised_loop(&parse_loop(line)),
            Some("check") => {
                checks += 1;
                assert!(line.split(' ').nth(2) == Some("ok"), "{line}");
            }
            Some("done") => {
                assert_eq!(line, format!("done {checks} checks, 0 failures"));
                done = true;
            }
            _ => panic!("unexpected line {line:?}"),
        }
    }
    assert!(done, "the C program did not finish:\n{output}");
    assert!(
        r.mismatches.is_empty(),
        "{} of {} values differ between C and Rust:\n{}",
        r.mismatches.len(),
        r.values,
        r.mismatches.join("\n")
    );
    (r.calls - r.loops, r.loops, r.values, checks)
}

#[test]
fn c_example_matches_rust() {
    let Some(output) = run_c_example() else {
        return;
    };
    let (calls, loops, values, checks) = replay(&output);
    // 16 model calls, 21 balance, 27 aquatic and 22 PDRAMA records; 31 records of each
    // supervised loop; the error paths.
    assert_eq!(calls, 16 + 21 + 27 + 22, "calls replayed");
    assert_eq!(loops, 3 * 31, "supervised loop records replayed");
    assert!(values >= 731 + 30 * (5 + 6 + 2), "{values} values compared");
    assert!(checks >= 50, "{checks} error-path checks");
}
