//! The reviewed copy of the generated FMI 3.0 modelDescription.xml must be current, and the
//! instantiation token must be its hash. Refresh it with
//! `UPDATE_MODEL_DESCRIPTION=1 cargo test -p tsmcspo --test fmi3_model_description` and review
//! the diff.

#[test]
fn reviewed_fmi3_model_description_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription/fmi3/modelDescription.xml");
    let result = fmi3::review::check_reviewed_copy(
        &path,
        tsmcspo::fmi3_description::MODEL_DESCRIPTION_XML,
        tsmcspo::fmi3_description::INSTANTIATION_TOKEN,
    );
    assert_eq!(result, Ok(()));
}

/// The same for the Scheduled Execution FMU `tsmcspo_clocked` (same table, with the clock).
#[test]
fn reviewed_fmi3_scheduled_execution_model_description_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription/fmi3_clocked/modelDescription.xml");
    let result = fmi3::review::check_reviewed_copy(
        &path,
        tsmcspo::fmi3_scheduled_description::MODEL_DESCRIPTION_XML,
        tsmcspo::fmi3_scheduled_description::INSTANTIATION_TOKEN,
    );
    assert_eq!(result, Ok(()));
}
