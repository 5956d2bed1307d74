//! The reviewed copy of a generated FMI 3.0 modelDescription.xml, kept beside the FMI 2.0 one
//! (`modelDescription/fmi3/`), so that interface changes of either standard show in review.

use fmi_core::hash::guid_of;
use std::path::Path;

/// Checks that `path` holds exactly `generated` and that `token` is the hash of it. With the
/// environment variable `UPDATE_MODEL_DESCRIPTION` set, it first rewrites the copy. The error
/// says what is wrong and how to refresh the copy.
pub fn check_reviewed_copy(path: &Path, generated: &str, token: &str) -> Result<(), String> {
    let with_token = format!("instantiationToken=\"{token}\"");
    if !generated.contains(&with_token) {
        return Err(format!(
            "the generated description does not carry the instantiation token {token}"
        ));
    }
    if guid_of(&generated.replace(&with_token, "instantiationToken=\"\"")) != token {
        return Err(format!(
            "the instantiation token {token} is not the hash of the generated description"
        ));
    }
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some() {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
        }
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
    fn stale_copies_and_foreign_tokens_are_reported() {
        let xml = "<fmiModelDescription instantiationToken=\"\" x=\"1\"/>";
        let token = guid_of(xml);
        let generated = xml.replace(
            "instantiationToken=\"\"",
            &format!("instantiationToken=\"{token}\""),
        );
        let path = std::env::temp_dir().join(format!("review3-test-{}.xml", std::process::id()));
        std::fs::write(&path, &generated).unwrap();
        assert_eq!(check_reviewed_copy(&path, &generated, &token), Ok(()));
        std::fs::write(&path, "old").unwrap();
        assert!(
            check_reviewed_copy(&path, &generated, &token)
                .unwrap_err()
                .contains("stale")
        );
        let other = generated.replace("x=\"1\"", "x=\"2\"");
        assert!(
            check_reviewed_copy(&path, &other, &token)
                .unwrap_err()
                .contains("not the hash")
        );
        std::fs::remove_file(path).ok();
    }
}
