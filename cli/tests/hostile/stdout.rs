//! Closed and full standard output.

use super::*;

// ============================================================================ closed and full standard output

/// Runs `cmd`, reads `keep` bytes of its standard output and closes the pipe.
pub(crate) fn closing_stdout_after(mut cmd: Command, keep: usize) -> Run {
    let what = describe(&cmd);
    cmd.stdout(Stdio::piped()).stderr(Stdio::piped());
    let mut child = cmd.spawn().expect("starts");
    let err = drain(child.stderr.take());
    let mut stdout = child.stdout.take().expect("a pipe");
    let mut head = vec![0u8; keep];
    let mut got = 0;
    while got < keep {
        match stdout.read(&mut head[got..]) {
            Ok(0) | Err(_) => break,
            Ok(n) => got += n,
        }
    }
    drop(stdout);
    let (status, elapsed, peak_kib) = wait(&mut child, &what, timeout());
    head.truncate(got);
    Run {
        what,
        status,
        stdout: head,
        stderr: err.join().unwrap_or_default(),
        elapsed,
        peak_kib,
    }
}

pub(crate) fn closed_pipe<S: AsRef<OsStr>>(args: &[S]) {
    let r = closing_stdout_after(exodyn(args), 5);
    no_crash(&r);
    assert_eq!(
        r.code(),
        Some(0),
        "{}: a closed pipe is not a failure\n{}",
        r.what,
        r.err_excerpt()
    );
    assert!(r.stderr.is_empty(), "{}: {}", r.what, r.err_excerpt());
}

pub(crate) fn full_stdout<S: AsRef<OsStr>>(args: &[S]) {
    let mut cmd = exodyn(args);
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full");
    let Ok(full) = full else {
        missing_tool("no /dev/full");
        return;
    };
    cmd.stdout(full).stderr(Stdio::piped());
    let what = describe(&cmd);
    let mut child = cmd.spawn().expect("starts");
    let err = drain(child.stderr.take());
    let (status, elapsed, peak_kib) = wait(&mut child, &what, timeout());
    let r = Run {
        what,
        status,
        stdout: Vec::new(),
        stderr: err.join().unwrap_or_default(),
        elapsed,
        peak_kib,
    };
    fails(&r, 1);
    assert!(r.err().contains("standard output"), "{}", r.err_excerpt());
}

#[test]
fn closed_pipe_ops() {
    closed_pipe(&["ops", PENDULUM]);
}

#[test]
fn closed_pipe_generate() {
    closed_pipe(&["generate", PENDULUM]);
}

#[test]
fn closed_pipe_urdf() {
    closed_pipe(&["urdf", PENDULUM]);
}

#[test]
fn closed_pipe_chain() {
    closed_pipe(&["chain", "--n", "1000"]);
}

#[test]
fn closed_pipe_demo() {
    closed_pipe(&["demo"]);
}

#[test]
fn closed_pipe_help() {
    closed_pipe(&["--help"]);
}

#[test]
fn closed_pipe_anthropometry() {
    closed_pipe(&["anthropometry", CASS5, "--json"]);
}

#[test]
fn closed_pipe_eval_of_many_states() {
    let state = r#"{"q": [0.1, 0.2], "qd": [0.3, -0.4]}"#;
    let text = format!("[{}]", vec![state; 20_000].join(","));
    let path = write_case("closed_pipe_eval", "s.json", text);
    closed_pipe(&[
        OsStr::new("eval"),
        OsStr::new(PENDULUM),
        OsStr::new("--states"),
        path.as_os_str(),
    ]);
}

#[test]
fn full_stdout_ops() {
    full_stdout(&["ops", PENDULUM]);
}

#[test]
fn full_stdout_generate() {
    full_stdout(&["generate", PENDULUM]);
}

#[test]
fn full_stdout_check() {
    full_stdout(&["check", PENDULUM]);
}

#[test]
fn full_stdout_eval() {
    full_stdout(&[
        "eval",
        PENDULUM,
        "--states",
        "cli/tests/hostile/states/negative_zero_and_exponents.json",
    ]);
}

#[test]
fn full_stdout_help() {
    full_stdout(&["--help"]);
}

#[test]
fn full_stdout_version() {
    full_stdout(&["--version"]);
}

#[test]
fn full_stdout_chain() {
    full_stdout(&["chain", "--n", "10"]);
}

/// Standard error to `/dev/full`: the status still says what happened.
#[test]
fn full_stderr_keeps_the_status() {
    let mut cmd = exodyn(["check", "cli/tests/hostile/schema/negative_mass.yaml"]);
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        missing_tool("no /dev/full");
        return;
    };
    cmd.stdout(Stdio::null()).stderr(full);
    let status = cmd.status().expect("runs");
    assert_eq!(status.code(), Some(2), "{status:?}");
}
