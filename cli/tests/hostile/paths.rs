//! Hostile paths and names, `--runtime` values, a crate built from the worst of them.

use super::*;

// ============================================================================ hostile paths and names

/// Hostile path components: each becomes a directory and part of a file name.
pub(crate) const HOSTILE_COMPONENTS: &[(&str, &str)] = &[
    ("newline", "a\nb"),
    ("carriage_return", "a\rb"),
    ("comment_close", "x*/y"),
    ("compile_error", "x\ncompile_error!(\"pwned\");\n"),
    (
        "doc_attribute",
        "x\n#![doc = include_str!(\"/etc/passwd\")]",
    ),
    ("double_quotes", "q\"u\"o"),
    ("single_quotes", "q'u'o"),
    ("backslash", "back\\slash"),
    ("bidi_override", "a\u{202E}b"),
    ("bidi_isolate", "a\u{2066}b\u{2069}"),
    ("line_separator", "a\u{2028}b"),
    ("next_line", "a\u{85}b"),
    ("tab", "a\tb"),
    ("escape_sequence", "a\u{1b}[31mred"),
    ("backticks", "a`b`"),
    (
        "toml_break_out",
        "\" }\n[patch.crates-io]\nlibm = { path = \"/tmp",
    ),
    ("xml_comment_end", "a-->b<!--c"),
    ("double_hyphen", "a--b"),
    ("dollar_paren", "$(touch pwned)"),
    ("spaces_and_unicode", "mödel äöü 模型 dir"),
    (
        "everything",
        "\n*/\"'\\\u{202E}\u{1b}`$ -->\t\r\u{2028}compile_error!(\"pwned\");",
    ),
];

/// The path of `path` relative to the repository root (what generated headers name).
pub(crate) fn repo_relative(path: &Path) -> String {
    path.strip_prefix(root())
        .map(|p| p.to_string_lossy().into_owned())
        .unwrap_or_else(|_| path.file_name().unwrap().to_string_lossy().into_owned())
}

/// XML 1.0 well-formedness of the parts a user's text reaches: comments hold no `--`
/// and do not end in `-`, and every character is an XML `Char`.
pub(crate) fn check_xml(what: &str, xml: &str) {
    for c in xml.chars() {
        let legal = matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}' | '\u{10000}'..);
        assert!(
            legal,
            "{what}: {c:?} is not an XML character, so the document is not well-formed"
        );
    }
    let mut rest = xml;
    while let Some(i) = rest.find("<!--") {
        let after = &rest[i + 4..];
        let end = after
            .find("-->")
            .unwrap_or_else(|| panic!("{what}: unclosed comment"));
        let body = &after[..end];
        assert!(
            !body.contains("--") && !body.ends_with('-'),
            "{what}: an XML comment holds `--`, so the document is not well-formed: <!--{body}-->"
        );
        rest = &after[end + 3..];
    }
}

/// A model file in a directory (and under a file name) holding `component`: messages
/// name it escaped and located, and the printed module and the crate pass contract 4.
pub(crate) fn hostile_path(case: &str, component: &str) {
    let dir = scratch(case);
    let sub = dir.join(component);
    std::fs::create_dir_all(&sub).unwrap();
    let leaf = component.replace('/', "_");
    let model = sub.join(format!("m{leaf}.yaml"));
    std::fs::write(&model, ONE).unwrap();
    // A bad copy: the message names the file, escaped, with its line and column.
    let bad = sub.join(format!("bad{leaf}.yaml"));
    std::fs::write(&bad, ONE.replace("mass: 1,", "mass: -1,")).unwrap();
    let r = ex(&[OsStr::new("check"), bad.as_os_str()]);
    fails(&r, 2);
    located(
        &r,
        &one_line(&bad.to_string_lossy()),
        5,
        23,
        "link mass is negative",
    );
    no_raw_unsafe("standard error", &r.err(), false);
    // A missing file next to it: the message is escaped as well.
    let missing = sub.join(format!("missing{leaf}.yaml"));
    let r = ex(&[OsStr::new("check"), missing.as_os_str()]);
    fails(&r, 2);
    no_raw_unsafe("standard error", &r.err(), false);
    // `check` succeeds and says so on one line.
    let r = ex(&[OsStr::new("check"), model.as_os_str()]);
    succeeds(&r);
    no_raw_unsafe("standard output of check", &r.out(), false);
    // The printed module: the header names the file, escaped.
    let g = ex(&[OsStr::new("generate"), model.as_os_str()]);
    succeeds(&g);
    check_rust("generated module", &g.out());
    let header = g.out().lines().next().unwrap_or_default().to_string();
    assert!(
        header.contains(&one_line(&repo_relative(&model))),
        "header {header:?} does not name {:?}",
        one_line(&repo_relative(&model))
    );
    // The crate, into a hostile directory too.
    let out = sub.join(format!("crate{leaf}"));
    let w = ex(&[
        OsStr::new("generate"),
        model.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    succeeds(&w);
    no_raw_unsafe("standard output of generate", &w.out(), false);
    check_crate(&out, "hostile");
    no_leftovers(&w, &out);
}

/// The URDF names the model file in an XML comment: it must stay well-formed XML.
pub(crate) fn hostile_urdf_path(case: &str, component: &str) {
    let dir = scratch(case);
    let sub = dir.join(component);
    std::fs::create_dir_all(&sub).unwrap();
    let model = sub.join("m.yaml");
    std::fs::write(&model, ONE).unwrap();
    let u = ex(&[OsStr::new("urdf"), model.as_os_str()]);
    succeeds(&u);
    check_xml(&format!("urdf of {model:?}"), &u.out());
}

macro_rules! paths {
    ($($case:ident => $index:expr;)*) => {
        $(
            #[test]
            fn $case() {
                let (name, component) = HOSTILE_COMPONENTS[$index];
                hostile_path(&format!("path_{name}"), component);
            }
        )*
    };
}

paths! {
    path_with_newline => 0;
    path_with_carriage_return => 1;
    path_with_comment_close => 2;
    path_with_compile_error => 3;
    path_with_doc_attribute => 4;
    path_with_double_quotes => 5;
    path_with_single_quotes => 6;
    path_with_backslash => 7;
    path_with_bidi_override => 8;
    path_with_bidi_isolate => 9;
    path_with_line_separator => 10;
    path_with_next_line => 11;
    path_with_tab => 12;
    path_with_escape_sequence => 13;
    path_with_backticks => 14;
    path_with_toml_break_out => 15;
    path_with_xml_comment_end => 16;
    path_with_double_hyphen => 17;
    path_with_dollar_paren => 18;
    path_with_spaces_and_unicode => 19;
    path_with_everything => 20;
}

macro_rules! urdf_paths {
    ($($case:ident => $index:expr;)*) => {
        $(
            #[test]
            fn $case() {
                let (name, component) = HOSTILE_COMPONENTS[$index];
                hostile_urdf_path(&format!("urdf_path_{name}"), component);
            }
        )*
    };
}

urdf_paths! {
    urdf_path_with_newline => 0;
    urdf_path_with_xml_comment_end => 16;
    urdf_path_with_double_hyphen => 17;
    urdf_path_with_escape_sequence => 13;
    urdf_path_with_spaces_and_unicode => 19;
}

/// A patient file in a directory named with every hostile character.
pub(crate) fn hostile_patient(case: &str) -> (PathBuf, PathBuf) {
    let dir = scratch(case);
    let sub = dir.join(HOSTILE_COMPONENTS[20].1);
    std::fs::create_dir_all(&sub).unwrap();
    let patient = sub.join("p.yaml");
    std::fs::copy(root().join(THESIS), &patient).unwrap();
    (dir, patient)
}

/// `check` reports the patient file on standard output: escaped, like every message.
#[test]
fn patient_path_with_everything_in_check_output() {
    let (_, patient) = hostile_patient("patient_path_check");
    let r = ex(&[
        OsStr::new("check"),
        OsStr::new(CASS5),
        OsStr::new("--patient"),
        patient.as_os_str(),
    ]);
    succeeds(&r);
    no_raw_unsafe("standard output of check", &r.out(), false);
}

#[test]
fn patient_path_with_everything_in_anthropometry_output() {
    let (_, patient) = hostile_patient("patient_path_anthropometry");
    let a = ex(&[
        OsStr::new("anthropometry"),
        OsStr::new(CASS5),
        OsStr::new("--patient"),
        patient.as_os_str(),
    ]);
    succeeds(&a);
    no_raw_unsafe("standard output of anthropometry", &a.out(), true);
    let j = ex(&[
        OsStr::new("anthropometry"),
        OsStr::new(CASS5),
        OsStr::new("--patient"),
        patient.as_os_str(),
        OsStr::new("--json"),
    ]);
    succeeds(&j);
    let v: serde_json::Value = serde_json::from_slice(&j.stdout).expect("JSON");
    assert!(
        v["patient"]["file"]
            .as_str()
            .is_some_and(|f| f.ends_with("p.yaml")),
        "{}",
        v["patient"]
    );
}

/// A hostile patient path: the header, the manifest and errors stay escaped.
#[test]
fn patient_path_with_everything_in_the_crate_and_errors() {
    let (dir, patient) = hostile_patient("patient_path_crate");
    let sub = patient.parent().unwrap().to_path_buf();
    let out = dir.join("crate");
    let g = ex(&[
        OsStr::new("generate"),
        OsStr::new(CASS5),
        OsStr::new("--patient"),
        patient.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    succeeds(&g);
    check_crate(&out, "cass5");
    let bad = sub.join("bad.yaml");
    std::fs::write(&bad, "name: p\nsex: male\nheight: 1.7\nmass: -60\n").unwrap();
    let b = ex(&[
        OsStr::new("check"),
        OsStr::new(CASS5),
        OsStr::new("--patient"),
        bad.as_os_str(),
    ]);
    fails(&b, 2);
    located(&b, &one_line(&bad.to_string_lossy()), 4, 7, "");
    no_raw_unsafe("standard error", &b.err(), false);
}

/// `--runtime-path` values that try to break out of the TOML string: the manifest must
/// hold exactly the value given (also through the option's old name, `--runtime`).
pub(crate) fn hostile_runtime(case: &str, value: &str) {
    for option in ["--runtime-path", "--runtime"] {
        let dir = scratch(&format!("{case}{option}"));
        let out = dir.join("crate");
        let r = ex(&[
            "generate",
            PENDULUM,
            "--out",
            out.to_str().unwrap(),
            option,
            value,
        ]);
        succeeds(&r);
        let runtime = check_crate(&out, "two_link_pendulum");
        assert_eq!(
            runtime,
            Runtime::Path(value.to_string()),
            "the manifest names another runtime path than the one given"
        );
    }
}

macro_rules! runtimes {
    ($($case:ident: $value:expr;)*) => {
        $(
            #[test]
            fn $case() {
                hostile_runtime(stringify!($case), $value);
            }
        )*
    };
}

runtimes! {
    runtime_with_quote_and_brace: "x\" }";
    runtime_with_patch_table: "x\" }\n[patch.crates-io]\nlibm = { path = \"/tmp/evil\" }\n#";
    runtime_with_newlines: "a\nb\r\nc";
    runtime_with_closing_brace: "}";
    runtime_with_triple_quotes: "\"\"\"";
    runtime_with_bidi: "a\u{202E}b";
    runtime_with_control: "a\u{7}\u{1b}b\u{7f}";
    runtime_with_unicode: "../rünt ime/模型";
    runtime_with_backslash: "..\\runtime";
    runtime_empty_string: "";
}

/// Slow (a cargo build, about ten seconds): a crate generated from a path holding
/// every hostile character, depending on the runtime through a path holding quotes,
/// braces, `[patch]` and a newline, builds.
#[test]
fn slow_crate_from_hostile_paths_builds() {
    let dir = scratch("slow_build");
    let sub = dir.join(HOSTILE_COMPONENTS[20].1);
    std::fs::create_dir_all(&sub).unwrap();
    let model = sub.join("m\ncompile_error!(\"pwned\");.yaml");
    std::fs::write(&model, ONE).unwrap();
    let link = dir.join("rt\" }\n[patch.crates-io]\n{x}");
    std::os::unix::fs::symlink(root().join("runtime"), &link).unwrap();
    let out = sub.join("crate");
    let g = ex(&[
        OsStr::new("generate"),
        model.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
        OsStr::new("--runtime-path"),
        link.as_os_str(),
    ]);
    succeeds(&g);
    assert_eq!(
        check_crate(&out, "hostile"),
        Runtime::Path(link.to_string_lossy().into_owned())
    );
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut c = Command::new(cargo);
    c.args(["build", "--offline", "--quiet", "--manifest-path"])
        .arg(out.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(Path::new(env!("CARGO_TARGET_TMPDIR")).join("hostile-build"))
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_TARGET_DIR")
        .env_remove("CARGO_BUILD_TARGET")
        .current_dir(&dir)
        .stdin(Stdio::null());
    let b = run_for(c, hang_limit(240));
    assert_eq!(
        b.code(),
        Some(0),
        "the generated crate does not build:\n{}",
        b.err_excerpt()
    );
}

/// The same file named relatively, absolutely and from another directory gives
/// byte-identical output, headers included.
#[test]
fn relative_and_absolute_paths_give_identical_output() {
    let dir = scratch("relative_absolute");
    let sub = dir.join("dir with spaces äöü 模型");
    std::fs::create_dir_all(&sub).unwrap();
    let model = sub.join("mödel ü.yaml");
    std::fs::write(&model, ONE).unwrap();
    let relative = repo_relative(&model);
    let a = ex(&["generate", &relative]);
    let b = ex(&[OsStr::new("generate"), model.as_os_str()]);
    let mut c = exodyn([OsStr::new("generate"), OsStr::new("mödel ü.yaml")]);
    c.current_dir(&sub);
    let c = run(c);
    let mut d = exodyn([OsStr::new("generate"), OsStr::new("./sub/../mödel ü.yaml")]);
    std::fs::create_dir_all(sub.join("sub")).unwrap();
    d.current_dir(&sub);
    let d = run(d);
    for r in [&a, &b, &c, &d] {
        succeeds(r);
    }
    assert_eq!(
        a.stdout.split(|&x| x == b'\n').next(),
        b.stdout.split(|&x| x == b'\n').next()
    );
    assert_eq!(a.stdout, b.stdout, "relative and absolute differ");
    assert_eq!(a.stdout, c.stdout, "from another directory differs");
    assert_eq!(a.stdout, d.stdout, "with `..` differs");
}

#[test]
fn model_path_is_a_directory() {
    let dir = scratch("model_dir");
    let r = ex(&[OsStr::new("check"), dir.as_os_str()]);
    judge(&r, "", unplaced("cannot read model file"));
}

#[test]
fn model_path_is_dev_null() {
    let r = ex(&["check", "/dev/null"]);
    judge(&r, "/dev/null", at(1, 1, "model file is empty"));
}

#[test]
fn model_path_does_not_exist() {
    let r = ex(&["check", "cli/tests/hostile/nowhere.yaml"]);
    judge(&r, "", unplaced("cannot read model file"));
    assert!(
        r.err().contains("cli/tests/hostile/nowhere.yaml"),
        "{}",
        r.err()
    );
}

#[test]
fn model_path_with_trailing_slash() {
    let r = ex(&["check".to_string(), format!("{PENDULUM}/")]);
    judge(&r, "", unplaced("cannot read model file"));
}

#[test]
fn model_path_through_a_file() {
    let r = ex(&["check".to_string(), format!("{PENDULUM}/inner.yaml")]);
    judge(&r, "", unplaced("cannot read model file"));
}

#[test]
fn model_path_too_long() {
    let long = format!("{}/m.yaml", "d".repeat(5000));
    let r = ex(&["check", &long]);
    judge(&r, "", unplaced("cannot read model file"));
    assert!(r.stderr.len() < BOUNDED);
}

#[test]
fn model_path_not_utf8() {
    let dir = scratch("not_utf8_path");
    let name = OsString::from_vec(b"m\xff\xfe.yaml".to_vec());
    let file = dir.join(&name);
    std::fs::write(&file, ONE).unwrap();
    let r = ex(&[OsStr::new("check"), file.as_os_str()]);
    succeeds(&r);
    let g = ex(&[OsStr::new("generate"), file.as_os_str()]);
    succeeds(&g);
    check_rust("generated module", &g.out());
}

#[test]
fn model_path_starting_with_a_dash() {
    let dir = scratch("dash_path");
    std::fs::write(dir.join("-m.yaml"), ONE).unwrap();
    let mut c = exodyn(["check", "-m.yaml"]);
    c.current_dir(&dir);
    let r = run(c);
    fails(&r, 2);
    let mut c = exodyn(["check", "--", "-m.yaml"]);
    c.current_dir(&dir);
    succeeds(&run(c));
}

#[test]
fn model_path_is_a_symlink_loop() {
    let dir = scratch("symlink_loop");
    std::os::unix::fs::symlink("b.yaml", dir.join("a.yaml")).unwrap();
    std::os::unix::fs::symlink("a.yaml", dir.join("b.yaml")).unwrap();
    let r = ex(&[OsStr::new("check"), dir.join("a.yaml").as_os_str()]);
    judge(&r, "", unplaced("cannot read model file"));
}

#[test]
fn model_patient_key_names_a_missing_file() {
    let path = write_case(
        "patient_key_missing",
        "m.yaml",
        ONE.replace("links:", "patient: nowhere/p.yaml\nlinks:"),
    );
    let r = ex(&[OsStr::new("check"), path.as_os_str()]);
    judge(&r, &path.to_string_lossy(), any());
}

#[test]
fn model_patient_key_names_a_directory() {
    let text = std::fs::read_to_string(root().join(CASS5)).unwrap();
    let text = text.replace(
        "patient: ../patients/cass_thesis.yaml",
        "patient: ../patients",
    );
    let dir = scratch("patient_key_dir");
    std::fs::create_dir_all(dir.join("models")).unwrap();
    std::fs::create_dir_all(dir.join("patients")).unwrap();
    let path = dir.join("models/m.yaml");
    std::fs::write(&path, &text).unwrap();
    let line = text
        .lines()
        .position(|l| l.starts_with("patient:"))
        .unwrap()
        + 1;
    let r = ex(&[OsStr::new("check"), path.as_os_str()]);
    judge(
        &r,
        &path.to_string_lossy(),
        at(line, 10, "cannot read patient file"),
    );
}

#[test]
fn patient_path_does_not_exist() {
    let r = ex(&["check", CASS5, "--patient", "cli/tests/hostile/nobody.yaml"]);
    judge(&r, "", unplaced("cannot read patient file"));
}

#[test]
fn patient_path_is_a_directory() {
    let r = ex(&["check", CASS5, "--patient", "descriptions/patients"]);
    judge(&r, "", unplaced("cannot read patient file"));
}

#[test]
fn patient_path_is_dev_null() {
    let r = ex(&["check", CASS5, "--patient", "/dev/null"]);
    judge(&r, "/dev/null", at(1, 1, "patient file is empty"));
}

#[test]
fn patient_for_a_model_that_takes_none() {
    let r = ex(&["check", PENDULUM, "--patient", THESIS]);
    no_crash(&r);
}

/// A FIFO with a writer (what `<(…)` gives): read like a file.
#[test]
fn model_path_is_a_fifo_with_a_writer() {
    let dir = scratch("fifo_writer");
    let fifo = dir.join("m.yaml");
    if !mkfifo(&fifo) {
        missing_tool("mkfifo is not available");
        return;
    }
    let f = fifo.clone();
    let writer = std::thread::spawn(move || {
        if let Ok(mut w) = std::fs::OpenOptions::new().write(true).open(&f) {
            let _ = w.write_all(ONE.as_bytes());
        }
    });
    let r = ex(&[OsStr::new("check"), fifo.as_os_str()]);
    succeeds(&r);
    let _ = writer.join();
}

/// A FIFO nobody writes to: the binary must not wait forever (a hang; `cat` would, but
/// the contract asks for an answer: refuse a FIFO that does not deliver, or give up).
#[test]
fn model_path_is_a_fifo_without_a_writer() {
    let dir = scratch("fifo_no_writer");
    let fifo = dir.join("m.yaml");
    if !mkfifo(&fifo) {
        missing_tool("mkfifo is not available");
        return;
    }
    let r = run_for(
        exodyn([OsStr::new("check"), fifo.as_os_str()]),
        hang_limit(5),
    );
    no_crash(&r);
    // Unblock a still-open reader, whatever happened.
    let _ = std::fs::OpenOptions::new()
        .write(true)
        .custom_flags_nonblock()
        .open(&fifo);
}

trait NonBlock {
    fn custom_flags_nonblock(&mut self) -> &mut Self;
}

impl NonBlock for std::fs::OpenOptions {
    fn custom_flags_nonblock(&mut self) -> &mut Self {
        use std::os::unix::fs::OpenOptionsExt;
        self.custom_flags(0o4000) // O_NONBLOCK
    }
}

pub(crate) fn mkfifo(path: &Path) -> bool {
    Command::new("mkfifo")
        .arg(path)
        .status()
        .is_ok_and(|s| s.success())
}

/// `/dev/zero` never ends: the binary must refuse it, not read until memory runs out
/// (run with 1 GiB of address space, so that a failure is an abort, not an OOM kill).
#[test]
fn model_path_is_dev_zero() {
    let r = run(limited(None, Some(1 << 20), ["check", "/dev/zero"]));
    if r.code() == Some(99) {
        missing_tool("ulimit -v is not available");
        return;
    }
    fails(&r, 2);
}

#[test]
fn patient_path_is_dev_zero() {
    let r = run(limited(
        None,
        Some(1 << 20),
        ["check", CASS5, "--patient", "/dev/zero"],
    ));
    if r.code() == Some(99) {
        missing_tool("ulimit -v is not available");
        return;
    }
    fails(&r, 2);
}

#[test]
fn states_path_is_dev_zero() {
    let r = run(limited(
        None,
        Some(1 << 20),
        ["eval", PENDULUM, "--states", "/dev/zero"],
    ));
    if r.code() == Some(99) {
        missing_tool("ulimit -v is not available");
        return;
    }
    fails(&r, 2);
}
