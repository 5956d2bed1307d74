//! The value struct `src/values.rs` is a reviewed copy of what the generator makes of the
//! variable table (a build script of this crate would have to compile the table it is part of).
//! After a change of the table, refresh it by `UPDATE_GOLDEN=1 cargo test -p
//! hydraulic_servo_model` and review the diff.
#![allow(clippy::unwrap_used)]

use hydraulic_servo_model::variables::DESCRIPTION;
use std::path::Path;

#[test]
fn the_value_struct_is_generated_from_the_table() {
    let fresh = format!(
        "// A reviewed copy (tests/values.rs refreshes it with UPDATE_GOLDEN=1).\n{}",
        fmi_core::codegen::rust_values(&DESCRIPTION).unwrap()
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/values.rs");
    assert_eq!(devtools::golden::check_exact(&path, &fresh), Ok(()));
}
