//! The committed `src/models.rs` is what the generator writes from the function catalogue
//! for the exported models (`exodyn_codegen::generate::c_abi_wrappers`); `EXODYN_BLESS=1
//! cargo test -p exodyn-ffi --test generated` rewrites it (then bless the header too, and
//! review both diffs).

use std::path::Path;

use exodyn_codegen::generate::{c_abi_wrappers, CModel};
use exodyn_generated::{cass12, cass5};

#[test]
fn committed_wrappers_are_the_generators() {
    let fresh = c_abi_wrappers(&[
        CModel {
            name: "cass5",
            dof: cass5::DOF,
        },
        CModel {
            name: "cass12",
            dof: cass12::DOF,
        },
    ]);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/models.rs");
    if std::env::var_os("EXODYN_BLESS").is_some_and(|v| v == "1") {
        std::fs::write(&path, &fresh).expect("write src/models.rs");
    }
    let committed = std::fs::read_to_string(&path).expect("read src/models.rs");
    assert!(
        committed == fresh,
        "src/models.rs is stale: run `EXODYN_BLESS=1 cargo test -p exodyn-ffi --test generated`"
    );
}
