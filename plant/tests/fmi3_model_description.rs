//! The reviewed copy of the generated FMI 3.0 modelDescription.xml must be current, and the
//! instantiation token must be its hash. Refresh it with
//! `UPDATE_GOLDEN=1 cargo test -p hydraulic_servo --test fmi3_model_description` and review the diff
//! (the same switch as for every golden file, see `devtools::golden`).

#[test]
fn reviewed_fmi3_model_description_with_model_exchange_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription/fmi3/modelDescription.xml");
    let result = devtools::golden::check_description(
        &path,
        hydraulic_servo::fmi3_description::MODEL_DESCRIPTION_XML,
        "instantiationToken",
        hydraulic_servo::fmi3_description::INSTANTIATION_TOKEN,
        fmi_core::hash::guid_of,
    );
    assert_eq!(result, Ok(()));
}
