//! The reviewed copy of the generated modelDescription.xml must be current, and the GUID must be
//! the hash of the description. When the variable table changes this test fails; refresh the
//! copy with `UPDATE_GOLDEN=1 cargo test -p hydraulic_servo --test model_description` and review the diff
//! (the same switch as for every golden file, see `devtools::golden`).

#[test]
fn reviewed_model_description_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription/modelDescription.xml");
    let result = devtools::golden::check_description(
        &path,
        hydraulic_servo::MODEL_DESCRIPTION_XML,
        "guid",
        hydraulic_servo::GUID,
        fmi_core::hash::guid_of,
    );
    assert_eq!(result, Ok(()));
}
