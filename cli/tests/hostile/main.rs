//! A hostile-input campaign against the real `exodyn` binary.
//!
//! Every case runs the binary (under a timeout, spawned and polled) and checks the
//! contract of the command line:
//!
//! 1. an exit status of 0 or 2 for bad input (1 only for a genuine I/O failure: those
//!    cases say so), never 101 (a panic), never a signal, never a hang;
//! 2. on error, standard error starts with `error:` (or a `warning:` block, then
//!    `error:`), and names `path:LINE:COL` when the problem has a place in a file;
//! 3. a failing `generate --out DIR`, `urdf --out F`, `chain --out F`, `demo --out D`
//!    leaves the output path exactly as it was (absent, or byte-identical) and no
//!    temporary files beside it;
//! 4. nothing a user supplies (paths, `--runtime`) reaches generated Rust or TOML
//!    unescaped;
//! 5. a closed standard output ends the output quietly, `/dev/full` is an error.
//!
//! Small inputs are committed under `tests/hostile/` (one table line per file below);
//! big, deep or oddly named ones are written at run time into `CARGO_TARGET_TMPDIR`.
//! The tests may run as root (permissions do not bind then): write failures are made
//! with `ulimit -f` instead of read-only directories, device nodes are made with
//! `mknod` in scratch directories only, and nothing here writes below `/dev`.
//!
//! A failing case is a defect of `exodyn`, not of this file: the cases are kept as
//! they are until the binary is fixed.

#![cfg(unix)]

use std::collections::BTreeMap;
use std::ffi::{OsStr, OsString};
use std::io::{Read, Write};
use std::os::unix::ffi::{OsStrExt, OsStringExt};
use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

// ============================================================================ harness

/// A hang limit of `secs` seconds on a quiet release build, scaled for what a test
/// machine may be: ten times for a debug build, three for a release one, so that a
/// loaded two-core machine never trips it. It catches hangs, never slowness (speed is
/// measured by the benchmarks).
fn hang_limit(secs: u64) -> Duration {
    Duration::from_secs(secs * if cfg!(debug_assertions) { 10 } else { 3 })
}

/// The contract's hang limit for one run of the binary.
fn timeout() -> Duration {
    hang_limit(20)
}

/// Most bytes of standard error a bounded message may take.
const BOUNDED: usize = 20_000;

const BIN: &str = env!("CARGO_BIN_EXE_exodyn");
const PENDULUM: &str = "descriptions/models/two_link_pendulum.yaml";
const CASS5: &str = "descriptions/models/cass5.yaml";
const THESIS: &str = "descriptions/patients/cass_thesis.yaml";

/// The small valid model the runtime-written cases start from (one link, one joint).
const ONE: &str = "name: hostile
links:
  - name: rod
    joint: { name: pivot, type: revolute, origin: { xyz: [0, 0, 0] }, axis: [0, 1, 0] }
    inertial: { mass: 1, com: [0, 0, -0.5], inertia: { ixx: 0.02, iyy: 0.02, izz: 0.001 } }
";

/// The repository root, the working directory of every run unless a case says otherwise.
/// A case that cannot run because this machine lacks a tool (`mkfifo`, `mknod`,
/// `ulimit -v`, `/dev/full`): skipped with a note on a developer's machine, a failure
/// where `CI` is set, so that CI never passes on a case it did not run.
fn missing_tool(what: &str) {
    if std::env::var_os("CI").is_some() {
        panic!("{what}, and CI is set: this case must run in CI");
    }
    eprintln!("skipped: {what}");
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("codegen/ has a parent")
        .to_path_buf()
}

/// A fresh scratch directory for one case.
fn scratch(case: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("hostile")
        .join(case);
    if dir.exists() {
        make_writable(&dir);
        let _ = std::fs::remove_dir_all(&dir);
    }
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

fn make_writable(dir: &Path) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        let _ = std::fs::set_permissions(dir, std::fs::Permissions::from_mode(0o755));
        for e in entries.flatten() {
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                make_writable(&e.path());
            }
        }
    }
}

/// One finished run of the binary.
struct Run {
    what: String,
    status: ExitStatus,
    stdout: Vec<u8>,
    stderr: Vec<u8>,
    elapsed: Duration,
    /// Peak resident memory seen in `/proc/<pid>/status` while it ran (KiB), 0 if unknown.
    peak_kib: u64,
}

impl Run {
    fn out(&self) -> String {
        String::from_utf8_lossy(&self.stdout).into_owned()
    }

    fn err(&self) -> String {
        String::from_utf8_lossy(&self.stderr).into_owned()
    }

    fn code(&self) -> Option<i32> {
        self.status.code()
    }

    /// The start of standard error, for assertion messages.
    fn err_excerpt(&self) -> String {
        excerpt(&self.err(), 3000)
    }
}

fn excerpt(s: &str, max: usize) -> String {
    if s.len() <= max {
        return s.to_string();
    }
    let mut end = max;
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}… ({} more bytes)", &s[..end], s.len() - end)
}

/// The binary with `args`, run from the repository root, standard input closed.
fn exodyn<I, S>(args: I) -> Command
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let mut c = Command::new(BIN);
    c.args(args)
        .current_dir(root())
        .stdin(Stdio::null())
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE");
    c
}

/// The binary under `sh` with resource limits: `fsize` 512-byte (or KiB) blocks of file
/// size (`SIGXFSZ` ignored, so writes fail with `EFBIG`: a disk that fills up) and
/// `vmem_kib` of address space.
fn limited<I, S>(fsize: Option<u64>, vmem_kib: Option<u64>, args: I) -> Command
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let mut script = String::from("trap '' XFSZ; ");
    if let Some(f) = fsize {
        script.push_str(&format!("ulimit -f {f} || exit 99; "));
    }
    if let Some(v) = vmem_kib {
        script.push_str(&format!("ulimit -v {v} || exit 99; "));
    }
    script.push_str("exec \"$0\" \"$@\"");
    let mut c = Command::new("sh");
    c.arg("-c")
        .arg(script)
        .arg(BIN)
        .args(args)
        .current_dir(root())
        .stdin(Stdio::null());
    c
}

fn describe(cmd: &Command) -> String {
    excerpt(&format!("{cmd:?}"), 400)
}

fn drain<R: Read + Send + 'static>(pipe: Option<R>) -> std::thread::JoinHandle<Vec<u8>> {
    std::thread::spawn(move || {
        let mut buf = Vec::new();
        if let Some(mut p) = pipe {
            let _ = p.read_to_end(&mut buf);
        }
        buf
    })
}

/// Resident-memory high-water mark of a running process, in KiB.
fn vm_hwm(pid: u32) -> u64 {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1).and_then(|n| n.parse().ok()))
        })
        .unwrap_or(0)
}

/// Waits for `child` at most `timeout`, polling; kills it and fails the test on a hang.
fn wait(child: &mut Child, what: &str, timeout: Duration) -> (ExitStatus, Duration, u64) {
    let start = Instant::now();
    let mut peak = 0;
    let mut nap = Duration::from_millis(1);
    loop {
        match child.try_wait() {
            Ok(Some(status)) => return (status, start.elapsed(), peak),
            Ok(None) => {}
            Err(e) => panic!("{what}: cannot wait: {e}"),
        }
        peak = peak.max(vm_hwm(child.id()));
        if start.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "{what}: no answer after {} s (a hang); killed",
                timeout.as_secs()
            );
        }
        std::thread::sleep(nap);
        nap = (nap * 2).min(Duration::from_millis(20));
    }
}

/// Runs `cmd` to completion (under `timeout`), capturing both streams.
fn run_for(mut cmd: Command, timeout: Duration) -> Run {
    let what = describe(&cmd);
    cmd.stdout(Stdio::piped()).stderr(Stdio::piped());
    let mut child = cmd
        .spawn()
        .unwrap_or_else(|e| panic!("{what}: cannot start: {e}"));
    let out = drain(child.stdout.take());
    let err = drain(child.stderr.take());
    let (status, elapsed, peak_kib) = wait(&mut child, &what, timeout);
    Run {
        what,
        status,
        stdout: out.join().unwrap_or_default(),
        stderr: err.join().unwrap_or_default(),
        elapsed,
        peak_kib,
    }
}

fn run(cmd: Command) -> Run {
    run_for(cmd, timeout())
}

/// Runs `cmd` with `input` written to its standard input (a pipe).
fn run_with_stdin(mut cmd: Command, input: Vec<u8>) -> Run {
    let what = describe(&cmd);
    cmd.stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = cmd
        .spawn()
        .unwrap_or_else(|e| panic!("{what}: cannot start: {e}"));
    let stdin = child.stdin.take();
    let writer = std::thread::spawn(move || {
        if let Some(mut s) = stdin {
            let _ = s.write_all(&input);
        }
    });
    let out = drain(child.stdout.take());
    let err = drain(child.stderr.take());
    let (status, elapsed, peak_kib) = wait(&mut child, &what, timeout());
    let _ = writer.join();
    Run {
        what,
        status,
        stdout: out.join().unwrap_or_default(),
        stderr: err.join().unwrap_or_default(),
        elapsed,
        peak_kib,
    }
}

/// The binary with `args` from the repository root.
fn ex<S: AsRef<OsStr>>(args: &[S]) -> Run {
    run(exodyn(args))
}

// ---------------------------------------------------------------------- contract 1, 2

/// Contract 1: an exit status (no signal) of 0, 1 or 2, and no panic text.
fn no_crash(r: &Run) {
    assert!(
        r.status.signal().is_none(),
        "{}: killed by signal {:?} (an abort or a crash)\nstderr:\n{}",
        r.what,
        r.status.signal(),
        r.err_excerpt()
    );
    let code = r.code().expect("an exit status");
    assert!(
        matches!(code, 0..=2),
        "{}: exit status {code} (101 is a panic)\nstderr:\n{}",
        r.what,
        r.err_excerpt()
    );
    let err = r.err();
    assert!(
        !err.contains("panicked at") && !err.contains("RUST_BACKTRACE"),
        "{}: a panic message on standard error:\n{}",
        r.what,
        r.err_excerpt()
    );
}

/// Whether `stderr` starts with `error:`, or with a `warning:` block followed by an
/// `error:` line.
fn starts_with_error(stderr: &str) -> bool {
    stderr.starts_with("error:")
        || (stderr.starts_with("warning:") && stderr.lines().any(|l| l.starts_with("error:")))
}

/// Contract 2: the run failed with exit status `code`, a message that starts with
/// `error:`, and (for bad input, status 2) nothing on standard output.
fn fails(r: &Run, code: i32) {
    no_crash(r);
    assert_eq!(
        r.code(),
        Some(code),
        "{}: expected exit status {code}\nstdout:\n{}\nstderr:\n{}",
        r.what,
        excerpt(&r.out(), 500),
        r.err_excerpt()
    );
    assert!(
        starts_with_error(&r.err()),
        "{}: standard error does not start with `error:`:\n{}",
        r.what,
        r.err_excerpt()
    );
    if code == 2 {
        assert!(
            r.stdout.is_empty(),
            "{}: bad input, yet standard output was written:\n{}",
            r.what,
            excerpt(&r.out(), 500)
        );
    }
}

/// The run succeeded.
fn succeeds(r: &Run) {
    no_crash(r);
    assert_eq!(
        r.code(),
        Some(0),
        "{}: expected success\nstderr:\n{}",
        r.what,
        r.err_excerpt()
    );
}

/// The diagnostic blocks of standard error (separated by blank lines).
fn blocks(stderr: &str) -> Vec<&str> {
    stderr.split("\n\n").collect()
}

/// Contract 2: some error block says `message` and points at `file:line:col` (`col` 0:
/// any column).
fn located(r: &Run, file: &str, line: usize, col: usize, message: &str) {
    let err = r.err();
    let at = if col == 0 {
        format!("{file}:{line}:")
    } else {
        format!("{file}:{line}:{col}")
    };
    let hit = blocks(&err).iter().any(|b| {
        b.starts_with("error:")
            && b.contains(message)
            && b.match_indices(&at).any(|(i, _)| {
                let rest = &b[i + at.len()..];
                // `file:1:1` must not match `file:1:12`.
                let next = rest.chars().next();
                if col == 0 {
                    next.is_some_and(|c| c.is_ascii_digit())
                } else {
                    !next.is_some_and(|c| c.is_ascii_digit())
                }
            })
    });
    assert!(
        hit,
        "{}: expected an error saying {message:?} at {at}\nstderr:\n{}",
        r.what,
        r.err_excerpt()
    );
}

/// What a table case expects.
#[derive(Clone, Copy, Debug)]
enum Expect {
    /// Exit status 0.
    Ok,
    /// Exit status 2, an error saying the text at line:column of the file.
    At(usize, usize, &'static str),
    /// Exit status 2, an error saying the text at that line (any column).
    AtLine(usize, &'static str),
    /// Exit status 2, an error saying the text (the problem has no place in the file).
    Unplaced(&'static str),
    /// Anything but a crash: success, or a well-formed error.
    Any,
}

const fn ok() -> Expect {
    Expect::Ok
}
const fn at(line: usize, col: usize, message: &'static str) -> Expect {
    Expect::At(line, col, message)
}
const fn at_line(line: usize, message: &'static str) -> Expect {
    Expect::AtLine(line, message)
}
const fn unplaced(message: &'static str) -> Expect {
    Expect::Unplaced(message)
}
const fn any() -> Expect {
    Expect::Any
}

impl Expect {
    fn is_error(self) -> bool {
        matches!(
            self,
            Expect::At(..) | Expect::AtLine(..) | Expect::Unplaced(..)
        )
    }
}

/// Checks `r` against `expect`, positions in `file` (as labelled in messages).
fn judge(r: &Run, file: &str, expect: Expect) {
    no_crash(r);
    match expect {
        Expect::Ok => succeeds(r),
        Expect::At(line, col, message) => {
            fails(r, 2);
            located(r, file, line, col, message);
        }
        Expect::AtLine(line, message) => {
            fails(r, 2);
            located(r, file, line, 0, message);
        }
        Expect::Unplaced(message) => {
            fails(r, 2);
            assert!(
                r.err().contains(message),
                "{}: expected an error saying {message:?}\nstderr:\n{}",
                r.what,
                r.err_excerpt()
            );
        }
        Expect::Any => {
            if r.code() != Some(0) {
                fails(r, 2);
            }
        }
    }
    assert!(
        r.stderr.len() < BOUNDED,
        "{}: {} bytes of standard error",
        r.what,
        r.stderr.len()
    );
}

// ---------------------------------------------------------------------- contract 3

/// A file tree as bytes: path relative to the snapshot root → contents (`None` for a
/// directory, `Some` for a file, the target for a link).
type Tree = BTreeMap<PathBuf, Option<Vec<u8>>>;

/// Everything at `path` (absent: `None`).
fn snapshot(path: &Path) -> Option<Tree> {
    let meta = std::fs::symlink_metadata(path).ok()?;
    let mut tree = Tree::new();
    if meta.is_dir() {
        walk(path, Path::new(""), &mut tree);
    } else if meta.file_type().is_symlink() {
        let target = std::fs::read_link(path).ok()?;
        tree.insert(
            PathBuf::from("->"),
            Some(target.into_os_string().into_vec()),
        );
    } else if meta.is_file() {
        tree.insert(PathBuf::new(), std::fs::read(path).ok());
    } else {
        tree.insert(PathBuf::from("(special)"), None);
    }
    Some(tree)
}

fn walk(dir: &Path, rel: &Path, tree: &mut Tree) {
    tree.insert(rel.to_path_buf(), None);
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let r = rel.join(e.file_name());
        match e.file_type() {
            Ok(t) if t.is_dir() => walk(&p, &r, tree),
            Ok(t) if t.is_symlink() => {
                let target = std::fs::read_link(&p).unwrap_or_default();
                tree.insert(r, Some(target.into_os_string().into_vec()));
            }
            _ => {
                tree.insert(r, std::fs::read(&p).ok());
            }
        }
    }
}

/// Temporary files exodyn may leave beside an output path in `dir`.
fn leftovers(dir: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut found: Vec<String> = entries
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| {
            n.contains(".exodyn-new-") || n.contains(".exodyn-old-") || n.ends_with(".tmp~")
        })
        .collect();
    found.sort();
    found
}

/// Contract 3: `path` is as `before` and nothing temporary is beside it.
fn untouched(r: &Run, path: &Path, before: &Option<Tree>) {
    let after = snapshot(path);
    assert!(
        &after == before,
        "{}: the output path {} changed although the run failed (before: {}, after: {})\nstderr:\n{}",
        r.what,
        path.display(),
        summary(before),
        summary(&after),
        r.err_excerpt()
    );
    no_leftovers(r, path);
}

fn no_leftovers(r: &Run, path: &Path) {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let left = leftovers(&parent);
    assert!(
        left.is_empty(),
        "{}: temporary files left beside {}: {left:?}",
        r.what,
        path.display()
    );
    if path.is_dir() {
        let inside = leftovers(path);
        assert!(
            inside.is_empty(),
            "{}: temporary files left in {}: {inside:?}",
            r.what,
            path.display()
        );
    }
}

fn summary(tree: &Option<Tree>) -> String {
    match tree {
        None => "absent".into(),
        Some(t) => {
            let names: Vec<String> = t
                .iter()
                .take(12)
                .map(|(p, c)| match c {
                    Some(b) => format!("{} ({} bytes)", p.display(), b.len()),
                    None => format!("{}/", p.display()),
                })
                .collect();
            format!("[{}]", names.join(", "))
        }
    }
}

// ---------------------------------------------------------------------- contract 4

/// Whether `c` may not appear raw in a generated file or a message: control characters
/// other than a newline, and the bidirectional-override characters.
fn unsafe_char(c: char) -> bool {
    (c.is_control() && c != '\n')
        || matches!(c, '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}' | '\u{2028}' | '\u{2029}')
}

/// The escaping `exodyn` documents for paths in messages and comments (`text::one_line`).
fn one_line(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control()
                || matches!(c, '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}' | '\u{2028}' | '\u{2029}')
            {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// No raw control or bidi character in `text` (tabs allowed when `tabs`).
fn no_raw_unsafe(what: &str, text: &str, tabs: bool) {
    if let Some((i, c)) = text
        .char_indices()
        .find(|&(_, c)| unsafe_char(c) && !(tabs && c == '\t'))
    {
        panic!(
            "{what}: raw {:?} at byte {i}: …{}…",
            c,
            excerpt(
                &text[i.saturating_sub(80)..].escape_debug().to_string(),
                240
            )
        );
    }
}

/// A TOML basic string's value (the text between the quotes, escapes resolved).
fn toml_basic_string(s: &str) -> Option<(String, &str)> {
    let s = s.strip_prefix('"')?;
    let mut out = String::new();
    let mut chars = s.char_indices();
    while let Some((i, c)) = chars.next() {
        match c {
            '"' => return Some((out, &s[i + 1..])),
            '\\' => {
                let (_, e) = chars.next()?;
                match e {
                    '"' => out.push('"'),
                    '\\' => out.push('\\'),
                    'n' => out.push('\n'),
                    'r' => out.push('\r'),
                    't' => out.push('\t'),
                    'b' => out.push('\u{8}'),
                    'f' => out.push('\u{c}'),
                    'u' | 'U' => {
                        let n = if e == 'u' { 4 } else { 8 };
                        let hex: String = (0..n)
                            .filter_map(|_| chars.next().map(|(_, h)| h))
                            .collect();
                        out.push(char::from_u32(u32::from_str_radix(&hex, 16).ok()?)?);
                    }
                    _ => return None,
                }
            }
            c if c.is_control() && c != '\t' => return None,
            c => out.push(c),
        }
    }
    None
}

/// Contract 4 for a generated `Cargo.toml`: only the lines exodyn writes, every value a
/// well-formed TOML string; returns the runtime path it names.
/// How a generated crate depends on the runtime.
#[derive(Debug, PartialEq, Eq)]
enum Runtime {
    /// By version: this one's.
    Version,
    /// By path (`--runtime-path`), with the path as the manifest holds it.
    Path(String),
}

/// The runtime version a generated crate asks for: the workspace's.
const RUNTIME_VERSION: &str = env!("CARGO_PKG_VERSION");

fn check_manifest(text: &str, package: &str) -> Runtime {
    no_raw_unsafe("Cargo.toml", text, false);
    let mut tables = Vec::new();
    let mut runtime = None;
    for line in text.lines() {
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if line.starts_with('[') {
            tables.push(line.to_string());
            continue;
        }
        let (key, value) = line
            .split_once(" = ")
            .unwrap_or_else(|| panic!("Cargo.toml: unexpected line {line:?}\n{text}"));
        match key {
            "name" => {
                let (v, rest) = toml_basic_string(value).expect("a TOML string");
                assert_eq!(v, package, "{text}");
                assert!(rest.is_empty(), "{line:?}");
            }
            "version" | "edition" => {
                let (_, rest) = toml_basic_string(value).expect("a TOML string");
                assert!(rest.is_empty(), "{line:?}");
            }
            "publish" => assert_eq!(value, "false"),
            "exodyn-runtime" => {
                // `"<version>"` (the default) or `{ path = "<path>", version = "<version>" }`.
                let dependency = match value.strip_prefix("{ path = ") {
                    Some(inner) => {
                        let (path, rest) = toml_basic_string(inner).expect("a TOML string");
                        let rest = rest
                            .strip_prefix(", version = ")
                            .unwrap_or_else(|| panic!("Cargo.toml: no version: {line:?}"));
                        let (version, rest) = toml_basic_string(rest).expect("a TOML string");
                        assert_eq!(rest, " }", "Cargo.toml: text after the path: {line:?}");
                        assert_eq!(version, RUNTIME_VERSION, "{line:?}");
                        Runtime::Path(path)
                    }
                    None => {
                        let (version, rest) = toml_basic_string(value).expect("a TOML string");
                        assert!(
                            rest.is_empty(),
                            "Cargo.toml: text after the version: {line:?}"
                        );
                        assert_eq!(version, RUNTIME_VERSION, "{line:?}");
                        Runtime::Version
                    }
                };
                runtime = Some(dependency);
            }
            _ => panic!("Cargo.toml: unexpected key in {line:?}\n{text}"),
        }
    }
    assert_eq!(
        tables,
        ["[package]", "[dependencies]", "[workspace]"],
        "Cargo.toml tables:\n{text}"
    );
    runtime.expect("an exodyn-runtime dependency")
}

/// Contract 4 for generated Rust: no raw control or bidi character, and no line outside
/// comments that holds injected code.
fn check_rust(name: &str, text: &str) {
    no_raw_unsafe(name, text, false);
    assert!(
        text.starts_with("// @generated by exodyn-codegen"),
        "{name}: {}",
        excerpt(text, 200)
    );
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        if t.starts_with("//") {
            continue;
        }
        assert!(
            !t.contains("compile_error") && !t.contains("pwned") && !t.starts_with("*/"),
            "{name}:{}: injected code: {line:?}",
            i + 1
        );
    }
}

/// Contract 4 for the crate at `dir`: its three files, checked.
fn check_crate(dir: &Path, model: &str) -> Runtime {
    let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).expect("Cargo.toml");
    let runtime = check_manifest(&manifest, &model.replace('_', "-"));
    let lib = std::fs::read_to_string(dir.join("src/lib.rs")).expect("src/lib.rs");
    check_rust("src/lib.rs", &lib);
    for line in lib.lines() {
        let t = line.trim();
        let known = t.is_empty()
            || t.starts_with("//")
            || t == "#![no_std]"
            || t == "pub use exodyn_runtime::Real;"
            || t.starts_with("#[allow(clippy::approx_constant")
            || t == format!("pub mod {model} {{")
            || t == format!("include!(\"{model}.rs\");")
            || t == "}";
        assert!(known, "src/lib.rs: unexpected line {line:?}\n{lib}");
    }
    let code = std::fs::read_to_string(dir.join(format!("src/{model}.rs"))).expect("module");
    check_rust(&format!("src/{model}.rs"), &code);
    let mut entries: Vec<String> = std::fs::read_dir(dir.join("src"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    entries.sort();
    let mut expected = vec!["lib.rs".to_string(), format!("{model}.rs")];
    expected.sort();
    assert_eq!(entries, expected, "src/ holds other files");
    runtime
}

// ---------------------------------------------------------------------- table cases

/// A committed model file: `check` it; when it is bad, `generate --out` must fail alike
/// and create nothing; when it is good, `generate` must print the module.
fn model_case(case: &str, file: &str, expect: Expect) {
    let rel = format!("cli/tests/hostile/{file}");
    let r = ex(&["check", &rel]);
    judge(&r, &rel, expect);
    if expect.is_error() {
        let dir = scratch(case).join("crate");
        let g = ex(&[
            OsStr::new("generate"),
            OsStr::new(&rel),
            OsStr::new("--out"),
            dir.as_os_str(),
        ]);
        judge(&g, &rel, expect);
        untouched(&g, &dir, &None);
    } else if r.code() == Some(0) {
        let g = ex(&["generate", &rel]);
        succeeds(&g);
        assert!(g.out().starts_with("// @generated by exodyn-codegen"));
    }
}

/// A committed patient file, given to the Cass 5 model.
fn patient_case(case: &str, file: &str, expect: Expect) {
    let rel = format!("cli/tests/hostile/{file}");
    let r = ex(&["check", CASS5, "--patient", &rel]);
    judge(&r, &rel, expect);
    if expect.is_error() {
        let dir = scratch(case).join("crate");
        let g = ex(&[
            OsStr::new("generate"),
            OsStr::new(CASS5),
            OsStr::new("--patient"),
            OsStr::new(&rel),
            OsStr::new("--out"),
            dir.as_os_str(),
        ]);
        judge(&g, &rel, expect);
        untouched(&g, &dir, &None);
    }
}

/// A committed states file, evaluated for the two-link pendulum.
fn states_case(_case: &str, file: &str, expect: Expect) {
    let rel = format!("cli/tests/hostile/{file}");
    let r = ex(&["eval", PENDULUM, "--states", &rel]);
    judge(&r, &rel, expect);
    if r.code() == Some(0) {
        let v: serde_json::Value = serde_json::from_slice(&r.stdout)
            .unwrap_or_else(|e| panic!("{}: output is not JSON: {e}", r.what));
        let list = v.as_array().expect("a JSON list");
        for (k, state) in list.iter().enumerate() {
            // The documented output is numbers (whole `inverse_dynamics` and
            // `forward_dynamics` are `null` without `qdd` or `tau`): a `null` inside a
            // result is a non-finite value that was silently dropped.
            for (key, value) in state.as_object().expect("an object per state") {
                let optional = key == "inverse_dynamics" || key == "forward_dynamics";
                assert!(
                    (optional && value.is_null()) || only_numbers(value),
                    "{}: state {k}: `{key}` holds a non-number: {value}",
                    r.what
                );
            }
        }
    }
}

/// Whether `v` is a number or nested lists of numbers.
fn only_numbers(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Number(_) => true,
        serde_json::Value::Array(a) => a.iter().all(only_numbers),
        _ => false,
    }
}

macro_rules! table {
    ($runner:ident { $($name:ident: $file:literal => $expect:expr;)* }) => {
        $(
            #[test]
            fn $name() {
                $runner(stringify!($name), $file, $expect);
            }
        )*
    };
}

mod big;
mod names;
mod outputs;
mod paths;
mod stdout;
mod streams;
mod tables;
mod usage;

// Helpers one family shares with another.
#[allow(unused_imports)]
use {big::*, names::*, outputs::*, paths::*, stdout::*, streams::*, usage::*};
