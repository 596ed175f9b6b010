//! Emits the expression families of `src/families.rs` into `OUT_DIR/families.rs`, and
//! the module that includes them (`OUT_DIR/compiled.rs`).

#[path = "src/families.rs"]
#[allow(dead_code)]
mod families;

fn main() {
    println!("cargo:rerun-if-changed=src/families.rs");
    println!("cargo:rerun-if-changed=build.rs");
    let out_dir = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR for build scripts");
    match families::compiled_source() {
        Ok(code) => {
            let path = std::path::Path::new(&out_dir).join("families.rs");
            // The module that includes it, under the generator's one lint policy.
            let module = exodyn_codegen::generate::module_including(
                "compiled",
                "Code emitted by `build.rs` for every family in [`families`].",
                "concat!(env!(\"OUT_DIR\"), \"/families.rs\")",
            );
            let wrapper = std::path::Path::new(&out_dir).join("compiled.rs");
            for (path, text) in [(&path, code.as_str()), (&wrapper, module.as_str())] {
                if let Err(e) = std::fs::write(path, text) {
                    eprintln!("error: cannot write {}: {e}", path.display());
                    std::process::exit(1);
                }
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
