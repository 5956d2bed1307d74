//! The reviewed copies of the generated modelDescription.xml (FMI 2.0 and FMI 3.0) must be
//! current, and the GUID / instantiation token must be the hash of each. When the variable
//! table changes this test fails; refresh the copies with
//! `UPDATE_GOLDEN=1 cargo test -p hydraulic_servo_valve --test model_description` and review the diff
//! (the same switch as for every golden file, see `devtools::golden`).

fn golden(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

#[test]
fn reviewed_fmi2_and_fmi3_model_descriptions_are_current() {
    let result = devtools::golden::check_both_descriptions(
        &golden(""),
        (
            hydraulic_servo_valve::MODEL_DESCRIPTION_XML,
            hydraulic_servo_valve::GUID,
        ),
        (
            hydraulic_servo_valve::fmi3_description::MODEL_DESCRIPTION_XML,
            hydraulic_servo_valve::fmi3_description::INSTANTIATION_TOKEN,
        ),
        fmi_core::hash::guid_of,
    );
    assert_eq!(result, Ok(()));
}
