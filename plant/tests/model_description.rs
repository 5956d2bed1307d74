//! The reviewed copy of the generated modelDescription.xml must be current, and the GUID must be
//! the hash of the description. When the variable table changes this test fails; refresh the
//! copy with `UPDATE_MODEL_DESCRIPTION=1 cargo test -p hydraulic_servo --test model_description` and
//! review the diff.

#[test]
fn reviewed_model_description_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription/modelDescription.xml");
    let result = fmi2::review::check_reviewed_copy(
        &path,
        hydraulic_servo::MODEL_DESCRIPTION_XML,
        hydraulic_servo::GUID,
    );
    assert_eq!(result, Ok(()));
}
