//! Output paths: atomic writes, refused targets, previous crates, full disks.

use super::*;

// ============================================================================ output paths

/// Whether file permissions bind (they do not for root): a write into a 0555
/// directory must fail.
pub(crate) fn permissions_bind(dir: &Path) -> bool {
    let probe = dir.join("probe");
    std::fs::create_dir_all(&probe).unwrap();
    std::fs::set_permissions(&probe, std::fs::Permissions::from_mode(0o555)).unwrap();
    let binds = std::fs::write(probe.join("x"), "x").is_err();
    std::fs::set_permissions(&probe, std::fs::Permissions::from_mode(0o755)).unwrap();
    let _ = std::fs::remove_dir_all(&probe);
    binds
}

pub(crate) fn generate_into(out: &Path) -> Run {
    ex(&[
        OsStr::new("generate"),
        OsStr::new(PENDULUM),
        OsStr::new("--out"),
        out.as_os_str(),
    ])
}

pub(crate) fn bad_model(case: &str) -> PathBuf {
    write_case(case, "bad.yaml", ONE.replace("mass: 1,", "mass: -1,"))
}

#[test]
fn out_empty_for_generate() {
    let dir = scratch("out_empty_generate");
    let before = snapshot(&dir);
    let model = root().join(PENDULUM);
    let mut c = exodyn([
        OsStr::new("generate"),
        model.as_os_str(),
        OsStr::new("--out"),
        OsStr::new(""),
    ]);
    c.current_dir(&dir);
    let r = run(c);
    fails(&r, 2);
    assert_eq!(snapshot(&dir), before, "the current directory changed");
}

#[test]
fn out_empty_for_urdf_chain_and_demo() {
    let dir = scratch("out_empty_others");
    let before = snapshot(&dir);
    for args in [
        &["urdf", root().join(PENDULUM).to_str().unwrap(), "--out", ""][..],
        &["chain", "--n", "2", "--out", ""],
        &["demo", "--out", ""],
    ] {
        let mut c = exodyn(args);
        c.current_dir(&dir);
        let r = run(c);
        fails(&r, 2);
        assert_eq!(
            snapshot(&dir),
            before,
            "{args:?}: the current directory changed"
        );
    }
}

#[test]
fn out_in_a_read_only_directory() {
    let dir = scratch("out_read_only");
    if !permissions_bind(&dir) {
        eprintln!("skipped: running as root, permissions do not bind (see the ulimit cases)");
        return;
    }
    let ro = dir.join("ro");
    std::fs::create_dir_all(&ro).unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    // An I/O failure: exit status 1.
    let out = ro.join("crate");
    let r = generate_into(&out);
    fails(&r, 1);
    untouched(&r, &out, &None);
    let f = ro.join("m.urdf");
    let r = ex(&[
        OsStr::new("urdf"),
        OsStr::new(PENDULUM),
        OsStr::new("--out"),
        f.as_os_str(),
    ]);
    fails(&r, 1);
    untouched(&r, &f, &None);
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
}

#[test]
fn out_is_an_existing_regular_file() {
    let dir = scratch("out_file");
    let out = dir.join("crate");
    std::fs::write(&out, "precious\n").unwrap();
    let before = snapshot(&out);
    let r = generate_into(&out);
    fails(&r, 2);
    untouched(&r, &out, &before);
}

#[test]
fn out_is_a_non_empty_directory_that_is_not_a_crate() {
    let dir = scratch("out_foreign_dir");
    let out = dir.join("crate");
    std::fs::create_dir_all(out.join("src")).unwrap();
    std::fs::write(out.join("notes.txt"), "precious\n").unwrap();
    std::fs::write(out.join("src/main.rs"), "fn main() {}\n").unwrap();
    let before = snapshot(&out);
    let r = generate_into(&out);
    fails(&r, 2);
    untouched(&r, &out, &before);
}

#[test]
fn out_is_a_foreign_cargo_crate() {
    let dir = scratch("out_foreign_crate");
    let out = dir.join("crate");
    std::fs::create_dir_all(out.join("src")).unwrap();
    std::fs::write(out.join("Cargo.toml"), "[package]\nname = \"mine\"\n").unwrap();
    std::fs::write(out.join("src/lib.rs"), "// mine\n").unwrap();
    let before = snapshot(&out);
    let r = generate_into(&out);
    fails(&r, 2);
    untouched(&r, &out, &before);
}

#[test]
fn out_is_an_empty_directory() {
    let dir = scratch("out_empty_dir");
    let out = dir.join("crate");
    std::fs::create_dir_all(&out).unwrap();
    let r = generate_into(&out);
    succeeds(&r);
    check_crate(&out, "two_link_pendulum");
    no_leftovers(&r, &out);
}

#[test]
fn out_with_missing_parents() {
    let dir = scratch("out_missing_parents");
    let out = dir.join("a/b/c/crate");
    let r = generate_into(&out);
    succeeds(&r);
    check_crate(&out, "two_link_pendulum");
    no_leftovers(&r, &out);
}

#[test]
fn out_with_a_trailing_slash() {
    let dir = scratch("out_trailing_slash");
    let out = format!("{}/crate/", dir.display());
    let r = ex(&["generate", PENDULUM, "--out", &out]);
    succeeds(&r);
    check_crate(&dir.join("crate"), "two_link_pendulum");
    no_leftovers(&r, &dir.join("crate"));
}

#[test]
fn out_is_the_current_empty_directory() {
    let dir = scratch("out_dot");
    let here = dir.join("here");
    std::fs::create_dir_all(&here).unwrap();
    let model = root().join(PENDULUM);
    let mut c = exodyn([
        OsStr::new("generate"),
        model.as_os_str(),
        OsStr::new("--out"),
        OsStr::new("."),
    ]);
    c.current_dir(&here);
    let r = run(c);
    no_crash(&r);
    // Writing into the empty current directory is a fair request; if refused, it is
    // bad usage (2) with a reason, not an I/O failure.
    if r.code() == Some(0) {
        check_crate(&here, "two_link_pendulum");
    } else {
        fails(&r, 2);
        assert_eq!(snapshot(&here), Some(Tree::from([(PathBuf::new(), None)])));
    }
    no_leftovers(&r, &here);
}

#[test]
fn out_is_a_symlink_to_a_directory() {
    let dir = scratch("out_symlink");
    std::fs::create_dir_all(dir.join("target_dir")).unwrap();
    let out = dir.join("crate");
    std::os::unix::fs::symlink("target_dir", &out).unwrap();
    let before = snapshot(&out);
    let r = generate_into(&out);
    no_crash(&r);
    if r.code() != Some(0) {
        fails(&r, 2);
        untouched(&r, &out, &before);
    }
}

#[test]
fn out_through_a_regular_file() {
    let dir = scratch("out_through_file");
    std::fs::write(dir.join("file"), "x").unwrap();
    let out = dir.join("file/crate");
    let r = generate_into(&out);
    no_crash(&r);
    assert_ne!(r.code(), Some(0));
    assert!(starts_with_error(&r.err()), "{}", r.err());
    no_leftovers(&r, &dir.join("file"));
    assert_eq!(std::fs::read(dir.join("file")).unwrap(), b"x");
}

/// A previous crate is replaced as a whole, keeping its `target/` and `Cargo.lock`.
#[test]
fn out_is_a_previous_crate() {
    let dir = scratch("out_previous");
    let out = dir.join("crate");
    succeeds(&generate_into(&out));
    std::fs::create_dir_all(out.join("target/debug")).unwrap();
    std::fs::write(out.join("target/debug/artifact"), "build output").unwrap();
    std::fs::write(out.join("Cargo.lock"), "# lock\n").unwrap();
    std::fs::write(out.join("src/two_link_pendulum.rs"), "// edited by hand\n").unwrap();
    let r = generate_into(&out);
    succeeds(&r);
    check_crate(&out, "two_link_pendulum");
    assert_eq!(
        std::fs::read_to_string(out.join("target/debug/artifact")).unwrap(),
        "build output"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("Cargo.lock")).unwrap(),
        "# lock\n"
    );
    no_leftovers(&r, &out);
}

/// The crate of another model: its module is gone afterwards.
#[test]
fn out_is_a_crate_of_another_model() {
    let dir = scratch("out_other_model");
    let out = dir.join("crate");
    let model = write_case("out_other_model_src", "m.yaml", ONE);
    let first = ex(&[
        OsStr::new("generate"),
        model.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    succeeds(&first);
    assert!(out.join("src/hostile.rs").exists());
    let r = generate_into(&out);
    succeeds(&r);
    assert!(
        !out.join("src/hostile.rs").exists(),
        "the stale module of the other model is still there"
    );
    check_crate(&out, "two_link_pendulum");
    no_leftovers(&r, &out);
}

/// A crate with a file exodyn did not write at its top: refused, untouched.
#[test]
fn out_is_a_crate_with_a_foreign_top_level_file() {
    let dir = scratch("out_crate_foreign_top");
    let out = dir.join("crate");
    succeeds(&generate_into(&out));
    std::fs::write(out.join("README.md"), "mine\n").unwrap();
    let before = snapshot(&out);
    let r = generate_into(&out);
    fails(&r, 2);
    untouched(&r, &out, &before);
}

/// A crate with a file exodyn did not write in `src/`: replacing `src/` wholesale
/// deletes the user's file. The same rule as at the top must hold: refuse (or keep it).
#[test]
fn out_is_a_crate_with_a_foreign_file_in_src() {
    let dir = scratch("out_crate_foreign_src");
    let out = dir.join("crate");
    succeeds(&generate_into(&out));
    std::fs::write(out.join("src/extra.rs"), "// mine, not generated\n").unwrap();
    let before = snapshot(&out);
    let r = generate_into(&out);
    no_crash(&r);
    if r.code() == Some(0) {
        assert_eq!(
            std::fs::read_to_string(out.join("src/extra.rs"))
                .ok()
                .as_deref(),
            Some("// mine, not generated\n"),
            "{}: the user's src/extra.rs was deleted without a word",
            r.what
        );
    } else {
        fails(&r, 2);
        untouched(&r, &out, &before);
    }
}

/// A bad model over a previous crate: the crate stays byte-identical.
#[test]
fn bad_model_over_a_previous_crate() {
    let dir = scratch("bad_over_previous");
    let out = dir.join("crate");
    succeeds(&generate_into(&out));
    std::fs::write(out.join("Cargo.lock"), "# lock\n").unwrap();
    let before = snapshot(&out);
    let bad = bad_model("bad_over_previous_model");
    let r = ex(&[
        OsStr::new("generate"),
        bad.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    fails(&r, 2);
    untouched(&r, &out, &before);
}

/// A disk that fills up (`ulimit -f`) while the crate is written: an I/O failure (exit
/// status 1), and the output path is as before, absent or the previous crate.
#[test]
fn disk_full_during_generate_into_a_new_directory() {
    let dir = scratch("full_generate_new");
    let out = dir.join("crate");
    let r = run(limited(
        Some(1),
        None,
        [
            OsStr::new("generate"),
            OsStr::new(CASS5),
            OsStr::new("--out"),
            out.as_os_str(),
        ],
    ));
    fails(&r, 1);
    untouched(&r, &out, &None);
}

#[test]
fn disk_full_during_generate_over_a_previous_crate() {
    let dir = scratch("full_generate_previous");
    let out = dir.join("crate");
    succeeds(&generate_into(&out));
    std::fs::create_dir_all(out.join("target")).unwrap();
    std::fs::write(out.join("Cargo.lock"), "# lock\n").unwrap();
    let before = snapshot(&out);
    let r = run(limited(
        Some(1),
        None,
        [
            OsStr::new("generate"),
            OsStr::new(CASS5),
            OsStr::new("--out"),
            out.as_os_str(),
        ],
    ));
    fails(&r, 1);
    untouched(&r, &out, &before);
}

#[test]
fn disk_full_during_urdf_out() {
    let dir = scratch("full_urdf");
    let out = dir.join("m.urdf");
    let r = run(limited(
        Some(1),
        None,
        [
            OsStr::new("urdf"),
            OsStr::new(CASS5),
            OsStr::new("--out"),
            out.as_os_str(),
        ],
    ));
    fails(&r, 1);
    untouched(&r, &out, &None);
}

#[test]
fn disk_full_during_urdf_out_over_a_previous_file() {
    let dir = scratch("full_urdf_previous");
    let out = dir.join("m.urdf");
    std::fs::write(&out, "<robot/>\n").unwrap();
    let before = snapshot(&out);
    let r = run(limited(
        Some(1),
        None,
        [
            OsStr::new("urdf"),
            OsStr::new(CASS5),
            OsStr::new("--out"),
            out.as_os_str(),
        ],
    ));
    fails(&r, 1);
    untouched(&r, &out, &before);
}

#[test]
fn disk_full_during_chain_out() {
    let dir = scratch("full_chain");
    let out = dir.join("chain.yaml");
    let r = run(limited(
        Some(1),
        None,
        [
            OsStr::new("chain"),
            OsStr::new("--n"),
            OsStr::new("100"),
            OsStr::new("--out"),
            out.as_os_str(),
        ],
    ));
    fails(&r, 1);
    untouched(&r, &out, &None);
}

#[test]
fn disk_full_during_demo_out() {
    let dir = scratch("full_demo");
    let out = dir.join("demo");
    std::fs::create_dir_all(&out).unwrap();
    let before = snapshot(&out);
    let r = run(limited(
        Some(1),
        None,
        [OsStr::new("demo"), OsStr::new("--out"), out.as_os_str()],
    ));
    fails(&r, 1);
    untouched(&r, &out, &before);
}

/// `demo --out D` writes two files: when the second cannot be written, the first must
/// not stay behind (all or nothing).
#[test]
fn demo_out_is_all_or_nothing() {
    let dir = scratch("demo_partial");
    let out = dir.join("demo");
    std::fs::create_dir_all(out.join("two_link_pendulum.txt")).unwrap();
    let before = snapshot(&out);
    let r = ex(&[OsStr::new("demo"), OsStr::new("--out"), out.as_os_str()]);
    no_crash(&r);
    assert_ne!(r.code(), Some(0));
    assert!(starts_with_error(&r.err()), "{}", r.err());
    untouched(&r, &out, &before);
}

#[test]
fn demo_out_into_a_missing_directory() {
    let dir = scratch("demo_missing");
    let out = dir.join("nope/demo");
    let r = ex(&[OsStr::new("demo"), OsStr::new("--out"), out.as_os_str()]);
    no_crash(&r);
    if r.code() != Some(0) {
        assert!(starts_with_error(&r.err()), "{}", r.err());
        untouched(&r, &out, &None);
    }
}

#[test]
fn urdf_out_is_a_directory() {
    let dir = scratch("urdf_dir");
    let out = dir.join("m.urdf");
    std::fs::create_dir_all(&out).unwrap();
    let before = snapshot(&out);
    let r = ex(&[
        OsStr::new("urdf"),
        OsStr::new(PENDULUM),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    no_crash(&r);
    assert_ne!(r.code(), Some(0));
    assert!(starts_with_error(&r.err()), "{}", r.err());
    untouched(&r, &out, &before);
}

#[test]
fn urdf_out_with_a_missing_parent() {
    let dir = scratch("urdf_missing_parent");
    let out = dir.join("nope/m.urdf");
    let r = ex(&[
        OsStr::new("urdf"),
        OsStr::new(PENDULUM),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    no_crash(&r);
    if r.code() != Some(0) {
        assert!(starts_with_error(&r.err()), "{}", r.err());
        untouched(&r, &out, &None);
    }
}

#[test]
fn urdf_of_a_bad_model_leaves_the_previous_file() {
    let dir = scratch("urdf_bad");
    let out = dir.join("m.urdf");
    std::fs::write(&out, "<robot/>\n").unwrap();
    let before = snapshot(&out);
    let bad = bad_model("urdf_bad_model");
    let r = ex(&[
        OsStr::new("urdf"),
        bad.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    fails(&r, 2);
    untouched(&r, &out, &before);
}

#[test]
fn urdf_out_overwrites_a_previous_file() {
    let dir = scratch("urdf_previous");
    let out = dir.join("m.urdf");
    std::fs::write(&out, "<robot/>\n").unwrap();
    let r = ex(&[
        OsStr::new("urdf"),
        OsStr::new(PENDULUM),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    succeeds(&r);
    assert!(std::fs::read_to_string(&out)
        .unwrap()
        .contains("<robot name=\"two_link_pendulum\">"));
    no_leftovers(&r, &out);
}

/// A device node at the output path (here a copy of `/dev/null` made with mknod in a
/// scratch directory): writing through a temporary file and a rename replaces the
/// device with a regular file; for the real `/dev/null`, as root, that breaks the
/// machine. The node must stay a device.
/// Makes a character device like `/dev/null` at `path`; false (the case skipped, or a
/// failure under `CI` when `mknod` is missing) when it cannot.
fn null_device(path: &Path) -> bool {
    match Command::new("mknod")
        .arg(path)
        .args(["c", "1", "3"])
        .status()
    {
        Err(_) => {
            missing_tool("mknod is not available");
            false
        }
        // Not a missing tool: this user may not make device nodes (no CAP_MKNOD).
        Ok(s) if !s.success() => {
            eprintln!("skipped: mknod is not permitted here");
            false
        }
        Ok(_) => true,
    }
}

#[test]
fn urdf_out_is_a_device_node() {
    let dir = scratch("urdf_device");
    let out = dir.join("null");
    if !null_device(&out) {
        return;
    }
    let r = ex(&[
        OsStr::new("urdf"),
        OsStr::new(PENDULUM),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    no_crash(&r);
    let kind = std::fs::symlink_metadata(&out).unwrap().file_type();
    assert!(
        kind.is_char_device(),
        "{}: the device node at the output path was replaced by a regular file",
        r.what
    );
    no_leftovers(&r, &out);
}

#[test]
fn chain_out_is_a_device_node() {
    let dir = scratch("chain_device");
    let out = dir.join("null");
    if !null_device(&out) {
        return;
    }
    let r = ex(&[
        OsStr::new("chain"),
        OsStr::new("--n"),
        OsStr::new("3"),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    no_crash(&r);
    let kind = std::fs::symlink_metadata(&out).unwrap().file_type();
    assert!(
        kind.is_char_device(),
        "{}: the device node at the output path was replaced by a regular file",
        r.what
    );
}

/// A FIFO at the output path with nobody reading: the binary must not wait forever.
#[test]
fn urdf_out_is_a_fifo() {
    let dir = scratch("urdf_fifo");
    let out = dir.join("m.urdf");
    if !mkfifo(&out) {
        missing_tool("mkfifo is not available");
        return;
    }
    let r = run_for(
        exodyn([
            OsStr::new("urdf"),
            OsStr::new(PENDULUM),
            OsStr::new("--out"),
            out.as_os_str(),
        ]),
        hang_limit(5),
    );
    no_crash(&r);
}

#[test]
fn chain_out_overwrites_and_leaves_nothing() {
    let dir = scratch("chain_out");
    let out = dir.join("c.yaml");
    std::fs::write(&out, "old\n").unwrap();
    let r = ex(&[
        OsStr::new("chain"),
        OsStr::new("--n"),
        OsStr::new("3"),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    succeeds(&r);
    assert!(std::fs::read_to_string(&out)
        .unwrap()
        .starts_with("# A 3-link"));
    no_leftovers(&r, &out);
}

/// A crate directory the user put under version control: `.git` is not exodyn's.
#[test]
fn out_is_a_crate_with_a_git_directory() {
    let dir = scratch("out_crate_git");
    let out = dir.join("crate");
    succeeds(&generate_into(&out));
    std::fs::create_dir_all(out.join(".git")).unwrap();
    std::fs::write(out.join(".git/HEAD"), "ref: refs/heads/main\n").unwrap();
    let before = snapshot(&out);
    let r = generate_into(&out);
    fails(&r, 2);
    untouched(&r, &out, &before);
}

/// Four `generate --out` into one directory at once: each succeeds or fails cleanly
/// (an I/O failure, status 1, is fair for the losers), and what is left is one whole
/// crate with nothing temporary beside it.
#[test]
fn concurrent_generates_into_one_directory() {
    let dir = scratch("concurrent");
    let out = dir.join("crate");
    for round in 0..3 {
        let children: Vec<(String, Child)> = (0..4)
            .map(|_| {
                let mut c = exodyn([
                    OsStr::new("generate"),
                    OsStr::new(PENDULUM),
                    OsStr::new("--out"),
                    out.as_os_str(),
                ]);
                c.stdout(Stdio::null()).stderr(Stdio::piped());
                (describe(&c), c.spawn().expect("starts"))
            })
            .collect();
        let mut successes = 0;
        for (what, mut child) in children {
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
            no_crash(&r);
            if r.code() == Some(0) {
                successes += 1;
            } else {
                assert!(starts_with_error(&r.err()), "{}", r.err_excerpt());
            }
        }
        assert!(successes >= 1, "round {round}: no run succeeded");
        check_crate(&out, "two_link_pendulum");
        let left = leftovers(&dir);
        assert!(
            left.is_empty(),
            "round {round}: temporary files left: {left:?}"
        );
    }
}

#[test]
fn chain_out_into_a_missing_directory() {
    let dir = scratch("chain_missing_dir");
    let out = dir.join("nope/c.yaml");
    let r = ex(&[
        OsStr::new("chain"),
        OsStr::new("--n"),
        OsStr::new("3"),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    no_crash(&r);
    if r.code() != Some(0) {
        assert!(starts_with_error(&r.err()), "{}", r.err());
        untouched(&r, &out, &None);
    }
}

#[test]
fn urdf_of_a_bad_model_creates_nothing() {
    let dir = scratch("urdf_bad_absent");
    let out = dir.join("m.urdf");
    let bad = bad_model("urdf_bad_absent_model");
    let r = ex(&[
        OsStr::new("urdf"),
        bad.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    fails(&r, 2);
    untouched(&r, &out, &None);
}

/// The model file given as its own patient: the patient's errors, in that file.
#[test]
fn model_given_as_its_own_patient() {
    let r = ex(&["check", CASS5, "--patient", CASS5]);
    judge(&r, CASS5, at(13, 1, "unknown field `patient`"));
}

/// A YAML file given as the states: a JSON error at its first line.
#[test]
fn eval_of_yaml_states() {
    let r = ex(&["eval", PENDULUM, "--states", PENDULUM]);
    judge(&r, PENDULUM, at_line(1, ""));
}
