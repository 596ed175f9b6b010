//! Reserved and accepted model names, and what Cargo makes of them.

use super::*;

// ============================================================================ reserved names

/// A model named `name`: a reserved name is an error at the name (line 1, column 7);
/// any other name generates a crate that passes contract 4.
pub(crate) fn model_named(case: &str, name: &str, reserved: bool) {
    let dir = scratch(case);
    let file = dir.join("m.yaml");
    std::fs::write(
        &file,
        ONE.replace("name: hostile", &format!("name: {name}")),
    )
    .unwrap();
    let label = file.to_string_lossy().into_owned();
    let r = ex(&[OsStr::new("check"), file.as_os_str()]);
    if reserved {
        judge(
            &r,
            &label,
            at(1, 7, format!("model name `{name}` is reserved").leak()),
        );
        let out = dir.join("crate");
        let g = ex(&[
            OsStr::new("generate"),
            file.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ]);
        fails(&g, 2);
        untouched(&g, &out, &None);
    } else {
        succeeds(&r);
        let out = dir.join("crate");
        let g = ex(&[
            OsStr::new("generate"),
            file.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ]);
        succeeds(&g);
        check_crate(&out, name);
    }
}

macro_rules! names {
    ($($case:ident: $name:literal => $reserved:expr;)*) => {
        $(
            #[test]
            fn $case() {
                model_named(stringify!($case), $name, $reserved);
            }
        )*
    };
}

names! {
    reserved_lib: "lib" => true;
    reserved_main: "main" => true;
    reserved_build: "build" => true;
    reserved_core: "core" => true;
    reserved_std: "std" => true;
    reserved_alloc: "alloc" => true;
    reserved_exodyn_runtime: "exodyn_runtime" => true;
    reserved_exodyn: "exodyn" => true;
    reserved_exodyn_prefix: "exodyn_models" => true;
    reserved_exodyn_capitalised: "Exodyn" => true;
    reserved_models: "models" => true;
    reserved_real: "Real" => true;
    reserved_libm: "libm" => true;
    reserved_test: "test" => true;
    reserved_proc_macro: "proc_macro" => true;
    reserved_windows_con: "con" => true;
    reserved_windows_com1: "COM1" => true;
    reserved_windows_nul: "NUL" => true;
    reserved_keyword_self: "self" => true;
    reserved_keyword_self_type: "Self" => true;
    reserved_keyword_crate: "crate" => true;
    reserved_keyword_super: "super" => true;
    reserved_keyword_fn: "fn" => true;
    reserved_keyword_type: "type" => true;
    reserved_keyword_mod: "mod" => true;
    reserved_keyword_where: "where" => true;
    reserved_keyword_async: "async" => true;
    reserved_keyword_await: "await" => true;
    reserved_keyword_dyn: "dyn" => true;
    reserved_keyword_try: "try" => true;
    reserved_keyword_gen: "gen" => true;
    reserved_keyword_union: "union" => true;
    reserved_keyword_static: "static" => true;
    reserved_keyword_abstract: "abstract" => true;
    not_reserved_lib2: "lib2" => false;
    not_reserved_main_model: "main_model" => false;
    not_reserved_capital_model: "Model" => false;
    not_reserved_macro_rules: "macro_rules" => false;
    // A leading `_` cannot start a package name (`_leg` would become `-leg`).
    reserved_leading_underscore: "_leg" => true;
    reserved_double_underscore: "__" => true;
}

/// Cargo itself must accept the manifests of names the loader accepts (`_leg`, which
/// would give the package name `-leg`, is rejected by the loader: see above).
pub(crate) fn cargo_accepts(case: &str, name: &str) {
    let dir = scratch(case);
    let file = dir.join("m.yaml");
    std::fs::write(
        &file,
        ONE.replace("name: hostile", &format!("name: {name}")),
    )
    .unwrap();
    let out = dir.join("crate");
    let g = ex(&[
        OsStr::new("generate"),
        file.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    succeeds(&g);
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut c = Command::new(cargo);
    c.args([
        "metadata",
        "--offline",
        "--no-deps",
        "--format-version",
        "1",
        "--manifest-path",
    ])
    .arg(out.join("Cargo.toml"))
    .current_dir(&dir)
    .stdin(Stdio::null());
    let m = run_for(c, hang_limit(60));
    assert!(
        m.code() == Some(0),
        "the crate generated for model name `{name}` has a manifest Cargo rejects:\n{}\n{}",
        m.err_excerpt(),
        std::fs::read_to_string(out.join("Cargo.toml")).unwrap_or_default()
    );
}

#[test]
fn cargo_accepts_the_manifest_of_model_trailing_underscore() {
    cargo_accepts("cargo_trailing_underscore", "leg_");
}

#[test]
fn cargo_accepts_the_manifest_of_model_upper_case() {
    cargo_accepts("cargo_upper_case", "Model");
}
