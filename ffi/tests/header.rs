//! The committed header `include/exodyn.h` is what cbindgen writes from `src/` with
//! `cbindgen.toml`: a stale header fails here. `EXODYN_BLESS=1 cargo test -p exodyn-ffi
//! --test header` rewrites it (review the diff before committing).

use std::path::Path;

/// The header cbindgen writes from the crate's sources.
fn generated() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(root.join("src/lib.rs"))
        .generate()
        .expect("cbindgen parses src/");
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("a UTF-8 header")
}

#[test]
fn committed_header_is_current() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/exodyn.h");
    let fresh = generated();
    if std::env::var_os("EXODYN_BLESS").is_some_and(|v| v == "1") {
        std::fs::write(&path, &fresh).expect("write include/exodyn.h");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != fresh {
        let line = committed
            .lines()
            .zip(fresh.lines())
            .position(|(a, b)| a != b)
            .unwrap_or_else(|| committed.lines().count().min(fresh.lines().count()));
        panic!(
            "ffi/include/exodyn.h is stale (first difference at line {}: committed {:?}, \
             generated {:?}); regenerate with `EXODYN_BLESS=1 cargo test -p exodyn-ffi --test \
             header` and review the diff",
            line + 1,
            committed.lines().nth(line).unwrap_or("<end>"),
            fresh.lines().nth(line).unwrap_or("<end>"),
        );
    }
}

/// Every exported function of `src/` is declared in the header, and nothing else is:
/// a second check that does not trust cbindgen to have seen every module.
#[test]
fn header_declares_every_exported_function() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut exported = Vec::new();
    for entry in std::fs::read_dir(root.join("src")).expect("src/") {
        let path = entry.expect("an entry").path();
        let text = std::fs::read_to_string(&path).expect("a source file");
        let mut lines = text.lines();
        while let Some(line) = lines.next() {
            if line.trim() != "#[no_mangle]" {
                continue;
            }
            let signature = lines.next().expect("a function after #[no_mangle]");
            let name = signature
                .split("fn ")
                .nth(1)
                .and_then(|rest| rest.split('(').next())
                .unwrap_or_else(|| panic!("{}: not a function: {signature}", path.display()));
            assert!(
                signature.contains("extern \"C\""),
                "{name} is exported without the C ABI"
            );
            exported.push(name.to_string());
        }
    }
    exported.sort();
    let header = std::fs::read_to_string(root.join("include/exodyn.h")).expect("the header");
    // Identifiers starting `exodyn_` followed by `(`: the declared functions.
    let mut declared = Vec::new();
    let mut rest = header.as_str();
    while let Some(at) = rest.find("exodyn_") {
        let word_start = at == 0 || {
            let before = rest.as_bytes()[at - 1];
            !(before.is_ascii_alphanumeric() || before == b'_')
        };
        let tail = &rest[at..];
        let end = tail
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(tail.len());
        if word_start && tail[end..].starts_with('(') {
            declared.push(tail[..end].to_string());
        }
        rest = &tail[end..];
    }
    declared.sort();
    declared.dedup();
    assert_eq!(declared, exported, "functions of the header and of src/");
}
