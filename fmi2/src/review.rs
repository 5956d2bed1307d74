//! The reviewed copy of a generated modelDescription.xml, kept in each FMU's
//! `modelDescription/` folder so that interface changes show up in review as a diff.

use crate::hash::guid_of;
use std::path::Path;

/// Checks that `path` holds exactly `generated` and that `guid` is the hash of it. With the
/// environment variable `UPDATE_MODEL_DESCRIPTION` set, it first rewrites the copy.
/// The error says what is wrong and how to refresh the copy.
pub fn check_reviewed_copy(path: &Path, generated: &str, guid: &str) -> Result<(), String> {
    let with_guid = format!("guid=\"{guid}\"");
    if !generated.contains(&with_guid) {
        return Err(format!(
            "the generated description does not carry the GUID {guid}"
        ));
    }
    if guid_of(&generated.replace(&with_guid, "guid=\"\"")) != guid {
        return Err(format!(
            "the GUID {guid} is not the hash of the generated description"
        ));
    }
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some() {
        std::fs::write(path, generated).map_err(|e| format!("writing {}: {e}", path.display()))?;
    }
    let reviewed = std::fs::read_to_string(path).unwrap_or_default();
    if reviewed == generated {
        Ok(())
    } else {
        Err(format!(
            "{} is stale: run the test with UPDATE_MODEL_DESCRIPTION=1 and review the diff",
            path.display()
        ))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn stale_copies_and_foreign_guids_are_reported() {
        let xml = "<fmiModelDescription guid=\"\" x=\"1\"/>";
        let guid = guid_of(xml);
        let generated = xml.replace("guid=\"\"", &format!("guid=\"{guid}\""));
        let path = std::env::temp_dir().join(format!("review-test-{}.xml", std::process::id()));
        std::fs::write(&path, &generated).unwrap();
        assert_eq!(check_reviewed_copy(&path, &generated, &guid), Ok(()));
        std::fs::write(&path, "old").unwrap();
        assert!(
            check_reviewed_copy(&path, &generated, &guid)
                .unwrap_err()
                .contains("stale")
        );
        let other = generated.replace("x=\"1\"", "x=\"2\"");
        assert!(
            check_reviewed_copy(&path, &other, &guid)
                .unwrap_err()
                .contains("not the hash")
        );
        std::fs::remove_file(path).ok();
    }
}
