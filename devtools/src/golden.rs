//! Golden files and reviewed copies, one mechanism for all of them: a test computes the fresh
//! text, and with the environment variable [`UPDATE`] (`UPDATE_GOLDEN=1`) set it first writes
//! that text over the file; the test then compares against the file either exactly
//! ([`check_exact`]) or with its own tolerance ([`read`]). After an intended change, run the
//! failing tests with `UPDATE_GOLDEN=1` and review the diff before committing.

use std::path::Path;

/// The environment variable that makes every golden-file test rewrite its file first.
pub const UPDATE: &str = "UPDATE_GOLDEN";

/// Whether this run regenerates the golden files (`UPDATE_GOLDEN` set to anything but `0` or
/// the empty string).
pub fn updating() -> bool {
    std::env::var_os(UPDATE).is_some_and(|v| !v.is_empty() && v != "0")
}

/// What to do when a golden file disagrees, for the test's failure message.
pub fn hint(path: &Path) -> String {
    format!(
        "{} differs from what the code gives now: if the change is intended, run the test again with {UPDATE}=1 and review the diff",
        path.display()
    )
}

/// The golden file's text, for a test that compares with a tolerance. When [`updating`], it
/// writes `fresh()` to `path` first.
pub fn read(path: &Path, fresh: impl FnOnce() -> String) -> Result<String, String> {
    read_or_update(path, updating(), fresh)
}

/// Checks that `path` holds exactly `fresh` (after rewriting it when [`updating`]).
pub fn check_exact(path: &Path, fresh: &str) -> Result<(), String> {
    check_or_update(path, updating(), fresh)
}

/// Checks that the block of `path` between the lines `begin` and `end` is exactly `fresh`
/// (after rewriting the block when [`updating`]); the rest of the file is written by hand.
pub fn check_block(path: &Path, begin: &str, end: &str, fresh: &str) -> Result<(), String> {
    let text =
        std::fs::read_to_string(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
    let missing = |marker: &str| format!("{}: no line {marker:?}", path.display());
    let (head, rest) = text.split_once(begin).ok_or_else(|| missing(begin))?;
    let (_, tail) = rest.split_once(end).ok_or_else(|| missing(end))?;
    check_exact(path, &format!("{head}{begin}{fresh}{end}{tail}"))
}

/// A reviewed copy of a generated modelDescription.xml of either standard: `xml` carries
/// `identity` in its `attribute` (FMI 2.0 `guid`, FMI 3.0 `instantiationToken`), `identity` is
/// `hash` of `xml` with that attribute emptied, and `path` holds exactly `xml` ([`check_exact`]).
pub fn check_description(
    path: &Path,
    xml: &str,
    attribute: &str,
    identity: &str,
    hash: impl Fn(&str) -> String,
) -> Result<(), String> {
    let carried = format!("{attribute}=\"{identity}\"");
    if !xml.contains(&carried) {
        return Err(format!(
            "the generated description does not carry the {attribute} {identity}"
        ));
    }
    if hash(&xml.replace(&carried, &format!("{attribute}=\"\""))) != identity {
        return Err(format!(
            "the {attribute} {identity} is not the hash of the generated description"
        ));
    }
    check_exact(path, xml)
}

/// Both reviewed copies of an FMU crate's descriptions, as every FMU crate keeps them:
/// `modelDescription/modelDescription.xml` (FMI 2.0, `guid`) and
/// `modelDescription/fmi3/modelDescription.xml` (FMI 3.0, `instantiationToken`) under
/// `crate_dir`, each checked with [`check_description`]. `fmi2` and `fmi3` are (xml, identity).
pub fn check_both_descriptions(
    crate_dir: &Path,
    fmi2: (&str, &str),
    fmi3: (&str, &str),
    hash: impl Fn(&str) -> String,
) -> Result<(), String> {
    let dir = crate_dir.join("modelDescription");
    check_description(
        &dir.join("modelDescription.xml"),
        fmi2.0,
        "guid",
        fmi2.1,
        &hash,
    )?;
    check_description(
        &dir.join("fmi3").join("modelDescription.xml"),
        fmi3.0,
        "instantiationToken",
        fmi3.1,
        &hash,
    )
}

fn read_or_update(
    path: &Path,
    update: bool,
    fresh: impl FnOnce() -> String,
) -> Result<String, String> {
    if update {
        std::fs::write(path, fresh()).map_err(|e| format!("writing {}: {e}", path.display()))?;
    }
    std::fs::read_to_string(path)
        .map_err(|e| format!("reading {}: {e}; {}", path.display(), hint(path)))
}

fn check_or_update(path: &Path, update: bool, fresh: &str) -> Result<(), String> {
    if read_or_update(path, update, || fresh.to_owned())? == fresh {
        Ok(())
    } else {
        Err(hint(path))
    }
}

/// The test every FMU crate has, in its `tests/model_description.rs`: its reviewed copies of
/// both descriptions are current and each identity is the hash of its description
/// ([`check_both_descriptions`] with `fmi_core::hash::guid_of`). `$fmu` is the crate, which
/// exports `MODEL_DESCRIPTION_XML`, `GUID` and `fmi3_description`.
#[macro_export]
macro_rules! reviewed_descriptions_are_current {
    ($fmu:ident) => {
        #[test]
        fn reviewed_fmi2_and_fmi3_model_descriptions_are_current() {
            let result = $crate::golden::check_both_descriptions(
                std::path::Path::new(env!("CARGO_MANIFEST_DIR")),
                ($fmu::MODEL_DESCRIPTION_XML, $fmu::GUID),
                (
                    $fmu::fmi3_description::MODEL_DESCRIPTION_XML,
                    $fmu::fmi3_description::INSTANTIATION_TOKEN,
                ),
                fmi_core::hash::guid_of,
            );
            assert_eq!(result, Ok(()));
        }
    };
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn a_stale_or_missing_file_is_reported_and_updating_refreshes_it() {
        let path = std::env::temp_dir().join(format!("devtools-golden-{}.txt", std::process::id()));
        std::fs::write(&path, "current\n").unwrap();
        assert_eq!(check_or_update(&path, false, "current\n"), Ok(()));
        let stale = check_or_update(&path, false, "changed\n").unwrap_err();
        assert!(
            stale.contains(UPDATE) && stale.contains("review the diff"),
            "{stale}"
        );
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "current\n");
        assert_eq!(check_or_update(&path, true, "changed\n"), Ok(()));
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "changed\n");
        std::fs::remove_file(&path).unwrap();
        let missing = read_or_update(&path, false, String::new).unwrap_err();
        assert!(
            missing.contains("reading") && missing.contains(UPDATE),
            "{missing}"
        );
    }

    #[test]
    fn a_description_must_carry_the_hash_of_itself_as_its_guid() {
        let hash = |xml: &str| format!("{}", xml.len());
        let path = std::env::temp_dir().join(format!("devtools-md-{}.xml", std::process::id()));
        // "<m guid=\"\"/>" has 12 characters
        let xml = "<m guid=\"12\"/>";
        std::fs::write(&path, xml).unwrap();
        assert_eq!(check_description(&path, xml, "guid", "12", hash), Ok(()));
        let foreign = check_description(&path, xml, "guid", "13", hash).unwrap_err();
        assert!(foreign.contains("does not carry the guid 13"), "{foreign}");
        let token = check_description(&path, xml, "instantiationToken", "12", hash).unwrap_err();
        assert!(token.contains("does not carry"), "{token}");
        let wrong = check_description(&path, "<m x guid=\"12\"/>", "guid", "12", hash).unwrap_err();
        assert!(wrong.contains("not the hash"), "{wrong}");
        std::fs::remove_file(&path).unwrap();
    }
}
