//! Runs the exodyn generator over every shipped description at build time: one module
//! per model of `descriptions/models/` and `descriptions/reference/` (each model for the
//! patient its file names) and per state-space system of `descriptions/systems/`, written
//! to `OUT_DIR` together with `models.rs`, which
//! `src/lib.rs` includes.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let result = exodyn_codegen::Builder::new()
        .descriptions_in("../descriptions/models")
        .descriptions_in("../descriptions/reference")
        .systems_in("../descriptions/systems")
        // The simulator's SC9 plant, compiled: the twin its run-time plant is checked
        // against (tests/tests/runtime_plants.rs) and benchmarked beside.
        .balance_plant(
            "../descriptions/models/cass5.yaml",
            "cass5_balance_plant",
            &[],
        )
        .source_root("..")
        .generate();
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
