//! The reviewed copy of the generated modelDescription.xml must be current. When the variable
//! table changes, this test fails and says how to refresh the copy (then review the diff).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

#[test]
fn reviewed_model_description_is_current() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription/modelDescription.xml");
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some() {
        std::fs::write(&path, tsmcspo::MODEL_DESCRIPTION_XML).unwrap();
    }
    let reviewed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        reviewed == tsmcspo::MODEL_DESCRIPTION_XML,
        "{} is stale: run `UPDATE_MODEL_DESCRIPTION=1 cargo test --test model_description` and review the diff",
        path.display()
    );
}

#[test]
fn guid_is_the_hash_of_the_description_and_appears_in_it() {
    assert!(tsmcspo::MODEL_DESCRIPTION_XML.contains(&format!("guid=\"{}\"", tsmcspo::GUID)));
    let blank =
        tsmcspo::MODEL_DESCRIPTION_XML.replace(&format!("guid=\"{}\"", tsmcspo::GUID), "guid=\"\"");
    let regenerated = fmi2::hash::guid_of(&blank);
    assert_eq!(regenerated, tsmcspo::GUID);
}
