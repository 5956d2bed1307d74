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
    let regenerated = fmi2_guid_of(tsmcspo::MODEL_DESCRIPTION_XML);
    assert_eq!(regenerated, tsmcspo::GUID);
}

/// Recomputes the GUID the way the generator defines it: FNV-1a 128 of the XML with an empty GUID.
fn fmi2_guid_of(xml: &str) -> String {
    let blank = xml.replace(&format!("guid=\"{}\"", tsmcspo::GUID), "guid=\"\"");
    let h = fmi2::state::fnv1a128(blank.as_bytes());
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}
